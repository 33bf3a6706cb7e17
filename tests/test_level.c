/* test_level.c - the acceleration level through the real simulation path
 * (sim_run, as `gesopt simulate` runs it) against answers that do not come
 * from the program's own earlier output.
 *
 *   - A linear case: a rotating unbalance on the inner ring of the rigid
 *     support (BRS), small against the radial load so that the contacts
 *     act as their linearisation about the loaded state, and a heavy
 *     shaft share so that the 1x line dominates the inner ring's motion.
 *     At 1x the inner ring is then the spring-mass system
 *         m a'' + K a = F_u (cos wt, sin wt),
 *     with m = inner ring + shaft mass (config), K = diag(K_yy, K_zz) the
 *     bearing's stiffness from the quasi-static solver (qs_solve, a static
 *     Newton solve: a second algorithm), by central differences of the
 *     load.  Its closed form: acceleration phasors
 *         A_y = -w^2 F_u / (K_yy - m w^2),  A_z = +i w^2 F_u / (K_zz - m w^2)
 *     (force phasors F_u and -i F_u), the force the housing receives
 *     K x = F_u K / (K - m w^2), and the level of the 1x band
 *         L = 20 log10(sqrt((|A_y|^2 + |A_z|^2) / 2) / 9.81e-3).
 *     The phasors are read from timeseries.csv by a Hann-windowed DFT at
 *     exactly 1x over a window of a whole number of shaft revolutions.
 *   - The band-limited level against a direct DFT of the written time
 *     series (Parseval), a band holding everything against the unbanded
 *     level (a time-domain rms), a band between the harmonics far below.
 *   - Determinism of levels and spectra on the GES support for each model
 *     form (ring.flexure x ges.coupling).
 */
#include "helpers.h"
#include "io/config.h"
#include "signal/sig.h"
#include "solve/qs.h"
#include "solve/sim.h"

#include <complex.h>
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define RPM (2.0 * M_PI / 60.0)

static const double complex J = CMPLX(0.0, 1.0); /* the imaginary unit, double */

/* Complex amplitude P of x at angular frequency w: x(t) ~ Re(P e^{iwt}),
 * Hann-windowed over the samples (amplitude-corrected: 2 / sum w), t the
 * absolute simulated time so that the phase is that of the unbalance. */
static double complex phasor(const helpers_series *s, int col, double w)
{
  double complex acc = 0.0;
  double sw = 0.0;
  const double n = (double)s->n;
  for (size_t i = 0; i < s->n; i++) {
    const double h = 0.5 - 0.5 * cos(2.0 * M_PI * (double)i / n);
    acc += h * s->c[col][i] * cexp(-J * w * s->c[HS_T][i]);
    sw += h;
  }
  return 2.0 * acc / sw;
}

/* Mean square of x - mean in [f_lo, f_hi] Hz by a direct DFT of the
 * written samples (rate fs), bins k = 1..n/2 with c_k = 2 (1 at n/2):
 * the brick-wall band the program's Parseval sum means (sig.h), here
 * by an O(n x bins) sum that shares no code with FFTW. */
static double band_ms_direct(const double *x, size_t n, double fs, double f_lo, double f_hi)
{
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) mean += x[i];
  mean /= (double)n;
  const double df = fs / (double)n;
  double ms = 0.0;
  for (size_t k = 1; k <= n / 2; k++) {
    const double f = (double)k * df;
    if (f < f_lo || f > f_hi) continue;
    double complex X = 0.0;
    for (size_t i = 0; i < n; i++)
      X += (x[i] - mean) * cexp(-2.0 * J * M_PI * (double)k * (double)i / (double)n);
    const double c = (2 * k == n) ? 1.0 : 2.0;
    ms += c * creal(X * conj(X));
  }
  return ms / ((double)n * (double)n);
}

static char *tmpdir(void)
{
  char *d = strdup("/tmp/gesopt_level_XXXXXX");
  cr_assert_not_null(d);
  cr_assert_not_null(mkdtemp(d));
  return d;
}

static void rmtree(char *d)
{
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", d);
  cr_expect_eq(system(cmd), 0);
  free(d);
}

static sim_result run(const gs_params *p, const char *out_dir)
{
  sim_result r;
  gs_error e;
  gs_error_clear(&e);
  sim_options o;
  memset(&o, 0, sizeof o);
  o.out_dir = out_dir;
  cr_assert_eq(sim_run(p, &o, &r, &e), GS_OK, "sim_run: %s", e.msg);
  return r;
}

/* Inner ring offset (y, z) of the quasi-static equilibrium under F_r at
 * load angle beta. */
static void qs_offset(const gs_params *p0, double fr, double beta, double out[2])
{
  gs_params p = *p0;
  p.operating.radial_load = fr;
  p.operating.load_angle = beta;
  qs_result q;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "qs_solve: %s", e.msg);
  out[0] = q.inner_disp[0];
  out[1] = q.inner_disp[1];
}

/* ---- (a) the linear case: unbalance response at 1x --------------------- */

typedef struct unbalance_case {
  gs_params p;
  double w;        /* shaft speed, rad/s                        */
  double Fu;       /* unbalance force m_u e_u w^2, N            */
  double Kyy, Kzz; /* bearing stiffness (quasi-static), N/m     */
  double m;        /* inner ring + shaft mass, kg               */
  double m_o;      /* outer ring mass (the housing level's), kg */
  double complex Ay, Az; /* spring-mass acceleration phasors    */
  double complex Hy, Hz; /* housing: K x / m_o                  */
} unbalance_case;

/* The rigid support at 10000 r/min, 2000 N, 6 slices; the shaft mass puts
 * 1x at 0.3 of the softer direction's w_n^2 (the mass term then moves the
 * response by 1 / (1 - 0.3) = 1.43, so that both K and m are checked);
 * F_u = 5 % of F_r; a window of 12 whole shaft revolutions (the window is
 * counted in nominal cage revolutions, T_c / T_shaft = 2 / (1 - D / d_m)),
 * so that 1x lies on a bin; the steady test is loose (the undamped free
 * vibration of the heavy shaft started by the unbalance, near 1.8x, stays:
 * it is 8 bins from 1x and the Hann window keeps it out of the 1x phasor). */
static void unbalance_setup(unbalance_case *u)
{
  gs_params *p = &u->p;
  cfg_defaults(p);
  p->model.support = SUPPORT_RIGID;
  p->model.slices = 6;
  p->solver.rtol = 1e-5;
  const double fr = 2000.0;
  u->w = 10000.0 * RPM;
  p->operating.speed = u->w;
  p->operating.radial_load = fr;
  p->steady.sample_rate = 25600.0;

  /* bearing stiffness at the operating point, central differences */
  const double eps = 0.02, beta = 0.02;
  double yp[2], ym[2], zp[2], zm[2];
  qs_offset(p, fr * (1.0 + eps), 0.0, yp);
  qs_offset(p, fr * (1.0 - eps), 0.0, ym);
  qs_offset(p, fr, beta, zp);
  qs_offset(p, fr, -beta, zm);
  u->Kyy = 2.0 * eps * fr / (yp[0] - ym[0]);
  u->Kzz = 2.0 * fr * sin(beta) / (zp[1] - zm[1]);
  cr_assert(u->Kyy > 0.0 && u->Kzz > 0.0 && isfinite(u->Kyy) && isfinite(u->Kzz), "K %g %g", u->Kyy,
            u->Kzz);

  const double w2 = u->w * u->w;
  u->m = 0.3 * fmin(u->Kyy, u->Kzz) / w2;
  p->bearing.inner_ring_mass = 0.5;
  p->bearing.shaft_mass = u->m - 0.5;
  cr_assert_gt(p->bearing.shaft_mass, 0.0);
  p->ring.outer_ring_mass = u->m_o = 1.5;
  u->Fu = 0.05 * fr;
  p->operating.unbalance = u->Fu / w2;

  const int nrev = 12;
  p->steady.measure_revolutions =
      nrev * 0.5 * (1.0 - p->bearing.roller_diameter / p->bearing.pitch_diameter);
  p->steady.windows = 2;
  p->steady.tolerance = 0.3;
  p->steady.max_revolutions = 30.0;

  /* the closed form: force phasors F_u (y) and -i F_u (z) */
  const double dy = u->Kyy - u->m * w2, dz = u->Kzz - u->m * w2;
  u->Ay = -w2 * u->Fu / dy;
  u->Az = J * w2 * u->Fu / dz;
  u->Hy = u->Fu * u->Kyy / dy / u->m_o;
  u->Hz = -J * u->Fu * u->Kzz / dz / u->m_o;
}

/* Relative amplitude error and phase error (deg) of a against b. */
static void phasor_err(double complex a, double complex b, double *rel, double *deg)
{
  *rel = cabs(a) / cabs(b) - 1.0;
  *deg = carg(a / b) * 180.0 / M_PI;
}

/* Tolerances: the soft (z) direction within 2 % and 2 deg (measured:
 * -0.1 %, -0.2 deg); the stiff load direction, whose 1x line is 5 times
 * smaller and whose stiffness varies most as the rollers pass, within
 * 6 % and 3 deg (measured: -4.0 %, -0.1 deg).  The contacts' damping
 * (film damping ratio 0.08 on the roller mass) is negligible against the
 * shaft mass: the spring-mass phase is 0 (acceleration opposite to the
 * force). */
Test(level_linear, unbalance_response_matches_spring_mass_at_1x, .timeout = 240)
{
  unbalance_case u;
  unbalance_setup(&u);
  char *dir = tmpdir();
  sim_result r = run(&u.p, dir);
  cr_assert(r.steady, "not steady: %s", r.reason);
  helpers_series s;
  helpers_series_read(&s, dir);

  double ey, ez, py, pz;
  const double complex Ay = phasor(&s, HS_AY, u.w), Az = phasor(&s, HS_AZ, u.w);
  phasor_err(Ay, u.Ay, &ey, &py);
  phasor_err(Az, u.Az, &ez, &pz);
  cr_log_info("K_yy %.4g K_zz %.4g N/m, m %.4g kg, F_u %.4g N: |A_y| %.4g (spring-mass %.4g, "
              "%+.2f %%, %+.2f deg), |A_z| %.4g (spring-mass %.4g, %+.2f %%, %+.2f deg)",
              u.Kyy, u.Kzz, u.m, u.Fu, cabs(Ay), cabs(u.Ay), 100 * ey, py, cabs(Az), cabs(u.Az),
              100 * ez, pz);
  cr_expect(fabs(ez) < 0.02 && fabs(pz) < 2.0, "1x z: %+.2f %%, %+.2f deg", 100 * ez, pz);
  cr_expect(fabs(ey) < 0.06 && fabs(py) < 3.0, "1x y: %+.2f %%, %+.2f deg", 100 * ey, py);

  /* the housing receives K x = F_u K / (K - m w^2): the force through the
   * rollers, divided by m_o */
  const double complex Hy = phasor(&s, HS_HY, u.w), Hz = phasor(&s, HS_HZ, u.w);
  phasor_err(Hy, u.Hy, &ey, &py);
  phasor_err(Hz, u.Hz, &ez, &pz);
  cr_log_info("housing 1x: |H_y| %.4g (%.4g, %+.2f %%, %+.2f deg), |H_z| %.4g (%.4g, %+.2f %%, "
              "%+.2f deg)",
              cabs(Hy), cabs(u.Hy), 100 * ey, py, cabs(Hz), cabs(u.Hz), 100 * ez, pz);
  cr_expect(fabs(ez) < 0.02 && fabs(pz) < 2.0, "housing 1x z: %+.2f %%, %+.2f deg", 100 * ez, pz);
  cr_expect(fabs(ey) < 0.06 && fabs(py) < 3.0, "housing 1x y: %+.2f %%, %+.2f deg", 100 * ey, py);

  helpers_series_free(&s);
  rmtree(dir);
}

/* The same case with the level's band around 1x (0.5x to 1.5x): the level
 * and the housing level are those of the rotating 1x vector of the
 * spring-mass system, 20 log10(sqrt((|A_y|^2 + |A_z|^2) / 2) / a0), within
 * 0.15 dB (measured: 40.07 dB against 40.05 dB, housing 78.73 against
 * 78.70 dB). */
Test(level_linear, band_level_at_1x_matches_spring_mass, .timeout = 240)
{
  unbalance_case u;
  unbalance_setup(&u);
  const double f1 = u.w / (2.0 * M_PI);
  u.p.steady.band_low = 0.5 * f1;
  u.p.steady.band_high = 1.5 * f1;
  sim_result r = run(&u.p, NULL);
  cr_assert(r.steady, "not steady: %s", r.reason);
  const double L = 20.0 * log10(sqrt(0.5 * (pow(cabs(u.Ay), 2) + pow(cabs(u.Az), 2))) / 9.81e-3);
  const double H = 20.0 * log10(sqrt(0.5 * (pow(cabs(u.Hy), 2) + pow(cabs(u.Hz), 2))) / 9.81e-3);
  cr_log_info("1x band: level %.3f dB (spring-mass %.3f dB), housing %.3f dB (%.3f dB)", r.level_dB,
              L, r.housing_level_dB, H);
  cr_expect(fabs(r.level_dB - L) < 0.15, "level %.3f dB, spring-mass %.3f dB", r.level_dB, L);
  cr_expect(fabs(r.housing_level_dB - H) < 0.15, "housing level %.3f dB, spring-mass %.3f dB",
            r.housing_level_dB, H);
}

/* ---- (e) the band-limited level ------------------------------------------ */

/* The rigid support at the reference point (10000 r/min, 1000 N), coarse:
 * the steady-state test does not look at the band, so the trajectory and
 * the written samples are the same whatever the band. */
static void reference_rigid(gs_params *p)
{
  cfg_defaults(p);
  p->model.support = SUPPORT_RIGID;
  p->model.slices = 6;
  p->solver.rtol = 1e-4;
  p->operating.speed = 10000.0 * RPM;
  p->operating.radial_load = 1000.0;
  p->steady.sample_rate = 25600.0;
  p->steady.measure_revolutions = 2.0;
  p->steady.windows = 2;
  p->steady.tolerance = 0.15;
  p->steady.max_revolutions = 20.0;
}

/* Level (dB) of the written inner ring acceleration in [lo, hi] Hz by the
 * direct DFT. */
static double series_band_dB(const helpers_series *s, double fs, double lo, double hi)
{
  const double ms = band_ms_direct(s->c[HS_AY], s->n, fs, lo, hi) +
                    band_ms_direct(s->c[HS_AZ], s->n, fs, lo, hi);
  return 20.0 * log10(sqrt(ms) / 9.81e-3);
}

/* Without a band the level is the time-domain rms of the written samples;
 * a band holding every bin (first bin to fs/2) gives the same level (the
 * FFT's Parseval sum against the time-domain rms, 1e-9 dB); the band
 * around 3 f_vc (the largest line here) and a band below f_vc that holds
 * no harmonic of f_vc are the direct DFT's sums over the same bins
 * (1e-5 dB: the samples are written with 9 digits); the latter is more
 * than 15 dB below the whole level (measured: 22.8 dB). */
Test(level_band, band_level_is_the_parseval_sum_of_the_samples, .timeout = 240)
{
  gs_params p;
  reference_rigid(&p);
  char *dir = tmpdir();
  sim_result r0 = run(&p, dir);
  cr_assert(r0.steady, "not steady: %s", r0.reason);
  helpers_series s;
  helpers_series_read(&s, dir);
  cr_assert_eq((size_t)r0.samples, s.n);
  const double fs = p.steady.sample_rate, fvc = r0.f_vc;

  /* no band: the time-domain rms of the samples */
  const double L_time = helpers_series_level_dB(&s);
  cr_expect(fabs(r0.level_dB - L_time) < 1e-5, "level %.9f dB, rms of the samples %.9f dB",
            r0.level_dB, L_time);

  /* a band holding everything */
  p.steady.band_low = 0.5 * r0.df;
  p.steady.band_high = 0.5 * fs;
  sim_result r1 = run(&p, NULL);
  cr_assert(r1.steady);
  cr_expect(fabs(r1.level_dB - r0.level_dB) < 1e-9, "all-band level %.12f dB, unbanded %.12f dB",
            r1.level_dB, r0.level_dB);

  /* the band around the largest harmonic, and one below f_vc */
  const double bands[2][2] = {{2.5 * fvc, 3.5 * fvc}, {0.05 * fvc, 0.9 * fvc}};
  double Lb[2];
  for (int b = 0; b < 2; b++) {
    p.steady.band_low = bands[b][0];
    p.steady.band_high = bands[b][1];
    sim_result rb = run(&p, NULL);
    cr_assert(rb.steady);
    cr_assert_float_eq(rb.f_vc, fvc, 1e-12 * fvc, "the band changed the trajectory");
    Lb[b] = rb.level_dB;
    const double Ld = series_band_dB(&s, fs, bands[b][0], bands[b][1]);
    cr_log_info("band %.0f-%.0f Hz: level %.6f dB, direct DFT %.6f dB (whole %.3f dB)",
                bands[b][0], bands[b][1], rb.level_dB, Ld, r0.level_dB);
    cr_expect(fabs(rb.level_dB - Ld) < 1e-5, "band %g-%g Hz: level %.9f dB, direct DFT %.9f dB",
              bands[b][0], bands[b][1], rb.level_dB, Ld);
  }
  cr_expect(Lb[0] < r0.level_dB && Lb[0] > r0.level_dB - 3.0, "3 f_vc band %.3f dB, whole %.3f dB",
            Lb[0], r0.level_dB);
  cr_expect(Lb[1] < r0.level_dB - 15.0, "band without a harmonic %.3f dB, whole %.3f dB", Lb[1],
            r0.level_dB);
  helpers_series_free(&s);
  rmtree(dir);
}

/* ---- (b) determinism of levels and spectra, each model form -------------- */

/* The GES support at the reference point, 4 slices, 2 + 2 windows and half
 * a measured revolution with a loose steady test: a short run that has a
 * level and a spectrum. */
static void short_ges(gs_params *p, ring_flexure fl, ges_coupling co)
{
  cfg_defaults(p);
  p->model.support = SUPPORT_GES;
  p->ring.flexure = (int)fl;
  p->ges.coupling = (int)co;
  p->model.slices = 4;
  p->solver.rtol = 1e-4;
  p->operating.speed = 10000.0 * RPM;
  p->operating.radial_load = 1000.0;
  p->steady.sample_rate = 25600.0;
  p->steady.measure_revolutions = 0.5;
  p->steady.windows = 2;
  p->steady.tolerance = 0.99;
  p->steady.max_revolutions = 6.0;
}

static void same_file(const char *a, const char *b, const char *name)
{
  char pa[256], pb[256];
  snprintf(pa, sizeof pa, "%s/%s", a, name);
  snprintf(pb, sizeof pb, "%s/%s", b, name);
  size_t na, nb;
  char *x = helpers_slurp(pa, &na), *y = helpers_slurp(pb, &nb);
  cr_assert_not_null(x, "%s", pa);
  cr_assert_not_null(y, "%s", pb);
  cr_expect(na == nb && memcmp(x, y, na) == 0, "%s differs between two identical runs", name);
  free(x);
  free(y);
}

/* Two runs of the same input: the same levels, peaks and loads to the bit,
 * and byte-identical spectrum and time series files. */
static void deterministic_form(ring_flexure fl, ges_coupling co)
{
  gs_params p;
  short_ges(&p, fl, co);
  char *da = tmpdir(), *db = tmpdir();
  sim_result a = run(&p, da), b = run(&p, db);
  cr_assert(a.steady && isfinite(a.level_dB) && isfinite(a.housing_level_dB), "not steady: %s",
            a.reason);
  cr_assert(b.steady);
  const double va[] = {a.level_dB, a.a_rms, a.housing_level_dB, a.outer_level_dB, a.cage_speed,
                       a.f_vc, a.mean_q_max, a.ges_deflection, a.peaks[0], a.peaks[1],
                       a.peaks[2], a.peaks[3], a.peaks[4]};
  const double vb[] = {b.level_dB, b.a_rms, b.housing_level_dB, b.outer_level_dB, b.cage_speed,
                       b.f_vc, b.mean_q_max, b.ges_deflection, b.peaks[0], b.peaks[1],
                       b.peaks[2], b.peaks[3], b.peaks[4]};
  for (size_t i = 0; i < sizeof va / sizeof va[0]; i++)
    cr_expect_eq(memcmp(&va[i], &vb[i], sizeof va[i]), 0, "value %zu: %.17g vs %.17g", i, va[i],
                 vb[i]);
  cr_expect_eq(a.steps, b.steps);
  same_file(da, db, "spectrum.csv");
  same_file(da, db, "timeseries.csv");
  same_file(da, db, "rollers.csv");
  rmtree(da);
  rmtree(db);
}

Test(level_determinism, modal_beam, .timeout = 120) { deterministic_form(RING_MODAL, GES_COUPLING_BEAM); }
Test(level_determinism, modal_radial, .timeout = 120) { deterministic_form(RING_MODAL, GES_COUPLING_RADIAL); }
Test(level_determinism, modal_seed, .timeout = 120) { deterministic_form(RING_MODAL, GES_COUPLING_SEED); }
Test(level_determinism, quasi_static_beam, .timeout = 120) { deterministic_form(RING_QUASI_STATIC, GES_COUPLING_BEAM); }
Test(level_determinism, quasi_static_radial, .timeout = 120) { deterministic_form(RING_QUASI_STATIC, GES_COUPLING_RADIAL); }
Test(level_determinism, quasi_static_seed, .timeout = 120) { deterministic_form(RING_QUASI_STATIC, GES_COUPLING_SEED); }
