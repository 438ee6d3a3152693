#include "qs/model_paper_q.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "qs/rotor_lag.h"
#include "qs/vehicle.h"

#define PI 3.14159265358979323846

/* State groups, each with its format and its derivative's (model_paper_q.h). */
enum { G_POS = 0, G_VEL, G_ANGLE, G_RATE, G_OMEGA, G_COUNT };

static const uint8_t group_of[QS_PAPER_NX] = {
    [QS_PAPER_X] = G_POS,       [QS_PAPER_Y] = G_POS,       [QS_PAPER_Z] = G_POS,
    [QS_PAPER_VX] = G_VEL,      [QS_PAPER_VY] = G_VEL,      [QS_PAPER_VZ] = G_VEL,
    [QS_PAPER_PHI] = G_ANGLE,   [QS_PAPER_THETA] = G_ANGLE, [QS_PAPER_PSI] = G_ANGLE,
    [QS_PAPER_DPHI] = G_RATE,   [QS_PAPER_DTHETA] = G_RATE, [QS_PAPER_DPSI] = G_RATE,
    [QS_PAPER_OMEGA1] = G_OMEGA, [QS_PAPER_OMEGA1 + 1] = G_OMEGA,
    [QS_PAPER_OMEGA1 + 2] = G_OMEGA, [QS_PAPER_OMEGA1 + 3] = G_OMEGA,
};

/* Binary-angle units per radian: 2^32 / (2 pi); and radians per unit (a product is one
   correctly rounded operation everywhere, soft float included). */
#define ANGLE_PER_RAD (4294967296.0 / (2.0 * PI))
#define RAD_PER_ANGLE (2.0 * PI / 4294967296.0)

/* v as m 2^-s with m in [2^28, 2^29) (exact operations only: the same bits everywhere). */
static qs_q_k konst(double v)
{
    qs_q_k k = { 0, 0 };
    if (v == 0 || !isfinite(v))
        return k;
    int e;
    const double f = frexp(v, &e); /* v = f 2^e, 0.5 <= |f| < 1 */
    double m = nearbyint(ldexp(f, 29));
    if (fabs(m) >= 536870912.0) { /* rounded up to 2^29 */
        m = m / 2;
        e++;
    }
    k.m = (int32_t)m;
    k.s = 29 - e;
    return k;
}

/*
 * 64 x 32-bit products without 128-bit arithmetic (Cortex-M has none): a m as
 * hi 2^32 + lo, from a's two 32-bit halves; then its rounding shifts. A right shift of a
 * negative value is taken to be arithmetic (implementation-defined in C11; GCC and Clang
 * define it so, on every target here).
 */
typedef struct q_wide {
    int64_t hi;  /* floor(a m / 2^32) */
    uint32_t lo; /* a m mod 2^32 */
} q_wide;

static QS_ALWAYS_INLINE q_wide wmul(int64_t a, int32_t m)
{
    const int32_t ah = (int32_t)(a >> 32); /* |ah| < 2^31: the callers' bounds */
    const uint32_t al = (uint32_t)((uint64_t)a & 0xffffffffu);
    /* al m with al unsigned, m signed: the unsigned product less al 2^32 when m < 0 */
    const int64_t pl = (int64_t)(qs_q_umull(al, (uint32_t)m) -
                                 (m < 0 ? (uint64_t)al << 32 : 0u)); /* |.| < 2^63 */
    const q_wide w = { qs_q_smull(ah, m) + (pl >> 32), (uint32_t)((uint64_t)pl & 0xffffffffu) };
    return w;
}

/* round(w / 2^s), halves up, 1 <= s <= 94; the callers' bounds keep the result in int64. */
static QS_ALWAYS_INLINE int64_t wshr(q_wide w, int s)
{
    if (s > 32) /* the half is 2^(s-33) in hi's units; lo < 2^32 never reaches one of them */
        return (w.hi + ((int64_t)1 << (s - 33))) >> (s - 32);
    const uint64_t lo = (uint64_t)w.lo + ((uint64_t)1 << (s - 1));
    const int64_t hi = w.hi + (int64_t)(lo >> 32);
    return hi * ((int64_t)1 << (32 - s)) + (int64_t)((lo & 0xffffffffu) >> s);
}

/* round(a k 2^-d) (a's fraction bits d above the result's). */
static QS_ALWAYS_INLINE int64_t mulk(int64_t a, qs_q_k k, int d)
{
    return wshr(wmul(a, k.m), k.s + d);
}

int32_t qs_paper_q_omega(double omega_rad_s, qs_q_status *st)
{
    if (!(omega_rad_s > 0)) /* NaN, negative, -0 */
        return 0;
    return qs_q_from_double(omega_rad_s, QS_PQ_OMEGA_FRAC, st);
}

/*
 * The step's constants (h/2, h, h/6 in each group's units) share one shift per group, fixed
 * here, so that every shift in the step is by a constant (a variable 64-bit shift costs a
 * Cortex-M3 a dozen instructions): S_g is the largest that keeps h conv_g 2^S_g below 2^31
 * for h up to QS_PQ_DT_MAX_S, 31 + 6 - ceil(log2 conv_g) with 10 ms < 2^-6 s. At h = 1 ms
 * the mantissas have 27 (h), 26 (h/2) and 24 (h/6) bits.
 */
enum { S_POS = 39, S_VEL = 34, S_ANGLE = 32, S_RATE = 52, S_OMEGA = 29 };
static const uint8_t step_shift[G_COUNT] = { S_POS, S_VEL, S_ANGLE, S_RATE, S_OMEGA };

static qs_q_k step_k(double c, int g)
{
    const qs_q_k k = { (int32_t)fmin(nearbyint(ldexp(c, step_shift[g])), 2147483647.0),
                       step_shift[g] };
    return k;
}

qs_err qs_paper_q_init(qs_paper_q *m, const qs_params *p, const qs_frame *f, double dt_s)
{
    if (m == NULL || p == NULL || f == NULL || !(dt_s > 0))
        return QS_ERR_ARG;
    memset(m, 0, sizeof *m);
    /* The constants the floating-point model takes (qs_paper_init), in double. */
    qs_paper_model fm;
    qs_err err = qs_paper_init(&fm, p, f);
    if (err != QS_OK)
        return err;
    /* Mixer rows over (omega / 4096)^2, each over its mass or inertia: a_kj = scale_k
       coef_kj 4096^2 / (M, Ix, Iy, Iz): U1/M and U2/Ix ... come out whole, one rounding. */
    const double over[4] = { (double)fm.inv_mass_1_kg, (double)fm.euler.inv_ix,
                             (double)fm.euler.inv_iy, (double)fm.euler.inv_iz };
    for (int k = 0; k < 4; k++) {
        double a[QS_ROTOR_COUNT], amax = 0;
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            a[j] = (double)fm.mixer.scale[k] * (double)fm.mixer.coef[k][j] * 4096.0 * 4096.0 *
                   over[k];
            amax = fmax(amax, fabs(a[j]));
        }
        const qs_q_k row = konst(amax);
        m->a_s[k] = row.s;
        m->a_t[k] = row.s + 31 - (k == 0 ? QS_PQ_DV_FRAC : QS_PQ_K_FRAC);
        for (int j = 0; j < QS_ROTOR_COUNT; j++)
            m->a_m[k][j] = (int32_t)nearbyint(ldexp(a[j], row.s));
    }
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        m->spin[j] = fm.mixer.spin[j] > 0 ? 1 : -1;
    m->kx = konst((double)fm.euler.kx);
    m->ky = konst((double)fm.euler.ky);
    m->kz = konst((double)fm.euler.kz);
    m->jx = konst((double)fm.jx);
    m->jy = konst((double)fm.jy);
    m->gravity = (int32_t)nearbyint(ldexp((double)fm.gravity_m_s2, QS_PQ_DV_FRAC));
    qs_rotor_lag lag;
    if ((err = qs_rotor_lag_init(&lag, p)) != QS_OK)
        return err;
    m->rate_up = konst((double)lag.inv_tau_up_1_s);
    m->rate_down = konst((double)lag.inv_tau_down_1_s);
    /* From each derivative's format to its state's, times h/2, h, h/6. */
    const double conv[G_COUNT] = {
        [G_POS] = ldexp(1.0, QS_PQ_POS_FRAC - QS_PQ_VEL_FRAC),
        [G_VEL] = ldexp(1.0, QS_PQ_VEL_FRAC - QS_PQ_DV_FRAC),
        [G_ANGLE] = ANGLE_PER_RAD * ldexp(1.0, -QS_PQ_RATE_FRAC),
        [G_RATE] = ldexp(1.0, QS_PQ_RATE_FRAC - QS_PQ_K_FRAC),
        [G_OMEGA] = ldexp(1.0, QS_PQ_OMEGA_FRAC - QS_PQ_DOMEGA_FRAC),
    };
    for (int g = 0; g < G_COUNT; g++) {
        m->half[g] = step_k(conv[g] * dt_s / 2, g);
        m->full[g] = step_k(conv[g] * dt_s, g);
        m->sixth[g] = step_k(conv[g] * dt_s / 6, g);
    }
    /* The shifts the step takes must be right shifts of 1 to 62 bits: they are for every
       vehicle with accelerations below 2^20 per unit of (omega/4096)^2 and steps up to
       0.1 s; refuse one beyond. */
    for (int r = 0; r < 4; r++)
        if (m->a_t[r] < 1 || m->a_t[r] > 62)
            return QS_ERR_RANGE;
    const qs_q_k *all[] = { &m->kx, &m->ky, &m->kz, &m->jx, &m->jy };
    const int d[] = { 2 * QS_PQ_RATE_FRAC - QS_PQ_K_FRAC, QS_PQ_RATE_FRAC + 17 - QS_PQ_K_FRAC };
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (all[i]->m != 0 && (all[i]->s + d[i < 3 ? 0 : 1] < 1 || all[i]->s + d[i < 3 ? 0 : 1] > 94))
            return QS_ERR_RANGE;
    const qs_q_k *lag_k[] = { &m->rate_up, &m->rate_down };
    for (int i = 0; i < 2; i++)
        if (lag_k[i]->m != 0 &&
            (lag_k[i]->s + QS_PQ_OMEGA_FRAC - QS_PQ_DOMEGA_FRAC < 1 ||
             lag_k[i]->s + QS_PQ_OMEGA_FRAC - QS_PQ_DOMEGA_FRAC > 62))
            return QS_ERR_RANGE;
    for (int g = 0; g < G_COUNT; g++)
        if (!(dt_s <= QS_PQ_DT_MAX_S) || m->sixth[g].m < (1 << 20))
            return QS_ERR_RANGE; /* beyond 10 ms, or so short that h/6 has < 20 bits */
    return QS_OK;
}

static const int frac_of[G_COUNT] = { QS_PQ_POS_FRAC, QS_PQ_VEL_FRAC, 0, QS_PQ_RATE_FRAC,
                                      QS_PQ_OMEGA_FRAC };

void qs_paper_q_set_state(qs_paper_q *m, const double x[QS_PAPER_NX])
{
    memset(m->rem, 0, sizeof m->rem);
    for (int i = 0; i < QS_PAPER_NX; i++) {
        const int g = group_of[i];
        if (g == G_ANGLE) {
            /* wrapped into one turn, then its 2^32 parts */
            double turns = x[i] / (2.0 * PI);
            turns -= floor(turns);
            const double bits = nearbyint(ldexp(turns, 32));
            m->x[i] = (int32_t)(uint32_t)(bits >= 4294967296.0 ? 0.0 : bits);
        } else {
            m->x[i] = qs_q_from_double(x[i], (unsigned)frac_of[g], &m->status);
        }
    }
}

void qs_paper_q_get_state(const qs_paper_q *m, double x[QS_PAPER_NX])
{
    for (int i = 0; i < QS_PAPER_NX; i++) {
        const int g = group_of[i];
        x[i] = g == G_ANGLE ? (double)m->x[i] * RAD_PER_ANGLE
                            : qs_q_to_double(m->x[i], (unsigned)frac_of[g]);
    }
}

/* What the right-hand side sees of the motors over one step (qs_rotor_input's). */
typedef struct q_rotors {
    int32_t cmd[QS_ROTOR_COUNT];
    qs_q_k rate[QS_ROTOR_COUNT];
} q_rotors;

/* round(p 2^-s), halves up, 1 <= s <= 62 (p's bounds: the callers'). */
static QS_ALWAYS_INLINE int64_t rshr(int64_t p, int s)
{
    return (p + ((int64_t)1 << (s - 1))) >> s;
}

/* round(a k 2^-d) for a within int32: one 32 x 32 -> 64 product (qs_q_smull). */
static QS_ALWAYS_INLINE int64_t mulk32(int32_t a, qs_q_k k, int d)
{
    return rshr(qs_q_smull(a, k.m), k.s + d);
}

/*
 * f(x), term by term as paper_body and paper_rotors (model_paper.c):
 *   dx = vx, dvx = (U1/M) sin(theta) sin(phi), dvy = (U1/M) sin(theta) cos(phi),
 *   dvz = (U1/M) cos(theta) - g                                           eq. (6)
 *   ddphi = U2/Ix + kx dtheta dpsi - jx dtheta w                          eq. (10)
 *   ddtheta = U3/Iy + ky dphi dpsi + jy dphi w,  ddpsi = U4/Iz + kz dphi dtheta  (11)
 *   domega_i = (cmd_i - omega_i) / tau
 * in the 32-bit derivative formats (model_paper_q.h). The mixer's U / (M, I) are rounded
 * with error feedback, per RK4 stage (stage): what a rounding leaves is added to the same
 * stage's sum of the next step, so a constant torque's rounding averages out instead of
 * adding the same bias every step (without it, the chaotic paper-esc-pwm tumble drifted
 * 0.1 rad in 10 s).
 */
static void deriv(qs_paper_q *m, const int32_t *x, const q_rotors *in, int stage, int32_t *k,
                  int64_t *kr)
{
    qs_q_status *st = &m->status;
    /* The mixer: U_r / (M, I) = sum_j a_rj r_j^2, r = omega / 4096 (Q0.31: omega's Q12.19
       bits), each row's wide sum shifted to its format once. */
    int32_t sq[QS_ROTOR_COUNT]; /* < 2^31 */
    int64_t w = 0;
    for (int j = 0; j < QS_ROTOR_COUNT; j++) {
        const int32_t om = x[QS_PAPER_OMEGA1 + j];
        sq[j] = (int32_t)rshr(qs_q_smull(om, om), 31);
        w += m->spin[j] * (int64_t)om;
    }
    int64_t ur[3]; /* U2/Ix, U3/Iy, U4/Iz in Q23.40 */
    int32_t a_thrust = 0; /* U1 / M, Q11.20 */
    for (int r = 0; r < 4; r++) {
        int64_t acc = m->mix_res[stage][r];
        for (int j = 0; j < QS_ROTOR_COUNT; j++)
            acc += qs_q_smull(m->a_m[r][j], sq[j]); /* each < 2^60, the four < 2^62 */
        const int t = m->a_t[r];
        const int64_t q = rshr(acc, t);
        m->mix_res[stage][r] = acc - q * ((int64_t)1 << t);
        if (r == 0)
            a_thrust = qs_q_sat32(q, st);
        else
            ur[r - 1] = q;
    }
    /* w (Q12.19 sum, below 2^33) as Q14.17 for the gyroscopic products */
    const int32_t w17 = (int32_t)((w + 2) >> 2);

    int32_t s_phi, c_phi, s_theta, c_theta;
    qs_q_sincos((qs_q_angle)x[QS_PAPER_PHI], &s_phi, &c_phi);
    qs_q_sincos((qs_q_angle)x[QS_PAPER_THETA], &s_theta, &c_theta);

    const int32_t a_tilt = qs_q_sat32(rshr(qs_q_smull(a_thrust, s_theta), 30), st);
    k[QS_PAPER_X] = x[QS_PAPER_VX];
    k[QS_PAPER_Y] = x[QS_PAPER_VY];
    k[QS_PAPER_Z] = x[QS_PAPER_VZ];
    k[QS_PAPER_VX] = (int32_t)rshr(qs_q_smull(a_tilt, s_phi), 30);
    k[QS_PAPER_VY] = (int32_t)rshr(qs_q_smull(a_tilt, c_phi), 30);
    k[QS_PAPER_VZ] =
        qs_q_sat32(rshr(qs_q_smull(a_thrust, c_theta), 30) - (int64_t)m->gravity, st);

    const int32_t dphi = x[QS_PAPER_DPHI], dtheta = x[QS_PAPER_DTHETA], dpsi = x[QS_PAPER_DPSI];
    k[QS_PAPER_PHI] = dphi;
    k[QS_PAPER_THETA] = dtheta;
    k[QS_PAPER_PSI] = dpsi;
    /* k times two rates (Q6.25 each: Q50, exact in 64 bits), J/I times a rate and w (Q6.25
       x Q14.17: Q42); each by its constant in 32-bit halves (wmul), rounded once. */
    const int d_kk = 2 * QS_PQ_RATE_FRAC - QS_PQ_K_FRAC;
    const int d_jw = QS_PQ_RATE_FRAC + 17 - QS_PQ_K_FRAC;
    kr[0] = ur[0] + mulk(qs_q_smull(dtheta, dpsi), m->kx, d_kk) -
            mulk(qs_q_smull(dtheta, w17), m->jx, d_jw);
    kr[1] = ur[1] + mulk(qs_q_smull(dphi, dpsi), m->ky, d_kk) +
            mulk(qs_q_smull(dphi, w17), m->jy, d_jw);
    kr[2] = ur[2] + mulk(qs_q_smull(dphi, dtheta), m->kz, d_kk);
    /* The lag: (cmd - omega) (Q12.19, the difference within int32) / tau -> Q20.11. */
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        k[QS_PAPER_OMEGA1 + j] = qs_q_sat32(
            mulk32(in->cmd[j] - x[QS_PAPER_OMEGA1 + j], in->rate[j],
                   QS_PQ_OMEGA_FRAC - QS_PQ_DOMEGA_FRAC), st);
}

/* As qs_rotor_lag_prepare: each rotor's rate for the step; an ideal motor snaps. */
static void prepare(const qs_paper_q *m, int32_t *x, const int32_t cmd[QS_ROTOR_COUNT],
                    q_rotors *in)
{
    for (int j = 0; j < QS_ROTOR_COUNT; j++) {
        const bool up = cmd[j] > x[QS_PAPER_OMEGA1 + j];
        const qs_q_k rate = up ? m->rate_up : m->rate_down;
        in->cmd[j] = cmd[j];
        in->rate[j] = rate;
        if (rate.m == 0)
            x[QS_PAPER_OMEGA1 + j] = cmd[j];
    }
}

void qs_paper_q_deriv(const qs_paper_q *m, const int32_t x[QS_PAPER_NX],
                      const int32_t cmd[QS_ROTOR_COUNT], int32_t dxdt[QS_PAPER_NX])
{
    /* On a copy: the error feedback's residuals are the step's, not touched here. */
    static_assert(sizeof(qs_paper_q) < 4096, "qs_paper_q on the stack");
    qs_paper_q c = *m;
    memset(c.mix_res, 0, sizeof c.mix_res);
    int32_t xs[QS_PAPER_NX];
    memcpy(xs, x, sizeof xs);
    q_rotors in;
    prepare(&c, xs, cmd, &in);
    int64_t kr[3];
    deriv(&c, x, &in, 0, dxdt, kr);
    for (int r = 0; r < 3; r++) /* the rates' k in Q15.16 here (the step keeps Q23.40) */
        dxdt[QS_PAPER_DPHI + 2 * r] = qs_q_sat32(rshr(kr[r], QS_PQ_K_FRAC - QS_PQ_DRATE_FRAC), &c.status);
}

/*
 * RK4 (qs/rk4.h): x + h/6 (k1 + 2 k2 + 2 k3 + k4). Each stage's state x + c k (c = h/2,
 * h/2, h in the group's units) from one 32 x 32 -> 64 product; the step's sum of the k
 * times h/6 and h/3 accumulated exact in 64 bits, rounded once with the remainder carried
 * into the next step (m->rem): an increment of a fraction of the last place would
 * otherwise be rounded the same way every step.
 */
/* x + round(k m 2^-S), saturating (one product, a constant shift). */
static QS_ALWAYS_INLINE int32_t adv(int32_t x, int32_t k, int32_t m, int S, qs_q_status *st)
{
    return qs_q_sat32((int64_t)x + rshr(qs_q_smull(k, m), S), st);
}

/* An angle's: its bits add modulo 2^32 (|d| < pi). */
static QS_ALWAYS_INLINE int32_t adv_angle(int32_t x, int32_t k, int32_t m)
{
    return (int32_t)((uint32_t)x + (uint32_t)(uint64_t)rshr(qs_q_smull(k, m), S_ANGLE));
}

/* x + round(kr m 2^-S_RATE) for a rate's 64-bit derivative, saturating. */
static QS_ALWAYS_INLINE int32_t adv_rate(int32_t x, int64_t kr, int32_t m, qs_q_status *st)
{
    return qs_q_sat32((int64_t)x + wshr(wmul(kr, m), S_RATE), st);
}

/* x + round((acc + rem) 2^-S), the remainder carried: one state's share of the step. */
static QS_ALWAYS_INLINE int64_t last(int64_t acc, int64_t *rem, int S)
{
    const int64_t t = acc + *rem;
    const int64_t d = rshr(t, S);
    *rem = t - d * ((int64_t)1 << S);
    return d;
}

/* Unrolled where there are registers for it: ARMv6-M's eight low registers spill an
   unrolled step to 1.9 KiB of stack; rolled, its loops cost it little. */
#if defined(__ARM_ARCH_6M__)
#define STEP_UNROLL(n)
#else
#define STEP_UNROLL(n) QS_UNROLL(n)
#endif

void qs_paper_q_step(qs_paper_q *m, const int32_t cmd[QS_ROTOR_COUNT])
{
    qs_q_status *st = &m->status;
    q_rotors in;
    prepare(m, m->x, cmd, &in);
    int64_t acc[QS_PAPER_NX] = { 0 }, accr[3] = { 0, 0, 0 }, kr[3];
    int32_t k[QS_PAPER_NX], xt[QS_PAPER_NX];
    const int32_t *x = m->x, *xs = m->x;
    const int32_t m6[G_COUNT] = { m->sixth[G_POS].m, m->sixth[G_VEL].m, m->sixth[G_ANGLE].m,
                                  m->sixth[G_RATE].m, m->sixth[G_OMEGA].m };
    for (int s = 0; s < 4; s++) {
        deriv(m, xs, &in, s, k, kr);
        const int32_t wt = s == 0 || s == 3 ? 1 : 2; /* k1 + 2 k2 + 2 k3 + k4 */
        STEP_UNROLL(3)
        for (int a = 0; a < 3; a++) {
            const int ip = QS_PAPER_X + 2 * a, ia = QS_PAPER_PHI + 2 * a;
            acc[ip] += qs_q_smull(k[ip], wt * m6[G_POS]);
            acc[ip + 1] += qs_q_smull(k[ip + 1], wt * m6[G_VEL]);
            acc[ia] += qs_q_smull(k[ia], wt * m6[G_ANGLE]);
            accr[a] += wt * kr[a]; /* |kr| < 2^54 */
        }
        STEP_UNROLL(4)
        for (int j = QS_PAPER_OMEGA1; j < QS_PAPER_NX; j++)
            acc[j] += qs_q_smull(k[j], wt * m6[G_OMEGA]);
        if (s == 3)
            break;
        const qs_q_k *c = s < 2 ? m->half : m->full;
        const int32_t cp = c[G_POS].m, cv = c[G_VEL].m, ca = c[G_ANGLE].m, cr = c[G_RATE].m,
                      co = c[G_OMEGA].m;
        STEP_UNROLL(3)
        for (int a = 0; a < 3; a++) {
            const int ip = QS_PAPER_X + 2 * a, ia = QS_PAPER_PHI + 2 * a;
            xt[ip] = adv(x[ip], k[ip], cp, S_POS, st);
            xt[ip + 1] = adv(x[ip + 1], k[ip + 1], cv, S_VEL, st);
            xt[ia] = adv_angle(x[ia], k[ia], ca);
            xt[ia + 1] = adv_rate(x[ia + 1], kr[a], cr, st);
        }
        STEP_UNROLL(4)
        for (int j = QS_PAPER_OMEGA1; j < QS_PAPER_NX; j++)
            xt[j] = adv(x[j], k[j], co, S_OMEGA, st);
        xs = xt;
    }
    STEP_UNROLL(3)
    for (int a = 0; a < 3; a++) {
        const int ip = QS_PAPER_X + 2 * a, ia = QS_PAPER_PHI + 2 * a;
        m->x[ip] = qs_q_sat32((int64_t)x[ip] + last(acc[ip], &m->rem[ip], S_POS), st);
        m->x[ip + 1] =
            qs_q_sat32((int64_t)x[ip + 1] + last(acc[ip + 1], &m->rem[ip + 1], S_VEL), st);
        m->x[ia] = (int32_t)((uint32_t)x[ia] +
                             (uint32_t)(uint64_t)last(acc[ia], &m->rem[ia], S_ANGLE));
        /* T = accr m6 + rem; d = round(T / 2^S); rem = T - d 2^S, |rem| <= 2^(S-1), in
           32-bit halves as wmul's (S = 52 > 32). */
        q_wide t = wmul(accr[a], m6[G_RATE]);
        const int64_t r = m->rem[ia + 1];
        const uint64_t lo = (uint64_t)t.lo + ((uint64_t)r & 0xffffffffu);
        t.hi += (r >> 32) + (int64_t)(lo >> 32);
        t.lo = (uint32_t)(lo & 0xffffffffu);
        const int64_t d = wshr(t, S_RATE);
        m->rem[ia + 1] = (t.hi - d * ((int64_t)1 << (S_RATE - 32))) * ((int64_t)1 << 32) + t.lo;
        m->x[ia + 1] = qs_q_sat32((int64_t)x[ia + 1] + d, st);
    }
    STEP_UNROLL(4)
    for (int j = QS_PAPER_OMEGA1; j < QS_PAPER_NX; j++)
        m->x[j] = qs_q_sat32((int64_t)x[j] + last(acc[j], &m->rem[j], S_OMEGA), st);
    m->steps++;
    if (m->status.saturated && m->saturated_step == 0)
        m->saturated_step = m->steps;
}

#if QS_VEHICLE_FIXED
/*
 * The model's class (qs/vehicle.h): the integer state lives in v->m.q.paper; v->x mirrors
 * it after every step (each Q value converted once, exactly where the scalar holds it),
 * and a v->x changed since the mirror (set by hand) is taken in first.
 */
static void take_state(qs_vehicle *v)
{
    double x[QS_PAPER_NX];
    for (int i = 0; i < QS_PAPER_NX; i++)
        x[i] = (double)v->x[i];
    qs_paper_q_set_state(&v->m.q.paper, x);
}

static qs_scalar mirror_state(qs_vehicle *v)
{
    double x[QS_PAPER_NX];
    qs_paper_q_get_state(&v->m.q.paper, x);
    qs_scalar sum = 0;
    for (int i = 0; i < QS_PAPER_NX; i++) {
        v->x[i] = v->m.q.mirror[i] = (qs_scalar)x[i];
        sum += qs_abs(v->x[i]);
    }
    return sum;
}

static qs_err vehicle_init(qs_vehicle *v, const qs_params *p, const qs_frame *f, bool ground)
{
    (void)ground;
    const qs_err err = qs_paper_q_init(&v->m.q.paper, p, f, (double)v->rk4.h_s);
    if (err == QS_OK)
        (void)mirror_state(v);
    return err;
}

static qs_scalar vehicle_step(qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    qs_paper_q *m = &v->m.q.paper;
    if (memcmp(v->m.q.mirror, v->x, QS_PAPER_NX * sizeof v->x[0]) != 0)
        take_state(v);
    int32_t cmd[QS_ROTOR_COUNT];
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        cmd[j] = qs_paper_q_omega((double)omega_cmd_rad_s[j], &m->status);
    qs_paper_q_step(m, cmd);
    return mirror_state(v);
}

const qs_model_class qs_model_paper_q = { QS_MODEL_PAPER, true, vehicle_init, vehicle_step };
#endif
