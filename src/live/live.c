/*
 * live.c - the live session and its real-time loop (live.h).
 *
 * Threads: the caller (create, start, the requests, wait), the session's
 * control thread (control_main: sets up, decides arming, closes), the
 * loop thread (rt_main: the only one that touches the rig and the
 * computer side once started; it never allocates, locks, prints or does
 * file I/O), and the log writer (livelog.c), fed by one SPSC ring.  The
 * control thread and the loop talk through one atomic phase word: the
 * loop publishes its warm-up figures and waits in WAIT (still cycling,
 * command at hold); the control thread stores GO (after setting the tare)
 * or STOP (after writing the refusal).  The control thread waits on the
 * session's condition variable, which the requests (fs_live_arm, _fire)
 * signal, and the writer's tick (tick) for what only atomics carry: the
 * loop's phase and a signal handler's abort.
 */
#include "live/live.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sim/discrete.h"
#include "sim/expm.h"
#include "live/identify.h"
#include "live/livelog.h"
#include "model/preset.h"
#include "base/safefile.h"
#include "base/sha256.h"
#include "analysis/margins.h"
#include "analysis/sampledloop.h"
#include "model/thrust.h"

enum { PH_WARM, PH_WAIT, PH_GO, PH_STOP };


/* The firing's channels kept for the run summary (writer thread). */
enum { CH_T, CH_TH, CH_F, CH_TI, CH_X0, CH_XM, N_CH };

typedef struct fs_live live;

/* live.calibrate (docs/live.md, "Calibrating in the warm-up"): at the end
 * of the warm-up, after the tare, a step of the command at hold, the
 * motor's free ringing on the strut recorded, K_om fitted (identify.h's
 * method), the ringing cancelled by three steps that bring the command
 * back to hold, what is left of it recorded and cancelled again by three
 * more (summing to nothing), and K_om fitted again over the whole record.  The loop
 * thread runs the steps, the record and the first fit in preallocated
 * buffers; the control thread the last fit and the computer with it. */
#define FS_CAL_RING_S 0.005  /* free ringing recorded before each plan    */
#define FS_CAL_TARE_MIN 8    /* warm-up samples before it, for the tare   */

typedef struct {
	bool on;
	long d;              /* the rig's transport delay, samples          */
	long n0;             /* the warm-up cycle of the step               */
	long n_ring;         /* samples of free ringing before the cancelling */
	long n_rec;          /* the record's length (from cycle n0 - 2)     */
	double A;            /* the step, length                            */
	double *F, *a, *xa, *u; /* the record (n_rec each): tared F and x_m'',
				   the actuator, the command's offset       */
	long j;              /* samples recorded                            */
	double last_F, last_a, last_xa;
	double off;          /* the command's offset from hold now          */
	long at[3];          /* the cancelling steps: warm-up cycles, sizes  */
	double step[3];
	int next;            /* the next of them                            */
	int round;           /* the plan made last: 0 none, 1, 2           */
	bool done1;          /* the first three steps were made             */
	long plan2, j2;      /* the second plan's cycle, its ringing's start */
	double th;           /* omega h of the ringing (the first plan's)   */
	long m;              /* the steps' spacing, samples                 */
	const char *fail;    /* why it failed (static text), or NULL        */
	double k1;           /* the first fit (for the cancelling)          */
	double kom, kom_ci;  /* the last fit                                */
	double tare_F, tare_a;
} calib;

struct fs_live {
	const fs_config *cfg;    /* &cfg_copy                                */
	const fs_live_opts *o;   /* &opts                                    */
	const fs_rig_backend *backend;
	const fs_rig_ops *ops;
	void *rig;
	fs_computer *comp;
	fs_ring *ring;
	fs_ilock il;
	double h;
	int64_t h_ns, spin_ns;
	long n_warm, n_fire;
	atomic_int phase;
	/* loop-thread state */
	fs_hist lat, cmp, wlat, wcmp;
	uint64_t lost, overruns, w_overruns, cycles;
	long w_new, w_stale_max, w_nonfinite, w_range, w_fault;
	double w_sumF, w_suma, w_maxF, w_maxa;
	double tare_F, tare_a;
	long fired;
	double max_step, last_cmd;
	double lastF, lasta, lastxa;
	/* a second-order actuator: the rate check's model of it (act_*) */
	bool act_model;
	double act_P[4], act_G[2], act_x, act_v, act_vmax;
	calib cal;
	long w_ntare;          /* warm-up samples in the tare               */
	bool ended;
	uint64_t ign_cycle;
	bool have_trip_smp;
	double trip_F, trip_a, trip_cmd;
	/* writer-thread state: the firing trace */
	fs_trace tr;
	bool tr_nomem;
	double k_T, k_xm, k_F; /* the last new sample's truth and force    */
	int seen_phase;        /* tick: what it last relayed               */
	bool seen_abort;
	/* the requests and what the loop publishes (atomics only) */
	atomic_bool abort_req, arm_req, fire_req;
	atomic_int abort_why;  /* the trip an abort records               */
	atomic_int stage;      /* fs_monitor_stage                          */
	atomic_int space_wanted; /* untimed loop: waiting for ring room     */
	sem_t space;           /* ... which the writer's tick posts         */
	/* the control side */
	pthread_mutex_t mu;
	pthread_cond_t cv;     /* a request or a relayed change            */
	bool done;             /* under mu: the control thread has ended   */
	bool started, waited;
	pthread_t control, loop;
	fs_log_writer *w;
	fs_status status;      /* the session's, once done                  */
	fs_error err;
	fs_live_result res;
	/* the copies create makes */
	fs_config cfg_copy;
	fs_config rig_copy;      /* o->rig_cfg's, when given                  */
	fs_live_opts opts;
	fs_rig_spec spec;
	char *log_path;
	char *config_text;  /* the log's config block (make_config), or NULL */
};

void fs_live_opts_default(fs_live_opts *o)
{
	memset(o, 0, sizeof *o);
	o->rig = "sim";
	fs_rig_faults_none(&o->faults);
	o->fifo = true;
	o->check_margins = true;
	o->check_timing = true;
}

/* ------------------------------------------------------ the loop thread */

static void warm_account(live *L, fs_rig_read rr, const fs_rig_sample *smp,
			 bool fresh, fs_trip why)
{
	if (rr == FS_RIG_FAULT)
		L->w_fault++;
	if (L->il.stale_run > L->w_stale_max)
		L->w_stale_max = L->il.stale_run;
	if (!fresh)
		return;
	L->w_new++;
	if (why == FS_TRIP_NONFINITE) {
		L->w_nonfinite++;
		return;
	}
	if (why == FS_TRIP_RANGE || why == FS_TRIP_FORCE)
		L->w_range++;
	/* the tare: the warm-up at rest (before a calibration's step) */
	if (!L->cal.on || (long)L->cycles < L->cal.n0 - 2) {
		L->w_sumF += smp->F;
		L->w_suma += smp->xdd_m;
		L->w_ntare++;
	}
	L->w_maxF = fmax(L->w_maxF, fabs(smp->F));
	L->w_maxa = fmax(L->w_maxa, fabs(smp->xdd_m));
}

/* Free-running or paced: cycles not on the period's clock (live.h). */
static bool untimed(const live *L)
{
	return L->o->free_run || L->o->paced;
}

/* Paced: cycle n starts no earlier than ref + (n - n0) h of wall time, so
 * that simulated time keeps up with the clock on average; a lag of more
 * than FS_LIVE_PACE_SLACK_NS (arming, a stall) restarts the reference
 * rather than racing to catch up. */
#define FS_LIVE_PACE_SLACK_NS 50000000
#define FS_LIVE_PACE_BLOCK 64 /* cycles between two looks at the clock */

static void pace(const live *L, uint64_t n, int64_t *ref, uint64_t *n0)
{
	int64_t due = *ref + (int64_t)(n - *n0) * L->h_ns, now = fs_rt_now_ns();
	if (due > now) {
		fs_rt_sleep_until(due, 0);
	} else if (now - due > FS_LIVE_PACE_SLACK_NS) {
		*ref = now;
		*n0 = n;
	}
}

static void push(live *L, const fs_live_rec *rec)
{
	if (fs_ring_push(L->ring, rec))
		return;
	if (!untimed(L)) {
		L->lost++;
		return;
	}
	/* free-running or paced is not real time: wait for the writer's next
	   drain (it posts space when it sees space_wanted; the second try
	   covers a drain between the first and the flag) */
	for (;;) {
		atomic_store(&L->space_wanted, 1);
		atomic_thread_fence(memory_order_seq_cst); /* the flag before the look */
		if (fs_ring_push(L->ring, rec))
			return;
		while (sem_wait(&L->space) != 0 && errno == EINTR)
			;
		if (fs_ring_push(L->ring, rec))
			return;
	}
}

static void arm(live *L, uint64_t n)
{
	fs_live_rec a = {0};
	a.kind = FS_REC_ARM;
	a.cycle = n;
	a.F = L->tare_F;
	a.xdd_m = L->tare_a;
	a.state = FS_LIVE_ARMED;
	push(L, &a);
	fs_computer_reset(L->comp);
	L->il.state = FS_LIVE_ARMED;
	L->ops->ignite(L->rig);
	L->ign_cycle = n + 1;
}

/* The cancelling steps (calib): the motor's ringing on the strut at hold
 * is r = x_m - x_a = F / K, free: r(t) = Re(p e^{i w (t - t_c)}).  A step
 * D of the actuator at t takes D from p there.  Three steps at the cycles
 * c, c + m, c + 2m (acting d samples later), with theta = w h and
 * phi = m theta near pi/2, bring p to zero and the command back to hold:
 *   p e^{i theta (2m + d)} = D1 e^{2 i phi} + D2 e^{i phi} + D3,
 *   D1 + D2 + D3 = -A.
 * cos(theta) from the ringing's own recurrence F_{k+1} + F_{k-1} =
 * 2 cos(theta) F_k (no mass needed), p by least squares over it. */
static const char *cal_plan(live *L, long c, long nj, long j1, double b3, bool first)
{
	calib *k = &L->cal;
	long jc = nj - 1; /* the free ringing, j1 .. jc by record index */
	if (first) {
		if (fs_identify_kom(k->F, k->a, k->xa, nj, L->h, &k->k1, NULL, NULL) ||
		    !(k->k1 > 0))
			return "the force did not answer the step (no K_om)";
		double num = 0, den = 0;
		for (long q = j1 + 1; q < jc; q++) {
			num += k->F[q] * (k->F[q + 1] + k->F[q - 1]);
			den += 2 * k->F[q] * k->F[q];
		}
		double ct = den > 0 ? num / den : NAN;
		if (!(ct > -1 && ct < 1))
			return "the motor's ringing on the strut was not found";
		k->th = acos(ct);
		k->m = lround(0.5 * 3.14159265358979323846 / k->th);
		if (k->m < 1)
			k->m = 1;
		if (k->m > k->n_ring)
			return "the ringing is too slow for the warm-up";
	}
	double th = k->th;
	long m = k->m;
	if (c + 2 * m >= L->n_warm)
		return "the ringing is too slow for the warm-up";
	/* p = pr + i pi at t_c: r_q = pr cos(theta tau) - pi sin(theta tau) */
	double scc = 0, sss = 0, scs = 0, sc = 0, ss = 0;
	for (long q = j1; q <= jc; q++) {
		double tau = th * (double)(q - jc), cq = cos(tau), sq = sin(tau);
		double r = k->F[q] / k->k1;
		scc += cq * cq;
		sss += sq * sq;
		scs += cq * sq;
		sc += r * cq;
		ss -= r * sq;
	}
	double dt = scc * sss - scs * scs;
	if (!(fabs(dt) > 0))
		return "the motor's ringing on the strut was not found";
	double pr = (sc * sss + ss * scs) / dt, pi = (ss * scc + sc * scs) / dt;
	double ang = th * (double)(2 * m + k->d), phi = th * (double)m;
	double br = pr * cos(ang) - pi * sin(ang), bi = pr * sin(ang) + pi * cos(ang);
	/* [cos 2phi, cos phi, 1; sin 2phi, sin phi, 0; 1, 1, 1] D = [br; bi; -A] */
	double a11 = cos(2 * phi), a12 = cos(phi), a21 = sin(2 * phi), a22 = sin(phi);
	double det = a11 * a22 - a12 * a21 + a21 - a22;
	if (!(fabs(det) > 1e-6))
		return "the cancelling steps are not determined at this rate";
	/* Cramer's rule */
	double D1 = (br * a22 - a12 * bi + bi - a22 * b3) / det;
	double D2 = (a11 * bi - br * a21 + a21 * b3 - bi) / det;
	double D3 = b3 - D1 - D2;
	double lim = L->il.step_max;
	if (!(fabs(D1) <= lim && fabs(D2) <= lim && fabs(D3) <= lim))
		return "the cancelling steps would pass live.rate_limit";
	k->at[0] = c;
	k->at[1] = c + m;
	k->at[2] = c + 2 * m;
	k->step[0] = D1;
	k->step[1] = D2;
	k->step[2] = D3;
	k->next = 0;
	return NULL;
}

/* One warm-up cycle of the calibration (loop thread): records, plans,
 * and sets the command's offset from hold for this cycle. */
static void cal_cycle(live *L, long n, const fs_rig_sample *smp, bool fresh)
{
	calib *k = &L->cal;
	if (k->fail || n < k->n0 - 2)
		return;
	if (n == k->n0 - 2 && L->w_ntare > 0) {
		k->tare_F = L->w_sumF / (double)L->w_ntare;
		k->tare_a = L->w_suma / (double)L->w_ntare;
	}
	if (k->j < k->n_rec) {
		if (fresh || k->j == 0) {
			k->last_F = smp->F - k->tare_F;
			k->last_a = smp->xdd_m - k->tare_a;
			/* the LVDT, else the command that acted over the period
			   ending now */
			long q = k->j - 1 - k->d;
			k->last_xa = isfinite(smp->x_a) ? smp->x_a - L->il.hold
				     : q >= 0 ? k->u[q] : 0;
		}
		k->F[k->j] = k->last_F;
		k->a[k->j] = k->last_a;
		k->xa[k->j] = k->last_xa;
	}
	if (n == k->n0)
		k->off = k->A;
	if (n == k->n0 + k->d + 1 + k->n_ring) {
		k->fail = cal_plan(L, n, k->j + 1, 3 + k->d, -k->A, true);
		k->round = 1;
		/* the second plan: n_ring samples of what is left, once the
		   last step acts */
		k->plan2 = n + 2 * k->m + k->d + 1 + k->n_ring;
		k->j2 = k->j + 2 * k->m + k->d + 1;
	}
	if (!k->fail && k->round == 1 && k->done1 && n == k->plan2 &&
	    n + 2 * k->m < L->n_warm && k->j < k->n_rec) {
		/* a failure here only leaves the first cancelling's rest */
		k->round = cal_plan(L, n, k->j + 1, k->j2, 0.0, false) ? 1 : 2;
	}
	if (!k->fail && k->next < 3 && n == k->at[k->next]) {
		k->off += k->step[k->next++];
		if (k->next == 3) {
			k->off = 0; /* back at hold, exactly */
			k->done1 = true;
		}
	}
	if (k->j < k->n_rec)
		k->u[k->j++] = k->off;
}

/* With a second-order actuator the command-rate check is the actuator's:
 * the velocity the preset's servo (stepped exactly, the command held)
 * reaches at the end of the period this command is held, against
 * live.rate_limit, in place of the command's own rate, which by design
 * leads the servo (docs/live.md, "The rate check and the servo"). */
static double act_velocity(const live *L, double cmd)
{
	return L->act_P[2] * L->act_x + L->act_P[3] * L->act_v + L->act_G[1] * cmd;
}

static void act_advance(live *L, double cmd)
{
	double x = L->act_P[0] * L->act_x + L->act_P[1] * L->act_v + L->act_G[0] * cmd;
	L->act_v = act_velocity(L, cmd);
	L->act_x = x;
	if (fabs(L->act_v) > L->act_vmax)
		L->act_vmax = fabs(L->act_v);
}

static fs_trip command_check(const live *L, double x0)
{
	const fs_ilock *il = &L->il;
	fs_trip why = fs_ilock_check_command(il, x0);
	if (!L->act_model || (why != FS_TRIP_NONE && why != FS_TRIP_RATE))
		return why;
	return fabs(act_velocity(L, il->hold + x0)) <= il->rate_limit ? FS_TRIP_NONE
								       : FS_TRIP_RATE;
}

/* The firing's step: the computer side on this sample (or, while a
 * sample is missing but not yet stale, on the last one held). */
static bool fire_step(live *L, fs_live_rec *rec, bool fresh, double F, double a,
		      double xa, long n)
{
	fs_ilock *il = &L->il;
	if (fresh) {
		L->lastF = F;
		L->lasta = a;
		L->lastxa = xa;
	}
	fs_computer_out out;
	if (fs_computer_step_lvdt(L->comp, L->lastF, L->lasta, L->lastxa, &out) != FS_OK) {
		fs_ilock_trip(il, FS_TRIP_NONFINITE, n);
		return false;
	}
	rec->flags |= FS_REC_F_STEPPED;
	rec->x0 = out.x0;
	rec->T_ind = out.T_ind;
	rec->xdd_r = out.xdd_r;
	L->fired++;
	fs_trip why = command_check(L, out.x0_cmd);
	if (why) {
		fs_ilock_trip(il, why, n);
		return false;
	}
	fs_ilock_command(il, out.x0_cmd);
	if (L->fired >= L->n_fire)
		il->state = FS_LIVE_DONE;
	return true;
}

static void cycle(live *L, uint64_t n, fs_live_rec *rec)
{
	fs_ilock *il = &L->il;
	fs_rig_sample smp = {.x_a = NAN}; /* a rig without an LVDT leaves it */
	fs_rig_read rr = L->ops->read(L->rig, &smp);
	memset(rec, 0, sizeof *rec);
	rec->cycle = n;
	rec->kind = FS_REC_CYCLE;
	rec->t_s = L->ign_cycle ? ((double)n - (double)L->ign_cycle) * L->h : NAN;
	rec->rig_seq = smp.seq;
	rec->t_rig_s = smp.t_rig_s;
	rec->F = smp.F;
	rec->xdd_m = smp.xdd_m;
	rec->T_true = smp.T_true;
	rec->x_m_true = smp.x_m_true;
	rec->x0 = rec->T_ind = rec->xdd_r = NAN;
	rec->flags = rr == FS_RIG_NEW ? FS_REC_F_NEW : rr == FS_RIG_FAULT ? FS_REC_F_FAULT
		     : FS_REC_F_NONE;
	if (smp.flags & (FS_RIG_F_F_CLIPPED | FS_RIG_F_A_CLIPPED))
		rec->flags |= FS_REC_F_CLIPPED;
	double F = smp.F - L->tare_F, a = smp.xdd_m - L->tare_a;
	bool fresh = false;
	fs_trip why = rr == FS_RIG_END ? FS_TRIP_NONE
		      : fs_ilock_check_input(il, rr, &smp, F, a, &fresh);
	bool aborted = atomic_load_explicit(&L->abort_req, memory_order_relaxed);
	int ph = atomic_load_explicit(&L->phase, memory_order_acquire);
	bool commanded = false;
	switch (il->state) {
	case FS_LIVE_IDLE:
		if (ph == PH_WARM && aborted) {
			L->ended = true; /* a signal during the warm-up ends it */
			L->cycles++;
			break;
		}
		if (ph == PH_WARM)
			warm_account(L, rr, &smp, fresh, why);
		if (ph == PH_WARM && L->cal.on)
			cal_cycle(L, (long)L->cycles, &smp, fresh);
		if (ph == PH_WARM && ++L->cycles >= (uint64_t)L->n_warm)
			atomic_store_explicit(&L->phase, PH_WAIT, memory_order_release);
		else if (ph == PH_WARM)
			;
		else if (aborted || ph == PH_STOP)
			L->ended = true;
		else if (ph == PH_GO)
			arm(L, n);
		if (ph != PH_WARM)
			L->cycles++;
		break;
	case FS_LIVE_ARMED: /* this cycle is the firing's first sample */
	case FS_LIVE_FIRING:
		il->state = FS_LIVE_FIRING;
		L->cycles++;
		if (rr == FS_RIG_END) {
			il->state = FS_LIVE_DONE;
			break;
		}
		if (fs_ilock_trip(il, why, (long)n))
			break;
		if (aborted && fs_ilock_trip(il, (fs_trip)atomic_load_explicit(&L->abort_why,
						memory_order_relaxed), (long)n))
			break;
		commanded = fire_step(L, rec, fresh, F, a, smp.x_a, (long)n);
		break;
	default:
		L->cycles++;
		break;
	}
	if (il->state == FS_LIVE_TRIPPED && !L->have_trip_smp) {
		L->have_trip_smp = true;
		L->trip_F = smp.F;
		L->trip_a = smp.xdd_m;
		rec->flags |= FS_REC_F_TRIP;
	}
	/* one move per cycle: the computer's command, or a ramp step */
	double cmd = commanded || il->state == FS_LIVE_IDLE || il->state == FS_LIVE_ARMED
		     ? il->cmd : fs_ilock_command(il, 0);
	if (il->state == FS_LIVE_IDLE && ph == PH_WARM && L->cal.on)
		cmd = il->hold + L->cal.off; /* the calibration's steps */
	if (il->state == FS_LIVE_TRIPPED || il->state == FS_LIVE_SAFE ||
	    il->state == FS_LIVE_DONE)
		rec->flags |= FS_REC_F_RAMP;
	if ((il->state == FS_LIVE_SAFE || il->state == FS_LIVE_DONE) && cmd == il->hold)
		L->ended = true;
	L->ops->write(L->rig, cmd);
	if (L->act_model)
		act_advance(L, cmd);
	double step = fabs(cmd - L->last_cmd);
	if (step > L->max_step)
		L->max_step = step;
	L->last_cmd = cmd;
	rec->x0_cmd = cmd;
}

static void *rt_main(void *arg)
{
	live *L = arg;
	fs_rt_prefault_stack();
	fs_live_rec rec;
	const bool timed = !untimed(L);
	int64_t deadline = fs_rt_now_ns() + 2 * L->h_ns;
	int64_t pace_ref = deadline, wait_ref = 0;
	uint64_t pace_n = 0, wait_n = 0;
	for (uint64_t n = 0; !L->ended; n++) {
		/* untimed, while the session decides: hold on the period's clock
		   rather than cycle back to back */
		if (!timed && atomic_load_explicit(&L->phase, memory_order_relaxed) == PH_WAIT)
			pace(L, n, &wait_ref, &wait_n);
		int64_t wake = timed ? fs_rt_sleep_until(deadline, L->spin_ns) : fs_rt_now_ns();
		int64_t lat = timed ? wake - deadline : 0;
		cycle(L, n, &rec);
		int64_t done = fs_rt_now_ns();
		int64_t cmp = done - wake;
		deadline += L->h_ns;
		bool overrun = timed && done > deadline;
		bool warm = L->il.state == FS_LIVE_IDLE;
		fs_hist_add(warm ? &L->wlat : &L->lat, lat);
		fs_hist_add(warm ? &L->wcmp : &L->cmp, cmp);
		if (overrun) {
			rec.flags |= FS_REC_F_OVERRUN;
			if (warm)
				L->w_overruns++;
			else
				L->overruns++;
		}
		fs_trip why = fs_ilock_check_timing(&L->il, overrun);
		if (why && fs_ilock_trip(&L->il, why, (long)n)) {
			rec.flags |= FS_REC_F_TRIP;
			L->have_trip_smp = true;
			L->trip_F = rec.F;
			L->trip_a = rec.xdd_m;
		}
		rec.latency_ns = (uint32_t)(lat > UINT32_MAX ? UINT32_MAX : lat);
		rec.compute_ns = (uint32_t)(cmp > UINT32_MAX ? UINT32_MAX : cmp);
		rec.state = (uint8_t)L->il.state;
		rec.trip = (uint8_t)L->il.trip;
		push(L, &rec);
		if (timed && done > deadline + 1000 * L->h_ns)
			deadline = done; /* a stall of 1000 periods: do not race to catch up */
		if (L->o->paced && (n + 1) % FS_LIVE_PACE_BLOCK == 0)
			pace(L, n + 1, &pace_ref, &pace_n);
	}
	return NULL;
}

/* ---------------------------------------------------- the writer's side */

static void keep(const fs_live_rec *rec, void *ud)
{
	live *L = ud;
	if (L->o->monitor)
		fs_monitor_feed(L->o->monitor, rec);
	if (rec->kind == FS_REC_CYCLE && (rec->flags & FS_REC_F_NEW)) {
		/* a cycle without a new sample (a lost datagram) holds the
		   last one, as the computer side does */
		L->k_T = rec->T_true;
		L->k_xm = rec->x_m_true;
		L->k_F = rec->F;
	}
	if (rec->kind != FS_REC_CYCLE || !(rec->flags & FS_REC_F_STEPPED) || L->tr_nomem)
		return;
	fs_trace *tr = &L->tr;
	if (tr->n_samples == tr->capacity) {
		size_t cap = tr->capacity ? 2 * tr->capacity : 65536;
		double *d = realloc(tr->data, cap * N_CH * sizeof *d);
		if (!d) {
			L->tr_nomem = true;
			return;
		}
		tr->data = d;
		tr->capacity = cap;
	}
	double *row = tr->data + tr->n_samples++ * N_CH;
	row[CH_T] = rec->t_s;
	row[CH_TH] = L->k_T;
	row[CH_F] = L->k_F - L->tare_F;
	row[CH_TI] = rec->T_ind;
	row[CH_X0] = rec->x0;
	row[CH_XM] = L->k_xm;
}

/* ----------------------------------------------------------- arming */

static void timing(const fs_hist *h, fs_live_timing *t)
{
	t->p50 = fs_hist_quantile_us(h, 0.5);
	t->p99 = fs_hist_quantile_us(h, 0.99);
	t->p999 = fs_hist_quantile_us(h, 0.999);
	t->max = fs_hist_max_us(h);
}

/* The rig's lock-step flag: its row's, or what the backend says once open. */
static bool rig_lockstep(const live *L)
{
	return L->ops->is_lockstep ? L->ops->is_lockstep(L->rig)
				   : (L->backend->flags & FS_RIG_LOCKSTEP) != 0;
}

/* The margins: the exact sampled loop of this computer, rig model and
 * delay at the burn's masses (sampledloop.h); *ok false with the refusal
 * (cause and remedy) in why. */
static fs_status margins_ok(live *L, fs_live_result *r, bool *ok, char *why,
			    size_t n, fs_error *err)
{
	long d = L->ops->delay_samples(L->rig);
	fs_sampledloop sl;
	fs_status s = fs_sampledloop_arming(L->cfg, L->cfg->path, L->h, d, &sl, ok,
					    why, n, err);
	if (s)
		return s;
	r->margins_delay_s = (double)d * L->h;
	r->margins_checked = true;
	r->margins_stable = sl.stable;
	r->margins_rho = sl.rho;
	r->margins_growth_per_s = sl.growth_per_s;
	return FS_OK;
}

/* The arming checks; false with r->refusal when one fails. */
static bool arm_checks(live *L, fs_live_result *r, fs_error *err, fs_status *st)
{
	const fs_live_spec *l = &L->cfg->live;
	char *why = r->refusal;
	size_t sz = sizeof r->refusal;
	timing(&L->wlat, &r->warm_latency_us);
	timing(&L->wcmp, &r->warm_compute_us);
	if (L->w_fault)
		return snprintf(why, sz, "sensors: the rig reported a fault in the "
				"warm-up (%s); clear it at the rig and arm again",
				L->ops->fault_text(L->rig)), false;
	if (L->w_new == 0 || L->w_stale_max >= l->stale_periods)
		return snprintf(why, sz, "sensors not alive: %ld new samples in %ld "
				"warm-up periods, %ld periods without a new sequence "
				"number (live.stale_periods %ld); check that the rig "
				"is running and sending samples", L->w_new, L->n_warm,
				L->w_stale_max, l->stale_periods), false;
	if (L->w_nonfinite || L->w_range)
		return snprintf(why, sz, "sensors out of range in the warm-up: %ld "
				"non-finite, %ld beyond full scale or the limits (max "
				"|F| %g, |xdd_m| %g); check the sensors and "
				"live.force_range, live.accel_range and the limits",
				L->w_nonfinite, L->w_range, L->w_maxF, L->w_maxa), false;
	double F0 = 0, a0 = 0;
	if (!L->ops->recorded_tare(L->rig, &F0, &a0)) {
		long k = L->w_ntare;
		F0 = L->w_sumF / (double)k;
		a0 = L->w_suma / (double)k;
		if (fabs(F0) > l->tare_max_force || fabs(a0) > l->tare_max_accel)
			return snprintf(why, sz, "tare: offsets F %g, xdd_m %g beyond "
					"live.tare_max_force %g / live.tare_max_accel %g; "
					"unload the stand and zero the sensors, or raise "
					"those limits", F0, a0, l->tare_max_force,
					l->tare_max_accel), false;
	}
	L->tare_F = r->tare_F = F0;
	L->tare_a = r->tare_xdd_m = a0;
	if (!untimed(L) && L->o->check_timing) {
		double used = r->warm_latency_us.p99 + r->warm_compute_us.p99;
		if (L->w_overruns || used >= L->h * 1e6)
			return snprintf(why, sz, "timing: %s (%llu overruns in the "
					"warm-up; p99 latency + compute %.1f us against a "
					"period of %.1f us); try --paced for a demonstration, "
					"--rate N, or a machine with SCHED_FIFO",
					L->w_overruns ? "the warm-up's overruns are the reason"
					: "p99 latency + compute reach the period",
					(unsigned long long)L->w_overruns, used, L->h * 1e6), false;
	}
	if (L->o->check_margins) {
		bool ok = true;
		char text[sizeof r->refusal - 16];
		*st = margins_ok(L, r, &ok, text, sizeof text, err);
		if (*st)
			return snprintf(why, sz, "margins: %.480s", err->msg), false;
		if (!ok)
			return snprintf(why, sz, "margins: %s", text), false;
	}
	return true;
}

/* ------------------------------------------------------------ session */

/* The rate check's servo (act_velocity), at rest at hold. */
static fs_status act_model_make(live *L, const fs_config *cfg, fs_error *err)
{
	L->act_model = cfg->actuator.kind == FS_ACT_SECOND_ORDER;
	if (!L->act_model)
		return FS_OK;
	double w = 2 * 3.14159265358979323846 * cfg->actuator.bandwidth_hz;
	double A[4] = {0, 1, -w * w, -2 * cfg->actuator.zeta * w}, B[2] = {0, w * w};
	L->act_x = cfg->live.hold;
	L->act_v = 0;
	fs_status s = fs_expm_hold(2, 1, A, B, L->h, 0, L->act_P, L->act_G);
	return s ? fs_error_set(err, s, "live: discretisation of the actuator at "
				"h = %g s failed", L->h) : FS_OK;
}

/* live.calibrate's plan and record (calib), made before the loop starts. */
static fs_status cal_make(live *L, const fs_config *cfg, fs_error *err)
{
	calib *k = &L->cal;
	memset(k, 0, sizeof *k);
	if (!cfg->live.calibrate)
		return FS_OK;
	if (cfg->actuator.kind == FS_ACT_SECOND_ORDER)
		return fs_error_set(err, FS_ERR_INPUT, "live.calibrate: the warm-up's "
				    "steps are an ideal actuator's; with actuator.kind "
				    "second_order measure K_om with flightstand identify "
				    "(live.kom) instead");
	k->on = true;
	k->d = L->ops->delay_samples(L->rig);
	k->n_ring = (long)ceil(FS_CAL_RING_S / L->h);
	if (k->n_ring < 8)
		k->n_ring = 8;
	/* the step, the ringing, three cancelling steps up to n_ring apart,
	   twice, and half a ringing's time at hold after them */
	k->n_rec = 5 + 2 * k->d + 6 * k->n_ring + k->n_ring / 2;
	k->n0 = L->n_warm - (k->n_rec - 2);
	if (k->n0 - 2 < FS_CAL_TARE_MIN)
		return fs_error_set(err, FS_ERR_INPUT, "live.calibrate: a warm-up of "
				    "%ld samples is too short for the tare and the step "
				    "(it needs %ld at %g Hz); raise live.warmup to %g s",
				    L->n_warm, k->n_rec + FS_CAL_TARE_MIN, 1 / L->h,
				    ceil((double)(k->n_rec + FS_CAL_TARE_MIN) * L->h * 1e3) / 1e3);
	/* a step well inside the rate limit, so that the cancelling ones are
	   too (they come to about 1.5 of it) */
	k->A = fmin(0.4 * L->il.step_max, 0.02 * cfg->live.stroke);
	k->F = calloc(4 * (size_t)k->n_rec, sizeof(double));
	if (!k->F)
		return fs_error_set(err, FS_ERR_NOMEM, "live: out of memory");
	k->a = k->F + k->n_rec;
	k->xa = k->a + k->n_rec;
	k->u = k->xa + k->n_rec;
	k->at[0] = k->at[1] = k->at[2] = -1;
	k->next = 3; /* none planned yet */
	return FS_OK;
}

/* The calibration's last fit and the computer with it (control thread,
 * the loop holding at hold); false with the refusal when it failed. */
static bool cal_finish(live *L, fs_live_result *r)
{
	calib *k = &L->cal;
	if (!k->on)
		return true;
	r->kom_before = L->cfg_copy.live.kom > 0 ? L->cfg_copy.live.kom
						 : L->cfg_copy.model.kom;
	if (!k->fail && (!k->done1 || k->next < 3))
		k->fail = "the warm-up ended before the cancelling steps";
	if (!k->fail && fs_identify_kom(k->F, k->a, k->xa, k->j, L->h, &k->kom,
					&k->kom_ci, NULL))
		k->fail = "the force did not answer the steps (no K_om)";
	if (!k->fail && !(k->kom > 0))
		k->fail = "the fitted K_om is not positive";
	if (k->fail)
		return snprintf(r->refusal, sizeof r->refusal, "calibration "
				"(live.calibrate): %s", k->fail), false;
	r->calibrated = true;
	r->kom_calibrated = k->kom;
	r->kom_calibrated_ci = k->kom_ci;
	/* the computer (and the arming check's rig model) with it: its motor
	   model, and the analog's link, designed for the strut it compensates
	   (eq. 7.7: K_aO from the motor link and K_om) */
	fs_model m = L->cfg_copy.model;
	m.strut_k = k->kom;
	fs_computer *c = NULL;
	fs_error e;
	fs_status st = fs_model_finish(&m, &e);
	if (!st) {
		L->cfg_copy.model = m;
		L->cfg_copy.live.kom = k->kom;
		st = fs_computer_create(L->cfg, L->h, &c, &e);
	}
	if (st ||
	    fs_computer_set_delay(c, fs_computer_delay(L->comp))) {
		fs_computer_free(&c);
		return snprintf(r->refusal, sizeof r->refusal, "calibration "
				"(live.calibrate): the computer with K_om %g: %.400s",
				k->kom, e.msg), false;
	}
	fs_computer_free(&L->comp);
	L->comp = c;
	return true;
}

static fs_status setup(live *L, const fs_config *cfg, const fs_live_opts *o,
		       fs_live_result *r, fs_error *err)
{
	fs_rig_params p = {o->rig_cfg ? o->rig_cfg : cfg, 0, L->spec.arg, o->faults,
			   o->free_run || o->paced};
	double rate = o->rate_hz > 0 ? o->rate_hz : cfg->live.rate_hz;
	p.period_s = 1.0 / rate;
	long ncpu = sysconf(_SC_NPROCESSORS_CONF); /* live.cpu is this machine's */
	if (ncpu > 0 && cfg->live.cpu >= ncpu) {
		fs_error_at(err, FS_ERR_INPUT, "live.cpu", 0, 0, "live.cpu: this machine "
			    "has CPUs 0 to %ld (got %ld); give one of them, or -1 for "
			    "any", ncpu - 1, (long)cfg->live.cpu);
		return fs_config_place_error(cfg, FS_ERR_INPUT, err);
	}
	fs_status s = L->ops->open(&L->rig, &p, err);
	if (s)
		return s;
	if ((o->free_run || o->paced) && !rig_lockstep(L))
		return fs_error_set(err, FS_ERR_INPUT, "%s: only for a rig that runs "
				    "in lockstep (sim, replay, udp to `flightstand rig "
				    "--lockstep`)", o->free_run ? "--free-run" : "--paced");
	double native = L->ops->native_period(L->rig);
	if (native > 0 && !(o->rate_hz > 0))
		rate = 1.0 / native;
	else if (native > 0 && fabs(native * o->rate_hz - 1) > 1e-6)
		return fs_error_set(err, FS_ERR_INPUT, "--rate %g: the recording "
				    "runs at %g Hz; replay it at its own rate (drop "
				    "--rate)", o->rate_hz, 1.0 / native);
	L->h = 1.0 / rate;
	L->h_ns = (int64_t)llround(L->h * 1e9);
	L->spin_ns = (int64_t)llround(cfg->live.spin_us * 1e3);
	double dur = o->duration_s > 0 ? o->duration_s
		     : cfg->live.duration_s > 0 ? cfg->live.duration_s : cfg->run.duration_s;
	L->n_fire = (long)llround(dur * rate) + 1; /* samples t = 0 ... dur */
	L->n_warm = (long)ceil(cfg->live.warmup_s * rate);
	if (L->n_warm < 8)
		L->n_warm = 8;
	r->rate_hz = rate;
	r->period_s = L->h;
	r->duration_s = dur;
	if ((s = fs_computer_create(cfg, L->h, &L->comp, err)))
		return s;
	if (fs_computer_set_delay(L->comp, L->ops->delay_samples(L->rig)))
		return fs_error_set(err, FS_ERR_INPUT, "live: the rig's transport "
				    "delay of %ld samples is beyond the computer's %d",
				    L->ops->delay_samples(L->rig), FS_COMPUTER_MAX_DELAY);
	if ((s = fs_ring_create(sizeof(fs_live_rec), (size_t)cfg->live.ring_samples,
				&L->ring, err)))
		return s;
	fs_ilock_init(&L->il, &cfg->live, L->h);
	L->last_cmd = cfg->live.hold;
	if ((s = act_model_make(L, cfg, err)) || (s = cal_make(L, cfg, err)))
		return s;
	if (o->monitor)
		fs_monitor_begin(o->monitor, L->h, L->il.hold);
	atomic_init(&L->phase, PH_WARM);
	return L->ops->start(L->rig, err);
}

static void teardown(live *L)
{
	if (L->rig)
		L->ops->close(L->rig);
	L->rig = NULL;
	fs_computer_free(&L->comp);
	free(L->cal.F);
	L->cal.F = NULL;
	fs_ring_free(&L->ring);
	free(L->tr.data);
	L->tr.data = NULL;
}

static void info_fill(const live *L, const fs_config *cfg, fs_log_info *in)
{
	memset(in, 0, sizeof *in);
	memcpy(in->magic, "FSLIVE1", 8);
	in->version = FS_LOG_VERSION;
	in->rec_size = sizeof(fs_live_rec);
	in->rate_hz = 1.0 / L->h;
	in->period_s = L->h;
	snprintf(in->preset, sizeof in->preset, "%.255s", cfg->path);
	snprintf(in->backend, sizeof in->backend, "%s", L->backend->name);
	in->stroke = L->il.stroke;
	in->rate_limit = L->il.rate_limit;
	in->hold = L->il.hold;
	in->force_max = L->il.force_max;
}

static void results(live *L, fs_live_result *r)
{
	r->state = L->il.state;
	r->trip = L->il.trip;
	r->trip_cycle = L->il.trip_cycle;
	r->trips = L->il.trip != FS_TRIP_NONE;
	r->trip_t_s = r->trips ? ((double)r->trip_cycle - (double)L->ign_cycle) * L->h : NAN;
	r->trip_F = L->trip_F;
	r->trip_xdd_m = L->trip_a;
	r->cycles = L->cycles;
	r->firing_samples = (uint64_t)L->fired;
	r->lost_samples = L->lost;
	r->overruns = L->overruns;
	fs_hist all = L->lat;
	timing(&all, &r->latency_us);
	timing(&L->cmp, &r->compute_us);
	r->max_cmd_step = L->max_step;
	r->max_act_speed = L->act_model ? L->act_vmax : NAN;
}

static void summarise(live *L, fs_live_result *r)
{
	if (L->tr.n_samples == 0 || L->tr_nomem)
		return;
	L->tr.n_ch = N_CH;
	double peak = 0;
	fs_thrust *th = NULL;
	/* a rig that fires the preset's own curve (rig.h): its peak is known */
	bool known = L->backend->flags & FS_RIG_RUNS_CURVE;
	if (known && !fs_thrust_create(&L->cfg->thrust, &th, NULL))
		peak = fs_thrust_peak(th);
	fs_thrust_free(&th);
	for (size_t i = 0; peak == 0 && i < L->tr.n_samples; i++)
		peak = fmax(peak, L->tr.data[i * N_CH + CH_TH]);
	const int ch[5] = {CH_X0, CH_XM, CH_F, CH_TH, CH_TI};
	fs_trace_summary(&L->tr, ch, L->h, peak, &r->summary);
	r->have_summary = true;
	/* the protocol's NaN thrust is "not known": the T_ind error is then
	   not measured, never a number made of the samples that had one */
	r->T_measured = true;
	for (size_t i = 0; r->T_measured && i < L->tr.n_samples; i++)
		r->T_measured = isfinite(L->tr.data[i * N_CH + CH_TH]);
	if (!r->T_measured)
		r->summary.T_ind_err_max = r->summary.T_ind_err_rel = NAN;
}

static void stage(live *L, fs_monitor_stage st)
{
	atomic_store(&L->stage, (int)st);
	if (L->o->monitor)
		fs_monitor_set_stage(L->o->monitor, st);
}

/* Wakes the control thread (and fs_live_wait) to look again. */
static void wake(live *L)
{
	pthread_mutex_lock(&L->mu);
	pthread_cond_broadcast(&L->cv);
	pthread_mutex_unlock(&L->mu);
}

/* The writer's tick (livelog.h): an untimed loop waiting for ring room,
 * and what only atomics carry (the loop's phase, a signal handler's
 * abort) relayed to the control thread's condition variable. */
static void tick(void *ud)
{
	live *L = ud;
	atomic_thread_fence(memory_order_seq_cst); /* the drain before the look */
	if (atomic_exchange(&L->space_wanted, 0))
		sem_post(&L->space);
	int ph = atomic_load(&L->phase);
	bool ab = atomic_load(&L->abort_req);
	if (ph == L->seen_phase && ab == L->seen_abort)
		return;
	L->seen_phase = ph;
	L->seen_abort = ab;
	wake(L);
}

typedef bool (*until_fn)(live *L);

/* The control thread: waits on the condition variable until done(L). */
static void wait_until(live *L, until_fn done)
{
	pthread_mutex_lock(&L->mu);
	while (!done(L))
		pthread_cond_wait(&L->cv, &L->mu);
	pthread_mutex_unlock(&L->mu);
}

static bool aborted(live *L) { return atomic_load(&L->abort_req); }
static bool warm_over(live *L)
{
	return aborted(L) || atomic_load(&L->phase) != PH_WARM;
}
static bool arm_asked(live *L) { return aborted(L) || atomic_load(&L->arm_req); }
static bool fire_asked(live *L) { return aborted(L) || atomic_load(&L->fire_req); }

/* Armed: holds (the loop cycling at hold) until the operator fires
 * (true) or aborts (false, r->refusal says so); at once when the fire
 * was asked for before. */
static bool wait_fire(live *L, fs_live_result *r)
{
	if (!atomic_load(&L->fire_req))
		stage(L, FS_MON_READY);
	wait_until(L, fire_asked);
	if (aborted(L))
		return snprintf(r->refusal, sizeof r->refusal, "disarmed by the "
				"operator before firing (the arming checks had "
				"passed)"), false;
	return true;
}

/* After the loop: the log's end, the summary, the rig's report. */
static fs_status close_session(live *L, fs_live_result *r, fs_error *err)
{
	stage(L, FS_MON_CLOSING);
	results(L, r);
	fs_log_end end = {0};
	end.cycles = L->cycles;
	end.firing_samples = r->firing_samples;
	end.lost_samples = r->lost_samples;
	end.overruns = r->overruns;
	end.trips = (uint32_t)r->trips;
	end.final_state = r->state;
	end.trip = r->trip;
	end.sched_fifo = r->rt.fifo;
	end.trip_t_s = r->trip_t_s;
	end.lat_p50_us = r->latency_us.p50;
	end.lat_p99_us = r->latency_us.p99;
	end.lat_p999_us = r->latency_us.p999;
	end.lat_max_us = r->latency_us.max;
	end.cmp_p50_us = r->compute_us.p50;
	end.cmp_p99_us = r->compute_us.p99;
	end.cmp_p999_us = r->compute_us.p999;
	end.cmp_max_us = r->compute_us.max;
	if (L->w)
		r->log_bytes = fs_log_writer_bytes(L->w);
	fs_status s = fs_log_writer_finish(&L->w, &end, err);
	if (L->o->monitor)
		fs_monitor_flush(L->o->monitor); /* the writer is joined: ours now */
	summarise(L, r);
	L->ops->stop(L->rig, NULL);
	if (L->ops->report)
		L->ops->report(L->rig, r->rig_report, sizeof r->rig_report);
	return s;
}

/* The session, on its control thread: set-up, warm-up, arming, the
 * firing, closing. */
static fs_status session(live *L, fs_live_result *r, fs_error *err)
{
	const fs_live_opts *o = L->o;
	fs_status s = setup(L, L->cfg, o, r, err);
	fs_log_info info;
	if (!s) {
		info_fill(L, L->cfg, &info);
		s = fs_log_writer_start_config(o->log_path, L->ring, &info, L->config_text,
					       keep, tick, L, &L->w, err);
	}
	const fs_live_spec *l = &L->cfg->live;
	fs_rt_request req = {o->fifo, (int)l->priority, (int)l->cpu, true};
	if (!s)
		s = fs_rt_thread_start(&L->loop, rt_main, L, &req, &r->rt, err);
	if (s) {
		fs_log_writer_finish(&L->w, NULL, NULL);
		return s;
	}
	if (o->monitor)
		fs_monitor_set_note(o->monitor, r->rt.fifo, r->rt.note);
	stage(L, FS_MON_WARMUP);
	wait_until(L, warm_over);
	wait_until(L, arm_asked);
	stage(L, FS_MON_CHECKS);
	fs_status arm_st = FS_OK;
	fs_error arm_err;
	fs_error_clear(&arm_err);
	if (aborted(L)) {
		snprintf(r->refusal, sizeof r->refusal, "aborted by the operator before arming");
		atomic_store(&L->phase, PH_STOP);
	} else if (cal_finish(L, r) && arm_checks(L, r, &arm_err, &arm_st) &&
		   wait_fire(L, r)) {
		r->armed = true;
		stage(L, FS_MON_FIRING);
		atomic_store_explicit(&L->phase, PH_GO, memory_order_release);
	} else {
		atomic_store(&L->phase, PH_STOP);
	}
	pthread_join(L->loop, NULL);
	s = close_session(L, r, err);
	if (!s && arm_st)
		s = fs_error_set(err, arm_st, "%s", arm_err.msg);
	return s;
}

static void *control_main(void *arg)
{
	live *L = arg;
	fs_status s = session(L, &L->res, &L->err);
	teardown(L);
	pthread_mutex_lock(&L->mu);
	L->status = s;
	L->done = true;
	stage(L, FS_MON_ENDED);
	pthread_cond_broadcast(&L->cv);
	pthread_mutex_unlock(&L->mu);
	return NULL;
}

/* ------------------------------------------------------------- handle */

/* The bounds of live.h on what the options and the preset ask for, and no
 * log over an input: the preset, or the rig's file (a replay's recording). */
static fs_status check_bounds(const fs_config *cfg, const fs_live_opts *o,
			      const fs_rig_spec *spec, fs_error *err)
{
	if (o->rate_hz != 0 && !(o->rate_hz >= FS_LIVE_RATE_MIN && o->rate_hz <= FS_LIVE_RATE_MAX))
		return fs_error_set(err, FS_ERR_INPUT, "--rate %g: expected a rate in "
				    "[%g, %g] Hz", o->rate_hz, FS_LIVE_RATE_MIN, FS_LIVE_RATE_MAX);
	if (o->duration_s != 0 && !(o->duration_s > 0 && o->duration_s <= FS_LIVE_DURATION_MAX))
		return fs_error_set(err, FS_ERR_INPUT, "--duration %g: expected a "
				    "firing length in (0, %g] s", o->duration_s,
				    FS_LIVE_DURATION_MAX);
	const fs_live_spec *l = &cfg->live;
	const char *what = o->duration_s > 0 ? NULL : l->duration_s > 0 ? "live.duration"
			   : "run.duration";
	double dur = o->duration_s > 0 ? o->duration_s : l->duration_s > 0
		     ? l->duration_s : cfg->run.duration_s;
	if (what && !(dur > 0 && dur <= FS_LIVE_DURATION_MAX))
		return fs_error_set(err, FS_ERR_INPUT, "%s: %s = %g s: a live firing "
				    "is in (0, %g] s (give --duration)", cfg->path, what,
				    dur, FS_LIVE_DURATION_MAX);
	if (!(l->rate_hz >= FS_LIVE_RATE_MIN && l->rate_hz <= FS_LIVE_RATE_MAX))
		return fs_error_set(err, FS_ERR_INPUT, "%s: live.rate = %g Hz: expected "
				    "[%g, %g]", cfg->path, l->rate_hz, FS_LIVE_RATE_MIN,
				    FS_LIVE_RATE_MAX);
	if (!(l->warmup_s >= 0 && l->warmup_s <= FS_LIVE_WARMUP_MAX))
		return fs_error_set(err, FS_ERR_INPUT, "%s: live.warmup = %g s: expected "
				    "[0, %g]", cfg->path, l->warmup_s, FS_LIVE_WARMUP_MAX);
	if (o->log_path && fs_file_same(o->log_path, cfg->path))
		return fs_error_set(err, FS_ERR_INPUT, "--log %s: that is the preset; "
				    "write the log to another file", o->log_path);
	if (o->log_path && spec->arg[0] && fs_file_same(o->log_path, spec->arg))
		return fs_error_set(err, FS_ERR_INPUT, "--log %s: that is the rig's file "
				    "(%s); write the log to another file", o->log_path,
				    spec->arg);
	return FS_OK;
}

/* What ran, for the log's config block (docs/live.md, "What ran"): the
 * program, the preset's path, its overrides as given, the options that
 * stand in for preset fields, then the resolved preset (fs_preset_save's
 * YAML with the options applied: --rate as live.rate, --duration as
 * live.duration) after a "--- preset" line, with its SHA-256. */
static fs_status make_config(const fs_config *cfg, const fs_live_opts *o, char **out,
			     fs_error *err)
{
	*out = NULL;
	fs_config *c = malloc(sizeof *c);
	char *yaml = NULL, *text = NULL;
	size_t yn = 0, tn = 0;
	FILE *fp = c ? open_memstream(&yaml, &yn) : NULL;
	if (!fp) {
		free(c);
		return fs_error_set(err, FS_ERR_NOMEM, "live: out of memory");
	}
	*c = *cfg;
	if (o->rate_hz > 0)
		c->live.rate_hz = o->rate_hz;
	if (o->duration_s > 0)
		c->live.duration_s = o->duration_s;
	fs_status s = fs_preset_write_stream(c, fp, err);
	bool bad = ferror(fp);
	free(c);
	if (fclose(fp) != 0 || bad)
		s = s ? s : fs_error_set(err, FS_ERR_NOMEM, "live: out of memory");
	if (s) {
		free(yaml);
		return s;
	}
	char sha[65];
	fs_sha256_hex(yaml, yn, sha);
	fp = open_memstream(&text, &tn);
	if (!fp) {
		free(yaml);
		return fs_error_set(err, FS_ERR_NOMEM, "live: out of memory");
	}
	fprintf(fp, "program: %s\npreset_path: %s\n", o->program ? o->program : "",
		cfg->path);
	for (int i = 0; i < o->n_overrides; i++)
		fprintf(fp, "override: %s\n", o->overrides[i]);
	if (o->rate_hz > 0)
		fprintf(fp, "option: --rate %.17g\n", o->rate_hz);
	if (o->duration_s > 0)
		fprintf(fp, "option: --duration %.17g\n", o->duration_s);
	fs_log_put_identified(fp, cfg);
	fprintf(fp, "backend: %s\npreset_sha256: %s\n--- preset\n", o->rig ? o->rig : "sim",
		sha);
	fwrite(yaml, 1, yn, fp);
	bad = ferror(fp);
	free(yaml);
	if (fclose(fp) != 0 || bad) {
		free(text);
		return fs_error_set(err, FS_ERR_NOMEM, "live: out of memory");
	}
	*out = text;
	return FS_OK;
}

fs_status fs_live_create(const fs_config *cfg, const fs_live_opts *o, fs_live **out,
			 fs_error *err)
{
	*out = NULL;
	fs_rig_spec spec;
	fs_status s = fs_rig_from_spec(o->rig ? o->rig : "sim", &spec, err);
	if (s)
		return s;
	if ((s = check_bounds(cfg, o, &spec, err)))
		return s;
	live *L = calloc(1, sizeof *L);
	if (!L || (o->log_path && !(L->log_path = strdup(o->log_path)))) {
		free(L);
		return fs_error_set(err, FS_ERR_NOMEM, "live: out of memory");
	}
	if (o->log_path && (s = make_config(cfg, o, &L->config_text, err))) {
		free(L->log_path);
		free(L);
		return s;
	}
	L->cfg_copy = *cfg;
	L->opts = *o;
	if (o->rig_cfg) {
		L->rig_copy = *o->rig_cfg;
		L->opts.rig_cfg = &L->rig_copy;
	}
	L->opts.log_path = L->log_path;
	L->opts.program = NULL; /* in config_text; not kept */
	L->opts.overrides = NULL;
	L->opts.n_overrides = 0;
	L->spec = spec;
	L->opts.rig = NULL; /* the resolved spec is L->spec */
	L->cfg = &L->cfg_copy;
	L->o = &L->opts;
	L->backend = spec.backend;
	L->ops = spec.backend->ops;
	memset(&L->res, 0, sizeof L->res);
	L->res.trip_cycle = -1;
	atomic_init(&L->phase, PH_WARM);
	L->seen_phase = PH_WARM;
	atomic_init(&L->abort_req, false);
	atomic_init(&L->abort_why, FS_TRIP_ABORT);
	atomic_init(&L->arm_req, false);
	atomic_init(&L->fire_req, false);
	atomic_init(&L->space_wanted, 0);
	atomic_init(&L->stage, FS_MON_IDLE);
	sem_init(&L->space, 0, 0);
	pthread_mutex_init(&L->mu, NULL);
	pthread_cond_init(&L->cv, NULL);
	*out = L;
	return FS_OK;
}

fs_status fs_live_start(fs_live *L, fs_error *err)
{
	if (L->started)
		return fs_error_set(err, FS_ERR_INPUT, "live: the session was started already");
	stage(L, FS_MON_OPENING);
	int rc = pthread_create(&L->control, NULL, control_main, L);
	if (rc) {
		stage(L, FS_MON_ENDED);
		return fs_error_set(err, FS_ERR_IO, "live: cannot start the session's "
				    "thread: %s", strerror(rc));
	}
	L->started = true;
	return FS_OK;
}

void fs_live_arm(fs_live *L)
{
	atomic_store(&L->arm_req, true);
	wake(L);
}

void fs_live_fire(fs_live *L)
{
	atomic_store(&L->fire_req, true);
	wake(L);
}

void fs_live_abort(fs_live *L)
{
	fs_live_abort_as(L, FS_TRIP_ABORT);
}

void fs_live_abort_as(fs_live *L, fs_trip why)
{
	if (why != FS_TRIP_ABORT_TUI)
		why = FS_TRIP_ABORT;
	/* the reason before the request: the loop reads it after it */
	atomic_store(&L->abort_why, (int)why);
	atomic_store(&L->abort_req, true); /* the writer's tick relays it */
}

fs_monitor_stage fs_live_get_stage(const fs_live *L)
{
	return (fs_monitor_stage)atomic_load(&((live *)L)->stage);
}

static bool ended(live *L) { return L->done; }

fs_status fs_live_wait(fs_live *L, fs_error *err)
{
	if (!L->started)
		return fs_error_set(err, FS_ERR_INPUT, "live: the session was not started");
	if (!L->waited) {
		wait_until(L, ended);
		pthread_join(L->control, NULL);
		L->waited = true;
	}
	if (L->status && err)
		*err = L->err;
	return L->status;
}

const fs_live_result *fs_live_get_result(const fs_live *L) { return &L->res; }

void fs_live_free(fs_live **p)
{
	live *L = *p;
	if (!L)
		return;
	if (L->started && !L->waited) {
		fs_live_abort(L);
		wake(L);
		fs_live_wait(L, NULL);
	}
	sem_destroy(&L->space);
	pthread_cond_destroy(&L->cv);
	pthread_mutex_destroy(&L->mu);
	free(L->log_path);
	free(L->config_text);
	free(L);
	*p = NULL;
}

fs_status fs_live_run(const fs_config *cfg, const fs_live_opts *o,
		      fs_live_result *r, fs_error *err)
{
	memset(r, 0, sizeof *r);
	r->trip_cycle = -1;
	fs_live *L = NULL;
	fs_status s = fs_live_create(cfg, o, &L, err);
	if (!s)
		s = fs_live_start(L, err);
	if (!s) {
		fs_live_arm(L);
		fs_live_fire(L);
		s = fs_live_wait(L, err);
		*r = *fs_live_get_result(L);
	}
	fs_live_free(&L);
	return s;
}
