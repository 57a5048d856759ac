/*
 * psd.h - vibration spectra ("grinds", seed 002): Welch power spectral
 * density of a sampled signal with GSL's real FFT (segments, window,
 * overlap, mean removed per segment), one-sided, in units^2/Hz, with band
 * RMS over user bands and the spectral peaks.  Parseval: the integral of
 * the PSD over frequency is the signal's variance.
 */
#ifndef FS_PSD_H
#define FS_PSD_H

#include <stdbool.h>
#include <stddef.h>

#include "base/status.h"

typedef enum { FS_WIN_HANN, FS_WIN_RECT, FS_WIN_HAMMING, FS_WIN_BLACKMAN } fs_window;

typedef struct {
	size_t n;          /* frequencies 0 .. fs/2                              */
	double df;         /* Hz                                                 */
	double *freq;      /* Hz                                                 */
	double *psd;       /* units^2 / Hz                                       */
	size_t segments;   /* averaged                                           */
} fs_psd;

/* Parses "hann", "rect", "hamming", "blackman"; false if unknown. */
bool fs_window_parse(const char *s, fs_window *out /* OUT */);

/* Welch estimate of x[0..n) sampled at fs_hz with segments of seg samples
 * (seg <= n, >= 8), overlapping by overlap in [0, 1).  Release with
 * fs_psd_clear. */
fs_status fs_psd_welch(const double *x, size_t n, double fs_hz, size_t seg,
		       double overlap, fs_window win, fs_psd *out /* OUT */,
		       fs_error *err);

/* Releases what the value owns and zeroes it (NULL-safe contents; a value
 * the caller holds takes T *, handles are freed with T ** and set NULL). */
void fs_psd_clear(fs_psd *p);

/* RMS over [f_lo, f_hi] Hz: sqrt of the PSD integrated over the bins in
 * the band (trapezoid rule on the one-sided estimate). */
double fs_psd_band_rms(const fs_psd *p, double f_lo, double f_hi);

/* The k largest local maxima (above the DC bin), descending; returns how
 * many were found; freq/value arrays of k entries. */
size_t fs_psd_peaks(const fs_psd *p, size_t k, double *freq /* OUT */,
		    double *value /* OUT */);

#endif
