#include "tui.h"
static void *cr(tui_app *a) { (void)a; static int x; return &x; }
static void de(void *p) { (void)p; }
static void dr(tui_app *a, void *p, tui_rect r) { (void)a; (void)p; tui_print(r.y, r.x, r.w, 0, "todo"); }
static int ac(tui_app *a, void *p, tui_action x) { (void)a; (void)p; (void)x; return 0; }
const tui_screen_ops tui_screen_sweep = { .name = "sweep", .create = cr, .destroy = de, .draw = dr, .action = ac };
