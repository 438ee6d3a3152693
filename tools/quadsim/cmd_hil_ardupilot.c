/*
 * quadsim hil --protocol ardupilot-json: ArduPilot's JSON SITL backend in lockstep. Each
 * servo packet with a new frame_count is one step of 1 / frame_rate s through the HAL's
 * ESCs and motor map, answered with one JSON line to its sender; a repeated frame_count
 * (ArduPilot re-sends after ~1.1 s without a reply) is answered with the same line; a
 * frame_count that goes back (ArduPilot restarted) starts the vehicle afresh at rest.
 * The step is the first packet's 1 / frame_rate; a later change of rate is counted and
 * noted, and the step stays until ArduPilot restarts (its own SIM_RATE_HZ needs a reboot
 * too).
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "hal/bridge_ardupilot.h"
#include "hal/loop.h"
#include "hil.h"
#include "posix/hil_ardupilot.h"
#include "posix/sim_platform.h"

/* Largest rangefinder reading sent: the ground below a tilt of more than ~84 deg, or none
   (inverted), reads as this far, out of any real sensor's range. */
#define RANGE_MAX_M 1000.0

typedef struct ap_run {
    const hil_setup *su;
    posix_ap net;
    hal_ap_session session;
    qs_vehicle v;
    qs_sensors sensors;
    hal_loop loop;
    hal_platform pf;
    FILE *log;
    uint16_t rate_hz;       /* the step is 1 / rate_hz */
    bool started;           /* a vehicle is flying */
    bool reply;             /* publish answers ArduPilot (not while running alone) */
    double esc_us[4];       /* motors 1..4 as last received */
    uint64_t refused;       /* replies the codec would not write (a value not finite) */
    uint64_t failsafes, failsafe_steps;
    uint64_t total_steps;
} ap_run;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double sim_time_s(const ap_run *r)
{
    return (double)r->v.steps / (double)r->rate_hz;
}

static uint32_t ap_micros(void *context)
{
    const ap_run *r = context;
    return (uint32_t)(r->v.steps * 1000000u / r->rate_hz);
}

static bool ap_read_input(void *context, unsigned ch, hal_input *out)
{
    ap_run *r = context;
    return posix_ap_input(&r->net, ch, out);
}

/* The optional fields the model has: the rangefinder straight down the body, the true
   airspeed, and the pack when the parameter set has one. */
static void optional_fields(const ap_run *r, const qs_sensor_truth *t, hal_ap_state *st)
{
    const qs_scalar *q = t->quat;
    /* R33 = cos(tilt): the body z axis's world z component. */
    const double r33 = 1.0 - 2.0 * ((double)q[1] * (double)q[1] + (double)q[2] * (double)q[2]);
    const double h = (double)t->pos_m[2];
    st->rangefinder = true;
    st->rng_1_m = r33 > h / RANGE_MAX_M && h >= 0 ? h / r33 : RANGE_MAX_M;
    double a2 = 0;
    for (int i = 0; i < 3; i++) {
        const double va = (double)t->vel_m_s[i] - (double)r->v.wind.wind_w_m_s[i];
        a2 += va * va;
    }
    st->airspeed = true;
    st->airspeed_m_s = sqrt(a2);
    if (r->su->p.battery_capacity_ah > 0) {
        qs_scalar volts, amps;
        qs_vehicle_supply(&r->v, &volts, &amps);
        st->battery = true;
        st->voltage_v = (double)volts;
        st->current_a = (double)amps;
    }
}

static void log_row(ap_run *r)
{
    hil_log_row(r->log, &r->v, &r->sensors, 1.0 / (double)r->rate_hz, r->esc_us);
}

static int ap_publish(void *context, const qs_vehicle *v)
{
    ap_run *r = context;
    qs_sensor_truth t;
    (void)qs_vehicle_truth(v, &t);
    if (r->sensors.realism)
        qs_sensors_update(&r->sensors, &t);
    r->total_steps++;
    if (r->reply) {
        qs_sensor_sample s;
        qs_sensors_read(&r->sensors, &t, &s);
        hal_ap_state st;
        hal_ap_state_from(&s, t.pos_m, t.vel_m_s, t.quat, sim_time_s(r), &st);
        optional_fields(r, &t, &st);
        char line[HAL_AP_JSON_MAX];
        const size_t n = hal_ap_json_encode(&st, line, sizeof line);
        if (n > 0)
            posix_ap_reply(&r->net, line, n);
        else
            r->refused++;
    }
    log_row(r);
    return 0;
}

/* The vehicle afresh at rest, stepping 1 / rate_hz. 0, or the exit status. */
static int start(ap_run *r, uint16_t rate_hz)
{
    r->rate_hz = rate_hz;
    int rc = hil_vehicle_start(r->su, 1.0 / rate_hz, &r->v, &r->sensors);
    if (rc != 0)
        return rc;
    if (hal_loop_init(&r->loop, &r->pf, &r->v, &r->su->p, &r->su->esc) != QS_OK)
        return cli_fail(HIL_CMD, "cannot set up the ESCs");
    for (int i = 0; i < 4; i++)
        r->esc_us[i] = 0;
    r->started = true;
    log_row(r); /* step 0: at rest */
    return 0;
}

/* Silence past --failsafe: step in real time with no outputs from ArduPilot until a
   packet arrives (the ESCs time out and stop the motors). Returns false on divergence. */
static bool run_alone(ap_run *r)
{
    const double dt = 1.0 / r->rate_hz, t0 = now_s();
    uint64_t k = 0;
    r->failsafes++;
    r->reply = false;
    fprintf(stderr, "quadsim hil: no packet from ArduPilot for %.3g s at t = %.3f s: running "
                    "on without its outputs\n",
            r->su->failsafe_s, sim_time_s(r));
    bool ok = true;
    while (ok && !hil_stop_requested && !posix_ap_wait(&r->net, 1)) {
        const uint64_t due = (uint64_t)((now_s() - t0) / dt);
        for (; ok && k < due; k++) {
            ok = hal_loop_tick(&r->loop) != QS_ERR_DIVERGED;
            r->failsafe_steps++;
        }
        if (r->su->duration_s > 0 && sim_time_s(r) >= r->su->duration_s - 0.5 * dt)
            break;
    }
    r->reply = true;
    return ok;
}

int hil_run_ardupilot(const hil_setup *su)
{
    static ap_run r;
    memset(&r, 0, sizeof r);
    r.su = su;
    r.reply = true;
    r.pf = (hal_platform){ .context = &r, .micros = ap_micros, .read_input = ap_read_input,
                           .publish = ap_publish };
    hal_ap_session_init(&r.session);
    /* The start checked now, at ArduPilot's default 1200 Hz, not at its first packet. */
    int rc = hil_vehicle_start(su, 1.0 / 1200.0, &r.v, &r.sensors);
    if (rc != 0)
        return rc;
    char msg[POSIX_MSG_MAX];
    if (posix_ap_open(&r.net, su->addr, su->port, msg) != 0)
        return cli_fail(HIL_CMD, "%s", msg);
    posix_out out;
    rc = hil_log_open(su, &out, &r.log);
    if (rc != 0) {
        posix_ap_close(&r.net);
        return rc;
    }
    bool diverged = false, done = false;
    double last_packet = now_s();
    while (!hil_stop_requested && !diverged && !done && rc == 0) {
        hal_ap_servo pkt;
        if (!posix_ap_recv(&r.net, &pkt)) {
            if (r.started && su->failsafe_s > 0 && now_s() - last_packet >= su->failsafe_s &&
                hil_motors_running(&r.loop)) {
                diverged = !run_alone(&r);
                done = su->duration_s > 0 &&
                       sim_time_s(&r) >= su->duration_s - 0.5 / r.rate_hz;
                last_packet = now_s();
            } else {
                (void)posix_ap_wait(&r.net, 100);
            }
            continue;
        }
        last_packet = now_s();
        bool rate_changed;
        const hal_ap_frame_kind kind = hal_ap_session_take(&r.session, &pkt, &rate_changed);
        if (rate_changed && r.session.rate_changes == 1)
            fprintf(stderr, "quadsim hil: note: ArduPilot's frame rate changed from %u to %u Hz "
                            "at frame %" PRIu32 "; the step stays 1/%u s until it restarts\n",
                    (unsigned)r.rate_hz, (unsigned)pkt.frame_rate_hz, pkt.frame_count,
                    (unsigned)r.rate_hz);
        if (kind == HAL_AP_FRAME_REPEAT) {
            posix_ap_resend(&r.net);
            continue;
        }
        if (!r.started || kind == HAL_AP_FRAME_RESTART) {
            if (r.started)
                fprintf(stderr, "quadsim hil: ArduPilot restarted (frame %" PRIu32 " after %"
                                PRIu64 " steps): the vehicle starts afresh\n",
                        pkt.frame_count, r.v.steps);
            if ((rc = start(&r, pkt.frame_rate_hz)) != 0)
                break;
        }
        posix_ap_take(&r.net, &pkt);
        for (int i = 0; i < 4; i++)
            r.esc_us[i] = pkt.pwm_us[i];
        diverged = hal_loop_tick(&r.loop) == QS_ERR_DIVERGED;
        done = su->duration_s > 0 && sim_time_s(&r) >= su->duration_s - 0.5 / r.rate_hz;
        if (r.log != NULL && ferror(r.log))
            break;
    }
    posix_ap_close(&r.net);
    const posix_ap_counters *k = &r.net.count;
    const hal_ap_session *s = &r.session;
    fprintf(stderr,
            "quadsim hil: %" PRIu64 " steps, packets in %" PRIu64 " out %" PRIu64
            " malformed %" PRIu64 " dropped %" PRIu64 ", frames repeated %" PRIu64
            " gaps %" PRIu64 " (%" PRIu64 " missed) restarts %" PRIu64 " rate changes %" PRIu64
            ", failsafes %" PRIu64 " (%" PRIu64 " steps alone), replies refused %" PRIu64 "\n",
            r.total_steps, k->in, k->out, k->malformed, k->dropped, s->repeats, s->gaps,
            s->frames_missed, s->restarts, s->rate_changes, r.failsafes, r.failsafe_steps,
            r.refused);
    if (r.started)
        hil_note_signal_losses(r.loop.esc, &su->esc);
    if (rc != 0) {
        if (r.log != NULL)
            posix_out_abort(&out);
        return rc;
    }
    if ((rc = hil_log_commit(su, &out)) != 0)
        return rc;
    if (diverged) {
        fprintf(stderr, "quadsim hil: the state diverged at step %" PRIu64 "\n",
                r.v.guard.step);
        return CLI_EXIT_DIVERGED;
    }
    return CLI_EXIT_OK;
}
