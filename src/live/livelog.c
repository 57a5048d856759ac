/*
 * livelog.c - the block log: CRC-32, writer thread, reader (livelog.h).
 */
#include "livelog.h"
#include "safefile.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "rt.h"

/* ------------------------------------------------------------- CRC-32 */

static uint32_t crc_table[256];
static pthread_once_t crc_once = PTHREAD_ONCE_INIT;

static void crc_init(void)
{
	for (uint32_t i = 0; i < 256; i++) {
		uint32_t c = i;
		for (int k = 0; k < 8; k++)
			c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
		crc_table[i] = c;
	}
}

uint32_t fs_crc32(const void *data, size_t n)
{
	pthread_once(&crc_once, crc_init);
	const unsigned char *p = data;
	uint32_t c = 0xFFFFFFFFu;
	for (size_t i = 0; i < n; i++)
		c = crc_table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
	return c ^ 0xFFFFFFFFu;
}

/* ------------------------------------------------------- block header */

typedef struct {
	uint32_t magic, type, size, seq;
	uint64_t first;
	uint32_t crc_payload, crc_header;
} block_header;

_Static_assert(sizeof(block_header) == 32, "block header is 32 bytes");
_Static_assert(sizeof(fs_live_rec) == 112, "record is 112 bytes");

static void header_make(block_header *h, uint32_t type, uint32_t seq,
			uint64_t first, const void *payload, uint32_t size)
{
	h->magic = FS_LOG_MAGIC;
	h->type = type;
	h->size = size;
	h->seq = seq;
	h->first = first;
	h->crc_payload = fs_crc32(payload, size);
	h->crc_header = fs_crc32(h, offsetof(block_header, crc_header));
}

/* ------------------------------------------------------------- writer */

struct fs_log_writer {
	int fd;                 /* -1: no file                              */
	fs_ring *ring;
	fs_log_rec_fn fn;
	fs_log_tick_fn tick;
	void *ud;
	pthread_t th;
	pthread_mutex_t mu;     /* guards the wait between drains           */
	pthread_cond_t cv;      /* finish -> writer: stop now               */
	atomic_int stop;
	uint32_t seq;
	uint64_t bytes;
	int io_errno;           /* first write error                        */
	size_t n;               /* records in the block buffer              */
	unsigned char buf[sizeof(block_header) + FS_LOG_BLOCK_RECORDS * sizeof(fs_live_rec)];
};

static int write_all(int fd, const void *p, size_t n)
{
	const unsigned char *c = p;
	while (n > 0) {
		ssize_t w = write(fd, c, n);
		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			return w < 0 ? errno : EIO;
		c += w;
		n -= (size_t)w;
	}
	return 0;
}

static void put_block(fs_log_writer *w, uint32_t type, uint64_t first,
		      const void *payload, uint32_t size)
{
	if (w->fd < 0 || w->io_errno)
		return;
	block_header h;
	header_make(&h, type, w->seq++, first, payload, size);
	/* header and payload in one write: a kill leaves a block whole or
	   cut, and a cut one fails its size or CRC */
	unsigned char *b = w->buf;
	if (payload != b + sizeof h)
		memcpy(b + sizeof h, payload, size);
	memcpy(b, &h, sizeof h);
	int e = write_all(w->fd, b, sizeof h + size);
	if (e)
		w->io_errno = e;
	else
		w->bytes += sizeof h + size;
}

static void flush_records(fs_log_writer *w)
{
	if (w->n == 0)
		return;
	const fs_live_rec *first = (const fs_live_rec *)(w->buf + sizeof(block_header));
	put_block(w, FS_LOG_RECORDS, first->cycle, first,
		  (uint32_t)(w->n * sizeof(fs_live_rec)));
	w->n = 0;
}

/* Takes what the ring holds into the block buffer; true if any. */
static bool drain(fs_log_writer *w)
{
	bool any = false;
	fs_live_rec *slot = (fs_live_rec *)(w->buf + sizeof(block_header));
	while (fs_ring_pop(w->ring, &slot[w->n])) {
		any = true;
		if (w->fn)
			w->fn(&slot[w->n], w->ud);
		if (++w->n == FS_LOG_BLOCK_RECORDS)
			flush_records(w);
	}
	return any;
}

/* Waits until the next drain is due (FS_LOG_DRAIN_MS) or finish asks to
 * stop, whichever comes first. */
static void next_drain(fs_log_writer *w)
{
	struct timespec due;
	clock_gettime(CLOCK_MONOTONIC, &due);
	due.tv_nsec += FS_LOG_DRAIN_MS * 1000000L;
	if (due.tv_nsec >= 1000000000L) {
		due.tv_sec++;
		due.tv_nsec -= 1000000000L;
	}
	pthread_mutex_lock(&w->mu);
	while (!atomic_load(&w->stop) &&
	       pthread_cond_timedwait(&w->cv, &w->mu, &due) == 0)
		;
	pthread_mutex_unlock(&w->mu);
}

static void *writer_main(void *arg)
{
	fs_log_writer *w = arg;
	int64_t last = fs_rt_now_ns();
	const int64_t every = (int64_t)FS_LOG_FLUSH_MS * 1000000;
	for (;;) {
		bool stopping = atomic_load(&w->stop);
		drain(w);
		int64_t now = fs_rt_now_ns();
		if (w->n && now - last >= every) {
			flush_records(w);
			last = now;
		} else if (w->n == 0) {
			last = now;
		}
		if (w->tick)
			w->tick(w->ud);
		if (stopping)
			break;
		next_drain(w);
	}
	drain(w);
	flush_records(w);
	return NULL;
}

fs_status fs_log_writer_start(const char *path, fs_ring *ring,
			      const fs_log_info *info, fs_log_rec_fn fn,
			      fs_log_tick_fn tick, void *ud,
			      fs_log_writer **out, fs_error *err)
{
	*out = NULL;
	fs_log_writer *w = calloc(1, sizeof *w);
	if (!w)
		return fs_error_set(err, FS_ERR_NOMEM, "log: out of memory");
	w->fd = -1;
	w->ring = ring;
	w->fn = fn;
	w->tick = tick;
	w->ud = ud;
	atomic_init(&w->stop, 0);
	pthread_condattr_t ca;
	pthread_condattr_init(&ca);
	pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
	pthread_cond_init(&w->cv, &ca);
	pthread_condattr_destroy(&ca);
	pthread_mutex_init(&w->mu, NULL);
	if (path) {
		w->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
		if (w->fd < 0) {
			fs_status s = fs_error_set(err, FS_ERR_IO, "%s: cannot write the log: %s",
						   path, strerror(errno));
			free(w);
			return s;
		}
		put_block(w, FS_LOG_INFO, 0, info, sizeof *info);
		if (w->io_errno) {
			fs_status s = fs_error_set(err, FS_ERR_IO, "%s: cannot write the log: %s",
						   path, strerror(w->io_errno));
			close(w->fd);
			free(w);
			return s;
		}
	}
	int rc = pthread_create(&w->th, NULL, writer_main, w);
	if (rc) {
		if (w->fd >= 0)
			close(w->fd);
		free(w);
		return fs_error_set(err, FS_ERR_IO, "log: cannot start the writer: %s",
				    strerror(rc));
	}
	*out = w;
	return FS_OK;
}

uint64_t fs_log_writer_bytes(const fs_log_writer *w) { return w->bytes; }

fs_status fs_log_writer_finish(fs_log_writer **wp, const fs_log_end *end,
			       fs_error *err)
{
	fs_log_writer *w = *wp;
	if (!w)
		return FS_OK;
	pthread_mutex_lock(&w->mu);
	atomic_store(&w->stop, 1);
	pthread_cond_signal(&w->cv);
	pthread_mutex_unlock(&w->mu);
	pthread_join(w->th, NULL);
	if (end)
		put_block(w, FS_LOG_END, 0, end, sizeof *end);
	fs_status s = FS_OK;
	if (w->fd >= 0) {
		if (!w->io_errno)
			w->io_errno = fs_fsync_checked(w->fd);
		if (close(w->fd) != 0 && !w->io_errno)
			w->io_errno = errno;
	}
	if (w->io_errno)
		s = fs_error_set(err, FS_ERR_IO, "log: write failed: %s",
				 strerror(w->io_errno));
	pthread_cond_destroy(&w->cv);
	pthread_mutex_destroy(&w->mu);
	free(w);
	*wp = NULL;
	return s;
}

/* ------------------------------------------------------------- reader */

void fs_log_clear(fs_log *l)
{
	if (!l)
		return;
	free(l->rec);
	memset(l, 0, sizeof *l);
}

static bool damaged(fs_log *l, uint64_t at, const char *fmt, unsigned a, unsigned b)
{
	l->damaged = true;
	l->good_bytes = at;
	char what[200];
	snprintf(what, sizeof what, fmt, a, b);
	snprintf(l->damage, sizeof l->damage, "at byte %llu: %s",
		 (unsigned long long)at, what);
	return false;
}

/* One block at *pos of buf[0..n); false at the end or the damage. */
static bool next_block(fs_log *l, const unsigned char *buf, size_t n, size_t *pos,
		       uint32_t seq, block_header *h, const unsigned char **payload)
{
	size_t p = *pos;
	if (p == n)
		return false;
	if (n - p < sizeof *h)
		return damaged(l, p, "a block header cut short (%u of %u bytes)",
			       (unsigned)(n - p), (unsigned)sizeof *h);
	memcpy(h, buf + p, sizeof *h);
	if (h->magic != FS_LOG_MAGIC)
		return damaged(l, p, "no block magic (%08x, want %08x)", h->magic, FS_LOG_MAGIC);
	if (fs_crc32(h, offsetof(block_header, crc_header)) != h->crc_header)
		return damaged(l, p, "header CRC mismatch (%08x, stored %08x)",
			       fs_crc32(h, offsetof(block_header, crc_header)), h->crc_header);
	if (h->seq != seq)
		return damaged(l, p, "block %u where block %u belongs", h->seq, seq);
	if (n - p - sizeof *h < h->size)
		return damaged(l, p, "a block cut short (%u of %u payload bytes)",
			       (unsigned)(n - p - sizeof *h), h->size);
	*payload = buf + p + sizeof *h;
	if (fs_crc32(*payload, h->size) != h->crc_payload)
		return damaged(l, p, "payload CRC mismatch (%08x, stored %08x)",
			       fs_crc32(*payload, h->size), h->crc_payload);
	bool size_ok = h->type == FS_LOG_INFO ? h->size == sizeof(fs_log_info)
		     : h->type == FS_LOG_END ? h->size == sizeof(fs_log_end)
		     : h->type == FS_LOG_RECORDS && h->size % sizeof(fs_live_rec) == 0;
	if (!size_ok)
		return damaged(l, p, "block type %u of %u bytes", h->type, h->size);
	*pos = p + sizeof *h + h->size;
	return true;
}

static fs_status slurp(const char *path, unsigned char **buf, size_t *n, fs_error *err)
{
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return fs_error_set(err, FS_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
	struct stat st;
	if (fstat(fileno(fp), &st) != 0 || st.st_size < 0) {
		fclose(fp);
		return fs_error_set(err, FS_ERR_IO, "%s: cannot stat: %s", path, strerror(errno));
	}
	*n = (size_t)st.st_size;
	*buf = malloc(*n ? *n : 1);
	if (!*buf) {
		fclose(fp);
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	}
	size_t got = fread(*buf, 1, *n, fp);
	fclose(fp);
	if (got != *n) {
		free(*buf);
		return fs_error_set(err, FS_ERR_IO, "%s: short read", path);
	}
	return FS_OK;
}

fs_status fs_log_read(const char *path, fs_log *l, fs_error *err)
{
	memset(l, 0, sizeof *l);
	unsigned char *buf = NULL;
	size_t n = 0, pos = 0;
	fs_status s = slurp(path, &buf, &n, err);
	if (s)
		return s;
	l->file_bytes = n;
	block_header h;
	const unsigned char *pl;
	if (!next_block(l, buf, n, &pos, 0, &h, &pl) || h.type != FS_LOG_INFO ||
	    memcmp(((const fs_log_info *)pl)->magic, "FSLIVE1", 8) != 0) {
		free(buf);
		fs_log_clear(l);
		return fs_error_set(err, FS_ERR_INPUT, "%s:1:1: not a flightstand live "
				    "log (no valid info block at the start)", path);
	}
	memcpy(&l->info, pl, sizeof l->info);
	l->n_blocks = 1;
	size_t cap = 0;
	while (next_block(l, buf, n, &pos, (uint32_t)l->n_blocks, &h, &pl)) {
		l->n_blocks++;
		if (h.type == FS_LOG_END) {
			memcpy(&l->end, pl, sizeof l->end);
			l->has_end = true;
			continue;
		}
		if (h.type != FS_LOG_RECORDS)
			continue;
		size_t k = h.size / sizeof(fs_live_rec);
		if (l->n_rec + k > cap) {
			size_t nc = cap ? 2 * cap : 4096;
			while (nc < l->n_rec + k)
				nc *= 2;
			fs_live_rec *r = realloc(l->rec, nc * sizeof *r);
			if (!r) {
				free(buf);
				fs_log_clear(l);
				return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
			}
			l->rec = r;
			cap = nc;
		}
		memcpy(l->rec + l->n_rec, pl, h.size);
		l->n_rec += k;
	}
	if (!l->damaged)
		l->good_bytes = pos;
	free(buf);
	return FS_OK;
}

fs_status fs_log_summarize(const fs_log *l, fs_log_summary *o, fs_error *err)
{
	memset(o, 0, sizeof *o);
	fs_hist *h = calloc(2, sizeof *h);
	if (!h)
		return fs_error_set(err, FS_ERR_NOMEM, "log: out of memory");
	bool any = false;
	double last_cmd = l->info.hold;
	for (size_t i = 0; i < l->n_rec; i++) {
		const fs_live_rec *r = &l->rec[i];
		if (r->kind == FS_REC_ARM) {
			o->armed = true;
			o->tare_F = r->F;
			o->tare_xdd_m = r->xdd_m;
			continue;
		}
		bool gap = any && r->cycle != o->last_cycle + 1;
		if (!any)
			o->first_cycle = r->cycle;
		else if (r->cycle > o->last_cycle + 1)
			o->lost += r->cycle - o->last_cycle - 1;
		any = true;
		if (gap)
			last_cmd = r->x0_cmd; /* no step across lost cycles */
		o->last_cycle = r->cycle;
		o->cycles++;
		if (r->flags & FS_REC_F_STEPPED)
			o->firing_samples++;
		if (r->flags & FS_REC_F_OVERRUN)
			o->overruns++;
		if ((r->flags & FS_REC_F_TRIP) && o->trips++ == 0) {
			o->trip = r->trip;
			o->trip_t_s = r->t_s;
			o->trip_cycle = r->cycle;
			o->trip_F = r->F;
			o->trip_xdd_m = r->xdd_m;
			o->trip_x0_cmd = r->x0_cmd;
		}
		double d = fabs(r->x0_cmd - last_cmd);
		if (d > o->max_cmd_step)
			o->max_cmd_step = d;
		last_cmd = r->x0_cmd;
		o->final_state = r->state;
		fs_hist_add(&h[0], r->latency_ns);
		fs_hist_add(&h[1], r->compute_ns);
	}
	o->lost_total = o->lost;
	if (l->has_end) {
		const fs_log_end *e = &l->end;
		o->end_implausible = e->lost_samples > e->cycles ||
				     e->firing_samples > e->cycles ||
				     (any && e->cycles < o->cycles);
		if (!o->end_implausible && e->lost_samples > o->lost_total)
			o->lost_total = e->lost_samples;
	}
	for (int k = 0; k < 2; k++) {
		double *q = k ? o->cmp_us : o->lat_us;
		q[0] = fs_hist_quantile_us(&h[k], 0.5);
		q[1] = fs_hist_quantile_us(&h[k], 0.99);
		q[2] = fs_hist_quantile_us(&h[k], 0.999);
		q[3] = fs_hist_max_us(&h[k]);
	}
	free(h);
	return FS_OK;
}
