/*
 * sweep_mc.c - the Monte Carlo mode of the Sweep screen (sweep_mc.h).  The
 * study runs on the core's worker threads (fs_mc_run) started from a
 * thread of this mode, so the main loop keeps drawing its progress and can
 * cancel it; the samples that finished are kept.
 */
#include "tui/sweep_mc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui/job.h"
#include "engines/mc.h"
#include "sim/run.h"
#include "engines/uncertainty.h"

enum { M_SAMPLES, M_SEED, M_SCHEME, M_METRIC, M_THREADS, N_MC_FIELDS };

struct tui_mc {
	long samples;
	unsigned long seed;
	fs_unc_scheme scheme;
	char metric[FS_NAME_MAX];
	int threads, field;
	/* the job: the worker thread owns mc while running is set */
	fs_config *base;
	fs_mc *mc;
	tui_job job;
	fs_status rc;
	fs_error err;
};

tui_mc *tui_mc_create(const tui_app *app)
{
	tui_mc *m = calloc(1, sizeof *m);
	if (!m || !(m->base = malloc(sizeof *m->base))) {
		free(m);
		return NULL;
	}
	const fs_unc_spec *u = &app->cfg.uncertainty;
	m->samples = u->samples;
	m->seed = u->seed;
	m->scheme = u->scheme;
	snprintf(m->metric, sizeof m->metric, "%s",
		 u->n_metrics ? u->metrics[0] : "x0_final_abs");
	tui_job_init(&m->job);
	return m;
}

void tui_mc_destroy(tui_mc *m)
{
	if (!m)
		return;
	tui_job_clear(&m->job);
	fs_mc_free(&m->mc);
	free(m->base);
	free(m);
}

bool tui_mc_busy(const tui_mc *m)
{
	return tui_job_busy(&m->job);
}

/* -------------------------------------------------------------- job */

static void *job_main(void *arg)
{
	tui_mc *m = arg;
	fs_error_clear(&m->err);
	m->rc = fs_mc_run(m->mc, m->threads, &m->job.cancel, tui_job_progress,
			  &m->job, &m->err);
	return NULL;
}

static void start(tui_app *app, tui_mc *m)
{
	if (tui_job_busy(&m->job)) {
		tui_msg(app, true, "a study is running: c cancels it");
		return;
	}
	if (app->cfg.uncertainty.n_params < 1) {
		tui_msg(app, true, "the preset has no uncertainty: section (see "
			"presets/kroeger-ch7-tolerance.yaml)");
		return;
	}
	fs_mc_free(&m->mc);
	*m->base = app->cfg;
	m->base->uncertainty.samples = m->samples;
	m->base->uncertainty.seed = m->seed;
	m->base->uncertainty.scheme = m->scheme;
	const char *metric = m->metric;
	fs_error err;
	if (fs_mc_create(m->base, &metric, 1, &m->mc, &err)) {
		tui_msg(app, true, "%s", err.msg);
		return;
	}
	if (!tui_job_start(&m->job, job_main, m, fs_mc_n_samples(m->mc))) {
		fs_mc_free(&m->mc);
		tui_msg(app, true, "cannot start the Monte Carlo thread");
		return;
	}
	tui_msg(app, false, "Monte Carlo of %zu samples started", fs_mc_n_samples(m->mc));
}

int tui_mc_poll(tui_app *app, tui_mc *m)
{
	tui_job_state js = tui_job_poll(&m->job);
	if (js != TUI_JOB_FINISHED)
		return js == TUI_JOB_RUNNING ? TUI_REDRAW : 0;
	size_t n = fs_mc_n_samples(m->mc);
	if (m->rc == FS_ERR_CANCELLED)
		tui_msg(app, false, "Monte Carlo cancelled: %zu of %zu samples kept",
			fs_mc_n_done(m->mc), n);
	else if (m->rc)
		tui_msg(app, true, "%s", m->err.msg);
	else
		tui_msg(app, false, "Monte Carlo done: %zu samples, %zu failed runs", n,
			fs_mc_n_failed(m->mc));
	return TUI_REDRAW;
}

/* ------------------------------------------------------------ draw */

static void draw_form(tui_app *app, tui_mc *m, tui_rect r)
{
	static const tui_field fields[N_MC_FIELDS] = {
		{"samples", NULL, ""}, {"seed", NULL, ""}, {"scheme", NULL, ""},
		{"metric", NULL, ""}, {"threads", NULL, ""}};
	char n[24], seed[24], thr[16];
	snprintf(n, sizeof n, "%ld", m->samples);
	snprintf(seed, sizeof seed, "%lu", m->seed);
	snprintf(thr, sizeof thr, "%d", m->threads);
	const char *local[N_MC_FIELDS] = {n, seed, fs_unc_scheme_name(m->scheme),
					  m->metric, m->threads ? thr : "all cores"};
	tui_box(app, r, "Monte Carlo *");
	tui_rect in = tui_inner(r);
	tui_form_draw(app, (tui_rect){in.y, in.x, N_MC_FIELDS, in.w}, fields,
		      N_MC_FIELDS, local, m->field, true);
	tui_print(in.y + N_MC_FIELDS + 1, in.x, in.w, 0, "%d uncertain fields in the preset",
		  app->cfg.uncertainty.n_params);
	tui_print(in.y + N_MC_FIELDS + 2, in.x, in.w, 0, "r runs  c cancels  m grid sweep");
}

static void draw_progress(tui_app *app, tui_mc *m, tui_rect r)
{
	tui_job_draw_bar(app, &m->job, r.y, r.x, r.w);
}

/* A histogram of the metric's finished values in r: one column per bin. */
static void draw_histogram(tui_app *app, tui_mc *m, int metric, tui_rect r)
{
	fs_mc_stats st;
	fs_error err;
	fs_mc_metric_stats(m->mc, metric, &st, &err);
	char a[24], b[24], c[24], d[24];
	tui_print(r.y, r.x, r.w, A_BOLD, "%s: mean %s  sd %s  p95 %s", m->metric,
		  tui_num(a, sizeof a, st.mean, 5), tui_num(b, sizeof b, st.sd, 3),
		  tui_num(c, sizeof c, st.q[2], 5));
	int h = r.h - 3;
	/* about two bins per square root of the samples, each a few columns */
	int nb = (int)ceil(2 * sqrt((double)st.n));
	nb = nb < 8 ? 8 : nb > r.w ? r.w : nb;
	int cw = r.w / nb;
	if (h < 2 || cw < 1 || st.n == 0)
		return;
	int *count = calloc((size_t)nb, sizeof(int)), peak = 1;
	if (!count)
		return;
	double w = st.max > st.min ? (st.max - st.min) / nb : 1;
	for (size_t i = 0; i < fs_mc_n_samples(m->mc); i++) {
		double v = fs_mc_metric(m->mc, i, metric);
		if (!fs_mc_done(m->mc, i) || !isfinite(v))
			continue;
		int k = (int)((v - st.min) / w);
		k = k < 0 ? 0 : k >= nb ? nb - 1 : k;
		if (++count[k] > peak)
			peak = count[k];
	}
	attr_t col = tui_color(app, TUI_C_S1);
	for (int k = 0; k < nb; k++) {
		int bar = (int)ceil((double)h * count[k] / peak);
		for (int y = 0; y < bar; y++)
			for (int x = 0; x + 1 < cw || (cw == 1 && x == 0); x++) {
				if (app->ascii)
					mvaddch(r.y + h - y, r.x + k * cw + x, '#' | col);
				else
					tui_put_wc(r.y + h - y, r.x + k * cw + x, L'\x2588', col);
			}
	}
	free(count);
	tui_print(r.y + h + 1, r.x, r.w, 0, "%s", tui_num(a, sizeof a, st.min, 5));
	tui_num(d, sizeof d, st.max, 5);
	int right = nb * cw;
	tui_print(r.y + h + 1, r.x + right - (int)strlen(d), (int)strlen(d), 0, "%s", d);
	tui_print(r.y + h + 2, r.x, r.w, 0, "%zu samples in %d bins, tallest %d", st.n,
		  nb, peak);
}

static void draw_checks(tui_app *app, tui_mc *m, tui_rect r)
{
	(void)app;
	const fs_config *c = m->base;
	tui_print(r.y, r.x, r.w, A_BOLD, "P(fail), 95 %% Wilson interval");
	if (!c->n_checks) {
		tui_print(r.y + 1, r.x, r.w, 0, "(the preset has no checks)");
		return;
	}
	fs_error err;
	for (int k = -1, y = r.y + 1; k < c->n_checks && y < r.y + r.h; k++, y++) {
		fs_mc_prob p;
		fs_mc_check_prob(m->mc, k, &p, &err);
		char label[64] = "any check";
		if (k >= 0)
			snprintf(label, sizeof label, "%s %s %g", c->checks[k].metric,
				 c->checks[k].has_max ? "<=" : ">=",
				 c->checks[k].has_max ? c->checks[k].max : c->checks[k].min);
		tui_print(y, r.x, r.w, 0, "%-22s %6.4f [%.4f, %.4f] %zu/%zu", label, p.p,
			  p.wilson_lo, p.wilson_hi, p.fails, p.n);
	}
}

static void draw_ranking(tui_app *app, tui_mc *m, int metric, tui_rect r)
{
	tui_box(app, r, "Influence (Spearman)");
	tui_rect in = tui_inner(r);
	fs_mc_influence inf[FS_UNC_MAX_PARAMS];
	fs_error err;
	fs_mc_rank(m->mc, metric, inf, &err);
	tui_print(in.y, in.x, in.w, A_BOLD, "on %s", m->metric);
	for (int p = 0; p < fs_mc_n_params(m->mc) && p + 1 < in.h; p++)
		tui_print(in.y + 1 + p, in.x, in.w, 0, "%d %-28.28s %+.2f", p + 1,
			  fs_mc_param_path(m->mc, inf[p].param), inf[p].rho);
}

void tui_mc_draw(tui_app *app, tui_mc *m, tui_rect r, int form_w)
{
	tui_rect form = {r.y, r.x, N_MC_FIELDS + 5, form_w};
	draw_form(app, m, form);
	tui_rect res = {r.y, r.x + form_w + 1, r.h, r.w - form_w - 1};
	if (tui_job_busy(&m->job)) {
		tui_print(res.y, res.x, res.w, A_BOLD, "running on the core's threads...");
		draw_progress(app, m, (tui_rect){res.y + 2, res.x, 1, res.w});
		return;
	}
	if (!m->mc) {
		tui_print(res.y, res.x, res.w, 0, "no study yet: r runs it");
		return;
	}
	int metric = fs_mc_metric_index(m->mc, m->metric);
	int nc = m->base->n_checks ? m->base->n_checks + 2 : 2;
	draw_ranking(app, m, metric, (tui_rect){r.y + form.h, r.x, r.h - form.h, form_w});
	draw_histogram(app, m, metric, (tui_rect){res.y, res.x, res.h - nc - 1, res.w});
	draw_checks(app, m, (tui_rect){res.y + res.h - nc, res.x, nc, res.w});
}

/* ---------------------------------------------------------- actions */

static void complete_metric(tui_app *app, void *p, char *buf, size_t n)
{
	(void)p;
	static char words_buf[512];
	static const char *words[40];
	snprintf(words_buf, sizeof words_buf, "%s", fs_summary_metric_names());
	int k = 0;
	for (char *t = strtok(words_buf, " "); t && k < 39; t = strtok(NULL, " "))
		words[k++] = t;
	words[k] = NULL;
	tui_complete_words(app, buf, n, words);
}

static void begin_edit(tui_app *app, tui_mc *m)
{
	static const char *const prompts[N_MC_FIELDS] = {
		"samples", "seed", "scheme: random, lhs or sobol",
		"metric (Tab completes)", "threads (0: all cores)"};
	char text[3][24];
	snprintf(text[0], sizeof text[0], "%ld", m->samples);
	snprintf(text[1], sizeof text[1], "%lu", m->seed);
	snprintf(text[2], sizeof text[2], "%d", m->threads);
	const char *init[N_MC_FIELDS] = {text[0], text[1], fs_unc_scheme_name(m->scheme),
					 m->metric, text[2]};
	tui_edit_begin(app, TUI_MC_TAG0 + m->field, init[m->field],
		       m->field == M_METRIC ? complete_metric : NULL, "%s",
		       prompts[m->field]);
}

static bool whole(const char *text, double lo, double hi, double *v)
{
	char *end;
	*v = strtod(text, &end);
	return end != text && !*end && *v >= lo && *v <= hi && *v == floor(*v);
}

int tui_mc_edit_done(tui_app *app, tui_mc *m, int tag, const char *text)
{
	double v;
	fs_summary dummy = {0};
	switch (tag - TUI_MC_TAG0) {
	case M_SAMPLES:
		if (!whole(text, 1, 10000000, &v))
			return tui_msg(app, true, "samples: a whole number 1..10000000"), TUI_REDRAW;
		m->samples = (long)v;
		break;
	case M_SEED:
		if (!whole(text, 0, 4294967295.0, &v))
			return tui_msg(app, true, "seed: a whole number 0..4294967295"), TUI_REDRAW;
		m->seed = (unsigned long)v;
		break;
	case M_SCHEME:
		if (!fs_unc_scheme_parse(text, &m->scheme))
			return tui_msg(app, true, "scheme: random, lhs or sobol"), TUI_REDRAW;
		break;
	case M_METRIC:
		if (!fs_summary_metric(&dummy, text, &v))
			return tui_msg(app, true, "unknown metric '%s' (%s)", text,
				       fs_summary_metric_names()), TUI_REDRAW;
		snprintf(m->metric, sizeof m->metric, "%s", text);
		break;
	case M_THREADS:
		if (!whole(text, 0, 1024, &v))
			return tui_msg(app, true, "threads: a whole number 0..1024 (0: all cores)"), TUI_REDRAW;
		m->threads = (int)v;
		break;
	}
	tui_msg(app, false, "Monte Carlo field set (r runs)");
	return TUI_REDRAW;
}

int tui_mc_action(tui_app *app, tui_mc *m, tui_action a)
{
	switch (a) {
	case ACT_UP: m->field = (m->field + N_MC_FIELDS - 1) % N_MC_FIELDS; break;
	case ACT_DOWN: m->field = (m->field + 1) % N_MC_FIELDS; break;
	case ACT_EDIT: begin_edit(app, m); break;
	case ACT_RUN: start(app, m); break;
	case ACT_CANCEL:
		if (tui_job_busy(&m->job)) {
			tui_job_cancel(&m->job);
			tui_msg(app, false, "cancelling the Monte Carlo study...");
		}
		break;
	default: return 0;
	}
	return TUI_REDRAW;
}
