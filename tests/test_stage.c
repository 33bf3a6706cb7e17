/*
 * test_stage.c - the staged outer loop (optim/stage.h) against the analytic
 * objective of optim/testfn.h, whose optimum is known: unconstrained
 * (n 23, H 0.43 mm, H' 0.9 mm, alpha 2.7 deg) and with a stress limit that
 * moves it (n 24, H = 2.4 mm / sqrt(24) = 0.48990 mm); the fix_* flags in
 * every stage; history rows of every stage; resume after a kill in the
 * search stage re-simulates nothing stored; OpenMP = serial; the robust
 * objective's tolerance samples; the Gaussian process, the Sobol sample and
 * the verdict words on hand-worked cases.
 */
#include <criterion/criterion.h>

#include "optim/gp.h"
#include "optim/sample.h"
#include "optim/stage.h"
#include "optim/testfn.h"
#include "optim/verdict.h"
#include "helpers.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)

/* The hand-built parameter set of test_optim.c, staged. */
static void stage_params(gs_params *p)
{
  memset(p, 0, sizeof *p);
  p->ges.arc_count = 24;
  p->ges.beam_thickness = 0.4e-3;
  p->ges.groove_gap = 1.2e-3;
  p->ges.transition_angle = 2.5 * DEG;
  p->ges.bore = 80e-3;
  p->ges.outside_diameter = 100e-3;
  p->ges.width = 16e-3;
  p->ges.E = 206e9;
  p->ges.nu = 0.3;
  p->ges.allowable_stress = 1e12;
  p->operating.radial_load = 1000.0;
  p->operating.speed = 1047.1975511965977;
  p->model.support = SUPPORT_GES;
  p->model.slices = 16;
  p->steady.measure_revolutions = 8.0;
  p->steady.max_revolutions = 40.0;
  p->envelope.count = 2;
  p->envelope.point[0] = (envelope_point){1000.0, 800.0, 1.0};
  p->envelope.point[1] = (envelope_point){1500.0, 1200.0, 3.0};
  design_params *d = &p->design;
  d->n_min = 16;
  d->n_max = 32;
  d->H_min = 0.2e-3;
  d->H_max = 0.8e-3;
  d->Hp_min = 0.4e-3;
  d->Hp_max = 1.6e-3;
  d->alpha_min = 1.0 * DEG;
  d->alpha_max = 5.0 * DEG;
  d->objective = OBJ_ENERGY_MEAN;
  d->kappa = 1.0;
  d->safety_factor = 1.0;
  d->dynamic_factor = 1.0;
  d->deflection_margin = 0.5;
  d->min_wall = 1e-3;
  snprintf(d->algorithm, sizeof d->algorithm, "LN_SBPLX");
  snprintf(d->local_algorithm, sizeof d->local_algorithm, "LN_SBPLX");
  d->strategy = INT_STAGED;
  d->max_evaluations = 400;
  d->seed = 4242;
  d->initial_step = 0.2;
  d->failure_penalty = 10.0;
  d->screen_designs = 48;
  d->screen_slices = 6;
  d->screen_measure_revolutions = 2.0;
  d->screen_max_revolutions = 20.0;
  d->search_designs = 24;
  d->confirm_count = 3;
  d->confirm_measure_revolutions = 12.0;
  /* the analytic objective has no scatter: a small floor lets the
   * surrogate resolve its bowl */
  d->level_scatter = 0.01;
  d->tol_H = 0.01e-3;
  d->tol_Hp = 0.02e-3;
  d->tol_alpha = 0.1 * DEG;
  d->robust_samples = 4;
}

static double analytic_energy_mean(const gs_params *p, int n, double H, double Hp, double a)
{
  double num = 0.0, den = 0.0;
  for (int i = 0; i < p->envelope.count; i++) {
    const envelope_point *e = &p->envelope.point[i];
    double L = testfn_level(n, H, Hp, a, e->radial_load, e->speed);
    num += e->weight * pow(10.0, L / 10.0);
    den += e->weight;
  }
  return 10.0 * log10(num / den);
}

typedef struct srun {
  gs_status status;
  stage_result *res;
  long calls;
  gs_error err;
  char history[512];
} srun;

static char *tmpdir(void)
{
  char *t = strdup("/tmp/gesopt_stage_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  return t;
}

/* Run the stages; dir != NULL: stores in dir (store_dir), history written
 * to dir/history.csv, else to a fresh folder. */
static void run_stage(const gs_params *p, const char *dir, int jobs, testfn_ctx *tc,
                      volatile int *cancel, srun *out)
{
  stage_setup s;
  memset(&s, 0, sizeof s);
  s.base = p;
  s.point_fn = testfn_point;
  s.point_ctx = tc;
  s.static_fn = testfn_static;
  s.store_dir = dir;
  s.jobs = jobs;
  s.cancel = cancel;
  stage_run *r = NULL;
  gs_error_clear(&out->err);
  out->res = calloc(1, sizeof *out->res);
  cr_assert_not_null(out->res);
  gs_status st = stage_create(&s, &r, &out->err);
  cr_assert_eq(st, GS_OK, "stage_create: %s", out->err.msg);
  long before = tc->calls;
  out->status = stage_solve(r, out->res, &out->err);
  out->calls = tc->calls - before;
  char *own = dir ? NULL : tmpdir();
  snprintf(out->history, sizeof out->history, "%s/history.csv", dir ? dir : own);
  gs_error e;
  cr_assert_eq(stage_write_history(r, out->history, &e), GS_OK, "%s", e.msg);
  if (out->res->found) {
    char path[600];
    snprintf(path, sizeof path, "%s/best.json", dir ? dir : own);
    cr_assert_eq(stage_write_best(r, out->res, path, &e), GS_OK, "%s", e.msg);
  }
  free(own);
  stage_destroy(r);
}

/* ---- the known optima -------------------------------------------------- */

Test(stage, finds_the_unconstrained_optimum)
{
  gs_params p;
  stage_params(&p);
  testfn_ctx tc = {0};
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert(r.res->found);
  double fopt = analytic_energy_mean(&p, 23, 0.43e-3, 0.9e-3, 2.7 * DEG);
  cr_assert_eq(r.res->best.n, 23);
  cr_expect_float_eq(r.res->best.H, 0.43e-3, 0.01e-3, "H %.5f mm", r.res->best.H * 1e3);
  cr_expect_float_eq(r.res->best.Hp, 0.9e-3, 0.1e-3, "H' %.5f mm", r.res->best.Hp * 1e3);
  cr_expect_float_eq(r.res->best.alpha, 2.7 * DEG, 0.3 * DEG);
  cr_assert_lt(r.res->objective - fopt, 0.01, "objective %.6f dB, optimum %.6f dB",
               r.res->objective, fopt);
  /* every n screened; the verdict against the rigid support (75 dB + the
   * same load and speed terms: 5 dB above the bowl) */
  cr_expect_eq(r.res->unexplored, 0, "%s", r.res->coverage);
  cr_expect_not_null(strstr(r.res->coverage, "n 17 of 17 values"), "%s", r.res->coverage);
  cr_assert_eq(r.res->kind, VERDICT_QUIETER, "%s", r.res->words);
  /* the rigid levels are the bowl's bottom + 5 dB at every point */
  cr_expect_float_eq(r.res->rigid_objective, fopt + 5.0, 1e-9);
  cr_expect_float_eq(r.res->diff_dB, r.res->nominal - r.res->rigid_objective, 1e-12);
  for (int i = 0; i < r.res->npts; i++)
    cr_expect_eq(r.res->point[i].kind, VERDICT_QUIETER, "%s", r.res->point[i].words);
  /* the seed's design as the reference row: its analytic level */
  cr_expect_float_eq(r.res->seed_objective, analytic_energy_mean(&p, 24, 0.4e-3, 1.2e-3, 2.5 * DEG),
                     1e-9);
  free(r.res);
}

Test(stage, finds_the_stress_constrained_optimum)
{
  gs_params p;
  stage_params(&p);
  /* stress 100 MPa (F/1000 N)(24/n)(0.4 mm/H)^2 <= 100 MPa at 1500 N:
   * H >= 2.4 mm / sqrt(n); the optimum moves to n 24, H 0.48990 mm */
  p.ges.allowable_stress = 100e6;
  testfn_ctx tc = {0};
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  double Hc = 2.4e-3 / sqrt(24.0);
  double fopt = analytic_energy_mean(&p, 24, Hc, 0.9e-3, 2.7 * DEG);
  cr_expect_eq(r.res->best.n, 24);
  cr_expect_float_eq(r.res->best.H, Hc, 0.01e-3, "H %.5f mm", r.res->best.H * 1e3);
  cr_assert(r.res->best.H >= 2.4e-3 / sqrt((double)r.res->best.n) - 1e-10, "feasible");
  /* the optimum lies on the stress boundary: EI closes in on it from the
   * feasible side; 0.05 dB is 4 um of H there, less than the level's
   * scatter and the manufacturing tolerance of H (10 um) */
  cr_assert_lt(r.res->objective - fopt, 0.05, "objective %.6f dB, optimum %.6f dB",
               r.res->objective, fopt);
  free(r.res);
}

/* ---- fix_*, history ---------------------------------------------------- */

Test(stage, fix_flags_hold_in_every_stage_and_history_has_every_stage)
{
  gs_params p;
  stage_params(&p);
  p.design.fix_Hp = 1;
  p.design.fix_alpha = 1;
  p.design.screen_designs = 24;
  p.design.search_designs = 8;
  testfn_ctx tc = {0};
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert_float_eq(r.res->best.Hp, 1.2e-3, 1e-12);
  cr_assert_float_eq(r.res->best.alpha, 2.5 * DEG, 1e-12);
  cr_assert_eq(r.res->best.n, 23);
  cr_expect_not_null(strstr(r.res->coverage, "H' fixed"), "%s", r.res->coverage);
  FILE *f = fopen(r.history, "r");
  cr_assert_not_null(f);
  char line[4096];
  cr_assert_not_null(fgets(line, sizeof line, f));
  cr_assert_not_null(strstr(line, ",stage,fidelity,role"), "%s", line);
  int rows[3] = {0, 0, 0};
  while (fgets(line, sizeof line, f)) {
    int idx, n;
    double H, Hp, a;
    cr_assert_eq(sscanf(line, "%d,%d,%lf,%lf,%lf", &idx, &n, &H, &Hp, &a), 5, "%s", line);
    cr_expect_float_eq(Hp, 1.2, 1e-9, "%s", line);
    cr_expect_float_eq(a, 2.5, 1e-9, "%s", line);
    rows[0] += strstr(line, ",screen,\"6 slices") != NULL;
    rows[1] += strstr(line, ",search,\"6 slices") != NULL;
    rows[2] += strstr(line, ",confirm,\"16 slices, 12 rev window") != NULL;
  }
  fclose(f);
  /* 24 rounded up to 2 per n (sliced Latin hypercube over 17 values of n) */
  cr_expect_eq(rows[0], 34);
  cr_expect_gt(rows[1], 0);
  cr_expect_eq(rows[2], r.res->ncand + 1, "candidates and the seed's design");
  free(r.res);
}

/* ---- resume, OpenMP ---------------------------------------------------- */

Test(stage, killed_in_search_resumes_there_and_simulates_nothing_stored)
{
  gs_params p;
  stage_params(&p);
  p.design.screen_designs = 24;
  p.design.search_designs = 10;
  testfn_ctx t0 = {0};
  srun full;
  run_stage(&p, NULL, 1, &t0, NULL, &full);
  cr_assert_eq(full.status, GS_OK, "%s", full.err.msg);

  char *dir = tmpdir();
  volatile int cancel = 0;
  /* 2 rigid + 34 x 2 screening points (24 rounded up to 2 per n), then
   * the search stage */
  testfn_ctx t1 = {0};
  t1.cancel_after = 80;
  t1.cancel = &cancel;
  srun a;
  run_stage(&p, dir, 1, &t1, &cancel, &a);
  cr_assert_eq(a.status, GS_EINTR, "%s", a.err.msg);
  cr_assert(a.res->stage[1].designs > 0, "killed in the search stage");
  cr_assert_eq(a.res->found, 0);

  testfn_ctx t2 = {0};
  srun b;
  run_stage(&p, dir, 1, &t2, NULL, &b);
  cr_assert_eq(b.status, GS_OK, "%s", b.err.msg);
  cr_assert_eq(b.res->best.n, full.res->best.n);
  cr_assert_float_eq(b.res->best.H, full.res->best.H, 1e-15);
  cr_assert_float_eq(b.res->best.Hp, full.res->best.Hp, 1e-15);
  cr_assert_float_eq(b.res->best.alpha, full.res->best.alpha, 1e-15);
  cr_assert_eq(b.res->objective, full.res->objective);
  /* nothing simulated twice: the two parts together ran what one run ran */
  cr_assert_eq(a.calls + b.calls, full.calls, "%ld + %ld vs %ld", a.calls, b.calls, full.calls);
  cr_assert_gt(b.res->stage[0].served, 0);
  cr_assert_eq(b.res->stage[0].simulations, 0, "screening is all stored");
  free(a.res);
  free(b.res);
  free(full.res);
  free(dir);
}

Test(stage, openmp_equals_serial)
{
  gs_params p;
  stage_params(&p);
  p.design.screen_designs = 20;
  p.design.search_designs = 6;
  testfn_ctx t1 = {0}, t2 = {0};
  srun a, b;
  run_stage(&p, NULL, 1, &t1, NULL, &a);
  run_stage(&p, NULL, 2, &t2, NULL, &b);
  cr_assert_eq(a.status, GS_OK);
  cr_assert_eq(b.status, GS_OK);
  cr_assert_eq(a.res->best.n, b.res->best.n);
  cr_assert_eq(a.res->best.H, b.res->best.H);
  cr_assert_eq(a.res->objective, b.res->objective);
  cr_assert_eq(a.calls, b.calls);
  free(a.res);
  free(b.res);
}

/* ---- robust objective --------------------------------------------------- */

Test(stage, robust_confirmation_averages_the_tolerance_samples)
{
  gs_params p;
  stage_params(&p);
  p.design.objective = OBJ_ROBUST;
  p.design.screen_designs = 24;
  p.design.search_designs = 6;
  p.design.confirm_count = 2;
  testfn_ctx tc = {0};
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  const stage_candidate *c = &r.res->cand[r.res->chosen];
  cr_assert_eq(c->samples + c->infeasible_samples, 4);
  /* on a bowl every perturbation is louder than its centre near the
   * optimum: the robust mean lies above the nominal value */
  cr_expect_geq(c->confirmed, c->nominal - 1e-9);
  cr_expect_gt(c->sd, 0.0);
  /* the mean of 1 + 4 analytic values, recomputed */
  double z[12];
  gs_error e;
  cr_assert_eq(sample_normal3(4, z, &e), GS_OK);
  double sum = analytic_energy_mean(&p, c->d.n, c->d.H, c->d.Hp, c->d.alpha);
  for (int i = 0; i < 4; i++) {
    opt_design d = c->d;
    d.H += p.design.tol_H * z[3 * i];
    d.Hp += p.design.tol_Hp * z[3 * i + 1];
    d.alpha += p.design.tol_alpha * z[3 * i + 2];
    opt_key k = design_key(&d);
    d = design_from_key(&k);
    sum += analytic_energy_mean(&p, d.n, d.H, d.Hp, d.alpha);
  }
  cr_expect_float_eq(c->confirmed, sum / 5.0, 1e-9);
  free(r.res);
}

/* ---- pieces --------------------------------------------------------------- */

Test(stage_gp, interpolates_with_small_noise_and_ei_formula)
{
  /* y = 3.17 sin(5.3 x) + 70.2 at 9 points */
  double x[9], y[9];
  for (int i = 0; i < 9; i++) {
    x[i] = 0.0625 + 0.109375 * i;
    y[i] = 70.2 + 3.17 * sin(5.3 * x[i]);
  }
  gp_model *g = NULL;
  gs_error e;
  cr_assert_eq(gp_fit(9, 1, x, y, 0.001, &g, &e), GS_OK, "%s", e.msg);
  for (int i = 0; i < 9; i++) {
    double mu, sd;
    gp_predict(g, &x[i], &mu, &sd);
    cr_expect_float_eq(mu, y[i], 0.02, "x %.4f: %.5f vs %.5f", x[i], mu, y[i]);
  }
  double xm = 0.37, mu, sd;
  gp_predict(g, &xm, &mu, &sd);
  cr_expect_float_eq(mu, 70.2 + 3.17 * sin(5.3 * xm), 0.1);
  double ei = gp_ei(g, &xm, 69.9);
  double z = (69.9 - mu) / sd;
  cr_expect_float_eq(ei, (69.9 - mu) * gp_norm_cdf(z) + sd * gp_norm_pdf(z), 1e-12);
  cr_expect_geq(ei, 0.0);
  gp_destroy(g);
  cr_assert_eq(gp_fit(1, 1, x, y, 0.1, &g, &e), GS_EINPUT);
  gp_destroy(NULL);
}

Test(stage_sample, every_n_gets_a_sample)
{
  gs_params p;
  stage_params(&p);
  opt_space s;
  gs_error e;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_OK);
  double u[24 * 4];
  cr_assert_eq(sample_screen(&s, 24, u, &e), GS_OK);
  int seen[17] = {0};
  for (int i = 0; i < 24; i++) {
    for (int j = 0; j < 4; j++) cr_assert(u[i * 4 + j] >= 0.0 && u[i * 4 + j] <= 1.0);
    seen[(int)design_from_unit(&s, OPT_N, u[i * 4]) - 16]++;
  }
  for (int k = 0; k < 17; k++) cr_expect(seen[k] == 1 || seen[k] == 2, "n %d: %d", 16 + k, seen[k]);
}

/* The sliced Latin hypercube (sample.h): m designs for every n; each
 * continuous variable takes all T = 17 m levels i / (T - 1), bounds
 * included, once; each n takes one level from each of the m coarse
 * strata. */
Test(stage_sample, sliced_latin_hypercube_strata)
{
  gs_params p;
  stage_params(&p);
  opt_space s;
  gs_error e;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_OK);
  enum { M = 3, T = 17 * M };
  double u[T * 4];
  cr_assert_eq(sample_screen_sliced(&s, M, 7u, u, &e), GS_OK, "%s", e.msg);
  for (int j = 1; j < 4; j++) {
    int used[T] = {0};
    for (int i = 0; i < T; i++) {
      int lev = (int)lround(u[i * 4 + j] * (T - 1));
      cr_assert_float_eq(u[i * 4 + j], (double)lev / (T - 1), 1e-12);
      used[lev]++;
      int n = (int)design_from_unit(&s, OPT_N, u[i * 4]);
      cr_assert_eq(n, 16 + i / M, "rows of one n are consecutive");
    }
    for (int l = 0; l < T; l++) cr_expect_eq(used[l], 1, "variable %d level %d", j, l);
    for (int c = 0; c < 17; c++) {
      int strata[M] = {0};
      for (int k = 0; k < M; k++) strata[(int)lround(u[(c * M + k) * 4 + j] * (T - 1)) / 17]++;
      for (int k = 0; k < M; k++) cr_expect_eq(strata[k], 1, "n %d variable %d", 16 + c, j);
    }
  }
  /* deterministic */
  double v[T * 4];
  cr_assert_eq(sample_screen_sliced(&s, M, 7u, v, &e), GS_OK);
  cr_assert_eq(memcmp(u, v, sizeof u), 0);
}

/* design.max_time_s ends the stages between designs and says so */
Test(stage, time_budget_ends_the_stages_and_says_so)
{
  gs_params p;
  stage_params(&p);
  p.design.max_time = 1e-9;
  testfn_ctx tc = {0};
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert(r.res->out_of_time);
  cr_expect_not_null(strstr(r.res->stage[0].note, "ENDED by design.max_time_s"), "%s",
                     r.res->stage[0].note);
  cr_expect_eq(r.res->stage[0].designs, 0);
  cr_expect_eq(r.res->stage[1].designs, 0);
  free(r.res);
}

Test(stage_verdict, words)
{
  char b[200];
  cr_assert_eq(verdict_words(-1.2345, 0.35, "the rigid support", b, sizeof b), VERDICT_QUIETER);
  cr_assert_str_eq(b, "quieter than the rigid support by 1.23 dB");
  cr_assert_eq(verdict_words(0.61, 0.35, "the rigid support", b, sizeof b), VERDICT_LOUDER);
  cr_assert_str_eq(b, "louder than the rigid support by 0.61 dB");
  cr_assert_eq(verdict_words(-0.2, 0.35, "the rigid support", b, sizeof b), VERDICT_SAME);
  cr_assert_str_eq(b, "indistinguishable from the rigid support (-0.20 dB, within the 0.35 dB "
                      "scatter of a difference)");
  cr_assert_eq(verdict_words((double)NAN, 0.35, "the rigid support", b, sizeof b), VERDICT_NA);
  cr_assert_float_eq(verdict_level_scatter(0.3, 8.0, 2.0), 0.6, 1e-12);
  /* the scatter of a difference: sqrt(2) x 0.3 x sqrt(8 / 12) = 0.34641 */
  cr_assert_float_eq(verdict_difference_scatter(0.3, 12.0), 0.3464101615137755, 1e-12);
  /* a verdict survives its JSON: what the report reads is what was decided */
  verdict v, w;
  verdict_make(0.61, 0.35, "the rigid support", &v);
  json_t *j = verdict_json(&v);
  cr_assert_not_null(j);
  cr_assert(verdict_from_json(j, &w));
  cr_expect_eq(w.kind, VERDICT_LOUDER);
  cr_expect_str_eq(w.words, v.words);
  cr_expect_float_eq(w.difference_dB, 0.61, 1e-15);
  json_decref(j);
}

Test(stage_verdict, count_in_one_sentence)
{
  const verdict_kind k[6] = {VERDICT_QUIETER, VERDICT_SAME, VERDICT_QUIETER,
                             VERDICT_LOUDER, VERDICT_SAME, VERDICT_SAME};
  char b[VERDICT_WORDS];
  verdict_count_words(k, 6, "model forms", b, sizeof b);
  cr_expect_str_eq(b, "quieter than the rigid support under 2 of 6 model forms (louder under 1, "
                      "indistinguishable under 3)");
  verdict_count_words(k, 1, "model forms", b, sizeof b);
  cr_expect_str_eq(b, "quieter than the rigid support under 1 of 1 model forms");
}

/* a design within 0.5 % of a variable's range from a bound is at it; n at
 * its smallest value is at the lower bound; a fixed variable never is */
Test(stage_verdict, at_bound)
{
  opt_space s = {.lo = {16, 0.2e-3, 0.3e-3, 0.01}, .hi = {32, 0.6e-3, 2.0e-3, 0.05},
                 .fixed = {0, 0, 0, 1}};
  /* H: 0.5 % of 0.4 mm is 2 um; 0.5985 mm is 1.5 um from 0.6 mm */
  opt_design d = {.n = 16, .H = 0.5985e-3, .Hp = 1.0e-3, .alpha = 0.01};
  verdict_bound b[OPT_NVAR];
  int m = verdict_at_bound(&s, &d, b);
  cr_assert_eq(m, 2);
  char w[VERDICT_WORDS];
  verdict_bound_words(&b[0], w, sizeof w);
  cr_expect_str_eq(w, "n = 16 is the lower bound: widen design.n_min to look further");
  verdict_bound_words(&b[1], w, sizeof w);
  cr_expect_str_eq(w, "H = 0.5985 mm is at the upper bound 0.6 mm: widen design.H_max_mm to look "
                      "further");
  d.n = 17;
  d.H = 0.5975e-3; /* 2.5 um from the bound: not at it */
  cr_expect_eq(verdict_at_bound(&s, &d, b), 0);
}

Test(stage_verdict, coverage_says_what_was_left_unexplored)
{
  gs_params p;
  stage_params(&p);
  p.design.fix_alpha = 1;
  opt_space s;
  gs_error e;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_OK);
  opt_design d[3] = {{22, 0.3e-3, 1.0e-3, 2.5 * DEG},
                     {22, 0.6e-3, 1.01e-3, 2.5 * DEG},
                     {22, 0.5e-3, 1.02e-3, 2.5 * DEG}};
  char b[600];
  int u = verdict_coverage(&s, d, 3, b, sizeof b);
  cr_assert_eq(u, 2, "%s", b);
  cr_expect_not_null(strstr(b, "n 1 of 17 values (UNEXPLORED: one n only)"), "%s", b);
  cr_expect_not_null(strstr(b, "H over 50% of its range"), "%s", b);
  cr_expect_not_null(strstr(b, "H' over 2% of its range (UNEXPLORED: hardly moved)"), "%s", b);
  cr_expect_not_null(strstr(b, "alpha fixed"), "%s", b);
}

/* `gesopt optimise` with the analytic objective: the summary, best.json's
 * verdict fields and history.csv's stage columns (needs $GESOPT). */
Test(stage_cli, summary_best_json_and_history, .timeout = 120)
{
  const char *bin = getenv("GESOPT");
  if (!bin || access(bin, X_OK) != 0) cr_skip_test("GESOPT binary not available");
  char *abs = realpath(bin, NULL);
  cr_assert_not_null(abs);
  char *dir = tmpdir();
  char cmd[4096], path[700];
  snprintf(cmd, sizeof cmd,
           "cd %s && printf 'design:\\n  screen_designs: 20\\n  search_designs: 4\\n"
           "  confirm_count: 2\\n' > t.yaml && GESOPT_TEST_OBJECTIVE=1 %s optimise t.yaml "
           "--out run --jobs 2 > out.txt 2> err.txt",
           dir, abs);
  cr_assert_eq(system(cmd), 0, "%s (see %s)", cmd, dir);
  snprintf(path, sizeof path, "%s/out.txt", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f);
  char buf[20000];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  cr_expect_not_null(strstr(buf, "VERDICT over the envelope: the chosen design is quieter than the "
                                 "rigid support by"), "%s", buf);
  cr_expect_not_null(strstr(buf, "the seed's design is quieter than the rigid support"), "%s", buf);
  cr_expect_not_null(strstr(buf, "explored: n 17 of 17 values"), "%s", buf);
  snprintf(path, sizeof path, "%s/run/best.json", dir);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  const json_t *v = json_object_get(j, "verdict");
  cr_assert_str_eq(json_string_value(json_object_get(v, "kind")), "quieter");
  cr_expect_eq(json_array_size(json_object_get(v, "points")), 9);
  cr_expect_eq(json_array_size(json_object_get(j, "stages")), 3);
  cr_expect_eq(json_array_size(json_object_get(j, "candidates")), 2);
  cr_expect_str_eq(json_string_value(json_object_get(j, "strategy")), "staged");
  cr_expect(json_is_object(json_object_get(j, "seed_reference")));
  cr_expect_eq(json_integer_value(json_object_get(j, "unexplored_variables")), 0);
  /* one verdict, told once: each point's words of best.json appear in
   * report.html as they are, and the summary's first verdict is
   * best.json's verdict.words */
  snprintf(path, sizeof path, "%s/run/report.html", dir);
  size_t hl = 0;
  char *html = helpers_slurp(path, &hl);
  cr_assert_not_null(html, "%s", path);
  const char *sum = strstr(html, "<section id=\"summary\">");
  cr_assert_not_null(sum);
  const char *first = strstr(sum, "class=\"verdict");
  cr_assert_not_null(first);
  const char *end = strstr(first, "</p>");
  cr_assert_not_null(end);
  const char *words = json_string_value(json_object_get(v, "words"));
  cr_assert_not_null(words);
  const char *at = strstr(first, words);
  cr_expect(at && at < end, "the first verdict of the summary is not best.json's '%s'", words);
  size_t i;
  const json_t *q;
  json_array_foreach(json_object_get(v, "points"), i, q) {
    const char *pw = json_string_value(json_object_get(q, "words"));
    cr_assert_not_null(pw);
    cr_expect_not_null(strstr(sum, pw), "point %zu: '%s' not in the summary", i, pw);
  }
  /* constraints describe themselves; at_bound is there; one sign */
  const char *key;
  json_object_foreach(json_object_get(j, "constraints"), key, q) {
    if (!strcmp(key, "static")) continue;
    cr_expect(json_is_boolean(json_object_get(q, "active")), "%s: no active", key);
    cr_expect(json_is_number(json_object_get(q, "margin_percent")), "%s", key);
  }
  cr_expect(json_is_array(json_object_get(j, "at_bound")));
  cr_expect_null(strstr(html, "reduction_dB"));
  char *bj = json_dumps(j, 0);
  cr_expect_null(strstr(bj, "reduction"), "best.json still says reduction");
  free(bj);
  free(html);
  json_decref(j);
  snprintf(path, sizeof path, "%s/run/history.csv", dir);
  f = fopen(path, "r");
  cr_assert_not_null(f);
  int st[3] = {0, 0, 0};
  while (fgets(buf, sizeof buf, f)) {
    st[0] += strstr(buf, ",screen,") != NULL;
    st[1] += strstr(buf, ",search,") != NULL;
    st[2] += strstr(buf, ",confirm,") != NULL;
  }
  fclose(f);
  cr_expect_eq(st[0], 34, "20 rounded up to 2 per n");
  cr_expect_gt(st[1], 0);
  cr_expect_eq(st[2], 3, "two candidates and the seed's design");
  free(dir);
  free(abs);
}
