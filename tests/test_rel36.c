/*
 * test_rel36.c - the failure paths of issue 36: no command destroys what it
 * did not make, every run folder can be continued, and no result is paired
 * with another run's.  Each test names the item it covers: --ross PATH (1),
 * a store without a recorded run (2), all or nothing outputs (3), no
 * result paired with another run's (4), an optimise run's subfolders
 * (5), points stored as they finish (6), what the store serves (7), the
 * design run's bits on resume (8), the interrupted report (9), a damaged
 * best.json (10), the light-load start check (11), travel-stop contact
 * (12), config error origins (13), rotor positions (14), sweep of rotor.*
 * (15), stiffness exit codes (16), resume with changed design settings
 * (17), config round trip (18) and the minor ones (19).
 *
 * The binary comes from $GESOPT (set by `make test`; else
 * ./build/gesopt_test) and runs from the repository root.  Every test
 * works in its own mkdtemp folder and never names a path outside it as an
 * output (a reverted fix must not be able to replace a device node or a
 * config of the repository).
 */
#include "helpers.h"
#include "io/config.h"
#include "io/sim_hash.h"
#include "optim/store.h"
#include "solve/rotor_chain.h"
#include "studies/forms.h"
#include "studies/study_impl.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <sqlite3.h>
#include <time.h>
#include <unistd.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct r36_run {
  int status;      /* exit status, or 128 + signal */
  char *out, *err; /* captured, NUL-terminated      */
} r36_run;

/* Run gesopt with ARGS; stdout / stderr into DIR (the test's scratch). */
static void r36_exec(r36_run *r, const char *dir, const char *const *args, double limit_s)
{
  int to;
  r->status = helpers_wait(helpers_spawn(dir, args), limit_s, &to);
  cr_assert_eq(to, 0, "%s timed out", args[0]);
  char o[512], e[512];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  r->out = helpers_slurp(o, NULL);
  r->err = helpers_slurp(e, NULL);
  if (!r->out) r->out = strdup("");
  if (!r->err) r->err = strdup("");
}

static void r36_free(r36_run *r)
{
  free(r->out);
  free(r->err);
  r->out = r->err = NULL;
}

static char *r36_tmpdir(void)
{
  char *t = strdup("/tmp/gs_r36_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  return t;
}

static void r36_rmrf(char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "chmod -R u+w %s 2>/dev/null; rm -rf %s", dir, dir);
  cr_expect_eq(system(cmd), 0);
  free(dir);
}

/* Copy file SRC to DST (the test's own config, so a reverted fix can only
 * damage the copy). */
static void r36_copy(const char *src, const char *dst)
{
  size_t n;
  char *s = helpers_slurp(src, &n);
  cr_assert_not_null(s, "%s", src);
  FILE *f = fopen(dst, "w");
  cr_assert_not_null(f, "%s", dst);
  cr_assert_eq(fwrite(s, 1, n, f), n);
  cr_assert_eq(fclose(f), 0);
  free(s);
}

/* Item 1: --ross PATH writes a new or an existing plain file only; the
 * config being read, a FIFO, a folder, a missing folder and '' are bad
 * usage naming --ross, and leave what is there as it was. */
Test(rel36, ross_refuses_what_it_must_not_replace)
{
  char *dir = r36_tmpdir();
  char cfg[512], alias[512], fifo[512], sub[512], missing[512], plain[512];
  snprintf(cfg, sizeof cfg, "%s/rotor.yaml", dir);
  snprintf(alias, sizeof alias, "%s/./rotor.yaml", dir);
  snprintf(fifo, sizeof fifo, "%s/fifo.toml", dir);
  snprintf(sub, sizeof sub, "%s/sub", dir);
  snprintf(missing, sizeof missing, "%s/no/such/x.toml", dir);
  snprintf(plain, sizeof plain, "%s/ges.toml", dir);
  r36_copy("configs/rotor.yaml", cfg);
  size_t before_len;
  char *before = helpers_slurp(cfg, &before_len);
  cr_assert_eq(mkfifo(fifo, 0644), 0);
  cr_assert_eq(mkdir(sub, 0755), 0);
  const char *bad[] = {cfg, alias, fifo, sub, missing, ""};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    r36_run r;
    r36_exec(&r, dir, ARGS("stiffness", cfg, "--ross", bad[i]), 30.0);
    cr_expect_eq(r.status, 2, "--ross '%s': exit %d: %s", bad[i], r.status, r.err);
    cr_expect_not_null(strstr(r.err, "--ross"), "--ross '%s': %s", bad[i], r.err);
    cr_expect_eq(r.out[0], '\0', "--ross '%s' printed: %s", bad[i], r.out);
    r36_free(&r);
  }
  size_t after_len;
  char *after = helpers_slurp(cfg, &after_len);
  cr_expect(after_len == before_len && memcmp(before, after, before_len) == 0,
            "the config was changed");
  struct stat st;
  cr_expect(stat(fifo, &st) == 0 && S_ISFIFO(st.st_mode), "the FIFO was replaced");
  cr_expect(stat(sub, &st) == 0 && S_ISDIR(st.st_mode), "the folder was replaced");
  free(before);
  free(after);
  /* a plain file, new and then existing, is written */
  for (int k = 0; k < 2; k++) {
    r36_run r;
    r36_exec(&r, dir, ARGS("stiffness", cfg, "--ross", plain), 30.0);
    cr_expect_eq(r.status, 0, "%s", r.err);
    cr_expect_not_null(strstr(r.out, "ROSS bearing element written"), "%s", r.out);
    r36_free(&r);
    char *t = helpers_slurp(plain, NULL);
    cr_expect(t && strstr(t, "[BearingElement_GES]"), "%s", t ? t : "(none)");
    free(t);
  }
  r36_rmrf(dir);
}

/* Item 1: a read-only folder is refused before any work (exit 2, --ross),
 * also for root (the test drops to an unprivileged user). */
Test(rel36, ross_read_only_folder)
{
  helpers_drop_root();
  char *dir = r36_tmpdir();
  char cfg[512], ro[512], target[512];
  snprintf(cfg, sizeof cfg, "%s/rotor.yaml", dir);
  snprintf(ro, sizeof ro, "%s/ro", dir);
  snprintf(target, sizeof target, "%s/ro/ges.toml", dir);
  r36_copy("configs/rotor.yaml", cfg);
  cr_assert_eq(mkdir(ro, 0555), 0);
  r36_run r;
  r36_exec(&r, dir, ARGS("stiffness", cfg, "--ross", target), 30.0);
  cr_expect_eq(r.status, 2, "exit %d: %s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "--ross"), "%s", r.err);
  cr_expect_eq(r.out[0], '\0', "%s", r.out);
  r36_free(&r);
  r36_rmrf(dir);
}

/* Write LEN bytes of DATA to PATH (a test fixture). */
static void r36_put(const char *path, const char *data, size_t len)
{
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f, "%s", path);
  cr_assert_eq(fwrite(data, 1, len, f), len);
  cr_assert_eq(fclose(f), 0);
}

/* Item 2: a store that holds no recorded run (an empty file, or the schema
 * with no evaluation and no point: a start cut short) counts as absent for
 * a fresh open and for a resume; a store with a point is still refused
 * without a resume, a foreign database is still refused and left as it
 * was. */
Test(rel36, store_without_a_run_counts_as_absent)
{
  char *dir = r36_tmpdir();
  char path[512];
  snprintf(path, sizeof path, "%s/store.sqlite", dir);
  const unsigned long long h = 0x5eed0fa11edc0deULL;
  gs_error e;
  opt_store *s = NULL;
  for (int resume = 0; resume < 2; resume++) {
    r36_put(path, "", 0);
    cr_assert_eq(store_open(path, resume, h, "{}", 1000, &s, &e), GS_OK, "empty, resume %d: %s",
                 resume, e.msg);
    cr_expect_eq(store_started_afresh(s), 1);
    store_destroy(s);
    /* the schema without the run's row: a start cut short between the two */
    sqlite3 *db = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    cr_assert_eq(sqlite3_exec(db, "DELETE FROM runs;", NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(db);
    cr_assert_eq(store_open(path, resume, h, "{}", 1000, &s, &e), GS_OK,
                 "schema only, resume %d: %s", resume, e.msg);
    cr_expect_eq(store_started_afresh(s), 1);
    store_point pt;
    memset(&pt, 0, sizeof pt);
    pt.key.n = 24;
    pt.load = 1000.0;
    pt.speed = 1047.1975511965977;
    pt.support = SUPPORT_GES;
    pt.r.level_dB = 71.25;
    pt.r.steady = 1;
    cr_assert_eq(store_put_points(s, &pt, 1, &e), GS_OK, "%s", e.msg);
    store_destroy(s);
    /* a point recorded: a fresh open is refused, a resume continues it */
    cr_expect_eq(store_open(path, 0, h, "{}", 1000, &s, &e), GS_EINPUT);
    cr_expect_not_null(strstr(e.msg, "already exists"), "%s", e.msg);
    cr_assert_eq(store_open(path, 1, h, "{}", 1000, &s, &e), GS_OK, "%s", e.msg);
    cr_expect_eq(store_started_afresh(s), 0);
    store_point back;
    int found = 0;
    cr_expect_eq(store_find_point(s, &pt.key, pt.load, pt.speed, SUPPORT_GES, &back, &found, &e),
                 GS_OK);
    cr_expect(found && back.r.level_dB == 71.25);
    store_destroy(s);
    cr_assert_eq(unlink(path), 0);
  }
  /* a database with another table is not a store of ours: refused,
   * unchanged */
  sqlite3 *db = NULL;
  cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
  cr_assert_eq(sqlite3_exec(db, "CREATE TABLE other(x);", NULL, NULL, NULL), SQLITE_OK);
  sqlite3_close(db);
  size_t n0;
  char *before = helpers_slurp(path, &n0);
  cr_expect_eq(store_open(path, 1, h, "{}", 1000, &s, &e), GS_EINPUT);
  size_t n1;
  char *after = helpers_slurp(path, &n1);
  cr_expect(n0 == n1 && memcmp(before, after, n0) == 0, "the foreign database was changed");
  free(before);
  free(after);
  r36_rmrf(dir);
}

/* Item 2 end to end: optimise (fresh and --resume) and a sweep into a
 * folder whose store.sqlite is an empty file start afresh (exit 0). */
Test(rel36, commands_start_afresh_over_an_empty_store, .timeout = 120)
{
  char *dir = r36_tmpdir();
  char out[512], store[600];
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  const char *modes[] = {NULL, "--resume"};
  for (int k = 0; k < 2; k++) {
    snprintf(out, sizeof out, "%s/opt%d", dir, k);
    cr_assert_eq(mkdir(out, 0755), 0);
    snprintf(store, sizeof store, "%s/store.sqlite", out);
    r36_put(store, "", 0);
    r36_run r;
    r36_exec(&r, dir,
             ARGS("optimise", "configs/quick.yaml", "--out", out, "--quiet", "--set",
                  "design.form_spread=false", modes[k]),
             60.0);
    cr_expect_eq(r.status, 0, "optimise %s: exit %d: %s", modes[k] ? modes[k] : "", r.status, r.err);
    cr_expect_not_null(strstr(r.err, "started afresh"), "%s", r.err);
    r36_free(&r);
    char best[700];
    snprintf(best, sizeof best, "%s/best.json", out);
    cr_expect_eq(access(best, F_OK), 0, "no best.json after optimise %s", modes[k] ? modes[k] : "");
  }
  snprintf(out, sizeof out, "%s/sweep", dir);
  cr_assert_eq(mkdir(out, 0755), 0);
  snprintf(store, sizeof store, "%s/store.sqlite", out);
  r36_put(store, "", 0);
  r36_run r;
  r36_exec(&r, dir,
           ARGS("sweep", "configs/quick.yaml", "--vary", "ges.arc_count=20,22", "--out", out,
                "--quiet"),
           60.0);
  cr_expect_eq(r.status, 0, "sweep: exit %d: %s", r.status, r.err);
  r36_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);
}

/* The md5 of every file under DIR but the lock and the stores (what a
 * run's result files are), as one string "path sum\n..." (malloc'ed). */
static char *r36_sums(const char *dir)
{
  char cmd[1200], out[700];
  snprintf(out, sizeof out, "%s.sums", dir);
  snprintf(cmd, sizeof cmd,
           "cd %s && find . -type f ! -name gesopt.lock ! -name 'store*.sqlite*' | sort | "
           "xargs md5sum > %s",
           dir, out);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  char *s = helpers_slurp(out, NULL);
  cr_assert_not_null(s);
  unlink(out);
  return s;
}

/* Item 3: a study refused after its folder was claimed (the store of
 * another model, exit 2) replaces no file of the completed run there: a
 * sweep, an envelope and a robust run each. */
Test(rel36, refused_studies_replace_nothing, .timeout = 120)
{
  char *dir = r36_tmpdir();
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  struct {
    const char *name;
    const char *const *first, *const *again;
  } cases[] = {
    {"sweep", ARGS("sweep", "configs/quick.yaml", "--vary", "ges.arc_count=20,22", "--quiet"),
     ARGS("sweep", "configs/quick.yaml", "--vary", "ges.arc_count=20,22", "--quiet", "--set",
          "model.slices=8")},
    {"envelope", ARGS("envelope", "configs/quick.yaml", "--loads", "800,1200", "--speeds",
                      "8000", "--quiet"),
     ARGS("envelope", "configs/quick.yaml", "--loads", "800,1200", "--speeds", "8000", "--quiet",
          "--set", "model.slices=8")},
    {"robust", ARGS("robust", "configs/quick.yaml", "--samples", "3", "--method", "none", "--quiet"),
     ARGS("robust", "configs/quick.yaml", "--samples", "3", "--method", "none", "--quiet", "--set",
          "model.slices=8")},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char out[512];
    snprintf(out, sizeof out, "%s/%s", dir, cases[i].name);
    const char *args[40];
    int n = 0;
    for (const char *const *a = cases[i].first; *a; a++) args[n++] = *a;
    args[n++] = "--out";
    args[n++] = out;
    args[n] = NULL;
    r36_run r;
    r36_exec(&r, dir, args, 60.0);
    cr_assert_eq(r.status, 0, "%s: %s", cases[i].name, r.err);
    r36_free(&r);
    /* the staged report shows the run's provenance (written before it) */
    char html[600];
    snprintf(html, sizeof html, "%s/report.html", out);
    char *h = helpers_slurp(html, NULL);
    cr_expect(h && !strstr(h, "no provenance.json"), "%s: the report has no provenance",
              cases[i].name);
    free(h);
    char *before = r36_sums(out);
    n = 0;
    for (const char *const *a = cases[i].again; *a; a++) args[n++] = *a;
    args[n++] = "--out";
    args[n++] = out;
    args[n] = NULL;
    r36_exec(&r, dir, args, 60.0);
    cr_expect_eq(r.status, 2, "%s again: exit %d: %s", cases[i].name, r.status, r.err);
    cr_expect_not_null(strstr(r.err, "another model"), "%s: %s", cases[i].name, r.err);
    r36_free(&r);
    char *after = r36_sums(out);
    cr_expect_str_eq(after, before, "%s: the completed run's files changed", cases[i].name);
    free(before);
    free(after);
  }
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);
}

#define SIM_CUT "--set", "model.slices=4", "--set", "steady.max_revolutions=12", "--set", \
                "steady.measure_revolutions=2"

/* Items 3 and 4 for simulate --out: a run stopped by SIGINT (not steady,
 * exit 1) replaces no file of the completed run in the folder; a GES run
 * at another operating point removes the rigid run it would otherwise be
 * paired with; a GES run at the same point keeps it. */
Test(rel36, simulate_out_all_or_nothing_and_no_stale_pair, .timeout = 180)
{
  char *dir = r36_tmpdir();
  char out[512], rigid[600];
  snprintf(out, sizeof out, "%s/sim", dir);
  snprintf(rigid, sizeof rigid, "%s/rigid/summary.json", out);
  r36_run r;
  r36_exec(&r, dir, ARGS("simulate", "configs/default.yaml", SIM_CUT, "--support", "both", "--out", out, "--quiet"), 90.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  char html[600];
  snprintf(html, sizeof html, "%s/report.html", out);
  char *h = helpers_slurp(html, NULL);
  cr_expect(h && !strstr(h, "no provenance.json"), "the simulate report has no provenance");
  free(h);
  /* the same point on the GES alone: the rigid run stays and is paired */
  r36_exec(&r, dir, ARGS("simulate", "configs/default.yaml", SIM_CUT, "--support", "ges", "--out", out, "--quiet"), 90.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "of this point"), "%s", r.err);
  r36_free(&r);
  cr_expect_eq(access(rigid, F_OK), 0, "the rigid run of the same point was removed");
  char *before = r36_sums(out);
  /* stopped early: a longer run, SIGINT after a second */
  pid_t pid = helpers_spawn(dir, ARGS("simulate", "configs/default.yaml", "--set",
                                      "model.slices=4", "--set", "steady.max_revolutions=60",
                                      "--support", "both", "--out", out, "--quiet"));
  const struct timespec wait = {1, 0};
  nanosleep(&wait, NULL);
  kill(pid, SIGINT);
  int to;
  int status = helpers_wait(pid, 60.0, &to);
  cr_expect(status == 1 || status == 128 + SIGINT, "exit %d after SIGINT", status);
  char *after = r36_sums(out);
  cr_expect_str_eq(after, before, "an interrupted simulate changed the completed run's files");
  free(before);
  free(after);
  /* another operating point on the GES: the rigid run is not left beside it */
  r36_exec(&r, dir, ARGS("simulate", "configs/default.yaml", SIM_CUT, "--support", "ges", "--fr", "1400", "--out", out, "--quiet"), 90.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  cr_expect_neq(access(rigid, F_OK), 0, "the rigid run of 1000 N was left beside the GES run of 1400 N");
  /* a folder that pairs runs of two points all the same (put together by
   * hand): report refuses it */
  char cmd[3000];
  snprintf(cmd, sizeof cmd,
           "cp -r %s/ges %s/rigid && sed -i 's/\"radial_load_N\":1400/\"radial_load_N\":1000/' "
           "%s/rigid/run_key.json && grep -q '\"radial_load_N\":1000' %s/rigid/run_key.json",
           out, out, out, out);
  cr_assert_eq(system(cmd), 0, "%s", cmd);
  r36_exec(&r, dir, ARGS("report", out), 60.0);
  cr_expect_eq(r.status, 2, "report of a mixed folder: exit %d: %s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "different operating points"), "%s", r.err);
  r36_free(&r);
  r36_rmrf(dir);
}

/* Item 4: forms --out DIR refuses a config whose design is not DIR's
 * (exit 2, nothing changed); the same design is re-run. */
Test(rel36, forms_refuses_another_design, .timeout = 120)
{
  char *dir = r36_tmpdir();
  char out[512];
  snprintf(out, sizeof out, "%s/forms", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("forms", "configs/quick.yaml", "--out", out, "--quiet"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  char *before = r36_sums(out);
  r36_exec(&r, dir, ARGS("forms", "configs/quick.yaml", "--out", out, "--quiet", "--set", "ges.arc_count=20"), 60.0);
  cr_expect_eq(r.status, 2, "exit %d: %s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "another design"), "%s", r.err);
  r36_free(&r);
  char *after = r36_sums(out);
  cr_expect_str_eq(after, before, "a refused forms run changed the folder");
  free(before);
  free(after);
  r36_exec(&r, dir, ARGS("forms", "configs/quick.yaml", "--out", out, "--quiet"), 60.0);
  cr_expect_eq(r.status, 0, "the same design again: %s", r.err);
  r36_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);
}

/* Item 5: the folders an optimise run owns (DIR/ges, DIR/rigid, DIR/forms,
 * DIR/design-run.part and what is in it) are refused as --out of simulate,
 * forms and the studies (exit 2, naming --out), and nothing is created. */
Test(rel36, optimise_subfolders_are_refused_as_out, .timeout = 120)
{
  char *dir = r36_tmpdir();
  char opt[512];
  snprintf(opt, sizeof opt, "%s/opt", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("optimise", "configs/quick.yaml", "--out", opt, "--quiet", "--set", "design.form_spread=false"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  const char *subs[] = {"ges", "rigid", "forms", "design-run.part", "design-run.part/ges", "ges/"};
  for (size_t i = 0; i < sizeof subs / sizeof subs[0]; i++) {
    char out[700];
    snprintf(out, sizeof out, "%s/%s", opt, subs[i]);
    char *before = r36_sums(opt);
    const char *const *cmds[] = {
        ARGS("simulate", "configs/quick.yaml", "--out", out, "--quiet"),
        ARGS("forms", "configs/quick.yaml", "--out", out, "--quiet"),
        ARGS("sweep", "configs/quick.yaml", "--vary", "ges.arc_count=20", "--out", out, "--quiet"),
        ARGS("envelope", "configs/quick.yaml", "--loads", "800", "--speeds", "8000", "--out", out, "--quiet"),
        ARGS("robust", "configs/quick.yaml", "--samples", "2", "--method", "none", "--out", out, "--quiet"),
    };
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
      r36_exec(&r, dir, cmds[k], 30.0);
      cr_expect_eq(r.status, 2, "%s --out %s: exit %d: %s", cmds[k][0], subs[i], r.status, r.err);
      cr_expect_not_null(strstr(r.err, "--out"), "%s: %s", cmds[k][0], r.err);
      r36_free(&r);
    }
    char *after = r36_sums(opt);
    cr_expect_str_eq(after, before, "--out %s: the optimise folder changed", subs[i]);
    cr_expect_neq(access(out, F_OK), 0, "--out %s was created", subs[i]);
    free(before);
    free(after);
  }
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);
}

/* The points of the store at PATH (0 when it cannot be read yet). */
static int r36_store_points(const char *path)
{
  sqlite3 *db = NULL;
  int n = 0;
  if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 2000);
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db, "SELECT count(*) FROM points", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return n;
}

/* Item 6: a sweep stores each point as it finishes: SIGKILL as soon as the
 * store holds one finds fewer than all 16 stored, and the re-run serves
 * them ("from the store") and completes. */
Test(rel36, sweep_points_stored_as_they_finish, .timeout = 180)
{
  char *dir = r36_tmpdir();
  char out[512], store[600];
  snprintf(out, sizeof out, "%s/sweep", dir);
  snprintf(store, sizeof store, "%s/store.sqlite", out);
  const char *const *args =
      ARGS("sweep", "configs/default.yaml", "--vary", "operating.speed_rpm=6000:9750:250",
           "--support", "rigid", "--set", "model.slices=4", "--set", "steady.max_revolutions=3",
           "--set", "steady.measure_revolutions=1", "--out", out, "--json", "--quiet");
  pid_t pid = helpers_spawn(dir, args);
  int stored = 0;
  const struct timespec tick = {0, 50 * 1000 * 1000};
  for (int k = 0; k < 2400 && stored == 0; k++) {
    nanosleep(&tick, NULL);
    if (access(store, F_OK) == 0) stored = r36_store_points(store);
  }
  kill(pid, SIGKILL);
  int to;
  helpers_wait(pid, 30.0, &to);
  cr_expect_gt(stored, 0, "nothing was stored");
  cr_expect_lt(stored, 16, "the points reached the store only when the whole batch ended");
  r36_run r;
  r36_exec(&r, dir, args, 120.0);
  cr_assert_eq(r.status, 0, "re-run: %s", r.err);
  json_error_t je;
  json_t *j = json_loads(r.out, 0, &je);
  cr_assert_not_null(j, "%s", r.out);
  cr_expect_geq(json_integer_value(json_object_get(j, "served_from_store")), stored);
  cr_expect_eq(json_array_size(json_object_get(j, "rows")), 16);
  json_decref(j);
  r36_free(&r);
  r36_rmrf(dir);
}

/* TEXT with the CSV column COL (0-based) of every line blanked (the
 * "served" flag, the one column that says where a row came from). */
static void r36_blank_column(char *text, int col)
{
  char *out = text;
  for (const char *s = text; *s;) {
    int c = 0;
    int quoted = 0;
    while (*s && *s != '\n') {
      if (*s == '"') quoted = !quoted;
      if (*s == ',' && !quoted) c++;
      else if (c == col) {
        s++;
        continue;
      }
      *out++ = *s++;
    }
    if (*s == '\n') *out++ = *s++;
  }
  *out = '\0';
}

/* Item 7: what the store serves is what was simulated: a re-run of a
 * completed sweep (every point served) writes the same sweep.csv, peaks
 * included, but for the served flag. */
Test(rel36, served_sweep_rows_equal_simulated_ones, .timeout = 120)
{
  char *dir = r36_tmpdir();
  char out[512], csv[600];
  snprintf(out, sizeof out, "%s/sweep", dir);
  snprintf(csv, sizeof csv, "%s/sweep.csv", out);
  const char *const *args = ARGS("sweep", "configs/default.yaml", "--vary", "operating.speed_rpm=10000,11000",
                                 "--support", "rigid", SIM_CUT, "--out", out, "--quiet");
  r36_run r;
  r36_exec(&r, dir, args, 90.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  char *first = helpers_slurp(csv, NULL);
  cr_assert_not_null(first);
  r36_exec(&r, dir, args, 90.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  cr_expect_not_null(strstr(r.out, "2 from the store"), "%s", r.out);
  r36_free(&r);
  char *second = helpers_slurp(csv, NULL);
  cr_assert_not_null(second);
  cr_assert_not_null(strstr(first, "served"), "%s", first);
  /* point,operating.speed_rpm,support,valid,steady,served,... */
  r36_blank_column(first, 5);
  r36_blank_column(second, 5);
  cr_expect_str_eq(second, first, "the served rows differ from the simulated ones");
  cr_expect_null(strstr(first, ",,,,,,"), "no peaks simulated: %s", first);
  free(first);
  free(second);
  r36_rmrf(dir);
}

/* Item 7: a store of schema version 1 written before the peak and
 * travel-stop columns gets them when opened, and serves them. */
Test(rel36, an_older_store_gets_the_new_point_columns)
{
  char *dir = r36_tmpdir();
  char path[512];
  snprintf(path, sizeof path, "%s/store.sqlite", dir);
  const unsigned long long h = 0x0123456789abcdefULL;
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 0, h, "{}", 1000, &s, &e), GS_OK, "%s", e.msg);
  store_destroy(s);
  sqlite3 *db = NULL;
  cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
  const char *drop =
      "ALTER TABLE points DROP COLUMN peak1; ALTER TABLE points DROP COLUMN peak2;"
      "ALTER TABLE points DROP COLUMN peak3; ALTER TABLE points DROP COLUMN peak4;"
      "ALTER TABLE points DROP COLUMN peak5; ALTER TABLE points DROP COLUMN travel_stop;"
      "ALTER TABLE points DROP COLUMN groove_closing_max;";
  cr_assert_eq(sqlite3_exec(db, drop, NULL, NULL, NULL), SQLITE_OK, "%s", sqlite3_errmsg(db));
  sqlite3_close(db);
  cr_assert_eq(store_open(path, 1, h, "{}", 1000, &s, &e), GS_OK, "%s", e.msg);
  store_point pt;
  memset(&pt, 0, sizeof pt);
  pt.key.n = 22;
  pt.load = 1385.25;
  pt.speed = 1256.6370614359173;
  pt.support = SUPPORT_GES;
  pt.r.level_dB = 70.125;
  pt.r.steady = 1;
  const double peaks[SIM_PEAKS] = {2.385, 5.125, 39.5, 9.625, 2.0625};
  for (int k = 0; k < SIM_PEAKS; k++) pt.r.peaks[k] = peaks[k];
  pt.r.travel_stop_contact = 1;
  pt.r.groove_closing_max = 1.3125e-3;
  cr_assert_eq(store_put_points(s, &pt, 1, &e), GS_OK, "%s", e.msg);
  store_point back;
  int found = 0;
  cr_assert_eq(store_find_point(s, &pt.key, pt.load, pt.speed, SUPPORT_GES, &back, &found, &e), GS_OK);
  cr_assert(found);
  for (int k = 0; k < SIM_PEAKS; k++) cr_expect_eq(back.r.peaks[k], peaks[k], "peak %d", k + 1);
  cr_expect_eq(back.r.travel_stop_contact, 1);
  cr_expect_eq(back.r.groove_closing_max, 1.3125e-3);
  store_destroy(s);
  r36_rmrf(dir);
}

/* The cut-down optimise of test_rel26.c (the analytic objective for the
 * stages, the real simulator for the design run): one envelope point, 4
 * slices, a 12-revolution cap, a small staged budget, no spread. */
static const char R36_CUT[] =
    "model:\n  slices: 4\n"
    "steady:\n  max_revolutions: 12\n  measure_revolutions: 2\n"
    "envelope:\n  points:\n    - {radial_load_N: 1000, speed_rpm: 10000, weight: 1}\n"
    "design:\n  n_min: 20\n  n_max: 23\n  screen_designs: 4\n  search_designs: 2\n"
    "  confirm_count: 1\n  confirm_measure_revolutions: 2\n  form_spread: false\n";

/* best.json's design_run.KEY of run folder DIR (NaN when absent). */
static double r36_design_run(const char *dir, const char *key)
{
  char path[700];
  snprintf(path, sizeof path, "%s/best.json", dir);
  json_t *j = json_load_file(path, 0, NULL);
  json_t *v = json_object_get(json_object_get(j, "design_run"), key);
  double x = json_is_number(v) ? json_number_value(v) : (double)NAN;
  json_decref(j);
  return x;
}

/* Item 8: a resume that serves the design run reports its levels to the
 * bit (from the stored double, not summary.json's 10 digits). */
Test(rel36, resumed_design_run_levels_are_bit_exact, .timeout = 180)
{
  char *dir = r36_tmpdir();
  char cut[512], out[512];
  snprintf(cut, sizeof cut, "%s/cut.yaml", dir);
  snprintf(out, sizeof out, "%s/opt", dir);
  r36_put(cut, R36_CUT, sizeof R36_CUT - 1);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DESIGN_RUN", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet"), 150.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  const double ges = r36_design_run(out, "level_dB"), rigid = r36_design_run(out, "rigid_level_dB");
  cr_assert(isfinite(ges) && isfinite(rigid), "no design-run levels");
  r36_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume"), 150.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "served from"), "the design run was not served: %s", r.err);
  r36_free(&r);
  cr_expect_eq(r36_design_run(out, "level_dB"), ges, "GES %.17g, served %.17g", ges,
               r36_design_run(out, "level_dB"));
  cr_expect_eq(r36_design_run(out, "rigid_level_dB"), rigid, "rigid %.17g, served %.17g", rigid,
               r36_design_run(out, "rigid_level_dB"));
  unsetenv("GESOPT_TEST_DESIGN_RUN");
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);
}

/* Item 9: the report of an optimise whose best.json says interrupted says
 * so in its headline, before the verdict; a completed run's does not. */
Test(rel36, interrupted_optimise_report_says_so, .timeout = 90)
{
  char *dir = r36_tmpdir();
  char out[512], best[600], html[600];
  snprintf(out, sizeof out, "%s/opt", dir);
  snprintf(best, sizeof best, "%s/best.json", out);
  snprintf(html, sizeof html, "%s/report.html", out);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("optimise", "configs/quick.yaml", "--out", out, "--quiet", "--set", "design.form_spread=false"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  const char *words = "Interrupted: the verdict is of the designs evaluated so far";
  char *h = helpers_slurp(html, NULL);
  cr_assert_not_null(h);
  cr_expect_null(strstr(h, words), "a completed run's report says interrupted");
  free(h);
  json_t *j = json_load_file(best, 0, NULL);
  cr_assert_not_null(j);
  json_object_set_new(j, "interrupted", json_true());
  cr_assert_eq(json_dump_file(j, best, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
  json_decref(j);
  r36_exec(&r, dir, ARGS("report", out), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  h = helpers_slurp(html, NULL);
  cr_assert_not_null(h);
  const char *at = strstr(h, words), *over = strstr(h, "Over the envelope (");
  cr_expect_not_null(at, "the interrupted run's report does not say so");
  cr_expect(at && over && at < over, "not before the verdict");
  free(h);
  r36_rmrf(dir);
}

/* Item 10: report refuses a damaged best.json (truncated, not JSON, not an
 * object, a field of the wrong type) with exit 2, the file and the reason,
 * and leaves report.html as it was. */
Test(rel36, report_refuses_a_damaged_best_json, .timeout = 90)
{
  char *dir = r36_tmpdir();
  char out[512], best[600], html[600];
  snprintf(out, sizeof out, "%s/opt", dir);
  snprintf(best, sizeof best, "%s/best.json", out);
  snprintf(html, sizeof html, "%s/report.html", out);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("optimise", "configs/quick.yaml", "--out", out, "--quiet", "--set", "design.form_spread=false"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  size_t n;
  char *good = helpers_slurp(best, &n);
  cr_assert(good && n > 400);
  char *report0 = helpers_slurp(html, NULL);
  cr_assert_not_null(report0);
  /* the design with a string for arc_count */
  json_t *j = json_loads(good, 0, NULL);
  cr_assert_not_null(j);
  json_object_set_new(json_object_get(j, "design"), "arc_count", json_string("24"));
  char *typed = json_dumps(j, JSON_INDENT(2));
  json_decref(j);
  json_t *k = json_loads(good, 0, NULL);
  json_object_set_new(k, "found", json_string("yes"));
  char *found = json_dumps(k, JSON_INDENT(2));
  json_decref(k);
  struct {
    const char *what, *data, *needle;
    size_t len;
  } cases[] = {
    {"truncated", good, "not valid JSON", n / 2},
    {"not JSON", "<html>", "not valid JSON", 6},
    {"not an object", "[1, 2]", "expected an object", 6},
    {"arc_count a string", typed, "design.arc_count", strlen(typed)},
    {"found a string", found, "found", strlen(found)},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    r36_put(best, cases[i].data, cases[i].len);
    r36_exec(&r, dir, ARGS("report", out), 60.0);
    cr_expect_eq(r.status, 2, "%s: exit %d: %s", cases[i].what, r.status, r.err);
    cr_expect_not_null(strstr(r.err, "best.json"), "%s: %s", cases[i].what, r.err);
    cr_expect_not_null(strstr(r.err, cases[i].needle), "%s: %s", cases[i].what, r.err);
    r36_free(&r);
    char *now = helpers_slurp(html, NULL);
    cr_expect(now && strcmp(now, report0) == 0, "%s: report.html was replaced", cases[i].what);
    free(now);
  }
  free(typed);
  free(found);
  free(good);
  free(report0);
  r36_rmrf(dir);
}

/* Item 11: the light-load start check follows the support that runs and
 * covers F_r = 0: simulate --fr 0 (no roller loads the inner ring) and
 * --support rigid at 12 N (solvable on the seed's GES, not on the rigid
 * support; under fe the GES's lowest load is higher, about 27 N) are
 * refused at input, exit 2, with the lowest load that solves. */
Test(rel36, light_load_check_follows_the_support, .timeout = 120)
{
  char *dir = r36_tmpdir();
  struct {
    const char *what, *sup;
    const char *const *args;
  } cases[] = {
    {"--fr 0", "GES support", ARGS("simulate", "configs/default.yaml", "--fr", "0", SIM_CUT, "--quiet")},
    {"--fr 12 --support rigid", "rigid support",
     ARGS("simulate", "configs/default.yaml", "--fr", "12", "--support", "rigid", SIM_CUT,
          "--set", "ges.coupling=seed", "--quiet")},
    {"--fr 12 --support both", "rigid support",
     ARGS("simulate", "configs/default.yaml", "--fr", "12", "--support", "both", SIM_CUT,
          "--set", "ges.coupling=seed", "--quiet")},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    r36_run r;
    r36_exec(&r, dir, cases[i].args, 90.0);
    cr_expect_eq(r.status, 2, "%s: exit %d: %s", cases[i].what, r.status, r.err);
    cr_expect_not_null(strstr(r.err, "the lowest load it solves at this speed is about"), "%s: %s",
                       cases[i].what, r.err);
    cr_expect_not_null(strstr(r.err, cases[i].sup), "%s: %s", cases[i].what, r.err);
    cr_expect_not_null(strstr(r.err, "operating.radial_load_N"), "%s: %s", cases[i].what, r.err);
    r36_free(&r);
  }
  r36_rmrf(dir);
}

/* Item 18: config.json round-trips exactly: a run folder's config.json
 * loads back to the very doubles of the run's config, also for a value
 * that 10 digits would round (65.00000000000001 mm). */
Test(rel36, config_json_round_trips_exactly, .timeout = 60)
{
  char *dir = r36_tmpdir();
  char out[512], cj[600];
  snprintf(out, sizeof out, "%s/sweep", dir);
  snprintf(cj, sizeof cj, "%s/config.json", out);
  const char *set = "bearing.pitch_diameter_mm=65.00000000000001";
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("sweep", "configs/default.yaml", "--vary", "ges.arc_count=20", "--set", set, "--out", out, "--quiet"), 60.0);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  gs_params a, b;
  gs_error e;
  cr_assert_eq(cfg_load("configs/default.yaml", &set, 1, &a, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(cfg_load(cj, NULL, 0, &b, &e), GS_OK, "%s", e.msg);
  cr_expect_neq(a.bearing.pitch_diameter, 65e-3, "the --set value did not take");
  cr_expect_eq(b.bearing.pitch_diameter, a.bearing.pitch_diameter, "config.json %.17g, run %.17g",
               b.bearing.pitch_diameter, a.bearing.pitch_diameter);
  cr_expect_eq(cfg_sim_hash(&b), cfg_sim_hash(&a), "config.json is not the run's config");
  r36_rmrf(dir);
}

/* Items 15 and 19: sweep refuses rotor.* keys (no simulation reads them)
 * and a value given twice; envelope refuses a load or a speed given twice;
 * exit 2, the option named, no folder made. */
Test(rel36, sweep_and_envelope_refuse_rotor_keys_and_repeated_values, .timeout = 60)
{
  char *dir = r36_tmpdir();
  char out[512];
  snprintf(out, sizeof out, "%s/never", dir);
  struct {
    const char *what, *needle;
    const char *const *args;
  } cases[] = {
    {"rotor key", "rotor.*", ARGS("sweep", "configs/rotor.yaml", "--vary", "rotor.mass_kg=3,4", "--out", out)},
    {"repeated value", "given twice", ARGS("sweep", "configs/default.yaml", "--vary", "ges.arc_count=16,16", "--out", out)},
    {"repeated range value", "given twice", ARGS("sweep", "configs/default.yaml", "--vary", "operating.speed_rpm=6000,6000.0", "--out", out)},
    {"repeated load", "--loads", ARGS("envelope", "configs/default.yaml", "--loads", "1000,1000", "--out", out)},
    {"repeated speed", "--speeds", ARGS("envelope", "configs/default.yaml", "--speeds", "8000,9000,8000", "--out", out)},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    r36_run r;
    r36_exec(&r, dir, cases[i].args, 30.0);
    cr_expect_eq(r.status, 2, "%s: exit %d: %s", cases[i].what, r.status, r.err);
    cr_expect_not_null(strstr(r.err, cases[i].needle), "%s: %s", cases[i].what, r.err);
    r36_free(&r);
    cr_expect_neq(access(out, F_OK), 0, "%s: the folder was made", cases[i].what);
  }
  r36_rmrf(dir);
}

/* Items 11 and 16: static and stiffness refuse a load at which the static
 * equilibrium does not converge on the support asked for (exit 2, the
 * lowest load that solves), and stiffness exits 0 for an infeasible
 * design (its constraints FAIL). */
Test(rel36, static_and_stiffness_exit_codes, .timeout = 400)
{
  char *dir = r36_tmpdir();
  struct {
    const char *what, *needle;
    int status;
    const char *const *args;
  } cases[] = {
    {"stiffness at 1 N", "lowest load it solves", 2,
     ARGS("stiffness", "configs/default.yaml", "--set", "operating.radial_load_N=1")},
    {"static at 12 N, rigid", "rigid support", 2,
     ARGS("static", "configs/default.yaml", "--fr", "12", "--support", "rigid")},
    {"static at 1 N", "lowest load it solves", 2, ARGS("static", "configs/default.yaml", "--fr", "1")},
    {"stiffness, infeasible", "", 0,
     ARGS("stiffness", "configs/default.yaml", "--set", "ges.beam_thickness_mm=0.1")},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    r36_run r;
    /* the default fe form: an FE build per design, ~20 s under ASan */
    r36_exec(&r, dir, cases[i].args, 90.0);
    cr_expect_eq(r.status, cases[i].status, "%s: exit %d: %s", cases[i].what, r.status, r.err);
    cr_expect_not_null(strstr(r.err, cases[i].needle), "%s: %s", cases[i].what, r.err);
    if (cases[i].status == 2) cr_expect_eq(r.out[0], '\0', "%s printed: %.200s", cases[i].what, r.out);
    else cr_expect_not_null(strstr(r.out, "INFEASIBLE"), "%s: %.300s", cases[i].what, r.out);
    r36_free(&r);
  }
  r36_rmrf(dir);
}

/* Item 14: rotor supports closer than 1e-6 of the rotor's length scale are
 * refused (naming both keys); just above it, the 4-DOF rotor has at most
 * two forward and two backward critical speeds at every envelope point. */
Test(rel36, rotor_positions_tolerance_and_critical_count)
{
  gs_params p;
  gs_error e;
  const char *close[] = {"rotor.other_position_m=0.3000000001"};
  cr_expect_eq(cfg_load("configs/rotor.yaml", close, 1, &p, &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "rotor.other_position_m"), "%s", e.msg);
  cr_expect_not_null(strstr(e.msg, "distinct"), "%s", e.msg);
  const char *near[] = {"rotor.other_position_m=0.299999"};
  cr_assert_eq(cfg_load("configs/rotor.yaml", near, 1, &p, &e), GS_OK, "%s", e.msg);
  json_t *j = NULL;
  cr_assert_eq(rotor_chain_json(&p, 1, &j, &e), GS_OK, "%s", e.msg);
  const json_t *env = json_object_get(j, "envelope");
  cr_assert(json_array_size(env) > 0);
  for (size_t i = 0; i < json_array_size(env); i++) {
    const json_t *pt = json_array_get(env, i);
    cr_expect_leq(json_array_size(json_object_get(pt, "critical_speeds_rpm")), 2);
    cr_expect_leq(json_array_size(json_object_get(pt, "backward_critical_speeds_rpm")), 2);
  }
  json_decref(j);
}

#define STOP_DESIGN "--set", "ges.groove_gap_mm=0.05", "--set", "ges.beam_thickness_mm=0.1", \
                    "--set", "ges.arc_count=16"

/* The last CSV field of line LINE (1-based) of FILE's text, as an int. */
static int r36_last_field(const char *text, int line)
{
  const char *s = text;
  for (int i = 1; i < line && s; i++) {
    s = strchr(s, '\n');
    if (s) s++;
  }
  cr_assert_not_null(s);
  const char *end = strchr(s, '\n');
  const char *comma = s;
  for (const char *c = s; c < end; c++)
    if (*c == ',') comma = c;
  return atoi(comma + 1);
}

/* Item 12: the travel-stop contact simulate warns about is reported by
 * sweep (a column and the JSON, also when served) and envelope (a column);
 * forms: rel36 travel_stop_contact_per_form. */
Test(rel36, travel_stop_contact_in_sweep_and_envelope, .timeout = 180)
{
  char *dir = r36_tmpdir();
  char sweep[512], env[512], path[700];
  snprintf(sweep, sizeof sweep, "%s/sweep", dir);
  snprintf(env, sizeof env, "%s/env", dir);
  r36_run r;
  for (int k = 0; k < 2; k++) { /* simulated, then served */
    r36_exec(&r, dir, ARGS("sweep", "configs/default.yaml", "--vary", "operating.radial_load_N=4000",
                           "--support", "ges", STOP_DESIGN, SIM_CUT, "--out", sweep, "--quiet"), 120.0);
    cr_assert_eq(r.status, 0, "%s", r.err);
    r36_free(&r);
    snprintf(path, sizeof path, "%s/sweep.csv", sweep);
    char *csv = helpers_slurp(path, NULL);
    cr_assert_not_null(csv);
    cr_expect_not_null(strstr(csv, ",travel_stop_contact\n"), "%s", csv);
    cr_expect_eq(r36_last_field(csv, 2), 1, "run %d: %s", k, csv);
    free(csv);
    snprintf(path, sizeof path, "%s/sweep.json", sweep);
    json_t *j = json_load_file(path, 0, NULL);
    cr_expect(json_is_true(json_object_get(json_array_get(json_object_get(j, "rows"), 0),
                                           "travel_stop_contact")), "run %d: sweep.json", k);
    json_decref(j);
  }
  r36_exec(&r, dir, ARGS("envelope", "configs/default.yaml", "--loads", "4000", "--speeds", "10000",
                         STOP_DESIGN, SIM_CUT, "--out", env, "--quiet", "--jobs", "2"), 120.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  snprintf(path, sizeof path, "%s/envelope.csv", env);
  char *csv = helpers_slurp(path, NULL);
  cr_assert_not_null(csv);
  cr_expect_not_null(strstr(csv, ",travel_stop_contact\n"), "%s", csv);
  cr_expect_eq(r36_last_field(csv, 2), 1, "%s", csv);
  free(csv);
  /* and the map's section says where */
  snprintf(path, sizeof path, "%s/report.html", env);
  char *html = helpers_slurp(path, NULL);
  cr_expect(html && strstr(html, "Travel-stop contact</b>"), "the envelope report does not say it");
  free(html);
  r36_rmrf(dir);
}

/* A stand-in simulator: steady everywhere, the GES resting on its travel
 * stop under the modal forms only. */
static gs_status r36_stop_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  (void)ctx;
  (void)err;
  memset(r, 0, sizeof *r);
  r->status = GS_OK;
  r->steady = 1;
  r->level_dB = p->model.support == SUPPORT_RIGID ? 76.0 : 70.5;
  r->a_rms = 9.81e-3 * pow(10.0, r->level_dB / 20.0);
  r->travel_stop_contact = p->model.support == SUPPORT_GES && p->ring.flexure == RING_MODAL;
  return GS_OK;
}

/* Item 12: forms reports the travel-stop contact per form (forms_row and
 * forms.json). */
Test(rel36, travel_stop_contact_per_form)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("configs/default.yaml", NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = r36_stop_point;
  s.jobs = 1;
  forms_spread f;
  cr_assert_eq(forms_spread_run(&p, &s, &f, &e), GS_OK, "%s", e.msg);
  json_t *j = forms_spread_json(&f);
  const json_t *rows = json_object_get(j, "forms");
  cr_assert_eq(json_array_size(rows), FORMS_COUNT);
  for (int i = 0; i < FORMS_COUNT; i++) {
    const int want = f.row[i].flexure == RING_MODAL;
    cr_expect_eq(f.row[i].travel_stop_contact, want, "row %d", i);
    const json_t *t = json_object_get(json_array_get(rows, (size_t)i), "travel_stop_contact");
    cr_expect(json_is_boolean(t) && json_is_true(t) == want, "forms.json row %d", i);
  }
  json_decref(j);
}

/* Item 17: --resume with changed design.* settings says which differ and
 * what that does before running; a change that makes the stored
 * evaluations wrong (a constraint's safety factor) is refused, exit 2,
 * the store unchanged. */
Test(rel36, resume_says_what_design_changes_do, .timeout = 120)
{
  char *dir = r36_tmpdir();
  char cut[512], out[512], store[600];
  snprintf(cut, sizeof cut, "%s/cut.yaml", dir);
  snprintf(out, sizeof out, "%s/opt", dir);
  snprintf(store, sizeof store, "%s/store.sqlite", out);
  r36_put(cut, R36_CUT, sizeof R36_CUT - 1);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet"), 60.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  r36_free(&r);
  r36_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume", "--set", "design.screen_designs=6"), 60.0);
  cr_expect_eq(r.status, 0, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "design.screen_designs 4 -> 6: 2 more screening designs"), "%s", r.err);
  r36_free(&r);
  size_t n0;
  char *before = helpers_slurp(store, &n0);
  r36_exec(&r, dir, ARGS("optimise", cut, "--out", out, "--quiet", "--resume", "--set",
                         "design.screen_designs=6", "--set", "design.safety_factor=2"), 60.0);
  cr_expect_eq(r.status, 2, "exit %d: %s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "design.safety_factor 1.5 -> 2.0"), "%s", r.err);
  r36_free(&r);
  size_t n1;
  char *after = helpers_slurp(store, &n1);
  cr_expect(n0 == n1 && memcmp(before, after, n0) == 0, "the refused resume changed the store");
  free(before);
  free(after);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);
}

/* Every line of TEXT that starts with "gesopt config: " starts so with
 * PREFIX after it (1), else 0; *lines counts them. */
static int r36_all_lines_start(const char *text, const char *prefix, int *lines)
{
  *lines = 0;
  const char *tag = "gesopt config: ";
  for (const char *s = text; *s;) {
    const char *nl = strchr(s, '\n');
    if (strncmp(s, tag, strlen(tag)) == 0) {
      (*lines)++;
      if (strncmp(s + strlen(tag), prefix, strlen(prefix)) != 0) return 0;
    }
    if (!nl) break;
    s = nl + 1;
  }
  return 1;
}

/* Item 13: config errors are put where the value came from: a range error
 * and a consistency error of a --set value on --set KEY=VALUE, of a file
 * value on FILE:LINE:COL; a section added by --set alone (rotor.mass_kg)
 * gives one line naming the keys it needs, no error of keys never
 * written. */
Test(rel36, config_errors_name_their_origin, .timeout = 60)
{
  char *dir = r36_tmpdir();
  char small[512], thick[512];
  snprintf(small, sizeof small, "%s/small.yaml", dir);
  snprintf(thick, sizeof thick, "%s/thick.yaml", dir);
  const char *small_text = "ges:\n  beam_thickness_mm: 0.0004\n";
  const char *thick_text = "ges:\n  arc_count: 24\n  beam_thickness_mm: 20\n";
  r36_put(small, small_text, strlen(small_text));
  r36_put(thick, thick_text, strlen(thick_text));
  char small_at[600], thick_at[600];
  snprintf(small_at, sizeof small_at, "%s:2:22: ges.beam_thickness_mm = 0.0004", small);
  snprintf(thick_at, sizeof thick_at, "%s:3:22: ", thick);
  struct {
    const char *what, *prefix;
    const char *const *args;
  } cases[] = {
    {"range, --set", "--set ges.beam_thickness_mm=0.0004: ges.beam_thickness_mm = 0.0004",
     ARGS("config", "configs/default.yaml", "--set", "ges.beam_thickness_mm=0.0004")},
    {"range, file", small_at, ARGS("config", small)},
    {"consistency, --set", "--set ges.beam_thickness_mm=20: ",
     ARGS("config", "configs/default.yaml", "--set", "ges.beam_thickness_mm=20")},
    {"consistency, file", thick_at, ARGS("config", thick)},
    {"rotor by --set", "--set rotor.mass_kg=3: the rotor section it adds needs",
     ARGS("config", "configs/default.yaml", "--set", "rotor.mass_kg=3")},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    r36_run r;
    r36_exec(&r, dir, cases[i].args, 30.0);
    cr_expect_eq(r.status, 2, "%s: exit %d: %s", cases[i].what, r.status, r.err);
    int lines = 0;
    cr_expect(r36_all_lines_start(r.err, cases[i].prefix, &lines), "%s: expected '%s':\n%s",
              cases[i].what, cases[i].prefix, r.err);
    cr_expect_gt(lines, 0, "%s: %s", cases[i].what, r.err);
    if (i == 4) {
      cr_expect_eq(lines, 1, "%s: %s", cases[i].what, r.err);
      cr_expect_not_null(strstr(r.err, "rotor.transverse_inertia_kg_m2"), "%s", r.err);
      cr_expect_null(strstr(r.err, "expected a positive I_d"), "%s", r.err);
    }
    r36_free(&r);
  }
  r36_rmrf(dir);
}

/* Item 19 (minor): an unknown section is named in UTF-8 ('gés', not
 * 'g??s'); an empty rotor: section is refused like rotor: {mass_kg: 0};
 * robust --seed takes design.seed's range; a long reason is cut after a
 * whole word. */
Test(rel36, minor_items, .timeout = 60)
{
  gs_params p;
  gs_error e;
  const char *utf = "g\xc3\xa9s:\n  arc_count: 20\n";
  cr_expect_eq(cfg_load_buffer("u.yaml", utf, strlen(utf), NULL, 0, &p, &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "'g\xc3\xa9s'"), "%s", e.msg);
  const char *empty = "rotor:\n", *zero = "rotor: {mass_kg: 0}\n";
  cr_expect_eq(cfg_load_buffer("e.yaml", empty, strlen(empty), NULL, 0, &p, &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "rotor.mass_kg"), "%s", e.msg);
  cr_expect_eq(cfg_load_buffer("z.yaml", zero, strlen(zero), NULL, 0, &p, &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "rotor.mass_kg"), "%s", e.msg);
  const char *none = "ges:\n  arc_count: 24\n";
  cr_expect_eq(cfg_load_buffer("n.yaml", none, strlen(none), NULL, 0, &p, &e), GS_OK, "no rotor: %s",
               e.msg);

  char *dir = r36_tmpdir();
  char out[512];
  snprintf(out, sizeof out, "%s/rob", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  r36_run r;
  r36_exec(&r, dir, ARGS("robust", "configs/quick.yaml", "--samples", "2", "--method", "none", "--seed", "4294967295", "--out", out, "--quiet"), 60.0);
  cr_expect_eq(r.status, 0, "--seed 4294967295 (design.seed's largest): %s", r.err);
  r36_free(&r);
  r36_exec(&r, dir, ARGS("robust", "configs/quick.yaml", "--samples", "2", "--seed", "4294967296", "--out", out, "--quiet"), 60.0);
  cr_expect_eq(r.status, 2, "--seed 4294967296: %s", r.err);
  cr_expect_not_null(strstr(r.err, "4294967295"), "%s", r.err);
  r36_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  r36_rmrf(dir);

  study_req q;
  memset(&q, 0, sizeof q);
  q.done = 1;
  q.status = GS_OK;
  snprintf(q.r.reason, sizeof q.r.reason, "%s",
           "not steady after 10 cage revolutions: mean cage speed differs by 5.81% between the "
           "last two blocks of 3 windows (allowed 3.17%: tolerance 1% or the scatter; cap 12 "
           "revolutions incl. 2 measured)");
  char small[64];
  study_req_reason(&q, small, sizeof small);
  size_t n = strlen(small);
  cr_expect(n > 12 && n < sizeof small, "%s", small);
  cr_expect(n > 4 && strcmp(small + n - 4, " ...") == 0, "not marked as cut: '%s'", small);
  /* the text before " ..." ends where a word of the reason ends */
  char head[64];
  snprintf(head, sizeof head, "%.*s", (int)(n - 4 - strlen("not steady: ")),
           small + strlen("not steady: "));
  size_t h = strlen(head);
  cr_expect(strncmp(q.r.reason, head, h) == 0 && (q.r.reason[h] == ' ' || q.r.reason[h] == '\0'),
            "cut mid-word: '%s'", small);
}

/* Item 11 for envelope: a map point whose start does not solve (10 N at
 * 10000 r/min on the rigid support, the seed's GES solving it) is refused
 * before anything runs, exit 2, the point and the lowest load that solves
 * named, no folder made. */
Test(rel36, envelope_checks_every_map_point, .timeout = 120)
{
  char *dir = r36_tmpdir();
  char out[512];
  snprintf(out, sizeof out, "%s/env", dir);
  r36_run r;
  r36_exec(&r, dir, ARGS("envelope", "configs/default.yaml", "--loads", "10,1000", "--speeds", "10000",
                         SIM_CUT, "--set", "ges.coupling=seed", "--out", out, "--quiet"), 90.0);
  cr_expect_eq(r.status, 2, "exit %d: %s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "map point 1"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "rigid support"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "the lowest load it solves at this speed is about"), "%s", r.err);
  cr_expect_neq(access(out, F_OK), 0, "the folder was made");
  r36_free(&r);
  r36_rmrf(dir);
}

/* Item 19 (minor): an optimise whose design run fails (here its staging
 * folder cannot be replaced: a full disk fails it the same way) writes a
 * best.json that never says "status": "ok": interrupted, and its status
 * "incomplete: the design run failed: ...".  The run goes as an
 * unprivileged user in a child (root cannot be kept out of a folder); the
 * test's own process removes everything afterwards. */
Test(rel36, failed_design_run_best_json_not_ok, .timeout = 180)
{
  char *dir = r36_tmpdir();
  char out[512], part[600], keep[700], cut[600], best[600];
  snprintf(out, sizeof out, "%s/opt", dir);
  snprintf(part, sizeof part, "%s/design-run.part", out);
  snprintf(keep, sizeof keep, "%s/keep", part);
  snprintf(cut, sizeof cut, "%s/cut.yaml", out);
  snprintf(best, sizeof best, "%s/best.json", out);
  const int root = geteuid() == 0;
  cr_assert_eq(chmod(dir, 0755), 0);
  cr_assert_eq(mkdir(out, 0755), 0);
  cr_assert_eq(mkdir(part, 0755), 0);
  r36_put(keep, "x", 1);
  r36_put(cut, R36_CUT, sizeof R36_CUT - 1);
  if (root) cr_assert_eq(chown(out, 65534, 65534), 0); /* part stays root's */
  else cr_assert_eq(chmod(part, 0555), 0);
  pid_t child = fork();
  cr_assert(child >= 0);
  if (child == 0) {
    if (root) helpers_drop_root();
    setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
    setenv("GESOPT_TEST_DESIGN_RUN", "1", 1);
    int to;
    int st = helpers_wait(helpers_spawn(out, ARGS("optimise", cut, "--out", out, "--quiet")), 150.0, &to);
    _exit(st > 250 ? 250 : st);
  }
  int ws = 0;
  cr_assert_eq(waitpid(child, &ws, 0), child);
  cr_expect(WIFEXITED(ws) && WEXITSTATUS(ws) == 1, "optimise exit %d (expected 1: the design run failed)",
            WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
  json_t *j = json_load_file(best, 0, NULL);
  cr_assert_not_null(j, "no best.json");
  const char *status = json_string_value(json_object_get(j, "status"));
  cr_expect(status && strcmp(status, "ok") != 0, "best.json says status %s", status ? status : "(none)");
  cr_expect(status && strncmp(status, "incomplete: the design run failed", 33) == 0, "%s",
            status ? status : "(none)");
  cr_expect(json_is_true(json_object_get(j, "interrupted")));
  json_decref(j);
  chmod(part, 0755);
  r36_rmrf(dir);
}
