/*
 * Fixed-point primitives, for flight controllers without an FPU (Cortex-M0/M0+/M3): the
 * building blocks of the fixed-point backend (the models will use them; CMSIS-DSP style,
 * prefix qs_q_). Integer only, so bit-identical on every platform; deterministic; no
 * division or remainder (the M0 has no divider: none is called, checked with objdump);
 * no libm except in the two double conversions (host / init time only).
 *
 * Q formats: a Q value q with f fractional bits stands for q 2^-f ("Q(f)"); Q30 holds
 * [-2, 2) with 1.0 = 2^30. Results never wrap: out of range they saturate to the
 * symmetric range [-INT32_MAX, INT32_MAX] (INT32_MIN is never produced, so a result can
 * always be negated) and set bits in a caller-owned, sticky status word.
 *
 * Rounding: every function states its own; "LSB" is one unit of the result's last place.
 * The measured errors are from tests/core/test_fixed.c against long double references
 * (x86-64, 64-bit mantissa) and exact integer identities.
 *
 * Cost on Cortex-M (arm-none-eabi-gcc 12.2 -O2; objdump: instructions in the function,
 * and about how many run on the common path). The M3 has 32x32 -> 64 multiplies (smull,
 * umull); the M0/M0+ only 32x32 -> 32, so every 64-bit product there is a call to
 * libgcc's __aeabi_lmul (45 instructions, 6 muls, none of them a division):
 *                  M3: static / run               M0+: static / run
 *   qs_q_mul       47 / ~30, one smull            93 / ~30 + one __aeabi_lmul (~75)
 *   qs_q_mul_rne   63, one smull                  131 + one __aeabi_lmul
 *   qs_q_sincos    84 / ~75, 12 multiplies        171 / ~130 + nine __aeabi_lmul (~530)
 *   qs_q_isqrt64   46 / ~470 (32 steps)           62 / ~550 (32 steps)
 *   qs_q_sqrt      31 + qs_q_isqrt64              44 + qs_q_isqrt64 + one __aeabi_lmul
 *   qs_q_recip     141, 8 long multiplies         335 + seven __aeabi_lmul (the first
 *                                                 product, by a constant: shifts)
 * ("run": the instructions on the in-range path, read off the listing, not measured.)
 * Code: 3.2 KiB (M0+) / 2.6 KiB (M3) for all of them, the 516-byte table included.
 */
#ifndef QS_FIXED_H
#define QS_FIXED_H

#include <stdint.h>

/*
 * Sticky status: functions OR bits into saturated and never clear it; the caller zeroes
 * it ({0}) and reads it when it likes (e.g. once per step). Every event sets QS_Q_ST_ANY
 * together with the bit of its kind. Pointers to it must not be NULL.
 */
typedef struct qs_q_status {
    uint32_t saturated; /* QS_Q_ST_* bits */
} qs_q_status;

#define QS_Q_ST_ANY UINT32_C(0x01)    /* any of the below */
#define QS_Q_ST_ADD UINT32_C(0x02)    /* qs_q_sat32, qs_q_add, qs_q_sub clamped */
#define QS_Q_ST_MUL UINT32_C(0x04)    /* qs_q_mul, qs_q_mul_rne clamped */
#define QS_Q_ST_RANGE UINT32_C(0x08)  /* a conversion or quotient out of range, clamped:
                                         qs_q_from_double (incl. +-inf), qs_q_recip */
#define QS_Q_ST_DOMAIN UINT32_C(0x10) /* an input outside the domain: sqrt of x < 0,
                                         NaN, recip of 0, shift/frac_bits too large */

static inline void qs_q_flag_(qs_q_status *st, uint32_t bits)
{
    st->saturated |= QS_Q_ST_ANY | bits;
}

/* x clamped to [-INT32_MAX, INT32_MAX], flagging kind on a clamp. Inline, with the three
   below: a model's step saturates every state it advances (a call each cost the paper
   model a tenth of its step on a Cortex-M3). */
static inline int32_t qs_q_clamp_(int64_t x, uint32_t kind, qs_q_status *st)
{
    if (x > INT32_MAX) {
        qs_q_flag_(st, kind);
        return INT32_MAX;
    }
    if (x < -(int64_t)INT32_MAX) {
        qs_q_flag_(st, kind);
        return -INT32_MAX;
    }
    return (int32_t)x;
}

/* x clamped to [-INT32_MAX, INT32_MAX] (QS_Q_ST_ADD on a clamp; INT32_MIN is clamped). */
static inline int32_t qs_q_sat32(int64_t x, qs_q_status *st)
{
    return qs_q_clamp_(x, QS_Q_ST_ADD, st);
}

/* a + b and a - b, exact when in range, else clamped as qs_q_sat32 (QS_Q_ST_ADD). Any
   inputs, INT32_MIN included. Same Q format in and out. */
static inline int32_t qs_q_add(int32_t a, int32_t b, qs_q_status *st)
{
    return qs_q_clamp_((int64_t)a + b, QS_Q_ST_ADD, st);
}

static inline int32_t qs_q_sub(int32_t a, int32_t b, qs_q_status *st)
{
    return qs_q_clamp_((int64_t)a - b, QS_Q_ST_ADD, st);
}

/*
 * a b exactly, 32 x 32 -> 64 bits, signed and unsigned. One smull / umull on the M3 and up.
 * ARMv6-M (M0, M0+) multiplies only 32 x 32 -> 32, and GCC calls libgcc's __aeabi_lmul, a
 * 64 x 64 product, for a widening one; the _parts_ forms build it from four 16 x 16
 * products (a = ah 2^16 + al, ah signed, al unsigned; every partial fits 32 bits), the
 * same bits at about half that cost. Both forms are defined everywhere, so the host tests
 * compare them.
 */
static inline int64_t qs_q_smull_parts_(int32_t a, int32_t b)
{
    const int32_t ah = a >> 16, bh = b >> 16; /* arithmetic shifts (model_paper_q.c) */
    const uint32_t al = (uint32_t)a & 0xffffu, bl = (uint32_t)b & 0xffffu;
    /* |ah bh| <= 2^30, |ah bl| and |al bh| < 2^31, al bl < 2^32: the sum modulo 2^64 */
    uint64_t r = (uint64_t)(int64_t)(ah * bh) << 32;
    r += (uint64_t)(int64_t)(ah * (int32_t)bl) << 16;
    r += (uint64_t)(int64_t)((int32_t)al * bh) << 16;
    r += (uint64_t)(al * bl);
    return (int64_t)r;
}

static inline uint64_t qs_q_umull_parts_(uint32_t a, uint32_t b)
{
    const uint32_t ah = a >> 16, bh = b >> 16, al = a & 0xffffu, bl = b & 0xffffu;
    const uint32_t mid1 = ah * bl, mid2 = al * bh; /* each < 2^32 */
    return ((uint64_t)(ah * bh) << 32) + ((uint64_t)mid1 << 16) + ((uint64_t)mid2 << 16) +
           (uint64_t)(al * bl);
}

static inline int64_t qs_q_smull(int32_t a, int32_t b)
{
#if defined(__ARM_ARCH_6M__)
    return qs_q_smull_parts_(a, b);
#else
    return (int64_t)a * b;
#endif
}

static inline uint64_t qs_q_umull(uint32_t a, uint32_t b)
{
#if defined(__ARM_ARCH_6M__)
    return qs_q_umull_parts_(a, b);
#else
    return (uint64_t)a * b;
#endif
}

/* Leading zeros of v != 0 (no CLZ instruction on Cortex-M0, and no libgcc call). */
static inline unsigned qs_q_clz32(uint32_t v)
{
    unsigned n = 0;
    if (v < UINT32_C(0x10000)) {
        n += 16u;
        v <<= 16;
    }
    if (v < UINT32_C(0x1000000)) {
        n += 8u;
        v <<= 8;
    }
    if (v < UINT32_C(0x10000000)) {
        n += 4u;
        v <<= 4;
    }
    if (v < UINT32_C(0x40000000)) {
        n += 2u;
        v <<= 2;
    }
    if (v < UINT32_C(0x80000000))
        n += 1u;
    return n;
}

/*
 * a b 2^-shift rounded half up: floor((a b + 2^(shift-1)) / 2^shift), from the exact
 * 64-bit product, then clamped (QS_Q_ST_MUL). Q(fa) x Q(fb) -> Q(fa + fb - shift).
 * Rounding: to nearest; exact halves go toward +infinity for either sign of the product
 * (2.5 -> 3, -2.5 -> -2, -0.5 -> 0), so qs_q_mul(-a, b) can differ from -qs_q_mul(a, b)
 * by 1 LSB at halves. Error <= 0.5 LSB when not clamped (every result checked against an
 * exact long double reference, halves forced). shift 0..62 (0: exact product);
 * shift > 62: 0 and QS_Q_ST_DOMAIN. Any a, b (INT32_MIN^2 = 2^62 is handled).
 */
int32_t qs_q_mul(int32_t a, int32_t b, unsigned shift, qs_q_status *st);

/*
 * As qs_q_mul, but exact halves round to the even neighbour (2.5 -> 2, 3.5 -> 4,
 * -2.5 -> -2). Why both: round-half-up costs less (one add) and its bias is 2^-shift / 2
 * LSB on average, negligible when products have many low bits; but products of values
 * with few low bits (x * 0.5, dt/2 in RK4, halving in filters) are halves half of the
 * time, and there round-half-up drifts by +1/4 LSB per operation on average and breaks
 * odd symmetry. qs_q_mul_rne is unbiased and qs_q_mul_rne(-a, b) == -qs_q_mul_rne(a, b)
 * (tested). 16 instructions more than qs_q_mul (M3, static; table above).
 */
int32_t qs_q_mul_rne(int32_t a, int32_t b, unsigned shift, qs_q_status *st);

/* ---- angles -------------------------------------------------------------------------- */

/* Binary angle: 2^32 = one turn (2 pi rad); one unit = 2 pi / 2^32 = 1.46e-9 rad. Sums and
   differences wrap exactly by unsigned overflow. */
typedef uint32_t qs_q_angle;
#define QS_Q_ANGLE_QUARTER UINT32_C(0x40000000) /* pi/2 */
#define QS_Q_ANGLE_HALF UINT32_C(0x80000000)    /* pi */

/*
 * The binary angle of rad 2^-frac_bits radians, any int32 rad (reduced modulo a turn):
 * round(rad 2^-f 2^31 / pi) mod 2^32, halves up, computed as rad * (2^63/pi rounded to
 * 64 bits) in 94-bit integer arithmetic. Error <= 0.5 + 0.25 2^-f units of 2^-32 turn
 * (the 0.25 from the constant's rounding; measured max 0.743 at f = 0, and never above
 * the bound for any f, against a reference good to 1e-11 units). frac_bits 0..31 (more:
 * returns 0).
 */
qs_q_angle qs_q_angle_from_rad(int32_t rad, unsigned frac_bits);

/*
 * The radians of a in (-pi, pi], in Q(frac_bits): round(s pi 2^(f-31)) with s = a read as
 * a signed number in (-2^31, 2^31] (a = 2^31 gives +pi), halves up, via pi * 2^61 rounded
 * to 64 bits. Error <= 0.5 LSB + 2^(f-62) (measured 0.500000 LSB to 6 places, f 0..29).
 * frac_bits 0..29 (pi 2^29 < 2^31); 30 and 31: clamped to +-INT32_MAX where out of range
 * (there is no status here); more: returns 0.
 * qs_q_angle_to_rad(qs_q_angle_from_rad(r, f), f) == r for |r| < pi 2^f, f <= 29 (the
 * angle's unit is finer than half an LSB of Q29; tested).
 */
int32_t qs_q_angle_to_rad(qs_q_angle a, unsigned frac_bits);

/*
 * sin a and cos a in Q30 (1.0 = 2^30), integer only: the quadrant from the top two bits,
 * then a 129-entry table of sin(i pi/256) in unsigned Q31 (516 bytes) at the nearest knot
 * and the addition theorem with sin d = d - d^3/6 and 1 - cos d = d^2/2 - d^4/24 for the
 * rest |d| <= pi/512, summed in Q62, rounded once (halves up) to Q30.
 * Error, measured over all 2^32 angles against long double sinl/cosl: |sin - exact| and
 * |cos - exact| <= 7.05e-10 (0.756 LSB of Q30: 0.25 from the table, 0.5 the final
 * rounding; the test asserts 1.0e-9); |s^2 + c^2 - 1| <= 1.76e-9 (asserted 2e-9);
 * |s|, |c| <= 2^30 for every angle, +-2^30 and 0 exactly on the axes. Quarter turns are
 * exact: sincos(a + 2^30) = (c, -s). Not bitwise odd: sin(-a) may differ from -sin(a)
 * by 1 LSB (~0.25 % of angles: the halves-up roundings are not symmetric).
 */
void qs_q_sincos(qs_q_angle a, int32_t *s_q30, int32_t *c_q30);

/* ---- square roots, reciprocal ------------------------------------------------------------ */

/* floor(sqrt(x)), exact for every x (r^2 <= x < (r+1)^2; tested: all x < 2^24, squares
   k^2, k^2 - 1 over k up to 2^32 - 1, 10^6 random). Digit by digit, 32 steps of 32-bit
   add/sub/shift/compare: constant time, no multiply, no division. */
uint32_t qs_q_isqrt64(uint64_t x);

/*
 * sqrt of x in Q(frac_bits), result in the same format: round(sqrt(x 2^f)), correctly
 * rounded to nearest (no ties are possible): error < 0.5 LSB (tested by the exact identity
 * y^2 - y < x 2^f <= y^2 + y). Never overflows (result < 2^31). x < 0 or frac_bits > 31:
 * 0 and QS_Q_ST_DOMAIN.
 */
int32_t qs_q_sqrt(int32_t x, unsigned frac_bits, qs_q_status *st);

/*
 * 1/x: x in Q(in_frac), result in Q(out_frac): round(2^(in_frac + out_frac) / x), exact
 * halves away from zero (a half occurs only for a result of +-1/2 LSB), i.e. correctly
 * rounded: error <= 0.5 LSB (tested by the exact identity, every x in [1, 2^20] at
 * Q16 -> Q16 and 10^6 random x and formats). Newton-Raphson without division (normalise,
 * linear start, three steps in Q30) and an exact remainder correction (at most 3 steps).
 * |result| > INT32_MAX: clamped with QS_Q_ST_RANGE. x == 0: INT32_MAX and
 * QS_Q_ST_DOMAIN; in_frac + out_frac > 62: 0 and QS_Q_ST_DOMAIN. Any x, INT32_MIN
 * included. qs_q_recip(-x) == -qs_q_recip(x).
 */
int32_t qs_q_recip(int32_t x, unsigned in_frac, unsigned out_frac, qs_q_status *st);

/* ---- conversions (host / init time: doubles) ---------------------------------------- */

/*
 * x in Q(frac_bits): x 2^f rounded to nearest, halves to even (each step exact, so
 * independent of the FPU's rounding mode); outside [-INT32_MAX, INT32_MAX] after rounding
 * (and +-inf): clamped, QS_Q_ST_RANGE. NaN or frac_bits > 62: 0 and QS_Q_ST_DOMAIN.
 */
int32_t qs_q_from_double(double x, unsigned frac_bits, qs_q_status *st);

/* q 2^-frac_bits, exact (frac_bits 0..62). */
double qs_q_to_double(int32_t q, unsigned frac_bits);

#endif /* QS_FIXED_H */
