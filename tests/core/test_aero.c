/*
 * The rigid model's aerodynamics (qs/model_rigid.h, README "Effects"): rotor drag, body
 * drag (linear and quadratic) on the air velocity v - wind, and ground effect. Every
 * expected number is a closed form written here from the equations' physics:
 *   - rotor drag at a steady airspeed: F = -c_r sum_i Omega_i P (v_a + w x r_i), its
 *     moments at the hubs; the accelerometer reads it (F / M in x, y);
 *   - a hovering vehicle in a constant wind (rotor drag, hubs at the centre of mass' height
 *     so that no moment tilts it) takes up the wind's speed: v(t) = wind (1 - e^(-t / tau)),
 *     tau = M / (4 c_r Omega);
 *   - quadratic drag -c_q |v_a| v_a per body axis;
 *   - ground effect 1 / (1 - (R / 4 h)^2) per rotor, held at h = R / 2 below;
 *   - with no term on the air, the wind changes nothing (same bits as still air).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qs/quat.h"
#include "qs/trim.h"
#include "qs/vehicle.h"
#include "qs_test.h"

#if QS_SCALAR_FLOAT
#define TOL(d, f) (f)
#else
#define TOL(d, f) (d)
#endif

static qs_params preset(const char *name)
{
    qs_params p;
    QS_CHECK_INT(qs_params_preset(name, &p), QS_OK);
    return p;
}

/* v set up for p's own rotor table, ground on or off, dt = 1 ms. */
static qs_err setup(qs_vehicle *v, const qs_params *p, bool ground)
{
    qs_frame f;
    qs_err err = qs_frame_from_params(p, &f);
    if (err != QS_OK)
        return err;
    const qs_vehicle_opts o = { .no_ground = !ground };
    return qs_vehicle_init_opts(v, QS_MODEL_RIGID, p, &f, QS_K(0.001), &o);
}

/* The rigid derivative at v's state with the rotors steady. */
static void deriv(const qs_vehicle *v, qs_scalar dx[QS_RIGID_NX])
{
    qs_rotor_input in;
    for (int i = 0; i < 4; i++) {
        in.omega_cmd_rad_s[i] = v->x[QS_RIGID_OMEGA1 + i];
        in.rate_1_s[i] = 0;
    }
    qs_rigid_deriv(&v->m.rigid, v->x, &in, dx);
}

static void set_state(qs_vehicle *v, const double pos[3], const double vel[3], double yaw_rad,
                      const double rate[3], double omega)
{
    const qs_scalar p[3] = { (qs_scalar)pos[0], (qs_scalar)pos[1], (qs_scalar)pos[2] };
    const qs_scalar u[3] = { (qs_scalar)vel[0], (qs_scalar)vel[1], (qs_scalar)vel[2] };
    const qs_scalar e[3] = { 0, 0, (qs_scalar)yaw_rad };
    const qs_scalar w[3] = { (qs_scalar)rate[0], (qs_scalar)rate[1], (qs_scalar)rate[2] };
    const qs_scalar om[4] = { (qs_scalar)omega, (qs_scalar)omega, (qs_scalar)omega,
                              (qs_scalar)omega };
    qs_rigid_state_from_euler(p, u, e, w, om, v->x);
}

/* x500 (rotor drag 8.06428e-5, hubs 0.0581309 m up, rotors at +-0.174) at 3 m/s forward. */
static void test_rotor_drag_closed_form(void)
{
    qs_params p = preset("x500");
    static qs_vehicle v;
    QS_CHECK_INT(setup(&v, &p, false), QS_OK);
    const double c = 8.06428e-5, zr = 0.0581309, l = 0.174, om = 700.0;
    const double m = (double)p.mass_kg, iy = (double)p.iyy_kg_m2, ix = (double)p.ixx_kg_m2;
    const double iz = (double)p.izz_kg_m2;
    QS_CHECK_NEAR(p.rotor_drag_n_s2_m, (qs_scalar)c, 0); /* model.sdf rotorDragCoefficient */
    const double pos[3] = { 0, 0, 10 }, vel[3] = { 3, 0, 0 }, zero[3] = { 0, 0, 0 };
    set_state(&v, pos, vel, 0, zero, om);
    qs_scalar dx[QS_RIGID_NX], f_b[3];
    deriv(&v, dx);
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    const double fx = -4.0 * c * om * 3.0; /* N */
    printf("rotor drag at 3 m/s, Omega 700: F_x %.6f N (closed form %.6f), accel x %.6f m/s^2, "
           "dq/dt %.6f rad/s^2\n", (double)f_b[0] * m, fx, (double)f_b[0],
           (double)dx[QS_RIGID_Q]);
    QS_CHECK_REL(f_b[0], fx / m, TOL(1e-13, 1e-5));
    QS_CHECK_NEAR(f_b[1], 0, TOL(1e-15, 1e-7));
    QS_CHECK_REL(dx[QS_RIGID_VX], fx / m, TOL(1e-13, 1e-5));
    /* The force at the hubs, zr above the centre of mass, pitches the nose up: tau_y = zr F_x. */
    QS_CHECK_REL(dx[QS_RIGID_Q], zr * fx / iy, TOL(1e-12, 1e-5));
    QS_CHECK_NEAR(dx[QS_RIGID_P], 0, TOL(1e-14, 1e-6));

    /* The same air velocity from a wind of -3 m/s on a vehicle at rest: the same bits. */
    const double still[3] = { 0, 0, 0 };
    set_state(&v, pos, still, 0, zero, om);
    v.m.rigid.wind_w_m_s[0] = QS_K(-3.0);
    qs_scalar g_b[3], dy[QS_RIGID_NX];
    deriv(&v, dy);
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, g_b);
    QS_CHECK(memcmp(g_b, f_b, sizeof g_b) == 0);
    QS_CHECK(memcmp(&dy[QS_RIGID_VX], &dx[QS_RIGID_VX], 3 * sizeof dy[0]) == 0);
    QS_CHECK(memcmp(&dy[QS_RIGID_P], &dx[QS_RIGID_P], 3 * sizeof dy[0]) == 0);
    v.m.rigid.wind_w_m_s[0] = 0;

    /* Yawed 90 deg left, flying world +x is flying body -y: F_y = +4 c Omega 3, rolling
       the right side up through the hubs: tau_x = -zr F_y. */
    const double pi = 3.14159265358979323846;
    set_state(&v, pos, vel, pi / 2, zero, om);
    deriv(&v, dx);
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    QS_CHECK_NEAR(f_b[0], 0, TOL(1e-12, 1e-5));
    QS_CHECK_REL(f_b[1], -fx / m, TOL(1e-12, 1e-5));
    QS_CHECK_REL(dx[QS_RIGID_P], zr * fx / ix, TOL(1e-11, 1e-4));

    /* A yaw rate r alone: each hub moves at r x r_i, tangential; the drag's moment is
       -c Omega r sum (x_i^2 + y_i^2) = -8 c Omega l^2 r, no net force. */
    const double yaw[3] = { 0, 0, 0.5 };
    set_state(&v, pos, still, 0, yaw, om);
    deriv(&v, dx);
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    QS_CHECK_NEAR(f_b[0], 0, TOL(1e-15, 1e-7));
    QS_CHECK_NEAR(f_b[1], 0, TOL(1e-15, 1e-7));
    QS_CHECK_REL(dx[QS_RIGID_R], -8.0 * c * om * l * l * 0.5 / iz, TOL(1e-12, 1e-5));
    /* A roll rate p: the hubs, zr up, move at -p zr along y: F_y = 4 c Omega p zr. */
    const double roll[3] = { 0.5, 0, 0 };
    set_state(&v, pos, still, 0, roll, om);
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    QS_CHECK_REL(f_b[1], 4.0 * c * om * 0.5 * zr / m, TOL(1e-12, 1e-5));
    /* Vertical flight: the air along the rotor axes, no rotor drag. */
    const double climb[3] = { 0, 0, 2 };
    set_state(&v, pos, climb, 0, zero, om);
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    QS_CHECK_NEAR(f_b[0], 0, 0);
    QS_CHECK_NEAR(f_b[1], 0, 0);
}

/* Quadratic body drag: F_b = -c_q |v_a| v_a per axis, with a wind. */
static void test_quadratic_drag(void)
{
    qs_params p = preset("x500");
    p.rotor_drag_n_s2_m = 0;
    p.drag_quad_x_n_s2_m2 = QS_K(0.1);
    p.drag_quad_y_n_s2_m2 = QS_K(0.2);
    p.drag_quad_z_n_s2_m2 = QS_K(0.3);
    static qs_vehicle v;
    QS_CHECK_INT(setup(&v, &p, false), QS_OK);
    const double pos[3] = { 0, 0, 10 }, vel[3] = { 2, 1, -0.5 }, zero[3] = { 0, 0, 0 };
    set_state(&v, pos, vel, 0, zero, 0);
    v.m.rigid.wind_w_m_s[0] = QS_K(-1.0); /* air at (3, 1, -0.5) m/s past the body */
    qs_scalar f_b[3];
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    const double va[3] = { 3, 1, -0.5 }, c[3] = { 0.1, 0.2, 0.3 };
    const double s = sqrt(9 + 1 + 0.25), m = (double)p.mass_kg;
    for (int j = 0; j < 3; j++)
        QS_CHECK_REL(f_b[j], -c[j] * s * va[j] / m, TOL(1e-13, 1e-5));
    printf("quadratic drag at |v_a| %.4f m/s: accel (%.5f, %.5f, %.5f) m/s^2\n", s,
           (double)f_b[0], (double)f_b[1], (double)f_b[2]);
}

/*
 * Hovering in a constant wind: rotor drag with the hubs at the centre of mass' height (no
 * moment), so the vehicle stays level and takes up the wind: dv/dt = -(4 c Omega / M)
 * (v - wind) in x and y, v(t) = wind (1 - exp(-t / tau)); vertical unchanged.
 */
static void test_wind_drift(void)
{
    qs_params p = preset("x500");
    for (int i = 0; i < 4; i++)
        p.rotor_z_m[i] = 0;
    p.motor_tau_up_s = p.motor_tau_down_s = 0;
    p.wind_x_m_s = QS_K(2.0);
    p.wind_y_m_s = QS_K(-1.0);
    static qs_vehicle v;
    QS_CHECK_INT(setup(&v, &p, false), QS_OK);
    qs_trim t;
    QS_CHECK_INT(qs_trim_hover(&v, &p, &t), QS_OK);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[QS_IC_RIGID_Z] = QS_K(50.0);
    for (int i = 0; i < 4; i++)
        ic[QS_IC_ROTOR1 + i] = t.omega_rad_s[i];
    qs_vehicle_set_ic(&v, ic);
    /* The wind the vehicle flies in (qs_vehicle_step sets it from p's wind). */
    const double om = (double)t.omega_rad_s[0];
    const double tau = (double)p.mass_kg / (4.0 * 8.06428e-5 * om);
    double worst = 0, worst_z = 0;
    const int steps = 60000; /* 60 s, ~2.7 tau */
    for (int k = 1; k <= steps; k++) {
        QS_CHECK_INT(qs_vehicle_step(&v, t.omega_rad_s), QS_OK);
        if (k % 1000 == 0) {
            const double e = 1.0 - exp(-(double)k * 1e-3 / tau);
            worst = fmax(worst, fabs((double)v.x[QS_RIGID_VX] - 2.0 * e));
            worst = fmax(worst, fabs((double)v.x[QS_RIGID_VY] + 1.0 * e));
            worst_z = fmax(worst_z, fabs((double)v.x[QS_RIGID_VZ]));
        }
    }
    printf("hover in a (2, -1) m/s wind: tau %.3f s, v after 60 s (%.6f, %.6f), largest "
           "error against wind (1 - e^-t/tau) %.2e m/s, |vz| %.1e, tilt %.1e\n", tau,
           (double)v.x[QS_RIGID_VX], (double)v.x[QS_RIGID_VY], worst, worst_z,
           fabs((double)v.x[QS_RIGID_QX]) + fabs((double)v.x[QS_RIGID_QY]));
    QS_CHECK(worst < TOL(1e-9, 1e-4));
    QS_CHECK(worst_z < TOL(1e-9, 1e-3));
    QS_CHECK(fabs((double)v.x[QS_RIGID_QX]) + fabs((double)v.x[QS_RIGID_QY]) < TOL(1e-12, 1e-5));
    /* ... and from there on it drifts at the wind's speed. */
    for (int k = 0; k < 300000; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, t.omega_rad_s), QS_OK);
    QS_CHECK_NEAR(v.x[QS_RIGID_VX], 2.0, TOL(1e-5, 1e-3));
    QS_CHECK_NEAR(v.x[QS_RIGID_VY], -1.0, TOL(1e-5, 1e-3));
}

/* No term on the air: a wind changes no bit of the flight. */
static void test_wind_without_drag(void)
{
    qs_params p = preset("x500");
    p.rotor_drag_n_s2_m = 0;
    qs_params q = p;
    q.wind_x_m_s = QS_K(7.0);
    q.wind_z_m_s = QS_K(-2.0);
    static qs_vehicle a, b;
    QS_CHECK_INT(setup(&a, &p, true), QS_OK);
    QS_CHECK_INT(setup(&b, &q, true), QS_OK);
    const qs_scalar cmd[4] = { QS_K(900.0), QS_K(800.0), QS_K(850.0), QS_K(820.0) };
    for (int k = 0; k < 2000; k++) {
        QS_CHECK_INT(qs_vehicle_step(&a, cmd), QS_OK);
        QS_CHECK_INT(qs_vehicle_step(&b, cmd), QS_OK);
    }
    QS_CHECK(memcmp(a.x, b.x, sizeof a.x) == 0);
    QS_CHECK(!a.m.rigid.has_air && !b.m.rigid.has_air);
}

/*
 * Ground effect (Cheeseman-Bennett) on x500 with R = 0.127 m: level with the hubs h above
 * the ground, each rotor's thrust is T / (1 - (R / 4h)^2); below h = R / 2 the factor holds
 * at 4/3. Tilted, the lower rotors gain more: a moment that rights the vehicle.
 */
static void test_ground_effect(void)
{
    qs_params p = preset("x500");
    p.rotor_drag_n_s2_m = 0;
    p.ground_effect_radius_m = QS_K(0.127);
    static qs_vehicle v;
    QS_CHECK_INT(setup(&v, &p, true), QS_OK);
    QS_CHECK(v.m.rigid.has_ge);
    const double rr = 0.127, zr = 0.0581309, b = 8.54858e-6, om = 700.0;
    const double m = (double)p.mass_kg, g = (double)p.gravity_m_s2;
    const double zero[3] = { 0, 0, 0 };
    const double heights[4] = { 0.5, 0.2, 0.08, 0.04 }; /* hub heights; the last two held */
    for (int k = 0; k < 4; k++) {
        const double pos[3] = { 0, 0, heights[k] - zr };
        set_state(&v, pos, zero, 0, zero, om);
        qs_scalar f_b[3];
        qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
        /* The gear is 0.229 m below the centre of mass: a point on the ground pushes too
           in the low cases, so read the thrust's part from the model's aerodynamics alone,
           the vertical acceleration without contact: z of the gear is above 0 only for
           the first height. */
        const double h = fmax(heights[k], rr / 2);
        const double factor = 1.0 / (1.0 - (rr / (4 * h)) * (rr / (4 * h)));
        const double want = 4.0 * b * om * om * factor / m;
        if (heights[k] - zr - 0.2288691 > 0) {
            QS_CHECK_REL(f_b[2], want, TOL(1e-13, 1e-5));
            printf("ground effect at h %.2f m (h/R %.2f): factor %.5f, accel z %.6f m/s^2 "
                   "(closed form %.6f)\n", heights[k], heights[k] / rr, factor,
                   (double)f_b[2], want);
        }
    }
    /* Without the ground (free flight) there is no ground effect. */
    static qs_vehicle w;
    QS_CHECK_INT(setup(&w, &p, false), QS_OK);
    QS_CHECK(!w.m.rigid.has_ge);
    /* Down to the hold: the gear at the centre of mass' height and the hubs 5 cm below it
       (an odd vehicle, but the law alone then acts down to any hub height). */
    qs_params q = p;
    q.gear_z_m = 0;
    for (int i = 0; i < 4; i++)
        q.rotor_z_m[i] = QS_K(-0.05);
    const double zq = -0.05;
    static qs_vehicle u;
    QS_CHECK_INT(setup(&u, &q, true), QS_OK);
    for (int k = 1; k < 4; k++) {
        const double pos[3] = { 0, 0, heights[k] - zq };
        set_state(&u, pos, zero, 0, zero, om);
        qs_scalar f_b[3];
        qs_rigid_specific_force(&u.m.rigid, NULL, u.x, f_b);
        const double h = fmax(heights[k], rr / 2);
        const double factor = 1.0 / (1.0 - (rr / (4 * h)) * (rr / (4 * h)));
        printf("ground effect at h %.2f m (h/R %.2f): factor %.5f%s\n", heights[k],
               heights[k] / rr, factor, heights[k] < rr / 2 ? " (held at h = R/2: 4/3)" : "");
        QS_CHECK_REL(f_b[2], 4.0 * b * om * om * factor / m, TOL(1e-13, 1e-5));
    }
    /* Rolled by 0.2 rad at a centre height of 0.15 m: hub heights z + R20 x + R21 y + R22 z_r;
       the lower (right, y < 0 for a positive roll) rotors gain more thrust, and the moment
       sum y_i dT_i rolls the vehicle back (negative). */
    {
        const double phi = 0.2, zc = 0.15;
        const qs_scalar ps[3] = { 0, 0, (qs_scalar)zc }, vs[3] = { 0, 0, 0 };
        const qs_scalar e[3] = { (qs_scalar)phi, 0, 0 }, ws[3] = { 0, 0, 0 };
        const qs_scalar oms[4] = { (qs_scalar)om, (qs_scalar)om, (qs_scalar)om, (qs_scalar)om };
        qs_rigid_state_from_euler(ps, vs, e, ws, oms, u.x);
        qs_scalar dx[QS_RIGID_NX];
        deriv(&u, dx);
        double tau_x = 0, fz = 0;
        for (int i = 0; i < 4; i++) {
            const double y = (double)q.rotor_y_m[i];
            /* R(phi) row 3 on (x, y, z): sin(phi) y + cos(phi) z */
            const double h = fmax(zc + sin(phi) * y + cos(phi) * zq, rr / 2);
            const double k = (rr / (4 * h)) * (rr / (4 * h));
            const double dt_n = b * om * om * k / (1 - k);
            tau_x += y * dt_n;
            fz += dt_n;
        }
        printf("ground effect rolled 0.2 rad at 0.15 m: extra thrust %.5f N, moment %.6f N m "
               "(dp/dt %.5f rad/s^2)\n", fz, tau_x, (double)dx[QS_RIGID_P]);
        QS_CHECK(tau_x < 0);
        QS_CHECK_REL(dx[QS_RIGID_P], tau_x / (double)q.ixx_kg_m2, TOL(1e-10, 1e-4));
    }
    (void)g;
}

/* The step-size check holds the drag terms: x500 with the envelope's largest rotor drag,
   0.1 N s^2/m, at dt = 50 ms (ideal motors, no ground): 4 c omega_max / M = 193.8 1/s,
   dt x rate 9.7 > 2.78, refused as "drag" (the first term in the table that fails). */
static void test_step_check(void)
{
    qs_params p = preset("x500");
    p.rotor_drag_n_s2_m = QS_K(0.1);
    p.motor_tau_up_s = p.motor_tau_down_s = 0;
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(&p, &f), QS_OK);
    qs_step_report r;
    QS_CHECK_INT(qs_step_check(&p, &f, true, false, QS_K(0.05), &r), QS_ERR_STEP_UNSTABLE);
    QS_CHECK_INT(r.failed, QS_STIFF_DRAG);
    QS_CHECK_REL(r.rate_1_s[QS_STIFF_DRAG], 4.0 * 0.1 * 1000.0 / (double)p.mass_kg,
                 TOL(1e-12, 1e-5));
    /* At 1 ms it is well inside: the envelope's rotor drag is never stiff for x500. */
    QS_CHECK_INT(qs_step_check(&p, &f, true, false, QS_K(0.001), &r), QS_OK);
}

/* Turbulence through the vehicle: the model flies in wind_w_m_s, which follows the Dryden
   generator step by step; the same seed gives the same flight bit for bit, another seed
   another flight; the wind's mean over a long hover is the mean wind. */
static void test_turbulent_flight(void)
{
    qs_params p = preset("x500");
    p.wind_x_m_s = QS_K(3.0);
    p.turb_sigma_u_m_s = p.turb_sigma_v_m_s = QS_K(1.0);
    p.turb_sigma_w_m_s = QS_K(0.5);
    static qs_vehicle a, b, c;
    qs_frame f;
    QS_CHECK_INT(qs_frame_from_params(&p, &f), QS_OK);
    qs_vehicle_opts o = { .no_ground = true, .seed = 42 };
    QS_CHECK_INT(qs_vehicle_init_opts(&a, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o), QS_OK);
    QS_CHECK_INT(qs_vehicle_init_opts(&b, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o), QS_OK);
    o.seed = 43;
    QS_CHECK_INT(qs_vehicle_init_opts(&c, QS_MODEL_RIGID, &p, &f, QS_K(0.001), &o), QS_OK);
    QS_CHECK(a.wind.turbulent);
    qs_trim t;
    QS_CHECK_INT(qs_trim_hover(&a, &p, &t), QS_OK);
    qs_scalar ic[QS_IC_COUNT] = { 0 };
    ic[QS_IC_RIGID_Z] = QS_K(100.0);
    for (int i = 0; i < 4; i++)
        ic[QS_IC_ROTOR1 + i] = t.omega_rad_s[i];
    qs_vehicle_set_ic(&a, ic);
    qs_vehicle_set_ic(&b, ic);
    qs_vehicle_set_ic(&c, ic);
    double mean = 0, diff = 0;
    const int n = 20000;
    for (int k = 0; k < n; k++) {
        /* The model's input is the generator's value of this step. */
        QS_CHECK(memcmp(a.m.rigid.wind_w_m_s, a.wind.wind_w_m_s, sizeof a.wind.wind_w_m_s) == 0);
        mean += (double)a.m.rigid.wind_w_m_s[0];
        QS_CHECK_INT(qs_vehicle_step(&a, t.omega_rad_s), QS_OK);
        QS_CHECK_INT(qs_vehicle_step(&b, t.omega_rad_s), QS_OK);
        QS_CHECK_INT(qs_vehicle_step(&c, t.omega_rad_s), QS_OK);
        diff = fmax(diff, fabs((double)a.x[QS_RIGID_VX] - (double)c.x[QS_RIGID_VX]));
    }
    QS_CHECK(memcmp(a.x, b.x, sizeof a.x) == 0);
    QS_CHECK(diff > 1e-6);
    printf("turbulent hover, 20 s: mean wind x %.3f m/s (mean 3, sigma 1, correlation time "
           "%.1f s), seeds 42 and 43 differ by up to %.3g m/s in vx\n", mean / n,
           a.wind.length_m[0] / a.wind.airspeed_m_s, diff);
}

/* A rotor radius the envelope takes but no real rotor has: the ground effect's ratio form
   gives 0 extra thrust, never 0 / 0, with a hub on the ground and tilted over. */
static void test_ground_effect_tiny_radius(void)
{
    qs_params p = preset("x500");
    p.ground_effect_radius_m = (qs_scalar)1e-30;
    static qs_vehicle v;
    QS_CHECK_INT(setup(&v, &p, true), QS_OK);
    const qs_scalar ps[3] = { 0, 0, QS_K(0.15) }, vs[3] = { 0, 0, 0 };
    const qs_scalar e[3] = { QS_K(1.5707963), 0, 0 }, ws[3] = { 0, 0, 0 };
    const qs_scalar oms[4] = { 300, 300, 300, 300 };
    qs_rigid_state_from_euler(ps, vs, e, ws, oms, v.x);
    qs_scalar f_b[3], dx[QS_RIGID_NX];
    qs_rigid_specific_force(&v.m.rigid, NULL, v.x, f_b);
    deriv(&v, dx);
    for (int i = 0; i < 3; i++)
        QS_CHECK(qs_isfinite(f_b[i]));
    for (int i = 0; i < QS_RIGID_NX; i++)
        QS_CHECK(qs_isfinite(dx[i]));
    for (int k = 0; k < 100; k++)
        QS_CHECK_INT(qs_vehicle_step(&v, oms), QS_OK);
}

int main(void)
{
    test_rotor_drag_closed_form();
    test_quadratic_drag();
    test_wind_drift();
    test_wind_without_drag();
    test_ground_effect();
    test_step_check();
    test_turbulent_flight();
    test_ground_effect_tiny_radius();
    return qs_test_finish("test_aero");
}
