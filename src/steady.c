/*
 * steady.c - steady-state detector (see steady.h; shared/MODEL.md
 * section 12): k consecutive window-to-window relative changes of every
 * metric below the tolerance.
 */
#include "steady.h"

#include <math.h>

void steady_init(steady_detector *d, int k, double tol, const double *floor)
{
  d->k = k < 1 ? 1 : (k > STEADY_MAX_K ? STEADY_MAX_K : k);
  d->tol = tol;
  for (int j = 0; j < STEADY_METRICS; j++) {
    d->floor[j] = floor ? fabs(floor[j]) : 0.0;
    d->last[j] = NAN;
    d->change[j] = NAN;
  }
  d->windows = 0;
  d->agreeing = 0;
  d->worst = NAN;
  d->worst_metric = -1;
  d->steady = 0;
}

int steady_push(steady_detector *d, const double m[STEADY_METRICS])
{
  int finite = 1;
  for (int j = 0; j < STEADY_METRICS; j++) finite = finite && isfinite(m[j]);
  if (d->windows > 0 && finite) {
    d->worst = 0.0;
    d->worst_metric = 0;
    for (int j = 0; j < STEADY_METRICS; j++) {
      double den = fmax(fmax(fabs(m[j]), fabs(d->last[j])), d->floor[j]);
      double c = den > 0.0 ? fabs(m[j] - d->last[j]) / den : 0.0;
      d->change[j] = c;
      if (c > d->worst) {
        d->worst = c;
        d->worst_metric = j;
      }
    }
    if (d->worst < d->tol) d->agreeing++;
    else d->agreeing = 0;
  } else if (!finite) {
    d->agreeing = 0;
    d->worst = INFINITY;
  }
  d->windows++;
  for (int j = 0; j < STEADY_METRICS; j++) d->last[j] = finite ? m[j] : (double)NAN;
  if (!finite) d->windows = 0; /* the next finite window starts afresh */
  if (d->agreeing >= d->k) d->steady = 1;
  return d->steady;
}

const char *steady_metric_name(int j)
{
  switch (j) {
  case 0: return "window a_rms";
  case 1: return "mean cage speed";
  case 2: return "mean inner ring offset";
  default: return "metric";
  }
}
