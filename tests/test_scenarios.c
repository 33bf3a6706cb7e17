/*
 * test_scenarios.c - robust design over plausible models (design.scenarios,
 * issue 34; docs/optimiser.md "Robust design over plausible models"):
 *
 *   - the aggregate of the scenarios' objectives: worst is their maximum
 *     and mean their mean, to the bit (signal/objective.h);
 *   - the config: scenarios parsed into names and overrides, applied over
 *     the config as --set would, every bad one refused at its
 *     file:line:col, and no trace of them in the JSON of a config without;
 *   - optimise (test build, the analytic objective of optim/testfn.h with
 *     its support-damping term): best.json's scenarios, each difference
 *     its objective minus its rigid objective and objective_dB their
 *     aggregate, to the bit; the ring-dynamics scenario's objective the
 *     default's plus the known damping term c (zr / zeta - 1) = 6 (0.04 /
 *     0.05 - 1) = -1.2 dB (the synthetic level does not depend on the form
 *     otherwise); the rigid runs simulated once (the rigid support reads no
 *     ring or ges key); a constraint that holds in one scenario only binds
 *     the chosen design.
 */
#include "helpers.h"
#include "io/config.h"
#include "signal/objective.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the aggregate ------------------------------------------------------ */

Test(scenarios, aggregate_worst_is_the_maximum_and_mean_the_mean)
{
  const double f[4] = {71.385, 73.0917, 72.6604, 70.2231};
  gs_error e;
  double w = 0.0, m = 0.0;
  cr_assert_eq(obj_scenario_aggregate(SCEN_WORST, 4, f, &w, &e), GS_OK, "%s", e.msg);
  cr_assert(w == 73.0917, "worst %.17g, not the largest", w);
  cr_assert_eq(obj_scenario_aggregate(SCEN_MEAN, 4, f, &m, &e), GS_OK, "%s", e.msg);
  const double mean = (((71.385 + 73.0917) + 72.6604) + 70.2231) / 4.0;
  cr_assert(m == mean, "mean %.17g, expected %.17g", m, mean);
  cr_assert_float_eq(m, 71.84005, 1e-12); /* 287.3602 / 4 */
  /* one scenario: its own objective */
  cr_assert_eq(obj_scenario_aggregate(SCEN_MEAN, 1, &f[2], &m, &e), GS_OK);
  cr_assert(m == f[2]);
  /* no scenario, a non-finite objective: refused */
  cr_assert_eq(obj_scenario_aggregate(SCEN_WORST, 0, f, &w, &e), GS_EINPUT);
  const double g[2] = {71.0, NAN};
  cr_assert_eq(obj_scenario_aggregate(SCEN_MEAN, 2, g, &m, &e), GS_EINPUT);
  cr_assert_not_null(strstr(e.msg, "scenario 1"), "%s", e.msg);
}

/* ---- the config ---------------------------------------------------------- */

static const char good[] =
    "design:\n"
    "  scenario_aggregate: mean\n"
    "  scenarios:\n"
    "    - {name: default}\n"
    "    - {name: ring-dynamics, ring.flexure: modal, ges.coupling: beam,\n"
    "       ges.damping_ratio: 0.05, ring.damping_ratio: 0.05}\n";

Test(scenarios, config_parses_and_applies_like_set)
{
  gs_params p, q, r;
  gs_error e;
  cr_assert_eq(cfg_load_buffer("s.yaml", good, strlen(good), NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(p.design.nscenarios, 2);
  cr_assert_eq(p.design.scenario_aggregate, SCEN_MEAN);
  cr_assert_str_eq(p.design.scenario[1].name, "ring-dynamics");
  cr_assert_eq(p.design.scenario[1].nkeys, 4);
  cr_assert_eq(p.design.scenario[1].line, 5);
  cr_assert_eq(cfg_scenario_apply(&p, 0, &q, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(cfg_model_hash(&q), cfg_model_hash(&p), "an empty scenario is the config");
  cr_assert_eq(cfg_scenario_apply(&p, 1, &q, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(q.ring.flexure, RING_MODAL);
  cr_assert_eq(q.ges.coupling, GES_COUPLING_BEAM);
  cr_assert(q.ges.damping_ratio == 0.05 && q.ring.damping_ratio == 0.05);
  /* the same four --set give the same model */
  r = p;
  const char *sets[] = {"ring.flexure=modal", "ges.coupling=beam", "ges.damping_ratio=0.05",
                        "ring.damping_ratio=0.05"};
  for (int i = 0; i < 4; i++) cr_assert_eq(cfg_set(&r, sets[i], "--set", &e), GS_OK);
  cr_assert_eq(cfg_model_hash(&q), cfg_model_hash(&r));
  /* the JSON lists them; --set design.scenarios=[] removes them */
  json_t *j = cfg_to_json(&p);
  const json_t *d = json_object_get(j, "design");
  cr_assert_eq(json_array_size(json_object_get(d, "scenarios")), 2);
  cr_assert_str_eq(json_string_value(json_object_get(d, "scenario_aggregate")), "mean");
  json_decref(j);
  cr_assert_eq(cfg_set(&p, "design.scenarios=[]", "--set", &e), GS_OK, "%s", e.msg);
  cr_assert_eq(p.design.nscenarios, 0);
}

Test(scenarios, config_without_scenarios_gives_the_json_it_gave)
{
  gs_params p;
  cfg_defaults(&p);
  json_t *j = cfg_to_json(&p);
  const json_t *d = json_object_get(j, "design");
  cr_assert_null(json_object_get(d, "scenarios"));
  cr_assert_null(json_object_get(d, "scenario_aggregate"),
                 "a config without scenarios must keep the JSON (and provenance hash) it had");
  json_decref(j);
}

/* Each bad scenario, with the file:line:col its message must start with
 * and a word it must say. */
Test(scenarios, config_errors_name_file_line_col)
{
  static const struct {
    const char *text, *where, *word;
  } bad[] = {
    {"design:\n  scenarios:\n    - {name: a, ring.flexure: modl}\n", "s.yaml:3:31:",
     "did you mean 'modal'"},
    {"design:\n  scenarios:\n    - {name: a, design.n_min: 18}\n", "s.yaml:3:17:",
     "not a key a scenario may set"},
    {"design:\n  scenarios:\n    - {name: a, operating.load_angle_deg: 2}\n", "s.yaml:3:17:",
     "envelope sets the operating points"},
    {"design:\n  scenarios:\n    - {name: a, ges.beam_thickness_mm: 0.5}\n", "s.yaml:3:17:",
     "a design variable"},
    {"design:\n  scenarios:\n    - {name: a, ring.damping_ratio: -1}\n", "s.yaml:3:37:",
     "out of range"},
    {"design:\n  scenarios:\n    - {name: a, rnig.modes: 8}\n", "s.yaml:3:17:",
     "unknown key 'design.scenarios[0].rnig.modes', did you mean 'ring.modes'"},
    {"design:\n  scenarios:\n    - {ring.modes: 8}\n", "s.yaml:3:7:", "expected a name"},
    {"design:\n  scenarios:\n    - {name: a b}\n", "s.yaml:3:14:", "letters, digits"},
    {"design:\n  scenarios:\n    - {name: a}\n    - {name: a, ring.modes: 8}\n", "s.yaml:4:7:",
     "name 'a' given twice (first at line 3)"},
    {"design:\n  scenarios:\n    - {name: a, ring.modes: 8}\n    - {name: b, ring.modes: 8}\n",
     "s.yaml:4:7:", "the same model as scenario 'a'"},
    /* a plausible-range slip of the whole scenario, at the scenario */
    {"design:\n  scenarios:\n    - {name: a, ges.width_mm: 0.005}\n", "s.yaml:3:7:",
     "design.scenarios[0] 'a': ges.width_mm = 0.005"},
    {"design:\n  scenarios: 3\n", "s.yaml:2:14:", "expected a sequence"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    gs_params p;
    gs_error e;
    gs_status st = cfg_load_buffer("s.yaml", bad[i].text, strlen(bad[i].text), NULL, 0, &p, &e);
    cr_assert_eq(st, GS_EINPUT, "case %zu accepted", i);
    cr_assert_eq(strncmp(e.msg, bad[i].where, strlen(bad[i].where)), 0, "case %zu: %s", i, e.msg);
    cr_assert_not_null(strstr(e.msg, bad[i].word), "case %zu: %s", i, e.msg);
  }
}

/* ---- optimise end to end (test build) ------------------------------------- */

/* best.json of `gesopt optimise` on cfg_text (test objective, damping term
 * 6 dB), in dir (--resume when resume); the run's stdout into *out when out
 * != NULL. */
static json_t *run_optimise_in(const char *dir, const char *cfg_text, int resume, char **out)
{
  char cfg[300], run[300], path[400];
  snprintf(cfg, sizeof cfg, "%s/t.yaml", dir);
  snprintf(run, sizeof run, "%s/run", dir);
  FILE *f = fopen(cfg, "w");
  cr_assert_not_null(f);
  fputs(cfg_text, f);
  cr_assert_eq(fclose(f), 0);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DAMPING_DB", "6", 1);
  const char *args[] = {"optimise", cfg, "--out", run, resume ? "--resume" : NULL, NULL};
  int to = 0;
  const int rc = helpers_wait(helpers_spawn(dir, args), 60.0, &to);
  unsetenv("GESOPT_TEST_DAMPING_DB");
  unsetenv("GESOPT_TEST_OBJECTIVE");
  cr_assert_eq(rc, 0, "exit %d (%s/stderr)", rc, dir);
  if (out) {
    snprintf(path, sizeof path, "%s/stdout", dir);
    *out = helpers_slurp(path, NULL);
  }
  snprintf(path, sizeof path, "%s/best.json", run);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  return j;
}

static json_t *run_optimise(const char *dir, const char *cfg_text, char **out)
{
  return run_optimise_in(dir, cfg_text, 0, out);
}

static double jnum(const json_t *o, const char *key)
{
  const json_t *v = json_object_get(o, key);
  cr_assert(json_is_number(v), "%s is not a number", key);
  return json_number_value(v);
}

static const char budget[] = "design:\n  screen_designs: 17\n  search_designs: 4\n"
                             "  confirm_count: 2\n  form_spread: false\n";

/* the two scenarios at support damping zeta ("0.05", "0.03") */
static void two_scenarios(char *buf, size_t len, const char *head, const char *zeta)
{
  snprintf(buf, len, "%s  scenarios:\n    - {name: default}\n"
           "    - {name: ring-dynamics, ring.flexure: modal, ges.coupling: beam,\n"
           "       ges.damping_ratio: %s, ring.damping_ratio: %s}\n", head, zeta, zeta);
}

/* The scenarios of best.json j: two, consistent, against independent
 * values (shift: the second's objective minus the first's, testfn.h);
 * their objectives into f. */
static void check_two(const json_t *j, double shift, double *f)
{
  const json_t *sc = json_object_get(j, "scenarios");
  cr_assert_eq(json_array_size(sc), 2);
  for (size_t s = 0; s < 2; s++) {
    const json_t *o = json_array_get(sc, s);
    f[s] = jnum(o, "objective_dB");
    const double r = jnum(o, "rigid_objective_dB"), d = jnum(o, "difference_dB");
    cr_assert(d == f[s] - r, "scenario %zu: difference %.17g != %.17g - %.17g", s, d, f[s], r);
    cr_assert_str_eq(json_string_value(json_object_get(o, "verdict")),
                     d < 0.0 ? "quieter" : "louder");
    /* the rigid support reads no ring or ges key: one rigid reference */
    cr_assert_str_eq(json_string_value(json_object_get(o, "rigid_reference")), "default");
  }
  cr_assert_str_eq(json_string_value(json_object_get(json_array_get(sc, 0), "name")), "default");
  cr_assert(jnum(json_array_get(sc, 0), "rigid_objective_dB") ==
            jnum(json_array_get(sc, 1), "rigid_objective_dB"));
  /* testfn.h: under modal, L_GES += 6 (0.04 / zeta - 1) at every point, so
   * the envelope objective moves by exactly that */
  cr_assert_float_eq(f[1] - f[0], shift, 1e-9, "%.17g", f[1] - f[0]);
}

Test(scenarios, optimise_worst_of_two, .timeout = 90)
{
  char dir[] = "/tmp/gesopt_scen_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char head[600], text[1200], *out = NULL;
  /* zeta 0.03: the ring-dynamics scenario is the louder, 6 (0.04 / 0.03 -
   * 1) = +2 dB, so the worst is not the first */
  snprintf(head, sizeof head, "%s  scenario_aggregate: worst\n", budget);
  two_scenarios(text, sizeof text, head, "0.03");
  json_t *j = run_optimise(dir, text, &out);
  double f[2];
  check_two(j, 2.0, f);
  const double worst = f[0] > f[1] ? f[0] : f[1];
  cr_assert(jnum(j, "objective_dB") == worst, "objective %.17g, the worst is %.17g",
            jnum(j, "objective_dB"), worst);
  cr_assert_str_eq(json_string_value(json_object_get(j, "scenario_aggregate")), "worst");
  cr_assert_eq(json_integer_value(json_object_get(j, "scenarios_quieter")), 2);
  cr_assert_not_null(out);
  cr_assert_not_null(strstr(out, "VERDICT over the scenarios: the chosen design is quieter than "
                                 "the rigid support in 2 of 2 scenarios"), "%s", out);
  /* the rigid runs: 9 envelope points at each of the two fidelities,
   * simulated once (the second scenario's are the first's); the GES points
   * once per scenario: screening 17 designs + search 4, confirmation 2
   * candidates + the seed's design, 9 points each */
  const json_t *stg = json_object_get(j, "stages");
  long sims = 0;
  for (size_t k = 0; k < json_array_size(stg); k++)
    sims += (long)json_integer_value(json_object_get(json_array_get(stg, k), "simulations_run"));
  cr_assert_eq(sims, 2 * 9 + 2 * 9 * (17 + 4 + 2 + 1), "%ld simulations", sims);
  free(out);
  json_decref(j);
  /* the report's scenario table */
  char path[400];
  snprintf(path, sizeof path, "%s/run/report.html", dir);
  char *html = helpers_slurp(path, NULL);
  cr_assert_not_null(html);
  cr_assert_not_null(strstr(html, "id=\"scenarios\""));
  cr_assert_not_null(strstr(html, "<td>ring-dynamics</td>"));
  cr_assert_not_null(strstr(html, "Over the scenarios (design.scenarios) the chosen design is "
                                  "quieter than the rigid support in 2 of 2 scenarios"));
  free(html);
}

Test(scenarios, optimise_mean_of_two, .timeout = 90)
{
  char dir[] = "/tmp/gesopt_scenm_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char head[600], text[1200];
  snprintf(head, sizeof head, "%s  scenario_aggregate: mean\n", budget);
  two_scenarios(text, sizeof text, head, "0.05"); /* 6 (0.04 / 0.05 - 1) = -1.2 dB */
  json_t *j = run_optimise(dir, text, NULL);
  double f[2];
  check_two(j, -1.2, f);
  cr_assert(jnum(j, "objective_dB") == (f[0] + f[1]) / 2.0, "objective %.17g, the mean %.17g",
            jnum(j, "objective_dB"), (f[0] + f[1]) / 2.0);
  json_decref(j);
}

/* A scenario with a lower allowable stress: its stress constraint binds the
 * chosen design though the default scenario's does not.  testfn.h: design
 * stress = dynamic factor 1.5 x 100 MPa (1400 N / 1000 N)(24 / n)(0.4 mm /
 * H)^2 <= 200 MPa / safety factor 1.5 at the envelope's largest load. */
Test(scenarios, constraints_hold_under_every_scenario, .timeout = 90)
{
  char dir[] = "/tmp/gesopt_scenc_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char text[1200];
  snprintf(text, sizeof text, "%s  scenarios:\n    - {name: default}\n"
           "    - {name: weak, ges.allowable_stress_MPa: 200}\n", budget);
  json_t *j = run_optimise(dir, text, NULL);
  const json_t *d = json_object_get(j, "design");
  const double n = jnum(d, "arc_count"), H = jnum(d, "beam_thickness_mm");
  const double stress = 1.5 * 100.0 * 1.4 * (24.0 / n) * (0.4 / H) * (0.4 / H);
  cr_assert_leq(stress, 200.0 / 1.5 * (1.0 + 1e-9), "n %g H %g mm: %g MPa", n, H, stress);
  /* the default scenario alone would take a thinner beam (testfn.h: H
   * 0.43 mm unconstrained); the chosen one is on the weak scenario's side */
  cr_assert_gt(H, 0.45, "H %g mm", H);
  json_decref(j);
  char path[400];
  snprintf(path, sizeof path, "%s/run/history.csv", dir);
  char *h = helpers_slurp(path, NULL);
  cr_assert_not_null(h);
  cr_assert_not_null(strstr(h, "infeasible: stress [scenario weak]"),
                     "no design refused by the weak scenario's stress");
  free(h);
}

/* A resume serves every scenario's points from their stores (nothing is
 * simulated, the same objective to the bit) and says a change of the
 * scenarios' aggregate before it runs. */
Test(scenarios, resume_serves_and_says_a_change, .timeout = 90)
{
  char dir[] = "/tmp/gesopt_scenr_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char head[600], text[1200];
  snprintf(head, sizeof head, "%s  scenario_aggregate: worst\n", budget);
  two_scenarios(text, sizeof text, head, "0.05");
  json_t *a = run_optimise(dir, text, NULL);
  json_t *b = run_optimise_in(dir, text, 1, NULL);
  cr_assert(jnum(a, "objective_dB") == jnum(b, "objective_dB"));
  const json_t *stg = json_object_get(b, "stages");
  for (size_t k = 0; k < json_array_size(stg); k++)
    cr_assert_eq(json_integer_value(json_object_get(json_array_get(stg, k), "simulations_run")), 0,
                 "stage %zu simulated on resume", k);
  json_decref(a);
  json_decref(b);
  snprintf(head, sizeof head, "%s  scenario_aggregate: mean\n", budget);
  two_scenarios(text, sizeof text, head, "0.05");
  json_t *c = run_optimise_in(dir, text, 1, NULL);
  json_decref(c);
  char path[400];
  snprintf(path, sizeof path, "%s/stderr", dir);
  char *err = helpers_slurp(path, NULL);
  cr_assert_not_null(err);
  cr_assert_not_null(strstr(err, "--resume: design.scenarios [default, ring-dynamics] worst -> "
                                 "[default, ring-dynamics] mean"), "%s", err);
  free(err);
}
