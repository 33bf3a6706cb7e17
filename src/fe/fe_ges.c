/*
 * fe_ges.c - the outer ring and the GES as finite elements (fe_ges.h):
 * layout from the parameters, the three meshes, one beam's stiffness, and
 * the whole structure's stiffness, roller-load response, stresses and
 * classified modes from one factorisation.
 */
#include "fe/fe_ges.h"
#include "base/alloc.h"
#include "base/units.h"
#include "physics/geometry.h"

#include <math.h>
#include <string.h>
#include <time.h>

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

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

gs_status fe_ges_analyse(const fe_ges_layout *L, int level, double load_angle,
                         const fe_ges_loads *op, const fe_ges_loads *stress_loads, int nmodes,
                         fe_ges_result *res, gs_error *err)
{
  const double t0 = now_s();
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
  res->wall_s = now_s() - t0;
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
