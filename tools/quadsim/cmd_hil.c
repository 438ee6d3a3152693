/* quadsim hil: a flight stack's simulator protocol against the rigid model. */
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hal/bridge_betaflight.h"
#include "hal/esc.h"
#include "hal/loop.h"
#include "posix/hil_betaflight.h"
#include "posix/out_file.h"
#include "posix/rc_file.h"
#include "posix/rt_clock.h"
#include "posix/sim_platform.h"

static const char help[] =
    "usage: quadsim hil --protocol betaflight [--preset NAME | --params FILE]\n"
    "                   [--frame betaflight-quadx] [--esc PROTOCOL] [--rate HZ] [--duration S]\n"
    "                   [--rc FILE] [--log FILE] [--bind ADDR] [--seed N] [--ports BASE]\n"
    "                   [--lockstep]\n"
    "\n"
    "Fly the rigid model against a flight stack's simulator protocol, with the HAL's ESC\n"
    "and motor map between its motor outputs and the rotors (README \"Fly Betaflight SITL\n"
    "against it\").\n"
    "\n"
    "  --protocol betaflight  Betaflight SITL: fdm_packet to BASE+2 (9003) every step,\n"
    "                        servo_packet_raw (us) from BASE (9001) and servo_packet (0..1)\n"
    "                        from BASE+1 (9002), rc_packet to BASE+3 (9004)\n"
    "  --preset NAME         vehicle (default quad-5inch); --params FILE over it\n"
    "  --frame betaflight-quadx  Betaflight's motor order (the default and the only one)\n"
    "  --esc PROTOCOL        how the motor outputs are decoded (default pwm, 1000-2000 us)\n"
    "  --rate HZ             physics and packet rate, 1..8000 (default 1000)\n"
    "  --duration S          simulated time, then a clean exit (default: until SIGINT/SIGTERM)\n"
    "  --rc FILE             RC script sent at 50 Hz: lines 'TIME CH1 CH2 ... CHn' (us,\n"
    "                        roll pitch throttle yaw AUX1 ...), each holding until the next\n"
    "  --log FILE            CSV, one row per step: run's rigid header, then esc1_us..esc4_us\n"
    "  --bind ADDR           the address to bind and to send to (default 127.0.0.1)\n"
    "  --seed N              seed of the sensor noise and the turbulence (default 0)\n"
    "  --ports BASE          the four ports BASE..BASE+3 (default 9001)\n"
    "  --lockstep            one step per servo packet, as fast as the peer goes, simulated\n"
    "                        timestamps (Betaflight's SITL needs real time: its clock\n"
    "                        collapses in lockstep)\n"
    "\n"
    "On exit one line on stderr: steps, overruns, period jitter p50/p99/max (us), packets\n"
    "in/out/malformed/dropped. Exit status: 0 ok, 1 I/O failure, 2 bad input, 3 diverged.\n";

#define CMD "hil"
#define RC_RATE_HZ 50u

typedef struct hil_args {
    const char *protocol, *preset, *params, *frame, *esc, *rate, *duration, *rc, *log, *bind,
        *seed, *ports;
    bool lockstep;
} hil_args;

static volatile sig_atomic_t stop_requested;

static void on_stop(int sig)
{
    (void)sig;
    stop_requested = 1;
}

/* The run as the HAL's platform sees it. */
typedef struct hil_run {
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
} hil_run;

static uint32_t hil_micros(void *context)
{
    const hil_run *r = context;
    return (uint32_t)(r->v->steps * r->period_us);
}

static bool hil_read_input(void *context, unsigned ch, hal_input *out)
{
    hil_run *r = context;
    if (!posix_bf_input(&r->bf, ch, out))
        return false;
    r->esc_us[ch] = (float)out->pulse_us;
    return true;
}

static int hil_publish(void *context, const qs_vehicle *v)
{
    hil_run *r = context;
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
    if (r->log != NULL) {
        const double esc[4] = { r->esc_us[0], r->esc_us[1], r->esc_us[2], r->esc_us[3] };
        posix_csv_row_extra(r->log, v, r->sensors, NULL, r->dt_s, esc, 4);
    }
    return 0;
}

static int parse_args(int argc, char **argv, hil_args *a, bool *help_out)
{
    memset(a, 0, sizeof *a);
    const cli_option opts[] = {
        { "--protocol", &a->protocol, NULL }, { "--preset", &a->preset, NULL },
        { "--params", &a->params, NULL },     { "--frame", &a->frame, NULL },
        { "--esc", &a->esc, NULL },           { "--rate", &a->rate, NULL },
        { "--duration", &a->duration, NULL }, { "--rc", &a->rc, NULL },
        { "--log", &a->log, NULL },           { "--bind", &a->bind, NULL },
        { "--seed", &a->seed, NULL },         { "--ports", &a->ports, NULL },
        { "--lockstep", NULL, &a->lockstep },
    };
    return cli_parse_options(CMD, argc, argv, opts, sizeof opts / sizeof opts[0], help, help_out);
}

int cmd_hil(int argc, char **argv)
{
    hil_args a;
    bool want_help;
    int rc = parse_args(argc, argv, &a, &want_help);
    if (rc != 0 || want_help)
        return rc;
    if (a.protocol == NULL)
        return cli_fail(CMD, "give --protocol betaflight");
    if (strcmp(a.protocol, "betaflight") != 0)
        return cli_fail(CMD, "unknown protocol '%s' (known: betaflight)", a.protocol);
    if (a.frame != NULL && strcmp(a.frame, "betaflight-quadx") != 0)
        return cli_fail(CMD, "--frame %s: Betaflight's motors are betaflight-quadx (its motor "
                             "order and props-in spins)",
                        a.frame);
    qs_params p;
    if ((rc = cli_load_params(CMD, a.preset, a.params, false, "quad-5inch", &p)) != 0)
        return rc;
    qs_frame frame;
    if ((rc = cli_frame(CMD, "betaflight-quadx", &p, &frame)) != 0)
        return rc;
    hal_esc_protocol proto = HAL_ESC_PWM;
    if (a.esc != NULL && hal_esc_protocol_by_name(a.esc, &proto) != QS_OK)
        return cli_fail(CMD, "unknown ESC protocol '%s' (known: pwm oneshot125 oneshot42 "
                             "multishot dshot150 dshot300 dshot600 dshot1200)",
                        a.esc);
    if (!hal_esc_protocol_is_pulse(proto))
        return cli_fail(CMD, "--esc %s: Betaflight's SITL sends pulse widths; choose a pulse "
                             "protocol (pwm, oneshot125, oneshot42, multishot)",
                        a.esc);
    uint64_t rate_hz = 1000;
    if (a.rate != NULL && cli_parse_u64(a.rate, 1, 8000, &rate_hz) != 0)
        return cli_fail(CMD, "--rate: '%s' is not a whole number of Hz in 1..8000", a.rate);
    if (1000000 % rate_hz != 0)
        return cli_fail(CMD, "--rate %" PRIu64 ": the step must be a whole number of us "
                             "(1e6 / rate)",
                        rate_hz);
    const double dt = 1.0 / (double)rate_hz;
    uint64_t nsteps = 0; /* 0: until stopped */
    if (a.duration != NULL) {
        double d;
        if (cli_parse_double(a.duration, &d) != 0 || !(d > 0))
            return cli_fail(CMD, "--duration: '%s' is not a positive number of s", a.duration);
        if ((rc = cli_whole_steps(CMD, d, dt, &nsteps)) != 0)
            return rc;
    }
    uint64_t seed = 0;
    if (a.seed != NULL && cli_parse_u64(a.seed, 0, UINT64_MAX, &seed) != 0)
        return cli_fail(CMD, "--seed: '%s' is not a whole number 0..2^64-1", a.seed);
    uint64_t base = HAL_BF_PORT_SERVO_RAW;
    if (a.ports != NULL && cli_parse_u64(a.ports, 1, 65532, &base) != 0)
        return cli_fail(CMD, "--ports: '%s' is not a port number 1..65532", a.ports);
    const char *addr = a.bind != NULL ? a.bind : "127.0.0.1";
    static posix_rc_script rcs;
    char msg[POSIX_MSG_MAX];
    if (a.rc != NULL && posix_rc_load(a.rc, &rcs, msg) != 0)
        return cli_fail(CMD, "%s", msg);

    static qs_vehicle v;
    if ((rc = cli_vehicle_init(CMD, &v, QS_MODEL_RIGID, &p, &frame, dt, false, seed)) != 0)
        return rc;
    (void)qs_vehicle_rest_on_ground(&v);
    static qs_sensors sensors;
    if (qs_sensors_setup(&sensors, &p, seed, (qs_scalar)dt) != QS_OK)
        return cli_fail(CMD, "the sensors cannot sample at %" PRIu64 " Hz with this parameter "
                             "set (imu_rate_hz, gps_rate_hz, gps_latency_s)",
                        rate_hz);

    static hil_run r;
    memset(&r, 0, sizeof r);
    r.v = &v;
    r.sensors = &sensors;
    r.dt_s = dt;
    r.lockstep = a.lockstep;
    r.period_us = (uint32_t)(1000000 / rate_hz);
    (void)hal_bf_home_init(&r.home, 47.397742, 8.545594, (double)p.baro_alt0_m);
    if (posix_bf_open(&r.bf, addr, (uint16_t)base, msg) != 0)
        return cli_fail(CMD, "%s", msg);
    if (!posix_udp_is_loopback(addr))
        fprintf(stderr, "quadsim hil: warning: bound to %s, not loopback: the bridge is "
                        "reachable from the network\n",
                addr);

    /* SIGINT and SIGTERM end the loop; the log is then committed complete. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);

    posix_out out;
    bool logging = a.log != NULL;
    if (logging && posix_out_open(&out, a.log, msg) != 0) {
        posix_bf_close(&r.bf);
        return cli_fail(CMD, "%s", msg);
    }
    r.log = logging ? out.f : NULL;
    if (r.log != NULL)
        posix_csv_header_extra(r.log, QS_MODEL_RIGID, false, "esc1_us,esc2_us,esc3_us,esc4_us");

    hal_platform pf = { .context = &r, .micros = hil_micros, .read_input = hil_read_input,
                        .publish = hil_publish };
    static hal_loop loop;
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, proto);
    if (hal_loop_init(&loop, &pf, &v, &p, &cfg) != QS_OK) {
        if (logging)
            posix_out_abort(&out);
        posix_bf_close(&r.bf);
        return cli_fail(CMD, "cannot set up the ESCs");
    }
    char note[POSIX_MSG_MAX];
    posix_rt_init(&r.rt, (double)rate_hz, !a.lockstep, note);
    if (note[0] != '\0')
        fprintf(stderr, "quadsim hil: %s\n", note);

    /* Steps between RC frames: 50 Hz, or every step below it. */
    const uint64_t rc_every = rate_hz > RC_RATE_HZ ? rate_hz / RC_RATE_HZ : 1;
    bool diverged = false;
    (void)hil_publish(&r, &v); /* step 0: Betaflight hears the vehicle at rest */
    while (!stop_requested && !diverged && (nsteps == 0 || v.steps < nsteps)) {
        if (a.lockstep) {
            /* One step per servo packet; wake every 100 ms to see a stop request. */
            while (!stop_requested && posix_bf_poll(&r.bf) == 0)
                (void)posix_bf_wait(&r.bf, 100);
            if (stop_requested)
                break;
        } else {
            posix_rt_wait(&r.rt);
            (void)posix_bf_poll(&r.bf);
        }
        if (a.rc != NULL && v.steps % rc_every == 0) {
            const posix_rc_line *l = posix_rc_at(&rcs, (double)v.steps * dt);
            if (l != NULL)
                posix_bf_send_rc(&r.bf, a.lockstep ? (double)v.steps * dt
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
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        if (loop.esc[i].count.signal_losses)
            fprintf(stderr, "quadsim hil: note: ESC %d lost its signal %" PRIu32 " times (motor "
                            "stopped after %u ms without a pulse)\n",
                    i + 1, loop.esc[i].count.signal_losses, cfg.signal_timeout_us / 1000u);
    if (logging && posix_out_commit(&out, msg) != 0)
        return cli_fail_runtime(CMD, "%s", msg);
    if (diverged) {
        fprintf(stderr, "quadsim hil: the state diverged at step %" PRIu64 "\n", v.guard.step);
        return CLI_EXIT_DIVERGED;
    }
    return CLI_EXIT_OK;
}
