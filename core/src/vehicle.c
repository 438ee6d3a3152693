#include "qs/vehicle.h"
#include "qs/names.h"
#include "qs/quat.h"

#include <string.h>

const char *const qs_model_names[QS_MODEL_COUNT] = { "paper", "rigid" };

static const char *const paper_state_names[QS_PAPER_NX] = {
    "x", "vx", "y", "vy", "z", "vz", "phi", "dphi", "theta", "dtheta", "psi", "dpsi",
    "omega1", "omega2", "omega3", "omega4",
};

static const char *const rigid_state_names[QS_RIGID_NX] = {
    "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r",
    "omega1", "omega2", "omega3", "omega4",
};

static const char *const rigid_ic_names[QS_IC_COUNT] = {
    "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r",
    "omega1", "omega2", "omega3", "omega4",
};

qs_err qs_model_by_name(const char *name, qs_model_id *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    const int i = qs_name_index(qs_model_names, QS_MODEL_COUNT, name);
    if (i < 0)
        return QS_ERR_UNKNOWN_NAME;
    *out = (qs_model_id)i;
    return QS_OK;
}

size_t qs_model_state_size(qs_model_id id)
{
    return id == QS_MODEL_PAPER ? QS_PAPER_NX : id == QS_MODEL_RIGID ? QS_RIGID_NX : 0;
}

const char *qs_model_state_name(qs_model_id id, size_t i)
{
    if (id == QS_MODEL_PAPER && i < QS_PAPER_NX)
        return paper_state_names[i];
    if (id == QS_MODEL_RIGID && i < QS_RIGID_NX)
        return rigid_state_names[i];
    return NULL;
}

size_t qs_model_rotor_index(qs_model_id id)
{
    return id == QS_MODEL_RIGID ? QS_RIGID_OMEGA1 : QS_PAPER_OMEGA1;
}

const char *qs_model_ic_name(qs_model_id id, size_t i)
{
    if (i >= QS_IC_COUNT)
        return NULL;
    if (id == QS_MODEL_PAPER)
        return paper_state_names[i];
    if (id == QS_MODEL_RIGID)
        return rigid_ic_names[i];
    return NULL;
}

qs_err qs_vehicle_init(qs_vehicle *v, qs_model_id id, const qs_params *p, const qs_frame *f,
                       qs_scalar dt_s)
{
    return qs_vehicle_init_opts(v, id, p, f, dt_s, NULL);
}

qs_err qs_vehicle_init_opts(qs_vehicle *v, qs_model_id id, const qs_params *p,
                            const qs_frame *f, qs_scalar dt_s, const qs_vehicle_opts *opts)
{
    if (id != QS_MODEL_PAPER && id != QS_MODEL_RIGID)
        return v == NULL || p == NULL || f == NULL ? QS_ERR_ARG : QS_ERR_UNKNOWN_NAME;
    qs_vehicle_opts o = { .no_ground = false };
    if (opts != NULL)
        o = *opts;
    o.effects = &qs_vehicle_effects;
#if QS_FIXED
    o.fixed = true; /* a fixed-point build: the integer models only */
#endif
    const qs_model_class *cls;
    if (o.fixed) {
#if QS_VEHICLE_FIXED
        if (id == QS_MODEL_RIGID)
            return QS_ERR_NOT_FIXED;
        cls = &qs_model_paper_q;
#else
        return QS_ERR_NOT_FIXED; /* a floating-point cross build: no fixed backend linked */
#endif
    } else {
#if QS_FIXED
        cls = NULL;
#else
        cls = id == QS_MODEL_RIGID ? &qs_model_rigid : &qs_model_paper;
#endif
    }
    return qs_vehicle_init_class(v, cls, p, f, dt_s, &o);
}

qs_err qs_vehicle_init_class(qs_vehicle *v, const qs_model_class *cls, const qs_params *p,
                             const qs_frame *f, qs_scalar dt_s, const qs_vehicle_opts *opts)
{
    if (v == NULL || cls == NULL || p == NULL || f == NULL)
        return QS_ERR_ARG;
    memset(v, 0, sizeof *v);
    v->model = cls->id;
    v->cls = cls;
    v->omega_max_rad_s = p->omega_max_rad_s;
    v->omega_max_bits = qs_scalar_to_bits(p->omega_max_rad_s);
    v->rate_max_sq_rad2_s2 = p->rate_max_rad_s * p->rate_max_rad_s;
    const bool ground = opts == NULL || !opts->no_ground;
    qs_err err = qs_rk4_init(&v->rk4, dt_s);
    if (err == QS_OK)
        err = qs_rotor_lag_init(&v->lag, p);
    if (err == QS_OK)
        err = cls->init(v, p, f, ground);
    v->dt_s = dt_s;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        v->rotor_d_n_m_s2[i] = f->rotor[i].drag_coeff_n_m_s2;
    v->rotor_drag_base_n_s2_m = p->rotor_drag_n_s2_m;
    v->fx = opts != NULL ? opts->effects : NULL;
    if (err == QS_OK && v->fx != NULL) {
        err = v->fx->init(v, p, dt_s, opts->seed);
    } else if (err == QS_OK) {
        /* Without the effects: still air and no supply, and nothing that asks otherwise. */
        const bool wind = p->wind_x_m_s != 0 || p->wind_y_m_s != 0 || p->wind_z_m_s != 0;
        const bool turb = p->turb_sigma_u_m_s > 0 || p->turb_sigma_v_m_s > 0 ||
                          p->turb_sigma_w_m_s > 0;
        if (wind || turb || p->battery_capacity_ah > 0)
            err = QS_ERR_NO_EFFECTS;
    }
    if (err == QS_OK && (opts == NULL || !opts->no_step_check))
        err = qs_step_check(p, f, cls->id == QS_MODEL_RIGID, ground, dt_s, NULL);
    return err;
}

void qs_vehicle_set_ic(qs_vehicle *v, const qs_scalar ic[QS_IC_COUNT])
{
    if (v->model == QS_MODEL_RIGID) {
        qs_rigid_state_from_euler(&ic[0], &ic[3], &ic[6], &ic[9], &ic[QS_IC_ROTOR1], v->x);
        memset(&v->contact, 0, sizeof v->contact); /* a new state: nothing held yet */
        return;
    }
    memcpy(v->x, ic, QS_PAPER_NX * sizeof ic[0]);
}

/* What each initial condition is, for the envelope: paper (x vx y vy z vz phi dphi theta
   dtheta psi dpsi) and rigid (x y z vx vy vz phi theta psi p q r), rotors last. */
enum {
    IC_POS = QS_IC_POSITION,
    IC_SPEED = QS_IC_SPEED,
    IC_ANGLE = QS_IC_ANGLE,
    IC_RATE = QS_IC_RATE,
    IC_ROTOR = QS_IC_ROTOR
};
static const uint8_t ic_kind[QS_MODEL_COUNT][QS_IC_COUNT] = {
    { IC_POS, IC_SPEED, IC_POS, IC_SPEED, IC_POS, IC_SPEED, IC_ANGLE, IC_RATE, IC_ANGLE, IC_RATE,
      IC_ANGLE, IC_RATE, IC_ROTOR, IC_ROTOR, IC_ROTOR, IC_ROTOR },
    { IC_POS, IC_POS, IC_POS, IC_SPEED, IC_SPEED, IC_SPEED, IC_ANGLE, IC_ANGLE, IC_ANGLE, IC_RATE,
      IC_RATE, IC_RATE, IC_ROTOR, IC_ROTOR, IC_ROTOR, IC_ROTOR },
};

qs_ic_kind qs_model_ic_kind(qs_model_id id, size_t i)
{
    if ((id != QS_MODEL_PAPER && id != QS_MODEL_RIGID) || i >= QS_IC_COUNT)
        return QS_IC_ROTOR;
    return (qs_ic_kind)ic_kind[id][i];
}

qs_err qs_vehicle_check_ic(qs_model_id id, const qs_params *p, const qs_scalar ic[QS_IC_COUNT],
                           size_t *bad)
{
    if (p == NULL || ic == NULL || bad == NULL || (id != QS_MODEL_PAPER && id != QS_MODEL_RIGID))
        return QS_ERR_ARG;
    static const qs_scalar limit[] = { QS_K(QS_IC_POSITION_MAX_M), QS_K(QS_IC_SPEED_MAX_M_S),
                                       QS_K(QS_IC_ANGLE_MAX_RAD) };
    qs_scalar rate2 = 0, rate_big = -1;
    size_t rate_at = 0;
    for (size_t i = 0; i < QS_IC_COUNT; i++) {
        const qs_scalar v = ic[i], a = qs_abs(v);
        const unsigned kind = ic_kind[id][i];
        *bad = i;
        if (!qs_isfinite(v))
            return QS_ERR_NONFINITE;
        if (kind == IC_ROTOR) {
            if (!(v >= 0 && v <= p->omega_max_rad_s))
                return QS_ERR_RANGE;
        } else if (kind == IC_RATE) {
            rate2 += v * v;
            if (a > rate_big) {
                rate_big = a;
                rate_at = i;
            }
        } else if (!(a <= limit[kind])) {
            return QS_ERR_RANGE;
        }
    }
    *bad = rate_at;
    return rate2 <= p->rate_max_rad_s * p->rate_max_rad_s ? QS_OK : QS_ERR_RANGE;
}

/* The lowest landing-gear points' height above the centre of mass (R's third row r), and
   how many share it. */
static qs_scalar lowest_gear(const qs_rigid_model *m, const qs_scalar r[3], int *count)
{
    qs_scalar low = 0;
    int n = 0;
    for (int i = 0; i < QS_GEAR_COUNT; i++) {
        const qs_scalar *g = m->gear_m[i];
        const qs_scalar h = r[0] * g[0] + r[1] * g[1] + r[2] * g[2];
        if (n == 0 || h < low) {
            low = h;
            n = 1;
        } else if (h == low) {
            n++;
        }
    }
    *count = n;
    return low;
}

qs_err qs_vehicle_rest_on_ground(qs_vehicle *v)
{
    if (v == NULL)
        return QS_ERR_ARG;
    const qs_rigid_model *m = &v->m.rigid;
    if (v->model != QS_MODEL_RIGID || !m->ground)
        return QS_OK;
    qs_scalar r[3];
    qs_quat_row_z(&v->x[QS_RIGID_QW], r);
    int n;
    const qs_scalar low = lowest_gear(m, r, &n);
    /* Vertical thrust T_z = U1 R22 against the weight. */
    qs_scalar u[4], w;
    qs_mixer_apply(&m->mixer, &v->x[QS_RIGID_OMEGA1], u, &w);
    const qs_scalar load_n = m->gravity_m_s2 / m->inv_mass_1_kg - u[0] * r[2];
    const qs_scalar sink_m = load_n > 0 ? load_n / ((qs_scalar)n * m->ground_k_n_m) : QS_K(0.0);
    v->x[QS_RIGID_Z] = -low - sink_m;
    memset(&v->contact, 0, sizeof v->contact);
    return QS_OK;
}

qs_err qs_vehicle_check_ground_start(const qs_vehicle *v, qs_scalar *depth_m, qs_scalar *limit_m)
{
    if (v == NULL || depth_m == NULL || limit_m == NULL)
        return QS_ERR_ARG;
    *depth_m = 0;
    *limit_m = 0;
    const qs_rigid_model *m = &v->m.rigid;
    if (v->model != QS_MODEL_RIGID || !m->ground)
        return QS_OK;
    qs_scalar r[3];
    qs_quat_row_z(&v->x[QS_RIGID_QW], r);
    int n;
    const qs_scalar z_low = v->x[QS_RIGID_Z] + lowest_gear(m, r, &n);
    *depth_m = -z_low > 0 ? -z_low : QS_K(0.0);
    *limit_m = m->gravity_m_s2 / (m->inv_mass_1_kg * m->ground_k_n_m);
    /* The limit itself passes with its round-off: a vehicle resting tilted on one point
       (qs_vehicle_rest_on_ground) sinks M g / k exactly, as computed another way. */
    return *depth_m <= *limit_m + *limit_m * QS_K(1e-5) ? QS_OK : QS_ERR_RANGE;
}

qs_err qs_vehicle_set_rotor_gains(qs_vehicle *v, const qs_frame *f,
                                  const qs_scalar gain[QS_ROTOR_COUNT])
{
    if (v == NULL)
        return QS_ERR_ARG;
    if (v->cls->fixed)
        return QS_ERR_NOT_FIXED; /* its mixer rows are integers, made once (model_paper_q.h) */
    const qs_err err = qs_mixer_init_gains(
        v->model == QS_MODEL_RIGID ? &v->m.rigid.mixer : &v->m.paper.mixer, f, gain);
    if (err != QS_OK)
        return err;
    /* As the mixer's b_i and d_i: the ground effect's thrust, the rotor drag of a rotor and
       its share of the shaft power. */
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        v->rotor_d_n_m_s2[i] = f->rotor[i].drag_coeff_n_m_s2 * gain[i];
        if (v->model == QS_MODEL_RIGID) {
            v->m.rigid.rotor_b_n_s2[i] = f->rotor[i].thrust_coeff_n_s2 * gain[i];
            v->m.rigid.rotor_drag_n_s2_m[i] = v->rotor_drag_base_n_s2_m * gain[i];
        }
    }
    return QS_OK;
}

/* The guard tripped: record the first non-finite state, else the largest. Out of line. */
static __attribute__((noinline)) qs_err trip(qs_vehicle *v)
{
    qs_guard *g = &v->guard;
    const size_t n = qs_model_state_size(v->model);
    g->tripped = true;
    g->step = v->steps + 1;
    g->nonfinite = false;
    size_t at = 0;
    for (size_t i = 0; i < n; i++) {
        if (!qs_isfinite(v->x[i])) {
            g->nonfinite = true;
            at = i;
            break;
        }
        if (qs_abs(v->x[i]) > qs_abs(v->x[at]))
            at = i;
    }
    g->state = (uint8_t)at;
    g->value = v->x[at];
    return QS_ERR_DIVERGED;
}

/* Commands outside [0, omega_max] mended into out, and counted. Out of line: rare. */
static __attribute__((noinline)) void mend_commands(qs_vehicle *v, const qs_scalar *cmd,
                                                    qs_scalar *out)
{
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        qs_scalar c = cmd[i];
        if (c > v->omega_max_rad_s) {
            c = v->omega_max_rad_s;
            v->cmd_clamped++;
        } else if (!(c > 0)) {
            if (c != 0) /* -0 is a zero command, not a broken one */
                v->cmd_invalid++;
            c = 0;
        }
        out[i] = c;
    }
}

/* A motor's speed follows its supply: the commands times V / V_full of the last step (in
   place when cmd is out). Out of line: off by default. */
static __attribute__((noinline)) void sag_commands(const qs_vehicle *v, const qs_scalar *cmd,
                                                   qs_scalar *out)
{
    const qs_scalar s = v->battery.voltage_v * v->battery.inv_v_full_1_v;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        out[i] = cmd[i] * s;
}

qs_err qs_vehicle_step(qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    if (v->guard.tripped)
        return QS_ERR_DIVERGED;
    const qs_scalar *cmd = omega_cmd_rad_s;
    qs_scalar mended[QS_ROTOR_COUNT]; /* the mended or the sagged commands */
    const qs_scalar_bits max = v->omega_max_bits;
    /* One test of the four, without branches between them. */
    const unsigned bad = (unsigned)(qs_scalar_to_bits(cmd[0]) > max) |
                         (unsigned)(qs_scalar_to_bits(cmd[1]) > max) |
                         (unsigned)(qs_scalar_to_bits(cmd[2]) > max) |
                         (unsigned)(qs_scalar_to_bits(cmd[3]) > max);
    if (bad != 0) {
        mend_commands(v, cmd, mended);
        cmd = mended;
    }
    if (v->sag) {
        sag_commands(v, cmd, mended);
        cmd = mended;
    }
    const qs_scalar sum = v->cls->step(v, cmd);
    /* The guard: NaN and infinities propagate through the sum of magnitudes (the rotor
       states, left out when steady, stay between their start value and a mended command). */
    if (!(sum <= QS_K(QS_GUARD_BOUND)))
        return trip(v);
    v->steps++;
    if (v->fx_step)
        v->fx->after_step(v);
    return QS_OK;
}

qs_scalar qs_vehicle_shaft_power_w(const qs_vehicle *v)
{
    const qs_scalar *w = &v->x[qs_model_rotor_index(v->model)];
    qs_scalar sum = 0;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        sum += v->rotor_d_n_m_s2[i] * w[i] * w[i] * w[i];
    return sum;
}

void qs_vehicle_supply(const qs_vehicle *v, qs_scalar *volts_v, qs_scalar *amps_a)
{
    const qs_battery *b = &v->battery;
    if (v->sag || b->cells <= 0) {
        *volts_v = b->voltage_v;
        *amps_a = b->current_a;
        return;
    }
    /* An ideal supply is not stepped: the current of the present power at V_full. */
    *volts_v = b->v_full_v;
    *amps_a = qs_vehicle_shaft_power_w(v) * b->inv_efficiency * b->inv_v_full_1_v;
}

/* Where a model keeps its body rates (paper: its Euler-angle rates). */
static const uint8_t rate_index[QS_MODEL_COUNT][3] = {
    { QS_PAPER_DPHI, QS_PAPER_DTHETA, QS_PAPER_DPSI },
    { QS_RIGID_P, QS_RIGID_Q, QS_RIGID_R },
};

bool qs_vehicle_watch_rate(qs_vehicle *v)
{
    if (v->rate_watch.exceeded)
        return false;
    const uint8_t *ri = rate_index[v->model];
    const qs_scalar *x = v->x;
    const qs_scalar w2 = x[ri[0]] * x[ri[0]] + x[ri[1]] * x[ri[1]] + x[ri[2]] * x[ri[2]];
    if (!(w2 > v->rate_max_sq_rad2_s2))
        return true;
    v->rate_watch.exceeded = true;
    v->rate_watch.step = v->steps;
    v->rate_watch.rate_rad_s = qs_sqrt(w2);
    return false;
}

qs_err qs_vehicle_truth(const qs_vehicle *v, qs_sensor_truth *out)
{
    if (v == NULL || out == NULL || v->model != QS_MODEL_RIGID)
        return QS_ERR_ARG;
    out->step = v->steps;
    qs_rigid_specific_force(&v->m.rigid, &v->contact, v->x, out->specific_force_m_s2);
    for (int i = 0; i < 3; i++) {
        out->rate_rad_s[i] = v->x[QS_RIGID_P + i];
        out->pos_m[i] = v->x[QS_RIGID_X + i];
        out->vel_m_s[i] = v->x[QS_RIGID_VX + i];
    }
    for (int i = 0; i < 4; i++) {
        out->quat[i] = v->x[QS_RIGID_QW + i];
        out->omega_rad_s[i] = v->x[QS_RIGID_OMEGA1 + i];
        out->spin[i] = v->m.rigid.mixer.spin[i] > 0 ? 1 : -1;
    }
    return QS_OK;
}

qs_err qs_vehicle_sense(const qs_vehicle *v, const qs_sensors *s, qs_sensor_sample *out)
{
    if (v == NULL || s == NULL || out == NULL || v->model != QS_MODEL_RIGID)
        return QS_ERR_ARG;
    qs_sensor_truth t;
    (void)qs_vehicle_truth(v, &t);
    qs_sensors_read(s, &t, out);
    return QS_OK;
}
