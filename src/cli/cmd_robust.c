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

static const char *const var_names[OPT_NVAR] = {"n", "H", "H'", "alpha"};

/* The options of one robustness study (robust_parse). */
typedef struct robust_req {
  cli_common c;        /* FILE, --set, --json, --quiet                     */
  long samples;        /* --samples; -1: design.robust_samples (robust_run) */
  long seed;           /* --seed; -1: design.seed (robust_run)             */
  long traj;           /* --trajectories (Morris)                          */
  long jobs;           /* --jobs                                           */
  study_dist dist;     /* --dist                                           */
  int method;          /* --method: 0 morris, 1 fd, 2 none                 */
  const char *out_dir; /* --out (default "robust")                         */
} robust_req;

/* What robust_run made and holds; released by cmd_robust.  cs lives here,
 * in cmd_robust's frame (cli_study: s points into ev). */
typedef struct robust_out {
  gs_params *p;     /* the loaded config                                  */
  cli_study cs;     /* the study set-up (cli_study_begin)                 */
  study_robust *rb; /* the samples and their statistics                   */
  gs_status st;     /* the last study's status: GS_OK or GS_EINTR         */
  study_sens sens;  /* the sensitivity ranking, when have_sens            */
  int have_sens;    /* 1: sens holds a completed ranking                  */
} robust_out;

/* Options into *q; CLI_GO to go on, else the exit status (0 after --help,
 * 2 for bad usage). */
static int robust_parse(int argc, char **argv, robust_req *q)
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
  memset(q, 0, sizeof *q);
  q->samples = -1;
  q->seed = -1;
  q->traj = 4;
  q->jobs = 1;
  q->dist = STUDY_NORMAL;
  q->method = 0;
  q->out_dir = "robust";
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "n:r:d:m:t:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'n':
      if (cli_parse_count("robust", NULL, "--samples", optarg, 1, 4096, &q->samples)) return 2;
      break;
    case 'r':
      /* the range of design.seed, which it stands for */
      if (cli_parse_count("robust", NULL, "--seed", optarg, 0, 4294967295L, &q->seed)) return 2;
      break;
    case 'd':
      if (strcmp(optarg, "normal") == 0) q->dist = STUDY_NORMAL;
      else if (strcmp(optarg, "uniform") == 0) q->dist = STUDY_UNIFORM;
      else return cli_usage_error("robust", usage_line, "--dist: expected normal or uniform, found '%s'", optarg);
      break;
    case 'm':
      if (strcmp(optarg, "morris") == 0) q->method = 0;
      else if (strcmp(optarg, "fd") == 0) q->method = 1;
      else if (strcmp(optarg, "none") == 0) q->method = 2;
      else return cli_usage_error("robust", usage_line, "--method: expected morris, fd or none, found '%s'", optarg);
      break;
    case 't':
      if (cli_parse_count("robust", NULL, "--trajectories", optarg, 1, 200, &q->traj)) return 2;
      break;
    case 'o': q->out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("robust", NULL, "--jobs", optarg, 1, 4096, &q->jobs)) return 2;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("robust", usage_line, ch, argv, &q->c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("robust", usage_line, argc, argv, &q->c)) return 2;
  return CLI_GO;
}

/* The sensitivity ranking (--method morris or fd) of a completed sample
 * study into o->sens and DIR/sensitivity.csv; o->st becomes its status.
 * 0 or the exit status after printing. */
static int robust_sensitivity(const robust_req *q, robust_out *o)
{
  const gs_params *p = o->p;
  gs_error err;
  gs_error_clear(&err);
  study_design_ctx dc = {p, &o->cs.s, o->rb->rigid, 0};
  if (q->method == 0) {
    const double lo[OPT_NVAR] = {(double)p->design.n_min, p->design.H_min, p->design.Hp_min, p->design.alpha_min};
    const double hi[OPT_NVAR] = {(double)p->design.n_max, p->design.H_max, p->design.Hp_max, p->design.alpha_max};
    o->st = study_morris(lo, hi, (int)q->traj, 4, (uint64_t)q->seed, study_design_objective, &dc, &o->sens,
                         &err);
  } else {
    double h[OPT_NVAR];
    study_fd_default_steps(h);
    o->st = study_fd(&o->rb->design[0], h, study_design_objective, &dc, &o->sens, &err);
  }
  if (o->st != GS_OK && o->st != GS_EINTR) return cli_report("robust", &err);
  if (o->st == GS_OK) {
    o->have_sens = 1;
    if (study_sens_write(&o->sens, o->cs.stage.dir, &err) != GS_OK) return cli_report("robust", &err);
  }
  return 0;
}

/* The config (q->samples and q->seed default from it), the study set-up,
 * the sample study, the sensitivity ranking and the outputs (DIR/robust.csv,
 * robust_stats.csv, sensitivity.csv, report.html) into *o (zeroed by the
 * caller).  0 or the exit status after printing; on an MPI rank >= 1 it
 * returns 0 with o->cs.worker set and nothing to print. */
static int robust_run(robust_req *q, int *argc, char ***argv, robust_out *o)
{
  gs_error err;
  gs_error_clear(&err);
  o->p = gs_malloc(sizeof *o->p);
  int rc = 0;
  if (!o->p) {
    fprintf(stderr, "gesopt robust: out of memory\n");
    return 1;
  }
  if ((rc = cli_load("robust", &q->c, o->p)) != 0) return rc;
  if (q->samples < 0) q->samples = o->p->design.robust_samples;
  if (q->seed < 0) q->seed = (long)o->p->design.seed;
  if (q->samples < 1)
    return cli_usage_error("robust", usage_line, "--samples: design.robust_samples is %ld; give --samples N >= 1",
                           q->samples);
  o->cs.quiet = q->c.quiet;
  if ((rc = cli_study_begin("robust", &o->cs, o->p, q->out_dir, (int)q->jobs, argc, argv)) != 0 ||
      o->cs.worker)
    return rc;

  o->st = study_robust_run(o->p, (int)q->samples, (uint64_t)q->seed, q->dist, &o->cs.s, &o->rb, &err);
  if (o->st != GS_OK && o->st != GS_EINTR) return cli_report("robust", &err);
  /* all or nothing (cli.h, staged outputs) */
  gs_error e2;
  gs_error_clear(&e2);
  if (study_robust_write(o->rb, o->cs.stage.dir, &e2) != GS_OK) return cli_report("robust", &e2);
  if (o->st == GS_OK && q->method != 2 && (rc = robust_sensitivity(q, o)) != 0) return rc;
  /* an earlier run's ranking does not stay beside this run's samples */
  if (!o->have_sens) cli_stage_drop(&o->cs.stage, "sensitivity.csv");
  return cli_study_finish("robust", &o->cs, o->p, o->st, 1);
}

/* The objective's statistics and the ranking on stdout, as text or JSON;
 * 0 or 1 when the JSON cannot be printed. */
static int robust_print(const robust_req *q, const robust_out *o)
{
  const study_robust *rb = o->rb;
  const study_sens *sens = &o->sens;
  const char *dist = q->dist == STUDY_UNIFORM ? "uniform" : "normal";
  if (!q->c.json) {
    const study_stats *s = &rb->obj_stats;
    printf("robust: %d samples (%s, seed %ld), %d failed\n", rb->nsamples, dist, q->seed, rb->failed);
    printf("objective: nominal %.3f dB; mean %.3f, std %.3f, min %.3f, max %.3f, p05 %.3f, p95 %.3f dB\n",
           rb->objective[0], s->mean, s->std, s->min, s->max, s->p05, s->p95);
    if (o->have_sens) {
      printf("sensitivity (%s):", sens->method == STUDY_FD ? "central differences" : "Morris mu*");
      for (int k = 0; k < OPT_NVAR; k++)
        printf("%s%s %.3g dB", k ? " > " : " ", var_names[sens->rank[k]], sens->effect[sens->rank[k]]);
      printf("\n");
    }
    cli_study_wrote("robust", &o->cs,
                    o->have_sens ? "robust.csv, robust_stats.csv, sensitivity.csv, report.html"
                                 : "robust.csv, robust_stats.csv, report.html");
    return 0;
  }
  json_t *j = json_object();
  json_object_set_new(j, "out", json_string(q->out_dir));
  json_object_set_new(j, "samples", json_integer(rb->nsamples));
  json_object_set_new(j, "seed", json_integer(q->seed));
  json_object_set_new(j, "distribution", json_string(dist));
  json_object_set_new(j, "failed_samples", json_integer(rb->failed));
  json_object_set_new(j, "nominal_objective_dB", cli_jnum(rb->objective[0]));
  json_object_set_new(j, "objective", stats_json(&rb->obj_stats));
  if (o->have_sens) {
    json_t *rk = json_array();
    for (int k = 0; k < OPT_NVAR; k++) {
      json_t *v = json_object();
      int i = sens->rank[k];
      json_object_set_new(v, "variable", json_string(var_names[i]));
      json_object_set_new(v, "effect_dB", cli_jnum(sens->effect[i]));
      json_array_append_new(rk, v);
    }
    json_object_set_new(j, "sensitivity_method", json_string(sens->method == STUDY_FD ? "fd" : "morris"));
    json_object_set_new(j, "ranking", rk);
  }
  json_object_set_new(j, "interrupted", json_boolean(o->st == GS_EINTR));
  return cli_print_json(j);
}

int cmd_robust(int argc, char **argv)
{
  robust_req q;
  int rc = robust_parse(argc, argv, &q);
  if (rc != CLI_GO) return rc;
  robust_out o;
  memset(&o, 0, sizeof o);
  rc = robust_run(&q, &argc, &argv, &o);
  if (rc == 0 && !o.cs.worker) {
    rc = robust_print(&q, &o);
    rc = cli_study_interrupted("robust", o.st, q.out_dir, argc, argv, rc);
  }
  cli_study_destroy(&o.cs);
  study_robust_destroy(o.rb);
  gs_free(o.p);
  return rc;
}
