/* RK4 against problems with known solutions, and its order on the paper model. */
#include <math.h>

#include "qs/rk4.h"
#include "qs/vehicle.h"
#include "qs_test.h"

/* x' = -k x (scalar). */
static void decay(const void *model, const qs_scalar *x, const void *input, qs_scalar *dxdt)
{
    (void)input;
    dxdt[0] = -*(const qs_scalar *)model * x[0];
}

/* Harmonic oscillator: x' = v, v' = -w^2 x. */
static void oscillator(const void *model, const qs_scalar *x, const void *input, qs_scalar *dxdt)
{
    (void)input;
    const qs_scalar w = *(const qs_scalar *)model;
    dxdt[0] = x[1];
    dxdt[1] = -w * w * x[0];
}

/* (t, y) with t' = 1, y' = t^3: Simpson's rule inside RK4 is exact for cubics. */
static void cubic(const void *model, const qs_scalar *x, const void *input, qs_scalar *dxdt)
{
    (void)model;
    (void)input;
    dxdt[0] = 1;
    dxdt[1] = x[0] * x[0] * x[0];
}

static void test_decay_one_step(void)
{
    /* One step multiplies by the Taylor polynomial R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24. */
    qs_rk4 ws;
    QS_CHECK_INT(qs_rk4_init(&ws, QS_K(0.1)), QS_OK);
    qs_scalar k = QS_K(2.0), x = QS_K(1.0);
    qs_rk4_step(&ws, decay, &k, NULL, &x, 1);
    const double z = -0.2;
    QS_CHECK_NEAR(x, 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24, 4 * QS_SCALAR_EPSILON);
}

static void test_oscillator(void)
{
    qs_rk4 ws;
    const double h = 0.01;
    qs_rk4_init(&ws, (qs_scalar)h);
    qs_scalar w = QS_K(3.0), x[2] = { QS_K(1.0), QS_K(0.0) };
    const int n = 1000; /* t = 10 s, 30 rad of phase */
    for (int i = 0; i < n; i++)
        qs_rk4_step(&ws, oscillator, &w, NULL, x, 2);
    /* Global error of RK4 on the oscillator: phase error ~ t w (w h)^4 / 120. */
    const double bound = 10.0 * 3.0 * pow(3.0 * h, 4) / 120.0 * 2.0 + 1e3 * QS_SCALAR_EPSILON;
    QS_CHECK_NEAR(x[0], cos(30.0), bound);
    QS_CHECK_NEAR(x[1], -3.0 * sin(30.0), 3.0 * bound);
    /* Energy decays (RK4 is slightly dissipative here), never grows. */
    const double e = (double)x[0] * (double)x[0] + (double)x[1] * (double)x[1] / 9.0;
    QS_CHECK(e <= 1.0 + 1e3 * QS_SCALAR_EPSILON);
}

static void test_cubic_exact(void)
{
    qs_rk4 ws;
    qs_rk4_init(&ws, QS_K(0.25));
    qs_scalar x[2] = { 0, 0 };
    for (int i = 0; i < 8; i++)
        qs_rk4_step(&ws, cubic, NULL, NULL, x, 2);
    QS_CHECK_NEAR(x[0], 2.0, 16 * QS_SCALAR_EPSILON);
    QS_CHECK_NEAR(x[1], 16.0 / 4.0, 64 * QS_SCALAR_EPSILON); /* t^4/4 at t = 2 */
}

static void test_init_errors(void)
{
    qs_rk4 ws;
    QS_CHECK_INT(qs_rk4_init(&ws, QS_K(0.0)), QS_ERR_NONPOSITIVE);
    QS_CHECK_INT(qs_rk4_init(&ws, QS_K(-1.0)), QS_ERR_NONPOSITIVE);
    QS_CHECK_INT(qs_rk4_init(&ws, (qs_scalar)NAN), QS_ERR_NONFINITE);
    QS_CHECK_INT(qs_rk4_init(NULL, QS_K(1.0)), QS_ERR_ARG);
}

/* Paper model, final state after t_end with step h; rates and unequal rotor speeds. */
static void paper_run(double h, double t_end, bool lag, double out[QS_PAPER_NX])
{
    qs_params p;
    qs_params_preset("paper-table1", &p);
    if (!lag) {
        p.motor_tau_up_s = 0;
        p.motor_tau_down_s = 0;
    }
    qs_frame f;
    qs_frame_preset(QS_FRAME_PAPER, &p, &f);
    static qs_vehicle v;
    qs_vehicle_init(&v, QS_MODEL_PAPER, &p, &f, (qs_scalar)h);
    v.x[QS_PAPER_PHI] = QS_K(0.3);
    v.x[QS_PAPER_DPHI] = QS_K(0.5);
    v.x[QS_PAPER_THETA] = QS_K(-0.2);
    v.x[QS_PAPER_DTHETA] = QS_K(0.4);
    /* With Iz = 3.086 the Euler coupling turns yaw rate r into a roll-pitch oscillation of
       sqrt(-kx ky) r ~ 88 r rad/s; r = 0.1 keeps h lambda small enough to see the order. */
    v.x[QS_PAPER_DPSI] = QS_K(0.1);
    const qs_scalar cmd[4] = { QS_K(830.0), QS_K(790.0), QS_K(815.0), QS_K(800.0) };
    for (int i = 0; i < 4; i++)
        v.x[QS_PAPER_OMEGA1 + i] = lag ? QS_K(500.0) : cmd[i];
    const long n = lround(t_end / h);
    for (long i = 0; i < n; i++)
        qs_vehicle_step(&v, cmd);
    for (int i = 0; i < QS_PAPER_NX; i++)
        out[i] = (double)v.x[i];
}

static double max_diff(const double *a, const double *b)
{
    double m = 0;
    for (int i = 0; i < QS_PAPER_NX; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

static void test_order_paper(bool lag)
{
#if QS_SCALAR_FLOAT
    /* In float, round-off swamps the h^4 truncation error at these steps. */
    printf("RK4 order on the paper model: float build, checked in the double build\n");
    (void)lag;
    return;
#endif
    double ref[QS_PAPER_NX], e1[QS_PAPER_NX], e2[QS_PAPER_NX];
    const double t_end = 2.0;
    /* The lag (tau_up 12.5 ms) needs h well below tau to be in the asymptotic regime. */
    const double h = lag ? 0.0025 : 0.02;
    paper_run(h / 100, t_end, lag, ref);
    paper_run(h, t_end, lag, e1);
    paper_run(h / 2, t_end, lag, e2);
    const double err1 = max_diff(e1, ref), err2 = max_diff(e2, ref);
    printf("RK4 order (%s): err(h=%g) %.3e, err(h/2) %.3e, ratio %.2f (16 for 4th order)\n",
           lag ? "motor lag" : "ideal motors", h, err1, err2, err1 / err2);
    QS_CHECK(err2 > 1e3 * QS_SCALAR_EPSILON * 100.0); /* well above round-off */
    QS_CHECK(err1 / err2 >= 14.0 && err1 / err2 <= 18.0);
}

int main(void)
{
    test_decay_one_step();
    test_oscillator();
    test_cubic_exact();
    test_init_errors();
    test_order_paper(false);
    test_order_paper(true);
    return qs_test_finish("test_rk4");
}
