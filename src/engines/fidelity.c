/*
 * fidelity.c - the stand against flight, per channel and per elastic mode
 * (fidelity.h, docs/fidelity.md).  The two runs go on two threads; at each
 * output sample the elastic part of every channel and the modal
 * coordinates on the flight mode shapes are taken from the run's state and
 * the system's right-hand side (the exact accelerations of the equations
 * integrated, not differences of samples).
 */
#include "engines/fidelity.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis/modes.h"
#include "sim/run.h"
#include "sim/system.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* |lambda| below this fraction of the largest is a rigid mode (modes.h) */
#define FIDELITY_RIGID_REL 1e-6

typedef struct {
	const fs_config *cfg;
	fs_mode mode;
	volatile const int *cancel;
	const double *phi; /* flight shapes, n_dof x n_dof, rigid one first */
	int n_dof, n_sig, n_modes;
	size_t ns;
	/* n_sig x ns: channel c at sig[c * ns + i], in float: a run's worth
	   of samples is what the comparison costs in memory (and first-touch
	   page faults), and 1e-7 relative is far below what it resolves */
	float *sig;
	double amp[FS_MAX_MASSES]; /* largest |eta_k| so far, k = 1.. */
	fs_status st;
	fs_error err;
} side;

double fs_fidelity_predict(double mm, double mv, double e, double lhat)
{
	return 1 + e * (mm - lhat) / (mv + lhat);
}

/* Elastic parts of one sample into sig[.. * ns + i] (fidelity.h). */
static void sample(side *sd, const fs_system *sys, const int *ix, double t,
		   const double *y, const double *ydot, const double *row,
		   int cF, int cRb, size_t i)
{
	const fs_model *m = &sd->cfg->model;
	int nv = m->n_masses;
	double mm = fs_system_motor_mass(sys, t), mt = mm + fs_model_vehicle_mass(m);
	double xcm = mm * y[ix[0]], acm = mm * ydot[ix[1]];
	for (int j = 0; j < nv; j++) {
		xcm += m->masses[j].m * y[ix[2 + j]];
		acm += m->masses[j].m * ydot[ix[2 + nv + j]];
	}
	xcm /= mt;
	acm /= mt;
	double fi = row[cF] - (cRb >= 0 ? row[cRb] : 0.0);
	size_t ns = sd->ns;
	int c = 0;
	sd->sig[c++ * ns + i] = (float)fi;
	sd->sig[c++ * ns + i] = (float)(y[ix[0]] - xcm - fi / m->kom);
	sd->sig[c++ * ns + i] = (float)(ydot[ix[1]] - acm);
	for (int j = 0; j < nv; j++)
		sd->sig[c++ * ns + i] = (float)(ydot[ix[2 + nv + j]] - acm);
	/* eta_k = phi_k^T M x, positions in the assembly's order (vehicle,
	   then motor); shapes are M-orthogonal to the rigid mode, so x's
	   rigid part (the drift) drops out */
	int n = sd->n_dof;
	for (int k = 1; k <= sd->n_modes; k++) {
		const double *p = sd->phi + k * n;
		double eta = p[nv] * m->motor.m0 * y[ix[0]];
		for (int j = 0; j < nv; j++)
			eta += p[j] * m->masses[j].m * y[ix[2 + j]];
		if (fabs(eta) > sd->amp[k - 1])
			sd->amp[k - 1] = fabs(eta);
	}
}

/* State indices: x_m, v_m, q_<mass>..., p_<mass>... */
static void state_indices(const fs_system *sys, const fs_model *m, int *ix)
{
	char buf[FS_NAME_MAX + 4];
	ix[0] = fs_system_state_index(sys, "x_m");
	ix[1] = fs_system_state_index(sys, "v_m");
	for (int j = 0; j < m->n_masses; j++) {
		snprintf(buf, sizeof buf, "q_%s", m->masses[j].name);
		ix[2 + j] = fs_system_state_index(sys, buf);
		snprintf(buf, sizeof buf, "p_%s", m->masses[j].name);
		ix[2 + m->n_masses + j] = fs_system_state_index(sys, buf);
	}
}

static fs_status run_side_steps(side *sd, fs_run *run, double *ydot)
{
	const fs_system *sys = fs_run_system(run);
	const fs_trace *tr = fs_run_trace(run);
	int ix[2 + 2 * FS_MAX_MASSES];
	state_indices(sys, &sd->cfg->model, ix);
	int cF = fs_system_channel_index(sys, "F");
	int cRb = fs_system_channel_index(sys, "F_rb");
	fs_status st = fs_run_set_keep(run, FS_RUN_KEEP_LATEST, &sd->err);
	for (size_t i = 0; !st && !fs_run_done(run); i++) {
		if (sd->cancel && *sd->cancel)
			return fs_error_set(&sd->err, FS_ERR_CANCELLED,
					    "fidelity cancelled");
		if ((st = fs_run_step(run, &sd->err)))
			return st;
		const double *row = tr->data; /* FS_RUN_KEEP_LATEST: the latest sample */
		const double *y = fs_run_state(run);
		fs_system_rhs(row[0], y, ydot, (void *)sys);
		sample(sd, sys, ix, row[0], y, ydot, row, cF, cRb, i);
	}
	return st;
}

static void *run_side(void *arg)
{
	side *sd = arg;
	fs_run *run = NULL;
	double *ydot = NULL;
	sd->st = fs_run_create_keep(sd->cfg, sd->mode, FS_RUN_KEEP_LATEST, &run, &sd->err);
	if (!sd->st) {
		ydot = malloc(sizeof(double) * (size_t)fs_system_dim(fs_run_system(run)));
		sd->st = ydot ? run_side_steps(sd, run, ydot)
			      : fs_error_set(&sd->err, FS_ERR_NOMEM, "out of memory");
	}
	free(ydot);
	fs_run_free(&run);
	return NULL;
}

/* Lag L (samples, |L| <= lmax) maximising sum s[i] f[i − L], refined by a
 * parabola through the best three; 0 when out of memory. */
static double best_lag(const float *s, const float *f, size_t n, int lmax)
{
	double *c = malloc(sizeof(double) * (size_t)(2 * lmax + 1));
	if (!c)
		return 0;
	int bl = 0;
	for (int l = -lmax; l <= lmax; l++) {
		size_t lo = l > 0 ? (size_t)l : 0, hi = l < 0 ? n - (size_t)-l : n;
		const float *fl = f - l;
		double acc = 0;
		for (size_t i = lo; i < hi; i++)
			acc += (double)s[i] * fl[i];
		c[l + lmax] = acc;
		if (l == -lmax || acc > c[bl + lmax])
			bl = l;
	}
	double lag = bl;
	if (bl > -lmax && bl < lmax) {
		double cm = c[bl + lmax - 1], c0 = c[bl + lmax], cp = c[bl + lmax + 1];
		double den = cm - 2 * c0 + cp;
		if (den < 0)
			lag += 0.5 * (cm - cp) / den;
	}
	free(c);
	return lag;
}

static void channel_stats(const float *s, const float *f, size_t n, double dt,
			  double lag_max_s, fs_fidelity_channel *c)
{
	double slo = INFINITY, shi = -INFINITY, flo = INFINITY, fhi = -INFINITY;
	double ss = 0, ff = 0, dd = 0;
	for (size_t i = 0; i < n; i++) {
		double a = s[i], b = f[i];
		if (a < slo) slo = a;
		if (a > shi) shi = a;
		if (b < flo) flo = b;
		if (b > fhi) fhi = b;
		ss += a * a;
		ff += b * b;
		dd += (a - b) * (a - b);
	}
	c->stand_peak = fmax(fabs(slo), fabs(shi));
	c->flight_peak = fmax(fabs(flo), fabs(fhi));
	c->stand_pp = shi - slo;
	c->flight_pp = fhi - flo;
	c->stand_rms = sqrt(ss / (double)n);
	c->flight_rms = sqrt(ff / (double)n);
	c->ratio_peak = c->stand_peak / c->flight_peak;
	c->ratio_pp = c->stand_pp / c->flight_pp;
	c->ratio_rms = c->stand_rms / c->flight_rms;
	c->nrmse = sqrt(dd / (double)n) / c->flight_rms;
	int lmax = (int)ceil(lag_max_s / dt);
	if ((size_t)lmax * 4 > n)
		lmax = (int)(n / 4);
	c->lag_s = best_lag(s, f, n, lmax) * dt;
}

static void channel_names(const fs_config *cfg, fs_fidelity *out)
{
	bool si = cfg->model.units == FS_UNITS_N_M_S;
	const char *F = si ? "N" : "lbf", *L = si ? "m" : "in";
	const char *A = si ? "m/s^2" : "in/s^2";
	int c = 0;
	snprintf(out->ch[c].name, FS_FIDELITY_NAME_MAX, "F_interface");
	snprintf(out->ch[c++].unit, 16, "%s", F);
	snprintf(out->ch[c].name, FS_FIDELITY_NAME_MAX, "x0");
	snprintf(out->ch[c++].unit, 16, "%s", L);
	snprintf(out->ch[c].name, FS_FIDELITY_NAME_MAX, "xdd_m");
	snprintf(out->ch[c++].unit, 16, "%s", A);
	for (int j = 0; j < cfg->model.n_masses; j++) {
		snprintf(out->ch[c].name, FS_FIDELITY_NAME_MAX, "xdd_%s",
			 cfg->model.masses[j].name);
		snprintf(out->ch[c++].unit, 16, "%s", A);
	}
	out->n_channels = c;
}

/* Frequencies and damping of each elastic flight shape on both systems,
 * from the eigenvalues of the equations integrated (modes.h). */
static fs_status mode_table(const fs_config *cfg, const double *omega,
			    fs_fidelity *out, fs_error *err)
{
	fs_mode_list fl = {0}, st = {0};
	fs_status s = fs_modes_compute(cfg, FS_MODE_FLIGHT, 0, FIDELITY_RIGID_REL, &fl, err);
	if (!s)
		s = fs_modes_compute(cfg, FS_MODE_STAND, 0, FIDELITY_RIGID_REL, &st, err);
	double *sh = s ? NULL : malloc(sizeof(double) * 2 * (fl.n ? fl.n : 1));
	if (!s && !sh)
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		fs_modes_shift(&fl, &st, sh, sh + fl.n);
	for (int k = 0; !s && k < out->n_modes; k++) {
		fs_fidelity_mode *md = &out->mode[k];
		md->freq_shape_hz = omega[k + 1] / (2 * M_PI);
		long best = -1;
		for (size_t j = 0; j < fl.n; j++)
			if (fl.mode[j].kind == FS_MODE_KIND_OSCILLATORY &&
			    (best < 0 || fabs(fl.mode[j].freq_hz - md->freq_shape_hz) <
					 fabs(fl.mode[best].freq_hz - md->freq_shape_hz)))
				best = (long)j;
		md->freq_flight_hz = md->zeta_flight = NAN;
		md->freq_stand_hz = md->zeta_stand = NAN;
		if (best < 0)
			continue;
		md->freq_flight_hz = fl.mode[best].freq_hz;
		md->zeta_flight = fl.mode[best].zeta;
		md->freq_stand_hz = md->freq_flight_hz + sh[best];
		md->zeta_stand = md->zeta_flight + sh[fl.n + best];
	}
	free(sh);
	fs_modes_clear(&fl);
	fs_modes_clear(&st);
	return s;
}

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void fill(const fs_config *cfg, const side *sd, const double *omega,
		 fs_fidelity *out)
{
	double dt = 1.0 / cfg->run.output_rate_hz;
	size_t ns = sd[0].ns;
	/* a lag window wider than half the shortest period could lock on a
	   neighbouring cycle: a quarter of it, at most FS_FIDELITY_LAG_MAX_S */
	double wmax = out->n_modes ? omega[out->n_modes] : 0;
	double lag_max = wmax > 0 ? fmin(FS_FIDELITY_LAG_MAX_S, 0.25 * 2 * M_PI / wmax)
				  : FS_FIDELITY_LAG_MAX_S;
	out->lag_window_s = lag_max;
	channel_names(cfg, out);
	for (int c = 0; c < out->n_channels; c++)
		channel_stats(sd[0].sig + (size_t)c * ns, sd[1].sig + (size_t)c * ns,
			      ns, dt, lag_max, &out->ch[c]);
	for (int k = 0; k < out->n_modes; k++) {
		out->mode[k].amp_stand = sd[0].amp[k];
		out->mode[k].amp_flight = sd[1].amp[k];
		out->mode[k].amplitude_ratio = sd[0].amp[k] / sd[1].amp[k];
	}
}

static void predictions(const fs_config *cfg, fs_fidelity *out)
{
	const fs_model *m = &cfg->model;
	double mv = fs_model_vehicle_mass(m), m0 = m->motor.m0;
	double m1 = m0, est = cfg->reference.f * (1 + cfg->sensors.mass_error);
	fs_thrust *th = NULL;
	fs_error e2;
	if (!fs_thrust_create(&cfg->thrust, &th, &e2)) {
		/* a curve that never ends (a step) burns to the end of the run */
		double te = fmin(fs_thrust_burn_end(th), cfg->run.duration_s);
		m1 = fs_motor_mass(&m->motor, th, te);
		fs_thrust_free(&th);
	}
	bool comp = cfg->reference.compensation == FS_COMP_DALEMBERT;
	out->compensation = cfg->reference.compensation;
	out->e = cfg->reference.e;
	out->f = cfg->reference.f;
	out->mass_error = cfg->sensors.mass_error;
	out->mm_over_mv = m0 / mv;
	out->predicted_ratio = fs_fidelity_predict(m0, mv, out->e, comp ? est * m0 : 0);
	out->predicted_ratio_end = fs_fidelity_predict(m1, mv, out->e, comp ? est * m1 : 0);
}

fs_status fs_fidelity_compute(const fs_config *cfg, volatile const int *cancel,
			      fs_fidelity *out, fs_error *err)
{
	double t0 = now_ms();
	memset(out, 0, sizeof *out);
	int n = fs_model_dim(&cfg->model, FS_ASM_FLIGHT);
	int n_sig = 3 + cfg->model.n_masses;
	/* both sides' signals, within run.max_memory like a run's trace */
	double ns_d = floor(cfg->run.duration_s * cfg->run.output_rate_hz + 1e-9) + 1;
	double bytes = 2 * ns_d * n_sig * (double)sizeof(float);
	double limit = fs_config_memory_limit(cfg);
	if (!(bytes <= limit))
		return fs_error_set(err, FS_ERR_INPUT, "fidelity: the stand and flight "
				    "signals need %.3g MB (2 x %.0f samples x %d "
				    "channels x 4 bytes), over the limit of %.3g MB "
				    "(%s); lower run.output_rate or run.duration, or "
				    "raise run.max_memory (MB)", bytes / 1e6, ns_d,
				    n_sig, limit / 1e6, cfg->run.max_memory_mb > 0
				    ? "run.max_memory" : "half the physical memory");
	size_t ns = (size_t)ns_d;
	double *omega = malloc(sizeof(double) * (size_t)(n + n * n));
	if (!omega)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	fs_status s = fs_modes_shapes(&cfg->model, omega, omega + n, err);
	out->n_modes = n - 1;
	side sd[2];
	memset(sd, 0, sizeof sd);
	for (int k = 0; k < 2; k++) {
		sd[k] = (side){cfg, k ? FS_MODE_FLIGHT : FS_MODE_STAND, cancel,
			       omega + n, n, n_sig, out->n_modes, ns, NULL, {0}, FS_OK, {0}};
		sd[k].sig = malloc(sizeof(float) * ns * (size_t)n_sig);
		if (!sd[k].sig && !s)
			s = fs_error_set(err, FS_ERR_NOMEM, "out of memory for %zu samples", ns);
	}
	pthread_t th;
	bool threaded = !s && pthread_create(&th, NULL, run_side, &sd[1]) == 0;
	if (!s) {
		run_side(&sd[0]);
		if (threaded)
			pthread_join(th, NULL);
		else
			run_side(&sd[1]);
		for (int k = 0; k < 2 && !s; k++)
			if ((s = sd[k].st))
				*err = sd[k].err;
	}
	if (!s)
		s = mode_table(cfg, omega, out, err);
	if (!s) {
		fill(cfg, sd, omega, out);
		predictions(cfg, out);
	}
	free(sd[0].sig);
	free(sd[1].sig);
	free(omega);
	out->wall_ms = now_ms() - t0;
	return s;
}

const fs_fidelity_channel *fs_fidelity_channel_find(const fs_fidelity *out,
						    const char *name)
{
	for (int c = 0; c < out->n_channels; c++)
		if (strcmp(out->ch[c].name, name) == 0)
			return &out->ch[c];
	return NULL;
}
