/* fuzz_livelog.c - the live log's reader (src/live/livelog.h): any file is
 * read in bounded memory, every good block's records delivered once, bad
 * stretches reported as gaps (within the file, in order), and the summary
 * made of what was read; never a crash, a leak or an overread.  When the
 * first byte's low bit is set, the rest has its blocks' CRCs made valid
 * where the sizes say a block fits, so the mutations reach the payloads
 * and the sequence checks, not only the CRCs. */
#include <assert.h>
#include <stddef.h>

#include "fuzz-util.h"
#include "live/livelog.h"

static void fix_crcs(uint8_t *b, size_t n)
{
	size_t pos = 0;
	while (pos + 32 <= n) {
		uint32_t size;
		memcpy(&size, b + pos + 8, 4);
		if (size > n - pos - 32)
			break;
		uint32_t c = fs_crc32(b + pos + 32, size);
		memcpy(b + pos + 24, &c, 4);
		c = fs_crc32(b + pos, 28);
		memcpy(b + pos + 28, &c, 4);
		pos += 32 + size;
	}
}

static bool count(const fs_live_rec *r, void *ud)
{
	(void)r;
	(*(uint64_t *)ud)++;
	return true;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size < 1)
		return 0;
	uint8_t *b = malloc(size);
	if (!b)
		abort();
	memcpy(b, data + 1, size - 1);
	if (data[0] & 1)
		fix_crcs(b, size - 1);
	const char *path = fuzz_file("fuzz.log", b, size - 1);
	free(b);
	fs_log l;
	fs_error err;
	fs_error_clear(&err);
	uint64_t n = 0;
	fs_status s = fs_log_scan(path, &l, count, &n, &err);
	if (s == FS_OK) {
		assert(l.good_bytes <= l.file_bytes && l.file_bytes == size - 1);
		assert(n == l.n_rec_seen && l.n_gaps <= FS_LOG_GAPS_MAX);
		assert(l.n_gaps <= l.n_gaps_total && (l.n_gaps_total > 0) == l.damaged);
		for (size_t i = 0; i < l.n_gaps; i++) {
			assert(l.gaps[i].at + l.gaps[i].bytes <= l.file_bytes);
			assert(i == 0 || l.gaps[i].at >= l.gaps[i - 1].at + l.gaps[i - 1].bytes);
		}
		assert(!l.config || strlen(l.config) <= l.config_bytes);
		assert(strlen(l.info.preset) < sizeof l.info.preset);
		fs_log_clear(&l);
		fs_log full;
		assert(fs_log_read(path, &full, &err) == FS_OK);
		assert(full.n_rec == n);
		fs_log_summary sum;
		assert(fs_log_summarize(&full, &sum, &err) == FS_OK);
		assert(sum.cycles <= n && (!sum.end_implausible || full.has_end));
		fs_log_clear(&full);
	} else {
		assert(s == FS_ERR_INPUT || s == FS_ERR_IO);
	}
	return 0;
}
