/*
 * IEEE 754 binary64 addition and the integer/float-to-double conversions, on bit patterns,
 * with round to nearest, ties to even. Pure integer C: the host tests it against its own
 * hardware (tests/platform/cortex-m/test_softfp.c); softfp_aeabi.c installs it as the
 * run-time helpers of the soft-float builds.
 *
 * Why: the double addition of libgcc's Arm soft-float (ieee754-df.S, arm-none-eabi-gcc
 * 12.2) rounds wrongly when the exponents differ by exactly 33 and the difference drops
 * below the larger operand's binade (e.g. 1.0 - 0x1.222072a589904p-33 gives
 * 0x1.fffffffedddf8p-1, the correct result being ...f9): the bits of the smaller operand's
 * low word are kept only as a sticky bit, so the round bit is lost when the result is
 * shifted left by one. That broke bit identity with the host on the Cortex-M3.
 *
 * NaN results are the default NaN 0x7ff8000000000000 or the quieted NaN operand (the
 * first one); the regression never produces one, and NaN payloads differ across hardware.
 */
#ifndef CM_SOFTFP_F64_H
#define CM_SOFTFP_F64_H

#include <stdbool.h>
#include <stdint.h>

/* a + b for binary64 bit patterns. */
uint64_t cm_f64_add(uint64_t a, uint64_t b);

/* The binary64 bit pattern of x (uint32 and int32: exact; 64-bit: rounded). */
uint64_t cm_f64_from_u32(uint32_t x);
uint64_t cm_f64_from_i32(int32_t x);
uint64_t cm_f64_from_u64(uint64_t x);
uint64_t cm_f64_from_i64(int64_t x);

/* The binary32 bit pattern f widened to binary64 (exact; NaNs quieted). */
uint64_t cm_f64_from_f32(uint32_t f);

#endif /* CM_SOFTFP_F64_H */
