/*
 * contact.h - roller-raceway line contact by the slice method
 * (shared/MODEL.md section 4).
 *
 * Sign convention (as everywhere in the project): the approach delta > 0
 * means overlap of the undeformed bodies; contact forces are never tensile.
 * The normal points from the ring centre to the roller centre; this module
 * only returns magnitudes, the caller applies directions.
 *
 * Equations (SI: m, N, Pa):
 *
 *   E' = 2 / [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]          (Hamrock-Dowson)
 *   K_l = 0.356 E' l^(8/9)                               (N/m^(10/9))
 *   whole roller, straight:  Q = K_l delta^(10/9)
 *       = Palmgren's  delta = 3.84e-5 Q^0.9 / l^0.8  (mm, N; steel E' =
 *         226 GPa: the two agree to about 0.3 %, 0.356 being Palmgren's
 *         rounded constant; Harris & Kotzalas, Rolling Bearing Analysis,
 *         5th ed., vol. 1, ch. 6)
 *   slice k of N (width w = l/N from x_a to x_b = x_a + w): its exact
 *   share of the continuous law with the crown taken linear across the
 *   slice, from c_a at x_a to c_b at x_b (node values below), approach
 *   a = delta - c:
 *       q_k = (K_l/l) int_{x_a}^{x_b} <a(x)>^(10/9) dx
 *           = (K_l/N) [P(a_a) - P(a_b)] / (a_a - a_b),
 *       P(a) = (9/19) <a>^(19/9)   (antiderivative of <a>^(10/9)),
 *       dq_k/ddelta = (K_l/N) [<a_a>^(10/9) - <a_b>^(10/9)] / (a_a - a_b),
 *   and for |a_a - a_b| <= 1e-5 (|a_a| + |a_b|) the edge average
 *   (K_l/N) (<a_a>^(10/9) + <a_b>^(10/9))/2 (error ~1e-12 relative; exact
 *   for a_a = a_b).  The formula is symmetric in a and b, so the sign of
 *   the crown slope needs no case.  Both q_k and dq_k/ddelta are
 *   continuous as a slice engages (no stiffness step; docs/validation.md
 *   section 1.3): near first touch q_k ~ <delta - c_min>^(19/9).  One
 *   x^(1/9) per node, shared by the two slices that meet there.
 *   Node values: the chord of c lies above a convex crown (mean excess
 *   ~ c'' w^2/12, an 11 % load deficit at 6 slices), so each node is
 *   lowered by the mean chord excess of its two slices,
 *       e_k = (c(x_a) + c(x_b))/2 - mean_slice c   (Gauss, 8 points),
 *       node_crown_j = c(x_j) - (e_{j-1} + e_j)/2  (e_0, e_{N-1} at ends),
 *   which keeps every slice's mean crown (exactly for a quadratic c; the
 *   centre node of an even N goes slightly negative).  For odd N the
 *   central slice has equal node values: a constant chord at its mean
 *   crown, which engages with the 1/9-power onset of a flat roller.
 *   The slices of a straight roller (c_a = c_b = 0) sum to Palmgren's law
 *   exactly (a slice law K w^(8/9) per slice does not; Gupta, Advanced
 *   Dynamics of Rolling Elements, ch. 2, discusses the same point).
 *   The only approximation left is the chord of the crown across a slice
 *   (error ~ c'' w^2/12 in the mean crown, O(1/N^2)).
 *
 * Crown profiles c(x), x measured from the roller centre, |x| <= l/2,
 * c_e = crown_drop (drop at the roller end x = l/2), u = 2|x|/l:
 *   CROWN_STRAIGHT  c = 0
 *   CROWN_CIRCULAR  flat of length l_f = crown_flat_length in the middle,
 *                   then a circular arc tangent to the flat:
 *                   a = (l - l_f)/2, R_c = (a^2 + c_e^2)/(2 c_e),
 *                   c = R_c - sqrt(R_c^2 - (|x| - l_f/2)^2) for |x| > l_f/2
 *                   (exactly c_e at the end).
 *   CROWN_LOG       Lundberg / Johns-Gohar logarithmic form made finite at
 *                   the end:  c = -A ln(1 - (1 - e^(-c_e/A)) u^2)  with the
 *                   scale A = c_e, i.e.
 *                       c = c_e ln( 1 / (1 - (1 - 1/e) u^2) ),
 *                   c(0) = 0, c(l/2) = c_e exactly, c ~ c_e (1 - 1/e) u^2
 *                   near the centre, steepening towards the end like the
 *                   Johns-Gohar profile (which is infinite at u = 1).
 *   |x| > l/2 is treated as the end value (slices never go there).
 *
 * Normal damping (MODEL.md section 4): total normal force
 *   F = max(0, Q + c_n delta_dot f(delta/smooth)),  c_n = 2 zeta sqrt(k m),
 *   f(t) = 0 (t <= 0), 3t^2 - 2t^3 (0 < t < 1), 1 (t >= 1)   (C1 fade),
 * so F is continuous at delta = 0 (Q -> 0 and f -> 0 there) and never
 * tensile (the clamp max(0, .) acts during fast separation only).
 *
 * All functions are pure: no allocation, no I/O, no globals.
 */
#ifndef GS_CONTACT_H
#define GS_CONTACT_H

#include "physics/params.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* Palmgren's line-contact constant in K_l = CONTACT_PALMGREN E' l^(8/9). */
#define CONTACT_PALMGREN 0.356

/* Effective (plane-strain) modulus E' of two bodies, Pa. */
double contact_eprime(double E1, double nu1, double E2, double nu2);

/* K_l = 0.356 E' l^(8/9) of a line contact of length l (m), N/m^(10/9). */
double contact_line_stiffness(double Eprime, double length);

/* x^(10/9) for x > 0, 0 for x <= 0; *dpow (optional, may be NULL) gets the
 * derivative (10/9) x^(1/9), x^(1/9) by contact_root9. */
double contact_pow109(double x, double *dpow);

/* a^(1/9) for a > 0 (finite), within 3 ulp (tests/test_contact.c checks it
 * against exp(log(a)/9) and the ninth power), without a call: the slice
 * law's power at every node of every contact (model revision 5; before,
 * exp(log(a)/9), 8 ns a pair and 16 % of a run).  With a = 2^e m, m in
 * [1, 2), e = 9q + r, i the top 6 bits of m's fraction, c_i = 1 + (i+1/2)/64
 * and inv_i = fl(1/c_i):
 *   a^(1/9) = 2^q T[r][i] (1 + u)^(1/9),  u = fl(m inv_i) - 1,  |u| < 1/127,
 * T[r][i] = (2^r / inv_i)^(1/9) rounded (scripts/gen_root9.py,
 * contact_root9.c), the last factor its Taylor polynomial of degree 6
 * (remainder below 3e-17).  Subnormal a (below 2.2e-308 m: no physical
 * approach) go through exp(log(a)/9).  Branch-free in the normal range and
 * elementwise, so the same double on every build (no fused operations:
 * -ffp-contract=off). */
extern const double contact_root9_inv[64];
extern const double contact_root9_tab[9 * 64];
/* contact_root9 for a normal a > 0 only (DBL_MIN <= a < inf): no branch,
 * so that loops over nodes vectorise. */
static inline double contact_root9_normal(double a)
{
  uint64_t b;
  memcpy(&b, &a, sizeof b);
  const uint64_t E3 = (b >> 52) + 3u;                  /* e + 1026, 1026 = 9 * 114 */
  const uint64_t qb = (E3 * 7282u) >> 16;              /* floor(E3 / 9) for E3 < 2050 */
  const uint64_t r = E3 - 9u * qb;                     /* q = qb - 114        */
  const uint64_t i = (b >> 46) & 63u;
  const uint64_t mb = (b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull;
  const uint64_t pb = (qb + 909u) << 52;               /* 2^q: q + 1023       */
  double m, p2;
  memcpy(&m, &mb, sizeof m);
  memcpy(&p2, &pb, sizeof p2);
  const double u = m * contact_root9_inv[i] - 1.0;
  /* (1 + u)^(1/9) = sum binom(1/9, k) u^k */
  const double c1 = 1.0 / 9.0, c2 = -4.0 / 81.0, c3 = 68.0 / 2187.0, c4 = -442.0 / 19683.0,
               c5 = 3094.0 / 177147.0, c6 = -68068.0 / 4782969.0;
  const double poly = 1.0 + u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * (c5 + u * c6)))));
  return p2 * (contact_root9_tab[r * 64u + i] * poly);
}

static inline double contact_root9(double a)
{
  if (__builtin_expect(!(a >= 0x1p-1022), 0)) return exp(log(a) / 9.0);
  return contact_root9_normal(a);
}

/* Crown drop c(x) (m) of the roller in b at axial position x (m) from the
 * roller centre; even in x. */
double contact_crown(const bearing_params *b, double x);

typedef struct contact_line {
  int slices;                      /* N_s, 1..GS_MAX_SLICES                */
  double length;                   /* l, m                                 */
  double width;                    /* w = l/N_s, m                         */
  double x[GS_MAX_SLICES];         /* slice centres from roller centre, m  */
  double crown[GS_MAX_SLICES];     /* c(x_k), m                            */
  double Eprime;                   /* E', Pa                               */
  double K;                        /* K_l = 0.356 E' l^(8/9), N/m^(10/9)   */
  /* Crown nodes of the exact slice integral: the slice edges
   * x_j = -l/2 + j w (j = 0..N_s), mirror-symmetric exactly; node_crown
   * is c(x_j) lowered by the mean chord excess (see above). */
  int nodes;                       /* N_s + 1                              */
  double node_x[GS_MAX_SLICES + 2];     /* node positions, m              */
  double node_crown[GS_MAX_SLICES + 2]; /* chord crown at node_x, m       */
  /* 1 / (node_crown_j - node_crown_{j+1}), 1/m (0 where they are equal):
   * the untilted segment's approach difference a_{j+1} - a_j does not
   * depend on delta, so contact_line_load's divided differences multiply
   * by it instead of dividing (relative change ~ eps a / |a_{j+1} - a_j|,
   * the order of the differences' own cancellation). */
  double seg_inv[GS_MAX_SLICES + 2];
  /* 1 when node_crown does not rise from the ends to the centre, so that
   * the untilted slice loads do not fall towards the centre and the
   * central slice carries the most (contact_line_max_slice). */
  int centre_max;
  /* Least node crown, m: the centre approach at which the first node
   * engages.  Negative when the chord correction lowers a node below the
   * profile (the flat centre of a crowned roller: -1.5e-7 m at 4 slices,
   * -8.3e-9 m at 16 for the default log crown), so Q > 0 already for
   * onset < delta <= 0. */
  double onset;
} contact_line;

/* The largest slice load (N) of contact_line_load at approach delta (m):
 * the central slice's, computed as contact_line_load computes it, when
 * c->centre_max, else the largest of all slices.  For the probe's peak
 * pressure, which needs nothing else of the slices. */
double contact_line_max_slice(const contact_line *c, double delta);

/* Fill c for the roller of b with `slices` slices (clamped to
 * 1..GS_MAX_SLICES) and modulus Eprime (Pa).  x[] and crown[] are made
 * exactly mirror-symmetric (x[N-1-k] = -x[k]), which contact_line_load uses
 * to evaluate half the slices. */
void contact_line_init(contact_line *c, const bearing_params *b, int slices,
                       double Eprime);

/* Roller load Q (N) at approach delta (m): sum of the slice loads.
 * *dQ_ddelta (optional) gets dQ/ddelta (N/m); q_slices (optional, length
 * c->slices) gets the slice loads q_k (N). */
double contact_line_load(const contact_line *c, double delta,
                         double *dQ_ddelta, double *q_slices);

/* Tilted contact (spatial model): approach a(x) = delta + tilt x - c(x),
 * tilt (rad) the relative inclination of roller and raceway in the plane of
 * the contact; a(x) is linear across each slice (tilt x exactly, the crown
 * by its chord) and integrated exactly as in contact_line_load.  Returns
 * Q (N); *dQ_ddelta (N/m), *moment (N m) = (K_l/l) int x <a(x)>^(10/9) dx
 * (about the roller centre, positive where +x carries more; exact, with a
 * series form for |a_a - a_b| <= 1e-4 (|a_a| + |a_b|)) and q_slices are
 * optional.  Equals contact_line_load at tilt = 0 (to rounding).  The
 * moment is summed pairwise over mirrored slices (contact_odd_sum), so
 * at tilt = 0 it is 0 exactly. */
double contact_line_load_tilt(const contact_line *c, double delta,
                              double tilt, double *dQ_ddelta, double *moment,
                              double *q_slices);

/* Sum of v[0..n-1] taken pairwise over mirrored slices, (v_0 + v_{n-1}) +
 * (v_1 + v_{n-2}) + .. (+ the central v_{n/2} of an odd n): a sum of
 * per-slice terms odd in x (x_{n-1-k} = -x_k exactly, contact_line_init)
 * is then 0 exactly whenever the rest of each term is mirror-symmetric,
 * e.g. a moment sum x_k q_k of an untilted, aligned contact, whatever the
 * rounding of the terms.  Summing in index order instead leaves a residue
 * of ~1e-16 of the terms, which the spatial model's unstable skew (and its
 * tilt) would amplify (docs/model.md section 12). */
double contact_odd_sum(const double *v, int n);

/* Approach (m) of the deepest node of a contact at centre approach delta
 * (m) and tilt (rad): max_j (delta + tilt x_j - node_crown_j), so that the
 * contact carries load exactly when it is > 0 (contact_line_load and
 * contact_line_load_tilt are 0 otherwise).  At tilt 0 it is delta - onset.
 * This, not delta, is the approach to give contact_damped. */
double contact_line_lead(const contact_line *c, double delta, double tilt);

/* Inverse of contact_line_load: the approach (m) that carries Q (N).
 * Closed form for a straight roller, Newton from above otherwise (monotone
 * convergence: Q(delta) is convex and increasing).  For Q <= 0 returns the
 * largest approach that still carries nothing, the least node crown
 * (0 for a straight roller and for the even crown profiles here). */
double contact_line_approach(const contact_line *c, double Q);

/* Elastic potential (J) of the line contact at approach delta (m) and tilt
 * (rad): V = (K_l/l) int P(delta + tilt x - c(x)) dx with the same chords,
 * so dV/ddelta = contact_line_load_tilt's Q and dV/dtilt its moment. */
double contact_line_potential(const contact_line *c, double delta,
                              double tilt);

/* Total normal force (N, >= 0) of a contact with elastic force Q (N) at
 * approach delta (m), approach rate delta_dot (m/s, > 0 closing), linear
 * stiffness k_lin (N/m, normally dQ/ddelta), effective mass (kg), damping
 * ratio zeta and damping onset width smooth (m; <= 0 means a sharp onset
 * at delta = 0, still continuous because Q(0) = 0).  Zero for delta <= 0:
 * for a line contact pass the lead approach (contact_line_lead), at which
 * Q vanishes; the centre approach is wrong where onset < 0 (the force
 * would jump by Q(0): 1.5 N at 4 slices). */
double contact_damped(double Q, double k_lin, double delta, double delta_dot,
                      double mass, double zeta, double smooth);

/* The C1 fade f(t) used above (0 below 0, 1 above 1, smoothstep between). */
double contact_fade(double t);

#endif
