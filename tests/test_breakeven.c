/* test_breakeven.c - the break-even support damping (optim/breakeven.h,
 * studies/forms.h forms_spread_damping) against known zeros:
 *
 *   - breakeven_search on analytic differences D(zeta) = D0 + c (zr / zeta
 *     - 1), zero zeta* = c zr / (c - D0): the final bracket holds zeta*,
 *     its ratio is at most 1 + tol, the reported zeta* lies within the
 *     bracket (so within a factor 1 + tol of the true one), and the number
 *     of evaluations is 2 + ceil(log2(ln r / ln(1 + tol))) for the bracket
 *     ratio r the ends (or the assumed damping) leave; one sign at both
 *     ends is no break-even, with the two-crossings flag from the assumed
 *     damping; a NaN stops the search as failed; a bad range is GS_EINPUT;
 *   - forms_spread_damping on the synthetic objective (optim/testfn.h with
 *     its support-damping term): under the modal forms the known zero
 *     zeta* = c zr / (c - D0), D0 from the synthetic levels' formula; the
 *     quasi-static forms keep D = D0 at both ends (to the bit), no
 *     break-even, "quieter over the whole support damping range"; the
 *     FORMS sentence names each disagreeing form's break-even; a second
 *     run in the folder simulates nothing;
 *   - `gesopt forms --json` (test build) gives damping_break_even per form;
 *   - optimise (test build) gives best.json form_spread damping_break_even
 *     of the envelope objective at the known zero, D at both ends to 1e-9,
 *     and the run count (the rigid points once, both ends of six forms, the
 *     modal forms' bisections, each over the 9 points).
 */
#include "helpers.h"
#include "io/config.h"
#include "optim/breakeven.h"
#include "optim/testfn.h"
#include "studies/forms.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct analytic {
  double D0[4], c[4], zr[4];
  int nan_at_mid;   /* item whose midpoints are NaN, -1 none */
  int calls, evals;
} analytic;

static double analytic_D(const analytic *a, int i, double z)
{
  return a->D0[i] + a->c[i] * (a->zr[i] / z - 1.0);
}

static gs_status analytic_fn(void *ctx, int count, const int *item, const double *zeta,
                             double *diff, gs_error *err)
{
  (void)err;
  analytic *a = ctx;
  a->calls++;
  for (int k = 0; k < count; k++) {
    a->evals++;
    const int ends = zeta[k] == 0.005 || zeta[k] == 0.1;
    diff[k] = item[k] == a->nan_at_mid && !ends ? (double)NAN : analytic_D(a, item[k], zeta[k]);
  }
  return GS_OK;
}

static double root_of(const analytic *a, int i) { return a->c[i] * a->zr[i] / (a->c[i] - a->D0[i]); }

static int bisections(double ratio, double tol)
{
  return (int)ceil(log2(log(ratio) / log(1.0 + tol)));
}

Test(breakeven, known_zeros_bracket_and_count)
{
  /* item 0: louder below zeta*, item 1: quieter below (c < 0), item 2: one
   * sign (quieter) over the range, item 3: one sign but the assumed damping
   * on the other side (two crossings) */
  analytic a = {.D0 = {-4.56675, 2.385, -4.2, -1.0}, .c = {6.0, -3.7, 0.1, 0.0},
                .zr = {0.04, 0.03, 0.04, 0.04}, .nan_at_mid = -1};
  const double tol = 0.1;
  breakeven b[4];
  int batches = 0;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(breakeven_search(3, NULL, NULL, 0.005, 0.1, tol, analytic_fn, &a, b, &batches, &e),
               GS_OK, "%s", e.msg);
  for (int i = 0; i < 2; i++) {
    const double r = root_of(&a, i);
    cr_assert_eq(b[i].state, BREAKEVEN_FOUND, "item %d", i);
    cr_expect(b[i].bracket_lo <= r && r <= b[i].bracket_hi, "item %d: %g outside %g-%g", i, r,
              b[i].bracket_lo, b[i].bracket_hi);
    cr_expect(b[i].bracket_hi / b[i].bracket_lo <= 1.0 + tol, "item %d: ratio %g", i,
              b[i].bracket_hi / b[i].bracket_lo);
    cr_expect(b[i].zeta >= b[i].bracket_lo && b[i].zeta <= b[i].bracket_hi);
    cr_expect(fabs(b[i].zeta / r - 1.0) <= tol, "item %d: zeta* %g, known %g", i, b[i].zeta, r);
    cr_expect_eq(b[i].evaluations, 2 + bisections(0.1 / 0.005, tol), "item %d: %d runs", i,
                 b[i].evaluations);
    cr_expect_eq(b[i].d_low, analytic_D(&a, i, 0.005));
    cr_expect_eq(b[i].d_high, analytic_D(&a, i, 0.1));
  }
  cr_expect_eq(b[0].sign_below, 1, "louder below zeta*");
  cr_expect_eq(b[1].sign_below, -1, "quieter below zeta*");
  cr_expect_eq(b[2].state, BREAKEVEN_NONE);
  cr_expect(isnan(b[2].zeta) && b[2].evaluations == 2);
  /* one batch of ends, then one per bisection: both open items together */
  cr_expect_eq(batches, 1 + bisections(20.0, tol), "%d batches", batches);
  cr_expect_eq(a.evals, 6 + 2 * bisections(20.0, tol));
  char w[400];
  breakeven_phrase(&b[0], 0.42, w, sizeof w);
  cr_expect(strstr(w, "quieter above a support damping ratio of ") != NULL, "%s", w);
  breakeven_phrase(&b[2], 0.42, w, sizeof w);
  cr_expect_str_eq(w, "quieter over the whole support damping range 0.005-0.1");

  /* the assumed damping 0.02 (D0 there) narrows item 0's bracket to
   * 0.02-0.1 and flags item 3's two crossings */
  a.c[3] = 0.0;
  a.D0[3] = -1.0;
  double z0[4] = {0.02, 0.02, 0.02, 0.02}, d0[4];
  for (int i = 0; i < 4; i++) d0[i] = analytic_D(&a, i, 0.02);
  d0[3] = +1.0; /* the other sign at 0.02 than at both ends */
  a.evals = 0;
  cr_assert_eq(breakeven_search(4, z0, d0, 0.005, 0.1, tol, analytic_fn, &a, b, NULL, &e), GS_OK);
  cr_expect(d0[0] > 0.0, "the known zero %g lies above 0.02", root_of(&a, 0));
  cr_expect_eq(b[0].evaluations, 2 + bisections(0.1 / 0.02, tol), "%d", b[0].evaluations);
  cr_expect(fabs(b[0].zeta / root_of(&a, 0) - 1.0) <= tol);
  cr_expect_eq(b[3].state, BREAKEVEN_NONE);
  cr_expect_eq(b[3].inner_change, 1);
  breakeven_phrase(&b[3], 0.42, w, sizeof w);
  cr_expect(strstr(w, "two crossings") != NULL, "%s", w);

  /* a tighter tolerance: a tighter bracket, more runs */
  cr_assert_eq(breakeven_search(1, NULL, NULL, 0.005, 0.1, 0.001, analytic_fn, &a, b, NULL, &e),
               GS_OK);
  cr_expect(b[0].bracket_hi / b[0].bracket_lo <= 1.001);
  cr_expect(fabs(b[0].zeta / root_of(&a, 0) - 1.0) <= 0.001, "%.9g vs %.9g", b[0].zeta,
            root_of(&a, 0));
  cr_expect_eq(b[0].evaluations, 2 + bisections(20.0, 0.001));
}

Test(breakeven, failed_and_bad_range)
{
  analytic a = {.D0 = {-4.56675}, .c = {6.0}, .zr = {0.04}, .nan_at_mid = 0};
  breakeven b[1];
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(breakeven_search(1, NULL, NULL, 0.005, 0.1, 0.1, analytic_fn, &a, b, NULL, &e),
               GS_OK);
  cr_expect_eq(b[0].state, BREAKEVEN_FAILED);
  cr_expect(isnan(b[0].zeta));
  cr_expect_float_eq(b[0].failed_zeta, sqrt(0.005 * 0.1), 1e-15);
  char w[300];
  breakeven_words(&b[0], 0.42, w, sizeof w);
  cr_expect(strstr(w, "not comparable") != NULL, "%s", w);
  cr_expect_eq(breakeven_search(1, NULL, NULL, 0.1, 0.005, 0.1, analytic_fn, &a, b, NULL, &e),
               GS_EINPUT);
  cr_expect(strstr(e.msg, "damping_low") != NULL, "%s", e.msg);
  cr_expect_eq(breakeven_search(1, NULL, NULL, 0.005, 0.1, 0.0, analytic_fn, &a, b, NULL, &e),
               GS_EINPUT);
}

/* ---- forms_spread_damping on the synthetic objective --------------------- */

static double rigid_level(double load, double speed)
{
  return 75.0 + 10.0 * log10(load / 1000.0) + 2.0 * speed / 1000.0;
}

Test(forms_damping, synthetic_known_zero_and_store, .timeout = 60)
{
  gs_params p;
  cfg_defaults(&p);
  char dir[] = "/tmp/gesopt_fdamp_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  tc.damping_dB = 6.0;
  tc.damping_ref = 0.04;
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.out_dir = dir;
  s.jobs = 2;
  forms_spread f;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(forms_spread_run(&p, &s, &f, &e), GS_OK, "%s", e.msg);
  const long spread_calls = tc.calls;
  cr_assert_eq(forms_spread_damping(&p, &s, &f, &e), GS_OK, "%s", e.msg);
  cr_assert(f.damping_searched);
  /* D0 of the synthetic objective at the default design and point, from
   * its formula (testfn.h), and the known zero of D0 + c (zr / zeta - 1) */
  const ges_params *g = &p.ges;
  const double F = p.operating.radial_load, w = p.operating.speed;
  const double D0 = testfn_level(g->arc_count, g->beam_thickness, g->groove_gap,
                                 g->transition_angle, F, w) - rigid_level(F, w);
  const double zstar = 6.0 * 0.04 / (6.0 - D0);
  cr_assert(zstar > 0.02 && zstar < 0.1, "the known zero %g", zstar);
  int runs = 0;
  for (int i = 0; i < FORMS_COUNT; i++) {
    const forms_row *r = &f.row[i];
    const breakeven *b = &r->damping;
    runs += b->evaluations;
    if (r->flexure == RING_MODAL) {
      cr_expect_eq(b->state, BREAKEVEN_FOUND, "row %d", i);
      cr_expect(b->bracket_lo <= zstar && zstar <= b->bracket_hi, "row %d: %g-%g", i,
                b->bracket_lo, b->bracket_hi);
      cr_expect(fabs(b->zeta / zstar - 1.0) <= p.design.damping_tolerance, "row %d: %g vs %g",
                i, b->zeta, zstar);
      /* the assumed 0.02 is louder (D0 + 6): the bracket starts at 0.02-0.1 */
      cr_expect_eq(b->evaluations, 2 + bisections(0.1 / 0.02, p.design.damping_tolerance));
    } else {
      cr_expect_eq(b->state, BREAKEVEN_NONE, "row %d", i);
      cr_expect_eq(b->d_low, r->difference_dB, "row %d: D at 0.005 %.17g", i, b->d_low);
      cr_expect_eq(b->d_high, r->difference_dB);
    }
  }
  cr_expect_eq(f.damping_runs, runs);
  cr_expect_eq(tc.calls - spread_calls, runs, "every run simulated once: %ld", tc.calls - spread_calls);
  cr_expect_eq(f.damping_served, 0);
  char words[2400];
  forms_spread_words(&f, f.scatter_dB, words, sizeof words);
  char want[160];
  snprintf(want, sizeof want, "modal / beam louder (%+.2f dB) at the assumed damping 0.02, "
                              "quieter above a support damping ratio of %.2g",
           f.row[0].difference_dB, f.row[0].damping.zeta);
  cr_expect(strstr(words, want) != NULL, "%s\nnot in\n%s", want, words);
  /* the quasi-static forms hold, the modal ones do not */
  char count[32];
  snprintf(count, sizeof count, "%d of %d", GES_COUPLING_COUNT, GES_FORM_COUNT);
  cr_expect(strstr(words, count) != NULL, "%s in %s", count, words);
  json_t *j = forms_spread_json(&f);
  json_t *row0 = json_array_get(json_object_get(j, "forms"), 0);
  cr_expect_eq(json_real_value(json_object_get(row0, "damping_break_even")), f.row[0].damping.zeta);
  cr_expect(json_is_null(json_object_get(json_array_get(json_object_get(j, "forms"), 5),
                                         "damping_break_even")));
  cr_expect_eq(json_integer_value(json_object_get(json_object_get(j, "damping"), "runs")), runs);
  json_decref(j);

  /* again in the same folder: every damping run is served */
  const long before = tc.calls;
  forms_spread f2;
  cr_assert_eq(forms_spread_run(&p, &s, &f2, &e), GS_OK);
  cr_assert_eq(forms_spread_damping(&p, &s, &f2, &e), GS_OK);
  cr_expect_eq(tc.calls, before, "%ld simulations with everything stored", tc.calls - before);
  cr_expect_eq(f2.damping_served, runs);
  cr_expect_eq(f2.row[0].damping.zeta, f.row[0].damping.zeta);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

Test(forms_damping, cli_json_break_even, .timeout = 60)
{
  char dir[] = "/tmp/gesopt_fdcli_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char out[256];
  snprintf(out, sizeof out, "%s/forms", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DAMPING_DB", "6", 1);
  const char *args[] = {"forms", "configs/default.yaml", "--out", out, "--json", "--quiet", NULL};
  int to = 0;
  const int rc = helpers_wait(helpers_spawn(dir, args), 50.0, &to);
  cr_assert_eq(rc, 0, "exit %d", rc);
  char path[300];
  snprintf(path, sizeof path, "%s/stdout", dir);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  json_t *rows = json_object_get(j, "forms");
  cr_assert_eq(json_array_size(rows), FORMS_COUNT);
  for (size_t i = 0; i < FORMS_COUNT; i++) {
    json_t *o = json_array_get(rows, i);
    const int modal = !strcmp(json_string_value(json_object_get(o, "ring_flexure")), "modal");
    json_t *z = json_object_get(o, "damping_break_even");
    cr_expect(modal ? json_is_real(z) : json_is_null(z), "row %zu", i);
    if (modal)
      cr_expect(json_real_value(z) > 0.02 && json_real_value(z) < 0.1, "%g", json_real_value(z));
    cr_expect(json_is_real(json_object_get(o, "difference_at_damping_low_dB")));
    cr_expect(json_is_real(json_object_get(o, "difference_at_damping_high_dB")));
  }
  json_decref(j);
  /* design.damping_break_even: false: no search, "damping" null */
  const char *off[] = {"forms", "configs/default.yaml", "--out", out, "--json", "--quiet",
                       "--set", "design.damping_break_even=false", NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, off), 50.0, &to), 0);
  j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  cr_expect(json_is_null(json_object_get(j, "damping")));
  cr_expect_null(json_object_get(json_array_get(json_object_get(j, "forms"), 0),
                                 "damping_break_even"));
  json_decref(j);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

/* ---- the envelope objective's break-even (optimise, best.json) ----------- */

/* The synthetic objective's damping term shifts every GES level of a modal
 * form by the same c (zr / zeta - 1), so the energy mean over the envelope
 * shifts by exactly that: D(zeta) = D0 + c (zr / zeta - 1) with D0 the
 * quasi-static forms' difference (the synthetic levels do not depend on
 * the form or the fidelity), known zero c zr / (c - D0).  The runs: the
 * rigid points once, both ends of six forms, and the bisections of the
 * three modal forms, each over the 9 envelope points. */
Test(forms_damping, optimise_envelope_break_even, .timeout = 120)
{
  char dir[] = "/tmp/gesopt_fdopt_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char cfg[300], out[300], path[400];
  snprintf(cfg, sizeof cfg, "%s/t.yaml", dir);
  snprintf(out, sizeof out, "%s/run", dir);
  FILE *f = fopen(cfg, "w");
  cr_assert_not_null(f);
  fputs("design:\n  max_evaluations: 40\n", f);
  cr_assert_eq(fclose(f), 0);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DAMPING_DB", "6", 1);
  const char *args[] = {"optimise", cfg, "--out", out, "--quiet", NULL};
  int to = 0;
  const int rc = helpers_wait(helpers_spawn(dir, args), 100.0, &to);
  unsetenv("GESOPT_TEST_DAMPING_DB");
  cr_assert_eq(rc, 0, "exit %d (%s/stderr)", rc, dir);
  snprintf(path, sizeof path, "%s/best.json", out);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  const json_t *fs = json_object_get(j, "form_spread");
  cr_assert_eq(json_array_size(fs), FORMS_COUNT);
  double D0 = NAN;
  for (size_t i = 0; i < FORMS_COUNT; i++) {
    const json_t *o = json_array_get(fs, i);
    if (!strcmp(json_string_value(json_object_get(o, "ring_flexure")), "quasi_static"))
      D0 = json_real_value(json_object_get(o, "difference_dB"));
  }
  cr_assert(isfinite(D0) && D0 < 0.0, "D0 %g", D0);
  const double zstar = 6.0 * 0.04 / (6.0 - D0), tol = 0.1;
  for (size_t i = 0; i < FORMS_COUNT; i++) {
    const json_t *o = json_array_get(fs, i);
    const int modal = !strcmp(json_string_value(json_object_get(o, "ring_flexure")), "modal");
    const json_t *z = json_object_get(o, "damping_break_even");
    const double lo = json_real_value(json_object_get(o, "difference_at_damping_low_dB"));
    const double hi = json_real_value(json_object_get(o, "difference_at_damping_high_dB"));
    if (modal) {
      cr_expect(json_is_real(z) && fabs(json_real_value(z) / zstar - 1.0) <= tol, "row %zu: %g, known %g",
                i, json_real_value(z), zstar);
      cr_expect(fabs(lo - (D0 + 6.0 * (0.04 / 0.005 - 1.0))) <= 1e-9, "row %zu: %.12g", i, lo);
      cr_expect(fabs(hi - (D0 + 6.0 * (0.04 / 0.1 - 1.0))) <= 1e-9, "row %zu: %.12g", i, hi);
    } else {
      cr_expect(json_is_null(z), "row %zu", i);
      cr_expect(fabs(lo - D0) <= 1e-9 && fabs(hi - D0) <= 1e-9, "row %zu: %g %g", i, lo, hi);
    }
  }
  const json_t *dm = json_object_get(j, "form_spread_damping");
  cr_assert(json_is_object(dm));
  cr_expect_eq(json_integer_value(json_object_get(dm, "runs")),
               9 * (1 + 2 * FORMS_COUNT + GES_COUPLING_COUNT * bisections(0.1 / 0.005, tol)));
  cr_expect(strstr(json_string_value(json_object_get(dm, "fidelity")), "2 rev window") != NULL);
  const char *w = json_string_value(json_object_get(j, "form_spread_words"));
  cr_expect(strstr(w, "modal / beam louder") && strstr(w, "quieter above a support damping ratio of"),
            "%s", w);
  /* best.json's harmonic coincidences are those of stiffness DIR/best.yaml */
  char yaml[400];
  snprintf(yaml, sizeof yaml, "%s/best.yaml", out);
  const char *a2[] = {"stiffness", yaml, "--json", NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, a2), 50.0, &to), 0);
  snprintf(path, sizeof path, "%s/stdout", dir);
  json_t *sj = json_load_file(path, 0, &je);
  cr_assert_not_null(sj, "%s", je.text);
  const json_t *hb = json_object_get(j, "harmonic_coincidences");
  cr_expect(json_array_size(hb) > 0);
  /* the same list; the numbers to stiffness's 10 printed digits */
  const json_t *hs = json_object_get(sj, "harmonic_coincidences");
  cr_assert_eq(json_array_size(hb), json_array_size(hs));
  for (size_t i = 0; i < json_array_size(hb); i++) {
    const json_t *x = json_array_get(hb, i), *y = json_array_get(hs, i);
    cr_expect_str_eq(json_string_value(json_object_get(x, "what")),
                     json_string_value(json_object_get(y, "what")));
    cr_expect_eq(json_integer_value(json_object_get(x, "k")),
                 json_integer_value(json_object_get(y, "k")));
    static const char *const keys[] = {"speed_rpm", "mode_Hz", "harmonic_Hz"};
    for (int q = 0; q < 3; q++) {
      const double a = json_real_value(json_object_get(x, keys[q]));
      const double b = json_real_value(json_object_get(y, keys[q]));
      cr_expect(fabs(a - b) <= 1e-9 * fabs(b), "%zu %s: %.17g vs %.17g", i, keys[q], a, b);
    }
  }
  json_decref(sj);
  json_decref(j);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

/* Bad damping settings are bad input: exit 2 naming the keys. */
Test(forms_damping, bad_range_is_exit_2, .timeout = 30)
{
  char dir[] = "/tmp/gesopt_fdbad_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  const char *sets[][2] = {{"design.damping_low=0.2", "design.damping_low, design.damping_high"},
                           {"design.damping_low=0", "design.damping_low"},
                           {"design.damping_tolerance=-1", "design.damping_tolerance"}};
  for (int i = 0; i < 3; i++) {
    const char *args[] = {"forms", "configs/default.yaml", "--set", sets[i][0], "--out", dir, NULL};
    int to = 0;
    const int rc = helpers_wait(helpers_spawn(dir, args), 20.0, &to);
    cr_expect_eq(rc, 2, "%s: exit %d", sets[i][0], rc);
    char path[300];
    snprintf(path, sizeof path, "%s/stderr", dir);
    char *err = helpers_slurp(path, NULL);
    cr_assert_not_null(err);
    cr_expect(strstr(err, sets[i][1]) != NULL, "%s: %s", sets[i][0], err);
    free(err);
  }
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}
