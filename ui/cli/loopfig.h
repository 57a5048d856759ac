/*
 * loopfig.h - the figures of an open loop for a report (plot.h): the Bode
 * diagram with its gain and phase margins marked (margins --plot, bode),
 * the Nyquist plot with the critical point -1 and the direction of
 * increasing frequency (nyquist), the closed loop's poles and zeros with
 * the stability boundary (pzmap) and its step response (step).  Every
 * frequency response is the adaptive one of margins.h (refined where the
 * gain or the phase turns fast), so a mode of zeta = 0.009 is drawn
 * smooth; its points are what --csv writes.
 */
#ifndef FS_LOOPFIG_H
#define FS_LOOPFIG_H

#include <stddef.h>

#include "cli/cli_loop.h"
#include "analysis/margins.h"

/* The frequency response a figure draws (margins.h's adaptive sampler):
 * n points, w rad/s increasing, gain dB, phase deg unwrapped. */
typedef struct {
	double *w, *g, *ph;  /* one allocation: free(w)             */
	size_t n;
} loopfig_response;

/* The loop's response over w_lo ... w_hi (0: the range margins scans),
 * refined to at most max_db and max_deg a step (and with chord > 0 to
 * at most chord in the plane where |L| <= radius).  A CLI exit code. */
int loopfig_response_get(const fs_loop *l, const fs_margins_opts *o,
			 double w_lo, double w_hi, double max_db, double max_deg,
			 double chord, double radius, loopfig_response *r);

/* What the loop is, for titles: "Kroeger Figure 7-15 (...): the stand loop
 * broken at the actuator command", "L(s) = 1 / (s^3 + 3 s^2 + 2 s)", then
 * the sampling, lag and gain of the arguments. */
void loopfig_subject(const cli_loop_args *a, char *buf, size_t n);

/* The Bode diagram of l (gain and phase against w, the gain and phase
 * margins of m marked) into co->plot; titled "SUBJECT: Bode diagram". */
int loopfig_bode(const cli_common *co, const char *subject, const fs_margins *m,
		 const loopfig_response *r);

/* The Nyquist plot (L(jw) for w > 0 and its mirror, -1, arrows along
 * increasing w, the net encirclements of -1 from m). */
int loopfig_nyquist(const cli_common *co, const char *subject,
		    const fs_margins *m, const loopfig_response *r, double radius);

#endif
