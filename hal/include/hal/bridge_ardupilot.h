/*
 * ArduPilot's JSON SITL backend as a pure codec: the servo packet it sends and the JSON line
 * it reads back, with the frame conversions; no sockets, no clock, no allocation. Facts from
 * ArduPilot's libraries/SITL/SIM_JSON.h and SIM_JSON.cpp (read at the mirror
 * skybrush-io/ardupilot, master 6a8c9b91f2) and ../shared/design/hil-protocols.md (measured
 * against ArduCopter SITL of that commit).
 *
 *   servo packet (UDP 9002, ArduPilot -> simulator), little-endian, no padding:
 *     uint16 magic 18458, uint16 frame_rate (Hz), uint32 frame_count, uint16 pwm[16]  = 40 B
 *     uint16 magic 29569, ...                                         uint16 pwm[32]  = 72 B
 *   reply: one line of JSON, "\n{...}\n", compact separators (ArduPilot's parser is a text
 *   search: a key directly followed by `":`, a vector's `[` directly after the colon; keys
 *   match by first occurrence, so `velocity` comes before any `velocity_*` key):
 *     {"timestamp":T,"imu":{"gyro":[..],"accel_body":[..]},"position":[..],
 *      "velocity":[..],"quaternion":[w,x,y,z],"rng_1":D,"airspeed":S,
 *      "battery":{"voltage":V,"current":A}}
 *   (rng_1, airspeed and battery optional: ArduPilot keeps its own model of what is absent)
 *
 * Frames, in this project's terms (world z up with x = north, y = west; body FLU), as they
 * flew closed loop (hil-protocols.md): body FRD, world NED from home,
 *   gyro = (p, -q, -r), accel_body = (fx, -fy, -fz) (specific force: at rest (0, 0, -9.80665)),
 *   position = (x, -y, -z), velocity = (vx, -vy, -vz), quaternion = (qw, qx, -qy, -qz)
 *   (body FRD -> NED).
 * The gyro and accelerometer are the model's sensor readings (with their realism);
 * position, velocity and attitude are the truth (ArduPilot models its GPS and compass from
 * them itself).
 */
#ifndef HAL_BRIDGE_ARDUPILOT_H
#define HAL_BRIDGE_ARDUPILOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/sensors.h"

#define HAL_AP_PORT_SERVO 9002
#define HAL_AP_MAGIC_16 18458
#define HAL_AP_MAGIC_32 29569
#define HAL_AP_SERVO16_BYTES 40
#define HAL_AP_SERVO32_BYTES 72
#define HAL_AP_JSON_MAX 768 /* a reply line's size, with its two newlines and the NUL */

typedef struct hal_ap_servo {
    uint16_t frame_rate_hz;
    uint32_t frame_count;
    uint8_t channels;   /* 16 or 32 */
    uint16_t pwm_us[32];
} hal_ap_servo;

/*
 * A servo packet: magic 18458 and exactly 40 bytes, or magic 29569 and exactly 72 bytes,
 * with a frame rate above 0 Hz; anything else QS_ERR_ARG (the caller counts it as
 * malformed) and nothing written.
 */
qs_err hal_ap_servo_decode(const uint8_t *buf, size_t len, hal_ap_servo *out);

/* The inverse, for tests and fake peers: 40 or 72 bytes written (channels 16 or 32). */
size_t hal_ap_servo_encode(const hal_ap_servo *s, uint8_t out[HAL_AP_SERVO32_BYTES]);

/*
 * The lockstep session: what each packet's frame_count means. ArduPilot counts its frames
 * from 0, one per physics step; when it hears no reply for about 1.1 s it sends the same
 * frame again; a count that goes back means it restarted (SIM_JSON.cpp).
 */
typedef enum hal_ap_frame_kind {
    HAL_AP_FRAME_NEW = 0, /* the first frame, or the next one: step once */
    HAL_AP_FRAME_GAP,     /* ahead by more than one (frames lost): step once, counted */
    HAL_AP_FRAME_REPEAT,  /* the same count again: answer with the unchanged state */
    HAL_AP_FRAME_RESTART  /* the count went back: start the vehicle afresh, then step once */
} hal_ap_frame_kind;

typedef struct hal_ap_session {
    bool started;
    uint32_t last_count;
    uint16_t rate_hz;         /* the last frame rate seen */
    uint64_t frames;          /* packets classified */
    uint64_t repeats, gaps, restarts, rate_changes;
    uint64_t frames_missed;   /* frame counts skipped over by the gaps */
} hal_ap_session;

/* A session that has seen nothing. */
void hal_ap_session_init(hal_ap_session *s);

/*
 * Classify a decoded packet and count it. *rate_changed is set when its frame rate differs
 * from the previous packet's (the caller re-steps: one step is 1 / frame_rate s); a restart
 * takes the new rate without counting a change.
 */
hal_ap_frame_kind hal_ap_session_take(hal_ap_session *s, const hal_ap_servo *pkt,
                                      bool *rate_changed);

/* What one reply carries, in ArduPilot's frames. */
typedef struct hal_ap_state {
    double timestamp_s;
    double gyro_rad_s[3];   /* body FRD */
    double accel_m_s2[3];   /* body FRD, specific force */
    double position_m[3];   /* NED from home */
    double velocity_m_s[3]; /* NED */
    double quat[4];         /* body FRD -> NED, w x y z */
    bool rangefinder;       /* send rng_1: distance along body down to the ground, m */
    double rng_1_m;
    bool airspeed;          /* send airspeed: true airspeed, m/s */
    double airspeed_m_s;
    bool battery;           /* send battery{voltage,current} */
    double voltage_v, current_a;
} hal_ap_state;

/*
 * From the sensors' readings s (gyro, accelerometer), the true state (pos_w, vel_w world,
 * quat_b2w body FLU -> world z up) and the physics time timestamp_s; no optional field.
 */
void hal_ap_state_from(const qs_sensor_sample *s, const qs_scalar pos_w_m[3],
                       const qs_scalar vel_w_m_s[3], const qs_scalar quat_b2w[4],
                       double timestamp_s, hal_ap_state *out);

/*
 * The reply line "\n{...}\n" into out (cap >= HAL_AP_JSON_MAX), NUL-terminated; returns its
 * length without the NUL, or 0 when cap is too small or a value is not finite (nothing that
 * ArduPilot would misread is sent).
 */
size_t hal_ap_json_encode(const hal_ap_state *st, char *out, size_t cap);

#endif /* HAL_BRIDGE_ARDUPILOT_H */
