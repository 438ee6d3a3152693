/*
 * The built-in scenarios: open-loop motor scripts that fly any vehicle the same way. Their
 * commands are fractions k of each rotor's hover thrust (Omega = Omega_hover sqrt(k)), and
 * the times at which a phase must end for the vehicle to stop climbing or to touch down
 * softly are found on a one-dimensional model of the vertical flight the phases give: the
 * motor lag (the rotors' first-order response, its up and down time constants) delays each
 * thrust step, and a script with fixed times would leave the vehicle climbing or sinking
 * after the brake by an amount that grows with the lag (a 72 ms Crazyflie motor: 0.3 m/s).
 */
#include "hal/script.h"
#include "hal/motor.h"

#include <math.h>
#include <string.h>

#include "qs/model_rigid.h"
#include "qs/names.h"

const char *const hal_scenario_names[HAL_SCENARIO_COUNT] = {
    "takeoff-hover-land",
    "roll-step",
};

const char *const hal_scenario_descriptions[HAL_SCENARIO_COUNT] = {
    "rest on the ground, spin up, climb 1.47 m, stop, hover, descend at about 0.5 m/s, "
    "flare, touch down at about 0.12 m/s, stop (12 s; heights and speeds scale down on a "
    "vehicle with a thrust-to-weight under 1.3)",
    "climb 1.47 m, stop, hover, then a 0.1 s roll-torque step (left rotors +5 % thrust) and "
    "its opposite, leaving a bank of a few degrees (5 s; with rotor drag, as x500's, the "
    "drag on the hubs above the centre of mass then swings the bank back through level)",
};

qs_err hal_scenario_by_name(const char *name, hal_scenario_id *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    const int i = qs_name_index(hal_scenario_names, HAL_SCENARIO_COUNT, name);
    if (i < 0)
        return QS_ERR_UNKNOWN_NAME;
    *out = (hal_scenario_id)i;
    return QS_OK;
}

/* The thrust steps (+-15 % of hover) need this much headroom over hover thrust; a vehicle
   with less flies them scaled down to half of what it has, but not below 2 %. */
#define STEP_FULL 0.15
#define STEP_MIN 0.02

/* The vertical model's step, and how long a thrust transient is let settle. */
#define SIM_DT_S 0.001
#define SETTLE_S 0.5

/* One phase: from t_s on, every rotor at thrust fraction k of its hover thrust (0: stopped),
   with roll / pitch / yaw differentials as fractions of it. */
typedef struct phase {
    double t_s, k, roll, pitch, yaw;
} phase;
#define PHASES_MAX 12

/*
 * The vertical flight of the phases, level: height z of the gear above the ground, vertical
 * speed v, normalised rotor speed s = Omega / Omega_hover (thrust fraction s^2). A rotor
 * follows its command sqrt(k) with time constant tau_up or tau_down (exact exponential
 * over a step); dv/dt = g (s^2 - 1) + N / M, N the four gear points' contact force of
 * qs/model_rigid.h (spring k, damper c ramped in over the static sink). The contact
 * matters: the springs, pressed by the weight at rest, give back their energy when the
 * thrust steps up (on an x500, 0.03 m/s more climb than the thrust alone).
 */
typedef struct vert {
    double z_m, v_m_s, s;
} vert;

typedef struct vert_model {
    const qs_params *p;
    double k4_n_m, c4_n_s_m, depth_m, inv_mass_1_kg;
} vert_model;

static void vert_model_init(vert_model *vm, const qs_params *p)
{
    qs_scalar k, c, depth;
    qs_rigid_ground_constants(p, &k, &c, &depth);
    vm->p = p;
    vm->k4_n_m = 4.0 * (double)k;
    vm->c4_n_s_m = 4.0 * (double)c;
    vm->depth_m = (double)depth;
    vm->inv_mass_1_kg = 1.0 / (double)p->mass_kg;
}

/* At rest on the ground, rotors stopped. */
static vert vert_rest(const vert_model *vm)
{
    const vert m = { -(double)vm->p->mass_kg * (double)vm->p->gravity_m_s2 / vm->k4_n_m, 0, 0 };
    return m;
}

static void vert_step(const vert_model *vm, vert *m, double k)
{
    const qs_params *p = vm->p;
    const double target = sqrt(k);
    const double tau = target > m->s ? (double)p->motor_tau_up_s : (double)p->motor_tau_down_s;
    const double s0 = m->s;
    m->s = tau > 0 ? target + (s0 - target) * exp(-SIM_DT_S / tau) : target;
    const double sm = 0.5 * (s0 + m->s);
    double a = (double)p->gravity_m_s2 * (sm * sm - 1.0);
    if (m->z_m < 0) {
        const double delta = -m->z_m;
        const double c = fmin(vm->c4_n_s_m, vm->c4_n_s_m * delta / vm->depth_m);
        a += fmax(0.0, vm->k4_n_m * delta - c * m->v_m_s) * vm->inv_mass_1_kg;
    }
    m->v_m_s += a * SIM_DT_S;
    m->z_m += m->v_m_s * SIM_DT_S;
}

/* Fly phases ph[0..n) from rest until t_end_s; *touch_s: the first time after t_from_s
   that the gear is back on the ground (or t_end_s). */
static vert vert_fly(const vert_model *vm, const phase *ph, size_t n, double t_end_s,
                     double t_from_s, double *touch_s)
{
    vert m = vert_rest(vm);
    size_t j = 0;
    const long steps = lround(t_end_s / SIM_DT_S);
    if (touch_s != NULL)
        *touch_s = t_end_s;
    for (long i = 0; i < steps; i++) {
        const double t = (double)i * SIM_DT_S;
        while (j + 1 < n && ph[j + 1].t_s <= t)
            j++;
        vert_step(vm, &m, ph[j].k);
        if (touch_s != NULL && t >= t_from_s && m.z_m <= 0) {
            *touch_s = t + SIM_DT_S;
            break;
        }
    }
    return m;
}

/* The start of phase ph[at] (the hover, after a brake) within [lo, hi] at which the
   vertical speed SETTLE_S later is 0: starting later brakes longer (bisection). */
static double solve_hover(const vert_model *vm, phase *ph, size_t at, double lo, double hi)
{
    for (int it = 0; it < 40 && hi - lo > 0.5 * SIM_DT_S; it++) {
        const double mid = 0.5 * (lo + hi);
        ph[at].t_s = mid;
        if (vert_fly(vm, ph, at + 1, mid + SETTLE_S, 0, NULL).v_m_s > 0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The start of phase ph[at] (the brake, after the climb) within [lo, hi] at which the
   climb's apex, braking until the speed turns, is apex_m above the start (bisection). */
static double solve_brake(const vert_model *vm, phase *ph, size_t at, double apex_m, double lo,
                          double hi)
{
    const vert rest = vert_rest(vm);
    for (int it = 0; it < 40 && hi - lo > 0.5 * SIM_DT_S; it++) {
        const double mid = 0.5 * (lo + hi);
        ph[at].t_s = mid;
        vert m = rest;
        size_t j = 0;
        for (long i = 0; i < lround(12.0 / SIM_DT_S); i++) {
            const double t = (double)i * SIM_DT_S;
            while (j < at && ph[j + 1].t_s <= t)
                j++;
            vert_step(vm, &m, ph[j].k);
            if (j == at && m.v_m_s <= 0)
                break; /* the apex */
        }
        if (m.z_m - rest.z_m < apex_m)
            lo = mid; /* braking later climbs higher */
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* Standard-PWM pulse (us) that makes the motor map run a rotor hovering at hover_rad_s at
   thrust fraction k of its hover thrust. */
static qs_scalar hover_pulse(const qs_params *p, double hover_rad_s, double k)
{
    if (!(k > 0))
        return QS_K(1000.0);
    return (qs_scalar)(1000.0 + 1000.0 * hal_motor_command_for(p, hover_rad_s * sqrt(k)));
}

/* The phases of scenario id for thrust steps of e (fraction of hover): ph, their count. */
static size_t plan(hal_scenario_id id, const qs_params *p, double e, phase ph[PHASES_MAX])
{
    vert_model vm;
    vert_model_init(&vm, p);
    size_t n = 0;
    /* Climb at 1 + e, brake at 1 - e until the vertical speed settles at 0: to the height
       ideal motors reach in 1 s of each, g e (1 s)^2 (1.47 m at e = 0.15); slow motors
       climb longer for it (a Crazyflie's 72 ms lag: 0.27 s). */
    ph[n++] = (phase){ 0.0, 0, 0, 0, 0 };     /* armed, stopped, resting */
    ph[n++] = (phase){ 0.5, 1 + e, 0, 0, 0 }; /* spin up and climb */
    ph[n++] = (phase){ 1.5, 1 - e, 0, 0, 0 }; /* brake, start solved */
    ph[n - 1].t_s = solve_brake(&vm, ph, n - 1, (double)p->gravity_m_s2 * e, 1.0, 2.5);
    ph[n++] = (phase){ 2.5, 1.0, 0, 0, 0 };   /* hover */
    ph[n - 1].t_s = solve_hover(&vm, ph, n - 1, ph[n - 2].t_s + 0.1, ph[n - 2].t_s + 2.0);
    const double hover_s = ph[n - 1].t_s;
    const double s = e / STEP_FULL;
    if (id == HAL_SCENARIO_ROLL_STEP) {
        /* Left rotors +5 %, right -5 %: a roll torque about +x; then the opposite. */
        ph[n++] = (phase){ hover_s + 0.5, 1.0, 0.05 * s, 0, 0 };
        ph[n++] = (phase){ hover_s + 0.6, 1.0, -0.05 * s, 0, 0 };
        ph[n++] = (phase){ hover_s + 0.7, 1.0, 0, 0, 0 };
        return n;
    }
    /* Down: 1 s at 1 - e/3 (a sink of about g e/3 = 0.5 m/s), then constant sink; a flare
       at 1 + e/3 for 0.75 s takes three quarters of that speed away, timed so that the
       gear touches 0.3 s after it; then less than the weight until stopped. */
    ph[n++] = (phase){ hover_s + 3.0, 1 - e / 3, 0, 0, 0 };
    ph[n++] = (phase){ hover_s + 4.0, 1.0, 0, 0, 0 };
    ph[n++] = (phase){ 0, 1 + e / 3, 0, 0, 0 }; /* flare, start solved below */
    ph[n++] = (phase){ 0, 1.0, 0, 0, 0 };       /* slow sink to the touch */
    const size_t flare = n - 2;
    /* The flare starts when the height left is what 0.75 s of flare and 0.3 s of slow sink
       cover: find it as the start at which the height 0.3 s after the flare ends is 0. */
    double lo = hover_s + 4.0 + SIM_DT_S, hi = 11.0;
    for (int it = 0; it < 40 && hi - lo > 0.5 * SIM_DT_S; it++) {
        const double mid = 0.5 * (lo + hi);
        ph[flare].t_s = mid;
        ph[flare + 1].t_s = mid + 0.75;
        double touch_s;
        (void)vert_fly(&vm, ph, n, mid + 1.05, hover_s + 1.0, &touch_s);
        if (touch_s >= mid + 1.05)
            lo = mid; /* still in the air: the flare may start later */
        else
            hi = mid;
    }
    ph[flare].t_s = 0.5 * (lo + hi);
    ph[flare + 1].t_s = ph[flare].t_s + 0.75;
    double touch_s;
    (void)vert_fly(&vm, ph, n, 12.0, hover_s + 1.0, &touch_s);
    /* Times strictly increasing whatever the model says (a touch before the slow sink). */
    touch_s = fmax(touch_s, ph[n - 1].t_s + SIM_DT_S);
    ph[n++] = (phase){ touch_s, 1 - 2 * e / 3, 0, 0, 0 }; /* on the ground: below the weight */
    ph[n++] = (phase){ touch_s + 0.6, 0, 0, 0, 0 };      /* stop */
    return n;
}

qs_err hal_scenario_build(hal_scenario_id id, const qs_params *p, const qs_frame *f,
                          const qs_scalar hover_omega_rad_s[QS_ROTOR_COUNT], hal_script *out)
{
    if (p == NULL || f == NULL || hover_omega_rad_s == NULL || out == NULL || (int)id < 0 ||
        id >= HAL_SCENARIO_COUNT)
        return QS_ERR_ARG;
    /* Thrust headroom: the rotor nearest its limit, (omega_max / hover)^2 - 1 of hover. */
    double headroom = HUGE_VAL;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const double r = (double)p->omega_max_rad_s / (double)hover_omega_rad_s[i];
        headroom = fmin(headroom, r * r - 1.0);
    }
    const double e = fmin(STEP_FULL, 0.5 * headroom);
    if (!(e >= STEP_MIN))
        return QS_ERR_TRIM;
    phase ph[PHASES_MAX];
    const size_t n = plan(id, p, e, ph);
    memset(out, 0, sizeof *out);
    out->esc = true;
    out->protocol = HAL_ESC_PWM;
    /* 5 s and 12 s, or longer when a slow vehicle's phases run later. */
    out->end_s = fmax(id == HAL_SCENARIO_ROLL_STEP ? 5.0 : 12.0, ph[n - 1].t_s + 1.0);
    out->count = n;
    for (size_t j = 0; j < n; j++) {
        out->cmd[j].t_s = ph[j].t_s;
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            const qs_rotor *r = &f->rotor[i];
            /* U2 = sum y_i T_i, U3 = sum -x_i T_i, U4 = sum -s_i d W_i (qs/mixer.h) */
            const double sy = r->y_m > 0 ? 1.0 : r->y_m < 0 ? -1.0 : 0.0;
            const double sx = r->x_m > 0 ? 1.0 : r->x_m < 0 ? -1.0 : 0.0;
            const double k = ph[j].k * (1.0 + ph[j].roll * sy - ph[j].pitch * sx -
                                        ph[j].yaw * (double)r->spin);
            if ((double)hover_omega_rad_s[i] * sqrt(k) > (double)p->omega_max_rad_s)
                return QS_ERR_TRIM; /* cannot happen: e keeps k within the headroom */
            out->cmd[j].v[i] = hover_pulse(p, (double)hover_omega_rad_s[i], k);
        }
    }
    return QS_OK;
}
