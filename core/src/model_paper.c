#include "qs/model_paper.h"
#include "qs/vehicle.h"

qs_err qs_paper_init(qs_paper_model *m, const qs_params *p, const qs_frame *f)
{
    if (m == NULL || p == NULL || f == NULL)
        return QS_ERR_ARG;
    qs_err err = qs_mixer_init(&m->mixer, f);
    if (err != QS_OK)
        return err;
    m->inv_mass_1_kg = QS_K(1.0) / p->mass_kg;
    m->gravity_m_s2 = p->gravity_m_s2;
    qs_euler_terms_init(p, &m->euler);
    m->jx = p->rotor_inertia_kg_m2 / p->ixx_kg_m2;
    m->jy = p->rotor_inertia_kg_m2 / p->iyy_kg_m2;
    return QS_OK;
}

/* sin and cos of the two tilt angles at one RK4 stage. */
typedef struct paper_trig {
    qs_scalar s_phi, c_phi, s_theta, c_theta;
} paper_trig;

/* The 12 body derivatives of eq. (6), (10), (11) with U, w and the angles' sin/cos given. */
static inline void paper_body(const qs_paper_model *m, const qs_scalar *x, const qs_scalar u[4],
                              qs_scalar w, const paper_trig *t, qs_scalar *dxdt)
{
    const qs_scalar dphi = x[QS_PAPER_DPHI], dtheta = x[QS_PAPER_DTHETA], dpsi = x[QS_PAPER_DPSI];
    /* Thrust acceleration along the paper's tilt vector, eq. (6) with -g. */
    const qs_scalar a_thrust = u[0] * m->inv_mass_1_kg;
    const qs_scalar a_tilt = a_thrust * t->s_theta;

    dxdt[QS_PAPER_X] = x[QS_PAPER_VX];
    dxdt[QS_PAPER_VX] = a_tilt * t->s_phi;
    dxdt[QS_PAPER_Y] = x[QS_PAPER_VY];
    dxdt[QS_PAPER_VY] = a_tilt * t->c_phi;
    dxdt[QS_PAPER_Z] = x[QS_PAPER_VZ];
    dxdt[QS_PAPER_VZ] = a_thrust * t->c_theta - m->gravity_m_s2;
    /* Eq. (10)/(11): torques over inertia, Euler coupling, rotor gyroscopic terms. */
    dxdt[QS_PAPER_PHI] = dphi;
    dxdt[QS_PAPER_DPHI] = u[1] * m->euler.inv_ix + m->euler.kx * dtheta * dpsi - m->jx * dtheta * w;
    dxdt[QS_PAPER_THETA] = dtheta;
    dxdt[QS_PAPER_DTHETA] = u[2] * m->euler.inv_iy + m->euler.ky * dphi * dpsi + m->jy * dphi * w;
    dxdt[QS_PAPER_PSI] = dpsi;
    dxdt[QS_PAPER_DPSI] = u[3] * m->euler.inv_iz + m->euler.kz * dphi * dtheta;
}

/* Motor lag derivatives (qs/rotor_lag.h). */
static inline void paper_rotors(const qs_scalar *x, const qs_rotor_input *in, qs_scalar *dxdt)
{
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        dxdt[QS_PAPER_OMEGA1 + i] =
            (in->omega_cmd_rad_s[i] - x[QS_PAPER_OMEGA1 + i]) * in->rate_1_s[i];
}

void qs_paper_deriv(const qs_paper_model *m, const qs_scalar x[QS_PAPER_NX],
                    const qs_rotor_input *in, qs_scalar dxdt[QS_PAPER_NX])
{
    qs_scalar u[4], w;
    qs_mixer_apply(&m->mixer, &x[QS_PAPER_OMEGA1], u, &w);
    paper_trig t;
    qs_sincos(x[QS_PAPER_PHI], &t.s_phi, &t.c_phi);
    qs_sincos(x[QS_PAPER_THETA], &t.s_theta, &t.c_theta);
    paper_body(m, x, u, w, &t, dxdt);
    paper_rotors(x, in, dxdt);
}

void qs_paper_body_deriv(const qs_paper_model *m, const qs_scalar x[QS_PAPER_NX],
                         const qs_scalar u[4], qs_scalar w_rad_s,
                         qs_scalar dxdt[QS_PAPER_OMEGA1])
{
    paper_trig t;
    qs_sincos(x[QS_PAPER_PHI], &t.s_phi, &t.c_phi);
    qs_sincos(x[QS_PAPER_THETA], &t.s_theta, &t.c_theta);
    paper_body(m, x, u, w_rad_s, &t, dxdt);
}

/*
 * sin and cos of a + delta from s0 = sin a, c0 = cos a (the angle addition theorem), for a
 * stage angle a little away from the step's start. For |delta| <= 1/32 the series of sin
 * delta to delta^7 and of cos delta to delta^8 are exact to < 2^-60 relative (float: to
 * delta^3 and delta^4, < 2^-26), so the result is as accurate as qs_sincos (<= 2 ulp) at about half the work; larger steps take the full
 * qs_sincos. Evaluating at the exact sum a + delta, unrounded, is (if anything) closer to
 * the RK4 stage value than rounding it first.
 */
static inline void shifted_sincos(qs_scalar a, qs_scalar s0, qs_scalar c0, qs_scalar delta,
                                  qs_scalar *s, qs_scalar *c)
{
    if (!(qs_abs(delta) <= QS_K(0.03125))) {
        qs_sincos(a + delta, s, c);
        return;
    }
    const qs_scalar z = delta * delta;
#if QS_SCALAR_FLOAT
    /* float needs two terms less: for |d| <= 1/32 the first dropped ones, d z^2/120 and
       z^3/720, are below 8e-9 |d| and 1.3e-12, under float's 6e-8 half-ulp */
    const qs_scalar sd = delta + delta * z * QS_K(-1.0 / 6.0);
    const qs_scalar cd_minus_1 = z * (QS_K(-0.5) + z * QS_K(1.0 / 24.0));
#else
    /* sin d = d (1 - z/6 + z^2/120 - z^3/5040), cos d = 1 - z/2 + z^2/24 - z^3/720 + z^4/40320 */
    const qs_scalar sd =
        delta + delta * z *
                    (QS_K(-1.0 / 6.0) + z * (QS_K(1.0 / 120.0) + z * QS_K(-1.0 / 5040.0)));
    const qs_scalar cd_minus_1 =
        z * (QS_K(-0.5) + z * (QS_K(1.0 / 24.0) +
                               z * (QS_K(-1.0 / 720.0) + z * QS_K(1.0 / 40320.0))));
#endif
    /* sin(a+d) = s0 + (s0 (cos d - 1) + c0 sin d); cos(a+d) = c0 + (c0 (cos d - 1) - s0 sin d) */
    *s = s0 + (s0 * cd_minus_1 + c0 * sd);
    *c = c0 + (c0 * cd_minus_1 - s0 * sd);
}

/* Stage trig from the step's start values and the stage's angle offsets. */
static inline void stage_trig(const qs_scalar *x0, const paper_trig *t0, qs_scalar d_phi,
                              qs_scalar d_theta, paper_trig *t)
{
    shifted_sincos(x0[QS_PAPER_PHI], t0->s_phi, t0->c_phi, d_phi, &t->s_phi, &t->c_phi);
    shifted_sincos(x0[QS_PAPER_THETA], t0->s_theta, t0->c_theta, d_theta, &t->s_theta,
                   &t->c_theta);
}

/* What a stage sees of the rotors: U1..U4 (N, N m) and w (rad/s). */
typedef struct paper_mix {
    qs_scalar u[4], w;
} paper_mix;

/*
 * k = f(xt) at a later stage: xt's tilt angles are x's plus c times the previous stage's
 * rates (k on entry), so their sin/cos are shifted from t0.
 */
static QS_ALWAYS_INLINE void paper_stage(const qs_paper_model *m, const qs_scalar *x,
                                         const qs_scalar *xt, const paper_trig *t0, qs_scalar c,
                                         const paper_mix *mix, qs_scalar *k)
{
    paper_trig t;
    stage_trig(x, t0, c * k[QS_PAPER_PHI], c * k[QS_PAPER_THETA], &t);
    paper_body(m, xt, mix->u, mix->w, &t, k);
}

/*
 * The 12 body states through the four stages (k1 at x, k2 at x + h/2 k1, k3 at
 * x + h/2 k2, k4 at x + h k3), their sums unrolled; acc, k, xt: locals, which the compiler
 * keeps in registers instead of storing every k. Stage s sees the rotors mix[s * stride]
 * (steady: stride 0, the step's at every stage).
 */
static __attribute__((noinline)) qs_scalar paper_step_body(const qs_paper_model *m,
                                                           const qs_rk4 *ws, qs_scalar *x,
                                                           const paper_mix *mix, size_t stride)
{
    const size_t n = QS_PAPER_OMEGA1;
    qs_scalar acc[QS_PAPER_OMEGA1], k[QS_PAPER_OMEGA1], xt[QS_PAPER_OMEGA1];
    paper_trig t0;
    qs_sincos(x[QS_PAPER_PHI], &t0.s_phi, &t0.c_phi);
    qs_sincos(x[QS_PAPER_THETA], &t0.s_theta, &t0.c_theta);
    paper_body(m, x, mix->u, mix->w, &t0, k);
    qs_rk4_first(acc, xt, x, k, ws->half_h_s, n, true);
    paper_stage(m, x, xt, &t0, ws->half_h_s, &mix[stride], k);
    qs_rk4_next(acc, xt, x, k, ws->half_h_s, n, true);
    paper_stage(m, x, xt, &t0, ws->half_h_s, &mix[2 * stride], k);
    qs_rk4_next(acc, xt, x, k, ws->h_s, n, true);
    paper_stage(m, x, xt, &t0, ws->h_s, &mix[3 * stride], k);
    return qs_rk4_last(x, acc, k, ws->sixth_h_s, n, true);
}

/*
 * The motor-lag step (16 states), RK4 of qs/rk4.h term for term. The rotors' lag does not
 * depend on the body, so their four stages come first (each rotor's in registers), then
 * each stage's U and w, then the body's 12 states as in the steady step.
 */
static __attribute__((noinline)) qs_scalar paper_step_lag(const qs_paper_model *m,
                                                          const qs_rk4 *ws, qs_scalar *x,
                                                          const qs_scalar *omega_cmd_rad_s,
                                                          const qs_scalar *rate_1_s)
{
    qs_scalar om[4][QS_ROTOR_COUNT], kr[4][QS_ROTOR_COUNT]; /* each stage's Omega, dOmega/dt */
    qs_scalar *const omega = &x[QS_PAPER_OMEGA1];
    qs_rotor_lag_rk4(ws, omega, omega_cmd_rad_s, rate_1_s, om, kr);
    paper_mix mix[4];
    const qs_scalar *const spin = m->mixer.spin;
    QS_UNROLL(4)
    for (int s = 0; s < 4; s++) {
        const qs_scalar *const o = om[s];
        mix[s].w = spin[0] * o[0] + spin[1] * o[1] + spin[2] * o[2] + spin[3] * o[3];
    }
    qs_mixer_apply_stages(&m->mixer, (const qs_scalar(*)[QS_ROTOR_COUNT])om,
                          (qs_scalar *const[4]){ mix[0].u, mix[1].u, mix[2].u, mix[3].u });
    /* The guard's sum in state order: the body's, then the rotors'. */
    qs_scalar sum = paper_step_body(m, ws, x, mix, 1);
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        sum += qs_abs(omega[i]);
    return sum;
}

/*
 * The RK4 step of qs/rk4.h written out for this model, with two savings that do not change
 * the method: the tilt angles' sin/cos are evaluated in full once per step and shifted to
 * each stage's angle (shifted_sincos); and when no rotor speed can change during the step
 * (ideal motors, or rotors at their command) U1..U4 and w are computed once, the rotor
 * states skipped: their stage values would be bit-for-bit the start values anyway.
 */
static QS_ALWAYS_INLINE qs_scalar paper_step(const qs_paper_model *m, const qs_rotor_lag *lag,
                                             const qs_rk4 *ws, qs_scalar *x,
                                             const qs_scalar *omega_cmd_rad_s)
{
    qs_rotor_input in;
    qs_rotor_lag_prepare(lag, &x[QS_PAPER_OMEGA1], omega_cmd_rad_s, &in);
    bool steady = true;
    QS_UNROLL(4)
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        steady = steady && (in.rate_1_s[i] == 0 || x[QS_PAPER_OMEGA1 + i] == in.omega_cmd_rad_s[i]);
    if (steady) {
        paper_mix mix;
        qs_mixer_apply(&m->mixer, &x[QS_PAPER_OMEGA1], mix.u, &mix.w);
        return paper_step_body(m, ws, x, &mix, 0);
    }
    /* The rates apart: with in itself not handed on, its copy of the commands is not
       stored. */
    const qs_scalar rate[QS_ROTOR_COUNT] = { in.rate_1_s[0], in.rate_1_s[1], in.rate_1_s[2],
                                             in.rate_1_s[3] };
    return paper_step_lag(m, ws, x, omega_cmd_rad_s, rate);
}

qs_scalar qs_paper_step(const qs_paper_model *m, const qs_rotor_lag *lag, const qs_rk4 *ws,
                        qs_scalar x[QS_PAPER_NX], const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    return paper_step(m, lag, ws, x, omega_cmd_rad_s);
}

/* The model's class (qs/vehicle.h): the step above with the vehicle's parts, no extra call. */
static qs_err vehicle_init(qs_vehicle *v, const qs_params *p, const qs_frame *f, bool ground)
{
    (void)ground;
    return qs_paper_init(&v->m.paper, p, f);
}

static qs_scalar vehicle_step(qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    return paper_step(&v->m.paper, &v->lag, &v->rk4, v->x, omega_cmd_rad_s);
}

const qs_model_class qs_model_paper = { QS_MODEL_PAPER, false, vehicle_init, vehicle_step };
