/* test_sensor.c - the accelerometer on the housing (src/signal/sensor.h,
 * the sensor: section of the config, sensor_level_dB of simulate) against
 * closed forms: the SDOF accelerance's resonance 1/(2 zeta m), its mass and
 * stiffness lines, a pure tone through a known housing (a hand-computed
 * level), the log-log interpolation of a measured accelerance, and the
 * simulated sensor level recomputed here from the run's own transmitted
 * force by a direct DFT; the config's refusals with FILE:LINE:COL. */
#include "helpers.h"
#include "io/config.h"
#include "physics/ring.h"
#include "signal/sensor.h"
#include "signal/sig.h"

#include <complex.h>
#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define FS 51200.0
#define N 4096 /* df = 12.5 Hz */

/* a plausible rig housing: 2.5 kg on 2e8 N/m (f_n = 1423.5 Hz), 5 % damping */
#define HM 2.5
#define HK 2.0e8
#define HZ 0.05

static sensor_params sdof(void)
{
  sensor_params s;
  memset(&s, 0, sizeof s);
  s.mass = HM;
  s.stiffness = HK;
  s.damping_ratio = HZ;
  return s;
}

Test(sensor, sdof_closed_form)
{
  const double wn = sqrt(HK / HM), fn = wn / (2.0 * M_PI);
  /* at resonance the spring and the mass cancel: H = -wn^2 / (i c wn) =
   * i / (2 zeta m): magnitude 1/(2 zeta m) = 4 per kg here, phase +90 deg */
  double complex h = sensor_sdof_accelerance(HM, HK, HZ, fn);
  cr_expect_float_eq(cabs(h), 1.0 / (2.0 * HZ * HM), 1e-12, "|H(fn)| %.15g", cabs(h));
  cr_expect_float_eq(carg(h), M_PI / 2.0, 1e-12, "arg H(fn) %.15g", carg(h));
  /* far above: the mass line a/F -> 1/m; far below: the stiffness line
   * a/F -> -w^2 / k */
  /* (the relative departures are 2 zeta f/f_n and (f/f_n)^2 below, 2 zeta
   * f_n/f and (f_n/f)^2 above: 1e-6 at five decades) */
  h = sensor_sdof_accelerance(HM, HK, HZ, 1e5 * fn);
  cr_expect_lt(cabs(h - 1.0 / HM) * HM, 1e-5, "mass line %.9g", creal(h));
  const double fl = 1e-5 * fn, wl = 2.0 * M_PI * fl;
  h = sensor_sdof_accelerance(HM, HK, HZ, fl);
  cr_expect_lt(cabs(h + wl * wl / HK) / (wl * wl / HK), 1e-5, "stiffness line %.9g", creal(h));
  /* a generic frequency in real arithmetic: H = -w^2 (D - i c w) / (D^2 +
   * (c w)^2), D = k - m w^2; at 1000 Hz by hand D = 1.01304e8, c w =
   * 1.40496e7, |H| = 0.386008 */
  const double f = 1000.0, w = 2.0 * M_PI * f, c = 2.0 * HZ * sqrt(HK * HM);
  const double D = HK - HM * w * w, q = D * D + c * w * c * w;
  h = sensor_sdof_accelerance(HM, HK, HZ, f);
  cr_expect_float_eq(creal(h), -w * w * D / q, 1e-12 * fabs(w * w * D / q));
  cr_expect_float_eq(cimag(h), w * w * c * w / q, 1e-12 * fabs(w * w * c * w / q));
  cr_expect_float_eq(cabs(h), 0.386008, 1e-6, "%.9g", cabs(h));
}

/* A tone of force amplitude F0 at 1000 Hz (bin 80) as the transmitted force
 * level h = F / m_o: the housing reads |H| F0 / sqrt(2) rms =
 * 0.386008 x 3.17 / sqrt(2) = 0.865248 m/s^2, 38.909 dB re 9.81e-3. */
Test(sensor, tone_level_by_hand)
{
  const double m_o = 0.1055, F0 = 3.17, f0 = 80 * FS / N;
  double *x = malloc(N * sizeof *x), *z = calloc(N, sizeof *z);
  double *g = malloc((N / 2 + 1) * sizeof *g);
  cr_assert(x && z && g);
  for (size_t i = 0; i < N; i++)
    x[i] = F0 / m_o * cos(2.0 * M_PI * f0 * (double)i / FS + 0.731) + 4.4;
  sig_fft *f = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sig_fft_create(N, FS, &f, &e), GS_OK, "%s", e.msg);
  sensor_params s = sdof();
  cr_assert_eq(sensor_gains(&s, m_o, sig_fft_bins(f), sig_fft_df(f), g, &e), GS_OK, "%s", e.msg);
  const double a = sqrt(sig_band_ms_gain(f, x, g, 0, 0) + sig_band_ms_gain(f, z, g, 0, 0));
  cr_expect_float_eq(a, 0.386008005 * F0 / sqrt(2.0), 1e-8, "a_rms %.12g", a);
  cr_expect_float_eq(sig_level_dB(a), 38.9094, 1e-4, "level %.9g", sig_level_dB(a));
  /* without the filter, the same function is the plain band rms */
  cr_expect_float_eq(sig_band_ms_gain(f, x, NULL, 0, 0), sig_band_ms(f, x, 0, 0), 1e-9);
  /* a band that leaves the tone out leaves nothing */
  cr_expect_lt(sig_band_ms_gain(f, x, g, 2000.0, 0), 1e-20);
  sig_fft_destroy(f);
  free(x);
  free(z);
  free(g);
}

/* A measured accelerance: on its rows it is its rows; between two rows a
 * power law (the geometric mean at the log midpoint); below the first row
 * the stiffness line f^2; a table sampled from the SDOF at 300 lines per
 * decade gives the SDOF's gains within 0.5 % up to 20 kHz (the linear
 * interpolant's error on the resonance peak: 0.59 % at 200 lines per
 * decade, falling as the square of the spacing). */
Test(sensor, frf_interpolation)
{
  sensor_params s;
  memset(&s, 0, sizeof s);
  s.frf_points = 3;
  s.frf_f[0] = 100.0, s.frf_f[1] = 400.0, s.frf_f[2] = 3000.0;
  s.frf_mag[0] = 0.02, s.frf_mag[1] = 0.5, s.frf_mag[2] = 0.37;
  const double df = 50.0;
  double g[81];
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sensor_gains(&s, 1.0, 81, df, g, &e), GS_OK, "%s", e.msg);
  cr_expect_float_eq(sqrt(g[8]), 0.5, 1e-12);  /* 400 Hz, a row */
  cr_expect_float_eq(sqrt(g[4]), sqrt(0.02 * 0.5), 1e-12, "%.12g", sqrt(g[4])); /* 200 Hz */
  cr_expect_float_eq(sqrt(g[1]), 0.02 * 0.25, 1e-15); /* 50 Hz: (50/100)^2 of the first */
  cr_expect_float_eq(g[0], 0.0, 0.0);
  /* the SDOF as a table */
  sensor_params t;
  memset(&t, 0, sizeof t);
  const sensor_params h = sdof();
  for (int i = 0; i < 1000 && i < GS_MAX_FRF; i++) {
    t.frf_f[i] = 10.0 * pow(10.0, i / 300.0); /* 10 Hz .. 21.4 kHz */
    t.frf_mag[i] = cabs(sensor_sdof_accelerance(HM, HK, HZ, t.frf_f[i]));
    t.frf_points = i + 1;
  }
  double gt[2049], gh[2049];
  cr_assert_eq(sensor_gains(&t, 0.1055, 2049, 12.5, gt, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(sensor_gains(&h, 0.1055, 2049, 12.5, gh, &e), GS_OK, "%s", e.msg);
  double worst = 0.0;
  for (int k = 1; k < 1600; k++) worst = fmax(worst, fabs(sqrt(gt[k] / gh[k]) - 1.0));
  cr_expect_lt(worst, 5e-3, "largest relative error %.3g", worst);
  /* no sensor: refused */
  sensor_params none;
  memset(&none, 0, sizeof none);
  cr_expect_eq(sensor_gains(&none, 1.0, 81, df, g, &e), GS_EINPUT);
}

/* ---- the config --------------------------------------------------------- */

static void write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f, "%s", path);
  fputs(text, f);
  fclose(f);
}

static const char *tmpdir(void)
{
  static char d[128];
  snprintf(d, sizeof d, "/tmp/gesopt-sensor-%d", (int)getpid());
  mkdir(d, 0700);
  return d;
}

Test(sensor_config, keys_hash_and_json)
{
  gs_params p, d;
  gs_error e;
  cfg_defaults(&d);
  const unsigned long long h0 = cfg_model_hash(&d);
  /* SDOF: set, hashed, in the JSON */
  const char *sets[] = {"sensor.mass_kg=2.5", "sensor.stiffness_N_per_m=2e8",
                        "sensor.damping_ratio=0.05"};
  const char *t0 = "model:\n  slices: 16\n";
  cr_assert_eq(cfg_load_buffer("t.yaml", t0, strlen(t0), sets, 3, &p, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(gs_sensor_kind(&p.sensor), SENSOR_SDOF);
  cr_expect_neq(cfg_model_hash(&p), h0);
  p.sensor.damping_ratio = 0.06;
  const unsigned long long h1 = cfg_model_hash(&p);
  p.sensor.damping_ratio = 0.05;
  cr_expect_neq(cfg_model_hash(&p), h1);
  json_t *j = cfg_to_json(&p);
  cr_expect_float_eq(json_real_value(json_object_get(json_object_get(j, "sensor"), "mass_kg")),
                     2.5, 0.0);
  json_decref(j);
  /* none: no section in the JSON, the hash of before */
  j = cfg_to_json(&d);
  cr_expect_null(json_object_get(j, "sensor"));
  json_decref(j);
  /* a measured accelerance, relative to the config's folder */
  const char *dir = tmpdir();
  char frf[256], cfg[256];
  snprintf(frf, sizeof frf, "%s/frf.csv", dir);
  snprintf(cfg, sizeof cfg, "%s/c.yaml", dir);
  write_file(frf, "# impact test\nfrequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1e-3,179\n"
                  "1000,0.3,120\n30000,0.41,2.5\n");
  write_file(cfg, "sensor:\n  frf_csv: frf.csv\n");
  cr_assert_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(gs_sensor_kind(&p.sensor), SENSOR_FRF);
  cr_expect_eq(p.sensor.frf_points, 3);
  cr_expect_float_eq(p.sensor.frf_mag[1], 0.3, 0.0);
  cr_expect_eq(p.sensor.frf_path[0], '/');
  const unsigned long long hf = cfg_model_hash(&p);
  cr_expect_neq(hf, h0);
  j = cfg_to_json(&p);
  const char *jp = json_string_value(json_object_get(json_object_get(j, "sensor"), "frf_csv"));
  cr_expect(jp && strcmp(jp, p.sensor.frf_path) == 0);
  json_decref(j);
  /* the content, not the name, is hashed */
  write_file(frf, "frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1e-3,179\n1000,0.31,120\n"
                  "30000,0.41,2.5\n");
  cr_assert_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  cr_expect_neq(cfg_model_hash(&p), hf);
}

/* Each refusal names where: the accelerance file's FILE:LINE:COL, or the
 * config key. */
Test(sensor_config, refusals)
{
  gs_params p;
  gs_error e;
  const char *dir = tmpdir();
  char frf[256], cfg[256], want[400];
  snprintf(frf, sizeof frf, "%s/bad.csv", dir);
  snprintf(cfg, sizeof cfg, "%s/b.yaml", dir);
  write_file(cfg, "sensor:\n  frf_csv: bad.csv\n");
  static const struct {
    const char *text;
    int line, col;
    const char *why;
  } cases[] = {
    {"frequency_Hz,magnitude,phase_deg\n10,1,0\n20,2,0\n", 1, 14,
     "column 2: expected 'magnitude_m_s2_per_N', found 'magnitude'"},
    {"frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0\n20, -2 ,0\n", 3, 5,
     "positive magnitude"},
    {"frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0\n\n10,2,0\n", 4, 1, "increasing order"},
    {"frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,nan\n20,2,0\n", 2, 6, "finite number"},
    {"frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0\n20,x,0\n", 3, 4, "expected a number"},
    {"frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0,4\n20,2,0\n", 2, 8, "3 cells"},
    {"frequency_Hz,magnitude_m_s2_per_N,phase_deg\n30000,1,0\n", 3, 1, "at least 2 rows"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    write_file(frf, cases[i].text);
    cr_expect_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_EINPUT, "case %zu", i);
    char real[300];
    cr_assert_not_null(realpath(frf, real));
    snprintf(want, sizeof want, "%s:%d:%d: ", real, cases[i].line, cases[i].col);
    cr_expect(strstr(e.msg, want) != NULL, "case %zu: want '%s' in: %s", i, want, e.msg);
    cr_expect(strstr(e.msg, cases[i].why) != NULL, "case %zu: want '%s' in: %s", i, cases[i].why,
              e.msg);
  }
  /* an accelerance short of the level's band (half of 51.2 kHz) */
  write_file(frf, "frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0\n5000,2,0\n");
  cr_expect_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_EINPUT);
  cr_expect(strstr(e.msg, "sensor.frf_csv:") && strstr(e.msg, "25600"), "%s", e.msg);
  const char *band[] = {"steady.band_high_Hz=4000"};
  cr_expect_eq(cfg_load(cfg, band, 1, &p, &e), GS_OK, "%s", e.msg);
  /* a missing file: the config's own line and column */
  write_file(cfg, "sensor:\n  frf_csv: none.csv\n");
  cr_expect_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_EINPUT);
  snprintf(want, sizeof want, "%s:2:12: sensor.frf_csv: cannot read", cfg);
  cr_expect(strstr(e.msg, want) != NULL, "want '%s' in: %s", want, e.msg);
  /* an empty section; both sensors; an SDOF without stiffness; a slip */
  cr_expect_eq(cfg_load_buffer("t.yaml", "sensor:\n", 8, NULL, 0, &p, &e), GS_EINPUT);
  cr_expect(strstr(e.msg, "found neither") != NULL, "%s", e.msg);
  write_file(frf, "frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0\n30000,2,0\n");
  write_file(cfg, "sensor:\n  frf_csv: bad.csv\n  mass_kg: 3\n");
  cr_expect_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_EINPUT);
  cr_expect(strstr(e.msg, "found both") != NULL, "%s", e.msg);
  const char *t = "sensor:\n  mass_kg: 3\n";
  cr_expect_eq(cfg_load_buffer("t.yaml", t, strlen(t), NULL, 0, &p, &e), GS_EINPUT);
  cr_expect(strstr(e.msg, "sensor.stiffness_N_per_m: expected a positive") != NULL, "%s", e.msg);
  t = "sensor:\n  frf_cvs: x.csv\n";
  cr_expect_eq(cfg_load_buffer("t.yaml", t, strlen(t), NULL, 0, &p, &e), GS_EINPUT);
  cr_expect(strstr(e.msg, "t.yaml:2:3: unknown key 'sensor.frf_cvs', did you mean "
                          "'sensor.frf_csv'?") != NULL, "%s", e.msg);
}

/* ---- the simulation ------------------------------------------------------ */

/* The run's sensor level recomputed from its own timeseries.csv: the
 * transmitted force m_o h by a direct DFT (no FFTW), each line through the
 * SDOF closed form, Parseval; and a config without a sensor gives no
 * sensor key at all. */
Test(sensor_sim, level_from_the_run, .timeout = 240)
{
  const char *dir = tmpdir();
  char cfg[256], out[256], out0[256];
  snprintf(cfg, sizeof cfg, "%s/s.yaml", dir);
  snprintf(out, sizeof out, "%s/run", dir);
  snprintf(out0, sizeof out0, "%s/run0", dir);
  write_file(cfg, "sensor:\n  mass_kg: 2.5\n  stiffness_N_per_m: 2e8\n  damping_ratio: 0.05\n");
  const char *args[] = {"simulate", cfg, "--set", "ges.coupling=seed", "--set",
                        "steady.measure_revolutions=3", "--out", out, "--quiet", NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 200.0, &to), 0);
  char path[400];
  snprintf(path, sizeof path, "%s/ges/summary.json", out);
  json_t *j = json_load_file(path, 0, NULL);
  cr_assert_not_null(j);
  cr_assert(json_is_true(json_object_get(j, "steady")));
  const double L = json_real_value(json_object_get(j, "sensor_level_dB"));
  const double Lh = json_real_value(json_object_get(j, "housing_acceleration_level_dB"));
  json_decref(j);
  helpers_series s;
  snprintf(path, sizeof path, "%s/ges", out);
  helpers_series_read(&s, path);
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  ring_modes rm;
  cr_assert_eq(ring_init(&p, &rm, &e), GS_OK, "%s", e.msg);
  const double m_o = rm.mass; /* the outer ring's mass: h = F / m_o */
  const size_t n = s.n;
  double ms = 0.0, msh = 0.0;
  for (int comp = 0; comp < 2; comp++) {
    const double *x = s.c[comp ? HS_HZ : HS_HY];
    double mean = 0.0;
    for (size_t i = 0; i < n; i++) mean += x[i];
    mean /= (double)n;
    for (size_t k = 1; k <= n / 2; k++) {
      double re = 0.0, im = 0.0;
      for (size_t i = 0; i < n; i++) {
        const double ph = 2.0 * M_PI * (double)((k * i) % n) / (double)n;
        re += (x[i] - mean) * cos(ph);
        im -= (x[i] - mean) * sin(ph);
      }
      const double fold = (n % 2 == 0 && k == n / 2) ? 1.0 : 2.0;
      const double fk = (double)k * FS / (double)n;
      const double hk = m_o * cabs(sensor_sdof_accelerance(2.5, 2e8, 0.05, fk));
      ms += fold * (re * re + im * im) * hk * hk / ((double)n * (double)n);
      msh += fold * (re * re + im * im) / ((double)n * (double)n);
    }
  }
  helpers_series_free(&s);
  /* the CSV's 9 digits and m_o's 4 bound the agreement */
  cr_expect_float_eq(20.0 * log10(sqrt(msh) / 9.81e-3), Lh, 2e-3, "proxy %.6f vs %.6f",
                     20.0 * log10(sqrt(msh) / 9.81e-3), Lh);
  cr_expect_float_eq(20.0 * log10(sqrt(ms) / 9.81e-3), L, 5e-3, "sensor %.6f vs %.6f",
                     20.0 * log10(sqrt(ms) / 9.81e-3), L);
  /* no sensor section: no sensor key, the same transmitted force level */
  const char *a0[] = {"simulate", "configs/default.yaml", "--set", "ges.coupling=seed", "--set",
                      "steady.measure_revolutions=3", "--out", out0, "--quiet", NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, a0), 200.0, &to), 0);
  snprintf(path, sizeof path, "%s/ges/summary.json", out0);
  j = json_load_file(path, 0, NULL);
  cr_assert_not_null(j);
  cr_expect_null(json_object_get(j, "sensor_level_dB"));
  cr_expect_null(json_object_get(j, "sensor"));
  cr_expect_float_eq(json_real_value(json_object_get(j, "housing_acceleration_level_dB")), Lh, 0.0);
  json_decref(j);
}

/* A bad accelerance: exit 2, the file's line and column, nothing created. */
Test(sensor_sim, bad_file_exit_2, .timeout = 60)
{
  const char *dir = tmpdir();
  char cfg[256], frf[256], out[256], path[400];
  snprintf(cfg, sizeof cfg, "%s/x.yaml", dir);
  snprintf(frf, sizeof frf, "%s/x.csv", dir);
  snprintf(out, sizeof out, "%s/never", dir);
  write_file(frf, "frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1,0\n20,0,0\n");
  write_file(cfg, "sensor:\n  frf_csv: x.csv\n");
  const char *args[] = {"simulate", cfg, "--out", out, NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 50.0, &to), 2);
  snprintf(path, sizeof path, "%s/stderr", dir);
  char *se = helpers_slurp(path, NULL);
  cr_assert_not_null(se);
  cr_expect(strstr(se, "x.csv:3:4: column 'magnitude_m_s2_per_N'") != NULL, "%s", se);
  free(se);
  struct stat sb;
  cr_expect_neq(stat(out, &sb), 0, "%s was created", out);
}

/* A measured accelerance survives calibrate's calibrated.yaml (the config
 * written back as YAML) by its resolved name, even one with a quote in a
 * folder's name: the file reloads to the same table (the test objective
 * stands in for the simulator). */
Test(sensor_sim, frf_config_written_back, .timeout = 60)
{
  char dir[300], frf[400], cfg[400], data[400], out[400], yml[450];
  snprintf(dir, sizeof dir, "%s/q\"d", tmpdir());
  mkdir(dir, 0700);
  snprintf(frf, sizeof frf, "%s/frf.csv", dir);
  snprintf(cfg, sizeof cfg, "%s/c.yaml", dir);
  snprintf(data, sizeof data, "%s/d.csv", dir);
  snprintf(out, sizeof out, "%s/cal", dir);
  write_file(frf, "frequency_Hz,magnitude_m_s2_per_N,phase_deg\n10,1e-3,179\n1000,0.3,120\n"
                  "30000,0.41,2.5\n");
  write_file(cfg, "sensor:\n  frf_csv: frf.csv\n");
  write_file(data, "support,radial_load_N,speed_rpm,level_dB,quantity\nges,1000,6000,60,sensor\n"
                   "ges,1000,10000,62,sensor\nrigid,1000,6000,55,sensor\n");
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  const char *args[] = {"calibrate", cfg, "--data", data, "--fit", "ges.damping_ratio=0.005:0.3",
                        "--out", out, "--quiet", NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 50.0, &to), 0);
  snprintf(yml, sizeof yml, "%s/calibrated.yaml", out);
  gs_params p, q;
  gs_error e;
  cr_assert_eq(cfg_load(cfg, NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(cfg_load(yml, NULL, 0, &q, &e), GS_OK, "%s", e.msg);
  cr_expect_str_eq(q.sensor.frf_path, p.sensor.frf_path);
  cr_expect_eq(q.sensor.frf_points, 3);
  cr_expect_eq(memcmp(q.sensor.frf_mag, p.sensor.frf_mag, sizeof p.sensor.frf_mag), 0);
}
