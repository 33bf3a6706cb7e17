/*
 * verdict.h - the chosen design against the rigid support (and any other
 * reference) in words, for optimise's summary, best.json and the report.
 *
 * A level difference D = L_design - L_reference (dB; negative is quieter) is
 * resolved only beyond the scatter of a difference of two simulated levels,
 * S = sqrt(2) s, s the 1-sigma scatter of one level at the fidelity used
 * (design.level_scatter_dB at the reference window VERDICT_REF_WINDOW of 8
 * cage revolutions, the default steady.measure_revolutions at which
 * docs/validation.md section 1.2 measured it, scaled by
 * sqrt(VERDICT_REF_WINDOW / window) for another window: the scatter of a
 * mean over cage revolutions):
 *   D < -S   "quieter than the rigid support by |D| dB"
 *   D > +S   "louder than the rigid support by D dB"
 *   else     "no difference beyond the level's scatter (|D| <= S dB)"
 * A difference that is not finite (a failed run) is "not available".
 *
 * Coverage: whether the designs a run simulated explored each free variable
 * (more than one n; a continuous variable spread over at least
 * VERDICT_MIN_SPREAD of its range), so a budget that left a variable
 * unexplored is said, not hidden.
 */
#ifndef GS_VERDICT_H
#define GS_VERDICT_H

#include "optim/design.h"

#include <stddef.h>

#define VERDICT_MIN_SPREAD 0.1
#define VERDICT_REF_WINDOW 8.0  /* cage revolutions of design.level_scatter_dB */

typedef enum verdict_kind {
  VERDICT_NA = 0,
  VERDICT_QUIETER,
  VERDICT_LOUDER,
  VERDICT_SAME
} verdict_kind;

/* Classify D (dB) against the difference scatter S (dB, >= 0). */
verdict_kind verdict_classify(double diff_dB, double scatter_dB);

/* "quieter", "louder", "no_difference", "not_available" (best.json). */
const char *verdict_name(verdict_kind k);

/* The sentence above, with what = "the rigid support", "the seed's design".
 * Returns the kind. */
verdict_kind verdict_words(double diff_dB, double scatter_dB, const char *what, char *buf,
                           size_t len);

/* Scatter of one level (dB) at a measurement window of `window` revolutions,
 * from scatter_cfg at the window window_cfg (revolutions). */
double verdict_level_scatter(double scatter_cfg, double window_cfg, double window);

/* Coverage of count designs over the space s, in words into buf ("n: 17
 * values of 17; H: 96% of its range; alpha: fixed (design.fix_alpha)"), and
 * the number of free variables left unexplored (0 when all were). */
int verdict_coverage(const opt_space *s, const opt_design *d, int count, char *buf, size_t len);

#endif
