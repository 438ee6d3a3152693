#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "posix/param_file.h"
#include "posix/text_file.h"

static int vfail(int code, const char *cmd, const char *fmt, va_list ap)
{
    char msg[1024], safe[4096];
    vsnprintf(msg, sizeof msg, fmt, ap);
    /* Messages echo what the user gave (file contents, arguments): one printable line. */
    fprintf(stderr, "quadsim%s%s: %s\n", cmd ? " " : "", cmd ? cmd : "",
            posix_printable(msg, safe, sizeof safe));
    return code;
}

int cli_fail(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(CLI_EXIT_USAGE, cmd, fmt, ap);
    va_end(ap);
    return rc;
}

int cli_fail_runtime(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(CLI_EXIT_RUNTIME, cmd, fmt, ap);
    va_end(ap);
    return rc;
}

bool cli_opt_value(int argc, char **argv, int *i, const char *opt, const char **value,
                   bool *missing)
{
    const char *a = argv[*i];
    size_t n = strlen(opt);
    if (strncmp(a, opt, n) != 0)
        return false;
    *missing = false;
    if (a[n] == '=') {
        *value = a + n + 1;
        *i += 1;
        return true;
    }
    if (a[n] != '\0')
        return false;
    if (*i + 1 >= argc) {
        *value = NULL;
        *missing = true;
        *i += 1;
        return true;
    }
    *value = argv[*i + 1];
    *i += 2;
    return true;
}

int cli_parse_options(const char *cmd, int argc, char **argv, const cli_option *opts, size_t n,
                      const char *help_text, bool *done)
{
    *done = false;
    int i = 1;
    while (i < argc) {
        const char *arg = argv[i];
        if (cli_is_help(arg)) {
            fputs(help_text, stdout);
            *done = true;
            /* help that never reached its reader is a failed write, as any other output */
            fflush(stdout);
            return ferror(stdout) ? cli_fail_runtime(cmd, "write error on standard output") : 0;
        }
        bool matched = false;
        for (size_t k = 0; k < n && !matched; k++) {
            if (opts[k].flag != NULL) {
                if (strcmp(arg, opts[k].name) == 0) {
                    *opts[k].flag = true;
                    matched = true;
                    i++;
                }
                continue;
            }
            const char *value;
            bool missing;
            if (cli_opt_value(argc, argv, &i, opts[k].name, &value, &missing)) {
                if (missing)
                    return cli_fail(cmd, "%s needs a value", opts[k].name);
                if (*opts[k].value != NULL)
                    return cli_fail(cmd, "%s given twice", opts[k].name);
                *opts[k].value = value;
                matched = true;
            }
        }
        if (!matched) {
            if (arg[0] == '-')
                return cli_fail(cmd, "unknown option '%s' (see quadsim %s --help)", arg, cmd);
            return cli_fail(cmd, "unexpected argument '%s' (see quadsim %s --help)", arg, cmd);
        }
    }
    return 0;
}

int cli_parse_double(const char *s, double *out)
{
    return posix_parse_double(s, out);
}

int cli_parse_u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    if (s == NULL || *s < '0' || *s > '9')
        return -1;
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v < lo || v > hi)
        return -1;
    *out = (uint64_t)v;
    return 0;
}

int cli_parse_list(const char *s, double *out, int n, char *bad, size_t bad_size)
{
    int count = 0;
    const char *p = s;
    for (;;) {
        const char *comma = strchr(p, ',');
        const size_t len = comma ? (size_t)(comma - p) : strlen(p);
        double v;
        /* The item in place, whatever its length: a copy into a fixed buffer would cut it. */
        if (posix_parse_double_n(p, len, &v) != 0) {
            snprintf(bad, bad_size, "%.*s", (int)(len < 64 ? len : 64), p);
            if (len > 64 && bad_size > 4)
                snprintf(bad + strlen(bad), bad_size - strlen(bad), "...");
            return -1;
        }
        if (count < n)
            out[count] = v;
        count++;
        if (comma == NULL)
            break;
        p = comma + 1;
    }
    return count;
}

const char *cli_default_preset(qs_model_id model)
{
    return model == QS_MODEL_RIGID ? "x500" : "paper-table1";
}

int cli_load_params(const char *cmd, const char *preset, const char *file, bool strict,
                    const char *default_preset, qs_params *out)
{
    const char *name = preset != NULL ? preset : default_preset;
    if (qs_params_preset(name, out) != QS_OK) {
        char list[256] = "";
        for (int k = 0; qs_param_preset_names[k] != NULL; k++) {
            strncat(list, k ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, qs_param_preset_names[k], sizeof list - strlen(list) - 1);
        }
        return cli_fail(cmd, "unknown preset '%s' (known: %s)", name, list);
    }
    if (file != NULL) {
        char msg[POSIX_MSG_MAX];
        if (posix_param_load(file, strict, out, msg) != 0)
            return cli_fail(cmd, "%s", msg);
        return 0;
    }
    qs_params_report rep;
    if (qs_params_validate(out, strict, &rep) != QS_OK) {
        for (size_t k = 0; k < rep.count; k++) {
            char text[POSIX_MSG_MAX];
            if (!rep.items[k].warning)
                return cli_fail(cmd, "preset %s: %s", name,
                                posix_param_problem_text(&rep.items[k], text, sizeof text));
        }
    }
    return 0;
}

/* x rounded down to 3 significant digits: a --dt that passes when x is the exclusive bound. */
static double round_down3(double x)
{
    if (!(x > 0) || !isfinite(x))
        return x;
    const double mag = pow(10.0, floor(log10(x)) - 2.0);
    double r = floor(x / mag) * mag;
    if (!(r < x))
        r -= mag;
    return r;
}

int cli_step_error(const char *cmd, const qs_params *p, const qs_frame *f, qs_model_id model,
                   bool ground, double dt_s)
{
    qs_step_report rep;
    (void)qs_step_check(p, f, model == QS_MODEL_RIGID, ground, (qs_scalar)dt_s, &rep);
    if (rep.failed == QS_STIFF_NONE)
        return cli_fail(cmd, "--dt %.17g: %s", dt_s, qs_strerror(QS_ERR_STEP_UNSTABLE));
    const qs_stiff_term t = rep.failed;
    char what[256];
    switch (t) {
    case QS_STIFF_MOTOR_LAG:
        snprintf(what, sizeof what, " (tau_up %g s, tau_down %g s)", (double)p->motor_tau_up_s,
                 (double)p->motor_tau_down_s);
        break;
    case QS_STIFF_GROUND: {
        qs_scalar k, c, depth;
        qs_rigid_ground_constants(p, &k, &c, &depth);
        snprintf(what, sizeof what,
                 " (ground stiffness %g N/m, damping %g N s/m per gear point; 0 derives them "
                 "from the mass; or --no-ground)", (double)k, (double)c);
        break;
    }
    case QS_STIFF_DRAG:
        snprintf(what, sizeof what,
                 " (drag_lin_*, drag_quad_* at 100 m/s through the air and rotor_drag_n_s2_m at "
                 "omega_max, over mass_kg %g)", (double)p->mass_kg);
        break;
    case QS_STIFF_DAMPING:
        snprintf(what, sizeof what,
                 " (damp_rot_*_n_m_s and the rotor drag's moment over the inertia)");
        break;
    case QS_STIFF_EULER:
        snprintf(what, sizeof what, " at rate_max_rad_s %g (or a smaller rate_max_rad_s)",
                 (double)p->rate_max_rad_s);
        break;
    case QS_STIFF_GYRO:
        snprintf(what, sizeof what, " (rotor_inertia_kg_m2 %g at omega_max_rad_s %g)",
                 (double)p->rotor_inertia_kg_m2, (double)p->omega_max_rad_s);
        break;
    default:
        snprintf(what, sizeof what, " at rate_max_rad_s %g and omega_max_rad_s %g",
                 (double)p->rate_max_rad_s, (double)p->omega_max_rad_s);
        break;
    }
    return cli_fail(cmd,
                    "--dt %.17g is too large for the %s%s: its fastest mode is %.3g 1/s and RK4 "
                    "needs dt * rate < %g; the largest --dt every term takes is %.3g s",
                    dt_s, qs_stiff_term_names[t], what, (double)rep.rate_1_s[t],
                    (double)rep.limit[t], round_down3((double)rep.dt_max_s));
}

int cli_vehicle_init(const char *cmd, qs_vehicle *v, qs_model_id model, const qs_params *p,
                     const qs_frame *f, double dt_s, bool no_ground, uint64_t seed)
{
    const qs_vehicle_opts o = { .no_ground = no_ground, .seed = seed };
    const qs_err err = qs_vehicle_init_opts(v, model, p, f, (qs_scalar)dt_s, &o);
    if (err == QS_ERR_STEP_UNSTABLE)
        return cli_step_error(cmd, p, f, model, !no_ground, dt_s);
    if (err != QS_OK)
        return cli_fail(cmd, "cannot set up the model: %s", qs_strerror(err));
    return 0;
}

int cli_check_ic(const char *cmd, qs_model_id model, const qs_params *p,
                 const qs_scalar ic[QS_IC_COUNT])
{
    size_t bad = 0;
    const qs_err err = qs_vehicle_check_ic(model, p, ic, &bad);
    if (err == QS_OK)
        return 0;
    const char *name = qs_model_ic_name(model, bad);
    const double v = (double)ic[bad];
    if (err == QS_ERR_NONFINITE)
        return cli_fail(cmd, "--ic: %s is not finite", name);
    switch (qs_model_ic_kind(model, bad)) {
    case QS_IC_POSITION:
        return cli_fail(cmd, "--ic: %s = %.17g m is outside the envelope |position| <= %g m", name,
                        v, QS_IC_POSITION_MAX_M);
    case QS_IC_SPEED:
        return cli_fail(cmd, "--ic: %s = %.17g m/s is outside the envelope |speed| <= %g m/s", name,
                        v, QS_IC_SPEED_MAX_M_S);
    case QS_IC_ANGLE:
        return cli_fail(cmd, "--ic: %s = %.17g rad is outside |angle| <= %g rad (the range of the "
                             "models' sin/cos)",
                        name, v, QS_IC_ANGLE_MAX_RAD);
    case QS_IC_RATE:
        return cli_fail(cmd, "--ic: the body rate (%s = %.17g rad/s) is beyond rate_max_rad_s %g of "
                             "the parameter set (the envelope the step-size check holds)",
                        name, v, (double)p->rate_max_rad_s);
    default:
        return cli_fail(cmd, "--ic: %s = %.17g rad/s is outside [0, omega_max_rad_s %g]", name, v,
                        (double)p->omega_max_rad_s);
    }
}

void cli_param_warnings(const char *cmd, const qs_params *p, bool strict, qs_model_id model)
{
    qs_params_report rep;
    (void)qs_params_validate(p, strict, &rep);
    for (size_t k = 0; k < rep.count; k++) {
        char text[POSIX_MSG_MAX];
        if (!rep.items[k].warning)
            continue;
        fprintf(stderr, "quadsim %s: warning: %s\n", cmd,
                posix_param_problem_text(&rep.items[k], text, sizeof text));
        /* The paper's vehicle flown by the rigid model: say what it does to a flight. */
        if (rep.items[k].code == QS_ERR_INERTIA_TRIANGLE && model == QS_MODEL_RIGID)
            fprintf(stderr,
                    "quadsim %s: warning: izz_kg_m2 %g is %.3g times ixx_kg_m2 + iyy_kg_m2 (real "
                    "quadrotors: about 1.8 ixx), so yaw barely answers its torque and a fast yaw "
                    "rings the roll rate; paper-table1 is the paper model's and Figure 2's "
                    "vehicle: fly a vehicle preset with the rigid model (x500, the default; iris, "
                    "crazyflie, quad-5inch)\n",
                    cmd, (double)p->izz_kg_m2,
                    (double)(p->izz_kg_m2 / (p->ixx_kg_m2 + p->iyy_kg_m2)));
    }
}

bool cli_is_help(const char *arg)
{
    return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0;
}

int cli_steps(const char *cmd, const char *what, double duration_s, double dt_s, bool round_up,
              uint64_t *steps)
{
    if (!(dt_s > 0))
        return cli_fail(cmd, "--dt must be > 0 (got %.17g)", dt_s);
    if (dt_s > duration_s)
        return cli_fail(cmd, "--dt %.17g is longer than %s %.17g", dt_s, what, duration_s);
    /* A whole number of steps, to a relative 1e-9 (decimal inputs are not exact binary). */
    const double n_real = duration_s / dt_s;
    double n = nearbyint(n_real);
    if (fabs(n_real - n) > 1e-9 * n) {
        if (!round_up)
            return cli_fail(cmd, "%s %.17g is not a whole number of --dt %.17g steps (%.6f)", what,
                            duration_s, dt_s, n_real);
        n = ceil(n_real);
    }
    if (n > 9.0e15)
        return cli_fail(cmd, "%s / --dt is too many steps (%.3g)", what, n);
    *steps = (uint64_t)n;
    return 0;
}

int cli_whole_steps(const char *cmd, double duration_s, double dt_s, uint64_t *steps)
{
    return cli_steps(cmd, "--duration", duration_s, dt_s, false, steps);
}

int cli_apply_ic(const char *cmd, const char *spec, qs_model_id id, qs_scalar *x, bool set[QS_IC_COUNT])
{
    const size_t n = QS_IC_COUNT;
    const char *p = spec;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char item[160];
        if (len >= sizeof item)
            return cli_fail(cmd, "--ic: item too long");
        memcpy(item, p, len);
        item[len] = '\0';
        char *eq = strchr(item, '=');
        if (eq == NULL)
            return cli_fail(cmd, "--ic: '%s' is not NAME=VALUE", item);
        *eq = '\0';
        size_t k = 0;
        while (k < n && strcmp(qs_model_ic_name(id, k), item) != 0)
            k++;
        if (k == n) {
            char names[512] = "";
            for (size_t j = 0; j < n; j++) {
                strncat(names, j ? " " : "", sizeof names - strlen(names) - 1);
                strncat(names, qs_model_ic_name(id, j), sizeof names - strlen(names) - 1);
            }
            return cli_fail(cmd, "--ic: unknown state '%s' (model %s has: %s)", item,
                            qs_model_names[id], names);
        }
        if (set[k])
            return cli_fail(cmd, "--ic: state '%s' given twice", item);
        qs_scalar v;
        if (posix_parse_scalar(eq + 1, &v) != 0)
            return cli_fail(cmd, "--ic: '%s' is not a finite number (state '%s')", eq + 1, item);
        if (k >= QS_IC_ROTOR1 && v < 0)
            return cli_fail(cmd, "--ic: rotor speed %s must be >= 0", item);
        /* The models' sin/cos hold their accuracy up to 1e4 rad (qs/trig.h) */
        if ((strcmp(item, "phi") == 0 || strcmp(item, "theta") == 0 || strcmp(item, "psi") == 0) &&
            !(fabs((double)v) <= 1e4))
            return cli_fail(cmd, "--ic: %s = %s is outside |angle| <= 1e4 rad (the range of the "
                                 "models' sin/cos)",
                            item, eq + 1);
        x[k] = v;
        set[k] = true;
        if (comma == NULL)
            break;
        p = comma + 1;
    }
    return 0;
}

int cli_four_values(const char *cmd, const char *opt, const char *s, double v[4])
{
    char bad[128];
    int n = cli_parse_list(s, v, 4, bad, sizeof bad);
    if (n < 0)
        return cli_fail(cmd, "%s: '%s' is not a finite number", opt, bad);
    if (n != 4)
        return cli_fail(cmd, "%s: expected 4 comma-separated values, got %d", opt, n);
    return 0;
}

int cli_model(const char *cmd, const char *name, qs_model_id *out)
{
    if (qs_model_by_name(name, out) != QS_OK)
        return cli_fail(cmd, "unknown model '%s' (known: paper, rigid)", name);
    return 0;
}

int cli_frame(const char *cmd, const char *name, const qs_params *p, qs_frame *out)
{
    if (name == NULL)
        return qs_frame_from_params(p, out) == QS_OK ? 0 : cli_fail(cmd, "no rotor table");
    qs_frame_id id;
    if (qs_frame_by_name(name, &id) != QS_OK)
        return cli_fail(cmd, "unknown frame '%s' (known: paper, betaflight-quadx, px4-quadx, "
                             "ardupilot-quadx)",
                        name);
    if (qs_frame_preset(id, p, out) != QS_OK)
        return cli_fail(cmd, "--frame %s renumbers the rotors by quadrant, and the parameter set's "
                             "rotor table has not one rotor in each",
                        name);
    return 0;
}

int cli_omega_values(const char *cmd, const char *s, const qs_params *p,
                     qs_scalar omega_rad_s[QS_ROTOR_COUNT])
{
    double vals[4];
    int rc = cli_four_values(cmd, "--omega", s, vals);
    if (rc != 0)
        return rc;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        if (vals[i] < 0)
            return cli_fail(cmd, "--omega: rotor speeds must be >= 0 (got %.17g)", vals[i]);
        if (vals[i] > (double)p->omega_max_rad_s)
            return cli_fail(cmd, "--omega: %.17g rad/s is above omega_max_rad_s %.17g of the "
                                 "parameter set",
                            vals[i], (double)p->omega_max_rad_s);
    }
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        omega_rad_s[i] = (qs_scalar)vals[i];
    return 0;
}
