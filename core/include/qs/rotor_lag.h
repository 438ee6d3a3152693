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

#endif /* QS_ROTOR_LAG_H */
