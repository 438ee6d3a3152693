/*
 * The run-time helpers of libgcc's double-addition object (_arm_addsubdf3.o: addition,
 * subtraction, int/float-to-double), replaced by softfp_f64.c's correctly rounded ones in
 * every build where double is not done by the FPU (see softfp_f64.h for the libgcc bug).
 * All of that object's symbols are defined here, so the linker never pulls it in.
 * Run-time helpers use the base procedure-call standard (core registers) even in
 * hard-float builds: pcs("aapcs").
 */
#include <stdint.h>
#include <string.h>

#include "softfp_f64.h"

#define HELPER __attribute__((pcs("aapcs"), used))

static double from_bits(uint64_t u)
{
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static uint64_t bits(double d)
{
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

#define NEG(u) ((u) ^ (UINT64_C(1) << 63))

HELPER double __aeabi_dadd(double a, double b);
HELPER double __aeabi_dsub(double a, double b);
HELPER double __aeabi_drsub(double a, double b);
HELPER double __adddf3(double a, double b);
HELPER double __subdf3(double a, double b);
HELPER double __aeabi_ui2d(uint32_t x);
HELPER double __aeabi_i2d(int32_t x);
HELPER double __aeabi_ul2d(uint64_t x);
HELPER double __aeabi_l2d(int64_t x);
HELPER double __aeabi_f2d(uint32_t f);
HELPER double __floatunsidf(uint32_t x);
HELPER double __floatsidf(int32_t x);
HELPER double __floatundidf(uint64_t x);
HELPER double __floatdidf(int64_t x);
HELPER double __extendsfdf2(uint32_t f);

double __aeabi_dadd(double a, double b) { return from_bits(cm_f64_add(bits(a), bits(b))); }
double __aeabi_dsub(double a, double b) { return from_bits(cm_f64_add(bits(a), NEG(bits(b)))); }
double __aeabi_drsub(double a, double b) { return from_bits(cm_f64_add(bits(b), NEG(bits(a)))); }
double __adddf3(double a, double b) { return __aeabi_dadd(a, b); }
double __subdf3(double a, double b) { return __aeabi_dsub(a, b); }
double __aeabi_ui2d(uint32_t x) { return from_bits(cm_f64_from_u32(x)); }
double __aeabi_i2d(int32_t x) { return from_bits(cm_f64_from_i32(x)); }
double __aeabi_ul2d(uint64_t x) { return from_bits(cm_f64_from_u64(x)); }
double __aeabi_l2d(int64_t x) { return from_bits(cm_f64_from_i64(x)); }
/* A float argument of a base-standard helper arrives in r0 as its bits. */
double __aeabi_f2d(uint32_t f) { return from_bits(cm_f64_from_f32(f)); }
double __floatunsidf(uint32_t x) { return __aeabi_ui2d(x); }
double __floatsidf(int32_t x) { return __aeabi_i2d(x); }
double __floatundidf(uint64_t x) { return __aeabi_ul2d(x); }
double __floatdidf(int64_t x) { return __aeabi_l2d(x); }
double __extendsfdf2(uint32_t f) { return __aeabi_f2d(f); }
