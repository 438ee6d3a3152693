/*
 * The rigid model in fixed point (qs/model_rigid_q.h) against the floating-point one:
 *   - the M0's product from 16-bit parts equals the 64-bit product, bit for bit, on edge
 *     and random inputs;
 *   - term by term: f(x) of both at the same (quantized) states over the envelope, on
 *     paper-table1, x500 and crazyflie, in free flight and on the ground, each derivative
 *     within a bound written from its format's last place;
 *   - full runs, 10 s at 1 kHz, fixed against qs_rigid_step with the same (quantized)
 *     commands: takeoff, hover, landing on the ground with the lag and with ideal motors,
 *     and free-flight tumbles: attitude within 1 mrad, position within 1 cm, rotor speeds
 *     within 0.1 %, the worst of each printed;
 *   - saturation: the roll rate driven past 64 rad/s sets the sticky flag, stops at the
 *     format's end and never wraps;
 *   - the refusals at init of what is out of scope (QS_ERR_RANGE);
 *   - the specific force against qs_rigid_specific_force.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qs/model_rigid_q.h"
#include "qs/quat.h"
#include "qs/rk4.h"
#include "qs_test.h"

#define PI 3.14159265358979323846

#if QS_SCALAR_FLOAT
static const double fl = 1.0; /* a float build's own rounding enters every comparison */
#else
static const double fl = 0.0;
#endif

/* The tests' own generator (no rand()): a 64-bit LCG, uniform in [lo, hi). */
static uint64_t lcg = 0x9e3779b97f4a7c15u;
static uint64_t next64(void)
{
    lcg = lcg * 6364136223846793005u + 1442695040888963407u;
    return lcg;
}
static double uniform(double lo, double hi)
{
    return lo + (hi - lo) * (double)(next64() >> 11) * 0x1p-53;
}

/* The ARMv6-M assembly's algorithm (qs_rq_smul64_m0), step for step in C: signed halves,
   the middle products added as (m >> 16, m << 16) with the carry. */
static int64_t mul_halves(int32_t a, int32_t b)
{
    const uint32_t al = (uint32_t)a & 0xffffu, bl = (uint32_t)b & 0xffffu;
    const int32_t ah = a >> 16, bh = b >> 16;
    const int32_t m2 = (int32_t)(al * (uint32_t)bh); /* muls: the low 32 bits */
    uint32_t hi = (uint32_t)(ah * bh);
    const int32_t m1 = (int32_t)((uint32_t)ah * bl);
    uint32_t lo = al * bl;
    uint32_t t = (uint32_t)m1 << 16;
    lo += t;
    hi += (uint32_t)(m1 >> 16) + (lo < t ? 1u : 0u);
    t = (uint32_t)m2 << 16;
    lo += t;
    hi += (uint32_t)(m2 >> 16) + (lo < t ? 1u : 0u);
    return (int64_t)(((uint64_t)hi << 32) | lo);
}

static void test_mul16(void)
{
    static const int32_t edge[] = { 0, 1, -1, 2, -2, 0x7fff, -0x7fff, 0x8000, -0x8000, 0xffff,
                                    -0xffff, 0x10000, -0x10000, 0x10001, -0x10001,
                                    0x7fff8000, -0x7fff8000, 0x12345678, -0x12345678,
                                    INT32_MAX, -INT32_MAX, INT32_MIN, INT32_MAX - 1,
                                    INT32_MIN + 1, 0x40000000, -0x40000000 };
    const size_t n = sizeof edge / sizeof edge[0];
    long bad = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            bad += (qs_rq_smul64_16(edge[i], edge[j]) != (int64_t)edge[i] * edge[j]) +
                   (mul_halves(edge[i], edge[j]) != (int64_t)edge[i] * edge[j]);
    for (int k = 0; k < 2000000; k++) {
        const uint64_t r = next64();
        /* every other pair of small magnitude: the carries between halves */
        const int32_t a = (int32_t)(uint32_t)(r >> 32) >> (k & 1 ? (int)(r & 15u) : 0);
        const int32_t b = (int32_t)(uint32_t)r >> (k & 1 ? (int)((r >> 4) & 15u) : 0);
        bad += (qs_rq_smul64_16(a, b) != (int64_t)a * b) + (mul_halves(a, b) != (int64_t)a * b);
    }
    printf("mul16: %ld mismatches against the 64-bit product (both 16-bit forms)\n", bad);
    QS_CHECK(bad == 0);
}

static void preset(const char *name, qs_params *p, qs_frame *f)
{
    QS_CHECK_INT(qs_params_preset(name, p), QS_OK);
    p->rotor_drag_n_s2_m = 0; /* out of scope here */
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, p, f), QS_OK);
}

/* A random unit quaternion (any attitude). */
static void random_quat(double q[4])
{
    double n = 0;
    do {
        n = 0;
        for (int i = 0; i < 4; i++) {
            q[i] = uniform(-1, 1);
            n += q[i] * q[i];
        }
    } while (n < 0.01 || n > 1);
    for (int i = 0; i < 4; i++)
        q[i] /= sqrt(n);
}

static double k_si(int i, int32_t k)
{
    if (i < QS_RIGID_VX)
        return ldexp(k, -QS_RQ_VEL_FRAC);
    if (i < QS_RIGID_QW)
        return ldexp(k, -QS_RQ_ACC_FRAC);
    if (i < QS_RIGID_P)
        return ldexp(k, -QS_RQ_DQUAT_FRAC);
    if (i < QS_RIGID_OMEGA1)
        return ldexp(k, -QS_RQ_DRATE_FRAC);
    return ldexp(k, -QS_RQ_DOMEGA_FRAC);
}

static int group(int i)
{
    return i < QS_RIGID_VX ? 0 : i < QS_RIGID_QW ? 1 : i < QS_RIGID_P ? 2 : i < QS_RIGID_OMEGA1 ? 3 : 4;
}

/* The lowest gear point's height (m) at x. */
static double lowest(const qs_rigid_model *fm, const double *x)
{
    qs_scalar qv[4], r[3][3];
    for (int i = 0; i < 4; i++)
        qv[i] = (qs_scalar)x[QS_RIGID_QW + i];
    qs_quat_to_matrix(qv, r);
    double z = 1e9;
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        const qs_scalar *g = fm->gear_m[i];
        z = fmin(z, x[QS_RIGID_Z] + (double)(r[2][0] * g[0] + r[2][1] * g[1] + r[2][2] * g[2]));
    }
    return z;
}

/* asym: one rotor's J and b changed, the general (unsymmetric) mixer and momentum rows */
static void test_terms(const char *name, bool ground, bool asym)
{
    qs_params p;
    qs_frame f;
    preset(name, &p, &f);
    if (asym) {
        f.rotor[2].inertia_kg_m2 *= QS_K(1.5);
        f.rotor[1].thrust_coeff_n_s2 *= QS_K(0.9);
    }
    p.motor_tau_up_s = QS_K(0.03);
    p.motor_tau_down_s = QS_K(0.05);
    static qs_rigid_model fm;
    QS_CHECK_INT(qs_rigid_init(&fm, &p, &f, ground), QS_OK);
    qs_rotor_lag lag;
    QS_CHECK_INT(qs_rotor_lag_init(&lag, &p), QS_OK);
    static qs_rigid_q q;
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, ground, 0.001), QS_OK);
    QS_CHECK(q.sym == !asym);
    const double wmax = (double)p.omega_max_rad_s;
    /* 2000 deg/s; paper-table1's Euler coupling (kx = -90) takes two such rates past the
       angular acceleration's 32768 rad/s^2: its own 12 rad/s (qs/model_rigid_q.h) */
    const double rate_max = strcmp(name, "paper-table1") == 0 ? 12.0 : 34.9;
    double worst[5] = { 0 };
    int touching = 0;
    for (int n = 0; n < 20000; n++) {
        double x[QS_RIGID_NX], cmd[QS_ROTOR_COUNT];
        for (int i = 0; i < 3; i++) {
            x[QS_RIGID_X + i] = uniform(-500, 500);
            x[QS_RIGID_VX + i] = uniform(-50, 50);
            x[QS_RIGID_P + i] = uniform(-rate_max, rate_max);
        }
        if (ground) {
            /* the gear within the contact's envelope: 2 cm deep, 2 m/s */
            x[QS_RIGID_Z] = uniform(-0.02, (double)p.gear_z_m + 0.03);
            for (int i = 0; i < 3; i++) {
                x[QS_RIGID_VX + i] = uniform(-1, 1);
                x[QS_RIGID_P + i] = uniform(-5, 5);
            }
        }
        random_quat(&x[QS_RIGID_QW]);
        if (ground && n % 2 == 0) { /* near level half of the time: most points down */
            x[QS_RIGID_QW] = 1;
            for (int i = 1; i < 4; i++)
                x[QS_RIGID_QW + i] = uniform(-0.05, 0.05);
            x[QS_RIGID_Z] = uniform(-0.01, (double)p.gear_z_m + 0.01);
        }
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            x[QS_RIGID_OMEGA1 + j] = uniform(0, wmax);
            cmd[j] = uniform(0, wmax);
        }
        if (ground && lowest(&fm, x) < -0.02) {
            n--; /* deeper than 2 cm: outside the envelope, drawn again */
            continue;
        }
        qs_rigid_q_set_state(&q, x);
        double xq[QS_RIGID_NX];
        qs_rigid_q_get_state(&q, xq); /* both at the same representable state */
        int32_t cq[QS_ROTOR_COUNT], k[QS_RIGID_NX];
        qs_scalar xs[QS_RIGID_NX], cs[QS_ROTOR_COUNT], kd[QS_RIGID_NX];
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            cq[j] = qs_rigid_q_omega(cmd[j], &q.status);
            cs[j] = (qs_scalar)ldexp((double)cq[j], -QS_RQ_OMEGA_FRAC);
        }
        for (int i = 0; i < QS_RIGID_NX; i++)
            xs[i] = (qs_scalar)xq[i];
        qs_rigid_q_deriv(&q, q.x, cq, k);
        qs_rotor_input in;
        qs_rotor_lag_prepare(&lag, &xs[QS_RIGID_OMEGA1], cs, &in);
        qs_rigid_deriv(&fm, xs, &in, kd);
        qs_scalar fs[3];
        qs_rigid_specific_force(&fm, NULL, xs, fs);
        double fq[3];
        qs_rigid_q_specific_force(&q, fq);
        double ef = 0;
        for (int a = 0; a < 3; a++)
            ef = fmax(ef, fabs(fq[a] - (double)fs[a]));
        double ek[QS_RIGID_NX];
        for (int i = 0; i < QS_RIGID_NX; i++) {
            ek[i] = fabs(k_si(i, k[i]) - (double)kd[i]);
            const int g = group(i);
            worst[g] = fmax(worst[g], ek[i]);
        }
        /* the contact's force through the accelerometer: as the acceleration's bound */
        worst[1] = fmax(worst[1], ef);
        touching += ground && (double)kd[QS_RIGID_VZ] > -(double)p.gravity_m_s2 + 0.5 ? 1 : 0;
    }
    QS_CHECK(q.status.saturated == 0);
    printf("%-12s %-6s%s worst |f_q - f|: dpos %.2g m/s, dvel %.2g m/s^2, dq %.2g /s, drate %.2g "
           "rad/s^2, domega %.2g rad/s^2 (%d of 20000 pushed by the ground)\n",
           name, ground ? "ground" : "free", asym ? " asym" : "", worst[0], worst[1], worst[2], worst[3], worst[4],
           touching);
    if (ground)
        QS_CHECK(touching > 2000);
    /*
     * The bounds, from the formats' last places (qs/model_rigid_q.h):
     *   dpos: the velocity itself, exact;
     *   dv: the roundings to Q19 of U1/M and of the sum (2 x 9.5e-7), R's column (2^-31 of
     *     80 m/s^2) and the mixer's constants (2^-29 of 80): 3e-6. On the ground, the
     *     gear point's height, from R's Q30 entries (1.5 x 2^-30 m), by the damper's ramp
     *     c/(M depth) ~ 1e5 /(s m) and point speeds up to 2 m/s: 3e-4, and a few Q19 LSBs
     *     of the forces through R^T: 1e-3 (measured 3.4e-4);
     *   dq: the rounding to Q25 (1.5e-8 /s);
     *   drate: roundings to Q16 (four of 7.6e-6), the products of two rates in Q19
     *     (4.8e-7) by |k| (paper-table1's 90: 4.3e-5, and its mulk's); on the ground the
     *     force's error above by the lever constants (M/I) g (two terms of up to |lv|).
     *   domega: Q11's 2.4e-4 and 1/tau's Q22 (1.2e-7 /s) by up to 2500 rad/s: 5.4e-4.
     * A float build's rounding (6e-8 relative) of the same terms is added.
     */
    double kmax = fmax(fabs((double)fm.euler.kx), fmax(fabs((double)fm.euler.ky),
                                                       fabs((double)fm.euler.kz)));
    double lv = 0;
    for (int i = 0; i < QS_GEAR_COUNT; i++)
        for (int a = 0; a < 3; a++)
            for (int j = 0; j < 3; j++)
                lv = fmax(lv, fabs(ldexp(q.lever[i][a][j], -24)));
    QS_CHECK(worst[0] <= 1e-12 + fl * 4e-6);
    QS_CHECK(worst[1] <= (ground ? 1e-3 : 3e-6) + fl * (ground ? 2e-2 : 2e-5));
    QS_CHECK(worst[2] <= 2e-8 + fl * 4e-6);
    QS_CHECK(worst[3] <= 5e-5 + 1e-6 * kmax + (ground ? 2e-3 * lv : 0) +
                             fl * (ground ? 0.5 : 1e-2));
    QS_CHECK(worst[4] <= 8e-4 + fl * 3e-2);
}

/* The angle of the rotation between two unit quaternions. */
static double quat_angle(const double *a, const double *b)
{
    double dot = 0;
    for (int i = 0; i < 4; i++)
        dot += a[i] * b[i];
    /* |q_a^-1 q_b|'s vector part from |a x b|-like terms: sin(theta/2) = |vec| */
    const double w = fabs(dot);
    double v2 = 0;
    const double c[3] = {
        a[0] * b[1] - a[1] * b[0] + a[3] * b[2] - a[2] * b[3],
        a[0] * b[2] - a[2] * b[0] + a[1] * b[3] - a[3] * b[1],
        a[0] * b[3] - a[3] * b[0] + a[2] * b[1] - a[1] * b[2],
    };
    for (int i = 0; i < 3; i++)
        v2 += c[i] * c[i];
    return 2 * atan2(sqrt(v2), w);
}

typedef enum { RUN_LANDING, RUN_SLIDE, RUN_TUMBLE } run_kind;

/* One 10 s run at 1 kHz of both models; the worst errors printed and checked. asym: as
   test_terms' (the general mixer and momentum rows, the per-rotor jump). */
static void run_as(const char *name, run_kind kind, bool ideal, bool asym)
{
    qs_params p;
    qs_frame f;
    preset(name, &p, &f);
    if (asym) {
        f.rotor[2].inertia_kg_m2 *= QS_K(1.5);
        f.rotor[1].thrust_coeff_n_s2 *= QS_K(0.9);
    }
    if (ideal)
        p.motor_tau_up_s = p.motor_tau_down_s = 0;
    const bool ground = kind != RUN_TUMBLE;
    static qs_rigid_model fm;
    QS_CHECK_INT(qs_rigid_init(&fm, &p, &f, ground), QS_OK);
    qs_rotor_lag lag;
    QS_CHECK_INT(qs_rotor_lag_init(&lag, &p), QS_OK);
    qs_rk4 ws;
    QS_CHECK_INT(qs_rk4_init(&ws, QS_K(0.001)), QS_OK);
    static qs_rigid_q q;
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, ground, 0.001), QS_OK);
    qs_rigid_contact c;
    memset(&c, 0, sizeof c);

    const double hover = (double)qs_params_hover_omega_rad_s(&p);
    double x[QS_RIGID_NX] = { 0 };
    x[QS_RIGID_QW] = 1;
    if (kind == RUN_LANDING) {
        x[QS_RIGID_Z] = (double)p.gear_z_m - 0.0004; /* sitting, nearly at rest depth */
    } else if (kind == RUN_SLIDE) {
        x[QS_RIGID_Z] = (double)p.gear_z_m + 0.3; /* 30 cm up, coming down moving on */
        x[QS_RIGID_VX] = 1.5;
        x[QS_RIGID_VY] = -0.5;
        x[QS_RIGID_VZ] = -0.5;
    } else {
        x[QS_RIGID_Z] = 100;
        x[QS_RIGID_VX] = 3;
        const double e[3] = { 0.3, -0.2, 1.0 };
        qs_scalar qe[4];
        qs_quat_from_euler((qs_scalar)e[0], (qs_scalar)e[1], (qs_scalar)e[2], qe);
        for (int i = 0; i < 4; i++)
            x[QS_RIGID_QW + i] = (double)qe[i];
        const double tumble = strcmp(name, "paper-table1") == 0 ? 4.0 : 15.0;
        x[QS_RIGID_P] = tumble;
        x[QS_RIGID_Q] = -0.7 * tumble;
        x[QS_RIGID_R] = 0.4 * tumble;
    }
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        x[QS_RIGID_OMEGA1 + j] = kind == RUN_LANDING ? 0.3 * hover : hover;
    qs_rigid_q_set_state(&q, x);
    qs_rigid_q_get_state(&q, x); /* the double model from the same representable state */
    qs_scalar xd[QS_RIGID_NX];
    for (int i = 0; i < QS_RIGID_NX; i++)
        xd[i] = (qs_scalar)x[i];

    double e_att = 0, e_pos = 0, e_rot = 0, z_max = 0;
    int touch_steps = 0, slid = 0;
    for (int n = 0; n < 10000; n++) {
        const double t = n * 1e-3;
        double level, diff[QS_ROTOR_COUNT] = { 0 };
        if (kind == RUN_LANDING) {
            /* Takeoff, climb to 1.5 m, hover with a yaw pulse, descent at 0.4 m/s and a
               level landing at that speed: the thrust from the double model's height
               through a PD law (both models get the same commands). */
            const double z_ref = t < 0.5 ? 0 : t < 3.0 ? 1.5 * (t - 0.5) / 2.5 : t < 6.0 ? 1.5
                                 : 1.5 - 0.4 * (t - 6.0);
            const double v_ref = t < 0.5 ? 0 : t < 3.0 ? 0.6 : t < 6.0 ? 0 : -0.4;
            const double zc = (double)xd[QS_RIGID_Z] - (double)p.gear_z_m;
            level = t < 0.5 ? 0.3
                            : 1 + 0.25 * (z_ref - zc) + 0.3 * (v_ref - (double)xd[QS_RIGID_VZ]);
            level = t > 9.0 ? 0.3 : fmin(fmax(level, 0.2), 1.3); /* down: idle */
            /* yaw: the ccw rotors (1, 3) up, the cw ones down */
            const double sgn = t >= 3.5 && t < 4.0 ? 1 : t >= 4.0 && t < 4.5 ? -1 : 0;
            for (int j = 0; j < QS_ROTOR_COUNT; j++)
                diff[j] = sgn * (j % 2 ? -0.01 : 0.01);
        } else if (kind == RUN_SLIDE) {
            /* holding the descent at 0.5 m/s to the touch, then idle: it slides, the
               friction stops it and holds it */
            level = 1 + 0.3 * (-0.5 - (double)xd[QS_RIGID_VZ]);
            level = t > 1.0 ? 0.3 : fmin(fmax(level, 0.2), 1.3);
        } else {
            /* commands swapping every 50 ms: the lag always moving, the ideal motors
               jumping (the momentum exchange) */
            level = 1.0;
            const double d[QS_ROTOR_COUNT] = { 0.05, -0.03, 0.04, -0.06 };
            for (int j = 0; j < QS_ROTOR_COUNT; j++)
                diff[j] = (n / 50) % 2 ? d[j] : -d[(j + 1) % 4];
        }
        int32_t cq[QS_ROTOR_COUNT];
        qs_scalar cs[QS_ROTOR_COUNT];
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            cq[j] = qs_rigid_q_omega(hover * (level + diff[j]), &q.status);
            cs[j] = (qs_scalar)ldexp((double)cq[j], -QS_RQ_OMEGA_FRAC);
        }
        qs_rigid_q_step(&q, cq);
        (void)qs_rigid_step(&fm, ground ? &c : NULL, &lag, &ws, xd, cs);
        qs_rigid_q_get_state(&q, x);
        double xf[QS_RIGID_NX];
        for (int i = 0; i < QS_RIGID_NX; i++)
            xf[i] = (double)xd[i];
        double dp2 = 0;
        for (int i = 0; i < 3; i++)
            dp2 += (x[i] - xf[i]) * (x[i] - xf[i]);
        e_pos = fmax(e_pos, sqrt(dp2));
        e_att = fmax(e_att, quat_angle(&x[QS_RIGID_QW], &xf[QS_RIGID_QW]));
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            const double wd = xf[QS_RIGID_OMEGA1 + j];
            e_rot = fmax(e_rot, fabs(x[QS_RIGID_OMEGA1 + j] - wd) / fmax(wd, 1.0));
        }
        z_max = fmax(z_max, xf[QS_RIGID_Z]);
        touch_steps += c.held != 0;
        qs_rigid_contact cq_c;
        qs_rigid_q_get_contact(&q, &cq_c);
        slid += cq_c.held != c.held;
    }
    printf("%-12s %-8s %-6s%s 10 s: worst attitude %.3g rad, position %.3g m, rotor speed %.3g "
           "(relative); z max %.2f m, %d steps on the ground, %d steps held differently; "
           "saturated %s\n",
           name, kind == RUN_LANDING ? "landing" : kind == RUN_SLIDE ? "slide" : "tumble",
           ideal ? "ideal" : "lag", asym ? " asym" : "", e_att,
           e_pos, e_rot, z_max, touch_steps, slid, q.status.saturated ? "yes" : "no");
    /* A float build compares with the float model, whose own rounding (6e-8 relative per
       operation) a tumble grows to several mrad (the x500's with ideal motors: 7 mrad):
       its bounds are widened by that, a double build's are the issue's. */
    QS_CHECK(e_att <= 1e-3 + fl * 3e-2);
    QS_CHECK(e_pos <= 1e-2 + fl * 3e-2);
    QS_CHECK(e_rot <= 1e-3);
    QS_CHECK(q.status.saturated == 0);
    if (kind == RUN_LANDING)
        QS_CHECK(z_max > 1.0); /* it took off */
    if (ground) {
        QS_CHECK(touch_steps > 1000);  /* sat or landed */
        QS_CHECK((double)xd[QS_RIGID_Z] < (double)p.gear_z_m); /* and is down at the end */
        QS_CHECK(slid <= 20);          /* the same points held, but around a touch */
    }
}

static void run(const char *name, run_kind kind, bool ideal)
{
    run_as(name, kind, ideal, false);
}

static void test_saturation(void)
{
    qs_params p;
    qs_frame f;
    preset("x500", &p, &f);
    static qs_rigid_q q;
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, false, 0.001), QS_OK);
    double x[QS_RIGID_NX] = { 0 };
    x[QS_RIGID_Z] = 100;
    x[QS_RIGID_QW] = 1;
    qs_rigid_q_set_state(&q, x);
    /* The two left rotors (1 FL ccw, 2 RL cw) at full speed, the right ones stopped: a pure
       roll torque (yaw and h cancel), ~125 rad/s^2: the roll rate reaches the format's 64
       rad/s in about 0.5 s and stops there. */
    const int32_t full = qs_rigid_q_omega((double)p.omega_max_rad_s, &q.status);
    const int32_t cmd[QS_ROTOR_COUNT] = { full, full, 0, 0 };
    QS_CHECK(q.status.saturated == 0);
    int64_t last = 0;
    bool monotonic = true;
    uint64_t first = 0;
    for (int n = 0; n < 1500; n++) {
        qs_rigid_q_step(&q, cmd);
        const int64_t mag = llabs((long long)q.x[QS_RIGID_P]);
        monotonic = monotonic && mag >= last;
        last = mag;
        if (n == 100)
            QS_CHECK(q.status.saturated == 0); /* not yet at 0.1 s */
        if (first == 0 && q.status.saturated)
            first = q.saturated_step;
    }
    printf("saturation: flag at step %llu, roll rate %.6f rad/s after 1.5 s\n",
           (unsigned long long)q.saturated_step, ldexp((double)q.x[QS_RIGID_P], -25));
    QS_CHECK(q.status.saturated != 0);
    QS_CHECK(q.saturated_step >= 300 && q.saturated_step <= 1500 && first == q.saturated_step);
    QS_CHECK(monotonic);          /* |rate| only grew: it never wrapped */
    QS_CHECK(last == INT32_MAX);  /* the format's end, 64 rad/s */
    /* still a rotation: the quaternion stayed a unit one */
    double n2 = 0;
    for (int i = 0; i < 4; i++)
        n2 += pow(ldexp((double)q.x[QS_RIGID_QW + i], -30), 2);
    QS_CHECK_NEAR(n2, 1.0, 1e-6);
    /* sticky: a quiet step does not clear it */
    const int32_t idle[QS_ROTOR_COUNT] = { 0 };
    qs_rigid_q_step(&q, idle);
    QS_CHECK(q.status.saturated != 0 && q.saturated_step == first);
    /* a state set beyond its format saturates at once, at the end, not wrapped */
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, false, 0.001), QS_OK);
    x[QS_RIGID_VZ] = -300; /* < -256 m/s */
    qs_rigid_q_set_state(&q, x);
    QS_CHECK(q.status.saturated != 0 && q.x[QS_RIGID_VZ] == -INT32_MAX);
    /* a fall through the floor of the position format: z stops at -1024 m */
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, false, 0.001), QS_OK);
    x[QS_RIGID_VZ] = -250;
    x[QS_RIGID_Z] = -1000;
    qs_rigid_q_set_state(&q, x);
    QS_CHECK(q.status.saturated == 0);
    for (int n = 0; n < 200; n++)
        qs_rigid_q_step(&q, idle);
    QS_CHECK(q.status.saturated != 0 && q.x[QS_RIGID_Z] == -INT32_MAX);
    QS_CHECK(q.saturated_step >= 90 && q.saturated_step <= 100); /* 24 m at 250 m/s: 96 ms */
}

static void test_refusals(void)
{
    qs_params p0, p;
    qs_frame f;
    static qs_rigid_q q;
    QS_CHECK_INT(qs_params_preset("x500", &p0), QS_OK);
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &p0, &f), QS_OK);
    QS_CHECK_INT(qs_rigid_q_init(&q, &p0, &f, true, 0.001), QS_ERR_RANGE); /* rotor drag */
    p0.rotor_drag_n_s2_m = 0;
    QS_CHECK_INT(qs_rigid_q_init(&q, &p0, &f, true, 0.001), QS_OK);
    QS_CHECK_INT(qs_rigid_q_init(NULL, &p0, &f, true, 0.001), QS_ERR_ARG);
    QS_CHECK_INT(qs_rigid_q_init(&q, &p0, &f, true, 0), QS_ERR_ARG);
    static const char *const what[] = { "products of inertia", "linear drag", "quadratic drag",
                                        "ground effect", "wind", "turbulence", "battery sag",
                                        "dt 20 ms", "dt 50 us", "tau 2 ms" };
    for (int k = 0; k < (int)(sizeof what / sizeof what[0]); k++) {
        p = p0;
        double dt = 0.001;
        switch (k) {
        case 0: p.ixz_kg_m2 = QS_K(-2.9e-5); break;
        case 1: p.drag_lin_x_n_s_m = QS_K(0.1); break;
        case 2: p.drag_quad_z_n_s2_m2 = QS_K(0.01); break;
        case 3: p.ground_effect_radius_m = QS_K(0.12); break;
        case 4: p.wind_x_m_s = QS_K(2); break;
        case 5: p.turb_sigma_w_m_s = QS_K(1); break;
        case 6: p.battery_capacity_ah = QS_K(5); break;
        case 7: dt = 0.02; break;
        case 8: dt = 5e-5; break;
        default: p.motor_tau_up_s = QS_K(0.002); break;
        }
        const qs_err e = qs_rigid_q_init(&q, &p, &f, true, dt);
        if (e != QS_ERR_RANGE)
            printf("refusal of %s: %d\n", what[k], (int)e);
        QS_CHECK_INT(e, QS_ERR_RANGE);
    }
    /* the ground effect needs the ground: without it, nothing to refuse */
    p = p0;
    p.ground_effect_radius_m = QS_K(0.12);
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, false, 0.001), QS_OK);
    /* rotational damping is in scope */
    p = p0;
    p.damp_rot_x_n_m_s = QS_K(0.002);
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, true, 0.001), QS_OK);
    /* every preset flies (without its rotor drag) */
    for (int i = 0; qs_param_preset_names[i] != NULL; i++) {
        preset(qs_param_preset_names[i], &p, &f);
        const qs_err e = qs_rigid_q_init(&q, &p, &f, true, 0.001);
        if (e != QS_OK)
            printf("preset %s: %d\n", qs_param_preset_names[i], (int)e);
        QS_CHECK_INT(e, QS_OK);
    }
}

/* Rotational damping, term by term (no preset carries it). */
static void test_damping(void)
{
    qs_params p;
    qs_frame f;
    preset("x500", &p, &f);
    p.damp_rot_x_n_m_s = QS_K(0.003);
    p.damp_rot_y_n_m_s = QS_K(0.002);
    p.damp_rot_z_n_m_s = QS_K(0.001);
    static qs_rigid_model fm;
    QS_CHECK_INT(qs_rigid_init(&fm, &p, &f, false), QS_OK);
    qs_rotor_lag lag;
    QS_CHECK_INT(qs_rotor_lag_init(&lag, &p), QS_OK);
    static qs_rigid_q q;
    QS_CHECK_INT(qs_rigid_q_init(&q, &p, &f, false, 0.001), QS_OK);
    double worst = 0;
    for (int n = 0; n < 2000; n++) {
        double x[QS_RIGID_NX] = { 0 };
        random_quat(&x[QS_RIGID_QW]);
        for (int i = 0; i < 3; i++)
            x[QS_RIGID_P + i] = uniform(-35, 35);
        for (int j = 0; j < QS_ROTOR_COUNT; j++)
            x[QS_RIGID_OMEGA1 + j] = uniform(0, 1000);
        qs_rigid_q_set_state(&q, x);
        qs_rigid_q_get_state(&q, x);
        int32_t cq[QS_ROTOR_COUNT], k[QS_RIGID_NX];
        qs_scalar xs[QS_RIGID_NX], kd[QS_RIGID_NX], cs[QS_ROTOR_COUNT];
        for (int i = 0; i < QS_RIGID_NX; i++)
            xs[i] = (qs_scalar)x[i];
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            cq[j] = q.x[QS_RIGID_OMEGA1 + j];
            cs[j] = xs[QS_RIGID_OMEGA1 + j];
        }
        qs_rigid_q_deriv(&q, q.x, cq, k);
        qs_rotor_input in;
        qs_rotor_lag_prepare(&lag, &xs[QS_RIGID_OMEGA1], cs, &in);
        qs_rigid_deriv(&fm, xs, &in, kd);
        for (int i = QS_RIGID_P; i < QS_RIGID_OMEGA1; i++)
            worst = fmax(worst, fabs(k_si(i, k[i]) - (double)kd[i]));
    }
    printf("damping: worst |drate_q - drate| %.2g rad/s^2\n", worst);
    QS_CHECK(worst <= 6e-5 + fl * 4e-3);
}

int main(void)
{
    test_mul16();
    test_terms("paper-table1", false, false);
    test_terms("x500", false, false);
    test_terms("crazyflie", false, false);
    test_terms("paper-table1", true, false);
    test_terms("x500", true, false);
    test_terms("crazyflie", true, false);
    test_terms("x500", false, true);
    test_terms("crazyflie", true, true);
    test_damping();
    run("x500", RUN_LANDING, false);
    run("x500", RUN_LANDING, true);
    run("crazyflie", RUN_LANDING, false);
    run("crazyflie", RUN_LANDING, true);
    run("x500", RUN_SLIDE, false);
    run("crazyflie", RUN_SLIDE, true);
    run("paper-table1", RUN_SLIDE, false);
    run("paper-table1", RUN_TUMBLE, false);
    run("x500", RUN_TUMBLE, false);
    run("x500", RUN_TUMBLE, true);
    run("crazyflie", RUN_TUMBLE, true);
    run_as("x500", RUN_TUMBLE, true, true);
    run_as("x500", RUN_TUMBLE, false, true);
    test_saturation();
    test_refusals();
    return qs_test_finish("test_model_rigid_q");
}
