// Umbrella check: leeway/core.hpp alone in its translation unit, then one name from every header
// it promises (core_symbols.inc).
#include <leeway/core.hpp>

#include "core_symbols.inc"

int umbrella_core() { return 1; }
