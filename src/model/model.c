/*
 * model.c - vehicle model bookkeeping (Appendix A) and the strut / analog
 * link relations of Chapter VII (eq. 7.7, Table 7-1).
 */
#include "model/model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void fs_model_init(fs_model *m)
{
	memset(m, 0, sizeof *m);
	m->units = FS_UNITS_LBF_IN_S;
	m->g = FS_G_IN_PER_S2;
	m->attach = -1;
	m->motor.kind = FS_DEPLETE_NONE;
}

int fs_model_find_mass(const fs_model *m, const char *name)
{
	for (int i = 0; i < m->n_masses; i++)
		if (strcmp(m->masses[i].name, name) == 0)
			return i;
	return -1;
}

double fs_model_vehicle_mass(const fs_model *m)
{
	double s = 0;
	for (int i = 0; i < m->n_masses; i++)
		s += m->masses[i].m;
	return s;
}

static bool positive(double x) { return isfinite(x) && x > 0; }
static bool nonneg(double x) { return isfinite(x) && x >= 0; }

static fs_status derive_strut(fs_model *m, fs_error *err)
{
	if (m->strut_k > 0) {
		m->kom = m->strut_k;
		return FS_OK;
	}
	if (!positive(m->transducer_k) || !positive(m->actuator_k))
		return fs_error_at(err, FS_ERR_INPUT, "strut", 0, 0,
			"strut: give transducer_k and actuator_k (> 0), or k");
	/* series springs: 1/K_om = 1/K_t + 1/K_a  (Chapter VII) */
	m->kom = 1.0 / (1.0 / m->transducer_k + 1.0 / m->actuator_k);
	return FS_OK;
}

/* eq. 7.7 in both directions */
static fs_status derive_links(fs_model *m, fs_error *err)
{
	double kom = m->kom;
	m->kam = m->motor_link_k;
	m->cam = m->motor_link_c;
	m->kao = m->analog_k;
	m->cao = m->analog_c;
	if (m->analog_k > 0 && m->motor_link_k > 0)
		return FS_OK;
	if (m->motor_link_k > 0) {
		if (m->motor_link_k >= kom)
			return fs_error_at(err, FS_ERR_INPUT, "motor.link.k", 0, 0,
				"motor.link.k: %g must be below the strut stiffness "
				"K_om = %g so that an analog link can exist (eq. 7.7)",
				m->motor_link_k, kom);
		m->kao = 1.0 / (1.0 / m->motor_link_k - 1.0 / kom);
		double r = m->kao / m->kam;
		m->cao = m->cam * r * r;
		return FS_OK;
	}
	if (m->analog_k > 0) {
		m->kam = 1.0 / (1.0 / m->analog_k + 1.0 / kom);
		double r = m->kam / m->kao;
		m->cam = m->cao * r * r;
		return FS_OK;
	}
	return fs_error_at(err, FS_ERR_INPUT, "motor.link", 0, 0,
		"motor.link: give the flight link k (and c), or the analog link "
		"strut.analog_link.k");
}

static fs_status check_masses(const fs_model *m, fs_error *err)
{
	if (m->n_masses < 1)
		return fs_error_at(err, FS_ERR_INPUT, "vehicle.masses", 0, 0,
			"vehicle.masses: need at least one mass");
	char key[32];
	for (int i = 0; i < m->n_masses; i++)
		if (!positive(m->masses[i].m)) {
			snprintf(key, sizeof key, "vehicle.masses[%d]", i);
			return fs_error_at(err, FS_ERR_INPUT, key, 0, 0,
				"vehicle.masses[%d] (%s).m: must be a positive finite "
				"mass (got %g)", i, m->masses[i].name, m->masses[i].m);
		}
	if (m->attach < 0 || m->attach >= m->n_masses)
		return fs_error_at(err, FS_ERR_INPUT, "vehicle.attach", 0, 0,
			"vehicle.attach: must name one of the vehicle masses");
	if (!positive(m->motor.m0))
		return fs_error_at(err, FS_ERR_INPUT, "motor.mass", 0, 0,
			"motor.mass: must be a positive finite mass (got %g)",
			m->motor.m0);
	return FS_OK;
}

static fs_status check_links(const fs_model *m, fs_error *err)
{
	for (int i = 0; i < m->n_links; i++) {
		const fs_link *l = &m->links[i];
		char key[40];
		if (l->a < 0 || l->a >= m->n_masses || l->b >= m->n_masses ||
		    l->a == l->b) {
			snprintf(key, sizeof key, "vehicle.links[%d]", i);
			return fs_error_at(err, FS_ERR_INPUT, key, 0, 0,
				"vehicle.links[%d]: must join two distinct vehicle "
				"masses or a mass and ground", i);
		}
		if (!positive(l->k)) {
			snprintf(key, sizeof key, "vehicle.links[%d].k", i);
			return fs_error_at(err, FS_ERR_INPUT, key, 0, 0,
				"vehicle.links[%d].k: must be a positive finite "
				"stiffness (got %g)", i, l->k);
		}
		if (!nonneg(l->c)) {
			snprintf(key, sizeof key, "vehicle.links[%d].c", i);
			return fs_error_at(err, FS_ERR_INPUT, key, 0, 0,
				"vehicle.links[%d].c: must be a finite damping >= 0 "
				"(got %g)", i, l->c);
		}
	}
	return FS_OK;
}

fs_status fs_model_finish(fs_model *m, fs_error *err)
{
	fs_status s;
	if ((s = check_masses(m, err)) || (s = check_links(m, err)))
		return s;
	if (!positive(m->g))
		return fs_error_at(err, FS_ERR_INPUT, "units.g", 0, 0,
			"units.g: must be a positive gravity (got %g)", m->g);
	m->motor.g = m->g;
	if ((s = derive_strut(m, err)) || (s = derive_links(m, err)))
		return s;
	if (!positive(m->kao) || !nonneg(m->cao) || !positive(m->kam) ||
	    !nonneg(m->cam))
		return fs_error_at(err, FS_ERR_INPUT, "motor.link", 0, 0,
			"motor.link: stiffness must be > 0 and damping >= 0");
	return FS_OK;
}

int fs_model_dim(const fs_model *m, fs_assembly kind)
{
	return m->n_masses + (kind == FS_ASM_FLIGHT ? 1 : 0);
}

/* Adds a link's coefficient to a row-major matrix by the bookkeeping rule. */
static void add_link(double *A, int n, int a, int b, double v)
{
	A[a * n + a] += v;
	if (b >= 0) {
		A[b * n + b] += v;
		A[a * n + b] -= v;
		A[b * n + a] -= v;
	}
}

void fs_model_assemble(const fs_model *m, fs_assembly kind, double *M,
		       double *C, double *K)
{
	int n = fs_model_dim(m, kind);
	size_t bytes = sizeof(double) * (size_t)n * (size_t)n;
	if (M) memset(M, 0, bytes);
	if (C) memset(C, 0, bytes);
	if (K) memset(K, 0, bytes);
	for (int i = 0; i < m->n_masses && M; i++)
		M[i * n + i] = m->masses[i].m;
	for (int i = 0; i < m->n_links; i++) {
		const fs_link *l = &m->links[i];
		if (K) add_link(K, n, l->a, l->b, l->k);
		if (C) add_link(C, n, l->a, l->b, l->c);
	}
	if (kind == FS_ASM_STAND) {
		if (K) K[m->attach * n + m->attach] += m->kao;
		if (C) C[m->attach * n + m->attach] += m->cao;
	} else if (kind == FS_ASM_FLIGHT) {
		int mm = m->n_masses;
		if (M) M[mm * n + mm] = m->motor.m0;
		if (K) add_link(K, n, m->attach, mm, m->kam);
		if (C) add_link(C, n, m->attach, mm, m->cam);
	}
}

/* ---- connectivity ------------------------------------------------------ */

static int find_root(int *parent, int i)
{
	while (parent[i] != i)
		i = parent[i] = parent[parent[i]];
	return i;
}

void fs_model_connectivity(const fs_model *m, fs_connectivity *out)
{
	int parent[FS_MAX_MASSES];
	int n = m->n_masses < FS_MAX_MASSES ? m->n_masses : FS_MAX_MASSES;
	for (int i = 0; i < n; i++)
		parent[i] = i;
	out->n_ground = 0;
	for (int j = 0; j < m->n_links; j++) {
		const fs_link *l = &m->links[j];
		if (l->a == FS_GROUND || l->b == FS_GROUND) {
			out->n_ground++;
			continue;
		}
		if (l->a < 0 || l->a >= n || l->b < 0 || l->b >= n)
			continue;
		parent[find_root(parent, l->a)] = find_root(parent, l->b);
	}
	/* number the groups in the order of their first mass */
	int label[FS_MAX_MASSES];
	for (int i = 0; i < n; i++)
		label[i] = -1;
	out->n_pieces = 0;
	for (int i = 0; i < n; i++) {
		int r = find_root(parent, i);
		if (label[r] < 0)
			label[r] = out->n_pieces++;
		out->piece[i] = label[r];
	}
}

void fs_model_connectivity_text(const fs_model *m, const fs_connectivity *c,
				char *buf, size_t n)
{
	size_t len = 0;
	buf[0] = '\0';
	if (c->n_pieces <= 1) {
		len += (size_t)snprintf(buf, n, "one piece");
	} else {
		len += (size_t)snprintf(buf, n, "%d pieces:", c->n_pieces);
		for (int p = 0; p < c->n_pieces && len < n; p++) {
			if (p)
				len += (size_t)snprintf(buf + len, n - len, " |");
			for (int i = 0; i < m->n_masses && len < n; i++)
				if (c->piece[i] == p)
					len += (size_t)snprintf(buf + len, n - len, " %s",
								m->masses[i].name);
		}
	}
	if (len < n && c->n_ground)
		snprintf(buf + len, n - len, ", tied to ground by %d link%s", c->n_ground,
			 c->n_ground == 1 ? "" : "s");
	else if (len < n)
		snprintf(buf + len, n - len, ", free");
}
