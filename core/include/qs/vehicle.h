/*
 * A vehicle: one model, its motor lag, its integrator and its state, in one caller-owned
 * struct (no allocation, no globals). This is what a fixed-step loop steps.
 *
 *   qs_params p;  qs_params_preset("paper-table1", &p);
 *   qs_frame f;   qs_frame_preset(QS_FRAME_PAPER, &p, &f);
 *   qs_vehicle v; qs_vehicle_init(&v, QS_MODEL_PAPER, &p, &f, QS_K(0.001));
 *   loop: qs_vehicle_step(&v, omega_cmd_rad_s); read v.x[...]
 */
#ifndef QS_VEHICLE_H
#define QS_VEHICLE_H

#include <stddef.h>
#include <stdint.h>

#include "qs/battery.h"
#include "qs/error.h"
#include "qs/mixer.h"
#include "qs/model_paper.h"
#include "qs/model_paper_q.h"
#include "qs/model_rigid.h"
#include "qs/params.h"
#include "qs/rk4.h"
#include "qs/rotor_lag.h"
#include "qs/scalar.h"
#include "qs/sensors.h"
#include "qs/step_check.h"
#include "qs/wind.h"

typedef enum qs_model_id {
    QS_MODEL_PAPER = 0, /* the seed paper's model, qs/model_paper.h */
    QS_MODEL_RIGID,     /* the rigid-body Newton-Euler model, qs/model_rigid.h */
    QS_MODEL_COUNT
} qs_model_id;

/* "paper", "rigid", indexed by qs_model_id. */
extern const char *const qs_model_names[QS_MODEL_COUNT];

/* Model id of name; QS_ERR_UNKNOWN_NAME if none. */
qs_err qs_model_by_name(const char *name, qs_model_id *out);

/* Number of states of model id (paper: 16, rigid: 17), 0 for an unknown id. */
size_t qs_model_state_size(qs_model_id id);

/* Name of state i of model id ("x", "dphi", "qw", "omega1"), or NULL. */
const char *qs_model_state_name(qs_model_id id, size_t i);

/* Index of the first rotor speed in model id's state. */
size_t qs_model_rotor_index(qs_model_id id);

/*
 * Initial conditions, as a user gives them (the CLI's --ic): the paper model's are its
 * states; the rigid model's are x y z vx vy vz phi theta psi p q r omega1..omega4, Euler
 * angles (Z-Y-X) in place of the quaternion. Both have 16, rotors last.
 */
#define QS_IC_COUNT 16
#define QS_IC_ROTOR1 12
const char *qs_model_ic_name(qs_model_id id, size_t i);

/*
 * The divergence guard: after every step, one test of the sum of the state's magnitudes,
 * !(sum |x_i| <= QS_GUARD_BOUND), which is true when any state is NaN or infinite (NaN
 * and infinities propagate through the sum) and when any state has run beyond anything
 * the model describes (10^6 km, 10^9 m/s, 10^9 rad/s; magnitudes cannot cancel). Tripped, it latches: the vehicle
 * steps no more, and its step count stays at the last good step (qs_vehicle_step).
 */
#define QS_GUARD_BOUND 1e9

typedef struct qs_guard {
    bool tripped;       /* latched until qs_vehicle_init */
    bool nonfinite;     /* the failed step gave a NaN or infinity (else: beyond the bound) */
    uint8_t state;      /* its first non-finite state (else the largest in magnitude), an
                           index of qs_model_state_name */
    uint64_t step;      /* the step that failed: 1 + the last good step's number */
    qs_scalar value;    /* that state's value after the failed step */
} qs_guard;

/* The rate envelope as a run sees it. */
typedef struct qs_rate_watch {
    bool exceeded;        /* the body rate |w| exceeded rate_max_rad_s ... */
    uint64_t step;        /* ... first at this step count (v->steps then) */
    qs_scalar rate_rad_s; /* |w| then */
} qs_rate_watch;

struct qs_vehicle;

/*
 * The effects beyond the model that carry state of their own: the wind with its
 * turbulence (qs/wind.h) and the battery (qs/battery.h), reached through this table so that
 * an image links them only when it names them (as the models, below). qs_vehicle_init and
 * qs_vehicle_init_opts take qs_vehicle_effects; qs_vehicle_init_class takes what
 * qs_vehicle_opts.effects names (NULL: still air and no supply model; a parameter set that
 * asks for wind, turbulence or a battery is then refused with QS_ERR_NO_EFFECTS).
 */
typedef struct qs_effects_class {
    qs_err (*init)(struct qs_vehicle *v, const qs_params *p, qs_scalar dt_s, uint64_t seed);
    /* After a step: the pack's discharge, the turbulence's next value. */
    void (*after_step)(struct qs_vehicle *v);
} qs_effects_class;

extern const qs_effects_class qs_vehicle_effects; /* defined in vehicle_effects.c */

/*
 * A model as the vehicle runs it: its init and its step, reached through this table so that
 * an image links only the models it names (qs_vehicle_init_class with &qs_model_rigid
 * carries no paper model; qs_vehicle_init by id carries both).
 */
typedef struct qs_model_class {
    qs_model_id id;
    bool fixed; /* the fixed-point backend: the model steps its own integer state and
                   mirrors it into v->x after every step (qs_model_paper_q) */
    qs_err (*init)(struct qs_vehicle *v, const qs_params *p, const qs_frame *f, bool ground);
    /* One step; returns the guard's sum (qs_paper_step, qs_rigid_step). */
    qs_scalar (*step)(struct qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT]);
} qs_model_class;

extern const qs_model_class qs_model_paper; /* defined in model_paper.c */
extern const qs_model_class qs_model_rigid; /* defined in model_rigid.c */
#if QS_VEHICLE_FIXED
/* The paper model in fixed point (qs/model_paper_q.h), defined in model_paper_q.c. */
extern const qs_model_class qs_model_paper_q;
#endif

/*
 * The fixed-point backend inside a vehicle: the integer model and the state it last
 * mirrored into v->x. v->x stays the state a caller reads and sets: a step that finds v->x
 * changed since its mirror (set by hand, qs_vehicle_set_ic) takes it into the integer
 * state first, so "free to read and to set between steps" holds for this backend too.
 */
typedef struct qs_vehicle_q {
    qs_paper_q paper;
    qs_scalar mirror[QS_STATE_MAX];
} qs_vehicle_q;
typedef struct qs_vehicle {
    qs_model_id model;
    const qs_model_class *cls;
    union {
        qs_paper_model paper;
        qs_rigid_model rigid;
#if QS_VEHICLE_FIXED
        qs_vehicle_q q; /* cls->fixed (not in the floating-point cross builds) */
#endif
    } m;
    qs_rotor_lag lag;
    qs_rk4 rk4;
    qs_scalar x[QS_STATE_MAX]; /* state, model's order; free to read and to set between steps */
    qs_rigid_contact contact;  /* rigid model: the ground friction's anchors (all zero: none
                                  held; a state set by hand may want them cleared) */
    uint64_t steps;            /* steps taken since init; t = steps * dt */
    qs_scalar omega_max_rad_s; /* commands above it are clamped to it (counted) */
    qs_scalar_bits omega_max_bits; /* its bits: one compare per command tells it is fine */
    qs_scalar rate_max_sq_rad2_s2; /* rate_max_rad_s^2 */
    qs_guard guard;
    qs_rate_watch rate_watch;  /* filled by qs_vehicle_watch_rate */
    uint32_t cmd_invalid;      /* rotor commands that were NaN or negative: taken as 0 */
    uint32_t cmd_clamped;      /* rotor commands above omega_max_rad_s: taken as omega_max */
    const qs_effects_class *fx; /* the effects linked (NULL: none) */
    qs_wind wind;              /* rigid model: the air it flies in (mean wind, turbulence);
                                  its wind_w_m_s is the next step's */
    qs_battery battery;        /* the supply: ideal unless battery_capacity_ah > 0 */
    bool sag;                  /* a real pack (battery_capacity_ah > 0 and cells): each
                                  command is scaled by V / V_full, the pack discharged */
    bool fx_step;              /* sag or turbulence: fx->after_step runs after each step */
    qs_scalar dt_s;            /* the step */
    qs_scalar rotor_d_n_m_s2[QS_ROTOR_COUNT]; /* d_i, for the motors' shaft power */
    qs_scalar rotor_drag_base_n_s2_m; /* rotor_drag_n_s2_m, for the fault gains */
} qs_vehicle;

/*
 * Set v up for model id with validated parameters p, rotor table f and step dt_s (s, > 0).
 * The state starts at rest: all zeros (rotors stopped). The step is checked against every
 * stiff term (qs_step_check; call it for the details). Returns QS_OK or an error:
 * QS_ERR_ARG, QS_ERR_UNKNOWN_NAME (id), QS_ERR_STEP_UNSTABLE, qs_rk4_init /
 * qs_rotor_lag_init / model errors.
 */
qs_err qs_vehicle_init(qs_vehicle *v, qs_model_id id, const qs_params *p, const qs_frame *f,
                       qs_scalar dt_s);

/* Options of qs_vehicle_init_opts; all false is qs_vehicle_init. */
typedef struct qs_vehicle_opts {
    bool no_ground;     /* rigid model: no ground contact (free flight) */
    bool no_step_check; /* for analyses that never step (linearisation): dt is not checked
                           against the stiff terms; such a vehicle must not be stepped */
    uint64_t seed;      /* the turbulence's seed (qs/wind.h); 0 is a seed like any other */
    const qs_effects_class *effects; /* qs_vehicle_init_class: the effects to link (NULL:
                                        none); the by-id inits take qs_vehicle_effects */
    bool fixed;         /* the by-id inits: the fixed-point backend (qs_model_paper_q); a
                           -DQS_SCALAR=fixed build takes it always */
} qs_vehicle_opts;

/* qs_vehicle_init with options (opts may be NULL). */
qs_err qs_vehicle_init_opts(qs_vehicle *v, qs_model_id id, const qs_params *p,
                            const qs_frame *f, qs_scalar dt_s, const qs_vehicle_opts *opts);

/*
 * The same with the model given as its class (&qs_model_paper, &qs_model_rigid): what a
 * firmware image calls so that it links the one model it flies.
 */
qs_err qs_vehicle_init_class(qs_vehicle *v, const qs_model_class *cls, const qs_params *p,
                             const qs_frame *f, qs_scalar dt_s, const qs_vehicle_opts *opts);

/* Set the state from initial conditions ic[QS_IC_COUNT] (see qs_model_ic_name); the rigid
   model's friction anchors are cleared with it. */
void qs_vehicle_set_ic(qs_vehicle *v, const qs_scalar ic[QS_IC_COUNT]);

/*
 * The envelope of initial conditions: |position| <= QS_IC_POSITION_MAX_M per axis,
 * |velocity| <= QS_IC_SPEED_MAX_M_S per axis, |angle| <= QS_IC_ANGLE_MAX_RAD (the models'
 * sin/cos keep their accuracy there), body-rate magnitude |w| <= p->rate_max_rad_s (the
 * paper model's Euler-angle rates as its w), rotor speeds in [0, p->omega_max_rad_s].
 * Returns QS_OK, or QS_ERR_NONFINITE / QS_ERR_RANGE with *bad the first offending ic index
 * (for the rates: the largest of the three).
 */
typedef enum qs_ic_kind {
    QS_IC_POSITION = 0, /* m */
    QS_IC_SPEED,        /* m/s */
    QS_IC_ANGLE,        /* rad */
    QS_IC_RATE,         /* rad/s: body rate (rigid) or Euler-angle rate (paper) */
    QS_IC_ROTOR         /* rad/s */
} qs_ic_kind;

/* What initial condition i of model id is (i < QS_IC_COUNT; QS_IC_ROTOR otherwise). */
qs_ic_kind qs_model_ic_kind(qs_model_id id, size_t i);

#define QS_IC_POSITION_MAX_M 1e5
#define QS_IC_SPEED_MAX_M_S 300.0
#define QS_IC_ANGLE_MAX_RAD 1e4
qs_err qs_vehicle_check_ic(qs_model_id id, const qs_params *p, const qs_scalar ic[QS_IC_COUNT],
                           size_t *bad);

/*
 * Put a rigid vehicle with the ground on at rest on it (QS_OK and nothing changed
 * otherwise): z such that each of its lowest landing-gear points carries a share of the
 * weight less the rotors' thrust at their present speeds, sunk delta = (M g - T_z)_+ /
 * (n k) below z = 0 (n the points at the lowest height: 4 level, 2 tilted about one axis,
 * 1 about both), and the friction's anchors cleared. Level and still, that is the static
 * equilibrium: the first steps do not move it (no fall-and-overshoot). Tilted, the lowest
 * point is placed and the vehicle then settles onto its gear. Everything but z stays as
 * set.
 */
qs_err qs_vehicle_rest_on_ground(qs_vehicle *v);

/* Initial condition index of the rigid model's z (an --ic that sets it is not moved). */
#define QS_IC_RIGID_Z 2

/*
 * A start the ground contact can take (rigid model, ground on; QS_OK otherwise), for the
 * state as set: no landing-gear point deeper in the ground than M g / k, the depth the
 * whole weight on one point would press it to (the contact's step-size check holds for
 * loads near the weight; kilometres deep, the spring and friction are far stiffer than
 * checked). QS_ERR_RANGE with *depth_m the deepest point's depth and *limit_m the limit.
 */
qs_err qs_vehicle_check_ground_start(const qs_vehicle *v, qs_scalar *depth_m, qs_scalar *limit_m);

/*
 * Rotor i's thrust and drag coefficients times gain[i] in [0, 1] from the next step on (a
 * damaged propeller, for fault injection; all 1 is the vehicle as set up), and with them
 * its rotor drag, ground effect and share of the shaft power. f: the rotor
 * table v was set up with (not kept in the vehicle, to spare its RAM). QS_ERR_ARG.
 */
qs_err qs_vehicle_set_rotor_gains(qs_vehicle *v, const qs_frame *f,
                                  const qs_scalar gain[QS_ROTOR_COUNT]);

/*
 * Sensor readings of the current state (qs_sensors_read of qs_vehicle_truth: the plain
 * sample of step v->steps, or with IMU realism the output s was last updated to).
 * The rigid model only: QS_ERR_ARG for the paper model, whose angles are not an attitude.
 */
qs_err qs_vehicle_sense(const qs_vehicle *v, const qs_sensors *s, qs_sensor_sample *out);

/*
 * One step with rotor speed commands omega_cmd_rad_s[4] (steady-state targets in
 * [0, omega_max]; a NaN or negative command is taken as 0 and counted in cmd_invalid, one
 * above omega_max as omega_max, counted in cmd_clamped). With a real battery (v->sag) each
 * command is scaled by the pack's V / V_full of the last step (a motor's speed follows its
 * supply voltage), and the pack is discharged by the motors' power after the step; the
 * turbulence, if any, then moves on to the next step's wind. Then the divergence guard: QS_OK,
 * or QS_ERR_DIVERGED when this step tripped it (v->guard says which state, v->x holds the
 * failed step's result, v->steps stays at the last good step: a caller that needs the last
 * good state keeps a copy) or when it had tripped before (nothing done).
 */
qs_err qs_vehicle_step(qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT]);

/*
 * The motors' shaft power now, sum_i d_i Omega_i^3 (W): the rotors' drag torque times their
 * speed (the battery's load, qs/battery.h).
 */
qs_scalar qs_vehicle_shaft_power_w(const qs_vehicle *v);

/*
 * The supply now: a real pack's terminal voltage and current over the last step; an ideal
 * supply's V_full and the current of the present power, P / (eta V_full); 0 and 0 without
 * cells.
 */
void qs_vehicle_supply(const qs_vehicle *v, qs_scalar *volts_v, qs_scalar *amps_a);

/* The true values the sensors sample at the present step (rigid model; QS_ERR_ARG else). */
qs_err qs_vehicle_truth(const qs_vehicle *v, qs_sensor_truth *out);

/*
 * The rate envelope, for a loop to call after each step (host platforms do; a firmware
 * image need not): the first step whose body-rate magnitude exceeds rate_max_rad_s is noted
 * in v->rate_watch (the run goes on: its accuracy, not its stability, is at stake first).
 * Returns true while nothing has been noted.
 */
bool qs_vehicle_watch_rate(qs_vehicle *v);

#endif /* QS_VEHICLE_H */
