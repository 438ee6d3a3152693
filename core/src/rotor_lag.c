#include "qs/rotor_lag.h"

/* RK4's stability interval on the negative real axis ends at h*lambda = -2.785. */
#define RK4_REAL_STABILITY 2.78

static qs_err one(qs_scalar tau_s, qs_scalar dt_s, qs_scalar *inv_tau, bool *ideal)
{
    if (!qs_isfinite(tau_s))
        return QS_ERR_NONFINITE;
    if (tau_s < 0)
        return QS_ERR_NEGATIVE;
    *ideal = !(tau_s > 0);
    *inv_tau = *ideal ? QS_K(0.0) : QS_K(1.0) / tau_s;
    if (!*ideal && dt_s >= QS_K(RK4_REAL_STABILITY) * tau_s)
        return QS_ERR_STEP_UNSTABLE;
    return QS_OK;
}

qs_err qs_rotor_lag_init(qs_rotor_lag *lag, const qs_params *p, qs_scalar dt_s)
{
    if (lag == NULL || p == NULL)
        return QS_ERR_ARG;
    qs_err err = one(p->motor_tau_up_s, dt_s, &lag->inv_tau_up_1_s, &lag->ideal_up);
    if (err == QS_OK)
        err = one(p->motor_tau_down_s, dt_s, &lag->inv_tau_down_1_s, &lag->ideal_down);
    return err;
}
