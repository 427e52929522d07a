// The filter layer: KalmanFilter, Ekf and Ukf with Joseph-form updates, NIS gating against
// chi-square quantiles, closed-form small inverses, a Status-reporting Cholesky and a
// finite-difference Jacobian check. Includes only the core layer.
#pragma once

#include "leeway/filter/ekf.hpp"
#include "leeway/filter/filter_core.hpp"
#include "leeway/filter/gating.hpp"
#include "leeway/filter/jacobian_check.hpp"
#include "leeway/filter/kalman_filter.hpp"
#include "leeway/filter/models.hpp"
#include "leeway/filter/small_matrix.hpp"
#include "leeway/filter/ukf.hpp"
