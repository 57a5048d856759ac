/* job.c - a screen's background job on a thread of its own (job.h). */
#include "tui/job.h"

#include <time.h>

#include "tui/tui.h"

void tui_job_init(tui_job *j)
{
	atomic_init(&j->running, false);
	atomic_init(&j->joined, true);
	atomic_init(&j->done, 0);
	atomic_init(&j->total, 0);
	j->cancel = 0;
	j->t_start_ms = 0;
	j->fn = NULL;
	j->arg = NULL;
}

double tui_job_now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static void *job_main(void *p)
{
	tui_job *j = p;
	j->fn(j->arg);
	atomic_store(&j->running, false);
	return NULL;
}

bool tui_job_start(tui_job *j, void *(*fn)(void *), void *arg, size_t total)
{
	j->fn = fn;
	j->arg = arg;
	j->cancel = 0;
	atomic_store(&j->done, 0);
	atomic_store(&j->total, total);
	j->t_start_ms = tui_job_now_ms();
	atomic_store(&j->running, true);
	atomic_store(&j->joined, false);
	if (pthread_create(&j->th, NULL, job_main, j) == 0)
		return true;
	atomic_store(&j->running, false);
	atomic_store(&j->joined, true);
	return false;
}

bool tui_job_busy(const tui_job *j)
{
	return !atomic_load(&j->joined);
}

tui_job_state tui_job_poll(tui_job *j)
{
	if (atomic_load(&j->joined))
		return TUI_JOB_IDLE;
	if (atomic_load(&j->running))
		return TUI_JOB_RUNNING;
	pthread_join(j->th, NULL);
	atomic_store(&j->joined, true);
	return TUI_JOB_FINISHED;
}

void tui_job_progress(size_t done, size_t total, void *ud)
{
	tui_job *j = ud;
	atomic_store(&j->done, done);
	atomic_store(&j->total, total);
}

void tui_job_cancel(tui_job *j)
{
	j->cancel = 1;
}

void tui_job_clear(tui_job *j)
{
	if (atomic_load(&j->joined))
		return;
	j->cancel = 1;
	pthread_join(j->th, NULL);
	atomic_store(&j->joined, true);
	atomic_store(&j->running, false);
}

void tui_job_draw_bar(const struct tui_app *app, const tui_job *j, int y, int x, int w)
{
	size_t done = atomic_load(&j->done), total = atomic_load(&j->total);
	int bw = w - 16;
	int fill = total ? (int)((double)bw * (double)done / (double)total) : 0;
	move(y, x);
	addch('[');
	for (int i = 0; i < bw; i++)
		addch(i < fill ? ('#' | tui_color(app, TUI_C_OK)) : '.');
	addch(']');
	tui_print(y, x + bw + 3, 13, 0, "%zu/%zu", done, total);
}
