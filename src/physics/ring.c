/*
 * ring.c - thin in-plane outer ring: modal properties, modal loads,
 * displacements, and the natural frequencies of the ring on the GES beams
 * (shared/MODEL.md sections 8 and 9; equations and layouts in ring.h).
 *
 * Mass.  The moving mass is the outer ring (bearing.density times the
 * annulus R_or..D/2 of width bearing.width, or ring.outer_ring_mass when
 * that is > 0) plus the GES sleeve (ges.density times the annulus
 * D_i/2..D_i/2 + t_s of width ges.width), which always moves with the ring.
 * The modal masses use the same total spread uniformly over the mean circle,
 * mass_per_length = mass / (2 pi R_m), so M_k = mass_per_length pi R_m
 * (1 + 1/k^2) = (mass/2)(1 + 1/k^2); for the bare ring this is exactly
 * rho A pi R_m (1 + 1/k^2) because pi (R_out^2 - R_or^2) = 2 pi R_m h.
 *
 * Ring-on-beams coupling (ring_supported_modes).  The beam end B_p moves
 * with the sleeve by the ring displacement at eps_p (rigid translation plus
 * w, v of the mean line: thin-ring approximation, the offset of the sleeve
 * from R_m and the clamping moment of the beam on the section rotation are
 * neglected).
 *
 * cos k theta, sin k theta for k = 2..K come from the Chebyshev recurrence
 * c_{k+1} = 2 cos(theta) c_k - c_{k-1} (and likewise for s_k); its rounding
 * error grows linearly in k, ~1e-14 at K = 48.
 */
#include "physics/ring.h"
#include "physics/geometry.h"
#include "base/units.h"
#include "base/alloc.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

const ring_flexure_form ring_flexures[RING_FLEXURE_COUNT] = {
  [RING_MODAL] = {"modal", "modes with inertia"},
  [RING_QUASI_STATIC] = {"quasi_static", "condensed on the contact loads"},
  [RING_RIGID] = {"rigid", ""},
};

const char *ring_flexure_name(int f)
{
  return f >= 0 && f < RING_FLEXURE_COUNT ? ring_flexures[f].name : "?";
}

int ring_mode_count(const gs_params *p)
{
  if (p->ring.flexure == RING_RIGID) return 1;
  if (p->ring.modes < 2) return p->ring.modes; /* 1: rigid ring; < 1: refused */
  const int half = (p->ges.arc_count + 1) / 2;
  int K = p->ring.modes > half ? p->ring.modes : half;
  if (p->ges.coupling == GES_COUPLING_FE) {
    /* the FE-reduced support couples k with k +- n: the basis resolves
     * the beam spacing against the load zone's harmonics up to Z/2 */
    const int kfe = p->ges.arc_count + (p->bearing.roller_count + 1) / 2;
    if (kfe > K) K = kfe;
    if (K > GS_MAX_MODES) K = GS_MAX_MODES;
  }
  return K;
}

/* ring_init and ring_init_model: the ring with K modes. */
static gs_status ring_build(const gs_params *p, int K, ring_modes *r, gs_error *err)
{
  const bearing_params *bp = &p->bearing;
  if (K < 1 || K > GS_MAX_MODES)
    return GS_FAIL(err, GS_EINPUT, "ring: modes K = %d outside 1..%d", K, GS_MAX_MODES);
  if (!(bp->width > 0.0) || !(bp->E > 0.0) || !(bp->density > 0.0))
    return GS_FAIL(err, GS_EINPUT,
                   "ring: width %g m, modulus %g Pa and density %g kg/m^3 must be > 0",
                   bp->width, bp->E, bp->density);
  const double R_or = geometry_outer_raceway_radius(bp);
  const double R_out = 0.5 * bp->outside_diameter;
  const double ts = p->ges.sleeve_thickness > 0.0 ? p->ges.sleeve_thickness : 0.0;
  const double h = R_out - R_or + (p->ring.sleeve_integrated ? ts : 0.0);
  if (!(h > 0.0) || !(R_or > 0.0))
    return GS_FAIL(err, GS_EINPUT,
                   "ring: section thickness h = %g m (outer raceway radius %g m, "
                   "outside radius %g m) must be > 0",
                   h, R_or, R_out);

  r->K = K;
  r->h = h;
  r->b = bp->width;
  r->Rm = R_or + 0.5 * h;
  r->A = r->b * h;
  r->Isec = r->b * h * h * h / 12.0;
  r->E = bp->E;
  r->rho = bp->density;
  r->zeta = p->ring.damping_ratio;

  const double ring_mass = p->ring.outer_ring_mass > 0.0
                               ? p->ring.outer_ring_mass
                               : bp->density * GS_PI * (R_out * R_out - R_or * R_or) * bp->width;
  const double rho_s = p->ges.density > 0.0 ? p->ges.density : bp->density;
  const double Ri = 0.5 * p->ges.bore;
  r->sleeve_mass = ts > 0.0 ? rho_s * GS_PI * ((Ri + ts) * (Ri + ts) - Ri * Ri) * p->ges.width : 0.0;
  r->mass = ring_mass + r->sleeve_mass;
  r->mass_per_length = r->mass / (2.0 * GS_PI * r->Rm);

  for (int k = 0; k <= GS_MAX_MODES; k++) {
    r->M[k] = r->Kk[k] = r->C[k] = r->omega_free[k] = 0.0;
  }
  const double EI = r->E * r->Isec, R3 = r->Rm * r->Rm * r->Rm;
  for (int k = 2; k <= K; k++) {
    const double kk = (double)k * (double)k;
    r->M[k] = r->mass_per_length * GS_PI * r->Rm * (1.0 + 1.0 / kk);
    r->Kk[k] = GS_PI * EI * (kk - 1.0) * (kk - 1.0) / R3;
    r->C[k] = 2.0 * r->zeta * sqrt(r->Kk[k] * r->M[k]);
    r->omega_free[k] = sqrt(r->Kk[k] / r->M[k]);
  }
  return GS_OK;
}

/* Chebyshev step: given (c_{k-1}, s_{k-1}) and (c_k, s_k), advance to k+1. */
typedef struct ring_trig {
  double c0, s0, c1, s1, twoc;
} ring_trig;

static void trig_start(ring_trig *t, double theta)
{
  const double c = cos(theta), s = sin(theta);
  t->twoc = 2.0 * c;
  t->c0 = c; /* k = 1 */
  t->s0 = s;
  t->c1 = 2.0 * c * c - 1.0; /* k = 2 */
  t->s1 = 2.0 * s * c;
}

static void trig_next(ring_trig *t)
{
  const double c2 = t->twoc * t->c1 - t->c0, s2 = t->twoc * t->s1 - t->s0;
  t->c0 = t->c1;
  t->s0 = t->s1;
  t->c1 = c2;
  t->s1 = s2;
}

gs_status ring_init(const gs_params *p, ring_modes *r, gs_error *err)
{
  return ring_build(p, p->ring.flexure == RING_RIGID ? 1 : p->ring.modes, r, err);
}

gs_status ring_init_model(const gs_params *p, ring_modes *r, gs_error *err)
{
  return ring_build(p, ring_mode_count(p), r, err);
}

void ring_modal_load(const ring_modes *r, double theta, double Fr, double Ft, double *Qa,
                     double *Qb)
{
  ring_trig t;
  trig_start(&t, theta);
  for (int k = 2; k <= r->K; k++, trig_next(&t)) {
    const double fk = Ft / (double)k;
    Qa[k] += Fr * t.c1 - fk * t.s1;
    Qb[k] += Fr * t.s1 + fk * t.c1;
  }
}

double ring_radial(const ring_modes *r, const double *a, const double *b, double theta)
{
  double w = 0.0;
  ring_trig t;
  trig_start(&t, theta);
  for (int k = 2; k <= r->K; k++, trig_next(&t)) w += a[k] * t.c1 + b[k] * t.s1;
  return w;
}

double ring_tangential(const ring_modes *r, const double *a, const double *b, double theta)
{
  double v = 0.0;
  ring_trig t;
  trig_start(&t, theta);
  for (int k = 2; k <= r->K; k++, trig_next(&t)) v += (-a[k] * t.s1 + b[k] * t.c1) / (double)k;
  return v;
}

void ring_displacement_state(const ring_modes *r, const double *ym, double theta, double *w,
                             double *v)
{
  double ww = 0.0, vv = 0.0;
  ring_trig t;
  trig_start(&t, theta);
  for (int k = 2; k <= r->K; k++, trig_next(&t)) {
    const double a = ym[4 * (k - 2)], b = ym[4 * (k - 2) + 1];
    ww += a * t.c1 + b * t.s1;
    vv += (-a * t.s1 + b * t.c1) / (double)k;
  }
  if (w) *w = ww;
  if (v) *v = vv;
}

double ring_radial_state(const ring_modes *r, const double *ym, double theta)
{
  double w = 0.0;
  ring_trig t;
  trig_start(&t, theta);
  for (int k = 2; k <= r->K; k++, trig_next(&t))
    w += ym[4 * (k - 2)] * t.c1 + ym[4 * (k - 2) + 1] * t.s1;
  return w;
}

void ring_azimuth_table(const ring_modes *r, int ns, double *tab)
{
  for (int i = 0; i < ns; i++) {
    ring_trig t;
    trig_start(&t, 2.0 * GS_PI * (double)i / (double)ns);
    for (int k = 2; k <= r->K; k++, trig_next(&t)) {
      tab[(size_t)(2 * (k - 2)) * (size_t)ns + (size_t)i] = t.c1;
      tab[(size_t)(2 * (k - 2) + 1) * (size_t)ns + (size_t)i] = t.s1;
    }
  }
}

double ring_flexure_max_state(const ring_modes *r, const double *ym, int ns, const double *tab)
{
  enum { CHUNK = 64 }; /* azimuths summed side by side */
  const int nk = r->K - 1;
  double wmax = 0.0;
  for (int i0 = 0; i0 < ns; i0 += CHUNK) {
    const int nl = ns - i0 < CHUNK ? ns - i0 : CHUNK;
    double w[CHUNK];
    for (int l = 0; l < nl; l++) w[l] = 0.0;
    for (int q = 0; q < nk; q++) {
      const double a = ym[4 * q], b = ym[4 * q + 1];
      const double *restrict c = tab + (size_t)(2 * q) * (size_t)ns + (size_t)i0;
      const double *restrict sn = c + ns;
      for (int l = 0; l < nl; l++) w[l] += a * c[l] + b * sn[l];
    }
    for (int l = 0; l < nl; l++) {
      const double aw = fabs(w[l]);
      wmax = aw > wmax ? aw : wmax;
    }
  }
  return wmax;
}

void ring_modal_load_state(const ring_modes *r, double theta, double Fr, double Ft, double *Q)
{
  ring_trig t;
  trig_start(&t, theta);
  for (int k = 2; k <= r->K; k++, trig_next(&t)) {
    const double fk = Ft / (double)k;
    Q[2 * (k - 2)] += Fr * t.c1 - fk * t.s1;
    Q[2 * (k - 2) + 1] += Fr * t.s1 + fk * t.c1;
  }
}

void ring_modal_rhs(const ring_modes *r, const double *ym, const double *Q, double *ydm)
{
  for (int k = 2; k <= r->K; k++) {
    const double *y = ym + 4 * (k - 2);
    double *d = ydm + 4 * (k - 2);
    const double Qa = Q[2 * (k - 2)], Qb = Q[2 * (k - 2) + 1];
    d[0] = y[2];
    d[1] = y[3];
    d[2] = (Qa - r->C[k] * y[2] - r->Kk[k] * y[0]) / r->M[k];
    d[3] = (Qb - r->C[k] * y[3] - r->Kk[k] * y[1]) / r->M[k];
  }
}

gs_status ring_supported_modes(const ring_modes *r, const ges_params *g, const ges_beam *b,
                               double *freq_Hz, int *count, gs_error *err)
{
  return ring_supported_modes_k(r, g, b, g->coupling, freq_Hz, NULL, count, err);
}

int ring_mode_wave_number(const double *v, ptrdiff_t vs, const double *m, ptrdiff_t ms, int K)
{
  int kb = 1;
  double eb = -1.0;
  for (int k = 1; k <= K; k++) {
    const ptrdiff_t i = 2 * (k - 1);
    const double v0 = v[i * vs], v1 = v[(i + 1) * vs];
    const double e = m[i * ms] * v0 * v0 + m[(i + 1) * ms] * v1 * v1;
    if (e > eb) {
      eb = e;
      kb = k;
    }
  }
  return kb;
}

gs_status ring_supported_modes_k(const ring_modes *r, const ges_params *g, const ges_beam *b,
                                 int coupling, double *freq_Hz, int *k_of, int *count,
                                 gs_error *err)
{
  const int nd = 2 * r->K; /* y, z and (a_k, b_k) for k = 2..K */
  gs_status st = GS_OK;
  double *Km = gs_calloc((size_t)(nd * nd), sizeof *Km);
  double *Mm = gs_calloc((size_t)(nd * nd), sizeof *Mm);
  double *Gr = gs_malloc((size_t)nd * sizeof *Gr);
  double *Gt = gs_malloc((size_t)nd * sizeof *Gt);
  double *lam = gs_malloc((size_t)nd * sizeof *lam);
  *count = 0;
  if (!Km || !Mm || !Gr || !Gt || !lam) {
    st = GS_FAIL(err, GS_ENOMEM, "ring: out of memory for %d x %d eigenproblem", nd, nd);
    goto cleanup;
  }
  /* Column-major, full symmetric. */
  Mm[0] = Mm[nd + 1] = r->mass;
  for (int k = 2; k <= r->K; k++) {
    const int i = 2 * (k - 1);
    Mm[i * nd + i] = Mm[(i + 1) * nd + i + 1] = r->M[k];
    Km[i * nd + i] = Km[(i + 1) * nd + i + 1] = r->Kk[k];
  }
  for (int p = 0; p < g->arc_count; p++) {
    const double e = ges_beam_azimuth(g, p);
    ring_trig t;
    trig_start(&t, e);
    Gr[0] = t.c0;
    Gr[1] = t.s0;
    Gt[0] = -t.s0;
    Gt[1] = t.c0;
    for (int k = 2; k <= r->K; k++, trig_next(&t)) {
      const int i = 2 * (k - 1);
      Gr[i] = t.c1;
      Gr[i + 1] = t.s1;
      Gt[i] = -t.s1 / (double)k;
      Gt[i + 1] = t.c1 / (double)k;
    }
    /* K += G^T K_c G with G = [Gr; Gt], K_c the coupling's beam matrix
     * for the block of row i and column j (ges_coupling_K) */
    double Kt[2][2], Kx[2][2];
    ges_coupling_K(b, coupling, 0, Kt);
    ges_coupling_K(b, coupling, 1, Kx);
    for (int j = 0; j < nd; j++) {
      const double fr = Kt[0][0] * Gr[j] + Kt[0][1] * Gt[j];
      const double ft = Kt[1][0] * Gr[j] + Kt[1][1] * Gt[j];
      const double fxr = Kx[0][0] * Gr[j] + Kx[0][1] * Gt[j];
      const double fxt = Kx[1][0] * Gr[j] + Kx[1][1] * Gt[j];
      for (int i = 0; i < nd; i++)
        Km[j * nd + i] += i < 2 && j < 2 ? Gr[i] * fr + Gt[i] * ft : Gr[i] * fxr + Gt[i] * fxt;
    }
  }
  lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, k_of ? 'V' : 'N', 'U', (lapack_int)nd, Km,
                                  (lapack_int)nd, Mm, (lapack_int)nd, lam);
  if (info != 0) {
    st = GS_FAIL(err, GS_ESOLVER, "ring: LAPACKE_dsygv failed (info %d)", (int)info);
    goto cleanup;
  }
  for (int i = 0; i < nd; i++) freq_Hz[i] = sqrt(lam[i] > 0.0 ? lam[i] : 0.0) / (2.0 * GS_PI);
  if (k_of) {
    /* Km now holds the M-normalised eigenvectors (column m); the masses
     * come from r, since dsygv has overwritten Mm with its Cholesky factor
     * (into Gr, free now) */
    double *md = Gr;
    md[0] = md[1] = r->mass;
    for (int k = 2; k <= r->K; k++) md[2 * (k - 1)] = md[2 * (k - 1) + 1] = r->M[k];
    for (int m = 0; m < nd; m++) k_of[m] = ring_mode_wave_number(Km + m * nd, 1, md, 1, r->K);
  }
  *count = nd;
cleanup:
  gs_free(Km);
  gs_free(Mm);
  gs_free(Gr);
  gs_free(Gt);
  gs_free(lam);
  return st;
}
