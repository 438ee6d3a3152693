/*
 * quadsim hil --protocol ardupilot-json end to end, against a fake ArduPilot written here
 * (loopback UDP, this process; quadsim a child on ports 19201..19229 of its own): the
 * packets ArduCopter's JSON backend exchanges (SIM_JSON.h / .cpp at 6a8c9b91f2,
 * hil-protocols.md), bounded in count and time.
 *   - n servo packets in -> n JSON lines out, in order, timestamps k / frame_rate exactly;
 *   - each line parsed by a strict JSON parser of this test's own, compact, framed by
 *     newlines, with the keys in the order ArduPilot's text search needs;
 *   - at rest on the ground: accel_body (0, 0, -9.80665) FRD, gyro 0, quaternion
 *     (1, 0, 0, 0) facing north; a known attitude and heading give the NED quaternion of
 *     ArduPilot's roll = phi, pitch = -theta, yaw = -psi;
 *   - throttle up lifts the vehicle: NED z goes negative;
 *   - a repeated frame is answered with the same line and no step; a gap, a restart and
 *     malformed packets are counted; a restart starts the clock afresh;
 *   - silence past --failsafe: the ESCs time out and the motors stop (in the log);
 *   - the same session twice gives the same log bytes (noise on, seeded);
 *   - bad flags: exit 2, one line. And the round trips per second, printed.
 */
#include "hil_harness.h"

#include <ctype.h>

#include "hal/bridge_ardupilot.h"
#define PI 3.14159265358979323846

static char p_log[400], p_log2[400], p_noise[400];


/* ---- A strict JSON parser (RFC 8259 values; numbers kept as doubles). ---- */

#define JMAX 64

typedef struct jkey {
    char path[48];   /* "imu.gyro" */
    double v[4];
    int n;           /* numbers in it (1 for a scalar) */
    size_t at;       /* where its key starts in the text */
} jkey;

typedef struct jdoc {
    jkey k[JMAX];
    int nk;
    bool ok;
    bool spaces;     /* whitespace between tokens */
} jdoc;

typedef struct jp {
    const char *s, *p;
    jdoc *d;
} jp;

static void ws(jp *j)
{
    while (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r') {
        j->d->spaces = true;
        j->p++;
    }
}

static bool number(jp *j, double *out)
{
    const char *q = j->p;
    if (*q == '-')
        q++;
    if (*q == '0')
        q++;
    else if (isdigit((unsigned char)*q))
        while (isdigit((unsigned char)*q))
            q++;
    else
        return false;
    if (*q == '.') {
        q++;
        if (!isdigit((unsigned char)*q))
            return false;
        while (isdigit((unsigned char)*q))
            q++;
    }
    if (*q == 'e' || *q == 'E') {
        q++;
        if (*q == '+' || *q == '-')
            q++;
        if (!isdigit((unsigned char)*q))
            return false;
        while (isdigit((unsigned char)*q))
            q++;
    }
    char buf[64];
    const size_t n = (size_t)(q - j->p);
    if (n >= sizeof buf)
        return false;
    memcpy(buf, j->p, n);
    buf[n] = 0;
    *out = strtod(buf, NULL);
    j->p = q;
    return true;
}

static bool string(jp *j, char *out, size_t cap)
{
    if (*j->p != '"')
        return false;
    j->p++;
    size_t n = 0;
    while (*j->p != '"') {
        if (*j->p == 0 || *j->p == '\\' || (unsigned char)*j->p < 0x20 || n + 1 >= cap)
            return false; /* the keys here need no escapes */
        out[n++] = *j->p++;
    }
    out[n] = 0;
    j->p++;
    return true;
}

static bool value(jp *j, const char *path, size_t key_at);

static bool object(jp *j, const char *path)
{
    j->p++; /* { */
    ws(j);
    if (*j->p == '}') {
        j->p++;
        return true;
    }
    for (;;) {
        ws(j);
        const size_t at = (size_t)(j->p - j->s);
        char key[32], sub[48];
        if (!string(j, key, sizeof key))
            return false;
        ws(j);
        if (*j->p++ != ':')
            return false;
        snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key);
        for (int i = 0; i < j->d->nk; i++)
            if (strcmp(j->d->k[i].path, sub) == 0)
                return false; /* a key twice */
        ws(j);
        if (!value(j, sub, at))
            return false;
        ws(j);
        if (*j->p == '}') {
            j->p++;
            return true;
        }
        if (*j->p++ != ',')
            return false;
    }
}

static jkey *add_key(jp *j, const char *path, size_t at)
{
    if (j->d->nk >= JMAX)
        return NULL;
    jkey *k = &j->d->k[j->d->nk++];
    snprintf(k->path, sizeof k->path, "%s", path);
    k->n = 0;
    k->at = at;
    return k;
}

static bool value(jp *j, const char *path, size_t key_at)
{
    if (*j->p == '{')
        return object(j, path);
    jkey *k = add_key(j, path, key_at);
    if (k == NULL)
        return false;
    if (*j->p == '[') {
        j->p++;
        ws(j);
        for (;;) {
            double x;
            if (!number(j, &x))
                return false;
            if (k->n < 4)
                k->v[k->n] = x;
            k->n++;
            ws(j);
            if (*j->p == ']') {
                j->p++;
                return true;
            }
            if (*j->p++ != ',')
                return false;
            ws(j);
        }
    }
    if (strncmp(j->p, "true", 4) == 0 || strncmp(j->p, "false", 5) == 0) {
        j->p += *j->p == 't' ? 4 : 5;
        return true;
    }
    k->n = 1;
    return number(j, &k->v[0]);
}

/* Parse one reply: "\n" + one object + "\n", nothing else. */
static jdoc parse_line(const char *line, size_t len)
{
    jdoc d;
    memset(&d, 0, sizeof d);
    if (len < 4 || line[0] != '\n' || line[len - 1] != '\n' || memchr(line, 0, len) != NULL)
        return d;
    char buf[HAL_AP_JSON_MAX + 8];
    if (len - 2 >= sizeof buf)
        return d;
    memcpy(buf, line + 1, len - 2);
    buf[len - 2] = 0;
    jp j = { buf, buf, &d };
    if (*j.p != '{' || !object(&j, "") || *j.p != 0)
        return d;
    d.ok = true;
    return d;
}

static const jkey *key(const jdoc *d, const char *path)
{
    for (int i = 0; i < d->nk; i++)
        if (strcmp(d->k[i].path, path) == 0)
            return &d->k[i];
    return NULL;
}

/* ---- The fake ArduPilot. ---- */

/* The peer sends from an ephemeral port, as ArduPilot does. */
static int peer_socket(void)
{
    return udp_bind(0);
}

static void send_servo(int fd, uint16_t port, uint32_t count, uint16_t rate, const uint16_t pwm[4],
                       int channels)
{
    hal_ap_servo s;
    memset(&s, 0, sizeof s);
    s.frame_rate_hz = rate;
    s.frame_count = count;
    s.channels = (uint8_t)channels;
    for (int i = 0; i < 4; i++)
        s.pwm_us[i] = pwm[i];
    uint8_t b[HAL_AP_SERVO32_BYTES];
    udp_send(fd, port, b, hal_ap_servo_encode(&s, b));
}

/* One reply within timeout_ms: its length (0: none). */
static size_t recv_line(int fd, char *buf, size_t cap, int timeout_ms)
{
    struct pollfd p = { .fd = fd, .events = POLLIN };
    if (poll(&p, 1, timeout_ms) <= 0)
        return 0;
    const ssize_t n = recv(fd, buf, cap - 1, 0);
    if (n <= 0)
        return 0;
    buf[n] = 0;
    return (size_t)n;
}

/* Start quadsim hil --protocol ardupilot-json --port port with more args (NULL-ended). */
static pid_t start(uint16_t port, const char *const *more)
{
    char ports[16];
    snprintf(ports, sizeof ports, "%u", port);
    const char *args[40] = { "hil", "--protocol", "ardupilot-json", "--port", ports };
    int n = 5;
    while (more != NULL && *more != NULL && n < 38)
        args[n++] = *more++;
    args[n] = NULL;
    int cerr = 0;
    const pid_t pid = spawn_q(args, NULL, NULL, NULL, &cerr);
    /* A packet sent before the bridge has bound its port is lost: wait until the kernel
       lists 127.0.0.1:port as bound (Linux's /proc/net/udp: "0100007F:PORT" in hex). */
    char want[32];
    snprintf(want, sizeof want, " 0100007F:%04X ", port);
    const struct timespec tick = { 0, 5000000 };
    for (int k = 0; pid > 0 && k < 1000; k++) {
        size_t len;
        char *udp = read_all("/proc/net/udp", &len);
        const bool bound = udp != NULL && strstr(udp, want) != NULL;
        free(udp);
        if (bound)
            break;
        nanosleep(&tick, NULL);
    }
    return pid;
}

static const uint16_t idle[4] = { 1000, 1000, 1000, 1000 };

/* n frames at rest: n lines, in order, strict JSON, keys in order, the rest state. */
static void test_rest(void)
{
    const uint16_t port = 19201;
    const pid_t pid = start(port, ARGS("--duration", "0.1", "--log", p_log));
    const int fd = peer_socket();
    QS_CHECK(pid > 0 && fd >= 0);
    int good = 0, in_order = 0, rest = 0, layout = 0;
    for (uint32_t k = 0; k < 100; k++) {
        send_servo(fd, port, k, 1000, idle, 16);
        char line[2048];
        const size_t n = recv_line(fd, line, sizeof line, 2000);
        const jdoc d = parse_line(line, n);
        if (!d.ok || d.spaces)
            continue;
        good++;
        /* ArduPilot's text search: these keys, first in this order, velocity before any
           velocity_ key; a vector's [ right after its colon. */
        static const char *const order[] = { "timestamp", "imu.gyro", "imu.accel_body",
                                             "position", "velocity", "quaternion" };
        bool ok = d.nk >= 6;
        for (int i = 0; ok && i < 6; i++)
            ok = strcmp(d.k[i].path, order[i]) == 0 && d.k[i].n == (i == 0 ? 1 : i == 5 ? 4 : 3);
        const char *vel = strstr(line, "\"velocity\":[");
        const char *vel_ = strstr(line, "velocity_");
        ok = ok && vel != NULL && (vel_ == NULL || vel < vel_);
        ok = ok && strstr(line, "\"gyro\":[") && strstr(line, "\"accel_body\":[");
        layout += ok;
        const jkey *t = key(&d, "timestamp");
        in_order += t != NULL && t->v[0] == (double)(k + 1) / 1000.0;
        const jkey *a = key(&d, "imu.accel_body"), *g = key(&d, "imu.gyro");
        const jkey *q = key(&d, "quaternion"), *v = key(&d, "velocity"), *p = key(&d, "position");
        const jkey *r = key(&d, "rng_1");
        /* A float build settles on the ground to its own round-off (~2e-6 of g). */
        const double tol_a = scalar_float ? 5e-5 : 1e-6, tol_v = scalar_float ? 1e-6 : 1e-9;
        if (a && g && q && v && p && r) {
            bool at_rest = fabs(a->v[0]) < 1e-9 && fabs(a->v[1]) < 1e-9 &&
                           fabs(a->v[2] + G0) < tol_a;
            for (int i = 0; i < 3; i++)
                at_rest = at_rest && fabs(g->v[i]) < 1e-9 && fabs(v->v[i]) < tol_v;
            at_rest = at_rest && fabs(q->v[0] - 1) < 1e-12 && fabs(q->v[1]) < 1e-12 &&
                      fabs(q->v[2]) < 1e-12 && fabs(q->v[3]) < 1e-12;
            /* NED: the CoM above the ground is a negative z; the rangefinder reads it. */
            at_rest = at_rest && p->v[2] < 0 && p->v[2] > -0.5 && fabs(r->v[0] + p->v[2]) < tol_v;
            rest += at_rest;
        }
        if (k == 0)
            printf("  first reply: %.*s", (int)(n > 1 ? n - 1 : 0), line + 1);
    }
    QS_CHECK_INT(good, 100);
    QS_CHECK_INT(layout, 100);
    QS_CHECK_INT(in_order, 100);
    QS_CHECK_INT(rest, 100);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0); /* --duration 0.1 s: 100 steps, then out */
    close(fd);
    char *e = stderr_text();
    QS_CHECK(strstr(e, "quadsim hil: 100 steps, packets in 100 out 100 malformed 0") != NULL);
    free(e);
    csv c = csv_file(p_log);
    QS_CHECK(c.rows == 101); /* step 0 and one row per step */
    if (c.rows == 101) {
        QS_CHECK(at(&c, 100, 0) == 0.1);
        QS_CHECK(at(&c, 100, c.ncols - 4) == 1000 && at(&c, 100, c.ncols - 1) == 1000);
    }
    csv_free(&c);
}

/* A repeat, a gap, malformed packets, a restart, 32 channels; all counted. */
static void test_frames(void)
{
    const uint16_t port = 19203;
    const pid_t pid = start(port, ARGS("--log", p_log));
    const int fd = peer_socket();
    QS_CHECK(pid > 0 && fd >= 0);
    char a[2048], b[2048];
    send_servo(fd, port, 0, 1200, idle, 16);
    size_t na = recv_line(fd, a, sizeof a, 2000);
    send_servo(fd, port, 1, 1200, idle, 16);
    na = recv_line(fd, a, sizeof a, 2000);
    send_servo(fd, port, 1, 1200, idle, 16); /* the same frame: the same line */
    const size_t nb = recv_line(fd, b, sizeof b, 2000);
    QS_CHECK(na > 0 && na == nb && memcmp(a, b, na) == 0);
    /* Malformed: short, an unknown magic, 72 bytes with the 16-channel magic, 0 Hz. No
       reply to any. */
    uint8_t bad[72];
    memset(bad, 0, sizeof bad);
    bad[0] = 0x1a;
    bad[1] = 0x48;
    bad[2] = 0xb0;
    bad[3] = 0x04;
    udp_send(fd, port, bad, 39);
    udp_send(fd, port, bad, 72);
    bad[2] = bad[3] = 0;
    udp_send(fd, port, bad, 40);
    bad[0] = 0x00;
    udp_send(fd, port, bad, 40);
    QS_CHECK(recv_line(fd, b, sizeof b, 200) == 0);
    /* A gap: frames 2..4 lost; one step of 1/1200 s: t = 3/1200. */
    send_servo(fd, port, 5, 1200, idle, 16);
    jdoc d = parse_line(b, recv_line(fd, b, sizeof b, 2000));
    QS_CHECK(d.ok && key(&d, "timestamp") && key(&d, "timestamp")->v[0] == 3.0 / 1200.0);
    /* 32 channels at another rate (counted; the step stays 1/1200 s). */
    send_servo(fd, port, 6, 400, idle, 32);
    d = parse_line(b, recv_line(fd, b, sizeof b, 2000));
    QS_CHECK(d.ok && key(&d, "timestamp") && key(&d, "timestamp")->v[0] == 4.0 / 1200.0);
    /* ArduPilot restarted: frame 0 again, the clock afresh. */
    send_servo(fd, port, 0, 1200, idle, 16);
    d = parse_line(b, recv_line(fd, b, sizeof b, 2000));
    QS_CHECK(d.ok && key(&d, "timestamp") && key(&d, "timestamp")->v[0] == 1.0 / 1200.0);
    (void)kill(pid, SIGTERM);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    char *e = stderr_text();
    QS_CHECK(strstr(e, "quadsim hil: 5 steps, packets in 6 out 6 malformed 4 dropped 0, "
                       "frames repeated 1 gaps 1 (3 missed) restarts 1 rate changes 1") != NULL);
    QS_CHECK(strstr(e, "ArduPilot restarted (frame 0 after 4 steps)") != NULL);
    QS_CHECK(strstr(e, "frame rate changed from 1200 to 400 Hz at frame 6") != NULL);
    if (strstr(e, "rate changes 1") == NULL)
        fprintf(stderr, "%s", e);
    free(e);
}

/* Throttle up: the vehicle climbs, NED z negative and falling, the climb rate negative. */
static void test_climb(void)
{
    const uint16_t port = 19205;
    const pid_t pid = start(port, ARGS("--duration", "1.5"));
    const int fd = peer_socket();
    QS_CHECK(pid > 0 && fd >= 0);
    const uint16_t full[4] = { 1900, 1900, 1900, 1900 };
    double z0 = 0, z = 0, vz = 0, x = 0, y = 0;
    int got = 0;
    for (uint32_t k = 0; k < 1800; k++) {
        send_servo(fd, port, k, 1200, k < 120 ? idle : full, 16);
        char line[2048];
        const jdoc d = parse_line(line, recv_line(fd, line, sizeof line, 2000));
        const jkey *p = key(&d, "position"), *v = key(&d, "velocity");
        if (p == NULL || v == NULL)
            continue;
        got++;
        if (k == 0)
            z0 = p->v[2];
        x = p->v[0];
        y = p->v[1];
        z = p->v[2];
        vz = v->v[2];
    }
    QS_CHECK_INT(got, 1800);
    printf("  1900 us from 0.1 s: after 1.5 s NED z %.3f m (from %.3f), vz %.3f m/s, north %.3f "
           "east %.3f m\n", z, z0, vz, x, y);
    /* Up, and mostly up (the iris's rotors sit off its centre of mass: equal pulses tilt
       it a little). */
    QS_CHECK(z < z0 - 1.0 && vz < -1.0);
    QS_CHECK(fabs(x) < 0.2 * (z0 - z) && fabs(y) < 0.2 * (z0 - z));
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
}

/* Body FLU -> world z-up quaternion of Z-Y-X Euler angles, and its NED counterpart by
   ArduPilot's own Euler angles (roll = phi, pitch = -theta, yaw = -psi). */
static void euler_quat(double roll, double pitch, double yaw, double q[4])
{
    const double cr = cos(roll / 2), sr = sin(roll / 2), cp = cos(pitch / 2), sp = sin(pitch / 2);
    const double cy = cos(yaw / 2), sy = sin(yaw / 2);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

/* A known attitude and heading in the air: the quaternion ArduPilot's angles give, and
   free fall on the accelerometer. */
static void test_attitude(void)
{
    const uint16_t port = 19207;
    const double phi = 0.3, theta = -0.2, psi = 1.0;
    const pid_t pid = start(port, ARGS("--ic", "z=20,phi=0.3,theta=-0.2,psi=1.0", "--duration",
                                       "0.001"));
    const int fd = peer_socket();
    QS_CHECK(pid > 0 && fd >= 0);
    send_servo(fd, port, 0, 1000, idle, 16);
    char line[2048];
    const jdoc d = parse_line(line, recv_line(fd, line, sizeof line, 2000));
    const jkey *q = key(&d, "quaternion"), *a = key(&d, "imu.accel_body");
    double want[4];
    euler_quat(phi, -theta, -psi, want);
    QS_CHECK(q != NULL && a != NULL);
    if (q != NULL && a != NULL) {
        printf("  phi 0.3 theta -0.2 psi 1.0: quaternion %.6f %.6f %.6f %.6f (want %.6f %.6f "
               "%.6f %.6f)\n",
               q->v[0], q->v[1], q->v[2], q->v[3], want[0], want[1], want[2], want[3]);
        for (int i = 0; i < 4; i++)
            QS_CHECK_NEAR(q->v[i], want[i], 1e-7);
        for (int i = 0; i < 3; i++)
            QS_CHECK_NEAR(a->v[i], 0, 1e-6); /* falling: no specific force */
    }
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
}

/* Silence past --failsafe 0.3 s: the bridge runs on alone, the ESCs time out after 100 ms
   and the motors stop; the next packet is answered and the run goes on. */
static void test_silence(void)
{
    const uint16_t port = 19209;
    const pid_t pid = start(port, ARGS("--failsafe", "0.3", "--log", p_log));
    const int fd = peer_socket();
    QS_CHECK(pid > 0 && fd >= 0);
    const uint16_t mid[4] = { 1500, 1500, 1500, 1500 };
    int got = 0;
    for (uint32_t k = 0; k < 300; k++) {
        send_servo(fd, port, k, 1000, mid, 16);
        char line[2048];
        got += recv_line(fd, line, sizeof line, 2000) > 0;
    }
    const struct timespec gap = { 1, 500000000 }; /* 1.2 s alone: margin for a slow machine */
    nanosleep(&gap, NULL);
    send_servo(fd, port, 300, 1000, mid, 16);
    char line[2048];
    const jdoc d = parse_line(line, recv_line(fd, line, sizeof line, 2000));
    QS_CHECK_INT(got, 300);
    QS_CHECK(d.ok && key(&d, "timestamp") && key(&d, "timestamp")->v[0] > 0.7);
    (void)kill(pid, SIGTERM);
    QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
    close(fd);
    check_failsafe_notes("no packet from ArduPilot for 0.3 s at t = 0.300 s");
    csv c = csv_file(p_log);
    /* Rows: t = 0.300 the last packet; 100 ms later (+ the lag) the motors are stopped. */
    QS_CHECK(c.rows > 700);
    if (c.rows > 700) {
        const double w_run = at(&c, 300, 17), w_cut = at(&c, 300 + 100, 17);
        const double w_end = at(&c, 700, 17);
        printf("  silence: omega1 %.1f rad/s at the last packet, %.1f at +0.1 s, %.3f at +0.4 s\n",
               w_run, w_cut, w_end);
        QS_CHECK(w_run > 100 && w_cut > 0.5 * w_run && w_end < 0.01 * w_run);
    }
    csv_free(&c);
}

/* A session with noise (seeded) twice: the same log bytes. */
static void test_determinism(void)
{
    const char *const paths[2] = { p_log, p_log2 };
    for (int run = 0; run < 2; run++) {
        const uint16_t port = (uint16_t)(19211 + run);
        const pid_t pid = start(port, ARGS("--params", p_noise, "--seed", "7", "--duration",
                                           "0.5", "--log", paths[run]));
        const int fd = peer_socket();
        for (uint32_t k = 0; k < 600; k++) {
            const uint16_t pwm[4] = { (uint16_t)(1000 + k), (uint16_t)(1700 - k / 2), 1600, 1300 };
            send_servo(fd, port, k, 1200, pwm, 16);
            char line[2048];
            (void)recv_line(fd, line, sizeof line, 2000);
        }
        QS_CHECK_INT(exit_status(wait_q(pid, 10)), 0);
        close(fd);
    }
    size_t l1, l2;
    char *a = read_all(p_log, &l1), *b = read_all(p_log2, &l2);
    QS_CHECK(a != NULL && b != NULL && l1 == l2 && l1 > 1000 && memcmp(a, b, l1) == 0);
    /* 600 steps, and the noise is there: the gyro's x reads differ from step to step at
       rest (the first 10 ms, motors still slow). */
    csv c = csv_parse(a != NULL ? a : "", a != NULL ? l1 : 0);
    QS_CHECK(c.rows == 601);
    if (c.rows == 601)
        QS_CHECK(at(&c, 3, 24) != 0 && at(&c, 3, 24) != at(&c, 4, 24));
    csv_free(&c);
    free(a);
    free(b);
}

/* Round trips per second against this peer (a figure, not a test). */
static void bench(void)
{
    const uint16_t port = 19215;
    const int n = 20000;
    const pid_t pid = start(port, ARGS("--duration", "20"));
    const int fd = peer_socket();
    const double t0 = now_s();
    int got = 0;
    for (uint32_t k = 0; k < (uint32_t)n; k++) {
        send_servo(fd, port, k, 1000, idle, 16);
        char line[2048];
        got += recv_line(fd, line, sizeof line, 2000) > 0;
    }
    const double dt = now_s() - t0;
    QS_CHECK_INT(got, n);
    printf("  lockstep round trips: %d in %.3f s, %.0f /s\n", n, dt, n / dt);
    (void)kill(pid, SIGTERM);
    (void)wait_q(pid, 10);
    close(fd);
}

static void test_bad_input(void)
{
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--frame", "px4-quadx"),
        "--frame px4-quadx: ArduPilot's motors are ardupilot-quadx");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--rate", "400"), "--rate is for");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--rc", "x.rc"), "--rc is for");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--ports", "9001"), "--ports is for");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--lockstep"), "--lockstep is for");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--home", "1,2,3"), "--home is for");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--serial", "/dev/null"), "--serial is for");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--port", "0"), "--port: '0'");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--port", "65536"), "--port: '65536'");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--failsafe", "-1"), "--failsafe: '-1'");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--duration", "0"), "--duration: '0'");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--esc", "dshot600"),
        "ArduPilot sends pulse widths");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--ic", "z=-5"), "deep in the ground");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--ic", "psi=nan"), "--ic");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--bind", "localhost"),
        "--bind localhost: not an IPv4 address");
    ERR(ARGS("hil", "--protocol", "ardupilot-json", "--preset", "nope"), "'nope'");
}

int main(int argc, char **argv)
{
    if (!hil_test_setup(argc, argv, "test_cli_hil_ardupilot", "cli_hil_ap_XXXXXX"))
        return argc < 2 ? 2 : qs_test_finish("test_cli_hil_ardupilot");
    snprintf(p_log, sizeof p_log, "%s/ap.csv", scratch);
    snprintf(p_log2, sizeof p_log2, "%s/ap2.csv", scratch);
    snprintf(p_noise, sizeof p_noise, "%s/noise.params", scratch);
    QS_CHECK(write_str(p_noise, "gyro_noise_rad_s = 0.01\n"
                                "accel_noise_m_s2 = 0.05\n"));
    test_bad_input();
    test_rest();
    test_frames();
    test_climb();
    test_attitude();
    test_silence();
    test_determinism();
    bench();
    scratch_teardown(ARGS("ap.csv", "ap2.csv", "noise.params"));
    return qs_test_finish("test_cli_hil_ardupilot");
}
