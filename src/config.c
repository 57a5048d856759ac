/* config.c - scenario defaults and the checks that span modules. */
#include "config.h"

#include <unistd.h>
#include <math.h>
#include <string.h>

void fs_config_init(fs_config *c)
{
	memset(c, 0, sizeof *c);
	fs_model_init(&c->model);
	fs_thrust_spec_default(&c->thrust);
	fs_stab_spec_default(&c->stabilizer);
	c->reference.e = 1.0;
	c->reference.f = 1.0;
	c->actuator.kind = FS_ACT_IDEAL;
	c->actuator.bandwidth_hz = 200.0;
	c->actuator.zeta = 0.7;
	c->sensors.noise_bandwidth_hz = 500.0;
	c->sensors.seed = 1;
	c->run.mode = FS_MODE_STAND;
	c->run.integrator = FS_INTEGRATOR_DISCRETE;
	c->run.computer = FS_COMPUTER_CONTINUOUS;
	c->run.mass_tol = 1e-5; /* FS_DSTEP_MASS_TOL */
	c->run.duration_s = 1.0;
	c->run.output_rate_hz = 1000.0;
	c->run.rtol = 1e-5;
	c->run.atol = 1e-9;
	c->run.max_step_s = 0.0;
	c->run.max_steps = 1000000; /* whole run: ~2 s of CPU on the seed cases */
	c->run.max_wall_s = 0;
	c->run.max_memory_mb = 0;
	fs_live_spec *l = &c->live;
	l->rate_hz = 20000;
	l->duration_s = 0;
	l->warmup_s = 0.05;
	l->stroke = 0.25;
	l->rate_limit = 10;
	l->hold = 0;
	l->force_limit = 6000;
	l->load_cell_rating = 10000;
	l->accel_limit = 50000;
	l->stale_periods = 4;
	l->overrun_policy = FS_OVERRUN_TRIP;
	l->overrun_limit = 3;
	l->tare_max_force = 100;
	l->tare_max_accel = 500;
	l->adc_bits = 16;
	l->force_range = 10000;
	l->accel_range = 50000;
	l->delay_samples = 0;
	l->spin_us = 0;
	l->cpu = -1;
	l->priority = 80;
	l->ring_samples = 131072;
	l->computer = FS_LIVE_COMPUTER_MODEL;
	c->uncertainty.samples = 1000;
	c->uncertainty.seed = 1;
	c->uncertainty.scheme = FS_SCHEME_RANDOM;
	c->stability.hold = 1; /* FS_HOLD_ZOH, as margins --ts */
}

double fs_config_memory_limit(const fs_config *c)
{
	if (c->run.max_memory_mb > 0)
		return c->run.max_memory_mb * 1e6;
	long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
	return pages > 0 && size > 0 ? 0.5 * (double)pages * (double)size
				     : 1e9; /* unknown: 1 GB */
}

double fs_config_mvm(const fs_config *c)
{
	return c->stabilizer.mvm > 0 ? c->stabilizer.mvm
	       : fs_model_vehicle_mass(&c->model) + c->model.motor.m0;
}

const char *const fs_mode_names[] = {"stand", "flight", "analog", NULL};
#define mode_names fs_mode_names

const char *const fs_compensation_names[] = {"none", "dalembert", NULL};
const char *const fs_live_computer_names[] = {"held", "model", NULL};

const char *fs_mode_name(fs_mode m)
{
	return (unsigned)m < 3 ? mode_names[m] : "?";
}

bool fs_mode_parse(const char *s, fs_mode *out)
{
	for (int i = 0; i < 3; i++)
		if (strcmp(s, mode_names[i]) == 0) {
			*out = (fs_mode)i;
			return true;
		}
	return false;
}

const char *fs_integrator_name(fs_integrator i)
{
	return i == FS_INTEGRATOR_CVODE ? "cvode" : "discrete";
}

static bool pos(double x) { return isfinite(x) && x > 0; }

static fs_status check_run(const fs_run_spec *r, fs_error *err)
{
	if (!pos(r->duration_s))
		return fs_error_set(err, FS_ERR_INPUT,
			"run.duration: must be a positive time in s (got %g)",
			r->duration_s);
	if (!pos(r->output_rate_hz))
		return fs_error_set(err, FS_ERR_INPUT,
			"run.output_rate: must be a positive rate in Hz (got %g)",
			r->output_rate_hz);
	/* the output memory (samples x channels) is checked by fs_run_create;
	   this only keeps the sample count a size_t */
	if (r->duration_s * r->output_rate_hz > 1e12)
		return fs_error_set(err, FS_ERR_INPUT,
			"run: %g samples is too many (duration x output_rate must "
			"stay below 1e12)", r->duration_s * r->output_rate_hz);
	if (!isfinite(r->max_wall_s) || r->max_wall_s < 0 ||
	    !isfinite(r->max_memory_mb) || r->max_memory_mb < 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"run.max_wall, run.max_memory: must be >= 0 (0 = the default)");
	if (!pos(r->rtol) || r->rtol >= 1)
		return fs_error_set(err, FS_ERR_INPUT,
			"run.rtol: must be in (0, 1) (got %g)", r->rtol);
	if (!pos(r->atol))
		return fs_error_set(err, FS_ERR_INPUT,
			"run.atol: must be > 0 (got %g)", r->atol);
	if (!isfinite(r->max_step_s) || r->max_step_s < 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"run.max_step: must be >= 0 s, 0 = no limit (got %g)",
			r->max_step_s);
	if (!pos(r->mass_tol) || r->mass_tol > 1e-2 || r->mass_tol < 1e-12)
		return fs_error_set(err, FS_ERR_INPUT,
			"run.mass_tol: must be in [1e-12, 1e-2] (got %g)", r->mass_tol);
	if (r->computer == FS_COMPUTER_SAMPLED &&
	    (r->integrator != FS_INTEGRATOR_DISCRETE || r->mode != FS_MODE_STAND))
		return fs_error_set(err, FS_ERR_INPUT,
			"run.computer: sampled needs run.integrator discrete and "
			"run.mode stand");
	if (r->max_steps < 1)
		return fs_error_set(err, FS_ERR_INPUT,
			"run.max_steps: must be >= 1 (got %ld)", r->max_steps);
	return FS_OK;
}

static fs_status check_stab(const fs_config *c, fs_error *err)
{
	const fs_stab_spec *s = &c->stabilizer;
	if (!s->enabled)
		return FS_OK;
	if (s->attach < 0 || s->attach >= c->model.n_masses)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer.attach: must name one of the vehicle masses");
	if (!isfinite(s->sk) || !isfinite(s->sc) || !isfinite(s->omega) ||
	    !isfinite(s->zeta) || s->k_ref < 0 || s->c_ref < 0 || s->mvm < 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer: coefficients must be finite and k_ref, c_ref, "
			"mvm >= 0");
	return FS_OK;
}

static fs_status check_live(const fs_live_spec *l, fs_error *err)
{
	if (!pos(l->rate_hz) || l->rate_hz > 1e6)
		return fs_error_set(err, FS_ERR_INPUT,
			"live.rate: must be a rate in (0, 1e6] Hz (got %g)", l->rate_hz);
	if (!(l->duration_s >= 0) || !isfinite(l->duration_s))
		return fs_error_set(err, FS_ERR_INPUT,
			"live.duration: must be >= 0 s, 0 = run.duration (got %g)",
			l->duration_s);
	if (!pos(l->stroke) || !pos(l->rate_limit) || !pos(l->force_limit) ||
	    !pos(l->load_cell_rating) || !pos(l->accel_limit) ||
	    !pos(l->force_range) || !pos(l->accel_range))
		return fs_error_set(err, FS_ERR_INPUT,
			"live: stroke, rate_limit, force_limit, load_cell_rating, "
			"accel_limit, force_range and accel_range must be > 0");
	if (!isfinite(l->hold) || fabs(l->hold) >= l->stroke)
		return fs_error_set(err, FS_ERR_INPUT,
			"live.hold: must lie inside the stroke (|hold| < %g, got %g)",
			l->stroke, l->hold);
	if (l->adc_bits < 0 || l->adc_bits > 32 || l->delay_samples < 0 ||
	    l->delay_samples > 64 || l->cpu < -1 || l->priority < 1 ||
	    l->priority > 99 || l->ring_samples < 1024)
		return fs_error_set(err, FS_ERR_INPUT,
			"live: adc_bits in 0..32, delay_samples in 0..64, cpu >= -1, "
			"priority in 1..99, ring_samples >= 1024");
	if (!(l->spin_us >= 0) || !(l->warmup_s >= 0) || !isfinite(l->warmup_s) ||
	    !(l->tare_max_force >= 0) || !(l->tare_max_accel >= 0))
		return fs_error_set(err, FS_ERR_INPUT,
			"live: spin_us, warmup, tare_max_force and tare_max_accel "
			"must be >= 0");
	return FS_OK;
}

fs_status fs_config_validate(const fs_config *c, fs_error *err)
{
	fs_status s;
	if ((s = check_run(&c->run, err)) || (s = check_stab(c, err)))
		return s;
	if (c->actuator.kind == FS_ACT_SECOND_ORDER &&
	    (!pos(c->actuator.bandwidth_hz) || !pos(c->actuator.zeta)))
		return fs_error_set(err, FS_ERR_INPUT,
			"actuator: bandwidth (Hz) and zeta must be positive");
	const fs_sensor_spec *n = &c->sensors;
	if (!isfinite(n->force_bias) || !isfinite(n->accel_bias) ||
	    !(n->force_scale > -1) || !(n->accel_scale > -1) ||
	    !(n->mass_error > -1) || !(n->force_noise >= 0) ||
	    !(n->accel_noise >= 0) || !pos(n->noise_bandwidth_hz) ||
	    !isfinite(n->force_scale + n->accel_scale + n->mass_error) ||
	    !(fabs(n->seed) <= 1e9))
		return fs_error_set(err, FS_ERR_INPUT,
			"sensors: biases finite, scale and mass errors above -1, "
			"noise RMS >= 0, noise_bandwidth > 0 Hz and |seed| <= 1e9");
	if (!isfinite(c->reference.e) || !isfinite(c->reference.f))
		return fs_error_set(err, FS_ERR_INPUT,
			"reference: e and f must be finite numbers");
	return check_live(&c->live, err);
}
