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
    "The state starts tilted and rotating with unequal rotor speeds. Then the rigid model:\n"
    "ideal motors without and with the ground check (airborne), and with the lag busy.\n"
    "Last, what the divergence guard and the command check cost: the rigid step through\n"
    "qs_vehicle_step against the model's own step alone, and the guard's sum of the state\n"
    "taken again after the step. Then x500 with every physical effect off and on, and on\n"
    "with the sensors' realism (README \"Effects\").\n";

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

/* The benchmark vehicle: paper-table1, ideal motors unless lag, paper frame; the commands
   (lo: 30 rad/s below, for the busy-lag cases). */
static void bench_setup(bool lag, qs_params *p, qs_frame *f, qs_scalar cmd_hi[4],
                        qs_scalar cmd_lo[4])
{
    qs_params_preset("paper-table1", p);
    if (!lag)
        p->motor_tau_up_s = p->motor_tau_down_s = 0; /* ideal motors, as run --omega */
    qs_frame_preset(QS_FRAME_PAPER, p, f);
    for (int k = 0; k < 4; k++) {
        cmd_hi[k] = (qs_scalar)bench_omega[k];
        cmd_lo[k] = (qs_scalar)(bench_omega[k] - 30.0);
    }
}

/* Rigid model: tilted, rotating, unequal rotors, 10 m up (the ground check runs, no contact
   within the 2 s between resets). */
static void bench_rigid_state(qs_vehicle *v, bool lag)
{
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[2] = QS_K(10.0);
    ic[6] = QS_K(0.1);
    ic[7] = QS_K(-0.05);
    ic[9] = QS_K(0.3);
    ic[10] = QS_K(0.2);
    ic[11] = QS_K(0.1);
    for (int i = 0; i < 4; i++)
        ic[QS_IC_ROTOR1 + i] = (qs_scalar)(bench_omega[i] - (lag ? 20.0 : 0.0));
    qs_vehicle_set_ic(v, ic);
}

static void bench_rigid(uint64_t steps, uint64_t repeats)
{
    static const struct {
        const char *name;
        bool lag, ground;
    } cases[] = {
        { "rigid, ideal motors, no ground", false, false },
        { "rigid, ideal motors, ground on (airborne)", false, true },
        { "rigid, motor lag, command steps every 50 ms", true, true },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        qs_params p;
        qs_frame f;
        qs_scalar cmd_hi[4], cmd_lo[4];
        bench_setup(cases[c].lag, &p, &f, cmd_hi, cmd_lo);
        const uint64_t toggle = cases[c].lag ? 50 : 0;
        const qs_vehicle_opts o = { .no_ground = !cases[c].ground };
        static qs_vehicle v;
        double t[MAX_REPEATS];
        for (uint64_t r = 0; r < repeats; r++) {
            qs_vehicle_init_opts(&v, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o);
            bench_rigid_state(&v, cases[c].lag);
            qs_scalar x0[QS_STATE_MAX];
            memcpy(x0, v.x, sizeof x0);
            const double t0 = now_s();
            for (uint64_t s = 0; s < steps; s++) {
                /* Back to the start every 2 s: the unequal rotors' constant torques would
                   otherwise spin the body up without bound over a long run. */
                if (s % 2000 == 0)
                    memcpy(v.x, x0, sizeof x0);
                qs_vehicle_step(&v, toggle && (s / toggle) % 2 == 1 ? cmd_lo : cmd_hi);
            }
            t[r] = (now_s() - t0) / (double)steps * 1e9;
        }
        if (!(v.x[QS_RIGID_QW] == v.x[QS_RIGID_QW]))
            printf("# warning: the rigid state went NaN\n");
        const double m = median(t, (int)repeats);
        printf("%-44s %-7s %12" PRIu64 " %10.2f %12.0f\n", cases[c].name, QS_SCALAR_NAME, steps, m,
               1e9 / m);
    }
}

/*
 * What the vehicle's hardening costs per step (rigid model, ideal motors, no ground): the
 * same loop through qs_vehicle_step (commands checked, the guard's test of the step's sum)
 * and through the model's class step directly (neither; the sum itself is part of the
 * step), medians of interleaved repeats.
 */
static void bench_guard(uint64_t steps, uint64_t repeats)
{
    qs_params p;
    qs_frame f;
    qs_scalar cmd_hi[4], cmd_lo[4];
    bench_setup(false, &p, &f, cmd_hi, cmd_lo);
    const qs_vehicle_opts o = { .no_ground = true };
    static qs_vehicle v;
    double t[3][MAX_REPEATS];
    for (uint64_t r = 0; r < repeats; r++) {
        /* 0: qs_vehicle_step; 1: the model's step alone; 2: the same plus the guard's sum
           done again after the step, from memory. */
        for (int pass = 0; pass < 3; pass++) {
            qs_vehicle_init_opts(&v, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o);
            bench_rigid_state(&v, false);
            qs_scalar x0[QS_STATE_MAX];
            memcpy(x0, v.x, sizeof x0);
            qs_scalar sink = 0;
            uint64_t bad = 0;
            const double t0 = now_s();
            for (uint64_t s = 0; s < steps; s++) {
                if (s % 2000 == 0)
                    memcpy(v.x, x0, sizeof x0);
                if (pass == 0) {
                    (void)qs_vehicle_step(&v, cmd_hi);
                    continue;
                }
                sink += v.cls->step(&v, cmd_hi);
                if (pass == 2) {
                    const qs_scalar *x = v.x;
                    qs_scalar a = 0;
                    for (size_t i = 0; i < QS_RIGID_OMEGA1; i++)
                        a += x[i];
                    bad += !(qs_abs(a) <= QS_K(QS_GUARD_BOUND));
                }
            }
            t[pass][r] = (now_s() - t0) / (double)steps * 1e9 + 0 * (double)sink + 0 * (double)bad;
        }
    }
    const double w = median(t[0], (int)repeats), b = median(t[1], (int)repeats),
                 g = median(t[2], (int)repeats);
    printf("%-44s %-7s %12" PRIu64 " %10.2f %12.0f\n", "rigid, ideal motors, through qs_vehicle_step",
           QS_SCALAR_NAME, steps, w, 1e9 / w);
    printf("%-44s %-7s %12" PRIu64 " %10.2f %12.0f\n", "  the model's step alone (no checks)",
           QS_SCALAR_NAME, steps, b, 1e9 / b);
    printf("  command check and guard test: %.2f ns per step, %.1f %% of a step\n", w - b,
           100.0 * (w - b) / w);
    printf("  the guard's sum again, from memory after the step: %.2f ns per step, %.1f %% (in\n"
           "  the step it is taken on values still in registers)\n",
           g - b, 100.0 * (g - b) / w);
}

/* Every physical effect on (README "Effects"), as key = value over x500. */
static const struct {
    const char *key;
    double value;
} all_effects[] = {
    { "drag_lin_x_n_s_m", 0.1 },  { "drag_lin_y_n_s_m", 0.1 },    { "drag_lin_z_n_s_m", 0.1 },
    { "drag_quad_x_n_s2_m2", 0.02 }, { "drag_quad_y_n_s2_m2", 0.02 }, { "drag_quad_z_n_s2_m2", 0.02 },
    { "wind_x_m_s", 3 },          { "turb_sigma_u_m_s", 1 },      { "turb_sigma_v_m_s", 1 },
    { "turb_sigma_w_m_s", 0.5 },  { "ground_effect_radius_m", 0.127 },
    { "battery_capacity_ah", 5 }, { "battery_resistance_ohm", 0.02 },
    { "gyro_noise_density_rad_s_rthz", 8.7e-4 }, { "accel_noise_density_m_s2_rthz", 6.4e-3 },
    { "gyro_bias_walk_rad_s2_rthz", 4e-5 }, { "accel_bias_walk_m_s3_rthz", 6e-3 },
    { "gyro_range_rad_s", 34.9 }, { "accel_range_m_s2", 156.9 },
    { "vib_accel_m_s2_per_rad2_s2", 1e-6 }, { "vib_gyro_rad_s_per_rad2_s2", 3e-8 },
    { "mag_noise_t", 1e-7 },      { "gps_rate_hz", 10 },          { "gps_latency_s", 0.1 },
    { "gps_pos_noise_m", 0.5 },   { "gps_vel_noise_m_s", 0.05 },
};

/*
 * The effects' cost (rigid model, x500, motor lag busy, ground on and airborne, moving in
 * the air): every effect off (x500's rotor drag too), every effect on, and every effect on
 * with the sensors' realism updated each step (as run does); medians of interleaved
 * repeats, so the three see the same machine.
 */
static void bench_effects(uint64_t steps, uint64_t repeats)
{
    qs_params off, on;
    qs_params_preset("x500", &off);
    off.rotor_drag_n_s2_m = 0;
    qs_params_preset("x500", &on);
    for (size_t k = 0; k < sizeof all_effects / sizeof all_effects[0]; k++)
        *qs_params_field(&on, (size_t)qs_params_key_index(all_effects[k].key)) =
            (qs_scalar)all_effects[k].value;
    qs_frame f;
    qs_frame_from_params(&on, &f);
    static qs_vehicle v;
    static qs_sensors sens;
    double t[3][MAX_REPEATS];
    for (uint64_t r = 0; r < repeats; r++) {
        for (int pass = 0; pass < 3; pass++) {
            const qs_params *p = pass == 0 ? &off : &on;
            if (qs_vehicle_init(&v, QS_MODEL_RIGID, p, &f, QS_K(0.001)) != QS_OK ||
                qs_sensors_setup(&sens, p, 1, QS_K(0.001)) != QS_OK) {
                printf("# effects: the set-up failed\n");
                return;
            }
            bench_rigid_state(&v, true);
            v.x[QS_RIGID_VX] = QS_K(2.0);
            qs_scalar x0[QS_STATE_MAX];
            memcpy(x0, v.x, sizeof x0);
            const double t0 = now_s();
            for (uint64_t s = 0; s < steps; s++) {
                if (s % 2000 == 0)
                    memcpy(v.x, x0, sizeof x0);
                qs_vehicle_step(&v, (s / 50) % 2 == 1 ? (const qs_scalar[4]){ 785, 775, 782, 778 }
                                                        : (const qs_scalar[4]){ 815, 805, 812, 808 });
                if (pass == 2) {
                    qs_sensor_truth tr;
                    qs_vehicle_truth(&v, &tr);
                    qs_sensors_update(&sens, &tr);
                }
            }
            t[pass][r] = (now_s() - t0) / (double)steps * 1e9;
        }
    }
    static const char *const names[3] = { "rigid x500, lag, every effect off",
                                          "  every effect on (drag, gusts, pack...)",
                                          "  and the sensors' realism each step" };
    double m[3];
    for (int pass = 0; pass < 3; pass++) {
        m[pass] = median(t[pass], (int)repeats);
        printf("%-44s %-7s %12" PRIu64 " %10.2f %12.0f\n", names[pass], QS_SCALAR_NAME, steps,
               m[pass], 1e9 / m[pass]);
    }
    printf("  effects on / off: %.2f; with the sensors: %.2f (medians of %" PRIu64 " interleaved "
           "repeats)\n", m[1] / m[0], m[2] / m[0], repeats);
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
        qs_frame f;
        qs_scalar cmd_hi[4], cmd_lo[4];
        bench_setup(lag != 0, &p, &f, cmd_hi, cmd_lo);
        const uint64_t toggle = lag ? 50 : 0;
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
    bench_rigid(steps, repeats);
    bench_effects(steps, repeats);
    bench_guard(steps, repeats);
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}
