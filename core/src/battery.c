#include "qs/battery.h"

#include <stddef.h>

/*
 * The LiPo cell's resting (open-circuit) voltage against state of charge, from ArduPilot's
 * SITL battery: repository ArduPilot/ardupilot (read from the mirror skybrush-io/ardupilot),
 * libraries/SITL/SIM_Battery.cpp, soc_table[], commit
 * 6a8c9b91f2abf3038d2bcbda8ecfcb1c578efbef (master, 2025-09-04). Only its numbers are
 * taken. The source lists {volt_per_cell, soc_pct} from 100 % down; here each soc_pct is
 * divided by 100 (a decimal shift, exact as written) and the rows run upwards. One row is
 * added, soc 0 -> 0.001 V: the source's lowest row is 0.001 % -> 0.001 V and below it the
 * source returns a small non-zero constant, so the curve stays flat there.
 *
 * A row is one segment: its lower point and the slope to the next point, the slope a
 * constant expression the compiler folds (no division at run time). Evaluating at a row's
 * soc adds 0 * slope, so every point of the table comes back exactly.
 */
typedef struct ocv_row {
    qs_scalar soc;
    qs_scalar v;
    qs_scalar dv_dsoc; /* V per unit soc, to the next row */
} ocv_row;

/* One segment a line, to read against the source. */
/* clang-format off */
#define SEG(s0, v0, s1, v1) { QS_K(s0), QS_K(v0), QS_K(((v1) - (v0)) / ((s1) - (s0))) }

static const ocv_row ocv_table[] = {
    SEG(0.0, 0.001, 0.00001, 0.001),
    SEG(0.00001, 0.001, 0.0001, 0.01),
    SEG(0.0001, 0.01, 0.002, 0.3),
    SEG(0.002, 0.3, 0.004, 0.6),
    SEG(0.004, 0.6, 0.006, 1.0),
    SEG(0.006, 1.0, 0.007, 1.3),
    SEG(0.007, 1.3, 0.008, 1.6),
    SEG(0.008, 1.6, 0.009, 1.9),
    SEG(0.009, 1.9, 0.010, 2.1),
    SEG(0.010, 2.1, 0.011, 2.3),
    SEG(0.011, 2.3, 0.012, 2.5),
    SEG(0.012, 2.5, 0.013, 2.7),
    SEG(0.013, 2.7, 0.015, 2.8),
    SEG(0.015, 2.8, 0.020, 2.977),
    SEG(0.020, 2.977, 0.0385, 3.091),
    SEG(0.0385, 3.091, 0.0769, 3.165),
    SEG(0.0769, 3.165, 0.1154, 3.218),
    SEG(0.1154, 3.218, 0.1538, 3.296),
    SEG(0.1538, 3.296, 0.1923, 3.379),
    SEG(0.1923, 3.379, 0.2308, 3.462),
    SEG(0.2308, 3.462, 0.2692, 3.503),
    SEG(0.2692, 3.503, 0.3077, 3.543),
    SEG(0.3077, 3.543, 0.3462, 3.588),
    SEG(0.3462, 3.588, 0.3846, 3.636),
    SEG(0.3846, 3.636, 0.4231, 3.679),
    SEG(0.4231, 3.679, 0.4615, 3.715),
    SEG(0.4615, 3.715, 0.50, 3.742),
    SEG(0.50, 3.742, 0.5385, 3.783),
    SEG(0.5385, 3.783, 0.5769, 3.801),
    SEG(0.5769, 3.801, 0.6154, 3.833),
    SEG(0.6154, 3.833, 0.6538, 3.854),
    SEG(0.6538, 3.854, 0.6923, 3.887),
    SEG(0.6923, 3.887, 0.7308, 3.908),
    SEG(0.7308, 3.908, 0.7692, 3.943),
    SEG(0.7692, 3.943, 0.8077, 3.987),
    SEG(0.8077, 3.987, 0.8462, 4.039),
    SEG(0.8462, 4.039, 0.8846, 4.071),
    SEG(0.8846, 4.071, 0.9231, 4.085),
    SEG(0.9231, 4.085, 0.9615, 4.112),
    SEG(0.9615, 4.112, 1.0, 4.173),
};
/* clang-format on */
#define OCV_ROWS (sizeof ocv_table / sizeof ocv_table[0])
/* The full cell: the table's last point, the end of its last segment. */
#define OCV_FULL_V QS_K(4.173)

qs_scalar qs_battery_cell_ocv_v(qs_scalar soc)
{
    if (!(soc > 0)) /* NaN too */
        soc = 0;
    if (soc >= 1)
        return OCV_FULL_V;
    /* Binary search for the last row at or below soc: row 0 is at 0 <= soc. */
    size_t lo = 0, hi = OCV_ROWS;
    while (hi - lo > 1) {
        const size_t mid = lo + (hi - lo) / 2;
        if (ocv_table[mid].soc <= soc)
            lo = mid;
        else
            hi = mid;
    }
    return ocv_table[lo].v + (soc - ocv_table[lo].soc) * ocv_table[lo].dv_dsoc;
}

qs_err qs_battery_init(qs_battery *b, const qs_params *p)
{
    if (b == NULL || p == NULL)
        return QS_ERR_ARG;
    b->ideal = !(p->battery_capacity_ah > 0);
    b->cells = p->battery_cells;
    b->capacity_c = p->battery_capacity_ah * QS_K(3600.0);
    b->resistance_ohm = p->battery_resistance_ohm;
    b->inv_efficiency = p->motor_efficiency > 0 ? QS_K(1.0) / p->motor_efficiency : QS_K(0.0);
    b->v_full_v = b->cells * OCV_FULL_V;
    b->inv_capacity_1_c = b->ideal ? QS_K(0.0) : QS_K(1.0) / b->capacity_c;
    b->half_conductance_s = b->resistance_ohm > 0 ? QS_K(0.5) / b->resistance_ohm : QS_K(0.0);
    b->inv_v_full_1_v = b->v_full_v > 0 ? QS_K(1.0) / b->v_full_v : QS_K(0.0);
    qs_scalar soc = p->battery_soc;
    if (!(soc > 0))
        soc = 0;
    if (soc > 1)
        soc = 1;
    b->soc = soc;
    b->soc_comp = 0;
    b->voltage_v = b->ideal ? b->v_full_v : b->cells * qs_battery_cell_ocv_v(soc);
    b->current_a = 0;
    b->overloads = 0;
    b->empty = !b->ideal && !(soc > 0);
    return QS_OK;
}

void qs_battery_step(qs_battery *b, qs_scalar shaft_w, qs_scalar dt_s)
{
    if (!(b->cells > 0))
        return; /* no pack: voltage and current stay 0 from init */
    /* One unsigned compare keeps [+0, +inf] and sends NaN and every negative value to 0. */
    const qs_scalar shaft =
        qs_scalar_to_bits(shaft_w) <= qs_scalar_to_bits((qs_scalar)INFINITY) ? shaft_w : QS_K(0.0);
    const qs_scalar p_w = shaft * b->inv_efficiency;
    if (b->ideal) {
        b->current_a = p_w * b->inv_v_full_1_v;
        return;
    }
    const qs_scalar v_oc = b->cells * qs_battery_cell_ocv_v(b->soc);
    qs_scalar v, i;
    if (!(b->half_conductance_s > 0)) {
        v = v_oc;
        i = p_w / v;
    } else {
        /* V^2 - V_oc V + R P = 0. An infinite P makes disc -inf, hence the limit. */
        const qs_scalar disc = v_oc * v_oc - QS_K(4.0) * b->resistance_ohm * p_w;
        if (disc >= 0) {
            v = QS_K(0.5) * (v_oc + qs_sqrt(disc));
            i = p_w / v;
        } else {
            /* The most the pack gives, V_oc^2 / (4 R), at the matched load. */
            v = QS_K(0.5) * v_oc;
            i = v_oc * b->half_conductance_s;
            if (b->overloads < UINT32_MAX)
                b->overloads++;
        }
    }
    b->voltage_v = v;
    b->current_a = i;
    /* soc -= I dt / C, compensated (Kahan): the step's decrement can be a few ulps of soc. */
    const qs_scalar y = -(i * dt_s * b->inv_capacity_1_c) - b->soc_comp;
    const qs_scalar t = b->soc + y;
    if (t > 0) {
        b->soc_comp = (t - b->soc) - y;
        b->soc = t;
    } else {
        b->soc = 0;
        b->soc_comp = 0;
        b->empty = true;
    }
}

qs_scalar qs_battery_speed_scale(const qs_battery *b)
{
    if (b->ideal || !(b->cells > 0))
        return QS_K(1.0);
    return b->voltage_v * b->inv_v_full_1_v;
}
