/*
 * The Betaflight SITL bridge's network side (the codec is hal/bridge_betaflight.h): its
 * four UDP ports on one address (127.0.0.1 by default), never blocking.
 *
 *   base + 0 (9001): servo_packet_raw in, pulse widths in us    (bound here)
 *   base + 1 (9002): servo_packet in, motor speeds 0..1          (bound here) taken as the
 *                    pulse 1000 + 1000 speed us, until the first servo_packet_raw (Betaflight
 *                    sends both every loop; the pulse widths are then used, the speeds
 *                    counted as ignored)
 *   base + 2 (9003): fdm_packet out, to Betaflight
 *   base + 3 (9004): rc_packet out, to Betaflight
 *
 * Each motor's latest pulse is kept; a packet that arrives while an earlier one is still
 * unused supersedes it (counted as late). Every datagram of the wrong length or with a
 * value that is not finite, or a motor count over 16, is ignored and counted as malformed.
 */
#ifndef POSIX_HIL_BETAFLIGHT_H
#define POSIX_HIL_BETAFLIGHT_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/bridge_betaflight.h"
#include "hal/platform.h"
#include "posix/udp.h"

typedef struct posix_bf_counters {
    uint64_t in;        /* servo packets taken */
    uint64_t late;      /* of those, superseded before a step used them */
    uint64_t malformed; /* ignored: wrong length, a value not finite, > 16 motors */
    uint64_t out;       /* fdm and rc packets sent */
    uint64_t dropped;   /* sends that failed */
    uint64_t speeds_ignored; /* servo_packets once servo_packet_raw arrives (Betaflight sends
                                both every loop; the pulse widths are used) */
} posix_bf_counters;

typedef struct posix_bf {
    posix_udp raw, servo, tx;
    char peer[64];             /* Betaflight's address (the bind address) */
    uint16_t base;             /* the first port */
    float pulse_us[4];         /* each motor's latest pulse */
    bool fresh[4];             /* a pulse arrived since the last step read it */
    bool unused;               /* a packet arrived since the last step */
    bool raw_seen;             /* a servo_packet_raw has arrived: servo_packets are ignored */
    posix_bf_counters count;
} posix_bf;

/* Bind base and base + 1 on addr (IPv4). 0, or -1 with msg. */
int posix_bf_open(posix_bf *b, const char *addr, uint16_t base, char msg[POSIX_MSG_MAX]);

/* Read every waiting datagram (never blocks). Returns the number of valid servo packets. */
unsigned posix_bf_poll(posix_bf *b);

/* hal_platform's read_input: motor ch's new pulse since the last call (true), else false. */
bool posix_bf_input(posix_bf *b, unsigned ch, hal_input *out);

/* Send an fdm_packet / an rc_packet to the peer (a failed send counts as dropped). */
void posix_bf_send_fdm(posix_bf *b, const hal_bf_fdm *f);
void posix_bf_send_rc(posix_bf *b, double timestamp_s, const uint16_t ch[HAL_BF_RC_CHANNELS]);

/* Wait up to timeout_ms for a datagram on either input port (lockstep); true if one is there. */
bool posix_bf_wait(posix_bf *b, int timeout_ms);

void posix_bf_close(posix_bf *b);

#endif /* POSIX_HIL_BETAFLIGHT_H */
