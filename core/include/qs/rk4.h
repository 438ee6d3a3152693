/*
 * Classic fixed-step Runge-Kutta 4 (inputs held constant over the step):
 *
 *   k1 = f(x), k2 = f(x + h/2 k1), k3 = f(x + h/2 k2), k4 = f(x + h k3)
 *   x <- x + h/6 (k1 + 2 (k2 + k3) + k4)
 *
 * Allocation-free: the stage buffers live in the caller-owned qs_rk4, sized for the
 * largest state of any model (QS_STATE_MAX, fixed at compile time). h/2 and h/6 are
 * precomputed by qs_rk4_init, so a step does no division.
 */
#ifndef QS_RK4_H
#define QS_RK4_H

#include <stddef.h>

#include "qs/error.h"
#include "qs/scalar.h"

/* Largest state of any model: rigid body 13 + 4 rotors. */
#define QS_STATE_MAX 17

/* dxdt = f(x, input); must not write x. */
typedef void (*qs_deriv_fn)(const void *model, const qs_scalar *x, const void *input,
                            qs_scalar *dxdt);

typedef struct qs_rk4 {
    qs_scalar h_s;       /* step */
    qs_scalar half_h_s;  /* h/2 */
    qs_scalar sixth_h_s; /* h/6 */
    qs_scalar k1[QS_STATE_MAX], k2[QS_STATE_MAX], k3[QS_STATE_MAX], k4[QS_STATE_MAX];
    qs_scalar xt[QS_STATE_MAX]; /* stage argument */
} qs_rk4;

/* Set the step h (s, finite, > 0). QS_ERR_NONFINITE / QS_ERR_NONPOSITIVE / QS_ERR_ARG. */
qs_err qs_rk4_init(qs_rk4 *ws, qs_scalar h_s);

/*
 * One step of n <= QS_STATE_MAX states, in place. Inline so that a model calling it with
 * its own f and constant n gets a specialised, fully inlined step.
 */
static inline void qs_rk4_step_inline(qs_rk4 *ws, qs_deriv_fn f, const void *model,
                                      const void *input, qs_scalar *x, size_t n)
{
    const qs_scalar h = ws->h_s, h2 = ws->half_h_s, h6 = ws->sixth_h_s;
    f(model, x, input, ws->k1);
    for (size_t i = 0; i < n; i++)
        ws->xt[i] = x[i] + h2 * ws->k1[i];
    f(model, ws->xt, input, ws->k2);
    for (size_t i = 0; i < n; i++)
        ws->xt[i] = x[i] + h2 * ws->k2[i];
    f(model, ws->xt, input, ws->k3);
    for (size_t i = 0; i < n; i++)
        ws->xt[i] = x[i] + h * ws->k3[i];
    f(model, ws->xt, input, ws->k4);
    for (size_t i = 0; i < n; i++)
        x[i] += h6 * (ws->k1[i] + QS_K(2.0) * (ws->k2[i] + ws->k3[i]) + ws->k4[i]);
}

/* The same step for any user model (not inlined). n <= QS_STATE_MAX. */
void qs_rk4_step(qs_rk4 *ws, qs_deriv_fn f, const void *model, const void *input, qs_scalar *x,
                 size_t n);

#endif /* QS_RK4_H */
