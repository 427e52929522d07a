// The core layer: scalar helpers, angles, rotations, plane geometry, the 2-D velocity
// triangle, random numbers and Status. Includes only Eigen and the standard library.
#pragma once

#include "leeway/core/angles.hpp"
#include "leeway/core/geometry.hpp"
#include "leeway/core/random.hpp"
#include "leeway/core/rotation.hpp"
#include "leeway/core/scalar.hpp"
#include "leeway/core/status.hpp"
#include "leeway/core/velocity_triangle.hpp"
