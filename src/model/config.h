/*
 * config.h - one scenario as the core sees it: a model plus thrust,
 * stabilizer, reference (e, f), run settings and checks.  Its scalar
 * fields are the rows of the field table (field.h), which gives their
 * defaults and ranges; preset.c fills it from YAML; the simulation,
 * sweep, tuning and live code read it.
 */
#ifndef FS_CONFIG_H
#define FS_CONFIG_H

#include <stdbool.h>

#include "model/model.h"
#include "model/stabilizer.h"
#include "model/thrust.h"

#define FS_MAX_CHECKS 32
#define FS_CHECK_NOTE_MAX 320

typedef enum {
	FS_MODE_STAND,  /* hybrid: physical motor on strut + vehicle analog     */
	FS_MODE_FLIGHT, /* free flight, absolute coordinates                    */
	FS_MODE_ANALOG  /* motor and vehicle both in the analog, x_g = eT/ΣM    */
} fs_mode;

/* Flight-fidelity compensation in the computer's equations (docs/
 * fidelity.md).  NONE is Kroeger's analog.  DALEMBERT: the reference is the
 * centre of mass of vehicle and motor, x_r'' = e T_ind / (M_v + M^_m), the
 * analog's attach point receives F_meas − M^_m x_r'' (the strut force less
 * the motor's rigid-body load) and the O point is moved back by the
 * strut's deflection under that load, through the analog link's own time
 * constant; M^_m = f (1 + sensors.mass_error) M_m(t). */
typedef enum {
	FS_COMP_NONE,
	FS_COMP_DALEMBERT
} fs_compensation;

typedef struct {
	double e; /* reference tuning parameter (eq. 6.25), 1 in theory         */
	double f; /* motor-mass (inertial force) parameter (eq. B.2), 1         */
	fs_compensation compensation; /* NONE by default                        */
} fs_reference;

typedef enum {
	FS_INTEGRATOR_DISCRETE, /* exact fixed-rate discretisation (discrete.h) */
	FS_INTEGRATOR_CVODE     /* adaptive BDF (integrate.h)                   */
} fs_integrator;

typedef enum {
	FS_COMPUTER_CONTINUOUS, /* the analog as a continuous system           */
	FS_COMPUTER_SAMPLED     /* the analog sampled at the output rate as the
				   live computer runs it (discrete only)       */
} fs_computer_kind;

typedef struct {
	fs_mode mode;
	fs_integrator integrator;
	fs_computer_kind computer;
	double mass_tol;    /* discrete: bound on the trajectory error from the
			       burning-mass update, relative (discrete.h)   */
	double duration_s;
	double output_rate_hz;
	double rtol;        /* CVODE relative tolerance                         */
	double atol;        /* CVODE absolute tolerance (length units)          */
	double max_step_s;  /* 0 = no limit                                     */
	long max_steps;     /* CVODE internal steps over the whole run          */
	double max_wall_s;  /* wall-clock budget of one run, s; 0 = none        */
	double max_memory_mb; /* output memory allowed, MB; 0 = half the RAM   */
	/* A chart recorder's pen: the first-order low-pass (corner frequency,
	   Hz) through which the x0_pp_rec metric sees x0, outside the loop
	   (Kroeger's recorder: 4 ms to 90 %, about 92 Hz in machine time,
	   Chapter VII).  0 = none (x0_pp_rec = x0_pp). */
	double record_filter_hz;
} fs_run_spec;

typedef enum {
	FS_ACT_IDEAL,        /* x0 actual = x0 command                        */
	FS_ACT_SECOND_ORDER  /* w^2 / (s^2 + 2 zeta w s + w^2) (Chapter VIII) */
} fs_actuator_kind;

/* The servo actuator G(s) of Figure 8-1 (x0 command -> x0 actual). */
typedef struct {
	fs_actuator_kind kind;
	double bandwidth_hz; /* natural frequency of the second-order servo   */
	double zeta;         /* its damping ratio                            */
} fs_actuator_spec;

typedef struct {
	char metric[FS_NAME_MAX];
	bool has_min, has_max;
	double min, max;
	int line; /* line in the preset, for messages; 0 if unknown */
	/* why the bound is what it is, or why the check fails (shown beside
	   the result); "" if none */
	char note[FS_CHECK_NOTE_MAX];
	/* expect: fail - the check fails for the reason its note gives (an
	   expected failure: reported, not counted as a failure) */
	bool expect_fail;
} fs_check;

/* Instrument and analog imperfections (docs/presets.md): what the analog is fed,
 *   F_meas  = (1 + force_scale) F + force_bias + n_F(t)
 *   a_meas  = (1 + accel_scale) x_m'' + accel_bias + n_a(t)
 *   M_m est = (1 + mass_error) M_m
 * The noises are smooth, band-limited and reproducible: a sum of
 * FS_NOISE_TERMS sinusoids up to noise_bandwidth with phases from seed,
 * scaled to the given RMS. */
typedef struct {
	double force_bias, force_scale, force_noise;  /* force, 1, force RMS */
	double accel_bias, accel_scale, accel_noise;  /* accel, 1, accel RMS */
	double mass_error;                            /* fraction            */
	double noise_bandwidth_hz;
	double seed;
} fs_sensor_spec;

#define FS_NOISE_TERMS 32

/* Live mode (`live:`, docs/live.md): the real-time loop's rate and timing
 * settings, the interlock limits and the simulated rig's ADC and delay.
 * Lengths, forces and accelerations are in the preset's units; the
 * defaults (fs_config_init, tested in tests/test_live.c) suit the
 * lbf-in-s Chapter VII stand. */
typedef enum {
	FS_OVERRUN_TRIP,     /* trip after overrun_limit consecutive overruns */
	FS_OVERRUN_TOLERATE  /* count them, never trip                        */
} fs_overrun_policy;

/* The computer side (computer.h, docs/live.md "The computer"). */
typedef enum {
	FS_LIVE_COMPUTER_HELD,  /* the analog with F and Fi held over the period */
	FS_LIVE_COMPUTER_MODEL  /* the analog with a model of the motor on the
				   strut, mean-matched command                 */
} fs_live_computer;

typedef struct {
	double rate_hz;          /* loop rate (20000)                         */
	double duration_s;       /* firing length; 0 = run.duration (0)       */
	double warmup_s;         /* arming warm-up: tare and timing (0.05)    */
	double stroke;           /* |x0 command| limit, length (0.25)         */
	double velocity_limit;   /* the sim servo's |x_a'| interlock, length/s */
	double kom;              /* the computer's K_om, force/length (0: the
				    strut's; flightstand identify writes it) */
	double identified;       /* when identify wrote it, s since 1970 UTC  */
	bool calibrate;          /* estimate K_om again in every warm-up and
				    use it (docs/live.md, "Calibrating in the
				    warm-up")                              */
	double rate_limit;       /* |dx0/dt| limit and trip ramp rate,
				    length/s (10)                             */
	double hold;             /* safe hold position, length (0)            */
	double force_limit;      /* |F| limit of this test, force (6000)      */
	double load_cell_rating; /* |F| rating of the transducer (10000)      */
	double accel_limit;      /* |x_m''| plausibility, length/s^2 (50000)  */
	long stale_periods;      /* trip when no new sequence number for this
				    many periods (4)                          */
	fs_overrun_policy overrun_policy; /* trip                              */
	long overrun_limit;      /* consecutive overruns that trip (3)        */
	double tare_max_force;   /* largest force offset the tare takes (100) */
	double tare_max_accel;   /* largest accel offset, length/s^2 (500)    */
	long adc_bits;           /* sim ADC resolution (16); 0 = none          */
	double force_range;      /* sim ADC full scale +-, force (10000)      */
	double accel_range;      /* sim ADC full scale +-, length/s^2 (50000) */
	long delay_samples;      /* sim transport delay of the command (0)    */
	double spin_us;          /* busy-wait before each deadline, us (0)    */
	long cpu;                /* CPU for the loop thread, -1 = any (-1)    */
	long priority;           /* SCHED_FIFO priority, 1..99 (80)           */
	long ring_samples;       /* log ring capacity, samples (131072)       */
	fs_live_computer computer; /* held or model (held)                    */
	char backend[FS_PATH_MAX]; /* the rig of `live` without --backend:
				     sim, replay:FILE, udp:HOST:PORT ("": sim) */
} fs_live_spec;

#define FS_MAX_SWEEP_AXES 4
#define FS_MAX_SWEEP_METRICS 16

/* A preset's own sweep (`sweep:`), so that `flightstand sweep PRESET`
 * alone reproduces a figure: axes as "PATH=START:STOP:N" or
 * "PATH=v1,v2,...", and metric names. */
typedef struct {
	int n_params, n_metrics;
	char params[FS_MAX_SWEEP_AXES][256];
	char metrics[FS_MAX_SWEEP_METRICS][FS_NAME_MAX];
} fs_sweep_spec;

/* A preset's `uncertainty:` section (docs/uncertainty.md): a distribution per preset
 * field by its dotted path, optional correlations, the sample count, seed
 * and sampling scheme.  The numbers are kept as written; uncertainty.c
 * resolves them against the configuration's nominal values when a sampler
 * is made (so --set moves the centre of a distribution with the field). */
#define FS_UNC_MAX_PARAMS 32
#define FS_UNC_MAX_CORR 64
#define FS_UNC_MAX_METRICS 16
#define FS_UNC_PATH_MAX 128
#define FS_UNC_MAX_SAMPLES 100000000

typedef enum {
	FS_DIST_NORMAL,      /* centre + sigma z                          */
	FS_DIST_UNIFORM,     /* min .. max, or centre +- tol              */
	FS_DIST_LOGNORMAL,   /* centre (the median) * exp(sigma_ln z)     */
	FS_DIST_TRUNCNORMAL  /* normal, cut to min .. max                 */
} fs_dist_kind;

typedef enum {
	FS_SCHEME_RANDOM,    /* independent draws, gsl_rng per sample     */
	FS_SCHEME_LHS,       /* Latin hypercube                           */
	FS_SCHEME_SOBOL      /* gsl_qrng_sobol, randomly shifted          */
} fs_unc_scheme;

typedef struct {
	char path[FS_UNC_PATH_MAX];
	fs_dist_kind dist;
	bool has_mean, has_sigma, has_tol, has_min, has_max;
	double mean;      /* centre; else the field's nominal value         */
	double sigma;     /* normal, truncnormal: sigma; lognormal: of ln x */
	double tol, k;    /* +- tol at k sigma (k default 3); uniform: +- tol */
	double min, max;  /* uniform or truncation bounds (absolute)        */
	bool relative;    /* sigma, tol as fractions of the centre          */
	int line, col;    /* in the preset, for messages; 0 if unknown      */
} fs_unc_param;

typedef struct {
	int a, b;         /* indices into params                            */
	double rho;       /* correlation of the normal scores               */
	int line, col;    /* in the preset, for messages; 0 if unknown      */
} fs_unc_corr;

typedef struct {
	int n_params, n_corr, n_metrics;
	fs_unc_param params[FS_UNC_MAX_PARAMS];
	fs_unc_corr corr[FS_UNC_MAX_CORR];
	char metrics[FS_UNC_MAX_METRICS][FS_NAME_MAX];
	long samples;             /* default 1000                           */
	unsigned long seed;       /* default 1                              */
	fs_unc_scheme scheme;     /* default random                         */
} fs_unc_spec;

/* The Stability screen's set-up (`stability:`), kept by a save: the time
 * of the burn the stand is linearised at, the sample period (0 =
 * continuous), the hold (an fs_hold of loop.h: 0 impulse, 1 zoh, 2 foh)
 * and the loop delay. */
typedef struct {
	double at_s, ts_s, delay_s;
	int hold;
} fs_stability_spec;

/* What the preset says is meant (`intended:`): a vehicle in more than one
 * piece, or a free vehicle tied to ground; `check` refuses them otherwise. */
typedef struct {
	bool split, grounded;
} fs_intended_spec;
#define FS_MAX_MARKS 192

/* The source of one field: in the preset (file 0), the model file (1), or
 * a --set override (file -1, line = col = 0). */
typedef struct {
	char path[48];     /* dotted path: "run.duration", "vehicle.links[2]" */
	int file;
	int line, col;     /* 1-based                                         */
} fs_mark;

typedef struct {
	char name[FS_NAME_MAX * 2];
	char path[FS_PATH_MAX];       /* the preset file, "" if built in code  */
	char model_path[FS_PATH_MAX]; /* the model file, "" if inline           */
	fs_model model;
	fs_thrust_spec thrust;
	fs_stab_spec stabilizer;
	fs_reference reference;
	fs_actuator_spec actuator;
	fs_sensor_spec sensors;
	fs_run_spec run;
	int n_checks;
	fs_check checks[FS_MAX_CHECKS];
	fs_sweep_spec sweep;
	fs_live_spec live;
	fs_unc_spec uncertainty;
	fs_stability_spec stability;
	fs_intended_spec intended;
	/* Where each field came from ("path" -> file:line:col, or --set), so
	 * that checks after parsing still name the place (preset.c). */
	int n_marks;
	fs_mark marks[FS_MAX_MARKS];
} fs_config;

/* Defaults: empty model, step thrust, damper stabilizer at Omega = 20 on no
 * mass (must be set), e = f = 1, stand mode, the discrete integrator with
 * a continuous computer and mass_tol FS_DSTEP_MASS_TOL, 1 s at 1 kHz;
 * for CVODE rtol 1e-5, atol 1e-9 (length units): x0 to about 1e-5 of its
 * excursion; live settings as fs_live_spec documents. */
void fs_config_init(fs_config *c);

/* Validates the parts the model does not cover after fs_model_finish:
 * every number of the field table (field.h) finite and inside its range,
 * and the checks that span fields; err names the field (err->field). */
fs_status fs_config_validate(const fs_config *c, fs_error *err);

/* Derives and validates a configuration after parsing and overrides:
 * the motor's depletion kind, fs_model_finish, fs_config_validate and the
 * thrust curve (built once to check it).  A message about a field is
 * placed where the field came from (its mark: "file:line:col: " or
 * "--set PATH=...: "); err->field, line and col say the same as data. */
fs_status fs_config_finish(fs_config *c, fs_error *err);

/* Places err's message (about the field err->field) where that field came
 * from, as fs_config_finish does, for a check made later (a session's
 * machine-dependent limits); returns st. */
fs_status fs_config_place_error(const fs_config *c, fs_status st, fs_error *err);

/* Records where the field at path came from: file 0 the preset, 1 the
 * model file, -1 a --set (line = col = 0).  Paths longer than a mark
 * holds, and marks past FS_MAX_MARKS, are not kept. */
void fs_config_mark(fs_config *c, const char *path, int file, int line, int col);

/* The index of path's mark in c->marks, or -1. */
int fs_config_mark_find(const fs_config *c, const char *path);

/* M_vm for the stabilizer design: stabilizer.mvm when given, else the
 * vehicle plus the motor's initial mass (Chapter VII: 5.698). */
/* Bytes a run's output may take: run.max_memory (MB) when set, else half
 * of the machine's physical memory. */
double fs_config_memory_limit(const fs_config *c);

double fs_config_mvm(const fs_config *c);

/* The mode names in enum order, NULL-terminated (the one table). */
extern const char *const fs_mode_names[];
const char *fs_mode_name(fs_mode m);
/* "none", "dalembert" (the preset's names; NULL-terminated table). */
extern const char *const fs_compensation_names[];
extern const char *const fs_live_computer_names[];
const char *fs_integrator_name(fs_integrator i);
/* Parses "stand", "flight", "analog"; returns false if unknown. */
bool fs_mode_parse(const char *s, fs_mode *out /* OUT */);

#endif
