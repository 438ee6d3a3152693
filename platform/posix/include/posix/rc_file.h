/*
 * RC scripts for quadsim hil --rc: the radio a test or a user does not have. One line per
 * change, each holding until the next:
 *
 *   # time_s  roll  pitch  throttle  yaw  AUX1  AUX2 ...
 *   0.0       1500  1500   1000      1500 1000  2000
 *   2.0       1500  1500   1000      1500 2000  2000      # arm (AUX1 high)
 *
 * Channel values in us, whole numbers 500..2500, in Betaflight's order (roll, pitch,
 * throttle, yaw, AUX1, AUX2, ...), at least 4 and at most 16 of them; channels a line
 * leaves out are 1000 us (AUX low). Times in s, finite, >= 0, strictly increasing. `#`
 * starts a comment; blank lines are ignored. At most POSIX_RC_MAX lines.
 */
#ifndef POSIX_RC_FILE_H
#define POSIX_RC_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "posix/text_file.h"

#define POSIX_RC_MAX 1024
#define POSIX_RC_CHANNELS 16

typedef struct posix_rc_line {
    double t_s;
    uint16_t ch[POSIX_RC_CHANNELS];
} posix_rc_line;

typedef struct posix_rc_script {
    size_t count;
    posix_rc_line line[POSIX_RC_MAX];
} posix_rc_script;

/* Parse text (len bytes) named name: 0 with *out filled, or -1 with msg "NAME:LINE: what". */
int posix_rc_parse(const char *text, size_t len, const char *name, posix_rc_script *out,
                   char msg[POSIX_MSG_MAX]);

/* Read and parse the file at path. */
int posix_rc_load(const char *path, posix_rc_script *out, char msg[POSIX_MSG_MAX]);

/* The line in force at time t_s (the last with t <= t_s), or NULL before the first. */
const posix_rc_line *posix_rc_at(const posix_rc_script *s, double t_s);

#endif /* POSIX_RC_FILE_H */
