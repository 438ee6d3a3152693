/* Motor map: command c -> steady-state rotor speed (hal/motor.h). */
#include "hal/motor.h"

#include "qs_test.h"

/* Relative tolerance of a few roundings in the scalar type. */
#define TOL(x) (8.0 * QS_SCALAR_EPSILON * (x))

static hal_motor_map map_for(double idle, double max, double expo)
{
    qs_params p = { 0 };
    p.omega_idle_rad_s = QS_K(idle);
    p.omega_max_rad_s = QS_K(max);
    p.thrust_expo = QS_K(expo);
    hal_motor_map m;
    QS_CHECK_INT(hal_motor_map_init(&m, &p), QS_OK);
    return m;
}

static void test_init(void)
{
    qs_params p = { 0 };
    hal_motor_map m;
    QS_CHECK_INT(hal_motor_map_init(NULL, &p), QS_ERR_ARG);
    QS_CHECK_INT(hal_motor_map_init(&m, NULL), QS_ERR_ARG);
    m = map_for(100.0, 1145.0, 0.25);
    QS_CHECK(m.omega_idle_rad_s == QS_K(100.0));
    QS_CHECK(m.omega_span_rad_s == QS_K(1045.0));
    QS_CHECK(m.expo == QS_K(0.25));
    QS_CHECK(m.one_minus_expo == QS_K(0.75));
    QS_CHECK(m.omega_max_rad_s == QS_K(1145.0));
}

/* idle 100, max 1145 rad/s: span 1045. */
static void test_shape(void)
{
    const double expos[] = { 0.0, 0.3, 0.5, 1.0 };
    for (int i = 0; i < 4; i++) {
        hal_motor_map m = map_for(100.0, 1145.0, expos[i]);
        QS_CHECK(hal_motor_omega_ss(&m, QS_K(0.0)) == QS_K(0.0));
        QS_CHECK(hal_motor_omega_ss(&m, QS_K(1.0)) == QS_K(1145.0));
    }

    /* e = 1: speed linear in c. c = 0.5 -> 100 + 1045 / 2 = 622.5; c = 1e-6 -> 100.001045. */
    hal_motor_map lin = map_for(100.0, 1145.0, 1.0);
    QS_CHECK(hal_motor_omega_ss(&lin, QS_K(0.5)) == QS_K(622.5));
    QS_CHECK(hal_motor_omega_ss(&lin, QS_K(0.25)) == QS_K(361.25));
    const qs_scalar tiny = hal_motor_omega_ss(&lin, QS_K(1e-6));
    QS_CHECK(tiny > QS_K(100.0));
    QS_CHECK_NEAR(tiny, 100.001045, TOL(100.0));

    /* e = 0: sqrt(c). c = 0.25 -> 100 + 1045 * 0.5 = 622.5; c = 1e-6 -> 100 + 1.045. */
    hal_motor_map sq = map_for(100.0, 1145.0, 0.0);
    QS_CHECK(hal_motor_omega_ss(&sq, QS_K(0.25)) == QS_K(622.5));
    QS_CHECK_NEAR(hal_motor_omega_ss(&sq, QS_K(1e-6)), 101.045, TOL(101.0));
    QS_CHECK(hal_motor_omega_ss(&sq, QS_K(1e-6)) > QS_K(100.0));

    /* e = 0.5, c = 0.5: f = 0.5 * 0.5 + 0.5 * 0.25 = 0.375, sqrt(3/8) = 0.6123724356957945,
       100 + 1045 * it = 739.9291953021052. */
    hal_motor_map half = map_for(100.0, 1145.0, 0.5);
    QS_CHECK_NEAR(hal_motor_omega_ss(&half, QS_K(0.5)), 739.9291953021052, TOL(740.0));
    /* e = 0.3, c = 0.2: f = 0.7 * 0.2 + 0.3 * 0.04 = 0.152, sqrt = 0.38987177379235854,
       100 + 1045 * it = 507.41600361301465. */
    hal_motor_map e3 = map_for(100.0, 1145.0, 0.3);
    QS_CHECK_NEAR(hal_motor_omega_ss(&e3, QS_K(0.2)), 507.41600361301465, TOL(507.0));

    /* Non-decreasing in c and inside [idle, max] for every e. */
    for (int i = 0; i < 4; i++) {
        hal_motor_map m = map_for(100.0, 1145.0, expos[i]);
        qs_scalar prev = QS_K(0.0);
        bool ok = true;
        for (int k = 1; k <= 1024; k++) {
            const qs_scalar w = hal_motor_omega_ss(&m, (qs_scalar)k * QS_K(1.0 / 1024.0));
            ok = ok && w >= prev && w >= QS_K(100.0) && w <= QS_K(1145.0);
            prev = w;
        }
        QS_CHECK(ok);
    }
}

static void test_clamp(void)
{
    hal_motor_map m = map_for(100.0, 1145.0, 0.5);
    QS_CHECK(hal_motor_omega_ss(&m, QS_K(1.5)) == QS_K(1145.0));
    QS_CHECK(hal_motor_omega_ss(&m, (qs_scalar)INFINITY) == QS_K(1145.0));
    QS_CHECK(hal_motor_omega_ss(&m, QS_K(-0.5)) == QS_K(0.0));
    QS_CHECK(hal_motor_omega_ss(&m, QS_K(-0.0)) == QS_K(0.0));
    QS_CHECK(hal_motor_omega_ss(&m, -(qs_scalar)INFINITY) == QS_K(0.0));
    QS_CHECK(hal_motor_omega_ss(&m, (qs_scalar)NAN) == QS_K(0.0));
}

/* Full command gives omega_max exactly even where idle + (max - idle) rounds away from it
   (pairs found by search; the precondition checks keep the test meaningful). */
static void test_full_exact(void)
{
#if QS_SCALAR_FLOAT
    const double max = 1000.2, idles[] = { 32.03, 32.22 };
#else
    const double max = 1000.1, idles[] = { 32.06, 32.19 };
#endif
    for (int i = 0; i < 2; i++) {
        const qs_scalar idle = QS_K(idles[i]), mx = QS_K(max);
        QS_CHECK(idle + (mx - idle) != mx);
        hal_motor_map m = map_for(idles[i], max, 1.0);
        QS_CHECK(hal_motor_omega_ss(&m, QS_K(1.0)) == mx);
        QS_CHECK(hal_motor_omega_ss(&m, QS_K(1.0) - QS_K(QS_SCALAR_EPSILON)) <= mx);
    }
}

int main(void)
{
    test_init();
    test_shape();
    test_clamp();
    test_full_exact();
    return qs_test_finish("test_motor");
}
