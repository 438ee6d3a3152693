#include "posix/hil_betaflight.h"

#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>

int posix_bf_open(posix_bf *b, const char *addr, uint16_t base, char msg[POSIX_MSG_MAX])
{
    memset(b, 0, sizeof *b);
    b->raw.fd = b->servo.fd = b->tx.fd = -1;
    if (strlen(addr) >= sizeof b->peer)
        return posix_fail(msg, "%s: not an IPv4 address", addr);
    snprintf(b->peer, sizeof b->peer, "%s", addr);
    b->base = base;
    if (posix_udp_open(&b->raw, addr, base, msg) != 0)
        return -1;
    if (posix_udp_open(&b->servo, addr, (uint16_t)(base + 1), msg) != 0 ||
        posix_udp_open(&b->tx, NULL, 0, msg) != 0) {
        posix_bf_close(b);
        return -1;
    }
    return 0;
}

/* One valid packet's pulses for motors 0..3. */
static void take(posix_bf *b, const float pulse[4], unsigned n)
{
    if (b->unused)
        b->count.late++;
    for (unsigned i = 0; i < 4 && i < n; i++) {
        b->pulse_us[i] = pulse[i];
        b->fresh[i] = true;
    }
    b->unused = true;
    b->count.in++;
}

unsigned posix_bf_poll(posix_bf *b)
{
    unsigned got = 0;
    uint8_t buf[512];
    ssize_t n;
    while ((n = posix_udp_recv(&b->raw, buf, sizeof buf)) >= 0) {
        uint16_t count;
        float pwm[HAL_BF_PWM_CHANNELS];
        if (hal_bf_servo_raw_decode(buf, (size_t)n, &count, pwm) != QS_OK) {
            b->count.malformed++;
            continue;
        }
        take(b, pwm, count);
        b->raw_seen = true;
        got++;
    }
    while ((n = posix_udp_recv(&b->servo, buf, sizeof buf)) >= 0) {
        float speed[4];
        if (hal_bf_servo_decode(buf, (size_t)n, speed) != QS_OK) {
            b->count.malformed++;
            continue;
        }
        /* Betaflight sends both packets every loop: the pulse widths win once seen. */
        if (b->raw_seen) {
            b->count.speeds_ignored++;
            continue;
        }
        float pulse[4];
        for (int i = 0; i < 4; i++)
            pulse[i] = 1000.0f + 1000.0f * speed[i];
        take(b, pulse, 4);
        got++;
    }
    return got;
}

bool posix_bf_input(posix_bf *b, unsigned ch, hal_input *out)
{
    if (ch >= 4 || !b->fresh[ch])
        return false;
    b->fresh[ch] = false;
    b->unused = false;
    out->kind = HAL_INPUT_PULSE_US;
    out->pulse_us = (qs_scalar)b->pulse_us[ch];
    return true;
}

static void send_packet(posix_bf *b, uint16_t port, const uint8_t *buf, size_t n)
{
    if (posix_udp_send(&b->tx, b->peer, port, buf, n) == 0)
        b->count.out++;
    else
        b->count.dropped++;
}

void posix_bf_send_fdm(posix_bf *b, const hal_bf_fdm *f)
{
    uint8_t buf[HAL_BF_FDM_BYTES];
    send_packet(b, (uint16_t)(b->base + 2), buf, hal_bf_fdm_encode(f, buf));
}

void posix_bf_send_rc(posix_bf *b, double timestamp_s, const uint16_t ch[HAL_BF_RC_CHANNELS])
{
    uint8_t buf[HAL_BF_RC_BYTES];
    send_packet(b, (uint16_t)(b->base + 3), buf, hal_bf_rc_encode(timestamp_s, ch, buf));
}

bool posix_bf_wait(posix_bf *b, int timeout_ms)
{
    struct pollfd p[2] = { { .fd = b->raw.fd, .events = POLLIN },
                           { .fd = b->servo.fd, .events = POLLIN } };
    return poll(p, 2, timeout_ms) > 0;
}

void posix_bf_close(posix_bf *b)
{
    posix_udp_close(&b->raw);
    posix_udp_close(&b->servo);
    posix_udp_close(&b->tx);
}
