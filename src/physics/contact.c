/*
 * contact.c - slice-method line contact (shared/MODEL.md section 4); the
 * equations, sources and sign conventions are in contact.h.
 */
#include "physics/contact.h"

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
  const double r = contact_root9(x);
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
  /* Nodes: the slice edges x_j = -l/2 + j w (left half computed, right
   * half mirrored, so the set is exactly even).  Each node value is the
   * crown lowered by the chord excess of its slices (contact.h):
   *   e_k = (c(x_k) + c(x_{k+1}))/2 - mean_k c   (Gauss, 8 points/slice),
   *   node_crown_j = c(x_j) - (e_{j-1} + e_j)/2   (one-sided at the ends),
   * so the chords keep the slice means of c (exactly for a quadratic c). */
  static const double gx[4] = {0.1834346424956498, 0.5255324099163290,
                               0.7966664774136267, 0.9602898564975363};
  static const double gw[4] = {0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};
  const int nodes = slices + 1;
  const int Hn = slices / 2;                   /* last left-half node      */
  c->nodes = nodes;
  for (int j = 0; j < GS_MAX_SLICES + 2; ++j) {
    c->node_x[j] = 0.0;
    c->node_crown[j] = 0.0;
  }
  double ex_prev = 0.0;
  for (int j = 0; j <= Hn; ++j) {
    const double xj = 2 * j == slices ? 0.0
                                      : -0.5 * c->length + (double)j * c->width;
    const double cj = contact_crown(b, xj);
    /* excess of slice j (to the right of node j), by symmetry that of
     * slice N-1-j; the central slice of an odd N is slice Hn */
    double ex = 0.0;
    if (j < slices) {
      const double xm = xj + 0.5 * c->width, hw = 0.5 * c->width;
      double mean = 0.0;
      for (int g = 0; g < 4; ++g)
        mean += 0.5 * gw[g] *
                (contact_crown(b, xm - hw * gx[g]) +
                 contact_crown(b, xm + hw * gx[g]));
      ex = 0.5 * (cj + contact_crown(b, xj + c->width)) - mean;
    }
    double e;
    if (j == 0)
      e = ex;
    else if (2 * j == slices)                  /* centre node, even N      */
      e = ex_prev;                             /* both sides: mirror       */
    else
      e = 0.5 * (ex_prev + ex);
    ex_prev = ex;
    c->node_x[j] = xj;
    c->node_crown[j] = cj - e;
    c->node_x[nodes - 1 - j] = -xj;
    c->node_crown[nodes - 1 - j] = cj - e;
  }
  for (int j = 0; j < GS_MAX_SLICES + 2; ++j) {
    const double dc = j + 1 < nodes ? c->node_crown[j] - c->node_crown[j + 1] : 0.0;
    c->seg_inv[j] = dc != 0.0 ? 1.0 / dc : 0.0;
  }
  c->centre_max = 1;
  for (int j = 0; j < Hn; ++j)
    if (c->node_crown[j + 1] > c->node_crown[j])
      c->centre_max = 0;
  c->onset = c->node_crown[0];
  for (int j = 1; j < nodes; ++j)
    if (c->node_crown[j] < c->onset)
      c->onset = c->node_crown[j];
}

double contact_line_lead(const contact_line *c, double delta, double tilt)
{
  if (tilt == 0.0)
    return delta - c->onset;
  double lead = delta + tilt * c->node_x[0] - c->node_crown[0];
  for (int j = 1; j < c->nodes; ++j) {
    const double a = delta + tilt * c->node_x[j] - c->node_crown[j];
    if (a > lead)
      lead = a;
  }
  return lead;
}

/* One node of the exact slice integral at approach a (m):
 * G = <a>^(10/9), D = dG/da = (10/9) <a>^(1/9), P = (9/19) <a>^(19/9)
 * (int G da), U = (9/28) <a>^(28/9) (int a G da).  One contact_root9. */
typedef struct node_val {
  double a;                        /* approach, m                          */
  double G;                        /* m^(10/9)                             */
  double D;                        /* m^(1/9)                              */
  double P;                        /* m^(19/9)                             */
  double U;                        /* m^(28/9)                             */
} node_val;

static void node_eval(double a, node_val *v)
{
  v->a = a;
  if (!(a > 0.0)) {
    v->G = v->D = v->P = v->U = 0.0;
    return;
  }
  const double r = contact_root9(a);
  v->G = a * r;
  v->D = (10.0 / 9.0) * r;
  v->P = (9.0 / 19.0) * a * v->G;
  v->U = (9.0 / 28.0) * a * a * v->G;
}

/* Relative width of a segment's approach range below which the edge
 * averages replace the divided differences (cancellation ~ eps/t against
 * the averages' error ~ t^2: balanced near eps^(1/3)). */
#define CONTACT_SEG_TOL 1e-5
#define CONTACT_MOM_TOL 1e-4

/* Means over a segment with the approach linear from L->a to R->a:
 * *mG = mean <a>^(10/9), *mD = mean d<a>^(10/9)/da. */
static void seg_mean(const node_val *L, const node_val *R, double *mG,
                     double *mD)
{
  const double d = R->a - L->a;
  if (fabs(d) > CONTACT_SEG_TOL * (fabs(L->a) + fabs(R->a))) {
    *mG = (R->P - L->P) / d;
    *mD = (R->G - L->G) / d;
  } else {
    *mG = 0.5 * (L->G + R->G);
    *mD = 0.5 * (L->D + R->D);
  }
}

/* (1/w) int xi <a>^(10/9) dx over a segment of width w (m), xi from the
 * segment centre; mD its mean slope from seg_mean. */
static double seg_moment(const node_val *L, const node_val *R, double w,
                         double mD)
{
  const double d = R->a - L->a;
  if (fabs(d) > CONTACT_MOM_TOL * (fabs(L->a) + fabs(R->a))) {
    const double am = 0.5 * (L->a + R->a);
    return w * ((R->U - L->U) - am * (R->P - L->P)) / (d * d);
  }
  return w * d * mD / 12.0;                    /* linear G across it       */
}

double contact_line_load(const contact_line *c, double delta,
                         double *dQ_ddelta, double *q_slices)
{
  /* Nodes and crown are exactly mirror-symmetric (contact_line_init), so
   * slices k and N-1-k carry the same load: walk the left half of the
   * nodes, each node evaluated once and shared by its two slices.  The
   * central slice of an odd N has equal end values (a constant chord).
   * First the node values (G, D, P of node_eval) in a branch-free pass,
   * then the segments. */
  const int n = c->slices, h = n / 2;
  const double f = c->K / (double)n;           /* (w/l) K_l                */
  double a[GS_MAX_SLICES / 2 + 2], G[GS_MAX_SLICES / 2 + 2], D[GS_MAX_SLICES / 2 + 2],
      P[GS_MAX_SLICES / 2 + 2];
  for (int j = 0; j <= h; ++j) {
    const double aj = delta - c->node_crown[j];
    /* below 2^-1000 m (and out of contact) the node carries nothing: its
     * load would be below 1e-330 N */
    const int on = aj > 0x1p-1000;
    const double r = contact_root9_normal(on ? aj : 1.0);
    const double g = on ? aj * r : 0.0;
    a[j] = aj;
    G[j] = g;
    D[j] = on ? (10.0 / 9.0) * r : 0.0;
    P[j] = (9.0 / 19.0) * aj * g;
  }
  double Q = 0.0, dQ = 0.0;
  for (int j = 0; j < h; ++j) {
    const double d = a[j + 1] - a[j];
    double mG, mD;
    if (fabs(d) > CONTACT_SEG_TOL * (fabs(a[j]) + fabs(a[j + 1]))) {
      mG = (P[j + 1] - P[j]) * c->seg_inv[j];
      mD = (G[j + 1] - G[j]) * c->seg_inv[j];
    } else {
      mG = 0.5 * (G[j] + G[j + 1]);
      mD = 0.5 * (D[j] + D[j + 1]);
    }
    const double q = f * mG;
    Q += 2.0 * q;
    dQ += 2.0 * f * mD;
    if (q_slices)
      q_slices[j] = q_slices[n - 1 - j] = q;
  }
  if (n % 2) {
    const double q = f * G[h];
    Q += q;
    dQ += f * D[h];
    if (q_slices)
      q_slices[h] = q;
  }
  if (dQ_ddelta)
    *dQ_ddelta = dQ;
  return Q;
}

/* The node values of contact_line_load's first pass at node j. */
static void node_vals(const contact_line *c, double delta, int j, double *a, double *G, double *P,
                      double *D)
{
  const double aj = delta - c->node_crown[j];
  const int on = aj > 0x1p-1000;
  const double r = contact_root9_normal(on ? aj : 1.0);
  const double g = on ? aj * r : 0.0;
  *a = aj;
  *G = g;
  *D = on ? (10.0 / 9.0) * r : 0.0;
  *P = (9.0 / 19.0) * aj * g;
}

double contact_line_max_slice(const contact_line *c, double delta)
{
  const int n = c->slices, h = n / 2;
  const double f = c->K / (double)n;
  if (!c->centre_max) {
    double q[GS_MAX_SLICES];
    (void)contact_line_load(c, delta, NULL, q);
    double qmax = 0.0;
    for (int k = 0; k < n; k++) qmax = fmax(qmax, q[k]);
    return qmax;
  }
  double aR, GR, PR, DR;
  node_vals(c, delta, h, &aR, &GR, &PR, &DR);
  if (n % 2) return f * GR;                    /* the central slice        */
  double aL, GL, PL, DL;
  node_vals(c, delta, h - 1, &aL, &GL, &PL, &DL);
  const double d = aR - aL;
  const double mG = fabs(d) > CONTACT_SEG_TOL * (fabs(aL) + fabs(aR))
                        ? (PR - PL) * c->seg_inv[h - 1]
                        : 0.5 * (GL + GR);
  return fmax(f * mG, 0.0);
}

double contact_odd_sum(const double *v, int n)
{
  double sum = 0.0;
  for (int k = 0; k < n / 2; ++k)
    sum += v[k] + v[n - 1 - k];
  if (n % 2)
    sum += v[n / 2];
  return sum;
}

double contact_line_load_tilt(const contact_line *c, double delta,
                              double tilt, double *dQ_ddelta, double *moment,
                              double *q_slices)
{
  const int n = c->slices;
  const double f = c->K / (double)n, w = c->width;
  double Q = 0.0, dQ = 0.0, mk[GS_MAX_SLICES];
  node_val L, R;
  node_eval(delta + tilt * c->node_x[0] - c->node_crown[0], &L);
  for (int k = 0; k < n; ++k) {
    node_eval(delta + tilt * c->node_x[k + 1] - c->node_crown[k + 1], &R);
    double mG, mD;
    seg_mean(&L, &R, &mG, &mD);
    const double q = f * mG;
    Q += q;
    dQ += f * mD;
    mk[k] = f * (c->x[k] * mG + seg_moment(&L, &R, w, mD));
    if (q_slices)
      q_slices[k] = q;
    L = R;
  }
  if (dQ_ddelta)
    *dQ_ddelta = dQ;
  if (moment)
    *moment = contact_odd_sum(mk, n);
  return Q;
}

double contact_line_potential(const contact_line *c, double delta,
                              double tilt)
{
  const double f = c->K / (double)c->slices;
  double V = 0.0;
  node_val L, R;
  node_eval(delta + tilt * c->node_x[0] - c->node_crown[0], &L);
  for (int k = 0; k < c->slices; ++k) {
    node_eval(delta + tilt * c->node_x[k + 1] - c->node_crown[k + 1], &R);
    const double d = R.a - L.a;
    /* mean of P over the slice: int P da = (9/19) U */
    V += f * (fabs(d) > CONTACT_SEG_TOL * (fabs(L.a) + fabs(R.a))
                  ? (9.0 / 19.0) * (R.U - L.U) / d
                  : 0.5 * (L.P + R.P));
    L = R;
  }
  return V;
}

double contact_line_approach(const contact_line *c, double Q)
{
  double cmax = c->node_crown[0];
  for (int j = 1; j < c->nodes; ++j)
    if (c->node_crown[j] > cmax)
      cmax = c->node_crown[j];
  if (!(Q > 0.0))
    return c->onset;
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
