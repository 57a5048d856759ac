/*
 * test_live.c - live mode (docs/live.md): the ring, the log's CRC and blocks,
 * the interlocks, the documented live: defaults, and end-to-end sessions
 * on the sim rig (free-running, so that they are deterministic and do not
 * depend on this machine's timing): agreement with the offline run, the
 * critical sample period, every interlock provoked, the replay of a log
 * bit for bit and the refusal to arm; the session handle's steps (the
 * fire gate, disarming, misuse).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "live/identify.h"
#include "live/interlock.h"
#include "live/live.h"
#include "live/livelog.h"
#include "base/sha256.h"
#include "model/preset.h"
#include "live/ring.h"
#include "sim/run.h"
#include "analysis/standloop.h"
#include "test-config.h"
#include "test-util.h"

static fs_config cfg; /* presets/kroeger-ch7.yaml */

static int setup(void **state)
{
	(void)state;
	int rc = fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7.yaml"), &cfg);
	/* the sessions here are the held computer's (its rate table, its
	   critical period); the model computer's are in test_computer.c */
	cfg.live.computer = FS_LIVE_COMPUTER_HELD;
	return rc;
}

/* --------------------------------------------------------------- CRC */

/* The CRC-32 check value of the CRC catalogue (and zlib's crc32): the
 * nine ASCII digits give 0xCBF43926. */
static void crc32_check_value(void **state)
{
	(void)state;
	assert_int_equal(fs_crc32("123456789", 9), 0xCBF43926u);
	assert_int_equal(fs_crc32("", 0), 0);
}

/* -------------------------------------------------------------- ring */

static void ring_basics(void **state)
{
	(void)state;
	fs_ring *r;
	assert_int_equal(fs_ring_create(sizeof(int), 5, &r, NULL), FS_OK);
	assert_int_equal(fs_ring_capacity(r), 8);
	int v;
	assert_false(fs_ring_pop(r, &v));
	for (int i = 0; i < 8; i++)
		assert_true(fs_ring_push(r, &i));
	assert_false(fs_ring_push(r, &v)); /* full: refused, not overwritten */
	for (int i = 0; i < 8; i++) {
		assert_true(fs_ring_pop(r, &v));
		assert_int_equal(v, i);
	}
	assert_int_equal(fs_ring_count(r), 0);
	fs_ring_free(&r);
	assert_null(r);
}

typedef struct { fs_ring *r; long n; } ring_job;

static void *producer(void *arg)
{
	ring_job *j = arg;
	for (long i = 0; i < j->n; i++)
		while (!fs_ring_push(j->r, &i))
			;
	return NULL;
}

/* One producer, one consumer on two threads: every record arrives, in
 * order, none twice. */
static void ring_two_threads(void **state)
{
	(void)state;
	ring_job j = {NULL, 2000000};
	assert_int_equal(fs_ring_create(sizeof(long), 1024, &j.r, NULL), FS_OK);
	pthread_t th;
	pthread_create(&th, NULL, producer, &j);
	long want = 0, v;
	while (want < j.n)
		if (fs_ring_pop(j.r, &v)) {
			if (v != want)
				fail_msg("record %ld arrived as %ld", want, v);
			want++;
		}
	pthread_join(th, NULL);
	assert_false(fs_ring_pop(j.r, &v));
	fs_ring_free(&j.r);
}

/* ------------------------------------------------------- live: defaults */

/* The documented defaults of the live: section (config.h, docs/live.md). */
static void live_defaults(void **state)
{
	(void)state;
	fs_config c;
	fs_config_init(&c);
	const fs_live_spec *l = &c.live;
	assert_true(l->rate_hz == 20000 && l->duration_s == 0 && l->warmup_s == 0.05);
	assert_true(l->stroke == 0.25 && l->rate_limit == 10 && l->hold == 0);
	assert_true(l->force_limit == 6000 && l->load_cell_rating == 10000);
	assert_true(l->accel_limit == 50000 && l->stale_periods == 4);
	assert_true(l->overrun_policy == FS_OVERRUN_TRIP && l->overrun_limit == 3);
	assert_true(l->tare_max_force == 100 && l->tare_max_accel == 500);
	assert_true(l->adc_bits == 16 && l->force_range == 10000 && l->accel_range == 50000);
	assert_true(l->delay_samples == 0 && l->spin_us == 0 && l->cpu == -1);
	assert_true(l->priority == 80 && l->ring_samples == 131072);
}

static void live_preset_section(void **state)
{
	(void)state;
	fs_config c;
	fs_error err;
	assert_int_equal(fs_preset_load(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7-live.yaml"),
					&c, &err), FS_OK);
	assert_true(c.live.rate_hz == 20000 && c.live.overrun_policy == FS_OVERRUN_TRIP);
	assert_int_equal(fs_preset_set(&c, "live.overrun_policy=tolerate", &err), FS_OK);
	assert_int_equal(c.live.overrun_policy, FS_OVERRUN_TOLERATE);
	assert_int_equal(fs_preset_set(&c, "live.cpu=-1", &err), FS_OK);
	assert_int_not_equal(fs_preset_set(&c, "live.stale_periods=0", &err), FS_OK);
	assert_non_null(strstr(err.msg, "live.stale_periods"));
	assert_int_not_equal(fs_preset_set(&c, "live.bogus=1", &err), FS_OK);
	assert_non_null(strstr(err.msg, "live.rate"));
	c.live.hold = 0.3; /* outside the stroke */
	assert_int_not_equal(fs_config_validate(&c, &err), FS_OK);
	assert_non_null(strstr(err.msg, "live.hold"));
}

/* --------------------------------------------------------- interlocks */

static void interlock_ramp_never_steps(void **state)
{
	(void)state;
	fs_live_spec l = cfg.live;
	double h = 1.0 / 20000;
	fs_ilock il;
	fs_ilock_init(&il, &l, h);
	il.state = FS_LIVE_FIRING;
	assert_int_equal(fs_ilock_check_command(&il, 0.0004), FS_TRIP_NONE);
	double prev = il.cmd;
	/* climb at the rate limit to 0.1 in, then trip */
	for (int i = 0; i < 200; i++) {
		double x = fmin(0.1, prev + 0.9 * il.step_max);
		assert_int_equal(fs_ilock_check_command(&il, x), FS_TRIP_NONE);
		prev = fs_ilock_command(&il, x);
	}
	assert_true(fs_ilock_trip(&il, FS_TRIP_FORCE, 200));
	assert_false(fs_ilock_trip(&il, FS_TRIP_STALE, 201)); /* the first trip stays */
	assert_int_equal(il.trip, FS_TRIP_FORCE);
	int steps = 0;
	double from = prev;
	while (il.state != FS_LIVE_SAFE && steps < 100000) {
		double c = fs_ilock_command(&il, 1.0 /* ignored while tripped */);
		assert_true(fabs(c - prev) <= il.step_max);
		prev = c;
		steps++;
	}
	assert_int_equal(il.state, FS_LIVE_SAFE);
	assert_true(prev == l.hold);
	/* at 10 in/s from where it was: that distance over rate x period, and
	   the last partial step */
	int want = (int)ceil(from / il.ramp_step);
	assert_in_range(steps, want, want + 1);
	assert_true(from > 0.08);
}

static void interlock_each_check(void **state)
{
	(void)state;
	fs_ilock il;
	fs_ilock_init(&il, &cfg.live, 1e-4);
	il.state = FS_LIVE_FIRING;
	fs_rig_sample s = {.seq = 1};
	bool fresh;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, 10, 10, &fresh), FS_TRIP_NONE);
	assert_true(fresh);
	s.seq = 2;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, NAN, 0, &fresh), FS_TRIP_NONFINITE);
	s.seq = 3;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, 0, INFINITY, &fresh), FS_TRIP_NONFINITE);
	s.seq = 4;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, 6001, 0, &fresh), FS_TRIP_FORCE);
	s.seq = 5;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, 0, 60000, &fresh), FS_TRIP_RANGE);
	s.seq = 6;
	s.flags = FS_RIG_F_F_CLIPPED;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, 0, 0, &fresh), FS_TRIP_RANGE);
	s.flags = 0;
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_FAULT, &s, 0, 0, &fresh), FS_TRIP_RIG_FAULT);
	/* the same sequence number: stale after stale_periods (4) periods */
	for (int i = 1; i < 4; i++)
		assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NEW, &s, 0, 0, &fresh), FS_TRIP_NONE);
	assert_int_equal(fs_ilock_check_input(&il, FS_RIG_NONE, &s, 0, 0, &fresh), FS_TRIP_STALE);
	assert_int_equal(fs_ilock_check_command(&il, 0.26), FS_TRIP_STROKE);
	assert_int_equal(fs_ilock_check_command(&il, NAN), FS_TRIP_STROKE);
	assert_int_equal(fs_ilock_check_command(&il, 0.0011), FS_TRIP_RATE); /* > 10 in/s x 1e-4 s */
	assert_int_equal(fs_ilock_check_timing(&il, true), FS_TRIP_NONE);
	assert_int_equal(fs_ilock_check_timing(&il, true), FS_TRIP_NONE);
	assert_int_equal(fs_ilock_check_timing(&il, true), FS_TRIP_OVERRUN);
	il.overrun_policy = FS_OVERRUN_TOLERATE;
	assert_int_equal(fs_ilock_check_timing(&il, true), FS_TRIP_NONE);
	/* idle: trips are ignored (arming refuses instead) */
	fs_ilock_init(&il, &cfg.live, 1e-4);
	assert_false(fs_ilock_trip(&il, FS_TRIP_FORCE, 0));
	assert_string_equal(fs_trip_name(FS_TRIP_STALE), "stale");
	assert_int_equal(fs_trip_parse("overrun"), FS_TRIP_OVERRUN);
}

/* ------------------------------------------------------------ the log */

static const char *tmp_path(const char *name)
{
	static char buf[4][256];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/fs-test-live-%ld-%s",
		 getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", (long)getpid(), name);
	return buf[k];
}

/* SHA-256 against FIPS 180-4's examples (the one-block "abc", the
 * two-block 448-bit message) and the empty string's digest. */
static void sha256_vectors(void **state)
{
	(void)state;
	char h[65];
	fs_sha256_hex("abc", 3, h);
	assert_string_equal(h, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
	fs_sha256_hex(m, strlen(m), h);
	assert_string_equal(h, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
	fs_sha256_hex("", 0, h);
	assert_string_equal(h, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

static void log_roundtrip_and_damage(void **state)
{
	(void)state;
	const char *path = tmp_path("rt.log");
	fs_ring *ring;
	assert_int_equal(fs_ring_create(sizeof(fs_live_rec), 4096, &ring, NULL), FS_OK);
	fs_log_info info = {.magic = "FSLIVE1", .rate_hz = 1000, .period_s = 1e-3};
	fs_log_writer *w;
	fs_error err;
	assert_int_equal(fs_log_writer_start(path, ring, &info, NULL, NULL, NULL, &w, &err), FS_OK);
	const int n = 1000;
	for (int i = 0; i < n; i++) {
		fs_live_rec r = {.cycle = (uint64_t)i, .F = i * 1.5, .x0_cmd = i * 1e-6};
		while (!fs_ring_push(ring, &r))
			;
	}
	fs_log_end end = {.cycles = (uint64_t)n};
	assert_int_equal(fs_log_writer_finish(&w, &end, &err), FS_OK);
	fs_ring_free(&ring);
	fs_log l;
	assert_int_equal(fs_log_read(path, &l, &err), FS_OK);
	assert_false(l.damaged);
	assert_true(l.has_end);
	assert_int_equal(l.n_rec, n);
	for (int i = 0; i < n; i++)
		assert_true(l.rec[i].cycle == (uint64_t)i && l.rec[i].F == i * 1.5);
	uint64_t size = l.file_bytes;
	fs_log_clear(&l);

	/* cut in the middle of the last record block: the blocks before it
	   stay good, the rest is reported as the damaged tail */
	assert_int_equal(truncate(path, (off_t)(size - sizeof(fs_log_end) - 32 - 500)), 0);
	assert_int_equal(fs_log_read(path, &l, &err), FS_OK);
	assert_true(l.damaged);
	assert_false(l.has_end);
	assert_non_null(strstr(l.damage, "cut short"));
	assert_true(l.n_rec > 0 && l.n_rec < (size_t)n && l.n_rec % FS_LOG_BLOCK_RECORDS == 0);
	for (size_t i = 0; i < l.n_rec; i++)
		assert_true(l.rec[i].cycle == i && l.rec[i].F == (double)i * 1.5);
	size_t cut_rec = l.n_rec;
	assert_int_equal(l.n_gaps, 1); /* the tail */
	fs_log_clear(&l);

	/* one flipped byte in the first record block's payload: a CRC
	   mismatch, nothing misread; the reader resynchronises on the next
	   block and recovers every record after the gap, which it names by
	   its cycles (0..127: the next block's header says it starts at 128) */
	FILE *fp = fopen(path, "r+b");
	assert_non_null(fp);
	fseek(fp, (long)(sizeof(fs_log_info) + 32 + 32 + 40), SEEK_SET);
	int c = fgetc(fp);
	fseek(fp, -1, SEEK_CUR);
	fputc(c ^ 0x10, fp);
	fclose(fp);
	assert_int_equal(fs_log_read(path, &l, &err), FS_OK);
	assert_true(l.damaged);
	assert_non_null(strstr(l.damage, "CRC"));
	assert_int_equal(l.n_rec, cut_rec - FS_LOG_BLOCK_RECORDS);
	for (size_t i = 0; i < l.n_rec; i++)
		assert_true(l.rec[i].cycle == i + FS_LOG_BLOCK_RECORDS &&
			    l.rec[i].F == (double)(i + FS_LOG_BLOCK_RECORDS) * 1.5);
	assert_int_equal(l.n_gaps, 2);
	assert_true(l.gaps[0].cycles_known && l.gaps[0].first_cycle == 0 &&
		    l.gaps[0].n_cycles == FS_LOG_BLOCK_RECORDS);
	assert_int_equal(l.gaps[0].bytes, 32 + FS_LOG_BLOCK_RECORDS * sizeof(fs_live_rec));
	assert_false(l.gaps[1].cycles_known); /* the tail: no block after it */
	fs_log_clear(&l);
	unlink(path);

	/* not a log at all */
	fp = fopen(path, "w");
	fputs("t,F,xdd_m\n", fp);
	fclose(fp);
	assert_int_equal(fs_log_read(path, &l, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "not a flightstand live log"));
	unlink(path);
}

/* --------------------------------------------------- sessions on the sim */

static fs_live_result res;

static fs_status session(const fs_config *c, double rate, double dur,
			 const fs_rig_faults *fx, const char *log, bool margins)
{
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.rate_hz = rate;
	o.duration_s = dur;
	o.log_path = log;
	o.check_margins = margins;
	if (fx)
		o.faults = *fx;
	fs_error err;
	fs_status s = fs_live_run(c, &o, &res, &err);
	if (s)
		print_error("%s\n", err.msg);
	return s;
}

static void offline(fs_config *c, double rate, double dur, fs_summary *out)
{
	fs_config o = *c;
	o.run.output_rate_hz = rate;
	o.run.duration_s = dur;
	fs_run *run;
	fs_error err;
	assert_int_equal(fs_run_create(&o, FS_MODE_STAND, &run, &err), FS_OK);
	assert_int_equal(fs_run_all(run, NULL, &err), FS_OK);
	fs_run_summary(run, out);
	fs_run_free(&run);
}

/* Every written command moved at most rate_limit x period from the last. */
static void assert_no_step(const fs_config *c)
{
	double lim = c->live.rate_limit * res.period_s;
	if (!(res.max_cmd_step <= lim * (1 + 1e-12)))
		fail_msg("a command step of %.9g, limit %.9g", res.max_cmd_step, lim);
}

/* The sim rig at 20 kHz with an ideal actuator, no sensor errors and no
 * ADC against the offline `run` of presets/kroeger-ch7.yaml (Figure 7-15)
 * with the computer sampled as live mode runs it (`run.computer: sampled`,
 * the discrete stepper of docs/discrete.md at the same period): x0_pp and F_max
 * within 1 % (they agree to ~1e-9), T_ind error within 1 % of peak thrust.
 * Against the continuous analog (the default run) the digital loop rings
 * more: x0_pp is 33 % high at 20 kHz (docs/live.md); the live run
 * converges on it as the period shrinks, and at 500 kHz (over the first
 * second, where x0_pp is reached) x0_pp and F_max agree within 1 %. */
static void sim_reproduces_offline(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.live.adc_bits = 0;
	c.live.rate_limit = 100;
	fs_summary off;
	fs_config sampled = c;
	sampled.run.computer = FS_COMPUTER_SAMPLED;
	offline(&sampled, 20000, 3.0, &off);
	assert_int_equal(session(&c, 20000, 3.0, NULL, NULL, true), FS_OK);
	assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
	assert_int_equal(res.firing_samples, 60001);
	assert_rel(res.summary.x0_pp, off.x0_pp, 0.01);
	assert_rel(res.summary.F_max, off.F_max, 0.01);
	assert_rel(res.summary.x0_max_abs, off.x0_max_abs, 0.01);
	assert_true(res.summary.T_ind_err_rel <= 0.01);
	print_message("20 kHz: x0_pp %.6f (offline sampled %.6f), F_max %.2f (%.2f), "
		      "T_ind %.2e\n", res.summary.x0_pp, off.x0_pp, res.summary.F_max,
		      off.F_max, res.summary.T_ind_err_rel);
	fs_summary cont;
	offline(&c, 20000, 3.0, &cont);
	double err20 = fabs(res.summary.x0_pp / cont.x0_pp - 1);
	assert_true(err20 > 0.2); /* the digital loop is not the analog */
	offline(&c, 100000, 1.0, &cont);
	assert_int_equal(session(&c, 500000, 1.0, NULL, NULL, true), FS_OK);
	assert_true(res.state == FS_LIVE_DONE);
	assert_rel(res.summary.x0_pp, cont.x0_pp, 0.01);
	assert_rel(res.summary.F_max, cont.F_max, 0.01);
	assert_true(res.summary.T_ind_err_rel <= 0.01);
	assert_true(fabs(res.summary.x0_pp / cont.x0_pp - 1) < err20 / 10);
}

/* Late-over-early oscillation of the analog's x0 in a log, over the part
 * after burnout (t > 1.1 s), first third against last third. */
static double growth(const char *path)
{
	fs_log l;
	fs_error err;
	assert_int_equal(fs_log_read(path, &l, &err), FS_OK);
	double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
	size_t n = 0;
#define AFTER_BURN(r) (((r)->flags & FS_REC_F_STEPPED) && (r)->t_s > 1.1)
	for (size_t i = 0; i < l.n_rec; i++)
		n += AFTER_BURN(&l.rec[i]);
	size_t k = 0;
	for (size_t i = 0; i < l.n_rec; i++) {
		if (!AFTER_BURN(&l.rec[i]))
			continue;
		int part = k < n / 3 ? 0 : k >= 2 * n / 3 ? 1 : -1;
		k++;
		if (part < 0)
			continue;
		lo[part] = fmin(lo[part], l.rec[i].x0);
		hi[part] = fmax(hi[part], l.rec[i].x0);
	}
	fs_log_clear(&l);
	return (hi[1] - lo[1]) / (hi[0] - lo[0]);
}

/* The critical sample period of `margins --preset --critical --zoh` with
 * a lag of two periods (the former arming rule; with no lag margins gives
 * 385 us and the live loop is unstable there; the held computer's own T_c
 * from its sampled loop is 63.6 us, test_computer.c): at 0.8 T_c the
 * firing completes with
 * x0 bounded and ringing down; at 1.25 T_c it grows and an interlock
 * trips, the command never stepping. */
static void critical_period_holds_live(void **state)
{
	(void)state;
	double tc;
	fs_error err;
	assert_int_equal(fs_standloop_critical_period(&cfg, true, 2.0, 1e-5, 1e-2, 1e-4,
						      &tc, &err), FS_OK);
	assert_rel(tc, 6.206e-5, 2e-3); /* margins --critical 1e-5:1e-2 --zoh --delay-frac 2 */
	const char *path = tmp_path("tc.log");
	fs_config c = cfg;
	assert_int_equal(session(&c, 1 / (0.8 * tc), 3.0, NULL, path, true), FS_OK);
	assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
	assert_true(res.summary.x0_max_abs < c.live.stroke / 2);
	assert_true(growth(path) < 1);
	assert_no_step(&c);
	/* unstable: the arming check would refuse (tested below); skip it */
	assert_int_equal(session(&c, 1 / (1.25 * tc), 3.0, NULL, path, false), FS_OK);
	assert_true(res.armed && res.trips == 1 && res.state == FS_LIVE_SAFE);
	assert_no_step(&c);
	print_message("1.25 T_c: tripped on %s at t = %.4f s\n", fs_trip_name(res.trip),
		      res.trip_t_s);
	c.live.stroke = c.live.rate_limit = c.live.force_limit = c.live.load_cell_rating = 1e9;
	c.live.force_range = c.live.accel_range = c.live.accel_limit = 1e12;
	c.live.adc_bits = 0; /* a 16-bit ADC over 1e12 would read zero */
	assert_int_equal(session(&c, 1 / (1.25 * tc), 3.0, NULL, path, false), FS_OK);
	double g = growth(path);
	print_message("1.25 T_c with no limits: x0 grows x %.2f after burnout\n", g);
	assert_true(g > 1.3);
	unlink(path);
}

/* The trip in the log: its record flagged, its reason kept. */
static void assert_log_trip(const char *path, fs_trip want)
{
	fs_log l;
	fs_log_summary s;
	fs_error err;
	assert_int_equal(fs_log_read(path, &l, &err), FS_OK);
	assert_int_equal(fs_log_summarize(&l, &s, &err), FS_OK);
	assert_true(l.has_end && !l.damaged);
	assert_int_equal(s.trips, 1);
	assert_int_equal(s.trip, want);
	assert_int_equal(s.final_state, FS_LIVE_SAFE);
	assert_true(s.max_cmd_step <= l.info.rate_limit * l.info.period_s * (1 + 1e-12));
	fs_log_clear(&l);
}

static void provoke(fs_config *c, const fs_rig_faults *fx, fs_trip want)
{
	const char *path = tmp_path("trip.log");
	assert_int_equal(session(c, 20000, 0.5, fx, path, true), FS_OK);
	if (!res.armed)
		fail_msg("not armed: %s", res.refusal);
	if (res.trip != want)
		fail_msg("tripped on %s, want %s", fs_trip_name(res.trip), fs_trip_name(want));
	assert_int_equal(res.state, FS_LIVE_SAFE);
	assert_no_step(c);
	assert_log_trip(path, want);
	unlink(path);
}

static void each_interlock_trips(void **state)
{
	(void)state;
	fs_config c = cfg;
	fs_rig_faults fx;
	fs_rig_faults_none(&fx);
	fx.nan_at = 2000; /* at 0.1 s: x0 is moving, so the ramp has work */
	provoke(&c, &fx, FS_TRIP_NONFINITE);
	assert_rel(res.trip_t_s, 0.1, 1e-9);
	fs_rig_faults_none(&fx);
	fx.stuck_at = 2000;
	provoke(&c, &fx, FS_TRIP_STALE);
	/* the sequence number sticks at sample 2000; the fourth stale period trips */
	assert_rel(res.trip_t_s, (2000 + 3) / 20000.0, 1e-9);
	fs_rig_faults_none(&fx);
	fx.fault_at = 3000;
	provoke(&c, &fx, FS_TRIP_RIG_FAULT);
	fs_rig_faults_none(&fx);
	fx.force_at = 2000;
	fx.force_add = 5000; /* F ~ 2000 + 5000 > live.force_limit 6000 */
	provoke(&c, &fx, FS_TRIP_FORCE);
	c.live.stroke = 0.01; /* x0 passes 0.01 in within 10 ms */
	provoke(&c, NULL, FS_TRIP_STROKE);
	c = cfg;
	c.live.rate_limit = 2; /* the firing needs ~4.7 in/s */
	provoke(&c, NULL, FS_TRIP_RATE);
}

typedef struct { fs_live *L; double after_s; } aborter;

static void *abort_later(void *arg)
{
	aborter *a = arg;
	struct timespec ts = {(time_t)a->after_s, (long)(fmod(a->after_s, 1) * 1e9)};
	nanosleep(&ts, NULL);
	fs_live_abort(a->L);
	return NULL;
}

/* The operator's abort from another thread (the CLI's SIGINT and SIGTERM
 * handlers make the same call). */
static void abort_trips(void **state)
{
	(void)state;
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.duration_s = 200; /* far longer than the test waits */
	o.log_path = tmp_path("abort.log");
	fs_error err;
	fs_live *L = NULL;
	assert_int_equal(fs_live_create(&cfg, &o, &L, &err), FS_OK);
	assert_int_equal(fs_live_start(L, &err), FS_OK);
	fs_live_arm(L);
	fs_live_fire(L);
	aborter a = {L, 0.5};
	pthread_t th;
	pthread_create(&th, NULL, abort_later, &a);
	assert_int_equal(fs_live_wait(L, &err), FS_OK);
	pthread_join(th, NULL);
	res = *fs_live_get_result(L);
	fs_live_free(&L);
	assert_true(res.armed);
	assert_int_equal(res.trip, FS_TRIP_ABORT);
	assert_no_step(&cfg);
	assert_log_trip(o.log_path, FS_TRIP_ABORT);
	unlink(o.log_path);
}

/* Overruns on the real clock: the sim rig stalls 30 ms on each of five
 * samples at a 200 Hz loop (5 ms period), the third consecutive overrun
 * trips; with the policy tolerate the same firing completes.  The motor
 * lights only at 10 s, so the loop (far too slow for this stand) sits at
 * rest while the timing is tested. */
static void overrun_policy(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.live.warmup_s = 0.1;
	c.thrust.start_s = 10;
	fs_rig_faults fx;
	fs_rig_faults_none(&fx);
	fx.stall_at = 4;
	fx.stall_count = 5;
	fx.stall_us = 30000;
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.rate_hz = 200;
	o.duration_s = 0.2;
	o.check_margins = false; /* 5 ms is far beyond T_c: the test is the timing */
	o.faults = fx;
	o.log_path = tmp_path("overrun.log");
	fs_error err;
	assert_int_equal(fs_live_run(&c, &o, &res, &err), FS_OK);
	if (!res.armed) /* a machine too loaded for even 200 Hz */
		skip();
	assert_int_equal(res.trip, FS_TRIP_OVERRUN);
	assert_true(res.overruns >= 3);
	assert_log_trip(o.log_path, FS_TRIP_OVERRUN);
	c.live.overrun_policy = FS_OVERRUN_TOLERATE;
	assert_int_equal(fs_live_run(&c, &o, &res, &err), FS_OK);
	if (res.armed) {
		assert_true(res.overruns >= 5);
		assert_int_equal(res.trip, FS_TRIP_NONE);
		assert_int_equal(res.state, FS_LIVE_DONE);
	}
	unlink(o.log_path);
}

/* Replaying a complete log through the replay rig gives its x0 command
 * bit for bit. */
static void replay_bit_for_bit(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.sensors.force_bias = 12.5; /* a tare to carry over */
	c.sensors.force_noise = 3;
	const char *a = tmp_path("a.log"), *b = tmp_path("b.log");
	assert_int_equal(session(&c, 20000, 0.5, NULL, a, true), FS_OK);
	assert_true(res.armed && res.state == FS_LIVE_DONE);
	assert_true(fabs(res.tare_F - 12.5) < 3);
	fs_live_opts o;
	fs_live_opts_default(&o);
	char spec[FS_PATH_MAX + 16];
	snprintf(spec, sizeof spec, "replay:%s", a);
	o.rig = spec;
	o.free_run = true;
	o.log_path = b;
	fs_error err;
	assert_int_equal(fs_live_run(&c, &o, &res, &err), FS_OK);
	assert_true(res.armed && res.state == FS_LIVE_DONE);
	assert_rel(res.rate_hz, 20000, 1e-12);
	fs_log la, lb;
	assert_int_equal(fs_log_read(a, &la, &err), FS_OK);
	assert_int_equal(fs_log_read(b, &lb, &err), FS_OK);
	size_t i = 0, j = 0, n = 0;
	for (;;) {
		while (i < la.n_rec && !(la.rec[i].flags & FS_REC_F_STEPPED)) i++;
		while (j < lb.n_rec && !(lb.rec[j].flags & FS_REC_F_STEPPED)) j++;
		if (i == la.n_rec || j == lb.n_rec)
			break;
		if (memcmp(&la.rec[i].x0_cmd, &lb.rec[j].x0_cmd, sizeof(double)) ||
		    memcmp(&la.rec[i].T_ind, &lb.rec[j].T_ind, sizeof(double)))
			fail_msg("sample %zu: x0_cmd %.17g replayed as %.17g", n,
				 la.rec[i].x0_cmd, lb.rec[j].x0_cmd);
		i++, j++, n++;
	}
	assert_int_equal(n, 10001);
	assert_true(i == la.n_rec || j == lb.n_rec);
	fs_log_clear(&la);
	fs_log_clear(&lb);
	unlink(a);
	unlink(b);
}

/* Arming is refused, with the reason, when the margins say the sampled
 * loop is unstable at the rate (and when the tare is beyond its limit). */
static void refuses_to_arm(void **state)
{
	(void)state;
	fs_config c = cfg;
	assert_int_equal(session(&c, 8000, 1.0, NULL, NULL, true), FS_OK);
	assert_false(res.armed);
	assert_true(res.margins_checked && !res.margins_stable);
	assert_non_null(strstr(res.refusal, "margins"));
	assert_non_null(strstr(res.refusal, "unstable"));
	assert_int_equal(res.firing_samples, 0);
	assert_int_equal(session(&c, 20000, 0.1, NULL, NULL, true), FS_OK);
	assert_true(res.armed && res.margins_stable);
	c.sensors.force_bias = 150; /* above live.tare_max_force 100 */
	assert_int_equal(session(&c, 20000, 0.1, NULL, NULL, true), FS_OK);
	assert_false(res.armed);
	assert_non_null(strstr(res.refusal, "tare"));
}

/* Two runs of the sim rig are the same run. */
static void sim_deterministic(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.sensors.force_noise = 5;
	c.sensors.accel_noise = 20;
	assert_int_equal(session(&c, 20000, 0.3, NULL, NULL, true), FS_OK);
	fs_summary s1 = res.summary;
	assert_int_equal(session(&c, 20000, 0.3, NULL, NULL, true), FS_OK);
	assert_true(s1.x0_pp == res.summary.x0_pp && s1.F_max == res.summary.F_max);
}

/* ------------------------------------------------ the session handle */

/* Waits (test-side, by looking every millisecond for at most 30 s) until
 * the session reaches stage st; false if it ended or time ran out. */
static bool reaches(const fs_live *L, fs_monitor_stage st)
{
	struct timespec ms = {0, 1000000};
	for (int i = 0; i < 30000; i++) {
		fs_monitor_stage now = fs_live_get_stage(L);
		if (now == st)
			return true;
		if (now == FS_MON_ENDED)
			return false;
		nanosleep(&ms, NULL);
	}
	return false;
}

static fs_live *handle(const fs_config *c, double dur)
{
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.duration_s = dur;
	fs_live *L = NULL;
	fs_error err;
	assert_int_equal(fs_live_create(c, &o, &L, &err), FS_OK);
	assert_int_equal(fs_live_get_stage(L), FS_MON_IDLE);
	assert_int_equal(fs_live_start(L, &err), FS_OK);
	return L;
}

/* Armed without a fire request, the session holds at the fire gate
 * (stage ready, the loop at hold) until fs_live_fire; the firing is then
 * the one fs_live_run gives, to the last bit (the sim runs free). */
static void handle_holds_at_the_gate(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.sensors.force_noise = 5;
	assert_int_equal(session(&c, 0, 0.2, NULL, NULL, true), FS_OK);
	fs_live_result want = res;
	fs_live *L = handle(&c, 0.2);
	fs_live_arm(L);
	assert_true(reaches(L, FS_MON_READY));
	struct timespec t = {0, 20000000}; /* the gate holds: still ready 20 ms on */
	nanosleep(&t, NULL);
	assert_int_equal(fs_live_get_stage(L), FS_MON_READY);
	fs_live_fire(L);
	fs_error err;
	assert_int_equal(fs_live_wait(L, &err), FS_OK);
	assert_int_equal(fs_live_get_stage(L), FS_MON_ENDED);
	const fs_live_result *r = fs_live_get_result(L);
	assert_true(r->armed);
	assert_int_equal(r->state, FS_LIVE_DONE);
	assert_int_equal(r->firing_samples, want.firing_samples);
	assert_true(r->summary.x0_pp == want.summary.x0_pp);
	assert_true(r->summary.F_max == want.summary.F_max);
	assert_true(r->tare_F == want.tare_F);
	assert_int_equal(fs_live_wait(L, &err), FS_OK); /* a second wait: the same */
	fs_live_free(&L);
	assert_null(L);
}

/* Aborted at the gate, the session disarms; aborted before it was asked
 * to arm, it never arms; neither fires a sample. */
static void handle_disarms(void **state)
{
	(void)state;
	fs_error err;
	fs_live *L = handle(&cfg, 0.2);
	fs_live_arm(L);
	assert_true(reaches(L, FS_MON_READY));
	fs_live_abort(L);
	assert_int_equal(fs_live_wait(L, &err), FS_OK);
	const fs_live_result *r = fs_live_get_result(L);
	assert_false(r->armed);
	assert_non_null(strstr(r->refusal, "disarmed by the operator"));
	assert_int_equal(r->firing_samples, 0);
	fs_live_free(&L);

	L = handle(&cfg, 0.2); /* started, never asked to arm */
	assert_true(reaches(L, FS_MON_WARMUP));
	fs_live_abort(L);
	assert_int_equal(fs_live_wait(L, &err), FS_OK);
	r = fs_live_get_result(L);
	assert_false(r->armed);
	assert_non_null(strstr(r->refusal, "aborted by the operator before arming"));
	assert_int_equal(r->firing_samples, 0);
	/* an abort ends the warm-up where it is (a signal during a long one
	   must not wait for its end), and nothing was stepped */
	assert_true(r->cycles >= 1);
	fs_live_free(&L);
}

/* The handle refuses what it cannot do, and frees a running session
 * (abort, wait) without hanging. */
static void handle_misuse(void **state)
{
	(void)state;
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.rig = "simulator";
	fs_live *L = NULL;
	fs_error err;
	assert_int_equal(fs_live_create(&cfg, &o, &L, &err), FS_ERR_INPUT);
	assert_null(L);
	assert_non_null(strstr(err.msg, "expected sim, replay:FILE"));
	o.rig = NULL; /* the sim */
	assert_int_equal(fs_live_create(&cfg, &o, &L, &err), FS_OK);
	assert_int_equal(fs_live_wait(L, &err), FS_ERR_INPUT); /* not started */
	fs_live_free(&L);
	L = handle(&cfg, 200);
	assert_int_equal(fs_live_start(L, &err), FS_ERR_INPUT); /* twice */
	fs_live_arm(L);
	fs_live_fire(L);
	assert_true(reaches(L, FS_MON_FIRING));
	fs_live_free(&L); /* mid-firing: trips on abort, ramps to hold, ends */
	assert_null(L);
	/* a rig that cannot be opened ends the session: wait says why */
	o.rig = "udp:127.0.0.1:9"; /* the discard port: no WELCOME */
	o.free_run = false;
	assert_int_equal(fs_live_create(&cfg, &o, &L, &err), FS_OK);
	assert_int_equal(fs_live_start(L, &err), FS_OK);
	fs_live_arm(L);
	assert_int_equal(fs_live_wait(L, &err), FS_ERR_IO);
	assert_non_null(strstr(err.msg, "no WELCOME"));
	assert_int_equal(fs_live_get_stage(L), FS_MON_ENDED);
	fs_live_free(&L);
}

/* live.calibrate (docs/live.md, "Calibrating in the warm-up"): on a sim
 * rig whose strut K_om is 10 % above the preset's (as --rig-set
 * strut.k gives it), the warm-up's step at hold measures it within
 * 0.5 %, the step's ringing is cancelled, and the Figure 7-15 firing
 * with the model computer at 20 kHz meets the ideal-actuator figures
 * against that rig's own continuous stand (its analog link designed for
 * its strut, eq. 7.7): x0 p-p and F_max within 0.05 %.  Without
 * calibrating, the 10 % error shows. */
static void calibrate_measures_kom(void **state)
{
	(void)state;
	fs_config c;
	if (fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7-live.yaml"), &c))
		fail_msg("kroeger-ch7-live.yaml");
	c.live.adc_bits = 0;
	/* the rig's strut 10 % stiffer: --rig-set strut.k=1.1 K_om */
	fs_config rig;
	char buf[64];
	const char *set[] = {buf};
	fs_error err;
	double k0 = c.model.kom;
	snprintf(buf, sizeof buf, "strut.k=%.17g", 1.1 * k0);
	assert_int_equal(fs_rig_config(&c, set, 1, &rig, &err), FS_OK);
	assert_true(fabs(rig.model.kom / k0 - 1.1) < 1e-12);
	/* that rig's continuous stand: its analog designed for its strut */
	fs_config t = rig;
	t.run.computer = FS_COMPUTER_CONTINUOUS;
	fs_summary ref;
	fs_run *run;
	if (fs_run_create(&t, FS_MODE_STAND, &run, &err) || fs_run_all(run, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(run, &ref);
	fs_run_free(&run);
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.rate_hz = 20000;
	o.rig_cfg = &rig;
	fs_live_result r;
	for (int cal = 0; cal < 2; cal++) {
		c.live.calibrate = cal;
		assert_int_equal(fs_live_run(&c, &o, &r, &err), FS_OK);
		print_message("calibrate %d: %s, K_om %.7g +- %.2g (true %.7g, preset %.7g); "
			      "x0_pp %.7f (%+.4f %% of %.7f), F_max %.3f (%+.4f %% of %.3f)\n",
			      cal, r.armed ? "armed" : r.refusal, r.kom_calibrated,
			      r.kom_calibrated_ci, rig.model.kom, r.kom_before, r.summary.x0_pp,
			      100 * (r.summary.x0_pp / ref.x0_pp - 1), ref.x0_pp, r.summary.F_max,
			      100 * (r.summary.F_max / ref.F_max - 1), ref.F_max);
		assert_true(r.armed && r.state == FS_LIVE_DONE && !r.trips);
		assert_int_equal(r.calibrated, cal);
		double ex = fabs(r.summary.x0_pp / ref.x0_pp - 1);
		double ef = fabs(r.summary.F_max / ref.F_max - 1);
		if (cal) {
			assert_true(fabs(r.kom_calibrated / rig.model.kom - 1) < 5e-3);
			assert_true(r.kom_before == k0);
			assert_true(ex < 5e-4 && ef < 5e-4);
		} else {
			assert_true(ex > 5e-4 && ef > 5e-3); /* the 10 % shows */
		}
	}
	/* with the preset's 16-bit ADC (0.3 lbf steps) the estimate holds */
	c.live.adc_bits = 16;
	fs_config rq = rig;
	rq.live.adc_bits = 16;
	o.rig_cfg = &rq;
	assert_int_equal(fs_live_run(&c, &o, &r, &err), FS_OK);
	print_message("calibrate, 16-bit ADC: K_om %.7g +- %.2g\n", r.kom_calibrated,
		      r.kom_calibrated_ci);
	assert_true(r.calibrated && fabs(r.kom_calibrated / rig.model.kom - 1) < 5e-3);
	/* a warm-up too short for the step is bad input */
	c.live.calibrate = true;
	c.live.warmup_s = 0.005;
	assert_int_equal(fs_live_run(&c, &o, &r, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "live.warmup"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(crc32_check_value),
		cmocka_unit_test(ring_basics),
		cmocka_unit_test(ring_two_threads),
		cmocka_unit_test(live_defaults),
		cmocka_unit_test(live_preset_section),
		cmocka_unit_test(interlock_ramp_never_steps),
		cmocka_unit_test(interlock_each_check),
		cmocka_unit_test(sha256_vectors),
		cmocka_unit_test(log_roundtrip_and_damage),
		cmocka_unit_test(sim_reproduces_offline),
		cmocka_unit_test(critical_period_holds_live),
		cmocka_unit_test(each_interlock_trips),
		cmocka_unit_test(abort_trips),
		cmocka_unit_test(overrun_policy),
		cmocka_unit_test(replay_bit_for_bit),
		cmocka_unit_test(refuses_to_arm),
		cmocka_unit_test(sim_deterministic),
		cmocka_unit_test(handle_holds_at_the_gate),
		cmocka_unit_test(handle_disarms),
		cmocka_unit_test(handle_misuse),
		cmocka_unit_test(calibrate_measures_kom),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
