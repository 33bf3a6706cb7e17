/*
 * contact.c - slice-method line contact (shared/MODEL.md section 4); the
 * equations, sources and sign conventions are in contact.h.
 */
#include "contact.h"

#include <math.h>
#include <stddef.h>

double contact_eprime(double E1, double nu1, double E2, double nu2)
{
  return 2.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

double contact_line_stiffness(double Eprime, double length)
{
  return CONTACT_PALMGREN * Eprime * exp((8.0 / 9.0) * log(length));
}

double contact_pow109(double x, double *dpow)
{
  if (!(x > 0.0)) {
    if (dpow)
      *dpow = 0.0;
    return 0.0;
  }
  /* x^(1/9) once; x^(10/9) = x * x^(1/9). */
  const double r = exp(log(x) / 9.0);
  if (dpow)
    *dpow = (10.0 / 9.0) * r;
  return x * r;
}

double contact_crown(const bearing_params *b, double x)
{
  const double l = b->roller_length;
  const double ce = b->crown_drop;
  double ax = fabs(x);
  if (ax > 0.5 * l)
    ax = 0.5 * l;
  if (!(ce > 0.0) || !(l > 0.0))
    return 0.0;

  switch (b->crown) {
  case CROWN_CIRCULAR: {
    double lf = b->crown_flat_length;
    if (lf < 0.0)
      lf = 0.0;
    if (lf >= l)
      return 0.0;
    const double a = 0.5 * (l - lf);           /* length of each arc       */
    const double Rc = (a * a + ce * ce) / (2.0 * ce);
    const double xi = ax - 0.5 * lf;
    if (xi <= 0.0)
      return 0.0;
    /* R - sqrt(R^2 - xi^2) written without cancellation. */
    return xi * xi / (Rc + sqrt(Rc * Rc - xi * xi));
  }
  case CROWN_LOG: {
    const double u = 2.0 * ax / l;
    const double k = 1.0 - exp(-1.0);          /* 1 - 1/e                  */
    return -ce * log1p(-k * u * u);
  }
  case CROWN_STRAIGHT:
  default:
    return 0.0;
  }
}

void contact_line_init(contact_line *c, const bearing_params *b, int slices,
                       double Eprime)
{
  if (slices < 1)
    slices = 1;
  if (slices > GS_MAX_SLICES)
    slices = GS_MAX_SLICES;
  c->slices = slices;
  c->length = b->roller_length;
  c->width = c->length / (double)slices;
  c->Eprime = Eprime;
  c->K = contact_line_stiffness(Eprime, c->length);
  for (int k = 0; k < GS_MAX_SLICES; ++k) {
    if (k >= slices) {
      c->x[k] = 0.0;
      c->crown[k] = 0.0;
    } else if (k >= (slices + 1) / 2) {        /* mirror: exactly even   */
      c->x[k] = -c->x[slices - 1 - k];
      c->crown[k] = c->crown[slices - 1 - k];
    } else {
      c->x[k] = 2 * k + 1 == slices
                    ? 0.0
                    : -0.5 * c->length + ((double)k + 0.5) * c->width;
      c->crown[k] = contact_crown(b, c->x[k]);
    }
  }
}

double contact_line_load(const contact_line *c, double delta,
                         double *dQ_ddelta, double *q_slices)
{
  /* The crown is even and contact_line_init makes crown[] exactly
   * symmetric, so slices k and N-1-k carry the same load: evaluate half. */
  const int n = c->slices;
  const double f = c->K / (double)n;           /* (w/l) K_l                */
  double Q = 0.0, dQ = 0.0;
  for (int k = 0; k < n / 2; ++k) {
    double d;
    const double q = f * contact_pow109(delta - c->crown[k], &d);
    Q += 2.0 * q;
    dQ += 2.0 * f * d;
    if (q_slices)
      q_slices[k] = q_slices[n - 1 - k] = q;
  }
  if (n % 2) {
    double d;
    const int m = n / 2;
    const double q = f * contact_pow109(delta - c->crown[m], &d);
    Q += q;
    dQ += f * d;
    if (q_slices)
      q_slices[m] = q;
  }
  if (dQ_ddelta)
    *dQ_ddelta = dQ;
  return Q;
}

double contact_line_load_tilt(const contact_line *c, double delta,
                              double tilt, double *dQ_ddelta, double *moment,
                              double *q_slices)
{
  const double f = c->K / (double)c->slices;
  double Q = 0.0, dQ = 0.0, M = 0.0;
  for (int k = 0; k < c->slices; ++k) {
    double d;
    const double q =
        f * contact_pow109(delta + tilt * c->x[k] - c->crown[k], &d);
    Q += q;
    dQ += f * d;
    M += q * c->x[k];
    if (q_slices)
      q_slices[k] = q;
  }
  if (dQ_ddelta)
    *dQ_ddelta = dQ;
  if (moment)
    *moment = M;
  return Q;
}

double contact_line_approach(const contact_line *c, double Q)
{
  double cmin = c->crown[0], cmax = c->crown[0];
  for (int k = 1; k < c->slices; ++k) {
    if (c->crown[k] < cmin)
      cmin = c->crown[k];
    if (c->crown[k] > cmax)
      cmax = c->crown[k];
  }
  if (!(Q > 0.0))
    return cmin;
  /* Straight-roller approach: delta0 = (Q/K)^(9/10). */
  const double d0 = exp(0.9 * log(Q / c->K));
  if (cmax == 0.0)
    return d0;
  /* Start above the root: Q(d0 + cmax) >= K d0^(10/9) = Q.  Q(delta) is
   * convex and increasing, so Newton decreases monotonically to the root. */
  double delta = d0 + cmax;
  for (int it = 0; it < 60; ++it) {
    double dQ;
    const double r = contact_line_load(c, delta, &dQ, NULL) - Q;
    if (!(dQ > 0.0))
      break;
    const double step = r / dQ;
    delta -= step;
    if (fabs(step) <= 1e-15 * fabs(delta) + 1e-20)
      break;
  }
  return delta;
}

double contact_fade(double t)
{
  if (t <= 0.0)
    return 0.0;
  if (t >= 1.0)
    return 1.0;
  return t * t * (3.0 - 2.0 * t);
}

double contact_damped(double Q, double k_lin, double delta, double delta_dot,
                      double mass, double zeta, double smooth)
{
  if (!(delta > 0.0))
    return 0.0;
  double F = Q;
  if (zeta > 0.0 && k_lin > 0.0 && mass > 0.0) {
    const double cn = 2.0 * zeta * sqrt(k_lin * mass);
    const double f = smooth > 0.0 ? contact_fade(delta / smooth) : 1.0;
    F += cn * delta_dot * f;
  }
  return F > 0.0 ? F : 0.0;
}
