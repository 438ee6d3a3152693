#include "qs/error.h"

const char *qs_strerror(int code)
{
    switch ((qs_err)code) {
    case QS_OK: return "ok";
    case QS_ERR_ARG: return "invalid argument";
    case QS_ERR_NONFINITE: return "must be a finite number";
    case QS_ERR_NONPOSITIVE: return "must be > 0";
    case QS_ERR_NEGATIVE: return "must be >= 0";
    case QS_ERR_IDLE_GE_MAX: return "must be below omega_max_rad_s";
    case QS_ERR_EXPO_RANGE: return "must lie in [0, 1]";
    case QS_ERR_INERTIA_TRIANGLE:
        return "violates the inertia triangle inequality (each principal moment <= sum of the other two)";
    case QS_ERR_UNKNOWN_NAME: return "unknown name";
    case QS_ERR_STEP_UNSTABLE:
        return "dt too large for a stiff term of the model (RK4 needs dt * its fastest rate "
               "below 2.78 on a decay, 2.5 on an oscillation)";
    case QS_ERR_GEOMETRY: return "rotor geometry gives no independent roll, pitch and yaw torque";
    case QS_ERR_INERTIA_TENSOR: return "makes the inertia tensor not positive definite";
    case QS_ERR_TRIM:
        return "no hover trim: a rotor would need negative thrust or a speed above omega_max_rad_s";
    case QS_ERR_RANGE: return "is outside its envelope";
    case QS_ERR_ROTOR_INERTIA:
        return "is more than a quarter of izz_kg_m2 (the yaw inertia includes the four rotors')";
    case QS_ERR_THRUST_TO_WEIGHT:
        return "gives a thrust-to-weight ratio at omega_max_rad_s above 100 (at standard gravity)";
    case QS_ERR_DIVERGED: return "the state diverged (not finite, or beyond 1e9 in SI units)";
    case QS_ERR_SPIN: return "must be +1 (counter-clockwise from above) or -1 (clockwise)";
    case QS_ERR_NOT_WHOLE: return "must be a whole number";
    case QS_ERR_NO_EFFECTS:
        return "wind, turbulence or a battery asked for, and the vehicle links no effects";
    case QS_ERR_NOT_FIXED: return "is not modelled by the fixed-point backend";
    }
    return "unknown error";
}
