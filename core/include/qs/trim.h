/*
 * Hover trim: the rotor speeds that hold a vehicle still and level in still, free air (no
 * wind, no ground effect).
 *
 * At rest (zero velocity, level attitude, zero body or Euler rates) both models need
 *   U1 = M g,  U2 = U3 = U4 = 0
 * and nothing else: the rotor momentum terms (Jr w times a rate) vanish with the rates. With
 * the mixer's U = Mx W, W_i = Omega_i^2 (qs/mixer.h), that is the 4 x 4 linear system
 * Mx W = (M g, 0, 0, 0), solved in double (its minimum-norm solution, so that a frame without
 * yaw drag, d = 0, whose yaw row is zero, gets the most even of its many trims),
 * Omega_i = sqrt(W_i). For a frame whose rotors all have the same b at (+-l, +-l) this is
 * sqrt(M g / (4 b)) on every rotor (qs_params_hover_omega_rad_s); unequal b_i or arms give
 * unequal speeds, unequal d_i a yaw balance with unequal speeds.
 *
 * The check: the model's own derivative at that state (ideal motors, no ground contact) is
 * evaluated in qs_scalar, so the trim is verified by the code that flies it, not by the
 * algebra above.
 */
#ifndef QS_TRIM_H
#define QS_TRIM_H

#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"
#include "qs/vehicle.h"

typedef struct qs_trim {
    qs_scalar omega_rad_s[QS_ROTOR_COUNT]; /* hover rotor speeds (rad/s) */
    double accel_m_s2;        /* check: max |d velocity/dt| of the model at the trim */
    double ang_accel_rad_s2;  /* check: max |d rate/dt| (body or Euler rates) */
    double accel_tol_m_s2;    /* what the check allows: 64 eps g */
    double ang_accel_tol_rad_s2; /* 64 eps (sum of the rotors' torque magnitudes) / min I */
} qs_trim;

/*
 * Hover trim of vehicle v (initialised, either model; its state is not used or changed) with
 * the parameters p it was initialised with (M, g, the inertias and omega_max_rad_s). eps is QS_SCALAR_EPSILON:
 * the check allows the round-off of the model's sums, 64 times the unit round-off of the
 * largest term cancelled.
 *
 * Returns QS_OK, QS_ERR_ARG (NULL, or v not initialised), QS_ERR_GEOMETRY when the mix's
 * thrust, roll and pitch rows are dependent (no trim; out's speeds 0, its accelerations
 * infinite), or QS_ERR_TRIM when a rotor would need W_i <= 0 or Omega_i > omega_max_rad_s,
 * or when the check fails. out is filled in every case but QS_ERR_ARG (omega_rad_s = the
 * solution, negative W given as -sqrt(-W)), so a caller can say which rotor and by how much.
 */
qs_err qs_trim_hover(const qs_vehicle *v, const qs_params *p, qs_trim *out);

#endif /* QS_TRIM_H */
