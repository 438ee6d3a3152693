/*
 * The vehicle presets (core/src/presets.c): their numbers against the public sources they
 * come from (the model files' raw values, composited here independently), each hovering
 * with zero drift at its trim, asymmetric tables whose hover speeds balance force and
 * torque in closed form, and a vehicle resting on the ground in static equilibrium from
 * the first step (qs_vehicle_rest_on_ground).
 */
#include <math.h>
#include <string.h>

#include "qs/trim.h"
#include "qs/vehicle.h"
#include "qs_test.h"

#if QS_SCALAR_FLOAT
#define TOL(d, f) (f)
#else
#define TOL(d, f) (d)
#endif

#define G0 9.80665

static qs_params preset(const char *name)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset(name, &p), QS_OK);
    return p;
}

/* A preset's value as the scalar holds it, against a source figure: the relative
   difference the preset's printed digits allow (rel) plus the scalar's rounding. */
static void near(const char *what, double got, double want, double rel)
{
    const double tol = fabs(want) * (rel + TOL(1e-15, 1e-7));
    if (!(fabs(got - want) <= tol))
        printf("%s: preset %.9g, source %.9g\n", what, got, want);
    QS_CHECK_NEAR(got, want, tol);
}

/* One link of a simulator model: mass, position of its centre of mass, principal moments. */
typedef struct link {
    double m, x, y, z, ix, iy, iz;
} link;

/* Composite mass, centre of mass and moments about it (principal axes along the body's;
   products left out: the checks below show they are zero or negligible). */
static void composite(const link *l, int n, double *mass, double com[3], double in[3])
{
    double m = 0, c[3] = { 0, 0, 0 };
    for (int i = 0; i < n; i++) {
        m += l[i].m;
        c[0] += l[i].m * l[i].x;
        c[1] += l[i].m * l[i].y;
        c[2] += l[i].m * l[i].z;
    }
    for (int a = 0; a < 3; a++)
        c[a] /= m;
    double ix = 0, iy = 0, iz = 0;
    for (int i = 0; i < n; i++) {
        const double dx = l[i].x - c[0], dy = l[i].y - c[1], dz = l[i].z - c[2];
        ix += l[i].ix + l[i].m * (dy * dy + dz * dz);
        iy += l[i].iy + l[i].m * (dx * dx + dz * dz);
        iz += l[i].iz + l[i].m * (dx * dx + dy * dy);
    }
    *mass = m;
    memcpy(com, c, sizeof c);
    in[0] = ix;
    in[1] = iy;
    in[2] = iz;
}

/*
 * x500: PX4-gazebo-models models/x500_base/model.sdf. base_link 2.0 kg, I (0.0216667,
 * 0.0216667, 0.04); four rotor links of 0.016076923 kg at (+-0.174, +-0.174, 0.06), I
 * (3.8465e-7, 2.61159e-5, 2.64986e-5) in the rotor's frame: spinning, its transverse
 * moments average to (ixx + iyy) / 2 about any horizontal axis. motorConstant 8.54858e-6,
 * momentConstant 0.016, maxRotVelocity 1000, timeConstantUp 1/80, Down 1/40,
 * rotorVelocitySlowdownSim 10; skids: boxes 0.25 x 0.015 x 0.015 at (0, +-0.132, -0.2195).
 */
static void test_x500_source(void)
{
    const qs_params p = preset("x500");
    const double mr = 0.016076923076923075, tr = (3.8464910483993325e-07 + 2.6115851691700804e-05) / 2;
    const double izr = 2.649858234714004e-05;
    link l[5] = { { 2.0, 0, 0, 0, 0.02166666666666667, 0.02166666666666667, 0.04 } };
    const double pos[4][2] = { { 0.174, -0.174 }, { -0.174, 0.174 }, { 0.174, 0.174 }, { -0.174, -0.174 } };
    for (int i = 0; i < 4; i++)
        l[i + 1] = (link){ mr, pos[i][0], pos[i][1], 0.06, tr, tr, izr };
    double m, c[3], in[3];
    composite(l, 5, &m, c, in);
    printf("x500 composite: M %.7f kg, centre of mass z %.5f mm, I (%.7f, %.7f, %.7f)\n", m,
           c[2] * 1e3, in[0], in[1], in[2]);
    near("x500 mass", (double)p.mass_kg, m, 1e-7);
    near("x500 ixx", (double)p.ixx_kg_m2, in[0], 5e-6);
    near("x500 iyy", (double)p.iyy_kg_m2, in[1], 5e-6);
    near("x500 izz", (double)p.izz_kg_m2, in[2], 5e-6);
    for (int i = 0; i < 4; i++) {
        near("x500 rotor x", (double)p.rotor_x_m[i], pos[i][0], 0);
        near("x500 rotor y", (double)p.rotor_y_m[i], pos[i][1], 0);
        near("x500 rotor z", (double)p.rotor_z_m[i], 0.06 - c[2], 2e-6);
        near("x500 b", (double)p.rotor_thrust_coeff_n_s2[i], 8.54858e-6, 0);
        near("x500 d", (double)p.rotor_drag_coeff_n_m_s2[i], 0.016 * 8.54858e-6, 5e-6);
    }
    /* PX4 quad X: 1 front-right ccw, 2 rear-left ccw, 3 front-left cw, 4 rear-right cw. */
    QS_CHECK(p.rotor_spin[0] == 1 && p.rotor_spin[1] == 1 && p.rotor_spin[2] == -1 &&
             p.rotor_spin[3] == -1);
    near("x500 Jr", (double)p.rotor_inertia_kg_m2, izr / 10, 5e-5);
    near("x500 omega_max", (double)p.omega_max_rad_s, 1000, 0);
    near("x500 tau up", (double)p.motor_tau_up_s, 1.0 / 80, 0);
    near("x500 tau down", (double)p.motor_tau_down_s, 1.0 / 40, 0);
    /* The skids' bottom edges from the composite centre of mass. */
    near("x500 gear x", (double)p.gear_x_m, 0.25 / 2, 0);
    near("x500 gear y", (double)p.gear_y_m, 0.132, 0);
    near("x500 gear z", (double)p.gear_z_m, 0.2195 + 0.015 / 2 + c[2], 1e-6);
}

/*
 * Iris: PX4-SITL_gazebo-classic models/iris/iris.sdf.jinja. base_link 1.5 kg, I
 * (0.029125, 0.029125, 0.055225); /imu_link 0.015 kg at (0, 0, 0.02), I 1e-5 each; the
 * gps model (0.015 kg, I 1e-5) at (0.05, 0, 0.04); rotors of 0.005 kg at (0.13, -0.22),
 * (-0.13, 0.20), (0.13, 0.22), (-0.13, -0.20), z 0.023, I (9.75e-7, 2.73104e-4,
 * 2.74004e-4); motorConstant 5.84e-6, momentConstant 0.06, maxRotVelocity 1100; collision
 * box 0.47 x 0.47 x 0.11 about base_link's origin.
 */
static void test_iris_source(void)
{
    const qs_params p = preset("iris");
    const double tr = (9.75e-07 + 0.000273104) / 2;
    link l[7] = { { 1.5, 0, 0, 0, 0.029125, 0.029125, 0.055225 },
                  { 0.015, 0, 0, 0.02, 1e-5, 1e-5, 1e-5 },
                  { 0.015, 0.05, 0, 0.04, 1e-5, 1e-5, 1e-5 } };
    const double pos[4][2] = { { 0.13, -0.22 }, { -0.13, 0.20 }, { 0.13, 0.22 }, { -0.13, -0.20 } };
    for (int i = 0; i < 4; i++)
        l[i + 3] = (link){ 0.005, pos[i][0], pos[i][1], 0.023, tr, tr, 0.000274004 };
    double m, c[3], in[3];
    composite(l, 7, &m, c, in);
    printf("iris composite: M %.4f kg, centre of mass (%.4f, %.4f, %.4f) mm, I (%.7f, %.7f, "
           "%.7f)\n", m, c[0] * 1e3, c[1] * 1e3, c[2] * 1e3, in[0], in[1], in[2]);
    near("iris mass", (double)p.mass_kg, m, 1e-12);
    near("iris ixx", (double)p.ixx_kg_m2, in[0], 5e-6);
    near("iris iyy", (double)p.iyy_kg_m2, in[1], 5e-6);
    near("iris izz", (double)p.izz_kg_m2, in[2], 5e-6);
    for (int i = 0; i < 4; i++) {
        near("iris rotor x", (double)p.rotor_x_m[i], pos[i][0] - c[0], 1e-6);
        near("iris rotor y", (double)p.rotor_y_m[i], pos[i][1], 0);
        near("iris rotor z", (double)p.rotor_z_m[i], 0.023 - c[2], 1e-6);
        near("iris b", (double)p.rotor_thrust_coeff_n_s2[i], 5.84e-6, 0);
        near("iris d", (double)p.rotor_drag_coeff_n_m_s2[i], 0.06 * 5.84e-6, 1e-12);
    }
    QS_CHECK(p.rotor_spin[0] == 1 && p.rotor_spin[1] == 1 && p.rotor_spin[2] == -1 &&
             p.rotor_spin[3] == -1);
    near("iris Jr", (double)p.rotor_inertia_kg_m2, 0.000274004 / 10, 1e-12);
    near("iris omega_max", (double)p.omega_max_rad_s, 1100, 0);
    near("iris gear x", (double)p.gear_x_m, 0.235 + c[0], 1e-6);
    near("iris gear y", (double)p.gear_y_m, 0.235, 0);
    near("iris gear z", (double)p.gear_z_m, 0.055 + c[2], 1e-6);
}

/*
 * Crazyflie 2.x: 27 g (Bitcraze's specification); Foerster's inertia (1.6572e-5,
 * 1.6656e-5, 2.9262e-5); 92 mm motor to motor; b 2.27e-8 N s^2; the firmware's
 * thrust-to-torque 0.005964552 m; RotorPy's omega_max 2500 rad/s and tau_m 0.072 s;
 * numbering M1 front-right ccw, M2 rear-right cw, M3 rear-left ccw, M4 front-left cw.
 * quad-5inch: 0.6527 kg, 223 mm motor to motor, b 1.51e-6, thrust-to-weight about 8 (the
 * issue: 5 to 8), Betaflight's numbering 1 rear-right cw, 2 front-right ccw, 3 rear-left
 * ccw, 4 front-left cw.
 */
static void test_small_sources(void)
{
    qs_params p = preset("crazyflie");
    near("cf mass", (double)p.mass_kg, 0.027, 0);
    near("cf ixx", (double)p.ixx_kg_m2, 1.6572e-5, 0);
    near("cf iyy", (double)p.iyy_kg_m2, 1.6656e-5, 0);
    near("cf izz", (double)p.izz_kg_m2, 2.9262e-5, 0);
    const double a = 0.046 / sqrt(2.0);
    const double cx[4] = { a, -a, -a, a }, cy[4] = { -a, -a, a, a }, cs[4] = { 1, -1, 1, -1 };
    for (int i = 0; i < 4; i++) {
        near("cf rotor x", (double)p.rotor_x_m[i], cx[i], 2e-6);
        near("cf rotor y", (double)p.rotor_y_m[i], cy[i], 2e-6);
        QS_CHECK(p.rotor_spin[i] == (qs_scalar)cs[i]);
        near("cf b", (double)p.rotor_thrust_coeff_n_s2[i], 2.27e-8, 0);
        near("cf d", (double)p.rotor_drag_coeff_n_m_s2[i], 0.005964552 * 2.27e-8, 2e-4);
    }
    near("cf omega_max", (double)p.omega_max_rad_s, 2500, 0);
    near("cf tau", (double)p.motor_tau_up_s, 0.072, 0);

    p = preset("quad-5inch");
    near("5in mass", (double)p.mass_kg, 0.6527, 0);
    const double b = 0.223 / 2 / sqrt(2.0);
    const double fx[4] = { -b, b, -b, b }, fy[4] = { -b, -b, b, b }, fs[4] = { -1, 1, 1, -1 };
    for (int i = 0; i < 4; i++) {
        near("5in rotor x", (double)p.rotor_x_m[i], fx[i], 2e-6);
        near("5in rotor y", (double)p.rotor_y_m[i], fy[i], 2e-6);
        QS_CHECK(p.rotor_spin[i] == (qs_scalar)fs[i]);
        near("5in b", (double)p.rotor_thrust_coeff_n_s2[i], 1.51e-6, 0);
    }
    /* 4 b omega_max^2 / (M g) = 4 * 1.51e-6 * 2920^2 / (0.6527 * 9.80665) = 8.05 */
    const double tw = 4 * 1.51e-6 * 2920.0 * 2920.0 / (0.6527 * G0);
    near("5in thrust-to-weight", (double)qs_params_thrust_to_weight(&p), tw, 1e-6);
    QS_CHECK(tw >= 5 && tw <= 8.1);
}

/* Init a rigid vehicle of p with its own rotor table, ground on or off, dt 1 ms. */
static void init(qs_vehicle *v, const qs_params *p, bool ground)
{
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(p, &f), QS_OK);
    const qs_vehicle_opts o = { .no_ground = !ground };
    QS_CHECK_INT(qs_vehicle_init_opts(v, QS_MODEL_RIGID, p, &f, QS_K(0.001), &o), QS_OK);
}

/* Hover at the trim with ideal motors, 10 m up, no ground, for `seconds`: the largest
   excursion of position, attitude (|q_xyz|) and rates. */
static double hover_drift(const qs_params *p_in, const qs_scalar omega[4], int seconds)
{
    qs_params p = *p_in;
    p.motor_tau_up_s = p.motor_tau_down_s = 0;
    static qs_vehicle v;
    init(&v, &p, false);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[QS_IC_RIGID_Z] = QS_K(10.0);
    for (int i = 0; i < 4; i++)
        ic[QS_IC_ROTOR1 + i] = omega[i];
    qs_vehicle_set_ic(&v, ic);
    double worst = 0;
    for (int k = 0; k < seconds * 1000; k++) {
        QS_CHECK_INT(qs_vehicle_step(&v, omega), QS_OK);
        const double e[9] = { (double)v.x[QS_RIGID_X], (double)v.x[QS_RIGID_Y],
                              (double)v.x[QS_RIGID_Z] - 10.0, (double)v.x[QS_RIGID_QX],
                              (double)v.x[QS_RIGID_QY], (double)v.x[QS_RIGID_QZ],
                              (double)v.x[QS_RIGID_P], (double)v.x[QS_RIGID_Q],
                              (double)v.x[QS_RIGID_R] };
        for (int i = 0; i < 9; i++)
            worst = fmax(worst, fabs(e[i]));
    }
    return worst;
}

/* Each vehicle preset hovers at its trim with zero drift: the trim balances thrust
   against M g and every torque to the round-off, 64 eps of the terms (qs/trim.h), so over
   10 s the position moves at most g 64 eps t^2 / 2 = 7e-12 m (double). */
static void test_hover(void)
{
    static const char *const names[] = { "x500", "iris", "crazyflie", "quad-5inch" };
    for (int n = 0; n < 4; n++) {
        const qs_params p = preset(names[n]);
        static qs_vehicle v;
        init(&v, &p, false);
        qs_trim t;
        QS_CHECK_INT(qs_trim_hover(&v, &p, &t), QS_OK);
        const int seconds = TOL(10, 1);
        const double worst = hover_drift(&p, t.omega_rad_s, seconds);
        printf("hover %-10s at %.6g, %.6g, %.6g, %.6g rad/s: largest drift %.2e over %d s\n",
               names[n], (double)t.omega_rad_s[0], (double)t.omega_rad_s[1],
               (double)t.omega_rad_s[2], (double)t.omega_rad_s[3], worst, seconds);
        QS_CHECK(worst < TOL(1e-10, 1e-3));
        /* The symmetric ones: sqrt(M g / (4 b)) on every rotor. */
        if (n != 1) {
            const double h = sqrt((double)p.mass_kg * (double)p.gravity_m_s2 /
                                  (4 * (double)p.rotor_thrust_coeff_n_s2[0]));
            for (int i = 0; i < 4; i++)
                QS_CHECK_REL(t.omega_rad_s[i], h, TOL(1e-14, 1e-6));
        }
    }
}

/*
 * An asymmetric table with a left-right mirror: front rotors at (xf, +-yf), rear at
 * (xr, +-yr), each mirror pair of opposite spins. Roll and yaw balance within each pair at
 * equal thrust, so with T_f per front rotor and T_r per rear one: 2 T_f + 2 T_r = M g and
 * pitch xf T_f + xr T_r = 0, T_f = (M g / 2) (-xr) / (xf - xr), T_r = (M g / 2) xf / (xf -
 * xr); Omega_i = sqrt(T_i / b_i) whatever b_i and yf, yr are.
 */
static void check_mirror(const char *what, qs_params p, double xf, double xr)
{
    static qs_vehicle v;
    init(&v, &p, false);
    qs_trim t;
    QS_CHECK_INT(qs_trim_hover(&v, &p, &t), QS_OK);
    const double w = (double)p.mass_kg * (double)p.gravity_m_s2;
    const double tf = w / 2 * -xr / (xf - xr), tr = w / 2 * xf / (xf - xr);
    double worst = 0;
    for (int i = 0; i < 4; i++) {
        const double ti = (double)p.rotor_x_m[i] > 0 ? tf : tr;
        const double want = sqrt(ti / (double)p.rotor_thrust_coeff_n_s2[i]);
        worst = fmax(worst, fabs((double)t.omega_rad_s[i] - want) / want);
        QS_CHECK_REL(t.omega_rad_s[i], want, TOL(1e-13, 1e-5));
    }
    const double drift = hover_drift(&p, t.omega_rad_s, TOL(5, 1));
    printf("asymmetric %s: hover %.6g, %.6g, %.6g, %.6g rad/s (closed form to %.1e), drift "
           "%.2e\n", what, (double)t.omega_rad_s[0], (double)t.omega_rad_s[1],
           (double)t.omega_rad_s[2], (double)t.omega_rad_s[3], worst, drift);
    QS_CHECK(drift < TOL(1e-10, 1e-3));
}

static void test_asymmetric(void)
{
    /* Iris: front pair wider (+-0.22) than the rear (+-0.20), x from the composite centre
       of mass (0.1295161, -0.1304839): the front rotors carry 50.19 % of the weight. */
    qs_params p = preset("iris");
    check_mirror("iris", p, (double)p.rotor_x_m[0], (double)p.rotor_x_m[1]);
    /* A dead-cat: front arms long and wide, rear short and narrow, in PX4's numbering
       (1 FR ccw, 2 RL ccw, 3 FL cw, 4 RR cw), and the front props 10 % more efficient. */
    p = preset("x500");
    const double xs[4] = { 0.16, -0.09, 0.16, -0.09 }, ys[4] = { -0.22, 0.12, 0.22, -0.12 };
    for (int i = 0; i < 4; i++) {
        p.rotor_x_m[i] = (qs_scalar)xs[i];
        p.rotor_y_m[i] = (qs_scalar)ys[i];
        p.rotor_thrust_coeff_n_s2[i] = (qs_scalar)(xs[i] > 0 ? 1.1 * 8.54858e-6 : 8.54858e-6);
    }
    check_mirror("dead-cat", p, 0.16, -0.09);
    /* An H frame, long in y: symmetric, so equal speeds (T_f = T_r). */
    p = preset("x500");
    const double hx[4] = { 0.12, -0.12, 0.12, -0.12 }, hy[4] = { -0.25, 0.25, 0.25, -0.25 };
    for (int i = 0; i < 4; i++) {
        p.rotor_x_m[i] = (qs_scalar)hx[i];
        p.rotor_y_m[i] = (qs_scalar)hy[i];
    }
    check_mirror("H frame", p, 0.12, -0.12);
}

/*
 * At rest from the first step: resting on the ground (gear_z above it, less the static
 * sink M g / (4 k) per point; with idle rotors turning, (M g - T) / (4 k)), each vehicle
 * stays there: no fall, no overshoot, and the accelerometer reads (0, 0, g) from the first
 * sample (the ground's N / M and the thrust's T / M add up to the weight's g).
 */
static void test_rest(void)
{
    static const char *const names[] = { "paper-table1", "x500", "iris", "crazyflie",
                                         "quad-5inch" };
    for (int n = 0; n < 5; n++) {
        qs_params p = preset(names[n]);
        p.motor_tau_up_s = p.motor_tau_down_s = 0;
        for (int idle = 0; idle < 2; idle++) {
            static qs_vehicle v;
            init(&v, &p, true);
            qs_scalar ic[QS_IC_COUNT] = { 0 }, omega[4];
            double thrust = 0;
            for (int i = 0; i < 4; i++) {
                omega[i] = idle ? p.omega_idle_rad_s : QS_K(0.0);
                ic[QS_IC_ROTOR1 + i] = omega[i];
                thrust += (double)p.rotor_thrust_coeff_n_s2[i] * (double)omega[i] * (double)omega[i];
            }
            qs_vehicle_set_ic(&v, ic);
            QS_CHECK_INT(qs_vehicle_rest_on_ground(&v), QS_OK);
            qs_scalar k, c, depth;
            qs_rigid_ground_constants(&p, &k, &c, &depth);
            const double w = (double)p.mass_kg * (double)p.gravity_m_s2;
            const double z0 = (double)p.gear_z_m - (w - thrust) / (4 * (double)k);
            QS_CHECK_NEAR(v.x[QS_RIGID_Z], z0, TOL(1e-15, 1e-6));
            double dz = 0, dv = 0, df = 0;
            for (int s = 0; s < 1000; s++) {
                qs_scalar f[3];
                qs_rigid_specific_force(&v.m.rigid, &v.contact, v.x, f);
                df = fmax(df, fabs((double)f[2] - (double)p.gravity_m_s2));
                df = fmax(df, fmax(fabs((double)f[0]), fabs((double)f[1])));
                QS_CHECK_INT(qs_vehicle_step(&v, omega), QS_OK);
                dz = fmax(dz, fabs((double)v.x[QS_RIGID_Z] - z0));
                dv = fmax(dv, fabs((double)v.x[QS_RIGID_VZ]));
            }
            printf("rest %-12s rotors %s: z0 %.7f m, over 1 s |dz| %.1e m, |vz| %.1e m/s, "
                   "accelerometer off by %.1e m/s^2\n", names[n], idle ? "idle   " : "stopped",
                   z0, dz, dv, df);
            /* Iris at idle: equal idle thrusts on arms of unequal x (its centre of mass is
               0.48 mm ahead of the frame's centre) pitch it by sum x_i T_i = -1.1e-4 N m,
               which the gear's springs take with a tilt of 6e-8 rad after a transient whose
               contact forces are of order that torque over the gear's lever and M:
               1.1e-4 / 0.235 / 1.55 = 3e-4 m/s^2. Every other case is level and still. */
            double pitch = 0;
            for (int i = 0; i < 4; i++)
                pitch += (double)p.rotor_x_m[i] * (double)p.rotor_thrust_coeff_n_s2[i] *
                         (double)omega[i] * (double)omega[i];
            const bool torqued = fabs(pitch) > 1e-9;
            QS_CHECK(dz < (torqued ? TOL(1e-9, 1e-6) : TOL(1e-12, 1e-6)));
            QS_CHECK(dv < (torqued ? TOL(1e-9, 1e-4) : TOL(1e-12, 1e-4)));
            QS_CHECK(df < (torqued ? 1e-3 : TOL(1e-9, 1e-3)));
        }
    }
    /* Off the ground or with the ground off it does nothing. */
    qs_params p = preset("x500");
    static qs_vehicle v;
    init(&v, &p, false);
    QS_CHECK_INT(qs_vehicle_rest_on_ground(&v), QS_OK);
    QS_CHECK(v.x[QS_RIGID_Z] == 0);
    QS_CHECK_INT(qs_vehicle_rest_on_ground(NULL), QS_ERR_ARG);
}

/*
 * Rotors of different inertia (rotorN_inertia_kg_m2): the rigid model's rotor momentum is
 * h = sum s_i J_i Omega_i. x500 with rotor 1 (front-right, ccw) given J_1 = 3e-5 kg m^2,
 * the others its 2.6499e-6:
 * - an ideal motor jumping from 0 to 500 rad/s hands the body -J_1 500 of yaw momentum at
 *   once, and its drag torque -d 500^2 acts over the step: r = (-J_1 500 - d 500^2 dt) / Iz
 *   after one step (Ix = Iy: no Euler coupling into r);
 * - at the hover trim (all four at 769.43 rad/s) h = (J_1 - J) Omega, and a roll rate p
 *   pitches the body at dq/dt = h p / Iy (the gyroscopic torque -w x h z = h (-q, p, 0)).
 */
static void test_rotor_inertia_table(void)
{
    qs_params p = preset("x500");
    p.motor_tau_up_s = p.motor_tau_down_s = 0;
    p.rotor_drag_n_s2_m = 0; /* the jump's closed form: no rotor drag on the yaw it starts */
    const double j1 = 3e-5, j = (double)p.rotor_inertia_kg_m2;
    p.rotor_inertia_i_kg_m2[0] = (qs_scalar)j1;
    static qs_vehicle v;
    init(&v, &p, false);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[QS_IC_RIGID_Z] = QS_K(10.0);
    qs_vehicle_set_ic(&v, ic);
    const qs_scalar cmd[4] = { QS_K(500.0), 0, 0, 0 };
    QS_CHECK_INT(qs_vehicle_step(&v, cmd), QS_OK);
    const double d = (double)p.rotor_drag_coeff_n_m_s2[0], iz = (double)p.izz_kg_m2;
    const double r_want = (-j1 * 500.0 - d * 500.0 * 500.0 * 0.001) / iz;
    printf("rotor inertia table: J_1 %.1e spun up to 500 rad/s: r %.9e rad/s (by hand %.9e)\n",
           j1, (double)v.x[QS_RIGID_R], r_want);
    QS_CHECK_REL(v.x[QS_RIGID_R], r_want, TOL(1e-12, 1e-5));
    /* The same with the shorthand's J on rotor 1: its own, smaller jump. */
    qs_params q = p;
    q.rotor_inertia_i_kg_m2[0] = (qs_scalar)j;
    static qs_vehicle w;
    init(&w, &q, false);
    qs_vehicle_set_ic(&w, ic);
    QS_CHECK_INT(qs_vehicle_step(&w, cmd), QS_OK);
    QS_CHECK_REL(w.x[QS_RIGID_R], (-j * 500.0 - d * 500.0 * 500.0 * 0.001) / iz, TOL(1e-12, 1e-5));

    /* Hover with a roll rate: dq/dt = h p / Iy. */
    qs_trim t;
    QS_CHECK_INT(qs_trim_hover(&v, &p, &t), QS_OK);
    qs_scalar x[QS_RIGID_NX] = { 0 }, dx[QS_RIGID_NX];
    x[QS_RIGID_QW] = 1;
    x[QS_RIGID_P] = QS_K(0.1);
    qs_rotor_input in;
    for (int i = 0; i < 4; i++) {
        x[QS_RIGID_OMEGA1 + i] = t.omega_rad_s[i];
        in.omega_cmd_rad_s[i] = t.omega_rad_s[i];
        in.rate_1_s[i] = 0;
    }
    qs_rigid_deriv(&v.m.rigid, x, &in, dx);
    double h = 0;
    for (int i = 0; i < 4; i++)
        h += (double)p.rotor_spin[i] * (double)p.rotor_inertia_i_kg_m2[i] * (double)t.omega_rad_s[i];
    const double want = h * 0.1 / (double)p.iyy_kg_m2;
    printf("rotor inertia table: hover h %.6e N m s, roll rate 0.1 rad/s: dq/dt %.9e (by hand "
           "%.9e)\n", h, (double)dx[QS_RIGID_Q], want);
    QS_CHECK_REL(h, (j1 - j) * (double)t.omega_rad_s[0], TOL(1e-12, 1e-6));
    QS_CHECK_REL(dx[QS_RIGID_Q], want, TOL(1e-12, 1e-5));
}

int main(void)
{
    test_x500_source();
    test_iris_source();
    test_small_sources();
    test_hover();
    test_asymmetric();
    test_rest();
    test_rotor_inertia_table();
    return qs_test_finish("test_presets");
}
