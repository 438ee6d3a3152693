#include "qs/linearize.h"

#include <math.h>
#include <string.h>

#include "qs/mixer.h"
#include "qs/model_rigid.h"
#include "qs/names.h"

const char *const qs_lin_inputs_names[QS_LIN_INPUTS_COUNT] = { "omega", "u" };

static const char *const paper_names[QS_LIN_NX] = {
    "x", "vx", "y", "vy", "z", "vz", "phi", "dphi", "theta", "dtheta", "psi", "dpsi",
};
static const char *const rigid_names[QS_LIN_NX] = {
    "x", "y", "z", "vx", "vy", "vz", "ex", "ey", "ez", "p", "q", "r",
};
static const char *const omega_names[4] = { "omega1", "omega2", "omega3", "omega4" };
static const char *const u_names[5] = { "U1", "U2", "U3", "U4", "w" };

qs_err qs_lin_inputs_by_name(const char *name, qs_lin_inputs *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    const int i = qs_name_index(qs_lin_inputs_names, QS_LIN_INPUTS_COUNT, name);
    if (i < 0)
        return QS_ERR_UNKNOWN_NAME;
    *out = (qs_lin_inputs)i;
    return QS_OK;
}

size_t qs_lin_input_count(qs_lin_inputs k)
{
    return k == QS_LIN_OMEGA ? 4 : k == QS_LIN_U ? 5 : 0;
}

const char *qs_lin_input_name(qs_lin_inputs k, size_t j)
{
    if (j >= qs_lin_input_count(k))
        return NULL;
    return k == QS_LIN_OMEGA ? omega_names[j] : u_names[j];
}

const char *qs_lin_state_name(qs_model_id id, size_t i)
{
    if (i >= QS_LIN_NX)
        return NULL;
    return id == QS_MODEL_PAPER ? paper_names[i] : id == QS_MODEL_RIGID ? rigid_names[i] : NULL;
}

/* -0.0 -> +0.0, so that a printed zero entry reads 0. */
static double unsign_zero(double v)
{
    return v + 0.0;
}

static void lin_clear(qs_lin *out, qs_model_id id, qs_lin_inputs k)
{
    memset(out, 0, sizeof *out);
    out->model = id;
    out->inputs = k;
    out->nu = qs_lin_input_count(k);
}

/* B = B_U dU/dOmega: rows of B_U (12 x 5) times the mixer's derivative at omega0. */
static void omega_columns(const qs_mixer *mx, const qs_scalar omega0[QS_ROTOR_COUNT],
                          double bu[QS_LIN_NX][QS_LIN_NU_MAX],
                          double b[QS_LIN_NX][QS_LIN_NU_MAX])
{
    double d[5][QS_ROTOR_COUNT]; /* dU_k/dOmega_i = 2 M_ki Omega_i, dw/dOmega_i = s_i */
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        for (int k = 0; k < 4; k++)
            d[k][i] = 2.0 * (double)mx->scale[k] * (double)mx->coef[k][i] * (double)omega0[i];
        d[4][i] = (double)mx->spin[i];
    }
    for (int r = 0; r < QS_LIN_NX; r++)
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            double s = 0;
            for (int k = 0; k < 5; k++)
                s += bu[r][k] * d[k][i];
            b[r][i] = unsign_zero(s);
        }
}

qs_err qs_lin_paper(const qs_paper_model *m, const qs_scalar x0[QS_PAPER_NX], qs_lin_inputs k,
                    qs_lin *out)
{
    if (m == NULL || x0 == NULL || out == NULL || qs_lin_input_count(k) == 0)
        return QS_ERR_ARG;
    lin_clear(out, QS_MODEL_PAPER, k);
    qs_scalar us[4], ws;
    qs_mixer_apply(&m->mixer, &x0[QS_PAPER_OMEGA1], us, &ws);
    const double inv_m = (double)m->inv_mass_1_kg, a = (double)us[0] * inv_m, w = (double)ws;
    const double sp = sin((double)x0[QS_PAPER_PHI]), cp = cos((double)x0[QS_PAPER_PHI]);
    const double st = sin((double)x0[QS_PAPER_THETA]), ct = cos((double)x0[QS_PAPER_THETA]);
    const double dphi = (double)x0[QS_PAPER_DPHI], dtheta = (double)x0[QS_PAPER_DTHETA],
                 dpsi = (double)x0[QS_PAPER_DPSI];
    const double kx = (double)m->euler.kx, ky = (double)m->euler.ky, kz = (double)m->euler.kz;
    const double jx = (double)m->jx, jy = (double)m->jy;

    /* f0: the model's own derivative at the point. */
    qs_scalar f[QS_PAPER_OMEGA1];
    qs_paper_body_deriv(m, x0, us, ws, f);
    for (int i = 0; i < QS_LIN_NX; i++)
        out->f0[i] = (double)f[i];

    double(*A)[QS_LIN_NX] = out->a;
    A[QS_PAPER_X][QS_PAPER_VX] = 1;
    A[QS_PAPER_Y][QS_PAPER_VY] = 1;
    A[QS_PAPER_Z][QS_PAPER_VZ] = 1;
    A[QS_PAPER_PHI][QS_PAPER_DPHI] = 1;
    A[QS_PAPER_THETA][QS_PAPER_DTHETA] = 1;
    A[QS_PAPER_PSI][QS_PAPER_DPSI] = 1;
    /* ddx = a sin(phi) sin(theta), ddy = a cos(phi) sin(theta), ddz = a cos(theta) - g */
    A[QS_PAPER_VX][QS_PAPER_PHI] = a * cp * st;
    A[QS_PAPER_VX][QS_PAPER_THETA] = a * sp * ct;
    A[QS_PAPER_VY][QS_PAPER_PHI] = -a * sp * st;
    A[QS_PAPER_VY][QS_PAPER_THETA] = a * cp * ct;
    A[QS_PAPER_VZ][QS_PAPER_THETA] = -a * st;
    /* ddphi = U2/Ix + kx dtheta dpsi - jx dtheta w, and the like (eq. 10-11) */
    A[QS_PAPER_DPHI][QS_PAPER_DTHETA] = kx * dpsi - jx * w;
    A[QS_PAPER_DPHI][QS_PAPER_DPSI] = kx * dtheta;
    A[QS_PAPER_DTHETA][QS_PAPER_DPHI] = ky * dpsi + jy * w;
    A[QS_PAPER_DTHETA][QS_PAPER_DPSI] = ky * dphi;
    A[QS_PAPER_DPSI][QS_PAPER_DPHI] = kz * dtheta;
    A[QS_PAPER_DPSI][QS_PAPER_DTHETA] = kz * dphi;
    for (int i = 0; i < QS_LIN_NX; i++)
        for (int j = 0; j < QS_LIN_NX; j++)
            A[i][j] = unsign_zero(A[i][j]);

    double bu[QS_LIN_NX][QS_LIN_NU_MAX] = { { 0 } };
    bu[QS_PAPER_VX][0] = sp * st * inv_m;
    bu[QS_PAPER_VY][0] = cp * st * inv_m;
    bu[QS_PAPER_VZ][0] = ct * inv_m;
    bu[QS_PAPER_DPHI][1] = (double)m->euler.inv_ix;
    bu[QS_PAPER_DTHETA][2] = (double)m->euler.inv_iy;
    bu[QS_PAPER_DPSI][3] = (double)m->euler.inv_iz;
    bu[QS_PAPER_DPHI][4] = -jx * dtheta;
    bu[QS_PAPER_DTHETA][4] = jy * dphi;
    if (k == QS_LIN_U) {
        for (int i = 0; i < QS_LIN_NX; i++)
            for (int j = 0; j < 5; j++)
                out->b[i][j] = unsign_zero(bu[i][j]);
    } else {
        omega_columns(&m->mixer, &x0[QS_PAPER_OMEGA1], bu, out->b);
    }
    return QS_OK;
}

/* ---- numeric Jacobians ---- */

typedef struct lin_ctx {
    qs_model_id id;
    const qs_paper_model *paper;
    qs_rigid_model rigid; /* a copy with the ground contact off */
    const qs_mixer *mixer;
    qs_scalar x0[QS_STATE_MAX];
    double q0[4]; /* rigid: operating attitude */
} lin_ctx;

/* q = a (x) b (Hamilton), double. */
static void quat_mul(const double a[4], const double b[4], double q[4])
{
    q[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    q[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    q[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    q[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/*
 * The state derivative in linearisation coordinates at state x (model order; for the rigid
 * model its attitude is replaced by q0 (x) exp(e/2)) with generalised inputs u, w.
 */
static void lin_eval(const lin_ctx *c, const qs_scalar *x_in, const double e[3],
                     const qs_scalar u[4], qs_scalar w, double fe[QS_LIN_NX])
{
    qs_scalar f[QS_STATE_MAX];
    if (c->id == QS_MODEL_PAPER) {
        qs_paper_body_deriv(c->paper, x_in, u, w, f);
        for (int i = 0; i < QS_LIN_NX; i++)
            fe[i] = (double)f[i];
        return;
    }
    qs_scalar x[QS_RIGID_NX];
    memcpy(x, x_in, sizeof x);
    const double th = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double dq[4] = { 1, 0, 0, 0 }, q[4];
    if (th > 0) {
        const double s = sin(0.5 * th) / th;
        dq[0] = cos(0.5 * th);
        dq[1] = s * e[0];
        dq[2] = s * e[1];
        dq[3] = s * e[2];
    }
    quat_mul(c->q0, dq, q);
    for (int i = 0; i < 4; i++)
        x[QS_RIGID_QW + i] = (qs_scalar)q[i];
    qs_rigid_body_deriv(&c->rigid, x, u, w, f);
    for (int i = 0; i < 6; i++)
        fe[i] = (double)f[QS_RIGID_X + i];
    for (int i = 0; i < 3; i++)
        fe[9 + i] = (double)f[QS_RIGID_P + i];
    /* de/dt = Jr^-1(e) w_b = w + e x w / 2 + c(|e|) e x (e x w) */
    const double wb[3] = { (double)x[QS_RIGID_P], (double)x[QS_RIGID_Q], (double)x[QS_RIGID_R] };
    double exw[3], exexw[3];
    cross(e, wb, exw);
    cross(e, exw, exexw);
    const double t2 = th * th;
    const double cc = th < 1e-2 ? 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
                                : 1.0 / t2 - (1.0 + cos(th)) / (2.0 * th * sin(th));
    for (int i = 0; i < 3; i++)
        fe[6 + i] = wb[i] + 0.5 * exw[i] + cc * exexw[i];
}

/* Step for a central difference about v: eps^(1/3) max(1, |v|). */
static double diff_step(double v)
{
    const double h = cbrt(QS_SCALAR_EPSILON);
    return fabs(v) > 1 ? h * fabs(v) : h;
}

/* Index in the model state of linearisation state j (rigid attitude: -1). */
static int state_index(qs_model_id id, int j)
{
    if (id == QS_MODEL_PAPER)
        return j;
    return j < 6 ? j : j < 9 ? -1 : j + 1;
}

qs_err qs_lin_numeric(const qs_vehicle *v, qs_lin_inputs k, qs_lin *out)
{
    if (v == NULL || out == NULL || qs_lin_input_count(k) == 0 ||
        (v->model != QS_MODEL_PAPER && v->model != QS_MODEL_RIGID))
        return QS_ERR_ARG;
    static const double e0[3] = { 0, 0, 0 };
    lin_ctx c;
    memset(&c, 0, sizeof c);
    c.id = v->model;
    const size_t nx = qs_model_state_size(v->model), r1 = qs_model_rotor_index(v->model);
    memcpy(c.x0, v->x, nx * sizeof v->x[0]);
    if (c.id == QS_MODEL_PAPER) {
        c.paper = &v->m.paper;
        c.mixer = &v->m.paper.mixer;
    } else {
        c.rigid = v->m.rigid;
        c.rigid.ground = false;
        c.mixer = &c.rigid.mixer;
        for (int i = 0; i < 4; i++)
            c.q0[i] = (double)v->x[QS_RIGID_QW + i];
    }
    lin_clear(out, c.id, k);
    qs_scalar u0[4], w0;
    qs_mixer_apply(c.mixer, &c.x0[r1], u0, &w0);
    lin_eval(&c, c.x0, e0, u0, w0, out->f0);

    double fp[QS_LIN_NX], fm[QS_LIN_NX];
    for (int j = 0; j < QS_LIN_NX; j++) {
        const int s = state_index(c.id, j);
        double den;
        if (s < 0) {
            const double h = diff_step(0);
            double ep[3] = { 0, 0, 0 }, em[3] = { 0, 0, 0 };
            ep[j - 6] = h;
            em[j - 6] = -h;
            lin_eval(&c, c.x0, ep, u0, w0, fp);
            lin_eval(&c, c.x0, em, u0, w0, fm);
            den = 2 * h;
        } else {
            qs_scalar xp[QS_STATE_MAX], xm[QS_STATE_MAX];
            memcpy(xp, c.x0, sizeof xp);
            memcpy(xm, c.x0, sizeof xm);
            const double x = (double)c.x0[s], h = diff_step(x);
            xp[s] = (qs_scalar)(x + h);
            xm[s] = (qs_scalar)(x - h);
            lin_eval(&c, xp, e0, u0, w0, fp);
            lin_eval(&c, xm, e0, u0, w0, fm);
            den = (double)xp[s] - (double)xm[s];
        }
        for (int i = 0; i < QS_LIN_NX; i++)
            out->a[i][j] = unsign_zero((fp[i] - fm[i]) / den);
    }

    for (size_t j = 0; j < out->nu; j++) {
        qs_scalar up[4], um[4], wp = w0, wm = w0;
        double den;
        if (k == QS_LIN_OMEGA) {
            qs_scalar xp[QS_STATE_MAX], xm[QS_STATE_MAX];
            memcpy(xp, c.x0, sizeof xp);
            memcpy(xm, c.x0, sizeof xm);
            const double om = (double)c.x0[r1 + j], h = diff_step(om);
            xp[r1 + j] = (qs_scalar)(om + h);
            xm[r1 + j] = (qs_scalar)(om - h);
            qs_mixer_apply(c.mixer, &xp[r1], up, &wp);
            qs_mixer_apply(c.mixer, &xm[r1], um, &wm);
            den = (double)xp[r1 + j] - (double)xm[r1 + j];
        } else {
            memcpy(up, u0, sizeof up);
            memcpy(um, u0, sizeof um);
            qs_scalar *pp = j < 4 ? &up[j] : &wp, *pm = j < 4 ? &um[j] : &wm;
            const double val = (double)*pp, h = diff_step(val);
            *pp = (qs_scalar)(val + h);
            *pm = (qs_scalar)(val - h);
            den = (double)*pp - (double)*pm;
        }
        lin_eval(&c, c.x0, e0, up, wp, fp);
        lin_eval(&c, c.x0, e0, um, wm, fm);
        for (int i = 0; i < QS_LIN_NX; i++)
            out->b[i][j] = unsign_zero((fp[i] - fm[i]) / den);
    }
    return QS_OK;
}
