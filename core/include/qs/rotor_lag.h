/*
 * First-order motor lag, integrated as part of every model's state:
 *
 *   dOmega_i/dt = (Omega_cmd_i - Omega_i) / tau,   tau = tau_up if Omega_cmd_i > Omega_i
 *                                                  else tau_down
 *
 * The time constant is chosen once per step from the sign at the start of the step and
 * held over it (like the inputs), so the right-hand side is smooth inside a step and RK4
 * keeps its order. tau = 0 means an ideal motor in that direction: Omega_i jumps to the
 * command at the start of the step.
 */
#ifndef QS_ROTOR_LAG_H
#define QS_ROTOR_LAG_H

#include "qs/error.h"
#include "qs/mixer.h"
#include "qs/params.h"
#include "qs/rk4.h"
#include "qs/scalar.h"

typedef struct qs_rotor_lag {
    qs_scalar inv_tau_up_1_s;   /* 1/tau_up, 0 for an ideal motor */
    qs_scalar inv_tau_down_1_s; /* 1/tau_down, 0 for an ideal motor */
    bool ideal_up, ideal_down;
} qs_rotor_lag;

/* What the model's right-hand side sees of the motors during one step. */
typedef struct qs_rotor_input {
    qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT]; /* steady-state target speed */
    qs_scalar rate_1_s[QS_ROTOR_COUNT];        /* 1/tau selected for this step */
} qs_rotor_input;

/*
 * From p's motor_tau_up_s / motor_tau_down_s (QS_ERR_NONFINITE, QS_ERR_NEGATIVE, QS_ERR_ARG).
 * RK4 on the lag is stable only for h/tau < 2.785: the step is checked with every other
 * stiff term by qs_step_check (qs/step_check.h), which qs_vehicle_init runs.
 */
qs_err qs_rotor_lag_init(qs_rotor_lag *lag, const qs_params *p);

/*
 * Before a step: choose each rotor's rate and snap ideal rotors to their command.
 * omega_rad_s (the state's rotor speeds) may be written. The lag's fields are read once:
 * the stores below are scalars that may alias them (a compiler would reload them per rotor).
 */
static inline void qs_rotor_lag_prepare(const qs_rotor_lag *lag, qs_scalar omega_rad_s[QS_ROTOR_COUNT],
                                        const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT],
                                        qs_rotor_input *in)
{
    const qs_scalar rate_up = lag->inv_tau_up_1_s, rate_down = lag->inv_tau_down_1_s;
    const bool ideal_up = lag->ideal_up, ideal_down = lag->ideal_down;
    QS_UNROLL(4)
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const qs_scalar cmd = omega_cmd_rad_s[i];
        const bool up = cmd > omega_rad_s[i];
        in->omega_cmd_rad_s[i] = cmd;
        in->rate_1_s[i] = up ? rate_up : rate_down;
        if (up ? ideal_up : ideal_down)
            omega_rad_s[i] = cmd;
    }
}

/*
 * The lag through one RK4 step (qs/rk4.h term for term): it does not depend on the body,
 * so a model's step takes it first. omega_rad_s: the speeds at the start, advanced to the
 * end; cmd, rate: the step's (rate from qs_rotor_lag_prepare); stage[s], domega[s]: the
 * speeds at stage s and their derivatives. Each rotor's four stages in registers.
 */
static QS_ALWAYS_INLINE void qs_rotor_lag_rk4(const qs_rk4 *ws, qs_scalar omega_rad_s[QS_ROTOR_COUNT],
                                              const qs_scalar cmd[QS_ROTOR_COUNT],
                                              const qs_scalar rate[QS_ROTOR_COUNT],
                                              qs_scalar stage[4][QS_ROTOR_COUNT],
                                              qs_scalar domega[4][QS_ROTOR_COUNT])
{
    const qs_scalar h2 = ws->half_h_s, h1 = ws->h_s, h6 = ws->sixth_h_s;
    /* The inputs read before the speeds are written: the commands may be the speeds. */
    qs_scalar c[QS_ROTOR_COUNT], r[QS_ROTOR_COUNT];
    QS_UNROLL(4)
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        c[i] = cmd[i];
        r[i] = rate[i];
    }
    QS_UNROLL(4)
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        /* dOmega/dt = (cmd - Omega) rate: k1 at Omega, k2 at Omega + h/2 k1, k3 at
           Omega + h/2 k2, k4 at Omega + h k3 */
        const qs_scalar w1 = omega_rad_s[i], k1 = (c[i] - w1) * r[i];
        const qs_scalar w2 = w1 + h2 * k1, k2 = (c[i] - w2) * r[i];
        const qs_scalar w3 = w1 + h2 * k2, k3 = (c[i] - w3) * r[i];
        const qs_scalar w4 = w1 + h1 * k3, k4 = (c[i] - w4) * r[i];
        stage[0][i] = w1;
        stage[1][i] = w2;
        stage[2][i] = w3;
        stage[3][i] = w4;
        domega[0][i] = k1;
        domega[1][i] = k2;
        domega[2][i] = k3;
        domega[3][i] = k4;
        /* Omega + h/6 ((k1 + 2 k2 + 2 k3) + k4), summed as qs_rk4_first/next/last do */
        omega_rad_s[i] = w1 + h6 * (((k1 + QS_K(2.0) * k2) + QS_K(2.0) * k3) + k4);
    }
}

#endif /* QS_ROTOR_LAG_H */
