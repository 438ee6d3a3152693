/*
 * platform/cortex-m/softfp_f64.c (the soft-float builds' double addition and conversions)
 * against this host's own IEEE 754 hardware, which is the reference: random operands over
 * every exponent, every exponent difference 0..64 (with powers of two as the larger
 * operand, where libgcc's Arm routine misrounds at difference 33), cancellations,
 * subnormals, zeros and infinities; and the integer and float conversions.
 */
#include <stdint.h>
#include <string.h>

#include "qs_test.h"
#include "softfp_f64.h"

static uint64_t state = 0x243f6a8885a308d3u;
static uint64_t next(void) /* SplitMix64 */
{
    uint64_t z = (state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

static uint64_t bits(double d)
{
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

static double dbl(uint64_t u)
{
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static long mismatches;

static void check_add(uint64_t a, uint64_t b)
{
    const double r = dbl(a) + dbl(b);
    const uint64_t mine = cm_f64_add(a, b);
    const bool ok = r != r ? dbl(mine) != dbl(mine) : mine == bits(r);
    if (!ok && mismatches++ < 10)
        fprintf(stderr, "add %a + %a: host %a, softfp %a\n", dbl(a), dbl(b), r, dbl(mine));
    QS_CHECK(ok);
}

static uint64_t with_exp(uint64_t m, int e) /* random sign and mantissa, biased exponent e */
{
    return (m & 0x800fffffffffffffu) | ((uint64_t)e << 52);
}

int main(void)
{
    for (int i = 0; i < 300000; i++) {
        uint64_t a = next(), b = next();
        if ((a >> 52 & 0x7ff) == 0x7ff || (b >> 52 & 0x7ff) == 0x7ff)
            continue;
        check_add(a, b);
    }
    for (int d = 0; d <= 64; d++) {
        for (int i = 0; i < 4000; i++) {
            const int ea = 1 + (int)(next() % 2000);
            const int eb = ea - d;
            if (eb < 0)
                continue;
            const uint64_t a = with_exp(next(), ea);
            uint64_t b = with_exp(next(), eb);
            check_add(a, b);
            check_add(b, a);
            check_add(a & 0xfff0000000000000u, b);            /* a power of two */
            check_add(a & 0xfff0000000000000u, b ^ (UINT64_C(1) << 63));
            check_add(a, (a ^ (UINT64_C(1) << 63)) + (next() % 5)); /* cancellation */
        }
    }
    /* The case that showed libgcc's bug. */
    check_add(bits(1.0), bits(-0x1.222072a589904p-33));
    QS_CHECK(cm_f64_add(bits(1.0), bits(-0x1.222072a589904p-33)) == bits(0x1.fffffffedddf9p-1));
    for (int i = 0; i < 100000; i++) { /* subnormals and the smallest normals */
        check_add(next() & 0x801fffffffffffffu, next() & 0x801fffffffffffffu);
    }
    const double special[] = { 0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 1.7976931348623157e308,
                               4.9406564584124654e-324, -4.9406564584124654e-324,
                               2.2250738585072014e-308 };
    const size_t ns = sizeof special / sizeof special[0];
    for (size_t i = 0; i < ns; i++)
        for (size_t j = 0; j < ns; j++)
            check_add(bits(special[i]), bits(special[j]));
    const uint64_t inf = 0x7ff0000000000000u;
    check_add(inf, bits(1.0));
    check_add(inf | (UINT64_C(1) << 63), bits(1.0));
    check_add(inf, inf);
    check_add(inf, inf | (UINT64_C(1) << 63)); /* NaN */
    check_add(0x7ff8000000000001u, bits(1.0)); /* NaN */

    /* Conversions */
    const uint32_t u32s[] = { 0, 1, 2, 3, 0x7fffffffu, 0x80000000u, 0xffffffffu };
    for (size_t i = 0; i < sizeof u32s / sizeof u32s[0]; i++) {
        QS_CHECK(cm_f64_from_u32(u32s[i]) == bits((double)u32s[i]));
        QS_CHECK(cm_f64_from_i32((int32_t)u32s[i]) == bits((double)(int32_t)u32s[i]));
    }
    for (int i = 0; i < 200000; i++) {
        const uint64_t r = next() >> (next() % 64);
        QS_CHECK(cm_f64_from_u64(r) == bits((double)r));
        QS_CHECK(cm_f64_from_i64((int64_t)r) == bits((double)(int64_t)r));
        QS_CHECK(cm_f64_from_i64(-(int64_t)(r >> 1)) == bits((double)-(int64_t)(r >> 1)));
        const uint32_t f = (uint32_t)next();
        float ff;
        memcpy(&ff, &f, sizeof ff);
        if (ff == ff)
            QS_CHECK(cm_f64_from_f32(f) == bits((double)ff));
        else
            QS_CHECK(dbl(cm_f64_from_f32(f)) != dbl(cm_f64_from_f32(f)));
        QS_CHECK(cm_f64_from_u32((uint32_t)r) == bits((double)(uint32_t)r));
    }
    QS_CHECK(cm_f64_from_i64(INT64_MIN) == bits((double)INT64_MIN));
    QS_CHECK(cm_f64_from_u64(UINT64_MAX) == bits((double)UINT64_MAX));
    for (uint32_t f = 1; f < 0x800000u; f += 97) { /* float subnormals */
        float ff;
        memcpy(&ff, &f, sizeof ff);
        QS_CHECK(cm_f64_from_f32(f) == bits((double)ff));
        QS_CHECK(cm_f64_from_f32(f | 0x80000000u) == bits(-(double)ff));
    }
    return qs_test_finish("test_softfp");
}
