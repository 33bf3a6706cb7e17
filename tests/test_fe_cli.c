/* test_fe_cli.c - the FE reference and the raceway displacement through the
 * command line: `stiffness --fe` (the FE feels the rollers passing the
 * beams, the couplings with K = 12 harmonics do not; the post constraint
 * refuses a slot that does not fit), and `static --json`'s outer raceway
 * displacement at each roller against the hand projection of the ring's
 * translation. */
#include "helpers.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct fe_run {
  int status;
  char *out, *err;
  char dir[64];
} fe_run;

static void fe_exec(fe_run *r, const char *const *args)
{
  memset(r, 0, sizeof *r);
  snprintf(r->dir, sizeof r->dir, "/tmp/gs_fecli_XXXXXX");
  cr_assert_not_null(mkdtemp(r->dir));
  int timed_out = 0;
  r->status = helpers_wait(helpers_spawn(r->dir, args), 120.0, &timed_out);
  cr_assert_not(timed_out);
  char path[96];
  snprintf(path, sizeof path, "%s/stdout", r->dir);
  r->out = helpers_slurp(path, NULL);
  snprintf(path, sizeof path, "%s/stderr", r->dir);
  r->err = helpers_slurp(path, NULL);
  cr_assert(r->out && r->err);
}

static void fe_free(fe_run *r)
{
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", r->dir);
  cr_expect_eq(system(cmd), 0);
  free(r->out);
  free(r->err);
}

static double num(const json_t *o, const char *k)
{
  const json_t *v = json_object_get(o, k);
  cr_assert(json_is_number(v), "%s missing", k);
  return json_number_value(v);
}

Test(fe_cli, stiffness_fe_sees_the_beams_passing_that_the_couplings_do_not, .timeout = 150)
{
  fe_run r;
  fe_exec(&r, ARGS("stiffness", "configs/default.yaml", "--fe-levels", "1", "--json"));
  cr_assert_eq(r.status, 0, "%s", r.err);
  json_error_t je;
  json_t *j = json_loads(r.out, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  const json_t *fe = json_object_get(j, "fe");
  cr_assert_not_null(fe);
  /* the support an order of magnitude below the beam coupling's */
  const double k_fe = num(fe, "k_radial_N_per_m");
  const json_t *cp = json_object_get(fe, "couplings");
  const double k_beam = num(json_object_get(cp, "beam"), "k_radial_N_per_m");
  cr_assert_lt(k_fe, 0.1 * k_beam, "FE %g, beam %g", k_fe, k_beam);
  cr_assert_gt(k_fe, num(json_object_get(cp, "radial"), "k_radial_N_per_m"));
  /* the rollers: the FE's raceway moves as the beams pass (> 5 nm under
   * some loaded roller), no coupling's does (< 0.1 nm) */
  double fe_change = 0.0;
  const json_t *rl = json_object_get(fe, "rollers");
  cr_assert_eq(json_array_size(rl), 20);
  for (size_t i = 0; i < json_array_size(rl); i++) {
    const json_t *e = json_array_get(rl, i);
    if (num(e, "load_N") > 50.0) fe_change = fmax(fe_change, fabs(num(e, "change_um")));
  }
  cr_assert_gt(fe_change, 5e-3, "FE change %g um", fe_change);
  const char *names[3] = {"beam", "radial", "seed"};
  for (int c = 0; c < 3; c++) {
    const json_t *cr = json_object_get(json_object_get(cp, names[c]), "rollers");
    for (size_t i = 0; i < json_array_size(cr); i++)
      cr_assert_lt(fabs(num(json_array_get(cr, i), "change_um")), 1e-4, "%s roller %zu", names[c], i);
  }
  /* modes: the lowest supported k = 1..4 modes lie among the roller-pass
   * harmonics, 1.5 to 10 kHz */
  const json_t *modes = json_object_get(fe, "modes");
  int seen = 0;
  for (size_t i = 0; i < json_array_size(modes); i++) {
    const json_t *m = json_array_get(modes, i);
    const json_int_t k = json_integer_value(json_object_get(m, "k"));
    if (k >= 1 && k <= 4) {
      seen++;
      cr_assert_gt(num(m, "frequency_Hz"), 1.5e3);
      cr_assert_lt(num(m, "frequency_Hz"), 1e4);
    }
  }
  cr_assert_eq(seen, 4);
  cr_assert(json_is_null(json_object_get(json_object_get(fe, "mesh"), "change_percent")));
  json_decref(j);
  fe_free(&r);
}

Test(fe_cli, a_slot_that_does_not_fit_is_the_post_constraint, .timeout = 60)
{
  fe_run r;
  /* under the seed's beams the design is only infeasible (exit 0, the
   * post constraint failing); under the default fe coupling the support
   * cannot be meshed, and the design is refused as simulate and static
   * refuse it (exit 2) */
  fe_exec(&r, ARGS("stiffness", "configs/default.yaml", "--set", "ges.transition_angle_deg=1",
                   "--set", "ges.groove_gap_mm=1.0", "--set", "ges.coupling=seed"));
  cr_assert_eq(r.status, 0, "%s", r.err);
  cr_assert(strstr(r.out, "  post ") && strstr(r.out, "FAIL"), "%s", r.out);
  cr_assert(strstr(r.out, "INFEASIBLE"));
  fe_free(&r);
  fe_exec(&r, ARGS("stiffness", "configs/default.yaml", "--set", "ges.transition_angle_deg=1",
                   "--set", "ges.groove_gap_mm=1.0"));
  cr_assert_eq(r.status, 2, "%s", r.err);
  cr_assert(strstr(r.err, "post constraint"), "%s", r.err);
  fe_free(&r);
  fe_exec(&r, ARGS("stiffness", "configs/default.yaml", "--fe", "--set",
                   "ges.transition_angle_deg=1", "--set", "ges.groove_gap_mm=1.0"));
  cr_assert_eq(r.status, 2, "%s", r.err);
  cr_assert(strstr(r.err, "post constraint"), "%s", r.err);
  cr_assert_eq(r.out[0], '\0', "printed %s", r.out);
  fe_free(&r);
  fe_exec(&r, ARGS("stiffness", "configs/default.yaml", "--fe-levels", "3"));
  cr_assert_eq(r.status, 2);
  cr_assert(strstr(r.err, "--fe-levels"), "%s", r.err);
  fe_free(&r);
}

Test(fe_cli, static_outer_raceway_is_the_translation_on_a_rigid_ring, .timeout = 60)
{
  fe_run r;
  fe_exec(&r, ARGS("static", "configs/default.yaml", "--support", "ges", "--json", "--set",
                   "ring.flexure=rigid", "--set", "ges.coupling=beam"));
  cr_assert_eq(r.status, 0, "%s", r.err);
  json_t *j = json_loads(r.out, 0, NULL);
  cr_assert_not_null(j);
  const json_t *yz = json_object_get(j, "outer_ring_yz_um");
  const double y = json_number_value(json_array_get(yz, 0)), z = json_number_value(json_array_get(yz, 1));
  cr_assert_gt(y, 0.1);
  const json_t *rl = json_object_get(j, "rollers");
  for (size_t i = 0; i < json_array_size(rl); i++) {
    const json_t *e = json_array_get(rl, i);
    const double th = num(e, "azimuth_deg") * M_PI / 180.0;
    cr_assert_lt(fabs(num(e, "outer_raceway_displacement_um") - (y * cos(th) + z * sin(th))),
                 1e-6 * y, "roller %zu", i);
  }
  json_decref(j);
  fe_free(&r);
  /* on the rigid support the outer ring does not move */
  fe_exec(&r, ARGS("static", "configs/default.yaml", "--support", "rigid", "--json"));
  cr_assert_eq(r.status, 0, "%s", r.err);
  j = json_loads(r.out, 0, NULL);
  rl = json_object_get(j, "rollers");
  for (size_t i = 0; i < json_array_size(rl); i++)
    cr_assert_eq(num(json_array_get(rl, i), "outer_raceway_displacement_um"), 0.0);
  json_decref(j);
  fe_free(&r);
}

/* ges.coupling fe through simulate: steady under both ring forms, the
 * verdict and the reduced model's size in the JSON (K = n + Z/2 = 34
 * harmonics: 68 boundary coordinates; interior modes only under the modal
 * ring); and a slot that does not fit is refused by simulate and static
 * with exit 2, naming the post constraint, nothing on stdout. */
Test(fe_cli, simulate_under_fe_is_steady_and_names_its_reduced_model, .timeout = 300)
{
  const char *flex[2] = {"ring.flexure=quasi_static", "ring.flexure=modal"};
  for (int f = 0; f < 2; f++) {
    fe_run r;
    fe_exec(&r, ARGS("simulate", "configs/quick.yaml", "--support", "both", "--json", "--set",
                     "ges.coupling=fe", "--set", flex[f], "--set", "steady.max_revolutions=12"));
    cr_assert_eq(r.status, 0, "%s", r.err);
    json_t *j = json_loads(r.out, 0, NULL);
    cr_assert_not_null(j);
    const json_t *g = json_object_get(j, "ges");
    cr_expect(json_is_true(json_object_get(g, "steady")), "%s", flex[f]);
    cr_expect(isfinite(num(g, "acceleration_level_dB")));
    const json_t *v = json_object_get(j, "verdict");
    cr_expect(json_is_string(json_object_get(v, "kind")));
    const json_t *rm = json_object_get(json_object_get(g, "model_form"), "reduced_model");
    cr_assert(json_is_object(rm), "%s", flex[f]);
    cr_expect_eq(json_integer_value(json_object_get(rm, "boundary_coordinates")), 68);
    const json_int_t ni = json_integer_value(json_object_get(rm, "interior_modes"));
    if (f == 0) cr_expect_eq(ni, 0);
    else cr_expect_gt(ni, 0);
    cr_expect_eq(json_integer_value(json_object_get(rm, "size")), 68 + ni);
    /* the fixed-interface modes start above the level's band (25.6 kHz)
     * times nothing: the interior is what lies below 1.5 x the band top */
    cr_expect_gt(num(rm, "lowest_fixed_interface_Hz"), 1000.0);
    /* the FE's beam and post stress, not the analytic beam's */
    cr_expect_gt(num(g, "beam_stress_max_MPa"), 0.0);
    json_decref(j);
    fe_free(&r);
  }
  const char *cmds[2] = {"simulate", "static"};
  for (int c = 0; c < 2; c++) {
    fe_run r;
    fe_exec(&r, ARGS(cmds[c], "configs/quick.yaml", "--set", "ges.coupling=fe", "--set",
                     "ges.transition_angle_deg=1"));
    cr_expect_eq(r.status, 2, "%s: %s", cmds[c], r.err);
    cr_expect(strstr(r.err, "post constraint") != NULL, "%s", r.err);
    cr_expect_eq(r.out[0], '\0', "printed %s", r.out);
    fe_free(&r);
  }
}
