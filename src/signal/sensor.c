/*
 * sensor.c - the housing's accelerance on the spectrum's bins (sensor.h
 * has the model, its equations and the interpolation).
 */
#include "signal/sensor.h"
#include "base/units.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>

double complex sensor_sdof_accelerance(double m, double k, double zeta, double f)
{
  const double w = 2.0 * GS_PI * f;
  const double c = 2.0 * zeta * sqrt(k * m);
  return -w * w / CMPLX(k - m * w * w, c * w);
}

/* |H| of the measured accelerance at f > 0: the log-log interpolant, the
 * f^2 line below the first row, the last row's value above it (not
 * reached: config_check.c). */
static double frf_gain(const sensor_params *s, gsl_interp *it, gsl_interp_accel *acc,
                       const double *lf, const double *lm, double f)
{
  const int n = s->frf_points;
  if (f <= s->frf_f[0]) return s->frf_mag[0] * (f / s->frf_f[0]) * (f / s->frf_f[0]);
  if (f >= s->frf_f[n - 1]) return s->frf_mag[n - 1];
  return exp(gsl_interp_eval(it, lf, lm, log(f), acc));
}

gs_status sensor_gains(const sensor_params *s, double scale, size_t bins, double df, double *g,
                       gs_error *err)
{
  const sensor_kind kind = gs_sensor_kind(s);
  if (kind == SENSOR_NONE) return GS_FAIL(err, GS_EINPUT, "sensor: the config has none");
  if (bins > 0) g[0] = 0.0;
  if (kind == SENSOR_SDOF) {
    for (size_t i = 1; i < bins; i++) {
      const double h = scale * cabs(sensor_sdof_accelerance(s->mass, s->stiffness,
                                                            s->damping_ratio, (double)i * df));
      g[i] = h * h;
    }
    return GS_OK;
  }
  const int n = s->frf_points;
  double lf[GS_MAX_FRF], lm[GS_MAX_FRF];
  for (int j = 0; j < n; j++) {
    /* checked here as the loader does (config_sensor.c), so that GSL,
     * whose default error handler aborts, is never handed a bad table */
    if (!(s->frf_f[j] > 0.0) || !(s->frf_mag[j] > 0.0) ||
        (j > 0 && !(s->frf_f[j] > s->frf_f[j - 1])))
      return GS_FAIL(err, GS_EINPUT, "sensor: accelerance row %d: expected a positive frequency "
                     "above the previous one and a positive magnitude", j + 1);
    lf[j] = log(s->frf_f[j]);
    lm[j] = log(s->frf_mag[j]);
  }
  if (n < 2 || n > GS_MAX_FRF)
    return GS_FAIL(err, GS_EINPUT, "sensor: expected 2 to %d accelerance rows, found %d",
                   GS_MAX_FRF, n);
  gsl_interp *it = gsl_interp_alloc(gsl_interp_linear, (size_t)n);
  gsl_interp_accel *acc = gsl_interp_accel_alloc();
  gs_status st = GS_OK;
  if (!it || !acc) st = GS_FAIL(err, GS_ENOMEM, "sensor: out of memory (interpolant)");
  else if (gsl_interp_init(it, lf, lm, (size_t)n) != GSL_SUCCESS)
    st = GS_FAIL(err, GS_EINTERNAL, "sensor: the accelerance's %d rows do not interpolate", n);
  /* every evaluation strictly inside the table (frf_gain): GSL's range
   * error cannot arise */
  for (size_t i = 1; i < bins && st == GS_OK; i++) {
    const double h = scale * frf_gain(s, it, acc, lf, lm, (double)i * df);
    g[i] = h * h;
  }
  gsl_interp_accel_free(acc);
  gsl_interp_free(it);
  return st;
}
