/*
 * routh.c - the Routh–Hurwitz array (Kroeger 1964, Appendix B "Routh's
 * Stability Criteria"; eqs. 6.18–6.24 of Chapter VI, and 6.54), with the
 * epsilon and row-of-zeros special cases, frequency scaling and row
 * normalisation, cross-checked against the roots from gsl_poly_complex_solve.
 * See routh.h for the conventions.
 */
#include "analysis/routh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>

/* A rebuild with eps_rel / EPS_CHECK_FACTOR must give the same signs: the
 * numeric epsilon is then small enough to stand for the limit 0+. */
#define EPS_CHECK_FACTOR 100.0

/* An array being built: n + 1 rows of `width` doubles (zero padded). */
typedef struct {
	double *a;
	fs_routh_special *sp; /* at most n entries (rows 1 … n) */
	int n_sp;
	int sign_changes;
	int imag_axis;
	int first_zero_row; /* −1: none */
} routh_array;

struct fs_routh {
	int n;           /* degree                                           */
	int width;       /* row storage: n/2 + 2 (one column of padding)      */
	double omega0;   /* s = omega0 sigma                                  */
	fs_routh_opts opts;
	routh_array arr;
	double *first;   /* first column, n + 1                               */
	double *root_re, *root_im; /* unscaled, n (or 0 on GSL failure)      */
	int n_roots;
	int root_rhp, root_imag;
	bool consistent;
	char warning[FS_ERROR_MSG_MAX];
};

void fs_routh_opts_default(fs_routh_opts *o)
{
	o->zero_tol = 1e-11;
	o->eps_rel = 1e-9;
	o->imag_tol = 1e-8;
	o->scale = true;
}

static int row_len(int n, int row)
{
	return (n - row) / 2 + 1;
}

static double row_max(const double *row, int len)
{
	double m = 0;
	for (int j = 0; j < len; j++)
		m = fmax(m, fabs(row[j]));
	return m;
}

static int sign_of(double x)
{
	return x > 0 ? 1 : x < 0 ? -1 : 0;
}

/* Sign changes of the first column between rows `from` and `to`. */
static int changes(const double *a, int w, int from, int to)
{
	int k = 0;
	for (int i = from + 1; i <= to; i++)
		k += sign_of(a[i * w]) != sign_of(a[(i - 1) * w]);
	return k;
}

/* Appendix B: b_j = (p1[0] p2[j+1] − p2[0] p1[j+1]) / p1[0], where p2 and
 * p1 are the two rows above.  A difference that is only rounding of its
 * two products is exactly zero, so that the special cases can be seen. */
static void next_row(const double *p2, const double *p1, double *row, int len,
		     double zero_tol)
{
	for (int j = 0; j < len; j++) {
		double t1 = p1[0] * p2[j + 1], t2 = p2[0] * p1[j + 1];
		double x = t1 - t2;
		row[j] = fabs(x) <= zero_tol * (fabs(t1) + fabs(t2)) ? 0.0 : x / p1[0];
	}
}

static void record(routh_array *ra, int row, fs_routh_kind kind)
{
	ra->sp[ra->n_sp].row = row;
	ra->sp[ra->n_sp].kind = kind;
	ra->n_sp++;
}

/* The special cases of row k, then its normalisation to a largest
 * magnitude of 1 (a positive factor: no sign changes). */
static void finish_row(routh_array *ra, int n, int w, int k, double eps_rel)
{
	double *row = ra->a + (size_t)k * w;
	int len = row_len(n, k);
	double mx = row_max(row, len);
	if (mx == 0) {
		/* Row of zeros: A(s) = sum up[j] s^(p − 2j) from the row above;
		 * the row becomes dA/ds, coefficients up[j] (p − 2j). */
		const double *up = row - w;
		int p = n - k + 1;
		for (int j = 0; j < len; j++)
			row[j] = up[j] * (p - 2 * j);
		record(ra, k, FS_ROUTH_ZERO_ROW);
		if (ra->first_zero_row < 0)
			ra->first_zero_row = k;
		mx = row_max(row, len);
	} else if (row[0] == 0) {
		row[0] = eps_rel * mx; /* epsilon method, epsilon -> 0+ */
		record(ra, k, FS_ROUTH_EPSILON);
	}
	for (int j = 0; j < len; j++)
		row[j] /= mx;
}

/* Builds the whole array of the scaled polynomial d (d[0] != 0). */
static void build(routh_array *ra, int n, int w, const double *d,
		  double zero_tol, double eps_rel)
{
	memset(ra->a, 0, sizeof *ra->a * (size_t)(n + 1) * w);
	ra->n_sp = 0;
	ra->first_zero_row = -1;
	for (int i = 0; i <= n; i++)
		ra->a[(i % 2) * w + i / 2] = d[i];
	double m0 = row_max(ra->a, row_len(n, 0));
	for (int j = 0; j < row_len(n, 0); j++)
		ra->a[j] /= m0;
	finish_row(ra, n, w, 1, eps_rel);
	for (int k = 2; k <= n; k++) {
		double *row = ra->a + (size_t)k * w;
		next_row(row - 2 * w, row - w, row, row_len(n, k), zero_tol);
		finish_row(ra, n, w, k, eps_rel);
	}
	ra->sign_changes = changes(ra->a, w, 0, n);
	ra->imag_axis = 0;
	if (ra->first_zero_row > 0) {
		/* A's roots come in pairs ±s: its right-half-plane roots, the
		 * sign changes from the auxiliary row down, mirror as many in
		 * the left half plane; the rest lie on the imaginary axis. */
		int aux_row = ra->first_zero_row - 1;
		int deg = n - aux_row;
		ra->imag_axis = deg - 2 * changes(ra->a, w, aux_row, n);
	}
}

/* d = p(omega0 sigma) / |c_n omega0^n| in powers of sigma, highest first;
 * omega0 = |c_last / c_n|^(1/m), c_last the lowest non-zero coefficient and
 * m the number of non-zero roots (the geometric mean of their magnitudes).
 * Logarithms keep 1e±300 coefficients from overflowing on the way. */
static fs_status scale_poly(const double *c, int n, bool scale, double *d,
			    double *omega0, fs_error *err)
{
	int m = n;
	while (m > 0 && c[m] == 0)
		m--;
	double lw = 0, l0 = log(fabs(c[0]));
	if (scale && m > 0)
		lw = (log(fabs(c[m])) - l0) / m;
	*omega0 = exp(lw);
	for (int i = 0; i <= n; i++) {
		if (c[i] == 0) {
			d[i] = 0;
			continue;
		}
		d[i] = scale ? copysign(exp(log(fabs(c[i])) - l0 - i * lw), c[i])
			     : c[i] / fabs(c[0]);
		if (d[i] == 0 || !isfinite(d[i]) || !isfinite(*omega0))
			return fs_error_set(err, FS_ERR_RANGE,
				"routh: coefficient %d (of s^%d) = %g is out of double "
				"range relative to the leading one %g after scaling; "
				"rescale the polynomial", i, n - i, c[i], c[0]);
	}
	return FS_OK;
}

/* Roots of d (exact zero roots first), unscaled into r; classified on the
 * scaled values.  Returns a GSL status. */
static int find_roots(fs_routh *r, const double *d)
{
	int n = r->n, m = n;
	while (m > 0 && d[m] == 0)
		m--;
	r->root_rhp = r->root_imag = 0;
	for (int i = 0; i < n - m; i++) {
		r->root_re[i] = r->root_im[i] = 0;
		r->root_imag++;
	}
	if (m <= 0) {
		r->n_roots = n;
		return GSL_SUCCESS;
	}
	double *a = malloc(sizeof *a * (size_t)(m + 1));
	double *z = malloc(sizeof *z * 2 * (size_t)m);
	int rc = GSL_ENOMEM;
	if (a && z) {
		for (int j = 0; j <= m; j++)
			a[j] = d[m - j]; /* GSL: lowest power first */
		fs_gsl_errors_off();
		gsl_poly_complex_workspace *ws = gsl_poly_complex_workspace_alloc(m + 1);
		rc = ws ? gsl_poly_complex_solve(a, m + 1, ws, z) : GSL_ENOMEM;
		gsl_poly_complex_workspace_free(ws);
	}
	if (rc == GSL_SUCCESS) {
		for (int i = 0; i < m; i++) {
			double re = z[2 * i], im = z[2 * i + 1];
			if (fabs(re) <= r->opts.imag_tol * hypot(re, im))
				r->root_imag++;
			else if (re > 0)
				r->root_rhp++;
			r->root_re[n - m + i] = re * r->omega0;
			r->root_im[n - m + i] = im * r->omega0;
		}
		r->n_roots = n;
	}
	free(a);
	free(z);
	return rc;
}

/* Compares the array with the roots and with a smaller epsilon. */
static fs_status cross_check(fs_routh *r, const double *d, int gsl_rc)
{
	r->consistent = true;
	r->warning[0] = 0;
	if (gsl_rc != GSL_SUCCESS) {
		r->consistent = false;
		r->root_rhp = r->root_imag = -1;
		snprintf(r->warning, sizeof r->warning,
			 "root cross-check unavailable: gsl_poly_complex_solve: %s",
			 gsl_strerror(gsl_rc));
		return FS_OK;
	}
	if (r->root_rhp != r->arr.sign_changes || r->root_imag != r->arr.imag_axis) {
		r->consistent = false;
		snprintf(r->warning, sizeof r->warning,
			 "Routh array gives %d right-half-plane and %d imaginary-axis "
			 "roots but the roots of the polynomial give %d and %d (roots "
			 "within %g of the axis, repeated roots or a near-degenerate "
			 "array are hard to classify)", r->arr.sign_changes,
			 r->arr.imag_axis, r->root_rhp, r->root_imag, r->opts.imag_tol);
		return FS_OK;
	}
	bool has_eps = false;
	for (int i = 0; i < r->arr.n_sp; i++)
		has_eps |= r->arr.sp[i].kind == FS_ROUTH_EPSILON;
	if (!has_eps)
		return FS_OK;
	routh_array chk = { 0 };
	chk.a = malloc(sizeof *chk.a * (size_t)(r->n + 1) * r->width);
	chk.sp = malloc(sizeof *chk.sp * (size_t)(r->n + 1));
	if (!chk.a || !chk.sp) {
		free(chk.a);
		free(chk.sp);
		return FS_ERR_NOMEM;
	}
	build(&chk, r->n, r->width, d, r->opts.zero_tol,
	      r->opts.eps_rel / EPS_CHECK_FACTOR);
	if (chk.sign_changes != r->arr.sign_changes) {
		r->consistent = false;
		snprintf(r->warning, sizeof r->warning,
			 "epsilon method: %d sign changes with epsilon = %g but %d "
			 "with %g; the limit epsilon -> 0+ is not resolved",
			 r->arr.sign_changes, r->opts.eps_rel, chk.sign_changes,
			 r->opts.eps_rel / EPS_CHECK_FACTOR);
	}
	free(chk.a);
	free(chk.sp);
	return FS_OK;
}

static fs_status check_input(const double *coef, int degree,
			     const fs_routh_opts *o, fs_error *err)
{
	if (!coef)
		return fs_error_set(err, FS_ERR_INPUT, "routh: no coefficients given");
	if (degree < 1)
		return fs_error_set(err, FS_ERR_INPUT,
			"routh: degree %d: need a polynomial of degree 1 or more "
			"(at least two coefficients c_n … c_0)", degree);
	if (degree > FS_ROUTH_MAX_DEGREE)
		return fs_error_set(err, FS_ERR_RANGE,
			"routh: degree %d exceeds the limit of %d", degree,
			FS_ROUTH_MAX_DEGREE);
	for (int i = 0; i <= degree; i++)
		if (!isfinite(coef[i]))
			return fs_error_set(err, FS_ERR_INPUT,
				"routh: coefficient %d (of s^%d) is %g: coefficients "
				"must be finite numbers", i, degree - i, coef[i]);
	if (coef[0] == 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"routh: leading coefficient (of s^%d) is zero: give c_n "
			"… c_0 with c_n != 0, without leading zeros", degree);
	if (!(o->zero_tol >= 0 && o->zero_tol < 1) ||
	    !(o->eps_rel > 0 && o->eps_rel < 1) ||
	    !(o->imag_tol >= 0 && o->imag_tol < 1))
		return fs_error_set(err, FS_ERR_INPUT,
			"routh: tolerances zero_tol = %g, eps_rel = %g, imag_tol = "
			"%g: need 0 <= zero_tol < 1, 0 < eps_rel < 1, 0 <= "
			"imag_tol < 1", o->zero_tol, o->eps_rel, o->imag_tol);
	return FS_OK;
}

static fs_routh *alloc_routh(int n)
{
	fs_routh *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->n = n;
	r->width = n / 2 + 2;
	r->arr.a = calloc((size_t)(n + 1) * r->width, sizeof *r->arr.a);
	r->arr.sp = calloc((size_t)n + 1, sizeof *r->arr.sp);
	r->first = calloc((size_t)n + 1, sizeof *r->first);
	r->root_re = calloc((size_t)n, sizeof *r->root_re);
	r->root_im = calloc((size_t)n, sizeof *r->root_im);
	if (!r->arr.a || !r->arr.sp || !r->first || !r->root_re || !r->root_im)
		fs_routh_free(&r);
	return r;
}

fs_status fs_routh_create_opts(const double *coef, int degree,
			       const fs_routh_opts *opts, fs_routh **out,
			       fs_error *err)
{
	fs_routh_opts o;
	if (opts)
		o = *opts;
	else
		fs_routh_opts_default(&o);
	fs_error_clear(err);
	if (out)
		*out = NULL;
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "routh: no output handle");
	fs_status s = check_input(coef, degree, &o, err);
	if (s)
		return s;
	fs_routh *r = alloc_routh(degree);
	double *d = malloc(sizeof *d * ((size_t)degree + 1));
	if (!r || !d) {
		free(d);
		fs_routh_free(&r);
		return fs_error_set(err, FS_ERR_NOMEM, "routh: out of memory "
				    "(degree %d)", degree);
	}
	r->opts = o;
	s = scale_poly(coef, degree, o.scale, d, &r->omega0, err);
	if (!s) {
		build(&r->arr, r->n, r->width, d, o.zero_tol, o.eps_rel);
		for (int i = 0; i <= r->n; i++)
			r->first[i] = r->arr.a[(size_t)i * r->width];
		s = cross_check(r, d, find_roots(r, d));
		if (s)
			fs_error_set(err, s, "routh: out of memory (degree %d)", degree);
	}
	free(d);
	if (s)
		fs_routh_free(&r);
	*out = r;
	return s;
}

fs_status fs_routh_create(const double *coef, int degree, fs_routh **out,
			  fs_error *err)
{
	return fs_routh_create_opts(coef, degree, NULL, out, err);
}

void fs_routh_free(fs_routh **r)
{
	if (!r || !*r)
		return;
	free((*r)->arr.a);
	free((*r)->arr.sp);
	free((*r)->first);
	free((*r)->root_re);
	free((*r)->root_im);
	free(*r);
	*r = NULL;
}

int fs_routh_degree(const fs_routh *r) { return r->n; }
double fs_routh_omega0(const fs_routh *r) { return r->omega0; }
int fs_routh_rows(const fs_routh *r) { return r->n + 1; }

int fs_routh_row_length(const fs_routh *r, int row)
{
	return row < 0 || row > r->n ? 0 : row_len(r->n, row);
}

double fs_routh_element(const fs_routh *r, int row, int col)
{
	if (col < 0 || col >= fs_routh_row_length(r, row))
		return 0.0;
	return r->arr.a[(size_t)row * r->width + col];
}

const double *fs_routh_first_column(const fs_routh *r) { return r->first; }
int fs_routh_sign_changes(const fs_routh *r) { return r->arr.sign_changes; }
int fs_routh_rhp(const fs_routh *r) { return r->arr.sign_changes; }
int fs_routh_imag_axis(const fs_routh *r) { return r->arr.imag_axis; }
int fs_routh_special_count(const fs_routh *r) { return r->arr.n_sp; }

fs_routh_special fs_routh_special_case(const fs_routh *r, int i)
{
	if (i < 0 || i >= r->arr.n_sp)
		return (fs_routh_special){ .row = -1, .kind = FS_ROUTH_EPSILON };
	return r->arr.sp[i];
}

const char *fs_routh_kind_name(fs_routh_kind k)
{
	return k == FS_ROUTH_ZERO_ROW ? "zero_row" : "epsilon";
}

int fs_routh_root_count(const fs_routh *r) { return r->n_roots; }

fs_status fs_routh_root(const fs_routh *r, int i, double *re, double *im)
{
	if (i < 0 || i >= r->n_roots) {
		*re = *im = NAN;
		return FS_ERR_RANGE;
	}
	*re = r->root_re[i];
	*im = r->root_im[i];
	return FS_OK;
}

int fs_routh_root_rhp(const fs_routh *r) { return r->root_rhp; }
int fs_routh_root_imag_axis(const fs_routh *r) { return r->root_imag; }
bool fs_routh_consistent(const fs_routh *r) { return r->consistent; }
const char *fs_routh_warning(const fs_routh *r) { return r->warning; }

/* ---- Appendix B two-mass model ---------------------------------------- */

static bool kroeger_args_ok(double sk, double sc, double m1, double m2,
			    double k, double c)
{
	return isfinite(sk) && isfinite(sc) && isfinite(m1) && isfinite(m2) &&
	       isfinite(k) && isfinite(c) && m1 > 0 && m2 > 0 && k > 0 && c >= 0;
}

fs_status fs_routh_kroeger_quartic(double sk, double sc, double m1, double m2,
				   double k, double c, double coef[5])
{
	if (!kroeger_args_ok(sk, sc, m1, m2, k, c))
		return FS_ERR_INPUT;
	/* a^2, b^2, 2 zeta1 a, 2 zeta2 b of the definitions after 6.17 */
	double a2 = k / m1, b2 = k / m2, q = c / m1, d = c / m2;
	coef[0] = 1;
	coef[1] = sc * q + d;                                /* 2(S_c z1 a + z2 b) */
	coef[2] = sk * a2 + q * d * (sc - 1) + b2;
	coef[3] = a2 * d * (sk - 1) + q * b2 * (sc - 1);     /* 2ab[z2 a(S_k−1)+z1 b(S_c−1)] */
	coef[4] = a2 * b2 * (sk - 1);                        /* eq. 6.18 */
	return FS_OK;
}

fs_status fs_routh_kroeger_conditions(double sk, double sc, double m1,
				      double m2, double k, double c,
				      fs_routh_kroeger_cond *out)
{
	double q[5];
	fs_status s = fs_routh_kroeger_quartic(sk, sc, m1, m2, k, c, q);
	if (s)
		return s;
	for (int i = 0; i < 4; i++)
		out->n[i] = q[i + 1];
	const double *n = out->n;
	out->m1 = n[0] != 0 ? n[1] - n[2] / n[0] : NAN;             /* 6.23 */
	out->m3 = out->m1 != 0 && !isnan(out->m1)
		? n[2] - n[0] * n[3] / out->m1 : NAN;
	out->holds[0] = n[0] > 0;                                    /* 6.19 */
	out->holds[1] = out->m1 > 0;                                 /* 6.20 */
	out->holds[2] = out->m3 > 0;                                 /* 6.21 */
	out->holds[3] = n[3] > 0;                                    /* 6.22 */
	out->stable = out->holds[0] && out->holds[1] && out->holds[2] &&
		      out->holds[3];
	return FS_OK;
}
