/*
 * sweep_mc.h - the Sweep screen's Monte Carlo mode (docs/uncertainty.md): the preset's
 * `uncertainty:` section run by the core (mc.h) on a thread of the screen,
 * with the histogram of a chosen metric, the failure probability of the
 * preset's checks with its 95 % Wilson interval, and the parameters ranked
 * by influence on the metric.  screen_sweep.c hands its keys and drawing
 * to these while the mode is on ('m' toggles it).
 */
#ifndef FS_TUI_SWEEP_MC_H
#define FS_TUI_SWEEP_MC_H

#include "tui/tui.h"

/* Editor tags of the mode's fields start here (the grid's are below). */
#define TUI_MC_TAG0 100

typedef struct tui_mc tui_mc;

tui_mc *tui_mc_create(const tui_app *app);
void tui_mc_destroy(tui_mc *m);
void tui_mc_draw(tui_app *app, tui_mc *m, tui_rect r, int form_w);
int tui_mc_action(tui_app *app, tui_mc *m, tui_action a);
int tui_mc_edit_done(tui_app *app, tui_mc *m, int tag, const char *text);
bool tui_mc_busy(const tui_mc *m);
int tui_mc_poll(tui_app *app, tui_mc *m);

#endif
