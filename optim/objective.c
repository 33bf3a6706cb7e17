/*
 * objective.c - envelope aggregation forms (see objective.h; shared/MODEL.md
 * section 13).
 */
#include "optim/objective.h"

#include <math.h>

gs_status obj_aggregate(objective_kind kind, double kappa, int count, const double *L,
                        const double *w, double *out, gs_error *err)
{
  double wsum = 0.0, lmax = -(double)INFINITY;
  for (int i = 0; i < count; i++) {
    if (!(w[i] >= 0.0) || !isfinite(w[i]))
      return gs_error_set(err, GS_EINPUT, "objective: weight %d is %g (must be >= 0)", i, w[i]);
    if (w[i] == 0.0) continue;
    if (!isfinite(L[i]))
      return gs_error_set(err, GS_EINPUT, "objective: level %d is not finite", i);
    wsum += w[i];
    if (L[i] > lmax) lmax = L[i];
  }
  if (!(wsum > 0.0))
    return gs_error_set(err, GS_EINPUT, "objective: no envelope point with a positive weight");

  double acc = 0.0, mean = 0.0, var = 0.0;
  switch (kind) {
  case OBJ_WORST:
    *out = lmax;
    return GS_OK;
  case OBJ_ENERGY_MEAN:
  case OBJ_ROBUST:
    for (int i = 0; i < count; i++)
      if (w[i] > 0.0) acc += w[i] * pow(10.0, (L[i] - lmax) / 10.0);
    *out = lmax + 10.0 * log10(acc / wsum);
    return GS_OK;
  case OBJ_MEAN:
  case OBJ_MEAN_STD:
    for (int i = 0; i < count; i++)
      if (w[i] > 0.0) mean += w[i] * L[i];
    mean /= wsum;
    if (kind == OBJ_MEAN) {
      *out = mean;
      return GS_OK;
    }
    for (int i = 0; i < count; i++)
      if (w[i] > 0.0) var += w[i] * (L[i] - mean) * (L[i] - mean);
    *out = mean + kappa * sqrt(var / wsum);
    return GS_OK;
  }
  return gs_error_set(err, GS_EINTERNAL, "objective: unknown kind %d", (int)kind);
}

const char *obj_kind_name(objective_kind kind)
{
  switch (kind) {
  case OBJ_ENERGY_MEAN: return "energy_mean";
  case OBJ_WORST: return "worst";
  case OBJ_MEAN: return "mean";
  case OBJ_MEAN_STD: return "mean_std";
  case OBJ_ROBUST: return "robust";
  }
  return "unknown";
}
