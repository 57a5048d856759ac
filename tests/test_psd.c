/*
 * test_psd.c - Welch PSD: a sine of known amplitude gives its RMS in its
 * band and its frequency as the peak; Parseval: the PSD integrates to the
 * variance (seed 002's "grinds" are band RMS values of such spectra).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "analysis/psd.h"
#include "test-util.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define N 16384
#define FS 1000.0

static void sine_band_rms_and_peak(void **state)
{
	(void)state;
	static double x[N];
	for (size_t i = 0; i < N; i++)
		x[i] = 3.0 * sin(2 * M_PI * 50.0 * i / FS) + 0.25;
	fs_psd p;
	fs_error err;
	for (int w = 0; w < 4; w++) {
		assert_int_equal(fs_psd_welch(x, N, FS, 1024, 0.5, (fs_window)w, &p, &err), FS_OK);
		/* the mean is removed per segment; the band holds the whole sine */
		assert_rel(fs_psd_band_rms(&p, 40, 60), 3.0 / sqrt(2.0), 0.01);
		double f, v;
		assert_int_equal(fs_psd_peaks(&p, 1, &f, &v), 1);
		assert_true(fabs(f - 50.0) <= p.df);
		fs_psd_clear(&p);
	}
}

static void parseval_integral_is_variance(void **state)
{
	(void)state;
	static double x[N];
	uint64_t s = 12345;
	double mean = 0, var = 0;
	for (size_t i = 0; i < N; i++) {
		s = s * 6364136223846793005ULL + 1442695040888963407ULL;
		x[i] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
		mean += x[i] / N;
	}
	for (size_t i = 0; i < N; i++)
		var += (x[i] - mean) * (x[i] - mean) / N;
	fs_psd p;
	fs_error err;
	/* rectangular window, no overlap: the segments tile the signal, so the
	   integral is the mean of the segment variances, exactly */
	assert_int_equal(fs_psd_welch(x, N, FS, 1024, 0.0, FS_WIN_RECT, &p, &err), FS_OK);
	double integral = 0;
	for (size_t k = 0; k < p.n; k++)
		integral += p.psd[k] * p.df;
	assert_rel(integral, var, 0.01);
	fs_psd_clear(&p);
	/* Hann with overlap: the same on average */
	assert_int_equal(fs_psd_welch(x, N, FS, 1024, 0.5, FS_WIN_HANN, &p, &err), FS_OK);
	assert_rel(fs_psd_band_rms(&p, 0, FS / 2), sqrt(var), 0.02);
	fs_psd_clear(&p);
}

static void bad_arguments(void **state)
{
	(void)state;
	double x[16] = {0};
	fs_psd p;
	fs_error err;
	assert_int_equal(fs_psd_welch(x, 16, 0, 8, 0.5, FS_WIN_HANN, &p, &err), FS_ERR_INPUT);
	assert_int_equal(fs_psd_welch(x, 16, 100, 32, 0.5, FS_WIN_HANN, &p, &err), FS_ERR_INPUT);
	assert_int_equal(fs_psd_welch(x, 16, 100, 8, 1.0, FS_WIN_HANN, &p, &err), FS_ERR_INPUT);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(sine_band_rms_and_peak),
		cmocka_unit_test(parseval_integral_is_variance),
		cmocka_unit_test(bad_arguments),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
