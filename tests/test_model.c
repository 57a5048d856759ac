/*
 * test_model.c - the matrices assembled from models/kroeger-ch7.yaml by the
 * bookkeeping rule reproduce the coefficients of eqs. 7.8-7.14 (Table 7-1),
 * and the strut and analog link follow eq. 7.6-7.7.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "test-util.h"

#include "model/model.h"
#include "model/preset.h"
#include "test-config.h"


/* Table 7-1 prints four to five digits. */
#define TABLE_7_1 5e-4

static fs_config cfg;

static int load_ch7(void **state)
{
	(void)state;
	return fs_test_load_preset(FS_PRESETS_DIR "/kroeger-ch7.yaml", &cfg);
}

static void strut_and_analog_link_eq_7_6_7_7(void **state)
{
	(void)state;
	const fs_model *m = &cfg.model;
	assert_rel(m->kom, 7.06e5, 1e-3);        /* 10 x 24 / 34 x 1e5 */
	assert_rel(m->kao, 17.142e5, 1e-4);      /* K_5O */
	assert_rel(m->cao, 176.3, 1e-3);         /* C_5O = 15 (K_5O/K_5m)^2 */
	/* in series with the strut the analog link is the flight link again */
	assert_rel(1 / (1 / m->kao + 1 / m->kom), m->kam, 1e-12);
}

static void stand_matrices_match_eqs_7_8_to_7_12(void **state)
{
	(void)state;
	const fs_model *m = &cfg.model;
	int n = fs_model_dim(m, FS_ASM_STAND);
	assert_int_equal(n, 5);
	double M[25], C[25], K[25];
	fs_model_assemble(m, FS_ASM_STAND, M, C, K);
	/* normalised by M_i as Kroeger writes them */
#define KN(i, j) (K[(i) * 5 + (j)] / M[(i) * 5 + (i)])
#define CN(i, j) (C[(i) * 5 + (j)] / M[(i) * 5 + (i)])
	assert_rel(KN(0, 0), 1.287e5, TABLE_7_1);   /* eq. 7.8  */
	assert_rel(-KN(0, 1), 1.287e5, TABLE_7_1);
	assert_rel(CN(0, 0), 9.6525, TABLE_7_1);
	assert_rel(1 / M[0], 0.6435, TABLE_7_1);    /* F_out coefficient */
	assert_rel(KN(1, 1), 3.861e5, TABLE_7_1);   /* eq. 7.9  */
	assert_rel(-KN(1, 0), 1.5444e5, TABLE_7_1);
	assert_rel(-KN(1, 2), 2.3166e5, TABLE_7_1);
	assert_rel(CN(1, 1), 23.166, TABLE_7_1);
	assert_rel(-CN(1, 0), 11.583, TABLE_7_1);
	assert_rel(KN(2, 2), 6.7568e5, TABLE_7_1);  /* eq. 7.10 */
	assert_rel(-KN(2, 1), 2.8958e5, TABLE_7_1);
	assert_rel(-KN(2, 3), 3.861e5, TABLE_7_1);
	assert_rel(CN(2, 2), 28.958, TABLE_7_1);
	assert_rel(KN(3, 3), 11.583e5, TABLE_7_1);  /* eq. 7.11 */
	assert_rel(-KN(3, 2), 5.148e5, TABLE_7_1);
	assert_rel(-KN(3, 4), 6.435e5, TABLE_7_1);
	assert_rel(CN(3, 3), 38.61, TABLE_7_1);
	assert_rel(KN(4, 4), 42.745e5, TABLE_7_1);  /* eq. 7.12 */
	assert_rel(-KN(4, 3), 9.653e5, TABLE_7_1);
	assert_rel(CN(4, 4), 369.3, TABLE_7_1);
	assert_rel(-CN(4, 3), 28.958, TABLE_7_1);
	/* the x0 coupling of eq. 7.12: K_5O/M5 and C_5O/M5 */
	assert_rel(m->kao / M[24], 33.093e5, TABLE_7_1);
	assert_rel(m->cao / M[24], 340.35, TABLE_7_1);
	/* eq. 7.14: 1/M_v */
	assert_rel(1 / fs_model_vehicle_mass(m), 0.193044, TABLE_7_1);
#undef KN
#undef CN
}

static void flight_assembly_adds_motor_on_its_link(void **state)
{
	(void)state;
	const fs_model *m = &cfg.model;
	int n = fs_model_dim(m, FS_ASM_FLIGHT);
	assert_int_equal(n, 6);
	double M[36], K[36];
	fs_model_assemble(m, FS_ASM_FLIGHT, M, NULL, K);
	assert_rel(M[35], 0.518, 1e-12);
	assert_rel(K[35], 5e5, 1e-12);
	assert_rel(-K[4 * 6 + 5], 5e5, 1e-12);
	/* free-free: every row of K sums to zero (a rigid mode exists) */
	for (int i = 0; i < n; i++) {
		double s = 0;
		for (int j = 0; j < n; j++)
			s += K[i * n + j];
		assert_true(fabs(s) < 1e-6);
	}
}

static void appendix_b_model_derives_flight_link(void **state)
{
	(void)state;
	fs_config b;
	fs_error err;
	int rc = fs_preset_load(FS_PRESETS_DIR "/kroeger-appb-stand.yaml", &b, &err);
	if (rc)
		fail_msg("%s", err.msg);
	assert_rel(b.model.masses[0].m, 1800 / 386.0, 1e-12);
	assert_rel(b.model.masses[1].m, 200 / 386.0, 1e-12);
	assert_rel(b.model.motor.m0, 200 / 386.0, 1e-12);
	assert_rel(b.model.kao, 17.15e5, 1e-12);
	/* 17.15e5 in series with 7.06e5 is the 5e5 flight link of Figure B-1 */
	assert_rel(b.model.kam, 5.0e5, 1e-3);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(strut_and_analog_link_eq_7_6_7_7),
		cmocka_unit_test(stand_matrices_match_eqs_7_8_to_7_12),
		cmocka_unit_test(flight_assembly_adds_motor_on_its_link),
		cmocka_unit_test(appendix_b_model_derives_flight_link),
	};
	return cmocka_run_group_tests(tests, load_ch7, NULL);
}
