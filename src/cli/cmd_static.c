/* cmd_static.c - `gesopt static FILE [--fr N] [--speed RPM] [--support
 * rigid|ges] [--set key=value ...] [--json]`: the quasi-static equilibrium
 * of the bearing at one operating point (src/solve/qs.h).  Exit 1 when the
 * solution does not converge, with the reason; 2 for bad usage or input.
 * --fr and --speed are operating.radial_load_N and operating.speed_rpm set
 * through the config schema (cli_apply_option), so they meet the same
 * ranges and checks as the file. */
#include "base/units.h"
#include "cli/cli.h"
#include "physics/ring.h"
#include "solve/qs.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>

static const char usage_line[] =
    "gesopt static FILE [--fr NEWTON] [--speed RPM] [--support rigid|ges] "
    "[--set key=value ...] [--json] [--quiet]";

/* The outer raceway's radial displacement at each roller (m): the ring's
 * translation along e_r plus its flexure w at the roller's azimuth (the
 * ring model of the config's form: rigid has none), 0 on the rigid
 * support (the outer ring is fixed); NAN when the ring cannot be built. */
static void outer_raceway(const gs_params *p, const qs_result *r, double *u)
{
  ring_modes ring;
  gs_error e;
  const int have_ring = ring_init_model(p, &ring, &e) == GS_OK;
  for (int k = 0; k < p->bearing.roller_count; k++) {
    const double th = r->roller_theta[k];
    if (p->model.support != SUPPORT_GES) u[k] = 0.0;
    else if (!have_ring) u[k] = (double)NAN;
    else
      u[k] = r->outer_disp[0] * cos(th) + r->outer_disp[1] * sin(th) +
             ring_radial(&ring, r->modes_a, r->modes_b, th);
  }
}

static json_t *result_json(const gs_params *p, const qs_result *r)
{
  double ur[GS_MAX_ROLLERS];
  outer_raceway(p, r, ur);
  const double la = p->operating.load_angle;
  const double ey = cos(la), ez = sin(la);
  json_t *j = json_object();
  json_t *rollers = json_array();
  for (int k = 0; k < p->bearing.roller_count; k++) {
    double a = fmod(r->roller_theta[k], 2.0 * GS_PI);
    if (a < 0.0) a += 2.0 * GS_PI;
    json_t *e = json_pack("{s:f, s:f, s:f, s:f}", "azimuth_deg", a * 180.0 / GS_PI, "q_inner_N",
                          r->q_inner[k], "q_outer_N", r->q_outer[k], "radius_mm",
                          r->roller_r[k] * 1e3);
    json_object_set_new(e, "outer_raceway_displacement_um", cli_jnum(ur[k] * 1e6));
    json_array_append_new(rollers, e);
  }
  json_object_set_new(j, "support",
                      json_string(p->model.support == SUPPORT_GES ? "ges" : "rigid"));
  json_object_set_new(j, "radial_load_N", json_real(p->operating.radial_load));
  json_object_set_new(j, "speed_rpm", json_real(p->operating.speed * 30.0 / GS_PI));
  json_object_set_new(j, "converged", json_boolean(r->converged));
  json_object_set_new(j, "iterations", json_integer(r->iterations));
  json_object_set_new(j, "residual", json_real(r->residual));
  json_object_set_new(j, "inner_ring_displacement_um",
                      json_real(1e6 * (r->inner_disp[0] * ey + r->inner_disp[1] * ez)));
  json_object_set_new(j, "inner_ring_yz_um",
                      json_pack("[f, f]", 1e6 * r->inner_disp[0], 1e6 * r->inner_disp[1]));
  json_object_set_new(j, "outer_ring_yz_um",
                      json_pack("[f, f]", 1e6 * r->outer_disp[0], 1e6 * r->outer_disp[1]));
  json_object_set_new(j, "q_max_N", json_real(r->q_max));
  json_object_set_new(j, "loaded_rollers", json_integer(r->loaded));
  json_object_set_new(j, "p_max_MPa", json_real(r->p_max * 1e-6));
  json_object_set_new(j, "film_thickness_um", json_real(r->film_min * 1e6));
  json_object_set_new(j, "outer_ring_flexure_um", json_real(r->flexure_max * 1e6));
  json_object_set_new(j, "ges_deflection_um", json_real(r->ges_deflection * 1e6));
  json_object_set_new(j, "beam_stress_flexible_ring_MPa", json_real(r->beam_stress_max * 1e-6));
  json_object_set_new(j, "cage_speed_rpm", json_real(r->cage_speed * 30.0 / GS_PI));
  json_object_set_new(j, "f_vc_Hz", json_real(r->f_vc));
  json_object_set_new(j, "rollers", rollers);
  return j;
}

static void result_table(const gs_params *p, const qs_result *r)
{
  const double la = p->operating.load_angle;
  printf("quasi-static equilibrium: %s support, F_r = %.6g N, %.6g rpm\n",
         p->model.support == SUPPORT_GES ? "GES" : "rigid", p->operating.radial_load,
         p->operating.speed * 30.0 / GS_PI);
  printf("  converged               %s (%d iterations, residual %.3g of F_r)\n",
         r->converged ? "yes" : "NO", r->iterations, r->residual);
  printf("  inner ring displacement %10.4f um along the load\n",
         1e6 * (r->inner_disp[0] * cos(la) + r->inner_disp[1] * sin(la)));
  printf("  largest roller load     %10.3f N (%d rollers loaded)\n", r->q_max, r->loaded);
  printf("  largest Hertz pressure  %10.2f MPa\n", r->p_max * 1e-6);
  printf("  thinnest film (DH)      %10.4f um\n", r->film_min * 1e6);
  printf("  GES deflection          %10.4f um\n", r->ges_deflection * 1e6);
  printf("  outer ring flexure      %10.4f um (largest |w|)\n", r->flexure_max * 1e6);
  printf("  beam stress (flex. ring)%10.2f MPa (beam_stress_flexible_ring, docs/model.md)\n", r->beam_stress_max * 1e-6);
  printf("  cage speed (kinematic)  %10.2f rpm, f_vc = %.2f Hz\n", r->cage_speed * 30.0 / GS_PI,
         r->f_vc);
  double ur[GS_MAX_ROLLERS];
  outer_raceway(p, r, ur);
  printf("\n  roller  azimuth_deg   q_inner_N   q_outer_N  outer_race_um\n");
  for (int k = 0; k < p->bearing.roller_count; k++) {
    double a = fmod(r->roller_theta[k], 2.0 * GS_PI);
    if (a < 0.0) a += 2.0 * GS_PI;
    printf("  %6d  %11.2f  %10.3f  %10.3f  %13.4f\n", k, a * 180.0 / GS_PI, r->q_inner[k],
           r->q_outer[k], ur[k] * 1e6);
  }
  printf("  (outer_race: the outer raceway's radial displacement at the roller, translation plus "
         "flexure, outward +)\n");
}

int cmd_static(int argc, char **argv)
{
  static const struct option opts[] = {
    {"fr", required_argument, NULL, 'f'},
    {"speed", required_argument, NULL, 'n'},
    {"support", required_argument, NULL, 'S'},
    CLI_COMMON_LONGOPTS,
  };
  cli_common c = {0};
  double fr = 0.0, rpm = 0.0;
  const char *fr_arg = NULL, *speed_arg = NULL;
  int have_support = 0;
  support_kind support = SUPPORT_RIGID;
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "f:n:S:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'f':
      if (cli_parse_nonnegative("static", "--fr", optarg, &fr)) return 2;
      fr_arg = optarg;
      break;
    case 'n':
      if (cli_parse_positive("static", "--speed", optarg, &rpm)) return 2;
      speed_arg = optarg;
      break;
    case 'S':
      if (cli_parse_support("static", optarg, &support)) return 2;
      have_support = 1;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("static", usage_line, ch, argv, &c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("static", usage_line, argc, argv, &c)) return 2;
  gs_params p;
  int rc = cli_load("static", &c, &p);
  if (rc) return rc;
  if (fr_arg && cli_apply_option("static", &p, "--fr", "operating.radial_load_N", fr_arg)) return 2;
  if (speed_arg && cli_apply_option("static", &p, "--speed", "operating.speed_rpm", speed_arg))
    return 2;
  if (have_support) p.model.support = support;
  if ((fr_arg || speed_arg) && cli_check("static", &p)) return 2;
  /* a point whose equilibrium does not converge on the support asked for
   * is bad input, with the lowest load that solves (cli.h) */
  if ((rc = cli_check_start("static", &p, 0, p.model.support, 0, 0)) != 0) return rc;

  qs_result r;
  gs_error err;
  gs_error_clear(&err);
  const gs_status st = qs_solve(&p, &r, &err);
  if (st != GS_OK && st != GS_ESOLVER) return cli_report("static", &err);
  if (c.json) {
    if (cli_print_json(result_json(&p, &r))) return 1;
  } else {
    result_table(&p, &r);
  }
  if (st != GS_OK) return cli_report("static", &err);
  return 0;
}
