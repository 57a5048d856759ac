/*
 * livelog.h - the live loop's data log: every cycle's record, written by a
 * writer thread from the loop's ring to an append-only file of checksummed
 * blocks, flushed to the kernel (write(2)) at least every
 * FS_LOG_FLUSH_MS, so that a SIGKILL loses nothing that was flushed and
 * leaves a file whose damaged tail is detected, not misread.
 *
 * The log is append-only by design: it is written in place, never through
 * a temp file and a rename, because a firing that is killed must leave
 * every flushed block on disk; it is fsync'ed when closed.
 *
 * File format (little-endian, native IEEE doubles), a sequence of blocks:
 *   block header, 32 bytes:
 *     u32 magic "FSLB" (0x424C5346), u32 type, u32 payload bytes,
 *     u32 block sequence number (0, 1, ...), u64 first cycle of the block
 *     (records) or 0, u32 CRC-32 (IEEE 802.3, the zlib/PNG one) of the
 *     payload, u32 CRC-32 of the header's first 28 bytes
 *   payload: type 1 (first block) fs_log_info; type 4 (the second, when
 *     there is one) the configuration text; type 2 an array of
 *     fs_live_rec; type 3 (last block of a clean close) fs_log_end.
 * A block whose magic, sequence, size or either CRC is wrong, or that is
 * cut short, is never misread: the reader reports it as a gap and
 * resynchronises on the next block that checks out.
 */
#ifndef FS_LIVELOG_H
#define FS_LIVELOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "model/config.h"
#include "live/ring.h"
#include "base/status.h"

#define FS_LOG_FLUSH_MS 5      /* the writer flushes at least this often */
#define FS_LOG_BLOCK_RECORDS 128
#define FS_LOG_MAGIC 0x424C5346u
#define FS_LOG_VERSION 1

enum { FS_LOG_INFO = 1, FS_LOG_RECORDS = 2, FS_LOG_END = 3,
       FS_LOG_CONFIG = 4 /* text: what ran (the resolved preset), once, after the info */ };

/* The largest payload a reader takes (a record block is at most
 * FS_LOG_BLOCK_RECORDS records; a config block at most this). */
#define FS_LOG_PAYLOAD_MAX (1u << 20)

/* Record kinds. */
enum {
	FS_REC_CYCLE = 0, /* one cycle of the loop                          */
	FS_REC_ARM = 1    /* arming: F, xdd_m hold the tare offsets          */
};

/* Cycle flags. */
enum {
	FS_REC_F_NEW = 1u << 0,      /* a new sample was read               */
	FS_REC_F_NONE = 1u << 1,     /* the rig had no new sample           */
	FS_REC_F_FAULT = 1u << 2,    /* the rig reported a fault            */
	FS_REC_F_OVERRUN = 1u << 3,  /* this cycle overran its period       */
	FS_REC_F_CLIPPED = 1u << 4,  /* an ADC was at full scale            */
	FS_REC_F_RAMP = 1u << 5,     /* the command is ramping to hold      */
	FS_REC_F_STEPPED = 1u << 6,  /* the computer side stepped           */
	FS_REC_F_TRIP = 1u << 7      /* this cycle tripped                  */
};

/* One cycle (112 bytes). */
typedef struct {
	uint64_t cycle;     /* loop cycle from start (warm-up included)      */
	uint64_t rig_seq;   /* the rig's sequence number                     */
	double t_s;         /* firing time (cycle - ignition cycle) * period  */
	double t_rig_s;     /* the rig's own timestamp                       */
	double F, xdd_m;    /* as read from the rig (before the tare)        */
	double x0_cmd;      /* the command written                           */
	double x0;          /* the analog's x0 at this sample                */
	double T_ind, xdd_r;/* indicated thrust, reference acceleration      */
	double T_true;      /* the rig's thrust when it knows it, else NaN   */
	double x_m_true;    /* likewise the motor position                   */
	uint32_t latency_ns;/* wake latency past the deadline                */
	uint32_t compute_ns;/* read + step + write                           */
	uint16_t flags;     /* FS_REC_F_*                                    */
	uint8_t state;      /* fs_live_state after the cycle                 */
	uint8_t trip;       /* fs_trip of the run so far                      */
	uint8_t kind;       /* FS_REC_*                                      */
	uint8_t pad[3];
} fs_live_rec;

/* The first block: what the run was. */
typedef struct {
	char magic[8];        /* "FSLIVE1\0"                                  */
	uint32_t version, rec_size;
	double rate_hz, period_s;
	char preset[256], backend[64];
	double stroke, rate_limit, hold, force_max; /* limits it ran with   */
} fs_log_info;

/* The last block of a clean close: the loop's own counts. */
typedef struct {
	uint64_t cycles, firing_samples, lost_samples, overruns;
	uint32_t trips, final_state, trip, sched_fifo;
	double trip_t_s;
	double lat_p50_us, lat_p99_us, lat_p999_us, lat_max_us;
	double cmp_p50_us, cmp_p99_us, cmp_p999_us, cmp_max_us;
} fs_log_end;

/* CRC-32 (IEEE, reflected 0xEDB88320, init and final xor 0xFFFFFFFF):
 * crc32("123456789") = 0xCBF43926. */
uint32_t fs_crc32(const void *data, size_t n);

/* ---- the writer ---- */

/* The config block's "identified:" line (docs/live.md, "What ran") for
 * cfg, onto fp: when flightstand identify measured the rig
 * (live.identified > 0), that time in UTC and the rig parameters in force
 * of those identify writes (live.kom, a second-order servo's
 * actuator.bandwidth and actuator.zeta, live.delay_samples); nothing when
 * the rig was never identified.  Write errors are fp's (ferror). */
void fs_log_put_identified(FILE *fp, const fs_config *cfg);

typedef struct fs_log_writer fs_log_writer;

/* Called by the writer thread for every record it takes from the ring
 * (the session keeps its summary with it). */
typedef void (*fs_log_rec_fn)(const fs_live_rec *rec, void *ud);

/* Called by the writer thread after each drain of the ring, about every
 * FS_LOG_DRAIN_MS (the session relays what the loop published through
 * atomics to the threads that wait on it: the loop itself never wakes
 * anyone). */
typedef void (*fs_log_tick_fn)(void *ud);

#define FS_LOG_DRAIN_MS 1 /* the writer drains the ring this often */

/* Starts the writer thread on ring.  path NULL: no file, the records only
 * go to fn.  fn and tick may be NULL; both get ud.  The file is created
 * (truncated), the info block written and flushed before this returns.
 * On failure nothing runs and err says why.  Between drains the writer
 * waits on a condition variable with a deadline, which
 * fs_log_writer_finish signals: the drain period, not a poll for a flag. */
fs_status fs_log_writer_start(const char *path, fs_ring *ring,
			      const fs_log_info *info, fs_log_rec_fn fn,
			      fs_log_tick_fn tick, void *ud,
			      fs_log_writer **out /* OUT */, fs_error *err);

/* As fs_log_writer_start, with config (NULL: none) written as the config
 * block right after the info: the text of what ran (live.c writes the
 * resolved preset with its provenance, docs/live.md "What ran"). */
fs_status fs_log_writer_start_config(const char *path, fs_ring *ring,
				     const fs_log_info *info, const char *config,
				     fs_log_rec_fn fn, fs_log_tick_fn tick, void *ud,
				     fs_log_writer **out /* OUT */, fs_error *err);

/* Drains the ring, writes the last records and (end not NULL) the end
 * block, fsyncs, closes and joins; FS_ERR_IO if any write failed. */
fs_status fs_log_writer_finish(fs_log_writer **w, const fs_log_end *end,
			       fs_error *err);

/* Bytes and blocks written so far. */
uint64_t fs_log_writer_bytes(const fs_log_writer *w);

/* ---- the reader ---- */

/* A stretch of the file that did not check out, between good blocks. */
typedef struct {
	uint64_t at, bytes;        /* where, and how long                     */
	bool cycles_known;         /* the next good block says which cycles   */
	uint64_t first_cycle;      /* the first cycle it may hold             */
	uint64_t n_cycles;         /* cycles lost in it (cycles_known)        */
	char why[160];             /* what was wrong at its start            */
} fs_log_gap;

#define FS_LOG_GAPS_MAX 64 /* gaps kept in detail; more are only counted */

typedef struct {
	fs_log_info info;          /* its strings NUL-terminated in their fields */
	fs_live_rec *rec;     /* the cycle and arm records, in order (fs_log_read) */
	size_t n_rec;
	uint64_t n_rec_seen;  /* records in good blocks                      */
	size_t n_blocks;      /* good blocks                                 */
	bool has_end;
	fs_log_end end;
	char *config;         /* the config block's text (NUL-terminated), or NULL */
	size_t config_bytes;
	bool damaged;         /* some of the file did not check out          */
	uint64_t good_bytes, file_bytes;
	char damage[256];     /* what was wrong with the first bad block      */
	fs_log_gap gaps[FS_LOG_GAPS_MAX];
	size_t n_gaps, n_gaps_total;
} fs_log;

/* What a log says, from its records (whatever its end block says). */
typedef struct {
	uint64_t cycles;          /* cycle records                            */
	uint64_t firing_samples;  /* records the computer side stepped on     */
	uint64_t lost;            /* cycles missing between the first and last */
	uint64_t lost_total;      /* the log's lost samples: the gaps, or the
				     end block's ring count when larger and
				     plausible (at most its cycle count)      */
	bool end_implausible;     /* the end block's counts contradict the
				     records (more lost than cycles, fewer
				     cycles than were recorded)               */
	uint64_t overruns;
	uint64_t first_cycle, last_cycle;
	int trips;                /* records flagged FS_REC_F_TRIP            */
	int trip;                 /* the first trip's fs_trip                 */
	double trip_t_s;
	uint64_t trip_cycle;
	double trip_F, trip_xdd_m, trip_x0_cmd;
	int final_state;          /* fs_live_state of the last record          */
	bool armed;
	double tare_F, tare_xdd_m;
	double max_cmd_step;      /* largest |x0_cmd change| between cycles   */
	double lat_us[4], cmp_us[4]; /* p50, p99, p99.9, max                  */
	/* the firing's metrics, as the session reduces them (run.h's
	   fs_summary): over the stepped records, F tared, the held last new
	   sample; T_ind's error relative to the peak of the recorded T */
	bool have_firing;
	double x0_pp, F_max, T_ind_err_max, T_ind_err_rel;
	bool T_measured;          /* every stepped sample had a finite T     */
} fs_log_summary;

/* The summary as the records stream past (fs_log_scan's callback): add
 * each record with the log's hold (info.hold), then finish with the log
 * the scan filled. */
typedef struct fs_log_acc fs_log_acc;
fs_status fs_log_acc_create(fs_log_acc **out /* OUT */, fs_error *err);
void fs_log_acc_add(fs_log_acc *a, double hold, const fs_live_rec *rec);
void fs_log_acc_finish(fs_log_acc *a, const fs_log *l, fs_log_summary *out /* OUT */);
void fs_log_acc_free(fs_log_acc **a);

/* Summarises l's records; FS_ERR_NOMEM only. */
fs_status fs_log_summarize(const fs_log *l, fs_log_summary *out /* OUT */,
			   fs_error *err);

/* Called for each record of a good block, in order; false stops the scan
 * (FS_ERR_NOMEM). */
typedef bool (*fs_log_rec_cb)(const fs_live_rec *rec, void *ud);

/* Streams path block by block in bounded memory (one window of two
 * largest blocks), verifying each: every record of a good block goes to
 * cb, and l gets the info, the end, the config text and the gaps (l->rec
 * stays empty).  After a bad block the reader resynchronises on the next
 * offset where a block with a later sequence number checks out, and
 * reports the bad stretch as a gap, with the cycles it lost when the next
 * good block says; a gap that runs to the end of the file is the damaged
 * tail.  Damage is not an error (l->damaged); FS_ERR_IO when the file
 * cannot be read, FS_ERR_INPUT when it is not a flightstand log at all. */
fs_status fs_log_scan(const char *path, fs_log *l /* OUT */, fs_log_rec_cb cb,
		      void *ud, fs_error *err);

/* fs_log_scan keeping every record in l->rec (a replay, the tests). */
fs_status fs_log_read(const char *path, fs_log *l /* OUT */, fs_error *err);
void fs_log_clear(fs_log *l);

#endif
