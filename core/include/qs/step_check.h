/*
 * The step-size check: one place that holds the step dt against every stiff term of a
 * model, before a run starts. Explicit RK4 is stable on a linear mode lambda only while
 * dt |lambda| stays inside its stability region: up to 2.785 on the negative real axis (a
 * decay), 2.83 on the imaginary axis (an oscillation). A term's fastest mode is bounded
 * from the parameters and the envelope (rate_max_rad_s, omega_max_rad_s), so a run that
 * passes cannot blow up through that term while it stays inside the envelope.
 *
 *   term                   fastest rate (1/s)                                    limit
 *   motor lag              1 / min(tau_up, tau_down)  (non-zero taus)            2.78
 *   ground contact         heave, roll and pitch spring-damper modes on four     2.5
 *                          points; friction below the slip speed at the static
 *                          load, mu g / slip times the lever of the gear points
 *   drag                   (max_i drag_lin_i + 4 c_r omega_max                   2.78
 *                          + 2 max_i drag_quad_i V) / M: linear, rotor and
 *                          quadratic drag's Jacobians, V = 100 m/s of flight
 *                          + |mean wind| + 3 sigma of the turbulence
 *   rotational damping     ||I^-1 C||, C = damp_rot + c_r omega_max sum |r_i|^2  2.78
 *                          (the rotor drag's moment on a rotation)
 *   Euler coupling         max over spins w = rate_max e_a of ||J_E(w)||         2.5
 *                          J_E(w) = I^-1 ([I w]x - [w]x I), the Jacobian of
 *                          -I^-1 (w x I w)
 *   rotor gyroscopics      ||I^-1 [Jr w_max z]x||, w_max = omega_max times the   2.5
 *                          number of rotors of the commoner spin
 *   Euler coupling with    max over the six spins +-rate_max e_a of
 *   rotor gyroscopics      ||J_E(w) + I^-1 [Jr w_max z]x||                       2.5
 *
 * ||.|| is the infinity norm (largest row sum), which bounds every eigenvalue's modulus:
 * for a spin about a principal axis of a vehicle with Ix = Iy it is the exact rate,
 * |Iy - Iz| / Ix |w| (paper-table1: 89.8 |w|, against 88.4 exactly); for very unequal
 * moments it errs on the safe side. The paper model has the same Euler and gyroscopic
 * terms (with its principal moments) and no ground, drag or damping.
 */
#ifndef QS_STEP_CHECK_H
#define QS_STEP_CHECK_H

#include <stdbool.h>

#include "qs/error.h"
#include "qs/mixer.h"
#include "qs/params.h"
#include "qs/scalar.h"

/* The flight speed through the air the quadratic drag is checked for (the wind and its
   turbulence come on top). */
#define QS_STEP_CHECK_AIRSPEED_M_S 100.0

typedef enum qs_stiff_term {
    QS_STIFF_MOTOR_LAG = 0,
    QS_STIFF_GROUND,
    QS_STIFF_DRAG,
    QS_STIFF_DAMPING,
    QS_STIFF_EULER,
    QS_STIFF_GYRO,
    QS_STIFF_EULER_GYRO,
    QS_STIFF_COUNT,
    QS_STIFF_NONE = QS_STIFF_COUNT
} qs_stiff_term;

/* "motor lag", "ground contact", ..., indexed by qs_stiff_term. */
extern const char *const qs_stiff_term_names[QS_STIFF_COUNT];

typedef struct qs_step_report {
    qs_scalar rate_1_s[QS_STIFF_COUNT]; /* bound of the term's fastest mode; 0: not present */
    qs_scalar limit[QS_STIFF_COUNT];    /* RK4 needs dt * rate below this */
    qs_stiff_term failed;               /* the first term (table order) dt fails, or NONE */
    qs_scalar dt_max_s;                 /* every term holds for dt below this (infinity if
                                           no term is present) */
} qs_step_report;

/*
 * Check step dt_s (> 0) for validated parameters p on rotor table f: the paper model
 * (rigid false) or the rigid model, with or without the ground. rep (may be NULL) gets
 * every term's figures. Returns QS_OK, QS_ERR_STEP_UNSTABLE (rep->failed names the term),
 * or QS_ERR_ARG.
 */
qs_err qs_step_check(const qs_params *p, const qs_frame *f, bool rigid, bool ground,
                     qs_scalar dt_s, qs_step_report *rep);

#endif /* QS_STEP_CHECK_H */
