// Reset and fault handlers and the vector table of the Cortex-M4F: enable the FPU, copy .data, zero
// .bss, run the static constructors, call main, report its result through semihosting.
#include <cstdint>

#include "board.hpp"

extern "C" {
extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int firmware_main();  // (C++ forbids calling main)
void Reset_Handler();
void Fault_Handler();
// The C++ runtime's answer to a pure virtual call: a fault, not an abort() that pulls in I/O.
void __cxa_pure_virtual() { Fault_Handler(); }
}

void Reset_Handler() {
  // CP10 and CP11 full access (the FPU), before any float instruction.
  volatile uint32_t* const cpacr = reinterpret_cast<volatile uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);
  asm volatile("dsb\n isb" ::: "memory");
  for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) {
    *dst++ = *src++;
  }
  for (uint32_t* p = &__bss_start; p < &__bss_end; ++p) {
    *p = 0;
  }
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  board::exit(firmware_main());
}

void Fault_Handler() {
  board::writeLine("fault: hard fault or unhandled exception");
  board::exit(3);
}

namespace {
using Handler = void (*)();
}

__attribute__((section(".isr_vector"), used)) const Handler kVectors[16] = {
    reinterpret_cast<Handler>(&__stack_top),
    Reset_Handler,
    Fault_Handler,  // NMI
    Fault_Handler,  // HardFault
    Fault_Handler,  // MemManage
    Fault_Handler,  // BusFault
    Fault_Handler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    Fault_Handler,  // SVCall
    Fault_Handler,  // DebugMonitor
    nullptr,
    Fault_Handler,  // PendSV
    Fault_Handler,  // SysTick
};
