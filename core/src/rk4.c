#include "qs/rk4.h"

qs_err qs_rk4_init(qs_rk4 *ws, qs_scalar h_s)
{
    if (ws == NULL)
        return QS_ERR_ARG;
    if (!qs_isfinite(h_s))
        return QS_ERR_NONFINITE;
    if (!(h_s > 0))
        return QS_ERR_NONPOSITIVE;
    *ws = (qs_rk4){ 0 };
    ws->h_s = h_s;
    ws->half_h_s = h_s * QS_K(0.5);
    ws->sixth_h_s = h_s / QS_K(6.0);
    return QS_OK;
}

void qs_rk4_step(const qs_rk4 *ws, qs_deriv_fn f, const void *model, const void *input,
                 qs_scalar *x, size_t n)
{
    if (n > QS_STATE_MAX)
        n = QS_STATE_MAX;
    qs_rk4_step_inline(ws, f, model, input, x, n);
}
