/*
 * screens.c - the screens table of the TUI (as tig's DEFINE_VIEW list):
 * one row a screen, in tab order.  The tab bar, the screen keys (F2 + i
 * and the digit i + 1), the help and the main loop all read it; nothing
 * else counts screens.  A new screen is its screen_NAME.c, defining
 * `const tui_screen_ops tui_screen_NAME` with its own key table, its
 * X(NAME) below and its file in meson.build.
 */
#include "tui/tui.h"

#define TUI_SCREEN_LIST(X) \
	X(model) X(stabilizer) X(thrust) X(run) X(sweep) X(stability) \
	X(live)

#define TUI_DECLARE(name) extern const tui_screen_ops tui_screen_##name;
TUI_SCREEN_LIST(TUI_DECLARE)
#undef TUI_DECLARE

#define TUI_ROW(name) &tui_screen_##name,
const tui_screen_ops *const tui_screens[] = { TUI_SCREEN_LIST(TUI_ROW) NULL };
#undef TUI_ROW

/* More rows than keys to select them is a build error, not a surprise. */
_Static_assert(sizeof tui_screens / sizeof tui_screens[0] - 1 <= TUI_MAX_SCREENS,
	       "more screens than F2..F10 / 1..9 can select");

int tui_screen_count(void)
{
	return (int)(sizeof tui_screens / sizeof tui_screens[0]) - 1;
}

int tui_screen_for_key(int key)
{
	int n = tui_screen_count();
	for (int i = 0; i < n; i++)
		if (key == KEY_F(2 + i) || key == '1' + i)
			return i;
	return -1;
}
