/*
 * Non-blocking UDP datagram sockets for the bridges (IPv4): a loop never waits on the
 * network. Bound to an address and port (the bridges' default 127.0.0.1), or unbound for
 * sending only.
 */
#ifndef POSIX_UDP_H
#define POSIX_UDP_H

#include <stddef.h>
#include <netinet/in.h>
#include <stdint.h>
#include <sys/types.h>

#include "posix/text_file.h"

typedef struct posix_udp {
    int fd;                 /* -1: closed */
} posix_udp;

/*
 * Open a non-blocking socket; with addr != NULL bound to addr:port (port 0: an ephemeral
 * one). 0, or -1 with msg "ADDR:PORT: what" (not an IPv4 address, in use, ...).
 */
int posix_udp_open(posix_udp *u, const char *addr, uint16_t port, char msg[POSIX_MSG_MAX]);

/* One datagram into buf (cap bytes): its length (truncated datagrams report their full
   length, larger than cap), or -1 when none is waiting. */
ssize_t posix_udp_recv(posix_udp *u, void *buf, size_t cap);

/* A datagram's sender, to answer it where it came from (ArduPilot sends from an ephemeral
   port and reads its reply there). */
typedef struct posix_udp_peer {
    struct sockaddr_in sa;
} posix_udp_peer;

/* posix_udp_recv that also gives the sender. */
ssize_t posix_udp_recv_from(posix_udp *u, void *buf, size_t cap, posix_udp_peer *from);

/* Send n bytes to a sender seen by posix_udp_recv_from; 0, or -1 (dropped). */
int posix_udp_send_to(posix_udp *u, const posix_udp_peer *to, const void *buf, size_t n);

/* Wait up to timeout_ms for a datagram; true when one is waiting. */
int posix_udp_wait(posix_udp *u, int timeout_ms);

/* Send n bytes to addr:port; 0, or -1 (the datagram is dropped: the caller counts it). */
int posix_udp_send(posix_udp *u, const char *addr, uint16_t port, const void *buf, size_t n);

/* The port the socket is bound to (0 if none). */
uint16_t posix_udp_port(const posix_udp *u);

void posix_udp_close(posix_udp *u);

/* true when addr is an IPv4 address in dotted form. */
int posix_udp_is_ipv4(const char *addr);

/* true when addr is a loopback IPv4 address (127.0.0.0/8). */
int posix_udp_is_loopback(const char *addr);

#endif /* POSIX_UDP_H */
