/*
 * run.c - the firing driver and the run summary (run.h).
 */
#include "sim/run.h"
#include "sim/discrete.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Lower bound of the wall time one output sample costs, s (see above). */
#define FS_RUN_S_PER_SAMPLE 1.0e-6

struct fs_run {
	fs_system *sys;
	fs_integ *integ;       /* CVODE, or                             */
	fs_dstep *dstep;       /* the exact discrete stepper            */
	fs_computer *comp;     /* run.computer sampled, live.computer model */
	fs_trace trace;
	double *y;
	double dt, duration;
	size_t n_total, next;   /* samples in all, index of the next one */
	double wall_ns;
	double thrust_peak;
	double record_filter_hz; /* run.record_filter, 0 = none */
	double bound;           /* |x0| bound of the divergence test     */
	fs_run_keep keep;       /* what the trace keeps (run.h)          */
	double *x0col;          /* FS_RUN_KEEP_SUMMARY: x0 of every sample */
	int sum_ch[5];          /* x0, x_m, F, T, T_ind channels         */
	fs_reduce red;          /* FS_RUN_KEEP_SUMMARY: the running part  */
	double limit;           /* bytes the output may take (run.max_memory) */
	bool max_memory_set;
};

static double now_ns(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e9 + ts.tv_nsec;
}

static fs_status make_dstep(fs_run *r, const fs_config *cfg, fs_mode mode,
			    fs_error *err)
{
	fs_dstep_opts o = {cfg->run.mass_tol,
			   cfg->run.computer == FS_COMPUTER_SAMPLED &&
			   mode == FS_MODE_STAND, NULL, false};
	fs_status s = FS_OK;
	if (o.sampled_computer && cfg->live.computer == FS_LIVE_COMPUTER_MODEL) {
		s = fs_computer_create(cfg, r->dt, &r->comp, err);
		/* the sim rig's transport delay, which the computer predicts
		   through and the stepper applies (live.delay_samples) */
		if (!s && fs_computer_set_delay(r->comp, cfg->live.delay_samples))
			s = fs_error_set(err, FS_ERR_INPUT, "live.delay_samples: at most %d",
					 FS_COMPUTER_MAX_DELAY);
	}
	o.computer = r->comp;
	if (!s)
		s = fs_dstep_create(r->sys, r->dt, r->duration, &o, &r->dstep, err);
	if (s)
		return s;
	fs_system_initial_state(r->sys, r->y);
	fs_dstep_reset(r->dstep, r->y);
	return FS_OK;
}

static fs_status make_integ(fs_run *r, const fs_config *cfg, fs_error *err)
{
	fs_integ_opts o = {cfg->run.rtol, cfg->run.atol, cfg->run.max_step_s,
			   cfg->run.max_steps, cfg->run.max_wall_s};
	fs_status s = fs_integ_create(fs_system_dim(r->sys), fs_system_rhs,
				      fs_system_jacobian, fs_system_segment,
				      r->sys, &o, &r->integ, err);
	if (s)
		return s;
	const double *bp;
	size_t nbp = fs_thrust_breakpoints(fs_system_thrust(r->sys), &bp);
	fs_system_initial_state(r->sys, r->y);
	return fs_integ_init(r->integ, 0.0, r->y, bp, nbp, err);
}

fs_status fs_run_create(const fs_config *cfg, fs_mode mode, fs_run **out,
			fs_error *err)
{
	return fs_run_create_keep(cfg, mode, FS_RUN_KEEP_TRACE, out, err);
}

/* The samples the trace holds, and the x0 column's, for keep. */
static size_t trace_rows(const fs_run *r, fs_run_keep keep)
{
	return keep == FS_RUN_KEEP_TRACE ? r->n_total : 1;
}

static size_t column_rows(const fs_run *r, fs_run_keep keep)
{
	return keep == FS_RUN_KEEP_SUMMARY ? r->n_total : 0;
}

/* The trace and the x0 column for keep, within cfg's memory limit. */
static fs_status keep_alloc(fs_run *r, fs_run_keep keep, double limit,
			    bool max_memory_set, fs_error *err)
{
	size_t rows = trace_rows(r, keep), col = column_rows(r, keep);
	double bytes = ((double)rows * r->trace.n_ch + (double)col) * sizeof(double);
	if (bytes > limit) {
		char what[96];
		if (keep == FS_RUN_KEEP_TRACE)
			snprintf(what, sizeof what, "%zu samples x %d channels x 8 bytes",
				 rows, r->trace.n_ch);
		else
			snprintf(what, sizeof what, "%zu samples of x0 x 8 bytes, for the "
				 "summary", col);
		return fs_error_set(err, FS_ERR_INPUT, "run: the output needs %.3g MB "
				    "(%s), over the limit of %.3g MB (%s); lower "
				    "run.output_rate or run.duration, or raise "
				    "run.max_memory (MB)", bytes / 1e6, what, limit / 1e6,
				    max_memory_set ? "run.max_memory" : "half the physical memory");
	}
	double *data = malloc(sizeof(double) * rows * (size_t)r->trace.n_ch);
	double *x0col = col ? malloc(sizeof(double) * col) : NULL;
	if (!data || (col && !x0col)) {
		free(data);
		free(x0col);
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory for %zu samples",
				    r->n_total);
	}
	free(r->trace.data);
	free(r->x0col);
	r->trace.data = data;
	r->trace.capacity = rows;
	r->x0col = x0col;
	r->keep = keep;
	fs_reduce_init(&r->red);
	return FS_OK;
}

fs_status fs_run_create_keep(const fs_config *cfg, fs_mode mode, fs_run_keep keep,
			     fs_run **out, fs_error *err)
{
	*out = NULL;
	fs_run *r = calloc(1, sizeof *r);
	if (!r)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	fs_status s = fs_system_create(cfg, mode, &r->sys, err);
	if (s)
		goto fail;
	r->duration = cfg->run.duration_s;
	r->dt = 1.0 / cfg->run.output_rate_hz;
	r->n_total = (size_t)floor(r->duration * cfg->run.output_rate_hz + 1e-9) + 1;
	r->trace.n_ch = fs_system_n_channels(r->sys);
	r->limit = fs_config_memory_limit(cfg);
	r->max_memory_set = cfg->run.max_memory_mb > 0;
	/* time: each output sample costs at least an interpolation and a row
	   of channels (bench: ~1.2 us on the seed cases, idle 2-core VM) */
	double est_s = (double)r->n_total * FS_RUN_S_PER_SAMPLE;
	if (cfg->run.max_wall_s > 0 && est_s > cfg->run.max_wall_s) {
		s = fs_error_set(err, FS_ERR_INPUT, "run: %zu output samples take "
				 "about %.3g s at least, over the budget run.max_wall "
				 "= %g s; lower run.output_rate or run.duration, or "
				 "raise run.max_wall", r->n_total, est_s,
				 cfg->run.max_wall_s);
		goto fail;
	}
	if ((s = keep_alloc(r, keep, r->limit, r->max_memory_set, err)))
		goto fail;
	r->y = malloc(sizeof(double) * (size_t)fs_system_dim(r->sys));
	if (!r->y) {
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		goto fail;
	}
	static const char *const sum_names[5] = {"x0", "x_m", "F", "T", "T_ind"};
	for (int k = 0; k < 5; k++)
		r->sum_ch[k] = fs_system_channel_index(r->sys, sum_names[k]);
	r->thrust_peak = fs_thrust_peak(fs_system_thrust(r->sys));
	r->record_filter_hz = cfg->run.record_filter_hz;
	r->bound = cfg->live.stroke;
	double t0 = now_ns();
	s = cfg->run.integrator == FS_INTEGRATOR_DISCRETE ? make_dstep(r, cfg, mode, err)
							  : make_integ(r, cfg, err);
	/* the discretisation is part of the run's cost */
	r->wall_ns += now_ns() - t0;
	if (s)
		goto fail;
	*out = r;
	return FS_OK;
fail:
	fs_run_free(&r);
	return s;
}

void fs_run_free(fs_run **run)
{
	if (!run || !*run)
		return;
	fs_run *r = *run;
	fs_integ_free(&r->integ);
	fs_dstep_free(&r->dstep);
	fs_computer_free(&r->comp);
	fs_system_free(&r->sys);
	free(r->trace.data);
	free(r->x0col);
	free(r->y);
	free(r);
	*run = NULL;
}

bool fs_run_done(const fs_run *run) { return run->next >= run->n_total; }
const fs_trace *fs_run_trace(const fs_run *run) { return &run->trace; }
const fs_system *fs_run_system(const fs_run *run) { return run->sys; }
const double *fs_run_state(const fs_run *run) { return run->y; }

/* One sample, untimed. */
static fs_status step(fs_run *r, fs_error *err)
{
	double t = (double)r->next * r->dt;
	if (r->next > 0) {
		fs_status s = r->dstep ? fs_dstep_advance(r->dstep, r->y, err)
				       : fs_integ_advance(r->integ, t, r->y, err);
		if (s)
			return s;
	}
	size_t at = r->keep == FS_RUN_KEEP_TRACE ? r->next : 0;
	double *row = r->trace.data + at * (size_t)r->trace.n_ch;
	fs_system_outputs(r->sys, t, r->y, row);
	if (r->keep == FS_RUN_KEEP_SUMMARY) {
		fs_reduce_row(&r->red, row, r->sum_ch);
		r->x0col[r->next] = row[r->sum_ch[0]];
	}
	r->next++;
	r->trace.n_samples = at + 1;
	return FS_OK;
}

fs_status fs_run_step(fs_run *r, fs_error *err)
{
	if (fs_run_done(r))
		return FS_OK;
	double t0 = now_ns();
	fs_status s = step(r, err);
	r->wall_ns += now_ns() - t0;
	return s;
}

fs_status fs_run_set_keep(fs_run *r, fs_run_keep keep, fs_error *err)
{
	if (r->next > 0)
		return fs_error_set(err, FS_ERR_INPUT, "run: what the trace keeps "
				    "must be set before the first sample");
	if (keep == r->keep)
		return FS_OK;
	return keep_alloc(r, keep, r->limit, r->max_memory_set, err);
}

fs_status fs_run_all(fs_run *r, volatile const int *cancel, fs_error *err)
{
	double t0 = now_ns();
	fs_status s = FS_OK;
	while (!s && !fs_run_done(r)) {
		if (cancel && *cancel)
			s = fs_error_set(err, FS_ERR_CANCELLED,
				"run cancelled at t = %g s", (double)r->next * r->dt);
		else
			s = step(r, err);
	}
	/* one clock reading per run, not two per sample */
	r->wall_ns += now_ns() - t0;
	return s;
}

void fs_reduce_init(fs_reduce *a)
{
	memset(a, 0, sizeof *a);
	a->x0_lo = a->xm_lo = INFINITY;
	a->x0_hi = a->xm_hi = a->F_hi = -INFINITY;
}

void fs_reduce_row(fs_reduce *a, const double *row, const int ch[5])
{
	double x0 = row[ch[0]], xm = row[ch[1]], F = row[ch[2]];
	double T = row[ch[3]], e = fabs(row[ch[4]] - T);
	if (x0 < a->x0_lo) a->x0_lo = x0;
	if (x0 > a->x0_hi) a->x0_hi = x0;
	if (xm < a->xm_lo) a->xm_lo = xm;
	if (xm > a->xm_hi) a->xm_hi = xm;
	if (F > a->F_hi) a->F_hi = F;
	if (e > a->T_err || e != e)
		a->T_err = e;
	/* a trace alone: the trapezoid over its T samples */
	if (a->n > 0)
		a->impulse += 0.5 * (a->T_last + T) * (row[0] - a->t_last);
	a->t_last = row[0];
	a->T_last = T;
	a->x0_last = x0;
	a->n++;
}

/* One channel of n samples, stride doubles apart. */
typedef struct {
	const double *p;
	size_t stride, n;
} column;

#define AT(c, i) ((c).p[(size_t)(i) * (c).stride])

/* The stabilizer-mode drift of x0 (Figures 7-14, B-5 to B-7): x0 averaged
 * over FS_DRIFT_WINDOW_S to drop the vehicle modes, taken about its mean
 * over the second half of the run; the largest departure, signed as the
 * first departure of half that size (the motion's "sense", which reverses
 * as e passes the tuned value). */
/* The moving average of x0 over w samples at i, from the running sum: the
 * same operations in the same order on every pass, so the same bits. */
#define DRIFT_LP(sum, i) ((sum) / (double)((i) + 1 < w ? (i) + 1 : w))
#define DRIFT_SUM(sum, i)                                                     \
	do {                                                                  \
		(sum) += AT(x0, i);                                           \
		if ((i) >= w)                                                 \
			(sum) -= AT(x0, (i) - w);                             \
	} while (0)

static double drift(column x0, double dt)
{
	size_t n = x0.n, w = (size_t)ceil(FS_DRIFT_WINDOW_S / dt);
	if (w < 1)
		w = 1;
	if (n < 2 * w + 2)
		return 0;
	/* three passes over x0 rather than a copy of the averaged signal (a
	   run's worth of memory to fault in): the centre, the largest
	   departure, the first half-size departure */
	double sum = 0, center = 0;
	for (size_t i = 0; i < n; i++) {
		DRIFT_SUM(sum, i);
		if (i >= n / 2)
			center += DRIFT_LP(sum, i) / (double)(n - n / 2);
	}
	double worst = 0, first = 0;
	sum = 0;
	for (size_t i = 0; i < n; i++) {
		DRIFT_SUM(sum, i);
		double dev = fabs(DRIFT_LP(sum, i) - center);
		if (i >= w && dev > worst) /* fmax without the call: NaN keeps worst */
			worst = dev;
	}
	/* the sense: the sign of the first large (half-amplitude) departure,
	   which the vehicle-mode ripple left by the average cannot reach */
	sum = 0;
	for (size_t i = 0; i < n && first == 0; i++) {
		DRIFT_SUM(sum, i);
		double lp = DRIFT_LP(sum, i);
		if (i >= w && fabs(lp - center) >= 0.5 * worst)
			first = lp - center;
	}
	return first < 0 ? -worst : worst;
}

#undef DRIFT_LP
#undef DRIFT_SUM

/* Peak to peak of u through the first-order low-pass tau y' + y = u of
 * corner fc (Hz), started at rest at the first sample, stepped exactly
 * for u linear between samples:
 *   y1 = u1 − tau s + (y0 − u0 + tau s) e^(−h/tau),  s = (u1 − u0)/h.
 * fc <= 0: the channel's own peak to peak. */
static double recorded_pp(column u, double dt, double fc)
{
	double tau = fc > 0 ? 1.0 / (2 * M_PI * fc) : 0, a = fc > 0 ? exp(-dt / tau) : 0;
	double y = AT(u, 0), lo = y, hi = y;
	for (size_t i = 1; i < u.n; i++) {
		double u0 = AT(u, i - 1), u1 = AT(u, i);
		double ts = tau * (u1 - u0) / dt;
		y = fc > 0 ? u1 - ts + (y - u0 + ts) * a : u1;
		if (y < lo) /* fmin and fmax without the calls (NaN keeps them) */
			lo = y;
		if (y > hi)
			hi = y;
	}
	return hi - lo;
}

/* The sample after which |x0 − final| stays within band (0 if always;
 * the last sample if never). */
static size_t settle(column x0, double final, double band)
{
	for (size_t i = x0.n; i-- > 0;)
		if (fabs(AT(x0, i) - final) > band)
			return i + 1 < x0.n ? i + 1 : i;
	return 0;
}

/* The divergence test (fs_summary.unstable): envelopes of |x0| over
 * FS_RUN_GROWTH_WINDOWS equal windows (a non-finite value counts as
 * infinite), the first sample beyond bound, and the growth rate from the
 * window where x0 left its bounds (or the run's middle, if later) to the
 * last window with a finite envelope. */
static void divergence(column x0, double dt_s, double bound, fs_summary *out)
{
	enum { W = FS_RUN_GROWTH_WINDOWS };
	out->bound = bound;
	out->left_bounds_t = NAN;
	out->growth_per_s = NAN;
	size_t n = x0.n, at = SIZE_MAX;
	if (n < 2 * W || !(bound > 0))
		return;
	double e[W] = {0};
	for (size_t i = 0; i < n; i++) {
		double v = fabs(AT(x0, i));
		if (!(v <= bound) && at == SIZE_MAX)
			at = i;
		int j = (int)(i * W / n);
		e[j] = v == v ? fmax(e[j], v) : INFINITY;
	}
	if (at == SIZE_MAX)
		return;
	out->left_bounds_t = (double)at * dt_s;
	/* grows: each of the last windows above the one before; and
	   exponentially: its log growth per window does not slow (a drift of
	   the neutral mode, polynomial in t, slows as 1/t: Figure 7-14) */
	bool grows = true, finite = true;
	for (int j = W - FS_RUN_GROWTH_LAST; j < W; j++)
		grows &= e[j] > e[j - 1] || !isfinite(e[j - 1]);
	for (int j = 0; j < W; j++)
		finite &= isfinite(e[j]) && e[j] > 0;
	if (grows && finite) {
		double late = log(e[W - 1] / e[W - 3]), early = log(e[W - 5] / e[W - 7]);
		grows = late >= FS_RUN_GROWTH_EXP * early;
	}
	if (!grows)
		return;
	out->unstable = true;
	int k = (int)(at * W / n), last = W - 1;
	if (k < W / 2)
		k = W / 2;
	while (last > 0 && !isfinite(e[last]))
		last--;
	double span = (double)(last - k) * (double)n / W * dt_s;
	out->growth_per_s = last > k && e[k] > 0 ? log(e[last] / e[k]) / span : INFINITY;
}

/* The summary from the running reduction and the x0 column; the settling
 * time is that of sample index i, time_of(i). */
static void summarise(const fs_reduce *a, column x0, double dt_s,
		      double thrust_peak, double record_fc, double bound,
		      fs_summary *out, size_t *settle_at)
{
	memset(out, 0, sizeof *out);
	if (a->n == 0)
		return;
	out->x0_pp = a->x0_hi - a->x0_lo;
	out->x0_max_abs = fmax(fabs(a->x0_lo), fabs(a->x0_hi));
	out->x0_final = a->x0_last;
	out->xm_pp = a->xm_hi - a->xm_lo;
	out->F_max = a->F_hi;
	out->T_ind_err_max = a->T_err;
	out->T_ind_err_rel = thrust_peak > 0 ? out->T_ind_err_max / thrust_peak : 0;
	out->x0_final_abs = fabs(out->x0_final);
	out->drift_signed = drift(x0, dt_s);
	out->drift_amplitude = fabs(out->drift_signed);
	/* no recorder: the channel's own peak to peak, already reduced (NaN
	   when no sample was finite, as the recorder pass gives) */
	out->x0_pp_rec = record_fc > 0 ? recorded_pp(x0, dt_s, record_fc)
		       : a->x0_lo <= a->x0_hi ? out->x0_pp : NAN;
	*settle_at = settle(x0, out->x0_final, FS_SETTLE_FRACTION * out->x0_pp);
	out->duration = a->t_last;
	divergence(x0, dt_s, bound, out);
	out->impulse = a->impulse;
	out->samples = a->n;
}

void fs_trace_summary(const fs_trace *tr, const int ch[5], double dt_s,
		      double thrust_peak, fs_summary *out)
{
	fs_reduce a;
	fs_reduce_init(&a);
	size_t w = (size_t)tr->n_ch;
	for (size_t i = 0; i < tr->n_samples; i++)
		fs_reduce_row(&a, tr->data + i * w, ch);
	column x0 = {tr->data + ch[0], w, tr->n_samples};
	size_t at = 0;
	summarise(&a, x0, dt_s, thrust_peak, 0, 0, out, &at);
	if (tr->n_samples)
		out->settle_time = tr->data[at * w];
}

void fs_run_summary(const fs_run *r, fs_summary *out)
{
	const fs_trace *tr = &r->trace;
	fs_reduce a;
	column x0;
	const fs_reduce *red = &r->red;
	if (r->keep == FS_RUN_KEEP_SUMMARY) {
		x0 = (column){r->x0col, 1, r->next};
	} else {
		fs_reduce_init(&a);
		for (size_t i = 0; i < tr->n_samples; i++)
			fs_reduce_row(&a, tr->data + i * (size_t)tr->n_ch, r->sum_ch);
		red = &a;
		x0 = (column){tr->data + r->sum_ch[0], (size_t)tr->n_ch, tr->n_samples};
	}
	size_t at = 0;
	summarise(red, x0, r->dt, r->thrust_peak, r->record_filter_hz, r->bound, out, &at);
	if (red->n == 0)
		return;
	/* sample i is at t = i dt (step), the trace's time channel */
	out->settle_time = r->keep == FS_RUN_KEEP_TRACE ? tr->data[at * (size_t)tr->n_ch]
							: (double)at * r->dt;
	/* the curve's exact impulse over the run */
	out->impulse = fs_thrust_impulse(fs_system_thrust(r->sys), out->duration);
	out->wall_ms = r->wall_ns / 1e6;
	if (r->integ) {
		out->integrator = FS_INTEGRATOR_CVODE;
		fs_integ_get_stats(r->integ, &out->stats);
		return;
	}
	fs_dstep_stats ds;
	fs_dstep_get_stats(r->dstep, &ds);
	out->integrator = FS_INTEGRATOR_DISCRETE;
	out->stats.steps = ds.steps;
	out->mass_nodes = ds.mass_nodes;
	out->off_grid = ds.off_grid;
	out->expms = ds.expms;
	out->mass_err = ds.mass_err;
	out->mass_step_tol = ds.step_tol;
}

/* A summary's metric by name: FS_SUMMARY_METRICS (metric.h) names the
 * members of fs_summary it reads. */
bool fs_summary_metric(const fs_summary *s, const char *name, double *value)
{
#define FS_METRIC_CASE(m, unit, what)                                         \
	if (strcmp(name, #m) == 0) {                                          \
		*value = (double)s->m;                                        \
		return true;                                                  \
	}
	FS_SUMMARY_METRICS(FS_METRIC_CASE)
#undef FS_METRIC_CASE
	return false;
}

fs_status fs_checks_eval(const fs_config *cfg, const fs_summary *s,
			 fs_check_result *out, fs_error *err)
{
	memset(out, 0, sizeof *out);
	out->n = cfg->n_checks;
	out->all_passed = true;
	for (int i = 0; i < cfg->n_checks; i++) {
		const fs_check *c = &cfg->checks[i];
		double v;
		if (!fs_summary_metric(s, c->metric, &v))
			return fs_error_set(err, FS_ERR_INPUT,
				"%s:%d: checks[%d].metric: unknown metric '%s' "
				"(one of: %s)", cfg->path, c->line, i, c->metric,
				fs_summary_metric_names());
		bool ok = (!c->has_min || v >= c->min) && (!c->has_max || v <= c->max);
		out->value[i] = v;
		out->passed[i] = ok;
		out->all_passed &= ok;
	}
	return FS_OK;
}
