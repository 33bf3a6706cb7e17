/*
 * model_jac.c - sparsity pattern and structured finite-difference Jacobian
 * of the model's right-hand side (model_jac.h).  A roller's column costs
 * one roller evaluation (model_roller_eval), the flexural mode columns
 * follow by the chain rule through the four flexure values a roller sees,
 * the constant beam and ring matrices enter exactly, and only the cage and
 * ring translation columns take full right-hand sides.
 */
#include "physics/model_jac.h"
#include "physics/model_impl.h"

#include <math.h>
#include <string.h>

/* Group of a state index: 0 roller (and which), 1 cage, 2 inner, 3 outer
 * translation, 4 mode, 5 interior mode of the FE-reduced support; *local
 * = index inside its body, *body = roller j, mode, interior mode. */
static int state_group(const model *m, int i, int *local, int *body)
{
  const model_layout *L = &m->L;
  *body = 0;
  if (i < L->cage) {
    *body = i / m->stride;
    *local = i % m->stride;
    return 0;
  }
  if (i < L->inner) {
    *local = i - L->cage;
    return 1;
  }
  if (i < L->inner + 4) {
    *local = i - L->inner;
    return 2;
  }
  if (i < L->outer + 4) {
    *local = i - L->outer;
    return 3;
  }
  if (L->interior >= 0 && i >= L->interior) {
    *local = (i - L->interior) % 2;
    *body = (i - L->interior) / 2;
    return 5;
  }
  *local = (i - L->modes) % 4;
  *body = (i - L->modes) / 4;
  return 4;
}

/* 1 when d(ydot[row])/d(y[col]) may be non-zero. */
static int depends(const model *m, int row, int col)
{
  int lr, br, lc, bc;
  const int gr = state_group(m, row, &lr, &br);
  const int gc = state_group(m, col, &lc, &bc);
  /* kinematic rows: position' = velocity */
  if (gr == 0 && (lr == 0 || lr == 2 || lr == 5 || lr == 7 || lr == 9))
    return gc == 0 && bc == br && lc == lr + 1;
  if (gr == 1 && (lr == 0 || lr == 1 || lr == 4))
    return gc == 1 && lc == (lr == 4 ? 5 : lr + 2);
  if ((gr == 2 || gr == 3) && lr < 2) return gc == gr && lc == lr + 2;
  if (gr == 4 && lr < 2) return gc == 4 && bc == br && lc == lr + 2;
  if (gr == 5 && lr == 0) return gc == 5 && bc == br && lc == 1;
  /* dynamic rows */
  switch (gr) {
  case 0: /* roller: itself, cage, inner, outer ring and modes */
    return gc == 0 ? bc == br : gc != 5;
  case 5: /* interior mode: the ring coordinates (the reduced matrices) */
    return gc >= 3;
  case 1: /* cage: all rollers, itself, outer translation (land) */
    return gc == 0 || gc == 1 || gc == 3;
  case 2: /* inner ring: all rollers, itself */
    return gc == 0 || gc == 2;
  default: /* outer ring and modes: rollers, cage (land), ring */
    return gc == 0 || gc == 1 || gc >= 3;
  }
}

int model_jacobian_pattern(const model *m, int *rows, int *cols, int max_nnz)
{
  const int n = m->L.n;
  int nnz = 0;
  for (int c = 0; c < n; c++)
    for (int r = 0; r < n; r++)
      if (depends(m, r, c)) nnz++;
  if (!rows || !cols || nnz > max_nnz) return nnz;
  int k = 0;
  for (int c = 0; c < n; c++)
    for (int r = 0; r < n; r++)
      if (depends(m, r, c)) {
        rows[k] = r;
        cols[k] = c;
        k++;
      }
  return nnz;
}

/* Finite-difference increment of state i: 1e-8 (|y_i| + typical size). */
static double fd_increment(const model *m, int i, double yi)
{
  const model_layout *L = &m->L;
  double typ;
  if (i < L->cage) {
    /* r, r', theta, theta', omega, beta, beta', psi, psi', x_a, x_a' */
    static const double roller_typ[11] = {1e-2, 1.0,  1.0, 100.0, 1000.0, 1e-3,
                                          1.0,  1e-3, 1.0, 1e-4,  1.0};
    typ = roller_typ[i % m->stride];
  } else if (i < L->inner) {
    static const double cage_typ[6] = {1e-3, 1e-3, 1.0, 1.0, 1.0, 100.0};
    typ = cage_typ[i - L->cage];
  } else {
    /* ring positions, modal amplitudes and their rates */
    const int local = i < L->outer + 4 || L->outer < 0 ? (i - L->inner) % 4 : (i - L->modes) % 4;
    typ = local < 2 ? 1e-3 : 1.0;
  }
  return 1e-8 * (fabs(yi) + typ);
}

/* The columns of roller j's own states: one roller evaluation each
 * against the unperturbed border B; rows of the roller and of its loads on
 * the inner ring, the cage and the outer ring with its modes.  base is the
 * roller at y (its modal loads in m->qm).  Returns 1 when a perturbed
 * roller left the bearing. */
static int roller_columns(model *m, int j, const double *y, const border *B,
                          const roller_res *base, double *J)
{
  const model_layout *L = &m->L;
  const int n = L->n;
  const int qs = (m->flags & MODEL_QUASISTATIC) != 0;
  const double mi = m->mass.inner, mc = m->mass.cage, Jc = m->mass.cage_inertia;
  const double mo = m->mass.outer;
  const int sr = m->stride, sp = m->sp;
  const int r0 = L->roller0 + sr * j;
  roller_res o;
  for (int c = 0; c < sr; c++) {
    double yr[11];
    memcpy(yr, y + r0, (size_t)sr * sizeof *yr);
    const double h = fd_increment(m, r0 + c, yr[c]);
    yr[c] += h;
    if (model_roller_eval(m, j, yr, B, &o, m->qm2, NULL)) return 1;
    double *col = J + (size_t)(r0 + c) * (size_t)n;
    if (c == 1) col[r0] = 1.0;     /* r' = rdot */
    if (c == 3) col[r0 + 2] = 1.0; /* theta' = thetadot */
    if (c == 6) col[r0 + 5] = 1.0; /* beta' = betadot */
    if (c == 8) col[r0 + 7] = 1.0; /* psi' = psidot */
    if (c == 10) col[r0 + 9] = 1.0; /* x_a' = x_adot */
    col[r0 + 1] = (o.yd[1] - base->yd[1]) / h;
    col[r0 + 3] = (o.yd[3] - base->yd[3]) / h;
    col[r0 + 4] = (o.yd[4] - base->yd[4]) / h;
    if (sp) {
      col[r0 + 6] = (o.yd[6] - base->yd[6]) / h;
      col[r0 + 8] = (o.yd[8] - base->yd[8]) / h;
      col[r0 + 10] = (o.yd[10] - base->yd[10]) / h;
    }
    col[L->inner + 2] = (o.fi[0] - base->fi[0]) / (h * mi);
    col[L->inner + 3] = (o.fi[1] - base->fi[1]) / (h * mi);
    if (!qs) {
      col[L->cage + 2] = (o.fc[0] - base->fc[0]) / (h * mc);
      col[L->cage + 3] = (o.fc[1] - base->fc[1]) / (h * mc);
      col[L->cage + 5] = (o.fc[2] - base->fc[2]) / (h * Jc);
    }
    if (m->ges) {
      col[L->outer + 2] = (o.fo[0] - base->fo[0]) / (h * mo);
      col[L->outer + 3] = (o.fo[1] - base->fo[1]) / (h * mo);
      for (int q = 0; q < L->nmodes; q++) {
        const double M = m->mass.modal[q + 2];
        col[L->modes + 4 * q + 2] = (m->qm2[2 * q] - m->qm[2 * q]) / (h * M);
        col[L->modes + 4 * q + 3] = (m->qm2[2 * q + 1] - m->qm[2 * q + 1]) / (h * M);
      }
    }
  }
  return 0;
}

/* Roller j's part of the modal columns, by the chain rule through
 * (w, w', wdot, vdot) at theta_j: four evaluations of this roller instead
 * of 4 (K - 1) full ones.  Rows: the roller, the outer ring translation
 * and the modes (the inner ring and the cage do not see the flexure).
 * Returns 1 when a perturbed roller left the bearing. */
static int roller_mode_columns(model *m, int j, const double *y, const border *B,
                               const roller_res *base, double *J)
{
  const model_layout *L = &m->L;
  const int n = L->n, nm = m->nm;
  const double mo = m->mass.outer;
  const int sr = m->stride, sp = m->sp;
  const int r0 = L->roller0 + sr * j;
  roller_res o;
  double dres[4][5 + 2 + 2 * GS_MAX_MODES + 3];
  for (int a = 0; a < 4; a++) {
    double ds[4] = {0.0, 0.0, 0.0, 0.0};
    const double h = 1e-8 * (a < 2 ? 1e-3 : 1.0);
    ds[a] = h;
    if (model_roller_eval(m, j, y + r0, B, &o, m->qm2, ds)) return 1;
    double *d = dres[a];
    d[0] = (o.yd[1] - base->yd[1]) / h;
    d[1] = (o.yd[3] - base->yd[3]) / h;
    d[2] = (o.yd[4] - base->yd[4]) / h;
    d[3] = (o.fo[0] - base->fo[0]) / (h * mo);
    d[4] = (o.fo[1] - base->fo[1]) / (h * mo);
    for (int q = 0; q < 2 * nm; q++)
      d[5 + q] = (m->qm2[q] - m->qm[q]) / (h * m->mass.modal[q / 2 + 2]);
    if (sp) {
      d[5 + 2 * nm] = (o.yd[6] - base->yd[6]) / h;
      d[6 + 2 * nm] = (o.yd[8] - base->yd[8]) / h;
      d[7 + 2 * nm] = (o.yd[10] - base->yd[10]) / h;
    }
  }
  const double th = y[r0 + 2];
  trig_fill(cos(th), sin(th), nm, m->ck, m->sk);
  const int nd = 5 + 2 * nm + (sp ? 3 : 0);
  for (int q = 0; q < nm; q++) {
    const double k = (double)(q + 2), ck = m->ck[q], sk = m->sk[q];
    /* d/da_k, d/db_k, d/dadot_k, d/dbdot_k as combinations of the four */
    const double wts[4][2] = {{ck, -k * sk}, {sk, k * ck}, {ck, -sk / k}, {sk, ck / k}};
    for (int v = 0; v < 4; v++) {
      const int c = L->modes + 4 * q + v;
      const double *d0 = dres[v < 2 ? 0 : 2], *d1 = dres[v < 2 ? 1 : 3];
      double dc[5 + 2 + 2 * GS_MAX_MODES + 3];
      for (int i = 0; i < nd; i++) dc[i] = wts[v][0] * d0[i] + wts[v][1] * d1[i];
      double *col = J + (size_t)c * (size_t)n;
      col[r0 + 1] += dc[0];
      col[r0 + 3] += dc[1];
      col[r0 + 4] += dc[2];
      col[L->outer + 2] += dc[3];
      col[L->outer + 3] += dc[4];
      for (int i = 0; i < 2 * nm; i++) col[L->modes + 4 * (i / 2) + 2 + (i & 1)] += dc[5 + i];
      if (sp) {
        col[r0 + 6] += dc[5 + 2 * nm];
        col[r0 + 8] += dc[6 + 2 * nm];
        col[r0 + 10] += dc[7 + 2 * nm];
      }
    }
  }
  return 0;
}

/* The modal columns, ring part: kinematic identities, the constant beam
 * and ring matrices, and the travel stop (piecewise linear). */
static void ring_mode_columns(model *m, const double *y, double *J)
{
  const model_layout *L = &m->L;
  const int n = L->n, nm = m->nm;
  const double mo = m->mass.outer;
  border B;
  /* ring coordinate i -> its acceleration row and mass: the translation,
   * the modes, the interior modes of the FE-reduced support (unit mass) */
  const int fi = 2 + 2 * nm;
  for (int e = 0; e < m->nkc; e++) {
    const ring_entry *E = &m->kc[e];
    if (E->j < 2) continue; /* translation columns: full evaluations below */
    int cpos, cvel;
    if (E->j < fi) {
      const int q = (E->j - 2) / 2, ab = (E->j - 2) & 1;
      cpos = L->modes + 4 * q + ab;
      cvel = cpos + 2;
    } else {
      cpos = L->interior + 2 * (E->j - fi);
      cvel = cpos + 1;
    }
    const int row = E->i < 2    ? L->outer + 2 + E->i
                    : E->i < fi ? L->modes + 4 * ((E->i - 2) / 2) + 2 + ((E->i - 2) & 1)
                                : L->interior + 2 * (E->i - fi) + 1;
    const double mass = E->i < 2 ? mo : E->i < fi ? m->mass.modal[(E->i - 2) / 2 + 2] : 1.0;
    J[(size_t)cpos * (size_t)n + (size_t)row] -= E->k / mass;
    J[(size_t)cvel * (size_t)n + (size_t)row] -= E->c / mass;
  }
  for (int q = 0; q < nm; q++)
    for (int ab = 0; ab < 2; ab++) {
      const int cpos = L->modes + 4 * q + ab;
      J[(size_t)(cpos + 2) * (size_t)n + (size_t)cpos] = 1.0;
    }
  for (int r = 0; r < L->ninterior; r++) {
    const int cpos = L->interior + 2 * r;
    J[(size_t)(cpos + 1) * (size_t)n + (size_t)cpos] = 1.0;
  }
  const int ne = 2 * m->nbeam;
  const double *xr = m->xr;
  model_fill_border(m, y, &B);
  for (int e = 0; e < ne; e++) {
    const double *ce = m->ends_c + e * nm, *se = m->ends_s + e * nm;
    double ur = B.co_y * m->ends_cos1[e] + B.co_z * m->ends_sin1[e];
    for (int q = 0; q < nm; q++) ur += xr[2 + 2 * q] * ce[q] + xr[3 + 2 * q] * se[q];
    double kst = 0.0;
    (void)ges_stop_force(&m->p.ges, ges_groove_closing(ur), &kst);
    if (!(kst > 0.0)) continue;
    /* generalized stop force -k_s (u_r - H') g, g = (cos, sin, ce, se):
     * its derivative in the modal coordinates is -k_s g g^T */
    for (int qc = 0; qc < 2 * nm; qc++) {
      const double gc = (qc & 1) ? se[qc / 2] : ce[qc / 2];
      double *col = J + (size_t)(L->modes + 4 * (qc / 2) + (qc & 1)) * (size_t)n;
      col[L->outer + 2] -= kst * m->ends_cos1[e] * gc / mo;
      col[L->outer + 3] -= kst * m->ends_sin1[e] * gc / mo;
      for (int qr = 0; qr < 2 * nm; qr++) {
        const double gr = (qr & 1) ? se[qr / 2] : ce[qr / 2];
        col[L->modes + 4 * (qr / 2) + 2 + (qr & 1)] -=
            kst * gr * gc / m->mass.modal[qr / 2 + 2];
      }
    }
  }
}

/* The cage, inner ring and outer ring translation columns touch every
 * roller: one full evaluation each, against fb = model_rhs(t, y).  Returns
 * as model_rhs. */
static int full_columns(model *m, double t, const double *y, const double *fb, double *J)
{
  const model_layout *L = &m->L;
  const int n = L->n;
  double *yt = m->jy, *f1 = m->jf1;
  int rc = 0;
  memcpy(yt, y, (size_t)n * sizeof *yt);
  const int cend = L->modes > 0 ? L->modes : n;
  for (int c = L->cage; c < cend; c++) {
    const double h = fd_increment(m, c, y[c]);
    yt[c] = y[c] + h;
    rc = model_eval(m, t, yt, f1, NULL);
    yt[c] = y[c];
    if (rc != 0) return rc;
    double *col = J + (size_t)c * (size_t)n;
    for (int i = 0; i < n; i++) col[i] = (f1[i] - fb[i]) / h;
  }
  return 0;
}

int model_jacobian(model *m, double t, const double *y, const double *f0, double *J)
{
  const model_layout *L = &m->L;
  const int n = L->n, Z = m->Z;
  double *fb = m->jf0;
  int rc = 0;
  if (f0) memcpy(fb, f0, (size_t)n * sizeof *fb);
  else if ((rc = model_eval(m, t, y, fb, NULL)) != 0) return rc;
  for (int i = 0; i < n * n; i++) J[i] = 0.0;

  /* roller columns: only roller j's own contribution changes (on the
   * quasi-static ring with the flexure of y held: an inexact Newton
   * matrix that keeps the arrowhead, docs/model.md section 13) */
  border B;
  if (model_fill_border_flexure(m, y, &B)) return 1;
  const int sr = m->stride;
  for (int j = 0; j < Z; j++) {
    const int r0 = L->roller0 + sr * j;
    roller_res base;
    if (model_roller_eval(m, j, y + r0, &B, &base, m->qm, NULL)) return 1;
    if (roller_columns(m, j, y, &B, &base, J)) return 1;
    if (L->nmodes > 0 && roller_mode_columns(m, j, y, &B, &base, J)) return 1;
  }
  if (L->nmodes > 0) ring_mode_columns(m, y, J);
  return full_columns(m, t, y, fb, J);
}
