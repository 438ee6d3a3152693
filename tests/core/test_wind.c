/*
 * qs/wind.h: mean wind plus Dryden turbulence.
 *
 * The references are independent of the module: MIL-F-8785C's scale lengths evaluated here
 * in feet with libm's pow; its PSDs written here in spatial frequency (rad/m, the
 * standard's own form) and turned into temporal frequency; the Dryden autocorrelations
 * (e^{-r/L} for u, (1 - r / (2L)) e^{-r/L} for v, w); the discrete process-noise
 * covariance by Gauss-Legendre quadrature of its defining integral in long double; libm's
 * exp and expm1. The spectra are estimated with a Welch estimator written here (Hann
 * window, radix-2 FFT).
 *
 * The statistical checks use fixed seeds, so they are deterministic: each bound is the
 * stated number of standard errors of the statistic (computed from the process's own
 * correlation), and a pass is a pass on every IEEE 754 platform (the stream is bit-exact).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"
#include "qs/wind.h"
#include "qs_test.h"

#define PI 3.14159265358979323846
#define FT_M 0.3048

static qs_params make_params(double mx, double my, double mz, double su, double sv,
                             double sw, double alt_m)
{
    qs_params p;
    QS_CHECK(qs_params_preset("paper-table1", &p) == QS_OK);
    p.wind_x_m_s = (qs_scalar)mx;
    p.wind_y_m_s = (qs_scalar)my;
    p.wind_z_m_s = (qs_scalar)mz;
    p.turb_sigma_u_m_s = (qs_scalar)su;
    p.turb_sigma_v_m_s = (qs_scalar)sv;
    p.turb_sigma_w_m_s = (qs_scalar)sw;
    p.turb_alt_m = (qs_scalar)alt_m;
    QS_CHECK(qs_params_validate(&p, false, NULL) == QS_OK);
    return p;
}

/* ---- references ---- */

/* MIL-F-8785C low altitude, in the standard's feet: L_w = h, L_u = L_v = h / (0.177 +
   0.000823 h)^1.2. */
static void ref_lengths(double alt_m, double l[3])
{
    const double h_ft = alt_m / FT_M;
    l[0] = l[1] = FT_M * h_ft / pow(0.177 + 0.000823 * h_ft, 1.2);
    l[2] = FT_M * h_ft;
}

/* MIL-F-8785C's Dryden forms in spatial frequency Omega (rad/m), variance = integral over
   Omega from 0 to infinity; Phi(w) = Phi(Omega = w / V) / V for the frozen field. */
static double ref_psd(int axis, double w_rad_s, double sigma, double l_m, double v_m_s)
{
    const double om = w_rad_s / v_m_s, lo = l_m * om;
    double phi;
    if (axis == 0)
        phi = sigma * sigma * 2.0 * l_m / PI / (1.0 + lo * lo);
    else
        phi = sigma * sigma * l_m / PI * (1.0 + 3.0 * lo * lo) / pow(1.0 + lo * lo, 2.0);
    return phi / v_m_s;
}

/* Dryden autocorrelation coefficient at separation tau / T (T = L / V). */
static double ref_rho(int axis, double s)
{
    return axis == 0 ? exp(-s) : (1.0 - 0.5 * s) * exp(-s);
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, long double). */
#define GL_N 12
static long double gl_x[GL_N], gl_w[GL_N];
static void gl_init(void)
{
    for (int i = 0; i < GL_N; i++) {
        long double z = cosl(3.14159265358979323846264L * ((long double)i + 0.75L) /
                             ((long double)GL_N + 0.5L));
        long double dp = 1.0L;
        for (int it = 0; it < 100; it++) {
            long double p0 = 1.0L, p1 = z;
            for (int k = 2; k <= GL_N; k++) {
                const long double p2 = ((2.0L * (long double)k - 1.0L) * z * p1 -
                                        ((long double)k - 1.0L) * p0) / (long double)k;
                p0 = p1;
                p1 = p2;
            }
            dp = (long double)GL_N * (z * p1 - p0) / (z * z - 1.0L);
            const long double dz = p1 / dp;
            z -= dz;
            if (fabsl(dz) < 1e-30L)
                break;
        }
        gl_x[i] = z;
        gl_w[i] = 2.0L / ((1.0L - z * z) * dp * dp);
    }
}

/* int_0^x s^m e^{-2s} ds, composite Gauss-Legendre (panels <= 1/8; e^{-2s} below 1e-35
   of the integral beyond s = 40). */
static long double ref_moment(int m, long double x)
{
    const long double top = x < 40.0L ? x : 40.0L;
    const int panels = (int)ceill(top * 8.0L);
    const long double h = top / (long double)(panels > 0 ? panels : 1);
    long double sum = 0.0L;
    for (int j = 0; j < (panels > 0 ? panels : 1); j++) {
        const long double c = h * ((long double)j + 0.5L);
        for (int i = 0; i < GL_N; i++) {
            const long double s = c + 0.5L * h * gl_x[i];
            long double f = expl(-2.0L * s);
            for (int k = 0; k < m; k++)
                f *= s;
            sum += gl_w[i] * f;
        }
    }
    return 0.5L * h * sum;
}

/* ---- (a) scale lengths ---- */
static void test_lengths(void)
{
    static const double alts[] = { 0.5, 2.0, 3.0, 10.0, 50.0, 150.0, 304.8 };
    for (size_t i = 0; i < sizeof alts / sizeof alts[0]; i++) {
        double got[3], want[3];
        qs_dryden_lengths(alts[i], got);
        ref_lengths(alts[i], want);
        for (int k = 0; k < 3; k++)
            QS_CHECK_REL(got[k], want[k], 1e-13);
        QS_CHECK(got[2] == alts[i]); /* L_w = h exactly */
    }
    /* h = 10 m = 32.808 ft: 0.177 + 0.000823 * 32.808 = 0.2040, ^1.2 = 0.14845, so
       L_u = 221.0 ft = 67.37 m. At 1000 ft the base is 1: L_u = h. */
    double l[3];
    qs_dryden_lengths(10.0, l);
    QS_CHECK_NEAR(l[0], 67.37, 0.01);
    QS_CHECK_NEAR(l[1], 67.37, 0.01);
    printf("lengths: h = 10 m: L_u = L_v = %.4f m, L_w = %g m\n", l[0], l[2]);
    qs_dryden_lengths(304.8, l);
    QS_CHECK_REL(l[0], 304.8, 1e-13);
}

/* ---- arguments ---- */
static void test_args(void)
{
    const qs_params p = make_params(1, 2, 0, 1, 1, 1, 10);
    qs_wind w;
    QS_CHECK(qs_wind_init(NULL, &p, QS_K(0.01), 1) == QS_ERR_ARG);
    QS_CHECK(qs_wind_init(&w, NULL, QS_K(0.01), 1) == QS_ERR_ARG);
    QS_CHECK(qs_wind_init(&w, &p, QS_K(0.0), 1) == QS_ERR_ARG);
    QS_CHECK(qs_wind_init(&w, &p, QS_K(-0.01), 1) == QS_ERR_ARG);
    QS_CHECK(qs_wind_init(&w, &p, (qs_scalar)NAN, 1) == QS_ERR_ARG);
    QS_CHECK(qs_wind_init(&w, &p, (qs_scalar)INFINITY, 1) == QS_ERR_ARG);
    qs_params q = p;
    q.turb_sigma_v_m_s = QS_K(-1.0);
    QS_CHECK(qs_wind_init(&w, &q, QS_K(0.01), 1) == QS_ERR_ARG);
    q = p;
    q.wind_x_m_s = (qs_scalar)NAN;
    QS_CHECK(qs_wind_init(&w, &q, QS_K(0.01), 1) == QS_ERR_ARG);
    q = p;
    q.turb_alt_m = QS_K(0.0);
    QS_CHECK(qs_wind_init(&w, &q, QS_K(0.01), 1) == QS_ERR_ARG);
    QS_CHECK(qs_wind_init(&w, &p, QS_K(0.01), 1) == QS_OK);
    QS_CHECK(isnan(qs_dryden_psd(3, 1.0, 1.0, 10.0, 5.0)));
}

/* ---- (b) no turbulence: the mean, exactly, every step ---- */
static void test_no_turbulence(void)
{
    static const double means[][3] = { { 0, 0, 0 }, { 3.5, -2.25, 0.75 }, { 0, 0, -4 } };
    for (size_t m = 0; m < sizeof means / sizeof means[0]; m++) {
        const qs_params p = make_params(means[m][0], means[m][1], means[m][2], 0, 0, 0, 10);
        qs_wind w;
        QS_CHECK(qs_wind_init(&w, &p, QS_K(0.001), 7) == QS_OK);
        QS_CHECK(!w.turbulent);
        long bad = 0;
        for (int k = 0; k < 1000; k++) {
            bad += w.wind_w_m_s[0] != p.wind_x_m_s || w.wind_w_m_s[1] != p.wind_y_m_s ||
                   w.wind_w_m_s[2] != p.wind_z_m_s;
            qs_wind_step(&w);
        }
        QS_CHECK_INT(bad, 0);
        QS_CHECK_INT(w.samples, 0);
    }
    /* Still air: V = 1 m/s, u along world x. A vertical-only mean: u still along x. */
    const qs_params still = make_params(0, 0, 0, 1, 1, 1, 10);
    qs_wind w;
    QS_CHECK(qs_wind_init(&w, &still, QS_K(0.01), 1) == QS_OK);
    QS_CHECK(w.turbulent && w.airspeed_m_s == 1.0 && w.u_dir[0] == 1.0 && w.u_dir[1] == 0.0);
    const qs_params up = make_params(0, 0, 3, 1, 1, 1, 10);
    QS_CHECK(qs_wind_init(&w, &up, QS_K(0.01), 1) == QS_OK);
    QS_CHECK(w.airspeed_m_s == 3.0 && w.u_dir[0] == 1.0 && w.u_dir[1] == 0.0);
    const qs_params slant = make_params(3, 4, 12, 1, 1, 1, 10);
    QS_CHECK(qs_wind_init(&w, &slant, QS_K(0.01), 1) == QS_OK);
    QS_CHECK(w.airspeed_m_s == 13.0);
    QS_CHECK_NEAR(w.u_dir[0], 0.6, 1e-15);
    QS_CHECK_NEAR(w.u_dir[1], 0.8, 1e-15);
}

/* ---- (c) determinism ---- */
static void test_determinism(void)
{
    const qs_params p = make_params(4, -3, 0.5, 1.5, 1.0, 0.7, 20);
    qs_wind a, b, c;
    QS_CHECK(qs_wind_init(&a, &p, QS_K(0.005), 1234) == QS_OK);
    QS_CHECK(qs_wind_init(&b, &p, QS_K(0.005), 1234) == QS_OK);
    QS_CHECK(qs_wind_init(&c, &p, QS_K(0.005), 1235) == QS_OK);
    long diff_same = 0, same_other = 0;
    for (int k = 0; k < 20000; k++) {
        diff_same += memcmp(a.wind_w_m_s, b.wind_w_m_s, sizeof a.wind_w_m_s) != 0;
        for (int i = 0; i < 3; i++)
            same_other += a.wind_w_m_s[i] == c.wind_w_m_s[i];
        qs_wind_step(&a);
        qs_wind_step(&b);
        qs_wind_step(&c);
    }
    QS_CHECK_INT(diff_same, 0);
    QS_CHECK_INT(same_other, 0);
    QS_CHECK_INT(a.samples, 3 + 3 * 20000);
}

/* ---- the discretisation's coefficients against the quadrature of their definition ---- */
static void test_coefficients(void)
{
    /* L_w = 10 m, V = 10 m/s: x_w = dt / T_w = dt. Across both series/closed-form seams. */
    static const double dts[] = { 1e-7, 1e-5, 1e-3, 0.05, 0.3, 0.499, 0.5, 0.501, 1.0,
                                  1.999, 2.0, 2.001, 5.0, 20.0, 100.0 };
    const double sigma = 1.5;
    double worst[4] = { 0 };
    for (size_t i = 0; i < sizeof dts / sizeof dts[0]; i++) {
        const qs_params p = make_params(10, 0, 0, sigma, sigma, sigma, 10);
        qs_wind w;
        const qs_scalar dt = (qs_scalar)dts[i];
        QS_CHECK(qs_wind_init(&w, &p, dt, 3) == QS_OK);
        /* The module's own x, bit for bit (the same expression). */
        const double x = (double)dt * w.airspeed_m_s / w.length_m[2];
        const long double q0 = ref_moment(0, x), q1 = ref_moment(1, x),
                          q2 = ref_moment(2, x);
        const long double s = sigma, l11 = s * sqrtl(q0), l21 = s * q1 / sqrtl(q0),
                          l22 = s * sqrtl((q0 * q2 - q1 * q1) / q0);
        const double e[4] = { fabs(w.w.l11 / (double)l11 - 1.0),
                              fabs(w.w.l21 / (double)l21 - 1.0),
                              fabs(w.w.l22 / (double)l22 - 1.0),
                              fabs(w.w.a / exp(-x) - 1.0) };
        for (int k = 0; k < 4; k++) {
            QS_CHECK(e[k] <= 4e-15);
            if (e[k] > worst[k])
                worst[k] = e[k];
        }
        QS_CHECK(w.w.b == w.w.a * x);
        /* u: b = sigma sqrt(1 - a^2), 1 - a^2 = -expm1(-2 x_u) without cancellation. */
        const double xu = (double)dt * w.airspeed_m_s / w.length_m[0];
        QS_CHECK_REL(w.u_a, exp(-xu), 4e-16);
        QS_CHECK_REL(w.u_b, sigma * sqrt(-expm1(-2.0 * xu)), 4e-15);
    }
    printf("coefficients: worst relative error l11 %.2g, l21 %.2g, l22 %.2g, a %.2g\n",
           worst[0], worst[1], worst[2], worst[3]);
}

/* ---- no start transient: the first values and the first step, over many seeds ---- */
static void test_stationary_start(void)
{
    /* dt = 1 ms, V = 5 m/s, h = 10 m: x_u = 7e-5, x_w = 5e-4 (the small-x branches). */
    const double sig[3] = { 2.0, 1.5, 1.0 };
    const qs_params p = make_params(5, 0, 0, sig[0], sig[1], sig[2], 10);
    const int n = 20000;
    double s0[3] = { 0 }, s1[3] = { 0 }, sd[3] = { 0 }, l[3];
    qs_dryden_lengths(10.0, l);
    for (int j = 0; j < n; j++) {
        qs_wind w;
        QS_CHECK(qs_wind_init(&w, &p, QS_K(0.001), (uint64_t)j * 7919u + 11u) == QS_OK);
        double g0[3], g1[3];
        for (int i = 0; i < 3; i++)
            g0[i] = (double)w.wind_w_m_s[i] - (i == 0 ? 5.0 : 0.0);
        qs_wind_step(&w);
        for (int i = 0; i < 3; i++) {
            g1[i] = (double)w.wind_w_m_s[i] - (i == 0 ? 5.0 : 0.0);
            s0[i] += g0[i] * g0[i];
            s1[i] += g1[i] * g1[i];
            sd[i] += (g1[i] - g0[i]) * (g1[i] - g0[i]);
        }
    }
    /* Variances: standard error sigma^2 sqrt(2 / n) (independent seeds). The one-step
       increment's variance is 2 sigma^2 (1 - rho(dt)), its standard error that times
       sqrt(2 / n); 1 - rho by expm1 so the reference does not cancel. 4 standard errors. */
    const double se = sqrt(2.0 / n);
    for (int i = 0; i < 3; i++) {
        const double v2 = sig[i] * sig[i], s = 0.001 * 5.0 / l[i];
        const double one_m_rho = i == 0 ? -expm1(-s) : -expm1(-s) + 0.5 * s * exp(-s);
        const double inc = 2.0 * v2 * one_m_rho;
        QS_CHECK_NEAR(s0[i] / n, v2, 4.0 * se * v2);
        QS_CHECK_NEAR(s1[i] / n, v2, 4.0 * se * v2);
        QS_CHECK_NEAR(sd[i] / n, inc, 4.0 * se * inc);
        printf("start, axis %d: var(t0)/sigma^2 - 1 = %+.4f, var(t1) %+.4f, increment %+.4f"
               " (4 SE = %.4f)\n", i, s0[i] / n / v2 - 1.0, s1[i] / n / v2 - 1.0,
               sd[i] / n / inc - 1.0, 4.0 * se);
    }
}

/* ---- long runs ---- */
#define RUN_LOG2 20
#define RUN_N (1L << RUN_LOG2)
static double run_g[3][RUN_N];

/* Gust (u, v, w) of a run with the mean along +x: wind minus the mean. */
static void run(const qs_params *p, double dt_s, uint64_t seed)
{
    qs_wind w;
    QS_CHECK(qs_wind_init(&w, p, (qs_scalar)dt_s, seed) == QS_OK);
    QS_CHECK(w.u_dir[0] == 1.0 && w.u_dir[1] == 0.0);
    const double mean[3] = { (double)p->wind_x_m_s, (double)p->wind_y_m_s,
                             (double)p->wind_z_m_s };
    for (long k = 0; k < RUN_N; k++) {
        for (int i = 0; i < 3; i++)
            run_g[i][k] = (double)w.wind_w_m_s[i] - mean[i];
        qs_wind_step(&w);
    }
}

/* ---- (d) variance, (g) autocorrelation of u ---- */
static void test_variance_autocorr(void)
{
    /* dt = 0.1 s, V = 20 m/s, h = 10 m: T_u = T_v = 3.37 s, T_w = 0.5 s; ~1e5 s of air. */
    const double sig[3] = { 2.0, 1.5, 1.0 }, dt = 0.1, v = 20.0;
    const qs_params p = make_params(v, 0, 0, sig[0], sig[1], sig[2], 10);
    double l[3];
    qs_dryden_lengths(10.0, l);
    run(&p, dt, 42);
    for (int i = 0; i < 3; i++) {
        double s2 = 0;
        for (long k = 0; k < RUN_N; k++)
            s2 += run_g[i][k] * run_g[i][k];
        s2 /= (double)RUN_N;
        /* The mean is known (0), so var(s2) = 2 sigma^4 sum_k rho_k^2 / N over all lags. */
        const double t_steps = l[i] / (v * dt);
        double rho2 = 1.0;
        for (long k = 1; (double)k < 60.0 * t_steps; k++) {
            const double r = ref_rho(i, (double)k / t_steps);
            rho2 += 2.0 * r * r;
        }
        const double se = sqrt(2.0 * rho2 / (double)RUN_N);
        const double v2 = sig[i] * sig[i];
        QS_CHECK_NEAR(s2, v2, 4.0 * se * v2);
        printf("variance, axis %d: s^2/sigma^2 - 1 = %+.4f = %+.2f SE (SE %.4f, bound 4 SE)\n",
               i, s2 / v2 - 1.0, (s2 / v2 - 1.0) / se, se);
    }
    /* Autocorrelation of u at lags of about T/2, T, 2T: e^{-k dt V / L}; Bartlett's variance
       of the sample autocorrelation of an AR(1) with a = e^{-dt V / L}. */
    const double a = exp(-dt * v / l[0]);
    double r0 = 0;
    for (long k = 0; k < RUN_N; k++)
        r0 += run_g[0][k] * run_g[0][k];
    static const double lags_t[] = { 0.5, 1.0, 2.0 };
    for (int j = 0; j < 3; j++) {
        const long lag = lround(lags_t[j] * l[0] / (v * dt));
        double r = 0;
        for (long k = 0; k + lag < RUN_N; k++)
            r += run_g[0][k] * run_g[0][k + lag];
        r /= r0;
        const double want = exp(-(double)lag * dt * v / l[0]), a2k = pow(a, 2.0 * (double)lag);
        const double var = ((1.0 + a * a) * (1.0 - a2k) / (1.0 - a * a) - 2.0 * (double)lag * a2k) /
                           (double)RUN_N;
        QS_CHECK_NEAR(r, want, 4.0 * sqrt(var));
        printf("autocorrelation u, lag %ld (%.1f T): %.4f vs %.4f, error %+.4f = %+.2f SE\n", lag,
               lags_t[j], r, want, r - want, (r - want) / sqrt(var));
    }
}

/* ---- (e) power spectral density, Welch ---- */
#define SEG_LOG2 15
#define SEG (1L << SEG_LOG2)
static double fft_re[SEG], fft_im[SEG], tw_re[SEG / 2], tw_im[SEG / 2], hann[SEG];

/* In-place radix-2 decimation-in-time FFT, X_k = sum x_n e^{-2 pi i k n / SEG}. */
static void fft(double *re, double *im)
{
    for (long i = 1, j = 0; i < SEG; i++) {
        long bit = SEG >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j |= bit;
        if (i < j) {
            double t = re[i];
            re[i] = re[j];
            re[j] = t;
            t = im[i];
            im[i] = im[j];
            im[j] = t;
        }
    }
    for (long len = 2; len <= SEG; len <<= 1) {
        const long half = len >> 1, step = SEG / len;
        for (long s = 0; s < SEG; s += len) {
            for (long k = 0; k < half; k++) {
                const double wr = tw_re[k * step], wi = tw_im[k * step];
                const long a = s + k, b = a + half;
                const double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
            }
        }
    }
}

/* Bands of w T for the comparison; aliasing of the continuous PSD stays below ~1 % up to a
   tenth of the Nyquist frequency, so a band ending above that is left out. */
static const double band_edges[] = { 0.1, 1.0, 3.0, 10.0, 30.0, 100.0 };
#define NBANDS (sizeof band_edges / sizeof band_edges[0] - 1)

/* One-sided PSD in (m/s)^2 per rad/s at w_k = 2 pi k / (SEG dt), k = 0..SEG/2, of the three
   axes of a run of PSD_N samples drawn here (streamed: SEG samples per axis in memory):
   Hann window, 50 % overlap, averaged periodograms. Phi = dt |X|^2 /
   (pi sum w^2) makes sum Phi dw over the one-sided bins the variance. Also, per axis and
   band (band_of: -1 outside every band), the band sum's mean and its standard error over
   the segments: sd / sqrt(K) * sqrt(1 + 2 c^2), c the window's 50 % overlap correlation
   (1/6 for Hann; the neighbours' share of the estimate's variance). */
static double psd_est[3][SEG / 2 + 1];
static int band_of[3][SEG / 2 + 1];
static double band_mean[3][NBANDS], band_se[3][NBANDS];
#define PSD_N (1L << 22)
static double seg_g[3][SEG];
static void welch(const qs_params *p, double dt_s, uint64_t seed)
{
    double w2 = 0, wov = 0;
    for (long n = 0; n < SEG; n++) {
        hann[n] = 0.5 - 0.5 * cos(2.0 * PI * (double)n / (double)SEG);
        w2 += hann[n] * hann[n];
    }
    for (long n = 0; n < SEG / 2; n++)
        wov += hann[n] * hann[n + SEG / 2];
    for (long k = 0; k < SEG / 2; k++) {
        tw_re[k] = cos(2.0 * PI * (double)k / (double)SEG);
        tw_im[k] = -sin(2.0 * PI * (double)k / (double)SEG);
    }
    const double scale = dt_s / (PI * w2);
    double bsum[3][NBANDS] = { { 0 } }, bsum2[3][NBANDS] = { { 0 } };
    memset(psd_est, 0, sizeof psd_est);
    qs_wind w;
    QS_CHECK(qs_wind_init(&w, p, (qs_scalar)dt_s, seed) == QS_OK);
    QS_CHECK(w.u_dir[0] == 1.0 && w.u_dir[1] == 0.0);
    const double mean[3] = { (double)p->wind_x_m_s, (double)p->wind_y_m_s,
                             (double)p->wind_z_m_s };
    long segs = 0;
    for (long s0 = 0; s0 + SEG <= PSD_N; s0 += SEG / 2, segs++) {
        /* The second half of the last segment is the first of this one. */
        const long keep = s0 == 0 ? 0 : SEG / 2;
        for (int i = 0; i < 3; i++)
            memmove(seg_g[i], seg_g[i] + SEG / 2, (size_t)keep * sizeof seg_g[i][0]);
        for (long n = keep; n < SEG; n++) {
            for (int i = 0; i < 3; i++)
                seg_g[i][n] = (double)w.wind_w_m_s[i] - mean[i];
            qs_wind_step(&w);
        }
        double seg[3][NBANDS] = { { 0 } };
        /* u + i v in one transform, separated by conjugate symmetry; w alone. */
        for (long n = 0; n < SEG; n++) {
            fft_re[n] = hann[n] * seg_g[0][n];
            fft_im[n] = hann[n] * seg_g[1][n];
        }
        fft(fft_re, fft_im);
        for (long k = 0; k <= SEG / 2; k++) {
            const long m = (SEG - k) % SEG;
            const double ur = 0.5 * (fft_re[k] + fft_re[m]), ui = 0.5 * (fft_im[k] - fft_im[m]);
            const double vr = 0.5 * (fft_im[k] + fft_im[m]), vi = -0.5 * (fft_re[k] - fft_re[m]);
            const double pu = scale * (ur * ur + ui * ui), pv = scale * (vr * vr + vi * vi);
            psd_est[0][k] += pu;
            psd_est[1][k] += pv;
            if (band_of[0][k] >= 0)
                seg[0][band_of[0][k]] += pu;
            if (band_of[1][k] >= 0)
                seg[1][band_of[1][k]] += pv;
        }
        for (long n = 0; n < SEG; n++) {
            fft_re[n] = hann[n] * seg_g[2][n];
            fft_im[n] = 0.0;
        }
        fft(fft_re, fft_im);
        for (long k = 0; k <= SEG / 2; k++) {
            const double pw = scale * (fft_re[k] * fft_re[k] + fft_im[k] * fft_im[k]);
            psd_est[2][k] += pw;
            if (band_of[2][k] >= 0)
                seg[2][band_of[2][k]] += pw;
        }
        for (int i = 0; i < 3; i++)
            for (size_t b = 0; b < NBANDS; b++) {
                bsum[i][b] += seg[i][b];
                bsum2[i][b] += seg[i][b] * seg[i][b];
            }
    }
    const double kf = (double)segs, c = wov / w2;
    for (int i = 0; i < 3; i++) {
        for (long k = 0; k <= SEG / 2; k++)
            psd_est[i][k] /= kf;
        for (size_t b = 0; b < NBANDS; b++) {
            band_mean[i][b] = bsum[i][b] / kf;
            const double var = (bsum2[i][b] / kf - band_mean[i][b] * band_mean[i][b]) *
                               kf / (kf - 1.0);
            band_se[i][b] = sqrt(var / kf * (1.0 + 2.0 * c * c));
        }
    }
}

static void test_psd(void)
{
    /* dt = 0.01 s, V = 5 m/s, h = 3 m: L_u = L_v = 22.7 m (T = 4.5 s), L_w = 3 m (T = 0.6 s);
       2^22 samples (~4.2e4 s, ~9000 T_u), segments of 2^15 (328 s, dw = 0.019 rad/s), 255
       of them. */
    const double sig[3] = { 2.0, 1.5, 1.0 }, dt = 0.01, v = 5.0, alt = 3.0;
    const qs_params p = make_params(v, 0, 0, sig[0], sig[1], sig[2], alt);
    double l[3];
    qs_dryden_lengths(alt, l);
    const double dw = 2.0 * PI / ((double)SEG * dt), w_top = 0.1 * PI / dt;
    for (int i = 0; i < 3; i++) {
        const double t = l[i] / v;
        for (long k = 0; k <= SEG / 2; k++) {
            const double wt = dw * (double)k * t;
            band_of[i][k] = -1;
            for (size_t b = 0; b < NBANDS; b++)
                if (k > 0 && wt >= band_edges[b] && wt < band_edges[b + 1] &&
                    band_edges[b + 1] / t <= w_top)
                    band_of[i][k] = (int)b;
        }
    }
    welch(&p, dt, 2024);
    double worst = 0;
    for (int i = 0; i < 3; i++) {
        for (size_t b = 0; b < NBANDS; b++) {
            double est = 0, mod = 0, ref = 0;
            int bins = 0;
            for (long k = 1; k <= SEG / 2; k++) {
                if (band_of[i][k] != (int)b)
                    continue;
                const double wk = dw * (double)k;
                est += psd_est[i][k];
                mod += qs_dryden_psd(i, wk, sig[i], l[i], v);
                ref += ref_psd(i, wk, sig[i], l[i], v);
                bins++;
            }
            if (bins == 0)
                continue;
            QS_CHECK(bins >= 5);
            QS_CHECK_REL(mod, ref, 1e-12);
            QS_CHECK_NEAR(est / ref, 1.0, 0.10);
            QS_CHECK_NEAR(est / mod, 1.0, 0.10);
            /* 10 % is 3.5 standard errors in the lowest bands; elsewhere the estimate is
               held to 4 of its standard errors plus 1 % for the Hann window's smoothing
               and the aliasing (each well below that). */
            const double err = est / ref - 1.0, se = band_se[i][b] / ref;
            QS_CHECK(fabs(err) <= 4.0 * se + 0.01);
            if (fabs(err) > worst)
                worst = fabs(err);
            printf("psd, axis %d, w T in [%g, %g) (%3d bins): estimate/reference - 1 = %+.4f"
                   " = %+.2f SE (SE %.4f)\n", i, band_edges[b], band_edges[b + 1], bins, err,
                   err / se, se);
        }
    }
    printf("psd: worst band error %.4f (bound 0.10)\n", worst);
}

/* ---- (f) the PSD integrates to sigma^2; its values are MIL-F-8785C's ---- */
static void test_psd_integral(void)
{
    const double sigma = 1.7, v = 6.0;
    static const double lengths[] = { 3.0, 22.7, 150.0 };
    for (size_t j = 0; j < sizeof lengths / sizeof lengths[0]; j++) {
        for (int axis = 0; axis < 3; axis++) {
            /* w = t / (1 - t) rad/s on t in [0, 1): the tail maps onto a finite interval
               and the integrand stays bounded (Phi ~ 1/w^2). 400 panels of Gauss-Legendre. */
            const int panels = 400;
            double sum = 0;
            for (int m = 0; m < panels; m++) {
                const double c = ((double)m + 0.5) / panels, h = 1.0 / panels;
                for (int i = 0; i < GL_N; i++) {
                    const double t = c + 0.5 * h * (double)gl_x[i], om = t / (1.0 - t);
                    sum += 0.5 * h * (double)gl_w[i] *
                           qs_dryden_psd(axis, om, sigma, lengths[j], v) / ((1.0 - t) * (1.0 - t));
                }
            }
            QS_CHECK_REL(sum, sigma * sigma, 1e-9);
            for (double om = 1e-3; om < 1e3; om *= 3.7)
                QS_CHECK_REL(qs_dryden_psd(axis, om, sigma, lengths[j], v),
                             ref_psd(axis, om, sigma, lengths[j], v), 1e-13);
        }
    }
}

/* ---- (h) the gust's axes follow the mean wind ---- */
static void test_direction(void)
{
    const double tol = 64.0 * QS_SCALAR_EPSILON * 10.0;
    qs_wind w;
    /* Mean along world y, u only: the gust lies along y, x and z stay exactly 0. */
    qs_params p = make_params(0, 8, 0, 2, 0, 0, 10);
    QS_CHECK(qs_wind_init(&w, &p, QS_K(0.01), 5) == QS_OK);
    long off_axis = 0;
    double var_y = 0;
    for (int k = 0; k < 5000; k++) {
        off_axis += w.wind_w_m_s[0] != 0 || w.wind_w_m_s[2] != 0;
        const double gy = (double)w.wind_w_m_s[1] - 8.0;
        var_y += gy * gy;
        QS_CHECK_NEAR(gy, w.u_z, tol);
        qs_wind_step(&w);
    }
    QS_CHECK_INT(off_axis, 0);
    QS_CHECK(var_y / 5000 > 0.1);
    /* Mean along (3, 4): u along (0.6, 0.8), v to its left (-0.8, 0.6), w vertical. */
    p = make_params(3, 4, 0, 2, 1.5, 1, 10);
    QS_CHECK(qs_wind_init(&w, &p, QS_K(0.01), 6) == QS_OK);
    for (int k = 0; k < 1000; k++) {
        const double s3 = sqrt(3.0);
        const double gu = w.u_z, gv = s3 * w.v.z1 + (1.0 - s3) * w.v.z2,
                     gw = s3 * w.w.z1 + (1.0 - s3) * w.w.z2;
        QS_CHECK_NEAR((double)w.wind_w_m_s[0] - 3.0, 0.6 * gu - 0.8 * gv, tol);
        QS_CHECK_NEAR((double)w.wind_w_m_s[1] - 4.0, 0.8 * gu + 0.6 * gv, tol);
        QS_CHECK_NEAR((double)w.wind_w_m_s[2], gw, tol);
        qs_wind_step(&w);
    }
}

int main(void)
{
    const clock_t t0 = clock();
    gl_init();
    test_lengths();
    test_args();
    test_no_turbulence();
    test_determinism();
    test_coefficients();
    test_stationary_start();
    test_variance_autocorr();
    test_psd();
    test_psd_integral();
    test_direction();
    printf("cpu time %.2f s\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
    return qs_test_finish("test_wind");
}
