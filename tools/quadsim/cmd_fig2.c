/*
 * quadsim fig2: the seed paper's Figure 2 (free response about hover, one perturbation at a
 * time) on three models: the paper's linearisation (solved exactly, x(t) = exp(A t) x(0)),
 * the nonlinear paper model and the rigid body, each checked against its closed form.
 *
 * At the exact hover trim U1 = M g, U2..U4 = 0 and w = 0, so every case has a closed form
 * (a = U1/M = g, w0 = 0.1 rad/s for the rate cases):
 *
 *   case perturbation  linear                 nonlinear paper                rigid body
 *   a    phi = 0.1     phi = 0.1, rest 0      the same (no tilt force)       y = -a sin(0.1) t^2/2
 *   b    theta = 0.1   y = 0.1 a t^2/2        y = a sin(0.1) t^2/2           x = +a sin(0.1) t^2/2
 *   c    psi = 0.1     psi = 0.1              psi = 0.1                      psi = 0.1
 *   d    dphi = 0.1    phi = 0.1 t            phi = 0.1 t, x = y = 0         y = -a (w0 t - sin w0 t)/w0^2
 *   e    dtheta = 0.1  y = 0.1 a t^3/6        y = a (w0 t - sin w0 t)/w0^2   x = +a (w0 t - sin w0 t)/w0^2
 *   f    dpsi = 0.1    psi = 0.1 t            psi = 0.1 t                    psi = 0.1 t
 *
 * and z = (a cos(0.1) - g) t^2/2 (b; a: rigid) or a (1 - cos w0 t)/w0^2 - g t^2/2 (e; d:
 * rigid) in the nonlinear models. The rigid body tilts its thrust with R's third column
 * (roll towards -y, pitch towards +x); the paper's tilt vector only with theta, towards +y.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "posix/out_file.h"
#include "qs/linalg.h"
#include "qs/linearize.h"
#include "qs/quat.h"
#include "qs/trim.h"

static const char help[] =
    "usage: quadsim fig2 [--out DIR] [--duration S] [--dt S] [--every N]\n"
    "\n"
    "The seed paper's Figure 2: the free response about hover to one perturbation at a time\n"
    "(a phi, b theta, c psi = 0.1 rad; d dphi, e dtheta, f dpsi = 0.1 rad/s), paper-table1\n"
    "at its exact hover trim, on three models: the paper model's linearisation (solved\n"
    "exactly, exp(A t) x0), the nonlinear paper model and the rigid body (free flight).\n"
    "Prints a table: per case the paper's claim, what each model shows at t = duration\n"
    "(default 2 s) against its closed form, and the verdict.\n"
    "\n"
    "  --out DIR       also write DIR/fig2_<case>_<model>.csv (model: linear, paper, rigid;\n"
    "                  created if missing), columns t,x,vx,y,vy,z,vz,phi,dphi,theta,dtheta,\n"
    "                  psi,dpsi; rigid: Z-Y-X Euler angles and their rates (from the body\n"
    "                  rates); tools/plot-fig2 DIR draws them\n"
    "  --duration S    simulated time, a whole number of steps (default 2)\n"
    "  --dt S          step of the nonlinear models (default 0.001)\n"
    "  --every N       write every N-th step (default 10; t = 0 and the end always)\n";

#define CMD "fig2"
#define NCASE 6
#define NMODEL 3

static const char *const model_names[NMODEL] = { "linear", "paper", "rigid" };

typedef struct fig2_case {
    char name;
    const char *perturbation, *claim;
    int state; /* perturbed paper state (QS_PAPER_*) */
    const char *verdict;
} fig2_case;

static const fig2_case cases[NCASE] = {
    { 'a', "phi = 0.1 rad", "amplitude constant", QS_PAPER_PHI,
      "holds for the paper's models (a pure roll gives no force in its tilt vector); a rigid "
      "body drifts sideways as t^2" },
    { 'b', "theta = 0.1 rad", "grows to very high values quickly", QS_PAPER_THETA,
      "theta stays 0.1; the drift grows as t^2: polynomial, not exponential" },
    { 'c', "psi = 0.1 rad", "stays", QS_PAPER_PSI, "holds in every model" },
    { 'd', "dphi = 0.1 rad/s", "grows", QS_PAPER_DPHI,
      "phi grows linearly, 0.1 t; only the rigid body also drifts (as t^3)" },
    { 'e', "dtheta = 0.1 rad/s", "destabilizes", QS_PAPER_DTHETA,
      "theta = 0.1 t and the drift grows as t^3: unstable, but polynomially" },
    { 'f', "dpsi = 0.1 rad/s", "grows quickly", QS_PAPER_DPSI,
      "psi grows linearly, 0.1 t (not quickly); nothing else moves" },
};

/* One row in the paper's state order, eq. (19). */
typedef double row12[QS_LIN_NX];

/* The closed form of case c, model m (0 linear, 1 paper, 2 rigid) at t, paper state order. */
static void closed_form(char c, int m, double a, double g, double t, row12 out)
{
    const double w0 = 0.1, s = sin(0.1), co = cos(0.1);
    memset(out, 0, sizeof(row12));
    /* (w0 t - sin w0 t) / w0^2 and its derivative: the drift under a steadily growing tilt */
    const double ramp = (w0 * t - sin(w0 * t)) / (w0 * w0), dramp = (1 - cos(w0 * t)) / w0;
    switch (c) {
    case 'a':
        out[QS_PAPER_PHI] = 0.1;
        if (m == 2) {
            out[QS_PAPER_Y] = -a * s * t * t / 2;
            out[QS_PAPER_VY] = -a * s * t;
            out[QS_PAPER_Z] = (a * co - g) * t * t / 2;
            out[QS_PAPER_VZ] = (a * co - g) * t;
        }
        break;
    case 'b':
        out[QS_PAPER_THETA] = 0.1;
        if (m == 0) {
            out[QS_PAPER_Y] = 0.1 * a * t * t / 2;
            out[QS_PAPER_VY] = 0.1 * a * t;
        } else {
            const int p = m == 1 ? QS_PAPER_Y : QS_PAPER_X, v = m == 1 ? QS_PAPER_VY : QS_PAPER_VX;
            out[p] = a * s * t * t / 2;
            out[v] = a * s * t;
            out[QS_PAPER_Z] = (a * co - g) * t * t / 2;
            out[QS_PAPER_VZ] = (a * co - g) * t;
        }
        break;
    case 'c':
        out[QS_PAPER_PSI] = 0.1;
        break;
    case 'd':
    case 'e': {
        const bool roll = c == 'd';
        out[roll ? QS_PAPER_PHI : QS_PAPER_THETA] = 0.1 * t;
        out[roll ? QS_PAPER_DPHI : QS_PAPER_DTHETA] = 0.1;
        if (m == 0 && !roll) {
            out[QS_PAPER_Y] = 0.1 * a * t * t * t / 6;
            out[QS_PAPER_VY] = 0.1 * a * t * t / 2;
        } else if ((m == 1 && !roll) || m == 2) {
            /* paper: pitch moves +y; rigid: pitch +x, roll -y */
            const int p = m == 1 ? QS_PAPER_Y : roll ? QS_PAPER_Y : QS_PAPER_X;
            const double sign = (m == 2 && roll) ? -1 : 1;
            out[p] = sign * a * ramp;
            out[p + 1] = sign * a * dramp;
            out[QS_PAPER_Z] = a * (1 - cos(w0 * t)) / (w0 * w0) - g * t * t / 2;
            out[QS_PAPER_VZ] = a * sin(w0 * t) / w0 - g * t;
        }
        break;
    }
    default:
        out[QS_PAPER_PSI] = 0.1 * t;
        out[QS_PAPER_DPSI] = 0.1;
        break;
    }
}

/* The rigid state as a paper-order row: positions and velocities regrouped, Z-Y-X Euler
   angles and their rates, d(phi, theta, psi)/dt = W(phi, theta) (p, q, r). */
static void rigid_row(const qs_scalar *x, row12 out)
{
    qs_scalar phi, theta, psi;
    qs_quat_to_euler(&x[QS_RIGID_QW], &phi, &theta, &psi);
    const double p = (double)x[QS_RIGID_P], q = (double)x[QS_RIGID_Q], r = (double)x[QS_RIGID_R];
    const double sp = sin((double)phi), cp = cos((double)phi), ct = cos((double)theta),
                 tt = tan((double)theta);
    out[QS_PAPER_X] = (double)x[QS_RIGID_X];
    out[QS_PAPER_VX] = (double)x[QS_RIGID_VX];
    out[QS_PAPER_Y] = (double)x[QS_RIGID_Y];
    out[QS_PAPER_VY] = (double)x[QS_RIGID_VY];
    out[QS_PAPER_Z] = (double)x[QS_RIGID_Z];
    out[QS_PAPER_VZ] = (double)x[QS_RIGID_VZ];
    out[QS_PAPER_PHI] = (double)phi;
    out[QS_PAPER_DPHI] = p + (q * sp + r * cp) * tt;
    out[QS_PAPER_THETA] = (double)theta;
    out[QS_PAPER_DTHETA] = q * cp - r * sp;
    out[QS_PAPER_PSI] = (double)psi;
    out[QS_PAPER_DPSI] = (q * sp + r * cp) / ct;
}

static void write_row(FILE *f, double t, const row12 r)
{
    fprintf(f, "%.17g", t);
    for (int i = 0; i < QS_LIN_NX; i++)
        fprintf(f, ",%.17g", r[i]);
    fputc('\n', f);
}

/* Largest |got - want| over the 12 states, relative to max(|want|) (1 when all want are 0). */
static double row_error(const row12 got, const row12 want)
{
    double e = 0, scale = 0;
    for (int i = 0; i < QS_LIN_NX; i++) {
        e = fmax(e, fabs(got[i] - want[i]));
        scale = fmax(scale, fabs(want[i]));
    }
    return e / (scale > 0 ? scale : 1);
}

/* What a model shows at the end: the angle, the larger horizontal drift with its growth
   order log2(|d(T)| / |d(T/2)|), and the height. */
static void describe(const fig2_case *c, const row12 end, const row12 half, char *buf, size_t n)
{
    const int angle = c->state == QS_PAPER_PHI || c->state == QS_PAPER_DPHI ? QS_PAPER_PHI
                      : c->state == QS_PAPER_THETA || c->state == QS_PAPER_DTHETA ? QS_PAPER_THETA
                                                                                  : QS_PAPER_PSI;
    static const char *const angle_names[] = { [QS_PAPER_PHI] = "phi", [QS_PAPER_THETA] = "theta",
                                               [QS_PAPER_PSI] = "psi" };
    const bool use_x = fabs(end[QS_PAPER_X]) > fabs(end[QS_PAPER_Y]);
    const int d = use_x ? QS_PAPER_X : QS_PAPER_Y;
    int len = snprintf(buf, n, "%s %.4g", angle_names[angle], end[angle]);
    if (fabs(end[d]) > 1e-9 && len > 0 && (size_t)len < n) {
        const double order = log2(fabs(end[d]) / fabs(half[d]));
        len += snprintf(buf + len, n - (size_t)len, ", %s %+.4g m (t^%.2f)", use_x ? "x" : "y",
                        end[d], order);
    } else if (len > 0 && (size_t)len < n) {
        len += snprintf(buf + len, n - (size_t)len, ", x = y = 0");
    }
    if (fabs(end[QS_PAPER_Z]) > 1e-9 && len > 0 && (size_t)len < n)
        snprintf(buf + len, n - (size_t)len, ", z %+.3g m", end[QS_PAPER_Z]);
}

/* Close the first n of files: when rc is 0 and every one was written without error, all
   are renamed into place, else none is (every temporary file removed; only a rename that
   fails midway leaves those before it). rc, or the exit code of the write error. */
static int close_files(posix_out *files, int n, int rc)
{
    char msg[POSIX_MSG_MAX];
    for (int k = 0; k < n && rc == 0; k++)
        if (posix_out_finish(&files[k], msg) != 0)
            rc = cli_fail_runtime(CMD, "%s", msg);
    for (int k = 0; k < n; k++) {
        if (rc != 0)
            posix_out_abort(&files[k]);
        else if (posix_out_commit(&files[k], msg) != 0)
            rc = cli_fail_runtime(CMD, "%s", msg);
    }
    return rc;
}

/* DIR for --out: an existing directory, or one created now. */
static int prepare_dir(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return cli_fail(CMD, "--out: '%s' exists and is not a directory", dir);
        return 0;
    }
    if (mkdir(dir, 0777) != 0)
        return cli_fail(CMD, "--out: cannot create directory '%s': %s", dir, strerror(errno));
    return 0;
}

int cmd_fig2(int argc, char **argv)
{
    double duration = 2.0, dt = 0.001;
    const char *duration_s = NULL, *dt_s = NULL, *out_dir = NULL, *every_s = NULL;
    bool done;
    const cli_option opts[] = { { "--duration", &duration_s, NULL },
                                { "--dt", &dt_s, NULL },
                                { "--out", &out_dir, NULL },
                                { "--every", &every_s, NULL } };
    int rc = cli_parse_options(CMD, argc, argv, opts, 4, help, &done);
    if (rc != 0 || done)
        return rc;
    if (duration_s != NULL && (cli_parse_double(duration_s, &duration) != 0 || !(duration > 0)))
        return cli_fail(CMD, "--duration: '%s' is not a finite number > 0", duration_s);
    if (dt_s != NULL && (cli_parse_double(dt_s, &dt) != 0 || !(dt > 0)))
        return cli_fail(CMD, "--dt: '%s' is not a finite number > 0", dt_s);
    uint64_t n, every = 10;
    if ((rc = cli_whole_steps(CMD, duration, dt, &n)) != 0)
        return rc;
    if (n % 2 != 0)
        return cli_fail(CMD, "--duration / --dt must be an even number of steps (the growth "
                             "order compares t = duration with t = duration / 2), got %llu",
                        (unsigned long long)n);
    if (every_s != NULL && cli_parse_u64(every_s, 1, UINT64_MAX, &every) != 0)
        return cli_fail(CMD, "--every: '%s' is not a whole number >= 1", every_s);
    if (out_dir != NULL && out_dir[0] == '\0')
        return cli_fail(CMD, "--out: empty directory name");
    if (every_s != NULL && out_dir == NULL)
        return cli_fail(CMD, "--every needs --out (it sets the rows of the CSV files)");

    qs_params p;
    qs_params_preset("paper-table1", &p);
    /* The cases' envelope: their rates are 0.1 rad/s at most and stay there, so the step
       is checked for 1 rad/s, not for the preset's general 25 rad/s. */
    p.rate_max_rad_s = QS_K(1.0);
    qs_frame f;
    qs_frame_preset(QS_FRAME_PAPER, &p, &f);
    static qs_vehicle v[NMODEL]; /* large; static keeps them off the stack */
    const qs_vehicle_opts free_flight = { .no_ground = true };
    if ((rc = cli_vehicle_init(CMD, &v[1], QS_MODEL_PAPER, &p, &f, dt, true, 0)) != 0 ||
        (rc = cli_vehicle_init(CMD, &v[2], QS_MODEL_RIGID, &p, &f, dt, true, 0)) != 0)
        return rc;
    qs_trim trim;
    if (qs_trim_hover(&v[1], &p, &trim) != QS_OK)
        return cli_fail_runtime(CMD, "no hover trim for paper-table1 (cannot happen)");
    const qs_scalar *hover = trim.omega_rad_s;
    /* a = U1/M as the models compute it, so the closed forms see the same thrust */
    qs_scalar u[4], w;
    qs_mixer_apply(&v[1].m.paper.mixer, hover, u, &w);
    const double a = (double)u[0] / (double)p.mass_kg, g = (double)p.gravity_m_s2;

    /* The linearisation about that hover; its rows are exp(A t) x0 at each written t. */
    qs_scalar x0[QS_PAPER_NX] = { 0 };
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        x0[QS_PAPER_OMEGA1 + i] = hover[i];
    static qs_lin lin;
    qs_lin_paper(&v[1].m.paper, x0, QS_LIN_OMEGA, &lin);

    if (out_dir != NULL && (rc = prepare_dir(out_dir)) != 0)
        return rc;
    static posix_out files[NCASE * NMODEL]; /* case c, model m at c * NMODEL + m */
    char msg[POSIX_MSG_MAX];
    int opened = 0;
    if (out_dir != NULL) {
        for (int c = 0; c < NCASE && rc == 0; c++)
            for (int m = 0; m < NMODEL && rc == 0; m++) {
                char path[4096];
                snprintf(path, sizeof path, "%s/fig2_%c_%s.csv", out_dir, cases[c].name,
                         model_names[m]);
                if (posix_out_open(&files[opened], path, msg) != 0)
                    rc = cli_fail(CMD, "%s", msg);
                else
                    fprintf(files[opened].f, "t,x,vx,y,vy,z,vz,phi,dphi,theta,dtheta,psi,dpsi\n"),
                        opened++;
            }
    }

    row12 end[NCASE][NMODEL], half[NCASE][NMODEL], want[NCASE][NMODEL];
    for (int c = 0; c < NCASE && rc == 0; c++) {
        /* the initial states */
        double dx0[QS_LIN_NX] = { 0 };
        dx0[cases[c].state] = 0.1;
        qs_vehicle_init(&v[1], QS_MODEL_PAPER, &p, &f, (qs_scalar)dt);
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            v[1].x[QS_PAPER_OMEGA1 + i] = hover[i];
        v[1].x[cases[c].state] = QS_K(0.1);
        qs_vehicle_init_opts(&v[2], QS_MODEL_RIGID, &p, &f, (qs_scalar)dt, &free_flight);
        qs_scalar ic[QS_IC_COUNT] = { 0 };
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            ic[QS_IC_ROTOR1 + i] = hover[i];
        /* the same perturbation: Euler angle, or the body rate that is that Euler rate at
           level attitude (W(0, 0) = I) */
        static const int rigid_ic[QS_LIN_NX] = { [QS_PAPER_PHI] = 6,  [QS_PAPER_THETA] = 7,
                                                 [QS_PAPER_PSI] = 8,  [QS_PAPER_DPHI] = 9,
                                                 [QS_PAPER_DTHETA] = 10, [QS_PAPER_DPSI] = 11 };
        ic[rigid_ic[cases[c].state]] = QS_K(0.1);
        qs_vehicle_set_ic(&v[2], ic);

        for (uint64_t s = 0;; s++) {
            const double t = (double)s * dt;
            const bool last = s == n, write = out_dir != NULL && (s % every == 0 || last);
            if (!write && !last && 2 * s != n) {
                qs_vehicle_step(&v[1], hover);
                qs_vehicle_step(&v[2], hover);
                continue;
            }
            row12 r[NMODEL];
            static double e[QS_LIN_NX][QS_LIN_NX];
            if (qs_mat_expm(QS_LIN_NX, &lin.a[0][0], QS_LIN_NX, t, &e[0][0], QS_LIN_NX) != QS_OK) {
                rc = cli_fail_runtime(CMD, "matrix exponential failed at t = %g", t);
                break;
            }
            for (int i = 0; i < QS_LIN_NX; i++) {
                double acc = 0;
                for (int j = 0; j < QS_LIN_NX; j++)
                    acc += e[i][j] * dx0[j];
                r[0][i] = acc;
                r[1][i] = (double)v[1].x[i];
            }
            rigid_row(v[2].x, r[2]);
            if (write)
                for (int m = 0; m < NMODEL; m++)
                    write_row(files[c * NMODEL + m].f, t, r[m]);
            if (2 * s == n)
                memcpy(half[c], r, sizeof r);
            if (last) {
                memcpy(end[c], r, sizeof r);
                break;
            }
            qs_vehicle_step(&v[1], hover);
            qs_vehicle_step(&v[2], hover);
        }
        for (int m = 0; m < NMODEL; m++)
            closed_form(cases[c].name, m, a, g, duration, want[c][m]);
    }
    if (out_dir != NULL && (rc = close_files(files, opened, rc)) != 0)
        return rc;

    printf("Figure 2 of the seed paper: free response about hover, paper-table1, exact hover\n"
           "trim Omega = %.9g rad/s, t = %g s (nonlinear models: RK4, dt = %g s; linear: "
           "exp(A t) x0)\n\n",
           (double)hover[0], duration, dt);
    printf("%-4s %-18s %-33s %-7s %-46s %s\n", "case", "perturbation", "paper says", "model",
           "shows at the end (growth order of the drift)", "vs closed form");
    for (int c = 0; c < NCASE; c++) {
        for (int m = 0; m < NMODEL; m++) {
            char shows[128];
            describe(&cases[c], end[c][m], half[c][m], shows, sizeof shows);
            char head[3][64] = { "", "", "" };
            if (m == 0) {
                snprintf(head[0], sizeof head[0], "%c", cases[c].name);
                snprintf(head[1], sizeof head[1], "%s", cases[c].perturbation);
                snprintf(head[2], sizeof head[2], "%s", cases[c].claim);
            }
            printf("%-4s %-18s %-33s %-7s %-46s %.1e\n", head[0], head[1], head[2],
                   model_names[m], shows, row_error(end[c][m], want[c][m]));
        }
        printf("%-4s verdict: %s\n", "", cases[c].verdict);
    }
    printf("\nEvery eigenvalue of the hover linearisation is 0 (quadsim lin): the free response\n"
           "grows polynomially (t, t^2, t^3), not exponentially as the paper's prose says.\n");
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}
