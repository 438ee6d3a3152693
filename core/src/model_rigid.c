#include "qs/model_rigid.h"
#include "qs/vehicle.h"

#include <string.h>

#include "qs/mat3.h"
#include "qs/quat.h"

qs_err qs_rigid_init(qs_rigid_model *m, const qs_params *p, const qs_frame *f, bool ground)
{
    if (m == NULL || p == NULL || f == NULL)
        return QS_ERR_ARG;
    memset(m, 0, sizeof *m);
    qs_err err = qs_mixer_init(&m->mixer, f);
    if (err != QS_OK)
        return err;
    const qs_scalar ix = p->ixx_kg_m2, iy = p->iyy_kg_m2, iz = p->izz_kg_m2;
    m->inv_mass_1_kg = QS_K(1.0) / p->mass_kg;
    m->gravity_m_s2 = p->gravity_m_s2;
    m->principal = p->ixy_kg_m2 == 0 && p->ixz_kg_m2 == 0 && p->iyz_kg_m2 == 0;
    qs_euler_terms_init(p, &m->euler);
    const qs_scalar in[3][3] = {
        { ix, p->ixy_kg_m2, p->ixz_kg_m2 },
        { p->ixy_kg_m2, iy, p->iyz_kg_m2 },
        { p->ixz_kg_m2, p->iyz_kg_m2, iz },
    };
    memcpy(m->inertia, in, sizeof in);
    if (m->principal) {
        m->inv_inertia[0][0] = m->euler.inv_ix;
        m->inv_inertia[1][1] = m->euler.inv_iy;
        m->inv_inertia[2][2] = m->euler.inv_iz;
    } else {
        qs_mat3_inverse(in, m->inv_inertia);
    }
    /* Each rotor's angular momentum along body z is s_i J_i Omega_i: h = sum of them. */
    qs_scalar j_sum = 0;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        m->jr_spin_kg_m2[i] = (qs_scalar)f->rotor[i].spin * f->rotor[i].inertia_kg_m2;
        j_sum += f->rotor[i].inertia_kg_m2;
    }
    m->jr_kg_m2 = j_sum * QS_K(0.25);
    /* Equal rotors: h = J sum s_i Omega_i, the sum of +-Omega_i exact for whole speeds, so
       a renumbered table flies bit for bit the same. */
    m->jr_equal = true;
    for (int i = 1; i < QS_ROTOR_COUNT; i++)
        m->jr_equal = m->jr_equal && f->rotor[i].inertia_kg_m2 == f->rotor[0].inertia_kg_m2;
    if (m->jr_equal)
        m->jr_kg_m2 = f->rotor[0].inertia_kg_m2;
    const qs_scalar drag[3] = { p->drag_lin_x_n_s_m, p->drag_lin_y_n_s_m, p->drag_lin_z_n_s_m };
    const qs_scalar damp[3] = { p->damp_rot_x_n_m_s, p->damp_rot_y_n_m_s, p->damp_rot_z_n_m_s };
    for (int i = 0; i < 3; i++) {
        m->drag_1_s[i] = drag[i] * m->inv_mass_1_kg;
        m->damp_n_m_s[i] = damp[i];
        m->has_drag = m->has_drag || drag[i] != 0;
        m->has_damp = m->has_damp || damp[i] != 0;
    }
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        m->rotor_pos_m[i][0] = f->rotor[i].x_m;
        m->rotor_pos_m[i][1] = f->rotor[i].y_m;
        m->rotor_pos_m[i][2] = f->rotor[i].z_m;
        m->rotor_b_n_s2[i] = f->rotor[i].thrust_coeff_n_s2;
    }
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        m->rotor_drag_n_s2_m[i] = p->rotor_drag_n_s2_m;
    m->has_rotor_drag = p->rotor_drag_n_s2_m > 0;
    const qs_scalar quad[3] = { p->drag_quad_x_n_s2_m2, p->drag_quad_y_n_s2_m2,
                                p->drag_quad_z_n_s2_m2 };
    for (int i = 0; i < 3; i++) {
        m->drag_quad_1_m[i] = quad[i] * m->inv_mass_1_kg;
        m->has_quad = m->has_quad || quad[i] != 0;
    }
    /* Ground effect needs the ground; without it the vehicle flies in free air. */
    m->has_ge = ground && p->ground_effect_radius_m > 0;
    m->ge_inv_r_1_m = m->has_ge ? QS_K(1.0) / p->ground_effect_radius_m : QS_K(0.0);
    m->has_air = m->has_drag || m->has_quad || m->has_rotor_drag;
    m->has_extras = m->has_air || m->has_damp || m->has_ge;

    m->ground = ground;
    /* Gear corners in the paper's rotor order: front-left, rear-left, rear-right, front-right. */
    static const signed char corner[QS_GEAR_COUNT][2] = { { 1, 1 }, { -1, 1 }, { -1, -1 }, { 1, -1 } };
    const qs_scalar gx = p->gear_x_m, gy = p->gear_y_m, gz = p->gear_z_m;
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        m->gear_m[i][0] = corner[i][0] > 0 ? gx : -gx;
        m->gear_m[i][1] = corner[i][1] > 0 ? gy : -gy;
        m->gear_m[i][2] = -gz;
    }
    qs_scalar depth_m;
    qs_rigid_ground_constants(p, &m->ground_k_n_m, &m->ground_c_n_s_m, &depth_m);
    m->ground_c_n_s_m2 = m->ground_c_n_s_m / depth_m;
    m->ground_mu = p->ground_friction;
    /* |R2j| <= 1, so no point is lower than z - (gx + gy + gz); 1 mm over it for rounding. */
    m->gear_reach_m = gx + gy + gz + QS_K(0.001);
    return QS_OK;
}

/* The depth a point sinks to under a quarter of the weight, for the derived stiffness. */
#define GROUND_SINK_M QS_K(0.0005)
#define STANDARD_G QS_K(9.80665)
/* Damping ratio of the heave mode at rest, for the derived damping. */
#define GROUND_ZETA QS_K(0.7)

void qs_rigid_ground_constants(const qs_params *p, qs_scalar *k_n_m, qs_scalar *c_n_s_m,
                               qs_scalar *depth_m)
{
    const qs_scalar load_n = p->mass_kg * STANDARD_G / QS_K(4.0);
    const qs_scalar k = p->ground_stiffness_n_m > 0 ? p->ground_stiffness_n_m : load_n / GROUND_SINK_M;
    /* Heave on four points: M z'' + 4 c z' + 4 k z = 0, damping ratio 4 c / (2 sqrt(4 k M)). */
    const qs_scalar c = p->ground_damping_n_s_m > 0 ? p->ground_damping_n_s_m
                                                    : GROUND_ZETA * qs_sqrt(k * p->mass_kg);
    *k_n_m = k;
    *c_n_s_m = c;
    *depth_m = load_n / k;
}

/* The damper of a point delta deep: c, ramped in from 0 at the first touch over depth_ref
   (no step in the force, so none in the accelerometer, when a point touches down). */
static inline qs_scalar contact_damper(const qs_rigid_model *m, qs_scalar delta_m)
{
    const qs_scalar ramp = delta_m * m->ground_c_n_s_m2;
    return ramp < m->ground_c_n_s_m ? ramp : m->ground_c_n_s_m;
}

/*
 * Ground reaction from the gear points below z = 0: force f_w (world) and torque tau_b
 * (body, about the centre of mass) added to the given sums. r = R(q). A point delta deep
 * pushes with N = k delta - c(delta) dz/dt (the ground never pulls), and its friction is a
 * spring-damper to the anchor it is held at, -k (p - anchor) - c(delta) v_t, at most mu N
 * (elasto-plastic: it holds a small torque without creeping; beyond mu N it slides).
 * Without an anchor (a point that touched down within this step, or no contact memory)
 * the spring part is 0.
 */
static void ground_wrench(const qs_rigid_model *m, const qs_rigid_contact *c, const qs_scalar *x,
                          qs_scalar r[3][3], qs_scalar f_w[3], qs_scalar tau_b[3])
{
    const qs_scalar p = x[QS_RIGID_P], q = x[QS_RIGID_Q], rr = x[QS_RIGID_R];
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        const qs_scalar *g = m->gear_m[i];
        const qs_scalar z = x[QS_RIGID_Z] + r[2][0] * g[0] + r[2][1] * g[1] + r[2][2] * g[2];
        if (!(z < 0))
            continue;
        /* Point velocity v + R (w x g). */
        const qs_scalar wg[3] = { q * g[2] - rr * g[1], rr * g[0] - p * g[2], p * g[1] - q * g[0] };
        qs_scalar vp[3];
        for (int a = 0; a < 3; a++)
            vp[a] = x[QS_RIGID_VX + a] + r[a][0] * wg[0] + r[a][1] * wg[1] + r[a][2] * wg[2];
        const qs_scalar damp = contact_damper(m, -z);
        const qs_scalar n = -z * m->ground_k_n_m - damp * vp[2];
        if (!(n > 0))
            continue; /* leaving faster than the spring pushes: the ground does not pull */
        qs_scalar fx = -damp * vp[0], fy = -damp * vp[1];
        if (c != NULL && (c->held & (1u << i)) != 0) {
            fx -= m->ground_k_n_m * (x[QS_RIGID_X] + r[0][0] * g[0] + r[0][1] * g[1] +
                                     r[0][2] * g[2] - c->anchor_m[i][0]);
            fy -= m->ground_k_n_m * (x[QS_RIGID_Y] + r[1][0] * g[0] + r[1][1] * g[1] +
                                     r[1][2] * g[2] - c->anchor_m[i][1]);
        }
        const qs_scalar lim = m->ground_mu * n, ft2 = fx * fx + fy * fy;
        if (ft2 > lim * lim) {
            const qs_scalar s = lim / qs_sqrt(ft2); /* sliding: Coulomb's mu N */
            fx *= s;
            fy *= s;
        }
        const qs_scalar fw[3] = { fx, fy, n };
        qs_scalar fb[3];
        for (int a = 0; a < 3; a++) {
            f_w[a] += fw[a];
            fb[a] = r[0][a] * fw[0] + r[1][a] * fw[1] + r[2][a] * fw[2];
        }
        tau_b[0] += g[1] * fb[2] - g[2] * fb[1];
        tau_b[1] += g[2] * fb[0] - g[0] * fb[2];
        tau_b[2] += g[0] * fb[1] - g[1] * fb[0];
    }
}

/*
 * After a step: the anchors of the points on the ground. A point that is down keeps its
 * anchor while its spring force stays within mu N, else the anchor follows it to the limit
 * (it slid); a point that touched down is held where it is; a point in the air is free.
 * Out of line: it runs only while the vehicle touches the ground.
 */
static __attribute__((noinline)) void contact_after_step(const qs_rigid_model *m,
                                                         qs_rigid_contact *c, const qs_scalar *x)
{
    if (!m->ground)
        return; /* below the gear's reach in free flight */
    qs_scalar r[3][3];
    qs_quat_to_matrix(&x[QS_RIGID_QW], r);
    const qs_scalar p = x[QS_RIGID_P], q = x[QS_RIGID_Q], rr = x[QS_RIGID_R];
    uint8_t held = 0;
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        const qs_scalar *g = m->gear_m[i];
        qs_scalar pt[3];
        for (int a = 0; a < 3; a++)
            pt[a] = x[QS_RIGID_X + a] + r[a][0] * g[0] + r[a][1] * g[1] + r[a][2] * g[2];
        if (!(pt[2] < 0))
            continue;
        const qs_scalar vz = x[QS_RIGID_VZ] + r[2][0] * (q * g[2] - rr * g[1]) +
                             r[2][1] * (rr * g[0] - p * g[2]) + r[2][2] * (p * g[1] - q * g[0]);
        const qs_scalar n = -pt[2] * m->ground_k_n_m - contact_damper(m, -pt[2]) * vz;
        if (!(n > 0))
            continue;
        held |= (uint8_t)(1u << i);
        if ((c->held & (1u << i)) == 0) {
            c->anchor_m[i][0] = pt[0];
            c->anchor_m[i][1] = pt[1];
            continue;
        }
        const qs_scalar sx = pt[0] - c->anchor_m[i][0], sy = pt[1] - c->anchor_m[i][1];
        const qs_scalar lim = m->ground_mu * n, f2 = m->ground_k_n_m * m->ground_k_n_m * (sx * sx + sy * sy);
        if (f2 > lim * lim) {
            const qs_scalar keep = lim / qs_sqrt(f2);
            c->anchor_m[i][0] = pt[0] - sx * keep;
            c->anchor_m[i][1] = pt[1] - sy * keep;
        }
    }
    c->held = held;
}

/*
 * The aerodynamic force (as an acceleration, body frame) and torque (body) of the header's
 * F_aero_b, added to ab and tau; omega: the rotor speeds, r = R(q). Body drag on the air
 * velocity v_a = R^T (v - wind); each rotor's drag on its hub's air velocity v_a + w x r_i
 * in the rotor plane, -c_r Omega_i (v_x, v_y, 0) at r_i (Gazebo's rotorDragCoefficient,
 * after Martin and Salaun 2010); ground effect as extra thrust (g_i - 1) T_i at r_i, with
 * g_i - 1 = 1 / (16 (h_i / R_r)^2 - 1) (Cheeseman and Bennett 1955), the hub height
 * held at R_r / 2 and above, where the law stops being valid (g <= 4/3).
 */
static void aero_body(const qs_rigid_model *m, const qs_scalar *x, const qs_scalar *omega,
                      qs_scalar r[3][3], qs_scalar ab[3], qs_scalar tau[3])
{
    const qs_scalar p = x[QS_RIGID_P], q = x[QS_RIGID_Q], rr = x[QS_RIGID_R];
    if (m->has_air) {
        const qs_scalar d[3] = { x[QS_RIGID_VX] - m->wind_w_m_s[0],
                                 x[QS_RIGID_VY] - m->wind_w_m_s[1],
                                 x[QS_RIGID_VZ] - m->wind_w_m_s[2] };
        qs_scalar va[3];
        for (int j = 0; j < 3; j++)
            va[j] = r[0][j] * d[0] + r[1][j] * d[1] + r[2][j] * d[2];
        if (m->has_drag) {
            for (int j = 0; j < 3; j++)
                ab[j] -= m->drag_1_s[j] * va[j];
        }
        if (m->has_quad) {
            const qs_scalar speed = qs_sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
            for (int j = 0; j < 3; j++)
                ab[j] -= m->drag_quad_1_m[j] * speed * va[j];
        }
        if (m->has_rotor_drag) {
            qs_scalar fx = 0, fy = 0;
            for (int i = 0; i < QS_ROTOR_COUNT; i++) {
                const qs_scalar *rp = m->rotor_pos_m[i];
                const qs_scalar k = -m->rotor_drag_n_s2_m[i] * omega[i];
                const qs_scalar f0 = k * (va[0] + q * rp[2] - rr * rp[1]);
                const qs_scalar f1 = k * (va[1] + rr * rp[0] - p * rp[2]);
                fx += f0;
                fy += f1;
                tau[0] -= rp[2] * f1;
                tau[1] += rp[2] * f0;
                tau[2] += rp[0] * f1 - rp[1] * f0;
            }
            ab[0] += fx * m->inv_mass_1_kg;
            ab[1] += fy * m->inv_mass_1_kg;
        }
    }
    if (m->has_ge) {
        qs_scalar fz = 0;
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            const qs_scalar *rp = m->rotor_pos_m[i];
            const qs_scalar h = x[QS_RIGID_Z] + r[2][0] * rp[0] + r[2][1] * rp[1] + r[2][2] * rp[2];
            /* g - 1 = 1 / (16 (h / R)^2 - 1), h / R held at 1/2 and above: in the ratio, no
               product of small lengths underflows (a tiny R gives g - 1 = 0, not 0 / 0).
               The one division of the step: a fixed-point backend takes its reciprocal. */
            qs_scalar s = h * m->ge_inv_r_1_m;
            if (!(s > QS_K(0.5)))
                s = QS_K(0.5);
            const qs_scalar dt_n = m->rotor_b_n_s2[i] * omega[i] * omega[i] /
                                   (QS_K(16.0) * s * s - QS_K(1.0));
            fz += dt_n;
            tau[0] += rp[1] * dt_n;
            tau[1] -= rp[0] * dt_n;
        }
        ab[2] += fz * m->inv_mass_1_kg;
    }
}

/*
 * What a stage sees of the rotors: U1..U4 (N, N m), h = sum s_i J_i Omega_i (their angular
 * momentum along body z, N m s), dh = its time derivative (N m), and the rotor speeds
 * (for the aerodynamics).
 */
typedef struct stage_rotors {
    qs_scalar u[4], h, dh;
    const qs_scalar *omega;
} stage_rotors;

/* Aerodynamics, ground contact and rotational damping, added to the acceleration a (world)
   and the torque tau (body); c: the contact's anchors (may be NULL), omega: the stage's
   rotor speeds. Out of line: most steps need none of it. */
static void rigid_extras(const qs_rigid_model *m, const qs_rigid_contact *c,
                         const qs_scalar *omega, const qs_scalar *x, bool contact,
                         qs_scalar a[3], qs_scalar tau[3])
{
    const bool aero = m->has_air || m->has_ge;
    if (aero || contact) {
        qs_scalar rm[3][3];
        qs_quat_to_matrix(&x[QS_RIGID_QW], rm);
        if (aero) {
            qs_scalar ab[3] = { 0, 0, 0 };
            aero_body(m, x, omega, rm, ab, tau);
            for (int i = 0; i < 3; i++)
                a[i] += rm[i][0] * ab[0] + rm[i][1] * ab[1] + rm[i][2] * ab[2];
        }
        if (contact) {
            qs_scalar f_w[3] = { 0, 0, 0 };
            ground_wrench(m, c, x, rm, f_w, tau);
            for (int i = 0; i < 3; i++)
                a[i] += f_w[i] * m->inv_mass_1_kg;
        }
    }
    if (m->has_damp) {
        for (int i = 0; i < 3; i++)
            tau[i] -= m->damp_n_m_s[i] * x[QS_RIGID_P + i];
    }
}

/* Euler's equation with products of inertia, dw/dt = I^-1 (tau - w x I w). Out of line:
   only a full tensor takes it, and the step inlines the body four times. */
static __attribute__((noinline)) void euler_full(const qs_rigid_model *m, const qs_scalar *w,
                                                 const qs_scalar tau[3], qs_scalar *dw)
{
    const qs_scalar p = w[0], q = w[1], r = w[2];
    const qs_scalar(*in)[3] = m->inertia;
    const qs_scalar h[3] = { in[0][0] * p + in[0][1] * q + in[0][2] * r,
                             in[1][0] * p + in[1][1] * q + in[1][2] * r,
                             in[2][0] * p + in[2][1] * q + in[2][2] * r };
    const qs_scalar c[3] = { tau[0] - (q * h[2] - r * h[1]), tau[1] - (r * h[0] - p * h[2]),
                             tau[2] - (p * h[1] - q * h[0]) };
    const qs_scalar(*iv)[3] = m->inv_inertia;
    for (int i = 0; i < 3; i++)
        dw[i] = iv[i][0] * c[0] + iv[i][1] * c[1] + iv[i][2] * c[2];
}

/*
 * The 13 body derivatives at x with the rotors rot; c: the contact's anchors (may be NULL).
 * stage: x is a step's stage values (a constant at every call), which the rare calls below
 * take a copy of, so that they can stay in registers; else x is an array as it is.
 */
static QS_ALWAYS_INLINE void rigid_body(const qs_rigid_model *restrict m,
                                        const qs_rigid_contact *c, const stage_rotors *rot,
                                        const qs_scalar *restrict x, bool stage,
                                        qs_scalar *restrict dxdt)
{
    const qs_scalar *const u = rot->u, h = rot->h, dh = rot->dh;
    const qs_scalar qw = x[QS_RIGID_QW], qx = x[QS_RIGID_QX], qy = x[QS_RIGID_QY],
                    qz = x[QS_RIGID_QZ];
    const qs_scalar p = x[QS_RIGID_P], q = x[QS_RIGID_Q], r = x[QS_RIGID_R];

    /* Thrust along the body z axis, i.e. the third column of R(q). */
    const qs_scalar a_t = u[0] * m->inv_mass_1_kg;
    qs_scalar a[3] = {
        a_t * (QS_K(2.0) * (qx * qz + qw * qy)),
        a_t * (QS_K(2.0) * (qy * qz - qw * qx)),
        a_t * (QS_K(1.0) - QS_K(2.0) * (qx * qx + qy * qy)) - m->gravity_m_s2,
    };
    /* Rotor torques (mixer), gyroscopic -w_b x (h z_b) = h (-q, p, 0), reaction of rotor
       acceleration -dh z_b. */
    qs_scalar tau[3] = { u[1] - h * q, u[2] + h * p, u[3] - dh };
    /* The lowest gear point's height from R's third row alone: the gear is symmetric, so
       it is z - |R20| gx - |R21| gy - R22 gz. Above the gear's reach (no attitude brings a
       point down to the ground) not even that is needed. */
    bool contact = false;
    if (m->ground && x[QS_RIGID_Z] < m->gear_reach_m) {
        const qs_scalar r20 = QS_K(2.0) * (qx * qz - qw * qy);
        const qs_scalar r21 = QS_K(2.0) * (qy * qz + qw * qx);
        const qs_scalar r22 = QS_K(1.0) - QS_K(2.0) * (qx * qx + qy * qy);
        const qs_scalar z_low = x[QS_RIGID_Z] - qs_abs(r20) * m->gear_m[0][0] -
                                qs_abs(r21) * m->gear_m[0][1] + r22 * m->gear_m[0][2];
        contact = z_low < 0;
    }
    if (contact || m->has_extras) {
        /* Through copies: handing the stage's own arrays to a call would keep them in
           memory at every stage, extras or not. */
        qs_scalar xc[QS_RIGID_OMEGA1], ac[3], tc[3];
        if (stage) {
            QS_UNROLL_STATES_
            for (int i = 0; i < QS_RIGID_OMEGA1; i++)
                xc[i] = x[i];
        }
        for (int i = 0; i < 3; i++) {
            ac[i] = a[i];
            tc[i] = tau[i];
        }
        rigid_extras(m, c, rot->omega, stage ? xc : x, contact, ac, tc);
        for (int i = 0; i < 3; i++) {
            a[i] = ac[i];
            tau[i] = tc[i];
        }
    }

    dxdt[QS_RIGID_X] = x[QS_RIGID_VX];
    dxdt[QS_RIGID_Y] = x[QS_RIGID_VY];
    dxdt[QS_RIGID_Z] = x[QS_RIGID_VZ];
    dxdt[QS_RIGID_VX] = a[0];
    dxdt[QS_RIGID_VY] = a[1];
    dxdt[QS_RIGID_VZ] = a[2];
    /* dq/dt = q (x) (0, w_b) / 2 */
    dxdt[QS_RIGID_QW] = QS_K(-0.5) * (qx * p + qy * q + qz * r);
    dxdt[QS_RIGID_QX] = QS_K(0.5) * (qw * p + qy * r - qz * q);
    dxdt[QS_RIGID_QY] = QS_K(0.5) * (qw * q + qz * p - qx * r);
    dxdt[QS_RIGID_QZ] = QS_K(0.5) * (qw * r + qx * q - qy * p);
    /* Euler: dw/dt = I^-1 (tau - w x I w) */
    if (m->principal) {
        dxdt[QS_RIGID_P] = tau[0] * m->euler.inv_ix + m->euler.kx * q * r;
        dxdt[QS_RIGID_Q] = tau[1] * m->euler.inv_iy + m->euler.ky * r * p;
        dxdt[QS_RIGID_R] = tau[2] * m->euler.inv_iz + m->euler.kz * p * q;
    } else {
        const qs_scalar wc[3] = { p, q, r }, tc[3] = { tau[0], tau[1], tau[2] };
        qs_scalar dw[3];
        euler_full(m, wc, tc, dw);
        dxdt[QS_RIGID_P] = dw[0];
        dxdt[QS_RIGID_Q] = dw[1];
        dxdt[QS_RIGID_R] = dw[2];
    }
}

/* Motor lag derivatives; returns dh/dt = sum s_i J_i dOmega_i/dt (equal rotors: J times
   sum s_i dOmega_i/dt). */
static QS_ALWAYS_INLINE qs_scalar rigid_rotors(const qs_rigid_model *m, const qs_scalar *x,
                                     const qs_rotor_input *in, qs_scalar *dxdt)
{
    qs_scalar dw = 0;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const qs_scalar d =
            (in->omega_cmd_rad_s[i] - x[QS_RIGID_OMEGA1 + i]) * in->rate_1_s[i];
        dxdt[QS_RIGID_OMEGA1 + i] = d;
        dw += (m->jr_equal ? m->mixer.spin[i] : m->jr_spin_kg_m2[i]) * d;
    }
    return m->jr_equal ? m->jr_kg_m2 * dw : dw;
}

/* The rotors' angular momentum along body z, h = sum s_i J_i Omega_i (N m s); equal
   rotors: J w, w = sum s_i Omega_i as the mixer gives it. */
static QS_ALWAYS_INLINE qs_scalar momentum(const qs_rigid_model *m, const qs_scalar *omega,
                                           qs_scalar w)
{
    if (m->jr_equal)
        return m->jr_kg_m2 * w;
    return m->jr_spin_kg_m2[0] * omega[0] + m->jr_spin_kg_m2[1] * omega[1] +
           m->jr_spin_kg_m2[2] * omega[2] + m->jr_spin_kg_m2[3] * omega[3];
}

static qs_scalar spin_sum(const qs_rigid_model *m, const qs_scalar *omega)
{
    return m->mixer.spin[0] * omega[0] + m->mixer.spin[1] * omega[1] +
           m->mixer.spin[2] * omega[2] + m->mixer.spin[3] * omega[3];
}

void qs_rigid_deriv(const qs_rigid_model *m, const qs_scalar x[QS_RIGID_NX],
                    const qs_rotor_input *in, qs_scalar dxdt[QS_RIGID_NX])
{
    stage_rotors rot;
    qs_scalar w;
    qs_mixer_apply(&m->mixer, &x[QS_RIGID_OMEGA1], rot.u, &w);
    rot.h = momentum(m, &x[QS_RIGID_OMEGA1], w);
    rot.dh = rigid_rotors(m, x, in, dxdt);
    rot.omega = &x[QS_RIGID_OMEGA1];
    rigid_body(m, NULL, &rot, x, false, dxdt);
}

void qs_rigid_body_deriv(const qs_rigid_model *m, const qs_scalar x[QS_RIGID_NX],
                         const qs_scalar u[4], qs_scalar w_rad_s,
                         qs_scalar dxdt[QS_RIGID_OMEGA1])
{
    const stage_rotors rot = { { u[0], u[1], u[2], u[3] }, m->jr_kg_m2 * w_rad_s, 0,
                               &x[QS_RIGID_OMEGA1] };
    rigid_body(m, NULL, &rot, x, false, dxdt);
}

/*
 * The 13 body states through the four stages, their sums unrolled and the stage values in
 * locals, which the compiler keeps largely in registers; stage s sees the rotors
 * rot[s * stride] (steady: stride 0, the step's rotors at every stage).
 */
static __attribute__((noinline)) qs_scalar rigid_step_body(const qs_rigid_model *m,
                                                           const qs_rigid_contact *c,
                                                           const qs_rk4 *ws, qs_scalar *x,
                                                           const stage_rotors *rot,
                                                           size_t stride)
{
    const size_t n = QS_RIGID_OMEGA1;
    qs_scalar acc[QS_RIGID_OMEGA1], k[QS_RIGID_OMEGA1], xt[QS_RIGID_OMEGA1];
    rigid_body(m, c, rot, x, false, k);
    qs_rk4_first(acc, xt, x, k, ws->half_h_s, n, true);
    rigid_body(m, c, &rot[stride], xt, true, k);
    qs_rk4_next(acc, xt, x, k, ws->half_h_s, n, true);
    rigid_body(m, c, &rot[2 * stride], xt, true, k);
    qs_rk4_next(acc, xt, x, k, ws->h_s, n, true);
    rigid_body(m, c, &rot[3 * stride], xt, true, k);
    return qs_rk4_last(x, acc, k, ws->sixth_h_s, n, true);
}

/*
 * The motor-lag step (17 states), RK4 of qs/rk4.h term for term. The rotors' lag does not
 * depend on the body, so their four stages come first (each rotor's in registers), then
 * each stage's U, h and dh/dt, then the body's 13 states as in the steady step.
 */
static __attribute__((noinline)) qs_scalar rigid_step_lag(const qs_rigid_model *m,
                                                          const qs_rigid_contact *c,
                                                          const qs_rk4 *ws, qs_scalar *x,
                                                          const qs_scalar *omega_cmd_rad_s,
                                                          const qs_scalar *rate_1_s)
{
    qs_scalar om[4][QS_ROTOR_COUNT], kr[4][QS_ROTOR_COUNT]; /* each stage's Omega, dOmega/dt */
    qs_scalar *const omega = &x[QS_RIGID_OMEGA1];
    qs_rotor_lag_rk4(ws, omega, omega_cmd_rad_s, rate_1_s, om, kr);
    /* h = jr sum c_i Omega_i and dh/dt = jr sum c_i dOmega_i/dt, as momentum() and
       rigid_rotors() give them: equal rotors c_i = s_i and jr = J (w as the mixer gives
       it), else c_i = s_i J_i and jr = 1 (exact). */
    const qs_scalar *const cw = m->jr_equal ? m->mixer.spin : m->jr_spin_kg_m2;
    const qs_scalar jr = m->jr_equal ? m->jr_kg_m2 : QS_K(1.0);
    stage_rotors sr[4];
    QS_UNROLL(4)
    for (int s = 0; s < 4; s++) {
        const qs_scalar *const o = om[s], *const k = kr[s];
        sr[s].h = jr * (cw[0] * o[0] + cw[1] * o[1] + cw[2] * o[2] + cw[3] * o[3]);
        sr[s].dh =
            jr * ((((QS_K(0.0) + cw[0] * k[0]) + cw[1] * k[1]) + cw[2] * k[2]) + cw[3] * k[3]);
        sr[s].omega = om[s];
    }
    qs_mixer_apply_stages(&m->mixer, (const qs_scalar(*)[QS_ROTOR_COUNT])om,
                          (qs_scalar *const[4]){ sr[0].u, sr[1].u, sr[2].u, sr[3].u });
    /* The guard's sum in state order: the body's, then the rotors'. */
    qs_scalar sum = rigid_step_body(m, c, ws, x, sr, 1);
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        sum += qs_abs(omega[i]);
    return sum;
}

/* The steady step (rotors at their command: 13 states, U and h the step's, dh/dt = 0). */
static QS_ALWAYS_INLINE qs_scalar rigid_step_steady(const qs_rigid_model *m,
                                                    const qs_rigid_contact *c,
                                                    const qs_rk4 *ws, qs_scalar *x)
{
    stage_rotors rot;
    qs_scalar w;
    qs_mixer_apply(&m->mixer, &x[QS_RIGID_OMEGA1], rot.u, &w);
    rot.h = momentum(m, &x[QS_RIGID_OMEGA1], w);
    rot.dh = 0;
    /* The rotor speeds are held over the step: every stage's aerodynamics reads x's. */
    rot.omega = &x[QS_RIGID_OMEGA1];
    return rigid_step_body(m, c, ws, x, &rot, 0);
}

/*
 * RK4 of qs/rk4.h written out for this model, with the paper step's saving: when no rotor
 * speed can change during the step, U and w are computed once and the rotor states
 * skipped (their stage values would be the start values bit for bit).
 */
static QS_ALWAYS_INLINE qs_scalar rigid_step(const qs_rigid_model *m, qs_rigid_contact *c,
                                             const qs_rotor_lag *lag, const qs_rk4 *ws,
                                             qs_scalar *x, const qs_scalar *omega_cmd_rad_s)
{
    qs_scalar *const omega = &x[QS_RIGID_OMEGA1];
    const bool can_jump = lag->ideal_up || lag->ideal_down;
    const qs_scalar h_before = can_jump ? momentum(m, omega, spin_sum(m, omega)) : QS_K(0.0);
    qs_rotor_input in;
    qs_rotor_lag_prepare(lag, omega, omega_cmd_rad_s, &in);
    if (can_jump) {
        const qs_scalar dh_jump = momentum(m, omega, spin_sum(m, omega)) - h_before;
        if (dh_jump != 0) {
            /* An ideal motor's jump: the body takes -(delta h) z_b of angular momentum. */
            const qs_scalar dl = -dh_jump;
            for (int i = 0; i < 3; i++)
                x[QS_RIGID_P + i] += m->inv_inertia[i][2] * dl;
        }
    }
    bool steady = true;
    QS_UNROLL(4)
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        steady = steady && (in.rate_1_s[i] == 0 || omega[i] == in.omega_cmd_rad_s[i]);
    /* The rates apart: with in itself not handed on, its copy of the commands is not
       stored. */
    const qs_scalar rate[QS_ROTOR_COUNT] = { in.rate_1_s[0], in.rate_1_s[1], in.rate_1_s[2],
                                             in.rate_1_s[3] };
    const qs_scalar sum = steady ? rigid_step_steady(m, c, ws, x)
                                 : rigid_step_lag(m, c, ws, x, omega_cmd_rad_s, rate);

    /* |q| back to 1: one Newton step of 1/sqrt(|q|^2), see the header. */
    qs_scalar *const qv = &x[QS_RIGID_QW];
    const qs_scalar n2 = qv[0] * qv[0] + qv[1] * qv[1] + qv[2] * qv[2] + qv[3] * qv[3];
    const qs_scalar s = QS_K(1.5) - QS_K(0.5) * n2;
    for (int i = 0; i < 4; i++)
        qv[i] *= s;
    /* The friction's anchors, while a point is held or the centre is within the gear's
       reach of the ground (one compare in flight). */
    if (c != NULL && (c->held != 0 || x[QS_RIGID_Z] < m->gear_reach_m))
        contact_after_step(m, c, x);
    /* The guard's sum from before the renormalisation: a finite q within the guard's bound
       stays finite through it, and a NaN is already in the sum. */
    return sum;
}

qs_scalar qs_rigid_step(const qs_rigid_model *m, qs_rigid_contact *c, const qs_rotor_lag *lag,
                        const qs_rk4 *ws, qs_scalar x[QS_RIGID_NX],
                        const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    return rigid_step(m, c, lag, ws, x, omega_cmd_rad_s);
}

/* The model's class (qs/vehicle.h): the step above with the vehicle's parts, no extra call. */
static qs_err vehicle_init(qs_vehicle *v, const qs_params *p, const qs_frame *f, bool ground)
{
    v->x[QS_RIGID_QW] = QS_K(1.0); /* at rest, level */
    return qs_rigid_init(&v->m.rigid, p, f, ground);
}

static qs_scalar vehicle_step(qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    return rigid_step(&v->m.rigid, &v->contact, &v->lag, &v->rk4, v->x, omega_cmd_rad_s);
}

const qs_model_class qs_model_rigid = { QS_MODEL_RIGID, false, vehicle_init, vehicle_step };

void qs_rigid_specific_force(const qs_rigid_model *m, const qs_rigid_contact *c,
                             const qs_scalar x[QS_RIGID_NX], qs_scalar f_b[3])
{
    qs_scalar u[4], w;
    qs_mixer_apply(&m->mixer, &x[QS_RIGID_OMEGA1], u, &w);
    qs_scalar r[3][3];
    qs_quat_to_matrix(&x[QS_RIGID_QW], r);
    f_b[0] = f_b[1] = f_b[2] = 0;
    qs_scalar tau[3] = { 0, 0, 0 };
    aero_body(m, x, &x[QS_RIGID_OMEGA1], r, f_b, tau);
    f_b[2] += u[0] * m->inv_mass_1_kg;
    if (m->ground) {
        qs_scalar f_w[3] = { 0, 0, 0 };
        ground_wrench(m, c, x, r, f_w, tau);
        for (int j = 0; j < 3; j++)
            f_b[j] += (r[0][j] * f_w[0] + r[1][j] * f_w[1] + r[2][j] * f_w[2]) * m->inv_mass_1_kg;
    }
}

void qs_rigid_state_from_euler(const qs_scalar pos_m[3], const qs_scalar vel_m_s[3],
                               const qs_scalar euler_rad[3], const qs_scalar rate_rad_s[3],
                               const qs_scalar omega_rad_s[QS_ROTOR_COUNT],
                               qs_scalar x[QS_RIGID_NX])
{
    for (int i = 0; i < 3; i++) {
        x[QS_RIGID_X + i] = pos_m[i];
        x[QS_RIGID_VX + i] = vel_m_s[i];
        x[QS_RIGID_P + i] = rate_rad_s[i];
    }
    qs_quat_from_euler(euler_rad[0], euler_rad[1], euler_rad[2], &x[QS_RIGID_QW]);
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        x[QS_RIGID_OMEGA1 + i] = omega_rad_s[i];
}
