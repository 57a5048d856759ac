/*
 * rig_const.c - a throwaway rig backend made by docs/hacking.md's recipe
 * ("Adding a rig backend") in a scratch copy of the tree by
 * tests/cli/test_recipe_rig.sh: "const:F" reads a constant strut force F
 * and no motor acceleration, one new sample per read (lock-step), and
 * takes commands without moving anything.
 */
#include "live/rig.h"

#include <stdlib.h>

typedef struct {
	double F;
	uint64_t seq;
	double t, h;
} rig_const;

fs_status fs_rig_const_parse(const char *arg, fs_error *err)
{
	char *end;
	double F = strtod(arg, &end);
	if (!*arg || *end || F != F)
		return fs_error_set(err, FS_ERR_INPUT, "rig backend const:%s: expected "
				    "a force, e.g. const:0", arg);
	return FS_OK;
}

static fs_status c_open(void **self, const fs_rig_params *p, fs_error *err)
{
	rig_const *c = calloc(1, sizeof *c);
	if (!c)
		return fs_error_set(err, FS_ERR_NOMEM, "const rig: out of memory");
	c->F = strtod(p->path, NULL);
	c->h = p->period_s;
	*self = c;
	return FS_OK;
}

static fs_status c_start(void *self, fs_error *err)
{
	(void)err;
	rig_const *c = self;
	c->seq = 0;
	c->t = 0;
	return FS_OK;
}

static fs_rig_read c_read(void *self, fs_rig_sample *out)
{
	rig_const *c = self;
	out->seq = ++c->seq;
	out->t_rig_s = c->t;
	c->t += c->h;
	out->F = c->F;
	out->xdd_m = 0;
	out->T_true = 0;
	out->x_m_true = 0;
	out->flags = 0;
	return FS_RIG_NEW;
}

static bool c_write(void *self, double x0) { (void)self; (void)x0; return true; }
static fs_status c_stop(void *self, fs_error *err) { (void)self; (void)err; return FS_OK; }
static void c_close(void *self) { free(self); }
static const char *c_fault(void *self) { (void)self; return "no fault"; }
static double c_period(void *self) { (void)self; return 0; }
static long c_delay(void *self) { (void)self; return 0; }
static void c_ignite(void *self) { (void)self; }
static bool c_tare(void *self, double *F0, double *a0)
{
	(void)self;
	(void)F0;
	(void)a0;
	return false;
}

const fs_rig_ops fs_rig_const_ops = {
	.version = FS_RIG_OPS_VERSION,
	.open = c_open,
	.start = c_start,
	.read = c_read,
	.write = c_write,
	.stop = c_stop,
	.close = c_close,
	.fault_text = c_fault,
	.native_period = c_period,
	.delay_samples = c_delay,
	.ignite = c_ignite,
	.recorded_tare = c_tare,
};
