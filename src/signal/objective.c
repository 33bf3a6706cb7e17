/*
 * objective.c - envelope aggregation forms (see objective.h; shared/MODEL.md
 * section 13).
 */
#include "signal/objective.h"

#include <math.h>

static double agg_worst(double kappa, int count, const double *L, const double *w, double wsum,
                        double lmax)
{
  (void)kappa, (void)count, (void)L, (void)w, (void)wsum;
  return lmax;
}

static double agg_energy_mean(double kappa, int count, const double *L, const double *w,
                              double wsum, double lmax)
{
  (void)kappa;
  double acc = 0.0;
  for (int i = 0; i < count; i++)
    if (w[i] > 0.0) acc += w[i] * pow(10.0, (L[i] - lmax) / 10.0);
  return lmax + 10.0 * log10(acc / wsum);
}

static double agg_mean(double kappa, int count, const double *L, const double *w, double wsum,
                       double lmax)
{
  (void)kappa, (void)lmax;
  double mean = 0.0;
  for (int i = 0; i < count; i++)
    if (w[i] > 0.0) mean += w[i] * L[i];
  return mean / wsum;
}

static double agg_mean_std(double kappa, int count, const double *L, const double *w,
                           double wsum, double lmax)
{
  const double mean = agg_mean(kappa, count, L, w, wsum, lmax);
  double var = 0.0;
  for (int i = 0; i < count; i++)
    if (w[i] > 0.0) var += w[i] * (L[i] - mean) * (L[i] - mean);
  return mean + kappa * sqrt(var / wsum);
}

const obj_kind_form obj_kinds[OBJ_KIND_COUNT] = {
  [OBJ_ENERGY_MEAN] = {"energy_mean", "", agg_energy_mean},
  [OBJ_WORST] = {"worst", "", agg_worst},
  [OBJ_MEAN] = {"mean", "", agg_mean},
  [OBJ_MEAN_STD] = {"mean_std", "", agg_mean_std},
  [OBJ_ROBUST] = {"robust", "energy mean, averaged over design.tol_* at the staged confirmation",
                  agg_energy_mean},
};

gs_status obj_aggregate(objective_kind kind, double kappa, int count, const double *L,
                        const double *w, double *out, gs_error *err)
{
  double wsum = 0.0, lmax = -(double)INFINITY;
  for (int i = 0; i < count; i++) {
    if (!(w[i] >= 0.0) || !isfinite(w[i]))
      return GS_FAIL(err, GS_EINPUT, "objective: weight %d is %g (must be >= 0)", i, w[i]);
    if (w[i] == 0.0) continue;
    if (!isfinite(L[i]))
      return GS_FAIL(err, GS_EINPUT, "objective: level %d is not finite", i);
    wsum += w[i];
    if (L[i] > lmax) lmax = L[i];
  }
  if (!(wsum > 0.0))
    return GS_FAIL(err, GS_EINPUT, "objective: no envelope point with a positive weight");

  if ((int)kind < 0 || (int)kind >= OBJ_KIND_COUNT)
    return GS_FAIL(err, GS_EINTERNAL, "objective: unknown kind %d", (int)kind);
  *out = obj_kinds[kind].aggregate(kappa, count, L, w, wsum, lmax);
  return GS_OK;
}

const char *obj_kind_name(objective_kind kind)
{
  return (int)kind >= 0 && (int)kind < OBJ_KIND_COUNT ? obj_kinds[kind].name : "unknown";
}

gs_status obj_scenario_aggregate(scenario_aggregate kind, int K, const double *f, double *out,
                                 gs_error *err)
{
  if (K < 1) return GS_FAIL(err, GS_EINPUT, "objective: no scenario");
  for (int s = 0; s < K; s++)
    if (!isfinite(f[s]))
      return GS_FAIL(err, GS_EINPUT, "objective: scenario %d's objective is not finite", s);
  double acc = f[0];
  switch (kind) {
  case SCEN_WORST:
    for (int s = 1; s < K; s++)
      if (f[s] > acc) acc = f[s];
    break;
  case SCEN_MEAN:
    for (int s = 1; s < K; s++) acc += f[s];
    acc /= K;
    break;
  default: return GS_FAIL(err, GS_EINTERNAL, "objective: unknown scenario aggregate %d", (int)kind);
  }
  *out = acc;
  return GS_OK;
}

const char *obj_scenario_aggregate_name(scenario_aggregate kind)
{
  return kind == SCEN_WORST ? "worst" : kind == SCEN_MEAN ? "mean" : "unknown";
}

double obj_aggregate_steady(objective_kind kind, double kappa, int count, const double *L,
                            const int *ok, const double *w0)
{
  double LL[GS_MAX_ENVELOPE], w[GS_MAX_ENVELOPE];
  int any = 0;
  if (count < 0 || count > GS_MAX_ENVELOPE) return (double)NAN;
  for (int i = 0; i < count; i++) {
    w[i] = ok[i] && isfinite(L[i]) && w0[i] > 0.0 ? w0[i] : 0.0;
    LL[i] = w[i] > 0.0 ? L[i] : 0.0;
    any |= w[i] > 0.0;
  }
  if (!any) return (double)NAN;
  objective_kind k = kind == OBJ_ROBUST ? OBJ_ENERGY_MEAN : kind;
  double f = (double)NAN;
  gs_error e;
  gs_error_clear(&e);
  return obj_aggregate(k, kappa, count, LL, w, &f, &e) == GS_OK ? f : (double)NAN;
}
