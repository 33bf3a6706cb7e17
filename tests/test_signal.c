/* test_signal.c - level, Hann amplitude spectrum, band rms, peaks (sig.h)
 * against closed forms: rms of a sine A/sqrt(2), Hann bin response
 * |W(d)| / W(0) = |sinc(d) / (1 - d^2)|, Parseval. */
#include "signal/sig.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>

#define FS 51200.0
#define N 4096 /* df = 12.5 Hz */

static void tone(double *x, size_t n, double a, double f, double phase, double offset, int add)
{
  for (size_t i = 0; i < n; i++) {
    double v = a * cos(2.0 * M_PI * f * (double)i / FS + phase);
    x[i] = (add ? x[i] : offset) + v;
  }
}

static sig_fft *make(size_t n)
{
  sig_fft *f = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sig_fft_create(n, FS, &f, &e), GS_OK, "%s", e.msg);
  return f;
}

Test(signal_level, sine_level_exact)
{
  double *x = malloc(N * sizeof *x);
  double a = 0.3717, f0 = 117 * 12.5;
  tone(x, N, a, f0, 0.413, 2.381, 0);
  double rms = sig_rms(x, N);
  cr_assert_float_eq(rms, a / sqrt(2.0), 1e-12, "rms %.15g", rms);
  double L = sig_level_dB(rms);
  cr_assert_float_eq(L, 20.0 * log10(a / sqrt(2.0) / 9.81e-3), 1e-10, "L %.12g", L);
  cr_assert_float_eq(L, 28.5602, 1e-3); /* hand: 20 log10(0.262831/0.00981) = 20 x 1.42801 */
  cr_assert(isnan(sig_level_dB(0.0)));
  cr_assert(isnan(sig_level_dB(NAN)));
  free(x);
}

Test(signal_level, vector_rms_circular_orbit)
{
  /* a = A (cos, sin) + c: |a - mean a| = A at every instant */
  double y[N], z[N];
  double a = 1.733, f0 = 37 * 12.5;
  tone(y, N, a, f0, 0.0, -0.52, 0);
  tone(z, N, a, f0, -M_PI / 2.0, 3.1, 0);
  cr_assert_float_eq(sig_rms2(y, z, N), a, 1e-12);
  cr_assert_float_eq(sig_rms2(y, NULL, N), a / sqrt(2.0), 1e-12);
}

Test(signal_spectrum, bin_centred_peak_exact)
{
  double *x = malloc(N * sizeof *x);
  sig_fft *f = make(N);
  size_t nb = sig_fft_bins(f);
  cr_assert_eq(nb, N / 2 + 1);
  cr_assert_float_eq(sig_fft_df(f), 12.5, 1e-12);
  double *amp = malloc(nb * sizeof *amp);
  double a = 0.3717, f0 = 117 * 12.5;
  tone(x, N, a, f0, 0.413, 2.381, 0);
  sig_amplitude(f, x, amp, 0);
  cr_assert_float_eq(amp[117], a, 1e-10, "A %.15g", amp[117]);
  cr_assert_float_eq(amp[116], a / 2.0, 1e-10); /* Hann: neighbours read a/2 */
  cr_assert_float_eq(amp[118], a / 2.0, 1e-10);
  cr_assert(amp[0] == 0.0, "mean not removed: %g", amp[0]);
  cr_assert_float_eq(sig_peak_at(amp, nb, 12.5, f0 + 3.1), a, 1e-10);
  cr_assert(amp[200] < 1e-12);
  free(amp);
  sig_fft_destroy(f);
  free(x);
}

Test(signal_spectrum, off_bin_peak_within_scalloping)
{
  double *x = malloc(N * sizeof *x);
  sig_fft *f = make(N);
  size_t nb = sig_fft_bins(f);
  double *amp = malloc(nb * sizeof *amp);
  double a = 0.0917, d = 0.37, f0 = (117.0 + d) * 12.5;
  tone(x, N, a, f0, 1.07, 0.0, 0);
  sig_amplitude(f, x, amp, 0);
  double pk = sig_peak_at(amp, nb, 12.5, f0);
  /* Hann response at d bins off centre (continuous-window approximation) */
  double sinc = sin(M_PI * d) / (M_PI * d);
  double expect = a * sinc / (1.0 - d * d); /* 0.9148 a */
  cr_assert_float_eq(pk, expect, 0.01 * a, "peak %.6g expect %.6g", pk, expect);
  cr_assert(pk >= 0.848 * a && pk <= a, "outside the Hann scalloping bound: %g", pk / a);
  free(amp);
  sig_fft_destroy(f);
  free(x);
}

Test(signal_spectrum, two_tones_separate)
{
  double *x = malloc(N * sizeof *x);
  sig_fft *f = make(N);
  size_t nb = sig_fft_bins(f);
  double *amp = malloc(nb * sizeof *amp);
  tone(x, N, 0.2913, 40 * 12.5, 0.3, 0.77, 0);
  tone(x, N, 0.0871, 61 * 12.5, 2.2, 0.0, 1);
  sig_amplitude(f, x, amp, 0);
  cr_assert_float_eq(sig_peak_at(amp, nb, 12.5, 40 * 12.5), 0.2913, 1e-10);
  cr_assert_float_eq(sig_peak_at(amp, nb, 12.5, 61 * 12.5), 0.0871, 1e-10);
  cr_assert(amp[50] < 1e-12, "tones leak into each other: %g", amp[50]);
  cr_assert_eq(sig_argmax(amp, nb, 12.5, 0.0, 2000.0), 40);
  cr_assert_eq(sig_argmax(amp, nb, 12.5, 600.0, 2000.0), 61);
  /* vector amplitude: two components in quadrature add in squares */
  double *y = malloc(N * sizeof *y);
  tone(y, N, 0.113, 40 * 12.5, 0.0, 0.0, 0);
  sig_amplitude(f, y, amp, 1);
  cr_assert_float_eq(amp[40], hypot(0.2913, 0.113), 1e-10);
  free(y);
  free(amp);
  sig_fft_destroy(f);
  free(x);
}

Test(signal_band, band_keeps_in_band_tone)
{
  double *x = malloc(N * sizeof *x);
  sig_fft *f = make(N);
  double a1 = 0.6131, a2 = 0.2477;
  tone(x, N, a1, 64 * 12.5, 0.9, 1.3, 0);   /* 800 Hz  */
  tone(x, N, a2, 400 * 12.5, 0.2, 0.0, 1);  /* 5000 Hz */
  double ms_band = sig_band_ms(f, x, 50.0, 2000.0);
  cr_assert_float_eq(ms_band, a1 * a1 / 2.0, 1e-12, "%.15g", ms_band);
  double ms_hi = sig_band_ms(f, x, 2000.0, 10000.0);
  cr_assert_float_eq(ms_hi, a2 * a2 / 2.0, 1e-12);
  double ms_all = sig_band_ms(f, x, 0.0, 0.0);
  cr_assert_float_eq(ms_all, (a1 * a1 + a2 * a2) / 2.0, 1e-12);
  /* Parseval holds exactly for off-bin tones too (no band) */
  tone(x, N, a1, 811.3, 0.9, 1.3, 0);
  tone(x, N, a2, 4977.7, 0.2, 0.0, 1);
  double r = sig_rms(x, N);
  cr_assert_float_eq(sig_band_ms(f, x, 0.0, 0.0), r * r, 1e-12 * r * r + 1e-15);
  sig_fft_destroy(f);
  free(x);
}

Test(signal_spectrum, odd_length_and_bad_input)
{
  size_t n = 3001;
  double *x = malloc(n * sizeof *x);
  sig_fft *f = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sig_fft_create(n, FS, &f, &e), GS_OK);
  size_t nb = sig_fft_bins(f);
  cr_assert_eq(nb, 1501);
  double *amp = malloc(nb * sizeof *amp);
  double df = FS / (double)n;
  for (size_t i = 0; i < n; i++) x[i] = 0.5521 * sin(2.0 * M_PI * 211.0 * df * (double)i / FS);
  sig_amplitude(f, x, amp, 0);
  cr_assert_float_eq(amp[211], 0.5521, 1e-10);
  double r = sig_rms(x, n);
  cr_assert_float_eq(sig_band_ms(f, x, 0.0, 0.0), r * r, 1e-12);
  free(amp);
  sig_fft_destroy(f);
  free(x);
  sig_fft_destroy(NULL);
  cr_assert_eq(sig_fft_create(1, FS, &f, &e), GS_EINPUT);
  cr_assert_null(f);
  cr_assert_eq(sig_fft_create(64, 0.0, &f, &e), GS_EINPUT);
}
