#include "hal/bridge_px4.h"

#include <math.h>
#include <string.h>

#include "qs/explog.h"
#include "qs/ned.h"

#include "le_bytes.h"

#define PI 3.14159265358979323846
#define G0_M_S2 9.80665
#define GAUSS_PER_TESLA 1e4

/* ISA constants as core/src/sensors.c has them (ICAO Doc 7488), for the inverse. */
#define ISA_P0_PA 101325.0
#define ISA_T0_K 288.15
#define ISA_LAPSE_K_M 0.0065
#define ISA_R_J_KG_K 287.05287
#define ISA_H11_M 11000.0
#define ISA_T11_K 216.65

/* ---- CRC-16/MCRF4XX ---- */

uint16_t hal_px4_crc_init(void)
{
    return 0xFFFFu;
}

uint16_t hal_px4_crc_accumulate(uint16_t crc, uint8_t byte)
{
    /* The reflected polynomial 0x8408, one bit at a time: clear, and fast enough here. */
    crc ^= byte;
    for (int k = 0; k < 8; k++)
        crc = (uint16_t)((crc & 1u) ? (crc >> 1) ^ 0x8408u : crc >> 1);
    return crc;
}

uint16_t hal_px4_crc_accumulate_buf(uint16_t crc, const uint8_t *buf, size_t len)
{
    for (size_t i = 0; i < len; i++)
        crc = hal_px4_crc_accumulate(crc, buf[i]);
    return crc;
}

/* ---- the five messages' table ---- */

typedef struct msg_info {
    uint32_t id;
    uint8_t len, crc_extra;
} msg_info;

static const msg_info MSGS[] = {
    { HAL_PX4_MSG_HEARTBEAT, HAL_PX4_LEN_HEARTBEAT, HAL_PX4_CRC_EXTRA_HEARTBEAT },
    { HAL_PX4_MSG_HIL_ACTUATOR_CONTROLS, HAL_PX4_LEN_HIL_ACTUATOR_CONTROLS,
      HAL_PX4_CRC_EXTRA_HIL_ACTUATOR_CONTROLS },
    { HAL_PX4_MSG_HIL_SENSOR, HAL_PX4_LEN_HIL_SENSOR, HAL_PX4_CRC_EXTRA_HIL_SENSOR },
    { HAL_PX4_MSG_HIL_GPS, HAL_PX4_LEN_HIL_GPS, HAL_PX4_CRC_EXTRA_HIL_GPS },
    { HAL_PX4_MSG_HIL_STATE_QUATERNION, HAL_PX4_LEN_HIL_STATE_QUATERNION,
      HAL_PX4_CRC_EXTRA_HIL_STATE_QUATERNION },
};

static const msg_info *find_msg(uint32_t msgid)
{
    for (size_t i = 0; i < sizeof MSGS / sizeof MSGS[0]; i++)
        if (MSGS[i].id == msgid)
            return &MSGS[i];
    return NULL;
}

bool hal_px4_msg_info(uint32_t msgid, uint8_t *full_len, uint8_t *crc_extra)
{
    const msg_info *m = find_msg(msgid);
    if (m == NULL)
        return false;
    if (full_len != NULL)
        *full_len = m->len;
    if (crc_extra != NULL)
        *crc_extra = m->crc_extra;
    return true;
}

/* The frame's CRC: bytes 1 .. end of payload (n = 10 + len bytes from the 0xFD), then
   CRC_EXTRA. */
static uint16_t frame_crc(const uint8_t *frame, size_t n, uint8_t crc_extra)
{
    const uint16_t crc = hal_px4_crc_accumulate_buf(hal_px4_crc_init(), frame + 1, n - 1);
    return hal_px4_crc_accumulate(crc, crc_extra);
}

/* ---- frame encode ---- */

size_t hal_px4_frame_encode(uint8_t seq, uint8_t sysid, uint8_t compid, uint32_t msgid,
                            const uint8_t *payload, size_t len, uint8_t out[HAL_PX4_FRAME_MAX])
{
    const msg_info *m = find_msg(msgid);
    if (m == NULL || len > m->len || out == NULL || (payload == NULL && len > 0))
        return 0;
    /* MAVLink 2 trims the payload's trailing zeros, keeping at least one byte. */
    while (len > 0 && payload[len - 1] == 0)
        len--;
    uint8_t *p = out;
    *p++ = HAL_PX4_STX;
    *p++ = (uint8_t)(len > 0 ? len : 1);
    *p++ = 0; /* incompat_flags */
    *p++ = 0; /* compat_flags */
    *p++ = seq;
    *p++ = sysid;
    *p++ = compid;
    p = le_put(p, msgid, 3);
    if (len > 0)
        memcpy(p, payload, len);
    else
        p[0] = 0;
    const size_t n = HAL_PX4_HEADER_BYTES + out[1];
    (void)le_put_u16(&out[n], frame_crc(out, n, m->crc_extra));
    return n + HAL_PX4_CRC_BYTES;
}

/* ---- parser ---- */

void hal_px4_parser_init(hal_px4_parser *p)
{
    if (p != NULL)
        *p = (hal_px4_parser){ 0 };
}

/*
 * How many bytes the candidate in buf needs before the next decision: its header, then its
 * whole length (0 when buf is empty: the caller hunts in the input for a start byte).
 */
static size_t wanted(const hal_px4_parser *p)
{
    if (p->have == 0)
        return 0;
    if (p->buf[0] == HAL_PX4_STX_V1)
        return p->have < 6 ? 6 : (size_t)8 + p->buf[1];
    if (p->have < HAL_PX4_HEADER_BYTES)
        return HAL_PX4_HEADER_BYTES;
    const size_t sig = (p->buf[2] & HAL_PX4_INCOMPAT_SIGNED) ? HAL_PX4_SIGNATURE_BYTES : 0;
    return (size_t)HAL_PX4_HEADER_BYTES + p->buf[1] + HAL_PX4_CRC_BYTES + sig;
}

static bool is_stx(uint8_t b)
{
    return b == HAL_PX4_STX || b == HAL_PX4_STX_V1;
}

/* Drop buf's first n bytes, then any that cannot start a frame (counted as skipped). */
static void drop(hal_px4_parser *p, size_t n)
{
    size_t k = n;
    while (k < p->have && !is_stx(p->buf[k]))
        k++;
    p->skipped_bytes += k - n;
    memmove(p->buf, p->buf + k, p->have - k);
    p->have = (uint16_t)(p->have - k);
}

/*
 * Decide on the candidate at buf[0] (have >= wanted): true with a frame in out; false when
 * it was dropped (the caller looks again: what follows may already be complete).
 */
static bool decide(hal_px4_parser *p, hal_px4_frame *out)
{
    const uint8_t *b = p->buf;
    const size_t total = wanted(p);
    if (b[0] == HAL_PX4_STX_V1) {
        p->v1_frames++;
        drop(p, total);
        return false;
    }
    if ((b[2] & ~(unsigned)HAL_PX4_INCOMPAT_SIGNED) != 0) {
        p->bad_flags++;
        drop(p, 1);
        return false;
    }
    const uint32_t msgid = (uint32_t)le_get(&b[7], 3);
    const msg_info *m = find_msg(msgid);
    if (m == NULL) {
        p->unknown_id++;
        drop(p, total);
        return false;
    }
    const size_t n = HAL_PX4_HEADER_BYTES + b[1];
    if (frame_crc(b, n, m->crc_extra) != le_get_u16(&b[n])) {
        /* Perhaps no frame started here: look for one from the next byte on. */
        p->bad_crc++;
        drop(p, 1);
        return false;
    }
    if (b[1] > m->len) {
        p->wrong_length++;
        drop(p, total);
        return false;
    }
    out->msgid = msgid;
    out->incompat_flags = b[2];
    out->seq = b[4];
    out->sysid = b[5];
    out->compid = b[6];
    out->wire_len = b[1];
    out->len = m->len;
    memset(out->payload, 0, sizeof out->payload);
    memcpy(out->payload, &b[HAL_PX4_HEADER_BYTES], b[1]);
    if (b[2] & HAL_PX4_INCOMPAT_SIGNED)
        p->signed_frames++;
    p->frames_ok++;
    drop(p, total);
    return true;
}

bool hal_px4_parser_next(hal_px4_parser *p, const uint8_t **data, size_t *len,
                         hal_px4_frame *out)
{
    if (p == NULL || data == NULL || len == NULL || out == NULL || (*data == NULL && *len > 0))
        return false;
    const uint8_t *in = *data;
    size_t left = *len;
    bool got = false;
    while (!got) {
        size_t need = wanted(p);
        if (need > 0 && p->have >= need) {
            got = decide(p, out);
            continue;
        }
        if (left == 0)
            break;
        if (need == 0) {
            /* Hunting: straight through the input, nothing buffered until a start byte. */
            size_t k = 0;
            while (k < left && !is_stx(in[k]))
                k++;
            p->skipped_bytes += k;
            in += k;
            left -= k;
            if (left == 0)
                break;
            need = 1;
        }
        size_t take = need - p->have;
        if (take > left)
            take = left;
        memcpy(p->buf + p->have, in, take);
        p->have = (uint16_t)(p->have + take);
        in += take;
        left -= take;
    }
    *data = in;
    *len = left;
    return got;
}

/* ---- messages ---- */

static bool all_finite(const float *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return false;
    return true;
}

static uint8_t *put_floats(uint8_t *p, const float *v, int n)
{
    for (int i = 0; i < n; i++)
        p = le_put_float(p, v[i]);
    return p;
}

static const uint8_t *get_floats(const uint8_t *p, float *v, int n)
{
    for (int i = 0; i < n; i++, p += 4)
        v[i] = le_get_float(p);
    return p;
}

static bool is_msg(const hal_px4_frame *f, uint32_t msgid)
{
    return f != NULL && f->msgid == msgid;
}

size_t hal_px4_heartbeat_pack(const hal_px4_heartbeat *m, uint8_t out[HAL_PX4_LEN_HEARTBEAT])
{
    uint8_t *p = le_put_u32(out, m->custom_mode);
    *p++ = m->type;
    *p++ = m->autopilot;
    *p++ = m->base_mode;
    *p++ = m->system_status;
    *p = m->mavlink_version;
    return HAL_PX4_LEN_HEARTBEAT;
}

qs_err hal_px4_heartbeat_unpack(const hal_px4_frame *f, hal_px4_heartbeat *out)
{
    if (!is_msg(f, HAL_PX4_MSG_HEARTBEAT) || out == NULL)
        return QS_ERR_ARG;
    const uint8_t *b = f->payload;
    out->custom_mode = le_get_u32(b);
    out->type = b[4];
    out->autopilot = b[5];
    out->base_mode = b[6];
    out->system_status = b[7];
    out->mavlink_version = b[8];
    return QS_OK;
}

size_t hal_px4_encode_heartbeat(uint8_t seq, uint8_t sysid, uint8_t compid,
                                const hal_px4_heartbeat *m, uint8_t out[HAL_PX4_FRAME_MAX])
{
    uint8_t b[HAL_PX4_LEN_HEARTBEAT];
    const size_t n = hal_px4_heartbeat_pack(m, b);
    return hal_px4_frame_encode(seq, sysid, compid, HAL_PX4_MSG_HEARTBEAT, b, n, out);
}

/* HIL_SENSOR's 13 floats in wire order. */
static void sensor_floats(const hal_px4_hil_sensor *m, float v[13])
{
    memcpy(&v[0], m->accel_m_s2, sizeof m->accel_m_s2);
    memcpy(&v[3], m->gyro_rad_s, sizeof m->gyro_rad_s);
    memcpy(&v[6], m->mag_gauss, sizeof m->mag_gauss);
    v[9] = m->abs_pressure_hpa;
    v[10] = m->diff_pressure_hpa;
    v[11] = m->pressure_alt_m;
    v[12] = m->temperature_degc;
}

size_t hal_px4_hil_sensor_pack(const hal_px4_hil_sensor *m, uint8_t out[HAL_PX4_LEN_HIL_SENSOR])
{
    float v[13];
    sensor_floats(m, v);
    uint8_t *p = le_put_u64(out, m->time_usec);
    p = put_floats(p, v, 13);
    p = le_put_u32(p, m->fields_updated);
    *p = m->id;
    return HAL_PX4_LEN_HIL_SENSOR;
}

qs_err hal_px4_hil_sensor_unpack(const hal_px4_frame *f, hal_px4_hil_sensor *out)
{
    if (!is_msg(f, HAL_PX4_MSG_HIL_SENSOR) || out == NULL)
        return QS_ERR_ARG;
    const uint8_t *b = f->payload;
    float v[13];
    (void)get_floats(&b[8], v, 13);
    out->time_usec = le_get_u64(b);
    memcpy(out->accel_m_s2, &v[0], sizeof out->accel_m_s2);
    memcpy(out->gyro_rad_s, &v[3], sizeof out->gyro_rad_s);
    memcpy(out->mag_gauss, &v[6], sizeof out->mag_gauss);
    out->abs_pressure_hpa = v[9];
    out->diff_pressure_hpa = v[10];
    out->pressure_alt_m = v[11];
    out->temperature_degc = v[12];
    out->fields_updated = le_get_u32(&b[60]);
    out->id = b[64];
    return QS_OK;
}

size_t hal_px4_encode_hil_sensor(uint8_t seq, uint8_t sysid, uint8_t compid,
                                 const hal_px4_hil_sensor *m, uint8_t out[HAL_PX4_FRAME_MAX])
{
    float v[13];
    sensor_floats(m, v);
    if (!all_finite(v, 13))
        return 0;
    uint8_t b[HAL_PX4_LEN_HIL_SENSOR];
    const size_t n = hal_px4_hil_sensor_pack(m, b);
    return hal_px4_frame_encode(seq, sysid, compid, HAL_PX4_MSG_HIL_SENSOR, b, n, out);
}

size_t hal_px4_hil_gps_pack(const hal_px4_hil_gps *m, uint8_t out[HAL_PX4_LEN_HIL_GPS])
{
    uint8_t *p = le_put_u64(out, m->time_usec);
    p = le_put_u32(p, (uint32_t)m->lat_e7);
    p = le_put_u32(p, (uint32_t)m->lon_e7);
    p = le_put_u32(p, (uint32_t)m->alt_mm);
    p = le_put_u16(p, m->eph);
    p = le_put_u16(p, m->epv);
    p = le_put_u16(p, m->vel_cm_s);
    for (int i = 0; i < 3; i++)
        p = le_put_u16(p, (uint16_t)m->vel_ned_cm_s[i]);
    p = le_put_u16(p, m->cog_cdeg);
    *p++ = m->fix_type;
    *p++ = m->satellites_visible;
    *p++ = m->id;
    (void)le_put_u16(p, m->yaw_cdeg);
    return HAL_PX4_LEN_HIL_GPS;
}

qs_err hal_px4_hil_gps_unpack(const hal_px4_frame *f, hal_px4_hil_gps *out)
{
    if (!is_msg(f, HAL_PX4_MSG_HIL_GPS) || out == NULL)
        return QS_ERR_ARG;
    const uint8_t *b = f->payload;
    out->time_usec = le_get_u64(b);
    out->lat_e7 = (int32_t)le_get_u32(&b[8]);
    out->lon_e7 = (int32_t)le_get_u32(&b[12]);
    out->alt_mm = (int32_t)le_get_u32(&b[16]);
    out->eph = le_get_u16(&b[20]);
    out->epv = le_get_u16(&b[22]);
    out->vel_cm_s = le_get_u16(&b[24]);
    for (int i = 0; i < 3; i++)
        out->vel_ned_cm_s[i] = (int16_t)le_get_u16(&b[26 + 2 * i]);
    out->cog_cdeg = le_get_u16(&b[32]);
    out->fix_type = b[34];
    out->satellites_visible = b[35];
    out->id = b[36];
    out->yaw_cdeg = le_get_u16(&b[37]);
    return QS_OK;
}

size_t hal_px4_encode_hil_gps(uint8_t seq, uint8_t sysid, uint8_t compid,
                              const hal_px4_hil_gps *m, uint8_t out[HAL_PX4_FRAME_MAX])
{
    uint8_t b[HAL_PX4_LEN_HIL_GPS];
    const size_t n = hal_px4_hil_gps_pack(m, b);
    return hal_px4_frame_encode(seq, sysid, compid, HAL_PX4_MSG_HIL_GPS, b, n, out);
}

size_t hal_px4_hil_state_quaternion_pack(const hal_px4_hil_state_quaternion *m,
                                         uint8_t out[HAL_PX4_LEN_HIL_STATE_QUATERNION])
{
    uint8_t *p = le_put_u64(out, m->time_usec);
    p = put_floats(p, m->quat, 4);
    p = put_floats(p, m->rate_rad_s, 3);
    p = le_put_u32(p, (uint32_t)m->lat_e7);
    p = le_put_u32(p, (uint32_t)m->lon_e7);
    p = le_put_u32(p, (uint32_t)m->alt_mm);
    for (int i = 0; i < 3; i++)
        p = le_put_u16(p, (uint16_t)m->vel_ned_cm_s[i]);
    p = le_put_u16(p, m->ind_airspeed_cm_s);
    p = le_put_u16(p, m->true_airspeed_cm_s);
    for (int i = 0; i < 3; i++)
        p = le_put_u16(p, (uint16_t)m->accel_mg[i]);
    return HAL_PX4_LEN_HIL_STATE_QUATERNION;
}

qs_err hal_px4_hil_state_quaternion_unpack(const hal_px4_frame *f,
                                           hal_px4_hil_state_quaternion *out)
{
    if (!is_msg(f, HAL_PX4_MSG_HIL_STATE_QUATERNION) || out == NULL)
        return QS_ERR_ARG;
    const uint8_t *b = f->payload;
    out->time_usec = le_get_u64(b);
    (void)get_floats(get_floats(&b[8], out->quat, 4), out->rate_rad_s, 3);
    out->lat_e7 = (int32_t)le_get_u32(&b[36]);
    out->lon_e7 = (int32_t)le_get_u32(&b[40]);
    out->alt_mm = (int32_t)le_get_u32(&b[44]);
    for (int i = 0; i < 3; i++) {
        out->vel_ned_cm_s[i] = (int16_t)le_get_u16(&b[48 + 2 * i]);
        out->accel_mg[i] = (int16_t)le_get_u16(&b[58 + 2 * i]);
    }
    out->ind_airspeed_cm_s = le_get_u16(&b[54]);
    out->true_airspeed_cm_s = le_get_u16(&b[56]);
    return QS_OK;
}

size_t hal_px4_encode_hil_state_quaternion(uint8_t seq, uint8_t sysid, uint8_t compid,
                                           const hal_px4_hil_state_quaternion *m,
                                           uint8_t out[HAL_PX4_FRAME_MAX])
{
    if (!all_finite(m->quat, 4) || !all_finite(m->rate_rad_s, 3))
        return 0;
    uint8_t b[HAL_PX4_LEN_HIL_STATE_QUATERNION];
    const size_t n = hal_px4_hil_state_quaternion_pack(m, b);
    return hal_px4_frame_encode(seq, sysid, compid, HAL_PX4_MSG_HIL_STATE_QUATERNION, b, n, out);
}

size_t hal_px4_hil_actuator_controls_pack(const hal_px4_hil_actuator_controls *m,
                                          uint8_t out[HAL_PX4_LEN_HIL_ACTUATOR_CONTROLS])
{
    uint8_t *p = le_put_u64(out, m->time_usec);
    p = le_put_u64(p, m->flags);
    p = put_floats(p, m->controls, 16);
    *p = m->mode;
    return HAL_PX4_LEN_HIL_ACTUATOR_CONTROLS;
}

qs_err hal_px4_hil_actuator_controls_unpack(const hal_px4_frame *f,
                                            hal_px4_hil_actuator_controls *out)
{
    if (!is_msg(f, HAL_PX4_MSG_HIL_ACTUATOR_CONTROLS) || out == NULL)
        return QS_ERR_ARG;
    const uint8_t *b = f->payload;
    out->time_usec = le_get_u64(b);
    out->flags = le_get_u64(&b[8]);
    (void)get_floats(&b[16], out->controls, 16);
    out->mode = b[80];
    return QS_OK;
}

size_t hal_px4_encode_hil_actuator_controls(uint8_t seq, uint8_t sysid, uint8_t compid,
                                            const hal_px4_hil_actuator_controls *m,
                                            uint8_t out[HAL_PX4_FRAME_MAX])
{
    if (!all_finite(m->controls, 16))
        return 0;
    uint8_t b[HAL_PX4_LEN_HIL_ACTUATOR_CONTROLS];
    const size_t n = hal_px4_hil_actuator_controls_pack(m, b);
    return hal_px4_frame_encode(seq, sysid, compid, HAL_PX4_MSG_HIL_ACTUATOR_CONTROLS, b, n,
                                out);
}

/* ---- conversions ---- */

/* x (finite) rounded to nearest, halves away from zero, saturated to [lo, hi]. */
static double round_sat(double x, double lo, double hi)
{
    const double r = round(x);
    return r < lo ? lo : r > hi ? hi : r;
}

static int32_t to_i32(double x)
{
    return (int32_t)round_sat(x, (double)INT32_MIN, (double)INT32_MAX);
}

static int16_t to_i16(double x)
{
    return (int16_t)round_sat(x, -32767.0, 32767.0);
}

/* A double into a float field: false when it is not finite or does not fit. */
static bool to_float(double x, float *out)
{
    *out = (float)x;
    return isfinite(*out);
}

static bool finite3(const qs_scalar v[3])
{
    return qs_isfinite(v[0]) && qs_isfinite(v[1]) && qs_isfinite(v[2]);
}

/* lat, lon, alt into their 1e-7 deg and mm fields. */
static qs_err put_position(double lat_deg, double lon_deg, double alt_m, int32_t *lat_e7,
                           int32_t *lon_e7, int32_t *alt_mm)
{
    if (!isfinite(lat_deg) || !isfinite(lon_deg) || !isfinite(alt_m))
        return QS_ERR_NONFINITE;
    if (!(fabs(lat_deg) <= 90.0) || !(fabs(lon_deg) <= 180.0))
        return QS_ERR_RANGE;
    *lat_e7 = to_i32(lat_deg * 1e7);
    *lon_e7 = to_i32(lon_deg * 1e7);
    *alt_mm = to_i32(alt_m * 1e3);
    return QS_OK;
}

/* ISA geopotential altitude of static pressure p_pa > 0: qs_isa_pressure_pa's inverse. */
static double isa_alt_m(double p_pa)
{
    const double n = G0_M_S2 / (ISA_R_J_KG_K * ISA_LAPSE_K_M);
    const double p11 = ISA_P0_PA * qs_exp(n * qs_log(1.0 - ISA_LAPSE_K_M * ISA_H11_M / ISA_T0_K));
    if (p_pa >= p11)
        return ISA_T0_K / ISA_LAPSE_K_M * (1.0 - qs_exp(qs_log(p_pa / ISA_P0_PA) / n));
    return ISA_H11_M + ISA_R_J_KG_K * ISA_T11_K / G0_M_S2 * qs_log(p11 / p_pa);
}

qs_err hal_px4_hil_sensor_from(const qs_sensor_sample *s, double temperature_degc,
                               double diff_pressure_pa, uint64_t time_usec, uint8_t id,
                               hal_px4_hil_sensor *out)
{
    if (s == NULL || out == NULL)
        return QS_ERR_ARG;
    if (!finite3(s->accel_m_s2) || !finite3(s->gyro_rad_s) || !finite3(s->mag_t) ||
        !qs_isfinite(s->baro_pa) || !isfinite(temperature_degc) || !isfinite(diff_pressure_pa))
        return QS_ERR_NONFINITE;
    if (!(s->baro_pa > 0))
        return QS_ERR_RANGE;
    hal_px4_hil_sensor m;
    qs_scalar accel[3], gyro[3], mag[3];
    qs_ned_vec(s->accel_m_s2, accel);
    qs_ned_vec(s->gyro_rad_s, gyro);
    qs_ned_vec(s->mag_t, mag);
    bool ok = true;
    for (int i = 0; i < 3; i++) {
        ok = to_float((double)accel[i], &m.accel_m_s2[i]) && ok;
        ok = to_float((double)gyro[i], &m.gyro_rad_s[i]) && ok;
        ok = to_float((double)mag[i] * GAUSS_PER_TESLA, &m.mag_gauss[i]) && ok;
    }
    ok = to_float((double)s->baro_pa / 100.0, &m.abs_pressure_hpa) && ok;
    ok = to_float(diff_pressure_pa / 100.0, &m.diff_pressure_hpa) && ok;
    ok = to_float(isa_alt_m((double)s->baro_pa), &m.pressure_alt_m) && ok;
    ok = to_float(temperature_degc, &m.temperature_degc) && ok;
    if (!ok)
        return QS_ERR_NONFINITE;
    m.time_usec = time_usec;
    m.fields_updated = HAL_PX4_SENSOR_UPDATED_ALL_BUT_DIFF;
    m.id = id;
    *out = m;
    return QS_OK;
}

qs_err hal_px4_hil_gps_from(const qs_sensor_sample *s, double lat_deg, double lon_deg,
                            double alt_m, uint16_t eph, uint16_t epv, uint8_t satellites,
                            uint64_t time_usec, uint8_t id, hal_px4_hil_gps *out)
{
    if (s == NULL || out == NULL)
        return QS_ERR_ARG;
    if (!finite3(s->gps_vel_m_s))
        return QS_ERR_NONFINITE;
    hal_px4_hil_gps m;
    const qs_err e = put_position(lat_deg, lon_deg, alt_m, &m.lat_e7, &m.lon_e7, &m.alt_mm);
    if (e != QS_OK)
        return e;
    qs_scalar v[3];
    qs_ned_vec(s->gps_vel_m_s, v);
    const double vn = (double)v[0], ve = (double)v[1];
    for (int i = 0; i < 3; i++)
        m.vel_ned_cm_s[i] = to_i16((double)v[i] * 100.0);
    m.vel_cm_s = (uint16_t)round_sat(sqrt(vn * vn + ve * ve) * 100.0, 0.0, 65534.0);
    if (m.vel_cm_s == 0) {
        m.cog_cdeg = UINT16_MAX;
    } else {
        /* atan2 is libm's (its last bits may differ between C libraries; the cdeg hide it). */
        double cog = atan2(ve, vn) * (18000.0 / PI);
        if (cog < 0)
            cog += 36000.0;
        cog = round(cog); /* just west of north rounds up to 36000, which is 0 */
        m.cog_cdeg = (uint16_t)(cog >= 36000.0 ? 0.0 : cog);
    }
    m.time_usec = time_usec;
    m.eph = eph;
    m.epv = epv;
    m.fix_type = 3;
    m.satellites_visible = satellites;
    m.id = id;
    m.yaw_cdeg = 0;
    *out = m;
    return QS_OK;
}

qs_err hal_px4_hil_state_from(const qs_sensor_truth *t, const qs_scalar accel_w_m_s2[3],
                              double airspeed_m_s, double lat_deg, double lon_deg, double alt_m,
                              uint64_t time_usec, hal_px4_hil_state_quaternion *out)
{
    if (t == NULL || accel_w_m_s2 == NULL || out == NULL)
        return QS_ERR_ARG;
    if (!finite3(t->rate_rad_s) || !finite3(t->vel_m_s) || !finite3(accel_w_m_s2) ||
        !finite3(t->quat) || !qs_isfinite(t->quat[3]) || !isfinite(airspeed_m_s))
        return QS_ERR_NONFINITE;
    if (airspeed_m_s < 0)
        return QS_ERR_RANGE;
    hal_px4_hil_state_quaternion m;
    const qs_err e = put_position(lat_deg, lon_deg, alt_m, &m.lat_e7, &m.lon_e7, &m.alt_mm);
    if (e != QS_OK)
        return e;
    qs_scalar q[4], rate[3], vel[3], acc[3];
    qs_ned_quat(t->quat, q);
    qs_ned_vec(t->rate_rad_s, rate);
    qs_ned_vec(t->vel_m_s, vel);
    qs_ned_vec(accel_w_m_s2, acc);
    for (int i = 0; i < 4; i++)
        m.quat[i] = (float)q[i];
    for (int i = 0; i < 3; i++) {
        m.rate_rad_s[i] = (float)rate[i];
        m.vel_ned_cm_s[i] = to_i16((double)vel[i] * 100.0);
        m.accel_mg[i] = to_i16((double)acc[i] * (1000.0 / G0_M_S2));
    }
    if (!all_finite(m.quat, 4) || !all_finite(m.rate_rad_s, 3))
        return QS_ERR_NONFINITE;
    m.true_airspeed_cm_s = (uint16_t)round_sat(airspeed_m_s * 100.0, 0.0, 65535.0);
    m.ind_airspeed_cm_s = m.true_airspeed_cm_s;
    m.time_usec = time_usec;
    *out = m;
    return QS_OK;
}
