/*
 * The firmware-style fixed-step loop on a Cortex-M: SysTick interrupts at the step rate,
 * and the thread-mode loop serves each tick once, in order:
 *
 *   wait for tick k (WFI) -> tick function (for a vehicle: hal_loop_tick, i.e. read the
 *   pulse inputs through the HAL -> ESC decode -> RK4 step -> publish)
 *
 * A step that takes longer than a period is counted as an overrun and the loop catches up
 * (ticks are never dropped), so the simulated time t_k = k dt stays exact: what the model
 * computes depends only on k, never on how long a step took.
 */
#ifndef CM_LOOP_H
#define CM_LOOP_H

#include <stdint.h>

/* The work of one tick: 0 to go on, nonzero to end cm_loop_run with that value. */
typedef int (*cm_tick_fn)(void *context);

typedef struct cm_loop {
    uint32_t served;   /* ticks served since cm_loop_start (k of the next one is this) */
    uint32_t overruns; /* ticks that were already due when the previous one finished */
} cm_loop;

/*
 * Start SysTick at rate_hz ticks per second from a cpu_hz processor clock
 * (cpu_hz / rate_hz - 1 must be 1..0xFFFFFF) and reset the counts.
 */
void cm_loop_start(cm_loop *loop, uint32_t cpu_hz, uint32_t rate_hz);

/*
 * Serve up to max_ticks ticks with fn(context), sleeping (WFI) until each is due. Returns
 * the first nonzero value fn returned, or 0 after max_ticks.
 */
int cm_loop_run(cm_loop *loop, uint32_t max_ticks, cm_tick_fn fn, void *context);

#endif /* CM_LOOP_H */
