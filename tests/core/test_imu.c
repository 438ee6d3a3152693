/*
 * IMU realism, magnetometer and GPS of qs/sensors.h (qs_sensors_setup/_update/_read).
 *
 * Every expected number comes from outside the code under test: the plain sample
 * (qs_sensors_sample, pinned by test_sensors), closed forms evaluated here with libm
 * (field of the home, vibration, Allan deviation of white noise and of a random walk), the
 * instant rule of the header in integer arithmetic, the stream layout of the header drawn
 * here with qs/rng.h (pinned by test_sensors), and sample statistics computed here.
 *
 * Statistical checks use fixed seeds and a bit-exact generator, so they are deterministic;
 * each bound is a stated number of standard errors of its statistic (4 unless said),
 * plus the share of any term the closed form leaves out.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "qs/error.h"
#include "qs/params.h"
#include "qs/rng.h"
#include "qs/scalar.h"
#include "qs/sensors.h"
#include "qs_test.h"

#define PI 3.14159265358979323846

static int same_scalar(qs_scalar a, qs_scalar b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static int same_vec(const qs_scalar *a, const qs_scalar *b)
{
    return memcmp(a, b, 3 * sizeof a[0]) == 0;
}

/* A params struct with every key 0 (no sensor effect at all). */
static qs_params zero_params(void)
{
    qs_params p;
    memset(&p, 0, sizeof p);
    return p;
}

/* At rest, level, heading 0, rotors still: only step set. */
static qs_sensor_truth rest_truth(uint64_t step)
{
    qs_sensor_truth t;
    memset(&t, 0, sizeof t);
    t.step = step;
    t.quat[0] = QS_K(1.0);
    t.specific_force_m_s2[2] = QS_K(9.80665);
    for (int i = 0; i < 4; i++)
        t.spin[i] = (int8_t)(i % 2 == 0 ? 1 : -1);
    return t;
}

/* The home's field from the header's closed form (world x north, y west, z up). */
static void field_world(double b, double decl, double incl, double w[3])
{
    w[0] = b * cos(incl) * cos(decl);
    w[1] = -b * cos(incl) * sin(decl);
    w[2] = -b * sin(incl);
}

/* Relative accuracy of a value that went through qs_scalar a few times. */
#define SC_TOL (16.0 * QS_SCALAR_EPSILON)

/* ---- realism off: the plain sample, the noise-free field, the true GPS ---- */
static void test_realism_off(void)
{
    qs_params p = zero_params();
    p.gyro_bias_x_rad_s = QS_K(0.01);
    p.gyro_bias_z_rad_s = QS_K(-0.02);
    p.accel_bias_y_m_s2 = QS_K(0.1);
    p.gyro_noise_rad_s = QS_K(0.003);
    p.accel_noise_m_s2 = QS_K(0.05);
    p.baro_noise_pa = QS_K(2.0);
    p.baro_alt0_m = QS_K(300.0);
    p.mag_strength_t = QS_K(5e-5);
    p.mag_declination_rad = QS_K(0.2);
    p.mag_inclination_rad = QS_K(1.1);
    p.mag_bias_x_t = QS_K(1e-6);
    p.mag_bias_y_t = QS_K(-2e-6);
    p.mag_bias_z_t = QS_K(3e-6);
    p.imu_rate_hz = QS_K(1000.0); /* = 1 / dt: no realism */
    p.imu_decimation = QS_K(1.0);
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 42, QS_K(0.001)), QS_OK);
    QS_CHECK(!s.realism);

    double bw[3], bias[3] = { (double)p.mag_bias_x_t, (double)p.mag_bias_y_t,
                              (double)p.mag_bias_z_t };
    field_world((double)p.mag_strength_t, (double)p.mag_declination_rad,
                (double)p.mag_inclination_rad, bw);
    const double btol = 5e-5 * SC_TOL;
    int bits_ok = 1, state_ok = 1, gps_ok = 1;
    for (uint64_t n = 0; n < 2000; n++) {
        qs_sensor_truth t = rest_truth(n);
        t.rate_rad_s[0] = QS_K(0.1) * (qs_scalar)n / QS_K(2000.0);
        t.rate_rad_s[1] = QS_K(-0.3);
        t.pos_m[0] = QS_K(1.5);
        t.pos_m[2] = QS_K(12.0);
        t.vel_m_s[1] = QS_K(-0.25);
        static qs_sensors before;
        before = s;
        qs_sensors_update(&s, &t);
        state_ok &= memcmp(&before, &s, sizeof s) == 0;
        qs_sensor_sample got, plain;
        qs_sensors_read(&s, &t, &got);
        qs_sensors_sample(&s, n, t.rate_rad_s, t.specific_force_m_s2, t.pos_m[2], &plain);
        bits_ok &= same_vec(got.gyro_rad_s, plain.gyro_rad_s) &&
                   same_vec(got.accel_m_s2, plain.accel_m_s2) &&
                   same_scalar(got.baro_pa, plain.baro_pa);
        gps_ok &= same_vec(got.gps_pos_m, t.pos_m) && same_vec(got.gps_vel_m_s, t.vel_m_s);
        if (n == 0) {
            /* Level, heading 0: B_b = B_w + bias. */
            for (int i = 0; i < 3; i++)
                QS_CHECK_NEAR(got.mag_t[i], bw[i] + bias[i], btol);
        }
    }
    QS_CHECK(bits_ok);
    QS_CHECK(state_ok);
    QS_CHECK(gps_ok);

    /* Yawed 90 deg (counter-clockwise from above): body x is world y (west), body y is
       world -x (south), so B_b = (B_w,y, -B_w,x, B_w,z) + bias. */
    qs_sensor_truth t = rest_truth(7);
    t.quat[0] = (qs_scalar)sqrt(0.5);
    t.quat[3] = (qs_scalar)sqrt(0.5);
    qs_sensor_sample got;
    qs_sensors_read(&s, &t, &got);
    QS_CHECK_NEAR(got.mag_t[0], bw[1] + bias[0], btol);
    QS_CHECK_NEAR(got.mag_t[1], -bw[0] + bias[1], btol);
    QS_CHECK_NEAR(got.mag_t[2], bw[2] + bias[2], btol);
    /* Rolled 180 deg about x: y and z flip. */
    t.quat[0] = QS_K(0.0);
    t.quat[1] = QS_K(1.0);
    t.quat[3] = QS_K(0.0);
    qs_sensors_read(&s, &t, &got);
    QS_CHECK_NEAR(got.mag_t[0], bw[0] + bias[0], btol);
    QS_CHECK_NEAR(got.mag_t[1], -bw[1] + bias[1], btol);
    QS_CHECK_NEAR(got.mag_t[2], -bw[2] + bias[2], btol);

    /* qs_sensors_init alone (no setup): realism off, no field and no hard iron. */
    static qs_sensors si;
    qs_sensors_init(&si, &p, 42);
    QS_CHECK(!si.realism);
    qs_sensors_read(&si, &t, &got);
    QS_CHECK(got.mag_t[0] == QS_K(0.0) && got.mag_t[1] == QS_K(0.0) && got.mag_t[2] == QS_K(0.0));
    QS_CHECK(same_vec(got.gps_pos_m, t.pos_m));
}

/* ---- realism on through the GPS alone: the IMU output keeps the plain sample's bits ---- */
static void test_plain_bits_kept(void)
{
    qs_params p = zero_params();
    p.gyro_bias_y_rad_s = QS_K(-0.004);
    p.gyro_noise_rad_s = QS_K(0.003);
    p.accel_noise_m_s2 = QS_K(0.05);
    p.mag_strength_t = QS_K(4.8e-5);
    p.mag_inclination_rad = QS_K(-0.7);
    p.mag_bias_z_t = QS_K(2e-6);
    p.gps_latency_s = QS_K(0.05);
    static qs_sensors on, off;
    QS_CHECK_INT(qs_sensors_setup(&on, &p, 9, QS_K(0.002)), QS_OK);
    QS_CHECK(on.realism);
    p.gps_latency_s = QS_K(0.0);
    QS_CHECK_INT(qs_sensors_setup(&off, &p, 9, QS_K(0.002)), QS_OK);
    QS_CHECK(!off.realism);
    int ok = 1;
    for (uint64_t n = 0; n < 1000; n++) {
        qs_sensor_truth t = rest_truth(n);
        t.rate_rad_s[2] = QS_K(0.5);
        t.quat[0] = QS_K(0.8);
        t.quat[2] = QS_K(0.6);
        qs_sensors_update(&on, &t);
        qs_sensor_sample a, b;
        qs_sensors_read(&on, &t, &a);
        qs_sensors_read(&off, &t, &b);
        ok &= same_vec(a.gyro_rad_s, b.gyro_rad_s) && same_vec(a.accel_m_s2, b.accel_m_s2) &&
              same_vec(a.mag_t, b.mag_t) && same_scalar(a.baro_pa, b.baro_pa);
    }
    QS_CHECK(ok);
}

/* ---- clipping: exactly +-range, counted per axis and output; inside untouched ---- */
static void test_clipping(void)
{
    qs_params p = zero_params();
    p.gyro_noise_rad_s = QS_K(0.01);
    p.gyro_bias_x_rad_s = QS_K(0.02);
    p.accel_noise_m_s2 = QS_K(0.1);
    p.gyro_range_rad_s = QS_K(1.0);
    p.accel_range_m_s2 = QS_K(20.0);
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 5, QS_K(0.001)), QS_OK);
    QS_CHECK(s.realism);
    int inside = 1, at = 1;
    for (uint64_t n = 0; n < 100; n++) {
        qs_sensor_truth t = rest_truth(n);
        t.rate_rad_s[0] = QS_K(0.5);
        t.rate_rad_s[1] = QS_K(1.5);
        t.rate_rad_s[2] = QS_K(-2.0);
        t.specific_force_m_s2[0] = QS_K(25.0);
        t.specific_force_m_s2[1] = QS_K(-25.0);
        qs_sensors_update(&s, &t);
        qs_sensor_sample got, plain;
        qs_sensors_read(&s, &t, &got);
        qs_sensors_sample(&s, n, t.rate_rad_s, t.specific_force_m_s2, t.pos_m[2], &plain);
        inside &= same_scalar(got.gyro_rad_s[0], plain.gyro_rad_s[0]) &&
                  same_scalar(got.accel_m_s2[2], plain.accel_m_s2[2]);
        at &= got.gyro_rad_s[1] == QS_K(1.0) && got.gyro_rad_s[2] == QS_K(-1.0) &&
              got.accel_m_s2[0] == QS_K(20.0) && got.accel_m_s2[1] == QS_K(-20.0);
    }
    QS_CHECK(inside);
    QS_CHECK(at);
    QS_CHECK_INT(s.gyro_clipped, 200);
    QS_CHECK_INT(s.accel_clipped, 200);

    /* A value exactly at the range is not clipped (nor counted). */
    p.gyro_noise_rad_s = QS_K(0.0);
    p.gyro_bias_x_rad_s = QS_K(0.0);
    p.accel_noise_m_s2 = QS_K(0.0);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 5, QS_K(0.001)), QS_OK);
    qs_sensor_truth t = rest_truth(0);
    t.rate_rad_s[0] = QS_K(1.0);
    t.rate_rad_s[1] = QS_K(-1.0);
    t.specific_force_m_s2[2] = QS_K(-20.0);
    qs_sensors_update(&s, &t);
    qs_sensor_sample got;
    qs_sensors_read(&s, &t, &got);
    QS_CHECK(got.gyro_rad_s[0] == QS_K(1.0) && got.gyro_rad_s[1] == QS_K(-1.0));
    QS_CHECK(got.accel_m_s2[2] == QS_K(-20.0));
    QS_CHECK_INT(s.gyro_clipped, 0);
    QS_CHECK_INT(s.accel_clipped, 0);
}

/* ---- Allan deviation: white noise N / sqrt(tau), bias random walk K sqrt(tau / 3) ---- */

/* Non-overlapping Allan variance of one channel at cluster size m, streamed: the sum of
   squared differences of successive cluster means. */
typedef struct avar_acc {
    uint64_t m, in_cluster, diffs;
    double sum, prev_mean, sumsq;
    int have_prev;
} avar_acc;

static void avar_add(avar_acc *a, double x)
{
    a->sum += x;
    if (++a->in_cluster < a->m)
        return;
    const double mean = a->sum / (double)a->m;
    if (a->have_prev) {
        const double d = mean - a->prev_mean;
        a->sumsq += d * d;
        a->diffs++;
    }
    a->prev_mean = mean;
    a->have_prev = 1;
    a->sum = 0;
    a->in_cluster = 0;
}

static double avar_value(const avar_acc *a)
{
    return a->sumsq / (2.0 * (double)a->diffs);
}

#define ALLAN_SAMPLES 2000000u
#ifndef ALLAN_SEED
#define ALLAN_SEED 2024
#endif
#define ALLAN_TAUS 6
static void test_allan(void)
{
    /* 1 kHz, every step a sample, no plain noise. tau_c = sqrt(3) N / K = 0.05 s, where
       the two terms are equal: the white term is 99.94 % of the variance at 1 ms, the
       walk's 99.96 % at 2.5 s, which leaves 800 clusters in the 2000 s run. (Over 16
       seeds the errors / se had mean ~0 and std ~1 at every tau once the share is
       accounted for.) */
    const double dt = 0.001, tau_c = 0.05;
    const double n_g = 1e-3, k_g = sqrt(3.0) * n_g / tau_c;
    const double n_a = 1e-2, k_a = sqrt(3.0) * n_a / tau_c;
    qs_params p = zero_params();
    p.gyro_noise_density_rad_s_rthz = (qs_scalar)n_g;
    p.gyro_bias_walk_rad_s2_rthz = (qs_scalar)k_g;
    p.accel_noise_density_m_s2_rthz = (qs_scalar)n_a;
    p.accel_bias_walk_m_s3_rthz = (qs_scalar)k_a;
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, ALLAN_SEED, (qs_scalar)dt), QS_OK);
    /* The keys as the model got them (float builds round them), and its effective rate. */
    const double ng = (double)p.gyro_noise_density_rad_s_rthz,
                 kg = (double)p.gyro_bias_walk_rad_s2_rthz,
                 na = (double)p.accel_noise_density_m_s2_rthz,
                 ka = (double)p.accel_bias_walk_m_s3_rthz;
    const double fs = s.imu_rate_hz;
    const uint64_t m_of[ALLAN_TAUS] = { 1, 2, 2500, 5000, 10000, 20000 };
    const int white_regime[ALLAN_TAUS] = { 1, 1, 0, 0, 0, 0 };
    static avar_acc acc[6][ALLAN_TAUS];
    memset(acc, 0, sizeof acc);
    for (int c = 0; c < 6; c++)
        for (int j = 0; j < ALLAN_TAUS; j++)
            acc[c][j].m = m_of[j];
    for (uint64_t n = 0; n < ALLAN_SAMPLES; n++) {
        qs_sensor_truth t = rest_truth(n);
        t.specific_force_m_s2[2] = QS_K(0.0);
        qs_sensors_update(&s, &t);
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        for (int j = 0; j < ALLAN_TAUS; j++)
            for (int i = 0; i < 3; i++) {
                avar_add(&acc[i][j], (double)r.gyro_rad_s[i]);
                avar_add(&acc[3 + i][j], (double)r.accel_m_s2[i]);
            }
    }
    QS_CHECK_INT(s.imu_samples, ALLAN_SAMPLES);
    for (int sensor = 0; sensor < 2; sensor++) {
        const double nd = sensor == 0 ? ng : na, kd = sensor == 0 ? kg : ka;
        for (int j = 0; j < ALLAN_TAUS; j++) {
            const double tau = (double)m_of[j] / fs;
            double av = 0;
            for (int i = 0; i < 3; i++)
                av += avar_value(&acc[3 * sensor + i][j]) / 3.0;
            const double adev = sqrt(av);
            const double md = (double)m_of[j];
            const double white = nd / sqrt(tau), walk = kd * sqrt(tau / 3.0);
            /* The regime's closed form, the other term's share of the deviation, and the
               standard error of the estimate from M clusters over 3 axes: adjacent
               differences correlate with rho = -1/2 (white) or +1/4 (walk), so
               rel. std = sqrt((1 + 2 rho^2) / (2 (M - 1) 3)). The sampled walk's Allan
               variance is K^2 tau / 3 (1 + 1 / (2 m^2)) for clusters of m samples (the
               sum of its increments' triangular weights): 1.5 times the continuous one
               at m = 1, which the share takes in. */
            const double walk_sampled = walk * sqrt(1.0 + 0.5 / (md * md));
            const double expect = white_regime[j] ? white : walk;
            const double other = white_regime[j] ? walk_sampled : white;
            const double share = sqrt(1.0 + (other / expect) * (other / expect)) - 1.0;
            const double rho = white_regime[j] ? -0.5 : 0.25;
            const double clusters = (double)(ALLAN_SAMPLES / m_of[j]);
            const double se = sqrt((1.0 + 2.0 * rho * rho) / (2.0 * (clusters - 1.0) * 3.0));
            const double rel = adev / expect - 1.0;
            printf("allan %s tau %8.3f s: adev %.6g, %s %.6g, error %+.3f %% (se %.3f %%, "
                   "other term %.3f %%)\n",
                   sensor == 0 ? "gyro " : "accel", tau, adev,
                   white_regime[j] ? "N/sqrt(tau)" : "K sqrt(tau/3)", expect, 100.0 * rel,
                   100.0 * se, 100.0 * share);
            QS_CHECK(share < 0.001);
            QS_CHECK_NEAR(rel, 0.0, 4.0 * se + share);
        }
    }
}

/* ---- decimation: the mean of N samples, held between outputs ---- */
static void test_decimation(void)
{
    const unsigned dec = 4;
    qs_params p = zero_params();
    p.gyro_noise_rad_s = QS_K(0.02);
    p.accel_noise_m_s2 = QS_K(0.1);
    p.gyro_bias_z_rad_s = QS_K(0.03);
    p.gyro_noise_density_rad_s_rthz = QS_K(1e-3);
    p.accel_noise_density_m_s2_rthz = QS_K(5e-3);
    p.imu_decimation = (qs_scalar)dec;
    const qs_scalar dt = QS_K(0.001);
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 77, dt), QS_OK);
    const double wg = (double)p.gyro_noise_density_rad_s_rthz * sqrt(s.imu_rate_hz);
    const double wa = (double)p.accel_noise_density_m_s2_rthz * sqrt(s.imu_rate_hz);
    const uint64_t base = qs_rng_stream(77, QS_RNG_STREAM_IMU);
    const uint64_t steps = 40000;
    double sum_g[3] = { 0 }, mean_ok = 1, hold_ok = 1, truth_ok = 1;
    double s1 = 0, s2 = 0, a1 = 0, a2 = 0;
    unsigned outputs = 0, changes_1s = 0;
    qs_scalar prev[3] = { 0 };
    double sum_a[3] = { 0 };
    for (uint64_t n = 0; n < steps; n++) {
        qs_sensor_truth t = rest_truth(n);
        t.rate_rad_s[0] = QS_K(0.2);
        qs_sensors_update(&s, &t);
        qs_sensor_sample r, plain;
        qs_sensors_read(&s, &t, &r);
        /* Sample n, independently: the plain sample plus the density noise of the stream. */
        qs_sensors_sample(&s, n, t.rate_rad_s, t.specific_force_m_s2, t.pos_m[2], &plain);
        double nz[6];
        for (unsigned j = 0; j < 3; j++)
            qs_rng_gauss2_at(base, 6 * n + j, &nz[2 * j]);
        for (int i = 0; i < 3; i++) {
            sum_g[i] += (double)plain.gyro_rad_s[i] + wg * nz[i];
            sum_a[i] += (double)plain.accel_m_s2[i] + wa * nz[3 + i];
        }
        if (n % dec == dec - 1) {
            for (int i = 0; i < 3; i++) {
                const double eg = sum_g[i] / dec, ea = sum_a[i] / dec;
                mean_ok = mean_ok && fabs((double)r.gyro_rad_s[i] - eg) <= SC_TOL * (fabs(eg) + 0.1) &&
                          fabs((double)r.accel_m_s2[i] - ea) <= SC_TOL * (fabs(ea) + 10.0);
                sum_g[i] = sum_a[i] = 0;
            }
            const double dg = (double)r.gyro_rad_s[1], da = (double)r.accel_m_s2[0];
            s1 += dg;
            s2 += dg * dg;
            a1 += da;
            a2 += da * da;
            outputs++;
            if (n < 1000)
                changes_1s += !same_vec(prev, r.gyro_rad_s);
        } else if (n < dec - 1) {
            truth_ok = truth_ok && same_vec(r.gyro_rad_s, t.rate_rad_s) &&
                       same_vec(r.accel_m_s2, t.specific_force_m_s2);
        } else {
            hold_ok = hold_ok && same_vec(prev, r.gyro_rad_s);
        }
        memcpy(prev, r.gyro_rad_s, sizeof prev);
    }
    QS_CHECK(mean_ok);
    QS_CHECK(hold_ok);
    QS_CHECK(truth_ok);
    QS_CHECK_INT(outputs, steps / dec);
    QS_CHECK_INT(changes_1s, 1000 / dec);
    /* Output std = per-sample std / sqrt(dec); 4 standard errors of a std, 1/sqrt(2 n). */
    const double sig_g = sqrt((double)p.gyro_noise_rad_s * (double)p.gyro_noise_rad_s + wg * wg);
    const double sig_a = sqrt((double)p.accel_noise_m_s2 * (double)p.accel_noise_m_s2 + wa * wa);
    const double sd_g = sqrt(s2 / outputs - (s1 / outputs) * (s1 / outputs));
    const double sd_a = sqrt(a2 / outputs - (a1 / outputs) * (a1 / outputs));
    const double se = 1.0 / sqrt(2.0 * outputs);
    printf("decimation %u: gyro std %.5g (expected %.5g), accel std %.5g (expected %.5g)\n",
           dec, sd_g, sig_g / 2.0, sd_a, sig_a / 2.0);
    QS_CHECK_REL(sd_g, sig_g / sqrt((double)dec), 4.0 * se);
    QS_CHECK_REL(sd_a, sig_a / sqrt((double)dec), 4.0 * se);
}

/* ---- imu_rate: samples at the first step at or after k / rate, exactly rate per second ---- */
static void check_rate(double rate, uint64_t num, uint64_t den)
{
    /* P = 1 / (rate dt) = num / den steps: sample k at step ceil(k num / den). */
    qs_params p = zero_params();
    p.imu_rate_hz = (qs_scalar)rate;
    p.gyro_noise_density_rad_s_rthz = QS_K(1e-3);
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 3, QS_K(0.001)), QS_OK);
    QS_CHECK(s.realism);
    uint64_t k = 0;
    unsigned changes = 0;
    int instants_ok = 1, only_there = 1;
    qs_scalar prev[3] = { 0 };
    for (uint64_t n = 0; n < 1000; n++) {
        qs_sensor_truth t = rest_truth(n);
        const uint64_t before = s.imu_samples;
        qs_sensors_update(&s, &t);
        const int sampled = s.imu_samples != before;
        const int due = n == (k * num + den - 1) / den;
        instants_ok &= sampled == due;
        if (due)
            k++;
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        const int changed = !same_vec(prev, r.gyro_rad_s);
        changes += (unsigned)changed;
        only_there &= !changed || sampled;
        memcpy(prev, r.gyro_rad_s, sizeof prev);
    }
    QS_CHECK(instants_ok);
    QS_CHECK(only_there);
    QS_CHECK_INT(s.imu_samples, (uint64_t)rate);
    QS_CHECK_INT(changes, (uint64_t)rate);
}

static void test_imu_rate(void)
{
    check_rate(300.0, 10, 3); /* P = 10/3: the whole instants 10 m land on their step */
    check_rate(400.0, 5, 2);
    check_rate(250.0, 4, 1);
    check_rate(1000.0, 1, 1);
    check_rate(7.0, 1000, 7);
}

/* ---- vibration: k Omega^2 (cos phi, s sin phi, 0) per rotor, phi = Omega t ---- */
#define VIB_N 1000
static void test_vibration(void)
{
    const double dt_d = 0.001;
    const qs_scalar dt = (qs_scalar)dt_d;
    qs_params p = zero_params();
    p.vib_accel_m_s2_per_rad2_s2 = QS_K(1e-4);
    p.vib_gyro_rad_s_per_rad2_s2 = QS_K(1e-5);
    const double ka = (double)p.vib_accel_m_s2_per_rad2_s2,
                 kg = (double)p.vib_gyro_rad_s_per_rad2_s2;
    static qs_sensors s;

    /* One rotor, spin -1, against the closed form sample by sample. */
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 1, dt), QS_OK);
    const qs_scalar om = (qs_scalar)(2.0 * PI * 80.0);
    const double w = (double)om, amp = ka * w * w;
    double worst = 0;
    for (uint64_t n = 0; n < VIB_N; n++) {
        qs_sensor_truth t = rest_truth(n);
        t.specific_force_m_s2[2] = QS_K(0.0);
        t.omega_rad_s[1] = om;
        qs_sensors_update(&s, &t);
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        const double ph = (double)n * w * (double)dt;
        const double ex[3] = { amp * cos(ph), -amp * sin(ph), 0.0 };
        for (int i = 0; i < 3; i++) {
            worst = fmax(worst, fabs((double)r.accel_m_s2[i] - ex[i]) / amp);
            worst = fmax(worst, fabs((double)r.gyro_rad_s[i] - ex[i] * kg / ka) / (amp * kg / ka));
        }
    }
    /* Phase: n rounding errors of the double sum (~1e-12 rad over 1000 steps), then the
       scalar's sin/cos of a phase rounded to qs_scalar. */
    printf("vibration, one rotor: worst |error| / (k Omega^2) %.3g\n", worst);
    QS_CHECK(worst <= 1e-11 + 8.0 * PI * QS_SCALAR_EPSILON);

    /* Four rotors at whole-bin frequencies of a 1 s window: the DFT of each axis peaks
       there, at amplitude k Omega_i^2 (x: cos, y: s_i sin, so X_y = -i s_i k Omega^2). */
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 1, dt), QS_OK);
    const int f_hz[4] = { 80, 95, 110, 130 };
    const int8_t spin[4] = { 1, -1, 1, -1 };
    qs_scalar omr[4];
    for (int i = 0; i < 4; i++)
        omr[i] = (qs_scalar)(2.0 * PI * f_hz[i]);
    static double sig[4][VIB_N]; /* accel x, y, gyro x, y */
    for (uint64_t n = 0; n < VIB_N; n++) {
        qs_sensor_truth t = rest_truth(n);
        for (int i = 0; i < 4; i++) {
            t.omega_rad_s[i] = omr[i];
            t.spin[i] = spin[i];
        }
        qs_sensors_update(&s, &t);
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        sig[0][n] = (double)r.accel_m_s2[0];
        sig[1][n] = (double)r.accel_m_s2[1];
        sig[2][n] = (double)r.gyro_rad_s[0];
        sig[3][n] = (double)r.gyro_rad_s[1];
        if (r.accel_m_s2[2] != t.specific_force_m_s2[2] || r.gyro_rad_s[2] != QS_K(0.0))
            QS_FAIL("vibration reached the z axis");
    }
    /* Leakage from the scalar's rounding of Omega and dt (float: ~1e-7 relative frequency
       error, ~1e-4 of the amplitude after 1000 samples). */
    const double tol = QS_SCALAR_EPSILON > 1e-10 ? 2e-4 : 1e-8;
    double worst_amp = 0, worst_side = 0;
    for (int ch = 0; ch < 4; ch++) {
        const double k = ch < 2 ? ka : kg;
        double re[VIB_N / 2], im[VIB_N / 2], mag[VIB_N / 2];
        for (int b = 1; b < VIB_N / 2; b++) {
            re[b] = im[b] = 0;
            for (int n = 0; n < VIB_N; n++) {
                const double a = 2.0 * PI * (double)b * (double)n / VIB_N;
                re[b] += sig[ch][n] * cos(a);
                im[b] -= sig[ch][n] * sin(a);
            }
            re[b] *= 2.0 / VIB_N;
            im[b] *= 2.0 / VIB_N;
            mag[b] = hypot(re[b], im[b]);
        }
        for (int i = 0; i < 4; i++) {
            const double wi = (double)omr[i], e = k * wi * wi;
            const int b = f_hz[i];
            /* A peak: above every other bin but the other rotors'. */
            int peak = 1;
            for (int c = 1; c < VIB_N / 2; c++) {
                const int rotor_bin = c == f_hz[0] || c == f_hz[1] || c == f_hz[2] || c == f_hz[3];
                if (!rotor_bin) {
                    peak &= mag[c] < tol * e;
                    worst_side = fmax(worst_side, mag[c] / e);
                }
            }
            QS_CHECK(peak);
            worst_amp = fmax(worst_amp, fabs(mag[b] - e) / e);
            QS_CHECK_NEAR(mag[b], e, tol * e);
            if (ch % 2 == 0)
                QS_CHECK_NEAR(re[b], e, tol * e);            /* cos */
            else
                QS_CHECK_NEAR(im[b], -(double)spin[i] * e, tol * e); /* s_i sin */
        }
    }
    printf("vibration, four rotors: worst amplitude error %.3g, largest other bin %.3g of "
           "k Omega^2\n", worst_amp, worst_side);
}

/* ---- magnetometer: the field plus hard iron, white noise of the stated std ---- */
static void test_mag(void)
{
    qs_params p = zero_params();
    p.mag_strength_t = QS_K(5e-5);
    p.mag_declination_rad = QS_K(-0.3);
    p.mag_inclination_rad = QS_K(1.1);
    p.mag_bias_x_t = QS_K(1e-6);
    p.mag_bias_y_t = QS_K(-2e-6);
    p.mag_bias_z_t = QS_K(3e-6);
    p.mag_noise_t = QS_K(2e-7);
    static qs_sensors s;
    for (unsigned dec = 1; dec <= 2; dec++) {
        p.imu_decimation = (qs_scalar)dec;
        QS_CHECK_INT(qs_sensors_setup(&s, &p, 11, QS_K(0.001)), QS_OK);
        QS_CHECK(s.realism);
        double bw[3], bias[3] = { (double)p.mag_bias_x_t, (double)p.mag_bias_y_t,
                                  (double)p.mag_bias_z_t };
        field_world((double)p.mag_strength_t, (double)p.mag_declination_rad,
                    (double)p.mag_inclination_rad, bw);
        double m1[3] = { 0 }, m2[3] = { 0 };
        const unsigned steps = 200000;
        unsigned outputs = 0;
        for (uint64_t n = 0; n < steps; n++) {
            qs_sensor_truth t = rest_truth(n);
            qs_sensors_update(&s, &t);
            if (n % dec != dec - 1)
                continue;
            qs_sensor_sample r;
            qs_sensors_read(&s, &t, &r);
            for (int i = 0; i < 3; i++) {
                const double d = (double)r.mag_t[i] - (bw[i] + bias[i]);
                m1[i] += d;
                m2[i] += d * d;
            }
            outputs++;
        }
        const double sigma = (double)p.mag_noise_t / sqrt((double)dec);
        for (int i = 0; i < 3; i++) {
            const double mean = m1[i] / outputs;
            const double sd = sqrt(m2[i] / outputs - mean * mean);
            printf("mag dec %u axis %d: mean offset %.3g T (se %.3g), std %.5g T (expected %.5g)\n",
                   dec, i, mean, sigma / sqrt((double)outputs), sd, sigma);
            QS_CHECK_NEAR(mean, 0.0, 4.0 * sigma / sqrt((double)outputs) + 5e-5 * SC_TOL);
            QS_CHECK_REL(sd, sigma, 4.0 / sqrt(2.0 * outputs));
        }
    }
}

/* ---- GPS: rate, latency, noise, determinism ---- */
static void moving_truth(qs_sensor_truth *t, uint64_t n, qs_scalar dt)
{
    static const double v[3] = { 3.0, -2.0, 1.0 };
    *t = rest_truth(n);
    for (int i = 0; i < 3; i++) {
        t->vel_m_s[i] = (qs_scalar)v[i];
        t->pos_m[i] = (qs_scalar)(v[i] * (double)n * (double)dt);
    }
}

static void test_gps_latency(void)
{
    const qs_scalar dt = QS_K(0.001);
    qs_params p = zero_params();
    p.gps_rate_hz = QS_K(10.0);
    p.gps_latency_s = QS_K(0.15);
    const uint64_t lat = 150, period = 100;
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 8, dt), QS_OK);
    QS_CHECK_INT(s.gps_latency_steps, lat);
    int ok = 1, closed = 1;
    unsigned releases_1s = 0;
    qs_scalar prev[3] = { 0 };
    for (uint64_t n = 0; n < 3000; n++) {
        qs_sensor_truth t;
        moving_truth(&t, n, dt);
        qs_sensors_update(&s, &t);
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        /* The newest fix released by step n was taken at 100 f <= n - 150. */
        qs_sensor_truth want;
        if (n < lat)
            want = t;
        else
            moving_truth(&want, (n - lat) / period * period, dt);
        ok &= same_vec(r.gps_pos_m, want.pos_m) && same_vec(r.gps_vel_m_s, want.vel_m_s);
        if (n >= lat && (n - lat) % period == 0) {
            /* Released just now: pos = v (t - latency). */
            const double tl = ((double)n - (double)lat) * (double)dt;
            closed &= fabs((double)r.gps_pos_m[0] - 3.0 * tl) <= 1e-12 + 3.0 * tl * SC_TOL &&
                      fabs((double)r.gps_pos_m[1] + 2.0 * tl) <= 1e-12 + 2.0 * tl * SC_TOL;
        }
        if (n >= lat && n < lat + 1000)
            releases_1s += !same_vec(prev, r.gps_pos_m);
        memcpy(prev, r.gps_pos_m, sizeof prev);
        if (n == 999)
            QS_CHECK_INT(s.gps_fixes, 10); /* 1 s: exactly the rate */
    }
    QS_CHECK(ok);
    QS_CHECK(closed);
    QS_CHECK_INT(releases_1s, 10);
    QS_CHECK_INT(s.gps_fixes, 30);
}

static void test_gps_noise(void)
{
    const qs_scalar dt = QS_K(0.001);
    qs_params p = zero_params();
    p.gps_pos_noise_m = QS_K(2.0);
    p.gps_alt_noise_m = QS_K(3.0);
    p.gps_vel_noise_m_s = QS_K(0.1);
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 123, dt), QS_OK);
    QS_CHECK(s.realism);
    const double sig[6] = { 2.0, 2.0, 3.0, 0.1, 0.1, 0.1 };
    double m1[6] = { 0 }, m2[6] = { 0 };
    const unsigned steps = 200000;
    for (uint64_t n = 0; n < steps; n++) {
        qs_sensor_truth t;
        moving_truth(&t, n, dt);
        qs_sensors_update(&s, &t);
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        for (int i = 0; i < 3; i++) {
            const double dp = (double)r.gps_pos_m[i] - (double)t.pos_m[i];
            const double dv = (double)r.gps_vel_m_s[i] - (double)t.vel_m_s[i];
            m1[i] += dp;
            m2[i] += dp * dp;
            m1[3 + i] += dv;
            m2[3 + i] += dv * dv;
        }
    }
    for (int i = 0; i < 6; i++) {
        const double mean = m1[i] / steps, sd = sqrt(m2[i] / steps - mean * mean);
        printf("gps %s %c: std %.5g (expected %.5g), mean %.3g\n", i < 3 ? "pos" : "vel",
               "xyz"[i % 3], sd, sig[i], mean);
        /* Float builds round pos (up to ~600 m here) to ~3e-5 m: far below the noise. */
        QS_CHECK_NEAR(mean, 0.0, 4.0 * sig[i] / sqrt((double)steps));
        QS_CHECK_REL(sd, sig[i], 4.0 / sqrt(2.0 * steps));
    }
}

/* Everything on: two runs with one seed give the same bits; another seed does not. */
static uint64_t run_hash(uint64_t seed, qs_sensors *s)
{
    qs_params p = zero_params();
    p.gyro_noise_rad_s = QS_K(0.003);
    p.gyro_noise_density_rad_s_rthz = QS_K(2e-4);
    p.gyro_bias_walk_rad_s2_rthz = QS_K(3e-5);
    p.accel_noise_density_m_s2_rthz = QS_K(2e-3);
    p.accel_bias_walk_m_s3_rthz = QS_K(3e-3);
    p.vib_accel_m_s2_per_rad2_s2 = QS_K(1e-6);
    p.vib_gyro_rad_s_per_rad2_s2 = QS_K(1e-7);
    p.gyro_range_rad_s = QS_K(35.0);
    p.accel_range_m_s2 = QS_K(160.0);
    p.imu_rate_hz = QS_K(400.0);
    p.imu_decimation = QS_K(2.0);
    p.mag_strength_t = QS_K(5e-5);
    p.mag_noise_t = QS_K(1e-7);
    p.gps_rate_hz = QS_K(5.0);
    p.gps_latency_s = QS_K(0.2);
    p.gps_pos_noise_m = QS_K(1.0);
    p.gps_alt_noise_m = QS_K(2.0);
    p.gps_vel_noise_m_s = QS_K(0.1);
    QS_CHECK_INT(qs_sensors_setup(s, &p, seed, QS_K(0.001)), QS_OK);
    uint64_t h = 1469598103934665603u;
    for (uint64_t n = 0; n < 5000; n++) {
        qs_sensor_truth t;
        moving_truth(&t, n, QS_K(0.001));
        for (int i = 0; i < 4; i++)
            t.omega_rad_s[i] = (qs_scalar)(600.0 + 50.0 * i);
        qs_sensors_update(s, &t);
        qs_sensor_sample r;
        qs_sensors_read(s, &t, &r);
        const unsigned char *b = (const unsigned char *)&r;
        for (size_t i = 0; i < sizeof r; i++)
            h = (h ^ b[i]) * 1099511628211u;
    }
    return h;
}

static void test_determinism(void)
{
    static qs_sensors a, b, c;
    const uint64_t ha = run_hash(99, &a), hb = run_hash(99, &b), hc = run_hash(100, &c);
    QS_CHECK(ha == hb);
    QS_CHECK(memcmp(&a, &b, sizeof a) == 0);
    QS_CHECK(ha != hc);
}

/* ---- setup's errors ---- */
static void test_setup_errors(void)
{
    static qs_sensors s;
    qs_params p = zero_params();
    QS_CHECK_INT(qs_sensors_setup(NULL, &p, 0, QS_K(0.001)), QS_ERR_ARG);
    QS_CHECK_INT(qs_sensors_setup(&s, NULL, 0, QS_K(0.001)), QS_ERR_ARG);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.0)), QS_ERR_ARG);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(-0.001)), QS_ERR_ARG);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, (qs_scalar)NAN), QS_ERR_ARG);
    p.imu_rate_hz = QS_K(1001.0);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_ERR_RANGE);
    QS_CHECK(!s.realism);
    p.imu_rate_hz = QS_K(1000.0); /* exactly 1 / dt: fine, and no realism */
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_OK);
    QS_CHECK(!s.realism);
    QS_CHECK(s.imu_period_steps == 1.0);
    p.imu_rate_hz = QS_K(0.0);
    p.gps_rate_hz = QS_K(60.0);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.02)), QS_ERR_RANGE);
    p.gps_rate_hz = QS_K(50.0);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.02)), QS_OK);
    /* Every-step GPS: up to 30 steps of latency fit the ring, 31 do not. */
    p.gps_rate_hz = QS_K(0.0);
    p.gps_latency_s = QS_K(0.030);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_OK);
    p.gps_latency_s = QS_K(0.031);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_ERR_RANGE);
    /* The validated envelope's worst case (latency x rate = 30) fits. */
    p.gps_rate_hz = QS_K(100.0);
    p.gps_latency_s = QS_K(0.3);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.01)), QS_OK);
    p.gps_latency_s = QS_K(0.0);
    p.gps_rate_hz = QS_K(0.0);
    p.imu_decimation = QS_K(2.5);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_ERR_ARG);
    p.imu_decimation = QS_K(0.0);
    p.mag_noise_t = QS_K(-1e-7);
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, QS_K(0.001)), QS_ERR_ARG);
}

/* In flight at the envelope's worst case, nothing is lost: every fix is reported once. */
static void test_gps_ring_full(void)
{
    const qs_scalar dt = QS_K(0.01);
    qs_params p = zero_params();
    p.gps_rate_hz = QS_K(100.0);
    p.gps_latency_s = QS_K(0.3);
    static qs_sensors s;
    QS_CHECK_INT(qs_sensors_setup(&s, &p, 0, dt), QS_OK);
    int ok = 1;
    uint32_t most = 0;
    for (uint64_t n = 0; n < 500; n++) {
        qs_sensor_truth t;
        moving_truth(&t, n, dt);
        qs_sensors_update(&s, &t);
        most = s.gps_count > most ? s.gps_count : most;
        qs_sensor_sample r;
        qs_sensors_read(&s, &t, &r);
        qs_sensor_truth want;
        if (n < 30)
            want = t;
        else
            moving_truth(&want, n - 30, dt);
        ok &= same_vec(r.gps_pos_m, want.pos_m);
    }
    QS_CHECK(ok);
    QS_CHECK(most <= QS_GPS_FIXES);
}

int main(void)
{
    test_realism_off();
    test_plain_bits_kept();
    test_clipping();
    test_allan();
    test_decimation();
    test_imu_rate();
    test_vibration();
    test_mag();
    test_gps_latency();
    test_gps_noise();
    test_determinism();
    test_setup_errors();
    test_gps_ring_full();
    return qs_test_finish("test_imu");
}
