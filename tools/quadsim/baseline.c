/*
 * The yardstick of `quadsim bench`: the paper model (with the same motor lag) written the
 * plain way, with libm sin/cos, divisions in the right-hand side and a textbook RK4. It is
 * not the product; it is what the product's step is measured against.
 */
#include <math.h>
#include <string.h>

#include "cli.h"

typedef struct {
    double m, ix, iy, iz, l, b, d, jr, g, tau_up, tau_down;
} plain_params;

static void plain_f(const plain_params *p, const double x[16], const double cmd[4],
                    const double tau[4], double dx[16])
{
    const double *om = &x[12];
    double w1 = om[0] * om[0], w2 = om[1] * om[1], w3 = om[2] * om[2], w4 = om[3] * om[3];
    double u1 = p->b * (w1 + w2 + w3 + w4);
    double u2 = p->l * p->b * (w1 + w2 - w3 - w4);
    double u3 = p->l * p->b * (-w1 + w2 + w3 - w4);
    double u4 = p->d * (-w1 + w2 - w3 + w4);
    double w = om[0] - om[1] + om[2] - om[3];
    double phi = x[6], dphi = x[7], theta = x[8], dtheta = x[9], dpsi = x[11];
    dx[0] = x[1];
    dx[1] = u1 * sin(phi) * sin(theta) / p->m;
    dx[2] = x[3];
    dx[3] = u1 * cos(phi) * sin(theta) / p->m;
    dx[4] = x[5];
    dx[5] = u1 * cos(theta) / p->m - p->g;
    dx[6] = dphi;
    dx[7] = u2 / p->ix + (p->iy - p->iz) / p->ix * dtheta * dpsi - p->jr / p->ix * dtheta * w;
    dx[8] = dtheta;
    dx[9] = u3 / p->iy + (p->iz - p->ix) / p->iy * dphi * dpsi + p->jr / p->iy * dphi * w;
    dx[10] = dpsi;
    dx[11] = u4 / p->iz + (p->ix - p->iy) / p->iz * dphi * dtheta;
    for (int i = 0; i < 4; i++)
        dx[12 + i] = tau[i] > 0 ? (cmd[i] - om[i]) / tau[i] : 0.0;
}

void baseline_paper_run(const qs_params *qp, const double omega_rad_s[4], double dt_s,
                        uint64_t steps, uint64_t toggle_every, double x[16])
{
    const plain_params p = {
        qp->mass_kg,           qp->ixx_kg_m2,        qp->iyy_kg_m2,          qp->izz_kg_m2,
        qp->arm_m,             qp->thrust_coeff_n_s2, qp->drag_coeff_n_m_s2, qp->rotor_inertia_kg_m2,
        qp->gravity_m_s2,      qp->motor_tau_up_s,   qp->motor_tau_down_s,
    };
    double k1[16], k2[16], k3[16], k4[16], xt[16], tau[4], cmd[4];
    for (uint64_t s = 0; s < steps; s++) {
        /* The same command schedule as the model's run in cmd_bench.c. */
        const bool low = toggle_every > 0 && (s / toggle_every) % 2 == 1;
        for (int i = 0; i < 4; i++) {
            cmd[i] = low ? omega_rad_s[i] - 30.0 : omega_rad_s[i];
            tau[i] = cmd[i] > x[12 + i] ? p.tau_up : p.tau_down;
        }
        plain_f(&p, x, cmd, tau, k1);
        for (int i = 0; i < 16; i++)
            xt[i] = x[i] + dt_s / 2 * k1[i];
        plain_f(&p, xt, cmd, tau, k2);
        for (int i = 0; i < 16; i++)
            xt[i] = x[i] + dt_s / 2 * k2[i];
        plain_f(&p, xt, cmd, tau, k3);
        for (int i = 0; i < 16; i++)
            xt[i] = x[i] + dt_s * k3[i];
        plain_f(&p, xt, cmd, tau, k4);
        for (int i = 0; i < 16; i++)
            x[i] += dt_s / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
}
