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
  s.static_ctx = tc; /* its stress_fidelity, 0 in most tests */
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

/* `gesopt optimise t.yaml --out run --jobs 2` with the analytic objective
 * in a new folder, t.yaml written by printf from yaml: its stdout in buf
 * (n bytes at most); returns the folder (the caller frees it); skips the
 * test without $GESOPT. */
static char *run_testobj(const char *yaml, char *buf, size_t n)
{
  const char *bin = getenv("GESOPT");
  if (!bin || access(bin, X_OK) != 0) cr_skip_test("GESOPT binary not available");
  char *abs = realpath(bin, NULL);
  cr_assert_not_null(abs);
  char *dir = tmpdir();
  char cmd[4096], path[700];
  snprintf(cmd, sizeof cmd,
           "cd %s && printf '%s' > t.yaml && GESOPT_TEST_OBJECTIVE=1 %s optimise t.yaml "
           "--out run --jobs 2 > out.txt 2> err.txt",
           dir, yaml, abs);
  free(abs);
  cr_assert_eq(system(cmd), 0, "%s (see %s)", cmd, dir);
  snprintf(path, sizeof path, "%s/out.txt", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f);
  size_t got = fread(buf, 1, n - 1, f);
  buf[got] = '\0';
  fclose(f);
  return dir;
}

/* An infeasible seed design (design.min_thickness_mm above its H = 0.4
 * mm) is named so, with the reason, and the chosen design is not compared
 * with it: no doubled sentence, no nan objective (needs $GESOPT). */
Test(stage_cli, infeasible_seed_design_sentence, .timeout = 120)
{
  char buf[20000], cmd[700];
  char *dir = run_testobj("ges:\\n  coupling: seed\\ndesign:\\n  screen_designs: 17\\n"
                          "  search_designs: 0\\n  confirm_count: 1\\n  min_thickness_mm: 0.45\\n",
                          buf, sizeof buf);
  const char *line = strstr(buf, "the seed's design is ");
  cr_assert_not_null(line, "%s", buf);
  const char *end = strchr(line, '\n');
  char l[400];
  snprintf(l, sizeof l, "%.*s", end ? (int)(end - line) : 300, line);
  cr_expect_not_null(strstr(l, "the seed's design is infeasible here (thickness"), "%s", l);
  cr_expect_not_null(strstr(l, "the chosen design is not compared with it"), "%s", l);
  cr_expect_null(strstr(l, "nan"), "%s", l);
  cr_expect_null(strstr(l, "the seed's design is the seed's design"), "%s", l);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
  free(dir);
}

/* `gesopt optimise` with the analytic objective: the summary, best.json's
 * verdict fields and history.csv's stage columns (needs $GESOPT). */
Test(stage_cli, summary_best_json_and_history, .timeout = 120)
{
  char buf[20000], path[700];
  char *dir = run_testobj("design:\\n  screen_designs: 20\\n  search_designs: 4\\n"
                          "  confirm_count: 2\\n", buf, sizeof buf);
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
  /* a staged run ran no NLopt algorithm and records none */
  cr_expect_null(json_object_get(j, "algorithm"), "a staged best.json names an NLopt algorithm");
  /* best.json built once, then written once and atomically: every part is
   * in it (the harmonics last, added by the CLI to the builder's object)
   * and no temporary of the atomic write is left beside it */
  cr_expect(json_is_object(json_object_get(j, "harmonic_coincidences")) ||
            json_is_array(json_object_get(j, "harmonic_coincidences")));
  const char *last = NULL;
  json_object_foreach(j, key, q) last = key;
  cr_expect_str_eq(last, "harmonic_coincidences");
  {
    char cmd[800];
    snprintf(cmd, sizeof cmd, "ls '%s'/run/best.json.?????? > /dev/null 2>&1", dir);
    cr_expect_neq(system(cmd), 0, "a temporary of best.json is left in %s/run", dir);
  }
  cr_expect_null(strstr(html, "reduction_dB"));
  char *bj = json_dumps(j, 0);
  cr_expect_null(strstr(bj, "reduction"), "best.json still says reduction");
  free(bj);
  free(html);
  json_decref(j);
  snprintf(path, sizeof path, "%s/run/history.csv", dir);
  FILE *f = fopen(path, "r");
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
}

/* ---- fidelities, stores, the confirmation's re-check, the boundary move -- */

/* One history.csv row split into its fields (quotes removed); returns the
 * count. */
static int csv_fields(char *line, char **f, int max)
{
  int n = 0;
  char *p = line;
  while (*p && *p != '\n' && n < max) {
    if (*p == '"') {
      char *w = ++p;
      f[n++] = w;
      while (*p && !(*p == '"' && p[1] != '"')) {
        if (*p == '"') p++; /* "" inside quotes */
        *w++ = *p++;
      }
      if (*p == '"') p++;
      *w = '\0';
      if (*p == ',') p++;
      else if (*p == '\n') *p = '\0';
    } else {
      f[n++] = p;
      while (*p && *p != ',' && *p != '\n') p++;
      if (*p) *p++ = '\0';
    }
  }
  return n;
}

typedef struct hrow {
  opt_design d;
  double objective;
  int feasible;
  char stage[16], role[40];
} hrow;

/* The rows of a staged history.csv, its columns found by their header
 * names (opt_history_header + stage, fidelity, role). */
static int read_history(const char *path, hrow *rows, int max)
{
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "%s", path);
  char line[4096];
  cr_assert_not_null(fgets(line, sizeof line, f));
  static const char *const want[] = {"n", "H_mm", "Hp_mm", "alpha_deg", "objective_dB",
                                     "feasible", "stage", "role"};
  enum { W = sizeof want / sizeof want[0] };
  int col[W], ncol;
  {
    char *fl[64];
    ncol = csv_fields(line, fl, 64);
    for (int w = 0; w < W; w++) {
      col[w] = -1;
      for (int i = 0; i < ncol; i++)
        if (!strcmp(fl[i], want[w])) col[w] = i;
      cr_assert_geq(col[w], 0, "history.csv has no column %s", want[w]);
    }
  }
  int n = 0;
  while (fgets(line, sizeof line, f) && n < max) {
    char *fl[64];
    cr_assert_eq(csv_fields(line, fl, 64), ncol, "history row: %s", line);
    hrow *r = &rows[n++];
    r->d.n = atoi(fl[col[0]]);
    r->d.H = atof(fl[col[1]]) * 1e-3;
    r->d.Hp = atof(fl[col[2]]) * 1e-3;
    r->d.alpha = atof(fl[col[3]]) * DEG;
    r->objective = *fl[col[4]] ? atof(fl[col[4]]) : (double)NAN;
    r->feasible = atoi(fl[col[5]]);
    snprintf(r->stage, sizeof r->stage, "%s", fl[col[6]]);
    snprintf(r->role, sizeof r->role, "%s", fl[col[7]]);
  }
  fclose(f);
  return n;
}

/* The analytic constraints of stage_params() with the test static model
 * (feasible: <= 1e-12, the rounding of the program's own g)
 * (testfn.h) at F_max = 1500 N: the largest of the stress and deflection
 * g (the geometric ones cannot bind in its box: 2 H' + H <= 4 mm of the
 * 9 mm the fit allows, alpha n / 2 pi <= 0.44), with the stress factor
 * 1 + sf (slices - 6) / 10. */
static double analytic_gmax(const gs_params *p, const opt_design *d, double sf, int slices)
{
  const double F = 1500.0, h = d->H / 0.4e-3;
  const double stress = 100e6 * (F / 1000.0) * (24.0 / d->n) / (h * h) * (1.0 + sf * (slices - 6) / 10.0);
  const double k = 1e7 * (d->n / 24.0) * h * h * h;
  const double gs = stress / p->ges.allowable_stress - 1.0;
  const double gd = (F / k) / (d->Hp * (1.0 - p->design.deflection_margin)) - 1.0;
  return fmax(gs, gd);
}

static int same_design(const opt_design *a, const opt_design *b)
{
  opt_key ka = design_key(a), kb = design_key(b);
  return design_key_equal(&ka, &kb);
}

static int count_stores(const char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "ls '%s' | grep -c '^store-.*\\.sqlite$'", dir);
  FILE *f = popen(cmd, "r");
  cr_assert_not_null(f);
  int n = -1;
  cr_assert_eq(fscanf(f, "%d", &n), 1);
  pclose(f);
  return n;
}

/* With a level that depends on the fidelity (testfn.h: + 1 dB x 6 / slices
 * + 0.5 dB x 2 / window), every point call is at the screening fidelity
 * (6 slices, 2 rev window, cap 20) or the confirmation one (16 slices, 12,
 * cap 44); the confirmation fidelity simulates exactly the candidates and
 * the seed's design; each candidate's screening level and confirmed level
 * are the analytic ones plus their own fidelity's term (a level served
 * across fidelities would carry the other's); the rigid baseline is the
 * confirmation's.  Each fidelity has its own store: a second run simulates
 * nothing, and one with another confirmation window serves the whole
 * screening and search from their store and simulates only at the new
 * confirmation fidelity, into a third store. */
Test(stage_fidelity, each_stage_runs_at_its_fidelity_with_its_own_store, .timeout = 60)
{
  gs_params p;
  stage_params(&p);
  p.design.screen_designs = 24;
  p.design.search_designs = 8;
  p.design.confirm_count = 2;
  enum { CAP = 4096 };
  testfn_call *log = calloc(CAP, sizeof *log);
  cr_assert_not_null(log);
  testfn_ctx tc = {0};
  tc.fidelity_dB = 1.0;
  tc.window_dB = 0.5;
  tc.log = log;
  tc.log_cap = CAP;
  char *dir = tmpdir();
  srun r;
  run_stage(&p, dir, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert(r.res->found);
  cr_assert_leq(tc.calls, CAP);
  const double fs = testfn_fidelity_dB(&tc, 6, 2.0), fc = testfn_fidelity_dB(&tc, 16, 12.0);
  cr_assert_float_eq(fs, 1.5, 1e-12);
  cr_assert_float_eq(fc, 1.0 * 6.0 / 16.0 + 0.5 * 2.0 / 12.0, 1e-12);

  int nscreen = 0, nconfirm = 0;
  for (long i = 0; i < tc.calls; i++) {
    const testfn_call *c = &log[i];
    const int at_screen = c->slices == 6 && c->measure_revolutions == 2.0 && c->max_revolutions == 20.0;
    /* the confirmation cap keeps the config's settling allowance:
     * 40 + 12 - 8 revolutions (stage.h) */
    const int at_confirm = c->slices == 16 && c->measure_revolutions == 12.0 && c->max_revolutions == 44.0;
    cr_assert(at_screen || at_confirm, "call %ld at %d slices, %g rev window, cap %g", i, c->slices,
              c->measure_revolutions, c->max_revolutions);
    nscreen += at_screen;
    nconfirm += at_confirm;
    if (!at_confirm || c->support != SUPPORT_GES) continue;
    const opt_design d = {c->n, c->H, c->Hp, c->alpha};
    int known = r.res->seed_feasible && same_design(&d, &r.res->seed);
    for (int j = 0; j < r.res->ncand; j++) known |= same_design(&d, &r.res->cand[j].d);
    cr_expect(known, "confirmation-fidelity call %ld for n %d H %.4f mm: not a candidate", i, c->n,
              c->H * 1e3);
  }
  cr_expect_gt(nscreen, 0);
  cr_expect_gt(nconfirm, 0);
  for (int j = 0; j < r.res->ncand; j++) {
    const stage_candidate *c = &r.res->cand[j];
    const double a = analytic_energy_mean(&p, c->d.n, c->d.H, c->d.Hp, c->d.alpha);
    cr_expect_float_eq(c->nominal, a + fc, 1e-9, "candidate %d confirmed %.9f, analytic %.9f + %.4f",
                       j, c->nominal, a, fc);
    cr_expect_float_eq(c->observed, a + fs, 1e-9, "candidate %d screened %.9f, analytic %.9f + %.4f",
                       j, c->observed, a, fs);
  }
  /* the rigid levels at the confirmation fidelity: 75 dB + the load and
   * speed terms + fc, aggregated like the design's */
  double num = 0.0, den = 0.0;
  for (int i = 0; i < p.envelope.count; i++) {
    const envelope_point *e = &p.envelope.point[i];
    num += e->weight * pow(10.0, (75.0 + 10.0 * log10(e->radial_load / 1000.0) + 2.0 * e->speed / 1000.0 + fc) / 10.0);
    den += e->weight;
  }
  cr_expect_float_eq(r.res->rigid_objective, 10.0 * log10(num / den), 1e-9);
  cr_expect_eq(count_stores(dir), 2, "one store per fidelity");

  /* the same run again: everything from the stores */
  testfn_ctx t2 = tc;
  t2.calls = 0;
  srun b;
  run_stage(&p, dir, 1, &t2, NULL, &b);
  cr_assert_eq(b.status, GS_OK, "%s", b.err.msg);
  cr_expect_eq(t2.calls, 0, "%ld simulations on a replay", t2.calls);
  cr_expect(same_design(&b.res->best, &r.res->best));
  cr_expect_eq(b.res->objective, r.res->objective);

  /* another confirmation window: screening and search served, the
   * confirmation simulated at its new fidelity only */
  p.design.confirm_measure_revolutions = 10.0;
  testfn_ctx t3 = tc;
  t3.calls = 0;
  srun c3;
  run_stage(&p, dir, 1, &t3, NULL, &c3);
  cr_assert_eq(c3.status, GS_OK, "%s", c3.err.msg);
  cr_expect_gt(t3.calls, 0);
  for (long i = 0; i < t3.calls && i < CAP; i++)
    cr_expect(log[i].slices == 16 && log[i].measure_revolutions == 10.0 && log[i].max_revolutions == 42.0,
              "call %ld at %d slices, %g rev window, cap %g", i, log[i].slices,
              log[i].measure_revolutions, log[i].max_revolutions);
  cr_expect_eq(c3.res->stage[0].simulations, 0);
  cr_expect_eq(c3.res->stage[1].simulations, 0);
  cr_expect_gt(c3.res->stage[0].served, 0);
  cr_expect_eq(count_stores(dir), 3);
  free(r.res);
  free(b.res);
  free(c3.res);
  free(log);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
  free(dir);
}

/* The test static model's stress grows with the slices (stress_fidelity
 * 0.1: 10 % more at 16 slices than at 6), so the stress boundary at the
 * confirmation fidelity lies at H_c = 2.4 mm sqrt(1.1 / n), above the
 * screening one.  Every candidate the confirmation simulates is feasible at
 * its own fidelity (analytic), and so is the chosen design; designs that
 * the screening and search found feasible and better than the chosen
 * design's screening level, but that the confirmation fidelity refuses,
 * exist: they were passed over. */
Test(stage_fidelity, confirmation_rechecks_the_constraints_at_its_fidelity, .timeout = 60)
{
  gs_params p;
  stage_params(&p);
  p.ges.allowable_stress = 100e6;
  p.design.screen_designs = 34;
  p.design.search_designs = 12;
  p.design.confirm_count = 3;
  testfn_ctx tc = {0};
  tc.stress_fidelity = 0.1;
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert(r.res->found);
  cr_assert_gt(r.res->ncand, 0);
  for (int j = 0; j < r.res->ncand; j++) {
    const stage_candidate *c = &r.res->cand[j];
    cr_expect_leq(analytic_gmax(&p, &c->d, 0.1, 16), 1e-12, "candidate %d (n %d, H %.4f mm) refused at 16 slices",
                  j, c->d.n, c->d.H * 1e3);
  }
  cr_assert_leq(analytic_gmax(&p, &r.res->best, 0.1, 16), 1e-12);
  cr_assert(r.res->best.H >= 2.4e-3 * sqrt(1.1 / r.res->best.n) - 1e-10, "H %.5f mm",
            r.res->best.H * 1e3);
  const double chosen_screen = r.res->cand[r.res->chosen].observed;
  hrow *rows = calloc(2048, sizeof *rows);
  cr_assert_not_null(rows);
  const int nr = read_history(r.history, rows, 2048);
  int passed_over = 0;
  for (int i = 0; i < nr; i++) {
    const hrow *h = &rows[i];
    if (strcmp(h->stage, "screen") && strcmp(h->stage, "search")) continue;
    if (!h->feasible || !(h->objective < chosen_screen)) continue;
    cr_expect_leq(analytic_gmax(&p, &h->d, 0.1, 6), 1e-9, "history row %d feasible at 6 slices", i);
    passed_over += analytic_gmax(&p, &h->d, 0.1, 16) > 0.0;
  }
  cr_log_info("%d screening/search designs better than the chosen one's %.4f dB refused at 16 slices",
              passed_over, chosen_screen);
  cr_expect_gt(passed_over, 0, "no better design was refused at the confirmation fidelity");
  free(rows);
  free(r.res);
}

/* Screening with a stress limit (100 MPa: H_c = 2.4 mm / sqrt(n)): the
 * sliced Latin hypercube is rebuilt here (sample_screen_sliced, the
 * config's seed); each sample the analytic constraints accept is screened
 * as it is; each one they refuse is moved (same n) to a design that they
 * accept and that lies within the bisection's tolerance of the boundary:
 * the point 6e-4 further towards the original sample in unit coordinates
 * (the 12 halvings of a segment at most sqrt(3) long, 4.2e-4, plus the
 * key's rounding) is refused.  A refused sample stays where it is only when
 * its n has no feasible end point (no feasible sample of that n, and the
 * centre of the continuous box refused).  At least one sample is moved. */
Test(stage_screen, moved_samples_are_feasible_and_at_the_boundary, .timeout = 60)
{
  gs_params p;
  stage_params(&p);
  p.ges.allowable_stress = 100e6;
  p.design.screen_designs = 34;
  p.design.search_designs = 0;
  p.design.confirm_count = 1;
  testfn_ctx tc = {0};
  srun r;
  run_stage(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);

  opt_space sp;
  gs_error e;
  cr_assert_eq(design_space_init(&p, &sp, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(sp.nfree, 4);
  enum { PER_N = 2, COUNT = 34 };
  double u[COUNT * 4];
  cr_assert_eq(sample_screen_sliced(&sp, PER_N, p.design.seed, u, &e), GS_OK, "%s", e.msg);
  hrow *rows = calloc(2048, sizeof *rows);
  cr_assert_not_null(rows);
  const int nr = read_history(r.history, rows, 2048);
  int k = 0, moved = 0, kept = 0;
  for (int i = 0; i < nr; i++) {
    const hrow *h = &rows[i];
    if (strcmp(h->stage, "screen") || strncmp(h->role, "lhs ", 4)) continue;
    const int s = atoi(h->role + 4) - 1;
    cr_assert(s >= 0 && s < COUNT, "%s", h->role);
    k++;
    opt_design a;
    double ua[4];
    for (int j = 0; j < 4; j++) ua[j] = u[s * 4 + j];
    a.n = (int)design_from_unit(&sp, OPT_N, ua[0]);
    a.H = design_from_unit(&sp, OPT_H, ua[1]);
    a.Hp = design_from_unit(&sp, OPT_HP, ua[2]);
    a.alpha = design_from_unit(&sp, OPT_ALPHA, ua[3]);
    cr_expect_eq(h->d.n, a.n, "sample %d moved to another n", s + 1);
    if (analytic_gmax(&p, &a, 0.0, 6) <= 1e-12) {
      cr_expect(same_design(&h->d, &a), "feasible sample %d moved: H %.4f -> %.4f mm", s + 1,
                a.H * 1e3, h->d.H * 1e3);
      continue;
    }
    if (same_design(&h->d, &a) && !h->feasible) {
      /* left as it was: only when nothing feasible lies on its n, neither
       * another sample nor the centre of the continuous box */
      const opt_design c = {a.n, 0.5e-3, 1.0e-3, 3.0 * DEG};
      int any = analytic_gmax(&p, &c, 0.0, 6) <= 0.0;
      for (int q = 0; q < COUNT; q++) {
        const opt_design o = {(int)design_from_unit(&sp, OPT_N, u[q * 4]),
                              design_from_unit(&sp, OPT_H, u[q * 4 + 1]),
                              design_from_unit(&sp, OPT_HP, u[q * 4 + 2]),
                              design_from_unit(&sp, OPT_ALPHA, u[q * 4 + 3])};
        any |= o.n == a.n && analytic_gmax(&p, &o, 0.0, 6) <= 0.0;
      }
      cr_expect(!any, "sample %d (n %d) refused and not moved, though its n has a feasible end point",
                s + 1, a.n);
      kept++;
      continue;
    }
    moved++;
    const double g = analytic_gmax(&p, &h->d, 0.0, 6);
    cr_expect_leq(g, 1e-12, "moved sample %d (n %d, H %.4f, H' %.4f mm) refused: g %g", s + 1, h->d.n,
                  h->d.H * 1e3, h->d.Hp * 1e3, g);
    cr_expect(h->feasible, "moved sample %d: history says infeasible", s + 1);
    /* a step of 6e-4 back towards the original sample crosses the boundary */
    const double ud[4] = {ua[0], (h->d.H - sp.lo[OPT_H]) / (sp.hi[OPT_H] - sp.lo[OPT_H]),
                          (h->d.Hp - sp.lo[OPT_HP]) / (sp.hi[OPT_HP] - sp.lo[OPT_HP]),
                          (h->d.alpha - sp.lo[OPT_ALPHA]) / (sp.hi[OPT_ALPHA] - sp.lo[OPT_ALPHA])};
    double len = 0.0;
    for (int j = 1; j < 4; j++) len += (ua[j] - ud[j]) * (ua[j] - ud[j]);
    len = sqrt(len);
    const double t = len > 6e-4 ? 6e-4 / len : 1.0;
    opt_design b = h->d;
    b.H = design_from_unit(&sp, OPT_H, ud[1] + t * (ua[1] - ud[1]));
    b.Hp = design_from_unit(&sp, OPT_HP, ud[2] + t * (ua[2] - ud[2]));
    b.alpha = design_from_unit(&sp, OPT_ALPHA, ud[3] + t * (ua[3] - ud[3]));
    cr_expect_gt(analytic_gmax(&p, &b, 0.0, 6), 0.0,
                 "moved sample %d (n %d, H %.4f mm) is not at the boundary: %g of the way back "
                 "towards H %.4f mm is still feasible",
                 s + 1, h->d.n, h->d.H * 1e3, t, a.H * 1e3);
  }
  cr_expect_eq(k, COUNT, "%d screening rows", k);
  cr_log_info("%d of %d screening samples moved to the boundary, %d refused ones left (no feasible "
              "end point on their n)", moved, k, kept);
  cr_expect_gt(moved, 0);
  free(rows);
  free(r.res);
}
