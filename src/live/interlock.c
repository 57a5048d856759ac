/*
 * interlock.c - states and interlocks of the live loop (interlock.h).
 */
#include "live/interlock.h"

#include <math.h>
#include <string.h>

static const char *const trip_names[] = {
#define FS_TRIP_NAME(e, name, text) name,
	FS_TRIP_LIST(FS_TRIP_NAME)
#undef FS_TRIP_NAME
};
static const char *const trip_texts[] = {
#define FS_TRIP_TEXT(e, name, text) text,
	FS_TRIP_LIST(FS_TRIP_TEXT)
#undef FS_TRIP_TEXT
};
static const char *const state_names[] = {
#define FS_STATE_NAME(e, name) name,
	FS_LIVE_STATE_LIST(FS_STATE_NAME)
#undef FS_STATE_NAME
};

const char *fs_trip_name(fs_trip t)
{
	return (unsigned)t < FS_TRIP_COUNT ? trip_names[t] : "?";
}

const char *fs_trip_text(fs_trip t)
{
	return (unsigned)t < FS_TRIP_COUNT ? trip_texts[t] : "?";
}

int fs_trip_parse(const char *name)
{
	for (int i = 0; i < FS_TRIP_COUNT; i++)
		if (strcmp(name, trip_names[i]) == 0)
			return i;
	return -1;
}

const char *fs_live_state_name(fs_live_state s)
{
	return (unsigned)s < FS_LIVE_STATE_COUNT ? state_names[s] : "?";
}

void fs_ilock_init(fs_ilock *il, const fs_live_spec *l, double period_s)
{
	memset(il, 0, sizeof *il);
	il->stroke = l->stroke;
	il->rate_limit = l->rate_limit;
	il->hold = l->hold;
	il->force_max = fmin(l->force_limit, l->load_cell_rating);
	il->accel_max = l->accel_limit;
	il->stale_periods = l->stale_periods;
	il->overrun_limit = l->overrun_limit;
	il->overrun_policy = l->overrun_policy;
	il->step_max = l->rate_limit * period_s;
	/* a hair under the limit, so that rounding of cmd - step never
	   makes a ramp step exceed rate_limit * period */
	il->ramp_step = il->step_max * (1 - 1e-9);
	il->state = FS_LIVE_IDLE;
	il->trip = FS_TRIP_NONE;
	il->trip_cycle = -1;
	il->cmd = l->hold;
}

fs_trip fs_ilock_check_input(fs_ilock *il, fs_rig_read rr,
			     const fs_rig_sample *smp, double F, double a,
			     bool *fresh)
{
	*fresh = false;
	if (rr == FS_RIG_FAULT)
		return FS_TRIP_RIG_FAULT;
	if (rr == FS_RIG_NEW && (!il->have_seq || smp->seq != il->last_seq)) {
		il->have_seq = true;
		il->last_seq = smp->seq;
		il->stale_run = 0;
		*fresh = true;
	} else if (++il->stale_run >= il->stale_periods) {
		return FS_TRIP_STALE;
	}
	if (!*fresh)
		return FS_TRIP_NONE;
	if (!isfinite(F) || !isfinite(a))
		return FS_TRIP_NONFINITE;
	if ((smp->flags & (FS_RIG_F_F_CLIPPED | FS_RIG_F_A_CLIPPED)) ||
	    fabs(a) > il->accel_max)
		return FS_TRIP_RANGE;
	if (fabs(F) > il->force_max)
		return FS_TRIP_FORCE;
	return FS_TRIP_NONE;
}

fs_trip fs_ilock_check_command(const fs_ilock *il, double x0)
{
	double cmd = il->hold + x0;
	if (!isfinite(cmd) || fabs(cmd) > il->stroke)
		return FS_TRIP_STROKE;
	if (fabs(cmd - il->cmd) > il->step_max)
		return FS_TRIP_RATE;
	return FS_TRIP_NONE;
}

fs_trip fs_ilock_check_timing(fs_ilock *il, bool overrun)
{
	il->overrun_run = overrun ? il->overrun_run + 1 : 0;
	if (il->overrun_policy == FS_OVERRUN_TRIP &&
	    il->overrun_run >= il->overrun_limit)
		return FS_TRIP_OVERRUN;
	return FS_TRIP_NONE;
}

bool fs_ilock_trip(fs_ilock *il, fs_trip why, long cycle)
{
	if (why == FS_TRIP_NONE ||
	    (il->state != FS_LIVE_ARMED && il->state != FS_LIVE_FIRING))
		return false;
	il->state = FS_LIVE_TRIPPED;
	il->trip = why;
	il->trip_cycle = cycle;
	return true;
}

double fs_ilock_command(fs_ilock *il, double x0)
{
	if (il->state == FS_LIVE_FIRING) {
		il->cmd = il->hold + x0;
		return il->cmd;
	}
	double d = il->hold - il->cmd;
	if (fabs(d) <= il->ramp_step) {
		il->cmd = il->hold;
		if (il->state == FS_LIVE_TRIPPED)
			il->state = FS_LIVE_SAFE;
	} else {
		il->cmd += d > 0 ? il->ramp_step : -il->ramp_step;
	}
	return il->cmd;
}
