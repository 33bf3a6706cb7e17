/* cmd_robust.c - `gesopt robust FILE [--samples N] [--seed S]
 * [--dist normal|uniform] [--method morris|fd|none] [--trajectories R]
 * [--out DIR] [--jobs N] [--set key=value ...] [--json]`: manufacturing
 * tolerance study of the config's design and sensitivity ranking of the
 * four design variables (studies/study.h).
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
    "gesopt robust FILE [--samples N] [--seed S] [--dist normal|uniform] "
    "[--method morris|fd|none] [--trajectories R] [--out DIR] [--jobs N] "
    "[--set key=value ...] [--json] [--quiet]";

static json_t *stats_json(const study_stats *s)
{
  json_t *o = json_object();
  json_object_set_new(o, "count", json_integer(s->count));
  json_object_set_new(o, "mean_dB", cli_jnum(s->mean));
  json_object_set_new(o, "std_dB", cli_jnum(s->std));
  json_object_set_new(o, "min_dB", cli_jnum(s->min));
  json_object_set_new(o, "max_dB", cli_jnum(s->max));
  json_object_set_new(o, "p05_dB", cli_jnum(s->p05));
  json_object_set_new(o, "p50_dB", cli_jnum(s->p50));
  json_object_set_new(o, "p95_dB", cli_jnum(s->p95));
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
    CLI_COMMON_LONGOPTS,
  };
  static const char *const var_names[OPT_NVAR] = {"n", "H", "H'", "alpha"};
  cli_common c;
  memset(&c, 0, sizeof c);
  long samples = -1, seed = -1, traj = 4, jobs = 1;
  study_dist dist = STUDY_NORMAL;
  int method = 0; /* 0 morris, 1 fd, 2 none */
  const char *out_dir = "robust";
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "n:r:d:m:t:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'n':
      if (cli_parse_count("robust", NULL, "--samples", optarg, 1, 4096, &samples)) return 2;
      break;
    case 'r':
      if (cli_parse_count("robust", NULL, "--seed", optarg, 0, 2147483647L, &seed)) return 2;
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
      if (cli_parse_count("robust", NULL, "--trajectories", optarg, 1, 200, &traj)) return 2;
      break;
    case 'o': out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("robust", NULL, "--jobs", optarg, 1, 4096, &jobs)) return 2;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("robust", usage_line, ch, argv, &c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("robust", usage_line, argc, argv, &c)) return 2;

  gs_error err;
  gs_error_clear(&err);
  gs_params *p = gs_malloc(sizeof *p);
  study_robust *rb = NULL;
  cli_study cs;
  memset(&cs, 0, sizeof cs);
  int rc = 0;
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
  cs.quiet = c.quiet;
  if ((rc = cli_study_begin("robust", &cs, p, out_dir, (int)jobs, &argc, &argv)) != 0 || cs.worker)
    goto cleanup;

  gs_status st = study_robust_run(p, (int)samples, (uint64_t)seed, dist, &cs.s, &rb, &err);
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
    study_design_ctx dc = {p, &cs.s, rb->rigid, 0};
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
    json_object_set_new(j, "nominal_objective_dB", cli_jnum(rb->objective[0]));
    json_object_set_new(j, "objective", stats_json(&rb->obj_stats));
    if (have_sens) {
      json_t *rk = json_array();
      for (int k = 0; k < OPT_NVAR; k++) {
        json_t *q = json_object();
        int v = sens.rank[k];
        json_object_set_new(q, "variable", json_string(var_names[v]));
        json_object_set_new(q, "effect_dB", cli_jnum(sens.effect[v]));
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
  rc = cli_study_interrupted("robust", st, out_dir, argc, argv, rc);
cleanup:
  cli_study_destroy(&cs);
  study_robust_destroy(rb);
  gs_free(p);
  return rc;
}
