/*
 * ring.h - a lock-free single-producer single-consumer ring of fixed-size
 * records (C11 atomics, acquire/release on the two indices).  The only way
 * data leaves the real-time thread: the producer never blocks, never
 * allocates and never makes a system call; a full ring refuses the record
 * and the producer counts it as lost.
 */
#ifndef FS_RING_H
#define FS_RING_H

#include <stdbool.h>
#include <stddef.h>

#include "base/status.h"

typedef struct fs_ring fs_ring;

/* A ring of at least min_records records of rec_size bytes (capacity is
 * rounded up to a power of two).  All memory is allocated and touched here,
 * so that the producer never faults a page in. */
fs_status fs_ring_create(size_t rec_size, size_t min_records,
			 fs_ring **out /* OUT */, fs_error *err);
void fs_ring_free(fs_ring **r);

size_t fs_ring_capacity(const fs_ring *r);

/* Producer side: copies one record in; false (and nothing written) when
 * the ring is full. */
bool fs_ring_push(fs_ring *r, const void *rec);

/* Consumer side: copies the oldest record out; false when empty. */
bool fs_ring_pop(fs_ring *r, void *rec /* OUT */);

/* Records waiting (either side; a snapshot). */
size_t fs_ring_count(const fs_ring *r);

#endif
