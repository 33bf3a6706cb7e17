/* cmd_sweep.c - `gesopt sweep FILE --vary KEY=LIST|FROM:TO:STEP [--vary ...]
 * [--support rigid|ges|both] [--out DIR] [--jobs N] [--set key=value ...]
 * [--json]`: one-factor or grid study of any config key (studies/study.h).
 *
 * Each grid point (cartesian product of every --vary, the last one fastest)
 * is the config with the values set (in the key's config unit), checked for
 * physical consistency (an invalid point is kept in the output, marked
 * invalid, and not simulated), and simulated on the chosen supports
 * (default both) through the evaluation store DIR/store*.sqlite (a second
 * run into the same DIR re-simulates nothing) and in parallel (--jobs
 * OpenMP threads, or MPI ranks under mpirun).  Writes DIR/config.json,
 * DIR/sweep.csv, DIR/sweep.json and DIR/report.html with its figures.
 * Exit 0 when the sweep completed (invalid or non-steady points are
 * results), 1 for a failed or interrupted run (run it again to resume), 2
 * for bad usage.  In the test build, GESOPT_TEST_OBJECTIVE=1 replaces the
 * simulator by the analytic test function of optim/testfn.h (cli_eval in
 * cli.h). */
#include "cli/cli.h"
#include "base/alloc.h"
#include "report/report.h"
#include "studies/study.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_line[] =
    "gesopt sweep FILE --vary KEY=V1,V2,..|FROM:TO:STEP [--vary ...] [--support rigid|ges|both] "
    "[--out DIR] [--jobs N] [--set key=value ...] [--json] [--quiet]";

int cmd_sweep(int argc, char **argv)
{
  static const struct option opts[] = {
    {"vary", required_argument, NULL, 'v'},
    {"support", required_argument, NULL, 'S'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    CLI_COMMON_LONGOPTS,
  };
  cli_common c;
  memset(&c, 0, sizeof c);
  const char *vary[STUDY_MAX_AXES];
  int nvary = 0, supports = STUDY_BOTH;
  long jobs = 1;
  const char *out_dir = "sweep";
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "v:S:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'v':
      if (nvary >= STUDY_MAX_AXES)
        return cli_usage_error("sweep", usage_line, "--vary: at most %d keys", STUDY_MAX_AXES);
      vary[nvary++] = optarg;
      break;
    case 'S':
      if (strcmp(optarg, "both") == 0) supports = STUDY_BOTH;
      else if (strcmp(optarg, "rigid") == 0) supports = STUDY_RIGID;
      else if (strcmp(optarg, "ges") == 0) supports = STUDY_GES;
      else return cli_usage_error("sweep", usage_line, "--support: expected rigid, ges or both, found '%s'", optarg);
      break;
    case 'o': out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("sweep", NULL, "--jobs", optarg, 1, 4096, &jobs)) return 2;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("sweep", usage_line, ch, argv, &c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("sweep", usage_line, argc, argv, &c)) return 2;
  if (nvary == 0) return cli_usage_error("sweep", usage_line, "expected at least one --vary KEY=VALUES");

  gs_error err;
  gs_error_clear(&err);
  study_axis *ax = gs_calloc((size_t)nvary, sizeof *ax);
  gs_params *p = gs_malloc(sizeof *p);
  study_sweep *sw = NULL;
  cli_study cs;
  memset(&cs, 0, sizeof cs);
  int rc = 0;
  if (!ax || !p) {
    fprintf(stderr, "gesopt sweep: out of memory\n");
    rc = 1;
    goto cleanup;
  }
  for (int i = 0; i < nvary && rc == 0; i++)
    if (study_parse_vary(vary[i], &ax[i], &err) != GS_OK) rc = cli_report("sweep", &err);
  if (rc) goto cleanup;
  if ((rc = cli_load("sweep", &c, p)) != 0) goto cleanup;

  cs.quiet = c.quiet;
  if ((rc = cli_study_begin("sweep", &cs, p, out_dir, (int)jobs, &argc, &argv)) != 0 || cs.worker)
    goto cleanup;

  gs_status st = study_sweep_run(p, ax, nvary, supports, &cs.s, &sw, &err);
  if (st != GS_OK && st != GS_EINTR) {
    rc = cli_report("sweep", &err);
    goto cleanup;
  }
  gs_error e2;
  gs_error_clear(&e2);
  if (study_sweep_write(sw, out_dir, &e2) != GS_OK || report_write(out_dir, &e2) != GS_OK) {
    rc = cli_report("sweep", &e2);
    goto cleanup;
  }
  int valid = 0, steady = 0, served = 0;
  for (int i = 0; i < sw->nrows; i++) {
    const study_row *r = &sw->row[i];
    valid += r->valid;
    steady += r->valid && r->status == GS_OK && r->r.steady;
    served += r->served;
  }
  if (c.json) {
    /* the results (sweep.json: axes, rows with their levels) and the
     * counters, as every command's --json gives its results */
    char path[4200];
    snprintf(path, sizeof path, "%s/sweep.json", out_dir);
    json_t *j = json_load_file(path, 0, NULL);
    if (!j) j = json_object();
    json_object_set_new(j, "out", json_string(out_dir));
    json_object_set_new(j, "points", json_integer(sw->npoints));
    json_object_set_new(j, "row_count", json_integer(sw->nrows));
    json_object_set_new(j, "valid", json_integer(valid));
    json_object_set_new(j, "steady", json_integer(steady));
    json_object_set_new(j, "served_from_store", json_integer(served));
    json_object_set_new(j, "interrupted", json_boolean(st == GS_EINTR));
    if (cli_print_json(j)) rc = 1;
  } else {
    printf("sweep: %ld grid points, %d rows: %d valid, %d steady, %d from the store\n"
           "wrote %s/sweep.csv, sweep.json, report.html\n",
           sw->npoints, sw->nrows, valid, steady, served, out_dir);
  }
  rc = cli_study_interrupted("sweep", st, out_dir, argc, argv, rc);

cleanup:
  cli_study_destroy(&cs);
  study_sweep_destroy(sw);
  gs_free(ax);
  gs_free(p);
  return rc;
}
