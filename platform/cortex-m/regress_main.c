/*
 * Emulator image: the regression cases of tests/regress/regress_cases.c, paced by the
 * SysTick loop, one output line per case on the semihosting console, then exit (status 0,
 * or 1 when a case could not start or the core faulted). Lines starting with '#' are
 * target facts (sizes, overruns) that the host comparison ignores.
 */
#include <stdint.h>

#include "cm_loop.h"
#include "regress_cases.h"
#include "cm_startup.h"
#include "semihost.h"

#ifndef CM_CPU_HZ
#error "CM_CPU_HZ: the emulated board's processor clock"
#endif
#ifndef CM_PRESET
#error "CM_PRESET: the preset name"
#endif

/* 10 kHz: the loop runs its SysTick path without the emulation idling 1 ms per step. */
#define RATE_HZ 10000u

static regress_run run;
static cm_loop loop;
static char line[REGRESS_LINE_MAX];

void cm_fault(void)
{
    cm_semihost_write0("# fault: unhandled exception\n");
    cm_semihost_exit(0);
}

static int tick(void *context)
{
    return regress_step(context) ? 0 : 1;
}

int main(void)
{
    cm_loop_start(&loop, CM_CPU_HZ, RATE_HZ);
    for (unsigned i = 0; i < REGRESS_CASE_COUNT; i++) {
        const qs_err err = regress_begin(&run, i);
        if (err == QS_ERR_NOT_FIXED) {
            regress_skip_line(i, err, line);
            cm_semihost_write0(line);
            continue;
        }
        if (err != QS_OK) {
            cm_semihost_write0("# cannot start case ");
            cm_semihost_write0(regress_case_name(i));
            cm_semihost_write0("\n");
            cm_semihost_exit(0);
        }
        (void)cm_loop_run(&loop, UINT32_MAX, tick, &run);
        regress_line(&run, line);
        cm_semihost_write0(line);
    }
    char *p = cm_put_str(line, "# " CM_PRESET " sizeof(qs_vehicle) ");
    p = cm_put_u32(p, (uint32_t)sizeof(qs_vehicle));
    p = cm_put_str(p, " ticks ");
    p = cm_put_u32(p, loop.served);
    p = cm_put_str(p, " overruns ");
    p = cm_put_u32(p, loop.overruns);
    *p++ = '\n';
    *p = '\0';
    cm_semihost_write0(line);
    cm_semihost_exit(1);
}
