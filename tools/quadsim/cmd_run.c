/* quadsim run: simulate one vehicle and write its state as CSV. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "qs/model_paper_q.h"
#include "hold.h"
#include "hal/esc.h"
#include "hal/fault.h"
#include "hal/loop.h"
#include "posix/out_file.h"
#include "hal/script.h"
#include "qs/trim.h"
#include "posix/param_file.h"
#include "posix/script_file.h"
#include "posix/sim_platform.h"

static const char help[] =
    "usage: quadsim run [OPTIONS]\n"
    "\n"
    "Simulate one vehicle on a fixed step and write its state as CSV (%.17g values).\n"
    "\n"
    "  --model NAME          model: paper (default; rigid with --scenario, --hold) or rigid\n"
    "  --preset NAME         vehicle: paper-table1 (the paper model's default), x500\n"
    "                        (the rigid model's default), iris, crazyflie, quad-5inch\n"
    "  --params FILE         parameter file (key = value; see quadsim params) applied\n"
    "                        over the preset: keys it leaves out keep the preset's values\n"
    "  --strict              inertia triangle violations are errors\n"
    "  --frame NAME          renumber the rotors by quadrant: paper, betaflight-quadx,\n"
    "                        px4-quadx, ardupilot-quadx (default: the preset's own\n"
    "                        numbering)\n"
    "  --scalar NAME         the model's numbers: this build's own (double or float, the\n"
    "                        default) or fixed: the paper model in integers (qs/model_paper_q.h;\n"
    "                        with --omega or --esc/--cmd; angles written wrapped to (-pi, pi])\n"
    "  --dt S                step in seconds (default 0.001)\n"
    "  --duration S          simulated time, a whole number of steps (default 1)\n"
    "  --ic NAME=V[,...]     initial state (SI units; everything else starts at 0):\n"
    "                        paper: x vx y vy z vz phi dphi theta dtheta psi dpsi omega1..4\n"
    "                        rigid: x y z vx vy vz phi theta psi p q r omega1..4 (Z-Y-X\n"
    "                        Euler angles, body rates)\n"
    "  --omega W1,W2,W3,W4   ideal motors held at these rotor speeds (rad/s)\n"
    "  --hold X,Y,Z          rigid: a position-hold controller flies the rotors to hover at\n"
    "                        (X, Y, Z) m, world (a stand-in for a flight controller: it\n"
    "                        reads the true state; README \"Effects\")\n"
    "  --esc PROTOCOL        drive the motors through the ESC HAL: pwm oneshot125\n"
    "                        oneshot42 multishot dshot150 dshot300 dshot600 dshot1200\n"
    "  --cmd V1,V2,V3,V4     ESC inputs held over the run: pulse widths in us, or DShot\n"
    "                        values 0..2047\n"
    "  --esc-arming          ESCs must see a zero command for 0.5 s before they run\n"
    "                        (default: armed at t = 0)\n"
    "  --script FILE         time-stamped motor commands (lines 'TIME KIND V1 V2 V3 V4',\n"
    "                        KIND omega or an ESC protocol; 'TIME end' sets the length)\n"
    "  --scenario NAME       built-in script for the rigid model: takeoff-hover-land,\n"
    "                        roll-step; '--scenario list' describes them\n"
    "  --faults FILE         faults to inject: lines 'TIME fault TARGET ACTION [VALUE]'\n"
    "                        (motorN stop|stick V|thrust G|nan, escN signal-loss,\n"
    "                        gyro_A|accel_A stuck [V]|saturate L, any clear); a script may\n"
    "                        hold such lines too. Adds a last CSV column 'faults'\n"
    "  --no-ground           rigid: no ground contact (free flight)\n"
    "  --seed N              rigid: seed of the sensor noise and the turbulence (default 0)\n"
    "  --every N             write the t = 0 row, then every N-th step (default 1);\n"
    "                        the final step is always written\n"
    "  --out FILE            output file (default standard output); written only on success\n"
    "\n"
    "Exactly one of --omega, --hold, --esc/--cmd, --script and --scenario. Default --duration: 1 s,\n"
    "or the script's end (its last command + 1 s without an 'end' line). Exit status: 0 ok,\n"
    "1 I/O failure while writing, 2 bad input (including an unreadable --params file or an\n"
    "--out path that cannot be created), 3 the state diverged (the CSV ends at the last good\n"
    "step; one stderr line names the step and the state).\n";

#define CMD "run"

typedef struct run_args {
    const char *model, *preset, *params, *frame, *dt, *duration, *ic, *omega, *esc, *cmd,
        *every, *out, *script, *scenario, *seed, *faults, *hold, *scalar;
    bool strict, arming, no_ground;
} run_args;

static int parse_args(int argc, char **argv, run_args *a, bool *help_out)
{
    memset(a, 0, sizeof *a);
    const cli_option opts[] = {
        { "--model", &a->model, NULL },   { "--preset", &a->preset, NULL },
        { "--params", &a->params, NULL }, { "--frame", &a->frame, NULL },
        { "--dt", &a->dt, NULL },         { "--duration", &a->duration, NULL },
        { "--ic", &a->ic, NULL },         { "--omega", &a->omega, NULL },
        { "--esc", &a->esc, NULL },       { "--cmd", &a->cmd, NULL },
        { "--every", &a->every, NULL },   { "--out", &a->out, NULL },
        { "--strict", NULL, &a->strict }, { "--esc-arming", NULL, &a->arming },
        { "--script", &a->script, NULL }, { "--scenario", &a->scenario, NULL },
        { "--seed", &a->seed, NULL },     { "--no-ground", NULL, &a->no_ground },
        { "--faults", &a->faults, NULL }, { "--hold", &a->hold, NULL },
        { "--scalar", &a->scalar, NULL },
    };
    return cli_parse_options(CMD, argc, argv, opts, sizeof opts / sizeof opts[0], help, help_out);
}

/*
 * --scalar fixed: the fixed-point paper model steps beside the vehicle, with the commands
 * the vehicle's step was given (through the ESCs when they drive it), and its state is
 * what the vehicle holds and the CSV shows after each step: the vehicle's own step from
 * that state is the HAL's clock and nothing more.
 */
static qs_paper_q fixed_q;
static bool fixed_on;
static const qs_scalar *fixed_cmd; /* the commands of the step just taken */
static posix_sim *fixed_sim;

static void fixed_mirror(qs_vehicle *v)
{
    double x[QS_PAPER_NX];
    qs_paper_q_get_state(&fixed_q, x);
    for (int i = 0; i < QS_PAPER_NX; i++)
        v->x[i] = (qs_scalar)x[i];
}

static void fixed_step(qs_vehicle *v)
{
    int32_t cq[QS_ROTOR_COUNT];
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        cq[i] = qs_paper_q_omega((double)fixed_cmd[i], &fixed_q.status);
    qs_paper_q_step(&fixed_q, cq);
    fixed_mirror(v);
}

/* The ESC path's publish: the fixed step first, then the row. */
static int fixed_publish(void *context, const qs_vehicle *v)
{
    (void)context;
    fixed_step((qs_vehicle *)(uintptr_t)v); /* the run's own vehicle, not a const one */
    return posix_sim_publish(fixed_sim, v);
}

/* Lines on stderr for anything an ESC had to clamp, reject or ignore: nothing silent. */
static void report_esc(const hal_loop *loop)
{
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const hal_esc_counters *c = &loop->esc[i].count;
        if (c->clamped)
            fprintf(stderr, "quadsim run: note: ESC %d clamped %" PRIu32 " inputs to its endpoints\n",
                    i + 1, c->clamped);
        if (c->invalid)
            fprintf(stderr, "quadsim run: note: ESC %d rejected %" PRIu32 " invalid inputs\n", i + 1,
                    c->invalid);
        if (c->dshot_commands)
            fprintf(stderr,
                    "quadsim run: note: ESC %d got %" PRIu32 " DShot special commands (motor stopped)\n",
                    i + 1, c->dshot_commands);
        if (c->disarmed_drops)
            fprintf(stderr,
                    "quadsim run: note: ESC %d ignored %" PRIu32 " non-zero commands while not armed\n",
                    i + 1, c->disarmed_drops);
        if (c->signal_losses)
            fprintf(stderr, "quadsim run: note: ESC %d lost its signal %" PRIu32 " times\n", i + 1,
                    c->signal_losses);
    }
}

/* Notes for commands the vehicle had to mend, and a body rate beyond the envelope. */
static void report_vehicle(const qs_vehicle *v, const qs_params *p, double dt)
{
    if (v->cmd_invalid)
        fprintf(stderr, "quadsim run: note: %" PRIu32 " rotor commands were NaN or negative (taken "
                        "as 0)\n",
                v->cmd_invalid);
    if (v->cmd_clamped)
        fprintf(stderr, "quadsim run: note: %" PRIu32 " rotor commands were above omega_max_rad_s "
                        "(clamped to it)\n",
                v->cmd_clamped);
    if (v->rate_watch.exceeded)
        fprintf(stderr, "quadsim run: warning: the body rate reached %.3g rad/s at step %" PRIu64
                        " (t = %.9g s), beyond rate_max_rad_s %g that the step-size check "
                        "holds: the run may lose accuracy there\n",
                (double)v->rate_watch.rate_rad_s, v->rate_watch.step,
                (double)v->rate_watch.step * dt, (double)p->rate_max_rad_s);
}

/* One note per fault event the run reached, in order. */
static void report_faults(const hal_fault_plan *plan, uint32_t applied)
{
    for (size_t j = 0; j < plan->count && j < applied; j++) {
        const hal_fault_event *e = &plan->ev[j];
        const bool axis = e->target == HAL_FAULT_GYRO || e->target == HAL_FAULT_ACCEL;
        char target[16], value[64] = "";
        if (axis)
            snprintf(target, sizeof target, "%s_%c", hal_fault_target_names[e->target],
                     "xyz"[e->index % 3]);
        else
            snprintf(target, sizeof target, "%s%u", hal_fault_target_names[e->target], e->index + 1u);
        if (e->has_value)
            snprintf(value, sizeof value, " %.9g", (double)e->value);
        fprintf(stderr, "quadsim run: note: fault at t = %.9g s: %s %s%s\n", e->t_s, target,
                hal_fault_action_names[e->action], value);
    }
}

/* The guard's one line; returns the exit status. */
static int report_divergence(const qs_vehicle *v, double dt)
{
    const qs_guard *g = &v->guard;
    fprintf(stderr,
            "quadsim run: the state diverged at step %" PRIu64 " (t = %.9g s): %s = %.17g %s; "
            "the output ends at the last good step (t = %.9g s)\n",
            g->step, (double)g->step * dt, qs_model_state_name(v->model, g->state),
            (double)g->value, g->nonfinite ? "(not finite)" : "(beyond the guard's bound 1e9)",
            (double)v->steps * dt);
    return CLI_EXIT_DIVERGED;
}

static int list_scenarios(void)
{
    for (int i = 0; i < HAL_SCENARIO_COUNT; i++)
        printf("%-20s %s\n", hal_scenario_names[i], hal_scenario_descriptions[i]);
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}

/* Steps of the run: --duration, else the script's end, else its last command + 1 s. */
static int run_steps(const run_args *a, const hal_script *script, double dt, uint64_t *nsteps)
{
    double duration = 1.0;
    if (a->duration != NULL) {
        if (cli_parse_double(a->duration, &duration) != 0)
            return cli_fail(CMD, "--duration: '%s' is not a finite number", a->duration);
        return cli_whole_steps(CMD, duration, dt, nsteps);
    }
    if (script == NULL)
        return cli_whole_steps(CMD, duration, dt, nsteps);
    char what[POSIX_MSG_MAX];
    if (script->end_s >= 0) {
        if (a->script != NULL)
            snprintf(what, sizeof what, "%s: the 'end' time", a->script);
        else
            snprintf(what, sizeof what, "the scenario's length");
        return cli_steps(CMD, what, script->end_s, dt, false, nsteps);
    }
    snprintf(what, sizeof what, "%s: the last command's time + 1 s", a->script);
    return cli_steps(CMD, what, script->cmd[script->count - 1].t_s + 1.0, dt, true, nsteps);
}

int cmd_run(int argc, char **argv)
{
    run_args a;
    bool want_help;
    int rc = parse_args(argc, argv, &a, &want_help);
    if (rc != 0 || want_help)
        return rc;
    if (a.scenario != NULL && strcmp(a.scenario, "list") == 0) {
        run_args only;
        memset(&only, 0, sizeof only);
        only.scenario = a.scenario;
        if (memcmp(&a, &only, sizeof a) != 0)
            return cli_fail(CMD, "--scenario list prints the scenarios on standard output and "
                                 "takes no other option");
        return list_scenarios();
    }

    qs_model_id model = a.scenario != NULL || a.hold != NULL ? QS_MODEL_RIGID : QS_MODEL_PAPER;
    if (a.model != NULL && (rc = cli_model(CMD, a.model, &model)) != 0)
        return rc;
    const bool rigid = model == QS_MODEL_RIGID;
    if (a.scalar != NULL && strcmp(a.scalar, "fixed") == 0) {
        if (rigid)
            return cli_fail(CMD, "--scalar fixed: the paper model only so far (the rigid model "
                                 "has no fixed-point step yet)");
        if (a.script != NULL || a.faults != NULL)
            return cli_fail(CMD, "--scalar fixed takes --omega or --esc with --cmd (not %s)",
                            a.script != NULL ? "--script" : "--faults");
        fixed_on = true;
    } else if (a.scalar != NULL && strcmp(a.scalar, QS_SCALAR_NAME) != 0) {
        if (strcmp(a.scalar, "double") == 0 || strcmp(a.scalar, "float") == 0)
            return cli_fail(CMD, "--scalar %s: this build's scalar is " QS_SCALAR_NAME
                                 " (configure with -DQS_SCALAR=%s for %s)",
                            a.scalar, a.scalar, a.scalar);
        return cli_fail(CMD, "unknown scalar '%s' (known: " QS_SCALAR_NAME ", fixed)", a.scalar);
    }
    if (a.scenario != NULL && !rigid)
        return cli_fail(CMD, "--scenario needs --model rigid (the scenarios start on the ground)");
    if (a.no_ground && !rigid)
        return cli_fail(CMD, "--no-ground needs --model rigid (the paper model has no ground)");
    if (a.seed != NULL && !rigid)
        return cli_fail(CMD, "--seed needs --model rigid (the paper model has no sensors and no "
                             "turbulence)");
    uint64_t seed = 0;
    if (a.seed != NULL && cli_parse_u64(a.seed, 0, UINT64_MAX, &seed) != 0)
        return cli_fail(CMD, "--seed: '%s' is not a whole number 0..2^64-1", a.seed);
    qs_params p;
    rc = cli_load_params(CMD, a.preset, a.params, a.strict, cli_default_preset(model), &p);
    if (rc != 0)
        return rc;
    qs_frame frame;
    if ((rc = cli_frame(CMD, a.frame, &p, &frame)) != 0)
        return rc;

    const int drives = (a.omega != NULL) + (a.esc != NULL || a.cmd != NULL) + (a.script != NULL) +
                       (a.scenario != NULL) + (a.hold != NULL);
    if (drives != 1)
        return cli_fail(CMD, drives == 0 ? "give --omega, --hold, --esc with --cmd, --script or "
                                           "--scenario"
                                         : "--omega, --hold, --esc/--cmd, --script and --scenario "
                                           "exclude each other");
    double hold_xyz[3] = { 0, 0, 0 };
    if (a.hold != NULL) {
        if (!rigid)
            return cli_fail(CMD, "--hold needs --model rigid (the controller flies a rigid body)");
        char bad[128];
        const int n = cli_parse_list(a.hold, hold_xyz, 3, bad, sizeof bad);
        if (n < 0)
            return cli_fail(CMD, "--hold: '%s' is not a finite number", bad);
        if (n != 3)
            return cli_fail(CMD, "--hold: expected 3 comma-separated values X,Y,Z (m), got %d", n);
        for (int i = 0; i < 3; i++)
            if (!(fabs(hold_xyz[i]) <= QS_IC_POSITION_MAX_M))
                return cli_fail(CMD, "--hold: %.17g m is outside the envelope |position| <= %g m",
                                hold_xyz[i], QS_IC_POSITION_MAX_M);
    }
    if ((a.esc != NULL) != (a.cmd != NULL))
        return cli_fail(CMD, a.esc != NULL ? "--esc needs --cmd" : "--cmd needs --esc");

    static hal_script script; /* large; static keeps it off the stack */
    const hal_script *scr = NULL;
    char msg[POSIX_MSG_MAX];
    if (a.script != NULL) {
        if (posix_script_load(a.script, (double)p.omega_max_rad_s, &script, msg) != 0)
            return cli_fail(CMD, "%s", msg);
        scr = &script;
    } else if (a.scenario != NULL) {
        hal_scenario_id sid;
        if (hal_scenario_by_name(a.scenario, &sid) != QS_OK)
            return cli_fail(CMD, "unknown scenario '%s' (known: takeoff-hover-land, roll-step; "
                                 "--scenario list describes them)",
                            a.scenario);
        /* The hover trim the scenario's commands derive from (a vehicle that takes no step). */
        static qs_vehicle tv;
        const qs_vehicle_opts analysis = { .no_ground = true, .no_step_check = true };
        qs_trim trim;
        if (qs_vehicle_init_opts(&tv, model, &p, &frame, QS_K(0.001), &analysis) != QS_OK ||
            qs_trim_hover(&tv, &p, &trim) != QS_OK ||
            hal_scenario_build(sid, &p, &frame, trim.omega_rad_s, &script) != QS_OK)
            return cli_fail(CMD, "--scenario %s: the vehicle cannot fly it (no hover trim within "
                                 "omega_max_rad_s, or a thrust-to-weight below the climb's 1.15: "
                                 "%.3g)",
                            a.scenario, (double)qs_params_thrust_to_weight(&p));
        scr = &script;
    }
    const bool use_esc = a.esc != NULL || (scr != NULL && scr->esc);
    if (a.arming && !use_esc)
        return cli_fail(CMD, "--esc-arming needs --esc or an ESC script");
    static hal_fault_plan plan; /* the script's faults and --faults, merged in time order */
    if (scr != NULL)
        plan = scr->faults;
    if (a.faults != NULL) {
        static hal_fault_plan more;
        if (posix_fault_load(a.faults, (double)p.omega_max_rad_s, &more, msg) != 0)
            return cli_fail(CMD, "%s", msg);
        if (hal_fault_plan_merge(&plan, &more) != QS_OK)
            return cli_fail(CMD, "--faults: more than %d faults with the script's", HAL_FAULT_MAX);
    }
    const bool faulty = plan.count > 0;
    for (size_t j = 0; j < plan.count; j++) {
        const hal_fault_event *e = &plan.ev[j];
        if (e->target == HAL_FAULT_ESC && !use_esc)
            return cli_fail(CMD, "fault at %.9g s: esc%u faults need an ESC drive (--esc, an ESC "
                                 "script or a scenario)",
                            e->t_s, e->index + 1u);
        if ((e->target == HAL_FAULT_GYRO || e->target == HAL_FAULT_ACCEL) && !rigid)
            return cli_fail(CMD, "fault at %.9g s: IMU faults need --model rigid (the paper model "
                                 "has no sensors)",
                            e->t_s);
    }

    double dt = 0.001;
    if (a.dt != NULL && cli_parse_double(a.dt, &dt) != 0)
        return cli_fail(CMD, "--dt: '%s' is not a finite number", a.dt);
    uint64_t nsteps;
    if ((rc = run_steps(&a, scr, dt, &nsteps)) != 0)
        return rc;
    uint64_t every = 1;
    if (a.every != NULL && cli_parse_u64(a.every, 1, UINT64_MAX, &every) != 0)
        return cli_fail(CMD, "--every: '%s' is not a whole number >= 1", a.every);

    static qs_vehicle v; /* large; static keeps it off the stack */
    if ((rc = cli_vehicle_init(CMD, &v, model, &p, &frame, dt, a.no_ground, seed)) != 0)
        return rc;

    qs_err err;

    qs_scalar ic[QS_IC_COUNT] = { 0 };
    bool set[QS_IC_COUNT] = { false };
    if (a.ic != NULL && (rc = cli_apply_ic(CMD, a.ic, model, ic, set)) != 0)
        return rc;

    qs_scalar omega_cmd[QS_ROTOR_COUNT] = { 0 };
    static posix_sim sim;
    static hal_loop loop;
    hal_esc_protocol proto = HAL_ESC_PWM;
    hal_input inputs[QS_ROTOR_COUNT];
    memset(inputs, 0, sizeof inputs);
    double vals[4];
    if (a.omega != NULL) {
        if ((rc = cli_omega_values(CMD, a.omega, &p, omega_cmd)) != 0)
            return rc;
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            if (set[QS_IC_ROTOR1 + i])
                return cli_fail(CMD, "--ic omega%d conflicts with --omega (ideal motors)", i + 1);
            ic[QS_IC_ROTOR1 + i] = omega_cmd[i];
        }
    } else if (a.esc != NULL) {
        if (hal_esc_protocol_by_name(a.esc, &proto) != QS_OK)
            return cli_fail(CMD, "unknown ESC protocol '%s' (known: pwm oneshot125 oneshot42 "
                                 "multishot dshot150 dshot300 dshot600 dshot1200)",
                            a.esc);
        if ((rc = cli_four_values(CMD, "--cmd", a.cmd, vals)) != 0)
            return rc;
        const bool pulse = hal_esc_protocol_is_pulse(proto);
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            hal_input *in = &inputs[i];
            if (pulse) {
                in->kind = HAL_INPUT_PULSE_US;
                in->pulse_us = (qs_scalar)vals[i];
            } else {
                if (vals[i] < 0 || vals[i] > 2047 || vals[i] != floor(vals[i]))
                    return cli_fail(CMD, "--cmd: %.17g is not a DShot value (whole number 0..2047)",
                                    vals[i]);
                in->kind = HAL_INPUT_DSHOT_VALUE;
                in->dshot = (uint16_t)vals[i];
            }
        }
    } else if (a.hold != NULL) {
        /* The rotors start at the hover trim (unless --ic sets them): the controller holds
           a hover, it does not take off. */
        qs_trim trim;
        if (qs_trim_hover(&v, &p, &trim) != QS_OK)
            return cli_fail(CMD, "--hold: the vehicle has no hover trim within omega_max_rad_s");
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            if (!set[QS_IC_ROTOR1 + i])
                ic[QS_IC_ROTOR1 + i] = trim.omega_rad_s[i];
    } else {
        script.protocol = scr->esc ? scr->protocol : HAL_ESC_PWM;
        proto = script.protocol;
        hal_script_bind(&script, dt);
    }
    hal_fault_plan_bind(&plan, dt);
    if ((rc = cli_check_ic(CMD, model, &p, ic)) != 0)
        return rc;
    qs_vehicle_set_ic(&v, ic);
    if (fixed_on) {
        if (qs_paper_q_init(&fixed_q, &p, &frame, dt) != QS_OK)
            return cli_fail(CMD, "--scalar fixed: --dt %.17g is beyond the fixed-point step's "
                                 "10 ms, or a constant of this vehicle does not fit its format "
                                 "(model_paper_q.h)", (double)dt);
        double x[QS_PAPER_NX];
        for (int i = 0; i < QS_PAPER_NX; i++)
            x[i] = (double)v.x[i];
        qs_paper_q_set_state(&fixed_q, x);
        if (fixed_q.status.saturated)
            return cli_fail(CMD, "--scalar fixed: --ic is outside the fixed-point formats "
                                 "(|position| < 1024 m, |speed| < 256 m/s, |rate| < 64 rad/s, "
                                 "rotor speeds < 4096 rad/s)");
        fixed_mirror(&v);
    }
    static hold_ctl ctl;
    if (a.hold != NULL && hold_init(&ctl, &v, &p, hold_xyz) != QS_OK)
        return cli_fail(CMD, "--hold: the rotor table's mix has no inverse");
    /* Without a z of its own, a rigid vehicle starts resting on the ground. */
    if (model == QS_MODEL_RIGID && !set[QS_IC_RIGID_Z])
        (void)qs_vehicle_rest_on_ground(&v);
    qs_scalar depth, limit;
    if (qs_vehicle_check_ground_start(&v, &depth, &limit) != QS_OK)
        return cli_fail(CMD, "--ic: the landing gear starts %.3g m deep in the ground; with the "
                             "ground on it may start at most %.3g m deep (M g / k, the whole weight "
                             "on one point): start higher, or --no-ground",
                        (double)depth, (double)limit);
    static qs_sensors sensors; /* with its GPS ring, large: static keeps it off the stack */
    qs_sensors_init(&sensors, &p, seed);
    if (rigid && qs_sensors_setup(&sensors, &p, seed, (qs_scalar)dt) != QS_OK) {
        /* The sensors sample at the physics steps; the GPS holds at most 31 fixes in flight. */
        const double rate = 1.0 / dt;
        const double tol = QS_SENSORS_RATE_TOL; /* as qs_sensors_setup's */
        const char *key = (double)p.imu_rate_hz * dt > 1.0 + tol ? "imu_rate_hz"
                          : (double)p.gps_rate_hz * dt > 1.0 + tol ? "gps_rate_hz" : NULL;
        if (key != NULL)
            return cli_fail(CMD, "%s %g is above the physics rate 1/dt = %g Hz (the sensors "
                                 "sample at the model's steps)",
                            key, key[0] == 'i' ? (double)p.imu_rate_hz : (double)p.gps_rate_hz,
                            rate);
        return cli_fail(CMD, "gps_latency_s %g keeps more than %d GPS fixes in flight at %g Hz "
                             "(gps_rate_hz 0 is every step): lower the latency or the rate",
                        (double)p.gps_latency_s, QS_GPS_FIXES - 1,
                        p.gps_rate_hz > 0 ? (double)p.gps_rate_hz : rate);
    }

    /* Every input is valid: only now touch the output. */
    posix_out out;
    if (posix_out_open(&out, a.out, msg) != 0)
        return cli_fail(CMD, "%s", msg);
    posix_sim_init(&sim, &v, dt, nsteps, every, out.f);
    sim.sensors = rigid ? &sensors : NULL;
    static hal_faults faults;
    hal_faults_init(&faults, &plan, &frame, sim.sensors);
    sim.faults = faulty ? &faults : NULL;
    if (use_esc) {
        if (scr != NULL) {
            sim.script = scr;
        } else {
            memcpy(sim.input, inputs, sizeof inputs);
            sim.has_input = true;
        }
        hal_esc_config cfg;
        hal_esc_config_default(&cfg, proto);
        cfg.require_arming = a.arming;
        if (fixed_on) {
            fixed_sim = &sim;
            fixed_cmd = loop.omega_cmd_rad_s;
            sim.platform.publish = fixed_publish;
        }
        err = hal_loop_init(&loop, &sim.platform, &v, &p, &cfg);
        if (err == QS_OK && faulty)
            err = hal_loop_set_faults(&loop, &faults);
        if (err != QS_OK) {
            posix_out_abort(&out);
            return cli_fail(CMD, "cannot set up the ESCs: %s", qs_strerror(err));
        }
    } else if (faulty) {
        (void)hal_faults_update(&faults, &v);
    }

    /* Validation warnings (paper-table1's impossible inertia) are said, not only by params. */
    cli_param_warnings(CMD, &p, a.strict, model);

    posix_csv_header(out.f, model, faulty);
    (void)posix_sim_publish(&sim, &v);
    size_t cursor = 0;
    bool diverged = false;
    qs_scalar last_good[QS_STATE_MAX];
    for (uint64_t k = 0; k < nsteps && !diverged; k++) {
        memcpy(last_good, v.x, sizeof last_good);
        if (use_esc) {
            diverged = hal_loop_tick(&loop) == QS_ERR_DIVERGED;
        } else {
            if (scr != NULL) {
                const hal_script_cmd *c = hal_script_at(scr, &cursor, v.steps);
                for (int i = 0; i < QS_ROTOR_COUNT; i++)
                    omega_cmd[i] = c != NULL ? c->v[i] : QS_K(0.0);
            } else if (a.hold != NULL) {
                hold_commands(&ctl, &v, omega_cmd);
            }
            qs_scalar cmd[QS_ROTOR_COUNT];
            memcpy(cmd, omega_cmd, sizeof cmd);
            if (faulty)
                hal_faults_commands(&faults, cmd, true);
            diverged = qs_vehicle_step(&v, cmd) != QS_OK;
            if (!diverged && fixed_on) {
                fixed_cmd = cmd;
                fixed_step(&v);
            }
            if (!diverged && faulty)
                (void)hal_faults_update(&faults, &v);
            if (!diverged)
                (void)posix_sim_publish(&sim, &v);
        }
        (void)qs_vehicle_watch_rate(&v);
        if (ferror(out.f))
            break;
    }
    /* Diverged: the CSV ends with the last good state (the vehicle holds the failed one). */
    if (diverged) {
        qs_scalar failed[QS_STATE_MAX];
        memcpy(failed, v.x, sizeof failed);
        memcpy(v.x, last_good, sizeof last_good);
        posix_sim_final_row(&sim, &v);
        memcpy(v.x, failed, sizeof failed);
    }
    if (posix_out_commit(&out, msg) != 0)
        return cli_fail_runtime(CMD, "%s", msg);
    if (use_esc)
        report_esc(&loop);
    report_faults(&plan, faults.applied);
    report_vehicle(&v, &p, dt);
    if (fixed_on && fixed_q.status.saturated)
        fprintf(stderr, "quadsim run: note: fixed point saturated at step %" PRIu64 " (t = %.17g "
                        "s): a state or a derivative left its format's range and went on from "
                        "its end (model_paper_q.h)\n",
                fixed_q.saturated_step, (double)fixed_q.saturated_step * dt);
    if (diverged)
        return report_divergence(&v, dt);
    return CLI_EXIT_OK;
}
