// The self-tests run on the host: the same checks that run on the emulated Cortex-M4F.
#include <cstdio>

#include "checks.hpp"

int main() {
  leeway::selftest::Runner r([](const char* s) { std::fputs(s, stdout); });
  leeway::selftest::run_all(r);
  return r.summary() == 0 ? 0 : 1;
}
