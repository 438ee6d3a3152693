/*
 * sin and cos of the scalar layer (included by qs/scalar.h; do not include directly).
 * TEMPORARY: forwards to libm until the own implementation lands (same contract).
 */
#ifndef QS_TRIG_H
#define QS_TRIG_H

static inline void qs_sincos(qs_scalar x, qs_scalar *sin_out, qs_scalar *cos_out)
{
#if QS_SCALAR_FLOAT
    *sin_out = sinf(x);
    *cos_out = cosf(x);
#else
    *sin_out = sin(x);
    *cos_out = cos(x);
#endif
}

static inline qs_scalar qs_sin(qs_scalar x)
{
    qs_scalar s, c;
    qs_sincos(x, &s, &c);
    return s;
}

static inline qs_scalar qs_cos(qs_scalar x)
{
    qs_scalar s, c;
    qs_sincos(x, &s, &c);
    return c;
}

#endif /* QS_TRIG_H */
