#include "posix/hil_ardupilot.h"

#include <string.h>

int posix_ap_open(posix_ap *a, const char *addr, uint16_t port, char msg[POSIX_MSG_MAX])
{
    memset(a, 0, sizeof *a);
    return posix_udp_open(&a->sock, addr, port, msg);
}

bool posix_ap_recv(posix_ap *a, hal_ap_servo *out)
{
    uint8_t buf[256];
    posix_udp_peer from;
    ssize_t n;
    while ((n = posix_udp_recv_from(&a->sock, buf, sizeof buf, &from)) >= 0) {
        if ((size_t)n > sizeof buf || hal_ap_servo_decode(buf, (size_t)n, out) != QS_OK) {
            a->count.malformed++;
            continue;
        }
        a->peer = from;
        a->count.in++;
        return true;
    }
    return false;
}

bool posix_ap_wait(posix_ap *a, int timeout_ms)
{
    return posix_udp_wait(&a->sock, timeout_ms) != 0;
}

void posix_ap_take(posix_ap *a, const hal_ap_servo *pkt)
{
    for (int i = 0; i < 4; i++) {
        a->pwm_us[i] = pkt->pwm_us[i];
        a->fresh[i] = true;
    }
}

bool posix_ap_input(posix_ap *a, unsigned ch, hal_input *out)
{
    if (ch >= 4 || !a->fresh[ch] || a->pwm_us[ch] == 0)
        return false;
    a->fresh[ch] = false;
    out->kind = HAL_INPUT_PULSE_US;
    out->pulse_us = (qs_scalar)a->pwm_us[ch];
    return true;
}

void posix_ap_resend(posix_ap *a)
{
    if (a->last_len == 0)
        return;
    if (posix_udp_send_to(&a->sock, &a->peer, a->last, a->last_len) == 0)
        a->count.out++;
    else
        a->count.dropped++;
}

void posix_ap_reply(posix_ap *a, const char *line, size_t n)
{
    if (n >= sizeof a->last)
        n = 0;
    memcpy(a->last, line, n);
    a->last_len = n;
    posix_ap_resend(a);
}

void posix_ap_close(posix_ap *a)
{
    posix_udp_close(&a->sock);
}
