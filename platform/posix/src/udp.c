#include "posix/udp.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

static int to_sockaddr(const char *addr, uint16_t port, struct sockaddr_in *sa)
{
    memset(sa, 0, sizeof *sa);
    sa->sin_family = AF_INET;
    sa->sin_port = htons(port);
    return inet_pton(AF_INET, addr, &sa->sin_addr) == 1 ? 0 : -1;
}

int posix_udp_open(posix_udp *u, const char *addr, uint16_t port, char msg[POSIX_MSG_MAX])
{
    u->fd = -1;
    struct sockaddr_in sa;
    if (addr != NULL && to_sockaddr(addr, port, &sa) != 0)
        return posix_fail(msg, "%s: not an IPv4 address", addr);
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0)
        return posix_fail(msg, "cannot open a UDP socket: %s", strerror(errno));
    const int flags = fcntl(fd, F_GETFL, 0);
    if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
        (void)close(fd);
        return posix_fail(msg, "cannot make a UDP socket non-blocking: %s", strerror(errno));
    }
    if (addr != NULL && bind(fd, (const struct sockaddr *)&sa, sizeof sa) != 0) {
        const int e = errno;
        (void)close(fd);
        return posix_fail(msg, "%s:%u: cannot bind: %s%s", addr, (unsigned)port, strerror(e),
                          e == EADDRINUSE ? " (another simulator or a second instance?)" : "");
    }
    u->fd = fd;
    return 0;
}

ssize_t posix_udp_recv(posix_udp *u, void *buf, size_t cap)
{
    if (u->fd < 0)
        return -1;
    /* MSG_TRUNC: the datagram's real length, so an oversized one is seen as such. */
    const ssize_t n = recv(u->fd, buf, cap, MSG_TRUNC);
    return n < 0 ? -1 : n;
}

ssize_t posix_udp_recv_from(posix_udp *u, void *buf, size_t cap, posix_udp_peer *from)
{
    if (u->fd < 0)
        return -1;
    socklen_t len = sizeof from->sa;
    const ssize_t n =
        recvfrom(u->fd, buf, cap, MSG_TRUNC, (struct sockaddr *)&from->sa, &len);
    return n < 0 ? -1 : n;
}

int posix_udp_send_to(posix_udp *u, const posix_udp_peer *to, const void *buf, size_t n)
{
    if (u->fd < 0)
        return -1;
    const ssize_t w = sendto(u->fd, buf, n, 0, (const struct sockaddr *)&to->sa, sizeof to->sa);
    return w == (ssize_t)n ? 0 : -1;
}

int posix_udp_wait(posix_udp *u, int timeout_ms)
{
    struct pollfd p = { .fd = u->fd, .events = POLLIN };
    return u->fd >= 0 && poll(&p, 1, timeout_ms) > 0;
}

int posix_udp_send(posix_udp *u, const char *addr, uint16_t port, const void *buf, size_t n)
{
    struct sockaddr_in sa;
    if (u->fd < 0 || to_sockaddr(addr, port, &sa) != 0)
        return -1;
    const ssize_t w = sendto(u->fd, buf, n, 0, (const struct sockaddr *)&sa, sizeof sa);
    return w == (ssize_t)n ? 0 : -1;
}

uint16_t posix_udp_port(const posix_udp *u)
{
    struct sockaddr_in sa;
    socklen_t len = sizeof sa;
    if (u->fd < 0 || getsockname(u->fd, (struct sockaddr *)&sa, &len) != 0)
        return 0;
    return ntohs(sa.sin_port);
}

void posix_udp_close(posix_udp *u)
{
    if (u->fd >= 0)
        (void)close(u->fd);
    u->fd = -1;
}

int posix_udp_is_ipv4(const char *addr)
{
    struct sockaddr_in sa;
    return to_sockaddr(addr, 0, &sa) == 0;
}

int posix_udp_is_loopback(const char *addr)
{
    struct sockaddr_in sa;
    return to_sockaddr(addr, 0, &sa) == 0 && (ntohl(sa.sin_addr.s_addr) >> 24) == 127;
}
