/*
 * Byte streams for the MAVLink bridge: a TCP listener that takes one client (PX4 SITL
 * connects to the simulator), and a serial port in raw mode (PX4 HITL on a board over USB
 * or a UART). Both give a non-blocking file descriptor; reads and writes never wait longer
 * than the caller asks.
 */
#ifndef POSIX_STREAM_H
#define POSIX_STREAM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "posix/text_file.h"

/* Listen on addr:port (IPv4) with SO_REUSEADDR (a restart within TIME_WAIT still binds).
   The listening fd, or -1 with msg. */
int posix_tcp_listen(const char *addr, uint16_t port, char msg[POSIX_MSG_MAX]);

/* Accept one client within timeout_ms: its fd (non-blocking, TCP_NODELAY), -1 when none
   came, -2 on an error (msg). */
int posix_tcp_accept(int listener, int timeout_ms, char msg[POSIX_MSG_MAX]);

/*
 * Open a serial device raw (8N1, no flow control, no echo, no line discipline) at baud
 * (one of the termios rates 9600 .. 4000000). The fd (non-blocking), or -1 with msg:
 * "DEVICE: what" (cannot open, not a terminal, a rate termios has not).
 */
int posix_serial_open(const char *device, uint32_t baud, char msg[POSIX_MSG_MAX]);

/* true when baud is one posix_serial_open takes. */
bool posix_serial_baud_ok(uint32_t baud);

/* Read what is waiting (at most cap): its length, 0 when nothing is, -1 when the peer
   closed the stream or it failed. */
ssize_t posix_stream_read(int fd, void *buf, size_t cap);

/* Wait up to timeout_ms for something to read: true when there is. */
bool posix_stream_wait(int fd, int timeout_ms);

/* Write all n bytes, waiting at most timeout_ms for room: 0, or -1 (not all written). */
int posix_stream_write(int fd, const void *buf, size_t n, int timeout_ms);

void posix_stream_close(int fd);

#endif /* POSIX_STREAM_H */
