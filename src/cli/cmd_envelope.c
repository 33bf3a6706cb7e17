/* cmd_envelope.c - `gesopt envelope FILE [--loads LIST] [--speeds LIST]
 * [--out DIR] [--jobs N] [--set key=value ...] [--json]`: the level of the
 * config's design over a load x speed grid on both supports and the
 * reduction map L_rigid - L_GES (studies/study.h).
 *
 * The grid is --loads (N) x --speeds (rpm), each a comma list or
 * FROM:TO:STEP, or else the distinct loads and speeds of the config's
 * envelope.  Simulations go through DIR/store*.sqlite and run in parallel.
 * Writes DIR/config.json, DIR/envelope.csv and DIR/report.html (heat maps).
 * Exit 0 when the map is complete, 1 failed or interrupted, 2 bad usage.
 * Test build: GESOPT_TEST_OBJECTIVE=1 runs the analytic test evaluator
 * (optim/testfn.h; cli_eval in cli.h). */
#include "cli/cli.h"
#include "base/alloc.h"
#include "report/report.h"
#include "studies/study.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_line[] =
    "gesopt envelope FILE [--loads N1,N2,..|FROM:TO:STEP] [--speeds RPM1,..|FROM:TO:STEP] "
    "[--out DIR] [--jobs N] [--set key=value ...] [--json] [--quiet]";

int cmd_envelope(int argc, char **argv)
{
  static const struct option opts[] = {
    {"loads", required_argument, NULL, 'L'},
    {"speeds", required_argument, NULL, 'N'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    CLI_COMMON_LONGOPTS,
  };
  cli_common c;
  memset(&c, 0, sizeof c);
  double loads[STUDY_MAX_ENV_AXIS], speeds[STUDY_MAX_ENV_AXIS];
  int nl = 0, ns = 0;
  long jobs = 1;
  const char *out_dir = "envelope";
  gs_error err;
  gs_error_clear(&err);
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "L:N:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'L':
      if (study_parse_numbers("--loads", optarg, loads, STUDY_MAX_ENV_AXIS, &nl, &err) != GS_OK)
        return cli_report("envelope", &err);
      break;
    case 'N':
      if (study_parse_numbers("--speeds", optarg, speeds, STUDY_MAX_ENV_AXIS, &ns, &err) != GS_OK)
        return cli_report("envelope", &err);
      break;
    case 'o': out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("envelope", usage_line, "--jobs", optarg, 1, 4096, &jobs)) return 2;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("envelope", usage_line, ch, argv, &c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("envelope", usage_line, argc, argv, &c)) return 2;

  gs_params *p = gs_malloc(sizeof *p), *chk = gs_malloc(sizeof *chk);
  study_envelope *e = NULL;
  cli_study cs;
  memset(&cs, 0, sizeof cs);
  int rc = 0;
  if (!p || !chk) {
    fprintf(stderr, "gesopt envelope: out of memory\n");
    gs_free(p);
    gs_free(chk);
    return 1;
  }
  if ((rc = cli_load("envelope", &c, p)) != 0) goto cleanup;
  /* --loads / --speeds are operating.radial_load_N / speed_rpm values: the
   * same ranges and checks as in the config (bad input, exit 2) */
  for (int i = 0; i < nl && rc == 0; i++) {
    char v[64];
    snprintf(v, sizeof v, "%.17g", loads[i]);
    *chk = *p;
    rc = cli_apply_option("envelope", chk, "--loads", "operating.radial_load_N", v);
    if (rc == 0) rc = cli_check("envelope", chk);
  }
  for (int i = 0; i < ns && rc == 0; i++) {
    char v[64];
    snprintf(v, sizeof v, "%.17g", speeds[i]);
    *chk = *p;
    rc = cli_apply_option("envelope", chk, "--speeds", "operating.speed_rpm", v);
    if (rc == 0) rc = cli_check("envelope", chk);
  }
  if (rc) goto cleanup;
  for (int i = 0; i < ns; i++) speeds[i] *= M_PI / 30.0; /* rpm -> rad/s */
  cs.quiet = c.quiet;
  if ((rc = cli_study_begin("envelope", &cs, p, out_dir, (int)jobs, &argc, &argv)) != 0 || cs.worker)
    goto cleanup;

  gs_status st = study_envelope_run(p, loads, nl, speeds, ns, &cs.s, &e, &err);
  if (st != GS_OK && st != GS_EINTR) {
    rc = cli_report("envelope", &err);
    goto cleanup;
  }
  gs_error e2;
  gs_error_clear(&e2);
  if (study_envelope_write(e, out_dir, &e2) != GS_OK || report_write(out_dir, &e2) != GS_OK) {
    rc = cli_report("envelope", &e2);
    goto cleanup;
  }
  int n = e->nl * e->ns, both = 0;
  double sum = 0.0;
  json_t *pts = c.json ? json_array() : NULL;
  for (int k = 0; k < n; k++) {
    const study_req *r = &e->req[0][k], *g = &e->req[1][k];
    int ok_r = r->done && r->status == GS_OK && r->r.steady;
    int ok_g = g->done && g->status == GS_OK && g->r.steady;
    if (ok_r && ok_g) {
      both++;
      sum += r->r.level_dB - g->r.level_dB;
    }
    if (pts) {
      json_t *q = json_object();
      json_object_set_new(q, "radial_load_N", json_real(e->load[k / e->ns]));
      json_object_set_new(q, "speed_rpm", json_real(e->speed[k % e->ns] * 30.0 / M_PI));
      json_object_set_new(q, "rigid_level_dB", ok_r ? json_real(r->r.level_dB) : json_null());
      json_object_set_new(q, "ges_level_dB", ok_g ? json_real(g->r.level_dB) : json_null());
      json_object_set_new(q, "reduction_dB", ok_r && ok_g ? json_real(r->r.level_dB - g->r.level_dB) : json_null());
      json_array_append_new(pts, q);
    }
  }
  if (c.json) {
    json_t *j = json_object();
    json_object_set_new(j, "out", json_string(out_dir));
    json_object_set_new(j, "loads", json_integer(e->nl));
    json_object_set_new(j, "speeds", json_integer(e->ns));
    json_object_set_new(j, "mean_reduction_dB", both ? json_real(sum / both) : json_null());
    json_object_set_new(j, "interrupted", json_boolean(st == GS_EINTR));
    json_object_set_new(j, "points", pts);
    if (cli_print_json(j)) rc = 1;
  } else {
    printf("envelope: %d loads x %d speeds, %d points steady on both supports", e->nl, e->ns, both);
    if (both) printf(", mean reduction %.2f dB", sum / both);
    printf("\nwrote %s/envelope.csv, report.html\n", out_dir);
  }
  rc = cli_study_interrupted("envelope", st, out_dir, argc, argv, rc);
cleanup:
  cli_study_destroy(&cs);
  study_envelope_destroy(e);
  gs_free(p);
  gs_free(chk);
  return rc;
}
