#include "qs/wind.h"

#include "qs/explog.h"
#include "qs/rng.h"

#define WIND_PI 3.14159265358979323846
#define WIND_SQRT3 1.7320508075688772
/* sqrt(1/2) and 1 / (2 sqrt(2)): Cholesky factor of the stationary covariance (below). */
#define WIND_RSQRT2 0.70710678118654752
#define WIND_R2SQRT2 0.35355339059327376

/* MIL-F-8785C writes the low-altitude lengths in feet. */
#define WIND_FT_M 0.3048
/* The airspeed that carries the frozen field in still air (RotorPy's DrydenWind). */
#define WIND_V_MIN_M_S 1.0

/*
 * Normal pairs per step, in this order: (v: n1, n2), (w: n1, n2), (u: n, unused). Pairs
 * 0..2 give the stationary start, pairs 3k+3..3k+5 step k (k = 0, 1, ...). The layout is
 * fixed whichever sigmas are zero, so an axis's numbers never depend on another's.
 */
#define WIND_PAIRS_PER_STEP 3u

/*
 * With x = dt / T, the process noise of the lags is sigma^2 [[I0, I1], [I1, I2]],
 * I_m = int_0^x s^m e^{-2 s} ds (the covariance integral of the header with s = tau / T,
 * scaled by q K^2 / T = sigma^2). Only I0, I1 and the determinant D = I0 I2 - I1^2 are
 * needed (Cholesky), and the closed forms cancel catastrophically when x is small
 * (dt = 1 ms against T of minutes: x ~ 1e-5, 1 - e^{-2x} keeps 11 digits, D ~ x^4 / 12 none):
 *   I0 = e^{-x} sinh x                         sinh x = x + (sinh x - x)
 *   I1 = (1 - e^{-2x} (1 + 2x)) / 4            = x^2 sum_n (-2x)^n / (n! (n + 2))
 *   D  = e^{-2x} (sinh x - x)(sinh x + x) / 4  = ((1 - e^{-2x})^2 - 4 x^2 e^{-2x}) / 16
 * sinh x - x = sum_{k>=1} x^{2k+1} / (2k+1)! has positive terms (no cancellation); it is
 * used below x = 2 (14 terms: remainder < 1e-22 relative), the closed forms above, where
 * they lose at most about a bit. I1's alternating series is used below x = 0.5 (21 terms,
 * remainder < 1e-18; its terms grow to at most twice the sum); its closed form above loses
 * at most 2 bits.
 */
#define WIND_SINH_SERIES_X 2.0
#define WIND_SINH_TERMS 14
#define WIND_I1_SERIES_X 0.5
#define WIND_I1_TERMS 20

typedef struct wind_cov {
    double i0, i1, det;
} wind_cov;

static double sinh_minus_x(double x)
{
    const double x2 = x * x;
    double term = x * x2 / 6.0, sum = term;
    for (int k = 2; k <= WIND_SINH_TERMS; k++) {
        term *= x2 / ((double)(2 * k) * (double)(2 * k + 1));
        sum += term;
    }
    return sum;
}

/* e = e^{-x}, the lags' decay over the step. */
static wind_cov noise_cov(double x, double e)
{
    wind_cov c;
    const double e2 = e * e;
    if (x < WIND_SINH_SERIES_X) {
        const double shx = sinh_minus_x(x);
        c.i0 = e * (x + shx);
        c.det = 0.25 * e2 * shx * (2.0 * x + shx);
    } else {
        c.i0 = 0.5 * (1.0 - e2);
        c.det = ((1.0 - e2) * (1.0 - e2) - 4.0 * x * x * e2) / 16.0;
    }
    if (x < WIND_I1_SERIES_X) {
        double term = 1.0, sum = 0.5;
        for (int n = 1; n <= WIND_I1_TERMS; n++) {
            term *= -2.0 * x / (double)n;
            sum += term / (double)(n + 2);
        }
        c.i1 = x * x * sum;
    } else {
        c.i1 = 0.25 * (1.0 - e2 * (1.0 + 2.0 * x));
    }
    return c;
}

static void init_dryden2(qs_dryden2 *f, double sigma_m_s, double x, const double n[2])
{
    const double e = qs_exp(-x);
    const wind_cov c = noise_cov(x, e);
    f->a = e;
    f->b = e * x;
    if (c.i0 > 0) {
        const double r = sqrt(c.i0);
        f->l11 = sigma_m_s * r;
        f->l21 = sigma_m_s * c.i1 / r;
        /* det >= 0 in exact arithmetic; the guard only keeps sqrt's argument so. */
        f->l22 = c.det > 0 ? sigma_m_s * sqrt(c.det / c.i0) : 0.0;
    } else {
        /* x so small it underflowed: the step adds no noise. */
        f->l11 = f->l21 = f->l22 = 0.0;
    }
    /* Stationary covariance sigma^2 [[1/2, 1/4], [1/4, 1/4]] (I_m at x = infinity): its
       Cholesky factor sigma [[1/sqrt2, 0], [1/(2 sqrt2), 1/(2 sqrt2)]]. */
    f->z1 = sigma_m_s * WIND_RSQRT2 * n[0];
    f->z2 = sigma_m_s * WIND_R2SQRT2 * (n[0] + n[1]);
}

static double dryden2_out(const qs_dryden2 *f)
{
    return WIND_SQRT3 * f->z1 + (1.0 - WIND_SQRT3) * f->z2; /* y = sqrt(3) z1 + (1 - sqrt(3)) z2 */
}

static void dryden2_step(qs_dryden2 *f, const double n[2])
{
    const double z1 = f->a * f->z1 + f->l11 * n[0];
    f->z2 = f->b * f->z1 + f->a * f->z2 + f->l21 * n[0] + f->l22 * n[1];
    f->z1 = z1;
}

/* mean + gust, the gust turned from (u, v, w) to the world: u along u_dir, v = z x u. */
static void set_output(qs_wind *w)
{
    const double gu = w->u_z, gv = dryden2_out(&w->v), gw = dryden2_out(&w->w);
    const double cx = w->u_dir[0], cy = w->u_dir[1];
    w->wind_w_m_s[0] = (qs_scalar)(w->mean_w_m_s[0] + (gu * cx - gv * cy));
    w->wind_w_m_s[1] = (qs_scalar)(w->mean_w_m_s[1] + (gu * cy + gv * cx));
    w->wind_w_m_s[2] = (qs_scalar)(w->mean_w_m_s[2] + gw);
}

void qs_dryden_lengths(double alt_m, double length_m[3])
{
    /* h / (0.177 + 0.000823 h)^1.2 is linear in h's unit, so only the sum needs feet. */
    const double base = 0.177 + 0.000823 * (alt_m / WIND_FT_M);
    length_m[0] = length_m[1] = alt_m * qs_exp(-1.2 * qs_log(base));
    length_m[2] = alt_m;
}

double qs_dryden_psd(int axis, double w_rad_s, double sigma_m_s, double length_m,
                     double airspeed_m_s)
{
    const double r = length_m * w_rad_s / airspeed_m_s, r2 = r * r;
    const double s2 = sigma_m_s * sigma_m_s * length_m / (WIND_PI * airspeed_m_s);
    if (axis == 0)
        return 2.0 * s2 / (1.0 + r2);
    if (axis == 1 || axis == 2)
        return s2 * (1.0 + 3.0 * r2) / ((1.0 + r2) * (1.0 + r2));
    return (double)NAN;
}

qs_err qs_wind_init(qs_wind *w, const qs_params *p, qs_scalar dt_s, uint64_t seed)
{
    if (w == NULL || p == NULL || !qs_isfinite(dt_s) || !(dt_s > 0))
        return QS_ERR_ARG;
    const double mean[3] = { (double)p->wind_x_m_s, (double)p->wind_y_m_s,
                             (double)p->wind_z_m_s };
    const double sigma[3] = { (double)p->turb_sigma_u_m_s, (double)p->turb_sigma_v_m_s,
                              (double)p->turb_sigma_w_m_s };
    const double alt_m = (double)p->turb_alt_m;
    bool turbulent = false;
    for (int i = 0; i < 3; i++) {
        /* qs_params_validate refuses these too; checked so no NaN reaches the state. */
        if (!isfinite(mean[i]) || !isfinite(sigma[i]) || sigma[i] < 0)
            return QS_ERR_ARG;
        turbulent = turbulent || sigma[i] > 0;
    }
    if (turbulent && !(isfinite(alt_m) && alt_m > 0))
        return QS_ERR_ARG;

    *w = (qs_wind){ 0 };
    w->turbulent = turbulent;
    w->stream = qs_rng_stream(seed, QS_RNG_STREAM_TURBULENCE);
    for (int i = 0; i < 3; i++) {
        w->mean_w_m_s[i] = mean[i];
    }
    /* Scaled by the larger component so that neither square under- or overflows. */
    const double ax = fabs(mean[0]), ay = fabs(mean[1]), m = ax > ay ? ax : ay;
    if (m > 0) {
        const double hx = mean[0] / m, hy = mean[1] / m, h = sqrt(hx * hx + hy * hy);
        w->u_dir[0] = hx / h;
        w->u_dir[1] = hy / h;
    } else {
        w->u_dir[0] = 1.0;
        w->u_dir[1] = 0.0;
    }
    const double speed = sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    w->airspeed_m_s = speed > WIND_V_MIN_M_S ? speed : WIND_V_MIN_M_S;

    if (!turbulent) {
        set_output(w);
        return QS_OK;
    }
    qs_dryden_lengths(alt_m, w->length_m);
    double n[2 * WIND_PAIRS_PER_STEP];
    for (unsigned k = 0; k < WIND_PAIRS_PER_STEP; k++)
        qs_rng_gauss2_at(w->stream, w->samples++, &n[2 * k]);
    const double dt = (double)dt_s, v = w->airspeed_m_s;
    init_dryden2(&w->v, sigma[1], dt * v / w->length_m[1], &n[0]);
    init_dryden2(&w->w, sigma[2], dt * v / w->length_m[2], &n[2]);
    const double xu = dt * v / w->length_m[0];
    w->u_a = qs_exp(-xu);
    /* 1 - a^2 = 2 I0 without the cancellation (noise_cov). */
    w->u_b = sigma[0] * sqrt(2.0 * noise_cov(xu, w->u_a).i0);
    w->u_z = sigma[0] * n[4];
    set_output(w);
    return QS_OK;
}

void qs_wind_step(qs_wind *w)
{
    if (!w->turbulent)
        return;
    double n[2 * WIND_PAIRS_PER_STEP];
    for (unsigned k = 0; k < WIND_PAIRS_PER_STEP; k++)
        qs_rng_gauss2_at(w->stream, w->samples++, &n[2 * k]);
    dryden2_step(&w->v, &n[0]);
    dryden2_step(&w->w, &n[2]);
    w->u_z = w->u_a * w->u_z + w->u_b * n[4];
    set_output(w);
}
