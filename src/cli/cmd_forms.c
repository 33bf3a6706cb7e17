/* cmd_forms.c - `gesopt forms FILE [--fr NEWTON] [--speed RPM] [--out DIR]
 * [--jobs N] [--set key=value ...] [--json]`: the model-form spread of the
 * config's design (studies/forms.h): its level at the operating point
 * under the eight model forms (ring.flexure modal | quasi_static x
 * ges.coupling beam | radial | seed) and on the rigid support.  Writes
 * DIR/forms.json and DIR/report.html (default DIR forms) and keeps the simulations in
 * DIR/store*.sqlite (a second run re-simulates nothing).  With
 * design.damping_break_even (default) it also searches each form's
 * break-even support damping (forms_spread_damping; DIR/damping).  Exit 0 when the
 * seven runs were answered (a run that is not steady is a result), 1 for a
 * failed or interrupted run, 2 for bad usage. */
#include "base/alloc.h"
#include "base/units.h"
#include "cli/cli.h"
#include "optim/verdict.h"
#include "studies/forms.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char usage_line[] =
    "gesopt forms FILE [--fr NEWTON] [--speed RPM] [--out DIR] [--jobs N] [--set key=value ...] "
    "[--json] [--quiet]";

typedef struct forms_args {
  cli_common c;
  const char *out_dir;
  long jobs;
  double fr, rpm; /* NAN: the config's operating point */
} forms_args;

/* 0: go on; otherwise the exit status. */
static int forms_parse(int argc, char **argv, forms_args *a)
{
  static const struct option opts[] = {
    {"fr", required_argument, NULL, 'F'},
    {"speed", required_argument, NULL, 'R'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    CLI_COMMON_LONGOPTS,
  };
  memset(a, 0, sizeof *a);
  a->out_dir = "forms";
  a->jobs = 1;
  a->fr = a->rpm = NAN;
  int ch, rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "F:R:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'F': {
      char *end = NULL;
      a->fr = strtod(optarg, &end);
      if (!end || *end || !(a->fr >= 0.0))
        return cli_usage_error("forms", usage_line, "--fr: expected a load >= 0 N, found '%s'",
                               optarg);
      break;
    }
    case 'R': {
      char *end = NULL;
      a->rpm = strtod(optarg, &end);
      if (!end || *end || !(a->rpm > 0.0))
        return cli_usage_error("forms", usage_line, "--speed: expected a speed > 0 r/min, found '%s'",
                               optarg);
      break;
    }
    case 'o': a->out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("forms", NULL, "--jobs", optarg, 1, 4096, &a->jobs)) return 2;
      break;
    default:
      rc = cli_common_option("forms", usage_line, ch, argv, &a->c);
      if (rc != CLI_GO) return rc;
    }
  }
  if (cli_take_file("forms", usage_line, argc, argv, &a->c)) return 2;
  return CLI_GO;
}

/* The break-even support damping table (studies/forms.h). */
static void forms_print_damping(const forms_spread *f, double scatter)
{
  printf("support damping ratio zeta over %.3g-%.3g (ges.damping_ratio = ring.damping_ratio; "
         "the config's: ges %.3g, ring %.3g), D = L_GES - L_rigid:\n", f->damping_low,
         f->damping_high, f->damping_ges, f->damping_ring);
  printf("  %-22s %13s %13s %11s  %s\n", "form", "D at low dB", "D at high dB", "break-even",
         "verdict");
  for (int i = 0; i < FORMS_COUNT; i++) {
    const forms_row *r = &f->row[i];
    const breakeven *b = &r->damping;
    char name[64], ze[32], ph[320];
    snprintf(name, sizeof name, "%s / %s", ring_flexure_name(r->flexure),
             ges_coupling_name(r->coupling));
    if (isfinite(b->zeta)) snprintf(ze, sizeof ze, "%.3g", b->zeta);
    else snprintf(ze, sizeof ze, "none");
    breakeven_phrase(b, scatter, ph, sizeof ph);
    printf("  %-22s %+13.2f %+13.2f %11s  %s\n", name, b->d_low, b->d_high, ze, ph);
  }
  printf("break-even search: %d extra runs at the operating point and the config's fidelity "
         "(%d simulated, %d served from the store; bisection in ln zeta to a bracket ratio of "
         "1 + %.3g)\n", f->damping_runs, f->damping_runs - f->damping_served, f->damping_served,
         f->damping_tolerance);
}

static void forms_print(const forms_spread *f, double scatter, const char *out_dir)
{
  printf("model-form spread at %.0f N, %.0f r/min (levels in dB re 9.81e-3 m/s^2; a "
         "difference within %.2f dB is no difference)\n", f->load_N, f->speed_rpm, scatter);
  if (f->rigid_steady) printf("  rigid support                %8.2f dB\n", f->rigid_dB);
  else printf("  rigid support                not steady\n");
  for (int i = 0; i < FORMS_COUNT; i++) {
    const forms_row *r = &f->row[i];
    char name[64];
    snprintf(name, sizeof name, "%s / %s%s%s", ring_flexure_name(r->flexure),
             ges_coupling_name(r->coupling), i == f->project_row ? " (default)" : "",
             i == f->default_row && i != f->project_row ? " (config)" : "");
    if (!r->steady) {
      printf("  %-36s not steady: %s\n", name, r->reason);
      continue;
    }
    printf("  %-36s %8.2f dB  %s", name, r->level_dB, r->v.words);
    char fails[600];
    if (r->con_done && con_fail_words(&f->base, f->max_load, &r->con, fails, sizeof fails))
      printf("; FAILS %s", fails);
    putchar('\n');
  }
  if (f->damping_searched) forms_print_damping(f, scatter);
  char words[2400];
  forms_spread_words(f, scatter, words, sizeof words);
  printf("FORMS: the %s form: %s\n", f->default_row >= 0 ? "config's" : "default", words);
  if (f->infeasible)
    printf("NOTE: under %d of %d forms a constraint fails (checked as the optimiser checks them, "
           "at %.6g N; the stress: dynamic factor x checked static beam stress against the "
           "allowable %.0f MPa / safety factor = %.1f MPa)\n", f->infeasible, FORMS_COUNT,
           f->max_load, f->allowable_stress * 1e-6, f->stress_limit * 1e-6);
  gs_params dflt;
  cfg_defaults(&dflt);
  printf("the default form is %s / %s by the rule of docs/validation.md section 2.5: of the "
         "forms that reproduce the seed's headline (the GES quieter than the rigid support at "
         "1000-2000 N and at 10-14 krpm, beyond the scatter), a form whose support matches its "
         "finite elements (ges.coupling fe) first, then the most of the seed's trends T1-T9, "
         "then the cheaper\n",
         ring_flexure_name(dflt.ring.flexure), ges_coupling_name(dflt.ges.coupling));
  printf("wrote %s/forms.json, %s/report.html\n", out_dir, out_dir);
}

/* forms --out DIR pairs no spread with another design's: a DIR that holds
 * a forms run (forms.json) of another design (its config.json's ges.*
 * design variables, compared on the design grid of 1e-4 of their unit)
 * is refused.  0, or 2 after printing. */
static int forms_same_design(const char *dir, const gs_params *p)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/forms.json", dir);
  if (access(path, F_OK) != 0) return 0;
  snprintf(path, sizeof path, "%s/config.json", dir);
  json_t *j = json_load_file(path, 0, NULL);
  const json_t *g = json_object_get(j, "ges");
  const double have[4] = {json_number_value(json_object_get(g, "arc_count")),
                          json_number_value(json_object_get(g, "beam_thickness_mm")),
                          json_number_value(json_object_get(g, "groove_gap_mm")),
                          json_number_value(json_object_get(g, "transition_angle_deg"))};
  const double want[4] = {(double)p->ges.arc_count, p->ges.beam_thickness * 1e3,
                          p->ges.groove_gap * 1e3, p->ges.transition_angle * 180.0 / GS_PI};
  int same = json_is_object(g);
  for (int i = 0; i < 4 && same; i++) same = llround(have[i] * 1e4) == llround(want[i] * 1e4);
  json_decref(j);
  if (same) return 0;
  fprintf(stderr,
          "gesopt forms: --out %s holds the model-form spread of another design (n = %.0f, "
          "H = %.4g mm, H' = %.4g mm, alpha = %.4g deg; this config: n = %d, H = %.4g mm, "
          "H' = %.4g mm, alpha = %.4g deg): name a fresh folder\n",
          dir, have[0], have[1], have[2], have[3], p->ges.arc_count, want[1], want[2], want[3]);
  return 2;
}

int cmd_forms(int argc, char **argv)
{
  forms_args a;
  int rc = forms_parse(argc, argv, &a);
  if (rc != CLI_GO) return rc;
  gs_error err;
  gs_error_clear(&err);
  gs_params *p = gs_malloc(sizeof *p);
  cli_study cs;
  memset(&cs, 0, sizeof cs);
  rc = 0;
  if (!p) {
    fprintf(stderr, "gesopt forms: out of memory\n");
    rc = 1;
    goto cleanup;
  }
  if ((rc = cli_load("forms", &a.c, p)) != 0) goto cleanup;
  if (!isnan(a.fr)) p->operating.radial_load = a.fr;
  if (!isnan(a.rpm)) p->operating.speed = a.rpm * GS_PI / 30.0;
  if ((rc = forms_same_design(a.out_dir, p)) != 0) goto cleanup;
  if ((rc = cli_study_begin("forms", &cs, p, a.out_dir, (int)a.jobs, &argc, &argv)) != 0 ||
      cs.worker)
    goto cleanup;
  forms_spread f;
  gs_status st = forms_spread_run(p, &cs.s, &f, &err);
  if (st != GS_OK) {
    rc = st == GS_EINTR ? cli_study_interrupted("forms", st, a.out_dir, argc, argv, 1)
                        : cli_report("forms", &err);
    goto cleanup;
  }
  if (p->design.damping_break_even) {
    st = forms_spread_damping(p, &cs.s, &f, &err);
    if (st != GS_OK) {
      rc = st == GS_EINTR ? cli_study_interrupted("forms", st, a.out_dir, argc, argv, 1)
                          : cli_report("forms", &err);
      goto cleanup;
    }
  }
  /* all or nothing (cli.h, staged outputs): an interrupted spread wrote
   * nothing above; a completed one replaces the folder's files at once */
  if (forms_spread_write(&f, cs.stage.dir, &err) != GS_OK) {
    rc = cli_report("forms", &err);
    goto cleanup;
  }
  if ((rc = cli_study_finish("forms", &cs, p, GS_OK, 1)) != 0) goto cleanup;
  if (a.c.json) rc = cli_print_json(forms_spread_json(&f)) ? 1 : 0;
  else
    forms_print(&f, f.scatter_dB, a.out_dir);

cleanup:
  cli_study_destroy(&cs);
  gs_free(p);
  return rc;
}
