#include "qs/model_paper.h"

qs_err qs_paper_init(qs_paper_model *m, const qs_params *p, const qs_frame *f)
{
    if (m == NULL || p == NULL || f == NULL)
        return QS_ERR_ARG;
    qs_err err = qs_mixer_init(&m->mixer, f);
    if (err != QS_OK)
        return err;
    const qs_scalar ix = p->ixx_kg_m2, iy = p->iyy_kg_m2, iz = p->izz_kg_m2;
    m->inv_mass_1_kg = QS_K(1.0) / p->mass_kg;
    m->gravity_m_s2 = p->gravity_m_s2;
    m->inv_ix = QS_K(1.0) / ix;
    m->inv_iy = QS_K(1.0) / iy;
    m->inv_iz = QS_K(1.0) / iz;
    m->kx = (iy - iz) / ix;
    m->ky = (iz - ix) / iy;
    m->kz = (ix - iy) / iz;
    m->jx = p->rotor_inertia_kg_m2 / ix;
    m->jy = p->rotor_inertia_kg_m2 / iy;
    return QS_OK;
}

/* Inline body shared by qs_paper_deriv and the specialised step below. */
static inline void paper_deriv(const qs_paper_model *m, const qs_scalar *x,
                               const qs_rotor_input *in, qs_scalar *dxdt)
{
    const qs_scalar *omega = &x[QS_PAPER_OMEGA1];
    qs_scalar u[4], w;
    qs_mixer_apply(&m->mixer, omega, u, &w);

    qs_scalar s_phi, c_phi, s_theta, c_theta;
    qs_sincos(x[QS_PAPER_PHI], &s_phi, &c_phi);
    qs_sincos(x[QS_PAPER_THETA], &s_theta, &c_theta);

    const qs_scalar dphi = x[QS_PAPER_DPHI], dtheta = x[QS_PAPER_DTHETA], dpsi = x[QS_PAPER_DPSI];
    /* Thrust acceleration along the paper's tilt vector, eq. (6) with -g. */
    const qs_scalar a_thrust = u[0] * m->inv_mass_1_kg;
    const qs_scalar a_tilt = a_thrust * s_theta;

    dxdt[QS_PAPER_X] = x[QS_PAPER_VX];
    dxdt[QS_PAPER_VX] = a_tilt * s_phi;
    dxdt[QS_PAPER_Y] = x[QS_PAPER_VY];
    dxdt[QS_PAPER_VY] = a_tilt * c_phi;
    dxdt[QS_PAPER_Z] = x[QS_PAPER_VZ];
    dxdt[QS_PAPER_VZ] = a_thrust * c_theta - m->gravity_m_s2;
    /* Eq. (10)/(11): torques over inertia, Euler coupling, rotor gyroscopic terms. */
    dxdt[QS_PAPER_PHI] = dphi;
    dxdt[QS_PAPER_DPHI] = u[1] * m->inv_ix + m->kx * dtheta * dpsi - m->jx * dtheta * w;
    dxdt[QS_PAPER_THETA] = dtheta;
    dxdt[QS_PAPER_DTHETA] = u[2] * m->inv_iy + m->ky * dphi * dpsi + m->jy * dphi * w;
    dxdt[QS_PAPER_PSI] = dpsi;
    dxdt[QS_PAPER_DPSI] = u[3] * m->inv_iz + m->kz * dphi * dtheta;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        dxdt[QS_PAPER_OMEGA1 + i] = (in->omega_cmd_rad_s[i] - omega[i]) * in->rate_1_s[i];
}

void qs_paper_deriv(const qs_paper_model *m, const qs_scalar x[QS_PAPER_NX],
                    const qs_rotor_input *in, qs_scalar dxdt[QS_PAPER_NX])
{
    paper_deriv(m, x, in, dxdt);
}

static void paper_deriv_fn(const void *model, const qs_scalar *x, const void *input,
                           qs_scalar *dxdt)
{
    paper_deriv((const qs_paper_model *)model, x, (const qs_rotor_input *)input, dxdt);
}

void qs_paper_step(const qs_paper_model *m, const qs_rotor_lag *lag, qs_rk4 *ws,
                   qs_scalar x[QS_PAPER_NX], const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    qs_rotor_input in;
    qs_rotor_lag_prepare(lag, &x[QS_PAPER_OMEGA1], omega_cmd_rad_s, &in);
    qs_rk4_step_inline(ws, paper_deriv_fn, m, &in, x, QS_PAPER_NX);
}
