/*
 * fe_ges.c - the outer ring and the GES as finite elements (fe_ges.h):
 * layout from the parameters, the three meshes, one beam's stiffness, and
 * the whole structure's stiffness, roller-load response, stresses and
 * classified modes from one factorisation.
 */
#include "fe/fe_ges.h"
#include "base/alloc.h"
#include "base/units.h"
#include "base/util.h"
#include "physics/geometry.h"
#include "physics/ring.h"

#include <lapacke.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *fe_ges_mode_kind_name(int kind)
{
  static const char *const names[FE_MODE_KIND_COUNT] = {"translation", "flexure", "rotation",
                                                        "breathing", "beam_local"};
  return kind >= 0 && kind < FE_MODE_KIND_COUNT ? names[kind] : "?";
}

gs_status fe_ges_layout_init(const gs_params *p, fe_ges_layout *L, gs_error *err)
{
  const ges_params *g = &p->ges;
  const bearing_params *b = &p->bearing;
  memset(L, 0, sizeof *L);
  if (g->arc_count < 3)
    return GS_FAIL(err, GS_EINPUT, "fe: %d beams; the FE model needs n >= 3", g->arc_count);
  L->n = g->arc_count;
  L->eps1 = g->first_azimuth;
  L->sector = 2.0 * GS_PI / (double)g->arc_count;
  L->phi = L->sector - g->transition_angle;
  L->R = geometry_beam_radius(g);
  L->H = g->beam_thickness;
  L->slot = geometry_slot_width(g);
  geometry_post_widths(g, &L->w_A, &L->w_B);
  if (!(L->phi > 0.0))
    return GS_FAIL(err, GS_EINPUT, "fe: free span phi = 2 pi/n - alpha = %g deg is not positive",
                   L->phi * GS_DEG_PER_RAD);
  if (!(L->w_A > 0.0) || !(L->w_B > 0.0))
    return GS_FAIL(err, GS_EINPUT,
                   "fe: the slot (%.4g mm) does not leave two posts in the transition zone "
                   "alpha R = %.4g mm (w_A %.4g mm, w_B %.4g mm; the post constraint, "
                   "ges.slot_width_mm, ges.slot_position)",
                   L->slot * 1e3, g->transition_angle * L->R * 1e3, L->w_A * 1e3, L->w_B * 1e3);
  L->a_A = L->w_A / L->R;
  L->a_S = L->slot / L->R;
  L->a_B = L->w_B / L->R;
  L->has_sleeve = g->sleeve_thickness > 0.0;
  L->r[0] = geometry_outer_raceway_radius(b);
  L->r[1] = 0.5 * g->bore;
  L->r[2] = L->r[1] + (L->has_sleeve ? g->sleeve_thickness : 0.0);
  L->r[3] = L->r[2] + g->groove_gap;
  L->r[4] = L->r[3] + g->beam_thickness;
  L->r[5] = L->r[4] + g->groove_gap;
  L->r[6] = 0.5 * g->outside_diameter;
  for (int i = 0; i < 6; i++)
    if (!(L->r[i + 1] > L->r[i]) && !(i == 1 && !L->has_sleeve))
      return GS_FAIL(err, GS_EINPUT,
                     "fe: the section's radii do not nest: raceway %.4g, GES bore %.4g, sleeve "
                     "%.4g, groove %.4g, beam %.4g, groove %.4g, outside %.4g mm",
                     L->r[0] * 1e3, L->r[1] * 1e3, L->r[2] * 1e3, L->r[3] * 1e3, L->r[4] * 1e3,
                     L->r[5] * 1e3, L->r[6] * 1e3);
  L->r_mid = 0.5 * (L->r[0] + L->r[2]);
  const fe_material ring = {b->E, b->nu, b->density, b->width};
  const fe_material ges = {g->E, g->nu, g->density, g->width};
  L->mat[FE_RING] = ring;
  for (int r = FE_SLEEVE; r < FE_REGION_COUNT; r++) L->mat[r] = ges;
  L->mat[FE_VOID] = ges;
  return GS_OK;
}

enum { SEG_SPAN = 0, SEG_POST_A, SEG_SLOT, SEG_POST_B };
enum { LAY_RING = 0, LAY_SLEEVE, LAY_INNER, LAY_BEAM, LAY_OUTER, LAY_BODY };

/* Region of a band layer in a segment kind. */
static unsigned char band_region(int layer, int seg)
{
  switch (layer) {
  case LAY_RING: return FE_RING;
  case LAY_SLEEVE: return FE_SLEEVE;
  case LAY_BODY: return FE_BODY;
  case LAY_INNER: return seg == SEG_POST_B ? FE_POST_B : FE_VOID;
  case LAY_OUTER: return seg == SEG_POST_A ? FE_POST_A : FE_VOID;
  default: /* the beam band */
    return seg == SEG_SPAN ? FE_BEAM : seg == SEG_POST_A ? FE_POST_A
                                     : seg == SEG_POST_B ? FE_POST_B : FE_VOID;
  }
}

/* Element rows of a layer at level m (fe_ges.h; chosen by the convergence
 * study of docs/model.md "Finite-element reference"). */
static int layer_div(int layer, int m)
{
  switch (layer) {
  case LAY_RING:
  case LAY_BODY: return 5 * m;
  case LAY_INNER:
  case LAY_OUTER: return 4 * m;
  default: return m; /* the sleeve and the beam */
  }
}

gs_status fe_ges_mesh(const fe_ges_layout *L, fe_ges_part part, int level, fe_mesh *m,
                      gs_error *err)
{
  memset(m, 0, sizeof *m);
  if (level < 1 || level > 4) return GS_FAIL(err, GS_EINPUT, "fe: mesh level %d outside 1..4", level);
  int lay[6], nl = 0;
  if (part == FE_GES_WHOLE) {
    lay[nl++] = LAY_RING;
    if (L->has_sleeve) lay[nl++] = LAY_SLEEVE;
  }
  if (part != FE_GES_BEAM_STRIP) lay[nl++] = LAY_INNER;
  lay[nl++] = LAY_BEAM;
  if (part != FE_GES_BEAM_STRIP) lay[nl++] = LAY_OUTER;
  if (part == FE_GES_WHOLE) lay[nl++] = LAY_BODY;
  static const int lay_lo[6] = {0, 1, 2, 3, 4, 5};
  double r[7];
  int rdiv[6];
  for (int i = 0; i < nl; i++) {
    r[i] = L->r[lay_lo[lay[i]]];
    r[i + 1] = L->r[lay_lo[lay[i]] + 1];
    rdiv[i] = layer_div(lay[i], level);
  }
  int span_div = (int)ceil(L->phi * L->R / (2.0 * L->H));
  if (span_div < 4) span_div = 4;
  span_div *= level;

  const int nseg = part == FE_GES_WHOLE ? 4 * L->n : part == FE_GES_ONE_BEAM ? 3 : 1;
  double *t = gs_malloc((size_t)(nseg + 1) * sizeof *t);
  int *tdiv = gs_malloc((size_t)nseg * sizeof *tdiv);
  int *kind = gs_malloc((size_t)nseg * sizeof *kind);
  unsigned char *reg = gs_malloc((size_t)(nl * nseg));
  if (!t || !tdiv || !kind || !reg) {
    gs_free(t);
    gs_free(tdiv);
    gs_free(kind);
    gs_free(reg);
    return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the mesh spec");
  }
  if (part == FE_GES_WHOLE) {
    for (int p = 0; p < L->n; p++) {
      const double e = L->eps1 + L->sector * p;
      t[4 * p] = e;
      t[4 * p + 1] = e + L->phi;
      t[4 * p + 2] = e + L->phi + L->a_A;
      t[4 * p + 3] = e + L->phi + L->a_A + L->a_S;
      kind[4 * p] = SEG_SPAN;
      kind[4 * p + 1] = SEG_POST_A;
      kind[4 * p + 2] = SEG_SLOT;
      kind[4 * p + 3] = SEG_POST_B;
    }
    t[nseg] = L->eps1 + 2.0 * GS_PI;
  } else if (part == FE_GES_ONE_BEAM) {
    t[0] = L->eps1 - L->a_B;
    t[1] = L->eps1;
    t[2] = L->eps1 + L->phi;
    t[3] = L->eps1 + L->phi + L->a_A;
    kind[0] = SEG_POST_B;
    kind[1] = SEG_SPAN;
    kind[2] = SEG_POST_A;
  } else {
    t[0] = L->eps1;
    t[1] = L->eps1 + L->phi;
    kind[0] = SEG_SPAN;
  }
  for (int s = 0; s < nseg; s++) tdiv[s] = kind[s] == SEG_SPAN ? span_div : 3 * level;
  for (int i = 0; i < nl; i++)
    for (int s = 0; s < nseg; s++) reg[i * nseg + s] = band_region(lay[i], kind[s]);
  unsigned char rg[6], tg_one = FE_GRADE_BOTH;
  for (int i = 0; i < nl; i++)
    rg[i] = lay[i] == LAY_RING ? FE_GRADE_HIGH : lay[i] == LAY_BODY ? FE_GRADE_LOW
          : lay[i] == LAY_SLEEVE ? FE_GRADE_UNIFORM : FE_GRADE_BOTH;
  unsigned char *tg = gs_malloc((size_t)nseg);
  if (tg) for (int s = 0; s < nseg; s++) tg[s] = tg_one;
  const fe_grid_spec spec = {nl, r, rdiv, nseg, t, tdiv, part == FE_GES_WHOLE, reg, rg, tg};
  gs_status st = tg ? fe_mesh_build(&spec, m, err)
                    : GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the mesh spec");
  gs_free(tg);
  gs_free(t);
  gs_free(tdiv);
  gs_free(kind);
  gs_free(reg);
  return st;
}

gs_status fe_ges_beam_stiffness(const fe_ges_layout *L, fe_ges_part part, int level,
                                double K[2][2], gs_error *err)
{
  if (part == FE_GES_WHOLE)
    return GS_FAIL(err, GS_EINTERNAL, "fe: one beam's stiffness needs a one-beam part");
  fe_mesh m;
  fe_system s = {0};
  gs_status st = fe_ges_mesh(L, part, level, &m, err);
  if (st != GS_OK) return st;
  const int nd = 2 * m.nnode;
  unsigned char *con = gs_calloc((size_t)nd, 1);
  unsigned char *moved = gs_calloc((size_t)m.nnode, 1);
  double *up = gs_calloc((size_t)nd, sizeof *up);
  double *u = gs_malloc((size_t)nd * sizeof *u);
  double *rf = gs_malloc((size_t)nd * sizeof *rf);
  if (!con || !moved || !up || !u || !rf) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for one beam");
    goto cleanup;
  }
  for (int q = 0; q < m.nnode; q++) {
    int fixed, move;
    if (part == FE_GES_ONE_BEAM) {
      move = m.grow[q] == 0;          /* post B's foot, on the sleeve  */
      fixed = m.grow[q] == m.gr - 1;  /* post A's head, on the body    */
    } else {
      move = m.gcol[q] == 0;          /* end B's face                  */
      fixed = m.gcol[q] == m.gc - 1;  /* end A's face                  */
    }
    if (move || fixed) con[2 * q] = con[2 * q + 1] = 1;
    moved[q] = (unsigned char)move;
  }
  st = fe_system_create(&s, &m, L->mat, con, 0.0, err);
  if (st != GS_OK) goto cleanup;
  const double er[2] = {cos(L->eps1), sin(L->eps1)}, et[2] = {-sin(L->eps1), cos(L->eps1)};
  for (int j = 0; j < 2 && st == GS_OK; j++) {
    const double *dir = j == 0 ? er : et;
    for (int q = 0; q < m.nnode; q++) {
      up[2 * q] = moved[q] ? dir[0] : 0.0;
      up[2 * q + 1] = moved[q] ? dir[1] : 0.0;
    }
    st = fe_system_solve(&s, NULL, up, u, rf, err);
    if (st != GS_OK) break;
    double F[2] = {0.0, 0.0};
    for (int q = 0; q < m.nnode; q++)
      if (moved[q]) {
        F[0] += rf[2 * q];
        F[1] += rf[2 * q + 1];
      }
    K[0][j] = F[0] * er[0] + F[1] * er[1];
    K[1][j] = F[0] * et[0] + F[1] * et[1];
  }
cleanup:
  fe_system_destroy(&s);
  fe_mesh_free(&m);
  gs_free(con);
  gs_free(moved);
  gs_free(up);
  gs_free(u);
  gs_free(rf);
  return st;
}

/* --- the whole structure ------------------------------------------------ */

typedef struct patch {
  double theta, half, pmax; /* centre, angular half-width, peak pressure */
} patch;

static double hertz_pressure(void *ctx, double theta)
{
  const patch *p = ctx;
  const double s = (theta - p->theta) / p->half;
  return s * s < 1.0 ? p->pmax * sqrt(1.0 - s * s) : 0.0;
}

typedef struct cos_law {
  double angle, p0;
} cos_law;

static double cos_pressure(void *ctx, double theta)
{
  const cos_law *c = ctx;
  const double v = cos(theta - c->angle);
  return v > 0.0 ? c->p0 * v : 0.0;
}

/* Nodal forces of the roller loads, each roller's Hertzian pressure over
 * its line-contact half-width on the raceway, turned by `turn` (rad). */
static void roller_forces(const fe_system *s, const fe_ges_layout *L, const fe_ges_loads *ld,
                          double turn, double *f)
{
  const fe_material *ring = &L->mat[FE_RING];
  const double r0 = L->r[0], rr = ld->roller_radius;
  /* 1/R' = 1/r_roller - 1/R_or (the concave outer raceway); E* for two
   * bodies of the ring's steel: E / (2 (1 - nu^2)) */
  const double Rp = rr * r0 / (r0 - rr);
  const double Es = ring->E / (2.0 * (1.0 - ring->nu * ring->nu));
  for (int j = 0; j < ld->count; j++) {
    if (!(ld->q[j] > 0.0)) continue;
    const double w = ld->q[j] / ld->roller_length;
    const double b = sqrt(4.0 * w * Rp / (GS_PI * Es));
    patch pt = {ld->theta[j] + turn, b / r0, 2.0 * ld->q[j] / (GS_PI * b * ring->thickness)};
    fe_inner_traction(s, pt.theta - pt.half, pt.theta + pt.half, hertz_pressure, &pt, 8, f);
  }
}

/* Response to the roller loads: translation, flexure, displacement at
 * each roller (in the rollers' frame: the loads turned by `turn`, the
 * results turned back). */
static gs_status roller_response(const fe_system *s, const fe_ges_layout *L,
                                 const fe_ges_loads *ld, double turn, double *f, double *u,
                                 double tr[2], double *flex, double *w, gs_error *err)
{
  const int nd = s->ndof;
  for (int d = 0; d < nd; d++) f[d] = 0.0;
  roller_forces(s, L, ld, turn, f);
  gs_status st = fe_system_solve(s, f, NULL, u, NULL, err);
  if (st != GS_OK) return st;
  double mean[2];
  fe_mass_mean(s, FE_MASK_RING, u, mean);
  const double c = cos(turn), sn = sin(turn);
  tr[0] = c * mean[0] + sn * mean[1];
  tr[1] = -sn * mean[0] + c * mean[1];
  double fm = 0.0;
  const int ns = 1440;
  for (int i = 0; i < ns; i++) {
    const double th = 2.0 * GS_PI * i / ns;
    double v[2];
    fe_eval(s->mesh, u, L->r_mid, th, v);
    const double wr = (v[0] - mean[0]) * cos(th) + (v[1] - mean[1]) * sin(th);
    if (fabs(wr) > fm) fm = fabs(wr);
  }
  *flex = fm;
  for (int j = 0; j < ld->count; j++) {
    const double th = ld->theta[j] + turn;
    double v[2];
    fe_eval(s->mesh, u, L->r_mid, th, v);
    w[j] = v[0] * cos(th) + v[1] * sin(th);
  }
  return GS_OK;
}

/* Kinetic-energy share of the ring elements of mode x (mass-normalised). */
static double ring_share(const fe_system *s, const double *x)
{
  const fe_mesh *m = s->mesh;
  double er = 0.0, et = 0.0;
  for (int e = 0; e < m->nelem; e++) {
    const double *Me = s->Me + (size_t)e * 81;
    double q = 0.0;
    for (int i = 0; i < 9; i++)
      for (int j = 0; j < 9; j++) {
        const int a = m->conn[9 * e + i], b = m->conn[9 * e + j];
        q += Me[9 * i + j] * (x[2 * a] * x[2 * b] + x[2 * a + 1] * x[2 * b + 1]);
      }
    et += q;
    if (FE_MASK_RING & FE_MASK(m->ereg[e])) er += q;
  }
  return et > 0.0 ? er / et : 0.0;
}

#define NS_MODE 256
#define K_DFT 48

static void classify(const fe_system *s, const fe_ges_layout *L, const double *x, fe_ges_mode *md)
{
  double w[NS_MODE], vt = 0.0;
  for (int i = 0; i < NS_MODE; i++) {
    const double th = 2.0 * GS_PI * i / NS_MODE;
    double v[2];
    fe_eval(s->mesh, x, L->r_mid, th, v);
    w[i] = v[0] * cos(th) + v[1] * sin(th);
    vt += (-v[0] * sin(th) + v[1] * cos(th)) / NS_MODE;
  }
  int kbest = 0;
  double abest = -1.0;
  for (int k = 0; k <= K_DFT; k++) {
    double a = 0.0, b = 0.0;
    for (int i = 0; i < NS_MODE; i++) {
      const double th = 2.0 * GS_PI * i / NS_MODE;
      a += w[i] * cos(k * th);
      b += w[i] * sin(k * th);
    }
    const double amp = k == 0 ? fabs(a) / NS_MODE : 2.0 * sqrt(a * a + b * b) / NS_MODE;
    if (amp > abest) {
      abest = amp;
      kbest = k;
    }
  }
  md->ring_share = ring_share(s, x);
  md->k = kbest;
  if (md->ring_share < 0.25) md->kind = FE_MODE_BEAM_LOCAL;
  else if (fabs(vt) > abest) {
    md->kind = FE_MODE_ROTATION;
    md->k = 0;
  } else md->kind = kbest == 0 ? FE_MODE_BREATHING : kbest == 1 ? FE_MODE_TRANSLATION
                                                                : FE_MODE_FLEXURE;
}

gs_status fe_ges_analyse(const fe_ges_layout *L, int level, double load_angle,
                         const fe_ges_loads *op, const fe_ges_loads *stress_loads, int nmodes,
                         fe_ges_result *res, gs_error *err)
{
  const double t0 = gs_monotonic_s();
  memset(res, 0, sizeof *res);
  res->level = level;
  for (int k = 0; k <= FE_GES_KMAX; k++) res->lowest_Hz[k] = (double)NAN;
  res->rotation_Hz = res->breathing_Hz = res->beam_local_Hz = (double)NAN;
  if (nmodes > FE_GES_MAX_MODES) nmodes = FE_GES_MAX_MODES;
  fe_mesh m;
  fe_system s = {0};
  gs_status st = fe_ges_mesh(L, FE_GES_WHOLE, level, &m, err);
  if (st != GS_OK) return st;
  const int nd = 2 * m.nnode;
  unsigned char *con = gs_calloc((size_t)nd, 1);
  double *f = gs_calloc((size_t)nd, sizeof *f);
  double *u = gs_malloc((size_t)nd * sizeof *u);
  double *lam = nmodes > 0 ? gs_malloc((size_t)nmodes * sizeof *lam) : NULL;
  double *vec = nmodes > 0 ? gs_malloc((size_t)nmodes * (size_t)nd * sizeof *vec) : NULL;
  if (!con || !f || !u || (nmodes > 0 && (!lam || !vec))) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d nodes", m.nnode);
    goto cleanup;
  }
  for (int q = 0; q < m.nnode; q++)
    if (m.grow[q] == m.gr - 1) con[2 * q] = con[2 * q + 1] = 1; /* D_o / 2 fixed */
  st = fe_system_create(&s, &m, L->mat, con, 0.0, err);
  if (st != GS_OK) goto cleanup;
  res->elements = m.nelem;
  res->nodes = m.nnode;
  res->dof = s.neq;

  /* radial stiffness: uniform body force, then a cos-law pressure, both of
   * resultant F along load_angle (linear: F only scales) */
  const double F = 1000.0, ca = cos(load_angle), sa = sin(load_angle);
  double mean[2];
  const double mass = fe_mass_mean(&s, FE_MASK_RING, NULL, NULL);
  fe_body_force(&s, FE_MASK_RING, F / mass * ca, F / mass * sa, f);
  if ((st = fe_system_solve(&s, f, NULL, u, NULL, err)) != GS_OK) goto cleanup;
  fe_mass_mean(&s, FE_MASK_RING, u, mean);
  res->k_radial = F / (mean[0] * ca + mean[1] * sa);
  for (int d = 0; d < nd; d++) f[d] = 0.0;
  /* p0 R b pi/2 = F over the half circle about load_angle */
  cos_law cl = {load_angle, F / (L->r[0] * L->mat[FE_RING].thickness * 0.5 * GS_PI)};
  fe_inner_traction(&s, load_angle - 0.5 * GS_PI, load_angle + 0.5 * GS_PI, cos_pressure, &cl, 4, f);
  if ((st = fe_system_solve(&s, f, NULL, u, NULL, err)) != GS_OK) goto cleanup;
  fe_mass_mean(&s, FE_MASK_RING, u, mean);
  res->k_radial_cos = F / (mean[0] * ca + mean[1] * sa);

  if (op && op->count > 0) {
    res->rollers = op->count;
    st = roller_response(&s, L, op, 0.0, f, u, res->translation, &res->flexure_max, res->w_roller,
                         err);
    if (st == GS_OK)
      st = roller_response(&s, L, op, GS_PI / op->count, f, u, res->translation_turned,
                           &res->flexure_max_turned, res->w_roller_turned, err);
    if (st != GS_OK) goto cleanup;
  }
  if (stress_loads && stress_loads->count > 0) {
    for (int d = 0; d < nd; d++) f[d] = 0.0;
    roller_forces(&s, L, stress_loads, 0.0, f);
    if ((st = fe_system_solve(&s, f, NULL, u, NULL, err)) != GS_OK) goto cleanup;
    res->stress_beams = fe_stress_vm_max(&s, FE_MASK(FE_BEAM), u);
    res->stress_posts = fe_stress_vm_max(&s, FE_MASK_POSTS, u);
  }
  if (nmodes > 0) {
    int found = 0;
    if ((st = fe_system_modes(&s, nmodes, lam, vec, &found, err)) != GS_OK) goto cleanup;
    res->nmodes = found;
    for (int i = 0; i < found; i++) {
      fe_ges_mode *md = &res->modes[i];
      md->frequency_Hz = sqrt(lam[i] > 0.0 ? lam[i] : 0.0) / (2.0 * GS_PI);
      classify(&s, L, vec + (size_t)i * (size_t)nd, md);
      double *slot = NULL;
      if (md->kind == FE_MODE_ROTATION) slot = &res->rotation_Hz;
      else if (md->kind == FE_MODE_BREATHING) slot = &res->breathing_Hz;
      else if (md->kind == FE_MODE_BEAM_LOCAL) slot = &res->beam_local_Hz;
      else if (md->k >= 1 && md->k <= FE_GES_KMAX) slot = &res->lowest_Hz[md->k];
      if (slot && isnan(*slot)) *slot = md->frequency_Hz;
    }
  }
  res->wall_s = gs_monotonic_s() - t0;
cleanup:
  fe_system_destroy(&s);
  fe_mesh_free(&m);
  gs_free(con);
  gs_free(f);
  gs_free(u);
  gs_free(lam);
  gs_free(vec);
  return st;
}

/* --- the reduction onto the ring coordinates ---------------------------- */

/* Shape i of the ring coordinates on the raceway at azimuth theta:
 * (u_r, u_t).  The coordinates are those of the thin ring's centre line
 * (w = cos k theta, v = -sin k theta / k, inextensional); on the raceway, a
 * distance e = R_m - R_or inside the centre line, the section's rotation
 * chi = (w' - v)/R_m adds e chi to the tangential displacement, so the
 * raceway follows the ring's bending without stretching its surface
 * (constraining it to v alone stretches it and makes the ring k^2 (R/h)^2
 * times stiffer).  eR = e / R_m. */
static void ring_shape(int i, double theta, double eR, double *ur, double *ut);

/* Shape i of the tangent-free basis of K harmonics: i < d the radial
 * shapes alone (u_t = 0: translation y, z as k = 1, then a_k, b_k), then
 * the tangential shapes u_t = -sin k theta, cos k theta for k = 1..K, the
 * rotation u_t = 1 and the breathing u_r = 1, condensed away afterwards so
 * that the raceway's tangential displacement is free within the basis. */
static void free_shape(int i, int K, double theta, double *ur, double *ut)
{
  const int d = 2 + 2 * (K - 1);
  *ur = *ut = 0.0;
  if (i < d) {
    const double k = i < 2 ? 1.0 : (double)((i - 2) / 2 + 2);
    const int sn = i < 2 ? i : (i - 2) % 2;
    *ur = sn ? sin(k * theta) : cos(k * theta);
    return;
  }
  const int e = i - d;
  if (e < 2 * K) {
    const double k = (double)(e / 2 + 1);
    *ut = e % 2 ? cos(k * theta) : -sin(k * theta);
  } else if (e == 2 * K) *ut = 1.0;
  else *ur = 1.0;
}

static void ring_shape(int i, double theta, double eR, double *ur, double *ut)
{
  if (i < 2) {
    const double c = cos(theta), s = sin(theta);
    *ur = i == 0 ? c : s;
    *ut = i == 0 ? -s : c;
    return;
  }
  const double k = (double)((i - 2) / 2 + 2);
  const double c = cos(k * theta), s = sin(k * theta);
  const double g = 1.0 / k + eR * (k - 1.0 / k);
  if ((i - 2) % 2 == 0) {
    *ur = c;
    *ut = -s * g;
  } else {
    *ur = s;
    *ut = c * g;
  }
}

/* y = M x over all dofs (element sums; x, y 2 nnode). */
static void mass_full(const fe_system *s, const double *x, double *y)
{
  const fe_mesh *m = s->mesh;
  for (int q = 0; q < s->ndof; q++) y[q] = 0.0;
  for (int e = 0; e < m->nelem; e++) {
    const double *Me = s->Me + (size_t)e * 81;
    for (int i = 0; i < 9; i++) {
      const int a = m->conn[9 * e + i];
      double sx = 0.0, sy = 0.0;
      for (int j = 0; j < 9; j++) {
        const int b = m->conn[9 * e + j];
        sx += Me[9 * i + j] * x[2 * b];
        sy += Me[9 * i + j] * x[2 * b + 1];
      }
      y[2 * a] += sx;
      y[2 * a + 1] += sy;
    }
  }
}

static double centre_line_w(const fe_mesh *m, const double *u, double r, double th)
{
  double v[2];
  fe_eval(m, u, r, th, v);
  return v[0] * cos(th) + v[1] * sin(th);
}

/* y = K_mask x over the elements of the regions in mask (x, y 2 nnode). */
static void stiff_mask(const fe_system *s, unsigned mask, const double *x, double *y)
{
  const fe_mesh *m = s->mesh;
  for (int q = 0; q < s->ndof; q++) y[q] = 0.0;
  for (int e = 0; e < m->nelem; e++) {
    if (!(mask & FE_MASK(m->ereg[e]))) continue;
    const double *Ke = s->Ke + (size_t)e * 324;
    double xe[18];
    for (int i = 0; i < 9; i++) {
      const int a = m->conn[9 * e + i];
      xe[2 * i] = x[2 * a];
      xe[2 * i + 1] = x[2 * a + 1];
    }
    for (int i = 0; i < 18; i++) {
      double v = 0.0;
      for (int j = 0; j < 18; j++) v += Ke[18 * i + j] * xe[j];
      y[2 * m->conn[9 * e + i / 2] + (i & 1)] += v;
    }
  }
}

typedef struct hot_cand {
  double score;
  int e, g;
} hot_cand;

static int hot_cmp(const void *a, const void *b)
{
  const hot_cand *x = a, *y = b;
  if (x->score != y->score) return x->score > y->score ? -1 : 1;
  if (x->e != y->e) return x->e < y->e ? -1 : 1;
  return x->g - y->g;
}

/* The stress influence of the reduction at its hot spots (mx->S): the
 * Gauss points of the beams and the posts most stressed under the two
 * boundary fields of the translation (unit y and z, each point scored by
 * the larger of its two von Mises stresses relative to that field's
 * largest), the hot_max best of them; for each, the stress components per
 * unit of each coordinate: the boundary fields sum_b psi_b T[b][c], then
 * the ni interior modes (vec, mass-normalised). */
static gs_status hot_spots(const fe_system *s, const double *psi, int nb, const double *T, int d,
                           const double *vec, fe_ges_matrices *mx, gs_error *err)
{
  const fe_mesh *m = s->mesh;
  const size_t nd = (size_t)s->ndof;
  const unsigned mask = FE_MASK(FE_BEAM) | FE_MASK_POSTS;
  int ne = 0;
  for (int e = 0; e < m->nelem; e++)
    if (mask & FE_MASK(m->ereg[e])) ne++;
  const int ncand = 9 * ne, nc = d + mx->ni;
  hot_cand *cand = gs_malloc((size_t)(ncand > 0 ? ncand : 1) * sizeof *cand);
  double *u2 = gs_calloc(2 * nd, sizeof *u2);
  double *vm2 = gs_malloc((size_t)(2 * (ncand > 0 ? ncand : 1)) * sizeof *vm2);
  gs_status st = GS_OK;
  if (!cand || !u2 || !vm2) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the stress hot spots");
    goto done;
  }
  /* the translation fields */
  for (int c = 0; c < 2; c++)
    for (int b = 0; b < nb; b++) {
      const double t = T[(size_t)b * (size_t)d + (size_t)c];
      if (t == 0.0) continue;
      const double *pb = psi + (size_t)b * nd;
      for (size_t q = 0; q < nd; q++) u2[(size_t)c * nd + q] += t * pb[q];
    }
  double big[2] = {0.0, 0.0};
  for (int c = 0; c < 2; c++) {
    int k = 0;
    for (int e = 0; e < m->nelem; e++) {
      if (!(mask & FE_MASK(m->ereg[e]))) continue;
      double sig[9][3];
      fe_stress_element(s, e, u2 + (size_t)c * nd, sig);
      for (int g = 0; g < 9; g++, k++) {
        vm2[2 * k + c] = fe_von_mises(sig[g]);
        if (vm2[2 * k + c] > big[c]) big[c] = vm2[2 * k + c];
      }
    }
  }
  {
    int k = 0;
    for (int e = 0; e < m->nelem; e++) {
      if (!(mask & FE_MASK(m->ereg[e]))) continue;
      for (int g = 0; g < 9; g++, k++) {
        const double a = big[0] > 0.0 ? vm2[2 * k] / big[0] : 0.0;
        const double b = big[1] > 0.0 ? vm2[2 * k + 1] / big[1] : 0.0;
        cand[k].score = a > b ? a : b;
        cand[k].e = e;
        cand[k].g = g;
      }
    }
  }
  qsort(cand, (size_t)ncand, sizeof *cand, hot_cmp);
  const int np = mx->hot_max < ncand ? mx->hot_max : ncand;
  mx->S = gs_calloc((size_t)np * 3 * (size_t)nc, sizeof *mx->S);
  mx->hot_e = gs_malloc((size_t)(np > 0 ? np : 1) * sizeof *mx->hot_e);
  if (!mx->S || !mx->hot_e) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the stress influence (%d points)", np);
    goto done;
  }
  for (int i = 0; i < np; i++) mx->hot_e[i] = cand[i].e;
  /* boundary: each psi_b's stress at the points, spread by T */
  for (int b = 0; b < nb + mx->ni; b++) {
    const double *u = b < nb ? psi + (size_t)b * nd : vec + (size_t)(b - nb) * nd;
    for (int i = 0; i < np; i++) {
      double sig[9][3];
      fe_stress_element(s, cand[i].e, u, sig);
      const double *sg = sig[cand[i].g];
      for (int r = 0; r < 3; r++) {
        double *row = mx->S + ((size_t)i * 3 + (size_t)r) * (size_t)nc;
        if (b < nb) {
          for (int c = 0; c < d; c++) row[c] += sg[r] * T[(size_t)b * (size_t)d + (size_t)c];
        } else {
          row[d + (b - nb)] = sg[r];
        }
      }
    }
  }
  mx->np = np;
done:
  if (st != GS_OK) {
    gs_free(mx->S);
    gs_free(mx->hot_e);
    mx->S = NULL;
    mx->hot_e = NULL;
    mx->np = 0;
  }
  gs_free(cand);
  gs_free(u2);
  gs_free(vm2);
  return st;
}

gs_status fe_ges_reduce(const fe_ges_layout *L, int level, int K, int tangent_free,
                        const fe_ges_loads *op, fe_ges_reduced *out, fe_ges_matrices *mx,
                        int interface, gs_error *err)
{
  const double t0 = gs_monotonic_s();
  memset(out, 0, sizeof *out);
  for (int k = 0; k <= FE_GES_KMAX; k++) out->lowest_Hz[k] = (double)NAN;
  out->interface_Hz = (double)NAN;
  if (mx) {
    mx->ni = mx->capped = mx->np = 0;
    mx->lam = mx->Mib = mx->S = NULL;
    mx->hot_e = NULL;
  }
  if (K < 1 || K > GS_MAX_MODES)
    return GS_FAIL(err, GS_EINPUT, "fe: reduction to K = %d harmonics outside 1..%d", K, GS_MAX_MODES);
  const int d = 2 + 2 * (K - 1), nb = tangent_free ? d + 2 * K + 2 : d, ne = nb - d;
  const double eR = (L->r_mid - L->r[0]) / L->r_mid;
  out->K = K;
  out->d = d;
  fe_mesh m;
  fe_system s = {0};
  gs_status st = fe_ges_mesh(L, FE_GES_WHOLE, level, &m, err);
  if (st != GS_OK) return st;
  const int nd = 2 * m.nnode;
  const size_t nbd = (size_t)nb * (size_t)nd, nbb = (size_t)nb * (size_t)nb;
  unsigned char *con = gs_calloc((size_t)nd, 1);
  double *psi = gs_malloc(nbd * sizeof *psi), *R = gs_malloc(nbd * sizeof *R);
  double *up = gs_malloc((size_t)nd * sizeof *up), *my = gs_malloc((size_t)nd * sizeof *my);
  double *u = gs_malloc((size_t)nd * sizeof *u);
  double *Kf = gs_malloc(nbb * sizeof *Kf), *Mf = gs_malloc(nbb * sizeof *Mf);
  double *Gf = gs_malloc(nbb * sizeof *Gf), *Gr = gs_malloc((size_t)(d * d) * sizeof *Gr);
  double *ky = gs_malloc((size_t)nd * sizeof *ky);
  double *T = gs_malloc(nbb * sizeof *T), *W = gs_malloc(nbb * sizeof *W);
  double *Kr = gs_malloc((size_t)(d * d) * sizeof *Kr), *Mr = gs_malloc((size_t)(d * d) * sizeof *Mr);
  double *A = gs_malloc(nbb * sizeof *A), *B = gs_malloc(nbb * sizeof *B);
  double *lam = gs_malloc((size_t)nb * sizeof *lam), *rhs = gs_malloc((size_t)nb * sizeof *rhs);
  if (!con || !psi || !R || !up || !my || !u || !Kf || !Mf || !T || !W || !Kr || !Mr || !A || !B ||
      !lam || !rhs || !Gf || !Gr || !ky) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the reduction to %d coordinates", nb);
    goto cleanup;
  }
  for (int q = 0; q < m.nnode; q++)
    if (m.grow[q] == m.gr - 1 || m.grow[q] == 0) con[2 * q] = con[2 * q + 1] = 1;
  if ((st = fe_system_create(&s, &m, L->mat, con, 0.0, err)) != GS_OK) goto cleanup;
  /* the constraint modes of the raceway shapes and their reactions */
  for (int i = 0; i < nb && st == GS_OK; i++) {
    for (int q = 0; q < nd; q++) up[q] = 0.0;
    for (int q = 0; q < m.nnode; q++) {
      if (m.grow[q] != 0) continue;
      const double th = atan2(m.y[q], m.x[q]);
      double ur, ut;
      if (tangent_free) free_shape(i, K, th, &ur, &ut);
      else ring_shape(i, th, eR, &ur, &ut);
      up[2 * q] = ur * cos(th) - ut * sin(th);
      up[2 * q + 1] = ur * sin(th) + ut * cos(th);
    }
    st = fe_system_solve(&s, NULL, up, psi + (size_t)i * (size_t)nd, R + (size_t)i * (size_t)nd, err);
  }
  if (st != GS_OK) goto cleanup;
  /* K_full[j][i] = psi_j . R_i (R_i on the constrained raceway, where psi_j
   * is the prescribed shape), M_full = psi^T M psi; symmetrised */
  for (int i = 0; i < nb; i++) {
    const double *Ri = R + (size_t)i * (size_t)nd;
    mass_full(&s, psi + (size_t)i * (size_t)nd, my);
    if (mx) stiff_mask(&s, FE_MASK_RING, psi + (size_t)i * (size_t)nd, ky);
    for (int j = 0; j < nb; j++) {
      const double *pj = psi + (size_t)j * (size_t)nd;
      double kv = 0.0, mv = 0.0, gv = 0.0;
      for (int q = 0; q < nd; q++) {
        kv += pj[q] * Ri[q];
        mv += pj[q] * my[q];
      }
      if (mx)
        for (int q = 0; q < nd; q++) gv += pj[q] * ky[q];
      Kf[(size_t)j * (size_t)nb + (size_t)i] = kv;
      Mf[(size_t)j * (size_t)nb + (size_t)i] = mv;
      Gf[(size_t)j * (size_t)nb + (size_t)i] = gv;
    }
  }
  for (int i = 0; i < nb; i++)
    for (int j = 0; j < i; j++) {
      const double k = 0.5 * (Kf[i * nb + j] + Kf[j * nb + i]), mm = 0.5 * (Mf[i * nb + j] + Mf[j * nb + i]);
      const double g = 0.5 * (Gf[i * nb + j] + Gf[j * nb + i]);
      Kf[i * nb + j] = Kf[j * nb + i] = k;
      Mf[i * nb + j] = Mf[j * nb + i] = mm;
      Gf[i * nb + j] = Gf[j * nb + i] = g;
    }
  /* T (nb x d): the coordinates' fields with the extra (tangential)
   * coordinates condensed statically, x_e = -K_ee^-1 K_er x_r */
  for (size_t q = 0; q < nbb; q++) T[q] = 0.0;
  for (int i = 0; i < d; i++) T[(size_t)i * (size_t)d + (size_t)i] = 1.0;
  if (ne > 0) {
    for (int a = 0; a < ne; a++)
      for (int b = 0; b < ne; b++) A[a * ne + b] = Kf[(d + a) * nb + d + b];
    for (int a = 0; a < ne; a++)
      for (int c = 0; c < d; c++) B[a * d + c] = -Kf[(d + a) * nb + c];
    if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', ne, d, A, ne, B, d) != 0) {
      st = GS_FAIL(err, GS_ESOLVER, "fe: the tangential block of the reduction is not positive definite");
      goto cleanup;
    }
    for (int a = 0; a < ne; a++)
      for (int c = 0; c < d; c++) T[(size_t)(d + a) * (size_t)d + (size_t)c] = B[a * d + c];
  }
  /* Kred = T^T Kf T, Mred = T^T Mf T, the ring's share T^T Gf T */
  for (int pass = 0; pass < (mx ? 3 : 2); pass++) {
    const double *F = pass == 2 ? Gf : pass ? Mf : Kf;
    double *O = pass == 2 ? Gr : pass ? Mr : Kr;
    for (int a = 0; a < nb; a++)
      for (int c = 0; c < d; c++) {
        double v = 0.0;
        for (int b = 0; b < nb; b++) v += F[a * nb + b] * T[(size_t)b * (size_t)d + (size_t)c];
        W[(size_t)a * (size_t)d + (size_t)c] = v;
      }
    for (int r = 0; r < d; r++)
      for (int c = 0; c < d; c++) {
        double v = 0.0;
        for (int a = 0; a < nb; a++) v += T[(size_t)a * (size_t)d + (size_t)r] * W[(size_t)a * (size_t)d + (size_t)c];
        O[r * d + c] = v;
      }
  }
  if (mx) {
    memcpy(mx->K, Kr, (size_t)(d * d) * sizeof *Kr);
    memcpy(mx->M, Mr, (size_t)(d * d) * sizeof *Mr);
    memcpy(mx->Kring, Gr, (size_t)(d * d) * sizeof *Gr);
  }
  /* the fixed-interface modes: the system above holds the raceway and the
   * body already; the lowest (interface), and the interior modes below
   * mx->f_cut with their mass coupling phi_i^T M (psi T) */
  {
    const int want = mx && mx->f_cut > 0.0 && mx->ni_max > 0 ? mx->ni_max : interface ? 1 : 0;
    if (want > 0) {
      double *lv = gs_malloc((size_t)want * sizeof *lv);
      double *vec = gs_malloc((size_t)want * (size_t)nd * sizeof *vec);
      int found = 0;
      if (!lv || !vec) {
        gs_free(lv);
        gs_free(vec);
        st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d fixed-interface modes", want);
        goto cleanup;
      }
      st = fe_system_modes(&s, want, lv, vec, &found, err);
      /* the lowest mode: with an interior, as the one-mode solve of a build
       * without one finds it, to the bit (its own solve, lv and vec kept
       * for the interior): such a build's every double is then this one's
       * boundary (fe_support.c, boundary_twin) */
      double l1 = found >= 1 ? lv[0] : 0.0;
      int f1 = found;
      if (st == GS_OK && want > 1 && interface) {
        double *v1 = gs_malloc((size_t)nd * sizeof *v1);
        if (!v1) st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the fixed-interface mode");
        else st = fe_system_modes(&s, 1, &l1, v1, &f1, err);
        gs_free(v1);
      }
      if (st == GS_OK && f1 >= 1) out->interface_Hz = sqrt(l1 > 0.0 ? l1 : 0.0) / (2.0 * GS_PI);
      if (st == GS_OK && mx && mx->f_cut > 0.0) {
        const double lcut = (2.0 * GS_PI * mx->f_cut) * (2.0 * GS_PI * mx->f_cut);
        int ni = 0;
        while (ni < found && lv[ni] < lcut) ni++;
        mx->capped = ni == want;
        if (ni > 0) {
          mx->lam = gs_malloc((size_t)ni * sizeof *mx->lam);
          mx->Mib = gs_malloc((size_t)ni * (size_t)d * sizeof *mx->Mib);
          if (!mx->lam || !mx->Mib)
            st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for %d interior modes", ni);
          for (int i = 0; i < ni && st == GS_OK; i++) {
            mx->lam[i] = lv[i];
            mass_full(&s, vec + (size_t)i * (size_t)nd, my);
            for (int b = 0; b < nb; b++) {
              const double *pb = psi + (size_t)b * (size_t)nd;
              double v = 0.0;
              for (int q = 0; q < nd; q++) v += my[q] * pb[q];
              rhs[b] = v;
            }
            for (int c = 0; c < d; c++) {
              double v = 0.0;
              for (int b = 0; b < nb; b++) v += rhs[b] * T[(size_t)b * (size_t)d + (size_t)c];
              mx->Mib[(size_t)i * (size_t)d + (size_t)c] = v;
            }
          }
          mx->ni = st == GS_OK ? ni : 0;
        }
      }
      if (st == GS_OK && mx && mx->hot_max > 0)
        st = hot_spots(&s, psi, nb, T, d, vec, mx, err);
      gs_free(lv);
      gs_free(vec);
      if (st != GS_OK) goto cleanup;
    } else if (mx && mx->hot_max > 0) {
      if ((st = hot_spots(&s, psi, nb, T, d, NULL, mx, err)) != GS_OK) goto cleanup;
    }
  }
  /* radial stiffness: the translation block with the flexure condensed */
  if (d > 2) {
    const int f = d - 2;
    for (int i = 0; i < f; i++)
      for (int j = 0; j < f; j++) A[i * f + j] = Kr[(i + 2) * d + (j + 2)];
    for (int i = 0; i < f; i++)
      for (int c = 0; c < 2; c++) B[i * 2 + c] = Kr[(i + 2) * d + c];
    if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', f, 2, A, f, B, 2) != 0) {
      st = GS_FAIL(err, GS_ESOLVER, "fe: the reduced flexure stiffness is not positive definite");
      goto cleanup;
    }
    double S[2][2];
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++) {
        double v = Kr[a * d + b];
        for (int i = 0; i < f; i++) v -= Kr[a * d + (i + 2)] * B[i * 2 + b];
        S[a][b] = v;
      }
    out->k_radial = 0.5 * (S[0][0] + S[1][1]);
  } else {
    out->k_radial = 0.5 * (Kr[0] + Kr[3]);
  }
  /* modes of (Kred, Mred), the dominant wave number by the diagonal mass */
  memcpy(A, Kr, (size_t)(d * d) * sizeof *A);
  memcpy(B, Mr, (size_t)(d * d) * sizeof *B);
  if (LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', d, A, d, B, d, lam) != 0) {
    st = GS_FAIL(err, GS_ESOLVER, "fe: the reduced eigenproblem failed");
    goto cleanup;
  }
  for (int mo = 0; mo < d; mo++) {
    const int kb = ring_mode_wave_number(A + mo, d, Mr, d + 1, K);
    if (kb <= FE_GES_KMAX && isnan(out->lowest_Hz[kb]))
      out->lowest_Hz[kb] = sqrt(lam[mo] > 0.0 ? lam[mo] : 0.0) / (2.0 * GS_PI);
  }
  /* the cos-law raceway load of fe_ges_analyse (resultant 1 kN along +x,
   * p0 cos theta over the loaded half, 1440 points), then the roller
   * loads as radial point loads on the raceway, as they are and turned;
   * the field is the coordinates' fields summed */
  const int nt = op && op->count > 0 ? 3 : 1;
  for (int t = 0; t < nt && st == GS_OK; t++) {
    {
      const double turn = t == 2 ? GS_PI / op->count : 0.0;
      for (int i = 0; i < d; i++) rhs[i] = 0.0;
      if (t == 0) {
        const int npt = 1440;
        for (int j = 0; j < npt; j++) {
          const double th = -0.5 * GS_PI + GS_PI * (j + 0.5) / npt;
          const double Fj = 1000.0 / (0.5 * GS_PI) * cos(th) * (GS_PI / npt); /* p0 r0 b dtheta */
          for (int i = 0; i < d; i++) {
            double ur, ut;
            if (tangent_free) free_shape(i, K, th, &ur, &ut);
            else ring_shape(i, th, eR, &ur, &ut);
            rhs[i] += Fj * ur;
          }
        }
      } else
        for (int j = 0; j < op->count; j++) {
          if (!(op->q[j] > 0.0)) continue;
          for (int i = 0; i < d; i++) {
            double ur, ut;
            if (tangent_free) free_shape(i, K, op->theta[j] + turn, &ur, &ut);
            else ring_shape(i, op->theta[j] + turn, eR, &ur, &ut);
            rhs[i] += op->q[j] * ur;
          }
        }
      memcpy(A, Kr, (size_t)(d * d) * sizeof *A);
      if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', d, 1, A, d, rhs, 1) != 0) {
        st = GS_FAIL(err, GS_ESOLVER, "fe: the reduced stiffness is not positive definite");
        break;
      }
      for (int q = 0; q < nd; q++) u[q] = 0.0;
      for (int a = 0; a < nb; a++) {
        double xa = 0.0;
        for (int c = 0; c < d; c++) xa += T[(size_t)a * (size_t)d + (size_t)c] * rhs[c];
        const double *pa = psi + (size_t)a * (size_t)nd;
        for (int q = 0; q < nd; q++) u[q] += xa * pa[q];
      }
      if (t == 0) {
        double mean[2];
        fe_mass_mean(&s, FE_MASK_RING, u, mean);
        out->k_radial_cos = 1000.0 / mean[0];
        continue;
      }
      double *w = t == 2 ? out->w_roller_turned : out->w_roller;
      for (int j = 0; j < op->count; j++) w[j] = centre_line_w(&m, u, L->r_mid, op->theta[j] + turn);
    }
  }
  out->wall_s = gs_monotonic_s() - t0;
cleanup:
  if (st != GS_OK && mx) {
    gs_free(mx->lam);
    gs_free(mx->Mib);
    gs_free(mx->S);
    gs_free(mx->hot_e);
    mx->lam = mx->Mib = mx->S = NULL;
    mx->hot_e = NULL;
    mx->ni = mx->np = 0;
  }
  fe_system_destroy(&s);
  fe_mesh_free(&m);
  gs_free(con);
  gs_free(psi);
  gs_free(R);
  gs_free(up);
  gs_free(my);
  gs_free(u);
  gs_free(Kf);
  gs_free(Mf);
  gs_free(Gf);
  gs_free(Gr);
  gs_free(ky);
  gs_free(T);
  gs_free(W);
  gs_free(Kr);
  gs_free(Mr);
  gs_free(A);
  gs_free(B);
  gs_free(lam);
  gs_free(rhs);
  return st;
}
