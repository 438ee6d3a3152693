/*
 * Little-endian stores and loads for the bridges' codecs, whatever the host's byte order
 * and alignment: byte by byte, floats and doubles through their IEEE 754 bits (memcpy, no
 * type punning). Each put returns the byte after the value written, so a packet is
 * written as a chain: p = le_put_u16(p, a); p = le_put_float(p, b); ...
 * Private to hal/src (not a public header).
 */
#ifndef HAL_LE_BYTES_H
#define HAL_LE_BYTES_H

#include <stdint.h>
#include <string.h>

/* The n (1..8) low bytes of v at p, least significant first. */
static inline uint8_t *le_put(uint8_t *p, uint64_t v, int n)
{
    for (int k = 0; k < n; k++)
        p[k] = (uint8_t)(v >> (8 * k));
    return p + n;
}

/* The n (1..8) bytes at p, least significant first. */
static inline uint64_t le_get(const uint8_t *p, int n)
{
    uint64_t v = 0;
    for (int k = 0; k < n; k++)
        v |= (uint64_t)p[k] << (8 * k);
    return v;
}

static inline uint8_t *le_put_u16(uint8_t *p, uint16_t v)
{
    return le_put(p, v, 2);
}

static inline uint8_t *le_put_u32(uint8_t *p, uint32_t v)
{
    return le_put(p, v, 4);
}

static inline uint8_t *le_put_u64(uint8_t *p, uint64_t v)
{
    return le_put(p, v, 8);
}

static inline uint16_t le_get_u16(const uint8_t *p)
{
    return (uint16_t)le_get(p, 2);
}

static inline uint32_t le_get_u32(const uint8_t *p)
{
    return (uint32_t)le_get(p, 4);
}

static inline uint64_t le_get_u64(const uint8_t *p)
{
    return le_get(p, 8);
}

static inline uint8_t *le_put_float(uint8_t *p, float x)
{
    uint32_t v;
    memcpy(&v, &x, sizeof v);
    return le_put(p, v, 4);
}

static inline float le_get_float(const uint8_t *p)
{
    const uint32_t v = le_get_u32(p);
    float x;
    memcpy(&x, &v, sizeof x);
    return x;
}

static inline uint8_t *le_put_double(uint8_t *p, double x)
{
    uint64_t v;
    memcpy(&v, &x, sizeof v);
    return le_put(p, v, 8);
}

static inline double le_get_double(const uint8_t *p)
{
    const uint64_t v = le_get(p, 8);
    double x;
    memcpy(&x, &v, sizeof x);
    return x;
}

#endif /* HAL_LE_BYTES_H */
