// The optim layer: a generic, allocation-free SPSA optimizer (gain sequences, perturbation
// sources, ask/tell and minimize). Includes only core.
#pragma once

#include "leeway/optim/gain_schedule.hpp"
#include "leeway/optim/perturbation.hpp"
#include "leeway/optim/spsa.hpp"
