/* cmd_robust.c - `gesopt robust FILE [--samples N] [--seed S]
 * [--dist normal|uniform] [--method morris|fd|none] [--trajectories R]
 * [--out DIR] [--jobs N] [--set key=value ...] [--json]`: manufacturing
 * tolerance study of the config's design and sensitivity ranking of the
 * four design variables (optim/study.h).
 *
 * Tolerances design.tol_H_mm, tol_Hp_mm, tol_alpha_deg are one standard
 * deviation of a normal distribution (--dist normal, the default) or the
 * half-range of a uniform one (--dist uniform).  N samples (default
 * design.robust_samples) of (H, H', alpha) come from a Latin hypercube
 * seeded with S (default design.seed); n is exact.  Each sample is
 * simulated over the envelope; the objective (design.objective) and each
 * point's level are summarised (mean, std, min, max, 5/50/95 %).
 * Sensitivity (--method): Morris elementary effects over the design box
 * (R trajectories, default 4, 4-level grid, seeded with S: (R x 5) designs)
 * or central differences at the design with steps n 2 arcs, H 0.05 mm,
 * H' 0.2 mm, alpha 0.5 deg (9 designs), or none.  Everything goes through
 * DIR/store*.sqlite.  Writes DIR/config.json, robust.csv,
 * robust_stats.csv, sensitivity.csv, report.html.  Exit 0 / 1 / 2.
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
    "gesopt robust FILE [--samples N] [--seed S] [--dist normal|uniform] "
    "[--method morris|fd|none] [--trajectories R] [--out DIR] [--jobs N] "
    "[--set key=value ...] [--json]";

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

static int parse_count(const char *option, const char *arg, long lo, long hi, long *v)
{
  char *end = NULL;
  errno = 0;
  long x = strtol(arg, &end, 10);
  if (end == arg || *end || errno || x < lo || x > hi) {
    fprintf(stderr, "gesopt robust: %s: expected a whole number %ld..%ld, found '%s'\n", option, lo,
            hi, arg);
    return 2;
  }
  *v = x;
  return 0;
}

static json_t *jnum(double v)
{
  return isfinite(v) ? json_real(v) : json_null();
}

static json_t *stats_json(const study_stats *s)
{
  json_t *o = json_object();
  json_object_set_new(o, "count", json_integer(s->count));
  json_object_set_new(o, "mean_dB", jnum(s->mean));
  json_object_set_new(o, "std_dB", jnum(s->std));
  json_object_set_new(o, "min_dB", jnum(s->min));
  json_object_set_new(o, "max_dB", jnum(s->max));
  json_object_set_new(o, "p05_dB", jnum(s->p05));
  json_object_set_new(o, "p50_dB", jnum(s->p50));
  json_object_set_new(o, "p95_dB", jnum(s->p95));
  return o;
}

int cmd_robust(int argc, char **argv)
{
  static const struct option opts[] = {
    {"samples", required_argument, NULL, 'n'},
    {"seed", required_argument, NULL, 'r'},
    {"dist", required_argument, NULL, 'd'},
    {"method", required_argument, NULL, 'm'},
    {"trajectories", required_argument, NULL, 't'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    {"set", required_argument, NULL, 's'},
    {"json", no_argument, NULL, 'j'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
  };
  static const char *const var_names[OPT_NVAR] = {"n", "H", "H'", "alpha"};
  cli_common c;
  memset(&c, 0, sizeof c);
  long samples = -1, seed = -1, traj = 4, jobs = 1;
  study_dist dist = STUDY_NORMAL;
  int method = 0; /* 0 morris, 1 fd, 2 none */
  const char *out_dir = "robust";
  int ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "n:r:d:m:t:o:J:s:jh", opts, NULL)) != -1) {
    switch (ch) {
    case 'n':
      if (parse_count("--samples", optarg, 1, 4096, &samples)) return 2;
      break;
    case 'r':
      if (parse_count("--seed", optarg, 0, 2147483647L, &seed)) return 2;
      break;
    case 'd':
      if (strcmp(optarg, "normal") == 0) dist = STUDY_NORMAL;
      else if (strcmp(optarg, "uniform") == 0) dist = STUDY_UNIFORM;
      else return cli_usage_error("robust", usage_line, "--dist: expected normal or uniform, found '%s'", optarg);
      break;
    case 'm':
      if (strcmp(optarg, "morris") == 0) method = 0;
      else if (strcmp(optarg, "fd") == 0) method = 1;
      else if (strcmp(optarg, "none") == 0) method = 2;
      else return cli_usage_error("robust", usage_line, "--method: expected morris, fd or none, found '%s'", optarg);
      break;
    case 't':
      if (parse_count("--trajectories", optarg, 1, 200, &traj)) return 2;
      break;
    case 'o': out_dir = optarg; break;
    case 'J':
      if (parse_count("--jobs", optarg, 1, 4096, &jobs)) return 2;
      break;
    case 's':
      if (cli_add_set("robust", &c, optarg)) return 2;
      break;
    case 'j': c.json = 1; break;
    case 'h': printf("usage: %s\n", usage_line); return 0;
    default:
      return cli_usage_error("robust", usage_line, "unknown or incomplete option '%s'", argv[optind - 1]);
    }
  }
  if (optind != argc - 1) return cli_usage_error("robust", usage_line, "expected one config FILE");
  c.file = argv[optind];

  gs_error err;
  gs_error_clear(&err);
  gs_params *p = malloc(sizeof *p);
  study_robust *rb = NULL;
  int rc = 0, mpi_root = 0;
  if (!p) {
    fprintf(stderr, "gesopt robust: out of memory\n");
    return 1;
  }
  if ((rc = cli_load("robust", &c, p)) != 0) goto cleanup;
  if (samples < 0) samples = p->design.robust_samples;
  if (seed < 0) seed = (long)p->design.seed;
  if (samples < 1) {
    rc = cli_usage_error("robust", usage_line, "--samples: design.robust_samples is %ld; give --samples N >= 1", samples);
    goto cleanup;
  }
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
  s.jobs = (int)jobs;
  s.cancel = &stop_requested;
  s.progress = isatty(STDERR_FILENO) ? print_progress : NULL;

  /* under mpirun: ranks >= 1 evaluate what rank 0 sends and write nothing */
  int rank = 0, size = 1;
  if (par_mpi_init(&argc, &argv, &rank, &size, &err) != GS_OK) {
    rc = cli_report("robust", &err);
    goto cleanup;
  }
  if (rank > 0) {
    gs_status ws = par_mpi_worker(p, s.point_fn, s.point_ctx, &stop_requested, &err);
    par_mpi_finalize();
    rc = ws == GS_OK ? 0 : cli_report("robust", &err);
    goto cleanup;
  }
  mpi_root = size > 1;
  s.mpi_base = mpi_root ? p : NULL;
  /* --out is made usable before anything is simulated (cli.c) */
  if ((rc = cli_prepare_out("robust", out_dir)) != 0) goto cleanup;
  if (study_write_config(p, out_dir, &err) != GS_OK) {
    rc = cli_report("robust", &err);
    goto cleanup;
  }

  gs_status st = study_robust_run(p, (int)samples, (uint64_t)seed, dist, &s, &rb, &err);
  if (st != GS_OK && st != GS_EINTR) {
    rc = cli_report("robust", &err);
    goto cleanup;
  }
  gs_error e2;
  gs_error_clear(&e2);
  if (study_robust_write(rb, out_dir, &e2) != GS_OK) {
    rc = cli_report("robust", &e2);
    goto cleanup;
  }
  study_sens sens;
  memset(&sens, 0, sizeof sens);
  int have_sens = 0;
  if (st == GS_OK && method != 2) {
    study_design_ctx dc = {p, &s, rb->rigid, 0};
    if (method == 0) {
      const double lo[OPT_NVAR] = {(double)p->design.n_min, p->design.H_min, p->design.Hp_min, p->design.alpha_min};
      const double hi[OPT_NVAR] = {(double)p->design.n_max, p->design.H_max, p->design.Hp_max, p->design.alpha_max};
      st = study_morris(lo, hi, (int)traj, 4, (uint64_t)seed, study_design_objective, &dc, &sens, &err);
    } else {
      double h[OPT_NVAR];
      study_fd_default_steps(h);
      st = study_fd(&rb->design[0], h, study_design_objective, &dc, &sens, &err);
    }
    if (st != GS_OK && st != GS_EINTR) {
      rc = cli_report("robust", &err);
      goto cleanup;
    }
    if (st == GS_OK) {
      have_sens = 1;
      if (study_sens_write(&sens, out_dir, &e2) != GS_OK) {
        rc = cli_report("robust", &e2);
        goto cleanup;
      }
    }
  }
  if (report_write(out_dir, &e2) != GS_OK) {
    rc = cli_report("robust", &e2);
    goto cleanup;
  }
  if (c.json) {
    json_t *j = json_object();
    json_object_set_new(j, "out", json_string(out_dir));
    json_object_set_new(j, "samples", json_integer(rb->nsamples));
    json_object_set_new(j, "seed", json_integer(seed));
    json_object_set_new(j, "distribution", json_string(dist == STUDY_UNIFORM ? "uniform" : "normal"));
    json_object_set_new(j, "failed_samples", json_integer(rb->failed));
    json_object_set_new(j, "nominal_objective_dB", jnum(rb->objective[0]));
    json_object_set_new(j, "objective", stats_json(&rb->obj_stats));
    if (have_sens) {
      json_t *rk = json_array();
      for (int k = 0; k < OPT_NVAR; k++) {
        json_t *q = json_object();
        int v = sens.rank[k];
        json_object_set_new(q, "variable", json_string(var_names[v]));
        json_object_set_new(q, "effect_dB", jnum(sens.effect[v]));
        json_array_append_new(rk, q);
      }
      json_object_set_new(j, "sensitivity_method", json_string(sens.method == STUDY_FD ? "fd" : "morris"));
      json_object_set_new(j, "ranking", rk);
    }
    json_object_set_new(j, "interrupted", json_boolean(st == GS_EINTR));
    if (cli_print_json(j)) rc = 1;
  } else {
    const study_stats *o = &rb->obj_stats;
    printf("robust: %d samples (%s, seed %ld), %d failed\n", rb->nsamples,
           dist == STUDY_UNIFORM ? "uniform" : "normal", seed, rb->failed);
    printf("objective: nominal %.3f dB; mean %.3f, std %.3f, min %.3f, max %.3f, p05 %.3f, p95 %.3f dB\n",
           rb->objective[0], o->mean, o->std, o->min, o->max, o->p05, o->p95);
    if (have_sens) {
      printf("sensitivity (%s):", sens.method == STUDY_FD ? "central differences" : "Morris mu*");
      for (int k = 0; k < OPT_NVAR; k++)
        printf("%s%s %.3g dB", k ? " > " : " ", var_names[sens.rank[k]], sens.effect[sens.rank[k]]);
      printf("\n");
    }
    printf("wrote %s/robust.csv, robust_stats.csv%s, report.html\n", out_dir,
           have_sens ? ", sensitivity.csv" : "");
  }
  if (st == GS_EINTR) {
    /* SIGINT / SIGTERM: the answered points are in the store, the outputs
     * above hold them; re-running the same command resumes */
    cli_print_resume("robust", out_dir, argc, argv);
    rc = 1;
  }
cleanup:
  if (mpi_root) {
    par_mpi_stop_workers();
    par_mpi_finalize();
  }
  study_robust_free(rb);
  free(p);
  return rc;
}
