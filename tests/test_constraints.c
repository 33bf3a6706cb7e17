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

Test(constraints_static, flexible_ring_governs_stress_and_closing)
{
  gs_params p;
  cfg_defaults(&p);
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
