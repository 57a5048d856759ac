/*
 * field.c - the preset vocabulary as one table (field.h): every scalar
 * field of a scenario with its member, type, default, range, unit and
 * meaning, and what the table drives: typed and text setters, values as
 * text, defaults, range checks, the path lists and the docs' tables.
 */
#include "model/field.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const shape_names[] = {"step", "pulse", "trapezoid", "table", NULL};
static const char *const interp_names[] = {"linear", "steffen", NULL};
static const char *const stab_names[] = {"damper", "simple", NULL};
/* the holds of loop.h's fs_hold, in its order */
static const char *const stab_hold_names[] = {"impulse", "zoh", "foh", NULL};
static const char *const actuator_names[] = {"ideal", "second_order", NULL};
static const char *const overrun_names[] = {"trip", "tolerate", NULL};
static const char *const integrator_names[] = {"discrete", "cvode", NULL};
static const char *const computer_names[] = {"continuous", "sampled", NULL};

/* ------------------------------------------------- saved-when predicates */

static bool not_table(const fs_config *c) { return c->thrust.shape != FS_THRUST_TABLE; }
static bool is_pulse(const fs_config *c) { return c->thrust.shape == FS_THRUST_PULSE; }
static bool is_trapezoid(const fs_config *c) { return c->thrust.shape == FS_THRUST_TRAPEZOID; }
static bool is_table(const fs_config *c) { return c->thrust.shape == FS_THRUST_TABLE; }
static bool by_impulse(const fs_config *c) { return is_trapezoid(c) && c->thrust.impulse > 0; }
static bool by_burn_time(const fs_config *c) { return is_trapezoid(c) && !(c->thrust.impulse > 0); }
static bool has_motor_link(const fs_config *c) { return c->model.motor_link_k > 0; }
static bool has_analog_link(const fs_config *c) { return c->model.analog_k > 0; }
static bool strut_in_series(const fs_config *c) { return !(c->model.strut_k > 0); }
static bool intended_any(const fs_config *c) { return c->intended.split || c->intended.grounded; }
/* a saved preset names the computer only when it is not the default */
static bool computer_held(const fs_config *c) { return c->live.computer == FS_LIVE_COMPUTER_HELD; }

/* units.system also sets the gravity of that system (an explicit units.g
 * read after it wins) */
static void units_gravity(fs_config *c)
{
	c->model.g = c->model.units == FS_UNITS_N_M_S ? FS_G_M_PER_S2 : FS_G_IN_PER_S2;
}

/* the motor's depletion parameters: --set of one replaces the others */
#define DEPLETION 1

/* ------------------------------------------------------------- the table */

/* ROW(path, type, member, default, unit, meaning[, .range = ..., ...]):
 * the member of fs_config; optional columns by name (field.h). */
#define ROW(p, t, m, d, u, ...)                                               \
	{.path = (p), .type = (t), .off = offsetof(fs_config, m),               \
	 .size = sizeof(((fs_config *)0)->m), .def = (d), .unit = (u),          \
	 .meaning = __VA_ARGS__}
#define NUM FS_FIELD_NUM
#define POS FS_FIELD_POS
#define NONNEG FS_FIELD_NONNEG
#define BOOL FS_FIELD_BOOL
#define LONG FS_FIELD_LONG
#define INT FS_FIELD_INT
#define STR FS_FIELD_STR
#define PATH FS_FIELD_PATH
#define ENUM FS_FIELD_ENUM
#define MASS FS_FIELD_MASS

static const fs_field fields[] = {
	ROW("units.system", ENUM, model.units, 0, "", "the unit system of the model and every number of the preset", .names = fs_units_system_names, .after_set = units_gravity),
	ROW("units.g", POS, model.g, FS_G_IN_PER_S2, "length/s^2", "gravity, for weights and I_sp (9.80665 in N-m-s)"),
	ROW("vehicle.attach", MASS, model.attach, -1, "", "the vehicle mass that carries the motor"),
	ROW("motor.mass", POS, model.motor.m0, 0, "mass", "the motor's initial mass (or `weight`, a force)"),
	ROW("motor.isp", POS, model.motor.isp_s, 0, "s", "specific impulse: the mass burns at T / (I_sp g)", .save_if_set = true, .group = DEPLETION),
	ROW("motor.burn_rate", NONNEG, model.motor.burn_rate, 0, "mass/s", "a constant mass flow while the motor burns", .save_if_set = true, .group = DEPLETION),
	ROW("motor.propellant_mass", NONNEG, model.motor.m_prop, 0, "mass", "the propellant, burnt in proportion to the impulse", .save_if_set = true, .group = DEPLETION),
	ROW("motor.link.k", POS, model.motor_link_k, 0, "force/length", "the flight link motor-attach (0: from the analog link, eq. 7.7)", .save_if_set = true),
	ROW("motor.link.c", NONNEG, model.motor_link_c, 0, "force*s/length", "the flight link's damping", .saved = has_motor_link),
	ROW("strut.transducer_k", POS, model.transducer_k, 0, "force/length", "the load cell, in series with the actuator's fluid", .saved = strut_in_series),
	ROW("strut.actuator_k", POS, model.actuator_k, 0, "force/length", "the actuator's fluid stiffness 4EA/L", .saved = strut_in_series),
	ROW("strut.k", POS, model.strut_k, 0, "force/length", "the whole strut K_om, in place of transducer_k and actuator_k", .save_if_set = true),
	ROW("strut.analog_link.k", POS, model.analog_k, 0, "force/length", "the analog link O-attach (0: from the flight link, eq. 7.7)", .save_if_set = true),
	ROW("strut.analog_link.c", NONNEG, model.analog_c, 0, "force*s/length", "the analog link's damping", .saved = has_analog_link),
	ROW("thrust.shape", ENUM, thrust.shape, 0, "", "the thrust curve's form", .names = shape_names),
	ROW("thrust.start", NONNEG, thrust.start_s, 0, "s", "ignition time"),
	ROW("thrust.peak", POS, thrust.peak, 0, "force", "the thrust of a step or pulse, a trapezoid's plateau", .saved = not_table),
	ROW("thrust.rise", POS, thrust.rise_s, 0, "s", "a trapezoid's rise time", .saved = is_trapezoid),
	ROW("thrust.fall", POS, thrust.fall_s, 0, "s", "a trapezoid's fall time", .saved = is_trapezoid),
	ROW("thrust.impulse", POS, thrust.impulse, 0, "force*s", "a trapezoid's total impulse (or burn_time)", .saved = by_impulse),
	ROW("thrust.burn_time", POS, thrust.burn_time_s, 0, "s", "a trapezoid's rise + plateau + fall (or impulse)", .saved = by_burn_time),
	ROW("thrust.duration", POS, thrust.duration_s, 0, "s", "a pulse's length", .saved = is_pulse),
	ROW("thrust.file", PATH, thrust.file, 0, "", "a table's file: CSV time,thrust or RASP .eng", .saved = is_table),
	ROW("thrust.motor", STR, thrust.motor, 0, "", "the motor of a .eng file (empty: the first)", .saved = is_table, .save_if_set = true),
	ROW("thrust.units", STR, thrust.units, 0, "", "a CSV's force unit (N, kN, lbf) when its header says none", .saved = is_table, .save_if_set = true),
	ROW("thrust.interp", ENUM, thrust.interp, 0, "", "a table's interpolation", .names = interp_names, .saved = is_table),
	ROW("thrust.scale", POS, thrust.scale, 1, "", "a table's thrust multiplied by this", .saved = is_table, .save_if_set = true),
	ROW("thrust.time_scale", POS, thrust.time_scale, 1, "", "a table's times multiplied by this", .saved = is_table, .save_if_set = true),
	ROW("stabilizer.kind", ENUM, stabilizer.kind, 0, "", "damper (Figure 6-7) or simple (S_k, S_c of Figure 6-5)", .names = stab_names),
	ROW("stabilizer.enabled", BOOL, stabilizer.enabled, 1, "", "whether the stabilizer acts"),
	ROW("stabilizer.attach", MASS, stabilizer.attach, -1, "", "the vehicle mass it ties to the reference (x_in)", .save_if_set = true),
	ROW("stabilizer.omega", POS, stabilizer.omega, 20, "rad/s", "the damper's operating frequency Omega (eqs. 6.52-6.73)"),
	ROW("stabilizer.sk", NUM, stabilizer.sk, 1.5, "", "the spring stability coefficient S_k"),
	ROW("stabilizer.zeta", POS, stabilizer.zeta, 1, "", "the damper mass's damping ratio"),
	ROW("stabilizer.mvm", POS, stabilizer.mvm, 0, "mass", "M_vm of the design (0: vehicle + motor)", .save_if_set = true),
	ROW("stabilizer.sc", NUM, stabilizer.sc, 1, "", "simple: the damping stability coefficient S_c"),
	ROW("stabilizer.k_ref", POS, stabilizer.k_ref, 0, "force/length", "simple: K of eq. 6.12 (0: the links touching the mass)", .save_if_set = true),
	ROW("stabilizer.c_ref", NONNEG, stabilizer.c_ref, 0, "force*s/length", "simple: C of eq. 6.12 (0: as k_ref)", .save_if_set = true),
	ROW("actuator.kind", ENUM, actuator.kind, 0, "", "the servo G(s) of Figure 8-1: ideal or second order", .names = actuator_names),
	ROW("actuator.bandwidth", POS, actuator.bandwidth_hz, 200, "Hz", "the second-order servo's natural frequency"),
	ROW("actuator.zeta", POS, actuator.zeta, 0.7, "", "the second-order servo's damping ratio"),
	ROW("sensors.force_bias", NUM, sensors.force_bias, 0, "force", "added to the measured strut force"),
	ROW("sensors.force_scale", NUM, sensors.force_scale, 0, "", "F_meas = (1 + force_scale) F + bias + noise", .range = "> -1"),
	ROW("sensors.force_noise", NONNEG, sensors.force_noise, 0, "force RMS", "smooth band-limited noise on F_meas", .range = ">= 0"),
	ROW("sensors.accel_bias", NUM, sensors.accel_bias, 0, "length/s^2", "added to the measured motor acceleration"),
	ROW("sensors.accel_scale", NUM, sensors.accel_scale, 0, "", "a_meas = (1 + accel_scale) x_m'' + bias + noise", .range = "> -1"),
	ROW("sensors.accel_noise", NONNEG, sensors.accel_noise, 0, "length/s^2 RMS", "smooth band-limited noise on a_meas", .range = ">= 0"),
	ROW("sensors.mass_error", NUM, sensors.mass_error, 0, "", "the motor-mass estimate is (1 + mass_error) M_m", .range = "> -1"),
	ROW("sensors.noise_bandwidth", POS, sensors.noise_bandwidth_hz, 500, "Hz", "the noises' upper frequency", .range = "> 0"),
	ROW("sensors.seed", NUM, sensors.seed, 1, "", "the noises' phases (reproducible)", .range = "[-1e9, 1e9]"),
	ROW("reference.e", NUM, reference.e, 1, "", "the reference tuning parameter (eq. 6.25), 1 in theory"),
	ROW("reference.f", NUM, reference.f, 1, "", "the motor-mass parameter (eq. B.2), 1 in theory"),
	ROW("reference.compensation", ENUM, reference.compensation, 0, "", "flight-fidelity compensation (docs/fidelity.md)", .names = fs_compensation_names, .save_if_set = true),
	ROW("run.mode", ENUM, run.mode, 0, "", "stand (hybrid), free flight, or both in the analog", .names = fs_mode_names),
	ROW("run.integrator", ENUM, run.integrator, 0, "", "exact fixed-rate discretisation or CVODE's BDF", .names = integrator_names),
	ROW("run.computer", ENUM, run.computer, 0, "", "the analog continuous, or sampled at the output rate (discrete, stand)", .names = computer_names),
	ROW("run.mass_tol", POS, run.mass_tol, 1e-5, "", "discrete: the trajectory error allowed from the burning-mass update", .range = "[1e-12, 1e-2]"),
	ROW("run.duration", POS, run.duration_s, 1, "s", "the time one firing simulates", .range = "> 0"),
	ROW("run.output_rate", POS, run.output_rate_hz, 1000, "Hz", "samples per second of the trace", .range = "> 0"),
	ROW("run.rtol", POS, run.rtol, 1e-5, "", "CVODE's relative tolerance", .range = "(0, 1)"),
	ROW("run.atol", POS, run.atol, 1e-9, "length", "CVODE's absolute tolerance", .range = "> 0"),
	ROW("run.max_step", NONNEG, run.max_step_s, 0, "s", "CVODE's largest step (0: no limit)", .range = ">= 0"),
	ROW("run.max_steps", LONG, run.max_steps, 1000000, "", "CVODE's internal steps over the whole run", .range = ">= 1"),
	ROW("run.record_filter", NONNEG, run.record_filter_hz, 0, "Hz", "a chart recorder's first-order pen for x0_pp_rec (0: none)", .save_if_set = true),
	ROW("live.rate", POS, live.rate_hz, 20000, "Hz", "the real-time loop's rate", .range = "[1, 1e6]"),
	ROW("live.duration", NONNEG, live.duration_s, 0, "s", "the firing's length (0: run.duration)", .range = "[0, 1e5]"),
	ROW("live.warmup", NONNEG, live.warmup_s, 0.05, "s", "arming warm-up: tare and timing", .range = "[0, 60]"),
	ROW("live.stroke", POS, live.stroke, 0.25, "length", "limit of |x0 command|", .range = "> 0"),
	ROW("live.kom", NONNEG, live.kom, 0, "force/length", "the stand computer's strut stiffness K_om (flightstand identify writes it; 0: the strut's)", .save_if_set = true),
	ROW("live.identified", NONNEG, live.identified, 0, "s", "when flightstand identify measured the rig, seconds since 1970 UTC (0: never)", .save_if_set = true),
	ROW("live.calibrate", BOOL, live.calibrate, 0, "", "estimate K_om again in every warm-up (a small step at hold, its ringing cancelled) and fire with it", .save_if_set = true),
	ROW("live.velocity_limit", POS, live.velocity_limit, 15, "length/s", "the sim rig's second-order actuator trips above this |velocity| (MB 30-15: 15 in/s)", .range = "> 0"),
	ROW("live.rate_limit", POS, live.rate_limit, 10, "length/s", "limit of |dx0/dt|, and the trip's ramp rate", .range = "> 0"),
	ROW("live.hold", NUM, live.hold, 0, "length", "the safe hold position, inside the stroke"),
	ROW("live.force_limit", POS, live.force_limit, 6000, "force", "limit of |F| in this test", .range = "> 0"),
	ROW("live.load_cell_rating", POS, live.load_cell_rating, 10000, "force", "the transducer's |F| rating", .range = "> 0"),
	ROW("live.accel_limit", POS, live.accel_limit, 50000, "length/s^2", "plausibility limit of |x_m''|", .range = "> 0"),
	ROW("live.stale_periods", LONG, live.stale_periods, 4, "periods", "trip when no new sample arrives for this many periods"),
	ROW("live.overrun_policy", ENUM, live.overrun_policy, 0, "", "what overruns do: trip after overrun_limit, or only count", .names = overrun_names),
	ROW("live.overrun_limit", LONG, live.overrun_limit, 3, "periods", "consecutive overruns that trip"),
	ROW("live.tare_max_force", NONNEG, live.tare_max_force, 100, "force", "the largest force offset the tare takes", .range = ">= 0"),
	ROW("live.tare_max_accel", NONNEG, live.tare_max_accel, 500, "length/s^2", "the largest acceleration offset the tare takes", .range = ">= 0"),
	ROW("live.adc_bits", INT, live.adc_bits, 16, "bits", "the sim rig's ADC resolution (0: none)", .range = "[0, 32]"),
	ROW("live.force_range", POS, live.force_range, 10000, "force", "the sim ADC's force full scale +-", .range = "> 0"),
	ROW("live.accel_range", POS, live.accel_range, 50000, "length/s^2", "the sim ADC's acceleration full scale +-", .range = "> 0"),
	ROW("live.delay_samples", INT, live.delay_samples, 0, "samples", "the sim rig's transport delay of the command", .range = "[0, 64]"),
	ROW("live.spin_us", NONNEG, live.spin_us, 0, "us", "busy-wait before each deadline", .range = "[0, 1e4]"),
	ROW("live.cpu", INT, live.cpu, -1, "", "the CPU of the loop thread (-1: any)", .range = ">= -1"),
	ROW("live.priority", LONG, live.priority, 80, "", "the loop thread's SCHED_FIFO priority", .range = "[1, 99]"),
	ROW("live.ring_samples", LONG, live.ring_samples, 131072, "samples", "the log ring's capacity", .range = "[1024, 1e7]"),
	ROW("live.backend", STR, live.backend, 0, "", "the rig `flightstand live` drives without --backend: sim, replay:FILE or udp:HOST:PORT (empty: sim)", .save_if_set = true),
	ROW("live.computer", ENUM, live.computer, FS_LIVE_COMPUTER_MODEL, "", "the stand computer: model (carries the motor on the strut, exact over the held period) or held (the sampled force held; docs/live.md)", .names = fs_live_computer_names, .saved = computer_held),
	ROW("stability.at", NONNEG, stability.at_s, 0, "s", "the Stability screen: the time the stand is linearised at"),
	ROW("stability.ts", NONNEG, stability.ts_s, 0, "s", "the Stability screen: sample period (0: continuous)"),
	ROW("stability.hold", ENUM, stability.hold, 1, "", "the Stability screen: the sampler's hold", .names = stab_hold_names),
	ROW("stability.delay", NONNEG, stability.delay_s, 0, "s", "the Stability screen: the loop delay"),
	ROW("intended.split", BOOL, intended.split, 0, "", "a vehicle in more than one piece is meant", .saved = intended_any),
	ROW("intended.grounded", BOOL, intended.grounded, 0, "", "a vehicle tied to ground is meant", .saved = intended_any),
	ROW("run.max_wall", NONNEG, run.max_wall_s, 0, "s", "wall-clock budget of one run (0: none)", .range = ">= 0"),
	ROW("run.max_memory", NONNEG, run.max_memory_mb, 0, "MB", "output memory allowed (0: half the RAM)", .range = ">= 0"),
	/* per mass and per link; the vehicle's lists hold them in files */
	ROW("vehicle.masses.NAME.m", POS, model.masses[0].m, 0, "", "the mass NAME (mass)", .item = FS_FIELD_OF_MASS, .stride = sizeof(fs_mass)),
	ROW("vehicle.links.A-B.k", POS, model.links[0].k, 0, "", "the spring of the link A-B, B may be ground (force/length)", .item = FS_FIELD_OF_LINK, .stride = sizeof(fs_link)),
	ROW("vehicle.links.A-B.c", NONNEG, model.links[0].c, 0, "", "the dashpot of the link A-B (force*s/length)", .item = FS_FIELD_OF_LINK, .stride = sizeof(fs_link)),
};
#define N_FIELDS ((int)(sizeof fields / sizeof fields[0]))

#undef NUM
#undef POS
#undef NONNEG
#undef BOOL
#undef LONG
#undef INT
#undef STR
#undef PATH
#undef ENUM
#undef MASS

int fs_field_count(void)
{
	return N_FIELDS;
}

const fs_field *fs_field_row(int i)
{
	return i >= 0 && i < N_FIELDS ? &fields[i] : NULL;
}

int fs_field_find(const char *path)
{
	for (int i = 0; i < N_FIELDS; i++)
		if (fields[i].item == FS_FIELD_SCALAR && strcmp(fields[i].path, path) == 0)
			return i;
	return -1;
}

static bool is_number(fs_field_type t)
{
	return t == FS_FIELD_NUM || t == FS_FIELD_POS || t == FS_FIELD_NONNEG;
}

static void *member(fs_config *c, fs_field_id id)
{
	const fs_field *f = &fields[id.row];
	return (char *)c + f->off + (id.item > 0 ? (size_t)id.item * f->stride : 0);
}

static const void *cmember(const fs_config *c, fs_field_id id)
{
	return member((fs_config *)c, id);
}

/* -------------------------------------------------------------- paths */

static int item_row(fs_field_item kind, const char *key)
{
	for (int i = 0; i < N_FIELDS; i++) {
		const char *p = fields[i].path, *dot = strrchr(p, '.');
		if (fields[i].item == kind && !strcmp(dot + 1, key))
			return i;
	}
	return -1;
}

/* vehicle.masses.NAME.m, vehicle.links.A-B.k|c */
fs_status fs_field_resolve(const fs_config *cfg, const char *path,
			   fs_field_id *id, const char *where, fs_error *err)
{
	id->row = fs_field_find(path);
	id->item = -1;
	if (id->row >= 0)
		return FS_OK;
	const fs_model *m = &cfg->model;
	char name[2 * FS_NAME_MAX + 2], key[8];
	if (sscanf(path, "vehicle.masses.%129[^.].%7s", name, key) == 2 &&
	    (id->row = item_row(FS_FIELD_OF_MASS, key)) >= 0) {
		id->item = fs_model_find_mass(m, name);
		if (id->item < 0)
			return fs_error_at(err, FS_ERR_INPUT, path, 0, 0,
					   "%s%s: unknown mass '%s'", where, path, name);
		return FS_OK;
	}
	if (sscanf(path, "vehicle.links.%129[^.].%7s", name, key) == 2 &&
	    (id->row = item_row(FS_FIELD_OF_LINK, key)) >= 0) {
		char *dash = strchr(name, '-');
		if (dash)
			*dash++ = '\0';
		int a = fs_model_find_mass(m, name);
		int b = dash && strcmp(dash, "ground") == 0 ? FS_GROUND
			: dash ? fs_model_find_mass(m, dash) : -2;
		for (int i = 0; a >= 0 && b >= -1 && i < m->n_links; i++) {
			const fs_link *l = &m->links[i];
			if ((l->a == a && l->b == b) || (l->a == b && l->b == a)) {
				id->item = i;
				return FS_OK;
			}
		}
		return fs_error_at(err, FS_ERR_INPUT, path, 0, 0,
				   "%s%s: no link between the named masses (write "
				   "vehicle.links.A-B.k)", where, path);
	}
	id->row = -1;
	return FS_ERR_RANGE;
}

void fs_field_id_path(const fs_config *cfg, fs_field_id id, char *buf, size_t n)
{
	const fs_field *f = &fields[id.row];
	const fs_model *m = &cfg->model;
	const char *key = strrchr(f->path, '.') + 1;
	if (f->item == FS_FIELD_OF_MASS)
		snprintf(buf, n, "vehicle.masses.%s.%s", m->masses[id.item].name, key);
	else if (f->item == FS_FIELD_OF_LINK) {
		const fs_link *l = &m->links[id.item];
		snprintf(buf, n, "vehicle.links.%s-%s.%s", m->masses[l->a].name,
			 l->b == FS_GROUND ? "ground" : m->masses[l->b].name, key);
	} else
		snprintf(buf, n, "%s", f->path);
}

/* --------------------------------------------------------- value parse */

static bool parse_number(const char *s, double *out)
{
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	while (end && isspace((unsigned char)*end))
		end++;
	if (end == s || *end || errno == ERANGE)
		return false;
	*out = v;
	return true;
}

static bool parse_bool(const char *s, bool *out)
{
	static const char *const t[] = {"true", "yes", "on", "1"};
	static const char *const f[] = {"false", "no", "off", "0"};
	for (int i = 0; i < 4; i++) {
		if (strcmp(s, t[i]) == 0) return (*out = true), true;
		if (strcmp(s, f[i]) == 0) return (*out = false), true;
	}
	return false;
}

static void list_names(const char *const *names, char *buf, size_t n,
		       const char *sep)
{
	buf[0] = '\0';
	for (int i = 0; names[i]; i++) {
		size_t l = strlen(buf);
		snprintf(buf + l, n - l, "%s%s", i ? sep : "", names[i]);
	}
}

static void list_masses(const fs_model *m, char *buf, size_t n)
{
	buf[0] = '\0';
	for (int i = 0; i < m->n_masses; i++) {
		size_t l = strlen(buf);
		snprintf(buf + l, n - l, "%s%s", i ? ", " : "", m->masses[i].name);
	}
}

static fs_status bad(const char *where, const char *path, fs_error *err,
		     const char *what, const char *text)
{
	return fs_error_at(err, FS_ERR_INPUT, path, 0, 0, "%s%s: %s (got '%s')",
			   where, path, what, text);
}

/* The type's check of a number (the range is fs_field_check's). */
static bool number_ok(fs_field_type t, double v)
{
	return isfinite(v) && !(t == FS_FIELD_POS && v <= 0) &&
	       !(t == FS_FIELD_NONNEG && v < 0);
}

static void number_want(const fs_field *f, char *what, size_t n)
{
	snprintf(what, n, "expected a %snumber%s%s",
		 f->type == FS_FIELD_POS ? "positive finite " :
		 f->type == FS_FIELD_NONNEG ? "finite non-negative " : "finite ",
		 *f->unit ? " in " : "", f->unit);
}

fs_status fs_field_parse_number(fs_field_type t, const char *path,
				const char *unit, const char *text,
				const char *where, double *out, fs_error *err)
{
	fs_field f = {.path = path, .type = t, .unit = unit};
	char what[128];
	double v;
	number_want(&f, what, sizeof what);
	if (!parse_number(text, &v) || !number_ok(t, v))
		return bad(where, path, err, what, text);
	*out = v;
	return FS_OK;
}

bool fs_field_parse_bool(const char *text, bool *out)
{
	return parse_bool(text, out);
}

static bool whole_ok(fs_field_type t, double v)
{
	return t == FS_FIELD_LONG ? v >= 1 && v <= 1e12 && v == floor(v)
				  : fabs(v) <= 1e12 && v == floor(v);
}

static const char *whole_want(fs_field_type t)
{
	return t == FS_FIELD_LONG ? "expected a whole number >= 1"
				  : "expected a whole number";
}

static fs_status parse_string(fs_config *c, fs_field_id id, const char *text,
			      const char *where, const char *dir, fs_error *err)
{
	const fs_field *f = &fields[id.row];
	char *dst = member(c, id);
	size_t cap = f->size;
	int n;
	if (f->type == FS_FIELD_PATH && text[0] != '/' && dir && *dir)
		n = snprintf(dst, cap, "%s/%s", dir, text);
	else
		n = snprintf(dst, cap, "%s", text);
	if (n < 0 || (size_t)n >= cap)
		return bad(where, f->path, err, "too long", text);
	if (f->type == FS_FIELD_PATH) {
		FILE *fp = fopen(dst, "r");
		if (!fp) {
			char what[FS_PATH_MAX + 64];
			snprintf(what, sizeof what, "cannot open '%s': %s", dst,
				 strerror(errno));
			return bad(where, f->path, err, what, text);
		}
		fclose(fp);
	}
	return FS_OK;
}

static fs_status parse_enum(fs_config *c, fs_field_id id, const char *text,
			    const char *where, fs_error *err)
{
	const fs_field *f = &fields[id.row];
	for (int i = 0; f->names[i]; i++)
		if (strcmp(text, f->names[i]) == 0) {
			*(int *)member(c, id) = i;
			if (f->after_set)
				f->after_set(c);
			return FS_OK;
		}
	char list[256], what[300];
	list_names(f->names, list, sizeof list, ", ");
	snprintf(what, sizeof what, "expected one of %s", list);
	return bad(where, f->path, err, what, text);
}

static fs_status parse_mass(fs_config *c, fs_field_id id, const char *text,
			    const char *where, fs_error *err)
{
	int i = fs_model_find_mass(&c->model, text);
	if (i < 0) {
		char list[1024], what[1100];
		list_masses(&c->model, list, sizeof list);
		snprintf(what, sizeof what, "unknown mass; expected one of %s", list);
		return bad(where, fields[id.row].path, err, what, text);
	}
	*(int *)member(c, id) = i;
	return FS_OK;
}

fs_status fs_field_parse(fs_config *c, fs_field_id id, const char *text,
			 const char *where, const char *dir, fs_error *err)
{
	const fs_field *f = &fields[id.row];
	char path[FS_ERROR_FIELD_MAX];
	fs_field_id_path(c, id, path, sizeof path);
	bool b;
	double v;
	char what[128];
	switch (f->type) {
	case FS_FIELD_NUM:
	case FS_FIELD_POS:
	case FS_FIELD_NONNEG:
		number_want(f, what, sizeof what);
		if (!parse_number(text, &v) || !number_ok(f->type, v))
			return bad(where, path, err, what, text);
		*(double *)member(c, id) = v;
		return FS_OK;
	case FS_FIELD_BOOL:
		if (!parse_bool(text, &b))
			return bad(where, path, err, "expected true or false", text);
		*(bool *)member(c, id) = b;
		return FS_OK;
	case FS_FIELD_LONG:
	case FS_FIELD_INT:
		if (!parse_number(text, &v) || !whole_ok(f->type, v))
			return bad(where, path, err, whole_want(f->type), text);
		*(long *)member(c, id) = (long)v;
		return FS_OK;
	case FS_FIELD_ENUM:
		return parse_enum(c, id, text, where, err);
	case FS_FIELD_MASS:
		return parse_mass(c, id, text, where, err);
	case FS_FIELD_STR:
	case FS_FIELD_PATH:
		return parse_string(c, id, text, where, dir, err);
	}
	return FS_ERR_INPUT;
}

/* ------------------------------------------------------------ setting */

const char *fs_field_shortest(double x, char *buf, size_t n)
{
	for (int prec = 6; prec <= 17; prec++) {
		snprintf(buf, n, "%.*g", prec, x);
		if (strtod(buf, NULL) == x)
			break;
	}
	return buf;
}

/* The number into the member by the type's check; the message is the
 * text setter's for the value's %.17g text (what --set of it says). */
static fs_status store_num(fs_config *c, fs_field_id id, double v, fs_error *err)
{
	const fs_field *f = &fields[id.row];
	char text[40], path[FS_ERROR_FIELD_MAX], what[128];
	switch (f->type) {
	case FS_FIELD_NUM:
	case FS_FIELD_POS:
	case FS_FIELD_NONNEG:
		if (number_ok(f->type, v)) {
			*(double *)member(c, id) = v;
			return FS_OK;
		}
		number_want(f, what, sizeof what);
		break;
	case FS_FIELD_LONG:
	case FS_FIELD_INT:
		if (whole_ok(f->type, v)) {
			*(long *)member(c, id) = (long)v;
			return FS_OK;
		}
		snprintf(what, sizeof what, "%s", whole_want(f->type));
		break;
	case FS_FIELD_BOOL:
		if (v == 1 || (v == 0 && !signbit(v))) {
			*(bool *)member(c, id) = v == 1;
			return FS_OK;
		}
		snprintf(what, sizeof what, "expected true or false");
		break;
	default: /* a name: the number's text is the name */
		snprintf(text, sizeof text, "%.17g", v);
		return fs_field_parse(c, id, text, "--set ", NULL, err);
	}
	snprintf(text, sizeof text, "%.17g", v);
	fs_field_id_path(c, id, path, sizeof path);
	return bad("--set ", path, err, what, text);
}

/* What --set adds to a set: the group's others cleared (restored when the
 * value is refused) and the mark. */
typedef fs_status (*store_fn)(fs_config *c, fs_field_id id, const void *value,
			      const char *where, fs_error *err);

static fs_status store_num_fn(fs_config *c, fs_field_id id, const void *value,
			      const char *where, fs_error *err)
{
	(void)where;
	return store_num(c, id, *(const double *)value, err);
}

static fs_status store_text_fn(fs_config *c, fs_field_id id, const void *value,
			       const char *where, fs_error *err)
{
	return fs_field_parse(c, id, value, where, NULL, err);
}

static fs_status override(fs_config *c, fs_field_id id, const void *value,
			  store_fn store, const char *where, fs_error *err)
{
	const fs_field *f = &fields[id.row];
	double keep[N_FIELDS];
	if (f->group)
		for (int i = 0; i < N_FIELDS; i++)
			if (fields[i].group == f->group && is_number(fields[i].type)) {
				double *p = (double *)((char *)c + fields[i].off);
				keep[i] = *p;
				*p = 0;
			}
	fs_status st = store(c, id, value, where, err);
	if (st && f->group) /* a refused value changes nothing */
		for (int i = 0; i < N_FIELDS; i++)
			if (fields[i].group == f->group && is_number(fields[i].type))
				*(double *)((char *)c + fields[i].off) = keep[i];
	if (!st) {
		char path[FS_ERROR_FIELD_MAX];
		fs_field_id_path(c, id, path, sizeof path);
		fs_config_mark(c, path, -1, 0, 0);
	}
	return st;
}

fs_status fs_field_set_num(fs_config *c, fs_field_id id, double v, fs_error *err)
{
	return override(c, id, &v, store_num_fn, "--set ", err);
}

static fs_status unknown_field(const char *option, const char *path, fs_error *err)
{
	char known[1024];
	return fs_error_at(err, FS_ERR_INPUT, path, 0, 0, "%s %s: unknown field (%s)",
			   option, path, fs_field_known(path, known, sizeof known));
}

fs_status fs_field_target_resolve(const fs_config *cfg, const char *paths,
				  fs_field_target *t, fs_error *err)
{
	t->n = 0;
	for (const char *p = paths; *p;) {
		size_t n = strcspn(p, "=");
		char path[128];
		if (n == 0 || n >= sizeof path)
			return fs_error_set(err, FS_ERR_INPUT, "--set '%s': expected "
					    "PATH[=PATH...]", paths);
		if (t->n == FS_FIELD_TARGET_MAX)
			return fs_error_set(err, FS_ERR_INPUT, "--set '%s': at most %d "
					    "fields move together", paths,
					    FS_FIELD_TARGET_MAX);
		snprintf(path, sizeof path, "%.*s", (int)n, p);
		fs_status st = fs_field_resolve(cfg, path, &t->id[t->n], "--set ", err);
		if (st == FS_ERR_RANGE)
			return unknown_field("--set", path, err);
		if (st)
			return st;
		t->n++;
		p += n + (p[n] == '=');
	}
	return t->n ? FS_OK : fs_error_set(err, FS_ERR_INPUT, "--set '': expected PATH");
}

fs_status fs_field_target_set(fs_config *cfg, const fs_field_target *t,
			      double v, fs_error *err)
{
	fs_status st = FS_OK;
	for (int i = 0; !st && i < t->n; i++)
		st = fs_field_set_num(cfg, t->id[i], v, err);
	return st;
}

/* One "PATH=VALUE" (the first '=' ends the path); messages name option. */
static fs_status assign_one(fs_config *cfg, const char *assignment,
			    const char *option, fs_error *err)
{
	const char *eq = strchr(assignment, '=');
	char path[128];
	if (!eq || eq == assignment || (size_t)(eq - assignment) >= sizeof path)
		return fs_error_set(err, FS_ERR_INPUT,
			"%s '%s': expected PATH=VALUE, e.g. reference.e=0.998",
			option, assignment);
	memcpy(path, assignment, (size_t)(eq - assignment));
	path[eq - assignment] = '\0';
	char where[64];
	snprintf(where, sizeof where, "%s ", option);
	fs_field_id id;
	fs_status st = fs_field_resolve(cfg, path, &id, where, err);
	if (!st)
		return override(cfg, id, eq + 1, store_text_fn, where, err);
	return st == FS_ERR_RANGE ? unknown_field(option, path, err) : st;
}

/* "PATH=PATH2=...=VALUE": every path to the one value (a sweep axis that
 * moves two fields together, e.g. thrust.rise=thrust.fall), all or none. */
static fs_status assign_chained(fs_config *cfg, const char *assignment,
				const char *value, const char *option,
				fs_error *err)
{
	fs_config *tmp = malloc(sizeof *tmp);
	if (!tmp)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	*tmp = *cfg;
	fs_status st = FS_OK;
	for (const char *p = assignment; !st && p < value;) {
		size_t n = strcspn(p, "=");
		char one[192];
		if (n == 0 || n + strlen(value) + 2 > sizeof one)
			st = fs_error_set(err, FS_ERR_INPUT,
				"%s '%s': expected PATH[=PATH...]=VALUE", option,
				assignment);
		else {
			snprintf(one, sizeof one, "%.*s=%s", (int)n, p, value);
			st = assign_one(tmp, one, option, err);
		}
		p += n + 1;
	}
	if (!st)
		*cfg = *tmp;
	free(tmp);
	return st;
}

fs_status fs_field_assign(fs_config *cfg, const char *assignment,
			  const char *option, fs_error *err)
{
	const char *first = strchr(assignment, '='), *last = strrchr(assignment, '=');
	if (first && first != last)
		return assign_chained(cfg, assignment, last + 1, option, err);
	return assign_one(cfg, assignment, option, err);
}

/* ------------------------------------------------------------ reading */

bool fs_field_get_num(const fs_config *c, fs_field_id id, double *v)
{
	if (id.row < 0 || id.row >= N_FIELDS || !is_number(fields[id.row].type))
		return false;
	*v = *(const double *)cmember(c, id);
	return true;
}

bool fs_field_value_text(const fs_config *c, fs_field_id id, char *buf,
			 size_t n, bool *quote)
{
	const fs_field *f = &fields[id.row];
	const void *p = cmember(c, id);
	const char *s = NULL;
	bool q = false;
	char num[40];
	int i;
	switch (f->type) {
	case FS_FIELD_NUM:
	case FS_FIELD_POS:
	case FS_FIELD_NONNEG:
		s = fs_field_shortest(*(const double *)p, num, sizeof num);
		break;
	case FS_FIELD_LONG:
	case FS_FIELD_INT:
		snprintf(num, sizeof num, "%ld", *(const long *)p);
		s = num;
		break;
	case FS_FIELD_BOOL:
		s = *(const bool *)p ? "true" : "false";
		break;
	case FS_FIELD_ENUM:
		i = *(const int *)p;
		s = i >= 0 ? f->names[i] : "?";
		break;
	case FS_FIELD_MASS:
		i = *(const int *)p;
		s = i >= 0 && i < c->model.n_masses ? c->model.masses[i].name : "(none)";
		q = true;
		break;
	case FS_FIELD_STR:
	case FS_FIELD_PATH:
		s = p;
		q = true;
		break;
	}
	if (quote)
		*quote = q;
	return (size_t)snprintf(buf, n, "%s", s) < n;
}

bool fs_field_is_saved(const fs_config *c, int i)
{
	const fs_field *f = &fields[i];
	if (f->item != FS_FIELD_SCALAR || (f->saved && !f->saved(c)))
		return false;
	if (!f->save_if_set)
		return true;
	const void *p = (const char *)c + f->off;
	switch (f->type) {
	case FS_FIELD_STR:
	case FS_FIELD_PATH:
		return *(const char *)p != '\0';
	case FS_FIELD_ENUM:
		return *(const int *)p > 0;
	case FS_FIELD_MASS:
		return *(const int *)p >= 0;
	case FS_FIELD_BOOL:
		return *(const bool *)p;
	case FS_FIELD_LONG:
	case FS_FIELD_INT:
		return *(const long *)p > 0;
	default:
		return *(const double *)p > 0;
	}
}

static const char *const bool_names[] = {"true", "false", NULL};

const char *const *fs_field_choices(const char *path)
{
	int i = fs_field_find(path);
	if (i >= 0 && fields[i].type == FS_FIELD_ENUM)
		return fields[i].names;
	return i >= 0 && fields[i].type == FS_FIELD_BOOL ? bool_names : NULL;
}

static char paths_buf[N_FIELDS * 40];
static pthread_once_t paths_once = PTHREAD_ONCE_INIT;

static void paths_build(void)
{
	size_t l = 0;
	for (int i = 0; i < N_FIELDS; i++)
		l += (size_t)snprintf(paths_buf + l, sizeof paths_buf - l, "%s%s",
				      i ? " " : "", fields[i].path);
}

const char *fs_field_paths(void)
{
	pthread_once(&paths_once, paths_build);
	return paths_buf;
}

const char *fs_field_known(const char *path, char *buf, size_t n)
{
	size_t sl = strcspn(path, ".");
	buf[0] = '\0';
	for (int i = 0; i < N_FIELDS; i++) {
		const char *p = fields[i].path;
		if (fields[i].item != FS_FIELD_SCALAR || strncmp(p, path, sl) ||
		    p[sl] != '.')
			continue;
		size_t l = strlen(buf);
		snprintf(buf + l, n - l, "%s%s", l ? " " : "known: ", p);
	}
	if (!buf[0])
		snprintf(buf, n, "sections: units vehicle motor strut thrust "
			 "stabilizer reference actuator sensors run live");
	return buf;
}

/* ---------------------------------------------------- defaults, ranges */

void fs_field_defaults(fs_config *c)
{
	for (int i = 0; i < N_FIELDS; i++) {
		const fs_field *f = &fields[i];
		void *p = (char *)c + f->off;
		if (f->item != FS_FIELD_SCALAR)
			continue;
		switch (f->type) {
		case FS_FIELD_NUM:
		case FS_FIELD_POS:
		case FS_FIELD_NONNEG:
			*(double *)p = f->def;
			break;
		case FS_FIELD_LONG:
		case FS_FIELD_INT:
			*(long *)p = (long)f->def;
			break;
		case FS_FIELD_BOOL:
			*(bool *)p = f->def != 0;
			break;
		case FS_FIELD_ENUM:
		case FS_FIELD_MASS:
			*(int *)p = (int)f->def;
			break;
		case FS_FIELD_STR:
		case FS_FIELD_PATH:
			memset(p, 0, f->size);
			break;
		}
	}
}

/* A range as written in the table: "(a, b)" with [ or ] for a closed end,
 * or "> a", ">= a", "< b", "<= b". */
typedef struct {
	double lo, hi;
	bool lo_closed, hi_closed;
} range;

static bool range_parse(const char *s, range *r)
{
	char *end;
	r->lo = -INFINITY, r->hi = INFINITY;
	r->lo_closed = r->hi_closed = false;
	if (*s == '(' || *s == '[') {
		r->lo_closed = *s == '[';
		r->lo = strtod(s + 1, &end);
		if (*end != ',')
			return false;
		r->hi = strtod(end + 1, &end);
		r->hi_closed = *end == ']';
		return *end == ')' || *end == ']';
	}
	bool ge = s[0] == '>', eq = s[1] == '=';
	if (s[0] != '>' && s[0] != '<')
		return false;
	double v = strtod(s + 1 + eq, &end);
	if (*end || end == s + 1 + eq)
		return false;
	if (ge)
		r->lo = v, r->lo_closed = eq;
	else
		r->hi = v, r->hi_closed = eq;
	return true;
}

static bool range_holds(const range *r, double v)
{
	return (r->lo_closed ? v >= r->lo : v > r->lo) &&
	       (r->hi_closed ? v <= r->hi : v < r->hi);
}

fs_status fs_field_check(const fs_config *c, fs_error *err)
{
	for (int i = 0; i < N_FIELDS; i++) {
		const fs_field *f = &fields[i];
		const void *p = (const char *)c + f->off;
		double v;
		if (f->item != FS_FIELD_SCALAR)
			continue;
		if (is_number(f->type))
			v = *(const double *)p;
		else if (f->type == FS_FIELD_LONG || f->type == FS_FIELD_INT)
			v = (double)*(const long *)p;
		else
			continue;
		if (!isfinite(v))
			return fs_error_at(err, FS_ERR_INPUT, f->path, 0, 0,
					   "%s: must be a finite number (got %g)",
					   f->path, v);
		range r;
		if (!f->range || !range_parse(f->range, &r) || range_holds(&r, v))
			continue;
		return fs_error_at(err, FS_ERR_INPUT, f->path, 0, 0,
				   "%s: must be %s%s%s%s (got %g)", f->path,
				   f->range[0] == '(' || f->range[0] == '[' ? "in " : "",
				   f->range, *f->unit ? " " : "", f->unit, v);
	}
	return FS_OK;
}

/* -------------------------------------------------------------- docs */

typedef struct {
	char *s;
	size_t len, cap;
	bool failed;
} sbuf;

static void sb_add(sbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;

static void sb_add(sbuf *b, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (b->failed || n < 0)
		return;
	if (b->len + (size_t)n + 1 > b->cap) {
		size_t cap = 2 * (b->len + (size_t)n + 1);
		char *s = realloc(b->s, cap);
		if (!s) {
			b->failed = true;
			return;
		}
		b->s = s, b->cap = cap;
	}
	va_start(ap, fmt);
	vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
	va_end(ap);
	b->len += (size_t)n;
}

/* What a row takes, for the docs: its type with its range or names. */
static void doc_takes(const fs_field *f, char *buf, size_t n)
{
	char names[256];
	const char *base = "";
	switch (f->type) {
	case FS_FIELD_NUM: base = "number"; break;
	case FS_FIELD_POS: base = "number > 0"; break;
	case FS_FIELD_NONNEG: base = "number >= 0"; break;
	case FS_FIELD_LONG: base = "whole number >= 1"; break;
	case FS_FIELD_INT: base = "whole number"; break;
	case FS_FIELD_BOOL: base = "true \\| false"; break;
	case FS_FIELD_STR: base = "text"; break;
	case FS_FIELD_PATH: base = "file, relative to the preset"; break;
	case FS_FIELD_MASS: base = "a vehicle mass"; break;
	case FS_FIELD_ENUM:
		list_names(f->names, names, sizeof names, " \\| ");
		base = names;
		break;
	}
	if (f->range && (f->type == FS_FIELD_LONG || f->type == FS_FIELD_INT))
		snprintf(buf, n, "whole number %s%s", f->range[0] == '(' ||
			 f->range[0] == '[' ? "in " : "", f->range);
	else if (f->range)
		snprintf(buf, n, "number %s%s", f->range[0] == '(' ||
			 f->range[0] == '[' ? "in " : "", f->range);
	else
		snprintf(buf, n, "%s", base);
}

static void doc_default(const fs_field *f, char *buf, size_t n)
{
	char num[40];
	if (f->item != FS_FIELD_SCALAR ||
	    ((f->type == FS_FIELD_POS || f->save_if_set) && f->def == 0 &&
	     f->type != FS_FIELD_ENUM) ||
	    (f->type == FS_FIELD_MASS && f->def < 0))
		snprintf(buf, n, "(none)");
	else if (f->type == FS_FIELD_STR || f->type == FS_FIELD_PATH)
		snprintf(buf, n, "(none)");
	else if (f->type == FS_FIELD_ENUM)
		snprintf(buf, n, "%s", f->names[(int)f->def]);
	else if (f->type == FS_FIELD_BOOL)
		snprintf(buf, n, "%s", f->def ? "true" : "false");
	else
		snprintf(buf, n, "%s", fs_field_shortest(f->def, num, sizeof num));
}

/* Row i's section ("run" of "run.rtol") is the one of an earlier row:
 * its table was written with that row's. */
static bool section_seen(int i)
{
	size_t sl = strcspn(fields[i].path, ".");
	for (int j = 0; j < i; j++)
		if (strcspn(fields[j].path, ".") == sl &&
		    !strncmp(fields[j].path, fields[i].path, sl))
			return true;
	return false;
}

char *fs_field_doc_markdown(void)
{
	sbuf b = {0};
	for (int i = 0; i < N_FIELDS; i++) {
		if (section_seen(i))
			continue;
		size_t sl = strcspn(fields[i].path, ".");
		sb_add(&b, "%s| `%.*s` | takes | default | unit | what |\n"
		       "|---|---|---|---|---|\n", i ? "\n" : "", (int)sl, fields[i].path);
		for (int j = i; j < N_FIELDS; j++) {
			const fs_field *f = &fields[j];
			if (strcspn(f->path, ".") != sl || strncmp(f->path, fields[i].path, sl))
				continue;
			char takes[300], def[64];
			doc_takes(f, takes, sizeof takes);
			doc_default(f, def, sizeof def);
			sb_add(&b, "| `%s` | %s | %s | %s | ", f->path, takes, def, f->unit);
			for (const char *p = f->meaning; *p; p++) /* | ends a cell */
				sb_add(&b, "%s%c", *p == '|' ? "\\" : "", *p);
			sb_add(&b, " |\n");
		}
	}
	if (b.failed) {
		free(b.s);
		return NULL;
	}
	return b.s;
}
