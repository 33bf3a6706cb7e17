/*
 * flange.c - roller-end / flange contact law (flange.h has the geometry,
 * the equations and their sources).
 */
#include "physics/flange.h"

#include <math.h>

#include "physics/contact.h"

double flange_stiffness(double Eprime, double R)
{
  if (!(R > 0.0) || !(Eprime > 0.0)) return 0.0;
  return (2.0 / 3.0) * Eprime * sqrt(R);
}

double flange_depth(double e, double u, double y, double psi, double se2)
{
  return e * (u - y * psi) - se2;
}

double flange_elastic(double K, double d, double *dF)
{
  if (!(d > 0.0)) {
    if (dF) *dF = 0.0;
    return 0.0;
  }
  const double s = sqrt(d);
  if (dF) *dF = 1.5 * K * s;
  return K * d * s;
}

double flange_potential(double K, double d)
{
  if (!(d > 0.0)) return 0.0;
  return 0.4 * K * d * d * sqrt(d);
}

double flange_normal(double K, double d, double ddot, double mass, double zeta, double smooth)
{
  if (!(d > 0.0)) return 0.0;
  double k = 0.0;
  const double Q = flange_elastic(K, d, &k);
  return contact_damped(Q, k, d, ddot, mass, zeta, smooth);
}

void flange_friction(double mu, double F, double vr, double vt, double *fr, double *ft)
{
  *fr = *ft = 0.0;
  if (!(mu > 0.0) || !(F > 0.0)) return;
  const double v = sqrt(vr * vr + vt * vt);
  /* tanh(v/v_reg)/v, with its limit 1/v_reg at v -> 0 */
  const double x = v / FLANGE_V_REG;
  const double g = x > 1e-8 ? tanh(x) / v : 1.0 / FLANGE_V_REG;
  *fr = -mu * F * g * vr;
  *ft = -mu * F * g * vt;
}
