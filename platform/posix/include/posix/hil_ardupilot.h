/*
 * The ArduPilot JSON SITL bridge's network side (the codec is hal/bridge_ardupilot.h): one
 * UDP socket bound to ADDR:9002 (127.0.0.1 by default). ArduPilot sends each servo packet
 * from an ephemeral port and reads the reply there, so every reply goes to the sender of
 * the packet it answers.
 *
 * Motor outputs are channels 1..4 (ArduPilot's motor numbers); a pulse of 0 us (an output
 * ArduPilot does not drive) is no pulse at all: that ESC sees no signal and, after its
 * timeout, stops its motor. Datagrams of the wrong length, with an unknown magic or a frame
 * rate of 0 are counted as malformed and ignored.
 */
#ifndef POSIX_HIL_ARDUPILOT_H
#define POSIX_HIL_ARDUPILOT_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/bridge_ardupilot.h"
#include "hal/platform.h"
#include "posix/udp.h"

typedef struct posix_ap_counters {
    uint64_t in;        /* servo packets taken */
    uint64_t malformed; /* ignored (above) */
    uint64_t out;       /* replies sent */
    uint64_t dropped;   /* replies whose send failed */
} posix_ap_counters;

typedef struct posix_ap {
    posix_udp sock;
    posix_udp_peer peer;     /* the last packet's sender */
    uint16_t pwm_us[4];      /* motors 1..4 of the packet being stepped */
    bool fresh[4];
    char last[HAL_AP_JSON_MAX]; /* the last reply, for a repeated frame */
    size_t last_len;
    posix_ap_counters count;
} posix_ap;

/* Bind addr:port (IPv4). 0, or -1 with msg. */
int posix_ap_open(posix_ap *a, const char *addr, uint16_t port, char msg[POSIX_MSG_MAX]);

/* The next valid servo packet into *out (its sender kept for the reply): true; false when
   none is waiting (malformed datagrams on the way are counted and skipped). Never blocks. */
bool posix_ap_recv(posix_ap *a, hal_ap_servo *out);

/* Wait up to timeout_ms for a datagram; true when one is waiting. */
bool posix_ap_wait(posix_ap *a, int timeout_ms);

/* Make motors 1..4 of pkt the next step's inputs. */
void posix_ap_take(posix_ap *a, const hal_ap_servo *pkt);

/* hal_platform's read_input: motor ch's pulse of the packet being stepped (true), else
   false (already read, or 0 us: no pulse). */
bool posix_ap_input(posix_ap *a, unsigned ch, hal_input *out);

/* Send line (n bytes) to the last sender and keep it; posix_ap_resend sends it again. */
void posix_ap_reply(posix_ap *a, const char *line, size_t n);
void posix_ap_resend(posix_ap *a);

void posix_ap_close(posix_ap *a);

#endif /* POSIX_HIL_ARDUPILOT_H */
