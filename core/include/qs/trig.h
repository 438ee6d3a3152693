/*
 * sin and cos of the scalar layer (included by qs/scalar.h after qs_scalar is defined; do not
 * include directly). Own code, no libm: Cody-Waite range reduction plus minimax polynomials,
 * using only IEEE 754 +, -, * in qs_scalar, so any conforming FPU gives the same bits.
 *
 * Contract, for qs_scalar double and for float:
 *   |x| <= 1e4           error <= 2 ulp of the result (measured max 0.78 ulp double,
 *                        0.86 ulp float over all floats; tests/core/test_trig.c). The
 *                        reduction is exact up to |x| <= 2^13*pi/2 (~12868).
 *   1e4 < |x| < LIMIT    finite, |result| <= 1; the reduction error grows like ulp(x)/2
 *                        (the input's own rounding): abs error <= ~|x|*2^-53 (double, 1e-10
 *                        at 1e6), <= ~|x|*2^-24 (float, 0.06 at 1e6). LIMIT is 2^50 (double)
 *                        and 2^21 (float, ~2.1e6), where ulp(x) reaches 1/4 rad.
 *   |x| >= LIMIT, inf, NaN   NaN (the same bits on every platform).
 *   Bitwise: qs_sin(-x) == -qs_sin(x), qs_cos(-x) == qs_cos(x), qs_sin(-0) == -0, and
 *   qs_sincos gives exactly qs_sin and qs_cos.
 * Assumes round-to-nearest (the default; the rounding trick and the error-free sums need
 * it) and no contraction to FMA (-ffp-contract=off) and no -ffast-math.
 *
 * Constants: reduction pieces of pi/2 computed with mpmath (400-bit pi) by cutting its binary
 * expansion into consecutive bit fields; the last piece is the rest rounded to nearest.
 * Polynomials: double, fdlibm k_sin.c S1..S6 and k_cos.c C1..C6 (the same doubles, in hex;
 * |error| < 2^-58 on [-pi/4, pi/4]); float, Cephes sinf.c/cosf.c coefficients (S. Moshier).
 */
#ifndef QS_TRIG_H
#define QS_TRIG_H

#include <stdint.h>

#if QS_SCALAR_FLOAT
typedef uint32_t qs_trig_bits_;
#define QS_TRIG_SIGN_SHIFT_ 31
#define QS_TRIG_PIO4_BITS_ 0x3f490fdbu  /* pi/4 rounded to nearest (just above pi/4) */
#define QS_TRIG_TINY_BITS_ 0x39000000u  /* 2^-13: below, sin x = x and cos x = 1 (< 0.5 ulp) */
#define QS_TRIG_LIMIT_BITS_ 0x4a000000u /* 2^21 */
#else
typedef uint64_t qs_trig_bits_;
#define QS_TRIG_SIGN_SHIFT_ 63
#define QS_TRIG_PIO4_BITS_ 0x3fe921fb54442d18u /* pi/4 rounded to nearest (just below) */
#define QS_TRIG_TINY_BITS_ 0x3e40000000000000u /* 2^-27 */
#define QS_TRIG_LIMIT_BITS_ 0x4310000000000000u /* 2^50 */
#endif

/* Type punning through a union is defined behaviour in C11 (6.5.2.3 note 95). */
static inline qs_trig_bits_ qs_trig_bits_of_(qs_scalar x)
{
    union { qs_scalar f; qs_trig_bits_ u; } b;
    b.f = x;
    return b.u;
}

/*
 * sin(r + rt) and cos(r + rt) for |r| <= pi/4 (a little more is fine) and |rt| <~ ulp(r),
 * rt being the tail of the reduced argument (has_tail 0: rt is ignored; a constant after
 * inlining). sin(r+rt) ~ sin r + rt*cos r, cos(r+rt) ~ cos r - rt*r; the neglected terms
 * are below 2^-60 relative. cos r = ch + cl + ...: ch = 1 - z/2 rounded, cl its exact
 * rounding error (Fast2Sum, 1 >= z/2), so the big term costs no accuracy.
 * Estrin-style: powers z, w = z^2, v = r^3, u = r^5 are formed in parallel and the terms
 * summed pairwise, so the longest chain is ~8 flops instead of ~14 for Horner; sin and cos
 * share z, w and the tail products. Small terms are summed first, r (or ch) last.
 */
static inline void qs_trig_kernel_(qs_scalar r, qs_scalar rt, int has_tail, qs_scalar *s,
                                   qs_scalar *c)
{
#if QS_SCALAR_FLOAT
    const float S1 = -0x1.555546p-3f, S2 = 0x1.11073cp-7f, S3 = -0x1.9943f2p-13f;
    const float C1 = 0x1.55554ap-5f, C2 = -0x1.6c0c34p-10f, C3 = 0x1.99eb9cp-16f;
    const float z = r * r, w = z * z, v = z * r, hz = 0.5f * z;
    const float ch = 1.0f - hz, cl = (1.0f - ch) - hz;
    float as = v * S1, ac = cl;
    if (has_tail) {
        as += rt * ch;
        ac -= r * rt;
    }
    /* sin r = r + r^3 (S1 + S2 z + S3 z^2), cos r = 1 - z/2 + z^2 (C1 + C2 z + C3 z^2) */
    *s = r + (as + (v * z) * (S2 + z * S3));
    *c = ch + (ac + w * ((C1 + z * C2) + w * C3));
#else
    const double S1 = -0x1.5555555555549p-3, S2 = 0x1.111111110f8a6p-7,
                 S3 = -0x1.a01a019c161d5p-13, S4 = 0x1.71de357b1fe7dp-19,
                 S5 = -0x1.ae5e68a2b9cebp-26, S6 = 0x1.5d93a5acfd57cp-33;
    const double C1 = 0x1.555555555554cp-5, C2 = -0x1.6c16c16c15177p-10,
                 C3 = 0x1.a01a019cb1590p-16, C4 = -0x1.27e4f809c52adp-22,
                 C5 = 0x1.1ee9ebdb4b1c4p-29, C6 = -0x1.8fae9be8838d4p-37;
    const double z = r * r, w = z * z, v = z * r, u = v * z, hz = 0.5 * z;
    const double ch = 1.0 - hz, cl = (1.0 - ch) - hz;
    double as = v * S1, ac = w * (C1 + z * C2);
    if (has_tail) {
        as += rt * ch;
        ac -= r * rt;
    }
    /* sin r = r + r^3 (S1 + S2 z + ... + S6 z^5), cos r = 1 - z/2 + z^2 (C1 + ... + C6 z^5) */
    *s = r + ((as + u * (S2 + z * S3)) + (u * w) * ((S4 + z * S5) + w * S6));
    *c = ch + ((cl + ac) + (w * w) * ((C3 + z * C4) + w * (C5 + z * C6)));
#endif
}

static inline void qs_sincos(qs_scalar x, qs_scalar *sin_out, qs_scalar *cos_out)
{
    const qs_trig_bits_ ab = qs_trig_bits_of_(x) & ~((qs_trig_bits_)1 << QS_TRIG_SIGN_SHIFT_);
    qs_scalar s, c, r, rt;
    unsigned q;

    /* |x| as bits: ordered like the values, and NaN/inf compare above everything. */
    if (ab <= QS_TRIG_PIO4_BITS_) {
        if (ab < QS_TRIG_TINY_BITS_) {
            /* Also keeps sin(-0) = -0 (the polynomial would give +0) and avoids subnormals. */
            *sin_out = x;
            *cos_out = QS_K(1);
            return;
        }
        qs_trig_kernel_(x, QS_K(0), 0, sin_out, cos_out);
        return;
    }
    if (ab >= QS_TRIG_LIMIT_BITS_) {
        *sin_out = (qs_scalar)NAN;
        *cos_out = (qs_scalar)NAN;
        return;
    }

    /*
     * x = k*pi/2 + r. k = round(x*2/pi) by the magic-number trick: adding 1.5*2^(p-1) to a
     * value of magnitude < 2^(p-2) rounds it to an integer in round-to-nearest mode
     * (ties-to-even, so k(-x) = -k(x)), k sits in the low mantissa bits of t (k mod 4 is
     * read from them: no float->int conversion) and t - magic is exact. k may be off by one
     * near odd multiples of pi/4, which only makes |r| slightly above pi/4.
     * For |x| <= 2^13*pi/2 (covers 1e4: |k| <= 6367 < 2^13) every product k*Pi below is
     * exact (Pi has at most p-13 bits) and the subtractions are exact or error-free, so r+rt
     * is x - k*pi/2 to ~2^-119 (double) / ~2^-63 (float) absolute, plus the rounding of the
     * small rt itself. The closest doubles to a multiple of pi/2 in that range are 2^-60.5
     * away from it (floats 2^-27.8; k = 29 and 161, found by search), so even there r keeps
     * full relative accuracy.
     */
#if QS_SCALAR_FLOAT
    {
        /* pi/2 = P1 + ... + P6: P1..P5 are the bit fields 2^0..2^-10, 2^-11..2^-21,
         * 2^-22..2^-31, 2^-32..2^-41, 2^-42..2^-51 (8, 9, 9, 8, 8 significant bits: pi/2
         * has zero runs there); P6 = rest rounded to 24 bits; |pi/2 - sum| < 2^-78. */
        const float P1 = 0x1.92p+0f, P2 = 0x1.fbp-12f, P3 = 0x1.51p-22f, P4 = 0x1.0ap-34f,
                    P5 = 0x1.46p-42f, P6 = 0x1.1a6264p-54f;
        const float t = x * 0x1.45f306p-1f + 0x1.8p23f; /* 2/pi */
        const float k = t - 0x1.8p23f;
        float r2, r3, r4, a3, a4, a5, e3, e4, e5;
        q = (unsigned)(qs_trig_bits_of_(t) & 3u);
        /* x - k*P1: exact (Sterbenz: k*P1 is within a factor 2 of x). - k*P2: exact, both
         * terms are multiples of 2^-24 and the result is < 1. */
        r2 = (x - k * P1) - k * P2;
        /* The next three steps round only when the result is not small; Fast2Sum gets
         * the exact error either way (result <= 24 bits when |r_prev| < |a|). */
        a3 = k * P3;
        r3 = r2 - a3;
        e3 = (r2 - r3) - a3;
        a4 = k * P4;
        r4 = r3 - a4;
        e4 = (r3 - r4) - a4;
        a5 = k * P5;
        r = r4 - a5;
        e5 = (r4 - r) - a5;
        rt = ((e3 + e4) + e5) - k * P6;
    }
#else
    {
        /* pi/2 = P1 + P2 + P3: P1 = bits 2^0..2^-39 (40 bits), P2 = bits 2^-40..2^-78 (38
         * significant bits), P3 = rest rounded to 53 bits; |pi/2 - sum| < 2^-134. */
        const double P1 = 0x1.921fb54442p+0, P2 = 0x1.a308d31318p-41,
                     P3 = 0x1.8a2e03707344ap-81;
        const double t = x * 0x1.45f306dc9c883p-1 + 0x1.8p52; /* 2/pi */
        const double k = t - 0x1.8p52;
        const double r1 = x - k * P1; /* exact: k*P1 exact, Sterbenz */
        const double a2 = k * P2;     /* exact */
        q = (unsigned)(qs_trig_bits_of_(t) & 3u);
        /* Fast2Sum: exact error even when |r1| < |a2|, as then the difference (a multiple
         * of 2^-78 below 2^-26) has <= 52 bits and is exact. */
        r = r1 - a2;
        rt = ((r1 - r) - a2) - k * P3;
    }
#endif
    qs_trig_kernel_(r, rt, 1, &s, &c);

    /* Rotate by q = k mod 4 quarter turns, without branches: with (a, b) = (cos, sin)(q*pi/2)
     * in {0, +-1}, sin x = s*a + c*b and cos x = c*a - s*b, exactly (one product is +-s or
     * +-c, the other +-0). Faster here than swapping bit patterns through integer registers. */
    {
        static const qs_scalar rot[4] = {1, 0, -1, 0};
        const qs_scalar a = rot[q], b = rot[(q + 3u) & 3u];
        *sin_out = s * a + c * b;
        *cos_out = c * a - s * b;
    }
}

static inline qs_scalar qs_sin(qs_scalar x)
{
    qs_scalar s, c;
    qs_sincos(x, &s, &c);
    return s;
}

static inline qs_scalar qs_cos(qs_scalar x)
{
    qs_scalar s, c;
    qs_sincos(x, &s, &c);
    return c;
}

#endif /* QS_TRIG_H */
