/*
 * opt.c - the outer loop's run: setup (design space, envelope, budgets,
 * workspaces), the log and the accessors.  The evaluation engine is eval.c,
 * the NLopt strategies and opt_solve nlopt_strategy.c, the outputs opt_io.c
 * (see opt.h; shared/MODEL.md section 13).  No NLopt here.
 */
#include "optim/opt_impl.h"
#include "solve/rotor_chain.h"
#include "base/units.h"
#include "base/alloc.h"
#include "base/util.h"

#include "signal/objective.h"
#include "optim/fidelity.h"
#include "optim/verdict.h"
#include "io/fileio.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void opt_log(opt_run *o, const char *fmt, ...)
{
  if (!o->s.log) return;
  char line[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  o->s.log(o->s.cb_ctx, line);
}

/* ---- design keys to indices ------------------------------------------- */

static size_t key_hash(const opt_key *k, int cap)
{
  unsigned long long h = 1469598103934665603ULL; /* FNV-1a over the four */
  const unsigned long long v[4] = {(unsigned long long)k->n, (unsigned long long)k->H,
                                   (unsigned long long)k->Hp, (unsigned long long)k->alpha};
  for (int i = 0; i < 4; i++) {
    h ^= v[i];
    h *= 1099511628211ULL;
  }
  return (size_t)(h & (unsigned long long)(cap - 1));
}

int opt_key_map_find(const opt_key_map *m, const opt_key *k)
{
  if (m->cap == 0) return -1;
  for (size_t i = key_hash(k, m->cap);; i = (i + 1) & (size_t)(m->cap - 1)) {
    if (m->slot[i].idx < 0) return -1;
    if (design_key_equal(&m->slot[i].key, k)) return m->slot[i].idx;
  }
}

int opt_key_map_put(opt_key_map *m, const opt_key *k, int idx)
{
  if (2 * (m->n + 1) > m->cap) {
    opt_key_map g = {NULL, m->cap ? 2 * m->cap : 256, 0};
    g.slot = gs_malloc((size_t)g.cap * sizeof *g.slot);
    if (!g.slot) return 1;
    for (int i = 0; i < g.cap; i++) g.slot[i].idx = -1;
    for (int i = 0; i < m->cap; i++)
      if (m->slot[i].idx >= 0) opt_key_map_put(&g, &m->slot[i].key, m->slot[i].idx);
    gs_free(m->slot);
    *m = g;
  }
  size_t i = key_hash(k, m->cap);
  while (m->slot[i].idx >= 0) i = (i + 1) & (size_t)(m->cap - 1);
  m->slot[i].key = *k;
  m->slot[i].idx = idx;
  m->n++;
  return 0;
}

void opt_key_map_free(opt_key_map *m)
{
  gs_free(m->slot);
  m->slot = NULL;
  m->cap = m->n = 0;
}

gs_status opt_check_params(const gs_params *p, gs_error *err)
{
  opt_space sp;
  return design_space_init(p, &sp, err);
}

gs_status opt_create(const opt_setup *s, opt_run **out, gs_error *err)
{
  gs_status st = GS_OK;
  *out = NULL;
  opt_run *o = gs_calloc(1, sizeof *o);
  if (!o) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  o->s = *s;
  o->base = *s->base;
  fidelity_apply(&o->base, &s->fid);
  o->s.base = &o->base;
  o->best = -1;
  const design_params *d = &o->base.design;
  if (!s->point_fn || !s->static_fn) {
    st = GS_FAIL(err, GS_EINTERNAL, "optimise: no point or static evaluator");
    goto cleanup;
  }
  st = design_space_init(&o->base, &o->space, err);
  if (st != GS_OK) goto cleanup;

  /* envelope */
  const envelope_params *env = &o->base.envelope;
  if (env->count < 0 || env->count > GS_MAX_ENVELOPE) {
    st = GS_FAIL(err, GS_EINPUT, "envelope: %d points (at most %d)", env->count,
                 GS_MAX_ENVELOPE);
    goto cleanup;
  }
  if (env->count == 0) {
    o->npts = 1;
    o->pts[0].radial_load = o->base.operating.radial_load;
    o->pts[0].speed = o->base.operating.speed;
    o->pts[0].weight = 1.0;
  } else {
    o->npts = env->count;
    for (int i = 0; i < env->count; i++) o->pts[i] = env->point[i];
  }
  double wsum = 0.0;
  for (int i = 0; i < o->npts; i++) {
    const envelope_point *p = &o->pts[i];
    if (!(p->weight >= 0.0) || !isfinite(p->weight) || !isfinite(p->radial_load) ||
        !isfinite(p->speed) || p->speed <= 0.0 || p->radial_load < 0.0)
      gs_error_add(err, GS_EINPUT, "envelope point %d: load %g N, speed %g rad/s, weight %g: "
                   "need load >= 0, speed > 0, weight >= 0", i + 1, p->radial_load, p->speed,
                   p->weight);
    wsum += p->weight;
    o->w[i] = p->weight;
    if (p->weight > 0.0 && p->radial_load > o->max_load) o->max_load = p->radial_load;
  }
  if (err && err->code != GS_OK) {
    st = err->code;
    goto cleanup;
  }
  if (!(wsum > 0.0)) {
    st = GS_FAIL(err, GS_EINPUT, "envelope: no point with a positive weight");
    goto cleanup;
  }
  o->max_evals = d->max_evaluations > 0 ? d->max_evaluations : 200;
  o->max_calls = 50L * o->max_evals + 1000L;

  o->dp = gs_malloc(sizeof *o->dp);
  o->ans = gs_malloc(GS_MAX_ENVELOPE * sizeof *o->ans);
  o->cap = 256;
  o->evals = gs_malloc((size_t)o->cap * sizeof *o->evals);
  if (!o->dp || !o->ans || !o->evals) {
    st = GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    goto cleanup;
  }
  st = par_create(&o->base, s->point_fn, s->point_ctx, s->jobs, s->cancel, &o->par, err);

cleanup:
  if (st != GS_OK) {
    opt_destroy(o);
    return st;
  }
  *out = o;
  return GS_OK;
}

void opt_destroy(opt_run *o)
{
  if (!o) return;
  par_destroy(o->par);
  gs_free(o->dp);
  gs_free(o->ans);
  gs_free(o->evals);
  gs_free(o->checks);
  opt_key_map_free(&o->eval_map);
  opt_key_map_free(&o->check_map);
  gs_free(o);
}

int opt_points(const opt_run *o, envelope_point *pts, double *rigid_level, int *rigid_steady)
{
  for (int i = 0; i < o->npts; i++) {
    if (pts) pts[i] = o->pts[i];
    if (rigid_level) rigid_level[i] = o->rigid_level[i];
    if (rigid_steady) rigid_steady[i] = o->rigid_steady[i];
  }
  return o->npts;
}

const double *opt_weights(const opt_run *o)
{
  return o->w;
}

const opt_space *opt_get_space(const opt_run *o)
{
  return &o->space;
}

const gs_params *opt_get_params(const opt_run *o)
{
  return &o->base;
}

void opt_counts(const opt_run *o, int *simulations, int *served, double *sim_wall_s)
{
  if (simulations) *simulations = o->simulations;
  if (served) *served = o->served;
  if (sim_wall_s) *sim_wall_s = o->sim_wall;
}

const char *opt_stop_text(int stop)
{
  switch (stop) {
  case STOP_NONE: return "converged (tolerances met or search finished)";
  case STOP_BUDGET: return "evaluation budget (design.max_evaluations) used up";
  case STOP_TIME: return "time budget (design.max_time) used up";
  case STOP_CANCEL: return "interrupted";
  case STOP_FATAL: return "failed";
  case STOP_CALLS: return "objective call limit reached";
  }
  return "unknown";
}
