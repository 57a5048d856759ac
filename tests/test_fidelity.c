/*
 * test_fidelity.c - the stand against flight (fidelity.h, docs/fidelity.md)
 * on the three Chapter VII ramps of Figures 7-15 to 7-17 (tau = 0.001,
 * 0.010, 0.100 s; e = 0.998, f = 1, stabilizer on M2):
 *   - uncompensated, the elastic interface force and attach-point motion
 *     are 1 + e M_m / M_v times flight (docs/fidelity.md eq. F.6), within
 *     1 %, and so is every elastic mode's amplitude;
 *   - with reference.compensation dalembert, the attach point and every
 *     vehicle mass's acceleration are within 1 % of flight (peak to peak),
 *     every elastic mode within 2 %, and the strut force less the motor's
 *     rigid-body load follows the flight interface force with NRMSE <= 1 %;
 *   - a +-5 % error in M^_m moves the ratios by eq. F.8's amount;
 *   - every Chapter VII preset's figures are those of the code before the
 *     compensation existed (main at ecfb393), with it off.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "engines/fidelity.h"
#include "analysis/modes.h"
#include "model/preset.h"
#include "sim/run.h"
#include "test-config.h"
#include "test-util.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const ramps[] = {"kroeger-ch7.yaml", "kroeger-ch7-ramp010.yaml",
				    "kroeger-ch7-ramp100.yaml"};

static void load(const char *name, fs_config *cfg)
{
	if (fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, name), cfg))
		fail_msg("cannot load %s", name);
}

static void compute(const fs_config *cfg, fs_fidelity *f)
{
	fs_error err;
	if (fs_fidelity_compute(cfg, NULL, f, &err))
		fail_msg("%s", err.msg);
}

static const fs_fidelity_channel *ch(const fs_fidelity *f, const char *name)
{
	const fs_fidelity_channel *c = fs_fidelity_channel_find(f, name);
	if (!c)
		fail_msg("no channel %s", name);
	return c;
}

/* eq. F.6 with the Chapter VII numbers: M_m / M_v = 0.518 / 5.18 = 0.1 */
static void test_prediction_formula(void **state)
{
	(void)state;
	assert_rel(fs_fidelity_predict(0.518, 5.18, 1.0, 0.0), 1.1, 1e-15);
	assert_rel(fs_fidelity_predict(0.518, 5.18, 0.998, 0.0), 1.0998, 1e-15);
	assert_rel(fs_fidelity_predict(0.518, 5.18, 1.0, 0.518), 1.0, 1e-15);
	/* 5 % over-estimate: 1 - 0.05 M_m / (M_v + 1.05 M_m) */
	assert_rel(fs_fidelity_predict(0.518, 5.18, 1.0, 1.05 * 0.518),
		   1 - 0.05 * 0.518 / (5.18 + 1.05 * 0.518), 1e-15);
}

/* The flight shapes are M-orthonormal, the first rigid, and their
 * frequencies those of the flight system's eigenvalues (modes.c) to the
 * light damping's shift. */
static void test_shapes(void **state)
{
	(void)state;
	fs_config cfg;
	load("kroeger-ch7.yaml", &cfg);
	int n = fs_model_dim(&cfg.model, FS_ASM_FLIGHT);
	double om[8], phi[64], M[64];
	fs_error err;
	assert_int_equal(n, 6);
	assert_int_equal(fs_modes_shapes(&cfg.model, om, phi, &err), FS_OK);
	fs_model_assemble(&cfg.model, FS_ASM_FLIGHT, M, NULL, NULL);
	for (int a = 0; a < n; a++)
		for (int b = 0; b < n; b++) {
			double dot = 0;
			for (int j = 0; j < n; j++)
				dot += phi[a * n + j] * M[j * n + j] * phi[b * n + j];
			if (fabs(dot - (a == b)) > 1e-10)
				fail_msg("phi_%d^T M phi_%d = %g", a, b, dot);
		}
	assert_true(om[0] < 1e-6 * om[n - 1]);
	fs_mode_list fl;
	assert_int_equal(fs_modes_compute(&cfg, FS_MODE_FLIGHT, 0, 1e-6, &fl, &err), FS_OK);
	int k = 1;
	for (size_t i = 0; i < fl.n; i++)
		if (fl.mode[i].kind == FS_MODE_KIND_OSCILLATORY)
			assert_rel(fl.mode[i].freq_hz, om[k++] / (2 * M_PI), 1e-3);
	assert_int_equal(k, n);
	fs_modes_clear(&fl);
}

static void test_uncompensated(void **state)
{
	(void)state;
	for (int r = 0; r < 3; r++) {
		fs_config cfg;
		fs_fidelity f;
		load(ramps[r], &cfg);
		assert_rel(cfg.reference.e, 0.998, 1e-15);
		compute(&cfg, &f);
		double p = f.predicted_ratio;
		assert_rel(p, 1.0998, 1e-9);
		const char *names[] = {"F_interface", "x0"};
		for (int i = 0; i < 2; i++) {
			const fs_fidelity_channel *c = ch(&f, names[i]);
			assert_rel(c->ratio_peak, p, 0.01);
			assert_rel(c->ratio_pp, p, 0.01);
			assert_rel(c->ratio_rms, p, 0.01);
		}
		assert_int_equal(f.n_modes, 5);
		for (int k = 0; k < f.n_modes; k++) {
			assert_rel(f.mode[k].amplitude_ratio, p, 0.01);
			/* the stand's elastic modes are the flight ones (Kroeger:
			   within 0.42 Hz), lightly shifted by the stabilizer */
			assert_true(fabs(f.mode[k].freq_stand_hz - f.mode[k].freq_flight_hz) < 0.5);
		}
		/* the over-drive is what a stand without compensation shows:
		   ~10 %, far outside the 1 % a compensated one reaches */
		assert_true(ch(&f, "F_interface")->nrmse > 0.05);
	}
}

static void test_compensated(void **state)
{
	(void)state;
	for (int r = 0; r < 3; r++) {
		fs_config cfg;
		fs_fidelity f;
		load(ramps[r], &cfg);
		cfg.reference.compensation = FS_COMP_DALEMBERT;
		compute(&cfg, &f);
		assert_rel(f.predicted_ratio, 1.0, 1e-12);
		assert_rel(ch(&f, "x0")->ratio_pp, 1.0, 0.01);
		for (int j = 0; j < cfg.model.n_masses; j++) {
			char name[64];
			snprintf(name, sizeof name, "xdd_%s", cfg.model.masses[j].name);
			assert_rel(ch(&f, name)->ratio_pp, 1.0, 0.01);
		}
		for (int k = 0; k < f.n_modes; k++)
			assert_rel(f.mode[k].amplitude_ratio, 1.0, 0.02);
		assert_true(ch(&f, "F_interface")->nrmse <= 0.01);
	}
}

/* eq. F.8: with M^_m = (1 + eps) M_m the ratio is 1 + e (M_m − M^_m) /
 * (M_v + M^_m); the measured move from eps = 0 is that within 15 %. */
static void test_mass_error(void **state)
{
	(void)state;
	for (int r = 0; r < 3; r += 2) {
		fs_config cfg;
		fs_fidelity f0, f1;
		load(ramps[r], &cfg);
		cfg.reference.compensation = FS_COMP_DALEMBERT;
		compute(&cfg, &f0);
		for (int sgn = -1; sgn <= 1; sgn += 2) {
			cfg.sensors.mass_error = 0.05 * sgn;
			compute(&cfg, &f1);
			double want = f1.predicted_ratio - f0.predicted_ratio;
			assert_rel(want, -sgn * 0.998 * 0.05 * 0.518 /
				   (5.18 + (1 + 0.05 * sgn) * 0.518), 1e-6);
			const char *names[] = {"F_interface", "x0"};
			for (int i = 0; i < 2; i++) {
				double got = ch(&f1, names[i])->ratio_rms -
					     ch(&f0, names[i])->ratio_rms;
				assert_rel(got, want, 0.15);
			}
			for (int k = 0; k < f1.n_modes; k++)
				assert_rel(f1.mode[k].amplitude_ratio -
					   f0.mode[k].amplitude_ratio, want, 0.15);
		}
	}
}

/* Every Chapter VII preset with the compensation off (its default):
 * x0_pp, F_max, drift_signed and the check verdict of the code before the
 * compensation existed (main at ecfb393, `check --json`, 10 digits, with
 * CVODE, the integrator of that time). */
static void test_kroeger_unchanged(void **state)
{
	(void)state;
	static const struct {
		const char *preset;
		double x0_pp, f_max, drift;
		bool passed;
	} want[] = {
		{"kroeger-ch7-f095.yaml", 0.03174481339, 3754.171912, -0.01097921624, true},
		{"kroeger-ch7-pulse-m1.yaml", 0.04874087163, 3759.042644, 0.03172238813, false},
		{"kroeger-ch7-pulse-m2.yaml", 0.03973755215, 3751.493264, 0.02547258251, true},
		{"kroeger-ch7-ramp010.yaml", 0.03483283225, 3140.966411, 0.0254036019, true},
		{"kroeger-ch7-ramp100.yaml", 0.02624078604, 2822.987652, 0.02494359322, true},
		{"kroeger-ch7-step.yaml", 0.03172846259, 3734.558348, -0.01104719115, true},
		{"kroeger-ch7.yaml", 0.03967814124, 3736.185573, 0.0254717578, true},
	};
	for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
		fs_config cfg;
		load(want[i].preset, &cfg);
		assert_int_equal(cfg.reference.compensation, FS_COMP_NONE);
		/* the recorded figures are CVODE's, as main ran them then */
		cfg.run.integrator = FS_INTEGRATOR_CVODE;
		fs_run *run;
		fs_error err;
		fs_summary s;
		fs_check_result res;
		assert_int_equal(fs_run_create(&cfg, cfg.run.mode, &run, &err), FS_OK);
		assert_int_equal(fs_run_all(run, NULL, &err), FS_OK);
		fs_run_summary(run, &s);
		assert_int_equal(fs_checks_eval(&cfg, &s, &res, &err), FS_OK);
		fs_run_free(&run);
		assert_rel(s.x0_pp, want[i].x0_pp, 1e-9);
		assert_rel(s.F_max, want[i].f_max, 1e-9);
		assert_rel(s.drift_signed, want[i].drift, 1e-9);
		assert_int_equal(res.all_passed, want[i].passed);
	}
}

/* reference.compensation by --set, refused with the names it accepts, and
 * through fs_preset_save / fs_preset_load. */
static void test_preset_field(void **state)
{
	(void)state;
	fs_config cfg, back;
	fs_error err;
	load("kroeger-ch7.yaml", &cfg);
	assert_int_equal(fs_preset_set(&cfg, "reference.compensation=bogus", &err),
			 FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "reference.compensation"));
	assert_non_null(strstr(err.msg, "dalembert"));
	assert_int_equal(fs_preset_set(&cfg, "reference.compensation=dalembert", &err), FS_OK);
	assert_int_equal(cfg.reference.compensation, FS_COMP_DALEMBERT);
	char dir[] = "/tmp/fs-fidelity-XXXXXX", path[64];
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof path, "%s/saved.yaml", dir);
	assert_int_equal(fs_preset_save(&cfg, path, &err), FS_OK);
	assert_int_equal(fs_preset_load(path, &back, &err), FS_OK);
	assert_int_equal(back.reference.compensation, FS_COMP_DALEMBERT);
	remove(path);
	rmdir(dir);
}

/* Uncompensated the analog carries no motor mass (L^ = 0 in eq. F.8), so
 * an error in M^_m leaves the ratio at 1 + e M_m / M_v; it only feeds
 * 5 % of M_m x_m'' into the reference. */
static void test_mass_error_uncompensated(void **state)
{
	(void)state;
	fs_config cfg;
	fs_fidelity f0, f1;
	load(ramps[0], &cfg);
	compute(&cfg, &f0);
	cfg.sensors.mass_error = 0.05;
	compute(&cfg, &f1);
	assert_rel(f1.predicted_ratio, f0.predicted_ratio, 1e-15);
	const char *names[] = {"F_interface", "x0"};
	for (int i = 0; i < 2; i++)
		assert_rel(ch(&f1, names[i])->ratio_rms, ch(&f0, names[i])->ratio_rms, 5e-4);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_prediction_formula),
		cmocka_unit_test(test_shapes),
		cmocka_unit_test(test_uncompensated),
		cmocka_unit_test(test_compensated),
		cmocka_unit_test(test_mass_error),
		cmocka_unit_test(test_mass_error_uncompensated),
		cmocka_unit_test(test_kroeger_unchanged),
		cmocka_unit_test(test_preset_field),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
