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
 * DIR/sweep.csv, DIR/sweep.json and DIR/report.html with its figures, all
 * or nothing (cli.h, staged outputs): an interrupted sweep replaces no file
 * of a completed one.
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
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_line[] =
    "gesopt sweep FILE --vary KEY=V1,V2,..|FROM:TO:STEP [--vary ...] [--support rigid|ges|both] "
    "[--out DIR] [--jobs N] [--set key=value ...] [--json] [--quiet]";

/* The options of one sweep (sweep_parse). */
typedef struct sweep_req {
  cli_common c;                     /* FILE, --set, --json, --quiet         */
  const char *vary[STUDY_MAX_AXES]; /* --vary KEY=VALUES, as given          */
  int nvary;                        /* how many --vary                      */
  int supports;                     /* STUDY_BOTH, STUDY_RIGID or STUDY_GES */
  long jobs;                        /* --jobs                               */
  const char *out_dir;              /* --out (default "sweep")              */
} sweep_req;

/* What sweep_run made and holds; released by sweep_done.  cs lives here,
 * in cmd_sweep's frame (cli_study: s points into ev). */
typedef struct sweep_out {
  study_axis *ax;  /* the parsed --vary axes (nvary)                  */
  gs_params *p;    /* the loaded config                                */
  cli_study cs;    /* the study set-up (cli_study_begin)               */
  study_sweep *sw; /* the sweep's rows                                 */
  gs_status st;    /* study_sweep_run: GS_OK or GS_EINTR               */
} sweep_out;

/* Options into *q; CLI_GO to go on, else the exit status (0 after --help,
 * 2 for bad usage). */
static int sweep_parse(int argc, char **argv, sweep_req *q)
{
  static const struct option opts[] = {
    {"vary", required_argument, NULL, 'v'},
    {"support", required_argument, NULL, 'S'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    CLI_COMMON_LONGOPTS,
  };
  memset(q, 0, sizeof *q);
  q->supports = STUDY_BOTH;
  q->jobs = 1;
  q->out_dir = "sweep";
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "v:S:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'v':
      if (q->nvary >= STUDY_MAX_AXES)
        return cli_usage_error("sweep", usage_line, "--vary: at most %d keys", STUDY_MAX_AXES);
      q->vary[q->nvary++] = optarg;
      break;
    case 'S':
      if (strcmp(optarg, "both") == 0) q->supports = STUDY_BOTH;
      else if (strcmp(optarg, "rigid") == 0) q->supports = STUDY_RIGID;
      else if (strcmp(optarg, "ges") == 0) q->supports = STUDY_GES;
      else return cli_usage_error("sweep", usage_line, "--support: expected rigid, ges or both, found '%.*s%s'", GS_CLIP(optarg));
      break;
    case 'o': q->out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("sweep", NULL, "--jobs", optarg, 1, 4096, &q->jobs)) return 2;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("sweep", usage_line, ch, argv, &q->c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("sweep", usage_line, argc, argv, &q->c)) return 2;
  if (q->nvary == 0) return cli_usage_error("sweep", usage_line, "expected at least one --vary KEY=VALUES");
  return CLI_GO;
}

/* The axes, the config, the study set-up, the sweep and its outputs
 * (DIR/sweep.csv, sweep.json, report.html) into *o (zeroed by the caller).
 * 0 or the exit status after printing; on an MPI rank >= 1 it returns 0
 * with o->cs.worker set and nothing to print. */
static int sweep_run(const sweep_req *q, int *argc, char ***argv, sweep_out *o)
{
  gs_error err;
  gs_error_clear(&err);
  o->ax = gs_calloc((size_t)q->nvary, sizeof *o->ax);
  o->p = gs_malloc(sizeof *o->p);
  int rc = 0;
  if (!o->ax || !o->p) {
    fprintf(stderr, "gesopt sweep: out of memory\n");
    return 1;
  }
  for (int i = 0; i < q->nvary && rc == 0; i++)
    if (study_parse_vary(q->vary[i], &o->ax[i], &err) != GS_OK) rc = cli_report("sweep", &err);
  if (rc) return rc;
  if (study_check_axes(o->ax, q->nvary, &err) != GS_OK) return cli_report("sweep", &err);
  if ((rc = cli_load("sweep", &q->c, o->p)) != 0) return rc;
  /* a bad value is bad usage: told before the run folder is made */
  if (study_sweep_check(o->p, o->ax, q->nvary, &err) != GS_OK) return cli_report("sweep", &err);

  o->cs.quiet = q->c.quiet;
  if ((rc = cli_study_begin("sweep", &o->cs, o->p, q->out_dir, (int)q->jobs, argc, argv)) != 0 ||
      o->cs.worker)
    return rc;

  o->st = study_sweep_run(o->p, o->ax, q->nvary, q->supports, &o->cs.s, &o->sw, &err);
  if (o->st != GS_OK && o->st != GS_EINTR) return cli_report("sweep", &err);
  /* all or nothing (cli.h, staged outputs): an interrupted sweep replaces
   * no file of a completed one */
  gs_error e2;
  gs_error_clear(&e2);
  if (study_sweep_write(o->sw, o->cs.stage.dir, &e2) != GS_OK) return cli_report("sweep", &e2);
  return cli_study_finish("sweep", &o->cs, o->p, o->st, 1);
}

/* The table of levels on the terminal: one line per grid point, the
 * varied values, the level on each support, D = L_GES - L_rigid, the
 * design's constraints (smallest margin) and the verdict's words. */
static void sweep_table(const study_sweep *sw)
{
  int w[STUDY_MAX_AXES];
  for (int a = 0; a < sw->naxes; a++) {
    size_t n = strlen(sw->axis[a].key);
    w[a] = n > 8 ? (int)n : 8;
  }
  printf("\n");
  for (int a = 0; a < sw->naxes; a++) printf("%-*s ", w[a], sw->axis[a].key);
  printf("%9s %9s %8s  %-24s %s\n", "rigid dB", "GES dB", "D dB", "constraints (least margin)",
         "verdict");
  for (long k = 0; k < sw->npoints; k++) {
    const study_row *rig = NULL, *ges = NULL;
    for (int i = 0; i < sw->nrows; i++)
      if (sw->row[i].point == k) {
        if (sw->row[i].support == SUPPORT_RIGID) rig = &sw->row[i];
        else ges = &sw->row[i];
      }
    const study_row *any = ges ? ges : rig;
    if (!any) continue;
    for (int a = 0; a < sw->naxes; a++) printf("%-*s ", w[a], sw->axis[a].value[any->idx[a]]);
    double L[2] = {(double)NAN, (double)NAN};
    const study_row *r2[2] = {rig, ges};
    for (int j = 0; j < 2; j++)
      if (r2[j] && r2[j]->valid && r2[j]->status == GS_OK && r2[j]->r.steady) L[j] = r2[j]->r.level_dB;
    char c[64] = "-";
    if (ges && ges->con_checked)
      snprintf(c, sizeof c, "%s %s %+.1f %%", ges->feasible ? "pass," : "FAIL,", ges->min_margin_con,
               ges->min_margin_pct);
    printf("%9.2f %9.2f %+8.2f  %-24s %s\n", L[0], L[1], L[1] - L[0], c,
           !any->valid ? any->reason : (ges && rig) ? ges->v.words : "");
  }
  printf("(levels dB re 9.81e-3 m/s^2; D = L_GES - L_rigid, negative: the GES is quieter; nan: "
         "not steady or not simulated)\n");
}

/* The counters (and with --json the results of DIR/sweep.json) on stdout;
 * 0 or 1 when the JSON cannot be printed. */
static int sweep_print(const sweep_req *q, const sweep_out *o)
{
  const study_sweep *sw = o->sw;
  int valid = 0, steady = 0, served = 0;
  for (int i = 0; i < sw->nrows; i++) {
    const study_row *r = &sw->row[i];
    valid += r->valid;
    steady += r->valid && r->status == GS_OK && r->r.steady;
    served += r->served;
  }
  if (!q->c.json) {
    sweep_table(sw);
    printf("sweep: %ld grid points, %d rows: %d valid, %d steady, %d from the store\n",
           sw->npoints, sw->nrows, valid, steady, served);
    cli_study_wrote("sweep", &o->cs, "sweep.csv, sweep.json, report.html");
    return 0;
  }
  /* the results (this run's sweep.json: axes, rows with their levels) and
   * the counters, as every command's --json gives its results */
  char path[4300];
  snprintf(path, sizeof path, "%s/sweep.json", cli_stage_results(&o->cs.stage));
  json_t *j = json_load_file(path, 0, NULL);
  if (!j) j = json_object();
  json_object_set_new(j, "out", json_string(q->out_dir));
  json_object_set_new(j, "points", json_integer(sw->npoints));
  json_object_set_new(j, "row_count", json_integer(sw->nrows));
  json_object_set_new(j, "valid", json_integer(valid));
  json_object_set_new(j, "steady", json_integer(steady));
  json_object_set_new(j, "served_from_store", json_integer(served));
  json_object_set_new(j, "interrupted", json_boolean(o->st == GS_EINTR));
  return cli_print_json(j);
}

int cmd_sweep(int argc, char **argv)
{
  sweep_req q;
  int rc = sweep_parse(argc, argv, &q);
  if (rc != CLI_GO) return rc;
  sweep_out o;
  memset(&o, 0, sizeof o);
  rc = sweep_run(&q, &argc, &argv, &o);
  if (rc == 0 && !o.cs.worker) {
    rc = sweep_print(&q, &o);
    rc = cli_study_interrupted("sweep", o.st, q.out_dir, argc, argv, rc);
  }
  cli_study_destroy(&o.cs);
  study_sweep_destroy(o.sw);
  gs_free(o.ax);
  gs_free(o.p);
  return rc;
}
