/*
 * The fixed-point primitives (core/include/qs/fixed.h) against independent references:
 * long double libm (x86-64: 64-bit mantissa, so products of two int32 and their scalings
 * by powers of two are exact there) and exact integer identities. Never against the
 * functions' own output, except for the documented exact properties (quarter-turn
 * rotation of sincos, odd symmetry of the half-even multiply).
 *
 * Runtime: the default sweeps cover every quadrant densely (sincos on a 2^24-point grid,
 * 2^10 angles about every quadrant boundary and every table knot and midpoint, 10^6
 * pseudo-random angles). QS_TEST_EXHAUSTIVE=1 runs sincos over all 2^32 angles instead of
 * the grid (about 5 min): the reference of u in [0, 2^30) computed once, and the four
 * quadrants q 2^30 + u checked against it rotated (sin(q pi/2 + x) = (sin, cos, -sin,
 * -cos)(x) exactly, so this is the same as calling sinl/cosl on every angle, within the
 * long double rounding of ~1e-19).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "qs/fixed.h"
#include "qs_test.h"

#if LDBL_MANT_DIG < 64
/* The references below need a 64-bit mantissa (exact 62-bit products); without one the
   test would measure the reference's rounding. */
int main(void)
{
    printf("test_fixed: long double has %d bits of mantissa (< 64): skipped\n", LDBL_MANT_DIG);
    return QS_TEST_SKIP;
}
#else

#define PI_L 0xc.90fdaa22168c235p-2L /* pi to 64 bits */
#define Q30 1073741824.0L

/* ---- the test's own generator: 64-bit LCG (Knuth's MMIX constants), high halves ---- */
static uint64_t lcg_state = UINT64_C(0x853c49e6748fea9b);

static uint32_t lcg32(void)
{
    lcg_state = lcg_state * UINT64_C(6364136223846793005) + UINT64_C(1442695040888963407);
    return (uint32_t)(lcg_state >> 32);
}

static uint64_t lcg64(void)
{
    const uint64_t hi = lcg32();
    return (hi << 32) | lcg32();
}

/* An int32 of random magnitude (0 to 31 bits) and sign, INT32_MIN and INT32_MAX included. */
static int32_t lcg_i32_any(void)
{
    const uint32_t v = lcg32() >> (lcg32() & 31u);
    return (lcg32() & 1u) ? (int32_t)(v >> 1) : -(int32_t)(v >> 1) - (int32_t)(v & 1u);
}

/* uniform over all of int32 */
static int32_t lcg_i32_full(void)
{
    return (int32_t)((int64_t)lcg32() - INT64_C(2147483648));
}

static double seconds_since(clock_t t0)
{
    return (double)(clock() - t0) / CLOCKS_PER_SEC;
}

/* The exact clamp of the contract, written out. */
static int64_t clamp_ref(int64_t x)
{
    return x > INT32_MAX ? INT32_MAX : x < -(int64_t)INT32_MAX ? -(int64_t)INT32_MAX : x;
}

/* ---- sat32, add, sub, the status word ---- */

static void test_saturation(void)
{
    qs_q_status st = {0};
    static const int64_t in_range[] = {0, 1, -1, INT32_MAX, -(int64_t)INT32_MAX, 12345};
    static const int64_t above[] = {(int64_t)INT32_MAX + 1, INT64_MAX, (int64_t)1 << 40};
    static const int64_t below[] = {INT32_MIN, (int64_t)INT32_MIN - 1, INT64_MIN,
                                    -((int64_t)1 << 40)};
    size_t i;

    for (i = 0; i < sizeof in_range / sizeof in_range[0]; i++)
        QS_CHECK_INT(qs_q_sat32(in_range[i], &st), in_range[i]);
    QS_CHECK_INT(st.saturated, 0);
    for (i = 0; i < sizeof above / sizeof above[0]; i++) {
        qs_q_status s1 = {0};
        QS_CHECK_INT(qs_q_sat32(above[i], &s1), INT32_MAX);
        QS_CHECK_INT(s1.saturated, QS_Q_ST_ANY | QS_Q_ST_ADD);
    }
    for (i = 0; i < sizeof below / sizeof below[0]; i++) {
        qs_q_status s1 = {0};
        QS_CHECK_INT(qs_q_sat32(below[i], &s1), -INT32_MAX);
        QS_CHECK_INT(s1.saturated, QS_Q_ST_ANY | QS_Q_ST_ADD);
    }

    /* add / sub at both ends: INT32_MAX + 1 style cases never wrap. */
    {
        struct { int32_t a, b; int64_t sum, diff; } c[] = {
            {INT32_MAX, 1, INT32_MAX, INT32_MAX - 1},
            {INT32_MAX, INT32_MAX, INT32_MAX, 0},
            {-INT32_MAX, -1, -INT32_MAX, -INT32_MAX + 1},
            {-INT32_MAX, 1, -INT32_MAX + 1, -INT32_MAX},
            {INT32_MIN, 0, -INT32_MAX, -INT32_MAX},
            {INT32_MIN, INT32_MIN, -INT32_MAX, 0},
            {0, INT32_MIN, -INT32_MAX, INT32_MAX},
            {INT32_MAX, INT32_MIN, -1, INT32_MAX},
            {-1, INT32_MAX, INT32_MAX - 1, INT32_MIN + 1},
            {-2, INT32_MAX, INT32_MAX - 2, -INT32_MAX},
        };
        for (i = 0; i < sizeof c / sizeof c[0]; i++) {
            qs_q_status sa = {0}, sb = {0};
            const int64_t es = (int64_t)c[i].a + c[i].b, ed = (int64_t)c[i].a - c[i].b;
            QS_CHECK_INT(qs_q_add(c[i].a, c[i].b, &sa), c[i].sum);
            QS_CHECK_INT(qs_q_sub(c[i].a, c[i].b, &sb), c[i].diff);
            QS_CHECK_INT(sa.saturated, clamp_ref(es) != es ? (QS_Q_ST_ANY | QS_Q_ST_ADD) : 0);
            QS_CHECK_INT(sb.saturated, clamp_ref(ed) != ed ? (QS_Q_ST_ANY | QS_Q_ST_ADD) : 0);
        }
    }

    /* Random: exact int64 reference, flag exactly when clamped. */
    {
        long bad = 0, flagged = 0;
        for (i = 0; i < 200000; i++) {
            const int32_t a = (i & 1) ? lcg_i32_full() : lcg_i32_any();
            const int32_t b = (i & 1) ? lcg_i32_full() : lcg_i32_any();
            const int64_t es = (int64_t)a + b, ed = (int64_t)a - b;
            qs_q_status sa = {0}, sb = {0};
            if (qs_q_add(a, b, &sa) != clamp_ref(es) || qs_q_sub(a, b, &sb) != clamp_ref(ed))
                bad++;
            if ((sa.saturated != 0) != (clamp_ref(es) != es) ||
                (sb.saturated != 0) != (clamp_ref(ed) != ed))
                bad++;
            flagged += sa.saturated != 0;
        }
        QS_CHECK_INT(bad, 0);
        QS_CHECK(flagged > 1000); /* the generator does reach the ends */
    }
}

static void test_sticky(void)
{
    qs_q_status st = {0};
    int32_t s, c;
    QS_CHECK_INT(qs_q_add(1, 2, &st), 3);
    QS_CHECK_INT(st.saturated, 0);
    (void)qs_q_add(INT32_MAX, 1, &st);
    QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_ADD);
    /* in-range operations leave it alone */
    QS_CHECK_INT(qs_q_add(1, 2, &st), 3);
    QS_CHECK_INT(qs_q_mul(3, 5, 1, &st), 8);
    QS_CHECK_INT(qs_q_sqrt(4, 0, &st), 2);
    qs_q_sincos(0, &s, &c);
    QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_ADD);
    /* further kinds accumulate */
    (void)qs_q_mul(INT32_MAX, INT32_MAX, 1, &st);
    QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_ADD | QS_Q_ST_MUL);
    (void)qs_q_sqrt(-1, 16, &st);
    QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_ADD | QS_Q_ST_MUL | QS_Q_ST_DOMAIN);
    (void)qs_q_from_double(1e30, 16, &st);
    QS_CHECK_INT(st.saturated,
                 QS_Q_ST_ANY | QS_Q_ST_ADD | QS_Q_ST_MUL | QS_Q_ST_DOMAIN | QS_Q_ST_RANGE);
    QS_CHECK_INT(qs_q_sub(7, 2, &st), 5);
    QS_CHECK_INT(st.saturated,
                 QS_Q_ST_ANY | QS_Q_ST_ADD | QS_Q_ST_MUL | QS_Q_ST_DOMAIN | QS_Q_ST_RANGE);
    /* bits the caller put there survive too (OR, never assignment) */
    {
        qs_q_status s2 = {UINT32_C(0x80000000)};
        (void)qs_q_add(1, 1, &s2);
        (void)qs_q_mul(INT32_MIN, INT32_MIN, 31, &s2);
        QS_CHECK_INT(s2.saturated, UINT32_C(0x80000000) | QS_Q_ST_ANY | QS_Q_ST_MUL);
    }
}

/* ---- multiply ---- */

/* floor(a b 2^-s + 1/2) and rint(a b 2^-s) (ties to even, the default rounding mode),
   before the clamp; exact in long double: a b has <= 62 bits, and adding 1/2 to a multiple
   of 2^-s (s >= 1) below 2^62 spans <= 64 bits. */
static long double mul_ref_up(int32_t a, int32_t b, unsigned s)
{
    const long double v = ldexpl((long double)a * (long double)b, -(int)s);
    return s == 0 ? v : floorl(v + 0.5L);
}

static long double mul_ref_even(int32_t a, int32_t b, unsigned s)
{
    return rintl(ldexpl((long double)a * (long double)b, -(int)s));
}

/* a Q result against its unclamped reference r: the clamped value, and the flag exactly
   when r is outside the range */
static int q_matches(int32_t got, uint32_t flags, uint32_t kind, long double r)
{
    if (r > (long double)INT32_MAX)
        return got == INT32_MAX && flags == (QS_Q_ST_ANY | kind);
    if (r < -(long double)INT32_MAX)
        return got == -INT32_MAX && flags == (QS_Q_ST_ANY | kind);
    return (long double)got == r && flags == 0;
}

static void test_mul(void)
{
    qs_q_status st = {0};
    unsigned s;
    long i, bad_up = 0, bad_even = 0, bad_sym = 0;

    /* Exact halves (a b = odd multiple of 2^(s-1)): half up goes toward +infinity. */
    QS_CHECK_INT(qs_q_mul(1, 1, 1, &st), 1);   /*  0.5 ->  1 */
    QS_CHECK_INT(qs_q_mul(-1, 1, 1, &st), 0);  /* -0.5 ->  0 */
    QS_CHECK_INT(qs_q_mul(3, 1, 1, &st), 2);   /*  1.5 ->  2 */
    QS_CHECK_INT(qs_q_mul(-3, 1, 1, &st), -1); /* -1.5 -> -1 */
    QS_CHECK_INT(qs_q_mul(5, 1, 1, &st), 3);   /*  2.5 ->  3 */
    QS_CHECK_INT(qs_q_mul(1, -5, 1, &st), -2); /* -2.5 -> -2 */
    QS_CHECK_INT(qs_q_mul(3, 4, 3, &st), 2);   /*  12/8 = 1.5 -> 2 */
    QS_CHECK_INT(qs_q_mul(-3, 4, 3, &st), -1);
    QS_CHECK_INT(qs_q_mul(-3, -4, 3, &st), 2);
    QS_CHECK_INT(qs_q_mul(7, 1 << 29, 30, &st), 4);   /* 3.5 in Q30 x 0.5 */
    QS_CHECK_INT(qs_q_mul(-7, 1 << 29, 30, &st), -3); /* -3.5 -> -3 */
    /* just off the halves */
    QS_CHECK_INT(qs_q_mul(-5, 1, 2, &st), -1); /* -1.25 -> -1 */
    QS_CHECK_INT(qs_q_mul(-7, 1, 2, &st), -2); /* -1.75 -> -2 */
    /* half-even */
    QS_CHECK_INT(qs_q_mul_rne(1, 1, 1, &st), 0);    /*  0.5 -> 0 */
    QS_CHECK_INT(qs_q_mul_rne(-1, 1, 1, &st), 0);   /* -0.5 -> 0 */
    QS_CHECK_INT(qs_q_mul_rne(3, 1, 1, &st), 2);    /*  1.5 -> 2 */
    QS_CHECK_INT(qs_q_mul_rne(-3, 1, 1, &st), -2);  /* -1.5 -> -2 */
    QS_CHECK_INT(qs_q_mul_rne(5, 1, 1, &st), 2);    /*  2.5 -> 2 */
    QS_CHECK_INT(qs_q_mul_rne(-5, 1, 1, &st), -2);  /* -2.5 -> -2 */
    QS_CHECK_INT(qs_q_mul_rne(-7, 1, 2, &st), -2);  /* -1.75 */
    QS_CHECK_INT(qs_q_mul_rne(-5, 1, 2, &st), -1);  /* -1.25 */
    QS_CHECK_INT(st.saturated, 0);

    /* Extremes and shift edges. */
    {
        struct { int32_t a, b; unsigned s; int64_t up; uint32_t flag; } c[] = {
            {INT32_MIN, INT32_MIN, 31, INT32_MAX, QS_Q_ST_ANY | QS_Q_ST_MUL}, /* 2^31 */
            {INT32_MIN, INT32_MIN, 32, 1 << 30, 0},
            {INT32_MIN, INT32_MIN, 62, 1, 0},
            {INT32_MIN, INT32_MAX, 31, -INT32_MAX, 0}, /* -(2^31 - 1) exactly */
            {INT32_MIN, INT32_MAX, 30, -INT32_MAX, QS_Q_ST_ANY | QS_Q_ST_MUL},
            {INT32_MAX, INT32_MAX, 30, INT32_MAX, QS_Q_ST_ANY | QS_Q_ST_MUL},
            {INT32_MAX, INT32_MAX, 62, 1, 0}, /* 1 - 2^-30 + 2^-62 -> 1 */
            {INT32_MAX, -INT32_MAX, 62, -1, 0},
            {INT32_MAX, 1, 62, 0, 0},
            {-INT32_MAX, 1, 62, 0, 0},
            {INT32_MAX, 2, 1, INT32_MAX, 0},
            {INT32_MAX, 3, 1, INT32_MAX, QS_Q_ST_ANY | QS_Q_ST_MUL},
            {INT32_MIN, 1, 0, -INT32_MAX, QS_Q_ST_ANY | QS_Q_ST_MUL}, /* shift 0: exact product */
            {46341, 46341, 0, INT32_MAX, QS_Q_ST_ANY | QS_Q_ST_MUL},
            {46340, 46340, 0, 2147395600, 0},
            {INT32_MAX, INT32_MAX, 63, 0, QS_Q_ST_ANY | QS_Q_ST_DOMAIN},
            {1, 1, 200, 0, QS_Q_ST_ANY | QS_Q_ST_DOMAIN},
        };
        size_t k;
        for (k = 0; k < sizeof c / sizeof c[0]; k++) {
            qs_q_status s1 = {0}, s2 = {0};
            QS_CHECK_INT(qs_q_mul(c[k].a, c[k].b, c[k].s, &s1), c[k].up);
            QS_CHECK_INT(s1.saturated, c[k].flag);
            /* none of these is a half: rne agrees */
            QS_CHECK_INT(qs_q_mul_rne(c[k].a, c[k].b, c[k].s, &s2), c[k].up);
            QS_CHECK_INT(s2.saturated, c[k].flag);
        }
    }

    /* Random operands of every size and every shift against the exact references; half of
       them forced onto an exact half (b = 2^(s-1) odd-multiple cases). */
    for (i = 0; i < 400000; i++) {
        int32_t a = (i & 2) ? lcg_i32_full() : lcg_i32_any();
        int32_t b = (i & 2) ? lcg_i32_full() : lcg_i32_any();
        qs_q_status s1 = {0}, s2 = {0}, s3 = {0};
        int32_t up, even;
        s = 1u + lcg32() % 62u;
        if ((i & 1) && s <= 30u) {
            /* odd a times 2^(s-1) times 1 or 3, either sign: an exact half */
            a |= 1;
            b = (1 << (s - 1u)) * ((lcg32() & 1u) ? 3 : 1) * ((lcg32() & 1u) ? -1 : 1);
        }
        up = qs_q_mul(a, b, s, &s1);
        even = qs_q_mul_rne(a, b, s, &s2);
        bad_up += !q_matches(up, s1.saturated, QS_Q_ST_MUL, mul_ref_up(a, b, s));
        bad_even += !q_matches(even, s2.saturated, QS_Q_ST_MUL, mul_ref_even(a, b, s));
        if (a != INT32_MIN)
            bad_sym += qs_q_mul_rne(-a, b, s, &s3) != -even;
    }
    QS_CHECK_INT(bad_up, 0);
    QS_CHECK_INT(bad_even, 0);
    QS_CHECK_INT(bad_sym, 0);
    /* shift 0 */
    for (i = 0; i < 100000; i++) {
        const int32_t a = (i & 1) ? lcg_i32_full() : lcg_i32_any();
        const int32_t b = (i & 1) ? lcg_i32_full() : lcg_i32_any();
        qs_q_status s1 = {0};
        const int32_t p = qs_q_mul(a, b, 0, &s1);
        bad_up += !q_matches(p, s1.saturated, QS_Q_ST_MUL, (long double)((int64_t)a * b));
    }
    QS_CHECK_INT(bad_up, 0);
}

/* ---- angles ---- */

/* 2^31/pi = KH + KL: KH has 32 significant bits (rad KH is exact), KL the rest to 64 bits
   (mpmath). A reference of a few 1e-11 units, unlike rad (2^31/pi) rounded once. */
#define KH 683565275.5L
#define KL 0x9c882a53f84eafa4p-67L

/* |got - ref| modulo a turn, in angle units; |ref| < 2^33 (reduce larger ones first) */
static long double angle_err(qs_q_angle got, long double ref_units)
{
    long double e = fmodl((long double)got - ref_units, 4294967296.0L);
    if (e > 2147483648.0L)
        e -= 4294967296.0L;
    if (e <= -2147483648.0L)
        e += 4294967296.0L;
    return fabsl(e);
}

/* The Cortex-M0's widening products from 16-bit parts against the host's own 64-bit
   products: edges (0, +-1, the halves' borders, INT32_MIN and MAX) and 200,000 random pairs. */
static void test_widening(void)
{
    static const int32_t edge[] = { 0, 1, -1, 0xffff, 0x10000, -0x10000, -0xffff, 0x7fff,
                                    0x8000, -0x8000, INT32_MAX, INT32_MIN, INT32_MIN + 1,
                                    0x7fff0000, (int32_t)0x80008000u, 0x12345678 };
    const int ne = (int)(sizeof edge / sizeof edge[0]);
    int bad = 0;
    for (int i = 0; i < ne + 200000; i++) {
        const int32_t a = i < ne * ne ? edge[i % ne] : (int32_t)lcg32();
        const int32_t b = i < ne * ne ? edge[i / ne] : (int32_t)lcg32();
        bad += qs_q_smull_parts_(a, b) != (int64_t)a * b;
        bad += qs_q_umull_parts_((uint32_t)a, (uint32_t)b) != (uint64_t)(uint32_t)a * (uint32_t)b;
    }
    QS_CHECK(bad == 0);
}

static void test_angle(void)
{
    unsigned f;
    long i;
    long double max_from = 0, max_to = 0, max_from_excess = 0;
    long bad_rt = 0, bad_rt2 = 0;

    /* exact points */
    QS_CHECK_INT(qs_q_angle_from_rad(0, 16), 0);
    QS_CHECK_INT(qs_q_angle_to_rad(0, 16), 0);
    for (f = 0; f <= 29; f++) {
        const int64_t pi_f = (int64_t)floorl(ldexpl(PI_L, (int)f) + 0.5L);
        QS_CHECK_INT(qs_q_angle_to_rad(QS_Q_ANGLE_HALF, f), pi_f); /* +pi, not -pi */
        QS_CHECK(qs_q_angle_to_rad(QS_Q_ANGLE_HALF + 1u, f) < 0);
        QS_CHECK_INT(qs_q_angle_to_rad(QS_Q_ANGLE_QUARTER, f),
                     (int64_t)floorl(ldexpl(PI_L, (int)f - 1) + 0.5L));
        QS_CHECK_INT(qs_q_angle_to_rad(0u - QS_Q_ANGLE_QUARTER, f),
                     -(int64_t)floorl(ldexpl(PI_L, (int)f - 1) + 0.5L));
    }
    /* 30, 31: clamped where out of range; > 31: 0 */
    QS_CHECK_INT(qs_q_angle_to_rad(QS_Q_ANGLE_HALF, 30), INT32_MAX);
    QS_CHECK_INT(qs_q_angle_to_rad(QS_Q_ANGLE_HALF + 1u, 31), -INT32_MAX);
    QS_CHECK_INT(qs_q_angle_to_rad(UINT32_C(0x10000000), 31), 843314857); /* pi/8 in Q31 */
    QS_CHECK_INT(qs_q_angle_to_rad(QS_Q_ANGLE_HALF, 32), 0);
    QS_CHECK_INT(qs_q_angle_from_rad(12345, 32), 0);

    /* from_rad: any int32, every format, against rad 2^(31-f)/pi mod 2^32 */
    for (f = 0; f <= 31; f++) {
        for (i = 0; i < 40000; i++) {
            const int32_t rad = i < 8 ? (int32_t[]){0, 1, -1, INT32_MAX, INT32_MIN, 2, -2,
                                                    INT32_MIN + 1}[i]
                                      : lcg_i32_any();
            const long double ref = fmodl(ldexpl((long double)rad * KH, -(int)f), 4294967296.0L) +
                                    ldexpl((long double)rad * KL, -(int)f);
            const long double e = angle_err(qs_q_angle_from_rad(rad, f), ref);
            const long double bound = 0.5L + 0.25L * ldexpl(1, -(int)f);
            if (e > max_from)
                max_from = e;
            if (e - bound > max_from_excess)
                max_from_excess = e - bound;
        }
    }
    printf("test_fixed: angle_from_rad max error %.4Lf units of 2^-32 turn (bound 0.5 + 0.25 "
           "2^-f; largest excess over it %.2Le)\n", max_from, max_from_excess);
    QS_CHECK(max_from_excess <= 1e-6L);

    /* to_rad over the whole circle, f 0..29, against s pi 2^(f-31). */
    for (f = 0; f <= 29; f++) {
        for (i = 0; i < 40000; i++) {
            const qs_q_angle a = i < 4 ? (qs_q_angle[]){0, 1, QS_Q_ANGLE_HALF, UINT32_MAX}[i]
                                       : lcg32();
            const long double sa = a > QS_Q_ANGLE_HALF ? (long double)a - 4294967296.0L
                                                       : (long double)a;
            const long double ref = ldexpl(sa * PI_L, (int)f - 31);
            const long double e = fabsl((long double)qs_q_angle_to_rad(a, f) - ref);
            if (e > max_to)
                max_to = e;
        }
    }
    printf("test_fixed: angle_to_rad max error %.6Lf LSB (bound 0.5)\n", max_to);
    QS_CHECK(max_to <= 0.5L + 1e-6L);

    /* Round trips: rad -> angle -> rad is exact for |rad| < pi 2^f, f <= 29; angle -> rad ->
       angle within half a Q(f) LSB in angle units (+ 1). */
    for (f = 0; f <= 29; f++) {
        const int64_t lim = (int64_t)floorl(ldexpl(PI_L, (int)f)) - 1;
        const long double half_lsb = 0.5L * ldexpl(1.0L / PI_L, 31 - (int)f);
        for (i = 0; i < 20000; i++) {
            const int32_t rad = (int32_t)((int64_t)(lcg64() % (uint64_t)(2 * lim + 1)) - lim);
            const qs_q_angle a = lcg32();
            const qs_q_angle back = qs_q_angle_from_rad(qs_q_angle_to_rad(a, f), f);
            bad_rt += qs_q_angle_to_rad(qs_q_angle_from_rad(rad, f), f) != rad;
            bad_rt2 += angle_err(back, (long double)a) > half_lsb + 1.0L;
        }
    }
    QS_CHECK_INT(bad_rt, 0);
    QS_CHECK_INT(bad_rt2, 0);

    /* Wrap: 2 pi (and any multiple) is a full turn; sums wrap exactly by unsigned overflow,
       so from_rad(x) + from_rad(y) == from_rad(x + y) within the two roundings. */
    {
        /* Q28 2 pi and pi are off the true values by up to half an LSB (1.27 units): the
           expected angle is that offset, near 0 or 2^31 */
        const unsigned f2 = 28;
        const int32_t twopi = (int32_t)floorl(ldexpl(2.0L * PI_L, (int)f2) + 0.5L);
        const int32_t pi = (int32_t)floorl(ldexpl(PI_L, (int)f2) + 0.5L);
        const long double d2 = ldexpl((long double)twopi - ldexpl(2.0L * PI_L, (int)f2),
                                      31 - (int)f2) / PI_L;
        const long double d1 = ldexpl((long double)pi - ldexpl(PI_L, (int)f2), 31 - (int)f2) /
                               PI_L;
        long bad = 0;
        QS_CHECK(angle_err(qs_q_angle_from_rad(twopi, f2), d2) <= 0.51L);
        QS_CHECK(angle_err(qs_q_angle_from_rad(-twopi, f2), -d2) <= 0.51L);
        QS_CHECK(angle_err(qs_q_angle_from_rad(pi, f2), 2147483648.0L + d1) <= 0.51L);
        QS_CHECK(angle_err(qs_q_angle_from_rad(-pi, f2), 2147483648.0L - d1) <= 0.51L);
        QS_CHECK_INT((qs_q_angle)(UINT32_C(0xc0000000) + QS_Q_ANGLE_HALF), QS_Q_ANGLE_QUARTER);
        for (i = 0; i < 100000; i++) {
            const int32_t x = (int32_t)(lcg32() >> 3) - (1 << 28);
            const int32_t y = (int32_t)(lcg32() >> 3) - (1 << 28);
            const qs_q_angle sum = qs_q_angle_from_rad(x, f2) + qs_q_angle_from_rad(y, f2);
            bad += angle_err(sum, (long double)qs_q_angle_from_rad(x + y, f2)) > 2.0L;
            /* odd within 1 unit (halves go up) */
            bad += angle_err(qs_q_angle_from_rad(-x, f2),
                             -(long double)qs_q_angle_from_rad(x, f2)) > 1.0L;
        }
        QS_CHECK_INT(bad, 0);
    }
}

/* ---- sin, cos ---- */

struct trig_stats {
    long n;
    long double max_s, max_c, max_pyth; /* absolute */
    qs_q_angle at_s, at_c, at_pyth;
    long bad_range, bad_rot;
};

static void track_max(long double e, qs_q_angle a, long double *max, qs_q_angle *at)
{
    if (e > *max) {
        *max = e;
        *at = a;
    }
}

/* one angle, against a reference (sin, cos) */
static void trig_check(struct trig_stats *t, qs_q_angle a, long double rs, long double rc)
{
    int32_t s, c;
    int64_t p;
    qs_q_sincos(a, &s, &c);
    t->n++;
    if (s > (1 << 30) || s < -(1 << 30) || c > (1 << 30) || c < -(1 << 30))
        t->bad_range++;
    p = (int64_t)s * s + (int64_t)c * c - ((int64_t)1 << 60); /* exact: |s|, |c| <= 2^31 */
    track_max(fabsl((long double)s / Q30 - rs), a, &t->max_s, &t->at_s);
    track_max(fabsl((long double)c / Q30 - rc), a, &t->max_c, &t->at_c);
    track_max(fabsl(ldexpl((long double)p, -60)), a, &t->max_pyth, &t->at_pyth);
}

static void trig_check_ref(struct trig_stats *t, qs_q_angle a)
{
    /* x = a 2 pi / 2^32 in [0, 2 pi), exact to 2^-64 relative */
    const long double x = ldexpl((long double)a * PI_L, -31);
    trig_check(t, a, sinl(x), cosl(x));
    /* exact quarter-turn rotation (documented) */
    {
        int32_t s0, c0, s1, c1;
        qs_q_sincos(a, &s0, &c0);
        qs_q_sincos(a + QS_Q_ANGLE_QUARTER, &s1, &c1);
        t->bad_rot += s1 != c0 || c1 != -s0;
    }
}

/* bounds asserted: documented in qs/fixed.h */
#define SINCOS_BOUND 1.0e-9L
#define PYTH_BOUND 2.0e-9L

static void trig_report(const struct trig_stats *t, const char *name)
{
    printf("test_fixed: sincos %-34s n=%10ld  max|sin err| %.3Le (%.3Lf LSB, a=0x%08x)  "
           "max|cos err| %.3Le (%.3Lf LSB, a=0x%08x)  max|s^2+c^2-1| %.3Le\n",
           name, t->n, t->max_s, t->max_s * Q30, (unsigned)t->at_s, t->max_c, t->max_c * Q30,
           (unsigned)t->at_c, t->max_pyth);
    QS_CHECK(t->n > 0);
    QS_CHECK(t->max_s <= SINCOS_BOUND);
    QS_CHECK(t->max_c <= SINCOS_BOUND);
    QS_CHECK(t->max_pyth <= PYTH_BOUND);
    QS_CHECK_INT(t->bad_range, 0);
    QS_CHECK_INT(t->bad_rot, 0);
}

static void test_sincos_default(void)
{
    struct trig_stats t;
    uint32_t k, q, j;
    int32_t s, c;

    /* exact values on the axes */
    qs_q_sincos(0, &s, &c);
    QS_CHECK_INT(s, 0);
    QS_CHECK_INT(c, 1 << 30);
    qs_q_sincos(QS_Q_ANGLE_QUARTER, &s, &c);
    QS_CHECK_INT(s, 1 << 30);
    QS_CHECK_INT(c, 0);
    qs_q_sincos(QS_Q_ANGLE_HALF, &s, &c);
    QS_CHECK_INT(s, 0);
    QS_CHECK_INT(c, -(1 << 30));
    qs_q_sincos(0u - QS_Q_ANGLE_QUARTER, &s, &c);
    QS_CHECK_INT(s, -(1 << 30));
    QS_CHECK_INT(c, 0);

    memset(&t, 0, sizeof t);
    /* the grid: 2^24 angles, stride 2^8, offset by an odd amount so the low bits vary */
    for (k = 0; k < (UINT32_C(1) << 24); k++)
        trig_check_ref(&t, (k << 8) + ((k * 37u) & 0xffu));
    trig_report(&t, "grid 2^24 (stride 2^8)");

    memset(&t, 0, sizeof t);
    /* 2^10 angles about every quadrant boundary, and 32 about every table knot i 2^23 and
       every midpoint (where the nearest knot changes), in all four quadrants */
    for (q = 0; q < 4; q++) {
        const uint32_t base = q << 30;
        for (j = 0; j < 1024; j++)
            trig_check_ref(&t, base + j - 512u);
        for (k = 0; k <= 128; k++) {
            for (j = 0; j < 32; j++) {
                trig_check_ref(&t, base + (k << 23) + j - 16u);
                trig_check_ref(&t, base + (k << 23) + (1u << 22) + j - 16u);
            }
        }
    }
    trig_report(&t, "quadrant boundaries, knots, midpoints");

    memset(&t, 0, sizeof t);
    for (k = 0; k < 1000000; k++)
        trig_check_ref(&t, lcg32());
    trig_report(&t, "10^6 pseudo-random (LCG)");
}

static void test_sincos_exhaustive(void)
{
    struct trig_stats t;
    uint32_t u;
    memset(&t, 0, sizeof t);
    for (u = 0; u < (UINT32_C(1) << 30); u++) {
        const long double x = ldexpl((long double)u * PI_L, -31);
        const long double rs = sinl(x), rc = cosl(x);
        trig_check(&t, u, rs, rc);
        trig_check(&t, u + QS_Q_ANGLE_QUARTER, rc, -rs);
        trig_check(&t, u + QS_Q_ANGLE_HALF, -rs, -rc);
        trig_check(&t, u + 3u * QS_Q_ANGLE_QUARTER, -rc, rs);
    }
    trig_report(&t, "exhaustive, all 2^32 angles");
}

/* ---- integer square root ---- */

/* r^2 <= x < (r + 1)^2, without overflow: (r+1)^2 > x always holds for r + 1 = 2^32. */
static int isqrt_ok(uint64_t x, uint32_t r)
{
    const uint64_t r1 = (uint64_t)r + 1u;
    return (uint64_t)r * r <= x && (r1 == (UINT64_C(1) << 32) || r1 * r1 > x);
}

static void test_isqrt(void)
{
    long bad = 0, bad_ref = 0;
    uint64_t x, k;
    long i;

    for (x = 0; x < (UINT64_C(1) << 24); x++)
        bad += !isqrt_ok(x, qs_q_isqrt64(x));
    QS_CHECK_INT(bad, 0);

    /* k^2 - 1, k^2, k^2 + 2k = (k+1)^2 - 1 for every k < 2^16, then k on a pseudo-random
       walk (steps 1..8192) up to 2^32 - 2^16, the last 2^16 up to 2^32 - 1, and 2^j +- 1. */
    {
        long n = 0;
        int j;
        for (k = 1; k <= UINT32_MAX; n++) {
            bad += qs_q_isqrt64(k * k) != k;
            bad += qs_q_isqrt64(k * k - 1u) != k - 1u;
            if (k < UINT32_MAX)
                bad += qs_q_isqrt64(k * k + 2u * k) != k;
            if (k < 65536u || k >= UINT32_MAX - 65536u)
                k++;
            else
                k += 1u + (lcg32() & 8191u);
        }
        for (j = 1; j < 32; j++) {
            const uint64_t kk[2] = {(UINT64_C(1) << j) - 1u, (UINT64_C(1) << j) + 1u};
            int m;
            for (m = 0; m < 2; m++)
                bad += qs_q_isqrt64(kk[m] * kk[m]) != kk[m] ||
                       qs_q_isqrt64(kk[m] * kk[m] - 1u) != kk[m] - 1u;
        }
        printf("test_fixed: isqrt64: all x < 2^24, %ld squares k^2 (and k^2 - 1, k^2 + 2k) up "
               "to k = 2^32 - 1, 10^6 random\n", n);
        QS_CHECK(n > 500000);
        QS_CHECK_INT(bad, 0);
    }
    QS_CHECK_INT(qs_q_isqrt64(0), 0);
    QS_CHECK_INT(qs_q_isqrt64(UINT64_MAX), UINT32_MAX);
    QS_CHECK_INT(qs_q_isqrt64(UINT64_C(0xfffffffe00000001)), UINT32_MAX); /* (2^32-1)^2 */
    QS_CHECK_INT(qs_q_isqrt64(UINT64_C(0xfffffffe00000000)), UINT32_MAX - 1u);
    QS_CHECK_INT(qs_q_isqrt64(UINT64_C(1) << 62), UINT32_C(1) << 31);
    QS_CHECK_INT(qs_q_isqrt64(UINT64_C(1) << 63), UINT32_C(3037000499)); /* floor(2^31.5) */

    /* random 64-bit values of every length against sqrtl (x exact in long double, sqrtl
       rounded to 64 bits, so it can be one too high just below a square: corrected with
       the identity), and the identity on the function itself */
    for (i = 0; i < 1000000; i++) {
        uint32_t ref;
        x = lcg64() >> (lcg32() & 63u);
        {
            long double r = floorl(sqrtl((long double)x));
            ref = r >= 4294967295.0L ? UINT32_MAX : (uint32_t)r;
        }
        while ((uint64_t)ref * ref > x)
            ref--;
        while (ref < UINT32_MAX && ((uint64_t)ref + 1u) * ((uint64_t)ref + 1u) <= x)
            ref++;
        {
            const uint32_t r = qs_q_isqrt64(x);
            bad += !isqrt_ok(x, r);
            bad_ref += r != ref;
        }
    }
    QS_CHECK_INT(bad, 0);
    QS_CHECK_INT(bad_ref, 0);
}

/* ---- Q square root ---- */

static void test_sqrt(void)
{
    static const unsigned fmts[] = {0, 1, 8, 15, 16, 20, 24, 29, 30, 31};
    long double max_err = 0;
    long bad = 0;
    size_t fi;
    long i;

    for (fi = 0; fi < sizeof fmts / sizeof fmts[0]; fi++) {
        const unsigned f = fmts[fi];
        for (i = 0; i < 100000; i++) {
            const int32_t x = i < 6 ? (int32_t[]){0, 1, 2, 3, INT32_MAX, 1 << 30}[i]
                                    : (int32_t)(lcg32() >> (1u + lcg32() % 31u));
            const uint64_t v = (uint64_t)x << f;
            qs_q_status st = {0};
            const int32_t y = qs_q_sqrt(x, f, &st);
            const uint64_t yy = (uint64_t)y * (uint64_t)y;
            /* correctly rounded: y^2 - y < v <= y^2 + y (y = 0 exactly when v = 0) */
            if (y < 0 || (y == 0 ? v != 0 : !(yy - (uint64_t)y < v && v <= yy + (uint64_t)y)))
                bad++;
            bad += st.saturated != 0;
            {
                const long double e = fabsl((long double)y - sqrtl((long double)v));
                if (e > max_err)
                    max_err = e;
            }
        }
    }
    printf("test_fixed: sqrt max error %.9Lf LSB (correctly rounded: bound 0.5)\n", max_err);
    QS_CHECK_INT(bad, 0);
    QS_CHECK(max_err <= 0.5L);

    /* exact values */
    {
        qs_q_status st = {0};
        QS_CHECK_INT(qs_q_sqrt(1 << 16, 16, &st), 1 << 16);        /* sqrt 1 = 1 */
        QS_CHECK_INT(qs_q_sqrt(4 << 16, 16, &st), 2 << 16);        /* sqrt 4 = 2 */
        QS_CHECK_INT(qs_q_sqrt(1 << 28, 30, &st), 1 << 29);        /* sqrt 1/4 = 1/2 */
        QS_CHECK_INT(qs_q_sqrt(2 << 29, 29, &st), 759250125);      /* sqrt 2 = 759250124.99 */
        QS_CHECK_INT(qs_q_sqrt(INT32_MAX, 31, &st), INT32_MAX);    /* sqrt(1 - 2^-31) */
        QS_CHECK_INT(qs_q_sqrt(INT32_MAX, 0, &st), 46341);        /* 46340.95 */
        QS_CHECK_INT(st.saturated, 0);
    }
    /* domain */
    {
        qs_q_status st = {0};
        QS_CHECK_INT(qs_q_sqrt(-1, 16, &st), 0);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_sqrt(INT32_MIN, 0, &st), 0);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_sqrt(4, 32, &st), 0);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
    }
}

/* ---- reciprocal ---- */

/* |y| = floor(2^k / |x| + 1/2) <=> (2|y| - 1)|x| <= 2^(k+1) < (2|y| + 1)|x| (k <= 62, all
   products < 2^64); saturated exactly when 2^(k+1) >= (2^32 - 1)|x|. */
static int recip_ok(int32_t x, unsigned k, int32_t y, uint32_t flags)
{
    const uint64_t ax = x < 0 ? 0u - (uint64_t)(int64_t)x : (uint64_t)x;
    const uint64_t ay = y < 0 ? 0u - (uint64_t)(int64_t)y : (uint64_t)y;
    const uint64_t n2 = UINT64_C(1) << (k + 1u);
    if (y != 0 && (y < 0) != (x < 0))
        return 0;
    if (n2 >= UINT64_C(0xffffffff) * ax) /* 2^k / |x| >= 2^31 - 1/2 */
        return ay == INT32_MAX && flags == (QS_Q_ST_ANY | QS_Q_ST_RANGE);
    if (flags != 0)
        return 0;
    if (ay == 0)
        return n2 < ax; /* 2^k / |x| < 1/2 */
    return (2u * ay - 1u) * ax <= n2 && n2 < (2u * ay + 1u) * ax;
}

static void test_recip(void)
{
    long bad = 0, bad_sym = 0;
    long double max_err = 0;
    long i;
    int32_t x;

    /* every x in [1, 2^20] for a Q16 -> Q16 reciprocal (k = 32), both signs */
    for (x = 1; x <= (1 << 20); x++) {
        qs_q_status s1 = {0}, s2 = {0};
        const int32_t y = qs_q_recip(x, 16, 16, &s1), yn = qs_q_recip(-x, 16, 16, &s2);
        bad += !recip_ok(x, 32, y, s1.saturated);
        bad_sym += yn != -y;
    }
    /* random x of every size, random formats with k <= 62 */
    for (i = 0; i < 1000000; i++) {
        const unsigned in = lcg32() % 63u, out = lcg32() % (63u - in);
        qs_q_status st = {0};
        int32_t y;
        x = lcg_i32_any();
        if (x == 0)
            continue;
        y = qs_q_recip(x, in, out, &st);
        bad += !recip_ok(x, in + out, y, st.saturated);
        if (st.saturated == 0) {
            const long double e = fabsl((long double)y - ldexpl(1.0L, (int)(in + out)) / x);
            if (e > max_err)
                max_err = e;
        }
    }
    printf("test_fixed: recip max error %.9Lf LSB (correctly rounded: bound 0.5)\n", max_err);
    QS_CHECK_INT(bad, 0);
    QS_CHECK_INT(bad_sym, 0);
    QS_CHECK(max_err <= 0.5L);

    {
        qs_q_status st = {0};
        QS_CHECK_INT(qs_q_recip(1 << 16, 16, 16, &st), 1 << 16);   /* 1/1 */
        QS_CHECK_INT(qs_q_recip(2 << 16, 16, 16, &st), 1 << 15);   /* 1/2 */
        QS_CHECK_INT(qs_q_recip(-(4 << 16), 16, 30, &st), -(1 << 28));
        QS_CHECK_INT(qs_q_recip(3 << 16, 16, 30, &st), 357913941); /* 2^30/3 = ...41.33 */
        QS_CHECK_INT(qs_q_recip(INT32_MIN, 31, 30, &st), -(1 << 30)); /* 1/-1 */
        QS_CHECK_INT(qs_q_recip(4, 0, 1, &st), 1);                 /* 2/4 = 1/2: half, up */
        QS_CHECK_INT(qs_q_recip(-4, 0, 1, &st), -1);
        QS_CHECK_INT(qs_q_recip(5, 0, 1, &st), 0);                 /* 0.4 */
        QS_CHECK_INT(st.saturated, 0);
        QS_CHECK_INT(qs_q_recip(1, 16, 16, &st), INT32_MAX);       /* 2^32 */
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_RANGE);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_recip(INT32_MIN, 31, 31, &st), -INT32_MAX); /* -1 in Q31 */
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_RANGE);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_recip(0, 16, 16, &st), INT32_MAX);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_recip(5, 40, 23, &st), 0);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
    }
}

/* ---- double conversions ---- */

static void test_conv(void)
{
    qs_q_status st = {0};
    long i, bad = 0;

    /* halves to even, both signs */
    QS_CHECK_INT(qs_q_from_double(0.5, 0, &st), 0);
    QS_CHECK_INT(qs_q_from_double(1.5, 0, &st), 2);
    QS_CHECK_INT(qs_q_from_double(2.5, 0, &st), 2);
    QS_CHECK_INT(qs_q_from_double(-0.5, 0, &st), 0);
    QS_CHECK_INT(qs_q_from_double(-1.5, 0, &st), -2);
    QS_CHECK_INT(qs_q_from_double(-2.5, 0, &st), -2);
    QS_CHECK_INT(qs_q_from_double(0.49999999999999994, 0, &st), 0);
    QS_CHECK_INT(qs_q_from_double(1.0, 30, &st), 1 << 30);
    QS_CHECK_INT(qs_q_from_double(-1.0, 30, &st), -(1 << 30));
    QS_CHECK_INT(qs_q_from_double(0.1, 16, &st), 6554); /* 6553.6 */
    QS_CHECK_INT(qs_q_from_double(2147483647.4999998, 0, &st), INT32_MAX);
    QS_CHECK_INT(qs_q_from_double(-2147483647.4999998, 0, &st), -INT32_MAX);
    QS_CHECK_INT(qs_q_from_double(0x1p-62, 62, &st), 1);
    QS_CHECK_INT(st.saturated, 0);
    {
        static const double hi[] = {2147483647.5, 2147483648.0, 1e300, (double)INFINITY};
        size_t k;
        for (k = 0; k < 4; k++) {
            qs_q_status s1 = {0}, s2 = {0};
            QS_CHECK_INT(qs_q_from_double(hi[k], 0, &s1), INT32_MAX);
            QS_CHECK_INT(s1.saturated, QS_Q_ST_ANY | QS_Q_ST_RANGE);
            QS_CHECK_INT(qs_q_from_double(-hi[k], 0, &s2), -INT32_MAX);
            QS_CHECK_INT(s2.saturated, QS_Q_ST_ANY | QS_Q_ST_RANGE);
        }
        QS_CHECK_INT(qs_q_from_double(2.0, 30, &st), INT32_MAX); /* 2^31 in Q30 */
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_RANGE);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_from_double((double)NAN, 16, &st), 0);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
        st.saturated = 0;
        QS_CHECK_INT(qs_q_from_double(1.0, 63, &st), 0);
        QS_CHECK_INT(st.saturated, QS_Q_ST_ANY | QS_Q_ST_DOMAIN);
    }
    /* random doubles against rintl (round to nearest even), and to_double exact */
    for (i = 0; i < 300000; i++) {
        const unsigned f = lcg32() % 63u;
        const double x = ldexp((double)(int64_t)lcg64(), -(int)(lcg32() % 100u) - 10);
        const long double r = rintl(ldexpl((long double)x, (int)f));
        qs_q_status s1 = {0};
        const int32_t q = qs_q_from_double(x, f, &s1);
        const int sat = r > (long double)INT32_MAX || r < -(long double)INT32_MAX;
        bad += sat ? (q != (r > 0 ? INT32_MAX : -INT32_MAX) ||
                      s1.saturated != (QS_Q_ST_ANY | QS_Q_ST_RANGE))
                   : ((long double)q != r || s1.saturated != 0);
        /* to_double is exact and round-trips */
        {
            const int32_t qq = lcg_i32_any();
            const double d = qs_q_to_double(qq, f);
            qs_q_status s2 = {0};
            bad += ldexpl((long double)d, (int)f) != (long double)qq;
            if (qq != INT32_MIN)
                bad += qs_q_from_double(d, f, &s2) != qq || s2.saturated != 0;
        }
    }
    QS_CHECK_INT(bad, 0);
    QS_CHECK(qs_q_to_double(1 << 30, 30) == 1.0);
    QS_CHECK(qs_q_to_double(INT32_MIN, 31) == -1.0);
    QS_CHECK(qs_q_to_double(1, 62) == 0x1p-62);
}

int main(void)
{
    const char *ex = getenv("QS_TEST_EXHAUSTIVE");
    const int exhaustive = ex != NULL && strcmp(ex, "1") == 0;
    clock_t t0 = clock();

    test_saturation();
    test_sticky();
    test_mul();
    test_widening();
    test_conv();
    printf("test_fixed: sat/add/sub/mul/conversions %.2f s\n", seconds_since(t0));
    t0 = clock();
    test_angle();
    printf("test_fixed: angles %.2f s\n", seconds_since(t0));
    t0 = clock();
    if (exhaustive) {
        printf("test_fixed: sincos: QS_TEST_EXHAUSTIVE=1: all 2^32 angles\n");
        test_sincos_exhaustive();
    } else {
        printf("test_fixed: sincos: default sweep (QS_TEST_EXHAUSTIVE=1 for all 2^32 angles)\n");
        test_sincos_default();
    }
    printf("test_fixed: sincos %.2f s\n", seconds_since(t0));
    t0 = clock();
    test_isqrt();
    test_sqrt();
    test_recip();
    printf("test_fixed: isqrt/sqrt/recip %.2f s\n", seconds_since(t0));
    return qs_test_finish("test_fixed");
}

#endif
