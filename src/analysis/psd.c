/*
 * psd.c - Welch PSD over gsl_fft_real (psd.h).
 */
#include "analysis/psd.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const win_names[] = {"hann", "rect", "hamming", "blackman"};

bool fs_window_parse(const char *s, fs_window *out)
{
	for (int i = 0; i < 4; i++)
		if (!strcmp(s, win_names[i])) {
			*out = (fs_window)i;
			return true;
		}
	return false;
}

static double window(fs_window w, size_t i, size_t n)
{
	double x = 2 * M_PI * (double)i / (double)(n - 1);
	switch (w) {
	case FS_WIN_RECT: return 1;
	case FS_WIN_HAMMING: return 0.54 - 0.46 * cos(x);
	case FS_WIN_BLACKMAN: return 0.42 - 0.5 * cos(x) + 0.08 * cos(2 * x);
	case FS_WIN_HANN: default: return 0.5 - 0.5 * cos(x);
	}
}

/* Adds |FFT(seg)|^2 of one windowed, mean-removed segment to acc. */
static int add_segment(const double *x, size_t m, const double *w, double *buf,
		       gsl_fft_real_wavetable *wt, gsl_fft_real_workspace *ws,
		       double *acc)
{
	double mean = 0;
	for (size_t i = 0; i < m; i++)
		mean += x[i] / (double)m;
	for (size_t i = 0; i < m; i++)
		buf[i] = (x[i] - mean) * w[i];
	int rc = gsl_fft_real_transform(buf, 1, m, wt, ws);
	if (rc)
		return rc;
	/* half-complex: buf[0] = DC, then (re, im) pairs, buf[m-1] = Nyquist
	   when m is even */
	acc[0] += buf[0] * buf[0];
	for (size_t k = 1; k < (m + 1) / 2; k++)
		acc[k] += buf[2 * k - 1] * buf[2 * k - 1] + buf[2 * k] * buf[2 * k];
	if (m % 2 == 0)
		acc[m / 2] += buf[m - 1] * buf[m - 1];
	return 0;
}

fs_status fs_psd_welch(const double *x, size_t n, double fs_hz, size_t m,
		       double overlap, fs_window win, fs_psd *out, fs_error *err)
{
	memset(out, 0, sizeof *out);
	if (!(fs_hz > 0) || m < 8 || m > n || !(overlap >= 0 && overlap < 1))
		return fs_error_set(err, FS_ERR_INPUT,
			"psd: need a sample rate > 0, 8 <= segment <= %zu samples and "
			"0 <= overlap < 1", n);
	size_t nf = m / 2 + 1, hop = (size_t)floor((double)m * (1 - overlap));
	if (hop < 1)
		hop = 1;
	double *w = malloc(sizeof(double) * m), *buf = malloc(sizeof(double) * m);
	out->freq = calloc(nf, sizeof(double));
	out->psd = calloc(nf, sizeof(double));
	gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc(m);
	gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc(m);
	fs_status s = FS_OK;
	if (!w || !buf || !out->freq || !out->psd || !wt || !ws)
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	double u = 0;
	for (size_t i = 0; !s && i < m; i++) {
		w[i] = window(win, i, m);
		u += w[i] * w[i];
	}
	fs_gsl_errors_off();
	for (size_t start = 0; !s && start + m <= n; start += hop) {
		if (add_segment(x + start, m, w, buf, wt, ws, out->psd))
			s = fs_error_set(err, FS_ERR_SOLVER, "psd: FFT failed");
		out->segments++;
	}
	if (!s) {
		/* one-sided density: 2 |X|^2 / (fs sum w^2), DC and Nyquist once */
		out->n = nf;
		out->df = fs_hz / (double)m;
		for (size_t k = 0; k < nf; k++) {
			bool edge = k == 0 || (m % 2 == 0 && k == m / 2);
			out->psd[k] *= (edge ? 1.0 : 2.0) / (fs_hz * u * (double)out->segments);
			out->freq[k] = (double)k * out->df;
		}
	}
	free(w);
	free(buf);
	gsl_fft_real_wavetable_free(wt);
	gsl_fft_real_workspace_free(ws);
	if (s)
		fs_psd_clear(out);
	return s;
}

void fs_psd_clear(fs_psd *p)
{
	free(p->freq);
	free(p->psd);
	memset(p, 0, sizeof *p);
}

double fs_psd_band_rms(const fs_psd *p, double lo, double hi)
{
	double s = 0;
	for (size_t k = 0; k < p->n; k++)
		if (p->freq[k] >= lo && p->freq[k] <= hi)
			s += p->psd[k] * p->df; /* rectangle per bin: sums to the variance */
	return sqrt(s);
}

size_t fs_psd_peaks(const fs_psd *p, size_t k, double *freq, double *value)
{
	size_t found = 0;
	for (size_t i = 1; k > 0 && i + 1 < p->n; i++) {
		double v = p->psd[i];
		if (!(v > p->psd[i - 1] && v >= p->psd[i + 1]))
			continue;
		size_t j;
		if (found < k)
			j = found++;
		else if (v > value[k - 1])
			j = k - 1;
		else
			continue;
		value[j] = v;
		freq[j] = p->freq[i];
		for (; j > 0 && value[j] > value[j - 1]; j--) { /* keep descending */
			double t = value[j];
			value[j] = value[j - 1];
			value[j - 1] = t;
			t = freq[j];
			freq[j] = freq[j - 1];
			freq[j - 1] = t;
		}
	}
	return found;
}
