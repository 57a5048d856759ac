/*
 * rigsrv.h - the rig emulator behind `flightstand rig` (docs/live-protocol.md): the sim
 * rig's physics (rig_sim.c, the same code the `sim` backend runs) served
 * over the wire protocol (docs/live-protocol.md) from its own process,
 * free-running on its own clock or in lock-step with the computer (one
 * sample per COMMAND), with the faults a real controller has injected on
 * purpose and logged, so that tests can compare what was injected with
 * what the computer counted.
 *
 * Faults apply to the SAMPLE datagrams the rig sends.  The ones at a time
 * T count firing time (s from the sample at ignition).  Random ones draw
 * from a xorshift64* sequence of the seed, so a run repeats.
 */
#ifndef FS_RIGSRV_H
#define FS_RIGSRV_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "model/config.h"
#include "base/status.h"

typedef struct {
	const fs_config *cfg;   /* the preset the rig simulates              */
	const char *listen;     /* "A.B.C.D:PORT" (port 0: any free one)     */
	bool lockstep;          /* one sample per COMMAND, else on the clock  */
	double drop_p, duplicate_p, reorder_p, corrupt_p; /* 0..1 per sample */
	double delay_us, jitter_us; /* each sample sent delay + U(0, jitter) late */
	double nan_at_s;        /* F is NaN from this firing time (<0: never) */
	double freeze_at_s;     /* the sequence number stops advancing        */
	double die_at_s;        /* the rig stops answering and the run ends   */
	double spike_at_s, spike_lbf; /* one sample of F + spike_lbf          */
	double drop_run_at_s;   /* drop drop_run samples in a row from here   */
	long drop_run;
	uint64_t seed;
	double idle_timeout_s;  /* give up waiting for a computer (or for its
				   next COMMAND in a session) after this     */
	long sessions;          /* serve this many START..STOP, then return   */
	const char *log_path;   /* the injection log (NULL: none)             */
	const atomic_int *stop; /* the operator's stop flag (may be NULL; a
				   signal handler stores 1: a ppoll the
				   signal interrupts sees it at once)    */
} fs_rigsrv_opts;

void fs_rigsrv_opts_default(fs_rigsrv_opts *o /* OUT */);

typedef struct {
	long sessions;
	uint64_t samples_sent, commands, commands_discarded;
	uint64_t dropped, duplicated, reordered, corrupted, delayed;
	bool nan_injected, frozen, spiked, died, timed_out;
	double died_at_s;
	char end[128];          /* why the last session ended                 */
} fs_rigsrv_result;

typedef struct fs_rigsrv fs_rigsrv;

/* Binds o->listen (UDP); FS_ERR_INPUT for a bad address or option,
 * FS_ERR_IO when the socket cannot be bound.  o (and its cfg) must outlive
 * the server. */
fs_status fs_rigsrv_create(const fs_rigsrv_opts *o, fs_rigsrv **out /* OUT */,
			   fs_error *err);
/* The bound address, "A.B.C.D:PORT". */
void fs_rigsrv_local(const fs_rigsrv *s, char *buf, size_t n);
/* Serves until o->sessions sessions have ended, the rig dies (die_at),
 * the idle timeout passes or *o->stop; then writes the injection log
 * (temp file, fsync, rename).  FS_ERR_IO on a socket or log failure. */
fs_status fs_rigsrv_run(fs_rigsrv *s, fs_rigsrv_result *r /* OUT */, fs_error *err);
void fs_rigsrv_free(fs_rigsrv **s);

#endif
