/* cmd_sweep.c - `gesopt sweep FILE --vary KEY=LIST|FROM:TO:STEP [--vary ...]
 * [--support rigid|ges|both] [--out DIR] [--jobs N] [--set key=value ...]
 * [--json]`: one-factor or grid study of any config key (optim/study.h).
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
 * for bad usage.  GESOPT_TEST_OBJECTIVE=1 replaces the simulator by the
 * analytic test function of optim/testfn.h (for tests). */
#include "cli.h"
#include "par.h"
#include "report.h"
#include "sim.h"
#include "study.h"
#include "testfn.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char usage_line[] =
    "gesopt sweep FILE --vary KEY=V1,V2,..|FROM:TO:STEP [--vary ...] [--support rigid|ges|both] "
    "[--out DIR] [--jobs N] [--set key=value ...] [--json]";

/* The one mutable file-scope object: what a signal handler can reach. */
static volatile int stop_requested;

static void on_signal(int sig)
{
  (void)sig;
  stop_requested = 1;
}

static void print_progress(void *ctx, const study_progress *p)
{
  (void)ctx;
  fprintf(stderr, "\r%s: %d/%d answered (%d from the store, %d simulated, %d not steady)  %.1f s   ",
          p->phase, p->done, p->total, p->served, p->simulated, p->failed, p->elapsed_s);
  if (p->done == p->total) fputc('\n', stderr);
}

static int parse_jobs(const char *arg, int *jobs)
{
  char *end = NULL;
  errno = 0;
  long v = strtol(arg, &end, 10);
  if (end == arg || *end || errno || v < 1 || v > 4096) {
    fprintf(stderr, "gesopt sweep: --jobs: expected a whole number 1..4096, found '%s'\n", arg);
    return 2;
  }
  *jobs = (int)v;
  return 0;
}

int cmd_sweep(int argc, char **argv)
{
  static const struct option opts[] = {
    {"vary", required_argument, NULL, 'v'},
    {"support", required_argument, NULL, 'S'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    {"set", required_argument, NULL, 's'},
    {"json", no_argument, NULL, 'j'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
  };
  cli_common c;
  memset(&c, 0, sizeof c);
  const char *vary[STUDY_MAX_AXES];
  int nvary = 0, supports = STUDY_BOTH, jobs = 1;
  const char *out_dir = "sweep";
  int ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "v:S:o:J:s:jh", opts, NULL)) != -1) {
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
      if (parse_jobs(optarg, &jobs)) return 2;
      break;
    case 's':
      if (cli_add_set("sweep", &c, optarg)) return 2;
      break;
    case 'j': c.json = 1; break;
    case 'h': printf("usage: %s\n", usage_line); return 0;
    default:
      return cli_usage_error("sweep", usage_line, "unknown or incomplete option '%s'", argv[optind - 1]);
    }
  }
  if (optind != argc - 1) return cli_usage_error("sweep", usage_line, "expected one config FILE");
  if (nvary == 0) return cli_usage_error("sweep", usage_line, "expected at least one --vary KEY=VALUES");
  c.file = argv[optind];

  gs_error err;
  gs_error_clear(&err);
  study_axis *ax = calloc((size_t)nvary, sizeof *ax);
  gs_params *p = malloc(sizeof *p);
  study_sweep *sw = NULL;
  int rc = 0, mpi_root = 0;
  if (!ax || !p) {
    fprintf(stderr, "gesopt sweep: out of memory\n");
    rc = 1;
    goto cleanup;
  }
  for (int i = 0; i < nvary && rc == 0; i++)
    if (study_parse_vary(vary[i], &ax[i], &err) != GS_OK) rc = cli_report("sweep", &err);
  if (rc) goto cleanup;
  if ((rc = cli_load("sweep", &c, p)) != 0) goto cleanup;

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  sim_options so;
  memset(&so, 0, sizeof so);
  so.cancel = &stop_requested;
  opt_test_ctx tc;
  memset(&tc, 0, sizeof tc);
  const char *test = getenv("GESOPT_TEST_OBJECTIVE");
  int use_test = test && strcmp(test, "1") == 0;
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = use_test ? opt_test_point : opt_point_sim;
  s.point_ctx = use_test ? (void *)&tc : (void *)&so;
  s.out_dir = out_dir;
  s.jobs = jobs;
  s.cancel = &stop_requested;
  s.progress = isatty(STDERR_FILENO) ? print_progress : NULL;

  /* under mpirun: ranks >= 1 evaluate what rank 0 sends and write nothing */
  int rank = 0, size = 1;
  if (par_mpi_init(&argc, &argv, &rank, &size, &err) != GS_OK) {
    rc = cli_report("sweep", &err);
    goto cleanup;
  }
  if (rank > 0) {
    gs_status ws = par_mpi_worker(p, s.point_fn, s.point_ctx, &stop_requested, &err);
    par_mpi_finalize();
    rc = ws == GS_OK ? 0 : cli_report("sweep", &err);
    goto cleanup;
  }
  mpi_root = size > 1;
  s.mpi_base = mpi_root ? p : NULL;
  /* --out is made usable before anything is simulated (cli.c) */
  if ((rc = cli_prepare_out("sweep", out_dir)) != 0) goto cleanup;
  if (study_write_config(p, out_dir, &err) != GS_OK) {
    rc = cli_report("sweep", &err);
    goto cleanup;
  }

  gs_status st = study_sweep_run(p, ax, nvary, supports, &s, &sw, &err);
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
    json_t *j = json_object();
    json_object_set_new(j, "out", json_string(out_dir));
    json_object_set_new(j, "points", json_integer(sw->npoints));
    json_object_set_new(j, "rows", json_integer(sw->nrows));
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
  if (st == GS_EINTR) {
    /* SIGINT / SIGTERM: the answered points are in the store, the outputs
     * above hold them; re-running the same command resumes */
    cli_print_resume("sweep", out_dir, argc, argv);
    rc = 1;
  }

cleanup:
  if (mpi_root) {
    par_mpi_stop_workers();
    par_mpi_finalize();
  }
  study_sweep_free(sw);
  free(ax);
  free(p);
  return rc;
}
