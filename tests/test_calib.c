/* test_calib.c - the calibration of studies/calib.h against known answers:
 *
 *   - a linear toy L_i = a_i + x_i theta (one parameter) and L_i = theta_1
 *     + theta_2 x_i (two): the estimate, its sd, its correlation and the
 *     95 % interval against the weighted least-squares closed forms,
 *     sigma_hat^2 (X^T W X)^-1 with sigma_hat^2 = RSS / (n - p), and the t
 *     quantile against its table value;
 *   - a nonlinear model with a chaotic stand-in (a noise of 0.1 dB that
 *     changes with every parameter value, as the simulated level does) and
 *     measurement noise of 0.3 dB: the truth recovered within the interval,
 *     the interval informative, and coverage over 20 noise seeds;
 *   - a flat direction: "not identified", with its profile over the box;
 *   - form selection: data made by a known form are preferred to another;
 *   - the data reader's every error with its exact FILE:LINE:COL message;
 *   - the command end to end on the analytic test objective
 *     (GESOPT_TEST_OBJECTIVE, optim/testfn.h): recovery, calibrated.yaml,
 *     the store serving a second run, --forms all, and bad data refused
 *     with exit 2 and nothing created.
 */
#include "io/config.h"
#include "optim/sample.h"
#include "optim/testfn.h"
#include "studies/calib.h"
#include "tests/helpers.h"

#include <criterion/criterion.h>
#include <dirent.h>
#include <gsl/gsl_cdf.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- analytic models -------------------------------------------------- */

typedef struct toy {
  int n, np;
  const double *a, *x;  /* per row                                       */
  int kind;             /* 0: a + x theta; 1: theta_1 + theta_2 x;
                           2: nonlinear in ln theta with chaos; 3: flat;
                           4: form B of the form-selection test          */
  double chaos_dB;      /* kind 2: the stand-in scatter                   */
  long calls;
} toy;

/* A reproducible "chaotic" deviation of sd about s for row i at theta:
 * the bits of theta hashed, mapped to a normal quantile. */
static double chaos(double theta, int i, double s)
{
  unsigned long long h = 1469598103934665603ull;
  unsigned char b[sizeof theta];
  memcpy(b, &theta, sizeof theta);
  for (size_t k = 0; k < sizeof b; k++) h = (h ^ b[k]) * 1099511628211ull;
  h = (h ^ (unsigned long long)i) * 1099511628211ull;
  double u = ((double)(h >> 11) + 0.5) / 9007199254740992.0;
  return s * gsl_cdf_ugaussian_Pinv(u);
}

static double toy_level(const toy *t, int i, const double *th)
{
  switch (t->kind) {
  case 0: return t->a[i] + t->x[i] * th[0];
  case 1: return th[0] + th[1] * t->x[i];
  case 2: {
    double l = log(th[0]);
    return t->a[i] - t->x[i] * 1.7 * l + 0.21 * l * l + chaos(th[0], i, t->chaos_dB);
  }
  case 3: return t->a[i];
  default: {
    double l = log(th[0]);
    return t->a[i] - 1.7 * l + 0.9 * t->x[i] * t->x[i] * l; /* another shape in the rows */
  }
  }
}

static gs_status toy_eval(void *ctx, int npts, const double *theta, double *L, gs_error *err)
{
  toy *t = ctx;
  (void)err;
  for (int k = 0; k < npts; k++) {
    t->calls++;
    for (int i = 0; i < t->n; i++) L[k * t->n + i] = toy_level(t, i, &theta[k * t->np]);
  }
  return GS_OK;
}

/* calib_fit of pb, asserted to succeed. */
static calib_result *fit_ok(const calib_problem *pb)
{
  calib_result *r = NULL;
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(calib_fit(pb, &r, &err), GS_OK, "%s", err.msg);
  return r;
}

/* ---- the linear toys: closed forms ------------------------------------- */

Test(calib, linear_one_parameter_closed_form)
{
  const double a[5] = {71.3, 69.8, 73.15, 70.6, 72.05};
  const double x[5] = {1.3, 2.9, 0.7, 4.1, 2.2};
  const double m[5] = {74.62, 77.31, 74.93, 80.87, 78.06};
  const double s[5] = {0.31, 0.27, 0.45, 0.38, 0.29};
  toy t = {5, 1, a, x, 0, 0.0, 0};
  calib_param par = {"toy.theta", 0.5, 4.5, 0};
  calib_problem pb = {5, m, s, 1, &par, 0, 7, toy_eval, &t};
  calib_result *r = fit_ok(&pb);
  /* weighted least squares by hand */
  double sxx = 0, sxy = 0;
  for (int i = 0; i < 5; i++) {
    double w = 1.0 / (s[i] * s[i]);
    sxx += w * x[i] * x[i];
    sxy += w * x[i] * (m[i] - a[i]);
  }
  double th = sxy / sxx, rss = 0;
  for (int i = 0; i < 5; i++) {
    double e = (a[i] + x[i] * th - m[i]) / s[i];
    rss += e * e;
  }
  double sd = sqrt(rss / 4.0 / sxx);
  const double t975_4 = 2.7764451051977987; /* t table, 4 dof */
  cr_expect_lt(fabs(r->est[0] - th), 1e-7 * th, "estimate %.12g against %.12g", r->est[0], th);
  cr_expect_lt(helpers_relerr(r->rss, rss), 1e-8, "rss %.12g against %.12g", r->rss, rss);
  cr_expect_lt(helpers_relerr(r->sd[0], sd), 1e-6, "sd %.12g against %.12g", r->sd[0], sd);
  cr_expect_lt(helpers_relerr(r->t_quantile, t975_4), 1e-9);
  cr_expect_lt(fabs(r->ci_lo[0] - (th - t975_4 * sd)), 1e-6);
  cr_expect_lt(fabs(r->ci_hi[0] - (th + t975_4 * sd)), 1e-6);
  cr_expect_eq(r->dof, 4);
  cr_expect_lt(helpers_relerr(r->aic, 5.0 * log(rss / 5.0) + 4.0), 1e-8);
  cr_expect(r->identified[0]);
  /* the model at the estimate and the surface agree where the model is
   * a polynomial of the surface's degree */
  for (int i = 0; i < 5; i++) cr_expect_lt(fabs(r->simulated[i] - r->surface[i]), 1e-8);
  calib_result_destroy(r);
}

Test(calib, linear_two_parameters_covariance_and_correlation)
{
  const double x[7] = {0.35, 1.1, 1.95, 2.6, 3.45, 4.2, 5.05};
  const double m[7] = {70.93, 72.71, 74.02, 75.86, 77.19, 78.95, 80.47};
  const double s[7] = {0.3, 0.35, 0.28, 0.41, 0.33, 0.3, 0.37};
  toy t = {7, 2, NULL, x, 1, 0.0, 0};
  calib_param par[2] = {{"toy.b0", 65.0, 75.0, 0}, {"toy.b1", 0.5, 3.5, 0}};
  calib_problem pb = {7, m, s, 2, par, 0, 3, toy_eval, &t};
  calib_result *r = fit_ok(&pb);
  double S = 0, Sx = 0, Sxx = 0, Sy = 0, Sxy = 0;
  for (int i = 0; i < 7; i++) {
    double w = 1.0 / (s[i] * s[i]);
    S += w, Sx += w * x[i], Sxx += w * x[i] * x[i], Sy += w * m[i], Sxy += w * x[i] * m[i];
  }
  double D = S * Sxx - Sx * Sx;
  double b1 = (S * Sxy - Sx * Sy) / D, b0 = (Sxx * Sy - Sx * Sxy) / D, rss = 0;
  for (int i = 0; i < 7; i++) {
    double e = (b0 + b1 * x[i] - m[i]) / s[i];
    rss += e * e;
  }
  double s2 = rss / 5.0;
  double sd0 = sqrt(s2 * Sxx / D), sd1 = sqrt(s2 * S / D), corr = -Sx / sqrt(S * Sxx);
  cr_expect_lt(fabs(r->est[0] - b0), 1e-6, "b0 %.10g against %.10g", r->est[0], b0);
  cr_expect_lt(fabs(r->est[1] - b1), 1e-7, "b1 %.10g against %.10g", r->est[1], b1);
  cr_expect_lt(helpers_relerr(r->sd[0], sd0), 1e-6, "sd0 %.10g against %.10g", r->sd[0], sd0);
  cr_expect_lt(helpers_relerr(r->sd[1], sd1), 1e-6, "sd1 %.10g against %.10g", r->sd[1], sd1);
  cr_expect_lt(fabs(r->corr[1] - corr), 1e-7, "corr %.10g against %.10g", r->corr[1], corr);
  cr_expect_lt(fabs(r->corr[2] - corr), 1e-7);
  cr_expect_lt(helpers_relerr(r->t_quantile, 2.5705818366147395), 1e-9); /* 5 dof, table */
  calib_result_destroy(r);
}

/* ---- noisy nonlinear: recovery and coverage ------------------------------ */

static const double nl_a[8] = {77.1, 76.4, 75.8, 78.2, 74.9, 76.6, 73.3, 79.05};
static const double nl_x[8] = {1.0, 0.85, 1.2, 0.95, 1.1, 0.7, 1.3, 0.9};

/* Measured levels: the model at theta_true without chaos plus N(0, sd). */
static void nl_measure(double theta_true, double sd, unsigned long long seed, double *m)
{
  toy t = {8, 1, nl_a, nl_x, 2, 0.0, 0};
  gsl_rng *g = sample_rng((unsigned long)seed);
  cr_assert_not_null(g);
  const double th[2] = {theta_true, 0.0}; /* toy_level reads up to two */
  for (int i = 0; i < 8; i++)
    m[i] = toy_level(&t, i, th) + sd * gsl_cdf_ugaussian_Pinv(gsl_rng_uniform_pos(g));
  gsl_rng_free(g);
}

Test(calib, noisy_recovery_and_coverage, .timeout = 60)
{
  const double truth = 0.06, sd = 0.3, chaos_dB = 0.1;
  double s[8], m[8];
  for (int i = 0; i < 8; i++) s[i] = sqrt(sd * sd + chaos_dB * chaos_dB);
  calib_param par = {"ges.damping_ratio", 0.005, 0.3, 1};
  int covered = 0, runs = 20;
  for (int k = 0; k < runs; k++) {
    nl_measure(truth, sd, 1000u + (unsigned)k, m);
    toy t = {8, 1, nl_a, nl_x, 2, chaos_dB, 0};
    calib_problem pb = {8, m, s, 1, &par, 0, 35, toy_eval, &t};
    calib_result *r = fit_ok(&pb);
    cr_expect_eq(t.calls, 2 * 7 + 1, "two stages of 7 points and the estimate");
    int c = r->ci_lo[0] <= truth && truth <= r->ci_hi[0];
    covered += c;
    cr_expect_lt(r->ci_hi[0] - r->ci_lo[0], 0.1, "seed %d: interval [%g, %g] not informative", k,
                 r->ci_lo[0], r->ci_hi[0]);
    cr_expect(r->identified[0], "seed %d", k);
    if (k == 0) cr_expect(c, "seed 0: %g not in [%g, %g]", truth, r->ci_lo[0], r->ci_hi[0]);
    calib_result_destroy(r);
  }
  /* 95 % nominal: at least 16 of 20 (P(X >= 16) = 0.997 at 95 %) */
  cr_expect_geq(covered, 16, "%d of %d intervals cover the truth", covered, runs);
}

Test(calib, flat_direction_not_identified)
{
  const double a[4] = {70.2, 71.7, 69.4, 72.3};
  const double m[4] = {70.45, 71.38, 69.71, 72.02};
  const double s[4] = {0.3, 0.3, 0.3, 0.3};
  toy t = {4, 1, a, NULL, 3, 0.0, 0};
  calib_param par = {"ges.damping_ratio", 0.005, 0.3, 1};
  calib_problem pb = {4, m, s, 1, &par, 0, 5, toy_eval, &t};
  calib_result *r = fit_ok(&pb);
  cr_expect_not(r->identified[0]);
  cr_expect(isinf(r->sd[0]), "sd %g", r->sd[0]);
  /* the profile is flat: its interval is the whole box */
  cr_expect_eq(r->prof_lo[0], 0.005);
  cr_expect_lt(helpers_relerr(r->prof_hi[0], 0.3), 1e-12);
  calib_result_destroy(r);
}

Test(calib, form_selection_prefers_the_generating_form)
{
  double s[8], m[8];
  for (int i = 0; i < 8; i++) s[i] = 0.3;
  nl_measure(0.06, 0.2, 77u, m);
  calib_param par = {"ges.damping_ratio", 0.005, 0.3, 1};
  double aic[2];
  for (int f = 0; f < 2; f++) {
    toy t = {8, 1, nl_a, nl_x, f == 0 ? 2 : 4, 0.0, 0};
    calib_problem pb = {8, m, s, 1, &par, 0, 35, toy_eval, &t};
    calib_result *r = fit_ok(&pb);
    aic[f] = r->aic;
    calib_result_destroy(r);
  }
  int tied[3];
  double margin;
  cr_expect_eq(calib_prefer(aic, 2, tied, &margin), 0, "AIC %g, %g", aic[0], aic[1]);
  cr_expect_gt(margin, CALIB_AIC_TIE);
  cr_expect_not(tied[1]);
  /* within 2 units: tied; a failed form (NaN) is never preferred */
  const double close[3] = {10.0, 11.5, NAN};
  cr_expect_eq(calib_prefer(close, 3, tied, &margin), 0);
  cr_expect(tied[1]);
  cr_expect_not(tied[2]);
  cr_expect_lt(fabs(margin - 1.5), 1e-15);
}

/* ---- the data reader ----------------------------------------------------- */

static void write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fputs(text, f);
  fclose(f);
}

/* The reader's message for TEXT (asserted GS_EINPUT), its first line. */
static void data_error(const char *text, int min_rows, char *msg, size_t size)
{
  char path[] = "/tmp/gesopt_calib_XXXXXX";
  int fd = mkstemp(path);
  cr_assert_geq(fd, 0);
  close(fd);
  write_file(path, text);
  gs_params p;
  cfg_defaults(&p);
  calib_data *d = NULL;
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(calib_data_read(path, &p, min_rows, &d, &err), GS_EINPUT, "%s", text);
  cr_assert_null(d);
  /* the file's name replaced by FILE */
  const char *m = err.msg;
  size_t n = strlen(path);
  cr_assert_eq(strncmp(m, path, n), 0, "%s", m);
  snprintf(msg, size, "FILE%s", m + n);
  char *nl = strchr(msg, '\n');
  if (nl) *nl = '\0';
  unlink(path);
}

Test(calib, data_errors_name_file_line_column)
{
  char msg[1024];
  data_error("support,radial_load_N,speed_rpm\nges,1000,6000\n", 2, msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:1:1: column 'level_dB': missing (required: support, "
                        "radial_load_N, speed_rpm, level_dB)");
  data_error("support,radial_load_N,speed_rpm,levle_dB\n", 2, msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:1:33: column 'levle_dB': unknown column, did you mean 'level_dB'?");
  data_error("support,radial_load_N,speed_rpm,level_dB,ges.arc_cont\n", 2, msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:1:42: column 'ges.arc_cont': neither a data column nor a config "
                        "key: unknown key 'ges.arc_cont', did you mean 'ges.arc_count'?");
  data_error("support,radial_load_N,speed_rpm,level_dB\nges,1000,6000,\nges,1000,6000,75\n", 2,
             msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:2:15: column 'level_dB': empty value");
  data_error("support,radial_load_N,speed_rpm,level_dB\nges,1000,6000,75.2\nges, inf,6000,75\n",
             2, msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:3:6: column 'radial_load_N': expected a finite number, found 'inf'");
  data_error("# rig 3\nsupport,radial_load_N,speed_rpm,level_dB,ges.arc_count\n"
             "ges,1000,6000,75.2,24\nges,1000,6000,75,500\n",
             2, msg, sizeof msg);
  cr_expect(strncmp(msg, "FILE:4:18: column 'ges.arc_count': ", 35) == 0, "%s", msg);
  cr_expect(strstr(msg, "expected") != NULL, "%s", msg);
  data_error("support,radial_load_N,speed_rpm,level_dB,ges.beam_thickness_mm\n"
             "ges,1000,6000,75.2,0.0004\nges,1000,6000,75,0.4\n",
             2, msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:2:20: column 'ges.beam_thickness_mm': ges.beam_thickness_mm = "
                        "0.0004: expected 0.05-10 mm");
  data_error("support,radial_load_N,speed_rpm,level_dB\nsteel,1000,6000,75.2\nges,1,6,7\n", 2,
             msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:2:1: column 'support': expected ges or rigid, found 'steel'");
  data_error("support,radial_load_N,speed_rpm,level_dB\nges,1000,6000,75.2\n", 2, msg,
             sizeof msg);
  cr_expect_str_eq(msg, "FILE:2:1: 1 rows for 1 fitted parameters: need at least 2 "
                        "(parameters + 1)");
  data_error("support,radial_load_N,speed_rpm,level_dB,quantity\nges,1000,6000,75.2,sensor\n"
             "ges,1000,6000,75,inner_ring\n",
             2, msg, sizeof msg);
  cr_expect(strncmp(msg, "FILE:2:20: column 'quantity': sensor: ", 38) == 0, "%s", msg);
  data_error("support,radial_load_N,speed_rpm,level_dB\nges,1000,6000\n", 1, msg, sizeof msg);
  cr_expect_str_eq(msg, "FILE:2:10: 3 cells, the header has 4");
}

Test(calib, data_reads_rows_and_key_columns)
{
  char path[] = "/tmp/gesopt_calib_XXXXXX";
  int fd = mkstemp(path);
  cr_assert_geq(fd, 0);
  close(fd);
  write_file(path, "# a comment\nsupport, radial_load_N,speed_rpm,level_dB,sd_dB,ges.arc_count\r\n"
                   "ges,600,6000,74.25,0.35,20\r\n\nrigid,1000,10000,77.5,0.2,24\n");
  gs_params p;
  cfg_defaults(&p);
  calib_data *d = NULL;
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(calib_data_read(path, &p, 2, &d, &err), GS_OK, "%s", err.msg);
  cr_expect_eq(d->nrows, 2);
  cr_expect_eq(d->row[0].line, 3);
  cr_expect_eq(d->row[1].line, 5);
  cr_expect_eq(d->row[0].support, SUPPORT_GES);
  cr_expect_eq(d->row[1].support, SUPPORT_RIGID);
  cr_expect_eq(d->row[0].sd_dB, 0.35);
  cr_expect_eq(d->row[1].level_dB, 77.5);
  cr_expect_eq(d->nkeys, 1);
  cr_expect_str_eq(d->key[0], "ges.arc_count");
  gs_params q;
  cr_assert_eq(calib_row_params(&p, d, 0, &q, &err), GS_OK, "%s", err.msg);
  cr_expect_eq(q.ges.arc_count, 20);
  cr_expect_eq(q.operating.radial_load, 600.0);
  cr_expect_lt(helpers_relerr(q.operating.speed, 6000.0 * 2.0 * M_PI / 60.0), 1e-15);
  calib_data_destroy(d);
  unlink(path);
}

Test(calib, fit_option_errors)
{
  gs_params p;
  cfg_defaults(&p);
  calib_param q[2];
  gs_error err;
  gs_error_clear(&err);
  cr_expect_eq(calib_parse_fit("ges.damping_ratio=0.3:0.005", &q[0], &err), GS_EINPUT);
  cr_expect_str_eq(err.msg, "--fit ges.damping_ratio=0.3:0.005: expected finite LO < HI");
  cr_expect_eq(calib_parse_fit("ges.damping_ratio", &q[0], &err), GS_EINPUT);
  cr_assert_eq(calib_parse_fit("ges.damping_ratio=0.005:0.3", &q[0], &err), GS_OK);
  cr_expect(q[0].log_scale);
  cr_assert_eq(calib_parse_fit("lube.film_damping_ratio=0.02:0.1", &q[1], &err), GS_OK);
  cr_expect_not(q[1].log_scale);
  cr_expect_eq(calib_check_fit(&p, q, 2, &err), GS_OK, "%s", err.msg);
  cr_assert_eq(calib_parse_fit("ges.damping_ratio=0.005:3", &q[1], &err), GS_OK);
  cr_expect_eq(calib_check_fit(&p, &q[1], 1, &err), GS_EINPUT);
  cr_assert_eq(calib_parse_fit("ges.beam_thickness_mm=0.3:0.5", &q[1], &err), GS_OK);
  cr_expect_eq(calib_check_fit(&p, &q[1], 1, &err), GS_EINPUT);
  cr_expect(strstr(err.msg, "a design variable") != NULL, "%s", err.msg);
  cr_assert_eq(calib_parse_fit("ges.damping_ratio=0.01:0.2", &q[1], &err), GS_OK);
  cr_expect_eq(calib_check_fit(&p, q, 2, &err), GS_EINPUT);
  cr_expect(strstr(err.msg, "fitted twice") != NULL, "%s", err.msg);
}

/* ---- the command on the analytic objective --------------------------------- */

/* Rig data of the test objective under modal / beam at zeta = 0.06 with a
 * damping term of 3 dB (GESOPT_TEST_DAMPING_DB), plus fixed deviations of
 * sd about 0.3 dB. */
static void write_rig(const char *path)
{
  static const double dev[8] = {0.21, -0.34, 0.08, 0.41, -0.17, -0.26, 0.05, 0.29};
  gs_params p;
  cfg_defaults(&p);
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  tc.damping_dB = 3.0;
  tc.damping_ref = 0.04;
  cr_assert_eq(cfg_set(&p, "ring.flexure=modal", "test", NULL), GS_OK);
  cr_assert_eq(cfg_set(&p, "ges.damping_ratio=0.06", "test", NULL), GS_OK);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fprintf(f, "support,radial_load_N,speed_rpm,level_dB,sd_dB\n");
  int k = 0;
  for (int s = 0; s < 2; s++)
    for (int l = 0; l < 3; l++, k++) {
      double F = 600.0 + 400.0 * l, w = (6000.0 + 4000.0 * s) * 2.0 * M_PI / 60.0;
      double L = testfn_level(p.ges.arc_count, p.ges.beam_thickness, p.ges.groove_gap,
                              p.ges.transition_angle, F, w) +
                 testfn_damping_dB(&tc, &p);
      fprintf(f, "ges,%g,%g,%.4f,0.3\n", F, 6000.0 + 4000.0 * s, L + dev[k]);
    }
  for (int s = 0; s < 2; s++, k++) {
    double w = (6000.0 + 4000.0 * s) * 2.0 * M_PI / 60.0;
    fprintf(f, "rigid,1000,%g,%.4f,0.3\n", 6000.0 + 4000.0 * s, 75.0 + 2.0 * w / 1000.0 + dev[k]);
  }
  fclose(f);
}

static json_t *load_json(const char *dir, const char *name)
{
  char path[400];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s: %s", path, je.text);
  return j;
}

/* A fresh folder from template dir (mkdtemp), its data file path
 * DIR/rig.csv and run folder path DIR/cal. */
static void run_dir(char *dir, char *data, size_t dsize, char *out, size_t osize)
{
  cr_assert_not_null(mkdtemp(dir));
  snprintf(data, dsize, "%s/rig.csv", dir);
  snprintf(out, osize, "%s/cal", dir);
}

Test(calib, cli_end_to_end_on_the_test_objective, .timeout = 120)
{
  char dir[] = "/tmp/gesopt_calcli_XXXXXX", data[300], out[300];
  run_dir(dir, data, sizeof data, out, sizeof out);
  write_rig(data);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DAMPING_DB", "3", 1);
  const char *args[] = {"calibrate", "configs/default.yaml", "--data", data, "--fit",
                        "ges.damping_ratio=0.005:0.3", "--set", "ring.flexure=modal", "--set",
                        "ges.coupling=beam", "--out", out, "--quiet", NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 100.0, &to), 0);
  json_t *j = load_json(out, "calibration.json");
  json_t *p0 = json_array_get(json_object_get(j, "parameters"), 0);
  double est = json_real_value(json_object_get(p0, "estimate"));
  json_t *ci = json_object_get(p0, "ci95");
  double lo = json_real_value(json_array_get(ci, 0)), hi = json_real_value(json_array_get(ci, 1));
  cr_expect(lo <= 0.06 && 0.06 <= hi, "0.06 not in [%g, %g] (estimate %g)", lo, hi, est);
  cr_expect_lt(hi - lo, 0.1);
  cr_expect(json_is_true(json_object_get(p0, "identified")));
  cr_expect_eq(json_array_size(json_object_get(j, "rows")), 8);
  cr_expect_eq(json_integer_value(json_object_get(j, "dof")), 7);
  json_decref(j);
  /* calibrated.yaml: the config with the estimate and the form */
  char yaml[400];
  snprintf(yaml, sizeof yaml, "%s/calibrated.yaml", out);
  gs_params c;
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(cfg_load(yaml, NULL, 0, &c, &err), GS_OK, "%s", err.msg);
  cr_expect_lt(helpers_relerr(c.ges.damping_ratio, est), 1e-9);
  cr_expect_eq(c.ring.flexure, RING_MODAL);
  /* again: everything from the store */
  const char *again[] = {"calibrate", "configs/default.yaml", "--data", data, "--fit",
                         "ges.damping_ratio=0.005:0.3", "--set", "ring.flexure=modal", "--set",
                         "ges.coupling=beam", "--out", out, "--quiet", NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, again), 100.0, &to), 0);
  char path[400];
  snprintf(path, sizeof path, "%s/stdout", dir);
  char *so = helpers_slurp(path, NULL);
  cr_assert_not_null(so);
  cr_expect(strstr(so, " 0 simulated (") != NULL, "%s", so);
  free(so);
  /* --forms all: a modal form preferred, the quasi-static ones (no damping
   * term in the test objective) not identified */
  const char *all[] = {"calibrate", "configs/default.yaml", "--data", data, "--fit",
                       "ges.damping_ratio=0.005:0.3", "--forms", "all", "--out", out, "--quiet",
                       NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, all), 100.0, &to), 0);
  j = load_json(out, "calibration.json");
  const char *pf = json_string_value(json_object_get(j, "preferred_form"));
  cr_assert_not_null(pf);
  cr_expect(strncmp(pf, "modal /", 7) == 0, "%s", pf);
  json_t *forms = json_object_get(j, "forms");
  cr_expect_eq(json_array_size(forms), GES_FORM_COUNT);
  for (size_t k = 0; k < json_array_size(forms); k++) {
    json_t *fk = json_array_get(forms, k);
    int modal = strcmp(json_string_value(json_object_get(fk, "ring_flexure")), "modal") == 0;
    json_t *q0 = json_array_get(json_object_get(fk, "parameters"), 0);
    cr_expect_eq(json_is_true(json_object_get(q0, "identified")), modal, "form %zu", k);
  }
  json_decref(j);
  so = helpers_slurp(path, NULL);
  cr_expect(strstr(so, "do not tell it apart") != NULL, "%s", so);
  free(so);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

Test(calib, cli_bad_data_exit_2_nothing_created, .timeout = 30)
{
  char dir[] = "/tmp/gesopt_calbad_XXXXXX", data[300], out[300];
  run_dir(dir, data, sizeof data, out, sizeof out);
  write_file(data, "support,radial_load_N,speed_rpm,level_dB\nges,1000,6000,75\nges,1000,nan,75\n");
  const char *args[] = {"calibrate", "configs/default.yaml", "--data", data, "--fit",
                        "ges.damping_ratio=0.005:0.3", "--out", out, NULL};
  int to = 0;
  cr_expect_eq(helpers_wait(helpers_spawn(dir, args), 25.0, &to), 2);
  struct stat sb;
  cr_expect_neq(stat(out, &sb), 0, "the run folder was created");
  char path[400];
  snprintf(path, sizeof path, "%s/stderr", dir);
  char *se = helpers_slurp(path, NULL);
  cr_assert_not_null(se);
  char want[400];
  snprintf(want, sizeof want, "%s:3:10: column 'speed_rpm': expected a finite number, found 'nan'",
           data);
  cr_expect(strstr(se, want) != NULL, "%s", se);
  free(se);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

/* Rows of quantity sensor: data made by the test objective's own sensor
 * levels (optim/testfn.h testfn_sensor_dB: the level through the config's
 * SDOF housing at the roller pass frequency) at ges.damping_ratio = 0.06,
 * mixed with inner-ring rows, are fitted against sensor_level_dB: the
 * interval covers the truth and every residual is within the noise (the
 * housing's gain is 8-31 dB here, so reading the wrong level could not fit).
 * The same rows under a config without a sensor section: exit 2 naming the
 * row's quantity cell, nothing created. */
Test(calib, cli_sensor_rows, .timeout = 120)
{
  static const double dev[8] = {0.21, -0.34, 0.08, 0.41, -0.17, -0.26, 0.05, 0.29};
  char dir[] = "/tmp/gesopt_calsen_XXXXXX", data[300], out[300];
  run_dir(dir, data, sizeof data, out, sizeof out);
  gs_params p;
  cfg_defaults(&p);
  static const char *const sets[] = {"ring.flexure=modal", "ges.coupling=beam",
                                     "ges.damping_ratio=0.06", "sensor.mass_kg=2.5",
                                     "sensor.stiffness_N_per_m=2e8", "sensor.damping_ratio=0.05"};
  for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++)
    cr_assert_eq(cfg_set(&p, sets[i], "test", NULL), GS_OK, "%s", sets[i]);
  testfn_ctx tc;
  memset(&tc, 0, sizeof tc);
  tc.damping_dB = 3.0;
  tc.damping_ref = 0.04;
  FILE *f = fopen(data, "w");
  cr_assert_not_null(f);
  fprintf(f, "support,radial_load_N,speed_rpm,level_dB,sd_dB,quantity\n");
  int k = 0;
  double gain_min = INFINITY;
  for (int s = 0; s < 2; s++)
    for (int l = 0; l < 3; l++, k++) {
      p.operating.radial_load = 600.0 + 400.0 * l;
      p.operating.speed = (6000.0 + 4000.0 * s) * 2.0 * M_PI / 60.0;
      const int sensor = (k % 2) == 0;
      double L = testfn_level(p.ges.arc_count, p.ges.beam_thickness, p.ges.groove_gap,
                              p.ges.transition_angle, p.operating.radial_load, p.operating.speed) +
                 testfn_damping_dB(&tc, &p);
      if (sensor) L += testfn_sensor_dB(&p);
      gain_min = fmin(gain_min, fabs(testfn_sensor_dB(&p)));
      fprintf(f, "ges,%g,%g,%.4f,0.3,%s\n", p.operating.radial_load, 6000.0 + 4000.0 * s,
              L + dev[k], sensor ? "sensor" : "inner_ring");
    }
  for (int s = 0; s < 2; s++, k++) {
    p.operating.speed = (6000.0 + 4000.0 * s) * 2.0 * M_PI / 60.0;
    fprintf(f, "rigid,1000,%g,%.4f,0.3,sensor\n", 6000.0 + 4000.0 * s,
            75.0 + 2.0 * p.operating.speed / 1000.0 + testfn_sensor_dB(&p) + dev[k]);
  }
  fclose(f);
  cr_assert_gt(gain_min, 5.0, "the housing's gain %.3g dB is too small to tell", gain_min);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_TEST_DAMPING_DB", "3", 1);
  const char *args[] = {"calibrate", "configs/default.yaml", "--data", data, "--fit",
                        "ges.damping_ratio=0.005:0.3", "--set", "ring.flexure=modal", "--set",
                        "ges.coupling=beam", "--set", "sensor.mass_kg=2.5", "--set",
                        "sensor.stiffness_N_per_m=2e8", "--set", "sensor.damping_ratio=0.05",
                        "--out", out, "--quiet", NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 100.0, &to), 0);
  json_t *j = load_json(out, "calibration.json");
  json_t *p0 = json_array_get(json_object_get(j, "parameters"), 0);
  json_t *ci = json_object_get(p0, "ci95");
  double lo = json_real_value(json_array_get(ci, 0)), hi = json_real_value(json_array_get(ci, 1));
  cr_expect(lo <= 0.06 && 0.06 <= hi, "0.06 not in [%g, %g]", lo, hi);
  json_t *rows = json_object_get(j, "rows");
  cr_assert_eq(json_array_size(rows), 8);
  int nsensor = 0;
  for (size_t i = 0; i < json_array_size(rows); i++) {
    json_t *r = json_array_get(rows, i);
    nsensor += strcmp(json_string_value(json_object_get(r, "quantity")), "sensor") == 0;
    double res = json_real_value(json_object_get(r, "residual_dB"));
    cr_expect_lt(fabs(res), 1.0, "row %zu: residual %g dB", i, res);
  }
  cr_expect_eq(nsensor, 5);
  json_decref(j);
  /* one store of many models, not one file per parameter point */
  DIR *dd = opendir(out);
  cr_assert_not_null(dd);
  int stores = 0, per_point = 0;
  for (struct dirent *de; (de = readdir(dd)) != NULL;) {
    stores += strcmp(de->d_name, "store.sqlite") == 0;
    per_point += strncmp(de->d_name, "store-", 6) == 0;
  }
  closedir(dd);
  cr_expect_eq(stores, 1);
  cr_expect_eq(per_point, 0, "%d store-HASH.sqlite files", per_point);
  /* no sensor section: the first sensor row's quantity cell (line 2,
   * column 24: "ges,600,6000,NN.NNNN,0.3,sensor") */
  char out2[320];
  snprintf(out2, sizeof out2, "%s/none", dir);
  const char *none[] = {"calibrate", "configs/default.yaml", "--data", data, "--fit",
                        "ges.damping_ratio=0.005:0.3", "--out", out2, NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, none), 25.0, &to), 2);
  struct stat sb;
  cr_expect_neq(stat(out2, &sb), 0, "the run folder was created");
  char path[400], want[400];
  snprintf(path, sizeof path, "%s/stderr", dir);
  char *se = helpers_slurp(path, NULL);
  cr_assert_not_null(se);
  snprintf(want, sizeof want, "%s:2:%d: column 'quantity': sensor: the config has no sensor: "
           "section", data, (int)strlen("ges,600,6000,00.0000,0.3,") + 1);
  cr_expect(strstr(se, want) != NULL, "want '%s' in: %s", want, se);
  free(se);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

/* `mpirun -np 2 gesopt calibrate` gives the single-process calibration.json
 * byte for byte.  Under -np 2 rank 1 runs every simulation, each on the
 * config of its parameter point that rank 0 sends (par.h): the fitted
 * ges.damping_ratio moves the test objective's level, so a worker on the
 * config it loaded would give other levels and another fit.  Needs
 * mpirun (skipped without). */
Test(calib, mpirun_equals_single_process, .timeout = 120)
{
  const char *bin = getenv("GESOPT");
  if (!bin || access(bin, X_OK) != 0 || system("command -v mpirun >/dev/null 2>&1") != 0)
    cr_skip_test("GESOPT binary or mpirun not available");
  char *abs = realpath(bin, NULL);
  cr_assert_not_null(abs);
  char dir[] = "/tmp/gesopt_calmpi_XXXXXX", data[300], out[300];
  run_dir(dir, data, sizeof data, out, sizeof out);
  write_rig(data);
  char *cwd = getcwd(NULL, 0);
  cr_assert_not_null(cwd);
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "cd %s && export GESOPT_TEST_OBJECTIVE=1 GESOPT_TEST_DAMPING_DB=3 && "
           "%s calibrate %s/configs/default.yaml --data rig.csv --fit ges.damping_ratio=0.005:0.3 "
           "--set ring.flexure=modal --set ges.coupling=beam --out serial --quiet "
           ">serial.out 2>&1 && "
           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=detect_leaks=0 "
           "OMPI_MCA_rmaps_base_oversubscribe=1 mpirun --oversubscribe -np 2 %s calibrate "
           "%s/configs/default.yaml --data rig.csv --fit ges.damping_ratio=0.005:0.3 "
           "--set ring.flexure=modal --set ges.coupling=beam --out mpi --quiet >mpi.out 2>&1",
           dir, abs, cwd, abs, cwd);
  int rc = system(cmd);
  cr_assert_eq(rc, 0, "command failed: %s (see %s/*.out)", cmd, dir);
  char a[400], b[400];
  snprintf(a, sizeof a, "%s/serial/calibration.json", dir);
  snprintf(b, sizeof b, "%s/mpi/calibration.json", dir);
  size_t na = 0, nb = 0;
  char *ta = helpers_slurp(a, &na), *tb = helpers_slurp(b, &nb);
  cr_assert(ta && tb);
  cr_expect(na == nb && memcmp(ta, tb, na) == 0, "%s and %s differ", a, b);
  /* and the fit is the one the data were made for */
  json_t *j = load_json(dir, "mpi/calibration.json");
  json_t *ci = json_object_get(json_array_get(json_object_get(j, "parameters"), 0), "ci95");
  double lo = json_real_value(json_array_get(ci, 0)), hi = json_real_value(json_array_get(ci, 1));
  cr_expect(lo <= 0.06 && 0.06 <= hi, "0.06 not in [%g, %g]", lo, hi);
  json_decref(j);
  free(ta);
  free(tb);
  free(cwd);
  free(abs);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}
