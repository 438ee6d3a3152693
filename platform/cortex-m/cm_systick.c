#include "cm_systick.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u) /* control and status */
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u) /* reload value */
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u) /* current value */
#define CSR_ENABLE (1u << 0)
#define CSR_TICKINT (1u << 1)
#define CSR_CLKSOURCE_CPU (1u << 2)

/* Shared with the handler: the only mutable global of the timer, written in one place. */
static volatile uint32_t reload_count;
static uint32_t period;

void cm_systick_start(uint32_t reload)
{
    SYST_CSR = 0;
    reload &= 0xFFFFFFu;
    period = reload + 1u;
    reload_count = 0;
    SYST_RVR = reload;
    SYST_CVR = 0; /* any write clears the counter and COUNTFLAG; it reloads on the next cycle */
    SYST_CSR = CSR_ENABLE | CSR_TICKINT | CSR_CLKSOURCE_CPU;
    /* The first period starts when the counter has loaded RVR: until then CVR reads 0,
       which cm_systick_cycles would take for the end of a period. */
    while (SYST_CVR == 0) {
    }
}

uint32_t cm_systick_reloads(void)
{
    return reload_count;
}

uint64_t cm_systick_cycles(void)
{
    uint32_t r, v;
    /* A reload between the two reads of the count shows as a changed count: read again. */
    do {
        r = reload_count;
        v = SYST_CVR;
    } while (r != reload_count);
    return (uint64_t)r * period + (period - 1u - v);
}

void SysTick_Handler(void)
{
    reload_count = reload_count + 1u;
}
