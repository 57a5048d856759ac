/* fuzz_keys.c - the TUI's scripted-keys reader (--keys FILE). */
#include <assert.h>

#include "fuzz-util.h"
#include "tui/term.h"
#include "tui/tui.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	tui_script s;
	char err[512];
	const char *path = fuzz_file("script.keys", data, size);
	if (tui_script_load(path, &s, err, sizeof err)) {
		for (size_t i = 0; i < s.n; i++)
			assert(s.steps[i].kind != TUI_STEP_RESIZE ||
			       (s.steps[i].cols >= 1 && s.steps[i].cols <= TUI_MAX_COLS &&
				s.steps[i].lines >= 1 && s.steps[i].lines <= TUI_MAX_LINES));
		tui_script_clear(&s);
	} else {
		assert(err[0] && !strchr(err, '\n'));
	}
	return 0;
}
