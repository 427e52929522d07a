// Link-guard probe: uses the heap, so its link must fail (ctest "mcu: link guard rejects the heap").
#include <cstdlib>

extern "C" int app_main() {
  void* volatile p = std::malloc(16);
  std::free(p);
  return 0;
}
