/*
 * Eigenvalues, Jordan structure, rank and controllability against answers known
 * independently of the code: matrices built from their eigenvalues (diagonal,
 * triangular, companion matrices of polynomials with known roots, rotation blocks,
 * similarity transforms of known matrices) and from their rank (products, duplicated
 * columns, the paper model's linearisation at hover, written out by hand).
 *
 * Pseudo-random entries come from a small LCG with fixed seeds (no rand(): the same
 * matrices on every platform).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>

#include "qs/linalg.h"
#include "qs_test.h"

#define NM QS_MAT_MAX
typedef double mat[NM][NM];

/* Worst relative eigenvalue error seen per family of matrices, printed at the end. */
enum {
    F_DIAG,
    F_TRI,
    F_COMPANION,
    F_ROTATION,
    F_ORTHO,
    F_SIMILAR,
    F_GRADED,
    F_PERM,
    F_DEFECT_MEAN,
    F_COUNT
};
static const char *const family_name[F_COUNT] = {
    "diagonal",
    "triangular",
    "companion",
    "rotation blocks",
    "Q D Q^T",
    "V D V^-1 (integer V)",
    "graded D A D^-1",
    "cyclic permutation",
    "defective, group mean",
};
static double family_err[F_COUNT];
static const double PI = 3.14159265358979323846;

static void note_err(int family, double err)
{
    if (err > family_err[family])
        family_err[family] = err;
}

/* ------------------------------------------------------------------- helpers --- */

/* 64-bit LCG (Knuth's MMIX constants); uniform in [-1, 1). */
static double lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

static void zero(mat a)
{
    for (int i = 0; i < NM; i++)
        for (int j = 0; j < NM; j++)
            a[i][j] = 0;
}

static void eye(int n, mat a)
{
    zero(a);
    for (int i = 0; i < n; i++)
        a[i][i] = 1;
}

static void copy(int n, mat a, mat out)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            out[i][j] = a[i][j];
}

/* c = a b; c may alias a or b. */
static void mul(int n, mat a, mat b, mat c)
{
    mat t;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int k = 0; k < n; k++)
                s += a[i][k] * b[k][j];
            t[i][j] = s;
        }
    copy(n, t, c);
}

static void transpose(int n, mat a, mat out)
{
    mat t;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            t[j][i] = a[i][j];
    copy(n, t, out);
}

/* Orthogonal Q: product of three Householder reflections I - 2 v v^T / v^T v with
   pseudo-random v. */
static void random_orthogonal(int n, uint64_t seed, mat q)
{
    eye(n, q);
    for (int r = 0; r < 3; r++) {
        double v[NM], vv = 0;
        for (int i = 0; i < n; i++) {
            v[i] = lcg(&seed);
            vv += v[i] * v[i];
        }
        mat h;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                h[i][j] = (i == j ? 1.0 : 0.0) - 2.0 * v[i] * v[j] / vv;
        mul(n, q, h, q);
    }
}

/* out = Q a Q^T */
static void ortho_similar(int n, mat q, mat a, mat out)
{
    mat qt;
    transpose(n, q, qt);
    mul(n, q, a, out);
    mul(n, out, qt, out);
}

/*
 * Integer V = L U with unit triangular L, U whose off-diagonal entries are in
 * {-1, 0, 1}; then V^-1 = U^-1 L^-1 is an integer matrix too, and for an integer a the
 * similarity V a V^-1 is computed exactly: a dense matrix with exactly the eigenvalues
 * and Jordan structure of a.
 */
static void integer_similar(int n, uint64_t seed, mat a, mat out)
{
    mat l, u, li, ui;
    eye(n, l);
    eye(n, u);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) {
            l[i][j] = floor(1.5 * lcg(&seed) + 0.5); /* -1, 0, 1 */
            u[j][i] = floor(1.5 * lcg(&seed) + 0.5);
        }
    /* inverses by substitution, exact in integers */
    eye(n, li);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) {
            double s = 0;
            for (int k = j; k < i; k++)
                s += l[i][k] * li[k][j];
            li[i][j] = -s;
        }
    mat ut;
    transpose(n, u, ut); /* unit lower */
    eye(n, ui);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) {
            double s = 0;
            for (int k = j; k < i; k++)
                s += ut[i][k] * ui[k][j];
            ui[i][j] = -s;
        }
    transpose(n, ui, ui);
    mat v, vi;
    mul(n, l, u, v);
    mul(n, ui, li, vi);
    mul(n, v, a, out);
    mul(n, out, vi, out);
    /* guard the premise: V V^-1 = I exactly */
    mat chk;
    mul(n, v, vi, chk);
    bool exact = true;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            exact = exact && chk[i][j] == (i == j ? 1.0 : 0.0);
    QS_CHECK(exact);
}

/* Jordan block J_k(lambda) at (at, at) of a. */
static void put_jordan(mat a, int at, int k, double lambda)
{
    for (int i = 0; i < k; i++) {
        a[at + i][at + i] = lambda;
        if (i + 1 < k)
            a[at + i][at + i + 1] = 1;
    }
}

/* [[re, -im], [im, re]] at (at, at): eigenvalues re +- i im. */
static void put_rotation(mat a, int at, double re, double im)
{
    a[at][at] = re;
    a[at][at + 1] = -im;
    a[at + 1][at] = im;
    a[at + 1][at + 1] = re;
}

/* Companion matrix of x^n + c[n-1] x^(n-1) + ... + c[0] (first row -c[n-1] .. -c[0]). */
static void companion(int n, const double *c, mat a)
{
    zero(a);
    for (int j = 0; j < n; j++)
        a[0][j] = -c[n - 1 - j];
    for (int i = 1; i < n; i++)
        a[i][i - 1] = 1;
}

/* The eigenvalue output contract: pairs adjacent (+ first, same re, opposite im), order
   re descending then |im| ascending. */
static void check_order(int n, const double *re, const double *im)
{
    bool ok = true;
    for (int i = 0; i < n; i++) {
        if (im[i] > 0)
            ok = ok && i + 1 < n && re[i + 1] == re[i] && im[i + 1] == -im[i];
        if (im[i] < 0)
            ok = ok && i > 0 && im[i - 1] == -im[i];
        if (i > 0)
            ok =
                ok && (re[i] < re[i - 1] || (re[i] == re[i - 1] && fabs(im[i]) >= fabs(im[i - 1])));
    }
    QS_CHECK(ok);
}

/*
 * Computed eigenvalues of a (n x n) against the expected ones (any order; greedy nearest
 * match, fine for these well separated sets). Error of each relative to max(|lambda|, 1)
 * (absolute for |lambda| <= 1, which covers zero eigenvalues). Returns the worst.
 */
static double eig_error(int n, mat a, bool balance, const double *ere, const double *eim)
{
    double re[NM], im[NM];
    QS_CHECK_INT(qs_eig((size_t)n, &a[0][0], NM, balance, re, im), QS_OK);
    check_order(n, re, im);
    bool used[NM] = { false };
    double worst = 0;
    for (int i = 0; i < n; i++) {
        int best = -1;
        double bd = (double)INFINITY;
        for (int j = 0; j < n; j++)
            if (!used[j]) {
                const double d = hypot(re[i] - ere[j], im[i] - eim[j]);
                if (d < bd) {
                    bd = d;
                    best = j;
                }
            }
        used[best] = true;
        worst = fmax(worst, bd / fmax(1.0, hypot(ere[best], eim[best])));
    }
    return worst;
}

/* Both with and without balancing, tolerance tol, recorded in family f. */
static void check_eigs(int f, int n, mat a, const double *ere, const double *eim, double tol)
{
    for (int b = 0; b < 2; b++) {
        const double err = eig_error(n, a, b == 1, ere, eim);
        note_err(f, err);
        QS_CHECK(err <= tol);
        if (err > tol)
            fprintf(stderr, "  %s (balance %d): error %.3g > %.3g\n", family_name[f], b, err, tol);
    }
}

/* ----------------------------------------------------------------- eigenvalues --- */

static void test_diagonal(void)
{
    mat a;
    zero(a);
    double ere[NM], eim[NM] = { 0 };
    for (int i = 0; i < NM; i++) {
        ere[i] = (double)(i - 8) * 1.25 + (i % 3 == 0 ? 0.1 : 0.0);
        a[i][i] = ere[i];
    }
    check_eigs(F_DIAG, NM, a, ere, eim, 0.0); /* exact, with and without balancing */
    /* and in the documented order, bit-exact */
    double re[NM], im[NM];
    QS_CHECK_INT(qs_eig(NM, &a[0][0], NM, false, re, im), QS_OK);
    QS_CHECK(re[0] == ere[NM - 1] && re[NM - 1] == ere[0] && im[3] == 0);
    /* n = 1 and a compact (lda = n) layout */
    const double one[1] = { -3.5 };
    QS_CHECK_INT(qs_eig(1, one, 1, true, re, im), QS_OK);
    QS_CHECK(re[0] == -3.5 && im[0] == 0);
    const double two[4] = { 0, 0, 0, 0 };
    QS_CHECK_INT(qs_eig(2, two, 2, false, re, im), QS_OK);
    QS_CHECK(re[0] == 0 && re[1] == 0 && im[0] == 0 && im[1] == 0);
}

static void test_triangular(void)
{
    uint64_t s = 11;
    mat up, lo;
    zero(up);
    zero(lo);
    double ere[12], eim[12] = { 0 };
    for (int i = 0; i < 12; i++) {
        ere[i] = 3.0 - 0.5 * i;
        up[i][i] = lo[i][i] = ere[i];
        for (int j = i + 1; j < 12; j++) {
            up[i][j] = 2 * lcg(&s);
            lo[j][i] = 2 * lcg(&s);
        }
    }
    /* Upper triangular is already Hessenberg with zero subdiagonal: exact either way.
       Lower triangular without balancing goes through the whole Hessenberg + QR. */
    check_eigs(F_TRI, 12, up, ere, eim, 0.0);
    check_eigs(F_TRI, 12, lo, ere, eim, 1e-9);
    QS_CHECK(eig_error(12, lo, true, ere, eim) == 0.0); /* isolated by the permutations */
}

static void test_companion(void)
{
    mat a;
    /* (x-1)(x-2)(x-3)(x-4) = x^4 - 10x^3 + 35x^2 - 50x + 24 */
    const double c4[4] = { 24, -50, 35, -10 };
    const double r4[4] = { 1, 2, 3, 4 }, z4[4] = { 0 };
    companion(4, c4, a);
    check_eigs(F_COMPANION, 4, a, r4, z4, 1e-9);
    /* (x^2 + 1)(x - 2) = x^3 - 2x^2 + x - 2 */
    const double c3[3] = { -2, 1, -2 };
    const double r3[3] = { 2, 0, 0 }, i3[3] = { 0, 1, -1 };
    companion(3, c3, a);
    check_eigs(F_COMPANION, 3, a, r3, i3, 1e-9);
    /* x^5 - 1: a cyclic permutation matrix, orthogonal, where the standard shifts are 0
       and QR stands still; only the exceptional shift gets it going. */
    const double c5[5] = { -1, 0, 0, 0, 0 };
    double r5[5], i5[5];
    for (int k = 0; k < 5; k++) {
        r5[k] = cos(2 * PI * k / 5);
        i5[k] = sin(2 * PI * k / 5);
    }
    companion(5, c5, a);
    check_eigs(F_COMPANION, 5, a, r5, i5, 1e-9);
    /* (x+1)(x^2 - 2x + 5) = x^3 - x^2 + 3x + 5: -1, 1 +- 2i */
    const double cc[3] = { 5, 3, -1 };
    const double rc[3] = { -1, 1, 1 }, ic[3] = { 0, 2, -2 };
    companion(3, cc, a);
    check_eigs(F_COMPANION, 3, a, rc, ic, 1e-9);
    /* (x-1)(x-2)...(x-8): coefficients up to 40320, roots condition ~1e5 */
    double p[9] = { 1, 0, 0, 0, 0, 0, 0, 0, 0 }; /* ascending, p[deg] = 1 */
    for (int r = 1; r <= 8; r++) {               /* multiply by (x - r) */
        for (int k = r; k >= 1; k--)
            p[k] = p[k - 1] - r * p[k];
        p[0] = -r * p[0];
    }
    double r8[8], z8[8] = { 0 };
    for (int k = 0; k < 8; k++)
        r8[k] = k + 1;
    companion(8, p, a);
    check_eigs(F_COMPANION, 8, a, r8, z8, 1e-9);
}

static void test_rotation_blocks(void)
{
    mat a, q, b;
    zero(a);
    put_rotation(a, 0, 0.5, 2.0);
    put_rotation(a, 2, -1.0, 0.25);
    a[4][4] = 1.5;
    put_rotation(a, 5, 0.0, 3.0);
    a[7][7] = -0.7;
    put_rotation(a, 8, 0.5, 1.0); /* same real part as the first pair */
    const double ere[10] = { 0.5, 0.5, -1, -1, 1.5, 0, 0, -0.7, 0.5, 0.5 };
    const double eim[10] = { 2, -2, 0.25, -0.25, 0, 3, -3, 0, 1, -1 };
    check_eigs(F_ROTATION, 10, a, ere, eim, 1e-12);
    random_orthogonal(10, 77, q);
    ortho_similar(10, q, a, b);
    check_eigs(F_ROTATION, 10, b, ere, eim, 1e-9);
    /* order: 1.5; 0.5 +- 1i before 0.5 +- 2i (|im| ascending); 0 +- 3i; -0.7; -1 +- .25i */
    double re[10], im[10];
    QS_CHECK_INT(qs_eig(10, &a[0][0], NM, true, re, im), QS_OK);
    QS_CHECK(re[0] == 1.5 && im[1] == 1 && im[2] == -1 && im[3] == 2 && im[5] == 3);
    QS_CHECK(re[7] == -0.7 && re[8] == -1 && im[8] == 0.25);
}

static void test_orthogonal_similarity(void)
{
    const int n = NM;
    mat d, q, a;
    zero(d);
    double ere[NM], eim[NM] = { 0 };
    for (int i = 0; i < n; i++) {
        ere[i] = 10.0 * cos(0.37 * i + 0.1); /* distinct, both signs */
        d[i][i] = ere[i];
    }
    random_orthogonal(n, 12345, q);
    ortho_similar(n, q, d, a);
    check_eigs(F_ORTHO, n, a, ere, eim, 1e-9);
    /* 12 x 12 with a zero eigenvalue (absolute error) */
    zero(d);
    for (int i = 0; i < 12; i++) {
        ere[i] = i == 5 ? 0.0 : (double)(i - 5) * 0.75;
        d[i][i] = ere[i];
    }
    random_orthogonal(12, 99, q);
    ortho_similar(12, q, d, a);
    check_eigs(F_ORTHO, 12, a, ere, eim, 1e-9);
}

static void test_integer_similarity(void)
{
    /* Non-normal dense matrices with exactly known eigenvalues, incl. complex pairs. */
    mat d, a;
    zero(d);
    for (int i = 0; i < 6; i++)
        d[i][i] = i - 2; /* -2 .. 3 */
    put_rotation(d, 6, 1.0, 2.0);
    d[8][8] = 5;
    integer_similar(9, 4242, d, a);
    const double ere[9] = { -2, -1, 0, 1, 2, 3, 1, 1, 5 };
    const double eim[9] = { 0, 0, 0, 0, 0, 0, 2, -2, 0 };
    check_eigs(F_SIMILAR, 9, a, ere, eim, 1e-9);
}

static void test_graded(void)
{
    /* D A D^-1 with D = diag(2^(4i)): exact (powers of two), entries from 2^-64 to 2^64
       times those of A. Balancing undoes the grading; the eigenvalues are A's. */
    mat d, a, g;
    zero(d);
    for (int i = 0; i < 6; i++)
        d[i][i] = 0.5 * i - 1.0;
    put_rotation(d, 6, -0.5, 1.25);
    integer_similar(8, 909, d, a);
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++)
            g[i][j] = ldexp(a[i][j], 4 * (i - j));
    const double ere[8] = { -1, -0.5, 0, 0.5, 1, 1.5, -0.5, -0.5 };
    const double eim[8] = { 0, 0, 0, 0, 0, 0, 1.25, -1.25 };
    const double err = eig_error(8, g, true, ere, eim);
    note_err(F_GRADED, err);
    QS_CHECK(err <= 1e-9);
    printf("graded 8 x 8: error %.2e balanced, %.2e without\n", err,
           eig_error(8, g, false, ere, eim));
}

static void test_cyclic_permutation(void)
{
    /* e_i -> e_(i+1 mod n): the n-th roots of unity; orthogonal, where the standard
       shifts stall and only the exceptional ones make progress (n = 17: odd, one real) */
    for (int n = 2; n <= NM; n += 5) {
        mat a;
        zero(a);
        for (int i = 0; i < n; i++)
            a[(i + 1) % n][i] = 1;
        double ere[NM], eim[NM];
        for (int k = 0; k < n; k++) {
            ere[k] = cos(2 * PI * k / n);
            eim[k] = sin(2 * PI * k / n);
        }
        for (int b = 0; b < 2; b++) {
            const double err = eig_error(n, a, b == 1, ere, eim);
            note_err(F_PERM, err);
            QS_CHECK(err <= 1e-9);
        }
    }
}

/*
 * Random dense matrices of every size, both with and without balancing: the power sums
 * of the eigenvalues must equal the traces of the powers, sum lambda^p = tr(A^p),
 * p = 1, 2, 3 (Newton's identities; tr A^p is computed directly from A).
 */
static void test_trace_identities(void)
{
    uint64_t s = 2025;
    double worst = 0;
    for (int n = 1; n <= NM; n++)
        for (int rep = 0; rep < 6; rep++) {
            mat a, a2, a3;
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++)
                    a[i][j] = lcg(&s) * (rep % 3 == 2 ? 1e3 : 1.0);
            mul(n, a, a, a2);
            mul(n, a2, a, a3);
            double t[4] = { 0, 0, 0, 0 }, fro = 0;
            for (int i = 0; i < n; i++) {
                t[1] += a[i][i];
                t[2] += a2[i][i];
                t[3] += a3[i][i];
                for (int j = 0; j < n; j++)
                    fro += a[i][j] * a[i][j];
            }
            fro = sqrt(fro);
            for (int b = 0; b < 2; b++) {
                double re[NM], im[NM];
                QS_CHECK_INT(qs_eig((size_t)n, &a[0][0], NM, b == 1, re, im), QS_OK);
                check_order(n, re, im);
                double p1 = 0, p2 = 0, p3 = 0;
                for (int i = 0; i < n; i++) {
                    p1 += re[i];
                    p2 += re[i] * re[i] - im[i] * im[i];
                    p3 += re[i] * (re[i] * re[i] - 3 * im[i] * im[i]);
                }
                const double e =
                    fmax(fabs(p1 - t[1]) / fro,
                         fmax(fabs(p2 - t[2]) / (fro * fro), fabs(p3 - t[3]) / (fro * fro * fro)));
                worst = fmax(worst, e);
            }
        }
    printf("sum lambda^p = tr A^p, random n = 1..17: worst error %.2e ||A||_F^p\n", worst);
    QS_CHECK(worst <= 1e-12);
}

/* ------------------------------------------------------------------- structure --- */

/* The single group of a matrix with one distinct real eigenvalue. */
static void check_one_group(int n, mat a, double lambda, size_t alg, size_t geom, size_t chain,
                            double rtol, double mean_tol)
{
    qs_eig_group g[NM];
    size_t ng = 0;
    double re[NM], im[NM];
    QS_CHECK_INT(qs_eig_structure((size_t)n, &a[0][0], NM, rtol, g, &ng, re, im), QS_OK);
    QS_CHECK_INT(ng, 1);
    QS_CHECK_INT(g[0].alg, alg);
    QS_CHECK_INT(g[0].geom, geom);
    QS_CHECK_INT(g[0].chain, chain);
    QS_CHECK(g[0].im == 0.0);
    QS_CHECK_NEAR(g[0].re, lambda, mean_tol);
    note_err(F_DEFECT_MEAN, fabs(g[0].re - lambda) / fmax(1.0, fabs(lambda)));
    /* every eigenvalue within the reported spread of the mean */
    bool inside = true;
    for (int i = 0; i < n; i++)
        inside = inside && hypot(re[i] - g[0].re, im[i]) <= g[0].spread * (1 + 1e-12);
    QS_CHECK(inside);
}

/* Largest distance of the individual eigenvalues of a from lambda (QR's scatter). */
static double scatter(int n, mat a, bool balance, double lambda)
{
    double re[NM], im[NM], s = 0;
    QS_CHECK_INT(qs_eig((size_t)n, &a[0][0], NM, balance, re, im), QS_OK);
    for (int i = 0; i < n; i++)
        s = fmax(s, hypot(re[i] - lambda, im[i]));
    return s;
}

static void test_jordan_block(void)
{
    mat j, a, q;
    zero(j);
    put_jordan(j, 0, 4, 2.0);
    check_one_group(4, j, 2.0, 4, 1, 4, 0, 0.0); /* triangular: exact */

    /* dense, exactly similar (integer V): QR scatters the 4 by ~eps^(1/4) */
    integer_similar(4, 31, j, a);
    check_one_group(4, a, 2.0, 4, 1, 4, 0, 1e-12);
    const double s1 = scatter(4, a, true, 2.0);
    QS_CHECK(s1 > 1e-8 && s1 < 1e-2);

    /* orthogonal similarity: A itself now carries round-off, still recognised */
    random_orthogonal(4, 5, q);
    ortho_similar(4, q, j, a);
    check_one_group(4, a, 2.0, 4, 1, 4, 0, 1e-12);
    const double s2 = scatter(4, a, true, 2.0);
    printf("J_4(2): QR scatter %.2e (integer similarity), %.2e (orthogonal)\n", s1, s2);

    /* J_4(2) next to a semisimple double eigenvalue -1 (with a coupling between them)
       in a dense 6 x 6 */
    zero(j);
    put_jordan(j, 0, 4, 2.0);
    j[4][4] = -1;
    j[5][5] = -1; /* -1 twice, semisimple: geom 2, chain 1 */
    j[0][5] = 1;  /* coupling that does not change the structure */
    integer_similar(6, 8, j, a);
    qs_eig_group g[NM];
    size_t ng = 0;
    QS_CHECK_INT(qs_eig_structure(6, &a[0][0], NM, 0, g, &ng, NULL, NULL), QS_OK);
    QS_CHECK_INT(ng, 2);
    QS_CHECK_NEAR(g[0].re, 2.0, 1e-12);
    QS_CHECK(g[0].alg == 4 && g[0].geom == 1 && g[0].chain == 4);
    QS_CHECK_NEAR(g[1].re, -1.0, 1e-12);
    QS_CHECK(g[1].alg == 2 && g[1].geom == 2 && g[1].chain == 1);
}

static void test_nilpotent(void)
{
    /* diag(J_2(0), J_3(0), 0): alg 6, geom 3 (three blocks), chain 3 */
    mat j, a;
    zero(j);
    put_jordan(j, 0, 2, 0.0);
    put_jordan(j, 2, 3, 0.0);
    check_one_group(6, j, 0.0, 6, 3, 3, 0, 0.0);
    integer_similar(6, 2024, j, a);
    check_one_group(6, a, 0.0, 6, 3, 3, 0, 1e-12);
    printf("diag(J_2(0), J_3(0), 0), integer similarity: QR scatter %.2e\n",
           scatter(6, a, true, 0.0));
    /* the zero matrix and a multiple of I */
    zero(a);
    check_one_group(5, a, 0.0, 5, 5, 1, 0, 0.0);
    eye(5, a);
    check_one_group(5, a, 1.0, 5, 5, 1, 0, 0.0);
}

/* The paper model's A at hover, state order x vx y vy z vz phi dphi theta dtheta psi dpsi. */
enum { SX, SVX, SY, SVY, SZ, SVZ, SPHI, SDPHI, STH, SDTH, SPSI, SDPSI, NS };
static const double G = 9.80665;

static void hover_a(mat a)
{
    zero(a);
    a[SX][SVX] = a[SY][SVY] = a[SZ][SVZ] = 1;
    a[SPHI][SDPHI] = a[STH][SDTH] = a[SPSI][SDPSI] = 1;
    a[SVY][STH] = G; /* d(ddy)/d(theta) = U1 cos(phi) cos(theta) / M = g at hover */
}

static void test_hover_structure(void)
{
    mat a, q, b;
    hover_a(a);
    /* rank(A) = 7, so geom = 12 - 7 = 5; y, vy, theta, dtheta is a chain of 4 */
    check_one_group(NS, a, 0.0, 12, 5, 4, 0, 0.0);
    double re[NM], im[NM];
    QS_CHECK_INT(qs_eig(NS, &a[0][0], NM, true, re, im), QS_OK);
    bool zeros = true;
    for (int i = 0; i < NS; i++)
        zeros = zeros && re[i] == 0 && im[i] == 0;
    QS_CHECK(zeros); /* balancing isolates all 12: exact */
    /* (in this state order A is strictly upper triangular, so even the unbalanced QR
       has nothing to do) */
    QS_CHECK(scatter(NS, a, false, 0.0) == 0.0);
    /* hidden by a random rotation of the state space: the structure is still found */
    random_orthogonal(NS, 2718, q);
    ortho_similar(NS, q, a, b);
    check_one_group(NS, b, 0.0, 12, 5, 4, 0, 1e-12);
    printf("hover A rotated: QR scatter %.2e\n", scatter(NS, b, true, 0.0));
}

static void test_complex_structure(void)
{
    mat j, a;
    /* R = [[a, -b], [b, a]]; [[R, I], [0, R]] is a complex Jordan block of size 2 */
    zero(j);
    put_rotation(j, 0, 1.0, 2.0);
    put_rotation(j, 2, 1.0, 2.0);
    j[0][2] = j[1][3] = 1;
    j[4][4] = 3;
    put_rotation(j, 5, 1.0, 2.0); /* a third copy, semisimple */
    integer_similar(7, 55, j, a);
    qs_eig_group g[NM];
    size_t ng = 0;
    QS_CHECK_INT(qs_eig_structure(7, &a[0][0], NM, 0, g, &ng, NULL, NULL), QS_OK);
    QS_CHECK_INT(ng, 2);
    QS_CHECK_NEAR(g[0].re, 3.0, 1e-12);
    QS_CHECK(g[0].im == 0 && g[0].alg == 1);
    QS_CHECK_NEAR(g[1].re, 1.0, 1e-12);
    QS_CHECK_NEAR(g[1].im, 2.0, 1e-12);
    QS_CHECK_INT(g[1].alg, 3);
    QS_CHECK_INT(g[1].geom, 2);
    QS_CHECK_INT(g[1].chain, 2);
    note_err(F_DEFECT_MEAN, hypot(g[1].re - 1.0, g[1].im - 2.0) / sqrt(5.0));

    /* two identical rotation blocks: alg 2, geom 2 (A - aI is b times a complex
       structure, the Q = 0 path) */
    zero(j);
    put_rotation(j, 0, 0.5, 1.5);
    put_rotation(j, 2, 0.5, 1.5);
    QS_CHECK_INT(qs_eig_structure(4, &j[0][0], NM, 0, g, &ng, NULL, NULL), QS_OK);
    QS_CHECK_INT(ng, 1);
    QS_CHECK(g[0].alg == 2 && g[0].geom == 2 && g[0].chain == 1);
    QS_CHECK(g[0].re == 0.5 && g[0].im == 1.5);
}

static void test_mixed_structure(void)
{
    /* J_3(-1), J_2(0.5), 0.5, the pair 0.2 +- 1.5i, 3 (n = 9): four groups */
    mat j, a;
    zero(j);
    put_jordan(j, 0, 3, -1.0);
    put_jordan(j, 3, 2, 0.5);
    j[5][5] = 0.5;
    put_rotation(j, 6, 0.25, 1.5);
    j[8][8] = 3;
    integer_similar(9, 777, j, a);
    qs_eig_group g[NM];
    size_t ng = 0;
    QS_CHECK_INT(qs_eig_structure(9, &a[0][0], NM, 0, g, &ng, NULL, NULL), QS_OK);
    QS_CHECK_INT(ng, 4);
    if (ng == 4) {
        QS_CHECK_NEAR(g[0].re, 3.0, 1e-12);
        QS_CHECK(g[0].alg == 1 && g[0].geom == 1 && g[0].chain == 1);
        QS_CHECK_NEAR(g[1].re, 0.5, 1e-12);
        QS_CHECK(g[1].alg == 3 && g[1].geom == 2 && g[1].chain == 2 && g[1].im == 0);
        QS_CHECK_NEAR(g[2].re, 0.25, 1e-12);
        QS_CHECK_NEAR(g[2].im, 1.5, 1e-12);
        QS_CHECK(g[2].alg == 1);
        QS_CHECK_NEAR(g[3].re, -1.0, 1e-12);
        QS_CHECK(g[3].alg == 3 && g[3].geom == 1 && g[3].chain == 3);
    }

    /* Close but distinct and well conditioned (normal matrix): 1, 1 + 1e-6, 1 + 2e-6
       are not merged, whatever their distance in units of eps^(1/3). */
    mat d, q;
    zero(d);
    d[0][0] = 1;
    d[1][1] = 1 + 1e-6;
    d[2][2] = 1 + 2e-6;
    d[3][3] = -2;
    random_orthogonal(4, 3, q);
    ortho_similar(4, q, d, a);
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, 0, g, &ng, NULL, NULL), QS_OK);
    QS_CHECK_INT(ng, 4);
    /* ... but with a relative uncertainty of 1e-3 they are one eigenvalue (the matrix is
       within 1e-3 ||A|| of one with a triple eigenvalue 1 + 1e-6): semisimple */
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, 1e-3, g, &ng, NULL, NULL), QS_OK);
    QS_CHECK_INT(ng, 2);
    QS_CHECK(g[0].alg == 3 && g[0].geom == 3 && g[0].chain == 1);
}

/*
 * Random Jordan structures: up to 4 distinct eigenvalues (one of them sometimes a complex
 * pair), each with 1-3 blocks of size 1-4, n <= 17, hidden by a random orthogonal
 * similarity (so A also carries round-off). Every group must come back with its exact
 * multiplicities and chain length.
 */
static void test_random_jordan(void)
{
    uint64_t s = 314159;
    int bad = 0, trials = 300;
    for (int t = 0; t < trials; t++) {
        mat j, q, a;
        zero(j);
        int n = 0, nd = 1 + (int)((lcg(&s) + 1) * 2);
        nd = nd > 4 ? 4 : nd;
        double val[4];
        int alg[4] = { 0 }, geom[4] = { 0 }, chain[4] = { 0 };
        bool cplx[4];
        for (int d = 0; d < nd; d++) {
            val[d] = d * 1.5 - 1.0;
            cplx[d] = d == 1 && t % 3 == 0;
        }
        for (int d = 0; d < nd; d++) {
            int nb = 1 + (int)((lcg(&s) + 1) * 1.5);
            nb = nb > 3 ? 3 : nb;
            for (int b = 0; b < nb; b++) {
                int k = 1 + (int)((lcg(&s) + 1) * 2);
                k = k > 4 ? 4 : k;
                const int size = cplx[d] ? 2 * k : k;
                if (n + size > NM)
                    break;
                for (int i = 0; i < k; i++) {
                    if (cplx[d]) { /* [[R, I], [0, R]] chains of 2 x 2 blocks */
                        put_rotation(j, n + 2 * i, val[d], 1.0);
                        if (i + 1 < k)
                            j[n + 2 * i][n + 2 * i + 2] = j[n + 2 * i + 1][n + 2 * i + 3] = 1;
                    } else {
                        j[n + i][n + i] = val[d];
                        if (i + 1 < k)
                            j[n + i][n + i + 1] = 1;
                    }
                }
                n += size;
                alg[d] += k;
                geom[d]++;
                chain[d] = k > chain[d] ? k : chain[d];
            }
        }
        int distinct = 0;
        for (int d = 0; d < nd; d++)
            distinct += alg[d] > 0;
        random_orthogonal(n, 1000 + (uint64_t)t, q);
        ortho_similar(n, q, j, a);
        qs_eig_group g[NM];
        size_t ng = 0;
        bool ok = qs_eig_structure((size_t)n, &a[0][0], NM, 0, g, &ng, NULL, NULL) == QS_OK &&
                  (int)ng == distinct;
        for (size_t i = 0; ok && i < ng; i++) {
            int d = -1;
            for (int dd = 0; dd < nd; dd++)
                if (alg[dd] > 0 && fabs(g[i].re - val[dd]) < 1e-9 &&
                    (cplx[dd] ? fabs(g[i].im - 1.0) < 1e-9 : g[i].im == 0))
                    d = dd;
            ok = d >= 0 && (int)g[i].alg == alg[d] && (int)g[i].geom == geom[d] &&
                 (int)g[i].chain == chain[d];
            if (d >= 0)
                note_err(F_DEFECT_MEAN, hypot(g[i].re - val[d], g[i].im - (cplx[d] ? 1 : 0)) /
                                            fmax(1.0, fabs(val[d])));
        }
        bad += !ok;
    }
    QS_CHECK_INT(bad, 0);
}

/* ------------------------------------------------------------------------ rank --- */

static size_t rank_of(size_t m, size_t n, const double *a, size_t lda, double rtol)
{
    size_t r = 999;
    QS_CHECK_INT(qs_mat_rank(m, n, a, lda, rtol, &r, NULL), QS_OK);
    return r;
}

static void test_rank(void)
{
    static double w[NM][QS_MAT_MAX_COLS]; /* static: only to keep the test's stack small */
    uint64_t s = 1;
    /* full rank random: square, tall, wide */
    for (int i = 0; i < NM; i++)
        for (int j = 0; j < QS_MAT_MAX_COLS; j++)
            w[i][j] = lcg(&s);
    QS_CHECK_INT(rank_of(12, 12, &w[0][0], QS_MAT_MAX_COLS, 0), 12);
    QS_CHECK_INT(rank_of(17, 17, &w[0][0], QS_MAT_MAX_COLS, 0), 17);
    QS_CHECK_INT(rank_of(17, 5, &w[0][0], QS_MAT_MAX_COLS, 0), 5);
    QS_CHECK_INT(rank_of(8, 68, &w[0][0], QS_MAT_MAX_COLS, 0), 8);
    double rd[NM];
    size_t r;
    QS_CHECK_INT(qs_mat_rank(17, 68, &w[0][0], QS_MAT_MAX_COLS, 0, &r, rd), QS_OK);
    QS_CHECK_INT(r, 17);
    bool dec = true;
    for (int k = 1; k < 17; k++)
        dec = dec && rd[k] <= rd[k - 1] * (1 + 1e-12);
    QS_CHECK(dec);

    /* duplicated column */
    double a[NM][NM];
    for (int i = 0; i < 10; i++)
        for (int j = 0; j < 10; j++)
            a[i][j] = lcg(&s);
    for (int i = 0; i < 10; i++)
        a[i][7] = a[i][2];
    QS_CHECK_INT(rank_of(10, 10, &a[0][0], NM, 0), 9);

    /* 12 x 3 times 3 x 12: rank 3; rdiag shows the gap */
    double u[12][3], v[3][12];
    for (int i = 0; i < 12; i++)
        for (int k = 0; k < 3; k++) {
            u[i][k] = lcg(&s);
            v[k][i] = lcg(&s);
        }
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            a[i][j] = u[i][0] * v[0][j] + u[i][1] * v[1][j] + u[i][2] * v[2][j];
    QS_CHECK_INT(qs_mat_rank(12, 12, &a[0][0], NM, 0, &r, rd), QS_OK);
    QS_CHECK_INT(r, 3);
    printf("rank of (12x3)(3x12): |R_33| / |R_11| = %.2e, |R_44| / |R_11| = %.2e\n", rd[2] / rd[0],
           rd[3] / rd[0]);

    /* 12 x 48 (controllability-shaped) of rank 9: (12 x 9)(9 x 48), scaled by 1e6 */
    double u9[12][9];
    for (int i = 0; i < 12; i++)
        for (int k = 0; k < 9; k++)
            u9[i][k] = lcg(&s);
    double v9[9][48];
    for (int k = 0; k < 9; k++)
        for (int j = 0; j < 48; j++)
            v9[k][j] = lcg(&s);
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 48; j++) {
            double t = 0;
            for (int k = 0; k < 9; k++)
                t += u9[i][k] * v9[k][j];
            w[i][j] = 1e6 * t;
        }
    QS_CHECK_INT(rank_of(12, 48, &w[0][0], QS_MAT_MAX_COLS, 0), 9);
    /* and full rank 12 when the factors are 12 x 12, 12 x 48 */
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 48; j++)
            w[i][j] = lcg(&s);
    QS_CHECK_INT(rank_of(12, 48, &w[0][0], QS_MAT_MAX_COLS, 0), 12);

    /* caller's tolerance: singular values 1, 1e-8, 1e-12 behind an orthogonal rotation */
    mat d, q, b;
    zero(d);
    d[0][0] = 1;
    d[1][1] = 1e-8;
    d[2][2] = 1e-12;
    random_orthogonal(3, 17, q);
    ortho_similar(3, q, d, b);
    QS_CHECK_INT(rank_of(3, 3, &b[0][0], NM, 0), 3);
    QS_CHECK_INT(rank_of(3, 3, &b[0][0], NM, 1e-10), 2);
    QS_CHECK_INT(rank_of(3, 3, &b[0][0], NM, 1e-6), 1);

    /* zero matrix; single entry; a lone column */
    zero(a);
    QS_CHECK_INT(qs_mat_rank(5, 7, &a[0][0], NM, 0, &r, rd), QS_OK);
    QS_CHECK(r == 0 && rd[0] == 0 && rd[4] == 0);
    a[3][6] = -1e-300; /* tiny but exact: rank 1, |R_11| in the input's units */
    QS_CHECK_INT(qs_mat_rank(5, 7, &a[0][0], NM, 0, &r, rd), QS_OK);
    QS_CHECK(r == 1 && rd[0] == 1e-300);
    /* hover A: rank 7 */
    hover_a(b);
    QS_CHECK_INT(rank_of(NS, NS, &b[0][0], NM, 0), 7);
}

/* ------------------------------------------------------------ controllability --- */

static size_t ctrb_of(size_t n, size_t m, mat a, const double *b, size_t ldb)
{
    size_t r = 999;
    QS_CHECK_INT(qs_mat_ctrb_rank(n, m, &a[0][0], NM, b, ldb, 0, &r), QS_OK);
    return r;
}

static void test_ctrb(void)
{
    mat a;
    double b[NM][4];
    /* diagonal A, B misses state 3: that mode is unreachable */
    zero(a);
    for (int i = 0; i < 5; i++)
        a[i][i] = i + 1;
    for (int i = 0; i < 5; i++)
        b[i][0] = i == 3 ? 0 : 1;
    QS_CHECK_INT(ctrb_of(5, 1, a, &b[0][0], 4), 4);
    b[3][0] = 0.5;
    QS_CHECK_INT(ctrb_of(5, 1, a, &b[0][0], 4), 5);
    /* repeated eigenvalue with one input: never controllable (rank 1 of the pair) */
    zero(a);
    a[0][0] = a[1][1] = 2;
    b[0][0] = 1;
    b[1][0] = 1;
    QS_CHECK_INT(ctrb_of(2, 1, a, &b[0][0], 4), 1);

    /* chain of integrators x_i' = x_(i+1), input at the end: controllable; at the start:
       only x_1 reachable. Scaled by 1e3 (A^16 B would be 1e48 times B unscaled). */
    for (int scale = 0; scale < 2; scale++) {
        const double k = scale ? 1e3 : 1.0;
        zero(a);
        for (int i = 0; i + 1 < NM; i++)
            a[i][i + 1] = k;
        for (int i = 0; i < NM; i++)
            b[i][0] = i == NM - 1 ? 1 : 0;
        QS_CHECK_INT(ctrb_of(NM, 1, a, &b[0][0], 4), NM);
        for (int i = 0; i < NM; i++)
            b[i][0] = i == 0 ? 1 : 0;
        QS_CHECK_INT(ctrb_of(NM, 1, a, &b[0][0], 4), 1);
    }

    /* The paper model at hover, inputs the four rotor speeds linearised at Omega0: thrust
       U1 = b sum W_i, dU1/dOmega_i = 2 b Omega0; the gyroscopic terms vanish (rates 0). */
    const double bt = 3.788e-6, M = 1.0137, l = 0.209275, d = 9.09e-8;
    const double ix = 0.034, iy = 0.035, iz = 3.086, om0 = 809.9908;
    QS_CHECK_NEAR(4 * bt * om0 * om0, M * G, 1e-4); /* Omega0 is the hover speed */
    static const double roll[4] = { 1, 1, -1, -1 }, pitch[4] = { -1, 1, 1, -1 },
                        yaw[4] = { -1, 1, -1, 1 };
    hover_a(a);
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < 4; j++)
            b[i][j] = 0;
    for (int j = 0; j < 4; j++) {
        b[SVZ][j] = 2 * bt * om0 / M;
        b[SDPHI][j] = l * bt * 2 * om0 * roll[j] / ix;
        b[SDTH][j] = l * bt * 2 * om0 * pitch[j] / iy;
        b[SDPSI][j] = d * 2 * om0 * yaw[j] / iz;
    }
    QS_CHECK_INT(ctrb_of(NS, 4, a, &b[0][0], 4), 10); /* x, vx unreachable */
    /* coupling x to a tilt angle (as a linearisation away from this model's ddx =
       U1 sin(phi) sin(theta) / M, quadratic at hover, would) makes all 12 reachable */
    a[SVX][SPHI] = -G;
    QS_CHECK_INT(ctrb_of(NS, 4, a, &b[0][0], 4), 12);
    /* the collective alone (one input: all four rotors together) reaches only z, vz */
    hover_a(a);
    double col[NS];
    for (int i = 0; i < NS; i++)
        col[i] = b[i][0] + b[i][1] + b[i][2] + b[i][3];
    QS_CHECK_INT(ctrb_of(NS, 1, a, col, 1), 2);
}

/* -------------------------------------------------------------------- errors --- */

static void test_errors(void)
{
    mat a;
    eye(4, a);
    double re[NM], im[NM];
    size_t r = 0, ng = 0;
    qs_eig_group g[NM];
    QS_CHECK_INT(qs_eig(0, &a[0][0], NM, true, re, im), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig(18, &a[0][0], NM, true, re, im), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig(4, &a[0][0], 3, true, re, im), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig(4, NULL, NM, true, re, im), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig(4, &a[0][0], NM, true, NULL, im), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_rank(0, 4, &a[0][0], NM, 0, &r, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_rank(18, 4, &a[0][0], NM, 0, &r, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_rank(4, QS_MAT_MAX_COLS + 1, &a[0][0], QS_MAT_MAX_COLS + 1, 0, &r, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_rank(4, 4, &a[0][0], NM, 1.0, &r, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_rank(4, 4, &a[0][0], NM, (double)NAN, &r, NULL), QS_ERR_NONFINITE);
    QS_CHECK_INT(qs_mat_rank(4, 4, &a[0][0], NM, 0, NULL, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_ctrb_rank(4, QS_CTRB_MAX_INPUTS + 1, &a[0][0], NM, &a[0][0], NM, 0, &r), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_ctrb_rank(4, 0, &a[0][0], NM, &a[0][0], NM, 0, &r), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_ctrb_rank(18, 1, &a[0][0], NM, &a[0][0], NM, 0, &r), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, 0, NULL, &ng, NULL, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, 0, g, &ng, re, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, 2.0, g, &ng, NULL, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, (double)INFINITY, g, &ng, NULL, NULL),
                 QS_ERR_NONFINITE);
    /* non-finite entries; the outputs stay untouched */
    a[2][1] = (double)NAN;
    re[0] = 42;
    QS_CHECK_INT(qs_eig(4, &a[0][0], NM, true, re, im), QS_ERR_NONFINITE);
    QS_CHECK(re[0] == 42);
    a[2][1] = -(double)INFINITY;
    QS_CHECK_INT(qs_mat_rank(4, 4, &a[0][0], NM, 0, &r, NULL), QS_ERR_NONFINITE);
    QS_CHECK_INT(qs_eig_structure(4, &a[0][0], NM, 0, g, &ng, NULL, NULL), QS_ERR_NONFINITE);
    double b[4] = { 1, 1, 1, 1 };
    QS_CHECK_INT(qs_mat_ctrb_rank(4, 1, &a[0][0], NM, b, 1, 0, &r), QS_ERR_NONFINITE);
    a[2][1] = 0;
    b[1] = (double)NAN;
    QS_CHECK_INT(qs_mat_ctrb_rank(4, 1, &a[0][0], NM, b, 1, 0, &r), QS_ERR_NONFINITE);
    QS_CHECK(qs_mat_rank_default_rtol(12, 48) == 480 * DBL_EPSILON);
}

/* Huge and tiny scales: everything is scale-invariant (power-of-two normalisation). */
static void test_scaling(void)
{
    mat j, a;
    zero(j);
    put_jordan(j, 0, 3, 1.0);
    j[3][3] = -2;
    integer_similar(4, 6, j, a);
    for (int e = -1; e <= 1; e += 2) {
        const double f = e < 0 ? 1e-200 : 1e200;
        mat b;
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                b[r][c] = a[r][c] * f;
        qs_eig_group g[NM];
        size_t ng = 0;
        QS_CHECK_INT(qs_eig_structure(4, &b[0][0], NM, 0, g, &ng, NULL, NULL), QS_OK);
        QS_CHECK_INT(ng, 2);
        QS_CHECK(fabs(g[0].re / f - 1.0) < 1e-12 && g[0].alg == 3 && g[0].chain == 3);
        QS_CHECK(fabs(g[1].re / f + 2.0) < 1e-12 && g[1].alg == 1);
    }
}

/* ----------------------------------------------------------------- expm --- */

/* Worst errors of qs_mat_expm per check, printed at the end. */
static double expm_err_rot, expm_err_diag, expm_err_jordan, expm_err_inverse, expm_err_semi,
    expm_err_hover;

/* out = exp(t a) (n x n in mat storage), expecting QS_OK. */
static void expm_of(int n, mat a, double t, mat out)
{
    QS_CHECK_INT(qs_mat_expm((size_t)n, &a[0][0], NM, t, &out[0][0], NM), QS_OK);
}

/* exp of the rotation generator [[0, -w], [w, 0]] t is the rotation by w t (a closed form
   of the series); large w t exercises the squarings on a normal matrix. */
static void test_expm_rotation(void)
{
    static mat a, e;
    static const double wt[][2] = { { 1, 0.1 }, { 1, 1 }, { 2, 0.75 }, { 1, 3 }, { 10, 5 },
                                    { -3, 7 }, { 1, 50 } };
    for (size_t c = 0; c < sizeof wt / sizeof wt[0]; c++) {
        const double w = wt[c][0], t = wt[c][1];
        zero(a);
        a[0][1] = -w;
        a[1][0] = w;
        expm_of(2, a, t, e);
        const double ex[2][2] = { { cos(w * t), -sin(w * t) }, { sin(w * t), cos(w * t) } };
        double err = 0;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                err = fmax(err, fabs(e[i][j] - ex[i][j]));
        if (err > 1e-14)
            fprintf(stderr, "expm rotation w t = %g: error %.2e\n", w * t, err);
        QS_CHECK(err <= 1e-14);
        expm_err_rot = fmax(expm_err_rot, err);
    }
}

/* exp of a diagonal matrix is the diagonal of exp(d_i t), off-diagonal exactly 0. */
static void test_expm_diagonal(void)
{
    static mat a, e;
    static const double d[6] = { -3, -1, 0, 0.5, 2, -0.25 };
    static const double ts[3] = { 0.3, 1.5, -2 };
    for (int c = 0; c < 3; c++) {
        zero(a);
        for (int i = 0; i < 6; i++)
            a[i][i] = d[i];
        expm_of(6, a, ts[c], e);
        bool offdiag_zero = true;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                if (i == j) {
                    const double x = exp(d[i] * ts[c]);
                    expm_err_diag = fmax(expm_err_diag, fabs(e[i][i] - x) / x);
                    QS_CHECK_REL(e[i][i], x, 1e-14);
                } else {
                    offdiag_zero = offdiag_zero && e[i][j] == 0.0;
                }
            }
        QS_CHECK(offdiag_zero); /* products of diagonal matrices stay diagonal */
    }
}

/* exp(J_4(0) t): the series stops after t^3 (nilpotent), upper triangular Toeplitz with
   1, t, t^2/2, t^3/6 on its diagonals. */
static void test_expm_jordan(void)
{
    static mat a, e;
    static const double ts[4] = { 0.25, 1, 3, -7.5 };
    for (int c = 0; c < 4; c++) {
        const double t = ts[c];
        zero(a);
        put_jordan(a, 0, 4, 0.0);
        expm_of(4, a, t, e);
        const double coef[4] = { 1, t, t * t / 2, t * t * t / 6 };
        bool lower_zero = true;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                if (j >= i) {
                    const double x = coef[j - i];
                    expm_err_jordan = fmax(expm_err_jordan, fabs(e[i][j] - x) / fabs(x));
                    QS_CHECK_REL(e[i][j], x, 1e-15);
                } else {
                    lower_zero = lower_zero && e[i][j] == 0.0;
                }
            }
        QS_CHECK(lower_zero);
    }
}

/* The paper model's hover A (nilpotent, index 4): exp(A t) is the Figure 2 free response,
   e.g. y from theta: g t^2 / 2, y from dtheta: g t^3 / 6, vy from dtheta: g t. */
static void test_expm_hover(void)
{
    static mat a, e;
    hover_a(a);
    const double t = 2;
    expm_of(NS, a, t, e);
    const double want[][3] = {
        { SY, STH, G * t * t / 2 },     { SY, SDTH, G * t * t * t / 6 },
        { SVY, SDTH, G * t },           { SVY, STH, G * t },
        { SY, SVY, t },                 { SX, SVX, t },
        { SPHI, SDPHI, t },             { SPSI, SDPSI, t },
        { STH, SDTH, t },               { SZ, SVZ, t },
    };
    double err = 0;
    int nz = 0;
    for (size_t c = 0; c < sizeof want / sizeof want[0]; c++) {
        const int i = (int)want[c][0], j = (int)want[c][1];
        err = fmax(err, fabs(e[i][j] - want[c][2]) / want[c][2]);
    }
    /* the diagonal is 1, and the rest are exactly 0 (10 listed + 12 diagonal non-zeros) */
    for (int i = 0; i < NS; i++) {
        err = fmax(err, fabs(e[i][i] - 1));
        for (int j = 0; j < NS; j++)
            nz += e[i][j] != 0;
    }
    QS_CHECK(err <= 1e-15);
    QS_CHECK_INT(nz, 22);
    expm_err_hover = err;
}

/* A deterministic pseudo-random 12 x 12: exp(A t) exp(-A t) = I, and the semigroup
   exp(A (s + t)) = exp(A s) exp(A t) (both exact identities of the exponential). */
static void test_expm_identities(void)
{
    static mat a, ep, em, prod, es, et, est;
    const int n = 12;
    uint64_t seed = 4242;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            a[i][j] = lcg(&seed);
    static const double ts[3] = { 0.1, 0.7, 1.0 };
    for (int c = 0; c < 3; c++) {
        expm_of(n, a, ts[c], ep);
        expm_of(n, a, -ts[c], em);
        mul(n, ep, em, prod);
        double err = 0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                err = fmax(err, fabs(prod[i][j] - (i == j ? 1.0 : 0.0)));
        QS_CHECK(err <= 1e-12);
        expm_err_inverse = fmax(expm_err_inverse, err);
    }
    static const double st[3][2] = { { 0.3, 0.4 }, { 0.5, 0.5 }, { 1.2, -0.45 } };
    for (int c = 0; c < 3; c++) {
        expm_of(n, a, st[c][0], es);
        expm_of(n, a, st[c][1], et);
        expm_of(n, a, st[c][0] + st[c][1], est);
        mul(n, es, et, prod);
        double err = 0, scale = 0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                err = fmax(err, fabs(prod[i][j] - est[i][j]));
                scale = fmax(scale, fabs(est[i][j]));
            }
        QS_CHECK(err <= 1e-12 * scale); /* relative to the size of the result */
        expm_err_semi = fmax(expm_err_semi, err / scale);
    }
    /* t = 0: exactly I */
    expm_of(n, a, 0, ep);
    bool ident = true;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            ident = ident && ep[i][j] == (i == j ? 1.0 : 0.0) && !signbit(ep[i][j]);
    QS_CHECK(ident);
}

/* Bad arguments as documented; out is not written on error. */
static void test_expm_errors(void)
{
    static mat a, out;
    eye(4, a);
    out[0][0] = 42;
    QS_CHECK_INT(qs_mat_expm(0, &a[0][0], NM, 1, &out[0][0], NM), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_expm(QS_MAT_MAX + 1, &a[0][0], QS_MAT_MAX + 1, 1, &out[0][0],
                             QS_MAT_MAX + 1),
                 QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_expm(4, NULL, NM, 1, &out[0][0], NM), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_expm(4, &a[0][0], NM, 1, NULL, NM), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_expm(4, &a[0][0], 3, 1, &out[0][0], NM), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_expm(4, &a[0][0], NM, 1, &out[0][0], 3), QS_ERR_ARG);
    QS_CHECK_INT(qs_mat_expm(4, &a[0][0], NM, (double)NAN, &out[0][0], NM), QS_ERR_NONFINITE);
    QS_CHECK_INT(qs_mat_expm(4, &a[0][0], NM, (double)INFINITY, &out[0][0], NM),
                 QS_ERR_NONFINITE);
    a[1][2] = (double)NAN;
    QS_CHECK_INT(qs_mat_expm(4, &a[0][0], NM, 1, &out[0][0], NM), QS_ERR_NONFINITE);
    /* a result that overflows: exp(1000) */
    eye(1, a);
    a[0][0] = 1000;
    QS_CHECK_INT(qs_mat_expm(1, &a[0][0], NM, 1, &out[0][0], NM), QS_ERR_NONFINITE);
    QS_CHECK(out[0][0] == 42);
    /* the largest size works (identity: exp(I t) = e^t I) */
    eye(NM, a);
    QS_CHECK_INT(qs_mat_expm(NM, &a[0][0], NM, 1, &out[0][0], NM), QS_OK);
    QS_CHECK_REL(out[NM - 1][NM - 1], exp(1.0), 1e-14);
    QS_CHECK(out[0][NM - 1] == 0.0);
}

int main(void)
{
    test_diagonal();
    test_triangular();
    test_companion();
    test_rotation_blocks();
    test_orthogonal_similarity();
    test_integer_similarity();
    test_graded();
    test_cyclic_permutation();
    test_trace_identities();
    test_jordan_block();
    test_nilpotent();
    test_hover_structure();
    test_complex_structure();
    test_mixed_structure();
    test_random_jordan();
    test_rank();
    test_ctrb();
    test_errors();
    test_scaling();
    test_expm_rotation();
    test_expm_diagonal();
    test_expm_jordan();
    test_expm_hover();
    test_expm_identities();
    test_expm_errors();
    printf("qs_mat_expm max error: rotation %.2e (abs), diagonal %.2e (rel), J_4(0) %.2e (rel), "
           "hover A %.2e (rel), exp(At) exp(-At) - I %.2e, semigroup %.2e (rel)\n",
           expm_err_rot, expm_err_diag, expm_err_jordan, expm_err_hover, expm_err_inverse,
           expm_err_semi);
    for (int f = 0; f < F_COUNT; f++)
        printf("max relative eigenvalue error, %-23s %.2e\n", family_name[f], family_err[f]);
    return qs_test_finish("test_linalg");
}
