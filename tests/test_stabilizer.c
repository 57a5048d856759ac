/*
 * test_stabilizer.c - the stabilizer-damper design derived from the quintic
 * 6.62 reproduces Kroeger's constants (eqs. 6.63-6.73, 7.17, B.24/B.25); the
 * general design (any S_k > 1, zeta > 0) agrees with it and does what it
 * promises for S_k = 2, zeta = 0.7; the energy-dissipation schemes 6.37,
 * 6.42, 6.48, 6.49 reproduce Tables C-1 to C-4 (recomputed, the OCR drops
 * digits) and an independent evaluation; Figure 6-18's optimum b^2/a^2.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "test-util.h"
#include "test-config.h"

#include "model/stabilizer.h"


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
	 * 69.308 is the seed typo docs/design.md §5 names) */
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
	/* S_k <= 1 has no restoring spring (eq. 6.22); zeta <= 0 no damper */
	assert_int_equal(fs_stabilizer_design(20, 5.698, 1.0, 1, &d, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "stabilizer.sk"));
	assert_int_equal(fs_stabilizer_design(20, 5.698, 1.5, 0, &d, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "stabilizer.zeta"));
	assert_int_equal(fs_stabilizer_design(20, 5.698, 1.5, INFINITY, &d, &err),
			 FS_ERR_INPUT);
}

/* --- energy-dissipation schemes, Tables C-1 to C-4 ---------------------- */

/* Independent evaluation in real arithmetic, conjugate multiplied out:
 * 6.37 from 6.34, 1 − 1/((S_k − beta^2) + 2i zeta beta); 6.42 from 6.40 and
 * 6.41, S_k − 1/D; 6.48 from 6.47; 6.49 from 6.34 with M_s = 0. */
static double complex independent(const char *eq, double sk, double z, double b)
{
	double zb = 2 * z * b, x = 1 - b * b, m;
	if (!strcmp(eq, "6.37")) {
		x = sk - b * b;
		m = x * x + zb * zb;
		return (1 - x / m) + I * (zb / m);
	}
	if (!strcmp(eq, "6.42")) {
		m = x * x + zb * zb;
		return (sk - x / m) + I * (zb / m);
	}
	if (!strcmp(eq, "6.48")) {
		m = 1 + zb * zb;
		return (sk - 1 / m) + I * (zb / m);
	}
	m = sk * sk + zb * zb; /* 6.49 */
	return (1 - sk / m) + I * (zb / m);
}

/* The quotients as the seed prints eqs. 6.37, 6.42, 6.48, 6.49, done with
 * <complex.h> (ill-conditioned in the imaginary part at high beta). */
static double complex printed(const char *eq, double sk, double z, double b)
{
	double complex d = 2 * z * b * I, D = 1 - b * b + d;
	if (!strcmp(eq, "6.37"))
		return ((sk - b * b - 1) + d) / ((sk - b * b) + d);
	if (!strcmp(eq, "6.42"))
		return (sk * D - 1) / D;
	if (!strcmp(eq, "6.48"))
		return (sk * (1 + d) - 1) / (1 + d);
	return ((sk - 1) + d) / (sk + d);
}

static void scheme_at(fs_stab_scheme sc, double sk, double z, double b,
		      double *re, double *im)
{
	fs_error err;
	if (fs_stabilizer_scheme(sc, sk, z, b, re, im, &err))
		fail_msg("scheme %d at sk %g zeta %g beta %g: %s", (int)sc, sk,
			 z, b, err.msg);
}

/* docs/design.md 4.3's values of eq. 6.37 (Table C-1). */
static void eq_6_37_design_md_values_table_C1(void **state)
{
	(void)state;
	double re, im;
	scheme_at(FS_STAB_EQ_6_37, 1.0, 1.0, 1.0, &re, &im);
	assert_rel(re, 1.00000, 1e-12);
	assert_rel(im, 0.50000, 1e-12);
	scheme_at(FS_STAB_EQ_6_37, 1.5, 1.0, 1.0, &re, &im);
	assert_rel(re, 0.88235, 6e-6);   /* 15/17 */
	assert_rel(im, 0.47059, 6e-6);   /*  8/17 */
	assert_rel(re, 15.0 / 17, 1e-14);
	assert_rel(im, 8.0 / 17, 1e-14);
}

/* A spread of Table C-1..C-4 entries (tests/data/stabilizer/table_c.csv,
 * recomputed to 5 decimals; the seed's OCR column is kept for reference):
 * the library agrees with the file to the 5th decimal and with the
 * independent evaluation to 1e-12. */
static void tables_C1_to_C4_entries_recomputed(void **state)
{
	(void)state;
	FILE *fp = fopen(FS_TESTDATA_DIR "/stabilizer/table_c.csv", "r");
	assert_non_null(fp);
	char line[512];
	int rows = 0, per[FS_STAB_N_SCHEMES] = {0};
	while (fgets(line, sizeof line, fp)) {
		if (line[0] == '#' || !strncmp(line, "table,", 6))
			continue;
		char table[8], eq[8];
		double sk, z, b, want_re, want_im, re, im;
		if (sscanf(line, "%7[^,],%7[^,],%lf,%lf,%lf,%lf,%lf", table, eq,
			   &sk, &z, &b, &want_re, &want_im) != 7)
			fail_msg("bad line in table_c.csv: %s", line);
		fs_stab_scheme sc;
		assert_int_equal(fs_stab_scheme_parse(eq, &sc, NULL), FS_OK);
		scheme_at(sc, sk, z, b, &re, &im);
		if (fabs(re - want_re) > 5.0001e-6 || fabs(im - want_im) > 5.0001e-6)
			fail_msg("Table %s eq. %s sk %g zeta %g beta %g: got %.6f %.6f, "
				 "want %.5f %.5f", table, eq, sk, z, b, re, im,
				 want_re, want_im);
		double complex v = independent(eq, sk, z, b);
		assert_rel(re, creal(v), 1e-12);
		assert_rel(im, cimag(v), 1e-12);
		rows++;
		per[sc]++;
	}
	fclose(fp);
	assert_true(rows >= 30);
	for (int i = 0; i < FS_STAB_N_SCHEMES; i++)
		assert_true(per[i] >= 5);
}

/* Tables C-1..C-4 run beta from 0.2 to 6000: the schemes against the
 * independent evaluation on a log grid (and against the printed quotients
 * up to beta = 20, where those are still well conditioned), their limits (beta -> 0: the
 * static spring; beta -> infinity: 6.37/6.49 -> 1, 6.42/6.48 -> S_k). */
static void schemes_match_independent_evaluation_and_limits(void **state)
{
	(void)state;
	static const char *eqs[] = {"6.37", "6.42", "6.48", "6.49"};
	const double sks[] = {1.0, 1.5, 2.0, 2.5, 3.0};
	const double zs[] = {0.2, 0.6, 1.0, 1.4, 4.0, 10.0};
	for (int e = 0; e < 4; e++)
		for (int i = 0; i < 5; i++)
			for (int j = 0; j < 6; j++)
				for (double b = 0.2; b < 7000; b *= 1.7) {
					double re, im;
					scheme_at((fs_stab_scheme)e, sks[i], zs[j], b, &re, &im);
					double complex v = independent(eqs[e], sks[i], zs[j], b);
					assert_rel(re, creal(v), 1e-12);
					assert_rel(im, cimag(v), 1e-12);
					if (b > 20)
						continue;
					v = printed(eqs[e], sks[i], zs[j], b);
					assert_rel(re, creal(v), 1e-12);
					assert_rel(im, cimag(v), 1e-9);
				}
	double re, im;
	scheme_at(FS_STAB_EQ_6_42, 1.5, 1.0, 0.0, &re, &im);
	assert_rel(re, 0.5, 1e-15); /* (S_k − 1) K at rest */
	assert_true(im == 0);
	scheme_at(FS_STAB_EQ_6_42, 1.5, 1.0, 6000, &re, &im);
	assert_rel(re, 1.5, 1e-7);
	assert_true(im < 1e-7);
	scheme_at(FS_STAB_EQ_6_37, 2.0, 1.0, 6000, &re, &im);
	assert_rel(re, 1.0, 1e-7);
	scheme_at(FS_STAB_EQ_6_49, 2.0, 1.0, 0.0, &re, &im);
	assert_rel(re, 0.5, 1e-15); /* (S_k − 1)/S_k */
	scheme_at(FS_STAB_EQ_6_48, 2.0, 1.0, 0.0, &re, &im);
	assert_rel(re, 1.0, 1e-15); /* S_k − 1 */
}

static void scheme_names_and_bad_input(void **state)
{
	(void)state;
	fs_stab_scheme sc;
	fs_error err;
	assert_int_equal(fs_stab_scheme_parse("6.37", &sc, NULL), FS_OK);
	assert_int_equal(sc, FS_STAB_EQ_6_37);
	assert_int_equal(fs_stab_scheme_parse("eq. 6.48", &sc, NULL), FS_OK);
	assert_int_equal(sc, FS_STAB_EQ_6_48);
	assert_int_equal(fs_stab_scheme_parse("6.49", &sc, NULL), FS_OK);
	assert_string_equal(fs_stab_scheme_name(sc), "6.49");
	assert_int_equal(fs_stab_scheme_parse("6.5", &sc, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "6.42"));
	assert_string_equal(fs_stab_scheme_name(FS_STAB_N_SCHEMES), "?");
	double re = 7, im = 7;
	assert_int_equal(fs_stabilizer_scheme(FS_STAB_EQ_6_42, 1.5, 1, -1, &re,
					      &im, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "beta"));
	assert_int_equal(fs_stabilizer_scheme(FS_STAB_EQ_6_42, 1.5, NAN, 1, &re,
					      &im, &err), FS_ERR_INPUT);
	/* undamped resonance: a pole of 6.42 at beta = 1 */
	assert_int_equal(fs_stabilizer_scheme(FS_STAB_EQ_6_42, 1.5, 0, 1, &re,
					      &im, &err), FS_ERR_RANGE);
	assert_true(re == 7 && im == 7);
}

/* --- beta*: eq. 6.50 and its generalisation ----------------------------- */

/* The maximum of 2 zeta beta / ((1 − beta^2)^2 + 4 zeta^2 beta^2): with
 * x = beta^2, 3x^2 − (2 − 4 zeta^2) x − 1 = 0. */
static double beta_star_closed(double zeta)
{
	double p = 2 - 4 * zeta * zeta;
	return sqrt((p + sqrt(p * p + 12)) / 6);
}

static void eq_6_42_peak_at_1_over_sqrt3_eq_6_50(void **state)
{
	(void)state;
	double bs = 0;
	assert_int_equal(fs_stabilizer_beta_star(1.5, 1.0, &bs, NULL), FS_OK);
	assert_rel(bs, 1 / sqrt(3.0), 1e-12);
	assert_rel(bs, 0.5774, 1e-4); /* "may be verified ... Figures 6-12, 6-13" */
	double re, im, im_lo, im_hi;
	scheme_at(FS_STAB_EQ_6_42, 1.5, 1.0, bs, &re, &im);
	scheme_at(FS_STAB_EQ_6_42, 1.5, 1.0, bs * (1 - 1e-3), &re, &im_lo);
	scheme_at(FS_STAB_EQ_6_42, 1.5, 1.0, bs * (1 + 1e-3), &re, &im_hi);
	assert_true(im > im_lo && im > im_hi);
	assert_rel(im, 3 * sqrt(3.0) / 8, 1e-12); /* 2 beta/(1 + beta^2)^2 */
	/* the peak does not depend on S_k; for other zeta, the closed form */
	const double zs[] = {0.05, 0.2, 0.5, 0.7, 1.0, 1.4, 4.0, 10.0};
	for (int j = 0; j < 8; j++)
		for (double sk = 1.1; sk < 4; sk += 0.9) {
			assert_int_equal(fs_stabilizer_beta_star(sk, zs[j], &bs, NULL), FS_OK);
			assert_rel(bs, beta_star_closed(zs[j]), 1e-10);
		}
	fs_error err;
	assert_int_equal(fs_stabilizer_beta_star(1.5, 0, &bs, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "zeta"));
}

/* --- the general design ------------------------------------------------- */

/* (r^2 + 2 zeta r + 1)(r^2 + B) − B/S_k at r (units of a). */
static double complex quartic_at(double sk, double z, double b2, double complex r)
{
	return (r * r + 2 * z * r + 1) * (r * r + b2) - b2 / sk;
}

static void general_quartic_reduces_to_eq_6_54(void **state)
{
	(void)state;
	const double b2s[] = {0.1, 0.36625, 1.0, 3.0};
	for (int i = 0; i < 4; i++) {
		double B = b2s[i], re[4], im[4];
		assert_int_equal(fs_stabilizer_quartic_roots(1.5, 1.0, B, re, im, NULL),
				 FS_OK);
		for (int k = 0; k < 4; k++) {
			double complex r = re[k] + I * im[k];
			/* eq. 6.54, a = 1 */
			double complex p = r * r * r * r + 2 * r * r * r +
					   (1 + B) * r * r + 2 * B * r + B / 3;
			assert_true(cabs(p) < 1e-12 * (1 + B));
			assert_true(cabs(p - quartic_at(1.5, 1.0, B, r)) < 1e-12);
		}
	}
}

/* Eqs. 6.63-6.66 and 6.70: the general path reproduces the quintic's
 * constants for Kroeger's S_k = 1.5, zeta = 1. */
static void general_design_reproduces_omega_constants_eqs_6_63_to_6_70(void **state)
{
	(void)state;
	fs_stab_unit q, g;
	assert_int_equal(fs_stabilizer_unit(&q, NULL), FS_OK);
	assert_int_equal(fs_stabilizer_unit_general(1.5, 1.0, &g, NULL), FS_OK);
	assert_rel(g.beta_star, 1 / sqrt(3.0), 1e-12);
	assert_rel(g.u_over_a, q.u_over_a, 1e-9);
	assert_rel(g.b2_over_a2, q.b2_over_a2, 1e-9);
	assert_rel(g.u_over_a, 0.21074, SEED_5_DIGITS);
	assert_rel(g.b2_over_a2, 0.36625, SEED_5_DIGITS);
	for (int i = 0; i < 4; i++) {
		assert_rel(g.roots_re[i], q.roots_re[i], 1e-9);
		assert_true(fabs(g.roots_im[i] - q.roots_im[i]) < 1e-9);
	}
	fs_stab_design d;
	double omega = 20, mvm = 5.698, w2m = omega * omega * mvm;
	assert_int_equal(fs_stabilizer_design(omega, mvm, 1.5, 1.0, &d, NULL), FS_OK);
	assert_rel(d.a, sqrt(3.0) * omega, 1e-12);  /* eq. 6.67 */
	assert_rel(d.k / w2m, 3 * q.b2_over_a2 / 1.5, 1e-9);
	assert_rel(d.k / w2m, 0.73250, SEED_5_DIGITS);
	assert_rel(d.ms / mvm, 0.24417, SEED_5_DIGITS);
	assert_rel(d.fout_coef / w2m, 1.09874, SEED_5_DIGITS);
}

/* S_k = 2, zeta = 0.7: the design's quartic really has −u ± i beta* a, the
 * other pair is stable, beta* is the maximum of 6.42 (neighbours lower),
 * and the dimensional constants follow eqs. 6.51, 6.67, 6.70. */
static void general_design_sk_2_zeta_0_7_root_pair_at_beta_star(void **state)
{
	(void)state;
	const double sk = 2.0, z = 0.7;
	fs_stab_unit g;
	assert_int_equal(fs_stabilizer_unit_general(sk, z, &g, NULL), FS_OK);
	assert_rel(g.beta_star, beta_star_closed(z), 1e-10);
	assert_true(g.u_over_a > 0 && g.b2_over_a2 > 0);
	/* −u + i beta* is a root of the quartic itself */
	double complex r = -g.u_over_a + I * g.beta_star;
	assert_true(cabs(quartic_at(sk, z, g.b2_over_a2, r)) < 1e-12);
	int pair = 0;
	for (int i = 0; i < 4; i++) {
		double complex ri = g.roots_re[i] + I * g.roots_im[i];
		assert_true(cabs(quartic_at(sk, z, g.b2_over_a2, ri)) < 1e-12);
		assert_true(g.roots_re[i] < 0); /* stable */
		if (fabs(fabs(g.roots_im[i]) - g.beta_star) < 1e-9 &&
		    fabs(g.roots_re[i] + g.u_over_a) < 1e-9)
			pair++;
	}
	assert_int_equal(pair, 2);
	/* beta* maximises the dissipation of 6.42 at these S_k, zeta */
	double re, im0, im;
	scheme_at(FS_STAB_EQ_6_42, sk, z, g.beta_star, &re, &im0);
	const double steps[] = {1e-4, 1e-3, 1e-2, 1e-1};
	for (int i = 0; i < 4; i++) {
		scheme_at(FS_STAB_EQ_6_42, sk, z, g.beta_star * (1 - steps[i]), &re, &im);
		assert_true(im < im0);
		scheme_at(FS_STAB_EQ_6_42, sk, z, g.beta_star * (1 + steps[i]), &re, &im);
		assert_true(im < im0);
	}
	fs_stab_design d;
	double omega = 20, mvm = 5.698;
	assert_int_equal(fs_stabilizer_design(omega, mvm, sk, z, &d, NULL), FS_OK);
	assert_rel(d.a, omega / g.beta_star, 1e-12);
	assert_rel(d.k / d.ms, d.a * d.a, 1e-12);                  /* a^2 = K/M_s */
	assert_rel(sk * d.k / mvm, g.b2_over_a2 * d.a * d.a, 1e-12); /* b^2 */
	assert_rel(d.c, 2 * z * d.ms * d.a, 1e-12);
	assert_rel(d.fout_coef, sk * d.k, 1e-12);
	assert_rel(d.unit.beta_star * d.a, omega, 1e-12);
}

/* A spread of (S_k, zeta): every design has the pair at beta* and is stable. */
static void general_design_spread_is_admissible(void **state)
{
	(void)state;
	const double sks[] = {1.2, 1.5, 2.0, 3.0, 5.0};
	const double zs[] = {0.7, 1.0, 1.5, 3.0};
	for (int i = 0; i < 5; i++)
		for (int j = 0; j < 4; j++) {
			fs_stab_unit g;
			fs_error err;
			if (fs_stabilizer_unit_general(sks[i], zs[j], &g, &err))
				fail_msg("sk %g zeta %g: %s", sks[i], zs[j], err.msg);
			double complex r = -g.u_over_a + I * g.beta_star;
			assert_true(cabs(quartic_at(sks[i], zs[j], g.b2_over_a2, r)) < 1e-11);
			for (int k = 0; k < 4; k++)
				assert_true(g.roots_re[k] < 0);
		}
}

/* --- Figure 6-18: the coefficient of a^2 in eq. 6.64 -------------------- */

static void figure_6_18_fastest_decay_near_0_36625(void **state)
{
	(void)state;
	/* a plain sweep of fs_stabilizer_decay_rate */
	double best_b2 = 0, best = -1;
	for (double b2 = 0.05; b2 <= 1.0 + 1e-12; b2 += 0.005) {
		double rate;
		assert_int_equal(fs_stabilizer_decay_rate(1.5, 1.0, b2, &rate, NULL),
				 FS_OK);
		if (rate > best)
			best = rate, best_b2 = b2;
	}
	assert_true(best_b2 > 0.30 && best_b2 < 0.40);
	/* the refined optimum */
	double b2, rate, r_design;
	assert_int_equal(fs_stabilizer_fastest_decay(1.5, 1.0, 0.05, 1.0, 96, &b2,
						     &rate, NULL), FS_OK);
	assert_true(b2 > 0.30 && b2 < 0.40);
	assert_true(rate >= best - 1e-12);
	/* Kroeger's b^2 = 0.36625 a^2 decays at u = 0.21074 a (its slowest
	 * roots are the designed pair), within 0.3 % of the optimum */
	assert_int_equal(fs_stabilizer_decay_rate(1.5, 1.0, 0.366247385, &r_design,
						  NULL), FS_OK);
	assert_rel(r_design, 0.21074, SEED_5_DIGITS);
	assert_true(r_design <= rate && rate - r_design < 3e-3 * rate);
	fs_error err;
	assert_int_equal(fs_stabilizer_fastest_decay(1.5, 1.0, 0.4, 0.3, 10, &b2,
						     &rate, &err), FS_ERR_INPUT);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(quintic_root_is_u_0_21074a_eq_6_63),
		cmocka_unit_test(b2_is_0_36625a2_eq_6_64),
		cmocka_unit_test(quartic_roots_match_eq_6_66),
		cmocka_unit_test(design_constants_match_eqs_6_70_to_6_73),
		cmocka_unit_test(design_rejects_bad_inputs),
		cmocka_unit_test(eq_6_37_design_md_values_table_C1),
		cmocka_unit_test(tables_C1_to_C4_entries_recomputed),
		cmocka_unit_test(schemes_match_independent_evaluation_and_limits),
		cmocka_unit_test(scheme_names_and_bad_input),
		cmocka_unit_test(eq_6_42_peak_at_1_over_sqrt3_eq_6_50),
		cmocka_unit_test(general_quartic_reduces_to_eq_6_54),
		cmocka_unit_test(general_design_reproduces_omega_constants_eqs_6_63_to_6_70),
		cmocka_unit_test(general_design_sk_2_zeta_0_7_root_pair_at_beta_star),
		cmocka_unit_test(general_design_spread_is_admissible),
		cmocka_unit_test(figure_6_18_fastest_decay_near_0_36625),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
