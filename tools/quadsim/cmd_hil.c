/* quadsim hil: a flight stack's simulator protocol against the rigid model. */
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hal/bridge_betaflight.h"
#include "hil.h"
#include "hal/esc.h"
#include "hal/loop.h"
#include "posix/hil_betaflight.h"
#include "posix/out_file.h"
#include "posix/rc_file.h"
#include "posix/rt_clock.h"
#include "posix/sim_platform.h"

/* In two pieces: one literal would pass C99's 4095 characters. */
static const char help_usage[] =
    "usage: quadsim hil --protocol betaflight [--preset NAME | --params FILE]\n"
    "                   [--frame betaflight-quadx] [--esc PROTOCOL] [--rate HZ] [--duration S]\n"
    "                   [--rc FILE] [--log FILE] [--bind ADDR] [--seed N] [--ports BASE]\n"
    "                   [--lockstep]\n"
    "       quadsim hil --protocol ardupilot-json [--preset NAME | --params FILE]\n"
    "                   [--frame ardupilot-quadx] [--esc PROTOCOL] [--duration S] [--log FILE]\n"
    "                   [--bind ADDR] [--seed N] [--port N] [--failsafe S] [--ic NAME=V,...]\n"
    "       quadsim hil --protocol px4 [--preset NAME | --params FILE] [--frame px4-quadx]\n"
    "                   [--duration S] [--log FILE] [--bind ADDR] [--seed N] [--port N]\n"
    "                   [--serial DEVICE --baud N] [--home LAT,LON,ALT] [--failsafe S]\n"
    "                   [--ic NAME=V,...]\n"
    "\n"
    ;
static const char help_options[] =
    "Fly the rigid model against a flight stack's simulator protocol, with the HAL's ESC\n"
    "and motor map between its motor outputs and the rotors (README \"Fly Betaflight SITL\n"
    "against it\", \"Fly ArduPilot SITL against it\", \"Fly PX4 against it\").\n"
    "\n"
    "  --protocol betaflight  Betaflight SITL, real time: fdm_packet to BASE+2 (9003) every\n"
    "                        step, servo_packet_raw (us) from BASE (9001) and servo_packet\n"
    "                        (0..1) from BASE+1 (9002), rc_packet to BASE+3 (9004)\n"
    "  --protocol ardupilot-json  ArduPilot's JSON backend, lockstep: servo packets in on UDP\n"
    "                        9002, one step of 1 / frame_rate s per new frame, one JSON line\n"
    "                        back to the sender (default preset iris)\n"
    "  --protocol px4        PX4 over MAVLink 2, lockstep: PX4 connects to TCP 4560 (or a\n"
    "                        board on --serial); HIL_SENSOR every 4 ms exchange, HIL_GPS at\n"
    "                        10 Hz, one HIL_ACTUATOR_CONTROLS back (default preset x500)\n"
    "  --preset NAME         vehicle (default quad-5inch, iris, x500 as above); --params FILE\n"
    "                        over it\n"
    "  --frame NAME          the stack's motor order: betaflight-quadx, ardupilot-quadx,\n"
    "                        px4-quadx (each protocol takes its own, the default)\n"
    "  --esc PROTOCOL        how pulse widths are decoded (default pwm, 1000-2000 us)\n"
    "  --rate HZ             betaflight: physics and packet rate, 1..8000 (default 1000);\n"
    "                        px4: physics rate, 250..8000 dividing 4 ms (default 1000)\n"
    "  --duration S          simulated time, then a clean exit (default: until SIGINT/SIGTERM)\n"
    "  --rc FILE             betaflight: RC script sent at 50 Hz: lines 'TIME CH1 ... CHn'\n"
    "                        (us, roll pitch throttle yaw AUX1 ...), each holding until the next\n"
    "  --log FILE            CSV, one row per step: run's rigid header, then esc1_us..esc4_us\n"
    "  --bind ADDR           the address to bind (and betaflight: to send to; default 127.0.0.1)\n"
    "  --seed N              seed of the sensor noise and the turbulence (default 0)\n"
    "  --ports BASE          betaflight: the four ports BASE..BASE+3 (default 9001)\n"
    "  --port N              ardupilot-json: the UDP port (default 9002); px4: the TCP port\n"
    "                        (default 4560)\n"
    "  --lockstep            betaflight: one step per servo packet, as fast as the peer goes,\n"
    "                        simulated timestamps (Betaflight's SITL needs real time)\n"
    "  --failsafe S          lockstep: after S s of silence from the stack (wall clock;\n"
    "                        default 2, 0 never) with a motor turning, run on in real time\n"
    "                        without its outputs, as a vehicle whose controller died: the\n"
    "                        ESCs time out, the motors stop; the next packet resumes the\n"
    "                        lockstep\n"
    "  --serial DEVICE       px4: PX4 HITL on a board, over its serial port (raw, 8N1), in\n"
    "                        real time; --baud N its rate (default 921600)\n"
    "  --ic NAME=V[,...]     the start, as quadsim run's rigid --ic (x, y, z, vx, ..., phi,\n"
    "                        theta, psi, p, q, r, omega1..4); without z at rest on the ground\n"
    "  --home LAT,LON,ALT    px4: home of the GPS (deg, deg, m; default 47.397742,8.545594 and\n"
    "                        the parameter set's baro_alt0_m); betaflight: its GPS's origin\n"
    "\n"
    "On exit one line on stderr: steps and packet counters (betaflight also the period\n"
    "jitter). Exit status: 0 ok, 1 I/O failure, 2 bad input, 3 diverged.\n";

#define CMD HIL_CMD
#define RC_RATE_HZ 50u

typedef struct hil_args {
    const char *protocol, *preset, *params, *frame, *esc, *rate, *duration, *rc, *log, *bind,
        *seed, *ports, *port, *failsafe, *serial, *baud, *home, *ic;
    bool lockstep;
} hil_args;

volatile sig_atomic_t hil_stop_requested;

static void on_stop(int sig)
{
    (void)sig;
    hil_stop_requested = 1;
}

int hil_vehicle_start(const hil_setup *s, double dt_s, qs_vehicle *v, qs_sensors *sensors)
{
    int rc = cli_vehicle_init(CMD, v, QS_MODEL_RIGID, &s->p, &s->frame, dt_s, false, s->seed);
    if (rc != 0)
        return rc;
    qs_vehicle_set_ic(v, s->ic);
    if (!s->ic_set[QS_IC_RIGID_Z])
        (void)qs_vehicle_rest_on_ground(v);
    qs_scalar depth, limit;
    if (qs_vehicle_check_ground_start(v, &depth, &limit) != QS_OK)
        return cli_fail(CMD, "--ic: the landing gear starts %.3g m deep in the ground (at most "
                             "%.3g m): start higher",
                        (double)depth, (double)limit);
    if (qs_sensors_setup(sensors, &s->p, s->seed, (qs_scalar)dt_s) != QS_OK)
        return cli_fail(CMD, "the sensors cannot sample at %.17g Hz with this parameter set "
                             "(imu_rate_hz, gps_rate_hz, gps_latency_s)",
                        1.0 / dt_s);
    return 0;
}

int hil_log_open(const hil_setup *s, posix_out *out, FILE **f)
{
    *f = NULL;
    if (s->log_path == NULL)
        return 0;
    char msg[POSIX_MSG_MAX];
    if (posix_out_open(out, s->log_path, msg) != 0)
        return cli_fail(CMD, "%s", msg);
    *f = out->f;
    posix_csv_header_extra(*f, QS_MODEL_RIGID, false, "esc1_us,esc2_us,esc3_us,esc4_us");
    return 0;
}

int hil_log_commit(const hil_setup *s, posix_out *out)
{
    char msg[POSIX_MSG_MAX];
    if (s->log_path != NULL && posix_out_commit(out, msg) != 0)
        return cli_fail_runtime(CMD, "%s", msg);
    return 0;
}

void hil_log_row(FILE *f, const qs_vehicle *v, const qs_sensors *sensors, double dt_s,
                 const double esc_us[4])
{
    if (f != NULL)
        posix_csv_row_extra(f, v, sensors, NULL, dt_s, esc_us, 4);
}

bool hil_motors_running(const hal_loop *loop)
{
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        if (loop->omega_cmd_rad_s[i] > 0)
            return true;
    return false;
}

void hil_note_signal_losses(const hal_esc esc[QS_ROTOR_COUNT], const hal_esc_config *cfg)
{
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        if (esc[i].count.signal_losses)
            fprintf(stderr, "quadsim hil: note: ESC %d lost its signal %" PRIu32 " times (motor "
                            "stopped after %u ms without a pulse)\n",
                    i + 1, esc[i].count.signal_losses, cfg->signal_timeout_us / 1000u);
}

/* The run as the HAL's platform sees it. */
typedef struct bf_run {
    posix_bf bf;
    hal_bf_home home;
    posix_rt rt;
    qs_vehicle *v;
    qs_sensors *sensors;
    FILE *log;
    double dt_s;
    bool lockstep;
    uint32_t period_us;
    float esc_us[4]; /* the last pulse of each ESC as received */
} bf_run;

static uint32_t bf_micros(void *context)
{
    const bf_run *r = context;
    return (uint32_t)(r->v->steps * r->period_us);
}

static bool bf_read_input(void *context, unsigned ch, hal_input *out)
{
    bf_run *r = context;
    if (!posix_bf_input(&r->bf, ch, out))
        return false;
    r->esc_us[ch] = (float)out->pulse_us;
    return true;
}

static int bf_publish(void *context, const qs_vehicle *v)
{
    bf_run *r = context;
    qs_sensor_truth t;
    (void)qs_vehicle_truth(v, &t);
    if (r->sensors->realism)
        qs_sensors_update(r->sensors, &t);
    qs_sensor_sample s;
    qs_sensors_read(r->sensors, &t, &s);
    /* Real time: Betaflight's clock follows the wall clock of each send (hil-protocols.md). */
    const double ts = r->lockstep ? (double)v->steps * r->dt_s : posix_rt_elapsed_s(&r->rt);
    hal_bf_fdm f;
    hal_bf_fdm_from_sample(&s, &v->x[QS_RIGID_QW], &r->home, ts, &f);
    posix_bf_send_fdm(&r->bf, &f);
    const double esc[4] = { r->esc_us[0], r->esc_us[1], r->esc_us[2], r->esc_us[3] };
    hil_log_row(r->log, v, r->sensors, r->dt_s, esc);
    return 0;
}

static int run_betaflight(const hil_args *a, const hil_setup *su, const double home[3])
{
    const uint64_t rate_hz = su->rate_hz;
    const double dt = 1.0 / (double)rate_hz;
    uint64_t nsteps = 0; /* 0: until stopped */
    int rc;
    if (su->duration_s > 0 && (rc = cli_whole_steps(CMD, su->duration_s, dt, &nsteps)) != 0)
        return rc;
    uint64_t base = HAL_BF_PORT_SERVO_RAW;
    if (a->ports != NULL && cli_parse_u64(a->ports, 1, 65532, &base) != 0)
        return cli_fail(CMD, "--ports: '%s' is not a port number 1..65532", a->ports);
    static posix_rc_script rcs;
    char msg[POSIX_MSG_MAX];
    if (a->rc != NULL && posix_rc_load(a->rc, &rcs, msg) != 0)
        return cli_fail(CMD, "%s", msg);

    static qs_vehicle v;
    static qs_sensors sensors;
    if ((rc = hil_vehicle_start(su, dt, &v, &sensors)) != 0)
        return rc;
    static bf_run r;
    memset(&r, 0, sizeof r);
    r.v = &v;
    r.sensors = &sensors;
    r.dt_s = dt;
    r.lockstep = a->lockstep;
    r.period_us = (uint32_t)(1000000 / rate_hz);
    (void)hal_bf_home_init(&r.home, home[0], home[1], home[2]);
    if (posix_bf_open(&r.bf, su->addr, (uint16_t)base, msg) != 0)
        return cli_fail(CMD, "%s", msg);

    posix_out out;
    if ((rc = hil_log_open(su, &out, &r.log)) != 0) {
        posix_bf_close(&r.bf);
        return rc;
    }
    hal_platform pf = { .context = &r, .micros = bf_micros, .read_input = bf_read_input,
                        .publish = bf_publish };
    static hal_loop loop;
    if (hal_loop_init(&loop, &pf, &v, &su->p, &su->esc) != QS_OK) {
        if (r.log != NULL)
            posix_out_abort(&out);
        posix_bf_close(&r.bf);
        return cli_fail(CMD, "cannot set up the ESCs");
    }
    char note[POSIX_MSG_MAX];
    posix_rt_init(&r.rt, (double)rate_hz, !a->lockstep, note);
    if (note[0] != '\0')
        fprintf(stderr, "quadsim hil: %s\n", note);

    /* Steps between RC frames: 50 Hz, or every step below it. */
    const uint64_t rc_every = rate_hz > RC_RATE_HZ ? rate_hz / RC_RATE_HZ : 1;
    bool diverged = false;
    (void)bf_publish(&r, &v); /* step 0: Betaflight hears the vehicle at rest */
    while (!hil_stop_requested && !diverged && (nsteps == 0 || v.steps < nsteps)) {
        if (a->lockstep) {
            /* One step per servo packet; wake every 100 ms to see a stop request. */
            while (!hil_stop_requested && posix_bf_poll(&r.bf) == 0)
                (void)posix_bf_wait(&r.bf, 100);
            if (hil_stop_requested)
                break;
        } else {
            posix_rt_wait(&r.rt);
            (void)posix_bf_poll(&r.bf);
        }
        if (a->rc != NULL && v.steps % rc_every == 0) {
            const posix_rc_line *l = posix_rc_at(&rcs, (double)v.steps * dt);
            if (l != NULL)
                posix_bf_send_rc(&r.bf, a->lockstep ? (double)v.steps * dt
                                                    : posix_rt_elapsed_s(&r.rt), l->ch);
        }
        diverged = hal_loop_tick(&loop) == QS_ERR_DIVERGED;
        if (r.log != NULL && ferror(r.log))
            break;
    }
    posix_bf_close(&r.bf);
    double p50, p99, pmax;
    posix_rt_stats(&r.rt, &p50, &p99, &pmax);
    const posix_bf_counters *k = &r.bf.count;
    fprintf(stderr,
            "quadsim hil: %" PRIu64 " steps, %" PRIu64 " overruns, period jitter p50 %.0f p99 "
            "%.0f max %.0f us, packets in %" PRIu64 " (late %" PRIu64 ") out %" PRIu64
            " malformed %" PRIu64 " dropped %" PRIu64 "\n",
            v.steps, r.rt.overruns, p50, p99, pmax, k->in, k->late, k->out, k->malformed,
            k->dropped);
    hil_note_signal_losses(loop.esc, &su->esc);
    if ((rc = hil_log_commit(su, &out)) != 0)
        return rc;
    if (diverged) {
        fprintf(stderr, "quadsim hil: the state diverged at step %" PRIu64 "\n", v.guard.step);
        return CLI_EXIT_DIVERGED;
    }
    return CLI_EXIT_OK;
}

static int parse_args(int argc, char **argv, hil_args *a, bool *help_out)
{
    memset(a, 0, sizeof *a);
    static char help[sizeof help_usage + sizeof help_options];
    snprintf(help, sizeof help, "%s%s", help_usage, help_options);
    const cli_option opts[] = {
        { "--protocol", &a->protocol, NULL }, { "--preset", &a->preset, NULL },
        { "--params", &a->params, NULL },     { "--frame", &a->frame, NULL },
        { "--esc", &a->esc, NULL },           { "--rate", &a->rate, NULL },
        { "--duration", &a->duration, NULL }, { "--rc", &a->rc, NULL },
        { "--log", &a->log, NULL },           { "--bind", &a->bind, NULL },
        { "--seed", &a->seed, NULL },         { "--ports", &a->ports, NULL },
        { "--port", &a->port, NULL },         { "--failsafe", &a->failsafe, NULL },
        { "--serial", &a->serial, NULL },     { "--baud", &a->baud, NULL },
        { "--home", &a->home, NULL },         { "--ic", &a->ic, NULL },
        { "--lockstep", NULL, &a->lockstep },
    };
    return cli_parse_options(CMD, argc, argv, opts, sizeof opts / sizeof opts[0], help, help_out);
}

typedef enum { PROTO_BETAFLIGHT, PROTO_ARDUPILOT, PROTO_PX4 } proto_id;

/* What each protocol takes: its name, its frame, its default preset and port. */
static const struct {
    const char *name, *frame, *preset, *stack;
    uint16_t port;
} protocols[] = {
    { "betaflight", "betaflight-quadx", "quad-5inch", "Betaflight", HAL_BF_PORT_SERVO_RAW },
    { "ardupilot-json", "ardupilot-quadx", "iris", "ArduPilot", 9002 },
    { "px4", "px4-quadx", "x500", "PX4", 4560 },
};

/* An option that only some protocols take: refused by name on the others. */
static int only_for(const char *opt, const char *given, bool ok, const char *which)
{
    if (given != NULL && !ok)
        return cli_fail(CMD, "%s is for --protocol %s", opt, which);
    return 0;
}

int cmd_hil(int argc, char **argv)
{
    hil_args a;
    bool want_help;
    int rc = parse_args(argc, argv, &a, &want_help);
    if (rc != 0 || want_help)
        return rc;
    if (a.protocol == NULL)
        return cli_fail(CMD, "give --protocol betaflight, ardupilot-json or px4");
    proto_id id = PROTO_BETAFLIGHT;
    while (id <= PROTO_PX4 && strcmp(a.protocol, protocols[id].name) != 0)
        id++;
    if (id > PROTO_PX4)
        return cli_fail(CMD, "unknown protocol '%s' (known: betaflight, ardupilot-json, px4)",
                        a.protocol);
    const bool bf = id == PROTO_BETAFLIGHT, px4 = id == PROTO_PX4;
    if ((rc = only_for("--rc", a.rc, bf, "betaflight")) != 0 ||
        (rc = only_for("--ports", a.ports, bf, "betaflight")) != 0 ||
        (rc = only_for("--lockstep", a.lockstep ? "" : NULL, bf,
                       "betaflight (the others are lockstep always)")) != 0 ||
        (rc = only_for("--port", a.port, !bf, "ardupilot-json or px4")) != 0 ||
        (rc = only_for("--failsafe", a.failsafe, !bf, "ardupilot-json or px4")) != 0 ||
        (rc = only_for("--rate", a.rate, !(id == PROTO_ARDUPILOT),
                       "betaflight or px4 (ArduPilot's packets give the rate)")) != 0 ||
        (rc = only_for("--serial", a.serial, px4, "px4")) != 0 ||
        (rc = only_for("--baud", a.baud, px4, "px4")) != 0 ||
        (rc = only_for("--home", a.home, !(id == PROTO_ARDUPILOT),
                       "betaflight or px4 (ArduPilot takes its own --home)")) != 0)
        return rc;
    if (a.frame != NULL && strcmp(a.frame, protocols[id].frame) != 0)
        return cli_fail(CMD, "--frame %s: %s's motors are %s (its motor order and spins)",
                        a.frame, protocols[id].stack, protocols[id].frame);
    static hil_setup su;
    memset(&su, 0, sizeof su);
    if ((rc = cli_load_params(CMD, a.preset, a.params, false, protocols[id].preset, &su.p)) != 0)
        return rc;
    if ((rc = cli_frame(CMD, protocols[id].frame, &su.p, &su.frame)) != 0)
        return rc;
    hal_esc_protocol proto = HAL_ESC_PWM;
    if (a.esc != NULL && px4)
        return cli_fail(CMD, "--esc: PX4 sends normalised motor commands (0..1), not pulses");
    if (a.esc != NULL && hal_esc_protocol_by_name(a.esc, &proto) != QS_OK)
        return cli_fail(CMD, "unknown ESC protocol '%s' (known: pwm oneshot125 oneshot42 "
                             "multishot dshot150 dshot300 dshot600 dshot1200)",
                        a.esc);
    if (!hal_esc_protocol_is_pulse(proto))
        return cli_fail(CMD, "--esc %s: %s sends pulse widths; choose a pulse protocol (pwm, "
                             "oneshot125, oneshot42, multishot)",
                        a.esc, protocols[id].stack);
    hal_esc_config_default(&su.esc, proto);
    su.rate_hz = 1000;
    if (bf && a.rate != NULL) {
        if (cli_parse_u64(a.rate, 1, 8000, &su.rate_hz) != 0)
            return cli_fail(CMD, "--rate: '%s' is not a whole number of Hz in 1..8000", a.rate);
        if (1000000 % su.rate_hz != 0)
            return cli_fail(CMD, "--rate %" PRIu64 ": the step must be a whole number of us "
                                 "(1e6 / rate)",
                            su.rate_hz);
    }
    if (px4 && a.rate != NULL &&
        (cli_parse_u64(a.rate, 250, 8000, &su.rate_hz) != 0 || su.rate_hz % 250 != 0 ||
         1000000 % su.rate_hz != 0))
        return cli_fail(CMD, "--rate: '%s' is not one of 250, 500, 1000, 1250, 2000, 2500, "
                             "4000, 5000, 8000 Hz (PX4 exchanges every 4 ms, in whole us)",
                        a.rate);
    if (a.duration != NULL) {
        if (cli_parse_double(a.duration, &su.duration_s) != 0 || !(su.duration_s > 0) ||
            !(su.duration_s <= 1e9))
            return cli_fail(CMD, "--duration: '%s' is not a positive number of s (up to 1e9)",
                            a.duration);
    }
    su.failsafe_s = 2.0;
    if (a.failsafe != NULL &&
        (cli_parse_double(a.failsafe, &su.failsafe_s) != 0 || !(su.failsafe_s >= 0) ||
         !(su.failsafe_s <= 3600)))
        return cli_fail(CMD, "--failsafe: '%s' is not a number of s in 0..3600", a.failsafe);
    if (a.seed != NULL && cli_parse_u64(a.seed, 0, UINT64_MAX, &su.seed) != 0)
        return cli_fail(CMD, "--seed: '%s' is not a whole number 0..2^64-1", a.seed);
    uint64_t port = protocols[id].port;
    if (a.port != NULL && cli_parse_u64(a.port, 1, 65535, &port) != 0)
        return cli_fail(CMD, "--port: '%s' is not a port number 1..65535", a.port);
    su.port = (uint16_t)port;
    double home[3] = { 47.397742, 8.545594, (double)su.p.baro_alt0_m };
    if (a.home != NULL) {
        char bad[80];
        const int n = cli_parse_list(a.home, home, 3, bad, sizeof bad);
        if (n < 0)
            return cli_fail(CMD, "--home: '%s' is not a finite number", bad);
        if (n != 3)
            return cli_fail(CMD, "--home: expected LAT,LON,ALT (3 values), got %d", n);
        if (!(fabs(home[0]) <= 85) || !(fabs(home[1]) <= 180) || !(home[2] >= -500) ||
            !(home[2] <= 10000))
            return cli_fail(CMD, "--home %s: outside |lat| <= 85 deg, |lon| <= 180 deg, "
                                 "-500 <= alt <= 10000 m",
                            a.home);
        /* The barometer reads the home altitude at z = 0. */
        su.p.baro_alt0_m = (qs_scalar)home[2];
    }
    if (a.ic != NULL && ((rc = cli_apply_ic(CMD, a.ic, QS_MODEL_RIGID, su.ic, su.ic_set)) != 0 ||
                         (rc = cli_check_ic(CMD, QS_MODEL_RIGID, &su.p, su.ic)) != 0))
        return rc;
    su.addr = a.bind != NULL ? a.bind : "127.0.0.1";
    su.log_path = a.log;
    su.serial = a.serial;
    su.baud = a.baud;
    su.home[0] = home[0];
    su.home[1] = home[1];
    su.home[2] = home[2];
    if (!posix_udp_is_ipv4(su.addr))
        return cli_fail(CMD, "--bind %s: not an IPv4 address", su.addr);

    /* SIGINT and SIGTERM end the loop; the log is then committed complete. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);
    if (a.serial == NULL && !posix_udp_is_loopback(su.addr))
        fprintf(stderr, "quadsim hil: warning: bound to %s, not loopback: the bridge is "
                        "reachable from the network\n",
                su.addr);
    if (bf)
        return run_betaflight(&a, &su, home);
    return id == PROTO_ARDUPILOT ? hil_run_ardupilot(&su) : hil_run_px4(&su);
}
