#include "cm_loop.h"

#include "cm_systick.h"

void cm_loop_start(cm_loop *loop, uint32_t cpu_hz, uint32_t rate_hz)
{
    loop->served = 0;
    loop->overruns = 0;
    cm_systick_start(cpu_hz / rate_hz - 1u);
}

/* Ticks of count since served, modulo 2^32: both counters wrap (after 49.7 days at 1 kHz),
   and a plain comparison would then wait forever. */
static int32_t ticks_after(uint32_t count, uint32_t served)
{
    return (int32_t)(count - served);
}

/* Sleep until more than `served` ticks have elapsed. Interrupts are masked around the
   check so that a tick arriving between the check and WFI still wakes it (WFI wakes on
   a pending interrupt even with PRIMASK set; the handler runs after cpsie). */
static void wait_for_tick(uint32_t served)
{
    for (;;) {
        __asm__ volatile("cpsid i" ::: "memory");
        if (ticks_after(cm_systick_reloads(), served) > 0) {
            __asm__ volatile("cpsie i" ::: "memory");
            return;
        }
        __asm__ volatile("wfi\n\tcpsie i" ::: "memory");
    }
}

int cm_loop_run(cm_loop *loop, uint32_t max_ticks, cm_tick_fn fn, void *context)
{
    for (uint32_t n = 0; n < max_ticks; n++) {
        wait_for_tick(loop->served);
        if (ticks_after(cm_systick_reloads(), loop->served) > 1)
            loop->overruns++;
        const int rc = fn(context);
        loop->served++;
        if (rc != 0)
            return rc;
    }
    return 0;
}
