/*
 * alloc-count.h - counts the allocations a test makes while `counting` is
 * set, for the tests that show a code path allocates nothing (the live
 * monitor, the computer's step).  The executable links with the allocator
 * wrapped: -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,
 * --wrap=aligned_alloc (tests/meson.build).  Include it in one file of
 * that executable.
 */
#ifndef FS_TEST_ALLOC_COUNT_H
#define FS_TEST_ALLOC_COUNT_H

#include <stdatomic.h>
#include <stddef.h>

static atomic_int counting;
static atomic_long n_alloc;

void *__real_malloc(size_t n);
void *__real_calloc(size_t k, size_t n);
void *__real_realloc(void *p, size_t n);
void *__real_aligned_alloc(size_t a, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t k, size_t n);
void *__wrap_realloc(void *p, size_t n);
void *__wrap_aligned_alloc(size_t a, size_t n);

static void count_one(void)
{
	if (atomic_load(&counting))
		atomic_fetch_add(&n_alloc, 1);
}

void *__wrap_malloc(size_t n)
{
	count_one();
	return __real_malloc(n);
}

void *__wrap_calloc(size_t k, size_t n)
{
	count_one();
	return __real_calloc(k, n);
}

void *__wrap_realloc(void *p, size_t n)
{
	count_one();
	return __real_realloc(p, n);
}

void *__wrap_aligned_alloc(size_t a, size_t n)
{
	count_one();
	return __real_aligned_alloc(a, n);
}

#endif
