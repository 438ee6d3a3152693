/*
 * fuzz_model: the vehicle API (qs/vehicle.h, qs/step_check.h) with fault injection
 * (hal/fault.h) on parameters, step sizes, initial conditions and commands from the input:
 * whatever a caller feeds a validated, step-checked vehicle, a step that returns QS_OK
 * leaves a finite state and finite sensor readings, and the guard latches.
 *
 * Input, read front to back (zeros once it runs out):
 *   [0]     bit 0 rigid model, bit 1 no ground, bits 2-3 frame (the three stacks'
 *           numberings by quadrant, or 3: the set's own table), bit 4 strict
 *           validation, bits 5-7 dt: 1e-3, 5e-4, 2e-3, 1e-4, 5e-3, 1e-2, 2.5e-4 s or raw
 *           ("raw": a scalar's bytes, 8 or 4 in a float build, NaN and infinities too)
 *   [1]     bits 0-2: parameter overrides on the preset (bits 3-7 mod 5: paper-table1,
 *           x500, iris, crazyflie, quad-5inch), each a key byte (mod the key count) and a
 *           form byte: raw, a point of the key's envelope (2 bytes), the preset value
 *           times 2^(int8 / 8), or an edge (min, max, 0, -0, just outside);
 *           bits 3-7: the sensor noise seed
 *   [..]    initial conditions: a byte, 0 = at rest, else 16 values (a class byte each:
 *           0, a point of the state's envelope, or 255 and raw); refused ones: at rest;
 *           an even byte puts a rigid vehicle with the ground on at rest on it (as quadsim
 *           run does without an --ic z)
 *   [..]    faults: a count byte (bits 0-2), each a target, action, index, value form
 *           and a step; only events that pass hal_fault_event_check are used
 *   [..]    segments until 2000 steps or the end of the input: an op byte (bits 0-1:
 *           new commands held 1 + next byte steps, rotor gains, one step of raw commands,
 *           four command classes held 1 + 8 * next byte steps)
 *
 * Contract held (the divergence guard's promise):
 * - qs_frame_preset takes every validated table with one rotor per quadrant and refuses
 *   the others with QS_ERR_GEOMETRY;
 * - qs_vehicle_init_opts on a validated set agrees with qs_step_check;
 * - a vehicle put at rest upright on the ground passes qs_vehicle_check_ground_start;
 * - every qs_vehicle_step returns QS_OK or QS_ERR_DIVERGED; after QS_OK every state
 *   x[i] (i < qs_model_state_size) is finite and, rigid, the sensor sample (qs_sensors_setup
 *   of the set with its IMU realism, magnetometer and GPS, updated every step; faults
 *   applied) is finite, and so are the wind and the supply's voltage (the current may be
 *   infinite at an ideal supply's infinite power, never NaN); steps counts the QS_OK steps
 *   exactly;
 * - QS_ERR_DIVERGED sets guard.tripped (guard.step = 1 + the last good step) and every
 *   later step returns it without changing steps, the state or the counters;
 * - cmd_invalid counts the NaN and negative (not -0) commands given, cmd_clamped those
 *   above omega_max, while the guard has not tripped;
 * - qs_vehicle_set_rotor_gains refuses a gain outside [0, 1] (NaN too) and takes the rest.
 */
#include <math.h>

#include "fuzz_util.h"
#include "hal/fault.h"
#include "qs/params.h"
#include "qs/sensors.h"
#include "qs/step_check.h"
#include "qs/vehicle.h"

#define MAX_STEPS 2000

static const double DT[7] = { 1e-3, 5e-4, 2e-3, 1e-4, 5e-3, 1e-2, 2.5e-4 };

/* One parameter override of key k. */
static void override(fuzz_in *in, qs_params *p, const qs_params *base)
{
    const size_t k = fuzz_u8(in) % QS_PARAM_KEY_COUNT;
    const uint8_t form = fuzz_u8(in);
    const qs_param_key *key = &qs_param_keys[k];
    qs_scalar *f = qs_params_field(p, k);
    switch (form & 3u) {
    case 0:
        *f = fuzz_bits_scalar(in);
        break;
    case 1:
        *f = (qs_scalar)(key->min + (key->max - key->min) * (double)fuzz_u16(in) / 65535.0);
        break;
    case 2:
        *f = (qs_scalar)((double)qs_params_get(base, k) * exp2((double)(int8_t)fuzz_u8(in) / 8.0));
        break;
    default: {
        const double edge[6] = { key->min, key->max, 0.0, -0.0, nextafter(key->min, -(double)INFINITY),
                                 nextafter(key->max, (double)INFINITY) };
        *f = (qs_scalar)edge[(form >> 2) % 6u];
        break;
    }
    }
}

/* One initial condition of kind kind. */
static qs_scalar ic_value(fuzz_in *in, qs_ic_kind kind, const qs_params *p)
{
    const uint8_t c = fuzz_u8(in);
    if (c == 0)
        return 0;
    if (c == 255)
        return fuzz_bits_scalar(in);
    const double u = ((double)c - 128.0) / 127.0; /* -1 .. 1 */
    switch (kind) {
    case QS_IC_POSITION: return (qs_scalar)(u * QS_IC_POSITION_MAX_M);
    case QS_IC_SPEED: return (qs_scalar)(u * QS_IC_SPEED_MAX_M_S);
    case QS_IC_ANGLE: return (qs_scalar)(u * (c & 1u ? QS_IC_ANGLE_MAX_RAD : 3.2));
    case QS_IC_RATE: return (qs_scalar)(u * (double)p->rate_max_rad_s * 0.58);
    default: return (qs_scalar)(fabs(u) * (double)p->omega_max_rad_s);
    }
}

/* A command of class c for a vehicle of omega_max w. */
static qs_scalar command_of(fuzz_in *in, uint8_t c, qs_scalar w, qs_scalar hover)
{
    switch (c) {
    case 0: return 0;
    case 1: return QS_K(-0.0);
    case 2: return (qs_scalar)NAN;
    case 3: return (qs_scalar)INFINITY;
    case 4: return (qs_scalar)-INFINITY;
    case 5: return QS_K(-1.0);
    case 6: return (qs_scalar)1e30;
    case 7: return w;
    case 8: return hover;
    case 9: return (qs_scalar)nextafter((double)w, (double)INFINITY);
    case 10: return fuzz_bits_scalar(in);
    default: return w * (qs_scalar)(c - 11) / QS_K(244.0);
    }
}

/* Faults from the input, in time order; only events hal_fault_event_check passes. */
static void build_faults(fuzz_in *in, hal_fault_plan *plan, qs_scalar omega_max, double dt)
{
    plan->count = 0;
    const unsigned n = fuzz_u8(in) & 7u;
    uint64_t step = 0;
    for (unsigned j = 0; j < n; j++) {
        hal_fault_event e;
        memset(&e, 0, sizeof e);
        e.target = (uint8_t)(fuzz_u8(in) % (HAL_FAULT_TARGET_COUNT + 1));
        e.action = (uint8_t)(fuzz_u8(in) % (HAL_FAULT_ACTION_COUNT + 1));
        e.index = (uint8_t)(fuzz_u8(in) % 5u);
        const uint8_t v = fuzz_u8(in);
        e.has_value = (v & 1u) != 0;
        e.value = v == 255 ? fuzz_bits_scalar(in) : (qs_scalar)(v >> 1) / QS_K(127.0) * omega_max;
        if (e.action == HAL_FAULT_THRUST)
            e.value = (qs_scalar)(v >> 1) / QS_K(127.0);
        step += fuzz_u8(in);
        e.t_s = (double)step * dt;
        if (hal_fault_event_check(&e, omega_max) == QS_OK)
            plan->ev[plan->count++] = e;
    }
    hal_fault_plan_bind(plan, dt);
}

static void check_sample(const qs_sensor_sample *s)
{
    for (int i = 0; i < 3; i++)
        FUZZ_CHECK(qs_isfinite(s->gyro_rad_s[i]) && qs_isfinite(s->accel_m_s2[i]),
                   "sensor sample not finite after a QS_OK step");
    FUZZ_CHECK(qs_isfinite(s->baro_pa), "barometer not finite after a QS_OK step");
    for (int i = 0; i < 3; i++)
        FUZZ_CHECK(qs_isfinite(s->mag_t[i]) && qs_isfinite(s->gps_pos_m[i]) &&
                       qs_isfinite(s->gps_vel_m_s[i]),
                   "magnetometer or GPS not finite after a QS_OK step");
}

/* The run's bookkeeping: what the harness expects of the vehicle. */
typedef struct run {
    qs_vehicle v;
    qs_frame frame;
    qs_sensors sens;
    hal_fault_plan plan;
    hal_faults faults;
    bool rigid;
    uint64_t ok_steps;
    uint32_t invalid, clamped;
    int steps_left;
} run;

static void one_step(run *r, const qs_scalar cmd_in[QS_ROTOR_COUNT])
{
    qs_vehicle *v = &r->v;
    qs_scalar cmd[QS_ROTOR_COUNT];
    memcpy(cmd, cmd_in, sizeof cmd);
    hal_faults_commands(&r->faults, cmd, true);
    const bool was_tripped = v->guard.tripped;
    if (!was_tripped) {
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            if (cmd[i] > v->omega_max_rad_s)
                r->clamped++;
            else if (!(cmd[i] >= 0))
                r->invalid++;
        }
    }
    static qs_scalar x_before[QS_STATE_MAX];
    memcpy(x_before, v->x, sizeof x_before);
    const qs_guard guard_before = v->guard;

    const qs_err err = qs_vehicle_step(v, cmd);
    r->steps_left--;
    FUZZ_CHECK(err == QS_OK || err == QS_ERR_DIVERGED, "qs_vehicle_step returns QS_OK or QS_ERR_DIVERGED");
    FUZZ_CHECK(v->cmd_invalid == r->invalid, "cmd_invalid does not count the bad commands");
    FUZZ_CHECK(v->cmd_clamped == r->clamped, "cmd_clamped does not count the commands above omega_max");
    if (err == QS_OK) {
        FUZZ_CHECK(!was_tripped, "a step after the guard tripped returns QS_OK");
        r->ok_steps++;
        FUZZ_CHECK(v->steps == r->ok_steps, "steps does not count the QS_OK steps");
        const size_t n = qs_model_state_size(v->model);
        for (size_t i = 0; i < n; i++)
            FUZZ_CHECK(qs_isfinite(v->x[i]), "a state is not finite after a QS_OK step");
        (void)qs_vehicle_watch_rate(v);
        FUZZ_CHECK(hal_faults_update(&r->faults, v) == QS_OK, "hal_faults_update");
        qs_sensor_truth t;
        if (qs_vehicle_truth(v, &t) == QS_OK)
            qs_sensors_update(&r->sens, &t);
        /* The effects' outputs: the wind the model flew in and the supply, finite. */
        for (int i = 0; i < 3; i++)
            FUZZ_CHECK(qs_isfinite(v->wind.wind_w_m_s[i]), "the wind is not finite");
        qs_scalar volts, amps;
        qs_vehicle_supply(v, &volts, &amps);
        FUZZ_CHECK(qs_isfinite(volts) && volts >= 0 && !(amps != amps),
                   "the supply's voltage is not finite or its current NaN");
        qs_sensor_sample s;
        const qs_err se = qs_vehicle_sense(v, &r->sens, &s);
        FUZZ_CHECK(se == (r->rigid ? QS_OK : QS_ERR_ARG), "qs_vehicle_sense: rigid only");
        if (se == QS_OK) {
            check_sample(&s);
            hal_faults_sensors(&r->faults, &s);
            check_sample(&s);
        }
        return;
    }
    FUZZ_CHECK(v->guard.tripped, "QS_ERR_DIVERGED without guard.tripped");
    FUZZ_CHECK(v->steps == r->ok_steps, "a diverged step changed steps");
    if (was_tripped) {
        FUZZ_CHECK(memcmp(x_before, v->x, sizeof x_before) == 0, "a step after the trip changed the state");
        FUZZ_CHECK(memcmp(&guard_before, &v->guard, sizeof guard_before) == 0,
                   "a step after the trip changed the guard");
    } else {
        FUZZ_CHECK(v->guard.step == r->ok_steps + 1, "guard.step is not 1 + the last good step");
        if (v->guard.nonfinite)
            FUZZ_CHECK(!qs_isfinite(v->x[v->guard.state]), "guard names a finite state as non-finite");
    }
}

static void set_gains(run *r, fuzz_in *in)
{
    qs_scalar g[QS_ROTOR_COUNT];
    bool ok = true;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const uint8_t b = fuzz_u8(in);
        g[i] = b == 254 ? (qs_scalar)NAN : b == 253 ? QS_K(-0.25) : b == 252 ? QS_K(1.5)
                                                                 : (qs_scalar)b / QS_K(251.0);
        ok = ok && g[i] >= 0 && g[i] <= 1;
    }
    const qs_err err = qs_vehicle_set_rotor_gains(&r->v, &r->frame, g);
    FUZZ_CHECK(err == (ok ? QS_OK : QS_ERR_ARG), "qs_vehicle_set_rotor_gains: [0, 1] only");
}

static void fly(run *r, fuzz_in *in, qs_scalar hover)
{
    const qs_scalar w = r->v.omega_max_rad_s;
    qs_scalar cmd[QS_ROTOR_COUNT] = { 0, 0, 0, 0 };
    while (r->steps_left > 0 && in->n > 0) {
        const uint8_t op = fuzz_u8(in);
        int hold = 1;
        switch (op & 3u) {
        case 0:
            for (int i = 0; i < QS_ROTOR_COUNT; i++)
                cmd[i] = (qs_scalar)fuzz_u8(in) / QS_K(255.0) * w;
            hold = 1 + fuzz_u8(in);
            break;
        case 1:
            set_gains(r, in);
            hold = 1 + (op >> 2);
            break;
        case 2:
            for (int i = 0; i < QS_ROTOR_COUNT; i++)
                cmd[i] = fuzz_bits_scalar(in);
            break;
        default:
            for (int i = 0; i < QS_ROTOR_COUNT; i++)
                cmd[i] = command_of(in, (uint8_t)(fuzz_u8(in) % 24u), w, hover);
            hold = 1 + 8 * fuzz_u8(in);
            break;
        }
        for (int k = 0; k < hold && r->steps_left > 0; k++)
            one_step(r, cmd);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in in = { data, size };
    const uint8_t b0 = fuzz_u8(&in);
    const qs_model_id model = (b0 & 1u) ? QS_MODEL_RIGID : QS_MODEL_PAPER;
    const bool ground = (b0 & 2u) == 0, strict = (b0 & 16u) != 0;
    const unsigned frame_pick = (b0 >> 2) & 3u;
    const unsigned dt_pick = b0 >> 5;
    const qs_scalar dt = dt_pick < 7 ? (qs_scalar)DT[dt_pick] : fuzz_bits_scalar(&in);

    qs_params base, p;
    const uint8_t b1 = fuzz_u8(&in);
    FUZZ_CHECK(qs_params_preset(qs_param_preset_names[(b1 >> 3) % 5u], &base) == QS_OK, "preset");
    p = base;
    for (unsigned k = 0; k < (b1 & 7u); k++)
        override(&in, &p, &base);
    if (qs_params_validate(&p, strict, NULL) != QS_OK)
        return 0;

    static run r;
    memset(&r, 0, sizeof r);
    r.rigid = model == QS_MODEL_RIGID;
    if (frame_pick < QS_FRAME_COUNT) {
        bool quadrants[4] = { false, false, false, false };
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            const qs_scalar x = p.rotor_x_m[i], y = p.rotor_y_m[i];
            if (x != 0 && y != 0)
                quadrants[(x > 0 ? 0 : 2) + (y > 0 ? 0 : 1)] = true;
        }
        const bool one_each = quadrants[0] && quadrants[1] && quadrants[2] && quadrants[3];
        const qs_err fe = qs_frame_preset((qs_frame_id)frame_pick, &p, &r.frame);
        FUZZ_CHECK(fe == (one_each ? QS_OK : QS_ERR_GEOMETRY), "qs_frame_preset: by quadrant");
        if (fe != QS_OK)
            return 0;
    } else {
        FUZZ_CHECK(qs_frame_from_params(&p, &r.frame) == QS_OK, "qs_frame_from_params");
    }
    const qs_vehicle_opts opts = { .no_ground = !ground };
    const qs_err err = qs_vehicle_init_opts(&r.v, model, &p, &r.frame, dt, &opts);
    qs_step_report rep;
    const qs_err sc = qs_step_check(&p, &r.frame, r.rigid, r.rigid && ground, dt, &rep);
    if (err == QS_OK)
        FUZZ_CHECK(sc == QS_OK, "qs_vehicle_init_opts accepts a step qs_step_check refuses");
    if (err == QS_ERR_STEP_UNSTABLE)
        FUZZ_CHECK(sc == QS_ERR_STEP_UNSTABLE && rep.failed != QS_STIFF_NONE,
                   "qs_vehicle_init_opts refuses a step qs_step_check accepts");
    if (err != QS_OK)
        return 0;

    const uint8_t ic_byte = fuzz_u8(&in);
    if (ic_byte != 0) {
        qs_scalar ic[QS_IC_COUNT];
        for (size_t i = 0; i < QS_IC_COUNT; i++)
            ic[i] = ic_value(&in, qs_model_ic_kind(model, i), &p);
        size_t bad = 0;
        const qs_err ie = qs_vehicle_check_ic(model, &p, ic, &bad);
        FUZZ_CHECK(ie == QS_OK || ie == QS_ERR_RANGE || ie == QS_ERR_NONFINITE, "qs_vehicle_check_ic result");
        FUZZ_CHECK(bad < QS_IC_COUNT, "qs_vehicle_check_ic: bad index");
        if (ie == QS_OK)
            qs_vehicle_set_ic(&r.v, ic);
    }
    if ((ic_byte & 1u) == 0) {
        FUZZ_CHECK(qs_vehicle_rest_on_ground(&r.v) == QS_OK, "qs_vehicle_rest_on_ground");
        qs_scalar depth, limit;
        const qs_err ge = qs_vehicle_check_ground_start(&r.v, &depth, &limit);
        /* Upright (body z up) and not pushed down by its thrust, the load is at most M g. */
        const qs_scalar *q = &r.v.x[QS_RIGID_QW];
        const bool upright = !r.rigid || QS_K(1.0) - QS_K(2.0) * (q[1] * q[1] + q[2] * q[2]) >= 0;
        FUZZ_CHECK(ge == QS_OK || (ge == QS_ERR_RANGE && !upright),
                   "a vehicle put at rest upright is refused by the ground-start check");
        if (ge != QS_OK)
            return 0;
    }
    /* The sensors with their realism, as run sets them up (a rate above the step's: plain). */
    if (qs_sensors_setup(&r.sens, &p, (uint64_t)(b1 >> 3), dt) != QS_OK)
        qs_sensors_init(&r.sens, &p, (uint64_t)(b1 >> 3));
    if (r.rigid) {
        qs_sensor_truth t0;
        FUZZ_CHECK(qs_vehicle_truth(&r.v, &t0) == QS_OK, "qs_vehicle_truth");
        qs_sensors_update(&r.sens, &t0);
    }
    build_faults(&in, &r.plan, p.omega_max_rad_s, (double)dt);
    hal_faults_init(&r.faults, &r.plan, &r.frame, r.rigid ? &r.sens : NULL);
    FUZZ_CHECK(hal_faults_update(&r.faults, &r.v) == QS_OK, "hal_faults_update");
    r.steps_left = MAX_STEPS;
    fly(&r, &in, qs_params_hover_omega_rad_s(&p));
    return 0;
}
