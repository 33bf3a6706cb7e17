/* cmd_envelope.c - `gesopt envelope FILE [--loads LIST] [--speeds LIST]
 * [--out DIR] [--jobs N] [--set key=value ...] [--json]`: the level of the
 * config's design over a load x speed grid on both supports and the
 * reduction map L_rigid - L_GES (optim/study.h).
 *
 * The grid is --loads (N) x --speeds (rpm), each a comma list or
 * FROM:TO:STEP, or else the distinct loads and speeds of the config's
 * envelope.  Simulations go through DIR/store*.sqlite and run in parallel.
 * Writes DIR/config.json, DIR/envelope.csv and DIR/report.html (heat maps).
 * Exit 0 when the map is complete, 1 failed or interrupted, 2 bad usage.
 * GESOPT_TEST_OBJECTIVE=1: analytic test evaluator (optim/testfn.h). */
#include "cli.h"
#include "par.h"
#include "report.h"
#include "sim.h"
#include "study.h"
#include "testfn.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char usage_line[] =
    "gesopt envelope FILE [--loads N1,N2,..|FROM:TO:STEP] [--speeds RPM1,..|FROM:TO:STEP] "
    "[--out DIR] [--jobs N] [--set key=value ...] [--json]";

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

int cmd_envelope(int argc, char **argv)
{
  static const struct option opts[] = {
    {"loads", required_argument, NULL, 'L'},
    {"speeds", required_argument, NULL, 'N'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    {"set", required_argument, NULL, 's'},
    {"json", no_argument, NULL, 'j'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
  };
  cli_common c;
  memset(&c, 0, sizeof c);
  double loads[STUDY_MAX_ENV_AXIS], speeds[STUDY_MAX_ENV_AXIS];
  int nl = 0, ns = 0, jobs = 1;
  const char *out_dir = "envelope";
  gs_error err;
  gs_error_clear(&err);
  int ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "L:N:o:J:s:jh", opts, NULL)) != -1) {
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
    case 'J': {
      char *end = NULL;
      errno = 0;
      long v = strtol(optarg, &end, 10);
      if (end == optarg || *end || errno || v < 1 || v > 4096)
        return cli_usage_error("envelope", usage_line, "--jobs: expected a whole number 1..4096, found '%s'", optarg);
      jobs = (int)v;
      break;
    }
    case 's':
      if (cli_add_set("envelope", &c, optarg)) return 2;
      break;
    case 'j': c.json = 1; break;
    case 'h': printf("usage: %s\n", usage_line); return 0;
    default:
      return cli_usage_error("envelope", usage_line, "unknown or incomplete option '%s'", argv[optind - 1]);
    }
  }
  if (optind != argc - 1) return cli_usage_error("envelope", usage_line, "expected one config FILE");
  c.file = argv[optind];

  gs_params *p = malloc(sizeof *p), *chk = malloc(sizeof *chk);
  study_envelope *e = NULL;
  int rc = 0, mpi_root = 0;
  if (!p || !chk) {
    fprintf(stderr, "gesopt envelope: out of memory\n");
    free(p);
    free(chk);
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
    rc = cli_report("envelope", &err);
    goto cleanup;
  }
  if (rank > 0) {
    gs_status ws = par_mpi_worker(p, s.point_fn, s.point_ctx, &stop_requested, &err);
    par_mpi_finalize();
    rc = ws == GS_OK ? 0 : cli_report("envelope", &err);
    goto cleanup;
  }
  mpi_root = size > 1;
  s.mpi_base = mpi_root ? p : NULL;
  /* --out is made usable before anything is simulated (cli.c) */
  if ((rc = cli_prepare_out("envelope", out_dir)) != 0) goto cleanup;
  if (study_write_config(p, out_dir, &err) != GS_OK) {
    rc = cli_report("envelope", &err);
    goto cleanup;
  }

  gs_status st = study_envelope_run(p, loads, nl, speeds, ns, &s, &e, &err);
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
  if (st == GS_EINTR) {
    /* SIGINT / SIGTERM: the answered points are in the store, the outputs
     * above hold them; re-running the same command resumes */
    cli_print_resume("envelope", out_dir, argc, argv);
    rc = 1;
  }
cleanup:
  if (mpi_root) {
    par_mpi_stop_workers();
    par_mpi_finalize();
  }
  study_envelope_free(e);
  free(p);
  free(chk);
  return rc;
}
