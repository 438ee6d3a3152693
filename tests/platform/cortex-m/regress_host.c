/*
 * The host side of the emulated comparison: the regression cases of
 * tests/regress/regress_cases.c, compiled for the host, one line per case on stdout
 * (the same lines the Cortex-M images print; emulated.cmake compares them).
 */
#include <stdio.h>

#include "regress_cases.h"

int main(void)
{
    static regress_run run; /* large: static keeps it off the stack */
    static char line[REGRESS_LINE_MAX];
    for (unsigned i = 0; i < REGRESS_CASE_COUNT; i++) {
        qs_err err = regress_begin(&run, i);
        if (err == QS_ERR_NOT_FIXED) {
            regress_skip_line(i, err, line);
            fputs(line, stdout);
            continue;
        }
        if (err != QS_OK) {
            fprintf(stderr, "regress_host: cannot start case %s: %s\n", regress_case_name(i),
                    qs_strerror(err));
            return 1;
        }
        while (regress_step(&run)) {
        }
        regress_line(&run, line);
        fputs(line, stdout);
    }
    return ferror(stdout) ? 1 : 0;
}
