/*
 * breakeven.h - the break-even support damping of a verdict: the damping
 * ratio zeta* at which the difference D(zeta) = L_GES(zeta) - L_rigid of
 * one model form (at one operating point, or of its envelope objective)
 * crosses zero, searched over the plausible range [zeta_low, zeta_high]
 * of the support's structural damping (design.damping_low / _high;
 * ges.damping_ratio and ring.damping_ratio set together, both to zeta).
 *
 * Why this number.  Under the ring-dynamics forms the verdict turns on the
 * support damping (issue 34: the make-run design under modal / beam is
 * louder than rigid at 0.02 and quieter at 0.05), a number nobody has
 * measured; the literature puts it between about 0.005 (one-piece steel)
 * and 0.07 (jointed assemblies).  zeta* says what would have to be true
 * for the form to agree.
 *
 * Method.  D is evaluated at both ends of the range (and, where the
 * caller has it, at the assumed damping zeta_0, which then narrows the
 * bracket).  Where D has one sign at both ends there is no break-even in
 * the range (zeta* NaN; D may still cross zero twice between samples: a
 * sign change at zeta_0 against equal end signs is flagged).  Otherwise
 * the bracket [a, b] with D(a) D(b) < 0 is bisected in ln zeta (midpoint
 * sqrt(a b): the range spans a factor 20, and damping acts on levels
 * roughly logarithmically) until b / a <= 1 + tol (design.damping_tolerance),
 * and zeta* is the zero of the straight line through (ln a, D(a)) and
 * (ln b, D(b)), which lies inside the final bracket.  Bisection rather than
 * a secant: D carries the scatter of two simulated levels (chaos moves a
 * level by its scatter under a one-ulp change), and bisection on its sign
 * cannot step outside the bracket.  From a bracket of ratio r it takes
 * ceil(log2(ln r / ln(1 + tol))) evaluations: 5 for the default 0.005-0.1
 * at tol 0.1.
 *
 * All items of one search are evaluated in batches (every end at once,
 * then one midpoint per open bracket), so that the caller can run each
 * batch through the store and the parallel engine.  Nothing here prints.
 */
#ifndef GS_BREAKEVEN_H
#define GS_BREAKEVEN_H

#include "base/err.h"

#include <stddef.h>

/* D for count (item, zeta) pairs: diff[i] (dB, L_GES - L_rigid; NaN when
 * item[i] could not be compared at zeta[i], e.g. a run that is not
 * steady).  GS_OK, or an error that stops the search (store, memory,
 * interrupt). */
typedef gs_status (*breakeven_fn)(void *ctx, int count, const int *item, const double *zeta,
                                  double *diff, gs_error *err);

typedef enum breakeven_state {
  BREAKEVEN_NOT_RUN = 0,
  BREAKEVEN_FOUND,        /* D changes sign in the range: zeta is zeta*    */
  BREAKEVEN_NONE,         /* one sign at both ends: no break-even there     */
  BREAKEVEN_FAILED        /* a D needed was NaN (see failed_zeta)           */
} breakeven_state;

typedef struct breakeven {
  breakeven_state state;
  double zeta_low, zeta_high; /* the range                                  */
  double d_low, d_high;   /* D at its ends, dB (NaN: not comparable)        */
  double zeta;            /* zeta* (FOUND), else NaN                         */
  double bracket_lo, bracket_hi; /* the final bracket (FOUND), else NaN     */
  double d_bracket_lo, d_bracket_hi; /* D there, dB                         */
  int sign_below;         /* FOUND: sign of D below zeta* (+1 louder, -1)   */
  int inner_change;       /* NONE: D at the assumed damping has the other
                             sign than at both ends (two crossings)         */
  double failed_zeta;     /* FAILED: the damping whose D was NaN             */
  int evaluations;        /* D evaluated for this item                       */
} breakeven;

/* Search n items over [lo, hi] (0 < lo < hi) to the bracket ratio 1 + tol
 * (tol > 0).  zeta0[i], d0[i] (either array may be NULL, an entry NaN):
 * a known D of item i at a damping inside the range, used to narrow the
 * bracket.  out[0..n-1] receives each item's result; *batches (may be
 * NULL) the number of calls of fn.  GS_EINPUT for a bad range or
 * tolerance, else GS_OK or fn's error. */
gs_status breakeven_search(int n, const double *zeta0, const double *d0, double lo, double hi,
                           double tol, breakeven_fn fn, void *ctx, breakeven *out, int *batches,
                           gs_error *err);

/* The short phrase of the FORMS sentence: "quieter above a support damping
 * ratio of 0.041", "louder above ...", "louder over the whole support
 * damping range 0.005-0.1", "no break-even: not steady at damping 0.005".
 * The end words use verdict_classify against the difference scatter
 * scatter_dB (a D within it is "indistinguishable"). */
void breakeven_phrase(const breakeven *b, double scatter_dB, char *buf, size_t len);

/* The full sentence of forms.json and best.json ("damping_words"): the
 * phrase with D at both ends and the bracket. */
void breakeven_words(const breakeven *b, double scatter_dB, char *buf, size_t len);

/* "found", "none", "failed", "not_run" (JSON). */
const char *breakeven_state_name(breakeven_state s);

#endif
