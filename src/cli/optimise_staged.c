/*
 * optimise_staged.c - `gesopt optimise` with design.strategy: staged
 * (optim/stage.h): the stages, the outputs and the terminal summary with the
 * verdict against the rigid support.
 */
#include "cli/optimise_staged.h"
#include "optim/design.h"
#include "solve/harmonics.h"
#include "cli/provenance.h"
#include "base/units.h"

#include "base/alloc.h"
#include "base/util.h"
#include "signal/objective.h"
#include "optim/stage.h"
#include "report/report.h"
#include "studies/study.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The stores of a staged run (one per fidelity and scenario), as the
 * messages name them. */
#define STAGED_STORES "store*.sqlite"

static void print_summary(const stage_result *r, const char *dir)
{
  printf("\nstages:\n");
  for (int k = 0; k < STAGE_COUNT; k++) {
    const stage_report *s = &r->stage[k];
    printf("  %-8s %-36s budget %3d: %3d designs (%3d simulated), %4d simulations, %4d served, "
           "%6.1f s; %s\n",
           s->name ? s->name : "-", s->fidelity, s->budget, s->designs, s->simulated,
           s->simulations, s->served, s->wall_s, s->note);
  }
  if (!r->found) return;
  printf("candidates at confirmation:\n");
  for (int j = 0; j < r->ncand; j++) {
    const stage_candidate *c = &r->cand[j];
    printf("  %s n = %2d, H = %.4f mm, H' = %.4f mm, alpha = %.3f deg: confirmed %.2f dB",
           j == r->chosen ? "*" : " ", c->d.n, c->d.H * 1e3, c->d.Hp * 1e3,
           c->d.alpha * 180.0 / GS_PI, c->confirmed);
    if (c->samples > 0 || c->infeasible_samples > 0)
      printf(" (robust: +-%.2f dB over %d samples, %d infeasible)", c->sd, c->samples,
             c->infeasible_samples);
    printf(" (screening %.2f dB, surrogate %.2f dB)\n", c->observed, c->search_mean);
  }
  if (r->ties > 0)
    printf("  %d other candidate%s within the scatter (%.2f dB) of the chosen one: not "
           "resolved\n", r->ties, gs_plural(r->ties), r->scatter_dB);
  printf("verdict at every envelope point (chosen design; seed's design n %d, H %g, H' %g, "
         "alpha %g as reference):\n", r->seed.n, r->seed.H / GS_MM, r->seed.Hp / GS_MM,
         r->seed.alpha * GS_DEG_PER_RAD);
  printf("  %8s %8s %9s %9s %9s  %s\n", "load N", "r/min", "GES dB", "rigid dB", "seed dB",
         "chosen design");
  for (int i = 0; i < r->npts; i++) {
    const stage_point_verdict *p = &r->point[i];
    printf("  %8.0f %8.0f %9.2f %9.2f %9.2f  %s\n", p->load, p->speed * 60.0 / (2.0 * GS_PI),
           p->level_dB, p->rigid_dB, p->seed_dB, p->words);
  }
  if (r->nscenarios > 0)
    printf("VERDICT over the envelope under scenario %s (the first; its levels above): the "
           "chosen design is %s (%.2f dB, rigid support %.2f dB, same aggregation)\n",
           r->scenario[0].name, r->words, r->verdict_objective, r->rigid_objective);
  else if (r->left_out == 0)
    printf("VERDICT over the envelope: the chosen design is %s (objective %.2f dB, rigid support "
           "%.2f dB, same aggregation)\n", r->words, r->nominal, r->rigid_objective);
  else
    printf("VERDICT over the envelope points steady on both supports: the chosen design is %s "
           "(%.2f dB, rigid support %.2f dB, same aggregation); not steady, so left out of the "
           "verdict and penalised in the objective (%.2f dB): %s\n",
           r->words, r->verdict_objective, r->rigid_objective, r->nominal, r->left_out_points);
  if (r->nscenarios > 0) {
    printf("the chosen design under each scenario (design.scenarios; confirmation fidelity, each "
           "against its own rigid support):\n");
    printf("  %-20s %12s %12s %12s  %s\n", "scenario", "objective dB", "rigid dB", "GES-rigid dB",
           "verdict");
    for (int s = 0; s < r->nscenarios; s++) {
      const stage_scenario *o = &r->scenario[s];
      printf("  %-20s %12.2f %12.2f %+12.2f  %s%s\n", o->name, o->objective_dB,
             o->rigid_objective_dB, o->diff_dB, o->words,
             strcmp(o->status, "ok") ? " [not every point steady: penalised]" : "");
    }
    printf("VERDICT over the scenarios: the chosen design is %s (objective %.2f dB: the %s of "
           "the %d scenarios' objectives)\n", r->scenarios_words, r->objective,
           r->aggregate == SCEN_WORST ? "largest" : "mean", r->nscenarios);
  }
  if (r->caution[0]) printf("CAUTION: the confirmation's settings are %s\n", r->caution);
  if (isfinite(r->seed_objective))
    printf("the seed's design is %s (objective %.2f dB); the chosen design is %s\n", r->seed_words,
           r->seed_objective, r->seed_vs_best);
  else
    printf("the seed's design is %s; the chosen design is %s\n", r->seed_words, r->seed_vs_best);
  if (r->nscenarios > 0)
    printf("the seed's design over the scenarios: %.2f dB (the %s, as the optimiser judged it; the "
           "chosen design's %.2f dB)\n", r->seed_scenarios_objective,
           r->aggregate == SCEN_WORST ? "largest" : "mean", r->objective);
  printf("explored: %s\n", r->coverage);
  if (r->out_of_time)
    printf("NOTE: the time budget design.max_time_s ended the run before its stage budgets "
           "(see the stages above)\n");
  if (r->unexplored > 0)
    printf("NOTE: the budget left %d free variable(s) unexplored; raise design.screen_designs "
           "or design.search_designs\n", r->unexplored);
  (void)dir;
}

/* The stage_setup of x's run. */
static void staged_setup(const optimise_ctx *x, stage_setup *s)
{
  memset(s, 0, sizeof *s);
  s->base = x->p;
  s->point_fn = x->point_fn;
  s->point_ctx = x->point_ctx;
  s->static_fn = x->static_fn;
  s->store = x->store;
  s->store_dir = x->dir;
  s->hash_salt = x->hash_salt;
  s->config_json = x->config_json;
  s->jobs = x->jobs;
  s->cancel = x->stop;
  s->progress = x->progress;
  s->log = x->on_log;
  s->cb_ctx = x->cb_ctx;
}

/* best.json's harmonic_coincidences added to j: the chosen design's
 * resonances against k f_vc at every envelope point (solve/harmonics.h),
 * as `gesopt stiffness DIR/best.yaml --json` lists them. */
static gs_status best_harmonics(const gs_params *p, const opt_design *best, json_t *bj,
                                gs_error *err)
{
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  design_apply(p, best, q);
  harmonics *h = NULL;
  gs_status st = harmonics_compute(q, &h, err);
  gs_free(q);
  if (st != GS_OK) return st;
  json_t *j = harmonics_json(h);
  harmonics_destroy(h);
  if (!j || json_object_set_new(bj, "harmonic_coincidences", j) != 0)
    return GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
  return GS_OK;
}

/* The staged run, for the tail's history and best.json (optimise_tail). */
typedef struct staged_out {
  const optimise_ctx *x;
  const stage_run *run;
  const stage_result *res;
} staged_out;

static gs_status staged_history(const void *ctx, const char *path, gs_error *err)
{
  const staged_out *so = ctx;
  return stage_write_history(so->run, path, err);
}

/* best.json's object: the staged one (stage_best_json) with the
 * harmonic coincidences. */
static json_t *staged_best_json(const void *ctx, gs_error *err)
{
  const staged_out *so = ctx;
  json_t *j = stage_best_json(so->run, so->res, err);
  if (j && best_harmonics(so->x->p, &so->res->best, j, err) != GS_OK) {
    json_decref(j);
    return NULL;
  }
  return j;
}

/* After stage_solve returned *st: the model-form spread over the envelope
 * and its damping (an interruption there makes the run interrupted, *st
 * and *err), then the tail of every strategy (optimise_tail_write: the
 * design run, the outputs, the report).  The outputs' status; a failure is
 * in *werr, told there. */

static gs_status staged_write(const optimise_ctx *x, const stage_run *run, stage_result *res,
                              gs_status *st, gs_error *err, int *write_out, gs_error *werr)
{
  int complete = *st == GS_OK;
  /* the model-form spread over the envelope belongs to the result: it runs
   * before best.json is written, which records it; interrupted, the run is
   * (its simulations are in the stores of DIR/forms for the resume) */
  if (complete && res->found && !res->out_of_time && x->p->design.form_spread) {
    gs_error ferr;
    gs_error_clear(&ferr);
    gs_status fs = optimise_envelope_spread(x, run, res, &ferr);
    if (fs == GS_EINTR || (x->stop && *x->stop)) {
      *st = GS_EINTR;
      *err = ferr;
      complete = 0;
      res->interrupted = 1; /* best.json: not a completed result */
    } else if (fs != GS_OK) {
      fprintf(stderr, "gesopt optimise: model-form spread over the envelope: %s\n", ferr.msg);
      if (x->log) fprintf(x->log, "model-form spread over the envelope: failed: %s\n", ferr.msg);
    }
  }
  /* its break-even support damping (design.damping_break_even): a failure
   * leaves the spread without it, an interrupt is resumable */
  if (complete && res->nforms > 0 && x->p->design.damping_break_even) {
    gs_error derr;
    gs_error_clear(&derr);
    gs_status ds = optimise_envelope_damping(x, run, res, &derr);
    if (ds == GS_EINTR || (x->stop && *x->stop)) {
      *st = GS_EINTR;
      *err = derr;
      complete = 0;
      res->interrupted = 1;
    } else if (ds != GS_OK) {
      res->damping_searched = 0;
      stage_forms_summary(res);
      fprintf(stderr, "gesopt optimise: break-even support damping: %s\n", derr.msg);
      if (x->log) fprintf(x->log, "break-even support damping: failed: %s\n", derr.msg);
    }
  }
  /* the design run at the config's own fidelity (its slices and window:
   * what `gesopt simulate DIR/best.yaml` gives), not the confirmation's;
   * none when the time budget ended the stages */
  char skipped[300], skipped_log[300];
  snprintf(skipped, sizeof skipped, "the time budget design.max_time_s (%g s) ended the run "
                                    "early; the design run and the model-form spread were "
                                    "skipped", x->p->design.max_time);
  snprintf(skipped_log, sizeof skipped_log, "time budget design.max_time_s %g s reached: stages "
                                            "ended early, design run and model-form spread "
                                            "skipped", x->p->design.max_time);
  staged_out so = {.x = x, .run = run, .res = res};
  const optimise_tail t = {
    .p = x->p,
    .dir = x->dir,
    .best = &res->best,
    .found = res->found,
    .final_runs = x->design_run && !res->out_of_time,
    .jobs = x->jobs,
    .stop = x->stop,
    .log = x->log,
    .pg = x->pg,
    .wrote = x->wrote,
    .status = res->status,
    .status_len = sizeof res->status,
    .interrupted = &res->interrupted,
    .write_history = staged_history,
    .best_json = staged_best_json,
    .ctx = &so,
    .skipped = res->out_of_time ? skipped : NULL,
    .skipped_log = skipped_log,
    .stores = STAGED_STORES,
  };
  return optimise_tail_write(&t, st, err, write_out, werr);
}

/* The active constraints and the variables at a bound of the chosen
 * design, in the words best.json stores (con_describe, verdict_at_bound). */
static void print_edges(const gs_params *base, const stage_result *res)
{
  gs_params *p = gs_malloc(sizeof *p);
  opt_space sp;
  gs_error e;
  gs_error_clear(&e);
  if (!p) return;
  design_apply(base, &res->best, p);
  const double fmax = con_max_load(p);
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc d;
    if (con_describe(p, fmax, &res->con, i, &d) && d.active)
      printf("NOTE: the design sits on the %s constraint: %.4g against the limit %.4g %s (margin "
             "%.2f %%, %s)\n", d.name, d.value, d.limit, d.unit, d.margin_pct, d.load_case);
  }
  if (design_space_init(base, &sp, &e) == GS_OK) {
    verdict_bound b[OPT_NVAR];
    int m = verdict_at_bound(&sp, &res->best, b);
    for (int i = 0; i < m; i++) {
      char w[VERDICT_WORDS];
      verdict_bound_words(&b[i], w, sizeof w);
      printf("NOTE: %s\n", w);
    }
  }
  gs_free(p);
}

/* The best design and its objective on stdout, after the summary. */
static void print_best(const optimise_ctx *x, const stage_result *res, gs_status st,
                       int write_out, gs_status wst)
{
  if (!res->found) return;
  printf("best design: n = %d, H = %.4f mm, H' = %.4f mm, alpha = %.4f deg%s\n", res->best.n,
         res->best.H * 1e3, res->best.Hp * 1e3, res->best.alpha * 180.0 / GS_PI,
         res->feasible ? "" : " (INFEASIBLE: no feasible design found)");
  printf("objective: %.4f dB (%s, confirmed at %s)\n", res->objective,
         obj_kind_name(x->p->design.objective), res->stage[2].fidelity);
  print_edges(x->p, res);
  optimise_print_results(x->dir, st, write_out, wst);
}

/* The exit status of a run that ended with st (err) and wrote its outputs
 * with wst; on stderr the resume command or why the run failed. */
static int staged_exit(const optimise_ctx *x, const stage_result *res, gs_status st,
                       const gs_error *err, gs_status wst)
{
  int rc = optimise_print_end(x->c, x->dir, x->jobs, STAGED_STORES, st, err);
  if (rc != CLI_GO) return rc;
  if (wst != GS_OK) return 1;
  if (!res->found || !res->feasible) {
    fprintf(stderr, "gesopt optimise: no feasible design produced a steady level; see "
                    "%s/log.txt\n", x->dir);
    return 1;
  }
  return 0;
}

int optimise_staged(const optimise_ctx *x)
{
  int rc = 0;
  gs_error err, werr;
  gs_error_clear(&err);
  gs_error_clear(&werr);
  stage_run *run = NULL;
  stage_result *res = gs_calloc(1, sizeof *res);
  if (!res) {
    fprintf(stderr, "gesopt optimise: out of memory\n");
    return 1;
  }
  stage_setup s;
  staged_setup(x, &s);
  gs_status st = stage_create(&s, &run, &err);
  if (st != GS_OK) {
    rc = cli_report("optimise", &err);
    goto cleanup;
  }
  st = stage_solve(run, res, &err);
  if (x->tty) fputc('\n', stderr);
  int write_out = 0;
  gs_status wst = staged_write(x, run, res, &st, &err, &write_out, &werr);
  print_summary(res, x->dir);
  if (run) optimise_print_envelope_spread(run, res);
  print_best(x, res, st, write_out, wst);
  cli_wrote_print(x->dir, x->wrote);
  rc = staged_exit(x, res, st, &err, wst);
cleanup:
  stage_destroy(run);
  gs_free(res);
  return rc;
}
