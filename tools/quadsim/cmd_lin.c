/*
 * quadsim lin: the linearisation x_dot ~ f0 + A dx + B du of a model about an operating
 * point (the seed paper's eq. 13-21), its eigenvalues with their Jordan structure, a
 * stability verdict and the controllability rank.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "posix/param_file.h"
#include "qs/linalg.h"
#include "qs/linearize.h"
#include "qs/quat.h"
#include "qs/trim.h"

static const char help[] =
    "usage: quadsim lin [OPTIONS]\n"
    "\n"
    "Linearise a model about an operating point, x_dot ~ f0 + A dx + B du, and print A, B,\n"
    "the eigenvalues with multiplicity and Jordan-chain length, a stability verdict and the\n"
    "controllability rank.\n"
    "\n"
    "  --model NAME          paper (default) or rigid\n"
    "  --preset NAME         vehicle: paper-table1 (the paper model's default), x500\n"
    "                        (the rigid model's default), iris, crazyflie, quad-5inch\n"
    "  --params FILE         parameter file applied over the preset (see quadsim params)\n"
    "  --strict              inertia triangle violations are errors\n"
    "  --frame NAME          renumber the rotors by quadrant: paper, betaflight-quadx,\n"
    "                        px4-quadx, ardupilot-quadx (default: the preset's own\n"
    "                        numbering)\n"
    "  --ic NAME=V[,...]     operating point (SI units; everything else 0), as quadsim run:\n"
    "                        paper: x vx y vy z vz phi dphi theta dtheta psi dpsi\n"
    "                        rigid: x y z vx vy vz phi theta psi p q r (Z-Y-X Euler\n"
    "                        angles, body rates)\n"
    "  --omega W1,W2,W3,W4   rotor speeds of the operating point (rad/s)\n"
    "  --hover               rotor speeds of the hover trim (default)\n"
    "  --inputs KIND         omega (default): the four rotor speeds; u: U1 U2 U3 U4 and w\n"
    "  --jacobian KIND       paper: analytic (default) or numeric; rigid: numeric\n"
    "  --format FMT          text (default) or csv\n"
    "\n"
    "States: paper x vx y vy z vz phi dphi theta dtheta psi dpsi (eq. 19); rigid x y z vx\n"
    "vy vz ex ey ez p q r, (ex, ey, ez) the attitude error as a body-frame rotation vector\n"
    "about the operating attitude. The rigid model is linearised in free flight.\n"
    "--format csv prints '# A', one comma-separated row per matrix row (%.17g), '# B' and\n"
    "its rows, '# eigenvalues' and one 're,im' row each. Exit status: 0 ok, 1 write error,\n"
    "2 bad input (nothing printed on standard output).\n";

#define CMD "lin"

typedef struct lin_args {
    const char *model, *preset, *params, *frame, *ic, *omega, *inputs, *jacobian, *format;
    bool strict, hover;
} lin_args;

/* One eigenvalue group's verdict class. */
typedef struct stability {
    double max_re;     /* largest real part */
    size_t poly_order; /* t^k growth on the imaginary axis (0: none) */
    bool on_axis;      /* some eigenvalue with real part 0 (within tol) */
    double tol;        /* |re| <= tol counts as 0 */
} stability;

static stability classify(const qs_eig_group *g, size_t ng, double tol)
{
    stability s = { -(double)INFINITY, 0, false, tol };
    for (size_t i = 0; i < ng; i++) {
        if (g[i].re > s.max_re)
            s.max_re = g[i].re;
        if (fabs(g[i].re) <= tol) {
            s.on_axis = true;
            if (g[i].chain - 1 > s.poly_order)
                s.poly_order = g[i].chain - 1;
        }
    }
    return s;
}

static void print_verdict(const stability *s)
{
    if (s->max_re > s->tol)
        printf("stability: unstable: exponential growth (largest real part %.6g 1/s)\n", s->max_re);
    else if (s->poly_order > 0)
        printf("stability: unstable: polynomial growth of order %zu (t^%zu; eigenvalues on the "
               "imaginary axis with Jordan chains of length %zu)\n",
               s->poly_order, s->poly_order, s->poly_order + 1);
    else if (s->on_axis)
        printf("stability: marginally stable (eigenvalues on the imaginary axis, none defective)\n");
    else
        printf("stability: asymptotically stable (slowest decay rate %.6g 1/s)\n", -s->max_re);
}

static void print_matrix_text(const char *title, size_t rows, size_t cols, const double *m,
                              size_t ld, const char *(*row_name)(size_t, const void *),
                              const char *(*col_name)(size_t, const void *), const void *ctx)
{
    printf("\n%s\n%-8s", title, "");
    for (size_t j = 0; j < cols; j++)
        printf(" %11s", col_name(j, ctx));
    printf("\n");
    for (size_t i = 0; i < rows; i++) {
        printf("%-8s", row_name(i, ctx));
        for (size_t j = 0; j < cols; j++)
            printf(" %11.5g", m[i * ld + j]);
        printf("\n");
    }
}

static void print_matrix_csv(const char *title, size_t rows, size_t cols, const double *m, size_t ld)
{
    printf("# %s\n", title);
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < cols; j++)
            printf("%.17g%s", m[i * ld + j], j + 1 < cols ? "," : "\n");
}

static const char *state_col(size_t j, const void *ctx)
{
    return qs_lin_state_name(((const qs_lin *)ctx)->model, j);
}

static const char *input_col(size_t j, const void *ctx)
{
    return qs_lin_input_name(((const qs_lin *)ctx)->inputs, j);
}

/* Largest |an - num| / max(|an|, |num|) over the entries above floor (floor: both count as 0). */
static double max_rel_diff(const double *x, const double *y, size_t n, double floor)
{
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        const double m = fmax(fabs(x[i]), fabs(y[i]));
        const double d = m > floor ? fabs(x[i] - y[i]) / m : 0;
        worst = fmax(worst, d);
    }
    return worst;
}

static double max_abs(const double *x, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(x[i]));
    return m;
}

/* The one line for a hover trim that failed, naming the cause. */
static int trim_failure(qs_err err, const qs_trim *t, const qs_params *p)
{
    if (err == QS_ERR_GEOMETRY)
        return cli_fail(CMD, "no hover trim: the rotor table's thrust, roll and pitch are not "
                             "independent");
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        if (t->omega_rad_s[i] == 0)
            return cli_fail(CMD, "no hover trim: rotor %d would need zero thrust (M g = 0?)",
                            i + 1);
        if (!(t->omega_rad_s[i] > 0))
            return cli_fail(CMD, "no hover trim: rotor %d would need negative thrust "
                                 "(W = -%.6g rad^2/s^2)",
                            i + 1, (double)t->omega_rad_s[i] * (double)t->omega_rad_s[i]);
    }
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        if (t->omega_rad_s[i] > p->omega_max_rad_s)
            return cli_fail(CMD, "no hover trim: rotor %d would need %.6g rad/s, above "
                                 "omega_max_rad_s %.6g",
                            i + 1, (double)t->omega_rad_s[i], (double)p->omega_max_rad_s);
    return cli_fail(CMD, "no hover trim: the model's check failed at speeds %.9g %.9g %.9g %.9g "
                         "rad/s (max |dv/dt| %.3g m/s^2, max |d rate/dt| %.3g rad/s^2)",
                    (double)t->omega_rad_s[0], (double)t->omega_rad_s[1],
                    (double)t->omega_rad_s[2], (double)t->omega_rad_s[3], t->accel_m_s2,
                    t->ang_accel_rad_s2);
}

/* The first non-finite entry of l (f0, A, B), as "A[vy][theta]", or NULL. */
static const char *non_finite(const qs_lin *l, char *buf, size_t n)
{
    for (size_t i = 0; i < QS_LIN_NX; i++) {
        const char *row = qs_lin_state_name(l->model, i);
        if (!isfinite(l->f0[i])) {
            snprintf(buf, n, "f0[%s]", row);
            return buf;
        }
        for (size_t j = 0; j < QS_LIN_NX; j++)
            if (!isfinite(l->a[i][j])) {
                snprintf(buf, n, "A[%s][%s]", row, qs_lin_state_name(l->model, j));
                return buf;
            }
        for (size_t j = 0; j < l->nu; j++)
            if (!isfinite(l->b[i][j])) {
                snprintf(buf, n, "B[%s][%s]", row, qs_lin_input_name(l->inputs, j));
                return buf;
            }
    }
    return NULL;
}

int cmd_lin(int argc, char **argv)
{
    lin_args a;
    memset(&a, 0, sizeof a);
    bool want_help;
    const cli_option opts[] = {
        { "--model", &a.model, NULL },       { "--preset", &a.preset, NULL },
        { "--params", &a.params, NULL },     { "--frame", &a.frame, NULL },
        { "--ic", &a.ic, NULL },             { "--omega", &a.omega, NULL },
        { "--inputs", &a.inputs, NULL },     { "--jacobian", &a.jacobian, NULL },
        { "--format", &a.format, NULL },     { "--strict", NULL, &a.strict },
        { "--hover", NULL, &a.hover },
    };
    int rc = cli_parse_options(CMD, argc, argv, opts, sizeof opts / sizeof opts[0], help,
                               &want_help);
    if (rc != 0 || want_help)
        return rc;

    qs_model_id model = QS_MODEL_PAPER;
    if (a.model != NULL && (rc = cli_model(CMD, a.model, &model)) != 0)
        return rc;
    const bool rigid = model == QS_MODEL_RIGID;
    qs_lin_inputs kind = QS_LIN_OMEGA;
    if (a.inputs != NULL && qs_lin_inputs_by_name(a.inputs, &kind) != QS_OK)
        return cli_fail(CMD, "--inputs: unknown kind '%s' (known: omega, u)", a.inputs);
    bool analytic = !rigid;
    if (a.jacobian != NULL) {
        if (strcmp(a.jacobian, "analytic") == 0)
            analytic = true;
        else if (strcmp(a.jacobian, "numeric") == 0)
            analytic = false;
        else
            return cli_fail(CMD, "--jacobian: unknown kind '%s' (known: analytic, numeric)",
                            a.jacobian);
        if (analytic && rigid)
            return cli_fail(CMD, "--jacobian analytic is for the paper model; the rigid model's "
                                 "Jacobians are numeric");
    }
    bool csv = false;
    if (a.format != NULL) {
        if (strcmp(a.format, "csv") == 0)
            csv = true;
        else if (strcmp(a.format, "text") != 0)
            return cli_fail(CMD, "--format: unknown format '%s' (known: text, csv)", a.format);
    }
    if (a.omega != NULL && a.hover)
        return cli_fail(CMD, "--omega and --hover exclude each other");

    qs_params p;
    if ((rc = cli_load_params(CMD, a.preset, a.params, a.strict, cli_default_preset(model), &p)) != 0)
        return rc;
    qs_frame frame;
    if ((rc = cli_frame(CMD, a.frame, &p, &frame)) != 0)
        return rc;

    qs_scalar ic[QS_IC_COUNT] = { 0 };
    bool set[QS_IC_COUNT] = { false };
    if (a.ic != NULL && (rc = cli_apply_ic(CMD, a.ic, model, ic, set)) != 0)
        return rc;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        if (set[QS_IC_ROTOR1 + i])
            return cli_fail(CMD, "--ic: the rotor speeds are inputs here: give them with --omega "
                                 "(or --hover), not omega%d",
                            i + 1);

    static qs_vehicle v; /* large; static keeps it off the stack */
    /* Free flight; a linearisation takes no step, so no step-size check. */
    const qs_vehicle_opts vopts = { .no_ground = true, .no_step_check = true };
    qs_err err = qs_vehicle_init_opts(&v, model, &p, &frame, QS_K(0.001), &vopts);
    if (err != QS_OK)
        return cli_fail(CMD, "cannot set up the model: %s", qs_strerror(err));

    qs_trim trim;
    const qs_err trim_err = qs_trim_hover(&v, &p, &trim);
    bool use_trim = a.omega == NULL;
    if (use_trim) {
        if (trim_err != QS_OK)
            return trim_failure(trim_err, &trim, &p);
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            ic[QS_IC_ROTOR1 + i] = trim.omega_rad_s[i];
    } else {
        if ((rc = cli_omega_values(CMD, a.omega, &p, &ic[QS_IC_ROTOR1])) != 0)
            return rc;
    }
    qs_vehicle_set_ic(&v, ic);

    static qs_lin lin, check;
    err = analytic ? qs_lin_paper(&v.m.paper, v.x, kind, &lin) : qs_lin_numeric(&v, kind, &lin);
    if (err == QS_OK && analytic)
        err = qs_lin_numeric(&v, kind, &check);
    if (err != QS_OK)
        return cli_fail_runtime(CMD, "linearisation failed: %s", qs_strerror(err));
    char where[64];
    if (non_finite(&lin, where, sizeof where) != NULL ||
        (analytic && non_finite(&check, where, sizeof where) != NULL))
        return cli_fail(CMD, "the model is not finite at this operating point (%s); see --ic "
                             "and --omega",
                        where);

    /* The numeric Jacobian's round-off (~eps^(2/3) of the entries: 4e-11 double, 2e-5
       float) sets the tolerances of what is computed from it. The eigenvalue grouping takes
       a generous 1e-7 / 1e-3 (it only merges what the ranks confirm). The controllability
       rank needs a tighter one: the yaw direction, reached through d = 0.024 b, sits ~1e-4
       below roll and pitch in [B AB ...], while the Jacobians' structural zeros stay below
       1e-6 (measured, float: every rtol in 1e-6..1e-4 gives the paper 10 and the rigid body
       12), so 1e-5 in float; 1e-7 in double. */
    const double a_norm = max_abs(&lin.a[0][0], QS_LIN_NX * QS_LIN_NX);
    const double rtol = analytic ? 0 : (QS_SCALAR_FLOAT ? 1e-3 : 1e-7);
    const double ctrb_rtol = analytic ? 0 : (QS_SCALAR_FLOAT ? 1e-5 : 1e-7);
    qs_eig_group groups[QS_LIN_NX];
    size_t ng;
    double re[QS_LIN_NX], im[QS_LIN_NX];
    err = qs_eig_structure(QS_LIN_NX, &lin.a[0][0], QS_LIN_NX, rtol, groups, &ng, re, im);
    size_t rank = 0;
    if (err == QS_OK)
        err = qs_mat_ctrb_rank(QS_LIN_NX, lin.nu, &lin.a[0][0], QS_LIN_NX, &lin.b[0][0],
                               QS_LIN_NU_MAX, ctrb_rtol, &rank);
    if (err != QS_OK)
        return cli_fail_runtime(CMD, "eigenvalue or rank computation failed: %s", qs_strerror(err));
    const double zero_tol = fmax(1e-12, 10 * (rtol > 0 ? rtol : 1e-13)) * fmax(a_norm, 1.0);
    const stability st = classify(groups, ng, zero_tol);

    if (csv) {
        print_matrix_csv("A", QS_LIN_NX, QS_LIN_NX, &lin.a[0][0], QS_LIN_NX);
        print_matrix_csv("B", QS_LIN_NX, lin.nu, &lin.b[0][0], QS_LIN_NU_MAX);
        printf("# eigenvalues\n");
        for (size_t i = 0; i < QS_LIN_NX; i++)
            printf("%.17g,%.17g\n", re[i], im[i]);
    } else {
        const char *set_name = a.preset != NULL ? a.preset : cli_default_preset(model);
        printf("quadsim lin: %s model, %s%s%s, %s%s, %s Jacobians\n", qs_model_names[model],
               set_name, a.params != NULL ? " + " : "", a.params != NULL ? a.params : "",
               a.frame != NULL ? "frame " : "its own rotor numbering",
               a.frame != NULL ? a.frame : "", analytic ? "analytic" : "numeric");
        printf("operating point:");
        for (size_t i = 0; i < QS_IC_ROTOR1; i++)
            printf(" %s=%.6g", qs_model_ic_name(model, i), (double)ic[i]);
        printf("\nrotor speeds (rad/s): %.9g %.9g %.9g %.9g", (double)ic[QS_IC_ROTOR1],
               (double)ic[QS_IC_ROTOR1 + 1], (double)ic[QS_IC_ROTOR1 + 2],
               (double)ic[QS_IC_ROTOR1 + 3]);
        if (use_trim)
            printf(" (hover trim; check: max |dv/dt| %.3g m/s^2, max |d rate/dt| %.3g rad/s^2)",
                   trim.accel_m_s2, trim.ang_accel_rad_s2);
        printf("\n");
        const double f0 = max_abs(lin.f0, QS_LIN_NX);
        if (f0 == 0)
            printf("equilibrium: yes (f0 = 0)\n");
        else if (f0 <= 64 * QS_SCALAR_EPSILON * fmax(a_norm, (double)p.gravity_m_s2))
            printf("equilibrium: yes, to round-off (max |f0| = %.3g)\n", f0);
        else
            printf("equilibrium: no, max |f0| = %.6g (dx/dt at the point; the linearisation "
                   "holds near it)\n",
                   f0);
        if (analytic) {
            const double da = max_rel_diff(&lin.a[0][0], &check.a[0][0], QS_LIN_NX * QS_LIN_NX,
                                           1e-9 * fmax(a_norm, 1.0));
            const double db = max_rel_diff(&lin.b[0][0], &check.b[0][0], QS_LIN_NX * QS_LIN_NU_MAX,
                                           1e-9 * max_abs(&lin.b[0][0], QS_LIN_NX * QS_LIN_NU_MAX));
            printf("check: central differences agree with the analytic A to %.2g, B to %.2g "
                   "(max relative difference)\n",
                   da, db);
        }
        print_matrix_text("A = df/dx (row: derivative of that state; column: state)", QS_LIN_NX,
                          QS_LIN_NX, &lin.a[0][0], QS_LIN_NX, state_col, state_col, &lin);
        print_matrix_text("B = df/du (column: input)", QS_LIN_NX, lin.nu, &lin.b[0][0],
                          QS_LIN_NU_MAX, state_col, input_col, &lin);
        printf("\neigenvalues (1/s; a +- pair: the numbers of each member)%s:\n",
               rtol > 0 ? ", grouped at the numeric Jacobian's round-off" : "");
        printf("  %-24s %-14s %-10s %s\n", "lambda", "multiplicity", "geometric",
               "Jordan chain");
        for (size_t i = 0; i < ng; i++) {
            char lam[64];
            if (groups[i].im == 0)
                snprintf(lam, sizeof lam, "%.6g", fabs(groups[i].re) <= zero_tol ? 0.0 : groups[i].re);
            else
                snprintf(lam, sizeof lam, "%.6g +- %.6gi",
                         fabs(groups[i].re) <= zero_tol ? 0.0 : groups[i].re, groups[i].im);
            printf("  %-24s %-14zu %-10zu %zu\n", lam, groups[i].alg, groups[i].geom,
                   groups[i].chain);
        }
        print_verdict(&st);
        printf("controllability: rank %zu of %d (%s)\n", rank, QS_LIN_NX,
               rank == QS_LIN_NX ? "controllable" : "not controllable");
    }
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}
