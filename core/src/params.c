#include "qs/params.h"

#include <string.h>

/* The envelope of each key (README "Reliability"): wide enough for a 5 g micro quad and a
   200 kg heavy-lift multirotor, narrow enough that nothing the models compute overflows.
   Stiffness within it (drag, damping, contact, inertia ratios) is the step-size check's. */
#define KEY(field, text, lo, hi) { #field, offsetof(qs_params, field), text, lo, hi }
const qs_param_key qs_param_keys[QS_PARAM_KEY_COUNT] = {
    KEY(mass_kg, "vehicle mass M", 0.005, 200.0),
    KEY(ixx_kg_m2, "principal moment of inertia about body x", 1e-7, 100.0),
    KEY(iyy_kg_m2, "principal moment of inertia about body y", 1e-7, 100.0),
    KEY(izz_kg_m2, "principal moment of inertia about body z", 1e-7, 100.0),
    KEY(arm_m, "rotor offset l along each body axis (paper eq. 4)", 0.005, 5.0),
    KEY(thrust_coeff_n_s2, "thrust factor b: T = b Omega^2", 1e-10, 0.1),
    KEY(drag_coeff_n_m_s2, "drag factor d: Q = d Omega^2", 0.0, 0.01),
    KEY(rotor_inertia_kg_m2, "polar moment of inertia Jr of one rotor", 0.0, 0.1),
    KEY(gravity_m_s2, "gravitational acceleration g", 0.0, 30.0),
    KEY(omega_max_rad_s, "rotor speed at full command", 1.0, 1e4),
    KEY(omega_idle_rad_s, "rotor speed of an armed motor at the smallest command", 0.0, 1e4),
    KEY(motor_tau_up_s, "motor lag time constant while speeding up (0 = ideal)", 0.0, 5.0),
    KEY(motor_tau_down_s, "motor lag time constant while slowing down (0 = ideal)", 0.0, 5.0),
    KEY(thrust_expo, "thrust curve e: thrust fraction (1-e) c + e c^2", 0.0, 1.0),
    KEY(ixy_kg_m2, "rigid: inertia tensor entry xy (0 = principal axes)", -100.0, 100.0),
    KEY(ixz_kg_m2, "rigid: inertia tensor entry xz", -100.0, 100.0),
    KEY(iyz_kg_m2, "rigid: inertia tensor entry yz", -100.0, 100.0),
    KEY(drag_lin_x_n_s_m, "rigid: linear drag along body x, F = -c v", 0.0, 1e4),
    KEY(drag_lin_y_n_s_m, "rigid: linear drag along body y", 0.0, 1e4),
    KEY(drag_lin_z_n_s_m, "rigid: linear drag along body z", 0.0, 1e4),
    KEY(damp_rot_x_n_m_s, "rigid: rotational damping about body x, tau = -c p", 0.0, 1000.0),
    KEY(damp_rot_y_n_m_s, "rigid: rotational damping about body y", 0.0, 1000.0),
    KEY(damp_rot_z_n_m_s, "rigid: rotational damping about body z", 0.0, 1000.0),
    KEY(gear_x_m, "rigid: landing-gear points at body x = +-gear_x", 0.001, 10.0),
    KEY(gear_y_m, "rigid: landing-gear points at body y = +-gear_y", 0.001, 10.0),
    KEY(gear_z_m, "rigid: landing-gear points this far below the centre of mass", 0.0, 10.0),
    KEY(ground_stiffness_n_m, "rigid: ground spring per gear point (0: from the mass)", 0.0, 1e7),
    KEY(ground_damping_n_s_m, "rigid: ground damper per gear point (0: from the mass)", 0.0, 1e6),
    KEY(ground_friction, "rigid: ground friction coefficient mu", 0.0, 5.0),
    KEY(gyro_bias_x_rad_s, "gyro bias, body x", -35.0, 35.0),
    KEY(gyro_bias_y_rad_s, "gyro bias, body y", -35.0, 35.0),
    KEY(gyro_bias_z_rad_s, "gyro bias, body z", -35.0, 35.0),
    KEY(gyro_noise_rad_s, "gyro white noise, standard deviation per sample", 0.0, 10.0),
    KEY(accel_bias_x_m_s2, "accelerometer bias, body x", -160.0, 160.0),
    KEY(accel_bias_y_m_s2, "accelerometer bias, body y", -160.0, 160.0),
    KEY(accel_bias_z_m_s2, "accelerometer bias, body z", -160.0, 160.0),
    KEY(accel_noise_m_s2, "accelerometer white noise, standard deviation per sample", 0.0, 100.0),
    KEY(baro_alt0_m, "altitude of z = 0 above mean sea level (ISA barometer)", -1000.0, 20000.0),
    KEY(baro_bias_pa, "barometer bias", -1e4, 1e4),
    KEY(baro_noise_pa, "barometer white noise, standard deviation per sample", 0.0, 1e4),
    KEY(rate_max_rad_s, "envelope: largest body rate |w| the step-size check holds", 0.1, 200.0),
    KEY(rotor_drag_n_s2_m, "rigid: rotor drag per rotor, in-plane F = -c Omega v_air", 0.0, 0.1),
    KEY(drag_quad_x_n_s2_m2, "rigid: quadratic body drag along body x, F = -c |v_air| v_air", 0.0, 100.0),
    KEY(drag_quad_y_n_s2_m2, "rigid: quadratic body drag along body y", 0.0, 100.0),
    KEY(drag_quad_z_n_s2_m2, "rigid: quadratic body drag along body z", 0.0, 100.0),
    KEY(wind_x_m_s, "rigid: mean wind (velocity of the air), world x", -50.0, 50.0),
    KEY(wind_y_m_s, "rigid: mean wind, world y", -50.0, 50.0),
    KEY(wind_z_m_s, "rigid: mean wind, world z (up)", -20.0, 20.0),
    KEY(turb_sigma_u_m_s, "rigid: Dryden turbulence intensity along the mean wind", 0.0, 20.0),
    KEY(turb_sigma_v_m_s, "rigid: Dryden turbulence intensity across it", 0.0, 20.0),
    KEY(turb_sigma_w_m_s, "rigid: Dryden turbulence intensity, vertical", 0.0, 20.0),
    KEY(turb_alt_m, "rigid: altitude of the turbulence scale lengths (MIL-F-8785C)", 0.0, 304.8),
    KEY(ground_effect_radius_m, "rigid: rotor radius for ground effect (0 = off)", 0.0, 2.0),
    KEY(gyro_range_rad_s, "gyro range, clipped per axis (0 = none)", 0.0, 200.0),
    KEY(accel_range_m_s2, "accelerometer range, clipped per axis (0 = none)", 0.0, 2000.0),
    KEY(gyro_noise_density_rad_s_rthz, "gyro white noise density", 0.0, 1.0),
    KEY(gyro_bias_walk_rad_s2_rthz, "gyro bias random walk", 0.0, 1.0),
    KEY(accel_noise_density_m_s2_rthz, "accelerometer white noise density", 0.0, 10.0),
    KEY(accel_bias_walk_m_s3_rthz, "accelerometer bias random walk", 0.0, 10.0),
    KEY(vib_accel_m_s2_per_rad2_s2, "accelerometer vibration per rotor, amplitude k Omega^2", 0.0, 1e-3),
    KEY(vib_gyro_rad_s_per_rad2_s2, "gyro vibration per rotor, amplitude k Omega^2", 0.0, 1e-4),
    KEY(imu_rate_hz, "IMU sample rate (0 = every physics step)", 0.0, 1e5),
    KEY(imu_decimation, "IMU samples averaged per output (0 or 1 = none)", 0.0, 64.0),
    KEY(mag_strength_t, "magnetometer: Earth field strength at home", 0.0, 1e-3),
    KEY(mag_declination_rad, "magnetometer: declination, east of true north", -3.1415927, 3.1415927),
    KEY(mag_inclination_rad, "magnetometer: inclination, below the horizontal", -1.5707964, 1.5707964),
    KEY(mag_bias_x_t, "magnetometer bias (hard iron), body x", -1e-3, 1e-3),
    KEY(mag_bias_y_t, "magnetometer bias, body y", -1e-3, 1e-3),
    KEY(mag_bias_z_t, "magnetometer bias, body z", -1e-3, 1e-3),
    KEY(mag_noise_t, "magnetometer white noise, standard deviation per sample", 0.0, 1e-3),
    KEY(gps_rate_hz, "GPS fixes per second (0 = every physics step)", 0.0, 100.0),
    KEY(gps_latency_s, "GPS latency: a fix is reported this long after it is taken", 0.0, 1.0),
    KEY(gps_pos_noise_m, "GPS horizontal position noise per axis, per fix", 0.0, 100.0),
    KEY(gps_alt_noise_m, "GPS vertical position noise, per fix", 0.0, 100.0),
    KEY(gps_vel_noise_m_s, "GPS velocity noise per axis, per fix", 0.0, 10.0),
    KEY(battery_cells, "battery: LiPo cells in series (0 = no voltage)", 0.0, 14.0),
    KEY(battery_capacity_ah, "battery: capacity (0 = ideal supply)", 0.0, 1000.0),
    KEY(battery_resistance_ohm, "battery: internal resistance of the pack", 0.0, 10.0),
    KEY(battery_soc, "battery: state of charge at t = 0", 0.0, 1.0),
    KEY(motor_efficiency, "battery: motor and ESC efficiency, shaft / electrical power", 0.0, 1.0),
#define ROTOR_KEYS(i, n)                                                                          \
    { "rotor" #n "_x_m", offsetof(qs_params, rotor_x_m[i]), "rotor " #n ": position x (forward)", \
      -5.0, 5.0 },                                                                                \
    { "rotor" #n "_y_m", offsetof(qs_params, rotor_y_m[i]), "rotor " #n ": position y (left)",    \
      -5.0, 5.0 },                                                                                \
    { "rotor" #n "_z_m", offsetof(qs_params, rotor_z_m[i]),                                       \
      "rotor " #n ": hub height above the centre of mass", -5.0, 5.0 },                           \
    { "rotor" #n "_spin", offsetof(qs_params, rotor_spin[i]),                                     \
      "rotor " #n ": +1 counter-clockwise from above, -1 clockwise", -1.0, 1.0 },                 \
    { "rotor" #n "_thrust_coeff_n_s2", offsetof(qs_params, rotor_thrust_coeff_n_s2[i]),           \
      "rotor " #n ": thrust factor b_i", 1e-10, 0.1 },                                            \
    { "rotor" #n "_drag_coeff_n_m_s2", offsetof(qs_params, rotor_drag_coeff_n_m_s2[i]),           \
      "rotor " #n ": drag factor d_i", 0.0, 0.01 },                                               \
    { "rotor" #n "_inertia_kg_m2", offsetof(qs_params, rotor_inertia_i_kg_m2[i]),                 \
      "rotor " #n ": polar moment of inertia J_i (rigid model)", 0.0, 0.1 }
    ROTOR_KEYS(0, 1),
    ROTOR_KEYS(1, 2),
    ROTOR_KEYS(2, 3),
    ROTOR_KEYS(3, 4),
#undef ROTOR_KEYS
};
#undef KEY

qs_scalar *qs_params_field(qs_params *p, size_t k)
{
    return (qs_scalar *)(void *)((char *)p + qs_param_keys[k].offset);
}

qs_scalar qs_params_get(const qs_params *p, size_t k)
{
    return *(const qs_scalar *)(const void *)((const char *)p + qs_param_keys[k].offset);
}

int qs_params_key_index(const char *name)
{
    for (size_t k = 0; k < QS_PARAM_KEY_COUNT; k++) {
        if (strcmp(qs_param_keys[k].name, name) == 0)
            return (int)k;
    }
    return -1;
}

/* Record a problem; the entry (NULL when rep is NULL or full) for its details. */
static qs_param_problem *report(qs_params_report *rep, qs_err code, const char *key, bool warning)
{
    if (rep == NULL)
        return NULL;
    if (!warning)
        rep->errors++;
    if (rep->count == QS_PARAMS_MAX_PROBLEMS)
        return NULL;
    qs_param_problem *it = &rep->items[rep->count++];
    *it = (qs_param_problem){ .code = code, .key = key, .warning = warning };
    return it;
}

static void report_value(qs_params_report *rep, qs_err code, const char *key, double value,
                         double min, double max)
{
    qs_param_problem *it = report(rep, code, key, false);
    if (it != NULL) {
        it->value = value;
        it->min = min;
        it->max = max;
    }
}

/* The name of rotor i's spin key. */
static const char *spin_key(int i)
{
    static const char *const names[QS_PARAM_ROTORS] = { "rotor1_spin", "rotor2_spin",
                                                        "rotor3_spin", "rotor4_spin" };
    return names[i];
}

/* Standard gravity: the thrust-to-weight envelope does not depend on the set's own g. */
#define STANDARD_G_M_S2 9.80665

qs_err qs_params_validate(const qs_params *p, bool strict, qs_params_report *rep)
{
    if (p == NULL)
        return QS_ERR_ARG;
    if (rep != NULL)
        memset(rep, 0, sizeof *rep);

    qs_err first = QS_OK;
    bool all_in = true;
    for (size_t k = 0; k < QS_PARAM_KEY_COUNT; k++) {
        const qs_param_key *key = &qs_param_keys[k];
        const qs_scalar v = qs_params_get(p, k);
        /* The bounds as the build's scalar holds them: a bound written in a file passes. */
        const qs_scalar lo = (qs_scalar)key->min, hi = (qs_scalar)key->max;
        qs_err code = QS_OK;
        if (!qs_isfinite(v))
            code = QS_ERR_NONFINITE;
        else if (key->offset == offsetof(qs_params, thrust_expo) && !(v >= lo && v <= hi))
            code = QS_ERR_EXPO_RANGE;
        else if (key->min > 0 && !(v > 0))
            code = QS_ERR_NONPOSITIVE;
        else if (key->min == 0 && v < 0)
            code = QS_ERR_NEGATIVE;
        else if (!(v >= lo && v <= hi))
            code = QS_ERR_RANGE;
        if (code != QS_OK) {
            report_value(rep, code, key->name, (double)v, key->min, key->max);
            if (first == QS_OK)
                first = code;
            all_in = false;
        }
    }
    /* The cross-field rules assume every value inside its envelope (no overflow below). */
    if (!all_in)
        return first;

    /* A rotor turns one way or the other. */
    for (int i = 0; i < QS_PARAM_ROTORS; i++) {
        if (p->rotor_spin[i] != QS_K(1.0) && p->rotor_spin[i] != QS_K(-1.0)) {
            (void)report(rep, QS_ERR_SPIN, spin_key(i), false);
            if (first == QS_OK)
                first = QS_ERR_SPIN;
        }
    }
    /* Counts are whole numbers. */
    const struct { qs_scalar v; const char *key; } whole[] = {
        { p->battery_cells, "battery_cells" }, { p->imu_decimation, "imu_decimation" } };
    for (size_t i = 0; i < sizeof whole / sizeof whole[0]; i++) {
        if (whole[i].v != (qs_scalar)(int)whole[i].v) {
            (void)report(rep, QS_ERR_NOT_WHOLE, whole[i].key, false);
            if (first == QS_OK)
                first = QS_ERR_NOT_WHOLE;
        }
    }
    /* What an effect that is on needs: the turbulence its scale lengths' altitude (the
       MIL-F-8785C forms hold from 0.5 m), a pack its cells and an efficiency. */
    const bool turbulent = p->turb_sigma_u_m_s > 0 || p->turb_sigma_v_m_s > 0 ||
                           p->turb_sigma_w_m_s > 0;
    if (turbulent && p->turb_alt_m < QS_K(0.5)) {
        report_value(rep, QS_ERR_RANGE, "turb_alt_m", (double)p->turb_alt_m, 0.5, 304.8);
        if (first == QS_OK)
            first = QS_ERR_RANGE;
    }
    if (p->battery_capacity_ah > 0 && !(p->battery_cells > 0)) {
        (void)report(rep, QS_ERR_NONPOSITIVE, "battery_cells", false);
        if (first == QS_OK)
            first = QS_ERR_NONPOSITIVE;
    }
    if (p->battery_cells > 0 && !(p->motor_efficiency > 0)) {
        (void)report(rep, QS_ERR_NONPOSITIVE, "motor_efficiency", false);
        if (first == QS_OK)
            first = QS_ERR_NONPOSITIVE;
    }
    /* The GPS holds the fixes still in flight (qs/sensors.h): latency x rate of them. */
    if (p->gps_rate_hz > 0 && (double)p->gps_latency_s * (double)p->gps_rate_hz > QS_GPS_MAX_IN_FLIGHT) {
        report_value(rep, QS_ERR_RANGE, "gps_latency_s", (double)p->gps_latency_s, 0.0,
                     QS_GPS_MAX_IN_FLIGHT / (double)p->gps_rate_hz);
        if (first == QS_OK)
            first = QS_ERR_RANGE;
    }
    if (p->omega_idle_rad_s >= p->omega_max_rad_s) {
        (void)report(rep, QS_ERR_IDLE_GE_MAX, "omega_idle_rad_s", false);
        if (first == QS_OK)
            first = QS_ERR_IDLE_GE_MAX;
    }
    /* The inertia tensor must be positive definite: leading minors > 0 (Sylvester). */
    const qs_scalar ixy = p->ixy_kg_m2, ixz = p->ixz_kg_m2, iyz = p->iyz_kg_m2;
    const qs_scalar m2 = p->ixx_kg_m2 * p->iyy_kg_m2 - ixy * ixy;
    const qs_scalar m3 = p->ixx_kg_m2 * (p->iyy_kg_m2 * p->izz_kg_m2 - iyz * iyz) -
                         ixy * (ixy * p->izz_kg_m2 - iyz * ixz) +
                         ixz * (ixy * iyz - p->iyy_kg_m2 * ixz);
    if ((ixy != 0 || ixz != 0 || iyz != 0) && !(m2 > 0 && m3 > 0)) {
        (void)report(rep, QS_ERR_INERTIA_TENSOR, ixy != 0 ? "ixy_kg_m2" : ixz != 0 ? "ixz_kg_m2" : "iyz_kg_m2",
               false);
        if (first == QS_OK)
            first = QS_ERR_INERTIA_TENSOR;
    }
    /* The body's yaw inertia includes each rotor's own polar moment (and more): the paper
       model's four equal rotors, and the table's. */
    double j_sum = 0;
    for (int i = 0; i < QS_PARAM_ROTORS; i++)
        j_sum += (double)p->rotor_inertia_i_kg_m2[i];
    if ((double)p->rotor_inertia_kg_m2 * 4.0 > (double)p->izz_kg_m2 ||
        j_sum > (double)p->izz_kg_m2) {
        (void)report(rep, QS_ERR_ROTOR_INERTIA,
                     (double)p->rotor_inertia_kg_m2 * 4.0 > (double)p->izz_kg_m2
                         ? "rotor_inertia_kg_m2" : "rotor4_inertia_kg_m2", false);
        if (first == QS_OK)
            first = QS_ERR_ROTOR_INERTIA;
    }
    double b_sum = 0;
    for (int i = 0; i < QS_PARAM_ROTORS; i++)
        b_sum += (double)p->rotor_thrust_coeff_n_s2[i];
    const double w2 = (double)p->omega_max_rad_s * (double)p->omega_max_rad_s;
    const double tw = b_sum * w2 / ((double)p->mass_kg * STANDARD_G_M_S2);
    if (tw > QS_PARAMS_MAX_THRUST_TO_WEIGHT) {
        report_value(rep, QS_ERR_THRUST_TO_WEIGHT, "thrust_coeff_n_s2", tw, 0.0,
                     QS_PARAMS_MAX_THRUST_TO_WEIGHT);
        if (first == QS_OK)
            first = QS_ERR_THRUST_TO_WEIGHT;
    }
    /* A rigid body's principal moments obey I_a <= I_b + I_c. */
    const qs_scalar ix = p->ixx_kg_m2, iy = p->iyy_kg_m2, iz = p->izz_kg_m2;
    const char *bad = NULL;
    if (ix > iy + iz)
        bad = "ixx_kg_m2";
    else if (iy > ix + iz)
        bad = "iyy_kg_m2";
    else if (iz > ix + iy)
        bad = "izz_kg_m2";
    if (bad != NULL) {
        (void)report(rep, QS_ERR_INERTIA_TRIANGLE, bad, !strict);
        if (strict && first == QS_OK)
            first = QS_ERR_INERTIA_TRIANGLE;
    }
    /* Allowed (a vehicle may be too heavy to fly), but said. */
    if (b_sum * w2 < (double)p->mass_kg * (double)p->gravity_m_s2)
        (void)report(rep, QS_ERR_TRIM, "omega_max_rad_s", true);
    return first;
}

qs_scalar qs_params_hover_omega_rad_s(const qs_params *p)
{
    return qs_sqrt(p->mass_kg * p->gravity_m_s2 / (QS_K(4.0) * p->thrust_coeff_n_s2));
}

qs_scalar qs_params_thrust_to_weight(const qs_params *p)
{
    qs_scalar b_sum = 0;
    for (int i = 0; i < QS_PARAM_ROTORS; i++)
        b_sum += p->rotor_thrust_coeff_n_s2[i];
    return b_sum * p->omega_max_rad_s * p->omega_max_rad_s / (p->mass_kg * p->gravity_m_s2);
}

void qs_params_apply_shorthand(qs_params *p, bool arm, bool thrust, bool drag, bool inertia)
{
    for (int i = 0; i < QS_PARAM_ROTORS; i++) {
        if (arm) {
            const qs_scalar x = p->rotor_x_m[i], y = p->rotor_y_m[i];
            p->rotor_x_m[i] = x > 0 ? p->arm_m : x < 0 ? -p->arm_m : QS_K(0.0);
            p->rotor_y_m[i] = y > 0 ? p->arm_m : y < 0 ? -p->arm_m : QS_K(0.0);
        }
        if (thrust)
            p->rotor_thrust_coeff_n_s2[i] = p->thrust_coeff_n_s2;
        if (drag)
            p->rotor_drag_coeff_n_m_s2[i] = p->drag_coeff_n_m_s2;
        if (inertia)
            p->rotor_inertia_i_kg_m2[i] = p->rotor_inertia_kg_m2;
    }
}

void qs_euler_terms_init(const qs_params *p, qs_euler_terms *t)
{
    const qs_scalar ix = p->ixx_kg_m2, iy = p->iyy_kg_m2, iz = p->izz_kg_m2;
    t->inv_ix = QS_K(1.0) / ix;
    t->inv_iy = QS_K(1.0) / iy;
    t->inv_iz = QS_K(1.0) / iz;
    t->kx = (iy - iz) / ix;
    t->ky = (iz - ix) / iy;
    t->kz = (ix - iy) / iz;
}
