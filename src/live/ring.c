/*
 * ring.c - the SPSC ring (ring.h).  head is written by the producer only,
 * tail by the consumer only; each side reads the other's index with
 * acquire and publishes its own with release, so a record's bytes are
 * visible before the index that hands it over.
 */
#include "live/ring.h"

#include <stdalign.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

struct fs_ring {
	alignas(64) atomic_size_t head; /* next slot to write (producer) */
	alignas(64) atomic_size_t tail; /* next slot to read (consumer)  */
	alignas(64) size_t mask, rec_size;
	unsigned char *data;
};

fs_status fs_ring_create(size_t rec_size, size_t min_records, fs_ring **out,
			 fs_error *err)
{
	*out = NULL;
	if (rec_size == 0 || min_records == 0 || min_records > ((size_t)1 << 30))
		return fs_error_set(err, FS_ERR_INPUT,
			"ring: need a record size and 1..2^30 records");
	size_t cap = 1;
	while (cap < min_records)
		cap <<= 1;
	/* the indices sit on cache lines of their own: the struct is 64-aligned */
	fs_ring *r = aligned_alloc(64, sizeof *r);
	if (r) {
		memset(r, 0, sizeof *r);
		r->data = calloc(cap, rec_size);
	}
	if (!r || !r->data) {
		free(r);
		return fs_error_set(err, FS_ERR_NOMEM, "ring: out of memory");
	}
	memset(r->data, 0, cap * rec_size); /* fault every page in now */
	r->mask = cap - 1;
	r->rec_size = rec_size;
	atomic_init(&r->head, 0);
	atomic_init(&r->tail, 0);
	*out = r;
	return FS_OK;
}

void fs_ring_free(fs_ring **r)
{
	if (!r || !*r)
		return;
	free((*r)->data);
	free(*r);
	*r = NULL;
}

size_t fs_ring_capacity(const fs_ring *r) { return r->mask + 1; }

bool fs_ring_push(fs_ring *r, const void *rec)
{
	size_t h = atomic_load_explicit(&r->head, memory_order_relaxed);
	size_t t = atomic_load_explicit(&r->tail, memory_order_acquire);
	if (h - t > r->mask)
		return false;
	memcpy(r->data + (h & r->mask) * r->rec_size, rec, r->rec_size);
	atomic_store_explicit(&r->head, h + 1, memory_order_release);
	return true;
}

bool fs_ring_pop(fs_ring *r, void *rec)
{
	size_t t = atomic_load_explicit(&r->tail, memory_order_relaxed);
	size_t h = atomic_load_explicit(&r->head, memory_order_acquire);
	if (t == h)
		return false;
	memcpy(rec, r->data + (t & r->mask) * r->rec_size, r->rec_size);
	atomic_store_explicit(&r->tail, t + 1, memory_order_release);
	return true;
}

size_t fs_ring_count(const fs_ring *r)
{
	size_t t = atomic_load_explicit(&r->tail, memory_order_acquire);
	size_t h = atomic_load_explicit(&r->head, memory_order_acquire);
	return h - t;
}
