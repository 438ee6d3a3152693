#include "hal/bridge_ardupilot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "le_bytes.h"

qs_err hal_ap_servo_decode(const uint8_t *buf, size_t len, hal_ap_servo *out)
{
    if (buf == NULL || out == NULL || len < 2)
        return QS_ERR_ARG;
    const uint16_t magic = le_get_u16(buf);
    const int channels = magic == HAL_AP_MAGIC_16 ? 16 : magic == HAL_AP_MAGIC_32 ? 32 : 0;
    if (channels == 0 || len != (size_t)(8 + 2 * channels) || le_get_u16(&buf[2]) == 0)
        return QS_ERR_ARG;
    out->frame_rate_hz = le_get_u16(&buf[2]);
    out->frame_count = le_get_u32(&buf[4]);
    out->channels = (uint8_t)channels;
    memset(out->pwm_us, 0, sizeof out->pwm_us);
    for (int i = 0; i < channels; i++)
        out->pwm_us[i] = le_get_u16(&buf[8 + 2 * i]);
    return QS_OK;
}

size_t hal_ap_servo_encode(const hal_ap_servo *s, uint8_t out[HAL_AP_SERVO32_BYTES])
{
    const int channels = s->channels == 32 ? 32 : 16;
    const uint16_t magic = channels == 32 ? HAL_AP_MAGIC_32 : HAL_AP_MAGIC_16;
    uint8_t *p = le_put_u16(out, magic);
    p = le_put_u16(p, s->frame_rate_hz);
    p = le_put_u32(p, s->frame_count);
    for (int i = 0; i < channels; i++)
        p = le_put_u16(p, s->pwm_us[i]);
    return (size_t)(8 + 2 * channels);
}

void hal_ap_session_init(hal_ap_session *s)
{
    memset(s, 0, sizeof *s);
}

hal_ap_frame_kind hal_ap_session_take(hal_ap_session *s, const hal_ap_servo *pkt,
                                      bool *rate_changed)
{
    hal_ap_frame_kind k = HAL_AP_FRAME_NEW;
    *rate_changed = false;
    if (s->started) {
        if (pkt->frame_count == s->last_count)
            k = HAL_AP_FRAME_REPEAT;
        else if (pkt->frame_count < s->last_count)
            k = HAL_AP_FRAME_RESTART;
        else if (pkt->frame_count - s->last_count > 1u)
            k = HAL_AP_FRAME_GAP;
        *rate_changed = k != HAL_AP_FRAME_RESTART && pkt->frame_rate_hz != s->rate_hz;
    }
    s->frames++;
    s->repeats += k == HAL_AP_FRAME_REPEAT;
    s->restarts += k == HAL_AP_FRAME_RESTART;
    if (k == HAL_AP_FRAME_GAP) {
        s->gaps++;
        s->frames_missed += pkt->frame_count - s->last_count - 1u;
    }
    s->rate_changes += *rate_changed;
    s->started = true;
    s->last_count = pkt->frame_count;
    s->rate_hz = pkt->frame_rate_hz;
    return k;
}

void hal_ap_state_from(const qs_sensor_sample *s, const qs_scalar pos_w_m[3],
                       const qs_scalar vel_w_m_s[3], const qs_scalar quat_b2w[4],
                       double timestamp_s, hal_ap_state *out)
{
    /* FLU -> FRD and world (north, west, up) -> NED: the second and third axes flip. */
    static const double flip[3] = { 1.0, -1.0, -1.0 };
    out->timestamp_s = timestamp_s;
    for (int i = 0; i < 3; i++) {
        out->gyro_rad_s[i] = flip[i] * (double)s->gyro_rad_s[i];
        out->accel_m_s2[i] = flip[i] * (double)s->accel_m_s2[i];
        out->position_m[i] = flip[i] * (double)pos_w_m[i];
        out->velocity_m_s[i] = flip[i] * (double)vel_w_m_s[i];
    }
    out->quat[0] = (double)quat_b2w[0];
    out->quat[1] = (double)quat_b2w[1];
    out->quat[2] = -(double)quat_b2w[2];
    out->quat[3] = -(double)quat_b2w[3];
    out->rangefinder = out->airspeed = out->battery = false;
    out->rng_1_m = out->airspeed_m_s = out->voltage_v = out->current_a = 0;
}

/* Append "[a,b,c]" of n values at precision digits. */
static int put_vec(char *p, size_t cap, const double *v, int n, int digits)
{
    int w = snprintf(p, cap, "[");
    for (int i = 0; i < n && w >= 0 && (size_t)w < cap; i++)
        w += snprintf(p + w, cap - (size_t)w, i == 0 ? "%.*g" : ",%.*g", digits, v[i]);
    if (w >= 0 && (size_t)w < cap)
        w += snprintf(p + w, cap - (size_t)w, "]");
    return w;
}

size_t hal_ap_json_encode(const hal_ap_state *st, char *out, size_t cap)
{
    const double *all[6] = { st->gyro_rad_s, st->accel_m_s2, st->position_m, st->velocity_m_s,
                             st->quat, NULL };
    bool finite = isfinite(st->timestamp_s) && isfinite(st->voltage_v) &&
                  isfinite(st->current_a) && isfinite(st->rng_1_m) && isfinite(st->airspeed_m_s);
    for (int k = 0; all[k] != NULL; k++)
        for (int i = 0; i < (k == 4 ? 4 : 3); i++)
            finite = finite && isfinite(all[k][i]);
    if (out == NULL || cap < HAL_AP_JSON_MAX || !finite)
        return 0;
    /* Floats in ArduPilot but the time and the position: 9 digits are a float exactly. */
    int w = snprintf(out, cap, "\n{\"timestamp\":%.17g,\"imu\":{\"gyro\":", st->timestamp_s);
    w += put_vec(out + w, cap - (size_t)w, st->gyro_rad_s, 3, 9);
    w += snprintf(out + w, cap - (size_t)w, ",\"accel_body\":");
    w += put_vec(out + w, cap - (size_t)w, st->accel_m_s2, 3, 9);
    w += snprintf(out + w, cap - (size_t)w, "},\"position\":");
    w += put_vec(out + w, cap - (size_t)w, st->position_m, 3, 17);
    w += snprintf(out + w, cap - (size_t)w, ",\"velocity\":");
    w += put_vec(out + w, cap - (size_t)w, st->velocity_m_s, 3, 9);
    w += snprintf(out + w, cap - (size_t)w, ",\"quaternion\":");
    w += put_vec(out + w, cap - (size_t)w, st->quat, 4, 9);
    if (st->rangefinder)
        w += snprintf(out + w, cap - (size_t)w, ",\"rng_1\":%.9g", st->rng_1_m);
    if (st->airspeed)
        w += snprintf(out + w, cap - (size_t)w, ",\"airspeed\":%.9g", st->airspeed_m_s);
    if (st->battery)
        w += snprintf(out + w, cap - (size_t)w, ",\"battery\":{\"voltage\":%.9g,\"current\":%.9g}",
                      st->voltage_v, st->current_a);
    w += snprintf(out + w, cap - (size_t)w, "}\n");
    if (w < 0 || (size_t)w >= cap)
        return 0;
    return (size_t)w;
}
