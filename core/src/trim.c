#include "qs/trim.h"

#include <math.h>

/* Solve the n x n system (n <= 4) m x = rhs in place by Gaussian elimination with partial
   pivoting. Returns false when a pivot is 0 (a singular m). */
static bool solve(int n, double m[4][4], double rhs[4], double x[4])
{
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(m[r][c]) > fabs(m[piv][c]))
                piv = r;
        if (m[piv][c] == 0)
            return false;
        if (piv != c) {
            for (int k = 0; k < n; k++) {
                const double t = m[c][k];
                m[c][k] = m[piv][k];
                m[piv][k] = t;
            }
            const double t = rhs[c];
            rhs[c] = rhs[piv];
            rhs[piv] = t;
        }
        for (int r = c + 1; r < n; r++) {
            const double f = m[r][c] / m[c][c];
            for (int k = c; k < n; k++)
                m[r][k] -= f * m[c][k];
            rhs[r] -= f * rhs[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        double s = rhs[r];
        for (int k = r + 1; k < n; k++)
            s -= m[r][k] * x[k];
        x[r] = s / m[r][r];
    }
    return true;
}

/*
 * The smallest W (2-norm) with coef_k . W = (1, 0, 0, 0)_k over the rows k of the mix that
 * are not all zero: W = C^T (C C^T)^-1 e_1. With all four rows this is C^-1 e_1, the one
 * solution; a frame without yaw drag (d = 0: a zero yaw row) leaves one degree of freedom,
 * and the smallest W spreads the thrust as evenly as the other rows allow. For a symmetric
 * frame C C^T = 4 I exactly (the rows are orthogonal +-1 vectors), so every W_i is 1/4 to
 * the bit. Returns false when the rows used are dependent (no trim direction).
 */
static bool trim_direction(const qs_mixer *mx, double w[QS_ROTOR_COUNT])
{
    double c[4][QS_ROTOR_COUNT];
    int n = 0;
    for (int k = 0; k < 4; k++) {
        bool zero = true;
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            zero = zero && mx->coef[k][i] == 0;
        if (zero && k > 0)
            continue;
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            c[n][i] = (double)mx->coef[k][i];
        n++;
    }
    double g[4][4], rhs[4] = { 1, 0, 0, 0 }, z[4];
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) {
            double sum = 0;
            for (int i = 0; i < QS_ROTOR_COUNT; i++)
                sum += c[a][i] * c[b][i];
            g[a][b] = sum;
        }
    if (!solve(n, g, rhs, z))
        return false;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        double sum = 0;
        for (int a = 0; a < n; a++)
            sum += c[a][i] * z[a];
        w[i] = sum;
    }
    return true;
}

static double max3_abs(qs_scalar a, qs_scalar b, qs_scalar c)
{
    double m = fabs((double)a);
    if (fabs((double)b) > m)
        m = fabs((double)b);
    if (fabs((double)c) > m)
        m = fabs((double)c);
    return m;
}

qs_err qs_trim_hover(const qs_vehicle *v, const qs_params *p, qs_trim *out)
{
    if (v == NULL || p == NULL || out == NULL ||
        (v->model != QS_MODEL_PAPER && v->model != QS_MODEL_RIGID))
        return QS_ERR_ARG;
    const bool rigid = v->model == QS_MODEL_RIGID;
    const qs_mixer *mx = rigid ? &v->m.rigid.mixer : &v->m.paper.mixer;
    const double g = (double)p->gravity_m_s2, mass = (double)p->mass_kg;

    /* Row k of the mix is scale_k sum_i coef_ki W_i, so W = (M g / scale_0) y with
       coef y = (1, 0, 0, 0) (trim_direction). */
    double w[QS_ROTOR_COUNT];
    if (!trim_direction(mx, w)) {
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            out->omega_rad_s[i] = 0;
        out->accel_m_s2 = out->ang_accel_rad_s2 = (double)INFINITY;
        out->accel_tol_m_s2 = out->ang_accel_tol_rad_s2 = 0;
        return QS_ERR_GEOMETRY;
    }
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        w[i] *= mass * g / (double)mx->scale[0];
    bool ok = true;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const double om = w[i] >= 0 ? sqrt(w[i]) : -sqrt(-w[i]);
        out->omega_rad_s[i] = (qs_scalar)om;
        ok = ok && w[i] > 0 && out->omega_rad_s[i] <= p->omega_max_rad_s;
    }

    /* The tolerances: the model's sums cancel terms of size M g (force) and |x_i| b_i W_i,
       d_i W_i (torques); a few roundings of each is all the residual may be. */
    double torque_n_m = 0;
    for (int k = 1; k < 4; k++)
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            torque_n_m += fabs((double)mx->scale[k] * (double)mx->coef[k][i] * (w[i] > 0 ? w[i] : 0));
    const double eps = QS_SCALAR_EPSILON;
    double i_min = (double)p->ixx_kg_m2;
    if ((double)p->iyy_kg_m2 < i_min)
        i_min = (double)p->iyy_kg_m2;
    if ((double)p->izz_kg_m2 < i_min)
        i_min = (double)p->izz_kg_m2;
    out->accel_tol_m_s2 = 64 * eps * g;
    out->ang_accel_tol_rad_s2 = 64 * eps * torque_n_m / i_min;

    /* The check, by the model's own code, at rest and level with ideal motors. */
    qs_scalar x[QS_STATE_MAX] = { 0 }, dxdt[QS_STATE_MAX] = { 0 }, u[4], wsum;
    const size_t r1 = qs_model_rotor_index(v->model);
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        x[r1 + (size_t)i] = out->omega_rad_s[i] > 0 ? out->omega_rad_s[i] : 0;
    qs_mixer_apply(mx, &x[r1], u, &wsum);
    if (rigid) {
        qs_rigid_model free_flight = v->m.rigid;
        free_flight.ground = false;
        free_flight.has_ge = false; /* hover trim: free air, no ground, still air */
        free_flight.wind_w_m_s[0] = free_flight.wind_w_m_s[1] = free_flight.wind_w_m_s[2] = 0;
        x[QS_RIGID_QW] = QS_K(1.0);
        qs_rigid_body_deriv(&free_flight, x, u, wsum, dxdt);
        out->accel_m_s2 = max3_abs(dxdt[QS_RIGID_VX], dxdt[QS_RIGID_VY], dxdt[QS_RIGID_VZ]);
        out->ang_accel_rad_s2 = max3_abs(dxdt[QS_RIGID_P], dxdt[QS_RIGID_Q], dxdt[QS_RIGID_R]);
    } else {
        qs_paper_body_deriv(&v->m.paper, x, u, wsum, dxdt);
        out->accel_m_s2 = max3_abs(dxdt[QS_PAPER_VX], dxdt[QS_PAPER_VY], dxdt[QS_PAPER_VZ]);
        out->ang_accel_rad_s2 =
            max3_abs(dxdt[QS_PAPER_DPHI], dxdt[QS_PAPER_DTHETA], dxdt[QS_PAPER_DPSI]);
    }
    ok = ok && out->accel_m_s2 <= out->accel_tol_m_s2 &&
         out->ang_accel_rad_s2 <= out->ang_accel_tol_rad_s2;
    return ok ? QS_OK : QS_ERR_TRIM;
}
