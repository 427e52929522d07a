// Umbrella check: leeway/optim.hpp alone in its translation unit, then one name from every header
// it promises (optim_symbols.inc).
#include <leeway/optim.hpp>

#include "optim_symbols.inc"

int umbrella_optim() { return 1; }
