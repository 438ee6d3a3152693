/*
 * Reset and exception vectors for every Cortex-M image here: the vector table, .data copied
 * from flash, .bss zeroed, the FPU enabled where the build uses one, then main(). The
 * symbols come from the board's linker script (boards/common.ld).
 */
#include <stdint.h>

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);
void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void);
#include "cm_startup.h"

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

/*
 * Called by every exception without a handler of its own (HardFault, ...). Weak: emulator
 * images report and end the run; a board image parks the core for a debugger.
 */
__attribute__((weak)) void cm_fault(void)
{
    for (;;) {
    }
}

void Default_Handler(void)
{
    cm_fault();
}

void Reset_Handler(void)
{
    /* Plain word loops: nothing here may rely on initialised data. */
    const uint32_t *src = _sidata;
    for (uint32_t *dst = _sdata; dst < _edata; dst++)
        *dst = *src++;
    for (uint32_t *dst = _sbss; dst < _ebss; dst++)
        *dst = 0;
#if defined(__ARM_FP)
    /* Full access to CP10/CP11 (the FPU) before the first floating-point instruction; the
       barriers make the change visible to the instructions after it. */
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    (void)main();
    for (;;) {
    }
}

typedef void (*cm_vector)(void);

/* Core exceptions only: the images here enable no peripheral interrupt. */
__attribute__((section(".isr_vector"), used)) static const cm_vector vectors[16] = {
    (cm_vector)(uintptr_t)_estack, /* initial stack pointer */
    Reset_Handler,
    Default_Handler, /* NMI */
    Default_Handler, /* HardFault */
    Default_Handler, /* MemManage (M3 and up) */
    Default_Handler, /* BusFault */
    Default_Handler, /* UsageFault */
    0, 0, 0, 0,      /* reserved */
    Default_Handler, /* SVCall */
    Default_Handler, /* DebugMonitor */
    0,               /* reserved */
    Default_Handler, /* PendSV */
    SysTick_Handler,
};
