/* fuzz_lint.c - thrust-curve lint: the first byte picks .csv or .eng.
 * The report's counts agree with its findings. */
#include <assert.h>

#include "fuzz-util.h"
#include "files/lint.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size < 1)
		return 0;
	const char *path = fuzz_file(data[0] & 1 ? "lint.eng" : "lint.csv",
				     data + 1, size - 1);
	fs_lint_report r;
	fs_error err;
	if (fs_lint_file(path, &r, &err) == FS_OK)
		assert(r.n <= FS_LINT_MAX && (size_t)(r.errors + r.warnings) >= r.n);
	return 0;
}
