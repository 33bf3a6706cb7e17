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
 *   - first, in the most prominent place, the envelope verdict of an
 *     optimisation: best.json's verdict.words as they are (optim/verdict.h
 *     decides kind, words and scatter; nothing here re-derives them), then
 *     the constraints that are active and the variables at a bound
 *     (best.json's constraints.*.active and at_bound, in words), the
 *     model-form sentence (best.json's form_spread, else forms.json: "the
 *     chosen design is quieter than the rigid support under K of 6 model
 *     forms"), the verdict at each envelope point (best.json's
 *     verdict.points[].words), and second the design run at one operating
 *     point, labelled with its window and slices.  A folder without
 *     best.json (simulate --support both) has the operating point's
 *     verdict, decided by verdict_make at the config's
 *     design.level_scatter_dB and steady.measure_revolutions (what
 *     simulate prints);
 *   - each constraint's value, limit, unit, load case, margin (% of the
 *     limit) and pass / FAIL: best.json's constraints as written, else
 *     con_describe of the design at the largest envelope load;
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

/* "dB re 9.81e-3 m/s²" in HTML, the unit of every level. */
#define REPORT_DB_UNIT "dB re 9.81e-3 m/s&sup2;"

/* Write <section id="summary"> for the run folder dir to h.  p: the
 * design's parameters (best.json's design applied), or NULL when the folder
 * has no config; config: the config as JSON (its sections), or NULL; best:
 * best.json, or NULL.  Reads dir's summary.json, ges/ and rigid/
 * summary.json and spectrum.csv itself.  Prints nothing else.  0, or -1
 * when an allocation failed (the caller refuses the report, GS_ENOMEM). */
int report_summary_section(FILE *h, const char *dir, const gs_params *p, const json_t *config,
                            const json_t *best);

#endif
