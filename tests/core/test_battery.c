/*
 * The flight battery (qs/battery.h).
 *
 * Every expected number is computed here, independently of battery.c: the LiPo table is
 * copied a second time from its source (ArduPilot libraries/SITL/SIM_Battery.cpp, see
 * battery.c) and interpolated in long double by a different formula (division by the
 * segment's width); values at a few chosen points are worked by hand; the state of charge
 * under a constant current is the closed form soc0 - I t / C, and under a constant power
 * long double integrations (the same explicit rule at dt, and 16 times finer), solving
 * the quadratic by its other (cancellation-free) form I = 2 P / (V_oc + sqrt(V_oc^2 - 4 R P)).
 *
 * Tolerances are round-off bounds in units of the scalar's epsilon (QS_SCALAR_EPSILON),
 * so the same test holds in the double and the float build; the finer integration adds
 * a fixed bound on the Euler step's own error (stated where it is used).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "qs/battery.h"
#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"
#include "qs_test.h"

#define EPS QS_SCALAR_EPSILON

/* {soc (fraction), volts per cell}: SIM_Battery.cpp's soc_table, soc_pct / 100, upwards,
   plus the flat end at soc 0 that battery.c adds. */
static const double ref_table[][2] = {
    {0.0, 0.001},    {0.00001, 0.001}, {0.0001, 0.01},  {0.002, 0.3},    {0.004, 0.6},
    {0.006, 1.0},    {0.007, 1.3},     {0.008, 1.6},    {0.009, 1.9},    {0.010, 2.1},
    {0.011, 2.3},    {0.012, 2.5},     {0.013, 2.7},    {0.015, 2.8},    {0.020, 2.977},
    {0.0385, 3.091}, {0.0769, 3.165},  {0.1154, 3.218}, {0.1538, 3.296}, {0.1923, 3.379},
    {0.2308, 3.462}, {0.2692, 3.503},  {0.3077, 3.543}, {0.3462, 3.588}, {0.3846, 3.636},
    {0.4231, 3.679}, {0.4615, 3.715},  {0.50, 3.742},   {0.5385, 3.783}, {0.5769, 3.801},
    {0.6154, 3.833}, {0.6538, 3.854},  {0.6923, 3.887}, {0.7308, 3.908}, {0.7692, 3.943},
    {0.8077, 3.987}, {0.8462, 4.039},  {0.8846, 4.071}, {0.9231, 4.085}, {0.9615, 4.112},
    {1.0, 4.173},
};
#define REF_N (sizeof ref_table / sizeof ref_table[0])

/* The reference curve: a linear scan and the two-point form with a division. */
static long double ref_ocv(long double s)
{
    if (!(s > 0))
        return ref_table[0][1];
    if (s >= 1)
        return ref_table[REF_N - 1][1];
    size_t i = 0;
    while (i + 2 < REF_N && (long double)ref_table[i + 1][0] <= s)
        i++;
    const long double s0 = ref_table[i][0], s1 = ref_table[i + 1][0];
    const long double v0 = ref_table[i][1], v1 = ref_table[i + 1][1];
    return v0 + (v1 - v0) * ((s - s0) / (s1 - s0));
}

static void setup(qs_params *p, double cells, double cap_ah, double r_ohm, double soc, double eta)
{
    memset(p, 0, sizeof *p);
    p->battery_cells = (qs_scalar)cells;
    p->battery_capacity_ah = (qs_scalar)cap_ah;
    p->battery_resistance_ohm = (qs_scalar)r_ohm;
    p->battery_soc = (qs_scalar)soc;
    p->motor_efficiency = (qs_scalar)eta;
}

static double d(qs_scalar x)
{
    return (double)x;
}

/* ---- the table ---- */
static void test_table(void)
{
    /* Every point exactly, in both builds (the same literal rounds the same way). */
    for (size_t i = 0; i < REF_N; i++) {
        const qs_scalar v = qs_battery_cell_ocv_v((qs_scalar)ref_table[i][0]);
        if (v != (qs_scalar)ref_table[i][1]) {
            char msg[96];
            snprintf(msg, sizeof msg, "table point soc %.5f: %.9g != %.9g", ref_table[i][0], d(v),
                     ref_table[i][1]);
            QS_FAIL(msg);
        } else {
            QS_CHECK(1);
        }
    }
    /* Every segment's midpoint is the mean of its ends. The float argument's rounding moves
       it by at most ulp/2 times the steepest slope (300 V per unit soc, at 0.006..0.007):
       < 1e-6 V, inside the bound. */
    const double tol_mid = 64.0 * EPS * 4.2;
    for (size_t i = 0; i + 1 < REF_N; i++) {
        const double m = 0.5 * (ref_table[i][0] + ref_table[i + 1][0]);
        const double want = 0.5 * (ref_table[i][1] + ref_table[i + 1][1]);
        QS_CHECK_NEAR(d(qs_battery_cell_ocv_v((qs_scalar)m)), want, tol_mid);
        /* and the reference curve at the very argument passed */
        QS_CHECK_NEAR(d(qs_battery_cell_ocv_v((qs_scalar)m)),
                      (double)ref_ocv((long double)(qs_scalar)m), tol_mid);
    }
    /* By hand: 0.75 = (0.7308 + 0.7692) / 2 -> (3.908 + 3.943) / 2; 0.25 likewise between
       0.2308 and 0.2692; 0.9 is 0.0154 / 0.0385 = 0.4 of 0.8846..0.9231 -> 4.071 + 0.4 *
       0.014; 0.8 is 0.0308 / 0.0385 = 0.8 of 0.7692..0.8077 -> 3.943 + 0.8 * 0.044;
       0.0095 halfway from 1.9 to 2.1; 0.000005 on the flat end. */
    QS_CHECK_NEAR(d(qs_battery_cell_ocv_v(QS_K(0.75))), 3.9255, tol_mid);
    QS_CHECK_NEAR(d(qs_battery_cell_ocv_v(QS_K(0.25))), 3.4825, tol_mid);
    QS_CHECK_NEAR(d(qs_battery_cell_ocv_v(QS_K(0.9))), 4.0766, tol_mid);
    QS_CHECK_NEAR(d(qs_battery_cell_ocv_v(QS_K(0.8))), 3.9782, tol_mid);
    QS_CHECK_NEAR(d(qs_battery_cell_ocv_v(QS_K(0.0095))), 2.0, tol_mid);
    QS_CHECK(qs_battery_cell_ocv_v(QS_K(0.000005)) == QS_K(0.001));

    /* Clamping (and NaN to the empty end). */
    QS_CHECK(qs_battery_cell_ocv_v(QS_K(-0.1)) == QS_K(0.001));
    QS_CHECK(qs_battery_cell_ocv_v(QS_K(-0.0)) == QS_K(0.001));
    QS_CHECK(qs_battery_cell_ocv_v((qs_scalar)-INFINITY) == QS_K(0.001));
    QS_CHECK(qs_battery_cell_ocv_v((qs_scalar)NAN) == QS_K(0.001));
    QS_CHECK(qs_battery_cell_ocv_v(QS_K(1.0)) == QS_K(4.173));
    QS_CHECK(qs_battery_cell_ocv_v(QS_K(1.7)) == QS_K(4.173));
    QS_CHECK(qs_battery_cell_ocv_v((qs_scalar)INFINITY) == QS_K(4.173));

    /* Non-decreasing, and against the reference, on a fine grid. */
    int monotone = 1;
    double worst = 0.0;
    qs_scalar prev = qs_battery_cell_ocv_v(QS_K(0.0));
    for (int k = 1; k <= 200000; k++) {
        const qs_scalar s = (qs_scalar)((double)k / 200000.0);
        const qs_scalar v = qs_battery_cell_ocv_v(s);
        if (v < prev)
            monotone = 0;
        prev = v;
        const double e = fabs(d(v) - (double)ref_ocv((long double)s));
        if (e > worst)
            worst = e;
    }
    QS_CHECK(monotone);
    QS_CHECK_NEAR(worst, 0.0, tol_mid);
    printf("table: %zu points exact, grid worst |ocv - ref| %.3g V\n", REF_N, worst);
}

/* ---- init ---- */
static void test_init(void)
{
    qs_params p;
    qs_battery b;
    setup(&p, 4, 5.0, 0.02, 0.8, 0.8);
    QS_CHECK_INT(qs_battery_init(NULL, &p), QS_ERR_ARG);
    QS_CHECK_INT(qs_battery_init(&b, NULL), QS_ERR_ARG);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    QS_CHECK(!b.ideal);
    QS_CHECK_NEAR(d(b.capacity_c), 18000.0, 18000.0 * 2 * EPS);
    QS_CHECK_NEAR(d(b.inv_efficiency), 1.25, 1.25 * 2 * EPS);
    QS_CHECK_NEAR(d(b.v_full_v), 4 * 4.173, 16.692 * 2 * EPS);
    QS_CHECK_NEAR(d(b.voltage_v), 4 * 3.9782, 16.0 * 64 * EPS);
    QS_CHECK(d(b.current_a) == 0.0);
    QS_CHECK_INT(b.overloads, 0);
    QS_CHECK(!b.empty);
    QS_CHECK_NEAR(d(qs_battery_speed_scale(&b)), 3.9782 / 4.173, 64 * EPS);

    /* Ideal: the full pack's voltage whatever the soc. */
    setup(&p, 4, 0.0, 0.02, 0.3, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    QS_CHECK(b.ideal);
    QS_CHECK(b.voltage_v == b.v_full_v);
    QS_CHECK_NEAR(d(b.voltage_v), 16.692, 16.692 * 2 * EPS);
    QS_CHECK(qs_battery_speed_scale(&b) == QS_K(1.0));

    /* No cells: nothing reported, and the commands untouched. */
    setup(&p, 0, 5.0, 0.02, 1.0, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    qs_battery_step(&b, QS_K(500.0), QS_K(0.01));
    QS_CHECK(d(b.voltage_v) == 0.0 && d(b.current_a) == 0.0);
    QS_CHECK(qs_battery_speed_scale(&b) == QS_K(1.0));
    QS_CHECK(b.soc == QS_K(1.0));

    /* An empty pack at the start. */
    setup(&p, 4, 5.0, 0.02, 0.0, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    QS_CHECK(b.empty);
    QS_CHECK(b.voltage_v == QS_K(4.0) * QS_K(0.001));
}

/* ---- one step: the root, the limit, R = 0 ---- */
static void test_root(void)
{
    qs_params p;
    qs_battery b;
    setup(&p, 4, 5.0, 0.02, 0.8, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    const double v_oc = d(b.voltage_v);
    const double r = 0.02;
    const double p_lim = v_oc * v_oc / (4 * r); /* 3165.1 W */
    const double fracs[] = {0.0, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.8, 0.95, 0.999};
    for (size_t k = 0; k < sizeof fracs / sizeof fracs[0]; k++) {
        const double pe = fracs[k] * p_lim;
        QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
        qs_battery_step(&b, (qs_scalar)(0.8 * pe), QS_K(0.01));
        const double v = d(b.voltage_v), i = d(b.current_a);
        const double pe_in = d((qs_scalar)(0.8 * pe)) / 0.8;
        /* V = V_oc - (P / V) R and V I = P, to round-off; the upper root. */
        QS_CHECK_NEAR(v, v_oc - (pe_in / v) * r, 16 * EPS * v_oc);
        QS_CHECK_NEAR(v * i, pe_in, 16 * EPS * p_lim);
        QS_CHECK(v >= 0.5 * v_oc);
        QS_CHECK_INT(b.overloads, 0);
    }
    /* No load: exactly the open-circuit voltage (sqrt(V^2) == V in IEEE arithmetic). */
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    qs_battery_step(&b, QS_K(0.0), QS_K(0.01));
    QS_CHECK(d(b.voltage_v) == v_oc && d(b.current_a) == 0.0);

    /* Above the limit: V_oc / 2, I = V_oc / (2 R), counted every step. */
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    const double over[] = {1.01 * p_lim, 1.5 * p_lim, 1e7, (double)INFINITY};
    for (size_t k = 0; k < sizeof over / sizeof over[0]; k++) {
        const qs_scalar soc_before = b.soc;
        const double voc_k = 4 * d(qs_battery_cell_ocv_v(soc_before));
        qs_battery_step(&b, (qs_scalar)(0.8 * over[k]), QS_K(0.001));
        QS_CHECK(b.voltage_v == QS_K(0.5) * (QS_K(4.0) * qs_battery_cell_ocv_v(soc_before)));
        QS_CHECK_NEAR(d(b.current_a), voc_k / (2 * r), voc_k / (2 * r) * 4 * EPS);
        QS_CHECK_INT(b.overloads, k + 1);
        QS_CHECK(qs_isfinite(b.voltage_v) && qs_isfinite(b.current_a) && qs_isfinite(b.soc));
    }
    QS_CHECK_NEAR(d(qs_battery_speed_scale(&b)), d(b.voltage_v) / d(b.v_full_v), 4 * EPS);

    /* R = 0: no sag. */
    setup(&p, 4, 5.0, 0.0, 0.8, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    qs_battery_step(&b, QS_K(2000.0), QS_K(0.01));
    QS_CHECK(d(b.voltage_v) == v_oc);
    QS_CHECK_NEAR(d(b.current_a), 2500.0 / v_oc, 2500.0 / v_oc * 4 * EPS);
    QS_CHECK_INT(b.overloads, 0);
}

/* ---- constant current I: soc(t) = soc0 - I t / C, V = V_oc(soc) - I R ---- */
static void constant_current(double cur, qs_scalar dt, long steps)
{
    const double n = 4, cap = 5.0, r = 0.02, eta = 0.8;
    const double c = cap * 3600.0;
    qs_params p;
    qs_battery b;
    setup(&p, n, cap, r, 1.0, eta);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    /* The power that draws exactly I at the pack's present soc: P = I (V_oc - I R). */
    double worst_v = 0, worst_i = 0, worst_s = 0;
    for (long k = 0; k < steps; k++) {
        const double voc_now = n * d(qs_battery_cell_ocv_v(b.soc));
        qs_battery_step(&b, (qs_scalar)(eta * cur * (voc_now - cur * r)), dt);
        const double soc_before = 1.0 - cur * (double)k * d(dt) / c;
        const double soc_after = 1.0 - cur * (double)(k + 1) * d(dt) / c;
        const double v_ref = n * (double)ref_ocv((long double)soc_before) - cur * r;
        const double ev = fabs(d(b.voltage_v) - v_ref);
        const double ei = fabs(d(b.current_a) - cur);
        const double es = fabs(d(b.soc) - soc_after);
        worst_v = ev > worst_v ? ev : worst_v;
        worst_i = ei > worst_i ? ei : worst_i;
        worst_s = es > worst_s ? es : worst_s;
    }
    /* V: the root's round-off (~16 eps V_oc) plus the slope (<= 2.2 V per cell per unit
       soc above 0.19) times the soc's error; I: a few roundings; soc: Kahan's bound plus
       I's relative error over the drained fraction. */
    QS_CHECK_NEAR(worst_v, 0.0, 64 * EPS * 16.692);
    QS_CHECK_NEAR(worst_i, 0.0, 32 * EPS * cur);
    QS_CHECK_NEAR(worst_s, 0.0, 64 * EPS);
    QS_CHECK(!b.empty);
    QS_CHECK_INT(b.overloads, 0);
    printf("constant %.0f A, dt %g s, %ld steps: worst |V - ref| %.3g V, |I - I0| %.3g A, "
           "|soc - ref| %.3g\n",
           cur, d(dt), steps, worst_v, worst_i, worst_s);
}

static void test_constant_current(void)
{
    /* 10 C down to soc 0.2, clear of the curve's collapse. */
    constant_current(50.0, QS_K(0.01), 28800);
    /* Hover current at a 4 kHz step for 10 s: each step takes 1.4e-7 of soc, ~2 ulps of a
       float soc; uncompensated, the float build loses up to a quarter of each step. */
    constant_current(10.0, QS_K(0.00025), 40000);
}

/* ---- constant electrical power, against a finer integration ---- */
static void ref_vi(long double soc, long double n, long double r, long double pe, long double *v,
                   long double *i)
{
    const long double voc = n * ref_ocv(soc);
    *i = 2 * pe / (voc + sqrtl(voc * voc - 4 * r * pe));
    *v = voc - *i * r;
}

static void test_constant_power(void)
{
    const double n = 4, cap = 5.0, r = 0.02, eta = 0.8, pe = 600.0;
    const qs_scalar dt = QS_K(0.01);
    const long steps = 24000, sub = 16;
    const long double c = (long double)cap * 3600, h = (long double)dt / sub;
    qs_params p;
    qs_battery b;
    setup(&p, n, cap, r, 1.0, eta);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    const qs_scalar shaft = (qs_scalar)(eta * pe);
    const long double pe_in = (long double)shaft / (long double)eta;
    /* Two references in long double: the same explicit rule at dt (soc_e: the module to
       round-off), and the same at dt/16 (soc_f: close to the exact solution). */
    long double soc_e = 1, soc_f = 1, i_first = 0, i_last = 0;
    double worst_v = 0, worst_i = 0, worst_vf = 0;
    for (long k = 0; k < steps; k++) {
        long double v, i, vf, i_f;
        ref_vi(soc_e, n, r, pe_in, &v, &i);
        ref_vi(soc_f, n, r, pe_in, &vf, &i_f);
        qs_battery_step(&b, shaft, dt);
        const double ev = fabs(d(b.voltage_v) - (double)v);
        const double ei = fabs(d(b.current_a) - (double)i);
        const double evf = fabs(d(b.voltage_v) - (double)vf);
        worst_v = ev > worst_v ? ev : worst_v;
        worst_i = ei > worst_i ? ei : worst_i;
        worst_vf = evf > worst_vf ? evf : worst_vf;
        if (k == 0)
            i_first = i;
        i_last = i;
        soc_e -= i * (long double)dt / c;
        for (long j = 0; j < sub; j++) {
            long double vj, ij;
            ref_vi(soc_f, n, r, pe_in, &vj, &ij);
            soc_f -= ij * h / c;
        }
    }
    /* Against the same rule: round-off only (the slope, <= 1.6 V per cell per unit soc
       above soc 0.46, carries the soc's few-eps error into V). */
    QS_CHECK_NEAR(worst_v, 0.0, 64 * EPS * 16.692);
    QS_CHECK_NEAR(worst_i, 0.0, 64 * EPS * 40);
    QS_CHECK_NEAR(d(b.soc), (double)soc_e, 64 * EPS);
    /* Against the finer integration: Euler's global error, (dt/2) (I_end - I_start) / C
       (the current only rises, so the local errors add), grown at most by
       exp(t |dI/dsoc| / C) ~ 1.15 and 15/16 of it seen; bounded by 1.5 times it. V moves
       with soc by <= 1.2 n 1.6 V (the sag amplifies V_oc's change by V / (V - I R)). */
    const double e_soc = 1.5 * 0.5 * d(dt) * (double)((i_last - i_first) / c);
    QS_CHECK_NEAR(d(b.soc), (double)soc_f, e_soc + 64 * EPS);
    QS_CHECK_NEAR(worst_vf, 0.0, 1.2 * n * 1.6 * e_soc + 64 * EPS * 16.692);
    printf("constant %.0f W, %ld steps to soc %.4f: vs same rule |V| %.3g V, |I| %.3g A, "
           "|soc| %.3g; vs dt/16 |soc| %.3g (bound %.3g), |V| %.3g V\n",
           pe, steps, d(b.soc), worst_v, worst_i, fabs(d(b.soc) - (double)soc_e),
           fabs(d(b.soc) - (double)soc_f), e_soc, worst_vf);
}

/* ---- a full pack to empty at constant current: t = C / I within a step ---- */
static void test_discharge_time(void)
{
    const double n = 4, cap = 1.0, eta = 0.8, cur = 10.0;
    const qs_scalar dt = QS_K(0.01);
    qs_params p;
    qs_battery b;
    setup(&p, n, cap, 0.0, 1.0, eta);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    long k = 0;
    int early_empty = 0;
    while (!b.empty && k < 100000) {
        if (b.empty || !(b.soc > 0))
            early_empty = 1;
        const double voc_now = n * d(qs_battery_cell_ocv_v(b.soc));
        qs_battery_step(&b, (qs_scalar)(eta * cur * voc_now), dt);
        k++;
    }
    const double t_empty = (double)k * d(dt), t_ref = cap * 3600.0 / cur;
    QS_CHECK(!early_empty);
    QS_CHECK_NEAR(t_empty, t_ref, d(dt));
    QS_CHECK(b.empty && b.soc == QS_K(0.0));
    printf("discharge at %.0f A: empty after %ld steps = %.6f s, C / I = %.6f s\n", cur, k, t_empty,
           t_ref);
    /* It stays empty at the table's 0 % voltage, and a load changes nothing of that. */
    for (int j = 0; j < 10; j++)
        qs_battery_step(&b, QS_K(100.0), dt);
    QS_CHECK(b.empty && b.soc == QS_K(0.0));
    QS_CHECK(b.voltage_v == QS_K(4.0) * QS_K(0.001));
    QS_CHECK(qs_isfinite(b.current_a));

    /* With R > 0 an empty pack can give almost nothing: the limit, no NaN. */
    setup(&p, n, cap, 0.02, 0.0, eta);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    qs_battery_step(&b, QS_K(100.0), dt);
    QS_CHECK(b.voltage_v == QS_K(0.5) * (QS_K(4.0) * QS_K(0.001)));
    QS_CHECK_INT(b.overloads, 1);
    QS_CHECK(qs_isfinite(b.current_a) && b.soc == QS_K(0.0) && b.empty);
}

/* ---- the ideal supply ---- */
static void test_ideal(void)
{
    qs_params p;
    qs_battery b;
    setup(&p, 4, 0.0, 0.02, 0.5, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    const double shafts[] = {0.0, 100.0, 1000.0, 1e5, (double)NAN, -5.0};
    for (size_t k = 0; k < sizeof shafts / sizeof shafts[0]; k++) {
        qs_battery_step(&b, (qs_scalar)shafts[k], QS_K(0.01));
        const double s = isnan(shafts[k]) || shafts[k] < 0 ? 0.0 : d((qs_scalar)shafts[k]);
        const double want = s / (0.8 * 16.692);
        QS_CHECK(b.voltage_v == b.v_full_v);
        QS_CHECK_NEAR(d(b.current_a), want, want * 8 * EPS);
        QS_CHECK(qs_battery_speed_scale(&b) == QS_K(1.0));
    }
    QS_CHECK(b.soc == QS_K(0.5));
    QS_CHECK_INT(b.overloads, 0);
    QS_CHECK(!b.empty);
}

/* ---- NaN, negative and infinite power ---- */
static void test_bad_power(void)
{
    qs_params p;
    qs_battery b;
    setup(&p, 4, 5.0, 0.02, 0.8, 0.8);
    QS_CHECK_INT(qs_battery_init(&b, &p), QS_OK);
    const qs_scalar v_oc = b.voltage_v, soc0 = b.soc;
    const qs_scalar bad[] = {(qs_scalar)NAN, (qs_scalar)-NAN, QS_K(-1.0), QS_K(-0.0),
                             (qs_scalar)-INFINITY};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        qs_battery_step(&b, bad[k], QS_K(0.01));
        QS_CHECK(b.current_a == QS_K(0.0));
        QS_CHECK(b.voltage_v == v_oc);
        QS_CHECK(b.soc == soc0);
        QS_CHECK(b.soc_comp == QS_K(0.0));
    }
    QS_CHECK_INT(b.overloads, 0);
    /* +inf is a power beyond any pack: the limit, finite. */
    qs_battery_step(&b, (qs_scalar)INFINITY, QS_K(0.01));
    QS_CHECK_INT(b.overloads, 1);
    QS_CHECK(qs_isfinite(b.voltage_v) && qs_isfinite(b.current_a) && qs_isfinite(b.soc));
}

int main(void)
{
    printf("scalar: %s\n", QS_SCALAR_NAME);
    test_table();
    test_init();
    test_root();
    test_constant_current();
    test_constant_power();
    test_discharge_time();
    test_ideal();
    test_bad_power();
    return qs_test_finish("test_battery");
}
