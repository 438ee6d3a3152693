/*
 * The Betaflight SITL codec (hal/bridge_betaflight.h): packet sizes and byte layouts against
 * Betaflight's structs as this test lays them out itself (little-endian doubles, floats,
 * uint16 in order; target.h of 301d01abc4), exact-length validation, and every frame
 * conversion axis by axis against ../shared/design/hil-protocols.md's formulas, written
 * here from the physics of each case (a tilted rest, each body rate alone, a move north and
 * east), and for a vehicle at rest on the ground through the model's own sensors.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal/bridge_betaflight.h"
#include "qs/vehicle.h"
#include "qs_test.h"

#if QS_SCALAR_FLOAT
#define TOL(d, f) (f)
#else
#define TOL(d, f) (d)
#endif

#define G0 9.80665
#define PI 3.14159265358979323846

/* A little-endian double at p, assembled by hand. */
static void le_double(uint8_t *p, double x)
{
    uint64_t v;
    memcpy(&v, &x, sizeof v);
    for (int k = 0; k < 8; k++)
        p[k] = (uint8_t)(v >> (8 * k));
}

static void test_layouts(void)
{
    /* fdm_packet: 18 doubles in the struct's order. */
    hal_bf_fdm f;
    double vals[18];
    for (int i = 0; i < 18; i++)
        vals[i] = 0.5 + i * 1.25 - (i % 3 == 0 ? 7.0 : 0.0);
    f.timestamp_s = vals[0];
    memcpy(f.gyro_rad_s, &vals[1], 3 * sizeof(double));
    memcpy(f.accel_m_s2, &vals[4], 3 * sizeof(double));
    memcpy(f.quat, &vals[7], 4 * sizeof(double));
    memcpy(f.velocity_m_s, &vals[11], 3 * sizeof(double));
    memcpy(f.position, &vals[14], 3 * sizeof(double));
    f.pressure_pa = vals[17];
    uint8_t got[HAL_BF_FDM_BYTES], want[HAL_BF_FDM_BYTES];
    QS_CHECK_INT(hal_bf_fdm_encode(&f, got), 144);
    for (int i = 0; i < 18; i++)
        le_double(&want[8 * i], vals[i]);
    QS_CHECK(memcmp(got, want, sizeof got) == 0);
    hal_bf_fdm back;
    QS_CHECK_INT(hal_bf_fdm_decode(got, sizeof got, &back), QS_OK);
    QS_CHECK(memcmp(&back, &f, sizeof f) == 0);
    QS_CHECK_INT(hal_bf_fdm_decode(got, 143, &back), QS_ERR_ARG);
    QS_CHECK_INT(hal_bf_fdm_decode(got, 145, &back), QS_ERR_ARG);

    /* rc_packet: a double, then 16 uint16 little-endian. */
    uint16_t ch[HAL_BF_RC_CHANNELS];
    for (int i = 0; i < HAL_BF_RC_CHANNELS; i++)
        ch[i] = (uint16_t)(1000 + 61 * i);
    uint8_t rc[HAL_BF_RC_BYTES];
    QS_CHECK_INT(hal_bf_rc_encode(12.5, ch, rc), 40);
    uint8_t rc_want[40];
    le_double(rc_want, 12.5);
    for (int i = 0; i < 16; i++) {
        rc_want[8 + 2 * i] = (uint8_t)(ch[i] % 256);
        rc_want[9 + 2 * i] = (uint8_t)(ch[i] / 256);
    }
    QS_CHECK(memcmp(rc, rc_want, sizeof rc) == 0);
    double ts;
    uint16_t ch2[HAL_BF_RC_CHANNELS];
    QS_CHECK_INT(hal_bf_rc_decode(rc, 40, &ts, ch2), QS_OK);
    QS_CHECK(ts == 12.5 && memcmp(ch, ch2, sizeof ch) == 0);
    QS_CHECK_INT(hal_bf_rc_decode(rc, 39, &ts, ch2), QS_ERR_ARG);

    /* servo_packet_raw: uint16 count, 2 pad bytes, 16 floats: 68 bytes. */
    uint8_t raw[HAL_BF_SERVO_RAW_BYTES];
    memset(raw, 0, sizeof raw);
    raw[0] = 4;
    const float pw[4] = { 1000.0f, 1055.0f, 1500.5f, 2000.0f };
    for (int i = 0; i < 4; i++) {
        uint32_t u;
        memcpy(&u, &pw[i], 4);
        for (int k = 0; k < 4; k++)
            raw[4 + 4 * i + k] = (uint8_t)(u >> (8 * k));
    }
    uint16_t n = 0;
    float pwm[HAL_BF_PWM_CHANNELS];
    QS_CHECK_INT(hal_bf_servo_raw_decode(raw, 68, &n, pwm), QS_OK);
    QS_CHECK_INT(n, 4);
    for (int i = 0; i < 4; i++)
        QS_CHECK(pwm[i] == pw[i]);
    QS_CHECK(pwm[4] == 0.0f);
    uint8_t re[HAL_BF_SERVO_RAW_BYTES];
    QS_CHECK_INT(hal_bf_servo_raw_encode(n, pwm, re), 68);
    QS_CHECK(memcmp(re, raw, sizeof raw) == 0);
    /* Wrong lengths, a count beyond 16, a NaN pulse: refused, nothing written. */
    float keep[HAL_BF_PWM_CHANNELS];
    memcpy(keep, pwm, sizeof keep);
    QS_CHECK_INT(hal_bf_servo_raw_decode(raw, 67, &n, pwm), QS_ERR_ARG);
    QS_CHECK_INT(hal_bf_servo_raw_decode(raw, 69, &n, pwm), QS_ERR_ARG);
    QS_CHECK_INT(hal_bf_servo_raw_decode(raw, 16, &n, pwm), QS_ERR_ARG);
    raw[0] = 17;
    QS_CHECK_INT(hal_bf_servo_raw_decode(raw, 68, &n, pwm), QS_ERR_ARG);
    raw[0] = 4;
    raw[4 + 4 * 7 + 3] = 0x7f; /* pulse 8: an exponent of all ones */
    raw[4 + 4 * 7 + 2] = 0xc0;
    QS_CHECK_INT(hal_bf_servo_raw_decode(raw, 68, &n, pwm), QS_ERR_ARG);
    QS_CHECK(memcmp(keep, pwm, sizeof keep) == 0);

    /* servo_packet: 4 floats. */
    const float sp[4] = { 0.0f, 0.25f, 0.5f, 1.0f };
    uint8_t s16[HAL_BF_SERVO_BYTES];
    QS_CHECK_INT(hal_bf_servo_encode(sp, s16), 16);
    float sp2[4];
    QS_CHECK_INT(hal_bf_servo_decode(s16, 16, sp2), QS_OK);
    QS_CHECK(memcmp(sp, sp2, sizeof sp) == 0);
    QS_CHECK_INT(hal_bf_servo_decode(s16, 15, sp2), QS_ERR_ARG);
}

static qs_sensor_sample blank(void)
{
    qs_sensor_sample s;
    memset(&s, 0, sizeof s);
    return s;
}

static void test_conversions(void)
{
    hal_bf_home home;
    QS_CHECK_INT(hal_bf_home_init(&home, 47.397742, 8.545594, 488.0), QS_OK);
    const qs_scalar level[4] = { 1, 0, 0, 0 };
    hal_bf_fdm f;

    /* Tilted rest, roll right by 0.3 rad (right side down: +phi about body x, FLU): the
       specific force g (0, sin phi, cos phi) in the body; sent negated. */
    const double phi = 0.3, theta = 0.2;
    qs_sensor_sample s = blank();
    s.accel_m_s2[1] = (qs_scalar)(G0 * sin(phi));
    s.accel_m_s2[2] = (qs_scalar)(G0 * cos(phi));
    hal_bf_fdm_from_sample(&s, level, &home, 1.0, &f);
    QS_CHECK_NEAR(f.accel_m_s2[0], 0, 0);
    QS_CHECK_NEAR(f.accel_m_s2[1], -G0 * sin(phi), TOL(1e-15, 1e-6));
    QS_CHECK_NEAR(f.accel_m_s2[2], -G0 * cos(phi), TOL(1e-15, 1e-6));
    /* Nose down by 0.2 rad (+theta about body y, FLU, takes the nose down): f = g (-sin
       theta, 0, cos theta); sent (g sin theta, 0, -g cos theta). */
    s = blank();
    s.accel_m_s2[0] = (qs_scalar)(-G0 * sin(theta));
    s.accel_m_s2[2] = (qs_scalar)(G0 * cos(theta));
    hal_bf_fdm_from_sample(&s, level, &home, 1.0, &f);
    QS_CHECK_NEAR(f.accel_m_s2[0], G0 * sin(theta), TOL(1e-15, 1e-6));
    QS_CHECK_NEAR(f.accel_m_s2[1], 0, 0);
    QS_CHECK_NEAR(f.accel_m_s2[2], -G0 * cos(theta), TOL(1e-15, 1e-6));

    /* Each body rate alone: gyro (p, -q, r). */
    for (int a = 0; a < 3; a++) {
        s = blank();
        s.gyro_rad_s[a] = QS_K(0.7);
        hal_bf_fdm_from_sample(&s, level, &home, 1.0, &f);
        for (int b = 0; b < 3; b++) {
            const double want = a == b ? (a == 1 ? -0.7 : 0.7) : 0.0;
            QS_CHECK_NEAR(f.gyro_rad_s[b], want, TOL(1e-15, 1e-7));
        }
    }

    /* At home: the home fix; 100 m north and 50 m east (world y = -50): as Betaflight reads
       it back (mirrored about the first fix, 2 origin - sent), latitude grows by 100 m and
       longitude by 50 m on the local tangent plane. */
    s = blank();
    hal_bf_fdm_from_sample(&s, level, &home, 0.0, &f);
    QS_CHECK(f.position[0] == 8.545594 && f.position[1] == 47.397742 && f.position[2] == 488.0);
    const double lon0 = f.position[0], lat0 = f.position[1];
    s.gps_pos_m[0] = QS_K(100.0);
    s.gps_pos_m[1] = QS_K(-50.0);
    s.gps_pos_m[2] = QS_K(3.0);
    hal_bf_fdm_from_sample(&s, level, &home, 0.1, &f);
    const double lat_bf = 2 * lat0 - f.position[1], lon_bf = 2 * lon0 - f.position[0];
    const double r = 6378137.0, k = 180.0 / (PI * r);
    printf("100 m north, 50 m east: Betaflight reads lat %+.9f, lon %+.9f deg from home, alt "
           "%.3f m\n", lat_bf - lat0, lon_bf - lon0, f.position[2]);
    QS_CHECK_NEAR(lat_bf - lat0, 100.0 * k, 1e-13); /* a few ulp of 47 deg */
    QS_CHECK_NEAR(lon_bf - lon0, 50.0 * k / cos(47.397742 * PI / 180.0), TOL(1e-13, 1e-10));
    QS_CHECK_NEAR(f.position[2], 491.0, 1e-12);
    /* Velocity east-north-up: world (vx north, vy west, vz up) = (2, -3, 1): E 3, N 2, U 1. */
    s = blank();
    s.gps_vel_m_s[0] = QS_K(2.0);
    s.gps_vel_m_s[1] = QS_K(-3.0);
    s.gps_vel_m_s[2] = QS_K(1.0);
    hal_bf_fdm_from_sample(&s, level, &home, 0.0, &f);
    QS_CHECK(f.velocity_m_s[0] == 3.0 && f.velocity_m_s[1] == 2.0 && f.velocity_m_s[2] == 1.0);
    /* The quaternion body FRD -> NED: a yaw of +0.5 rad (counter-clockwise from above,
       world z up) is a heading of -0.5 rad in NED: (cos 0.25, 0, 0, -sin 0.25). */
    const qs_scalar yaw[4] = { (qs_scalar)cos(0.25), 0, 0, (qs_scalar)sin(0.25) };
    hal_bf_fdm_from_sample(&s, yaw, &home, 0.0, &f);
    QS_CHECK_NEAR(f.quat[0], cos(0.25), TOL(1e-15, 1e-7));
    QS_CHECK_NEAR(f.quat[3], -sin(0.25), TOL(1e-15, 1e-7));
    QS_CHECK(f.quat[1] == 0 && f.quat[2] == 0);
    QS_CHECK_INT(hal_bf_home_init(&home, 89.5, 0, 0), QS_ERR_RANGE);
    QS_CHECK_INT(hal_bf_home_init(&home, NAN, 0, 0), QS_ERR_ARG);
}

/* A quad-5inch at rest on the ground, through the model's own sensors: accelerometer
   (0, 0, -9.80665) and gyro (0, 0, 0) as Betaflight wants them. */
static void test_rest(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("quad-5inch", &p), QS_OK);
    qs_frame fr;
    QS_CHECK_INT(qs_frame_from_params(&p, &fr), QS_OK);
    static qs_vehicle v;
    QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_RIGID, &p, &fr, QS_K(0.001)), QS_OK);
    QS_CHECK_INT(qs_vehicle_rest_on_ground(&v), QS_OK);
    qs_sensors sens;
    QS_CHECK_INT(qs_sensors_setup(&sens, &p, 0, QS_K(0.001)), QS_OK);
    const qs_scalar idle[4] = { 0, 0, 0, 0 };
    for (int k = 0; k < 100; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, idle), QS_OK);
    qs_sensor_sample s;
    QS_CHECK_INT(qs_vehicle_sense(&v, &sens, &s), QS_OK);
    hal_bf_home home;
    QS_CHECK_INT(hal_bf_home_init(&home, 47.397742, 8.545594, 488.0), QS_OK);
    hal_bf_fdm f;
    hal_bf_fdm_from_sample(&s, &v.x[QS_RIGID_QW], &home, 0.1, &f);
    printf("quad-5inch at rest: accel (%.3g, %.3g, %.9f), gyro (%.3g, %.3g, %.3g)\n",
           f.accel_m_s2[0], f.accel_m_s2[1], f.accel_m_s2[2], f.gyro_rad_s[0], f.gyro_rad_s[1],
           f.gyro_rad_s[2]);
    QS_CHECK_NEAR(f.accel_m_s2[0], 0, TOL(1e-12, 1e-5));
    QS_CHECK_NEAR(f.accel_m_s2[1], 0, TOL(1e-12, 1e-5));
    QS_CHECK_NEAR(f.accel_m_s2[2], -G0, TOL(1e-12, 1e-5));
    for (int i = 0; i < 3; i++)
        QS_CHECK_NEAR(f.gyro_rad_s[i], 0, TOL(1e-12, 1e-6));
}

int main(void)
{
    test_layouts();
    test_conversions();
    test_rest();
    return qs_test_finish("test_bridge_betaflight");
}
