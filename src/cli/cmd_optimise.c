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
 * The folder is locked for the run (io/run_lock.h: a second gesopt there exits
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
#include "fe/fe_support.h"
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
#include "io/run_lock.h"
#include "io/sim_hash.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The store of an NLopt run, as the messages name it. */
#define NLOPT_STORE "store.sqlite"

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
  snprintf(tail, sizeof tail, "[%d design%s evaluated; best %.4f dB%s at n=%d H=%.4f H'=%.4f alpha=%.3f; "
           "last %.4f dB]", p->evaluations, p->evaluations == 1 ? "" : "s", p->best,
           p->best_feasible ? "" : " (infeasible)",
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
  int design_run;       /* 1: the final runs (optimise_final_run)           */
  gs_error err;         /* the run's error                                  */
  gs_error werr;        /* the outputs' error                               */
  cli_wrote wrote;      /* what this run wrote (the "wrote" line)           */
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
        return cli_usage_error("optimise", usage_line, "--jobs: expected 1..1024, found '%.*s%s'",
                               GS_CLIP(optarg));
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

/* What a change of design.KEY between the stored run and this resume does:
 * NULL when it makes the stored evaluations wrong (the objective, the
 * constraints, the penalty: their stored values were computed with the old
 * setting), else the words (into buf) of what the resume does. */
static const char *design_change_effect(const char *key, const json_t *was, const json_t *now,
                                        char *buf, size_t len)
{
  static const char *const invalid[] = {
    "objective",    "kappa",         "relative_to_rigid", "safety_factor",
    "dynamic_factor", "deflection_margin", "k_min_N_per_m", "k_max_N_per_m",
    "min_wall_mm",  "min_gap_mm",    "min_thickness_mm",  "failure_penalty_dB",
    "critical_speed_margin_pct", "level_scatter_dB"};
  for (size_t i = 0; i < sizeof invalid / sizeof invalid[0]; i++)
    if (strcmp(key, invalid[i]) == 0) return NULL;
  static const struct {
    const char *key, *what;
  } counts[] = {{"screen_designs", "screening designs"},
                {"search_designs", "GP search designs"},
                {"confirm_count", "confirmed candidates"},
                {"max_evaluations", "evaluations allowed"},
                {"robust_samples", "robustness samples"}};
  for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++)
    if (strcmp(key, counts[i].key) == 0 && json_is_integer(was) && json_is_integer(now)) {
      long long d = (long long)(json_integer_value(now) - json_integer_value(was));
      snprintf(buf, len, "%lld %s %s%s", d < 0 ? -d : d, d < 0 ? "fewer" : "more", counts[i].what,
               d < 0 ? " (the stored ones beyond them are not used)" : "");
      return buf;
    }
  snprintf(buf, len, "the search may take another path from here; stored evaluations are served "
                     "where it meets them");
  return buf;
}

/* The names of a design.scenarios JSON list (NULL: none) and its aggregate,
 * "[a, b] worst" or "none", into buf. */
static void scenario_names(const json_t *list, const json_t *agg, char *buf, size_t len)
{
  size_t n = (size_t)snprintf(buf, len, "%s", json_array_size(list) ? "[" : "none");
  size_t i;
  const json_t *v;
  json_array_foreach(list, i, v) {
    const char *nm = json_string_value(json_object_get(v, "name"));
    if (n < len) n += (size_t)snprintf(buf + n, len - n, "%s%s", i ? ", " : "", nm ? nm : "?");
  }
  if (json_array_size(list) && n < len)
    snprintf(buf + n, len - n, "] %s", json_is_string(agg) ? json_string_value(agg) : "");
}

/* --resume across a change of design.scenarios or their aggregate: said,
 * not refused (each scenario's runs have a store of their own model, so
 * what was stored is served where the new search meets it). */
static void resume_scenarios(const json_t *dw, const json_t *dn)
{
  const json_t *lw = json_object_get(dw, "scenarios"), *ln = json_object_get(dn, "scenarios");
  const json_t *aw = json_object_get(dw, "scenario_aggregate");
  const json_t *an = json_object_get(dn, "scenario_aggregate");
  if ((!lw && !ln) || (lw && ln && json_equal(lw, ln) && json_equal(aw, an))) return;
  char a[300], b[300];
  scenario_names(lw, aw, a, sizeof a);
  scenario_names(ln, an, b, sizeof b);
  fprintf(stderr, "gesopt optimise: --resume: design.scenarios %s -> %s: the designs' objectives "
                  "change, so the search may take another path from here; every scenario's "
                  "simulations are in a store of its own model and are served where met\n", a, b);
}

/* --resume: the design.* settings that differ from the stored run's (its
 * last config_json), each with what it does, said before anything runs; a
 * change that makes the stored evaluations wrong is refused (2).  The
 * model keys are the store's own check (another model: refused).  0, or
 * the exit status after printing. */
static int optimise_resume_changes(const char *path, const char *now_json)
{
  char *was_text = store_last_config(path);
  if (!was_text || !now_json) {
    gs_free(was_text);
    return 0;
  }
  json_t *was = json_loads(was_text, 0, NULL), *now = json_loads(now_json, 0, NULL);
  gs_free(was_text);
  const json_t *dw = json_object_get(was, "design"), *dn = json_object_get(now, "design");
  int rc = 0;
  const char *key;
  const json_t *v;
  resume_scenarios(dw, dn);
  json_object_foreach((json_t *)dn, key, v) {
    const json_t *old = json_object_get(dw, key);
    if (!strcmp(key, "scenarios") || !strcmp(key, "scenario_aggregate")) continue;
    if (!old || json_equal(old, v)) continue;
    char a[64], b[64], buf[200];
    char *ta = json_dumps(old, JSON_ENCODE_ANY | JSON_COMPACT | JSON_REAL_PRECISION(10));
    char *tb = json_dumps(v, JSON_ENCODE_ANY | JSON_COMPACT | JSON_REAL_PRECISION(10));
    snprintf(a, sizeof a, "%s", ta ? ta : "?");
    snprintf(b, sizeof b, "%s", tb ? tb : "?");
    free(ta); /* jansson's */
    free(tb);
    const char *effect = design_change_effect(key, old, v, buf, sizeof buf);
    if (effect) {
      fprintf(stderr, "gesopt optimise: --resume: design.%s %s -> %s: %s\n", key, a, b, effect);
    } else {
      fprintf(stderr,
              "gesopt optimise: --resume: design.%s %s -> %s: the stored evaluations were "
              "made with %s (their objective and constraints); resume with design.%s: %s, or "
              "start a new run with another --out\n",
              key, a, b, a, key, a);
      rc = 2;
    }
  }
  json_decref(was);
  json_decref(now);
  return rc;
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
  /* what a resume changes in design.*, said (or refused) before the store
   * records this run */
  if (q->resume && (rc = optimise_resume_changes(path, o->cjs)) != 0) return rc;
  if (store_open(path, q->resume, o->hash, o->cjs, STORE_BUSY_MS, &o->store, &o->err) != GS_OK)
    return cli_report("optimise", &o->err);
  if (store_started_afresh(o->store))
    fprintf(stderr,
            "gesopt optimise: %s held no recorded run (left by a start cut short): started "
            "afresh\n",
            path);
  cli_wrote_add(&o->wrote, "store.sqlite");
  /* the FE-reduced support's builds beside the store (ges.coupling fe:
   * DIR/fe-cache), so a resume or another rank reads them back */
  fe_support_set_dir(o->dir);
  snprintf(path, sizeof path, "%s/log.txt", o->dir);
  /* appended to, always: a refused or earlier run's lines stay */
  o->logf = fopen(path, "a");
  if (!o->logf) {
    fprintf(stderr, "gesopt optimise: %s: cannot write: %s\n", path, strerror(errno));
    return 1;
  }
  cli_wrote_add(&o->wrote, "log.txt");
  fprintf(o->logf, "gesopt optimise %s%s: model hash %016llx, %d %s\n", q->c.file,
          q->resume ? " --resume" : "", o->hash, size > 1 ? size - 1 : q->jobs,
          size > 1 ? "MPI worker ranks" : "OpenMP threads");
  cli_provenance pv;
  if (cli_provenance_capture("optimise", &pv, argc, argv, o->p)) return 1;
  cli_provenance_log(o->logf, &pv);
  if (cli_provenance_write("optimise", &pv, o->dir)) return 1;
  cli_wrote_add(&o->wrote, "provenance.json");
  return 0;
}

/* The NLopt run's history.csv and best.json object, for the tail
 * (optimise_tail). */
static gs_status nlopt_history(const void *ctx, const char *path, gs_error *err)
{
  const optimise_out *o = ctx;
  return opt_write_history(o->run, path, err);
}

static json_t *nlopt_best_json(const void *ctx, gs_error *err)
{
  const optimise_out *o = ctx;
  return opt_best_json(o->run, o->res, NULL, err);
}

/* The NLopt strategy: the run, then the tail of every strategy
 * (optimise_tail_write: the design run, the model-form spread, history.csv,
 * best.json, best.yaml, config.json and the report), into o (o->st,
 * o->wst, o->write_out).  0, or the exit status after printing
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
  if (opt_nlopt_check(o->p, &o->err) != GS_OK || opt_create(&setup, &o->run, &o->err) != GS_OK)
    return cli_report("optimise", &o->err);
  o->st = opt_solve(o->run, o->res, &o->err);
  cli_progress_end(&o->cb.pg);
  const optimise_tail t = {
    .p = o->p,
    .dir = o->dir,
    .best = &o->res->best,
    .found = o->res->found,
    .final_runs = o->design_run,
    .jobs = q->jobs,
    .stop = o->stop,
    .log = o->logf,
    .pg = &o->cb.pg,
    .wrote = &o->wrote,
    .status = o->res->status,
    .status_len = sizeof o->res->status,
    .interrupted = &o->res->interrupted,
    .write_history = nlopt_history,
    .best_json = nlopt_best_json,
    .ctx = o,
    .stores = NLOPT_STORE,
  };
  o->wst = optimise_tail_write(&t, &o->st, &o->err, &o->write_out, &o->werr);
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
  /* the worker ranks simulate every item on the config's own model: a
   * scenario's points would be simulated on the wrong one (every rank
   * refuses alike, so none is left waiting) */
  if (size > 1 && o->p->design.nscenarios > 0) {
    if (rank == 0)
      fprintf(stderr, "gesopt optimise: design.scenarios: not under mpirun (its worker ranks "
                      "simulate the config's model, not the scenarios'); use --jobs N\n");
    return 2;
  }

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
  /* the final runs simulate: not on the analytic objective (unless a test
   * asks for them, optimise_test_design_run) */
  o->design_run = !o->ev.test || optimise_test_design_run();
  if (o->p->design.strategy == INT_STAGED) { /* optim/stage.h */
    int use_test = o->ev.test;
    const optimise_ctx x = {
      .p = o->p,
      .c = &q->c,
      .dir = o->dir,
      .store = o->store,
      .config_json = o->cjs,
      .log = o->logf,
      .jobs = q->jobs,
      .stop = o->stop,
      .point_fn = o->ev.point_fn,
      .point_ctx = o->ev.point_ctx,
      .static_fn = o->ev.static_fn,
      .hash_salt = use_test ? 0x7e57f00d7e57f00dULL : 0ULL,
      .use_test = use_test,
      .design_run = o->design_run,
      .wrote = &o->wrote,
      .progress = on_progress,
      .on_log = on_log,
      .cb_ctx = &o->cb,
      .tty = o->cb.pg.tty && o->cb.pg.enabled,
      .pg = &o->cb.pg,
    };
    return optimise_staged(&x);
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
  if (res->found) {
    printf("best design: n = %d, H = %.4f mm, H' = %.4f mm, alpha = %.4f deg%s\n", res->best.n,
           res->best.H * 1e3, res->best.Hp * 1e3, res->best.alpha * 180.0 / GS_PI,
           res->feasible ? "" : " (INFEASIBLE: no feasible design found)");
    printf("objective: %.4f dB (%s); %d evaluations, %d simulations, %d served from the store\n",
           res->objective, res->stop_reason, res->evaluations, res->simulations, res->served);
    optimise_print_results(dir, o->st, o->write_out, o->wst);
  }
  cli_wrote_print(dir, &o->wrote);
  int rc = optimise_print_end(&q->c, dir, q->jobs, NLOPT_STORE, o->st, &o->err);
  if (rc != CLI_GO) return rc;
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
