/*
 * rigsrv.c - the rig emulator (rigsrv.h): one UDP socket, one thread, on
 * CLOCK_MONOTONIC.  The physics is rig_sim.c's, called through its ops
 * table in the same order the `sim` backend's loop calls it (read, then
 * the computer's command, then the next read), so that a lock-step run
 * over the wire repeats the in-process one bit for bit.
 *
 * Faults are applied to each SAMPLE datagram as it leaves, in this order:
 * the timed ones (die, freeze, NaN, spike) on its content, then drop,
 * corrupt (one bit flipped after the CRC), duplicate, reorder (held and
 * sent after the next one) and delay (queued).  Every injection is a line
 * of the log.
 */
#define _GNU_SOURCE
#include "live/rigsrv.h"
#include "base/safefile.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "live/proto.h"
#include "live/rig.h"
#include "live/rig_udp.h"
#include "live/rt.h"

#define FS_RIGSRV_QUEUE 1024  /* delayed datagrams in flight at most      */
#define FS_RIGSRV_RESYNC 1000 /* periods behind: stop catching up         */

typedef struct {
	int64_t due_ns;
	size_t len;
	uint8_t buf[FS_PROTO_MAX];
} pending;

struct fs_rigsrv {
	fs_rigsrv_opts o;
	int fd;
	struct sockaddr_in local, peer;
	bool have_peer;
	double h;
	uint64_t period_ns;
	void *sim;
	bool running, ignited, done;
	long nr, n_ign;          /* sim reads so far; the read at ignition  */
	uint64_t seq, ctl_seq;
	uint64_t cmd_seq, cmd_t_ns;
	int64_t cmd_arrive, last_rx, next_due;
	bool have_last;
	size_t last_len;
	uint8_t last[FS_PROTO_MAX];
	bool held;
	size_t held_len;
	uint8_t held_buf[FS_PROTO_MAX];
	pending q[FS_RIGSRV_QUEUE];
	int nq;
	uint64_t rng;
	char *log;
	size_t log_len, log_cap;
	bool log_nomem;
	long run_dropped;
	fs_rigsrv_result r;
};

void fs_rigsrv_opts_default(fs_rigsrv_opts *o)
{
	memset(o, 0, sizeof *o);
	o->listen = "127.0.0.1:9750";
	o->nan_at_s = o->freeze_at_s = o->die_at_s = o->spike_at_s = -1;
	o->drop_run_at_s = -1;
	o->seed = 1;
	o->idle_timeout_s = 30;
	o->sessions = 1;
}

/* xorshift64* (Vigna 2016), uniform in [0, 1). */
static double uniform(fs_rigsrv *s)
{
	s->rng ^= s->rng >> 12;
	s->rng ^= s->rng << 25;
	s->rng ^= s->rng >> 27;
	return (double)((s->rng * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

static void logf_(fs_rigsrv *s, const char *fmt, ...)
{
	char line[256];
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(line, sizeof line, fmt, ap);
	va_end(ap);
	if (n < 0 || s->log_nomem)
		return;
	size_t len = (size_t)n < sizeof line ? (size_t)n : sizeof line - 1;
	if (s->log_len + len + 1 > s->log_cap) {
		size_t cap = s->log_cap ? 2 * s->log_cap : 65536;
		char *p = realloc(s->log, cap);
		if (!p) {
			s->log_nomem = true;
			return;
		}
		s->log = p;
		s->log_cap = cap;
	}
	memcpy(s->log + s->log_len, line, len);
	s->log_len += len;
	s->log[s->log_len] = '\0';
}

/* The firing time of the sample the next read produces (NaN before). */
static double fire_t(const fs_rigsrv *s)
{
	return s->n_ign >= 0 ? (double)(s->nr - s->n_ign) * s->h : NAN;
}

static bool at(double from, double t) { return from >= 0 && t >= from - 1e-12; }

fs_status fs_rigsrv_create(const fs_rigsrv_opts *o, fs_rigsrv **out, fs_error *err)
{
	*out = NULL;
	fs_rigsrv *s = calloc(1, sizeof *s);
	if (!s)
		return fs_error_set(err, FS_ERR_NOMEM, "rig: out of memory");
	s->o = *o;
	s->fd = -1;
	s->rng = o->seed ? o->seed : 1;
	if (!fs_udp_parse_addr(o->listen, strlen(o->listen), &s->local)) {
		free(s);
		return fs_error_set(err, FS_ERR_INPUT, "--listen %s: expected a numeric "
				    "IPv4 HOST:PORT (e.g. 127.0.0.1:9750)", o->listen);
	}
	socklen_t len = sizeof s->local;
	s->fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
	if (s->fd < 0 || bind(s->fd, (struct sockaddr *)&s->local, sizeof s->local) ||
	    getsockname(s->fd, (struct sockaddr *)&s->local, &len)) {
		fs_status st = fs_error_set(err, FS_ERR_IO, "--listen %s: %s", o->listen,
					    strerror(errno));
		if (s->fd >= 0)
			close(s->fd);
		free(s);
		return st;
	}
	*out = s;
	return FS_OK;
}

void fs_rigsrv_local(const fs_rigsrv *s, char *buf, size_t n)
{
	char ip[INET_ADDRSTRLEN] = "?";
	inet_ntop(AF_INET, &s->local.sin_addr, ip, sizeof ip);
	snprintf(buf, n, "%s:%u", ip, (unsigned)ntohs(s->local.sin_port));
}

static void raw_send(fs_rigsrv *s, const uint8_t *buf, size_t n)
{
	if (s->have_peer)
		sendto(s->fd, buf, n, MSG_DONTWAIT | MSG_NOSIGNAL,
		       (const struct sockaddr *)&s->peer, sizeof s->peer);
}

static void send_msg(fs_rigsrv *s, fs_msg *m)
{
	uint8_t buf[FS_PROTO_MAX];
	m->t_ns = (uint64_t)fs_rt_now_ns();
	size_t n = fs_proto_encode(m, buf, sizeof buf);
	raw_send(s, buf, n);
}

static void send_fault(fs_rigsrv *s, uint32_t code, const char *text)
{
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_FAULT;
	m.seq = ++s->ctl_seq;
	m.u.fault.code = code;
	snprintf(m.u.fault.text, sizeof m.u.fault.text, "%.47s", text);
	send_msg(s, &m);
}

/* A SAMPLE datagram through the random faults (tf: its firing time). */
static void inject_send(fs_rigsrv *s, uint8_t *buf, size_t n, double t_rig, double tf)
{
	uint64_t seq = s->seq;
	if (at(s->o.drop_run_at_s, tf) && s->run_dropped < s->o.drop_run) {
		s->run_dropped++;
		s->r.dropped++;
		logf_(s, "%.6f %llu drop (run %ld of %ld)\n", t_rig, (unsigned long long)seq,
		      s->run_dropped, s->o.drop_run);
		return;
	}
	if (s->o.drop_p > 0 && uniform(s) < s->o.drop_p) {
		s->r.dropped++;
		logf_(s, "%.6f %llu drop\n", t_rig, (unsigned long long)seq);
		return;
	}
	if (s->o.corrupt_p > 0 && uniform(s) < s->o.corrupt_p) {
		size_t byte = (size_t)(uniform(s) * (double)n);
		int bit = (int)(uniform(s) * 8);
		buf[byte] ^= (uint8_t)(1u << bit);
		s->r.corrupted++;
		logf_(s, "%.6f %llu corrupt byte %zu bit %d\n", t_rig,
		      (unsigned long long)seq, byte, bit);
	}
	int copies = 1;
	if (s->o.duplicate_p > 0 && uniform(s) < s->o.duplicate_p) {
		copies = 2;
		s->r.duplicated++;
		logf_(s, "%.6f %llu duplicate\n", t_rig, (unsigned long long)seq);
	}
	if (!s->held && s->o.reorder_p > 0 && uniform(s) < s->o.reorder_p) {
		s->held = true;
		s->held_len = n;
		memcpy(s->held_buf, buf, n);
		s->r.reordered++;
		logf_(s, "%.6f %llu reorder (sent after the next)\n", t_rig,
		      (unsigned long long)seq);
		return; /* a duplicate of a held datagram is not sent twice */
	}
	for (int c = 0; c < copies; c++) {
		if (s->o.delay_us > 0 || s->o.jitter_us > 0) {
			if (s->nq < FS_RIGSRV_QUEUE) {
				pending *p = &s->q[s->nq++];
				double us = s->o.delay_us + s->o.jitter_us * uniform(s);
				p->due_ns = fs_rt_now_ns() + (int64_t)(us * 1e3);
				p->len = n;
				memcpy(p->buf, buf, n);
				s->r.delayed++;
			}
		} else {
			raw_send(s, buf, n);
		}
	}
	if (s->held) {
		raw_send(s, s->held_buf, s->held_len);
		s->held = false;
	}
}

/* The rig's sample: one sim read, the timed faults, the datagram. */
static void produce(fs_rigsrv *s)
{
	double tf = fire_t(s);
	double t_rig = (double)s->nr * s->h;
	if (at(s->o.die_at_s, tf)) {
		s->r.died = true;
		s->r.died_at_s = tf;
		logf_(s, "%.6f %llu die (t = %.6f s)\n", t_rig, (unsigned long long)s->seq, tf);
		snprintf(s->r.end, sizeof s->r.end, "died at firing time %.6f s (--die-at)", tf);
		s->done = true;
		return;
	}
	fs_rig_sample smp;
	memset(&smp, 0, sizeof smp);
	fs_rig_read rr = fs_rig_sim_ops.read(s->sim, &smp);
	s->nr++;
	if (rr == FS_RIG_FAULT) {
		send_fault(s, 1, fs_rig_sim_ops.fault_text(s->sim));
		return;
	}
	if (at(s->o.freeze_at_s, tf) && s->have_last) {
		if (!s->r.frozen)
			logf_(s, "%.6f %llu freeze (t = %.6f s)\n", t_rig,
			      (unsigned long long)s->seq, tf);
		s->r.frozen = true;
		raw_send(s, s->last, s->last_len); /* the same frame, again */
		return;
	}
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_SAMPLE;
	m.seq = ++s->seq;
	fs_msg_sample *o = &m.u.sample;
	o->t_rig_s = smp.t_rig_s;
	o->F = smp.F;
	o->xdd_m = smp.xdd_m;
	o->T_true = smp.T_true;
	o->x_m_true = smp.x_m_true;
	o->x_a = smp.x_a;
	o->flags = (smp.flags & FS_RIG_F_F_CLIPPED ? FS_SMP_F_CLIPPED : 0) |
		   (smp.flags & FS_RIG_F_A_CLIPPED ? FS_SMP_A_CLIPPED : 0) |
		   (s->ignited ? FS_SMP_FIRING : 0);
	if (at(s->o.nan_at_s, tf)) {
		if (!s->r.nan_injected)
			logf_(s, "%.6f %llu nan (t = %.6f s)\n", t_rig,
			      (unsigned long long)m.seq, tf);
		s->r.nan_injected = true;
		o->F = NAN;
	}
	if (at(s->o.spike_at_s, tf) && !s->r.spiked) {
		s->r.spiked = true;
		o->F += s->o.spike_lbf;
		logf_(s, "%.6f %llu spike %+g (t = %.6f s)\n", t_rig,
		      (unsigned long long)m.seq, s->o.spike_lbf, tf);
	}
	int64_t now = fs_rt_now_ns();
	o->cmd_seq = s->cmd_seq;
	o->cmd_t_ns = s->cmd_t_ns;
	int64_t dwell = s->cmd_seq ? now - s->cmd_arrive : 0;
	o->dwell_ns = (uint32_t)(dwell > UINT32_MAX ? UINT32_MAX : dwell < 0 ? 0 : dwell);
	m.t_ns = (uint64_t)now;
	uint8_t buf[FS_PROTO_MAX];
	size_t n = fs_proto_encode(&m, buf, sizeof buf);
	memcpy(s->last, buf, n);
	s->last_len = n;
	s->have_last = true;
	s->r.samples_sent++;
	inject_send(s, buf, n, t_rig, tf);
}

static void end_session(fs_rigsrv *s, const char *why)
{
	if (!s->running)
		return;
	s->running = false;
	fs_rig_sim_ops.stop(s->sim, NULL);
	s->r.sessions++;
	snprintf(s->r.end, sizeof s->r.end, "%s", why);
	logf_(s, "# session %ld ended: %s\n", s->r.sessions, why);
	if (s->r.sessions >= s->o.sessions)
		s->done = true;
}

/* A running session belongs to the computer that said HELLO: anyone
 * else's HELLO is refused with a FAULT to its sender alone, and the
 * session goes on (docs/live-protocol.md, "datagrams from anyone else are
 * ignored"). */
static void refuse_busy(fs_rigsrv *s, const struct sockaddr_in *from)
{
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_FAULT;
	m.seq = ++s->ctl_seq;
	m.u.fault.code = 2;
	char a[INET_ADDRSTRLEN] = "?";
	inet_ntop(AF_INET, &s->peer.sin_addr, a, sizeof a);
	snprintf(m.u.fault.text, sizeof m.u.fault.text, "busy: serving %.20s:%u", a,
		 (unsigned)ntohs(s->peer.sin_port));
	m.t_ns = (uint64_t)fs_rt_now_ns();
	uint8_t buf[FS_PROTO_MAX];
	size_t n = fs_proto_encode(&m, buf, sizeof buf);
	sendto(s->fd, buf, n, MSG_DONTWAIT | MSG_NOSIGNAL, (const struct sockaddr *)from,
	       sizeof *from);
	logf_(s, "# HELLO from another computer refused: %s\n", m.u.fault.text);
}

static void on_hello(fs_rigsrv *s, const fs_msg *m, const struct sockaddr_in *from)
{
	bool same = s->have_peer && from->sin_addr.s_addr == s->peer.sin_addr.s_addr &&
		    from->sin_port == s->peer.sin_port;
	if (s->running && !same) {
		refuse_busy(s, from);
		return;
	}
	s->peer = *from;
	s->have_peer = true;
	if (s->running)
		end_session(s, "a new HELLO");
	if (s->done)
		return;
	if (s->sim)
		fs_rig_sim_ops.close(s->sim);
	s->sim = NULL;
	s->period_ns = m->u.hello.period_ns;
	s->h = (double)s->period_ns * 1e-9;
	fs_rig_params p;
	memset(&p, 0, sizeof p);
	p.cfg = s->o.cfg;
	p.period_s = s->h;
	fs_rig_faults_none(&p.faults);
	fs_error e;
	fs_error_clear(&e);
	if (!(s->period_ns > 0) || fs_rig_sim_ops.open(&s->sim, &p, &e)) {
		send_fault(s, 2, s->period_ns ? e.msg : "HELLO with a period of 0");
		return;
	}
	fs_msg w;
	memset(&w, 0, sizeof w);
	w.type = FS_MSG_WELCOME;
	w.seq = ++s->ctl_seq;
	w.u.welcome.period_ns = s->period_ns;
	w.u.welcome.mode = s->o.lockstep ? FS_MODE_LOCKSTEP : FS_MODE_FREE;
	w.u.welcome.delay_samples = (uint32_t)fs_rig_sim_ops.delay_samples(s->sim);
	snprintf(w.u.welcome.rig, sizeof w.u.welcome.rig, "flightstand rig (sim)");
	send_msg(s, &w);
	logf_(s, "# HELLO: period %llu ns, preset %s; %s\n",
	      (unsigned long long)s->period_ns, m->u.hello.preset,
	      s->o.lockstep ? "lock-step" : "free-running");
}

static void on_start(fs_rigsrv *s, int64_t now)
{
	if (!s->sim || s->running)
		return;
	fs_rig_sim_ops.start(s->sim, NULL);
	s->running = true;
	s->ignited = false;
	s->nr = 0;
	s->n_ign = -1;
	s->seq = s->cmd_seq = s->cmd_t_ns = 0;
	s->have_last = s->held = false;
	s->run_dropped = 0;
	s->nq = 0;
	s->cmd_arrive = now;
	s->next_due = INT64_MAX; /* free-running: the clock starts at the
				    first COMMAND, so no backlog waits for a
				    computer still starting its loop */
	logf_(s, "# START\n");
	if (s->o.lockstep)
		produce(s);
}

static void on_command(fs_rigsrv *s, const fs_msg *m, int64_t now)
{
	if (!s->running)
		return;
	if (m->seq <= s->cmd_seq) {
		s->r.commands_discarded++;
		return;
	}
	s->r.commands++;
	if (s->next_due == INT64_MAX) /* half a period out of phase with the
					 computer, whose cycle just wrote this */
		s->next_due = now + (int64_t)s->period_ns / 2;
	s->cmd_seq = m->seq;
	s->cmd_t_ns = m->t_ns;
	s->cmd_arrive = now;
	if ((m->u.command.flags & FS_CMD_IGNITE) && !s->ignited) {
		fs_rig_sim_ops.ignite(s->sim);
		s->ignited = true;
		s->n_ign = s->nr;
		logf_(s, "# IGNITE at rig sample %ld\n", s->nr);
	}
	fs_rig_sim_ops.write(s->sim, m->u.command.x0_cmd);
	if (s->o.lockstep)
		produce(s);
}

static void handle(fs_rigsrv *s, const uint8_t *buf, size_t n,
		   const struct sockaddr_in *from, int64_t now)
{
	fs_msg m;
	if (fs_proto_decode(buf, n, &m) != FS_PROTO_OK)
		return;
	bool peer = s->have_peer && from->sin_addr.s_addr == s->peer.sin_addr.s_addr &&
		    from->sin_port == s->peer.sin_port;
	if (m.type == FS_MSG_HELLO) {
		s->last_rx = now;
		on_hello(s, &m, from);
		return;
	}
	if (!peer)
		return; /* only the computer that said HELLO */
	s->last_rx = now;
	switch (m.type) {
	case FS_MSG_START: on_start(s, now); break;
	case FS_MSG_COMMAND: on_command(s, &m, now); break;
	case FS_MSG_STOP: end_session(s, "the computer sent STOP"); break;
	case FS_MSG_HEARTBEAT: {
		fs_msg hb;
		memset(&hb, 0, sizeof hb);
		hb.type = FS_MSG_HEARTBEAT;
		hb.seq = ++s->ctl_seq;
		send_msg(s, &hb);
		break;
	}
	default: break;
	}
}

static void flush_queue(fs_rigsrv *s, int64_t now)
{
	for (int i = 0; i < s->nq;) {
		if (s->q[i].due_ns <= now) {
			raw_send(s, s->q[i].buf, s->q[i].len);
			s->q[i] = s->q[--s->nq];
		} else {
			i++;
		}
	}
}

static int64_t next_event(const fs_rigsrv *s, int64_t now)
{
	int64_t t = now + 10000000; /* 10 ms: check the timeouts */
	if (s->running && !s->o.lockstep && s->next_due < t)
		t = s->next_due;
	for (int i = 0; i < s->nq; i++)
		if (s->q[i].due_ns < t)
			t = s->q[i].due_ns;
	return t;
}

/* The injection log through the one safe write (safefile.h): a symbolic
 * link at the path stays and the file it names is replaced, a device or a
 * FIFO is written as it is, never replaced by a regular file. */
static fs_status write_log(const fs_rigsrv *s, fs_error *err)
{
	const char *path = s->o.log_path;
	if (!path)
		return FS_OK;
	fs_safefile *f = NULL;
	fs_status st = fs_safefile_open(path, FS_SAFEFILE_REPLACE, &f, err);
	if (st)
		return st;
	FILE *fp = fs_safefile_stream(f);
	fputs("# flightstand rig injection log: t_rig_s seq kind [detail]\n", fp);
	if (s->log_len)
		fwrite(s->log, 1, s->log_len, fp);
	if (s->log_nomem)
		fputs("# log truncated: out of memory\n", fp);
	return fs_safefile_commit(&f, err);
}

static bool stopped(const fs_rigsrv *s) { return s->o.stop && atomic_load(s->o.stop); }

fs_status fs_rigsrv_run(fs_rigsrv *s, fs_rigsrv_result *r, fs_error *err)
{
	s->last_rx = fs_rt_now_ns();
	int64_t idle_ns = (int64_t)(s->o.idle_timeout_s * 1e9);
	while (!s->done && !stopped(s)) {
		int64_t now = fs_rt_now_ns();
		int64_t t = next_event(s, now) - now;
		struct timespec ts = {t > 0 ? t / 1000000000 : 0, t > 0 ? t % 1000000000 : 0};
		struct pollfd pfd = {s->fd, POLLIN, 0};
		if (ppoll(&pfd, 1, &ts, NULL) < 0 && errno != EINTR)
			return fs_error_set(err, FS_ERR_IO, "rig: poll: %s", strerror(errno));
		for (int i = 0; i < 256 && !s->done; i++) {
			uint8_t buf[FS_PROTO_MAX + 1];
			struct sockaddr_in from;
			socklen_t fl = sizeof from;
			ssize_t n = recvfrom(s->fd, buf, sizeof buf, MSG_DONTWAIT,
					     (struct sockaddr *)&from, &fl);
			if (n < 0)
				break;
			handle(s, buf, (size_t)n, &from, fs_rt_now_ns());
		}
		now = fs_rt_now_ns();
		while (s->running && !s->o.lockstep && !s->done && now >= s->next_due) {
			produce(s);
			s->next_due += (int64_t)s->period_ns;
			if (now - s->next_due > FS_RIGSRV_RESYNC * (int64_t)s->period_ns)
				s->next_due = now;
		}
		flush_queue(s, now);
		if (!s->done && now - s->last_rx > idle_ns) {
			s->r.timed_out = true;
			if (s->running)
				end_session(s, "no datagram from the computer within the idle timeout");
			else
				snprintf(s->r.end, sizeof s->r.end, "no computer within the idle timeout");
			s->done = true;
		}
	}
	if (stopped(s) && !s->done)
		snprintf(s->r.end, sizeof s->r.end, "stopped by the operator");
	*r = s->r;
	return write_log(s, err);
}

void fs_rigsrv_free(fs_rigsrv **sp)
{
	fs_rigsrv *s = *sp;
	if (!s)
		return;
	if (s->sim)
		fs_rig_sim_ops.close(s->sim);
	if (s->fd >= 0)
		close(s->fd);
	free(s->log);
	free(s);
	*sp = NULL;
}
