/*
 * fidelity.c - stage fidelity applied to a parameter set (fidelity.h).
 */
#include "optim/fidelity.h"

#include <stdio.h>

void fidelity_apply(gs_params *p, const opt_fidelity *f)
{
  if (f->slices > 0) p->model.slices = f->slices;
  if (f->measure_revolutions > 0.0) p->steady.measure_revolutions = f->measure_revolutions;
  if (f->max_revolutions > 0.0) p->steady.max_revolutions = f->max_revolutions;
  /* sim_run needs a cap of at least one settling revolution more */
  if (p->steady.max_revolutions < p->steady.measure_revolutions + 1.0)
    p->steady.max_revolutions = p->steady.measure_revolutions + 1.0;
}

void fidelity_describe(const gs_params *p, char *buf, size_t len)
{
  snprintf(buf, len, "%d slices, %g rev window, cap %g rev", p->model.slices,
           p->steady.measure_revolutions, p->steady.max_revolutions);
}
