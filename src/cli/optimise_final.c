/*
 * optimise_final.c - the tail of `gesopt optimise` (optimise_final.h): the
 * final runs of a completed search (the design run into
 * DIR/design-run.part, then DIR/ges and DIR/rigid; the model-form spread
 * into DIR/forms), the outputs of either strategy written once, and the
 * lines of the run's end.
 */
#include "cli/optimise_final.h"
#include "base/alloc.h"
#include "base/units.h"
#include "io/fileio.h"
#include "io/sim_hash.h"
#include "optim/opt.h"
#include "optim/par.h"
#include "report/report.h"
#include "solve/sim.h"
#include "studies/forms.h"
#include "studies/study.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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
  if (st == GS_OK && f->verdict_done)
    printf("design run at one operating point (F_r = %.6g N, %.6g r/min, %.4g-revolution window): "
           "GES %.2f dB, rigid %.2f dB re 9.81e-3 m/s^2: the chosen design is %s (%s/ges, %s/rigid)\n",
           f->load, f->speed_rpm, f->window, f->level[0], f->level[1], f->v.words, dir, dir);
  if (st == GS_OK && f->ran && f->forms_line[0]) fputs(f->forms_line, stdout);
  return st;
}

gs_status optimise_final_json(optimise_final *f, json_t *best, gs_error *err)
{
  if (!f->ran || !(f->staged[0] || f->current[0])) return GS_OK;
  /* the one operating point at the config's window: its verdict by the
   * verdict module, into best.json's design_run (the report shows it
   * second, labelled as one point) */
  verdict_make(f->level[0] - f->level[1],
               verdict_difference_scatter(f->level_scatter, f->window), "the rigid support", &f->v);
  f->verdict_done = 1;
  json_t *dr = json_object();
  if (!dr) return GS_FAIL(err, GS_ENOMEM, "best.json: out of memory");
  json_object_set_new(dr, "radial_load_N", json_real(f->load));
  json_object_set_new(dr, "speed_rpm", json_real(f->speed_rpm));
  json_object_set_new(dr, "window_revolutions", json_real(f->window));
  json_object_set_new(dr, "slices", json_integer(f->slices));
  json_object_set_new(dr, "level_dB", opt_json_real(f->level[0]));
  json_object_set_new(dr, "rigid_level_dB", opt_json_real(f->level[1]));
  json_object_set_new(dr, "verdict", verdict_json(&f->v));
  if (json_object_set_new(best, "design_run", dr) != 0)
    return GS_FAIL(err, GS_ENOMEM, "best.json: out of memory");
  return GS_OK;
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

gs_status optimise_tail_write(const optimise_tail *t, gs_status *st, gs_error *err,
                              int *write_out, gs_error *werr)
{
  char path[4200];
  optimise_final fin;
  memset(&fin, 0, sizeof fin);
  int complete = *st == GS_OK, final_failed = 0;
  /* the design run at the config's own fidelity (its slices and window:
   * what `gesopt simulate DIR/best.yaml` gives); interrupted or failed
   * there, the run is */
  if (complete && t->found && t->final_runs) {
    gs_status fs = optimise_final_run(t->p, t->best, t->dir, t->jobs, t->stop, t->log, t->pg,
                                      &fin, err);
    if (fs != GS_OK) {
      *st = fs;
      complete = 0;
      final_failed = fs != GS_EINTR;
      *t->interrupted = 1; /* best.json: not a completed result */
      /* nor an "ok" one (a full disk, say, stopped the design run) */
      if (final_failed) {
        const char *why = err->msg;
        const size_t nl = strcspn(why, "\n");
        snprintf(t->status, t->status_len, "incomplete: the design run failed: %.*s",
                 (int)(nl < 80 ? nl : 80), why);
      }
    }
  }
  /* outputs are replaced only by a run that completed (or, not completed,
   * when DIR holds no completed result yet): a failed or interrupted resume
   * never clobbers a finished best.json, history.csv or report.html */
  *write_out = t->found && (complete || ((*st == GS_EINTR || final_failed) &&
                                         !cli_has_complete_result(t->dir)));
  gs_status wst = GS_OK;
  if (*write_out) {
    snprintf(path, sizeof path, "%s/history.csv", t->dir);
    if ((wst = t->write_history(t->ctx, path, werr)) == GS_OK) cli_wrote_add(t->wrote, "history.csv");
    /* best.json: one object, the design run added, written once */
    json_t *bj = wst == GS_OK ? t->best_json(t->ctx, werr) : NULL;
    if (wst == GS_OK && !bj) wst = werr->code != GS_OK ? werr->code : GS_ENOMEM;
    if (wst == GS_OK && complete) wst = optimise_final_json(&fin, bj, werr);
    snprintf(path, sizeof path, "%s/best.json", t->dir);
    if (wst == GS_OK) {
      wst = opt_json_write(bj, path, werr); /* releases it */
      bj = NULL;
      if (wst == GS_OK) cli_wrote_add(t->wrote, "best.json");
    }
    json_decref(bj);
    snprintf(path, sizeof path, "%s/best.yaml", t->dir);
    if (wst == GS_OK && (wst = cli_write_design_yaml(t->p, t->best, path, werr)) == GS_OK)
      cli_wrote_add(t->wrote, "best.yaml");
    if (wst == GS_OK && (wst = study_write_config(t->p, t->dir, werr)) == GS_OK)
      cli_wrote_add(t->wrote, "config.json");
  }
  /* the final runs go in only beside the results they belong to */
  if (*write_out && wst == GS_OK && complete)
    wst = optimise_final_commit(t->best, t->dir, &fin, t->log, t->wrote, werr);
  optimise_final_free(&fin);
  if (t->skipped) {
    fprintf(stderr, "gesopt optimise: %s\n", t->skipped);
    if (t->log && t->skipped_log) fprintf(t->log, "%s\n", t->skipped_log);
  }
  if (*write_out && wst == GS_OK && (wst = report_write(t->dir, werr)) == GS_OK)
    cli_wrote_add(t->wrote, "report.html");
  if (wst != GS_OK) {
    cli_report("optimise", werr);
    fprintf(stderr, "gesopt optimise: the results were not written completely; the store %s/"
                    "%s holds every evaluation (resume to write them)\n", t->dir, t->stores);
  }
  return wst;
}

void optimise_print_results(const char *dir, gs_status st, int write_out, gs_status wst)
{
  if (write_out && wst == GS_OK)
    printf("results in %s/%s\n", dir,
           st == GS_OK ? "" : " (incomplete: this run did not finish; resume it)");
  else if (!write_out)
    printf("results in %s/ left as they were (this run did not complete)\n", dir);
}

int optimise_print_end(const cli_common *c, const char *dir, int jobs, const char *stores,
                       gs_status st, const gs_error *err)
{
  if (st == GS_EINTR) {
    fprintf(stderr, "gesopt optimise: interrupted; everything done so far is in %s/%s\n"
                    "gesopt optimise: resume with: gesopt optimise ",
            dir, stores);
    cli_print_shell_word(stderr, c->file);
    fputs(" --out ", stderr);
    cli_print_shell_word(stderr, dir);
    fputs(" --resume", stderr);
    for (int i = 0; i < c->nsets; i++) {
      fputs(" --set ", stderr);
      cli_print_shell_word(stderr, c->sets[i]);
    }
    if (jobs > 1) fprintf(stderr, " --jobs %d", jobs);
    fputc('\n', stderr);
    return 1;
  }
  if (st != GS_OK) {
    int rc = cli_report("optimise", err);
    fprintf(stderr, "gesopt optimise: the run failed; the results in %s/ were not replaced\n", dir);
    return rc;
  }
  return CLI_GO;
}
