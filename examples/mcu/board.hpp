// Board support for the bare-metal leeway programs on QEMU's mps2-an386 (Cortex-M4F):
// output and exit through ARM semihosting, and a stack high-water mark from a painted stack.
#pragma once

#include <cstdint>

namespace leeway::mcu {

/// Writes a NUL-terminated string to the host console (semihosting SYS_WRITE0).
void write(const char* s);
/// Ends the program; the host sees `code` as QEMU's exit status (SYS_EXIT_EXTENDED).
[[noreturn]] void exit(int code);

/// Fills the unused part of the stack (from its bottom to just below the current stack
/// pointer) with a known pattern.
void paint_stack();
/// Lowest stack address written since paint_stack(): the deepest point the stack reached.
std::uintptr_t stack_low_water();
/// Current stack pointer.
std::uintptr_t stack_pointer();

}  // namespace leeway::mcu
