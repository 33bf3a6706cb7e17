/* test_constraints.c - the real static evaluator of the design constraints
 * (optim/constraints.c: opt_static_ges) against its two independent sources:
 * the rigid ring on the n beams (ges_static_load) for the stiffness, and the
 * bearing's quasi-static solution on the flexible ring (qs_solve) for the
 * stress and the groove closing. */
#include "io/config.h"
#include "optim/constraints.h"
#include "physics/ges.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <string.h>

Test(constraints_static, flexible_ring_governs_stress_and_closing)
{
  gs_params p;
  cfg_defaults(&p);
  p.ges.coupling = GES_COUPLING_SEED; /* the analytic beams: the closed forms below are theirs */
  const double load = 1337.0;
  opt_static s;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(opt_static_ges(NULL, &p, load, &s, &e), GS_OK, "%s", e.msg);

  ges_static g;
  cr_assert_eq(ges_static_load(&p.ges, load, p.operating.load_angle, &g, &e), GS_OK);
  cr_assert_float_eq(s.k_radial, g.k_radial, 1e-9 * g.k_radial);

  gs_params q = p;
  q.operating.radial_load = load;
  q.model.support = SUPPORT_GES;
  qs_result r;
  cr_assert_eq(qs_solve(&q, &r, &e), GS_OK, "%s", e.msg);
  cr_assert(r.converged);
  /* the ring bends between the beams: the flexible-ring stress is the larger
   * one for the default design, and is what the constraint sees */
  cr_assert_gt(r.beam_stress_max, g.stress_max);
  cr_assert_float_eq(s.stress_max, r.beam_stress_max, 1e-12 * r.beam_stress_max);
  cr_assert_float_eq(s.deflection, r.ges_deflection + r.flexure_max, 1e-15);
  cr_assert_gt(s.deflection, g.deflection);
}

/* A static evaluator with fixed numbers, for con_describe's arithmetic. */
static gs_status fixed_static(void *ctx, const gs_params *p, double load, opt_static *s,
                              gs_error *err)
{
  (void)p, (void)load, (void)err;
  *s = *(const opt_static *)ctx;
  return GS_OK;
}

/* con_describe states each constraint in one convention: value and limit
 * in the unit named, margin 100 (limit - value) / limit for an upper limit
 * and 100 (value - limit) / limit for a lower one, active below 1 %; the
 * numbers here are worked by hand from the config's limits. */
Test(constraints_describe, margin_convention_and_active)
{
  gs_params p;
  cfg_defaults(&p);
  p.design.safety_factor = 1.5;
  p.design.dynamic_factor = 1.5;
  p.ges.allowable_stress = 800e6;
  p.design.k_min = 2.0e8;
  p.design.k_max = 0.0;
  p.ges.groove_gap = 1.0e-3;
  p.design.deflection_margin = 0.3;
  /* design stress 1.5 x 354 MPa = 531 MPa against 800 / 1.5 = 533.33 MPa:
   * margin 100 (533.333 - 531) / 533.333 = 0.4375 %, active */
  opt_static st = {.k_radial = 2.5e8, .deflection = 70e-6, .stress_max = 354e6};
  con_values c;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(con_evaluate(&p, 1400.0, fixed_static, &st, &c, &e), GS_OK, "%s", e.msg);
  con_desc d;
  cr_assert(con_describe(&p, 1400.0, &c, CON_STRESS, &d));
  cr_expect_str_eq(d.unit, "MPa");
  cr_expect_float_eq(d.value, 531.0, 1e-9);
  cr_expect_float_eq(d.limit, 800.0 / 1.5, 1e-9);
  cr_expect_float_eq(d.margin_pct, 100.0 * (800.0 / 1.5 - 531.0) / (800.0 / 1.5), 1e-9);
  cr_expect_float_eq(d.margin_pct, 0.4375, 1e-9);
  cr_expect(d.active && d.pass && d.upper);
  cr_expect_not_null(strstr(d.load_case, "F_r = 1400 N (largest envelope load)"), "%s", d.load_case);
  /* the margin is -100 g of the optimiser's normalisation */
  cr_expect_float_eq(d.margin_pct, -100.0 * c.g[CON_STRESS], 1e-9);
  /* deflection 70 um against 1.0 mm x 0.7 = 700 um: 90 %, not active */
  cr_assert(con_describe(&p, 1400.0, &c, CON_DEFLECTION, &d));
  cr_expect_float_eq(d.value, 70.0, 1e-9);
  cr_expect_float_eq(d.limit, 700.0, 1e-9);
  cr_expect_float_eq(d.margin_pct, 90.0, 1e-9);
  cr_expect(!d.active && d.pass);
  /* a lower limit: k 2.5e8 against k_min 2e8: +25 % */
  cr_assert(con_describe(&p, 1400.0, &c, CON_K_MIN, &d));
  cr_expect(!d.upper);
  cr_expect_float_eq(d.margin_pct, 25.0, 1e-9);
  cr_expect_not(con_describe(&p, 1400.0, &c, CON_K_MAX, &d), "k_max unset: not described");
  /* violated: stress 1.5 x 400 = 600 MPa > 533.33: margin -12.5 %, FAIL */
  st.stress_max = 400e6;
  cr_assert_eq(con_evaluate(&p, 1400.0, fixed_static, &st, &c, &e), GS_OK, "%s", e.msg);
  cr_assert(con_describe(&p, 1400.0, &c, CON_STRESS, &d));
  cr_expect_float_eq(d.margin_pct, -12.5, 1e-9);
  cr_expect(!d.pass && d.active);
}
