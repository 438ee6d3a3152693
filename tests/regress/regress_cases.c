#include "regress_cases.h"

#include <string.h>

#include "hal/esc.h"
#include "qs/params.h"
#include "qs/trim.h"

/* How a case drives its motors. */
typedef enum drive {
    DRIVE_OMEGA = 0, /* ideal motors held at omega (as quadsim run --omega) */
    DRIVE_ESC,       /* ESC inputs held over the run (as --esc P --cmd ...) */
    DRIVE_SCENARIO   /* a built-in scenario (as --scenario NAME) */
} drive;

typedef struct regress_case {
    const char *name;
    const char *preset; /* NULL: paper-table1 */
    qs_model_id model;
    drive drive;
    bool no_ground;
    hal_esc_protocol protocol; /* DRIVE_ESC */
    hal_scenario_id scenario;  /* DRIVE_SCENARIO */
    double value[QS_ROTOR_COUNT]; /* omega (rad/s), pulse (us) or DShot value */
    double ic[QS_IC_COUNT];       /* as --ic (model's initial-condition order) */
    uint32_t steps;               /* at dt = 1 ms */
    bool effects;                 /* every physical effect on, the sensors hashed too */
} regress_case;

/* Initial-condition indices used below (qs_model_ic_name order). */
enum { P_Z = 4, P_PHI = 6, P_DPHI = 7, P_THETA = 8, P_DPSI = 11 };
enum { R_Z = 2, R_PHI = 6, R_THETA = 7, R_PSI = 8, R_P = 9, R_Q = 10, R_R = 11 };

/*
 * Lengths: long enough that every phase of each scenario runs (the scenarios' own lengths),
 * short enough that the soft-float Cortex-M3 image finishes in seconds under QEMU.
 */
static const regress_case cases[REGRESS_CASE_COUNT] = {
    { .name = "paper-omega-hover-dphi", .model = QS_MODEL_PAPER, .drive = DRIVE_OMEGA,
      .value = { 809.9908, 809.9908, 809.9908, 809.9908 }, .ic = { [P_DPHI] = 0.1 },
      .steps = 2000 },
    { .name = "paper-omega-tilted", .model = QS_MODEL_PAPER, .drive = DRIVE_OMEGA,
      .value = { 830, 790, 815, 800 },
      .ic = { [P_Z] = 1.0, [P_PHI] = 0.1, [P_THETA] = 0.05, [P_DPSI] = 0.2 }, .steps = 3000 },
    { .name = "paper-esc-pwm", .model = QS_MODEL_PAPER, .drive = DRIVE_ESC,
      .protocol = HAL_ESC_PWM, .value = { 1500, 1520, 1480, 1510 }, .steps = 3000 },
    { .name = "paper-esc-dshot600", .model = QS_MODEL_PAPER, .drive = DRIVE_ESC,
      .protocol = HAL_ESC_DSHOT600, .value = { 1420, 1420, 1420, 1420 }, .steps = 3000 },
    /* As quadsim run --scenario: the rigid model's default vehicle, resting on the ground. */
    { .name = "rigid-takeoff-hover-land", .preset = "x500", .model = QS_MODEL_RIGID,
      .drive = DRIVE_SCENARIO, .scenario = HAL_SCENARIO_TAKEOFF_HOVER_LAND, .steps = 12000 },
    { .name = "rigid-roll-step", .preset = "crazyflie", .model = QS_MODEL_RIGID,
      .drive = DRIVE_SCENARIO, .scenario = HAL_SCENARIO_ROLL_STEP, .steps = 5000 },
    { .name = "rigid-omega-tumble", .model = QS_MODEL_RIGID, .drive = DRIVE_OMEGA,
      .no_ground = true, .value = { 830, 790, 815, 800 },
      .ic = { [R_Z] = 10, [R_PHI] = 0.3, [R_THETA] = -0.2, [R_PSI] = 0.5, [R_P] = 1.0,
              [R_Q] = -0.5, [R_R] = 0.3 },
      .steps = 3000 },
    /* Every physical effect on (README "Effects"): the aerodynamics in a gusty wind, a real
       pack, and the sensors' realism (their noise generators in double: soft-float on the
       M3 and M4F, hardware on the host and the M7, the same bits). */
    { .name = "rigid-effects-gusty", .preset = "x500", .model = QS_MODEL_RIGID,
      .drive = DRIVE_OMEGA, .no_ground = true, .value = { 780, 760, 775, 765 },
      .ic = { [R_Z] = 10, [R_PHI] = 0.1, [R_P] = 0.2 }, .steps = 1000, .effects = true },
};

/* The effects of the rigid-effects case, over its preset. */
static void all_effects(qs_params *p)
{
    p->drag_lin_x_n_s_m = p->drag_lin_y_n_s_m = p->drag_lin_z_n_s_m = QS_K(0.1);
    p->drag_quad_x_n_s2_m2 = p->drag_quad_y_n_s2_m2 = p->drag_quad_z_n_s2_m2 = QS_K(0.02);
    p->wind_x_m_s = QS_K(3.0);
    p->wind_y_m_s = QS_K(-1.0);
    p->turb_sigma_u_m_s = p->turb_sigma_v_m_s = QS_K(1.0);
    p->turb_sigma_w_m_s = QS_K(0.5);
    p->battery_capacity_ah = QS_K(1.0);
    p->battery_resistance_ohm = QS_K(0.05);
    p->gyro_noise_density_rad_s_rthz = QS_K(8.7e-4);
    p->accel_noise_density_m_s2_rthz = QS_K(6.4e-3);
    p->gyro_bias_walk_rad_s2_rthz = QS_K(4e-5);
    p->accel_bias_walk_m_s3_rthz = QS_K(6e-3);
    p->gyro_range_rad_s = QS_K(34.9);
    p->accel_range_m_s2 = QS_K(20.0); /* low enough that some samples clip */
    p->vib_accel_m_s2_per_rad2_s2 = QS_K(1e-5);
    p->vib_gyro_rad_s_per_rad2_s2 = QS_K(3e-8);
    p->imu_rate_hz = QS_K(500.0);
    p->imu_decimation = QS_K(2.0);
    p->mag_noise_t = QS_K(1e-7);
    p->gps_rate_hz = QS_K(10.0);
    p->gps_latency_s = QS_K(0.1);
    p->gps_pos_noise_m = QS_K(0.5);
    p->gps_alt_noise_m = QS_K(0.8);
    p->gps_vel_noise_m_s = QS_K(0.05);
}

#define DT_S 0.001
#define DT_US 1000u

const char *regress_case_name(unsigned i)
{
    return i < REGRESS_CASE_COUNT ? cases[i].name : NULL;
}

/* The platform's clock is the step count: t_k = k dt exactly, as quadsim run's. */
static uint32_t run_micros(void *context)
{
    const regress_run *r = context;
    return (uint32_t)r->vehicle.steps * r->dt_us;
}

static bool run_read_input(void *context, unsigned channel, hal_input *out)
{
    regress_run *r = context;
    if (channel >= QS_ROTOR_COUNT)
        return false;
    if (r->script_inputs) {
        const hal_script_cmd *c = hal_script_at(&r->script, &r->cursor, r->vehicle.steps);
        if (c == NULL)
            return false; /* before the first command: no signal */
        hal_script_input(&r->script, c, channel, &out->kind, &out->pulse_us, &out->dshot);
        return true;
    }
    *out = r->inputs[channel];
    return true;
}

static int run_publish(void *context, const qs_vehicle *v)
{
    (void)context;
    (void)v;
    return 0;
}

qs_err regress_begin(regress_run *r, unsigned i)
{
    if (r == NULL || i >= REGRESS_CASE_COUNT)
        return QS_ERR_ARG;
    const regress_case *c = &cases[i];
    memset(r, 0, sizeof *r);
    r->index = i;
    r->dt_us = DT_US;
    r->total_steps = c->steps;
    r->hash = REGRESS_FNV_OFFSET;

    qs_params p;
    qs_err err = qs_params_preset(c->preset != NULL ? c->preset : "paper-table1", &p);
    if (err != QS_OK)
        return err;
    if (c->effects)
        all_effects(&p);
    qs_frame frame; /* paper-table1: the paper's numbering; a vehicle: its own */
    if ((err = c->preset != NULL ? qs_frame_from_params(&p, &frame)
                                 : qs_frame_preset(QS_FRAME_PAPER, &p, &frame)) != QS_OK)
        return err;
    const qs_vehicle_opts opts = { .no_ground = c->no_ground, .seed = 7, .fixed = REGRESS_FIXED };
    err = qs_vehicle_init_opts(&r->vehicle, c->model, &p, &frame, QS_K(DT_S), &opts);
    if (err != QS_OK)
        return err;
    r->sensed = c->effects;
    if (r->sensed && (err = qs_sensors_setup(&r->sensors, &p, 7, QS_K(DT_S))) != QS_OK)
        return err;

    qs_scalar ic[QS_IC_COUNT];
    for (size_t k = 0; k < QS_IC_COUNT; k++)
        ic[k] = (qs_scalar)c->ic[k];
    hal_esc_protocol proto = c->protocol;
    if (c->drive == DRIVE_OMEGA) {
        for (int m = 0; m < QS_ROTOR_COUNT; m++) {
            r->omega_cmd[m] = (qs_scalar)c->value[m];
            ic[QS_IC_ROTOR1 + m] = r->omega_cmd[m]; /* ideal motors: at speed from t = 0 */
        }
    } else if (c->drive == DRIVE_ESC) {
        for (int m = 0; m < QS_ROTOR_COUNT; m++) {
            hal_input *in = &r->inputs[m];
            if (hal_esc_protocol_is_pulse(proto)) {
                in->kind = HAL_INPUT_PULSE_US;
                in->pulse_us = (qs_scalar)c->value[m];
            } else {
                in->kind = HAL_INPUT_DSHOT_VALUE;
                in->dshot = (uint16_t)c->value[m];
            }
        }
    } else {
        qs_trim trim;
        if ((err = qs_trim_hover(&r->vehicle, &p, &trim)) != QS_OK ||
            (err = hal_scenario_build(c->scenario, &p, &frame, trim.omega_rad_s, &r->script)) !=
                QS_OK)
            return err;
        proto = r->script.protocol;
        hal_script_bind(&r->script, DT_S);
        r->script_inputs = true;
    }
    qs_vehicle_set_ic(&r->vehicle, ic);
    if (c->drive == DRIVE_SCENARIO)
        (void)qs_vehicle_rest_on_ground(&r->vehicle);
    if (r->sensed) {
        qs_sensor_truth t;
        (void)qs_vehicle_truth(&r->vehicle, &t);
        qs_sensors_update(&r->sensors, &t);
    }

    if (c->drive != DRIVE_OMEGA) {
        r->use_loop = true;
        r->platform.context = r;
        r->platform.micros = run_micros;
        r->platform.read_input = run_read_input;
        r->platform.publish = run_publish;
        hal_esc_config cfg;
        hal_esc_config_default(&cfg, proto);
        err = hal_loop_init(&r->loop, &r->platform, &r->vehicle, &p, &cfg);
    }
    return err;
}

static uint64_t hash_state(uint64_t h, const qs_scalar *x, size_t n)
{
    for (size_t i = 0; i < n; i++) {
#if QS_SCALAR_FLOAT
        union { qs_scalar f; uint32_t u; } b;
#else
        union { qs_scalar f; uint64_t u; } b;
#endif
        b.f = x[i];
        for (unsigned k = 0; k < sizeof b.u; k++) {
            const unsigned char byte = (unsigned char)(b.u >> (8u * k));
            h = regress_fnv1a(h, &byte, 1);
        }
    }
    return h;
}

#if QS_VEHICLE_FIXED
/* The fixed-point backend's own integer state (LSB first), every bit of it: its mirror in
   v->x is rounded to the scalar. */
static uint64_t hash_q(uint64_t h, const int32_t *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (unsigned k = 0; k < 4; k++) {
            const unsigned char byte = (unsigned char)((uint32_t)x[i] >> (8u * k));
            h = regress_fnv1a(h, &byte, 1);
        }
    return h;
}
#endif

int regress_step(regress_run *r)
{
    if (r->use_loop)
        (void)hal_loop_tick(&r->loop);
    else
        qs_vehicle_step(&r->vehicle, r->omega_cmd);
#if QS_VEHICLE_FIXED
    if (r->vehicle.cls->fixed)
        r->hash = hash_q(r->hash, r->vehicle.m.q.paper.x, QS_PAPER_NX);
    else
#endif
        r->hash = hash_state(r->hash, r->vehicle.x, qs_model_state_size(r->vehicle.model));
    if (r->sensed) {
        qs_sensor_truth t;
        (void)qs_vehicle_truth(&r->vehicle, &t);
        qs_sensors_update(&r->sensors, &t);
        qs_sensor_sample s;
        qs_sensors_read(&r->sensors, &t, &s);
        qs_scalar extra[18];
        memcpy(extra, s.gyro_rad_s, sizeof s.gyro_rad_s);
        memcpy(&extra[3], s.accel_m_s2, sizeof s.accel_m_s2);
        memcpy(&extra[6], s.mag_t, sizeof s.mag_t);
        memcpy(&extra[9], s.gps_pos_m, sizeof s.gps_pos_m);
        memcpy(&extra[12], s.gps_vel_m_s, sizeof s.gps_vel_m_s);
        extra[15] = s.baro_pa;
        extra[16] = r->vehicle.battery.voltage_v;
        extra[17] = r->vehicle.m.rigid.wind_w_m_s[0];
        r->hash = hash_state(r->hash, extra, 18);
    }
    return r->vehicle.steps < r->total_steps ? 1 : 0;
}

uint64_t regress_fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 0x100000001b3u;
    }
    return h;
}

static const char hexdig[] = "0123456789abcdef";

static size_t put_str(char *out, const char *s)
{
    size_t n = strlen(s);
    memcpy(out, s, n);
    return n;
}

static size_t put_udec(char *out, uint32_t v)
{
    char tmp[10];
    size_t n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0);
    for (size_t i = 0; i < n; i++)
        out[i] = tmp[n - 1 - i];
    return n;
}

size_t regress_hexfloat(char *out, double x)
{
    union { double f; uint64_t u; } b;
    b.f = x;
    const bool neg = (b.u >> 63) != 0;
    const int e = (int)((b.u >> 52) & 0x7ffu);
    uint64_t mant = b.u & 0xfffffffffffffu;
    size_t n = 0;
    if (neg)
        out[n++] = '-';
    if (e == 0x7ff) {
        n += put_str(out + n, mant != 0 ? "nan" : "inf");
        out[n] = '\0';
        return n;
    }
    /* glibc: normals 0x1.<hex>p<e-1023>, subnormals 0x0.<hex>p-1022, zero 0x0p+0. */
    int exp2 = e == 0 ? (mant == 0 ? 0 : -1022) : e - 1023;
    n += put_str(out + n, e == 0 ? "0x0" : "0x1");
    if (mant != 0) {
        int digits = 13;
        while ((mant & 0xfu) == 0) { /* trailing zero nibbles are not printed */
            mant >>= 4;
            digits--;
        }
        out[n++] = '.';
        for (int d = digits - 1; d >= 0; d--)
            out[n++] = hexdig[(mant >> (4 * d)) & 0xfu];
    }
    out[n++] = 'p';
    out[n++] = exp2 < 0 ? '-' : '+';
    n += put_udec(out + n, (uint32_t)(exp2 < 0 ? -exp2 : exp2));
    out[n] = '\0';
    return n;
}

void regress_skip_line(unsigned i, qs_err err, char line[REGRESS_LINE_MAX])
{
    size_t n = 0;
    n += put_str(line + n, "case ");
    n += put_str(line + n, regress_case_name(i));
    n += put_str(line + n, " not run: ");
    n += put_str(line + n, qs_strerror(err));
    line[n++] = '\n';
    line[n] = '\0';
}

void regress_line(const regress_run *r, char line[REGRESS_LINE_MAX])
{
    size_t n = 0;
    n += put_str(line + n, "case ");
    n += put_str(line + n, cases[r->index].name);
    n += put_str(line + n, " steps ");
    n += put_udec(line + n, (uint32_t)r->vehicle.steps);
    n += put_str(line + n, " hash ");
    for (int d = 15; d >= 0; d--)
        line[n++] = hexdig[(r->hash >> (4 * d)) & 0xfu];
    n += put_str(line + n, " x");
    const size_t nx = qs_model_state_size(r->vehicle.model);
    for (size_t i = 0; i < nx; i++) {
        line[n++] = ' ';
        n += regress_hexfloat(line + n, (double)r->vehicle.x[i]);
    }
    line[n++] = '\n';
    line[n] = '\0';
}
