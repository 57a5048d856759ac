/* fuzz_points.c - the x,y points reader of the Fourier fit. */
#include <assert.h>

#include "analysis/fourier.h"
#include "fuzz-util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	double *x = NULL, *y = NULL;
	size_t n = 0;
	fs_error err;
	const char *path = fuzz_file("points.csv", data, size);
	fs_status s = fs_fourier_load_csv(path, &x, &y, &n, &err);
	assert(s == FS_OK ? n >= 2 : (!x && !y && err.msg[0]));
	free(x);
	free(y);
	return 0;
}
