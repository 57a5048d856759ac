/*
 * monitor.c - the live session's monitor (monitor.h): running counts over
 * every record the log writer takes, and one decimated sample at about
 * rate_hz of loop time into an SPSC ring (ring.h) for the front end.
 */
#include "live/monitor.h"

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "live/interlock.h"
#include "live/ring.h"

struct fs_monitor {
	fs_ring *ring;
	double rate_hz;
	atomic_uint_fast64_t dropped;
	atomic_int stage;
	atomic_bool noted;
	bool fifo;
	char note[384];
	/* producer state */
	uint64_t every;          /* cycles between samples                 */
	uint64_t last_push;      /* cycle of the last sample pushed        */
	bool pushed_any, have_rec, have_last_cycle;
	uint64_t last_cycle;
	double hold, tare_F, last_cmd;
	fs_monitor_sample cur;   /* the running sample                     */
};

static void window_clear(fs_monitor_sample *c);

static const char *const stage_names[] = {
#define FS_MON_STAGE_NAME(e, name) name,
	FS_MONITOR_STAGE_LIST(FS_MON_STAGE_NAME)
#undef FS_MON_STAGE_NAME
};

const char *fs_monitor_stage_name(fs_monitor_stage s)
{
	return (unsigned)s < FS_MON_STAGE_COUNT ? stage_names[s] : "?";
}

fs_status fs_monitor_create(double rate_hz, size_t capacity, fs_monitor **out,
			    fs_error *err)
{
	*out = NULL;
	if (!(rate_hz > 0) || capacity == 0)
		return fs_error_set(err, FS_ERR_INPUT, "monitor: need a rate > 0 Hz "
				    "and a capacity of at least one sample");
	fs_monitor *m = calloc(1, sizeof *m);
	if (!m)
		return fs_error_set(err, FS_ERR_NOMEM, "monitor: out of memory");
	fs_status s = fs_ring_create(sizeof(fs_monitor_sample), capacity, &m->ring, err);
	if (s) {
		free(m);
		return s;
	}
	m->rate_hz = rate_hz;
	atomic_init(&m->dropped, 0);
	atomic_init(&m->stage, FS_MON_IDLE);
	atomic_init(&m->noted, false);
	fs_monitor_begin(m, 1.0 / rate_hz, 0);
	*out = m;
	return FS_OK;
}

void fs_monitor_free(fs_monitor **m)
{
	if (!m || !*m)
		return;
	fs_ring_free(&(*m)->ring);
	free(*m);
	*m = NULL;
}

void fs_monitor_begin(fs_monitor *m, double period_s, double hold)
{
	double n = period_s > 0 ? floor(1.0 / (m->rate_hz * period_s) + 0.5) : 1;
	m->every = n >= 1 ? (uint64_t)n : 1;
	m->last_push = 0;
	m->pushed_any = m->have_rec = m->have_last_cycle = false;
	m->last_cycle = 0;
	m->hold = hold;
	m->tare_F = 0;
	m->last_cmd = hold;
	memset(&m->cur, 0, sizeof m->cur);
	m->cur.t_s = m->cur.T_ind = NAN;
	m->cur.x0_cmd = hold;
	window_clear(&m->cur);
}

static void window_clear(fs_monitor_sample *c)
{
	c->x0_lo = c->x0_hi = c->F_lo = c->F_hi = c->T_lo = c->T_hi = NAN;
}

static void widen(double *lo, double *hi, double v)
{
	if (!isfinite(v))
		return;
	if (!(v >= *lo)) /* NaN too */
		*lo = v;
	if (!(v <= *hi))
		*hi = v;
}

static void push(fs_monitor *m)
{
	m->cur.dropped = atomic_load_explicit(&m->dropped, memory_order_relaxed);
	if (!fs_ring_push(m->ring, &m->cur))
		atomic_fetch_add_explicit(&m->dropped, 1, memory_order_relaxed);
	m->last_push = m->cur.cycle;
	m->pushed_any = true;
	m->cur.flags = 0;
	window_clear(&m->cur);
}

static int lat_bin(uint32_t ns)
{
	static const double edge[] = FS_MONITOR_LAT_EDGES_US;
	_Static_assert(sizeof edge / sizeof edge[0] == FS_MONITOR_LAT_BINS - 1,
		       "one more bin than edges");
	double us = ns * 1e-3;
	int k = 0;
	while (k < FS_MONITOR_LAT_BINS - 1 && us >= edge[k])
		k++;
	return k;
}

/* The running counts of one cycle record. */
static void count(fs_monitor *m, const fs_live_rec *r)
{
	fs_monitor_sample *c = &m->cur;
	if (m->have_last_cycle && r->cycle > m->last_cycle + 1)
		c->lost += r->cycle - m->last_cycle - 1;
	m->have_last_cycle = true;
	m->last_cycle = r->cycle;
	c->records++;
	if (r->flags & FS_REC_F_NONE)
		c->late++;
	if (r->flags & FS_REC_F_OVERRUN)
		c->overruns++;
	c->lat_bin[lat_bin(r->latency_ns)]++;
	if (r->latency_ns > c->latency_max_ns)
		c->latency_max_ns = r->latency_ns;
	double F = r->F - m->tare_F;
	bool firing = r->flags & FS_REC_F_STEPPED;
	if (firing && isfinite(F) && fabs(F) > c->F_abs_max)
		c->F_abs_max = fabs(F);
	double dev = fabs(r->x0_cmd - m->hold), step = fabs(r->x0_cmd - m->last_cmd);
	if (dev > c->cmd_dev_max)
		c->cmd_dev_max = dev;
	if (step > c->cmd_step_max)
		c->cmd_step_max = step;
	m->last_cmd = r->x0_cmd;
}

void fs_monitor_feed(fs_monitor *m, const fs_live_rec *r)
{
	fs_monitor_sample *c = &m->cur;
	if (r->kind == FS_REC_ARM) {
		m->tare_F = r->F;
		return;
	}
	if (r->kind != FS_REC_CYCLE)
		return;
	count(m, r);
	bool changed = m->have_rec && (r->state != c->state || r->trip != c->trip);
	c->cycle = r->cycle;
	c->t_s = r->t_s;
	c->x0_cmd = r->x0_cmd;
	c->F = r->F - m->tare_F;
	c->T_ind = r->T_ind;
	c->state = r->state;
	c->trip = r->trip;
	c->flags |= r->flags;
	c->latency_ns = r->latency_ns;
	widen(&c->x0_lo, &c->x0_hi, c->x0_cmd);
	widen(&c->F_lo, &c->F_hi, c->F);
	widen(&c->T_lo, &c->T_hi, c->T_ind);
	m->have_rec = true;
	if (!m->pushed_any || changed || r->cycle >= m->last_push + m->every)
		push(m);
}

void fs_monitor_flush(fs_monitor *m)
{
	if (m->have_rec)
		push(m);
}

bool fs_monitor_pop(fs_monitor *m, fs_monitor_sample *out)
{
	return fs_ring_pop(m->ring, out);
}

uint64_t fs_monitor_dropped(const fs_monitor *m)
{
	return atomic_load_explicit(&m->dropped, memory_order_relaxed);
}

void fs_monitor_set_stage(fs_monitor *m, fs_monitor_stage s)
{
	atomic_store_explicit(&m->stage, (int)s, memory_order_release);
}

fs_monitor_stage fs_monitor_get_stage(const fs_monitor *m)
{
	return (fs_monitor_stage)atomic_load_explicit(&m->stage, memory_order_acquire);
}

void fs_monitor_set_note(fs_monitor *m, bool fifo, const char *note)
{
	if (atomic_load_explicit(&m->noted, memory_order_relaxed))
		return; /* published once: a reader may be copying it */
	m->fifo = fifo;
	snprintf(m->note, sizeof m->note, "%s", note ? note : "");
	atomic_store_explicit(&m->noted, true, memory_order_release);
}

bool fs_monitor_get_note(const fs_monitor *m, bool *fifo, char *buf, size_t n)
{
	bool ok = atomic_load_explicit(&m->noted, memory_order_acquire);
	if (n)
		snprintf(buf, n, "%s", ok ? m->note : "");
	if (fifo)
		*fifo = ok && m->fifo;
	return ok;
}
