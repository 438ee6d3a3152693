/*
 * Emulator image: instructions per RK4 step, measured under QEMU -icount shift=0 (one
 * instruction per virtual nanosecond) by reading SysTick around a run of steps. The mps2
 * boards clock SysTick at 25 MHz, i.e. 40 instructions per tick, the microbit at 16 MHz,
 * 62.5; a calibration loop of known length checks that first (and the image fails if it does not hold). A benchmark:
 * it prints, the budgets are checked by the host (tests/platform/cortex-m).
 *
 * Output lines:
 *   calibration loop_instructions <n> systick_ticks <t> instructions_per_tick <x.xx>
 *   instructions_per_step <preset> <case> <scalar> <N>
 * with N rounded to the nearest instruction. Cases: paper / rigid, ideal motors at
 * unequal constant speeds (as quadsim run --omega; rigid with the ground on, airborne),
 * tilted and rotating; paper-lag / rigid-lag, motor lag busy (commands change every 50
 * steps, as quadsim bench); rigid-aero: x500 with its aerodynamics on (rotor, linear and
 * quadratic drag on a mean wind, ground effect), motor lag busy; rigid-effects: and the
 * Dryden turbulence and a real battery; rigid-effects-imu: and the sensors' IMU realism,
 * magnetometer and GPS updated every step (qs_sensors_update, double precision: soft-float
 * on this FPU). A fixed-point build (-DQS_SCALAR=fixed) measures paper, paper-lag, rigid
 * and rigid-lag in fixed point instead (qs/model_paper_q.h, qs/model_rigid_q.h, scalar
 * "fixed": integers only, the same on every core; rigid as above on paper-table1).
 */
#include <stdint.h>

#include "cm_systick.h"
#include "qs/model_paper_q.h"
#include "qs/model_rigid_q.h"
#include "qs/params.h"
#include "qs/vehicle.h"
#include "cm_startup.h"
#include "semihost.h"

#ifndef CM_PRESET
#error "CM_PRESET: the preset name"
#endif

#ifndef CM_SYSTICK_HZ
#error "CM_SYSTICK_HZ: the emulated board's SysTick clock"
#endif
/* Instructions per SysTick tick, in hundredths: the 1 GHz instruction clock of icount
   shift=0 over the board's SysTick clock (mps2: 25 MHz, 40.00; microbit: 16 MHz, 62.50). */
#define IPT100 ((uint32_t)(100000000000ull / CM_SYSTICK_HZ))
#define CAL_ITER 1000000u
#define STEPS 2000u

#if !QS_FIXED
static qs_vehicle v;
static qs_sensors sensors;
static bool with_sensors;
#endif
static char buf[160];

void cm_fault(void)
{
    cm_semihost_write0("# fault: unhandled exception\n");
    cm_semihost_exit(0);
}

/* n iterations of two instructions (subs, bne): 2 n + 1 instructions with the mov. */
static uint32_t calibrate(void)
{
    const uint64_t t0 = cm_systick_cycles();
    uint32_t n = CAL_ITER;
#if defined(__ARM_ARCH_6M__)
    /* GCC hands Thumb-1 inline assembly the divided syntax, where SUBS has no name */
    __asm__ volatile(".syntax unified\n1:\n\tsubs %0, %0, #1\n\tbne 1b\n\t.syntax divided"
                     : "+l"(n) : : "cc");
#else
    __asm__ volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+l"(n) : : "cc");
#endif
    const uint64_t t1 = cm_systick_cycles();
    return (uint32_t)(t1 - t0);
}

static const qs_scalar omega_a[QS_ROTOR_COUNT] = { 830, 790, 815, 800 };
static const qs_scalar omega_b[QS_ROTOR_COUNT] = { 790, 830, 800, 815 };

#if !QS_FIXED

static void start(qs_model_id id)
{
    qs_params p;
    qs_frame frame;
    (void)qs_params_preset("paper-table1", &p);
    (void)qs_frame_preset(QS_FRAME_PAPER, &p, &frame);
    (void)qs_vehicle_init(&v, id, &p, &frame, QS_K(0.001));
    /* Tilted, rotating, 10 m up, rotors at speed (model's initial-condition order). */
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    if (id == QS_MODEL_PAPER) {
        ic[4] = QS_K(10);    /* z */
        ic[6] = QS_K(0.2);   /* phi */
        ic[7] = QS_K(0.3);   /* dphi */
        ic[8] = QS_K(0.1);   /* theta */
        ic[11] = QS_K(0.5);  /* dpsi */
    } else {
        ic[2] = QS_K(10);    /* z */
        ic[6] = QS_K(0.2);   /* phi */
        ic[7] = QS_K(0.1);   /* theta */
        ic[9] = QS_K(0.3);   /* p */
        ic[11] = QS_K(0.5);  /* r */
    }
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        ic[QS_IC_ROTOR1 + i] = omega_a[i];
    qs_vehicle_set_ic(&v, ic);
}

/* x500 with every effect on (README "Effects"), 10 m up, tilted and rotating, moving;
   level 0: the aerodynamics only (drag on a mean wind, ground effect), 1: and the
   turbulence and a real battery, 2: and the sensors' realism. */
static void start_effects(int level)
{
    const bool imu = level == 2;
    qs_params p;
    qs_frame frame;
    (void)qs_params_preset("x500", &p);
    p.drag_lin_x_n_s_m = p.drag_lin_y_n_s_m = p.drag_lin_z_n_s_m = QS_K(0.1);
    p.drag_quad_x_n_s2_m2 = p.drag_quad_y_n_s2_m2 = p.drag_quad_z_n_s2_m2 = QS_K(0.02);
    p.wind_x_m_s = QS_K(3.0);
    p.ground_effect_radius_m = QS_K(0.127);
    if (level >= 1) {
        p.turb_sigma_u_m_s = p.turb_sigma_v_m_s = QS_K(1.0);
        p.turb_sigma_w_m_s = QS_K(0.5);
        p.battery_capacity_ah = QS_K(5.0);
        p.battery_resistance_ohm = QS_K(0.02);
    }
    p.gyro_noise_density_rad_s_rthz = QS_K(8.7e-4);
    p.accel_noise_density_m_s2_rthz = QS_K(6.4e-3);
    p.gyro_bias_walk_rad_s2_rthz = QS_K(4e-5);
    p.accel_bias_walk_m_s3_rthz = QS_K(6e-3);
    p.gyro_range_rad_s = QS_K(34.9);
    p.accel_range_m_s2 = QS_K(156.9);
    p.vib_accel_m_s2_per_rad2_s2 = QS_K(1e-6);
    p.vib_gyro_rad_s_per_rad2_s2 = QS_K(3e-8);
    p.mag_noise_t = QS_K(1e-7);
    p.gps_rate_hz = QS_K(10.0);
    p.gps_latency_s = QS_K(0.1);
    p.gps_pos_noise_m = QS_K(0.5);
    p.gps_vel_noise_m_s = QS_K(0.05);
    (void)qs_frame_from_params(&p, &frame);
    (void)qs_vehicle_init(&v, QS_MODEL_RIGID, &p, &frame, QS_K(0.001));
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[2] = QS_K(10);  /* z */
    ic[3] = QS_K(2);   /* vx */
    ic[6] = QS_K(0.2); /* phi */
    ic[7] = QS_K(0.1); /* theta */
    ic[9] = QS_K(0.3); /* p */
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        ic[QS_IC_ROTOR1 + i] = omega_a[i];
    qs_vehicle_set_ic(&v, ic);
    with_sensors = imu;
    (void)qs_sensors_setup(&sensors, &p, 1, QS_K(0.001));
}

/* SysTick ticks for STEPS steps; busy: switch commands every 50 steps (lag never settles). */
static uint32_t measure(bool busy)
{
    const uint64_t t0 = cm_systick_cycles();
    for (uint32_t k = 0; k < STEPS; k++) {
        const qs_scalar *cmd = busy && (k / 50u) % 2u ? omega_b : omega_a;
        qs_vehicle_step(&v, cmd);
        if (with_sensors) {
            qs_sensor_truth t;
            (void)qs_vehicle_truth(&v, &t);
            qs_sensors_update(&sensors, &t);
        }
    }
    return (uint32_t)(cm_systick_cycles() - t0);
}
#endif

#if QS_FIXED
/* The fixed-point paper model from the same start as start(QS_MODEL_PAPER). */
static qs_paper_q pq;
static int32_t cmd_qa[QS_ROTOR_COUNT], cmd_qb[QS_ROTOR_COUNT];

static void start_q(void)
{
    qs_params p;
    qs_frame frame;
    (void)qs_params_preset("paper-table1", &p);
    (void)qs_frame_preset(QS_FRAME_PAPER, &p, &frame);
    (void)qs_paper_q_init(&pq, &p, &frame, 0.001);
    double x[QS_PAPER_NX] = { 0 };
    x[QS_PAPER_Z] = 10;
    x[QS_PAPER_PHI] = 0.2;
    x[QS_PAPER_DPHI] = 0.3;
    x[QS_PAPER_THETA] = 0.1;
    x[QS_PAPER_DPSI] = 0.5;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        x[QS_PAPER_OMEGA1 + i] = (double)omega_a[i];
        cmd_qa[i] = qs_paper_q_omega((double)omega_a[i], &pq.status);
        cmd_qb[i] = qs_paper_q_omega((double)omega_b[i], &pq.status);
    }
    qs_paper_q_set_state(&pq, x);
}

static uint32_t measure_q(bool busy)
{
    const uint64_t t0 = cm_systick_cycles();
    for (uint32_t k = 0; k < STEPS; k++)
        qs_paper_q_step(&pq, busy && (k / 50u) % 2u ? cmd_qb : cmd_qa);
    return (uint32_t)(cm_systick_cycles() - t0);
}

/* The fixed-point rigid model from the same start as start(QS_MODEL_RIGID): paper-table1,
   ground on, airborne 10 m up, tilted and rotating. */
static qs_rigid_q rq;

static void start_rq(void)
{
    qs_params p;
    qs_frame frame;
    (void)qs_params_preset("paper-table1", &p);
    (void)qs_frame_preset(QS_FRAME_PAPER, &p, &frame);
    (void)qs_rigid_q_init(&rq, &p, &frame, true, 0.001);
    qs_scalar pos[3] = { 0, 0, 10 }, vel[3] = { 0, 0, 0 }, eul[3] = { QS_K(0.2), QS_K(0.1), 0 };
    qs_scalar rate[3] = { QS_K(0.3), 0, QS_K(0.5) }, xs[QS_RIGID_NX];
    qs_rigid_state_from_euler(pos, vel, eul, rate, omega_a, xs);
    double x[QS_RIGID_NX];
    for (int i = 0; i < QS_RIGID_NX; i++)
        x[i] = (double)xs[i];
    qs_rigid_q_set_state(&rq, x);
}

static uint32_t measure_rq(bool busy)
{
    const uint64_t t0 = cm_systick_cycles();
    for (uint32_t k = 0; k < STEPS; k++)
        qs_rigid_q_step(&rq, busy && (k / 50u) % 2u ? cmd_qb : cmd_qa);
    return (uint32_t)(cm_systick_cycles() - t0);
}
#endif

static void report_as(const char *name, const char *scalar, uint32_t ticks)
{
    const uint32_t per_step =
        (uint32_t)(((uint64_t)ticks * IPT100 + 50u * STEPS) / (100u * STEPS));
    char *p = cm_put_str(buf, "instructions_per_step " CM_PRESET " ");
    p = cm_put_str(p, name);
    p = cm_put_str(p, " ");
    p = cm_put_str(p, scalar);
    p = cm_put_str(p, " ");
    p = cm_put_u32(p, per_step);
    p = cm_put_str(p, "\n");
    *p = '\0';
    cm_semihost_write0(buf);
}

#if !QS_FIXED
static void report(const char *name, uint32_t ticks)
{
    report_as(name, QS_SCALAR_NAME, ticks);
}
#endif

int main(void)
{
    cm_systick_start(0xFFFFFFu);
    const uint32_t ticks = calibrate();
    /* instructions per tick in hundredths */
    const uint32_t ipt100 = (uint32_t)(((uint64_t)(2u * CAL_ITER + 1u) * 100u + ticks / 2u) / ticks);
    char *p = cm_put_str(buf, "calibration loop_instructions ");
    p = cm_put_u32(p, 2u * CAL_ITER + 1u);
    p = cm_put_str(p, " systick_ticks ");
    p = cm_put_u32(p, ticks);
    p = cm_put_str(p, " instructions_per_tick ");
    p = cm_put_u32(p, ipt100 / 100u);
    *p++ = '.';
    *p++ = (char)('0' + ipt100 / 10u % 10u);
    *p++ = (char)('0' + ipt100 % 10u);
    p = cm_put_str(p, "\n");
    *p = '\0';
    cm_semihost_write0(buf);
    if (ipt100 + 10u < IPT100 || ipt100 > IPT100 + 10u) {
        cm_semihost_write0("# calibration: SysTick does not count the board's clock at one "
                           "instruction per ns here (run with -icount shift=0)\n");
        cm_semihost_exit(0);
    }
#if QS_FIXED
    /* A fixed-point build: the integer models only (the vehicle's float models are not in
       its image). */
    for (int lag = 0; lag < 2; lag++) {
        start_q();
        (void)measure_q(lag);
        start_q();
        report_as(lag ? "paper-lag" : "paper", "fixed", measure_q(lag));
    }
    for (int lag = 0; lag < 2; lag++) {
        start_q(); /* the commands */
        start_rq();
        (void)measure_rq(lag);
        start_rq();
        report_as(lag ? "rigid-lag" : "rigid", "fixed", measure_rq(lag));
    }
#else
    static const struct {
        const char *name;
        qs_model_id id;
        bool busy;
    } runs[] = {
        { "paper", QS_MODEL_PAPER, false },
        { "paper-lag", QS_MODEL_PAPER, true },
        { "rigid", QS_MODEL_RIGID, false },
        { "rigid-lag", QS_MODEL_RIGID, true },
    };
    for (unsigned i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        with_sensors = false;
        start(runs[i].id);
        (void)measure(runs[i].busy); /* warm-up: same path as the measured run */
        start(runs[i].id);
        report(runs[i].name, measure(runs[i].busy));
    }
    static const char *const effects[3] = { "rigid-aero", "rigid-effects", "rigid-effects-imu" };
    for (int level = 0; level < 3; level++) {
        start_effects(level);
        (void)measure(true);
        start_effects(level);
        report(effects[level], measure(true));
    }
#endif
    cm_semihost_exit(1);
}
