/*
 * eval.c - the evaluation engine of the outer loop: a design through the
 * constraints and its points (the point service, points.h: the store, the
 * parallel simulations, the failed-point rule) to its objective
 * (run_points, eval_points, opt_eval_design), and one design at a time for
 * the staged strategy (opt_begin / opt_evaluate / opt_check; see opt.h).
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

int opt_cancelled(const opt_run *o)
{
  return o->s.cancel && *o->s.cancel;
}

void opt_set_fatal(opt_run *o, gs_status st, const gs_error *e)
{
  if (o->stop == STOP_FATAL) return;
  o->stop = STOP_FATAL;
  o->fatal = st;
  o->ferr = *e;
  if (o->ferr.code == GS_OK) o->ferr.code = st;
}

/* A status that is a property of the design or point (recorded as a failed
 * result) rather than of the run: par.h's rule. */
int opt_is_result_failure(gs_status st)
{
  return par_is_result_failure(st);
}

/* Answer o->items[0..count-1] (keys[i]: item i's design key) into o->ans
 * through the point service (points.h: the store, the parallel runs, the
 * failed-point rule) and count them.  Returns 1 when every item has an
 * answer, 0 when interrupted or failed fatally (o->stop says which). */
static int run_points(opt_run *o, int count, const opt_key *keys)
{
  gs_error e;
  gs_error_clear(&e);
  points_stats ps;
  gs_status st = points_evaluate(o->par, o->s.store, count, o->items, keys, o->ans, &ps, NULL,
                                 NULL, &e);
  o->served += ps.served;
  o->simulations += ps.simulated;
  o->sim_wall += ps.par_wall_s;
  o->sim_time += ps.run_wall_s / par_workers(o->par);
  if (st == GS_EINTR) {
    if (o->stop == STOP_NONE) o->stop = STOP_CANCEL;
    return 0;
  }
  if (st != GS_OK) {
    opt_set_fatal(o, st, &e);
    return 0;
  }
  return 1;
}

/* o's weights and log lines from its rigid levels (o->rigid_level,
 * o->rigid_steady; why[i] the reason a point is not steady): a relative
 * objective leaves out the points whose rigid run failed.  GS_OK, or
 * GS_ESOLVER (fatal) when no point is left. */
static gs_status rigid_weights(opt_run *o, const char *const *why)
{
  int any = 0;
  for (int i = 0; i < o->npts; i++) {
    if (!o->rigid_steady[i])
      opt_log(o, "rigid support, point %d (%g N, %g rad/s): not steady: %s", i + 1,
            o->pts[i].radial_load, o->pts[i].speed, why[i]);
    if (o->base.design.relative_to_rigid && !o->rigid_steady[i]) o->w[i] = 0.0;
    if (o->w[i] > 0.0) any = 1;
    opt_log(o, "rigid support, point %d: level %.4f dB", i + 1, o->rigid_level[i]);
  }
  if (!any) {
    gs_error e;
    GS_FAIL(&e, GS_ESOLVER,
            "optimise: the rigid-support run failed at every envelope point, so the "
            "relative objective is undefined (see log.txt)");
    opt_set_fatal(o, GS_ESOLVER, &e);
    return GS_ESOLVER;
  }
  return GS_OK;
}

gs_status opt_rigid_baseline(opt_run *o)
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
  const char *why[GS_MAX_ENVELOPE];
  for (int i = 0; i < o->npts; i++) {
    o->rigid_steady[i] = o->ans[i].r.steady;
    o->rigid_level[i] = o->ans[i].r.steady ? o->ans[i].r.level_dB : (double)NAN;
    why[i] = o->ans[i].r.reason;
  }
  return rigid_weights(o, why);
}

gs_status opt_begin_shared(opt_run *o, const opt_run *from, gs_error *err)
{
  o->t0 = gs_monotonic_s();
  snprintf(o->phase, sizeof o->phase, "rigid");
  if (from->npts != o->npts)
    return GS_FAIL(err, GS_EINTERNAL, "optimise: a shared rigid baseline of %d points for %d",
                   from->npts, o->npts);
  const char *why[GS_MAX_ENVELOPE];
  for (int i = 0; i < o->npts; i++) {
    o->rigid_steady[i] = from->rigid_steady[i];
    o->rigid_level[i] = from->rigid_level[i];
    why[i] = "(the shared rigid run's)";
  }
  gs_status st = rigid_weights(o, why);
  if (st != GS_OK && err) *err = o->ferr;
  return st;
}

static opt_eval_rec *find_eval(opt_run *o, const opt_key *k)
{
  int i = opt_key_map_find(&o->eval_map, k);
  return i >= 0 ? &o->evals[i] : NULL;
}

/* The constraints of the design at key k (its parameters in o->dp) into
 * *c, *st and msg: opt_check's when it checked k, else evaluated now (and
 * kept, when keep, for the evaluation that follows a check).  GS_OK, or a
 * fatal status of the static evaluator (in *e; nothing kept). */
static gs_status constraints_of(opt_run *o, const opt_key *k, int keep, con_values *c,
                                gs_status *st, char *msg, size_t len, gs_error *e)
{
  int i = opt_key_map_find(&o->check_map, k);
  if (i >= 0) {
    *c = o->checks[i].con;
    *st = o->checks[i].st;
    snprintf(msg, len, "%s", o->checks[i].msg);
    return GS_OK;
  }
  memset(c, 0, sizeof *c);
  *st = con_evaluate(o->dp, o->max_load, o->s.static_fn, o->s.static_ctx, c, e);
  if (*st != GS_OK && !opt_is_result_failure(*st)) return *st;
  /* the status words keep 100 characters of it (truncated on purpose) */
  const char *w = *st != GS_OK ? e->msg : "";
  size_t n = strlen(w) < len - 1 ? strlen(w) : len - 1;
  memcpy(msg, w, n);
  msg[n] = '\0';
  if (!keep) return GS_OK;
  if (o->nchecks == o->check_cap) {
    int cap = o->check_cap ? 2 * o->check_cap : 64;
    opt_check_rec *grown = gs_realloc(o->checks, (size_t)cap * sizeof *grown);
    if (!grown) return GS_OK; /* not kept: evaluated again when needed */
    o->checks = grown;
    o->check_cap = cap;
  }
  opt_check_rec *r = &o->checks[o->nchecks];
  r->key = *k;
  r->st = *st;
  snprintf(r->msg, sizeof r->msg, "%s", msg);
  r->con = *c;
  if (opt_key_map_put(&o->check_map, k, o->nchecks) == 0) o->nchecks++;
  return GS_OK;
}

static void report_progress(opt_run *o, const opt_eval_rec *last)
{
  if (!o->s.progress) return;
  opt_progress p;
  memset(&p, 0, sizeof p);
  p.evaluations = o->nevals;
  p.simulated_designs = o->pg_total > 0 ? o->sim_designs - o->pg_base : o->sim_designs;
  p.max_evaluations = o->pg_total > 0 ? o->pg_total : o->max_evals;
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
  double left_evals = (double)(p.max_evaluations - p.simulated_designs) * p.sec_per_eval;
  if (left_evals < 0.0) left_evals = 0.0;
  double max_time = o->base.design.max_time;
  p.time_left_s = left_evals;
  if (max_time > 0.0 && max_time - o->sim_time < left_evals) p.time_left_s = max_time - o->sim_time;
  if (p.time_left_s < 0.0) p.time_left_s = 0.0;
  p.phase = o->phase;
  o->s.progress(o->s.cb_ctx, &p);
}

/* The first words of the status of each opt_outcome, as opt_levels_objective
 * and opt_eval_design write them. */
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

const char *opt_outcome_detail(const char *status)
{
  for (int i = OPT_OUTCOME_PARTIAL; i <= OPT_OUTCOME_INFEASIBLE; i++) {
    const size_t n = strlen(outcome_words[i]);
    if (!strncmp(status, outcome_words[i], n)) return status + n + (status[n] == ' ');
  }
  return status;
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
    const sim_result *r = &o->ans[i].r;
    o->ok[i] = r->steady && isfinite(r->level_dB);
    o->lev[i] = o->ok[i] ? r->level_dB : (double)NAN;
    why[i] = r->reason;
  }
  gs_error e;
  gs_error_clear(&e);
  double f = 0.0;
  if (objective_of_levels(o, o->lev, o->ok, why, o->L, &f, status, status_len, &e) != GS_OK) {
    opt_set_fatal(o, e.code, &e);
    *complete = 0;
    return OPT_PENALTY_DB;
  }
  return f;
}

/* Append the evaluation of d (key k; objective f, constraints con,
 * feasible, status, begun at monotonic t0) to o->evals, put it into the
 * store and update the best design.  Returns its record, or NULL after a
 * fatal error (memory, store) with what opt_eval_design returns then in
 * *ret. */
static opt_eval_rec *record_eval(opt_run *o, const opt_design *d, const opt_key *k, double f,
                                 const con_values *con, int feasible, const char *status,
                                 double t0, double *ret)
{
  gs_error e;
  gs_error_clear(&e);
  if (o->nevals == o->cap) {
    int cap = 2 * o->cap;
    opt_eval_rec *n = gs_realloc(o->evals, (size_t)cap * sizeof *n);
    if (!n) {
      GS_FAIL(&e, GS_ENOMEM, "optimise: out of memory");
      opt_set_fatal(o, GS_ENOMEM, &e);
      *ret = OPT_PENALTY_DB;
      return NULL;
    }
    o->evals = n;
    o->cap = cap;
  }
  opt_eval_rec *rec = &o->evals[o->nevals];
  memset(rec, 0, sizeof *rec);
  rec->d = *d;
  rec->e.index = o->nevals;
  rec->e.key = *k;
  rec->e.objective = f;
  rec->e.con = *con;
  rec->e.feasible = feasible;
  snprintf(rec->e.status, sizeof rec->e.status, "%s", status);
  rec->e.wall_s = gs_monotonic_s() - t0;
  for (int i = 0; i < o->npts; i++) {
    rec->lev[i] = feasible ? o->lev[i] : (double)NAN;
    rec->ok[i] = feasible ? o->ok[i] : 0;
  }
  if (opt_key_map_put(&o->eval_map, k, o->nevals) != 0) {
    GS_FAIL(&e, GS_ENOMEM, "optimise: out of memory");
    opt_set_fatal(o, GS_ENOMEM, &e);
    *ret = OPT_PENALTY_DB;
    return NULL;
  }
  o->nevals++;
  if (o->s.store) {
    gs_status st = store_put_eval(o->s.store, &rec->e, &e);
    if (st != GS_OK) {
      opt_set_fatal(o, st, &e);
      *ret = f;
      return NULL;
    }
  }
  if (o->best < 0 || f < o->evals[o->best].e.objective) {
    o->best = o->nevals - 1;
    for (int i = 0; i < o->npts; i++) {
      o->best_level[i] = feasible ? o->lev[i] : (double)NAN;
      o->best_steady[i] = feasible ? o->ok[i] : 0;
    }
  }
  return rec;
}

const opt_eval_rec *opt_eval_design(opt_run *o, const opt_design *raw, double *ret)
{
  *ret = OPT_PENALTY_DB;
  o->calls++;
  if (o->calls > o->max_calls && o->stop == STOP_NONE) o->stop = STOP_CALLS;
  if (o->stop != STOP_NONE) return NULL;
  opt_key k = design_key(raw);
  opt_design d = design_from_key(&k);
  const opt_eval_rec *prev = find_eval(o, &k);
  if (prev) {
    *ret = prev->e.objective;
    return prev;
  }
  if (o->sub_budget > 0 && o->sim_designs - o->sub_start >= o->sub_budget) {
    o->sub_stop = 1;
    return NULL;
  }

  double t0 = gs_monotonic_s();
  gs_error e;
  gs_error_clear(&e);
  design_apply(&o->base, &d, o->dp);
  con_values con;
  char status[128], why[104];
  double f;
  int feasible = 0;
  gs_status st;
  gs_status fst = constraints_of(o, &k, 0, &con, &st, why, sizeof why, &e);
  if (fst != GS_OK) {
    opt_set_fatal(o, fst, &e);
    return NULL;
  }
  if (st != GS_OK) {
    snprintf(status, sizeof status, "%s %.100s", outcome_words[OPT_OUTCOME_STATIC_FAILED], why);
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
      return NULL;
    }
    if (o->base.design.max_time > 0.0 && o->sim_time >= o->base.design.max_time) {
      o->stop = STOP_TIME;
      return NULL;
    }
    int complete = 0;
    f = eval_points(o, &d, &k, status, sizeof status, &complete);
    if (!complete) return NULL;
    feasible = 1;
    o->sim_designs++;
  }
  if (!isfinite(f)) f = OPT_PENALTY_DB + o->base.design.failure_penalty;

  opt_eval_rec *rec = record_eval(o, &d, &k, f, &con, feasible, status, t0, &f);
  *ret = f;
  if (!rec) return NULL;
  opt_log(o, "eval %d [%s] n=%d H=%.4f mm H'=%.4f mm alpha=%.4f deg: %.6f dB (%s)", rec->e.index,
          o->phase, d.n, d.H * 1e3, d.Hp * 1e3, d.alpha * 180.0 / GS_PI, f, status);
  report_progress(o, rec);
  if (opt_cancelled(o) && o->stop == STOP_NONE) o->stop = STOP_CANCEL;
  return rec;
}

/* ---- one design at a time, for the staged strategy (optim/stage.h) ---- */

gs_status opt_begin(opt_run *o, gs_error *err)
{
  o->t0 = gs_monotonic_s();
  gs_status st = opt_rigid_baseline(o);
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
  gs_status st;
  char why[104];
  /* kept: the evaluation of this design that may follow takes them */
  gs_status fst = constraints_of(o, &k, 1, &con, &st, why, sizeof why, &e);
  if (fst != GS_OK) {
    if (err) *err = e;
    return fst;
  }
  *feasible = st == GS_OK && con.feasible;
  return GS_OK;
}

void opt_set_budget(opt_run *o, int designs)
{
  o->max_evals = o->sim_designs + (designs > 0 ? designs : 0);
}

void opt_set_progress(opt_run *o, int designs)
{
  o->pg_base = o->sim_designs;
  o->pg_total = designs > 0 ? designs : 0;
}

void opt_set_phase(opt_run *o, const char *phase)
{
  snprintf(o->phase, sizeof o->phase, "%s", phase);
}

gs_status opt_evaluate(opt_run *o, const opt_design *d, opt_eval_info *info, gs_error *err)
{
  memset(info, 0, sizeof *info);
  int before = o->nevals;
  double f;
  const opt_eval_rec *r = opt_eval_design(o, d, &f);
  if (!r) {
    /* a design evaluated before the run stopped still has its record */
    opt_key k = design_key(d);
    r = find_eval(o, &k);
  }
  if (!r) {
    info->objective = f;
    if (o->stop == STOP_FATAL) {
      if (err) *err = o->ferr;
      return o->fatal != GS_OK ? o->fatal : GS_EINTERNAL;
    }
    if (o->stop == STOP_CANCEL || opt_cancelled(o))
      return GS_FAIL(err, GS_EINTR, "optimise: interrupted");
    return GS_FAIL(err, GS_EINTERNAL, "optimise: %s before the design was evaluated",
                   opt_stop_text(o->stop));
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

