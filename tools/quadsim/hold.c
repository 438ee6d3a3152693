#include "hold.h"

#include <math.h>
#include <string.h>

#include "qs/quat.h"

#define KX 1.0    /* 1/s^2 */
#define KV 1.8    /* 1/s */
#define KR 144.0  /* 1/s^2 */
#define KW 24.0   /* 1/s */

/* Invert the 4x4 a into out by Gauss-Jordan with partial pivoting; false if singular. */
static bool invert4(double a[4][4], double out[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            out[i][j] = i == j;
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int r = c + 1; r < 4; r++)
            if (fabs(a[r][c]) > fabs(a[piv][c]))
                piv = r;
        if (!(fabs(a[piv][c]) > 0))
            return false;
        for (int j = 0; j < 4; j++) {
            double t = a[c][j];
            a[c][j] = a[piv][j];
            a[piv][j] = t;
            t = out[c][j];
            out[c][j] = out[piv][j];
            out[piv][j] = t;
        }
        const double d = a[c][c];
        for (int j = 0; j < 4; j++) {
            a[c][j] /= d;
            out[c][j] /= d;
        }
        for (int r = 0; r < 4; r++) {
            if (r == c)
                continue;
            const double f = a[r][c];
            for (int j = 0; j < 4; j++) {
                a[r][j] -= f * a[c][j];
                out[r][j] -= f * out[c][j];
            }
        }
    }
    return true;
}

qs_err hold_init(hold_ctl *c, const qs_vehicle *v, const qs_params *p, const double target_m[3])
{
    if (v->model != QS_MODEL_RIGID)
        return QS_ERR_ARG;
    memset(c, 0, sizeof *c);
    memcpy(c->target_m, target_m, sizeof c->target_m);
    c->mass_kg = (double)p->mass_kg;
    c->gravity_m_s2 = (double)p->gravity_m_s2;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            c->inertia[i][j] = (double)v->m.rigid.inertia[i][j];
    c->omega_max_rad_s = (double)p->omega_max_rad_s;
    /* The mix U = scale_k sum_i coef_ki Omega_i^2 as a matrix on Omega^2 (qs/mixer.h). */
    double m[4][4];
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < 4; i++)
            m[k][i] = (double)v->m.rigid.mixer.scale[k] * (double)v->m.rigid.mixer.coef[k][i];
    return invert4(m, c->mix_inv) ? QS_OK : QS_ERR_GEOMETRY;
}

void hold_commands(const hold_ctl *c, const qs_vehicle *v, qs_scalar omega_cmd_rad_s[4])
{
    const qs_scalar *x = v->x;
    qs_scalar rs[3][3];
    qs_quat_to_matrix(&x[QS_RIGID_QW], rs);
    double r[3][3], w[3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            r[i][j] = (double)rs[i][j];
        w[i] = (double)x[QS_RIGID_P + i];
    }
    double a[3];
    for (int i = 0; i < 3; i++)
        a[i] = KX * (c->target_m[i] - (double)x[QS_RIGID_X + i]) - KV * (double)x[QS_RIGID_VX + i];
    a[2] += c->gravity_m_s2;
    const double an = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double u[4];
    u[0] = c->mass_kg * (a[0] * r[0][2] + a[1] * r[1][2] + a[2] * r[2][2]);
    /* R_d: z_d along a_d, heading north. */
    double zd[3] = { 0, 0, 1 };
    if (an > 1e-9)
        for (int i = 0; i < 3; i++)
            zd[i] = a[i] / an;
    double yd[3] = { 0, zd[2], -zd[1] }; /* z_d x e_x */
    const double yn = sqrt(yd[1] * yd[1] + yd[2] * yd[2]);
    if (yn > 1e-9) {
        yd[1] /= yn;
        yd[2] /= yn;
    } else {
        yd[1] = 1;
        yd[2] = 0;
    }
    const double xd[3] = { yd[1] * zd[2] - yd[2] * zd[1], yd[2] * zd[0] - yd[0] * zd[2],
                           yd[0] * zd[1] - yd[1] * zd[0] };
    const double rd[3][3] = { { xd[0], yd[0], zd[0] }, { xd[1], yd[1], zd[1] },
                              { xd[2], yd[2], zd[2] } };
    /* E = R_d^T R - R^T R_d (skew); e_R = vee(E) / 2. */
    double e[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += rd[k][i] * r[k][j] - r[k][i] * rd[k][j];
            e[i][j] = s;
        }
    const double er[3] = { 0.5 * e[2][1], 0.5 * e[0][2], 0.5 * e[1][0] };
    double iw[3], acc[3];
    for (int i = 0; i < 3; i++) {
        iw[i] = c->inertia[i][0] * w[0] + c->inertia[i][1] * w[1] + c->inertia[i][2] * w[2];
        acc[i] = -KR * er[i] - KW * w[i];
    }
    for (int i = 0; i < 3; i++)
        u[1 + i] = c->inertia[i][0] * acc[0] + c->inertia[i][1] * acc[1] +
                   c->inertia[i][2] * acc[2];
    u[1] += w[1] * iw[2] - w[2] * iw[1];
    u[2] += w[2] * iw[0] - w[0] * iw[2];
    u[3] += w[0] * iw[1] - w[1] * iw[0];
    const double w2max = c->omega_max_rad_s * c->omega_max_rad_s;
    for (int i = 0; i < 4; i++) {
        double s = 0;
        for (int k = 0; k < 4; k++)
            s += c->mix_inv[i][k] * u[k];
        s = s < 0 ? 0 : s > w2max ? w2max : s;
        omega_cmd_rad_s[i] = (qs_scalar)sqrt(s);
    }
}
