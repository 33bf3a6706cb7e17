/*
 * lube.c - traction curve, slide-to-roll ratio, Dowson-Higginson film,
 * Hertz line contact and oil-air mixture (shared/MODEL.md sections 5 and 7);
 * equations, sources and conventions in lube.h.
 */
#include "physics/lube.h"
#include "base/units.h"

#include <math.h>

double lube_traction(const lube_params *l, double s)
{
  if (s == 0.0)
    return 0.0;
  const double a = fabs(s);
  const double m = (l->traction_A + l->traction_B * a) *
                       exp(-l->traction_C * a) +
                   l->traction_D;
  return s > 0.0 ? m : -m;
}

double lube_traction_slope(const lube_params *l, double s)
{
  /* d/da [(A + B a) e^(-C a) + D] = (B - C (A + B a)) e^(-C a), even in s. */
  const double a = fabs(s);
  return (l->traction_B - l->traction_C * (l->traction_A + l->traction_B * a)) *
         exp(-l->traction_C * a);
}

double lube_slide_roll(double du, double ubar, double umin)
{
  const double m = sqrt(ubar * ubar + umin * umin);
  return m > 0.0 ? du / m : 0.0;
}

double lube_film_dh(const lube_params *l, double ubar, double Rx,
                    double Eprime, double wl)
{
  const double u = fabs(ubar);
  if (!(u > 0.0) || !(wl > 0.0) || !(Rx > 0.0) || !(Eprime > 0.0))
    return 0.0;
  const double ER = Eprime * Rx;
  const double U = l->viscosity * u / ER;
  const double G = l->pressure_viscosity * Eprime;
  const double W = wl / ER;
  if (!(U > 0.0) || !(G > 0.0))
    return 0.0;
  const double H = 2.65 * exp(0.70 * log(U) + 0.54 * log(G) - 0.13 * log(W));
  return H * Rx;
}

void lube_hertz_line(double wl, double Rx, double Eprime, double *half_width,
                     double *p_max)
{
  double b = 0.0, p = 0.0;
  if (wl > 0.0 && Rx > 0.0 && Eprime > 0.0) {
    b = sqrt(8.0 * wl * Rx / (GS_PI * Eprime));
    p = 2.0 * wl / (GS_PI * b);
  }
  if (half_width)
    *half_width = b;
  if (p_max)
    *p_max = p;
}

double lube_mixture_density(const lube_params *l)
{
  const double X = l->oil_fraction;
  return X * l->density + (1.0 - X) * l->air_density;
}

double lube_mixture_viscosity(const lube_params *l)
{
  const double X = l->oil_fraction;
  return X * l->viscosity + (1.0 - X) * LUBE_AIR_VISCOSITY;
}
