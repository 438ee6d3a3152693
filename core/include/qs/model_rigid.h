/*
 * The rigid-body Newton-Euler model ("rigid" model): 6 degrees of freedom with a unit
 * quaternion attitude, body rates, the rotors' gyroscopic and reaction torques, optional
 * linear drag and rotational damping, and a flat ground at z = 0 touched at the landing
 * gear. Frames as the paper: world x, y horizontal, z up; body x forward, y left, z up.
 *
 *   d pos_w/dt = v_w
 *   d v_w/dt   = R(q) F_b / M + F_ground_w / M - g e_z
 *                F_b = (0, 0, U1) + F_aero_b,  F_aero_b = - diag(drag_lin) v_a
 *                      - diag(drag_quad) |v_a| v_a                  (body drag)
 *                      - sum_i c_r Omega_i P (v_a + w_b x r_i)      (rotor drag)
 *                      + sum_i (g_i - 1) b_i Omega_i^2 z_b          (ground effect)
 *                v_a = R(q)^T (v_w - wind_w), the air velocity in the body frame;
 *                P = diag(1, 1, 0) the rotor plane; g_i = 1 / (1 - (R_r / (4 h_i))^2),
 *                h_i >= R_r / 2 the hub height of rotor i above z = 0 (Cheeseman-Bennett;
 *                with the ground on only)
 *   d q/dt     = q (x) (0, w_b) / 2                           (Hamilton product)
 *   I dw_b/dt  = tau - w_b x (I w_b)                          (Euler's equation)
 *                tau = (U2, U3, U4)                           sum r_i x T_i - s_i d W_i z_b
 *                    - w_b x (h z_b)                          rotor gyroscopic torque
 *                    - (dh/dt) z_b                            reaction of rotor acceleration
 *                    - diag(damp_rot) w_b + tau_ground_b
 *                    + sum_i r_i x F_aero_i                         rotor drag, ground effect
 *   d Omega_i/dt: the motor lag of qs/rotor_lag.h
 *
 * with U1..U4 from the mixer (qs/mixer.h) of the same rotor table as the paper model, so
 * every frame preset flies both, and h = sum s_i J_i Omega_i the rotors' angular momentum
 * along body z, each rotor with its own polar inertia J_i (the paper model: Jr w, one Jr).
 * With an ideal motor (tau = 0) a rotor's speed jumps at the start of a step; the jump's
 * reaction is applied as the angular-momentum exchange it implies, dw_b = -I^-1 (delta h)
 * z_b, so spin-up yaws the body the same total amount with or without the lag.
 *
 * Ground (when on): each landing-gear point r_i = (+-gear_x, +-gear_y, -gear_z) that is
 * below z = 0 by delta pushes with a spring-damper N = max(0, k delta - c(delta) dz_i/dt),
 * the damper ramped in over the first depth_ref (qs_rigid_ground_constants) so that the
 * force has no step at the first touch, and holds by friction: a tangential spring-damper
 * to the point's anchor (qs_rigid_contact), at most mu N, beyond which it slides and the
 * anchor follows (an elasto-plastic Coulomb friction: a small torque is held without
 * creep).
 *
 * The quaternion is renormalised once after each step, q <- q (3 - |q|^2) / 2: RK4 does
 * not keep |q| = 1 exactly (the error is O(h^5) per step and grows without bound), and the
 * model's R(q) assumes a unit q. One Newton step of 1/sqrt takes |q|^2 = 1 + e to
 * 1 + O(e^2), i.e. to round-off, with no division or square root.
 *
 * State (17): x y z vx vy vz (m, m/s, world) qw qx qy qz (body -> world) p q r (rad/s,
 * body) omega1..omega4 (rad/s, >= 0). Value ranges for a later fixed-point backend: |q_i|
 * <= 1, rates |.| <~ 1e2 rad/s, rotor speeds 0..omega_max, speeds <~ 1e2 m/s.
 */
#ifndef QS_MODEL_RIGID_H
#define QS_MODEL_RIGID_H

#include <stdbool.h>

#include "qs/error.h"
#include "qs/mixer.h"
#include "qs/params.h"
#include "qs/rk4.h"
#include "qs/rotor_lag.h"
#include "qs/scalar.h"

enum {
    QS_RIGID_X = 0,
    QS_RIGID_Y,
    QS_RIGID_Z,
    QS_RIGID_VX,
    QS_RIGID_VY,
    QS_RIGID_VZ,
    QS_RIGID_QW,
    QS_RIGID_QX,
    QS_RIGID_QY,
    QS_RIGID_QZ,
    QS_RIGID_P,
    QS_RIGID_Q,
    QS_RIGID_R,
    QS_RIGID_OMEGA1,
    QS_RIGID_NX = QS_RIGID_OMEGA1 + QS_ROTOR_COUNT
};

#define QS_GEAR_COUNT 4

/* Derived constants, computed once by qs_rigid_init. */
typedef struct qs_rigid_model {
    qs_mixer mixer;
    qs_scalar inv_mass_1_kg, gravity_m_s2;
    bool principal;              /* no products of inertia: Euler's equation term by term */
    qs_euler_terms euler;        /* principal: 1/I and (Iy-Iz)/Ix, (Iz-Ix)/Iy, (Ix-Iy)/Iz */
    qs_scalar inertia[3][3];     /* I, kg m^2 */
    qs_scalar inv_inertia[3][3]; /* I^-1 */
    qs_scalar jr_spin_kg_m2[QS_ROTOR_COUNT]; /* s_i J_i: h = sum s_i J_i Omega_i */
    qs_scalar jr_kg_m2;          /* the rotors' J if equal, else their mean (qs_rigid_body_deriv) */
    bool jr_equal;               /* all four J_i equal: h = J w */
    qs_scalar drag_1_s[3];       /* drag_lin / M per body axis */
    qs_scalar damp_n_m_s[3];     /* damp_rot per body axis */
    bool has_drag, has_damp, has_extras; /* has_extras: either */
    bool ground;                 /* ground contact on */
    qs_scalar gear_m[QS_GEAR_COUNT][3]; /* contact points, body frame */
    qs_scalar ground_k_n_m;      /* spring per point (qs_rigid_ground_constants) */
    qs_scalar ground_c_n_s_m;    /* damper per point, reached at depth_ref */
    qs_scalar ground_c_n_s_m2;   /* its ramp from the first touch: c / depth_ref per metre */
    qs_scalar ground_mu;         /* Coulomb friction coefficient */
    qs_scalar gear_reach_m;      /* no gear point is lower than z - gear_reach */
    /* Aerodynamics (README "Effects"): rotor drag c_r, quadratic drag / M, ground effect. */
    qs_scalar rotor_pos_m[QS_ROTOR_COUNT][3]; /* hubs, body frame */
    qs_scalar rotor_b_n_s2[QS_ROTOR_COUNT];   /* b_i (with the fault gains) */
    qs_scalar rotor_drag_n_s2_m[QS_ROTOR_COUNT]; /* c_r per rotor (with the fault gains) */
    qs_scalar drag_quad_1_m[3];               /* drag_quad / M per body axis */
    qs_scalar ge_inv_r_1_m;                   /* 1 / R_r of the ground effect (0: off) */
    bool has_rotor_drag, has_quad, has_ge;
    bool has_air;                /* a term on the air velocity (drag of any kind) */
    /* Input of the next step, not a constant: the wind (world, m/s) the vehicle flies in
       (qs_vehicle_step sets it from its qs_wind; zero: still air). */
    qs_scalar wind_w_m_s[3];
} qs_rigid_model;

/*
 * The ground friction's memory, part of a vehicle's state between steps (not integrated):
 * the anchor each landing-gear point's tangential spring pulls it to, and which points are
 * held (were on the ground at the end of the last step). All zero: nothing held.
 */
typedef struct qs_rigid_contact {
    qs_scalar anchor_m[QS_GEAR_COUNT][2]; /* world x, y */
    uint8_t held;                          /* bit i: gear point i */
} qs_rigid_contact;

/*
 * The contact's constants for p: the spring per point k = ground_stiffness_n_m, or when 0
 * the stiffness that sinks a point 0.5 mm under a quarter of the weight at standard
 * gravity, M g0 / (4 0.0005 m); the damping c at rest = ground_damping_n_s_m, or when 0 a
 * heave damping ratio of 0.7 (c = 0.7 sqrt(k M)); depth_m = M g0 / (4 k), the depth at
 * which the damping is c (it grows with the depth, from 0 at the first touch).
 */
void qs_rigid_ground_constants(const qs_params *p, qs_scalar *k_n_m, qs_scalar *c_n_s_m,
                               qs_scalar *depth_m);

/*
 * From validated p and rotor table f; ground on or off. The step must resolve the contact
 * (and every other stiff term): qs_step_check (qs/step_check.h), which qs_vehicle_init
 * runs. Returns QS_OK, the qs_mixer_init errors or QS_ERR_ARG.
 */
qs_err qs_rigid_init(qs_rigid_model *m, const qs_params *p, const qs_frame *f, bool ground);

/* dxdt = f(x) for state x[QS_RIGID_NX] and motor input in (rotor lag). */
void qs_rigid_deriv(const qs_rigid_model *m, const qs_scalar x[QS_RIGID_NX],
                    const qs_rotor_input *in, qs_scalar dxdt[QS_RIGID_NX]);

/*
 * The 13 body derivatives for generalised inputs given directly: u = U1..U4 (N, N m, N m,
 * N m) and w_rad_s = w in place of the mixer's values from x's rotor speeds (not read),
 * h = J w with J the rotors' mean polar inertia (exact for equal rotors), rotors steady (no
 * reaction of rotor acceleration). Drag, damping and the ground as set
 * up in m. For the linearisation with (U, w) as inputs (qs/linearize.h).
 */
void qs_rigid_body_deriv(const qs_rigid_model *m, const qs_scalar x[QS_RIGID_NX],
                         const qs_scalar u[4], qs_scalar w_rad_s,
                         qs_scalar dxdt[QS_RIGID_OMEGA1]);

/*
 * One RK4 step of h = ws->h_s, commands held over the step, then the renormalisation and
 * the contact's anchors (c; NULL: no friction memory, the friction a damper only).
 * Returns the sum of the magnitudes of the integrated states after the step (before the
 * renormalisation): the divergence guard's test value (qs/vehicle.h).
 */
qs_scalar qs_rigid_step(const qs_rigid_model *m, qs_rigid_contact *c, const qs_rotor_lag *lag,
                        const qs_rk4 *ws, qs_scalar x[QS_RIGID_NX],
                        const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT]);

/*
 * Specific force in the body frame (m/s^2): what an ideal accelerometer at the centre of
 * mass reads, (F_b + R^T F_ground) / M. At rest on the ground (0, 0, +g); free fall 0.
 * A function of the state and the contact's anchors c (NULL: none held).
 */
void qs_rigid_specific_force(const qs_rigid_model *m, const qs_rigid_contact *c,
                             const qs_scalar x[QS_RIGID_NX], qs_scalar f_b[3]);

/* Set x (QS_RIGID_NX) from position, velocity, Z-Y-X Euler angles, body rates, rotors. */
void qs_rigid_state_from_euler(const qs_scalar pos_m[3], const qs_scalar vel_m_s[3],
                               const qs_scalar euler_rad[3], const qs_scalar rate_rad_s[3],
                               const qs_scalar omega_rad_s[QS_ROTOR_COUNT],
                               qs_scalar x[QS_RIGID_NX]);

#endif /* QS_MODEL_RIGID_H */
