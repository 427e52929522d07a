// step_only.cpp without the step: startup, semihosting, formatting and the synthetic readings.
// The size report subtracts this ELF's text from step_only's.
#include "board.hpp"
#include "selftest.hpp"
#include "synthetic_flight.hpp"

extern "C" int app_main() {
  leeway::mcu::write("leeway baseline firmware (float)\n");
  leeway::mcu::SyntheticFlight flight;
  float sum = 0.0f;
  for (int k = 0; k < 1200; ++k) sum += flight.next().gnss_velocity(0);
  char buf[16];
  leeway::mcu::write(leeway::selftest::format_float(buf, sum));
  leeway::mcu::write("\n1 passed, 0 failed\n");
  return 0;
}
