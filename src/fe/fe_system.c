/*
 * fe_system.c - Q9 plane-stress element matrices, the assembled stiffness
 * over the free dofs factorised by CHOLMOD, static solves with prescribed
 * displacements, the lowest modes by ARPACK (dsaupd / dseupd, mode 3:
 * shift-invert about sigma = 0, OP = K^-1 M, B = M), and the element-level
 * products the analyses need (M x, K u for reactions, body forces, edge
 * tractions, the field at a point, von Mises stresses).
 *
 * The element matrices are kept (18 x 18 stiffness, 9 x 9 scalar mass per
 * element): M x and the reactions are element sums, so the mass matrix is
 * never assembled.  CHOLMOD's own printing is off (print = 0, no error
 * handler): its status is read and turned into a gs_error.
 */
#include "fe/fe.h"
#include "base/alloc.h"
#include "base/units.h"

#include <arpack/arpack.h>
#include <cholmod.h>
#include <math.h>
#include <string.h>

typedef struct fe_chol {
  cholmod_common c;
  cholmod_factor *L;
  int started;
} fe_chol;

static const double gp3[3] = {-0.774596669241483377035853, 0.0, 0.774596669241483377035853};
static const double gw3[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

/* 1-D quadratic Lagrange at -1, 0, 1 and derivatives. */
static void lag2(double s, double L[3], double dL[3])
{
  L[0] = 0.5 * s * (s - 1.0);
  L[1] = 1.0 - s * s;
  L[2] = 0.5 * s * (s + 1.0);
  dL[0] = s - 0.5;
  dL[1] = -2.0 * s;
  dL[2] = s + 0.5;
}

static void q9_shape(double xi, double eta, double N[9], double Nxi[9], double Neta[9])
{
  double La[3], dLa[3], Lb[3], dLb[3];
  lag2(xi, La, dLa);
  lag2(eta, Lb, dLb);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      N[3 * a + b] = La[a] * Lb[b];
      Nxi[3 * a + b] = dLa[a] * Lb[b];
      Neta[3 * a + b] = La[a] * dLb[b];
    }
}

/* Cartesian derivatives of the shape functions of element nodes (x, y) at
 * (xi, eta); returns det J (> 0 for the mesh's orientation). */
static double q9_deriv(const double x[9], const double y[9], double xi, double eta, double N[9],
                       double Nx[9], double Ny[9])
{
  double Nxi[9], Neta[9];
  q9_shape(xi, eta, N, Nxi, Neta);
  double xx = 0, yx = 0, xe = 0, ye = 0;
  for (int i = 0; i < 9; i++) {
    xx += Nxi[i] * x[i];
    yx += Nxi[i] * y[i];
    xe += Neta[i] * x[i];
    ye += Neta[i] * y[i];
  }
  const double det = xx * ye - yx * xe;
  for (int i = 0; i < 9; i++) {
    Nx[i] = (ye * Nxi[i] - yx * Neta[i]) / det;
    Ny[i] = (-xe * Nxi[i] + xx * Neta[i]) / det;
  }
  return det;
}

static void plane_stress_D(const fe_material *m, double D[3][3])
{
  const double c = m->E / (1.0 - m->nu * m->nu);
  D[0][0] = D[1][1] = c;
  D[0][1] = D[1][0] = c * m->nu;
  D[0][2] = D[1][2] = D[2][0] = D[2][1] = 0.0;
  D[2][2] = c * 0.5 * (1.0 - m->nu);
}

static void element_xy(const fe_mesh *m, int e, double x[9], double y[9])
{
  for (int i = 0; i < 9; i++) {
    x[i] = m->x[m->conn[9 * e + i]];
    y[i] = m->y[m->conn[9 * e + i]];
  }
}

static void element_matrices(const fe_mesh *m, int e, const fe_material *mat, double *Ke,
                             double *Me)
{
  double x[9], y[9], D[3][3];
  element_xy(m, e, x, y);
  plane_stress_D(mat, D);
  memset(Ke, 0, 324 * sizeof *Ke);
  memset(Me, 0, 81 * sizeof *Me);
  for (int gi = 0; gi < 3; gi++)
    for (int gj = 0; gj < 3; gj++) {
      double N[9], Nx[9], Ny[9];
      const double det = q9_deriv(x, y, gp3[gi], gp3[gj], N, Nx, Ny);
      const double w = gw3[gi] * gw3[gj] * det * mat->thickness;
      for (int i = 0; i < 9; i++) {
        /* D B for the two dofs of node i: B columns (Nx, 0, Ny), (0, Ny, Nx) */
        double DBx[3], DBy[3];
        for (int r = 0; r < 3; r++) {
          DBx[r] = D[r][0] * Nx[i] + D[r][2] * Ny[i];
          DBy[r] = D[r][1] * Ny[i] + D[r][2] * Nx[i];
        }
        for (int j = 0; j < 9; j++) {
          /* B_j^T (D B_i) */
          Ke[(2 * j) * 18 + 2 * i] += w * (Nx[j] * DBx[0] + Ny[j] * DBx[2]);
          Ke[(2 * j) * 18 + 2 * i + 1] += w * (Nx[j] * DBy[0] + Ny[j] * DBy[2]);
          Ke[(2 * j + 1) * 18 + 2 * i] += w * (Ny[j] * DBx[1] + Nx[j] * DBx[2]);
          Ke[(2 * j + 1) * 18 + 2 * i + 1] += w * (Ny[j] * DBy[1] + Nx[j] * DBy[2]);
          Me[9 * j + i] += w * mat->rho * N[i] * N[j];
        }
      }
    }
}

void fe_system_destroy(fe_system *s)
{
  if (!s) return;
  fe_chol *ch = s->chol;
  if (ch) {
    if (ch->started) {
      cholmod_free_factor(&ch->L, &ch->c);
      cholmod_finish(&ch->c);
    }
    gs_free(ch);
  }
  gs_free(s->Ke);
  gs_free(s->Me);
  gs_free(s->eq);
  memset(s, 0, sizeof *s);
}

static gs_status material_check(const fe_material mat[FE_REGION_COUNT], const fe_mesh *m,
                                gs_error *err)
{
  for (int e = 0; e < m->nelem; e++) {
    const fe_material *q = &mat[m->ereg[e]];
    if (!(q->E > 0.0) || !(q->nu > -1.0 && q->nu < 0.5) || !(q->rho > 0.0) ||
        !(q->thickness > 0.0))
      return GS_FAIL(err, GS_EINPUT,
                     "fe: region %d: E %g Pa, nu %g, density %g kg/m^3, thickness %g m", m->ereg[e],
                     q->E, q->nu, q->rho, q->thickness);
  }
  return GS_OK;
}

gs_status fe_system_create(fe_system *s, const fe_mesh *m, const fe_material mat[FE_REGION_COUNT],
                           const unsigned char *constrained, double shift, gs_error *err)
{
  memset(s, 0, sizeof *s);
  s->shift = shift;
  s->mesh = m;
  memcpy(s->mat, mat, sizeof s->mat);
  gs_status st = material_check(mat, m, err);
  if (st != GS_OK) return st;
  s->ndof = 2 * m->nnode;
  s->Ke = gs_malloc((size_t)m->nelem * 324 * sizeof *s->Ke);
  s->Me = gs_malloc((size_t)m->nelem * 81 * sizeof *s->Me);
  s->eq = gs_malloc((size_t)s->ndof * sizeof *s->eq);
  fe_chol *ch = gs_calloc(1, sizeof *ch);
  s->chol = ch;
  if (!s->Ke || !s->Me || !s->eq || !ch) {
    fe_system_destroy(s);
    return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d elements", m->nelem);
  }
  for (int e = 0; e < m->nelem; e++)
    element_matrices(m, e, &mat[m->ereg[e]], s->Ke + (size_t)e * 324, s->Me + (size_t)e * 81);
  int neq = 0;
  for (int d = 0; d < s->ndof; d++) s->eq[d] = constrained && constrained[d] ? -1 : neq++;
  s->neq = neq;
  if (neq == 0) {
    fe_system_destroy(s);
    return GS_FAIL(err, GS_EINPUT, "fe: every degree of freedom is constrained");
  }

  cholmod_start(&ch->c);
  ch->started = 1;
  ch->c.print = 0;
  ch->c.error_handler = NULL;
  /* upper triangle, by equation numbers */
  size_t nz = 0;
  for (int e = 0; e < m->nelem; e++)
    for (int i = 0; i < 18; i++) {
      const int qi = s->eq[2 * m->conn[9 * e + i / 2] + i % 2];
      if (qi < 0) continue;
      for (int j = 0; j < 18; j++) {
        const int qj = s->eq[2 * m->conn[9 * e + j / 2] + j % 2];
        if (qj >= qi) nz++;
      }
    }
  cholmod_triplet *T = cholmod_allocate_triplet((size_t)neq, (size_t)neq, nz, 1, CHOLMOD_REAL,
                                                &ch->c);
  if (!T) {
    fe_system_destroy(s);
    return GS_FAIL(err, GS_ENOMEM, "fe: CHOLMOD could not allocate %zu entries", nz);
  }
  int *Ti = T->i, *Tj = T->j;
  double *Tx = T->x;
  size_t k = 0;
  for (int e = 0; e < m->nelem; e++) {
    const double *Ke = s->Ke + (size_t)e * 324;
    for (int i = 0; i < 18; i++) {
      const int qi = s->eq[2 * m->conn[9 * e + i / 2] + i % 2];
      if (qi < 0) continue;
      for (int j = 0; j < 18; j++) {
        const int qj = s->eq[2 * m->conn[9 * e + j / 2] + j % 2];
        if (qj < qi) continue;
        Ti[k] = qi;
        Tj[k] = qj;
        Tx[k] = Ke[i * 18 + j];
        if (shift != 0.0 && i % 2 == j % 2)
          Tx[k] -= shift * s->Me[(size_t)e * 81 + 9 * (size_t)(i / 2) + (size_t)(j / 2)];
        k++;
      }
    }
  }
  T->nnz = k;
  cholmod_sparse *K = cholmod_triplet_to_sparse(T, nz, &ch->c);
  cholmod_free_triplet(&T, &ch->c);
  if (!K) {
    fe_system_destroy(s);
    return GS_FAIL(err, GS_ENOMEM, "fe: CHOLMOD could not build the sparse stiffness");
  }
  ch->L = cholmod_analyze(K, &ch->c);
  int ok = ch->L && cholmod_factorize(K, ch->L, &ch->c);
  const int status = ch->c.status;
  const int minor = ch->L ? (int)ch->L->minor : -1;
  cholmod_free_sparse(&K, &ch->c);
  if (!ok || status == CHOLMOD_OUT_OF_MEMORY) {
    fe_system_destroy(s);
    return GS_FAIL(err, GS_ENOMEM, "fe: CHOLMOD could not factorise (%d equations, status %d)", neq,
                   status);
  }
  if (status == CHOLMOD_NOT_POSDEF || minor < neq) {
    fe_system_destroy(s);
    return GS_FAIL(err, GS_ESOLVER,
                   "fe: the stiffness is not positive definite (equation %d of %d): part of the "
                   "mesh is not held",
                   minor, neq);
  }
  return GS_OK;
}

/* y = K^-1 b over the equations (b, y neq long; may alias). */
static gs_status chol_solve(const fe_system *s, const double *b, double *y, gs_error *err)
{
  fe_chol *ch = s->chol;
  cholmod_dense B = {0};
  B.nrow = B.nzmax = B.d = (size_t)s->neq;
  B.ncol = 1;
  B.x = (void *)b;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, ch->L, &B, &ch->c);
  if (!X) return GS_FAIL(err, GS_ENOMEM, "fe: CHOLMOD solve failed (status %d)", ch->c.status);
  memcpy(y, X->x, (size_t)s->neq * sizeof *y);
  cholmod_free_dense(&X, &ch->c);
  return GS_OK;
}

gs_status fe_system_solve(const fe_system *s, const double *f, const double *up, double *u,
                          double *reaction, gs_error *err)
{
  const fe_mesh *m = s->mesh;
  double *b = gs_malloc((size_t)s->neq * sizeof *b);
  if (!b) return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d equations", s->neq);
  for (int d = 0; d < s->ndof; d++)
    if (s->eq[d] >= 0) b[s->eq[d]] = f ? f[d] : 0.0;
  if (up)
    for (int e = 0; e < m->nelem; e++) {
      const double *Ke = s->Ke + (size_t)e * 324;
      for (int j = 0; j < 18; j++) {
        const int dj = 2 * m->conn[9 * e + j / 2] + j % 2;
        if (s->eq[dj] >= 0 || up[dj] == 0.0) continue;
        for (int i = 0; i < 18; i++) {
          const int di = 2 * m->conn[9 * e + i / 2] + i % 2;
          if (s->eq[di] >= 0) b[s->eq[di]] -= Ke[i * 18 + j] * up[dj];
        }
      }
    }
  gs_status st = chol_solve(s, b, b, err);
  if (st == GS_OK) {
    for (int d = 0; d < s->ndof; d++) u[d] = s->eq[d] >= 0 ? b[s->eq[d]] : (up ? up[d] : 0.0);
    if (reaction) {
      for (int d = 0; d < s->ndof; d++) reaction[d] = 0.0;
      for (int e = 0; e < m->nelem; e++) {
        const double *Ke = s->Ke + (size_t)e * 324;
        for (int i = 0; i < 18; i++) {
          const int di = 2 * m->conn[9 * e + i / 2] + i % 2;
          if (s->eq[di] >= 0) continue;
          double r = 0.0;
          for (int j = 0; j < 18; j++) r += Ke[i * 18 + j] * u[2 * m->conn[9 * e + j / 2] + j % 2];
          reaction[di] += r;
        }
      }
      if (f)
        for (int d = 0; d < s->ndof; d++)
          if (s->eq[d] < 0) reaction[d] -= f[d];
    }
  }
  gs_free(b);
  return st;
}

/* y = M x over the equations (x, y neq long, distinct). */
static void mass_mult(const fe_system *s, const double *x, double *y)
{
  const fe_mesh *m = s->mesh;
  for (int q = 0; q < s->neq; q++) y[q] = 0.0;
  for (int e = 0; e < m->nelem; e++) {
    const double *Me = s->Me + (size_t)e * 81;
    int eqx[9], eqy[9];
    double xx[9], xy[9];
    for (int j = 0; j < 9; j++) {
      const int n = m->conn[9 * e + j];
      eqx[j] = s->eq[2 * n];
      eqy[j] = s->eq[2 * n + 1];
      xx[j] = eqx[j] >= 0 ? x[eqx[j]] : 0.0;
      xy[j] = eqy[j] >= 0 ? x[eqy[j]] : 0.0;
    }
    for (int i = 0; i < 9; i++) {
      double sx = 0.0, sy = 0.0;
      for (int j = 0; j < 9; j++) {
        sx += Me[9 * i + j] * xx[j];
        sy += Me[9 * i + j] * xy[j];
      }
      if (eqx[i] >= 0) y[eqx[i]] += sx;
      if (eqy[i] >= 0) y[eqy[i]] += sy;
    }
  }
}

gs_status fe_system_modes(const fe_system *s, int nev, double *lambda, double *vec, int *found,
                          gs_error *err)
{
  const int n = s->neq;
  *found = 0;
  if (nev < 1 || nev >= n - 1)
    return GS_FAIL(err, GS_EINPUT, "fe: %d modes asked of %d equations", nev, n);
  int ncv = 2 * nev + 20;
  if (ncv > n) ncv = n;
  const int lworkl = ncv * (ncv + 8);
  double *resid = gs_malloc((size_t)n * sizeof *resid);
  double *V = gs_malloc((size_t)n * (size_t)ncv * sizeof *V);
  double *workd = gs_malloc((size_t)(3 * n) * sizeof *workd);
  double *workl = gs_malloc((size_t)lworkl * sizeof *workl);
  double *tmp = gs_malloc((size_t)n * sizeof *tmp);
  double *d = gs_malloc((size_t)nev * sizeof *d);
  double *Z = gs_malloc((size_t)n * (size_t)nev * sizeof *Z);
  int *select = gs_calloc((size_t)ncv, sizeof *select);
  int *order = gs_malloc((size_t)nev * sizeof *order);
  gs_status st = GS_OK;
  if (!resid || !V || !workd || !workl || !tmp || !d || !Z || !select || !order) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d modes of %d equations", nev, n);
    goto cleanup;
  }
  /* a fixed start vector (ARPACK's own random one changes from call to
   * call within a process) */
  for (int i = 0; i < n; i++) resid[i] = 1.0 + 0.5 * sin(0.7548776662466927 * (double)(i + 1));
  int ido = 0, info = 1;
  int iparam[11] = {0}, ipntr[14] = {0};
  iparam[0] = 1;    /* exact shifts */
  iparam[2] = 3000; /* iterations */
  iparam[6] = 3;    /* shift-invert */
  /* relative, on the Ritz values of OP; the lowest fixed-interface
   * frequency of the default design comes out of a one-mode and a 96-mode
   * solve 3e-6 apart (14486.40 against 14486.35 Hz): far inside the mesh
   * error */
  const double tol = 1e-7;
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, tol, resid, ncv, V, n, iparam, ipntr, workd, workl, lworkl,
             &info);
    double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
    if (ido == -1) {
      mass_mult(s, x, tmp);
      if ((st = chol_solve(s, tmp, y, err)) != GS_OK) goto cleanup;
    } else if (ido == 1) {
      if ((st = chol_solve(s, workd + ipntr[2] - 1, y, err)) != GS_OK) goto cleanup;
    } else if (ido == 2) {
      mass_mult(s, x, y);
    } else break;
  }
  if (info < 0 || (info != 0 && info != 1)) {
    st = GS_FAIL(err, GS_ESOLVER, "fe: ARPACK dsaupd failed (info %d)", info);
    goto cleanup;
  }
  dseupd_c(1, "A", select, d, Z, n, s->shift, "G", n, "LM", nev, tol, resid, ncv, V, n, iparam, ipntr,
           workd, workl, lworkl, &info);
  if (info != 0) {
    st = GS_FAIL(err, GS_ESOLVER, "fe: ARPACK dseupd failed (info %d)", info);
    goto cleanup;
  }
  int nconv = iparam[4];
  if (nconv > nev) nconv = nev;
  for (int i = 0; i < nconv; i++) order[i] = i;
  for (int i = 1; i < nconv; i++) /* insertion sort, ascending lambda */
    for (int j = i; j > 0 && d[order[j]] < d[order[j - 1]]; j--) {
      const int t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
  for (int i = 0; i < nconv; i++) {
    const double *z = Z + (size_t)order[i] * (size_t)n;
    double big = 0.0;
    for (int q = 0; q < n; q++)
      if (fabs(z[q]) > fabs(big)) big = z[q];
    const double sign = big < 0.0 ? -1.0 : 1.0;
    lambda[i] = d[order[i]];
    double *v = vec + (size_t)i * (size_t)s->ndof;
    for (int q = 0; q < s->ndof; q++) v[q] = s->eq[q] >= 0 ? sign * z[s->eq[q]] : 0.0;
  }
  *found = nconv;
cleanup:
  gs_free(resid);
  gs_free(V);
  gs_free(workd);
  gs_free(workl);
  gs_free(tmp);
  gs_free(d);
  gs_free(Z);
  gs_free(select);
  gs_free(order);
  return st;
}

double fe_mass_mean(const fe_system *s, unsigned mask, const double *u, double out[2])
{
  const fe_mesh *m = s->mesh;
  double mass = 0.0, sx = 0.0, sy = 0.0;
  for (int e = 0; e < m->nelem; e++) {
    if (!(mask & FE_MASK(m->ereg[e]))) continue;
    const double *Me = s->Me + (size_t)e * 81;
    for (int j = 0; j < 9; j++) {
      double col = 0.0;
      for (int i = 0; i < 9; i++) col += Me[9 * i + j];
      const int n = m->conn[9 * e + j];
      mass += col;
      if (u) {
        sx += col * u[2 * n];
        sy += col * u[2 * n + 1];
      }
    }
  }
  if (out) {
    out[0] = mass > 0.0 ? sx / mass : 0.0;
    out[1] = mass > 0.0 ? sy / mass : 0.0;
  }
  return mass;
}

void fe_body_force(const fe_system *s, unsigned mask, double ax, double ay, double *f)
{
  const fe_mesh *m = s->mesh;
  for (int e = 0; e < m->nelem; e++) {
    if (!(mask & FE_MASK(m->ereg[e]))) continue;
    const double *Me = s->Me + (size_t)e * 81;
    for (int i = 0; i < 9; i++) {
      double row = 0.0;
      for (int j = 0; j < 9; j++) row += Me[9 * i + j];
      const int n = m->conn[9 * e + i];
      f[2 * n] += row * ax;
      f[2 * n + 1] += row * ay;
    }
  }
}

static const double gl5x[5] = {-0.906179845938663992797627, -0.538469310105683091036314, 0.0,
                               0.538469310105683091036314, 0.906179845938663992797627};
static const double gl5w[5] = {0.236926885056189087514264, 0.478628670499366468041292,
                               0.568888888888888888888889, 0.478628670499366468041292,
                               0.236926885056189087514264};

void fe_inner_traction(const fe_system *s, double t0, double t1, fe_pressure_fn p, void *ctx,
                       int ngauss, double *f)
{
  const fe_mesh *m = s->mesh;
  const double r0 = m->rb[0];
  const int pieces = ngauss < 1 ? 1 : ngauss;
  for (int e = 0; e < m->nelem; e++) {
    if (m->erow[e] != 0) continue;
    const double ta = m->tb[m->ecol[e]], tb = m->tb[m->ecol[e] + 1];
    const double th = s->mat[m->ereg[e]].thickness;
    for (int shift = -1; shift <= 1; shift++) {
      const double lo = fmax(ta, t0 + 2.0 * GS_PI * shift);
      const double hi = fmin(tb, t1 + 2.0 * GS_PI * shift);
      if (!(hi > lo)) continue;
      const double h = (hi - lo) / pieces;
      for (int q = 0; q < pieces; q++)
        for (int g = 0; g < 5; g++) {
          const double t = lo + h * (q + 0.5 * (1.0 + gl5x[g]));
          const double w = 0.5 * h * gl5w[g];
          const double pr = p(ctx, t - 2.0 * GS_PI * shift);
          const double eta = -1.0 + 2.0 * (t - ta) / (tb - ta);
          double L[3], dL[3];
          lag2(eta, L, dL);
          for (int b = 0; b < 3; b++) {
            const int n = m->conn[9 * e + b]; /* local row a = 0: the inner edge */
            const double F = L[b] * pr * r0 * w * th;
            f[2 * n] += F * cos(t);
            f[2 * n + 1] += F * sin(t);
          }
        }
    }
  }
}

/* Index of the interval [b[i], b[i+1]] holding v, -1 outside. */
static int locate(const double *b, int n, double v)
{
  if (!(v >= b[0] && v <= b[n])) return -1;
  int lo = 0, hi = n;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (v < b[mid]) hi = mid;
    else lo = mid;
  }
  return lo;
}

int fe_eval(const fe_mesh *m, const double *u, double r, double theta, double out[2])
{
  out[0] = out[1] = 0.0;
  if (m->periodic) {
    const double two_pi = 2.0 * GS_PI;
    theta = m->tb[0] + fmod(fmod(theta - m->tb[0], two_pi) + two_pi, two_pi);
  }
  const int row = locate(m->rb, m->nrow, r), col = locate(m->tb, m->ncol, theta);
  if (row < 0 || col < 0) return 0;
  const int e = m->eat[(size_t)row * (size_t)m->ncol + (size_t)col];
  if (e < 0) return 0;
  const double xi = -1.0 + 2.0 * (r - m->rb[row]) / (m->rb[row + 1] - m->rb[row]);
  const double eta = -1.0 + 2.0 * (theta - m->tb[col]) / (m->tb[col + 1] - m->tb[col]);
  double N[9], Nxi[9], Neta[9];
  q9_shape(xi, eta, N, Nxi, Neta);
  for (int i = 0; i < 9; i++) {
    const int n = m->conn[9 * e + i];
    out[0] += N[i] * u[2 * n];
    out[1] += N[i] * u[2 * n + 1];
  }
  return 1;
}

void fe_stress_element(const fe_system *s, int e, const double *u, double sig[9][3])
{
  const fe_mesh *m = s->mesh;
  double x[9], y[9], D[3][3], ux[9], uy[9];
  element_xy(m, e, x, y);
  plane_stress_D(&s->mat[m->ereg[e]], D);
  for (int i = 0; i < 9; i++) {
    ux[i] = u[2 * m->conn[9 * e + i]];
    uy[i] = u[2 * m->conn[9 * e + i] + 1];
  }
  for (int gi = 0; gi < 3; gi++)
    for (int gj = 0; gj < 3; gj++) {
      double N[9], Nx[9], Ny[9], eps[3] = {0, 0, 0};
      q9_deriv(x, y, gp3[gi], gp3[gj], N, Nx, Ny);
      for (int i = 0; i < 9; i++) {
        eps[0] += Nx[i] * ux[i];
        eps[1] += Ny[i] * uy[i];
        eps[2] += Ny[i] * ux[i] + Nx[i] * uy[i];
      }
      double *sg = sig[3 * gi + gj];
      for (int r = 0; r < 3; r++) sg[r] = D[r][0] * eps[0] + D[r][1] * eps[1] + D[r][2] * eps[2];
    }
}

double fe_von_mises(const double sg[3])
{
  return sqrt(sg[0] * sg[0] - sg[0] * sg[1] + sg[1] * sg[1] + 3.0 * sg[2] * sg[2]);
}

double fe_stress_vm_max(const fe_system *s, unsigned mask, const double *u)
{
  const fe_mesh *m = s->mesh;
  double vmax = 0.0;
  for (int e = 0; e < m->nelem; e++) {
    if (!(mask & FE_MASK(m->ereg[e]))) continue;
    double sig[9][3];
    fe_stress_element(s, e, u, sig);
    for (int g = 0; g < 9; g++) {
      const double vm = fe_von_mises(sig[g]);
      if (vm > vmax) vmax = vm;
    }
  }
  return vmax;
}
