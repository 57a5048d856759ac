/*
 * test_udp.c - the rig wire protocol (proto.h, docs/live-protocol.md) and
 * the udp backend (rig_udp.h) against a scripted rig on loopback.
 *
 * References: the CRC-32 check value 0xCBF43926 of "123456789" (the CRC
 * catalogue's CRC-32/ISO-HDLC, which zlib's crc32 is); a COMMAND datagram
 * whose 44 bytes were computed independently with Python's struct and
 * zlib.crc32 from the layout of docs/live-protocol.md.  The scripted rig
 * sends exactly the anomalies of the protocol's table (duplicate,
 * reordered, late, corrupted, malformed, lost) and the test checks each
 * counter and what read returns.  Only 127.0.0.0/8 is used.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <arpa/inet.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#include "model/preset.h"
#include "live/proto.h"
#include "live/rig.h"
#include "live/rig_udp.h"
#include "live/rt.h"
#include "test-config.h"
#include "test-util.h"

static void test_crc_reference(void **state)
{
	(void)state;
	const char *s = "123456789";
	assert_int_equal(crc32(crc32(0L, Z_NULL, 0), (const Bytef *)s, 9), 0xCBF43926u);
}

static void test_command_golden(void **state)
{
	(void)state;
	static const uint8_t want[44] = {
		0x46, 0x53, 0x54, 0x44, 0x02, 0x06, 0x00, 0x10, 0x00, 0x00, 0x00,
		0x00, 0x00, 0x00, 0x00, 0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06,
		0x07, 0x08, 0x3f, 0xe0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
		0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x66, 0xe3, 0xc2, 0x63};
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_COMMAND;
	m.seq = 1;
	m.t_ns = 0x0102030405060708ull;
	m.u.command.x0_cmd = 0.5;
	m.u.command.flags = FS_CMD_IGNITE;
	uint8_t buf[FS_PROTO_MAX];
	assert_int_equal(fs_proto_encode(&m, buf, sizeof buf), 44);
	assert_memory_equal(buf, want, 44);
	fs_msg d;
	assert_int_equal(fs_proto_decode(want, 44, &d), FS_PROTO_OK);
	assert_int_equal(d.type, FS_MSG_COMMAND);
	assert_int_equal(d.seq, 1);
	assert_true(d.t_ns == 0x0102030405060708ull);
	assert_true(d.u.command.x0_cmd == 0.5);
	assert_int_equal(d.u.command.flags, FS_CMD_IGNITE);
	assert_int_equal(fs_proto_encode(&m, buf, 43), 0); /* too small */
}

static fs_msg sample_msg(uint64_t seq, double F)
{
	fs_msg m;
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_SAMPLE;
	m.seq = seq;
	m.t_ns = 12345;
	m.u.sample.t_rig_s = (double)seq * 5e-5;
	m.u.sample.F = F;
	m.u.sample.xdd_m = -1.25e3;
	m.u.sample.T_true = NAN;
	m.u.sample.x_m_true = 0.1 + 0.2; /* not a short binary fraction */
	m.u.sample.cmd_seq = seq - 1;
	m.u.sample.cmd_t_ns = 999;
	m.u.sample.dwell_ns = 4321;
	m.u.sample.flags = FS_SMP_FIRING | FS_SMP_A_CLIPPED;
	m.u.sample.x_a = -0.1 - 0.2;
	return m;
}

/* Every type survives encode/decode exactly (doubles bit for bit, NaN
 * stays NaN); the sizes are the table's; 100 bytes per sample. */
static void test_round_trip(void **state)
{
	(void)state;
	uint8_t buf[FS_PROTO_MAX];
	fs_msg m = sample_msg(7, 2800.123456789), d;
	size_t n = fs_proto_encode(&m, buf, sizeof buf);
	assert_int_equal(n, 100);
	assert_int_equal(fs_proto_decode(buf, n, &d), FS_PROTO_OK);
	assert_memory_equal(&d.u.sample.F, &m.u.sample.F, sizeof(double));
	assert_memory_equal(&d.u.sample.x_m_true, &m.u.sample.x_m_true, sizeof(double));
	assert_true(isnan(d.u.sample.T_true));
	assert_memory_equal(&d.u.sample.x_a, &m.u.sample.x_a, sizeof(double));
	assert_true(d.u.sample.cmd_seq == 6 && d.u.sample.cmd_t_ns == 999 &&
		    d.u.sample.dwell_ns == 4321);
	assert_int_equal(d.u.sample.flags, FS_SMP_FIRING | FS_SMP_A_CLIPPED);
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_WELCOME;
	m.u.welcome.period_ns = 50000;
	m.u.welcome.mode = FS_MODE_LOCKSTEP;
	m.u.welcome.delay_samples = 3;
	strcpy(m.u.welcome.rig, "a rig");
	n = fs_proto_encode(&m, buf, sizeof buf);
	assert_int_equal(n, 24 + 16 + 48 + 4);
	assert_int_equal(fs_proto_decode(buf, n, &d), FS_PROTO_OK);
	assert_true(d.u.welcome.period_ns == 50000 && d.u.welcome.mode == 1 &&
		    d.u.welcome.delay_samples == 3);
	assert_string_equal(d.u.welcome.rig, "a rig");
	int types[] = {FS_MSG_HELLO, FS_MSG_START, FS_MSG_STOP, FS_MSG_HEARTBEAT, FS_MSG_FAULT};
	for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
		memset(&m, 0, sizeof m);
		m.type = (fs_msg_type)types[i];
		m.seq = 3;
		n = fs_proto_encode(&m, buf, sizeof buf);
		assert_int_equal(n, 28 + (size_t)fs_proto_payload_len(types[i]));
		assert_int_equal(fs_proto_decode(buf, n, &d), FS_PROTO_OK);
		assert_int_equal(d.type, types[i]);
	}
}

/* Each refusal of the decoder, and every single-bit error of a sample
 * datagram refused (a CRC-32 detects all of them). */
static void test_decode_refusals(void **state)
{
	(void)state;
	uint8_t buf[FS_PROTO_MAX], bad[FS_PROTO_MAX];
	fs_msg m = sample_msg(9, 1.0), d;
	size_t n = fs_proto_encode(&m, buf, sizeof buf);
	assert_int_equal(fs_proto_decode(buf, 27, &d), FS_PROTO_SHORT);
	memcpy(bad, buf, n);
	bad[0] ^= 1;
	assert_int_equal(fs_proto_decode(bad, n, &d), FS_PROTO_BAD_MAGIC);
	memcpy(bad, buf, n);
	bad[4] = 1; /* version 1: the SAMPLE without x_a */
	assert_int_equal(fs_proto_decode(bad, n, &d), FS_PROTO_BAD_VERSION);
	memcpy(bad, buf, n);
	bad[5] = 99;
	assert_int_equal(fs_proto_decode(bad, n, &d), FS_PROTO_BAD_TYPE);
	assert_int_equal(fs_proto_decode(buf, n - 1, &d), FS_PROTO_BAD_LENGTH);
	memcpy(bad, buf, n);
	bad[40] ^= 0x10; /* inside F */
	assert_int_equal(fs_proto_decode(bad, n, &d), FS_PROTO_BAD_CRC);
	for (size_t bit = 0; bit < 8 * n; bit++) {
		memcpy(bad, buf, n);
		bad[bit / 8] ^= (uint8_t)(1u << (bit % 8));
		assert_int_not_equal(fs_proto_decode(bad, n, &d), FS_PROTO_OK);
	}
	assert_string_equal(fs_proto_result_text(FS_PROTO_BAD_CRC), "CRC-32 mismatch");
	assert_string_equal(fs_proto_type_name(FS_MSG_SAMPLE), "sample");
}

/* ------------------------------------------- the backend against a script */

typedef struct {
	int fd;                  /* the scripted rig's socket               */
	struct sockaddr_in peer; /* the backend's, from its HELLO          */
	uint32_t mode;
	uint64_t hello_period;
	char preset[FS_PROTO_NAME];
} script;

static void *answer_hello(void *arg)
{
	script *s = arg;
	for (int i = 0; i < 200; i++) { /* at most 2 s */
		struct pollfd p = {s->fd, POLLIN, 0};
		if (poll(&p, 1, 10) <= 0)
			continue;
		uint8_t buf[FS_PROTO_MAX];
		socklen_t len = sizeof s->peer;
		ssize_t n = recvfrom(s->fd, buf, sizeof buf, 0, (struct sockaddr *)&s->peer, &len);
		fs_msg m;
		if (n < 0 || fs_proto_decode(buf, (size_t)n, &m) || m.type != FS_MSG_HELLO)
			continue;
		s->hello_period = m.u.hello.period_ns;
		memcpy(s->preset, m.u.hello.preset, sizeof s->preset);
		fs_msg w;
		memset(&w, 0, sizeof w);
		w.type = FS_MSG_WELCOME;
		w.u.welcome.period_ns = m.u.hello.period_ns;
		w.u.welcome.mode = s->mode;
		w.u.welcome.delay_samples = 2;
		n = (ssize_t)fs_proto_encode(&w, buf, sizeof buf);
		sendto(s->fd, buf, (size_t)n, 0, (struct sockaddr *)&s->peer, sizeof s->peer);
		break;
	}
	return NULL;
}

static void send_raw(script *s, const uint8_t *buf, size_t n)
{
	assert_int_equal(sendto(s->fd, buf, n, 0, (struct sockaddr *)&s->peer,
				sizeof s->peer), (ssize_t)n);
}

static void send_sample(script *s, uint64_t seq, double F)
{
	uint8_t buf[FS_PROTO_MAX];
	fs_msg m = sample_msg(seq, F);
	m.u.sample.flags = 0;
	send_raw(s, buf, fs_proto_encode(&m, buf, sizeof buf));
}

/* Lets loopback deliver what was sent (bounded). */
static void settle(void)
{
	struct timespec ts = {0, 2000000};
	nanosleep(&ts, NULL);
}

static fs_config cfg;

/* Opens the backend at spec against a scripted rig of that mode. */
static void *open_against(script *s, uint32_t mode, const char *opts)
{
	memset(s, 0, sizeof *s);
	s->mode = mode;
	s->fd = socket(AF_INET, SOCK_DGRAM, 0);
	struct sockaddr_in a;
	memset(&a, 0, sizeof a);
	a.sin_family = AF_INET;
	a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
	assert_int_equal(bind(s->fd, (struct sockaddr *)&a, sizeof a), 0);
	socklen_t len = sizeof a;
	getsockname(s->fd, (struct sockaddr *)&a, &len);
	char spec[128];
	snprintf(spec, sizeof spec, "127.0.0.1:%u%s", (unsigned)ntohs(a.sin_port), opts);
	pthread_t th;
	assert_int_equal(pthread_create(&th, NULL, answer_hello, s), 0);
	fs_rig_params p;
	memset(&p, 0, sizeof p);
	p.cfg = &cfg;
	p.period_s = 5e-5;
	p.path = spec;
	void *rig = NULL;
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_rig_udp_ops.open(&rig, &p, &err);
	pthread_join(th, NULL);
	if (st)
		print_error("%s\n", err.msg);
	assert_int_equal(st, FS_OK);
	assert_true(s->hello_period == 50000);
	/* the HELLO carries the preset's name, or a longer path's last
	   FS_PROTO_NAME - 4 bytes after "..." (a checkout's absolute path may
	   be longer than the field): the file's name survives */
	size_t plen = strlen(cfg.path);
	if (plen < FS_PROTO_NAME)
		assert_string_equal(s->preset, cfg.path);
	else
		assert_true(!strncmp(s->preset, "...", 3) &&
			    !strcmp(s->preset + 3, cfg.path + plen - (FS_PROTO_NAME - 4)));
	assert_int_equal(fs_rig_udp_ops.start(rig, &err), FS_OK);
	return rig;
}

static void close_against(script *s, void *rig)
{
	fs_rig_udp_ops.close(rig);
	close(s->fd);
}

/* The anomaly table of docs/live-protocol.md, one scripted case each. */
static void test_backend_anomalies(void **state)
{
	(void)state;
	script s;
	void *rig = open_against(&s, FS_MODE_FREE, "");
	assert_false(fs_rig_udp_ops.is_lockstep(rig));
	assert_int_equal(fs_rig_udp_ops.delay_samples(rig), 2);
	char local[64];
	fs_rig_udp_local(rig, local, sizeof local);
	assert_int_equal(strncmp(local, "127.0.0.1:", 10), 0); /* loopback by default */
	fs_rig_sample smp;
	fs_rig_udp_stats st;
	/* nothing yet: NONE, at once */
	int64_t t0 = fs_rt_now_ns();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NONE);
	assert_true(fs_rt_now_ns() - t0 < 1000000000);
	send_sample(&s, 1, 10.0);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NEW);
	assert_true(smp.seq == 1 && smp.F == 10.0 && smp.xdd_m == -1.25e3);
	/* a duplicate: discarded, NONE */
	send_sample(&s, 1, 10.0);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NONE);
	/* 3 then 2: 3 used, 2 reordered (not lost: it came) */
	send_sample(&s, 3, 30.0);
	send_sample(&s, 2, 20.0);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NEW);
	assert_true(smp.seq == 3 && smp.F == 30.0);
	/* 4 and 5 in one cycle: 5 used, 4 late */
	send_sample(&s, 4, 40.0);
	send_sample(&s, 5, 50.0);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NEW);
	assert_true(smp.seq == 5 && smp.F == 50.0);
	/* a corrupted 6 (CRC) and a truncated 6 (length): NONE */
	uint8_t buf[FS_PROTO_MAX];
	fs_msg m = sample_msg(6, 60.0);
	size_t n = fs_proto_encode(&m, buf, sizeof buf);
	buf[30] ^= 4;
	send_raw(&s, buf, n);
	send_raw(&s, buf, 40);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NONE);
	/* 9 after 5: 6, 7, 8 lost */
	send_sample(&s, 9, 90.0);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NEW);
	fs_rig_udp_get_stats(rig, &st);
	assert_int_equal(st.duplicate, 1);
	assert_int_equal(st.reordered, 1);
	assert_int_equal(st.late, 1);
	assert_int_equal(st.corrupt, 1);
	assert_int_equal(st.malformed, 1);
	assert_int_equal(st.lost, 3);
	assert_int_equal(st.used, 4);
	/* a FAULT: the read says so, with the rig's text */
	memset(&m, 0, sizeof m);
	m.type = FS_MSG_FAULT;
	m.u.fault.code = 7;
	strcpy(m.u.fault.text, "servo valve feedback lost");
	send_raw(&s, buf, fs_proto_encode(&m, buf, sizeof buf));
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_FAULT);
	assert_non_null(strstr(fs_rig_udp_ops.fault_text(rig), "servo valve feedback lost"));
	close_against(&s, rig);
}

/* Numbers from a hostile rig with valid CRCs: an echoed command time of
 * 2^63 and more (the round trip is not computed: no signed overflow, which
 * the sanitizer build would report), and a sample numbered 0 (samples count
 * from 1: malformed), after which the lost count is still exact and never
 * wraps below zero. */
static void test_backend_hostile_numbers(void **state)
{
	(void)state;
	script s;
	void *rig = open_against(&s, FS_MODE_FREE, "");
	fs_rig_sample smp;
	fs_rig_udp_stats st;
	uint8_t buf[FS_PROTO_MAX];
	const uint64_t huge[3] = {UINT64_C(1) << 63, UINT64_MAX, (UINT64_C(1) << 63) - 1};
	for (int i = 0; i < 3; i++) {
		fs_msg m = sample_msg((uint64_t)i + 1, 1.0);
		m.u.sample.flags = 0;
		m.u.sample.cmd_seq = 1;
		m.u.sample.cmd_t_ns = huge[i];
		m.u.sample.dwell_ns = UINT32_MAX;
		send_raw(&s, buf, fs_proto_encode(&m, buf, sizeof buf));
		settle();
		assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NEW);
	}
	send_sample(&s, 0, 0.0);
	settle();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NONE);
	fs_rig_udp_get_stats(rig, &st);
	assert_int_equal(st.malformed, 1);
	assert_int_equal(st.lost, 0);
	assert_int_equal(st.used, 3);
	assert_int_equal(st.rtt_n, 0); /* no round trip from a time in the future */
	close_against(&s, rig);
}

/* Commands: one per write, sequence numbers from 1, IGNITE repeated until
 * a sample says FIRING. */
static void test_backend_commands(void **state)
{
	(void)state;
	script s;
	void *rig = open_against(&s, FS_MODE_FREE, "");
	uint8_t buf[FS_PROTO_MAX];
	fs_msg m;
	/* START first */
	assert_true(recv(s.fd, buf, sizeof buf, 0) > 0);
	assert_int_equal(fs_proto_decode(buf, 28, &m), FS_PROTO_OK);
	assert_int_equal(m.type, FS_MSG_START);
	fs_rig_udp_ops.write(rig, 0.001);
	assert_int_equal(recv(s.fd, buf, sizeof buf, 0), 44);
	assert_int_equal(fs_proto_decode(buf, 44, &m), FS_PROTO_OK);
	assert_true(m.type == FS_MSG_COMMAND && m.seq == 1 && m.u.command.x0_cmd == 0.001);
	assert_int_equal(m.u.command.flags, 0);
	fs_rig_udp_ops.ignite(rig);
	for (uint64_t k = 2; k <= 3; k++) {
		fs_rig_udp_ops.write(rig, 0.0);
		assert_int_equal(recv(s.fd, buf, sizeof buf, 0), 44);
		assert_int_equal(fs_proto_decode(buf, 44, &m), FS_PROTO_OK);
		assert_true(m.seq == k && m.u.command.flags == FS_CMD_IGNITE);
	}
	fs_msg f = sample_msg(1, 0.0); /* FIRING set */
	send_raw(&s, buf, fs_proto_encode(&f, buf, sizeof buf));
	settle();
	fs_rig_sample smp;
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NEW);
	fs_rig_udp_ops.write(rig, 0.0);
	assert_int_equal(recv(s.fd, buf, sizeof buf, 0), 44);
	assert_int_equal(fs_proto_decode(buf, 44, &m), FS_PROTO_OK);
	assert_true(m.seq == 4 && m.u.command.flags == 0);
	close_against(&s, rig);
}

/* A preset path longer than the HELLO's field: its end (the file's name)
 * goes, after "..." (open_against checks the field). */
static void test_hello_long_path(void **state)
{
	(void)state;
	char keep[sizeof cfg.path];
	memcpy(keep, cfg.path, sizeof keep);
	snprintf(cfg.path, sizeof cfg.path, "/a/checkout/whose/path/is/rather/long/presets/%s",
		 "kroeger-ch7-live.yaml");
	script s;
	void *rig = open_against(&s, FS_MODE_FREE, "");
	assert_string_equal(s.preset + strlen(s.preset) - 21, "kroeger-ch7-live.yaml");
	close_against(&s, rig);
	memcpy(cfg.path, keep, sizeof keep);
}

/* Lock-step: a read with no answer waits at most wait_us, then NONE; the
 * backend says it is in lock-step; --bind moves the local address (to
 * another loopback address). */
static void test_backend_lockstep_bind(void **state)
{
	(void)state;
	script s;
	void *rig = open_against(&s, FS_MODE_LOCKSTEP, ",bind=127.0.0.2,wait_us=3000");
	assert_true(fs_rig_udp_ops.is_lockstep(rig));
	char local[64];
	fs_rig_udp_local(rig, local, sizeof local);
	assert_int_equal(strncmp(local, "127.0.0.2:", 10), 0);
	fs_rig_sample smp;
	int64_t t0 = fs_rt_now_ns();
	assert_int_equal(fs_rig_udp_ops.read(rig, &smp), FS_RIG_NONE);
	int64_t waited = fs_rt_now_ns() - t0;
	assert_true(waited >= 3000000);
	assert_true(waited < 2000000000); /* bounded (generous for a loaded machine) */
	close_against(&s, rig);
}

static void test_bad_specs(void **state)
{
	(void)state;
	const char *bad[] = {"", "127.0.0.1", "127.0.0.1:0", "example.com:9750",
			     "127.0.0.1:70000", "127.0.0.1:9750,bind=nowhere",
			     "127.0.0.1:9750,wait_us=-1", "127.0.0.1:9750,speed=1"};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		fs_rig_params p;
		memset(&p, 0, sizeof p);
		p.cfg = &cfg;
		p.period_s = 5e-5;
		p.path = bad[i];
		void *rig = NULL;
		fs_error err;
		fs_error_clear(&err);
		assert_int_equal(fs_rig_udp_ops.open(&rig, &p, &err), FS_ERR_INPUT);
		assert_null(rig);
		assert_true(err.msg[0] != '\0');
	}
}

static int setup(void **state)
{
	(void)state;
	return fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7-live.yaml"), &cfg);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_crc_reference),
		cmocka_unit_test(test_command_golden),
		cmocka_unit_test(test_round_trip),
		cmocka_unit_test(test_decode_refusals),
		cmocka_unit_test(test_backend_anomalies),
		cmocka_unit_test(test_backend_hostile_numbers),
		cmocka_unit_test(test_backend_commands),
		cmocka_unit_test(test_backend_lockstep_bind),
		cmocka_unit_test(test_hello_long_path),
		cmocka_unit_test(test_bad_specs),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
