/*
 * opt.c - the NLopt outer loop: the run (setup, algorithms, accessors) and
 * opt_solve, which runs a strategy (nlopt_strategy.c) over the evaluation
 * engine (eval.c); outputs in opt_io.c (see opt.h; shared/MODEL.md section
 * 13).
 */
#include "optim/opt_impl.h"
#include "solve/rotor_chain.h"
#include "base/units.h"
#include "base/alloc.h"
#include "base/util.h"

#include "optim/objective.h"
#include "optim/fidelity.h"
#include "optim/verdict.h"
#include "io/fileio.h"

#include <jansson.h>
#include <math.h>
#include <nlopt.h>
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

static int is_gradient_alg(const char *name)
{
  return strncmp(name, "LD_", 3) == 0 || strncmp(name, "GD_", 3) == 0;
}

static gs_status parse_alg(const char *name, const char *what, nlopt_algorithm *out,
                           gs_error *err)
{
  int a = (int)nlopt_algorithm_from_string(name);
  if (a < 0)
    return GS_FAIL(err, GS_EINPUT,
                   "design.%s: unknown NLopt algorithm '%s' (e.g. LN_SBPLX, LN_COBYLA, "
                   "LN_BOBYQA, LN_NELDERMEAD, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, G_MLSL_LDS)",
                   what, name);
  if (is_gradient_alg(name))
    return GS_FAIL(err, GS_EINPUT,
                   "design.%s: '%s' needs gradients; the simulated level has none (use a "
                   "derivative-free LN_* or GN_* algorithm)",
                   what, name);
  *out = (nlopt_algorithm)a;
  return GS_OK;
}

/* The NLopt algorithms of design d: design.algorithm (default by the
 * strategy) and design.local_algorithm, which must be a local one. */
static gs_status choose_algs(const design_params *d, nlopt_algorithm *alg,
                             nlopt_algorithm *local_alg, gs_error *err)
{
  const char *name = d->algorithm[0] ? d->algorithm
                                     : (d->strategy == INT_GLOBAL ? "GN_DIRECT_L" : "LN_SBPLX");
  const char *local = d->local_algorithm[0] ? d->local_algorithm : "LN_SBPLX";
  gs_status st = parse_alg(name, "algorithm", alg, err);
  if (st == GS_OK) st = parse_alg(local, "local_algorithm", local_alg, err);
  if (st == GS_OK && strncmp(local, "G", 1) == 0)
    st = GS_FAIL(err, GS_EINPUT,
                 "design.local_algorithm: '%s' is not a local algorithm (an LN_* one, "
                 "e.g. LN_BOBYQA or LN_SBPLX)",
                 local);
  return st;
}

gs_status opt_check_params(const gs_params *p, gs_error *err)
{
  opt_space sp;
  gs_status st = design_space_init(p, &sp, err);
  nlopt_algorithm a, l;
  if (st == GS_OK) st = choose_algs(&p->design, &a, &l, err);
  return st;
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
  st = choose_algs(d, &o->alg, &o->local_alg, err);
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
  o->res = gs_malloc(GS_MAX_ENVELOPE * sizeof *o->res);
  o->sp = gs_malloc(GS_MAX_ENVELOPE * sizeof *o->sp);
  o->cap = 256;
  o->evals = gs_malloc((size_t)o->cap * sizeof *o->evals);
  if (!o->dp || !o->res || !o->sp || !o->evals) {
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
  gs_free(o->res);
  gs_free(o->sp);
  gs_free(o->evals);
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

gs_status opt_solve(opt_run *o, opt_result *res, gs_error *err)
{
  memset(res, 0, sizeof *res);
  o->t0 = gs_monotonic_s();
  gs_status st = opt_rigid_baseline(o);
  if (st == GS_OK) {
    if (o->base.design.strategy == INT_GLOBAL) opt_strategy_global(o);
    else opt_strategy_sweep(o);
  }
  if (o->stop == STOP_NONE && opt_cancelled(o)) o->stop = STOP_CANCEL;

  res->evaluations = o->nevals;
  res->simulated_designs = o->sim_designs;
  res->simulations = o->simulations;
  res->served = o->served;
  res->interrupted = o->stop == STOP_CANCEL;
  snprintf(res->stop_reason, sizeof res->stop_reason, "%s", opt_stop_text(o->stop));
  res->point_count = o->npts;
  for (int i = 0; i < o->npts; i++) {
    opt_point_report *p = &res->point[i];
    p->load = o->pts[i].radial_load;
    p->speed = o->pts[i].speed;
    p->weight = o->pts[i].weight;
    p->rigid_level_dB = o->rigid_level[i];
    p->rigid_steady = o->rigid_steady[i];
    p->level_dB = (double)NAN;
  }
  if (o->best >= 0) {
    const opt_eval_rec *b = &o->evals[o->best];
    res->found = 1;
    res->best = b->d;
    res->objective = b->e.objective;
    res->feasible = b->e.feasible;
    res->con = b->e.con;
    snprintf(res->status, sizeof res->status, "%s", b->e.status);
    for (int i = 0; i < o->npts; i++) {
      res->point[i].level_dB = o->best_level[i];
      res->point[i].steady = o->best_steady[i];
    }
  }
  opt_log(o, "stop: %s; %d evaluations (%d simulated designs), %d simulations run, %d served "
        "from the store", res->stop_reason, o->nevals, o->sim_designs, o->simulations, o->served);
  if (o->stop == STOP_FATAL) {
    if (err) *err = o->ferr;
    return o->fatal != GS_OK ? o->fatal : GS_EINTERNAL;
  }
  if (o->stop == STOP_CANCEL) return GS_FAIL(err, GS_EINTR, "optimise: interrupted");
  return GS_OK;
}

