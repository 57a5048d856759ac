/*
 * rig_udp.c - the `udp` rig backend (rig_udp.h): the stand computer's side
 * of docs/live-protocol.md.
 *
 * open   HELLO (the period, the preset's name) every 100 ms until the
 *        rig's WELCOME (its mode and transport delay), at most 2 s
 * start  START; the rig samples from its time 0
 * read   drains the socket without blocking (at most FS_UDP_DRAIN
 *        datagrams), discards what the protocol says to discard, and
 *        returns the newest new sample; in lock-step only, when nothing
 *        new has come, it waits in ppoll for at most wait_us for the rig's
 *        answer (the one bounded wait; free-running it never waits)
 * write  one COMMAND per cycle (MSG_DONTWAIT; a full socket is counted)
 *
 * read and write run on the real-time thread: no allocation, lock or
 * print there; recv/send on a non-blocking socket (and lock-step's
 * bounded ppoll) are the only calls.
 */
#define _GNU_SOURCE
#include "live/rig_udp.h"

#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "sim/computer.h"
#include "live/proto.h"
#include "live/rt.h"

#define FS_UDP_DRAIN 256         /* datagrams one read handles at most    */
#define FS_UDP_WINDOW 64         /* sequence numbers of duplicate memory  */
#define FS_UDP_HELLO_TRIES 20    /* HELLO every 100 ms for 2 s            */
#define FS_UDP_HELLO_MS 100
#define FS_UDP_UNTIMED_WAIT_NS 200000000 /* lock-step, loop free or paced */

typedef struct {
	int fd;
	struct sockaddr_in peer, local;
	char peer_text[64];
	double h;
	uint64_t period_ns;
	const char *preset;
	bool lockstep;
	long delay;
	int64_t wait_ns;
	uint64_t tx_seq, ctl_seq;
	uint64_t high;          /* highest sample sequence number received  */
	uint64_t window;        /* bit i: high - i was received              */
	uint64_t distinct;      /* distinct sample numbers received          */
	uint64_t used_seq;      /* the last sample the loop used            */
	bool ignite, firing;
	bool faulted;
	char fault[FS_PROTO_NAME + 32];
	fs_rig_udp_stats st;
	fs_hist rtt;
} udp;

int fs_udp_parse_addr(const char *text, size_t len, struct sockaddr_in *a)
{
	char buf[64];
	if (len >= sizeof buf)
		return 0;
	memcpy(buf, text, len);
	buf[len] = '\0';
	char *colon = strrchr(buf, ':');
	if (!colon)
		return 0;
	*colon = '\0';
	char *end;
	long port = strtol(colon + 1, &end, 10);
	if (end == colon + 1 || *end || port < 0 || port > 65535)
		return 0;
	memset(a, 0, sizeof *a);
	a->sin_family = AF_INET;
	a->sin_port = htons((uint16_t)port);
	const char *host = strcmp(buf, "localhost") == 0 ? "127.0.0.1" : buf;
	return inet_pton(AF_INET, host, &a->sin_addr) == 1;
}

static void addr_text(const struct sockaddr_in *a, char *buf, size_t n)
{
	char ip[INET_ADDRSTRLEN] = "?";
	inet_ntop(AF_INET, &a->sin_addr, ip, sizeof ip);
	snprintf(buf, n, "%s:%u", ip, (unsigned)ntohs(a->sin_port));
}

/* "HOST:PORT[,bind=ADDR][,wait_us=N]" */
static fs_status parse_spec(udp *u, const char *spec, fs_error *err)
{
	if (!spec || !*spec)
		return fs_error_set(err, FS_ERR_INPUT, "--backend udp:HOST:PORT: the "
				    "address is missing (e.g. udp:127.0.0.1:9750)");
	size_t n = strcspn(spec, ",");
	if (!fs_udp_parse_addr(spec, n, &u->peer) || u->peer.sin_port == 0)
		return fs_error_set(err, FS_ERR_INPUT, "--backend udp:%.*s: expected a "
				    "numeric IPv4 HOST:PORT (e.g. 127.0.0.1:9750)", (int)n, spec);
	inet_pton(AF_INET, "127.0.0.1", &u->local.sin_addr);
	u->local.sin_family = AF_INET;
	u->wait_ns = -1;
	for (const char *p = spec + n; *p == ',';) {
		p++;
		size_t k = strcspn(p, ",");
		char *end;
		if (k > 5 && strncmp(p, "bind=", 5) == 0) {
			char host[48];
			if (k - 5 >= sizeof host)
				return fs_error_set(err, FS_ERR_INPUT, "--bind: address too long");
			memcpy(host, p + 5, k - 5);
			host[k - 5] = '\0';
			if (inet_pton(AF_INET, host, &u->local.sin_addr) != 1)
				return fs_error_set(err, FS_ERR_INPUT, "--bind %s: expected a "
						    "numeric IPv4 address (e.g. 0.0.0.0)", host);
		} else if (k > 8 && strncmp(p, "wait_us=", 8) == 0) {
			double us = strtod(p + 8, &end);
			if (end != p + k || !(us >= 0) || us > 1e7)
				return fs_error_set(err, FS_ERR_INPUT, "udp: wait_us=%.*s: "
						    "expected 0 to 1e7 us", (int)(k - 8), p + 8);
			u->wait_ns = (int64_t)(us * 1e3);
		} else {
			return fs_error_set(err, FS_ERR_INPUT, "udp: option '%.*s': "
					    "expected bind=ADDR or wait_us=N", (int)k, p);
		}
		p += k;
	}
	return FS_OK;
}

static bool send_msg(udp *u, fs_msg *m)
{
	uint8_t buf[FS_PROTO_MAX];
	m->t_ns = (uint64_t)fs_rt_now_ns();
	size_t n = fs_proto_encode(m, buf, sizeof buf);
	ssize_t r = send(u->fd, buf, n, MSG_DONTWAIT | MSG_NOSIGNAL);
	if (r == (ssize_t)n)
		return true;
	if (r < 0 && errno == ECONNREFUSED)
		u->st.refused++;
	else
		u->st.tx_dropped++;
	return false;
}

static bool send_ctl(udp *u, fs_msg_type type)
{
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = type;
	m.seq = ++u->ctl_seq;
	return send_msg(u, &m);
}

static fs_status handshake(udp *u, fs_error *err)
{
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_HELLO;
	m.u.hello.period_ns = u->period_ns;
	/* a path longer than the field keeps its end (the file's name) */
	size_t len = strlen(u->preset), room = sizeof m.u.hello.preset - 1;
	snprintf(m.u.hello.preset, sizeof m.u.hello.preset, "%s%s", len > room ? "..." : "",
		 len > room ? u->preset + len - (room - 3) : u->preset);
	for (int i = 0; i < FS_UDP_HELLO_TRIES; i++) {
		m.seq = ++u->ctl_seq;
		send_msg(u, &m);
		struct pollfd pfd = {u->fd, POLLIN, 0};
		int64_t until = fs_rt_now_ns() + FS_UDP_HELLO_MS * 1000000LL;
		for (int64_t now; (now = fs_rt_now_ns()) < until;) {
			if (poll(&pfd, 1, (int)((until - now) / 1000000 + 1)) <= 0)
				continue;
			uint8_t buf[FS_PROTO_MAX];
			ssize_t n = recv(u->fd, buf, sizeof buf, MSG_DONTWAIT);
			fs_msg r;
			if (n < 0 || fs_proto_decode(buf, (size_t)n, &r) != FS_PROTO_OK)
				continue;
			if (r.type == FS_MSG_FAULT)
				return fs_error_set(err, FS_ERR_IO, "udp %s: the rig refused: %s",
						    u->peer_text, r.u.fault.text);
			if (r.type != FS_MSG_WELCOME)
				continue;
			if (r.u.welcome.period_ns != u->period_ns)
				return fs_error_set(err, FS_ERR_IO, "udp %s: the rig runs at a "
						    "period of %llu ns, the loop at %llu ns",
						    u->peer_text,
						    (unsigned long long)r.u.welcome.period_ns,
						    (unsigned long long)u->period_ns);
			if (r.u.welcome.mode != FS_MODE_FREE && r.u.welcome.mode != FS_MODE_LOCKSTEP)
				return fs_error_set(err, FS_ERR_IO, "udp %s: the rig's WELCOME "
						    "has mode %lu, which is neither 0 "
						    "(free-running) nor 1 (lock-step): "
						    "the rig speaks another protocol",
						    u->peer_text,
						    (unsigned long)r.u.welcome.mode);
			if (r.u.welcome.delay_samples > FS_COMPUTER_MAX_DELAY)
				return fs_error_set(err, FS_ERR_IO, "udp %s: the rig's WELCOME "
						    "says a transport delay of %lu samples, "
						    "beyond the computer's %d: lower the "
						    "rig's delay or its rate",
						    u->peer_text,
						    (unsigned long)r.u.welcome.delay_samples,
						    FS_COMPUTER_MAX_DELAY);
			u->lockstep = r.u.welcome.mode == FS_MODE_LOCKSTEP;
			u->delay = (long)r.u.welcome.delay_samples;
			return FS_OK;
		}
	}
	return fs_error_set(err, FS_ERR_IO, "udp %s: no WELCOME from the rig in %d ms "
			    "(is `flightstand rig --listen %s PRESET` running?)", u->peer_text,
			    FS_UDP_HELLO_TRIES * FS_UDP_HELLO_MS, u->peer_text);
}

static fs_status udp_open(void **self, const fs_rig_params *p, fs_error *err)
{
	*self = NULL;
	udp *u = calloc(1, sizeof *u);
	if (!u)
		return fs_error_set(err, FS_ERR_NOMEM, "udp rig: out of memory");
	u->fd = -1;
	fs_status s = parse_spec(u, p->path, err);
	if (s) {
		free(u);
		return s;
	}
	addr_text(&u->peer, u->peer_text, sizeof u->peer_text);
	u->h = p->period_s;
	u->period_ns = (uint64_t)llround(p->period_s * 1e9);
	u->preset = p->cfg->path;
	if (u->wait_ns < 0) /* a loop that is not real time may wait longer */
		u->wait_ns = p->untimed ? FS_UDP_UNTIMED_WAIT_NS : (int64_t)(u->period_ns / 2);
	u->fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
	socklen_t len = sizeof u->local;
	if (u->fd < 0 || bind(u->fd, (struct sockaddr *)&u->local, sizeof u->local) ||
	    connect(u->fd, (struct sockaddr *)&u->peer, sizeof u->peer) ||
	    getsockname(u->fd, (struct sockaddr *)&u->local, &len)) {
		int e = errno;
		bool loop_local = ntohl(u->local.sin_addr.s_addr) >> 24 == 127;
		bool loop_peer = ntohl(u->peer.sin_addr.s_addr) >> 24 == 127;
		if (loop_local && !loop_peer)
			s = fs_error_set(err, FS_ERR_INPUT, "udp %s: the loop binds "
					 "127.0.0.1 by default, which cannot reach a remote "
					 "rig: give --bind ADDR, this machine's address on "
					 "the rig's network (or 0.0.0.0)", u->peer_text);
		else
			s = fs_error_set(err, FS_ERR_IO, "udp %s: socket: %s", u->peer_text,
					 strerror(e));
	}
	if (!s)
		s = handshake(u, err);
	if (s) {
		if (u->fd >= 0)
			close(u->fd);
		free(u);
		return s;
	}
	*self = u;
	return FS_OK;
}

static fs_status udp_start(void *self, fs_error *err)
{
	udp *u = self;
	u->high = u->window = u->distinct = u->used_seq = 0;
	u->tx_seq = 0;
	u->ignite = u->firing = u->faulted = false;
	memset(&u->st, 0, sizeof u->st);
	fs_hist_clear(&u->rtt);
	if (!send_ctl(u, FS_MSG_START))
		return fs_error_set(err, FS_ERR_IO, "udp %s: START not sent", u->peer_text);
	return FS_OK;
}

/* Sequence bookkeeping of one decoded SAMPLE; true if it is new (above
 * every number received before). */
static bool account(udp *u, uint64_t seq)
{
	if (seq > u->high) {
		uint64_t d = seq - u->high;
		u->window = d >= FS_UDP_WINDOW ? 1 : (u->window << d) | 1;
		u->high = seq;
		u->distinct++;
		return true;
	}
	uint64_t back = u->high - seq;
	if (back < FS_UDP_WINDOW && (u->window >> back & 1)) {
		u->st.duplicate++;
		return false;
	}
	if (back < FS_UDP_WINDOW) {
		u->window |= 1ull << back;
		u->distinct++;
	}
	u->st.reordered++;
	return false;
}

static void rtt_add(udp *u, const fs_msg_sample *s, int64_t now)
{
	if (s->cmd_seq == 0 || s->cmd_t_ns == 0)
		return;
	/* the rig's echo of our clock is a number from outside: in unsigned
	   arithmetic, and only when it lies before now */
	uint64_t t = (uint64_t)(now > 0 ? now : 0);
	if (s->cmd_t_ns > t || s->dwell_ns > t - s->cmd_t_ns)
		return;
	uint64_t d = t - s->cmd_t_ns - s->dwell_ns;
	int64_t rtt = d > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)d;
	if (rtt > 0) {
		fs_hist_add(&u->rtt, rtt);
		u->st.rtt_n++;
	}
}

/* One datagram; sets *got / *best for a new sample. */
static void take(udp *u, const uint8_t *buf, size_t n, fs_msg *best, bool *got)
{
	fs_msg m;
	fs_proto_result r = fs_proto_decode(buf, n, &m);
	if (r == FS_PROTO_BAD_CRC) {
		u->st.corrupt++;
		return;
	}
	if (r != FS_PROTO_OK) {
		u->st.malformed++;
		return;
	}
	if (m.type == FS_MSG_FAULT) {
		u->st.faults++;
		u->faulted = true;
		snprintf(u->fault, sizeof u->fault, "rig: %s (code %u)", m.u.fault.text,
			 (unsigned)m.u.fault.code);
		return;
	}
	if (m.type != FS_MSG_SAMPLE)
		return; /* heartbeats and stray control messages */
	if (m.seq == 0) {
		u->st.malformed++; /* samples count from 1 (live-protocol.md) */
		return;
	}
	u->st.received++;
	if (!account(u, m.seq))
		return;
	if (*got)
		u->st.late++; /* the one kept so far is superseded */
	*best = m;
	*got = true;
}

static fs_rig_read udp_read(void *self, fs_rig_sample *out)
{
	udp *u = self;
	fs_msg best;
	memset(&best, 0, sizeof best);
	bool got = false;
	int64_t until = u->lockstep ? fs_rt_now_ns() + u->wait_ns : 0;
	uint8_t buf[FS_PROTO_MAX + 1];
	for (int i = 0; i < FS_UDP_DRAIN;) {
		ssize_t n = recv(u->fd, buf, sizeof buf, MSG_DONTWAIT);
		if (n < 0) {
			if (errno == ECONNREFUSED)
				u->st.refused++;
			else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
				break;
			if (got || u->faulted || !u->lockstep)
				break;
			/* lock-step: the rig's answer is this cycle's sample; wait
			   for it, bounded by wait_us, in ppoll (a spin would starve
			   the rig when both share a core under SCHED_FIFO) */
			int64_t left = until - fs_rt_now_ns();
			if (left <= 0)
				break;
			struct timespec ts = {left / 1000000000, left % 1000000000};
			struct pollfd pfd = {u->fd, POLLIN, 0};
			ppoll(&pfd, 1, &ts, NULL);
			continue;
		}
		i++;
		take(u, buf, (size_t)n, &best, &got);
	}
	if (u->faulted)
		return FS_RIG_FAULT;
	if (!got)
		return FS_RIG_NONE;
	int64_t now = fs_rt_now_ns();
	const fs_msg_sample *s = &best.u.sample;
	rtt_add(u, s, now);
	u->used_seq = best.seq;
	u->st.used++;
	if (s->flags & FS_SMP_FIRING)
		u->firing = true;
	out->seq = best.seq;
	out->t_rig_s = s->t_rig_s;
	out->F = s->F;
	out->xdd_m = s->xdd_m;
	out->T_true = s->T_true;
	out->x_m_true = s->x_m_true;
	out->x_a = s->x_a;
	out->flags = (s->flags & FS_SMP_F_CLIPPED ? FS_RIG_F_F_CLIPPED : 0) |
		     (s->flags & FS_SMP_A_CLIPPED ? FS_RIG_F_A_CLIPPED : 0);
	return FS_RIG_NEW;
}

static bool udp_write(void *self, double x0_cmd)
{
	udp *u = self;
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_COMMAND;
	m.seq = ++u->tx_seq;
	m.u.command.x0_cmd = x0_cmd;
	m.u.command.flags = u->ignite && !u->firing ? FS_CMD_IGNITE : 0;
	send_msg(u, &m);
	return true;
}

static fs_status udp_stop(void *self, fs_error *err)
{
	(void)err;
	udp *u = self;
	send_ctl(u, FS_MSG_STOP);
	return FS_OK;
}

static void udp_close(void *self)
{
	udp *u = self;
	if (!u)
		return;
	if (u->fd >= 0)
		close(u->fd);
	free(u);
}

static const char *udp_fault_text(void *self)
{
	udp *u = self;
	return u->faulted ? u->fault : "no fault";
}

static double udp_native_period(void *self) { (void)self; return 0; }
static long udp_delay(void *self) { return ((udp *)self)->delay; }
static void udp_ignite(void *self) { ((udp *)self)->ignite = true; }

static bool udp_tare(void *self, double *F0, double *a0)
{
	(void)self;
	(void)F0;
	(void)a0;
	return false;
}

static bool udp_is_lockstep(void *self) { return ((udp *)self)->lockstep; }

void fs_rig_udp_get_stats(void *self, fs_rig_udp_stats *out)
{
	udp *u = self;
	*out = u->st;
	out->lost = u->high > u->distinct ? u->high - u->distinct : 0;
	out->rtt_p50_us = fs_hist_quantile_us(&u->rtt, 0.5);
	out->rtt_p99_us = fs_hist_quantile_us(&u->rtt, 0.99);
	out->rtt_max_us = fs_hist_max_us(&u->rtt);
}

void fs_rig_udp_stats_text(const fs_rig_udp_stats *s, char *buf, size_t n)
{
	snprintf(buf, n, "udp: %llu received, %llu used, %llu lost, %llu duplicate, "
		 "%llu reordered, %llu late, %llu corrupt, %llu malformed, %llu rig "
		 "faults, %llu refused, %llu unsent; round trip p50 %.1f us, p99 %.1f us",
		 (unsigned long long)s->received, (unsigned long long)s->used,
		 (unsigned long long)s->lost, (unsigned long long)s->duplicate,
		 (unsigned long long)s->reordered, (unsigned long long)s->late,
		 (unsigned long long)s->corrupt, (unsigned long long)s->malformed,
		 (unsigned long long)s->faults, (unsigned long long)s->refused,
		 (unsigned long long)s->tx_dropped, s->rtt_p50_us, s->rtt_p99_us);
}

static void udp_report(void *self, char *buf, size_t n)
{
	fs_rig_udp_stats s;
	fs_rig_udp_get_stats(self, &s);
	fs_rig_udp_stats_text(&s, buf, n);
}

void fs_rig_udp_local(void *self, char *buf, size_t n)
{
	addr_text(&((udp *)self)->local, buf, n);
}

fs_status fs_rig_udp_parse(const char *arg, fs_error *err)
{
	udp scratch;
	memset(&scratch, 0, sizeof scratch);
	return parse_spec(&scratch, arg, err);
}

const fs_rig_ops fs_rig_udp_ops = {
	.version = FS_RIG_OPS_VERSION,
	.open = udp_open,
	.start = udp_start,
	.read = udp_read,
	.write = udp_write,
	.stop = udp_stop,
	.close = udp_close,
	.fault_text = udp_fault_text,
	.native_period = udp_native_period,
	.delay_samples = udp_delay,
	.ignite = udp_ignite,
	.recorded_tare = udp_tare,
	.is_lockstep = udp_is_lockstep,
	.report = udp_report,
};
