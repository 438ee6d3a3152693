#include "qs/vehicle.h"
#include "qs/names.h"

#include <string.h>

const char *const qs_model_names[QS_MODEL_COUNT] = { "paper" };

static const char *const paper_state_names[QS_PAPER_NX] = {
    "x", "vx", "y", "vy", "z", "vz", "phi", "dphi", "theta", "dtheta", "psi", "dpsi",
    "omega1", "omega2", "omega3", "omega4",
};

qs_err qs_model_by_name(const char *name, qs_model_id *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    const int i = qs_name_index(qs_model_names, QS_MODEL_COUNT, name);
    if (i < 0)
        return QS_ERR_UNKNOWN_NAME;
    *out = (qs_model_id)i;
    return QS_OK;
}

size_t qs_model_state_size(qs_model_id id)
{
    return id == QS_MODEL_PAPER ? QS_PAPER_NX : 0;
}

const char *qs_model_state_name(qs_model_id id, size_t i)
{
    if (id == QS_MODEL_PAPER && i < QS_PAPER_NX)
        return paper_state_names[i];
    return NULL;
}

size_t qs_model_rotor_index(qs_model_id id)
{
    (void)id;
    return QS_PAPER_OMEGA1;
}

qs_err qs_vehicle_init(qs_vehicle *v, qs_model_id id, const qs_params *p, const qs_frame *f,
                       qs_scalar dt_s)
{
    if (v == NULL || p == NULL || f == NULL)
        return QS_ERR_ARG;
    if (id != QS_MODEL_PAPER)
        return QS_ERR_UNKNOWN_NAME;
    memset(v, 0, sizeof *v);
    v->model = id;
    qs_err err = qs_rk4_init(&v->rk4, dt_s);
    if (err == QS_OK)
        err = qs_rotor_lag_init(&v->lag, p, dt_s);
    if (err == QS_OK)
        err = qs_paper_init(&v->m.paper, p, f);
    return err;
}

void qs_vehicle_step(qs_vehicle *v, const qs_scalar omega_cmd_rad_s[QS_ROTOR_COUNT])
{
    qs_paper_step(&v->m.paper, &v->lag, &v->rk4, v->x, omega_cmd_rad_s);
    v->steps++;
}
