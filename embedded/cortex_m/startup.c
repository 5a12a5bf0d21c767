/* The reset path of the emulated boards: the vector table, the FPU switched on, .data copied
 * and .bss zeroed, then main(); its return value ends the emulation through semihosting. */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void Reset_Handler(void);
static void Fault_Handler(void);

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, 0, 0, 0, 0, Fault_Handler, Fault_Handler, 0, Fault_Handler, Fault_Handler,
};

void Reset_Handler(void) {
#if defined(__ARM_FP)
  /* CPACR: full access to CP10 and CP11, the FPU. */
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
#endif
  for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  sh_exit(main());
}

/* newlib's libm reports a range error in errno through __errno(), whose own version reaches
 * newlib's 1 KiB reentrancy structure (for stdio, which this program does not use): here errno
 * is one int. A board's C library setup makes the same choice, or keeps the structure. */
int* __errno(void) {
  static int e;
  return &e;
}

static void Fault_Handler(void) {
  sh_puts("ehs_mcu: a fault exception (hard fault, bus fault or usage fault)\n");
  sh_exit(70);
}
