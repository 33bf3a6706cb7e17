/*
 * test_rel26.c - the failure paths of issue 26: an interrupted or failed
 * run never says it succeeded and no command overwrites another's results.
 * Each test names the item it covers: equal design bounds (3), the final
 * design run and the model-form spread all or nothing and resumable (1, 5),
 * "wrote" lines only for files written (2), the folder lock and the run
 * kind in simulate, report and sweep (4), default folder names (6), light
 * loads and extreme speeds (7), config checks before anything is created
 * (8), sweep --vary checks (9), an unreadable config (10), the travel stop
 * (11), and the minor ones (help text, echoed --set values, embedded NUL,
 * the time estimate).
 *
 * The binary comes from $GESOPT (set by `make test`; else
 * ./build/gesopt_test) and runs from the repository root.  The optimise
 * runs use the analytic objective (GESOPT_TEST_OBJECTIVE=1) for the stages
 * and, with GESOPT_TEST_DESIGN_RUN=1, the real simulator for the design run
 * and the spread, on the cut-down model of REL_CUT (4 slices, 12-revolution
 * cap, one envelope point).
 */
#include "helpers.h"
#include "cli/cli.h"
#include "io/config.h"
#include "optim/design.h"
#include "io/run_lock.h"
#include "optim/stage.h"
#include "optim/testfn.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define CFG "configs/default.yaml"
#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct r26_run {
  int status;      /* exit status, or 128 + signal */
  int timed_out;
  char *out, *err; /* captured, NUL-terminated      */
} r26_run;

static void r26_collect(r26_run *r, const char *dir)
{
  char o[512], e[512];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  r->out = helpers_slurp(o, NULL);
  r->err = helpers_slurp(e, NULL);
  if (!r->out) r->out = strdup("");
  if (!r->err) r->err = strdup("");
}

/* Run gesopt with ARGS; stdout / stderr into DIR (the test's scratch). */
static void r26_exec(r26_run *r, const char *dir, const char *const *args, double limit_s)
{
  pid_t pid = helpers_spawn(dir, args);
  r->status = helpers_wait(pid, limit_s, &r->timed_out);
  r26_collect(r, dir);
}

static void r26_free(r26_run *r)
{
  free(r->out);
  free(r->err);
  r->out = r->err = NULL;
}

static char *r26_tmpdir(void)
{
  char *t = strdup("/tmp/gs_r26_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  return t;
}

static void r26_rmrf(char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
  free(dir);
}

static int r26_exists(const char *dir, const char *name)
{
  char path[1024];
  struct stat sb;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return stat(path, &sb) == 0;
}

static char *r26_read(const char *dir, const char *name)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return helpers_slurp(path, NULL);
}

static json_t *r26_json(const char *dir, const char *name)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return json_load_file(path, 0, NULL);
}

/* The cut-down config of the issue: one envelope point, 4 slices, a
 * 12-revolution cap and a 2-revolution window; a small staged budget. */
static const char REL_CUT[] =
    "model:\n  slices: 4\n"
    "steady:\n  max_revolutions: 12\n  measure_revolutions: 2\n"
    "envelope:\n  points:\n    - {radial_load_N: 1000, speed_rpm: 10000, weight: 1}\n"
    "design:\n  n_min: 20\n  n_max: 23\n  screen_designs: 4\n  search_designs: 2\n"
    "  confirm_count: 1\n  confirm_measure_revolutions: 2\n";

/* DIR/cut.yaml with REL_CUT; its path in path. */
static void r26_cut(const char *dir, char *path, size_t len)
{
  snprintf(path, len, "%s/cut.yaml", dir);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fputs(REL_CUT, f);
  cr_assert_eq(fclose(f), 0);
}

/* ---- 3: equal design bounds fix the variable at the bound ---------------- */

Test(rel26, equal_bounds_fix_the_variable_at_the_bound, .timeout = 60)
{
  gs_params p;
  gs_error e;
  const char *sets[] = {"design.n_min=22", "design.n_max=22", "design.H_min_mm=0.5",
                        "design.H_max_mm=0.5"};
  cr_assert_eq(cfg_load(CFG, sets, 4, &p, &e), GS_OK, "%s", e.msg);
  opt_space s;
  cr_assert_eq(design_space_init(&p, &s, &e), GS_OK, "%s", e.msg);
  /* the config's ges.* is n 24, H 0.4 mm: the bound wins */
  cr_expect_eq(p.ges.arc_count, 24);
  cr_expect(s.fixed[OPT_N] && s.fixed[OPT_H]);
  cr_expect_eq(s.start.n, 22);
  cr_expect_eq(s.start.H, 0.5 * 1e-3, "H %.17g", s.start.H);
  cr_expect_eq(s.nfree, 2);
  cr_expect_eq(s.free_var[0], OPT_HP);
  cr_expect_eq(s.free_var[1], OPT_ALPHA);

  /* end to end: every design the optimiser evaluated has n 22, H 0.5 */
  char *dir = r26_tmpdir();
  char out[600];
  snprintf(out, sizeof out, "%s/run", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r26_run r;
  r26_exec(&r, dir,
           ARGS("optimise", CFG, "--out", out, "--quiet", "--set", "design.n_min=22", "--set",
                "design.n_max=22", "--set", "design.H_min_mm=0.5", "--set", "design.H_max_mm=0.5",
                "--set", "design.form_spread=false"),
           60.0);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  cr_assert_eq(r.status, 0, "%s", r.err);
  char *h = r26_read(out, "history.csv");
  cr_assert_not_null(h);
  int rows = 0;
  for (char *line = strchr(h, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
    int idx, n;
    double H;
    cr_assert_eq(sscanf(line + 1, "%d,%d,%lf", &idx, &n, &H), 3, "%.80s", line + 1);
    /* the seed's design (n 24, H 0.4) is evaluated as the verdict's
     * reference, outside the box: its row says so */
    char *eol = strchr(line + 1, '\n');
    if (eol) *eol = '\0';
    int seed = strstr(line + 1, "\"seed reference\"") != NULL;
    if (eol) *eol = '\n';
    if (seed) continue;
    cr_expect_eq(n, 22, "row %d: n %d", idx, n);
    cr_expect_eq(H, 0.5, "row %d: H %g", idx, H);
    rows++;
  }
  cr_expect_gt(rows, 3);
  free(h);
  r26_free(&r);
  r26_rmrf(dir);
}

/* ---- 6: default folder names stay inside runs/ ----------------------------- */

Test(rel26, default_folder_is_sanitised, .timeout = 10)
{
  char out[512];
  cli_default_out("configs/default.yaml", out, sizeof out);
  cr_expect_str_eq(out, "runs/default");
  /* "...yaml": the stem ".." named the current folder */
  cli_default_out("...yaml", out, sizeof out);
  cr_expect_str_eq(out, "runs/__");
  cli_default_out("/tmp/..yaml", out, sizeof out);
  cr_expect_str_eq(out, "runs/_");
  cli_default_out("a b;c$(x).yaml", out, sizeof out);
  cr_expect_str_eq(out, "runs/a_b_c__x_");
  cli_default_out(".hidden.yaml", out, sizeof out);
  cr_expect_str_eq(out, "runs/_hidden");
  cli_default_out("dir/", out, sizeof out);
  cr_expect_str_eq(out, "runs/run");
}

/* ---- 10: an unreadable config gives one error: the file and why ------------ */

Test(rel26, unreadable_config_one_error, .timeout = 30)
{
  char *dir = r26_tmpdir();
  static const struct {
    const char *file, *why;
  } cases[] = {
    {"/nonexistent.yaml", "gesopt config: /nonexistent.yaml: cannot read: No such file or directory\n"},
    {"/tmp", "gesopt config: /tmp: cannot read: Is a directory\n"},
    {"/dev/zero", "gesopt config: /dev/zero: not a regular file (a character device)\n"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    r26_run r;
    r26_exec(&r, dir, ARGS("config", cases[i].file), 20.0);
    cr_expect_eq(r.status, 2, "%s: %d", cases[i].file, r.status);
    cr_expect_str_eq(r.err, cases[i].why);
    cr_expect_str_eq(r.out, "");
    r26_free(&r);
  }
  /* the same through simulate's loader (with a --set) */
  r26_run r;
  r26_exec(&r, dir, ARGS("simulate", "/nonexistent.yaml", "--set", "model.slices=4"), 20.0);
  cr_expect_eq(r.status, 2);
  cr_expect_str_eq(r.err, "gesopt simulate: /nonexistent.yaml: cannot read: No such file or "
                          "directory\n");
  r26_free(&r);
  r26_rmrf(dir);
}

/* ---- 8: config checks run before anything is created on disk --------------- */

Test(rel26, config_errors_before_anything_on_disk, .timeout = 60)
{
  char *dir = r26_tmpdir();
  r26_run r;
  /* gesopt config refuses what the optimiser would */
  /* the NLopt strategies' algorithms, where they are used */
  r26_exec(&r, dir, ARGS("config", CFG, "--set", "design.strategy=sweep", "--set",
                         "design.algorithm=LN_NOPE"), 20.0);
  cr_expect_eq(r.status, 2);
  cr_expect_not_null(strstr(r.err, "design.algorithm: unknown NLopt algorithm 'LN_NOPE'"), "%s",
                     r.err);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("config", CFG, "--set", "design.strategy=global", "--set",
                         "design.local_algorithm=GN_DIRECT_L"), 20.0);
  cr_expect_eq(r.status, 2);
  cr_expect_not_null(strstr(r.err, "design.local_algorithm: 'GN_DIRECT_L' is not a local"), "%s",
                     r.err);
  r26_free(&r);
  /* the staged strategy (the default) uses neither: the keys are accepted */
  r26_exec(&r, dir, ARGS("config", CFG, "--set", "design.algorithm=LN_NOPE"), 20.0);
  cr_expect_eq(r.status, 0, "%s", r.err);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("config", CFG, "--set", "design.screen_sample=grid", "--set",
                         "design.grid_levels=20"), 20.0);
  cr_expect_eq(r.status, 2);
  /* 17 values of n x 20^3 = 136000 */
  cr_expect_not_null(strstr(r.err, "grid: 136000 designs (at most 100000)"), "%s", r.err);
  r26_free(&r);

  /* optimise: refused with nothing created, and the corrected rerun runs */
  char out[600];
  snprintf(out, sizeof out, "%s/run", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  /* (the NLopt strategy's algorithm: a staged run uses none) */
  r26_exec(&r, dir, ARGS("optimise", CFG, "--out", out, "--quiet", "--set",
                         "design.strategy=sweep", "--set", "design.algorithm=LN_NOPE"), 20.0);
  cr_expect_eq(r.status, 2);
  cr_expect_not_null(strstr(r.err, "design.algorithm: unknown NLopt algorithm 'LN_NOPE'"), "%s",
                     r.err);
  struct stat sb;
  cr_expect_neq(stat(out, &sb), 0, "%s was created", out);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("optimise", CFG, "--out", out, "--quiet", "--set",
                         "design.form_spread=false"), 60.0);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  cr_expect_eq(r.status, 0, "%s", r.err);
  cr_expect(r26_exists(out, "best.json"));
  r26_free(&r);
  r26_rmrf(dir);
}

/* ---- 9: the sweep refuses a key varied twice and a key no simulation reads - */

Test(rel26, sweep_vary_checks, .timeout = 60)
{
  char *dir = r26_tmpdir();
  char out[600];
  snprintf(out, sizeof out, "%s/sweep", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r26_run r;
  r26_exec(&r, dir, ARGS("sweep", CFG, "--out", out, "--quiet", "--vary", "ges.arc_count=24",
                         "--vary", "ges.arc_count=25"), 20.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "--vary ges.arc_count: the key is varied twice (--vary 1 and "
                                   "2)"), "%s", r.err);
  struct stat sb;
  cr_expect_neq(stat(out, &sb), 0, "%s was created", out);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("sweep", CFG, "--out", out, "--quiet", "--vary", "design.n_min=10,12"),
           20.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "--vary design.n_min: no simulation reads design.*"), "%s",
                     r.err);
  cr_expect_neq(stat(out, &sb), 0, "%s was created", out);
  r26_free(&r);
  /* two different keys still run: 2 x 2 points */
  r26_exec(&r, dir, ARGS("sweep", CFG, "--out", out, "--quiet", "--support", "ges", "--vary",
                         "ges.arc_count=24,25", "--vary", "ges.beam_thickness_mm=0.4,0.5"),
           60.0);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  cr_expect_eq(r.status, 0, "%s", r.err);
  char *csv = r26_read(out, "sweep.csv");
  cr_assert_not_null(csv);
  int lines = 0;
  for (const char *c = csv; *c; c++) lines += *c == '\n';
  cr_expect_eq(lines, 5, "%s", csv); /* header + 4 points */
  free(csv);
  r26_free(&r);
  r26_rmrf(dir);
}

/* ---- 11: contact with the travel stop is reported ------------------------- */

Test(rel26, travel_stop_contact_is_reported, .timeout = 120)
{
  char *dir = r26_tmpdir();
  char cut[600], out[600];
  r26_cut(dir, cut, sizeof cut);
  snprintf(out, sizeof out, "%s/sim", dir);
  r26_run r;
  /* n = 4 beams at 1000 N: the groove closes (stop stiffness 1e9 N/m); the
   * modal ring with beam coupling runs a design on its stop 5 times faster
   * than the quasi-static ring, and the report is the same */
  r26_exec(&r, dir, ARGS("simulate", cut, "--quiet", "--set", "ges.arc_count=4", "--set",
                         "ring.flexure=modal", "--set", "ges.coupling=beam", "--out", out),
           100.0);
  cr_expect_eq(r.status, 0, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "ges: warning: the design rests on its travel stop"), "%s",
                     r.err);
  json_t *s = r26_json(out, "ges/summary.json");
  cr_assert_not_null(s);
  cr_expect(json_is_true(json_object_get(s, "travel_stop_contact")));
  double cl = json_real_value(json_object_get(s, "groove_closing_max_um"));
  double gap = json_real_value(json_object_get(s, "groove_gap_um"));
  cr_expect_eq(gap, 1200.0, "H' %g um", gap); /* ges.groove_gap_mm 1.2 */
  /* past H', but by little: the stop (1e9 N/m) carries the load, 1 um per
   * 1000 N on one beam end; 50 um would take 50 kN, 50 times F_r */
  cr_expect(cl > gap && cl < gap + 50.0, "closing %g um, H' %g um", cl, gap);
  json_decref(s);
  char *html = r26_read(out, "report.html");
  cr_assert_not_null(html);
  cr_expect_not_null(strstr(html, "<th>travel stop</th><td colspan=\"2\"><b>contact</b>"));
  free(html);
  r26_free(&r);

  /* the seed's design n = 24: no contact, and no warning */
  r26_exec(&r, dir, ARGS("simulate", cut, "--quiet", "--json"), 100.0);
  cr_expect_eq(r.status, 0, "%s", r.err);
  cr_expect_null(strstr(r.err, "travel stop"), "%s", r.err);
  json_t *j = json_loads(r.out, 0, NULL);
  cr_assert_not_null(j, "%s", r.out);
  cr_expect(json_is_false(json_object_get(j, "travel_stop_contact")));
  double cl24 = json_real_value(json_object_get(j, "groove_closing_max_um"));
  cr_expect(cl24 > 0.0 && cl24 < 100.0, "closing %g um", cl24);
  json_decref(j);
  r26_free(&r);
  r26_rmrf(dir);
}

/* ---- 4: every command that writes a folder takes its lock and keeps to its
 * own kind of run ------------------------------------------------------------ */

Test(rel26, folder_lock_and_run_kind, .timeout = 120)
{
  char *dir = r26_tmpdir();
  char out[600];
  snprintf(out, sizeof out, "%s/opt", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r26_run r;
  r26_exec(&r, dir, ARGS("optimise", CFG, "--out", out, "--quiet", "--set",
                         "design.form_spread=false"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r26_free(&r);
  json_t *pv = r26_json(out, "provenance.json");
  cr_assert_not_null(pv);
  cr_expect_str_eq(json_string_value(json_object_get(pv, "command")), "optimise");
  json_decref(pv);
  static const char *const kept[] = {"config.json", "provenance.json", "best.json",
                                     "history.csv", "report.html", NULL};
  char *before[8];
  for (int k = 0; kept[k]; k++) cr_assert_not_null(before[k] = r26_read(out, kept[k]));

  /* another kind of run into the optimise folder: refused, nothing written */
  r26_exec(&r, dir, ARGS("simulate", CFG, "--quiet", "--out", out, "--set", "model.slices=4"),
           60.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "holds a gesopt optimise run"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "name a fresh folder"), "%s", r.err);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("sweep", CFG, "--quiet", "--out", out, "--vary", "ges.arc_count=24,25"),
           60.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "holds a gesopt optimise run"), "%s", r.err);
  r26_free(&r);
  cr_expect(!r26_exists(out, "sweep.json") && !r26_exists(out, "ges/summary.json"));

  /* while another gesopt holds the folder: report and simulate refused */
  run_lock *held = NULL;
  gs_error e;
  cr_assert_eq(run_lock_acquire(out, "gesopt optimise", &held, NULL, &e), GS_OK, "%s", e.msg);
  r26_exec(&r, dir, ARGS("report", out), 30.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "in use by another gesopt"), "%s", r.err);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("simulate", CFG, "--quiet", "--out", out), 30.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "in use by another gesopt"), "%s", r.err);
  r26_free(&r);
  run_lock_release(held);

  /* free again: report DIR rewrites its own report from its own results */
  r26_exec(&r, dir, ARGS("report", out), 30.0);
  cr_expect_eq(r.status, 0, "%s", r.err);
  r26_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  for (int k = 0; kept[k]; k++) {
    char *now = r26_read(out, kept[k]);
    cr_assert_not_null(now);
    /* the report is drawn again; its results part is the same */
    if (strcmp(kept[k], "report.html") != 0)
      cr_expect_str_eq(now, before[k], "%s changed", kept[k]);
    free(now);
    free(before[k]);
  }
  r26_rmrf(dir);
}

/* ---- 1, 5: the design run and the spread: all or nothing, resumable, and
 * a spread only beside its own design --------------------------------------- */

/* Start gesopt with ARGS, wait until its stderr holds needle (or it ended),
 * then send it SIGTERM; wait for it and collect.  1 when the signal was
 * sent while it ran. */
static int r26_term_at(r26_run *r, const char *dir, const char *const *args, const char *needle,
                       double limit_s)
{
  pid_t pid = helpers_spawn(dir, args);
  char e[512];
  snprintf(e, sizeof e, "%s/stderr", dir);
  int sent = 0;
  const struct timespec tick = {0, 5 * 1000 * 1000};
  for (double waited = 0.0; waited < limit_s; waited += 0.005) {
    int ws;
    if (waitpid(pid, &ws, WNOHANG) == pid) {
      r->status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
      r->timed_out = 0;
      r26_collect(r, dir);
      return 0;
    }
    char *t = helpers_slurp(e, NULL);
    int seen = t && strstr(t, needle);
    free(t);
    if (seen) {
      kill(pid, SIGTERM);
      sent = 1;
      break;
    }
    nanosleep(&tick, NULL);
  }
  r->status = helpers_wait(pid, limit_s, &r->timed_out);
  r26_collect(r, dir);
  return sent;
}

static char *r26_design_of(const char *dir, const char *name)
{
  json_t *j = r26_json(dir, name);
  char *s = j ? json_dumps(json_object_get(j, "design"), JSON_COMPACT | JSON_SORT_KEYS) : NULL;
  json_decref(j);
  return s;
}

/* The final spread simulates the chosen design under every form for real,
 * the fe forms with an FE build: under ASan minutes, hence the limits. */
Test(rel26, final_runs_all_or_nothing_and_resumable, .timeout = 1200)
{
  char *dir = r26_tmpdir();
  char cut[600], out[600];
  r26_cut(dir, cut, sizeof cut);
  snprintf(out, sizeof out, "%s/opt", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DESIGN_RUN", "1", 1);
  r26_run r;

  /* a fresh run stopped in its design run (the rigid support's, or at the
   * latest in the spread): exit 1, interrupted, nothing of it in place */
  int sent = r26_term_at(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet"),
                         "design run 2/2", 200.0);
  cr_assert(sent, "the run ended before its design run: %d %s", r.status, r.err);
  cr_expect_eq(r.status, 1, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "interrupted"), "%s", r.err);
  cr_expect_not_null(strstr(r.out, "(incomplete"), "%s", r.out);
  json_t *b = r26_json(out, "best.json");
  cr_assert_not_null(b);
  cr_expect(json_is_true(json_object_get(b, "interrupted")));
  json_decref(b);
  cr_expect(!r26_exists(out, "ges") && !r26_exists(out, "rigid"));
  cr_expect(!r26_exists(out, "forms/forms.json"));
  cr_expect(r26_exists(out, "design-run.part/ges/run_key.json"));
  r26_free(&r);

  /* resumed: the staged GES run is served, the rest runs; complete */
  r26_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume"), 800.0);
  cr_assert_eq(r.status, 0, "%s%s", r.timed_out ? "timed out: " : "", r.err);
  cr_expect_not_null(strstr(r.err, "design run 1/2 (ges): served from"), "%s", r.err);
  cr_expect_null(strstr(r.err, "design run 1/2: the chosen design"), "%s", r.err);
  b = r26_json(out, "best.json");
  cr_expect(json_is_false(json_object_get(b, "interrupted")));
  json_decref(b);
  cr_expect(!r26_exists(out, "design-run.part"));
  char *d_best = r26_design_of(out, "best.json");
  char *d_forms = r26_design_of(out, "forms/forms.json");
  cr_assert(d_best && d_forms);
  cr_expect_str_eq(d_forms, d_best);
  r26_free(&r);
  char *sum = r26_read(out, "ges/summary.json"), *ts = r26_read(out, "ges/timeseries.csv");
  char *forms = r26_read(out, "forms/forms.json"), *best = r26_read(out, "best.json");
  cr_assert(sum && ts && forms && best);

  /* resumed once more: nothing simulated, the design runs left as they are */
  r26_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume"), 200.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "design run 1/2 (ges): served from"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "design run 2/2 (rigid): served from"), "%s", r.err);
  char *t = r26_read(out, "ges/summary.json");
  cr_expect_str_eq(t, sum);
  free(t);
  t = r26_read(out, "ges/timeseries.csv");
  cr_expect_str_eq(t, ts);
  free(t);
  t = r26_read(out, "forms/forms.json");
  cr_expect_str_eq(t, forms);
  free(t);
  cr_expect_null(strstr(r.err, "wrote " ) ? strstr(strstr(r.err, "wrote "), "ges/summary.json")
                                          : NULL, "%s", r.err);
  r26_free(&r);
  /* best.json is rewritten by every completed resume (its stage timings) */
  free(best);
  best = r26_read(out, "best.json");
  cr_assert_not_null(best);

  /* another design (n fixed at 20) stopped in its design run: the
   * completed outputs stay as they were, byte for byte */
  sent = r26_term_at(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume", "--set",
                                   "design.n_min=20", "--set", "design.n_max=20"),
                     "design run 1/2: the chosen design", 200.0);
  cr_assert(sent, "%d %s", r.status, r.err);
  cr_expect_eq(r.status, 1, "%s", r.err);
  cr_expect_not_null(strstr(r.out, "left as they were"), "%s", r.out);
  static const char *const names[] = {"ges/summary.json", "forms/forms.json", "best.json"};
  char *const was[] = {sum, forms, best};
  for (int k = 0; k < 3; k++) {
    t = r26_read(out, names[k]);
    cr_expect(t && strcmp(t, was[k]) == 0, "%s replaced by an interrupted run", names[k]);
    free(t);
  }
  r26_free(&r);

  /* that design completed without a spread: the old design's spread goes
   * and the report shows none */
  r26_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume", "--set",
                         "design.n_min=20", "--set", "design.n_max=20", "--set",
                         "design.form_spread=false"), 200.0);
  cr_expect_eq(r.status, 0, "%s", r.err);
  b = r26_json(out, "best.json");
  cr_expect_eq(json_integer_value(json_object_get(json_object_get(b, "design"), "arc_count")), 20);
  json_decref(b);
  cr_expect(!r26_exists(out, "forms/forms.json"), "a stale spread was left");
  t = r26_read(out, "ges/run_key.json");
  cr_expect(t && strstr(t, "\"arc_count\":20"), "%s", t);
  free(t);
  t = r26_read(out, "report.html");
  cr_expect(t && !strstr(t, "<h3 id=\"forms\">"), "the report shows a spread");
  free(t);
  r26_free(&r);
  unsetenv("GESOPT_TEST_DESIGN_RUN");
  unsetenv("GESOPT_TEST_OBJECTIVE");
  free(sum);
  free(ts);
  free(forms);
  free(best);
  free(d_best);
  free(d_forms);
  r26_rmrf(dir);
}

/* ---- 2: a failed write exits 1 and the "wrote" line names only what was
 * written ------------------------------------------------------------------- */

/* The "wrote ..." line of err (NUL-terminated copy, malloc'ed), or NULL. */
static char *r26_wrote_line(const char *err)
{
  const char *w = strstr(err, "wrote ");
  if (!w) return NULL;
  size_t n = strcspn(w, "\n");
  char *s = malloc(n + 1);
  cr_assert_not_null(s);
  memcpy(s, w, n);
  s[n] = '\0';
  return s;
}

Test(rel26, failed_write_exits_1_and_is_not_listed, .timeout = 120)
{
  char *dir = r26_tmpdir();
  char out[600], path[700];
  snprintf(out, sizeof out, "%s/opt", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r26_run r;
  r26_exec(&r, dir, ARGS("optimise", CFG, "--out", out, "--quiet", "--set",
                         "design.form_spread=false"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  char *w = r26_wrote_line(r.err);
  cr_assert_not_null(w, "%s", r.err);
  cr_expect_not_null(strstr(w, "/best.json"), "%s", w);
  cr_expect_not_null(strstr(w, "/report.html"), "%s", w);
  free(w);
  r26_free(&r);
  /* report.html cannot be replaced (a folder of that name) */
  snprintf(path, sizeof path, "%s/report.html", out);
  cr_assert_eq(unlink(path), 0);
  cr_assert_eq(mkdir(path, 0700), 0);
  r26_exec(&r, dir, ARGS("optimise", CFG, "--out", out, "--quiet", "--resume", "--set",
                         "design.form_spread=false"), 60.0);
  cr_expect_eq(r.status, 1, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "report.html"), "%s", r.err);
  w = r26_wrote_line(r.err);
  cr_assert_not_null(w, "%s", r.err);
  cr_expect_null(strstr(w, "report.html"), "%s", w);
  cr_expect_null(strstr(w, "summary.json"), "%s", w); /* no design run here */
  cr_expect_not_null(strstr(w, "/best.json"), "%s", w);
  free(w);
  r26_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r26_rmrf(dir);
}

/* ---- 7: light loads and speeds the start cannot solve are refused at
 * input; a point penalised in the objective is named in the verdict, which
 * compares like with like ---------------------------------------------------- */

Test(rel26, unsolvable_point_refused_at_input, .timeout = 200)
{
  char *dir = r26_tmpdir();
  char cut[600];
  r26_cut(dir, cut, sizeof cut);
  r26_run r;
  /* 5 N at 10000 r/min: Newton of the start does not converge ("residual
   * 0.1 of F_r" before); refused with the lowest load that solves */
  r26_exec(&r, dir, ARGS("simulate", cut, "--quiet", "--fr", "5"), 120.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  const char *m = strstr(r.err, "the lowest load it solves at this speed is about ");
  cr_expect_not_null(m, "%s", r.err);
  if (m) {
    double f = strtod(m + strlen("the lowest load it solves at this speed is about "), NULL);
    /* on the 50 % ladder from 5 N, and solving there: `static` converges */
    cr_expect(f > 5.0 && f < 1000.0, "%g", f);
    char fa[32];
    snprintf(fa, sizeof fa, "%.3g", f);
    r26_run s;
    r26_exec(&s, dir, ARGS("static", cut, "--fr", fa), 60.0);
    cr_expect_eq(s.status, 0, "static at %s N: %s", fa, s.err);
    r26_free(&s);
  }
  cr_expect_null(strstr(r.err, "Newton did not converge"), "%s", r.err);
  r26_free(&r);
  /* a speed too high for the start: refused with the highest that solves */
  r26_exec(&r, dir, ARGS("simulate", cut, "--quiet", "--speed", "200000"), 120.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "200000 r/min (GES support): the model's start"), "%s", r.err);
  r26_free(&r);
  r26_rmrf(dir);
}

Test(rel26, verdict_names_penalised_points_like_with_like, .timeout = 60)
{
  gs_params p;
  gs_error e;
  const char *sets[] = {"design.n_min=20", "design.n_max=23", "design.screen_designs=4",
                        "design.search_designs=2", "design.confirm_count=1"};
  cr_assert_eq(cfg_load(CFG, sets, 5, &p, &e), GS_OK, "%s", e.msg);
  p.envelope.count = 2;
  p.envelope.point[0] = (envelope_point){1000.0, 6000.0 * M_PI / 30.0, 1.0};
  p.envelope.point[1] = (envelope_point){1000.0, 14000.0 * M_PI / 30.0, 1.0};
  /* the GES is not steady above 10000 r/min (every design) */
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  tc.fail_Hp_above = 1e-9;
  tc.fail_speed_above = 10000.0 * M_PI / 30.0;
  char *dir = r26_tmpdir();
  stage_setup s;
  memset(&s, 0, sizeof s);
  s.base = &p;
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.static_fn = testfn_static;
  s.store_dir = dir;
  s.jobs = 1;
  stage_run *run = NULL;
  cr_assert_eq(stage_create(&s, &run, &e), GS_OK, "%s", e.msg);
  stage_result *res = calloc(1, sizeof *res);
  cr_assert_not_null(res);
  cr_assert_eq(stage_solve(run, res, &e), GS_OK, "%s", e.msg);
  cr_assert(res->found);
  cr_expect_eq(res->left_out, 1);
  cr_expect_str_eq(res->left_out_points, "1000 N / 14000 r/min (GES)");
  /* like with like: the chosen design and the rigid support over the one
   * point steady on both, each the level itself (energy mean of one) */
  const opt_design *b = &res->best;
  double g = testfn_level(b->n, b->H, b->Hp, b->alpha, 1000.0, 6000.0 * M_PI / 30.0);
  gs_params q = p;
  q.model.support = SUPPORT_RIGID;
  q.operating.radial_load = 1000.0;
  q.operating.speed = 6000.0 * M_PI / 30.0;
  sim_result sr;
  testfn_ctx t2;
  memset(&t2, 0, sizeof t2);
  cr_assert_eq(testfn_point(&t2, &q, &sr, &e), GS_OK);
  cr_expect(fabs(res->verdict_objective - g) < 1e-9, "%.12g vs %.12g", res->verdict_objective, g);
  cr_expect(fabs(res->rigid_objective - sr.level_dB) < 1e-9, "%.12g vs %.12g",
            res->rigid_objective, sr.level_dB);
  cr_expect(fabs(res->diff_dB - (g - sr.level_dB)) < 1e-9);
  /* the objective carries the penalty: above the like-with-like level */
  cr_expect_gt(res->nominal, res->verdict_objective + 1.0);
  stage_destroy(run);
  free(res);
  r26_rmrf(dir);
}

/* ---- minor: help text, long values, embedded NUL, the time estimate ------- */

Test(rel26, minor_items, .timeout = 60)
{
  char *dir = r26_tmpdir();
  r26_run r;
  /* --help says what a store without --resume does: it is refused */
  r26_exec(&r, dir, ARGS("optimise", "--help"), 10.0);
  cr_expect_eq(r.status, 0);
  cr_expect_null(strstr(r.out, "still reused"), "%s", r.out);
  cr_expect_not_null(strstr(r.out, "store is refused"), "%s", r.out);
  r26_free(&r);

  /* a 100 KB value is echoed clipped, once */
  char *big = malloc(100001);
  cr_assert_not_null(big);
  memset(big, 'x', 100000);
  big[100000] = '\0';
  char *vary = malloc(100020);
  cr_assert_not_null(vary);
  snprintf(vary, 100020, "ges.arc_count=%s", big);
  static const char *const cmds[][3] = {{"simulate", "--fr", NULL}, {"sweep", "--vary", NULL}};
  for (int k = 0; k < 2; k++) {
    r26_exec(&r, dir, ARGS(cmds[k][0], CFG, cmds[k][1], k ? vary : big), 20.0);
    cr_expect_eq(r.status, 2, "%s", cmds[k][0]);
    cr_expect_lt(strlen(r.err), 600, "%s: %zu bytes on stderr", cmds[k][0], strlen(r.err));
    cr_expect_not_null(strstr(r.err, "xxx..."), "%.300s", r.err);
    r26_free(&r);
  }
  free(big);
  free(vary);

  /* a key with an embedded NUL is not the key before it */
  static const char nulkey[] = "model:\n  \"support\\0junk\": rigid\n";
  gs_params p;
  gs_error e;
  cr_expect_eq(cfg_load_buffer("nul.yaml", nulkey, sizeof nulkey - 1, NULL, 0, &p, &e),
               GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "embedded NUL"), "%s", e.msg);
  static const char nulval[] = "model:\n  support: \"ges\\0junk\"\n";
  cr_expect_eq(cfg_load_buffer("nul.yaml", nulval, sizeof nulval - 1, NULL, 0, &p, &e),
               GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "a string with an embedded NUL"), "%s", e.msg);

  /* 10 r/min: the cap is 1000 times the simulated time at 10000 r/min
   * (the cage revolution scales with 1 / speed); said before the run */
  r26_exec(&r, dir, ARGS("simulate", CFG, "--quiet", "--speed", "10", "--set",
                         "steady.max_revolutions=1.5", "--set", "steady.measure_revolutions=0.5",
                         "--set", "solver.max_steps=10"),
           30.0);
  cr_expect_not_null(strstr(r.err, "note: at 10 r/min a run may simulate up to"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "1000 times the"), "%s", r.err);
  r26_free(&r);
  r26_exec(&r, dir, ARGS("simulate", CFG, "--quiet", "--speed", "9000", "--set",
                         "solver.max_steps=10"), 30.0);
  cr_expect_null(strstr(r.err, "note: at"), "%s", r.err);
  r26_free(&r);
  r26_rmrf(dir);
}
