/*
 * The vehicle's hardening (qs/vehicle.h): the divergence guard (trips on the first NaN,
 * infinity or runaway state, latches, names the step and the state, leaves the step count
 * at the last good step), command mending (NaN, negative, above omega_max: taken as 0 or
 * omega_max and counted; -0 is a zero), the rate watch, the initial-condition envelope, and
 * rotor gains (a damaged propeller: its thrust and drag torque scale, checked against the
 * mixer's closed form).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qs/vehicle.h"
#include "qs_test.h"

static qs_params paper(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("paper-table1", &p), QS_OK);
    return p;
}

static void init(qs_vehicle *v, qs_model_id id, const qs_params *p, bool ground)
{
    qs_frame f;
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, p, &f), QS_OK);
    const qs_vehicle_opts o = { .no_ground = !ground };
    QS_CHECK_INT(qs_vehicle_init_opts(v, id, p, &f, QS_K(0.001), &o), QS_OK);
}

static const qs_scalar zero[4] = { 0, 0, 0, 0 };

static void test_guard_nan(qs_model_id id)
{
    qs_params p = paper();
    static qs_vehicle v;
    init(&v, id, &p, false);
    for (int k = 0; k < 10; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_OK);
    QS_CHECK(!v.guard.tripped);
    /* A NaN in a velocity (as a broken model or memory would leave it) trips the next step. */
    const size_t vz = id == QS_MODEL_RIGID ? QS_RIGID_VZ : QS_PAPER_VZ;
    v.x[vz] = (qs_scalar)NAN;
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_ERR_DIVERGED);
    QS_CHECK(v.guard.tripped && v.guard.nonfinite);
    QS_CHECK_INT(v.guard.step, 11);
    QS_CHECK_INT(v.steps, 10);
    /* The first non-finite state in the model's order: z takes vz's NaN in the same step. */
    const size_t z = id == QS_MODEL_RIGID ? QS_RIGID_Z : QS_PAPER_Z;
    QS_CHECK_INT(v.guard.state, (long long)(z < vz ? z : vz));
    QS_CHECK(isnan((double)v.guard.value));
    /* Latched: nothing more happens. */
    qs_scalar before[QS_STATE_MAX];
    memcpy(before, v.x, sizeof before);
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_ERR_DIVERGED);
    QS_CHECK_INT(v.steps, 10);
    QS_CHECK(memcmp(before, v.x, sizeof before) == 0);
    /* An infinity is caught the same way (and named as not finite). */
    init(&v, id, &p, false);
    v.x[id == QS_MODEL_RIGID ? QS_RIGID_P : QS_PAPER_DPHI] = (qs_scalar)INFINITY;
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_ERR_DIVERGED);
    QS_CHECK(v.guard.nonfinite);
    QS_CHECK_INT(v.guard.step, 1);
    QS_CHECK_INT(v.steps, 0);
}

/* A state beyond the bound but finite: tripped, not non-finite, the largest state named. */
static void test_guard_bound(void)
{
    qs_params p = paper();
    static qs_vehicle v;
    init(&v, QS_MODEL_PAPER, &p, false);
    v.x[QS_PAPER_X] = QS_K(2e9);
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_ERR_DIVERGED);
    QS_CHECK(v.guard.tripped && !v.guard.nonfinite);
    QS_CHECK_INT(v.guard.state, QS_PAPER_X);
    QS_CHECK((double)v.guard.value == 2e9);
    /* Just inside: runs. */
    init(&v, QS_MODEL_PAPER, &p, false);
    v.x[QS_PAPER_X] = QS_K(0.9e9);
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_OK);
    /* Magnitudes, not values, are summed: +-6e8 do not cancel (the fuzzer found a rigid step
       from deep inside the ground that left body rates of +-1e11, and a float accelerometer
       then read infinity). */
    init(&v, QS_MODEL_RIGID, &p, false);
    v.x[QS_RIGID_X] = QS_K(6e8);
    v.x[QS_RIGID_Y] = QS_K(-6e8);
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_ERR_DIVERGED);
    QS_CHECK(!v.guard.nonfinite);
    QS_CHECK_INT(v.guard.state, QS_RIGID_X);
    /* Deep inside the ground (the fuzzer's start), tilted and sliding: the contact's force
       throws it about; every step the guard passes leaves a finite state and a finite
       specific force (the accelerometer), in float too. */
    init(&v, QS_MODEL_RIGID, &p, true);
    v.x[QS_RIGID_Z] = QS_K(-34600.0);
    v.x[QS_RIGID_QW] = QS_K(0.99500416527802582); /* 0.2 rad of roll */
    v.x[QS_RIGID_QX] = QS_K(0.099833416646828155);
    v.x[QS_RIGID_VX] = QS_K(3.0);
    bool finite = true;
    for (int k = 0; k < 200; k++) {
        if (qs_vehicle_step(&v, zero) != QS_OK)
            break;
        qs_scalar f[3];
        qs_rigid_specific_force(&v.m.rigid, &v.contact, v.x, f);
        for (size_t i = 0; i < QS_RIGID_NX; i++)
            finite = finite && isfinite((double)v.x[i]);
        for (int i = 0; i < 3; i++)
            finite = finite && isfinite((double)f[i]);
    }
    QS_CHECK(finite);
}

/* The runaway the issue found: paper-table1's Euler coupling beyond its rate envelope. The
   guard stops it; every step it accepted left a finite state. */
static void test_guard_runaway(void)
{
    qs_params p = paper();
    p.drag_coeff_n_m_s2 = QS_K(9.09e-6); /* 100x the yaw drag: a fast spin-up */
    qs_params_apply_shorthand(&p, false, false, true, false);
    static qs_vehicle v;
    init(&v, QS_MODEL_PAPER, &p, false);
    /* Rotor 1 a little faster than rotor 3: a small roll torque keeps the roll-pitch mode
       excited (a free perturbation is damped by RK4 below its limit, in float to 0). */
    const qs_scalar spin[4] = { 50, 1145, 0, 1145 };
    for (int i = 0; i < 4; i++)
        v.x[QS_PAPER_OMEGA1 + i] = spin[i];
    qs_err err = QS_OK;
    long k = 0;
    bool finite = true;
    for (; k < 20000 && err == QS_OK; k++) {
        err = qs_vehicle_step(&v, spin);
        if (err == QS_OK)
            for (size_t i = 0; i < QS_PAPER_NX; i++)
                finite = finite && isfinite((double)v.x[i]);
        (void)qs_vehicle_watch_rate(&v);
    }
    QS_CHECK_INT(err, QS_ERR_DIVERGED);
    QS_CHECK(finite);
    QS_CHECK_INT(v.guard.step, v.steps + 1);
    /* The watch saw it leave the envelope first: yaw accel U4/Iz = 9.09e-6 (2 1145^2 - 50^2)
       / 3.086 = 7.72 rad/s^2 reaches 25 rad/s after 3.24 s. */
    QS_CHECK(v.rate_watch.step > 3000 && v.rate_watch.step < 3500);
    QS_CHECK(v.rate_watch.step < v.guard.step);
    QS_CHECK((double)v.rate_watch.rate_rad_s > 25.0);
}

static void test_commands(void)
{
    qs_params p = paper();
    p.motor_tau_up_s = p.motor_tau_down_s = 0; /* ideal: the rotor takes the command */
    static qs_vehicle v;
    init(&v, QS_MODEL_RIGID, &p, false);
    const qs_scalar bad[4] = { (qs_scalar)NAN, QS_K(-5.0), (qs_scalar)INFINITY, QS_K(2000.0) };
    QS_CHECK_INT(qs_vehicle_step(&v, bad), QS_OK);
    QS_CHECK(v.x[QS_RIGID_OMEGA1] == 0 && v.x[QS_RIGID_OMEGA1 + 1] == 0);
    QS_CHECK(v.x[QS_RIGID_OMEGA1 + 2] == QS_K(1145.0) && v.x[QS_RIGID_OMEGA1 + 3] == QS_K(1145.0));
    QS_CHECK_INT(v.cmd_invalid, 2);
    QS_CHECK_INT(v.cmd_clamped, 2);
    /* -0 and omega_max itself are fine commands, not counted. */
    const qs_scalar edge[4] = { QS_K(-0.0), QS_K(1145.0), QS_K(0.0), QS_K(500.0) };
    QS_CHECK_INT(qs_vehicle_step(&v, edge), QS_OK);
    QS_CHECK_INT(v.cmd_invalid, 2);
    QS_CHECK_INT(v.cmd_clamped, 2);
    QS_CHECK(v.x[QS_RIGID_OMEGA1] == 0 && !signbit((double)v.x[QS_RIGID_OMEGA1]));
    QS_CHECK(v.x[QS_RIGID_OMEGA1 + 3] == QS_K(500.0));
    /* A run on NaN commands keeps going (the rotors stopped) and stays finite. */
    const qs_scalar nan4[4] = { (qs_scalar)NAN, (qs_scalar)NAN, (qs_scalar)NAN, (qs_scalar)NAN };
    for (int k = 0; k < 100; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, nan4), QS_OK);
    QS_CHECK_INT(v.cmd_invalid, 402);
    QS_CHECK(v.x[QS_RIGID_OMEGA1] == 0);
}

static void test_rate_watch(void)
{
    qs_params p = paper();
    static qs_vehicle v;
    init(&v, QS_MODEL_RIGID, &p, false);
    for (int k = 0; k < 7; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_OK);
    /* |w| = sqrt(15^2 + 20^2) = 25: at the envelope, not beyond. */
    v.x[QS_RIGID_P] = QS_K(15.0);
    v.x[QS_RIGID_Q] = QS_K(20.0);
    QS_CHECK(qs_vehicle_watch_rate(&v));
    QS_CHECK(!v.rate_watch.exceeded);
    v.x[QS_RIGID_R] = QS_K(1.0);
    QS_CHECK(!qs_vehicle_watch_rate(&v));
    QS_CHECK(v.rate_watch.exceeded);
    QS_CHECK_INT(v.rate_watch.step, 7);
    QS_CHECK_NEAR(v.rate_watch.rate_rad_s, sqrt(626.0), 1e-5);
    /* Noted once: later steps leave the note as it was. */
    v.x[QS_RIGID_R] = QS_K(10.0);
    QS_CHECK_INT(qs_vehicle_step(&v, zero), QS_OK);
    QS_CHECK(!qs_vehicle_watch_rate(&v));
    QS_CHECK_INT(v.rate_watch.step, 7);
}

static void test_ic_envelope(void)
{
    qs_params p = paper();
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    size_t bad = 99;
    QS_CHECK_INT(qs_vehicle_check_ic(QS_MODEL_RIGID, &p, ic, &bad), QS_OK);
    /* Each kind at its bound passes, beyond it fails, naming the index. */
    struct {
        qs_model_id id;
        size_t i;
        double ok, beyond;
        qs_ic_kind kind;
    } cases[] = {
        { QS_MODEL_RIGID, 0, 1e5, 1.0001e5, QS_IC_POSITION },
        { QS_MODEL_RIGID, 4, -300, -300.01, QS_IC_SPEED },
        { QS_MODEL_RIGID, 8, 1e4, 1.0001e4, QS_IC_ANGLE },
        { QS_MODEL_RIGID, 10, 25, 25.0001, QS_IC_RATE },
        { QS_MODEL_RIGID, 13, 1145, 1145.01, QS_IC_ROTOR },
        { QS_MODEL_PAPER, 2, -1e5, -1.0001e5, QS_IC_POSITION },
        { QS_MODEL_PAPER, 1, 300, 300.01, QS_IC_SPEED },
        { QS_MODEL_PAPER, 6, -1e4, -1.0001e4, QS_IC_ANGLE },
        { QS_MODEL_PAPER, 11, -25, -25.0001, QS_IC_RATE },
        { QS_MODEL_PAPER, 12, 0, -1e-9, QS_IC_ROTOR },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        memset(ic, 0, sizeof ic);
        QS_CHECK_INT(qs_model_ic_kind(cases[c].id, cases[c].i), cases[c].kind);
        ic[cases[c].i] = (qs_scalar)cases[c].ok;
        QS_CHECK_INT(qs_vehicle_check_ic(cases[c].id, &p, ic, &bad), QS_OK);
        ic[cases[c].i] = (qs_scalar)cases[c].beyond;
        QS_CHECK_INT(qs_vehicle_check_ic(cases[c].id, &p, ic, &bad), QS_ERR_RANGE);
        QS_CHECK_INT(bad, (long long)cases[c].i);
    }
    /* The rate envelope is on |w|, all three together: 15, 20, 1 -> 25.02 > 25. */
    memset(ic, 0, sizeof ic);
    ic[9] = QS_K(15.0);
    ic[10] = QS_K(-20.0);
    QS_CHECK_INT(qs_vehicle_check_ic(QS_MODEL_RIGID, &p, ic, &bad), QS_OK);
    ic[11] = QS_K(1.0);
    QS_CHECK_INT(qs_vehicle_check_ic(QS_MODEL_RIGID, &p, ic, &bad), QS_ERR_RANGE);
    QS_CHECK_INT(bad, 10); /* the largest of the three */
    /* The dphi = 1e300 and NaN. */
    memset(ic, 0, sizeof ic);
    ic[QS_PAPER_DPHI] = QS_K(1e30);
    QS_CHECK_INT(qs_vehicle_check_ic(QS_MODEL_PAPER, &p, ic, &bad), QS_ERR_RANGE);
    ic[QS_PAPER_DPHI] = (qs_scalar)NAN;
    QS_CHECK_INT(qs_vehicle_check_ic(QS_MODEL_PAPER, &p, ic, &bad), QS_ERR_NONFINITE);
    QS_CHECK_INT(bad, QS_PAPER_DPHI);
    QS_CHECK_INT(qs_vehicle_check_ic(QS_MODEL_COUNT, &p, ic, &bad), QS_ERR_ARG);
}

/* The ground start: no gear point deeper than M g / k (paper-table1: 1.0137 * 9.80665 /
   5000 = 1.988 mm). */
static void test_ground_start(void)
{
    qs_params p = paper();
    static qs_vehicle v;
    qs_scalar depth, limit;
    init(&v, QS_MODEL_RIGID, &p, true);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[2] = QS_K(-0.0005); /* the resting sink */
    qs_vehicle_set_ic(&v, ic);
    QS_CHECK_INT(qs_vehicle_check_ground_start(&v, &depth, &limit), QS_OK);
    QS_CHECK_NEAR(depth, 0.0005, 1e-9);
    QS_CHECK_NEAR(limit, 1.0137 * 9.80665 / 5000.0, 1e-9);
    ic[2] = QS_K(-0.0021);
    qs_vehicle_set_ic(&v, ic);
    QS_CHECK_INT(qs_vehicle_check_ground_start(&v, &depth, &limit), QS_ERR_RANGE);
    /* Tilted: rolled 0.3 rad at z = 0, the right gear (y = -0.209) is sin(0.3) 0.209 deep. */
    ic[2] = 0;
    ic[6] = QS_K(0.3);
    qs_vehicle_set_ic(&v, ic);
    QS_CHECK_INT(qs_vehicle_check_ground_start(&v, &depth, &limit), QS_ERR_RANGE);
    QS_CHECK_NEAR(depth, sin(0.3) * 0.209275, 1e-6);
    ic[2] = QS_K(0.07);
    qs_vehicle_set_ic(&v, ic);
    QS_CHECK_INT(qs_vehicle_check_ground_start(&v, &depth, &limit), QS_OK);
    /* No ground, or the paper model: always fine. */
    init(&v, QS_MODEL_RIGID, &p, false);
    ic[2] = QS_K(-1000.0);
    qs_vehicle_set_ic(&v, ic);
    QS_CHECK_INT(qs_vehicle_check_ground_start(&v, &depth, &limit), QS_OK);
    init(&v, QS_MODEL_PAPER, &p, false);
    QS_CHECK_INT(qs_vehicle_check_ground_start(&v, &depth, &limit), QS_OK);
}

/* A rotor at gain g: thrust b g W and drag torque d g W (qs/mixer.h), so hovering with one
   rotor at half gain, U1 falls by b W / 2 exactly and the roll/pitch/yaw torques appear. */
static void test_rotor_gains(void)
{
    qs_params p = paper();
    static qs_vehicle v;
    init(&v, QS_MODEL_RIGID, &p, false);
    qs_frame f;
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &p, &f), QS_OK);
    const qs_scalar w = QS_K(800.0);
    qs_scalar om[4] = { w, w, w, w };
    qs_scalar u[4], wr;
    qs_mixer_apply(&v.m.rigid.mixer, om, u, &wr);
    const double u1 = (double)u[0];
    const qs_scalar gain[4] = { QS_K(0.5), 1, 1, 1 };
    QS_CHECK_INT(qs_vehicle_set_rotor_gains(&v, &f, gain), QS_OK);
    qs_mixer_apply(&v.m.rigid.mixer, om, u, &wr);
    const double bw = 3.788e-6 * 800.0 * 800.0;
    QS_CHECK_NEAR(u[0], u1 - 0.5 * bw, 1e-12 + 1e-6 * bw);
    /* Rotor 1 is front-left (paper eq. 4): less thrust there rolls right (U2 = -l b W / 2)
       and pitches nose down (U3 = +l b W / 2); its lost ccw drag yaws: U4 = +d W / 2. */
    QS_CHECK_NEAR(u[1], -0.209275 * bw / 2, 1e-6 * bw);
    QS_CHECK_NEAR(u[2], 0.209275 * bw / 2, 1e-6 * bw);
    QS_CHECK_NEAR(u[3], 9.09e-8 * 800.0 * 800.0 / 2, 1e-9);
    /* Back to 1: the mix is the original bit for bit. */
    const qs_scalar one[4] = { 1, 1, 1, 1 };
    QS_CHECK_INT(qs_vehicle_set_rotor_gains(&v, &f, one), QS_OK);
    qs_mixer_apply(&v.m.rigid.mixer, om, u, &wr);
    QS_CHECK((double)u[0] == u1 && u[1] == 0 && u[2] == 0 && u[3] == 0);
    /* All four at 0: no thrust, no torque, nothing breaks. */
    const qs_scalar none[4] = { 0, 0, 0, 0 };
    QS_CHECK_INT(qs_vehicle_set_rotor_gains(&v, &f, none), QS_OK);
    qs_mixer_apply(&v.m.rigid.mixer, om, u, &wr);
    QS_CHECK(u[0] == 0 && u[3] == 0);
    const qs_scalar bad[4] = { QS_K(1.5), 1, 1, 1 };
    QS_CHECK_INT(qs_vehicle_set_rotor_gains(&v, &f, bad), QS_ERR_ARG);
    const qs_scalar nan_gain[4] = { (qs_scalar)NAN, 1, 1, 1 };
    QS_CHECK_INT(qs_vehicle_set_rotor_gains(&v, &f, nan_gain), QS_ERR_ARG);
}

/*
 * The supply. x500 with a real 4S pack (5 Ah, 20 mOhm, eta 0.75), ideal motors at full
 * command in free flight: the first step runs at omega_max (full pack, no load yet: V =
 * V_full); its shaft power P = sum d_i Omega^3 loads the pack, V_1 = (V_oc + sqrt(V_oc^2 -
 * 4 R P / eta)) / 2, and the next step's speed is omega_max V_1 / V_full; as the pack
 * drains, full throttle sags further. An ideal supply reports V_full and P / (eta V_full).
 */
static void test_battery_sag(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("x500", &p), QS_OK);
    p.motor_tau_up_s = p.motor_tau_down_s = 0;
    static qs_vehicle ideal;
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(&p, &f), QS_OK);
    const qs_vehicle_opts o = { .no_ground = true };
    QS_CHECK_INT(qs_vehicle_init_opts(&ideal, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o), QS_OK);
    /* The full cell of the curve (ArduPilot SIM_Battery's table, qs/battery.h): 4.173 V. */
    const double wmax = (double)p.omega_max_rad_s, d = 1.36777e-7, vfull = 4.0 * 4.173;
    QS_CHECK(!ideal.sag);
    const qs_scalar full[4] = { p.omega_max_rad_s, p.omega_max_rad_s, p.omega_max_rad_s,
                                p.omega_max_rad_s };
    QS_CHECK_INT(qs_vehicle_step(&ideal, full), QS_OK);
    qs_scalar volts, amps;
    qs_vehicle_supply(&ideal, &volts, &amps);
    const double shaft = 4.0 * d * wmax * wmax * wmax;
    QS_CHECK_REL(qs_vehicle_shaft_power_w(&ideal), shaft, 1e-6);
    QS_CHECK_REL(volts, vfull, 1e-6);
    QS_CHECK_REL(amps, shaft / 0.75 / vfull, 1e-6);
    printf("ideal 4S supply at full throttle: %.3f V, %.3f A (shaft %.1f W)\n", (double)volts,
           (double)amps, shaft);

    p.battery_capacity_ah = QS_K(5.0);
    p.battery_resistance_ohm = QS_K(0.02);
    static qs_vehicle v;
    QS_CHECK_INT(qs_vehicle_init_opts(&v, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o), QS_OK);
    QS_CHECK(v.sag);
    QS_CHECK_REL(qs_battery_cell_ocv_v(1), 4.173, 1e-6);
    QS_CHECK_INT(qs_vehicle_step(&v, full), QS_OK);
    QS_CHECK_REL(v.x[QS_RIGID_OMEGA1], wmax, 1e-12);
    const double pe = shaft / 0.75, voc = vfull; /* the step's soc: 1 */
    const double v1 = (voc + sqrt(voc * voc - 4 * 0.02 * pe)) / 2;
    QS_CHECK_REL(v.battery.voltage_v, v1, 1e-6);
    QS_CHECK_REL(v.battery.current_a, pe / v1, 1e-6);
    QS_CHECK_INT(qs_vehicle_step(&v, full), QS_OK);
    QS_CHECK_REL(v.x[QS_RIGID_OMEGA1], wmax * v1 / vfull, 1e-6);
    /* Two minutes at full throttle (from 100 m up, free fall is not a concern here): the
       pack sags, the rotors with it. */
    double w_first = (double)v.x[QS_RIGID_OMEGA1];
    for (int k = 0; k < 120000; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, full), QS_OK);
    qs_vehicle_supply(&v, &volts, &amps);
    printf("5 Ah 4S at full throttle: %.3f V -> %.3f V after 120 s (soc %.3f), rotor %.1f -> "
           "%.1f rad/s, %.2f A\n", v1, (double)volts, (double)v.battery.soc, w_first,
           (double)v.x[QS_RIGID_OMEGA1], (double)amps);
    QS_CHECK((double)v.x[QS_RIGID_OMEGA1] < w_first);
    QS_CHECK(v.battery.soc < 1 && v.battery.soc > 0);
    /* The speed follows the last step's voltage exactly. */
    const double scale = (double)v.battery.voltage_v / vfull;
    QS_CHECK_INT(qs_vehicle_step(&v, full), QS_OK);
    QS_CHECK_REL(v.x[QS_RIGID_OMEGA1], wmax * scale, 1e-6);
}

/* Without the effects class (a firmware image's qs_vehicle_init_class with opts.effects
   NULL): still air and no supply, and a set that asks for wind, turbulence or a pack is
   refused. */
static void test_no_effects(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("x500", &p), QS_OK);
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(&p, &f), QS_OK);
    static qs_vehicle v;
    const qs_vehicle_opts none = { .no_ground = true };
    QS_CHECK_INT(qs_vehicle_init_class(&v, &qs_model_rigid, &p, &f, QS_K(0.001), &none), QS_OK);
    QS_CHECK(v.fx == NULL && !v.fx_step && !v.sag);
    qs_scalar volts, amps;
    qs_vehicle_supply(&v, &volts, &amps);
    QS_CHECK(volts == 0 && amps == 0);
    const qs_scalar cmd[4] = { 800, 800, 800, 800 };
    QS_CHECK_INT(qs_vehicle_step(&v, cmd), QS_OK);
    const char *const keys[3] = { "wind_y_m_s", "turb_sigma_w_m_s", "battery_capacity_ah" };
    for (int k = 0; k < 3; k++) {
        qs_params q = p;
        *qs_params_field(&q, (size_t)qs_params_key_index(keys[k])) = QS_K(1.0);
        QS_CHECK_INT(qs_vehicle_init_class(&v, &qs_model_rigid, &q, &f, QS_K(0.001), &none),
                     QS_ERR_NO_EFFECTS);
        /* ... and taken with them. */
        const qs_vehicle_opts with = { .no_ground = true, .effects = &qs_vehicle_effects };
        QS_CHECK_INT(qs_vehicle_init_class(&v, &qs_model_rigid, &q, &f, QS_K(0.001), &with),
                     QS_OK);
        QS_CHECK(v.fx == &qs_vehicle_effects);
    }
}

/* The magnetometer's conventions, independent of its formula: declination east of north,
   inclination down. Level and facing north (world x north, y west, z up = body x forward,
   y left, z up): D = +90 deg puts the field along east (-y); I = +90 deg straight down (-z). */
static void test_mag_conventions(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("x500", &p), QS_OK);
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(&p, &f), QS_OK);
    static qs_vehicle v;
    const qs_vehicle_opts o = { .no_ground = true };
    QS_CHECK_INT(qs_vehicle_init_opts(&v, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o), QS_OK);
    const double pi = 3.14159265358979323846, b = 5e-5;
    const double cases[2][2] = { { pi / 2, 0 }, { 0, pi / 2 } }; /* D, I */
    const int axis[2] = { 1, 2 };
    for (int k = 0; k < 2; k++) {
        p.mag_declination_rad = (qs_scalar)cases[k][0];
        p.mag_inclination_rad = (qs_scalar)cases[k][1];
        qs_sensors s;
        QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_OK);
        qs_sensor_sample out;
        QS_CHECK_INT(qs_vehicle_sense(&v, &s, &out), QS_OK);
        for (int j = 0; j < 3; j++)
            QS_CHECK_NEAR(out.mag_t[j], j == axis[k] ? -b : 0.0, 1e-6 * b);
    }
}

int main(void)
{
    test_guard_nan(QS_MODEL_PAPER);
    test_guard_nan(QS_MODEL_RIGID);
    test_guard_bound();
    test_guard_runaway();
    test_commands();
    test_rate_watch();
    test_ic_envelope();
    test_ground_start();
    test_rotor_gains();
    test_battery_sag();
    test_no_effects();
    test_mag_conventions();
    return qs_test_finish("test_vehicle");
}
