/*
 * test-util.h - helpers shared by the unit tests: relative comparison in the
 * manner of GSL's gsl_test_rel, and paths into the source tree.
 * Include after <cmocka.h>.
 */
#ifndef FS_TEST_UTIL_H
#define FS_TEST_UTIL_H

#include <math.h>
#include <stdio.h>

#include "model/preset.h"
#include "model/thrust.h" /* FS_PATH_MAX */

/* True when a and b agree to tol relative to the larger of the two. */
static inline int fs_test_rel_close(double a, double b, double tol)
{
	if (a == b)
		return 1;
	return fabs(a - b) <= tol * fmax(fabs(a), fabs(b));
}

/* Fails the test unless got agrees with want to rel of |want|. */
#define assert_rel(got, want, rel)                                            \
	do {                                                                  \
		double g_ = (got), w_ = (want);                               \
		if (!(fabs(g_ - w_) <= (rel) * fabs(w_)))                     \
			fail_msg("%s = %.8g, want %.8g (rel %.1e)", #got, g_, \
				 w_, (double)(rel));                          \
	} while (0)

/* dir/name in one of four rotating static buffers, so that a call can take
 * a few of them at once. */
static inline const char *fs_test_path(const char *dir, const char *name)
{
	static char buf[4][FS_PATH_MAX];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
	return buf[k];
}

/* Loads a preset for a group set-up: 0, or -1 with the core's message
 * printed (cmocka then reports the set-up as failed). */
static inline int fs_test_load_preset(const char *path, fs_config *cfg)
{
	fs_error err;
	if (fs_preset_load(path, cfg, &err)) {
		print_error("%s\n", err.msg);
		return -1;
	}
	return 0;
}

/* A thrust file in its own units (N for .eng and for a CSV that does not
 * say; the loader's conversion is tested in test_units.c). */
static inline fs_status fs_test_load_curve(const char *path, const char *motor,
					   fs_interp interp, fs_thrust **th,
					   fs_eng_info *info, fs_error *err)
{
	fs_thrust_file_opts o;
	fs_thrust_source src;
	fs_thrust_file_opts_default(&o);
	o.motor = motor;
	o.interp = interp;
	o.system = FS_UNITS_N_M_S;
	o.g = FS_G_M_PER_S2;
	o.units = "N";
	fs_status st = fs_thrust_load_file(path, &o, th, &src, err);
	if (!st && info)
		*info = src.eng;
	return st;
}

#endif
