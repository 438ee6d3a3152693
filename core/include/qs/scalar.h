/*
 * The scalar layer: the one place that fixes the number type of core/ and hal/ and every
 * non-trivial math operation they use. Model code never calls libm directly.
 *
 * qs_scalar is double (default) or float, chosen at configure time (-DQS_SCALAR=...).
 * A later fixed-point backend sits beside these as its own suffixed API (CMSIS-DSP style);
 * to keep that possible the step functions do no division and use only the operations below.
 *
 * Why our own sin/cos (qs/trig.h): libm's differ between glibc, newlib and vendor libraries,
 * so results would not be bit-identical host vs target; and a short polynomial is faster
 * on a Cortex-M than newlib's general routines. sqrt stays with libm: IEEE 754 requires it
 * correctly rounded, so every conforming platform gives the same bits.
 */
#ifndef QS_SCALAR_H
#define QS_SCALAR_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "qs/config.h"

#if QS_SCALAR_FLOAT
typedef float qs_scalar;
#define QS_SCALAR_NAME "float"
/* Significant digits that make a printed value read back to the same bits. */
#define QS_SCALAR_DIGITS 9
#define QS_SCALAR_EPSILON 1.1920928955078125e-07
#else
typedef double qs_scalar;
#define QS_SCALAR_NAME "double"
#define QS_SCALAR_DIGITS 17
#define QS_SCALAR_EPSILON 2.220446049250313e-16
#endif

/* Force inlining where a model's step is specialised by constant arguments (GCC, Clang). */
#if defined(__GNUC__)
#define QS_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define QS_ALWAYS_INLINE inline
#endif

/* Unroll the loop that follows in full (n: its constant trip count), even at -O2 and -Os,
   where GCC keeps short loops rolled: in a step, a rolled loop's counter and addressing
   cost as much as its body, and its arrays stay in memory. Other compilers: a no-op. */
#if defined(__GNUC__) && !defined(__clang__)
#define QS_PRAGMA_(x) _Pragma(#x)
#define QS_UNROLL(n) QS_PRAGMA_(GCC unroll n)
#else
#define QS_UNROLL(n)
#endif

/* A constant in the scalar type: QS_K(0.5). Folded at compile time. */
#define QS_K(x) ((qs_scalar)(x))

/* Square root; x >= 0 (x < 0 gives NaN). Correctly rounded (IEEE 754). */
static inline qs_scalar qs_sqrt(qs_scalar x)
{
#if QS_SCALAR_FLOAT
    return sqrtf(x);
#else
    return sqrt(x);
#endif
}

/* |x|. Exact. */
static inline qs_scalar qs_abs(qs_scalar x)
{
#if QS_SCALAR_FLOAT
    return fabsf(x);
#else
    return fabs(x);
#endif
}

/* The bits of a scalar: for x from +0 up to +infinity and NaN (sign clear) they are ordered
   as x is, and every negative value (sign set, -0 included) is above them all, so one
   unsigned compare tells whether x lies in [+0, max] (not NaN, not negative). */
#if QS_SCALAR_FLOAT
typedef uint32_t qs_scalar_bits;
#else
typedef uint64_t qs_scalar_bits;
#endif
static inline qs_scalar_bits qs_scalar_to_bits(qs_scalar x)
{
    union {
        qs_scalar f;
        qs_scalar_bits b;
    } u = { .f = x };
    return u.b;
}

/* true unless x is NaN or +-infinity. */
static inline bool qs_isfinite(qs_scalar x)
{
    return isfinite(x) != 0;
}

#include "qs/trig.h"

#endif /* QS_SCALAR_H */
