/*
 * The rigid model's ground contact (qs/model_rigid.h) on real vehicles: the friction's
 * anchors hold a small yaw torque at idle for a minute without creep, at the tangential
 * springs' closed-form deflection; beyond mu N r per point it slides at the closed-form
 * angular acceleration; gear below the centre of mass lets a tilted landing tip over past
 * atan(gear_y / gear_z) and rights one short of it; and the accelerometer has no step at
 * the first touch (the damper ramps in with the depth).
 */
#include <math.h>
#include <string.h>

#include "qs/quat.h"
#include "qs/vehicle.h"
#include "qs_test.h"

#define PI 3.14159265358979323846

#if QS_SCALAR_FLOAT
#define TOL(d, f) (f)
#else
#define TOL(d, f) (d)
#endif

static qs_params preset(const char *name)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset(name, &p), QS_OK);
    p.motor_tau_up_s = p.motor_tau_down_s = 0; /* ideal motors: the speeds as given */
    return p;
}

static void init(qs_vehicle *v, const qs_params *p)
{
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(p, &f), QS_OK);
    QS_CHECK_INT(qs_vehicle_init_opts(v, QS_MODEL_RIGID, p, &f, QS_K(0.001), NULL), QS_OK);
}

/* Start at rest on the ground with the rotors at omega. */
static void rest(qs_vehicle *v, const qs_scalar omega[4])
{
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    for (int i = 0; i < 4; i++)
        ic[QS_IC_ROTOR1 + i] = omega[i];
    qs_vehicle_set_ic(v, ic);
    QS_CHECK_INT(qs_vehicle_rest_on_ground(v), QS_OK);
}

static double yaw(const qs_vehicle *v)
{
    qs_scalar e[3];
    qs_quat_to_euler(&v->x[QS_RIGID_QW], &e[0], &e[1], &e[2]);
    return (double)e[2];
}

static double roll(const qs_vehicle *v)
{
    qs_scalar e[3];
    qs_quat_to_euler(&v->x[QS_RIGID_QW], &e[0], &e[1], &e[2]);
    return (double)e[0];
}

/*
 * x500 at idle (150 rad/s) with its counter-clockwise rotors delta faster and its
 * clockwise ones delta slower: U4 = -d sum s_i Omega_i^2 = -d 2 ((150 + delta)^2 -
 * (150 - delta)^2) = -1200 d delta; delta = 54.83 rad/s gives -0.009 N m (the torque that
 * used to yaw a vehicle 0.8 deg per minute). Held by the four tangential springs k at the
 * gear's radius r: psi = U4 / (4 k r^2). Thrust sum b Omega^2 = 0.87 N, far below the
 * weight: N per point = (M g - T) / 4 = 4.84 N, mu N r = 0.44 N m of hold per point.
 */
static void yaw_torque_speeds(const qs_params *p, double tau_n_m, qs_scalar omega[4])
{
    const double d = (double)p->rotor_drag_coeff_n_m_s2[0];
    const double delta = -tau_n_m / (1200.0 * d);
    for (int i = 0; i < 4; i++)
        omega[i] = (qs_scalar)(150.0 + (double)p->rotor_spin[i] * delta);
}

static void test_hold_a_minute(void)
{
    const qs_params p = preset("x500");
    static qs_vehicle v;
    init(&v, &p);
    qs_scalar omega[4];
    const double tau = -0.009;
    yaw_torque_speeds(&p, tau, omega);
    rest(&v, omega);
    qs_scalar k, c, depth;
    qs_rigid_ground_constants(&p, &k, &c, &depth);
    const double r2 = (double)(p.gear_x_m * p.gear_x_m + p.gear_y_m * p.gear_y_m);
    const double psi_static = tau / (4 * (double)k * r2);
    double psi_10 = 0, drift = 0;
    for (long s = 1; s <= 60000; s++) {
        QS_CHECK_INT(qs_vehicle_step(&v, omega), QS_OK);
        if (s == 10000)
            psi_10 = yaw(&v);
        drift = fmax(drift, fmax(fabs((double)v.x[QS_RIGID_X]), fabs((double)v.x[QS_RIGID_Y])));
    }
    const double psi_60 = yaw(&v);
    printf("hold: -0.009 N m at idle for 60 s: yaw %.4e rad (springs' closed form %.4e), "
           "creep from 10 s to 60 s %.1e rad (%.1e deg/min), |x|,|y| <= %.1e m\n", psi_60,
           psi_static, psi_60 - psi_10, (psi_60 - psi_10) * 180 / PI / (50.0 / 60), drift);
    QS_CHECK_REL(psi_60, psi_static, 0.02);
    QS_CHECK(fabs(psi_60 - psi_10) < TOL(1e-12, 1e-7));
    QS_CHECK(drift < TOL(1e-9, 1e-6));
    QS_CHECK(fabs((double)v.x[QS_RIGID_R]) < TOL(1e-12, 1e-6));
}

/*
 * With mu = 0.002 the four points hold at most mu (M g - T) r = 0.00704 N m: -0.005 N m is
 * held, -0.009 N m slides, at dr/dt = (tau + mu (M g - T) r) / Iz (friction at mu N on
 * every point, tangential to the circle it turns on).
 */
static void test_slide_threshold(void)
{
    qs_params p = preset("x500");
    p.ground_friction = QS_K(0.002);
    p.rotor_drag_n_s2_m = 0; /* the closed form has friction alone on the yaw */
    const double r = sqrt((double)(p.gear_x_m * p.gear_x_m + p.gear_y_m * p.gear_y_m));
    for (int n = 0; n < 2; n++) {
        const double tau = n == 0 ? -0.005 : -0.009;
        static qs_vehicle v;
        init(&v, &p);
        qs_scalar omega[4];
        yaw_torque_speeds(&p, tau, omega);
        rest(&v, omega);
        double thrust = 0;
        for (int i = 0; i < 4; i++)
            thrust += (double)p.rotor_thrust_coeff_n_s2[i] * (double)omega[i] * (double)omega[i];
        const double hold = 0.002 * ((double)p.mass_kg * (double)p.gravity_m_s2 - thrust) * r;
        for (int s = 0; s < 2000; s++)
            QS_CHECK_INT(qs_vehicle_step(&v, omega), QS_OK);
        const double rate = (double)v.x[QS_RIGID_R];
        const double want = tau + hold < 0 ? (tau + hold) / (double)p.izz_kg_m2 * 2.0 : 0.0;
        printf("slide: mu 0.002, torque %.3f N m against a hold of %.5f N m: yaw rate %.5f "
               "rad/s after 2 s (closed form %.5f)\n", tau, hold, rate, want);
        if (want == 0)
            QS_CHECK(fabs(rate) < TOL(1e-9, 1e-5));
        else
            QS_CHECK_REL(rate, want, 0.02);
    }
}

/*
 * x500 dropped from 1 cm with its rotors stopped, rolled by phi0: the skids (gear_y 0.132
 * out, gear_z 0.2289 below the centre of mass) touch first on the low side, and the
 * vehicle pivots on them. The centre of mass is over that side's skid at tan phi = gear_y
 * / gear_z (phi = 29.97 deg): short of it the weight rights the vehicle, past it the
 * vehicle tips over onto its side.
 */
static void test_tip_over(void)
{
    const qs_params p = preset("x500");
    const double gy = (double)p.gear_y_m, gz = (double)p.gear_z_m;
    const double tip = atan2(gy, gz);
    for (int n = 0; n < 2; n++) {
        const double phi0 = n == 0 ? tip - 0.12 : tip + 0.08;
        static qs_vehicle v;
        init(&v, &p);
        qs_scalar ic[QS_IC_COUNT] = { 0 };
        ic[QS_IC_RIGID_Z] = (qs_scalar)(gy * sin(phi0) + gz * cos(phi0) + 0.01);
        ic[QS_IC_RIGID_Z + 4] = (qs_scalar)phi0; /* phi: x y z vx vy vz phi ... */
        qs_vehicle_set_ic(&v, ic);
        double most = phi0;
        for (int s = 0; s < 4000; s++) {
            QS_CHECK_INT(qs_vehicle_step(&v, (const qs_scalar[4]){ 0, 0, 0, 0 }), QS_OK);
            most = fmax(most, fabs(roll(&v)));
        }
        printf("tip: x500 dropped at roll %.1f deg (tips past %.2f deg): largest roll %.1f deg, "
               "after 4 s %.4f deg\n", phi0 * 180 / PI, tip * 180 / PI, most * 180 / PI,
               roll(&v) * 180 / PI);
        if (n == 0) {
            QS_CHECK(fabs(roll(&v)) < 1e-3); /* righted, level on its skids */
            QS_CHECK(most < phi0 + 0.02);
        } else {
            QS_CHECK(most > 1.2); /* over on its side */
        }
    }
    /* paper-table1's gear lies in the centre-of-mass plane (gear_z 0): dropped at the
       same 38 deg it rights itself (it could tip only past 90 deg). */
    qs_params q;
    QS_CHECK_INT(qs_params_preset("paper-table1", &q), QS_OK);
    static qs_vehicle v;
    init(&v, &q);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    const double phi0 = tip + 0.08;
    ic[QS_IC_RIGID_Z] = (qs_scalar)((double)q.gear_y_m * sin(phi0) + 0.01);
    ic[QS_IC_RIGID_Z + 4] = (qs_scalar)phi0;
    qs_vehicle_set_ic(&v, ic);
    for (int s = 0; s < 4000; s++)
        QS_CHECK_INT(qs_vehicle_step(&v, (const qs_scalar[4]){ 0, 0, 0, 0 }), QS_OK);
    printf("tip: paper-table1 dropped at %.1f deg: after 4 s %.4f deg\n", phi0 * 180 / PI,
           roll(&v) * 180 / PI);
    QS_CHECK(fabs(roll(&v)) < 1e-3);
}

/*
 * The accelerometer at the first touch: level, sinking at 0.5 m/s, the four points delta
 * deep. N = k delta + c(delta) 0.5 with c(delta) = c delta / delta_0 below the static sink
 * delta_0: the specific force is 4 (k + 0.5 c / delta_0) delta / M, going to 0 with the
 * depth (a damper at full c from the touch would read 4 c 0.5 / M = 98 m/s^2 at once on
 * an x500, c = 0.7 sqrt(k M) = 101 N s/m).
 */
static void test_no_step_at_touch(void)
{
    const qs_params p = preset("x500");
    static qs_vehicle v;
    init(&v, &p);
    qs_scalar k, c, depth;
    qs_rigid_ground_constants(&p, &k, &c, &depth);
    const double slope = 4 * ((double)k + 0.5 * (double)c / (double)depth) / (double)p.mass_kg;
    const double full = 4 * (double)c * 0.5 / (double)p.mass_kg;
    printf("touch: x500 at 0.5 m/s, specific force per metre of depth %.4g m/s^2/m (a damper "
           "without the ramp: %.3g m/s^2 at the touch)\n", slope, full);
    for (int e = 9; e >= 5; e--) {
        const double delta = pow(10.0, -e);
        qs_scalar ic[QS_IC_COUNT] = { 0 };
        ic[QS_IC_RIGID_Z] = (qs_scalar)((double)p.gear_z_m - delta);
        ic[QS_IC_RIGID_Z + 3] = QS_K(-0.5); /* vz */
        qs_vehicle_set_ic(&v, ic);
        qs_scalar f[3];
        qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f);
        /* The depth as the scalar holds z: gear_z - z. */
        const double held = (double)p.gear_z_m - (double)v.x[QS_RIGID_Z];
        printf("touch: %.0e m deep: accelerometer z %.6e m/s^2 (closed form %.6e)\n", delta,
               (double)f[2], slope * held);
        QS_CHECK_NEAR(f[2], slope * held, TOL(1e-9, 1e-4) * (slope * held + 1e-6));
    }
    QS_CHECK(slope * 1e-9 < 1e-3 * full);
}

int main(void)
{
    test_hold_a_minute();
    test_slide_threshold();
    test_tip_over();
    test_no_step_at_touch();
    return qs_test_finish("test_contact");
}
