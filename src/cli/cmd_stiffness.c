/* cmd_stiffness.c - `gesopt stiffness FILE [--set key=value ...] [--json]`:
 * the groove elastic support of a config at a glance (shared/MODEL.md
 * sections 8 and 9): one beam (radius, span, elastic centre, flexibilities,
 * chord/bisector and radial/tangential stiffness), the support of n beams on
 * a rigid ring (closed form against the summed matrix), the static
 * deflection, beam stress and travel margin at the operating load and at the
 * largest envelope load, the free and the beam-supported ring frequencies,
 * and the nominal roller pass frequency f_vc = Z f_c at the operating speed
 * (f_c = (f_i/2)(1 - D/d_m)), so the modes can be read against f_vc.
 *
 * Beam stress and deflection carry the names of docs/model.md ("Beam
 * stress and static deflection"): beam_stress_rigid_ring (n beams on a
 * rigid ring), beam_stress_flexible_ring (the bearing's quasi-static
 * equilibrium on the flexible ring, static's value), beam_stress_checked
 * (the larger, what the constraint checks, best.json's value),
 * design_stress = dynamic_factor x checked; deflection_rigid_ring and
 * static_deflection (checked: the larger of it and the flexible ring's
 * groove closing).  The constraints at the largest envelope load are
 * those of the optimiser (con_evaluate), each with PASS or FAIL.
 *
 * With a rotor section (rotor_params): the stiffness chain (bearing contact
 * stiffness in series with the GES) and the rotor's forward and backward
 * critical speeds at the operating point and at every envelope point, with
 * their separation margins (solve/rotor_chain.h; JSON: `rotor`).  --ross
 * FILE.toml writes the GES bearing as a ROSS BearingElement (works without
 * a rotor section too: it needs only the bearing and the GES).  The path is
 * claimed before anything is computed, as the --out options are: a new or
 * an existing plain file only, never the config being read, a device, a
 * FIFO or a folder, in a folder that exists and takes a file; anything
 * else is bad usage (exit 2, "--ross PATH: why").  The file is written
 * atomically (io/fileio.h): a failed run leaves PATH as it was. */
#include "base/units.h"
#include "physics/geometry.h"
#include "cli/cli.h"
#include "cli/stiffness_fe.h"
#include "cli/stiffness_harmonics.h"
#include "io/fileio.h"
#include "optim/constraints.h"
#include "physics/ges.h"
#include "physics/ring.h"
#include "physics/support.h"
#include "solve/rotor_chain.h"

#include <getopt.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static const char usage_line[] =
  "gesopt stiffness FILE [--set key=value ...] [--json] [--quiet] [--ross FILE.toml] [--fe] "
  "[--fe-levels 1|2]";

/* Everything the command reports, in SI. */
typedef struct stiffness_report {
  ges_beam beam;
  double K[2][2];          /* summed support matrix, N/m          */
  double k_closed;         /* (n/2)(k_x + k_y), N/m               */
  double k_summed;         /* trace(K)/2, N/m                     */
  double k_rel_diff;       /* largest |K - k_closed I| / k_closed */
  double load_op;          /* N                                   */
  ges_static op;
  opt_static op_chk;       /* checked values at load_op           */
  double load_max;         /* largest envelope load, N            */
  ges_static env;
  con_values con;          /* constraints at load_max             */
  ring_modes ring;
  double free_Hz[GS_MAX_MODES + 1]; /* index k                     */
  double supported_Hz[2 * GS_MAX_MODES];
  int nsupported;
  double f_c, f_vc;        /* Hz                                  */
  json_t *rotor;           /* rotor_chain_json, or NULL (no rotor) */
} stiffness_report;

static gs_status stiffness_compute(const gs_params *p, stiffness_report *s, gs_error *err)
{
  const ges_params *g = &p->ges;
  s->rotor = NULL;
  gs_status st = ges_beam_init(g, &s->beam, err);
  if (st != GS_OK) return st;
  ges_support_stiffness(g, &s->beam, s->K);
  /* of the chosen coupling (under fe the FE's: support.h) */
  if ((st = support_radial_stiffness(p, &s->k_closed, err)) != GS_OK) return st;
  if (support_is_fe(p)) {
    /* the FE's translation block with the flexure condensed is isotropic
     * for n >= 3: its summed matrix is k I */
    s->K[0][0] = s->K[1][1] = s->k_closed;
    s->K[0][1] = s->K[1][0] = 0.0;
  }
  s->k_summed = 0.5 * (s->K[0][0] + s->K[1][1]);
  s->k_rel_diff = fmax(fmax(fabs(s->K[0][0] - s->k_closed), fabs(s->K[1][1] - s->k_closed)),
                       fabs(s->K[0][1])) / s->k_closed;

  s->load_op = p->operating.radial_load;
  st = support_static_load(p, s->load_op, p->operating.load_angle, &s->op, err);
  if (st != GS_OK) return st;
  s->load_max = con_max_load(p); /* as the optimiser checks the constraints */
  st = support_static_load(p, s->load_max, p->operating.load_angle, &s->env, err);
  if (st != GS_OK) return st;
  st = opt_static_ges(NULL, p, s->load_op, &s->op_chk, err);
  if (st != GS_OK) return st;
  st = con_evaluate(p, s->load_max, opt_static_ges, NULL, &s->con, err);
  if (st != GS_OK) return st;

  st = ring_init_model(p, &s->ring, err);
  if (st != GS_OK) return st;
  for (int k = 0; k <= GS_MAX_MODES; k++) s->free_Hz[k] = s->ring.omega_free[k] / (2.0 * GS_PI);
  st = support_modes(p, g->coupling, s->supported_Hz, NULL, &s->nsupported, err);
  if (st != GS_OK) return st;

  const double f_i = p->operating.speed / (2.0 * GS_PI);
  s->f_c = geometry_cage_speed(&p->bearing, f_i);
  s->f_vc = p->bearing.roller_count * s->f_c;
  if (p->rotor.mass > 0.0) return rotor_chain_json(p, 1, &s->rotor, err);
  return GS_OK;
}

/* The stress and deflection of one load under their docs/model.md names. */
static void stress_json(json_t *o, double load, const ges_static *rr, const opt_static *chk,
                        const gs_params *p)
{
  json_object_set_new(o, "load_N", json_real(load));
  json_object_set_new(o, "deflection_rigid_ring_um", json_real(rr->deflection * 1e6));
  json_object_set_new(o, "beam_stress_rigid_ring_MPa", json_real(rr->stress_max * 1e-6));
  json_object_set_new(o, "travel_margin", json_real(rr->travel_margin));
  json_object_set_new(o, "closing_max_um", json_real(rr->closing_max * 1e6));
  if (!chk) return;
  json_object_set_new(o, "beam_stress_flexible_ring_MPa", json_real(chk->stress_flexible_ring * 1e-6));
  json_object_set_new(o, "beam_stress_checked_MPa", json_real(chk->stress_max * 1e-6));
  json_object_set_new(o, "design_stress_MPa",
                      json_real(chk->stress_max * p->design.dynamic_factor * 1e-6));
  json_object_set_new(o, "static_deflection_um", json_real(chk->deflection * 1e6));
}

static json_t *stiffness_json(const gs_params *p, const stiffness_report *s)
{
  const ges_beam *b = &s->beam;
  json_t *j = json_object();
  json_t *beam = json_object();
  json_object_set_new(beam, "radius_mm", json_real(b->R * 1e3));
  json_object_set_new(beam, "span_deg", json_real(b->phi * 180.0 / GS_PI));
  json_object_set_new(beam, "elastic_centre_mm", json_real(b->ys * 1e3));
  json_object_set_new(beam, "d11_per_N_m", json_real(b->d11));
  json_object_set_new(beam, "d22_m_per_N", json_real(b->d22));
  json_object_set_new(beam, "d33_m_per_N", json_real(b->d33));
  json_object_set_new(beam, "k_chord_N_per_m", json_real(b->k_chord));
  json_object_set_new(beam, "k_bisector_N_per_m", json_real(b->k_bisector));
  json_t *krt = json_array();
  for (int i = 0; i < 2; i++) {
    json_t *row = json_array();
    for (int k = 0; k < 2; k++) json_array_append_new(row, json_real(b->K_rt[i][k]));
    json_array_append_new(krt, row);
  }
  json_object_set_new(beam, "K_rt_N_per_m", krt);
  json_object_set_new(j, "beam", beam);

  json_object_set_new(j, "arc_count", json_integer(p->ges.arc_count));
  json_object_set_new(j, "coupling", json_string(ges_coupling_name(p->ges.coupling)));
  json_object_set_new(j, "flexure", json_string(ring_flexure_name(p->ring.flexure)));
  json_object_set_new(j, "k_radial_N_per_m", json_real(s->k_closed));
  json_object_set_new(j, "k_radial_summed_N_per_m", json_real(s->k_summed));
  json_object_set_new(j, "k_radial_rel_diff", json_real(s->k_rel_diff));
  json_object_set_new(j, "groove_gap_um", json_real(p->ges.groove_gap * 1e6));
  stress_json(j, s->load_op, &s->op, &s->op_chk, p);
  json_t *env = json_object();
  stress_json(env, s->load_max, &s->env, &s->con.st, p);
  json_t *cons = json_object();
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc d;
    if (!con_describe(p, s->load_max, &s->con, i, &d)) continue;
    json_t *q = json_object();
    json_object_set_new(q, "requirement", json_string(d.requirement));
    json_object_set_new(q, "value", json_real(d.value));
    json_object_set_new(q, "limit", json_real(d.limit));
    json_object_set_new(q, "unit", json_string(d.unit));
    json_object_set_new(q, "limit_kind", json_string(d.upper ? "upper" : "lower"));
    json_object_set_new(q, "load_case", json_string(d.load_case));
    json_object_set_new(q, "pass", json_boolean(d.pass));
    json_object_set_new(q, "margin_percent", json_real(d.margin_pct));
    json_object_set_new(q, "active", json_boolean(d.active));
    json_object_set_new(q, "g", json_real(s->con.g[i]));
    json_object_set_new(cons, con_name(i), q);
  }
  json_object_set_new(env, "constraints", cons);
  json_object_set_new(env, "feasible", json_boolean(s->con.feasible));
  json_object_set_new(j, "at_max_envelope_load", env);
  json_object_set_new(j, "allowable_stress_MPa", json_real(p->ges.allowable_stress * 1e-6));
  json_object_set_new(j, "stress_limit_MPa",
                      json_real(p->ges.allowable_stress / p->design.safety_factor * 1e-6));

  json_t *ring = json_object();
  json_object_set_new(ring, "modes", json_integer(s->ring.K));
  json_object_set_new(ring, "mean_radius_mm", json_real(s->ring.Rm * 1e3));
  json_object_set_new(ring, "thickness_mm", json_real(s->ring.h * 1e3));
  json_object_set_new(ring, "mass_kg", json_real(s->ring.mass));
  json_object_set_new(j, "ring", ring);
  json_t *fr = json_array();
  for (int k = 2; k <= s->ring.K; k++) json_array_append_new(fr, json_real(s->free_Hz[k]));
  json_object_set_new(j, "ring_free_modes_Hz", fr);
  json_t *fs = json_array();
  for (int i = 0; i < s->nsupported; i++) json_array_append_new(fs, json_real(s->supported_Hz[i]));
  json_object_set_new(j, "ring_supported_modes_Hz", fs);
  json_object_set_new(j, "f_c_Hz", json_real(s->f_c));
  json_object_set_new(j, "f_vc_Hz", json_real(s->f_vc));
  if (s->rotor) json_object_set(j, "rotor", s->rotor);
  return j;
}

/* "a, b, c r/min" of a JSON list of numbers, or "none" */
static void print_rpm_list(const json_t *a)
{
  size_t i, n = json_array_size(a);
  if (n == 0) fputs(" none", stdout);
  for (i = 0; i < n; i++)
    printf("%s %.0f", i ? "," : "", json_real_value(json_array_get(a, i)));
  if (n) fputs(" r/min", stdout);
}

static double jnum(const json_t *o, const char *k)
{
  const json_t *v = json_object_get(o, k);
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

/* The rotor part of the text output (the figures of rotor_chain_json). */
static void rotor_print(const json_t *r)
{
  printf("rotor: m = %.4g kg, I_d = %.4g, I_p = %.4g kg m^2, GES at %+.4g m, other support at "
         "%+.4g m (%.4g N/m, %.4g N s/m)\n", jnum(r, "mass_kg"), jnum(r, "transverse_inertia_kg_m2"),
         jnum(r, "polar_inertia_kg_m2"), jnum(r, "ges_position_m"), jnum(r, "other_position_m"),
         jnum(r, "other_stiffness_N_per_m"), jnum(r, "other_damping_N_s_per_m"));
  printf("  GES k_radial %.4e N/m, damping %.4g N s/m; at the operating point bearing %.4e N/m, "
         "in series %.4e N/m\n", jnum(r, "ges_stiffness_N_per_m"), jnum(r, "ges_damping_N_s_per_m"),
         jnum(r, "bearing_stiffness_N_per_m"), jnum(r, "ges_support_stiffness_N_per_m"));
  fputs("  forward critical speeds ", stdout);
  print_rpm_list(json_object_get(r, "critical_speeds_rpm"));
  fputs("\n  backward critical speeds", stdout);
  print_rpm_list(json_object_get(r, "backward_critical_speeds_rpm"));
  fputs("\n", stdout);
  printf("  %-9s %9s %12s %12s  %-26s %s\n", "load N", "speed rpm", "k_b N/m", "series N/m",
         "forward critical r/min", "margin");
  const json_t *pts = json_object_get(r, "envelope");
  for (size_t i = 0; i < json_array_size(pts); i++) {
    const json_t *q = json_array_get(pts, i);
    printf("  %-9.1f %9.0f %12.4e %12.4e ", jnum(q, "radial_load_N"), jnum(q, "speed_rpm"),
           jnum(q, "bearing_stiffness_N_per_m"), jnum(q, "ges_support_stiffness_N_per_m"));
    char b[64] = "";
    const json_t *c = json_object_get(q, "critical_speeds_rpm");
    size_t len = 0;
    for (size_t k = 0; k < json_array_size(c) && len < sizeof b; k++)
      len += (size_t)snprintf(b + len, sizeof b - len, "%s%.0f", k ? ", " : "",
                              json_real_value(json_array_get(c, k)));
    const double m = jnum(q, "margin_pct");
    if (isfinite(m)) printf(" %-26s %.1f %%\n", len ? b : "none", m);
    else printf(" %-26s none\n", len ? b : "none");
  }
  const double req = jnum(r, "required_margin_pct"), worst = jnum(r, "envelope_min_margin_pct");
  if (req > 0.0)
    printf("  required separation margin %.1f %% (design.critical_speed_margin_pct): %s\n", req,
           !(worst < req) ? "met" : "NOT MET");
}

static void stiffness_print(const gs_params *p, const stiffness_report *s)
{
  const ges_beam *b = &s->beam;
  printf("GES: n = %d, H = %.3f mm, H' = %.3f mm, alpha = %.3f deg, b = %.2f mm\n",
         p->ges.arc_count, p->ges.beam_thickness * 1e3, p->ges.groove_gap * 1e3,
         p->ges.transition_angle * 180.0 / GS_PI, p->ges.width * 1e3);
  printf("beam\n");
  printf("  radius                 %12.4f mm\n", b->R * 1e3);
  printf("  span                   %12.4f deg\n", b->phi * 180.0 / GS_PI);
  printf("  elastic centre         %12.4f mm\n", b->ys * 1e3);
  printf("  d11 d22 d33            %12.4e 1/(N m) %.4e m/N %.4e m/N\n", b->d11, b->d22, b->d33);
  printf("  k_chord k_bisector     %12.4e %.4e N/m\n", b->k_chord, b->k_bisector);
  printf("  K_rt                   [%.4e %.4e; %.4e %.4e] N/m\n", b->K_rt[0][0], b->K_rt[0][1],
         b->K_rt[1][0], b->K_rt[1][1]);
  printf("support (rigid ring)\n");
  printf("  k_radial closed form   %12.4e N/m\n", s->k_closed);
  printf("  k_radial summed        %12.4e N/m (rel. diff %.1e)\n", s->k_summed, s->k_rel_diff);
  printf("  %-22s %10s %10s %10s %10s %10s %10s\n", "load", "defl_rr um", "defl um",
         "sig_rr MPa", "sig_fr MPa", "sig_chk MPa", "design MPa");
  const struct { const char *name; double load; const ges_static *rr; const opt_static *chk; } rows[2] = {
    {"operating", s->load_op, &s->op, &s->op_chk}, {"envelope max", s->load_max, &s->env, &s->con.st}};
  for (int i = 0; i < 2; i++)
    printf("  %-12s %7.1f N %10.3f %10.3f %10.2f %10.2f %10.2f %10.2f\n", rows[i].name, rows[i].load,
           rows[i].rr->deflection * 1e6, rows[i].chk->deflection * 1e6, rows[i].rr->stress_max * 1e-6,
           rows[i].chk->stress_flexible_ring * 1e-6, rows[i].chk->stress_max * 1e-6,
           rows[i].chk->stress_max * p->design.dynamic_factor * 1e-6);
  printf("  (rr: n beams on a rigid ring; fr: the bearing on the flexible ring at %.0f r/min;\n"
         "   chk: the larger, as the optimiser checks; design = dynamic factor %.2f x chk;\n"
         "   docs/model.md, \"Beam stress and static deflection\")\n",
         p->operating.speed * 60.0 / (2.0 * GS_PI), p->design.dynamic_factor);
  printf("constraints at the largest envelope load, %.1f N (margin = 100 (limit - value) / limit "
         "%%, value above a lower limit likewise; negative when violated)\n", s->load_max);
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc d;
    if (!con_describe(p, s->load_max, &s->con, i, &d)) continue;
    printf("  %-12s %12.4g %-3s %s %-10.4g margin %+8.2f %%  %s%s  (%s)\n", d.name, d.value,
           d.unit, d.upper ? "<=" : ">=", d.limit, d.margin_pct, d.pass ? "pass" : "FAIL",
           d.active ? ", active" : "", d.load_case);
  }
  if (p->ges.allowable_stress > 0.0)
    printf("  stress limit           %12.1f MPa (allowable %.1f MPa / safety factor %.2f)\n",
           p->ges.allowable_stress / p->design.safety_factor * 1e-6, p->ges.allowable_stress * 1e-6,
           p->design.safety_factor);
  printf("  design %s\n", s->con.feasible ? "feasible" : "INFEASIBLE (FAIL above)");
  printf("outer ring: R_m = %.3f mm, h = %.3f mm, mass = %.4f kg, K = %d\n", s->ring.Rm * 1e3,
         s->ring.h * 1e3, s->ring.mass, s->ring.K);
  printf("  free modes (Hz)       ");
  for (int k = 2; k <= s->ring.K && k <= 8; k++) printf(" k%d %.0f", k, s->free_Hz[k]);
  printf("%s\n", s->ring.K > 8 ? " ..." : "");
  printf("  on the beams (Hz)     ");
  for (int i = 0; i < s->nsupported && i < 10; i++) printf(" %.0f", s->supported_Hz[i]);
  printf("%s\n", s->nsupported > 10 ? " ..." : "");
  printf("f_c = %.2f Hz, f_vc = Z f_c = %.1f Hz at %.0f r/min\n", s->f_c, s->f_vc,
         p->operating.speed * 60.0 / (2.0 * GS_PI));
}

/* Claim --ross PATH before any work: refused (2, "--ross PATH: why") when
 * it is empty, is the config FILE itself (the same file, by device and
 * inode, under whatever name), or cannot take an atomic write (the
 * temporary is created here: a missing or read-only folder, a folder, a
 * device, a FIFO); *out holds the open writer.  Out of memory: 1. */
static int ross_claim(const char *ross, const char *config, fileio_atomic **out)
{
  *out = NULL;
  if (!*ross) {
    fprintf(stderr, "gesopt stiffness: --ross: expected a file name, found ''\n");
    return 2;
  }
  struct stat sr, sc;
  if (stat(ross, &sr) == 0 && stat(config, &sc) == 0 && sr.st_dev == sc.st_dev &&
      sr.st_ino == sc.st_ino) {
    fprintf(stderr,
            "gesopt stiffness: --ross %s: is the config being read (%s); name another file\n",
            ross, config);
    return 2;
  }
  gs_error err;
  gs_error_clear(&err);
  *out = fileio_open(ross, &err);
  if (*out) return 0;
  if (err.code == GS_ENOMEM) return cli_report("stiffness", &err);
  /* fileio's message starts with "PATH: " already */
  const char *why = err.msg;
  size_t n = strlen(ross);
  if (strncmp(why, ross, n) == 0 && strncmp(why + n, ": ", 2) == 0) why += n + 2;
  fprintf(stderr, "gesopt stiffness: --ross %s: %s\n", ross, why);
  return 2;
}

int cmd_stiffness(int argc, char **argv)
{
  static const struct option opts[] = {
    {"ross", required_argument, NULL, 'r'},
    {"fe", no_argument, NULL, 'F'},
    {"fe-levels", required_argument, NULL, 'L'},
    CLI_COMMON_LONGOPTS,
  };
  cli_common c = {0};
  const char *ross = NULL;
  int ch, rc, fe = 0, fe_levels = 2;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "r:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    if (ch == 'r') {
      ross = optarg;
      continue;
    }
    if (ch == 'F') {
      fe = 1;
      continue;
    }
    if (ch == 'L') {
      if (strcmp(optarg, "1") != 0 && strcmp(optarg, "2") != 0)
        return cli_usage_error("stiffness", usage_line,
                               "--fe-levels: expected 1 (the product's mesh) or 2 (and the "
                               "convergence check), got '%.*s%s'", GS_CLIP(optarg));
      fe = 1;
      fe_levels = optarg[0] - '0';
      continue;
    }
    if ((rc = cli_common_option("stiffness", usage_line, ch, argv, &c)) != CLI_GO) return rc;
  }
  if (cli_take_file("stiffness", usage_line, argc, argv, &c)) return 2;
  gs_params p;
  if ((rc = cli_load("stiffness", &c, &p)) != 0) return rc;
  /* the GES's static deflection and stress are taken at the operating
   * load and the envelope's: a point whose equilibrium does not converge
   * is bad input, with the lowest load that solves (exit 2) */
  if ((rc = cli_check_start("stiffness", &p, 1, SUPPORT_GES, 0, 0)) != 0) return rc;
  fileio_atomic *toml = NULL;
  /* ROSS's n: the shaft node of the GES bearing, which only the user's
   * rotor model knows (refused before any work, rather than a guessed 0) */
  if (ross && p.rotor.mass > 0.0 && p.rotor.ges_node < 0) {
    fprintf(stderr, "gesopt stiffness: --ross %s: rotor.ges_node is not set: give the shaft node "
                    "of the GES bearing in your ROSS rotor model (--set rotor.ges_node=N), the "
                    "BearingElement's n\n", ross);
    return 2;
  }
  if (ross && (rc = ross_claim(ross, c.file, &toml)) != 0) return rc;

  stiffness_report s;
  gs_error err;
  gs_error_clear(&err);
  if (stiffness_compute(&p, &s, &err) != GS_OK) {
    json_decref(s.rotor);
    fileio_abort(toml);
    return cli_report("stiffness", &err);
  }
  json_t *fej = NULL;
  if (fe && stiffness_fe_compute(&p, fe_levels, &fej, &err) != GS_OK) {
    json_decref(s.rotor);
    fileio_abort(toml);
    return cli_report("stiffness", &err);
  }
  harmonics *hm = NULL; /* the resonances against k f_vc (solve/harmonics.h) */
  if (harmonics_compute(&p, &hm, &err) != GS_OK) {
    json_decref(s.rotor);
    json_decref(fej);
    fileio_abort(toml);
    return cli_report("stiffness", &err);
  }
  if (toml) {
    /* the commit frees the writer in every case, the abort after a failed
     * computation */
    gs_status ws = rotor_chain_ross_write(&p, fileio_file(toml), &err);
    if (ws == GS_OK) ws = fileio_commit(toml, &err);
    else fileio_abort(toml);
    if (ws != GS_OK) {
      json_decref(s.rotor);
      json_decref(fej);
      harmonics_destroy(hm);
      return cli_report("stiffness", &err);
    }
  }
  if (c.json) {
    json_t *j = stiffness_json(&p, &s);
    if (!j || stiffness_harmonics_json(j, hm) != 0) {
      json_decref(j);
      json_decref(fej);
      fprintf(stderr, "gesopt stiffness: out of memory\n");
      rc = 1;
    } else {
      if (fej) json_object_set_new(j, "fe", fej);
      rc = cli_print_json(j);
    }
    json_decref(s.rotor);
    harmonics_destroy(hm);
    return rc;
  }
  stiffness_print(&p, &s);
  stiffness_harmonics_print(hm);
  harmonics_destroy(hm);
  if (s.rotor) rotor_print(s.rotor);
  if (fej) stiffness_fe_print(fej);
  json_decref(fej);
  if (ross) printf("ROSS bearing element written to %s\n", ross);
  json_decref(s.rotor);
  return fflush(stdout) == 0 ? 0 : 1;
}
