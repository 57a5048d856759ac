/*
 * test_computer.c - the computer side (src/sim/computer.h): the model computer
 * against the continuous analog of Figure 7-15 (Kroeger Chapter VII, the
 * 0.001 s ramp, presets/kroeger-ch7.yaml), offline (run.computer: sampled)
 * and live on the sim rig (free-running, so deterministic), with and
 * without transport delay; the live computer against the offline one; no
 * allocation in a step (the allocator is wrapped at link time).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim/computer.h"
#include "live/live.h"
#include "live/livelog.h"
#include "model/preset.h"
#include "sim/run.h"
#include "analysis/sampledloop.h"
#include "sim/system.h"
#include "test-config.h"
#include "test-util.h"

/* ---------------------------------------------- allocation counting */

#include "alloc-count.h"

/* ---------------------------------------------------------- helpers */

static fs_config cfg;      /* presets/kroeger-ch7.yaml                   */
static fs_summary cont;    /* its continuous analog (the default run)    */

static void offline(const fs_config *c, double rate, fs_summary *out)
{
	fs_config o = *c;
	o.run.output_rate_hz = rate;
	fs_run *run;
	fs_error err;
	if (fs_run_create(&o, FS_MODE_STAND, &run, &err) || fs_run_all(run, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(run, out);
	fs_run_free(&run);
}

static int setup(void **state)
{
	(void)state;
	if (fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7.yaml"), &cfg))
		return -1;
	cfg.run.computer = FS_COMPUTER_CONTINUOUS;
	fs_config c = cfg;
	fs_run *run;
	fs_error err;
	if (fs_run_create(&c, FS_MODE_STAND, &run, &err) || fs_run_all(run, NULL, &err))
		return -1;
	fs_run_summary(run, &cont);
	fs_run_free(&run);
	return 0;
}

static fs_config model_cfg(void)
{
	fs_config c = cfg;
	c.live.computer = FS_LIVE_COMPUTER_MODEL;
	c.live.adc_bits = 0; /* the figures are the computer's, not the ADC's */
	return c;
}

static fs_live_result res;

static void session_opt(const fs_config *c, double rate, long delay, bool margins)
{
	fs_config k = *c;
	k.live.delay_samples = delay;
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.check_margins = margins;
	o.rate_hz = rate;
	fs_error err;
	if (fs_live_run(&k, &o, &res, &err))
		fail_msg("%s", err.msg);
}

static void session(const fs_config *c, double rate, long delay)
{
	session_opt(c, rate, delay, true);
}

static double rel(double a, double b) { return fabs(a / b - 1); }

/* -------------------------------------------------------------- tests */

/* The continuous analog of Figure 7-15 as the issue quotes it. */
static void continuous_reference(void **state)
{
	(void)state;
	assert_rel(cont.x0_pp, 0.0396797, 2e-6);
	assert_rel(cont.F_max, 3736.83, 2e-6);
}

/* Offline, run.computer: sampled with live.computer: model: x0_pp and
 * F_max within 0.05 % at 20 kHz, 0.1 % at 10 kHz, 0.5 % at 5 kHz of the
 * continuous analog; the held computer is 33 % high at 20 kHz (the
 * negative dashpot, docs/live.md). */
static void model_offline_meets_continuous(void **state)
{
	(void)state;
	static const double rate[] = {20000, 10000, 5000}, tol[] = {5e-4, 1e-3, 5e-3};
	fs_config c = model_cfg();
	c.run.computer = FS_COMPUTER_SAMPLED;
	for (int i = 0; i < 3; i++) {
		fs_summary s;
		offline(&c, rate[i], &s);
		print_message("model offline %5.0f Hz: x0_pp %.7f (%+.4f %%), F_max %.3f "
			      "(%+.4f %%)\n", rate[i], s.x0_pp, 100 * (s.x0_pp / cont.x0_pp - 1),
			      s.F_max, 100 * (s.F_max / cont.F_max - 1));
		assert_true(rel(s.x0_pp, cont.x0_pp) < tol[i]);
		assert_true(rel(s.F_max, cont.F_max) < tol[i]);
	}
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	fs_summary h;
	offline(&c, 20000, &h);
	assert_true(h.x0_pp / cont.x0_pp > 1.3);
}

/* Live on the sim rig (ideal actuator, no ADC, free-running): the same
 * figures with 0, 1 and 2 periods of transport delay (the computer
 * predicts through the committed commands); 1 kHz completes. */
static void model_live_meets_continuous(void **state)
{
	(void)state;
	static const double rate[] = {20000, 10000, 5000}, tol[] = {5e-4, 1e-3, 5e-3};
	fs_config c = model_cfg();
	for (long d = 0; d <= 2; d++)
		for (int i = 0; i < 3; i++) {
			session(&c, rate[i], d);
			print_message("model live %5.0f Hz, delay %ld: %s, x0_pp %.7f "
				      "(%+.4f %%), F_max %.3f (%+.4f %%)\n", rate[i], d,
				      res.armed ? "armed" : res.refusal, res.summary.x0_pp,
				      100 * (res.summary.x0_pp / cont.x0_pp - 1),
				      res.summary.F_max, 100 * (res.summary.F_max / cont.F_max - 1));
			assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
			assert_true(rel(res.summary.x0_pp, cont.x0_pp) < tol[i]);
			assert_true(rel(res.summary.F_max, cont.F_max) < tol[i]);
		}
	session(&c, 1000, 0);
	assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
	assert_true(rel(res.summary.x0_pp, cont.x0_pp) < 0.02);
}

/* Live on the sim rig against the offline run with the same computer at
 * 20 kHz: the sim rig steps the stand with the offline stepper, so they
 * agree to rounding (live_equals_offline below: to the bit here). */
static void model_live_matches_offline(void **state)
{
	(void)state;
	fs_config c = model_cfg();
	c.run.computer = FS_COMPUTER_SAMPLED;
	fs_summary off;
	offline(&c, 20000, &off);
	session(&c, 20000, 0);
	print_message("live %.12g / offline %.12g F_max, x_m pp %.12g / %.12g\n",
		      res.summary.F_max, off.F_max, res.summary.xm_pp, off.xm_pp);
	assert_true(rel(res.summary.F_max, off.F_max) < 1e-12);
	assert_true(rel(res.summary.xm_pp, off.xm_pp) < 1e-12);
}

/* Peak to peak of the commands a live firing wrote (its log's stepped
 * records). */
static double logged_cmd_pp(const char *path)
{
	fs_log l;
	fs_error err;
	if (fs_log_read(path, &l, &err))
		fail_msg("%s", err.msg);
	double lo = INFINITY, hi = -INFINITY;
	for (size_t i = 0; i < l.n_rec; i++)
		if (l.rec[i].flags & FS_REC_F_STEPPED) {
			lo = fmin(lo, l.rec[i].x0_cmd);
			hi = fmax(hi, l.rec[i].x0_cmd);
		}
	fs_log_clear(&l);
	return hi - lo;
}

/* Offline (run.computer: sampled) and live on the sim rig run one stand
 * the same way (the sim rig steps it with the offline stepper, the
 * computer is the same object): on the Figure 7-15 live preset
 * (presets/kroeger-ch7-live.yaml) at 20 kHz, no ADC, free-running, the
 * ideal actuator with 0 and 1 period of transport delay and Chapter VIII's
 * 100 Hz, zeta 0.7 servo (eq. 8.2) with one: x0 p-p, F_max and x_m p-p
 * agree to 1e-9 relative.  The ideal actuator's offline x0 is the
 * actuator's position (the command held), so live's is the commands'
 * p-p; with the servo both are the analog's x0. */
static void live_equals_offline(void **state)
{
	(void)state;
	fs_config base;
	if (fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7-live.yaml"), &base))
		fail_msg("kroeger-ch7-live.yaml");
	base.live.adc_bits = 0;
	base.run.computer = FS_COMPUTER_SAMPLED;
	assert_int_equal(base.live.computer, FS_LIVE_COMPUTER_MODEL);
	for (int k = 0; k < 3; k++) {
		fs_config c = base;
		bool servo = k == 2;
		c.live.delay_samples = k > 0;
		if (servo) {
			c.actuator.kind = FS_ACT_SECOND_ORDER;
			c.actuator.bandwidth_hz = 100;
			c.actuator.zeta = 0.7;
		}
		fs_summary off;
		offline(&c, 20000, &off);
		fs_live_opts o;
		fs_live_opts_default(&o);
		o.free_run = true;
		o.rate_hz = 20000;
		char path[] = "/tmp/fs-test-computer-XXXXXX";
		int fd = mkstemp(path);
		assert_true(fd >= 0);
		close(fd);
		o.log_path = path;
		fs_error err;
		assert_int_equal(fs_live_run(&c, &o, &res, &err), FS_OK);
		assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
		double x0 = servo ? res.summary.x0_pp : logged_cmd_pp(path);
		unlink(path);
		print_message("%s, delay %ld: x0 pp %.12g / %.12g, F_max %.12g / %.12g, "
			      "x_m pp %.12g / %.12g (live / offline)\n", servo ? "servo" : "ideal",
			      c.live.delay_samples, x0, off.x0_pp, res.summary.F_max, off.F_max,
			      res.summary.xm_pp, off.xm_pp);
		assert_true(rel(x0, off.x0_pp) < 1e-9);
		assert_true(rel(res.summary.F_max, off.F_max) < 1e-9);
		assert_true(rel(res.summary.xm_pp, off.xm_pp) < 1e-9);
		/* the figure itself, against the continuous ideal stand */
		assert_true(rel(off.F_max, cont.F_max) < 1e-3);
	}
}

static int chan_index(const fs_run *r, const char *name)
{
	int j = fs_system_channel_index(fs_run_system(r), name);
	if (j < 0)
		fail_msg("no channel %s", name);
	return j;
}

/* Fed the instruments of the offline model-computer run, a model computer
 * of its own gives that run's commands (its x0 channel one sample later:
 * the actuator holding the command) to rounding: offline and live run the
 * one object the same way. */
static void model_reproduces_offline_commands(void **state)
{
	(void)state;
	fs_config c = model_cfg();
	c.run.computer = FS_COMPUTER_SAMPLED;
	c.run.output_rate_hz = 10000;
	c.run.duration_s = 1.0;
	fs_run *r;
	fs_error err;
	if (fs_run_create(&c, FS_MODE_STAND, &r, &err) || fs_run_all(r, NULL, &err))
		fail_msg("%s", err.msg);
	fs_computer *cp;
	assert_int_equal(fs_computer_create(&c, 1e-4, &cp, &err), FS_OK);
	const fs_trace *tr = fs_run_trace(r);
	int cF = chan_index(r, "F"), ca = chan_index(r, "xdd_m"), cx = chan_index(r, "x0");
	double worst = 0, big = 0;
	for (size_t i = 0; i + 1 < tr->n_samples; i++) {
		const double *row = tr->data + i * (size_t)tr->n_ch;
		fs_computer_out o;
		assert_int_equal(fs_computer_step(cp, row[cF], row[ca], &o), FS_OK);
		double next = tr->data[(i + 1) * (size_t)tr->n_ch + (size_t)cx];
		worst = fmax(worst, fabs(o.x0_cmd - next));
		big = fmax(big, fabs(next));
	}
	print_message("commands: worst %.3g in of %.3g\n", worst, big);
	assert_true(big > 0.01);
	/* the trace keeps the instruments as doubles: the same bits */
	assert_true(worst <= 1e-12 * big);
	fs_computer_free(&cp);
	fs_run_free(&r);
}

/* After create, a step allocates nothing (counted), the footprint stays,
 * a non-finite input changes nothing, and reset returns to rest. */
static void model_no_alloc(void **state)
{
	(void)state;
	fs_config c = model_cfg();
	fs_computer *cp;
	fs_error err;
	assert_int_equal(fs_computer_create(&c, 5e-5, &cp, &err), FS_OK);
	assert_int_equal(fs_computer_set_delay(cp, 2), FS_OK);
	assert_int_equal(fs_computer_set_delay(cp, FS_COMPUTER_MAX_DELAY + 1), FS_ERR_INPUT);
	assert_int_equal(fs_computer_delay(cp), 2);
	assert_true(fs_computer_mass_nodes(cp) > 2);
	size_t bytes = fs_computer_footprint(cp);
	fs_computer_out o;
	atomic_store(&n_alloc, 0);
	atomic_store(&counting, 1);
	for (int k = 0; k < 20000; k++)
		fs_computer_step(cp, 2800.0 * (k > 10), 10.0 * sin(k * 1e-3), &o);
	atomic_store(&counting, 0);
	assert_int_equal(atomic_load(&n_alloc), 0);
	assert_int_equal(fs_computer_footprint(cp), bytes);
	double x0 = fs_computer_state(cp)[0];
	assert_int_equal(fs_computer_step(cp, NAN, 0, &o), FS_ERR_INPUT);
	assert_int_equal(fs_computer_step(cp, 0, INFINITY, &o), FS_ERR_INPUT);
	assert_true(fs_computer_state(cp)[0] == x0);
	assert_int_equal(fs_computer_samples(cp), 20000);
	fs_computer_reset(cp);
	assert_int_equal(fs_computer_samples(cp), 0);
	assert_true(fs_computer_state(cp)[0] == 0);
	fs_computer_free(&cp);
	assert_null(cp);
}

/* At rest with no thrust the model computer commands nothing, and a
 * constant strut force at burnout-free rest is the static deflection:
 * the re-anchored motor sits at F / K_om plus the actuator. */
static void model_at_rest(void **state)
{
	(void)state;
	fs_config c = model_cfg();
	fs_computer *cp;
	fs_error err;
	assert_int_equal(fs_computer_create(&c, 5e-5, &cp, &err), FS_OK);
	fs_computer_out o;
	for (int k = 0; k < 100; k++) {
		assert_int_equal(fs_computer_step(cp, 0, 0, &o), FS_OK);
		assert_true(o.x0_cmd == 0 && o.x0 == 0);
	}
	assert_int_equal(fs_computer_step(cp, 1000, 0, &o), FS_OK);
	assert_rel(fs_computer_state(cp)[fs_computer_dim(cp)], 1000 / c.model.kom, 1e-3);
	fs_computer_free(&cp);
}

/* The held computer's critical period from the sampled loop's eigenvalues
 * (the worst over the burn's masses), checked against the loop at burnout
 * alone, where the independent model of the sampled stand puts it
 * (63.6 us with no delay, 70.8 us with one period), and against the sim
 * rig in time: at 0.8 T_c the firing arms and completes; at 1.25 T_c the
 * arming check refuses (naming the model computer as the remedy) and,
 * with the check off, an interlock trips. */
static void held_critical_period(void **state)
{
	(void)state;
	static const double at_burnout[2] = {63.6e-6, 70.8e-6};
	fs_config c = cfg;
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	fs_error err;
	for (long d = 0; d <= 1; d++) {
		c.live.delay_samples = d;
		double tc;
		assert_int_equal(fs_sampledloop_critical(&c, d, 1e-5, 1e-3, 1e-6, &tc, &err), FS_OK);
		/* at burnout alone: the motor's mass after the whole impulse */
		fs_computer *cp;
		double m_full, m_burnt;
		assert_int_equal(fs_computer_create(&c, 5e-5, &cp, &err), FS_OK);
		fs_computer_burn_masses(cp, &m_full, &m_burnt);
		fs_computer_free(&cp);
		fs_config b = c;
		b.model.motor.m0 = m_burnt;
		b.stabilizer.mvm = fs_config_mvm(&c); /* the same stabilizer */
		b.thrust.peak = b.thrust.impulse = 1e-9; /* no burn: one mass */
		double tb;
		assert_int_equal(fs_sampledloop_critical(&b, d, 1e-5, 1e-3, 1e-6, &tb, &err), FS_OK);
		print_message("held, delay %ld: T_c %.6g us (worst over the burn), %.6g us "
			      "at burnout\n", d, tc * 1e6, tb * 1e6);
		assert_true(rel(tb, at_burnout[d]) < 2e-3);
		assert_true(rel(tc, at_burnout[d]) < 0.025 && tc <= tb * (1 + 4e-6));
		session(&c, 1 / (0.8 * tc), d);
		assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
		session(&c, 1 / (1.25 * tc), d);
		assert_false(res.armed);
		assert_non_null(strstr(res.refusal, "unstable"));
		assert_non_null(strstr(res.refusal, "live.computer: model"));
		session_opt(&c, 1 / (1.25 * tc), d, false);
		print_message("  1.25 T_c: tripped on %s at %.3f s\n", fs_trip_name(res.trip),
			      res.trip_t_s);
		assert_true(res.armed && res.trips == 1 && res.state == FS_LIVE_SAFE);
	}
}

/* The sampled loop's growth rate against the sim rig's: with the limits
 * off, the late/early ratio of the x0 envelope after burnout over a window
 * of W seconds is e^{sigma W}; the eigenvalue's sigma (ln rho / T) and the
 * time simulation agree (two ways to one figure, docs/live.md). */
static void held_growth_two_ways(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	c.live.adc_bits = 0;
	c.live.stroke = c.live.rate_limit = c.live.force_limit = c.live.load_cell_rating = 1e9;
	c.live.force_range = c.live.accel_range = c.live.accel_limit = 1e12;
	c.live.duration_s = 6;
	fs_error err;
	fs_sampledloop sl;
	assert_int_equal(fs_sampledloop_eval(&c, 1 / 13000.0, 0, &sl, &err), FS_OK);
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.free_run = true;
	o.rate_hz = 13000;
	o.check_margins = false;
	char path[] = "/tmp/fs-test-computer-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	close(fd);
	o.log_path = path;
	assert_int_equal(fs_live_run(&c, &o, &res, &err), FS_OK);
	fs_log l;
	assert_int_equal(fs_log_read(path, &l, &err), FS_OK);
	/* the envelope of x0 in 1 s windows from 2 s (burnout at 1 s, the
	   stabilizer's 3 Hz transient gone) to 6 s */
	double amp[4] = {0};
	for (size_t i = 0; i < l.n_rec; i++) {
		const fs_live_rec *r = &l.rec[i];
		if (!(r->flags & FS_REC_F_STEPPED) || !(r->t_s >= 2) || r->t_s >= 6)
			continue;
		int w = (int)(r->t_s - 2);
		amp[w] = fmax(amp[w], fabs(r->x0));
	}
	fs_log_clear(&l);
	unlink(path);
	double sim = log(amp[3] / amp[0]) / 3;
	print_message("13 kHz held: growth %.4f /s from the eigenvalues, %.4f /s from "
		      "the sim rig's x0 envelope\n", sl.growth_per_s, sim);
	assert_true(sl.growth_per_s > 0 && sim > 0);
	assert_true(fabs(sim - sl.growth_per_s) < 0.1 * sl.growth_per_s);
}

static fs_config servo_cfg(void)
{
	fs_config c = model_cfg();
	c.actuator.kind = FS_ACT_SECOND_ORDER;
	c.actuator.bandwidth_hz = 100;
	c.actuator.zeta = 0.7;
	/* the default live.rate_limit (10 in/s) holds: with a servo it bounds
	   the modelled actuator's velocity, not the command's, which leads
	   the servo (12 in/s at 5 kHz) */
	assert_true(c.live.rate_limit == 10);
	return c;
}

/* The servo in the model computer (docs/live.md, "The servo in the
 * computer"): Chapter VIII's 100 Hz, zeta 0.7 servo (eq. 8.2), one period
 * of transport delay, the sim rig free-running with its LVDT: the motor
 * feels the continuous ideal stand of Figure 7-15, x0 p-p within 0.5 %
 * and F_max within 0.1 % at 20 kHz, 1 % and 0.5 % at 5 kHz. */
static void servo_live_meets_continuous(void **state)
{
	(void)state;
	static const double rate[] = {20000, 5000}, tx[] = {5e-3, 1e-2}, tf[] = {1e-3, 5e-3};
	fs_config c = servo_cfg();
	for (int i = 0; i < 2; i++) {
		session(&c, rate[i], 1);
		print_message("servo live %5.0f Hz, delay 1: %s, x0_pp %.7f (%+.4f %%), "
			      "F_max %.3f (%+.4f %%)\n", rate[i],
			      res.armed ? "armed" : res.refusal, res.summary.x0_pp,
			      100 * (res.summary.x0_pp / cont.x0_pp - 1), res.summary.F_max,
			      100 * (res.summary.F_max / cont.F_max - 1));
		print_message("  peak command rate %.4g in/s\n", res.max_cmd_step * rate[i]);
		if (res.trips)
			print_message("trip %d at %.4f s: %s\n", (int)res.trip, res.trip_t_s,
				      fs_trip_text(res.trip));
		assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
		assert_true(rel(res.summary.x0_pp, cont.x0_pp) < tx[i]);
		assert_true(rel(res.summary.F_max, cont.F_max) < tf[i]);
	}
	/* offline (run.computer: sampled, the stand's own servo as the
	   LVDT): the same computer and stepper, the same figure */
	fs_summary off;
	c.run.computer = FS_COMPUTER_SAMPLED;
	c.live.delay_samples = 0;
	offline(&c, 20000, &off);
	session(&c, 20000, 0);
	print_message("servo offline 20 kHz: F_max %.9g, live %.9g\n", off.F_max,
		      res.summary.F_max);
	assert_true(rel(off.F_max, cont.F_max) < 1e-3);
	assert_true(rel(res.summary.F_max, off.F_max) < 1e-12);
}

/* With a servo the command-rate check is the actuator's (docs/live.md,
 * "The rate check and the servo"): at 20 kHz the command leads the 100 Hz
 * servo at 10.6 in/s, above the default live.rate_limit of 10 in/s, and
 * the firing completes, the modelled actuator's peak speed under the
 * limit; with the limit below that speed it trips on rate. */
static void servo_rate_check_is_the_actuators(void **state)
{
	(void)state;
	fs_config c = servo_cfg();
	session(&c, 20000, 1);
	double cmd_rate = res.max_cmd_step * 20000, act = res.max_act_speed;
	print_message("servo 20 kHz: peak command rate %.4g in/s, modelled actuator "
		      "%.4g in/s (limit %g)\n", cmd_rate, act, c.live.rate_limit);
	assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
	assert_true(cmd_rate > c.live.rate_limit && act <= c.live.rate_limit);
	c.live.rate_limit = 0.9 * act;
	session(&c, 20000, 1);
	assert_true(res.trips && res.trip == FS_TRIP_RATE);
	/* the ideal actuator: the command's own rate, as before */
	c = model_cfg();
	session(&c, 20000, 0);
	assert_true(isnan(res.max_act_speed));
}

/* The exact sampled loop carries the servo (rig and computer): with the
 * 100 Hz servo and one period of delay at 20 kHz its dominant pole is the
 * ideal stand's (the same computer on an ideal actuator) to 1e-3, the
 * servo's own pair (-440 +- 449j rad/s) being far faster than the 3 Hz
 * stabilizer mode; the loop's critical rate with the servo is printed. */
static void servo_sampled_loop(void **state)
{
	(void)state;
	fs_config c = servo_cfg(), i = model_cfg();
	fs_sampledloop ls, li;
	fs_error err;
	assert_int_equal(fs_sampledloop_eval(&c, 5e-5, 1, &ls, &err), FS_OK);
	assert_int_equal(fs_sampledloop_eval(&i, 5e-5, 1, &li, &err), FS_OK);
	print_message("servo loop: dim %d, rho %.9f, pole %.5g %+.5gj; ideal: dim %d, "
		      "rho %.9f, pole %.5g %+.5gj\n", ls.dim, ls.rho, ls.pole_re,
		      ls.pole_im, li.dim, li.rho, li.pole_re, li.pole_im);
	assert_int_equal(ls.dim, li.dim + 4); /* x_a, v_a in the rig and the model */
	assert_true(ls.stable);
	assert_true(fabs(ls.pole_re / li.pole_re - 1) < 1e-3);
	assert_true(fabs(ls.pole_im / li.pole_im - 1) < 1e-3);
	double tc = 0;
	fs_status st = fs_sampledloop_critical(&c, 1, 5e-5, 1e-2, 1e-3, &tc, &err);
	print_message("servo loop, delay 1: critical period %.4g s (%.4g Hz), status %d\n",
		      tc, 1 / tc, (int)st);
	assert_int_equal(st, FS_OK);
}

/* The servo of the issue (100 Hz, zeta 0.7) with the held computer: the
 * continuous stand loop is unstable, so the refusal says that no rate
 * helps and never asks for a higher one. */
static void servo_refusal_names_the_cause(void **state)
{
	(void)state;
	fs_config c = model_cfg();
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	c.actuator.kind = FS_ACT_SECOND_ORDER;
	c.actuator.bandwidth_hz = 100;
	c.actuator.zeta = 0.7;
	session(&c, 20000, 0);
	assert_false(res.armed);
	assert_non_null(strstr(res.refusal, "continuous stand loop is unstable"));
	assert_null(strstr(res.refusal, "raise live.rate"));
}

/* A diverging run is reported (fs_summary.unstable): the 100 Hz servo of
 * Chapter VIII (eq. 8.2) and the held computer at 10 kHz; the envelope's
 * growth rate in time equals the loop's eigenvalue (the servo: the sampled
 * loop at 1 MHz, the continuous one to 1e-4; the held computer: its own
 * sampled loop), two ways to one figure.  The Figure 7-15 run is not. */
static void diverging_run_reported(void **state)
{
	(void)state;
	assert_false(cont.unstable);
	fs_config c = cfg;
	c.actuator.kind = FS_ACT_SECOND_ORDER;
	c.actuator.bandwidth_hz = 100;
	c.actuator.zeta = 0.7;
	fs_summary s;
	offline(&c, 10000, &s);
	fs_sampledloop sl;
	fs_error err;
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	assert_int_equal(fs_sampledloop_eval(&c, 1e-6, 0, &sl, &err), FS_OK);
	print_message("servo: growth %.5g /s in time, %.5g /s from the poles; left "
		      "|x0| <= %g at %.4f s\n", s.growth_per_s, sl.growth_per_s, s.bound,
		      s.left_bounds_t);
	assert_true(s.unstable);
	assert_true(rel(s.growth_per_s, sl.growth_per_s) < 2e-3);
	assert_true(s.left_bounds_t > 0 && s.left_bounds_t < 0.1);
	c = cfg;
	c.run.computer = FS_COMPUTER_SAMPLED;
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	offline(&c, 10000, &s);
	assert_int_equal(fs_sampledloop_eval(&c, 1e-4, 0, &sl, &err), FS_OK);
	print_message("held at 10 kHz: growth %.5g /s in time, %.5g /s from the poles\n",
		      s.growth_per_s, sl.growth_per_s);
	assert_true(s.unstable);
	assert_true(rel(s.growth_per_s, sl.growth_per_s) < 0.02);
}

/* Fidelity live (docs/fidelity.md): the model computer carries
 * reference.compensation: dalembert (its input weight 1 / (M_v + M^_m)
 * is per mass node); at 20 kHz offline and on the sim rig it gives the
 * compensated continuous stand within 0.05 %; the held computer refuses. */
static void model_carries_dalembert(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.reference.compensation = FS_COMP_DALEMBERT;
	fs_summary ref, s;
	offline(&c, 10000, &ref);
	c = model_cfg();
	c.reference.compensation = FS_COMP_DALEMBERT;
	c.run.computer = FS_COMPUTER_SAMPLED;
	offline(&c, 20000, &s);
	print_message("dalembert: continuous x0_pp %.7f F_max %.3f; model offline %.7f "
		      "%.3f\n", ref.x0_pp, ref.F_max, s.x0_pp, s.F_max);
	assert_true(rel(ref.x0_pp, cont.x0_pp) > 0.05); /* it does change the run */
	assert_true(rel(s.x0_pp, ref.x0_pp) < 5e-4 && rel(s.F_max, ref.F_max) < 5e-4);
	session(&c, 20000, 0);
	assert_true(res.armed && res.state == FS_LIVE_DONE);
	assert_true(rel(res.summary.x0_pp, ref.x0_pp) < 5e-4);
	assert_true(rel(res.summary.F_max, ref.F_max) < 5e-4);
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	fs_computer *cp;
	fs_error err;
	assert_int_equal(fs_computer_create(&c, 5e-5, &cp, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "live.computer: model"));
}

/* The margins of the sampled loop (eigenvalues, the loop broken at the
 * command): the held computer at 20 kHz loses stability with two more
 * samples of delay (one is stable: the table of docs/live.md), and just
 * above its upward gain margin. */
static void sampled_loop_margins(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.live.computer = FS_LIVE_COMPUTER_HELD;
	fs_sampledloop_margin m;
	fs_error err;
	assert_int_equal(fs_sampledloop_margins(&c, 5e-5, 0, &m, &err), FS_OK);
	print_message("held 20 kHz: gain margins x %.4f, x %.4f; delay margin %ld\n",
		      m.gain_up, m.gain_down, m.delay_margin);
	assert_int_equal(m.delay_margin, 2);
	fs_sampledloop r1, r2;
	assert_int_equal(fs_sampledloop_eval(&c, 5e-5, 1, &r1, &err), FS_OK);
	assert_int_equal(fs_sampledloop_eval(&c, 5e-5, 2, &r2, &err), FS_OK);
	assert_true(r1.stable && !r2.stable);
	assert_true(m.gain_up > 1 && m.gain_up < FS_SAMPLEDLOOP_GAIN_MAX);
	assert_true(m.gain_down < 1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(continuous_reference),
		cmocka_unit_test(model_offline_meets_continuous),
		cmocka_unit_test(model_live_meets_continuous),
		cmocka_unit_test(model_live_matches_offline),
		cmocka_unit_test(live_equals_offline),
		cmocka_unit_test(model_reproduces_offline_commands),
		cmocka_unit_test(model_no_alloc),
		cmocka_unit_test(model_at_rest),
		cmocka_unit_test(held_critical_period),
		cmocka_unit_test(held_growth_two_ways),
		cmocka_unit_test(servo_live_meets_continuous),
		cmocka_unit_test(servo_rate_check_is_the_actuators),
		cmocka_unit_test(servo_sampled_loop),
		cmocka_unit_test(servo_refusal_names_the_cause),
		cmocka_unit_test(diverging_run_reported),
		cmocka_unit_test(model_carries_dalembert),
		cmocka_unit_test(sampled_loop_margins),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
