// Umbrella check: leeway/control.hpp alone in its translation unit, then one name from every
// header it promises (control_symbols.inc).
#include <leeway/control.hpp>

#include "control_symbols.inc"

int umbrella_control() { return 1; }
