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

/* The staging folder of the final runs (optimise_final_run). */
#define FINAL_PART "design-run.part"

static const char *const final_subs[2] = {"ges", "rigid"};
static const char *const final_summaries[2] = {"ges/summary.json", "rigid/summary.json"};

/* The key of one design run: what makes its results (the design, the
 * support, the operating point and every other simulation input through
 * the one simulation hash), as compact JSON with sorted keys (malloc'ed by
 * jansson; NULL out of memory). */
static char *final_key(const gs_params *q, const opt_design *d)
{
  json_t *k = json_object();
  char h[32];
  snprintf(h, sizeof h, "%016llx", cfg_sim_hash(q));
  json_object_set_new(k, "design", opt_json_design(d));
  json_object_set_new(k, "support", json_string(q->model.support == SUPPORT_GES ? "ges" : "rigid"));
  json_object_set_new(k, "radial_load_N", json_real(q->operating.radial_load));
  json_object_set_new(k, "speed_rad_s", json_real(q->operating.speed));
  json_object_set_new(k, "sim_hash", json_string(h));
  char *text = json_dumps(k, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
  json_decref(k);
  return text;
}

/* 1 when folder sub holds a complete design run of key: its run_key.json
 * (written after the run's files) says so and summary.json is there. */
static int final_key_matches(const char *sub, const char *key)
{
  char path[4400];
  snprintf(path, sizeof path, "%s/summary.json", sub);
  if (access(path, F_OK) != 0) return 0;
  snprintf(path, sizeof path, "%s/run_key.json", sub);
  size_t n = strlen(key);
  char *have = gs_malloc(n + 2);
  if (!have) return 0;
  FILE *f = fopen(path, "rb");
  size_t got = f ? fread(have, 1, n + 1, f) : 0;
  if (f) fclose(f);
  int same = got == n && memcmp(have, key, n) == 0;
  gs_free(have);
  return same;
}

/* The level of a design run as simulated: SUB/level.json's double (17
 * significant digits, written with the run), so a served design run
 * reports the bits of the simulated one; a folder written before it falls
 * back to summary.json's 10-digit text.  NaN when not steady. */
static double final_level(const char *sub)
{
  char path[4400];
  snprintf(path, sizeof path, "%s/level.json", sub);
  json_t *j = json_load_file(path, 0, NULL);
  const char *field = "level_dB";
  if (!j) {
    snprintf(path, sizeof path, "%s/summary.json", sub);
    j = json_load_file(path, 0, NULL);
    field = "acceleration_level_dB";
  }
  double v = json_is_number(json_object_get(j, field)) ? json_number_value(json_object_get(j, field))
                                                        : (double)NAN;
  json_decref(j);
  return v;
}

/* SUB/level.json: the design run's level (dB, null when not steady) to
 * the last bit, for final_level. */
static gs_status final_level_write(const char *sub, const sim_result *r, gs_error *err)
{
  char path[4400];
  snprintf(path, sizeof path, "%s/level.json", sub);
  json_t *j = json_object();
  json_object_set_new(j, "level_dB", r->steady && isfinite(r->level_dB) ? json_real(r->level_dB)
                                                                        : json_null());
  char *text = j ? json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
  json_decref(j);
  gs_status st = text ? fileio_write_file(path, text, strlen(text), err)
                      : gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
  free(text); /* jansson's */
  return st;
}

/* 1 when the design object dj (best.json's or forms.json's "design") is d
 * on the design grid. */
static int final_design_is(const json_t *dj, const opt_design *d)
{
  if (!json_is_object(dj)) return 0;
  opt_key k = design_key(d);
  const json_t *n = json_object_get(dj, "arc_count");
  double v[3] = {json_number_value(json_object_get(dj, "beam_thickness_mm")),
                 json_number_value(json_object_get(dj, "groove_gap_mm")),
                 json_number_value(json_object_get(dj, "transition_angle_deg"))};
  return json_is_integer(n) && json_integer_value(n) == k.n && llround(v[0] * 1e4) == k.H &&
         llround(v[1] * 1e4) == k.Hp && llround(v[2] * 1e4) == k.alpha;
}

/* The design run: the chosen design at p's operating point on the GES and
 * the rigid support.  A support whose DIR/SUB already holds this design's
 * run (its run_key.json) or whose staged run DIR/design-run.part/SUB does
 * is served; the others are simulated into the staging folder. */
static gs_status final_design_run(const gs_params *p, const opt_design *best, const char *dir,
                                  volatile int *stop, FILE *logf, optimise_final *f, gs_error *err)
{
  static const support_kind kinds[2] = {SUPPORT_GES, SUPPORT_RIGID};
  gs_status st = GS_OK;
  gs_params *q = gs_malloc(sizeof *q);
  sim_result *r = gs_malloc(sizeof *r);
  char *key = NULL;
  if (!q || !r) {
    st = gs_error_set(err, GS_ENOMEM, "design run: out of memory");
    goto cleanup;
  }
  design_apply(p, best, q);
  f->load = q->operating.radial_load;
  f->speed_rpm = q->operating.speed * 30.0 / GS_PI;
  f->window = q->steady.measure_revolutions;
  f->slices = q->model.slices;
  f->level_scatter = q->design.level_scatter;
  for (int i = 0; i < 2 && st == GS_OK; i++) {
    char final[4200], part[4200];
    snprintf(final, sizeof final, "%s/%s", dir, final_subs[i]);
    snprintf(part, sizeof part, "%s/" FINAL_PART "/%s", dir, final_subs[i]);
    q->model.support = kinds[i];
    free(key); /* jansson: malloc */
    key = final_key(q, best);
    if (!key) {
      st = gs_error_set(err, GS_ENOMEM, "design run: out of memory");
      break;
    }
    if (final_key_matches(final, key) || final_key_matches(part, key)) {
      f->current[i] = final_key_matches(final, key);
      f->staged[i] = !f->current[i];
      f->level[i] = final_level(f->current[i] ? final : part);
      fprintf(stderr, "gesopt optimise: design run %d/2 (%s): served from %s\n", i + 1,
              final_subs[i], f->current[i] ? final : part);
      if (logf) fprintf(logf, "design run %s: served from %s\n", final_subs[i], f->current[i] ? final : part);
      continue;
    }
    if ((st = fileio_remove_tree(part, err)) != GS_OK) break;
    if ((st = fileio_mkdir_p(part, err)) != GS_OK) break;
    sim_options o;
    memset(&o, 0, sizeof o);
    o.out_dir = part;
    o.cancel = stop;
    o.max_memory_bytes = cli_memory_limit();
    fprintf(stderr, "gesopt optimise: design run %d/2: the chosen design on the %s support at "
                    "F_r = %.6g N, %.6g r/min\n", i + 1, final_subs[i], q->operating.radial_load,
            q->operating.speed * 30.0 / GS_PI);
    gs_error e;
    gs_error_clear(&e);
    if (sim_run(q, &o, r, &e) != GS_OK) {
      st = gs_error_set(err, e.code, "design run (%s): %s", final_subs[i], e.msg);
      break;
    }
    if (r->status == GS_EINTR || (stop && *stop)) {
      st = gs_error_set(err, GS_EINTR, "design run (%s): interrupted", final_subs[i]);
      break;
    }
    if (logf)
      fprintf(logf, "design run %s: %s, level %.4f dB\n", final_subs[i],
              r->steady ? "steady" : r->reason, r->level_dB);
    /* the key last: a folder without it is an unfinished run */
    if ((st = final_level_write(part, r, err)) != GS_OK) break;
    char kpath[4300];
    snprintf(kpath, sizeof kpath, "%s/run_key.json", part);
    if ((st = fileio_write_file(kpath, key, strlen(key), err)) != GS_OK) break;
    f->staged[i] = 1;
    f->level[i] = r->steady ? r->level_dB : (double)NAN;
  }
cleanup:
  free(key); /* jansson: malloc */
  gs_free(q);
  gs_free(r);
  return st;
}

/* The model-form spread of the chosen design (studies/forms.h) on the
 * stores of DIR/forms, into f->forms with its "design". */
static gs_status final_forms_spread(const gs_params *p, const opt_design *best, const char *dir,
                                    int jobs, volatile int *stop, FILE *logf, cli_progress *pg,
                                    optimise_final *f, gs_error *err)
{
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) return gs_error_set(err, GS_ENOMEM, "model-form spread: out of memory");
  design_apply(p, best, q);
  char out[4200];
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
  s.progress = pg ? cli_study_progress_line : NULL;
  s.cb_ctx = pg;
  fprintf(stderr, "gesopt optimise: model-form spread: the chosen design under the %d model "
                  "forms and on the rigid support: %d runs (%s)\n", FORMS_COUNT, FORMS_COUNT + 1,
          out);
  forms_spread fs;
  gs_status st = fileio_mkdir_p(out, err);
  if (st == GS_OK) st = forms_spread_run(q, &s, &fs, err);
  if (st == GS_OK && q->design.damping_break_even) st = forms_spread_damping(q, &s, &fs, err);
  if (st == GS_OK && stop && *stop)
    st = gs_error_set(err, GS_EINTR, "model-form spread: interrupted");
  if (st == GS_OK) {
    f->forms = forms_spread_json(&fs);
    if (!f->forms) st = gs_error_set(err, GS_ENOMEM, "model-form spread: out of memory");
    else json_object_set_new(f->forms, "design", opt_json_design(best));
  }
  if (st == GS_OK) {
    size_t n = (size_t)snprintf(f->forms_line, sizeof f->forms_line,
                                "model-form spread at the operating point (%s/forms/forms.json):",
                                dir);
    for (int i = 0; i < FORMS_COUNT && n < sizeof f->forms_line; i++)
      if (fs.row[i].steady)
        n += (size_t)snprintf(f->forms_line + n, sizeof f->forms_line - n, " %s/%s %.2f dB;",
                              ring_flexure_name(fs.row[i].flexure),
                              ges_coupling_name(fs.row[i].coupling), fs.row[i].level_dB);
    if (n < sizeof f->forms_line)
      n += (size_t)snprintf(f->forms_line + n, sizeof f->forms_line - n, " rigid %.2f dB\n",
                            fs.rigid_dB);
    verdict_kind k[FORMS_COUNT];
    for (int i = 0; i < FORMS_COUNT; i++) k[i] = fs.row[i].v.kind;
    char w[VERDICT_WORDS];
    verdict_count_words(k, FORMS_COUNT, "model forms", w, sizeof w);
    if (n < sizeof f->forms_line)
      n += (size_t)snprintf(f->forms_line + n, sizeof f->forms_line - n,
                            "model forms at the operating point: the chosen design is %s (this "
                            "point's count; the verdict's, over the envelope, is FORMS below)\n", w);
    if (fs.infeasible && n < sizeof f->forms_line)
      snprintf(f->forms_line + n, sizeof f->forms_line - n,
               "NOTE: under %d of %d model forms a constraint fails (the stress: dynamic factor x "
               "checked static beam stress against allowable / safety factor = %.1f MPa; "
               "%s/forms/forms.json)\n", fs.infeasible, FORMS_COUNT, fs.stress_limit * 1e-6, dir);
    if (logf)
      for (int i = 0; i < FORMS_COUNT; i++)
        fprintf(logf, "model-form spread %s/%s: %s %.4f dB\n", ring_flexure_name(fs.row[i].flexure),
                ges_coupling_name(fs.row[i].coupling), fs.row[i].steady ? "steady" : "not steady",
                fs.row[i].level_dB);
  } else if (logf) {
    fprintf(logf, "model-form spread: %s: %s\n", st == GS_EINTR ? "interrupted" : "failed",
            err ? err->msg : "");
  }
  gs_free(q);
  return st;
}

gs_status optimise_final_run(const gs_params *p, const opt_design *best, const char *dir, int jobs,
                             volatile int *stop, FILE *logf, cli_progress *pg, optimise_final *f,
                             gs_error *err)
{
  memset(f, 0, sizeof *f);
  f->level[0] = f->level[1] = (double)NAN;
  f->ran = 1;
  gs_status st = final_design_run(p, best, dir, stop, logf, f, err);
  if (st == GS_OK && p->design.form_spread)
    st = final_forms_spread(p, best, dir, jobs, stop, logf, pg, f, err);
  return st;
}

gs_status optimise_final_commit(const opt_design *best, const char *dir, optimise_final *f,
                                FILE *logf, cli_wrote *w, gs_error *err)
{
  char part[4200], old[4300], final[4300], path[4400];
  snprintf(part, sizeof part, "%s/" FINAL_PART, dir);
  gs_status st = GS_OK;
  for (int i = 0; i < 2 && st == GS_OK; i++) {
    snprintf(final, sizeof final, "%s/%s", dir, final_subs[i]);
    if (f->staged[i]) {
      char src[4300];
      snprintf(src, sizeof src, "%s/%s", part, final_subs[i]);
      snprintf(old, sizeof old, "%s/old-%s", part, final_subs[i]);
      st = fileio_replace_dir(src, final, old, err);
      if (st == GS_OK) cli_wrote_add(w, final_summaries[i]);
    } else if (!f->current[i]) {
      /* no design run now (a test objective, the time budget): a run of
       * another design is removed, not left beside this one's results */
      snprintf(path, sizeof path, "%s/run_key.json", final);
      if (access(path, F_OK) == 0) {
        st = fileio_remove_tree(final, err);
        if (st == GS_OK && logf) fprintf(logf, "design run %s: removed (another design's)\n", final_subs[i]);
      }
    }
  }
  snprintf(path, sizeof path, "%s/forms/forms.json", dir);
  if (st == GS_OK && f->forms) {
    st = opt_json_write(f->forms, path, err); /* releases it */
    f->forms = NULL;
    if (st == GS_OK) cli_wrote_add(w, "forms/forms.json");
  } else if (st == GS_OK && access(path, F_OK) == 0) {
    /* a spread that is not this design's goes; this design's stays */
    json_t *j = json_load_file(path, 0, NULL);
    int own = j && final_design_is(json_object_get(j, "design"), best);
    json_decref(j);
    if (!own) {
      if (unlink(path) != 0)
        st = gs_error_set(err, GS_EIO, "%s: cannot remove: %s", path, strerror(errno));
      else if (logf)
        fprintf(logf, "model-form spread: removed %s (another design's)\n", path);
    }
  }
  if (st == GS_OK) st = fileio_remove_tree(part, err);
  if (st == GS_OK && f->ran && (f->staged[0] || f->current[0])) {
    /* the one operating point at the config's window: its verdict by the
     * verdict module, into best.json's design_run (the report shows it
     * second, labelled as one point) */
    verdict v;
    verdict_make(f->level[0] - f->level[1],
                 verdict_difference_scatter(f->level_scatter, f->window), "the rigid support", &v);
    printf("design run at one operating point (F_r = %.6g N, %.6g r/min, %.4g-revolution window): "
           "GES %.2f dB, rigid %.2f dB re 9.81e-3 m/s^2: the chosen design is %s (%s/ges, %s/rigid)\n",
           f->load, f->speed_rpm, f->window, f->level[0], f->level[1], v.words, dir, dir);
    json_t *dr = json_object();
    json_object_set_new(dr, "radial_load_N", json_real(f->load));
    json_object_set_new(dr, "speed_rpm", json_real(f->speed_rpm));
    json_object_set_new(dr, "window_revolutions", json_real(f->window));
    json_object_set_new(dr, "slices", json_integer(f->slices));
    json_object_set_new(dr, "level_dB", opt_json_real(f->level[0]));
    json_object_set_new(dr, "rigid_level_dB", opt_json_real(f->level[1]));
    json_object_set_new(dr, "verdict", verdict_json(&v));
    snprintf(path, sizeof path, "%s/best.json", dir);
    st = opt_json_amend(path, "design_run", dr, err);
  }
  if (st == GS_OK && f->ran && f->forms_line[0]) fputs(f->forms_line, stdout);
  return st;
}

void optimise_final_free(optimise_final *f)
{
  json_decref(f->forms);
  f->forms = NULL;
}

int optimise_test_design_run(void)
{
#ifdef GS_TESTING
  const char *v = getenv("GESOPT_TEST_DESIGN_RUN");
  return v && strcmp(v, "1") == 0;
#else
  return 0;
#endif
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
  if (opt_nlopt_check(o->p, &o->err) != GS_OK || opt_create(&setup, &o->run, &o->err) != GS_OK)
    return cli_report("optimise", &o->err);
  o->st = opt_solve(o->run, o->res, &o->err);
  cli_progress_end(&o->cb.pg);
  /* Outputs are replaced only by a run that completed (or, not completed,
   * when DIR holds no completed result yet): a failed or interrupted resume
   * never clobbers a finished best.json, history.csv or report.html.  The
   * final runs (design run, spread) are part of the run: interrupted or
   * failed there, the run is (optimise_staged.c does the same). */
  opt_result *res = o->res;
  const char *dir = o->dir;
  char path[1200];
  optimise_final fin;
  memset(&fin, 0, sizeof fin);
  int complete = o->st == GS_OK, final_failed = 0;
  if (complete && res->found && o->design_run) {
    gs_status fs = optimise_final_run(o->p, &res->best, dir, q->jobs, o->stop, o->logf,
                                      &o->cb.pg, &fin, &o->err);
    if (fs != GS_OK) {
      o->st = fs;
      complete = 0;
      final_failed = fs != GS_EINTR;
      res->interrupted = 1; /* best.json: not a completed result */
      /* nor an "ok" one (a full disk, say, stopped the design run) */
      if (final_failed) {
        const char *why = o->err.msg;
        const size_t nl = strcspn(why, "\n");
        snprintf(res->status, sizeof res->status, "incomplete: the design run failed: %.*s",
                 (int)(nl < 80 ? nl : 80), why);
      }
    }
  }
  o->write_out = res->found && (complete || ((o->st == GS_EINTR || final_failed) &&
                                             !cli_has_complete_result(dir)));
  o->wst = GS_OK;
  if (o->write_out) {
    snprintf(path, sizeof path, "%s/history.csv", dir);
    if ((o->wst = opt_write_history(o->run, path, &o->werr)) == GS_OK)
      cli_wrote_add(&o->wrote, "history.csv");
    snprintf(path, sizeof path, "%s/best.json", dir);
    if (o->wst == GS_OK && (o->wst = opt_write_best(o->run, res, path, &o->werr)) == GS_OK)
      cli_wrote_add(&o->wrote, "best.json");
    snprintf(path, sizeof path, "%s/best.yaml", dir);
    if (o->wst == GS_OK &&
        (o->wst = cli_write_design_yaml(o->p, &res->best, path, &o->werr)) == GS_OK)
      cli_wrote_add(&o->wrote, "best.yaml");
    if (o->wst == GS_OK && (o->wst = study_write_config(o->p, dir, &o->werr)) == GS_OK)
      cli_wrote_add(&o->wrote, "config.json");
  }
  if (o->write_out && o->wst == GS_OK && complete)
    o->wst = optimise_final_commit(&res->best, dir, &fin, o->logf, &o->wrote, &o->werr);
  optimise_final_free(&fin);
  if (o->write_out && o->wst == GS_OK &&
      (o->wst = report_write(dir, &o->werr)) == GS_OK)
    cli_wrote_add(&o->wrote, "report.html");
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
    optimise_ctx x = {o->p, &q->c, o->dir, o->store, o->cjs, o->logf, q->jobs, o->stop,
                      o->ev.point_fn, o->ev.point_ctx, o->ev.static_fn,
                      use_test ? 0x7e57f00d7e57f00dULL : 0ULL, use_test, o->design_run,
                      &o->wrote, on_progress, on_log, &o->cb, o->cb.pg.tty && o->cb.pg.enabled,
                      &o->cb.pg};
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
  int write_ok = o->write_out && o->wst == GS_OK;
  if (res->found) {
    printf("best design: n = %d, H = %.4f mm, H' = %.4f mm, alpha = %.4f deg%s\n", res->best.n,
           res->best.H * 1e3, res->best.Hp * 1e3, res->best.alpha * 180.0 / GS_PI,
           res->feasible ? "" : " (INFEASIBLE: no feasible design found)");
    printf("objective: %.4f dB (%s); %d evaluations, %d simulations, %d served from the store\n",
           res->objective, res->stop_reason, res->evaluations, res->simulations, res->served);
    if (write_ok) {
      printf("results in %s/%s\n", dir,
             o->st == GS_OK ? "" : " (incomplete: this run did not finish; resume it)");
    } else if (!o->write_out) {
      printf("results in %s/ left as they were (this run did not complete)\n", dir);
    }
  }
  cli_wrote_print(dir, &o->wrote);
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
