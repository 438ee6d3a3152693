/*
 * PX4's simulator interface (MAVLink 2 over TCP 4560, PX4 connects) as a pure codec: the
 * framing, the CRC, a streaming parser and the five messages a HIL simulator exchanges,
 * with the frame conversions; no sockets, no clock, no allocation, no state outside the
 * caller's structs (a Cortex-M image could link it too). Facts from MAVLink's own message
 * definitions, message_definitions/v1.0/common.xml and minimal.xml of mavlink/mavlink at
 * de1e078a3a7c53c9262a95b7417959a0f8bf4150 (2026-07-22), cross-checked with PX4's
 * src/modules/simulation/simulator_mavlink/SimulatorMavlink.cpp (02e73e3b6f48) and
 * ../shared/design/hil-protocols.md (measured against that PX4 build).
 *
 * Frame (MAVLink 2, little-endian):
 *   0xFD, len, incompat_flags, compat_flags, seq, sysid, compid, msgid (3 bytes),
 *   payload (len bytes: the message's trailing zero bytes trimmed, at least 1 kept),
 *   crc (2 bytes), [signature, 13 bytes, when incompat_flags & 0x01]
 * crc: CRC-16/MCRF4XX (X.25: init 0xFFFF, reflected poly 0x8408, no final xor) over
 * bytes 1 .. end of payload, then the message's CRC_EXTRA byte. CRC_EXTRA is the
 * low byte xor the high byte of the same CRC over "NAME " and each base (non-extension)
 * field's "type name " in wire order (plus the length byte of an array).
 *
 * Payload layout: the base fields sorted by element size, largest first (stable), then the
 * extension fields in declaration order. Offsets (bytes):
 *   HEARTBEAT 0, 9 B, CRC_EXTRA 50: custom_mode u32 0; type 4; autopilot 5; base_mode 6;
 *     system_status 7; mavlink_version 8 (all u8)
 *   HIL_ACTUATOR_CONTROLS 93, 81 B, CRC_EXTRA 47: time_usec u64 0; flags u64 8;
 *     controls float[16] 16; mode u8 80
 *   HIL_SENSOR 107, 64 B + ext 1 = 65 B, CRC_EXTRA 108: time_usec u64 0; xacc yacc zacc
 *     8 12 16; xgyro ygyro zgyro 20 24 28; xmag ymag zmag 32 36 40; abs_pressure 44;
 *     diff_pressure 48; pressure_alt 52; temperature 56 (floats); fields_updated u32 60;
 *     ext id u8 64
 *   HIL_GPS 113, 36 B + ext 3 = 39 B, CRC_EXTRA 124: time_usec u64 0; lat lon alt i32
 *     8 12 16; eph epv vel u16 20 22 24; vn ve vd i16 26 28 30; cog u16 32; fix_type u8 34;
 *     satellites_visible u8 35; ext id u8 36; ext yaw u16 37
 *   HIL_STATE_QUATERNION 115, 64 B, CRC_EXTRA 4: time_usec u64 0; attitude_quaternion
 *     float[4] 8; rollspeed pitchspeed yawspeed 24 28 32 (floats); lat lon alt i32 36 40 44;
 *     vx vy vz i16 48 50 52; ind_airspeed true_airspeed u16 54 56; xacc yacc zacc i16
 *     58 60 62
 *
 * Frames, in this project's terms (world x north, y west, z up; body FLU), as they flew
 * closed loop (hil-protocols.md, qs/ned.h): PX4's body FRD, world NED,
 *   accel = (fx, -fy, -fz) (specific force: at rest level (0, 0, -9.80665)),
 *   gyro = (p, -q, -r), magnetometer = (mx, -my, -mz) in gauss (1 G = 1e-4 T),
 *   velocity NED = (vx, -vy, -vz), quaternion = (qw, qx, -qy, -qz) (body FRD -> NED).
 *
 * Non-finite values: the *_from conversions refuse them (QS_ERR_NONFINITE, also for a
 * finite double too large for the float field), and every encoder refuses a frame with a
 * non-finite float field (returns 0): no NaN or infinity is ever sent.
 */
#ifndef HAL_BRIDGE_PX4_H
#define HAL_BRIDGE_PX4_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/scalar.h"
#include "qs/sensors.h"

#define HAL_PX4_PORT_TCP 4560 /* the simulator listens, PX4 connects */

#define HAL_PX4_STX 0xFD    /* MAVLink 2 start byte */
#define HAL_PX4_STX_V1 0xFE /* MAVLink 1 start byte (counted and skipped) */
#define HAL_PX4_HEADER_BYTES 10
#define HAL_PX4_CRC_BYTES 2
#define HAL_PX4_SIGNATURE_BYTES 13
#define HAL_PX4_INCOMPAT_SIGNED 0x01
#define HAL_PX4_PAYLOAD_MAX 255
#define HAL_PX4_FRAME_MAX 280 /* 10 + 255 + 2 + 13 */
#define HAL_PX4_MAVLINK_VERSION 3 /* HEARTBEAT.mavlink_version of MAVLink 2 */

#define HAL_PX4_MSG_HEARTBEAT 0u
#define HAL_PX4_MSG_HIL_ACTUATOR_CONTROLS 93u
#define HAL_PX4_MSG_HIL_SENSOR 107u
#define HAL_PX4_MSG_HIL_GPS 113u
#define HAL_PX4_MSG_HIL_STATE_QUATERNION 115u

/* Full payload lengths, extensions included. */
#define HAL_PX4_LEN_HEARTBEAT 9
#define HAL_PX4_LEN_HIL_ACTUATOR_CONTROLS 81
#define HAL_PX4_LEN_HIL_SENSOR 65
#define HAL_PX4_LEN_HIL_GPS 39
#define HAL_PX4_LEN_HIL_STATE_QUATERNION 64

#define HAL_PX4_CRC_EXTRA_HEARTBEAT 50
#define HAL_PX4_CRC_EXTRA_HIL_ACTUATOR_CONTROLS 47
#define HAL_PX4_CRC_EXTRA_HIL_SENSOR 108
#define HAL_PX4_CRC_EXTRA_HIL_GPS 124
#define HAL_PX4_CRC_EXTRA_HIL_STATE_QUATERNION 4

/*
 * HIL_SENSOR.fields_updated (common.xml HIL_SENSOR_UPDATED_FLAGS): bits 0-2 xacc yacc zacc,
 * 3-5 xgyro ygyro zgyro, 6-8 xmag ymag zmag, 9 abs_pressure, 10 diff_pressure,
 * 11 pressure_alt, 12 temperature, 31 reset. 0x1BFF = all but diff_pressure: PX4 takes an
 * accelerometer, gyro and magnetometer reading each on bits 0-2, 3-5, 6-8 all set, a
 * barometer on 9, 11 and 12 all set, and an airspeed (none on a quadrotor) on bit 10.
 */
#define HAL_PX4_SENSOR_UPDATED_ALL_BUT_DIFF 0x1BFFu

#define HAL_PX4_MODE_FLAG_ARMED 0x80u  /* MAV_MODE_FLAG_SAFETY_ARMED */
#define HAL_PX4_MODE_FLAG_CUSTOM 0x01u /* MAV_MODE_FLAG_CUSTOM_MODE_ENABLED */
#define HAL_PX4_CONTROLS_FLAG_LOCKSTEP 0x01u /* HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP */

/* CRC-16/MCRF4XX: the initial value, one byte in, a buffer in. */
uint16_t hal_px4_crc_init(void);
uint16_t hal_px4_crc_accumulate(uint16_t crc, uint8_t byte);
uint16_t hal_px4_crc_accumulate_buf(uint16_t crc, const uint8_t *buf, size_t len);

/*
 * The message msgid's full payload length and CRC_EXTRA, for the five messages above: true
 * and both written (either may be NULL); false for any other id (nothing written).
 */
bool hal_px4_msg_info(uint32_t msgid, uint8_t *full_len, uint8_t *crc_extra);

/*
 * A MAVLink 2 frame of message msgid (one of the five) from its payload (len bytes, at most
 * its full length; fewer are the same as zeros after them): trailing zeros trimmed (at
 * least 1 byte kept), incompat_flags and compat_flags 0, unsigned, into out. Returns the
 * frame's length (12 + the trimmed length), or 0 for an unknown msgid, a len above the full
 * length or a NULL pointer (payload may be NULL when len is 0).
 */
size_t hal_px4_frame_encode(uint8_t seq, uint8_t sysid, uint8_t compid, uint32_t msgid,
                            const uint8_t *payload, size_t len, uint8_t out[HAL_PX4_FRAME_MAX]);

/* A frame the parser accepted. */
typedef struct hal_px4_frame {
    uint32_t msgid;         /* one of the five */
    uint8_t seq, sysid, compid;
    uint8_t incompat_flags; /* 0, or HAL_PX4_INCOMPAT_SIGNED (signature not checked) */
    uint8_t wire_len;       /* payload bytes as sent (trimmed) */
    uint8_t len;            /* the message's full length: payload[0 .. len) is the message */
    uint8_t payload[HAL_PX4_PAYLOAD_MAX]; /* zero-extended: zeros from wire_len on */
} hal_px4_frame;

/*
 * The streaming parser: bytes in as they arrive (any split), frames out one at a time.
 * Counters (never reset but by hal_px4_parser_init):
 *   frames_ok      frames returned (signed ones included);
 *   bad_crc        MAVLink 2 frames of a known id whose CRC failed: hunting for the next
 *                  0xFD / 0xFE resumes at the byte after the failed frame's 0xFD;
 *   unknown_id     MAVLink 2 frames of another id: no CRC_EXTRA to check them with, so
 *                  skipped whole by their len (and signature);
 *   wrong_length   frames of a known id, CRC good, len above the message's full length
 *                  (extensions included): skipped whole;
 *   bad_flags      incompat_flags with a bit other than signing (which the spec says a
 *                  receiver must not handle): hunting resumes at the byte after its 0xFD;
 *   skipped_bytes  bytes dropped while hunting for a start byte (garbage, the rest of a
 *                  frame that failed its CRC);
 *   signed_frames  accepted frames with the signature flag (its 13 bytes skipped; the
 *                  signature is not checked: there is no key here), also in frames_ok;
 *   v1_frames      MAVLink 1 frames (0xFE, len, seq, sysid, compid, msgid, payload, crc):
 *                  skipped whole by their len, unchecked.
 * A frame cut off at the end of the input stays buffered until the rest arrives.
 * The one trust it extends: a MAVLink 1 or unknown-id header's len, which nothing can
 * check. A false start byte in garbage can therefore hide up to 280 bytes behind it (a
 * stream from PX4 over TCP has no garbage; the noise tests show the effect).
 */
typedef struct hal_px4_parser {
    uint64_t frames_ok, bad_crc, unknown_id, wrong_length, bad_flags, skipped_bytes;
    uint64_t signed_frames, v1_frames;
    uint16_t have;                  /* bytes held in buf: a candidate frame's beginning */
    uint8_t buf[HAL_PX4_FRAME_MAX];
} hal_px4_parser;

/* Empty, counters 0. */
void hal_px4_parser_init(hal_px4_parser *p);

/*
 * Consume bytes from *data (*len of them) up to the end of the next complete frame:
 * true with the frame in out and *data, *len advanced past what was consumed; false when
 * all of the input was consumed without completing a frame (*len is then 0). Call until
 * false for each chunk received:
 *   while (hal_px4_parser_next(&p, &data, &len, &f))
 *       handle(&f);
 * Any input is safe (every length is bounded by the buffer); NULL p, data, *data with
 * *len > 0, len or out: false, nothing consumed.
 */
bool hal_px4_parser_next(hal_px4_parser *p, const uint8_t **data, size_t *len,
                         hal_px4_frame *out);

/*
 * The messages, field by field (MAVLink's names in the comments where they differ). pack
 * writes the full, untrimmed payload (the message's HAL_PX4_LEN_*) and returns that length;
 * unpack reads a frame's zero-extended payload, QS_ERR_ARG when f is not that message
 * (nothing written), floats as they are (NaN included: the caller checks what it uses).
 * encode packs into a complete frame in out and returns its length, 0 when a float field
 * is not finite (nothing sent).
 */
typedef struct hal_px4_heartbeat {
    uint32_t custom_mode;
    uint8_t type;            /* MAV_TYPE: 2 quadrotor */
    uint8_t autopilot;       /* MAV_AUTOPILOT: 12 PX4, 8 invalid (not a flight controller) */
    uint8_t base_mode;       /* MAV_MODE_FLAG bits */
    uint8_t system_status;   /* MAV_STATE */
    uint8_t mavlink_version; /* HAL_PX4_MAVLINK_VERSION when sending */
} hal_px4_heartbeat;

typedef struct hal_px4_hil_sensor {
    uint64_t time_usec;
    float accel_m_s2[3];     /* xacc yacc zacc: specific force, body FRD */
    float gyro_rad_s[3];     /* xgyro ygyro zgyro: body FRD */
    float mag_gauss[3];      /* xmag ymag zmag: body FRD */
    float abs_pressure_hpa;
    float diff_pressure_hpa;
    float pressure_alt_m;    /* pressure_alt (PX4 ignores it) */
    float temperature_degc;
    uint32_t fields_updated; /* HIL_SENSOR_UPDATED_FLAGS */
    uint8_t id;              /* extension: sensor id (the first HIL_SENSOR of id 0 sets PX4's
                                clock) */
} hal_px4_hil_sensor;

typedef struct hal_px4_hil_gps {
    uint64_t time_usec;      /* also PX4's GPS UTC time */
    int32_t lat_e7, lon_e7;  /* lat, lon: WGS84, 1e-7 deg */
    int32_t alt_mm;          /* alt: MSL, up */
    uint16_t eph, epv;       /* HDOP, VDOP x 100 (PX4 reads them as metres x 100); UINT16_MAX
                                unknown */
    uint16_t vel_cm_s;       /* vel: ground speed; UINT16_MAX unknown */
    int16_t vel_ned_cm_s[3]; /* vn ve vd */
    uint16_t cog_cdeg;       /* cog: course over ground 0..35999; UINT16_MAX unknown */
    uint8_t fix_type;        /* 0-1 none, 2 2D, 3 3D */
    uint8_t satellites_visible; /* UINT8_MAX unknown */
    uint8_t id;              /* extension: GPS id */
    uint16_t yaw_cdeg;       /* extension: yaw from north, 0 not available, 36000 north */
} hal_px4_hil_gps;

typedef struct hal_px4_hil_state_quaternion {
    uint64_t time_usec;
    float quat[4];           /* attitude_quaternion: body FRD -> NED, w x y z */
    float rate_rad_s[3];     /* rollspeed pitchspeed yawspeed: body FRD */
    int32_t lat_e7, lon_e7;  /* lat, lon: 1e-7 deg */
    int32_t alt_mm;          /* alt */
    int16_t vel_ned_cm_s[3]; /* vx vy vz: north, east, down */
    uint16_t ind_airspeed_cm_s, true_airspeed_cm_s;
    int16_t accel_mg[3];     /* xacc yacc zacc: milli-g (1 g = 9.80665 m/s^2) */
} hal_px4_hil_state_quaternion;

typedef struct hal_px4_hil_actuator_controls {
    uint64_t time_usec;
    uint64_t flags;          /* HIL_ACTUATOR_CONTROLS_FLAGS: bit 0 lockstep */
    float controls[16];      /* PX4: [0..3] motors 0..1 in quad_x order, 0 while disarmed */
    uint8_t mode;            /* MAV_MODE_FLAG: 0x01 custom, | 0x80 when armed */
} hal_px4_hil_actuator_controls;

size_t hal_px4_heartbeat_pack(const hal_px4_heartbeat *m, uint8_t out[HAL_PX4_LEN_HEARTBEAT]);
qs_err hal_px4_heartbeat_unpack(const hal_px4_frame *f, hal_px4_heartbeat *out);
size_t hal_px4_encode_heartbeat(uint8_t seq, uint8_t sysid, uint8_t compid,
                                const hal_px4_heartbeat *m, uint8_t out[HAL_PX4_FRAME_MAX]);

size_t hal_px4_hil_sensor_pack(const hal_px4_hil_sensor *m, uint8_t out[HAL_PX4_LEN_HIL_SENSOR]);
qs_err hal_px4_hil_sensor_unpack(const hal_px4_frame *f, hal_px4_hil_sensor *out);
size_t hal_px4_encode_hil_sensor(uint8_t seq, uint8_t sysid, uint8_t compid,
                                 const hal_px4_hil_sensor *m, uint8_t out[HAL_PX4_FRAME_MAX]);

size_t hal_px4_hil_gps_pack(const hal_px4_hil_gps *m, uint8_t out[HAL_PX4_LEN_HIL_GPS]);
qs_err hal_px4_hil_gps_unpack(const hal_px4_frame *f, hal_px4_hil_gps *out);
size_t hal_px4_encode_hil_gps(uint8_t seq, uint8_t sysid, uint8_t compid,
                              const hal_px4_hil_gps *m, uint8_t out[HAL_PX4_FRAME_MAX]);

size_t hal_px4_hil_state_quaternion_pack(const hal_px4_hil_state_quaternion *m,
                                         uint8_t out[HAL_PX4_LEN_HIL_STATE_QUATERNION]);
qs_err hal_px4_hil_state_quaternion_unpack(const hal_px4_frame *f,
                                           hal_px4_hil_state_quaternion *out);
size_t hal_px4_encode_hil_state_quaternion(uint8_t seq, uint8_t sysid, uint8_t compid,
                                           const hal_px4_hil_state_quaternion *m,
                                           uint8_t out[HAL_PX4_FRAME_MAX]);

size_t hal_px4_hil_actuator_controls_pack(const hal_px4_hil_actuator_controls *m,
                                          uint8_t out[HAL_PX4_LEN_HIL_ACTUATOR_CONTROLS]);
qs_err hal_px4_hil_actuator_controls_unpack(const hal_px4_frame *f,
                                            hal_px4_hil_actuator_controls *out);
size_t hal_px4_encode_hil_actuator_controls(uint8_t seq, uint8_t sysid, uint8_t compid,
                                            const hal_px4_hil_actuator_controls *m,
                                            uint8_t out[HAL_PX4_FRAME_MAX]);

/*
 * HIL_SENSOR from the sensors' readings s (gyro, accelerometer, magnetometer body FLU in
 * tesla, barometer in Pa), the temperature (deg C) and the differential pressure (Pa):
 * accel (fx, -fy, -fz), gyro (p, -q, -r), mag 1e4 (mx, -my, -mz) gauss, abs_pressure and
 * diff_pressure in hPa (Pa / 100), pressure_alt the ISA altitude of the barometer's reading
 * (qs_isa_pressure_pa's inverse, both layers), fields_updated
 * HAL_PX4_SENSOR_UPDATED_ALL_BUT_DIFF, and the sensor id. QS_ERR_NONFINITE when a value is
 * not finite (or does not fit a float), QS_ERR_RANGE when the pressure is not > 0, QS_ERR_ARG
 * for a NULL; out is written only on QS_OK.
 */
qs_err hal_px4_hil_sensor_from(const qs_sensor_sample *s, double temperature_degc,
                               double diff_pressure_pa, uint64_t time_usec, uint8_t id,
                               hal_px4_hil_sensor *out);

/*
 * HIL_GPS from the GPS reading's velocity (s->gps_vel_m_s, world) and the position the
 * caller computed from s->gps_pos_m (lat_deg, lon_deg WGS84 degrees, alt_m MSL): fix_type 3,
 * lat/lon rounded to 1e-7 deg, alt to mm (saturated to int32); vn ve vd = 100 (vx, -vy, -vz)
 * rounded, saturated to +-32767 cm/s; vel = the horizontal ground speed rounded, saturated
 * to 65534 cm/s; cog = atan2(ve, vn) in cdeg, rounded, 0..35999, UINT16_MAX (unknown) when
 * vel rounds to 0 (no direction of movement); eph, epv, satellites as given; id; yaw 0 (not
 * available). Rounding is to nearest, halves away from zero. QS_ERR_NONFINITE for a
 * non-finite value, QS_ERR_RANGE for |lat| > 90 or |lon| > 180, QS_ERR_ARG for a NULL; out
 * is written only on QS_OK.
 */
qs_err hal_px4_hil_gps_from(const qs_sensor_sample *s, double lat_deg, double lon_deg,
                            double alt_m, uint16_t eph, uint16_t epv, uint8_t satellites,
                            uint64_t time_usec, uint8_t id, hal_px4_hil_gps *out);

/*
 * HIL_STATE_QUATERNION (ground truth) from the true state t (quat body FLU -> world z up,
 * body rate, world velocity), the world acceleration accel_w_m_s2 (kinematic, world z up),
 * the true airspeed (m/s, also sent as the indicated one) and the position the caller
 * computed (degrees, m MSL): quat (qw, qx, -qy, -qz), rates (p, -q, -r), velocity NED
 * (vx, -vy, -vz) in cm/s, acceleration NED in milli-g, airspeed in cm/s, each rounded and
 * saturated to its integer field as in hal_px4_hil_gps_from. Errors as hal_px4_hil_gps_from
 * (and QS_ERR_RANGE for a negative airspeed). The acceleration follows common.xml (mG);
 * PX4's SimulatorMavlink.cpp divides it by 1000 into its ground-truth local position's
 * (NED) acceleration, as if it were mm/s^2: ground truth only, nothing flies on it.
 */
qs_err hal_px4_hil_state_from(const qs_sensor_truth *t, const qs_scalar accel_w_m_s2[3],
                              double airspeed_m_s, double lat_deg, double lon_deg, double alt_m,
                              uint64_t time_usec, hal_px4_hil_state_quaternion *out);

#endif /* HAL_BRIDGE_PX4_H */
