/*
 * cmd_log.c - `flightstand log FILE [--csv FILE] [--json FILE]`: verifies a
 * live log block by block (livelog.h), prints its summary (samples, trips,
 * timing) and where a damaged tail begins, and exports the records as CSV.
 * Exit 0 for an intact log closed cleanly, 1 when it has a damaged tail or
 * no end block (a killed run: the good blocks are still summarised and
 * exported), 2 when FILE is not a flightstand log, 3 on I/O failure.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "live/interlock.h"
#include "cli/json.h"
#include "live/livelog.h"
#include "base/safefile.h"
#include "base/sha256.h"

static void csv_header(FILE *fp)
{
	fputs("cycle,rig_seq,t,t_rig,F,xdd_m,x0_cmd,x0,T_ind,xdd_r,T,x_m,state,"
	      "trip,flags,latency_us,compute_us\n", fp);
}

static void csv_row(FILE *fp, const fs_live_rec *r)
{
	if (r->kind != FS_REC_CYCLE)
		return;
	fprintf(fp, "%llu,%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
		"%.17g,%.17g,%.17g,%s,%s,%u,%.3f,%.3f\n",
		(unsigned long long)r->cycle, (unsigned long long)r->rig_seq,
		r->t_s, r->t_rig_s, r->F, r->xdd_m, r->x0_cmd, r->x0, r->T_ind,
		r->xdd_r, r->T_true, r->x_m_true,
		fs_live_state_name((fs_live_state)r->state),
		fs_trip_name((fs_trip)r->trip), (unsigned)r->flags,
		r->latency_ns / 1e3, r->compute_ns / 1e3);
}

/* A string from the file, printable: control bytes and non-ASCII as \xHH,
 * at most n - 1 bytes of out. */
static const char *clean(const char *in, char *out, size_t n)
{
	size_t k = 0;
	for (const unsigned char *p = (const unsigned char *)in; *p && k + 5 < n; p++) {
		if (*p >= 0x20 && *p < 0x7f && *p != '\\')
			out[k++] = (char)*p;
		else
			k += (size_t)snprintf(out + k, n - k, "\\x%02x", *p);
	}
	out[k] = '\0';
	return out;
}

static void write_json(FILE *fp, const char *path, const fs_log *l,
		       const fs_log_summary *s)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "log", path);
	json_str(&w, "preset", l->info.preset); /* NUL-bounded; json escapes */
	json_str(&w, "backend", l->info.backend);
	json_num(&w, "rate_hz", l->info.rate_hz);
	json_bool(&w, "intact", !l->damaged);
	json_bool(&w, "closed", l->has_end);
	if (l->damaged)
		json_str(&w, "damage", l->damage);
	json_arr_open(&w, "gaps");
	for (size_t i = 0; i < l->n_gaps; i++) {
		const fs_log_gap *g = &l->gaps[i];
		json_obj_open(&w, NULL);
		json_int(&w, "byte", (long)g->at);
		json_int(&w, "bytes", (long)g->bytes);
		json_bool(&w, "cycles_known", g->cycles_known);
		json_int(&w, "first_cycle", (long)g->first_cycle);
		if (g->cycles_known)
			json_int(&w, "cycles", (long)g->n_cycles);
		json_str(&w, "why", g->why);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_int(&w, "gaps_total", (long)l->n_gaps_total);
	json_int(&w, "good_bytes", (long)l->good_bytes);
	json_int(&w, "file_bytes", (long)l->file_bytes);
	json_int(&w, "blocks", (long)l->n_blocks);
	json_int(&w, "cycles", (long)s->cycles);
	json_int(&w, "firing_samples", (long)s->firing_samples);
	json_int(&w, "lost_samples", (long)s->lost_total);
	json_int(&w, "cycle_gaps_lost", (long)s->lost);
	json_bool(&w, "end_implausible", s->end_implausible);
	json_int(&w, "overruns", (long)s->overruns);
	json_str(&w, "state", fs_live_state_name((fs_live_state)s->final_state));
	json_arr_open(&w, "trips");
	if (s->trips) {
		json_obj_open(&w, NULL);
		json_str(&w, "reason", fs_trip_name((fs_trip)s->trip));
		json_num(&w, "t", s->trip_t_s);
		json_int(&w, "cycle", (long)s->trip_cycle);
		json_num(&w, "F", s->trip_F);
		json_num(&w, "xdd_m", s->trip_xdd_m);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_num(&w, "max_cmd_step", s->max_cmd_step);
	if (s->have_firing) {
		json_num(&w, "x0_pp", s->x0_pp);
		json_num(&w, "F_max", s->F_max);
		json_num(&w, "T_ind_err_max", s->T_ind_err_max);
		json_num(&w, "T_ind_err_rel", s->T_ind_err_rel);
		json_bool(&w, "T_measured", s->T_measured);
	}
	json_bool(&w, "has_config", l->config != NULL);
	const char *q[4] = {"p50", "p99", "p99_9", "max"};
	json_obj_open(&w, "latency_us");
	for (int i = 0; i < 4; i++)
		json_num(&w, q[i], s->lat_us[i]);
	json_obj_close(&w);
	json_obj_open(&w, "compute_us");
	for (int i = 0; i < 4; i++)
		json_num(&w, q[i], s->cmp_us[i]);
	json_obj_close(&w);
	json_obj_close(&w);
	json_end(&w);
}

static void print(const char *path, const fs_log *l, const fs_log_summary *s)
{
	char pre[4 * sizeof l->info.preset + 1], be[4 * sizeof l->info.backend + 1];
	printf("%s: %s log of %s at %g Hz, %zu blocks, %llu of %llu bytes good\n",
	       path, clean(l->info.backend, be, sizeof be),
	       clean(l->info.preset, pre, sizeof pre), l->info.rate_hz, l->n_blocks,
	       (unsigned long long)l->good_bytes, (unsigned long long)l->file_bytes);
	for (size_t i = 0; i < l->n_gaps; i++) {
		const fs_log_gap *g = &l->gaps[i];
		bool tail = g->at + g->bytes >= l->file_bytes;
		if (tail)
			printf("  DAMAGED TAIL at byte %llu: %s; %llu bytes after the last "
			       "good block ignored (cycles from %llu on)\n",
			       (unsigned long long)g->at, g->why,
			       (unsigned long long)g->bytes,
			       (unsigned long long)g->first_cycle);
		else if (g->cycles_known && g->n_cycles)
			printf("  GAP at byte %llu (%llu bytes): %s; cycles %llu..%llu lost, "
			       "read on from the next good block\n", (unsigned long long)g->at,
			       (unsigned long long)g->bytes, g->why,
			       (unsigned long long)g->first_cycle,
			       (unsigned long long)(g->first_cycle + g->n_cycles - 1));
		else
			printf("  GAP at byte %llu (%llu bytes): %s; %s, read on from the "
			       "next good block\n", (unsigned long long)g->at,
			       (unsigned long long)g->bytes, g->why,
			       g->cycles_known ? "no cycle lost" : "cycles unknown");
	}
	if (l->n_gaps_total > l->n_gaps)
		printf("  ... and %llu more gaps\n",
		       (unsigned long long)(l->n_gaps_total - l->n_gaps));
	if (!l->has_end)
		printf("  no end block: the run did not close the log (killed?)\n");
	printf("  %llu cycles (%llu..%llu), %llu firing samples, %llu lost, %llu "
	       "overruns, final state %s\n", (unsigned long long)s->cycles,
	       (unsigned long long)s->first_cycle, (unsigned long long)s->last_cycle,
	       (unsigned long long)s->firing_samples, (unsigned long long)s->lost_total,
	       (unsigned long long)s->overruns,
	       fs_live_state_name((fs_live_state)s->final_state));
	if (s->end_implausible)
		printf("  the end block's counts contradict the records (%llu cycles, "
		       "%llu lost): ignored\n", (unsigned long long)l->end.cycles,
		       (unsigned long long)l->end.lost_samples);
	if (s->armed)
		printf("  tare F %g, xdd_m %g\n", s->tare_F, s->tare_xdd_m);
	if (s->trips)
		printf("  trip: %s (%s) at t = %.6f s, cycle %llu, F %g, xdd_m %g\n",
		       fs_trip_name((fs_trip)s->trip), fs_trip_text((fs_trip)s->trip),
		       s->trip_t_s, (unsigned long long)s->trip_cycle, s->trip_F,
		       s->trip_xdd_m);
	else
		printf("  no trip\n");
	if (s->have_firing && s->T_measured)
		printf("  firing: x0 peak to peak %.5f, F max %.1f, T_ind error %.2f %% "
		       "of peak\n", s->x0_pp, s->F_max, 100 * s->T_ind_err_rel);
	else if (s->have_firing)
		printf("  firing: x0 peak to peak %.5f, F max %.1f, T_ind error not "
		       "measured (no T from the rig)\n", s->x0_pp, s->F_max);
	if (l->config) {
		/* what ran: the config block's lines before the preset */
		const char *e = strstr(l->config, "\n--- preset\n");
		size_t n = e ? (size_t)(e - l->config) : strlen(l->config);
		char line[FS_PATH_MAX + 64];
		for (const char *p = l->config; p < l->config + n;) {
			const char *q = memchr(p, '\n', (size_t)(l->config + n - p));
			size_t k = q ? (size_t)(q - p) : (size_t)(l->config + n - p);
			char raw[FS_PATH_MAX + 64];
			snprintf(raw, sizeof raw, "%.*s", (int)(k < sizeof raw ? k : sizeof raw - 1), p);
			printf("  ran: %s\n", clean(raw, line, sizeof line));
			p += k + 1;
		}
	} else
		printf("  no configuration block: a log of an older flightstand\n");
	printf("  largest command step %.3g (limit %.3g per period)\n",
	       s->max_cmd_step, l->info.rate_limit * l->info.period_s);
	printf("  latency us p50 %.2f p99 %.2f p99.9 %.2f max %.2f\n", s->lat_us[0],
	       s->lat_us[1], s->lat_us[2], s->lat_us[3]);
	printf("  compute us p50 %.2f p99 %.2f p99.9 %.2f max %.2f\n", s->cmp_us[0],
	       s->cmp_us[1], s->cmp_us[2], s->cmp_us[3]);
}

extern const cli_cmd cli_cmd_log;

typedef struct {
	const char *preset;
} log_args;

/* --preset FILE: the config block's preset, through the one safe write;
 * CLI_OK, or the exit status of a log without one or a failed write. */
static int write_preset(const fs_log *l, const char *path)
{
	const char *e = l->config ? strstr(l->config, "\n--- preset\n") : NULL;
	if (!e)
		return cli_fail(FS_ERR_INPUT, "--preset: the log holds no configuration "
				"block (a log of an older flightstand, or it was damaged)");
	const char *yaml = e + strlen("\n--- preset\n");
	size_t n = strlen(yaml);
	/* the digest the log keeps: the text is the one that ran */
	const char *h = strstr(l->config, "preset_sha256: ");
	char sha[65];
	fs_sha256_hex(yaml, n, sha);
	if (!h || h > e || strncmp(h + 15, sha, 64) != 0)
		return cli_fail(FS_ERR_INPUT, "--preset: the embedded preset does not "
				"match its SHA-256; not written");
	fs_error err;
	fs_error_clear(&err);
	fs_status s = fs_safefile_write(path, yaml, n, &err);
	return s ? cli_fail(s, err.msg) : CLI_OK;
}

/* The cycles a figure draws: t, x0_cmd, x0, F, T_ind, T (the rig's). */
enum { PLOT_COLS = 6 };
typedef struct {
	double *v;   /* PLOT_COLS a cycle, row-major */
	size_t n, cap;
	bool failed; /* out of memory */
	bool have_T; /* the rig gave its thrust */
} log_series;

static void series_push(log_series *p, const fs_live_rec *r)
{
	if (p->failed || r->kind != FS_REC_CYCLE)
		return;
	if (p->n == p->cap) {
		size_t cap = p->cap ? 2 * p->cap : 65536;
		double *v = realloc(p->v, cap * PLOT_COLS * sizeof *v);
		if (!v) {
			p->failed = true;
			return;
		}
		p->v = v, p->cap = cap;
	}
	double *row = p->v + p->n++ * PLOT_COLS;
	row[0] = r->t_s, row[1] = r->x0_cmd, row[2] = r->x0, row[3] = r->F;
	row[4] = r->T_ind, row[5] = r->T_true;
	p->have_T = p->have_T || isfinite(r->T_true);
}

/* One pass over the file: each record into the summary, the CSV and the
 * figure's series. */
typedef struct {
	const fs_log *l;
	fs_log_acc *acc;
	FILE *csv;
	log_series *plot;
} log_job;

static bool take(const fs_live_rec *r, void *ud)
{
	log_job *j = ud;
	fs_log_acc_add(j->acc, j->l->info.hold, r);
	if (j->csv)
		csv_row(j->csv, r);
	if (j->plot)
		series_push(j->plot, r);
	return !(j->csv && ferror(j->csv)); /* a full disk: stop streaming */
}

/* A line "KEY: value" of the embedded preset (the config block after its
 * "--- preset" line) into buf; false when there is none. */
static bool preset_line(const fs_log *l, const char *key, char *buf, size_t n)
{
	const char *e = l->config ? strstr(l->config, "\n--- preset\n") : NULL;
	size_t kl = strlen(key);
	for (const char *p = e ? e + 12 : NULL; p && *p;) {
		const char *q = strchr(p, '\n');
		size_t len = q ? (size_t)(q - p) : strlen(p);
		if (len > kl + 1 && !strncmp(p, key, kl) && p[kl] == ':') {
			const char *v = p + kl + 1;
			while (*v == ' ')
				v++;
			size_t vl = len - (size_t)(v - p);
			const char *hash = memchr(v, '#', vl);
			if (hash)
				vl = (size_t)(hash - v);
			while (vl && (v[vl - 1] == ' ' || v[vl - 1] == '\r'))
				vl--;
			if (vl >= 2 && (v[0] == '"' || v[0] == '\'') && v[vl - 1] == v[0])
				v++, vl -= 2; /* a quoted scalar */
			char raw[512];
			snprintf(raw, sizeof raw, "%.*s", (int)vl, v);
			clean(raw, buf, n);
			return vl > 0;
		}
		p = q ? q + 1 : NULL;
	}
	return false;
}

/* The firing as Figure 7-15's strips, from the log's own records: the x0
 * command (and the analog's x0), F and T_ind against the firing time,
 * each over the rig's thrust when the rig knew it.  The units are the
 * preset's (the preset the log names, loaded; else the embedded text's
 * units.system; else lbf-in-s, the default). */
static int log_plot(const cli_common *co, const char *file, const fs_log *l,
		    const log_series *ps)
{
	if (ps->failed)
		return cli_fail(FS_ERR_NOMEM, "log --plot: out of memory");
	if (ps->n < 2)
		return cli_fail(FS_ERR_INPUT, "log --plot: the log holds no cycles to draw");
	fs_units u = FS_UNITS_LBF_IN_S;
	char sys[64], name[256];
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	if (cfg && l->info.preset[0] && !cli_load_preset(l->info.preset, NULL, cfg, &err))
		u = cfg->model.units;
	else if (preset_line(l, "  system", sys, sizeof sys) && !strcmp(sys, "N-m-s"))
		u = FS_UNITS_N_M_S;
	free(cfg);
	if (!preset_line(l, "name", name, sizeof name))
		snprintf(name, sizeof name, "%s", l->info.preset[0] ? l->info.preset : file);
	const char *len = fs_units_name(u, "length"), *force = fs_units_name(u, "force");
	char title[1024], yl[3][64], lt[64];
	snprintf(title, sizeof title, "%s: live firing on %s at %g Hz (%s)", name,
		 l->info.backend, l->info.rate_hz, file);
	snprintf(yl[0], sizeof yl[0], "x0 [%s]", len);
	snprintf(yl[1], sizeof yl[1], "F [%s]", force);
	snprintf(yl[2], sizeof yl[2], "T_ind [%s]", force);
	snprintf(lt, sizeof lt, "T (the rig's)");
	plot_figure fig = { .title = title, .n = 3 };
	const double *v = ps->v;
	size_t n = ps->n, st = PLOT_COLS;
	for (int k = 0; k < 3; k++)
		fig.p[k] = (plot_panel){ .xlabel = "firing time t [s]", .ylabel = yl[k] };
	plot_add(&fig.p[0], "x0 command (written)", v, v + 1, n, st, PLOT_LINE);
	plot_add(&fig.p[0], "x0 (the analog)", v, v + 2, n, st, PLOT_DASHED);
	plot_add(&fig.p[1], "F (measured)", v, v + 3, n, st, PLOT_LINE);
	plot_add(&fig.p[2], "T_ind", v, v + 4, n, st, PLOT_LINE);
	if (ps->have_T) {
		plot_add(&fig.p[1], lt, v, v + 5, n, st, PLOT_DASHED);
		plot_add(&fig.p[2], lt, v, v + 5, n, st, PLOT_DASHED);
	}
	return cli_plot(co, &fig);
}

static int cmd_log(int argc, char **argv, const cli_common *co)
{
	const char *file = NULL, *csv = co->csv, *json = co->json;
	log_args a = {0};
	cli_list ops;
	int prc = cli_parse(&cli_cmd_log, argc, argv, &a, &ops);
	if (prc)
		return prc;
	if (ops.n > 1) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[1]);
		return cli_usage_error(&cli_cmd_log, msg);
	}
	if (!ops.n)
		return cli_usage_error(&cli_cmd_log, "missing FILE");
	file = ops.v[0];
	const char *outs[3] = {csv, json, a.preset};
	const char *names[3] = {"--csv", "--json", "--preset"};
	for (int i = 0; i < 3; i++)
		if (outs[i] && strcmp(outs[i], "-") && fs_file_same(outs[i], file)) {
			char msg[FS_PATH_MAX + 64];
			snprintf(msg, sizeof msg, "%s: %s is the log itself; write it to "
				 "another file", names[i], outs[i]);
			return cli_usage_error(&cli_cmd_log, msg);
		}
	log_job j = {0};
	log_series ps = {0};
	if (co->plot)
		j.plot = &ps;
	fs_error err;
	fs_error_clear(&err);
	int rc = CLI_OK;
	bool quiet = (csv && !strcmp(csv, "-")) || (json && !strcmp(json, "-"));
	if (csv) {
		j.csv = cli_open_out(csv);
		if (!j.csv)
			return CLI_FAILURE;
		csv_header(j.csv);
	}
	fs_status s = fs_log_acc_create(&j.acc, &err);
	fs_log l;
	memset(&l, 0, sizeof l);
	j.l = &l;
	if (!s)
		s = fs_log_scan(file, &l, take, &j, &err);
	if (s) {
		fs_log_acc_free(&j.acc);
		free(ps.v);
		if (j.csv && ferror(j.csv)) /* the scan stopped on the CSV's write */
			return cli_close_out(j.csv) ? CLI_FAILURE : cli_fail(s, err.msg);
		if (j.csv)
			cli_abort_out(j.csv); /* the old file stays */
		return cli_fail(s, err.msg);
	}
	fs_log_summary sum;
	fs_log_acc_finish(j.acc, &l, &sum);
	fs_log_acc_free(&j.acc);
	if (!quiet)
		print(file, &l, &sum);
	rc = l.damaged || !l.has_end || sum.end_implausible ? CLI_CHECK_FAIL : CLI_OK;
	if (j.csv && cli_close_out(j.csv))
		rc = CLI_FAILURE;
	if (json) {
		FILE *fp = cli_open_out(json);
		if (!fp)
			rc = CLI_FAILURE;
		else {
			write_json(fp, file, &l, &sum);
			if (cli_close_out(fp))
				rc = CLI_FAILURE;
		}
	}
	if (a.preset) {
		int prc2 = write_preset(&l, a.preset);
		if (prc2)
			rc = prc2;
	}
	if (co->plot) {
		int prc3 = log_plot(co, file, &l, &ps);
		if (prc3)
			rc = prc3;
	}
	free(ps.v);
	fs_log_clear(&l);
	return rc;
}

static const cli_opt log_options[] = {
	CLI_STRING("--preset", log_args, preset, "FILE", "write the preset the "
		   "firing ran (embedded in the log, every override applied) to "
		   "FILE, to re-run it: `flightstand live FILE --backend ...`"),
	CLI_END
};

const cli_cmd cli_cmd_log = {
	"log", cmd_log, "FILE [{--preset}]",
	"verify a live log, summarise it and export its samples",
	log_options, CLI_O_CSV | CLI_O_JSON | CLI_O_PLOT, 0
};
