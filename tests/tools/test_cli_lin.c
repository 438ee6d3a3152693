/*
 * `quadsim lin`, end to end: the binary (argv[1]) is spawned with posix_spawn, its standard
 * output and error captured in files, its exit status checked.
 *
 * Every expected number is computed here from the paper model's equations
 * (/work/shared/design/paper-notes.md, README "The paper model") and the paper-table1
 * values (x500's for the rigid model's default vehicle), never taken from the program's
 * output:
 *   - the CSV layout parsed strictly ('# A', 12 x 12, '# B', 12 x 4 or 12 x 5,
 *     '# eigenvalues', 12 're,im', nothing else; every field %.17g and finite);
 *   - A and B at hover (omega and u inputs, three rotor numberings), at two operating points
 *     that are not equilibria (every entry against the hand Jacobians), the numeric
 *     Jacobians against the analytic ones, the rigid body at hover;
 *   - the text format: header, rotor speeds, equilibrium, the central-difference check,
 *     the eigenvalue table (multiplicity, geometric multiplicity, Jordan chain), the verdict
 *     and the controllability rank, each derived by hand below;
 *   - other verdict paths built with parameter files: the rigid body with linear drag and
 *     rotational damping (polynomial growth of order 1 plus six decaying modes), without
 *     gravity and thrust (marginally stable), the paper model without gravity;
 *   - bad input: exit status 2, one stderr line naming the problem, nothing on stdout;
 *   - `lin --help`.
 *
 * Runs in a fresh directory made under the working directory, removed at the end.
 */
#include "cli_harness.h"

#define NX 12
#define NU_MAX 5

/* paper-table1 (paper-notes.md, Table 1 in SI units). */
static const double M = 1.0137, L = 0.209275, BT = 3.788e-6, IX = 0.034, IY = 0.035, IZ = 3.086,
                    JR = 1.62e-4, DQ = 9.09e-8, G = 9.80665;
static const double OMEGA_MAX = 1145.0; /* core/src/presets.c, paper-table1 */

/* x500 (core/src/presets.c), the rigid model's default: rotor arm, thrust and drag factors,
   inertia; its rotor table is PX4's numbering (frame_px4 below). */
static const double X500_M = 2.0643077, X500_L = 0.174, X500_BT = 8.54858e-6, X500_DQ = 1.36777e-7,
                    X500_IX = 0.0238909, X500_IY = 0.0238909, X500_IZ = 0.044,
                    X500_CR = 8.06428e-5, X500_ZR = 0.0581309; /* rotor drag, hub height */

/* Paper states, eq. (19). */
enum { PX, PVX, PY, PVY, PZ, PVZ, PPHI, PDPHI, PTHETA, PDTHETA, PPSI, PDPSI };
/* Rigid linearisation states (qs/linearize.h). */
enum { RX, RY, RZ, RVX, RVY, RVZ, REX, REY, REZ, RP, RQ, RR };

static char p_lo[400], p_nodrag[400], p_drag[400], p_g0[400], p_drag_g0[400], p_badkey[400], p_missing[400], p_d0[400];

static double tol(double for_double, double for_float)
{
    return scalar_float ? for_float : for_double;
}

/* Exact hover speed of paper-table1: M g = 4 b Omega^2. */
static double hover_speed(void)
{
    return sqrt(M * G / (4.0 * BT));
}

/* ---- the CSV of lin, parsed strictly ---- */

typedef struct lin_csv {
    bool ok;
    double a[NX][NX];
    double b[NX][NU_MAX];
    double eig[NX][2];
} lin_csv;

/* The line at *p is exactly title; advance past it. */
static bool take_title(const char **p, const char *title)
{
    const size_t n = strlen(title);
    if (strncmp(*p, title, n) != 0 || (*p)[n] != '\n')
        return false;
    *p += n + 1;
    return true;
}

/* The line at *p is exactly n comma-separated numbers, each as %.17g prints it; advance. */
static bool take_row(const char **p, size_t n, double *out)
{
    const char *nl = strchr(*p, '\n');
    if (nl == NULL)
        return false;
    const char *f = *p;
    size_t k = 0;
    for (;;) {
        const char *e = f;
        while (e < nl && *e != ',')
            e++;
        const size_t len = (size_t)(e - f);
        char buf[64];
        if (k >= n || len == 0 || len >= sizeof buf)
            return false;
        memcpy(buf, f, len);
        buf[len] = '\0';
        if (buf[0] != '-' && (buf[0] < '0' || buf[0] > '9'))
            return false;
        char *end = NULL;
        const double v = strtod(buf, &end);
        if (end == NULL || *end != '\0' || !isfinite(v))
            return false;
        char again[64];
        snprintf(again, sizeof again, "%.17g", v);
        if (strcmp(again, buf) != 0)
            return false; /* not the %.17g text of the number */
        out[k++] = v;
        if (e == nl)
            break;
        f = e + 1;
    }
    if (k != n)
        return false;
    *p = nl + 1;
    return true;
}

static lin_csv parse_lin_csv(const char *text, size_t nu)
{
    lin_csv c;
    memset(&c, 0, sizeof c);
    const char *p = text;
    bool ok = take_title(&p, "# A");
    for (size_t i = 0; ok && i < NX; i++)
        ok = take_row(&p, NX, c.a[i]);
    ok = ok && take_title(&p, "# B");
    for (size_t i = 0; ok && i < NX; i++)
        ok = take_row(&p, nu, c.b[i]);
    ok = ok && take_title(&p, "# eigenvalues");
    for (size_t i = 0; ok && i < NX; i++)
        ok = take_row(&p, 2, c.eig[i]);
    c.ok = ok && *p == '\0'; /* nothing else */
    return c;
}

/* A successful `lin ... --format csv` run (args include them): status 0, no stderr, strict CSV. */
static lin_csv run_lin_csv(const char *const *args, size_t nu)
{
    result r = run_q(args);
    const bool ok = r.status == 0 && r.err_len == 0;
    lin_csv c = parse_lin_csv(r.out, nu);
    if (!ok || !c.ok) {
        print_args(args);
        fprintf(stderr, "  -> status %d, stderr \"%s\", csv %s\n", r.status, r.err,
                c.ok ? "ok" : "malformed");
    }
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    QS_CHECK(c.ok);
    result_free(&r);
    return c;
}

/* A successful text run: status 0, no stderr; the caller frees. */
static result run_text(const char *const *args)
{
    result r = run_q(args);
    if (r.status != 0 || r.err_len != 0) {
        print_args(args);
        fprintf(stderr, "  -> status %d, stderr \"%s\"\n", r.status, r.err);
    }
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    return r;
}

/* ---- text helpers ---- */

/* The first line of out that starts with prefix (pointer to it), or NULL. */
static const char *find_line(const char *out, const char *prefix)
{
    const size_t n = strlen(prefix);
    for (const char *p = out; *p != '\0';) {
        if (strncmp(p, prefix, n) == 0)
            return p;
        const char *nl = strchr(p, '\n');
        if (nl == NULL)
            break;
        p = nl + 1;
    }
    return NULL;
}

static size_t count_lines(const char *out, const char *prefix)
{
    const size_t n = strlen(prefix);
    size_t count = 0;
    for (const char *p = out; *p != '\0';) {
        count += strncmp(p, prefix, n) == 0;
        const char *nl = strchr(p, '\n');
        if (nl == NULL)
            break;
        p = nl + 1;
    }
    return count;
}

/* out has exactly one line starting with prefix. */
static void check_one_line(const char *out, const char *prefix)
{
    const size_t n = count_lines(out, prefix);
    if (n != 1)
        fprintf(stderr, "  %zu lines start with \"%s\"\n", n, prefix);
    QS_CHECK_INT(n, 1);
}

/* out has exactly the line `line` (whole line). */
static void check_whole_line(const char *out, const char *line)
{
    const char *p = find_line(out, line);
    const bool ok = p != NULL && p[strlen(line)] == '\n' && count_lines(out, line) == 1;
    if (!ok)
        fprintf(stderr, "  no single line \"%s\" in:\n%s\n", line, out);
    QS_CHECK(ok);
}

/* One row of the eigenvalue table. */
typedef struct eig_row {
    char lambda[64]; /* the lambda column as printed ("0", "-0.5", "0 +- 0.2i") */
    double re;
    size_t alg, geom, chain;
} eig_row;

/* Rows of the table after "eigenvalues (" and its column header, up to "stability:";
   (size_t)-1 when malformed. */
static size_t parse_eig_table(const char *out, eig_row rows[NX])
{
    const char *p = find_line(out, "eigenvalues (");
    if (p == NULL)
        return (size_t)-1;
    p = strchr(p, '\n');
    if (p == NULL || strncmp(p + 1, "  lambda ", 9) != 0)
        return (size_t)-1;
    p = strchr(p + 1, '\n');
    size_t n = 0;
    while (p != NULL && p[1] != '\0' && strncmp(p + 1, "stability:", 10) != 0) {
        const char *line = p + 1;
        const char *nl = strchr(line, '\n');
        if (nl == NULL || n >= NX || strncmp(line, "  ", 2) != 0)
            return (size_t)-1;
        char buf[256];
        const size_t len = (size_t)(nl - line);
        if (len >= sizeof buf)
            return (size_t)-1;
        memcpy(buf, line, len);
        buf[len] = '\0';
        /* Tokens: lambda (one or three: "a +- bi"), then alg, geom, chain. */
        char *tok[8];
        size_t nt = 0;
        for (char *t = strtok(buf, " "); t != NULL && nt < 8; t = strtok(NULL, " "))
            tok[nt++] = t;
        if (nt != 4 && nt != 6)
            return (size_t)-1;
        eig_row *r = &rows[n];
        r->lambda[0] = '\0';
        for (size_t k = 0; k + 3 < nt; k++) {
            strncat(r->lambda, k ? " " : "", sizeof r->lambda - strlen(r->lambda) - 1);
            strncat(r->lambda, tok[k], sizeof r->lambda - strlen(r->lambda) - 1);
        }
        char *end = NULL;
        r->re = strtod(tok[0], &end);
        if (*end != '\0')
            return (size_t)-1;
        size_t *dst[3] = {&r->alg, &r->geom, &r->chain};
        for (size_t k = 0; k < 3; k++) {
            const char *s = tok[nt - 3 + k];
            char *e = NULL;
            const unsigned long v = strtoul(s, &e, 10);
            if (*s < '0' || *s > '9' || *e != '\0')
                return (size_t)-1;
            *dst[k] = (size_t)v;
        }
        n++;
        p = nl;
    }
    if (p == NULL || strncmp(p + 1, "stability:", 10) != 0)
        return (size_t)-1;
    return n;
}

/* The eigenvalue table has one group, lambda = 0, with these multiplicities and chain. */
static void check_single_zero_group(const char *out, size_t alg, size_t geom, size_t chain)
{
    eig_row rows[NX];
    const size_t ng = parse_eig_table(out, rows);
    QS_CHECK_INT(ng, 1);
    if (ng == 1) {
        QS_CHECK_STREQ(rows[0].lambda, "0");
        QS_CHECK_INT(rows[0].alg, alg);
        QS_CHECK_INT(rows[0].geom, geom);
        QS_CHECK_INT(rows[0].chain, chain);
    }
}

/* The number after prefix on the line that starts with it (NAN if none). */
static double number_after(const char *out, const char *line_prefix, const char *marker)
{
    const char *p = find_line(out, line_prefix);
    if (p == NULL)
        return (double)NAN;
    const char *nl = strchr(p, '\n');
    const char *m = strstr(p, marker);
    if (m == NULL || (nl != NULL && m > nl))
        return (double)NAN;
    char *end = NULL;
    const double v = strtod(m + strlen(marker), &end);
    return end == m + strlen(marker) ? (double)NAN : v;
}

/* ---- the paper model's Jacobians, by hand ---- */

/*
 * Operating point (phi, theta, dphi, dtheta, dpsi; positions, psi and velocities do not
 * enter) and rotor speeds W. From paper-notes.md:
 *   ddx = U1 sin(phi) sin(theta)/M, ddy = U1 cos(phi) sin(theta)/M, ddz = U1 cos(theta)/M - g
 *   ddphi = U2/Ix + kx dtheta dpsi - (Jr/Ix) dtheta w
 *   ddtheta = U3/Iy + ky dphi dpsi + (Jr/Iy) dphi w
 *   ddpsi = U4/Iz + kz dphi dtheta
 * kx = (Iy-Iz)/Ix, ky = (Iz-Ix)/Iy, kz = (Ix-Iy)/Iz, a = U1/M, U1 = b sum W_i^2,
 * w = W1 - W2 + W3 - W4. Inputs u: (U1, U2, U3, U4, w); omega: the four rotor speeds with
 * dU1/dWi = 2 b Wi, dU2/dWi = 2 l b Wi (+,+,-,-), dU3/dWi = 2 l b Wi (-,+,+,-),
 * dU4/dWi = 2 d Wi (-,+,-,+), dw/dWi = (+,-,+,-) for the paper numbering.
 */
typedef struct op_point {
    double phi, theta, dphi, dtheta, dpsi;
    double w[4];
} op_point;

/* Rotor table: position signs and spin (+1 ccw), rotor i = motor i + 1 of the numbering. */
typedef struct rotor_signs {
    int sx, sy, spin;
} rotor_signs;

/* paper-notes / qs/mixer.h comments: paper 1 FL ccw, 2 RL cw, 3 RR ccw, 4 FR cw;
   Betaflight 1 RR cw, 2 FR ccw, 3 RL ccw, 4 FL cw; PX4 1 FR ccw, 2 RL ccw, 3 FL cw, 4 RR cw. */
static const rotor_signs frame_paper[4] = {{1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, -1}};
static const rotor_signs frame_bf[4] = {{-1, -1, -1}, {1, -1, 1}, {-1, 1, 1}, {1, 1, -1}};
static const rotor_signs frame_px4[4] = {{1, -1, 1}, {-1, 1, 1}, {1, 1, -1}, {-1, -1, -1}};

/* For rotor (sx, sy, spin): roll torque b y W^2 (paper: U2 = l b (W1+W2-W3-W4), y = +l for
   rotors 1, 2), pitch torque -b x W^2 (U3 = l b (-W1+W2+W3-W4), x = +l for 1, 4), yaw
   reaction -spin d W^2 (U4 = d (-W1+W2-W3+W4), rotors 1, 3 ccw), momentum +spin W. */
static void paper_jacobians(const op_point *o, const rotor_signs fr[4], bool u_inputs,
                            double a[NX][NX], double b[NX][NU_MAX])
{
    memset(a, 0, sizeof(double) * NX * NX);
    memset(b, 0, sizeof(double) * NX * NU_MAX);
    double sw2 = 0, w = 0;
    for (int i = 0; i < 4; i++) {
        sw2 += o->w[i] * o->w[i];
        w += fr[i].spin * o->w[i];
    }
    const double acc = BT * sw2 / M;
    const double kx = (IY - IZ) / IX, ky = (IZ - IX) / IY, kz = (IX - IY) / IZ;
    const double sf = sin(o->phi), cf = cos(o->phi), st = sin(o->theta), ct = cos(o->theta);
    a[PX][PVX] = a[PY][PVY] = a[PZ][PVZ] = 1;
    a[PPHI][PDPHI] = a[PTHETA][PDTHETA] = a[PPSI][PDPSI] = 1;
    a[PVX][PPHI] = acc * cf * st;
    a[PVX][PTHETA] = acc * sf * ct;
    a[PVY][PPHI] = -acc * sf * st;
    a[PVY][PTHETA] = acc * cf * ct;
    a[PVZ][PTHETA] = -acc * st;
    a[PDPHI][PDTHETA] = kx * o->dpsi - JR / IX * w;
    a[PDPHI][PDPSI] = kx * o->dtheta;
    a[PDTHETA][PDPHI] = ky * o->dpsi + JR / IY * w;
    a[PDTHETA][PDPSI] = ky * o->dphi;
    a[PDPSI][PDPHI] = kz * o->dtheta;
    a[PDPSI][PDTHETA] = kz * o->dphi;

    /* B for (U1, U2, U3, U4, w). */
    double bu[NX][NU_MAX];
    memset(bu, 0, sizeof bu);
    bu[PVX][0] = sf * st / M;
    bu[PVY][0] = cf * st / M;
    bu[PVZ][0] = ct / M;
    bu[PDPHI][1] = 1 / IX;
    bu[PDTHETA][2] = 1 / IY;
    bu[PDPSI][3] = 1 / IZ;
    bu[PDPHI][4] = -JR / IX * o->dtheta;
    bu[PDTHETA][4] = JR / IY * o->dphi;
    if (u_inputs) {
        memcpy(b, bu, sizeof bu);
        return;
    }
    for (int i = 0; i < 4; i++) {
        const double om = o->w[i];
        const double du[5] = {2 * BT * om, 2 * L * BT * om * fr[i].sy, -2 * L * BT * om * fr[i].sx,
                              -2 * DQ * om * fr[i].spin, (double)fr[i].spin};
        for (int r = 0; r < NX; r++) {
            double s = 0;
            for (int k = 0; k < 5; k++)
                s += bu[r][k] * du[k];
            b[r][i] = s;
        }
    }
}

/* Entry by entry: expected 0 -> got exactly 0; else |got - want| <= rel |want|. */
static void check_matrix(const char *what, size_t rows, size_t cols, const double *got, size_t ldg,
                         const double *want, size_t ldw, double rel)
{
    size_t bad = 0;
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < cols; j++) {
            const double g = got[i * ldg + j], w = want[i * ldw + j];
            const bool ok = w == 0 ? g == 0 : fabs(g - w) <= rel * fabs(w);
            if (!ok && bad++ < 8)
                fprintf(stderr, "  %s[%zu][%zu] = %.17g, want %.17g\n", what, i, j, g, w);
        }
    if (bad != 0)
        fprintf(stderr, "  %s: %zu entries off\n", what, bad);
    QS_CHECK_INT(bad, 0);
}

/* |got - want| <= rel max(|want|, 1) everywhere (numeric Jacobians: zeros come out as
   round-off). */
static void check_matrix_abs(const char *what, size_t rows, size_t cols, const double *got,
                             size_t ldg, const double *want, size_t ldw, double rel)
{
    size_t bad = 0;
    double worst = 0;
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < cols; j++) {
            const double g = got[i * ldg + j], w = want[i * ldw + j];
            const double d = fabs(g - w) / fmax(fabs(w), 1.0);
            worst = fmax(worst, d);
            if (!(d <= rel) && bad++ < 8)
                fprintf(stderr, "  %s[%zu][%zu] = %.17g, want %.17g\n", what, i, j, g, w);
        }
    printf("  %s: max relative difference %.3g (allowed %.3g)\n", what, worst, rel);
    QS_CHECK_INT(bad, 0);
}

/* ---- the cases ---- */

static void test_csv_hover(void)
{
    const double om = hover_speed();
    const op_point hover = {0, 0, 0, 0, 0, {om, om, om, om}};
    double a[NX][NX], b[NX][NU_MAX];

    /* Omega inputs. Non-zeros of A at hover (paper-notes): the six kinematic 1's and
       A[vy][theta] = U10/M = 4 b Omega^2 / M (= g at the exact trim). */
    lin_csv c = run_lin_csv(ARGS("lin", "--format", "csv"), 4);
    paper_jacobians(&hover, frame_paper, false, a, b);
    QS_CHECK_REL(a[PVY][PTHETA], 4 * BT * om * om / M, 1e-15);
    QS_CHECK_REL(a[PVY][PTHETA], G, 1e-14);
    if (c.ok) {
        QS_CHECK_REL(c.a[PVY][PTHETA], 4 * BT * om * om / M, tol(1e-12, 1e-6));
        /* The six 1's in eq. (19) order and nothing else: set those to zero, all must be 0. */
        const int ones[6][2] = {{PX, PVX},     {PY, PVY},         {PZ, PVZ},
                                {PPHI, PDPHI}, {PTHETA, PDTHETA}, {PPSI, PDPSI}};
        for (int k = 0; k < 6; k++)
            QS_CHECK(c.a[ones[k][0]][ones[k][1]] == 1.0);
        size_t nonzero = 0;
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < NX; j++)
                nonzero += c.a[i][j] != 0;
        QS_CHECK_INT(nonzero, 7);
        check_matrix("A hover", NX, NX, &c.a[0][0], NX, &a[0][0], NX, tol(1e-12, 1e-6));

        /* B: [vz][i] = 2 b Omega/M, [dphi][i] = +-2 l b Omega/Ix (+,+,-,-),
           [dtheta][i] = +-2 l b Omega/Iy (-,+,+,-), [dpsi][i] = +-2 d Omega/Iz (-,+,-,+). */
        const double bz = 2 * BT * om / M, bp = 2 * L * BT * om / IX, bq = 2 * L * BT * om / IY,
                     br = 2 * DQ * om / IZ;
        const double s2[4] = {1, 1, -1, -1}, s3[4] = {-1, 1, 1, -1}, s4[4] = {-1, 1, -1, 1};
        for (int i = 0; i < 4; i++) {
            QS_CHECK_REL(c.b[PVZ][i], bz, tol(1e-12, 1e-6));
            QS_CHECK_REL(c.b[PDPHI][i], s2[i] * bp, tol(1e-12, 1e-6));
            QS_CHECK_REL(c.b[PDTHETA][i], s3[i] * bq, tol(1e-12, 1e-6));
            QS_CHECK_REL(c.b[PDPSI][i], s4[i] * br, tol(1e-12, 1e-6));
        }
        check_matrix("B hover omega", NX, 4, &c.b[0][0], NU_MAX, &b[0][0], NU_MAX,
                     tol(1e-12, 1e-6));
        /* Every eigenvalue exactly 0 (A is nilpotent: a permuted strictly triangular matrix). */
        size_t nz = 0;
        for (int i = 0; i < NX; i++)
            nz += c.eig[i][0] != 0 || c.eig[i][1] != 0;
        QS_CHECK_INT(nz, 0);
    }

    /* --inputs u: 1/M at [vz][U1], 1/Ix at [dphi][U2], 1/Iy at [dtheta][U3], 1/Iz at
       [dpsi][U4]; the w column is -(Jr/Ix) dtheta, (Jr/Iy) dphi: 0 at rest. A the same. */
    c = run_lin_csv(ARGS("lin", "--format", "csv", "--inputs", "u"), 5);
    paper_jacobians(&hover, frame_paper, true, a, b);
    if (c.ok) {
        QS_CHECK_REL(c.b[PVZ][0], 1 / M, tol(1e-14, 1e-7));
        QS_CHECK_REL(c.b[PDPHI][1], 1 / IX, tol(1e-14, 1e-7));
        QS_CHECK_REL(c.b[PDTHETA][2], 1 / IY, tol(1e-14, 1e-7));
        QS_CHECK_REL(c.b[PDPSI][3], 1 / IZ, tol(1e-14, 1e-7));
        check_matrix("B hover u", NX, 5, &c.b[0][0], NU_MAX, &b[0][0], NU_MAX, tol(1e-14, 1e-7));
        check_matrix("A hover (u)", NX, NX, &c.a[0][0], NX, &a[0][0], NX, tol(1e-12, 1e-6));
        size_t nz = 0;
        for (int i = 0; i < NX; i++)
            nz += c.eig[i][0] != 0 || c.eig[i][1] != 0;
        QS_CHECK_INT(nz, 0);
    }

    /* A 4-column B has no 5th field; a 5-column B parsed as 4 is malformed (strictness of
       the parser itself). */
    result r = run_q(ARGS("lin", "--format", "csv", "--inputs", "u"));
    QS_CHECK(!parse_lin_csv(r.out, 4).ok);
    result_free(&r);

    /* The other rotor numberings: the same vehicle, B's columns follow the rotor table. */
    static const struct {
        const char *name;
        const rotor_signs *fr;
    } frames[] = {{"paper", frame_paper}, {"betaflight-quadx", frame_bf}, {"px4-quadx", frame_px4}};
    for (size_t k = 0; k < sizeof frames / sizeof frames[0]; k++) {
        c = run_lin_csv(ARGS("lin", "--format", "csv", "--frame", frames[k].name), 4);
        paper_jacobians(&hover, frames[k].fr, false, a, b);
        if (c.ok) {
            check_matrix("A frame", NX, NX, &c.a[0][0], NX, &a[0][0], NX, tol(1e-12, 1e-6));
            check_matrix("B frame", NX, 4, &c.b[0][0], NU_MAX, &b[0][0], NU_MAX, tol(1e-12, 1e-6));
        }
    }
}

/*
 * Paper model at hover, by hand. A's non-zeros: x<-vx, y<-vy, z<-vz, phi<-dphi,
 * theta<-dtheta, psi<-dpsi (1) and vy<-theta (U10/M): seven entries in distinct rows and
 * distinct columns, so rank A = 7 and the geometric multiplicity of the (only) eigenvalue 0
 * is 12 - 7 = 5. Chains (each arrow: A maps the right state onto the left one):
 *   x <- vx, z <- vz, phi <- dphi, psi <- dpsi      (length 2 each)
 *   y <- vy <- theta <- dtheta                      (length 4)
 * 2 + 2 + 2 + 2 + 4 = 12, five chains, the longest 4: the free response grows like t^3
 * (polynomial growth of order 3). Controllability (omega or u inputs; the mixer is
 * invertible, so both span vz, dphi, dtheta, dpsi): z, vz via U1; phi, dphi via U2;
 * theta, dtheta and through them vy, y via U3; psi, dpsi via U4: 10. x and vx: no entry
 * of A leads to them, rank 10 of 12.
 */
static void test_text_hover(void)
{
    const double om = hover_speed();
    result r = run_text(ARGS("lin"));
    check_whole_line(r.out,
                     "quadsim lin: paper model, paper-table1, its own rotor numbering, analytic Jacobians");
    check_one_line(r.out, "rotor speeds (rad/s): ");
    const char *rs = find_line(r.out, "rotor speeds (rad/s): ");
    if (rs != NULL) {
        double w[4];
        const int n =
            sscanf(rs, "rotor speeds (rad/s): %lf %lf %lf %lf", &w[0], &w[1], &w[2], &w[3]);
        QS_CHECK_INT(n, 4);
        for (int i = 0; i < n; i++)
            QS_CHECK_REL(w[i], om, tol(1e-8, 1e-6)); /* printed %.9g */
        const char *nl = strchr(rs, '\n');
        const char *ht = strstr(rs, "(hover trim");
        QS_CHECK(ht != NULL && nl != NULL && ht < nl);
    }
    check_one_line(r.out, "equilibrium: yes");
    QS_CHECK(find_line(r.out, "equilibrium: no") == NULL);
    check_one_line(r.out, "check: central differences agree with the analytic A to ");
    const double da = number_after(r.out, "check: central", "analytic A to ");
    const double db = number_after(r.out, "check: central", ", B to ");
    printf("  hover check line: A to %.3g, B to %.3g\n", da, db);
    QS_CHECK(da >= 0 && da < tol(1e-6, 1e-2));
    QS_CHECK(db >= 0 && db < tol(1e-6, 1e-2));

    check_single_zero_group(r.out, 12, 5, 4);
    check_one_line(r.out, "stability: ");
    check_one_line(r.out, "stability: unstable: polynomial growth of order 3");
    check_whole_line(r.out, "controllability: rank 10 of 12 (not controllable)");
    /* The A table's vy row carries U10/M in column theta (%11.5g: 9.8066 at the exact trim). */
    const char *vy = find_line(r.out, "vy      ");
    QS_CHECK(vy != NULL);
    if (vy != NULL) {
        double row[NX];
        const int n = sscanf(vy + 8, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &row[0],
                             &row[1], &row[2], &row[3], &row[4], &row[5], &row[6], &row[7], &row[8],
                             &row[9], &row[10], &row[11]);
        QS_CHECK_INT(n, NX);
        if (n == NX)
            QS_CHECK_REL(row[PTHETA], 4 * BT * om * om / M, 1e-4);
    }
    result_free(&r);

    /* The same structure with (U, w) inputs: rank 10 as well. */
    r = run_text(ARGS("lin", "--inputs", "u"));
    check_whole_line(r.out, "controllability: rank 10 of 12 (not controllable)");
    check_one_line(r.out, "stability: unstable: polynomial growth of order 3");
    result_free(&r);
}

/*
 * Rigid body at hover, by hand (states x y z vx vy vz ex ey ez p q r; level, w_b = 0,
 * equal rotors so the rotor momentum w = 0). Thrust along body z: dvx/dt = +g ey,
 * dvy/dt = -g ex (a rotation ex about body x tilts the thrust towards -y); de/dt = w_b;
 * dw_b/dt depends on the inputs only (omega x I omega and the gyroscopic terms are
 * quadratic or vanish with w). Chains for the eigenvalue 0:
 *   x <- vx <- ey <- q,  y <- vy <- ex <- p   (length 4)
 *   z <- vz,  ez <- r                          (length 2)
 * four chains (geometric 4), the longest 4: polynomial growth of order 3. Every chain's
 * end (q, p, vz, r) is driven by an input (U3, U2, U1, U4): rank 12 of 12.
 */
static void test_rigid_hover(void)
{
    const double om = hover_speed();
    result r = run_text(ARGS("lin", "--model", "rigid", "--preset", "paper-table1"));
    check_whole_line(r.out,
                     "quadsim lin: rigid model, paper-table1, its own rotor numbering, numeric Jacobians");
    QS_CHECK(find_line(r.out, "check: ") == NULL); /* the check is the analytic run's */
    check_one_line(r.out, "equilibrium: yes");
    check_single_zero_group(r.out, 12, 4, 4);
    check_one_line(r.out, "stability: unstable: polynomial growth of order 3");
    check_whole_line(r.out, "controllability: rank 12 of 12 (controllable)");
    result_free(&r);

    /* The CSV: A and B against the structure above (numeric: to the step's round-off). */
    lin_csv c = run_lin_csv(
        ARGS("lin", "--model", "rigid", "--preset", "paper-table1", "--format", "csv"), 4);
    if (c.ok) {
        double a[NX][NX] = {{0}}, b[NX][NU_MAX] = {{0}};
        a[RX][RVX] = a[RY][RVY] = a[RZ][RVZ] = 1;
        a[REX][RP] = a[REY][RQ] = a[REZ][RR] = 1;
        a[RVX][REY] = G;
        a[RVY][REX] = -G;
        const double s2[4] = {1, 1, -1, -1}, s3[4] = {-1, 1, 1, -1}, s4[4] = {-1, 1, -1, 1};
        for (int i = 0; i < 4; i++) {
            b[RVZ][i] = 2 * BT * om / M;
            b[RP][i] = s2[i] * 2 * L * BT * om / IX;
            b[RQ][i] = s3[i] * 2 * L * BT * om / IY;
            b[RR][i] = s4[i] * 2 * DQ * om / IZ;
        }
        check_matrix_abs("rigid A hover", NX, NX, &c.a[0][0], NX, &a[0][0], NX, tol(1e-7, 1e-3));
        /* B's entries are small (yaw 5e-5): relative to each entry, zeros absolutely. */
        size_t bad = 0;
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < 4; j++) {
                const double w = b[i][j], g = c.b[i][j];
                const bool ok =
                    w == 0 ? fabs(g) <= tol(1e-12, 1e-6) : fabs(g - w) <= tol(1e-7, 1e-3) * fabs(w);
                if (!ok)
                    fprintf(stderr, "  rigid B[%d][%d] = %.17g, want %.17g\n", i, j, g, w);
                bad += !ok;
            }
        QS_CHECK_INT(bad, 0);
        size_t off = 0;
        for (int i = 0; i < NX; i++)
            off += !(fabs(c.eig[i][0]) <= tol(1e-3, 1e-1) && fabs(c.eig[i][1]) <= tol(1e-3, 1e-1));
        QS_CHECK_INT(off, 0);
    }
}

/*
 * The rigid model without --preset: x500. The same structure as test_rigid_hover at x500's
 * hover speed sqrt(M g / (4 b)) = 769.43 rad/s, with its inertia and its rotor table (PX4
 * numbering, frame_px4): dvz/dWi = 2 b W / M, dp/dWi = 2 b W y_i / Ix, dq/dWi = -2 b W x_i
 * / Iy, dr/dWi = -2 d W spin_i / Iz (the roll, pitch and yaw of qs/mixer.h's U2, U3, U4).
 */
static void test_rigid_default(void)
{
    const double om = sqrt(X500_M * G / (4.0 * X500_BT));
    /* The structure of the drag-free body (rotor drag off): the rotor drag's entries are
       checked on the default below. */
    result r = run_text(ARGS("lin", "--model", "rigid", "--params", p_nodrag));
    QS_CHECK(strncmp(r.out, "quadsim lin: rigid model, ", 26) == 0);
    const char *sp = find_line(r.out, "rotor speeds (rad/s): ");
    QS_CHECK(sp != NULL);
    if (sp != NULL) {
        const char *q = sp + strlen("rotor speeds (rad/s): ");
        for (int i = 0; i < 4; i++) {
            char *end;
            const double w = strtod(q, &end);
            QS_CHECK(end != q);
            QS_CHECK_REL(w, om, tol(1e-8, 1e-6)); /* %.9g; float: the trim's round-off */
            q = end;
        }
    }
    check_one_line(r.out, "equilibrium: yes");
    check_single_zero_group(r.out, 12, 4, 4);
    check_one_line(r.out, "stability: unstable: polynomial growth of order 3");
    check_whole_line(r.out, "controllability: rank 12 of 12 (controllable)");
    result_free(&r);

    lin_csv c = run_lin_csv(ARGS("lin", "--model", "rigid", "--format", "csv"), 4);
    if (c.ok) {
        double a[NX][NX] = {{0}}, b[NX][NU_MAX] = {{0}};
        a[RX][RVX] = a[RY][RVY] = a[RZ][RVZ] = 1;
        a[REX][RP] = a[REY][RQ] = a[REZ][RR] = 1;
        a[RVX][REY] = G;
        a[RVY][REX] = -G;
        /*
         * x500's rotor drag (c = 8.06428e-5 N s^2/m, hubs zr = 0.0581309 m above the centre
         * of mass, Omega at hover): F = -c Omega sum_i P (v + w x r_i), linear at hover:
         * F_x = -4 c Omega (vx + q zr), F_y = -4 c Omega (vy - p zr); its moments at the
         * hubs tau_x = -zr F_y, tau_y = zr F_x, tau_z = -c Omega r sum (x_i^2 + y_i^2).
         */
        const double k = 4.0 * X500_CR * om, zr = X500_ZR;
        a[RVX][RVX] = -k / X500_M;
        a[RVX][RQ] = -k * zr / X500_M;
        a[RVY][RVY] = -k / X500_M;
        a[RVY][RP] = k * zr / X500_M;
        a[RP][RVY] = k * zr / X500_IX;
        a[RP][RP] = -k * zr * zr / X500_IX;
        a[RQ][RVX] = -k * zr / X500_IY;
        a[RQ][RQ] = -k * zr * zr / X500_IY;
        a[RR][RR] = -k * 2.0 * X500_L * X500_L / X500_IZ;
        for (int i = 0; i < 4; i++) {
            const rotor_signs *f = &frame_px4[i];
            b[RVZ][i] = 2 * X500_BT * om / X500_M;
            b[RP][i] = f->sy * 2 * X500_L * X500_BT * om / X500_IX;
            b[RQ][i] = -f->sx * 2 * X500_L * X500_BT * om / X500_IY;
            b[RR][i] = -f->spin * 2 * X500_DQ * om / X500_IZ;
        }
        check_matrix_abs("x500 A hover", NX, NX, &c.a[0][0], NX, &a[0][0], NX, tol(1e-7, 1e-3));
        size_t bad = 0;
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < 4; j++) {
                const double w = b[i][j], g = c.b[i][j];
                const bool ok =
                    w == 0 ? fabs(g) <= tol(1e-12, 1e-6) : fabs(g - w) <= tol(1e-7, 1e-3) * fabs(w);
                if (!ok)
                    fprintf(stderr, "  x500 B[%d][%d] = %.17g, want %.17g\n", i, j, g, w);
                bad += !ok;
            }
        QS_CHECK_INT(bad, 0);
    }
    /* ...the same bytes as with --preset x500. */
    result d = run_q(ARGS("lin", "--model", "rigid", "--format", "csv"));
    result x = run_q(ARGS("lin", "--model", "rigid", "--preset", "x500", "--format", "csv"));
    QS_CHECK(d.status == 0 && x.status == 0 && d.out_len > 0 && d.out_len == x.out_len &&
             memcmp(d.out, x.out, d.out_len) == 0);
    result_free(&d);
    result_free(&x);
    /* The text names the vehicle it linearised, and a file over it, and the numbering. */
    result t = run_text(ARGS("lin", "--model", "rigid"));
    check_whole_line(t.out, "quadsim lin: rigid model, x500, its own rotor numbering, numeric Jacobians");
    result_free(&t);
    t = run_text(ARGS("lin", "--model", "rigid", "--params", p_drag, "--frame", "betaflight-quadx"));
    char want[600];
    snprintf(want, sizeof want, "quadsim lin: rigid model, x500 + %s, frame betaflight-quadx, "
             "numeric Jacobians", p_drag);
    check_whole_line(t.out, want);
    result_free(&t);
}

/*
 * Away from hover: the brief's point and one with every rate non-zero. The whole A and B
 * (omega and u inputs) against paper_jacobians, and the numeric Jacobians against them.
 */
static void test_off_hover(void)
{
    static const struct {
        const char *ic, *omega;
        op_point o;
    } pts[] = {
        {"theta=0.3,phi=0.2,dpsi=0.5",
         "800,820,790,815",
         {0.2, 0.3, 0, 0, 0.5, {800, 820, 790, 815}}},
        {"phi=-0.4,theta=0.25,dphi=0.3,dtheta=-0.7,psi=0.5,dpsi=1.1,vx=2,z=-3",
         "850,780,900,760",
         {-0.4, 0.25, 0.3, -0.7, 1.1, {850, 780, 900, 760}}},
    };
    for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        const op_point *o = &pts[k].o;
        double a[NX][NX], b[NX][NU_MAX];
        paper_jacobians(o, frame_paper, false, a, b);
        lin_csv c = run_lin_csv(
            ARGS("lin", "--format", "csv", "--ic", pts[k].ic, "--omega", pts[k].omega), 4);
        if (c.ok) {
            /* A few entries spelled out (a = U1/M, w = O1 - O2 + O3 - O4). */
            double sw2 = 0;
            for (int i = 0; i < 4; i++)
                sw2 += o->w[i] * o->w[i];
            const double acc = BT * sw2 / M;
            const double w = o->w[0] - o->w[1] + o->w[2] - o->w[3];
            const double e = tol(1e-12, 1e-5);
            QS_CHECK_REL(c.a[PVX][PPHI], acc * cos(o->phi) * sin(o->theta), e);
            QS_CHECK_REL(c.a[PVY][PTHETA], acc * cos(o->phi) * cos(o->theta), e);
            QS_CHECK_REL(c.a[PVZ][PTHETA], -acc * sin(o->theta), e);
            QS_CHECK_REL(c.a[PDPHI][PDTHETA], (IY - IZ) / IX * o->dpsi - JR / IX * w, e);
            QS_CHECK_REL(c.a[PDTHETA][PDPHI], (IZ - IX) / IY * o->dpsi + JR / IY * w, e);
            check_matrix("A off hover", NX, NX, &c.a[0][0], NX, &a[0][0], NX, e);
            check_matrix("B off hover omega", NX, 4, &c.b[0][0], NU_MAX, &b[0][0], NU_MAX,
                         tol(1e-12, 1e-5));
        }
        lin_csv cu = run_lin_csv(ARGS("lin", "--format", "csv", "--inputs", "u", "--ic", pts[k].ic,
                                      "--omega", pts[k].omega),
                                 5);
        paper_jacobians(o, frame_paper, true, a, b);
        if (cu.ok) {
            check_matrix("A off hover (u)", NX, NX, &cu.a[0][0], NX, &a[0][0], NX,
                         tol(1e-12, 1e-5));
            check_matrix("B off hover u", NX, 5, &cu.b[0][0], NU_MAX, &b[0][0], NU_MAX,
                         tol(1e-12, 1e-5));
        }

        /* Item 4: central differences against the analytic A. */
        lin_csv cn = run_lin_csv(ARGS("lin", "--format", "csv", "--jacobian", "numeric", "--ic",
                                      pts[k].ic, "--omega", pts[k].omega),
                                 4);
        if (cn.ok && c.ok)
            check_matrix_abs("numeric A off hover", NX, NX, &cn.a[0][0], NX, &a[0][0], NX,
                             tol(1e-7, 1e-3));

        /* Text: not an equilibrium; the check line small. */
        result r = run_text(ARGS("lin", "--ic", pts[k].ic, "--omega", pts[k].omega));
        check_one_line(r.out, "equilibrium: no");
        QS_CHECK(find_line(r.out, "equilibrium: yes") == NULL);
        const double da = number_after(r.out, "check: central", "analytic A to ");
        QS_CHECK(da >= 0 && da < tol(1e-6, 1e-2));
        const char *rs = find_line(r.out, "rotor speeds (rad/s): ");
        if (rs != NULL) { /* given speeds: no trim note on that line */
            const char *ht = strstr(rs, "hover trim"), *nl = strchr(rs, '\n');
            QS_CHECK(ht == NULL || (nl != NULL && ht > nl));
        }
        QS_CHECK(rs != NULL);
        if (k == 0) {
            /* max |f0|: f0 = (vx, ddx, vy, ddy, vz, ddz, dphi, ddphi, dtheta, ddtheta, dpsi,
               ddpsi) with the rates 0 but dpsi = 0.5; ddy = a cos(phi) sin(theta) is the
               largest (about 2.81). */
            double sw2 = 0;
            const double *W = o->w;
            for (int i = 0; i < 4; i++)
                sw2 += W[i] * W[i];
            const double acc = BT * sw2 / M;
            const double w2[4] = {W[0] * W[0], W[1] * W[1], W[2] * W[2], W[3] * W[3]};
            const double f0[] = {
                acc * sin(o->phi) * sin(o->theta),
                acc * cos(o->phi) * sin(o->theta),
                acc * cos(o->theta) - G,
                L * BT * (w2[0] + w2[1] - w2[2] - w2[3]) / IX,
                L * BT * (-w2[0] + w2[1] + w2[2] - w2[3]) / IY,
                DQ * (-w2[0] + w2[1] - w2[2] + w2[3]) / IZ,
                o->dpsi,
            };
            double fmaxv = 0;
            for (size_t i = 0; i < sizeof f0 / sizeof f0[0]; i++)
                fmaxv = fmax(fmaxv, fabs(f0[i]));
            const double got = number_after(r.out, "equilibrium: no", "max |f0| = ");
            printf("  max |f0| %.9g, by hand %.9g\n", got, fmaxv);
            QS_CHECK_REL(got, fmaxv, 1e-5); /* printed %.6g */
            check_whole_line(r.out, "operating point: x=0 vx=0 y=0 vy=0 z=0 vz=0 phi=0.2 dphi=0 "
                                    "theta=0.3 dtheta=0 psi=0 dpsi=0.5");
            check_whole_line(r.out, "rotor speeds (rad/s): 800 820 790 815");
        }
        result_free(&r);
    }
}

/* Item 4 at hover: the numeric A against the analytic one, and the verdict unchanged. */
static void test_numeric_hover(void)
{
    const double om = hover_speed();
    const op_point hover = {0, 0, 0, 0, 0, {om, om, om, om}};
    double a[NX][NX], b[NX][NU_MAX];
    paper_jacobians(&hover, frame_paper, false, a, b);
    lin_csv an = run_lin_csv(ARGS("lin", "--format", "csv"), 4);
    lin_csv nu = run_lin_csv(ARGS("lin", "--format", "csv", "--jacobian", "numeric"), 4);
    if (an.ok && nu.ok) {
        check_matrix_abs("numeric vs analytic A hover", NX, NX, &nu.a[0][0], NX, &an.a[0][0], NX,
                         tol(1e-7, 1e-3));
        check_matrix_abs("numeric A hover vs hand", NX, NX, &nu.a[0][0], NX, &a[0][0], NX,
                         tol(1e-7, 1e-3));
    }
    result r = run_text(ARGS("lin", "--jacobian", "numeric"));
    check_whole_line(r.out,
                     "quadsim lin: paper model, paper-table1, its own rotor numbering, numeric Jacobians");
    QS_CHECK(find_line(r.out, "check: ") == NULL);
    eig_row rows[NX];
    const size_t ng = parse_eig_table(r.out, rows);
    QS_CHECK_INT(ng, 1);
    if (ng == 1) {
        QS_CHECK_INT(rows[0].alg, 12);
        QS_CHECK_INT(rows[0].geom, 5);
        QS_CHECK_INT(rows[0].chain, 4);
    }
    check_one_line(r.out, "stability: unstable: polynomial growth of order 3");
    /* Same model, same point: the rank is 10 whichever way the Jacobian was computed. */
    check_whole_line(r.out, "controllability: rank 10 of 12 (not controllable)");
    result_free(&r);
}

/*
 * Other verdicts, by hand.
 *
 * (a) Rigid body at hover with linear drag c = (0.3, 0.4, 0.5) N s/m and rotational damping
 * k = (0.05, 0.07, 2) N m s (drag.params). Level attitude, v = 0, w_b = 0:
 *   x' = vx, y' = vy, z' = vz
 *   vx' = -cx/M vx + g ey, vy' = -cy/M vy - g ex, vz' = -cz/M vz
 *   ex' = p, ey' = q, ez' = r
 *   p' = -kx/Ix p, q' = -ky/Iy q, r' = -kz/Iz r
 * (drag's derivative in the attitude is proportional to v = 0). Eigenvalues: -cx/M, -cy/M,
 * -cz/M, -kx/Ix, -ky/Iy, -kz/Iz (distinct, simple) and 0 six times. ker A: vx = vy = vz = 0,
 * then ex = ey = 0 (from vx', vy'), p = q = r = 0: span{x, y, z, ez}, geometric 4.
 * ker A^2 adds ey + (g M/cx) vx and ex - (g M/cy) vy (A maps them onto multiples of x, y):
 * dimension 6 = the algebraic multiplicity, so the chains are 2, 2, 1, 1: longest 2,
 * polynomial growth of order 1 (a constant tilt drives the position at terminal speed).
 * Controllability: the cascade q -> ey -> vx -> x etc. is unchanged by the diagonal terms:
 * rank 12.
 *
 * (b) The same without gravity and with the rotors stopped (drag_g0.params, --omega 0):
 * U1 = 0 removes the g ey, -g ex couplings; A is block triangular with zero position and
 * attitude columns, so ker A = span{x, y, z, ex, ey, ez} (dimension 6 = algebraic): the
 * zero eigenvalue is not defective, the rest decay: marginally stable. f0 = 0 exactly
 * (nothing moves, no force), and B = 0 (every rotor term is b W^2, d W^2 or Jr W times a
 * rate: derivative 0 at W = 0): rank 0.
 *
 * (c) The paper model without gravity, rotors stopped (g0.params, --omega 0): a = 0, w = 0,
 * rates 0: A is the six kinematic 1's only: geometric 6, chains of 2: polynomial order 1.
 * Omega inputs: B = 0, rank 0. (U, w) inputs: U1..U4 drive vz, dphi, dtheta, dpsi and so
 * z, phi, theta, psi; x, vx, y, vy are unreachable (no tilt coupling at a = 0): rank 8.
 * Without --omega it has no hover trim: U1 = M g = 0 needs W_i = 0, which qs/trim.h
 * rejects (W_i <= 0).
 */
static void test_verdicts(void)
{
    const double decay[6] = {0.3 / M, 0.4 / M, 0.5 / M, 0.05 / IX, 0.07 / IY, 2.0 / IZ};

    /* (a), on paper-table1 with drag.params over it */
    result r =
        run_text(ARGS("lin", "--model", "rigid", "--preset", "paper-table1", "--params", p_drag));
    eig_row rows[NX];
    size_t ng = parse_eig_table(r.out, rows);
    QS_CHECK_INT(ng, 7);
    if (ng == 7) {
        size_t zero = 0, matched = 0;
        for (size_t i = 0; i < ng; i++) {
            if (strcmp(rows[i].lambda, "0") == 0) {
                zero++;
                QS_CHECK_INT(rows[i].alg, 6);
                QS_CHECK_INT(rows[i].geom, 4);
                QS_CHECK_INT(rows[i].chain, 2);
                continue;
            }
            for (int k = 0; k < 6; k++)
                if (fabs(rows[i].re + decay[k]) <= 1e-5 * decay[k]) {
                    matched++;
                    QS_CHECK(rows[i].alg == 1 && rows[i].geom == 1 && rows[i].chain == 1);
                }
        }
        QS_CHECK_INT(zero, 1);
        QS_CHECK_INT(matched, 6);
    }
    check_one_line(r.out, "stability: unstable: polynomial growth of order 1 ");
    check_whole_line(r.out, "controllability: rank 12 of 12 (controllable)");
    result_free(&r);

    lin_csv c = run_lin_csv(ARGS("lin", "--model", "rigid", "--preset", "paper-table1", "--params",
                                 p_drag, "--format", "csv"),
                            4);
    if (c.ok) {
        QS_CHECK_REL(c.a[RVX][RVX], -0.3 / M, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RVY][RVY], -0.4 / M, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RVZ][RVZ], -0.5 / M, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RP][RP], -0.05 / IX, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RQ][RQ], -0.07 / IY, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RR][RR], -2.0 / IZ, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RVX][REY], G, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RVY][REX], -G, tol(1e-7, 1e-3));
        /* Each decay rate once among the eigenvalues, six near 0, all real. */
        size_t matched = 0, near0 = 0, complex = 0;
        for (int i = 0; i < NX; i++) {
            complex += c.eig[i][1] != 0;
            near0 += fabs(c.eig[i][0]) <= 1e-3;
            for (int k = 0; k < 6; k++)
                matched += fabs(c.eig[i][0] + decay[k]) <= tol(1e-7, 1e-3) * decay[k];
        }
        QS_CHECK_INT(matched, 6);
        QS_CHECK_INT(near0, 6);
        QS_CHECK_INT(complex, 0);
    }

    /* (b), on paper-table1 as (a) */
    r = run_text(ARGS("lin", "--model", "rigid", "--preset", "paper-table1", "--params", p_drag_g0,
                      "--omega", "0,0,0,0"));
    check_whole_line(r.out, "equilibrium: yes (f0 = 0)");
    ng = parse_eig_table(r.out, rows);
    QS_CHECK_INT(ng, 7);
    if (ng == 7) {
        size_t zero = 0;
        for (size_t i = 0; i < ng; i++)
            if (strcmp(rows[i].lambda, "0") == 0) {
                zero++;
                QS_CHECK_INT(rows[i].alg, 6);
                QS_CHECK_INT(rows[i].geom, 6);
                QS_CHECK_INT(rows[i].chain, 1);
            }
        QS_CHECK_INT(zero, 1);
    }
    check_one_line(r.out, "stability: marginally stable");
    check_whole_line(r.out, "controllability: rank 0 of 12 (not controllable)");
    result_free(&r);

    /* (c) */
    r = run_text(ARGS("lin", "--params", p_g0, "--omega", "0,0,0,0"));
    check_whole_line(r.out, "equilibrium: yes (f0 = 0)");
    ng = parse_eig_table(r.out, rows);
    QS_CHECK_INT(ng, 1);
    if (ng == 1) {
        QS_CHECK_STREQ(rows[0].lambda, "0");
        QS_CHECK_INT(rows[0].alg, 12);
        QS_CHECK_INT(rows[0].geom, 6);
        QS_CHECK_INT(rows[0].chain, 2);
    }
    check_one_line(r.out, "stability: unstable: polynomial growth of order 1 ");
    check_whole_line(r.out, "controllability: rank 0 of 12 (not controllable)");
    result_free(&r);
    r = run_text(ARGS("lin", "--params", p_g0, "--omega", "0,0,0,0", "--inputs", "u"));
    check_whole_line(r.out, "controllability: rank 8 of 12 (not controllable)");
    result_free(&r);
    ERR(ARGS("lin", "--params", p_g0), "no hover trim");
}

/*
 * --params over --preset: drag.params on x500 (named, or as the rigid model's default) is
 * (a) of test_verdicts with x500's mass and inertia: the file's drag and damping, the
 * preset's everything else. Decay rates -c/M and -k/I on the diagonal, each once among the
 * eigenvalues.
 */
static void test_params_over_preset(void)
{
    const double decay[6] = {0.3 / X500_M,   0.4 / X500_M,   0.5 / X500_M,
                             0.05 / X500_IX, 0.07 / X500_IY, 2.0 / X500_IZ};
    const int state[6] = {RVX, RVY, RVZ, RP, RQ, RR};
    lin_csv c = run_lin_csv(
        ARGS("lin", "--model", "rigid", "--preset", "x500", "--params", p_drag, "--format", "csv"),
        4);
    if (c.ok) {
        for (int k = 0; k < 6; k++)
            QS_CHECK_REL(c.a[state[k]][state[k]], -decay[k], tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RVX][REY], G, tol(1e-7, 1e-3));
        QS_CHECK_REL(c.a[RVY][REX], -G, tol(1e-7, 1e-3));
        size_t matched = 0;
        for (int i = 0; i < NX; i++)
            for (int k = 0; k < 6; k++)
                matched += fabs(c.eig[i][0] + decay[k]) <= tol(1e-7, 1e-3) * decay[k];
        QS_CHECK_INT(matched, 6);
    }
    result x = run_q(
        ARGS("lin", "--model", "rigid", "--preset", "x500", "--params", p_drag, "--format", "csv"));
    result d = run_q(ARGS("lin", "--model", "rigid", "--params", p_drag, "--format", "csv"));
    QS_CHECK(x.status == 0 && d.status == 0 && x.out_len > 0 && x.out_len == d.out_len &&
             memcmp(x.out, d.out, x.out_len) == 0);
    result_free(&x);
    result_free(&d);
}

static void test_errors(void)
{
    ERR(ARGS("lin", "--model", "bogus"), "unknown model", "bogus");
    ERR(ARGS("lin", "--model"), "--model", "needs a value");
    ERR(ARGS("lin", "--inputs", "bad"), "--inputs", "bad");
    ERR(ARGS("lin", "--format", "bad"), "--format", "bad");
    ERR(ARGS("lin", "--format", "csv", "--format", "text"), "--format", "twice");
    ERR(ARGS("lin", "--jacobian", "bad"), "--jacobian", "bad");
    ERR(ARGS("lin", "--model", "rigid", "--jacobian", "analytic"), "analytic", "rigid");
    ERR(ARGS("lin", "--omega", "800,800,800,800", "--hover"), "--omega", "--hover");
    ERR(ARGS("lin", "--hover", "--omega", "800,800,800,800"), "--omega", "--hover");
    ERR(ARGS("lin", "--omega", "800,800,800"), "--omega", "4", "3");
    ERR(ARGS("lin", "--omega", "800,800,800,800,800"), "--omega", "4", "5");
    ERR(ARGS("lin", "--omega", "800,-1,800,800"), "--omega", ">= 0");
    ERR(ARGS("lin", "--omega", "800,abc,800,800"), "--omega", "abc");
    ERR(ARGS("lin", "--omega", "inf,800,800,800"), "--omega", "inf");
    ERR(ARGS("lin", "--omega", "800,800,1145.5,800"), "--omega", "1145.5", "omega_max_rad_s");
    ERR(ARGS("lin", "--ic", "foo=1"), "--ic", "foo");
    ERR(ARGS("lin", "--ic", "p=0.1"), "--ic", "'p'"); /* a rigid state, not the paper's */
    ERR(ARGS("lin", "--ic", "omega1=800"), "--ic", "omega1", "--omega");
    ERR(ARGS("lin", "--model", "rigid", "--ic", "omega3=800"), "--ic", "omega3");
    ERR(ARGS("lin", "--ic", "theta=abc"), "--ic", "abc", "theta");
    ERR(ARGS("lin", "--ic", "theta=nan"), "--ic", "nan");
    ERR(ARGS("lin", "--ic", "theta"), "--ic", "theta");
    ERR(ARGS("lin", "--ic", "phi=0.1,phi=0.2"), "--ic", "phi", "twice");
    ERR(ARGS("lin", "--preset", "bogus"), "preset", "bogus");
    ERR(ARGS("lin", "--params", p_missing), p_missing);
    ERR(ARGS("lin", "--params", p_badkey), p_badkey);
    ERR(ARGS("lin", "--preset", "bogus", "--params", p_drag), "preset", "'bogus'", "x500");
    ERR(ARGS("lin", "--bogus"), "unknown option", "--bogus");
    ERR(ARGS("lin", "stray"), "stray");
    ERR(ARGS("lin", "--frame", "bad"), "frame", "bad");
    /* Iz = 3.086 > Ix + Iy: a warning, an error under --strict. */
    ERR(ARGS("lin", "--strict"), "izz_kg_m2");
    /* omega_max 700 < the hover speed 810. */
    ERR(ARGS("lin", "--params", p_lo), "no hover trim", "rotor 1 would need",
        "above omega_max_rad_s 700");
    ERR(ARGS("lin", "--params", p_g0, "--model", "rigid"), "no hover trim", "zero thrust");
    /* beyond the models' sin/cos range: refused, not linearised through NaN */
    ERR(ARGS("lin", "--ic", "phi=1e30"), "phi", "1e4 rad"); /* finite in float too */
    ERR(ARGS("lin", "--model", "rigid", "--ic", "psi=-2e4"), "psi", "1e4 rad");
    ERR(ARGS("lin", "--params", p_lo, "--omega", "750,600,600,600"), "750", "omega_max_rad_s");

    /* The edges that are fine: omega_max itself, and explicit speeds where hover is not. */
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g", OMEGA_MAX, OMEGA_MAX, OMEGA_MAX,
             OMEGA_MAX);
    lin_csv c = run_lin_csv(ARGS("lin", "--format", "csv", "--omega", buf), 4);
    if (c.ok) /* a = 4 b omega_max^2 / M at level */
        QS_CHECK_REL(c.a[PVY][PTHETA], 4 * BT * OMEGA_MAX * OMEGA_MAX / M, tol(1e-12, 1e-6));
    c = run_lin_csv(ARGS("lin", "--format", "csv", "--params", p_lo, "--omega", "600,600,600,600"),
                    4);
    if (c.ok)
        QS_CHECK_REL(c.a[PVY][PTHETA], 4 * BT * 600.0 * 600.0 / M, tol(1e-12, 1e-6));
}

/*
 * d = 0 (no yaw drag): the yaw row of the mix is zero and the trim takes the smallest W, by
 * symmetry the equal hover speed sqrt(M g / (4 b)). Then B's dpsi row is 0 too, so psi and
 * dpsi join x and vx among the states no input reaches: rank 12 - 4 = 8.
 */
static void test_no_yaw_drag(void)
{
    result r = run_q(ARGS("lin", "--params", p_d0));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    const char *sp = find_line(r.out, "rotor speeds (rad/s): ");
    QS_CHECK(sp != NULL);
    if (sp != NULL) {
        const double h = sqrt(M * G / (4 * BT));
        char *end;
        const char *q = sp + strlen("rotor speeds (rad/s): ");
        for (int i = 0; i < 4; i++) {
            const double w = strtod(q, &end);
            QS_CHECK(end != q);
            QS_CHECK_REL(w, h, 1e-8); /* printed with %.9g */
            q = end;
        }
    }
    check_whole_line(r.out, "controllability: rank 8 of 12 (not controllable)");
    result_free(&r);
}

static void test_help(void)
{
    static const char *const helps[] = {"--help", "-h"};
    for (size_t k = 0; k < 2; k++) {
        result r = run_q(ARGS("lin", helps[k]));
        QS_CHECK_INT(r.status, 0);
        QS_CHECK_INT(r.err_len, 0);
        QS_CHECK(strncmp(r.out, "usage: quadsim lin", 18) == 0);
        QS_CHECK(strstr(r.out, "--jacobian") != NULL && strstr(r.out, "--inputs") != NULL);
        result_free(&r);
    }
    /* --help wins over a bad option after it (the parser stops at it). */
    result r = run_q(ARGS("lin", "--help", "--model", "bogus"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(strncmp(r.out, "usage: quadsim lin", 18) == 0);
    result_free(&r);
}

static bool setup(void)
{
    if (!scratch_setup("cli_lin_XXXXXX"))
        return false;
    snprintf(p_lo, sizeof p_lo, "%s/lo.params", scratch);
    snprintf(p_drag, sizeof p_drag, "%s/drag.params", scratch);
    snprintf(p_nodrag, sizeof p_nodrag, "%s/nodrag.params", scratch);
    snprintf(p_g0, sizeof p_g0, "%s/g0.params", scratch);
    snprintf(p_drag_g0, sizeof p_drag_g0, "%s/drag_g0.params", scratch);
    snprintf(p_badkey, sizeof p_badkey, "%s/badkey.params", scratch);
    snprintf(p_missing, sizeof p_missing, "%s/no-such.params", scratch);
    snprintf(p_d0, sizeof p_d0, "%s/d0.params", scratch);
/* The linear drag and damping alone: x500's rotor drag (its Gazebo model's) off. */
#define DRAG                                                                                       \
    "drag_lin_x_n_s_m = 0.3\ndrag_lin_y_n_s_m = 0.4\ndrag_lin_z_n_s_m = 0.5\n"                     \
    "damp_rot_x_n_m_s = 0.05\ndamp_rot_y_n_m_s = 0.07\ndamp_rot_z_n_m_s = 2\n"                     \
    "rotor_drag_n_s2_m = 0\n"
    return write_str(p_lo, "omega_max_rad_s = 700\n") && write_str(p_drag, DRAG) &&
           write_str(p_nodrag, "rotor_drag_n_s2_m = 0\n") &&
           write_str(p_g0, "gravity_m_s2 = 0\n") &&
           write_str(p_drag_g0, DRAG "gravity_m_s2 = 0\n") &&
           write_str(p_badkey, "no_such_key = 1\n") &&
           write_str(p_d0, "drag_coeff_n_m_s2 = 0\n");
#undef DRAG
}

static void teardown(void)
{
    scratch_teardown(
        ARGS("lo.params", "drag.params", "g0.params", "drag_g0.params", "badkey.params",
             "d0.params"));
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cli_lin PATH_TO_QUADSIM\n");
        return 2;
    }
    quadsim = argv[1];
    QS_CHECK(access(quadsim, X_OK) == 0);
    if (!setup()) {
        QS_FAIL("setup of the scratch directory");
        return qs_test_finish("test_cli_lin");
    }
    probe_scalar();
    test_csv_hover();
    test_text_hover();
    test_rigid_hover();
    test_rigid_default();
    test_off_hover();
    test_numeric_hover();
    test_verdicts();
    test_params_over_preset();
    test_errors();
    test_no_yaw_drag();
    test_help();
    teardown();
    return qs_test_finish("test_cli_lin");
}
