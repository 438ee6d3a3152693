/* Parameters: the paper preset's values, every validation rule, derived figures. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qs/params.h"
#include "qs_test.h"

static qs_params base(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("paper-table1", &p), QS_OK);
    return p;
}

/* Set key to v, validate, expect code for that key. */
static void expect(const char *key, double v, qs_err code, bool strict)
{
    qs_params p = base();
    int k = qs_params_key_index(key);
    QS_CHECK(k >= 0);
    *qs_params_field(&p, (size_t)k) = (qs_scalar)v;
    qs_params_report rep;
    qs_err got = qs_params_validate(&p, strict, &rep);
    QS_CHECK_INT(got, code);
    bool named = false;
    for (size_t i = 0; i < rep.count; i++)
        named |= rep.items[i].code == code && !rep.items[i].warning;
    QS_CHECK(named);
}

static void test_preset_values(void)
{
    qs_params p = base();
    /* Table 1 in SI units (paper-notes) plus the issue's motor. */
    QS_CHECK(p.mass_kg == QS_K(1.0137));
    QS_CHECK(p.arm_m == QS_K(0.209275));
    QS_CHECK(p.thrust_coeff_n_s2 == QS_K(3.788e-6));
    QS_CHECK(p.ixx_kg_m2 == QS_K(0.034) && p.iyy_kg_m2 == QS_K(0.035) && p.izz_kg_m2 == QS_K(3.086));
    QS_CHECK(p.rotor_inertia_kg_m2 == QS_K(1.62e-4));
    QS_CHECK(p.drag_coeff_n_m_s2 == QS_K(9.09e-8));
    QS_CHECK(p.gravity_m_s2 == QS_K(9.80665));
    QS_CHECK(p.omega_max_rad_s == QS_K(1145.0) && p.omega_idle_rad_s == QS_K(100.0));
    QS_CHECK(p.motor_tau_up_s == QS_K(0.0125) && p.motor_tau_down_s == QS_K(0.025));
    QS_CHECK(p.thrust_expo == QS_K(1.0));
    qs_params q = p;
    QS_CHECK_INT(qs_params_preset("no-such", &q), QS_ERR_UNKNOWN_NAME);
    QS_CHECK(q.mass_kg == p.mass_kg);
    QS_CHECK_STREQ(qs_param_preset_names[0], "paper-table1");
    QS_CHECK_STREQ(qs_param_preset_names[1], "x500");
    QS_CHECK_STREQ(qs_param_preset_names[2], "iris");
    QS_CHECK_STREQ(qs_param_preset_names[3], "crazyflie");
    QS_CHECK_STREQ(qs_param_preset_names[4], "quad-5inch");
    QS_CHECK(qs_param_preset_names[5] == NULL);
    /* Every vehicle preset is valid, strictly (the inertia triangle holds): only the
       paper's set breaks it. */
    for (int k = 1; qs_param_preset_names[k] != NULL; k++) {
        qs_params v;
        qs_params_report rep;
        QS_CHECK_INT(qs_params_preset(qs_param_preset_names[k], &v), QS_OK);
        QS_CHECK_INT(qs_params_validate(&v, true, &rep), QS_OK);
        QS_CHECK_INT(rep.count, 0);
    }
}

static void test_validation(void)
{
    /* The paper preset: Iz = 3.086 > Ix + Iy = 0.069 -> a warning, an error when strict. */
    qs_params p = base();
    qs_params_report rep;
    QS_CHECK_INT(qs_params_validate(&p, false, &rep), QS_OK);
    QS_CHECK_INT(rep.count, 1);
    QS_CHECK(rep.items[0].warning);
    QS_CHECK_INT(rep.items[0].code, QS_ERR_INERTIA_TRIANGLE);
    QS_CHECK_STREQ(rep.items[0].key, "izz_kg_m2");
    QS_CHECK_INT(qs_params_validate(&p, true, &rep), QS_ERR_INERTIA_TRIANGLE);
    QS_CHECK_INT(rep.errors, 1);

    const char *positive[] = { "mass_kg", "ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2", "arm_m",
                               "thrust_coeff_n_s2" };
    for (int i = 0; i < 6; i++) {
        expect(positive[i], 0.0, QS_ERR_NONPOSITIVE, false);
        expect(positive[i], -1.0, QS_ERR_NONPOSITIVE, false);
    }
    const char *nonneg[] = { "drag_coeff_n_m_s2", "rotor_inertia_kg_m2", "motor_tau_up_s",
                             "motor_tau_down_s", "omega_idle_rad_s", "gravity_m_s2" };
    for (int i = 0; i < 6; i++)
        expect(nonneg[i], -1e-9, QS_ERR_NEGATIVE, false);
    for (size_t k = 0; k < QS_PARAM_KEY_COUNT; k++) {
        expect(qs_param_keys[k].name, (double)NAN, QS_ERR_NONFINITE, false);
        expect(qs_param_keys[k].name, (double)INFINITY, QS_ERR_NONFINITE, false);
    }
    expect("omega_idle_rad_s", 1145.0, QS_ERR_IDLE_GE_MAX, false);
    expect("omega_max_rad_s", 50.0, QS_ERR_IDLE_GE_MAX, false);
    expect("thrust_expo", 1.5, QS_ERR_EXPO_RANGE, false);
    expect("thrust_expo", -0.1, QS_ERR_EXPO_RANGE, false);
    expect("ixx_kg_m2", 10.0, QS_ERR_INERTIA_TRIANGLE, true);

    /* Rigid-body keys: sign rules. */
    const char *pos2[] = { "gear_x_m", "gear_y_m" };
    for (int i = 0; i < 2; i++)
        expect(pos2[i], 0.0, QS_ERR_NONPOSITIVE, false);
    const char *nonneg2[] = { "drag_lin_x_n_s_m", "drag_lin_y_n_s_m", "drag_lin_z_n_s_m",
                              "damp_rot_x_n_m_s", "damp_rot_y_n_m_s", "damp_rot_z_n_m_s",
                              "gear_z_m", "ground_stiffness_n_m", "ground_damping_n_s_m",
                              "ground_friction", "gyro_noise_rad_s", "accel_noise_m_s2",
                              "baro_noise_pa" };
    for (int i = 0; i < 13; i++)
        expect(nonneg2[i], -1e-9, QS_ERR_NEGATIVE, false);
    /* Biases, products of inertia and the baro altitude may be negative. */
    const char *any[] = { "gyro_bias_x_rad_s", "accel_bias_z_m_s2", "baro_bias_pa", "baro_alt0_m",
                          "ixy_kg_m2" };
    for (int i = 0; i < 5; i++) {
        p = base();
        *qs_params_field(&p, (size_t)qs_params_key_index(any[i])) = QS_K(-0.001);
        QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_OK);
    }
    /* Inertia tensor: ixx 0.034, iyy 0.035: ixy^2 >= ixx iyy is not positive definite.
       sqrt(0.034 * 0.035) = 0.034496 */
    expect("ixy_kg_m2", 0.0345, QS_ERR_INERTIA_TENSOR, false);
    p = base();
    p.ixy_kg_m2 = QS_K(0.0344);
    QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_OK);
    /* Full 3x3: with ixx = iyy = izz = 1 and every product 0.6 the determinant is
       1 - 3 (0.36) + 2 (0.216) = 0.352 > 0: fine; products -0.6 give 1 - 1.08 - 0.432 < 0. */
    p = base();
    p.ixx_kg_m2 = p.iyy_kg_m2 = p.izz_kg_m2 = QS_K(1.0);
    p.ixy_kg_m2 = p.ixz_kg_m2 = p.iyz_kg_m2 = QS_K(0.6);
    QS_CHECK_INT(qs_params_validate(&p, true, NULL), QS_OK);
    p.ixy_kg_m2 = p.ixz_kg_m2 = p.iyz_kg_m2 = QS_K(-0.6);
    QS_CHECK_INT(qs_params_validate(&p, true, &rep), QS_ERR_INERTIA_TENSOR);
    QS_CHECK_STREQ(rep.items[0].key, "ixy_kg_m2");

    /* Zero where allowed: d, Jr, tau, idle, expo. */
    p = base();
    p.drag_coeff_n_m_s2 = p.rotor_inertia_kg_m2 = p.motor_tau_up_s = p.omega_idle_rad_s = 0;
    p.thrust_expo = 0;
    QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_OK);

    /* Every problem is listed, not just the first. */
    p = base();
    p.mass_kg = -1;
    p.arm_m = 0;
    p.thrust_expo = 2;
    QS_CHECK_INT(qs_params_validate(&p, false, &rep), QS_ERR_NONPOSITIVE);
    QS_CHECK_INT(rep.errors, 3);
    QS_CHECK_INT(qs_params_validate(NULL, false, &rep), QS_ERR_ARG);
}

/* The envelope: every key at its bounds passes, beyond them fails with its range reported. */
static void test_envelope(void)
{
    for (size_t k = 0; k < QS_PARAM_KEY_COUNT; k++) {
        const qs_param_key *key = &qs_param_keys[k];
        QS_CHECK(key->min < key->max);
        /* Each bound with the rest of a set that passes the cross-field rules for it. */
        const double bounds[2] = { key->min, key->max };
        for (int b = 0; b < 2; b++) {
            qs_params p = base();
            p.izz_kg_m2 = QS_K(0.06); /* a rigid body's inertia: no triangle warning */
            *qs_params_field(&p, k) = (qs_scalar)bounds[b];
            qs_params_report rep;
            (void)qs_params_validate(&p, false, &rep);
            bool key_ok = true;
            for (size_t i = 0; i < rep.count; i++)
                key_ok = key_ok && !(rep.items[i].code == QS_ERR_RANGE &&
                                     strcmp(rep.items[i].key, key->name) == 0);
            if (!key_ok)
                fprintf(stderr, "  %s = %g (a bound) reported outside\n", key->name, bounds[b]);
            QS_CHECK(key_ok);
        }
        /* Beyond the top: QS_ERR_RANGE with value and range (thrust_expo: its own code). */
        qs_params p = base();
        const double above = key->max * 1.5 + 1.0;
        *qs_params_field(&p, k) = (qs_scalar)above;
        qs_params_report rep;
        const qs_err got = qs_params_validate(&p, false, &rep);
        const qs_err want = strcmp(key->name, "thrust_expo") == 0 ? QS_ERR_EXPO_RANGE : QS_ERR_RANGE;
        QS_CHECK_INT(got, want);
        QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, key->name) == 0);
        if (rep.count >= 1 && want == QS_ERR_RANGE) {
            QS_CHECK_NEAR(rep.items[0].value, (double)(qs_scalar)above, 0);
            QS_CHECK(rep.items[0].min == key->min && rep.items[0].max == key->max);
        }
        /* Below a positive minimum, but above 0: QS_ERR_RANGE too. */
        if (key->min > 0) {
            p = base();
            *qs_params_field(&p, k) = (qs_scalar)(key->min * 0.5);
            QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_ERR_RANGE);
        }
    }
    /* The issue's accepted-then-NaN values, each refused now. */
    static const struct {
        const char *key;
        double v;
    } issue[] = { { "mass_kg", 1e-320 },        { "ixx_kg_m2", 1e-320 },
                  { "gravity_m_s2", 1e308 },    { "omega_max_rad_s", 1e200 },
                  { "izz_kg_m2", 1e300 },       { "rotor_inertia_kg_m2", 2 },
                  { "thrust_coeff_n_s2", 113 }, { "arm_m", 116 } };
    for (size_t i = 0; i < sizeof issue / sizeof issue[0]; i++) {
        qs_params p = base();
        *qs_params_field(&p, (size_t)qs_params_key_index(issue[i].key)) = (qs_scalar)issue[i].v;
        QS_CHECK(qs_params_validate(&p, false, NULL) != QS_OK);
    }
    /* Cross-field: 4 Jr <= izz; thrust-to-weight <= 100 (4 b wmax^2 / (M g0)). */
    qs_params p = base();
    p.izz_kg_m2 = QS_K(0.06);
    p.rotor_inertia_kg_m2 = QS_K(0.015);
    QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_OK);
    p.rotor_inertia_kg_m2 = QS_K(0.0151);
    qs_params_report rep;
    QS_CHECK_INT(qs_params_validate(&p, false, &rep), QS_ERR_ROTOR_INERTIA);
    QS_CHECK_STREQ(rep.items[0].key, "rotor_inertia_kg_m2");
    /* ...and the table's sum J_1 + .. + J_4 <= izz: 0.015 * 3 + 0.0151 > 0.06, blamed on
       the table. */
    p.rotor_inertia_kg_m2 = QS_K(0.001);
    for (int i = 0; i < 4; i++)
        p.rotor_inertia_i_kg_m2[i] = QS_K(0.015);
    QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_OK);
    p.rotor_inertia_i_kg_m2[2] = QS_K(0.0151);
    QS_CHECK_INT(qs_params_validate(&p, false, &rep), QS_ERR_ROTOR_INERTIA);
    QS_CHECK_STREQ(rep.items[0].key, "rotor4_inertia_kg_m2");
    p = base();
    /* b = 100 M g0 / (4 wmax^2) = 100 * 1.0137 * 9.80665 / (4 * 1145^2) = 1.8957e-4 */
    p.thrust_coeff_n_s2 = QS_K(1.895e-4);
    qs_params_apply_shorthand(&p, false, true, false, false);
    QS_CHECK_INT(qs_params_validate(&p, false, NULL), QS_OK);
    p.thrust_coeff_n_s2 = QS_K(1.897e-4);
    qs_params_apply_shorthand(&p, false, true, false, false);
    QS_CHECK_INT(qs_params_validate(&p, false, &rep), QS_ERR_THRUST_TO_WEIGHT);
    QS_CHECK_NEAR(rep.items[0].value, 4 * 1.897e-4 * 1145.0 * 1145.0 / (1.0137 * 9.80665), 1e-3);
    /* Too heavy to hover: a warning, not an error (4 b wmax^2 = 19.86 N < M g at 2.1 kg). */
    p = base();
    p.mass_kg = QS_K(2.1);
    QS_CHECK_INT(qs_params_validate(&p, true, &rep), QS_ERR_INERTIA_TRIANGLE);
    p.izz_kg_m2 = QS_K(0.06);
    QS_CHECK_INT(qs_params_validate(&p, true, &rep), QS_OK);
    QS_CHECK_INT(rep.count, 1);
    QS_CHECK(rep.items[0].warning && rep.items[0].code == QS_ERR_TRIM);
}

static void test_keys_and_derived(void)
{
    QS_CHECK_INT(qs_params_key_index("mass_kg"), 0);
    QS_CHECK_INT(qs_params_key_index("thrust_expo"), 13);
    QS_CHECK_INT(qs_params_key_index("baro_noise_pa"), 39);
    QS_CHECK_INT(qs_params_key_index("rate_max_rad_s"), 40);
    QS_CHECK_INT(qs_params_key_index("rotor_drag_n_s2_m"), 41);
    QS_CHECK_INT(qs_params_key_index("motor_efficiency"), 79);
    QS_CHECK_INT(qs_params_key_index("rotor1_x_m"), 80);
    QS_CHECK_INT(qs_params_key_index("rotor4_inertia_kg_m2"), QS_PARAM_KEY_COUNT - 1);
    QS_CHECK_INT(qs_params_key_index("mass"), -1);
    qs_params p = base();
    /* Hover: 4 b W^2 = M g  ->  sqrt(1.0137 * 9.80665 / (4 * 3.788e-6)) = 809.99 rad/s. */
    QS_CHECK_NEAR(qs_params_hover_omega_rad_s(&p), 809.9908, 1e-3);
    /* 4 * 3.788e-6 * 1145^2 / (1.0137 * 9.80665) = 1.9984 */
    QS_CHECK_NEAR(qs_params_thrust_to_weight(&p), 19.86465 / 9.94100, 1e-4);
}

/* The effects' cross-field rules: counts are whole numbers, the GPS's fixes in flight fit. */
static void test_effect_rules(void)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset("x500", &p), QS_OK);
    QS_CHECK_INT(qs_params_validate(&p, true, NULL), QS_OK);
    qs_params_report rep;
    qs_params q = p;
    q.battery_cells = QS_K(2.5);
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_NOT_WHOLE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "battery_cells") == 0);
    q = p;
    q.imu_decimation = QS_K(1.5);
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_NOT_WHOLE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "imu_decimation") == 0);
    /* 1 s of latency at 10 Hz: 10 fixes in flight; at 31 Hz, 31: more than the 30 it holds. */
    q = p;
    q.gps_rate_hz = QS_K(10.0);
    q.gps_latency_s = QS_K(1.0);
    QS_CHECK_INT(qs_params_validate(&q, true, NULL), QS_OK);
    q.gps_rate_hz = QS_K(31.0);
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_RANGE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "gps_latency_s") == 0);
    QS_CHECK_NEAR(rep.items[0].max, 30.0 / 31.0, 1e-12);
    /* Outside an effect key's envelope: the range is named. */
    q = p;
    q.wind_x_m_s = QS_K(60.0);
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_RANGE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "wind_x_m_s") == 0 &&
             rep.items[0].max == 50.0);
    q = p;
    q.motor_efficiency = 0; /* with cells: the pack's current needs it */
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_NONPOSITIVE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "motor_efficiency") == 0);
    q.battery_cells = 0; /* no supply model: not needed */
    QS_CHECK_INT(qs_params_validate(&q, true, NULL), QS_OK);
    q.battery_capacity_ah = QS_K(2.0); /* a pack with no cells */
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_NONPOSITIVE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "battery_cells") == 0);
    /* The turbulence's altitude: free while it is off, at least 0.5 m when on. */
    q = p;
    q.turb_alt_m = 0;
    QS_CHECK_INT(qs_params_validate(&q, true, NULL), QS_OK);
    q.turb_sigma_w_m_s = QS_K(0.5);
    QS_CHECK_INT(qs_params_validate(&q, true, &rep), QS_ERR_RANGE);
    QS_CHECK(rep.count >= 1 && strcmp(rep.items[0].key, "turb_alt_m") == 0 &&
             rep.items[0].min == 0.5);
    /* Every error code has its own text. */
    for (int code = -1; code >= -21; code--) {
        const char *s = qs_strerror(code);
        QS_CHECK((s != NULL && strcmp(s, "unknown error") != 0) || code == -12);
        for (int other = code - 1; other >= -21; other--)
            QS_CHECK(code == -12 || other == -12 || strcmp(s, qs_strerror(other)) != 0);
    }
    QS_CHECK(strcmp(qs_strerror(-22), "unknown error") == 0);
}

int main(void)
{
    test_effect_rules();
    test_preset_values();
    test_validation();
    test_envelope();
    test_keys_and_derived();
    return qs_test_finish("test_params");
}
