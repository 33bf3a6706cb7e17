/*
 * test_reliability.c - failure paths a user meets: inputs that must be
 * refused at once (a FIFO as config, a steady-state cap the simulation would
 * refuse, --out under a regular file, --speeds beyond the config range),
 * SIGTERM in the middle of a sweep (clean stop, resumable, store intact),
 * a store from another model (refused, untouched), atomic result files
 * (an earlier best.json survives a failed write), and solver/model failures
 * reported as results (simulate --json, optimiser penalty and store).
 *
 * The binary comes from $GESOPT (set by `make test`; else ./build/gesopt_test)
 * and runs from the repository root.  Failed writes are made with
 * RLIMIT_FSIZE (EFBIG), which also works as root (chmod does not).
 */
#include "helpers.h"
#include "cli/cli.h"
#include "io/config.h"
#include "io/fileio.h"
#include "optim/opt.h"
#include "solve/sim.h"
#include "optim/store.h"
#include "studies/study.h"
#include "optim/testfn.h"

#include <criterion/criterion.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>


#define CFG "configs/default.yaml"
#define RARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct rel_run {
  int status;      /* exit status, or 128 + signal */
  int timed_out;
  char *out, *err; /* captured, NUL-terminated      */
} rel_run;

/* Wait for the gesopt started by helpers_spawn into DIR and read back what
 * it wrote ("" for an unreadable file). */
static void rel_wait(rel_run *r, const char *dir, pid_t pid, double limit_s)
{
  r->status = helpers_wait(pid, limit_s, &r->timed_out);
  char o[512], e[512];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  r->out = helpers_slurp(o, NULL);
  r->err = helpers_slurp(e, NULL);
  if (!r->out) r->out = strdup("");
  if (!r->err) r->err = strdup("");
}

static void rel_exec(rel_run *r, const char *dir, const char *const *args, double limit_s)
{
  rel_wait(r, dir, helpers_spawn(dir, args), limit_s);
}

static void rel_free(rel_run *r)
{
  free(r->out);
  free(r->err);
}

static char *rel_tmpdir(void)
{
  char *t = strdup("/tmp/gs_rel_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  return t;
}

static void rel_rmrf(char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
  free(dir);
}

/* ---- inputs refused at once ------------------------------------------- */

Test(rel_input, fifo_and_device_are_not_configs, .timeout = 30)
{
  char *dir = rel_tmpdir();
  char fifo[600];
  snprintf(fifo, sizeof fifo, "%s/pipe.yaml", dir);
  cr_assert_eq(mkfifo(fifo, 0600), 0);
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load(fifo, NULL, 0, &p, &e), GS_EINPUT);
  char want[700];
  snprintf(want, sizeof want, "%s: not a regular file (a named pipe)", fifo);
  cr_expect_str_eq(e.msg, want);
  cr_assert_eq(cfg_load("/dev/null", NULL, 0, &p, &e), GS_EINPUT);
  cr_expect_str_eq(e.msg, "/dev/null: not a regular file (a character device)");

  /* the binary: no hang, exit 2, nothing on stdout */
  rel_run r;
  rel_exec(&r, dir, RARGS("config", fifo), 10.0);
  cr_expect_eq(r.timed_out, 0, "gesopt config FIFO hangs");
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_str_eq(r.out, "");
  cr_expect_not_null(strstr(r.err, "not a regular file"), "%s", r.err);
  rel_free(&r);
  rel_rmrf(dir);
}

static gs_status load_with(const char *a, const char *b, gs_params *p, gs_error *e)
{
  const char *sets[2] = {a, b};
  return cfg_load(CFG, sets, b ? 2 : 1, p, e);
}

Test(rel_input, steady_cap_and_sample_rate_mirror_the_simulation, .timeout = 60)
{
  gs_params p;
  gs_error e;
  /* max_revolutions >= measure_revolutions + 1: 2.5 + 1 = 3.5 */
  cr_expect_eq(load_with("steady.measure_revolutions=2.5", "steady.max_revolutions=3.49", &p, &e),
               GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "steady.measure_revolutions, steady.max_revolutions"), "%s",
                     e.msg);
  cr_expect_eq(load_with("steady.measure_revolutions=2.5", "steady.max_revolutions=3.5", &p, &e),
               GS_OK, "%s", e.msg);
  /* samples per nominal cage revolution, D = 8, d_m = 65 mm: T_c = 60 /
   * (N (1 - 8/65) / 2).  At the operating 10000 rpm T_c = 0.0136842 s and
   * 500 Hz gives 6.84 (< 8, refused).  The default envelope reaches 14000
   * rpm, T_c = 0.00977444 s: 700 Hz gives 6.84 there (refused, naming that
   * point), 800 Hz 7.82 -> 8 samples (accepted; window 4 T_c 800 = 31.3) */
  cr_expect_eq(load_with("steady.sample_rate_Hz=500", NULL, &p, &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "steady.sample_rate_Hz"), "%s", e.msg);
  cr_expect_not_null(strstr(e.msg, "operating.speed_rpm"), "%s", e.msg);
  cr_expect_eq(load_with("steady.sample_rate_Hz=700", NULL, &p, &e), GS_EINPUT);
  cr_expect_not_null(strstr(e.msg, "envelope.points[2].speed_rpm: 700 Hz at 14000 rpm gives 7 "
                                   "samples per cage revolution"),
                     "%s", e.msg);
  cr_expect_eq(load_with("steady.sample_rate_Hz=800", NULL, &p, &e), GS_OK, "%s", e.msg);

  /* what cfg_check accepts at the edge, sim_run does not refuse as input */
  cr_assert_eq(load_with("steady.measure_revolutions=0.5", "steady.max_revolutions=1.5", &p, &e),
               GS_OK, "%s", e.msg);
  p.model.support = SUPPORT_RIGID;
  p.model.slices = 4;
  sim_result *res = calloc(1, sizeof *res);
  cr_assert_not_null(res);
  gs_status st = sim_run(&p, NULL, res, &e);
  cr_expect_neq(st, GS_EINPUT, "sim_run refused a config cfg_check accepted: %s", e.msg);
  free(res);
}

Test(rel_input, unusable_out_and_out_of_range_lists_are_bad_usage, .timeout = 60)
{
  char *dir = rel_tmpdir();
  char file[600], out[700];
  snprintf(file, sizeof file, "%s/plain", dir);
  FILE *f = fopen(file, "w");
  cr_assert_not_null(f);
  fputs("x\n", f);
  fclose(f);
  snprintf(out, sizeof out, "%s/run", file);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  const char *const *cases[] = {
    RARGS("sweep", CFG, "--vary", "ges.arc_count=20,24", "--out", out),
    RARGS("envelope", CFG, "--loads", "800", "--speeds", "9000", "--out", out),
    RARGS("robust", CFG, "--samples", "2", "--method", "none", "--out", out),
    RARGS("optimise", CFG, "--out", out),
    RARGS("simulate", CFG, "--support", "rigid", "--out", out),
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    rel_run r;
    rel_exec(&r, dir, cases[i], 20.0);
    cr_expect_eq(r.status, 2, "%s: exit %d:\n%s", cases[i][0], r.status, r.err);
    cr_expect_str_eq(r.out, "", "%s wrote to stdout", cases[i][0]);
    char want[800];
    snprintf(want, sizeof want, "gesopt %s: --out %s: ", cases[i][0], out);
    cr_expect_not_null(strstr(r.err, want), "%s:\n%s", cases[i][0], r.err);
    rel_free(&r);
  }
  /* --speeds beyond operating.speed_rpm's range: like the value in the file */
  rel_run r;
  rel_exec(&r, dir, RARGS("envelope", CFG, "--speeds", "3e6", "--out", out), 20.0);
  cr_expect_eq(r.status, 2, "%s", r.err);
  cr_expect_not_null(strstr(r.err, "--speeds operating.speed_rpm=3000000"), "%s", r.err);
  rel_free(&r);
  /* --support messages list the command's own choices */
  rel_exec(&r, dir, RARGS("simulate", CFG, "--support", "foo"), 20.0);
  cr_expect_eq(r.status, 2);
  cr_expect_not_null(strstr(r.err, "--support: expected rigid, ges or both, found 'foo'"), "%s",
                     r.err);
  rel_free(&r);
  rel_exec(&r, dir, RARGS("static", CFG, "--support", "foo"), 20.0);
  cr_expect_not_null(strstr(r.err, "--support: expected rigid or ges, found 'foo'"), "%s", r.err);
  rel_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  rel_rmrf(dir);
}

/* ---- SIGTERM during a sweep ------------------------------------------- */

#define SWEEP_SETS "--support", "rigid", "--set", "model.slices=4", "--set", \
                   "steady.max_revolutions=3", "--set", "steady.measure_revolutions=1"

Test(rel_signal, sigterm_stops_a_sweep_cleanly_and_it_resumes, .timeout = 120)
{
  char *dir = rel_tmpdir();
  char out[600];
  snprintf(out, sizeof out, "%s/sweep", dir);
  const char *const *args =
      RARGS("sweep", CFG, "--vary", "operating.speed_rpm=6000:9750:250", SWEEP_SETS, "--out", out,
            "--json");
  /* about 0.2-0.25 s per coarse point on an idle machine: 16 points take
   * 3.5-4 s, so the signal at 1.6 s falls well inside the sweep.  On a
   * loaded machine a point takes several times that: the wait is scaled by
   * the time a one-point sweep of the same settings takes now (2.5 of
   * them: start-up and a few points, far from all 16). */
  char one[600];
  snprintf(one, sizeof one, "%s/one", dir);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  rel_run r1;
  rel_exec(&r1, dir,
           RARGS("sweep", CFG, "--vary", "operating.speed_rpm=6000", SWEEP_SETS, "--out", one),
           60.0);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  cr_assert_eq(r1.status, 0, "one-point sweep: %s", r1.err);
  rel_free(&r1);
  double t_one = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  double w = fmin(fmax(1.6, 2.5 * t_one), 20.0);
  pid_t pid = helpers_spawn(dir, args);
  const struct timespec wait = {(time_t)w, (long)((w - floor(w)) * 1e9)};
  nanosleep(&wait, NULL);
  cr_assert_eq(kill(pid, SIGTERM), 0);
  rel_run r;
  rel_wait(&r, dir, pid, 30.0);
  cr_expect_eq(r.timed_out, 0);
  cr_assert_eq(r.status, 1, "exit %d after SIGTERM:\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "interrupted"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "re-run the same command"), "no resume hint:\n%s", r.err);
  cr_expect_not_null(strstr(r.err, "gesopt sweep"), "%s", r.err);
  rel_free(&r);
  /* the outputs so far and a valid store */
  char path[700];
  snprintf(path, sizeof path, "%s/sweep.csv", out);
  cr_expect_eq(access(path, R_OK), 0, "no sweep.csv after the interruption");
  gs_params p;
  gs_error e;
  const char *sets[] = {"model.slices=4", "steady.max_revolutions=3",
                        "steady.measure_revolutions=1"};
  cr_assert_eq(cfg_load(CFG, sets, 3, &p, &e), GS_OK, "%s", e.msg);
  snprintf(path, sizeof path, "%s/store.sqlite", out);
  opt_store *s = NULL;
  cr_assert_eq(store_open(path, 1, study_hash(&p), NULL, STORE_BUSY_MS, &s, &e), GS_OK,
               "store not valid after SIGTERM: %s", e.msg);
  int nev = 0, npts = 0;
  cr_assert_eq(store_counts(s, &nev, &npts, &e), GS_OK, "%s", e.msg);
  store_destroy(s);
  cr_expect_lt(npts, 16, "the sweep finished before the signal (%d points)", npts);
  cr_expect_gt(npts, 0, "nothing stored before the signal: the resume check is empty");

  /* re-run: completes, the stored points are served (not simulated) */
  rel_exec(&r, dir, args, 60.0);
  cr_assert_eq(r.status, 0, "resumed sweep failed:\n%s", r.err);
  json_error_t je;
  json_t *j = json_loads(r.out, 0, &je);
  cr_assert_not_null(j, "%s:\n%s", je.text, r.out);
  cr_expect_eq(json_integer_value(json_object_get(j, "served_from_store")), npts);
  cr_expect_eq(json_array_size(json_object_get(j, "rows")), 16);
  cr_expect(json_is_false(json_object_get(j, "interrupted")));
  json_decref(j);
  rel_free(&r);
  rel_rmrf(dir);
}

/* ---- store of another model ------------------------------------------- */

Test(rel_store, resume_with_another_model_is_refused_and_untouched, .timeout = 60)
{
  char *dir = rel_tmpdir();
  char out[600], store[700];
  snprintf(out, sizeof out, "%s/opt", dir);
  snprintf(store, sizeof store, "%s/store.sqlite", out);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  rel_run r;
  rel_exec(&r, dir, RARGS("optimise", CFG, "--out", out, "--set", "design.max_evaluations=12"),
           30.0);
  cr_assert_eq(r.status, 0, "%s", r.err);
  rel_free(&r);
  size_t n0 = 0, n1 = 0;
  char *before = helpers_slurp(store, &n0);
  cr_assert_not_null(before);
  rel_exec(&r, dir,
           RARGS("optimise", CFG, "--out", out, "--resume", "--set", "design.max_evaluations=12",
                 "--set", "bearing.crown_drop_um=6"),
           30.0);
  cr_expect(r.status == 1 || r.status == 2, "exit %d:\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "another model"), "%s", r.err);
  cr_expect_not_null(strstr(r.err, "store.sqlite"), "%s", r.err);
  rel_free(&r);
  char *after = helpers_slurp(store, &n1);
  cr_assert_not_null(after);
  cr_expect(n0 == n1 && memcmp(before, after, n0) == 0, "the store changed (%zu -> %zu bytes)",
            n0, n1);
  free(before);
  free(after);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  rel_rmrf(dir);
}

/* ---- atomic result files ---------------------------------------------- */

/* A hand-built optimisation problem on the analytic test function. */
static void rel_params(gs_params *p)
{
  cfg_defaults(p);
  p->envelope.count = 2;
  p->envelope.point[0] = (envelope_point){1000.0, 800.0, 1.0};
  p->envelope.point[1] = (envelope_point){1500.0, 1200.0, 3.0};
  p->design.fix_n = p->design.fix_H = p->design.fix_Hp = p->design.fix_alpha = 1;
  p->ges.arc_count = 21;
  p->ges.beam_thickness = 0.47e-3;
  p->ges.groove_gap = 1.3e-3;
  p->ges.transition_angle = 3.1 * M_PI / 180.0;
  p->ges.allowable_stress = 1e12;
  p->design.failure_penalty = 10.0;
}

static int count_entries(const char *dir)
{
  char cmd[700];
  snprintf(cmd, sizeof cmd, "test $(ls -A '%s' | wc -l) -eq 1", dir);
  return system(cmd) == 0 ? 1 : 0;
}

Test(rel_atomic, failed_write_leaves_the_earlier_best_json, .timeout = 30)
{
  gs_params p;
  rel_params(&p);
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  opt_setup s;
  memset(&s, 0, sizeof s);
  s.base = &p;
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.static_fn = testfn_static;
  s.jobs = 1;
  opt_run *o = NULL;
  gs_error e;
  cr_assert_eq(opt_create(&s, &o, &e), GS_OK, "%s", e.msg);
  opt_result *res = calloc(1, sizeof *res);
  cr_assert_not_null(res);
  cr_assert_eq(opt_solve(o, res, &e), GS_OK, "%s", e.msg);
  char *dir = rel_tmpdir();
  char bp[700], hp[700];
  snprintf(bp, sizeof bp, "%s/best.json", dir);
  snprintf(hp, sizeof hp, "%s/history.csv", dir);
  cr_assert_eq(opt_write_best(o, res, bp, &e), GS_OK, "%s", e.msg);
  size_t n0 = 0, n1 = 0;
  char *before = helpers_slurp(bp, &n0);
  cr_assert_gt(n0, 200);

  /* a file-size limit below the file's size: every write of it fails (EFBIG,
   * like a full disk); SIGXFSZ ignored so the write returns the error */
  struct rlimit old, lim;
  cr_assert_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
  signal(SIGXFSZ, SIG_IGN);
  lim = old;
  lim.rlim_cur = 64; /* below every one of the three files */
  cr_assert_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
  res->objective += 1.0; /* a different best.json, same size class */
  gs_status st = opt_write_best(o, res, bp, &e);
  gs_status sth = opt_write_history(o, hp, &e);
  gs_status stc = study_write_config(&p, dir, &e);
  cr_assert_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
  cr_expect_eq(st, GS_EIO, "opt_write_best did not report the failed write");
  cr_expect_eq(sth, GS_EIO);
  cr_expect_eq(stc, GS_EIO);
  cr_expect_not_null(strstr(e.msg, "config.json"), "%s", e.msg);
  char *after = helpers_slurp(bp, &n1);
  cr_assert_not_null(after);
  cr_expect(n0 == n1 && memcmp(before, after, n0) == 0, "best.json changed by a failed write");
  cr_expect(count_entries(dir), "temporaries or partial files left in %s", dir);
  free(before);
  free(after);
  free(res);
  opt_destroy(o);
  rel_rmrf(dir);
}

/* ---- failures are results ---------------------------------------------- */

/* Point 0 (800 rad/s): the analytic level.  Point 1 (1200 rad/s): a result
 * that failed the way sim_run reports a quasi-static failure (GS_OK, steady
 * 0, status GS_ESOLVER, reason).  Rigid runs: analytic. */
static gs_status failing_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  gs_status st = testfn_point(ctx, p, r, err);
  if (st != GS_OK || p->model.support != SUPPORT_GES || p->operating.speed < 1000.0) return st;
  r->steady = 0;
  r->status = GS_ESOLVER;
  r->level_dB = (double)NAN;
  snprintf(r->reason, sizeof r->reason, "quasi-static equilibrium did not converge: test");
  return GS_OK;
}

/* As failing_point, but the evaluator itself fails (GS_ESOLVER returned,
 * as a CVODE failure that is no result). */
static gs_status erroring_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  gs_status st = testfn_point(ctx, p, r, err);
  if (st != GS_OK || p->model.support != SUPPORT_GES || p->operating.speed < 1000.0) return st;
  return gs_error_set(err, GS_ESOLVER, "CVODE: test failure at t = 0.001 s");
}

static void penalised_run(par_point_fn fn, const char *want_reason)
{
  gs_params p;
  rel_params(&p);
  char *dir = rel_tmpdir();
  char path[700];
  snprintf(path, sizeof path, "%s/store.sqlite", dir);
  opt_store *store = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 0, 0x1234abcdULL, NULL, STORE_BUSY_MS, &store, &e), GS_OK, "%s",
               e.msg);
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  opt_setup s;
  memset(&s, 0, sizeof s);
  s.base = &p;
  s.point_fn = fn;
  s.point_ctx = &tc;
  s.static_fn = testfn_static;
  s.store = store;
  s.jobs = 1;
  opt_run *o = NULL;
  cr_assert_eq(opt_create(&s, &o, &e), GS_OK, "%s", e.msg);
  opt_result *res = calloc(1, sizeof *res);
  cr_assert_not_null(res);
  cr_assert_eq(opt_solve(o, res, &e), GS_OK, "%s", e.msg);
  /* opt.h: a failed point gets the largest steady level of the design
   * plus design.failure_penalty (10 dB); energy mean with weights 1, 3 */
  double L1 = testfn_level(21, 0.47e-3, 1.3e-3, 3.1 * M_PI / 180.0, 1000.0, 800.0);
  double L2 = L1 + 10.0;
  double f = 10.0 * log10((pow(10.0, L1 / 10.0) + 3.0 * pow(10.0, L2 / 10.0)) / 4.0);
  cr_expect_float_eq(res->objective, f, 1e-9, "objective %.12g, expected %.12g", res->objective,
                     f);
  cr_expect(strncmp(res->status, "partial", 7) == 0, "%s", res->status);
  /* the store's points table holds the failure with its status and reason */
  opt_design d = {21, 0.47e-3, 1.3e-3, 3.1 * M_PI / 180.0};
  opt_key k = design_key(&d);
  store_point sp;
  int found = 0;
  cr_assert_eq(store_find_point(store, &k, 1500.0, 1200.0, SUPPORT_GES, &sp, &found, &e), GS_OK,
               "%s", e.msg);
  cr_assert_eq(found, 1, "failed point not in the store");
  cr_expect_eq(sp.r.steady, 0);
  cr_expect_eq(sp.r.status, GS_ESOLVER);
  cr_expect_not_null(strstr(sp.r.reason, want_reason), "%s", sp.r.reason);
  free(res);
  opt_destroy(o);
  store_destroy(store);
  rel_rmrf(dir);
}

Test(rel_failures, optimiser_penalises_and_stores_failed_points, .timeout = 30)
{
  penalised_run(failing_point, "quasi-static equilibrium did not converge");
  penalised_run(erroring_point, "CVODE: test failure");
}

Test(rel_failures, simulate_json_reports_failures_as_results, .timeout = 60)
{
  char *dir = rel_tmpdir();
  struct {
    const char *const *args;
    const char *reason;
  } cases[] = {
    {RARGS("simulate", CFG, "--support", "rigid", "--json", "--set", "model.slices=4", "--set",
           "solver.max_steps=50"),
     "CVODE: step budget spent"},
    {RARGS("simulate", CFG, "--support", "ges", "--json", "--fr", "9e6", "--set",
           "model.slices=4"),
     "quasi-static equilibrium did not converge"},
    {RARGS("simulate", CFG, "--support", "rigid", "--json", "--set", "model.slices=4", "--set",
           "steady.tolerance=1e-9", "--set", "steady.max_revolutions=2", "--set",
           "steady.measure_revolutions=1"),
     "not steady"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    rel_run r;
    rel_exec(&r, dir, cases[i].args, 30.0);
    cr_expect_eq(r.status, 1, "case %zu: exit %d:\n%s", i, r.status, r.err);
    json_error_t je;
    json_t *j = json_loads(r.out, 0, &je);
    cr_assert_not_null(j, "case %zu: stdout is not JSON: %s\n%s", i, je.text, r.out);
    cr_expect(json_is_false(json_object_get(j, "steady")), "case %zu", i);
    const char *reason = json_string_value(json_object_get(j, "reason"));
    cr_expect(reason && strstr(reason, cases[i].reason), "case %zu: reason '%s'", i,
              reason ? reason : "(none)");
    json_decref(j);
    rel_free(&r);
  }
  rel_rmrf(dir);
}
