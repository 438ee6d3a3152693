/*
 * What the `quadsim hil` tests share (test_cli_hil, test_cli_hil_ardupilot,
 * test_cli_hil_px4), on top of cli_harness.h: the log's header, loopback sockets, the wall
 * clock, the child's exit status and stderr, and the test's setup. Included by exactly one
 * translation unit per test.
 */
#ifndef HIL_HARNESS_H
#define HIL_HARNESS_H

#include "cli_harness.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#define G0 9.80665

/* The log's header: run's rigid-model header, then the four ESC inputs as received (every
   protocol's log). */
static const char hil_log_header[] =
    "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,phi_rad,theta_rad,psi_rad,p_rad_s,q_rad_s,"
    "r_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s,acc_x_m_s2,acc_y_m_s2,"
    "acc_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,baro_pa,mag_x_t,mag_y_t,mag_z_t,"
    "gps_x_m,gps_y_m,gps_z_m,gps_vx_m_s,gps_vy_m_s,gps_vz_m_s,wind_x_m_s,wind_y_m_s,wind_z_m_s,"
    "battery_v,battery_a,esc1_us,esc2_us,esc3_us,esc4_us\n";

static inline struct sockaddr_in loopback(uint16_t port)
{
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons(port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return sa;
}

/* A UDP socket bound to 127.0.0.1:port (0: an ephemeral port), or -1. */
static inline int udp_bind(uint16_t port)
{
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    const struct sockaddr_in sa = loopback(port);
    if (fd < 0 || bind(fd, (const struct sockaddr *)&sa, sizeof sa) != 0) {
        if (fd >= 0)
            close(fd);
        return -1;
    }
    return fd;
}

static inline void udp_send(int fd, uint16_t port, const void *buf, size_t n)
{
    const struct sockaddr_in sa = loopback(port);
    (void)sendto(fd, buf, n, 0, (const struct sockaddr *)&sa, sizeof sa);
}

static inline double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The exit status of a wait status, -1 when the child did not exit normally. */
static inline int exit_status(int st)
{
    return st >= 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The last child's stderr (the caller frees). */
static inline char *stderr_text(void)
{
    size_t len;
    char *e = read_all(cap_err, &len);
    return e != NULL ? e : strdup("");
}

/* A log file parsed (csv_parse copies the text: nothing else to free but the csv). */
static inline csv csv_file(const char *path)
{
    size_t len;
    char *text = read_all(path, &len);
    csv c = csv_parse(text != NULL ? text : "", text != NULL ? len : 0);
    free(text);
    return c;
}

/* The lockstep bridges' failsafe, as the child's stderr tells it: its own first line, one
   failsafe counted, ESC 1's signal lost once. */
static inline void check_failsafe_notes(const char *silence_line)
{
    char *e = stderr_text();
    QS_CHECK(strstr(e, silence_line) != NULL);
    QS_CHECK(strstr(e, "failsafes 1") != NULL);
    QS_CHECK(strstr(e, "ESC 1 lost its signal 1 times") != NULL);
    free(e);
}

/* The test's start: quadsim from argv[1], a scratch directory from tmpl. false (after
   printing why) when the test cannot run. */
static inline bool hil_test_setup(int argc, char **argv, const char *name, const char *tmpl)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s PATH_TO_QUADSIM\n", name);
        return false;
    }
    quadsim = argv[1];
    csv_want_header = hil_log_header;
    if (!scratch_setup(tmpl)) {
        QS_FAIL("setup of the scratch directory");
        return false;
    }
    probe_scalar();
    return true;
}

#endif /* HIL_HARNESS_H */
