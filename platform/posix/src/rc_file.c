#include "posix/rc_file.h"

#include <stdlib.h>
#include <string.h>

#include "posix/param_file.h"

#define RC_MAX_BYTES (256 * 1024)
#define RC_MIN_US 500.0
#define RC_MAX_US 2500.0
#define RC_MIN_CHANNELS 4

int posix_rc_parse(const char *text, size_t len, const char *name, posix_rc_script *out,
                   char msg[POSIX_MSG_MAX])
{
    memset(out, 0, sizeof *out);
    posix_lines lines;
    posix_lines_init(&lines, text, len, name);
    char *line;
    int got;
    while ((got = posix_lines_next(&lines, &line, msg)) == 1) {
        const unsigned ln = lines.lineno;
        if (out->count == POSIX_RC_MAX)
            return posix_fail(msg, "%s:%u: more than %d lines", name, ln, POSIX_RC_MAX);
        posix_rc_line *l = &out->line[out->count];
        char *save = NULL;
        int n = -1; /* tokens after the time */
        for (char *t = strtok_r(line, " \t", &save); t != NULL; t = strtok_r(NULL, " \t", &save)) {
            double v;
            if (posix_parse_double(t, &v) != 0)
                return posix_fail(msg, "%s:%u: '%s' is not a finite number", name, ln, t);
            if (n < 0) {
                if (v < 0)
                    return posix_fail(msg, "%s:%u: time %s is negative", name, ln, t);
                if (out->count > 0 && !(v > out->line[out->count - 1].t_s))
                    return posix_fail(msg, "%s:%u: time %s is not after the previous line's %.17g",
                                      name, ln, t, out->line[out->count - 1].t_s);
                l->t_s = v;
                n = 0;
                continue;
            }
            if (n == POSIX_RC_CHANNELS)
                return posix_fail(msg, "%s:%u: more than %d channels", name, ln, POSIX_RC_CHANNELS);
            if (!(v >= RC_MIN_US && v <= RC_MAX_US) || v != (double)(long)v)
                return posix_fail(msg, "%s:%u: channel %d: %s is not a whole number of us in "
                                       "[%g, %g]",
                                  name, ln, n + 1, t, RC_MIN_US, RC_MAX_US);
            l->ch[n++] = (uint16_t)v;
        }
        if (n < RC_MIN_CHANNELS)
            return posix_fail(msg, "%s:%u: %d channels; give at least roll, pitch, throttle and "
                                   "yaw (4)",
                              name, ln, n < 0 ? 0 : n);
        for (int k = n; k < POSIX_RC_CHANNELS; k++)
            l->ch[k] = 1000; /* left out: AUX low */
        out->count++;
    }
    if (got < 0)
        return -1;
    if (out->count == 0)
        return posix_fail(msg, "%s: no RC lines", name);
    return 0;
}

int posix_rc_load(const char *path, posix_rc_script *out, char msg[POSIX_MSG_MAX])
{
    char *buf;
    size_t n;
    if (posix_text_read(path, RC_MAX_BYTES, &buf, &n, msg) != 0)
        return -1;
    const int rc = posix_rc_parse(buf, n, path, out, msg);
    free(buf);
    return rc;
}

const posix_rc_line *posix_rc_at(const posix_rc_script *s, double t_s)
{
    const posix_rc_line *at = NULL;
    for (size_t i = 0; i < s->count && s->line[i].t_s <= t_s; i++)
        at = &s->line[i];
    return at;
}
