/*
 * test_optim.c - the outer loop against analytic objectives with known
 * optima (optim/testfn.h), through the same code path as the real run
 * (design vector -> params copy -> envelope points -> store ->
 * aggregation -> NLopt); objective forms on hand-worked examples;
 * constraints; penalties; resume; OpenMP = serial; the CLI under mpirun.
 */
#include "cli/provenance.h"

#include <criterion/criterion.h>

#include "optim/constraints.h"
#include "optim/design.h"
#include "signal/objective.h"
#include "optim/opt.h"
#include "optim/store.h"
#include "optim/testfn.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)

/* A hand-built parameter set (independent of the config loader): the
 * default GES (MODEL.md section 14) and the MODEL.md design ranges. */
static void test_params(gs_params *p)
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
  d->strategy = INT_SWEEP;
  d->max_evaluations = 400;
  d->xtol_rel = 1e-4;
  d->ftol_abs = 1e-7;
  d->seed = 4242;
  d->initial_step = 0.2;
  d->failure_penalty = 10.0;
}

/* Energy mean of the analytic levels of design (n, H, H', alpha) over the
 * test envelope, computed independently of optim/. */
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

typedef struct run_out {
  gs_status status;
  opt_result *res;
  long calls;
  gs_error err;
} run_out;

static void run_opt(const gs_params *p, opt_store *store, int jobs, testfn_ctx *tc,
                    volatile int *cancel, run_out *out)
{
  opt_setup s;
  memset(&s, 0, sizeof s);
  s.base = p;
  s.point_fn = testfn_point;
  s.point_ctx = tc;
  s.static_fn = testfn_static;
  s.store = store;
  s.jobs = jobs;
  s.cancel = cancel;
  opt_run *o = NULL;
  gs_error_clear(&out->err);
  out->res = calloc(1, sizeof *out->res);
  cr_assert_not_null(out->res);
  gs_status st = opt_create(&s, &o, &out->err);
  cr_assert_eq(st, GS_OK, "opt_create: %s", out->err.msg);
  long before = tc->calls;
  out->status = opt_solve(o, out->res, &out->err);
  out->calls = tc->calls - before;
  opt_destroy(o);
}

static char *tmpdir(void)
{
  char *t = strdup("/tmp/gesopt_optim_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  return t;
}

/* ---- objective forms --------------------------------------------------- */

Test(optim_objective, energy_mean_hand_example)
{
  double L[2] = {70.0, 80.0}, w[2] = {1.0, 3.0}, f = 0.0;
  gs_error e;
  cr_assert_eq(obj_aggregate(OBJ_ENERGY_MEAN, 0.0, 2, L, w, &f, &e), GS_OK);
  /* 10 log10((1e7 + 3e8)/4) = 10 log10(7.75e7) */
  cr_assert_float_eq(f, 78.8930170250631, 1e-10);
}

Test(optim_objective, worst_mean_and_std)
{
  double L[3] = {70.0, 80.0, 91.3}, w[3] = {1.0, 3.0, 0.0}, f = 0.0;
  gs_error e;
  cr_assert_eq(obj_aggregate(OBJ_WORST, 0.0, 3, L, w, &f, &e), GS_OK);
  cr_assert_float_eq(f, 80.0, 1e-12, "zero weight point must be left out");
  cr_assert_eq(obj_aggregate(OBJ_MEAN, 0.0, 3, L, w, &f, &e), GS_OK);
  cr_assert_float_eq(f, 77.5, 1e-12);
  /* std = sqrt((1 * 7.5^2 + 3 * 2.5^2) / 4) = sqrt(18.75) */
  cr_assert_eq(obj_aggregate(OBJ_MEAN_STD, 1.7, 3, L, w, &f, &e), GS_OK);
  cr_assert_float_eq(f, 77.5 + 1.7 * 4.330127018922193, 1e-10);
}

Test(optim_objective, energy_mean_no_overflow_and_errors)
{
  double L[2] = {3100.0, 3100.0}, w[2] = {0.3, 0.7}, f = 0.0;
  gs_error e;
  cr_assert_eq(obj_aggregate(OBJ_ENERGY_MEAN, 0.0, 2, L, w, &f, &e), GS_OK);
  cr_assert_float_eq(f, 3100.0, 1e-9);
  double w0[2] = {0.0, 0.0};
  cr_assert_eq(obj_aggregate(OBJ_ENERGY_MEAN, 0.0, 2, L, w0, &f, &e), GS_EINPUT);
  double Ln[2] = {(double)NAN, 71.0};
  cr_assert_eq(obj_aggregate(OBJ_MEAN, 0.0, 2, Ln, w, &f, &e), GS_EINPUT);
}

/* ---- status words ------------------------------------------------------ */

/* The outcome and its detail read back from the words the store keeps
 * (the seed's "infeasible here (stress)" sentence reads the detail). */
Test(optim_status, outcome_and_detail_of_the_words)
{
  cr_assert_eq(opt_outcome_of("ok"), OPT_OUTCOME_OK);
  cr_assert_eq(opt_outcome_of("infeasible: stress"), OPT_OUTCOME_INFEASIBLE);
  cr_assert_eq(opt_outcome_of("static failed: no equilibrium"), OPT_OUTCOME_STATIC_FAILED);
  cr_assert_eq(opt_outcome_of("partial: 2 of 9 points not steady"), OPT_OUTCOME_PARTIAL);
  cr_assert_eq(opt_outcome_of("something else"), OPT_OUTCOME_FAILED);
  cr_assert_str_eq(opt_outcome_detail("infeasible: stress"), "stress");
  cr_assert_str_eq(opt_outcome_detail("infeasible:post"), "post");
  cr_assert_str_eq(opt_outcome_detail("static failed: no equilibrium"), "no equilibrium");
  cr_assert_str_eq(opt_outcome_detail("failed: no point steady"), "no point steady");
  cr_assert_str_eq(opt_outcome_detail("ok"), "ok");
  cr_assert_str_eq(opt_outcome_detail("infeasible"), "infeasible");
}

/* ---- design vector ----------------------------------------------------- */

Test(optim_design, key_unit_and_copy)
{
  gs_params p;
  test_params(&p);
  opt_space s;
  gs_error e;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(s.nfree, 4);
  opt_design d = {23, 0.43127e-3, 0.91234e-3, 2.71234 * DEG};
  opt_key k = design_key(&d);
  cr_assert_eq(k.H, 4313);
  cr_assert_eq(k.Hp, 9123);
  cr_assert_eq(k.alpha, 27123);
  opt_design q = design_from_key(&k);
  cr_assert_float_eq(q.H, 0.4313e-3, 1e-15);
  opt_key k2 = design_key(&q);
  cr_assert(design_key_equal(&k, &k2), "key of a key's design is the key");
  /* n: 17 equal cells over [0, 1] */
  cr_assert_eq((int)design_from_unit(&s, OPT_N, 0.0), 16);
  cr_assert_eq((int)design_from_unit(&s, OPT_N, 1.0), 32);
  cr_assert_eq((int)design_from_unit(&s, OPT_N, 7.5 / 17.0), 23);
  cr_assert_eq((int)design_from_unit(&s, OPT_N, design_to_unit(&s, OPT_N, 27.0)), 27);
  cr_assert_float_eq(design_to_unit(&s, OPT_H, 0.5e-3), 0.5, 1e-12);
  gs_params c;
  design_apply(&p, &q, &c);
  cr_assert_eq(c.ges.arc_count, 23);
  cr_assert_eq(p.ges.arc_count, 24, "base unchanged");
  cr_assert_float_eq(p.ges.beam_thickness, 0.4e-3, 1e-18);
  /* manufacturing minimum folds into the bound; fixed flag */
  p.design.min_thickness = 0.35e-3;
  p.design.fix_alpha = 1;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_OK);
  cr_assert_float_eq(s.lo[OPT_H], 0.35e-3, 1e-18);
  cr_assert_eq(s.nfree, 3);
  p.design.H_max = 0.1e-3;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_EINPUT);
}

/* ---- constraints ------------------------------------------------------- */

Test(optim_constraints, hand_values)
{
  gs_params p;
  test_params(&p);
  p.ges.arc_count = 20;
  p.ges.beam_thickness = 0.5e-3;
  p.ges.groove_gap = 1.1e-3;
  p.ges.transition_angle = 3.0 * DEG;
  p.ges.allowable_stress = 400e6;
  p.design.safety_factor = 2.0;
  p.design.dynamic_factor = 1.5;
  p.design.k_min = 2e7;
  p.design.k_max = 5e7;
  p.design.min_gap = 0.5e-3;
  con_values c;
  gs_error e;
  cr_assert_eq(con_evaluate(&p, 1700.0, testfn_static, NULL, &c, &e), GS_OK);
  /* stress = 100 MPa 1.7 (24/20) (0.8)^2 = 130.56 MPa; x1.5 / 200 MPa - 1 */
  cr_assert_float_eq(c.g[CON_STRESS], 1.5 * 130.56e6 / 200e6 - 1.0, 1e-12);
  /* k = 1e7 (20/24) 1.25^3 = 1.6276e7; defl = 1700/k; H'(1-0.5) = 0.55 mm */
  double k = 1e7 * (20.0 / 24.0) * 1.953125;
  cr_assert_float_eq(c.st.k_radial, k, 1e-3);
  cr_assert_float_eq(c.g[CON_DEFLECTION], 1700.0 / k / 0.55e-3 - 1.0, 1e-12);
  cr_assert_float_eq(c.g[CON_K_MIN], 1.0 - k / 2e7, 1e-12);
  cr_assert_float_eq(c.g[CON_K_MAX], k / 5e7 - 1.0, 1e-12);
  /* R = 40 + 1.1 + 0.25 = 41.35 mm; R + H/2 + H' = 42.7; limit 49; room 10 */
  cr_assert_float_eq(c.g[CON_FIT], (42.7e-3 - 49e-3) / 10e-3, 1e-12);
  cr_assert_float_eq(c.g[CON_SPAN], 3.0 * 20.0 / 360.0 - 1.0, 1e-12);
  cr_assert_float_eq(c.g[CON_GAP], 1.0 - 1.1 / 0.5, 1e-12);
  cr_assert_eq(c.set[CON_THICKNESS], 0);
  cr_assert_eq(c.feasible, 0, "k_min is violated");
  cr_assert_float_eq(c.violation, 1.0 - k / 2e7, 1e-12);
  /* a span of zero or less is infeasible and skips the static model */
  p.ges.transition_angle = 18.0 * DEG;
  cr_assert_eq(con_evaluate(&p, 1700.0, testfn_static, NULL, &c, &e), GS_OK);
  cr_assert_eq(c.feasible, 0);
  cr_assert_eq(c.static_done, 0);
  cr_assert_eq(c.set[CON_STRESS], 0);
}

/* ---- the driver -------------------------------------------------------- */

Test(optim_sweep, unconstrained_optimum)
{
  gs_params p;
  test_params(&p);
  testfn_ctx tc = {0};
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert_eq(r.res->best.n, 23);
  cr_assert_float_eq(r.res->best.H, 0.43e-3, 2e-6);
  cr_assert_float_eq(r.res->best.Hp, 0.9e-3, 2e-5);
  cr_assert_float_eq(r.res->best.alpha, 2.7 * DEG, 0.02 * DEG);
  double fopt = analytic_energy_mean(&p, 23, 0.43e-3, 0.9e-3, 2.7 * DEG);
  cr_assert_float_eq(r.res->objective, fopt, 2e-3, "objective %.6f vs %.6f", r.res->objective,
                     fopt);
  cr_assert(r.res->feasible);
  cr_assert(r.res->simulated_designs <= p.design.max_evaluations);
  /* every point simulation is a design's envelope or the rigid baseline */
  cr_assert_eq(r.calls, 2L * (r.res->simulated_designs + 1));
  /* best.json point levels are the analytic ones */
  cr_assert_float_eq(r.res->point[1].level_dB,
                     testfn_level(r.res->best.n, r.res->best.H, r.res->best.Hp,
                                    r.res->best.alpha, 1500.0, 1200.0), 1e-9);
  cr_assert_float_eq(r.res->point[0].rigid_level_dB, 75.0 + 1.6, 1e-9);
  free(r.res);
}

Test(optim_sweep, active_stress_constraint_moves_optimum)
{
  gs_params p;
  test_params(&p);
  /* stress limit 100 MPa at F_max = 1500 N: H >= 2.4 mm / sqrt(n) */
  p.ges.allowable_stress = 100e6;
  testfn_ctx tc = {0};
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert_eq(r.res->best.n, 24, "n = %d", r.res->best.n);
  cr_assert_float_eq(r.res->best.H, 2.4e-3 / sqrt(24.0), 3e-6, "H = %.6g", r.res->best.H);
  cr_assert(r.res->feasible);
  cr_assert(r.res->con.g[CON_STRESS] <= 0.0 && r.res->con.g[CON_STRESS] > -2e-2,
            "stress constraint active: g = %g", r.res->con.g[CON_STRESS]);
  free(r.res);
}

Test(optim_sweep, fixed_n_and_small_budget)
{
  gs_params p;
  test_params(&p);
  p.design.fix_n = 1;
  p.ges.arc_count = 19;
  p.design.max_evaluations = 23;
  testfn_ctx tc = {0};
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert_eq(r.res->best.n, 19);
  cr_assert(r.res->simulated_designs <= 23, "%d", r.res->simulated_designs);
  free(r.res);
}

Test(optim_global, direct_finds_n)
{
  gs_params p;
  test_params(&p);
  p.design.strategy = INT_GLOBAL;
  snprintf(p.design.algorithm, sizeof p.design.algorithm, "GN_DIRECT_L");
  p.design.max_evaluations = 600;
  testfn_ctx tc = {0};
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  cr_assert_eq(r.res->best.n, 23, "n = %d", r.res->best.n);
  double fopt = analytic_energy_mean(&p, 23, 0.43e-3, 0.9e-3, 2.7 * DEG);
  cr_assert(r.res->objective - fopt < 0.05, "objective %.5f vs %.5f", r.res->objective, fopt);
  free(r.res);
}

Test(optim_global, mlsl_with_local_and_bad_names)
{
  gs_params p;
  test_params(&p);
  p.design.strategy = INT_GLOBAL;
  snprintf(p.design.algorithm, sizeof p.design.algorithm, "G_MLSL_LDS");
  p.design.max_evaluations = 500;
  testfn_ctx tc = {0};
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  double fopt = analytic_energy_mean(&p, 23, 0.43e-3, 0.9e-3, 2.7 * DEG);
  cr_assert(r.res->objective - fopt < 0.05, "objective %.5f vs %.5f", r.res->objective, fopt);
  free(r.res);

  opt_setup s = {0};
  s.base = &p;
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.static_fn = testfn_static;
  opt_run *o = NULL;
  gs_error e;
  opt_result *res = calloc(1, sizeof *res);
  cr_assert_not_null(res);
  /* the NLopt strategy refuses a bad name before it evaluates anything
   * (opt_nlopt_check, and opt_solve itself) */
  snprintf(p.design.algorithm, sizeof p.design.algorithm, "LN_SBPLEX");
  cr_assert_eq(opt_nlopt_check(&p, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "unknown NLopt algorithm"), "%s", e.msg);
  cr_assert_eq(opt_create(&s, &o, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(opt_solve(o, res, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "unknown NLopt algorithm"), "%s", e.msg);
  cr_assert_eq(res->evaluations, 0);
  opt_destroy(o);
  o = NULL;
  snprintf(p.design.algorithm, sizeof p.design.algorithm, "LD_LBFGS");
  cr_assert_eq(opt_nlopt_check(&p, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "gradients"), "%s", e.msg);
  /* a staged run uses no NLopt algorithm: the same names are not checked */
  p.design.strategy = INT_STAGED;
  cr_assert_eq(opt_nlopt_check(&p, &e), GS_OK, "%s", e.msg);
  free(res);
}

/* All four fixed: exactly one design, so the objective is checkable by hand. */
static void one_design(gs_params *p, int n, double H, double Hp, double a)
{
  p->design.fix_n = p->design.fix_H = p->design.fix_Hp = p->design.fix_alpha = 1;
  p->ges.arc_count = n;
  p->ges.beam_thickness = H;
  p->ges.groove_gap = Hp;
  p->ges.transition_angle = a;
}

Test(optim_penalty, failed_points_and_infeasible_design)
{
  gs_params p;
  test_params(&p);
  one_design(&p, 21, 0.47e-3, 1.3e-3, 3.1 * DEG);
  /* point 2 (1200 rad/s) is not steady: its level := point 1's + 10 dB */
  testfn_ctx tc = {0};
  tc.fail_Hp_above = 1.0e-3;
  tc.fail_speed_above = 1000.0;
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.status, GS_OK, "%s", r.err.msg);
  double L1 = testfn_level(21, 0.47e-3, 1.3e-3, 3.1 * DEG, 1000.0, 800.0);
  double L2 = L1 + 10.0;
  double f = 10.0 * log10((pow(10.0, L1 / 10.0) + 3.0 * pow(10.0, L2 / 10.0)) / 4.0);
  cr_assert_float_eq(r.res->objective, f, 1e-9);
  cr_assert(strncmp(r.res->status, "partial", 7) == 0, "%s", r.res->status);
  free(r.res);

  /* no point steady */
  tc.fail_speed_above = 0.0;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_float_eq(r.res->objective, OPT_PENALTY_DB + 10.0, 1e-12);
  free(r.res);

  /* stress-infeasible: penalised, never simulated (only the 2 rigid runs) */
  tc.fail_Hp_above = 0.0;
  p.ges.allowable_stress = 80e6;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  cr_assert_eq(r.calls, 2, "infeasible design simulated: %ld calls", r.calls);
  double g = 100e6 * 1.5 * (24.0 / 21.0) / (1.175 * 1.175) / 80e6 - 1.0;
  cr_assert_float_eq(r.res->con.g[CON_STRESS], g, 1e-12);
  cr_assert_float_eq(r.res->objective, OPT_PENALTY_DB + OPT_PENALTY_SLOPE_DB * g, 1e-9);
  cr_assert_eq(r.res->feasible, 0);
  free(r.res);
}

Test(optim_relative, relative_to_rigid_and_forms)
{
  gs_params p;
  test_params(&p);
  one_design(&p, 25, 0.41e-3, 0.8e-3, 2.2 * DEG);
  p.design.relative_to_rigid = 1;
  p.design.objective = OBJ_WORST;
  testfn_ctx tc = {0};
  run_out r;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  /* L_GES - L_rigid = Q - 5 dB at both points, Q the design's excess */
  double Q = 0.05 * 4.0 + 0.04 + 0.5 * 0.0625 + 0.3 * 0.25;
  cr_assert_float_eq(r.res->objective, Q - 5.0, 1e-9, "%.12f", r.res->objective);
  free(r.res);
  p.design.objective = OBJ_MEAN_STD;
  p.design.kappa = 2.3;
  p.design.relative_to_rigid = 0;
  run_opt(&p, NULL, 1, &tc, NULL, &r);
  double L1 = testfn_level(25, 0.41e-3, 0.8e-3, 2.2 * DEG, 1000.0, 800.0);
  double L2 = testfn_level(25, 0.41e-3, 0.8e-3, 2.2 * DEG, 1500.0, 1200.0);
  double m = (L1 + 3.0 * L2) / 4.0;
  double sd = sqrt(((L1 - m) * (L1 - m) + 3.0 * (L2 - m) * (L2 - m)) / 4.0);
  cr_assert_float_eq(r.res->objective, m + 2.3 * sd, 1e-9);
  free(r.res);
}

/* ---- resume and parallel ------------------------------------------------ */

static opt_store *open_store(const char *dir, const char *name, int must_exist,
                             unsigned long long hash)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  opt_store *s = NULL;
  gs_error e;
  gs_status st = store_open(path, must_exist, hash, "{\"test\":1}", 2000, &s, &e);
  cr_assert_eq(st, GS_OK, "%s", e.msg);
  return s;
}

Test(optim_resume, killed_and_resumed_equals_uninterrupted)
{
  gs_params p;
  test_params(&p);
  p.ges.allowable_stress = 100e6;
  p.design.max_evaluations = 120;
  char *dir = tmpdir();
  const unsigned long long hash = 0x1234abcd5678ef01ULL;

  testfn_ctx t0 = {0};
  opt_store *s0 = open_store(dir, "full.sqlite", 0, hash);
  run_out full;
  run_opt(&p, s0, 1, &t0, NULL, &full);
  store_destroy(s0);
  cr_assert_eq(full.status, GS_OK, "%s", full.err.msg);

  /* interrupted after k point evaluations (mid-design: k odd) */
  const long k = 77;
  volatile int cancel = 0;
  testfn_ctx t1 = {0};
  t1.cancel_after = k;
  t1.cancel = &cancel;
  opt_store *s1 = open_store(dir, "cut.sqlite", 0, hash);
  run_out cut;
  run_opt(&p, s1, 1, &t1, &cancel, &cut);
  store_destroy(s1);
  cr_assert_eq(cut.status, GS_EINTR, "status %d", (int)cut.status);
  cr_assert_eq(cut.calls, k);
  cr_assert(cut.res->interrupted);

  /* resume: replay, nothing stored is simulated again */
  cancel = 0;
  testfn_ctx t2 = {0};
  opt_store *s2 = open_store(dir, "cut.sqlite", 1, hash);
  run_out res;
  run_opt(&p, s2, 1, &t2, &cancel, &res);
  int ne = 0, np = 0;
  gs_error e;
  cr_assert_eq(store_counts(s2, &ne, &np, &e), GS_OK);
  store_destroy(s2);
  cr_assert_eq(res.status, GS_OK, "%s", res.err.msg);
  cr_assert_eq(res.calls, full.calls - k, "resumed calls %ld, total %ld, k %ld", res.calls,
               full.calls, k);
  cr_assert_eq(res.res->served, k);
  cr_assert_eq(res.res->best.n, full.res->best.n);
  cr_assert_eq(res.res->best.H, full.res->best.H);
  cr_assert_eq(res.res->best.Hp, full.res->best.Hp);
  cr_assert_eq(res.res->best.alpha, full.res->best.alpha);
  cr_assert_eq(res.res->objective, full.res->objective);
  cr_assert_eq(res.res->evaluations, full.res->evaluations);
  cr_assert_eq(ne, full.res->evaluations);
  cr_assert_eq(np, (int)full.calls);
  free(full.res);
  free(cut.res);
  free(res.res);
  free(dir);
}

Test(optim_parallel, openmp_equals_serial)
{
  gs_params p;
  test_params(&p);
  p.envelope.count = 5;
  for (int i = 0; i < 5; i++)
    p.envelope.point[i] = (envelope_point){600.0 + 310.0 * i, 700.0 + 97.0 * i, 1.0 + 0.3 * i};
  p.design.max_evaluations = 80;
  testfn_ctx t1 = {0}, t4 = {0};
  run_out a, b;
  run_opt(&p, NULL, 1, &t1, NULL, &a);
  run_opt(&p, NULL, 4, &t4, NULL, &b);
  cr_assert_eq(a.status, GS_OK);
  cr_assert_eq(b.status, GS_OK);
  cr_assert_eq(a.calls, b.calls);
  cr_assert_eq(a.res->evaluations, b.res->evaluations);
  cr_assert_eq(a.res->best.n, b.res->best.n);
  cr_assert_eq(a.res->best.H, b.res->best.H);
  cr_assert_eq(a.res->objective, b.res->objective);
  free(a.res);
  free(b.res);
}

Test(optim_output, history_and_best_files)
{
  gs_params p;
  test_params(&p);
  p.design.max_evaluations = 40;
  char *dir = tmpdir();
  testfn_ctx tc = {0};
  opt_setup s = {0};
  s.base = &p;
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.static_fn = testfn_static;
  s.jobs = 2;
  opt_run *o = NULL;
  gs_error e;
  cr_assert_eq(opt_create(&s, &o, &e), GS_OK);
  opt_result *res = calloc(1, sizeof *res);
  cr_assert_eq(opt_solve(o, res, &e), GS_OK, "%s", e.msg);
  char hp[600], bp[600];
  snprintf(hp, sizeof hp, "%s/history.csv", dir);
  snprintf(bp, sizeof bp, "%s/best.json", dir);
  cr_assert_eq(opt_write_history(o, hp, &e), GS_OK);
  cr_assert_eq(opt_write_best(o, res, bp, &e), GS_OK);
  FILE *f = fopen(hp, "r");
  cr_assert_not_null(f);
  int lines = 0, c;
  while ((c = fgetc(f)) != EOF)
    if (c == '\n') lines++;
  fclose(f);
  cr_assert_eq(lines, res->evaluations + 1);
  json_error_t je;
  json_t *j = json_load_file(bp, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  cr_assert_eq(json_integer_value(json_object_get(json_object_get(j, "design"), "arc_count")),
               res->best.n);
  cr_assert_float_eq(json_real_value(json_object_get(j, "objective_dB")), res->objective, 1e-9);
  cr_assert_eq(json_array_size(json_object_get(j, "points")), 2);
  /* the NLopt strategy records the algorithm it ran (the sweep's default) */
  cr_expect_str_eq(json_string_value(json_object_get(j, "algorithm")), "LN_SBPLX");
  /* the file is the builder's object, as it is */
  json_t *built = opt_best_json(o, res, NULL, &e);
  cr_assert_not_null(built, "%s", e.msg);
  cr_expect(json_equal(built, j), "best.json is not opt_best_json's object");
  json_decref(built);
  json_decref(j);
  opt_destroy(o);
  free(res);
  free(dir);
}

/* `mpirun -np 2 gesopt optimise` equals the serial run (needs the binary in
 * $GESOPT, mpirun, and the config loader; skipped otherwise). */
/* The build pins Debian's reference LAPACK (Makefile REFLAPACK): a machine
 * whose alternatives select OpenBLAS would otherwise give the surrogate's
 * Cholesky other last bits under other thread counts, and an MPI run other
 * proposals than a serial one (docs/optimiser.md).  This binary is linked
 * like gesopt, so it must have loaded the reference library too. */
Test(platform, reference_lapack_is_loaded)
{
  char lib[512];
  cli_lapack_library(lib, sizeof lib);
  cr_assert(strstr(lib, "/lapack/liblapack.so") != NULL, "LAPACK from %s", lib);
  cr_assert(strstr(lib, "openblas") == NULL && strstr(lib, "blis") == NULL, "LAPACK from %s", lib);
}

Test(optim_cli, mpirun_equals_serial, .timeout = 120)
{
  const char *bin = getenv("GESOPT");
  if (!bin || access(bin, X_OK) != 0 || system("command -v mpirun >/dev/null 2>&1") != 0) {
    cr_skip_test("GESOPT binary or mpirun not available");
  }
  char *abs = realpath(bin, NULL);
  cr_assert_not_null(abs);
  bin = abs;
  char *dir = tmpdir();
  char cfg[600], cmd[4096];
  snprintf(cfg, sizeof cfg, "%s/t.yaml", dir);
  FILE *f = fopen(cfg, "w");
  cr_assert_not_null(f);
  fputs("design:\n  max_evaluations: 60\n", f);
  fclose(f);
  snprintf(cmd, sizeof cmd,
           "cd %s && GESOPT_TEST_OBJECTIVE=1 %s optimise t.yaml --out serial >serial.out 2>&1 && "
           "GESOPT_TEST_OBJECTIVE=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
           /* OpenMPI's runtime keeps its allocations until exit: under the
            * sanitizer build, leak checking of the MPI run would report
            * OpenMPI, not gesopt (the serial run above is still checked) */
           "ASAN_OPTIONS=detect_leaks=0 "
           "OMPI_MCA_rmaps_base_oversubscribe=1 mpirun --oversubscribe -np 2 %s optimise t.yaml "
           "--out mpi >mpi.out 2>&1",
           dir, bin, bin);
  int rc = system(cmd);
  cr_assert_eq(rc, 0, "command failed: %s (see %s/*.out)", cmd, dir);
  char a[700], b[700];
  snprintf(a, sizeof a, "%s/serial/best.json", dir);
  snprintf(b, sizeof b, "%s/mpi/best.json", dir);
  json_error_t je;
  json_t *ja = json_load_file(a, 0, &je), *jb = json_load_file(b, 0, &je);
  cr_assert_not_null(ja);
  cr_assert_not_null(jb);
  cr_assert(json_equal(json_object_get(ja, "design"), json_object_get(jb, "design")));
  cr_assert_eq(json_real_value(json_object_get(ja, "objective_dB")),
               json_real_value(json_object_get(jb, "objective_dB")));
  cr_assert_eq(json_integer_value(json_object_get(ja, "evaluations")),
               json_integer_value(json_object_get(jb, "evaluations")));
  json_decref(ja);
  json_decref(jb);
  free(dir);
  free(abs);
}

/* The model-form spread over the envelope (issue 24): the synthetic
 * objective does not depend on the model form, so the spread's own path
 * (the study engine's simulations of five other forms, aggregated by
 * opt_levels_objective against the verdict's rigid objective) must give
 * every form the optimiser's own objective to the bit, and the same
 * verdict; exactly one form is the project default (quasi_static / seed)
 * and the difference is objective - rigid. */
Test(optim_cli, form_spread_over_the_envelope, .timeout = 120)
{
  const char *bin = getenv("GESOPT");
  if (!bin || access(bin, X_OK) != 0) cr_skip_test("GESOPT binary not available");
  char *abs = realpath(bin, NULL);
  cr_assert_not_null(abs);
  char *dir = tmpdir();
  char cmd[4096], path[700];
  snprintf(cmd, sizeof cmd,
           "cd %s && printf 'design:\\n  max_evaluations: 40\\n' > t.yaml && "
           "GESOPT_TEST_OBJECTIVE=1 %s optimise t.yaml --out run >run.out 2>&1",
           dir, abs);
  free(abs);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  snprintf(path, sizeof path, "%s/run/best.json", dir);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s: %s", path, je.text);
  const double obj = json_real_value(json_object_get(j, "objective_nominal_dB"));
  const double rig =
      json_real_value(json_object_get(json_object_get(j, "verdict"), "rigid_objective_dB"));
  const char *vkind =
      json_string_value(json_object_get(json_object_get(j, "verdict"), "kind"));
  json_t *fs = json_object_get(j, "form_spread");
  cr_assert_eq(json_array_size(fs), GES_FORM_COUNT);
  int defaults = 0;
  for (size_t i = 0; i < GES_FORM_COUNT; i++) {
    json_t *o = json_array_get(fs, i);
    const double fo = json_real_value(json_object_get(o, "objective_dB"));
    cr_assert_eq(fo, obj, "form %zu: %.17g against %.17g", i, fo, obj);
    cr_assert_eq(json_real_value(json_object_get(o, "difference_dB")), fo - rig);
    cr_assert_str_eq(json_string_value(json_object_get(json_object_get(o, "verdict"), "kind")),
                     vkind);
    if (json_is_true(json_object_get(o, "default"))) {
      defaults++;
      cr_assert_str_eq(json_string_value(json_object_get(o, "ring_flexure")), "quasi_static");
      cr_assert_str_eq(json_string_value(json_object_get(o, "ges_coupling")), "fe");
    }
  }
  cr_assert_eq(defaults, 1);
  char all[32];
  snprintf(all, sizeof all, "%d of %d", GES_FORM_COUNT, GES_FORM_COUNT);
  cr_assert(strstr(json_string_value(json_object_get(j, "form_spread_words")), all), "%s",
            json_string_value(json_object_get(j, "form_spread_words")));
  json_decref(j);
  free(dir);
}

/* ---- the static model once per design and run ------------------------- */

typedef struct counting_static {
  testfn_ctx tc;
  long calls;               /* static evaluations                            */
} counting_static;

static gs_status counting_static_fn(void *ctx, const gs_params *p, double load, opt_static *s,
                                    gs_error *err)
{
  counting_static *c = ctx;
  c->calls++;
  return testfn_static(&c->tc, p, load, s, err);
}

/* A design checked (opt_check, as the staged strategy's screening and
 * candidates do) and then evaluated runs the static model once; the
 * evaluation's record is what opt_evaluate reports, and a second check
 * or evaluation of it runs nothing. */
Test(optim_design, static_model_once_per_design)
{
  gs_params p;
  test_params(&p);
  counting_static cs;
  memset(&cs, 0, sizeof cs);
  opt_setup s = {0};
  s.base = &p;
  s.point_fn = testfn_point;
  s.point_ctx = &cs.tc;
  s.static_fn = counting_static_fn;
  s.static_ctx = &cs;
  opt_run *o = NULL;
  gs_error e;
  cr_assert_eq(opt_create(&s, &o, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(opt_begin(o, &e), GS_OK, "%s", e.msg);
  const opt_design d = {23, 0.4317e-3, 0.9083e-3, 2.713 * DEG};
  int feasible = 0;
  cr_assert_eq(opt_check(o, &d, &feasible, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(feasible, 1);
  cr_expect_eq(cs.calls, 1);
  cr_assert_eq(opt_check(o, &d, &feasible, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(cs.calls, 1, "checked twice: %ld static runs", cs.calls);
  opt_eval_info info;
  cr_assert_eq(opt_evaluate(o, &d, &info, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(cs.calls, 1, "checked, then evaluated: %ld static runs", cs.calls);
  cr_expect_eq(info.is_new, 1);
  cr_expect_eq(info.feasible, 1);
  cr_expect(info.con.static_done);
  opt_eval_info again;
  cr_assert_eq(opt_evaluate(o, &d, &again, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(again.is_new, 0);
  cr_expect_eq(again.objective, info.objective);
  cr_expect_eq(cs.calls, 1);
  /* a design evaluated without a check runs it once too */
  const opt_design d2 = {19, 0.5113e-3, 1.0171e-3, 3.117 * DEG};
  cr_assert_eq(opt_evaluate(o, &d2, &info, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(cs.calls, 2);
  opt_destroy(o);
}
