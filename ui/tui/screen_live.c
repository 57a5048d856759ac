/*
 * screen_live.c - the Live screen (docs/live-protocol.md): the stand in real time, as
 * the operator watches it.  At a glance: the rig and the session's state,
 * every interlock with OK or TRIPPED, strip charts of the x0 command, the
 * strut force F and the indicated thrust T_ind, the wake-latency
 * histogram and the counters (lost, late, overruns), and after a firing
 * its summary and the log's path.
 *
 * The session is the core's session handle (src/live/live.h), driven
 * with the calls `flightstand live` makes: create, start and arm on a,
 * fire on f, abort on x, and at the end wait (which then returns at once)
 * and the result.  None of them blocks, so the screen has no thread of
 * its own: the main loop's poll reads the session's stage and drains the
 * session's monitor (monitor.h: decimated samples at about 20 Hz of loop
 * time, fed by the log writer thread, never by the loop) while it keeps
 * redrawing.  The loop thread the session makes is real time, and this
 * screen never talks to it.  a asks before arming; once armed, f fires;
 * x, Esc or ! aborts: the loop trips and ramps the command to hold at the
 * rate limit, never in a step, or disarms before the firing.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "live/live.h"
#include "live/monitor.h"
#include "analysis/sampledloop.h"
#include "tui/tui.h"

#define LEFT_W 40       /* rig, interlocks, computer, counters        */
#define COMP_H 7        /* the Computer box: five lines               */
#define COUNT_H 8       /* the Counters box: six lines                */
#define BOTTOM_H 11     /* the latency and summary boxes               */
#define LAT_W 30
#define MON_CAPACITY 1024 /* 50 s of samples between two polls at most */
#define PTS_MAX (1u << 20) /* chart points kept (14 h at 20 Hz)        */
#define SPEC_MAX 512

/* this screen's own actions (tui.h: numbered from ACT_SCREEN_OWN) */
#define ACT_ARM ((tui_action)(ACT_SCREEN_OWN + 0))
#define ACT_FIRE ((tui_action)(ACT_SCREEN_OWN + 1))
#define ACT_ABORT ((tui_action)(ACT_SCREEN_OWN + 2))
#define ACT_BACKEND ((tui_action)(ACT_SCREEN_OWN + 3))
#define ACT_LOG ((tui_action)(ACT_SCREEN_OWN + 4))
#define ACT_TIMING ((tui_action)(ACT_SCREEN_OWN + 5))
#define ACT_CLOCK ((tui_action)(ACT_SCREEN_OWN + 6))
enum { TAG_BACKEND, TAG_LOG };
/* chart point columns: time, then each channel's low and high over the
 * sample's window (the monitor's envelope: no aliasing at 20 Hz) */
enum { P_T, P_X0, P_X0_HI, P_F, P_F_HI, P_TI, P_TI_HI, P_N };

typedef struct {
	/* settings */
	char backend[SPEC_MAX]; /* a rig spec (rig.h): sim, replay:FILE, ... */
	char log[FS_PATH_MAX];  /* "" = a new file under $TMPDIR             */
	bool check_timing;
	bool paced;             /* the loop on a paced simulated clock (c)  */
	bool scripted;          /* the TUI's scripted mode (--keys)          */
	/* the session (NULL when none runs) and what it ran with */
	fs_live *live;
	fs_config *cfg;
	bool session_paced;
	bool fire_sent;         /* f was pressed at the fire gate            */
	fs_live_result *res;    /* the last session's, once it ended       */
	fs_status rc;
	fs_error err;
	fs_monitor *mon;
	int sessions;
	/* what the screen shows */
	char log_path[FS_PATH_MAX]; /* of the session on show            */
	double duration_s, rate_hz;
	fs_monitor_stage stage;
	bool have_last, have_note, have_result, fifo;
	fs_monitor_sample last;
	char note[384];
	double *pts;
	size_t n_pts, cap_pts;
	char plot_title[FS_PATH_MAX + 64], plot_lab[3][64];
	uint64_t warm_overruns; /* overruns before arming (the warm-up's)  */
	/* the sampled loop of the preset's computer at its rate and delay
	   (sampledloop.h), made on update, off the loop thread */
	unsigned long loop_gen;
	bool have_loop;
	fs_sampledloop loop;
	double loop_tc;         /* its critical period, s (NAN: none found) */
	char loop_err[160];
} live_state;

/* ------------------------------------------------------- lifecycle */

static void *live_create(tui_app *app)
{
	live_state *s = calloc(1, sizeof *s);
	if (!s)
		return NULL;
	s->scripted = app->scripted;
	s->cfg = malloc(sizeof *s->cfg);
	s->res = calloc(1, sizeof *s->res);
	if (!s->cfg || !s->res) {
		free(s->cfg);
		free(s->res);
		free(s);
		return NULL;
	}
	snprintf(s->backend, sizeof s->backend, "sim");
	s->check_timing = true;
	s->loop_gen = (unsigned long)-1;
	return s;
}

static void live_destroy(void *p)
{
	live_state *s = p;
	/* quitting mid-firing: the operator's abort from the TUI, the ramp to
	   hold, then go */
	if (s->live)
		fs_live_abort_as(s->live, FS_TRIP_ABORT_TUI);
	fs_live_free(&s->live);
	fs_monitor_free(&s->mon);
	free(s->pts);
	free(s->cfg);
	free(s->res);
	free(s);
}

/* ---------------------------------------------------------- session */

/* The backend's registry row (rig.h), or NULL when the spec is none. */
static const fs_rig_backend *backend_of(const char *spec)
{
	fs_rig_spec r;
	fs_error err;
	return fs_rig_from_spec(spec, &r, &err) ? NULL : r.backend;
}

/* The session's log: the file set with l, or a new one under $TMPDIR. */
static bool log_choose(tui_app *app, live_state *s)
{
	if (s->log[0]) {
		snprintf(s->log_path, sizeof s->log_path, "%s", s->log);
		return true;
	}
	const char *dir = getenv("TMPDIR");
	if (!dir || !*dir)
		dir = "/tmp";
	snprintf(s->log_path, sizeof s->log_path, "%s/flightstand-live-XXXXXX.log", dir);
	int fd = mkstemps(s->log_path, 4);
	if (fd < 0) {
		tui_msg(app, true, "log: cannot make a file in %s: %s (l sets one)", dir,
			strerror(errno));
		return false;
	}
	close(fd); /* the log writer truncates and writes it */
	return true;
}

static double firing_duration(const fs_config *c)
{
	return c->live.duration_s > 0 ? c->live.duration_s : c->run.duration_s;
}

/* y on "arm?": a new session, started and asked to arm; it holds at the
 * fire gate until f. */
static void arm_confirmed(tui_app *app, void *p)
{
	live_state *s = p;
	if (s->live)
		return;
	fs_error err;
	fs_error_clear(&err);
	fs_rig_spec spec;
	if (fs_rig_from_spec(s->backend, &spec, &err)) {
		tui_msg(app, true, "%s", err.msg);
		return;
	}
	if (!log_choose(app, s))
		return;
	fs_monitor_free(&s->mon);
	if (fs_monitor_create(FS_MONITOR_HZ, MON_CAPACITY, &s->mon, &err)) {
		tui_msg(app, true, "%s", err.msg);
		return;
	}
	*s->cfg = app->cfg;
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.rig = s->backend;
	o.log_path = s->log_path;
	o.check_timing = s->check_timing;
	o.paced = s->paced;
	o.monitor = s->mon;
	if (fs_live_create(s->cfg, &o, &s->live, &err) || fs_live_start(s->live, &err)) {
		fs_live_free(&s->live);
		tui_msg(app, true, "%s", err.msg);
		return;
	}
	fs_live_arm(s->live);
	s->fire_sent = false;
	s->session_paced = o.paced;
	s->duration_s = firing_duration(s->cfg);
	s->rate_hz = s->cfg->live.rate_hz;
	s->stage = FS_MON_OPENING;
	s->have_last = s->have_note = s->have_result = false;
	s->warm_overruns = 0;
	s->n_pts = 0;
	s->note[0] = '\0';
	s->sessions++;
	tui_msg(app, false, "session %d: warm-up and arming checks on %s", s->sessions,
		s->backend);
}

static void arm_ask(tui_app *app, live_state *s)
{
	if (s->live) {
		tui_msg(app, true, "a session is running: x aborts it");
		return;
	}
	tui_confirm(app, arm_confirmed, s, "arm the stand on %s at %g Hz for a %g s firing?",
		    s->backend, app->cfg.live.rate_hz, firing_duration(&app->cfg));
}

static bool session_live(const live_state *s)
{
	return s->live != NULL;
}

/* ------------------------------------------------------------- poll */

static void keep_point(live_state *s, const fs_monitor_sample *m)
{
	if (!isfinite(m->t_s) || s->n_pts >= PTS_MAX)
		return;
	if (s->n_pts == s->cap_pts) {
		size_t cap = s->cap_pts ? 2 * s->cap_pts : 1024;
		double *d = realloc(s->pts, cap * P_N * sizeof *d);
		if (!d)
			return;
		s->pts = d;
		s->cap_pts = cap;
	}
	double *row = s->pts + s->n_pts++ * P_N;
	row[P_T] = m->t_s;
	row[P_X0] = isfinite(m->x0_lo) ? m->x0_lo : m->x0_cmd;
	row[P_X0_HI] = isfinite(m->x0_hi) ? m->x0_hi : m->x0_cmd;
	row[P_F] = isfinite(m->F_lo) ? m->F_lo : m->F;
	row[P_F_HI] = isfinite(m->F_hi) ? m->F_hi : m->F;
	row[P_TI] = isfinite(m->T_lo) ? m->T_lo : m->T_ind;
	row[P_TI_HI] = isfinite(m->T_hi) ? m->T_hi : m->T_ind;
}

static void drain(tui_app *app, live_state *s)
{
	fs_monitor_sample m;
	while (s->mon && fs_monitor_pop(s->mon, &m)) {
		s->last = m;
		s->have_last = true;
		/* the warm-up's (the wait at the fire gate is not) */
		if (m.state == FS_LIVE_IDLE && s->stage <= FS_MON_WARMUP)
			s->warm_overruns = m.overruns;
		keep_point(s, &m);
	}
	if (s->mon && !s->have_note) {
		s->have_note = fs_monitor_get_note(s->mon, &s->fifo, s->note, sizeof s->note);
		if (s->have_note && s->note[0]) /* all of it: the Rig box clips it */
			tui_msg(app, false, "loop thread: %s", s->note);
	}
	if (s->live) {
		fs_monitor_stage was = s->stage;
		s->stage = fs_live_get_stage(s->live);
		if (s->stage == FS_MON_READY && was != FS_MON_READY)
			tui_msg(app, false, "session %d armed: f fires, x disarms%s%s",
				s->sessions,
				s->have_note && s->note[0] ? "; loop thread: " : "",
				s->have_note ? s->note : "");
	}
}

static void ended(tui_app *app, live_state *s)
{
	const fs_live_result *r = s->res;
	s->have_result = true;
	if (s->rc && !r->cycles)
		tui_msg(app, true, "%s", s->err.msg);
	else if (!r->armed && !s->paced && !strncmp(r->refusal, "timing", 6))
		tui_msg(app, true, "not fired: %s (this machine cannot hold the rate: c "
			"paces a demonstration)", r->refusal);
	else if (!r->armed)
		tui_msg(app, true, "not fired: %s", r->refusal);
	else if (r->trips)
		tui_msg(app, r->trip != FS_TRIP_ABORT && r->trip != FS_TRIP_ABORT_TUI,
			"TRIPPED: %s at t = %.4f s; ramped to hold",
			fs_trip_name(r->trip), r->trip_t_s);
	else if (s->rc)
		tui_msg(app, true, "%s", s->err.msg);
	else
		tui_msg(app, false, "firing done: x0 p-p %.5g %s, no trip",
			r->summary.x0_pp, tui_unit(s->cfg, "length"));
}

static int live_poll(tui_app *app, void *p)
{
	live_state *s = p;
	if (!s->live)
		return 0;
	drain(app, s);
	if (s->stage != FS_MON_ENDED)
		return TUI_REDRAW;
	/* ended: the wait returns at once */
	fs_error_clear(&s->err);
	s->rc = fs_live_wait(s->live, &s->err);
	*s->res = *fs_live_get_result(s->live);
	drain(app, s);
	fs_live_free(&s->live);
	s->stage = FS_MON_ENDED;
	ended(app, s);
	return TUI_REDRAW;
}

/* Busy while the session runs (the main loop then polls and redraws),
 * except, in the scripted mode, while it waits for the operator (armed,
 * at the fire gate, f not pressed): the script then sends its next key.
 * After f the stage stays at the gate until the session's control thread
 * takes the request, so a script's next key waits for the firing's end
 * rather than racing it. */
static bool live_busy(void *p)
{
	live_state *s = p;
	if (!session_live(s))
		return false;
	return !s->scripted || s->fire_sent || fs_live_get_stage(s->live) != FS_MON_READY;
}

/* ------------------------------------------------------------- draw */

/* The operator's one-word state and what follows it. */
static void state_text(const live_state *s, char *buf, size_t n, bool *alarm)
{
	*alarm = false;
	bool live = session_live(s);
	fs_live_state st = s->have_last ? (fs_live_state)s->last.state : FS_LIVE_IDLE;
	if (!live && !s->have_result) {
		snprintf(buf, n, "idle (a arms)");
		return;
	}
	if (!live && !s->res->armed) {
		*alarm = true;
		snprintf(buf, n, "not fired (refused)");
		return;
	}
	switch (st) {
	case FS_LIVE_IDLE:
		if (live && s->stage == FS_MON_READY)
			snprintf(buf, n, "ARMED: f fires, x disarms");
		else
			snprintf(buf, n, "%s", live ? fs_monitor_stage_name(s->stage) : "idle");
		return;
	case FS_LIVE_ARMED: snprintf(buf, n, "ARMED: igniting"); return;
	case FS_LIVE_FIRING: snprintf(buf, n, "FIRING"); return;
	case FS_LIVE_DONE:
		snprintf(buf, n, live ? "done: ramping to hold" : "done, at hold");
		return;
	case FS_LIVE_TRIPPED:
		*alarm = true;
		snprintf(buf, n, "TRIPPED: ramping to hold");
		return;
	case FS_LIVE_SAFE:
		*alarm = true;
		snprintf(buf, n, "TRIPPED, safe at hold");
		return;
	default: snprintf(buf, n, "?"); return;
	}
}

static void row(int y, int x, int w, attr_t a, const char *label, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 6, 7)))
#endif
	;

static void row(int y, int x, int w, attr_t a, const char *label, const char *fmt, ...)
{
	char v[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(v, sizeof v, fmt, ap);
	va_end(ap);
	/* labels of up to 7 letters in 9 columns; the value keeps a blank
	   column before the box's border, so nothing reads as cut */
	tui_print(y, x, 9, 0, "%s", label);
	tui_print(y, x + 9, w - 10, a, "%s", v);
}

static void draw_rig(tui_app *app, live_state *s, tui_rect r)
{
	tui_box(app, r, "Rig");
	tui_rect in = tui_inner(r);
	const fs_config *c = session_live(s) || s->have_result ? s->cfg : &app->cfg;
	int y = in.y, end = in.y + in.h;
	char st[96], b[32];
	bool alarm;
	if (y < end)
		row(y++, in.x, in.w, 0, "backend", "%s  (b)", s->backend);
	if (y < end)
		row(y++, in.x, in.w, 0, "rate", "%s Hz, %g s, %s (c)", tui_num(b, sizeof b,
		    c->live.rate_hz, 6), firing_duration(c), s->paced ? "paced" : "real time");
	state_text(s, st, sizeof st, &alarm);
	if (y < end)
		row(y++, in.x, in.w, A_BOLD | (alarm ? tui_color(app, TUI_C_ERROR)
		    : tui_color(app, TUI_C_OK)), "state", "%s", st);
	if (y < end) {
		fs_trip t = s->have_last ? (fs_trip)s->last.trip : FS_TRIP_NONE;
		if (t != FS_TRIP_NONE)
			row(y++, in.x, in.w, A_BOLD, "trip", "%s: %s", fs_trip_name(t),
			    s->last.state == FS_LIVE_SAFE ? "ramped to hold" : "ramping to hold");
		else
			row(y++, in.x, in.w, 0, "trip", "none");
	}
	if (y < end) {
		if (!s->have_note)
			row(y++, in.x, in.w, 0, "thread", "-");
		else /* the whole note went to the status line */
			row(y++, in.x, in.w, s->fifo ? 0 : A_BOLD, "thread", "%s%s",
			    s->fifo ? "SCHED_FIFO" : "normal, SCHED_FIFO refused",
			    s->fifo && s->note[0] ? " (note below)" : "");
	}
	if (y < end)
		row(y++, in.x, in.w, 0, "checks", "timing %s (t), margins on",
		    s->check_timing ? "on" : "OFF");
	if (y < end) {
		const char *lp = session_live(s) || s->have_result ? s->log_path : s->log;
		int room = in.w - 10 - 5, n = (int)strlen(lp); /* as row() leaves it */
		if (!*lp)
			row(y++, in.x, in.w, 0, "log", "new file in $TMPDIR  (l)");
		else if (n <= room)
			row(y++, in.x, in.w, 0, "log", "%s  (l)", lp);
		else /* the file's name matters more than its directory */
			row(y++, in.x, in.w, 0, "log", "...%s  (l)", lp + n - (room - 3));
	}
}

/* The interlocks: each one's state and what the monitor measured. */
static void draw_interlocks(tui_app *app, live_state *s, tui_rect r)
{
	tui_box(app, r, "Interlocks");
	tui_rect in = tui_inner(r);
	const fs_config *c = session_live(s) || s->have_result ? s->cfg : &app->cfg;
	const fs_monitor_sample *m = s->have_last ? &s->last : NULL;
	double h = 1.0 / c->live.rate_hz;
	for (int t = 1, y = in.y; t < FS_TRIP_COUNT && y < in.y + in.h; t++, y++) {
		if (t == FS_TRIP_ABORT_TUI) { /* the abort's row holds both */
			y--;
			continue;
		}
		bool tripped = m && (m->trip == t || (t == FS_TRIP_ABORT &&
						      m->trip == FS_TRIP_ABORT_TUI));
		bool warn = false; /* not OK, not tripped */
		char d[64] = "", a[24], b[24];
		switch (t) {
		case FS_TRIP_STALE:
			if (m) snprintf(d, sizeof d, "%llu late", (unsigned long long)m->late);
			break;
		case FS_TRIP_FORCE:
			if (m) snprintf(d, sizeof d, "|F| %s / %s", tui_num(a, sizeof a, m->F_abs_max, 4),
					tui_num(b, sizeof b, fmin(c->live.force_limit,
					c->live.load_cell_rating), 4));
			break;
		case FS_TRIP_STROKE:
			if (m) snprintf(d, sizeof d, "%s / %s", tui_num(a, sizeof a, m->cmd_dev_max, 3),
					tui_num(b, sizeof b, c->live.stroke, 3));
			break;
		case FS_TRIP_RATE:
			if (m) snprintf(d, sizeof d, "%s / %s", tui_num(a, sizeof a,
					m->cmd_step_max, 2), tui_num(b, sizeof b,
					c->live.rate_limit * h, 2));
			break;
		case FS_TRIP_OVERRUN:
			/* overruns in the warm-up refuse arming (timing check) */
			warn = s->warm_overruns > 0;
			if (m && warn)
				snprintf(d, sizeof d, "%llu warm-up",
					 (unsigned long long)s->warm_overruns);
			else if (m)
				snprintf(d, sizeof d, "%llu (%s)", (unsigned long long)m->overruns,
					 c->live.overrun_policy == FS_OVERRUN_TRIP ? "policy trip"
					 : "tolerated");
			break;
		default: break;
		}
		tui_print(y, in.x, 13, 0, "%s", fs_trip_name((fs_trip)t));
		attr_t at = tripped ? A_BOLD | A_REVERSE | tui_color(app, TUI_C_ERROR)
			    : warn ? A_BOLD | tui_color(app, TUI_C_ERROR) : tui_color(app, TUI_C_OK);
		tui_print(y, in.x + 13, 7, at, "%s", tripped ? "TRIPPED" : warn ? "NOT OK" : "OK");
		tui_print(y, in.x + 21, in.w - 21, 0, "%s", d);
	}
}

/* A box of rows lines of content in r, or, when r has not the room, its
 * title and a summary on one line (bold title): false then.  The summary
 * is the n parts, joined by ", ", as many whole ones as fit: a number is
 * never cut. */
static bool box_or_line(tui_app *app, tui_rect r, const char *title, int rows,
			const char *const *part, int n)
{
	if (r.h >= rows + 2) {
		tui_box(app, r, title);
		return true;
	}
	if (r.h < 1)
		return false;
	tui_print(r.y, r.x, r.w, A_BOLD, "%s:", title);
	int x = (int)strlen(title) + 2, room = r.w - x;
	char sum[160] = "";
	size_t used = 0;
	for (int i = 0; i < n; i++) {
		size_t l = strlen(part[i]) + (used ? 2 : 0);
		if ((int)(used + l) > room || used + l >= sizeof sum)
			break;
		used += (size_t)snprintf(sum + used, sizeof sum - used, "%s%s",
					 used ? ", " : "", part[i]);
	}
	tui_print(r.y, r.x + x, room, 0, "%s", sum);
	return false;
}

static void draw_counters(tui_app *app, live_state *s, tui_rect r)
{
	const fs_monitor_sample *m = s->have_last ? &s->last : NULL;
	unsigned long long z = 0;
	char p[4][40];
	snprintf(p[0], sizeof p[0], "lost %llu", m ? (unsigned long long)m->lost : z);
	snprintf(p[1], sizeof p[1], "late %llu", m ? (unsigned long long)m->late : z);
	snprintf(p[2], sizeof p[2], "overruns %llu", m ? (unsigned long long)m->overruns : z);
	snprintf(p[3], sizeof p[3], "%llu cycles", m ? (unsigned long long)m->records : z);
	const char *const part[4] = {p[0], p[1], p[2], p[3]};
	if (!box_or_line(app, r, "Counters", COUNT_H - 2, part, 4))
		return;
	tui_rect in = tui_inner(r);
	int y = in.y, end = in.y + in.h;
	if (y < end)
		row(y++, in.x, in.w, 0, "cycles", "%llu", m ? (unsigned long long)m->records : z);
	if (y < end)
		row(y++, in.x, in.w, 0, "lost", "%llu (log ring full)",
		    m ? (unsigned long long)m->lost : z);
	if (y < end)
		row(y++, in.x, in.w, 0, "late", "%llu (no new rig sample)",
		    m ? (unsigned long long)m->late : z);
	if (y < end)
		row(y++, in.x, in.w, 0, "overruns", "%llu", m ? (unsigned long long)m->overruns : z);
	if (y < end) {
		if (m)
			row(y++, in.x, in.w, 0, "latency", "%.1f us now, %.1f us max",
			    m->latency_ns * 1e-3, m->latency_max_ns * 1e-3);
		else
			row(y++, in.x, in.w, 0, "latency", "-");
	}
	if (y < end)
		row(y++, in.x, in.w, 0, "monitor", "%zu points, %llu dropped", s->n_pts,
		    m ? (unsigned long long)m->dropped : z);
}

/* "N min" / "N h" / "N d" since the time stamp t (s since 1970 UTC). */
static const char *age_text(char *b, size_t n, double t)
{
	double age = difftime(time(NULL), (time_t)t);
	if (age < 5400)
		snprintf(b, n, "%.0f min ago", fmax(age, 0) / 60);
	else if (age < 172800)
		snprintf(b, n, "%.0f h ago", age / 3600);
	else
		snprintf(b, n, "%.0f d ago", age / 86400);
	return b;
}

/* The computer in use, what it knows of the rig (identified or
 * calibrated, with its age) and the sampled loop it closes. */
static void draw_computer(tui_app *app, live_state *s, tui_rect r)
{
	const fs_config *c = session_live(s) || s->have_result ? s->cfg : &app->cfg;
	const fs_live_result *res = s->res;
	bool cal = s->have_result && !session_live(s) && res->calibrated;
	char b[24], b2[24], b3[32], p[3][48];
	const char *who = fs_live_computer_names[c->live.computer];
	double kom = cal ? res->kom_calibrated : c->live.kom > 0 ? c->live.kom : c->model.kom;
	bool ident = c->live.identified > 0;
	snprintf(p[0], sizeof p[0], "%s", who);
	snprintf(p[1], sizeof p[1], "rho %s", s->have_loop ? tui_num(b2, sizeof b2,
		 s->loop.rho, 6) : "-");
	snprintf(p[2], sizeof p[2], "K_om %s%s", tui_num(b, sizeof b, kom, 6),
		 cal ? " calibrated" : ident ? " identified" : "");
	const char *const part[3] = {p[0], p[1], p[2]};
	if (!box_or_line(app, r, "Computer", COMP_H - 2, part, 3))
		return;
	tui_rect in = tui_inner(r);
	int y = in.y, end = in.y + in.h;
	if (y < end)
		row(y++, in.x, in.w, 0, "computer", "%s, delay %ld%s", who,
		    c->live.delay_samples, c->live.calibrate ? ", calibrates" : "");
	if (y < end) {
		if (cal)
			row(y++, in.x, in.w, 0, "K_om", "%s calibrated", tui_num(b, sizeof b, kom, 6));
		else if (c->live.kom > 0 && ident)
			row(y++, in.x, in.w, 0, "K_om", "%s ident. %s", tui_num(b, sizeof b, kom, 6),
			    age_text(b3, sizeof b3, c->live.identified));
		else
			row(y++, in.x, in.w, 0, "K_om", "%s %s", tui_num(b, sizeof b, kom, 6),
			    c->live.kom > 0 ? "(live.kom)" : "strut, not ident.");
	}
	if (y < end) {
		if (c->actuator.kind == FS_ACT_SECOND_ORDER)
			row(y++, in.x, in.w, 0, "servo", "%s Hz, zeta %s%s%s",
			    tui_num(b, sizeof b, c->actuator.bandwidth_hz, 4),
			    tui_num(b2, sizeof b2, c->actuator.zeta, 3), ident ? ", " : "",
			    ident ? age_text(b3, sizeof b3, c->live.identified) : "");
		else
			row(y++, in.x, in.w, 0, "servo", "ideal actuator");
	}
	if (s->loop_err[0]) {
		if (y < end)
			row(y++, in.x, in.w, tui_color(app, TUI_C_ERROR), "loop", "%s", s->loop_err);
		return;
	}
	if (y < end && s->have_loop)
		row(y++, in.x, in.w, A_BOLD | tui_color(app, s->loop.stable ? TUI_C_OK
		    : TUI_C_ERROR), "poles", "%s +-%sj rad/s",
		    tui_num(b, sizeof b, s->loop.pole_re, 4), tui_num(b2, sizeof b2,
		    fabs(s->loop.pole_im), 4));
	if (y < end && s->have_loop) {
		tui_num(b3, sizeof b3, s->loop.rho, 6);
		if (isfinite(s->loop_tc))
			row(y++, in.x, in.w, 0, "critical", "%s Hz, rho %s",
			    tui_num(b, sizeof b, 1 / s->loop_tc, 4), b3);
		else
			row(y++, in.x, in.w, 0, "critical", "%s, rho %s", s->loop.stable
			    ? "below 10 Hz" : "above live.rate", b3);
	}
}

/* The sampled loop of the preset's computer at live.rate and
 * live.delay_samples (sampledloop.h) and its critical period: the first
 * unstable period of a geometric scan from that period to 0.1 s (24
 * steps; the loop need not lose stability only once), then bisection to
 * 1 %.  On the TUI's thread when the preset changed: never the loop's. */
static void live_update(tui_app *app, void *p)
{
	live_state *s = p;
	if (s->loop_gen == app->gen)
		return;
	s->loop_gen = app->gen;
	const fs_config *c = &app->cfg;
	double h = 1 / c->live.rate_hz;
	long d = c->live.delay_samples;
	fs_error err;
	s->have_loop = false;
	s->loop_err[0] = '\0';
	s->loop_tc = NAN;
	if (fs_sampledloop_eval(c, h, d, &s->loop, &err)) {
		snprintf(s->loop_err, sizeof s->loop_err, "%.150s", err.msg);
		return;
	}
	s->have_loop = true;
	double lo = h, tc;
	for (int i = 1; s->loop.stable && i <= 24; i++) {
		double hi = h * pow(0.1 / h, i / 24.0);
		fs_sampledloop r;
		if (fs_sampledloop_eval(c, hi, d, &r, &err))
			return;
		if (!r.stable) {
			if (fs_sampledloop_critical(c, d, lo, hi, 1e-2, &tc, &err) == FS_OK)
				s->loop_tc = tc;
			return;
		}
		lo = hi;
	}
}

static void draw_strip(tui_app *app, live_state *s, tui_rect r, int col,
		       const char *name, const char *unit, bool last, int color)
{
	tui_print(r.y, r.x, r.w, A_BOLD, " %s [%s] ", name, unit);
	tui_series se[2] = {{NULL, NULL, 0, P_N, color, '*'}, {NULL, NULL, 0, P_N, color, '*'}};
	for (int k = 0; k < 2 && s->n_pts; k++) {
		se[k].x = s->pts + P_T;
		se[k].y = s->pts + col + k; /* low, high */
		se[k].n = s->n_pts;
	}
	double tmax = s->duration_s > 0 ? s->duration_s : 1;
	if (s->n_pts && s->pts[(s->n_pts - 1) * P_N + P_T] > tmax)
		tmax = s->pts[(s->n_pts - 1) * P_N + P_T];
	tui_axes ax = {0, tmax, 0, 0, false, last, NULL, last ? "t [s]" : NULL};
	tui_chart_lines(app, (tui_rect){r.y + 1, r.x, r.h - 1, r.w}, se, s->n_pts ? 2 : 0, &ax);
}

static void draw_charts(tui_app *app, live_state *s, tui_rect r)
{
	const fs_config *c = session_live(s) || s->have_result ? s->cfg : &app->cfg;
	if (s->duration_s <= 0)
		s->duration_s = firing_duration(c);
	int h = r.h / 3;
	const char *len = tui_unit(c, "length"), *force = tui_unit(c, "force");
	draw_strip(app, s, (tui_rect){r.y, r.x, h, r.w}, P_X0, "x0 command", len, false, TUI_C_S1);
	draw_strip(app, s, (tui_rect){r.y + h, r.x, h, r.w}, P_F, "F", force, false, TUI_C_S2);
	draw_strip(app, s, (tui_rect){r.y + 2 * h, r.x, r.h - 2 * h, r.w}, P_TI, "T_ind",
		   force, true, TUI_C_S3);
}

static void draw_latency(tui_app *app, live_state *s, tui_rect r)
{
	tui_box(app, r, "Wake latency");
	tui_rect in = tui_inner(r);
	if (session_live(s) ? s->session_paced : s->paced) {
		/* cycles back to back, then a sleep: no period to be late for */
		tui_print(in.y, in.x, in.w, 0, "paced simulated time:");
		tui_print(in.y + 1, in.x, in.w, 0, "no real-time latency");
		return;
	}
	static const double edge[] = FS_MONITOR_LAT_EDGES_US;
	const fs_monitor_sample *m = s->have_last ? &s->last : NULL;
	uint64_t top = 0;
	for (int k = 0; m && k < FS_MONITOR_LAT_BINS; k++)
		if (m->lat_bin[k] > top)
			top = m->lat_bin[k];
	int bar_w = in.w - 17;
	for (int k = 0; k < FS_MONITOR_LAT_BINS && k < in.h; k++) {
		char lab[48];
		if (k == 0)
			snprintf(lab, sizeof lab, "<%g us", edge[0]);
		else if (k == FS_MONITOR_LAT_BINS - 1)
			snprintf(lab, sizeof lab, ">=%g", edge[k - 1]);
		else
			snprintf(lab, sizeof lab, "%g-%g", edge[k - 1], edge[k]);
		int y = in.y + k;
		tui_print(y, in.x, 8, 0, "%7s", lab);
		uint64_t n = m ? m->lat_bin[k] : 0;
		int w = top && bar_w > 0 ? (int)((double)n / (double)top * bar_w + 0.5) : 0;
		if (n && w == 0)
			w = 1;
		for (int i = 0; i < w; i++) {
			if (app->ascii)
				mvaddch(y, in.x + 8 + i, '#');
			else
				tui_put_wc(y, in.x + 8 + i, L'█', tui_color(app, TUI_C_S4));
		}
		tui_print(y, in.x + in.w - 8, 7, 0, "%7llu", (unsigned long long)n);
	}
}

/* text over rows y.. of width w, at most rows, broken after a space
 * where there is one; returns the rows used */
static int wrap(int y, int x, int w, int rows, attr_t a, const char *text)
{
	int used = 0;
	while (*text && used < rows && w > 0) {
		int n = (int)strlen(text), k = n <= w ? n : w;
		if (n > w)
			for (int j = w; j > w / 2; j--)
				if (text[j] == ' ') {
					k = j;
					break;
				}
		tui_print(y + used++, x, w, a, "%.*s", k, text);
		text += k;
		while (*text == ' ')
			text++;
	}
	return used;
}

static void draw_summary(tui_app *app, live_state *s, tui_rect r)
{
	tui_box(app, r, "Firing");
	tui_rect in = tui_inner(r);
	int y = in.y, end = in.y + in.h;
	const fs_live_result *res = s->res;
	if (!s->have_result) {
		static const char *const idle[] = {
			"a     arm (asks y/n)", "f     fire, once armed",
			"x Esc abort: ramp to hold", "b     backend", "l     log file",
			"t     timing check on/off", "c     real time / paced"};
		if (session_live(s) && y < end)
			tui_print(y++, in.x, in.w, A_BOLD, "%s", fs_monitor_stage_name(s->stage));
		for (size_t i = 0; i < sizeof idle / sizeof idle[0] && y < end; i++)
			tui_print(y++, in.x, in.w - 1, 0, "%s", idle[i]); /* a blank before the border */
		return;
	}
	const fs_config *c = s->cfg;
	char b[32];
	if (!res->armed) {
		tui_print(y++, in.x, in.w, A_BOLD | tui_color(app, TUI_C_ERROR), "not fired:");
		wrap(y, in.x, in.w, end - y, 0, s->rc && !res->cycles ? s->err.msg : res->refusal);
		return;
	}
	if (res->trips && y < end)
		row(y++, in.x, in.w, A_BOLD, "trip", "%s, t %.4g s", fs_trip_name(res->trip),
		    res->trip_t_s);
	else if (y < end)
		row(y++, in.x, in.w, 0, "result", "%s", fs_live_state_name(res->state));
	if (res->have_summary) {
		if (y < end)
			row(y++, in.x, in.w, 0, "x0 p-p", "%s %s", tui_num(b, sizeof b,
			    res->summary.x0_pp, 6), tui_unit(c, "length"));
		if (y < end)
			row(y++, in.x, in.w, 0, "F max", "%s %s", tui_num(b, sizeof b,
			    res->summary.F_max, 6), tui_unit(c, "force"));
		if (y < end)
			row(y++, in.x, in.w, 0, "T_ind err", "%.3g %% of peak",
			    100 * res->summary.T_ind_err_rel);
	}
	if (y < end)
		row(y++, in.x, in.w, 0, "samples", "%llu, lost %llu",
		    (unsigned long long)res->firing_samples,
		    (unsigned long long)res->lost_samples);
	if (y < end)
		tui_print(y++, in.x, in.w, 0, "log:");
	if (y < end)
		wrap(y, in.x, in.w, end - y, A_BOLD, s->log_path);
}

static void live_draw(tui_app *app, void *p, tui_rect r)
{
	live_state *s = p;
	/* the left column: the Rig and the Interlocks (every interlock but
	   the TUI's abort, which shares the abort's row) in full, then the
	   Computer and the Counters, each a one-line summary when the
	   column has not the room for its box */
	int lw = LEFT_W, rig_h = 9, il_h = FS_TRIP_COUNT;
	int left = r.h - rig_h - il_h;
	int comp_h = left >= COMP_H + 1 ? COMP_H : left > 0 ? 1 : 0;
	int cnt_h = left - comp_h;
	tui_rect rig = {r.y, r.x, rig_h, lw};
	tui_rect il = {r.y + rig_h, r.x, il_h, lw};
	tui_rect comp = {r.y + rig_h + il_h, r.x, comp_h, lw};
	tui_rect cnt = {r.y + rig_h + il_h + comp_h, r.x, cnt_h, lw};
	draw_rig(app, s, rig);
	draw_interlocks(app, s, il);
	if (comp_h > 0)
		draw_computer(app, s, comp);
	if (cnt_h > 0)
		draw_counters(app, s, cnt);
	int rx = r.x + lw + 1, rw = r.w - lw - 1;
	int bh = r.h > 2 * BOTTOM_H ? BOTTOM_H : r.h / 2;
	int lat_w = rw - LAT_W >= 28 ? LAT_W : rw / 2; /* 80 columns: halves */
	draw_charts(app, s, (tui_rect){r.y, rx, r.h - bh, rw});
	draw_latency(app, s, (tui_rect){r.y + r.h - bh, rx, bh, lat_w});
	draw_summary(app, s, (tui_rect){r.y + r.h - bh, rx + lat_w, bh, rw - lat_w});
}

/* The strip charts as a figure for the plot key: each channel's low and
 * high over the monitor's windows. */
static bool live_plot(tui_app *app, void *p, plot_figure *fig)
{
	live_state *s = p;
	if (!s->n_pts)
		return false;
	const fs_config *c = s->cfg;
	snprintf(s->plot_title, sizeof s->plot_title, "%.200s (%.200s, session %d)",
		 app->cfg.name[0] ? app->cfg.name : app->path, s->backend, s->sessions);
	*fig = (plot_figure){ .title = s->plot_title };
	static const char *const name[3] = {"x0 command", "F", "T_ind"};
	const int col[3] = {P_X0, P_F, P_TI};
	for (int i = 0; i < 3; i++) {
		plot_panel *pn = &fig->p[fig->n++];
		snprintf(s->plot_lab[i], sizeof s->plot_lab[i], "%s [%s]", name[i],
			 tui_unit(c, i ? "force" : "length"));
		pn->xlabel = "t [s]";
		pn->ylabel = s->plot_lab[i];
		plot_add(pn, "low", s->pts + P_T, s->pts + col[i], s->n_pts, P_N, PLOT_LINE);
		plot_add(pn, "high", s->pts + P_T, s->pts + col[i] + 1, s->n_pts, P_N, PLOT_LINE);
	}
	return true;
}

/* ---------------------------------------------------------- actions */

static int live_action(tui_app *app, void *p, tui_action a)
{
	live_state *s = p;
	bool live = session_live(s);
	switch ((int)a) {
	case ACT_ARM: arm_ask(app, s); break;
	case ACT_FIRE:
		if (live && fs_live_get_stage(s->live) == FS_MON_READY) {
			fs_live_fire(s->live);
			s->fire_sent = true;
			tui_msg(app, false, "fire: ignition");
		} else if (live) {
			tui_msg(app, true, "not armed yet: %s", fs_monitor_stage_name(s->stage));
		} else {
			tui_msg(app, true, "not armed: a arms first");
		}
		break;
	case ACT_ABORT:
		if (!live) {
			tui_msg(app, true, "nothing to abort");
			break;
		}
		fs_live_abort_as(s->live, FS_TRIP_ABORT_TUI);
		tui_msg(app, false, "ABORT: the command ramps to hold at %g %s/s",
			s->cfg->live.rate_limit, tui_unit(s->cfg, "length"));
		break;
	case ACT_BACKEND:
		if (live)
			return tui_msg(app, true, "a session is running"), TUI_REDRAW;
		tui_edit_begin(app, TAG_BACKEND, s->backend, NULL, "backend (%s)",
			       fs_rig_spec_list());
		break;
	case ACT_LOG:
		if (live)
			return tui_msg(app, true, "a session is running"), TUI_REDRAW;
		tui_edit_begin(app, TAG_LOG, s->log, tui_complete_path,
			       "log file (empty: a new file in $TMPDIR)");
		break;
	case ACT_TIMING:
		s->check_timing = !s->check_timing;
		tui_msg(app, false, s->check_timing ? "timing check on: arming is refused "
			"on warm-up overruns or latency" : "timing check OFF: arms on a "
			"loaded machine (overruns still counted)");
		break;
	case ACT_CLOCK:
		if (live)
			return tui_msg(app, true, "a session is running"), TUI_REDRAW;
		if (!s->paced && !(backend_of(s->backend) &&
				   (backend_of(s->backend)->flags & FS_RIG_LOCKSTEP)))
			return tui_msg(app, true, "paced: only the sim and replay rigs run "
				       "in lockstep"), TUI_REDRAW;
		s->paced = !s->paced;
		tui_msg(app, false, s->paced ? "paced: the loop runs on simulated time, "
			"paced to the clock (a demonstration: no timing figures, no "
			"overruns)" : "real time: the loop runs on the clock's periods");
		break;
	default: return 0;
	}
	return TUI_REDRAW;
}

static int live_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	live_state *s = p;
	if (tag == TAG_BACKEND) {
		const fs_rig_backend *b = backend_of(text);
		if (!b)
			return tui_msg(app, true, "backend '%s': expected %s", text,
				       fs_rig_spec_list()), TUI_REDRAW;
		snprintf(s->backend, sizeof s->backend, "%s", text);
		if (s->paced && !(b->flags & FS_RIG_LOCKSTEP)) {
			/* paced needs a lock-step rig the screen can vouch for */
			s->paced = false;
			tui_msg(app, false, "backend %s, real time (paced is for the sim "
				"and replay rigs)", s->backend);
		} else {
			tui_msg(app, false, "backend %s", s->backend);
		}
	} else if (tag == TAG_LOG) {
		snprintf(s->log, sizeof s->log, "%s", text);
		tui_msg(app, false, "log %s", s->log[0] ? s->log : "in a new file in $TMPDIR");
	}
	return TUI_REDRAW;
}

static const tui_binding live_keys[] = {
	{'a', ACT_ARM, "arm: warm-up and arming checks (asks y/n)"},
	{'f', ACT_FIRE, "fire, once armed"},
	{'x', ACT_ABORT, "abort: trip, ramp the command to hold (disarm)"},
	{27, ACT_ABORT, NULL},
	{'!', ACT_ABORT, NULL},
	{'b', ACT_BACKEND, "the rig: sim, udp:HOST:PORT or replay:FILE"},
	{'l', ACT_LOG, "the log file (empty: a new one in $TMPDIR)"},
	{'t', ACT_TIMING, "timing check on / off"},
	{'c', ACT_CLOCK, "real time / paced simulated time (a demonstration)"},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_live = {
	.keys = live_keys,
	.plot = live_plot,
	.name = "Live",
	.create = live_create,
	.destroy = live_destroy,
	.update = live_update,
	.draw = live_draw,
	.action = live_action,
	.edit_done = live_edit_done,
	.busy = live_busy,
	.poll = live_poll,
};
