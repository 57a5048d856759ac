/* fuzz_preset.c - the YAML preset/model loader (fs_preset_load): every
 * input ends with FS_OK or an error message on one line, never a hang,
 * crash or leak.  An inline model or a model path both reach the loader. */
#include <assert.h>

#include "fuzz-util.h"
#include "model/preset.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static fs_config cfg;
	fs_error err;
	const char *path = fuzz_file("preset.yaml", data, size);
	fs_status s = fs_preset_load(path, &cfg, &err);
	assert(s == FS_OK || (err.msg[0] && !strchr(err.msg, '\n')));
	return 0;
}
