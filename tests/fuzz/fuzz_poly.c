/* fuzz_poly.c - the CLI's polynomial and zpk parsers (ui/cli) and the loop
 * they build.  The first byte picks --num/--den ("NUM|DEN") or --zpk
 * ("Z;P;K"); bad text gets a one-line message and exit 2, never a crash.
 * The CLI's parsers live in ui/cli/cli_loop.c, in the fs_cli static library
 * the flightstand binary links too. */
#include <assert.h>

#include "fuzz-util.h"
#include "cli/cli_loop.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size < 1)
		return 0;
	char *text = fuzz_string(data + 1, size - 1);
	static const cli_common co;
	cli_loop_args a = {.cmd = "margins", .co = &co, .gain = 1.0};
	if (data[0] & 1) {
		a.zpk = text;
	} else {
		char *bar = strchr(text, '|');
		if (!bar) {
			free(text);
			return 0;
		}
		*bar = '\0';
		a.num = text;
		a.den = bar + 1;
	}
	fs_loop *l = NULL;
	int rc = cli_loop_build(&a, &l);
	assert(rc == CLI_OK ? l != NULL : l == NULL);
	fs_loop_free(&l);
	free(text);
	return 0;
}
