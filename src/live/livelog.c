/*
 * livelog.c - the block log: CRC-32, writer thread, reader (livelog.h).
 */
#include "live/livelog.h"
#include "base/safefile.h"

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

#include "live/rt.h"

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

void fs_log_put_identified(FILE *fp, const fs_config *cfg)
{
	const fs_live_spec *l = &cfg->live;
	if (!(l->identified > 0))
		return;
	char when[64] = "?";
	struct tm tm;
	time_t t = l->identified < 1e15 ? (time_t)l->identified : 0;
	if (gmtime_r(&t, &tm))
		strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", &tm);
	fprintf(fp, "identified: %s (live.identified %.17g):", when, l->identified);
	if (l->kom > 0)
		fprintf(fp, " live.kom %.17g", l->kom);
	if (cfg->actuator.kind == FS_ACT_SECOND_ORDER)
		fprintf(fp, " actuator.bandwidth %.17g actuator.zeta %.17g",
			cfg->actuator.bandwidth_hz, cfg->actuator.zeta);
	fprintf(fp, " live.delay_samples %ld\n", l->delay_samples);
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

/* A block larger than the writer's buffer (the config text): header, then
 * payload, before the writer thread starts. */
static void put_large(fs_log_writer *w, uint32_t type, const void *payload, uint32_t size)
{
	if (w->fd < 0 || w->io_errno)
		return;
	block_header h;
	header_make(&h, type, w->seq++, 0, payload, size);
	int e = write_all(w->fd, &h, sizeof h);
	if (!e)
		e = write_all(w->fd, payload, size);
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
	return fs_log_writer_start_config(path, ring, info, NULL, fn, tick, ud, out, err);
}

fs_status fs_log_writer_start_config(const char *path, fs_ring *ring,
				     const fs_log_info *info, const char *config,
				     fs_log_rec_fn fn, fs_log_tick_fn tick, void *ud,
				     fs_log_writer **out, fs_error *err)
{
	size_t config_n = config ? strlen(config) : 0;
	if (config_n > FS_LOG_PAYLOAD_MAX)
		return fs_error_set(err, FS_ERR_INPUT, "log: the configuration text is "
				    "%zu bytes, over the %u a log block holds", config_n,
				    FS_LOG_PAYLOAD_MAX);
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
		if (config)
			put_large(w, FS_LOG_CONFIG, config, (uint32_t)config_n);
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
	free(l->config);
	memset(l, 0, sizeof *l);
}

/* The reader streams the file through a window of one largest block and a
 * read-ahead, so its memory is bounded whatever the file's size. */
#define WIN_CAP (2 * (sizeof(block_header) + FS_LOG_PAYLOAD_MAX))

typedef struct {
	FILE *fp;
	unsigned char *buf;
	size_t cap;       /* WIN_CAP, or less for a smaller file            */
	size_t len;       /* bytes in buf                                   */
	uint64_t off;     /* the file offset of buf[0]                      */
	bool eof;
	int io_errno;
} window;

/* Makes bytes [pos, pos + n) of the file available (a pos before the
 * window, after a payload slid it on, seeks back); returns a pointer to pos and sets *got to how many of
 * the n are there (fewer only at the end of the file). */
static const unsigned char *win_get(window *w, uint64_t pos, size_t n, size_t *got)
{
	if (pos < w->off || pos > w->off + w->len) { /* back or far ahead: re-read */
		if (fseeko(w->fp, (off_t)pos, SEEK_SET) != 0)
			w->io_errno = errno;
		w->off = pos;
		w->len = 0;
		w->eof = false;
	} else if (pos - w->off + n > w->cap) { /* slide */
		size_t drop = (size_t)(pos - w->off);
		memmove(w->buf, w->buf + drop, w->len - drop);
		w->len -= drop;
		w->off = pos;
	}
	size_t at = (size_t)(pos - w->off);
	while (w->len < at + n && !w->eof && !w->io_errno) {
		size_t k = fread(w->buf + w->len, 1, w->cap - w->len, w->fp);
		w->len += k;
		if (k == 0) {
			if (ferror(w->fp))
				w->io_errno = errno ? errno : EIO;
			w->eof = true;
		}
	}
	*got = w->len > at ? (w->len - at < n ? w->len - at : n) : 0;
	return w->buf + at;
}

/* The block at pos, checked: 0 good (h and *payload set, the payload valid
 * until the next call), 1 the end of the file, -1 bad (why says what). */
static int block_at(window *w, uint64_t pos, uint64_t file_bytes, block_header *h,
		    const unsigned char **payload, char *why, size_t whyn)
{
	if (pos >= file_bytes)
		return 1;
	size_t got;
	const unsigned char *p = win_get(w, pos, sizeof *h, &got);
	if (got < sizeof *h)
		return snprintf(why, whyn, "a block header cut short (%u of %u bytes)",
				(unsigned)got, (unsigned)sizeof *h), -1;
	memcpy(h, p, sizeof *h);
	if (h->magic != FS_LOG_MAGIC)
		return snprintf(why, whyn, "no block magic (%08x, want %08x)", h->magic,
				FS_LOG_MAGIC), -1;
	uint32_t c = fs_crc32(h, offsetof(block_header, crc_header));
	if (c != h->crc_header)
		return snprintf(why, whyn, "header CRC mismatch (%08x, stored %08x)", c,
				h->crc_header), -1;
	bool size_ok = h->type == FS_LOG_INFO ? h->size == sizeof(fs_log_info)
		     : h->type == FS_LOG_END ? h->size == sizeof(fs_log_end)
		     : h->type == FS_LOG_RECORDS ? h->size % sizeof(fs_live_rec) == 0 &&
						   h->size <= FS_LOG_PAYLOAD_MAX
		     : h->type == FS_LOG_CONFIG && h->size <= FS_LOG_PAYLOAD_MAX;
	if (!size_ok)
		return snprintf(why, whyn, "block type %u of %u bytes", h->type, h->size), -1;
	p = win_get(w, pos + sizeof *h, h->size, &got);
	if (got < h->size)
		return snprintf(why, whyn, "a block cut short (%u of %u payload bytes)",
				(unsigned)got, h->size), -1;
	c = fs_crc32(p, h->size);
	if (c != h->crc_payload)
		return snprintf(why, whyn, "payload CRC mismatch (%08x, stored %08x)", c,
				h->crc_payload), -1;
	*payload = p;
	return 0;
}

/* The next good block after a bad one at pos: the first offset past pos
 * where a block with a later sequence number than last_seq checks out;
 * file_bytes when there is none. */
static uint64_t resync(window *w, uint64_t pos, uint64_t file_bytes, uint32_t last_seq,
		       block_header *h, const unsigned char **payload)
{
	static const unsigned char magic[4] = {0x46, 0x53, 0x4C, 0x42}; /* "FSLB" */
	char why[160];
	const size_t chunk = w->cap / 4 ? w->cap / 4 : 1;
	for (uint64_t q = pos + 1; q + sizeof *h <= file_bytes && !w->io_errno;) {
		size_t got;
		const unsigned char *p = win_get(w, q, chunk, &got);
		if (got < 4)
			break;
		/* the next candidate in this chunk: its first byte, then the rest */
		const unsigned char *c = memchr(p, magic[0], got - 3);
		if (!c) {
			q += got - 3;
			continue;
		}
		q += (uint64_t)(c - p);
		if (memcmp(c, magic, 4) == 0 &&
		    block_at(w, q, file_bytes, h, payload, why, sizeof why) == 0 &&
		    h->seq > last_seq && h->type != FS_LOG_INFO)
			return q;
		q++;
	}
	return file_bytes;
}

static void add_gap(fs_log *l, uint64_t at, uint64_t bytes, uint64_t c0, uint64_t nc,
		    bool cycles_known, const char *why)
{
	if (!l->damaged)
		snprintf(l->damage, sizeof l->damage, "at byte %llu: %s",
			 (unsigned long long)at, why);
	l->damaged = true;
	l->n_gaps_total++;
	if (l->n_gaps == FS_LOG_GAPS_MAX)
		return;
	fs_log_gap *g = &l->gaps[l->n_gaps++];
	g->at = at;
	g->bytes = bytes;
	g->cycles_known = cycles_known;
	g->first_cycle = c0;
	g->n_cycles = nc;
	snprintf(g->why, sizeof g->why, "%s", why);
}

fs_status fs_log_scan(const char *path, fs_log *l, fs_log_rec_cb cb, void *ud,
		      fs_error *err)
{
	memset(l, 0, sizeof *l);
	window w = {0};
	w.fp = fopen(path, "rb");
	if (!w.fp)
		return fs_error_set(err, FS_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
	struct stat st;
	if (fstat(fileno(w.fp), &st) != 0 || st.st_size < 0 || S_ISDIR(st.st_mode)) {
		fclose(w.fp);
		return fs_error_set(err, FS_ERR_IO, "%s: cannot read: %s", path,
				    S_ISDIR(st.st_mode) ? "a directory" : strerror(errno));
	}
	uint64_t n = (uint64_t)st.st_size;
	l->file_bytes = n;
	w.cap = n < WIN_CAP ? (size_t)n + 1 : WIN_CAP; /* the whole of a small file */
	w.buf = malloc(w.cap);
	if (!w.buf) {
		fclose(w.fp);
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	}
	block_header h;
	const unsigned char *pl;
	char why[160];
	fs_status s = FS_OK;
	if (block_at(&w, 0, n, &h, &pl, why, sizeof why) != 0 || h.type != FS_LOG_INFO ||
	    h.seq != 0 || memcmp(pl + offsetof(fs_log_info, magic), "FSLIVE1", 8) != 0) {
		s = fs_error_set(err, FS_ERR_INPUT, "%s:1:1: not a flightstand live "
				 "log (no valid info block at the start)", path);
		goto out;
	}
	memcpy(&l->info, pl, sizeof l->info);
	/* the strings are bounded by their fields whatever the file says */
	l->info.preset[sizeof l->info.preset - 1] = '\0';
	l->info.backend[sizeof l->info.backend - 1] = '\0';
	l->n_blocks = 1;
	l->good_bytes = sizeof h + h.size;
	uint64_t pos = sizeof h + h.size, next_cycle = 0;
	uint32_t seq = 0;
	for (;;) {
		int r = block_at(&w, pos, n, &h, &pl, why, sizeof why);
		if (r == 1)
			break;
		if (r == 0 && h.seq != seq + 1) {
			snprintf(why, sizeof why, "block %u where block %u belongs", h.seq, seq + 1);
			r = -1;
		}
		if (r < 0) {
			uint64_t q = resync(&w, pos, n, seq, &h, &pl);
			/* the cycles the gap lost: from the one after the last
			   read to the first of the next good block, which a
			   record block's header and the end block give */
			uint64_t upto = 0;
			bool known = q < n && (h.type == FS_LOG_RECORDS || h.type == FS_LOG_END);
			if (known && h.type == FS_LOG_RECORDS)
				upto = h.first;
			else if (known) /* the payload may sit at any offset */
				memcpy(&upto, pl + offsetof(fs_log_end, cycles), sizeof upto);
			known = known && upto >= next_cycle;
			add_gap(l, pos, q - pos, next_cycle, known ? upto - next_cycle : 0,
				known, why);
			if (q >= n)
				break;
			pos = q;
		}
		seq = h.seq;
		l->n_blocks++;
		l->good_bytes += sizeof h + h.size;
		pos += sizeof h + h.size;
		if (h.type == FS_LOG_END) {
			memcpy(&l->end, pl, sizeof l->end);
			l->has_end = true;
		} else if (h.type == FS_LOG_CONFIG) {
			if (l->config)
				continue; /* the first one holds */
			l->config = malloc((size_t)h.size + 1);
			if (!l->config) {
				s = fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
				goto out;
			}
			memcpy(l->config, pl, h.size);
			l->config[h.size] = '\0';
			l->config_bytes = h.size;
		} else if (h.type == FS_LOG_RECORDS) {
			size_t k = h.size / sizeof(fs_live_rec);
			for (size_t i = 0; i < k; i++) {
				fs_live_rec rec;
				memcpy(&rec, pl + i * sizeof rec, sizeof rec);
				if (rec.kind == FS_REC_CYCLE)
					next_cycle = rec.cycle + 1;
				if (cb && !cb(&rec, ud)) {
					s = fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
					goto out;
				}
				l->n_rec_seen++;
			}
		}
	}
	if (w.io_errno)
		s = fs_error_set(err, FS_ERR_IO, "%s: cannot read: %s", path, strerror(w.io_errno));
out:
	free(w.buf);
	fclose(w.fp);
	if (s)
		fs_log_clear(l);
	return s;
}

typedef struct {
	fs_log *l;
	size_t cap;
} keep_all;

static bool keep_rec(const fs_live_rec *r, void *ud)
{
	keep_all *k = ud;
	fs_log *l = k->l;
	if (l->n_rec == k->cap) {
		size_t nc = k->cap ? 2 * k->cap : 4096;
		fs_live_rec *p = realloc(l->rec, nc * sizeof *p);
		if (!p)
			return false;
		l->rec = p;
		k->cap = nc;
	}
	l->rec[l->n_rec++] = *r;
	return true;
}

fs_status fs_log_read(const char *path, fs_log *l, fs_error *err)
{
	fs_log tmp; /* the records gather here as the scan goes */
	memset(&tmp, 0, sizeof tmp);
	keep_all k = {&tmp, 0};
	fs_status s = fs_log_scan(path, l, keep_rec, &k, err);
	if (s) {
		free(tmp.rec);
		return s;
	}
	l->rec = tmp.rec;
	l->n_rec = tmp.n_rec;
	return FS_OK;
}

struct fs_log_acc {
	fs_log_summary o;
	fs_hist h[2];
	bool any, started;
	double last_cmd;
	double k_F, k_T;          /* the last new sample's F and T           */
	double x0_lo, x0_hi, T_hi;
};

fs_status fs_log_acc_create(fs_log_acc **out, fs_error *err)
{
	*out = calloc(1, sizeof **out);
	return *out ? FS_OK : fs_error_set(err, FS_ERR_NOMEM, "log: out of memory");
}

void fs_log_acc_add(fs_log_acc *a, double hold, const fs_live_rec *r)
{
	fs_log_summary *o = &a->o;
	if (!a->started) {
		a->started = true;
		a->last_cmd = hold;
	}
	if (r->kind == FS_REC_ARM) {
		o->armed = true;
		o->tare_F = r->F;
		o->tare_xdd_m = r->xdd_m;
		return;
	}
	if (r->flags & FS_REC_F_NEW) {
		a->k_F = r->F;
		a->k_T = r->T_true;
	}
	if (r->flags & FS_REC_F_STEPPED) {
		if (!o->have_firing) {
			o->have_firing = o->T_measured = true;
			a->x0_lo = a->x0_hi = r->x0;
			o->F_max = a->k_F - o->tare_F;
			a->T_hi = a->k_T;
		}
		a->x0_lo = fmin(a->x0_lo, r->x0);
		a->x0_hi = fmax(a->x0_hi, r->x0);
		o->F_max = fmax(o->F_max, a->k_F - o->tare_F);
		a->T_hi = fmax(a->T_hi, a->k_T);
		double e = fabs(r->T_ind - a->k_T);
		o->T_measured &= isfinite(a->k_T);
		if (e > o->T_ind_err_max)
			o->T_ind_err_max = e;
	}
	bool gap = a->any && r->cycle != o->last_cycle + 1;
	if (!a->any)
		o->first_cycle = r->cycle;
	else if (r->cycle > o->last_cycle + 1)
		o->lost += r->cycle - o->last_cycle - 1;
	a->any = true;
	if (gap)
		a->last_cmd = r->x0_cmd; /* no step across lost cycles */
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
	double d = fabs(r->x0_cmd - a->last_cmd);
	if (d > o->max_cmd_step)
		o->max_cmd_step = d;
	a->last_cmd = r->x0_cmd;
	o->final_state = r->state;
	fs_hist_add(&a->h[0], r->latency_ns);
	fs_hist_add(&a->h[1], r->compute_ns);
}

void fs_log_acc_finish(fs_log_acc *a, const fs_log *l, fs_log_summary *out)
{
	fs_log_summary *o = &a->o;
	if (o->have_firing) {
		o->x0_pp = a->x0_hi - a->x0_lo;
		if (!o->T_measured)
			o->T_ind_err_max = o->T_ind_err_rel = NAN;
		else
			o->T_ind_err_rel = a->T_hi > 0 ? o->T_ind_err_max / a->T_hi : 0;
	}
	o->lost_total = o->lost;
	if (l->has_end) {
		const fs_log_end *e = &l->end;
		o->end_implausible = e->lost_samples > e->cycles ||
				     e->firing_samples > e->cycles ||
				     (a->any && e->cycles < o->cycles);
		if (!o->end_implausible && e->lost_samples > o->lost_total)
			o->lost_total = e->lost_samples;
	}
	for (int k = 0; k < 2; k++) {
		double *q = k ? o->cmp_us : o->lat_us;
		q[0] = fs_hist_quantile_us(&a->h[k], 0.5);
		q[1] = fs_hist_quantile_us(&a->h[k], 0.99);
		q[2] = fs_hist_quantile_us(&a->h[k], 0.999);
		q[3] = fs_hist_max_us(&a->h[k]);
	}
	*out = *o;
}

void fs_log_acc_free(fs_log_acc **a)
{
	free(*a);
	*a = NULL;
}

fs_status fs_log_summarize(const fs_log *l, fs_log_summary *o, fs_error *err)
{
	memset(o, 0, sizeof *o);
	fs_log_acc *a;
	fs_status s = fs_log_acc_create(&a, err);
	if (s)
		return s;
	for (size_t i = 0; i < l->n_rec; i++)
		fs_log_acc_add(a, l->info.hold, &l->rec[i]);
	fs_log_acc_finish(a, l, o);
	fs_log_acc_free(&a);
	return FS_OK;
}
