/* The paper model: hover, the right-hand side by hand, Figure 2's claims, the motor lag. */
#include <math.h>

#include "qs/vehicle.h"
#include "qs_test.h"

/* Tolerances scale with the scalar type: the claims are made for double. */
#if QS_SCALAR_FLOAT
#define TOL(d, f) (f)
#else
#define TOL(d, f) (d)
#endif

static qs_params P;
static qs_frame F;
static qs_vehicle V;

static void setup(double dt)
{
    qs_params_preset("paper-table1", &P);
    qs_frame_preset(QS_FRAME_PAPER, &P, &F);
    QS_CHECK_INT(qs_vehicle_init(&V, QS_MODEL_PAPER, &P, &F, (qs_scalar)dt), QS_OK);
}

static void run(const qs_scalar cmd[4], long steps)
{
    for (long i = 0; i < steps; i++)
        qs_vehicle_step(&V, cmd);
}

static void test_hover(void)
{
    setup(0.001);
    const qs_scalar h = qs_params_hover_omega_rad_s(&P);
    QS_CHECK_NEAR(h, sqrt(1.0137 * 9.80665 / (4 * 3.788e-6)), TOL(1e-12, 1e-3));
    const qs_scalar cmd[4] = { h, h, h, h };
    for (int i = 0; i < 4; i++)
        V.x[QS_PAPER_OMEGA1 + i] = h;
    double worst = 0;
    for (long s = 0; s < 10000; s++) {
        qs_vehicle_step(&V, cmd);
        for (int i = 0; i < QS_PAPER_OMEGA1; i++)
            worst = fmax(worst, fabs((double)V.x[i]));
    }
    printf("hover: max |state| over 10 s = %.3e\n", worst);
    QS_CHECK(worst < TOL(1e-9, 1e-3));
    for (int i = 0; i < 4; i++)
        QS_CHECK(V.x[QS_PAPER_OMEGA1 + i] == h); /* at its command: no lag drift */
}

static void test_deriv_by_hand(void)
{
    setup(0.001);
    qs_scalar x[QS_PAPER_NX] = { 0 };
    x[QS_PAPER_PHI] = QS_K(0.2);
    x[QS_PAPER_DPHI] = QS_K(0.3);
    x[QS_PAPER_THETA] = QS_K(-0.1);
    x[QS_PAPER_DTHETA] = QS_K(0.4);
    x[QS_PAPER_DPSI] = QS_K(-0.5);
    x[QS_PAPER_VX] = QS_K(1.5);
    const double om[4] = { 820, 790, 805, 810 };
    for (int i = 0; i < 4; i++)
        x[QS_PAPER_OMEGA1 + i] = (qs_scalar)om[i];
    qs_rotor_input in;
    for (int i = 0; i < 4; i++) {
        in.omega_cmd_rad_s[i] = QS_K(900.0);
        in.rate_1_s[i] = QS_K(80.0);
    }
    qs_scalar dx[QS_PAPER_NX];
    qs_paper_deriv(&V.m.paper, x, &in, dx);

    /* Paper-notes equations written out independently, in double. */
    const double M = 1.0137, Ix = 0.034, Iy = 0.035, Iz = 3.086, l = 0.209275, b = 3.788e-6,
                 d = 9.09e-8, Jr = 1.62e-4, g = 9.80665;
    double W[4];
    for (int i = 0; i < 4; i++)
        W[i] = om[i] * om[i];
    const double U1 = b * (W[0] + W[1] + W[2] + W[3]);
    const double U2 = l * b * (W[0] + W[1] - W[2] - W[3]);
    const double U3 = l * b * (-W[0] + W[1] + W[2] - W[3]);
    const double U4 = d * (-W[0] + W[1] - W[2] + W[3]);
    const double w = om[0] - om[1] + om[2] - om[3];
    const double phi = 0.2, dphi = 0.3, th = -0.1, dth = 0.4, dpsi = -0.5;
    const double tol = TOL(1e-12, 1e-5);
    QS_CHECK_NEAR(dx[QS_PAPER_X], 1.5, tol);
    QS_CHECK_REL(dx[QS_PAPER_VX], U1 * sin(phi) * sin(th) / M, tol);
    QS_CHECK_REL(dx[QS_PAPER_VY], U1 * cos(phi) * sin(th) / M, tol);
    QS_CHECK_REL(dx[QS_PAPER_VZ], U1 * cos(th) / M - g, tol);
    QS_CHECK_NEAR(dx[QS_PAPER_PHI], dphi, tol);
    QS_CHECK_REL(dx[QS_PAPER_DPHI], U2 / Ix + (Iy - Iz) / Ix * dth * dpsi - Jr / Ix * dth * w, tol);
    QS_CHECK_REL(dx[QS_PAPER_DTHETA], U3 / Iy + (Iz - Ix) / Iy * dphi * dpsi + Jr / Iy * dphi * w, tol);
    QS_CHECK_REL(dx[QS_PAPER_DPSI], U4 / Iz + (Ix - Iy) / Iz * dphi * dth, tol);
    for (int i = 0; i < 4; i++)
        QS_CHECK_REL(dx[QS_PAPER_OMEGA1 + i], (900.0 - om[i]) * 80.0, tol);
}

static void test_gyroscopic_sign(void)
{
    /* Rotors balanced in thrust torque but not in momentum: only Jr w terms remain. */
    setup(0.001);
    qs_scalar x[QS_PAPER_NX] = { 0 };
    /* Omega1 = Omega3 = 850 (ccw), Omega2 = Omega4 = 0 would tilt; use speeds with equal
       squares per side instead: roll/pitch torques vanish when W1 = W2 = W3 = W4. So keep
       all equal and put the imbalance only in w by flipping one spin sign in the frame. */
    qs_frame f = F;
    f.rotor[1].spin = 1; /* rotor 2 ccw too: w = O1 + O2 + O3 - O4 = 2 O */
    qs_paper_model m;
    QS_CHECK_INT(qs_paper_init(&m, &P, &f), QS_OK);
    for (int i = 0; i < 4; i++)
        x[QS_PAPER_OMEGA1 + i] = QS_K(800.0);
    x[QS_PAPER_DTHETA] = QS_K(0.5);
    qs_rotor_input in = { { 0 }, { 0 } };
    qs_scalar dx[QS_PAPER_NX];
    qs_paper_deriv(&m, x, &in, dx);
    /* ddphi = -(Jr/Ix) dtheta w with w = 1600 rad/s (eq. 10 sign). */
    QS_CHECK_REL(dx[QS_PAPER_DPHI], -1.62e-4 / 0.034 * 0.5 * 1600.0, TOL(1e-12, 1e-5));
    x[QS_PAPER_DTHETA] = 0;
    x[QS_PAPER_DPHI] = QS_K(0.5);
    qs_paper_deriv(&m, x, &in, dx);
    QS_CHECK_REL(dx[QS_PAPER_DTHETA], +1.62e-4 / 0.035 * 0.5 * 1600.0, TOL(1e-12, 1e-5));
}

/* Figure 2 on the nonlinear model: one perturbation about exact hover, 2 s. */
static void fig2_case(int state, double t_end)
{
    setup(0.001);
    const qs_scalar h = qs_params_hover_omega_rad_s(&P);
    const qs_scalar cmd[4] = { h, h, h, h };
    for (int i = 0; i < 4; i++)
        V.x[QS_PAPER_OMEGA1 + i] = h;
    V.x[state] = QS_K(0.1);
    run(cmd, lround(t_end / 0.001));
}

static void test_figure2(void)
{
    const double T = 2.0, w = 0.1;
    const double a = 4 * 3.788e-6 * (double)qs_params_hover_omega_rad_s(&P) *
                     (double)qs_params_hover_omega_rad_s(&P) / 1.0137; /* U1/M ~ g */
    const double tol = TOL(1e-12, 1e-4);

    /* a: phi = 0.1 stays, nothing else moves (the tilt vector has no force at theta = 0). */
    fig2_case(QS_PAPER_PHI, T);
    QS_CHECK_NEAR(V.x[QS_PAPER_PHI], 0.1, tol);
    for (int i = 0; i < QS_PAPER_OMEGA1; i++) {
        if (i != QS_PAPER_PHI)
            QS_CHECK_NEAR(V.x[i], 0.0, TOL(1e-9, 1e-3));
    }
    /* b: theta stays 0.1; y = a sin(0.1) t^2/2; z falls: (a cos 0.1 - g) t^2/2. */
    fig2_case(QS_PAPER_THETA, T);
    QS_CHECK_NEAR(V.x[QS_PAPER_THETA], 0.1, tol);
    QS_CHECK_REL(V.x[QS_PAPER_Y], a * sin(0.1) * T * T / 2, TOL(1e-11, 1e-4));
    QS_CHECK_REL(V.x[QS_PAPER_Z], (a * cos(0.1) - 9.80665) * T * T / 2, TOL(1e-9, 1e-2));
    QS_CHECK(V.x[QS_PAPER_Z] < 0);
    QS_CHECK_NEAR(V.x[QS_PAPER_X], 0.0, tol); /* phi = 0: no x force */
    /* c: psi = 0.1 stays. */
    fig2_case(QS_PAPER_PSI, T);
    QS_CHECK_NEAR(V.x[QS_PAPER_PSI], 0.1, tol);
    QS_CHECK_NEAR(V.x[QS_PAPER_Y], 0.0, TOL(1e-9, 1e-3));
    /* d: phi = 0.1 t. */
    fig2_case(QS_PAPER_DPHI, T);
    QS_CHECK_NEAR(V.x[QS_PAPER_PHI], 0.1 * T, tol);
    QS_CHECK_NEAR(V.x[QS_PAPER_DPHI], 0.1, tol);
    /* e: theta = 0.1 t; y = a (w t - sin w t) / w^2 ~ a w t^3 / 6. */
    fig2_case(QS_PAPER_DTHETA, T);
    QS_CHECK_NEAR(V.x[QS_PAPER_THETA], 0.1 * T, tol);
    QS_CHECK_REL(V.x[QS_PAPER_Y], a * (w * T - sin(w * T)) / (w * w), TOL(1e-10, 1e-3));
    /* f: psi = 0.1 t. */
    fig2_case(QS_PAPER_DPSI, T);
    QS_CHECK_NEAR(V.x[QS_PAPER_PSI], 0.1 * T, tol);
}

static void test_motor_lag(void)
{
    /* From rest to a command: 1 - e^-1 = 63.2 % after one tau_up. */
    setup(0.0005);
    const qs_scalar cmd[4] = { 1000, 1000, 1000, 1000 };
    run(cmd, 25); /* 25 * 0.5 ms = 12.5 ms = tau_up */
    const double frac = (double)V.x[QS_PAPER_OMEGA1] / 1000.0;
    printf("motor lag: %.4f of the step after one tau_up (1 - 1/e = 0.6321)\n", frac);
    QS_CHECK_NEAR(frac, 1.0 - exp(-1.0), 0.005);
    QS_CHECK_NEAR(frac, 1.0 - exp(-1.0), TOL(1e-7, 1e-4)); /* RK4 error at h/tau = 0.04 */
    /* Down from 1000 to 0: tau_down = 25 ms. */
    for (int i = 0; i < 4; i++)
        V.x[QS_PAPER_OMEGA1 + i] = 1000;
    const qs_scalar zero[4] = { 0, 0, 0, 0 };
    run(zero, 50);
    QS_CHECK_NEAR((double)V.x[QS_PAPER_OMEGA1 + 1] / 1000.0, exp(-1.0), TOL(1e-7, 1e-4));

    /* tau = 0: the rotor speed is the command from the first step on. */
    qs_params p;
    qs_params_preset("paper-table1", &p);
    p.motor_tau_up_s = 0;
    static qs_vehicle v;
    QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_PAPER, &p, &F, QS_K(0.001)), QS_OK);
    qs_vehicle_step(&v, cmd);
    QS_CHECK(v.x[QS_PAPER_OMEGA1 + 2] == cmd[2]);

    /* A step RK4 cannot take stably on the lag is refused. */
    QS_CHECK_INT(qs_vehicle_init(&v, QS_MODEL_PAPER, &P, &F, QS_K(0.04)), QS_ERR_STEP_UNSTABLE);
}

static void generic_deriv(const void *model, const qs_scalar *x, const void *input, qs_scalar *dxdt)
{
    qs_paper_deriv(model, x, input, dxdt);
}

/* The model's own step (trig shifted per stage, steady-rotor shortcut) against the textbook
   RK4 of qs/rk4.h on qs_paper_deriv: the same method, so they agree to rounding. */
static void step_vs_generic(bool lag, double rate, const char *what)
{
    setup(0.001);
    static qs_vehicle a;
    a = V;
    a.x[QS_PAPER_PHI] = QS_K(0.4);
    a.x[QS_PAPER_DPHI] = (qs_scalar)rate;
    a.x[QS_PAPER_THETA] = QS_K(-0.3);
    a.x[QS_PAPER_DTHETA] = (qs_scalar)(-0.7 * rate);
    a.x[QS_PAPER_DPSI] = QS_K(0.05);
    const qs_scalar cmd[4] = { 830, 790, 815, 800 };
    for (int i = 0; i < 4; i++)
        a.x[QS_PAPER_OMEGA1 + i] = lag ? QS_K(600.0) : cmd[i];
    qs_scalar g[QS_PAPER_NX];
    for (int i = 0; i < QS_PAPER_NX; i++)
        g[i] = a.x[i];
    qs_rk4 ws;
    qs_rk4_init(&ws, QS_K(0.001));
    double worst = 0;
    for (int s = 0; s < 500; s++) {
        qs_rotor_input in;
        qs_rotor_lag_prepare(&a.lag, &g[QS_PAPER_OMEGA1], cmd, &in);
        qs_rk4_step(&ws, generic_deriv, &a.m.paper, &in, g, QS_PAPER_NX);
        qs_vehicle_step(&a, cmd);
        for (int i = 0; i < QS_PAPER_NX; i++)
            worst = fmax(worst, fabs((double)(a.x[i] - g[i])) / (1.0 + fabs((double)g[i])));
    }
    printf("step vs textbook RK4 (%s): max relative difference %.2e over 500 steps\n", what, worst);
    QS_CHECK(worst < TOL(1e-13, 1e-5));
}

int main(void)
{
    test_hover();
    test_deriv_by_hand();
    test_gyroscopic_sign();
    test_figure2();
    test_motor_lag();
    step_vs_generic(false, 0.5, "ideal motors");
    step_vs_generic(true, 0.5, "motor lag");
    step_vs_generic(true, 80.0, "80 rad/s: full sin/cos per stage");
    return qs_test_finish("test_model_paper");
}
