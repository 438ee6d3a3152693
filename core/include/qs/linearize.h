/*
 * Linearisation x_dot ~ f0 + A dx + B du about an operating point (x0, u0): the seed
 * paper's eq. (13)-(21), analytic for the paper model and by central differences for every
 * model. Double, whatever qs_scalar is (host analysis, like qs/linalg.h); the numeric
 * Jacobians evaluate the model in qs_scalar, so in a float build they carry float's
 * round-off (about 1e-5 relative instead of 1e-10).
 *
 * States (12), in the order of the model's CSV:
 *   paper: x vx y vy z vz phi dphi theta dtheta psi dpsi            (eq. 19)
 *   rigid: x y z vx vy vz ex ey ez p q r
 * where (ex, ey, ez) is the attitude error as a rotation vector in the body frame of the
 * operating attitude q0: q = q0 (x) exp(e/2), |e| = rotation angle (rad). Three numbers for
 * three degrees of freedom keep A square and its eigenvalues meaningful (a perturbation of
 * the four quaternion components would add the non-physical |q| direction); about level
 * attitude (ex, ey, ez) = (phi, theta, psi) to first order. Its kinematics:
 *   de/dt = Jr^-1(e) w_b,  Jr^-1(e) = I + [e]x / 2 + (1/|e|^2 - (1 + cos|e|)/(2 |e| sin|e|)) [e]x^2
 * (Jr the right Jacobian of SO(3)), so at e = 0: d(de/dt)/de = -[w_b0]x / 2, d/dw_b = I.
 * The rotor speeds are inputs, not states (ideal motors); the rigid model is linearised
 * in free flight (its ground contact is not smooth and is left out).
 *
 * Inputs, one of:
 *   QS_LIN_OMEGA: omega1..omega4 (rad/s), the rotor speeds;
 *   QS_LIN_U:     U1 (N), U2, U3, U4 (N m), w (rad/s): the paper's generalised inputs and
 *                 its disturbance w = sum s_i Omega_i (eq. 4), taken as independent.
 */
#ifndef QS_LINEARIZE_H
#define QS_LINEARIZE_H

#include <stddef.h>

#include "qs/error.h"
#include "qs/model_paper.h"
#include "qs/scalar.h"
#include "qs/vehicle.h"

#define QS_LIN_NX 12
#define QS_LIN_NU_MAX 5

typedef enum qs_lin_inputs {
    QS_LIN_OMEGA = 0,
    QS_LIN_U,
    QS_LIN_INPUTS_COUNT
} qs_lin_inputs;

/* "omega", "u", indexed by qs_lin_inputs. */
extern const char *const qs_lin_inputs_names[QS_LIN_INPUTS_COUNT];

/* Input kind of name; QS_ERR_UNKNOWN_NAME if none. */
qs_err qs_lin_inputs_by_name(const char *name, qs_lin_inputs *out);

/* Number of inputs: 4 (omega) or 5 (u); 0 for a bad kind. */
size_t qs_lin_input_count(qs_lin_inputs k);

/* Name of input j ("omega1", "U1", "w") or NULL. */
const char *qs_lin_input_name(qs_lin_inputs k, size_t j);

/* Name of linearisation state i of model id (see above) or NULL. */
const char *qs_lin_state_name(qs_model_id id, size_t i);

/* A linearisation. Pass a as (&l.a[0][0], QS_LIN_NX), b as (&l.b[0][0], QS_LIN_NU_MAX). */
typedef struct qs_lin {
    qs_model_id model;
    qs_lin_inputs inputs;
    size_t nu;                          /* inputs used: columns 0..nu-1 of b */
    double f0[QS_LIN_NX];               /* the state derivative at the operating point
                                           (0 at an equilibrium) */
    double a[QS_LIN_NX][QS_LIN_NX];     /* d f / d x */
    double b[QS_LIN_NX][QS_LIN_NU_MAX]; /* d f / d u; unused columns 0 */
} qs_lin;

/*
 * Analytic Jacobians of the paper model (qs/model_paper.h) at x0 (QS_PAPER_NX; its rotor
 * entries are Omega0), from its equations; with a = U1/M, k_x = (Iy - Iz)/Ix etc.:
 *   d ddx/d(phi, theta)     = a (cos phi sin theta,  sin phi cos theta)
 *   d ddy/d(phi, theta)     = a (-sin phi sin theta, cos phi cos theta)
 *   d ddz/d theta           = -a sin theta
 *   d ddphi/d(dtheta, dpsi)   = (k_x dpsi - (Jr/Ix) w,  k_x dtheta)
 *   d ddtheta/d(dphi, dpsi)   = (k_y dpsi + (Jr/Iy) w,  k_y dphi)
 *   d ddpsi/d(dphi, dtheta)   = (k_z dtheta,  k_z dphi)
 * and the six kinematic 1's; B for (U, w) from the same equations, for rotor speeds
 * B_omega = B_U dU/dOmega with dU_k/dOmega_i = 2 M_ki Omega_i, dw/dOmega_i = s_i.
 * Returns QS_OK or QS_ERR_ARG.
 */
qs_err qs_lin_paper(const qs_paper_model *m, const qs_scalar x0[QS_PAPER_NX], qs_lin_inputs k,
                    qs_lin *out);

/*
 * Numeric Jacobians of vehicle v's model at its current state v->x (rotor entries: Omega0)
 * by central differences, (f(x0 + h e_j) - f(x0 - h e_j)) / (2h), with h = eps^(1/3)
 * max(1, |x0_j|) (eps of qs_scalar; the step that balances the O(h^2) truncation against
 * the O(eps/h) round-off), the actual representable difference used as 2h. Rigid model:
 * in the error coordinates above, ground contact off. Returns QS_OK or QS_ERR_ARG.
 */
qs_err qs_lin_numeric(const qs_vehicle *v, qs_lin_inputs k, qs_lin *out);

#endif /* QS_LINEARIZE_H */
