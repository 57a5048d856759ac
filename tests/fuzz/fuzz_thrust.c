/* fuzz_thrust.c - the thrust-table readers: the first byte picks CSV or
 * RASP .eng, the rest is the file.  A loaded curve's figures are finite. */
#include <assert.h>
#include <math.h>

#include "fuzz-util.h"
#include "model/thrust.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size < 1)
		return 0;
	bool eng = data[0] & 1;
	fs_thrust_file_opts o;
	fs_thrust_file_opts_default(&o);
	o.interp = data[0] & 2 ? FS_INTERP_STEFFEN : FS_INTERP_LINEAR;
	const char *path = fuzz_file(eng ? "curve.eng" : "curve.csv", data + 1, size - 1);
	fs_thrust *th = NULL;
	fs_error err;
	fs_status s = fs_thrust_load_file(path, &o, &th, NULL, &err);
	assert((s == FS_OK) == (th != NULL));
	if (th) {
		assert(isfinite(fs_thrust_total_impulse(th)));
		fs_thrust_free(&th);
	} else {
		assert(err.msg[0] && !strchr(err.msg, '\n'));
	}
	return 0;
}
