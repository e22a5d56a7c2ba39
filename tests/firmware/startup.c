/* Cortex-M startup for the emulated MPS2 boards of the firmware check (qemu-system-arm
 * mps2-an386: Cortex-M4F, mps2-an500: Cortex-M7): the vector table (initial stack pointer,
 * reset), the FPU enabled, then newlib's _start (rdimon: semihosting stdio, .bss zeroed, static
 * constructors, main, exit). Debian's newlib ships no Cortex-M startup files.
 * ARMv7-M Architecture Reference Manual B3.2.20 (CPACR). */
#include <stdint.h>

extern uint32_t __StackTop;
extern void _start(void);

void Reset_Handler(void);
void Default_Handler(void);

void Reset_Handler(void) {
  /* CPACR (0xE000ED88): full access to CP10 and CP11, the FPU */
  *(volatile uint32_t*)0xE000ED88u |= (0xFu << 20);
  __asm volatile("dsb\n\tisb" ::: "memory");
  _start();
  for (;;) {
  }
}

void Default_Handler(void) {
  for (;;) {
  }
}

/* ARMv7-M B1.5.3: the first 16 entries (SP, Reset, NMI, HardFault, MemManage, BusFault,
 * UsageFault, reserved x4, SVCall, DebugMonitor, reserved, PendSV, SysTick). */
__attribute__((section(".isr_vector"), used)) void* const kVectors[16] = {
    &__StackTop,           (void*)Reset_Handler,   (void*)Default_Handler, (void*)Default_Handler,
    (void*)Default_Handler, (void*)Default_Handler, (void*)Default_Handler, 0,
    0,                      0,                      0,                      (void*)Default_Handler,
    (void*)Default_Handler, 0,                      (void*)Default_Handler, (void*)Default_Handler};
