/*
 * A position-hold controller for `quadsim run --hold X,Y,Z`: a stand-in for a flight
 * controller when none is connected, so that a vehicle can hover in wind and turbulence
 * long enough to be looked at (README "Effects"). Not a flight stack: it reads the true
 * state, not the sensors, and commands the rotor speeds directly (the motor lag applies).
 *
 * Lee, Leok and McClamroch's geometric controller on SE(3) (2010), in the model's frames
 * (world z up, body z up):
 *   a_d   = kx (p_d - p) - kv v + g e_z               desired acceleration, world
 *   U1    = M a_d . R e_z                             thrust along the body z axis
 *   R_d   = [x_d, y_d, z_d],  z_d = a_d / |a_d|, y_d = z_d x e_x / |.|, x_d = y_d x z_d
 *           (heading north, psi = 0)
 *   e_R   = vee(R_d^T R - R^T R_d) / 2,  tau = I (-kR e_R - kw w) + w x I w
 * then (U1, tau) -> Omega_i^2 through the inverse of the rotor table's mix, each clamped
 * to [0, omega_max^2]. Gains per unit mass and inertia: kx = 1 /s^2, kv = 1.8 /s (a
 * position mode near 1 rad/s, damping 0.9), kR = 144 /s^2, kw = 24 /s (attitude at
 * 12 rad/s, critically damped). Double precision, host only.
 */
#ifndef QUADSIM_HOLD_H
#define QUADSIM_HOLD_H

#include "qs/vehicle.h"

typedef struct hold_ctl {
    double target_m[3];        /* p_d, world */
    double mass_kg, gravity_m_s2;
    double inertia[3][3];      /* I, kg m^2 */
    double mix_inv[4][4];      /* Omega^2 = mix_inv (U1, tau) */
    double omega_max_rad_s;
} hold_ctl;

/* From the vehicle's (rigid) model and parameters; QS_ERR_GEOMETRY when the mix has no
   inverse (it always has one for a table that passed qs_mixer_init). */
qs_err hold_init(hold_ctl *c, const qs_vehicle *v, const qs_params *p, const double target_m[3]);

/* Rotor speed commands for v's present state. */
void hold_commands(const hold_ctl *c, const qs_vehicle *v, qs_scalar omega_cmd_rad_s[4]);

#endif /* QUADSIM_HOLD_H */
