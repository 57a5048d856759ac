/*
 * rig_sim.c - the simulated rig (rig.h, "sim"): the physical side of
 * Kroeger's stand (Figure 8-1, docs/design.md §4.2) in process.
 *
 *   motor       M_m(t) x_m'' = T(t) − F,   F = K_om (x_m − x_a)
 *   servo       x_a = u (ideal), or x_a'' = w² (u − x_a) − 2ζw x_a'
 *               (the preset's actuator:, as the offline stand has it)
 *               with the MB 30-15's limits as interlocks: the rig
 *               reports a fault when |x_a| reaches live.stroke or |x_a'|
 *               passes live.velocity_limit
 *   LVDT        x_a as it is (the actuator-position channel)
 *   command     u = the command written k samples earlier (transport
 *               delay), held between samples (zero-order hold)
 *   sensors     F_meas = (1 + force_scale) F + force_bias + n_F(t), and the
 *               same for x_m'' (the preset's sensors:, the smooth
 *               reproducible noise of noise.h, as system.c has it), then
 *               an ADC of adc_bits over ±force_range / ±accel_range
 *               (rounding, clipping)
 *
 * M_m(t) follows the impulse of the thrust curve (eq. 7.14).  Each read
 * advances the rig exactly one period with the command held, by the
 * offline stand's own stepper (discrete.h, fs_dstep with command_input:
 * the same matrices at the same mass nodes, the thrust as the polynomial
 * it is), so that live on the sim rig and an offline run with
 * run.computer: sampled step the same stand the same way; before
 * ignition the stand stands with no thrust at the full motor mass (one
 * more exact discretisation).  A run is deterministic and repeats bit for
 * bit.  Time 0 of the thrust curve is the first sample after ignite.
 */
#define _POSIX_C_SOURCE 200809L
#include "live/rig.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim/discrete.h"
#include "sim/noise.h"
#include "sim/system.h"
#include "model/thrust.h"

#define FS_SIM_MAX_DELAY 64

typedef struct {
	fs_system *sys;        /* the stand (run.mode stand)                */
	fs_dstep *ds;          /* its stepper, the command the rig's        */
	const fs_thrust *thrust; /* the system's                           */
	fs_deplete dep;
	double kom, h;
	bool servo;
	int ixm, ixa, iva;     /* x_m, and a servo's x_a, v_a, in y          */
	double *y;             /* the stand's state (fs_system_dim)         */
	/* the state read off y: motor x; servo x, v */
	double xm, xa, va;
	double hold;
	long n;         /* samples read so far                               */
	long n_ign;     /* the sample index of ignition, -1 before           */
	uint64_t seq;
	double cmd;     /* the last command written                          */
	double stroke, vmax; /* the servo's interlocks: |x_a|, |x_a'|          */
	double line[FS_SIM_MAX_DELAY + 1];
	long k;
	/* sensors */
	double sf, sa, bf, ba;
	fs_noise nf, na;       /* n_F(t), n_a(t) (noise.h)                  */
	double qf, qa, rf, ra; /* ADC steps and ranges (q = 0: none)        */
	fs_rig_faults fx;
	bool faulted;
	const char *fault;
} sim;

static void sensors_init(sim *s, const fs_config *c)
{
	const fs_sensor_spec *n = &c->sensors;
	s->sf = 1 + n->force_scale;
	s->sa = 1 + n->accel_scale;
	s->bf = n->force_bias;
	s->ba = n->accel_bias;
	fs_sensor_noises(n, &s->nf, &s->na);
	const fs_live_spec *l = &c->live;
	double levels = l->adc_bits > 0 ? ldexp(1.0, (int)l->adc_bits) : 0;
	s->rf = l->force_range;
	s->ra = l->accel_range;
	s->qf = levels > 0 ? 2 * s->rf / levels : 0;
	s->qa = levels > 0 ? 2 * s->ra / levels : 0;
}

static fs_status sim_open(void **self, const fs_rig_params *p, fs_error *err)
{
	*self = NULL;
	const fs_config *c = p->cfg;
	if (c->live.delay_samples > FS_SIM_MAX_DELAY)
		return fs_error_set(err, FS_ERR_INPUT, "live.delay_samples: at most %d",
				    FS_SIM_MAX_DELAY);
	sim *s = calloc(1, sizeof *s);
	if (!s)
		return fs_error_set(err, FS_ERR_NOMEM, "sim rig: out of memory");
	fs_status st = fs_system_create(c, FS_MODE_STAND, &s->sys, err);
	if (!st) {
		s->thrust = fs_system_thrust(s->sys);
		st = fs_motor_mass_check(&c->model.motor, s->thrust, err);
	}
	if (!st) {
		/* the stepper's span: the preset's firing, and the whole burn,
		   past which the stand's matrices no longer change */
		double dur = c->live.duration_s > 0 ? c->live.duration_s : c->run.duration_s;
		double be = fs_thrust_burn_end(s->thrust);
		if (isfinite(be) && be + p->period_s > dur)
			dur = be + p->period_s;
		fs_dstep_opts o = {c->run.mass_tol, true, NULL, true};
		st = fs_dstep_create(s->sys, p->period_s, dur, &o, &s->ds, err);
	}
	s->y = st ? NULL : calloc((size_t)fs_system_dim(s->sys), sizeof(double));
	if (!st && !s->y)
		st = fs_error_set(err, FS_ERR_NOMEM, "sim rig: out of memory");
	if (st) {
		fs_dstep_free(&s->ds);
		fs_system_free(&s->sys);
		free(s->y);
		free(s);
		return st;
	}
	s->ixm = fs_system_state_index(s->sys, "x_m");
	s->ixa = fs_system_state_index(s->sys, "x_a");
	s->iva = fs_system_state_index(s->sys, "v_a");
	s->dep = c->model.motor;
	s->kom = c->model.kom;
	s->h = p->period_s;
	s->servo = s->ixa >= 0;
	s->hold = c->live.hold;
	s->stroke = c->live.stroke;
	s->vmax = c->live.velocity_limit;
	s->k = c->live.delay_samples;
	s->fx = p->faults;
	sensors_init(s, c);
	*self = s;
	return FS_OK;
}

static fs_status sim_start(void *self, fs_error *err)
{
	(void)err;
	sim *s = self;
	int n = fs_system_dim(s->sys);
	memset(s->y, 0, sizeof(double) * (size_t)n);
	/* at rest at hold: the motor, the actuator (the command's column for
	   an ideal one) */
	s->y[s->ixm] = s->hold;
	s->y[s->servo ? s->ixa : fs_system_state_index(s->sys, "x0")] = s->hold;
	fs_dstep_reset(s->ds, s->y);
	s->xm = s->xa = s->cmd = s->hold;
	s->va = 0;
	s->n = 0;
	s->seq = 0;
	s->faulted = false;
	s->n_ign = -1;
	for (int i = 0; i <= FS_SIM_MAX_DELAY; i++)
		s->line[i] = s->hold;
	return FS_OK;
}

/* t is the firing time (from ignition; NaN or negative before). */
static double thrust_at(const sim *s, double t)
{
	return !(t >= 0) ? 0 : fs_thrust_eval(s->thrust, t);
}

static double mass_at(const sim *s, double t)
{
	return fs_motor_mass(&s->dep, s->thrust, !(t >= 0) ? 0 : t);
}

/* The period that ends at sample n, the command u held: before ignition
 * at rest (no thrust, the full motor), from the firing's time 0 on the
 * firing's stand (its stepper started then, from the state then). */
static void advance(sim *s, long n, double u)
{
	bool firing = s->n_ign >= 0 && n - 1 >= s->n_ign;
	if (firing && n - 1 == s->n_ign)
		fs_dstep_reset(s->ds, s->y);
	if (firing)
		fs_dstep_advance_held(s->ds, u, s->y);
	else
		fs_dstep_advance_rest(s->ds, u, s->y);
	s->xm = s->y[s->ixm];
	s->xa = s->servo ? s->y[s->ixa] : u;
	s->va = s->servo ? s->y[s->iva] : 0;
}

static double adc(double v, double q, double range, uint32_t *flags, uint32_t bit)
{
	if (!(fabs(v) < range)) {
		if (v != v)
			return v; /* NaN passes: the interlock sees it */
		*flags |= bit;
		return v > 0 ? range : -range;
	}
	return q > 0 ? q * nearbyint(v / q) : v;
}

static void spin_us(double us)
{
	struct timespec a, b;
	clock_gettime(CLOCK_MONOTONIC, &a);
	do
		clock_gettime(CLOCK_MONOTONIC, &b);
	while ((b.tv_sec - a.tv_sec) * 1e6 + (b.tv_nsec - a.tv_nsec) / 1e3 < us);
}

/* Fault hooks count firing samples: 0 is the sample at ignition. */
static bool at(long from, long n) { return from >= 0 && n >= 0 && n >= from; }

static fs_rig_read sim_read(void *self, fs_rig_sample *out)
{
	sim *s = self;
	long n = s->n;
	double t_rig = (double)n * s->h;
	if (n > 0) {
		/* the delay line: the command of k samples ago drives the servo */
		memmove(s->line + 1, s->line, sizeof(double) * (size_t)s->k);
		s->line[0] = s->cmd;
		advance(s, n, s->line[s->k]);
	}
	s->n++;
	const fs_rig_faults *fx = &s->fx;
	n = s->n_ign >= 0 ? n - s->n_ign : -1; /* firing sample, -1 before */
	if (at(fx->stall_at, n) && n < fx->stall_at + fx->stall_count)
		spin_us(fx->stall_us);
	if (at(fx->fault_at, n) || s->faulted) {
		if (!s->faulted)
			s->fault = "sim rig: injected fault (servo valve feedback lost)";
		s->faulted = true;
		return FS_RIG_FAULT;
	}
	/* the servo's own limits (the MB 30-15's stroke and velocity) */
	if (s->servo && !(fabs(s->xa) < s->stroke)) {
		s->faulted = true;
		s->fault = "sim rig: actuator at its stroke (|x_a| >= live.stroke)";
		return FS_RIG_FAULT;
	}
	if (s->servo && !(fabs(s->va) <= s->vmax)) {
		s->faulted = true;
		s->fault = "sim rig: actuator velocity above live.velocity_limit";
		return FS_RIG_FAULT;
	}
	double F = s->kom * (s->xm - s->xa);
	double tf = n >= 0 ? (double)n * s->h : NAN; /* n: the firing sample */
	double T = thrust_at(s, tf), mm = mass_at(s, tf);
	double a = (T - F) / mm;
	if (tf != tf)
		tf = t_rig; /* the sensor noise runs before ignition too */
	out->flags = 0;
	out->T_true = T;
	out->x_m_true = s->xm;
	out->x_a = s->xa;
	out->t_rig_s = t_rig;
	double Fm = s->sf * F + s->bf + fs_noise_eval(&s->nf, tf);
	double am = s->sa * a + s->ba + fs_noise_eval(&s->na, tf);
	if (at(fx->force_at, n))
		Fm += fx->force_add;
	if (at(fx->nan_at, n))
		Fm = NAN;
	out->F = adc(Fm, s->qf, s->rf, &out->flags, FS_RIG_F_F_CLIPPED);
	out->xdd_m = adc(am, s->qa, s->ra, &out->flags, FS_RIG_F_A_CLIPPED);
	if (!at(fx->stuck_at, n))
		s->seq++;
	out->seq = s->seq;
	return FS_RIG_NEW;
}

static bool sim_write(void *self, double x0_cmd)
{
	sim *s = self;
	s->cmd = x0_cmd;
	return true;
}

static fs_status sim_stop(void *self, fs_error *err)
{
	(void)self;
	(void)err;
	return FS_OK;
}

static void sim_close(void *self)
{
	sim *s = self;
	if (!s)
		return;
	fs_dstep_free(&s->ds);
	fs_system_free(&s->sys);
	free(s->y);
	free(s);
}

static const char *sim_fault_text(void *self)
{
	sim *s = self;
	return s->fault ? s->fault : "no fault";
}

static double sim_native_period(void *self) { (void)self; return 0; }

static void sim_ignite(void *self)
{
	sim *s = self;
	s->n_ign = s->n;
}

static bool sim_tare(void *self, double *F0, double *a0)
{
	(void)self;
	(void)F0;
	(void)a0;
	return false;
}
static long sim_delay(void *self) { return ((sim *)self)->k; }

/* The sim takes no argument: "sim". */
fs_status fs_rig_sim_parse(const char *arg, fs_error *err)
{
	if (*arg)
		return fs_error_set(err, FS_ERR_INPUT, "rig backend sim:%.200s: the sim "
				    "takes no argument (give just sim)", arg);
	return FS_OK;
}

const fs_rig_ops fs_rig_sim_ops = {
	.version = FS_RIG_OPS_VERSION,
	.open = sim_open,
	.start = sim_start,
	.read = sim_read,
	.write = sim_write,
	.stop = sim_stop,
	.close = sim_close,
	.fault_text = sim_fault_text,
	.native_period = sim_native_period,
	.delay_samples = sim_delay,
	.ignite = sim_ignite,
	.recorded_tare = sim_tare,
};
