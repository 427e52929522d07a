// Umbrella check: leeway/wind.hpp alone in its translation unit, then one name from every header
// it promises (wind_symbols.inc).
#include <leeway/wind.hpp>

#include "wind_symbols.inc"

int umbrella_wind() { return 1; }
