/*
 * job.h - one background job of a screen: a core engine (a sweep, a Monte
 * Carlo study) run on a thread of its own, so that the main loop keeps
 * drawing its progress and can cancel it.  The screen owns the job value;
 * the worker owns the screen's engine handle while the job runs.
 *
 * The life of a job: tui_job_start (the thread calls fn(arg) once), then
 * the main loop's poll calls tui_job_poll each pass until it says
 * TUI_JOB_FINISHED (the thread was joined there, once); tui_job_cancel
 * asks fn to stop through the cancel flag it was given; tui_job_clear
 * cancels and joins a job still running (a screen being destroyed).
 */
#ifndef FS_TUI_JOB_H
#define FS_TUI_JOB_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>

typedef struct {
	pthread_t th;
	atomic_bool running, joined;
	atomic_size_t done, total;  /* progress, as the engine reports it  */
	volatile int cancel;        /* the engine's cancel flag            */
	double t_start_ms;          /* CLOCK_MONOTONIC at tui_job_start    */
	void *(*fn)(void *);
	void *arg;
} tui_job;

typedef enum { TUI_JOB_IDLE, TUI_JOB_RUNNING, TUI_JOB_FINISHED } tui_job_state;

/* An idle job. */
void tui_job_init(tui_job *j /* OUT */);

/* Starts fn(arg) on a new thread with progress total; false (the job left
 * idle) when the thread cannot be created.  The caller checks
 * tui_job_busy first: a job runs one thread at a time. */
bool tui_job_start(tui_job *j, void *(*fn)(void *), void *arg, size_t total);

/* True from tui_job_start until tui_job_poll has joined the thread. */
bool tui_job_busy(const tui_job *j);

/* TUI_JOB_RUNNING while fn runs; TUI_JOB_FINISHED once, on the poll that
 * joins the finished thread; TUI_JOB_IDLE otherwise. */
tui_job_state tui_job_poll(tui_job *j);

/* The engines' progress callback (ud is the tui_job). */
void tui_job_progress(size_t done, size_t total, void *ud);

/* Asks the running engine to stop (it keeps what finished). */
void tui_job_cancel(tui_job *j);

/* Cancels and joins a job still running; the job is then idle. */
void tui_job_clear(tui_job *j);

/* Milliseconds on CLOCK_MONOTONIC (for rates and remaining times). */
double tui_job_now_ms(void);

struct tui_app;
/* Draws "[####....]  done/total" on row r.y of r (the job's progress). */
void tui_job_draw_bar(const struct tui_app *app, const tui_job *j, int y, int x, int w);

#endif
