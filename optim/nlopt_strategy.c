/*
 * nlopt_strategy.c - the NLopt strategies of the outer loop: INT_SWEEP (one
 * continuous problem per n, warm-started) and INT_GLOBAL (n rounded in the
 * objective), over the evaluation engine (eval.c; see opt.h): opt_solve,
 * the algorithms (design.algorithm, design.local_algorithm: parsed and
 * checked here, opt_nlopt_check) and the NLopt problems.  The one file of
 * the outer loop that includes nlopt.h (the staged strategy, optim/stage.h,
 * uses none of these algorithms; its GP fit and acquisition use NLopt
 * directly, fixed algorithms of their own).
 */
#include "optim/opt_impl.h"
#include "base/alloc.h"
#include "base/util.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- algorithms ---------------------------------------------------------- */

/* The NLopt algorithms of a run: design.algorithm (default by the
 * strategy) and design.local_algorithm (MLSL / AUGLAG's local solver). */
typedef struct nlopt_algs {
  nlopt_algorithm alg, local_alg;
} nlopt_algs;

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
static gs_status choose_algs(const design_params *d, nlopt_algs *a, gs_error *err)
{
  const char *name = d->algorithm[0] ? d->algorithm
                                     : (d->strategy == INT_GLOBAL ? "GN_DIRECT_L" : "LN_SBPLX");
  const char *local = d->local_algorithm[0] ? d->local_algorithm : "LN_SBPLX";
  gs_status st = parse_alg(name, "algorithm", &a->alg, err);
  if (st == GS_OK) st = parse_alg(local, "local_algorithm", &a->local_alg, err);
  if (st == GS_OK && strncmp(local, "G", 1) == 0)
    st = GS_FAIL(err, GS_EINPUT,
                 "design.local_algorithm: '%s' is not a local algorithm (an LN_* one, "
                 "e.g. LN_BOBYQA or LN_SBPLX)",
                 local);
  return st;
}

gs_status opt_nlopt_check(const gs_params *p, gs_error *err)
{
  if (p->design.strategy == INT_STAGED) return GS_OK;
  nlopt_algs a;
  return choose_algs(&p->design, &a, err);
}

/* ---- NLopt problems ---------------------------------------------------- */

typedef struct opt_nl {
  opt_run *o;
  int n_fixed;              /* sweep: this n; -1: n is a variable            */
  int dim;
  int var[OPT_NVAR];        /* opt_var of each NLopt coordinate              */
  nlopt_opt opt;
} opt_nl;

static opt_design nl_decode(const opt_nl *nl, const double *x)
{
  opt_design d = nl->o->space.start;
  if (nl->n_fixed >= 0) d.n = nl->n_fixed;
  for (int j = 0; j < nl->dim; j++)
    design_set(&d, nl->var[j], design_from_unit(&nl->o->space, nl->var[j], x[j]));
  return d;
}

static double nl_objective(unsigned dim, const double *x, double *grad, void *data)
{
  (void)dim;
  (void)grad;
  opt_nl *nl = data;
  opt_design d = nl_decode(nl, x);
  double f;
  opt_eval_design(nl->o, &d, &f);
  if (nl->o->stop != STOP_NONE || nl->o->sub_stop) nlopt_force_stop(nl->opt);
  return f;
}

/* One NLopt problem in the variables var[0..dim-1] from x (unit coords,
 * updated to NLopt's best). */
static gs_status run_nlopt(opt_run *o, const nlopt_algs *algs, int dim, const int *var,
                           int n_fixed, double *x, double *fbest)
{
  const design_params *d = &o->base.design;
  const nlopt_algorithm alg = algs->alg;
  opt_nl nl;
  nl.o = o;
  nl.n_fixed = n_fixed;
  nl.dim = dim;
  for (int j = 0; j < dim; j++) nl.var[j] = var[j];
  nlopt_opt opt = nlopt_create(alg, (unsigned)dim);
  nlopt_opt local = NULL;
  if (!opt) {
    gs_error e;
    GS_FAIL(&e, GS_ENOMEM, "optimise: nlopt_create failed");
    opt_set_fatal(o, GS_ENOMEM, &e);
    return GS_ENOMEM;
  }
  nl.opt = opt;
  double lo[OPT_NVAR], hi[OPT_NVAR], step[OPT_NVAR];
  double st = d->initial_step > 0.0 ? d->initial_step : 0.2;
  if (st > 0.5) st = 0.5;
  for (int j = 0; j < dim; j++) {
    lo[j] = 0.0;
    hi[j] = 1.0;
    /* n: at least one cell, so the step moves to a neighbouring n */
    step[j] = st;
    if (var[j] == OPT_N) {
      double cell = 1.0 / (o->space.hi[OPT_N] - o->space.lo[OPT_N] + 1.0);
      if (step[j] < cell) step[j] = cell;
    }
  }
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, nl_objective, &nl);
  if (d->xtol_rel > 0.0) {
    nlopt_set_xtol_rel(opt, d->xtol_rel);
    nlopt_set_xtol_abs1(opt, d->xtol_rel);
  }
  if (d->ftol_abs > 0.0) nlopt_set_ftol_abs(opt, d->ftol_abs);
  nlopt_set_maxeval(opt, (int)(o->max_calls < 2000000000L ? o->max_calls : 2000000000L));
  nlopt_set_initial_step(opt, step);
  if (alg == NLOPT_G_MLSL || alg == NLOPT_G_MLSL_LDS || alg == NLOPT_AUGLAG ||
      alg == NLOPT_AUGLAG_EQ || alg == NLOPT_GN_MLSL || alg == NLOPT_GN_MLSL_LDS ||
      alg == NLOPT_LN_AUGLAG || alg == NLOPT_LN_AUGLAG_EQ) {
    local = nlopt_create(algs->local_alg, (unsigned)dim);
    if (local) {
      if (d->xtol_rel > 0.0) {
        nlopt_set_xtol_rel(local, d->xtol_rel);
        nlopt_set_xtol_abs1(local, d->xtol_rel);
      }
      if (d->ftol_abs > 0.0) nlopt_set_ftol_abs(local, d->ftol_abs);
      nlopt_set_initial_step(local, step);
      nlopt_set_local_optimizer(opt, local);
    }
  }
  nlopt_srand(d->seed);
  double f = HUGE_VAL;
  nlopt_result r = nlopt_optimize(opt, x, &f);
  if (r < 0 && r != NLOPT_FORCED_STOP && r != NLOPT_ROUNDOFF_LIMITED)
    opt_log(o, "%s: NLopt %s returned %d (%s)", o->phase, nlopt_algorithm_to_string(alg), (int)r,
          nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "no message");
  else
    opt_log(o, "%s: NLopt %s ended (code %d), f = %.6f dB", o->phase,
          nlopt_algorithm_to_string(alg), (int)r, f);
  *fbest = isfinite(f) ? f : HUGE_VAL;
  nlopt_destroy(local);
  nlopt_destroy(opt);
  return GS_OK;
}

/* One continuous problem at arc count n from x (unit coords of the
 * continuous free variables, updated), at most `sub` simulated designs. */
static void sweep_local(opt_run *o, const nlopt_algs *algs, int n, const int *cvar, int m, int sub, double *x,
                        double *fbest)
{
  snprintf(o->phase, sizeof o->phase, "sweep n=%d", n);
  if (m == 0) {
    opt_design d = o->space.start;
    d.n = n;
    opt_eval_design(o, &d, fbest);
    return;
  }
  o->sub_start = o->sim_designs;
  o->sub_budget = sub;
  o->sub_stop = 0;
  run_nlopt(o, algs, m, cvar, n, x, fbest);
  o->sub_budget = 0;
  o->sub_stop = 0;
}

typedef struct sweep_memo {
  int n0, N;                /* n = n0 + i, i < N                            */
  int *solved;
  double *f;                /* local optimum of each solved n, dB           */
  double *x;                /* its unit coordinates, OPT_NVAR per n          */
  int solves_left;          /* estimate, for the budget split               */
} sweep_memo;

/* f(n): the continuous optimum at n, solved once, warm-started from the
 * nearest solved n (else the start values). */
static double sweep_value(opt_run *o, const nlopt_algs *algs, sweep_memo *mm, int n, const int *cvar, int m,
                          const double *x0)
{
  int i = n - mm->n0;
  if (mm->solved[i]) return mm->f[i];
  double x[OPT_NVAR];
  memcpy(x, x0, sizeof x);
  for (int dist = 1; dist < mm->N; dist++) {
    int lo = i - dist, hi = i + dist;
    if (lo >= 0 && mm->solved[lo]) {
      memcpy(x, &mm->x[lo * OPT_NVAR], sizeof x);
      break;
    }
    if (hi < mm->N && mm->solved[hi]) {
      memcpy(x, &mm->x[hi * OPT_NVAR], sizeof x);
      break;
    }
  }
  int remaining = o->max_evals - o->sim_designs;
  int left = mm->solves_left > 1 ? mm->solves_left : 1;
  int sub = remaining / left;
  if (sub < 4 * (m + 1)) sub = 4 * (m + 1);
  double f = HUGE_VAL;
  sweep_local(o, algs, n, cvar, m, sub, x, &f);
  if (mm->solves_left > 1) mm->solves_left--;
  if (o->stop != STOP_NONE) return f; /* not memoised: the run ends */
  mm->solved[i] = 1;
  mm->f[i] = f;
  memcpy(&mm->x[i * OPT_NVAR], x, sizeof x);
  return f;
}

static void strategy_sweep(opt_run *o, const nlopt_algs *algs)
{
  const opt_space *sp = &o->space;
  int cvar[OPT_NVAR], m = 0;
  for (int j = 0; j < sp->nfree; j++)
    if (sp->free_var[j] != OPT_N) cvar[m++] = sp->free_var[j];
  double x0[OPT_NVAR] = {0.5, 0.5, 0.5, 0.5};
  for (int j = 0; j < m; j++) x0[j] = design_to_unit(sp, cvar[j], design_get(&sp->start, cvar[j]));

  if (sp->fixed[OPT_N]) {
    double f;
    sweep_local(o, algs, sp->start.n, cvar, m, o->max_evals, x0, &f);
    return;
  }
  if (m == 0) { /* only n is free: scan it */
    for (int n = (int)sp->lo[OPT_N]; n <= (int)sp->hi[OPT_N] && o->stop == STOP_NONE; n++) {
      double f;
      sweep_local(o, algs, n, cvar, 0, 0, x0, &f);
    }
    return;
  }
  sweep_memo mm;
  mm.n0 = (int)sp->lo[OPT_N];
  mm.N = (int)sp->hi[OPT_N] - mm.n0 + 1;
  mm.solved = gs_calloc((size_t)mm.N, sizeof *mm.solved);
  mm.f = gs_calloc((size_t)mm.N, sizeof *mm.f);
  mm.x = gs_calloc((size_t)mm.N * OPT_NVAR, sizeof *mm.x);
  if (!mm.solved || !mm.f || !mm.x) {
    gs_error e;
    GS_FAIL(&e, GS_ENOMEM, "optimise: out of memory");
    opt_set_fatal(o, GS_ENOMEM, &e);
    goto cleanup;
  }
  /* golden-section search over the integer n (unimodal f(n)), then the
   * remaining bracket and the best n's neighbours solved outright */
  mm.solves_left = (int)ceil(log((double)mm.N) / log(1.618034)) + 3;
  int a = mm.n0, b = mm.n0 + mm.N - 1;
  while (b - a > 3 && o->stop == STOP_NONE) {
    int c = a + (int)lround(0.381966 * (b - a));
    int d = a + (int)lround(0.618034 * (b - a));
    if (c <= a) c = a + 1;
    if (d <= c) d = c + 1;
    if (d >= b) d = b - 1;
    double fc = sweep_value(o, algs, &mm, c, cvar, m, x0);
    if (o->stop != STOP_NONE) break;
    double fd = sweep_value(o, algs, &mm, d, cvar, m, x0);
    if (fc <= fd) b = d;
    else a = c;
  }
  for (int n = a; n <= b && o->stop == STOP_NONE; n++) sweep_value(o, algs, &mm, n, cvar, m, x0);
  /* the best n must beat both neighbours (checks the unimodal assumption
   * locally; moves on while a neighbour is better) */
  for (int guard = 0; guard < mm.N && o->stop == STOP_NONE; guard++) {
    int ib = -1;
    for (int i = 0; i < mm.N; i++)
      if (mm.solved[i] && (ib < 0 || mm.f[i] < mm.f[ib])) ib = i;
    if (ib < 0) break;
    int moved = 0;
    for (int dir = -1; dir <= 1 && o->stop == STOP_NONE; dir += 2) {
      int j = ib + dir;
      if (j < 0 || j >= mm.N || mm.solved[j]) continue;
      sweep_value(o, algs, &mm, mm.n0 + j, cvar, m, x0);
      moved = 1;
    }
    if (!moved) break;
  }

cleanup:
  gs_free(mm.solved);
  gs_free(mm.f);
  gs_free(mm.x);
}

static void strategy_global(opt_run *o, const nlopt_algs *algs)
{
  const opt_space *sp = &o->space;
  snprintf(o->phase, sizeof o->phase, "global");
  if (sp->nfree == 0) {
    double f;
    opt_eval_design(o, &sp->start, &f);
    return;
  }
  double x[OPT_NVAR], f;
  for (int j = 0; j < sp->nfree; j++)
    x[j] = design_to_unit(sp, sp->free_var[j], design_get(&sp->start, sp->free_var[j]));
  run_nlopt(o, algs, sp->nfree, sp->free_var, -1, x, &f);
}

/* ---- the run ------------------------------------------------------------ */

gs_status opt_solve(opt_run *o, opt_result *res, gs_error *err)
{
  memset(res, 0, sizeof *res);
  nlopt_algs algs;
  gs_status st = choose_algs(&o->base.design, &algs, err);
  if (st != GS_OK) return st;
  snprintf(res->algorithm, sizeof res->algorithm, "%s", nlopt_algorithm_to_string(algs.alg));
  o->t0 = gs_monotonic_s();
  st = opt_rigid_baseline(o);
  if (st == GS_OK) {
    if (o->base.design.strategy == INT_GLOBAL) strategy_global(o, &algs);
    else strategy_sweep(o, &algs);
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

