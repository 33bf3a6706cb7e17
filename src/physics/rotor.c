/*
 * rotor.c - whirl frequencies and critical speeds of the rigid rotor on two
 * isotropic supports (equations and conventions: rotor.h).
 *
 * The root refinement is the Illinois variant of false position inside a
 * bracket, written here rather than taken from GSL's gsl_root_fsolver: the
 * function value comes from an eigen-solve that can fail, and GSL's default
 * error handler aborts on a non-finite function value, where this code
 * must return the failure as a value (STYLE.md).
 */
#include "physics/rotor.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

double rotor_series(double k1, double k2)
{
  if (isinf(k1)) return k2;
  if (isinf(k2)) return k1;
  if (k1 <= 0.0 || k2 <= 0.0) return 0.0;
  return k1 * k2 / (k1 + k2);
}

void rotor_ges_support(const rotor_model *r, double w, double *k, double *c)
{
  if (isinf(r->k_b)) {
    *k = r->k_g;
    *c = r->c_g;
    return;
  }
  const double kb = r->k_b > 0.0 ? r->k_b : 0.0;
  const double S = kb + r->k_g, B = w * r->c_g, den = S * S + B * B;
  if (!(den > 0.0)) {
    *k = 0.0;
    *c = 0.0;
    return;
  }
  /* Z = k_b (k_g + iB)(S - iB) / (S^2 + B^2) */
  *k = kb * (r->k_g * S + B * B) / den;
  *c = kb * kb * r->c_g / den;
}

/* K and C of the complex 2-DOF form (rotor.h) with the supports at w. */
static void support_matrices(const rotor_model *r, double w, double K[2][2], double C[2][2])
{
  double k[2], c[2];
  rotor_ges_support(r, w, &k[0], &c[0]);
  k[1] = r->k_o;
  c[1] = r->c_o;
  memset(K, 0, 4 * sizeof(double));
  memset(C, 0, 4 * sizeof(double));
  for (int i = 0; i < 2; i++) {
    const double a = r->a[i];
    K[0][0] += k[i];
    K[0][1] += k[i] * a;
    K[1][1] += k[i] * a * a;
    C[0][0] += c[i];
    C[0][1] += c[i] * a;
    C[1][1] += c[i] * a * a;
  }
  K[1][0] = K[0][1];
  C[1][0] = C[0][1];
}

static void sort_asc(double *v, int n)
{
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
      double t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
}

gs_status rotor_whirl_at(const rotor_model *r, double speed, rotor_whirl *w, gs_error *err)
{
  memset(w, 0, sizeof *w);
  if (!(r->mass > 0.0) || !(r->I_d > 0.0) || !(r->I_p >= 0.0))
    return gs_error_set(err, GS_EINPUT, "rotor: expected a positive mass and I_d and I_p >= 0, "
                        "found m = %g kg, I_d = %g, I_p = %g kg m^2", r->mass, r->I_d, r->I_p);
  double K[2][2], C[2][2];
  support_matrices(r, speed, K, C);
  const double minv[2] = {1.0 / r->mass, 1.0 / r->I_d};
  /* A (column-major 4 x 4): rows 0-1 q' = v; rows 2-3
   * v' = -M^-1 K q - M^-1 (C - i Omega I_p J) v */
  double complex A[16] = {0};
  A[0 + 4 * 2] = 1.0;
  A[1 + 4 * 3] = 1.0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      A[(2 + i) + 4 * j] = -minv[i] * K[i][j];
      double complex D = C[i][j];
      if (i == 1 && j == 1) D -= CMPLX(0.0, speed * r->I_p);
      A[(2 + i) + 4 * (2 + j)] = -minv[i] * D;
    }
  double complex ev[4], vl[1], vr[1];
  lapack_int info = LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'N', 4, A, 4, ev, vl, 1, vr, 1);
  if (info != 0)
    return gs_error_set(err, GS_ESOLVER, "rotor: LAPACKE_zgeev failed (info %d) at %g rad/s",
                        (int)info, speed);
  for (int i = 0; i < 4; i++) {
    const double im = cimag(ev[i]);
    if (!isfinite(im) || !isfinite(creal(ev[i])))
      return gs_error_set(err, GS_ESOLVER, "rotor: non-finite eigenvalue at %g rad/s", speed);
    if (fabs(im) <= 1e-9 * cabs(ev[i])) continue; /* overdamped: no whirl */
    if (im > 0.0 && w->nforward < ROTOR_MODES) w->forward[w->nforward++] = im;
    else if (im < 0.0 && w->nbackward < ROTOR_MODES) w->backward[w->nbackward++] = -im;
  }
  sort_asc(w->forward, w->nforward);
  sort_asc(w->backward, w->nbackward);
  return GS_OK;
}

/* Undamped synchronous critical speeds at the static support stiffness:
 * K v = W^2 diag(m, I_d - s I_p) v (s = +1 forward, -1 backward); the
 * largest positive W, or 0. */
static double sync_top(const rotor_model *r, double s)
{
  double K[2][2], C[2][2];
  support_matrices(r, 0.0, K, C);
  const double d1 = r->mass, d2 = r->I_d - s * r->I_p;
  const double detK = K[0][0] * K[1][1] - K[0][1] * K[1][0];
  /* d1 d2 L^2 - (K00 d2 + K11 d1) L + det K = 0 */
  const double qa = d1 * d2, qb = -(K[0][0] * d2 + K[1][1] * d1), qc = detK;
  double best = 0.0;
  if (fabs(qa) <= 1e-14 * (fabs(d1 * r->I_d))) {
    if (qb != 0.0 && -qc / qb > 0.0) best = sqrt(-qc / qb);
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double sq = sqrt(disc);
      const double l1 = (-qb + sq) / (2.0 * qa), l2 = (-qb - sq) / (2.0 * qa);
      if (l1 > 0.0) best = fmax(best, sqrt(l1));
      if (l2 > 0.0) best = fmax(best, sqrt(l2));
    }
  }
  return best;
}

double rotor_speed_range(const rotor_model *r, double top_speed)
{
  const double est = fmax(sync_top(r, 1.0), sync_top(r, -1.0));
  return fmax(top_speed, 1.25 * est);
}

/* Frequency of mode `mode` of direction dir (0 forward, 1 backward) minus
 * the speed; *ok = 0 when that mode does not whirl there. */
static gs_status branch(const rotor_model *r, int dir, int mode, double speed, double *f, int *ok,
                        gs_error *err)
{
  rotor_whirl w;
  gs_status st = rotor_whirl_at(r, speed, &w, err);
  if (st != GS_OK) return st;
  const int n = dir == 0 ? w.nforward : w.nbackward;
  const double *v = dir == 0 ? w.forward : w.backward;
  *ok = mode < n;
  *f = *ok ? v[mode] - speed : 0.0;
  return GS_OK;
}

/* The root of branch() in [a, b] (f(a) fa and f(b) fb of opposite signs):
 * Illinois false position, to ROTOR_TOL_REL of b. */
static gs_status refine(const rotor_model *r, int dir, int mode, double a, double fa, double b,
                        double fb, double *root, gs_error *err)
{
  int side = 0;
  for (int it = 0; it < 200; it++) {
    double x = (a * fb - b * fa) / (fb - fa);
    if (!(x > a && x < b)) x = 0.5 * (a + b);
    double fx;
    int ok;
    gs_status st = branch(r, dir, mode, x, &fx, &ok, err);
    if (st != GS_OK) return st;
    if (!ok) { /* the mode stopped whirling inside the bracket: bisect towards the whirling end */
      fx = fa;
    }
    if (fx == 0.0 || b - a <= ROTOR_TOL_REL * b) {
      *root = x;
      return GS_OK;
    }
    if ((fx > 0.0) == (fa > 0.0)) {
      a = x;
      fa = fx;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = x;
      fb = fx;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  *root = 0.5 * (a + b);
  return GS_OK;
}

/* Value of branch (dir, mode) in a whirl w at speed: frequency - speed. */
static int branch_of(const rotor_whirl *w, int dir, int mode, double speed, double *f)
{
  const int n = dir == 0 ? w->nforward : w->nbackward;
  const double *v = dir == 0 ? w->forward : w->backward;
  if (mode >= n) return 0;
  *f = v[mode] - speed;
  return 1;
}

gs_status rotor_critical_speeds(const rotor_model *r, double top_speed, rotor_criticals *c,
                                gs_error *err)
{
  memset(c, 0, sizeof *c);
  const double top = rotor_speed_range(r, top_speed);
  c->speed_max = top;
  if (!(top > 0.0)) return GS_OK;
  rotor_whirl w0, w1;
  gs_status st = rotor_whirl_at(r, 0.0, &w0, err);
  if (st != GS_OK) return st;
  double s0 = 0.0;
  for (int i = 1; i <= ROTOR_GRID; i++) {
    const double s1 = top * (double)i / ROTOR_GRID;
    st = rotor_whirl_at(r, s1, &w1, err);
    if (st != GS_OK) return st;
    for (int dir = 0; dir < 2; dir++)
      for (int mode = 0; mode < ROTOR_MODES; mode++) {
        double f0, f1;
        if (!branch_of(&w0, dir, mode, s0, &f0) || !branch_of(&w1, dir, mode, s1, &f1)) continue;
        if (!((f0 > 0.0 && f1 <= 0.0) || (f0 < 0.0 && f1 >= 0.0))) continue;
        double root = s1;
        if (f1 != 0.0) {
          st = refine(r, dir, mode, s0, f0, s1, f1, &root, err);
          if (st != GS_OK) return st;
        }
        int *n = dir == 0 ? &c->nforward : &c->nbackward;
        double *v = dir == 0 ? c->forward : c->backward;
        if (*n < ROTOR_MAX_CRIT) v[(*n)++] = root;
      }
    w0 = w1;
    s0 = s1;
  }
  sort_asc(c->forward, c->nforward);
  sort_asc(c->backward, c->nbackward);
  return GS_OK;
}

double rotor_margin(const rotor_criticals *c, double speed)
{
  double m = INFINITY;
  for (int i = 0; i < c->nforward; i++) {
    const double s = fabs(c->forward[i] - speed) / speed;
    if (s < m) m = s;
  }
  return m;
}
