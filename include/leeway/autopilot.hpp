// The autopilot layer: the 10 Hz step that composes the wind sources, the GNSS-aided position
// filter, the guidance laws and the holds (Autopilot, with its readings, output and
// diagnostics), and the position filter on its own. Includes core, filter, wind, guidance and
// control; never the plant.
#pragma once

#include "leeway/autopilot/autopilot.hpp"
#include "leeway/autopilot/position_filter.hpp"
