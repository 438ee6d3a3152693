#include "qs/sensors.h"

#include "qs/explog.h"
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

void qs_sensors_sample(const qs_sensors *s, uint64_t step, const qs_scalar rate_rad_s[3],
                       const qs_scalar specific_force_m_s2[3], qs_scalar z_m,
                       qs_sensor_sample *out)
{
    double n[2 * PAIRS_PER_STEP] = { 0 };
    const bool imu_noise = s->gyro_noise_rad_s > 0 || s->accel_noise_m_s2 > 0;
    if (imu_noise) {
        for (unsigned k = 0; k < 3; k++)
            qs_sensors_gauss2(s->seed, step, k, &n[2 * k]);
    }
    if (s->baro_noise_pa > 0)
        qs_sensors_gauss2(s->seed, step, 3, &n[6]);
    for (int i = 0; i < 3; i++) {
        out->gyro_rad_s[i] = rate_rad_s[i] + s->gyro_bias_rad_s[i] +
                             (qs_scalar)(s->gyro_noise_rad_s * n[i]);
        out->accel_m_s2[i] = specific_force_m_s2[i] + s->accel_bias_m_s2[i] +
                             (qs_scalar)(s->accel_noise_m_s2 * n[3 + i]);
    }
    out->baro_pa = (qs_scalar)(qs_isa_pressure_pa(s->baro_alt0_m + (double)z_m) +
                               (double)s->baro_bias_pa + s->baro_noise_pa * n[6]);
}
