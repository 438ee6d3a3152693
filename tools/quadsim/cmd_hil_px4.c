/*
 * quadsim hil --protocol px4: PX4 over MAVLink 2 (codec: hal/bridge_px4.h).
 *
 * SITL (TCP, lockstep): quadsim listens on ADDR:4560, PX4 connects. Each exchange is 4 ms
 * of simulated time (PX4's lockstep stalls at finer steps, hil-protocols.md): the physics
 * takes rate / 250 steps with the motor commands in force, then sends HIL_SENSOR stamped
 * with the simulated time (every exchange), HIL_GPS (every 100 ms), HIL_STATE_QUATERNION
 * (every 20 ms) and a HEARTBEAT (every 1 s), and waits for PX4's HIL_ACTUATOR_CONTROLS.
 * PX4's clock is the simulated one: a run goes as fast as the two programs do.
 *
 * HITL (--serial DEVICE, a board with SYS_HITL = 1): the same messages on the serial port,
 * in real time: the board keeps its own clock, so the exchange runs every 4 ms of wall
 * time with the latest commands, never waiting for them.
 *
 * Motor commands: controls[0..3] (0..1, PX4's quad_x order) as pulses 1000 + 1000 u us
 * into the HAL's ESCs (PWM), through the px4-quadx motor map; a value outside 0..1 is
 * clamped and counted, a NaN taken as no pulse. A message is the ESCs' pulse: without one
 * for the ESC timeout (100 ms) the motors stop.
 *
 * PX4 marks a sensor stale after 100 identical readings, so the noise is on: a parameter
 * set without noise gets the defaults below (seeded by --seed), and one without a
 * magnetic field of its own (none, or the presets' generic one) the field PX4's own world
 * magnetic model gives at the default home.
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "hal/bridge_px4.h"
#include "hal/geodetic.h"
#include "hal/loop.h"
#include "hil.h"
#include "posix/rt_clock.h"
#include "posix/sim_platform.h"
#include "posix/stream.h"

#define EXCHANGE_HZ 250u
#define GPS_EVERY 25u   /* exchanges: 10 Hz */
#define TRUTH_EVERY 5u  /* exchanges: 50 Hz */
#define BEAT_EVERY 250u /* exchanges: 1 Hz */
#define SYSID 1u
#define COMPID 51u
#define WRITE_WAIT_MS 50

/* The sensor noise PX4 is given when the parameter set has none (per sample, 1 sigma):
   about an MPU-6000 / MS5611 class board's. */
#define NOISE_GYRO_RAD_S 0.003
#define NOISE_ACCEL_M_S2 0.03
#define NOISE_BARO_PA 1.0
#define NOISE_MAG_T 5e-8
#define NOISE_GPS_POS_M 0.02
#define NOISE_GPS_ALT_M 0.03
#define NOISE_GPS_VEL_M_S 0.02

/* The Earth's field at the default home (47.397742 N, 8.545594 E) by PX4's own world
   magnetic model tables (src/lib/world_magnetic_model/geo_magnetic_tables.hpp at
   02e73e3b6f, WMM-2020 at 2024.41, bilinear on its 10 deg grid): PX4 checks the field's
   strength and inclination against them. */
#define HOME_MAG_STRENGTH_T 48238.7e-9
#define HOME_MAG_DECLINATION_DEG 3.40561
#define HOME_MAG_INCLINATION_DEG 63.15720

typedef struct px4_counters {
    uint64_t actuators, heartbeats, other; /* messages in */
    uint64_t out, dropped;                 /* messages out, and those not written */
    uint64_t clamped, nan_controls;        /* commands outside 0..1, NaN */
    uint64_t stale;                        /* lockstep: commands stamped before the last
                                              HIL_SENSOR (late) */
    uint64_t failsafes, steps_alone;
} px4_counters;

typedef struct px4_run {
    const hil_setup *su;
    qs_params p;           /* su->p with the noise and field PX4 needs */
    qs_vehicle v;
    qs_sensors sensors;
    hal_loop loop;
    hal_platform pf;
    hal_geo_home home;
    hal_px4_parser parser;
    int fd;                /* the stream to PX4 */
    bool serial;
    FILE *log;
    uint64_t rate_hz, sub; /* physics rate, steps per exchange */
    uint64_t exchanges;
    float u[4];            /* the commands in force (0..1) */
    bool fresh[4];         /* a message since the ESC last read channel i */
    bool got_actuator;     /* since the last HIL_SENSOR */
    bool armed_seen;
    uint8_t seq;
    uint8_t mode;          /* the last HIL_ACTUATOR_CONTROLS.mode */
    bool closed;           /* PX4 closed the connection */
    qs_scalar vel_prev_m_s[3];
    px4_counters count;
} px4_run;

static uint64_t time_us(const px4_run *r)
{
    return r->v.steps * (1000000u / r->rate_hz);
}

static uint32_t px4_micros(void *context)
{
    return (uint32_t)time_us(context);
}

static bool px4_read_input(void *context, unsigned ch, hal_input *out)
{
    px4_run *r = context;
    if (ch >= 4 || !r->fresh[ch] || isnan(r->u[ch]))
        return false;
    r->fresh[ch] = false;
    out->kind = HAL_INPUT_PULSE_US;
    out->pulse_us = (qs_scalar)(1000.0f + 1000.0f * r->u[ch]);
    return true;
}

static int px4_publish(void *context, const qs_vehicle *v)
{
    px4_run *r = context;
    qs_sensor_truth t;
    (void)qs_vehicle_truth(v, &t);
    if (r->sensors.realism)
        qs_sensors_update(&r->sensors, &t);
    double esc[4];
    for (int i = 0; i < 4; i++)
        esc[i] = 1000.0 + 1000.0 * (double)r->u[i];
    hil_log_row(r->log, v, &r->sensors, 1.0 / (double)r->rate_hz, esc);
    return 0;
}

static void send_frame(px4_run *r, const uint8_t *buf, size_t n)
{
    if (n == 0 || r->closed) {
        r->count.dropped++;
        return;
    }
    r->seq++;
    if (posix_stream_write(r->fd, buf, n, WRITE_WAIT_MS) == 0)
        r->count.out++;
    else
        r->count.dropped++;
}

static void send_heartbeat(px4_run *r)
{
    /* A simulator: MAV_TYPE_GENERIC, MAV_AUTOPILOT_INVALID, MAV_STATE_ACTIVE. */
    const hal_px4_heartbeat hb = { .custom_mode = 0, .type = 0, .autopilot = 8,
                                   .base_mode = 0, .system_status = 4,
                                   .mavlink_version = HAL_PX4_MAVLINK_VERSION };
    uint8_t b[HAL_PX4_FRAME_MAX];
    send_frame(r, b, hal_px4_encode_heartbeat(r->seq, SYSID, COMPID, &hb, b));
}

/* The ISA temperature at altitude (troposphere), deg C. */
static double isa_temperature_degc(double alt_m)
{
    return 15.0 - 0.0065 * alt_m;
}

/* HIL_SENSOR every exchange, HIL_GPS and HIL_STATE_QUATERNION at their rates. */
static void send_state(px4_run *r)
{
    qs_sensor_truth t;
    (void)qs_vehicle_truth(&r->v, &t);
    qs_sensor_sample s;
    qs_sensors_read(&r->sensors, &t, &s);
    const uint64_t us = time_us(r);
    uint8_t b[HAL_PX4_FRAME_MAX];
    /* The air's speed past the vehicle, for the differential pressure (not flagged as
       updated: a multicopter has no pitot) and the ground truth. */
    double a2 = 0;
    for (int i = 0; i < 3; i++) {
        const double va = (double)t.vel_m_s[i] - (double)r->v.wind.wind_w_m_s[i];
        a2 += va * va;
    }
    const double alt = r->home.alt_m + (double)t.pos_m[2];
    const double rho = 1.225 * (double)s.baro_pa / 101325.0 * 288.15 /
                       (273.15 + isa_temperature_degc(alt));
    hal_px4_hil_sensor hs;
    if (hal_px4_hil_sensor_from(&s, isa_temperature_degc(alt), 0.5 * rho * a2, us, 0, &hs) ==
        QS_OK)
        send_frame(r, b, hal_px4_encode_hil_sensor(r->seq, SYSID, COMPID, &hs, b));
    else
        r->count.dropped++;
    double lat, lon, alt_gps;
    const uint64_t k = r->exchanges - 1; /* the first exchange sends everything */
    if (k % GPS_EVERY == 0) {
        /* world x north, y west: east = -y */
        hal_geo_from_local(&r->home, (double)s.gps_pos_m[0], -(double)s.gps_pos_m[1],
                           (double)s.gps_pos_m[2], &lat, &lon, &alt_gps);
        const double eph = 100.0 * fmax(0.3, 3.0 * (double)r->p.gps_pos_noise_m);
        const double epv = 100.0 * fmax(0.4, 3.0 * (double)r->p.gps_alt_noise_m);
        hal_px4_hil_gps g;
        if (hal_px4_hil_gps_from(&s, lat, lon, alt_gps, (uint16_t)eph, (uint16_t)epv, 12, us, 0,
                                 &g) == QS_OK)
            send_frame(r, b, hal_px4_encode_hil_gps(r->seq, SYSID, COMPID, &g, b));
        else
            r->count.dropped++;
    }
    if (k % TRUTH_EVERY == 0) {
        const double dt = (double)TRUTH_EVERY / EXCHANGE_HZ;
        qs_scalar acc[3];
        for (int i = 0; i < 3; i++) {
            acc[i] = (qs_scalar)(((double)t.vel_m_s[i] - (double)r->vel_prev_m_s[i]) / dt);
            r->vel_prev_m_s[i] = t.vel_m_s[i];
        }
        hal_geo_from_local(&r->home, (double)t.pos_m[0], -(double)t.pos_m[1],
                           (double)t.pos_m[2], &lat, &lon, &alt_gps);
        hal_px4_hil_state_quaternion q;
        if (hal_px4_hil_state_from(&t, acc, sqrt(a2), lat, lon, alt_gps, us, &q) == QS_OK)
            send_frame(r, b, hal_px4_encode_hil_state_quaternion(r->seq, SYSID, COMPID, &q, b));
        else
            r->count.dropped++;
    }
    if (k % BEAT_EVERY == 0 && k > 0)
        send_heartbeat(r);
}

static void take_actuators(px4_run *r, const hal_px4_hil_actuator_controls *m)
{
    if (!r->serial && m->time_usec < time_us(r))
        r->count.stale++;
    for (int i = 0; i < 4; i++) {
        float u = m->controls[i];
        if (isnan(u)) {
            r->count.nan_controls++;
        } else if (u < 0.0f || u > 1.0f) {
            r->count.clamped++;
            u = u < 0.0f ? 0.0f : 1.0f;
        }
        r->u[i] = u;
        r->fresh[i] = true;
    }
    r->mode = m->mode;
    r->armed_seen = r->armed_seen || (m->mode & HAL_PX4_MODE_FLAG_ARMED) != 0;
    r->got_actuator = true;
    r->count.actuators++;
}

/* Read and handle what is waiting. */
static void poll_input(px4_run *r)
{
    uint8_t buf[4096];
    ssize_t n;
    while (!r->closed && (n = posix_stream_read(r->fd, buf, sizeof buf)) != 0) {
        if (n < 0) {
            r->closed = true;
            break;
        }
        const uint8_t *data = buf;
        size_t len = (size_t)n;
        hal_px4_frame f;
        while (hal_px4_parser_next(&r->parser, &data, &len, &f)) {
            hal_px4_hil_actuator_controls m;
            hal_px4_heartbeat hb;
            if (hal_px4_hil_actuator_controls_unpack(&f, &m) == QS_OK)
                take_actuators(r, &m);
            else if (hal_px4_heartbeat_unpack(&f, &hb) == QS_OK)
                r->count.heartbeats++;
            else
                r->count.other++;
        }
        if ((size_t)n < sizeof buf)
            break;
    }
}

/* The noise and the field PX4 needs, where the parameter set has none. */
static void px4_sensors(px4_run *r, bool say)
{
    qs_params *p = &r->p;
    bool noise = false;
    const struct {
        qs_scalar *key;
        double value;
    } defaults[] = {
        { &p->gyro_noise_rad_s, NOISE_GYRO_RAD_S }, { &p->accel_noise_m_s2, NOISE_ACCEL_M_S2 },
        { &p->baro_noise_pa, NOISE_BARO_PA },       { &p->mag_noise_t, NOISE_MAG_T },
        { &p->gps_pos_noise_m, NOISE_GPS_POS_M },   { &p->gps_alt_noise_m, NOISE_GPS_ALT_M },
        { &p->gps_vel_noise_m_s, NOISE_GPS_VEL_M_S },
    };
    for (size_t i = 0; i < sizeof defaults / sizeof defaults[0]; i++)
        if (*defaults[i].key == 0) {
            *defaults[i].key = (qs_scalar)defaults[i].value;
            noise = true;
        }
    if (noise && say)
        fprintf(stderr, "quadsim hil: note: PX4 drops sensors that repeat a value: the noise "
                        "the parameter set leaves at 0 is on (gyro %g rad/s, accel %g m/s^2, "
                        "baro %g Pa, mag %g T, GPS %g/%g m %g m/s)\n",
                (double)p->gyro_noise_rad_s, (double)p->accel_noise_m_s2,
                (double)p->baro_noise_pa, (double)p->mag_noise_t, (double)p->gps_pos_noise_m,
                (double)p->gps_alt_noise_m, (double)p->gps_vel_noise_m_s);
    /* The presets' generic field (50 uT, 60 deg down, no declination) or none: PX4 would
       find it off its own model by degrees. A field of the user's own is kept. */
    const bool generic = p->mag_strength_t == QS_K(5e-5) && p->mag_declination_rad == 0 &&
                         p->mag_inclination_rad == QS_K(1.0471975511965976);
    if (p->mag_strength_t == 0 || generic) {
        const double d = 3.14159265358979323846 / 180.0;
        p->mag_strength_t = (qs_scalar)HOME_MAG_STRENGTH_T;
        p->mag_declination_rad = (qs_scalar)(HOME_MAG_DECLINATION_DEG * d);
        p->mag_inclination_rad = (qs_scalar)(HOME_MAG_INCLINATION_DEG * d);
        if (say && (fabs(r->su->home[0] - 47.397742) > 1.0 ||
                    fabs(r->su->home[1] - 8.545594) > 1.0))
            fprintf(stderr, "quadsim hil: note: the magnetic field is the default home's "
                            "(Zurich); for --home %.6f,%.6f set mag_strength_t, "
                            "mag_declination_rad and mag_inclination_rad to its field\n",
                    r->su->home[0], r->su->home[1]);
    }
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One exchange: the steps, then the state out. Returns false on divergence. */
static bool exchange(px4_run *r)
{
    for (uint64_t k = 0; k < r->sub; k++)
        if (hal_loop_tick(&r->loop) == QS_ERR_DIVERGED)
            return false;
    r->exchanges++;
    r->got_actuator = false;
    send_state(r);
    return true;
}

static bool duration_done(const px4_run *r)
{
    return r->su->duration_s > 0 && (double)time_us(r) >= r->su->duration_s * 1e6 - 0.5;
}

/* Lockstep over TCP. Returns false on divergence. */
static bool run_lockstep(px4_run *r)
{
    /* PX4 answers only once its modules run, some exchanges after the first sensors: until
       its first HIL_ACTUATOR_CONTROLS the exchanges go in real time, without waiting. */
    const double t_boot = now_s();
    bool ok = true;
    uint64_t boot = 0;
    while (ok && !hil_stop_requested && !r->closed && !duration_done(r) &&
           r->count.actuators == 0) {
        const uint64_t due = 1 + (uint64_t)((now_s() - t_boot) * EXCHANGE_HZ);
        for (; ok && boot < due; boot++)
            ok = exchange(r);
        (void)posix_stream_wait(r->fd, 1);
        poll_input(r);
    }
    if (ok && r->count.actuators > 0)
        ok = exchange(r);
    double last = now_s();
    while (ok && !hil_stop_requested && !r->closed && !duration_done(r)) {
        poll_input(r);
        if (r->got_actuator) {
            ok = exchange(r);
            last = now_s();
            continue;
        }
        /* Silence: after the first command, past --failsafe, run on in real time. */
        if (r->su->failsafe_s > 0 && now_s() - last >= r->su->failsafe_s &&
            hil_motors_running(&r->loop)) {
            r->count.failsafes++;
            fprintf(stderr, "quadsim hil: no HIL_ACTUATOR_CONTROLS from PX4 for %.3g s at t = "
                            "%.3f s: running on without its commands\n",
                    r->su->failsafe_s, (double)time_us(r) * 1e-6);
            const double t0 = now_s();
            uint64_t done = 0;
            while (ok && !hil_stop_requested && !r->closed && !duration_done(r)) {
                poll_input(r);
                if (r->got_actuator)
                    break;
                const uint64_t due = (uint64_t)((now_s() - t0) * EXCHANGE_HZ);
                for (; ok && done < due; done++) {
                    ok = exchange(r);
                    r->count.steps_alone += r->sub;
                }
                (void)posix_stream_wait(r->fd, 1);
            }
            last = now_s();
            continue;
        }
        (void)posix_stream_wait(r->fd, 100);
    }
    return ok;
}

/* Real time over a serial port (HITL). Returns false on divergence. */
static bool run_realtime(px4_run *r)
{
    posix_rt rt;
    char note[POSIX_MSG_MAX];
    posix_rt_init(&rt, EXCHANGE_HZ, true, note);
    if (note[0] != '\0')
        fprintf(stderr, "quadsim hil: %s\n", note);
    bool ok = true;
    while (ok && !hil_stop_requested && !r->closed && !duration_done(r)) {
        posix_rt_wait(&rt);
        poll_input(r);
        ok = exchange(r);
    }
    return ok;
}

int hil_run_px4(const hil_setup *su)
{
    static px4_run r;
    memset(&r, 0, sizeof r);
    r.su = su;
    r.p = su->p;
    r.fd = -1;
    r.serial = su->serial != NULL;
    r.rate_hz = su->rate_hz;
    r.sub = su->rate_hz / EXCHANGE_HZ;
    r.pf = (hal_platform){ .context = &r, .micros = px4_micros, .read_input = px4_read_input,
                           .publish = px4_publish };
    hal_px4_parser_init(&r.parser);
    if (hal_geo_home_init(&r.home, su->home[0], su->home[1], su->home[2]) != QS_OK)
        return cli_fail(HIL_CMD, "--home: outside |lat| <= 85 deg");
    uint64_t baud = 921600;
    if (su->baud != NULL && (cli_parse_u64(su->baud, 1, 4000000, &baud) != 0 ||
                             !posix_serial_baud_ok((uint32_t)baud)))
        return cli_fail(HIL_CMD, "--baud: '%s' is not a serial rate (9600, 19200, 38400, "
                                 "57600, 115200, 230400, 460800, 500000, 576000, 921600, "
                                 "1000000, 1500000, 2000000, 3000000, 4000000)",
                        su->baud);
    if (su->baud != NULL && !r.serial)
        return cli_fail(HIL_CMD, "--baud is for --serial");
    /* The start checked before anything is opened, with the noise and field PX4 needs. */
    hil_setup s2 = *su;
    qs_params keep = r.p;
    px4_sensors(&r, false);
    s2.p = r.p;
    int rc = hil_vehicle_start(&s2, 1.0 / (double)r.rate_hz, &r.v, &r.sensors);
    if (rc != 0)
        return rc;
    r.p = keep;
    char msg[POSIX_MSG_MAX];
    int lfd = -1;
    if (r.serial) {
        r.fd = posix_serial_open(su->serial, (uint32_t)baud, msg);
        if (r.fd < 0)
            return cli_fail(HIL_CMD, "--serial %s", msg);
    } else if ((lfd = posix_tcp_listen(su->addr, su->port, msg)) < 0) {
        return cli_fail(HIL_CMD, "%s", msg);
    }
    px4_sensors(&r, true);
    if (hal_loop_init(&r.loop, &r.pf, &r.v, &r.p, &su->esc) != QS_OK) {
        posix_stream_close(r.serial ? r.fd : lfd);
        return cli_fail(HIL_CMD, "cannot set up the ESCs");
    }
    if (!r.serial) {
        fprintf(stderr, "quadsim hil: waiting for PX4 on TCP %s:%u\n", su->addr,
                (unsigned)su->port);
        while (!hil_stop_requested && r.fd == -1) {
            r.fd = posix_tcp_accept(lfd, 100, msg);
            if (r.fd == -2) {
                posix_stream_close(lfd);
                return cli_fail_runtime(HIL_CMD, "%s", msg);
            }
        }
        /* One session: PX4 never reconnects to a simulator that closed on it. */
        posix_stream_close(lfd);
        if (r.fd < 0) {
            fprintf(stderr, "quadsim hil: stopped before PX4 connected\n");
            return CLI_EXIT_OK;
        }
    }
    posix_out out;
    if ((rc = hil_log_open(su, &out, &r.log)) != 0) {
        posix_stream_close(r.fd);
        return rc;
    }
    (void)px4_publish(&r, &r.v); /* step 0 in the log */
    send_heartbeat(&r);
    const bool ok = r.serial ? run_realtime(&r) : run_lockstep(&r);
    posix_stream_close(r.fd);
    const px4_counters *k = &r.count;
    const hal_px4_parser *pa = &r.parser;
    fprintf(stderr,
            "quadsim hil: %" PRIu64 " steps (%" PRIu64 " exchanges), messages in %" PRIu64
            " (actuators %" PRIu64 " late %" PRIu64 " heartbeats %" PRIu64 " other %" PRIu64
            ") out %" PRIu64
            " dropped %" PRIu64 ", bad crc %" PRIu64 " unknown id %" PRIu64 " wrong length %" PRIu64
            " skipped bytes %" PRIu64 ", commands clamped %" PRIu64 " nan %" PRIu64
            ", failsafes %" PRIu64 " (%" PRIu64 " steps alone)\n",
            r.v.steps, r.exchanges, pa->frames_ok, k->actuators, k->stale, k->heartbeats,
            k->other, k->out,
            k->dropped, pa->bad_crc, pa->unknown_id, pa->wrong_length, pa->skipped_bytes,
            k->clamped, k->nan_controls, k->failsafes, k->steps_alone);
    if (r.closed)
        fprintf(stderr, "quadsim hil: PX4 closed the connection at t = %.3f s\n",
                (double)time_us(&r) * 1e-6);
    hil_note_signal_losses(r.loop.esc, &su->esc);
    if ((rc = hil_log_commit(su, &out)) != 0)
        return rc;
    if (!ok) {
        fprintf(stderr, "quadsim hil: the state diverged at step %" PRIu64 "\n",
                r.v.guard.step);
        return CLI_EXIT_DIVERGED;
    }
    return CLI_EXIT_OK;
}
