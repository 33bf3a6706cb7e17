/*
 * opt.c - the NLopt outer loop: evaluation of a design through constraints,
 * store and parallel point simulations, the INT_SWEEP and INT_GLOBAL
 * strategies, and the run's outputs (see opt.h; shared/MODEL.md section 13).
 */
#include "optim/opt.h"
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

typedef struct opt_eval_rec {
  store_eval e;             /* what goes into the store                      */
  opt_design d;             /* the key's design                              */
  double lev[GS_MAX_ENVELOPE]; /* GES level per point, dB (NaN: failed)      */
  int ok[GS_MAX_ENVELOPE];     /* 1: that point was steady                   */
} opt_eval_rec;

enum { STOP_NONE = 0, STOP_BUDGET, STOP_TIME, STOP_CANCEL, STOP_FATAL, STOP_CALLS };

struct opt_run {
  opt_setup s;
  gs_params base;           /* private copy of the base config               */
  opt_space space;
  par_ctx *par;
  nlopt_algorithm alg, local_alg;
  int npts;
  envelope_point pts[GS_MAX_ENVELOPE];
  double w[GS_MAX_ENVELOPE];      /* weights used in the objective          */
  double max_load;                /* N                                      */
  double rigid_level[GS_MAX_ENVELOPE];
  int rigid_steady[GS_MAX_ENVELOPE];
  /* evaluations of this run, in order */
  opt_eval_rec *evals;
  int nevals, cap;
  int best;                       /* index into evals, -1 none              */
  double best_level[GS_MAX_ENVELOPE];
  int best_steady[GS_MAX_ENVELOPE];
  /* workspaces (allocated once) */
  gs_params *dp;
  par_item items[GS_MAX_ENVELOPE];
  int todo[GS_MAX_ENVELOPE];
  par_result *res;
  store_point *sp;
  double lev[GS_MAX_ENVELOPE];    /* absolute GES levels of the design      */
  int ok[GS_MAX_ENVELOPE];
  double L[GS_MAX_ENVELOPE];      /* levels that enter the objective        */
  /* budgets and counters */
  int max_evals;
  int sim_designs;
  double sim_time;                /* s, sum of point wall times / workers   */
  long calls, max_calls;
  int simulations, served;
  int sub_start, sub_budget, sub_stop;
  int stop;
  gs_status fatal;
  gs_error ferr;
  double t0, sim_wall;
  char phase[64];
  nlopt_opt cur;
};


static void logf_(opt_run *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static const char *stop_text(int stop);
static void logf_(opt_run *o, const char *fmt, ...)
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

static int cancelled(const opt_run *o)
{
  return o->s.cancel && *o->s.cancel;
}

static void set_fatal(opt_run *o, gs_status st, const gs_error *e)
{
  if (o->stop == STOP_FATAL) return;
  o->stop = STOP_FATAL;
  o->fatal = st;
  o->ferr = *e;
  if (o->ferr.code == GS_OK) o->ferr.code = st;
}

/* A status that is a property of the design or point (recorded as a failed
 * result) rather than of the run. */
static int is_result_failure(gs_status st)
{
  return st == GS_EINPUT || st == GS_ESOLVER || st == GS_ENOTSTEADY || st == GS_EMODEL;
}

/* Run items[0..count-1] (after a store lookup each), store what was
 * simulated.  Returns 1 when every item has a result, 0 when interrupted or
 * failed fatally (o->stop says which). */
static int run_points(opt_run *o, int count, const opt_key *keys)
{
  gs_error e;
  gs_error_clear(&e);
  int ntodo = 0;
  par_item todo_items[GS_MAX_ENVELOPE];
  for (int i = 0; i < count; i++) {
    int found = 0;
    if (o->s.store) {
      gs_status st = store_find_point(o->s.store, &keys[i], o->items[i].load, o->items[i].speed,
                                      o->items[i].support, &o->sp[i], &found, &e);
      if (st != GS_OK) {
        set_fatal(o, st, &e);
        return 0;
      }
    }
    if (found) {
      o->served++;
      o->res[i].done = 1;
      o->res[i].status = GS_OK;
      o->res[i].r = o->sp[i].r;
      o->res[i].wall_s = o->sp[i].wall_s;
    } else {
      o->todo[ntodo] = i;
      todo_items[ntodo++] = o->items[i];
    }
  }
  if (ntodo == 0) return 1;
  par_result *tr = gs_malloc((size_t)ntodo * sizeof *tr);
  if (!tr) {
    GS_FAIL(&e, GS_ENOMEM, "optimise: out of memory");
    set_fatal(o, GS_ENOMEM, &e);
    return 0;
  }
  double t0 = gs_monotonic_s();
  gs_status st = par_evaluate(o->par, ntodo, todo_items, tr, &e);
  o->sim_wall += gs_monotonic_s() - t0;
  if (st != GS_OK) {
    gs_free(tr);
    set_fatal(o, st, &e);
    return 0;
  }
  int complete = 1, nput = 0;
  double wall = 0.0;
  for (int j = 0; j < ntodo; j++) {
    int i = o->todo[j];
    par_result *r = &tr[j];
    if (!r->done || r->status == GS_EINTR || r->r.status == GS_EINTR) {
      complete = 0;
      continue;
    }
    if (r->status != GS_OK && !is_result_failure(r->status)) {
      GS_FAIL(&e, r->status, "point %d (load %g N, speed %g rad/s): %s", i + 1,
              todo_items[j].load, todo_items[j].speed, r->msg);
      set_fatal(o, r->status, &e);
      complete = 0;
      continue;
    }
    if (r->status != GS_OK) {
      /* a result: this design / point cannot be simulated */
      r->r.steady = 0;
      r->r.status = r->status;
      snprintf(r->r.reason, sizeof r->r.reason, "%.255s", r->msg);
    }
    o->res[i] = *r;
    store_point *p = &o->sp[nput++];
    memset(p, 0, sizeof *p);
    p->key = keys[i];
    p->load = todo_items[j].load;
    p->speed = todo_items[j].speed;
    p->support = todo_items[j].support;
    p->r = r->r;
    p->wall_s = r->wall_s;
    wall += r->wall_s;
    o->simulations++;
  }
  gs_free(tr);
  o->sim_time += wall / par_workers(o->par);
  if (o->s.store && nput > 0) {
    st = store_put_points(o->s.store, o->sp, nput, &e);
    if (st != GS_OK) {
      set_fatal(o, st, &e);
      return 0;
    }
  }
  if (!complete && o->stop == STOP_NONE) o->stop = STOP_CANCEL;
  return complete;
}

static gs_status rigid_baseline(opt_run *o)
{
  opt_key keys[GS_MAX_ENVELOPE];
  snprintf(o->phase, sizeof o->phase, "rigid");
  for (int i = 0; i < o->npts; i++) {
    memset(&o->items[i], 0, sizeof o->items[i]);
    o->items[i].load = o->pts[i].radial_load;
    o->items[i].speed = o->pts[i].speed;
    o->items[i].support = SUPPORT_RIGID;
    o->items[i].fid = o->s.fid;
    memset(&keys[i], 0, sizeof keys[i]);
  }
  if (!run_points(o, o->npts, keys)) return o->stop == STOP_FATAL ? o->fatal : GS_EINTR;
  int any = 0;
  for (int i = 0; i < o->npts; i++) {
    o->rigid_steady[i] = o->res[i].r.steady;
    o->rigid_level[i] = o->res[i].r.steady ? o->res[i].r.level_dB : (double)NAN;
    if (!o->rigid_steady[i])
      logf_(o, "rigid support, point %d (%g N, %g rad/s): not steady: %s", i + 1,
            o->pts[i].radial_load, o->pts[i].speed, o->res[i].r.reason);
    if (o->base.design.relative_to_rigid && !o->rigid_steady[i]) o->w[i] = 0.0;
    if (o->w[i] > 0.0) any = 1;
    logf_(o, "rigid support, point %d: level %.4f dB", i + 1, o->rigid_level[i]);
  }
  if (!any) {
    gs_error e;
    GS_FAIL(&e, GS_ESOLVER,
            "optimise: the rigid-support run failed at every envelope point, so the "
            "relative objective is undefined (see log.txt)");
    set_fatal(o, GS_ESOLVER, &e);
    return GS_ESOLVER;
  }
  return GS_OK;
}

static opt_eval_rec *find_eval(opt_run *o, const opt_key *k)
{
  for (int i = o->nevals - 1; i >= 0; i--)
    if (design_key_equal(&o->evals[i].e.key, k)) return &o->evals[i];
  return NULL;
}

static void report_progress(opt_run *o, const opt_eval_rec *last)
{
  if (!o->s.progress) return;
  opt_progress p;
  memset(&p, 0, sizeof p);
  p.evaluations = o->nevals;
  p.simulated_designs = o->sim_designs;
  p.max_evaluations = o->max_evals;
  p.simulations = o->simulations;
  p.served = o->served;
  if (o->best >= 0) {
    p.best = o->evals[o->best].e.objective;
    p.best_feasible = o->evals[o->best].e.feasible;
    p.best_design = o->evals[o->best].d;
  }
  p.last = last->e.objective;
  p.last_design = last->d;
  p.elapsed_s = gs_monotonic_s() - o->t0;
  int simulated = o->simulations > 0 ? o->sim_designs : 0;
  p.sec_per_eval = simulated > 0 ? o->sim_wall / simulated : 0.0;
  double left_evals = (double)(o->max_evals - o->sim_designs) * p.sec_per_eval;
  double max_time = o->base.design.max_time;
  p.time_left_s = left_evals;
  if (max_time > 0.0 && max_time - o->sim_time < left_evals) p.time_left_s = max_time - o->sim_time;
  if (p.time_left_s < 0.0) p.time_left_s = 0.0;
  p.phase = o->phase;
  o->s.progress(o->s.cb_ctx, &p);
}

/* The first words of the status of each opt_outcome, as opt_levels_objective
 * and eval_design write them. */
static const char *const outcome_words[] = {
  [OPT_OUTCOME_OK] = "ok",
  [OPT_OUTCOME_PARTIAL] = "partial:",
  [OPT_OUTCOME_FAILED] = "failed:",
  [OPT_OUTCOME_STATIC_FAILED] = "static failed:",
  [OPT_OUTCOME_INFEASIBLE] = "infeasible:",
};

opt_outcome opt_outcome_of(const char *status)
{
  if (!strcmp(status, outcome_words[OPT_OUTCOME_OK])) return OPT_OUTCOME_OK;
  for (int i = OPT_OUTCOME_PARTIAL; i <= OPT_OUTCOME_INFEASIBLE; i++)
    if (!strncmp(status, outcome_words[i], strlen(outcome_words[i]))) return (opt_outcome)i;
  return OPT_OUTCOME_FAILED;
}

/* The objective of levels level[i] (ok[i]: steady) at o's points, with the
 * rigid levels, weights and failure penalty of o (opt.h
 * opt_levels_objective); L: npts workspace.  GS_OK or obj_aggregate's
 * error. */
static gs_status objective_of_levels(const opt_run *o, const double *level, const int *ok,
                                     const char *const *why, double *L, double *f, char *status,
                                     size_t status_len, gs_error *err)
{
  const design_params *dp = &o->base.design;
  int nfail = 0, first_fail = -1;
  double lmax = -(double)INFINITY;
  for (int i = 0; i < o->npts; i++) {
    if (o->w[i] <= 0.0) continue;
    if (ok[i]) {
      L[i] = dp->relative_to_rigid ? level[i] - o->rigid_level[i] : level[i];
      if (L[i] > lmax) lmax = L[i];
    } else {
      nfail++;
      if (first_fail < 0) first_fail = i;
    }
  }
  if (lmax == -(double)INFINITY) {
    snprintf(status, status_len, "%s no point steady (point %d: %.80s)",
             outcome_words[OPT_OUTCOME_FAILED], first_fail + 1,
             why && first_fail >= 0 ? why[first_fail] : "");
    *f = OPT_PENALTY_DB + dp->failure_penalty;
    return GS_OK;
  }
  for (int i = 0; i < o->npts; i++)
    if (o->w[i] > 0.0 && !ok[i]) L[i] = lmax + dp->failure_penalty;
    else if (o->w[i] <= 0.0) L[i] = 0.0;
  gs_status st = obj_aggregate(dp->objective, dp->kappa, o->npts, L, o->w, f, err);
  if (st != GS_OK) return st;
  if (nfail > 0)
    snprintf(status, status_len, "%s %d point(s) not steady (point %d: %.60s)",
             outcome_words[OPT_OUTCOME_PARTIAL], nfail, first_fail + 1, why ? why[first_fail] : "");
  else
    snprintf(status, status_len, "%s", outcome_words[OPT_OUTCOME_OK]);
  return GS_OK;
}

gs_status opt_levels_objective(const opt_run *o, const double *level, const int *ok,
                               const char *const *why, double *f, char *status,
                               size_t status_len, gs_error *err)
{
  double L[GS_MAX_ENVELOPE];
  return objective_of_levels(o, level, ok, why, L, f, status, status_len, err);
}

static double eval_points(opt_run *o, const opt_design *d, const opt_key *k, char *status,
                          size_t status_len, int *complete)
{
  opt_key keys[GS_MAX_ENVELOPE];
  for (int i = 0; i < o->npts; i++) {
    o->items[i].d = *d;
    o->items[i].load = o->pts[i].radial_load;
    o->items[i].speed = o->pts[i].speed;
    o->items[i].support = SUPPORT_GES;
    o->items[i].fid = o->s.fid;
    keys[i] = *k;
  }
  *complete = run_points(o, o->npts, keys);
  if (!*complete) return OPT_PENALTY_DB;
  const char *why[GS_MAX_ENVELOPE];
  for (int i = 0; i < o->npts; i++) {
    const sim_result *r = &o->res[i].r;
    o->ok[i] = r->steady && isfinite(r->level_dB);
    o->lev[i] = o->ok[i] ? r->level_dB : (double)NAN;
    why[i] = r->reason;
  }
  gs_error e;
  gs_error_clear(&e);
  double f = 0.0;
  if (objective_of_levels(o, o->lev, o->ok, why, o->L, &f, status, status_len, &e) != GS_OK) {
    set_fatal(o, e.code, &e);
    *complete = 0;
    return OPT_PENALTY_DB;
  }
  return f;
}

/* The objective of one design (raw: not yet quantised). */
static double eval_design(opt_run *o, const opt_design *raw)
{
  o->calls++;
  if (o->calls > o->max_calls && o->stop == STOP_NONE) o->stop = STOP_CALLS;
  if (o->stop != STOP_NONE) return OPT_PENALTY_DB;
  opt_key k = design_key(raw);
  opt_design d = design_from_key(&k);
  opt_eval_rec *prev = find_eval(o, &k);
  if (prev) return prev->e.objective;
  if (o->sub_budget > 0 && o->sim_designs - o->sub_start >= o->sub_budget) {
    o->sub_stop = 1;
    return OPT_PENALTY_DB;
  }

  double t0 = gs_monotonic_s();
  gs_error e;
  gs_error_clear(&e);
  design_apply(&o->base, &d, o->dp);
  con_values con;
  char status[128];
  double f;
  int feasible = 0;
  gs_status st = con_evaluate(o->dp, o->max_load, o->s.static_fn, o->s.static_ctx, &con, &e);
  if (st != GS_OK && !is_result_failure(st)) {
    set_fatal(o, st, &e);
    return OPT_PENALTY_DB;
  }
  if (st != GS_OK) {
    snprintf(status, sizeof status, "%s %.100s", outcome_words[OPT_OUTCOME_STATIC_FAILED], e.msg);
    f = OPT_PENALTY_DB + o->base.design.failure_penalty;
  } else if (!con.feasible) {
    int len = snprintf(status, sizeof status, "%s", outcome_words[OPT_OUTCOME_INFEASIBLE]);
    for (int i = 0; i < CON_COUNT && len < (int)sizeof status; i++)
      if (con.set[i] && (con.g[i] > 0.0 || (i == CON_SPAN && con.g[i] >= 0.0)))
        len += snprintf(status + len, sizeof status - (size_t)len, " %s", con_name(i));
    f = OPT_PENALTY_DB + OPT_PENALTY_SLOPE_DB * con.violation;
  } else {
    if (o->sim_designs >= o->max_evals) {
      o->stop = STOP_BUDGET;
      return OPT_PENALTY_DB;
    }
    if (o->base.design.max_time > 0.0 && o->sim_time >= o->base.design.max_time) {
      o->stop = STOP_TIME;
      return OPT_PENALTY_DB;
    }
    int complete = 0;
    f = eval_points(o, &d, &k, status, sizeof status, &complete);
    if (!complete) return OPT_PENALTY_DB;
    feasible = 1;
    o->sim_designs++;
  }
  if (!isfinite(f)) f = OPT_PENALTY_DB + o->base.design.failure_penalty;

  if (o->nevals == o->cap) {
    int cap = 2 * o->cap;
    opt_eval_rec *n = gs_realloc(o->evals, (size_t)cap * sizeof *n);
    if (!n) {
      GS_FAIL(&e, GS_ENOMEM, "optimise: out of memory");
      set_fatal(o, GS_ENOMEM, &e);
      return OPT_PENALTY_DB;
    }
    o->evals = n;
    o->cap = cap;
  }
  opt_eval_rec *rec = &o->evals[o->nevals];
  memset(rec, 0, sizeof *rec);
  rec->d = d;
  rec->e.index = o->nevals;
  rec->e.key = k;
  rec->e.objective = f;
  rec->e.con = con;
  rec->e.feasible = feasible;
  snprintf(rec->e.status, sizeof rec->e.status, "%s", status);
  rec->e.wall_s = gs_monotonic_s() - t0;
  for (int i = 0; i < o->npts; i++) {
    rec->lev[i] = feasible ? o->lev[i] : (double)NAN;
    rec->ok[i] = feasible ? o->ok[i] : 0;
  }
  o->nevals++;
  if (o->s.store) {
    st = store_put_eval(o->s.store, &rec->e, &e);
    if (st != GS_OK) {
      set_fatal(o, st, &e);
      return f;
    }
  }
  if (o->best < 0 || f < o->evals[o->best].e.objective) {
    o->best = o->nevals - 1;
    for (int i = 0; i < o->npts; i++) {
      o->best_level[i] = feasible ? o->lev[i] : (double)NAN;
      o->best_steady[i] = feasible ? o->ok[i] : 0;
    }
  }
  logf_(o, "eval %d [%s] n=%d H=%.4f mm H'=%.4f mm alpha=%.4f deg: %.6f dB (%s)", rec->e.index,
        o->phase, d.n, d.H * 1e3, d.Hp * 1e3, d.alpha * 180.0 / GS_PI, f, status);
  report_progress(o, rec);
  if (cancelled(o) && o->stop == STOP_NONE) o->stop = STOP_CANCEL;
  return f;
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
  double f = eval_design(nl->o, &d);
  if (nl->o->stop != STOP_NONE || nl->o->sub_stop) nlopt_force_stop(nl->opt);
  return f;
}

/* One NLopt problem in the variables var[0..dim-1] from x (unit coords,
 * updated to NLopt's best). */
static gs_status run_nlopt(opt_run *o, nlopt_algorithm alg, int dim, const int *var, int n_fixed,
                           double *x, double *fbest)
{
  const design_params *d = &o->base.design;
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
    set_fatal(o, GS_ENOMEM, &e);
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
    local = nlopt_create(o->local_alg, (unsigned)dim);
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
  o->cur = opt;
  double f = HUGE_VAL;
  nlopt_result r = nlopt_optimize(opt, x, &f);
  o->cur = NULL;
  if (r < 0 && r != NLOPT_FORCED_STOP && r != NLOPT_ROUNDOFF_LIMITED)
    logf_(o, "%s: NLopt %s returned %d (%s)", o->phase, nlopt_algorithm_to_string(alg), (int)r,
          nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "no message");
  else
    logf_(o, "%s: NLopt %s ended (code %d), f = %.6f dB", o->phase,
          nlopt_algorithm_to_string(alg), (int)r, f);
  *fbest = isfinite(f) ? f : HUGE_VAL;
  nlopt_destroy(local);
  nlopt_destroy(opt);
  return GS_OK;
}

/* One continuous problem at arc count n from x (unit coords of the
 * continuous free variables, updated), at most `sub` simulated designs. */
static void sweep_local(opt_run *o, int n, const int *cvar, int m, int sub, double *x,
                        double *fbest)
{
  snprintf(o->phase, sizeof o->phase, "sweep n=%d", n);
  if (m == 0) {
    opt_design d = o->space.start;
    d.n = n;
    *fbest = eval_design(o, &d);
    return;
  }
  o->sub_start = o->sim_designs;
  o->sub_budget = sub;
  o->sub_stop = 0;
  run_nlopt(o, o->alg, m, cvar, n, x, fbest);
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
static double sweep_value(opt_run *o, sweep_memo *mm, int n, const int *cvar, int m,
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
  sweep_local(o, n, cvar, m, sub, x, &f);
  if (mm->solves_left > 1) mm->solves_left--;
  if (o->stop != STOP_NONE) return f; /* not memoised: the run ends */
  mm->solved[i] = 1;
  mm->f[i] = f;
  memcpy(&mm->x[i * OPT_NVAR], x, sizeof x);
  return f;
}

static void strategy_sweep(opt_run *o)
{
  const opt_space *sp = &o->space;
  int cvar[OPT_NVAR], m = 0;
  for (int j = 0; j < sp->nfree; j++)
    if (sp->free_var[j] != OPT_N) cvar[m++] = sp->free_var[j];
  double x0[OPT_NVAR] = {0.5, 0.5, 0.5, 0.5};
  for (int j = 0; j < m; j++) x0[j] = design_to_unit(sp, cvar[j], design_get(&sp->start, cvar[j]));

  if (sp->fixed[OPT_N]) {
    double f;
    sweep_local(o, sp->start.n, cvar, m, o->max_evals, x0, &f);
    return;
  }
  if (m == 0) { /* only n is free: scan it */
    for (int n = (int)sp->lo[OPT_N]; n <= (int)sp->hi[OPT_N] && o->stop == STOP_NONE; n++) {
      double f;
      sweep_local(o, n, cvar, 0, 0, x0, &f);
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
    set_fatal(o, GS_ENOMEM, &e);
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
    double fc = sweep_value(o, &mm, c, cvar, m, x0);
    if (o->stop != STOP_NONE) break;
    double fd = sweep_value(o, &mm, d, cvar, m, x0);
    if (fc <= fd) b = d;
    else a = c;
  }
  for (int n = a; n <= b && o->stop == STOP_NONE; n++) sweep_value(o, &mm, n, cvar, m, x0);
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
      sweep_value(o, &mm, mm.n0 + j, cvar, m, x0);
      moved = 1;
    }
    if (!moved) break;
  }

cleanup:
  gs_free(mm.solved);
  gs_free(mm.f);
  gs_free(mm.x);
}

static void strategy_global(opt_run *o)
{
  const opt_space *sp = &o->space;
  snprintf(o->phase, sizeof o->phase, "global");
  if (sp->nfree == 0) {
    eval_design(o, &sp->start);
    return;
  }
  double x[OPT_NVAR], f;
  for (int j = 0; j < sp->nfree; j++)
    x[j] = design_to_unit(sp, sp->free_var[j], design_get(&sp->start, sp->free_var[j]));
  run_nlopt(o, o->alg, sp->nfree, sp->free_var, -1, x, &f);
}

/* ---- one design at a time, for the staged strategy (optim/stage.h) ---- */

gs_status opt_begin(opt_run *o, gs_error *err)
{
  o->t0 = gs_monotonic_s();
  gs_status st = rigid_baseline(o);
  if (st != GS_OK && err) {
    if (o->stop == STOP_FATAL) *err = o->ferr;
    else GS_FAIL(err, GS_EINTR, "optimise: interrupted");
  }
  return st;
}

gs_status opt_check(opt_run *o, const opt_design *d, int *feasible, gs_error *err)
{
  *feasible = 0;
  opt_key k = design_key(d);
  const opt_eval_rec *prev = find_eval(o, &k);
  if (prev) {
    *feasible = prev->e.feasible;
    return GS_OK;
  }
  opt_design q = design_from_key(&k);
  design_apply(&o->base, &q, o->dp);
  con_values con;
  gs_error e;
  gs_error_clear(&e);
  gs_status st = con_evaluate(o->dp, o->max_load, o->s.static_fn, o->s.static_ctx, &con, &e);
  if (st != GS_OK && !is_result_failure(st)) {
    if (err) *err = e;
    return st;
  }
  *feasible = st == GS_OK && con.feasible;
  return GS_OK;
}

void opt_set_budget(opt_run *o, int designs)
{
  o->max_evals = o->sim_designs + (designs > 0 ? designs : 0);
}

void opt_set_phase(opt_run *o, const char *phase)
{
  snprintf(o->phase, sizeof o->phase, "%s", phase);
}

gs_status opt_evaluate(opt_run *o, const opt_design *d, opt_eval_info *info, gs_error *err)
{
  memset(info, 0, sizeof *info);
  int before = o->nevals;
  double f = eval_design(o, d);
  opt_key k = design_key(d);
  const opt_eval_rec *r = find_eval(o, &k);
  if (!r) {
    info->objective = f;
    if (o->stop == STOP_FATAL) {
      if (err) *err = o->ferr;
      return o->fatal != GS_OK ? o->fatal : GS_EINTERNAL;
    }
    if (o->stop == STOP_CANCEL || cancelled(o))
      return GS_FAIL(err, GS_EINTR, "optimise: interrupted");
    return GS_FAIL(err, GS_EINTERNAL, "optimise: %s before the design was evaluated",
                   stop_text(o->stop));
  }
  info->complete = 1;
  info->is_new = o->nevals > before;
  info->d = r->d;
  info->objective = r->e.objective;
  info->feasible = r->e.feasible;
  info->con = r->e.con;
  snprintf(info->status, sizeof info->status, "%s", r->e.status);
  info->outcome = opt_outcome_of(r->e.status);
  for (int i = 0; i < o->npts; i++) {
    info->level_dB[i] = r->lev[i];
    info->steady[i] = r->ok[i];
  }
  return GS_OK;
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

static const char *stop_text(int stop)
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
  gs_status st = rigid_baseline(o);
  if (st == GS_OK) {
    if (o->base.design.strategy == INT_GLOBAL) strategy_global(o);
    else strategy_sweep(o);
  }
  if (o->stop == STOP_NONE && cancelled(o)) o->stop = STOP_CANCEL;

  res->evaluations = o->nevals;
  res->simulated_designs = o->sim_designs;
  res->simulations = o->simulations;
  res->served = o->served;
  res->interrupted = o->stop == STOP_CANCEL;
  snprintf(res->stop_reason, sizeof res->stop_reason, "%s", stop_text(o->stop));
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
  logf_(o, "stop: %s; %d evaluations (%d simulated designs), %d simulations run, %d served "
        "from the store", res->stop_reason, o->nevals, o->sim_designs, o->simulations, o->served);
  if (o->stop == STOP_FATAL) {
    if (err) *err = o->ferr;
    return o->fatal != GS_OK ? o->fatal : GS_EINTERNAL;
  }
  if (o->stop == STOP_CANCEL) return GS_FAIL(err, GS_EINTR, "optimise: interrupted");
  return GS_OK;
}

/* ---- outputs ------------------------------------------------------------ */

static void csv_real(FILE *f, double v)
{
  if (isfinite(v)) fprintf(f, ",%.10g", v);
  else fputs(",", f);
}

int opt_history_critical(const gs_params *p)
{
  return p->design.critical_speed_margin > 0.0 && p->rotor.mass > 0.0;
}

void opt_history_header(FILE *f, int critical)
{
  fputs("index,n,H_mm,Hp_mm,alpha_deg,objective_dB", f);
  for (int i = 0; i < CON_STORED; i++) fprintf(f, ",g_%s", con_name(i));
  if (critical) fprintf(f, ",g_%s", con_name(CON_CRITICAL));
  /* names of docs/model.md section 14 */
  fputs(",k_radial_N_per_m,static_deflection_um,beam_stress_checked_MPa,feasible,status", f);
}

void opt_history_row(FILE *f, int index, const opt_design *d, double objective,
                     const con_values *con, int critical, int feasible, const char *status)
{
  fprintf(f, "%d,%d,%.4f,%.4f,%.4f", index, d->n, d->H * 1e3, d->Hp * 1e3,
          d->alpha * 180.0 / GS_PI);
  csv_real(f, objective);
  for (int i = 0; i < CON_STORED; i++) csv_real(f, con->set[i] ? con->g[i] : (double)NAN);
  if (critical) csv_real(f, con->set[CON_CRITICAL] ? con->g[CON_CRITICAL] : (double)NAN);
  const opt_static *s = &con->st;
  csv_real(f, con->static_done ? s->k_radial : (double)NAN);
  csv_real(f, con->static_done ? s->deflection * 1e6 : (double)NAN);
  csv_real(f, con->static_done ? s->stress_max * 1e-6 : (double)NAN);
  fprintf(f, ",%d,\"", feasible);
  for (const char *c = status; *c; c++) {
    if (*c == '"') fputc('"', f);
    fputc(*c == '\n' ? ' ' : *c, f);
  }
  fputc('"', f);
}

gs_status opt_write_history(const opt_run *o, const char *path, gs_error *err)
{
  /* atomic (src/io/fileio.h): a failed write leaves the previous file whole */
  fileio_atomic *a = fileio_open(path, err);
  if (!a) return err ? err->code : GS_EIO;
  FILE *f = fileio_file(a);
  const int critical = opt_history_critical(&o->base);
  opt_history_header(f, critical);
  fputc('\n', f);
  for (int k = 0; k < o->nevals; k++) {
    const opt_eval_rec *r = &o->evals[k];
    opt_history_row(f, r->e.index, &r->d, r->e.objective, &r->e.con, critical, r->e.feasible,
                    r->e.status);
    fputc('\n', f);
  }
  return fileio_commit(a, err);
}

json_t *opt_json_real(double v)
{
  return isfinite(v) ? json_real(v) : json_null();
}

json_t *opt_json_design(const opt_design *d)
{
  json_t *o = json_object();
  opt_key k = design_key(d);
  json_object_set_new(o, "arc_count", json_integer(d->n));
  json_object_set_new(o, "beam_thickness_mm", json_real(design_key_value(&k, OPT_H)));
  json_object_set_new(o, "groove_gap_mm", json_real(design_key_value(&k, OPT_HP)));
  json_object_set_new(o, "transition_angle_deg", json_real(design_key_value(&k, OPT_ALPHA)));
  return o;
}

gs_status opt_json_write(json_t *j, const char *path, gs_error *err)
{
  fileio_atomic *a = fileio_open(path, err);
  if (!a) {
    json_decref(j);
    return err ? err->code : GS_EIO;
  }
  int rc = json_dumpf(j, fileio_file(a), JSON_INDENT(2) | JSON_REAL_PRECISION(17));
  json_decref(j);
  if (rc != 0 || fputc('\n', fileio_file(a)) == EOF) {
    fileio_abort(a);
    return GS_FAIL(err, GS_EIO, "%s: cannot write", path);
  }
  return fileio_commit(a, err);
}

/* best.json's "constraints": each evaluated constraint as con_describe
 * states it, and the static response with the load case it is taken at. */
json_t *opt_json_constraints(const gs_params *base, const opt_design *d, const con_values *cv)
{
  json_t *c = json_object();
  gs_params *p = gs_malloc(sizeof *p);
  if (!c || !p) {
    gs_free(p);
    return c;
  }
  design_apply(base, d, p);
  const double fmax = con_max_load(p);
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc cd;
    if (!con_describe(p, fmax, cv, i, &cd)) continue;
    json_t *q = json_object();
    json_object_set_new(q, "requirement", json_string(cd.requirement));
    json_object_set_new(q, "value", opt_json_real(cd.value));
    json_object_set_new(q, "limit", opt_json_real(cd.limit));
    json_object_set_new(q, "unit", json_string(cd.unit));
    json_object_set_new(q, "limit_kind", json_string(cd.upper ? "upper" : "lower"));
    json_object_set_new(q, "load_case", json_string(cd.load_case));
    json_object_set_new(q, "pass", json_boolean(cd.pass));
    json_object_set_new(q, "margin_percent", opt_json_real(cd.margin_pct));
    json_object_set_new(q, "active", json_boolean(cd.active));
    json_object_set_new(q, "g", opt_json_real(cv->g[i]));
    json_object_set_new(c, con_name(i), q);
  }
  if (cv->static_done) {
    json_t *s = json_object();
    char lc[CON_LOAD_CASE];
    snprintf(lc, sizeof lc, "static, F_r = %.6g N (largest envelope load), %.6g r/min, %d slices",
             fmax, p->operating.speed * 30.0 / GS_PI, p->model.slices);
    json_object_set_new(s, "load_case", json_string(lc));
    json_object_set_new(s, "k_radial_N_per_m", opt_json_real(cv->st.k_radial));
    json_object_set_new(s, "static_deflection_um", opt_json_real(cv->st.deflection * 1e6));
    /* names of docs/model.md section "Beam stress and deflection" */
    json_object_set_new(s, "beam_stress_checked_MPa", opt_json_real(cv->st.stress_max * 1e-6));
    json_object_set_new(s, "design_stress_MPa",
                        opt_json_real(cv->st.stress_max * p->design.dynamic_factor * 1e-6));
    json_object_set_new(c, "static", s);
  }
  gs_free(p);
  return c;
}

/* The objective's aggregation of L over the points where ok (NaN when none
 * or it fails); a robust objective aggregates its nominal levels as the
 * energy mean. */
static double agg_levels(const gs_params *p, int n, const double *L, const int *ok,
                         const double *w0)
{
  double LL[GS_MAX_ENVELOPE], w[GS_MAX_ENVELOPE];
  int any = 0;
  for (int i = 0; i < n; i++) {
    w[i] = ok[i] && isfinite(L[i]) && w0[i] > 0.0 ? w0[i] : 0.0;
    LL[i] = w[i] > 0.0 ? L[i] : 0.0;
    any |= w[i] > 0.0;
  }
  if (!any) return (double)NAN;
  objective_kind k = p->design.objective == OBJ_ROBUST ? OBJ_ENERGY_MEAN : p->design.objective;
  double f = (double)NAN;
  gs_error e;
  gs_error_clear(&e);
  return obj_aggregate(k, p->design.kappa, n, LL, w, &f, &e) == GS_OK ? f : (double)NAN;
}

/* best.json's "verdict" of any strategy (the staged one writes its own,
 * the same fields, with the seed's design): the objective's aggregation of
 * the GES and of the rigid levels over the points steady on both, and each
 * point, decided by verdict_make at the run's window. */
static json_t *opt_json_verdict(const opt_run *o, const opt_result *res)
{
  const gs_params *p = &o->base;
  const int n = res->point_count < GS_MAX_ENVELOPE ? res->point_count : GS_MAX_ENVELOPE;
  double lg[GS_MAX_ENVELOPE], lr[GS_MAX_ENVELOPE], w[GS_MAX_ENVELOPE];
  int ok[GS_MAX_ENVELOPE];
  for (int i = 0; i < n; i++) {
    const opt_point_report *q = &res->point[i];
    lg[i] = q->steady ? q->level_dB : (double)NAN;
    lr[i] = q->rigid_steady ? q->rigid_level_dB : (double)NAN;
    w[i] = q->weight;
    ok[i] = q->steady && q->rigid_steady;
  }
  const double S = verdict_difference_scatter(p->design.level_scatter, p->steady.measure_revolutions);
  const double fg = agg_levels(p, n, lg, ok, w), fr = agg_levels(p, n, lr, ok, w);
  verdict v;
  verdict_make(fg - fr, S, "the rigid support", &v);
  json_t *j = verdict_json(&v);
  if (!j) return NULL;
  json_object_set_new(j, "window_revolutions", opt_json_real(p->steady.measure_revolutions));
  json_object_set_new(j, "rigid_objective_dB", opt_json_real(fr));
  json_t *pv = json_array();
  for (int i = 0; i < n; i++) {
    verdict vp;
    verdict_make(lg[i] - lr[i], S, "the rigid support", &vp);
    json_t *q = verdict_json(&vp);
    if (!q) continue;
    json_object_set_new(q, "radial_load_N", json_real(res->point[i].load));
    json_object_set_new(q, "speed_rpm", json_real(res->point[i].speed * 60.0 / (2.0 * GS_PI)));
    json_object_set_new(q, "level_dB", opt_json_real(lg[i]));
    json_object_set_new(q, "rigid_level_dB", opt_json_real(lr[i]));
    json_array_append_new(pv, q);
  }
  json_object_set_new(j, "points", pv);
  return j;
}

/* best.json's "at_bound": the free variables within VERDICT_BOUND_FRAC of
 * a bound (verdict_at_bound), each with the bound and the words. */
json_t *opt_json_at_bound(const opt_space *sp, const opt_design *d)
{
  verdict_bound b[OPT_NVAR];
  int m = verdict_at_bound(sp, d, b);
  json_t *a = json_array();
  for (int i = 0; a && i < m; i++) {
    char w[VERDICT_WORDS];
    verdict_bound_words(&b[i], w, sizeof w);
    json_t *q = json_object();
    json_object_set_new(q, "variable", json_string(b[i].name));
    json_object_set_new(q, "side", json_string(b[i].side < 0 ? "lower" : "upper"));
    json_object_set_new(q, "value", opt_json_real(b[i].value));
    json_object_set_new(q, "bound", opt_json_real(b[i].bound));
    json_object_set_new(q, "unit", json_string(b[i].unit));
    json_object_set_new(q, "key", json_string(b[i].key));
    json_object_set_new(q, "words", json_string(w));
    json_array_append_new(a, q);
  }
  return a;
}

gs_status opt_json_amend(const char *path, const char *key, json_t *val, gs_error *err)
{
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  if (!j) {
    json_decref(val);
    return GS_FAIL(err, GS_EIO, "%s: cannot read back: %s", path, je.text);
  }
  if (json_object_set_new(j, key, val) != 0) {
    json_decref(j);
    return GS_FAIL(err, GS_ENOMEM, "%s: out of memory", path);
  }
  return opt_json_write(j, path, err);
}

gs_status opt_write_best(const opt_run *o, const opt_result *res, const char *path,
                         gs_error *err)
{
  json_t *j = json_object();
  json_object_set_new(j, "design", opt_json_design(&res->best));
  json_object_set_new(j, "found", json_boolean(res->found));
  json_object_set_new(j, "objective_dB", opt_json_real(res->objective));
  json_object_set_new(j, "objective", json_string(obj_kind_name(o->base.design.objective)));
  json_object_set_new(j, "relative_to_rigid", json_boolean(o->base.design.relative_to_rigid));
  {
    json_t *mf = json_object();
    json_object_set_new(mf, "ring_flexure", json_string(ring_flexure_name(o->base.ring.flexure)));
    json_object_set_new(mf, "ges_coupling", json_string(ges_coupling_name(o->base.ges.coupling)));
    json_object_set_new(j, "model_form", mf);
  }
  json_object_set_new(j, "feasible", json_boolean(res->feasible));
  json_object_set_new(j, "status", json_string(res->status));
  json_object_set_new(j, "evaluations", json_integer(res->evaluations));
  json_object_set_new(j, "simulated_designs", json_integer(res->simulated_designs));
  json_object_set_new(j, "simulations_run", json_integer(res->simulations));
  json_object_set_new(j, "served_from_store", json_integer(res->served));
  json_object_set_new(j, "interrupted", json_boolean(res->interrupted));
  json_object_set_new(j, "stop_reason", json_string(res->stop_reason));
  json_object_set_new(j, "strategy",
                      json_string(o->base.design.strategy == INT_GLOBAL   ? "global"
                                  : o->base.design.strategy == INT_STAGED ? "staged"
                                                                          : "sweep"));
  json_object_set_new(j, "algorithm", json_string(nlopt_algorithm_to_string(o->alg)));
  json_t *pts = json_array();
  for (int i = 0; i < res->point_count; i++) {
    const opt_point_report *p = &res->point[i];
    json_t *q = json_object();
    json_object_set_new(q, "radial_load_N", json_real(p->load));
    json_object_set_new(q, "speed_rpm", json_real(p->speed * 60.0 / (2.0 * GS_PI)));
    json_object_set_new(q, "weight", json_real(p->weight));
    json_object_set_new(q, "level_dB", opt_json_real(p->level_dB));
    json_object_set_new(q, "steady", json_boolean(p->steady));
    json_object_set_new(q, "rigid_level_dB", opt_json_real(p->rigid_level_dB));
    json_object_set_new(q, "rigid_steady", json_boolean(p->rigid_steady));
    json_object_set_new(q, "difference_dB", opt_json_real(p->level_dB - p->rigid_level_dB));
    json_array_append_new(pts, q);
  }
  json_object_set_new(j, "points", pts);
  if (res->point_count > 0) json_object_set_new(j, "verdict", opt_json_verdict(o, res));
  json_object_set_new(j, "constraints", opt_json_constraints(&o->base, &res->best, &res->con));
  json_object_set_new(j, "at_bound", opt_json_at_bound(&o->space, &res->best));
  if (res->found && o->base.rotor.mass > 0.0) {
    /* the chosen design's stiffness chain and critical speeds at every
     * envelope point (solve/rotor_chain.h); a chain that cannot be
     * computed is named, not fatal */
    gs_params q;
    design_apply(&o->base, &res->best, &q);
    json_t *rj = NULL;
    gs_error re;
    gs_error_clear(&re);
    gs_status rst = rotor_chain_json(&q, 0, &rj, &re);
    if (rst == GS_ENOMEM) {
      json_decref(j);
      return GS_FAIL(err, GS_ENOMEM, "best.json: out of memory");
    }
    if (rst != GS_OK) rj = json_pack("{s:s}", "error", re.msg);
    json_object_set_new(j, "rotor", rj);
  }
  return opt_json_write(j, path, err);
}
