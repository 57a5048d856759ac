/*
 * modes.c - eigen-analysis of the frozen system matrix (modes.h) with GSL's
 * real nonsymmetric eigensolver.
 */
#include "analysis/modes.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "model/model.h"
#include "sim/system.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* A complex eigenvalue whose imaginary part is below this fraction of its
 * magnitude is taken as real (the solver's rounding). */
#define FS_MODES_REAL_TOL 1e-10

const char *fs_mode_kind_name(fs_mode_kind k)
{
	static const char *const names[] = {"rigid", "real", "oscillatory"};
	return (unsigned)k < 3 ? names[k] : "?";
}

static int by_freq(const void *pa, const void *pb)
{
	const fs_mode_info *a = pa, *b = pb;
	if (a->freq_hz != b->freq_hz)
		return a->freq_hz < b->freq_hz ? -1 : 1;
	return (a->re > b->re) - (a->re < b->re);
}

/* A defective zero eigenvalue splits by about sqrt(eps) |lambda|_max in the
 * solver; this many times that is still "zero". */
#define FS_MODES_SPLIT 10.0

static void classify(double re, double im, double rigid_tol, fs_mode_info *m)
{
	double mag = hypot(re, im);
	m->re = re;
	m->im = fabs(im);
	m->freq_hz = mag / (2 * M_PI);
	m->zeta = mag > 0 ? -re / mag : 0;
	m->multiplicity = 1;
	if (mag <= rigid_tol) {
		/* a root at the origin (within rounding) has no damping
		   ratio: -re/|lambda| of a rounding residue is +-1 at random */
		m->kind = FS_MODE_KIND_RIGID;
		m->zeta = NAN;
		if (fabs(im) > FS_MODES_REAL_TOL * mag)
			m->multiplicity = 2; /* split into a tiny complex pair */
	} else if (fabs(im) <= FS_MODES_REAL_TOL * mag) {
		m->kind = FS_MODE_KIND_REAL;
		m->im = 0;
	} else {
		m->kind = FS_MODE_KIND_OSCILLATORY;
		m->multiplicity = 2;
	}
}

/* Eigenvalues of the n x n row-major A into (re, im) pairs. */
static fs_status eigenvalues(int n, double *A, double *re, double *im,
			     fs_error *err)
{
	fs_gsl_errors_off();
	gsl_matrix_view m = gsl_matrix_view_array(A, (size_t)n, (size_t)n);
	gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
	gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
	int rc = ev && w ? gsl_eigen_nonsymm(&m.matrix, ev, w) : GSL_ENOMEM;
	for (int i = 0; rc == GSL_SUCCESS && i < n; i++) {
		gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
		re[i] = GSL_REAL(z);
		im[i] = GSL_IMAG(z);
	}
	gsl_eigen_nonsymm_free(w);
	gsl_vector_complex_free(ev);
	if (rc != GSL_SUCCESS)
		return fs_error_set(err, FS_ERR_SOLVER, "modes: eigenvalues failed (%s)",
				    gsl_strerror(rc));
	return FS_OK;
}

fs_status fs_modes_compute(const fs_config *cfg, fs_mode mode, double t_s,
			   double rigid_rel, fs_mode_list *out, fs_error *err)
{
	memset(out, 0, sizeof *out);
	fs_system *sys;
	fs_status st = fs_system_create(cfg, mode, &sys, err);
	if (st)
		return st;
	int n = fs_system_dim(sys);
	double *A = malloc(sizeof(double) * (size_t)(n * n + 2 * n));
	out->mode = malloc(sizeof(fs_mode_info) * (size_t)n);
	if (!A || !out->mode) {
		st = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		goto done;
	}
	double *re = A + n * n, *im = re + n;
	fs_system_jacobian(t_s, A, sys);
	int nd = fs_system_modal_dim(sys);
	for (int i = 0; i < nd; i++) /* the leading nd x nd block, in place */
		memmove(A + i * nd, A + i * n, sizeof(double) * (size_t)nd);
	n = nd;
	if ((st = eigenvalues(n, A, re, im, err)))
		goto done;
	double biggest = 0;
	for (int i = 0; i < n; i++)
		biggest = fmax(biggest, hypot(re[i], im[i]));
	/* a defective double root at zero splits by ~sqrt(eps) |A| in the
	   solver, so "zero" is relative to the largest eigenvalue */
	double tol = rigid_rel * biggest;
	/* A mode well above that split but under tol is a real mode that the
	   rule would call rigid (a 1e15 link makes the stabilizer's modes look
	   "rigid"): the spread of the model is past what the rule resolves. */
	double split = FS_MODES_SPLIT * sqrt(DBL_EPSILON) * biggest;
	for (int i = 0; i < n; i++) {
		double mag = hypot(re[i], im[i]);
		if (mag > split && mag <= tol) {
			st = fs_error_set(err, FS_ERR_RANGE, "modes: a mode at |s| = "
				"%.4g 1/s is within %g of the fastest (%.4g 1/s), so it "
				"cannot be told from a rigid mode; the stiffness spread "
				"is too wide for the model (lower the stiffest link or "
				"raise the softest)", mag, rigid_rel, biggest);
			goto done;
		}
	}
	for (int i = 0; i < n; i++) {
		if (im[i] < 0 && fabs(im[i]) > FS_MODES_REAL_TOL * hypot(re[i], im[i]))
			continue; /* the conjugate of a listed pair */
		classify(re[i], im[i], tol, &out->mode[out->n++]);
	}
	qsort(out->mode, out->n, sizeof *out->mode, by_freq);
done:
	free(A);
	fs_system_free(&sys);
	if (st)
		fs_modes_clear(out);
	return st;
}

void fs_modes_clear(fs_mode_list *list)
{
	free(list->mode);
	list->mode = NULL;
	list->n = 0;
}

/* Index of the oscillatory mode of l nearest to m, or -1. */
static long nearest(const fs_mode_list *l, const fs_mode_info *m)
{
	long best = -1;
	double bd = INFINITY;
	for (size_t j = 0; j < l->n; j++) {
		const fs_mode_info *o = &l->mode[j];
		double d = hypot(o->re - m->re, o->im - m->im);
		if (o->kind == FS_MODE_KIND_OSCILLATORY && d < bd) {
			bd = d;
			best = (long)j;
		}
	}
	return best;
}

void fs_modes_shift(const fs_mode_list *ref, const fs_mode_list *other,
		    double *shift_hz, double *shift_zeta)
{
	for (size_t i = 0; i < ref->n; i++) {
		const fs_mode_info *r = &ref->mode[i];
		shift_hz[i] = shift_zeta[i] = NAN;
		if (r->kind != FS_MODE_KIND_OSCILLATORY)
			continue;
		/* only mutual nearest neighbours are the same mode; a mode
		   that one system has and the other lacks stays unmatched */
		long j = nearest(other, r);
		if (j < 0 || nearest(ref, &other->mode[j]) != (long)i)
			continue;
		shift_hz[i] = other->mode[j].freq_hz - r->freq_hz;
		shift_zeta[i] = other->mode[j].zeta - r->zeta;
	}
}

fs_status fs_modes_charpoly(const fs_config *cfg, fs_mode mode, double t_s,
			    double rigid_rel, int max_degree, double *coef,
			    int *degree, fs_error *err)
{
	fs_mode_list l;
	fs_status st = fs_modes_compute(cfg, mode, t_s, rigid_rel, &l, err);
	if (st)
		return st;
	int n = 0;
	for (size_t i = 0; i < l.n; i++)
		n += l.mode[i].multiplicity;
	if (n > max_degree || n > 256) {
		fs_modes_clear(&l);
		return fs_error_set(err, FS_ERR_RANGE,
			"characteristic polynomial of degree %d exceeds %d", n,
			max_degree);
	}
	/* multiply out (s - r) and (s^2 - 2 re s + |z|^2), lowest power first
	   in a scratch array, then reverse */
	double p[257] = {1};
	int d = 0;
	for (size_t i = 0; i < l.n; i++) {
		const fs_mode_info *m = &l.mode[i];
		bool rigid = m->kind == FS_MODE_KIND_RIGID;
		double re = rigid ? 0 : m->re, im = rigid ? 0 : m->im;
		double q[3] = {-re, 1, 0};
		int dq = 1;
		if (m->multiplicity == 2) {
			q[0] = re * re + im * im;
			q[1] = -2 * re;
			q[2] = 1;
			dq = 2;
		}
		for (int k = d + dq; k >= 0; k--) {
			double acc = 0;
			for (int j = 0; j <= dq; j++)
				if (k - j >= 0 && k - j <= d)
					acc += q[j] * p[k - j];
			p[k] = acc;
		}
		d += dq;
	}
	fs_modes_clear(&l);
	for (int k = 0; k <= d; k++)
		coef[k] = p[d - k];
	*degree = d;
	return FS_OK;
}

fs_status fs_modes_shapes(const fs_model *m, double *omega, double *phi,
			  fs_error *err)
{
	int n = fs_model_dim(m, FS_ASM_FLIGHT);
	size_t nn = (size_t)n * (size_t)n;
	double *M = calloc(2 * nn, sizeof(double));
	if (!M)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	double *K = M + nn;
	fs_model_assemble(m, FS_ASM_FLIGHT, M, NULL, K);
	double mdiag[FS_MAX_MASSES + 1];
	for (int i = 0; i < n; i++)
		mdiag[i] = M[i * n + i];
	fs_gsl_errors_off();
	gsl_matrix_view a = gsl_matrix_view_array(K, (size_t)n, (size_t)n);
	gsl_matrix_view b = gsl_matrix_view_array(M, (size_t)n, (size_t)n);
	gsl_vector *ev = gsl_vector_alloc((size_t)n);
	gsl_matrix *vec = gsl_matrix_alloc((size_t)n, (size_t)n);
	gsl_eigen_gensymmv_workspace *w = gsl_eigen_gensymmv_alloc((size_t)n);
	int rc = ev && vec && w ? gsl_eigen_gensymmv(&a.matrix, &b.matrix, ev, vec, w)
				: GSL_ENOMEM;
	if (rc == GSL_SUCCESS)
		rc = gsl_eigen_gensymmv_sort(ev, vec, GSL_EIGEN_SORT_VAL_ASC);
	for (int k = 0; rc == GSL_SUCCESS && k < n; k++) {
		double lam = gsl_vector_get(ev, (size_t)k), norm = 0, big = 0;
		omega[k] = lam > 0 ? sqrt(lam) : 0;
		for (int j = 0; j < n; j++) {
			double v = gsl_matrix_get(vec, (size_t)j, (size_t)k);
			norm += mdiag[j] * v * v;
			if (fabs(v) > fabs(big))
				big = v;
		}
		double sc = (big < 0 ? -1.0 : 1.0) / sqrt(norm);
		for (int j = 0; j < n; j++)
			phi[k * n + j] = sc * gsl_matrix_get(vec, (size_t)j, (size_t)k);
	}
	gsl_eigen_gensymmv_free(w);
	gsl_matrix_free(vec);
	gsl_vector_free(ev);
	free(M);
	if (rc != GSL_SUCCESS)
		return fs_error_set(err, FS_ERR_SOLVER, "mode shapes: eigenvectors "
				    "failed (%s)", gsl_strerror(rc));
	return FS_OK;
}
