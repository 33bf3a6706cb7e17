/*
 * summary.h - the report's first section, id="summary": the answer before
 * the evidence (what MESYS / Romax put on their result page and Dakota
 * prints as its final summary).
 *
 * It states, from the files of the run folder:
 *   - the design (n, H, H', alpha; best.json's design for an optimisation,
 *     else the config's) and the model form (model.dof, ring.flexure,
 *     ges.coupling when the config has them);
 *   - the operating point (simulate, the design run of optimise) or the
 *     envelope (optimise, envelope);
 *   - the verdict: the level against the rigid support in words and in dB.
 *     A difference D = L_GES - L_rigid (dB re SIG_A0 = 9.81e-3 m/s^2,
 *     seed paper eq. 7; negative = quieter) is resolved only beyond
 *     S = sqrt(2) s, s = design.level_scatter_dB of the config (the 1-sigma
 *     scatter of one simulated level) or REPORT_LEVEL_SCATTER_DB when the
 *     config has no such key:
 *        D < -S  "quieter than the rigid support by |D| dB"
 *        D > +S  "louder than the rigid support by D dB"
 *        else    "no difference beyond the level's scatter"
 *     best.json's own verdict (verdict.words, verdict.difference_dB of the
 *     staged optimiser) is shown as it is when present; otherwise the
 *     verdict of an optimisation is computed here from its points: the
 *     weighted energy means 10 log10(sum w 10^(L/10) / sum w) of the GES
 *     and rigid levels;
 *   - pass / FAIL of each constraint (best.json's constraints, else
 *     con_evaluate of the design at the largest envelope load);
 *   - what was not explored (fixed variables, budget, single operating
 *     point, model form, best.json's coverage when present);
 *   - the GES and rigid spectra in one figure (inline SVG drawn here, in
 *     dB re 9.81e-3 m/s^2, k f_vc harmonics marked and labelled with k).
 */
#ifndef GS_REPORT_SUMMARY_H
#define GS_REPORT_SUMMARY_H

#include "physics/params.h"

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

/* 1-sigma scatter of one simulated level when the config names none (dB):
 * the spread of the level over repeated measurement windows of the default
 * length (docs/validation.md section 1.2). */
#define REPORT_LEVEL_SCATTER_DB 0.3

/* "dB re 9.81e-3 m/s²" in HTML, the unit of every level. */
#define REPORT_DB_UNIT "dB re 9.81e-3 m/s&sup2;"

typedef enum report_verdict {
  REPORT_VERDICT_NA = 0,  /* no finite difference                      */
  REPORT_VERDICT_QUIETER,
  REPORT_VERDICT_LOUDER,
  REPORT_VERDICT_SAME
} report_verdict;

/* The verdict of D = L_GES - L_rigid (dB) against the difference scatter
 * S (dB, >= 0), and its words into buf (plain text, "dB" without the
 * reference): "quieter than the rigid support by 2.31 dB". */
report_verdict report_verdict_words(double diff_dB, double scatter_dB, char *buf, size_t len);

/* "quieter", "louder", "no_difference", "not_available" (JSON). */
const char *report_verdict_name(report_verdict k);

/* Write <section id="summary"> for the run folder dir to h.  p: the
 * design's parameters (best.json's design applied), or NULL when the folder
 * has no config; config: the config as JSON (its sections), or NULL; best:
 * best.json, or NULL.  Reads dir's summary.json, ges/ and rigid/
 * summary.json and spectrum.csv itself.  Prints nothing else.  0, or -1
 * when an allocation failed (the caller refuses the report, GS_ENOMEM). */
int report_summary_section(FILE *h, const char *dir, const gs_params *p, const json_t *config,
                            const json_t *best);

#endif
