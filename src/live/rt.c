/*
 * rt.c - clock, deadline sleep, loop thread and histograms (rt.h).
 */
#define _GNU_SOURCE /* pthread_attr_setaffinity_np, CPU_SET */
#include "live/rt.h"

#include <errno.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

int64_t fs_rt_now_ns(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

int64_t fs_rt_sleep_until(int64_t deadline_ns, int64_t spin_ns)
{
	int64_t target = deadline_ns - (spin_ns > 0 ? spin_ns : 0);
	struct timespec ts = {(time_t)(target / 1000000000), (long)(target % 1000000000)};
	while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
		;
	int64_t now = fs_rt_now_ns();
	while (spin_ns > 0 && now < deadline_ns)
		now = fs_rt_now_ns();
	return now;
}

void fs_hist_clear(fs_hist *h) { memset(h, 0, sizeof *h); }

void fs_hist_add(fs_hist *h, int64_t ns)
{
	if (ns < 0)
		ns = 0;
	size_t b;
	if (ns < FS_HIST_FINE * 10)
		b = (size_t)(ns / 10);
	else if (ns < 10000000)
		b = FS_HIST_FINE + (size_t)((ns - FS_HIST_FINE * 10) / 1000);
	else
		b = FS_HIST_BINS - 1;
	h->bin[b]++;
	h->n++;
	if (ns > h->max_ns)
		h->max_ns = ns;
}

static double bin_upper_us(size_t b)
{
	if (b < FS_HIST_FINE)
		return (double)(b + 1) * 0.01;
	return 100.0 + (double)(b - FS_HIST_FINE + 1);
}

double fs_hist_quantile_us(const fs_hist *h, double q)
{
	if (h->n == 0)
		return NAN;
	uint64_t want = (uint64_t)ceil(q * (double)h->n);
	if (want < 1)
		want = 1;
	uint64_t acc = 0;
	for (size_t b = 0; b < FS_HIST_BINS; b++) {
		acc += h->bin[b];
		if (acc >= want) {
			double up = b == FS_HIST_BINS - 1 ? INFINITY : bin_upper_us(b);
			return fmin(up, h->max_ns / 1e3);
		}
	}
	return h->max_ns / 1e3;
}

double fs_hist_max_us(const fs_hist *h) { return h->n ? h->max_ns / 1e3 : NAN; }

void fs_rt_prefault_stack(void)
{
	volatile unsigned char buf[64 * 1024];
	for (size_t i = 0; i < sizeof buf; i += 4096)
		buf[i] = 0;
}

static void note_add(fs_rt_info *info, const char *fmt, const char *what, int e)
{
	size_t l = strlen(info->note);
	snprintf(info->note + l, sizeof info->note - l, fmt, l ? "; " : "", what,
		 strerror(e));
}

fs_status fs_rt_thread_start(pthread_t *th, void *(*fn)(void *), void *arg,
			     const fs_rt_request *req, fs_rt_info *info,
			     fs_error *err)
{
	memset(info, 0, sizeof *info);
#if defined(__SANITIZE_ADDRESS__)
	/* AddressSanitizer maps terabytes of shadow memory: locking it all
	   would fail or exhaust the machine */
	if (req->lock_mem)
		snprintf(info->note, sizeof info->note, "memory not locked (an "
			 "AddressSanitizer build: its shadow memory cannot be locked)");
	if (0) {
#else
	if (req->lock_mem) {
#endif
		if (mlockall(MCL_CURRENT) == 0)
			info->mem_locked = true;
		else
			note_add(info, "%s%s not locked (%s: raise ulimit -l or run with "
				 "CAP_IPC_LOCK)", "memory", errno);
	}
	pthread_attr_t at;
	pthread_attr_init(&at);
	if (req->cpu >= 0) {
		cpu_set_t set;
		CPU_ZERO(&set);
		CPU_SET(req->cpu, &set);
		pthread_attr_setaffinity_np(&at, sizeof set, &set);
	}
	int rc = EPERM;
	if (req->fifo) {
		struct sched_param sp = {.sched_priority = req->priority};
		pthread_attr_setinheritsched(&at, PTHREAD_EXPLICIT_SCHED);
		pthread_attr_setschedpolicy(&at, SCHED_FIFO);
		pthread_attr_setschedparam(&at, &sp);
		rc = pthread_create(th, &at, fn, arg);
		if (rc == 0)
			info->fifo = true;
		else
			note_add(info, "%s%s refused (%s): running on a normal thread; "
				 "run as root or with CAP_SYS_NICE and an rtprio limit",
				 "SCHED_FIFO", rc);
	}
	if (rc) {
		pthread_attr_setinheritsched(&at, PTHREAD_INHERIT_SCHED);
		rc = pthread_create(th, &at, fn, arg);
	}
	if (rc && req->cpu >= 0) {
		note_add(info, "%s%s refused (%s): not pinned", "CPU affinity", rc);
		pthread_attr_destroy(&at);
		pthread_attr_init(&at);
		rc = pthread_create(th, &at, fn, arg);
	} else if (!rc && req->cpu >= 0) {
		info->pinned = true;
	}
	pthread_attr_destroy(&at);
	if (rc)
		return fs_error_set(err, FS_ERR_IO, "cannot start the loop thread: %s",
				    strerror(rc));
	return FS_OK;
}
