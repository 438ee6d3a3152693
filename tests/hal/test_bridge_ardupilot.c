/*
 * The ArduPilot JSON codec (hal/bridge_ardupilot.h): the servo packet's layout as this test
 * lays it out byte by byte (SIM_JSON.h's servo_packet_16 / _32 at 6a8c9b91f2), its magic and
 * exact-length checks, the reply line against one written here by hand from the parser's
 * rules (compact separators, "\n{...}\n", the keys SIM_JSON.h's keytable reads), and each
 * frame conversion axis by axis (hil-protocols.md: gyro (p, -q, -r), accel (fx, -fy, -fz),
 * position (x, -y, -z), velocity (vx, -vy, -vz), quaternion (qw, qx, -qy, -qz)).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal/bridge_ardupilot.h"
#include "qs_test.h"

static void test_servo(void)
{
    uint8_t b[72];
    memset(b, 0, sizeof b);
    b[0] = 0x1a; /* 18458 = 0x481a */
    b[1] = 0x48;
    b[2] = 0xb0; /* 1200 = 0x04b0 */
    b[3] = 0x04;
    b[4] = 7; /* frame_count 0x01000007 */
    b[7] = 1;
    for (int i = 0; i < 16; i++) {
        b[8 + 2 * i] = (uint8_t)((1000 + 10 * i) & 0xff);
        b[9 + 2 * i] = (uint8_t)((1000 + 10 * i) >> 8);
    }
    hal_ap_servo s;
    QS_CHECK_INT(hal_ap_servo_decode(b, 40, &s), QS_OK);
    QS_CHECK_INT(s.channels, 16);
    QS_CHECK_INT(s.frame_rate_hz, 1200);
    QS_CHECK(s.frame_count == 0x01000007u);
    for (int i = 0; i < 16; i++)
        QS_CHECK_INT(s.pwm_us[i], 1000 + 10 * i);
    uint8_t e[72];
    QS_CHECK_INT(hal_ap_servo_encode(&s, e), 40);
    QS_CHECK(memcmp(e, b, 40) == 0);
    /* Wrong lengths for the magic, an unknown magic: refused, nothing written. */
    const hal_ap_servo keep = s;
    QS_CHECK_INT(hal_ap_servo_decode(b, 39, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_ap_servo_decode(b, 41, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_ap_servo_decode(b, 72, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_ap_servo_decode(b, 1, &s), QS_ERR_ARG);
    b[0] = 0x1b;
    QS_CHECK_INT(hal_ap_servo_decode(b, 40, &s), QS_ERR_ARG);
    /* A frame rate of 0 Hz has no step. */
    b[0] = 0x1a;
    b[2] = b[3] = 0;
    QS_CHECK_INT(hal_ap_servo_decode(b, 40, &s), QS_ERR_ARG);
    b[2] = 0xb0;
    b[3] = 0x04;
    QS_CHECK(memcmp(&keep, &s, sizeof s) == 0);
    /* 29569 = 0x7381 with 32 channels: 72 bytes. */
    b[0] = 0x81;
    b[1] = 0x73;
    b[8 + 2 * 31] = 0xd0; /* channel 32: 2000 = 0x07d0 */
    b[9 + 2 * 31] = 0x07;
    QS_CHECK_INT(hal_ap_servo_decode(b, 72, &s), QS_OK);
    QS_CHECK_INT(s.channels, 32);
    QS_CHECK_INT(s.pwm_us[31], 2000);
    QS_CHECK_INT(hal_ap_servo_decode(b, 40, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_ap_servo_encode(&s, e), 72);
    QS_CHECK(memcmp(e, b, 72) == 0);
}

static qs_sensor_sample blank(void)
{
    qs_sensor_sample s;
    memset(&s, 0, sizeof s);
    return s;
}

static void test_frames(void)
{
    const qs_scalar zero[3] = { 0, 0, 0 }, level[4] = { 1, 0, 0, 0 };
    hal_ap_state st;
    /* Each body rate alone. */
    for (int a = 0; a < 3; a++) {
        qs_sensor_sample s = blank();
        s.gyro_rad_s[a] = QS_K(0.5);
        hal_ap_state_from(&s, zero, zero, level, 0, &st);
        for (int b = 0; b < 3; b++)
            QS_CHECK(st.gyro_rad_s[b] == (a == b ? (a == 0 ? 0.5 : -0.5) : 0.0));
    }
    /* At rest, level: the specific force (0, 0, +g) up is (0, 0, -g) FRD. */
    qs_sensor_sample s = blank();
    s.accel_m_s2[2] = QS_K(9.80665);
    s.accel_m_s2[1] = QS_K(0.25); /* toward body left: FRD's y is right */
    s.accel_m_s2[0] = QS_K(0.125);
    hal_ap_state_from(&s, zero, zero, level, 0, &st);
    QS_CHECK(st.accel_m_s2[0] == 0.125 && st.accel_m_s2[1] == -0.25);
    QS_CHECK(st.accel_m_s2[2] == -(double)QS_K(9.80665));
    /* 10 m north, 5 m west, 2 m up: NED (10, -5, -2); moving west at 3 m/s: east -3. */
    const qs_scalar pos[3] = { 10, 5, 2 }, vel[3] = { 0, 3, -1 };
    hal_ap_state_from(&s, pos, vel, level, 0, &st);
    QS_CHECK(st.position_m[0] == 10 && st.position_m[1] == -5 && st.position_m[2] == -2);
    QS_CHECK(st.velocity_m_s[0] == 0 && st.velocity_m_s[1] == -3 && st.velocity_m_s[2] == 1);
    /* A yaw of +0.5 rad counter-clockwise from above is a heading of -0.5 rad in NED. */
    const qs_scalar yaw[4] = { (qs_scalar)cos(0.25), 0, 0, (qs_scalar)sin(0.25) };
    hal_ap_state_from(&s, pos, vel, yaw, 0, &st);
    QS_CHECK(st.quat[0] == (double)yaw[0] && st.quat[3] == -(double)yaw[3]);
    QS_CHECK(st.quat[1] == 0 && st.quat[2] == 0);
}

static void test_json(void)
{
    hal_ap_state st;
    memset(&st, 0, sizeof st);
    st.timestamp_s = 1.5;
    st.gyro_rad_s[0] = 0.25;
    st.gyro_rad_s[1] = -0.5;
    st.accel_m_s2[2] = -9.80665;
    st.position_m[0] = 1;
    st.position_m[1] = 2;
    st.position_m[2] = -3;
    st.quat[0] = 1;
    char line[HAL_AP_JSON_MAX];
    const size_t n = hal_ap_json_encode(&st, line, sizeof line);
    /* Written by hand from SIM_JSON's rules: compact, the line between two newlines. */
    static const char want[] =
        "\n{\"timestamp\":1.5,\"imu\":{\"gyro\":[0.25,-0.5,0],\"accel_body\":[0,0,-9.80665]},"
        "\"position\":[1,2,-3],\"velocity\":[0,0,0],\"quaternion\":[1,0,0,0]}\n";
    QS_CHECK_INT(n, strlen(want));
    QS_CHECK_STREQ(line, want);
    /* With the pack. */
    st.battery = true;
    st.voltage_v = 16.5;
    st.current_a = 12.25;
    QS_CHECK(hal_ap_json_encode(&st, line, sizeof line) > 0);
    QS_CHECK(strstr(line, ",\"battery\":{\"voltage\":16.5,\"current\":12.25}}\n") != NULL);
    /* The optional rangefinder and airspeed after the quaternion, before the pack. */
    st.rangefinder = st.airspeed = true;
    st.rng_1_m = 0.125;
    st.airspeed_m_s = 3.5;
    QS_CHECK(hal_ap_json_encode(&st, line, sizeof line) > 0);
    QS_CHECK(strstr(line, "\"quaternion\":[1,0,0,0],\"rng_1\":0.125,\"airspeed\":3.5,"
                          "\"battery\":{") != NULL);
    st.rng_1_m = NAN;
    QS_CHECK_INT(hal_ap_json_encode(&st, line, sizeof line), 0);
    st.rng_1_m = -1.2345678901234567e-300;
    st.airspeed_m_s = -1.2345678901234567e-300;
    st.voltage_v = st.current_a = -1.2345678901234567e-300;
    /* The largest values it can meet fit the line. */
    for (int i = 0; i < 3; i++)
        st.gyro_rad_s[i] = st.accel_m_s2[i] = st.velocity_m_s[i] = st.position_m[i] = -1.2345678901234567e-300;
    for (int i = 0; i < 4; i++)
        st.quat[i] = -1.2345678901234567e-300;
    st.timestamp_s = -1.2345678901234567e-300;
    QS_CHECK(hal_ap_json_encode(&st, line, sizeof line) > 0);
    /* Nothing that ArduPilot would misread: a NaN or an infinity sends nothing. */
    st.velocity_m_s[1] = NAN;
    QS_CHECK_INT(hal_ap_json_encode(&st, line, sizeof line), 0);
    st.velocity_m_s[1] = 0;
    st.current_a = INFINITY;
    QS_CHECK_INT(hal_ap_json_encode(&st, line, sizeof line), 0);
    st.current_a = 0;
    st.airspeed_m_s = -INFINITY;
    QS_CHECK_INT(hal_ap_json_encode(&st, line, sizeof line), 0);
    st.current_a = 0;
    QS_CHECK_INT(hal_ap_json_encode(&st, line, 100), 0);
}

static hal_ap_frame_kind take(hal_ap_session *s, uint32_t count, uint16_t rate, bool *changed)
{
    hal_ap_servo p;
    memset(&p, 0, sizeof p);
    p.frame_count = count;
    p.frame_rate_hz = rate;
    return hal_ap_session_take(s, &p, changed);
}

/* Frame counts as ArduPilot sends them: from 0, +1 per step, the same again after ~1.1 s of
   silence, back to 0 when it restarts; a rate change is seen and counted. */
static void test_session(void)
{
    hal_ap_session s;
    bool ch;
    hal_ap_session_init(&s);
    QS_CHECK_INT(take(&s, 5, 1200, &ch), HAL_AP_FRAME_NEW); /* any first count */
    QS_CHECK(!ch);
    QS_CHECK_INT(take(&s, 6, 1200, &ch), HAL_AP_FRAME_NEW);
    QS_CHECK_INT(take(&s, 6, 1200, &ch), HAL_AP_FRAME_REPEAT);
    QS_CHECK_INT(take(&s, 6, 1200, &ch), HAL_AP_FRAME_REPEAT);
    QS_CHECK_INT(take(&s, 10, 1200, &ch), HAL_AP_FRAME_GAP); /* 7, 8, 9 lost */
    QS_CHECK_INT(take(&s, 11, 400, &ch), HAL_AP_FRAME_NEW);
    QS_CHECK(ch);
    QS_CHECK_INT(take(&s, 12, 400, &ch), HAL_AP_FRAME_NEW);
    QS_CHECK(!ch);
    QS_CHECK_INT(take(&s, 0, 1200, &ch), HAL_AP_FRAME_RESTART);
    QS_CHECK(!ch); /* a restart takes its own rate */
    QS_CHECK_INT(take(&s, 1, 1200, &ch), HAL_AP_FRAME_NEW);
    QS_CHECK(s.frames == 9 && s.repeats == 2 && s.gaps == 1 && s.frames_missed == 3);
    QS_CHECK(s.restarts == 1 && s.rate_changes == 1);
    /* The count's full range: UINT32_MAX follows UINT32_MAX - 1 without a gap. */
    QS_CHECK_INT(take(&s, UINT32_MAX - 1, 1200, &ch), HAL_AP_FRAME_GAP);
    QS_CHECK_INT(take(&s, UINT32_MAX, 1200, &ch), HAL_AP_FRAME_NEW);
}

int main(void)
{
    test_session();
    test_servo();
    test_frames();
    test_json();
    return qs_test_finish("test_bridge_ardupilot");
}
