/*
 * test_stabilizer.c - the stabilizer-damper design derived from the quintic
 * 6.62 reproduces Kroeger's constants (eqs. 6.63-6.73, 7.17, B.24/B.25).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "test-util.h"

#include "stabilizer.h"


/* The seed prints five significant digits; its K and M_s follow from the
 * rounded b^2 = 0.36625 (0.73250 / 3 = 0.244167 where the quintic gives
 * 0.244165), so five-digit values are compared at 3e-5. */
#define SEED_5_DIGITS 3e-5

static void quintic_root_is_u_0_21074a_eq_6_63(void **state)
{
	(void)state;
	fs_stab_unit u;
	assert_int_equal(fs_stabilizer_unit(&u, NULL), FS_OK);
	assert_rel(u.u_over_a, 0.21074, SEED_5_DIGITS);
	/* the root satisfies 6.62 itself */
	double x = u.u_over_a;
	double q = 9 * pow(x, 5) - 36 * pow(x, 4) + 48 * pow(x, 3) - 30 * x * x + 14 * x - 2;
	assert_true(fabs(q) < 1e-12);
}

static void b2_is_0_36625a2_eq_6_64(void **state)
{
	(void)state;
	fs_stab_unit u;
	assert_int_equal(fs_stabilizer_unit(&u, NULL), FS_OK);
	assert_rel(u.b2_over_a2, 0.36625, SEED_5_DIGITS);
	assert_rel(sqrt(u.b2_over_a2), 0.6052, 1e-4); /* b = 0.6052 a */
}

static void quartic_roots_match_eq_6_66(void **state)
{
	(void)state;
	fs_stab_unit u;
	assert_int_equal(fs_stabilizer_unit(&u, NULL), FS_OK);
	/* ascending real part: -1.33675, -0.24177, -u -/+ i/sqrt(3) */
	assert_rel(u.roots_re[0], -1.33675, SEED_5_DIGITS);
	assert_true(fabs(u.roots_im[0]) < 1e-9);
	assert_rel(u.roots_re[1], -0.24177, SEED_5_DIGITS);
	assert_true(fabs(u.roots_im[1]) < 1e-9);
	for (int i = 2; i < 4; i++) {
		assert_rel(u.roots_re[i], -u.u_over_a, 1e-9);
		assert_rel(fabs(u.roots_im[i]), 1 / sqrt(3.0), 1e-9);
	}
}

static void design_constants_match_eqs_6_70_to_6_73(void **state)
{
	(void)state;
	fs_stab_design d;
	double omega = 20, mvm = 5.698;
	assert_int_equal(fs_stabilizer_design(omega, mvm, 1.5, 1.0, &d, NULL), FS_OK);
	double w2m = omega * omega * mvm;
	assert_rel(d.k / w2m, 0.73250, SEED_5_DIGITS);
	assert_rel(d.ms / mvm, 0.24417, SEED_5_DIGITS);
	assert_rel(d.c / d.ms, 2 * sqrt(3.0) * omega, 1e-12);
	assert_rel(d.fout_coef / w2m, 1.09874, SEED_5_DIGITS);
	/* eq. 7.17 / B.24: x_s'' = 1200 (x_in - x_s) - 69.282 x_s'  (B.24's
	 * 69.308 is the seed typo DESIGN §5 names) */
	assert_rel(d.a * d.a, 1200.0, 1e-12);
	assert_rel(d.c / d.ms, 69.282, 1e-5);
	/* Appendix B: F_out = 2504.3 x_in - 1669.5 x_s for M_vm = 5.698 */
	assert_rel(d.fout_coef, 2504.3, 5e-5);
	assert_rel(d.k, 1669.5, 5e-5);
}

static void design_rejects_bad_inputs(void **state)
{
	(void)state;
	fs_stab_design d;
	fs_error err;
	assert_int_equal(fs_stabilizer_design(-1, 5.698, 1.5, 1, &d, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "stabilizer.omega"));
	assert_int_equal(fs_stabilizer_design(20, NAN, 1.5, 1, &d, &err), FS_ERR_INPUT);
	assert_int_equal(fs_stabilizer_design(20, 5.698, 1.2, 1, &d, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "sk"));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(quintic_root_is_u_0_21074a_eq_6_63),
		cmocka_unit_test(b2_is_0_36625a2_eq_6_64),
		cmocka_unit_test(quartic_roots_match_eq_6_66),
		cmocka_unit_test(design_constants_match_eqs_6_70_to_6_73),
		cmocka_unit_test(design_rejects_bad_inputs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
