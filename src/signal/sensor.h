/*
 * sensor.h - the accelerometer on the housing: the acceleration a housing
 * reads under the force the support passes to it (docs/model.md section
 * 18, "The sensor").
 *
 * The simulated proxy (sim.h housing_level_dB, "transmitted force level")
 * is that force over the outer ring's mass, h = F / m_o: a force, not an
 * acceleration anything measures.  An accelerometer on the housing reads
 * the housing's response A(f) = H(f) F(f) with H = a/F its accelerance:
 *
 *   SDOF housing (mass m_h on a spring k_h and a dashpot c_h to ground,
 *   c_h = 2 zeta_h sqrt(k_h m_h)), F acting on m_h:
 *     m_h x'' + c_h x' + k_h x = F  =>  H(w) = a/F = -w^2 / (k_h - m_h w^2 + i c_h w),
 *     |H| = w^2 / sqrt((k_h - m_h w^2)^2 + (c_h w)^2)  (-> 1/m_h above the
 *     resonance sqrt(k_h/m_h), -> w^2/k_h below it);
 *   measured accelerance (sensor.frf_csv, as an impact test gives): |H|
 *     interpolated linearly in (ln f, ln |H|) between the rows (a power law
 *     between two spectral lines: GSL's gsl_interp_linear on the logs);
 *     below the first row along the stiffness line |H| ~ f^2 (a housing
 *     fixed to ground: H -> -w^2/k as w -> 0); above the last row it is not
 *     known (config_check.c refuses a band that reaches beyond it).
 *
 * The level: per component (y, z) the band mean-square of the force
 * through |H| (sig.h sig_band_ms_gain, Parseval on the window's DFT; the
 * window treated as one period of a periodic force, i.e. the housing's
 * steady-state response, its transient ignored), summed over the two
 * components, L = 20 log10(a_rms / 9.81e-3) - the same band and reference
 * as the inner ring's level of seed eq. 7.  The phase of H does not enter:
 * the rms of a linear filter's output depends on |H| alone.
 */
#ifndef GS_SENSOR_H
#define GS_SENSOR_H

#include "base/err.h"
#include "physics/params.h"

#include <complex.h>
#include <stddef.h>

/* SDOF accelerance a/F at f (Hz), m/s^2 per N: -w^2 / (k - m w^2 + i c w),
 * c = 2 zeta sqrt(k m). */
double complex sensor_sdof_accelerance(double m, double k, double zeta, double f);

/* The gains g[i] = (scale |H(f_i)|)^2 at f_i = i df, i = 0..bins-1 (g[0] =
 * 0: the mean is no vibration), for the sensor s (SDOF or measured; not
 * SENSOR_NONE).  scale converts the signal the spectrum is taken of to the
 * force (m_o for the transmitted force level h = F / m_o).  GS_OK, GS_EINPUT
 * for no sensor, GS_ENOMEM. */
gs_status sensor_gains(const sensor_params *s, double scale, size_t bins, double df, double *g,
                       gs_error *err);

#endif
