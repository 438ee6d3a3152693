/*
 * The rigid model in fixed point (qs/model_rigid_q.h). The step uses only integer +, -, *,
 * shifts and compares; every product is qs_rq_smul64 (32 x 32 -> 64, exact), every shift
 * in the hot path a constant but the mixer's, the momentum rows' and the model constants'
 * (a few per stage). Right shifts of negative values are taken as arithmetic (C11:
 * implementation-defined; GCC and Clang define them so on every target here); left shifts
 * of negative values go through uint64_t.
 */
#include "qs/model_rigid_q.h"

#include <math.h>
#include <string.h>

#include "qs/rotor_lag.h"

/* State groups and their RK4 constants' fixed shifts: m = round(conv h 2^S) is ~2^27 at
   h = 1 ms, below 2^31 up to h = 10 ms (h/6: below 2^28, as the final sum needs). */
enum { G_POS = 0, G_VEL, G_QUAT, G_RATE, G_OMEGA, G_COUNT };
#define S_POS 39
#define S_VEL 33
#define S_QUAT 32
#define S_RATE (12 + QS_RQ_DRATE_FRAC) /* conv 2^(25 - QS_RQ_DRATE_FRAC) */
#define S_OMEGA 29
/* The rotor momentum rows' fixed shift: s_i J_i / I = m 2^-36, |m| < 2^31 for J_i / I <
   2^-5 (init's bounds are tighter), so h/I, dh/dt / I and the jump take constant shifts. */
#define J_S 36

static const int s_of[G_COUNT] = { S_POS, S_VEL, S_QUAT, S_RATE, S_OMEGA };
/* From each derivative's format to its state's: 2^(state frac - derivative frac). */
static const int conv_bits[G_COUNT] = {
    QS_RQ_POS_FRAC - QS_RQ_VEL_FRAC, QS_RQ_VEL_FRAC - QS_RQ_ACC_FRAC,
    QS_RQ_QUAT_FRAC - QS_RQ_DQUAT_FRAC, QS_RQ_RATE_FRAC - QS_RQ_DRATE_FRAC,
    QS_RQ_OMEGA_FRAC - QS_RQ_DOMEGA_FRAC
};
static const int frac_of[G_COUNT] = { QS_RQ_POS_FRAC, QS_RQ_VEL_FRAC, QS_RQ_QUAT_FRAC,
                                      QS_RQ_RATE_FRAC, QS_RQ_OMEGA_FRAC };

static int group_of(int i)
{
    return i < QS_RIGID_VX ? G_POS
           : i < QS_RIGID_QW ? G_VEL
           : i < QS_RIGID_P ? G_QUAT
           : i < QS_RIGID_OMEGA1 ? G_RATE
                                 : G_OMEGA;
}

#define P(a, b) qs_rq_smul64((a), (b))

/* round(v 2^-s), halves up, 1 <= s <= 62 (a constant at every call in the step). */
static QS_ALWAYS_INLINE int64_t rsh(int64_t v, int s)
{
    return (v + ((int64_t)1 << (s - 1))) >> s;
}

/* rsh for a shift s known only at run time (a model constant's): for s >= 33 (the usual
   case) from v's high word alone, floor((floor(v / 2^(s-1)) + 1) / 2) with floor(v /
   2^(s-1)) = floor(hi / 2^(s-33)), a 32-bit shift (|v| < 2^62 at every call: |hi| <
   2^30, so the + 1 cannot overflow); else the 64-bit shift. The same bits either way. */
static QS_ALWAYS_INLINE int64_t rshv(int64_t v, int s)
{
    if (__builtin_expect(s >= 33, 1))
        return (((int32_t)(v >> 32) >> (s - 33)) + 1) >> 1;
    return rsh(v, s);
}

/* round(a k 2^-d): a model constant k = m 2^-s times a value d fraction bits above the
   result's (k.s + d >= 1: qs_rigid_q_init). */
static QS_ALWAYS_INLINE int64_t mulk(int32_t a, qs_q_k k, int d)
{
    return rshv(P(a, k.m), k.s + d);
}

/* v clamped to [-INT32_MAX, INT32_MAX] (QS_Q_ST_ADD): one compare on the common path
   (v + INT32_MAX in [0, 2^32 - 2] exactly when in range), the clamp out of line. */
static __attribute__((noinline)) int32_t sat_slow(int64_t v, qs_q_status *st)
{
    return qs_q_clamp_(v, QS_Q_ST_ADD, st);
}

static QS_ALWAYS_INLINE int32_t sat(int64_t v, qs_q_status *st)
{
    if (__builtin_expect((uint64_t)v + INT32_MAX > UINT64_C(0xfffffffe), 0))
        return sat_slow(v, st);
    return (int32_t)v;
}

/* v as m 2^-s with m in [2^28, 2^29) (model_paper_q.c's konst). */
static qs_q_k konst(double v)
{
    qs_q_k k = { 0, 1 }; /* zero: any shift >= 1 does */
    if (v == 0 || !isfinite(v))
        return k;
    int e;
    const double f = frexp(v, &e);
    double mm = nearbyint(ldexp(f, 29));
    if (fabs(mm) >= 536870912.0) {
        mm = mm / 2;
        e++;
    }
    k.m = (int32_t)mm;
    k.s = 29 - e;
    return k;
}

/* A row of constants c[j] with one shift: m_j = round(c_j 2^s), the largest in
   [2^28, 2^29). An all-zero row gets s = zero_s (its products are 0). */
static void row(const double c[QS_ROTOR_COUNT], int zero_s, int32_t m_out[QS_ROTOR_COUNT],
                int32_t *s_out)
{
    double cmax = 0;
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        cmax = fmax(cmax, fabs(c[j]));
    const qs_q_k r = konst(cmax);
    *s_out = r.m == 0 ? zero_s : r.s;
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        m_out[j] = (int32_t)nearbyint(ldexp(c[j], *s_out));
}

int32_t qs_rigid_q_omega(double omega_rad_s, qs_q_status *st)
{
    return qs_paper_q_omega(omega_rad_s, st);
}

qs_err qs_rigid_q_init(qs_rigid_q *m, const qs_params *p, const qs_frame *f, bool ground,
                       double dt_s)
{
    if (m == NULL || p == NULL || f == NULL || !(dt_s > 0))
        return QS_ERR_ARG;
    memset(m, 0, sizeof *m);
    qs_rigid_model fm;
    qs_err err = qs_rigid_init(&fm, p, f, ground);
    if (err != QS_OK)
        return err;
    qs_rotor_lag lag;
    if ((err = qs_rotor_lag_init(&lag, p)) != QS_OK)
        return err;
    /* Out of scope (the header): refused rather than flown without. */
    const bool wind = p->wind_x_m_s != 0 || p->wind_y_m_s != 0 || p->wind_z_m_s != 0 ||
                      p->turb_sigma_u_m_s > 0 || p->turb_sigma_v_m_s > 0 ||
                      p->turb_sigma_w_m_s > 0;
    if (!fm.principal || fm.has_drag || fm.has_rotor_drag || fm.has_quad || fm.has_ge ||
        wind || p->battery_capacity_ah > 0)
        return QS_ERR_RANGE;
    if (!(dt_s >= 1e-4 && dt_s <= 1e-2))
        return QS_ERR_RANGE;

    const double inv_i[3] = { (double)fm.euler.inv_ix, (double)fm.euler.inv_iy,
                              (double)fm.euler.inv_iz };
    /* Mixer rows over (omega / 4096)^2: U1/M in Q19, U2/Ix .. in Q17. Every row's sum of
       |a| (all rotors at 4096 rad/s) must fit its format: no clamp in the step. */
    const double over[4] = { (double)fm.inv_mass_1_kg, inv_i[0], inv_i[1], inv_i[2] };
    for (int k = 0; k < 4; k++) {
        double a[QS_ROTOR_COUNT], sum = 0;
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            a[j] = (double)fm.mixer.scale[k] * (double)fm.mixer.coef[k][j] * 4096.0 * 4096.0 *
                   over[k];
            sum += fabs(a[j]);
        }
        const int frac = k == 0 ? QS_RQ_ACC_FRAC : QS_RQ_DRATE_FRAC;
        row(a, 40, m->a_m[k], &m->a_s[k]);
        if (sum >= 0.999 * ldexp(1.0, 31 - frac) || m->a_s[k] + 31 - frac < 1)
            return QS_ERR_RANGE;
    }
    /* Rotor momentum rows s_i J_i / I_axis: h/Ix, h/Iy from Q19 speeds to Q24 (< 128
       rad/s for every speed below 4096), dh/dt / Iz from Q11 to Q17 and the jump's dr from
       Q19 to Q25 (the same shift). */
    double jsum[3] = { 0, 0, 0 };
    for (int a = 0; a < 3; a++)
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            const double c = (double)fm.jr_spin_kg_m2[j] * inv_i[a];
            jsum[a] += fabs(c);
            if (!(fabs(c) < 1.0 / 32))
                return QS_ERR_RANGE;
            m->j_m[a][j] = (int32_t)nearbyint(ldexp(c, J_S));
        }
    /* The symmetric frame's shortcut (rotor_terms): rows of one magnitude (the mixer's
       coefficients +-1), equal J, two rotors of each spin. */
    m->sym = fm.jr_equal;
    int spins = 0;
    for (int j = 0; j < QS_ROTOR_COUNT; j++) {
        m->spin[j] = (int8_t)(f->rotor[j].spin > 0 ? 1 : -1);
        spins += m->spin[j];
    }
    m->sym = m->sym && spins == 0;
    for (int k = 0; k < 4 && m->sym; k++) {
        const double a0 = fabs((double)fm.mixer.coef[k][0]);
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            const double c = (double)fm.mixer.coef[k][j];
            m->sym = m->sym && fabs(c) == a0;
            m->sgn[k][j] = (int8_t)(c > 0 ? 1 : c < 0 ? -1 : 0);
        }
        /* the magnitude as m 2^-s with m in [2^29, 2^30) */
        const qs_q_k u = konst(a0 * (double)fm.mixer.scale[k] * 4096.0 * 4096.0 * over[k]);
        m->u_m[k] = 2 * u.m;
        m->u_s[k] = u.s + 1;
        if (u.m == 0 || m->u_s[k] + 29 - (k == 0 ? QS_RQ_ACC_FRAC : QS_RQ_DRATE_FRAC) < 1)
            m->sym = false;
    }
    for (int a = 0; a < 3; a++)
        m->j_eq[a] = (int32_t)nearbyint(ldexp((double)f->rotor[0].inertia_kg_m2 * inv_i[a], J_S));
    const double rate_max = fmax((double)lag.inv_tau_up_1_s, (double)lag.inv_tau_down_1_s);
    if (jsum[0] * 4096 >= 128 || jsum[1] * 4096 >= 128 || jsum[2] * 4096 >= 64 ||
        jsum[2] * 4096 * rate_max >= ldexp(1.0, 31 - QS_RQ_DRATE_FRAC))
        return QS_ERR_RANGE;
    m->kx = konst((double)fm.euler.kx);
    m->ky = konst((double)fm.euler.ky);
    m->kz = konst((double)fm.euler.kz);
    for (int a = 0; a < 3; a++) {
        m->damp[a] = konst((double)fm.damp_n_m_s[a] * inv_i[a]);
        m->has_damp = m->has_damp || m->damp[a].m != 0;
    }
    m->gravity = qs_q_from_double((double)fm.gravity_m_s2, QS_RQ_ACC_FRAC, &m->status);
    /* 1/tau in Q22; (cmd - omega) / tau below 4096 2^8 = 2^20 rad/s^2 (Q20.11) */
    if (rate_max >= 256 || dt_s * rate_max > 1)
        return QS_ERR_RANGE;
    m->rate_up = (int32_t)nearbyint(ldexp((double)lag.inv_tau_up_1_s, QS_RQ_LAG_FRAC));
    m->rate_down = (int32_t)nearbyint(ldexp((double)lag.inv_tau_down_1_s, QS_RQ_LAG_FRAC));
    for (int g = 0; g < G_COUNT; g++) {
        const double c = ldexp(dt_s, conv_bits[g] + s_of[g]);
        m->half[g] = (int32_t)nearbyint(c / 2);
        m->full[g] = (int32_t)nearbyint(c);
        m->sixth[g] = (int32_t)nearbyint(c / 6);
        if (c >= 2147483647.0 || c / 6 >= 268435456.0)
            return QS_ERR_RANGE;
    }
    m->ground = ground;
    if (ground) {
        for (int i = 0; i < QS_GEAR_COUNT; i++)
            for (int a = 0; a < 3; a++) {
                if (!(fabs((double)fm.gear_m[i][a]) < 1.0))
                    return QS_ERR_RANGE;
                m->gear[i][a] = qs_q_from_double((double)fm.gear_m[i][a], 30, &m->status);
            }
        m->gear_reach = qs_q_from_double((double)fm.gear_reach_m, QS_RQ_POS_FRAC, &m->status);
        const double inv_m = (double)fm.inv_mass_1_kg;
        const double c_m = (double)fm.ground_c_n_s_m * inv_m;
        if (!(c_m < 4096))
            return QS_ERR_RANGE;
        m->k_m = konst((double)fm.ground_k_n_m * inv_m);
        m->c_m = qs_q_from_double(c_m, QS_RQ_ACC_FRAC, &m->status);
        m->c2_m = konst((double)fm.ground_c_n_s_m2 * inv_m);
        m->mu = konst((double)fm.ground_mu);
        /* lever[i][a][j] = (M / I_a) g_ij (Q24, 1/m): torque / I from force / M */
        for (int i = 0; i < QS_GEAR_COUNT; i++)
            for (int a = 0; a < 3; a++)
                for (int j = 0; j < 3; j++) {
                    const double v = (double)p->mass_kg * inv_i[a] * (double)fm.gear_m[i][j];
                    if (!(fabs(v) < 127))
                        return QS_ERR_RANGE;
                    m->lever[i][a][j] = qs_q_from_double(v, 24, &m->status);
                }
        if (m->k_m.s + 11 < 1 || m->c2_m.s + 11 < 1 || m->mu.s < 1)
            return QS_ERR_RANGE;
    }
    const qs_q_k *ks[] = { &m->kx, &m->ky, &m->kz };
    for (int a = 0; a < 3; a++)
        if ((ks[a]->m != 0 && ks[a]->s + 19 - QS_RQ_DRATE_FRAC < 1) || (m->damp[a].m != 0 && m->damp[a].s + 8 < 1))
            return QS_ERR_RANGE;
    if (m->status.saturated)
        return QS_ERR_RANGE;
    m->x[QS_RIGID_QW] = INT32_C(1) << 30;
    return QS_OK;
}

void qs_rigid_q_set_state(qs_rigid_q *m, const double x[QS_RIGID_NX])
{
    memset(m->rem, 0, sizeof m->rem);
    for (int i = 0; i < QS_RIGID_NX; i++)
        m->x[i] = qs_q_from_double(x[i], (unsigned)frac_of[group_of(i)], &m->status);
    /* rotor speeds are >= 0 (the lag's arithmetic relies on it): a negative one is 0 */
    for (int j = QS_RIGID_OMEGA1; j < QS_RIGID_NX; j++)
        if (m->x[j] < 0) {
            m->x[j] = 0;
            qs_q_flag_(&m->status, QS_Q_ST_RANGE);
        }
}

void qs_rigid_q_get_state(const qs_rigid_q *m, double x[QS_RIGID_NX])
{
    for (int i = 0; i < QS_RIGID_NX; i++)
        x[i] = qs_q_to_double(m->x[i], (unsigned)frac_of[group_of(i)]);
}

void qs_rigid_q_set_contact(qs_rigid_q *m, const qs_rigid_contact *c)
{
    m->held = c->held;
    for (int i = 0; i < QS_GEAR_COUNT; i++)
        for (int a = 0; a < 2; a++)
            m->anchor[i][a] = qs_q_from_double((double)c->anchor_m[i][a], QS_RQ_POS_FRAC,
                                               &m->status);
}

void qs_rigid_q_get_contact(const qs_rigid_q *m, qs_rigid_contact *c)
{
    c->held = m->held;
    for (int i = 0; i < QS_GEAR_COUNT; i++)
        for (int a = 0; a < 2; a++)
            c->anchor_m[i][a] = (qs_scalar)qs_q_to_double(m->anchor[i][a], QS_RQ_POS_FRAC);
}

/* What a stage sees of the rotors: U1/M (Q19), U2/Ix, U3/Iy, U4/Iz (Q17), h/Ix, h/Iy
   (Q24), (dh/dt)/Iz (Q17). */
typedef struct q_rot {
    int32_t u[4], hx, hy, dhz;
} q_rot;

/* U, h and dh/dt at rotor speeds om (Q19) and their derivatives dom (Q11; NULL: steady).
   Every sum fits its format (qs_rigid_q_init), so no clamp. */
/* sum_j s_j v_j (s_j = +-1) in int64, by adds (a 64-bit multiply is a call on the M0). */
static QS_ALWAYS_INLINE int64_t spin_sum(const int8_t *sp, const int32_t *v)
{
    int64_t w = 0;
    QS_UNROLL(4)
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        w += sp[j] > 0 ? (int64_t)v[j] : -(int64_t)v[j];
    return w;
}

static QS_ALWAYS_INLINE void rotor_terms(const qs_rigid_q *m, const int32_t *om,
                                         const int32_t *dom, q_rot *out)
{
    if (m->sym) {
        /* A symmetric frame (every preset): each row is one magnitude with signs, and the
           rotors' J equal, so U_k = u_m_k sum_j sgn_kj (om_j/4096)^2 (the squares in Q29:
           their sum of four fits int32), h/I = (J/I) w with w = sum s_j om_j (Q18: the sum
           of two minus two fits) and dh/dt / Iz = (J/Iz) sum s_j dom_j (Q10): 7 products
           in place of 28. */
        int32_t sq[QS_ROTOR_COUNT];
        QS_UNROLL(4)
        for (int j = 0; j < QS_ROTOR_COUNT; j++)
            sq[j] = (int32_t)rsh(P(om[j], om[j]), 33);
        QS_UNROLL(4)
        for (int r = 0; r < 4; r++) {
            const int8_t *g = m->sgn[r];
            const int32_t sum = g[0] * sq[0] + g[1] * sq[1] + g[2] * sq[2] + g[3] * sq[3];
            out->u[r] = (int32_t)rshv(P(m->u_m[r], sum), m->u_s[r] + 29 -
                                          (r == 0 ? QS_RQ_ACC_FRAC : QS_RQ_DRATE_FRAC));
        }
        const int32_t w = (int32_t)rsh(spin_sum(m->spin, om), 1);
        out->hx = (int32_t)rsh(P(m->j_eq[0], w), J_S + QS_RQ_OMEGA_FRAC - 1 - 24);
        out->hy = (int32_t)rsh(P(m->j_eq[1], w), J_S + QS_RQ_OMEGA_FRAC - 1 - 24);
        if (dom == NULL) {
            out->dhz = 0;
        } else {
            const int32_t dw = (int32_t)rsh(spin_sum(m->spin, dom), 1);
            out->dhz = (int32_t)rsh(P(m->j_eq[2], dw),
                                    J_S + QS_RQ_DOMEGA_FRAC - 1 - QS_RQ_DRATE_FRAC);
        }
        return;
    }
    int32_t sq[QS_ROTOR_COUNT];
    QS_UNROLL(4)
    for (int j = 0; j < QS_ROTOR_COUNT; j++)
        sq[j] = (int32_t)rsh(P(om[j], om[j]), 31); /* (om/4096)^2 in Q31, < 2^31 */
    QS_UNROLL(4)
    for (int r = 0; r < 4; r++) {
        const int32_t *a = m->a_m[r];
        const int64_t acc = P(a[0], sq[0]) + P(a[1], sq[1]) + P(a[2], sq[2]) + P(a[3], sq[3]);
        out->u[r] = (int32_t)rshv(acc, m->a_s[r] + 31 - (r == 0 ? QS_RQ_ACC_FRAC
                                                               : QS_RQ_DRATE_FRAC));
    }
    const int32_t *jx = m->j_m[0], *jy = m->j_m[1], *jz = m->j_m[2];
    out->hx = (int32_t)rsh(P(jx[0], om[0]) + P(jx[1], om[1]) + P(jx[2], om[2]) + P(jx[3], om[3]),
                           J_S + QS_RQ_OMEGA_FRAC - 24);
    out->hy = (int32_t)rsh(P(jy[0], om[0]) + P(jy[1], om[1]) + P(jy[2], om[2]) + P(jy[3], om[3]),
                           J_S + QS_RQ_OMEGA_FRAC - 24);
    out->dhz = dom == NULL ? 0
                           : (int32_t)rsh(P(jz[0], dom[0]) + P(jz[1], dom[1]) +
                                              P(jz[2], dom[2]) + P(jz[3], dom[3]),
                                          J_S + QS_RQ_DOMEGA_FRAC - QS_RQ_DRATE_FRAC);
}

/* R(q) from q in Q30 (entries Q30, from Q60 sums: times 2 is a shift of 29). */
static void rot_matrix(const int32_t *qv, int32_t r[3][3])
{
    const int32_t w = qv[0], x = qv[1], y = qv[2], z = qv[3];
    const int64_t xx = P(x, x), yy = P(y, y), zz = P(z, z), xy = P(x, y), xz = P(x, z),
                  yz = P(y, z), wx = P(w, x), wy = P(w, y), wz = P(w, z);
    const int64_t one = (int64_t)1 << 30;
    r[0][0] = (int32_t)(one - rsh(yy + zz, 29));
    r[0][1] = (int32_t)rsh(xy - wz, 29);
    r[0][2] = (int32_t)rsh(xz + wy, 29);
    r[1][0] = (int32_t)rsh(xy + wz, 29);
    r[1][1] = (int32_t)(one - rsh(xx + zz, 29));
    r[1][2] = (int32_t)rsh(yz - wx, 29);
    r[2][0] = (int32_t)rsh(xz - wy, 29);
    r[2][1] = (int32_t)rsh(yz + wx, 29);
    r[2][2] = (int32_t)(one - rsh(xx + yy, 29));
}

/* num / den in Q30 for 0 < num <= den (num > den: 1), division-free: den normalised to
   [2^30, 2^31), its reciprocal (qs_q_recip, correctly rounded) times num. */
static int32_t ratio_q30(uint32_t num, uint32_t den, qs_q_status *st)
{
    if (num >= den)
        return INT32_C(1) << 30;
    const unsigned n = qs_q_clz32(den);
    /* den 2^(n-1) in [2^30, 2^31); num the same (below den) */
    const uint32_t d = n >= 1u ? den << (n - 1u) : den >> 1;
    const uint32_t u = n >= 1u ? num << (n - 1u) : num >> 1;
    const int32_t inv = qs_q_recip((int32_t)d, 30, 30, st); /* (2^29, 2^30] */
    const int64_t s = rsh(P((int32_t)u, inv), 30);
    return s > (INT32_C(1) << 30) ? INT32_C(1) << 30 : (int32_t)s;
}

/* A gear point: its height z (Q30: its depth's precision, as the spring multiplies it by
   k/M ~ 4900 /s^2) and its velocity v (Q23, world). */
typedef struct q_point {
    int64_t z;
    int32_t v[3];
} q_point;

/* A Q21 value in Q30 (int64; through uint64_t: a negative one too). */
static QS_ALWAYS_INLINE int64_t q21_to_q30(int64_t v)
{
    return (int64_t)((uint64_t)v << 9);
}

static void point_state(const int32_t *x, int32_t r[3][3], const int32_t *g,
                        q_point *pt, qs_q_status *st)
{
    pt->z = q21_to_q30(x[QS_RIGID_Z]) +
            rsh(P(r[2][0], g[0]) + P(r[2][1], g[1]) + P(r[2][2], g[2]), 30);
    /* v + R (w x g): w Q25 by g Q30 is Q55, to Q23 */
    const int32_t p = x[QS_RIGID_P], q = x[QS_RIGID_Q], rr = x[QS_RIGID_R];
    const int32_t wg[3] = { (int32_t)rsh(P(q, g[2]) - P(rr, g[1]), 32),
                            (int32_t)rsh(P(rr, g[0]) - P(p, g[2]), 32),
                            (int32_t)rsh(P(p, g[1]) - P(q, g[0]), 32) };
    for (int a = 0; a < 3; a++)
        pt->v[a] = sat(x[QS_RIGID_VX + a] +
                           rsh(P(r[a][0], wg[0]) + P(r[a][1], wg[1]) + P(r[a][2], wg[2]), 30),
                       st);
}

/* The damper c(delta) / M (Q19 1/s) of a point delta (Q30 m) deep: ramped in, then c. */
static int32_t damper(const qs_rigid_q *m, int32_t delta)
{
    const int64_t ramp = mulk(delta, m->c2_m, 30 - QS_RQ_ACC_FRAC);
    return ramp < m->c_m ? (int32_t)ramp : m->c_m;
}

/* A point's horizontal position (Q30, int64) from x and R. */
static int64_t point_xy(const int32_t *x, int32_t r[3][3], const int32_t *g, int a)
{
    return q21_to_q30(x[QS_RIGID_X + a]) +
           rsh(P(r[a][0], g[0]) + P(r[a][1], g[1]) + P(r[a][2], g[2]), 30);
}

/*
 * The ground's force / M (world, Q19) and torque / I (body, Q17) added to a and dw, as
 * model_rigid.c's ground_wrench: N = k delta - c(delta) vz (never pulling), friction
 * -k (p - anchor) - c(delta) v_t for a held point (else the damper only), at most mu N.
 */
static __attribute__((noinline)) void ground(qs_rigid_q *m, const int32_t *x, int64_t a[3],
                                             int64_t dw[3])
{
    qs_q_status *st = &m->status;
    int32_t r[3][3];
    rot_matrix(&x[QS_RIGID_QW], r);
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        const int32_t *g = m->gear[i];
        q_point pt;
        point_state(x, r, g, &pt, st);
        if (!(pt.z < 0))
            continue;
        const int32_t delta = sat(-pt.z, st);
        const int32_t damp = damper(m, delta);
        const int32_t n = sat(mulk(delta, m->k_m, 30 - QS_RQ_ACC_FRAC) -
                                  rsh(P(damp, pt.v[2]), QS_RQ_VEL_FRAC),
                              st);
        if (!(n > 0))
            continue;
        int64_t fx = -rsh(P(damp, pt.v[0]), QS_RQ_VEL_FRAC);
        int64_t fy = -rsh(P(damp, pt.v[1]), QS_RQ_VEL_FRAC);
        if ((m->held & (1u << i)) != 0) {
            fx -= mulk(sat(point_xy(x, r, g, 0) - q21_to_q30(m->anchor[i][0]), st), m->k_m,
                       30 - QS_RQ_ACC_FRAC);
            fy -= mulk(sat(point_xy(x, r, g, 1) - q21_to_q30(m->anchor[i][1]), st), m->k_m,
                       30 - QS_RQ_ACC_FRAC);
        }
        int32_t fxs = sat(fx, st), fys = sat(fy, st);
        const int32_t lim = sat(mulk(n, m->mu, 0), st);
        const uint64_t ft2 = (uint64_t)P(fxs, fxs) + (uint64_t)P(fys, fys);
        if (ft2 > (uint64_t)P(lim, lim)) {
            /* sliding: Coulomb's mu N along the force */
            const int32_t s = ratio_q30((uint32_t)lim, qs_q_isqrt64(ft2), st);
            fxs = (int32_t)rsh(P(fxs, s), 30);
            fys = (int32_t)rsh(P(fys, s), 30);
        }
        const int32_t fw[3] = { fxs, fys, n };
        int32_t fb[3];
        for (int k = 0; k < 3; k++) {
            a[k] += fw[k];
            fb[k] = sat(rsh(P(r[0][k], fw[0]) + P(r[1][k], fw[1]) + P(r[2][k], fw[2]), 30), st);
        }
        /* (M/I) (g x F_b / M): the lever arms times M/I (Q24 1/m) by Q19 to Q17 */
        int32_t(*lv)[3] = m->lever[i];
        enum { SH = 24 + QS_RQ_ACC_FRAC - QS_RQ_DRATE_FRAC };
        dw[0] += rsh(P(lv[0][1], fb[2]) - P(lv[0][2], fb[1]), SH);
        dw[1] += rsh(P(lv[1][2], fb[0]) - P(lv[1][0], fb[2]), SH);
        dw[2] += rsh(P(lv[2][0], fb[1]) - P(lv[2][1], fb[0]), SH);
    }
}

/*
 * The 13 body derivatives (model_rigid.c's rigid_body, principal inertia):
 *   dv = a_t (2(qx qz + qw qy), 2(qy qz - qw qx), 1 - 2(qx^2 + qy^2)) - g e_z + ground
 *   dq = q (x) (0, w) / 2
 *   dp = U2/Ix - (h/Ix) q + kx q r - damp_x/Ix p + ground,  dq = U3/Iy + (h/Iy) p + ky r p
 *   dr = U4/Iz - (dh/dt)/Iz + kz p q
 * Each derivative summed in int64, rounded and clamped once. Out of line: one copy for the
 * four stages (inlined four times it cost 10 KB of Cortex-M0 code for 1.5 % fewer
 * instructions).
 */
static __attribute__((noinline)) void body(qs_rigid_q *m, const int32_t *x, const q_rot *rot,
                                           int32_t *k)
{
    qs_q_status *st = &m->status;
    const int32_t qw = x[QS_RIGID_QW], qx = x[QS_RIGID_QX], qy = x[QS_RIGID_QY],
                  qz = x[QS_RIGID_QZ];
    const int32_t p = x[QS_RIGID_P], q = x[QS_RIGID_Q], r = x[QS_RIGID_R];
    const int32_t at = rot->u[0];
    /* R's third column in Q30 */
    const int32_t c0 = (int32_t)rsh(P(qx, qz) + P(qw, qy), 29);
    const int32_t c1 = (int32_t)rsh(P(qy, qz) - P(qw, qx), 29);
    const int32_t c2 = (int32_t)(((int64_t)1 << 30) - rsh(P(qx, qx) + P(qy, qy), 29));
    int64_t a[3] = { rsh(P(at, c0), 30), rsh(P(at, c1), 30), rsh(P(at, c2), 30) - m->gravity };
    /* Products of two rates in Q19 (below 4096: exact range) */
    const int32_t qr = (int32_t)rsh(P(q, r), 31), rp = (int32_t)rsh(P(r, p), 31),
                  pq = (int32_t)rsh(P(p, q), 31);
    /* h/I (Q24) by a rate (Q25) to the angular acceleration's format; a product of two
       rates (Q19) by k */
    enum { SH_H = 24 + QS_RQ_RATE_FRAC - QS_RQ_DRATE_FRAC, D_RR = 19 - QS_RQ_DRATE_FRAC };
    int64_t dw[3] = {
        (int64_t)rot->u[1] - rsh(P(rot->hx, q), SH_H) + mulk(qr, m->kx, D_RR),
        (int64_t)rot->u[2] + rsh(P(rot->hy, p), SH_H) + mulk(rp, m->ky, D_RR),
        (int64_t)rot->u[3] - rot->dhz + mulk(pq, m->kz, D_RR),
    };
    if (m->has_damp) {
        dw[0] -= mulk(p, m->damp[0], QS_RQ_RATE_FRAC - QS_RQ_DRATE_FRAC);
        dw[1] -= mulk(q, m->damp[1], QS_RQ_RATE_FRAC - QS_RQ_DRATE_FRAC);
        dw[2] -= mulk(r, m->damp[2], QS_RQ_RATE_FRAC - QS_RQ_DRATE_FRAC);
    }
    if (m->ground && x[QS_RIGID_Z] < m->gear_reach)
        ground(m, x, a, dw);
    k[QS_RIGID_X] = x[QS_RIGID_VX];
    k[QS_RIGID_Y] = x[QS_RIGID_VY];
    k[QS_RIGID_Z] = x[QS_RIGID_VZ];
    for (int i = 0; i < 3; i++) {
        k[QS_RIGID_VX + i] = sat(a[i], st);
        k[QS_RIGID_P + i] = sat(dw[i], st);
    }
    /* q Q30 by w Q25: Q55; the half and Q25: a shift of 31. |dq| < 55.5 /s: no clamp. */
    k[QS_RIGID_QW] = (int32_t)rsh(-(P(qx, p) + P(qy, q) + P(qz, r)), 31);
    k[QS_RIGID_QX] = (int32_t)rsh(P(qw, p) + P(qy, r) - P(qz, q), 31);
    k[QS_RIGID_QY] = (int32_t)rsh(P(qw, q) + P(qz, p) - P(qx, r), 31);
    k[QS_RIGID_QZ] = (int32_t)rsh(P(qw, r) + P(qx, q) - P(qy, p), 31);
}

/* The lag's derivative (cmd - omega) / tau: Q19 by Q22 to Q11, as cr - omega rate with
   cr = cmd rate (once per step; the same integer as (cmd - omega) rate). Speeds and
   commands are in [0, 2^31), and so are the stage values (h / tau <= 1: init), so
   |cmd - omega| rate < 2^61 and the result < 2^31 (1/tau < 256: init). */
static QS_ALWAYS_INLINE int32_t lag_k(int64_t cr, int32_t om, int32_t rate)
{
    return (int32_t)rsh(cr - P(om, rate), QS_RQ_OMEGA_FRAC + QS_RQ_LAG_FRAC - QS_RQ_DOMEGA_FRAC);
}

void qs_rigid_q_deriv(qs_rigid_q *m, const int32_t x[QS_RIGID_NX],
                      const int32_t cmd[QS_ROTOR_COUNT], int32_t dxdt[QS_RIGID_NX])
{
    const int32_t *om = &x[QS_RIGID_OMEGA1];
    int32_t dom[QS_ROTOR_COUNT];
    for (int j = 0; j < QS_ROTOR_COUNT; j++) {
        const int32_t rate = cmd[j] > om[j] ? m->rate_up : m->rate_down;
        dom[j] = lag_k(P(cmd[j], rate), om[j], rate);
        dxdt[QS_RIGID_OMEGA1 + j] = dom[j];
    }
    q_rot rot;
    rotor_terms(m, om, dom, &rot);
    body(m, x, &rot, dxdt);
}

/* x + round(k c 2^-S), clamped: a stage value. */
static QS_ALWAYS_INLINE int32_t stage1(int32_t x, int32_t k, int32_t c, int s, qs_q_status *st)
{
    return sat((int64_t)x + rsh(P(k, c), s), st);
}

/* The 13 body states' stage values xt = x + c k, per group (constant shifts). */
static QS_ALWAYS_INLINE void body_stage(qs_rigid_q *m, const int32_t *k, const int32_t *c,
                                        int32_t *xt)
{
    qs_q_status *st = &m->status;
    const int32_t *x = m->x;
    QS_UNROLL(13)
    for (int i = QS_RIGID_X; i < QS_RIGID_VX; i++)
        xt[i] = stage1(x[i], k[i], c[G_POS], S_POS, st);
    QS_UNROLL(13)
    for (int i = QS_RIGID_VX; i < QS_RIGID_QW; i++)
        xt[i] = stage1(x[i], k[i], c[G_VEL], S_VEL, st);
    QS_UNROLL(13)
    for (int i = QS_RIGID_QW; i < QS_RIGID_P; i++)
        xt[i] = stage1(x[i], k[i], c[G_QUAT], S_QUAT, st);
    QS_UNROLL(13)
    for (int i = QS_RIGID_P; i < QS_RIGID_OMEGA1; i++)
        xt[i] = stage1(x[i], k[i], c[G_RATE], S_RATE, st);
}

/*
 * x + h/6 acc with acc = k1 + 2 k2 + 2 k3 + k4 (|acc| < 6 2^31), the rounding's remainder
 * carried: T = acc c + rem, d = round(T 2^-S), rem = T - d 2^S. acc c from acc's two parts
 * acc = ah 2^31 + al (|ah c| < 6 2^28 < 2^31: c < 2^28, init).
 */
static QS_ALWAYS_INLINE int32_t final1(int32_t x, int64_t acc, int32_t c, int s, int64_t *rem,
                                       qs_q_status *st)
{
    const int32_t ah = (int32_t)(acc >> 31);
    const int32_t al = (int32_t)((uint64_t)acc & 0x7fffffffu);
    const int64_t t = (int64_t)((uint64_t)(int64_t)(ah * c) << 31) + P(al, c) + *rem;
    const int64_t d = rsh(t, s);
    *rem = t - (int64_t)((uint64_t)d << s);
    return sat((int64_t)x + d, st);
}

/* After a step: the anchors of the points on the ground (model_rigid.c's
   contact_after_step): a point that is down keeps its anchor while k |p - anchor| <= mu N,
   else the anchor follows it to the limit; a point that touched down is held where it is;
   a point in the air is free. */
static __attribute__((noinline)) void contact_after_step(qs_rigid_q *m)
{
    qs_q_status *st = &m->status;
    const int32_t *x = m->x;
    int32_t r[3][3];
    rot_matrix(&x[QS_RIGID_QW], r);
    uint8_t held = 0;
    QS_UNROLL(13)
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        const int32_t *g = m->gear[i];
        q_point pt;
        point_state(x, r, g, &pt, st);
        if (!(pt.z < 0))
            continue;
        const int32_t delta = sat(-pt.z, st);
        const int32_t n = sat(mulk(delta, m->k_m, 30 - QS_RQ_ACC_FRAC) -
                                  rsh(P(damper(m, delta), pt.v[2]), QS_RQ_VEL_FRAC),
                              st);
        if (!(n > 0))
            continue;
        held |= (uint8_t)(1u << i);
        const int64_t px = point_xy(x, r, g, 0), py = point_xy(x, r, g, 1); /* Q30 */
        if ((m->held & (1u << i)) == 0) {
            m->anchor[i][0] = sat(rsh(px, 9), st);
            m->anchor[i][1] = sat(rsh(py, 9), st);
            continue;
        }
        /* the spring's stretch in Q30 (below 2 m inside the envelope) */
        const int32_t sx = sat(px - q21_to_q30(m->anchor[i][0]), st);
        const int32_t sy = sat(py - q21_to_q30(m->anchor[i][1]), st);
        const int32_t fx = sat(mulk(sx, m->k_m, 30 - QS_RQ_ACC_FRAC), st);
        const int32_t fy = sat(mulk(sy, m->k_m, 30 - QS_RQ_ACC_FRAC), st);
        const int32_t lim = sat(mulk(n, m->mu, 0), st);
        const uint64_t f2 = (uint64_t)P(fx, fx) + (uint64_t)P(fy, fy);
        if (f2 > (uint64_t)P(lim, lim)) {
            const int32_t keep = ratio_q30((uint32_t)lim, qs_q_isqrt64(f2), st);
            m->anchor[i][0] = sat(rsh(px - rsh(P(sx, keep), 30), 9), st);
            m->anchor[i][1] = sat(rsh(py - rsh(P(sy, keep), 30), 9), st);
        }
    }
    m->held = held;
}

void qs_rigid_q_step(qs_rigid_q *m, const int32_t cmd[QS_ROTOR_COUNT])
{
    qs_q_status *st = &m->status;
    int32_t *const x = m->x;
    int32_t *const om = &x[QS_RIGID_OMEGA1];
    /* qs_rotor_lag_prepare: each rotor's 1/tau for the step; an ideal one snaps, and the
       body takes the jump's momentum, dr = -sum (s_i J_i / Iz) delta Omega_i. */
    int32_t rate[QS_ROTOR_COUNT], c[QS_ROTOR_COUNT];
    int64_t jump = 0;
    bool steady = true;
    QS_UNROLL(13)
    for (int j = 0; j < QS_ROTOR_COUNT; j++) {
        c[j] = cmd[j];
        rate[j] = c[j] > om[j] ? m->rate_up : m->rate_down;
        if (rate[j] == 0 && om[j] != c[j]) {
            jump += P(m->j_m[2][j], c[j] - om[j]);
            om[j] = c[j];
        }
        steady = steady && (rate[j] == 0 || om[j] == c[j]);
    }
    if (jump != 0)
        x[QS_RIGID_R] = sat((int64_t)x[QS_RIGID_R] - rsh(jump, J_S + QS_RQ_OMEGA_FRAC -
                                                                   QS_RQ_RATE_FRAC),
                            st);

    q_rot rot[4];
    if (steady) {
        rotor_terms(m, om, NULL, &rot[0]);
        rot[1] = rot[2] = rot[3] = rot[0];
    } else {
        /* The lag first (it does not depend on the body): each rotor's four stages, then
           each stage's U, h, dh/dt (qs_rotor_lag_rk4). */
        int32_t os[4][QS_ROTOR_COUNT], ko[4][QS_ROTOR_COUNT];
        QS_UNROLL(13)
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            const int32_t w1 = om[j];
            const int64_t cr = P(c[j], rate[j]);
            /* The stage values lie between w1 and the command (h / tau <= 1), rounded to
               nearest: in [0, 2^31) without a clamp. */
            const int32_t k1 = lag_k(cr, w1, rate[j]);
            const int32_t w2 = (int32_t)(w1 + rsh(P(k1, m->half[G_OMEGA]), S_OMEGA));
            const int32_t k2 = lag_k(cr, w2, rate[j]);
            const int32_t w3 = (int32_t)(w1 + rsh(P(k2, m->half[G_OMEGA]), S_OMEGA));
            const int32_t k3 = lag_k(cr, w3, rate[j]);
            const int32_t w4 = (int32_t)(w1 + rsh(P(k3, m->full[G_OMEGA]), S_OMEGA));
            const int32_t k4 = lag_k(cr, w4, rate[j]);
            os[0][j] = w1;
            os[1][j] = w2;
            os[2][j] = w3;
            os[3][j] = w4;
            ko[0][j] = k1;
            ko[1][j] = k2;
            ko[2][j] = k3;
            ko[3][j] = k4;
        }
        QS_UNROLL(13)
        for (int s = 0; s < 4; s++)
            rotor_terms(m, os[s], ko[s], &rot[s]);
        /* the rotors' own RK4 sum (nothing of the body in it) */
        QS_UNROLL(13)
        for (int j = 0; j < QS_ROTOR_COUNT; j++) {
            const int64_t a = (int64_t)ko[0][j] + 2 * (int64_t)ko[1][j] +
                              2 * (int64_t)ko[2][j] + ko[3][j];
            om[j] = final1(om[j], a, m->sixth[G_OMEGA], S_OMEGA, &m->rem[QS_RIGID_OMEGA1 + j],
                           st);
        }
    }
    int32_t k[QS_RIGID_OMEGA1], xt[QS_RIGID_OMEGA1];
    int64_t acc[QS_RIGID_OMEGA1];
    body(m, x, &rot[0], k);
    QS_UNROLL(13)
    for (int i = 0; i < QS_RIGID_OMEGA1; i++)
        acc[i] = k[i];
    body_stage(m, k, m->half, xt);
    body(m, xt, &rot[1], k);
    QS_UNROLL(13)
    for (int i = 0; i < QS_RIGID_OMEGA1; i++)
        acc[i] += 2 * (int64_t)k[i];
    body_stage(m, k, m->half, xt);
    body(m, xt, &rot[2], k);
    QS_UNROLL(13)
    for (int i = 0; i < QS_RIGID_OMEGA1; i++)
        acc[i] += 2 * (int64_t)k[i];
    body_stage(m, k, m->full, xt);
    body(m, xt, &rot[3], k);
    QS_UNROLL(13)
    for (int i = 0; i < QS_RIGID_OMEGA1; i++)
        acc[i] += k[i];
    QS_UNROLL(13)
    for (int i = QS_RIGID_X; i < QS_RIGID_VX; i++)
        x[i] = final1(x[i], acc[i], m->sixth[G_POS], S_POS, &m->rem[i], st);
    QS_UNROLL(13)
    for (int i = QS_RIGID_VX; i < QS_RIGID_QW; i++)
        x[i] = final1(x[i], acc[i], m->sixth[G_VEL], S_VEL, &m->rem[i], st);
    QS_UNROLL(13)
    for (int i = QS_RIGID_QW; i < QS_RIGID_P; i++)
        x[i] = final1(x[i], acc[i], m->sixth[G_QUAT], S_QUAT, &m->rem[i], st);
    QS_UNROLL(13)
    for (int i = QS_RIGID_P; i < QS_RIGID_OMEGA1; i++)
        x[i] = final1(x[i], acc[i], m->sixth[G_RATE], S_RATE, &m->rem[i], st);

    /* |q| back to 1: q (3 - |q|^2) / 2 (one Newton step of 1/sqrt), in Q30. The squares
       are summed unsigned (4 (2^31)^2 < 2^64). */
    int32_t *const qv = &x[QS_RIGID_QW];
    const uint64_t n2 = (uint64_t)P(qv[0], qv[0]) + (uint64_t)P(qv[1], qv[1]) +
                        (uint64_t)P(qv[2], qv[2]) + (uint64_t)P(qv[3], qv[3]); /* Q60 */
    const int32_t s = sat(((int64_t)3 << 29) - (int64_t)((n2 + (UINT64_C(1) << 30)) >> 31), st);
    QS_UNROLL(13)
    for (int i = 0; i < 4; i++)
        qv[i] = sat(rsh(P(qv[i], s), 30), st);
    if (m->ground && (m->held != 0 || x[QS_RIGID_Z] < m->gear_reach))
        contact_after_step(m);
    m->steps++;
    if (m->status.saturated && m->saturated_step == 0)
        m->saturated_step = m->steps;
}

void qs_rigid_q_specific_force_q19(qs_rigid_q *m, int32_t f_b[3])
{
    q_rot rot;
    rotor_terms(m, &m->x[QS_RIGID_OMEGA1], NULL, &rot);
    int64_t a[3] = { 0, 0, 0 }, dw[3] = { 0, 0, 0 };
    f_b[0] = f_b[1] = 0;
    f_b[2] = rot.u[0];
    if (m->ground && m->x[QS_RIGID_Z] < m->gear_reach) {
        ground(m, m->x, a, dw);
        int32_t r[3][3];
        rot_matrix(&m->x[QS_RIGID_QW], r);
        int32_t aw[3];
        for (int k = 0; k < 3; k++)
            aw[k] = sat(a[k], &m->status);
        for (int k = 0; k < 3; k++)
            f_b[k] = sat((int64_t)f_b[k] +
                             rsh(P(r[0][k], aw[0]) + P(r[1][k], aw[1]) + P(r[2][k], aw[2]), 30),
                         &m->status);
    }
}

void qs_rigid_q_specific_force(qs_rigid_q *m, double f_b_m_s2[3])
{
    int32_t f[3];
    qs_rigid_q_specific_force_q19(m, f);
    for (int k = 0; k < 3; k++)
        f_b_m_s2[k] = qs_q_to_double(f[k], QS_RQ_ACC_FRAC);
}
