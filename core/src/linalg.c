/*
 * Dense linear algebra for the analysis tools; the contracts are in the header.
 *
 * Internally matrices are fixed QS_MAT_MAX x QS_MAT_MAX (or x QS_MAT_MAX_COLS) arrays
 * indexed by int: the public size_t dimensions are checked and converted once at the
 * boundary, which keeps the index arithmetic of the algorithms free of sign casts.
 */
#include "qs/linalg.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

#define EPS DBL_EPSILON

/* Cheap prefilter of a candidate eigenvalue group: spread^k <= GATE k rtol (normalised
   units, ||A||_F < 1). Wide on purpose, the rank test decides. */
#define GATE 1e4

/* Working matrix. Read-only matrix parameters are plain mat_t, not const: C11 does not
   convert double (*)[N] to const double (*)[N] implicitly (-Wpedantic). */
typedef double mat_t[QS_MAT_MAX][QS_MAT_MAX];

/* One real eigenvalue (im == 0) or the pair re +- i im (im > 0). */
typedef struct unit {
    double re, im;
} unit;

double qs_mat_rank_default_rtol(size_t m, size_t n)
{
    const size_t k = m > n ? m : n;
    return 10.0 * (double)(k > 0 ? k : 1) * EPS;
}

/* ---------------------------------------------------------------- small helpers --- */

static int imin(int a, int b)
{
    return a < b ? a : b;
}

/* 2^-e such that x 2^-e lies in [0.5, 1) (x > 0 finite); multiplying by it is exact.
   The exponent is clamped so that the factor itself stays a normal, finite double. */
static double pow2_normaliser(double x)
{
    int e;
    (void)frexp(x, &e);
    if (e > 1000)
        e = 1000;
    if (e < -1000)
        e = -1000;
    return ldexp(1.0, -e);
}

/* Check a row-major m x n input with leading dimension lda. */
static qs_err check_input(const double *a, size_t m, size_t n, size_t lda, size_t max_m,
                          size_t max_n)
{
    if (a == NULL || m == 0 || n == 0 || m > max_m || n > max_n || lda < n)
        return QS_ERR_ARG;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < n; j++)
            if (!isfinite(a[i * lda + j]))
                return QS_ERR_NONFINITE;
    return QS_OK;
}

/* Tolerance argument: NaN/inf rejected, >= 1 meaningless, <= 0 means the default. */
static qs_err check_rtol(double rtol, double dflt, double *out)
{
    if (!isfinite(rtol))
        return QS_ERR_NONFINITE;
    if (rtol >= 1.0)
        return QS_ERR_ARG;
    *out = rtol > 0 ? rtol : dflt;
    return QS_OK;
}

/* Frobenius norm of the leading n x n block; entries must be O(1) or smaller (callers
   normalise first), so the plain sum of squares neither overflows nor matters when it
   underflows. */
static double fro(int n, mat_t a)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            s += a[i][j] * a[i][j];
    return sqrt(s);
}

/* c = a b (n x n); c must not alias a or b. */
static void matmul(int n, mat_t a, mat_t b, mat_t c)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int k = 0; k < n; k++)
                s += a[i][k] * b[k][j];
            c[i][j] = s;
        }
}

/*
 * Householder reflector P = I - tau v v^T with P x = (beta, 0, ..., 0), len >= 1.
 * x is first scaled by a power of two (exact) so that squaring cannot under- or overflow;
 * P only depends on the direction of x. beta = -sign(x0) ||x|| (no cancellation in
 * v0 = x0 - beta). tau = 0 (P = I, beta = x0) when the tail of x is already zero.
 */
static double householder(int len, const double *x, double *v, double *beta)
{
    double amax = 0;
    for (int i = 0; i < len; i++)
        amax = fmax(amax, fabs(x[i]));
    bool tail = false;
    for (int i = 1; i < len; i++)
        tail = tail || x[i] != 0;
    if (!tail) {
        *beta = x[0];
        for (int i = 0; i < len; i++)
            v[i] = 0;
        return 0;
    }
    const double sc = pow2_normaliser(amax);
    double ss = 0;
    for (int i = 0; i < len; i++) {
        v[i] = x[i] * sc;
        ss += v[i] * v[i];
    }
    const double sigma = sqrt(ss);
    const double alpha = v[0] >= 0 ? -sigma : sigma;
    /* v^T v = 2 sigma (sigma + |v0|) for v = x - alpha e1 */
    const double tau = 1.0 / (sigma * (sigma + fabs(v[0])));
    v[0] -= alpha;
    *beta = alpha / sc;
    return tau;
}

/* ------------------------------------------------------------ rank-revealing QR --- */

/*
 * Householder QR with column pivoting of the m x n matrix w (row stride ldw), in place;
 * rdiag[k] = |R_kk| for k < min(m, n). The trailing column norms are recomputed at every
 * step (at most 17 x 68: cheap) instead of downdated, which avoids the cancellation the
 * downdating formula suffers and makes rdiag exactly the norm of the chosen column.
 * If hv is not NULL, the reflectors are kept: H_k = I - taus[k] v v^T with v in column k
 * of hv (row stride ldw), rows k..m-1 (Q = H_0 H_1 ... H_(min(m,n)-1)).
 */
static void pivoted_qr(int m, int n, double *w, int ldw, double *rdiag, double *hv, double *taus)
{
    const int kmax = imin(m, n);
    double v[QS_MAT_MAX], x[QS_MAT_MAX];
    for (int k = 0; k < kmax; k++) {
        int piv = k;
        double best = -1.0;
        for (int j = k; j < n; j++) {
            double s = 0;
            for (int i = k; i < m; i++)
                s += w[i * ldw + j] * w[i * ldw + j];
            if (s > best) {
                best = s;
                piv = j;
            }
        }
        if (best == 0) { /* the rest is exactly zero */
            for (int j = k; j < kmax; j++) {
                rdiag[j] = 0;
                if (hv != NULL)
                    taus[j] = 0;
            }
            return;
        }
        if (piv != k)
            for (int i = 0; i < m; i++) {
                const double t = w[i * ldw + k];
                w[i * ldw + k] = w[i * ldw + piv];
                w[i * ldw + piv] = t;
            }
        const int len = m - k;
        for (int i = 0; i < len; i++)
            x[i] = w[(k + i) * ldw + k];
        double beta;
        const double tau = householder(len, x, v, &beta);
        rdiag[k] = fabs(beta);
        w[k * ldw + k] = beta;
        for (int i = 1; i < len; i++)
            w[(k + i) * ldw + k] = 0;
        if (hv != NULL) {
            taus[k] = tau;
            for (int i = 0; i < len; i++)
                hv[(k + i) * ldw + k] = v[i];
        }
        if (tau == 0)
            continue;
        for (int j = k + 1; j < n; j++) {
            double s = 0;
            for (int i = 0; i < len; i++)
                s += v[i] * w[(k + i) * ldw + j];
            s *= tau;
            for (int i = 0; i < len; i++)
                w[(k + i) * ldw + j] -= s * v[i];
        }
    }
}

/*
 * Orthonormal basis of the numerical null space of the n x n matrix a (entries O(1)):
 * pivoted QR of a^T = Q R, rank r = the number of leading |R_kk| > thr, and the null
 * space is spanned by the last n - r columns of Q (||a Q2|| = ||R22||, which is below
 * thr up to the usual factor of pivoted QR). Writes them to columns 0..n-r-1 of v and
 * returns n - r.
 */
static int null_basis(int n, mat_t a, double thr, mat_t v)
{
    mat_t w, hv;
    double rd[QS_MAT_MAX], taus[QS_MAT_MAX], x[QS_MAT_MAX];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            w[i][j] = a[j][i];
    pivoted_qr(n, n, &w[0][0], QS_MAT_MAX, rd, &hv[0][0], taus);
    int r = 0;
    while (r < n && rd[r] > thr)
        r++;
    for (int c = 0; c < n - r; c++) {
        for (int i = 0; i < n; i++)
            x[i] = i == r + c ? 1.0 : 0.0;
        for (int k = n - 1; k >= 0; k--) { /* x = H_0 ... H_(n-1) e_(r+c) */
            if (taus[k] == 0)
                continue;
            double s = 0;
            for (int i = k; i < n; i++)
                s += hv[i][k] * x[i];
            s *= taus[k];
            for (int i = k; i < n; i++)
                x[i] -= s * hv[i][k];
        }
        for (int i = 0; i < n; i++)
            v[i][c] = x[i];
    }
    return n - r;
}

qs_err qs_mat_rank(size_t m, size_t n, const double *a, size_t lda, double rtol, size_t *rank,
                   double *rdiag)
{
    if (rank == NULL)
        return QS_ERR_ARG;
    qs_err e = check_input(a, m, n, lda, QS_MAT_MAX, QS_MAT_MAX_COLS);
    if (e != QS_OK)
        return e;
    double tol;
    e = check_rtol(rtol, qs_mat_rank_default_rtol(m, n), &tol);
    if (e != QS_OK)
        return e;

    double w[QS_MAT_MAX][QS_MAT_MAX_COLS];
    double rd[QS_MAT_MAX];
    double amax = 0;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < n; j++)
            amax = fmax(amax, fabs(a[i * lda + j]));
    /* Exact power-of-two scaling to max |a_ij| in [0.5, 1): the rank decision is
       scale-free and the column norms can then be summed without over/underflow. */
    const double sc = amax > 0 ? pow2_normaliser(amax) : 1.0;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < n; j++)
            w[i][j] = a[i * lda + j] * sc;
    const int mi = (int)m, ni = (int)n, kmax = imin(mi, ni);
    pivoted_qr(mi, ni, &w[0][0], QS_MAT_MAX_COLS, rd, NULL, NULL);

    size_t r = 0;
    if (rd[0] > 0)
        while ((int)r < kmax && rd[r] > tol * rd[0])
            r++;
    *rank = r;
    if (rdiag != NULL)
        for (int k = 0; k < kmax; k++)
            rdiag[k] = rd[k] / sc;
    return QS_OK;
}

qs_err qs_mat_ctrb_rank(size_t n, size_t m, const double *a, size_t lda, const double *b,
                        size_t ldb, double rtol, size_t *rank)
{
    if (rank == NULL || m == 0 || m > QS_CTRB_MAX_INPUTS)
        return QS_ERR_ARG;
    qs_err e = check_input(a, n, n, lda, QS_MAT_MAX, QS_MAT_MAX);
    if (e != QS_OK)
        return e;
    e = check_input(b, n, m, ldb, QS_MAT_MAX, QS_CTRB_MAX_INPUTS);
    if (e != QS_OK)
        return e;
    if (!isfinite(rtol))
        return QS_ERR_NONFINITE;
    if (rtol >= 1.0)
        return QS_ERR_ARG;

    const int ni = (int)n, mi = (int)m;
    /* s = the power of two above an upper bound of ||A||_2, the smaller of ||A||_F and
       sqrt(||A||_1 ||A||_inf); computed on A pre-scaled by max |a_ij| (exact), so the
       sums cannot overflow. */
    double amax = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            amax = fmax(amax, fabs(a[i * lda + j]));
    mat_t as;
    const double c0 = amax > 0 ? pow2_normaliser(amax) : 1.0;
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++)
            as[i][j] = a[(size_t)i * lda + (size_t)j] * c0;
    if (amax > 0) {
        double n1 = 0, ninf = 0;
        for (int i = 0; i < ni; i++) {
            double rs = 0, cs = 0;
            for (int j = 0; j < ni; j++) {
                rs += fabs(as[i][j]);
                cs += fabs(as[j][i]);
            }
            ninf = fmax(ninf, rs);
            n1 = fmax(n1, cs);
        }
        const double bound = fmin(fro(ni, as), sqrt(n1 * ninf));
        const double c1 = pow2_normaliser(bound); /* bound c1 in [0.5, 1) */
        for (int i = 0; i < ni; i++)
            for (int j = 0; j < ni; j++)
                as[i][j] *= c1;
    }

    double c[QS_MAT_MAX * QS_MAT_MAX_COLS]; /* n x (n m), row stride n m */
    const int cols = ni * mi;
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < mi; j++)
            c[i * cols + j] = b[(size_t)i * ldb + (size_t)j];
    for (int blk = 1; blk < ni; blk++)
        for (int i = 0; i < ni; i++)
            for (int j = 0; j < mi; j++) {
                double s = 0;
                for (int k = 0; k < ni; k++)
                    s += as[i][k] * c[k * cols + (blk - 1) * mi + j];
                c[i * cols + blk * mi + j] = s;
            }
    return qs_mat_rank(n, (size_t)cols, c, (size_t)cols, rtol, rank, NULL);
}

/* --------------------------------------------------------------- eigenvalues --- */

static void swap_sym(int n, mat_t h, int i, int j)
{
    if (i == j)
        return;
    for (int k = 0; k < n; k++) {
        const double t = h[i][k];
        h[i][k] = h[j][k];
        h[j][k] = t;
    }
    for (int k = 0; k < n; k++) {
        const double t = h[k][i];
        h[k][i] = h[k][j];
        h[k][j] = t;
    }
}

/*
 * Balancing, in place. Permutation similarities first: a row with no off-diagonal entry
 * inside the active window [lo, hi] goes to position hi (its diagonal entry is an
 * eigenvalue), a column with none goes to lo; repeat until neither exists. The matrix is
 * then block upper triangular with triangular blocks outside [lo, hi]. Then the window is
 * scaled by D^-1 H D, D a diagonal of powers of two (exact): row i by 1/f and column i
 * by f whenever that cuts their combined off-diagonal 1-norm by more than 5 %, until no
 * such step is left. This reduces ||H|| and with it the absolute error of QR, which is
 * eps ||H||. Only the window is scaled: the rest does not affect the eigenvalues and is
 * discarded.
 */
static void balance(int n, mat_t h, int *lo_out, int *hi_out)
{
    int lo = 0, hi = n - 1;
    bool moved = true;
    while (moved && lo <= hi) {
        moved = false;
        for (int j = hi; j >= lo && !moved; j--) {
            bool zero = true;
            for (int c = lo; c <= hi && zero; c++)
                zero = c == j || h[j][c] == 0;
            if (zero) {
                swap_sym(n, h, j, hi);
                hi--;
                moved = true;
            }
        }
        for (int j = lo; j <= hi && !moved; j++) {
            bool zero = true;
            for (int r = lo; r <= hi && zero; r++)
                zero = r == j || h[r][j] == 0;
            if (zero) {
                swap_sym(n, h, j, lo);
                lo++;
                moved = true;
            }
        }
    }
    *lo_out = lo;
    *hi_out = hi;
    if (hi - lo < 1)
        return;
    /* Bounded sweeps: convergence is usually a handful; the bound only guarantees an
       end (a non-converged balance is still an exact similarity). */
    for (int sweep = 0; sweep < 64; sweep++) {
        bool changed = false;
        for (int i = lo; i <= hi; i++) {
            double c = 0, r = 0;
            for (int j = lo; j <= hi; j++)
                if (j != i) {
                    c += fabs(h[j][i]);
                    r += fabs(h[i][j]);
                }
            if (c == 0 || r == 0)
                continue;
            /* f = 2^k with c f^2 in [r/4, 4r): then c f + r / f is near its minimum */
            double f = 1, cf2 = c;
            for (int it = 0; it < 60 && cf2 < 0.25 * r; it++) {
                f *= 2;
                cf2 *= 4;
            }
            for (int it = 0; it < 60 && cf2 >= 4.0 * r; it++) {
                f *= 0.5;
                cf2 *= 0.25;
            }
            if (c * f + r / f < 0.95 * (c + r)) {
                const double g = 1.0 / f; /* a power of two: exact */
                for (int j = lo; j <= hi; j++) {
                    h[i][j] *= g;
                    h[j][i] *= f;
                }
                changed = true;
            }
        }
        if (!changed)
            break;
    }
}

/* Householder reduction to upper Hessenberg form (n x n, in place, similarity). */
static void hessenberg(int n, mat_t h)
{
    double x[QS_MAT_MAX], v[QS_MAT_MAX];
    for (int k = 0; k + 2 < n; k++) {
        const int len = n - k - 1;
        for (int i = 0; i < len; i++)
            x[i] = h[k + 1 + i][k];
        double beta;
        const double tau = householder(len, x, v, &beta);
        if (tau == 0)
            continue;
        h[k + 1][k] = beta;
        for (int i = 1; i < len; i++)
            h[k + 1 + i][k] = 0;
        for (int j = k + 1; j < n; j++) { /* P H: rows k+1.. */
            double s = 0;
            for (int i = 0; i < len; i++)
                s += v[i] * h[k + 1 + i][j];
            s *= tau;
            for (int i = 0; i < len; i++)
                h[k + 1 + i][j] -= s * v[i];
        }
        for (int i = 0; i < n; i++) { /* (P H) P: columns k+1.. */
            double s = 0;
            for (int j = 0; j < len; j++)
                s += h[i][k + 1 + j] * v[j];
            s *= tau;
            for (int j = 0; j < len; j++)
                h[i][k + 1 + j] -= s * v[j];
        }
    }
}

/*
 * Eigenvalues of the 2 x 2 block [[a, b], [c, d]]: with p = (a - d)/2 they are
 * d + p +- sqrt(p^2 + bc). Real case: the root with |p + sign(p) sqrt| avoids
 * cancellation, the other follows from the product (mu1 mu2 = -bc for mu = lambda - d).
 */
static void eig2x2(double a, double b, double c, double d, unit *u, int *nu)
{
    const double p = 0.5 * (a - d), bc = b * c, q = p * p + bc;
    if (q >= 0) {
        const double z = p + (p >= 0 ? sqrt(q) : -sqrt(q));
        u[(*nu)++] = (unit){ d + z, 0 };
        u[(*nu)++] = (unit){ z != 0 ? d - bc / z : d, 0 };
    } else {
        u[(*nu)++] = (unit){ d + p, sqrt(-q) };
    }
}

/*
 * One Francis double-shift sweep on the unreduced active block h[l..p][l..p] (p - l >= 2)
 * with the shifts sigma1,2 = eigenvalues of [[sy, *], [*, sx]] whose off-diagonal product
 * is sw, i.e. sigma1 + sigma2 = sx + sy, sigma1 sigma2 = sx sy - sw.
 *
 * The sweep starts at the lowest row m >= l where h[m][m-1] is so small that neglecting
 * the bulge it would create in column m-1 is within rounding (the two-small-subdiagonals
 * test); the first column of (H - sigma1)(H - sigma2) restricted to rows m..m+2 is
 * computed divided by h[m+1][m] and by the sum of its magnitudes, which cannot overflow.
 * Only the active block is transformed: the eigenvalues of a block triangular matrix
 * are those of its diagonal blocks.
 */
static void francis_sweep(mat_t h, int l, int p, double sx, double sy, double sw)
{
    double x[3], v[3];
    int m = p - 2;
    for (;; m--) {
        const double hmm = h[m][m], r = sx - hmm, s = sy - hmm;
        x[0] = (r * s - sw) / h[m + 1][m] + h[m][m + 1];
        x[1] = h[m + 1][m + 1] - hmm - r - s;
        x[2] = h[m + 2][m + 1];
        const double sc = fabs(x[0]) + fabs(x[1]) + fabs(x[2]);
        x[0] /= sc;
        x[1] /= sc;
        x[2] /= sc;
        if (m == l)
            break;
        const double lhs = fabs(h[m][m - 1]) * (fabs(x[1]) + fabs(x[2]));
        const double rhs = fabs(x[0]) * (fabs(h[m - 1][m - 1]) + fabs(hmm) + fabs(h[m + 1][m + 1]));
        if (lhs <= EPS * rhs)
            break;
    }
    for (int k = m; k <= p - 1; k++) {
        const int nr = k <= p - 2 ? 3 : 2;
        if (k > m) {
            x[0] = h[k][k - 1];
            x[1] = h[k + 1][k - 1];
            x[2] = nr == 3 ? h[k + 2][k - 1] : 0;
        }
        double beta;
        const double tau = householder(nr, x, v, &beta);
        if (k > m) {
            h[k][k - 1] = beta;
            h[k + 1][k - 1] = 0;
            if (nr == 3)
                h[k + 2][k - 1] = 0;
        } else if (m > l) {
            /* first component of P e1; the other two are the neglected bulge */
            h[k][k - 1] *= 1.0 - tau * v[0] * v[0];
        }
        if (tau == 0)
            continue;
        for (int j = k; j <= p; j++) {
            double s = v[0] * h[k][j] + v[1] * h[k + 1][j];
            if (nr == 3)
                s += v[2] * h[k + 2][j];
            s *= tau;
            h[k][j] -= s * v[0];
            h[k + 1][j] -= s * v[1];
            if (nr == 3)
                h[k + 2][j] -= s * v[2];
        }
        const int imax = imin(k + 3, p);
        for (int i = l; i <= imax; i++) {
            double s = h[i][k] * v[0] + h[i][k + 1] * v[1];
            if (nr == 3)
                s += h[i][k + 2] * v[2];
            s *= tau;
            h[i][k] -= s * v[0];
            h[i][k + 1] -= s * v[1];
            if (nr == 3)
                h[i][k + 2] -= s * v[2];
        }
    }
}

/* Is the subdiagonal h[k][k-1] negligible (classic test, neighbours when the diagonal
   pair is zero, and anything below the underflow level)? */
static bool negligible(mat_t h, int k, int l, int p)
{
    const double sub = fabs(h[k][k - 1]);
    if (sub < DBL_MIN / EPS)
        return true;
    double tst = fabs(h[k - 1][k - 1]) + fabs(h[k][k]);
    if (tst == 0) {
        if (k - 2 >= l)
            tst += fabs(h[k - 1][k - 2]);
        if (k + 1 <= p)
            tst += fabs(h[k + 1][k]);
    }
    return sub <= EPS * tst;
}

/* Eigenvalues of the n x n upper Hessenberg h (destroyed), appended to u. False when a
   block fails to converge. */
static bool hqr(int n, mat_t h, unit *u, int *nu)
{
    int p = n - 1, its = 0;
    while (p >= 0) {
        int l = p;
        while (l > 0 && !negligible(h, l, 0, p))
            l--;
        if (l > 0)
            h[l][l - 1] = 0;
        if (l == p) {
            u[(*nu)++] = (unit){ h[p][p], 0 };
            p--;
            its = 0;
            continue;
        }
        if (l == p - 1) {
            eig2x2(h[p - 1][p - 1], h[p - 1][p], h[p][p - 1], h[p][p], u, nu);
            p -= 2;
            its = 0;
            continue;
        }
        if (its >= QS_EIG_MAX_ITS_PER_ROW * (n > 10 ? n : 10))
            return false;
        its++;
        double sx, sy, sw;
        if (its % 10 == 0) {
            /* Exceptional shift: a complex pair 0.75 s +- 0.66 i s off the corner, s the
               size of two subdiagonals, breaks the cycles of the standard shift (e.g. on
               a permutation matrix, where the Wilkinson shifts are 0 and QR does
               nothing). Alternate between the bottom and the top of the block. */
            double s, base;
            if ((its / 10) % 2 == 0) {
                s = fabs(h[p][p - 1]) + fabs(h[p - 1][p - 2]);
                base = h[p][p];
            } else {
                s = fabs(h[l + 1][l]) + fabs(h[l + 2][l + 1]);
                base = h[l][l];
            }
            sx = base + 0.75 * s;
            sy = sx;
            sw = -0.4375 * s * s;
        } else {
            /* Shifts: the eigenvalues of the trailing 2 x 2. When they are real, the one
               nearer h[p][p] is used twice: with two different real shifts near a nearly
               defective cluster the sweeps can wander without ever deflating (each sweep's
               rounding moves the cluster by more than its width), while the repeated shift
               converges. This is LAPACK's dlahqr choice. */
            const double ta = h[p - 1][p - 1], td = h[p][p], bc = h[p][p - 1] * h[p - 1][p];
            const double hp = 0.5 * (ta - td), disc = hp * hp + bc;
            if (disc >= 0) {
                const double z = hp + (hp >= 0 ? sqrt(disc) : -sqrt(disc));
                const double r1 = td + z, r2 = z != 0 ? td - bc / z : td;
                sx = fabs(r1 - td) <= fabs(r2 - td) ? r1 : r2;
                sy = sx;
                sw = 0;
            } else {
                sx = td;
                sy = ta;
                sw = bc;
            }
        }
        francis_sweep(h, l, p, sx, sy, sw);
    }
    return true;
}

/* a before b: real part descending, then |imaginary part| ascending. */
static bool unit_before(unit a, unit b)
{
    return a.re > b.re || (a.re == b.re && a.im < b.im);
}

/*
 * Eigenvalues of the n x n matrix h (destroyed; entries finite) into re/im, sorted.
 * Scales h by a power of two first (exact) so that nothing in QR can overflow.
 */
static bool eig_core(int n, mat_t h, bool bal, double *re, double *im)
{
    double amax = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            amax = fmax(amax, fabs(h[i][j]));
    const double sc = amax > 0 ? pow2_normaliser(amax) : 1.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            h[i][j] *= sc;

    int lo = 0, hi = n - 1;
    if (bal)
        balance(n, h, &lo, &hi);
    unit u[QS_MAT_MAX];
    int nu = 0;
    for (int i = 0; i < n; i++)
        if (i < lo || i > hi)
            u[nu++] = (unit){ h[i][i], 0 };
    if (hi >= lo) {
        mat_t b;
        const int nb = hi - lo + 1;
        for (int i = 0; i < nb; i++)
            for (int j = 0; j < nb; j++)
                b[i][j] = h[lo + i][lo + j];
        hessenberg(nb, b);
        if (!hqr(nb, b, u, &nu))
            return false;
    }
    /* insertion sort: stable, and n <= 17 */
    for (int i = 1; i < nu; i++) {
        const unit t = u[i];
        int j = i;
        while (j > 0 && unit_before(t, u[j - 1])) {
            u[j] = u[j - 1];
            j--;
        }
        u[j] = t;
    }
    int k = 0;
    for (int i = 0; i < nu; i++) {
        const double r = u[i].re / sc + 0.0; /* + 0.0 turns -0 into +0 */
        re[k] = r;
        im[k++] = u[i].im / sc;
        if (u[i].im > 0) {
            re[k] = r;
            im[k++] = -u[i].im / sc;
        }
    }
    return true;
}

qs_err qs_eig(size_t n, const double *a, size_t lda, bool balance_on, double *re, double *im)
{
    if (re == NULL || im == NULL)
        return QS_ERR_ARG;
    const qs_err e = check_input(a, n, n, lda, QS_MAT_MAX, QS_MAT_MAX);
    if (e != QS_OK)
        return e;
    mat_t h;
    const int ni = (int)n;
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++)
            h[i][j] = a[(size_t)i * lda + (size_t)j];
    double wr[QS_MAT_MAX], wi[QS_MAT_MAX];
    if (!eig_core(ni, h, balance_on, wr, wi))
        return QS_ERR_ARG;
    for (int i = 0; i < ni; i++) {
        re[i] = wr[i];
        im[i] = wi[i];
    }
    return QS_OK;
}

/* ------------------------------------------------------- multiplicity / Jordan --- */

/*
 * Nullities of m^j, j = 1, 2, ..., for the normalised matrix m (||m||_F = 1), divided by
 * unit_dim (1 for A - lambda I, 2 for the quadratic factor of a complex pair). Accepts
 * iff they increase and stabilise at exactly k: then geom = nullity(m) and chain = the
 * power at which they stabilised.
 *
 * The powers are never formed: ker m^j = {x : m x in ker m^(j-1)}, so with V an
 * orthonormal basis of ker m^(j-1), nullity(m^j) = nullity((I - V V^T) m). Every matrix
 * whose rank is decided is then of the size of m, and the threshold can stay at the
 * size of the perturbation of m (times j for the error of the computed V). Ranks of
 * explicit powers would not do: the directions of the other eigenvalues mu shrink like
 * |mu - lambda|^j in m^j, so for a long chain they sink below any threshold tied to
 * the perturbation of m^j, and are wrongly counted as null.
 */
static bool chain_nullities(int n, mat_t m, double delta, int k, int unit_dim, int *geom,
                            int *chain)
{
    mat_t v, mj;
    int d = 0, prev = 0;
    for (int j = 1; j <= k + 1; j++) {
        /* mj = (I - V V^T) m, V = columns 0..d-1 of v */
        for (int r = 0; r < n; r++)
            for (int c = 0; c < n; c++)
                mj[r][c] = m[r][c];
        for (int b = 0; b < d; b++) {
            double t[QS_MAT_MAX];
            for (int c = 0; c < n; c++) {
                double s = 0;
                for (int r = 0; r < n; r++)
                    s += v[r][b] * mj[r][c];
                t[c] = s;
            }
            for (int r = 0; r < n; r++)
                for (int c = 0; c < n; c++)
                    mj[r][c] -= v[r][b] * t[c];
        }
        d = null_basis(n, mj, (double)j * delta, v);
        if (d % unit_dim != 0)
            return false;
        const int nul = d / unit_dim;
        if (nul < prev || nul > k)
            return false;
        if (j == 1)
            *geom = nul;
        if (nul == prev) {
            *chain = j - 1;
            return nul == k;
        }
        prev = nul;
    }
    return false;
}

/* Real candidate lambda = c for a group of k; as: A normalised, ||as||_F = nrm_a. */
static bool real_group(int n, mat_t as, double nrm_a, double c, int k, double rtol, int *geom,
                       int *chain)
{
    mat_t nm;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            nm[i][j] = as[i][j] - (i == j ? c : 0.0);
    const double nn = fro(n, nm);
    if (nn == 0) { /* A = lambda I exactly */
        *geom = n;
        *chain = 1;
        return k == n;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            nm[i][j] /= nn;
    return chain_nullities(n, nm, rtol * nrm_a / nn, k, 1, geom, chain);
}

/* Complex candidate lambda = ca + i cb (cb > 0) for a group of k (counted in the upper
   half-plane), through Q = (A - ca I)^2 + cb^2 I. */
static bool complex_group(int n, mat_t as, double nrm_a, double ca, double cb, int k, double rtol,
                          int *geom, int *chain)
{
    mat_t mm, q;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            mm[i][j] = as[i][j] - (i == j ? ca : 0.0);
    const double s = fmax(fro(n, mm), cb); /* > 0 */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            mm[i][j] /= s;
    const double bs = cb / s, nm = fro(n, mm);
    matmul(n, mm, mm, q);
    for (int i = 0; i < n; i++)
        q[i][i] += bs * bs;
    const double nq = fro(n, q);
    if (nq == 0) { /* A - ca I is exactly cb times a complex structure */
        *geom = n / 2;
        *chain = 1;
        return 2 * k == n;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            q[i][j] /= nq;
    const double delta = 2.0 * (nm + bs) * rtol * nrm_a / s / nq;
    return chain_nullities(n, q, delta, k, 2, geom, chain);
}

static int popcount32(uint32_t x)
{
    int c = 0;
    for (; x != 0; x &= x - 1)
        c++;
    return c;
}

static double dist(const double *re, const double *im, int i, int j)
{
    const double dx = re[i] - re[j], dy = im[i] - im[j];
    return sqrt(dx * dx + dy * dy);
}

/* Longest edge of a minimum spanning tree of the eigenvalues in s (Prim): the smallest
   threshold at which s is connected. */
static double bottleneck(int n, const double *re, const double *im, uint32_t s)
{
    double key[QS_MAT_MAX];
    bool in[QS_MAT_MAX];
    int first = -1;
    for (int i = 0; i < n; i++) {
        in[i] = false;
        key[i] = HUGE_VAL;
        if (first < 0 && (s >> i & 1u))
            first = i;
    }
    key[first] = 0;
    double worst = 0;
    for (;;) {
        int best = -1;
        for (int i = 0; i < n; i++)
            if ((s >> i & 1u) && !in[i] && (best < 0 || key[i] < key[best]))
                best = i;
        if (best < 0)
            return worst;
        in[best] = true;
        worst = fmax(worst, key[best]);
        for (int i = 0; i < n; i++)
            if ((s >> i & 1u) && !in[i])
                key[i] = fmin(key[i], dist(re, im, best, i));
    }
}

qs_err qs_eig_structure(size_t n, const double *a, size_t lda, double rtol, qs_eig_group *groups,
                        size_t *n_groups, double *re, double *im)
{
    if (groups == NULL || n_groups == NULL || (re == NULL) != (im == NULL))
        return QS_ERR_ARG;
    qs_err e = check_input(a, n, n, lda, QS_MAT_MAX, QS_MAT_MAX);
    if (e != QS_OK)
        return e;
    double tol;
    e = check_rtol(rtol, qs_mat_rank_default_rtol(n, n), &tol);
    if (e != QS_OK)
        return e;

    const int ni = (int)n;
    mat_t as, h;
    double amax = 0;
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++) {
            as[i][j] = a[(size_t)i * lda + (size_t)j];
            amax = fmax(amax, fabs(as[i][j]));
        }
    double wr[QS_MAT_MAX], wi[QS_MAT_MAX];
    if (amax == 0) {
        groups[0] = (qs_eig_group){ 0.0, 0.0, 0.0, n, n, 1 };
        *n_groups = 1;
        if (re != NULL)
            for (int i = 0; i < ni; i++)
                re[i] = im[i] = 0;
        return QS_OK;
    }
    /* Normalise by a power of two to ||A||_F in [0.5, 1) (two exact steps: max entry to
       ~1 so the squares are safe, then the norm). Eigenvalues scale exactly; ranks and
       the relative tolerance do not care. */
    double sc = pow2_normaliser(amax);
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++)
            as[i][j] *= sc;
    const double sc2 = pow2_normaliser(fro(ni, as));
    sc *= sc2;
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++) {
            as[i][j] *= sc2;
            h[i][j] = as[i][j];
        }
    const double nrm_a = fro(ni, as);
    if (!eig_core(ni, h, true, wr, wi))
        return QS_ERR_ARG;

    /* conjugate partner of each eigenvalue (pairs are adjacent, + first) */
    int partner[QS_MAT_MAX];
    for (int i = 0; i < ni; i++)
        partner[i] = wi[i] > 0 ? i + 1 : (wi[i] < 0 ? i - 1 : i);

    /* Top-down clustering, see the header. Threshold-graph components are closed under
       conjugation or lie in one half-plane (the distance is conjugation-symmetric), so a
       closed cluster is a real group, an upper one a complex group, and a lower one is
       the mirror of an upper one and is skipped. */
    uint32_t stack[QS_MAT_MAX + 1];
    int top = 0, ng = 0;
    stack[top++] = (1u << ni) - 1u;
    qs_eig_group g[QS_MAT_MAX];
    while (top > 0) {
        const uint32_t s = stack[--top];
        const int k = popcount32(s);
        bool closed = true, upper = true;
        double cr = 0, ci = 0;
        for (int i = 0; i < ni; i++)
            if (s >> i & 1u) {
                closed = closed && (s >> partner[i] & 1u);
                upper = upper && wi[i] > 0;
                cr += wr[i];
                ci += wi[i];
            }
        cr /= k;
        ci = closed ? 0.0 : ci / k;
        double spread = 0;
        for (int i = 0; i < ni; i++)
            if (s >> i & 1u) {
                const double dx = wr[i] - cr, dy = wi[i] - ci;
                spread = fmax(spread, sqrt(dx * dx + dy * dy));
            }
        int geom = 1, chain = 1;
        bool ok = false;
        if (k == 1 && (closed || upper)) {
            ok = true;
        } else if (closed || upper) {
            double sk = 1;
            for (int i = 0; i < k; i++)
                sk *= spread;
            if (sk <= GATE * k * tol)
                ok = closed ? real_group(ni, as, nrm_a, cr, k, tol, &geom, &chain)
                            : complex_group(ni, as, nrm_a, cr, ci, k, tol, &geom, &chain);
        }
        if (ok) {
            qs_eig_group *o = &g[ng++];
            o->re = cr / sc + 0.0; /* + 0.0: no -0 */
            o->im = ci / sc;
            o->spread = spread / sc;
            o->alg = (size_t)k;
            o->geom = (size_t)geom;
            o->chain = (size_t)chain;
            continue;
        }
        /* split: components of s under the edges strictly shorter than its bottleneck */
        const double cut = bottleneck(ni, wr, wi, s);
        uint32_t left = s;
        while (left != 0) {
            int seed = 0;
            while (!(left >> seed & 1u))
                seed++;
            uint32_t comp = 1u << seed, frontier = comp;
            while (frontier != 0) {
                uint32_t next = 0;
                for (int i = 0; i < ni; i++)
                    if (frontier >> i & 1u)
                        for (int j = 0; j < ni; j++)
                            if ((left >> j & 1u) && !(comp >> j & 1u) && dist(wr, wi, i, j) < cut)
                                next |= 1u << j;
                comp |= next;
                frontier = next;
            }
            if (comp == s) /* cannot happen (the bottleneck edge is cut); never loop */
                comp = 1u << seed;
            left &= ~comp;
            bool lower = true;
            for (int i = 0; i < ni; i++)
                if (comp >> i & 1u)
                    lower = lower && wi[i] < 0;
            if (!lower)
                stack[top++] = comp;
        }
    }

    /* order: re descending, then im ascending */
    for (int i = 1; i < ng; i++) {
        const qs_eig_group t = g[i];
        int j = i;
        while (j > 0 && (t.re > g[j - 1].re || (t.re == g[j - 1].re && t.im < g[j - 1].im))) {
            g[j] = g[j - 1];
            j--;
        }
        g[j] = t;
    }
    for (int i = 0; i < ng; i++)
        groups[i] = g[i];
    *n_groups = (size_t)ng;
    if (re != NULL)
        for (int i = 0; i < ni; i++) {
            re[i] = wr[i] / sc + 0.0;
            im[i] = wi[i] / sc;
        }
    return QS_OK;
}

/* c = a b, all n x n with stride QS_MAT_MAX; c distinct from a and b. */
static void mat_mul_n(int n, double a[QS_MAT_MAX][QS_MAT_MAX], double b[QS_MAT_MAX][QS_MAT_MAX],
                      double c[QS_MAT_MAX][QS_MAT_MAX])
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int k = 0; k < n; k++)
                s += a[i][k] * b[k][j];
            c[i][j] = s;
        }
}

qs_err qs_mat_expm(size_t n, const double *a, size_t lda, double t, double *out, size_t ldo)
{
    qs_err e = check_input(a, n, n, lda, QS_MAT_MAX, QS_MAT_MAX);
    if (e != QS_OK)
        return e;
    if (out == NULL || ldo < n)
        return QS_ERR_ARG;
    if (!isfinite(t))
        return QS_ERR_NONFINITE;
    const int ni = (int)n;
    double b[QS_MAT_MAX][QS_MAT_MAX], term[QS_MAT_MAX][QS_MAT_MAX], next[QS_MAT_MAX][QS_MAT_MAX],
        sum[QS_MAT_MAX][QS_MAT_MAX];
    /* ||t A||_1, then the power of two that brings it to <= 1/2 (exact scaling) */
    double norm = 0;
    for (int j = 0; j < ni; j++) {
        double col = 0;
        for (int i = 0; i < ni; i++)
            col += fabs(t * a[(size_t)i * lda + (size_t)j]);
        norm = fmax(norm, col);
    }
    if (!isfinite(norm))
        return QS_ERR_NONFINITE;
    int s = 0;
    if (norm > 0.5) {
        (void)frexp(norm / 0.5, &s); /* norm / 2^s <= 1/2 */
        if (s > 1000)
            return QS_ERR_NONFINITE;
    }
    const double scale = ldexp(t, -s);
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++) {
            b[i][j] = scale * a[(size_t)i * lda + (size_t)j];
            term[i][j] = i == j ? 1.0 : 0.0;
            sum[i][j] = term[i][j];
        }
    /* sum = I + B + B^2/2! + ..., term = B^k / k! */
    for (int k = 1; k <= 30; k++) {
        mat_mul_n(ni, term, b, next);
        double tmax = 0, smax = 0;
        for (int i = 0; i < ni; i++)
            for (int j = 0; j < ni; j++) {
                term[i][j] = next[i][j] / k;
                sum[i][j] += term[i][j];
                tmax = fmax(tmax, fabs(term[i][j]));
                smax = fmax(smax, fabs(sum[i][j]));
            }
        if (tmax <= DBL_EPSILON * 0.0625 * smax)
            break;
    }
    for (int q = 0; q < s; q++) {
        mat_mul_n(ni, sum, sum, next);
        for (int i = 0; i < ni; i++)
            for (int j = 0; j < ni; j++)
                sum[i][j] = next[i][j];
    }
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++) {
            if (!isfinite(sum[i][j]))
                return QS_ERR_NONFINITE;
        }
    for (int i = 0; i < ni; i++)
        for (int j = 0; j < ni; j++)
            out[(size_t)i * ldo + (size_t)j] = sum[i][j] + 0.0;
    return QS_OK;
}
