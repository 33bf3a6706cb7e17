/*
 * ges.c - groove elastic support: one curved beam by the elastic-centre
 * method, the assembled support of n beams on a rigid ring, beam stress and
 * the travel stop (shared/MODEL.md section 9; conventions in ges.h).
 *
 * Internal forces of the beam.  In the local frame of ges.h (x along the
 * chord B -> A, y along the bisector, arc point P(psi) = (R sin psi,
 * R cos psi), psi in [-phi/2, phi/2], B at -phi/2), the sleeve loads the
 * beam with the force X = (X2, X3) = (u_x/d22, u_y/d33) at the elastic
 * centre E = (0, y_s), carried by a rigid arm from B (X1 = 0: B does not
 * rotate).  Cutting at P and keeping the part towards B:
 *
 *   M(psi) = X2 (R cos psi - y_s) - X3 R sin psi       (about +X of (x, y))
 *   N(psi) = X . t = X2 cos psi - X3 sin psi,   t = dP/ds = (cos, -sin)
 *   Q(psi) = X . n = X2 sin psi + X3 cos psi,   n = P/R
 *
 * These are the integrands of d22 and d33 (unit-load method), so the
 * flexibilities and the stress come from one set of expressions.
 */
#include "physics/ges.h"
#include "physics/geometry.h"
#include "base/units.h"

#include <math.h>


/* f1 = phi/2 + sin(phi)/2 - 4 sin^2(phi/2)/phi and f2 = (phi - sin phi)/2
 * lose all their digits to cancellation as phi -> 0 (f1 ~ phi^5/720 from
 * terms ~ phi); below phi = 0.5 their Taylor series (to phi^13, truncation
 * < 1e-17 relative) are used instead. */
static double ges_f1(double phi)
{
  if (phi >= 0.5) {
    const double sh = sin(0.5 * phi);
    return 0.5 * phi + 0.5 * sin(phi) - 4.0 * sh * sh / phi;
  }
  const double p2 = phi * phi, p5 = p2 * p2 * phi;
  return p5 * (1.0 / 720.0 -
               p2 * (1.0 / 20160.0 -
                     p2 * (1.0 / 1209600.0 - p2 * (1.0 / 119750400.0 - p2 / 17435658240.0))));
}

static double ges_f2(double phi)
{
  if (phi >= 0.5) return 0.5 * (phi - sin(phi));
  const double p2 = phi * phi, p3 = p2 * phi;
  return p3 * (1.0 / 12.0 -
               p2 * (1.0 / 240.0 -
                     p2 * (1.0 / 10080.0 -
                           p2 * (1.0 / 725760.0 -
                                 p2 * (1.0 / 79833600.0 - p2 / 12454041600.0)))));
}

gs_status ges_beam_init(const ges_params *g, ges_beam *b, gs_error *err)
{
  const double two_pi = 2.0 * GS_PI;
  if (g->arc_count < 1)
    return GS_FAIL(err, GS_EINPUT, "ges: arc count n = %d, expected >= 1", g->arc_count);
  double phi = two_pi / g->arc_count - g->transition_angle;
  if (!(phi > 0.0))
    return GS_FAIL(err, GS_EINPUT,
                   "ges: beam span 2 pi/n - alpha = %g deg is not positive "
                   "(n = %d, alpha = %g deg)",
                   phi * 180.0 / GS_PI, g->arc_count, g->transition_angle * 180.0 / GS_PI);
  if (!(g->beam_thickness > 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: beam thickness H = %g m, expected > 0",
                   g->beam_thickness);
  if (!(g->groove_gap > 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: groove gap H' = %g m, expected > 0", g->groove_gap);
  if (!(g->width > 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: width b = %g m, expected > 0", g->width);
  if (!(g->bore > 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: bore D_i = %g m, expected > 0", g->bore);
  if (!(g->E > 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: modulus E = %g Pa, expected > 0", g->E);
  if (!(g->nu > -1.0 && g->nu < 0.5))
    return GS_FAIL(err, GS_EINPUT, "ges: Poisson ratio %g outside (-1, 0.5)", g->nu);
  if (!(g->shear_coefficient >= 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: shear coefficient %g, expected >= 0",
                   g->shear_coefficient);
  if (!(g->sleeve_thickness >= 0.0))
    return GS_FAIL(err, GS_EINPUT, "ges: sleeve thickness %g m, expected >= 0",
                   g->sleeve_thickness);

  const double H = g->beam_thickness;
  const double R = geometry_beam_radius(g);
  const double A = g->width * H;
  const double I = g->width * H * H * H / 12.0;
  const double G = g->E / (2.0 * (1.0 + g->nu));
  const double mu = g->shear_coefficient;

  b->n = g->arc_count;
  b->R = R;
  b->phi = phi;
  b->chalf = cos(0.5 * phi);
  b->shalf = sin(0.5 * phi);
  b->H = H;
  b->A = A;
  b->Isec = I;
  b->EI = g->E * I;
  b->EA = g->E * A;
  b->GAs = mu > 0.0 ? G * A / mu : HUGE_VAL;
  b->ys = 2.0 * R * sin(0.5 * phi) / phi;

  const double s = sin(phi), sh = sin(0.5 * phi);
  const double shear = mu * R / (G * A); /* mu R / (G A_s) */
  b->d11 = R * phi / b->EI;
  const double f1 = ges_f1(phi), f2 = ges_f2(phi), f3 = 0.5 * (phi + s);
  b->d22 = (R * R * R / b->EI) * f1 + (R / b->EA) * f3 + shear * f2;
  b->d33 = (R * R * R / b->EI) * f2 + (R / b->EA) * f2 + shear * f3;
  b->k_chord = 1.0 / b->d22;
  b->k_bisector = 1.0 / b->d33;

  /* Rotate diag(k_chord, k_bisector) in (e_t(mid), e_r(mid)) to B's frame:
   * e_r(mid) = c e_r(B) + s e_t(B), e_t(mid) = -s e_r(B) + c e_t(B). */
  const double c2 = cos(0.5 * phi), s2 = sh;
  b->K_rt[0][0] = b->k_chord * s2 * s2 + b->k_bisector * c2 * c2;
  b->K_rt[0][1] = (b->k_bisector - b->k_chord) * s2 * c2;
  b->K_rt[1][0] = b->K_rt[0][1];
  b->K_rt[1][1] = b->k_chord * c2 * c2 + b->k_bisector * s2 * s2;
  for (int i = 0; i < GES_SAMPLES; i++) {
    const double psi = -0.5 * b->phi + b->phi * (double)i / (double)(GES_SAMPLES - 1);
    b->cpsi[i] = cos(psi);
    b->spsi[i] = sin(psi);
  }
  return GS_OK;
}

double ges_beam_azimuth(const ges_params *g, int p)
{
  return g->first_azimuth + 2.0 * GS_PI * (double)p / (double)g->arc_count;
}

void ges_beam_stiffness_global(const ges_beam *b, double eps_p, double K[2][2])
{
  /* K = Q K_rt Q^T with Q = [e_r e_t] = [[c, -s], [s, c]]. */
  const double c = cos(eps_p), s = sin(eps_p);
  const double Q[2][2] = {{c, -s}, {s, c}};
  double T[2][2];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) T[i][j] = Q[i][0] * b->K_rt[0][j] + Q[i][1] * b->K_rt[1][j];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) K[i][j] = T[i][0] * Q[j][0] + T[i][1] * Q[j][1];
}

/* The end forces of a translation (u_r, u_t) of end B: X2 along the chord
 * e_t(mid), X3 along the bisector e_r(mid), N. */
static void end_forces(const ges_beam *b, double u_r, double u_t, double *X2, double *X3)
{
  const double c = b->chalf, s = b->shalf;
  const double ux = -s * u_r + c * u_t; /* along e_t(mid), the chord */
  const double uy = c * u_r + s * u_t;  /* along e_r(mid), the bisector */
  *X2 = ux * b->k_chord;
  *X3 = uy * b->k_bisector;
}

/* Bending moment *M (N m), normal force *N (N) and the combined stress
 * |N|/A + |M| (H/2)/I (Pa, returned) at station i. */
static inline double station_stress(const ges_beam *b, double X2, double X3, int i, double *M,
                                    double *N)
{
  const double cp = b->cpsi[i], sp = b->spsi[i];
  *M = X2 * (b->R * cp - b->ys) - X3 * b->R * sp;
  *N = X2 * cp - X3 * sp;
  return fabs(*N) / b->A + fabs(*M) * (0.5 * b->H) / b->Isec;
}

void ges_beam_internal(const ges_beam *b, const ges_params *g, double u_r, double u_t,
                       ges_forces *out)
{
  (void)g;
  double X2, X3;
  end_forces(b, u_r, u_t, &X2, &X3);

  out->N_max = out->M_max = out->Q_max = out->stress_max = 0.0;
  out->theta_at_max = 0.0;
  for (int i = 0; i < GES_SAMPLES; i++) {
    const double psi = -0.5 * b->phi + b->phi * (double)i / (double)(GES_SAMPLES - 1);
    double M, N;
    const double sigma = station_stress(b, X2, X3, i, &M, &N);
    const double Q = X2 * b->spsi[i] + X3 * b->cpsi[i];
    if (i == 0) out->M_B = M;
    if (i == GES_SAMPLES - 1) out->M_A = M;
    if (fabs(N) > out->N_max) out->N_max = fabs(N);
    if (fabs(M) > out->M_max) out->M_max = fabs(M);
    if (fabs(Q) > out->Q_max) out->Q_max = fabs(Q);
    if (sigma > out->stress_max) {
      out->stress_max = sigma;
      out->theta_at_max = psi + 0.5 * b->phi;
    }
  }
}

double ges_beam_stress_max(const ges_beam *b, double u_r, double u_t)
{
  double X2, X3;
  end_forces(b, u_r, u_t, &X2, &X3);
  double smax = 0.0;
  for (int i = 0; i < GES_SAMPLES; i++) {
    double M, N;
    const double sigma = station_stress(b, X2, X3, i, &M, &N);
    smax = sigma > smax ? sigma : smax;
  }
  return smax;
}

double ges_beam_stress_bound(const ges_beam *b, double u_r, double u_t)
{
  double X2, X3;
  end_forces(b, u_r, u_t, &X2, &X3);
  const double ch = b->cpsi[0], sh = fabs(b->spsi[0]); /* psi = -phi/2 */
  const double a2 = fabs(X2), a3 = fabs(X3);
  const double arm = fmax(fabs(b->R - b->ys), fabs(b->R * ch - b->ys));
  const double Nmax = a2 + a3 * sh, Mmax = a2 * arm + a3 * b->R * sh;
  return (Nmax / b->A + Mmax * (0.5 * b->H) / b->Isec) * (1.0 + 1e-9);
}

double ges_radial_stiffness_closed(const ges_beam *b, int n)
{
  return 0.5 * (double)n * (b->k_chord + b->k_bisector);
}

/* beam: K_rt everywhere; the end moves with the translation and the flexure */
static void beam_K(const ges_beam *b, int flex, double K[2][2])
{
  (void)flex;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) K[i][j] = b->K_rt[i][j];
}

static void beam_end(double urt, double utt, double w, double v, double *ur, double *ut)
{
  *ur = urt + w;
  *ut = utt + v;
}

/* radial: the radial spring K_rr everywhere, no tangential displacement */
static void radial_K(const ges_beam *b, int flex, double K[2][2])
{
  (void)flex;
  K[0][0] = b->K_rt[0][0];
  K[0][1] = K[1][0] = K[1][1] = 0.0;
}

static void radial_end(double urt, double utt, double w, double v, double *ur, double *ut)
{
  (void)utt;
  (void)v;
  *ur = urt + w;
  *ut = 0.0;
}

/* Q diag(K_rr, 0) Q^T, Q = [e_r e_t] at e */
static void radial_support(const ges_beam *b, double e, double Kp[2][2])
{
  const double c = cos(e), s = sin(e), kr = b->K_rt[0][0];
  Kp[0][0] = kr * c * c;
  Kp[0][1] = Kp[1][0] = kr * c * s;
  Kp[1][1] = kr * s * s;
}

static double radial_radial_stiffness(const ges_beam *b, int n)
{
  return 0.5 * (double)n * b->K_rt[0][0];
}

/* seed: K_rt in the translation block, the radial spring on the flexure */
static void seed_K(const ges_beam *b, int flex, double K[2][2])
{
  if (flex) radial_K(b, flex, K);
  else beam_K(b, flex, K);
}

static void seed_end(double urt, double utt, double w, double v, double *ur, double *ut)
{
  (void)v;
  *ur = urt + w;
  *ut = utt;
}

const ges_coupling_form ges_couplings[GES_COUPLING_COUNT] = {
  [GES_COUPLING_BEAM] = {"beam", "full 2x2 stiffness", beam_K, beam_end,
                         ges_beam_stiffness_global, ges_radial_stiffness_closed, 1, 0},
  [GES_COUPLING_RADIAL] = {"radial", "radial springs", radial_K, radial_end, radial_support,
                           radial_radial_stiffness, 0, 0},
  [GES_COUPLING_SEED] = {"seed", "translation by the full beams, flexure by radial springs",
                         seed_K, seed_end, ges_beam_stiffness_global,
                         ges_radial_stiffness_closed, 0, 0},
  [GES_COUPLING_FE] = {"fe", "finite elements of ring, sleeve, beams and posts, reduced",
                       beam_K, beam_end, ges_beam_stiffness_global, ges_radial_stiffness_closed,
                       0, 1},
};

const char *ges_coupling_name(int c)
{
  return c >= 0 && c < GES_COUPLING_COUNT ? ges_couplings[c].name : "?";
}

void ges_coupling_K(const ges_beam *b, int coupling, int flex, double K[2][2])
{
  ges_couplings[coupling].stiffness(b, flex, K);
}

void ges_coupling_end(int coupling, double urt, double utt, double w, double v, double *ur,
                      double *ut)
{
  ges_couplings[coupling].end(urt, utt, w, v, ur, ut);
}

double ges_support_radial_stiffness(const ges_params *g, const ges_beam *b)
{
  return ges_couplings[g->coupling].radial_stiffness(b, g->arc_count);
}

void ges_support_stiffness(const ges_params *g, const ges_beam *b, double K[2][2])
{
  K[0][0] = K[0][1] = K[1][0] = K[1][1] = 0.0;
  for (int p = 0; p < g->arc_count; p++) {
    double Kp[2][2];
    ges_couplings[g->coupling].support(b, ges_beam_azimuth(g, p), Kp);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) K[i][j] += Kp[i][j];
  }
}

double ges_groove_closing(double w_r) { return w_r > 0.0 ? w_r : 0.0; }

double ges_stop_force(const ges_params *g, double closing, double *dF_dc)
{
  const double over = closing - g->groove_gap;
  if (over > 0.0) {
    if (dF_dc) *dF_dc = g->stop_stiffness;
    return g->stop_stiffness * over;
  }
  if (dF_dc) *dF_dc = 0.0;
  return 0.0;
}

gs_status ges_static_load(const ges_params *g, double Fr, double load_angle, ges_static *out,
                          gs_error *err)
{
  ges_beam b;
  gs_status st = ges_beam_init(g, &b, err);
  if (st != GS_OK) return st;
  double K[2][2];
  ges_support_stiffness(g, &b, K);
  const double det = K[0][0] * K[1][1] - K[0][1] * K[1][0];
  if (!(det > 0.0))
    return GS_FAIL(err, GS_EINTERNAL, "ges: support stiffness matrix not positive (det %g)",
                   det);
  /* The bearing load Fr pushes the ring; the beams answer with -K u. */
  const double F[2] = {Fr * cos(load_angle), Fr * sin(load_angle)};
  out->u[0] = (K[1][1] * F[0] - K[0][1] * F[1]) / det;
  out->u[1] = (K[0][0] * F[1] - K[1][0] * F[0]) / det;
  out->k_radial = ges_support_radial_stiffness(g, &b);
  out->deflection = hypot(out->u[0], out->u[1]);
  out->travel_margin = 1.0 - out->deflection / g->groove_gap;
  out->stress_max = 0.0;
  out->beam_at_max = 0;
  out->closing_max = 0.0;
  for (int p = 0; p < g->arc_count; p++) {
    const double e = ges_beam_azimuth(g, p);
    double ur, ut; /* the end mapping of the coupling on a rigid ring (no flexure) */
    ges_coupling_end(g->coupling, out->u[0] * cos(e) + out->u[1] * sin(e),
                     -out->u[0] * sin(e) + out->u[1] * cos(e), 0.0, 0.0, &ur, &ut);
    ges_forces f;
    ges_beam_internal(&b, g, ur, ut, &f);
    if (f.stress_max > out->stress_max) {
      out->stress_max = f.stress_max;
      out->beam_at_max = p;
    }
    const double eA = e + b.phi;
    const double cB = ges_groove_closing(ur);
    const double cA = ges_groove_closing(out->u[0] * cos(eA) + out->u[1] * sin(eA));
    if (cB > out->closing_max) out->closing_max = cB;
    if (cA > out->closing_max) out->closing_max = cA;
  }
  return GS_OK;
}
