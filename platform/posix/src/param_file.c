#include "posix/param_file.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(char msg[POSIX_MSG_MAX], const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, POSIX_MSG_MAX, fmt, ap);
    va_end(ap);
    return -1;
}

int posix_parse_scalar(const char *s, qs_scalar *out)
{
    /* strtod would skip leading blanks; a value is the whole string or nothing. */
    if (s == NULL || *s == '\0' || isspace((unsigned char)*s))
        return -1;
    char *end = NULL;
    errno = 0;
#if QS_SCALAR_FLOAT
    float v = strtof(s, &end);
#else
    double v = strtod(s, &end);
#endif
    if (end == s || *end != '\0')
        return -1;
    /* ERANGE on overflow (and on underflow, which we accept as the rounded tiny value). */
    if (!qs_isfinite(v) || (errno == ERANGE && qs_abs(v) > QS_K(1.0)))
        return -1;
    *out = v;
    return 0;
}

void posix_format_scalar(qs_scalar v, char *buf, size_t size)
{
    for (int digits = 1; digits <= QS_SCALAR_DIGITS; digits++) {
        snprintf(buf, size, "%.*g", digits, (double)v);
        qs_scalar back;
        if (posix_parse_scalar(buf, &back) == 0 && back == v) {
            /* "1e+02" reads back but a person writes 100: widen to the integer digits. */
            const double mag = fabs((double)v);
            if (strchr(buf, 'e') != NULL && mag >= 1.0 && mag < 1e17) {
                int int_digits = (int)floor(log10(mag)) + 1;
                if (int_digits > digits)
                    snprintf(buf, size, "%.*g", int_digits, (double)v);
            }
            return;
        }
    }
    snprintf(buf, size, "%.*g", QS_SCALAR_DIGITS, (double)v);
}

static const char *trim(char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
        s[--n] = '\0';
    return s;
}

#define LINE_MAX_CHARS 1024

int posix_param_parse(const char *text, size_t len, const char *name, bool strict,
                      qs_params *out, char msg[POSIX_MSG_MAX])
{
    qs_params p = *out;
    unsigned set_on_line[QS_PARAM_KEY_COUNT] = { 0 };
    size_t pos = 0;
    unsigned lineno = 0;
    while (pos < len) {
        size_t start = pos;
        while (pos < len && text[pos] != '\n')
            pos++;
        size_t n = pos - start;
        if (pos < len)
            pos++; /* the '\n' */
        lineno++;
        char line[LINE_MAX_CHARS];
        if (n >= sizeof line)
            return fail(msg, "%s:%u: line longer than %d characters", name, lineno,
                        LINE_MAX_CHARS - 1);
        memcpy(line, text + start, n);
        line[n] = '\0';
        if (memchr(line, '\0', n) != NULL)
            return fail(msg, "%s:%u: NUL byte in line", name, lineno);
        char *hash = strchr(line, '#');
        if (hash != NULL)
            *hash = '\0';
        char *eq = strchr(line, '=');
        const char *body = trim(line);
        if (*body == '\0')
            continue;
        if (eq == NULL)
            return fail(msg, "%s:%u: missing '=' in \"%s\" (expected key = value)", name, lineno,
                        body);
        *eq = '\0';
        const char *key = trim(line);
        const char *val = trim(eq + 1);
        if (*key == '\0')
            return fail(msg, "%s:%u: missing key before '='", name, lineno);
        int k = qs_params_key_index(key);
        if (k < 0)
            return fail(msg, "%s:%u: unknown key '%s'", name, lineno, key);
        if (set_on_line[k] != 0)
            return fail(msg, "%s:%u: duplicate key '%s' (first set on line %u)", name, lineno,
                        key, set_on_line[k]);
        if (*val == '\0')
            return fail(msg, "%s:%u: missing value for '%s'", name, lineno, key);
        qs_scalar v;
        if (posix_parse_scalar(val, &v) != 0)
            return fail(msg, "%s:%u: '%s' is not a finite number (key '%s')", name, lineno, val,
                        key);
        *qs_params_field(&p, (size_t)k) = v;
        set_on_line[k] = lineno;
    }

    qs_params_report rep;
    if (qs_params_validate(&p, strict, &rep) != QS_OK) {
        for (size_t i = 0; i < rep.count; i++) {
            const qs_param_problem *it = &rep.items[i];
            if (it->warning)
                continue;
            /* A cross-field problem is blamed on the line of the last key involved that the
               file set: that is the line the user changes. */
            static const char *const idle_keys[] = { "omega_idle_rad_s", "omega_max_rad_s", NULL };
            static const char *const inertia_keys[] = { "ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2", NULL };
            const char *const single[] = { it->key, NULL };
            const char *const *involved = it->code == QS_ERR_IDLE_GE_MAX        ? idle_keys
                                          : it->code == QS_ERR_INERTIA_TRIANGLE ? inertia_keys
                                                                                : single;
            unsigned line = 0;
            const char *line_key = NULL;
            for (size_t j = 0; involved[j] != NULL; j++) {
                int k = qs_params_key_index(involved[j]);
                if (k >= 0 && set_on_line[k] > line) {
                    line = set_on_line[k];
                    line_key = involved[j];
                }
            }
            if (line == 0)
                return fail(msg, "%s: %s %s (from the base values: the file does not set it)",
                            name, it->key, qs_strerror(it->code));
            if (strcmp(line_key, it->key) != 0)
                return fail(msg, "%s:%u: %s %s (with %s as set here)", name, line, it->key,
                            qs_strerror(it->code), line_key);
            return fail(msg, "%s:%u: %s %s", name, line, it->key, qs_strerror(it->code));
        }
    }
    *out = p;
    return 0;
}

/* Parameter files are small; a larger one is a mistake, not a parameter set. */
#define FILE_MAX_BYTES (256 * 1024)

int posix_param_load(const char *path, bool strict, qs_params *out, char msg[POSIX_MSG_MAX])
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return fail(msg, "%s: cannot open: %s", path, strerror(errno));
    static const size_t cap = FILE_MAX_BYTES;
    char *buf = malloc(cap + 1);
    if (buf == NULL) {
        fclose(f);
        return fail(msg, "%s: out of memory", path);
    }
    size_t n = fread(buf, 1, cap + 1, f);
    int read_error = ferror(f);
    fclose(f);
    int rc;
    if (read_error)
        rc = fail(msg, "%s: read error", path);
    else if (n > cap)
        rc = fail(msg, "%s: larger than %zu bytes", path, cap);
    else
        rc = posix_param_parse(buf, n, path, strict, out, msg);
    free(buf);
    return rc;
}
