/*
 * The paper model in fixed point (qs/model_paper_q.h) against the floating-point one:
 *   - term by term: f(x) of both at the same (quantized) states, random over the envelope,
 *     on paper-table1, x500 and crazyflie, each derivative within a bound written from its
 *     format's last place;
 *   - every paper regression case (tests/regress), 10 s at 1 kHz with the commands the
 *     floating-point run gives its model: attitude within 1 mrad, position within 1 cm,
 *     rotor speeds within 0.1 % (the bounds), the worst of each printed;
 *   - saturation: a command that takes the roll acceleration past its format sets the
 *     sticky flag at that step, the rate stops at its format's end and never wraps.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qs/model_paper_q.h"
#include "qs/vehicle.h"
#include "qs_test.h"
#include "regress/regress_cases.h"

#define PI 3.14159265358979323846

/* The tests' own generator (no rand()): a 64-bit LCG, uniform in [lo, hi). */
static uint64_t lcg = 0x9e3779b97f4a7c15u;
static double uniform(double lo, double hi)
{
    lcg = lcg * 6364136223846793005u + 1442695040888963407u;
    return lo + (hi - lo) * (double)(lcg >> 11) * 0x1p-53;
}

/* A fixed-point derivative in SI: the group's format (model_paper_q.h). */
static double k_si(int i, int32_t k)
{
    if (i >= QS_PAPER_OMEGA1)
        return ldexp((double)k, -QS_PQ_DOMEGA_FRAC);
    switch (i) {
    case QS_PAPER_X: case QS_PAPER_Y: case QS_PAPER_Z:
        return ldexp((double)k, -QS_PQ_VEL_FRAC);
    case QS_PAPER_VX: case QS_PAPER_VY: case QS_PAPER_VZ:
        return ldexp((double)k, -QS_PQ_DV_FRAC);
    case QS_PAPER_PHI: case QS_PAPER_THETA: case QS_PAPER_PSI:
        return ldexp((double)k, -QS_PQ_RATE_FRAC);
    default:
        return ldexp((double)k, -QS_PQ_DRATE_FRAC);
    }
}

static void test_terms(const char *preset)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset(preset, &p), QS_OK);
    p.motor_tau_up_s = QS_K(0.03);
    p.motor_tau_down_s = QS_K(0.05);
    qs_frame f;
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &p, &f), QS_OK);
    qs_paper_model fm;
    QS_CHECK_INT(qs_paper_init(&fm, &p, &f), QS_OK);
    qs_rotor_lag lag;
    QS_CHECK_INT(qs_rotor_lag_init(&lag, &p), QS_OK);
    static qs_paper_q q;
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 0.001), QS_OK);
    const double wmax = (double)p.omega_max_rad_s;
    /* 2000 deg/s; paper-table1's Euler coupling (kx = -90) would take two such rates to
       110,000 rad/s^2, past the format's 16384: a third of them there. */
    const double rate_max = strcmp(preset, "paper-table1") == 0 ? 12.0 : 34.9;
    double worst[5] = { 0 }; /* dpos, dvel, dangle, drate, domega: |error| */
    for (int n = 0; n < 5000; n++) {
        double x[QS_PAPER_NX], cmd[QS_ROTOR_COUNT];
        for (int i = 0; i < 3; i++) {
            x[QS_PAPER_X + 2 * i] = uniform(-500, 500);
            x[QS_PAPER_VX + 2 * i] = uniform(-50, 50);
            x[QS_PAPER_PHI + 2 * i] = uniform(-PI, PI);
            x[QS_PAPER_DPHI + 2 * i] = uniform(-rate_max, rate_max);
        }
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            x[QS_PAPER_OMEGA1 + j] = uniform(0, wmax);
            cmd[j] = uniform(0, wmax);
        }
        qs_paper_q_set_state(&q, x);
        double xq[QS_PAPER_NX];
        qs_paper_q_get_state(&q, xq); /* both at the same, representable state */
        int32_t cq[QS_ROTOR_COUNT];
        int32_t k[QS_PAPER_NX];
        qs_scalar xs[QS_PAPER_NX], cs[QS_ROTOR_COUNT], kd[QS_PAPER_NX];
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            cq[j] = qs_paper_q_omega(cmd[j], &q.status);
            cs[j] = (qs_scalar)ldexp((double)cq[j], -QS_PQ_OMEGA_FRAC);
        }
        for (int i = 0; i < QS_PAPER_NX; i++)
            xs[i] = (qs_scalar)xq[i];
        qs_paper_q_deriv(&q, q.x, cq, k);
        qs_rotor_input in;
        qs_rotor_lag_prepare(&lag, &xs[QS_PAPER_OMEGA1], cs, &in);
        qs_paper_deriv(&fm, xs, &in, kd);
        for (int i = 0; i < QS_PAPER_NX; i++) {
            const int g = i >= QS_PAPER_OMEGA1 ? 4 : i < QS_PAPER_PHI ? (i % 2) : 2 + (i % 2);
            const double e = fabs(k_si(i, k[i]) - (double)kd[i]);
            if (e > worst[g])
                worst[g] = e;
        }
    }
    QS_CHECK(q.status.saturated == 0);
    printf("%-12s worst |f_q - f|: dpos %.2g m/s, dvel %.2g m/s^2, dangle %.2g rad/s, drate "
           "%.2g rad/s^2, domega %.2g rad/s^2\n",
           preset, worst[0], worst[1], worst[2], worst[3], worst[4]);
    /* The bounds: each derivative's own last place (dv Q11.20 rounded twice on its way
       through (U1/M) sin(theta), 2 x 4.8e-7; domega Q20.11, 2.4e-4), sin/cos to theirs
       (2^-30) of accelerations up to 60 m/s^2; the constants' 28 bits (2^-29 relative) of
       paper-table1's Euler term, |kx| 90 by two 12 rad/s rates, 13,000 rad/s^2 (the rates'
       derivative is kept in Q23.40 by the step, given here in Q15.16: 7.6e-6), and of the
       lag's (cmd - omega) / tau, up to 1.4e5 rad/s^2 (2.6e-4); and a float build's own
       rounding (6e-8 relative) of the same. */
#if QS_SCALAR_FLOAT
    const double fl = 1.0;
#else
    const double fl = 0.0;
#endif
    QS_CHECK(worst[0] <= ldexp(1, -QS_PQ_VEL_FRAC) + fl * 4e-6);
    QS_CHECK(worst[1] <= 2e-6 + fl * 2e-5);
    QS_CHECK(worst[2] <= ldexp(1, -QS_PQ_RATE_FRAC) + fl * 4e-6);
    QS_CHECK(worst[3] <= 3e-5 + fl * 4e-3);
    QS_CHECK(worst[4] <= 6e-4 + fl * 2e-2);
}

/* An angle's difference, wrapped into (-pi, pi]. */
static double wrap(double a)
{
    a = fmod(a, 2 * PI);
    if (a > PI)
        a -= 2 * PI;
    if (a <= -PI)
        a += 2 * PI;
    return a;
}

static void test_regress(void)
{
    static regress_run r;
    static qs_paper_q q;
    for (unsigned c = 0; c < REGRESS_CASE_COUNT; c++) {
        QS_CHECK_INT(regress_begin(&r, c), QS_OK);
        if (r.vehicle.model != QS_MODEL_PAPER)
            continue;
        qs_params p;
        QS_CHECK_INT(qs_params_preset("paper-table1", &p), QS_OK);
        qs_frame f;
        QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &p, &f), QS_OK);
        QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 1e-6 * r.dt_us), QS_OK);
        double x[QS_PAPER_NX];
        for (int i = 0; i < QS_PAPER_NX; i++)
            x[i] = (double)r.vehicle.x[i];
        qs_paper_q_set_state(&q, x);
        double e_att = 0, e_pos = 0, e_rot = 0;
        for (int n = 0; n < 10000; n++) {
            const qs_scalar *cmd = r.omega_cmd;
            if (r.use_loop) {
                QS_CHECK(hal_loop_tick(&r.loop) == 0);
                cmd = r.loop.omega_cmd_rad_s;
            } else {
                (void)qs_vehicle_step(&r.vehicle, cmd);
            }
            int32_t cq[QS_ROTOR_COUNT];
            for (int j = 0; j < QS_ROTOR_COUNT; j++)
                cq[j] = qs_paper_q_omega((double)cmd[j], &q.status);
            qs_paper_q_step(&q, cq);
            qs_paper_q_get_state(&q, x);
            const qs_scalar *xd = r.vehicle.x;
            for (int i = 0; i < 3; i++) {
                e_pos = fmax(e_pos, fabs(x[QS_PAPER_X + 2 * i] - (double)xd[QS_PAPER_X + 2 * i]));
                e_att = fmax(e_att, fabs(wrap(x[QS_PAPER_PHI + 2 * i] -
                                             (double)xd[QS_PAPER_PHI + 2 * i])));
            }
            for (int j = 0; j < QS_ROTOR_COUNT; j++) {
                const double wd = (double)xd[QS_PAPER_OMEGA1 + j];
                e_rot = fmax(e_rot, fabs(x[QS_PAPER_OMEGA1 + j] - wd) / fmax(wd, 1.0));
            }
        }
        printf("%-24s 10 s: worst attitude %.3g rad, position %.3g m, rotor speed %.3g "
               "(relative); saturated %s\n",
               regress_case_name(c), e_att, e_pos, e_rot, q.status.saturated ? "yes" : "no");
        QS_CHECK(e_att <= 1e-3);
        QS_CHECK(e_pos <= 1e-2);
        QS_CHECK(e_rot <= 1e-3);
        QS_CHECK(q.status.saturated == 0);
    }
}

static void test_saturation(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("paper-table1", &p), QS_OK);
    qs_frame f;
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &p, &f), QS_OK);
    static qs_paper_q q;
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 0.001), QS_OK);
    double x[QS_PAPER_NX] = { 0 };
    x[QS_PAPER_Z] = 100;
    qs_paper_q_set_state(&q, x);
    /* Rotors 4 (front-right) at full speed, 2 stopped: U2 = b l w^2 -> 14.6 N m / Ix =
       1950 rad/s^2, beyond the angular acceleration's 1024: k saturates; the roll rate
       then climbs to its format's 64 rad/s and stops there. */
    const int32_t cmd[QS_ROTOR_COUNT] = { 0, 0, 0, qs_paper_q_omega(4095, &q.status) };
    QS_CHECK(q.status.saturated == 0);
    int64_t last = 0;
    bool monotonic = true;
    for (int n = 0; n < 400; n++) {
        qs_paper_q_step(&q, cmd);
        const int64_t mag = llabs((long long)q.x[QS_PAPER_DPHI]);
        monotonic = monotonic && mag >= last;
        last = mag;
    }
    printf("saturation: flag at step %llu, roll rate %.6f rad/s after 0.4 s\n",
           (unsigned long long)q.saturated_step, ldexp((double)q.x[QS_PAPER_DPHI], -25));
    QS_CHECK(q.status.saturated != 0);
    QS_CHECK(q.saturated_step >= 1 && q.saturated_step <= 400);
    QS_CHECK(monotonic);         /* |rate| only grew: it never wrapped through zero */
    QS_CHECK(last == INT32_MAX); /* at the format's end, 64 rad/s (symmetric: -(2^31 - 1)) */
    /* The flag is sticky: a quiet step does not clear it. */
    const uint64_t first = q.saturated_step;
    const int32_t idle[QS_ROTOR_COUNT] = { 0 };
    qs_paper_q_step(&q, idle);
    QS_CHECK(q.status.saturated != 0 && q.saturated_step == first);
    /* The step's envelope: up to QS_PQ_DT_MAX_S (10 ms), down to about 60 us. */
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 0.01), QS_OK);
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 0.0101), QS_ERR_RANGE);
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 1e-4), QS_OK);
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 2e-5), QS_ERR_RANGE);
    /* A state set beyond its format saturates it at once. */
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, 0.001), QS_OK);
    x[QS_PAPER_DTHETA] = 100; /* > 64 rad/s */
    qs_paper_q_set_state(&q, x);
    QS_CHECK(q.status.saturated != 0 && q.x[QS_PAPER_DTHETA] == INT32_MAX);
}

/*
 * The backend inside a vehicle (qs_model_paper_q): its steps are the integer model's own,
 * bit for bit; v->x mirrors the integer state after every step; a state set by hand between
 * steps is taken in; and what the backend does not model is refused with QS_ERR_NOT_FIXED.
 */
static void test_vehicle_class(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("paper-table1", &p), QS_OK);
    qs_frame f;
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &p, &f), QS_OK);
    static qs_vehicle v;
    static qs_paper_q q;
    const qs_vehicle_opts opts = { .fixed = true };
    QS_CHECK_INT(qs_vehicle_init_opts(&v, QS_MODEL_PAPER, &p, &f, QS_K(0.001), &opts), QS_OK);
    QS_CHECK(v.cls == &qs_model_paper_q && v.cls->fixed && v.model == QS_MODEL_PAPER);
    QS_CHECK_INT(qs_paper_q_init(&q, &p, &f, (double)QS_K(0.001)), QS_OK);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[4] = QS_K(1.0);  /* z */
    ic[6] = QS_K(0.1);  /* phi */
    ic[11] = QS_K(0.2); /* dpsi */
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        ic[QS_IC_ROTOR1 + j] = QS_K(800.0);
    qs_vehicle_set_ic(&v, ic);
    double x[QS_PAPER_NX];
    for (int i = 0; i < QS_PAPER_NX; i++)
        x[i] = (double)ic[i];
    qs_paper_q_set_state(&q, x);
    /* Commands of every kind, the lag busy (a first-order lag on paper-table1's default),
       one NaN and one above omega_max (mended by the vehicle to 0 and omega_max). */
    const qs_scalar cmd[3][QS_ROTOR_COUNT] = { { 830, 790, 815, 800 },
                                               { 790, 830, 800, 815 },
                                               { 800, (qs_scalar)NAN, 1e6f, 805 } };
    bool same = true, mirrored = true;
    for (int n = 0; n < 600; n++) {
        const qs_scalar *c = cmd[(n / 50) % 3];
        QS_CHECK_INT(qs_vehicle_step(&v, c), QS_OK);
        int32_t cq[QS_ROTOR_COUNT];
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            const double cj = j == 2 && (n / 50) % 3 == 2 ? (double)p.omega_max_rad_s : (double)c[j];
            cq[j] = qs_paper_q_omega(cj, &q.status);
        }
        qs_paper_q_step(&q, cq);
        same = same && memcmp(q.x, v.m.q.paper.x, sizeof q.x) == 0;
        qs_paper_q_get_state(&q, x);
        for (int i = 0; i < QS_PAPER_NX; i++)
            mirrored = mirrored && v.x[i] == (qs_scalar)x[i];
    }
    QS_CHECK(same);
    QS_CHECK(mirrored);
    QS_CHECK(v.steps == 600 && v.cmd_invalid == 200 && v.cmd_clamped == 200);
    /* Set by hand: the next step starts from it (the rates zeroed here: after one step the
       roll rate is h times the roll acceleration alone, well below the rate it had). */
    const double dphi_before = (double)v.x[QS_PAPER_DPHI];
    v.x[QS_PAPER_DPHI] = 0;
    v.x[QS_PAPER_DTHETA] = 0;
    v.x[QS_PAPER_DPSI] = 0;
    for (int i = 0; i < QS_PAPER_NX; i++)
        x[i] = (double)v.x[i];
    qs_paper_q_set_state(&q, x);
    QS_CHECK_INT(qs_vehicle_step(&v, cmd[0]), QS_OK);
    int32_t cq[QS_ROTOR_COUNT];
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        cq[j] = qs_paper_q_omega((double)cmd[0][j], &q.status);
    qs_paper_q_step(&q, cq);
    QS_CHECK(memcmp(q.x, v.m.q.paper.x, sizeof q.x) == 0);
    printf("set by hand: roll rate %.6g rad/s before, %.6g after one step from 0\n",
           dphi_before, (double)v.x[QS_PAPER_DPHI]);
    QS_CHECK(fabs((double)v.x[QS_PAPER_DPHI]) < 0.5 * fabs(dphi_before));
    /* Not modelled: the rigid model (until its integer step), fault gains. */
    static qs_vehicle r;
    qs_params px;
    QS_CHECK_INT(qs_params_preset("x500", &px), QS_OK);
    qs_frame fx;
    QS_CHECK_INT(qs_frame_from_params(&px, &fx), QS_OK);
    QS_CHECK_INT(qs_vehicle_init_opts(&r, QS_MODEL_RIGID, &px, &fx, QS_K(0.001), &opts),
                 QS_ERR_NOT_FIXED);
    const qs_scalar gain[QS_ROTOR_COUNT] = { 1, 1, 0.5f, 1 };
    QS_CHECK_INT(qs_vehicle_set_rotor_gains(&v, &f, gain), QS_ERR_NOT_FIXED);
}

int main(void)
{
    test_vehicle_class();
    test_terms("paper-table1");
    test_terms("x500");
    test_terms("crazyflie");
    test_regress();
    test_saturation();
    return qs_test_finish("test_model_paper_q");
}
