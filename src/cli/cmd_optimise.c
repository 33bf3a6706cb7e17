/*
 * cmd_optimise.c - `gesopt optimise FILE [--out DIR] [--resume] [--jobs N]
 * [--set key=value ...]`: the NLopt outer loop over the duty envelope
 * (shared/MODEL.md section 13; optim/opt.h for the method).
 *
 * Output in DIR (default runs/<config stem>):
 *   best.json     best design (arc_count, beam_thickness_mm, groove_gap_mm,
 *                 transition_angle_deg), objective_dB, counts, per envelope
 *                 point the level of the best design and of the rigid
 *                 support, constraint values and margins;
 *   best.yaml     the resolved config with the chosen design: `gesopt
 *                 simulate best.yaml` reproduces its level to the bit
 *                 (grid decimals, optim/design.h; cli_results.c);
 *   history.csv   every evaluation in order;
 *   store.sqlite  the evaluation store (optim/store.h);
 *   log.txt       one line per evaluation and event (appended on resume);
 *   ges/, rigid/  the chosen design at the config's operating point on both
 *                 supports, as `gesopt simulate --support both --out`
 *                 writes them (time series, spectrum, slice loads,
 *                 summary.json), for the design report: two simulations
 *                 after the optimisation has finished (not when it was
 *                 interrupted, nor with the analytic test objective).
 * A progress line goes to stderr after every evaluation (rewritten in place
 * on a terminal, one line each otherwise).
 *
 * --resume replays the run from the start against DIR/store.sqlite; every
 * stored result is served from it (nothing is simulated twice), so the run
 * ends as an uninterrupted one would.  Without --resume an existing store is
 * refused (nothing is overwritten).  The store is keyed by the one
 * simulation hash (io/sim_hash.h): a resume whose config changes any
 * simulation input is refused as another model, naming the keys.
 *
 * The folder is locked for the run (io/lock.h: a second gesopt there exits
 * 2 naming this one's PID), log.txt is appended to, and best.json,
 * best.yaml, history.csv and report.html are replaced only by a run that
 * completed (an interrupted one writes them only into a folder without a
 * completed result); the design run uses the config's own settings and a
 * cold start.
 *
 * --jobs N: N OpenMP threads over the envelope points of one design.
 * MPI: under `mpirun -np N gesopt optimise ...` rank 0 drives the optimiser
 * and owns the store; ranks 1..N-1 simulate points (optim/par.h).  As root:
 *   OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
 *     mpirun --oversubscribe -np 2 gesopt optimise FILE ...
 *
 * SIGINT / SIGTERM: the current simulation stops (sim_options.cancel), the
 * store and outputs are flushed, the resume command is printed, exit 1.
 *
 * Test build only (cli_eval in cli.h): GESOPT_TEST_OBJECTIVE=1 replaces the
 * simulator and the static GES model by the analytic problem of
 * optim/testfn.h; its store gets a different model hash, so it never mixes
 * with real results.
 *
 * Exit status: 0 finished, 1 failed, interrupted, or no design with a steady
 * level, 2 bad usage or input.
 */
#include "cli/cli.h"
#include "base/units.h"
#include "base/alloc.h"
#include "cli/help.h"
#include "cli/optimise_staged.h"
#include "cli/progress.h"
#include "cli/provenance.h"
#include "report/report.h"
#include "io/fileio.h"
#include "optim/design.h"
#include "optim/verdict.h"
#include "studies/forms.h"
#include "studies/study.h"
#include "optim/opt.h"
#include "optim/par.h"
#include "solve/sim.h"
#include "optim/store.h"
#include "io/lock.h"
#include "io/sim_hash.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* What a finished optimisation may have written in DIR (those present are
 * printed). */
static const char *const optimise_written[] = {
  "best.json", "best.yaml", "history.csv", "store.sqlite", "log.txt", "config.json",
  "provenance.json", "report.html", "ges/summary.json", "rigid/summary.json", NULL};

/* The chosen design at p's operating point on the GES and the rigid
 * support, written to DIR/ges and DIR/rigid by sim_run.  A failure is told
 * on stderr and in the log, not fatal: the optimisation's results stand. */
void optimise_design_run(const gs_params *p, const opt_design *best, const char *dir,
                         volatile int *stop, FILE *logf)
{
  static const support_kind kinds[2] = {SUPPORT_GES, SUPPORT_RIGID};
  static const char *const subs[2] = {"ges", "rigid"};
  gs_params *q = gs_malloc(sizeof *q);
  sim_result *r = gs_malloc(sizeof *r);
  double level[2] = {(double)NAN, (double)NAN};
  int done = 0;
  if (!q || !r) {
    fprintf(stderr, "gesopt optimise: design run: out of memory\n");
    goto cleanup;
  }
  design_apply(p, best, q);
  for (int i = 0; i < 2 && !(stop && *stop); i++) {
    char out[4096];
    snprintf(out, sizeof out, "%s/%s", dir, subs[i]);
    q->model.support = kinds[i];
    sim_options o;
    memset(&o, 0, sizeof o);
    o.out_dir = out;
    o.cancel = stop;
    o.max_memory_bytes = cli_memory_limit();
    fprintf(stderr, "gesopt optimise: design run %d/2: the chosen design on the %s support at "
                    "F_r = %.6g N, %.6g r/min\n", i + 1, subs[i], q->operating.radial_load,
            q->operating.speed * 30.0 / GS_PI);
    gs_error e;
    gs_error_clear(&e);
    if (sim_run(q, &o, r, &e) != GS_OK) {
      fprintf(stderr, "gesopt optimise: design run (%s): %s\n", subs[i], e.msg);
      if (logf) fprintf(logf, "design run %s: failed: %s\n", subs[i], e.msg);
      goto cleanup;
    }
    if (r->steady) level[i] = r->level_dB;
    if (logf)
      fprintf(logf, "design run %s: %s, level %.4f dB\n", subs[i], r->steady ? "steady" : r->reason,
              r->level_dB);
    done++;
  }
  if (done == 2) {
    /* the one operating point at the config's window: its verdict by the
     * verdict module, into best.json's design_run (the report shows it
     * second, labelled as one point) */
    verdict v;
    verdict_make(level[0] - level[1],
                 verdict_difference_scatter(q->design.level_scatter, q->steady.measure_revolutions),
                 "the rigid support", &v);
    printf("design run at one operating point (F_r = %.6g N, %.6g r/min, %.4g-revolution window): "
           "GES %.2f dB, rigid %.2f dB re 9.81e-3 m/s^2: the chosen design is %s (%s/ges, %s/rigid)\n",
           q->operating.radial_load, q->operating.speed * 30.0 / GS_PI,
           q->steady.measure_revolutions, level[0], level[1], v.words, dir, dir);
    json_t *dr = json_object();
    json_object_set_new(dr, "radial_load_N", json_real(q->operating.radial_load));
    json_object_set_new(dr, "speed_rpm", json_real(q->operating.speed * 30.0 / GS_PI));
    json_object_set_new(dr, "window_revolutions", json_real(q->steady.measure_revolutions));
    json_object_set_new(dr, "slices", json_integer(q->model.slices));
    json_object_set_new(dr, "level_dB", opt_json_real(level[0]));
    json_object_set_new(dr, "rigid_level_dB", opt_json_real(level[1]));
    json_object_set_new(dr, "verdict", verdict_json(&v));
    char path[4200];
    snprintf(path, sizeof path, "%s/best.json", dir);
    gs_error e;
    gs_error_clear(&e);
    if (opt_json_amend(path, "design_run", dr, &e) != GS_OK)
      fprintf(stderr, "gesopt optimise: design run: %s\n", e.msg);
  }
cleanup:
  gs_free(q);
  gs_free(r);
}

void optimise_forms_spread(const gs_params *p, const opt_design *best, const char *dir, int jobs,
                           volatile int *stop, FILE *logf)
{
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) {
    fprintf(stderr, "gesopt optimise: model-form spread: out of memory\n");
    return;
  }
  design_apply(p, best, q);
  char out[4096];
  snprintf(out, sizeof out, "%s/forms", dir);
  sim_options so;
  memset(&so, 0, sizeof so);
  so.cancel = stop;
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = par_point_sim;
  s.point_ctx = &so;
  s.out_dir = out;
  s.jobs = jobs > 0 ? jobs : 1;
  s.cancel = stop;
  fprintf(stderr, "gesopt optimise: model-form spread: the chosen design under the six model "
                  "forms and on the rigid support (%s)\n", out);
  gs_error e;
  gs_error_clear(&e);
  forms_spread f;
  gs_status st = fileio_mkdir_p(out, &e);
  if (st == GS_OK) st = forms_spread_run(q, &s, &f, &e);
  if (st == GS_OK) st = forms_spread_write(&f, out, &e);
  if (st != GS_OK) {
    fprintf(stderr, "gesopt optimise: model-form spread: %s\n", e.msg);
    if (logf) fprintf(logf, "model-form spread: failed: %s\n", e.msg);
  } else {
    printf("model-form spread at the operating point (%s/forms/forms.json):", dir);
    for (int i = 0; i < FORMS_COUNT; i++)
      if (f.row[i].steady)
        printf(" %s/%s %.2f dB;", ring_flexure_name(f.row[i].flexure),
               ges_coupling_name(f.row[i].coupling), f.row[i].level_dB);
    printf(" rigid %.2f dB\n", f.rigid_dB);
    verdict_kind k[FORMS_COUNT];
    for (int i = 0; i < FORMS_COUNT; i++) k[i] = f.row[i].v.kind;
    char w[VERDICT_WORDS];
    verdict_count_words(k, FORMS_COUNT, "model forms", w, sizeof w);
    printf("model forms at the operating point: the chosen design is %s\n", w);
    if (f.over_allowable)
      printf("NOTE: under %d model form(s) the beam stress exceeds the allowable %.0f MPa "
             "(ges.allowable_stress; %s/forms/forms.json)\n", f.over_allowable,
             f.allowable_stress * 1e-6, dir);
    if (logf)
      for (int i = 0; i < FORMS_COUNT; i++)
        fprintf(logf, "model-form spread %s/%s: %s %.4f dB\n", ring_flexure_name(f.row[i].flexure),
                ges_coupling_name(f.row[i].coupling), f.row[i].steady ? "steady" : "not steady",
                f.row[i].level_dB);
  }
  gs_free(q);
}

static const char usage_line[] =
    "gesopt optimise FILE [--out DIR] [--resume] [--jobs N] [--set key=value ...] [--quiet]";

typedef struct cb_ctx {
  FILE *log;
  cli_progress pg;
} cb_ctx;

static void on_log(void *ctx, const char *line)
{
  cb_ctx *c = ctx;
  if (c->log) {
    fprintf(c->log, "%s\n", line);
    fflush(c->log);
  }
}

static void on_progress(void *ctx, const opt_progress *p)
{
  cb_ctx *c = ctx;
  char tail[256];
  snprintf(tail, sizeof tail, "[%d designs evaluated; best %.4f dB%s at n=%d H=%.4f H'=%.4f alpha=%.3f; "
           "last %.4f dB]", p->evaluations, p->best, p->best_feasible ? "" : " (infeasible)",
           p->best_design.n, p->best_design.H * 1e3, p->best_design.Hp * 1e3,
           p->best_design.alpha * 180.0 / GS_PI, p->last);
  /* s per design simulated by this process (0 after a resume that has
   * simulated nothing yet: not known, so no ETA rather than 0 s) */
  int known = p->sec_per_eval > 0.0 && p->simulations > 0;
  cli_progress_update(&c->pg, p->phase, p->simulated_designs, p->max_evaluations,
                      known ? p->sec_per_eval : (double)NAN, known ? p->time_left_s : (double)NAN, tail);
}

/* The options of one optimisation (optimise_parse). */
typedef struct optimise_req {
  cli_common c;    /* FILE and --set                       */
  const char *out; /* --out (NULL: runs/<config stem>)     */
  int resume;      /* --resume                             */
  int jobs;        /* --jobs                               */
  int quiet;       /* --quiet                              */
} optimise_req;

/* What optimise_run made and holds; released by optimise_done.  It lives in
 * cmd_optimise's frame: ev.point_ctx and the run's callbacks point into it. */
typedef struct optimise_out {
  gs_params *p;         /* the loaded config                                */
  opt_result *res;      /* the NLopt run's result                           */
  opt_store *store;     /* DIR/store.sqlite                                 */
  opt_run *run;         /* the NLopt run                                    */
  run_lock *lock;       /* the folder's lock                                */
  FILE *logf;           /* DIR/log.txt                                      */
  char *cjs;            /* the config as compact JSON (jansson: malloc)     */
  volatile int *stop;   /* the process's stop flag                          */
  cli_eval ev;          /* the evaluators                                   */
  cb_ctx cb;            /* log and progress line                            */
  char dir[1024];       /* the run folder                                   */
  unsigned long long hash; /* the store's model hash                        */
  gs_status st;         /* opt_solve                                        */
  gs_status wst;        /* writing the outputs                              */
  int write_out;        /* 1: the outputs were (to be) replaced             */
  gs_error err;         /* the run's error                                  */
  gs_error werr;        /* the outputs' error                               */
} optimise_out;

/* Options into *q (rank 0 alone prints help and the --jobs warning);
 * CLI_GO to go on, else the exit status (0 after --help, 2 for bad usage). */
static int optimise_parse(int argc, char **argv, int rank, optimise_req *q)
{
  static const struct option opts[] = {
    {"out", required_argument, NULL, 'o'},
    {"resume", no_argument, NULL, 'r'},
    {"jobs", required_argument, NULL, 'j'},
    {"set", required_argument, NULL, 's'},
    {"help", no_argument, NULL, 'h'},
    {"quiet", no_argument, NULL, 'q'},
    {NULL, 0, NULL, 0},
  };
  memset(q, 0, sizeof *q);
  q->jobs = 1;
  int ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "o:rj:s:hq", opts, NULL)) != -1) {
    switch (ch) {
    case 'o': q->out = optarg; break;
    case 'r': q->resume = 1; break;
    case 'q': q->quiet = 1; break;
    case 'j': {
      char *end = NULL;
      long v = strtol(optarg, &end, 10);
      if (end == optarg || *end || v < 1 || v > 1024)
        return cli_usage_error("optimise", usage_line, "--jobs: expected 1..1024, found '%s'",
                               optarg);
      q->jobs = (int)v;
      if (rank == 0) cli_warn_jobs("optimise", v);
      break;
    }
    case 's':
      if (cli_add_set("optimise", &q->c, optarg)) return 2;
      break;
    case 'h':
      if (rank == 0) cli_help_command_print(stdout, "optimise");
      return 0;
    default:
      return cli_bad_option("optimise", usage_line, argv);
    }
  }
  if (optind != argc - 1) return cli_usage_error("optimise", usage_line, "expected one config FILE");
  q->c.file = argv[optind];
  return CLI_GO;
}

/* The run folder made ready: o->dir, its lock, DIR/store.sqlite, DIR/log.txt
 * with the run's first line and the provenance (log and provenance.json).
 * 0 or the exit status after printing. */
static int optimise_open(const optimise_req *q, int argc, char **argv, int size, optimise_out *o)
{
  char path[1200];
  if (q->out) snprintf(o->dir, sizeof o->dir, "%s", q->out);
  else cli_default_out(q->c.file, o->dir, sizeof o->dir);
  /* a resume of nothing creates no folder */
  snprintf(path, sizeof path, "%s/store.sqlite", o->dir);
  if (q->resume && access(path, F_OK) != 0) {
    fprintf(stderr, "gesopt optimise: store %s: not found: nothing to resume\n", path);
    return 2;
  }
  int rc;
  /* made usable and locked before anything runs (unusable is bad usage,
   * cli.c); a folder of another kind of run is refused */
  if ((rc = cli_claim_folder("optimise", o->dir, 1, &o->lock)) != 0) return rc;
  /* the one simulation hash (io/sim_hash.h), as the studies use it */
  o->hash = cfg_sim_hash(o->p);
  if (o->ev.test) o->hash ^= 0x7e57f00d7e57f00dULL;
  json_t *cj = cfg_to_json(o->p);
  o->cjs = cj ? json_dumps(cj, JSON_COMPACT | JSON_SORT_KEYS) : NULL;
  json_decref(cj);
  snprintf(path, sizeof path, "%s/store.sqlite", o->dir);
  if (store_open(path, q->resume, o->hash, o->cjs, STORE_BUSY_MS, &o->store, &o->err) != GS_OK)
    return cli_report("optimise", &o->err);
  snprintf(path, sizeof path, "%s/log.txt", o->dir);
  /* appended to, always: a refused or earlier run's lines stay */
  o->logf = fopen(path, "a");
  if (!o->logf) {
    fprintf(stderr, "gesopt optimise: %s: cannot write: %s\n", path, strerror(errno));
    return 1;
  }
  fprintf(o->logf, "gesopt optimise %s%s: model hash %016llx, %d %s\n", q->c.file,
          q->resume ? " --resume" : "", o->hash, size > 1 ? size - 1 : q->jobs,
          size > 1 ? "MPI worker ranks" : "OpenMP threads");
  cli_provenance pv;
  if (cli_provenance_capture("optimise", &pv, argc, argv, o->p)) return 1;
  cli_provenance_log(o->logf, &pv);
  if (cli_provenance_write("optimise", &pv, o->dir)) return 1;
  return 0;
}

/* The NLopt strategy: the run, then history.csv, best.json, best.yaml and
 * config.json, the design run, the model-form spread and the report, into
 * o (o->st, o->wst, o->write_out).  0, or the exit status after printing
 * when the run cannot be set up. */
static int optimise_nlopt(const optimise_req *q, optimise_out *o)
{
  opt_setup setup;
  memset(&setup, 0, sizeof setup);
  setup.base = o->p;
  setup.point_fn = o->ev.point_fn;
  setup.point_ctx = o->ev.point_ctx;
  setup.static_fn = o->ev.static_fn;
  setup.store = o->store;
  setup.jobs = q->jobs;
  setup.cancel = o->stop;
  setup.progress = on_progress;
  setup.log = on_log;
  setup.cb_ctx = &o->cb;
  if (opt_create(&setup, &o->run, &o->err) != GS_OK) return cli_report("optimise", &o->err);
  o->st = opt_solve(o->run, o->res, &o->err);
  cli_progress_end(&o->cb.pg);
  /* Outputs are replaced only by a run that completed (or, interrupted, when
   * DIR holds no completed result yet): a failed or interrupted resume
   * never clobbers a finished best.json, history.csv or report.html. */
  const opt_result *res = o->res;
  const char *dir = o->dir;
  char path[1200];
  int complete = o->st == GS_OK;
  o->write_out = res->found && (complete || (o->st == GS_EINTR && !cli_has_complete_result(dir)));
  o->wst = GS_OK;
  if (o->write_out) {
    snprintf(path, sizeof path, "%s/history.csv", dir);
    o->wst = opt_write_history(o->run, path, &o->werr);
    snprintf(path, sizeof path, "%s/best.json", dir);
    if (o->wst == GS_OK) o->wst = opt_write_best(o->run, res, path, &o->werr);
    snprintf(path, sizeof path, "%s/best.yaml", dir);
    if (o->wst == GS_OK) o->wst = cli_write_design_yaml(o->p, &res->best, path, &o->werr);
    if (o->wst == GS_OK) o->wst = study_write_config(o->p, dir, &o->werr);
  }
  if (o->write_out && o->wst == GS_OK && complete && !o->ev.test) {
    optimise_design_run(o->p, &res->best, dir, o->stop, o->logf);
    if (o->p->design.form_spread)
      optimise_forms_spread(o->p, &res->best, dir, q->jobs, o->stop, o->logf);
  }
  if (o->write_out && o->wst == GS_OK) {
    /* the report is a convenience: a failure to draw it is told, not fatal */
    gs_error rerr;
    gs_error_clear(&rerr);
    if (report_write(dir, &rerr) != GS_OK) cli_report("optimise", &rerr);
  }
  if (o->wst != GS_OK) {
    cli_report("optimise", &o->werr);
    fprintf(stderr, "gesopt optimise: the results were not written completely; the store %s/"
                    "store.sqlite holds every evaluation (resume to write them)\n", dir);
  }
  return 0;
}

/* The config, the evaluators, the run folder and the run of the design
 * strategy into *o (zeroed by the caller).  CLI_GO when an NLopt run's
 * result is to be printed (optimise_print), else the exit status: the
 * staged strategy prints its own, an MPI rank >= 1 prints nothing. */
static int optimise_run(const optimise_req *q, int argc, char **argv, int rank, int size,
                        optimise_out *o)
{
  gs_error_clear(&o->err);
  gs_error_clear(&o->werr);
  o->p = gs_malloc(sizeof *o->p);
  o->res = gs_calloc(1, sizeof *o->res);
  if (!o->p || !o->res) {
    fprintf(stderr, "gesopt optimise: out of memory\n");
    return 1;
  }
  int rc = cli_load("optimise", &q->c, o->p);
  if (rc) return rc;

  /* SIGINT / SIGTERM: passed down as sim_options.cancel / opt_setup.cancel */
  o->stop = cli_catch_stop();
  cli_eval_choose(&o->ev, o->stop);

  if (rank != 0) {
    gs_status st = par_mpi_worker(o->p, o->ev.point_fn, o->ev.point_ctx, o->stop, &o->err);
    return st != GS_OK ? cli_report("optimise", &o->err) : 0;
  }

  if (!o->ev.test && (rc = cli_check_run("optimise", o->p, 1)) != 0) return rc;
  if ((rc = optimise_open(q, argc, argv, size, o)) != 0) return rc;

  o->cb.log = o->logf;
  cli_progress_init(&o->cb.pg, "optimise", q->quiet);
  if (o->p->design.strategy == INT_STAGED) { /* optim/stage.h */
    int use_test = o->ev.test;
    optimise_ctx x = {o->p, &q->c, o->dir, o->store, o->cjs, o->logf, q->jobs, o->stop,
                      o->ev.point_fn, o->ev.point_ctx, o->ev.static_fn,
                      use_test ? 0x7e57f00d7e57f00dULL : 0ULL, use_test, on_progress, on_log,
                      &o->cb, o->cb.pg.tty && o->cb.pg.enabled};
    rc = optimise_staged(&x);
    if (rc == 0) cli_print_written(o->dir, optimise_written);
    return rc;
  }
  if ((rc = optimise_nlopt(q, o)) != 0) return rc;
  return CLI_GO;
}

/* The NLopt run's best design and counts on stdout, and on stderr the
 * resume command or why the run failed; the exit status. */
static int optimise_print(const optimise_req *q, optimise_out *o)
{
  const opt_result *res = o->res;
  const char *dir = o->dir;
  int write_ok = o->write_out && o->wst == GS_OK;
  if (res->found) {
    printf("best design: n = %d, H = %.4f mm, H' = %.4f mm, alpha = %.4f deg%s\n", res->best.n,
           res->best.H * 1e3, res->best.Hp * 1e3, res->best.alpha * 180.0 / GS_PI,
           res->feasible ? "" : " (INFEASIBLE: no feasible design found)");
    printf("objective: %.4f dB (%s); %d evaluations, %d simulations, %d served from the store\n",
           res->objective, res->stop_reason, res->evaluations, res->simulations, res->served);
    if (write_ok) {
      printf("results in %s/\n", dir);
      cli_print_written(dir, optimise_written);
    } else if (!o->write_out) {
      printf("results in %s/ left as they were (this run did not complete)\n", dir);
    }
  }
  if (o->st == GS_EINTR) {
    fprintf(stderr, "gesopt optimise: interrupted; everything done so far is in %s/store.sqlite\n"
                    "gesopt optimise: resume with: gesopt optimise ",
            dir);
    cli_print_shell_word(stderr, q->c.file);
    fputs(" --out ", stderr);
    cli_print_shell_word(stderr, dir);
    fputs(" --resume", stderr);
    for (int i = 0; i < q->c.nsets; i++) {
      fputs(" --set ", stderr);
      cli_print_shell_word(stderr, q->c.sets[i]);
    }
    if (q->jobs > 1) fprintf(stderr, " --jobs %d", q->jobs);
    fputc('\n', stderr);
    return 1;
  }
  if (o->st != GS_OK) {
    int rc = cli_report("optimise", &o->err);
    fprintf(stderr, "gesopt optimise: the run failed; the results in %s/ were not replaced\n", dir);
    return rc;
  }
  if (o->wst != GS_OK) return 1;
  if (!res->found || strncmp(res->status, "failed", 6) == 0 ||
      strncmp(res->status, "static failed", 13) == 0) {
    fprintf(stderr, "gesopt optimise: no design produced a steady level (best: %s); see %s/log.txt\n",
            res->found ? res->status : "nothing evaluated", dir);
    return 1;
  }
  return 0;
}

/* Release what optimise_run made (each may be NULL); the lock goes last. */
static void optimise_done(optimise_out *o)
{
  opt_destroy(o->run);
  store_destroy(o->store);
  if (o->logf) fclose(o->logf);
  run_lock_release(o->lock);
  free(o->cjs); /* jansson: malloc */
  gs_free(o->res);
  gs_free(o->p);
}

int cmd_optimise(int argc, char **argv)
{
  int rank = 0, size = 1;
  gs_error err;
  gs_error_clear(&err);
  if (par_mpi_init(&argc, &argv, &rank, &size, &err) != GS_OK) return cli_report("optimise", &err);

  optimise_req q;
  int rc = optimise_parse(argc, argv, rank, &q);
  if (rc == CLI_GO) {
    optimise_out o;
    memset(&o, 0, sizeof o);
    rc = optimise_run(&q, argc, argv, rank, size, &o);
    if (rc == CLI_GO) rc = optimise_print(&q, &o);
    optimise_done(&o);
  }
  if (rank == 0) par_mpi_stop_workers();
  par_mpi_finalize();
  return rc;
}
