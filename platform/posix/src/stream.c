/* cfmakeraw, CRTSCTS and the rates above 38400 baud are BSD / Linux, not POSIX. */
#define _DEFAULT_SOURCE

#include "posix/stream.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

static int nonblocking(int fd)
{
    const int flags = fcntl(fd, F_GETFL, 0);
    return flags < 0 ? -1 : fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

int posix_tcp_listen(const char *addr, uint16_t port, char msg[POSIX_MSG_MAX])
{
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons(port);
    if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1)
        return posix_fail(msg, "%s: not an IPv4 address", addr);
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0)
        return posix_fail(msg, "cannot open a TCP socket: %s", strerror(errno));
    const int one = 1;
    (void)setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (bind(fd, (const struct sockaddr *)&sa, sizeof sa) != 0 || listen(fd, 1) != 0 ||
        nonblocking(fd) != 0) {
        const int e = errno;
        (void)close(fd);
        return posix_fail(msg, "%s:%u: cannot listen: %s%s", addr, (unsigned)port, strerror(e),
                          e == EADDRINUSE ? " (another simulator or a second instance?)" : "");
    }
    return fd;
}

int posix_tcp_accept(int listener, int timeout_ms, char msg[POSIX_MSG_MAX])
{
    if (!posix_stream_wait(listener, timeout_ms))
        return -1;
    const int fd = accept(listener, NULL, NULL);
    if (fd < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNABORTED)
            return -1;
        (void)posix_fail(msg, "cannot accept a connection: %s", strerror(errno));
        return -2;
    }
    /* Lockstep: every message is a round trip; Nagle would hold each one back. */
    const int one = 1;
    (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (nonblocking(fd) != 0) {
        (void)posix_fail(msg, "cannot make the connection non-blocking: %s", strerror(errno));
        (void)close(fd);
        return -2;
    }
    return fd;
}

static const struct {
    uint32_t baud;
    speed_t speed;
} rates[] = {
    { 9600, B9600 },       { 19200, B19200 },     { 38400, B38400 },     { 57600, B57600 },
    { 115200, B115200 },   { 230400, B230400 },   { 460800, B460800 },   { 500000, B500000 },
    { 576000, B576000 },   { 921600, B921600 },   { 1000000, B1000000 }, { 1500000, B1500000 },
    { 2000000, B2000000 }, { 3000000, B3000000 }, { 4000000, B4000000 },
};

static const speed_t *speed_of(uint32_t baud)
{
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++)
        if (rates[i].baud == baud)
            return &rates[i].speed;
    return NULL;
}

bool posix_serial_baud_ok(uint32_t baud)
{
    return speed_of(baud) != NULL;
}

int posix_serial_open(const char *device, uint32_t baud, char msg[POSIX_MSG_MAX])
{
    const speed_t *speed = speed_of(baud);
    if (speed == NULL)
        return posix_fail(msg, "%s: %u baud is not a rate the port can be set to", device,
                          (unsigned)baud);
    const int fd = open(device, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return posix_fail(msg, "%s: cannot open: %s", device, strerror(errno));
    struct termios t;
    if (!isatty(fd) || tcgetattr(fd, &t) != 0) {
        (void)close(fd);
        return posix_fail(msg, "%s: not a serial port (a terminal device)", device);
    }
    cfmakeraw(&t); /* 8 bits, no parity, no echo, no canonical mode, no signals */
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~(tcflag_t)(CSTOPB | CRTSCTS);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (cfsetispeed(&t, *speed) != 0 || cfsetospeed(&t, *speed) != 0 ||
        tcsetattr(fd, TCSANOW, &t) != 0) {
        const int e = errno;
        (void)close(fd);
        return posix_fail(msg, "%s: cannot set it raw at %u baud: %s", device, (unsigned)baud,
                          strerror(e));
    }
    (void)tcflush(fd, TCIOFLUSH);
    return fd;
}

ssize_t posix_stream_read(int fd, void *buf, size_t cap)
{
    const ssize_t n = read(fd, buf, cap);
    if (n > 0)
        return n;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))
        return 0;
    /* 0 is the end of a socket's stream; a serial port reads 0 with nothing waiting */
    if (n == 0 && isatty(fd))
        return 0;
    return -1;
}

bool posix_stream_wait(int fd, int timeout_ms)
{
    struct pollfd p = { .fd = fd, .events = POLLIN };
    return poll(&p, 1, timeout_ms) > 0;
}

int posix_stream_write(int fd, const void *buf, size_t n, int timeout_ms)
{
    const uint8_t *b = buf;
    size_t done = 0;
    while (done < n) {
        const ssize_t w = write(fd, b + done, n - done);
        if (w > 0) {
            done += (size_t)w;
            continue;
        }
        if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
            return -1;
        struct pollfd p = { .fd = fd, .events = POLLOUT };
        if (poll(&p, 1, timeout_ms) <= 0)
            return -1;
    }
    return 0;
}

void posix_stream_close(int fd)
{
    if (fd >= 0)
        (void)close(fd);
}
