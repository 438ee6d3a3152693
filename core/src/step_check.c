#include "qs/step_check.h"

#include <string.h>

#include "qs/mat3.h"
#include "qs/model_rigid.h"

const char *const qs_stiff_term_names[QS_STIFF_COUNT] = {
    "motor lag",
    "ground contact",
    "drag",
    "rotational damping",
    "Euler coupling",
    "rotor gyroscopics",
    "Euler coupling with rotor gyroscopics",
};

/* RK4's stability interval on the negative real axis ends at h lambda = -2.785; on the
   imaginary axis at 2 sqrt(2) = 2.83. Oscillatory and mixed modes get 2.5, some margin
   inside the region for eigenvalues off the axes. */
#define LIMIT_DECAY QS_K(2.78)
#define LIMIT_OSCILLATION QS_K(2.5)

static qs_scalar max2(qs_scalar a, qs_scalar b)
{
    return a > b ? a : b;
}

/* Fastest |lambda| of lambda^2 + d lambda + s = 0 (s, d >= 0). */
static qs_scalar mode_rate(qs_scalar s, qs_scalar d)
{
    const qs_scalar disc = d * d - QS_K(4.0) * s;
    return disc > 0 ? QS_K(0.5) * (d + qs_sqrt(disc)) : qs_sqrt(s);
}

/* The contact's linear modes on four points held by their springs (vertical and the
   friction's tangential one, both k, damper c): heave and sliding (mass M), roll (Ix, lever
   arms gear_y and gear_z), pitch (Iy, gear_x and gear_z), yaw (Iz, the points' radius). */
static qs_scalar ground_rate(const qs_params *p)
{
    qs_scalar k, c, depth;
    qs_rigid_ground_constants(p, &k, &c, &depth);
    const qs_scalar inv_m = QS_K(1.0) / p->mass_kg;
    const qs_scalar inv_ix = QS_K(1.0) / p->ixx_kg_m2, inv_iy = QS_K(1.0) / p->iyy_kg_m2,
                    inv_iz = QS_K(1.0) / p->izz_kg_m2;
    const qs_scalar gx2 = p->gear_x_m * p->gear_x_m, gy2 = p->gear_y_m * p->gear_y_m,
                    gz2 = p->gear_z_m * p->gear_z_m;
    const qs_scalar k4 = QS_K(4.0) * k, c4 = QS_K(4.0) * c;
    const qs_scalar lever2[4][2] = {
        { QS_K(1.0), inv_m }, { gy2 + gz2, inv_ix }, { gx2 + gz2, inv_iy }, { gx2 + gy2, inv_iz }
    };
    qs_scalar rate = 0;
    for (int i = 0; i < 4; i++) {
        const qs_scalar s = lever2[i][0] * lever2[i][1];
        rate = max2(rate, mode_rate(k4 * s, c4 * s));
    }
    return rate;
}

/* J_E(w) = I^-1 ([I w]x - [w]x I) + I^-1 [h]x, h = (0, 0, h_z): the Jacobian of the
   body's angular acceleration in w, Euler coupling plus the rotors' momentum h. */
static qs_scalar rotation_rate(const qs_scalar in[3][3], const qs_scalar inv[3][3],
                               const qs_scalar w[3], qs_scalar h_z)
{
    const qs_scalar iw[3] = {
        in[0][0] * w[0] + in[0][1] * w[1] + in[0][2] * w[2] ,
        in[1][0] * w[0] + in[1][1] * w[1] + in[1][2] * w[2],
        in[2][0] * w[0] + in[2][1] * w[1] + in[2][2] * w[2] + h_z,
    };
    qs_scalar a[3][3], b[3][3], t[3][3];
    qs_mat3_cross(iw, a);
    qs_mat3_cross(w, t);
    qs_mat3_mul(QS_MAT3_C(t), in, b);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            a[i][j] -= b[i][j];
    qs_mat3_mul(inv, QS_MAT3_C(a), t);
    return qs_mat3_norm_inf(QS_MAT3_C(t));
}

qs_err qs_step_check(const qs_params *p, const qs_frame *f, bool rigid, bool ground,
                     qs_scalar dt_s, qs_step_report *rep)
{
    qs_step_report local;
    qs_step_report *r = rep != NULL ? rep : &local;
    memset(r, 0, sizeof *r);
    r->failed = QS_STIFF_NONE;
    r->dt_max_s = (qs_scalar)INFINITY;
    if (p == NULL || f == NULL || !(dt_s > 0) || !qs_isfinite(dt_s))
        return QS_ERR_ARG;

    /* Motor lag: the shorter non-zero time constant (0 is an ideal motor). */
    const qs_scalar tu = p->motor_tau_up_s, td = p->motor_tau_down_s;
    const qs_scalar tau = tu > 0 && td > 0 ? (tu < td ? tu : td) : tu > 0 ? tu : td;
    if (tau > 0)
        r->rate_1_s[QS_STIFF_MOTOR_LAG] = QS_K(1.0) / tau;

    /* The inertia the model integrates with: the paper model knows principal moments only. */
    const qs_scalar in[3][3] = {
        { p->ixx_kg_m2, rigid ? p->ixy_kg_m2 : 0, rigid ? p->ixz_kg_m2 : 0 },
        { rigid ? p->ixy_kg_m2 : 0, p->iyy_kg_m2, rigid ? p->iyz_kg_m2 : 0 },
        { rigid ? p->ixz_kg_m2 : 0, rigid ? p->iyz_kg_m2 : 0, p->izz_kg_m2 },
    };
    qs_scalar inv[3][3];
    qs_mat3_inverse(in, inv);
    if (rigid) {
        if (ground)
            r->rate_1_s[QS_STIFF_GROUND] = ground_rate(p);
        /* Drag on the air velocity: linear c, rotor drag sum c_r Omega_i at omega_max,
           quadratic 2 c_q |v| (its Jacobian) at QS_STEP_CHECK_AIRSPEED_M_S. */
        const qs_scalar drag = max2(max2(p->drag_lin_x_n_s_m, p->drag_lin_y_n_s_m), p->drag_lin_z_n_s_m);
        const qs_scalar quad =
            max2(max2(p->drag_quad_x_n_s2_m2, p->drag_quad_y_n_s2_m2), p->drag_quad_z_n_s2_m2);
        const qs_scalar rotor_drag = p->rotor_drag_n_s2_m * p->omega_max_rad_s;
        /* The airspeed: flight plus the mean wind plus 3 sigma of the turbulence. */
        const qs_scalar wind = qs_sqrt(p->wind_x_m_s * p->wind_x_m_s +
                                       p->wind_y_m_s * p->wind_y_m_s +
                                       p->wind_z_m_s * p->wind_z_m_s);
        const qs_scalar sigma =
            max2(max2(p->turb_sigma_u_m_s, p->turb_sigma_v_m_s), p->turb_sigma_w_m_s);
        const qs_scalar airspeed = QS_K(QS_STEP_CHECK_AIRSPEED_M_S) + wind + QS_K(3.0) * sigma;
        r->rate_1_s[QS_STIFF_DRAG] =
            (drag + QS_K(4.0) * rotor_drag + QS_K(2.0) * quad * airspeed) / p->mass_kg;
        /* The rotor drag's moment on a rotation, sum c_r Omega r_i^2, as a damping. */
        qs_scalar r2 = 0;
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            r2 += f->rotor[i].x_m * f->rotor[i].x_m + f->rotor[i].y_m * f->rotor[i].y_m +
                  f->rotor[i].z_m * f->rotor[i].z_m;
        const qs_scalar rd = rotor_drag * r2;
        const qs_scalar c[3] = { p->damp_rot_x_n_m_s + rd, p->damp_rot_y_n_m_s + rd,
                                 p->damp_rot_z_n_m_s + rd };
        qs_scalar ic[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                ic[i][j] = inv[i][j] * c[j];
        r->rate_1_s[QS_STIFF_DAMPING] = qs_mat3_norm_inf(QS_MAT3_C(ic));
    }

    /* Rotor momentum imbalance at its largest: every rotor of one spin at omega_max, the
       others stopped; each rotor with its own J (rigid) or the one Jr (paper). */
    qs_scalar j_ccw = 0, j_cw = 0;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const qs_scalar j = rigid ? f->rotor[i].inertia_kg_m2 : p->rotor_inertia_kg_m2;
        if (f->rotor[i].spin > 0)
            j_ccw += j;
        else
            j_cw += j;
    }
    const qs_scalar h_max = max2(j_ccw, j_cw) * p->omega_max_rad_s;
    const qs_scalar zero[3] = { 0, 0, 0 };
    r->rate_1_s[QS_STIFF_GYRO] = rotation_rate(in, QS_MAT3_C(inv), zero, h_max);
    for (int a = 0; a < 3; a++) {
        for (int sign = -1; sign <= 1; sign += 2) {
            qs_scalar w[3] = { 0, 0, 0 };
            w[a] = (qs_scalar)sign * p->rate_max_rad_s;
            r->rate_1_s[QS_STIFF_EULER] = max2(r->rate_1_s[QS_STIFF_EULER], rotation_rate(in, QS_MAT3_C(inv), w, 0));
            r->rate_1_s[QS_STIFF_EULER_GYRO] =
                max2(r->rate_1_s[QS_STIFF_EULER_GYRO], rotation_rate(in, QS_MAT3_C(inv), w, h_max));
        }
    }

    for (int k = 0; k < QS_STIFF_COUNT; k++) {
        const bool decay = k == QS_STIFF_MOTOR_LAG || k == QS_STIFF_DRAG || k == QS_STIFF_DAMPING;
        r->limit[k] = decay ? LIMIT_DECAY : LIMIT_OSCILLATION;
        const qs_scalar rate = r->rate_1_s[k];
        if (!(rate > 0))
            continue;
        const qs_scalar dt_k = r->limit[k] / rate;
        r->dt_max_s = dt_k < r->dt_max_s ? dt_k : r->dt_max_s;
        if (r->failed == QS_STIFF_NONE && !(dt_s * rate < r->limit[k]))
            r->failed = (qs_stiff_term)k;
    }
    return r->failed == QS_STIFF_NONE ? QS_OK : QS_ERR_STEP_UNSTABLE;
}
