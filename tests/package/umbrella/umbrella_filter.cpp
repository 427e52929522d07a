// Umbrella check: leeway/filter.hpp alone in its translation unit, then one name from every
// header it promises (filter_symbols.inc).
#include <leeway/filter.hpp>

#include "filter_symbols.inc"

int umbrella_filter() { return 1; }
