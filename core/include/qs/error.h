/*
 * Error codes of the whole project: 0 is success, every failure a distinct negative value
 * (littlefs style). qs_strerror() names each one; the CLI turns them into one stderr line.
 */
#ifndef QS_ERROR_H
#define QS_ERROR_H

typedef enum qs_err {
    QS_OK = 0,
    QS_ERR_ARG = -1,              /* NULL pointer or a value outside the documented range */
    QS_ERR_NONFINITE = -2,        /* NaN or infinity where a finite number is needed */
    QS_ERR_NONPOSITIVE = -3,      /* must be > 0 */
    QS_ERR_NEGATIVE = -4,         /* must be >= 0 */
    QS_ERR_IDLE_GE_MAX = -5,      /* omega_idle_rad_s must be below omega_max_rad_s (key: idle) */
    QS_ERR_EXPO_RANGE = -6,       /* thrust_expo must lie in [0, 1] */
    QS_ERR_INERTIA_TRIANGLE = -7, /* a principal moment exceeds the sum of the other two */
    QS_ERR_UNKNOWN_NAME = -8,     /* no preset, frame, model or state of that name */
    QS_ERR_STEP_UNSTABLE = -9,    /* dt too large for RK4 on a stiff term (qs/step_check.h names it) */
    QS_ERR_GEOMETRY = -10,        /* rotor table cannot give roll, pitch and yaw torque */
    QS_ERR_INERTIA_TENSOR = -11,  /* inertia tensor with products is not positive definite */
    /* -12 was QS_ERR_GROUND_STIFF: the contact is now one term of QS_ERR_STEP_UNSTABLE */
    QS_ERR_TRIM = -13,            /* no hover trim: a rotor would need W < 0 or Omega > omega_max */
    QS_ERR_RANGE = -14,           /* outside the documented envelope of the value */
    QS_ERR_ROTOR_INERTIA = -15,   /* 4 Jr > izz: the rotors' polar inertia exceeds the yaw inertia */
    QS_ERR_THRUST_TO_WEIGHT = -16, /* thrust-to-weight at omega_max above the envelope's 100 */
    QS_ERR_DIVERGED = -17,        /* the divergence guard tripped: a state not finite or beyond
                                     QS_GUARD_BOUND (qs/vehicle.h) */
    QS_ERR_SPIN = -18,            /* a rotor's spin must be +1 or -1 */
    QS_ERR_NOT_WHOLE = -19,       /* a count (cells, samples) must be a whole number */
    QS_ERR_NO_EFFECTS = -20,      /* the parameters ask for wind, turbulence or a battery, and
                                     the vehicle was set up without its effects (qs/vehicle.h) */
    QS_ERR_NOT_FIXED = -21        /* the fixed-point backend does not model what is asked
                                     (qs/model_paper_q.h names what it has) */
} qs_err;

/* Short English description of code, never NULL ("unknown error" for other values). */
const char *qs_strerror(int code);

#endif /* QS_ERROR_H */
