// Umbrella check: leeway/guidance.hpp alone in its translation unit, then one name from every
// header it promises (guidance_symbols.inc).
#include <leeway/guidance.hpp>

#include "guidance_symbols.inc"

int umbrella_guidance() { return 1; }
