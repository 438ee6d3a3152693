/*
 * Classic fixed-step Runge-Kutta 4 (inputs held constant over the step):
 *
 *   k1 = f(x), k2 = f(x + h/2 k1), k3 = f(x + h/2 k2), k4 = f(x + h k3)
 *   x <- x + h/6 ((k1 + 2 k2 + 2 k3) + k4)     (summed in this order, stage by stage)
 *
 * Allocation-free. The stage values (three arrays: acc keeps k1 + 2 k2 + 2 k3 as the stages
 * go, k the current stage, xt its argument) are locals of the step, of fixed size
 * (QS_STATE_MAX, or the model's own state size): they are dead between steps, so keeping
 * them in qs_rk4 (the style guide's default) would only add 3 n scalars to every vehicle's
 * static RAM, the scarcer budget on a flight controller; the stack they take is bounded
 * and measured with the step's (README, footprint). h/2 and h/6 are precomputed by
 * qs_rk4_init, so a step does no division.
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
} qs_rk4;

/* Set the step h (s, finite, > 0). QS_ERR_NONFINITE / QS_ERR_NONPOSITIVE / QS_ERR_ARG. */
qs_err qs_rk4_init(qs_rk4 *ws, qs_scalar h_s);

/*
 * The stage bookkeeping, shared by the generic step and the models' own steps (which
 * compute k their own way but combine stages identically):
 *   qs_rk4_first: acc = k1,        xt = x + h/2 k1
 *   qs_rk4_next:  acc += 2 k,      xt = x + c k   (after k2 with c = h/2, after k3 with c = h)
 *   qs_rk4_last:  x += h/6 (acc + k4); returns the sum of |new x| (for the divergence
 *                 guard of qs/vehicle.h: NaN and infinities propagate through it, and
 *                 absolute values cannot cancel)
 * The arrays are distinct (restrict), which lets the compiler keep values in registers.
 * unroll (a constant at every call): true unrolls the loop in full even at -O2 (the
 * firmware builds), for a model's specialised step with constant n, where a rolled loop's
 * counter and address arithmetic cost as much as the sums; false keeps it rolled (compact,
 * any n).
 */
#define QS_UNROLL_STATES_ QS_UNROLL(17)
#define QS_RK4_LOOP_(unroll, body)                 \
    do {                                           \
        if (unroll) {                              \
            QS_UNROLL_STATES_                      \
            for (size_t i = 0; i < n; i++) body    \
        } else {                                   \
            for (size_t i = 0; i < n; i++) body    \
        }                                          \
    } while (0)

static inline void qs_rk4_first(qs_scalar *restrict acc, qs_scalar *restrict xt,
                                const qs_scalar *restrict x, const qs_scalar *restrict k,
                                qs_scalar half_h, size_t n, bool unroll)
{
    QS_RK4_LOOP_(unroll, { acc[i] = k[i]; xt[i] = x[i] + half_h * k[i]; });
}

static inline void qs_rk4_next(qs_scalar *restrict acc, qs_scalar *restrict xt,
                               const qs_scalar *restrict x, const qs_scalar *restrict k,
                               qs_scalar c, size_t n, bool unroll)
{
    QS_RK4_LOOP_(unroll, { acc[i] += QS_K(2.0) * k[i]; xt[i] = x[i] + c * k[i]; });
}

static inline qs_scalar qs_rk4_last(qs_scalar *restrict x, const qs_scalar *restrict acc,
                                    const qs_scalar *restrict k, qs_scalar sixth_h, size_t n,
                                    bool unroll)
{
    /* Summed while the values are in registers: the guard then costs n additions. */
    qs_scalar sum = 0;
    QS_RK4_LOOP_(unroll, {
        x[i] += sixth_h * (acc[i] + k[i]);
        sum += qs_abs(x[i]);
    });
    return sum;
}

/*
 * One step of n <= QS_STATE_MAX states, in place. Inline so that a model calling it with
 * its own f and constant n gets a specialised, fully inlined step.
 */
static inline void qs_rk4_step_inline(const qs_rk4 *ws, qs_deriv_fn f, const void *model,
                                      const void *input, qs_scalar *x, size_t n)
{
    const qs_scalar h = ws->h_s, h2 = ws->half_h_s;
    qs_scalar acc[QS_STATE_MAX], k[QS_STATE_MAX], xt[QS_STATE_MAX];
    f(model, x, input, k);
    qs_rk4_first(acc, xt, x, k, h2, n, false);
    f(model, xt, input, k);
    qs_rk4_next(acc, xt, x, k, h2, n, false);
    f(model, xt, input, k);
    qs_rk4_next(acc, xt, x, k, h, n, false);
    f(model, xt, input, k);
    (void)qs_rk4_last(x, acc, k, ws->sixth_h_s, n, false);
}

/* The same step for any user model (not inlined). n <= QS_STATE_MAX. */
void qs_rk4_step(const qs_rk4 *ws, qs_deriv_fn f, const void *model, const void *input,
                 qs_scalar *x, size_t n);

#endif /* QS_RK4_H */
