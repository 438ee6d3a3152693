/*
 * The flight battery: a LiPo pack of n cells in series with an open-circuit voltage curve,
 * an internal resistance and a capacity (ArduPilot's SIM_Battery idea), discharged by the
 * motors' electrical power. battery_capacity_ah = 0 is an ideal supply: the voltage stays
 * at the full pack's open-circuit value and nothing sags.
 *
 *   P_e  = P_shaft / eta,  P_shaft = sum_i d_i Omega_i^3    (drag torque times speed)
 *   V    = V_oc(soc) - I R,  I = P_e / V
 *        -> V = (V_oc + sqrt(V_oc^2 - 4 R P_e)) / 2         (the upper root)
 *   dQ/dt = I,  soc = soc_0 - Q / C
 *   V_oc(soc) = n v_cell(soc), v_cell from the LiPo table in battery.c (source there)
 *
 * The motors see the pack through their speed: a motor's speed at a given command scales
 * with its supply voltage (no-load speed = KV x V), so the vehicle multiplies every rotor
 * command by V / V_full, V_full = n v_cell(1) the voltage omega_max_rad_s is rated at.
 * When the power asked exceeds what the pack can deliver (V_oc^2 / (4 R)), it gives that
 * at V = V_oc / 2 and counts the step in overloads; an empty pack (soc 0) stays at the
 * table's 0 % voltage (0.001 V a cell: the source's curve collapses below 2 %) and is
 * flagged.
 */
#ifndef QS_BATTERY_H
#define QS_BATTERY_H

#include <stdbool.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"

typedef struct qs_battery {
    bool ideal;               /* capacity 0: ideal supply */
    qs_scalar cells;          /* n; 0 = no pack modelled (voltage and current stay 0) */
    qs_scalar capacity_c;     /* C = capacity_ah * 3600, coulomb */
    qs_scalar resistance_ohm; /* R */
    qs_scalar inv_efficiency; /* 1 / eta */
    qs_scalar v_full_v;       /* n v_cell(1) */
    /* derived at init, so the step divides only by V (for the current) */
    qs_scalar inv_capacity_1_c;   /* 1 / C, 0 for an ideal supply */
    qs_scalar half_conductance_s; /* 1 / (2 R), 0 when R = 0 */
    qs_scalar inv_v_full_1_v;     /* 1 / V_full, 0 with no cells */
    /* state */
    qs_scalar soc;       /* state of charge, 0..1 */
    qs_scalar soc_comp;  /* compensation of the soc sum (Kahan): a float soc would
                            otherwise lose most of a small step's charge to rounding */
    qs_scalar voltage_v; /* terminal voltage over the last step */
    qs_scalar current_a; /* current over the last step */
    uint32_t overloads;  /* steps at the pack's power limit (saturates) */
    bool empty;          /* soc reached 0 */
} qs_battery;

/* From validated p (battery_*, motor_efficiency). QS_ERR_ARG for NULL. */
qs_err qs_battery_init(qs_battery *b, const qs_params *p);

/* Draw shaft power shaft_w (W, >= 0; NaN or negative taken as 0) over dt_s (s, > 0, finite):
   the current and terminal voltage over the step (from the soc at its start) and the soc
   after it (explicit Euler, floored at 0). An ideal supply updates only the current, at
   V_full; with no cells nothing changes (voltage and current stay 0). */
void qs_battery_step(qs_battery *b, qs_scalar shaft_w, qs_scalar dt_s);

/* Open-circuit voltage of one cell at state of charge soc (clamped to [0, 1], NaN taken
   as 0), V: piecewise linear through the table's points, which it returns exactly. */
qs_scalar qs_battery_cell_ocv_v(qs_scalar soc);

/* V / V_full, the factor on the rotor commands: 1 for an ideal supply (or no cells). */
qs_scalar qs_battery_speed_scale(const qs_battery *b);

#endif /* QS_BATTERY_H */
