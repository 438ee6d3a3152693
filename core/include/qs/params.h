/*
 * Vehicle parameters in SI units, the named presets, and their validation.
 *
 * The parameter-file parser lives outside core/ (platform/posix/param_file.h); core only
 * ever receives a filled struct. qs_param_keys[] is the one list of keys, used by the
 * parser, the dump and the tests alike.
 */
#ifndef QS_PARAMS_H
#define QS_PARAMS_H

#include <stdbool.h>
#include <stddef.h>

#include "qs/error.h"
#include "qs/scalar.h"

/* Rotors of the vehicle (a quadrotor). qs/mixer.h uses the same count. */
#define QS_PARAM_ROTORS 4

typedef struct qs_params {
    qs_scalar mass_kg;              /* M, > 0 */
    qs_scalar ixx_kg_m2;            /* Ix, principal moment about body x, > 0 */
    qs_scalar iyy_kg_m2;            /* Iy, > 0 */
    qs_scalar izz_kg_m2;            /* Iz, > 0 */
    qs_scalar arm_m;                /* l: rotor offset along each body axis (paper eq. 4), > 0 */
    qs_scalar thrust_coeff_n_s2;    /* b: T_i = b Omega_i^2, > 0 */
    qs_scalar drag_coeff_n_m_s2;    /* d: Q_i = d Omega_i^2, >= 0 */
    qs_scalar rotor_inertia_kg_m2;  /* Jr: polar moment of one rotor, >= 0 */
    qs_scalar gravity_m_s2;         /* g, acts along world -z, >= 0 */
    qs_scalar omega_max_rad_s;      /* rotor speed at full command, > omega_idle */
    qs_scalar omega_idle_rad_s;     /* rotor speed of an armed motor at the smallest command, >= 0 */
    qs_scalar motor_tau_up_s;       /* first-order lag while speeding up, >= 0 (0 = ideal) */
    qs_scalar motor_tau_down_s;     /* first-order lag while slowing down, >= 0 (0 = ideal) */
    qs_scalar thrust_expo;          /* e in [0, 1]: thrust fraction (1-e) c + e c^2 */

    /* Rigid-body model only (qs/model_rigid.h); the paper model ignores these. */
    qs_scalar ixy_kg_m2, ixz_kg_m2, iyz_kg_m2; /* off-diagonal entries of the inertia tensor
                                                  (as URDF/SDF: I = [ixx ixy ixz; ixy iyy iyz;
                                                  ixz iyz izz]), positive definite; 0 = principal */
    qs_scalar drag_lin_x_n_s_m, drag_lin_y_n_s_m, drag_lin_z_n_s_m; /* F_b = -c v_b, >= 0 */
    qs_scalar damp_rot_x_n_m_s, damp_rot_y_n_m_s, damp_rot_z_n_m_s; /* tau_b = -c w_b, >= 0 */
    qs_scalar gear_x_m, gear_y_m;   /* landing-gear contact points at (+-x, +-y, -z) body, > 0 */
    qs_scalar gear_z_m;             /* ... that far below the centre of mass, >= 0 */
    qs_scalar ground_stiffness_n_m; /* spring of one contact point, >= 0 (0: from the mass) */
    qs_scalar ground_damping_n_s_m; /* damper of one contact point, >= 0 (0: from the mass) */
    qs_scalar ground_friction;      /* Coulomb friction coefficient mu, >= 0 */

    /* Sensors (qs/sensors.h): constant bias per axis, white-noise standard deviation. */
    qs_scalar gyro_bias_x_rad_s, gyro_bias_y_rad_s, gyro_bias_z_rad_s;
    qs_scalar gyro_noise_rad_s;     /* >= 0 */
    qs_scalar accel_bias_x_m_s2, accel_bias_y_m_s2, accel_bias_z_m_s2;
    qs_scalar accel_noise_m_s2;     /* >= 0 */
    qs_scalar baro_alt0_m;          /* altitude of z = 0 above mean sea level (ISA) */
    qs_scalar baro_bias_pa;
    qs_scalar baro_noise_pa;        /* >= 0 */

    /* Envelope of the run (qs/step_check.h): the largest body-rate magnitude |w_b| the
       step-size check holds the Euler coupling and the rotor gyroscopics for; initial rates
       above it are refused and a run that exceeds it is told so. */
    qs_scalar rate_max_rad_s;

    /* Physical effects (README "Effects"); each off or ideal at 0 unless said. */
    /* Aerodynamics (rigid model, qs/model_rigid.h), against the air velocity
       v_air = v - wind (world) seen in the body frame. */
    qs_scalar rotor_drag_n_s2_m;    /* per rotor: F = -c Omega_i v_air,i in the rotor plane */
    qs_scalar drag_quad_x_n_s2_m2, drag_quad_y_n_s2_m2, drag_quad_z_n_s2_m2; /* F_b = -c |v_air| v_air */
    qs_scalar wind_x_m_s, wind_y_m_s, wind_z_m_s; /* mean wind: the air's velocity, world */
    qs_scalar turb_sigma_u_m_s, turb_sigma_v_m_s, turb_sigma_w_m_s; /* Dryden intensities */
    qs_scalar turb_alt_m;           /* altitude of the MIL-F-8785C scale lengths, > 0 */
    qs_scalar ground_effect_radius_m; /* rotor radius R of Cheeseman-Bennett; 0 = off */

    /* IMU realism (qs/sensors.h). */
    qs_scalar gyro_range_rad_s;     /* clipping per axis, 0 = none */
    qs_scalar accel_range_m_s2;     /* clipping per axis, 0 = none */
    qs_scalar gyro_noise_density_rad_s_rthz;  /* white noise N, rad/s/sqrt(Hz) */
    qs_scalar gyro_bias_walk_rad_s2_rthz;     /* bias random walk K, rad/s^2/sqrt(Hz) */
    qs_scalar accel_noise_density_m_s2_rthz;  /* m/s^2/sqrt(Hz) */
    qs_scalar accel_bias_walk_m_s3_rthz;      /* m/s^3/sqrt(Hz) */
    qs_scalar vib_accel_m_s2_per_rad2_s2;     /* rotor imbalance: amplitude k Omega_i^2 */
    qs_scalar vib_gyro_rad_s_per_rad2_s2;
    qs_scalar imu_rate_hz;          /* IMU sample rate, 0 = every physics step */
    qs_scalar imu_decimation;       /* samples averaged per output, whole, 0 or 1 = none */
    qs_scalar mag_strength_t;       /* Earth field at home, T */
    qs_scalar mag_declination_rad;  /* east of true north */
    qs_scalar mag_inclination_rad;  /* below the horizontal */
    qs_scalar mag_bias_x_t, mag_bias_y_t, mag_bias_z_t; /* hard iron, body */
    qs_scalar mag_noise_t;          /* white noise per sample */
    qs_scalar gps_rate_hz;          /* fixes per second, 0 = every physics step */
    qs_scalar gps_latency_s;        /* a fix is reported this long after it is taken */
    qs_scalar gps_pos_noise_m;      /* horizontal, per axis, per fix */
    qs_scalar gps_alt_noise_m;
    qs_scalar gps_vel_noise_m_s;    /* per axis, per fix */

    /* Battery (qs/battery.h); battery_capacity_ah 0 = an ideal supply. */
    qs_scalar battery_cells;        /* LiPo cells in series, whole; 0 = no voltage reported */
    qs_scalar battery_capacity_ah;
    qs_scalar battery_resistance_ohm; /* pack internal resistance */
    qs_scalar battery_soc;          /* state of charge at t = 0, 0..1 */
    qs_scalar motor_efficiency;     /* shaft power / electrical power, > 0 */

    /*
     * The rotor table: rotor i is motor i + 1 of the set's own numbering (a preset follows
     * its flight stack's). Body frame from the centre of mass: x forward, y left, z up.
     * arm_m, thrust_coeff_n_s2, drag_coeff_n_m_s2 and rotor_inertia_kg_m2 above are its
     * shorthand: a square frame with equal rotors (qs_params_apply_shorthand).
     */
    qs_scalar rotor_x_m[QS_PARAM_ROTORS];
    qs_scalar rotor_y_m[QS_PARAM_ROTORS];
    qs_scalar rotor_z_m[QS_PARAM_ROTORS];              /* hub height above the centre of mass */
    qs_scalar rotor_spin[QS_PARAM_ROTORS];             /* +1 counter-clockwise from above, -1 cw */
    qs_scalar rotor_thrust_coeff_n_s2[QS_PARAM_ROTORS]; /* b_i: T_i = b_i Omega_i^2, > 0 */
    qs_scalar rotor_drag_coeff_n_m_s2[QS_PARAM_ROTORS]; /* d_i: Q_i = d_i Omega_i^2, >= 0 */
    qs_scalar rotor_inertia_i_kg_m2[QS_PARAM_ROTORS];   /* J_i about its axis, >= 0 (the rigid
                                                           model's; the paper model takes
                                                           rotor_inertia_kg_m2) */
} qs_params;

/*
 * One entry of the key table: file key (unit in the name), where it sits in qs_params, and
 * its envelope: the physical range [min, max] the project supports (a 5 g micro quad to a
 * 200 kg heavy-lift multirotor), enforced by qs_params_validate.
 */
typedef struct qs_param_key {
    const char *name;    /* e.g. "mass_kg" */
    size_t offset;       /* offsetof(qs_params, field) */
    const char *comment; /* one-line meaning, for the dump */
    double min, max;     /* envelope, inclusive; min > 0 means the value must be > 0 */
} qs_param_key;

#define QS_PARAM_KEY_COUNT 108
extern const qs_param_key qs_param_keys[QS_PARAM_KEY_COUNT];

/* Field of p named by key k (k < QS_PARAM_KEY_COUNT). */
qs_scalar *qs_params_field(qs_params *p, size_t k);
qs_scalar qs_params_get(const qs_params *p, size_t k);

/* Index of key name in qs_param_keys, or -1. */
int qs_params_key_index(const char *name);

/* Presets by name; NULL-terminated list of the names. */
extern const char *const qs_param_preset_names[];

/*
 * Fill out with the named preset (core/src/presets.c; README "Vehicles"). "paper-table1":
 * Table 1 of the seed paper read in SI units (see README "The paper model"), plus its
 * motor: the paper model's and Figure 2's, a poor vehicle for the rigid model (its Iz is
 * 45 times Ix + Iy). "x500", "iris", "crazyflie", "quad-5inch": vehicles people fly, each
 * rotor table in its flight stack's numbering. Returns QS_OK, QS_ERR_UNKNOWN_NAME (out
 * untouched) or QS_ERR_ARG.
 */
qs_err qs_params_preset(const char *name, qs_params *out);

/* The presets as objects: a firmware image that copies one links that one alone (no name
   lookup, no strcmp, the others dropped by --gc-sections). */
extern const qs_params qs_preset_paper_table1, qs_preset_x500, qs_preset_iris,
    qs_preset_crazyflie, qs_preset_quad_5inch;

/* Validation findings: every problem found, not only the first. */
#define QS_PARAMS_MAX_PROBLEMS 48
typedef struct qs_param_problem {
    qs_err code;      /* what is wrong */
    const char *key;  /* the key it concerns (first of several for cross-field checks) */
    bool warning;     /* true: reported but allowed (non-strict mode) */
    double value;     /* QS_ERR_RANGE: the key's value; QS_ERR_THRUST_TO_WEIGHT: the ratio */
    double min, max;  /* QS_ERR_RANGE: the key's envelope; QS_ERR_THRUST_TO_WEIGHT: max */
} qs_param_problem;

typedef struct qs_params_report {
    qs_param_problem items[QS_PARAMS_MAX_PROBLEMS];
    size_t count;     /* entries used in items */
    size_t errors;    /* entries with warning == false */
} qs_params_report;

/* Largest number of GPS fixes in flight (gps_latency_s x gps_rate_hz) the GPS holds. */
#define QS_GPS_MAX_IN_FLIGHT 30.0

/* Largest thrust-to-weight ratio at omega_max (at standard gravity) the envelope takes. */
#define QS_PARAMS_MAX_THRUST_TO_WEIGHT 100.0

/*
 * Check p, every key and then the keys together:
 * - each key: not finite -> QS_ERR_NONFINITE; outside its sign rule -> QS_ERR_NONPOSITIVE
 *   (min > 0, value <= 0), QS_ERR_NEGATIVE (min = 0, value < 0), QS_ERR_EXPO_RANGE
 *   (thrust_expo); outside its envelope [min, max] otherwise -> QS_ERR_RANGE;
 * - omega_idle >= omega_max (QS_ERR_IDLE_GE_MAX); inertia tensor not positive definite
 *   (QS_ERR_INERTIA_TENSOR); 4 Jr > izz (QS_ERR_ROTOR_INERTIA: the yaw inertia holds the
 *   rotors'); 4 b omega_max^2 / (M g0) > QS_PARAMS_MAX_THRUST_TO_WEIGHT
 *   (QS_ERR_THRUST_TO_WEIGHT);
 * - warnings: the inertia triangle inequality (an error when strict; paper-table1 violates
 *   it: Iz = 3.086 > Ix + Iy), and a vehicle that cannot hover at omega_max (QS_ERR_TRIM).
 * rep may be NULL. Returns QS_OK when there is no error (warnings allowed), else the first
 * error's code.
 */
qs_err qs_params_validate(const qs_params *p, bool strict, qs_params_report *rep);

/*
 * Euler's equations about the principal axes need, per unit inertia, 1/I and the coupling
 * factors kx = (Iy-Iz)/Ix, ky = (Iz-Ix)/Iy, kz = (Ix-Iy)/Iz (both models use them).
 */
typedef struct qs_euler_terms {
    qs_scalar inv_ix, inv_iy, inv_iz; /* 1/(kg m^2) */
    qs_scalar kx, ky, kz;
} qs_euler_terms;

/* From p's principal moments (valid p). */
void qs_euler_terms_init(const qs_params *p, qs_euler_terms *t);

/*
 * Hover rotor speed of a square frame of equal rotors with the shorthand b,
 * sqrt(M g / (4 b)) rad/s (valid p); any table: qs/trim.h.
 */
qs_scalar qs_params_hover_omega_rad_s(const qs_params *p);

/* Thrust-to-weight ratio at full command: sum_i b_i omega_max^2 / (M g) (valid p, g > 0). */
qs_scalar qs_params_thrust_to_weight(const qs_params *p);

/*
 * Make the rotor table follow its shorthand: with arm, each rotor to (+-arm_m, +-arm_m) in
 * the quadrant it is in (a rotor on an axis keeps its place); with thrust, every b_i =
 * thrust_coeff_n_s2; with drag, every d_i = drag_coeff_n_m_s2; with inertia, every J_i =
 * rotor_inertia_kg_m2. Spins and heights stay. What a parameter file that sets the
 * shorthand and not the table gets; code that changes arm_m, thrust_coeff_n_s2,
 * drag_coeff_n_m_s2 or rotor_inertia_kg_m2 of a set calls it the same way.
 */
void qs_params_apply_shorthand(qs_params *p, bool arm, bool thrust, bool drag, bool inertia);

#endif /* QS_PARAMS_H */
