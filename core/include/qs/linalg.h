/*
 * Dense linear algebra for the analysis tools: eigenvalues of a real non-symmetric matrix,
 * the multiplicity / Jordan structure of each distinct eigenvalue, numerical rank, and the
 * rank of the controllability matrix. Used on the models' linearisations (12 or 17 states).
 *
 * Always double, whatever qs_scalar is: these are off-line analyses of a linearisation,
 * not flight code, and float would leave ~3 digits after the k-th roots below.
 * Allocation-free: every work array is a fixed-size local of at most
 * QS_MAT_MAX x QS_MAT_MAX_COLS doubles (qs_mat_rank: 11.6 kB of stack; qs_mat_ctrb_rank,
 * the deepest: about 24 kB). No global state, so every routine is reentrant.
 *
 * Storage: a matrix is a flat row-major array with a leading dimension, element (i, j) at
 * a[i * lda + j], lda >= number of columns. A `double m[QS_MAT_MAX][QS_MAT_MAX]` is passed
 * as (&m[0][0], QS_MAT_MAX); a compact n x n array as (a, n). Inputs are never written.
 *
 * Errors: QS_ERR_ARG for a NULL pointer, a dimension outside the documented range,
 * lda too small or a tolerance >= 1; QS_ERR_NONFINITE when an input entry or tolerance is
 * NaN or infinite. The QR iteration's failure to converge is also reported as QS_ERR_ARG
 * (there is no dedicated code; not seen in testing, including 50 000 rotated Jordan
 * structures, the hardest case for QR).
 * On error the outputs are not written.
 */
#ifndef QS_LINALG_H
#define QS_LINALG_H

#include <stdbool.h>
#include <stddef.h>

#include "qs/error.h"

/* Largest square matrix: the largest model state (rigid body 13 + 4 rotors). */
#define QS_MAT_MAX 17
/* Most inputs of qs_mat_ctrb_rank: four rotor speeds, or U1..U4 and w. */
#define QS_CTRB_MAX_INPUTS 5
/* Widest matrix for the rank: a controllability matrix n x (n m) with m <= 5 inputs. */
#define QS_MAT_MAX_COLS (QS_CTRB_MAX_INPUTS * QS_MAT_MAX)
/* Double-shift QR sweeps allowed per deflation: QS_EIG_MAX_ITS_PER_ROW max(10, n) for the
   n x n block left after balancing (LAPACK's dlahqr limit), the count restarting after
   each eigenvalue or pair splits off; exceptional shifts after 10, 20, 30, ... of them.
   A random matrix needs about 2 sweeps per eigenvalue; a nearly defective cluster
   (rotated Jordan blocks of size 3-4) can wander for 100-150 before it deflates. */
#define QS_EIG_MAX_ITS_PER_ROW 30

/*
 * Default relative tolerance of the rank tests for an m x n matrix:
 * 10 max(m, n) eps (eps = DBL_EPSILON = 2.2e-16), i.e. 2.7e-14 for 12 x 12, 1.1e-13 for
 * 12 x 48. Why: Householder QR is backward stable with an error of a small multiple of
 * max(m, n) eps ||A|| (Higham, ch. 19), so anything below that level cannot be told from
 * round-off; the factor 10 is margin for the few eps of rounding already in a matrix that
 * was itself computed (a product, a linearisation in double).
 */
double qs_mat_rank_default_rtol(size_t m, size_t n);

/*
 * Eigenvalues of the real n x n matrix a (1 <= n <= QS_MAT_MAX).
 *
 * Method (the EISPACK balanc/orthes/hqr family, written from the textbook algorithms):
 *   1. exact scaling of a by a power of two (max |a_ij| in [0.5, 1)), undone at the end;
 *   2. if balance: permutations isolating the eigenvalues that can be read off the
 *      diagonal (rows or columns with no off-diagonal coupling), then power-of-two
 *      diagonal scaling of the rest, row i by 1/f and column i by f while that cuts
 *      their off-diagonal 1-norm by > 5 %; both are exact similarity transforms;
 *   3. Householder reduction of the remaining block to upper Hessenberg form;
 *   4. Francis implicit double-shift QR with deflation at |h_k,k-1| <= eps (|h_k-1,k-1| +
 *      |h_kk|), the start of each sweep moved below two consecutive small subdiagonals,
 *      the shifts the eigenvalues of the trailing 2 x 2 (when real, the one nearer h_nn
 *      taken twice, as LAPACK does: two distinct real shifts can make a nearly defective
 *      cluster wander without deflating), and exceptional shifts (a pair at
 *      0.75 s +- 0.66 i s off a corner, s = sum of two subdiagonals) every 10 sweeps.
 *
 * Output: re[n], im[n]. A complex pair is adjacent, positive imaginary part first, and
 * its two members have bit-identical real parts and opposite imaginary parts. Order:
 * real part descending; at equal real part, |imaginary part| ascending (a real
 * eigenvalue before a pair). The order is deterministic (no ties are broken by memory
 * layout). -0.0 is returned as +0.0.
 *
 * Accuracy: a simple eigenvalue is exact for a matrix within a few n eps ||A|| of a
 * (backward stable); its error is that times its condition number. A defective
 * eigenvalue with a Jordan block of size k scatters on a circle of radius about
 * eps^(1/k) ||A|| (1.5e-8 ||A|| for k = 2, 1e-4 for k = 4), but the mean of the k is
 * accurate to O(eps ||A||): qs_eig_structure reports that mean. Balancing makes a
 * matrix that is triangular up to a permutation (e.g. the paper model's A at hover)
 * exact: its eigenvalues come straight off the diagonal.
 *
 * balance = false skips step 2 (to exercise the QR on diagonal or triangular input, or
 * when a badly scaled row means something). Returns QS_ERR_ARG also when a block does
 * not converge within the QS_EIG_MAX_ITS_PER_ROW limit.
 */
qs_err qs_eig(size_t n, const double *a, size_t lda, bool balance, double *re, double *im);

/*
 * One distinct eigenvalue lambda (or conjugate pair) of qs_eig_structure.
 *
 * For a complex group only lambda with im > 0 is listed; its conjugate has the same
 * multiplicities and chain, so sum(real alg) + 2 sum(complex alg) = n.
 */
typedef struct qs_eig_group {
    double re, im; /* lambda: the mean of the computed eigenvalues in the group; im >= 0,
                      and im == 0.0 exactly for a real group */
    double spread; /* max |computed eigenvalue - lambda| over the group (>= 0): how far
                      QR scattered a multiple eigenvalue */
    size_t alg;    /* algebraic multiplicity m: number of eigenvalues in the group */
    size_t geom;   /* geometric multiplicity: n - rank(A - lambda I), 1 <= geom <= alg */
    size_t chain;  /* longest Jordan chain: smallest k with rank((A - lambda I)^k) =
                      rank((A - lambda I)^(k+1)); 1 <= chain <= alg. The free response
                      of this mode grows like t^(chain - 1) e^(re t) */
} qs_eig_group;

/*
 * Distinct eigenvalues of a (1 <= n <= QS_MAT_MAX) with their multiplicity and Jordan
 * structure. groups must hold n entries; *n_groups receives the number written. Order as
 * in qs_eig (re descending, then im ascending). re/im (each n, or both NULL) receive the
 * individual eigenvalues exactly as qs_eig(..., balance = true) returns them.
 *
 * rtol is the relative uncertainty of a in Frobenius norm (a is taken to stand for every
 * matrix within rtol ||A||_F of it); rtol <= 0 selects qs_mat_rank_default_rtol(n, n).
 * Pass a larger rtol when a is itself the result of a computation with larger error
 * (e.g. a finite-difference Jacobian: rtol ~ 1e-7).
 *
 * Grouping. Repeated eigenvalues do not come out of QR repeated: a Jordan block of size k
 * perturbed by delta (here: round-off, delta ~ n eps ||A||) splits into k eigenvalues on a
 * circle of radius ~ delta^(1/k), so no fixed tolerance fits both a double root (1e-8)
 * and a 4-chain (1e-4) without merging genuinely distinct eigenvalues elsewhere. Instead a
 * candidate group is accepted only when the ranks confirm it:
 *   - candidates are the clusters of single-linkage clustering of the computed
 *     eigenvalues in the complex plane, taken top-down: start with all n; a rejected
 *     cluster is cut at its longest minimum-spanning-tree edge and the parts are tried;
 *   - a cluster of k eigenvalues with mean lambda passes a cheap radius gate
 *     spread^k <= 1e4 k rtol in units where ||A||_F ~ 1 (the delta^(1/k) law with a
 *     wide margin), then is accepted iff the nullities of (A - lambda I)^j,
 *     j = 1, 2, ..., grow and stabilise at exactly k (the generalised eigenspace has
 *     dimension k). A single eigenvalue is always accepted (alg = geom = chain = 1).
 * The mean of a cluster is accurate to O(eps ||A||) even where the members scatter by
 * eps^(1/k), so lambda is a good centre. Two eigenvalues are merged exactly when the
 * ranks cannot tell A from a matrix in which they coincide: the resolution is about
 * rtol^(1/k) ||A|| for k merged eigenvalues (2e-7 for a pair, 4e-4 for a 4-chain at
 * the default rtol of a 12 x 12 and ||A|| = 1), which is the best possible at that uncertainty.
 * Close but well separated eigenvalues of a normal matrix (1 and 1 + 1e-6) stay apart.
 *
 * Nullities without powers. (A - lambda I)^j is never formed: with N = A - lambda I and
 * V an orthonormal basis of ker N^(j-1), ker N^j = {x : N x in ker N^(j-1)}, so
 * nullity(N^j) = nullity((I - V V^T) N), and V for the next step is that null space.
 * Each null space comes from the rank routine's pivoted QR (of the transpose, whose last
 * columns of Q span the null space), with an absolute threshold j rtol ||A||_F on
 * |R_kk| in place of the relative one: the perturbation of N is rtol ||A||_F (the
 * matrix's uncertainty covers the error in lambda too), the factor j the error carried
 * in V. Why not the ranks of the explicit powers: N^j is entirely round-off once j
 * exceeds the chain length (a threshold relative to its own |R_11| would call that noise
 * full rank), and the directions of the other eigenvalues mu shrink like
 * |mu - lambda|^j in N^j, so for long chains they sink below any threshold tied to the
 * perturbation and are counted as null.
 *
 * Complex groups: lambda = a + ib, b > 0. The same with the real matrix
 * Q = (A - aI)^2 + b^2 I = (A - lambda I)(A - conj(lambda) I), whose kernel (and that of
 * its powers) is the sum of the kernels for lambda and conj(lambda), each of the same
 * dimension: nullity(Q^j) = 2 nullity((A - lambda I)^j); threshold from
 * ||dQ|| <= 2 (||A - aI|| + b) rtol ||A||. This is less sharp than the real case when b
 * is small next to ||A||, but needs no complex arithmetic.
 *
 * Doubtful cases: with a larger cluster than the tolerance can resolve (e.g. a
 * 6-fold defective eigenvalue from a matrix with 1e-10 relative error), the ranks fail
 * to confirm it and it is reported as simple eigenvalues spread over ~ (1e-10)^(1/6);
 * pass a larger rtol. Likewise for a strongly non-normal A (||A|| >> |eigenvalues|,
 * e.g. 1e3 times): the higher chain vectors are then so sensitive that a 4-chain may
 * not be confirmed at the default rtol (measured: ~0.1 % of random Jordan structures
 * behind integer similarities with ||A|| ~ 4e3; none behind orthogonal ones).
 * Cost: typically 20-100 us for n = 17 (one QR per candidate group and chain step).
 */
qs_err qs_eig_structure(size_t n, const double *a, size_t lda, double rtol, qs_eig_group *groups,
                        size_t *n_groups, double *re, double *im);

/*
 * Numerical rank of the m x n matrix a (1 <= m <= QS_MAT_MAX, 1 <= n <= QS_MAT_MAX_COLS)
 * by Householder QR with column pivoting (rank-revealing): at step k the remaining column
 * of largest norm (recomputed, not downdated; lowest index on ties) becomes column k, so
 * |R_11| >= |R_22| >= ... and |R_11| is within sqrt(n) of ||A||_2.
 *
 * rank = the number of leading k with |R_kk| > rtol |R_11| (0 for the zero matrix);
 * rtol <= 0 selects qs_mat_rank_default_rtol(m, n); rtol must be < 1. If rdiag is not
 * NULL it receives the min(m, n) values |R_kk| (same units as a), nonincreasing up to
 * rounding: the gap after rdiag[rank - 1] shows how clear-cut the rank is.
 *
 * Column pivoting reveals the rank reliably in practice; unlike the SVD it can
 * overestimate the numerical rank of contrived matrices (Kahan's), where |R_kk| stays
 * far above the k-th singular value.
 */
qs_err qs_mat_rank(size_t m, size_t n, const double *a, size_t lda, double rtol, size_t *rank,
                   double *rdiag);

/*
 * Rank of the controllability matrix C = [B, AB, A^2 B, ..., A^(n-1) B] of the pair
 * (A n x n, B n x m), 1 <= n <= QS_MAT_MAX, 1 <= m <= QS_CTRB_MAX_INPUTS; the pair is
 * controllable iff *rank == n. The states not counted are the uncontrollable subspace
 * (e.g. x, vx of the paper model at hover, where only tilting moves them and the
 * linearisation has no such coupling).
 *
 * Scaling: block k is formed as (A/s)^k B with s the power of two just above
 * min(||A||_F, sqrt(||A||_1 ||A||_inf)), an upper bound of ||A||_2 (within a factor 2),
 * i.e. column block k of C is multiplied by s^-k. This leaves the exact rank unchanged
 * and keeps every block at most ||B||_2 in size; unscaled, A^(n-1) B would be
 * ||A||^(n-1) times larger than B (1e33 for ||A|| = 1e3, n = 12), and the relative
 * tolerance would then wipe out the directions B reaches directly. A common scale for
 * all blocks (not one per block) on purpose: normalising each block by its own norm
 * would blow a block that is mostly round-off up to O(1) and count the noise as new
 * directions. What it cannot fix: a state reached only at a high power through weak
 * couplings, so that its part of (A/s)^k B is below rtol of the largest column (e.g.
 * couplings of 1e-2 s over 7 steps), is not counted. Rows (states) are not rescaled:
 * choose the state units so that their sizes are comparable, as for any rank test.
 *
 * The rank of the n x (n m) matrix is that of qs_mat_rank with rtol (<= 0: the default
 * for n x (n m)).
 */
qs_err qs_mat_ctrb_rank(size_t n, size_t m, const double *a, size_t lda, const double *b,
                        size_t ldb, double rtol, size_t *rank);

/*
 * out = exp(t A) for the n x n matrix a (1 <= n <= QS_MAT_MAX), t finite: the exact solution
 * operator of dx/dt = A x (x(t) = exp(t A) x(0)). out (leading dimension ldo >= n) must not
 * overlap a.
 *
 * Method: scaling and squaring with a Taylor series. B = t A / 2^s with s the smallest
 * whole number such that ||B||_1 <= 1/2; exp(B) by its Taylor series to the first term
 * below eps (at most 30 terms; the remainder after degree m is < 2 ||B||^(m+1)/(m+1)!);
 * then s squarings. For a nilpotent A (A^k = 0, the paper model at hover) the series ends by
 * itself and the result is the polynomial I + tA + ... + (tA)^(k-1)/(k-1)!, exact up to
 * rounding. Relative error a few n eps cond; the squarings can lose accuracy for strongly
 * non-normal A with ||tA|| >> 1 (Moler and Van Loan's "Nineteen dubious ways").
 * Returns QS_OK, QS_ERR_ARG or QS_ERR_NONFINITE (an input or the result).
 */
qs_err qs_mat_expm(size_t n, const double *a, size_t lda, double t, double *out, size_t ldo);

#endif /* QS_LINALG_H */
