#include "softfp_f64.h"

#define SIGN (UINT64_C(1) << 63)
#define EXP_MASK UINT64_C(0x7ff)
#define FRAC_MASK ((UINT64_C(1) << 52) - 1)
#define HIDDEN (UINT64_C(1) << 52)
#define QNAN UINT64_C(0x7ff8000000000000)

static int clz64(uint64_t x) /* x != 0 */
{
    int n = 0;
    while (!(x & SIGN)) {
        x <<= 1;
        n++;
    }
    return n;
}

/*
 * Round and pack: the value is m * 2^(e - 1075 - 3) with m < 2^57 carrying three extra low
 * bits (guard, round, sticky), e >= 1 the biased exponent the bit 2^55 of m stands for.
 * Normalisation has been done: m >= 2^55 unless e == 1 (subnormal).
 */
static uint64_t round_pack(uint64_t sign, int e, uint64_t m)
{
    const unsigned low = (unsigned)(m & 7u);
    m >>= 3;
    if (low > 4u || (low == 4u && (m & 1u)))
        m++;
    /* (e - 1) * 2^52 + m: a carry out of the 53 bits, or a subnormal rounding up to the
       smallest normal, lands in the exponent field by itself. */
    const uint64_t bits = ((uint64_t)(e - 1) << 52) + m;
    if ((bits >> 52) >= EXP_MASK)
        return sign | (EXP_MASK << 52); /* overflow: infinity */
    return sign | bits;
}

uint64_t cm_f64_add(uint64_t a, uint64_t b)
{
    const int ea = (int)((a >> 52) & EXP_MASK), eb = (int)((b >> 52) & EXP_MASK);
    if (ea == 0x7ff || eb == 0x7ff) {
        if (ea == 0x7ff && (a & FRAC_MASK))
            return a | (UINT64_C(1) << 51);
        if (eb == 0x7ff && (b & FRAC_MASK))
            return b | (UINT64_C(1) << 51);
        if (ea == 0x7ff && eb == 0x7ff)
            return ((a ^ b) & SIGN) ? QNAN : a; /* inf - inf */
        return ea == 0x7ff ? a : b;
    }
    /* Order by magnitude: |a| >= |b| (the bit patterns without sign are ordered so). */
    if ((a & ~SIGN) < (b & ~SIGN)) {
        const uint64_t t = a;
        a = b;
        b = t;
    }
    const uint64_t sa = a & SIGN;
    const bool subtract = ((a ^ b) & SIGN) != 0;
    if ((b & ~SIGN) == 0) {
        /* x + 0 = x; 0 + 0: -0 only when both are -0 (round to nearest). */
        if ((a & ~SIGN) == 0)
            return subtract ? 0 : a;
        return a;
    }
    int e = (int)((a >> 52) & EXP_MASK);
    int e2 = (int)((b >> 52) & EXP_MASK);
    uint64_t ma = a & FRAC_MASK, mb = b & FRAC_MASK;
    if (e)
        ma |= HIDDEN;
    else
        e = 1;
    if (e2)
        mb |= HIDDEN;
    else
        e2 = 1;
    ma <<= 3;
    mb <<= 3;
    const int d = e - e2;
    if (d > 0) {
        if (d < 64) {
            const uint64_t lost = mb & ((UINT64_C(1) << d) - 1);
            mb = (mb >> d) | (lost != 0);
        } else {
            mb = 1; /* only a sticky bit is left (mb was nonzero) */
        }
    }
    uint64_t m;
    if (!subtract) {
        m = ma + mb;
        if (m >> 56) { /* carry: one bit right, keeping the sticky bit */
            m = (m >> 1) | (m & 1u);
            e++;
        }
    } else {
        m = ma - mb;
        if (m == 0)
            return 0; /* x - x = +0 in round to nearest */
        /* Left until normal. With d >= 2 at most one shift is needed and guard, round and
           sticky suffice; with d <= 1 the difference is exact. */
        while (m < (UINT64_C(1) << 55) && e > 1) {
            m <<= 1;
            e--;
        }
    }
    return round_pack(sa, e, m);
}

uint64_t cm_f64_from_u64(uint64_t x)
{
    if (x == 0)
        return 0;
    const int n = clz64(x);
    const int e = 1023 + 63 - n;
    x <<= n; /* leading one at bit 63 */
    /* 53 bits plus guard, round and sticky: keep bits 63..8 (56 bits), OR the rest in. */
    uint64_t m = (x >> 8) | ((x & 0xffu) != 0);
    return round_pack(0, e, m);
}

uint64_t cm_f64_from_i64(int64_t x)
{
    if (x < 0)
        return SIGN | cm_f64_from_u64(UINT64_C(0) - (uint64_t)x);
    return cm_f64_from_u64((uint64_t)x);
}

uint64_t cm_f64_from_u32(uint32_t x)
{
    return cm_f64_from_u64(x);
}

uint64_t cm_f64_from_i32(int32_t x)
{
    return cm_f64_from_i64(x);
}

uint64_t cm_f64_from_f32(uint32_t f)
{
    const uint64_t sign = (uint64_t)(f >> 31) << 63;
    const int e = (int)((f >> 23) & 0xffu);
    uint64_t frac = f & 0x7fffffu;
    if (e == 0xff)
        return sign | (EXP_MASK << 52) | (frac << 29) | (frac ? (UINT64_C(1) << 51) : 0);
    if (e == 0) {
        if (frac == 0)
            return sign;
        /* subnormal float: normal as a double */
        int ed = 1023 - 126;
        while (!(frac & 0x800000u)) {
            frac <<= 1;
            ed--;
        }
        return sign | ((uint64_t)ed << 52) | ((frac & 0x7fffffu) << 29);
    }
    return sign | ((uint64_t)(e - 127 + 1023) << 52) | (frac << 29);
}
