/*
 * The quadsim command line, end to end: the binary (argv[1]) is spawned with posix_spawn,
 * its standard output and error captured in files, its exit status checked.
 *
 * Bad input: exit status 2, exactly one line on stderr naming the problem, nothing on
 * stdout, and for `run --out FILE` the file neither created nor touched (an existing file
 * keeps its bytes, inode and mtime; no FILE.tmp* left beside it).
 * Good input: the CSV format, row selection, reproducibility, %.17g round trip, the
 * parameter dump's round trip, help and version, and physics sanity through the CLI.
 *
 * Runs in a fresh directory made under the working directory, removed at the end.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "qs_test.h"

extern char **environ;

#define NCOLS 17
static const char csv_header[] =
    "t_s,x_m,vx_m_s,y_m,vy_m_s,z_m,vz_m_s,phi_rad,dphi_rad_s,theta_rad,dtheta_rad_s,psi_rad,"
    "dpsi_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s\n";
enum { COL_T = 0, COL_Z = 5, COL_VZ = 6, COL_PHI = 7, COL_OMEGA1 = 13 };

static const char *quadsim;
static bool scalar_float; /* quadsim --version says "scalar float": values are floats */

/* A double literal as the build's scalar holds it. */
static double sc(double v)
{
    return scalar_float ? (double)(float)v : v;
}
static char scratch[256];   /* our directory */
static char outdir[300];    /* where --out targets live (nothing else in it) */
static char cap_out[300], cap_err[300];

/* Paths used by the cases. */
static char p_missing[400], p_dir[400], p_bad[400], p_bad_line3[420], p_good[400];
static char p_target[400];  /* --out target */

#define ARGS(...) ((const char *const[]){ __VA_ARGS__, NULL })

typedef struct result {
    int status;   /* exit status, or -1 if it did not exit normally */
    char *out;    /* NUL-terminated */
    size_t out_len;
    char *err;
    size_t err_len;
} result;

static char *read_all(const char *path, size_t *len)
{
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    while (buf != NULL) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        cap *= 2;
        char *bigger = realloc(buf, cap + 1);
        if (bigger == NULL) {
            free(buf);
            buf = NULL;
        }
        buf = bigger;
    }
    fclose(f);
    if (buf != NULL) {
        buf[n] = '\0';
        *len = n;
    }
    return buf;
}

static bool write_all(const char *path, const char *text, size_t len)
{
    FILE *f = fopen(path, "wb");
    if (f == NULL)
        return false;
    bool ok = fwrite(text, 1, len, f) == len;
    return fclose(f) == 0 && ok;
}

/* Run quadsim with args (NULL-terminated, without argv[0]). */
static result run_q(const char *const *args)
{
    result r = { -1, NULL, 0, NULL, 0 };
    const char *argv[64];
    size_t n = 0;
    argv[n++] = quadsim;
    for (; args[n - 1] != NULL && n < 63; n++)
        argv[n] = args[n - 1];
    argv[n] = NULL;

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, cap_out, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&fa, 2, cap_err, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid;
    /* posix_spawn takes char *const[] but does not write the strings. */
    char *spawn_argv[64];
    for (size_t k = 0; k <= n; k++) {
        union {
            const char *c;
            char *m;
        } u = { argv[k] };
        spawn_argv[k] = u.m;
    }
    int rc = posix_spawn(&pid, quadsim, &fa, NULL, spawn_argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        fprintf(stderr, "posix_spawn %s: %s\n", quadsim, strerror(rc));
        QS_CHECK(rc == 0);
    } else {
        int st = 0;
        while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
        }
        r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
    r.out = read_all(cap_out, &r.out_len);
    r.err = read_all(cap_err, &r.err_len);
    if (r.out == NULL)
        r.out = calloc(1, 1);
    if (r.err == NULL)
        r.err = calloc(1, 1);
    return r;
}

static void result_free(result *r)
{
    free(r->out);
    free(r->err);
}

static void print_args(const char *const *args)
{
    fprintf(stderr, "  quadsim");
    for (size_t i = 0; args[i] != NULL; i++)
        fprintf(stderr, " %s", args[i]);
    fprintf(stderr, "\n");
}

static size_t count_char(const char *s, size_t len, char c)
{
    size_t n = 0;
    for (size_t i = 0; i < len; i++)
        n += s[i] == c;
    return n;
}

/* Exit status 2, nothing on stdout, exactly one line on stderr containing every sub. */
static void check_usage_error(const char *const *args, const result *r, const char *const *subs)
{
    bool ok = r->status == 2 && r->out_len == 0 && count_char(r->err, r->err_len, '\n') == 1 &&
              r->err_len > 1 && r->err[r->err_len - 1] == '\n' &&
              strncmp(r->err, "quadsim", 7) == 0;
    for (const char *const *s = subs; *s != NULL; s++)
        ok = ok && strstr(r->err, *s) != NULL;
    if (!ok) {
        print_args(args);
        fprintf(stderr, "  -> status %d, %zu bytes on stdout, stderr: \"%s\"\n", r->status,
                r->out_len, r->err);
    }
    QS_CHECK_INT(r->status, 2);
    QS_CHECK_INT(r->out_len, 0);
    QS_CHECK_INT(count_char(r->err, r->err_len, '\n'), 1);
    QS_CHECK(r->err_len > 1 && r->err[r->err_len - 1] == '\n');
    QS_CHECK(strncmp(r->err, "quadsim", 7) == 0);
    for (const char *const *s = subs; *s != NULL; s++) {
        if (strstr(r->err, *s) == NULL)
            fprintf(stderr, "  stderr lacks \"%s\"\n", *s);
        QS_CHECK(strstr(r->err, *s) != NULL);
    }
}

static void expect_error(const char *const *args, const char *const *subs)
{
    result r = run_q(args);
    check_usage_error(args, &r, subs);
    result_free(&r);
}

/* Entries of outdir whose name starts with the target's name + ".tmp". */
static int leftover_tmp_files(void)
{
    int n = 0;
    DIR *d = opendir(outdir);
    if (d == NULL)
        return -1;
    const char *base = strrchr(p_target, '/') + 1;
    char prefix[128];
    snprintf(prefix, sizeof prefix, "%s.tmp", base);
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    closedir(d);
    return n;
}

static const char precious[] = "precious content\n1,2,3\n";

/*
 * A bad `run` (args without "run"): plain, with --out to an absent file, and with --out to
 * an existing file. Every time the usage error, and the target untouched.
 */
static void expect_run_error(const char *const *args, const char *const *subs)
{
    const char *argv[64];
    size_t n = 0;
    argv[n++] = "run";
    for (size_t i = 0; args[i] != NULL && n < 60; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    expect_error(argv, subs);

    /* --out first, so a missing value at the end stays the last argument. */
    n = 0;
    argv[n++] = "run";
    argv[n++] = "--out";
    argv[n++] = p_target;
    for (size_t i = 0; args[i] != NULL && n < 60; i++)
        argv[n++] = args[i];
    argv[n] = NULL;

    /* (a) absent file: stays absent. */
    (void)unlink(p_target);
    expect_error(argv, subs);
    struct stat st;
    bool absent = stat(p_target, &st) != 0 && errno == ENOENT;
    if (!absent)
        print_args(argv);
    QS_CHECK(absent);
    QS_CHECK_INT(leftover_tmp_files(), 0);

    /* (b) existing file with known content and an old mtime: untouched. */
    QS_CHECK(write_all(p_target, precious, sizeof precious - 1));
    const struct timespec old[2] = { { 1000000000, 123456789 }, { 1000000000, 123456789 } };
    QS_CHECK(utimensat(AT_FDCWD, p_target, old, 0) == 0);
    struct stat before;
    QS_CHECK(stat(p_target, &before) == 0);
    expect_error(argv, subs);
    struct stat after;
    QS_CHECK(before.st_mtim.tv_sec == 1000000000);
    bool same = stat(p_target, &after) == 0 && after.st_ino == before.st_ino &&
                after.st_mtim.tv_sec == before.st_mtim.tv_sec &&
                after.st_mtim.tv_nsec == before.st_mtim.tv_nsec &&
                after.st_size == (off_t)(sizeof precious - 1);
    size_t len;
    char *content = read_all(p_target, &len);
    same = same && content != NULL && len == sizeof precious - 1 &&
           memcmp(content, precious, len) == 0;
    free(content);
    if (!same)
        print_args(argv);
    QS_CHECK(same);
    QS_CHECK_INT(leftover_tmp_files(), 0);
    (void)unlink(p_target);
}

#define RUN_ERR(args, ...) expect_run_error(args, ARGS(__VA_ARGS__))
#define ERR(args, ...) expect_error(args, ARGS(__VA_ARGS__))

static const char O4[] = "800,800,800,800";
static const char C4[] = "1500,1500,1500,1500";

static void test_run_errors(void)
{
    /* Unknown option, stray argument, option twice. */
    RUN_ERR(ARGS("--bogus", "--omega", O4), "--bogus");
    RUN_ERR(ARGS("--omega", O4, "--dtt", "0.001"), "--dtt");
    RUN_ERR(ARGS("--omega", O4, "stray"), "stray");
    RUN_ERR(ARGS("--dt", "0.001", "--omega", O4, "--dt", "0.002"), "--dt");
    /* Missing values. */
    RUN_ERR(ARGS("--omega", O4, "--dt"), "--dt");
    RUN_ERR(ARGS("--omega", O4, "--duration"), "--duration");
    RUN_ERR(ARGS("--omega", O4, "--ic"), "--ic");
    RUN_ERR(ARGS("--omega", O4, "--every"), "--every");
    RUN_ERR(ARGS("--omega", O4, "--params"), "--params");
    RUN_ERR(ARGS("--omega"), "--omega");
    RUN_ERR(ARGS("--esc", "pwm", "--cmd"), "--cmd");
    ERR(ARGS("run", "--omega", O4, "--out"), "--out");
    /* Malformed and non-finite numbers. */
    RUN_ERR(ARGS("--dt", "abc", "--omega", O4), "--dt", "abc");
    RUN_ERR(ARGS("--dt=0.001x", "--omega", O4), "--dt", "0.001x");
    RUN_ERR(ARGS("--duration", "1s", "--omega", O4), "--duration", "1s");
    RUN_ERR(ARGS("--dt", "nan", "--omega", O4), "--dt", "nan");
    RUN_ERR(ARGS("--dt", "inf", "--omega", O4), "--dt", "inf");
    RUN_ERR(ARGS("--dt", "1e999", "--omega", O4), "--dt", "1e999");
    RUN_ERR(ARGS("--duration", "inf", "--omega", O4), "--duration", "inf");
    RUN_ERR(ARGS("--ic", "phi=inf", "--omega", O4), "--ic", "phi", "inf");
    RUN_ERR(ARGS("--ic", "theta=nan", "--omega", O4), "--ic", "theta", "nan");
    RUN_ERR(ARGS("--ic", "z=1m", "--omega", O4), "--ic", "z", "1m");
    /* Step and duration. */
    RUN_ERR(ARGS("--dt", "0", "--omega", O4), "--dt", "> 0");
    RUN_ERR(ARGS("--dt", "-1", "--omega", O4), "--dt", "-1");
    RUN_ERR(ARGS("--dt", "0.5", "--duration", "0.1", "--omega", O4), "--dt", "0.5", "--duration",
            "0.1");
    RUN_ERR(ARGS("--duration", "-2", "--omega", O4), "--duration", "-2");
    RUN_ERR(ARGS("--dt", "0.001", "--duration", "0.0015", "--omega", O4), "--duration", "0.0015",
            "--dt", "0.001");
    RUN_ERR(ARGS("--every", "0", "--omega", O4), "--every", "'0'");
    RUN_ERR(ARGS("--every", "1.5", "--omega", O4), "--every", "1.5");
    RUN_ERR(ARGS("--every", "-3", "--omega", O4), "--every", "-3");
    /* --ic. */
    RUN_ERR(ARGS("--ic", "foo=1", "--omega", O4), "--ic", "foo");
    RUN_ERR(ARGS("--ic", "phi", "--omega", O4), "--ic", "phi", "=");
    RUN_ERR(ARGS("--ic", "phi=0.1,dphi=0.2,phi=0.3", "--omega", O4), "--ic", "phi", "twice");
    RUN_ERR(ARGS("--ic", "omega1=800", "--omega", O4), "omega1", "--omega");
    RUN_ERR(ARGS("--ic", "omega2=-5", "--esc", "pwm", "--cmd", C4), "omega2");
    /* Value lists. */
    RUN_ERR(ARGS("--omega", "800,800,800"), "--omega", "4", "3");
    RUN_ERR(ARGS("--omega", "800,800,800,800,800"), "--omega", "4", "5");
    RUN_ERR(ARGS("--omega", "800,abc,800,800"), "--omega", "abc");
    RUN_ERR(ARGS("--omega", "800,800,800,nan"), "--omega", "nan");
    RUN_ERR(ARGS("--omega", "-1,800,800,800"), "--omega", "-1");
    RUN_ERR(ARGS("--esc", "pwm", "--cmd", "1200,1200,1200"), "--cmd", "4", "3");
    RUN_ERR(ARGS("--esc", "pwm", "--cmd", "1200,1200,1200,1200,1200"), "--cmd", "4", "5");
    RUN_ERR(ARGS("--esc", "pwm", "--cmd", "1200,1200,xyz,1200"), "--cmd", "xyz");
    /* Parameters. */
    RUN_ERR(ARGS("--preset", "nope", "--omega", O4), "nope", "paper-table1");
    RUN_ERR(ARGS("--params", p_missing, "--omega", O4), p_missing);
    RUN_ERR(ARGS("--params", p_dir, "--omega", O4), p_dir);
    RUN_ERR(ARGS("--params", p_bad, "--omega", O4), p_bad_line3, "frobnicate");
    RUN_ERR(ARGS("--preset", "paper-table1", "--params", p_good, "--omega", O4), "--preset",
            "--params");
    RUN_ERR(ARGS("--strict", "--omega", O4), "izz_kg_m2");
    RUN_ERR(ARGS("--model", "nope", "--omega", O4), "nope", "paper");
    RUN_ERR(ARGS("--frame", "nope", "--omega", O4), "nope", "px4-quadx");
    /* Drive mode. */
    RUN_ERR(ARGS("--dt", "0.001"), "--omega", "--esc");
    RUN_ERR(ARGS("--omega", O4, "--esc", "pwm"), "--omega", "--esc");
    RUN_ERR(ARGS("--omega", O4, "--esc", "pwm", "--cmd", C4), "--omega", "--esc");
    RUN_ERR(ARGS("--omega", O4, "--cmd", C4), "--omega", "--cmd");
    RUN_ERR(ARGS("--esc", "pwm"), "--esc", "--cmd");
    RUN_ERR(ARGS("--cmd", C4), "--cmd", "--esc");
    RUN_ERR(ARGS("--omega", O4, "--esc-arming"), "--esc-arming", "--esc");
    RUN_ERR(ARGS("--esc", "pwm9", "--cmd", C4), "pwm9", "dshot600");
    RUN_ERR(ARGS("--esc", "dshot600", "--cmd", "2048,0,0,0"), "--cmd", "2048", "2047");
    RUN_ERR(ARGS("--esc", "dshot600", "--cmd", "0,1.5,0,0"), "--cmd", "1.5");
    RUN_ERR(ARGS("--esc", "dshot300", "--cmd", "0,0,-1,0"), "--cmd", "-1");
    /* RK4 on the motor lag: dt 0.05 >= 2.78 * tau_up 0.0125. */
    RUN_ERR(ARGS("--dt", "0.05", "--duration", "1", "--esc", "pwm", "--cmd", C4), "--dt", "0.05",
            "tau");
}

static void test_other_errors(void)
{
    ERR(ARGS("frobnicate"), "frobnicate");
    ERR(ARGS("--bogus"), "--bogus");
    ERR(ARGS("params", "--bogus"), "--bogus");
    ERR(ARGS("params", "stray"), "stray");
    ERR(ARGS("params", "--preset"), "--preset");
    ERR(ARGS("params", "--params"), "--params");
    ERR(ARGS("params", "--preset", "nope"), "nope", "paper-table1");
    ERR(ARGS("params", "--preset", "paper-table1", "--preset", "paper-table1"), "--preset");
    ERR(ARGS("params", "--params", p_missing), p_missing);
    ERR(ARGS("params", "--params", p_dir), p_dir);
    ERR(ARGS("params", "--params", p_bad), p_bad_line3, "frobnicate");
    ERR(ARGS("params", "--preset", "paper-table1", "--params", p_good), "--preset", "--params");
    ERR(ARGS("params", "--strict"), "izz_kg_m2", "inertia");
    ERR(ARGS("bench", "--bogus"), "--bogus");
    ERR(ARGS("bench", "--steps"), "--steps");
    ERR(ARGS("bench", "--repeats"), "--repeats");
    ERR(ARGS("bench", "--steps", "0"), "--steps");
    ERR(ARGS("fig2", "--bogus"), "--bogus");
    ERR(ARGS("fig2", "--dt"), "--dt");
    ERR(ARGS("fig2", "--duration"), "--duration");
    ERR(ARGS("fig2", "--dt", "0"), "--dt");
    ERR(ARGS("fig2", "--dt", "nan"), "--dt");
    ERR(ARGS("fig2", "--dt", "0.001", "--duration", "0.0015"), "--duration", "--dt");
    ERR(ARGS("fig2", "--dt", "0.5", "--duration", "0.1"), "--dt", "0.5", "--duration", "0.1");
    /* The offending value, as `run` names it: these commands only name the option. */
    ERR(ARGS("fig2", "--dt", "abc"), "--dt", "abc");
    ERR(ARGS("fig2", "--duration", "-7"), "--duration", "-7");
    ERR(ARGS("bench", "--steps", "12x"), "--steps", "12x");
    ERR(ARGS("bench", "--repeats", "500"), "--repeats", "500");

    /* No command at all: usage on stderr, status 2, nothing on stdout. */
    result r = run_q(ARGS(NULL));
    QS_CHECK_INT(r.status, 2);
    QS_CHECK_INT(r.out_len, 0);
    QS_CHECK(strstr(r.err, "usage") != NULL);
    result_free(&r);
}

/* ---- CSV ---- */

typedef struct csv {
    size_t rows;
    double *v;       /* rows * NCOLS */
    char **field;    /* rows * NCOLS, the text of each field (into the copy below) */
    char *copy;
    bool header_ok;
    bool well_formed;
} csv;

static void csv_free(csv *c)
{
    free(c->v);
    free(c->field);
    free(c->copy);
    memset(c, 0, sizeof *c);
}

static csv csv_parse(const char *text, size_t len)
{
    csv c;
    memset(&c, 0, sizeof c);
    const size_t hl = sizeof csv_header - 1;
    c.header_ok = len >= hl && memcmp(text, csv_header, hl) == 0;
    c.well_formed = c.header_ok && len > 0 && text[len - 1] == '\n';
    if (!c.header_ok)
        return c;
    size_t lines = count_char(text + hl, len - hl, '\n');
    c.v = calloc(lines * NCOLS + 1, sizeof *c.v);
    c.field = calloc(lines * NCOLS + 1, sizeof *c.field);
    c.copy = malloc(len - hl + 1);
    if (c.v == NULL || c.field == NULL || c.copy == NULL) {
        c.well_formed = false;
        return c;
    }
    memcpy(c.copy, text + hl, len - hl);
    c.copy[len - hl] = '\0';
    char *p = c.copy;
    while (*p != '\0') {
        char *nl = strchr(p, '\n');
        if (nl == NULL) {
            c.well_formed = false;
            break;
        }
        *nl = '\0';
        size_t col = 0;
        char *f = p;
        for (;;) {
            char *comma = strchr(f, ',');
            if (comma != NULL)
                *comma = '\0';
            if (col < NCOLS) {
                char *end = NULL;
                double x = strtod(f, &end);
                if (end == f || *end != '\0' || !isfinite(x))
                    c.well_formed = false;
                c.v[c.rows * NCOLS + col] = x;
                c.field[c.rows * NCOLS + col] = f;
            }
            col++;
            if (comma == NULL)
                break;
            f = comma + 1;
        }
        if (col != NCOLS)
            c.well_formed = false;
        c.rows++;
        p = nl + 1;
    }
    return c;
}

static double at(const csv *c, size_t row, size_t col)
{
    return c->v[row * NCOLS + col];
}

/* A successful run: status 0, nothing on stderr, well-formed CSV on stdout. */
static csv run_csv(const char *const *args)
{
    result r = run_q(args);
    bool ok = r.status == 0 && r.err_len == 0;
    if (!ok) {
        print_args(args);
        fprintf(stderr, "  -> status %d, stderr \"%s\"\n", r.status, r.err);
    }
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    csv c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.header_ok);
    QS_CHECK(c.well_formed);
    result_free(&r);
    return c;
}

static void test_run_output(void)
{
    /* Header exactly; --every: rows at steps 0, 3, 6, 9 and the final 10. */
    csv c = run_csv(ARGS("run", "--omega", O4, "--dt", "0.001", "--duration", "0.01", "--every",
                         "3"));
    QS_CHECK_INT(c.rows, 5);
    static const double t_want[5] = { 0.0, 0.003, 0.006, 0.009, 0.01 };
    for (size_t i = 0; i < 5 && i < c.rows; i++)
        QS_CHECK_NEAR(at(&c, i, COL_T), t_want[i], 1e-15);
    csv_free(&c);
    c = run_csv(ARGS("run", "--omega", O4, "--dt", "0.001", "--duration", "0.01"));
    QS_CHECK_INT(c.rows, 11);
    for (size_t i = 0; i < c.rows; i++)
        QS_CHECK_NEAR(at(&c, i, COL_T), 0.001 * (double)i, 1e-15);
    csv_free(&c);
    /* --every larger than the run: t = 0 and the last step only. */
    c = run_csv(ARGS("run", "--omega", O4, "--duration", "0.01", "--every", "1000"));
    QS_CHECK_INT(c.rows, 2);
    if (c.rows == 2)
        QS_CHECK_NEAR(at(&c, 1, COL_T), 0.01, 1e-15);
    csv_free(&c);

    /* --omega sets all four rotor columns from t = 0 on. */
    c = run_csv(ARGS("run", "--omega", "700,710,720.5,730", "--duration", "0.005"));
    QS_CHECK_INT(c.rows, 6);
    static const double w[4] = { 700, 710, 720.5, 730 };
    for (size_t i = 0; i < c.rows; i++)
        for (size_t k = 0; k < 4; k++)
            QS_CHECK(at(&c, i, COL_OMEGA1 + k) == w[k]);
    csv_free(&c);

    /* --ic in --esc mode: omega1 starts at 500 and, commanded to stop (1000 us), decays with
       tau_down 0.025 s: 500 e^(-0.04) = 480.39 after one 1 ms step. Other states from --ic too. */
    c = run_csv(ARGS("run", "--esc", "pwm", "--cmd", "1000,1000,1000,1000", "--ic",
                     "omega1=500,phi=0.25", "--duration", "0.003"));
    QS_CHECK_INT(c.rows, 4);
    if (c.rows == 4) {
        QS_CHECK(at(&c, 0, COL_OMEGA1) == 500.0);
        QS_CHECK(at(&c, 0, COL_PHI) == 0.25);
        for (size_t k = 1; k < 4; k++)
            QS_CHECK(at(&c, 0, COL_OMEGA1 + k) == 0.0);
        QS_CHECK_NEAR(at(&c, 1, COL_OMEGA1), 500.0 * exp(-0.04), 0.01);
        QS_CHECK(at(&c, 3, COL_OMEGA1) < at(&c, 2, COL_OMEGA1));
        QS_CHECK(at(&c, 3, COL_OMEGA1) > 400.0);
    }
    csv_free(&c);

    /* Reproducible, stdout == --out, %.17g values. */
    const char *const a[] = { "run", "--ic", "phi=0.125,dtheta=-0.2,dpsi=0.05,z=1.5", "--omega",
                              "815,805,812,808", "--duration", "0.2", NULL };
    result r1 = run_q(a), r2 = run_q(a);
    QS_CHECK_INT(r1.status, 0);
    QS_CHECK_INT(r1.err_len, 0);
    QS_CHECK(r1.out_len > 0 && r1.out_len == r2.out_len &&
             memcmp(r1.out, r2.out, r1.out_len) == 0);
    char f1[420], f2[420];
    snprintf(f1, sizeof f1, "%s/a.csv", outdir);
    snprintf(f2, sizeof f2, "%s/b.csv", outdir);
    QS_CHECK(write_all(f2, precious, sizeof precious - 1)); /* an existing file is replaced */
    const char *const a1[] = { "run", "--ic", "phi=0.125,dtheta=-0.2,dpsi=0.05,z=1.5", "--omega",
                               "815,805,812,808", "--duration", "0.2", "--out", f1, NULL };
    const char *const a2[] = { "run", "--out", f2, "--ic", "phi=0.125,dtheta=-0.2,dpsi=0.05,z=1.5",
                               "--omega", "815,805,812,808", "--duration", "0.2", NULL };
    result o1 = run_q(a1), o2 = run_q(a2);
    QS_CHECK_INT(o1.status, 0);
    QS_CHECK_INT(o2.status, 0);
    QS_CHECK_INT(o1.out_len + o1.err_len + o2.out_len + o2.err_len, 0);
    size_t l1, l2;
    char *b1 = read_all(f1, &l1), *b2 = read_all(f2, &l2);
    QS_CHECK(b1 != NULL && l1 == r1.out_len && memcmp(b1, r1.out, l1) == 0);
    QS_CHECK(b2 != NULL && l2 == r1.out_len && memcmp(b2, r1.out, l2) == 0);
    DIR *d = opendir(outdir);
    int tmp = 0;
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL)
        tmp += strstr(e->d_name, ".tmp") != NULL;
    if (d != NULL)
        closedir(d);
    QS_CHECK_INT(tmp, 0);
    free(b1);
    free(b2);
    (void)unlink(f1);
    (void)unlink(f2);

    c = csv_parse(r1.out, r1.out_len);
    QS_CHECK(c.well_formed);
    QS_CHECK_INT(c.rows, 201);
    size_t reprinted_ok = 0, full_digits = 0, total = c.rows * NCOLS;
    for (size_t i = 0; i < total; i++) {
        char buf[64];
        snprintf(buf, sizeof buf, "%.17g", c.v[i]);
        reprinted_ok += strcmp(buf, c.field[i]) == 0;
        size_t digits = 0;
        bool started = false;
        for (const char *p = c.field[i]; *p != '\0' && *p != 'e'; p++) {
            if (*p >= '1' && *p <= '9')
                started = true;
            digits += started && *p >= '0' && *p <= '9';
        }
        full_digits += digits == 17;
    }
    QS_CHECK_INT(reprinted_ok, total);
    QS_CHECK(full_digits > total / 4); /* the moving states carry all 17 digits */
    if (c.rows == 201) {
        /* the values read back are the doubles: t of the last row is 200 * 0.001 */
        QS_CHECK(at(&c, 200, COL_T) == 200.0 * 0.001);
        QS_CHECK(at(&c, 0, COL_Z) == 1.5);
        QS_CHECK(at(&c, 0, COL_PHI) == 0.125);
    }
    csv_free(&c);
    result_free(&r1);
    result_free(&r2);
    result_free(&o1);
    result_free(&o2);
}

/* |z| bound after 1 s at exact hover: rounding of M g vs 4 b H^2 only (float: ~1 ulp of g). */
static double hover_tol(void)
{
    return scalar_float ? 1e-5 : 1e-9;
}

static void test_physics(void)
{
    /* Exact hover from the paper-table1 values: z stays put for 1 s. */
    const double M = 1.0137, g = 9.80665, b = 3.788e-6;
    const double H = sqrt(M * g / (4.0 * b));
    char om[128];
    snprintf(om, sizeof om, "%.17g,%.17g,%.17g,%.17g", H, H, H, H);
    csv c = run_csv(ARGS("run", "--omega", om, "--duration", "1", "--every", "10"));
    QS_CHECK_INT(c.rows, 101);
    double zmax = 0;
    for (size_t i = 0; i < c.rows; i++) {
        zmax = fmax(zmax, fabs(at(&c, i, COL_Z)));
        QS_CHECK(at(&c, i, COL_OMEGA1) == sc(H));
    }
    if (!(zmax < hover_tol()))
        fprintf(stderr, "  hover: max |z| %.3g over 1 s\n", zmax);
    QS_CHECK(c.rows == 101 && zmax < hover_tol());
    if (c.rows == 101)
        QS_CHECK_NEAR(at(&c, 100, COL_T), 1.0, 1e-15);
    csv_free(&c);
    /* 1 % below hover it sinks, 1 % above it climbs. */
    snprintf(om, sizeof om, "%.17g,%.17g,%.17g,%.17g", 0.99 * H, 0.99 * H, 0.99 * H, 0.99 * H);
    c = run_csv(ARGS("run", "--omega", om, "--duration", "0.5", "--every", "500"));
    QS_CHECK(c.rows == 2 && at(&c, 1, COL_Z) < -1e-3);
    csv_free(&c);

    /* Full PWM command: the rotors approach omega_max (tau_up 0.0125 s) and the vehicle climbs. */
    c = run_csv(ARGS("run", "--esc", "pwm", "--cmd", "2000,2000,2000,2000", "--duration", "0.5",
                     "--every", "50"));
    QS_CHECK_INT(c.rows, 11);
    if (c.rows == 11) {
        for (size_t k = 0; k < 4; k++) {
            QS_CHECK(at(&c, 0, COL_OMEGA1 + k) == 0.0);
            QS_CHECK_NEAR(at(&c, 10, COL_OMEGA1 + k), 1145.0, 1.0);
            QS_CHECK(at(&c, 10, COL_OMEGA1 + k) <= 1145.0);
        }
        QS_CHECK(at(&c, 10, COL_Z) > 0.5);
        for (size_t i = 2; i < c.rows; i++)
            QS_CHECK(at(&c, i, COL_Z) > at(&c, i - 1, COL_Z));
        /* After 50 ms = 4 tau the rotors are near, not at, full speed: the lag is there. */
        QS_CHECK(at(&c, 1, COL_OMEGA1) > 1000.0 && at(&c, 1, COL_OMEGA1) < 1140.0);
    }
    csv_free(&c);
}

/* ---- params ---- */

/* Value of key in a parameter dump, NAN if absent. */
static double dump_value(const char *dump, const char *key)
{
    size_t kl = strlen(key);
    for (const char *p = dump; p != NULL && *p != '\0';) {
        if (strncmp(p, key, kl) == 0 && (p[kl] == ' ' || p[kl] == '=')) {
            const char *eq = strchr(p, '=');
            if (eq == NULL)
                return (double)NAN;
            /* The dump is the shortest form for the build's scalar: read it as that. */
            return scalar_float ? (double)strtof(eq + 1, NULL) : strtod(eq + 1, NULL);
        }
        p = strchr(p, '\n');
        if (p != NULL)
            p++;
    }
    return (double)NAN;
}

static void test_params(void)
{
    char pa[420], pb[420], pc[420];
    snprintf(pa, sizeof pa, "%s/dump_a.params", scratch);
    snprintf(pb, sizeof pb, "%s/custom.params", scratch);
    snprintf(pc, sizeof pc, "%s/dump_b.params", scratch);

    /* The preset dump, and its warning. */
    result a = run_q(ARGS("params"));
    QS_CHECK_INT(a.status, 0);
    QS_CHECK_INT(a.err_len, 0);
    QS_CHECK(dump_value(a.out, "mass_kg") == sc(1.0137));
    QS_CHECK(dump_value(a.out, "izz_kg_m2") == sc(3.086));
    QS_CHECK(dump_value(a.out, "thrust_coeff_n_s2") == sc(3.788e-6));
    QS_CHECK(dump_value(a.out, "omega_max_rad_s") == 1145.0);
    QS_CHECK(dump_value(a.out, "motor_tau_up_s") == sc(0.0125));
    const char *warn = strstr(a.out, "# warning:");
    QS_CHECK(warn != NULL);
    if (warn != NULL) {
        const char *eol = strchr(warn, '\n');
        const char *izz = strstr(warn, "izz_kg_m2");
        QS_CHECK(izz != NULL && eol != NULL && izz < eol);
    }
    /* Round trip: the dump read back prints identically. */
    QS_CHECK(write_all(pa, a.out, a.out_len));
    result a2 = run_q(ARGS("params", "--params", pa));
    QS_CHECK_INT(a2.status, 0);
    QS_CHECK_INT(a2.err_len, 0);
    QS_CHECK(a2.out_len == a.out_len && memcmp(a2.out, a.out, a.out_len) == 0);
    /* ...and the same with --preset given explicitly. */
    result a3 = run_q(ARGS("params", "--preset", "paper-table1"));
    QS_CHECK(a3.status == 0 && a3.out_len == a.out_len && memcmp(a3.out, a.out, a.out_len) == 0);

    /* A custom file: a few keys changed, values that need all their digits. */
    static const char custom[] = "# custom\n"
                                 "mass_kg = 1.2345678901234567\n"
                                 "izz_kg_m2 = 0.06\n"
                                 "thrust_expo = 0.3333333333333333\n"
                                 "omega_idle_rad_s = 150\n"
                                 "drag_coeff_n_m_s2 = 1e-7\n";
    QS_CHECK(write_all(pb, custom, sizeof custom - 1));
    result b = run_q(ARGS("params", "--params", pb));
    QS_CHECK_INT(b.status, 0);
    QS_CHECK_INT(b.err_len, 0);
    QS_CHECK(dump_value(b.out, "mass_kg") == sc(1.2345678901234567));
    QS_CHECK(dump_value(b.out, "izz_kg_m2") == sc(0.06));
    QS_CHECK(dump_value(b.out, "thrust_expo") == sc(0.3333333333333333));
    QS_CHECK(dump_value(b.out, "omega_idle_rad_s") == 150.0);
    QS_CHECK(dump_value(b.out, "drag_coeff_n_m_s2") == sc(1e-7));
    QS_CHECK(dump_value(b.out, "ixx_kg_m2") == sc(0.034)); /* left out: the preset's */
    QS_CHECK(strstr(b.out, "# warning:") == NULL);     /* triangle satisfied */
    QS_CHECK(write_all(pc, b.out, b.out_len));
    result b2 = run_q(ARGS("params", "--params", pc));
    QS_CHECK_INT(b2.status, 0);
    QS_CHECK(b2.out_len == b.out_len && memcmp(b2.out, b.out, b.out_len) == 0);
    /* strict accepts it (triangle holds) with the same output */
    result b3 = run_q(ARGS("params", "--strict", "--params", pc));
    QS_CHECK_INT(b3.status, 0);
    QS_CHECK(b3.out_len == b.out_len && memcmp(b3.out, b.out, b.out_len) == 0);
    /* and `run --params` uses it: the hover speed of that mass holds z. */
    const double H = sqrt(1.2345678901234567 * 9.80665 / (4.0 * 3.788e-6));
    char om[128];
    snprintf(om, sizeof om, "%.17g,%.17g,%.17g,%.17g", H, H, H, H);
    csv c = run_csv(ARGS("run", "--params", pb, "--omega", om, "--duration", "0.5", "--every",
                         "500"));
    QS_CHECK(c.rows == 2 && fabs(at(&c, 1, COL_Z)) < hover_tol());
    csv_free(&c);

    result_free(&a);
    result_free(&a2);
    result_free(&a3);
    result_free(&b);
    result_free(&b2);
    result_free(&b3);
    (void)unlink(pa);
    (void)unlink(pb);
    (void)unlink(pc);
}

static void test_help_version(void)
{
    static const char *const cmds[] = { "run", "params", "bench", "fig2" };
    for (size_t i = 0; i < 4; i++) {
        result r = run_q(ARGS(cmds[i], "--help"));
        char want[64];
        snprintf(want, sizeof want, "usage: quadsim %s", cmds[i]);
        QS_CHECK_INT(r.status, 0);
        QS_CHECK_INT(r.err_len, 0);
        QS_CHECK(strncmp(r.out, want, strlen(want)) == 0);
        result_free(&r);
        r = run_q(ARGS(cmds[i], "-h"));
        QS_CHECK(r.status == 0 && r.err_len == 0 && strncmp(r.out, want, strlen(want)) == 0);
        result_free(&r);
    }
    result r = run_q(ARGS("--help"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    QS_CHECK(strncmp(r.out, "usage: quadsim", 14) == 0);
    for (size_t i = 0; i < 4; i++)
        QS_CHECK(strstr(r.out, cmds[i]) != NULL);
    result_free(&r);
    r = run_q(ARGS("--version"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    QS_CHECK(strncmp(r.out, "quadsim ", 8) == 0);
    QS_CHECK_INT(count_char(r.out, r.out_len, '\n'), 1);
    result_free(&r);

    /* bench and fig2 run (small), print their tables, exit 0. */
    r = run_q(ARGS("bench", "--steps", "1000", "--repeats", "1"));
    QS_CHECK(r.status == 0 && r.err_len == 0 && strstr(r.out, "ns/step") != NULL);
    result_free(&r);
    r = run_q(ARGS("fig2", "--duration", "0.1"));
    QS_CHECK(r.status == 0 && r.err_len == 0 && strstr(r.out, "Figure 2") != NULL);
    result_free(&r);
}

static bool setup(void)
{
    snprintf(scratch, sizeof scratch, "cli_XXXXXX");
    if (mkdtemp(scratch) == NULL) {
        perror("mkdtemp");
        return false;
    }
    snprintf(outdir, sizeof outdir, "%s/out", scratch);
    snprintf(cap_out, sizeof cap_out, "%s/stdout.txt", scratch);
    snprintf(cap_err, sizeof cap_err, "%s/stderr.txt", scratch);
    snprintf(p_missing, sizeof p_missing, "%s/no-such.params", scratch);
    snprintf(p_dir, sizeof p_dir, "%s/dir.params", scratch);
    snprintf(p_bad, sizeof p_bad, "%s/bad.params", scratch);
    snprintf(p_bad_line3, sizeof p_bad_line3, "%s:3:", p_bad);
    snprintf(p_good, sizeof p_good, "%s/good.params", scratch);
    snprintf(p_target, sizeof p_target, "%s/run.csv", outdir);
    static const char bad[] = "mass_kg = 1.1\n\nfrobnicate = 1\n";
    static const char good[] = "mass_kg = 1.1\n";
    return mkdir(outdir, 0700) == 0 && mkdir(p_dir, 0700) == 0 &&
           write_all(p_bad, bad, sizeof bad - 1) && write_all(p_good, good, sizeof good - 1);
}

static void teardown(void)
{
    static const char *const files[] = { "stdout.txt", "stderr.txt", "bad.params",
                                         "good.params" };
    char path[512];
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", scratch, files[i]);
        (void)unlink(path);
    }
    (void)rmdir(p_dir);
    (void)rmdir(outdir); /* fails (and the directory stays for a look) if a test left files */
    (void)rmdir(scratch);
}

/* --out naming a device or a symbolic link: the device is written, never replaced by a
   renamed regular file; the link keeps pointing at its file, which gets the output. */
static void test_out_special(void)
{
    result r = run_q(ARGS("run", "--omega", "1,1,1,1", "--duration", "0.01", "--out", "/dev/null"));
    QS_CHECK_INT(r.status, 0);
    result_free(&r);
    struct stat st;
    QS_CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));

    QS_CHECK(symlink("target.csv", "link.csv") == 0);
    r = run_q(ARGS("run", "--omega", "1,1,1,1", "--duration", "0.01", "--out", "link.csv"));
    QS_CHECK_INT(r.status, 0);
    result_free(&r);
    QS_CHECK(lstat("link.csv", &st) == 0 && S_ISLNK(st.st_mode));
    QS_CHECK(stat("target.csv", &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0);
    /* Again, now that the target exists (the temporary-file path): still a link. */
    r = run_q(ARGS("run", "--omega", "1,1,1,1", "--duration", "0.01", "--out", "link.csv"));
    QS_CHECK_INT(r.status, 0);
    result_free(&r);
    QS_CHECK(lstat("link.csv", &st) == 0 && S_ISLNK(st.st_mode));
    unlink("link.csv");
    unlink("target.csv");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cli PATH_TO_QUADSIM\n");
        return 2;
    }
    quadsim = argv[1];
    QS_CHECK(access(quadsim, X_OK) == 0);
    if (!setup()) {
        QS_CHECK(!"setup of the scratch directory");
        return qs_test_finish("test_cli");
    }
    test_out_special();
    result v = run_q(ARGS("--version"));
    scalar_float = strstr(v.out, "scalar float") != NULL;
    QS_CHECK(scalar_float || strstr(v.out, "scalar double") != NULL);
    result_free(&v);
    test_run_errors();
    test_other_errors();
    test_run_output();
    test_physics();
    test_params();
    test_help_version();
    teardown();
    return qs_test_finish("test_cli");
}
