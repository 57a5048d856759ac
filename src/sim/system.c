/*
 * system.c - assembly of the stand, analog and flight equations (system.h)
 * and their right-hand side, Jacobian and output channels.
 */
#include "sim/system.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/noise.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define FS_MAX_CHANNELS (8 + 2 * FS_MAX_MASSES + 4)
#define FS_CHAN_NAME_MAX (FS_NAME_MAX + 8)

struct fs_system {
	fs_mode mode;
	int n, nv;             /* state dimension, vehicle masses             */
	double *A0, *A1, *A2;  /* n x n, row-major                            */
	double *A3;            /* x h = 1 / (M_v + M^_m(t)): the compensation  */
	double *b0, *b1, *b2, *b3; /* n                                       */
	bool has_w, has_g, has_h; /* A1/b1, A2/b2, A3/b3 non-zero             */
	/* A0, A1, A2 in compressed rows for the right-hand side (most of a
	   lumped model's entries are zero) */
	int *row0, *col0, *row1, *col1, *row2, *col2, *row3, *col3;
	double *val0, *val1, *val2, *val3;
	fs_thrust *thrust;
	fs_deplete dep;
	double mv;             /* vehicle mass M_v                            */
	double e_mv;           /* e / M_v, for the outputs' x_r''              */
	double e, f;
	double kom;            /* strut stiffness K_om                        */
	double klink, clink;   /* flight link (analog and flight modes)       */
	double stab_k, stab_sk;/* damper: F_out = sk k x_in − k x_s           */
	double mass[FS_MAX_MASSES];
	int attach;
	/* current integration segment: thrust at and after seg_hi is taken as
	   the segment's left limit, so a jump at seg_hi is not seen early */
	double seg_hi, thrust_left_hi;
	/* state layout (-1 where absent) */
	int ixm, ivm, iq, ip, ix0, ixs, ivs;
	int ixg, ivg; /* flight: the rigid-body path x_g, x_g' = T/(M_v+M_m) */
	int ixa, iva; /* stand: second-order actuator position and velocity */
	/* sensors (stand): forcing beyond T, per unit of each source */
	double *bc;           /* constant (biases)                          */
	double *bm;           /* x M_m(t) (acceleration bias in Fi)         */
	double *vnf, *vna;    /* x n_F(t), x M_m(t) n_a(t)                  */
	double *hbc, *hbm, *hvnf, *hvna; /* the same, each also x h(t)      */
	/* stand analog rows: their F_meas and Fi coefficients, and the F
	   coefficient folded into the x_m and actual-x0 columns of A0 */
	double *cm, *ci, *cfx, *hcm, *hci;
	bool has_sensors;
	fs_compensation comp; /* stand mode only; NONE elsewhere             */
	double fm_est;        /* M^_m / M_m = f (1 + mass_error)            */
	fs_sensor_spec sens;
	double sf, sfi;       /* F_meas per F; Fi per (T - F)               */
	fs_noise nf, na;      /* n_F(t), n_a(t) (noise.h)                   */
	double act_w, act_zeta; /* its natural frequency (rad/s), damping */
	int n_ch;
	char ch_name[FS_MAX_CHANNELS][FS_CHAN_NAME_MAX];
	char ch_unit[FS_MAX_CHANNELS][16];
	char mass_name[FS_MAX_MASSES][FS_NAME_MAX];
};

/* ---------------------------------------------------------------- build */

static double *mat(fs_system *s, double *m, int i, int j)
{
	return &m[i * s->n + j];
}

static void layout(fs_system *s, const fs_config *c)
{
	bool stab = c->stabilizer.enabled && s->mode != FS_MODE_FLIGHT &&
		    c->stabilizer.kind == FS_STAB_DAMPER;
	s->nv = c->model.n_masses;
	s->ixm = 0;
	s->ivm = 1;
	s->iq = 2;
	s->ip = 2 + s->nv;
	int k = 2 + 2 * s->nv;
	s->ix0 = s->mode == FS_MODE_STAND ? k++ : -1;
	bool act = s->mode == FS_MODE_STAND && c->actuator.kind == FS_ACT_SECOND_ORDER;
	s->ixa = act ? k++ : -1;
	s->iva = act ? k++ : -1;
	s->ixs = stab ? k++ : -1;
	s->ivs = stab ? k++ : -1;
	s->ixg = s->mode == FS_MODE_FLIGHT ? k++ : -1;
	s->ivg = s->mode == FS_MODE_FLIGHT ? k++ : -1;
	s->n = k;
}

static fs_status alloc_arrays(fs_system *s)
{
	size_t nn = (size_t)s->n * (size_t)s->n;
	s->A0 = calloc(nn, sizeof(double));
	s->A1 = calloc(nn, sizeof(double));
	s->A2 = calloc(nn, sizeof(double));
	s->A3 = calloc(nn, sizeof(double));
	s->b0 = calloc((size_t)s->n, sizeof(double));
	s->b1 = calloc((size_t)s->n, sizeof(double));
	s->b2 = calloc((size_t)s->n, sizeof(double));
	s->b3 = calloc((size_t)s->n, sizeof(double));
	s->bc = calloc((size_t)s->n * 13, sizeof(double));
	if (s->bc) {
		s->bm = s->bc + s->n;
		s->vnf = s->bm + s->n;
		s->vna = s->vnf + s->n;
		s->hbc = s->vna + s->n;
		s->hbm = s->hbc + s->n;
		s->hvnf = s->hbm + s->n;
		s->hvna = s->hvnf + s->n;
		s->cm = s->hvna + s->n;
		s->ci = s->cm + s->n;
		s->cfx = s->ci + s->n;
		s->hcm = s->cfx + s->n;
		s->hci = s->hcm + s->n;
	}
	if (!s->A0 || !s->A1 || !s->A2 || !s->A3 || !s->b0 || !s->b1 || !s->b2 ||
	    !s->b3 || !s->bc)
		return FS_ERR_NOMEM;
	return FS_OK;
}

/* Vehicle rows: q_i' = p_i,  M_i p_i' = −(K q + C p)_i  (Appendix A). */
static void vehicle_rows(fs_system *s, const fs_model *m, double *K, double *C)
{
	int nv = s->nv;
	for (int i = 0; i < nv; i++) {
		*mat(s, s->A0, s->iq + i, s->ip + i) = 1.0;
		for (int j = 0; j < nv; j++) {
			*mat(s, s->A0, s->ip + i, s->iq + j) -= K[i * nv + j] / m->masses[i].m;
			*mat(s, s->A0, s->ip + i, s->ip + j) -= C[i * nv + j] / m->masses[i].m;
		}
	}
}

/* Stabilizer force F_out acting as −F_out on mass `in` (eq. 6.69, 6.12). */
static fs_status stabilizer_rows(fs_system *s, const fs_config *c, fs_error *err)
{
	const fs_stab_spec *st = &c->stabilizer;
	if (!st->enabled || s->mode == FS_MODE_FLIGHT)
		return FS_OK;
	int in = st->attach;
	double mi = c->model.masses[in].m;
	int rq = s->ip + in;
	if (st->kind == FS_STAB_SIMPLE) {
		/* eq. 6.12: (S_k − 1) K x_1 + (S_c − 1) C x_1' to the reference */
		double kr = st->k_ref, cr = st->c_ref;
		double ks = 0, cs = 0; /* links touching x_in, the motor's too */
		for (int i = 0; i < c->model.n_links; i++) {
			const fs_link *l = &c->model.links[i];
			if (l->a == in || l->b == in)
				ks += l->k, cs += l->c;
		}
		if (in == c->model.attach)
			ks += c->model.kam, cs += c->model.cam;
		if (kr == 0) kr = ks;
		if (cr == 0) cr = cs;
		*mat(s, s->A0, rq, s->iq + in) -= (st->sk - 1) * kr / mi;
		*mat(s, s->A0, rq, s->ip + in) -= (st->sc - 1) * cr / mi;
		return FS_OK;
	}
	double mvm = fs_config_mvm(c);
	fs_stab_design d;
	fs_status rc = fs_stabilizer_design(st->omega, mvm, st->sk, st->zeta, &d, err);
	if (rc)
		return rc;
	s->stab_k = d.k;
	s->stab_sk = d.sk;
	/* x_s'' = a^2 (x_in − x_s) − (C/M_s) x_s'   (eq. 6.68) */
	*mat(s, s->A0, s->ixs, s->ivs) = 1.0;
	*mat(s, s->A0, s->ivs, s->iq + in) += d.a * d.a;
	*mat(s, s->A0, s->ivs, s->ixs) -= d.a * d.a;
	*mat(s, s->A0, s->ivs, s->ivs) -= d.c / d.ms;
	/* F_out = S_k K x_in − K x_s acts on M_in as −F_out (eq. 7.8) */
	*mat(s, s->A0, rq, s->iq + in) -= d.sk * d.k / mi;
	*mat(s, s->A0, rq, s->ixs) += d.k / mi;
	return FS_OK;
}

/* Column of the actuator's actual position: its own state, or x0 itself
 * for an ideal actuator. */
static int actual_col(const fs_system *s)
{
	return s->ixa >= 0 ? s->ixa : s->ix0;
}

/* The analog's row r sees coef_m F_meas + coef_i Fi, with
 *   F_meas = sf F + force_bias + n_F(t),     F = K_om (x_m − x0'),
 *   Fi = f M_est a_meas = sfi (T − F) + f (1 + mass_error) M_m (accel_bias
 *        + n_a(t)).
 * The F coefficient is combined before it is stored, so that balanced
 * instruments (sf = sfi) cancel exactly, as they do on paper. */
static void measured_forces_w(fs_system *s, bool h, int r, double coef_m,
			      double coef_i, int xa)
{
	double cf = (coef_m * s->sf - coef_i * s->sfi) * s->kom;
	double fm = s->fm_est;
	double *A = h ? s->A3 : s->A0, *b = h ? s->b3 : s->b0;
	*mat(s, A, r, s->ixm) += cf;
	*mat(s, A, r, xa) -= cf;
	b[r] += coef_i * s->sfi;
	(h ? s->hbc : s->bc)[r] += coef_m * s->sens.force_bias;
	(h ? s->hvnf : s->vnf)[r] += coef_m;
	(h ? s->hbm : s->bm)[r] += coef_i * fm * s->sens.accel_bias;
	(h ? s->hvna : s->vna)[r] += coef_i * fm;
	if (!h) { /* the computer side's view (fs_system_analog) */
		s->cm[r] += coef_m;
		s->ci[r] += coef_i;
		s->cfx[r] += cf;
	} else {
		s->hcm[r] += coef_m;
		s->hci[r] += coef_i;
	}
}

static void measured_forces(fs_system *s, int r, double coef_m, double coef_i,
			    int xa)
{
	measured_forces_w(s, false, r, coef_m, coef_i, xa);
}

/* Row r sees c1 T_ind + ch h(t) T_ind, T_ind = F_meas + Fi the computer's
 * thrust estimate (eq. B.26). */
static void thrust_estimate(fs_system *s, int r, double c1, double ch, int xa)
{
	measured_forces_w(s, false, r, c1, c1, xa);
	measured_forces_w(s, true, r, ch, ch, xa);
}

/* The D'Alembert compensation (docs/fidelity.md): with R = e h T_ind the
 * reference and L = M^_m R = e (1 − M_v h) T_ind the motor's rigid-body
 * load, the vehicle rows get −R (all masses) and −L / M_a (attach), and
 * the O point −(1 + K_aO / K_om) L / C_aO: the strut's extra deflection
 * L / K_om taken back through the analog link. */
static void compensation_rows(fs_system *s, const fs_model *m, int xa)
{
	int a = m->attach;
	double e = s->e, mv = s->mv;
	for (int i = 0; i < s->nv; i++) {
		double mi = m->masses[i].m, la = i == a ? e / mi : 0.0;
		/* −e h T_ind − [i = a] e (1 − M_v h) T_ind / M_a */
		thrust_estimate(s, s->ip + i, -la, -e + la * mv, xa);
	}
	double ko = (1 + m->kao / m->kom) / m->cao;
	thrust_estimate(s, s->ix0, -ko * e, ko * e * mv, xa);
}

static void stand_rows(fs_system *s, const fs_model *m)
{
	int a = m->attach, xa = actual_col(s);
	double kom = m->kom, kao = m->kao, cao = m->cao;
	/* motor (physical, true F): x_m'' = (T − K_om (x_m − x0')) / M_m */
	*mat(s, s->A0, s->ixm, s->ivm) = 1.0;
	*mat(s, s->A1, s->ivm, s->ixm) = -kom;
	*mat(s, s->A1, s->ivm, xa) = kom;
	s->b1[s->ivm] = 1.0;
	/* vehicle analog: [i = a] F_meas / M_i − x_r'',
	   x_r'' = e (F_meas + Fi) / M_v  (eqs. 6.9, B.2); compensated, the
	   reference and the attach load are those of compensation_rows */
	bool comp = s->comp == FS_COMP_DALEMBERT;
	double er = comp ? 0.0 : s->e / s->mv;
	for (int i = 0; i < s->nv; i++) {
		int r = s->ip + i;
		measured_forces(s, r, (i == a ? 1.0 / m->masses[i].m : 0.0) - er,
				-er, xa);
	}
	/* point O: x0' = q_a' + (F_meas − K_aO (x0 − q_a)) / C_aO */
	int r = s->ix0;
	*mat(s, s->A0, r, s->ip + a) += 1.0;
	measured_forces(s, r, 1.0 / cao, 0.0, xa);
	if (comp)
		compensation_rows(s, m, xa);
	*mat(s, s->A0, r, s->ix0) -= kao / cao;
	*mat(s, s->A0, r, s->iq + a) += kao / cao;
	if (s->ixa < 0)
		return;
	/* servo actuator G(s) = w^2 / (s^2 + 2 zeta w s + w^2) (Figure 8-1) */
	double w = s->act_w;
	*mat(s, s->A0, s->ixa, s->iva) = 1.0;
	*mat(s, s->A0, s->iva, s->ix0) += w * w;
	*mat(s, s->A0, s->iva, s->ixa) -= w * w;
	*mat(s, s->A0, s->iva, s->iva) -= 2 * s->act_zeta * w;
}

/* Analog and flight: motor on its flight link; reference e T g. */
static void free_rows(fs_system *s, const fs_model *m, double e)
{
	int a = m->attach;
	double k = m->kam, c = m->cam;
	/* link force F = k (x_m − x_a) + c (v_m − v_a) */
	double fcoef[4] = {k, -k, c, -c};
	int fcol[4] = {s->ixm, s->iq + a, s->ivm, s->ip + a};
	*mat(s, s->A0, s->ixm, s->ivm) = 1.0;
	for (int j = 0; j < 4; j++) {
		*mat(s, s->A1, s->ivm, fcol[j]) -= fcoef[j];
		*mat(s, s->A0, s->ip + a, fcol[j]) += fcoef[j] / m->masses[a].m;
	}
	s->b1[s->ivm] = 1.0;
	s->b2[s->ivm] = -e;
	for (int i = 0; i < s->nv; i++)
		s->b2[s->ip + i] = -e;
}

static void add_channel(fs_system *s, const char *name, const char *unit)
{
	snprintf(s->ch_name[s->n_ch], FS_CHAN_NAME_MAX, "%s", name);
	snprintf(s->ch_unit[s->n_ch], sizeof s->ch_unit[0], "%s", unit);
	s->n_ch++;
}

static void channels(fs_system *s, const fs_model *m)
{
	const char *F = fs_units_name(m->units, "force");
	const char *L = fs_units_name(m->units, "length");
	const char *A = fs_units_name(m->units, "length/s^2");
	char buf[FS_CHAN_NAME_MAX];
	add_channel(s, "t", "s");
	add_channel(s, "T", F);
	add_channel(s, "F", F);
	add_channel(s, "T_ind", F);
	add_channel(s, "x0", L);
	add_channel(s, "x_m", L);
	add_channel(s, "xdd_m", A);
	for (int i = 0; i < s->nv; i++) {
		snprintf(buf, sizeof buf, "x_%s", s->mass_name[i]);
		add_channel(s, buf, L);
	}
	add_channel(s, "x_s", L);
	add_channel(s, "xdd_r", A);
	if (s->ixa >= 0)
		add_channel(s, "x0_act", L); /* the servo's actual position */
	if (s->comp == FS_COMP_DALEMBERT)
		add_channel(s, "F_rb", F); /* the motor's rigid-body load M^_m x_r'' */
	if (s->mode != FS_MODE_FLIGHT)
		return;
	add_channel(s, "x_m_abs", L);
	for (int i = 0; i < s->nv; i++) {
		snprintf(buf, sizeof buf, "x_%s_abs", s->mass_name[i]);
		add_channel(s, buf, L);
	}
}

/* Compressed-row copy of a dense n x n matrix. */
static fs_status compress(int n, const double *A, int **row, int **col,
			  double **val)
{
	int nnz = 0;
	for (int i = 0; i < n * n; i++)
		nnz += A[i] != 0;
	*row = malloc(sizeof(int) * (size_t)(n + 1));
	*col = malloc(sizeof(int) * (size_t)(nnz ? nnz : 1));
	*val = malloc(sizeof(double) * (size_t)(nnz ? nnz : 1));
	if (!*row || !*col || !*val)
		return FS_ERR_NOMEM;
	int k = 0;
	for (int i = 0; i < n; i++) {
		(*row)[i] = k;
		for (int j = 0; j < n; j++)
			if (A[i * n + j] != 0) {
				(*col)[k] = j;
				(*val)[k++] = A[i * n + j];
			}
	}
	(*row)[n] = k;
	return FS_OK;
}

static fs_status compress_all(fs_system *s)
{
	fs_status st = compress(s->n, s->A0, &s->row0, &s->col0, &s->val0);
	if (!st)
		st = compress(s->n, s->A1, &s->row1, &s->col1, &s->val1);
	if (!st)
		st = compress(s->n, s->A2, &s->row2, &s->col2, &s->val2);
	if (!st)
		st = compress(s->n, s->A3, &s->row3, &s->col3, &s->val3);
	return st;
}

static void flags(fs_system *s)
{
	size_t nn = (size_t)s->n * (size_t)s->n;
	s->has_w = s->has_g = s->has_h = false;
	for (size_t i = 0; i < nn; i++) {
		s->has_w |= s->A1[i] != 0;
		s->has_g |= s->A2[i] != 0;
		s->has_h |= s->A3[i] != 0;
	}
	for (int i = 0; i < s->n; i++) {
		s->has_w |= s->b1[i] != 0;
		s->has_g |= s->b2[i] != 0;
		s->has_h |= s->b3[i] != 0;
	}
}

static fs_status assemble(fs_system *s, const fs_config *c, fs_error *err)
{
	const fs_model *m = &c->model;
	int nv = s->nv;
	double *K = malloc(sizeof(double) * (size_t)(nv * nv));
	double *C = malloc(sizeof(double) * (size_t)(nv * nv));
	if (!K || !C) {
		free(K);
		free(C);
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	fs_model_assemble(m, FS_ASM_VEHICLE, NULL, C, K);
	vehicle_rows(s, m, K, C);
	free(K);
	free(C);
	if (s->mode == FS_MODE_STAND)
		stand_rows(s, m);
	else
		free_rows(s, m, s->mode == FS_MODE_ANALOG ? s->e : 1.0);
	if (s->mode == FS_MODE_FLIGHT) {
		/* Flight is integrated relative to the rigid-body path x_g of the
		   centre of mass (x_g'' = T / (M_v + M_m)), which is carried as
		   two decoupled states: in absolute coordinates the vibratory part
		   (1e-2 in) would be the difference of positions of 1e2 in and
		   lost to the relative tolerance. */
		*mat(s, s->A0, s->ixg, s->ivg) = 1.0;
		s->b2[s->ivg] = 1.0;
	}
	fs_status rc = stabilizer_rows(s, c, err);
	flags(s);
	if (!rc && compress_all(s))
		rc = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	return rc;
}

static void noise_init(fs_system *s)
{
	fs_sensor_noises(&s->sens, &s->nf, &s->na);
	const fs_sensor_spec *n = &s->sens;
	s->has_sensors = n->force_bias != 0 || n->force_noise != 0 ||
			 n->accel_bias != 0 || n->accel_noise != 0;
}

fs_status fs_system_create(const fs_config *cfg, fs_mode mode,
			   fs_system **out, fs_error *err)
{
	*out = NULL;
	fs_system *s = calloc(1, sizeof *s);
	if (!s)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	const fs_model *m = &cfg->model;
	s->mode = mode;
	s->e = cfg->reference.e;
	s->f = cfg->reference.f;
	s->mv = fs_model_vehicle_mass(m);
	s->e_mv = s->e / s->mv;
	s->kom = m->kom;
	s->klink = m->kam;
	s->clink = m->cam;
	s->dep = m->motor;
	s->attach = m->attach;
	for (int i = 0; i < m->n_masses; i++) {
		s->mass[i] = m->masses[i].m;
		snprintf(s->mass_name[i], FS_NAME_MAX, "%s", m->masses[i].name);
	}
	s->seg_hi = INFINITY;
	s->sens = cfg->sensors;
	s->comp = mode == FS_MODE_STAND ? cfg->reference.compensation : FS_COMP_NONE;
	s->fm_est = cfg->reference.f * (1 + cfg->sensors.mass_error);
	s->sf = 1 + cfg->sensors.force_scale;
	s->sfi = cfg->reference.f * (1 + cfg->sensors.mass_error) *
		 (1 + cfg->sensors.accel_scale);
	noise_init(s);
	s->act_w = 2 * M_PI * cfg->actuator.bandwidth_hz;
	s->act_zeta = cfg->actuator.zeta;
	layout(s, cfg);
	fs_status rc = alloc_arrays(s);
	if (rc) {
		fs_error_set(err, rc, "out of memory");
	} else if (!(rc = fs_thrust_create(&cfg->thrust, &s->thrust, err)) &&
		   !(rc = fs_motor_mass_check(&s->dep, s->thrust, err)) &&
		   !(rc = assemble(s, cfg, err))) {
		channels(s, m);
		*out = s;
		return FS_OK;
	}
	fs_system_free(&s);
	return rc;
}

void fs_system_free(fs_system **sys)
{
	if (!sys || !*sys)
		return;
	fs_system *s = *sys;
	free(s->A0);
	free(s->A1);
	free(s->A2);
	free(s->A3);
	free(s->b0);
	free(s->b1);
	free(s->b2);
	free(s->b3);
	free(s->bc);
	free(s->row0), free(s->col0), free(s->val0);
	free(s->row1), free(s->col1), free(s->val1);
	free(s->row2), free(s->col2), free(s->val2);
	free(s->row3), free(s->col3), free(s->val3);
	fs_thrust_free(&s->thrust);
	free(s);
	*sys = NULL;
}

/* ------------------------------------------------------------ evaluate */

int fs_system_dim(const fs_system *sys) { return sys->n; }

int fs_system_modal_dim(const fs_system *sys)
{
	return sys->ixg >= 0 ? sys->ixg : sys->n;
}
fs_mode fs_system_mode(const fs_system *sys) { return sys->mode; }
const fs_thrust *fs_system_thrust(const fs_system *sys) { return sys->thrust; }

double fs_system_motor_mass(const fs_system *sys, double t)
{
	return fs_motor_mass(&sys->dep, sys->thrust, t);
}

static void weights(const fs_system *s, double t, double *T, double *w, double *g,
		    double *h)
{
	double mm = fs_system_motor_mass(s, t);
	*T = t >= s->seg_hi ? s->thrust_left_hi : fs_thrust_eval(s->thrust, t);
	*w = 1.0 / mm;
	*g = 1.0 / (s->mv + mm);
	*h = fs_system_comp_weight(s, mm); /* the computer's 1 / (M_v + M^_m) */
}

static void matvec_add(int n, const int *row, const int *col,
		       const double *val, double a, const double *y, double *out)
{
	for (int i = 0; i < n; i++) {
		double acc = 0;
		for (int k = row[i]; k < row[i + 1]; k++)
			acc += val[k] * y[col[k]];
		out[i] += a * acc;
	}
}

void fs_system_segment(double t_lo, double t_hi, void *user_data)
{
	fs_system *s = user_data;
	s->seg_hi = t_hi;
	s->thrust_left_hi = 0;
	if (!isfinite(t_hi))
		return;
	/* the curve is continuous from the left inside a segment: its value
	   one ulp before the end is the segment's limit there */
	(void)t_lo;
	s->thrust_left_hi = fs_thrust_eval(s->thrust, nextafter(t_hi, -INFINITY));
}

int fs_system_rhs(double t, const double *y, double *ydot, void *user_data)
{
	const fs_system *s = user_data;
	double T, w, g, h;
	weights(s, t, &T, &w, &g, &h);
	int n = s->n;
	for (int i = 0; i < n; i++)
		ydot[i] = T * (s->b0[i] + w * s->b1[i] + g * s->b2[i] + h * s->b3[i]);
	if (s->has_sensors) {
		double mm = 1.0 / w, nf = fs_noise_eval(&s->nf, t);
		double na = mm * fs_noise_eval(&s->na, t);
		for (int i = 0; i < n; i++)
			ydot[i] += s->bc[i] + mm * s->bm[i] + nf * s->vnf[i] + na * s->vna[i] +
				   h * (s->hbc[i] + mm * s->hbm[i] + nf * s->hvnf[i] +
					na * s->hvna[i]);
	}
	matvec_add(n, s->row0, s->col0, s->val0, 1.0, y, ydot);
	if (s->has_w)
		matvec_add(n, s->row1, s->col1, s->val1, w, y, ydot);
	if (s->has_g)
		matvec_add(n, s->row2, s->col2, s->val2, g, y, ydot);
	if (s->has_h)
		matvec_add(n, s->row3, s->col3, s->val3, h, y, ydot);
	return 0;
}

int fs_system_jacobian(double t, double *J, void *user_data)
{
	const fs_system *s = user_data;
	double T, w, g, h;
	weights(s, t, &T, &w, &g, &h);
	size_t nn = (size_t)s->n * (size_t)s->n;
	for (size_t i = 0; i < nn; i++)
		J[i] = s->A0[i] + w * s->A1[i] + g * s->A2[i] + h * s->A3[i];
	return 0;
}

void fs_system_initial_state(const fs_system *sys, double *y0)
{
	memset(y0, 0, sizeof(double) * (size_t)sys->n);
}

int fs_system_n_channels(const fs_system *sys) { return sys->n_ch; }

const char *fs_system_channel_name(const fs_system *sys, int i)
{
	return i >= 0 && i < sys->n_ch ? sys->ch_name[i] : NULL;
}

const char *fs_system_channel_unit(const fs_system *sys, int i)
{
	return i >= 0 && i < sys->n_ch ? sys->ch_unit[i] : NULL;
}

int fs_system_channel_index(const fs_system *sys, const char *name)
{
	for (int i = 0; i < sys->n_ch; i++)
		if (strcmp(sys->ch_name[i], name) == 0)
			return i;
	return -1;
}

int fs_system_state_index(const fs_system *sys, const char *name)
{
	static const char *fixed[] = {"x_m", "v_m", "x0", "x_s", "v_s", "x_a",
				      "v_a", "x_g", "v_g"};
	const int idx[] = {sys->ixm, sys->ivm, sys->ix0, sys->ixs, sys->ivs,
			   sys->ixa, sys->iva, sys->ixg, sys->ivg};
	for (int i = 0; i < 9; i++)
		if (strcmp(name, fixed[i]) == 0)
			return idx[i];
	if ((name[0] == 'q' || name[0] == 'p') && name[1] == '_')
		for (int i = 0; i < sys->nv; i++)
			if (strcmp(name + 2, sys->mass_name[i]) == 0)
				return (name[0] == 'q' ? sys->iq : sys->ip) + i;
	return -1;
}

/* Strut or link force F for the mode (positive in compression). */
static double strut_force(const fs_system *s, const double *y)
{
	if (s->mode == FS_MODE_STAND)
		return s->kom * (y[s->ixm] - y[actual_col(s)]);
	int a = s->attach;
	return s->klink * (y[s->ixm] - y[s->iq + a]) +
	       s->clink * (y[s->ivm] - y[s->ip + a]);
}

void fs_system_outputs(const fs_system *s, double t, const double *y,
		       double *out)
{
	/* weights() without its thrust: an output on a breakpoint reports the
	   thrust after the jump, as fs_thrust_eval is right-continuous (the
	   integrator's segment limit applies to the right-hand side only) */
	double mm = fs_system_motor_mass(s, t);
	double T = fs_thrust_eval(s->thrust, t), w = 1.0 / mm;
	double g = s->mode == FS_MODE_STAND ? 0.0 : 1.0 / (s->mv + mm);
	double h = s->comp == FS_COMP_DALEMBERT ? fs_system_comp_weight(s, mm) : 0.0;
	double F = strut_force(s, y);
	double xcm = 0; /* flight: centre of mass, for the vibratory part */
	if (s->mode == FS_MODE_FLIGHT) {
		xcm = mm * y[s->ixm];
		for (int i = 0; i < s->nv; i++)
			xcm += s->mass[i] * y[s->iq + i];
		xcm *= g;
	}
	int k = 0;
	out[k++] = t;
	out[k++] = T;
	out[k++] = F;
	/* T_ind = F + f M_m x_m''(absolute) = F + f (T − F)   (eq. B.26), as
	   the instruments see it: F_meas + f M_est a_meas */
	double tind = 0, xddr = 0; /* stand: T_ind and x_r'' as the analog has them */
	if (s->mode == FS_MODE_STAND) {
		tind = s->sf * F + s->sens.force_bias +
		       fs_noise_eval(&s->nf, t) + s->sfi * (T - F) +
		       s->fm_est * mm * (s->sens.accel_bias + fs_noise_eval(&s->na, t));
		xddr = s->comp == FS_COMP_DALEMBERT ? s->e * tind * h : s->e_mv * tind;
		out[k++] = tind;
	} else {
		out[k++] = F + s->f * (T - F);
	}
	double xm = y[s->ixm] - xcm;
	out[k++] = s->mode == FS_MODE_STAND ? y[s->ix0] : xm - F / s->kom;
	out[k++] = xm;
	out[k++] = w * (T - F); /* the motor's true absolute acceleration */
	for (int i = 0; i < s->nv; i++)
		out[k++] = y[s->iq + i] - xcm;
	out[k++] = s->ixs >= 0 ? y[s->ixs] : 0.0;
	if (s->mode == FS_MODE_STAND) /* as the analog applies it: e (F_meas + Fi) / M_v */
		out[k++] = xddr;
	else
		out[k++] = (s->mode == FS_MODE_ANALOG ? s->e : 1.0) * T * g;
	if (s->ixa >= 0)
		out[k++] = y[s->ixa];
	if (s->comp == FS_COMP_DALEMBERT) /* L = M^_m x_r'' */
		out[k++] = s->fm_est / w * xddr;
	if (s->mode != FS_MODE_FLIGHT)
		return;
	out[k++] = y[s->ixm] + y[s->ixg];
	for (int i = 0; i < s->nv; i++)
		out[k++] = y[s->iq + i] + y[s->ixg];
}

fs_status fs_system_open_loop(const fs_system *sys, double t, double *A,
			      double *B, double *C, fs_error *err)
{
	if (sys->mode != FS_MODE_STAND)
		return fs_error_set(err, FS_ERR_INPUT,
			"open loop: only the stand has an actuator loop (run.mode "
			"stand)");
	int n = sys->n;
	fs_system_jacobian(t, A, (void *)sys);
	memset(B, 0, sizeof(double) * (size_t)n);
	memset(C, 0, sizeof(double) * (size_t)n);
	C[sys->ix0] = 1.0;
	if (sys->iva >= 0) {
		/* the command enters only the actuator's row */
		B[sys->iva] = A[sys->iva * n + sys->ix0];
		A[sys->iva * n + sys->ix0] = 0;
		return FS_OK;
	}
	/* ideal actuator: x0 acts through F = K_om (x_m − x0'); every row's
	   x_m coefficient is its F coefficient, so the x0' part of column x0
	   is the negated x_m column */
	for (int r = 0; r < n; r++) {
		double fc = A[r * n + sys->ixm];
		B[r] = -fc;
		A[r * n + sys->ix0] += fc;
	}
	return FS_OK;
}

/* ------------------------------------------------- discrete-time views */

int fs_system_n_inputs(const fs_system *s)
{
	return s->has_sensors ? FS_SYSTEM_MAX_INPUTS : 1;
}

void fs_system_coeffs(const fs_system *s, double mm, double *A, double *B)
{
	int n = s->n, ni = fs_system_n_inputs(s);
	double w = 1.0 / mm, g = 1.0 / (s->mv + mm), h = fs_system_comp_weight(s, mm);
	size_t nn = (size_t)n * (size_t)n;
	for (size_t i = 0; i < nn; i++)
		A[i] = s->A0[i] + w * s->A1[i] + g * s->A2[i] + h * s->A3[i];
	for (int i = 0; i < n; i++) {
		double *row = B + i * ni;
		row[0] = s->b0[i] + w * s->b1[i] + g * s->b2[i] + h * s->b3[i];
		if (ni == 1)
			continue;
		row[1] = s->bc[i] + h * s->hbc[i];
		row[2] = s->bm[i] + h * s->hbm[i];
		row[3] = s->vnf[i] + h * s->hvnf[i];
		row[4] = s->vna[i] + h * s->hvna[i];
	}
}

double fs_system_comp_weight(const fs_system *s, double mm)
{
	return 1.0 / (s->mv + s->fm_est * mm);
}

void fs_system_thrust_vectors(const fs_system *s, double *b0, double *b1,
			      double *b2, double *b3)
{
	size_t n = (size_t)s->n * sizeof(double);
	memcpy(b0, s->b0, n);
	memcpy(b1, s->b1, n);
	memcpy(b2, s->b2, n);
	memcpy(b3, s->b3, n);
}

double fs_system_vehicle_mass(const fs_system *s) { return s->mv; }

void fs_system_inputs(const fs_system *s, double t, double *u)
{
	u[0] = fs_thrust_eval(s->thrust, t);
	if (!s->has_sensors)
		return;
	double mm = fs_system_motor_mass(s, t);
	u[1] = 1.0;
	u[2] = mm;
	u[3] = fs_noise_eval(&s->nf, t);
	u[4] = mm * fs_noise_eval(&s->na, t);
}

/* The analog's states in the stand's order: q, p, x0, then x_s, v_s. */
static int analog_states(const fs_system *s, int *state)
{
	int k = 0;
	for (int i = 0; i < s->nv; i++)
		state[k++] = s->iq + i;
	for (int i = 0; i < s->nv; i++)
		state[k++] = s->ip + i;
	state[k++] = s->ix0;
	if (s->ixs >= 0) {
		state[k++] = s->ixs;
		state[k++] = s->ivs;
	}
	return k;
}

fs_status fs_system_analog(const fs_system *s, fs_analog *an, fs_error *err)
{
	if (s->mode != FS_MODE_STAND)
		return fs_error_set(err, FS_ERR_INPUT,
			"analog: only the stand has a computer side (run.mode stand)");
	if (s->comp != FS_COMP_NONE && !an->Bh)
		return fs_error_set(err, FS_ERR_INPUT,
			"analog: reference.compensation %s is carried by the model "
			"computer only (live.computer: model); use it, or "
			"reference.compensation none", fs_compensation_names[s->comp]);
	int n = analog_states(s, an->state);
	an->n = n;
	int xa = actual_col(s);
	for (int r = 0; r < n; r++) {
		int sr = an->state[r];
		for (int c = 0; c < n; c++) {
			int sc = an->state[c];
			double v = s->A0[sr * s->n + sc];
			/* the F folded into the actual-x0 column comes in as an
			   input instead */
			if (sc == xa)
				v += s->cfx[sr];
			an->A[r * n + c] = v;
		}
		an->B[r * 2] = s->cm[sr];
		an->B[r * 2 + 1] = s->ci[sr];
		if (an->Bh) {
			an->Bh[r * 2] = s->hcm[sr];
			an->Bh[r * 2 + 1] = s->hci[sr];
		}
		if (sr == s->ix0)
			an->ix0 = r;
	}
	an->e = s->e;
	an->f = s->f;
	an->mv = s->mv;
	return FS_OK;
}

void fs_system_measured(const fs_system *s, double t, const double *y,
			double *F_meas, double *Fi)
{
	double T = fs_thrust_eval(s->thrust, t);
	double F = strut_force(s, y);
	double mm = fs_system_motor_mass(s, t);
	double fm = s->f * (1 + s->sens.mass_error);
	*F_meas = s->sf * F + s->sens.force_bias +
		  fs_noise_eval(&s->nf, t);
	*Fi = s->sfi * (T - F) +
	      fm * mm * (s->sens.accel_bias + fs_noise_eval(&s->na, t));
}

void fs_system_measured_xdd(const fs_system *s, double t, const double *y,
			    double *F_meas, double *xdd_m)
{
	double T = fs_thrust_eval(s->thrust, t);
	double F = strut_force(s, y);
	double mm = fs_system_motor_mass(s, t);
	double Fi;
	fs_system_measured(s, t, y, F_meas, &Fi);
	*xdd_m = (1 + s->sens.accel_scale) * (T - F) / mm + s->sens.accel_bias +
		 fs_noise_eval(&s->na, t);
}
