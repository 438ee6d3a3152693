/*
 * quadsim hil --protocol px4 end to end, against a fake PX4 written here: a TCP client on
 * loopback (ports 19301..19319 of its own) and, for HITL, a pty pair standing for a
 * board's serial port. The exchange is PX4's (hil-protocols.md, measured on 02e73e3b6f):
 * HIL_SENSOR every 4 ms of simulated time, HIL_GPS at 10 Hz, HIL_STATE_QUATERNION and a
 * HEARTBEAT, one HIL_ACTUATOR_CONTROLS back per HIL_SENSOR.
 *   - n actuator messages in -> n sensor messages out, in order, time_usec stepped by 4 ms;
 *   - at rest, level, facing north: accelerometer (0, 0, -9.80665) FRD, gyro 0 (noise on,
 *     seeded: the means), quaternion (1, 0, 0, 0), the field of the home in NED as the
 *     magnetometer's FRD reading, the home's latitude and longitude, a 3D fix;
 *   - a known attitude and heading: PX4's quaternion (roll = phi, pitch = -theta,
 *     yaw = -psi) and the field rotated into the body;
 *   - throttle up: NED z negative, the GPS altitude up;
 *   - bad CRC, unknown id, garbage, a wrong length: counted and skipped;
 *   - silence past --failsafe: the motors stop after the ESC timeout;
 *   - the same session twice: the same log bytes;
 *   - HITL over a pty: real time, ~250 sensor messages a second;
 *   - bad flags: exit 2, one line. And the round trips per second, printed.
 */
/* posix_openpt, grantpt, unlockpt and ptsname are XSI. */
#define _XOPEN_SOURCE 700
#include "hil_harness.h"

#include <netinet/tcp.h>

#include "hal/bridge_px4.h"
#define PI 3.14159265358979323846
/* The default home and its field (cmd_hil_px4.c: PX4's world magnetic model there). */
#define HOME_LAT 47.397742
#define HOME_LON 8.545594
#define FIELD_G 0.482387
#define DECL_DEG 3.40561
#define INCL_DEG 63.15720

static char p_log[400], p_log2[400], p_quiet[400];

/* Connect to quadsim as PX4 does: retry until it listens (at most 5 s). */
static int connect_px4(uint16_t port)
{
    const double t0 = now_s();
    while (now_s() - t0 < 5.0) {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        const struct sockaddr_in sa = loopback(port);
        if (fd >= 0 && connect(fd, (const struct sockaddr *)&sa, sizeof sa) == 0) {
            const int one = 1;
            (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
            return fd;
        }
        if (fd >= 0)
            close(fd);
        const struct timespec tick = { 0, 20000000 };
        nanosleep(&tick, NULL);
    }
    return -1;
}

/* What the fake PX4 has seen. */
typedef struct seen {
    hal_px4_parser parser;
    hal_px4_hil_sensor sensor;     /* the last one */
    hal_px4_hil_gps gps;
    hal_px4_hil_state_quaternion truth;
    uint64_t sensors, gps_n, truths, heartbeats;
    uint64_t last_time_us;
    int out_of_order;              /* sensor times not stepped by exactly 4 ms */
    double acc_sum[3], gyro_sum[3], mag_sum[3];
    bool new_sensor;
    bool eof;
} seen;

static void seen_init(seen *s)
{
    memset(s, 0, sizeof *s);
    hal_px4_parser_init(&s->parser);
}

/* Read what arrives within timeout_ms (until a read brings a new HIL_SENSOR when
   want_sensor); every frame of a read is taken. */
static void pump(int fd, seen *s, int timeout_ms, bool want_sensor)
{
    s->new_sensor = false;
    const double t_end = now_s() + timeout_ms / 1000.0;
    while (!s->eof && !(want_sensor && s->new_sensor)) {
        const double left = t_end - now_s();
        struct pollfd p = { .fd = fd, .events = POLLIN };
        if (left <= 0 || poll(&p, 1, (int)(left * 1000) + 1) <= 0)
            return;
        uint8_t buf[512];
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n <= 0) {
            s->eof = n == 0;
            if (n < 0 && errno != EAGAIN && errno != EINTR)
                s->eof = true;
            continue;
        }
        const uint8_t *data = buf;
        size_t len = (size_t)n;
        hal_px4_frame f;
        while (hal_px4_parser_next(&s->parser, &data, &len, &f)) {
            hal_px4_hil_sensor hs;
            hal_px4_heartbeat hb;
            if (hal_px4_hil_sensor_unpack(&f, &hs) == QS_OK) {
                if (s->sensors > 0 && hs.time_usec != s->last_time_us + 4000)
                    s->out_of_order++;
                s->last_time_us = hs.time_usec;
                s->sensor = hs;
                s->sensors++;
                for (int i = 0; i < 3; i++) {
                    s->acc_sum[i] += (double)hs.accel_m_s2[i];
                    s->gyro_sum[i] += (double)hs.gyro_rad_s[i];
                    s->mag_sum[i] += (double)hs.mag_gauss[i];
                }
                s->new_sensor = true;
            } else if (hal_px4_hil_gps_unpack(&f, &s->gps) == QS_OK) {
                s->gps_n++;
            } else if (hal_px4_hil_state_quaternion_unpack(&f, &s->truth) == QS_OK) {
                s->truths++;
            } else if (hal_px4_heartbeat_unpack(&f, &hb) == QS_OK) {
                s->heartbeats++;
            }
        }
    }
}

static uint8_t seq;

/* A MAVLink 2 frame laid out here (the codec's encoder knows only its five messages and
   their lengths): header, payload, X.25 CRC over bytes 1.. and crc_extra. */
static size_t raw_frame(uint32_t msgid, uint8_t crc_extra, const uint8_t *payload, uint8_t n,
                        uint8_t *out)
{
    const uint8_t head[10] = { 0xFD, n, 0, 0, seq++, 1, 1, (uint8_t)msgid,
                               (uint8_t)(msgid >> 8), (uint8_t)(msgid >> 16) };
    memcpy(out, head, 10);
    memcpy(out + 10, payload, n);
    uint16_t crc = hal_px4_crc_accumulate_buf(hal_px4_crc_init(), out + 1, 9u + n);
    crc = hal_px4_crc_accumulate(crc, crc_extra);
    out[10 + n] = (uint8_t)(crc & 0xff);
    out[11 + n] = (uint8_t)(crc >> 8);
    return 12u + n;
}

static void send_controls(int fd, uint64_t time_usec, float u)
{
    hal_px4_hil_actuator_controls m;
    memset(&m, 0, sizeof m);
    m.time_usec = time_usec;
    m.flags = HAL_PX4_CONTROLS_FLAG_LOCKSTEP;
    m.mode = HAL_PX4_MODE_FLAG_CUSTOM | (u > 0 ? HAL_PX4_MODE_FLAG_ARMED : 0);
    for (int i = 0; i < 4; i++)
        m.controls[i] = u;
    uint8_t b[HAL_PX4_FRAME_MAX];
    const size_t n = hal_px4_encode_hil_actuator_controls(seq++, 1, 1, &m, b);
    (void)!write(fd, b, n);
}

static pid_t start(uint16_t port, const char *const *more)
{
    char ports[16];
    snprintf(ports, sizeof ports, "%u", port);
    const char *args[40] = { "hil", "--protocol", "px4", "--port", ports };
    int n = 5;
    while (more != NULL && *more != NULL && n < 38)
        args[n++] = *more++;
    args[n] = NULL;
    int cerr = 0;
    return spawn_q(args, NULL, NULL, NULL, &cerr);
}

/* n exchanges in lockstep, controls u(k); the session's stats. */
static void fly(int fd, seen *s, int n, float (*u)(int k))
{
    for (int k = 0; k < n && !s->eof; k++) {
        pump(fd, s, 2000, true);
        if (!s->new_sensor)
            break;
        send_controls(fd, s->sensor.time_usec, u(k));
    }
}

static float idle(int k)
{
    (void)k;
    return 0.0f;
}

static float climb(int k)
{
    return k < 50 ? 0.0f : 0.75f;
}

/* At rest, level, facing north. */
static void test_rest(void)
{
    const uint16_t port = 19301;
    const pid_t pid = start(port, ARGS("--duration", "2", "--seed", "3", "--log", p_log));
    const int fd = connect_px4(port);
    QS_CHECK(pid > 0 && fd >= 0);
    static seen s;
    seen_init(&s);
    fly(fd, &s, 1000, idle); /* 2 s = 500 exchanges, then quadsim closes */
    pump(fd, &s, 2000, false);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    /* 500 exchanges of 4 ms: sensors at 4, 8, ... 2000 ms, in order. */
    QS_CHECK_INT((int)s.sensors, 500);
    QS_CHECK_INT(s.out_of_order, 0);
    QS_CHECK(s.last_time_us == 2000000);
    QS_CHECK_INT((int)s.gps_n, 20);     /* 10 Hz */
    QS_CHECK_INT((int)s.truths, 100);   /* 50 Hz */
    QS_CHECK(s.heartbeats >= 2);
    QS_CHECK(s.eof);                    /* closed after --duration */
    const double n = (double)s.sensors;
    printf("  at rest, means of %d: acc %+.4f %+.4f %+.4f, gyro %+.5f %+.5f %+.5f, mag "
           "%+.4f %+.4f %+.4f G\n",
           (int)n, s.acc_sum[0] / n, s.acc_sum[1] / n, s.acc_sum[2] / n, s.gyro_sum[0] / n,
           s.gyro_sum[1] / n, s.gyro_sum[2] / n, s.mag_sum[0] / n, s.mag_sum[1] / n,
           s.mag_sum[2] / n);
    /* Noise 0.03 m/s^2 and 0.003 rad/s per sample: the means of 500 within 4 sigma. */
    QS_CHECK_NEAR(s.acc_sum[0] / n, 0, 0.006);
    QS_CHECK_NEAR(s.acc_sum[1] / n, 0, 0.006);
    QS_CHECK_NEAR(s.acc_sum[2] / n, -G0, 0.006);
    for (int i = 0; i < 3; i++)
        QS_CHECK_NEAR(s.gyro_sum[i] / n, 0, 0.0006);
    /* The field in NED at declination D, inclination I: B (cos I cos D, cos I sin D, sin I);
       level facing north the FRD body axes are NED's. */
    const double d = DECL_DEG * PI / 180, i = INCL_DEG * PI / 180;
    QS_CHECK_NEAR(s.mag_sum[0] / n, FIELD_G * cos(i) * cos(d), 1e-4);
    QS_CHECK_NEAR(s.mag_sum[1] / n, FIELD_G * cos(i) * sin(d), 1e-4);
    QS_CHECK_NEAR(s.mag_sum[2] / n, FIELD_G * sin(i), 1e-4);
    /* Ground truth: level, north. */
    QS_CHECK_NEAR(s.truth.quat[0], 1, 1e-6);
    for (int k = 1; k < 4; k++)
        QS_CHECK_NEAR(s.truth.quat[k], 0, 1e-6);
    /* The GPS at home (2 cm of noise: 2e-7 deg), a 3D fix; the barometer near ISA sea
       level (x500's baro_alt0_m 0, the CoM ~0.2 m up). */
    QS_CHECK_INT(s.gps.fix_type, 3);
    QS_CHECK(abs(s.gps.lat_e7 - (int32_t)lround(HOME_LAT * 1e7)) < 10);
    QS_CHECK(abs(s.gps.lon_e7 - (int32_t)lround(HOME_LON * 1e7)) < 10);
    QS_CHECK(s.gps.alt_mm > 0 && s.gps.alt_mm < 500);
    QS_CHECK_NEAR(s.sensor.abs_pressure_hpa, 1013.25, 0.1);
    QS_CHECK_INT(s.sensor.fields_updated, 0x1BFF);
    char *e = stderr_text();
    QS_CHECK(strstr(e, "quadsim hil: 2000 steps (500 exchanges), messages in ") != NULL);
    QS_CHECK(strstr(e, "the noise the parameter set leaves at 0 is on") != NULL);
    free(e);
    csv c = csv_file(p_log);
    QS_CHECK(c.rows == 2001); /* step 0 and every physics step (4 per exchange) */
    csv_free(&c);
}

/* PX4's quaternion of roll, pitch, yaw (Z-Y-X, NED / FRD). */
static void euler_quat(double roll, double pitch, double yaw, double q[4])
{
    const double cr = cos(roll / 2), sr = sin(roll / 2), cp = cos(pitch / 2), sp = sin(pitch / 2);
    const double cy = cos(yaw / 2), sy = sin(yaw / 2);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

/* A known attitude and heading in the air: quaternion and magnetometer. */
static void test_attitude(void)
{
    const uint16_t port = 19303;
    const double phi = 0.3, theta = -0.2, psi = 1.0;
    const pid_t pid = start(port, ARGS("--params", p_quiet, "--ic", "z=30,phi=0.3,theta=-0.2,psi=1.0",
                                       "--duration", "0.004"));
    const int fd = connect_px4(port);
    static seen s;
    seen_init(&s);
    pump(fd, &s, 2000, true);
    pump(fd, &s, 1000, false);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    QS_CHECK(s.sensors == 1 && s.truths == 1);
    double q[4];
    euler_quat(phi, -theta, -psi, q);
    for (int k = 0; k < 4; k++)
        QS_CHECK_NEAR(s.truth.quat[k], q[k], 1e-6);
    /* The field in the body: b_FRD = R(q)^T b_NED. */
    const double d = DECL_DEG * PI / 180, i = INCL_DEG * PI / 180;
    const double b[3] = { FIELD_G * cos(i) * cos(d), FIELD_G * cos(i) * sin(d), FIELD_G * sin(i) };
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double r[3][3] = { { 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y) },
                             { 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x) },
                             { 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y) } };
    for (int k = 0; k < 3; k++) {
        const double want = r[0][k] * b[0] + r[1][k] * b[1] + r[2][k] * b[2];
        QS_CHECK_NEAR(s.sensor.mag_gauss[k], want, 1e-5);
    }
    /* Falling: no specific force. */
    for (int k = 0; k < 3; k++)
        QS_CHECK_NEAR(s.sensor.accel_m_s2[k], 0, 1e-3);
    printf("  phi 0.3 theta -0.2 psi 1.0: quat %.5f %.5f %.5f %.5f, mag %.4f %.4f %.4f G\n",
           (double)s.truth.quat[0], (double)s.truth.quat[1], (double)s.truth.quat[2],
           (double)s.truth.quat[3], (double)s.sensor.mag_gauss[0], (double)s.sensor.mag_gauss[1],
           (double)s.sensor.mag_gauss[2]);
}

/* Throttle up: the altitude grows, NED z goes negative. */
static void test_climb(void)
{
    const uint16_t port = 19305;
    const pid_t pid = start(port, ARGS("--duration", "3"));
    const int fd = connect_px4(port);
    static seen s;
    seen_init(&s);
    fly(fd, &s, 750, climb);
    pump(fd, &s, 2000, false);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    const double alt = s.gps.alt_mm / 1000.0, zned = s.truth.alt_mm / 1000.0;
    printf("  0.75 from 0.2 s: after 3 s GPS altitude %.2f m, vd %d cm/s, truth alt %.2f m\n",
           alt, s.gps.vel_ned_cm_s[2], zned);
    QS_CHECK(alt > 1.0 && s.gps.vel_ned_cm_s[2] < -100 && s.truth.vel_ned_cm_s[2] < -100);
}

/* Malformed bytes between good frames: counted, skipped, the lockstep goes on. */
static void test_malformed(void)
{
    const uint16_t port = 19307;
    const pid_t pid = start(port, ARGS("--duration", "0.2"));
    const int fd = connect_px4(port);
    static seen s;
    seen_init(&s);
    for (int k = 0; k < 50 && !s.eof; k++) {
        pump(fd, &s, 2000, true);
        if (!s.new_sensor)
            break;
        if (k == 10) {
            /* garbage, a HIL_ACTUATOR_CONTROLS with a bad CRC, an unknown id (COMMAND_LONG
               76), and one whose length is past the message's 81 bytes */
            uint8_t b[HAL_PX4_FRAME_MAX + 40];
            const uint8_t junk[5] = { 0x11, 0x22, 0x33, 0x44, 0x55 };
            (void)!write(fd, junk, sizeof junk);
            hal_px4_hil_actuator_controls m;
            memset(&m, 0, sizeof m);
            m.time_usec = s.sensor.time_usec;
            m.controls[0] = 0.5f;
            size_t n = hal_px4_encode_hil_actuator_controls(seq++, 1, 1, &m, b);
            b[n - 1] ^= 0xff;
            (void)!write(fd, b, n);
            uint8_t payload[90];
            memset(payload, 7, sizeof payload);
            n = raw_frame(76, 152, payload, 33, b); /* COMMAND_LONG */
            (void)!write(fd, b, n);
            n = raw_frame(HAL_PX4_MSG_HIL_ACTUATOR_CONTROLS, HAL_PX4_CRC_EXTRA_HIL_ACTUATOR_CONTROLS,
                          payload, 90, b);
            (void)!write(fd, b, n);
        }
        send_controls(fd, s.sensor.time_usec, 0.0f);
    }
    pump(fd, &s, 2000, false);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    QS_CHECK_INT((int)s.sensors, 50);
    char *e = stderr_text();
    QS_CHECK(strstr(e, "bad crc 1 unknown id 1 wrong length 1 skipped bytes 36") != NULL);
    if (strstr(e, "bad crc 1 unknown id 1 wrong length 1 skipped bytes 36") == NULL)
        fprintf(stderr, "%s", e);
    /* 5 of junk, then the 31 bytes after the bad frame's start byte as the parser hunts on;
       the 49 good commands of 50 exchanges (the last is not awaited) */
    QS_CHECK(strstr(e, "actuators 49 ") != NULL);
    free(e);
}

/* Silence past --failsafe: alone in real time, the ESCs time out, the motors stop. */
static void test_silence(void)
{
    const uint16_t port = 19309;
    const pid_t pid = start(port, ARGS("--failsafe", "0.3", "--log", p_log));
    const int fd = connect_px4(port);
    static seen s;
    seen_init(&s);
    fly(fd, &s, 100, climb); /* 0.4 s, motors at 0.75 from 0.2 s */
    const struct timespec gap = { 1, 500000000 }; /* 1.2 s alone: margin for a slow machine */
    nanosleep(&gap, NULL);
    (void)kill(pid, SIGTERM);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    check_failsafe_notes("no HIL_ACTUATOR_CONTROLS from PX4 for 0.3 s");
    csv c = csv_file(p_log);
    QS_CHECK(c.rows > 1000);
    if (c.rows > 1000) {
        const double w_run = at(&c, 400, 17), w_end = at(&c, 900, 17);
        printf("  silence: omega1 %.1f rad/s at the last command, %.3f 0.5 s later\n", w_run,
               w_end);
        QS_CHECK(w_run > 300 && w_end < 0.01 * w_run);
    }
    csv_free(&c);
}

/* The same session twice: the same log bytes. */
static void test_determinism(void)
{
    const char *const paths[2] = { p_log, p_log2 };
    for (int run = 0; run < 2; run++) {
        const uint16_t port = (uint16_t)(19311 + run);
        const pid_t pid = start(port, ARGS("--seed", "11", "--duration", "1", "--log", paths[run]));
        const int fd = connect_px4(port);
        static seen s;
        seen_init(&s);
        fly(fd, &s, 250, climb);
        pump(fd, &s, 2000, false);
        QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
        close(fd);
    }
    size_t l1, l2;
    char *a = read_all(p_log, &l1), *b = read_all(p_log2, &l2);
    QS_CHECK(a != NULL && b != NULL && l1 == l2 && l1 > 1000 && memcmp(a, b, l1) == 0);
    free(a);
    free(b);
}

/* HITL over a pty: real time at 250 exchanges a second, no lockstep. */
static void test_serial(void)
{
    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    QS_CHECK(master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0);
    const char *slave = master >= 0 ? ptsname(master) : NULL;
    QS_CHECK(slave != NULL);
    if (slave == NULL)
        return;
    char dev[128];
    snprintf(dev, sizeof dev, "%s", slave);
    const double t0 = now_s();
    const pid_t pid = start(19315, ARGS("--serial", dev, "--baud", "921600", "--duration", "1"));
    static seen s;
    seen_init(&s);
    /* The board answers every sensor message; quadsim does not wait for it. */
    while (now_s() - t0 < 5 && s.last_time_us < 1000000 && !s.eof) {
        pump(master, &s, 500, true);
        if (s.new_sensor)
            send_controls(master, s.sensor.time_usec, 0.0f);
    }
    const int st = exit_status(wait_q(pid, 10));
    const double wall = now_s() - t0;
    close(master);
    QS_CHECK_INT(st, 0);
    printf("  HITL over a pty: %d sensor messages, the last at %.3f s, in %.2f s of wall time\n",
           (int)s.sensors, (double)s.last_time_us * 1e-6, wall);
    QS_CHECK(s.sensors >= 240 && s.sensors <= 250);
    QS_CHECK(wall > 0.9);
    char *e = stderr_text();
    QS_CHECK(strstr(e, "1000 steps (250 exchanges)") != NULL);
    free(e);
}

static void bench(void)
{
    const uint16_t port = 19317;
    const pid_t pid = start(port, ARGS("--duration", "200"));
    const int fd = connect_px4(port);
    static seen s;
    seen_init(&s);
    fly(fd, &s, 100, idle);
    const double t0 = now_s();
    const int n = 20000;
    fly(fd, &s, n, idle);
    const double dt = now_s() - t0;
    printf("  lockstep round trips: %d in %.3f s, %.0f /s (4 physics steps each)\n", n, dt,
           n / dt);
    (void)kill(pid, SIGTERM);
    (void)wait_q(pid, 10);
    close(fd);
}

static void test_bad_input(void)
{
    ERR(ARGS("hil", "--protocol", "px4", "--frame", "ardupilot-quadx"),
        "--frame ardupilot-quadx: PX4's motors are px4-quadx");
    ERR(ARGS("hil", "--protocol", "px4", "--rate", "300"), "--rate: '300'");
    ERR(ARGS("hil", "--protocol", "px4", "--rate", "750"), "--rate: '750'");
    ERR(ARGS("hil", "--protocol", "px4", "--esc", "pwm"), "--esc: PX4 sends normalised");
    ERR(ARGS("hil", "--protocol", "px4", "--baud", "115200"), "--baud is for --serial");
    ERR(ARGS("hil", "--protocol", "px4", "--serial", "/dev/null"),
        "/dev/null: not a serial port");
    ERR(ARGS("hil", "--protocol", "px4", "--serial", "/no/such/tty"), "/no/such/tty: cannot open");
    ERR(ARGS("hil", "--protocol", "px4", "--serial", "/dev/null", "--baud", "12345"),
        "--baud: '12345' is not a serial rate");
    ERR(ARGS("hil", "--protocol", "px4", "--home", "91,0,0"), "--home 91,0,0: outside");
    ERR(ARGS("hil", "--protocol", "px4", "--home", "1,2"), "--home: expected LAT,LON,ALT");
    ERR(ARGS("hil", "--protocol", "px4", "--home", "1,x,2"), "--home: 'x'");
    ERR(ARGS("hil", "--protocol", "px4", "--rc", "f.rc"), "--rc is for");
    ERR(ARGS("hil", "--protocol", "px4", "--port", "x"), "--port: 'x'");
}

int main(int argc, char **argv)
{
    if (!hil_test_setup(argc, argv, "test_cli_hil_px4", "cli_hil_px4_XXXXXX"))
        return argc < 2 ? 2 : qs_test_finish("test_cli_hil_px4");
    snprintf(p_log, sizeof p_log, "%s/px4.csv", scratch);
    snprintf(p_log2, sizeof p_log2, "%s/px4b.csv", scratch);
    snprintf(p_quiet, sizeof p_quiet, "%s/quiet.params", scratch);
    /* Noise too small to see and yet never the same value twice. */
    QS_CHECK(write_str(p_quiet, "gyro_noise_rad_s = 1e-9\naccel_noise_m_s2 = 1e-9\n"
                                "baro_noise_pa = 1e-6\nmag_noise_t = 1e-13\n"
                                "gps_pos_noise_m = 1e-6\ngps_alt_noise_m = 1e-6\n"
                                "gps_vel_noise_m_s = 1e-6\n"));
    test_bad_input();
    test_rest();
    test_attitude();
    test_climb();
    test_malformed();
    test_silence();
    test_determinism();
    test_serial();
    bench();
    scratch_teardown(ARGS("px4.csv", "px4b.csv", "quiet.params"));
    return qs_test_finish("test_cli_hil_px4");
}
