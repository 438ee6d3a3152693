#include "hal/bridge_betaflight.h"

#include <math.h>
#include <string.h>

#include "qs/scalar.h"

#include "le_bytes.h"

/* WGS84's equatorial radius: the local tangent plane's scale (metres to degrees). */
#define EARTH_R_M 6378137.0
#define PI 3.14159265358979323846

qs_err hal_bf_home_init(hal_bf_home *h, double lat_deg, double lon_deg, double alt_m)
{
    if (h == NULL || !isfinite(lat_deg) || !isfinite(lon_deg) || !isfinite(alt_m))
        return QS_ERR_ARG;
    if (!(fabs(lat_deg) < 89.0) || !(fabs(lon_deg) <= 180.0))
        return QS_ERR_RANGE;
    h->lat_deg = lat_deg;
    h->lon_deg = lon_deg;
    h->alt_m = alt_m;
    h->m_to_lat_deg = 180.0 / (PI * EARTH_R_M);
    /* cos of the home latitude, once: the project's own cos (bit-portable). */
    h->m_to_lon_deg = h->m_to_lat_deg / (double)qs_cos((qs_scalar)(lat_deg * PI / 180.0));
    return QS_OK;
}

void hal_bf_fdm_from_sample(const qs_sensor_sample *s, const qs_scalar quat_b2w[4],
                            const hal_bf_home *home, double timestamp_s, hal_bf_fdm *out)
{
    out->timestamp_s = timestamp_s;
    out->gyro_rad_s[0] = (double)s->gyro_rad_s[0];
    out->gyro_rad_s[1] = -(double)s->gyro_rad_s[1];
    out->gyro_rad_s[2] = (double)s->gyro_rad_s[2];
    for (int i = 0; i < 3; i++)
        out->accel_m_s2[i] = -(double)s->accel_m_s2[i];
    /* body FRD -> NED (qs/ned.h): (w, x, -y, -z) */
    out->quat[0] = (double)quat_b2w[0];
    out->quat[1] = (double)quat_b2w[1];
    out->quat[2] = -(double)quat_b2w[2];
    out->quat[3] = -(double)quat_b2w[3];
    /* ENU from world x north, y west, z up */
    out->velocity_m_s[0] = -(double)s->gps_vel_m_s[1];
    out->velocity_m_s[1] = (double)s->gps_vel_m_s[0];
    out->velocity_m_s[2] = (double)s->gps_vel_m_s[2];
    /* Mirrored about the first fix, as Betaflight reads it back: lat0 - dN, lon0 - dE. */
    const double d_north = (double)s->gps_pos_m[0], d_east = -(double)s->gps_pos_m[1];
    out->position[0] = home->lon_deg - d_east * home->m_to_lon_deg;
    out->position[1] = home->lat_deg - d_north * home->m_to_lat_deg;
    out->position[2] = home->alt_m + (double)s->gps_pos_m[2];
    out->pressure_pa = (double)s->baro_pa;
}

size_t hal_bf_fdm_encode(const hal_bf_fdm *f, uint8_t out[HAL_BF_FDM_BYTES])
{
    uint8_t *p = le_put_double(out, f->timestamp_s);
    for (int i = 0; i < 3; i++)
        p = le_put_double(p, f->gyro_rad_s[i]);
    for (int i = 0; i < 3; i++)
        p = le_put_double(p, f->accel_m_s2[i]);
    for (int i = 0; i < 4; i++)
        p = le_put_double(p, f->quat[i]);
    for (int i = 0; i < 3; i++)
        p = le_put_double(p, f->velocity_m_s[i]);
    for (int i = 0; i < 3; i++)
        p = le_put_double(p, f->position[i]);
    (void)le_put_double(p, f->pressure_pa);
    return HAL_BF_FDM_BYTES;
}

qs_err hal_bf_fdm_decode(const uint8_t *buf, size_t len, hal_bf_fdm *out)
{
    if (buf == NULL || out == NULL || len != HAL_BF_FDM_BYTES)
        return QS_ERR_ARG;
    const uint8_t *p = buf;
    out->timestamp_s = le_get_double(p);
    p += 8;
    double *const fields[] = { out->gyro_rad_s, out->accel_m_s2, out->quat, out->velocity_m_s,
                               out->position };
    const int counts[] = { 3, 3, 4, 3, 3 };
    for (int f = 0; f < 5; f++)
        for (int i = 0; i < counts[f]; i++, p += 8)
            fields[f][i] = le_get_double(p);
    out->pressure_pa = le_get_double(p);
    return QS_OK;
}

size_t hal_bf_rc_encode(double timestamp_s, const uint16_t channels[HAL_BF_RC_CHANNELS],
                        uint8_t out[HAL_BF_RC_BYTES])
{
    uint8_t *p = le_put_double(out, timestamp_s);
    for (int i = 0; i < HAL_BF_RC_CHANNELS; i++)
        p = le_put_u16(p, channels[i]);
    return HAL_BF_RC_BYTES;
}

qs_err hal_bf_rc_decode(const uint8_t *buf, size_t len, double *timestamp_s,
                        uint16_t channels[HAL_BF_RC_CHANNELS])
{
    if (buf == NULL || len != HAL_BF_RC_BYTES)
        return QS_ERR_ARG;
    *timestamp_s = le_get_double(buf);
    for (int i = 0; i < HAL_BF_RC_CHANNELS; i++)
        channels[i] = le_get_u16(&buf[8 + 2 * i]);
    return QS_OK;
}

qs_err hal_bf_servo_raw_decode(const uint8_t *buf, size_t len, uint16_t *motor_count,
                               float pwm_us[HAL_BF_PWM_CHANNELS])
{
    if (buf == NULL || len != HAL_BF_SERVO_RAW_BYTES)
        return QS_ERR_ARG;
    const uint16_t n = le_get_u16(buf);
    if (n > HAL_BF_PWM_CHANNELS)
        return QS_ERR_ARG;
    float v[HAL_BF_PWM_CHANNELS];
    for (int i = 0; i < HAL_BF_PWM_CHANNELS; i++) {
        v[i] = le_get_float(&buf[4 + 4 * i]);
        if (!isfinite(v[i]))
            return QS_ERR_ARG;
    }
    *motor_count = n;
    memcpy(pwm_us, v, sizeof v);
    return QS_OK;
}

size_t hal_bf_servo_raw_encode(uint16_t motor_count, const float pwm_us[HAL_BF_PWM_CHANNELS],
                               uint8_t out[HAL_BF_SERVO_RAW_BYTES])
{
    uint8_t *p = le_put_u16(out, motor_count);
    *p++ = 0;
    *p++ = 0;
    for (int i = 0; i < HAL_BF_PWM_CHANNELS; i++)
        p = le_put_float(p, pwm_us[i]);
    return HAL_BF_SERVO_RAW_BYTES;
}

qs_err hal_bf_servo_decode(const uint8_t *buf, size_t len, float speed[4])
{
    if (buf == NULL || len != HAL_BF_SERVO_BYTES)
        return QS_ERR_ARG;
    float v[4];
    for (int i = 0; i < 4; i++) {
        v[i] = le_get_float(&buf[4 * i]);
        if (!isfinite(v[i]))
            return QS_ERR_ARG;
    }
    memcpy(speed, v, sizeof v);
    return QS_OK;
}

size_t hal_bf_servo_encode(const float speed[4], uint8_t out[HAL_BF_SERVO_BYTES])
{
    uint8_t *p = out;
    for (int i = 0; i < 4; i++)
        p = le_put_float(p, speed[i]);
    return HAL_BF_SERVO_BYTES;
}
