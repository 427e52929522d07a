// leeway: header-only C++17 building blocks for flying a fixed-wing UAV accurately along a
// route in wind. The umbrella header includes every layer of the library (not the plant
// models of leeway/sim, which are included on their own).
#pragma once

#include "leeway/core.hpp"
#include "leeway/control.hpp"
#include "leeway/guidance.hpp"
#include "leeway/filter.hpp"
#include "leeway/optim.hpp"
#include "leeway/wind.hpp"
