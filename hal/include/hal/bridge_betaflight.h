/*
 * The Betaflight SITL simulator protocol as a pure codec: bytes <-> structs and the frame
 * conversions, no sockets, no clock, no allocation (a Cortex-M image could link it too; the
 * sockets and the loop are platform/posix's). Facts from Betaflight's own sources,
 * src/platform/SIMULATOR/ (target/SITL/target.h, sitl.c) at commit 301d01abc4, and
 * ../shared/design/hil-protocols.md (measured by running that build). Little-endian, no
 * padding but the one stated.
 *
 *   UDP 9003, simulator -> Betaflight: fdm_packet, 18 doubles = 144 bytes
 *     timestamp (s); imu_angular_velocity_rpy[3] (rad/s); imu_linear_acceleration_xyz[3]
 *     (m/s^2); imu_orientation_quat[4] (w, x, y, z); velocity_xyz[3] (m/s); position_xyz[3];
 *     pressure (Pa)
 *   UDP 9004, simulator -> Betaflight: rc_packet, double timestamp (s) + uint16 channels[16]
 *     (us; roll, pitch, throttle, yaw, AUX1, ...) = 40 bytes
 *   UDP 9001, Betaflight -> simulator: servo_packet_raw, uint16 motorCount, 2 pad bytes,
 *     float pwm_output_raw[16] (us) = 68 bytes
 *   UDP 9002, Betaflight -> simulator: servo_packet, float motor_speed[4] (0..1) = 16 bytes
 *
 * Frames. The model: world x north, y west, z up; body x forward, y left, z up (FLU).
 * Betaflight's own body frame is FLU too; its sitl.c takes gyro (g0, -g1, g2) and
 * accelerometer -(a0, a1, a2) from the packet, so the simulator sends
 *   gyro   = (p, -q, r)                 rad/s, body rates of the gyro's reading
 *   accel  = (-fx, -fy, -fz)            the accelerometer's specific force negated: at rest
 *                                       level (0, 0, -9.80665)
 *   quat   = (qw, qx, -qy, -qz)          body FRD -> NED (qs/ned.h); feeds only Betaflight's
 *                                       virtual magnetometer, which it ignores by default
 *   velocity = (v_east, v_north, v_up) = (-vy, vx, vz)            m/s, for its virtual GPS
 *   position = (lon, lat, alt)          degrees, degrees, m: its virtual GPS and (alt) its
 *                                       barometer, mirrored about the first fix as
 *                                       Betaflight reads it: lat = lat0 - dN, lon = lon0 - dE
 *                                       (dN = x / R, dE = -y / (R cos lat0) in degrees,
 *                                       R = 6378137 m, a local tangent plane)
 *   pressure = the barometer's reading (Pa; ignored by this build, filled in consistently)
 */
#ifndef HAL_BRIDGE_BETAFLIGHT_H
#define HAL_BRIDGE_BETAFLIGHT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/sensors.h"

#define HAL_BF_PORT_SERVO_RAW 9001 /* Betaflight -> simulator: pulse widths */
#define HAL_BF_PORT_SERVO 9002     /* Betaflight -> simulator: 0..1 motor speeds */
#define HAL_BF_PORT_FDM 9003       /* simulator -> Betaflight: the vehicle's state */
#define HAL_BF_PORT_RC 9004        /* simulator -> Betaflight: RC channels */

#define HAL_BF_FDM_BYTES 144
#define HAL_BF_RC_BYTES 40
#define HAL_BF_SERVO_RAW_BYTES 68
#define HAL_BF_SERVO_BYTES 16
#define HAL_BF_RC_CHANNELS 16
#define HAL_BF_PWM_CHANNELS 16

/* fdm_packet, field by field, in Betaflight's frames (above). */
typedef struct hal_bf_fdm {
    double timestamp_s;
    double gyro_rad_s[3];
    double accel_m_s2[3];
    double quat[4];
    double velocity_m_s[3];
    double position[3]; /* lon deg, lat deg, alt m */
    double pressure_pa;
} hal_bf_fdm;

/* The virtual GPS's origin: the first fix Betaflight sees, and its mirror point. */
typedef struct hal_bf_home {
    double lat_deg, lon_deg, alt_m;
    double m_to_lat_deg;      /* 180 / (pi R) */
    double m_to_lon_deg;      /* 180 / (pi R cos lat0) */
} hal_bf_home;

/* Home at (lat_deg, lon_deg, alt_m): |lat| < 89 deg, finite (QS_ERR_RANGE, QS_ERR_ARG). */
qs_err hal_bf_home_init(hal_bf_home *h, double lat_deg, double lon_deg, double alt_m);

/*
 * The fdm_packet of the sensor readings s (gyro, accelerometer, GPS position and velocity,
 * barometer) and the attitude quat_b2w (w, x, y, z, body FLU -> world z up), timestamped
 * timestamp_s (real-time mode: the wall clock when it is sent).
 */
void hal_bf_fdm_from_sample(const qs_sensor_sample *s, const qs_scalar quat_b2w[4],
                            const hal_bf_home *home, double timestamp_s, hal_bf_fdm *out);

/* Serialise f into out[HAL_BF_FDM_BYTES]; returns HAL_BF_FDM_BYTES. */
size_t hal_bf_fdm_encode(const hal_bf_fdm *f, uint8_t out[HAL_BF_FDM_BYTES]);

/* The inverse, for tests and fake peers: QS_ERR_ARG unless len == HAL_BF_FDM_BYTES. */
qs_err hal_bf_fdm_decode(const uint8_t *buf, size_t len, hal_bf_fdm *out);

/* rc_packet of timestamp_s and channels[16] (us) into out[HAL_BF_RC_BYTES]. */
size_t hal_bf_rc_encode(double timestamp_s, const uint16_t channels[HAL_BF_RC_CHANNELS],
                        uint8_t out[HAL_BF_RC_BYTES]);

/* The inverse (tests, fake peers): QS_ERR_ARG unless len == HAL_BF_RC_BYTES. */
qs_err hal_bf_rc_decode(const uint8_t *buf, size_t len, double *timestamp_s,
                        uint16_t channels[HAL_BF_RC_CHANNELS]);

/*
 * servo_packet_raw: exactly HAL_BF_SERVO_RAW_BYTES, motorCount <= 16, every pulse finite;
 * else QS_ERR_ARG (the caller counts it as malformed) and nothing written.
 */
qs_err hal_bf_servo_raw_decode(const uint8_t *buf, size_t len, uint16_t *motor_count,
                               float pwm_us[HAL_BF_PWM_CHANNELS]);

/* The inverse (tests, fake peers). */
size_t hal_bf_servo_raw_encode(uint16_t motor_count, const float pwm_us[HAL_BF_PWM_CHANNELS],
                               uint8_t out[HAL_BF_SERVO_RAW_BYTES]);

/* servo_packet: exactly HAL_BF_SERVO_BYTES, every speed finite; else QS_ERR_ARG. */
qs_err hal_bf_servo_decode(const uint8_t *buf, size_t len, float speed[4]);

/* The inverse (tests, fake peers). */
size_t hal_bf_servo_encode(const float speed[4], uint8_t out[HAL_BF_SERVO_BYTES]);

#endif /* HAL_BRIDGE_BETAFLIGHT_H */
