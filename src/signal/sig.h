/*
 * sig.h - signal analysis of sampled outputs: acceleration level (seed
 * eq. 7, shared/MODEL.md section 11), single-sided amplitude spectrum (Hann
 * window, amplitude-corrected, FFTW3), band-limited rms (Parseval) and peak
 * picking at given frequencies.
 *
 * (Named sig.h, not signal.h: with -Isrc a src/signal.h would once have shadowed the
 * system <signal.h> for every file of the project.)
 *
 * Conventions:
 *   - Samples x[0..n-1] are taken at the fixed rate fs (Hz); bin k of a
 *     spectrum lies at f_k = k fs / n, k = 0..n/2 (n/2 + 1 bins).
 *   - The mean is always removed first: levels and spectra describe the
 *     fluctuation about the mean (the static offset is not vibration).
 *   - Amplitude spectrum: A_k = (2 / sum w) |X_k| with X the DFT of
 *     w (x - mean), w the periodic Hann window.  A tone a cos(2 pi f t) on a
 *     bin centre reads exactly a; between bins it reads down to 0.849 a
 *     (Hann scalloping loss, 1.42 dB at half a bin).  A_0 = 0 (mean removed),
 *     A_{n/2} is halved like A_0 would be (no mirror image).
 *   - Band rms: the rms of the ideal (brick-wall) band-pass of the signal,
 *     computed from the unwindowed DFT with Parseval:
 *       rms^2 = (1/n^2) sum_{k in band} c_k |X_k|^2,
 *     c_k = 2 except c_0 = c_{n/2} = 1.  Without a band it equals the time-
 *     domain rms of x - mean exactly.
 *   - A vector signal (two components, e.g. the radial acceleration (y, z))
 *     has |a - mean a|^2 = sum of the components' squares; its amplitude
 *     spectrum is sqrt(A_y^2 + A_z^2) per bin.
 *
 * Thread safety: FFTW's planner is library-global and not thread-safe, so
 * plan creation and destruction go through a mutex private to sig.c;
 * execution (fftw_execute_dft_r2c on the plan's own arrays) is thread-safe.
 * Each sig_fft workspace belongs to one thread at a time.
 */
#ifndef GS_SIG_H
#define GS_SIG_H

#include "base/err.h"

#include <stddef.h>

#define SIG_A0 9.81e-3 /* reference acceleration of the level, m/s^2 */

/* rms of x - mean(x) over n samples (0 for n = 0). */
double sig_rms(const double *x, size_t n);

/* rms of a two-component signal: sqrt(mean |a - mean a|^2) with
 * a = (y, z); z may be NULL (one component). */
double sig_rms2(const double *y, const double *z, size_t n);

/* L = 20 log10(a_rms / SIG_A0), dB; NaN when a_rms is not positive and
 * finite. */
double sig_level_dB(double a_rms);

/* FFT workspace for n samples at fs Hz (n >= 2). */
typedef struct sig_fft sig_fft;

gs_status sig_fft_create(size_t n, double fs, sig_fft **out, gs_error *err);
void sig_fft_destroy(sig_fft *f);       /* NULL is a no-op */
size_t sig_fft_bins(const sig_fft *f);   /* n/2 + 1 */
double sig_fft_df(const sig_fft *f);     /* bin spacing fs/n, Hz */

/* Single-sided amplitude spectrum of x[0..n-1] into amp[0..bins-1]
 * (m/s^2 when x is in m/s^2).  If accumulate is non-zero the squares are
 * added: amp_k = sqrt(amp_k^2 + A_k^2), which builds the amplitude of a
 * vector signal component by component. */
void sig_amplitude(sig_fft *f, const double *x, double *amp, int accumulate);

/* rms of x - mean within [f_low, f_high] Hz (f_high <= 0: up to fs/2;
 * f_low <= 0: from the first non-zero bin).  Returns the mean-square (not
 * its root) so that components can be summed: rms = sqrt(sum). */
double sig_band_ms(sig_fft *f, const double *x, double f_low, double f_high);

/* sig_band_ms of x through a filter of power gain g[k] = |G(f_k)|^2 per
 * bin (bins values; NULL: 1, i.e. sig_band_ms): the mean-square of the
 * filtered signal in the band, (1/n^2) sum c_k g_k |X_k|^2 (Parseval on
 * the unwindowed DFT; the window is one period of a periodic signal, so
 * this is the filter's steady-state output). */
double sig_band_ms_gain(sig_fft *f, const double *x, const double *g, double f_low,
                        double f_high);

/* Amplitude at frequency f0: the largest of amp at the bins nearest f0
 * within +-1 bin (covers the Hann main lobe; scalloping as above).  0 when
 * f0 is outside the spectrum or not finite. */
double sig_peak_at(const double *amp, size_t bins, double df, double f0);

/* Index of the largest amp within [f_low, f_high] Hz (-1 if none). */
long sig_argmax(const double *amp, size_t bins, double df, double f_low,
                double f_high);

#endif
