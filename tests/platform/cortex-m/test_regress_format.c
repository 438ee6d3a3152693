/*
 * The regression output's own formatting, against independent references: the hex floats
 * against the C library's printf("%a") (glibc), the hash against the published FNV-1a
 * test vectors; and the hash must change when one bit of one state changes.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "qs_test.h"
#include "regress_cases.h"

static void check_hex(double x)
{
    char mine[40], libc[64];
    regress_hexfloat(mine, x);
    snprintf(libc, sizeof libc, "%a", x);
    QS_CHECK_STREQ(mine, libc);
}

static double from_bits(uint64_t u)
{
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

int main(void)
{
    const double fixed[] = { 0.0, -0.0, 1.0, -1.0, 0.5, 3.0, 0.1, 1e300, -1e-300, 809.9908,
                             4.9406564584124654e-324, 2.2250738585072014e-308,
                             2.2250738585072009e-308, 1.7976931348623157e308, 1.0 / 3.0,
                             (double)0.1f, (double)-3.4028234663852886e38f,
                             (double)1.4e-45f };
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
        check_hex(fixed[i]);
    check_hex(from_bits(0x7ff0000000000000u)); /* inf */
    check_hex(from_bits(0xfff0000000000000u)); /* -inf */
    /* Pseudo-random bit patterns (SplitMix64 sequence), NaNs excluded: glibc prints their
       sign, so do we, but payloads are not part of either format. */
    uint64_t s = 12345;
    for (int i = 0; i < 100000; i++) {
        uint64_t z = (s += 0x9e3779b97f4a7c15u);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
        z ^= z >> 31;
        if (i % 4 == 1)
            z &= 0x800fffffffffffffu; /* subnormals */
        if (i % 4 == 2)
            z &= 0xffffffff00000000u; /* short mantissas: trailing zero trimming */
        const double d = from_bits(z);
        if (d != d)
            continue;
        check_hex(d);
    }
    /* FNV-1a 64 test vectors (Fowler, Noll, Vo: isthe.com/chongo/tech/comp/fnv). */
    QS_CHECK(regress_fnv1a(REGRESS_FNV_OFFSET, "", 0) == 0xcbf29ce484222325u);
    QS_CHECK(regress_fnv1a(REGRESS_FNV_OFFSET, "a", 1) == 0xaf63dc4c8601ec8cu);
    QS_CHECK(regress_fnv1a(REGRESS_FNV_OFFSET, "foobar", 6) == 0x85944171f73967e8u);

    /* The case output reacts to a one-bit change of the state in any step. */
    static regress_run a, b;
    char la[REGRESS_LINE_MAX], lb[REGRESS_LINE_MAX];
    QS_CHECK(regress_begin(&a, 0) == QS_OK);
    QS_CHECK(regress_begin(&b, 0) == QS_OK);
    for (int k = 0; k < 10; k++) {
        regress_step(&a);
        regress_step(&b);
    }
    regress_line(&a, la);
    regress_line(&b, lb);
    QS_CHECK_STREQ(la, lb);
    union { qs_scalar f; unsigned char c[sizeof(qs_scalar)]; } u;
    u.f = b.vehicle.x[QS_PAPER_VZ];
    u.c[0] ^= 1u; /* the least significant bit (little-endian host) */
    b.vehicle.x[QS_PAPER_VZ] = u.f;
    regress_step(&a);
    regress_step(&b);
    regress_line(&a, la);
    regress_line(&b, lb);
    QS_CHECK(strcmp(la, lb) != 0);
    QS_CHECK(a.hash != b.hash);
    return qs_test_finish("test_regress_format");
}
