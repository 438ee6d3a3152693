/*
 * SysTick, the Cortex-M core timer (every M0+/M3/M4/M7 here has one): a 24-bit down
 * counter clocked by the processor clock, reloaded from RVR when it reaches 0, raising the
 * SysTick exception on each reload. The handler here counts reloads so that time can be
 * read as a 64-bit cycle count despite the 24-bit wrap.
 */
#ifndef CM_SYSTICK_H
#define CM_SYSTICK_H

#include <stdint.h>

/*
 * Start SysTick on the processor clock with period reload + 1 cycles (reload 1..0xFFFFFF)
 * and its interrupt enabled; resets the reload count.
 */
void cm_systick_start(uint32_t reload);

/* Reloads since cm_systick_start (incremented by the SysTick handler). */
uint32_t cm_systick_reloads(void);

/*
 * Processor cycles since cm_systick_start: reloads * (reload + 1) + cycles into the current
 * period. Consistent (monotonic) when interrupts are enabled; call from thread mode.
 */
uint64_t cm_systick_cycles(void);

/* The SysTick exception handler (installed in the vector table by startup.c). */
void SysTick_Handler(void);

#endif /* CM_SYSTICK_H */
