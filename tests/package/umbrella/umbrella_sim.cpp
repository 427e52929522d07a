// Umbrella check: leeway/sim.hpp alone in its translation unit, then one name from every header
// it promises (sim_symbols.inc).
#include <leeway/sim.hpp>

#include "sim_symbols.inc"

int umbrella_sim() { return 1; }
