/*
 * status.h - the one status code list of libflightstand, and the error record
 * that carries a human-readable, one-line message with it.
 *
 * Every core call that can fail returns fs_status; calls that read user input
 * also fill an fs_error whose message names file:line:col, the field, what was
 * wrong and what would be right.  The library never prints and never exits.
 */
#ifndef FS_STATUS_H
#define FS_STATUS_H

#include <stdarg.h>

/* X-macro: name, value, description. */
#define FS_STATUS_LIST(X)                                                     \
	X(FS_OK, 0, "success")                                                \
	X(FS_ERR_INPUT, 1, "bad input")                                       \
	X(FS_ERR_NOMEM, 2, "out of memory")                                   \
	X(FS_ERR_IO, 3, "input/output error")                                 \
	X(FS_ERR_SOLVER, 4, "numerical solver failure")                       \
	X(FS_ERR_CANCELLED, 5, "cancelled")                                   \
	X(FS_ERR_RANGE, 6, "value out of range")

typedef enum {
#define FS_STATUS_ENUM(name, value, text) name = value,
	FS_STATUS_LIST(FS_STATUS_ENUM)
#undef FS_STATUS_ENUM
} fs_status;

/* Returns a static description of a status code (never NULL). */
const char *fs_strerror(fs_status s);

#define FS_ERROR_MSG_MAX 512
#define FS_ERROR_FIELD_MAX 64

/* The last error of a call: status and a one-line message (no newline),
 * and, as data, what the message is about: the field by its dotted path
 * ("run.rtol", "vehicle.links[2]", "" when the error is about no one
 * field) and its 1-based line and column in the input (0 when unknown).
 * Code that places or words an error again reads these members, never the
 * message text. */
typedef struct {
	fs_status status;
	char msg[FS_ERROR_MSG_MAX];
	char field[FS_ERROR_FIELD_MAX];
	int line, col;
} fs_error;

/* Clears err (status FS_OK, empty message).  err may be NULL. */
void fs_error_clear(fs_error *err);

/* Sets err to status s with a printf-style message and returns s, so that a
 * caller can write `return fs_error_set(err, FS_ERR_INPUT, "...")`; the
 * field is "" and line and column 0.  err may be NULL, in which case only
 * s is returned. */
fs_status fs_error_set(fs_error *err, fs_status s, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;

/* As fs_error_set, recording the field the error is about (NULL = none)
 * and its line and column (0 = unknown).  The message is fmt as given:
 * it names the field itself. */
fs_status fs_error_at(fs_error *err, fs_status s, const char *field, int line,
		      int col, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 6, 7)))
#endif
	;

/* The process's one GSL error policy: GSL's abort-on-error handler off,
 * set once (pthread_once) before the first GSL call of any module, never
 * saved and restored around calls (which raced while a sweep's threads
 * ran).  Every core function that calls GSL calls this first and checks
 * GSL's status codes instead. */
void fs_gsl_errors_off(void);

/* The exit codes of both front ends (the CLI and the TUI): 0 ok, 1 a check
 * failed, 2 bad input (one line on stderr), 3 a solver or I/O failure. */
enum {
	FS_EXIT_OK = 0,
	FS_EXIT_CHECK_FAIL = 1,
	FS_EXIT_BAD_INPUT = 2,
	FS_EXIT_FAILURE = 3
};

/* The exit code of a failed status: FS_EXIT_BAD_INPUT for FS_ERR_INPUT and
 * FS_ERR_RANGE, FS_EXIT_FAILURE otherwise (FS_EXIT_OK for FS_OK). */
int fs_status_exit_code(fs_status s);

#endif
