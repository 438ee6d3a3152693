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
        return "dt too large for the motor lag (RK4 is stable for dt < 2.78 * tau)";
    case QS_ERR_GEOMETRY: return "rotor geometry gives no independent roll, pitch and yaw torque";
    case QS_ERR_INERTIA_TENSOR: return "makes the inertia tensor not positive definite";
    case QS_ERR_GROUND_STIFF:
        return "dt too large for the ground contact (RK4 needs dt * fastest contact rate < 2.5)";
    case QS_ERR_TRIM:
        return "no hover trim: a rotor would need negative thrust or a speed above omega_max_rad_s";
    }
    return "unknown error";
}
