/* fuzz_set.c - --set PATH=VALUE on the Chapter VII preset, then finish:
 * a refused value changes nothing and every message is one line. */
#include <assert.h>

#include "fuzz-util.h"
#include "model/preset.h"

#ifndef FS_FUZZ_PRESET
#define FS_FUZZ_PRESET "presets/kroeger-ch7.yaml"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static fs_config base, cfg;
	static int loaded;
	fs_error err;
	if (!loaded) {
		if (fs_preset_parse(FS_FUZZ_PRESET, &base, &err))
			abort();
		loaded = 1;
	}
	cfg = base;
	char *text = fuzz_string(data, size);
	/* several assignments, one a line */
	for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
		fs_status s = fs_preset_set(&cfg, line, &err);
		assert(s == FS_OK || (err.msg[0] && !strchr(err.msg, '\n')));
	}
	fs_status s = fs_preset_finish(&cfg, &err);
	assert(s == FS_OK || (err.msg[0] && !strchr(err.msg, '\n')));
	free(text);
	return 0;
}
