/* test_forms.c - the model forms of the outer ring and the GES coupling
 * (ring.flexure modal | quasi_static | rigid, ges.coupling beam | radial |
 * seed; docs/model.md "Model forms", shared/MODEL.md section 17):
 *
 *   - the quasi-static ring's condensation at the static solution gives the
 *     flexure that `gesopt static` solves for (the modal balance), 1e-6;
 *   - a rigid ring on the radial coupling is carried by (n/2) K_rr, K_rr =
 *     k_chord sin^2(phi/2) + k_bisector cos^2(phi/2) from the closed-form
 *     beam flexibilities, on the model's ring forces and in ges.h;
 *   - the seed coupling carries the translation by the full beams:
 *     (n/2)(k_chord + k_bisector);
 *   - a slow, heavily loaded quasi-static run has the static mean roller
 *     load (5 %);
 *   - forms_spread_run (studies/forms.h) asks for each form once, in its
 *     row order, and reports a stand-in simulator's levels, differences,
 *     the config's own row, the project's default row, an unsteady row
 *     and the spread.
 * Energy conservation of every form: test_model.c.
 */
#include "io/config.h"
#include "physics/ges.h"
#include "physics/model.h"
#include "solve/sim.h"
#include "solve/qs.h"
#include "studies/forms.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RPM (2.0 * M_PI / 60.0)

static void form(gs_params *p, int flexure, int coupling)
{
  cfg_defaults(p);
  p->ring.flexure = flexure;
  p->ges.coupling = coupling;
}

Test(forms, quasi_static_flexure_equals_static_solution, .timeout = 60)
{
  for (int c = GES_COUPLING_BEAM; c <= GES_COUPLING_SEED; c++) {
    gs_params p;
    form(&p, RING_QUASI_STATIC, c);
    p.operating.radial_load = 2385.0;
    gs_error e;
    gs_error_clear(&e);
    qs_result r;
    cr_assert_eq(qs_solve(&p, &r, &e), GS_OK, "%s", e.msg);
    model *m = NULL;
    cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
    const model_layout *L = model_get_layout(m);
    cr_assert_eq(L->nmodes, 0, "the quasi-static ring has no mode states");
    double *y = calloc((size_t)L->n, sizeof *y);
    cr_assert_eq(qs_initial_state(m, &r, y, &e), GS_OK, "%s", e.msg);
    double a[GS_MAX_MODES + 1], b[GS_MAX_MODES + 1];
    cr_assert_eq(model_flexure(m, y, a, b), 0);
    double amax = 0.0, dmax = 0.0;
    for (int k = 2; k <= p.ring.modes; k++) {
      amax = fmax(amax, fmax(fabs(r.modes_a[k]), fabs(r.modes_b[k])));
      dmax = fmax(dmax, fmax(fabs(a[k] - r.modes_a[k]), fabs(b[k] - r.modes_b[k])));
    }
    cr_assert(amax > 1e-9, "coupling %d: the static flexure is not trivial (%g m)", c, amax);
    cr_assert(dmax <= 1e-6 * amax, "coupling %d: condensation %g m from the static flexure %g m",
              c, dmax, amax);
    free(y);
    model_destroy(m);
  }
}

/* (n/2) K_rr from the section 9 flexibilities, independently of ges.c. */
static double radial_closed(const gs_params *p, double *kx_ky_half)
{
  const ges_params *g = &p->ges;
  const double n = (double)g->arc_count;
  const double phi = 2.0 * M_PI / n - g->transition_angle;
  const double H = g->beam_thickness, b = g->width;
  const double R = 0.5 * g->bore + g->sleeve_thickness + g->groove_gap + 0.5 * H;
  const double E = g->E, G = E / (2.0 * (1.0 + g->nu));
  const double EI = E * b * H * H * H / 12.0, EA = E * b * H, GA = G * b * H;
  const double mu = g->shear_coefficient, s = sin(phi), s2 = sin(0.5 * phi);
  const double d22 = R * R * R / EI * (0.5 * phi + 0.5 * s - 4.0 * s2 * s2 / phi) +
                     R / EA * 0.5 * (phi + s) + mu * R / GA * 0.5 * (phi - s);
  const double d33 = R * R * R / EI * 0.5 * (phi - s) + R / EA * 0.5 * (phi - s) +
                     mu * R / GA * 0.5 * (phi + s);
  const double kx = 1.0 / d22, ky = 1.0 / d33, c2 = cos(0.5 * phi);
  *kx_ky_half = 0.5 * n * (kx + ky);
  return 0.5 * n * (kx * s2 * s2 + ky * c2 * c2);
}

/* The ring translation's stiffness on the model: rollers at the pitch
 * radius inside the clearance (no contact), quasi-static flags (no cage),
 * the ring moved by u along Y; returns -F_y / u. */
static double model_translation_stiffness(const gs_params *p)
{
  gs_error e;
  gs_error_clear(&e);
  model *m = NULL;
  cr_assert_eq(model_create(p, &m, &e), GS_OK, "%s", e.msg);
  model_set_flags(m, MODEL_QUASISTATIC);
  model_set_load_scale(m, 0.0);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y);
  for (int j = 0; j < L->rollers; j++) {
    y[L->roller0 + L->roller_stride * j] = 0.5 * p->bearing.pitch_diameter;
    y[L->roller0 + L->roller_stride * j + 2] = 2.0 * M_PI * (double)j / (double)L->rollers;
  }
  const double u = 1.37e-7;
  y[L->outer] = u;
  double f[4 + 2 * GS_MAX_MODES];
  cr_assert_eq(model_ring_forces(m, 0.0, y, f), 0);
  cr_assert(fabs(f[3]) <= 1e-9 * fabs(f[2]), "no cross stiffness: F_z %g, F_y %g", f[3], f[2]);
  free(y);
  model_destroy(m);
  return -f[2] / u;
}

Test(forms, rigid_ring_radial_coupling_stiffness)
{
  gs_params p;
  form(&p, RING_RIGID, GES_COUPLING_RADIAL);
  p.ges.arc_count = 22;
  p.ges.beam_thickness = 0.437e-3;
  double full;
  const double krr = radial_closed(&p, &full);
  ges_beam b;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  cr_assert(fabs(ges_support_radial_stiffness(&p.ges, &b) - krr) <= 1e-9 * krr, "ges.h %g, closed %g",
            ges_support_radial_stiffness(&p.ges, &b), krr);
  double K[2][2];
  ges_support_stiffness(&p.ges, &b, K);
  cr_assert(fabs(K[0][0] - krr) <= 1e-9 * krr && fabs(K[1][1] - krr) <= 1e-9 * krr,
            "summed radial springs %g %g, (n/2) K_rr %g", K[0][0], K[1][1], krr);
  const double km = model_translation_stiffness(&p);
  cr_assert(fabs(km - krr) <= 1e-9 * krr, "model %g N/m, (n/2) K_rr %g N/m", km, krr);
  cr_assert(krr < 0.2 * full, "the radial springs are far softer than the beams (%g, %g)", krr,
            full);
  /* the seed coupling carries the translation by the full beams */
  p.ges.coupling = GES_COUPLING_SEED;
  const double ks = model_translation_stiffness(&p);
  cr_assert(fabs(ks - full) <= 1e-9 * full, "seed %g N/m, (n/2)(k_x + k_y) %g N/m", ks, full);
}

/* As test_sim.c's slow heavy rigid run, on the quasi-static radial form. */
Test(forms, quasi_static_slow_heavy_mean_loads, .timeout = 240)
{
  gs_params p;
  form(&p, RING_QUASI_STATIC, GES_COUPLING_RADIAL);
  p.model.support = SUPPORT_GES;
  p.model.slices = 6;
  p.operating.speed = 2000.0 * RPM;
  p.operating.radial_load = 2000.0;
  p.solver.rtol = 1e-4;
  p.steady.sample_rate = 25600.0;
  p.steady.measure_revolutions = 2.0;
  p.steady.max_revolutions = 20.0;
  p.steady.windows = 2;
  p.steady.tolerance = 0.3;
  gs_error e;
  gs_error_clear(&e);
  sim_options o;
  memset(&o, 0, sizeof o);
  sim_result r;
  cr_assert_eq(sim_run(&p, &o, &r, &e), GS_OK, "%s", e.msg);
  cr_assert(r.steady, "not steady: %s", r.reason);
  qs_result q;
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  cr_assert(fabs(r.mean_q_max - q.q_max) < 0.05 * q.q_max, "mean q_max %g, quasi-static %g",
            r.mean_q_max, q.q_max);
  cr_assert(r.flexure_max > 0.0, "the ring flexes");
}

/* ---- forms_spread_run (studies/forms.h) ---------------------------------- */

typedef struct form_calls {
  int n;
  int flexure[16], coupling[16], support[16];
} form_calls;

/* A stand-in simulator whose level says which form it was given:
 * GES 70 + 2 flexure + 0.5 coupling dB, rigid 76 dB; (quasi_static, seed)
 * is not steady. */
static gs_status form_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  (void)err;
  form_calls *c = ctx;
  if (c->n < 16) {
    c->flexure[c->n] = p->ring.flexure;
    c->coupling[c->n] = p->ges.coupling;
    c->support[c->n] = (int)p->model.support;
  }
  c->n++;
  memset(r, 0, sizeof *r);
  r->status = GS_OK;
  r->steady = 1;
  if (p->model.support == SUPPORT_RIGID) {
    r->level_dB = 76.0;
  } else if (p->ring.flexure == RING_QUASI_STATIC && p->ges.coupling == GES_COUPLING_SEED) {
    r->steady = 0;
    r->status = GS_ENOTSTEADY;
    r->level_dB = (double)NAN;
    snprintf(r->reason, sizeof r->reason, "test: not steady");
  } else {
    r->level_dB = 70.0 + 2.0 * p->ring.flexure + 0.5 * p->ges.coupling;
  }
  r->a_rms = isfinite(r->level_dB) ? 9.81e-3 * pow(10.0, r->level_dB / 20.0) : 0.0;
  r->cage_slip = 0.01 * (1 + p->ges.coupling);
  r->f_vc = 1000.0 + p->ring.flexure;
  r->beam_stress_max = 1e6 * (1 + p->ges.coupling);
  return GS_OK;
}

/* GES_FORM_COUNT + 1 requests (every form on the GES, the config's form on the rigid
 * support), each simulated with its own form; the rows in the order modal
 * beam, radial, seed, fe, quasi_static beam, radial, seed, fe, with the stand-in's
 * levels, differences level - rigid (all quieter), the rows above the
 * allowable stress, the config's own row and the project's default
 * (quasi_static, fe) marked; the
 * unsteady form has no level and its reason; the JSON's spread is the
 * largest minus the smallest steady level (73.5 - 70 dB); a second run in
 * the same folder is served by the store. */
Test(forms_spread, rows_levels_and_store, .timeout = 60)
{
  gs_params p;
  form(&p, RING_QUASI_STATIC, GES_COUPLING_RADIAL);
  p.ges.allowable_stress = 2.5e6; /* between the stand-in's 2 and 3 MPa */
  char dir[] = "/tmp/gesopt_forms_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  form_calls calls = {0};
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = form_point;
  s.point_ctx = &calls;
  s.out_dir = dir;
  s.jobs = 1;
  forms_spread f;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(forms_spread_run(&p, &s, &f, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(calls.n, FORMS_COUNT + 1);
  int seen[2][GES_COUPLING_COUNT] = {{0}}, rigid = 0;
  for (int i = 0; i < calls.n; i++) {
    if (calls.support[i] == SUPPORT_RIGID) {
      rigid++;
      continue;
    }
    cr_assert(calls.flexure[i] >= 0 && calls.flexure[i] < 2 && calls.coupling[i] >= 0 && calls.coupling[i] < GES_COUPLING_COUNT);
    seen[calls.flexure[i]][calls.coupling[i]]++;
  }
  cr_expect_eq(rigid, 1);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < GES_COUPLING_COUNT; j++) cr_expect_eq(seen[i][j], 1, "form %d/%d simulated %d times", i, j, seen[i][j]);
  cr_expect(f.rigid_steady && f.rigid_dB == 76.0);
  /* one stress rule (issue 37): the flag is the stress constraint's,
   * dynamic factor x checked static beam stress at the largest envelope
   * load against allowable / safety factor, not the dynamic run's stress
   * (the stand-in's 1-3 MPa, which would flag the seed couplings only):
   * every form's static stress at 1000 N is far above 2.5 MPa / 1.5 */
  cr_expect_eq(f.over_allowable, FORMS_COUNT, "%d forms flagged", f.over_allowable);
  cr_expect_eq(f.infeasible, FORMS_COUNT);
  /* form f = flexure x GES_COUPLING_COUNT + coupling (params.h) */
  const int C = GES_COUPLING_COUNT, cfg_row = C + GES_COUPLING_RADIAL, seed_row = C + GES_COUPLING_SEED;
  const int dflt_row = C + GES_COUPLING_FE;
  cr_expect_eq(f.default_row, cfg_row, "the config's (quasi_static, radial) row");
  cr_expect_eq(f.project_row, dflt_row, "the project's default (quasi_static, fe) row");
  for (int i = 0; i < FORMS_COUNT; i++) {
    const forms_row *r = &f.row[i];
    cr_expect_eq(r->flexure, i < C ? RING_MODAL : RING_QUASI_STATIC);
    cr_expect_eq(r->coupling, i % C);
    if (i == seed_row) {
      cr_expect(!r->steady && isnan(r->level_dB) && isnan(r->difference_dB) && r->over_allowable);
      cr_expect_str_eq(r->reason, "test: not steady");
      continue;
    }
    const double L = 70.0 + 2.0 * r->flexure + 0.5 * r->coupling;
    cr_expect(r->steady);
    cr_expect_eq(r->level_dB, L, "row %d: %g dB", i, r->level_dB);
    cr_expect_eq(r->difference_dB, L - 76.0);
    /* every steady form is more than its scatter below 76 dB: quieter */
    cr_expect_eq(r->v.kind, VERDICT_QUIETER, "row %d: %s", i, r->v.words);
    cr_expect_eq(r->beam_stress_max, 1e6 * (1 + r->coupling));
    cr_expect(r->over_allowable && r->con_done, "row %d", i);
  }
  json_t *j = forms_spread_json(&f);
  cr_assert_not_null(j);
  /* the largest steady level: quasi_static with the last coupling */
  cr_expect_float_eq(json_real_value(json_object_get(j, "spread_dB")), 2.0 + 0.5 * (C - 1), 1e-12);
  json_t *rows = json_object_get(j, "forms");
  cr_assert_eq(json_array_size(rows), FORMS_COUNT);
  for (int i = 0; i < FORMS_COUNT; i++) {
    const json_t *o = json_array_get(rows, (size_t)i);
    cr_expect_eq(json_is_true(json_object_get(o, "config")), i == cfg_row, "row %d config", i);
    cr_expect_eq(json_is_true(json_object_get(o, "default")), i == dflt_row, "row %d default", i);
  }
  cr_expect(json_is_null(json_object_get(json_array_get(rows, (size_t)seed_row), "level_dB")));
  /* forms.json rows carry their constraints as best.json does: the
   * stress as con_describe states it, from the row's own check
   * (independently: the static evaluator under that form) */
  for (int i = 0; i < FORMS_COUNT; i++) {
    gs_params q = p;
    ges_form_kind(i, &q.ring.flexure, &q.ges.coupling);
    con_values cv;
    gs_error ce;
    gs_error_clear(&ce);
    cr_assert_eq(con_evaluate(&q, con_max_load(&q), opt_static_ges, NULL, &cv, &ce), GS_OK, "%s", ce.msg);
    const json_t *js = json_object_get(json_object_get(json_array_get(rows, (size_t)i), "constraints"),
                                       "stress");
    cr_assert_not_null(js, "row %d has no constraints.stress", i);
    cr_expect_float_eq(json_number_value(json_object_get(js, "value")),
                       p.design.dynamic_factor * cv.st.stress_max * 1e-6, 1e-9, "row %d", i);
    cr_expect_float_eq(json_number_value(json_object_get(js, "limit")),
                       2.5 / p.design.safety_factor, 1e-12, "row %d", i);
    cr_expect(json_is_false(json_object_get(js, "pass")), "row %d", i);
  }
  cr_expect_str_eq(json_string_value(json_object_get(json_array_get(rows, 2), "ges_coupling")), "seed");
  json_decref(j);

  form_calls again = {0};
  s.point_ctx = &again;
  forms_spread f2;
  cr_assert_eq(forms_spread_run(&p, &s, &f2, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(again.n, 0, "%d simulations with everything stored", again.n);
  for (int i = 0; i < FORMS_COUNT; i++)
    if (f.row[i].steady) cr_expect_eq(f2.row[i].level_dB, f.row[i].level_dB);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}
