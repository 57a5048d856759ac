/*
 * cli_loop.c - parsing and building the open loop of `margins`, `nichols`
 * and `rlocus` (cli_loop.h): num/den, zeros-poles-gain or a preset's stand
 * loop, then sampling, transport lag and gain from loop.h.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_loop.h"
#include "analysis/sampledloop.h"
#include "analysis/standloop.h"

#define MAX_COEF 513      /* degree 512, loop.c's limit     */

int cli_loop_bad(const cli_loop_args *a, const char *opt, const char *msg)
{
	fprintf(stderr, "flightstand %s: %s%s%s\n", a->cmd, opt ? opt : "",
		opt ? ": " : "", msg);
	return CLI_BAD_INPUT;
}

/* ---- parsing ------------------------------------------------------- */

static int parse_number(const cli_loop_args *a, const char *opt, const char *v,
			double *dst)
{
	char *end;
	*dst = strtod(v, &end);
	if (end == v || *end || !isfinite(*dst)) {
		fprintf(stderr, "flightstand %s: %s: expected a finite number, got "
			"'%s'\n", a->cmd, opt, v);
		return CLI_BAD_INPUT;
	}
	return CLI_OK;
}


/* One complex entry of --zpk: "x", "yj", "x+yj", "x-j" (i also accepted). */
static bool parse_complex(const char *s, size_t len, double *re, double *im)
{
	char buf[128];
	if (len == 0 || len >= sizeof buf)
		return false;
	memcpy(buf, s, len);
	buf[len] = 0;
	char *e;
	double v = strtod(buf, &e);
	*re = 0, *im = 0;
	if (e == buf) { /* "j", "-j" */
		if ((buf[0] == '+' || buf[0] == '-') && (buf[1] == 'j' || buf[1] == 'i'))
			*im = buf[0] == '-' ? -1 : 1, e = buf + 2;
		else if (buf[0] == 'j' || buf[0] == 'i')
			*im = 1, e = buf + 1;
		else
			return false;
	} else if (*e == 'j' || *e == 'i') {
		*im = v, e++;
	} else if (*e == '+' || *e == '-') {
		*re = v;
		char *e2;
		double w = strtod(e, &e2);
		if (e2 == e + 1 || e2 == e) /* sign only: "1-j" */
			w = *e == '-' ? -1 : 1, e2 = e + 1;
		if (*e2 != 'j' && *e2 != 'i')
			return false;
		*im = w, e = e2 + 1;
	} else {
		*re = v;
	}
	return *e == 0 && isfinite(*re) && isfinite(*im);
}

/* A comma- or space-separated list of complex entries into pairs. */
static int parse_roots(const cli_loop_args *a, const char *what, const char *s,
		       size_t len, double *v, int *n_out)
{
	int n = 0;
	size_t i = 0;
	while (i < len) {
		i += strspn(s + i, " \t,");
		if (i >= len)
			break;
		size_t t = strcspn(s + i, " \t,;");
		if (t > len - i)
			t = len - i;
		if (n == MAX_COEF) {
			fprintf(stderr, "flightstand %s: --zpk: more than %d %s\n",
				a->cmd, MAX_COEF, what);
			return CLI_BAD_INPUT;
		}
		if (!parse_complex(s + i, t, &v[2 * n], &v[2 * n + 1])) {
			fprintf(stderr, "flightstand %s: --zpk: %s entry %d '%.*s' is "
				"not a number; give re or re+imj, e.g. -1+2j\n",
				a->cmd, what, n + 1, (int)t, s + i);
			return CLI_BAD_INPUT;
		}
		n++;
		i += t;
	}
	*n_out = n;
	return CLI_OK;
}

static int build_zpk(const cli_loop_args *a, fs_loop **l)
{
	const char *s1 = strchr(a->zpk, ';');
	const char *s2 = s1 ? strchr(s1 + 1, ';') : NULL;
	if (!s1 || !s2 || strchr(s2 + 1, ';'))
		return cli_loop_bad(a, "--zpk", "expected \"zeros;poles;gain\", e.g. "
			   "\";-1,-2+1j,-2-1j;10\" (empty zero list allowed)");
	static double z[2 * MAX_COEF], p[2 * MAX_COEF];
	int nz, np, rc = parse_roots(a, "zero", a->zpk, (size_t)(s1 - a->zpk), z,
				     &nz);
	if (!rc)
		rc = parse_roots(a, "pole", s1 + 1, (size_t)(s2 - s1 - 1), p, &np);
	double k;
	if (!rc)
		rc = parse_number(a, "--zpk (gain)", s2 + 1 + strspn(s2 + 1, " "), &k);
	if (rc)
		return rc;
	fs_error err;
	if (fs_loop_create_zpk(z, nz, p, np, k, l, &err))
		return cli_loop_bad(a, "--zpk", err.msg);
	return CLI_OK;
}

static int build_tf(const cli_loop_args *a, fs_loop **l)
{
	static double num[MAX_COEF], den[MAX_COEF];
	int nn, nd;
	int rc = cli_parse_poly(a->cmd, "--num", a->num, num, MAX_COEF, 1, &nn);
	if (!rc)
		rc = cli_parse_poly(a->cmd, "--den", a->den, den, MAX_COEF, 1, &nd);
	if (rc)
		return rc;
	fs_error err;
	if (fs_loop_create_tf(num, nn, den, nd, l, &err))
		return cli_loop_bad(a, "--num/--den", err.msg);
	return CLI_OK;
}

/* The stand's own loop broken at the actuator command (standloop.h). */
static int build_preset(const cli_loop_args *a, fs_loop **l)
{
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_status s = cfg ? cli_load_preset(a->preset, a->co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_standloop_create(cfg, a->at, l, &err);
	free(cfg);
	return s ? cli_fail(s, err.msg) : CLI_OK;
}

/* The loop of the arguments, sampled, delayed and scaled. */
int cli_loop_build(const cli_loop_args *a, fs_loop **l)
{
	int rc = a->preset ? build_preset(a, l) : a->zpk ? build_zpk(a, l) : build_tf(a, l);
	if (rc)
		return rc;
	fs_error err;
	const char *opt = NULL;
	if (a->have_ts && fs_loop_set_sampling(*l, a->ts, a->hold, &err))
		opt = "--ts";
	else if (fs_loop_set_delay(*l, a->delay, &err))
		opt = "--delay";
	else if (fs_loop_set_gain(*l, a->gain, &err))
		opt = "--gain";
	if (opt) {
		fs_loop_free(l);
		return err.status == FS_ERR_INPUT || err.status == FS_ERR_RANGE
			       ? cli_loop_bad(a, opt, err.msg)
			       : cli_fail(err.status, err.msg);
	}
	return CLI_OK;
}

/* Whether l's closed-loop poles all lie inside the unit circle. */
static bool sampled_stable(const fs_loop *l)
{
	double *p = NULL;
	size_t n = 0;
	fs_error err;
	if (fs_loop_closed_loop_poles(l, &p, &n, &err))
		return true;
	bool ok = true;
	for (size_t i = 0; i < n && ok; i++)
		ok = hypot(p[2 * i], p[2 * i + 1]) < 1;
	free(p);
	return ok;
}

double cli_loop_band(const cli_loop_args *a, double *lowest)
{
	*lowest = 0;
	if (!a->have_ts || !(a->ts > 0))
		return 0;
	const double n = FS_SAMPLEDLOOP_BAND_STEPS;
	double i0 = ceil(n * log10(a->ts)) - 1;
	double i1 = n * log10(a->ts / FS_SAMPLEDLOOP_BAND_SPAN);
	fs_loop *l = NULL;
	if (cli_loop_build(a, &l)) /* sampled at each period in turn below */
		return 0;
	double tu = 0;
	for (double i = i0; i > i1; i--) {
		double t = pow(10, i / n);
		fs_error err;
		if (a->delay > CLI_LOOP_BAND_MAX_LAG * t)
			break; /* the lag's states would grow the loop past use */
		if (fs_loop_set_sampling(l, t, a->hold, &err) || sampled_stable(l))
			continue;
		if (tu == 0)
			tu = t;
		*lowest = t;
	}
	fs_loop_free(&l);
	return tu;
}

/* ---- the callbacks of the loop rows (cli_loop.h) --------------------- */

int cli_loop_ts(void *ud, const char *o, const char *v)
{
	cli_loop_args *a = ud;
	a->have_ts = true;
	return parse_number(a, o, v, &a->ts);
}

int cli_loop_hold(void *ud, const char *o, const char *v)
{
	cli_loop_args *a = ud;
	if (!fs_hold_parse(v, &a->hold))
		return cli_loop_bad(a, o, "expected zoh, foh or impulse (MATLAB "
				    "c2d's methods)");
	a->have_hold = true;
	return CLI_OK;
}

int cli_loop_zoh(void *ud, const char *o, const char *v)
{
	(void)o, (void)v; /* the old flag, kept as a synonym */
	cli_loop_args *a = ud;
	a->hold = FS_HOLD_ZOH, a->have_hold = true;
	return CLI_OK;
}

int cli_loop_max_memory(void *ud, const char *o, const char *v)
{
	cli_loop_args *a = ud;
	int rc = parse_number(a, o, v, &a->max_memory_mb);
	return rc ? rc : a->max_memory_mb > 0 ? CLI_OK
		: cli_loop_bad(a, o, "expected a size in MB > 0");
}

int cli_loop_gains(void *ud, const char *o, const char *v)
{
	cli_loop_args *a = ud;
	char *e1, *e2 = NULL, *e3 = NULL;
	a->k_lo = strtod(v, &e1);
	a->k_hi = *e1 == ':' ? strtod(e1 + 1, &e2) : 0;
	long n = *e1 == ':' && *e2 == ':' ? strtol(e2 + 1, &e3, 10) : 0;
	if (!n || *e3 || n < 2 || n > 100000 || !(a->k_lo > 0) || !(a->k_hi > a->k_lo))
		return cli_loop_bad(a, o, "expected LO:HI:N with 0 < LO < HI, 2 <= N <= 100000");
	a->k_n = (int)n;
	return CLI_OK;
}

int cli_loop_critical(void *ud, const char *o, const char *v)
{
	cli_loop_args *a = ud;
	char *end;
	a->crit_lo = strtod(v, &end);
	a->critical = *end == ':' && (a->crit_hi = strtod(end + 1, &end), !*end) &&
		      a->crit_lo > 0 && a->crit_hi > a->crit_lo;
	if (!a->critical)
		return cli_loop_bad(a, o, "expected LO:HI sample periods in s, 0 < LO < HI");
	return CLI_OK;
}

int cli_loop_parse(int argc, char **argv, const cli_common *co,
		   cli_loop_args *a)
{
	*a = (cli_loop_args){ .cmd = argv[0], .co = co, .gain = 1.0,
			      .hold = FS_HOLD_ZOH };
	const cli_cmd *c = cli_command_find(argv[0]);
	cli_list ops;
	int rc = c ? cli_parse(c, argc, argv, a, &ops) : CLI_FAILURE;
	if (rc)
		return rc;
	if (ops.n == 1 && !a->preset) /* PRESET, as --preset P */
		a->preset = ops.v[0];
	else if (ops.n) {
		char msg[160];
		snprintf(msg, sizeof msg, "unexpected argument (see flightstand %s --help)",
			 a->cmd);
		return cli_loop_bad(a, ops.v[0], msg);
	}
	if ((a->zpk != NULL) + (a->num || a->den) + (a->preset != NULL) != 1)
		return cli_loop_bad(a, NULL, "give one of a PRESET, --num and --den, "
			   "or --zpk \"zeros;poles;gain\"");
	if (!a->zpk && !a->preset && (!a->num || !a->den))
		return cli_loop_bad(a, a->num ? "--den" : "--num", "missing (--num and "
			   "--den go together)");
	if (co && co->sets.n && !a->preset)
		return cli_loop_bad(a, "--set", "needs a PRESET (it changes a preset field)");
	if (a->have_hold && !a->have_ts && !a->critical)
		return cli_loop_bad(a, "--hold", "needs --ts T (the sample period)");
	if (a->have_ts && !(a->ts > 0))
		return cli_loop_bad(a, "--ts", "the sample period must be > 0 s");
	if (a->delay < 0)
		return cli_loop_bad(a, "--delay", "the transport lag must be >= 0 s");
	if (a->wmin < 0 || a->wmax < 0 || (a->wmin > 0 && a->wmax > 0 &&
					   a->wmax <= a->wmin))
		return cli_loop_bad(a, "--wmin/--wmax", "give 0 < wmin < wmax (rad/s)");
	return CLI_OK;
}
