/*
 * quadsim hil --protocol betaflight end to end, against a fake Betaflight peer written here
 * (loopback UDP, this process; quadsim a child): the packets a real Betaflight SITL build
 * exchanges (hil-protocols.md, measured on 301d01abc4), bounded in count and time, on ports
 * of its own (--ports) so that nothing else on the machine is disturbed.
 *   - real time: n fdm packets for n steps, spread over n / rate of wall time;
 *   - at rest on the ground: accelerometer (0, 0, -9.80665), gyro 0, the home fix;
 *   - throttle pulses lift the vehicle: altitude and the up velocity grow, the fix stays;
 *   - malformed and wrong-length packets are ignored and counted;
 *   - silence stops the motors after the ESC timeout (100 ms), and the log shows it;
 *   - the RC script arrives as written, at 50 Hz;
 *   - SIGINT ends the run cleanly: the log complete to the last step, the stats line;
 *   - the real-time loop: 2 s at 1 kHz, its overruns and jitter printed, loosely bounded;
 *   - every bad flag and RC line: exit 2, one line, nothing written.
 */
#include "hil_harness.h"

#include "hal/bridge_betaflight.h"

static char p_rc[400], p_rc_bad[400], p_log[400];

/* What the peer saw of one run. */
typedef struct peer_log {
    int fdm, rc;
    hal_bf_fdm first, last, at_half;
    double t_first, t_last;        /* wall clock of the first and last fdm */
    uint16_t rc_ch[HAL_BF_RC_CHANNELS]; /* the last RC frame */
    double rc_ts_first, rc_ts_last;
    int rc_mismatch;
} peer_log;

/* Which pulses the peer answers each fdm with, by the fdm's count. */
typedef float (*pulse_fn)(int fdm_count);

static float pulse_idle(int n)
{
    (void)n;
    return 1000.0f;
}

static float pulse_climb(int n)
{
    return n < 100 ? 1000.0f : 1700.0f;
}

/* 1700 us for 300 packets, then silence. */
static float pulse_then_silence(int n)
{
    return n < 300 ? 1700.0f : -1.0f;
}

/* The RC script this test writes (p_rc), as the peer checks it: the line in force at t. */
typedef struct posix_rc_like {
    int lines;
    double t[4];
    uint16_t ch[4][6];
} posix_rc_like;

static const posix_rc_like rc_script = {
    3,
    { 0.0, 0.3, 0.6, 0 },
    { { 1500, 1500, 1000, 1500, 1000, 2000 },
      { 1500, 1500, 1000, 1500, 2000, 2000 },
      { 1600, 1400, 1300, 1550, 2000, 1000 } },
};

/*
 * Run quadsim hil with args and play Betaflight on ports base..base+3 until it exits
 * (at most timeout_s): answer each fdm with one servo_packet_raw of pulse(n) us (none when
 * negative); with bad, send a 67-byte packet and one with a NaN pulse first. sigint_after_s
 * > 0: SIGINT then. rc_want: check each RC frame against it. Returns the exit status, the
 * child's stderr in *err (caller frees).
 */
static int fly(const char *const *args, uint16_t base, pulse_fn pulse, bool bad,
               double sigint_after_s, double timeout_s, peer_log *pl, char **err,
               const posix_rc_like *rc_want)
{
    memset(pl, 0, sizeof *pl);
    *err = NULL;
    const int fdm = udp_bind((uint16_t)(base + 2)), rcfd = udp_bind((uint16_t)(base + 3));
    const int tx = socket(AF_INET, SOCK_DGRAM, 0);
    if (fdm < 0 || rcfd < 0 || tx < 0) {
        fprintf(stderr, "  cannot bind the peer's ports %u, %u\n", base + 2u, base + 3u);
        return -2;
    }
    int cerr = 0;
    const pid_t pid = spawn_q(args, NULL, NULL, NULL, &cerr);
    if (pid < 0)
        return -2;
    const double t0 = now_s();
    bool signalled = false, sent_bad = false;
    int status = -1;
    for (;;) {
        struct pollfd p[2] = { { .fd = fdm, .events = POLLIN }, { .fd = rcfd, .events = POLLIN } };
        (void)poll(p, 2, 5);
        uint8_t buf[256];
        ssize_t n;
        while ((n = recv(fdm, buf, sizeof buf, MSG_DONTWAIT)) >= 0) {
            hal_bf_fdm f;
            if (hal_bf_fdm_decode(buf, (size_t)n, &f) != QS_OK)
                continue;
            const double t = now_s();
            if (pl->fdm == 0) {
                pl->first = f;
                pl->t_first = t;
            }
            pl->last = f;
            pl->t_last = t;
            pl->fdm++;
            if (bad && !sent_bad) {
                uint8_t junk[67] = { 4 };
                udp_send(tx, base, junk, sizeof junk);
                float nan_pw[HAL_BF_PWM_CHANNELS] = { NAN, 1000, 1000, 1000 };
                uint8_t raw[HAL_BF_SERVO_RAW_BYTES];
                (void)hal_bf_servo_raw_encode(4, nan_pw, raw);
                udp_send(tx, base, raw, sizeof raw);
                sent_bad = true;
            }
            const float pw = pulse(pl->fdm);
            if (pw >= 0) {
                float pwm[HAL_BF_PWM_CHANNELS] = { pw, pw, pw, pw };
                uint8_t raw[HAL_BF_SERVO_RAW_BYTES];
                (void)hal_bf_servo_raw_encode(4, pwm, raw);
                udp_send(tx, base, raw, sizeof raw);
            }
        }
        while ((n = recv(rcfd, buf, sizeof buf, MSG_DONTWAIT)) >= 0) {
            double ts;
            if (hal_bf_rc_decode(buf, (size_t)n, &ts, pl->rc_ch) != QS_OK)
                continue;
            if (pl->rc == 0)
                pl->rc_ts_first = ts;
            pl->rc_ts_last = ts;
            pl->rc++;
            if (rc_want != NULL) {
                /* The line in force at the frame's time, or the one just before (a frame
                   sent on a line's boundary step). */
                int k = 0;
                for (int i = 0; i < rc_want->lines; i++)
                    if (rc_want->t[i] <= ts + 1e-9)
                        k = i;
                bool same = true, prev = k > 0;
                for (int c = 0; c < 6; c++) {
                    same = same && pl->rc_ch[c] == rc_want->ch[k][c];
                    prev = prev && pl->rc_ch[c] == rc_want->ch[k - 1 >= 0 ? k - 1 : 0][c];
                }
                for (int c = 6; c < HAL_BF_RC_CHANNELS; c++)
                    same = same && pl->rc_ch[c] == 1000;
                pl->rc_mismatch += !(same || prev);
            }
        }
        if (sigint_after_s > 0 && !signalled && now_s() - t0 > sigint_after_s) {
            (void)kill(pid, SIGINT);
            signalled = true;
        }
        int st;
        if (waitpid(pid, &st, WNOHANG) == pid) {
            status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
            break;
        }
        if (now_s() - t0 > timeout_s) {
            fprintf(stderr, "  hil still running after %.0f s: killed\n", timeout_s);
            (void)kill(pid, SIGKILL);
            (void)waitpid(pid, NULL, 0);
            break;
        }
    }
    close(fdm);
    close(rcfd);
    close(tx);
    size_t len;
    *err = read_all(cap_err, &len);
    return status;
}

/* The stats line of stderr (a note may come before it), or NULL. */
static const char *stats_line(const char *err)
{
    const char *p = err != NULL ? strstr(err, " steps, ") : NULL;
    if (p == NULL)
        return NULL;
    while (p > err && p[-1] != '\n')
        p--;
    return p;
}

/* A number after key in the stats line, or -1. */
static double stat_of(const char *err, const char *key)
{
    const char *line = stats_line(err);
    const char *p = line != NULL ? strstr(line, key) : NULL;
    return p != NULL ? strtod(p + strlen(key), NULL) : -1.0;
}

static void test_rest_and_timing(void)
{
    peer_log pl;
    char *err;
    const int st = fly(ARGS("hil", "--protocol", "betaflight", "--ports", "19101", "--duration",
                            "1"),
                       19101, pulse_idle, false, 0, 10, &pl, &err, NULL);
    QS_CHECK_INT(st, 0);
    printf("  1 s at 1 kHz: %d fdm packets over %.4f s of wall time; stats: %s", pl.fdm,
           pl.t_last - pl.t_first, err != NULL ? err : "(none)\n");
    /* Step 0 and 1000 steps: 1001 packets, 1 s apart at the ends (loopback: none lost). */
    QS_CHECK_INT(pl.fdm, 1001);
    QS_CHECK(fabs(pl.t_last - pl.t_first - 1.0) < 0.05);
    QS_CHECK(fabs(pl.last.timestamp_s - pl.first.timestamp_s - 1.0) < 0.05);
    /* quad-5inch at rest on the ground: Betaflight's level, still vehicle. */
    const double tol = scalar_float ? 1e-5 : 1e-9; /* float: g's rounding in the rest */
    for (int i = 0; i < 3; i++) {
        QS_CHECK_NEAR(pl.first.accel_m_s2[i], i == 2 ? -G0 : 0.0, tol);
        QS_CHECK_NEAR(pl.last.accel_m_s2[i], i == 2 ? -G0 : 0.0, tol);
        QS_CHECK_NEAR(pl.last.gyro_rad_s[i], 0.0, tol);
    }
    QS_CHECK(pl.first.position[0] == 8.545594 && pl.first.position[1] == 47.397742);
    QS_CHECK(pl.first.quat[0] == 1.0);
    /* One answer per fdm but the last; an answer that arrives after the step that would
       have read it superseded (counted late) or after the run ended is not counted: a
       scheduling hiccup on a shared machine may leave a few. */
    const double in = stat_of(err, "packets in ");
    QS_CHECK(in >= 990 && in <= 1000);
    QS_CHECK(stat_of(err, " malformed ") == 0);
    /* The stats line (after a note, where SCHED_FIFO or mlockall is refused). */
    QS_CHECK(err != NULL && strstr(err, "quadsim hil: 1000 steps, ") != NULL);
    free(err);
}

static void test_climb_and_bad_packets(void)
{
    peer_log pl;
    char *err;
    const int st = fly(ARGS("hil", "--protocol", "betaflight", "--ports", "19111", "--duration",
                            "1.5", "--log", p_log),
                       19111, pulse_climb, true, 0, 10, &pl, &err, NULL);
    QS_CHECK_INT(st, 0);
    printf("  1700 us from 0.1 s: altitude %+.3f m, up %.3f m/s at 1.5 s, fix moved (%.2g, %.2g) "
           "deg; %s", pl.last.position[2] - pl.first.position[2], pl.last.velocity_m_s[2],
           pl.last.position[0] - pl.first.position[0], pl.last.position[1] - pl.first.position[1],
           err != NULL ? err : "\n");
    QS_CHECK(pl.last.position[2] - pl.first.position[2] > 1.0);
    QS_CHECK(pl.last.velocity_m_s[2] > 1.0);
    QS_CHECK(fabs(pl.last.position[0] - pl.first.position[0]) < 1e-9);
    QS_CHECK(fabs(pl.last.position[1] - pl.first.position[1]) < 1e-9);
    QS_CHECK(fabs(pl.last.velocity_m_s[0]) < 1e-6 && fabs(pl.last.velocity_m_s[1]) < 1e-6);
    /* The airborne accelerometer: thrust along body z, sent negated (below -g climbing). */
    QS_CHECK(pl.last.accel_m_s2[2] < -G0);
    QS_CHECK(stat_of(err, " malformed ") == 2);
    /* The log: run's rigid header plus the ESC columns, one row per step, complete. */
    size_t len;
    char *log = read_all(p_log, &len);
    QS_CHECK(log != NULL && len > 0 && log[len - 1] == '\n');
    if (log != NULL) {
        QS_CHECK(strncmp(log, hil_log_header, strlen(hil_log_header)) == 0);
        QS_CHECK_INT(count_char(log, len, '\n'), 1 + 1501);
        /* The last row's ESC columns: 1700 us as received. */
        const char *last = log + len - 2;
        while (last > log && *last != '\n')
            last--;
        QS_CHECK(strstr(last, ",1700,1700,1700,1700\n") != NULL);
    }
    free(log);
    free(err);
}

static void test_silence(void)
{
    peer_log pl;
    char *err;
    const int st = fly(ARGS("hil", "--protocol", "betaflight", "--ports", "19121", "--duration",
                            "0.8", "--log", p_log),
                       19121, pulse_then_silence, false, 0, 10, &pl, &err, NULL);
    QS_CHECK_INT(st, 0);
    printf("  silence after 0.3 s: %s", err != NULL ? err : "\n");
    QS_CHECK(err != NULL && strstr(err, "ESC 1 lost its signal 1 times") != NULL);
    QS_CHECK(err != NULL && strstr(err, "ESC 4 lost its signal 1 times") != NULL);
    /* In the log: omega1 (column 18) spins at first, and is stopped and falling by the end
       (the 100 ms timeout, then the motor lag); esc1_us holds the last pulse received. */
    size_t len;
    char *log = read_all(p_log, &len);
    if (log != NULL) {
        csv c = csv_parse(log, len);
        QS_CHECK(c.header_ok && c.well_formed);
        if (c.rows > 700) {
            printf("  omega1 at 0.3 s %.1f, at 0.8 s %.1f rad/s\n", at(&c, 300, 17),
                   at(&c, c.rows - 1, 17));
            QS_CHECK(at(&c, 300, 17) > 1000);
            QS_CHECK(at(&c, c.rows - 1, 17) < 0.5 * at(&c, 300, 17));
        } else {
            QS_FAIL("the silence run's log is short");
        }
        csv_free(&c);
    }
    free(log);
    free(err);
}

static void test_rc_and_sigint(void)
{
    peer_log pl;
    char *err;
    const int st = fly(ARGS("hil", "--protocol", "betaflight", "--ports", "19131", "--rc", p_rc,
                            "--log", p_log),
                       19131, pulse_idle, false, 1.0, 10, &pl, &err, &rc_script);
    printf("  RC: %d frames over %.3f s (50 Hz), %d not as the script; SIGINT: status %d, %s",
           pl.rc, pl.rc_ts_last - pl.rc_ts_first, pl.rc_mismatch, st, err != NULL ? err : "\n");
    QS_CHECK_INT(st, 0);
    QS_CHECK(pl.rc >= 40 && pl.rc <= 60);
    QS_CHECK_INT(pl.rc_mismatch, 0);
    for (int c = 0; c < 6; c++)
        QS_CHECK_INT(pl.rc_ch[c], rc_script.ch[2][c]);
    /* The log holds every step the stats line counts, the last row whole. */
    const double steps = stat_of(err, "quadsim hil: ");
    size_t len;
    char *log = read_all(p_log, &len);
    QS_CHECK(log != NULL && len > 0 && log[len - 1] == '\n');
    if (log != NULL)
        QS_CHECK_INT(count_char(log, len, '\n'), 1 + (size_t)steps + 1);
    free(log);
    free(err);
}

/* 2 s at 1 kHz with nobody listening: the loop's figures printed (the README's benchmark
   gives their medians), its counters checked for sense: at most half the steps overrun and
   the median wake within 1 ms of its deadline. */
static void test_realtime_loop(void)
{
    peer_log pl;
    char *err;
    const int st = fly(ARGS("hil", "--protocol", "betaflight", "--ports", "19141", "--duration",
                            "2"),
                       19141, pulse_idle, false, 0, 10, &pl, &err, NULL);
    QS_CHECK_INT(st, 0);
    const double overruns = stat_of(err, " steps, "), p50 = stat_of(err, "p50 ");
    printf("  real-time loop, 2 s at 1 kHz: %.0f overruns, p50 %.0f us, p99 %.0f us, max %.0f us\n",
           overruns, p50, stat_of(err, "p99 "), stat_of(err, "max "));
    /* The figures are a benchmark (README), not a pass mark: on a shared virtual machine a
       hiccup costs tens of overruns at once. What must hold: the counters are there and
       sane, and the loop kept its schedule on the whole (most steps on time). */
    QS_CHECK(overruns >= 0 && overruns <= 1000);
    QS_CHECK(p50 >= 0 && p50 <= 1000);
    free(err);
}

/* --lockstep: one step per servo packet, simulated timestamps (k dt exactly), as fast as the
   peer answers; the round trips per second are printed (a benchmark, not a bound). */
static void test_lockstep(void)
{
    peer_log pl;
    char *err;
    const double t0 = now_s();
    const int st = fly(ARGS("hil", "--protocol", "betaflight", "--ports", "19151", "--duration",
                            "2", "--lockstep"),
                       19151, pulse_climb, false, 0, 20, &pl, &err, NULL);
    const double wall = now_s() - t0;
    QS_CHECK_INT(st, 0);
    printf("  lockstep: %d fdm packets, last timestamp %.6f s, %.0f round trips/s (wall %.3f s)\n",
           pl.fdm, pl.last.timestamp_s, (pl.fdm - 1) / wall, wall);
    QS_CHECK_INT(pl.fdm, 2001);
    QS_CHECK(pl.first.timestamp_s == 0.0 && pl.last.timestamp_s == 2.0);
    QS_CHECK(pl.last.position[2] - pl.first.position[2] > 1.0); /* it flew the pulses */
    free(err);
}

/*
 * Betaflight's commands through the whole path (its motor order and props-in spins, the ESCs,
 * the motor map, the rotor table): its mixer's outputs for roll right, pitch forward and
 * yaw right (QUADX, motors 1 rear-right CW, 2 front-right CCW, 3 rear-left CCW, 4 front-left
 * CW): roll right raises the left pair (3, 4), pitch forward (nose down) the rear pair (1, 3),
 * yaw right (clockwise from above) the counter-clockwise pair (2, 3), whose drag torque turns
 * the body the other way. In lockstep: 1 s of a climb off the ground, then 0.1 s of the
 * command (+-10 us about 1450 us). Expected body rates in the model's frames (FLU): p > 0
 * (rolling right side down), q > 0 (nose down), r < 0 (clockwise), each alone.
 */
static void test_command_directions(void)
{
    static const int raise[3][2] = { { 3, 4 }, { 1, 3 }, { 2, 3 } };
    static const char *const names[3] = { "roll right", "pitch forward", "yaw right" };
    for (int axis = 0; axis < 3; axis++) {
        /* The peer's pulses: 1700 us for 1 s (off the ground), then 1450 +- 10 us. */
        const uint16_t base = (uint16_t)(19161 + 4 * axis);
        const int fdm = udp_bind((uint16_t)(base + 2)), tx = socket(AF_INET, SOCK_DGRAM, 0);
        QS_CHECK(fdm >= 0 && tx >= 0);
        char b[16];
        snprintf(b, sizeof b, "%u", (unsigned)base);
        int cerr = 0;
        const pid_t pid = spawn_q(ARGS("hil", "--protocol", "betaflight", "--ports", b,
                                       "--duration", "1.1", "--lockstep", "--log", p_log),
                                  NULL, NULL, NULL, &cerr);
        QS_CHECK(pid > 0);
        int n = 0;
        const double t0 = now_s();
        while (n < 1101 && now_s() - t0 < 20) {
            struct pollfd p = { .fd = fdm, .events = POLLIN };
            if (poll(&p, 1, 100) <= 0)
                continue;
            uint8_t buf[256];
            if (recv(fdm, buf, sizeof buf, 0) != HAL_BF_FDM_BYTES)
                continue;
            n++;
            float pwm[HAL_BF_PWM_CHANNELS] = { 0 };
            for (int m = 0; m < 4; m++) {
                const bool up = m + 1 == raise[axis][0] || m + 1 == raise[axis][1];
                pwm[m] = n <= 1000 ? 1700.0f : up ? 1460.0f : 1440.0f;
            }
            uint8_t raw[HAL_BF_SERVO_RAW_BYTES];
            (void)hal_bf_servo_raw_encode(4, pwm, raw);
            udp_send(tx, base, raw, sizeof raw);
        }
        QS_CHECK(wait_q(pid, 10) == 0);
        close(fdm);
        close(tx);
        csv c = csv_file(p_log);
        QS_CHECK(c.rows == 1101);
        if (c.rows == 1101) {
            const double d[3] = { at(&c, 1100, 14), at(&c, 1100, 15), at(&c, 1100, 16) };
            printf("  Betaflight's %s: after 0.1 s p %+.4f q %+.4f r %+.4f rad/s\n", names[axis],
                   d[0], d[1], d[2]);
            QS_CHECK(axis == 2 ? d[2] < -0.01 : d[axis] > 0.01);
            for (int k = 0; k < 3; k++)
                if (k != axis)
                    QS_CHECK(fabs(d[k]) < 0.01 * fabs(d[axis]));
        }
        csv_free(&c);
    }
}

static void test_bad_input(void)
{
    ERR(ARGS("hil"), "give --protocol betaflight");
    ERR(ARGS("hil", "--protocol", "mavlink"), "unknown protocol 'mavlink'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--frame", "paper"), "--frame paper");
    ERR(ARGS("hil", "--protocol", "betaflight", "--esc", "dshot600"), "choose a pulse protocol");
    ERR(ARGS("hil", "--protocol", "betaflight", "--esc", "pwn"), "unknown ESC protocol 'pwn'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--rate", "0"), "--rate: '0'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--rate", "9000"), "--rate: '9000'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--rate", "7"), "--rate 7: the step");
    ERR(ARGS("hil", "--protocol", "betaflight", "--duration", "-1"), "--duration: '-1'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--duration", "0.0005"), "--duration");
    ERR(ARGS("hil", "--protocol", "betaflight", "--ports", "0"), "--ports: '0'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--bind", "localhost"), "localhost: not an IPv4");
    ERR(ARGS("hil", "--protocol", "betaflight", "--seed", "x"), "--seed: 'x'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--preset", "nope"), "'nope'");
    ERR(ARGS("hil", "--protocol", "betaflight", "--rc", p_rc_bad), ":3:", "channel 3");
    static const struct { const char *text, *want; } bad_rc[] = {
        { "0 1500 1500 1000\n", "3 channels; give at least" },
        { "1 1500 1500 1000 1500\n0.5 1500 1500 1000 1500\n", "is not after the previous" },
        { "0 1500 x 1000 1500\n", "'x' is not a finite number" },
        { "-1 1500 1500 1000 1500\n", "is negative" },
        { "0 1500 1500 1000 1500.5\n", "channel 4" },
        { "# nothing\n", "no RC lines" },
        { "0 1500 1500 1000 1500 1 2 3 4 5 6 7 8 9 10 11 12 13\n", "channel 5" },
    };
    for (size_t i = 0; i < sizeof bad_rc / sizeof bad_rc[0]; i++) {
        QS_CHECK(write_str(p_rc_bad, bad_rc[i].text));
        ERR(ARGS("hil", "--protocol", "betaflight", "--rc", p_rc_bad), bad_rc[i].want);
    }
    ERR(ARGS("hil", "--protocol", "betaflight", "--rc", "no-such.rc"), "no-such.rc");
    ERR(ARGS("hil", "--protocol", "betaflight", "--bogus"), "--bogus");
}

int main(int argc, char **argv)
{
    if (!hil_test_setup(argc, argv, "test_cli_hil", "cli_hil_XXXXXX"))
        return argc < 2 ? 2 : qs_test_finish("test_cli_hil");
    snprintf(p_rc, sizeof p_rc, "%s/fly.rc", scratch);
    snprintf(p_rc_bad, sizeof p_rc_bad, "%s/bad.rc", scratch);
    snprintf(p_log, sizeof p_log, "%s/hil.csv", scratch);
    QS_CHECK(write_str(p_rc, "# roll pitch throttle yaw AUX1 AUX2\n"
                             "0.0 1500 1500 1000 1500 1000 2000\n"
                             "0.3 1500 1500 1000 1500 2000 2000\n"
                             "0.6 1600 1400 1300 1550 2000 1000\n"));
    QS_CHECK(write_str(p_rc_bad, "0 1500 1500 1000 1500\n1 1500 1500 1000 1500\n"
                                 "2 1500 1500 99999 1500\n"));
    test_bad_input();
    test_rest_and_timing();
    test_climb_and_bad_packets();
    test_silence();
    test_rc_and_sigint();
    test_realtime_loop();
    test_lockstep();
    test_command_directions();
    scratch_teardown(ARGS("fly.rc", "bad.rc", "hil.csv"));
    return qs_test_finish("test_cli_hil");
}
