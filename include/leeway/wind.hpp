// The wind layer: the 3-D wind triangle and airspeed conversions, the air-data WindEkf (as
// stock PX4), and the GNSS-only wind estimate from turns. Includes core and filter.
#pragma once

#include "leeway/wind/air_density.hpp"
#include "leeway/wind/gnss_wind_estimator.hpp"
#include "leeway/wind/wind_ekf.hpp"
#include "leeway/wind/wind_triangle.hpp"
