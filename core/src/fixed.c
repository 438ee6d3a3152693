/*
 * Fixed-point primitives (qs/fixed.h). The step-time functions use only integer +, -, *,
 * shifts and compares: no division or remainder on variables (Cortex-M0 has no divider),
 * no libm, no floating point. Only qs_q_from_double and qs_q_to_double touch doubles.
 *
 * Portability: >> of a negative signed value is implementation-defined in C11 and << of
 * one is undefined, so signed values are only ever shifted through qs_q_asr64_ (floor
 * division by 2^s, written with well-defined operations; GCC compiles it to a plain
 * arithmetic shift) or after a cast to an unsigned type. int64_t is two's complement
 * (C11 7.20.1.1), so masks and casts of negative values to uint64_t are exact.
 */
#include "qs/fixed.h"

#include <math.h>

/* floor(x / 2^s), 0 <= s <= 63. For x < 0, ~x = -x - 1 >= 0 and ~(~x >> s) is the floor. */
static inline int64_t qs_q_asr64_(int64_t x, unsigned s)
{
    return x < 0 ? ~(~x >> s) : x >> s;
}


int32_t qs_q_mul(int32_t a, int32_t b, unsigned shift, qs_q_status *st)
{
    const int64_t p = (int64_t)a * b; /* |p| <= 2^62 */
    if (shift - 1u > 61u) {           /* shift 0 or > 62, off the hot path */
        if (shift == 0u)
            return qs_q_clamp_(p, QS_Q_ST_MUL, st);
        qs_q_flag_(st, QS_Q_ST_DOMAIN);
        return 0;
    }
    /* floor((p + 2^(s-1)) / 2^s) = floor((floor(p / 2^(s-1)) + 1) / 2): one variable
       64-bit shift instead of two (no 64-bit 2^(s-1) to build). */
    return qs_q_clamp_(qs_q_asr64_(qs_q_asr64_(p, shift - 1u) + 1, 1), QS_Q_ST_MUL, st);
}

int32_t qs_q_mul_rne(int32_t a, int32_t b, unsigned shift, qs_q_status *st)
{
    if (shift > 62u) {
        qs_q_flag_(st, QS_Q_ST_DOMAIN);
        return 0;
    }
    const int64_t p = (int64_t)a * b;
    const uint64_t one = UINT64_C(1) << shift, half = one >> 1;
    /* p = q 2^shift + rem, 0 <= rem < 2^shift (floor division). */
    int64_t q = qs_q_asr64_(p, shift);
    const uint64_t rem = (uint64_t)p & (one - 1u);
    if (rem > half || (rem == half && half != 0u && (q & 1) != 0))
        q++;
    return qs_q_clamp_(q, QS_Q_ST_MUL, st);
}

/* ---- angles -------------------------------------------------------------------------- */

/* 2^63/pi rounded to nearest (error 0.496 units), split in 32-bit halves: 0x28be60db9391054a. */
#define QS_Q_INVPI63_HI_ INT64_C(0x28be60db)
#define QS_Q_INVPI63_LO_ INT64_C(0x9391054a)
/* pi * 2^61 rounded to nearest (error 0.384 units): 0x6487ed5110b4611a. */
#define QS_Q_PI61_HI_ INT64_C(0x6487ed51)
#define QS_Q_PI61_LO_ INT64_C(0x10b4611a)

/*
 * floor(v * (HI 2^32 + LO) / 2^31) for |v| <= 2^31 and HI, LO < 2^32: the 94-bit product
 * from two 32x32 -> 64 products, keeping the bits a final rounding shift of >= 1 needs
 * (floor(floor(P / 2^31) / 2^k) = floor(P / 2^(31+k))). The caller keeps it below 2^63.
 */
static inline int64_t qs_q_mul94_shr31_(int64_t v, int64_t hi_c, int64_t lo_c)
{
    const int64_t hi = v * hi_c, lo = v * lo_c; /* |lo| < 2^63: |v| <= 2^31, lo_c < 2^32 */
    return 2 * (hi + qs_q_asr64_(lo, 32)) + (int64_t)(((uint64_t)lo >> 31) & 1u);
}

qs_q_angle qs_q_angle_from_rad(int32_t rad, unsigned frac_bits)
{
    if (frac_bits > 31u)
        return 0;
    /* angle = rad 2^-f 2^32 / (2 pi) = rad (2^63/pi) / 2^(32+f); t = floor(that * 2^(f+1)),
       |t| < 2^62, so t + 2^f is safe. The result is reduced mod 2^32 by the casts. */
    const int64_t t = qs_q_mul94_shr31_(rad, QS_Q_INVPI63_HI_, QS_Q_INVPI63_LO_);
    return (qs_q_angle)(uint64_t)qs_q_asr64_(t + (INT64_C(1) << frac_bits), frac_bits + 1u);
}

int32_t qs_q_angle_to_rad(qs_q_angle a, unsigned frac_bits)
{
    if (frac_bits > 31u)
        return 0;
    /* s in (-2^31, 2^31]: half a turn is +pi. rad 2^f = s pi 2^(f-31) = s (pi 2^61) /
       2^(92-f); t = floor(s pi 2^61 / 2^31), |t| <= pi 2^61 < 2^62.66, and t + 2^60 stays
       below 2^63. */
    const int64_t s = a > UINT32_C(0x80000000) ? (int64_t)a - (INT64_C(1) << 32) : (int64_t)a;
    const int64_t t = qs_q_mul94_shr31_(s, QS_Q_PI61_HI_, QS_Q_PI61_LO_);
    const int64_t r = qs_q_asr64_(t + (INT64_C(1) << (60u - frac_bits)), 61u - frac_bits);
    /* Only frac_bits 30 and 31 can exceed the range (pi 2^29 < 2^31). */
    return r > INT32_MAX ? INT32_MAX : r < -(int64_t)INT32_MAX ? -INT32_MAX : (int32_t)r;
}

/* ---- sin, cos -------------------------------------------------------------------------- */

/* sin(i pi/256), i = 0..128, in unsigned Q1.31 (1.0 = 2^31), rounded to nearest (mpmath,
   300 bits; no entry lies within 0.0049 units of a tie). cos(i pi/256) = entry 128 - i. */
static const uint32_t qs_q_sin_tab_[129] = {
    0x00000000u, 0x01921d20u, 0x03242abfu, 0x04b6195du, 0x0647d97cu, 0x07d95b9eu,
    0x096a9049u, 0x0afb6805u, 0x0c8bd35eu, 0x0e1bc2e4u, 0x0fab272bu, 0x1139f0cfu,
    0x12c8106fu, 0x145576b1u, 0x15e21445u, 0x176dd9deu, 0x18f8b83cu, 0x1a82a026u,
    0x1c0b826au, 0x1d934fe5u, 0x1f19f97bu, 0x209f701cu, 0x2223a4c5u, 0x23a6887fu,
    0x25280c5eu, 0x26a82186u, 0x2826b928u, 0x29a3c485u, 0x2b1f34ebu, 0x2c98fbbau,
    0x2e110a62u, 0x2f875262u, 0x30fbc54du, 0x326e54c7u, 0x33def287u, 0x354d9057u,
    0x36ba2014u, 0x382493b0u, 0x398cdd32u, 0x3af2eeb7u, 0x3c56ba70u, 0x3db832a6u,
    0x3f1749b8u, 0x4073f21du, 0x41ce1e65u, 0x4325c135u, 0x447acd50u, 0x45cd358fu,
    0x471cece7u, 0x4869e665u, 0x49b41533u, 0x4afb6c98u, 0x4c3fdff4u, 0x4d8162c4u,
    0x4ebfe8a5u, 0x4ffb654du, 0x5133cc94u, 0x5269126eu, 0x539b2af0u, 0x54ca0a4bu,
    0x55f5a4d2u, 0x571deefau, 0x5842dd54u, 0x59646498u, 0x5a82799au, 0x5b9d1154u,
    0x5cb420e0u, 0x5dc79d7cu, 0x5ed77c8au, 0x5fe3b38du, 0x60ec3830u, 0x61f1003fu,
    0x62f201acu, 0x63ef3290u, 0x64e88926u, 0x65ddfbd3u, 0x66cf8120u, 0x67bd0fbdu,
    0x68a69e81u, 0x698c246cu, 0x6a6d98a4u, 0x6b4af279u, 0x6c242960u, 0x6cf934fcu,
    0x6dca0d14u, 0x6e96a99du, 0x6f5f02b2u, 0x7023109au, 0x70e2cbc6u, 0x719e2cd2u,
    0x72552c85u, 0x7307c3d0u, 0x73b5ebd1u, 0x745f9dd1u, 0x7504d345u, 0x75a585cfu,
    0x7641af3du, 0x76d94989u, 0x776c4edbu, 0x77fab989u, 0x78848414u, 0x7909a92du,
    0x798a23b1u, 0x7a05eeadu, 0x7a7d055bu, 0x7aef6323u, 0x7b5d039eu, 0x7bc5e290u,
    0x7c29fbeeu, 0x7c894bdeu, 0x7ce3ceb2u, 0x7d3980ecu, 0x7d8a5f40u, 0x7dd6668fu,
    0x7e1d93eau, 0x7e5fe493u, 0x7e9d55fcu, 0x7ed5e5c6u, 0x7f0991c4u, 0x7f3857f6u,
    0x7f62368fu, 0x7f872bf3u, 0x7fa736b4u, 0x7fc25596u, 0x7fd8878eu, 0x7fe9cbc0u,
    0x7ff62182u, 0x7ffd885au, 0x80000000u,
};

/* 2 pi 2^26 rounded (angle units of 2^-32 turn, times 2^20, to radians in Q38). */
#define QS_Q_TWOPI26_ INT64_C(421657428)
/* 2^32 / 6 rounded. */
#define QS_Q_SIXTH32_ UINT64_C(715827883)

/* u s exactly, u unsigned and s signed: the unsigned product less u 2^32 when s < 0. */
static inline int64_t mul_us(uint32_t u, int32_t s)
{
    return (int64_t)(qs_q_umull(u, (uint32_t)s) - (s < 0 ? (uint64_t)u << 32 : 0u));
}

void qs_q_sincos(qs_q_angle a, int32_t *s_q30, int32_t *c_q30)
{
    /*
     * a = quadrant q (top 2 bits) + u, u in [0, 2^30) = [0, pi/2). u = i 2^23 + d with the
     * nearest knot i (0..128) of the table, d in [-2^22, 2^22) (|d| <= pi/512 rad). Then
     *   sin(x_i + d) = S_i + C_i sin d - S_i (1 - cos d)
     *   cos(x_i + d) = C_i - S_i sin d - C_i (1 - cos d)
     * with sin d = d - d^3/6 (next term < 7.5e-14) and 1 - cos d = d^2/2 - d^4/24 (next
     * < 6e-17). Scales: d in rad Q38 (|r| < 1.69e9), d^2 in Q45, 1 - cos d in Q46; the
     * sums in Q62 and one rounding to Q30 at the end.
     */
    const unsigned q = (unsigned)(a >> 30);
    const uint32_t u = a & UINT32_C(0x3fffffff);
    const uint32_t i = (u + (UINT32_C(1) << 22)) >> 23;
    const int32_t d = (int32_t)u - (int32_t)(i << 23);
    /* Every product 32 x 32 -> 64 (qs_q_smull / qs_q_umull: one instruction on the M3, 16-bit
       parts on the M0); r2 < 1.3e9 and r2_6 < 2^31 fit int32; cv, sv (Q31, up to 2^31) by
       a signed value: mul_us. */
    const int32_t r = (int32_t)qs_q_asr64_(qs_q_smull(d, (int32_t)QS_Q_TWOPI26_) + (INT64_C(1) << 19), 20);
    const uint32_t r2 = (uint32_t)((uint64_t)(qs_q_smull(r, r) + (INT64_C(1) << 30)) >> 31);
    const uint32_t r2_6 = (uint32_t)(qs_q_umull(r2, (uint32_t)QS_Q_SIXTH32_) >> 32);   /* Q45 */
    const int32_t sin_d = r - (int32_t)qs_q_asr64_(qs_q_smull(r, (int32_t)r2_6), 45);  /* Q38 */
    const uint32_t vers_d = r2 - (uint32_t)(qs_q_umull(r2, r2_6) >> 46);               /* Q46 */
    const uint32_t sv = qs_q_sin_tab_[i], cv = qs_q_sin_tab_[128u - i];
    const int64_t s62 = (int64_t)((uint64_t)sv << 31) +
                        qs_q_asr64_(mul_us(cv, sin_d), 7) -
                        (int64_t)(qs_q_umull(sv, vers_d) >> 15);
    const int64_t c62 = (int64_t)((uint64_t)cv << 31) -
                        qs_q_asr64_(mul_us(sv, sin_d), 7) -
                        (int64_t)(qs_q_umull(cv, vers_d) >> 15);
    const int32_t s = (int32_t)qs_q_asr64_(s62 + (INT64_C(1) << 31), 32);
    const int32_t c = (int32_t)qs_q_asr64_(c62 + (INT64_C(1) << 31), 32);

    /* Quarter turns: (sin, cos)(q pi/2 + u) = (s, c), (c, -s), (-s, -c), (-c, s). */
    switch (q) {
    case 0:
        *s_q30 = s;
        *c_q30 = c;
        break;
    case 1:
        *s_q30 = c;
        *c_q30 = -s;
        break;
    case 2:
        *s_q30 = -s;
        *c_q30 = -c;
        break;
    default:
        *s_q30 = -c;
        *c_q30 = s;
        break;
    }
}

/* ---- square roots, reciprocal ------------------------------------------------------------ */

uint32_t qs_q_isqrt64(uint64_t x)
{
    /*
     * Digit by digit (one bit of the root per two bits of x, most significant first),
     * always 32 steps: constant time. After each step root = isqrt(the bits of x read so
     * far) and rem = those bits - root^2 <= 2 root. A step appends two bits to rem and
     * doubles root, then sets root's new low bit if rem covers (root + 1)^2 - root^2 =
     * 2 root + 1 (test). The high word's 16 steps fit in 32 bits (root < 2^16, rem <
     * 2^18). In the low word's, rem reaches 2^35 and test 2^33: two words (rh, rl) by
     * hand, which the M0 keeps in registers (as a uint64_t GCC spilled it to the stack:
     * 2.7 times the instructions).
     */
    uint32_t root = 0, rl = 0, rh = 0, w = (uint32_t)(x >> 32);
    for (unsigned k = 0; k < 16u; k++) {
        rl = (rl << 2) | (w >> 30);
        w <<= 2;
        root <<= 1;
        const uint32_t test = (root << 1) | 1u;
        if (rl >= test) {
            rl -= test;
            root |= 1u;
        }
    }
    w = (uint32_t)x;
    for (unsigned k = 0; k < 16u; k++) {
        rh = (rh << 2) | (rl >> 30);
        rl = (rl << 2) | (w >> 30);
        w <<= 2;
        root <<= 1; /* < 2^32: root < 2^31 before */
        const uint32_t th = root >> 31, tl = (root << 1) | 1u;
        if (rh > th || (rh == th && rl >= tl)) {
            rh = rh - th - (rl < tl ? 1u : 0u);
            rl -= tl;
            root |= 1u;
        }
    }
    return root;
}

int32_t qs_q_sqrt(int32_t x, unsigned frac_bits, qs_q_status *st)
{
    if (x < 0 || frac_bits > 31u) {
        qs_q_flag_(st, QS_Q_ST_DOMAIN);
        return 0;
    }
    /* sqrt(x 2^-f) 2^f = sqrt(x 2^f); v < 2^62, so r < 2^31. Nearest: round up exactly when
       sqrt(v) >= r + 1/2, i.e. v >= r^2 + r + 1/4, i.e. v - r^2 > r (integers; no ties). */
    const uint64_t v = (uint64_t)x << frac_bits;
    uint32_t r = qs_q_isqrt64(v);
    if (v - (uint64_t)r * r > r)
        r++;
    return (int32_t)r;
}

int32_t qs_q_recip(int32_t x, unsigned in_frac, unsigned out_frac, qs_q_status *st)
{
    if (x == 0 || in_frac > 62u || out_frac > 62u || in_frac + out_frac > 62u) {
        qs_q_flag_(st, QS_Q_ST_DOMAIN);
        return x == 0 ? INT32_MAX : 0;
    }
    const unsigned k = in_frac + out_frac;
    const uint32_t ax = x < 0 ? 0u - (uint32_t)x : (uint32_t)x; /* 1..2^31 */
    const uint64_t num = UINT64_C(1) << k;                       /* result = num / ax */
    /* round(num / ax) > INT32_MAX exactly when num / ax >= 2^31 - 1/2. */
    if ((num << 1) >= (uint64_t)ax * UINT32_C(0xffffffff)) {
        qs_q_flag_(st, QS_Q_ST_RANGE);
        return x < 0 ? -INT32_MAX : INT32_MAX;
    }

    /* m = ax 2^n in [2^31, 2^32): M = m/2^32 in [1/2, 1). y ~ 2^30/M (Q30 of 1/M, <= 2^31):
       linear start 48/17 - 32/17 M (relative error <= 1/17), then three Newton steps
       y (2 - M y) (the relative error squares: 3.5e-3, 1.2e-5, 1.5e-10, plus ~2^-29 of
       truncation). M y0 <= 18/17, and after a step y <= 2^30/M <= 2^31 (Newton for 1/M
       never overshoots; truncation only lowers y), so no product or difference overflows. */
    const unsigned n = qs_q_clz32(ax);
    const uint32_t m = ax << n;
    uint32_t y = UINT32_C(3031741621) - (uint32_t)(((uint64_t)UINT32_C(2021161080) * m) >> 32);
    for (unsigned it = 0; it < 3u; it++) {
        const uint32_t e = (uint32_t)(((uint64_t)m * y) >> 32); /* M y in Q30 */
        y = (uint32_t)(((uint64_t)y * (UINT32_C(0x80000000) - e)) >> 30);
    }

    /* num / ax = 2^(k+n) / m = (2^30/M) 2^(k+n-62), and k + n <= 62 here (else num / ax >=
       2^63 / 2^32 would have saturated above): a quotient within a few units, then the
       exact remainder num - q ax corrects it and decides the rounding (at most 2 steps
       down, 1 up: measured over every mantissa m at the largest results, where y's error
       counts most). */
    uint64_t q = (uint64_t)y >> (62u - (k + n));
    int64_t rem = (int64_t)num - (int64_t)q * (int64_t)ax; /* q < 2^32, ax <= 2^31 */
    while (rem < 0) {
        q--;
        rem += ax;
    }
    while (rem >= (int64_t)ax) {
        q++;
        rem -= ax;
    }
    if ((uint64_t)rem * 2u >= ax) /* half away from zero; a tie only when num/ax = 1/2 */
        q++;
    return x < 0 ? -(int32_t)q : (int32_t)q;
}

/* ---- conversions (host / init time) --------------------------------------------------- */

int32_t qs_q_from_double(double x, unsigned frac_bits, qs_q_status *st)
{
    if (x != x || frac_bits > 62u) {
        qs_q_flag_(st, QS_Q_ST_DOMAIN);
        return 0;
    }
    /* Every step is exact (scaling by a power of two, truncation, and y - t for |y| < 2^31),
       so the result does not depend on the FPU's rounding mode. */
    const double y = ldexp(x, (int)frac_bits);
    if (y >= 2147483647.5) {
        qs_q_flag_(st, QS_Q_ST_RANGE);
        return INT32_MAX;
    }
    if (y <= -2147483647.5) {
        qs_q_flag_(st, QS_Q_ST_RANGE);
        return -INT32_MAX;
    }
    int32_t t = (int32_t)y; /* toward zero */
    const double f = y - (double)t;
    if (f > 0.5 || (f == 0.5 && (t & 1) != 0))
        t++;
    else if (f < -0.5 || (f == -0.5 && (t & 1) != 0))
        t--;
    return t;
}

double qs_q_to_double(int32_t q, unsigned frac_bits)
{
    return ldexp((double)q, -(int)frac_bits);
}
