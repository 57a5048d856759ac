/*
 * rig_replay.c - the replay rig (rig.h, "replay"): a recorded firing fed
 * through the computer side at its own rate, the post-test analysis an
 * engineer runs after a real firing.
 *
 * From a flightstand log (livelog.h): the samples the computer side
 * stepped on (records flagged FS_REC_F_STEPPED), with their rig time and
 * sequence number, the log's own tare (its arm record) and its rate; the
 * warm-up plays the log's warm-up samples over and over.  Fed the same
 * preset, the replay's x0 command equals the log's bit for bit.
 *
 * From a CSV with a header naming t, F and xdd_m (others, e.g. those of
 * `flightstand run --csv`, are read when they are T and x_m and ignored
 * otherwise): one sample per row at the rows' uniform spacing, no tare
 * (the values are the computer's inputs as they are); the warm-up repeats
 * the first row.  Commands are accepted and dropped: there is no actuator.
 */
#include "live/rig.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "live/live.h"
#include "base/lines.h"
#include "live/livelog.h"

typedef struct {
	double t, F, a, T, xm;
	uint64_t seq;
	long line;      /* a CSV's line of it, for messages (0: a log)     */
} rsample;

typedef struct {
	rsample *fire, *warm;
	size_t n_fire, n_warm;
	double period;
	bool has_tare;
	double tare_F, tare_a;
	bool fired;
	size_t i;       /* next firing sample                               */
	size_t w;       /* next warm-up sample                              */
	uint64_t seq;
} replay;

/* A period the loop runs at (live.h's rates), NaN and infinities false. */
static bool period_ok(double h)
{
	return h >= 1 / FS_LIVE_RATE_MAX * (1 - 1e-9) && h <= 1 / FS_LIVE_RATE_MIN;
}

static fs_status from_log(replay *r, const char *path, fs_error *err)
{
	fs_log l;
	fs_status s = fs_log_read(path, &l, err);
	if (s)
		return s;
	r->fire = calloc(l.n_rec + 1, sizeof *r->fire);
	r->warm = calloc(l.n_rec + 1, sizeof *r->warm);
	if (!r->fire || !r->warm) {
		fs_log_clear(&l);
		return fs_error_set(err, FS_ERR_NOMEM, "replay: out of memory");
	}
	for (size_t i = 0; i < l.n_rec; i++) {
		const fs_live_rec *c = &l.rec[i];
		if (c->kind == FS_REC_ARM) {
			r->has_tare = true;
			r->tare_F = c->F;
			r->tare_a = c->xdd_m;
			continue;
		}
		rsample x = {c->t_rig_s, c->F, c->xdd_m, c->T_true, c->x_m_true, c->rig_seq, 0};
		if (c->flags & FS_REC_F_STEPPED)
			r->fire[r->n_fire++] = x;
		else if (c->state == 0 /* idle */ && (c->flags & FS_REC_F_NEW))
			r->warm[r->n_warm++] = x;
	}
	r->period = l.info.period_s;
	double rate = l.info.rate_hz;
	fs_log_clear(&l);
	if (!period_ok(r->period) || !(fabs(rate * r->period - 1) < 1e-6))
		return fs_error_set(err, FS_ERR_INPUT, "%s:1:1: info block: period_s = "
				    "%g s at rate_hz = %g: a recording's period is within "
				    "[%g, %g] s and its rate 1/period", path, r->period, rate,
				    1 / FS_LIVE_RATE_MAX, 1 / FS_LIVE_RATE_MIN);
	if (r->n_fire == 0)
		return fs_error_set(err, FS_ERR_INPUT, "%s: the log holds no firing "
				    "samples to replay", path);
	return FS_OK;
}

/* The most samples a CSV replay holds (3.5 min at 20 kHz, 200 MB), and
 * the most columns of its header. */
#define REPLAY_ROWS_MAX (1u << 22)
#define REPLAY_COLS_MAX 256

/* Column index of name in the header, or -1. */
static int column(char *const *names, int n, const char *name)
{
	for (int i = 0; i < n; i++)
		if (strcmp(names[i], name) == 0)
			return i;
	return -1;
}

/* Splits line at commas into f (at most max fields, blanks around each
 * removed); the number of fields, or max + 1 when there are more. */
static int split(char *line, char **f, int max)
{
	int n = 0;
	for (char *p = line;;) {
		while (*p == ' ' || *p == '\t')
			p++;
		if (n == max)
			return max + 1;
		f[n++] = p;
		char *c = strchr(p, ',');
		if (!c)
			break;
		*c = '\0';
		p = c + 1;
	}
	for (int i = 0; i < n; i++) {
		char *e = f[i] + strlen(f[i]);
		while (e > f[i] && isspace((unsigned char)e[-1]))
			*--e = '\0';
	}
	return n;
}

/* A CSV of t, F, xdd_m (and T, x_m) through the project's line reader
 * (lines.h: its line and file caps, NUL and control bytes refused, the
 * line numbers of messages). */
static fs_status from_csv(replay *r, const char *path, fs_error *err)
{
	fs_lines in;
	fs_status s = fs_lines_open(&in, path, err);
	if (s)
		return s;
	char *names[REPLAY_COLS_MAX], *f[REPLAY_COLS_MAX];
	char *hdr = NULL, *line;
	size_t cap = 0;
	while (!s && (line = fs_lines_next(&in, '#', &s, err)) && !line[strspn(line, " \t")])
		;
	if (s) {
		fs_lines_close(&in);
		return s;
	}
	if (!line) {
		fs_lines_close(&in);
		return fs_error_set(err, FS_ERR_INPUT, "%s:1:1: empty file (want a "
				    "header naming t, F and xdd_m)", path);
	}
	long hline = in.line;
	hdr = strdup(line);
	if (!hdr) {
		fs_lines_close(&in);
		return fs_error_set(err, FS_ERR_NOMEM, "replay: out of memory");
	}
	int nh = split(hdr, names, REPLAY_COLS_MAX);
	if (nh > REPLAY_COLS_MAX) {
		s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: header: more than %d "
				 "columns", path, hline, REPLAY_COLS_MAX);
		goto out;
	}
	int ct = column(names, nh, "t"), cF = column(names, nh, "F");
	int ca = column(names, nh, "xdd_m"), cT = column(names, nh, "T");
	int cx = column(names, nh, "x_m");
	if (ct < 0 || cF < 0 || ca < 0) {
		s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: header: columns t, F "
				 "and xdd_m are needed (got '%.40s'...)", path, hline, names[0]);
		goto out;
	}
	while (!s && (line = fs_lines_next(&in, '#', &s, err))) {
		long ln = in.line;
		if (!line[strspn(line, " \t")])
			continue;
		char *row = line;
		int nf = split(row, f, REPLAY_COLS_MAX);
		if (nf > REPLAY_COLS_MAX) {
			s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: more than %d fields, "
					 "the header has %d", path, ln, REPLAY_COLS_MAX, nh);
			break;
		}
		double v[5] = {0, 0, 0, NAN, NAN};
		int cols[5] = {ct, cF, ca, cT, cx};
		for (int k = 0; k < 5 && !s; k++) {
			if (cols[k] < 0)
				continue;
			char *end;
			if (cols[k] >= nf) {
				s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: %d fields, the "
						 "header has %d", path, ln, nf, nh);
				break;
			}
			v[k] = strtod(f[cols[k]], &end);
			if (end == f[cols[k]] || *end || !isfinite(v[k]))
				s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: %s: '%.40s' is "
						 "not a finite number", path, ln,
						 (int)(f[cols[k]] - row) + 1, names[cols[k]],
						 f[cols[k]]);
		}
		if (s)
			break;
		if (r->n_fire == REPLAY_ROWS_MAX) {
			s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: more than %u samples; "
					 "a replay holds at most that", path, ln,
					 (unsigned)REPLAY_ROWS_MAX);
			break;
		}
		if (r->n_fire == cap) {
			cap = cap ? 2 * cap : 4096;
			rsample *n = realloc(r->fire, cap * sizeof *n);
			if (!n) {
				s = fs_error_set(err, FS_ERR_NOMEM, "replay: out of memory");
				break;
			}
			r->fire = n;
		}
		size_t i = r->n_fire;
		if (i > 0 && !(v[0] > r->fire[i - 1].t)) {
			s = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: t = %g does not "
					 "increase", path, ln, v[0]);
			break;
		}
		r->fire[r->n_fire++] = (rsample){v[0], v[1], v[2], v[3], v[4], i + 1, ln};
	}
out:
	free(hdr);
	fs_lines_close(&in);
	if (s)
		return s;
	if (r->n_fire < 2)
		return fs_error_set(err, FS_ERR_INPUT, "%s: need at least two samples", path);
	double h = (r->fire[r->n_fire - 1].t - r->fire[0].t) / (double)(r->n_fire - 1);
	for (size_t i = 1; i < r->n_fire; i++)
		if (fabs(r->fire[i].t - r->fire[i - 1].t - h) > 1e-6 * h)
			return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: samples are not "
					    "equally spaced (step %g s, mean %g s)", path,
					    r->fire[i].line, r->fire[i].t - r->fire[i - 1].t, h);
	if (!period_ok(h))
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: t: the rows are %g s "
				    "apart; a replay runs at %g to %g Hz (rows %g to %g s "
				    "apart)", path, r->fire[1].line, h, FS_LIVE_RATE_MIN,
				    FS_LIVE_RATE_MAX, 1 / FS_LIVE_RATE_MAX, 1 / FS_LIVE_RATE_MIN);
	r->period = h;
	r->warm = malloc(sizeof *r->warm);
	if (!r->warm)
		return fs_error_set(err, FS_ERR_NOMEM, "replay: out of memory");
	r->warm[0] = r->fire[0];
	r->n_warm = 1;
	r->has_tare = true; /* the CSV's values are used as they are */
	return FS_OK;
}

static void replay_close(void *self)
{
	replay *r = self;
	if (!r)
		return;
	free(r->fire);
	free(r->warm);
	free(r);
}

static bool is_log(const char *path)
{
	FILE *fp = fopen(path, "rb");
	uint32_t magic = 0;
	bool ok = fp && fread(&magic, sizeof magic, 1, fp) == 1 && magic == FS_LOG_MAGIC;
	if (fp)
		fclose(fp);
	return ok;
}

static fs_status replay_open(void **self, const fs_rig_params *p, fs_error *err)
{
	*self = NULL;
	if (!p->path || !p->path[0])
		return fs_error_set(err, FS_ERR_INPUT, "--backend replay:FILE: no FILE");
	replay *r = calloc(1, sizeof *r);
	if (!r)
		return fs_error_set(err, FS_ERR_NOMEM, "replay: out of memory");
	fs_status s = is_log(p->path) ? from_log(r, p->path, err)
				      : from_csv(r, p->path, err);
	if (!s && r->n_warm == 0) {
		/* a log with no warm-up samples: repeat the first firing one */
		r->warm = realloc(r->warm, sizeof *r->warm);
		if (r->warm) {
			r->warm[0] = r->fire[0];
			r->n_warm = 1;
		} else {
			s = fs_error_set(err, FS_ERR_NOMEM, "replay: out of memory");
		}
	}
	if (s) {
		replay_close(r);
		return s;
	}
	*self = r;
	return FS_OK;
}

static fs_status replay_start(void *self, fs_error *err)
{
	(void)err;
	replay *r = self;
	r->fired = false;
	r->i = r->w = 0;
	r->seq = 0;
	return FS_OK;
}

static fs_rig_read replay_read(void *self, fs_rig_sample *out)
{
	replay *r = self;
	const rsample *x;
	if (r->fired) {
		if (r->i >= r->n_fire)
			return FS_RIG_END;
		x = &r->fire[r->i++];
		out->seq = x->seq;
	} else {
		x = &r->warm[r->w++ % r->n_warm];
		out->seq = ++r->seq; /* the warm-up cycles its samples afresh */
	}
	out->t_rig_s = x->t;
	out->F = x->F;
	out->xdd_m = x->a;
	out->T_true = x->T;
	out->x_m_true = x->xm;
	out->flags = 0;
	return FS_RIG_NEW;
}

static bool replay_write(void *self, double x0) { (void)self; (void)x0; return true; }
static fs_status replay_stop(void *self, fs_error *err) { (void)self; (void)err; return FS_OK; }
static const char *replay_fault(void *self) { (void)self; return "no fault"; }
static double replay_period(void *self) { return ((replay *)self)->period; }
static long replay_delay(void *self) { (void)self; return 0; }
static void replay_ignite(void *self) { ((replay *)self)->fired = true; }

static bool replay_tare(void *self, double *F0, double *a0)
{
	replay *r = self;
	*F0 = r->has_tare ? r->tare_F : 0;
	*a0 = r->has_tare ? r->tare_a : 0;
	return true;
}

/* "replay:FILE": the file must be named (it is read at open). */
fs_status fs_rig_replay_parse(const char *arg, fs_error *err)
{
	if (!*arg)
		return fs_error_set(err, FS_ERR_INPUT, "rig backend replay: the recording "
				    "is missing (replay:FILE, a live log or a CSV of "
				    "t,F,xdd_m)");
	return FS_OK;
}

const fs_rig_ops fs_rig_replay_ops = {
	.version = FS_RIG_OPS_VERSION,
	.open = replay_open,
	.start = replay_start,
	.read = replay_read,
	.write = replay_write,
	.stop = replay_stop,
	.close = replay_close,
	.fault_text = replay_fault,
	.native_period = replay_period,
	.delay_samples = replay_delay,
	.ignite = replay_ignite,
	.recorded_tare = replay_tare,
};
