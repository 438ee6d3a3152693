/*
 * The project's pseudo-random numbers: SplitMix64 (Steele, Lea, Flood 2014), used
 * counter-style. Value number n of the stream with seed s is mix(s + (n + 1) * golden),
 * so a sample can be drawn for (seed, step, channel) directly: the same seed gives the
 * same bits on every platform and however often the caller looks (no hidden state, no
 * dependence on output decimation). Integer arithmetic only.
 */
#ifndef QS_RNG_H
#define QS_RNG_H

#include <math.h>
#include <stdint.h>

#include "qs/explog.h"

#define QS_RNG_GOLDEN UINT64_C(0x9e3779b97f4a7c15)

/* SplitMix64's output function (a bijection of 64-bit words). */
static inline uint64_t qs_rng_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

/* Value n (0, 1, 2, ...) of the SplitMix64 stream seeded with seed. */
static inline uint64_t qs_rng_at(uint64_t seed, uint64_t n)
{
    return qs_rng_mix(seed + (n + 1) * QS_RNG_GOLDEN);
}

/* A uniform double in (0, 1) from the top 52 bits of v: (k + 1/2) 2^-52, exact, so never
   0 or 1 (53 bits would round k + 1/2 up to 2^53 for the largest k). */
static inline double qs_rng_unit(uint64_t v)
{
    return ((double)(v >> 12) + 0.5) * (1.0 / 4503599627370496.0);
}

/*
 * An independent stream for each model part that draws numbers (the sensors' per-step
 * noise keeps the seed itself; the others, QS_RNG_STREAM_*, derive their own): the base
 * seed of stream id of seed.
 */
enum {
    QS_RNG_STREAM_TURBULENCE = 1, /* qs/wind.h */
    QS_RNG_STREAM_IMU,            /* qs/sensors.h: density noise, bias walks */
    QS_RNG_STREAM_MAG,
    QS_RNG_STREAM_GPS
};
static inline uint64_t qs_rng_stream(uint64_t seed, uint64_t id)
{
    return qs_rng_mix(qs_rng_mix(seed ^ UINT64_C(0x5153535452454d53)) + id * QS_RNG_GOLDEN);
}

/* Attempts of the polar method before giving up (each succeeds with p = pi/4; 64 failures
   in a row have probability 1e-43, and even then the result is a defined 0, 0). */
#define QS_RNG_POLAR_TRIES 64

/*
 * Two independent standard normal numbers from the stream of sub-seed sub: Marsaglia's
 * polar method, in double with the project's own log (bit-portable).
 */
static inline void qs_rng_gauss2(uint64_t sub, double out[2])
{
    for (uint64_t k = 0; k < QS_RNG_POLAR_TRIES; k++) {
        const double u = 2.0 * qs_rng_unit(qs_rng_at(sub, 2 * k)) - 1.0;
        const double v = 2.0 * qs_rng_unit(qs_rng_at(sub, 2 * k + 1)) - 1.0;
        const double r2 = u * u + v * v;
        if (r2 >= 1.0 || r2 == 0.0)
            continue;
        /* sqrt is correctly rounded (IEEE 754), so libm's is as portable as our own. */
        const double f = sqrt(-2.0 * qs_log(r2) / r2);
        out[0] = u * f;
        out[1] = v * f;
        return;
    }
    out[0] = out[1] = 0.0;
}

/* Normal pair number n of stream base (a qs_rng_stream value). */
static inline void qs_rng_gauss2_at(uint64_t base, uint64_t n, double out[2])
{
    qs_rng_gauss2(qs_rng_at(base, n), out);
}

#endif /* QS_RNG_H */
