/*
 * stage.c - the staged outer loop: screening, Gaussian-process search,
 * confirmation, the verdict against the rigid support and the model-form
 * spread's bookkeeping (see stage.h); its outputs (history.csv, best.json)
 * are in stage_io.c, the shared structures in stage_impl.h.
 */
#include "optim/stage_impl.h"
#include "base/units.h"

#include "base/alloc.h"
#include "base/util.h"
#include "io/config.h"
#include "io/fileio.h"
#include "optim/gp.h"
#include "signal/objective.h"
#include "optim/sample.h"

#include <jansson.h>
#include <math.h>
#include <nlopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>


const char *const stage_names[STAGE_COUNT] = {"screen", "search", "confirm"};


/* design.max_time_s (0: none) is checked between designs, never inside one:
 * a stage that reaches it ends there and says so. */
static int time_up(stage_run *r)
{
  double T = r->base->design.max_time;
  if (T > 0.0 && gs_monotonic_s() - r->t_start >= T) r->out_of_time = 1;
  return r->out_of_time;
}

static void slog(stage_run *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void slog(stage_run *r, const char *fmt, ...)
{
  if (!r->s.log) return;
  char line[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  r->s.log(r->s.cb_ctx, line);
}

const gs_params *stage_confirm_params(const stage_run *r)
{
  return opt_get_params(r->run[RUN_CONFIRM]);
}

const gs_params *stage_screen_params(const stage_run *r)
{
  return opt_get_params(r->run[RUN_SCREEN]);
}

opt_design stage_seed_design(void)
{
  gs_params dflt;
  cfg_defaults(&dflt);
  opt_design d = {dflt.ges.arc_count, dflt.ges.beam_thickness, dflt.ges.groove_gap,
                  dflt.ges.transition_angle};
  return d;
}

/* The store of fidelity `which` under the model ps (the config, or a
 * scenario of it): the one handed in when the hash is the config's, else
 * DIR/store-<hash>.sqlite, opened into *own. */
static gs_status open_store(stage_run *r, const gs_params *ps, int which, opt_store **own,
                            opt_store **out, gs_error *err)
{
  *out = NULL;
  *r->tmp = *ps;
  fidelity_apply(r->tmp, &r->fid[which]);
  unsigned long long h = cfg_model_hash(r->tmp) ^ r->s.hash_salt;
  if (h == r->cfg_hash) {
    *out = r->s.store;
    return GS_OK;
  }
  if (!r->s.store_dir) return GS_OK;
  char path[4096];
  snprintf(path, sizeof path, "%s/store-%016llx.sqlite", r->s.store_dir, h);
  /* a store of an earlier start of this run is continued (the config's
   * store, handed in, decides whether this is a resume) */
  int exists = access(path, F_OK) == 0;
  gs_status st = store_open(path, exists, h, r->s.config_json, STORE_BUSY_MS, own, err);
  *out = *own;
  return st;
}

/* The hash of what the rigid support of ps at fidelity `which` reads: the
 * model without its ring and ges sections (src/physics/model.c builds the
 * ring and the beams on the GES support only), as studies/engine.c groups
 * rigid runs. */
static unsigned long long rigid_hash(stage_run *r, const gs_params *ps, int which)
{
  gs_params *d = gs_malloc(sizeof *d);
  if (!d) return 0;
  cfg_defaults(d);
  *r->tmp = *ps;
  r->tmp->ring = d->ring;
  r->tmp->ges = d->ges;
  gs_free(d);
  fidelity_apply(r->tmp, &r->fid[which]);
  return cfg_model_hash(r->tmp) ^ r->s.hash_salt;
}

/* The values of free variable j in the full-factorial screening grid. */
static int space_grid_levels(const opt_space *sp, const design_params *dp, int j)
{
  if (sp->free_var[j] == OPT_N) {
    int N = (int)(sp->hi[OPT_N] - sp->lo[OPT_N]) + 1;
    return dp->grid_levels_n > 0 && dp->grid_levels_n < N ? dp->grid_levels_n : N;
  }
  return dp->grid_levels >= 2 ? dp->grid_levels : 2;
}

gs_status stage_check_params(const gs_params *p, gs_error *err)
{
  gs_status st = opt_check_params(p, err);
  const design_params *d = &p->design;
  if (st == GS_OK && d->confirm_count > STAGE_MAX_CONFIRM)
    st = GS_FAIL(err, GS_EINPUT, "design.confirm_count: %d (at most %d)", d->confirm_count,
                 STAGE_MAX_CONFIRM);
  /* the scenarios' table says objective - rigid of each, and best.json's
   * objective is their aggregate: neither holds for a relative objective
   * (already a difference) or a robust one (a mean over tolerance samples) */
  if (st == GS_OK && d->nscenarios > 0 && d->objective == OBJ_ROBUST)
    st = GS_FAIL(err, GS_EINPUT, "design.scenarios: not with design.objective: robust (the "
                 "scenarios' aggregate is of nominal objectives; choose one of the two)");
  if (st == GS_OK && d->nscenarios > 0 && d->relative_to_rigid)
    st = GS_FAIL(err, GS_EINPUT, "design.scenarios: not with design.relative_to_rigid: true (each "
                 "scenario is compared with its own rigid support in best.json's scenarios)");
  if (st == GS_OK && d->nscenarios > 0 && d->strategy != INT_STAGED)
    st = GS_FAIL(err, GS_EINPUT, "design.scenarios: only with design.strategy: staged (found %s)",
                 d->strategy == INT_SWEEP ? "sweep" : "global");
  opt_space sp;
  if (st == GS_OK && d->screen_grid && design_space_init(p, &sp, err) == GS_OK) {
    /* the full-factorial screening's size, as grid_levels counts it */
    double c = 1.0;
    for (int j = 0; j < sp.nfree; j++) c *= space_grid_levels(&sp, d, j);
    if (c > 100000.0)
      st = GS_FAIL(err, GS_EINPUT, "design.screen_sample grid: %.0f designs (at most "
                   "100000)", c);
  }
  return st;
}

static gs_status stage_run_create(stage_run *r, const gs_params *ps, int sc, int k,
                                  gs_error *err);

gs_status stage_create(const stage_setup *s, stage_run **out, gs_error *err)
{
  *out = NULL;
  gs_status st = GS_OK;
  stage_run *r = gs_calloc(1, sizeof *r);
  if (!r) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  r->s = *s;
  r->base = gs_malloc(sizeof *r->base);
  r->tmp = gs_malloc(sizeof *r->tmp);
  r->cap = 128;
  r->h = gs_malloc((size_t)r->cap * sizeof *r->h);
  if (!r->base || !r->tmp || !r->h) {
    st = GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    goto cleanup;
  }
  *r->base = *s->base;
  r->s.base = r->base;
  const design_params *d = &r->base->design;
  st = stage_check_params(r->base, err);
  if (st != GS_OK) goto cleanup;
  r->fid[RUN_SCREEN].slices = d->screen_slices;
  r->fid[RUN_SCREEN].measure_revolutions = d->screen_measure_revolutions;
  r->fid[RUN_SCREEN].max_revolutions = d->screen_max_revolutions;
  r->fid[RUN_CONFIRM].slices = d->confirm_slices;
  r->fid[RUN_CONFIRM].measure_revolutions = d->confirm_measure_revolutions;
  r->fid[RUN_CONFIRM].max_revolutions = d->confirm_max_revolutions;
  /* a longer window keeps the config's settling allowance */
  double m_cfg = r->base->steady.measure_revolutions;
  if (d->confirm_max_revolutions <= 0.0 && d->confirm_measure_revolutions > m_cfg)
    r->fid[RUN_CONFIRM].max_revolutions =
        r->base->steady.max_revolutions + d->confirm_measure_revolutions - m_cfg;

  /* one run per scenario and fidelity; without design.scenarios the
   * config is the one scenario */
  r->cfg_hash = cfg_model_hash(r->base) ^ s->hash_salt;
  r->nscen = d->nscenarios > 0 ? d->nscenarios : 1;
  r->sinfo = gs_malloc((size_t)r->nscen * sizeof *r->sinfo);
  gs_params *ps = gs_malloc(sizeof *ps);
  if (!r->sinfo || !ps) {
    gs_free(ps);
    st = GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    goto cleanup;
  }
  unsigned long long rh[GS_MAX_SCENARIOS][2];
  for (int sc = 0; sc < r->nscen && st == GS_OK; sc++) {
    *ps = *s->base;
    if (d->nscenarios > 0) st = cfg_scenario_apply(s->base, sc, ps, err);
    /* the first scenario's model is the run's own (verdict, seed, spread) */
    if (st == GS_OK && sc == 0) *r->base = *ps;
    for (int k = 0; k < 2 && st == GS_OK; k++) {
      rh[sc][k] = rigid_hash(r, ps, k);
      r->rigid_from[sc][k] = sc;
      for (int t = 0; t < sc; t++)
        if (rh[t][k] == rh[sc][k] && r->rigid_from[sc][k] == sc) r->rigid_from[sc][k] = t;
      st = stage_run_create(r, ps, sc, k, err);
    }
  }
  gs_free(ps);
  if (st != GS_OK) goto cleanup;
  for (int k = 0; k < 2; k++) {
    r->run[k] = r->srun[0][k];
    r->own[k] = r->sown[0][k];
    fidelity_describe(opt_get_params(r->run[k]), r->fid_text[k], sizeof r->fid_text[k]);
  }
  r->space = *opt_get_space(r->run[RUN_SCREEN]);

cleanup:
  if (st != GS_OK) {
    stage_destroy(r);
    return st;
  }
  *out = r;
  return GS_OK;
}

/* Scenario sc's run at fidelity k (model ps) into r->srun[sc][k]. */
static gs_status stage_run_create(stage_run *r, const gs_params *ps, int sc, int k, gs_error *err)
{
  const stage_setup *s = &r->s;
  opt_store *store = NULL;
  gs_status st = open_store(r, ps, k, &r->sown[sc][k], &store, err);
  if (st != GS_OK) return st;
  *r->tmp = *ps;
  /* the stages keep their own budgets (opt_set_budget below) */
  r->tmp->design.max_evaluations = 1000000000;
  r->tmp->design.max_time = 0.0;
  opt_setup os;
  memset(&os, 0, sizeof os);
  os.base = r->tmp;
  os.point_fn = s->point_fn;
  os.point_ctx = s->point_ctx;
  os.static_fn = s->static_fn;
  os.static_ctx = s->static_ctx;
  os.store = store;
  os.jobs = s->jobs;
  os.cancel = s->cancel;
  os.progress = s->progress;
  os.log = s->log;
  os.cb_ctx = s->cb_ctx;
  os.fid = r->fid[k];
  return opt_create(&os, &r->srun[sc][k], err);
}

void stage_destroy(stage_run *r)
{
  if (!r) return;
  for (int sc = 0; sc < GS_MAX_SCENARIOS; sc++)
    for (int k = 0; k < 2; k++) {
      opt_destroy(r->srun[sc][k]);
      store_destroy(r->sown[sc][k]);
    }
  gs_free(r->sinfo);
  gs_free(r->base);
  gs_free(r->tmp);
  gs_free(r->h);
  gs_free(r);
}

/* ---- evaluation bookkeeping ------------------------------------------- */

static double gmax(const con_values *c);

/* Whether d satisfies the constraints under every scenario (opt_check). */
static gs_status check_all(stage_run *r, int run, const opt_design *d, int *feasible,
                           gs_error *err)
{
  *feasible = 1;
  for (int sc = 0; sc < r->nscen && *feasible; sc++) {
    gs_status st = opt_check(r->srun[sc][run], d, feasible, err);
    if (st != GS_OK) return st;
  }
  return GS_OK;
}

/* Design d at fidelity `run` under every scenario (stage.h "Scenarios"):
 * infeasible under one, that scenario's evaluation alone (refused there,
 * never simulated anywhere); else each scenario's (its store, its points)
 * and the aggregate of their objectives, the worst of them when one is
 * penalised (a failed or partial design does not average away).  The
 * levels are the first scenario's, the constraints those of the scenario
 * closest to violating one (largest g_max), the status the first that is
 * not "ok", its scenario named. */
static gs_status evaluate_all(stage_run *r, int run, const opt_design *d, opt_eval_info *info,
                              gs_error *err)
{
  if (r->nscen == 1) return opt_evaluate(r->run[run], d, info, err);
  const design_params *dp = &r->base->design;
  for (int sc = 0; sc < r->nscen; sc++) {
    int ok = 0;
    gs_status st = opt_check(r->srun[sc][run], d, &ok, err);
    if (st != GS_OK) return st;
    if (ok) continue;
    st = opt_evaluate(r->srun[sc][run], d, info, err);
    if (st == GS_OK && info->outcome != OPT_OUTCOME_OK) {
      char w[sizeof info->status];
      snprintf(w, sizeof w, "%s", info->status);
      snprintf(info->status, sizeof info->status, "%.90s [scenario %s]", w, dp->scenario[sc].name);
    }
    return st;
  }
  double f[GS_MAX_SCENARIOS];
  int is_new = 0, penalised = 0, feasible = 1, bind = 0, bad = -1;
  for (int sc = 0; sc < r->nscen; sc++) {
    opt_eval_info *si = &r->sinfo[sc];
    gs_status st = opt_evaluate(r->srun[sc][run], d, si, err);
    if (st != GS_OK) return st;
    f[sc] = si->objective;
    is_new |= si->is_new;
    feasible &= si->feasible;
    penalised |= !si->feasible || si->objective >= OPT_PENALTY_DB;
    if (gmax(&si->con) > gmax(&r->sinfo[bind].con)) bind = sc;
    if (bad < 0 && si->outcome != OPT_OUTCOME_OK) bad = sc;
  }
  *info = r->sinfo[0];
  info->is_new = is_new;
  info->feasible = feasible;
  info->con = r->sinfo[bind].con;
  if (bad >= 0)
    snprintf(info->status, sizeof info->status, "%.90s [scenario %s]", r->sinfo[bad].status,
             dp->scenario[bad].name);
  info->outcome = opt_outcome_of(info->status);
  return obj_scenario_aggregate(penalised ? SCEN_WORST : dp->scenario_aggregate, r->nscen, f,
                                &info->objective, err);
}

static gs_status evaluate(stage_run *r, int run, int stage, const char *role, const opt_design *d,
                          opt_eval_info *info, gs_error *err)
{
  gs_status st = evaluate_all(r, run, d, info, err);
  if (st != GS_OK || !info->is_new) return st;
  if (r->nh == r->cap) {
    int cap = 2 * r->cap;
    hist_rec *n = gs_realloc(r->h, (size_t)cap * sizeof *n);
    if (!n) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    r->h = n;
    r->cap = cap;
  }
  hist_rec *h = &r->h[r->nh++];
  h->stage = stage;
  h->run = run;
  snprintf(h->role, sizeof h->role, "%s", role);
  h->info = *info;
  return GS_OK;
}

/* ---- every scenario's run of one fidelity alike ----------------------- */

static void set_budget(stage_run *r, int run, int designs)
{
  for (int sc = 0; sc < r->nscen; sc++) opt_set_budget(r->srun[sc][run], designs);
}

static void set_progress(stage_run *r, int run, int designs)
{
  for (int sc = 0; sc < r->nscen; sc++) opt_set_progress(r->srun[sc][run], designs);
}

/* The phase of the progress and log lines, the scenario named when there
 * are several. */
static void set_phase(stage_run *r, int run, const char *phase)
{
  if (r->nscen == 1) {
    opt_set_phase(r->run[run], phase);
    return;
  }
  for (int sc = 0; sc < r->nscen; sc++) {
    char ph[64];
    snprintf(ph, sizeof ph, "%.40s [%s]", phase, r->base->design.scenario[sc].name);
    opt_set_phase(r->srun[sc][run], ph);
  }
}

/* Point simulations run and served over the scenarios. */
static void counts(const stage_run *r, int run, int *sim, int *srv)
{
  *sim = *srv = 0;
  for (int sc = 0; sc < r->nscen; sc++) {
    int a = 0, b = 0;
    opt_counts(r->srun[sc][run], &a, &b, NULL);
    *sim += a;
    *srv += b;
  }
}

/* opt_begin of every scenario: its rigid runs, or those of the earlier
 * scenario whose rigid support is the same model (rigid_from). */
static gs_status begin_all(stage_run *r, int run, gs_error *err)
{
  gs_status st = GS_OK;
  for (int sc = 0; sc < r->nscen && st == GS_OK; sc++) {
    const int t = r->rigid_from[sc][run];
    if (t == sc) {
      st = opt_begin(r->srun[sc][run], err);
    } else {
      st = opt_begin_shared(r->srun[sc][run], r->srun[t][run], err);
      slog(r, "scenario %s: the rigid support is the same model as under scenario %s: its rigid "
           "levels serve", r->base->design.scenario[sc].name, r->base->design.scenario[t].name);
    }
  }
  return st;
}

static int simulated(const opt_eval_info *i)
{
  return i->feasible && i->objective < OPT_PENALTY_DB;
}

/* Unit coordinates of the free variables of d. */
static void to_unit(const opt_space *s, const opt_design *d, double *x)
{
  for (int j = 0; j < s->nfree; j++)
    x[j] = design_to_unit(s, s->free_var[j], design_get(d, s->free_var[j]));
}

static opt_design from_unit(const opt_space *s, const double *x)
{
  opt_design d = s->start;
  for (int j = 0; j < s->nfree; j++)
    design_set(&d, s->free_var[j], design_from_unit(s, s->free_var[j], x[j]));
  return d;
}

/* The screening-run data for the surrogate: x (nfree per row), y (dB) of
 * the simulated designs.  Returns the row count. */
static int gather(const stage_run *r, double *x, double *y, int *row_rec)
{
  int m = 0;
  for (int i = 0; i < r->nh; i++) {
    const hist_rec *h = &r->h[i];
    if (h->run != RUN_SCREEN || !simulated(&h->info)) continue;
    to_unit(&r->space, &h->info.d, &x[m * r->space.nfree]);
    y[m] = h->info.objective;
    if (row_rec) row_rec[m] = i;
    m++;
  }
  return m;
}

/* ---- stage 1: screening ------------------------------------------------ */

/* Levels of free variable j of the grid (design.screen_sample: grid). */
static int grid_levels(const stage_run *r, int j)
{
  return space_grid_levels(&r->space, &r->base->design, j);
}

/* The full-factorial grid in unit coordinates (the last free variable
 * changes fastest); n's values are spread evenly over n_min..n_max and
 * rounded (n 16..32 with 5 levels: 16, 20, 24, 28, 32). */
static void grid_fill(const stage_run *r, int count, double *u)
{
  const opt_space *sp = &r->space;
  int d = sp->nfree;
  for (int i = 0; i < count; i++) {
    int rest = i;
    for (int j = d - 1; j >= 0; j--) {
      int L = grid_levels(r, j), k = rest % L;
      rest /= L;
      double t = (double)k / (double)(L - 1);
      if (sp->free_var[j] == OPT_N) {
        double n = sp->lo[OPT_N] + round(t * (sp->hi[OPT_N] - sp->lo[OPT_N]));
        u[i * d + j] = design_to_unit(sp, OPT_N, n);
      } else {
        u[i * d + j] = t;
      }
    }
  }
}

/* The screening samples that the constraints refuse carry no level: each is
 * moved, by bisection on the segment to the nearest feasible sample of the
 * same n (or, when that n has none, to the centre of the continuous box at
 * that n, if feasible; static model only: no simulation), to the feasible
 * side of the constraint boundary.  The optimum of a constrained problem lies on its
 * active constraints as often as inside, and the thinnest feasible beam of
 * an n is its softest support: a boundary sample is worth a simulation
 * there, an infeasible one is worth nothing.  Samples with no feasible
 * end point stay as they are (evaluated and refused: free).  Returns the
 * count moved in *moved. */
static gs_status to_boundary(stage_run *r, int count, double *u, int *moved, gs_error *err)
{
  const opt_space *sp = &r->space;
  const int d = sp->nfree, jn = design_free_index(sp, OPT_N);
  *moved = 0;
  int *feas = gs_malloc((size_t)count * sizeof *feas);
  if (!feas) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  gs_status st = GS_OK;
  for (int i = 0; i < count && st == GS_OK; i++) {
    opt_design dd = from_unit(sp, &u[i * d]);
    st = check_all(r, RUN_SCREEN, &dd, &feas[i], err);
  }
  for (int i = 0; i < count && st == GS_OK; i++) {
    if (feas[i]) continue;
    int best = -1;
    double bd = HUGE_VAL;
    for (int k = 0; k < count; k++) {
      if (!feas[k] || (jn >= 0 && fabs(u[k * d + jn] - u[i * d + jn]) > 1e-9)) continue;
      double d2 = 0.0;
      for (int j = 0; j < d; j++) {
        double t = u[k * d + j] - u[i * d + j];
        d2 += t * t;
      }
      if (d2 < bd) {
        bd = d2;
        best = k;
      }
    }
    double a[OPT_NVAR], b[OPT_NVAR], m[OPT_NVAR];
    memcpy(a, &u[i * d], (size_t)d * sizeof *a);
    if (best >= 0) {
      memcpy(b, &u[best * d], (size_t)d * sizeof *b);
    } else {
      /* no feasible sample of this n: the centre of the continuous box at
       * this n, when it is feasible */
      int f = 0;
      for (int j = 0; j < d; j++) b[j] = j == jn ? a[j] : 0.5;
      opt_design dc = from_unit(sp, b);
      st = check_all(r, RUN_SCREEN, &dc, &f, err);
      if (st != GS_OK || !f) continue;
    }
    /* 12 halvings: 1/4096 of the segment, below the key's grid for H */
    for (int it = 0; it < 12 && st == GS_OK; it++) {
      for (int j = 0; j < d; j++) m[j] = 0.5 * (a[j] + b[j]);
      opt_design dm = from_unit(sp, m);
      int f = 0;
      st = check_all(r, RUN_SCREEN, &dm, &f, err);
      memcpy(f ? b : a, m, (size_t)d * sizeof *m);
    }
    memcpy(&u[i * d], b, (size_t)d * sizeof *b);
    (*moved)++;
  }
  gs_free(feas);
  return st;
}

static gs_status screen(stage_run *r, stage_report *rep, gs_error *err)
{
  const opt_space *sp = &r->space;
  int grid = r->base->design.screen_grid && sp->nfree > 0;
  int count = r->base->design.screen_designs;
  const int N = (int)(sp->hi[OPT_N] - sp->lo[OPT_N]) + 1;
  const int n_free = design_free_index(sp, OPT_N) >= 0;
  if (grid) {
    long c = 1;
    for (int j = 0; j < sp->nfree; j++) c *= grid_levels(r, j);
    if (c > 100000) return GS_FAIL(err, GS_EINPUT, "design.screen_sample grid: %ld designs "
                                   "(at most 100000)", c);
    count = (int)c;
  }
  /* every n the same number of samples: the budget rounded up to a
   * multiple of the number of n values */
  int per_n = !grid && n_free && count >= N ? (count + N - 1) / N : 0;
  if (per_n > 0) count = per_n * N;
  if (sp->nfree == 0) count = 1;
  if (count < 1) count = 1;
  rep->budget = count;
  set_budget(r, RUN_SCREEN, count);
  set_progress(r, RUN_SCREEN, count);
  double *u = gs_malloc((size_t)count * (size_t)(sp->nfree > 0 ? sp->nfree : 1) * sizeof *u);
  if (!u) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  gs_status st = GS_OK;
  int moved = 0, i = 0;
  if (grid) grid_fill(r, count, u);
  else if (per_n > 0) st = sample_screen_sliced(sp, per_n, r->base->design.seed, u, err);
  else if (sp->nfree > 0) st = sample_screen(sp, count, u, err);
  if (st == GS_OK && !grid && sp->nfree > 0) st = to_boundary(r, count, u, &moved, err);
  for (; i < count && st == GS_OK && !time_up(r); i++) {
    opt_design d = sp->nfree > 0 ? from_unit(sp, &u[i * sp->nfree]) : sp->start;
    char role[40];
    snprintf(role, sizeof role, "%s %d", grid ? "grid" : per_n ? "lhs" : "sobol", i + 1);
    opt_eval_info info;
    st = evaluate(r, RUN_SCREEN, ST_SCREEN, role, &d, &info, err);
  }
  gs_free(u);
  if (st == GS_OK) {
    int len;
    if (grid) len = snprintf(rep->note, sizeof rep->note, "%d-design full-factorial grid", count);
    else if (per_n > 0)
      len = snprintf(rep->note, sizeof rep->note, "%d-design sliced Latin hypercube, %d per n, "
                     "bounds included; %d infeasible sample(s) moved to the constraint boundary",
                     count, per_n, moved);
    else
      len = snprintf(rep->note, sizeof rep->note, "%d-point Sobol sample, n stratified; %d "
                     "infeasible sample(s) moved to the constraint boundary", count, moved);
    if (i < count && len > 0 && (size_t)len < sizeof rep->note)
      snprintf(rep->note + len, sizeof rep->note - (size_t)len,
               "; ENDED by design.max_time_s after %d of %d designs", i, count);
  }
  return st;
}

/* ---- stage 2: GP / expected-improvement search ------------------------- */

typedef struct ei_ctx {
  const stage_run *r;
  const gp_model *g;
  const gp_model *gc;       /* constraint surrogate, or NULL                */
  double fmin;
  int evals;
} ei_ctx;

/* The largest normalised constraint value of an evaluation (g <= 0 holds),
 * clipped to STAGE_G_CLIP so far-off designs do not dominate the fit; 0
 * when none was evaluated. */
static double gmax(const con_values *c)
{
  double g = -HUGE_VAL;
  for (int i = 0; i < CON_COUNT; i++)
    if (c->set[i] && c->g[i] > g) g = c->g[i];
  if (!(g > -HUGE_VAL)) return 0.0;
  return g > STAGE_G_CLIP ? STAGE_G_CLIP : g;
}

/* n's coordinate snapped to its cell centre: the GP sees the integer. */
static void snap(const opt_space *s, double *x)
{
  for (int j = 0; j < s->nfree; j++)
    if (s->free_var[j] == OPT_N) {
      double N = s->hi[OPT_N] - s->lo[OPT_N] + 1.0;
      double c = floor(x[j] * N);
      if (c > N - 1.0) c = N - 1.0;
      if (c < 0.0) c = 0.0;
      x[j] = (c + 0.5) / N;
    }
}

/* v rounded to a multiple of m (half away from zero). */
static long long round_multiple(long long v, long long m)
{
  return (v >= 0 ? (v + m / 2) / m : -((-v + m / 2) / m)) * m;
}

/* x (unit coordinates) moved onto the proposal grid (STAGE_PROPOSAL_H_STEPS,
 * STAGE_PROPOSAL_ALPHA_STEPS of the store's key, stage.h), inside the
 * bounds.  The expected improvement's maximiser ends anywhere in a cell of
 * the store's fine grid, and a last-bit difference of the surrogate (a
 * platform's math library) moves it by about 1e-5 of the range: on a grid
 * of 1 um and 0.01 deg such a move changes the proposal only when it
 * straddles a cell edge, about ten times less often than on the store's
 * grid.  The rounding is integer arithmetic on the key, so it adds no
 * platform dependence of its own.  A variable whose range is narrower
 * than a proposal step keeps the store's grid. */
static void to_proposal_grid(const opt_space *s, double *x)
{
  opt_design d = from_unit(s, x);
  opt_key k = design_key(&d);
  const long long m[OPT_NVAR] = {1, STAGE_PROPOSAL_H_STEPS, STAGE_PROPOSAL_H_STEPS,
                                 STAGE_PROPOSAL_ALPHA_STEPS};
  long long *kv[OPT_NVAR] = {NULL, &k.H, &k.Hp, &k.alpha};
  for (int j = 0; j < s->nfree; j++) {
    int v = s->free_var[j];
    if (v == OPT_N) continue;
    const long long fine = *kv[v];
    long long r = round_multiple(fine, m[v]);
    for (int tries = 0; tries < 2; tries++) {
      *kv[v] = r;
      opt_design t = design_from_key(&k);
      double val = design_get(&t, v);
      if (val < s->lo[v]) r += m[v];
      else if (val > s->hi[v]) r -= m[v];
      else break;
    }
    *kv[v] = r;
    opt_design t = design_from_key(&k);
    double val = design_get(&t, v);
    if (val < s->lo[v] || val > s->hi[v]) *kv[v] = fine;
  }
  d = design_from_key(&k);
  to_unit(s, &d, x);
}

/* 1 when x is (within STAGE_MIN_DIST, same n) a design already evaluated. */
static int known(const stage_run *r, const double *x)
{
  const opt_space *s = &r->space;
  double y[OPT_NVAR];
  for (int i = 0; i < r->nh; i++) {
    if (r->h[i].run != RUN_SCREEN) continue;
    to_unit(s, &r->h[i].info.d, y);
    double d2 = 0.0;
    int same_n = 1;
    for (int j = 0; j < s->nfree; j++) {
      double t = x[j] - y[j];
      if (s->free_var[j] == OPT_N) same_n = fabs(t) < 1e-9;
      d2 += t * t;
    }
    if (same_n && d2 < STAGE_MIN_DIST * STAGE_MIN_DIST) return 1;
  }
  return 0;
}

static double neg_ei(unsigned dim, const double *x, double *grad, void *data)
{
  (void)grad;
  ei_ctx *c = data;
  c->evals++;
  double z[OPT_NVAR];
  memcpy(z, x, dim * sizeof *z);
  snap(&c->r->space, z);
  if (known(c->r, z)) return 0.0;
  double ei = gp_ei(c->g, z, c->fmin);
  if (c->gc) {
    double mu, sd;
    gp_predict(c->gc, z, &mu, &sd);
    ei *= sd > 1e-12 ? gp_norm_cdf(-mu / sd) : (mu <= 0.0 ? 1.0 : 0.0);
  }
  return -ei;
}

typedef struct rank_ent {
  double v;
  int i;
} rank_ent;

static int rank_cmp(const void *a, const void *b)
{
  const rank_ent *x = a, *y = b;
  if (x->v < y->v) return -1;
  if (x->v > y->v) return 1;
  return x->i - y->i;
}

/* Fit the surrogate to the screening-run data.  NULL (no error) when there
 * are too few feasible designs. */
static gs_status fit(stage_run *r, gp_model **g, double **xo, double **yo, int **rec, int *rows,
                     gs_error *err)
{
  int d = r->space.nfree;
  *g = NULL;
  *xo = gs_malloc((size_t)(r->nh + 1) * (size_t)d * sizeof **xo);
  *yo = gs_malloc((size_t)(r->nh + 1) * sizeof **yo);
  *rec = gs_malloc((size_t)(r->nh + 1) * sizeof **rec);
  if (!*xo || !*yo || !*rec) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  *rows = gather(r, *xo, *yo, *rec);
  if (*rows < 3 || d < 1) return GS_OK;
  const gs_params *ps = opt_get_params(r->run[RUN_SCREEN]);
  double s = verdict_level_scatter(r->base->design.level_scatter, VERDICT_REF_WINDOW,
                                   ps->steady.measure_revolutions);
  /* the floor is half the scatter of one level: the aggregate over the
   * envelope scatters less than one point; the fit may raise it */
  return gp_fit(*rows, d, *xo, *yo, 0.5 * s, g, err);
}

/* The constraint surrogate: a GP of gmax over every screening-run design
 * whose constraints were evaluated (feasible or not).  NULL (no error) when
 * every design was feasible (nothing to learn) or there are too few. */
static gs_status fit_constraint(const stage_run *r, gp_model **gc, gs_error *err)
{
  *gc = NULL;
  int d = r->space.nfree, m = 0, bad = 0;
  double *x = gs_malloc((size_t)(r->nh + 1) * (size_t)d * sizeof *x);
  double *y = gs_malloc((size_t)(r->nh + 1) * sizeof *y);
  gs_status st = GS_OK;
  if (!x || !y) {
    st = GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    goto cleanup;
  }
  for (int i = 0; i < r->nh; i++) {
    const hist_rec *h = &r->h[i];
    if (h->run != RUN_SCREEN) continue;
    if (h->info.outcome == OPT_OUTCOME_STATIC_FAILED) continue;
    to_unit(&r->space, &h->info.d, &x[m * d]);
    y[m] = gmax(&h->info.con);
    bad += !h->info.feasible;
    m++;
  }
  if (bad > 0 && m >= 3) st = gp_fit(m, d, x, y, 1e-3, gc, err);
cleanup:
  gs_free(x);
  gs_free(y);
  return st;
}

/* The surrogates of one proposal: the level GP *g over the data fit()
 * gathered (*x, *y, *rec, *rows; the caller frees them) and the constraint
 * GP *gc.  *g NULL (rep->note says why) when there are too few feasible
 * designs or it cannot be fitted; *gc NULL when not needed or not fittable
 * (the search goes on unweighted).  GS_OK, or an error that ends the run. */
static gs_status search_fit(stage_run *r, stage_report *rep, gp_model **g, gp_model **gc,
                            double **x, double **y, int **rec, int *rows, gs_error *err)
{
  *gc = NULL;
  gs_status st = fit(r, g, x, y, rec, rows, err);
  if (st == GS_OK && *g) {
    /* without a constraint surrogate the search goes on unweighted */
    gs_status sc = fit_constraint(r, gc, err);
    if (sc == GS_ESOLVER || sc == GS_EINPUT) {
      if (err) gs_error_clear(err);
      *gc = NULL;
    } else {
      st = sc;
    }
  }
  int fitfail = st == GS_ESOLVER || st == GS_EINPUT;
  if (fitfail) {
    /* a surrogate that cannot be fitted ends the search, not the run */
    snprintf(rep->note, sizeof rep->note, "surrogate failed: %.150s", err ? err->msg : "");
    slog(r, "search: %s", rep->note);
    if (err) gs_error_clear(err);
    st = GS_OK;
    gp_destroy(*g);
    *g = NULL;
  }
  if (st == GS_OK && !*g && !fitfail)
    snprintf(rep->note, sizeof rep->note, "fewer than 3 feasible designs: no surrogate");
  return st;
}

/* The incumbent *fmin (the least posterior mean of g at a simulated design
 * of the rows x), the box [lo, hi] of the best quarter of them (at least 4)
 * widened by STAGE_BOX_MARGIN, or the whole unit cube when whole, and the
 * best of them in xb.  GS_OK or GS_ENOMEM. */
static gs_status search_box(const stage_run *r, const gp_model *g, const double *x,
                            const int *rec, int rows, int whole, double *lo, double *hi,
                            double *xb, double *fmin, gs_error *err)
{
  int d = r->space.nfree;
  rank_ent *rk = gs_malloc((size_t)rows * sizeof *rk);
  int nr = 0;
  *fmin = HUGE_VAL;
  if (!rk) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  for (int i = 0; i < rows; i++) {
    if (!simulated(&r->h[rec[i]].info)) continue;
    double mu, sd;
    gp_predict(g, &x[i * d], &mu, &sd);
    rk[nr].v = mu;
    rk[nr++].i = i;
    if (mu < *fmin) *fmin = mu;
  }
  qsort(rk, (size_t)nr, sizeof *rk, rank_cmp);
  int top = nr / 4 < 4 ? (nr < 4 ? nr : 4) : nr / 4;
  for (int j = 0; j < d; j++) {
    lo[j] = HUGE_VAL;
    hi[j] = -HUGE_VAL;
  }
  for (int k = 0; k < top; k++)
    for (int j = 0; j < d; j++) {
      double v = x[rk[k].i * d + j];
      if (v < lo[j]) lo[j] = v;
      if (v > hi[j]) hi[j] = v;
    }
  for (int j = 0; j < d; j++) {
    lo[j] = whole || lo[j] - STAGE_BOX_MARGIN < 0.0 ? 0.0 : lo[j] - STAGE_BOX_MARGIN;
    hi[j] = whole || hi[j] + STAGE_BOX_MARGIN > 1.0 ? 1.0 : hi[j] + STAGE_BOX_MARGIN;
    xb[j] = x[rk[0].i * d + j];
  }
  gs_free(rk);
  return GS_OK;
}

/* The point of [lo, hi] with the largest expected improvement over fmin
 * (weighted by the chance of feasibility when gc): DIRECT-L from xb, then
 * BOBYQA polishing; into xb, its negative EI into *f.  GS_OK or GS_ENOMEM. */
static gs_status search_max_ei(stage_run *r, const gp_model *g, const gp_model *gc,
                               double fmin, const double *lo, const double *hi, double *xb,
                               double *f, gs_error *err)
{
  int d = r->space.nfree;
  ei_ctx c = {r, g, gc, fmin, 0};
  *f = 0.0;
  nlopt_opt opt = nlopt_create(NLOPT_GN_DIRECT_L, (unsigned)d);
  if (!opt) return GS_FAIL(err, GS_ENOMEM, "optimise: nlopt_create failed");
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, neg_ei, &c);
  nlopt_set_maxeval(opt, 300 * d + 200);
  nlopt_optimize(opt, xb, f);
  nlopt_destroy(opt);
  opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)d);
  if (opt) {
    nlopt_set_lower_bounds(opt, lo);
    nlopt_set_upper_bounds(opt, hi);
    nlopt_set_min_objective(opt, neg_ei, &c);
    nlopt_set_maxeval(opt, 60 * d);
    nlopt_set_xtol_abs1(opt, 1e-4);
    double xp[OPT_NVAR], fp = 0.0;
    memcpy(xp, xb, OPT_NVAR * sizeof *xp);
    nlopt_optimize(opt, xp, &fp);
    if (fp < *f) {
      *f = fp;
      memcpy(xb, xp, OPT_NVAR * sizeof *xb);
    }
  }
  nlopt_destroy(opt);
  return GS_OK;
}

/* The proposal xb (expected improvement ei, over the whole space when
 * whole) simulated on the screening run; *done counts a new simulated
 * design (set to budget when it was not new). */
static gs_status search_evaluate(stage_run *r, const gp_model *g, const double *xb, double ei,
                                 int whole, int rows, double fmin, int budget, int *done,
                                 gs_error *err)
{
  opt_design dd = from_unit(&r->space, xb);
  char role[40];
  snprintf(role, sizeof role, "EI %.3f dB%s", ei, whole ? " (whole space)" : "");
  opt_eval_info info;
  double l[GP_MAX_DIM], sig = 0.0, noi = 0.0;
  gp_hyper(g, l, &sig, &noi);
  slog(r, "search: GP on %d designs (signal %.2f dB, noise %.2f dB), incumbent %.3f dB, "
       "EI %.4f dB", rows, sig, noi, fmin, ei);
  gs_status st = evaluate(r, RUN_SCREEN, ST_SEARCH, role, &dd, &info, err);
  if (st == GS_OK && info.is_new && simulated(&info)) (*done)++;
  else if (st == GS_OK && !info.is_new) *done = budget; /* cannot happen: known() */
  if (st == GS_OK && !simulated(&info))
    slog(r, "search: proposal infeasible (%s): the surrogate now knows", info.status);
  return st;
}

/* Stage 2: up to design.search_designs new designs, each the maximum of the
 * expected improvement of a GP fitted to the screening run, in the best
 * quarter's box (every third proposal, and after one with nothing to gain,
 * the whole space); rep->note says how it ended. */
static gs_status search(stage_run *r, stage_report *rep, gs_error *err)
{
  const opt_space *sp = &r->space;
  int budget = r->base->design.search_designs;
  rep->budget = budget;
  int d = sp->nfree;
  gs_status st = GS_OK;
  int done = 0, proposals = 0, max_prop = 3 * budget + 10, tiny = 0;
  snprintf(rep->note, sizeof rep->note, "budget used");
  if (d == 0 || budget <= 0) {
    snprintf(rep->note, sizeof rep->note, d == 0 ? "nothing free to search" : "no budget");
    return GS_OK;
  }
  while (done < budget && proposals < max_prop && st == GS_OK && !time_up(r)) {
    gp_model *g = NULL, *gc = NULL;
    double *x = NULL, *y = NULL;
    int *rec = NULL, rows = 0;
    st = search_fit(r, rep, &g, &gc, &x, &y, &rec, &rows, err);
    if (st != GS_OK || !g) {
      gs_free(x);
      gs_free(y);
      gs_free(rec);
      gp_destroy(g);
      gp_destroy(gc);
      break;
    }
    /* incumbent and promising box from the posterior mean at the data;
     * every third proposal over the whole space: the level has narrow
     * resonance dips that the best quarter's box need not contain */
    double lo[OPT_NVAR], hi[OPT_NVAR], xb[OPT_NVAR];
    double fmin = HUGE_VAL, f = 0.0;
    int whole = proposals % 3 == 2 || tiny > 0;
    st = search_box(r, g, x, rec, rows, whole, lo, hi, xb, &fmin, err);
    if (st == GS_OK) st = search_max_ei(r, g, gc, fmin, lo, hi, xb, &f, err);
    if (st == GS_OK) {
      snap(sp, xb);
      to_proposal_grid(sp, xb);
      double ei = 0.0;
      if (!known(r, xb)) {
        /* the EI of the proposal as it will be evaluated, on the grid */
        ei_ctx c = {r, g, gc, fmin, 0};
        ei = -neg_ei((unsigned)d, xb, NULL, &c);
      }
      /* the search ends when both the promising box and the whole space
       * have nothing worth a simulation, one after the other */
      tiny = ei > STAGE_EI_STOP_DB ? 0 : tiny + 1;
      if (tiny == 1) {
        proposals++;
      } else if (tiny >= 2) {
        snprintf(rep->note, sizeof rep->note,
                 "ended early: expected improvement %.2g dB below %.0e dB", ei, STAGE_EI_STOP_DB);
        done = budget;
      } else {
        st = search_evaluate(r, g, xb, ei, whole, rows, fmin, budget, &done, err);
        proposals++;
      }
    }
    gs_free(x);
    gs_free(y);
    gs_free(rec);
    gp_destroy(g);
    gp_destroy(gc);
  }
  if (st == GS_OK && proposals >= max_prop && done < budget)
    snprintf(rep->note, sizeof rep->note, "stopped after %d proposals (%d infeasible)", proposals,
             proposals - done);
  if (st == GS_OK && r->out_of_time && done < budget)
    snprintf(rep->note, sizeof rep->note, "ENDED by design.max_time_s after %d of %d designs",
             done, budget);
  return st;
}

/* The best observed screening design among the res->ncand candidates (of
 * at most k): it takes a free slot, else the last one, unless it is there
 * already or the confirmation's constraints refuse it; its search mean from
 * g when there is one.  GS_OK or opt_check's fatal status. */
static gs_status add_best_observed(stage_run *r, stage_result *res, int k, const gp_model *g,
                                   gs_error *err)
{
  int ib = -1;
  for (int i = 0; i < r->nh; i++)
    if (r->h[i].run == RUN_SCREEN && simulated(&r->h[i].info) &&
        (ib < 0 || r->h[i].info.objective < r->h[ib].info.objective))
      ib = i;
  if (ib >= 0) {
    opt_key kb = design_key(&r->h[ib].info.d);
    int present = 0;
    for (int j = 0; j < res->ncand; j++) {
      opt_key kc = design_key(&res->cand[j].d);
      present |= design_key_equal(&kb, &kc);
    }
    int ok = 0;
    gs_status st = GS_OK;
    if (!present) st = check_all(r, RUN_CONFIRM, &r->h[ib].info.d, &ok, err);
    if (st != GS_OK) return st;
    if (!present && ok) {
      int j = res->ncand < k ? res->ncand++ : res->ncand - 1;
      stage_candidate *c = &res->cand[j];
      memset(c, 0, sizeof *c);
      c->d = r->h[ib].info.d;
      c->observed = r->h[ib].info.objective;
      c->search_mean = c->observed;
      if (g) {
        double u[OPT_NVAR], sd;
        to_unit(&r->space, &c->d, u);
        gp_predict(g, u, &c->search_mean, &sd);
      }
    }
  }
  return GS_OK;
}

/* ---- stage 3: confirmation --------------------------------------------- */

static gs_status pick_candidates(stage_run *r, stage_result *res, gs_error *err)
{
  int k = r->base->design.confirm_count > 0 ? r->base->design.confirm_count : 1;
  gp_model *g = NULL;
  double *x = NULL, *y = NULL;
  int *rec = NULL, rows = 0;
  rank_ent *rk = NULL;
  gs_status st = fit(r, &g, &x, &y, &rec, &rows, err);
  if (st == GS_ESOLVER || st == GS_EINPUT) { /* rank by the observed levels */
    if (err) gs_error_clear(err);
    st = GS_OK;
    g = NULL;
  }
  if (st != GS_OK) goto cleanup;
  rk = gs_malloc((size_t)(rows + 1) * sizeof *rk);
  if (!rk) {
    st = GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    goto cleanup;
  }
  int nr = 0;
  for (int i = 0; i < rows; i++) {
    const hist_rec *h = &r->h[rec[i]];
    if (!simulated(&h->info)) continue;
    double mu = h->info.objective, sd = 0.0;
    if (g && r->base->design.search_designs > 0) gp_predict(g, &x[i * r->space.nfree], &mu, &sd);
    rk[nr].v = mu;
    rk[nr++].i = i;
  }
  qsort(rk, (size_t)nr, sizeof *rk, rank_cmp);
  res->ncand = 0;
  /* first the best of each n, then (when fewer n than k) the next best:
   * the level is jagged in n (neighbouring n differ by more than its
   * scatter), so k candidates of one n test one hypothesis k times */
  for (int pass = 0; pass < 2; pass++)
    for (int j = 0; j < nr && res->ncand < k; j++) {
      const hist_rec *h = &r->h[rec[rk[j].i]];
      int dup = 0;
      for (int q = 0; q < res->ncand; q++) {
        opt_key ka = design_key(&h->info.d), kb = design_key(&res->cand[q].d);
        dup |= pass == 0 ? res->cand[q].d.n == h->info.d.n : design_key_equal(&ka, &kb);
      }
      if (dup) continue;
      /* the constraints' static model depends on the fidelity (its
       * slices): a design on the screening boundary can be refused at the
       * confirmation fidelity; it is passed over for the next one */
      int ok = 0;
      st = check_all(r, RUN_CONFIRM, &h->info.d, &ok, err);
      if (st != GS_OK) goto cleanup;
      if (!ok) continue;
      stage_candidate *c = &res->cand[res->ncand++];
      memset(c, 0, sizeof *c);
      c->d = h->info.d;
      c->search_mean = rk[j].v;
      c->observed = h->info.objective;
    }
  /* the best observed design is always confirmed (it may be a lucky noise
   * draw, but the confirmation says so) */
  st = add_best_observed(r, res, k, g, err);
cleanup:
  gs_free(rk);
  gs_free(x);
  gs_free(y);
  gs_free(rec);
  gp_destroy(g);
  return st;
}

static gs_status confirm(stage_run *r, stage_result *res, stage_report *rep, gs_error *err)
{
  const design_params *dp = &r->base->design;
  int robust = dp->objective == OBJ_ROBUST;
  int S = robust ? dp->robust_samples : 0;
  double *z = NULL;
  gs_status st = GS_OK;
  if (S > 0) {
    z = gs_malloc((size_t)S * 3 * sizeof *z);
    if (!z) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    st = sample_normal3(S, z, err);
  }
  rep->budget = res->ncand * (1 + S) + 1;
  for (int j = 0; j < res->ncand && st == GS_OK; j++) {
    if (j > 0 && time_up(r)) { /* the first candidate is the result: always confirmed */
      res->ncand = j;
      break;
    }
    stage_candidate *c = &res->cand[j];
    char role[48]; /* "candidate %d tolerance %d" for any int */
    snprintf(role, sizeof role, "candidate %d", j + 1);
    st = evaluate(r, RUN_CONFIRM, ST_CONFIRM, role, &c->d, &r->cinfo[j], err);
    if (st != GS_OK) break;
    c->nominal = r->cinfo[j].objective;
    c->feasible = r->cinfo[j].feasible;
    snprintf(c->status, sizeof c->status, "%s", r->cinfo[j].status);
    double sum = c->nominal, sum2 = c->nominal * c->nominal;
    int m = 1;
    for (int i = 0; i < S && st == GS_OK && simulated(&r->cinfo[j]); i++) {
      opt_design d = c->d;
      d.H += dp->tol_H * z[i * 3 + 0];
      d.Hp += dp->tol_Hp * z[i * 3 + 1];
      d.alpha += dp->tol_alpha * z[i * 3 + 2];
      snprintf(role, sizeof role, "candidate %d tolerance %d", j + 1, i + 1);
      opt_eval_info info;
      st = evaluate(r, RUN_CONFIRM, ST_CONFIRM, role, &d, &info, err);
      if (st != GS_OK) break;
      if (simulated(&info)) {
        sum += info.objective;
        sum2 += info.objective * info.objective;
        m++;
      } else {
        c->infeasible_samples++;
      }
    }
    if (st != GS_OK) break;
    c->samples = m - 1;
    c->confirmed = sum / m;
    double var = sum2 / m - c->confirmed * c->confirmed;
    c->sd = m > 1 && var > 0.0 ? sqrt(var) : 0.0;
    /* more than half the tolerance samples infeasible: not a robust design */
    if (robust && S > 0 && 2 * c->infeasible_samples > S)
      c->confirmed = OPT_PENALTY_DB + OPT_PENALTY_SLOPE_DB * c->infeasible_samples / S;
    slog(r, "confirm: candidate %d n=%d H=%.4f mm H'=%.4f mm alpha=%.4f deg: %.4f dB (screening "
         "%.4f dB, surrogate %.4f dB)%s", j + 1, c->d.n, c->d.H * 1e3, c->d.Hp * 1e3,
         c->d.alpha * 180.0 / GS_PI, c->confirmed, c->observed, c->search_mean,
         robust ? " robust mean" : "");
  }
  gs_free(z);
  if (st != GS_OK) return st;
  opt_design seed = stage_seed_design();
  res->seed = seed;
  if (!time_up(r)) {
    st = evaluate(r, RUN_CONFIRM, ST_CONFIRM, "seed reference", &seed, &r->seed_info, err);
    if (st == GS_OK) r->have_seed = 1;
  }
  snprintf(rep->note, sizeof rep->note, "%d candidate%s%s%s", res->ncand, gs_plural(res->ncand),
           robust ? ", robust: mean over tolerance samples" : "",
           r->out_of_time ? "; ENDED by design.max_time_s (further candidates and the seed's "
                            "design not simulated)" : "");
  return st;
}

/* ---- the verdict -------------------------------------------------------- */

/* The objective's aggregation of L over the points where ok
 * (obj_aggregate_steady; NaN when none). */
static double aggregate(const stage_run *r, const double *L, const int *ok, int npts,
                        const double *w0)
{
  const design_params *d = &r->base->design;
  return obj_aggregate_steady(d->objective, d->kappa, npts, L, ok, w0);
}

/* The seed's design against the rigid support and the chosen design
 * against it, over the points where all three are steady (rigid[i],
 * rok[i]: the rigid levels; both_w the verdict's weights). */
static void seed_verdict(stage_run *r, stage_result *res, int npts, const double *rigid,
                         const int *rok, const double *both_w)
{
  const opt_eval_info *ci = &r->cinfo[res->chosen];
  res->seed_objective = (double)NAN;
  res->seed_scenarios_objective =
      r->have_seed && r->nscen > 1 && simulated(&r->seed_info) ? r->seed_info.objective : (double)NAN;
  res->seed_kind = VERDICT_NA;
  snprintf(res->seed_words, sizeof res->seed_words, "not available");
  snprintf(res->seed_vs_best, sizeof res->seed_vs_best, "not available");
  if (r->have_seed) {
    res->seed_feasible = r->seed_info.feasible;
    snprintf(res->seed_status, sizeof res->seed_status, "%s", r->seed_info.status);
    if (simulated(&r->seed_info)) {
      int sb[GS_MAX_ENVELOPE];
      for (int i = 0; i < npts; i++) sb[i] = r->seed_info.steady[i] && rok[i] && ci->steady[i];
      double fs = aggregate(r, r->seed_info.level_dB, sb, npts, both_w);
      double fr2 = aggregate(r, rigid, sb, npts, both_w);
      double fg2 = aggregate(r, ci->level_dB, sb, npts, both_w);
      res->seed_objective = fs;
      res->seed_kind = verdict_words(fs - fr2, res->scatter_dB, "the rigid support",
                                     res->seed_words, sizeof res->seed_words);
      verdict_words(fg2 - fs, res->scatter_dB, "the seed's design", res->seed_vs_best,
                    sizeof res->seed_vs_best);
    } else {
      /* the phrase after "the seed's design is" (optimise_staged.c) */
      const char *why = opt_outcome_detail(r->seed_info.status);
      snprintf(res->seed_words, sizeof res->seed_words, "%s here (%s)",
               r->seed_info.feasible ? "not simulated" : "infeasible", why);
      snprintf(res->seed_vs_best, sizeof res->seed_vs_best, "not compared with it");
    }
  }
}

/* res->coverage: how much of the box the simulated designs of every stage
 * explored (the seed's reference left out). */
static void stage_coverage(stage_run *r, stage_result *res)
{
  opt_design *ds = gs_malloc((size_t)(r->nh + 1) * sizeof *ds);
  int m = 0;
  for (int i = 0; ds && i < r->nh; i++)
    if (simulated(&r->h[i].info) && strcmp(r->h[i].role, "seed reference") != 0)
      ds[m++] = r->h[i].info.d;
  res->unexplored = verdict_coverage(&r->space, ds ? ds : &r->space.start, m, res->coverage,
                                     sizeof res->coverage);
  gs_free(ds);
}

static void decide_verdict(stage_run *r, stage_result *res)
{
  const opt_run *cr = r->run[RUN_CONFIRM];
  envelope_point pts[GS_MAX_ENVELOPE];
  double rigid[GS_MAX_ENVELOPE];
  int rok[GS_MAX_ENVELOPE];
  int npts = opt_points(cr, pts, rigid, rok);
  const opt_eval_info *ci = &r->cinfo[res->chosen];
  const double *w = opt_weights(cr);
  double both_w[GS_MAX_ENVELOPE] = {0};
  int both[GS_MAX_ENVELOPE] = {0};
  const gs_params *pc = opt_get_params(cr);
  res->scatter_dB = verdict_difference_scatter(r->base->design.level_scatter,
                                              pc->steady.measure_revolutions);
  res->window = pc->steady.measure_revolutions;
  res->npts = npts;
  for (int i = 0; i < npts; i++) {
    stage_point_verdict *p = &res->point[i];
    p->load = pts[i].radial_load;
    p->speed = pts[i].speed;
    p->weight = pts[i].weight;
    p->level_dB = ci->steady[i] ? ci->level_dB[i] : (double)NAN;
    p->rigid_dB = rok[i] ? rigid[i] : (double)NAN;
    p->seed_dB = r->have_seed && r->seed_info.steady[i] ? r->seed_info.level_dB[i] : (double)NAN;
    p->diff_dB = p->level_dB - p->rigid_dB;
    p->kind = verdict_words(p->diff_dB, res->scatter_dB, "the rigid support", p->words,
                            sizeof p->words);
    both[i] = ci->steady[i] && rok[i];
    both_w[i] = pts[i].weight > 0.0 ? pts[i].weight : 0.0;
    (void)w;
  }
  double fg = aggregate(r, ci->level_dB, both, npts, both_w);
  double fr = aggregate(r, rigid, both, npts, both_w);
  res->rigid_objective = fr;
  res->verdict_objective = fg;
  /* a point not steady on either support is penalised in the objective
   * and left out of the verdict: say which */
  res->left_out = 0;
  res->left_out_points[0] = '\0';
  for (int i = 0; i < npts; i++) {
    if (both[i] || !(pts[i].weight > 0.0)) continue;
    size_t n = strlen(res->left_out_points);
    snprintf(res->left_out_points + n, sizeof res->left_out_points - n, "%s%.6g N / %.6g r/min (%s)",
             res->left_out ? ", " : "", pts[i].radial_load, pts[i].speed * 60.0 / (2.0 * GS_PI),
             !ci->steady[i] && !rok[i] ? "both supports" : (!ci->steady[i] ? "GES" : "rigid"));
    res->left_out++;
  }
  res->diff_dB = fg - fr;
  res->kind = verdict_words(res->diff_dB, res->scatter_dB, "the rigid support", res->words,
                            sizeof res->words);
  verdict_caution(pc, res->caution, sizeof res->caution);
  seed_verdict(r, res, npts, rigid, rok, both_w);
  stage_coverage(r, res);
}

/* res->scenario: the chosen design under each scenario at the
 * confirmation fidelity (its evaluation there, answered from memory), its
 * objective against its own rigid levels aggregated alike over the points
 * steady on both supports, the verdict of the difference, and
 * res->scenarios_words.  GS_OK or opt_evaluate's error. */
static gs_status scenario_verdicts(stage_run *r, stage_result *res, gs_error *err)
{
  const design_params *dp = &r->base->design;
  res->nscenarios = dp->nscenarios;
  res->aggregate = dp->scenario_aggregate;
  res->quieter_in = 0;
  if (dp->nscenarios == 0) return GS_OK;
  char dis[900];
  size_t len = 0;
  dis[0] = '\0';
  for (int sc = 0; sc < r->nscen; sc++) {
    stage_scenario *o = &res->scenario[sc];
    opt_eval_info *si = &r->sinfo[sc];
    const opt_run *cr = r->srun[sc][RUN_CONFIRM];
    gs_status st = opt_evaluate(r->srun[sc][RUN_CONFIRM], &res->best, si, err);
    if (st != GS_OK) return st;
    envelope_point pts[GS_MAX_ENVELOPE];
    double rigid[GS_MAX_ENVELOPE], both_w[GS_MAX_ENVELOPE];
    int rok[GS_MAX_ENVELOPE], both[GS_MAX_ENVELOPE];
    const int npts = opt_points(cr, pts, rigid, rok);
    for (int i = 0; i < npts; i++) {
      both[i] = si->steady[i] && rok[i];
      both_w[i] = pts[i].weight > 0.0 ? pts[i].weight : 0.0;
    }
    snprintf(o->name, sizeof o->name, "%s", dp->scenario[sc].name);
    snprintf(o->status, sizeof o->status, "%s", si->status);
    o->rigid_from = r->rigid_from[sc][RUN_CONFIRM];
    o->objective_dB = si->objective;
    o->rigid_objective_dB = aggregate(r, rigid, both, npts, both_w);
    o->diff_dB = o->objective_dB - o->rigid_objective_dB;
    o->kind = verdict_words(o->diff_dB, res->scatter_dB, "the rigid support", o->words,
                            sizeof o->words);
    if (o->kind == VERDICT_QUIETER) res->quieter_in++;
    else if (len < sizeof dis)
      len += (size_t)snprintf(dis + len, sizeof dis - len, "%s%s: %s", len ? "; " : "", o->name,
                              o->words);
  }
  if (res->quieter_in == r->nscen)
    snprintf(res->scenarios_words, sizeof res->scenarios_words, "quieter than the rigid support "
             "in %d of %d scenarios", res->quieter_in, r->nscen);
  else
    snprintf(res->scenarios_words, sizeof res->scenarios_words, "quieter than the rigid support "
             "in %d of %d scenarios; not in the others (%s)", res->quieter_in, r->nscen, dis);
  for (int sc = 0; sc < r->nscen; sc++)
    slog(r, "scenario %s: objective %.4f dB, rigid %.4f dB: %s", res->scenario[sc].name,
         res->scenario[sc].objective_dB, res->scenario[sc].rigid_objective_dB,
         res->scenario[sc].words);
  slog(r, "scenarios (%s aggregate %.4f dB): %s", obj_scenario_aggregate_name(res->aggregate),
       res->objective, res->scenarios_words);
  return GS_OK;
}

/* ---- the driver --------------------------------------------------------- */

static void begin_stage(stage_run *r, int k, int run, stage_report *rep, int *sim0, int *srv0,
                        double *t0)
{
  rep->name = stage_names[k];
  snprintf(rep->fidelity, sizeof rep->fidelity, "%s", r->fid_text[run]);
  set_phase(r, run, stage_names[k]);
  counts(r, run, sim0, srv0);
  *t0 = gs_monotonic_s();
  slog(r, "stage %s: %s", stage_names[k], r->fid_text[run]);
}

static void end_stage(stage_run *r, int k, int run, stage_report *rep, int sim0, int srv0,
                      double t0)
{
  int sim, srv;
  counts(r, run, &sim, &srv);
  rep->simulations = sim - sim0;
  rep->served = srv - srv0;
  rep->wall_s = gs_monotonic_s() - t0;
  rep->designs = 0;
  rep->simulated = 0;
  for (int i = 0; i < r->nh; i++)
    if (r->h[i].stage == k) {
      rep->designs++;
      rep->simulated += simulated(&r->h[i].info);
    }
  slog(r, "stage %s: %d designs (%d simulated), %d simulations, %d served, %.1f s: %s",
       rep->name, rep->designs, rep->simulated, rep->simulations, rep->served, rep->wall_s,
       rep->note);
}

gs_status stage_solve(stage_run *r, stage_result *res, gs_error *err)
{
  memset(res, 0, sizeof *res);
  r->t_start = gs_monotonic_s();
  r->out_of_time = 0;
  gs_status st;
  int sim0 = 0, srv0 = 0;
  double t0 = 0.0;
  const design_params *dp = &r->base->design;

  begin_stage(r, ST_SCREEN, RUN_SCREEN, &res->stage[ST_SCREEN], &sim0, &srv0, &t0);
  st = begin_all(r, RUN_SCREEN, err);
  set_phase(r, RUN_SCREEN, stage_names[ST_SCREEN]);
  if (st == GS_OK) st = screen(r, &res->stage[ST_SCREEN], err);
  end_stage(r, ST_SCREEN, RUN_SCREEN, &res->stage[ST_SCREEN], sim0, srv0, t0);
  if (st != GS_OK) goto out;

  begin_stage(r, ST_SEARCH, RUN_SCREEN, &res->stage[ST_SEARCH], &sim0, &srv0, &t0);
  set_budget(r, RUN_SCREEN, 3 * dp->search_designs + 10);
  /* the count against the stage's budget, not the cap on proposals */
  set_progress(r, RUN_SCREEN, dp->search_designs);
  st = search(r, &res->stage[ST_SEARCH], err);
  end_stage(r, ST_SEARCH, RUN_SCREEN, &res->stage[ST_SEARCH], sim0, srv0, t0);
  if (st != GS_OK) goto out;

  begin_stage(r, ST_CONFIRM, RUN_CONFIRM, &res->stage[ST_CONFIRM], &sim0, &srv0, &t0);
  st = pick_candidates(r, res, err);
  if (st == GS_OK && res->ncand == 0) {
    snprintf(res->stage[ST_CONFIRM].note, sizeof res->stage[ST_CONFIRM].note,
             "no feasible design to confirm");
    end_stage(r, ST_CONFIRM, RUN_CONFIRM, &res->stage[ST_CONFIRM], sim0, srv0, t0);
    goto out;
  }
  if (st == GS_OK) {
    int S = dp->objective == OBJ_ROBUST ? dp->robust_samples : 0;
    set_budget(r, RUN_CONFIRM, res->ncand * (1 + S) + 1);
    st = begin_all(r, RUN_CONFIRM, err);
    /* the candidates (each with its tolerance samples) and the seed's
     * design as the reference, said in the phase */
    snprintf(r->confirm_phase, sizeof r->confirm_phase, "confirm (%d candidate%s%s + the seed's "
             "design)", res->ncand, res->ncand == 1 ? "" : "s", S > 0 ? " x tolerance samples" : "");
    set_phase(r, RUN_CONFIRM, r->confirm_phase);
    set_progress(r, RUN_CONFIRM, res->ncand * (1 + S) + 1);
  }
  if (st == GS_OK) st = confirm(r, res, &res->stage[ST_CONFIRM], err);
  end_stage(r, ST_CONFIRM, RUN_CONFIRM, &res->stage[ST_CONFIRM], sim0, srv0, t0);
  if (st != GS_OK) goto out;

  res->chosen = 0;
  for (int j = 1; j < res->ncand; j++)
    if (res->cand[j].confirmed < res->cand[res->chosen].confirmed) res->chosen = j;
  const stage_candidate *c = &res->cand[res->chosen];
  const opt_eval_info *ci = &r->cinfo[res->chosen];
  res->found = 1;
  res->best = c->d;
  res->objective = c->confirmed;
  res->nominal = c->nominal;
  res->feasible = ci->feasible;
  res->con = ci->con;
  snprintf(res->status, sizeof res->status, "%s", ci->status);
  decide_verdict(r, res);
  st = scenario_verdicts(r, res, err);
  if (st != GS_OK) goto out;
  for (int j = 0; j < res->ncand; j++)
    if (j != res->chosen && res->cand[j].confirmed - c->confirmed <= res->scatter_dB) res->ties++;
  slog(r, "chosen: n=%d H=%.4f mm H'=%.4f mm alpha=%.4f deg, %.4f dB: %s", c->d.n, c->d.H * 1e3,
       c->d.Hp * 1e3, c->d.alpha * 180.0 / GS_PI, c->confirmed, res->words);

out:
  if (st == GS_EINTR) res->interrupted = 1;
  res->out_of_time = r->out_of_time;
  return st;
}

/* ---- the model-form spread over the envelope ---------------------------- */

gs_status stage_form_set(const stage_run *r, stage_result *res, int f, const double *level,
                         const int *steady, const char *const *why, const con_values *con,
                         gs_error *err)
{
  if (f < 0 || f >= STAGE_FORMS) return GS_FAIL(err, GS_EINTERNAL, "stage: form %d", f);
  stage_form *o = &res->form[f];
  gs_params dflt;
  cfg_defaults(&dflt);
  memset(o, 0, sizeof *o);
  ges_form_kind(f, &o->flexure, &o->coupling);
  o->own = r->base->ring.flexure == o->flexure && r->base->ges.coupling == o->coupling;
  o->project_default = dflt.ring.flexure == o->flexure && dflt.ges.coupling == o->coupling;
  o->con_done = con != NULL;
  if (con) o->con = *con;
  o->stress_max = con && con->static_done ? con->st.stress_max : (double)NAN;
  o->stress_ok = con && con->static_done && (!con->set[CON_STRESS] || con->g[CON_STRESS] <= 0.0);
  for (int i = 0; i < res->npts; i++) o->level_dB[i] = steady[i] ? level[i] : (double)NAN;
  double f_obj = (double)NAN;
  gs_status st = opt_levels_objective(r->run[RUN_CONFIRM], level, steady, why, &f_obj, o->status,
                                      sizeof o->status, err);
  if (st != GS_OK) return st;
  o->done = 1;
  for (int i = 0; i < res->npts; i++) o->nsteady += steady[i] != 0;
  o->objective_dB = f_obj;
  o->rigid_objective_dB = res->rigid_objective;
  o->diff_dB = o->objective_dB - o->rigid_objective_dB;
  char w[200];
  o->kind = verdict_words(o->diff_dB, res->scatter_dB, "the rigid support", w, sizeof w);
  if (o->nsteady < res->npts)
    snprintf(o->words, sizeof o->words, "%s; %d of %d point(s) not steady: the failure penalty "
             "is in its objective", w, res->npts - o->nsteady, res->npts);
  else
    snprintf(o->words, sizeof o->words, "%s", w);
  res->nforms = STAGE_FORMS; /* the spread is present (slots with done = 0: not run) */
  return GS_OK;
}

int stage_form_own(const stage_run *r, stage_result *res, const con_values *con, gs_error *err)
{
  for (int f = 0; f < STAGE_FORMS; f++) {
    int fl, cp;
    ges_form_kind(f, &fl, &cp);
    if (fl != r->base->ring.flexure || cp != r->base->ges.coupling) continue;
    const opt_eval_info *ci = &r->cinfo[res->chosen];
    double lev[GS_MAX_ENVELOPE];
    int ok[GS_MAX_ENVELOPE];
    for (int i = 0; i < res->npts; i++) {
      ok[i] = ci->steady[i] && isfinite(ci->level_dB[i]);
      lev[i] = ok[i] ? ci->level_dB[i] : (double)NAN;
    }
    if (stage_form_set(r, res, f, lev, ok, NULL, con, err) != GS_OK) return -1;
    return f;
  }
  return -1;
}

void stage_forms_summary(stage_result *res)
{
  int n = 0;
  char names[STAGE_FORMS][48], dis[1800];
  const char *np[STAGE_FORMS];
  verdict_kind k[STAGE_FORMS];
  double d[STAGE_FORMS];
  for (int f = 0; f < STAGE_FORMS; f++) {
    const stage_form *o = &res->form[f];
    if (!o->done) continue;
    snprintf(names[n], sizeof names[n], "%s / %s", ring_flexure_name(o->flexure),
             ges_coupling_name(o->coupling));
    np[n] = names[n];
    k[n] = o->kind;
    d[n++] = o->diff_dB;
  }
  char notes[STAGE_FORMS][320];
  const char *nt[STAGE_FORMS];
  for (int i = 0, f = 0; f < STAGE_FORMS; f++) {
    const stage_form *o = &res->form[f];
    if (!o->done) continue;
    nt[i] = notes[i];
    notes[i][0] = '\0';
    if (res->damping_searched) {
      char ph[240];
      breakeven_phrase(&o->damping, res->damping_scatter_dB, ph, sizeof ph);
      if (isfinite(res->damping_assumed))
        snprintf(notes[i], sizeof notes[i], "at the assumed damping %.3g, %s (screening fidelity)",
                 res->damping_assumed, ph);
      else
        snprintf(notes[i], sizeof notes[i], "at the config's damping, %s (screening fidelity)", ph);
    }
    i++;
  }
  const int agree = verdict_disagreement(res->kind, n, k, d, np, nt, "not available", dis,
                                         sizeof dis);
  if (n == 0) {
    snprintf(res->forms_words, sizeof res->forms_words, "the model-form spread was not run");
    return;
  }
  const char *what = res->kind == VERDICT_QUIETER  ? "quieter than the rigid support"
                     : res->kind == VERDICT_LOUDER ? "louder than the rigid support"
                     : res->kind == VERDICT_SAME   ? "indistinguishable from the rigid support"
                                                   : "not available";
  if (agree == n)
    snprintf(res->forms_words, sizeof res->forms_words, "%s under %d of %d model forms: the "
             "verdict holds under every form", what, agree, n);
  else
    snprintf(res->forms_words, sizeof res->forms_words, "%s under %d of %d model forms; the "
             "others disagree: %s", what, agree, n, dis);
}
