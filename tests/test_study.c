/*
 * test_study.c - sweeps, envelope maps, tolerance sampling and sensitivity
 * ranking (studies/study.h) through the same path as the real runs (params
 * copies -> store -> par -> store) with analytic evaluators:
 *   - --vary parsing (lists, FROM:TO:STEP both ways, every bad input named);
 *   - grid product count and row-major order;
 *   - a sweep's rows, the served-from-store second run (zero evaluator
 *     calls), the rigid support simulated once per operating point, invalid
 *     points skipped, keys outside the model hash kept apart;
 *   - LHS stratification and seed reproducibility, the inverse normal CDF
 *     against tabulated quantiles, statistics against hand values;
 *   - Morris and central-difference rankings on functions with known
 *     effects; the CLI commands end to end (GESOPT_TEST_OBJECTIVE=1).
 */
#include <criterion/criterion.h>

#include "cli/cli.h"
#include "io/config.h"
#include "studies/study.h"
#include "optim/constraints.h"
#include "optim/sample.h"
#include "optim/testfn.h"

#include <gsl/gsl_cdf.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)

/* ---- helpers -------------------------------------------------------------- */

static void tmpdir(char *buf, size_t size)
{
  snprintf(buf, size, "/tmp/gesopt_study_XXXXXX");
  cr_assert_not_null(mkdtemp(buf));
}

static int exists(const char *dir, const char *name)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return access(path, F_OK) == 0;
}

static int count_lines(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  int n = 0, ch, last = '\n';
  while ((ch = fgetc(f)) != EOF) {
    if (ch == '\n') n++;
    last = ch;
  }
  if (last != '\n') n++;
  fclose(f);
  return n;
}

static int count_files_with_prefix(const char *dir, const char *prefix)
{
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) n++;
  closedir(d);
  return n;
}

static int gnuplot_on_path(void)
{
  return system("command -v gnuplot >/dev/null 2>&1") == 0;
}

/* Analytic evaluator: counts its calls; GES level depends on n, H, the
 * clearance and the unbalance, so keys outside the design show up. */
typedef struct count_ctx {
  int calls;
} count_ctx;

static double analytic_level(const gs_params *p)
{
  double L = 71.3 + 10.0 * log10(p->operating.radial_load / 1000.0) + 1.7e-3 * p->operating.speed +
             0.2e6 * p->bearing.clearance + 0.4e6 * p->operating.unbalance;
  if (p->model.support == SUPPORT_GES)
    L += 0.03 * (p->ges.arc_count - 23) * (p->ges.arc_count - 23) - 5.0 +
         1e6 * fabs(p->ges.beam_thickness - 0.43e-3) * 10.0;
  return L;
}

static gs_status count_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  (void)err;
  count_ctx *c = ctx;
#pragma omp atomic
  c->calls++;
  memset(r, 0, sizeof *r);
  r->steady = 1;
  r->status = GS_OK;
  r->level_dB = analytic_level(p);
  r->a_rms = 1e-6 * pow(10.0, r->level_dB / 20.0);
  r->f_vc = 1461.5;
  for (int k = 0; k < SIM_PEAKS; k++) r->peaks[k] = 1.0 / (k + 1);
  return GS_OK;
}

static void setup_for(study_setup *s, count_ctx *c, const char *dir, int jobs)
{
  memset(s, 0, sizeof *s);
  s->point_fn = count_point;
  s->point_ctx = c;
  s->out_dir = dir;
  s->jobs = jobs;
}

/* ---- parsing -------------------------------------------------------------- */

Test(study_parse, list_and_ranges)
{
  study_axis ax;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_parse_vary("ges.arc_count=16,20,24", &ax, &e), GS_OK);
  cr_assert_str_eq(ax.key, "ges.arc_count");
  cr_assert_eq(ax.count, 3);
  cr_assert_str_eq(ax.value[2], "24");
  cr_assert_float_eq(ax.num[1], 20.0, 0.0);

  cr_assert_eq(study_parse_vary("ges.beam_thickness_mm=0.25:0.45:0.05", &ax, &e), GS_OK);
  cr_assert_eq(ax.count, 5, "0.25..0.45 step 0.05 inclusive gives 5, got %d", ax.count);
  cr_assert_float_eq(ax.num[4], 0.45, 1e-12);
  cr_assert_str_eq(ax.value[1], "0.3");

  cr_assert_eq(study_parse_vary("operating.speed_rpm=14000:2000:-3000", &ax, &e), GS_OK);
  cr_assert_eq(ax.count, 5);
  cr_assert_float_eq(ax.num[4], 2000.0, 0.0);

  /* TO not on the step grid: stops at the last value below it */
  cr_assert_eq(study_parse_vary("k.x=1:2.05:0.5", &ax, &e), GS_OK);
  cr_assert_eq(ax.count, 3);
  cr_assert_float_eq(ax.num[2], 2.0, 1e-15);

  /* enum values stay text */
  cr_assert_eq(study_parse_vary("solver.linear_solver=dense,klu", &ax, &e), GS_OK);
  cr_assert(isnan(ax.num[0]));
}

Test(study_parse, bad_input_is_named)
{
  const char *bad[] = {"ges.arc_count", "=1,2", "ges.arc_count=", "k=1:2", "k=1:2:0",
                       "k=1:3:-1", "k=3:1:1", "k=a:2:1", "k=1,,2", "k=1:2:3:4", "k=0:1e9:1"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    study_axis ax;
    gs_error e;
    gs_error_clear(&e);
    cr_assert_eq(study_parse_vary(bad[i], &ax, &e), GS_EINPUT, "'%s' accepted", bad[i]);
    cr_assert(strstr(e.msg, "--vary") != NULL, "message for '%s' does not name --vary: %s", bad[i], e.msg);
    cr_assert(strstr(e.msg, bad[i]) != NULL, "message does not quote '%s': %s", bad[i], e.msg);
  }
  double v[8];
  int n = 0;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_parse_numbers("--loads", "600,x", v, 8, &n, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "--loads") != NULL);
  cr_assert_eq(study_parse_numbers("--loads", "-5,600", v, 8, &n, &e), GS_EINPUT);
  cr_assert_eq(study_parse_numbers("--loads", "200:2000:200", v, 8, &n, &e), GS_EINPUT,
               "10 values accepted into 8");
  cr_assert_eq(study_parse_numbers("--loads", "200:2000:450", v, 8, &n, &e), GS_OK);
  cr_assert_eq(n, 5);
  cr_assert_float_eq(v[4], 2000.0, 1e-9);
}

Test(study_parse, cli_exit_status_names_option)
{
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  char dir[64];
  tmpdir(dir, sizeof dir);
  char *argv1[] = {"sweep", "configs/default.yaml", "--vary", "ges.arc_count=16:32:0", "--out", dir, NULL};
  cr_assert_eq(cmd_sweep(6, argv1), 2);
  char *argv2[] = {"sweep", "configs/default.yaml", "--out", dir, NULL};
  cr_assert_eq(cmd_sweep(4, argv2), 2, "no --vary must be a usage error");
  char *argv3[] = {"sweep", "configs/default.yaml", "--vary", "ges.arc_cuont=16,20", "--out", dir, NULL};
  cr_assert_eq(cmd_sweep(6, argv3), 2, "unknown key must be a usage error");
  char *argv4[] = {"envelope", "configs/default.yaml", "--loads", "600:200:100", "--out", dir, NULL};
  cr_assert_eq(cmd_envelope(6, argv4), 2);
  char *argv5[] = {"robust", "configs/default.yaml", "--samples", "0", "--out", dir, NULL};
  cr_assert_eq(cmd_robust(6, argv5), 2);
}

/* ---- grid ------------------------------------------------------------------ */

Test(study_grid, product_count_and_order)
{
  study_axis *ax = calloc(3, sizeof *ax);
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_parse_vary("a.x=1,2,3", &ax[0], &e), GS_OK);
  cr_assert_eq(study_parse_vary("b.y=0:4:1", &ax[1], &e), GS_OK);
  cr_assert_eq(study_parse_vary("c.z=7,8", &ax[2], &e), GS_OK);
  long n = 0;
  cr_assert_eq(study_grid_count(ax, 3, 1000, &n, &e), GS_OK);
  cr_assert_eq(n, 30);
  int idx[3];
  study_grid_index(ax, 3, 29, idx);
  cr_assert(idx[0] == 2 && idx[1] == 4 && idx[2] == 1);
  study_grid_index(ax, 3, 7, idx); /* 7 = 0*10 + 3*2 + 1 */
  cr_assert(idx[0] == 0 && idx[1] == 3 && idx[2] == 1);
  cr_assert_eq(study_grid_count(ax, 3, 29, &n, &e), GS_EINPUT);
  free(ax);
}

/* ---- sweep through store and par ---------------------------------------- */

Test(study_sweep, rows_store_and_rigid_once)
{
  gs_params p;
  cfg_defaults(&p);
  char dir[64];
  tmpdir(dir, sizeof dir);
  study_axis *ax = calloc(2, sizeof *ax);
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_parse_vary("ges.arc_count=18,22,27", &ax[0], &e), GS_OK);
  cr_assert_eq(study_parse_vary("operating.radial_load_N=700,1300", &ax[1], &e), GS_OK);
  count_ctx cc = {0};
  study_setup s;
  setup_for(&s, &cc, dir, 2);
  study_sweep *sw = NULL;
  cr_assert_eq(study_sweep_run(&p, ax, 2, STUDY_BOTH, &s, &sw, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(sw->npoints, 6);
  cr_assert_eq(sw->nrows, 12);
  /* 6 GES points + the rigid bearing at 2 loads (design ignored) */
  cr_assert_eq(cc.calls, 8, "evaluator calls %d, expected 8", cc.calls);
  for (int i = 0; i < sw->nrows; i++) {
    const study_row *r = &sw->row[i];
    gs_params q = p;
    q.ges.arc_count = (int)ax[0].num[r->idx[0]];
    q.operating.radial_load = ax[1].num[r->idx[1]];
    q.model.support = (support_kind)r->support;
    cr_assert(r->valid && r->r.steady);
    cr_assert_float_eq(r->r.level_dB, analytic_level(&q), 1e-9);
    cr_assert_eq(r->support, i % 2 == 0 ? SUPPORT_RIGID : SUPPORT_GES);
    if (r->support != SUPPORT_GES) continue;
    /* against its point's rigid row: D = L_GES - L_rigid of the analytic
     * levels, classified against sqrt(2) x 0.3 x sqrt(8 / window) */
    gs_params qr = q;
    qr.model.support = SUPPORT_RIGID;
    const double D = analytic_level(&q) - analytic_level(&qr);
    cr_assert_float_eq(r->difference_dB, D, 1e-9);
    const double S = sqrt(2.0) * 0.3 * sqrt(8.0 / p.steady.measure_revolutions);
    cr_assert_eq(r->v.kind, D < -S ? VERDICT_QUIETER : D > S ? VERDICT_LOUDER : VERDICT_SAME);
    /* the design's own constraints, checked at its config */
    con_values cv;
    cr_assert_eq(con_evaluate(&q, con_max_load(&q), opt_static_ges, NULL, &cv, &e), GS_OK);
    cr_assert(r->con_checked);
    cr_assert_eq(r->feasible, cv.feasible);
  }
  cr_assert_eq(study_sweep_write(sw, dir, &e), GS_OK);
  char path[256];
  snprintf(path, sizeof path, "%s/sweep.csv", dir);
  cr_assert_eq(count_lines(path), 13);
  FILE *f = fopen(path, "r");
  char head[1024];
  cr_assert_not_null(fgets(head, sizeof head, f));
  fclose(f);
  cr_assert(strncmp(head, "point,ges.arc_count,operating.radial_load_N,support,valid,steady,served,"
                          "level_dB,housing_level_dB,a_rms_m_s2,cage_slip,f_vc_Hz,peak1_m_s2",
                    80) == 0, "header: %s", head);
  int commas = 0;
  for (char *c = head; *c; c++) commas += *c == ',';
  /* point, 2 keys, support valid steady served, 5 results, 5 peaks,
   * difference_dB verdict feasible min_margin_percent min_margin_constraint,
   * reason, travel_stop_contact */
  cr_assert_eq(commas, 1 + 2 + 4 + 5 + 5 + 5 + 1 + 1 - 1, "columns: %d commas", commas);
  cr_assert(exists(dir, "sweep.json"));
  cr_assert(exists(dir, "store.sqlite"));
  study_sweep_destroy(sw);

  /* the same sweep again: everything from the store */
  cc.calls = 0;
  cr_assert_eq(study_sweep_run(&p, ax, 2, STUDY_BOTH, &s, &sw, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(cc.calls, 0, "second run simulated %d points", cc.calls);
  for (int i = 0; i < sw->nrows; i++) {
    cr_assert(sw->row[i].served);
    /* the store serves what was simulated (issue 36 item 7), peaks too */
    for (int k = 0; k < SIM_PEAKS; k++)
      cr_assert_eq(sw->row[i].r.peaks[k], 1.0 / (k + 1), "served peak %d: %g", k + 1,
                   sw->row[i].r.peaks[k]);
  }
  study_sweep_destroy(sw);
  free(ax);
}

/* A ges key outside the design vector (it changes the model hash) gives
 * every GES row its own group, but the rigid support reads no ges.* value:
 * it is simulated once per operating point, not once per row (issue 16). */
Test(study_sweep, rigid_once_per_point_over_a_hashed_ges_key)
{
  gs_params p;
  cfg_defaults(&p);
  char dir[64];
  tmpdir(dir, sizeof dir);
  study_axis *ax = calloc(2, sizeof *ax);
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_parse_vary("ges.width_mm=14.3,16,17.9", &ax[0], &e), GS_OK);
  cr_assert_eq(study_parse_vary("operating.radial_load_N=700,1300", &ax[1], &e), GS_OK);
  count_ctx cc = {0};
  study_setup s;
  setup_for(&s, &cc, dir, 1);
  study_sweep *sw = NULL;
  cr_assert_eq(study_sweep_run(&p, ax, 2, STUDY_BOTH, &s, &sw, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(sw->nrows, 12);
  /* 6 GES rows + the rigid bearing at 2 loads */
  cr_assert_eq(cc.calls, 8, "evaluator calls %d, expected 8", cc.calls);
  for (int i = 0; i < sw->nrows; i++) cr_assert(sw->row[i].valid && sw->row[i].r.steady);
  study_sweep_destroy(sw);
  free(ax);
}

Test(study_sweep, invalid_points_are_recorded_not_run)
{
  gs_params p;
  cfg_defaults(&p);
  study_axis ax;
  gs_error e;
  gs_error_clear(&e);
  /* n = 24: span 15 deg - alpha; alpha = 16.5 deg leaves no beam */
  cr_assert_eq(study_parse_vary("ges.transition_angle_deg=2.5,16.5,3.1", &ax, &e), GS_OK);
  count_ctx cc = {0};
  study_setup s;
  setup_for(&s, &cc, NULL, 1);
  study_sweep *sw = NULL;
  cr_assert_eq(study_sweep_run(&p, &ax, 1, STUDY_GES, &s, &sw, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(sw->nrows, 3);
  cr_assert_eq(cc.calls, 2);
  cr_assert(sw->row[0].valid && !sw->row[1].valid && sw->row[2].valid);
  cr_assert(strncmp(sw->row[1].reason, "invalid:", 8) == 0, "reason: %s", sw->row[1].reason);
  study_sweep_destroy(sw);
}

Test(study_sweep, non_design_keys_get_their_own_store)
{
  gs_params p;
  cfg_defaults(&p);
  char dir[64];
  tmpdir(dir, sizeof dir);
  study_axis ax[2];
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_parse_vary("bearing.diametral_clearance_um=15,25", &ax[0], &e), GS_OK);
  cr_assert_eq(study_parse_vary("operating.unbalance_g_mm=0,3.7", &ax[1], &e), GS_OK);
  count_ctx cc = {0};
  study_setup s;
  setup_for(&s, &cc, dir, 1);
  study_sweep *sw = NULL;
  cr_assert_eq(study_sweep_run(&p, ax, 2, STUDY_RIGID, &s, &sw, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(cc.calls, 4, "4 different bearings must all be simulated, got %d", cc.calls);
  for (int i = 0; i < 4; i++) {
    gs_params q = p;
    q.bearing.clearance = ax[0].num[sw->row[i].idx[0]] * 1e-6;
    q.operating.unbalance = ax[1].num[sw->row[i].idx[1]] * 1e-6;
    q.model.support = SUPPORT_RIGID;
    cr_assert_float_eq(sw->row[i].r.level_dB, analytic_level(&q), 1e-9);
  }
  /* none of them is the base (20 um, no unbalance): four hashed stores */
  cr_assert(count_files_with_prefix(dir, "store-") >= 4);
  int sqlite_files = 0;
  DIR *d = opendir(dir);
  struct dirent *de;
  while ((de = readdir(d)) != NULL) {
    size_t L = strlen(de->d_name);
    if (L > 7 && strcmp(de->d_name + L - 7, ".sqlite") == 0) sqlite_files++;
  }
  closedir(d);
  cr_assert_eq(sqlite_files, 4);
  cr_assert(!exists(dir, "store.sqlite"));
  cr_assert_eq(study_hash(&p), cfg_model_hash(&p), "no operating extras: the model hash itself");
  gs_params q = p;
  q.operating.unbalance = 1e-6;
  cr_assert_neq(study_hash(&q), study_hash(&p), "unbalance must change the study hash");
  cr_assert_eq(cfg_model_hash(&q), cfg_model_hash(&p), "(it is outside the model hash)");
  study_sweep_destroy(sw);

  cc.calls = 0;
  cr_assert_eq(study_sweep_run(&p, ax, 2, STUDY_RIGID, &s, &sw, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(cc.calls, 0);
  study_sweep_destroy(sw);
}

/* ---- random numbers, LHS, quantiles, statistics ----------------------------- */

Test(study_lhs, stratified_and_seeded)
{
  const int n = 17, dim = 3;
  double u[17 * 3], w[17 * 3], x[17 * 3];
  gs_error e;
  gs_error_clear(&e);
  gsl_rng *r = sample_rng(20240611u);
  cr_assert_eq(sample_lhs(r, n, dim, u, &e), GS_OK);
  gsl_rng_free(r);
  for (int j = 0; j < dim; j++) {
    int hit[17] = {0};
    for (int i = 0; i < n; i++) {
      double v = u[i * dim + j];
      cr_assert(v > 0.0 && v < 1.0);
      hit[(int)floor(v * n)]++;
    }
    for (int k = 0; k < n; k++) cr_assert_eq(hit[k], 1, "dim %d stratum %d hit %d times", j, k, hit[k]);
  }
  r = sample_rng(20240611u);
  cr_assert_eq(sample_lhs(r, n, dim, w, &e), GS_OK);
  gsl_rng_free(r);
  cr_assert_eq(memcmp(u, w, sizeof u), 0, "same seed, different samples");
  r = sample_rng(20240612u);
  cr_assert_eq(sample_lhs(r, n, dim, x, &e), GS_OK);
  int same = 0;
  for (int i = 0; i < n * dim; i++) same += u[i] == x[i];
  cr_assert_eq(same, 0, "different seeds share %d values", same);
  cr_assert_eq(sample_lhs(r, 0, 3, x, &e), GS_EINPUT);
  gsl_rng_free(r);
}

Test(study_lhs, rng_uniform_moments)
{
  gsl_rng *r = sample_rng(7u);
  double s = 0.0, s2 = 0.0;
  const int N = 200000;
  for (int i = 0; i < N; i++) {
    double v = gsl_rng_uniform(r);
    cr_assert(v >= 0.0 && v < 1.0);
    s += v;
    s2 += v * v;
  }
  gsl_rng_free(r);
  /* mean 1/2, variance 1/12; 5 standard errors */
  cr_assert(fabs(s / N - 0.5) < 5.0 * sqrt(1.0 / 12.0 / N));
  cr_assert(fabs(s2 / N - s / N * (s / N) - 1.0 / 12.0) < 5.0 * sqrt(1.0 / 180.0 / N));
}

Test(study_lhs, normal_quantile)
{
  /* tabulated standard normal quantiles (the robust study's inverse CDF) */
  cr_assert_float_eq(gsl_cdf_ugaussian_Pinv(0.975), 1.959963984540054, 1e-12);
  cr_assert_float_eq(gsl_cdf_ugaussian_Pinv(0.5), 0.0, 1e-15);
  cr_assert_float_eq(gsl_cdf_ugaussian_Pinv(0.8413447460685429), 1.0, 1e-11);
  cr_assert_float_eq(gsl_cdf_ugaussian_Pinv(1e-10), -6.361340902404056, 1e-9);
  cr_assert_float_eq(gsl_cdf_ugaussian_Pinv(0.0123), -gsl_cdf_ugaussian_Pinv(1.0 - 0.0123), 1e-12);
}

Test(study_lhs, robust_designs_reproducible_and_bounded)
{
  opt_design nom = {22, 0.4137e-3, 1.0913e-3, 2.537 * DEG};
  const int n = 40;
  opt_design a[41], b[41], c[41];
  /* memcmp below compares whole structs: clear the padding after n */
  memset(a, 0, sizeof a);
  memset(b, 0, sizeof b);
  memset(c, 0, sizeof c);
  gs_error e;
  gs_error_clear(&e);
  const double tH = 0.011e-3, tP = 0.023e-3, tA = 0.13 * DEG;
  cr_assert_eq(study_robust_designs(&nom, tH, tP, tA, STUDY_UNIFORM, n, 99u, a, NULL, &e), GS_OK);
  cr_assert_eq(study_robust_designs(&nom, tH, tP, tA, STUDY_UNIFORM, n, 99u, b, NULL, &e), GS_OK);
  cr_assert_eq(study_robust_designs(&nom, tH, tP, tA, STUDY_UNIFORM, n, 100u, c, NULL, &e), GS_OK);
  cr_assert_eq(memcmp(a, b, sizeof a), 0);
  cr_assert_neq(memcmp(a + 1, c + 1, sizeof a - sizeof a[0]), 0);
  double lo = 1.0, hi = -1.0;
  for (int i = 1; i <= n; i++) {
    cr_assert_eq(a[i].n, 22);
    double z = (a[i].H - nom.H) / tH;
    cr_assert(fabs(z) <= 1.0 + 1e-3, "uniform sample outside the half-range: %g", z);
    lo = fmin(lo, z);
    hi = fmax(hi, z);
  }
  /* one sample in each of the 40 strata: the extremes lie in the end strata */
  cr_assert(lo < -1.0 + 2.0 / n + 1e-3 && hi > 1.0 - 2.0 / n - 1e-3);
  /* normal: the LHS mean of the quantiles is near zero, the spread near 1 */
  cr_assert_eq(study_robust_designs(&nom, tH, tP, tA, STUDY_NORMAL, n, 99u, a, NULL, &e), GS_OK);
  double m = 0.0, v = 0.0;
  for (int i = 1; i <= n; i++) m += (a[i].Hp - nom.Hp) / tP / n;
  for (int i = 1; i <= n; i++) v += pow((a[i].Hp - nom.Hp) / tP - m, 2) / (n - 1);
  cr_assert(fabs(m) < 0.05, "mean %g", m);
  cr_assert(fabs(sqrt(v) - 1.0) < 0.1, "std %g", sqrt(v));
}

Test(study_stats, hand_values)
{
  const double v[] = {2.385, 4.1, (double)NAN, 1.7, 3.3};
  study_stats s;
  study_stats_of(v, 5, &s);
  cr_assert_eq(s.count, 4);
  double mean = (2.385 + 4.1 + 1.7 + 3.3) / 4.0;
  cr_assert_float_eq(s.mean, mean, 1e-14);
  double ss = pow(2.385 - mean, 2) + pow(4.1 - mean, 2) + pow(1.7 - mean, 2) + pow(3.3 - mean, 2);
  cr_assert_float_eq(s.std, sqrt(ss / 3.0), 1e-14);
  cr_assert_float_eq(s.min, 1.7, 0.0);
  cr_assert_float_eq(s.max, 4.1, 0.0);
  /* sorted 1.7 2.385 3.3 4.1; type 7: h = 3 p */
  cr_assert_float_eq(s.p50, 0.5 * (2.385 + 3.3), 1e-14);
  cr_assert_float_eq(s.p05, 1.7 + 0.15 * (2.385 - 1.7), 1e-14);
  cr_assert_float_eq(s.p95, 3.3 + 0.85 * (4.1 - 3.3), 1e-14);
  study_stats_of(v + 2, 1, &s);
  cr_assert_eq(s.count, 0);
  cr_assert(isnan(s.mean));
}

/* ---- sensitivity ------------------------------------------------------------ */

static const double box_lo[OPT_NVAR] = {16.0, 0.2e-3, 0.4e-3, 1.0 * DEG};
static const double box_hi[OPT_NVAR] = {32.0, 0.8e-3, 1.6e-3, 5.0 * DEG};

/* J linear in the bound-scaled coordinates: mu* = |coefficient|. */
static gs_status linear_fn(void *ctx, int count, const opt_design *d, double *J, int *ok,
                           gs_error *err)
{
  (void)err;
  const double *coef = ctx;
  for (int i = 0; i < count; i++) {
    J[i] = 70.3;
    for (int v = 0; v < OPT_NVAR; v++)
      J[i] += coef[v] * (design_get(&d[i], v) - box_lo[v]) / (box_hi[v] - box_lo[v]);
    ok[i] = 1;
  }
  return GS_OK;
}

Test(study_sens, morris_linear_known_effects)
{
  const double coef[OPT_NVAR] = {6.1, -3.7, 0.45, 1.9}; /* n > H > alpha > H' */
  study_sens s, s2;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_morris(box_lo, box_hi, 6, 4, 31u, linear_fn, (void *)coef, &s, &e), GS_OK);
  cr_assert_eq(s.evaluations, 6 * (OPT_NVAR + 1));
  for (int v = 0; v < OPT_NVAR; v++) {
    cr_assert_eq(s.used[v], 6);
    cr_assert_float_eq(s.effect[v], fabs(coef[v]), 1e-9, "var %d: mu* %g", v, s.effect[v]);
    cr_assert_float_eq(s.mu[v], coef[v], 1e-9);
    cr_assert(s.sigma[v] < 1e-9);
  }
  cr_assert(s.rank[0] == OPT_N && s.rank[1] == OPT_H && s.rank[2] == OPT_ALPHA && s.rank[3] == OPT_HP);
  cr_assert_eq(study_morris(box_lo, box_hi, 6, 4, 31u, linear_fn, (void *)coef, &s2, &e), GS_OK);
  cr_assert_eq(memcmp(&s, &s2, sizeof s), 0, "same seed must give the same study");
  cr_assert_eq(study_morris(box_lo, box_hi, 6, 3, 31u, linear_fn, (void *)coef, &s2, &e), GS_EINPUT);
}

/* J with an interaction and a curvature: mu* by Monte Carlo is not closed
 * form, but the ranking is clear (n dominates, H' is inert). */
static gs_status nonlinear_fn(void *ctx, int count, const opt_design *d, double *J, int *ok,
                              gs_error *err)
{
  (void)ctx;
  (void)err;
  for (int i = 0; i < count; i++) {
    double un = (d[i].n - 16.0) / 16.0, uH = (d[i].H - 0.2e-3) / 0.6e-3;
    double ua = (d[i].alpha - 1.0 * DEG) / (4.0 * DEG);
    J[i] = 72.0 + 9.0 * (un - 0.45) * (un - 0.45) * 4.0 + 2.5 * uH * (1.0 + un) + 0.8 * ua;
    ok[i] = d[i].H < 0.75e-3; /* one corner fails: its effects are skipped */
  }
  return GS_OK;
}

Test(study_sens, morris_nonlinear_ranking)
{
  study_sens s;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_morris(box_lo, box_hi, 12, 4, 5u, nonlinear_fn, NULL, &s, &e), GS_OK);
  cr_assert(s.rank[0] == OPT_N && s.rank[1] == OPT_H && s.rank[2] == OPT_ALPHA && s.rank[3] == OPT_HP,
            "ranking %d %d %d %d", s.rank[0], s.rank[1], s.rank[2], s.rank[3]);
  cr_assert_float_eq(s.effect[OPT_HP], 0.0, 1e-12);
  cr_assert_float_eq(s.effect[OPT_ALPHA], 0.8, 1e-9);
  cr_assert(s.sigma[OPT_N] > 0.1, "curvature shows in sigma");
  cr_assert(s.used[OPT_H] < 12, "failed points must be skipped");
}

static gs_status quad_fn(void *ctx, int count, const opt_design *d, double *J, int *ok, gs_error *err)
{
  (void)err;
  const double *alpha_fail = ctx;
  for (int i = 0; i < count; i++) {
    J[i] = 0.3 * (d[i].n - 20) * (d[i].n - 20) + 16.0 * d[i].H * 1e3 + 0.5 * d[i].Hp * 1e3 +
           1.2 * d[i].alpha / DEG;
    ok[i] = !(alpha_fail && d[i].alpha > *alpha_fail);
  }
  return GS_OK;
}

Test(study_sens, central_differences_known_values)
{
  opt_design c = {24, 0.4e-3, 1.2e-3, 2.5 * DEG};
  double h[OPT_NVAR];
  study_fd_default_steps(h);
  cr_assert_float_eq(h[OPT_N], 2.0, 0.0);
  cr_assert_float_eq(h[OPT_H], 0.05e-3, 1e-18);
  cr_assert_float_eq(h[OPT_HP], 0.2e-3, 1e-18);
  cr_assert_float_eq(h[OPT_ALPHA], 0.5 * DEG, 1e-15);
  study_sens s;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_fd(&c, h, quad_fn, NULL, &s, &e), GS_OK);
  /* (J+ - J-)/2: quadratic 2 a (x - x0) h = 4.8; linear b h */
  cr_assert_float_eq(s.effect[OPT_N], 4.8, 1e-9);
  cr_assert_float_eq(s.effect[OPT_H], 0.8, 1e-9);
  cr_assert_float_eq(s.effect[OPT_HP], 0.1, 1e-9);
  cr_assert_float_eq(s.effect[OPT_ALPHA], 0.6, 1e-9);
  cr_assert(s.rank[0] == OPT_N && s.rank[1] == OPT_H && s.rank[2] == OPT_ALPHA && s.rank[3] == OPT_HP);
  /* alpha + h fails: one-sided J(x) - J(x - h) */
  double fail = 2.8 * DEG;
  cr_assert_eq(study_fd(&c, h, quad_fn, &fail, &s, &e), GS_OK);
  cr_assert_eq(s.used[OPT_ALPHA], 1);
  cr_assert_float_eq(s.effect[OPT_ALPHA], 0.6, 1e-9);
}

/* ---- envelope and robust through the engine --------------------------------- */

Test(study_envelope, map_and_difference)
{
  gs_params p;
  cfg_defaults(&p);
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.jobs = 2;
  study_envelope *env = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_envelope_run(&p, NULL, 0, NULL, 0, &s, &env, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(env->nl, 3);
  cr_assert_eq(env->ns, 3);
  cr_assert_float_eq(env->load[0], 600.0, 0.0);
  cr_assert_float_eq(env->speed[2], 14000.0 * M_PI / 30.0, 1e-9);
  const ges_params *g = &p.ges;
  for (int k = 0; k < 9; k++) {
    double F = env->load[k / 3], w = env->speed[k % 3];
    double Lg = testfn_level(g->arc_count, g->beam_thickness, g->groove_gap, g->transition_angle, F, w);
    double Lr = 75.0 + 10.0 * log10(F / 1000.0) + 2.0 * w / 1000.0;
    cr_assert_float_eq(env->req[1][k].r.level_dB, Lg, 1e-9);
    cr_assert_float_eq(env->req[0][k].r.level_dB, Lr, 1e-9);
  }
  char dir[64];
  tmpdir(dir, sizeof dir);
  cr_assert_eq(study_envelope_write(env, dir, &e), GS_OK);
  char path[256];
  snprintf(path, sizeof path, "%s/envelope.csv", dir);
  cr_assert_eq(count_lines(path), 10);
  study_envelope_destroy(env);
}

Test(study_robust, objective_distribution_reproducible)
{
  gs_params p;
  cfg_defaults(&p);
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = testfn_point;
  s.point_ctx = &tc;
  s.jobs = 2;
  study_robust *a = NULL, *b = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(study_robust_run(&p, 16, 77u, STUDY_NORMAL, &s, &a, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(study_robust_run(&p, 16, 77u, STUDY_NORMAL, &s, &b, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(a->npts, 9);
  cr_assert_eq(a->obj_stats.count, 16);
  cr_assert_eq(memcmp(a->objective, b->objective, 17 * sizeof(double)), 0);
  /* nominal: energy mean of the analytic levels, computed here */
  double sum = 0.0;
  const ges_params *g = &p.ges;
  for (int k = 0; k < 9; k++)
    sum += pow(10.0, testfn_level(g->arc_count, g->beam_thickness, g->groove_gap, g->transition_angle,
                                    a->load[k], a->speed[k]) / 10.0);
  cr_assert_float_eq(a->objective[0], 10.0 * log10(sum / 9.0), 1e-9);
  /* the default design (H 0.4 mm) sits on the slope of the analytic bowl
   * (optimum 0.43 mm): the spread follows tol_H: |dJ/dH| tol_H =
   * 2 (0.03/0.1) (0.01/0.1) = 0.06 dB, plus H', alpha terms */
  cr_assert(a->obj_stats.std > 0.02 && a->obj_stats.std < 0.2, "std %g", a->obj_stats.std);
  study_robust_destroy(a);
  study_robust_destroy(b);
}

Test(study_cli, sweep_envelope_robust_end_to_end)
{
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_GNUPLOT", gnuplot_on_path() ? "gnuplot" : "none", 1);
  char dir[64];
  tmpdir(dir, sizeof dir);
  char sdir[128], edir[128], rdir[128];
  snprintf(sdir, sizeof sdir, "%s/sweep", dir);
  snprintf(edir, sizeof edir, "%s/env", dir);
  snprintf(rdir, sizeof rdir, "%s/rob", dir);
  char *a1[] = {"sweep", "configs/default.yaml", "--vary", "ges.arc_count=16:32:4", "--out", sdir,
                "--jobs", "2", "--set", "design.tol_H_mm=0.012", NULL};
  cr_assert_eq(cmd_sweep(10, a1), 0);
  char path[256];
  snprintf(path, sizeof path, "%s/sweep.csv", sdir);
  cr_assert_eq(count_lines(path), 1 + 5 * 2);
  cr_assert(exists(sdir, "config.json") && exists(sdir, "report.html") && exists(sdir, "sweep.json"));
  if (gnuplot_on_path()) cr_assert(exists(sdir, "figures/sweep.svg"));

  char *a2[] = {"envelope", "configs/default.yaml", "--loads", "700,1300", "--speeds", "4000:12000:4000",
                "--out", edir, NULL};
  cr_assert_eq(cmd_envelope(8, a2), 0);
  snprintf(path, sizeof path, "%s/envelope.csv", edir);
  cr_assert_eq(count_lines(path), 1 + 2 * 3);
  if (gnuplot_on_path()) cr_assert(exists(edir, "figures/env_difference.svg"));

  char *a3[] = {"robust", "configs/default.yaml", "--samples", "8", "--seed", "3", "--method", "fd",
                "--out", rdir, NULL};
  cr_assert_eq(cmd_robust(10, a3), 0);
  snprintf(path, sizeof path, "%s/robust.csv", rdir);
  cr_assert_eq(count_lines(path), 1 + 1 + 8);
  snprintf(path, sizeof path, "%s/sensitivity.csv", rdir);
  cr_assert_eq(count_lines(path), 1 + 4);
  if (gnuplot_on_path()) cr_assert(exists(rdir, "figures/robust_hist.svg"));
}

/* ---- the failed-point rule (optim/par.h), as the optimiser's ------------- */

/* Fails every GES point with GS_ESOLVER (a result failure), counts calls. */
static gs_status failing_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  count_ctx *c = ctx;
#pragma omp atomic
  c->calls++;
  memset(r, 0, sizeof *r);
  if (p->model.support == SUPPORT_GES)
    return GS_FAIL(err, GS_ESOLVER, "test: CVode failed at t = 0.0137 s");
  r->steady = 1;
  r->level_dB = analytic_level(p);
  return GS_OK;
}

/* A point whose run failed (GS_ESOLVER) is a result: stored with its
 * status and reason, served on the next run (not simulated again) and
 * answered alike; a successful one likewise. */
Test(study_engine, failed_point_stored_and_served)
{
  char dir[256];
  tmpdir(dir, sizeof dir);
  gs_params p;
  cfg_defaults(&p);
  count_ctx cc = {0};
  study_setup s;
  setup_for(&s, &cc, dir, 1);
  s.point_fn = failing_point;
  gs_error e;
  gs_error_clear(&e);
  for (int pass = 0; pass < 2; pass++) {
    study_req q[2];
    memset(q, 0, sizeof q);
    q[0].p = &p;
    q[0].support = SUPPORT_GES;
    q[1].p = &p;
    q[1].support = SUPPORT_RIGID;
    cr_assert_eq(study_evaluate(&s, study_hash(&p), "test", 2, q, &e), GS_OK, "%s", e.msg);
    cr_expect_eq(cc.calls, 2, "pass %d: %d runs (the failed point simulated again?)", pass,
                 cc.calls);
    cr_expect_eq(q[0].served, pass);
    cr_expect_eq(q[0].status, GS_ESOLVER, "pass %d", pass);
    cr_expect_not_null(strstr(q[0].msg, "CVode failed at t = 0.0137 s"), "pass %d: %s", pass,
                       q[0].msg);
    cr_expect_eq(q[1].status, GS_OK);
    cr_expect_eq(q[1].served, pass);
  }
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}
