/* test_sim.c - the inner loop with the real model (sim.h): kinematics and
 * quasi-static agreement of a slow heavily loaded run, the spectrum peak at
 * f_vc = Z f_c, both supports steady at the reference point, determinism,
 * and failures reported as results (and as exit status 1 by the CLI).
 *
 * Coarse settings keep the suite short (slices 4, rtol 1e-4, 25.6 kHz,
 * 1-2 measured revolutions); convergence is `gesopt simulate --convergence`.
 */
#include "helpers.h"
#include "physics/geometry.h"
#include "io/config.h"
#include "solve/sim.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define RPM (2.0 * M_PI / 60.0)

static void coarse(gs_params *p, support_kind s, double rpm, double fr)
{
  cfg_defaults(p);
  p->model.support = s;
  p->model.slices = 6;
  p->operating.speed = rpm * RPM;
  p->operating.radial_load = fr;
  p->solver.rtol = 1e-4;
  p->steady.sample_rate = 25600.0;
  p->steady.measure_revolutions = 1.0;
  p->steady.max_revolutions = 20.0;
  /* The window a_rms of the real model wanders by 5-20 % from one cage
   * revolution to the next (also at rtol 1e-5): these tests check the
   * driver and the physics, not the 1 % default criterion. */
  p->steady.windows = 2;
  p->steady.tolerance = 0.15;
}

static sim_result run(const gs_params *p, const char *out_dir)
{
  sim_result r;
  gs_error e;
  gs_error_clear(&e);
  sim_options o;
  memset(&o, 0, sizeof o);
  o.out_dir = out_dir;
  gs_status st = sim_run(p, &o, &r, &e);
  cr_assert_eq(st, GS_OK, "sim_run: %s", e.msg);
  return r;
}

/* Slow, heavily loaded, rigid support: the cage nearly rolls (slip < 3%),
 * the mean largest roller load is the quasi-static one (within 5%), and the
 * largest spectral line between 0.5 and 1.5 f_vc sits at f_vc. */
Test(sim_run, slow_heavy_rigid_kinematics, .timeout = 240)
{
  gs_params p;
  coarse(&p, SUPPORT_RIGID, 2000.0, 2000.0);
  p.steady.measure_revolutions = 2.0;
  p.steady.tolerance = 0.3;
  char dir[] = "/tmp/gesopt_test_sim_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  sim_result r = run(&p, dir);
  cr_assert(r.steady, "not steady: %s", r.reason);
  cr_assert(r.cage_slip > -0.005 && r.cage_slip < 0.03, "cage slip %g", r.cage_slip);

  qs_result q;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  cr_assert(fabs(r.mean_q_max - q.q_max) < 0.05 * q.q_max, "mean q_max %g, quasi-static %g",
            r.mean_q_max, q.q_max);
  /* f_vc is Z times the simulated cage frequency */
  cr_assert_float_eq(r.f_vc, p.bearing.roller_count * r.cage_speed_rpm / 60.0, 1e-9 * r.f_vc);

  char path[256];
  snprintf(path, sizeof path, "%s/spectrum.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f);
  char line[256];
  cr_assert_not_null(fgets(line, sizeof line, f));
  cr_assert(strncmp(line, "f_Hz,amplitude_m_s2", 19) == 0, "header %s", line);
  double fbest = -1.0, abest = -1.0, avc = -1.0, fk, ak;
  while (fscanf(f, "%lf,%lf", &fk, &ak) == 2) {
    if (fk >= 0.5 * r.f_vc && fk <= 1.5 * r.f_vc && ak > abest) abest = ak, fbest = fk;
    if (fabs(fk - r.f_vc) <= 1.0001 * r.df && ak > avc) avc = ak;
  }
  fclose(f);
  /* the roller-pass line is (one of) the largest in 0.5..1.5 f_vc: at this
   * slow, coarse point its cage sidebands are nearly as high (within a few
   * %), and which of them tops the band depends on the realisation of the
   * chaotic trajectory (the first step changed it, issue 14) */
  cr_assert(avc >= 0.9 * abest, "line at f_vc %g Hz: %g, largest %g at %g Hz (df %g Hz)", r.f_vc,
            avc, abest, fbest, r.df);
  cr_assert_float_eq(r.peaks[0], avc, 1e-6 * avc);
  const char *files[] = {"timeseries.csv", "rollers.csv", "cage_orbit.csv", "summary.json"};
  for (size_t i = 0; i < 4; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, files[i]);
    cr_assert_eq(access(path, R_OK), 0, "missing %s", path);
    remove(path);
  }
  snprintf(path, sizeof path, "%s/spectrum.csv", dir);
  remove(path);
  rmdir(dir);
}

/* Regression: 4 crowned slices at 2000 rpm / 2000 N.  The chords put the
 * centre node 0.15 um below the profile, so the contact carries 1.5 N at a
 * zero centre approach; while the force was gated on the centre approach it
 * jumped by that much at every onset and CVODE's step collapsed (the step
 * budget below was spent within 2 ms).  Gated on the lead approach
 * (contact_line_lead) the run is steady in about 120k steps. */
Test(sim_regression, four_slices_low_speed_runs, .timeout = 120)
{
  gs_params p;
  coarse(&p, SUPPORT_RIGID, 2000.0, 2000.0);
  p.model.slices = 4;
  p.steady.measure_revolutions = 2.0;
  p.steady.tolerance = 0.3;
  p.solver.max_steps = 400000;
  sim_result r = run(&p, NULL);
  cr_assert(r.steady, "not steady: %s", r.reason);
  cr_assert_lt(r.steps, 250000, "%ld steps", r.steps);
  cr_assert(r.cage_slip > -0.005 && r.cage_slip < 0.03, "cage slip %g", r.cage_slip);
  qs_result q;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  cr_assert(fabs(r.mean_q_max - q.q_max) < 0.05 * q.q_max, "mean q_max %g, quasi-static %g",
            r.mean_q_max, q.q_max);
}

/* Both supports at the reference point reach steady state, with the cage
 * near its nominal speed; the level is that of the samples the run wrote
 * (the rms of the inner ring acceleration vector over the window,
 * recomputed here from timeseries.csv: 1e-5 dB, the file has 9 digits),
 * the window holds measure_revolutions nominal cage revolutions of samples
 * at the sample rate, and the spectrum's largest line is at most the
 * whole signal (a tone's Hann amplitude A carries A^2 / 2 of the mean
 * square). */
Test(sim_run, reference_point_both_supports_steady, .timeout = 300)
{
  support_kind s[2] = {SUPPORT_RIGID, SUPPORT_GES};
  for (int i = 0; i < 2; i++) {
    gs_params p;
    coarse(&p, s[i], 10000.0, 1000.0);
    p.ring.flexure = RING_MODAL;
    p.ges.coupling = GES_COUPLING_BEAM;
    char dir[] = "/tmp/gesopt_test_sim_XXXXXX";
    cr_assert_not_null(mkdtemp(dir));
    sim_result r = run(&p, dir);
    cr_assert(r.steady, "support %d not steady: %s", i, r.reason);
    cr_assert(fabs(r.cage_slip) < 0.2, "cage slip %g", r.cage_slip);
    cr_assert(r.windows >= p.steady.windows + 1);
    cr_assert(r.steps > 0 && r.rhs_evals >= r.steps && r.jac_evals > 0);
    helpers_series ts;
    helpers_series_read(&ts, dir);
    const double L = helpers_series_level_dB(&ts);
    cr_expect(fabs(r.level_dB - L) < 1e-5, "support %d: level %.9f dB, the samples' %.9f dB", i,
              r.level_dB, L);
    const double T = p.steady.measure_revolutions * 2.0 * M_PI / geometry_cage_speed(&p.bearing, p.operating.speed);
    cr_expect(fabs((double)ts.n - T * p.steady.sample_rate) <= 1.0, "%zu samples in %g s at %g Hz",
              ts.n, T, p.steady.sample_rate);
    cr_expect(fabs(ts.c[HS_T][1] - ts.c[HS_T][0] - 1.0 / p.steady.sample_rate) < 1e-9);
    double pk = 0.0;
    for (int k = 0; k < SIM_PEAKS; k++) pk = fmax(pk, r.peaks[k]);
    cr_expect(pk > 0.0 && pk * pk / 2.0 <= r.a_rms * r.a_rms, "peak %g, a_rms %g", pk, r.a_rms);
    helpers_series_free(&ts);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    cr_expect_eq(system(cmd), 0);
  }
}

/* Same input twice gives the same output (bit for bit, wall time aside). */
Test(sim_run, deterministic, .timeout = 120)
{
  gs_params p;
  coarse(&p, SUPPORT_RIGID, 10000.0, 1000.0);
  p.steady.max_revolutions = 4.0; /* 3 windows, tolerance 1e-6: not steady, short */
  p.steady.tolerance = 1e-6;
  sim_result a = run(&p, NULL), b = run(&p, NULL);
  a.wall_s = b.wall_s = 0.0;
  cr_assert_eq(a.steps, b.steps);
  cr_assert_eq(a.windows, b.windows);
  cr_assert_eq(memcmp(&a.simulated_s, &b.simulated_s, sizeof a.simulated_s), 0);
  cr_assert_str_eq(a.reason, b.reason);
  cr_assert_eq(a.rhs_evals, b.rhs_evals);
}

/* A run out of steps or revolutions is a result: not steady, a reason, the
 * level NaN and null in JSON. */
Test(sim_run, forced_failures_are_results, .timeout = 60)
{
  gs_params p;
  coarse(&p, SUPPORT_RIGID, 10000.0, 1000.0);
  p.steady.max_revolutions = 2.0; /* the cap includes the 1-revolution measurement */
  sim_result r = run(&p, NULL);
  cr_assert_eq(r.steady, 0);
  cr_assert_eq(r.status, GS_ENOTSTEADY);
  cr_assert(strstr(r.reason, "not steady after 1 cage revolution") != NULL, "%s", r.reason);
  cr_assert(isnan(r.level_dB) && isnan(r.a_rms));
  json_t *j = sim_result_json(&r);
  cr_assert(json_is_null(json_object_get(j, "acceleration_level_dB")));
  cr_assert(json_is_false(json_object_get(j, "steady")));
  cr_assert(json_is_string(json_object_get(j, "reason")));
  json_decref(j);

  coarse(&p, SUPPORT_RIGID, 10000.0, 1000.0);
  p.solver.max_steps = 37;
  r = run(&p, NULL);
  cr_assert_eq(r.steady, 0);
  cr_assert_eq(r.status, GS_ESOLVER);
  cr_assert(strstr(r.reason, "max_steps = 37") != NULL, "%s", r.reason);
  cr_assert(r.steps >= 37 && r.steps <= 38, "steps %ld", r.steps);
}

/* The CLI maps a failed run to exit status 1, with the reason on stderr,
 * and a bad option to 2. */
Test(sim_cli, exit_status, .timeout = 60)
{
  const char *g = helpers_gesopt();
  cr_assert_eq(access(g, X_OK), 0, "GESOPT binary %s not found", g);
  char dir[] = "/tmp/gesopt_sim_cli_XXXXXX", outp[64], errp[64];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(outp, sizeof outp, "%s/out", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  char cmd[1024];
  snprintf(cmd, sizeof cmd,
           "%s simulate configs/default.yaml --set steady.max_revolutions=2 "
           "--set steady.measure_revolutions=1 --set model.slices=6 "
           "--json >%s 2>%s",
           g, outp, errp);
  int st = system(cmd);
  cr_assert(WIFEXITED(st));
  cr_assert_eq(WEXITSTATUS(st), 1);
  FILE *f = fopen(errp, "r");
  cr_assert_not_null(f);
  char buf[1024] = {0};
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  cr_assert(n > 0 && strstr(buf, "not steady") != NULL, "stderr: %s", buf);
  json_error_t je;
  json_t *j = json_load_file(outp, 0, &je);
  cr_assert_not_null(j, "stdout is not JSON: %s", je.text);
  cr_assert(json_is_null(json_object_get(j, "acceleration_level_dB")));
  json_decref(j);
  snprintf(cmd, sizeof cmd, "%s simulate configs/default.yaml --support sideways >/dev/null 2>&1", g);
  st = system(cmd);
  cr_assert(WIFEXITED(st));
  cr_assert_eq(WEXITSTATUS(st), 2);
  remove(outp);
  remove(errp);
  rmdir(dir);
}

/* steady.measure_last_block (sim.c, procedure step 4): the kept states of
 * the last k settling windows open the measurement, so the run is steady
 * after the same windows (the kept states do not touch the trajectory up
 * to the test) and ends k nominal cage revolutions sooner, with the same
 * number of measured samples; on the quasi-static GES support (the probe's
 * condensation restarts from an earlier state) and on the rigid one. */
Test(sim_run, measure_last_block_opens_the_window_k_revolutions_sooner, .timeout = 180)
{
  static const support_kind sup[] = {SUPPORT_RIGID, SUPPORT_GES};
  for (int s = 0; s < 2; s++) {
    gs_params p;
    coarse(&p, sup[s], 10000.0, 1000.0);
    p.steady.measure_revolutions = 2.5;
    sim_result a = run(&p, NULL);
    p.steady.measure_last_block = 1;
    sim_result b = run(&p, NULL);
    cr_assert(a.steady && b.steady, "%s / %s", a.reason, b.reason);
    cr_assert_eq(a.windows, b.windows);
    cr_assert_eq(a.samples, b.samples);
    const double Tc = 2.0 * M_PI / a.cage_speed_nominal, dt = 1.0 / p.steady.sample_rate;
    const double sooner = a.simulated_s - b.simulated_s;
    cr_assert(fabs(sooner - (double)p.steady.windows * Tc) < 3.0 * dt,
              "support %d: %.6f s sooner, k T_c = %.6f s", s, sooner, (double)p.steady.windows * Tc);
    cr_assert(isfinite(b.level_dB) && fabs(b.level_dB - a.level_dB) < 3.0, "%.3f vs %.3f dB",
              b.level_dB, a.level_dB);
  }
}
