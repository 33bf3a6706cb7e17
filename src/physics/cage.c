/*
 * cage.c - roller-cage pocket, cage land guidance, drag and windage
 * (shared/MODEL.md sections 6 and 7); equations, sources and sign
 * conventions in cage.h.
 */
#include "physics/cage.h"
#include "base/units.h"

#include <math.h>

#include "physics/contact.h"
#include "physics/lube.h"

double cage_pocket_force(double s, double clearance, double Kp, double s_dot,
                         double mass, double zeta, double smooth)
{
  const double d = fabs(s) - 0.5 * clearance;
  if (!(d > 0.0))
    return 0.0;
  const double sg = s > 0.0 ? 1.0 : -1.0;
  double dk;
  const double P0 = Kp * contact_pow109(d, &dk);
  const double P =
      contact_damped(P0, Kp * dk, d, sg * s_dot, mass, zeta, smooth);
  return -sg * P;
}

double cage_martin_force(double eta0, double ubar, double D, double l,
                         double h)
{
  if (h < CAGE_MARTIN_H_MIN)
    h = CAGE_MARTIN_H_MIN;
  return 4.9 * eta0 * fabs(ubar) * 0.5 * D * l / h;
}

double cage_pocket_hydro_force(double s, double clearance, double eta0,
                               double ubar, double D, double l)
{
  const double hp = 0.5 * clearance - s;
  const double hm = 0.5 * clearance + s;
  return cage_martin_force(eta0, ubar, D, l, hm) -
         cage_martin_force(eta0, ubar, D, l, hp);
}

/* Smooth cap of the eccentricity ratio (cage.h); also returns eps_eff/eps
 * (1 below the knee, so no division at eps = 0). */
static double cap_eps(double eps, double *ratio)
{
  if (eps <= CAGE_EPS_KNEE) {
    *ratio = 1.0;
    return eps;
  }
  const double w = CAGE_EPS_MAX - CAGE_EPS_KNEE;
  const double e = CAGE_EPS_KNEE + w * tanh((eps - CAGE_EPS_KNEE) / w);
  *ratio = e / eps;
  return e;
}

void cage_land_forces(const cage_params *c, const lube_params *l,
                      double ecc_y, double ecc_z, double vel_y, double vel_z,
                      double omega_cage, double omega_land, cage_land *out,
                      double *Fy, double *Fz)
{
  const double cg = 0.5 * c->guide_clearance;
  const double Rg = 0.5 * c->land_diameter;
  const double Lg = c->land_width;
  const double eta = l->viscosity;

  const double emag = hypot(ecc_y, ecc_z);
  double ey = 1.0, ez = 0.0;                   /* e_hat; +Y at e = 0       */
  if (emag > 1e-12 * cg) {
    ey = ecc_y / emag;
    ez = ecc_z / emag;
  }
  const double vr = vel_y * ey + vel_z * ez;   /* squeeze rate, m/s        */
  const double vt = -vel_y * ez + vel_z * ey;  /* t_hat . edot, m/s        */

  double Fr = 0.0, Ft = 0.0, torque = 0.0, ratio = 1.0, N = 0.0;
  const double eps0 = cg > 0.0 ? emag / cg : 0.0;
  const double eps = cap_eps(eps0, &ratio);

  if (cg > 0.0 && Rg > 0.0 && Lg > 0.0 && eta > 0.0) {
    const double S = eta * Rg * Lg * Lg * Lg / (cg * cg);
    const double ws = omega_cage + omega_land;
    const double eOm = ratio * vt / cg;        /* eps * Omega, rad/s       */
    const double e2 = eps * eps;
    const double q = 1.0 - e2;
    const double sq = sqrt(q);
    const double q2 = q * q;
    Fr = -S * ((e2 * ws - 2.0 * eps * eOm) / q2 +
               GS_PI * (1.0 + 2.0 * e2) * vr / (2.0 * cg * q2 * sq));
    Ft = S * (GS_PI * (eps * ws - 2.0 * eOm) / (4.0 * q * sq) +
              2.0 * eps * vr / (cg * q2));
    torque = -2.0 * GS_PI * eta * Rg * Rg * Rg * Lg *
             (omega_cage - omega_land) / (cg * sq);
  }

  /* Elastic land contact with damping and friction beyond the clearance. */
  const double d = emag - cg;
  if (d > 0.0 && c->land_contact_stiffness > 0.0) {
    const double k = c->land_contact_stiffness;
    N = contact_damped(k * d, k, d, vr, c->mass, c->contact_damping_ratio,
                       CAGE_LAND_SMOOTH_FRACTION * cg);
    const double vs = (omega_cage - omega_land) * Rg + vt;
    const double Ff = -c->land_friction * N * tanh(vs / CAGE_FRICTION_V_REG);
    Fr -= N;
    Ft += Ff;
    torque += Rg * Ff;
  }

  if (out) {
    out->Fr = Fr;
    out->Ft = Ft;
    out->torque = torque;
    out->eps = eps;
    out->contact = N;
  }
  if (Fy)
    *Fy = Fr * ey - Ft * ez;
  if (Fz)
    *Fz = Fr * ez + Ft * ey;
}

double cage_roller_drag(const lube_params *l, double D, double len,
                        double v_orbit)
{
  return -0.5 * l->drag_coefficient * lube_mixture_density(l) * D * len *
         v_orbit * fabs(v_orbit);
}

double cage_windage_coefficient(double Re)
{
  if (!(Re > 0.0))
    return 0.0;
  /* the laminar branch alone (t = 0, every roller's spin at the defaults):
   * Re^(-1/2) by sqrt, no log and exp (model revision 5) */
  if (Re <= 2.0e5)
    return 3.87 / sqrt(Re);
  const double lnRe = log(Re);
  const double lo = log(2.0e5), hi = log(4.5e5);
  const double t = contact_fade((lnRe - lo) / (hi - lo));
  double cm = 0.0;
  if (t < 1.0)
    cm += (1.0 - t) * 3.87 * exp(-0.5 * lnRe);
  if (t > 0.0)
    cm += t * 0.146 * exp(-0.2 * lnRe);
  return cm;
}

double cage_windage_torque(const lube_params *l, double omega, double r_outer,
                           double r_inner)
{
  const double w = fabs(omega);
  if (!(w > 0.0) || !(r_outer > 0.0))
    return 0.0;
  const double rho = lube_mixture_density(l);
  const double mu = lube_mixture_viscosity(l);
  const double Re = rho * w * r_outer * r_outer / mu;
  const double r2o = r_outer * r_outer, r2i = r_inner * r_inner;
  const double r5 = r2o * r2o * r_outer - r2i * r2i * r_inner;
  return -0.5 * cage_windage_coefficient(Re) * rho * omega * w * r5;
}
