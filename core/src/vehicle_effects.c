/*
 * The vehicle's effects with state of their own (qs/vehicle.h, qs_effects_class): the wind
 * and its turbulence (qs/wind.h) and the battery (qs/battery.h). In a file of its own so
 * that an image which does not name qs_vehicle_effects links none of it.
 */
#include "qs/vehicle.h"

#include <string.h>

static qs_err effects_init(qs_vehicle *v, const qs_params *p, qs_scalar dt_s, uint64_t seed)
{
    qs_err err = qs_wind_init(&v->wind, p, dt_s, seed);
    if (err == QS_OK)
        err = qs_battery_init(&v->battery, p);
    if (err != QS_OK)
        return err;
    v->sag = !v->battery.ideal && v->battery.cells > 0;
    v->fx_step = v->sag || v->wind.turbulent;
    /* The paper model flies in no air: its wind is not used. */
    if (v->model == QS_MODEL_RIGID)
        memcpy(v->m.rigid.wind_w_m_s, v->wind.wind_w_m_s, sizeof v->wind.wind_w_m_s);
    return QS_OK;
}

static void effects_after_step(qs_vehicle *v)
{
    if (v->sag)
        qs_battery_step(&v->battery, qs_vehicle_shaft_power_w(v), v->dt_s);
    if (v->wind.turbulent) {
        qs_wind_step(&v->wind);
        if (v->model == QS_MODEL_RIGID)
            memcpy(v->m.rigid.wind_w_m_s, v->wind.wind_w_m_s, sizeof v->wind.wind_w_m_s);
    }
}

const qs_effects_class qs_vehicle_effects = { effects_init, effects_after_step };
