/*
 * quadsim bench: nanoseconds per RK4 step, median of repeats (a benchmark: it prints, it
 * asserts nothing). The plain-C libm version of the same equations runs in the same
 * process as a yardstick, so the ratio is robust against a noisy machine.
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"

static const char help[] =
    "usage: quadsim bench [--steps N] [--repeats R]\n"
    "\n"
    "Time N RK4 steps (default 1000000) R times (default 7) for each model of this build\n"
    "(scalar " QS_SCALAR_NAME ") and for a plain-C libm version of the paper model, and print\n"
    "the median nanoseconds per step and steps per second. The state starts tilted and\n"
    "rotating with unequal rotor speeds, so no branch is trivially predicted.\n";

#define CMD "bench"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#define MAX_REPEATS 101

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static const double bench_omega[4] = { 815.0, 805.0, 812.0, 808.0 };

static void bench_init_state(qs_scalar *x)
{
    x[QS_PAPER_PHI] = QS_K(0.1);
    x[QS_PAPER_DPHI] = QS_K(0.3);
    x[QS_PAPER_THETA] = QS_K(-0.05);
    x[QS_PAPER_DTHETA] = QS_K(0.2);
    x[QS_PAPER_DPSI] = QS_K(0.1);
    for (int i = 0; i < 4; i++)
        x[QS_PAPER_OMEGA1 + i] = (qs_scalar)(bench_omega[i] - 20.0);
}

int cmd_bench(int argc, char **argv)
{
    uint64_t steps = 1000000, repeats = 7;
    int i = 1;
    while (i < argc) {
        const char *value;
        bool missing;
        if (cli_is_help(argv[i])) {
            fputs(help, stdout);
            return CLI_EXIT_OK;
        }
        if (cli_opt_value(argc, argv, &i, "--steps", &value, &missing)) {
            if (missing)
                return cli_fail(CMD, "--steps needs a value");
            if (cli_parse_u64(value, 1, UINT64_C(1) << 40, &steps) != 0)
                return cli_fail(CMD, "--steps: '%s' is not a whole number >= 1", value);
        } else if (cli_opt_value(argc, argv, &i, "--repeats", &value, &missing)) {
            if (missing)
                return cli_fail(CMD, "--repeats needs a value");
            if (cli_parse_u64(value, 1, MAX_REPEATS, &repeats) != 0)
                return cli_fail(CMD, "--repeats: '%s' is not a whole number 1..%d", value,
                                MAX_REPEATS);
        } else {
            return cli_fail(CMD, "unknown option '%s' (see quadsim bench --help)", argv[i]);
        }
    }

    qs_params p;
    qs_params_preset("paper-table1", &p);
    qs_frame f;
    qs_frame_preset(QS_FRAME_PAPER, &p, &f);
    qs_scalar cmd[4];
    for (int k = 0; k < 4; k++)
        cmd[k] = (qs_scalar)bench_omega[k];

    double t_model[MAX_REPEATS], t_plain[MAX_REPEATS];
    static qs_vehicle v;
    double xb[16];
    for (uint64_t r = 0; r < repeats; r++) {
        qs_vehicle_init(&v, QS_MODEL_PAPER, &p, &f, QS_K(0.001));
        bench_init_state(v.x);
        double t0 = now_s();
        for (uint64_t s = 0; s < steps; s++)
            qs_vehicle_step(&v, cmd);
        t_model[r] = (now_s() - t0) / (double)steps * 1e9;

        qs_scalar x0[QS_STATE_MAX] = { 0 };
        bench_init_state(x0);
        for (int k = 0; k < 16; k++)
            xb[k] = (double)x0[k];
        t0 = now_s();
        baseline_paper_run(&p, bench_omega, 0.001, steps, xb);
        t_plain[r] = (now_s() - t0) / (double)steps * 1e9;
    }
    /* The two must integrate the same thing: print how far apart they end up. */
    double max_diff = 0;
    for (int k = 0; k < 16; k++) {
        double d = fabs(xb[k] - (double)v.x[k]) / (1.0 + fabs(xb[k]));
        max_diff = d > max_diff ? d : max_diff;
    }
    const double m = median(t_model, (int)repeats), b = median(t_plain, (int)repeats);
    printf("%-34s %-7s %12s %14s %14s\n", "case", "scalar", "steps", "ns/step", "steps/s");
    printf("%-34s %-7s %12" PRIu64 " %14.2f %14.0f\n", "paper model (qs_vehicle_step)",
           QS_SCALAR_NAME, steps, m, 1e9 / m);
    printf("%-34s %-7s %12" PRIu64 " %14.2f %14.0f\n", "plain C + libm, same equations",
           "double", steps, b, 1e9 / b);
    printf("ratio model/plain %.3f (median of %" PRIu64 " repeats; final states agree to %.1e)\n",
           m / b, repeats, max_diff);
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}
