/*
 * test_modes.c - modes of the Chapter VII stand: the stabilizer's roots sit
 * where docs/design.md §4.3 puts them (eq. 6.66, a = sqrt(3) Omega), the stand
 * without stabilizer has the neutral double root at zero (Chapter V), and
 * the stand's elastic modes are the free-free flight modes (Chapter VI).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "analysis/modes.h"
#include "model/preset.h"
#include "analysis/routh.h"
#include "test-config.h"
#include "test-util.h"

static fs_config cfg;

static int load(void **state)
{
	(void)state;
	return fs_test_load_preset(FS_PRESETS_DIR "/kroeger-ch7.yaml", &cfg);
}

static fs_mode_list modes_of(fs_mode mode, bool stabilizer)
{
	fs_config c = cfg;
	c.stabilizer.enabled = stabilizer;
	fs_mode_list l;
	fs_error err;
	if (fs_modes_compute(&c, mode, 0.0, 1e-6, &l, &err))
		fail_msg("%s", err.msg);
	return l;
}

/* The mode of l nearest to (re, im); fails if none within rel of |z|. */
static const fs_mode_info *find(const fs_mode_list *l, double re, double im,
				double rel)
{
	const fs_mode_info *best = NULL;
	double bd = INFINITY;
	for (size_t i = 0; i < l->n; i++) {
		double d = hypot(l->mode[i].re - re, l->mode[i].im - im);
		if (d < bd)
			bd = d, best = &l->mode[i];
	}
	if (!best || bd > rel * hypot(re, im))
		fail_msg("no mode near %g%+gi (nearest off by %g)", re, im, bd);
	return best;
}

static void stabilizer_roots_at_design_values_eq_6_66(void **state)
{
	(void)state;
	fs_mode_list l = modes_of(FS_MODE_STAND, true);
	double a = sqrt(3.0) * 20.0; /* eq. 6.67 */
	/* The design treats the vehicle as a rigid M_vm; the elastic vehicle
	 * and the strut move the roots by well under 1 %. */
	find(&l, -0.24177 * a, 0, 0.01);
	find(&l, -1.33675 * a, 0, 0.01);
	find(&l, -0.21074 * a, a / sqrt(3.0), 0.01);
	for (size_t i = 0; i < l.n; i++)
		assert_true(l.mode[i].re < 0); /* stabilized: every mode decays */
	fs_modes_clear(&l);
}

static void stand_without_stabilizer_has_double_root_at_zero_ch_v(void **state)
{
	(void)state;
	fs_mode_list l = modes_of(FS_MODE_STAND, false);
	int rigid = 0;
	for (size_t i = 0; i < l.n; i++)
		if (l.mode[i].kind == FS_MODE_KIND_RIGID)
			rigid += l.mode[i].multiplicity;
	assert_int_equal(rigid, 2);
	fs_modes_clear(&l);
}

static void stand_elastic_modes_match_free_free_flight_modes(void **state)
{
	(void)state;
	fs_mode_list st = modes_of(FS_MODE_STAND, true);
	fs_mode_list fl = modes_of(FS_MODE_FLIGHT, false);
	double sh[64], sz[64];
	fs_modes_shift(&fl, &st, sh, sz);
	int elastic = 0;
	for (size_t i = 0; i < fl.n; i++) {
		if (fl.mode[i].kind != FS_MODE_KIND_OSCILLATORY)
			continue;
		elastic++;
		if (!(fabs(sh[i]) < 0.005 * fl.mode[i].freq_hz))
			fail_msg("flight mode %.3f Hz shifts by %g Hz on the stand",
				 fl.mode[i].freq_hz, sh[i]);
		assert_true(fabs(sz[i]) < 0.002);
	}
	assert_int_equal(elastic, 5); /* five masses + motor, one rigid mode */
	fs_modes_clear(&st);
	fs_modes_clear(&fl);
}

/* docs/physics.md / Chapter V: Routh on det(sI - A) of the Chapter VII stand finds
 * the neutral double root at zero without the stabilizer, and no right
 * half-plane root with it. */
static void routh_of_stand_double_root_at_zero_without_stabilizer(void **state)
{
	(void)state;
	for (int stab = 0; stab < 2; stab++) {
		fs_config c = cfg;
		c.stabilizer.enabled = stab;
		double coef[64];
		int deg;
		fs_error err;
		if (fs_modes_charpoly(&c, FS_MODE_STAND, 0, 1e-6, 63, coef, &deg, &err))
			fail_msg("%s", err.msg);
		assert_int_equal(deg, stab ? 15 : 13);
		fs_routh *r;
		if (fs_routh_create(coef, deg, &r, &err))
			fail_msg("%s", err.msg);
		assert_int_equal(fs_routh_rhp(r), 0);
		assert_int_equal(fs_routh_imag_axis(r), stab ? 0 : 2);
		assert_true(fs_routh_consistent(r));
		fs_routh_free(&r);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(stabilizer_roots_at_design_values_eq_6_66),
		cmocka_unit_test(stand_without_stabilizer_has_double_root_at_zero_ch_v),
		cmocka_unit_test(stand_elastic_modes_match_free_free_flight_modes),
		cmocka_unit_test(routh_of_stand_double_root_at_zero_without_stabilizer),
	};
	return cmocka_run_group_tests(tests, load, NULL);
}
