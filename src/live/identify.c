/*
 * identify.c - the rig's K_om and servo from a chirp at hold (identify.h,
 * docs/live.md "Identifying the rig").
 *
 * The chirp: u(t) = hold + A w(t) sin(phi(t)), a logarithmic sweep from
 * f_lo to f_hi over the duration, w a half-cosine taper over its first and
 * last tenth (no step in the command), A small: a fiftieth of the stroke,
 * and a third of what the command-rate and actuator-velocity limits allow
 * at f_hi.  Every sample goes through the interlock's input checks and
 * every command through its stroke and rate checks (interlock.h); a trip
 * ramps the command back to hold and ends the run without estimates.
 */
#define _POSIX_C_SOURCE 200809L
#include "live/identify.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <nlopt.h>

#include "sim/expm.h"
#include "model/preset.h"
#include "live/rig.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define TARE_S 0.05   /* at hold before the chirp: the tare            */
#define SETTLE_S 0.05 /* at hold after it, still recorded              */
#define Z95 1.959963984540054

typedef struct {
	long n;            /* samples recorded                               */
	double h, hold;
	double *F, *a, *xa, *u; /* tared F and x_m'', the LVDT, the command  */
} record;

/* ------------------------------------------------------- the rig run */

static void pace(struct timespec *next, double h)
{
	long ns = (long)llround(h * 1e9);
	next->tv_nsec += ns;
	while (next->tv_nsec >= 1000000000L) {
		next->tv_nsec -= 1000000000L;
		next->tv_sec++;
	}
	clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, next, NULL);
}

static double taper(double x) /* x in [0, 1] */
{
	double e = 0.1;
	if (x < e)
		return 0.5 * (1 - cos(M_PI * x / e));
	if (x > 1 - e)
		return 0.5 * (1 - cos(M_PI * (1 - x) / e));
	return 1;
}

static fs_status run_rig(const fs_config *cfg, const fs_identify_opts *o,
			 fs_identify_result *r, record *rec, fs_error *err)
{
	fs_rig_spec spec;
	fs_status s = fs_rig_from_spec(o->rig ? o->rig : "sim", &spec, err);
	if (s)
		return s;
	const fs_rig_ops *ops = spec.backend->ops;
	double h = rec->h;
	fs_rig_params p = {o->rig_cfg ? o->rig_cfg : cfg, h, spec.arg, {0}, false};
	fs_rig_faults_none(&p.faults);
	bool lockstep = (spec.backend->flags & FS_RIG_LOCKSTEP) != 0;
	p.untimed = lockstep;
	void *rig = NULL;
	if ((s = ops->open(&rig, &p, err)))
		return s;
	if (ops->is_lockstep)
		lockstep = ops->is_lockstep(rig);
	if ((s = ops->start(rig, err))) {
		ops->close(rig);
		return s;
	}
	const fs_live_spec *l = &cfg->live;
	fs_ilock il;
	fs_ilock_init(&il, l, h);
	il.state = FS_LIVE_FIRING; /* the limits act: trips ramp to hold */
	long nt = (long)ceil(TARE_S / h), nc = rec->n - (long)ceil(SETTLE_S / h);
	double sF = 0, sa = 0, tF = 0, ta = 0, lastF = 0, lasta = 0, lastxa = NAN;
	long ntare = 0;
	struct timespec next;
	clock_gettime(CLOCK_MONOTONIC, &next);
	double f0 = r->f_lo_hz, f1 = r->f_hi_hz, T = (double)nc * h, lr = log(f1 / f0);
	long k = 0, j = -1;
	bool ended = false;
	while (!ended) {
		if (!lockstep)
			pace(&next, h);
		fs_rig_sample smp = {.x_a = NAN};
		fs_rig_read rr = ops->read(rig, &smp);
		if (rr == FS_RIG_END) {
			fs_ilock_trip(&il, FS_TRIP_RIG_FAULT, k);
			ended = true;
			break;
		}
		double F = smp.F - tF, a = smp.xdd_m - ta;
		bool fresh = false;
		fs_trip why = fs_ilock_check_input(&il, rr, &smp, k < nt ? 0 : F,
						   k < nt ? 0 : a, &fresh);
		if (rr == FS_RIG_FAULT && !r->fault[0])
			snprintf(r->fault, sizeof r->fault, "%s", ops->fault_text(rig));
		fs_ilock_trip(&il, why, k);
		double x0 = 0;
		if (k < nt) { /* the tare */
			if (rr == FS_RIG_NEW) {
				sF += smp.F;
				sa += smp.xdd_m;
				ntare++;
			}
			if (k == nt - 1 && ntare) {
				tF = sF / (double)ntare;
				ta = sa / (double)ntare;
			}
		} else if (il.state == FS_LIVE_FIRING && ++j < rec->n) {
			/* a missing sample holds the last one (as the live loop) */
			if (fresh || j == 0) {
				lastF = F;
				lasta = a;
				lastxa = smp.x_a - rec->hold;
			}
			rec->F[j] = lastF;
			rec->a[j] = lasta;
			rec->xa[j] = lastxa;
			if (j < nc) {
				double t = (double)j * h;
				double ph = 2 * M_PI * f0 * T / lr * (exp(lr * t / T) - 1);
				x0 = r->amplitude * taper(t / T) * sin(ph);
			}
			fs_trip c = fs_ilock_check_command(&il, x0);
			if (fs_ilock_trip(&il, c, k))
				x0 = 0;
			rec->u[j] = x0;
		} else if (il.state == FS_LIVE_FIRING) {
			il.state = FS_LIVE_DONE;
		}
		double cmd = fs_ilock_command(&il, x0);
		ops->write(rig, cmd);
		k++;
		ended = (il.state == FS_LIVE_SAFE || il.state == FS_LIVE_DONE) &&
			cmd == il.hold;
	}
	fs_error e2;
	ops->stop(rig, &e2);
	ops->close(rig);
	r->trip = il.trip;
	r->samples = rec->n;
	return FS_OK;
}

/* ----------------------------------------------------------- K_om */

/* dF = K (dx_m - dx_a), second differences: F_{j+1} - 2 F_j + F_{j-1} =
 * K (h^2/12 (a_{j+1} + 10 a_j + a_{j-1}) - (x_a,{j+1} - 2 x_a,j +
 * x_a,{j-1})), the motor's second difference from its measured
 * acceleration by Numerov's rule (exact to O((w h)^4 / 240)); no offset
 * survives the differences (the tare's, the motor's position and
 * velocity).  K by least squares through the origin. */
fs_status fs_identify_kom(const double *F, const double *a, const double *xa, long n,
			  double h, double *K_out, double *ci, double *rms_F)
{
	double h2 = h * h / 12, sxx = 0, sxy = 0, syy = 0;
	for (long j = 1; j + 1 < n; j++) {
		double y = F[j + 1] - 2 * F[j] + F[j - 1];
		double x = h2 * (a[j + 1] + 10 * a[j] + a[j - 1]) -
			   (xa[j + 1] - 2 * xa[j] + xa[j - 1]);
		sxx += x * x;
		sxy += x * y;
		syy += y * y;
	}
	if (!(sxx > 0) || n < 4)
		return FS_ERR_SOLVER;
	double K = sxy / sxx, sse = fmax(syy - K * sxy, 0);
	long m = n - 2;
	*K_out = K;
	if (ci)
		*ci = Z95 * sqrt(sse / (double)(m - 1) / sxx);
	if (rms_F)
		*rms_F = sqrt(sse / (double)m);
	return FS_OK;
}

static fs_status fit_kom(const record *rec, const double *xa, fs_identify_result *r,
			 fs_error *err)
{
	if (fs_identify_kom(rec->F, rec->a, xa, rec->n, rec->h, &r->kom, &r->kom_ci,
			    &r->rms_F))
		return fs_error_set(err, FS_ERR_SOLVER, "identify: the force record "
				    "does not determine K_om (no motion of the actuator?)");
	return FS_OK;
}

/* ---------------------------------------------------------- the servo */

typedef struct {
	const record *rec;
	long d;
	long evals;
} servo_fit;

/* x_a of the model (f_n Hz, zeta, delay d) driven by the recorded
 * commands, from rest at hold, into out (n); false if it cannot be made. */
static bool servo_sim(const record *rec, double fn, double zeta, long d, double *out)
{
	double w = 2 * M_PI * fn, A[4] = {0, 1, -w * w, -2 * zeta * w}, B[2] = {0, w * w};
	double P[4], G[2];
	if (fs_expm_hold(2, 1, A, B, rec->h, 0, P, G))
		return false;
	double x = 0, v = 0;
	for (long j = 0; j < rec->n; j++) {
		out[j] = x;
		double u = j - d >= 0 ? rec->u[j - d] : 0;
		double xn = P[0] * x + P[1] * v + G[0] * u;
		v = P[2] * x + P[3] * v + G[1] * u;
		x = xn;
	}
	return true;
}

static double sse_of(const record *rec, const double *m)
{
	double s = 0;
	for (long j = 0; j < rec->n; j++) {
		double e = rec->xa[j] - m[j];
		s += e * e;
	}
	return s;
}

static double *g_work; /* the model's x_a, n values (one fit at a time) */

static double servo_objective(unsigned np, const double *x, double *grad, void *data)
{
	(void)np;
	(void)grad;
	servo_fit *f = data;
	f->evals++;
	if (!servo_sim(f->rec, x[0], x[1], f->d, g_work))
		return HUGE_VAL;
	return sse_of(f->rec, g_work);
}

static fs_status fit_servo(const fs_config *cfg, const record *rec,
			   fs_identify_result *r, fs_error *err)
{
	long n = rec->n;
	double *m = malloc(sizeof(double) * (size_t)n * 3);
	if (!m)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	g_work = m;
	bool servo = cfg->actuator.kind == FS_ACT_SECOND_ORDER;
	double f_start = servo ? cfg->actuator.bandwidth_hz : r->f_hi_hz / 2;
	double z_start = servo ? cfg->actuator.zeta : 0.7;
	double best = HUGE_VAL, second = HUGE_VAL, bx[2] = {f_start, z_start};
	long bd = -1;
	fs_status s = FS_OK;
	for (long d = 0; d <= FS_IDENTIFY_MAX_DELAY && !s; d++) {
		servo_fit f = {rec, d, 0};
		nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, 2);
		if (!opt) {
			s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
			break;
		}
		double lo[2] = {0.2 * f_start, 0.02}, hi[2] = {fmin(5 * f_start, 0.45 / rec->h), 5};
		double x[2] = {f_start, z_start}, step[2] = {0.05 * f_start, 0.05}, val = 0;
		nlopt_set_lower_bounds(opt, lo);
		nlopt_set_upper_bounds(opt, hi);
		nlopt_set_initial_step(opt, step);
		nlopt_set_min_objective(opt, servo_objective, &f);
		nlopt_set_xtol_rel(opt, 1e-10);
		nlopt_set_maxeval(opt, 2000);
		nlopt_result nr = nlopt_optimize(opt, x, &val);
		nlopt_destroy(opt);
		if (nr < 0) {
			s = fs_error_set(err, FS_ERR_SOLVER, "identify: the servo fit at a "
					 "delay of %ld samples failed (NLopt %d)", d, (int)nr);
			break;
		}
		if (val < best) {
			second = best;
			best = val;
			bd = d;
			bx[0] = x[0];
			bx[1] = x[1];
		} else if (val < second) {
			second = val;
		}
	}
	if (!s) {
		/* the Gauss-Newton covariance at the optimum, J by central
		   differences */
		double *mp = m + n, *mm = m + 2 * n, J[2][2] = {{0}}, dx[2];
		dx[0] = 1e-6 * bx[0];
		dx[1] = 1e-6 * fmax(bx[1], 1e-3);
		double *col[2] = {NULL, NULL};
		col[0] = malloc(sizeof(double) * (size_t)n * 2);
		if (!col[0]) {
			free(m);
			return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		}
		col[1] = col[0] + n;
		for (int q = 0; q < 2; q++) {
			double xp[2] = {bx[0], bx[1]}, xm[2] = {bx[0], bx[1]};
			xp[q] += dx[q];
			xm[q] -= dx[q];
			servo_sim(rec, xp[0], xp[1], bd, mp);
			servo_sim(rec, xm[0], xm[1], bd, mm);
			for (long j = 0; j < n; j++)
				col[q][j] = (mp[j] - mm[j]) / (2 * dx[q]);
		}
		for (long j = 0; j < n; j++)
			for (int a = 0; a < 2; a++)
				for (int b = 0; b < 2; b++)
					J[a][b] += col[a][j] * col[b][j];
		free(col[0]);
		double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
		double s2 = best / (double)(n - 2);
		r->wn_hz = bx[0];
		r->zeta = bx[1];
		r->delay = bd;
		r->wn_ci_hz = det > 0 ? Z95 * sqrt(s2 * J[1][1] / det) : INFINITY;
		r->zeta_ci = det > 0 ? Z95 * sqrt(s2 * J[0][0] / det) : INFINITY;
		r->rms_xa = sqrt(best / (double)n);
		r->delay_contrast = best > 0 ? second / best : INFINITY;
		r->have_servo = true;
	}
	g_work = NULL;
	free(m);
	return s;
}

/* ------------------------------------------------------------- entry */

fs_status fs_identify_run(const fs_config *cfg, const fs_identify_opts *o,
			  fs_identify_result *r, fs_error *err)
{
	memset(r, 0, sizeof *r);
	r->delay = -1;
	const fs_live_spec *l = &cfg->live;
	double rate = o->rate_hz > 0 ? o->rate_hz : l->rate_hz;
	double dur = o->duration_s > 0 ? o->duration_s : 1.0;
	if (!(rate > 0) || !isfinite(rate) || !(dur > 0) || dur > 60)
		return fs_error_set(err, FS_ERR_INPUT, "identify: the rate must be "
				    "positive and the chirp 0 .. 60 s (got %g Hz, %g s)",
				    rate, dur);
	double h = 1.0 / rate;
	r->rate_hz = rate;
	double fn = cfg->actuator.kind == FS_ACT_SECOND_ORDER ? cfg->actuator.bandwidth_hz
							      : 100;
	r->f_lo_hz = 0.1 * fn;
	r->f_hi_hz = fmin(2 * fn, 0.1 * rate);
	double wh = 2 * M_PI * r->f_hi_hz;
	r->amplitude = fmin(0.02 * l->stroke,
			    fmin(l->rate_limit, l->velocity_limit) / (3 * wh));
	record rec = {0};
	rec.h = h;
	rec.hold = l->hold;
	rec.n = (long)ceil(dur / h) + (long)ceil(SETTLE_S / h);
	double *blk = calloc((size_t)rec.n * 5, sizeof(double));
	if (!blk)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	rec.F = blk;
	rec.a = blk + rec.n;
	rec.xa = blk + 2 * rec.n;
	rec.u = blk + 3 * rec.n;
	double *xa_k = blk + 4 * rec.n;
	fs_status s = run_rig(cfg, o, r, &rec, err);
	if (!s && r->trip) {
		free(blk);
		return fs_error_set(err, FS_ERR_RANGE, "identify: the interlock "
				    "tripped (%s)%s%s: no estimates", fs_trip_text(r->trip),
				    r->fault[0] ? ": " : "", r->fault);
	}
	bool lvdt = !s;
	for (long j = 0; !s && j < rec.n; j++)
		lvdt = lvdt && isfinite(rec.xa[j]);
	if (!s && lvdt)
		s = fit_servo(cfg, &rec, r, err);
	if (!s) {
		/* the actuator's position: the LVDT, else the command that acted
		   over the period ending at each sample (an ideal actuator) */
		long d = cfg->live.delay_samples;
		for (long j = 0; j < rec.n; j++)
			xa_k[j] = lvdt ? rec.xa[j] : j - 1 - d >= 0 ? rec.u[j - 1 - d] : 0;
		s = fit_kom(&rec, xa_k, r, err);
	}
	free(blk);
	return s;
}

fs_status fs_rig_config(const fs_config *cfg, const char *const *sets, int n,
			fs_config *out, fs_error *err)
{
	*out = *cfg;
	for (int i = 0; i < n; i++) {
		fs_status s = fs_preset_set_opt(out, sets[i], "--rig-set", err);
		if (s)
			return s;
	}
	return n ? fs_preset_finish(out, err) : FS_OK;
}
