// leeway: header-only C++17 building blocks for flying a fixed-wing UAV accurately along a
// route in wind. The umbrella header includes the whole library: core, optim, filter, wind
// (with the SPSA wind tracker), guidance, control, autopilot and the version; not the plant
// models of leeway/sim, which are included on their own (leeway/sim.hpp).
#pragma once

#include "leeway/autopilot.hpp"
#include "leeway/control.hpp"
#include "leeway/core.hpp"
#include "leeway/filter.hpp"
#include "leeway/guidance.hpp"
#include "leeway/optim.hpp"
#include "leeway/version.hpp"
#include "leeway/wind.hpp"
