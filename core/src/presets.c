/*
 * The named vehicles. Every number's source is in the README ("Vehicles"); this file says
 * where a value was derived rather than copied. Positions are body frame from the centre
 * of mass: x forward, y left, z up (a simulator's FLU body frame, as Gazebo's). Rotor i is
 * motor i + 1 in the numbering of the flight stack the vehicle flies with, so the CSV's
 * omega columns and a bridge's motor outputs line up with that stack's. The ground contact
 * is derived from the mass (ground_stiffness_n_m = ground_damping_n_s_m = 0). Of the
 * physical effects (README "Effects") a preset carries what its source gives (the rotor
 * drag of the Gazebo models and of RotorPy's Crazyflie); the rest is off or ideal: still
 * air, ideal sensors, an ideal supply (battery_cells only sets the voltage reported).
 */
#include "qs/params.h"

#include <string.h>

#define R4(a, b, c, d) { QS_K(a), QS_K(b), QS_K(c), QS_K(d) }
#define SAME4(a) R4(a, a, a, a)

/* 2000 deg/s: a flight stack's usual top rate, the envelope the step is checked for. */
#define RATE_MAX QS_K(34.9)

/* What every preset shares of the effects: a round-valued Earth field (50 uT, 60 deg down,
   no declination: set a site's own from a geomagnetic model), MIL-F-8785C scale lengths
   for 10 m, a full pack, and an estimated motor and ESC efficiency. */
#define EFFECTS_COMMON                                                                   \
    .turb_alt_m = QS_K(10.0), .mag_strength_t = QS_K(5e-5),                              \
    .mag_inclination_rad = QS_K(1.0471975511965976), .battery_soc = QS_K(1.0),           \
    .motor_efficiency = QS_K(0.75)

const qs_params qs_preset_paper_table1 = {
    /* Table 1 in SI units; d and g are not in the paper (README, "The paper model"). */
    .mass_kg = QS_K(1.0137),
    .ixx_kg_m2 = QS_K(0.034),
    .iyy_kg_m2 = QS_K(0.035),
    .izz_kg_m2 = QS_K(3.086),
    .arm_m = QS_K(0.209275),
    .thrust_coeff_n_s2 = QS_K(3.788e-6),
    .drag_coeff_n_m_s2 = QS_K(9.09e-8),
    .rotor_inertia_kg_m2 = QS_K(1.62e-4),
    .gravity_m_s2 = QS_K(9.80665),
    .omega_max_rad_s = QS_K(1145.0),
    .omega_idle_rad_s = QS_K(100.0),
    .motor_tau_up_s = QS_K(0.0125),
    .motor_tau_down_s = QS_K(0.025),
    .thrust_expo = QS_K(1.0),
    /* Rigid-body extras (README "The rigid-body model"): no drag, gear under the rotors at
       the centre-of-mass plane; a contact stiffness that sinks the vehicle 0.5 mm at rest,
       damping ratio ~0.7, and dry friction (kept as they were: the regression suite's
       recorded runs fly this set). */
    .gear_x_m = QS_K(0.209275),
    .gear_y_m = QS_K(0.209275),
    .ground_stiffness_n_m = QS_K(5000.0),
    .ground_damping_n_s_m = QS_K(50.0),
    .ground_friction = QS_K(0.5),
    /* Not 2000 deg/s: this Iz makes the Euler coupling ring at about 90 |w| rad/s (README
       "Reliability"), and RK4 at the default dt = 1 ms follows that only up to ~28 rad/s. */
    .rate_max_rad_s = QS_K(25.0),
    EFFECTS_COMMON,
    /* Eq. (4)'s layout: 1 front-left ccw, 2 rear-left cw, 3 rear-right ccw, 4 front-right
       cw, at (+-l, +-l). */
    .rotor_x_m = R4(0.209275, -0.209275, -0.209275, 0.209275),
    .rotor_y_m = R4(0.209275, 0.209275, -0.209275, -0.209275),
    .rotor_spin = R4(1, -1, 1, -1),
    .rotor_thrust_coeff_n_s2 = SAME4(3.788e-6),
    .rotor_drag_coeff_n_m_s2 = SAME4(9.09e-8),
    .rotor_inertia_i_kg_m2 = SAME4(1.62e-4),
};

/*
 * PX4's Gazebo x500 (PX4-gazebo-models, models/x500_base and x500). Mass and inertia are
 * the composite of base_link and the four rotor links (a spinning rotor's transverse
 * inertia taken as the mean of its two), about the composite centre of mass, which the
 * rotors raise 1.87 mm above base_link's origin: every height below is from it. The rotor
 * inertia is the angular momentum Gazebo's rotor link carries, izz 2.6499e-5 kg m^2
 * turning at Omega / rotorVelocitySlowdownSim (10). PX4 numbering: 1 front-right ccw,
 * 2 rear-left ccw, 3 front-left cw, 4 rear-right cw. Gear: the skids' bottom edges.
 */
const qs_params qs_preset_x500 = {
    .mass_kg = QS_K(2.0643077),
    .ixx_kg_m2 = QS_K(0.0238909),
    .iyy_kg_m2 = QS_K(0.0238909),
    .izz_kg_m2 = QS_K(0.0440000),
    .arm_m = QS_K(0.174),
    .thrust_coeff_n_s2 = QS_K(8.54858e-6),
    .drag_coeff_n_m_s2 = QS_K(1.36777e-7), /* momentConstant 0.016 m x motorConstant */
    .rotor_inertia_kg_m2 = QS_K(2.6499e-6),
    .gravity_m_s2 = QS_K(9.80665),
    .omega_max_rad_s = QS_K(1000.0),
    .omega_idle_rad_s = QS_K(150.0), /* PX4's SIM_GZ_EC_MIN for the x500 airframe */
    .motor_tau_up_s = QS_K(0.0125),
    .motor_tau_down_s = QS_K(0.025),
    .thrust_expo = QS_K(1.0),
    .gear_x_m = QS_K(0.125),
    .gear_y_m = QS_K(0.132),
    .gear_z_m = QS_K(0.2288691),
    .ground_friction = QS_K(0.5),
    .rate_max_rad_s = RATE_MAX,
    EFFECTS_COMMON,
    .rotor_drag_n_s2_m = QS_K(8.06428e-05), /* model.sdf rotorDragCoefficient */
    .battery_cells = QS_K(4.0),
    .rotor_x_m = R4(0.174, -0.174, 0.174, -0.174),
    .rotor_y_m = R4(-0.174, 0.174, 0.174, -0.174),
    .rotor_z_m = SAME4(0.0581309),
    .rotor_spin = R4(1, 1, -1, -1),
    .rotor_thrust_coeff_n_s2 = SAME4(8.54858e-6),
    .rotor_drag_coeff_n_m_s2 = SAME4(1.36777e-7),
    .rotor_inertia_i_kg_m2 = SAME4(2.6499e-6),
};

/*
 * The Gazebo Iris (PX4-SITL_gazebo-classic, models/iris/iris.sdf.jinja; ArduPilot's Gazebo
 * Iris has the same rotor layout and constants). Composite of base_link, the IMU and GPS
 * links and the rotors as for x500, about the composite centre of mass (0.48 mm ahead of
 * base_link's origin, 0.88 mm above; its product ixz -2.9e-5 kg m^2, 0.1 % of Iz, left
 * out). Rotor inertia: izz 2.74004e-4 at Omega / 10, as x500. Numbering as PX4's (and
 * ArduPilot's quad-X): 1 front-right ccw, 2 rear-left ccw, 3 front-left cw, 4 rear-right
 * cw; the front pair is wider (y +-0.22) than the rear (+-0.20). Gear: the corners of
 * base_link's collision box (0.47 x 0.47 x 0.11 m). arm_m, the paper model's square
 * shorthand, is the mean of |x| and |y|.
 */
const qs_params qs_preset_iris = {
    .mass_kg = QS_K(1.55),
    .ixx_kg_m2 = QS_K(0.0306165),
    .iyy_kg_m2 = QS_K(0.0301077),
    .izz_kg_m2 = QS_K(0.0576002),
    .arm_m = QS_K(0.17),
    .thrust_coeff_n_s2 = QS_K(5.84e-6),
    .drag_coeff_n_m_s2 = QS_K(3.504e-7), /* momentConstant 0.06 m x motorConstant */
    .rotor_inertia_kg_m2 = QS_K(2.74004e-5),
    .gravity_m_s2 = QS_K(9.80665),
    .omega_max_rad_s = QS_K(1100.0),
    .omega_idle_rad_s = QS_K(100.0), /* the SDF's zero_position_armed */
    .motor_tau_up_s = QS_K(0.0125),
    .motor_tau_down_s = QS_K(0.025),
    .thrust_expo = QS_K(1.0),
    .gear_x_m = QS_K(0.2354839),
    .gear_y_m = QS_K(0.235),
    .gear_z_m = QS_K(0.0558774),
    .ground_friction = QS_K(0.5),
    .rate_max_rad_s = RATE_MAX,
    EFFECTS_COMMON,
    .rotor_drag_n_s2_m = QS_K(0.000175), /* iris.sdf.jinja rotorDragCoefficient */
    .battery_cells = QS_K(3.0),
    .rotor_x_m = R4(0.1295161, -0.1304839, 0.1295161, -0.1304839),
    .rotor_y_m = R4(-0.22, 0.20, 0.22, -0.20),
    .rotor_z_m = SAME4(0.0221226),
    .rotor_spin = R4(1, 1, -1, -1),
    .rotor_thrust_coeff_n_s2 = SAME4(5.84e-6),
    .rotor_drag_coeff_n_m_s2 = SAME4(3.504e-7),
    .rotor_inertia_i_kg_m2 = SAME4(2.74004e-5),
};

/*
 * Crazyflie 2.x. Mass: Bitcraze's 27 g. Inertia: Foerster's identification (as in the
 * crazyflie-firmware's Lee controller). Rotors on the 92 mm motor-to-motor diagonal, at
 * (+-0.046, +-0.046) / sqrt 2. Thrust coefficient: Bitcraze's propeller measurements; drag
 * torque: the firmware's thrust-to-torque ratio 0.005964552 m times b. omega_max and the
 * motor time constant: RotorPy's set (tau_m from Eschmann et al. 2024); brushed motors
 * stop at 0.
 * Numbering as the firmware's: M1 front-right ccw, M2 rear-right cw, M3 rear-left ccw,
 * M4 front-left cw. Gear: the motor mounts' feet under the rotors (height estimated).
 */
const qs_params qs_preset_crazyflie = {
    .mass_kg = QS_K(0.027),
    .ixx_kg_m2 = QS_K(1.6572e-5),
    .iyy_kg_m2 = QS_K(1.6656e-5),
    .izz_kg_m2 = QS_K(2.9262e-5),
    .arm_m = QS_K(0.0325269),
    .thrust_coeff_n_s2 = QS_K(2.27e-8),
    .drag_coeff_n_m_s2 = QS_K(1.354e-10),
    .rotor_inertia_kg_m2 = QS_K(2.31e-8),
    .gravity_m_s2 = QS_K(9.80665),
    .omega_max_rad_s = QS_K(2500.0),
    .omega_idle_rad_s = QS_K(0.0),
    .motor_tau_up_s = QS_K(0.072),
    .motor_tau_down_s = QS_K(0.072),
    .thrust_expo = QS_K(1.0),
    .gear_x_m = QS_K(0.0325269),
    .gear_y_m = QS_K(0.0325269),
    .gear_z_m = QS_K(0.015),
    .ground_friction = QS_K(0.5),
    .rate_max_rad_s = RATE_MAX,
    EFFECTS_COMMON,
    .rotor_drag_n_s2_m = QS_K(1.02506e-6), /* RotorPy's k_d (Foerster 2015) */
    .battery_cells = QS_K(1.0),
    .rotor_x_m = R4(0.0325269, -0.0325269, -0.0325269, 0.0325269),
    .rotor_y_m = R4(-0.0325269, -0.0325269, 0.0325269, 0.0325269),
    .rotor_z_m = SAME4(0.005),
    .rotor_spin = R4(1, -1, 1, -1),
    .rotor_thrust_coeff_n_s2 = SAME4(2.27e-8),
    .rotor_drag_coeff_n_m_s2 = SAME4(1.354e-10),
    .rotor_inertia_i_kg_m2 = SAME4(2.31e-8),
};

/*
 * A typical 5-inch freestyle quad on 6S for Betaflight. Mass: a ready-to-fly 5-inch with
 * its 6S pack (fpvdb, Axisflying Manta 5 SE); a true-X 223 mm motor-to-motor frame
 * (rotors at 0.1115 / sqrt 2);
 * thrust coefficient from a 2207 1960 KV motor's bench test (fpvdb); omega_max below the
 * bench's full-battery figure for the pack's sag (thrust-to-weight 8.0); drag torque as
 * flightmare's 0.016 m ratio. Inertia, rotor inertia, idle, motor time constant and the
 * heights are estimates (README). Betaflight numbering: 1 rear-right cw, 2 front-right
 * ccw, 3 rear-left ccw, 4 front-left cw (props in).
 */
const qs_params qs_preset_quad_5inch = {
    .mass_kg = QS_K(0.6527),
    .ixx_kg_m2 = QS_K(1.4e-3),
    .iyy_kg_m2 = QS_K(1.6e-3),
    .izz_kg_m2 = QS_K(2.6e-3),
    .arm_m = QS_K(0.0788424),
    .thrust_coeff_n_s2 = QS_K(1.51e-6),
    .drag_coeff_n_m_s2 = QS_K(2.416e-8),
    .rotor_inertia_kg_m2 = QS_K(7e-6),
    .gravity_m_s2 = QS_K(9.80665),
    .omega_max_rad_s = QS_K(2920.0),
    .omega_idle_rad_s = QS_K(250.0),
    .motor_tau_up_s = QS_K(0.035),
    .motor_tau_down_s = QS_K(0.035),
    .thrust_expo = QS_K(1.0),
    .gear_x_m = QS_K(0.0788424),
    .gear_y_m = QS_K(0.0788424),
    .gear_z_m = QS_K(0.015),
    .ground_friction = QS_K(0.5),
    .rate_max_rad_s = RATE_MAX,
    EFFECTS_COMMON,
    .battery_cells = QS_K(6.0),
    .rotor_x_m = R4(-0.0788424, 0.0788424, -0.0788424, 0.0788424),
    .rotor_y_m = R4(-0.0788424, -0.0788424, 0.0788424, 0.0788424),
    .rotor_z_m = SAME4(0.005),
    .rotor_spin = R4(-1, 1, 1, -1),
    .rotor_thrust_coeff_n_s2 = SAME4(1.51e-6),
    .rotor_drag_coeff_n_m_s2 = SAME4(2.416e-8),
    .rotor_inertia_i_kg_m2 = SAME4(7e-6),
};

const char *const qs_param_preset_names[] = { "paper-table1", "x500", "iris", "crazyflie",
                                              "quad-5inch", NULL };

static const qs_params *const preset_sets[] = { &qs_preset_paper_table1, &qs_preset_x500,
                                                &qs_preset_iris, &qs_preset_crazyflie,
                                                &qs_preset_quad_5inch };

qs_err qs_params_preset(const char *name, qs_params *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    for (size_t i = 0; qs_param_preset_names[i] != NULL; i++) {
        if (strcmp(name, qs_param_preset_names[i]) == 0) {
            *out = *preset_sets[i];
            return QS_OK;
        }
    }
    return QS_ERR_UNKNOWN_NAME;
}
