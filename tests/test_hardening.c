/*
 * test_hardening.c - the reproducers of issue 14, each as it must behave
 * now:
 *   store keys   one hash (cfg_sim_hash) for the store, the studies and
 *                optimise, changed by every key group; a changed key is
 *                re-simulated, a resume with another model refused (2);
 *   designs      the grid decimal is the config's double; best.json and
 *                best.yaml round-trip; an unused steady.max_revolutions
 *                leaves the level unchanged to the bit; simulate from
 *                best.yaml reproduces the stored level to the bit;
 *   fail safe    a damaged store is refused before anything is written
 *                (store and outputs byte for byte unchanged);
 *   lock         a second process in a run folder exits 2 naming the
 *                owner's PID; log.txt is appended to;
 *   bounds       deep YAML refused at once; the memory estimate refuses
 *                the example with its figure;
 *   messages     the not-steady metric, --fr 0 / F_r = 0 under preload,
 *                bad-input exit codes, a too long --out, full disk, the
 *                quoted resume hint, escaped terminal bytes, loose
 *                tolerances;
 *   leftovers    a killed writer's NAME.XXXXXX removed by the next run.
 *
 * CLI cases spawn $GESOPT (tests/helpers.h: the test build) from the
 * repository root.
 * GESOPT_TEST_OBJECTIVE=1 replaces the simulator by optim/testfn.h where
 * only the command's plumbing is tested.
 */
#include "cli/cli.h"
#include "io/config.h"
#include "io/run_lock.h"
#include "io/sim_hash.h"
#include "io/yaml_limits.h"
#include "optim/design.h"
#include "optim/store.h"
#include "solve/sim.h"
#include "solve/sim_limits.h"
#include "solve/qs.h"
#include "solve/steady.h"
#include "studies/study.h"
#include "helpers.h"

#include <criterion/criterion.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define QUICK "configs/quick.yaml"
#define HARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct h_run {
  int status;      /* exit status, or 128 + signal */
  double wall_s;
  char *out, *err;
} h_run;

static double h_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Run gesopt ARGS (tests/helpers.h) with stdout / stderr into files of
 * dir, killed after limit_s; the output read back. */
static void h_exec(h_run *r, const char *dir, const char *const *args, double limit_s)
{
  double t0 = h_now();
  int timed_out = 0;
  r->status = helpers_wait(helpers_spawn(dir, args), limit_s, &timed_out);
  r->wall_s = h_now() - t0;
  char o[512], e[512];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  r->out = helpers_slurp(o, NULL);
  r->err = helpers_slurp(e, NULL);
  if (!r->out) r->out = strdup("");
  if (!r->err) r->err = strdup("");
}

static void h_free(h_run *r)
{
  free(r->out);
  free(r->err);
}

static void h_tmpdir(char *buf, size_t size, const char *tag)
{
  snprintf(buf, size, "/tmp/gs_h14_%s_XXXXXX", tag);
  cr_assert_not_null(mkdtemp(buf));
}

static void h_rmrf(const char *dir)
{
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

static int h_same_file(const char *a, const char *b)
{
  size_t la, lb;
  char *x = helpers_slurp(a, &la), *y = helpers_slurp(b, &lb);
  int same = x && y && la == lb && memcmp(x, y, la) == 0;
  free(x);
  free(y);
  return same;
}

/* ---- store keys ------------------------------------------------------------ */

/* One key of every group that changes a simulation. */
static const char *const group_keys[] = {
  "bearing.diametral_clearance_um", "cage.pocket_clearance_mm", "lube.viscosity_Pa_s",
  "ges.damping_ratio",              "ring.damping_ratio",       "model.slices",
  "solver.rtol",                    "steady.sample_rate_Hz",    "operating.load_angle_deg",
  "operating.gravity_m_s2",         "operating.gravity_angle_deg",
  "operating.unbalance_g_mm",       "operating.misalignment_deg",
};
#define NGROUP_KEYS (sizeof group_keys / sizeof group_keys[0])

/* A different valid value of key k in p (its config unit). */
static void h_change(gs_params *p, const char *k)
{
  double v = 0.0;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(cfg_get(p, k, &v, &e), GS_OK, "%s: %s", k, e.msg);
  double w = v == 0.0 ? 0.37 : (strcmp(k, "model.slices") == 0 ? v + 2.0 : v * 1.0731);
  if (strcmp(k, "operating.gravity_m_s2") == 0 && v == 0.0) w = 9.81;
  char set[160];
  snprintf(set, sizeof set, "%s=%.10g", k, w);
  cr_assert_eq(cfg_set(p, set, "test", &e), GS_OK, "%s: %s", set, e.msg);
}

Test(h14_store, one_hash_covers_every_key_group)
{
  gs_params p;
  cfg_defaults(&p);
  const unsigned long long h0 = cfg_sim_hash(&p);
  cr_assert_eq(study_hash(&p), h0, "the studies use the one hash");
  for (size_t i = 0; i < NGROUP_KEYS; i++) {
    gs_params q = p;
    h_change(&q, group_keys[i]);
    cr_expect_neq(cfg_sim_hash(&q), h0, "%s does not change the store key", group_keys[i]);
    cr_expect_eq(study_hash(&q), cfg_sim_hash(&q));
  }
  /* the model-form keys (enums) */
  static const char *const forms[] = {"ring.flexure=modal", "ges.coupling=radial",
                                      "model.dof=spatial", "solver.linear_solver=dense"};
  for (size_t i = 0; i < sizeof forms / sizeof forms[0]; i++) {
    gs_params q = p;
    gs_error e;
    gs_error_clear(&e);
    cr_assert_eq(cfg_set(&q, forms[i], "test", &e), GS_OK, "%s: %s", forms[i], e.msg);
    cr_expect_neq(cfg_sim_hash(&q), h0, "%s does not change the store key", forms[i]);
  }
  /* the coordinates of a point key its row by themselves, not the hash */
  gs_params q = p;
  q.operating.radial_load = 1234.5;
  q.operating.speed = 777.7;
  q.model.support = SUPPORT_RIGID;
  q.ges.beam_thickness = 0.4321e-3;
  cr_expect_eq(cfg_sim_hash(&q), h0);
}

typedef struct h_count {
  int calls;
} h_count;

static gs_status h_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  (void)err;
  h_count *c = ctx;
#pragma omp atomic
  c->calls++;
  memset(r, 0, sizeof *r);
  r->steady = 1;
  r->status = GS_OK;
  r->level_dB = 70.0 + 1e3 * p->ges.beam_thickness + 0.1 * p->operating.unbalance * 1e6;
  return GS_OK;
}

/* For every key group: a study over that key in one folder simulates a
 * value once, serves it the second time, and simulates a changed value
 * (never serves a point made with other inputs). */
Test(h14_store, a_changed_key_is_re_simulated, .timeout = 60)
{
  char dir[64];
  h_tmpdir(dir, sizeof dir, "keys");
  gs_params p;
  cfg_defaults(&p);
  for (size_t i = 0; i < NGROUP_KEYS; i++) {
    gs_params q = p;
    double v0 = 0.0;
    gs_error e;
    gs_error_clear(&e);
    cr_assert_eq(cfg_get(&q, group_keys[i], &v0, &e), GS_OK);
    h_change(&q, group_keys[i]);
    double v1 = 0.0;
    cr_assert_eq(cfg_get(&q, group_keys[i], &v1, &e), GS_OK);
    char spec[2][200];
    snprintf(spec[0], sizeof spec[0], "%s=%.10g", group_keys[i], v0);
    snprintf(spec[1], sizeof spec[1], "%s=%.10g", group_keys[i], v1);
    h_count cc = {0};
    study_setup s;
    memset(&s, 0, sizeof s);
    s.point_fn = h_point;
    s.point_ctx = &cc;
    s.out_dir = dir;
    s.jobs = 1;
    /* run 1 may be served: the base value was simulated for an earlier key */
    const int want[3] = {-1, 0, 1};
    const char *which[3] = {spec[0], spec[0], spec[1]};
    for (int run = 0; run < 3; run++) {
      study_axis ax;
      cr_assert_eq(study_parse_vary(which[run], &ax, &e), GS_OK, "%s", e.msg);
      study_sweep *sw = NULL;
      cc.calls = 0;
      cr_assert_eq(study_sweep_run(&p, &ax, 1, STUDY_GES, &s, &sw, &e), GS_OK, "%s: %s",
                   which[run], e.msg);
      if (want[run] >= 0)
        cr_expect_eq(cc.calls, want[run], "%s, run %d: %d simulations, expected %d", which[run],
                     run + 1, cc.calls, want[run]);
      study_sweep_destroy(sw);
    }
  }
  h_rmrf(dir);
}

/* The reproducer: a resume with another unbalance served 26 stale
 * points.  Now the store refuses it as another model: exit 2, nothing
 * served, the finished outputs untouched. */
Test(h14_store, optimise_resume_with_another_unbalance_is_refused, .timeout = 60)
{
  char dir[64], out[128], path[200], keep[200];
  h_tmpdir(dir, sizeof dir, "res");
  snprintf(out, sizeof out, "%s/A", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  h_run r;
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out), 50.0);
  cr_assert_eq(r.status, 0, "first run: %d\n%s", r.status, r.err);
  h_free(&r);
  snprintf(path, sizeof path, "%s/best.json", out);
  snprintf(keep, sizeof keep, "%s/best.keep", dir);
  char cmd[500];
  snprintf(cmd, sizeof cmd, "cp '%s' '%s'", path, keep);
  cr_assert_eq(system(cmd), 0);
  static const char *const sets[] = {"operating.unbalance_g_mm=1000", "solver.rtol=2e-5",
                                     "bearing.diametral_clearance_um=15"};
  for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++) {
    h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out, "--resume", "--set", sets[i]), 50.0);
    cr_expect_eq(r.status, 2, "%s: exit %d\n%s", sets[i], r.status, r.err);
    cr_expect_not_null(strstr(r.err, "another model"), "%s", r.err);
    /* and says what changed */
    char key[64];
    snprintf(key, sizeof key, "changed: %.*s:", (int)strcspn(sets[i], "="), sets[i]);
    cr_expect_not_null(strstr(r.err, key), "stderr lacks \"%s\":\n%s", key, r.err);
    cr_expect_null(strstr(r.out, "served"), "%s: something was served:\n%s", sets[i], r.out);
    h_free(&r);
  }
  cr_expect(h_same_file(path, keep), "best.json changed by a refused resume");
  char wal[200];
  snprintf(wal, sizeof wal, "%s/store.sqlite-wal", out);
  cr_expect_neq(access(wal, F_OK), 0, "a refused open left %s", wal);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}

/* ---- reproducible designs ------------------------------------------------- */

/* Every grid value builds the double the config loader makes of its
 * decimal, the decimal printed with %.17g reads back to it, and the key
 * of a key's design is the key. */
Test(h14_design, the_grid_decimal_is_the_config_double)
{
  gs_params p;
  cfg_defaults(&p);
  gs_error e;
  gs_error_clear(&e);
  for (long long k = 1001; k < 16000; k += 37) {
    opt_key key = {24, k, k + 3, k / 3};
    opt_design d = design_from_key(&key);
    char set[3][96];
    snprintf(set[0], sizeof set[0], "ges.beam_thickness_mm=%lld.%04lld", k / 10000, k % 10000);
    snprintf(set[1], sizeof set[1], "ges.groove_gap_mm=%.17g", design_key_value(&key, OPT_HP));
    snprintf(set[2], sizeof set[2], "ges.transition_angle_deg=%.4f",
             design_key_value(&key, OPT_ALPHA));
    gs_params q = p;
    for (int i = 0; i < 3; i++) cr_assert_eq(cfg_set(&q, set[i], "test", &e), GS_OK, "%s", e.msg);
    cr_assert_eq(memcmp(&q.ges.beam_thickness, &d.H, sizeof d.H), 0, "%s: %.17g vs %.17g",
                 set[0], q.ges.beam_thickness, d.H);
    cr_assert_eq(memcmp(&q.ges.groove_gap, &d.Hp, sizeof d.Hp), 0, "%s", set[1]);
    cr_assert_eq(memcmp(&q.ges.transition_angle, &d.alpha, sizeof d.alpha), 0, "%s", set[2]);
    opt_key back = design_key(&d);
    cr_assert(design_key_equal(&key, &back), "key %lld does not come back", k);
  }
  /* the H = 4375 steps: 0.4375 mm, not 0.43749999999999994 */
  opt_key k4375 = {24, 4375, 12000, 25000};
  cr_expect_eq(design_key_value(&k4375, OPT_H), 0.4375);
  opt_design d = design_from_key(&k4375);
  cr_expect_eq(d.H, 0.4375 * 1e-3);
}

static void h_fast(gs_params *p)
{
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(cfg_load(QUICK, NULL, 0, p, &e), GS_OK, "%s", e.msg);
  p->steady.measure_revolutions = 1.0;
  p->model.support = SUPPORT_GES;
}

/* steady.max_revolutions was CVODE's tout: 40/41/60 gave 75.23/75.09/75.37
 * dB.  A cap that is never reached must leave the run unchanged to the bit. */
Test(h14_design, an_unused_cap_leaves_the_level_unchanged, .timeout = 120)
{
  static const double caps[] = {12.0, 13.0, 31.0};
  double level[3];
  int windows[3];
  for (int i = 0; i < 3; i++) {
    gs_params p;
    h_fast(&p);
    p.steady.max_revolutions = caps[i];
    sim_result r;
    gs_error e;
    gs_error_clear(&e);
    cr_assert_eq(sim_run(&p, NULL, &r, &e), GS_OK, "%s", e.msg);
    cr_assert(r.steady, "cap %g: %s", caps[i], r.reason);
    level[i] = r.level_dB;
    windows[i] = r.windows;
  }
  cr_assert_lt(windows[0], 12, "the run must become steady before the smallest cap");
  for (int i = 1; i < 3; i++) {
    cr_expect_eq(memcmp(&level[i], &level[0], sizeof level[0]), 0,
                 "cap %g: %.17g dB, cap %g: %.17g dB", caps[i], level[i], caps[0], level[0]);
    cr_expect_eq(windows[i], windows[0]);
  }
}

/* The printed design reproduces the level the optimiser computes for it to
 * the last bit: the optimiser evaluates design_apply(base,
 * design_from_key(key)); best.yaml (cli_write_design_yaml, what optimise
 * writes) read back by the config loader, and the config with best.json's
 * printed numbers set, give the same ges doubles and the same level.  The
 * key is the H = 4375 steps (0.4375 mm) and alpha 2.4567 deg. */
Test(h14_design, simulate_from_best_yaml_reproduces_the_optimisers_level, .timeout = 180)
{
  char dir[64], path[200];
  h_tmpdir(dir, sizeof dir, "best");
  gs_params base;
  h_fast(&base);
  base.steady.max_revolutions = 12.0;
  opt_key key = {24, 4375, 12000, 24567};
  opt_design d = design_from_key(&key);
  gs_params *q = malloc(sizeof *q);
  cr_assert_not_null(q);
  design_apply(&base, &d, q);
  sim_result r0, r1;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sim_run(q, NULL, &r0, &e), GS_OK, "%s", e.msg);
  cr_assert(r0.steady, "%s", r0.reason);

  snprintf(path, sizeof path, "%s/best.yaml", dir);
  cr_assert_eq(cli_write_design_yaml(&base, &d, path, &e), GS_OK, "%s", e.msg);
  gs_params p;
  cr_assert_eq(cfg_load(path, NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(memcmp(&p.ges, &q->ges, sizeof p.ges), 0, "best.yaml's ges differ");
  cr_assert_eq(sim_run(&p, NULL, &r1, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(memcmp(&r1.level_dB, &r0.level_dB, sizeof r0.level_dB), 0,
               "best.yaml: %.17g dB, optimiser %.17g dB", r1.level_dB, r0.level_dB);

  /* best.json's numbers (%.17g of the grid decimals) set on the config */
  char set[4][96];
  snprintf(set[0], sizeof set[0], "ges.beam_thickness_mm=%.17g", design_key_value(&key, OPT_H));
  snprintf(set[1], sizeof set[1], "ges.groove_gap_mm=%.17g", design_key_value(&key, OPT_HP));
  snprintf(set[2], sizeof set[2], "ges.transition_angle_deg=%.17g",
           design_key_value(&key, OPT_ALPHA));
  snprintf(set[3], sizeof set[3], "ges.arc_count=%d", key.n);
  gs_params s2 = base;
  for (int i = 0; i < 4; i++) cr_assert_eq(cfg_set(&s2, set[i], "test", &e), GS_OK, "%s", e.msg);
  cr_expect_eq(memcmp(&s2.ges, &q->ges, sizeof s2.ges), 0, "best.json's design differs");
  free(q);
  h_rmrf(dir);
}

/* ---- fail safe -------------------------------------------------------------- */

/* The reproducer: 3000 random bytes inside a finished store's data
 * pages, then --resume.  Refused (2) before anything is written: the store,
 * best.json, history.csv and report.html stay byte for byte. */
Test(h14_failsafe, a_damaged_store_is_refused_before_anything_is_written, .timeout = 90)
{
  char dir[64], out[128];
  h_tmpdir(dir, sizeof dir, "dmg");
  snprintf(out, sizeof out, "%s/A", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  h_run r;
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out), 50.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  h_free(&r);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "cp -a '%s' '%s/B'", out, dir);
  cr_assert_eq(system(cmd), 0);
  char store[200];
  snprintf(store, sizeof store, "%s/store.sqlite", out);
  struct stat sb;
  cr_assert_eq(stat(store, &sb), 0);
  cr_assert_gt(sb.st_size, 3 * 4096, "store of %lld bytes", (long long)sb.st_size);
  /* the fourth page: a b-tree page of the store's tables (the middle of a
   * larger store may be free pages, which no check can call damaged) */
  FILE *f = fopen(store, "r+b");
  cr_assert_not_null(f);
  srand(14);
  long off = 3 * 4096;
  fseek(f, off, SEEK_SET);
  for (int i = 0; i < 3000; i++) fputc(rand() & 0xff, f);
  fclose(f);
  snprintf(cmd, sizeof cmd, "cp '%s' '%s/damaged'", store, dir);
  cr_assert_eq(system(cmd), 0);

  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out, "--resume"), 50.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  cr_expect(strstr(r.err, "damaged") || strstr(r.err, "not a valid"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "left unchanged"), "%s", r.err);
  h_free(&r);
  char a[200], b[200];
  snprintf(b, sizeof b, "%s/damaged", dir);
  cr_expect(h_same_file(store, b), "the damaged store was written to");
  static const char *const kept[] = {"best.json", "history.csv", "report.html", "best.yaml"};
  for (size_t i = 0; i < sizeof kept / sizeof kept[0]; i++) {
    snprintf(a, sizeof a, "%s/%s", out, kept[i]);
    snprintf(b, sizeof b, "%s/B/%s", dir, kept[i]);
    cr_expect(h_same_file(a, b), "%s was replaced", kept[i]);
  }
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}

/* A full disk under the store: exit 1 with the reason, and no "results in
 * DIR/" (nothing was written). */
Test(h14_failsafe, a_full_disk_does_not_claim_results, .timeout = 60)
{
  char dir[64], out[128];
  h_tmpdir(dir, sizeof dir, "full");
  snprintf(out, sizeof out, "%s/A", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  struct rlimit old, lim;
  cr_assert_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
  signal(SIGXFSZ, SIG_IGN);
  lim = old;
  /* writes past 12 kB fail with EFBIG, like a full disk: the store's
   * schema does not fit (its messages do) */
  lim.rlim_cur = 12 * 1024;
  cr_assert_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
  h_run r;
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out), 50.0);
  cr_assert_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
  cr_expect_eq(r.status, 1, "exit %d\n%s", r.status, r.err);
  cr_expect_null(strstr(r.out, "results in"), "claims results:\n%s", r.out);
  cr_expect_gt(strlen(r.err), 0);
  cr_expect_not_null(strstr(r.err, "store.sqlite"), "%s", r.err);
  h_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}

/* ---- the run folder's lock ------------------------------------------------ */

Test(h14_lock, a_second_process_is_refused_with_the_owners_pid, .timeout = 60)
{
  char dir[64], out[128], want[64];
  h_tmpdir(dir, sizeof dir, "lock");
  snprintf(out, sizeof out, "%s/X", dir);
  cr_assert_eq(mkdir(out, 0755), 0);
  run_lock *l = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(run_lock_acquire(out, "gesopt optimise", &l, NULL, &e), GS_OK, "%s", e.msg);
  /* in this process too: the lock belongs to the open file */
  run_lock *l2 = NULL;
  cr_expect_eq(run_lock_acquire(out, "gesopt sweep", &l2, NULL, &e), GS_EINPUT);
  snprintf(want, sizeof want, "PID %ld", (long)getpid());
  cr_expect_not_null(strstr(e.msg, want), "%s", e.msg);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  h_run r;
  const char *const *cmds[] = {
    HARGS("optimise", QUICK, "--out", out),
    HARGS("sweep", QUICK, "--vary", "ges.arc_count=20,24", "--out", out),
    HARGS("envelope", QUICK, "--out", out),
    HARGS("robust", QUICK, "--samples", "2", "--out", out),
  };
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
    h_exec(&r, dir, cmds[i], 30.0);
    cr_expect_eq(r.status, 2, "%s: exit %d\n%s", cmds[i][0], r.status, r.err);
    cr_expect_not_null(strstr(r.err, want), "%s: stderr lacks \"%s\":\n%s", cmds[i][0], want,
                       r.err);
    cr_expect_lt(r.wall_s, 10.0, "%s waited %.1f s", cmds[i][0], r.wall_s);
    h_free(&r);
  }
  char store[200];
  snprintf(store, sizeof store, "%s/store.sqlite", out);
  cr_expect_neq(access(store, F_OK), 0, "a refused run created the store");
  /* the case: a resume started while the first run goes on */
  FILE *sf = fopen(store, "w");
  cr_assert_not_null(sf);
  fclose(sf);
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out, "--resume"), 30.0);
  cr_expect_eq(r.status, 2, "resume: exit %d\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, want), "resume: %s", r.err);
  h_free(&r);
  unlink(store);
  run_lock_release(l);

  /* released: the run goes ahead; a resume appends to log.txt */
  char logp[200];
  snprintf(logp, sizeof logp, "%s/log.txt", out);
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out), 50.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  h_free(&r);
  char *first = helpers_slurp(logp, NULL);
  cr_assert_not_null(first);
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out, "--resume"), 50.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  h_free(&r);
  char *second = helpers_slurp(logp, NULL);
  cr_assert_not_null(second);
  cr_expect_gt(strlen(second), strlen(first));
  cr_expect_eq(strncmp(second, first, strlen(first)), 0, "log.txt was not appended to");
  cr_expect_not_null(strstr(second + strlen(first), "--resume"));
  free(first);
  free(second);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}

/* ---- bounded input and resources ------------------------------------------ */

/* The file: x: [[[[...]]]] 100000 deep took 50 s in libyaml. */
Test(h14_bounds, deeply_nested_yaml_is_refused_at_once, .timeout = 30)
{
  char dir[64], path[128];
  h_tmpdir(dir, sizeof dir, "deep");
  snprintf(path, sizeof path, "%s/d.yaml", dir);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fputs("x: ", f);
  for (int i = 0; i < 100000; i++) fputc('[', f);
  for (int i = 0; i < 100000; i++) fputc(']', f);
  fputc('\n', f);
  fclose(f);
  h_run r;
  h_exec(&r, dir, HARGS("config", path), 20.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  char want[160];
  snprintf(want, sizeof want, "%s:1:%d: nested deeper than %d", path, 4 + YAML_MAX_DEPTH,
           YAML_MAX_DEPTH);
  cr_expect_not_null(strstr(r.err, want), "stderr lacks \"%s\":\n%s", want, r.err);
  /* under 0.1 s of work; the limit allows for a loaded machine */
  cr_expect_lt(r.wall_s, 1.0, "took %.3f s", r.wall_s);
  h_free(&r);

  /* 2 MB: over the size cap */
  f = fopen(path, "w");
  cr_assert_not_null(f);
  for (int i = 0; i < 70000; i++) fputs("# a long comment line of thirty\n", f);
  fclose(f);
  h_exec(&r, dir, HARGS("config", path), 20.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "larger than"), "%s", r.err);
  h_free(&r);

  /* a real config's depth passes; --set values are capped too */
  char why[200];
  unsigned long line, col;
  const char ok[] = "envelope:\n  grid: {radial_load_N: [600, 1000], speed_rpm: [6000]}\n";
  cr_expect_eq(yaml_check_limits(ok, sizeof ok - 1, why, sizeof why, &line, &col), 0);
  const char quoted[] = "a: '[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[['  # [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\n";
  cr_expect_eq(yaml_check_limits(quoted, sizeof quoted - 1, why, sizeof why, &line, &col), 0,
               "brackets in quotes and comments are not nesting");
  gs_params p;
  cfg_defaults(&p);
  char set[200] = "envelope.points=";
  for (int i = 0; i < 60; i++) strcat(set, "[");
  gs_error e;
  gs_error_clear(&e);
  cr_expect_eq(cfg_set(&p, set, "--set", &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "nested deeper"), "%s", e.msg);
  h_rmrf(dir);
}

/* The example reserved 41 GB on a 24 GB machine; 0.001 rpm more.
 * Refused (2) with the estimate and how to raise the limit. */
Test(h14_bounds, the_memory_estimate_refuses_what_would_not_fit, .timeout = 60)
{
  gs_params p;
  cfg_defaults(&p);
  p.ges.coupling = GES_COUPLING_SEED; /* the state count below is the seed coupling's (K = 12) */
  p.steady.sample_rate = 1e8;
  p.steady.measure_revolutions = 200;
  p.steady.max_revolutions = 220;
  sim_estimate est = sim_estimate_memory(&p, 0.0);
  /* 144 B per measured sample (39 GB); with steady.measure_last_block
   * also the states of k + 1 settling windows (8 B x 163 states x 1.4e6
   * samples each: 1.8 GB a window) */
  cr_expect(est.bytes > 30e9 && est.bytes < 45e9, "estimate %.3g bytes", est.bytes);
  p.steady.measure_last_block = 1;
  p.steady.windows = 2;
  const double with_states = sim_estimate_memory(&p, 0.0).bytes;
  cr_expect(with_states - est.bytes > 4e9 && with_states - est.bytes < 7e9, "kept states %.3g bytes",
            with_states - est.bytes);
  p.steady.measure_last_block = 0;
  p.steady.windows = 3;
  gs_error e;
  gs_error_clear(&e);
  cr_expect_eq(sim_check_memory(&p, 24e9, &e), GS_EINPUT);
  cr_expect_eq(sim_check_memory(&p, 64e9 * 1.1, &e), GS_OK, "a raised limit lets it run");

  char dir[64];
  h_tmpdir(dir, sizeof dir, "mem");
  h_run r;
  h_exec(&r, dir,
         HARGS("simulate", "configs/default.yaml", "--set", "steady.sample_rate_Hz=1e8", "--set",
               "steady.measure_revolutions=200", "--set", "steady.max_revolutions=220"),
         20.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "would reserve about"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "GESOPT_MAX_MEMORY_GB"), "%s", r.err);
  cr_expect_lt(r.wall_s, 5.0);
  h_free(&r);
  h_exec(&r, dir, HARGS("simulate", QUICK, "--speed", "0.001", "--support", "rigid"), 20.0);
  cr_expect_eq(r.status, 2, "0.001 rpm: exit %d\n%s", r.status, r.err);
  /* refused before the estimate by the key's plausible range (issue 17),
   * or by the estimate itself */
  cr_expect(strstr(r.err, "would reserve about") || strstr(r.err, "operating.speed_rpm = 0.001"),
            "%s", r.err);
  h_free(&r);
  /* the user's limit: a tiny one refuses an ordinary run at once */
  setenv("GESOPT_MAX_MEMORY_GB", "0.0001", 1);
  h_exec(&r, dir, HARGS("simulate", QUICK, "--support", "rigid"), 20.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  h_free(&r);
  unsetenv("GESOPT_MAX_MEMORY_GB");
  h_rmrf(dir);
}

/* ---- messages and exit codes ------------------------------------------------ */

/* a_rms moves most (31.6 % within a 34.1 % scatter allowance) but passes;
 * the cage speed moves 2 % against a 1 % allowance and fails: the message
 * must name the cage speed. */
Test(h14_msgs, not_steady_names_the_metric_that_failed)
{
  steady_detector d;
  const double fl[STEADY_METRICS] = {1e-9, 1e-9, 1e-9};
  steady_init(&d, 2, 0.01, fl);
  /* metric 0: noisy, big jump; metric 1: smooth drift; metric 2: constant */
  const double a[4] = {1.0, 1.6, 1.25, 1.95};
  const double c[4] = {100.0, 100.0, 102.0, 102.0};
  int s = 0;
  for (int i = 0; i < 4; i++) {
    double m[STEADY_METRICS] = {a[i], c[i], 5.0};
    s = steady_push(&d, m);
  }
  cr_assert_eq(s, 0);
  cr_expect_eq(d.worst_metric, 0, "a_rms moved most");
  cr_expect_lt(d.change[0], d.allowance[0], "a_rms within its allowance");
  cr_expect_eq(d.failed_metric, 1, "the failing metric is the cage speed, found %d",
               d.failed_metric);
}

/* F_r = 0 under preload: the static solve converges (the residual was
 * judged against 1 N); --fr 0 is accepted like radial_load_N: 0. */
Test(h14_msgs, zero_radial_load_under_preload_converges, .timeout = 60)
{
  gs_params p;
  cfg_defaults(&p);
  p.operating.radial_load = 0.0;
  p.bearing.clearance = -5e-6;
  qs_result q;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  cr_expect(q.converged);
  cr_expect_gt(q.q_max, 10.0, "preload: rollers loaded (q_max %g N)", q.q_max);
  char dir[64];
  h_tmpdir(dir, sizeof dir, "fr0");
  h_run r;
  h_exec(&r, dir, HARGS("static", "configs/default.yaml", "--fr", "0", "--set",
                        "bearing.diametral_clearance_um=-5"), 30.0);
  cr_expect_eq(r.status, 0, "exit %d\n%s", r.status, r.err);
  h_free(&r);
  h_rmrf(dir);
}

/* The README's exit codes for bad input: 2. */
Test(h14_msgs, bad_input_exits_2, .timeout = 90)
{
  char dir[64], out[128], other[128];
  h_tmpdir(dir, sizeof dir, "exit");
  snprintf(out, sizeof out, "%s/A", dir);
  snprintf(other, sizeof other, "%s/none", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  h_run r;
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out), 50.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  h_free(&r);
  struct {
    const char *what, *needle;
    const char *const *args;
  } cases[] = {
    {"store exists", "already exists", HARGS("optimise", QUICK, "--out", out)},
    {"no store to resume", "nothing to resume", HARGS("optimise", QUICK, "--out", other, "--resume")},
    {"another model", "another model",
     HARGS("optimise", QUICK, "--out", out, "--resume", "--set", "model.slices=8")},
    {"report of a missing folder", "not a readable folder", HARGS("report", "/nonexistent/run")},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    h_exec(&r, dir, cases[i].args, 30.0);
    cr_expect_eq(r.status, 2, "%s: exit %d\n%s", cases[i].what, r.status, r.err);
    cr_expect_not_null(strstr(r.err, cases[i].needle), "%s: %s", cases[i].what, r.err);
    h_free(&r);
  }
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}

/* An --out of about 500 characters: refused (2) before the folder is made
 * (SQLite opens paths of at most 512 bytes). */
Test(h14_msgs, a_too_long_out_is_refused_before_creating_it, .timeout = 30)
{
  char dir[64], out[700];
  h_tmpdir(dir, sizeof dir, "long");
  int n = snprintf(out, sizeof out, "%s", dir);
  while (n < 500) n += snprintf(out + n, sizeof out - (size_t)n, "/%s", "abcdefghijklmnopqrstuvwxyz0123456789");
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  h_run r;
  h_exec(&r, dir, HARGS("optimise", QUICK, "--out", out), 30.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "--out"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "too long"), "%s", r.err);
  h_free(&r);
  char first[128];
  snprintf(first, sizeof first, "%s/abcdefghijklmnopqrstuvwxyz0123456789", dir);
  cr_expect_neq(access(first, F_OK), 0, "the folder was created");
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}

/* The resume hint is a shell command: words with spaces or quotes are
 * quoted so that pasting it runs the same command. */
Test(h14_msgs, the_resume_hint_is_shell_quoted)
{
  char buf[512];
  FILE *f = fmemopen(buf, sizeof buf, "w");
  cr_assert_not_null(f);
  cli_print_shell_word(f, "runs/my run");
  fputc(' ', f);
  cli_print_shell_word(f, "design.algorithm=it's");
  fputc(' ', f);
  cli_print_shell_word(f, "plain/path-1.yaml");
  fclose(f);
  cr_expect_str_eq(buf, "'runs/my run' 'design.algorithm=it'\\''s' plain/path-1.yaml");
}

/* A key holding a terminal escape is shown as \x1b, not sent raw. */
Test(h14_msgs, terminal_escapes_are_not_echoed_raw, .timeout = 30)
{
  char dir[64], path[128];
  h_tmpdir(dir, sizeof dir, "esc");
  snprintf(path, sizeof path, "%s/esc.yaml", dir);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  /* YAML's own escapes: libyaml refuses raw control bytes, not these */
  fputs("bearing:\n  \"a\\e[31mred\\a\": 1\n", f);
  fclose(f);
  h_run r;
  h_exec(&r, dir, HARGS("config", path), 20.0);
  cr_expect_eq(r.status, 2);
  cr_expect_null(strchr(r.err, '\x1b'), "raw ESC on stderr");
  cr_expect_null(strchr(r.err, '\x07'), "raw BEL on stderr");
  cr_expect_not_null(strstr(r.err, "a\\x1b[31mred\\x07"), "%s", r.err);
  h_free(&r);
  h_rmrf(dir);
}

/* Every tolerance at its schema maximum gave "ok" at 130.9 dB: refused
 * (2) with the reason; a loose one warns. */
Test(h14_msgs, meaningless_tolerances_are_refused, .timeout = 30)
{
  char dir[64];
  h_tmpdir(dir, sizeof dir, "tol");
  h_run r;
  h_exec(&r, dir,
         HARGS("simulate", QUICK, "--set", "solver.rtol=0.1", "--set",
               "solver.atol_position_m=1e-3", "--set", "solver.atol_velocity_m_s=1", "--set",
               "solver.atol_angle_rad=1", "--set", "solver.atol_rate_rad_s=1000", "--set",
               "steady.tolerance=0.999"),
         20.0);
  cr_expect_eq(r.status, 2, "exit %d\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "solver.rtol = 0.1: too loose"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "solver.atol_position_m"), "%s", r.err);
  cr_expect_eq(strlen(r.out), 0);
  h_free(&r);
  gs_params p;
  cfg_defaults(&p);
  char warn[512];
  gs_error e;
  gs_error_clear(&e);
  cr_expect_eq(sim_check_tolerances(&p, warn, sizeof warn, &e), GS_OK);
  cr_expect_str_eq(warn, "", "the defaults warn: %s", warn);
  p.solver.rtol = 3e-3;
  cr_expect_eq(sim_check_tolerances(&p, warn, sizeof warn, &e), GS_OK);
  cr_expect_not_null(strstr(warn, "solver.rtol = 0.003 is loose"), "%s", warn);
  /* the library refuses too (a study or optimise point records it) */
  p.solver.rtol = 0.05;
  sim_result res;
  cr_expect_eq(sim_run(&p, NULL, &res, &e), GS_EINPUT);
  h_rmrf(dir);
}

/* ---- leftovers ---------------------------------------------------------------- */

/* A SIGKILL while report.html was written left report.html.XXXXXX: the
 * next run in that folder removes such files (and nothing else). */
Test(h14_leftover, a_killed_writers_temporaries_are_removed, .timeout = 60)
{
  char dir[64], out[128], path[256];
  h_tmpdir(dir, sizeof dir, "tmp");
  snprintf(out, sizeof out, "%s/S", dir);
  cr_assert_eq(mkdir(out, 0755), 0);
  snprintf(path, sizeof path, "%s/ges", out);
  cr_assert_eq(mkdir(path, 0755), 0);
  static const char *const stale[] = {"report.html.Ab3dE9", "best.json.x1Y2z3",
                                      "ges/spectrum.csv.QQ12ab"};
  static const char *const keep[] = {"store.sqlite.abcdef", "notes.txt", "report.html.bak",
                                     "report.html"};
  for (size_t i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", out, stale[i]);
    FILE *f = fopen(path, "w");
    cr_assert_not_null(f);
    fclose(f);
  }
  for (size_t i = 0; i < 4; i++) {
    snprintf(path, sizeof path, "%s/%s", out, keep[i]);
    FILE *f = fopen(path, "w");
    cr_assert_not_null(f);
    fclose(f);
  }
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  h_run r;
  h_exec(&r, dir, HARGS("sweep", QUICK, "--vary", "ges.arc_count=20,24", "--out", out), 50.0);
  cr_expect_eq(r.status, 0, "exit %d\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "removed 3 temporary files"), "%s", r.err);
  h_free(&r);
  for (size_t i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/%s", out, stale[i]);
    cr_expect_neq(access(path, F_OK), 0, "%s left", stale[i]);
  }
  for (size_t i = 0; i < 3; i++) { /* report.html itself is rewritten */
    snprintf(path, sizeof path, "%s/%s", out, keep[i]);
    cr_expect_eq(access(path, F_OK), 0, "%s removed", keep[i]);
  }
  unsetenv("GESOPT_TEST_OBJECTIVE");
  h_rmrf(dir);
}
