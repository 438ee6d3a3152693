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
    "Time N RK4 steps (default 1000000) R times (default 7) of the paper model (scalar\n"
    QS_SCALAR_NAME ") and of a plain-C libm version of the same equations, and print the\n"
    "median nanoseconds per step and steps per second: once with ideal motors (as run\n"
    "--omega), once with the motor lag busy (the command steps by 30 rad/s every 50 ms).\n"
    "The state starts tilted and rotating with unequal rotor speeds.\n";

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

/* Tilted, rotating; rotors at their command (ideal) or 20 rad/s below it (lag). */
static void bench_init_state(qs_scalar *x, bool lag)
{
    x[QS_PAPER_PHI] = QS_K(0.1);
    x[QS_PAPER_DPHI] = QS_K(0.3);
    x[QS_PAPER_THETA] = QS_K(-0.05);
    x[QS_PAPER_DTHETA] = QS_K(0.2);
    x[QS_PAPER_DPSI] = QS_K(0.1);
    for (int i = 0; i < 4; i++)
        x[QS_PAPER_OMEGA1 + i] = (qs_scalar)(bench_omega[i] - (lag ? 20.0 : 0.0));
}

int cmd_bench(int argc, char **argv)
{
    uint64_t steps = 1000000, repeats = 7;
    const char *steps_s = NULL, *repeats_s = NULL;
    bool done;
    const cli_option opts[] = { { "--steps", &steps_s, NULL }, { "--repeats", &repeats_s, NULL } };
    int rc = cli_parse_options(CMD, argc, argv, opts, 2, help, &done);
    if (rc != 0 || done)
        return rc;
    if (steps_s != NULL && cli_parse_u64(steps_s, 1, UINT64_C(1) << 40, &steps) != 0)
        return cli_fail(CMD, "--steps: '%s' is not a whole number >= 1", steps_s);
    if (repeats_s != NULL && cli_parse_u64(repeats_s, 1, MAX_REPEATS, &repeats) != 0)
        return cli_fail(CMD, "--repeats: '%s' is not a whole number 1..%d", repeats_s, MAX_REPEATS);

    printf("%-44s %-7s %12s %10s %12s\n", "case", "scalar", "steps", "ns/step", "steps/s");
    for (int lag = 0; lag <= 1; lag++) {
        qs_params p;
        qs_params_preset("paper-table1", &p);
        if (!lag)
            p.motor_tau_up_s = p.motor_tau_down_s = 0; /* ideal motors, as run --omega */
        const uint64_t toggle = lag ? 50 : 0;
        qs_frame f;
        qs_frame_preset(QS_FRAME_PAPER, &p, &f);
        qs_scalar cmd_hi[4], cmd_lo[4];
        for (int k = 0; k < 4; k++) {
            cmd_hi[k] = (qs_scalar)bench_omega[k];
            cmd_lo[k] = (qs_scalar)(bench_omega[k] - 30.0);
        }
        double t_model[MAX_REPEATS], t_plain[MAX_REPEATS], xb[16];
        static qs_vehicle v;
        for (uint64_t r = 0; r <= repeats; r++) {
            /* Pass 0 is a short run that checks both integrate the same thing. */
            const uint64_t n = r == 0 ? 2000 : steps;
            qs_vehicle_init(&v, QS_MODEL_PAPER, &p, &f, QS_K(0.001));
            bench_init_state(v.x, lag != 0);
            double t0 = now_s();
            for (uint64_t s = 0; s < n; s++)
                qs_vehicle_step(&v, toggle && (s / toggle) % 2 == 1 ? cmd_lo : cmd_hi);
            const double t_m = (now_s() - t0) / (double)n * 1e9;

            qs_scalar x0[QS_STATE_MAX] = { 0 };
            bench_init_state(x0, lag != 0);
            for (int k = 0; k < 16; k++)
                xb[k] = (double)x0[k];
            t0 = now_s();
            baseline_paper_run(&p, bench_omega, 0.001, n, toggle, xb);
            const double t_p = (now_s() - t0) / (double)n * 1e9;
            if (r == 0) {
                double max_diff = 0;
                for (int k = 0; k < 16; k++)
                    max_diff = fmax(max_diff, fabs(xb[k] - (double)v.x[k]) / (1.0 + fabs(xb[k])));
                printf("# %s: model and plain C agree to %.1e (relative) after 2 s\n",
                       lag ? "motor lag" : "ideal motors", max_diff);
                continue;
            }
            t_model[r - 1] = t_m;
            t_plain[r - 1] = t_p;
        }
        const double m = median(t_model, (int)repeats), b = median(t_plain, (int)repeats);
        const char *name = lag ? "paper, motor lag, command steps every 50 ms"
                               : "paper, ideal motors (run --omega)";
        printf("%-44s %-7s %12" PRIu64 " %10.2f %12.0f\n", name, QS_SCALAR_NAME, steps, m, 1e9 / m);
        printf("%-44s %-7s %12" PRIu64 " %10.2f %12.0f\n", "  plain C + libm, same equations", "double",
               steps, b, 1e9 / b);
        printf("  ratio %.3f (median of %" PRIu64 " repeats)\n", m / b, repeats);
    }
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}
