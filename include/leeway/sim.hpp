// The plant layer (leeway::sim): reduced-order fixed-wing aircraft, wind fields with Dryden
// turbulence, sensors with faults, and the Plant that steps them together. Includes core only;
// not part of leeway/leeway.hpp (the library never includes the plant).
#pragma once

#include "leeway/sim/delay_line.hpp"
#include "leeway/sim/dryden.hpp"
#include "leeway/sim/fixed_wing.hpp"
#include "leeway/sim/plant.hpp"
#include "leeway/sim/sensors.hpp"
#include "leeway/sim/wind_field.hpp"
