// Umbrella check: leeway/autopilot.hpp alone in its translation unit, then one name from every
// header it promises (autopilot_symbols.inc).
#include <leeway/autopilot.hpp>

#include "autopilot_symbols.inc"

int umbrella_autopilot() { return 1; }
