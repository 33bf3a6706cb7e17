/*
 * test_regression.c - pinned answers, in the manner of the SUNDIALS
 * examples' stored outputs: the acceleration level of the coarse reference
 * point must stay where it was when it was pinned.
 *
 * These values pin a regression; they are not a validation: they are the
 * program's own earlier output, and only say that the level has not moved.
 * The level is checked against independent answers in tests/test_level.c
 * (the spring-mass response to an unbalance, Parseval sums, determinism).
 *
 * The point: cfg_defaults() (the default bearing and support,
 * shared/MODEL.md section 14), 10000 rpm, F_r = 1000 N, at the coarse settings
 * of tests/test_sim.c (6 slices, rtol 1e-4, 25.6 kHz, 1 measured
 * revolution, steady after 2 windows within 15 %, at most 20 revolutions).
 *
 * How the stored levels were produced: this test's two runs, once, on the
 * code of issue 13's layout redesign (whose results are bit-identical to
 * the code before it), built by `make` (gcc 12.2, -O3 -march=native
 * -ffp-contract=off, x86-64); the levels printed with %.10g (GES
 * 74.69694035 dB, rigid 74.23712884 dB) and stored rounded to 4 decimals.
 * Re-pinned after issue 14's reliability fixes, which move every
 * trajectory on purpose (CVODE's first step from one cage revolution
 * instead of the unused revolution cap; designs on one decimal grid): GES
 * 74.86366365 dB, rigid 73.88681444 dB.
 * The default form became the seed's own (quasi_static / seed, model
 * revision 3): the GES pin is now that form's level (68.35903479 dB,
 * pinned on this code), and the ring-dynamics extension (modal / beam)
 * keeps its earlier pin in its own test.  Re-pinned after the quasi-static
 * ring's condensation became cheaper (model revision 4: tangent predictor,
 * kept factor, the rhs reusing the solve's loads), which moves that form's
 * trajectory in the last bits: 68.35903479 -> 68.17181577 dB at these
 * coarse settings; the 30-run ensemble at the default fidelity keeps the
 * level (docs/performance.md); modal / beam and rigid are bit-identical.
 * Re-pinned at model revision 5 (issue 39: the slice law's a^(1/9) by
 * contact_root9, the roller windage's laminar branch in closed form),
 * which moves every form's trajectory: default form 68.17181577 ->
 * 68.47617451 dB, modal / beam 74.86366365 -> 74.35791504 dB, rigid
 * 73.88681444 -> 73.60649514 dB at these coarse settings (single runs of
 * a chaotic level: the 30-run ensembles at the default fidelity keep the
 * levels, docs/performance.md).
 * The default form became quasi_static / fe (model revision 6, the rule
 * of docs/validation.md section 2.5a: a form whose support matches its
 * finite elements first): the quasi_static / seed pin keeps its own test
 * (68.47617451 dB, the analytic path unchanged, ges.coupling seed set
 * here), and the default form's is pinned on this code (69.01982366 dB).
 * Re-pinned at model revision 7 (the quasi-static ring's Newton systems
 * through K_ff's block inverse and the rollers' capacitance, qs_ring.c:
 * other rounding, the same equations), which moves the quasi-static
 * forms' trajectories: default form 69.01982366 -> 69.45086921 dB,
 * quasi_static / seed 68.47617451 -> 68.24305653 dB (its dense J, the
 * residual over K_ff's entries and the interleaved dot products) at these coarse
 * settings (single runs; the 30-run ensembles at the default fidelity
 * keep the levels, docs/performance.md); modal / beam and rigid are
 * bit-identical.
 * These pin a regression; they
 * are not a validation of the level (tests/test_level.c, test_validation.c
 * and the analytic checks are).
 * The run is deterministic, so a drift beyond the tolerance (0.05 dB) is a
 * change of the model, the solver or their floating-point order: one made
 * on purpose re-pins the values here and says why.
 */
#include "base/units.h"
#include "io/config.h"
#include "solve/sim.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#define REG_TOL_DB 0.05

/* The coarse point under cfg_defaults() with the ring flexure and the
 * coupling given. */
static sim_result coarse_reference_form(support_kind s, ring_flexure flexure, ges_coupling coupling)
{
  gs_params p;
  cfg_defaults(&p);
  p.ring.flexure = flexure;
  p.ges.coupling = coupling;
  p.model.support = s;
  p.model.slices = 6;
  p.operating.speed = 10000.0 * GS_RPM;
  p.operating.radial_load = 1000.0;
  p.solver.rtol = 1e-4;
  p.steady.sample_rate = 25600.0;
  p.steady.measure_revolutions = 1.0;
  p.steady.max_revolutions = 20.0;
  p.steady.windows = 2;
  p.steady.tolerance = 0.15;
  sim_result r;
  gs_error e;
  gs_error_clear(&e);
  sim_options o;
  memset(&o, 0, sizeof o);
  cr_assert_eq(sim_run(&p, &o, &r, &e), GS_OK, "sim_run: %s", e.msg);
  cr_assert(r.steady, "not steady: %s", r.reason);
  return r;
}

Test(regression, coarse_reference_point_ges_level, .timeout = 300)
{
  /* dB: the default form, quasi_static / fe; pins a regression, not a validation */
  const double stored = 69.4509;
  gs_params d;
  cfg_defaults(&d);
  cr_assert(d.ring.flexure == RING_QUASI_STATIC && d.ges.coupling == GES_COUPLING_FE);
  sim_result r = coarse_reference_form(SUPPORT_GES, RING_QUASI_STATIC, GES_COUPLING_FE);
  cr_expect_lt(fabs(r.level_dB - stored), REG_TOL_DB, "GES level %.10g dB, stored %.4f dB",
               r.level_dB, stored);
}

Test(regression, coarse_reference_point_ges_level_quasi_static_seed, .timeout = 300)
{
  /* dB: the seed's own form, quasi_static / seed; pins a regression, not a validation */
  const double stored = 68.2431;
  sim_result r = coarse_reference_form(SUPPORT_GES, RING_QUASI_STATIC, GES_COUPLING_SEED);
  cr_expect_lt(fabs(r.level_dB - stored), REG_TOL_DB, "GES level %.10g dB, stored %.4f dB",
               r.level_dB, stored);
}

Test(regression, coarse_reference_point_ges_level_modal_beam, .timeout = 300)
{
  /* dB: the ring-dynamics extension, modal / beam; pins a regression, not a validation */
  const double stored = 74.3579;
  sim_result r = coarse_reference_form(SUPPORT_GES, RING_MODAL, GES_COUPLING_BEAM);
  cr_expect_lt(fabs(r.level_dB - stored), REG_TOL_DB, "GES level %.10g dB, stored %.4f dB",
               r.level_dB, stored);
}

Test(regression, coarse_reference_point_rigid_level, .timeout = 300)
{
  const double stored = 73.6065; /* dB: pins a regression, not a validation */
  sim_result r = coarse_reference_form(SUPPORT_RIGID, RING_QUASI_STATIC, GES_COUPLING_FE);
  cr_expect_lt(fabs(r.level_dB - stored), REG_TOL_DB, "rigid level %.10g dB, stored %.4f dB",
               r.level_dB, stored);
}
