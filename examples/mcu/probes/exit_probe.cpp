// Exit-status probe: returns 3, which must reach the host as QEMU's exit status
// (ctest "mcu: exit status reaches the host").
#include "board.hpp"

extern "C" int app_main() {
  leeway::mcu::write("exit probe: returning 3\n");
  return 3;
}
