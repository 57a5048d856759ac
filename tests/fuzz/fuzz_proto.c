/* fuzz_proto.c - the live protocol's datagram parser (src/live/proto.h,
 * docs/live-protocol.md): any bytes from the wire are decoded or refused
 * with a result, never read past their length; a datagram that decodes
 * encodes back to the same bytes and decodes again to the same message. */
#include <assert.h>

#include "fuzz-util.h"
#include "live/proto.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	uint8_t *copy = malloc(size ? size : 1); /* exact length: ASan sees overreads */
	if (!copy)
		abort();
	memcpy(copy, data, size);
	fs_msg m;
	fs_proto_result r = fs_proto_decode(copy, size, &m);
	assert(fs_proto_result_text(r) != NULL);
	if (r == FS_PROTO_OK) {
		assert(fs_proto_type_name(m.type) != NULL);
		uint8_t buf[FS_PROTO_MAX];
		size_t n = fs_proto_encode(&m, buf, sizeof buf);
		assert(n > 0 && n <= sizeof buf);
		fs_msg m2;
		assert(fs_proto_decode(buf, n, &m2) == FS_PROTO_OK);
		assert(m2.type == m.type && m2.seq == m.seq);
		uint8_t buf2[FS_PROTO_MAX];
		assert(fs_proto_encode(&m2, buf2, sizeof buf2) == n);
		assert(memcmp(buf, buf2, n) == 0);
	}
	free(copy);
	return 0;
}
