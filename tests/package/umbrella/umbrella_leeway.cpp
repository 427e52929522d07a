// Umbrella check: leeway/leeway.hpp alone in its translation unit, then one name from every
// header it promises (core_symbols.inc, optim_symbols.inc, filter_symbols.inc, wind_symbols.inc,
// guidance_symbols.inc, control_symbols.inc, autopilot_symbols.inc, version_symbols.inc).
#include <leeway/leeway.hpp>

#include "core_symbols.inc"
#include "optim_symbols.inc"
#include "filter_symbols.inc"
#include "wind_symbols.inc"
#include "guidance_symbols.inc"
#include "control_symbols.inc"
#include "autopilot_symbols.inc"
#include "version_symbols.inc"

int umbrella_leeway() { return 8; }
