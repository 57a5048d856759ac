/*
 * rig_udp.h - the `udp` rig backend (rig.h, docs/live-protocol.md): the stand computer's
 * side of the wire protocol (proto.h, docs/live-protocol.md), talking to a
 * rig over one connected, non-blocking UDP socket.
 *
 * The backend's address (fs_rig_params.path) is "HOST:PORT[,OPTION...]":
 * HOST a numeric IPv4 address or "localhost", and the options
 *   bind=ADDR    the local address to bind (default 127.0.0.1: nothing but
 *                loopback is bound unless told)
 *   wait_us=N    lock-step only: how long a read may spin for the rig's
 *                answer (default half a period, or 200 ms when the loop
 *                runs free or paced, fs_rig_params.untimed: it is not real
 *                time and may wait longer)
 * Datagrams from any other address are refused by the kernel (connect).
 */
#ifndef FS_RIG_UDP_H
#define FS_RIG_UDP_H

#include <stddef.h>
#include <stdint.h>

#include "live/rig.h"

extern const fs_rig_ops fs_rig_udp_ops;

/* Checks a spec's argument "HOST:PORT[,OPTION...]" (the registry's
 * parser for the udp row): FS_ERR_INPUT with what would be right. */
fs_status fs_rig_udp_parse(const char *arg, fs_error *err);

/* Every anomaly the backend counted (docs/live-protocol.md, "Anomalies"). */
typedef struct {
	uint64_t received;    /* SAMPLE datagrams that decoded               */
	uint64_t used;        /* samples the loop used                       */
	uint64_t lost;        /* sequence numbers never received             */
	uint64_t duplicate;   /* a sequence number received again            */
	uint64_t reordered;   /* below the highest received: discarded       */
	uint64_t late;        /* superseded in the cycle they came: discarded */
	uint64_t corrupt;     /* failed the CRC-32                            */
	uint64_t malformed;   /* bad magic, version, type or length          */
	uint64_t faults;      /* FAULT messages from the rig                 */
	uint64_t refused;     /* ICMP port unreachable: nobody at the address */
	uint64_t tx_dropped;  /* a COMMAND the socket would not take         */
	uint64_t rtt_n;       /* round trips measured (SAMPLE echoes)        */
	double rtt_p50_us, rtt_p99_us, rtt_max_us;
} fs_rig_udp_stats;

/* The counters of an open udp backend (self from its open). */
void fs_rig_udp_get_stats(void *self, fs_rig_udp_stats *out /* OUT */);

/* The local address the backend's socket is bound to, "A.B.C.D:PORT". */
void fs_rig_udp_local(void *self, char *buf, size_t n);

/* One line of the counters for reports. */
void fs_rig_udp_stats_text(const fs_rig_udp_stats *s, char *buf, size_t n);

/* Parses "A.B.C.D:PORT" (or localhost:PORT) into *addr (network order
 * fields, struct sockaddr_in); false when it is not one. */
struct sockaddr_in;
int fs_udp_parse_addr(const char *text, size_t len, struct sockaddr_in *addr /* OUT */);

#endif
