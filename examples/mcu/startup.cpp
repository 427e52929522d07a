// Vector table and reset handler for the Cortex-M4F on QEMU's mps2-an386. The FPU is enabled
// (CPACR CP10/CP11 full access) before any floating-point instruction can run; then .data is
// copied, .bss zeroed, static constructors run, and app_main's return value becomes the exit
// status reported through semihosting.
#include <cstdint>

#include "board.hpp"

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int app_main();  // the program (ISO C++ forbids calling main)
void __libc_init_array();
void Reset_Handler();
void Fault_Handler();
void Default_Handler();
// __libc_init_array calls _init; with -nostartfiles there is no crti.o to provide it.
void _init() {}
void _fini() {}
}

namespace {
using Handler = void (*)();
}

// Cortex-M vector table: initial stack pointer, then the system exception handlers.
__attribute__((section(".isr_vector"), used)) const Handler g_vector_table[16] = {
    reinterpret_cast<Handler>(&_estack),
    Reset_Handler,
    Default_Handler,  // NMI
    Fault_Handler,    // HardFault
    Fault_Handler,    // MemManage
    Fault_Handler,    // BusFault
    Fault_Handler,    // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
};

extern "C" void Reset_Handler() {
  // Integer-only until the FPU is on.
  volatile std::uint32_t* const cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);
  asm volatile("dsb\n\tisb" ::: "memory");

  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0u;

  __libc_init_array();
  leeway::mcu::exit(app_main());
}

extern "C" void Fault_Handler() {
  leeway::mcu::write("FAULT: hard fault or memory fault\n");
  leeway::mcu::exit(3);
}

extern "C" void Default_Handler() {
  leeway::mcu::write("FAULT: unexpected exception\n");
  leeway::mcu::exit(4);
}
