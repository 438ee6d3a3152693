/*
 * The built-in scenarios (hal/script.h, hal/src/scenario.c) flown as quadsim run --scenario
 * flies them: preset -> rotor table -> rigid vehicle (dt 1 ms, ground on) -> hover trim ->
 * script -> resting on the ground -> the HAL's fixed-step loop, PWM through the ESCs, on a
 * platform whose clock is the step count (as tests/regress/regress_cases.c).
 *
 * What is checked is what the scenarios promise: takeoff-hover-land climbs g e (1 s)^2,
 * hovers still, touches down softly and ends at rest where it started, level, on every
 * preset; a vehicle with little headroom flies it scaled down, one with too little is
 * refused; roll-step leaves a bank of the sign the rotor layout gives; a build is
 * deterministic and well formed; bad arguments are refused.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hal/esc.h"
#include "hal/loop.h"
#include "hal/motor.h"
#include "hal/script.h"
#include "qs/model_rigid.h"
#include "qs/params.h"
#include "qs/trim.h"
#include "qs/vehicle.h"
#include "qs_test.h"

/* float: the state's round-off is ~1e-7 relative, not ~1e-16. */
#if QS_SCALAR_FLOAT
#define TOL(d, f) (f)
#else
#define TOL(d, f) (d)
#endif

#define DT_S 0.001
#define DT_US 1000u

/* Script command indices of takeoff-hover-land (plan() in scenario.c). */
enum { CMD_CLIMB = 1, CMD_HOVER = 3, CMD_DESCEND = 4, CMD_ON_GROUND = 8 };

/* One scenario run: what regress_begin sets up for a DRIVE_SCENARIO case. */
typedef struct flight {
    qs_params p;
    qs_frame frame;
    qs_vehicle v;
    qs_trim trim;
    hal_script script;
    size_t cursor;
    hal_platform pf;
    hal_loop loop;
} flight;

static uint32_t fl_micros(void *ctx)
{
    const flight *f = ctx;
    return (uint32_t)f->v.steps * DT_US;
}

static bool fl_read_input(void *ctx, unsigned ch, hal_input *out)
{
    flight *f = ctx;
    if (ch >= QS_ROTOR_COUNT)
        return false;
    const hal_script_cmd *c = hal_script_at(&f->script, &f->cursor, f->v.steps);
    if (c == NULL)
        return false;
    hal_script_input(&f->script, c, ch, &out->kind, &out->pulse_us, &out->dshot);
    return true;
}

static int fl_publish(void *ctx, const qs_vehicle *v)
{
    (void)ctx;
    (void)v;
    return 0;
}

/* Load preset name (paper-table1: the paper's numbering, as regress does). */
static qs_err load(const char *name, qs_params *p, qs_frame *frame)
{
    qs_err err = qs_params_preset(name, p);
    if (err != QS_OK)
        return err;
    return strcmp(name, "paper-table1") == 0 ? qs_frame_preset(QS_FRAME_PAPER, p, frame)
                                             : qs_frame_from_params(p, frame);
}

/* Set f up with f->p and f->frame filled: vehicle, trim, script id, rest, loop. */
static qs_err begin(flight *f, hal_scenario_id id)
{
    const qs_vehicle_opts opts = { .no_ground = false };
    qs_err err = qs_vehicle_init_opts(&f->v, QS_MODEL_RIGID, &f->p, &f->frame, QS_K(DT_S), &opts);
    if (err != QS_OK)
        return err;
    if ((err = qs_trim_hover(&f->v, &f->p, &f->trim)) != QS_OK)
        return err;
    if ((err = hal_scenario_build(id, &f->p, &f->frame, f->trim.omega_rad_s, &f->script)) != QS_OK)
        return err;
    hal_script_bind(&f->script, DT_S);
    f->cursor = 0;
    const qs_scalar ic[QS_IC_COUNT] = { 0 };
    qs_vehicle_set_ic(&f->v, ic);
    if ((err = qs_vehicle_rest_on_ground(&f->v)) != QS_OK)
        return err;
    f->pf.context = f;
    f->pf.micros = fl_micros;
    f->pf.read_input = fl_read_input;
    f->pf.publish = fl_publish;
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, f->script.protocol);
    return hal_loop_init(&f->loop, &f->pf, &f->v, &f->p, &cfg);
}

static double X(const flight *f, int i)
{
    return (double)f->v.x[i];
}

/* Nothing the ESCs or the vehicle took in was clamped, rejected or lost. */
static void check_inputs_clean(const flight *f, const char *name)
{
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const hal_esc_counters *c = &f->loop.esc[i].count;
        /* One valid pulse per tick: the script's first command is at t = 0. */
        QS_CHECK_INT(c->valid, f->v.steps);
        QS_CHECK_INT(c->clamped, 0);
        QS_CHECK_INT(c->invalid, 0);
        QS_CHECK_INT(c->signal_losses, 0);
        QS_CHECK_INT(c->disarmed_drops, 0);
        QS_CHECK_INT(c->dshot_commands, 0);
        QS_CHECK_INT(c->bad_checksum, 0);
    }
    QS_CHECK_INT(f->v.cmd_invalid, 0);
    QS_CHECK_INT(f->v.cmd_clamped, 0);
    QS_CHECK(!f->v.guard.tripped);
    if (f->v.guard.tripped)
        fprintf(stderr, "%s: divergence guard tripped at step %llu\n", name,
                (unsigned long long)f->v.guard.step);
}

/* What one takeoff-hover-land flight measured. */
typedef struct thl_result {
    bool ok;             /* the set-up worked and the flight ran its 12 s */
    bool left_ground;
    double climb_m;      /* max height above the start */
    double hover_vz_max; /* max |vz| over the hover window */
    double hover_dz_m;   /* max - min height over it */
    double touch_vz;     /* vz when the gear first reaches the ground again (< 0: down) */
    double touch_s;      /* and when */
    double end_dz_m;     /* height at 12 s minus the start */
    double end_speed;    /* |v| at 12 s */
    double end_rate;     /* |w| at 12 s */
    double quat_max;     /* max |qx|, |qy|, |qz| over the flight */
    double rate_max;     /* max |p|, |q|, |r| over the flight */
    double acc_end[3];   /* accelerometer at 12 s */
} thl_result;

/* Fly takeoff-hover-land for f (p and frame filled) for 12 s, measuring as it goes. */
static thl_result fly_thl(flight *f, const char *name)
{
    thl_result r;
    memset(&r, 0, sizeof r);
    const qs_err err = begin(f, HAL_SCENARIO_TAKEOFF_HOVER_LAND);
    QS_CHECK_INT(err, QS_OK);
    if (err != QS_OK) {
        fprintf(stderr, "%s: set-up failed (%d)\n", name, (int)err);
        return r;
    }
    QS_CHECK(f->script.end_s == 12.0);
    /* cmd[CMD_HOVER] is the hover: every rotor at its trim speed, k = 1. */
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const double hover_us =
            1000.0 + 1000.0 * hal_motor_command_for(&f->p, (double)f->trim.omega_rad_s[i]);
        QS_CHECK_NEAR(f->script.cmd[CMD_HOVER].v[i], hover_us, TOL(1e-9, 1e-3));
    }
    const double gear_z = (double)f->p.gear_z_m;
    const double z0 = X(f, QS_RIGID_Z);
    /* The hover window: from 0.5 s after the hover command (its brake transient settled,
       SETTLE_S in scenario.c) for 2 s, inside the hover (the descent starts at +3 s). */
    const uint64_t hover0 = hal_step_at(f->script.cmd[CMD_HOVER].t_s + 0.5, DT_S);
    const uint64_t hover1 = hover0 + 2000;
    QS_CHECK(hover1 < f->script.cmd[CMD_DESCEND].step);
    double hz_min = INFINITY, hz_max = -INFINITY;
    bool touched = false;
    r.climb_m = -INFINITY;
    const uint64_t steps = 12000;
    while (f->v.steps < steps) {
        if (hal_loop_tick(&f->loop) != 0)
            break;
        const double z = X(f, QS_RIGID_Z), vz = X(f, QS_RIGID_VZ);
        /* Level (checked below): the gear's lowest points are at z - gear_z. */
        const double low = z - gear_z;
        r.climb_m = fmax(r.climb_m, z - z0);
        if (low > 0)
            r.left_ground = true;
        else if (r.left_ground && !touched) {
            touched = true;
            r.touch_vz = vz;
            r.touch_s = (double)f->v.steps * DT_S;
        }
        if (f->v.steps >= hover0 && f->v.steps <= hover1) {
            r.hover_vz_max = fmax(r.hover_vz_max, fabs(vz));
            hz_min = fmin(hz_min, z);
            hz_max = fmax(hz_max, z);
        }
        for (int i = QS_RIGID_QX; i <= QS_RIGID_QZ; i++)
            r.quat_max = fmax(r.quat_max, fabs(X(f, i)));
        for (int i = QS_RIGID_P; i <= QS_RIGID_R; i++)
            r.rate_max = fmax(r.rate_max, fabs(X(f, i)));
    }
    QS_CHECK_INT(f->v.steps, steps);
    r.ok = f->v.steps == steps;
    r.hover_dz_m = hz_max - hz_min;
    r.end_dz_m = X(f, QS_RIGID_Z) - z0;
    r.end_speed = sqrt(X(f, QS_RIGID_VX) * X(f, QS_RIGID_VX) +
                       X(f, QS_RIGID_VY) * X(f, QS_RIGID_VY) +
                       X(f, QS_RIGID_VZ) * X(f, QS_RIGID_VZ));
    r.end_rate = sqrt(X(f, QS_RIGID_P) * X(f, QS_RIGID_P) + X(f, QS_RIGID_Q) * X(f, QS_RIGID_Q) +
                      X(f, QS_RIGID_R) * X(f, QS_RIGID_R));
    qs_scalar acc[3];
    qs_rigid_specific_force(&f->v.m.rigid, &f->v.contact, f->v.x, acc);
    for (int i = 0; i < 3; i++)
        r.acc_end[i] = (double)acc[i];
    if (!touched)
        fprintf(stderr, "%s: never touched down again\n", name);
    QS_CHECK(touched);
    check_inputs_clean(f, name);
    printf("%-12s climb %.4f m, hover |vz| max %.2e m/s dz %.2e m, touchdown %.4f m/s "
           "at %.3f s (script's %.3f s), end dz %.2e m |v| %.2e m/s, max |q_xyz| %.1e "
           "|w| %.1e\n",
           name, r.climb_m, r.hover_vz_max, r.hover_dz_m, -r.touch_vz, r.touch_s,
           f->script.cmd[CMD_ON_GROUND].t_s, r.end_dz_m, r.end_speed, r.quat_max, r.rate_max);
    return r;
}

/* The promises of takeoff-hover-land for full steps (e = 0.15) or scaled ones (climb
   bounds given: a scaled climb is smaller). */
static void check_thl(const thl_result *r, double climb_lo, double climb_hi)
{
    if (!r->ok)
        return;
    QS_CHECK(r->left_ground);
    /* Climb 1 s at 1 + e: v = g e 1 s = 1.47 m/s, h = g e / 2 = 0.74 m; brake at 1 - e until
       stopped, another 1 s (same deceleration): h = g e 1 s^2 = 1.471 m, the apex the
       scenario solves its climb's length for on the vertical model (whatever the motor
       lag). The bounds given are +-2 % of it: the vertical model against the rigid one
       (measured: 1.4718 .. 1.4788 m on the presets). */
    QS_CHECK(r->climb_m >= climb_lo);
    QS_CHECK(r->climb_m <= climb_hi);
    /* Hover: the brake ends where the vertical model has v = 0; the rigid model flies the
       same dynamics, so what is left is the bisection's resolution (0.5 ms of the brake's
       g e = 1.47 m/s^2: 0.7 mm/s) and the two integrators' difference (x500: 0.3 mm/s),
       ~1e-3 m/s. 1 cm/s and 2 cm over 2 s allow 10 times that. */
    QS_CHECK(r->hover_vz_max < 0.01);
    QS_CHECK(r->hover_dz_m < 0.02);
    /* Down 1 s at 1 - e/3: sink g e/3 1 s = 0.49 m/s; the flare at 1 + e/3 for 0.75 s takes
       0.37 m/s of it: touchdown ~0.12 m/s (e = 0.1: 0.08 m/s). 0.05 .. 0.25 m/s brackets
       both by a factor ~2. */
    QS_CHECK(r->touch_vz < -0.05);
    QS_CHECK(r->touch_vz > -0.25);
    /* At 12 s: rotors stopped since touch + 0.6 s (8.9 .. 10.2 s); the contact's heave mode
       (sqrt(g / 0.5 mm) = 140 rad/s, damping ratio 0.7) decays as exp(-98 t): after 1.5 s
       every motion is at round-off: back at the static sink of the start, still, the
       accelerometer reading (0, 0, g). float: a speed whose step v dt is under half an ulp
       of z (x500's z = 0.23 m: ulp 1.5e-8 m, |v| < 7.5e-6 m/s) moves nothing and can hang
       on at a fixed point of the rounded contact (x500 float: 6.6e-6 m/s): 1e-5 m/s. */
    QS_CHECK(fabs(r->end_dz_m) < TOL(1e-6, 1e-5));
    QS_CHECK(r->end_speed < TOL(1e-6, 1e-5));
    QS_CHECK(r->end_rate < TOL(1e-6, 1e-5));
    QS_CHECK_NEAR(r->acc_end[0], 0.0, TOL(1e-6, 1e-4));
    QS_CHECK_NEAR(r->acc_end[1], 0.0, TOL(1e-6, 1e-4));
    QS_CHECK_NEAR(r->acc_end[2], 9.80665, TOL(1e-6, 1e-4));
    /* Every rotor gets the same fraction of its own hover thrust, so a trimmed vehicle has
       no torque: the attitude moves by round-off only (double: 1e-16 relative torque,
       iris 2.5e-13 in q and 1.4e-10 rad/s). float: the trim's rounding (1e-7 relative of
       0.5 N m, on iris's unequal front and rear speeds) leaves ~3e-6 rad/s^2, a pitch of
       ~1e-4 rad by the touchdown, which the gear's stiff contact (140 rad/s) rights at
       ~140 * 1e-4 = 0.014 rad/s (iris float: 0.027 rad/s at the touch): 0.05 rad/s. */
    QS_CHECK(r->quat_max < TOL(1e-9, 1e-3));
    QS_CHECK(r->rate_max < TOL(1e-9, 5e-2));
}

/* 1. Every preset flies takeoff-hover-land. */
static void test_presets(double *x500_climb)
{
    static const char *const names[] = { "x500", "iris", "crazyflie", "quad-5inch",
                                         "paper-table1" };
    static flight f;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        memset(&f, 0, sizeof f);
        QS_CHECK_INT(load(names[k], &f.p, &f.frame), QS_OK);
        const thl_result r = fly_thl(&f, names[k]);
        check_thl(&r, 0.98 * 9.80665 * 0.15, 1.02 * 9.80665 * 0.15);
        if (k == 0)
            *x500_climb = r.climb_m;
    }
}

/* 2. Less headroom: steps scaled to half of it; too little: refused. */
static void test_headroom(double full_climb)
{
    static flight f;
    /* Thrust-to-weight 1.2 at omega_max = hover sqrt(1.2): headroom h = 0.2, e = h / 2 = 0.1. */
    memset(&f, 0, sizeof f);
    QS_CHECK_INT(load("x500", &f.p, &f.frame), QS_OK);
    {
        static qs_vehicle v;
        qs_trim t;
        QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_RIGID, &f.p, &f.frame, QS_K(DT_S)), QS_OK);
        QS_CHECK_INT(qs_trim_hover(&v, &f.p, &t), QS_OK);
        f.p.omega_max_rad_s = (qs_scalar)((double)t.omega_rad_s[0] * sqrt(1.2));
    }
    QS_CHECK_INT(qs_params_validate(&f.p, false, NULL), QS_OK);
    QS_CHECK_NEAR(qs_params_thrust_to_weight(&f.p), 1.2, TOL(1e-9, 1e-5));
    const thl_result r = fly_thl(&f, "x500 tw1.2");
    /* Heights go as e (v = g e t, t fixed): 0.1 / 0.15 of the full climb. */
    const double ratio = 0.1 / 0.15;
    check_thl(&r, 0.98 * 9.80665 * 0.15 * ratio, 1.02 * 9.80665 * 0.15 * ratio);
    if (r.ok && full_climb > 0) {
        printf("x500 tw1.2: climb ratio %.4f (e ratio %.4f)\n", r.climb_m / full_climb, ratio);
        QS_CHECK_REL(r.climb_m / full_climb, ratio, 0.02);
    }
    /* The climb command is 1 + e of hover thrust: Omega = hover sqrt(1.1). */
    QS_CHECK_NEAR(hal_motor_command_for(&f.p, (double)f.trim.omega_rad_s[0] * sqrt(1.1)),
                  ((double)f.script.cmd[CMD_CLIMB].v[0] - 1000.0) / 1000.0, TOL(1e-9, 1e-4));

    /* Thrust-to-weight 1.03: e = 0.015 < 0.02, nothing to climb with: QS_ERR_TRIM, and the
       output is not touched. */
    memset(&f, 0, sizeof f);
    QS_CHECK_INT(load("x500", &f.p, &f.frame), QS_OK);
    static qs_vehicle v;
    qs_trim t;
    QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_RIGID, &f.p, &f.frame, QS_K(DT_S)), QS_OK);
    QS_CHECK_INT(qs_trim_hover(&v, &f.p, &t), QS_OK);
    f.p.omega_max_rad_s = (qs_scalar)((double)t.omega_rad_s[0] * sqrt(1.03));
    QS_CHECK_INT(qs_params_validate(&f.p, false, NULL), QS_OK);
    QS_CHECK_NEAR(qs_params_thrust_to_weight(&f.p), 1.03, TOL(1e-9, 1e-5));
    static hal_script s, s0;
    memset(&s, 0xa5, sizeof s);
    memcpy(&s0, &s, sizeof s);
    for (int id = 0; id < HAL_SCENARIO_COUNT; id++) {
        QS_CHECK_INT(hal_scenario_build((hal_scenario_id)id, &f.p, &f.frame, t.omega_rad_s, &s),
                     QS_ERR_TRIM);
        QS_CHECK(memcmp(&s, &s0, sizeof s) == 0);
    }
}

/* Roll angle (rad) of unit quaternion q = (w, x, y, z), Z-Y-X Euler angles; and pitch, yaw. */
static void euler_of(const qs_vehicle *v, double *roll, double *pitch, double *yaw)
{
    const double w = (double)v->x[QS_RIGID_QW], x = (double)v->x[QS_RIGID_QX];
    const double y = (double)v->x[QS_RIGID_QY], z = (double)v->x[QS_RIGID_QZ];
    *roll = atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
    *pitch = asin(fmax(-1.0, fmin(1.0, 2 * (w * y - z * x))));
    *yaw = atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

/* 3. roll-step on x500. */
static void test_roll_step(void)
{
    static flight f;
    memset(&f, 0, sizeof f);
    QS_CHECK_INT(load("x500", &f.p, &f.frame), QS_OK);
    f.p.rotor_drag_n_s2_m = 0; /* the closed form below is the drag-free body's */
    const qs_err err = begin(&f, HAL_SCENARIO_ROLL_STEP);
    QS_CHECK_INT(err, QS_OK);
    if (err != QS_OK)
        return;
    QS_CHECK(f.script.end_s == 5.0);
    const uint64_t steps = 5000;
    double roll_max = 0, pitch_max = 0, yaw_max = 0;
    while (f.v.steps < steps) {
        if (hal_loop_tick(&f.loop) != 0)
            break;
        double roll, pitch, yaw;
        euler_of(&f.v, &roll, &pitch, &yaw);
        roll_max = fmax(roll_max, fabs(roll));
        pitch_max = fmax(pitch_max, fabs(pitch));
        yaw_max = fmax(yaw_max, fabs(yaw));
    }
    QS_CHECK_INT(f.v.steps, steps);
    check_inputs_clean(&f, "x500 roll-step");
    double roll, pitch, yaw;
    euler_of(&f.v, &roll, &pitch, &yaw);
    const double deg = 180.0 / 3.14159265358979323846;
    printf("x500 roll-step: roll %.4f deg at 5 s (max %.4f), p %.2e rad/s, |pitch| max %.1e "
           "|yaw| max %.1e rad\n",
           roll * deg, roll_max * deg, X(&f, QS_RIGID_P), pitch_max, yaw_max);
    /*
     * Sign: x500's rotors 2 and 3 are on the left (y = +0.174, FLU body frame). Left +5 %
     * thrust gives U2 = sum y_i T_i > 0, a torque about +x, so p grows positive; then the
     * opposite pulse brings p back to ~0, leaving a positive roll: rotation about +x takes
     * +y (left) towards +z (up), i.e. the right side down.
     * Size: U2 = 0.05 * 0.174 m * M g = 0.176 N m, dp/dt = U2 / Ixx = 7.4 rad/s^2; 0.1 s up,
     * 0.1 s down: phi = 7.4 * 0.1^2 = 0.074 rad = 4.2 deg. The motor lag delays both pulses
     * alike (the up and down lags of both sides add the same net impulse), so the rate left
     * is small and the bank at 5 s stays near that: 0.5 .. 15 deg.
     */
    QS_CHECK(roll > 0);
    QS_CHECK(roll * deg >= 0.5);
    QS_CHECK(roll * deg <= 15.0);
    /* The bank is left, not still turning: the first pulse alone would leave p = 7.4 * 0.1
       = 0.74 rad/s; the second takes it back (to first order in the lag, see above): what
       is left must be well under 1 % of that. */
    QS_CHECK(fabs(X(&f, QS_RIGID_P)) < 0.0074);
    /* The left pair is one front and one rear rotor of opposite spins: no pitch or yaw
       torque, no change in the rotors' net spin (no gyroscopic torque), and a pure roll has
       no Euler coupling: pitch and yaw stay at round-off. */
    QS_CHECK(pitch_max < TOL(1e-9, 1e-3));
    QS_CHECK(yaw_max < TOL(1e-9, 1e-3));
}

/* 4. Builds are deterministic and well formed. */
static void test_deterministic(void)
{
    static const char *const names[] = { "x500", "iris", "crazyflie", "quad-5inch",
                                         "paper-table1" };
    static hal_script a, b;
    static qs_vehicle v;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        qs_params p;
        qs_frame frame;
        qs_trim t;
        QS_CHECK_INT(load(names[k], &p, &frame), QS_OK);
        QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_RIGID, &p, &frame, QS_K(DT_S)), QS_OK);
        QS_CHECK_INT(qs_trim_hover(&v, &p, &t), QS_OK);
        for (int id = 0; id < HAL_SCENARIO_COUNT; id++) {
            /* Different garbage before each build: all of it is overwritten (padding too,
               so memcmp compares the builds only). */
            memset(&a, 0x00, sizeof a);
            memset(&b, 0xff, sizeof b);
            QS_CHECK_INT(hal_scenario_build((hal_scenario_id)id, &p, &frame, t.omega_rad_s, &a),
                         QS_OK);
            QS_CHECK_INT(hal_scenario_build((hal_scenario_id)id, &p, &frame, t.omega_rad_s, &b),
                         QS_OK);
            QS_CHECK(memcmp(&a, &b, sizeof a) == 0);
            QS_CHECK(a.esc);
            QS_CHECK_INT(a.protocol, HAL_ESC_PWM);
            QS_CHECK(a.count >= 2 && a.count <= HAL_SCRIPT_MAX);
            QS_CHECK(a.cmd[0].t_s == 0.0);
            for (size_t j = 0; j < a.count; j++) {
                QS_CHECK(a.cmd[j].t_s < a.end_s);
                if (j > 0 && !(a.cmd[j].t_s > a.cmd[j - 1].t_s)) {
                    fprintf(stderr, "%s %s: cmd %zu at %.6f s not after %.6f s\n", names[k],
                            hal_scenario_names[id], j, a.cmd[j].t_s, a.cmd[j - 1].t_s);
                    QS_FAIL("command times strictly increasing");
                }
                /* Standard PWM, within the ESC's calibrated range (no clamping). */
                for (int i = 0; i < QS_ROTOR_COUNT; i++)
                    QS_CHECK(a.cmd[j].v[i] >= 1000 && a.cmd[j].v[i] <= 2000);
            }
        }
    }
}

/* 5. Bad arguments. */
static void test_errors(void)
{
    qs_params p;
    qs_frame frame;
    qs_trim t;
    static qs_vehicle v;
    static hal_script s;
    QS_CHECK_INT(load("x500", &p, &frame), QS_OK);
    QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_RIGID, &p, &frame, QS_K(DT_S)), QS_OK);
    QS_CHECK_INT(qs_trim_hover(&v, &p, &t), QS_OK);
    const hal_scenario_id id = HAL_SCENARIO_TAKEOFF_HOVER_LAND;
    QS_CHECK_INT(hal_scenario_build(id, NULL, &frame, t.omega_rad_s, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_scenario_build(id, &p, NULL, t.omega_rad_s, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_scenario_build(id, &p, &frame, NULL, &s), QS_ERR_ARG);
    QS_CHECK_INT(hal_scenario_build(id, &p, &frame, t.omega_rad_s, NULL), QS_ERR_ARG);
    QS_CHECK_INT(hal_scenario_build(HAL_SCENARIO_COUNT, &p, &frame, t.omega_rad_s, &s),
                 QS_ERR_ARG);
    QS_CHECK_INT(hal_scenario_build((hal_scenario_id)-1, &p, &frame, t.omega_rad_s, &s),
                 QS_ERR_ARG);
    QS_CHECK_INT(hal_scenario_build((hal_scenario_id)1000, &p, &frame, t.omega_rad_s, &s),
                 QS_ERR_ARG);
}

int main(void)
{
    double x500_climb = 0;
    test_presets(&x500_climb);
    test_headroom(x500_climb);
    test_roll_step();
    test_deterministic();
    test_errors();
    return qs_test_finish("test_scenario");
}
