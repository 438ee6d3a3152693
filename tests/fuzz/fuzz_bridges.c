/*
 * fuzz_bridges: the three wire codecs a network peer reaches (hal/bridge_px4.h,
 * hal/bridge_ardupilot.h, hal/bridge_betaflight.h) on any bytes.
 *
 * Input:
 *   [0]     the surface: byte % 3 (0 PX4, 1 ArduPilot, 2 Betaflight); the rest is its input;
 *           PX4: bit 0 of byte / 3 rewrites the CRC of every complete MAVLink 2 frame of a
 *           known id in the stream first (so that mutated payloads still parse)
 *   PX4:    [1] the split pattern, bits 0-1: the whole stream in one chunk, one byte at a
 *           time, chunks of (byte >> 2) + 1 bytes, or chunk sizes 1..64 from a generator
 *           seeded by the byte; then the stream (MAVLink bytes) fed to hal_px4_parser_next
 *   ArduPilot: the rest as a servo packet; the rest again as 7-byte records for the
 *           lockstep session (an op byte: bits 0-1 the frame count: raw, the same, the
 *           next, or back/ahead by the next byte; bit 2 a new raw frame rate, else the last
 *           one; then 2 bytes rate, 4 bytes count, each only read when used); the rest
 *           again as a reply's state (a flags byte, then 21 raw doubles, NaN and
 *           infinities too: zeros once the bytes run out)
 *   Betaflight: the rest as each of the four packets
 *
 * Contract held:
 * - PX4: every frame hal_px4_parser_next returns is one of the five messages, its len the
 *   message's full length, wire_len <= len, payload zeros from wire_len on, incompat_flags
 *   0 or signed; the counters never decrease, frames_ok counts exactly the frames returned
 *   (signed_frames the signed ones); a call returning false consumed all of its chunk, the
 *   bytes consumed sum to the stream's length; NULL arguments consume nothing;
 *   exactly the frame's own unpack accepts it (the others return QS_ERR_ARG and write
 *   nothing); pack(unpack(payload)) is the payload byte for byte; encode of the unpacked
 *   message returns 0 exactly when a float field is not finite, else a frame a fresh
 *   parser takes whole in one call, with the same header, payload and (memcmp, field by
 *   field) the same message;
 * - ArduPilot: hal_ap_servo_decode accepts exactly 40 bytes with magic 18458 or 72 with
 *   29569, frame rate > 0 (else QS_ERR_ARG, nothing written), and then encodes back to the
 *   same bytes; hal_ap_session_take classifies as documented (first NEW, same count
 *   REPEAT, lower RESTART, +1 NEW, more GAP), frames == calls, exactly the kind's counter
 *   moves, repeats + gaps + restarts <= frames, frames_missed and rate_changes as
 *   documented; hal_ap_json_encode returns 0 when any value is not finite or cap is below
 *   HAL_AP_JSON_MAX, else a length < HAL_AP_JSON_MAX, one line "\n{...}\n" (strlen equal,
 *   no other newline) with an optional key exactly when its flag is set and the timestamp
 *   reading back to its bits;
 * - Betaflight: each decoder accepts only its exact length (fdm and rc any bits, servo_raw
 *   motorCount <= 16 and finite pulses, servo finite speeds), writes nothing when it
 *   refuses, and re-encodes an accepted packet byte for byte (servo_raw: its 2 pad bytes
 *   come back 0).
 */
#include <math.h>

#include "fuzz_util.h"
#include "hal/bridge_ardupilot.h"
#include "hal/bridge_betaflight.h"
#include "hal/bridge_px4.h"

#define SAME(a, b, field) (memcmp(&(a).field, &(b).field, sizeof(a).field) == 0)

/* The little-endian float at p, whatever the host's byte order. */
static float le_float(const uint8_t *p)
{
    const uint32_t bits = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                          (uint32_t)p[3] << 24;
    float x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static bool finite_floats(const float *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return false;
    return true;
}

/* ---- PX4 ---- */

static bool heartbeat_same(const hal_px4_heartbeat *a, const hal_px4_heartbeat *b)
{
    return SAME(*a, *b, custom_mode) && SAME(*a, *b, type) && SAME(*a, *b, autopilot) &&
           SAME(*a, *b, base_mode) && SAME(*a, *b, system_status) &&
           SAME(*a, *b, mavlink_version);
}

static bool sensor_same(const hal_px4_hil_sensor *a, const hal_px4_hil_sensor *b)
{
    return SAME(*a, *b, time_usec) && SAME(*a, *b, accel_m_s2) && SAME(*a, *b, gyro_rad_s) &&
           SAME(*a, *b, mag_gauss) && SAME(*a, *b, abs_pressure_hpa) &&
           SAME(*a, *b, diff_pressure_hpa) && SAME(*a, *b, pressure_alt_m) &&
           SAME(*a, *b, temperature_degc) && SAME(*a, *b, fields_updated) && SAME(*a, *b, id);
}

static bool gps_same(const hal_px4_hil_gps *a, const hal_px4_hil_gps *b)
{
    return SAME(*a, *b, time_usec) && SAME(*a, *b, lat_e7) && SAME(*a, *b, lon_e7) &&
           SAME(*a, *b, alt_mm) && SAME(*a, *b, eph) && SAME(*a, *b, epv) &&
           SAME(*a, *b, vel_cm_s) && SAME(*a, *b, vel_ned_cm_s) && SAME(*a, *b, cog_cdeg) &&
           SAME(*a, *b, fix_type) && SAME(*a, *b, satellites_visible) && SAME(*a, *b, id) &&
           SAME(*a, *b, yaw_cdeg);
}

static bool state_same(const hal_px4_hil_state_quaternion *a,
                       const hal_px4_hil_state_quaternion *b)
{
    return SAME(*a, *b, time_usec) && SAME(*a, *b, quat) && SAME(*a, *b, rate_rad_s) &&
           SAME(*a, *b, lat_e7) && SAME(*a, *b, lon_e7) && SAME(*a, *b, alt_mm) &&
           SAME(*a, *b, vel_ned_cm_s) && SAME(*a, *b, ind_airspeed_cm_s) &&
           SAME(*a, *b, true_airspeed_cm_s) && SAME(*a, *b, accel_mg);
}

static bool controls_same(const hal_px4_hil_actuator_controls *a,
                          const hal_px4_hil_actuator_controls *b)
{
    return SAME(*a, *b, time_usec) && SAME(*a, *b, flags) && SAME(*a, *b, controls) &&
           SAME(*a, *b, mode);
}

/* Every message of one frame, unpacked (only the frame's own is meaningful). */
typedef struct px4_msgs {
    hal_px4_heartbeat hb;
    hal_px4_hil_sensor sensor;
    hal_px4_hil_gps gps;
    hal_px4_hil_state_quaternion state;
    hal_px4_hil_actuator_controls controls;
} px4_msgs;

/*
 * Unpack f with all five unpacks into m (poisoned first): exactly the frame's own accepts
 * it, the others write nothing. Returns the index of the one that accepted.
 */
static int px4_unpack_all(const hal_px4_frame *f, px4_msgs *m)
{
    memset(m, 0xA5, sizeof *m);
    px4_msgs poison;
    memset(&poison, 0xA5, sizeof poison);
    const qs_err e[5] = {
        hal_px4_heartbeat_unpack(f, &m->hb),
        hal_px4_hil_sensor_unpack(f, &m->sensor),
        hal_px4_hil_gps_unpack(f, &m->gps),
        hal_px4_hil_state_quaternion_unpack(f, &m->state),
        hal_px4_hil_actuator_controls_unpack(f, &m->controls),
    };
    const uint32_t ids[5] = { HAL_PX4_MSG_HEARTBEAT, HAL_PX4_MSG_HIL_SENSOR, HAL_PX4_MSG_HIL_GPS,
                              HAL_PX4_MSG_HIL_STATE_QUATERNION,
                              HAL_PX4_MSG_HIL_ACTUATOR_CONTROLS };
    const void *slot[5] = { &m->hb, &m->sensor, &m->gps, &m->state, &m->controls };
    const void *clean[5] = { &poison.hb, &poison.sensor, &poison.gps, &poison.state,
                             &poison.controls };
    const size_t size[5] = { sizeof m->hb, sizeof m->sensor, sizeof m->gps, sizeof m->state,
                             sizeof m->controls };
    int own = -1;
    for (int i = 0; i < 5; i++) {
        if (ids[i] == f->msgid) {
            FUZZ_CHECK(e[i] == QS_OK, "a frame's own unpack refuses it");
            own = i;
        } else {
            FUZZ_CHECK(e[i] == QS_ERR_ARG, "another message's unpack accepts a frame");
            FUZZ_CHECK(memcmp(slot[i], clean[i], size[i]) == 0,
                       "an unpack that refused a frame wrote its output");
        }
    }
    FUZZ_CHECK(own >= 0, "a frame of none of the five messages");
    return own;
}

/* The message's payload packed again, and the frame encoded from it (0: refused). */
static size_t px4_repack(const hal_px4_frame *f, int own, const px4_msgs *m,
                         uint8_t packed[HAL_PX4_PAYLOAD_MAX], uint8_t frame[HAL_PX4_FRAME_MAX],
                         bool *finite)
{
    size_t n = 0, enc = 0;
    switch (own) {
    case 0:
        n = hal_px4_heartbeat_pack(&m->hb, packed);
        enc = hal_px4_encode_heartbeat(f->seq, f->sysid, f->compid, &m->hb, frame);
        *finite = true;
        break;
    case 1: {
        const hal_px4_hil_sensor *s = &m->sensor;
        n = hal_px4_hil_sensor_pack(s, packed);
        enc = hal_px4_encode_hil_sensor(f->seq, f->sysid, f->compid, s, frame);
        *finite = finite_floats(s->accel_m_s2, 3) && finite_floats(s->gyro_rad_s, 3) &&
                  finite_floats(s->mag_gauss, 3) && isfinite(s->abs_pressure_hpa) &&
                  isfinite(s->diff_pressure_hpa) && isfinite(s->pressure_alt_m) &&
                  isfinite(s->temperature_degc);
        break;
    }
    case 2:
        n = hal_px4_hil_gps_pack(&m->gps, packed);
        enc = hal_px4_encode_hil_gps(f->seq, f->sysid, f->compid, &m->gps, frame);
        *finite = true;
        break;
    case 3:
        n = hal_px4_hil_state_quaternion_pack(&m->state, packed);
        enc = hal_px4_encode_hil_state_quaternion(f->seq, f->sysid, f->compid, &m->state, frame);
        *finite = finite_floats(m->state.quat, 4) && finite_floats(m->state.rate_rad_s, 3);
        break;
    default:
        n = hal_px4_hil_actuator_controls_pack(&m->controls, packed);
        enc = hal_px4_encode_hil_actuator_controls(f->seq, f->sysid, f->compid, &m->controls,
                                                   frame);
        *finite = finite_floats(m->controls.controls, 16);
        break;
    }
    FUZZ_CHECK(n == f->len, "pack does not write the message's full length");
    return enc;
}

static bool px4_msg_same(int own, const px4_msgs *a, const px4_msgs *b)
{
    switch (own) {
    case 0: return heartbeat_same(&a->hb, &b->hb);
    case 1: return sensor_same(&a->sensor, &b->sensor);
    case 2: return gps_same(&a->gps, &b->gps);
    case 3: return state_same(&a->state, &b->state);
    default: return controls_same(&a->controls, &b->controls);
    }
}

static void px4_check_counters(const hal_px4_parser *now, const hal_px4_parser *was)
{
    FUZZ_CHECK(now->frames_ok >= was->frames_ok && now->bad_crc >= was->bad_crc &&
                   now->unknown_id >= was->unknown_id &&
                   now->wrong_length >= was->wrong_length && now->bad_flags >= was->bad_flags &&
                   now->skipped_bytes >= was->skipped_bytes &&
                   now->signed_frames >= was->signed_frames && now->v1_frames >= was->v1_frames,
               "a PX4 parser counter decreased");
    FUZZ_CHECK(now->have <= HAL_PX4_FRAME_MAX, "the PX4 parser holds more than a frame");
}

/* One frame the parser returned: its shape, its unpacks and its round trip. */
static void px4_check_frame(const hal_px4_frame *f)
{
    uint8_t full = 0;
    FUZZ_CHECK(hal_px4_msg_info(f->msgid, &full, NULL), "a frame of an unknown msgid");
    FUZZ_CHECK(f->len == full, "frame.len is not the message's full length");
    FUZZ_CHECK(f->wire_len <= f->len, "a frame longer on the wire than its message");
    FUZZ_CHECK(f->incompat_flags == 0 || f->incompat_flags == HAL_PX4_INCOMPAT_SIGNED,
               "a frame with incompat_flags other than signing");
    for (size_t i = f->wire_len; i < sizeof f->payload; i++)
        FUZZ_CHECK(f->payload[i] == 0, "a payload byte after wire_len is not 0");

    px4_msgs m;
    const int own = px4_unpack_all(f, &m);
    uint8_t packed[HAL_PX4_PAYLOAD_MAX];
    uint8_t frame[HAL_PX4_FRAME_MAX];
    bool finite = false;
    const size_t enc = px4_repack(f, own, &m, packed, frame, &finite);
    FUZZ_CHECK(memcmp(packed, f->payload, f->len) == 0,
               "pack(unpack(payload)) is not the payload");
    if (!finite) {
        FUZZ_CHECK(enc == 0, "encode sent a message with a non-finite float");
        return;
    }
    FUZZ_CHECK(enc >= HAL_PX4_HEADER_BYTES + 1 + HAL_PX4_CRC_BYTES &&
                   enc <= HAL_PX4_HEADER_BYTES + (size_t)f->len + HAL_PX4_CRC_BYTES,
               "encode of a finite message: not a frame's length");

    hal_px4_parser p2;
    hal_px4_parser_init(&p2);
    hal_px4_frame g;
    const uint8_t *d = frame;
    size_t n = enc;
    FUZZ_CHECK(hal_px4_parser_next(&p2, &d, &n, &g), "a re-encoded frame does not parse");
    FUZZ_CHECK(n == 0 && d == frame + enc, "a re-encoded frame parsed short of its end");
    FUZZ_CHECK(p2.frames_ok == 1 && p2.skipped_bytes == 0 && p2.bad_crc == 0 && p2.have == 0,
               "a re-encoded frame: counters");
    FUZZ_CHECK(g.msgid == f->msgid && g.seq == f->seq && g.sysid == f->sysid &&
                   g.compid == f->compid && g.incompat_flags == 0 && g.len == f->len &&
                   g.wire_len + (size_t)HAL_PX4_HEADER_BYTES + HAL_PX4_CRC_BYTES == enc,
               "a re-encoded frame's header");
    FUZZ_CHECK(memcmp(g.payload, f->payload, sizeof g.payload) == 0,
               "a re-encoded frame's payload");
    px4_msgs m2;
    FUZZ_CHECK(px4_unpack_all(&g, &m2) == own, "a re-encoded frame: another message");
    FUZZ_CHECK(px4_msg_same(own, &m, &m2), "a message's round trip changed a field");
}

/*
 * The CRC of every complete MAVLink 2 frame of a known id in s, rewritten in place (walking
 * from frame to frame as a parser in step would): lets the fuzzer reach the messages'
 * payloads, which a CRC hides from mutation otherwise.
 */
static void px4_fix_crcs(uint8_t *s, size_t n)
{
    size_t i = 0;
    while (i + HAL_PX4_HEADER_BYTES <= n) {
        uint8_t extra = 0;
        const uint32_t id = (uint32_t)s[i + 7] | (uint32_t)s[i + 8] << 8 | (uint32_t)s[i + 9] << 16;
        const size_t body = HAL_PX4_HEADER_BYTES + (size_t)s[i + 1];
        if (s[i] != HAL_PX4_STX || !hal_px4_msg_info(id, NULL, &extra) ||
            i + body + HAL_PX4_CRC_BYTES > n) {
            i++;
            continue;
        }
        uint16_t crc = hal_px4_crc_accumulate_buf(hal_px4_crc_init(), &s[i + 1], body - 1);
        crc = hal_px4_crc_accumulate(crc, extra);
        s[i + body] = (uint8_t)crc;
        s[i + body + 1] = (uint8_t)(crc >> 8);
        i += body + HAL_PX4_CRC_BYTES + ((s[i + 2] & HAL_PX4_INCOMPAT_SIGNED) ? HAL_PX4_SIGNATURE_BYTES : 0);
    }
}

static void fuzz_px4(const uint8_t *data, size_t size, bool fix_crcs)
{
    fuzz_in in = { data, size };
    const uint8_t split = fuzz_u8(&in);
    uint8_t *const stream = malloc(in.n + 1);
    FUZZ_CHECK(stream != NULL, "harness: out of memory");
    const size_t total = in.n;
    if (total > 0)
        memcpy(stream, in.p, total);
    if (fix_crcs)
        px4_fix_crcs(stream, total);

    hal_px4_parser p;
    hal_px4_parser_init(&p);
    hal_px4_frame f;

    /* NULL arguments: false, nothing consumed, nothing counted. */
    {
        const uint8_t *d = stream;
        size_t n = total;
        const uint8_t *nul = NULL;
        size_t one = 1;
        FUZZ_CHECK(!hal_px4_parser_next(NULL, &d, &n, &f) && !hal_px4_parser_next(&p, NULL, &n, &f) &&
                       !hal_px4_parser_next(&p, &d, NULL, &f) && !hal_px4_parser_next(&p, &d, &n, NULL) &&
                       !hal_px4_parser_next(&p, &nul, &one, &f),
                   "hal_px4_parser_next takes a NULL");
        FUZZ_CHECK(d == stream && n == total && one == 1 && p.have == 0 && p.frames_ok == 0 &&
                       p.skipped_bytes == 0,
                   "hal_px4_parser_next on a NULL consumed or counted");
    }

    uint32_t gen = 0x9E3779B9u ^ split;
    size_t at = 0, consumed = 0;
    uint64_t returned = 0, signed_returned = 0;
    while (at < total) {
        size_t chunk;
        switch (split & 3u) {
        case 0: chunk = total - at; break;
        case 1: chunk = 1; break;
        case 2: chunk = (size_t)(split >> 2) + 1; break;
        default:
            gen = gen * 1664525u + 1013904223u;
            chunk = (size_t)(gen >> 26) + 1;
            break;
        }
        if (chunk > total - at)
            chunk = total - at;
        const uint8_t *d = stream + at;
        size_t n = chunk;
        for (;;) {
            const hal_px4_parser was = p;
            const size_t before = n;
            const bool got = hal_px4_parser_next(&p, &d, &n, &f);
            FUZZ_CHECK(n <= before, "hal_px4_parser_next grew its input");
            consumed += before - n;
            px4_check_counters(&p, &was);
            FUZZ_CHECK(p.frames_ok - was.frames_ok == (got ? 1u : 0u),
                       "frames_ok is not the number of frames returned");
            if (!got) {
                FUZZ_CHECK(n == 0, "hal_px4_parser_next returned false with input left");
                break;
            }
            returned++;
            signed_returned += (f.incompat_flags & HAL_PX4_INCOMPAT_SIGNED) != 0;
            px4_check_frame(&f);
        }
        FUZZ_CHECK(d == stream + at + chunk, "a chunk's bytes not consumed up to its end");
        at += chunk;
    }
    FUZZ_CHECK(consumed == total, "the bytes consumed do not sum to the input's length");
    FUZZ_CHECK(p.frames_ok == returned, "frames_ok is not the number of frames returned");
    FUZZ_CHECK(p.signed_frames == signed_returned, "signed_frames is not the signed frames returned");
    free(stream);
}

/* ---- ArduPilot ---- */

static void ap_servo(const uint8_t *buf, size_t len)
{
    hal_ap_servo s, poison;
    memset(&s, 0x5A, sizeof s);
    memset(&poison, 0x5A, sizeof poison);
    const qs_err e = hal_ap_servo_decode(buf, len, &s);
    const uint16_t magic = len >= 2 ? (uint16_t)(buf[0] | buf[1] << 8) : 0;
    const uint16_t rate = len >= 4 ? (uint16_t)(buf[2] | buf[3] << 8) : 0;
    const bool want = ((len == HAL_AP_SERVO16_BYTES && magic == HAL_AP_MAGIC_16) ||
                       (len == HAL_AP_SERVO32_BYTES && magic == HAL_AP_MAGIC_32)) &&
                      rate > 0;
    FUZZ_CHECK(e == QS_OK || e == QS_ERR_ARG, "hal_ap_servo_decode returns QS_OK or QS_ERR_ARG");
    FUZZ_CHECK((e == QS_OK) == want, "hal_ap_servo_decode accepts a bad packet or refuses a good one");
    if (e != QS_OK) {
        FUZZ_CHECK(memcmp(&s, &poison, sizeof s) == 0, "hal_ap_servo_decode refused but wrote");
        return;
    }
    FUZZ_CHECK(s.channels == (len == HAL_AP_SERVO16_BYTES ? 16 : 32) && s.frame_rate_hz == rate,
               "a servo packet's channels or frame rate");
    for (int i = s.channels; i < 32; i++)
        FUZZ_CHECK(s.pwm_us[i] == 0, "a servo packet's channel beyond its count is not 0");
    uint8_t out[HAL_AP_SERVO32_BYTES];
    const size_t n = hal_ap_servo_encode(&s, out);
    FUZZ_CHECK(n == len && memcmp(out, buf, len) == 0, "encode(decode(packet)) is not the packet");
}

static void ap_session(fuzz_in in)
{
    hal_ap_session s;
    hal_ap_session_init(&s);
    uint32_t count = 0;
    uint16_t rate = 50;
    uint64_t calls = 0;
    for (int op = 0; op < 1024 && in.n > 0; op++) {
        const uint8_t b = fuzz_u8(&in);
        switch (b & 3u) {
        case 0: count = fuzz_u32(&in); break;
        case 1: break;
        case 2: count++; break;
        default: {
            const uint8_t k = fuzz_u8(&in);
            count = (k & 0x80u) ? count - (k & 0x7Fu) : count + (k & 0x7Fu);
            break;
        }
        }
        if (b & 4u)
            rate = fuzz_u16(&in);
        /* The packet as the peer would send it, through the decoder. */
        hal_ap_servo pkt = { .frame_rate_hz = rate, .frame_count = count,
                             .channels = (b & 8u) ? 32 : 16 };
        for (int i = 0; i < 32; i++)
            pkt.pwm_us[i] = (uint16_t)(1000 + 31 * i + b);
        uint8_t buf[HAL_AP_SERVO32_BYTES];
        const size_t n = hal_ap_servo_encode(&pkt, buf);
        hal_ap_servo got;
        if (hal_ap_servo_decode(buf, n, &got) != QS_OK) {
            FUZZ_CHECK(rate == 0, "a well-formed servo packet refused");
            continue;
        }
        const hal_ap_session was = s;
        bool changed = true;
        const hal_ap_frame_kind k = hal_ap_session_take(&s, &got, &changed);
        calls++;
        hal_ap_frame_kind want = HAL_AP_FRAME_NEW;
        if (was.started) {
            if (count == was.last_count)
                want = HAL_AP_FRAME_REPEAT;
            else if (count < was.last_count)
                want = HAL_AP_FRAME_RESTART;
            else if (count - was.last_count > 1u)
                want = HAL_AP_FRAME_GAP;
        }
        FUZZ_CHECK(k == want, "a frame count classified against its documentation");
        FUZZ_CHECK(s.frames == calls, "frames is not the number of packets taken");
        FUZZ_CHECK(s.repeats == was.repeats + (k == HAL_AP_FRAME_REPEAT) &&
                       s.gaps == was.gaps + (k == HAL_AP_FRAME_GAP) &&
                       s.restarts == was.restarts + (k == HAL_AP_FRAME_RESTART),
                   "a frame kind's counter");
        FUZZ_CHECK(s.repeats + s.gaps + s.restarts <= s.frames,
                   "repeats + gaps + restarts exceed the frames");
        FUZZ_CHECK(s.frames_missed == was.frames_missed +
                                          (k == HAL_AP_FRAME_GAP ? count - was.last_count - 1u : 0u),
                   "frames_missed is not the counts a gap skipped");
        const bool want_changed = was.started && k != HAL_AP_FRAME_RESTART && rate != was.rate_hz;
        FUZZ_CHECK(changed == want_changed, "rate_changed against its documentation");
        FUZZ_CHECK(s.rate_changes == was.rate_changes + changed, "rate_changes");
        FUZZ_CHECK(s.started && s.last_count == count && s.rate_hz == rate,
                   "the session's last frame");
    }
}

static void ap_json(fuzz_in in)
{
    hal_ap_state st;
    memset(&st, 0, sizeof st);
    const uint8_t flags = fuzz_u8(&in);
    st.rangefinder = (flags & 1u) != 0;
    st.airspeed = (flags & 2u) != 0;
    st.battery = (flags & 4u) != 0;
    double *v[21] = { &st.timestamp_s, &st.rng_1_m, &st.airspeed_m_s, &st.voltage_v,
                      &st.current_a };
    for (int i = 0; i < 3; i++) {
        v[5 + i] = &st.gyro_rad_s[i];
        v[8 + i] = &st.accel_m_s2[i];
        v[11 + i] = &st.position_m[i];
        v[14 + i] = &st.velocity_m_s[i];
    }
    for (int i = 0; i < 4; i++)
        v[17 + i] = &st.quat[i];
    bool finite = true;
    for (int i = 0; i < 21; i++) {
        *v[i] = fuzz_bits_double(&in);
        finite = finite && isfinite(*v[i]);
    }

    static char out[HAL_AP_JSON_MAX + 64];
    memset(out, 'x', sizeof out);
    FUZZ_CHECK(hal_ap_json_encode(&st, out, HAL_AP_JSON_MAX - 1) == 0,
               "hal_ap_json_encode into a buffer below HAL_AP_JSON_MAX");
    const size_t cap = HAL_AP_JSON_MAX + (flags >> 3);
    const size_t len = hal_ap_json_encode(&st, out, cap);
    if (!finite) {
        FUZZ_CHECK(len == 0, "hal_ap_json_encode sent a value that is not finite");
        return;
    }
    FUZZ_CHECK(len > 0, "hal_ap_json_encode refused a finite state");
    FUZZ_CHECK(len < HAL_AP_JSON_MAX, "a reply line longer than HAL_AP_JSON_MAX");
    FUZZ_CHECK(strlen(out) == len, "a reply line's length is not its strlen");
    FUZZ_CHECK(out[0] == '\n' && out[1] == '{' && out[len - 2] == '}' && out[len - 1] == '\n',
               "a reply line is not \"\\n{...}\\n\"");
    FUZZ_CHECK(memchr(out + 1, '\n', len - 2) == NULL, "a reply line with a newline inside");
    FUZZ_CHECK((strstr(out, ",\"rng_1\":") != NULL) == st.rangefinder &&
                   (strstr(out, ",\"airspeed\":") != NULL) == st.airspeed &&
                   (strstr(out, ",\"battery\":{") != NULL) == st.battery,
               "an optional key sent against its flag");
    const char *t = strstr(out, "{\"timestamp\":");
    FUZZ_CHECK(t == out + 1, "a reply line does not start with the timestamp");
    const double ts = strtod(t + 13, NULL);
    FUZZ_CHECK(fuzz_double_bits(ts) == fuzz_double_bits(st.timestamp_s),
               "the timestamp does not read back to its bits");
}

static void fuzz_ardupilot(const uint8_t *data, size_t size)
{
    ap_servo(data, size);
    ap_session((fuzz_in){ data, size });
    ap_json((fuzz_in){ data, size });
}

/* ---- Betaflight ---- */

static void fuzz_betaflight(const uint8_t *buf, size_t len)
{
    /* servo_packet_raw */
    {
        uint16_t count = 0x5A5A;
        float pwm[HAL_BF_PWM_CHANNELS], poison[HAL_BF_PWM_CHANNELS];
        memset(pwm, 0x5A, sizeof pwm);
        memset(poison, 0x5A, sizeof poison);
        const qs_err e = hal_bf_servo_raw_decode(buf, len, &count, pwm);
        bool want = len == HAL_BF_SERVO_RAW_BYTES && (buf[0] | buf[1] << 8) <= HAL_BF_PWM_CHANNELS;
        for (int i = 0; want && i < HAL_BF_PWM_CHANNELS; i++)
            want = isfinite(le_float(&buf[4 + 4 * i]));
        FUZZ_CHECK(e == QS_OK || e == QS_ERR_ARG, "hal_bf_servo_raw_decode's return");
        FUZZ_CHECK((e == QS_OK) == want, "hal_bf_servo_raw_decode accepts a bad packet or refuses a good one");
        if (e == QS_OK) {
            uint8_t out[HAL_BF_SERVO_RAW_BYTES];
            FUZZ_CHECK(hal_bf_servo_raw_encode(count, pwm, out) == HAL_BF_SERVO_RAW_BYTES,
                       "hal_bf_servo_raw_encode's length");
            FUZZ_CHECK(memcmp(out, buf, 2) == 0 && out[2] == 0 && out[3] == 0 &&
                           memcmp(out + 4, buf + 4, HAL_BF_SERVO_RAW_BYTES - 4) == 0,
                       "encode(decode(servo_packet_raw)) is not the packet");
        } else {
            FUZZ_CHECK(count == 0x5A5A && memcmp(pwm, poison, sizeof pwm) == 0,
                       "hal_bf_servo_raw_decode refused but wrote");
        }
    }
    /* servo_packet */
    {
        float speed[4], poison[4];
        memset(speed, 0x5A, sizeof speed);
        memset(poison, 0x5A, sizeof poison);
        const qs_err e = hal_bf_servo_decode(buf, len, speed);
        bool want = len == HAL_BF_SERVO_BYTES;
        for (int i = 0; want && i < 4; i++)
            want = isfinite(le_float(&buf[4 * i]));
        FUZZ_CHECK(e == QS_OK || e == QS_ERR_ARG, "hal_bf_servo_decode's return");
        FUZZ_CHECK((e == QS_OK) == want, "hal_bf_servo_decode accepts a bad packet or refuses a good one");
        if (e == QS_OK) {
            uint8_t out[HAL_BF_SERVO_BYTES];
            FUZZ_CHECK(hal_bf_servo_encode(speed, out) == HAL_BF_SERVO_BYTES &&
                           memcmp(out, buf, HAL_BF_SERVO_BYTES) == 0,
                       "encode(decode(servo_packet)) is not the packet");
        } else {
            FUZZ_CHECK(memcmp(speed, poison, sizeof speed) == 0, "hal_bf_servo_decode refused but wrote");
        }
    }
    /* fdm_packet: any bits */
    {
        hal_bf_fdm f, poison;
        memset(&f, 0x5A, sizeof f);
        memset(&poison, 0x5A, sizeof poison);
        const qs_err e = hal_bf_fdm_decode(buf, len, &f);
        FUZZ_CHECK((e == QS_OK) == (len == HAL_BF_FDM_BYTES) && (e == QS_OK || e == QS_ERR_ARG),
                   "hal_bf_fdm_decode: accepted other than exactly its length");
        if (e == QS_OK) {
            uint8_t out[HAL_BF_FDM_BYTES];
            FUZZ_CHECK(hal_bf_fdm_encode(&f, out) == HAL_BF_FDM_BYTES &&
                           memcmp(out, buf, HAL_BF_FDM_BYTES) == 0,
                       "encode(decode(fdm_packet)) is not the packet");
        } else {
            FUZZ_CHECK(memcmp(&f, &poison, sizeof f) == 0, "hal_bf_fdm_decode refused but wrote");
        }
    }
    /* rc_packet: any bits */
    {
        double ts = 0, ts0 = 0;
        uint16_t ch[HAL_BF_RC_CHANNELS], poison[HAL_BF_RC_CHANNELS];
        memset(&ts, 0x5A, sizeof ts);
        memset(&ts0, 0x5A, sizeof ts0);
        memset(ch, 0x5A, sizeof ch);
        memset(poison, 0x5A, sizeof poison);
        const qs_err e = hal_bf_rc_decode(buf, len, &ts, ch);
        FUZZ_CHECK((e == QS_OK) == (len == HAL_BF_RC_BYTES) && (e == QS_OK || e == QS_ERR_ARG),
                   "hal_bf_rc_decode: accepted other than exactly its length");
        if (e == QS_OK) {
            uint8_t out[HAL_BF_RC_BYTES];
            FUZZ_CHECK(hal_bf_rc_encode(ts, ch, out) == HAL_BF_RC_BYTES &&
                           memcmp(out, buf, HAL_BF_RC_BYTES) == 0,
                       "encode(decode(rc_packet)) is not the packet");
        } else {
            FUZZ_CHECK(memcmp(&ts, &ts0, sizeof ts) == 0 && memcmp(ch, poison, sizeof ch) == 0,
                       "hal_bf_rc_decode refused but wrote");
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    const uint8_t *rest = data + 1;
    const size_t n = size - 1;
    switch (data[0] % 3u) {
    case 0: fuzz_px4(rest, n, (data[0] / 3u) & 1u); break;
    case 1: fuzz_ardupilot(rest, n); break;
    default: fuzz_betaflight(rest, n); break;
    }
    return 0;
}
