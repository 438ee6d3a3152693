#include "qs/sensors.h"

#include <math.h>
#include <stddef.h>

#include "qs/explog.h"
#include "qs/quat.h"
#include "qs/rng.h"

/* ISA constants (ICAO Doc 7488). */
#define ISA_P0_PA 101325.0
#define ISA_T0_K 288.15
#define ISA_LAPSE_K_M 0.0065
#define ISA_G0_M_S2 9.80665
#define ISA_R_J_KG_K 287.05287
#define ISA_H11_M 11000.0
#define ISA_T11_K 216.65

double qs_isa_pressure_pa(double alt_m)
{
    const double n = ISA_G0_M_S2 / (ISA_R_J_KG_K * ISA_LAPSE_K_M);
    if (alt_m <= ISA_H11_M)
        return ISA_P0_PA * qs_exp(n * qs_log(1.0 - ISA_LAPSE_K_M * alt_m / ISA_T0_K));
    /* The same expression as below 11 km, so the two layers meet without a jump. */
    const double p11 = ISA_P0_PA * qs_exp(n * qs_log(1.0 - ISA_LAPSE_K_M * ISA_H11_M / ISA_T0_K));
    return p11 * qs_exp(-ISA_G0_M_S2 * (alt_m - ISA_H11_M) / (ISA_R_J_KG_K * ISA_T11_K));
}

void qs_sensors_init(qs_sensors *s, const qs_params *p, uint64_t seed)
{
    /* Realism off and nothing held: only the plain part below is configured. */
    *s = (qs_sensors){ 0 };
    s->seed = seed;
    s->gyro_bias_rad_s[0] = p->gyro_bias_x_rad_s;
    s->gyro_bias_rad_s[1] = p->gyro_bias_y_rad_s;
    s->gyro_bias_rad_s[2] = p->gyro_bias_z_rad_s;
    s->accel_bias_m_s2[0] = p->accel_bias_x_m_s2;
    s->accel_bias_m_s2[1] = p->accel_bias_y_m_s2;
    s->accel_bias_m_s2[2] = p->accel_bias_z_m_s2;
    s->baro_bias_pa = p->baro_bias_pa;
    s->gyro_noise_rad_s = (double)p->gyro_noise_rad_s;
    s->accel_noise_m_s2 = (double)p->accel_noise_m_s2;
    s->baro_noise_pa = (double)p->baro_noise_pa;
    s->baro_alt0_m = (double)p->baro_alt0_m;
}

/* Pairs per step: gyro x,y | gyro z, accel x | accel y,z | baro (one of two used). */
#define PAIRS_PER_STEP 4u
void qs_sensors_gauss2(uint64_t seed, uint64_t step, unsigned pair, double out[2])
{
    /* A sub-seed per (step, pair), then that stream's values for the attempts. */
    qs_rng_gauss2(qs_rng_at(seed, step * PAIRS_PER_STEP + pair), out);
}

/* The plain gyro and accelerometer of step step (qs_sensors_sample's, the same bits). */
static void plain_imu(const qs_sensors *s, uint64_t step, const qs_scalar rate_rad_s[3],
                      const qs_scalar specific_force_m_s2[3], qs_scalar gyro[3],
                      qs_scalar accel[3])
{
    double n[6] = { 0 };
    if (s->gyro_noise_rad_s > 0 || s->accel_noise_m_s2 > 0) {
        for (unsigned k = 0; k < 3; k++)
            qs_sensors_gauss2(s->seed, step, k, &n[2 * k]);
    }
    for (int i = 0; i < 3; i++) {
        gyro[i] = rate_rad_s[i] + s->gyro_bias_rad_s[i] + (qs_scalar)(s->gyro_noise_rad_s * n[i]);
        accel[i] = specific_force_m_s2[i] + s->accel_bias_m_s2[i] +
                   (qs_scalar)(s->accel_noise_m_s2 * n[3 + i]);
    }
}

/* The plain barometer of step step (qs_sensors_sample's). */
static qs_scalar plain_baro(const qs_sensors *s, uint64_t step, qs_scalar z_m)
{
    double n[2] = { 0 };
    if (s->baro_noise_pa > 0)
        qs_sensors_gauss2(s->seed, step, 3, n);
    return (qs_scalar)(qs_isa_pressure_pa(s->baro_alt0_m + (double)z_m) +
                       (double)s->baro_bias_pa + s->baro_noise_pa * n[0]);
}

void qs_sensors_sample(const qs_sensors *s, uint64_t step, const qs_scalar rate_rad_s[3],
                       const qs_scalar specific_force_m_s2[3], qs_scalar z_m,
                       qs_sensor_sample *out)
{
    plain_imu(s, step, rate_rad_s, specific_force_m_s2, out->gyro_rad_s, out->accel_m_s2);
    out->baro_pa = plain_baro(s, step, z_m);
}

/* ---- realism ---- */

#define TWO_PI 6.283185307179586 /* 2 pi rounded to double */
#define GPS_RING_MASK (QS_GPS_FIXES - 1u)
#if (QS_GPS_FIXES & (QS_GPS_FIXES - 1)) != 0
#error "QS_GPS_FIXES must be a power of two (the ring's index is masked)"
#endif

/* ceil(x) for 0 <= x < 2^63 (exact: the conversion truncates, the compare is exact). */
static uint64_t ceil_u64(double x)
{
    const uint64_t u = (uint64_t)x;
    return u + ((double)u < x ? 1u : 0u);
}

/* The step sample k is due at, for the period P in steps (header: whole P exactly). */
static uint64_t due_step(uint64_t k, double period_steps)
{
    const uint64_t whole = (uint64_t)period_steps;
    if ((double)whole == period_steps)
        return k * whole;
    return ceil_u64((double)k * period_steps * (1.0 - 1e-12));
}

/* P = 1 / (rate dt) for a rate >= 0 (0 = every step): QS_OK, QS_ERR_ARG (negative, not
   finite), QS_ERR_RANGE (faster than the step). */
static qs_err period_of(qs_scalar rate_hz, double dt, double *period)
{
    const double r = (double)rate_hz;
    if (!(r >= 0 && isfinite(r)))
        return QS_ERR_ARG;
    if (r == 0) {
        *period = 1.0;
        return QS_OK;
    }
    const double x = r * dt;
    if (x > 1.0 + QS_SENSORS_RATE_TOL)
        return QS_ERR_RANGE;
    double p = 1.0 / x;
    if (!(p < 9.0e15)) /* slower than one sample in 2^53 steps: never */
        p = 9.0e15;
    const double whole = (double)(uint64_t)(p + 0.5);
    if (whole >= 1.0 && fabs(p - whole) <= QS_SENSORS_RATE_TOL * p)
        p = whole;
    *period = p;
    return QS_OK;
}

/* A key that must be >= 0 and finite. */
static bool nonneg(qs_scalar v)
{
    return (double)v >= 0 && isfinite((double)v);
}

qs_err qs_sensors_setup(qs_sensors *s, const qs_params *p, uint64_t seed, qs_scalar dt_s)
{
    if (s == NULL || p == NULL)
        return QS_ERR_ARG;
    qs_sensors_init(s, p, seed);
    const double dt = (double)dt_s;
    if (!(dt > 0 && isfinite(dt)))
        return QS_ERR_ARG;
    const qs_scalar keys[] = { p->gyro_range_rad_s, p->accel_range_m_s2,
                               p->gyro_noise_density_rad_s_rthz, p->gyro_bias_walk_rad_s2_rthz,
                               p->accel_noise_density_m_s2_rthz, p->accel_bias_walk_m_s3_rthz,
                               p->vib_accel_m_s2_per_rad2_s2, p->vib_gyro_rad_s_per_rad2_s2,
                               p->imu_decimation, p->mag_strength_t, p->mag_noise_t,
                               p->gps_latency_s, p->gps_pos_noise_m, p->gps_alt_noise_m,
                               p->gps_vel_noise_m_s };
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        if (!nonneg(keys[i]))
            return QS_ERR_ARG;
    }
    const double dec = (double)p->imu_decimation;
    if (dec > 65536.0 || dec != (double)(uint32_t)dec)
        return QS_ERR_ARG;
    const double mag_angles[] = { (double)p->mag_declination_rad, (double)p->mag_inclination_rad,
                                  (double)p->mag_bias_x_t, (double)p->mag_bias_y_t,
                                  (double)p->mag_bias_z_t };
    for (size_t i = 0; i < sizeof mag_angles / sizeof mag_angles[0]; i++) {
        if (!isfinite(mag_angles[i]))
            return QS_ERR_ARG;
    }
    const double latency_steps = (double)p->gps_latency_s / dt + 0.5;
    if (!(latency_steps < 1e15))
        return QS_ERR_RANGE;
    double imu_period, gps_period;
    qs_err e = period_of(p->imu_rate_hz, dt, &imu_period);
    if (e == QS_OK)
        e = period_of(p->gps_rate_hz, dt, &gps_period);
    if (e != QS_OK)
        return e;
    const uint64_t latency = (uint64_t)latency_steps;
    /* Fixes in the ring after a push, before the release: those taken in the last
       latency + 1 steps, at most floor((latency + 1) / P) + 1 of them. */
    if ((double)(latency + 1u) / (gps_period * (1.0 - 1e-12)) + 1e-9 >= (double)QS_GPS_FIXES)
        return QS_ERR_RANGE;

    s->dt_s = dt;
    s->imu_period_steps = imu_period;
    s->gps_period_steps = gps_period;
    s->imu_rate_hz = 1.0 / (imu_period * dt);
    s->gps_rate_hz = 1.0 / (gps_period * dt);
    s->decimation = dec >= 1.0 ? (uint32_t)dec : 1u;
    s->gyro_white_rad_s = (double)p->gyro_noise_density_rad_s_rthz * sqrt(s->imu_rate_hz);
    s->accel_white_m_s2 = (double)p->accel_noise_density_m_s2_rthz * sqrt(s->imu_rate_hz);
    s->gyro_walk_rad_s = (double)p->gyro_bias_walk_rad_s2_rthz * sqrt(imu_period * dt);
    s->accel_walk_m_s2 = (double)p->accel_bias_walk_m_s3_rthz * sqrt(imu_period * dt);
    s->vib_accel = (double)p->vib_accel_m_s2_per_rad2_s2;
    s->vib_gyro = (double)p->vib_gyro_rad_s_per_rad2_s2;
    s->gyro_range_rad_s = p->gyro_range_rad_s;
    s->accel_range_m_s2 = p->accel_range_m_s2;

    /* World x north, y west, z up; D east of north, I below the horizontal. */
    qs_scalar sd, cd, si, ci;
    qs_sincos(p->mag_declination_rad, &sd, &cd);
    qs_sincos(p->mag_inclination_rad, &si, &ci);
    const double b = (double)p->mag_strength_t;
    s->mag_field_w_t[0] = (qs_scalar)(b * (double)ci * (double)cd);
    s->mag_field_w_t[1] = (qs_scalar)(-b * (double)ci * (double)sd);
    s->mag_field_w_t[2] = (qs_scalar)(-b * (double)si);
    s->mag_bias_t[0] = p->mag_bias_x_t;
    s->mag_bias_t[1] = p->mag_bias_y_t;
    s->mag_bias_t[2] = p->mag_bias_z_t;
    s->mag_noise_t = (double)p->mag_noise_t;

    s->gps_latency_steps = latency;
    s->gps_pos_noise_m = (double)p->gps_pos_noise_m;
    s->gps_alt_noise_m = (double)p->gps_alt_noise_m;
    s->gps_vel_noise_m_s = (double)p->gps_vel_noise_m_s;

    s->realism = p->gyro_range_rad_s > 0 || p->accel_range_m_s2 > 0 ||
                 s->gyro_white_rad_s > 0 || s->accel_white_m_s2 > 0 ||
                 s->gyro_walk_rad_s > 0 || s->accel_walk_m_s2 > 0 || s->vib_accel > 0 ||
                 s->vib_gyro > 0 || imu_period != 1.0 || s->decimation > 1 ||
                 s->mag_noise_t > 0 || gps_period != 1.0 || latency > 0 ||
                 s->gps_pos_noise_m > 0 || s->gps_alt_noise_m > 0 || s->gps_vel_noise_m_s > 0;
    return QS_OK;
}

/* R^T B_w: the field in the body frame at attitude q (body -> world). */
static void field_body(const qs_sensors *s, const qs_scalar q[4], double b[3])
{
    qs_scalar r[3][3];
    qs_quat_to_matrix(q, r);
    for (int j = 0; j < 3; j++)
        b[j] = (double)r[0][j] * (double)s->mag_field_w_t[0] +
               (double)r[1][j] * (double)s->mag_field_w_t[1] +
               (double)r[2][j] * (double)s->mag_field_w_t[2];
}

/* v clipped to +-range (range 0: none), *count incremented (saturating) when clipped. */
static qs_scalar clip(double v, qs_scalar range, uint32_t *count)
{
    if (range > 0) {
        const double r = (double)range;
        if (v > r || v < -r) {
            if (*count < UINT32_MAX)
                (*count)++;
            return v > r ? range : -range;
        }
    }
    return (qs_scalar)v;
}

/* One IMU (and magnetometer) sample at truth t: accumulate it, publish every decimation. */
static void imu_sample(qs_sensors *s, const qs_sensor_truth *t)
{
    const uint64_t k = s->imu_samples;
    const uint64_t imu_base = qs_rng_stream(s->seed, QS_RNG_STREAM_IMU);
    qs_scalar pg[3], pa[3];
    double g[3], a[3], m[3], n[6];

    /* The plain part first, its bits as qs_sensors_sample's; each effect added only when on
       (adding a zero would turn a -0 into +0). */
    plain_imu(s, t->step, t->rate_rad_s, t->specific_force_m_s2, pg, pa);
    for (int i = 0; i < 3; i++) {
        g[i] = (double)pg[i];
        a[i] = (double)pa[i];
    }
    if (s->gyro_white_rad_s > 0 || s->accel_white_m_s2 > 0) {
        for (unsigned j = 0; j < 3; j++)
            qs_rng_gauss2_at(imu_base, 6 * k + j, &n[2 * j]);
        for (int i = 0; i < 3; i++) {
            if (s->gyro_white_rad_s > 0)
                g[i] += s->gyro_white_rad_s * n[i];
            if (s->accel_white_m_s2 > 0)
                a[i] += s->accel_white_m_s2 * n[3 + i];
        }
    }
    if (s->gyro_walk_rad_s > 0 || s->accel_walk_m_s2 > 0) {
        for (unsigned j = 0; j < 3; j++)
            qs_rng_gauss2_at(imu_base, 6 * k + 3 + j, &n[2 * j]);
        for (int i = 0; i < 3; i++) {
            if (s->gyro_walk_rad_s > 0) {
                g[i] += s->gyro_walk_bias_rad_s[i];
                s->gyro_walk_bias_rad_s[i] += s->gyro_walk_rad_s * n[i];
            }
            if (s->accel_walk_m_s2 > 0) {
                a[i] += s->accel_walk_bias_m_s2[i];
                s->accel_walk_bias_m_s2[i] += s->accel_walk_m_s2 * n[3 + i];
            }
        }
    }
    if (s->vib_accel > 0 || s->vib_gyro > 0) {
        double vx = 0, vy = 0;
        for (int r = 0; r < 4; r++) {
            const double w = (double)t->omega_rad_s[r];
            qs_scalar sn, cs;
            qs_sincos((qs_scalar)s->vib_phase_rad[r], &sn, &cs);
            vx += w * w * (double)cs;
            vy += (double)t->spin[r] * (w * w * (double)sn);
        }
        if (s->vib_accel > 0) {
            a[0] += s->vib_accel * vx;
            a[1] += s->vib_accel * vy;
        }
        if (s->vib_gyro > 0) {
            g[0] += s->vib_gyro * vx;
            g[1] += s->vib_gyro * vy;
        }
    }
    field_body(s, t->quat, m);
    for (int i = 0; i < 3; i++)
        m[i] += (double)s->mag_bias_t[i];
    if (s->mag_noise_t > 0) {
        const uint64_t mag_base = qs_rng_stream(s->seed, QS_RNG_STREAM_MAG);
        qs_rng_gauss2_at(mag_base, 2 * k, &n[0]);
        qs_rng_gauss2_at(mag_base, 2 * k + 1, &n[2]);
        for (int i = 0; i < 3; i++)
            m[i] += s->mag_noise_t * n[i];
    }

    /* The first sample of an output is assigned, not added to 0 (keeps -0 and the bits of
       the plain sample when nothing is averaged). */
    for (int i = 0; i < 3; i++) {
        if (s->acc_count == 0) {
            s->acc_gyro[i] = g[i];
            s->acc_accel[i] = a[i];
            s->acc_mag[i] = m[i];
        } else {
            s->acc_gyro[i] += g[i];
            s->acc_accel[i] += a[i];
            s->acc_mag[i] += m[i];
        }
    }
    if (++s->acc_count >= s->decimation) {
        const double d = (double)s->decimation;
        for (int i = 0; i < 3; i++) {
            s->out_gyro_rad_s[i] = clip(s->acc_gyro[i] / d, s->gyro_range_rad_s, &s->gyro_clipped);
            s->out_accel_m_s2[i] =
                clip(s->acc_accel[i] / d, s->accel_range_m_s2, &s->accel_clipped);
            s->out_mag_t[i] = (qs_scalar)(s->acc_mag[i] / d);
        }
        s->acc_count = 0;
        s->have_output = true;
    }
    s->imu_samples = k + 1;
    s->imu_due_step = due_step(k + 1, s->imu_period_steps);
}

/* phi in [0, 2 pi) again after one step's increment (bit-portable: subtractions; a phase
   that is not finite restarts at 0). */
static double wrap_phase(double phi)
{
    if (phi >= 0 && phi < TWO_PI)
        return phi;
    if (!(fabs(phi) < 1e15))
        return 0.0;
    if (phi >= 2.0 * TWO_PI || phi < -TWO_PI) /* more than a turn a step */
        phi -= TWO_PI * (double)(int64_t)(phi / TWO_PI);
    while (phi >= TWO_PI)
        phi -= TWO_PI;
    while (phi < 0)
        phi += TWO_PI;
    return phi < TWO_PI ? phi : 0.0;
}

/* One GPS fix at truth t, pushed into the ring (setup keeps the ring from overflowing). */
static void gps_fix(qs_sensors *s, const qs_sensor_truth *t)
{
    const uint64_t f = s->gps_fixes;
    qs_gps_fix *fix = &s->gps[(s->gps_head + s->gps_count) & GPS_RING_MASK];
    for (int i = 0; i < 3; i++) {
        fix->pos_m[i] = t->pos_m[i];
        fix->vel_m_s[i] = t->vel_m_s[i];
    }
    if (s->gps_pos_noise_m > 0 || s->gps_alt_noise_m > 0 || s->gps_vel_noise_m_s > 0) {
        const uint64_t base = qs_rng_stream(s->seed, QS_RNG_STREAM_GPS);
        const double sigma[6] = { s->gps_pos_noise_m, s->gps_pos_noise_m, s->gps_alt_noise_m,
                                  s->gps_vel_noise_m_s, s->gps_vel_noise_m_s,
                                  s->gps_vel_noise_m_s };
        double n[6];
        for (unsigned j = 0; j < 3; j++)
            qs_rng_gauss2_at(base, 3 * f + j, &n[2 * j]);
        for (int i = 0; i < 3; i++) {
            if (sigma[i] > 0)
                fix->pos_m[i] = (qs_scalar)((double)t->pos_m[i] + sigma[i] * n[i]);
            if (sigma[3 + i] > 0)
                fix->vel_m_s[i] = (qs_scalar)((double)t->vel_m_s[i] + sigma[3 + i] * n[3 + i]);
        }
    }
    fix->due_step = t->step + s->gps_latency_steps;
    if (s->gps_count < QS_GPS_FIXES)
        s->gps_count++;
    else
        s->gps_head = (s->gps_head + 1u) & GPS_RING_MASK; /* not reached: setup's bound */
    s->gps_fixes = f + 1;
    s->gps_due_step = due_step(f + 1, s->gps_period_steps);
}

void qs_sensors_update(qs_sensors *s, const qs_sensor_truth *t)
{
    if (!s->realism)
        return;
    /* >= rather than ==: a caller that skipped steps gets the missed sample at the next. */
    if (t->step >= s->imu_due_step)
        imu_sample(s, t);
    if (s->vib_accel > 0 || s->vib_gyro > 0) {
        for (int r = 0; r < 4; r++)
            s->vib_phase_rad[r] =
                wrap_phase(s->vib_phase_rad[r] + (double)t->omega_rad_s[r] * s->dt_s);
    }
    if (t->step >= s->gps_due_step)
        gps_fix(s, t);
    while (s->gps_count > 0 && s->gps[s->gps_head].due_step <= t->step) {
        s->gps_out = s->gps[s->gps_head];
        s->have_gps = true;
        s->gps_head = (s->gps_head + 1u) & GPS_RING_MASK;
        s->gps_count--;
    }
}

void qs_sensors_read(const qs_sensors *s, const qs_sensor_truth *t, qs_sensor_sample *out)
{
    double b[3];
    field_body(s, t->quat, b);
    if (!s->realism) {
        qs_sensors_sample(s, t->step, t->rate_rad_s, t->specific_force_m_s2, t->pos_m[2], out);
        for (int i = 0; i < 3; i++) {
            out->mag_t[i] = (qs_scalar)(b[i] + (double)s->mag_bias_t[i]);
            out->gps_pos_m[i] = t->pos_m[i];
            out->gps_vel_m_s[i] = t->vel_m_s[i];
        }
        return;
    }
    out->baro_pa = plain_baro(s, t->step, t->pos_m[2]);
    for (int i = 0; i < 3; i++) {
        if (s->have_output) {
            out->gyro_rad_s[i] = s->out_gyro_rad_s[i];
            out->accel_m_s2[i] = s->out_accel_m_s2[i];
            out->mag_t[i] = s->out_mag_t[i];
        } else {
            out->gyro_rad_s[i] = t->rate_rad_s[i];
            out->accel_m_s2[i] = t->specific_force_m_s2[i];
            out->mag_t[i] = (qs_scalar)b[i];
        }
        out->gps_pos_m[i] = s->have_gps ? s->gps_out.pos_m[i] : t->pos_m[i];
        out->gps_vel_m_s[i] = s->have_gps ? s->gps_out.vel_m_s[i] : t->vel_m_s[i];
    }
}
