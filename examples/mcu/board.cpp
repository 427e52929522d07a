#include "board.hpp"

extern "C" {
extern std::uint32_t _sstack;  // bottom of the stack region (linker script)
}

namespace leeway::mcu {
namespace {
constexpr std::uint32_t kPaint = 0xC5AC5AC5u;
constexpr int kSysWrite0 = 0x04;
constexpr int kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026u;

int semihost(int op, const void* arg) {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
}  // namespace

void write(const char* s) { (void)semihost(kSysWrite0, s); }

void exit(int code) {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  (void)semihost(kSysExitExtended, block);
  for (;;) {
  }
}

std::uintptr_t stack_pointer() {
  std::uintptr_t sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

void paint_stack() {
  volatile std::uint32_t* p = &_sstack;
  volatile std::uint32_t* const end = reinterpret_cast<volatile std::uint32_t*>(stack_pointer() - 64u);
  while (p < end) *p++ = kPaint;
}

std::uintptr_t stack_low_water() {
  const volatile std::uint32_t* p = &_sstack;
  const volatile std::uint32_t* const end = reinterpret_cast<const volatile std::uint32_t*>(stack_pointer());
  while (p < end && *p == kPaint) ++p;
  return reinterpret_cast<std::uintptr_t>(p);
}

}  // namespace leeway::mcu
