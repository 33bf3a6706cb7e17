/*
 * verdict.h - the one verdict of every output: a design against the rigid
 * support (or another reference) in words.  optimise's terminal summary,
 * best.json (verdict, per point, form_spread), the report, simulate, forms
 * and sweep all decide kind, words and scatter here; the report prints
 * best.json's words as they are, never words of its own.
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
 *   else     "indistinguishable from the rigid support (D dB, within the
 *            S dB scatter of a difference)"
 * A difference that is not finite (a failed run) is "not comparable with
 * the rigid support (a run failed)".  Each sentence reads after "the design
 * is" ("the chosen design is quieter than ...").
 *
 * Coverage: whether the designs a run simulated explored each free variable
 * (more than one n; a continuous variable spread over at least
 * VERDICT_MIN_SPREAD of its range), so a budget that left a variable
 * unexplored is said, not hidden.
 */
#ifndef GS_VERDICT_H
#define GS_VERDICT_H

#include "optim/design.h"

#include <jansson.h>
#include <stddef.h>

#define VERDICT_MIN_SPREAD 0.1
#define VERDICT_REF_WINDOW 8.0  /* cage revolutions of design.level_scatter_dB */
/* design.level_scatter_dB's default, for a folder that has no config */
#define VERDICT_LEVEL_SCATTER_DB 0.3

typedef enum verdict_kind {
  VERDICT_NA = 0,
  VERDICT_QUIETER,
  VERDICT_LOUDER,
  VERDICT_SAME
} verdict_kind;

#define VERDICT_WORDS 256

/* One verdict: what best.json stores and every output prints. */
typedef struct verdict {
  verdict_kind kind;
  double difference_dB;  /* D = L_design - L_reference (negative: quieter) */
  double scatter_dB;     /* S, the scatter of a difference                 */
  char words[VERDICT_WORDS];
} verdict;

/* Classify D (dB) against the difference scatter S (dB, >= 0). */
verdict_kind verdict_classify(double diff_dB, double scatter_dB);

/* "quieter", "louder", "indistinguishable", "not_available" (best.json):
 * the one word of each kind in every output (verdict_word's, with an
 * underscore for not_available).  verdict_kind_from_name also reads
 * "no_difference", the word of a best.json before issue 37. */
const char *verdict_name(verdict_kind k);

/* The sentence above, with what = "the rigid support", "the seed's design".
 * Returns the kind. */
verdict_kind verdict_words(double diff_dB, double scatter_dB, const char *what, char *buf,
                           size_t len);

/* Scatter of one level (dB) at a measurement window of `window` revolutions,
 * from scatter_cfg at the window window_cfg (revolutions). */
double verdict_level_scatter(double scatter_cfg, double window_cfg, double window);

/* S = sqrt(2) s of a difference of two levels each measured over `window`
 * cage revolutions, s = verdict_level_scatter(level_scatter_cfg,
 * VERDICT_REF_WINDOW, window); level_scatter_cfg is design.level_scatter_dB. */
double verdict_difference_scatter(double level_scatter_cfg, double window);

/* The verdict of D against S, against what ("the rigid support"). */
void verdict_make(double diff_dB, double scatter_dB, const char *what, verdict *v);

/* {"kind", "words", "difference_dB", "scatter_dB"} (a non-finite number is
 * null), or NULL when out of memory. */
json_t *verdict_json(const verdict *v);

/* A verdict read back from a JSON object with "words" (and "kind",
 * "difference_dB", "scatter_dB" when present): 1, or 0 when o has no words.
 * The report uses it, so that it prints exactly what best.json says. */
int verdict_from_json(const json_t *o, verdict *v);

/* The kind from its name (verdict_name); VERDICT_NA for any other. */
verdict_kind verdict_kind_from_name(const char *name);

/* A count of verdicts in one sentence, e.g. for the model-form spread:
 * "quieter than the rigid support under 2 of 6 model forms (louder under 1,
 * indistinguishable under 3)", what = "model forms". */
void verdict_count_words(const verdict_kind *k, int n, const char *what, char *buf, size_t len);

/* The kind in one word: "quieter", "louder", "indistinguishable",
 * "not available". */
const char *verdict_word(verdict_kind k);

/* Of the n entries (kind k[i], difference diff[i] dB, name names[i]), those
 * whose kind is not ref, as "name word (+d.dd dB); ..." into buf (word:
 * verdict_word; an entry with a non-finite difference as "name na_word"),
 * each followed by " notes[i]" where notes (may be NULL) has a non-empty
 * one (the break-even damping phrase); "" when all agree.  Returns the
 * number that agree with ref. */
int verdict_disagreement(verdict_kind ref, int n, const verdict_kind *k, const double *diff,
                         const char *const *names, const char *const *notes,
                         const char *na_word, char *buf, size_t len);

/* Coverage of count designs over the space s, in words into buf ("n: 17
 * values of 17; H: 96% of its range; alpha: fixed (design.fix_alpha)"), and
 * the number of free variables left unexplored (0 when all were). */
int verdict_coverage(const opt_space *s, const opt_design *d, int count, char *buf, size_t len);

/* A caution for a verdict whose run is coarser than the converged
 * defaults (cfg_defaults: model.slices, steady.measure_revolutions,
 * solver.rtol, steady.sample_rate, at which docs/validation.md section 1.2
 * measured the scatter and `simulate --convergence` checks the level):
 * the settings that are coarser, each against its default, in words into
 * buf ("" when none).  Returns how many are coarser (0: no caution;
 * best.json and simulate --json write "caution": null). */
int verdict_caution(const gs_params *p, char *buf, size_t len);

/* A design variable at a bound: within VERDICT_BOUND_FRAC of its range
 * (one step for n) from the bound, with the bound and the key that widens
 * it, so that a run says when the search stopped at the edge of its space. */
#define VERDICT_BOUND_FRAC 0.005

typedef struct verdict_bound {
  int var;            /* opt_var                                          */
  int side;           /* -1 lower, +1 upper                               */
  double value;       /* the design's value, in the unit below            */
  double bound;       /* the bound, same unit                             */
  const char *name;   /* "n", "H", "H'", "alpha"                          */
  const char *unit;   /* "", "mm", "mm", "deg"                            */
  const char *key;    /* "design.n_min", "design.H_max_mm", ...           */
} verdict_bound;

/* The free variables of d at a bound of s into b (at most OPT_NVAR); their
 * count. */
int verdict_at_bound(const opt_space *s, const opt_design *d, verdict_bound *b);

/* "n = 16 is the lower bound: widen design.n_min to look further". */
void verdict_bound_words(const verdict_bound *b, char *buf, size_t len);

#endif
