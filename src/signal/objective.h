/*
 * objective.h - aggregation of the levels of one design over the duty
 * envelope (shared/MODEL.md section 13).  With weights w_i >= 0 and levels
 * L_i in dB (points with w_i = 0 are left out):
 *
 *   OBJ_ENERGY_MEAN  10 log10( sum w_i 10^(L_i/10) / sum w_i )   (default;
 *                    the level of the weighted mean acceleration power)
 *   OBJ_WORST        max_i L_i  (over the points with w_i > 0)
 *   OBJ_MEAN         m = sum w_i L_i / sum w_i
 *   OBJ_MEAN_STD     m + kappa s,  s = sqrt( sum w_i (L_i - m)^2 / sum w_i )
 *                    (the weighted population standard deviation)
 *
 * With design.relative_to_rigid the optimiser hands in L_i = L_GES,i -
 * L_rigid,i (dB); the formulas are the same.  The energy mean is evaluated
 * as L_max + 10 log10(sum w 10^((L-L_max)/10) / sum w) so it never
 * overflows.
 *
 * In src/signal/ (levels in, a level out; it needs only base/ and
 * physics/params.h), below io/: the config schema reads design.objective's
 * names from obj_kinds[] without an arrow up to optim/.  Prefix obj_.
 */
#ifndef GS_OBJECTIVE_H
#define GS_OBJECTIVE_H

#include "base/err.h"
#include "physics/params.h"

/* Aggregate count levels L (dB) with weights w.  GS_EINPUT when no point has
 * a positive weight, a weight is negative, or a level is not finite. */
gs_status obj_aggregate(objective_kind kind, double kappa, int count, const double *L,
                        const double *w, double *out, gs_error *err);

/* The objectives, one row per objective_kind (params.h), in enum order:
 * design.objective's spelling, its help and its aggregation over the
 * points with w > 0 (wsum their weight sum > 0, lmax their largest level;
 * obj_aggregate has checked the weights and levels). */
typedef struct obj_kind_form {
  const char *name; /* design.objective's spelling                         */
  const char *help; /* a few words beyond the name ("" when it says it)     */
  double (*aggregate)(double kappa, int count, const double *L, const double *w, double wsum,
                      double lmax);
} obj_kind_form;
extern const obj_kind_form obj_kinds[OBJ_KIND_COUNT];

/* The aggregation kind's value of the levels L over the points where ok[i]
 * and L[i] is finite and w[i] > 0 (the others left out), a robust
 * objective (OBJ_ROBUST) of its nominal levels as the energy mean: the
 * envelope objective of a design's steady points, as the verdicts compare
 * it with the rigid support's.  NaN when no point is left or the
 * aggregation fails. */
double obj_aggregate_steady(objective_kind kind, double kappa, int count, const double *L,
                            const int *ok, const double *w);

/* The objective of a design over K >= 1 scenarios (design.scenarios) from
 * their envelope objectives f[0..K-1], dB:
 *   SCEN_WORST  max_s f_s
 *   SCEN_MEAN   (f_0 + f_1 + ... + f_{K-1}) / K, summed in order
 * GS_EINPUT for K < 1 or an f that is not finite, GS_EINTERNAL for an
 * unknown kind. */
gs_status obj_scenario_aggregate(scenario_aggregate kind, int K, const double *f, double *out,
                                 gs_error *err);
/* design.scenario_aggregate's spelling ("worst", "mean"; "unknown"). */
const char *obj_scenario_aggregate_name(scenario_aggregate kind);

/* obj_kinds[kind].name ("unknown" outside the table). */
const char *obj_kind_name(objective_kind kind);

#endif
