/*
 * The PX4 MAVLink 2 codec (hal/bridge_px4.h), against what this test writes down by hand:
 *   - the CRC against published check vectors: CRC-16/MCRF4XX of "123456789" is 0x6F91
 *     (the reveng CRC catalogue's check value), and a MAVLink 1 HEARTBEAT frame printed
 *     in full, CRC included, at https://brucebotstudio.com/single-post/2015/10/17/mavlink
 *     (FE 09 4E 01 01 00 | 00 00 00 00 02 03 51 04 03 | 1C 7F, CRC_EXTRA 50);
 *   - a HEARTBEAT and a HIL_ACTUATOR_CONTROLS frame laid out byte by byte from
 *     common.xml / minimal.xml (mavlink/mavlink de1e078a3a) at offsets written here, their
 *     CRCs computed outside this project (a Python x25 of its own over the same bytes);
 *   - every other message's field offsets read back from the packed payload;
 *   - the parser on every kind of bad input, fed whole, byte by byte and in random splits;
 *   - each frame conversion axis by axis (hil-protocols.md: accel (fx, -fy, -fz), gyro
 *     (p, -q, -r), mag (x, -y, -z) 1e4 gauss/T, velocity (vx, -vy, -vz), quaternion
 *     (qw, qx, -qy, -qz)).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "hal/bridge_px4.h"
#include "qs_test.h"

#define PI_4 0.78539816339744830962

/* The test's own little-endian readers and writers: not the codec's. */
static uint64_t rd(const uint8_t *p, int n)
{
    uint64_t v = 0;
    for (int k = n - 1; k >= 0; k--)
        v = v << 8 | p[k];
    return v;
}

static float rdf(const uint8_t *p)
{
    const uint32_t v = (uint32_t)rd(p, 4);
    float f;
    memcpy(&f, &v, sizeof f);
    return f;
}

static void wrf(uint8_t *p, float f)
{
    uint32_t v;
    memcpy(&v, &f, sizeof v);
    for (int k = 0; k < 4; k++)
        p[k] = (uint8_t)(v >> (8 * k));
}

/* A small LCG of the test's own (Knuth's MMIX constants), top bits out. */
static uint64_t lcg_state;

static uint32_t lcg(void)
{
    lcg_state = lcg_state * 6364136223846793005u + 1442695040888963407u;
    return (uint32_t)(lcg_state >> 33);
}

/* Feed all of buf in one call sequence, collecting up to max frames. */
static int feed(hal_px4_parser *p, const uint8_t *buf, size_t len, hal_px4_frame *frames,
                int max)
{
    int n = 0;
    hal_px4_frame f;
    while (hal_px4_parser_next(p, &buf, &len, &f))
        if (n < max)
            frames[n++] = f;
    QS_CHECK_INT(len, 0);
    return n;
}

static void test_crc(void)
{
    QS_CHECK_INT(hal_px4_crc_init(), 0xFFFF);
    const uint8_t check[] = "123456789";
    QS_CHECK_INT(hal_px4_crc_accumulate_buf(hal_px4_crc_init(), check, 9), 0x6F91);
    uint16_t crc = hal_px4_crc_init();
    for (int i = 0; i < 9; i++)
        crc = hal_px4_crc_accumulate(crc, check[i]);
    QS_CHECK_INT(crc, 0x6F91);
    QS_CHECK_INT(hal_px4_crc_accumulate_buf(0x1234, check, 0), 0x1234);
    /* The published MAVLink 1 HEARTBEAT: CRC over bytes 1..14, then CRC_EXTRA 50. */
    const uint8_t v1[17] = { 0xFE, 0x09, 0x4E, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00,
                             0x00, 0x02, 0x03, 0x51, 0x04, 0x03, 0x1C, 0x7F };
    crc = hal_px4_crc_accumulate_buf(hal_px4_crc_init(), &v1[1], 14);
    QS_CHECK_INT(hal_px4_crc_accumulate(crc, 50), 0x7F1C);
    /* The parser counts it as MAVLink 1 and skips it whole. */
    hal_px4_parser p;
    hal_px4_parser_init(&p);
    hal_px4_frame f[1];
    QS_CHECK_INT(feed(&p, v1, sizeof v1, f, 1), 0);
    QS_CHECK_INT(p.v1_frames, 1);
    QS_CHECK_INT(p.skipped_bytes, 0);
    QS_CHECK_INT(p.have, 0);
}

static void test_msg_info(void)
{
    /* common.xml / minimal.xml: id, full length with extensions, CRC_EXTRA. */
    static const int want[5][3] = {
        { 0, 9, 50 }, { 93, 81, 47 }, { 107, 65, 108 }, { 113, 39, 124 }, { 115, 64, 4 },
    };
    for (int i = 0; i < 5; i++) {
        uint8_t len = 0, extra = 0;
        QS_CHECK(hal_px4_msg_info((uint32_t)want[i][0], &len, &extra));
        QS_CHECK_INT(len, want[i][1]);
        QS_CHECK_INT(extra, want[i][2]);
    }
    QS_CHECK(!hal_px4_msg_info(30, NULL, NULL));
    QS_CHECK(!hal_px4_msg_info(0x10000, NULL, NULL));
    QS_CHECK(hal_px4_msg_info(0, NULL, NULL));
}

/* HEARTBEAT: custom_mode 0x12345678, quadrotor (2), PX4 (12), 0x81, ACTIVE (4), 3. */
static const uint8_t HB[21] = {
    0xFD, 9, 0, 0, 7, 1, 1, 0, 0, 0,          /* STX len flags seq 7 sys 1 comp 1 id 0 */
    0x78, 0x56, 0x34, 0x12, 2, 12, 0x81, 4, 3, /* custom_mode LE, type, ..., version */
    0x59, 0xBC,                               /* CRC 0xBC59, low byte first */
};

static void test_heartbeat_by_hand(void)
{
    hal_px4_parser p;
    hal_px4_parser_init(&p);
    hal_px4_frame f[2];
    QS_CHECK_INT(feed(&p, HB, sizeof HB, f, 2), 1);
    QS_CHECK_INT(p.frames_ok, 1);
    QS_CHECK_INT(f[0].msgid, 0);
    QS_CHECK_INT(f[0].seq, 7);
    QS_CHECK_INT(f[0].sysid, 1);
    QS_CHECK_INT(f[0].compid, 1);
    QS_CHECK_INT(f[0].wire_len, 9);
    QS_CHECK_INT(f[0].len, 9);
    hal_px4_heartbeat h;
    QS_CHECK_INT(hal_px4_heartbeat_unpack(&f[0], &h), QS_OK);
    QS_CHECK(h.custom_mode == 0x12345678u);
    QS_CHECK_INT(h.type, 2);
    QS_CHECK_INT(h.autopilot, 12);
    QS_CHECK_INT(h.base_mode, 0x81);
    QS_CHECK_INT(h.system_status, 4);
    QS_CHECK_INT(h.mavlink_version, 3);
    /* And the encoder writes the same bytes. */
    uint8_t out[HAL_PX4_FRAME_MAX];
    QS_CHECK_INT(hal_px4_encode_heartbeat(7, 1, 1, &h, out), 21);
    QS_CHECK(memcmp(out, HB, 21) == 0);
    /* Unpacking as another message: refused. */
    hal_px4_hil_sensor s;
    QS_CHECK_INT(hal_px4_hil_sensor_unpack(&f[0], &s), QS_ERR_ARG);
    /* All zero: one zero byte is kept. */
    memset(&h, 0, sizeof h);
    QS_CHECK_INT(hal_px4_encode_heartbeat(0, 0, 0, &h, out), 13);
    QS_CHECK_INT(out[1], 1);
    QS_CHECK_INT(out[10], 0);
    QS_CHECK_INT(feed(&p, out, 13, f, 2), 1);
    QS_CHECK_INT(f[0].wire_len, 1);
    QS_CHECK_INT(hal_px4_heartbeat_unpack(&f[0], &h), QS_OK);
    QS_CHECK(h.custom_mode == 0 && h.type == 0 && h.mavlink_version == 0);
}

/*
 * HIL_ACTUATOR_CONTROLS by hand: seq 200, sys 1, comp 1, id 93 = 0x5D; time_usec 4000 =
 * 0xFA0 at 0; flags 1 (lockstep) at 8; controls 0.5 0.25 0.75 1.0 at 16 20 24 28 (IEEE
 * 0x3F000000 0x3E800000 0x3F400000 0x3F800000), 0 after; mode 0x81 at 80. CRC 0x96A1.
 */
static void actuator_frame(uint8_t b[93])
{
    memset(b, 0, 93);
    b[0] = 0xFD;
    b[1] = 81;
    b[4] = 200;
    b[5] = 1;
    b[6] = 1;
    b[7] = 0x5D;
    uint8_t *pl = &b[10];
    pl[0] = 0xA0;
    pl[1] = 0x0F;
    pl[8] = 1;
    pl[19] = 0x3F;
    pl[22] = 0x80;
    pl[23] = 0x3E;
    pl[26] = 0x40;
    pl[27] = 0x3F;
    pl[30] = 0x80;
    pl[31] = 0x3F;
    pl[80] = 0x81;
    b[91] = 0xA1;
    b[92] = 0x96;
}

static void test_actuator_by_hand(void)
{
    uint8_t b[93];
    actuator_frame(b);
    hal_px4_parser p;
    hal_px4_parser_init(&p);
    hal_px4_frame f[2];
    QS_CHECK_INT(feed(&p, b, sizeof b, f, 2), 1);
    QS_CHECK_INT(f[0].msgid, 93);
    QS_CHECK_INT(f[0].seq, 200);
    hal_px4_hil_actuator_controls a;
    QS_CHECK_INT(hal_px4_hil_actuator_controls_unpack(&f[0], &a), QS_OK);
    QS_CHECK(a.time_usec == 4000);
    QS_CHECK(a.flags == 1);
    QS_CHECK_INT(a.mode, 0x81);
    const float want[4] = { 0.5f, 0.25f, 0.75f, 1.0f };
    for (int i = 0; i < 16; i++)
        QS_CHECK(a.controls[i] == (i < 4 ? want[i] : 0.0f));
    uint8_t out[HAL_PX4_FRAME_MAX];
    QS_CHECK_INT(hal_px4_encode_hil_actuator_controls(200, 1, 1, &a, out), 93);
    QS_CHECK(memcmp(out, b, 93) == 0);

    /* Trimming: mode and flags 0 as well: the payload ends with controls[3]'s 0x3F, byte
       31, so 32 bytes go (frame 44); the parser gives the other 49 back as zeros. */
    a.mode = 0;
    a.flags = 0;
    const size_t n = hal_px4_encode_hil_actuator_controls(9, 1, 1, &a, out);
    QS_CHECK_INT(n, 44);
    QS_CHECK_INT(out[1], 32);
    QS_CHECK_INT(feed(&p, out, n, f, 2), 1);
    QS_CHECK_INT(f[0].wire_len, 32);
    QS_CHECK_INT(f[0].len, 81);
    int nonzero = 0;
    for (int i = 32; i < HAL_PX4_PAYLOAD_MAX; i++)
        nonzero += f[0].payload[i] != 0;
    QS_CHECK_INT(nonzero, 0);
    hal_px4_hil_actuator_controls back;
    memset(&back, 0xAA, sizeof back);
    QS_CHECK_INT(hal_px4_hil_actuator_controls_unpack(&f[0], &back), QS_OK);
    QS_CHECK(back.time_usec == 4000 && back.flags == 0 && back.mode == 0);
    for (int i = 0; i < 16; i++)
        QS_CHECK(back.controls[i] == (i < 4 ? want[i] : 0.0f));
    /* A NaN is not sent. */
    a.controls[7] = NAN;
    QS_CHECK_INT(hal_px4_encode_hil_actuator_controls(9, 1, 1, &a, out), 0);
}

/* Distinct values in every field of every message. */
static hal_px4_hil_sensor mk_sensor(void)
{
    const hal_px4_hil_sensor m = {
        .time_usec = 0x0102030405060708u,
        .accel_m_s2 = { 1.5f, 2.5f, 3.5f }, .gyro_rad_s = { -0.125f, -0.25f, -0.375f },
        .mag_gauss = { 0.1875f, 0.25f, 0.3125f }, .abs_pressure_hpa = 1013.25f,
        .diff_pressure_hpa = 2.5f, .pressure_alt_m = 488.75f, .temperature_degc = 21.5f,
        .fields_updated = 0x1BFFu, .id = 2,
    };
    return m;
}

static hal_px4_hil_gps mk_gps(void)
{
    const hal_px4_hil_gps m = {
        .time_usec = 0x1112131415161718u, .lat_e7 = 473977420, .lon_e7 = -85455940,
        .alt_mm = -488000, .eph = 120, .epv = 180, .vel_cm_s = 501,
        .vel_ned_cm_s = { 300, -400, -25 }, .cog_cdeg = 30687, .fix_type = 3,
        .satellites_visible = 14, .id = 1, .yaw_cdeg = 36000,
    };
    return m;
}

static hal_px4_hil_state_quaternion mk_state(void)
{
    const hal_px4_hil_state_quaternion m = {
        .time_usec = 0x2122232425262728u, .quat = { 0.5f, -0.5f, 0.25f, -0.75f },
        .rate_rad_s = { 0.125f, -0.375f, 2.0f }, .lat_e7 = -353632621, .lon_e7 = 1491652374,
        .alt_mm = 584070, .vel_ned_cm_s = { -1234, 567, -89 }, .ind_airspeed_cm_s = 1300,
        .true_airspeed_cm_s = 1350, .accel_mg = { -12, 34, -1001 },
    };
    return m;
}

static hal_px4_hil_actuator_controls mk_actuator(void)
{
    hal_px4_hil_actuator_controls m = { .time_usec = 0x3132333435363738u, .flags = 0x0102u,
                                        .mode = 0x81 };
    for (int i = 0; i < 16; i++)
        m.controls[i] = -1.0f + 0.125f * (float)i;
    return m;
}

static hal_px4_heartbeat mk_heartbeat(void)
{
    const hal_px4_heartbeat h = { 0x00030000u, 2, 12, 0x81, 4, 3 };
    return h;
}

/* The packed payloads at the offsets common.xml's size ordering gives (header comment). */
static void test_layouts(void)
{
    uint8_t b[HAL_PX4_PAYLOAD_MAX];
    const hal_px4_hil_sensor s = mk_sensor();
    QS_CHECK_INT(hal_px4_hil_sensor_pack(&s, b), 65);
    QS_CHECK(rd(&b[0], 8) == s.time_usec);
    for (int i = 0; i < 3; i++) {
        QS_CHECK(rdf(&b[8 + 4 * i]) == s.accel_m_s2[i]);
        QS_CHECK(rdf(&b[20 + 4 * i]) == s.gyro_rad_s[i]);
        QS_CHECK(rdf(&b[32 + 4 * i]) == s.mag_gauss[i]);
    }
    QS_CHECK(rdf(&b[44]) == 1013.25f && rdf(&b[48]) == 2.5f);
    QS_CHECK(rdf(&b[52]) == 488.75f && rdf(&b[56]) == 21.5f);
    QS_CHECK(rd(&b[60], 4) == 0x1BFF && b[64] == 2);

    const hal_px4_hil_gps g = mk_gps();
    QS_CHECK_INT(hal_px4_hil_gps_pack(&g, b), 39);
    QS_CHECK(rd(&b[0], 8) == g.time_usec);
    QS_CHECK_INT((int32_t)rd(&b[8], 4), 473977420);
    QS_CHECK_INT((int32_t)rd(&b[12], 4), -85455940);
    QS_CHECK_INT((int32_t)rd(&b[16], 4), -488000);
    QS_CHECK_INT(rd(&b[20], 2), 120);
    QS_CHECK_INT(rd(&b[22], 2), 180);
    QS_CHECK_INT(rd(&b[24], 2), 501);
    QS_CHECK_INT((int16_t)rd(&b[26], 2), 300);
    QS_CHECK_INT((int16_t)rd(&b[28], 2), -400);
    QS_CHECK_INT((int16_t)rd(&b[30], 2), -25);
    QS_CHECK_INT(rd(&b[32], 2), 30687);
    QS_CHECK(b[34] == 3 && b[35] == 14 && b[36] == 1);
    QS_CHECK_INT(rd(&b[37], 2), 36000);

    const hal_px4_hil_state_quaternion q = mk_state();
    QS_CHECK_INT(hal_px4_hil_state_quaternion_pack(&q, b), 64);
    QS_CHECK(rd(&b[0], 8) == q.time_usec);
    for (int i = 0; i < 4; i++)
        QS_CHECK(rdf(&b[8 + 4 * i]) == q.quat[i]);
    QS_CHECK(rdf(&b[24]) == 0.125f && rdf(&b[28]) == -0.375f && rdf(&b[32]) == 2.0f);
    QS_CHECK_INT((int32_t)rd(&b[36], 4), -353632621);
    QS_CHECK_INT((int32_t)rd(&b[40], 4), 1491652374);
    QS_CHECK_INT((int32_t)rd(&b[44], 4), 584070);
    QS_CHECK_INT((int16_t)rd(&b[48], 2), -1234);
    QS_CHECK_INT((int16_t)rd(&b[50], 2), 567);
    QS_CHECK_INT((int16_t)rd(&b[52], 2), -89);
    QS_CHECK_INT(rd(&b[54], 2), 1300);
    QS_CHECK_INT(rd(&b[56], 2), 1350);
    QS_CHECK_INT((int16_t)rd(&b[58], 2), -12);
    QS_CHECK_INT((int16_t)rd(&b[60], 2), 34);
    QS_CHECK_INT((int16_t)rd(&b[62], 2), -1001);

    const hal_px4_heartbeat h = mk_heartbeat();
    QS_CHECK_INT(hal_px4_heartbeat_pack(&h, b), 9);
    QS_CHECK(rd(&b[0], 4) == 0x00030000u && b[4] == 2 && b[5] == 12 && b[6] == 0x81);
    QS_CHECK(b[7] == 4 && b[8] == 3);

    const hal_px4_hil_actuator_controls a = mk_actuator();
    QS_CHECK_INT(hal_px4_hil_actuator_controls_pack(&a, b), 81);
    QS_CHECK(rd(&b[0], 8) == a.time_usec && rd(&b[8], 8) == 0x0102u);
    for (int i = 0; i < 16; i++)
        QS_CHECK(rdf(&b[16 + 4 * i]) == a.controls[i]);
    QS_CHECK_INT(b[80], 0x81);
}

/* The five messages encoded one after the other into s; returns the stream's length. */
static size_t five_frames(uint8_t *s, size_t lens[5])
{
    const hal_px4_heartbeat h = mk_heartbeat();
    const hal_px4_hil_sensor se = mk_sensor();
    const hal_px4_hil_gps g = mk_gps();
    const hal_px4_hil_state_quaternion q = mk_state();
    const hal_px4_hil_actuator_controls a = mk_actuator();
    size_t n = 0;
    n += lens[0] = hal_px4_encode_heartbeat(1, 1, 2, &h, s + n);
    n += lens[1] = hal_px4_encode_hil_sensor(2, 1, 3, &se, s + n);
    n += lens[2] = hal_px4_encode_hil_gps(3, 1, 4, &g, s + n);
    n += lens[3] = hal_px4_encode_hil_state_quaternion(4, 1, 5, &q, s + n);
    n += lens[4] = hal_px4_encode_hil_actuator_controls(5, 1, 6, &a, s + n);
    return n;
}

/* The five frames came back, each field as sent. */
static void check_five(const hal_px4_frame *f, int n)
{
    QS_CHECK_INT(n, 5);
    if (n != 5)
        return;
    static const uint32_t ids[5] = { 0, 107, 113, 115, 93 };
    for (int i = 0; i < 5; i++) {
        QS_CHECK_INT(f[i].msgid, ids[i]);
        QS_CHECK_INT(f[i].seq, i + 1);
        QS_CHECK_INT(f[i].sysid, 1);
        QS_CHECK_INT(f[i].compid, i + 2);
    }
    hal_px4_heartbeat h;
    const hal_px4_heartbeat h0 = mk_heartbeat();
    QS_CHECK_INT(hal_px4_heartbeat_unpack(&f[0], &h), QS_OK);
    QS_CHECK(h.custom_mode == h0.custom_mode && h.type == h0.type &&
             h.autopilot == h0.autopilot && h.base_mode == h0.base_mode &&
             h.system_status == h0.system_status && h.mavlink_version == h0.mavlink_version);

    hal_px4_hil_sensor s;
    const hal_px4_hil_sensor s0 = mk_sensor();
    QS_CHECK_INT(hal_px4_hil_sensor_unpack(&f[1], &s), QS_OK);
    QS_CHECK(s.time_usec == s0.time_usec && s.fields_updated == s0.fields_updated &&
             s.id == s0.id);
    for (int i = 0; i < 3; i++)
        QS_CHECK(s.accel_m_s2[i] == s0.accel_m_s2[i] && s.gyro_rad_s[i] == s0.gyro_rad_s[i] &&
                 s.mag_gauss[i] == s0.mag_gauss[i]);
    QS_CHECK(s.abs_pressure_hpa == s0.abs_pressure_hpa &&
             s.diff_pressure_hpa == s0.diff_pressure_hpa &&
             s.pressure_alt_m == s0.pressure_alt_m && s.temperature_degc == s0.temperature_degc);

    hal_px4_hil_gps g;
    const hal_px4_hil_gps g0 = mk_gps();
    QS_CHECK_INT(hal_px4_hil_gps_unpack(&f[2], &g), QS_OK);
    QS_CHECK(g.time_usec == g0.time_usec && g.lat_e7 == g0.lat_e7 && g.lon_e7 == g0.lon_e7 &&
             g.alt_mm == g0.alt_mm && g.eph == g0.eph && g.epv == g0.epv &&
             g.vel_cm_s == g0.vel_cm_s && g.cog_cdeg == g0.cog_cdeg &&
             g.fix_type == g0.fix_type && g.satellites_visible == g0.satellites_visible &&
             g.id == g0.id && g.yaw_cdeg == g0.yaw_cdeg);
    for (int i = 0; i < 3; i++)
        QS_CHECK_INT(g.vel_ned_cm_s[i], g0.vel_ned_cm_s[i]);

    hal_px4_hil_state_quaternion q;
    const hal_px4_hil_state_quaternion q0 = mk_state();
    QS_CHECK_INT(hal_px4_hil_state_quaternion_unpack(&f[3], &q), QS_OK);
    QS_CHECK(q.time_usec == q0.time_usec && q.lat_e7 == q0.lat_e7 && q.lon_e7 == q0.lon_e7 &&
             q.alt_mm == q0.alt_mm && q.ind_airspeed_cm_s == q0.ind_airspeed_cm_s &&
             q.true_airspeed_cm_s == q0.true_airspeed_cm_s);
    for (int i = 0; i < 4; i++)
        QS_CHECK(q.quat[i] == q0.quat[i]);
    for (int i = 0; i < 3; i++) {
        QS_CHECK(q.rate_rad_s[i] == q0.rate_rad_s[i]);
        QS_CHECK_INT(q.vel_ned_cm_s[i], q0.vel_ned_cm_s[i]);
        QS_CHECK_INT(q.accel_mg[i], q0.accel_mg[i]);
    }

    hal_px4_hil_actuator_controls a;
    const hal_px4_hil_actuator_controls a0 = mk_actuator();
    QS_CHECK_INT(hal_px4_hil_actuator_controls_unpack(&f[4], &a), QS_OK);
    QS_CHECK(a.time_usec == a0.time_usec && a.flags == a0.flags && a.mode == a0.mode);
    for (int i = 0; i < 16; i++)
        QS_CHECK(a.controls[i] == a0.controls[i]);
}

static void test_round_trip(void)
{
    uint8_t s[5 * HAL_PX4_FRAME_MAX];
    size_t lens[5];
    const size_t n = five_frames(s, lens);
    /* Full lengths but where the last bytes are zero: HIL_SENSOR's id 2 and HIL_GPS's yaw
       36000 = 0x8CA0 end them, HIL_STATE_QUATERNION's zacc -1001 = 0xFC17 too. */
    QS_CHECK_INT(lens[0], 12 + 9);
    QS_CHECK_INT(lens[1], 12 + 65);
    QS_CHECK_INT(lens[2], 12 + 39);
    QS_CHECK_INT(lens[3], 12 + 64);
    QS_CHECK_INT(lens[4], 12 + 81);
    hal_px4_frame f[6];

    hal_px4_parser p;
    hal_px4_parser_init(&p);
    check_five(f, feed(&p, s, n, f, 6));
    QS_CHECK_INT(p.frames_ok, 5);

    /* One byte at a time. */
    hal_px4_parser_init(&p);
    int got = 0;
    for (size_t i = 0; i < n; i++)
        got += feed(&p, &s[i], 1, f + got, 6 - got);
    check_five(f, got);

    /* Random splits, many times over. */
    lcg_state = 12345;
    for (int rep = 0; rep < 200; rep++) {
        hal_px4_parser_init(&p);
        got = 0;
        for (size_t i = 0; i < n;) {
            size_t k = 1 + lcg() % 97;
            if (k > n - i)
                k = n - i;
            got += feed(&p, &s[i], k, f + got, 6 - got);
            i += k;
        }
        if (rep % 50 == 0)
            check_five(f, got);
        else
            QS_CHECK_INT(got, 5);
        QS_CHECK(p.frames_ok == 5 && p.skipped_bytes == 0 && p.bad_crc == 0);
    }

    /* Messages a NaN would go into: nothing is sent. */
    uint8_t out[HAL_PX4_FRAME_MAX];
    hal_px4_hil_sensor se = mk_sensor();
    se.temperature_degc = NAN;
    QS_CHECK_INT(hal_px4_encode_hil_sensor(0, 1, 1, &se, out), 0);
    hal_px4_hil_state_quaternion q = mk_state();
    q.quat[2] = INFINITY;
    QS_CHECK_INT(hal_px4_encode_hil_state_quaternion(0, 1, 1, &q, out), 0);
}

static void test_frame_encode_args(void)
{
    uint8_t out[HAL_PX4_FRAME_MAX], pl[82];
    memset(pl, 1, sizeof pl);
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 30, pl, 28, out), 0);   /* unknown id */
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 0, pl, 10, out), 0);    /* above 9 */
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 93, pl, 82, out), 0);   /* above 81 */
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 93, NULL, 5, out), 0);
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 93, pl, 81, NULL), 0);
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 93, NULL, 0, out), 13); /* one zero byte */
    /* A short payload is the same as zeros after it. */
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 93, pl, 5, out), 17);
    QS_CHECK_INT(out[1], 5);
    /* msgid 3 bytes little-endian. */
    QS_CHECK_INT(hal_px4_frame_encode(0, 1, 1, 115, pl, 64, out), 76);
    QS_CHECK(out[7] == 115 && out[8] == 0 && out[9] == 0);
}

/* A frame of any id, len and flags with the right CRC for extra (the codec's CRC, checked
   against the vectors above), signature bytes sig_n. */
static size_t raw_frame(uint8_t *b, uint32_t msgid, uint8_t len, uint8_t flags, uint8_t extra,
                        int sig_n)
{
    b[0] = 0xFD;
    b[1] = len;
    b[2] = flags;
    b[3] = 0;
    b[4] = 42;
    b[5] = 1;
    b[6] = 1;
    b[7] = (uint8_t)msgid;
    b[8] = (uint8_t)(msgid >> 8);
    b[9] = (uint8_t)(msgid >> 16);
    for (int i = 0; i < len; i++)
        b[10 + i] = (uint8_t)(0x11 + i);
    const uint16_t crc =
        hal_px4_crc_accumulate(hal_px4_crc_accumulate_buf(0xFFFF, &b[1], 9u + len), extra);
    b[10 + len] = (uint8_t)crc;
    b[11 + len] = (uint8_t)(crc >> 8);
    for (int i = 0; i < sig_n; i++)
        b[12 + len + i] = (uint8_t)(0xA0 + i);
    return (size_t)12 + len + (size_t)sig_n;
}

static void test_parser_errors(void)
{
    uint8_t s[1024];
    hal_px4_frame f[4];
    hal_px4_parser p;

    /* A bad CRC (one payload byte flipped), then a good frame: counted, the next found. */
    hal_px4_parser_init(&p);
    memcpy(s, HB, 21);
    s[12] ^= 0x01;
    memcpy(s + 21, HB, 21);
    QS_CHECK_INT(feed(&p, s, 42, f, 4), 1);
    QS_CHECK_INT(p.bad_crc, 1);
    QS_CHECK_INT(p.frames_ok, 1);
    QS_CHECK_INT(p.skipped_bytes, 20); /* the failed frame after its 0xFD */
    QS_CHECK(f[0].msgid == 0 && f[0].seq == 7);

    /* Resynchronisation inside a failed frame: a stray 0xFD whose "frame" reaches into the
       good one fails its CRC; hunting restarts after it and finds the good frame. */
    hal_px4_parser_init(&p);
    const uint8_t stray[10] = { 0xFD, 3, 0, 0, 0, 1, 1, 0, 0, 0 };
    memcpy(s, stray, 10);
    memcpy(s + 10, HB, 21);
    QS_CHECK_INT(feed(&p, s, 31, f, 4), 1);
    QS_CHECK_INT(p.bad_crc, 1);
    QS_CHECK_INT(p.skipped_bytes, 9);
    QS_CHECK_INT(f[0].seq, 7);

    /* An unknown id (30, ATTITUDE, 28 bytes): skipped by its length, the next found. */
    hal_px4_parser_init(&p);
    size_t n = raw_frame(s, 30, 28, 0, 39, 0);
    memcpy(s + n, HB, 21);
    QS_CHECK_INT(feed(&p, s, n + 21, f, 4), 1);
    QS_CHECK_INT(p.unknown_id, 1);
    QS_CHECK_INT(p.skipped_bytes, 0);
    QS_CHECK_INT(f[0].msgid, 0);
    /* A 24-bit id above the five. */
    n = raw_frame(s, 0x0A0B0C, 3, 0, 0, 0);
    QS_CHECK_INT(feed(&p, s, n, f, 4), 0);
    QS_CHECK_INT(p.unknown_id, 2);

    /* A HEARTBEAT of 10 bytes with a good CRC: longer than the message, counted. */
    hal_px4_parser_init(&p);
    n = raw_frame(s, 0, 10, 0, 50, 0);
    memcpy(s + n, HB, 21);
    QS_CHECK_INT(feed(&p, s, n + 21, f, 4), 1);
    QS_CHECK_INT(p.wrong_length, 1);
    QS_CHECK_INT(p.bad_crc, 0);
    QS_CHECK_INT(p.skipped_bytes, 0);
    /* HIL_SENSOR at exactly 65 (with its extension) is fine, 66 is not. */
    n = raw_frame(s, 107, 65, 0, 108, 0);
    QS_CHECK_INT(feed(&p, s, n, f, 4), 1);
    QS_CHECK_INT(f[0].wire_len, 65);
    n = raw_frame(s, 107, 66, 0, 108, 0);
    QS_CHECK_INT(feed(&p, s, n, f, 4), 0);
    QS_CHECK_INT(p.wrong_length, 2);

    /* Garbage (no start byte in it) between frames: skipped and counted byte for byte. */
    hal_px4_parser_init(&p);
    n = 0;
    memcpy(s + n, HB, 21);
    n += 21;
    lcg_state = 99;
    size_t garbage = 0;
    for (int i = 0; i < 300; i++) {
        uint8_t g = (uint8_t)lcg();
        if (g == 0xFD || g == 0xFE)
            continue;
        s[n++] = g;
        garbage++;
    }
    memcpy(s + n, HB, 21);
    n += 21;
    QS_CHECK_INT(feed(&p, s, n, f, 4), 2);
    QS_CHECK_INT(p.skipped_bytes, garbage);

    /* A frame cut short at the end: nothing reported, the rest completes it. */
    hal_px4_parser_init(&p);
    QS_CHECK_INT(feed(&p, HB, 20, f, 4), 0);
    QS_CHECK(p.frames_ok == 0 && p.bad_crc == 0 && p.skipped_bytes == 0);
    QS_CHECK_INT(p.have, 20);
    QS_CHECK_INT(feed(&p, &HB[20], 1, f, 4), 1);
    QS_CHECK_INT(f[0].seq, 7);
    QS_CHECK_INT(feed(&p, HB, 3, f, 4), 0); /* even inside the header */
    QS_CHECK_INT(p.have, 3);

    /* Signed (incompat 0x01): CRC checked, the 13 signature bytes skipped, accepted and
       counted. */
    hal_px4_parser_init(&p);
    n = raw_frame(s, 0, 9, HAL_PX4_INCOMPAT_SIGNED, 50, 13);
    QS_CHECK_INT(n, 34);
    memcpy(s + n, HB, 21);
    QS_CHECK_INT(feed(&p, s, n + 21, f, 4), 2);
    QS_CHECK_INT(p.signed_frames, 1);
    QS_CHECK_INT(p.frames_ok, 2);
    QS_CHECK_INT(p.skipped_bytes, 0);
    QS_CHECK_INT(f[0].incompat_flags, 1);
    QS_CHECK_INT(f[0].payload[0], 0x11);
    QS_CHECK_INT(f[1].incompat_flags, 0);

    /* An incompat flag it does not know (0x02): dropped, hunting from the next byte. */
    hal_px4_parser_init(&p);
    n = raw_frame(s, 0, 9, 0x02, 50, 0);
    memcpy(s + n, HB, 21);
    QS_CHECK_INT(feed(&p, s, n + 21, f, 4), 1);
    QS_CHECK_INT(p.bad_flags, 1);
    QS_CHECK_INT(p.skipped_bytes, n - 1);

    /* Bad arguments: nothing consumed. */
    const uint8_t *d = HB;
    size_t left = 21;
    QS_CHECK(!hal_px4_parser_next(NULL, &d, &left, f));
    QS_CHECK(!hal_px4_parser_next(&p, &d, &left, NULL));
    QS_CHECK(!hal_px4_parser_next(&p, NULL, &left, f));
    QS_CHECK(!hal_px4_parser_next(&p, &d, NULL, f));
    QS_CHECK(d == HB && left == 21);
    d = NULL;
    left = 0;
    QS_CHECK(!hal_px4_parser_next(&p, &d, &left, f));
}

/* Feed s in random chunks of 1..300 bytes; true when every call consumed its chunk, the
   buffer stayed bounded and every frame returned was whole. */
static bool feed_random(hal_px4_parser *p, const uint8_t *s, size_t n)
{
    hal_px4_frame f;
    bool ok = true;
    for (size_t i = 0; i < n;) {
        size_t k = 1 + lcg() % 300;
        if (k > n - i)
            k = n - i;
        const uint8_t *d = &s[i];
        size_t left = k;
        while (hal_px4_parser_next(p, &d, &left, &f)) {
            uint8_t full = 0;
            ok = ok && hal_px4_msg_info(f.msgid, &full, NULL) && f.len == full &&
                 f.wire_len <= full;
        }
        ok = ok && left == 0 && p->have <= HAL_PX4_FRAME_MAX;
        i += k;
    }
    return ok;
}

/*
 * Random bytes with good frames in them, every other one with a payload byte flipped:
 * first with no start byte in the noise (every frame accounted for exactly), then with
 * start bytes 1 in 32 (headers of every kind come up; a false MAVLink 1 or unknown-id
 * header hides what its length covers, so only "no crash, bounded" is asserted).
 */
static void test_parser_fuzz(void)
{
    static uint8_t s[1 << 16];
    for (int pass = 0; pass < 2; pass++) {
        lcg_state = 2024u + (uint64_t)pass;
        for (size_t i = 0; i < sizeof s; i++) {
            const uint32_t r = lcg();
            s[i] = (uint8_t)r;
            if (pass == 1 && (r & 0x1F00) == 0)
                s[i] = (r & 1) ? 0xFD : 0xFE;
            else if (s[i] == 0xFD || s[i] == 0xFE)
                s[i] = 0x00;
        }
        int good = 0, bad = 0;
        for (size_t at = 0; at + 100 < sizeof s; at += 997) {
            uint8_t fr[93];
            actuator_frame(fr);
            if (((good + bad) & 1) != 0) {
                fr[10 + lcg() % 81] ^= 0x40;
                bad++;
            } else {
                good++;
            }
            memcpy(&s[at], fr, sizeof fr);
        }
        const size_t noise = sizeof s - 93 * (size_t)(good + bad);
        hal_px4_parser p;
        hal_px4_parser_init(&p);
        QS_CHECK(feed_random(&p, s, sizeof s));
        if (pass == 0) {
            /* A failed frame's 92 bytes after its 0xFD hold no start byte: all skipped. */
            QS_CHECK_INT(p.frames_ok, good);
            QS_CHECK_INT(p.bad_crc, bad);
            QS_CHECK_INT(p.skipped_bytes, noise + 92 * (size_t)bad);
        } else {
            QS_CHECK(p.frames_ok > 0 && p.bad_crc > 0 && p.v1_frames > 0 && p.bad_flags > 0);
        }
    }
}

static qs_sensor_sample blank(void)
{
    qs_sensor_sample s;
    memset(&s, 0, sizeof s);
    s.baro_pa = QS_K(101325.0);
    return s;
}

static void test_sensor_from(void)
{
    hal_px4_hil_sensor m;
    /* Each axis of each body vector alone: gyro (p, -q, -r), accelerometer (fx, -fy, -fz),
       magnetometer 1e4 (mx, -my, -mz): 50 uT is 0.5 G. Forward stays, left becomes
       -right, up -down. */
    const double in[3] = { 0.5, 2.25, 5e-5 }, want[3] = { 0.5, 2.25, 0.5 };
    const double tol[3] = { 0, 0, 1e-6 }; /* the rates and forces exact */
    for (int v = 0; v < 3; v++) {
        for (int a = 0; a < 3; a++) {
            qs_sensor_sample s = blank();
            qs_scalar *const vin[3] = { s.gyro_rad_s, s.accel_m_s2, s.mag_t };
            vin[v][a] = (qs_scalar)in[v];
            QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 20, 0, 1000, 0, &m), QS_OK);
            const float *const vout[3] = { m.gyro_rad_s, m.accel_m_s2, m.mag_gauss };
            for (int b = 0; b < 3; b++)
                QS_CHECK_NEAR(vout[v][b], a == b ? (a == 0 ? want[v] : -want[v]) : 0.0, tol[v]);
        }
    }
    /* At rest, level: (0, 0, +g) up is (0, 0, -g) FRD. */
    qs_sensor_sample s = blank();
    s.accel_m_s2[2] = QS_K(9.80665);
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 20, 0, 1000, 0, &m), QS_OK);
    QS_CHECK(m.accel_m_s2[0] == 0 && m.accel_m_s2[1] == 0);
    QS_CHECK(m.accel_m_s2[2] == -9.80665f);
    /* Pressures in hPa, the rest as given. */
    s = blank();
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 21.5, 250.0, 123456789, 3, &m), QS_OK);
    QS_CHECK(m.abs_pressure_hpa == 1013.25f);
    QS_CHECK(m.diff_pressure_hpa == 2.5f);
    QS_CHECK(m.temperature_degc == 21.5f);
    QS_CHECK(m.time_usec == 123456789u);
    QS_CHECK_INT(m.id, 3);
    /* bits 0-9, 11, 12: 0x3FF + 0x800 + 0x1000. */
    QS_CHECK_INT(m.fields_updated, 0x3FF + 0x800 + 0x1000);
    QS_CHECK_NEAR(m.pressure_alt_m, 0.0, 1e-3);
    /* The ICAO table: 89874.6 Pa at 1000 m, 12044.6 Pa at 15000 m. */
    s.baro_pa = QS_K(89874.6);
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 21.5, 0, 0, 0, &m), QS_OK);
    QS_CHECK_NEAR(m.pressure_alt_m, 1000.0, 0.1);
    s.baro_pa = QS_K(12044.6);
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 21.5, 0, 0, 0, &m), QS_OK);
    QS_CHECK_NEAR(m.pressure_alt_m, 15000.0, 1.0);
    /* And the project's own ISA, inverted: */
    s.baro_pa = (qs_scalar)qs_isa_pressure_pa(488.0);
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 21.5, 0, 0, 0, &m), QS_OK);
    QS_CHECK_NEAR(m.pressure_alt_m, 488.0, 0.05);

    /* Refused, nothing written: a NaN, an infinity, a value beyond a float, no pressure. */
    hal_px4_hil_sensor keep;
    memset(&keep, 0x5A, sizeof keep);
    m = keep;
    s = blank();
    s.accel_m_s2[1] = (qs_scalar)NAN;
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 20, 0, 0, 0, &m), QS_ERR_NONFINITE);
    s = blank();
    s.mag_t[2] = (qs_scalar)INFINITY;
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 20, 0, 0, 0, &m), QS_ERR_NONFINITE);
    s = blank();
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, NAN, 0, 0, 0, &m), QS_ERR_NONFINITE);
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 20, 1e300, 0, 0, &m), QS_ERR_NONFINITE);
    s.baro_pa = 0;
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 20, 0, 0, 0, &m), QS_ERR_RANGE);
    QS_CHECK_INT(hal_px4_hil_sensor_from(NULL, 20, 0, 0, 0, &m), QS_ERR_ARG);
    QS_CHECK(memcmp(&m, &keep, sizeof m) == 0);
}

static hal_px4_hil_gps gps_of(double vx, double vy, double vz, qs_err *e)
{
    qs_sensor_sample s = blank();
    s.gps_vel_m_s[0] = (qs_scalar)vx;
    s.gps_vel_m_s[1] = (qs_scalar)vy;
    s.gps_vel_m_s[2] = (qs_scalar)vz;
    hal_px4_hil_gps g;
    memset(&g, 0, sizeof g);
    *e = hal_px4_hil_gps_from(&s, 47.3977419, 8.5455938, 488.25, 120, 150, 12, 5000, 1, &g);
    return g;
}

static void test_gps_from(void)
{
    qs_err e;
    /* 3 m/s north, 4 m/s east (y = -4: west is +y), 1 m/s up. */
    hal_px4_hil_gps g = gps_of(3, -4, 1, &e);
    QS_CHECK_INT(e, QS_OK);
    QS_CHECK_INT(g.vel_ned_cm_s[0], 300);
    QS_CHECK_INT(g.vel_ned_cm_s[1], 400);
    QS_CHECK_INT(g.vel_ned_cm_s[2], -100);
    QS_CHECK_INT(g.vel_cm_s, 500);
    QS_CHECK_INT(g.cog_cdeg, 5313); /* atan(4 / 3) = 53.1301 deg */
    QS_CHECK_INT(g.lat_e7, 473977419);
    QS_CHECK_INT(g.lon_e7, 85455938);
    QS_CHECK_INT(g.alt_mm, 488250);
    QS_CHECK(g.fix_type == 3 && g.eph == 120 && g.epv == 150 && g.satellites_visible == 12);
    QS_CHECK(g.id == 1 && g.yaw_cdeg == 0 && g.time_usec == 5000);
    /* Due west, due south, due north, due east. */
    QS_CHECK_INT(gps_of(0, 2, 0, &e).cog_cdeg, 27000);
    QS_CHECK_INT(gps_of(-1, 0, 0, &e).cog_cdeg, 18000);
    QS_CHECK_INT(gps_of(1, 0, 0, &e).cog_cdeg, 0);
    QS_CHECK_INT(gps_of(0, -1, 0, &e).cog_cdeg, 9000);
    /* Just west of north: 359.99994 deg rounds to 36000 cdeg, which is 0; 359.994 deg to
       35999. */
    QS_CHECK_INT(gps_of(100, 0.0001, 0, &e).cog_cdeg, 0);
    QS_CHECK_INT(gps_of(100, 0.01, 0, &e).cog_cdeg, 35999);
    /* Not moving (or below half a cm/s): no course. */
    g = gps_of(0, 0, -2, &e);
    QS_CHECK(g.vel_cm_s == 0 && g.cog_cdeg == UINT16_MAX && g.vel_ned_cm_s[2] == 200);
    QS_CHECK_INT(gps_of(0.004, 0.001, 0, &e).cog_cdeg, UINT16_MAX);
    /* Saturation: 400 m/s north fits vel but not vn; 700 m/s neither. */
    g = gps_of(400, 0, 0, &e);
    QS_CHECK(g.vel_ned_cm_s[0] == 32767 && g.vel_cm_s == 40000);
    g = gps_of(-700, 0, 700, &e);
    QS_CHECK(g.vel_ned_cm_s[0] == -32767 && g.vel_ned_cm_s[2] == -32767);
    QS_CHECK_INT(g.vel_cm_s, 65534);

    qs_sensor_sample s = blank();
    hal_px4_hil_gps keep;
    memset(&keep, 0x5A, sizeof keep);
    g = keep;
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, -35.3632621, -149.1652374, -20.0625, 0, 0, 0, 0, 0, &g),
                 QS_OK);
    QS_CHECK_INT(g.lat_e7, -353632621);
    QS_CHECK_INT(g.lon_e7, -1491652374);
    QS_CHECK_INT(g.alt_mm, -20063); /* -20062.5: halves away from zero */
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 0, 0, 3e6, 0, 0, 0, 0, 0, &g), QS_OK);
    QS_CHECK_INT(g.alt_mm, INT32_MAX);
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 90, -180, -3e6, 0, 0, 0, 0, 0, &g), QS_OK);
    QS_CHECK_INT(g.alt_mm, INT32_MIN);
    QS_CHECK_INT(g.lat_e7, 900000000);
    QS_CHECK_INT(g.lon_e7, -1800000000);
    g = keep;
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 90.5, 0, 0, 0, 0, 0, 0, 0, &g), QS_ERR_RANGE);
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 0, 180.5, 0, 0, 0, 0, 0, 0, &g), QS_ERR_RANGE);
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 0, NAN, 0, 0, 0, 0, 0, 0, &g), QS_ERR_NONFINITE);
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 0, 0, INFINITY, 0, 0, 0, 0, 0, &g), QS_ERR_NONFINITE);
    s.gps_vel_m_s[1] = (qs_scalar)NAN;
    QS_CHECK_INT(hal_px4_hil_gps_from(&s, 0, 0, 0, 0, 0, 0, 0, 0, &g), QS_ERR_NONFINITE);
    QS_CHECK(memcmp(&g, &keep, sizeof g) == 0);
}

static void test_state_from(void)
{
    qs_sensor_truth t;
    memset(&t, 0, sizeof t);
    t.quat[0] = 1;
    const qs_scalar zero[3] = { 0, 0, 0 };
    hal_px4_hil_state_quaternion m;
    const double c45 = cos(PI_4), s45 = sin(PI_4);
    /* 90 deg yaw left (counter-clockwise seen from above, about z up): heading 270 deg
       in NED, the quaternion (cos 45, 0, 0, -sin 45). */
    t.quat[0] = (qs_scalar)c45;
    t.quat[3] = (qs_scalar)s45;
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 0, 47, 8, 400, 77, &m), QS_OK);
    QS_CHECK_NEAR(m.quat[0], c45, 1e-7);
    QS_CHECK(m.quat[1] == 0 && m.quat[2] == 0);
    QS_CHECK_NEAR(m.quat[3], -s45, 1e-7);
    /* 90 deg roll about x forward: the same axis in both frames. */
    t.quat[3] = 0;
    t.quat[1] = (qs_scalar)s45;
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 0, 47, 8, 400, 77, &m), QS_OK);
    QS_CHECK_NEAR(m.quat[1], s45, 1e-7);
    QS_CHECK(m.quat[2] == 0 && m.quat[3] == 0);
    /* 90 deg about y left (nose down): about FRD's y, which points right, that is -90 deg,
       so the y component flips. */
    t.quat[1] = 0;
    t.quat[2] = (qs_scalar)s45;
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 0, 47, 8, 400, 77, &m), QS_OK);
    QS_CHECK_NEAR(m.quat[2], -s45, 1e-7);
    QS_CHECK(m.quat[1] == 0 && m.quat[3] == 0);
    t.quat[0] = 1;
    t.quat[2] = 0;
    /* Each body rate alone. */
    for (int a = 0; a < 3; a++) {
        memset(t.rate_rad_s, 0, sizeof t.rate_rad_s);
        t.rate_rad_s[a] = QS_K(0.75);
        QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 0, 47, 8, 400, 77, &m), QS_OK);
        for (int b = 0; b < 3; b++)
            QS_CHECK(m.rate_rad_s[b] == (a == b ? (a == 0 ? 0.75f : -0.75f) : 0.0f));
    }
    memset(t.rate_rad_s, 0, sizeof t.rate_rad_s);
    /* Each velocity axis alone, in cm/s; each acceleration axis in milli-g. */
    for (int a = 0; a < 3; a++) {
        memset(t.vel_m_s, 0, sizeof t.vel_m_s);
        t.vel_m_s[a] = QS_K(1.25);
        qs_scalar acc[3] = { 0, 0, 0 };
        acc[a] = QS_K(9.80665 / 2);
        QS_CHECK_INT(hal_px4_hil_state_from(&t, acc, 0, 47, 8, 400, 77, &m), QS_OK);
        for (int b = 0; b < 3; b++) {
            QS_CHECK_INT(m.vel_ned_cm_s[b], a == b ? (a == 0 ? 125 : -125) : 0);
            QS_CHECK_INT(m.accel_mg[b], a == b ? (a == 0 ? 500 : -500) : 0);
        }
    }
    /* Airspeed both ways, the position, the time. */
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 12.5, -35.3632621, 149.1652374, 584.07, 77, &m),
                 QS_OK);
    QS_CHECK(m.true_airspeed_cm_s == 1250 && m.ind_airspeed_cm_s == 1250);
    QS_CHECK_INT(m.lat_e7, -353632621);
    QS_CHECK_INT(m.lon_e7, 1491652374);
    QS_CHECK_INT(m.alt_mm, 584070);
    QS_CHECK(m.time_usec == 77);
    /* Refused. */
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, -1, 0, 0, 0, 0, &m), QS_ERR_RANGE);
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 0, 91, 0, 0, 0, &m), QS_ERR_RANGE);
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, NAN, 0, 0, 0, 0, &m), QS_ERR_NONFINITE);
    t.quat[3] = (qs_scalar)NAN;
    QS_CHECK_INT(hal_px4_hil_state_from(&t, zero, 0, 0, 0, 0, 0, &m), QS_ERR_NONFINITE);
    QS_CHECK_INT(hal_px4_hil_state_from(&t, NULL, 0, 0, 0, 0, 0, &m), QS_ERR_ARG);
}

/* A HIL_SENSOR made by the conversion goes through a frame and back unchanged. */
static void test_sensor_frame(void)
{
    qs_sensor_sample s = blank();
    s.accel_m_s2[2] = QS_K(9.80665);
    s.gyro_rad_s[1] = QS_K(0.01);
    s.mag_t[0] = QS_K(2.1e-5);
    hal_px4_hil_sensor m, back;
    QS_CHECK_INT(hal_px4_hil_sensor_from(&s, 15, 0, 4000, 0, &m), QS_OK);
    uint8_t out[HAL_PX4_FRAME_MAX];
    const size_t n = hal_px4_encode_hil_sensor(0, 1, 200, &m, out);
    /* id 0 and fields_updated's two high bytes (0x1BFF: FF 1B 00 00) are trimmed: 62
       bytes go. */
    QS_CHECK_INT(n, 74);
    QS_CHECK_INT(out[1], 62);
    hal_px4_parser p;
    hal_px4_parser_init(&p);
    hal_px4_frame f[1];
    QS_CHECK_INT(feed(&p, out, n, f, 1), 1);
    QS_CHECK_INT(hal_px4_hil_sensor_unpack(&f[0], &back), QS_OK);
    QS_CHECK(back.accel_m_s2[2] == -9.80665f && back.gyro_rad_s[1] == -0.01f);
    QS_CHECK(back.fields_updated == 0x1BFF && back.id == 0 && back.time_usec == 4000);
    /* abs_pressure at offset 44 of the frame's payload (10 + 44). */
    QS_CHECK(rdf(&out[54]) == 1013.25f);
    uint8_t tweak[HAL_PX4_FRAME_MAX];
    memcpy(tweak, out, n);
    wrf(&tweak[54], 1000.0f); /* changes the payload: the CRC no longer matches */
    QS_CHECK_INT(feed(&p, tweak, n, f, 1), 0);
    QS_CHECK_INT(p.bad_crc, 1);
}

int main(void)
{
    test_crc();
    test_msg_info();
    test_heartbeat_by_hand();
    test_actuator_by_hand();
    test_layouts();
    test_round_trip();
    test_frame_encode_args();
    test_parser_errors();
    test_parser_fuzz();
    test_sensor_from();
    test_gps_from();
    test_state_from();
    test_sensor_frame();
    return qs_test_finish("test_bridge_px4");
}
