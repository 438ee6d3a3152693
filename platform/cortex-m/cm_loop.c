#include "cm_loop.h"

#include "cm_systick.h"

void cm_loop_start(cm_loop *loop, uint32_t cpu_hz, uint32_t rate_hz)
{
    loop->served = 0;
    loop->overruns = 0;
    cm_systick_start(cpu_hz / rate_hz - 1u);
}

/* Sleep until more than `served` ticks have elapsed. Interrupts are masked around the
   check so that a tick arriving between the check and WFI still wakes it (WFI wakes on
   a pending interrupt even with PRIMASK set; the handler runs after cpsie). */
static void wait_for_tick(uint32_t served)
{
    for (;;) {
        __asm__ volatile("cpsid i" ::: "memory");
        if (cm_systick_reloads() > served) {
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
        if (cm_systick_reloads() > loop->served + 1u)
            loop->overruns++;
        const int rc = fn(context);
        loop->served++;
        if (rc != 0)
            return rc;
    }
    return 0;
}
