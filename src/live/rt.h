/*
 * rt.h - real-time plumbing of the live loop: the monotonic clock, sleeping
 * to an absolute deadline (clock_nanosleep on CLOCK_MONOTONIC, with an
 * optional busy-wait for the last stretch), a thread with SCHED_FIFO when
 * the process may have it (a normal thread and a note saying why not when
 * it may not), CPU pinning, locked memory, and fixed-size histograms of
 * wake latency and compute time that the loop fills without allocating.
 */
#ifndef FS_RT_H
#define FS_RT_H

#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>

#include "base/status.h"

/* Nanoseconds on CLOCK_MONOTONIC. */
int64_t fs_rt_now_ns(void);

/* Sleeps until deadline_ns (CLOCK_MONOTONIC, TIMER_ABSTIME); with
 * spin_ns > 0 it sleeps until deadline - spin_ns and busy-waits the rest.
 * Returns the time it woke. */
int64_t fs_rt_sleep_until(int64_t deadline_ns, int64_t spin_ns);

/* Histogram: 10 ns bins to 100 us, then 1 us bins to 10 ms, then one
 * overflow bin; the exact maximum is kept. */
#define FS_HIST_FINE 10000
#define FS_HIST_COARSE 9900
#define FS_HIST_BINS (FS_HIST_FINE + FS_HIST_COARSE + 1)

typedef struct {
	uint64_t n;
	int64_t max_ns;
	uint32_t bin[FS_HIST_BINS];
} fs_hist;

void fs_hist_clear(fs_hist *h);
void fs_hist_add(fs_hist *h, int64_t ns);
/* The q-quantile (0..1) in microseconds (the bin's upper edge, the
 * maximum for the last sample); NaN when empty. */
double fs_hist_quantile_us(const fs_hist *h, double q);
double fs_hist_max_us(const fs_hist *h);

/* How the loop thread is to run. */
typedef struct {
	bool fifo;      /* ask for SCHED_FIFO                                */
	int priority;   /* its priority, 1..99                               */
	int cpu;        /* pin to this CPU, -1 = any                         */
	bool lock_mem;  /* mlockall(MCL_CURRENT) before starting             */
} fs_rt_request;

/* How it does run. */
typedef struct {
	bool fifo;          /* SCHED_FIFO granted                            */
	bool pinned;
	bool mem_locked;
	char note[384];     /* "" or what was refused, why and what to do    */
} fs_rt_info;

/* Starts fn(arg) on a thread set up as req asks, falling back to a normal
 * thread (with info->note saying why) when SCHED_FIFO or pinning is not
 * permitted.  FS_ERR_IO only when no thread can be made at all. */
fs_status fs_rt_thread_start(pthread_t *th /* OUT */, void *(*fn)(void *),
			     void *arg, const fs_rt_request *req,
			     fs_rt_info *info /* OUT */, fs_error *err);

/* Touches size bytes of the calling thread's stack so that it is faulted
 * in before the loop starts. */
void fs_rt_prefault_stack(void);

#endif
