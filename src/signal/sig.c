/*
 * sig.c - level, amplitude spectrum, band rms and peaks (see sig.h for the
 * equations and conventions; shared/MODEL.md section 11).
 *
 * The one file-scope static of the project lives here: FFTW's planner
 * (fftw_plan_*, fftw_destroy_plan) keeps library-global state and is not
 * thread-safe, while simulations run in parallel threads.  A mutex private
 * to this file serialises those calls; it guards FFTW's state, not ours, so
 * it cannot be moved into a context.  Plans are made with FFTW_ESTIMATE
 * (no timing measurements, deterministic plan, microseconds to make).
 */
#include "signal/sig.h"
#include "base/units.h"
#include "base/alloc.h"

#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

static pthread_mutex_t fftw_planner_lock = PTHREAD_MUTEX_INITIALIZER;

struct sig_fft {
  size_t n;             /* samples                                       */
  size_t bins;          /* n/2 + 1                                       */
  double fs;            /* sample rate, Hz                               */
  double wsum;          /* sum of the Hann window                        */
  double *w;            /* Hann window, n                                */
  double *in;           /* FFTW input, n                                 */
  fftw_complex *out;    /* FFTW output, bins                             */
  fftw_plan plan;
};

double sig_rms(const double *x, size_t n)
{
  return sig_rms2(x, NULL, n);
}

double sig_rms2(const double *y, const double *z, size_t n)
{
  if (n == 0) return 0.0;
  double my = 0.0, mz = 0.0;
  for (size_t i = 0; i < n; i++) {
    my += y[i];
    if (z) mz += z[i];
  }
  my /= (double)n;
  mz /= (double)n;
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    double dy = y[i] - my;
    s += dy * dy;
    if (z) {
      double dz = z[i] - mz;
      s += dz * dz;
    }
  }
  return sqrt(s / (double)n);
}

double sig_level_dB(double a_rms)
{
  if (!(a_rms > 0.0) || !isfinite(a_rms)) return NAN;
  return 20.0 * log10(a_rms / SIG_A0);
}

gs_status sig_fft_create(size_t n, double fs, sig_fft **out, gs_error *err)
{
  *out = NULL;
  if (n < 2 || !(fs > 0.0) || !isfinite(fs) || n > (size_t)1 << 30)
    return GS_FAIL(err, GS_EINPUT, "spectrum: need >= 2 samples and fs > 0 (n = %zu, fs = %g)",
                   n, fs);
  gs_status st = GS_OK;
  sig_fft *f = gs_calloc(1, sizeof *f);
  if (!f) return GS_FAIL(err, GS_ENOMEM, "spectrum: out of memory");
  f->n = n;
  f->bins = n / 2 + 1;
  f->fs = fs;
  f->w = gs_malloc(n * sizeof *f->w);
  f->in = fftw_malloc(n * sizeof *f->in);
  f->out = fftw_malloc(f->bins * sizeof *f->out);
  if (!f->w || !f->in || !f->out) {
    st = GS_FAIL(err, GS_ENOMEM, "spectrum: out of memory (%zu samples)", n);
    goto cleanup;
  }
  /* periodic Hann: w_i = 0.5 (1 - cos(2 pi i / n)), sum = n / 2 */
  f->wsum = 0.0;
  for (size_t i = 0; i < n; i++) {
    f->w[i] = 0.5 * (1.0 - cos(2.0 * GS_PI * (double)i / (double)n));
    f->wsum += f->w[i];
  }
  pthread_mutex_lock(&fftw_planner_lock);
  f->plan = fftw_plan_dft_r2c_1d((int)n, f->in, f->out, FFTW_ESTIMATE);
  pthread_mutex_unlock(&fftw_planner_lock);
  if (!f->plan) {
    st = GS_FAIL(err, GS_ENOMEM, "spectrum: FFTW could not make a plan for %zu samples", n);
    goto cleanup;
  }
  *out = f;
  return GS_OK;
cleanup:
  sig_fft_destroy(f);
  return st;
}

void sig_fft_destroy(sig_fft *f)
{
  if (!f) return;
  if (f->plan) {
    pthread_mutex_lock(&fftw_planner_lock);
    fftw_destroy_plan(f->plan);
    pthread_mutex_unlock(&fftw_planner_lock);
  }
  fftw_free(f->in);
  fftw_free(f->out);
  gs_free(f->w);
  gs_free(f);
}

size_t sig_fft_bins(const sig_fft *f) { return f->bins; }
double sig_fft_df(const sig_fft *f) { return f->fs / (double)f->n; }

/* in = window (or 1) times (x - mean), then the r2c transform. */
static void transform(sig_fft *f, const double *x, int windowed)
{
  double m = 0.0;
  for (size_t i = 0; i < f->n; i++) m += x[i];
  m /= (double)f->n;
  for (size_t i = 0; i < f->n; i++) f->in[i] = (x[i] - m) * (windowed ? f->w[i] : 1.0);
  fftw_execute(f->plan);
}

/* Weight of bin k in a single-sided sum: the mirror image of bins
 * 1..ceil(n/2)-1 is folded in; bin 0 and (n even) bin n/2 have none. */
static double fold(const sig_fft *f, size_t k)
{
  if (k == 0) return 1.0;
  if (f->n % 2 == 0 && k == f->n / 2) return 1.0;
  return 2.0;
}

void sig_amplitude(sig_fft *f, const double *x, double *amp, int accumulate)
{
  transform(f, x, 1);
  for (size_t k = 0; k < f->bins; k++) {
    double re = f->out[k][0], im = f->out[k][1];
    double a = fold(f, k) * sqrt(re * re + im * im) / f->wsum;
    amp[k] = accumulate ? sqrt(amp[k] * amp[k] + a * a) : a;
  }
  amp[0] = 0.0; /* the mean is removed; the window's leftover DC is no vibration */
}

double sig_band_ms(sig_fft *f, const double *x, double f_low, double f_high)
{
  return sig_band_ms_gain(f, x, NULL, f_low, f_high);
}

double sig_band_ms_gain(sig_fft *f, const double *x, const double *g, double f_low,
                        double f_high)
{
  transform(f, x, 0);
  double df = sig_fft_df(f);
  double s = 0.0;
  for (size_t k = 1; k < f->bins; k++) {
    double fk = (double)k * df;
    if (f_low > 0.0 && fk < f_low) continue;
    if (f_high > 0.0 && fk > f_high) continue;
    double re = f->out[k][0], im = f->out[k][1];
    s += fold(f, k) * (re * re + im * im) * (g ? g[k] : 1.0);
  }
  return s / ((double)f->n * (double)f->n);
}

double sig_peak_at(const double *amp, size_t bins, double df, double f0)
{
  if (!isfinite(f0) || !(df > 0.0) || f0 < 0.0 || bins == 0) return 0.0;
  double kc = floor(f0 / df + 0.5);
  if (kc > (double)(bins - 1) + 1.0) return 0.0;
  double best = 0.0;
  for (double k = kc - 1.0; k <= kc + 1.0; k += 1.0) {
    if (k < 0.0 || k > (double)(bins - 1)) continue;
    double a = amp[(size_t)k];
    if (a > best) best = a;
  }
  return best;
}

long sig_argmax(const double *amp, size_t bins, double df, double f_low, double f_high)
{
  long best = -1;
  for (size_t k = 0; k < bins; k++) {
    double fk = (double)k * df;
    if (fk < f_low || fk > f_high) continue;
    if (best < 0 || amp[k] > amp[best]) best = (long)k;
  }
  return best;
}
