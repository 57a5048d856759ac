/*
 * test_monitor.c - the live session's monitor (src/live/monitor.h, issue
 * 14): decimation to about 20 Hz of loop time, a sample at once on a
 * change of state, drop-on-full counted, the running counts against
 * records made by hand, no allocation once created (malloc, calloc,
 * realloc and aligned_alloc are wrapped at link time: -Wl,--wrap), and
 * whole sessions on the sim rig (free-running, deterministic) watched
 * through it: the stages, the fire gate, a disarm, and an abort that
 * ramps to hold.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "live/interlock.h"
#include "live/live.h"
#include "live/livelog.h"
#include "live/monitor.h"
#include "model/preset.h"
#include "test-config.h"
#include "test-util.h"

/* ---------------------------------------------- allocation counting */

#include "alloc-count.h"

/* ------------------------------------------------------ records */

static fs_live_rec rec_at(uint64_t cycle, uint8_t state)
{
	fs_live_rec r;
	memset(&r, 0, sizeof r);
	r.kind = FS_REC_CYCLE;
	r.cycle = cycle;
	r.state = state;
	r.flags = FS_REC_F_NEW;
	r.t_s = NAN;
	r.T_ind = NAN;
	r.latency_ns = 3000; /* 3 us: the 2 .. 5 us bin */
	return r;
}

/* 20 kHz for 2 s of loop time: one sample every 1000 cycles (20 Hz),
 * the first at once; nothing allocated after create. */
static void decimates_to_20_hz(void **state)
{
	(void)state;
	fs_monitor *m;
	/* the wrap is wired: creating allocates (and is counted) */
	atomic_store(&n_alloc, 0);
	atomic_store(&counting, 1);
	assert_int_equal(fs_monitor_create(FS_MONITOR_HZ, 256, &m, NULL), FS_OK);
	atomic_store(&counting, 0);
	assert_true(atomic_load(&n_alloc) >= 2);
	fs_monitor_begin(m, 1.0 / 20000, 0);
	atomic_store(&n_alloc, 0);
	atomic_store(&counting, 1);
	fs_monitor_sample s[64];
	int n = 0;
	for (uint64_t c = 0; c < 40000; c++) {
		fs_live_rec r = rec_at(c, FS_LIVE_IDLE);
		fs_monitor_feed(m, &r);
		while (n < 64 && fs_monitor_pop(m, &s[n]))
			n++;
	}
	atomic_store(&counting, 0);
	assert_int_equal(atomic_load(&n_alloc), 0);
	assert_int_equal(n, 40); /* cycles 0, 1000, ..., 39000 */
	for (int i = 0; i < n; i++) {
		assert_int_equal(s[i].cycle, (uint64_t)i * 1000);
		assert_int_equal(s[i].records, (uint64_t)i * 1000 + 1);
	}
	assert_int_equal(fs_monitor_dropped(m), 0);
	fs_monitor_free(&m);
	assert_null(m);
}

/* A change of state is pushed on the cycle it happens, not up to 50 ms
 * later, and restarts the interval. */
static void state_change_pushes_at_once(void **state)
{
	(void)state;
	fs_monitor *m;
	assert_int_equal(fs_monitor_create(FS_MONITOR_HZ, 64, &m, NULL), FS_OK);
	fs_monitor_begin(m, 1.0 / 20000, 0);
	for (uint64_t c = 0; c < 3000; c++) {
		fs_live_rec r = rec_at(c, c < 1234 ? FS_LIVE_IDLE : c < 1500
				       ? FS_LIVE_FIRING : FS_LIVE_TRIPPED);
		if (c >= 1500)
			r.trip = FS_TRIP_ABORT;
		fs_monitor_feed(m, &r);
	}
	uint64_t want[] = {0, 1000, 1234, 1500, 2500};
	fs_monitor_sample s;
	for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
		assert_true(fs_monitor_pop(m, &s));
		assert_int_equal(s.cycle, want[i]);
	}
	assert_int_equal(s.state, FS_LIVE_TRIPPED);
	assert_int_equal(s.trip, FS_TRIP_ABORT);
	assert_false(fs_monitor_pop(m, &s));
	fs_monitor_free(&m);
}

/* A consumer that does not pop: the ring keeps the oldest samples, every
 * further one is dropped and counted, and the producer never waits. */
static void drop_on_full_counted(void **state)
{
	(void)state;
	fs_monitor *m;
	assert_int_equal(fs_monitor_create(FS_MONITOR_HZ, 3, &m, NULL), FS_OK); /* 4 */
	fs_monitor_begin(m, 1.0 / 1000, 0); /* 1 kHz: every 50 cycles */
	for (uint64_t c = 0; c < 500; c++) {
		fs_live_rec r = rec_at(c, FS_LIVE_IDLE);
		fs_monitor_feed(m, &r);
	}
	assert_int_equal(fs_monitor_dropped(m), 10 - 4);
	fs_monitor_sample s;
	for (uint64_t i = 0; i < 4; i++) {
		assert_true(fs_monitor_pop(m, &s));
		assert_int_equal(s.cycle, i * 50);
		assert_int_equal(s.dropped, 0);
	}
	assert_false(fs_monitor_pop(m, &s));
	/* room again: the next sample carries the drops so far */
	for (uint64_t c = 500; c < 551; c++) {
		fs_live_rec r = rec_at(c, FS_LIVE_IDLE);
		fs_monitor_feed(m, &r);
	}
	assert_true(fs_monitor_pop(m, &s));
	assert_int_equal(s.cycle, 500);
	assert_int_equal(s.dropped, 6);
	fs_monitor_free(&m);
}

/* The running counts against records made by hand: a gap of 7 cycles is
 * 7 lost, NONE flags are late, OVERRUN flags overruns, latencies fall in
 * their bins, the tare of the arm record comes off F, the largest
 * command step and excursion from hold are kept, and each sample carries
 * the range of its window (NaN where nothing was finite). */
static void running_counts(void **state)
{
	(void)state;
	fs_monitor *m;
	assert_int_equal(fs_monitor_create(FS_MONITOR_HZ, 64, &m, NULL), FS_OK);
	fs_monitor_begin(m, 1.0 / 20000, 0.01);
	fs_live_rec arm;
	memset(&arm, 0, sizeof arm);
	arm.kind = FS_REC_ARM;
	arm.F = 2.5;
	fs_monitor_feed(m, &arm);
	const uint32_t lat[] = {500, 1500, 3000, 7000, 15000, 30000, 70000, 200000, 900000};
	for (uint64_t c = 0; c < 9; c++) {
		fs_live_rec r = rec_at(c < 5 ? c : c + 7, FS_LIVE_FIRING);
		r.latency_ns = lat[c];
		r.F = 102.5;
		r.flags |= FS_REC_F_STEPPED;
		r.x0_cmd = 0.01 + 0.001 * (double)(c * c);
		if (c == 2 || c == 3)
			r.flags = FS_REC_F_NONE | FS_REC_F_STEPPED;
		if (c == 8)
			r.flags |= FS_REC_F_OVERRUN;
		fs_monitor_feed(m, &r);
	}
	fs_monitor_flush(m);
	fs_monitor_sample s, last = {0};
	int n = 0;
	while (fs_monitor_pop(m, &s))
		last = s, n++;
	assert_int_equal(n, 2); /* the first record, and the flush */
	assert_int_equal(last.records, 9);
	assert_int_equal(last.lost, 7);
	assert_int_equal(last.late, 2);
	assert_int_equal(last.overruns, 1);
	for (int k = 0; k < FS_MONITOR_LAT_BINS; k++)
		assert_int_equal(last.lat_bin[k], 1);
	assert_int_equal(last.latency_max_ns, 900000);
	assert_rel(last.F, 100.0, 1e-15);
	assert_rel(last.F_abs_max, 100.0, 1e-15);
	assert_rel(last.cmd_dev_max, 0.064, 1e-12);
	assert_rel(last.cmd_step_max, 0.015, 1e-12); /* 0.064 - 0.049 */
	assert_true(last.flags & FS_REC_F_OVERRUN);
	/* the window since the first sample: records 1 .. 8 */
	assert_rel(last.x0_lo, 0.011, 1e-12);
	assert_rel(last.x0_hi, 0.074, 1e-12);
	assert_rel(last.F_lo, 100.0, 1e-15);
	assert_rel(last.F_hi, 100.0, 1e-15);
	assert_true(isnan(last.T_lo) && isnan(last.T_hi));
	fs_monitor_free(&m);
}

/* Bad arguments are refused with a message. */
static void refuses_bad_arguments(void **state)
{
	(void)state;
	fs_monitor *m = (fs_monitor *)&m;
	fs_error err;
	assert_int_equal(fs_monitor_create(0, 16, &m, &err), FS_ERR_INPUT);
	assert_null(m);
	assert_non_null(strstr(err.msg, "rate"));
	assert_int_equal(fs_monitor_create(20, 0, &m, &err), FS_ERR_INPUT);
	assert_string_equal(fs_monitor_stage_name(FS_MON_READY), "armed: waiting to fire");
}

/* --------------------------------------------------- whole sessions */

static fs_config cfg; /* presets/kroeger-ch7-live.yaml */

static int setup(void **state)
{
	(void)state;
	return fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7-live.yaml"), &cfg);
}

typedef struct {
	fs_monitor *m;
	fs_live *L;               /* the session, driven through its handle  */
	bool fired, aborted;      /* what this watcher asked                 */
	bool disarm;              /* abort at READY instead of firing       */
	double abort_at_t;        /* abort once a sample at this firing time */
	atomic_bool stop;
	int n, stages_seen;       /* samples popped; FS_MON_* bits seen       */
	fs_monitor_sample first, last, at_abort;
	bool saw_firing;
} watcher;

static void *watch(void *arg)
{
	watcher *w = arg;
	struct timespec ts = {0, 200000};
	for (;;) {
		bool stopping = atomic_load(&w->stop);
		fs_monitor_stage st = fs_monitor_get_stage(w->m);
		w->stages_seen |= 1 << st;
		if (st == FS_MON_READY && !w->fired && !w->aborted) {
			if (w->disarm)
				fs_live_abort(w->L);
			else
				fs_live_fire(w->L);
			*(w->disarm ? &w->aborted : &w->fired) = true;
		}
		fs_monitor_sample s;
		while (fs_monitor_pop(w->m, &s)) {
			if (w->n++ == 0)
				w->first = s;
			w->last = s;
			if (s.state == FS_LIVE_FIRING)
				w->saw_firing = true;
			if (w->abort_at_t > 0 && !w->aborted && s.state == FS_LIVE_FIRING &&
			    s.t_s >= w->abort_at_t) {
				w->at_abort = s;
				w->aborted = true;
				fs_live_abort(w->L);
			}
		}
		if (stopping)
			break;
		nanosleep(&ts, NULL);
	}
	return NULL;
}

static void session(watcher *w, double duration, fs_live_result *r)
{
	assert_int_equal(fs_monitor_create(FS_MONITOR_HZ, 4096, &w->m, NULL), FS_OK);
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.fifo = false;
	o.duration_s = duration;
	o.monitor = w->m;
	atomic_init(&w->stop, false);
	fs_error err;
	assert_int_equal(fs_live_create(&cfg, &o, &w->L, &err), FS_OK);
	pthread_t th;
	assert_int_equal(pthread_create(&th, NULL, watch, w), 0);
	/* the Live screen's calls: start and arm now, fire at READY */
	assert_int_equal(fs_live_start(w->L, &err), FS_OK);
	fs_live_arm(w->L);
	fs_status st = fs_live_wait(w->L, &err);
	*r = *fs_live_get_result(w->L);
	atomic_store(&w->stop, true);
	pthread_join(th, NULL);
	assert_int_equal(fs_live_get_stage(w->L), FS_MON_ENDED);
	fs_live_free(&w->L);
	assert_null(w->L);
	assert_int_equal(st, FS_OK);
	assert_int_equal(fs_monitor_get_stage(w->m), FS_MON_ENDED);
}

/* A firing watched through the monitor: every stage in order, about 20
 * samples per second of loop time plus the changes of state, the last
 * sample done at hold with the session's own counts. */
static void session_fires_on_the_gate(void **state)
{
	(void)state;
	watcher w = {0};
	fs_live_result *r = calloc(1, sizeof *r);
	session(&w, 1.0, r);
	assert_true(r->armed);
	assert_int_equal(r->state, FS_LIVE_DONE);
	/* the gate holds at READY until the watcher fires; ENDED is last */
	assert_true(w.stages_seen & 1 << FS_MON_READY);
	assert_true(w.stages_seen & 1 << FS_MON_ENDED);
	assert_true(w.saw_firing);
	assert_int_equal(w.last.state, FS_LIVE_DONE);
	assert_int_equal(w.last.records, r->cycles);
	assert_int_equal(w.last.lost, r->lost_samples);
	assert_true(fabs(w.last.x0_cmd - cfg.live.hold) < 1e-12);
	assert_rel(w.last.F_abs_max, r->summary.F_max, 1e-12);
	assert_true(w.last.cmd_step_max <= cfg.live.rate_limit * r->period_s * (1 + 1e-12));
	/* 20 Hz of loop time: cycles / (rate / 20), plus a few changes */
	double expect = (double)r->cycles * FS_MONITOR_HZ / r->rate_hz;
	assert_true(w.n >= (int)expect && w.n <= (int)expect + 6);
	assert_int_equal(w.last.dropped, 0);
	fs_monitor_free(&w.m);
	free(r);
}

/* Disarming at READY: no firing, the refusal says why. */
static void session_disarms(void **state)
{
	(void)state;
	watcher w = {0};
	w.disarm = true;
	fs_live_result *r = calloc(1, sizeof *r);
	session(&w, 1.0, r);
	assert_false(r->armed);
	assert_non_null(strstr(r->refusal, "disarmed by the operator"));
	assert_false(w.saw_firing);
	assert_int_equal(r->firing_samples, 0);
	fs_monitor_free(&w.m);
	free(r);
}

/* An abort in the firing: tripped (abort), then ramped to hold at the
 * rate limit (safe), as the monitor shows. */
static void session_abort_ramps(void **state)
{
	(void)state;
	watcher w = {0};
	w.abort_at_t = 0.3;
	fs_live_result *r = calloc(1, sizeof *r);
	session(&w, 30.0, r);
	assert_true(r->armed);
	assert_int_equal(r->trip, FS_TRIP_ABORT);
	assert_int_equal(r->state, FS_LIVE_SAFE);
	assert_int_equal(w.last.state, FS_LIVE_SAFE);
	assert_int_equal(w.last.trip, FS_TRIP_ABORT);
	assert_true(fabs(w.last.x0_cmd - cfg.live.hold) < 1e-12);
	assert_true(w.last.cmd_step_max <= cfg.live.rate_limit * r->period_s * (1 + 1e-12));
	assert_true(r->trip_t_s >= 0.3 && r->trip_t_s < 30.0);
	fs_monitor_free(&w.m);
	free(r);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(decimates_to_20_hz),
		cmocka_unit_test(state_change_pushes_at_once),
		cmocka_unit_test(drop_on_full_counted),
		cmocka_unit_test(running_counts),
		cmocka_unit_test(refuses_bad_arguments),
		cmocka_unit_test(session_fires_on_the_gate),
		cmocka_unit_test(session_disarms),
		cmocka_unit_test(session_abort_ramps),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
