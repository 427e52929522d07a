// The self-test checks of every layer, in float: known answers that must hold on the host and
// on the Cortex-M4F alike. Each layer adds one checks_<layer>.cpp and one line below.
#pragma once

#include "selftest.hpp"

namespace leeway::selftest {

void checks_core(Runner& r);
void checks_optim(Runner& r);
void checks_filter(Runner& r);
void checks_wind(Runner& r);
void checks_guidance(Runner& r);
void checks_control(Runner& r);
void checks_sim(Runner& r);
void checks_tracker(Runner& r);
void checks_position_filter(Runner& r);

/// Runs every layer's checks in order.
inline void run_all(Runner& r) {
  checks_core(r);
  checks_optim(r);
  checks_filter(r);
  checks_wind(r);
  checks_guidance(r);
  checks_control(r);
  checks_sim(r);
  checks_tracker(r);
  checks_position_filter(r);
}

}  // namespace leeway::selftest
