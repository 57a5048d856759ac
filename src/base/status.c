/* status.c - status descriptions and the error record (see status.h). */
#include "base/status.h"

#include <gsl/gsl_errno.h>
#include <pthread.h>

#include <stdio.h>
#include <string.h>

const char *fs_strerror(fs_status s)
{
	switch (s) {
#define FS_STATUS_CASE(name, value, text)                                     \
	case name:                                                            \
		return text;
		FS_STATUS_LIST(FS_STATUS_CASE)
#undef FS_STATUS_CASE
	}
	return "unknown status";
}

void fs_error_clear(fs_error *err)
{
	if (!err)
		return;
	err->status = FS_OK;
	err->msg[0] = '\0';
	err->field[0] = '\0';
	err->line = err->col = 0;
}

static fs_status error_vset(fs_error *err, fs_status s, const char *field,
			    int line, int col, const char *fmt, va_list ap)
{
	vsnprintf(err->msg, sizeof err->msg, fmt, ap);
	for (char *p = err->msg; *p; p++)
		if (*p == '\n')
			*p = ' ';
	snprintf(err->field, sizeof err->field, "%s", field ? field : "");
	err->line = line;
	err->col = col;
	err->status = s;
	return s;
}

fs_status fs_error_set(fs_error *err, fs_status s, const char *fmt, ...)
{
	if (!err)
		return s;
	va_list ap;
	va_start(ap, fmt);
	error_vset(err, s, NULL, 0, 0, fmt, ap);
	va_end(ap);
	return s;
}

fs_status fs_error_at(fs_error *err, fs_status s, const char *field, int line,
		      int col, const char *fmt, ...)
{
	if (!err)
		return s;
	va_list ap;
	va_start(ap, fmt);
	error_vset(err, s, field, line, col, fmt, ap);
	va_end(ap);
	return s;
}

static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;

static void gsl_off(void)
{
	gsl_set_error_handler_off();
}

void fs_gsl_errors_off(void)
{
	pthread_once(&gsl_once, gsl_off);
}

int fs_status_exit_code(fs_status s)
{
	if (s == FS_OK)
		return FS_EXIT_OK;
	return s == FS_ERR_INPUT || s == FS_ERR_RANGE ? FS_EXIT_BAD_INPUT : FS_EXIT_FAILURE;
}
