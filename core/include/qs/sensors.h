/*
 * Sensor models on top of a model's true state: gyro, accelerometer, barometer,
 * magnetometer and GPS. Two layers:
 *
 * The plain sample (qs_sensors_sample): a constant bias per axis and white Gaussian noise
 * per sample from the project's own generator (qs/rng.h), a pure function of (seed, step
 * number, true values): the same seed gives the same bits on every platform and whichever
 * steps are looked at.
 *
 *   gyro  = w_b + bias + n,           n ~ N(0, gyro_noise^2) per axis
 *   accel = f_b + bias + n            f_b: specific force, body frame (+g up at rest)
 *   baro  = p_ISA(baro_alt0 + z) + bias + n
 *
 * IMU realism (README "Effects"), stateful and advanced once per physics step by
 * qs_sensors_update, on when any of its keys is set (else the plain sample is all there is,
 * at no cost):
 *   - the IMU samples at imu_rate_hz (instants k / rate on the physics step's grid: the
 *     first step at or after each; 0 = every step) and outputs the mean of each
 *     imu_decimation samples (an output data rate of rate / decimation), held between.
 *     Exactly: with P = 1 / (rate dt) (>= 1), sample k is taken at step k P when P is
 *     within round-off (QS_SENSORS_RATE_TOL relative) of a whole number, which it then
 *     becomes, else at step ceil(k P (1 - 1e-12)) (the 1e-12 puts an instant that the
 *     rounding of P moved just past a step back on it); the same rule for the GPS;
 *   - white noise as a density N: sigma = N sqrt(imu_rate) per sample, on top of the
 *     plain per-sample noise (independent, variances add; the plain part keeps its bits);
 *   - bias random walk K: b_k+1 = b_k + K sqrt(1 / imu_rate) n_k, from the plain bias
 *     (Allan deviation: N / sqrt(tau) and K sqrt(tau / 3), as Gazebo's and PX4's IMU);
 *     imu_rate is the effective 1 / (P dt);
 *   - vibration: each rotor's imbalance, a vector rotating with the rotor in the body x-y
 *     plane, k Omega_i^2 (cos phi_i, s_i sin phi_i, 0), phi_i = integral of Omega_i dt
 *     (integrated per step: phi_i at step n is the sum of Omega_i dt over the steps before
 *     it, 0 at step 0, wrapped into [0, 2 pi) by subtraction), on the accelerometer
 *     (vib_accel) and the gyro (vib_gyro);
 *   - clipping at +-range per axis (0 = none), last (on the published mean), each clipped
 *     axis of each output counted (the counters saturate at UINT32_MAX);
 *   - magnetometer: the home's field B_w (world x north, y west, z up: (B cos I cos D,
 *     -B cos I sin D, -B sin I)), B_b = R^T B_w + bias + noise, sampled with the IMU;
 *   - GPS: position and velocity (world) at gps_rate_hz (0 = every step), each fix with
 *     white noise (horizontal per axis, vertical, velocity per axis) and reported
 *     gps_latency_s after it was taken (rounded to whole steps; up to QS_GPS_MAX_IN_FLIGHT
 *     fixes in flight). Before the first IMU output and before the first fix is reported,
 *     the reading is the current truth (true rate and specific force, R^T B_w, true
 *     position and velocity): a value a consumer can start from, with nothing held yet.
 * Random numbers (normal pairs, qs_rng_gauss2_at, one stream per part, so each effect's
 * draws do not depend on which others are on): stream QS_RNG_STREAM_IMU pair 6k + j for
 * IMU sample k: j = 0 density gyro x, y; 1 gyro z, accel x; 2 accel y, z; 3..5 the walks
 * in the same order. QS_RNG_STREAM_MAG pair 2k: x, y; 2k + 1: z (first of the pair).
 * QS_RNG_STREAM_GPS pair 3f for fix f: pos x, y; 3f + 1: pos z, vel x; 3f + 2: vel y, z.
 *
 * ISA (ICAO standard atmosphere), geopotential altitude h in m:
 *   h <= 11 km: p = 101325 (1 - 0.0065 h / 288.15)^(g0 / (R 0.0065)),  g0 / (R L) = 5.25588
 *   h >  11 km: p = p(11 km) exp(-g0 (h - 11000) / (R 216.65))    (isothermal layer;
 *               p(11 km) = 22632.04 Pa with these constants)
 * with g0 = 9.80665 m/s^2, R = 287.05287 J/(kg K). Above 20 km the isothermal formula
 * continues (the next layer's lapse rate is ignored); below sea level the tropospheric
 * formula continues. Gaussian noise: Marsaglia's polar method, in double.
 */
#ifndef QS_SENSORS_H
#define QS_SENSORS_H

#include <stdbool.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"


/* The true values a sample is made of, at one step (qs_vehicle_truth fills it). */
typedef struct qs_sensor_truth {
    uint64_t step;               /* the vehicle's step count */
    qs_scalar rate_rad_s[3];     /* body rate */
    qs_scalar specific_force_m_s2[3]; /* body frame */
    qs_scalar pos_m[3];          /* world */
    qs_scalar vel_m_s[3];        /* world */
    qs_scalar quat[4];           /* body -> world, w x y z */
    qs_scalar omega_rad_s[4];    /* rotor speeds */
    int8_t spin[4];              /* rotor spins, +1 ccw from above */
} qs_sensor_truth;

/* One GPS fix. */
typedef struct qs_gps_fix {
    qs_scalar pos_m[3];          /* world */
    qs_scalar vel_m_s[3];        /* world */
    uint64_t due_step;           /* reported from this step on */
} qs_gps_fix;

#define QS_GPS_FIXES 32          /* > QS_GPS_MAX_IN_FLIGHT + 1 */

typedef struct qs_sensors {
    /* configuration */
    uint64_t seed;
    qs_scalar gyro_bias_rad_s[3], accel_bias_m_s2[3], baro_bias_pa;
    double gyro_noise_rad_s, accel_noise_m_s2, baro_noise_pa; /* standard deviations */
    double baro_alt0_m;
    bool realism;                /* any IMU realism, magnetometer noise or GPS effect on */
    double dt_s;                 /* physics step */
    double imu_rate_hz;          /* effective: 1 / dt when 0 */
    uint32_t decimation;         /* >= 1 */
    double gyro_white_rad_s, accel_white_m_s2;   /* density noise per sample */
    double gyro_walk_rad_s, accel_walk_m_s2;     /* walk step per sample */
    double vib_accel, vib_gyro;  /* k, per (rad/s)^2 */
    qs_scalar gyro_range_rad_s, accel_range_m_s2; /* 0 = none */
    qs_scalar mag_field_w_t[3];  /* world */
    qs_scalar mag_bias_t[3];
    double mag_noise_t;
    double gps_rate_hz;          /* effective: 1 / dt when 0 */
    uint64_t gps_latency_steps;
    double imu_period_steps, gps_period_steps; /* P = 1 / (rate dt) >= 1, see above */
    double gps_pos_noise_m, gps_alt_noise_m, gps_vel_noise_m_s;
    /* state (qs_sensors_update) */
    uint64_t imu_samples;        /* IMU samples taken */
    uint64_t gps_fixes;          /* GPS fixes taken */
    uint64_t imu_due_step, gps_due_step; /* the steps the next sample and fix are due at */
    double gyro_walk_bias_rad_s[3], accel_walk_bias_m_s2[3]; /* the walks' part of the bias */
    double vib_phase_rad[4];     /* phi_i, in [0, 2 pi) */
    double acc_gyro[3], acc_accel[3], acc_mag[3]; /* decimation sums */
    uint32_t acc_count;
    qs_scalar out_gyro_rad_s[3], out_accel_m_s2[3], out_mag_t[3]; /* held output */
    bool have_output;
    qs_gps_fix gps[QS_GPS_FIXES]; /* ring of fixes in flight */
    uint32_t gps_head, gps_count;
    qs_gps_fix gps_out;          /* the fix reported now */
    bool have_gps;
    uint32_t gyro_clipped, accel_clipped; /* samples clipped (per axis and sample) */
} qs_sensors;

typedef struct qs_sensor_sample {
    qs_scalar gyro_rad_s[3];  /* body rate, rad/s */
    qs_scalar accel_m_s2[3];  /* specific force, body frame, m/s^2 */
    qs_scalar baro_pa;        /* static pressure, Pa */
    qs_scalar mag_t[3];       /* magnetic field, body frame, T */
    qs_scalar gps_pos_m[3];   /* GPS position, world, m */
    qs_scalar gps_vel_m_s[3]; /* GPS velocity, world, m/s */
} qs_sensor_sample;

/* From validated p (biases, noise, baro_alt0_m) and a seed: the plain sample only (the
   realism keys are not looked at: realism off, the rest of s zeroed, so the magnetometer
   reads 0 and the GPS the truth). */
void qs_sensors_init(qs_sensors *s, const qs_params *p, uint64_t seed);

/* Relative round-off allowed in rate x dt (the rate check, whole periods): the keys and
   dt_s are qs_scalar, so a float build's 1000 Hz and 0.001 s miss 1 by ~5e-8. */
#define QS_SENSORS_RATE_TOL (1e-9 + 16.0 * QS_SCALAR_EPSILON)

/*
 * The full set from validated p, seed and the physics step dt_s (> 0): plain sample plus
 * the realism above. QS_ERR_ARG for NULL, dt_s <= 0 or not finite, or a realism key
 * negative or not finite (or imu_decimation not whole; the envelope's upper limits are
 * qs_params_validate's); QS_ERR_RANGE
 * when imu_rate_hz or gps_rate_hz is above 1 / dt_s (rate dt > 1 + QS_SENSORS_RATE_TOL:
 * the physics step cannot sample that fast) or the GPS would hold more than QS_GPS_FIXES
 * fixes in flight (gps_rate_hz 0, every step, with gps_latency_s above 30 steps). On any
 * error but a NULL, s is left as qs_sensors_init leaves it (realism off).
 */
qs_err qs_sensors_setup(qs_sensors *s, const qs_params *p, uint64_t seed, qs_scalar dt_s);

/*
 * Advance the stateful parts to truth t (call once per step, at consecutive steps from
 * step 0 on; nothing when realism is off).
 */
void qs_sensors_update(qs_sensors *s, const qs_sensor_truth *t);

/*
 * The readings at truth t (the step last updated to): with realism, the held IMU output,
 * the magnetometer and the reported GPS fix; without, the plain sample of t's step, the
 * noise-free field and the true position and velocity. The barometer is always the plain
 * sample of t's step.
 */
void qs_sensors_read(const qs_sensors *s, const qs_sensor_truth *t, qs_sensor_sample *out);

/*
 * Sample at step number step from the true body rate, specific force and height z (m,
 * world, above the z = 0 ground).
 */
void qs_sensors_sample(const qs_sensors *s, uint64_t step, const qs_scalar rate_rad_s[3],
                       const qs_scalar specific_force_m_s2[3], qs_scalar z_m,
                       qs_sensor_sample *out);

/* ISA static pressure (Pa) at geopotential altitude alt_m above mean sea level. */
double qs_isa_pressure_pa(double alt_m);

/*
 * Standard normal pair number pair of step step: Marsaglia's polar method on the
 * SplitMix64 stream of (seed, step, pair). Exposed for the tests.
 */
void qs_sensors_gauss2(uint64_t seed, uint64_t step, unsigned pair, double out[2]);

#endif /* QS_SENSORS_H */
