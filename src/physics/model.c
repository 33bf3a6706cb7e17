/*
 * model.c - planar or spatial dynamics of a cylindrical roller bearing on a
 * rigid (BRS) or groove elastic (GES) support with a flexible outer ring
 * (shared/MODEL.md sections 2-10; docs/model.md gives the equations as
 * implemented, the sign conventions and every deviation from MODEL.md).
 *
 * Spatial model (model.dof = spatial, docs/model.md section 12): each
 * roller's block adds tilt beta (about e_t: slice k at x_k sits x_k beta
 * further out) and skew psi (about -e_r: slice k sits x_k psi ahead) and
 * their rates, then x_a, xdot_a (stride 11).  Slice approaches inner
 * delta_i + x_a gamma_m cos(theta - lambda) + x_k tau_i - c_k,
 * tau_i = gamma_m cos(theta - lambda) - beta (inner ring misaligned by
 * gamma_m about e_t(lambda)), outer delta_o + x_k beta - c_k; tilt moment
 * M_i - M_o (M = sum q_k x_k) + tilt damping + (D/2)(T_x,i - T_x,o); skew
 * moment sum x_k T_k (slice tractions with vector slip, axial slip from
 * skew) + the two-ended pocket (l/2)(P+ - P-); Euler terms
 *   J_d beta'' = M_b - J_x w (psi' + th' beta) + J_d th' (2 psi' + th' beta)
 *   J_d psi''  = M_p + J_x w (beta' - th' psi) - J_d th' (2 beta' - th' psi)
 * with J_d = m_b (D^2/16 + l^2/12).  Axial motion x_a, xdot_a (stride 11):
 *   m_b x_a'' = T_x,i + T_x,o - F_i gamma_m cos(theta - lambda) - sum e F_(e,y)
 * (slice tractions with the axial slip, the misaligned raceway's leaning
 * normal, the roller-end / rib contacts of src/physics/flange.h: two points per
 * end at y = +-b_f, d = e (x_a - h_f beta - y psi) - s_e/2, K_f/2 each,
 * tilt moment h_f sum e F, skew-guiding couple sum e y F, rib friction per
 * point on the radial/tangential, spin, tilt and skew equations, its
 * reaction on the outer ring translation).  The planar code path is unchanged.
 *
 * Bodies and equations (SI; azimuth from +Y towards +Z, e_r = (cos, sin),
 * e_t = (-sin, cos); forces ON the body named):
 *
 *   roller j (polar, centrifugal force from the polar form):
 *     m_b (r'' - r th'^2) = F_r,   m_b (r th'' + 2 r' th') = F_t,
 *     J_b w' = M;   m_b = rho pi D^2 l / 4,  J_b = m_b D^2 / 8
 *   inner ring: m_i c_i'' = F_r (cos la, sin la) + m_i g + m_u e_u w_i^2
 *     (cos w_i t, sin w_i t) - sum (inner contact forces on the rollers)
 *   outer ring (GES only): m_o c_o'' = contacts + land reaction + beams +
 *     stop + m_o g;  modes k = 2..K: M_k a_k'' + C_k a_k' + K_k a_k = Qa_k
 *     (ring.h), the beam forces -K_rt [u_r, u_t] at every end B_p folded
 *     into one constant stiffness matrix of the ring coordinates
 *     (y_o, z_o, a_2, b_2, ..) built once in model_create.
 *   cage: m_c c_c'' = pocket + land forces, J_c th_c'' = their torques +
 *     windage.
 *
 * Contacts (MODEL.md section 4).  p_j = r (cos th, sin th).  Inner:
 *   n_i = (p_j - c_i)/|p_j - c_i|, delta_i = R_ir + D/2 - |p_j - c_i|,
 *   force on the roller +F_i n_i.  Outer: n_o = (p_j - c_o)/|.|,
 *   delta_o = |p_j - c_o| + D/2 - R_or - w_o(th_j), force on the roller
 *   -F_o n_o plus F_o w_o'(th_j)/r along e_t (the gradient of delta_o in
 *   th_j: the normal of the flexed raceway), on the ring +F_o n_o and the
 *   modal loads F_o (cos k th_j, sin k th_j): every normal force is minus the
 *   gradient of the slice potential, so the undamped model conserves energy
 *   (tests/test_model.c).  F = max(0, Q + c_n delta' fade) (contact.h).
 * Traction (section 5): t = (-n_z, n_y); race speed u_r = (v_ring - v_j).t
 *   + w_ring R_race (+ flexural tangential speed at the outer race), roller
 *   u_b = -w_j D/2 (inner), +w_j D/2 (outer); du = u_r - u_b, ubar mean,
 *   s = du / smooth max(|ubar|, u_min); T = mu(s) F along +t on the roller,
 *   -T t on the race; spin moments -(D/2) T_i and +(D/2) T_o.
 *   At no slip (r th' = w_i R_ir - r th', w_j = -2 r th'/D) du = 0 at both.
 * Pocket (section 6), land (7), drag and windage (7): cage.h.
 *
 * The same code runs the quasi-static mode (MODEL_QUASISTATIC: normal
 * elastic contact forces, beams, stop, gravity and the radial load only)
 * that src/solve/qs.c solves, so the static and dynamic models agree by
 * construction.  model_rhs allocates nothing and does no I/O; it returns
 * 1 (recoverable) for non-finite states or results and for a roller that
 * left the bearing (|r - d_m/2| > D/2).
 *
 * Files: this one holds the physics (construction, the rollers, rings and
 * cage, the quasi-static balances of src/solve/qs.c); the diagnostics
 * probe is in model_probe.c, the energy in model_energy.c, the
 * quasi-static ring's flexure solver in src/physics/qs_ring.c, the inside
 * they share (and the warm-start contract) in model_impl.h.
 */
#include "physics/model.h"
#include "physics/geometry.h"
#include "physics/model_impl.h"
#include "base/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "physics/cage.h"
#include "physics/contact.h"
#include "physics/flange.h"
#include "physics/ges.h"
#include "physics/lube.h"
#include "physics/ring.h"
#include "physics/support.h"

/* Tilt or skew beyond which a roller counts as having left the bearing
 * (the pocket clearance allows a few milliradians), rad; likewise an axial
 * position beyond l/2 (the ribs stop it at s_e/2). */
#define MODEL_ANGLE_MAX 0.2

/* -- small helpers -------------------------------------------------- */

static double qs_load(void *ctx, int j, double delta, double *k);

static int all_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* -- spatial slices ------------------------------------------------- */

/* -- construction --------------------------------------------------- */


const model_layout *model_get_layout(const model *m) { return &m->L; }
const gs_params *model_get_params(const model *m) { return &m->p; }
void model_get_masses(const model *m, model_masses *out) { *out = m->mass; }
void model_set_flags(model *m, unsigned flags) { m->flags = flags; }
unsigned model_get_flags(const model *m) { return m->flags; }
void model_set_load_scale(model *m, double s) { m->load_scale = s; }

void model_destroy(model *m)
{
  if (!m) return;
  gs_free(m->ends_c);
  gs_free(m->ends_s);
  gs_free(m->kc);
  gs_free(m->kcd_k);
  gs_free(m->kcd_c);
  gs_free(m->xr);
  gs_free(m->vr);
  gs_free(m->fr);
  gs_free(m->ck);
  gs_free(m->qm);
  gs_free(m->qm2);
  gs_free(m->sk);
  gs_free(m->tab_c);
  gs_free(m->tab_s);
  gs_free(m->ydot_ws);
  gs_free(m->flex_tab);
  gs_free(m->jy);
  gs_free(m->jf0);
  gs_free(m->jf1);
  gs_free(m->kff_i);
  gs_free(m->kff_j);
  gs_free(m->kff_v);
  gs_free(m->kft_i);
  gs_free(m->kft_j);
  gs_free(m->kft_v);
  qsr_free(&m->qs);
  gs_free(m->qs_ft);
  gs_free(m->qs_tilt);
  gs_free(m->qs_ym);
  fe_support_free(&m->fes);
  gs_free(m);
}

/* Row r (0: u_r, 1: u_t) of the map from ring coordinates to the sleeve
 * displacement at azimuth e, written into row[dimr]. */
static void ring_map_row(const model *m, double e, int r, double *row)
{
  const double c = cos(e), s = sin(e);
  row[0] = r == 0 ? c : -s;
  row[1] = r == 0 ? s : c;
  for (int q = 0; q < m->nm; q++) {
    const double k = (double)(q + 2);
    const double ck = cos(k * e), sk = sin(k * e);
    row[2 + 2 * q] = r == 0 ? ck : -sk / k;
    row[3 + 2 * q] = r == 0 ? sk : ck / k;
  }
}

/* The dense ring stiffness Kd and damping Cd (d x d, zeroed; B: 2 d
 * scratch): the coupling's beam matrix, Kt in the translation block and Kx
 * in every block that involves the flexure (ges_coupling_K), mapped by the
 * ends of every beam, beta times it as damping, plus the modes' own. */
static void assemble_ring(model *m, double *Kd, double *Cd, double *B)
{
  const int d = m->dimr;
  if (m->fes.Kd) {
    /* the reduced support (docs/model.md "The FE-reduced support"): the
     * boundary's stiffness whole, beta times the support's share as
     * damping, each flexure coordinate damped as its ring share's mode,
     * 2 zeta_r sqrt(Kring_ii M_i); the interior modes (unit mass,
     * lam_i, 2 zeta_g omega_i) in the coordinates qt = q + Mib x_b, in
     * which the mass is block diagonal: K' = T^T K T with T = [I 0; -Mib I],
     * the same for C */
    const fe_support *S = &m->fes;
    const int db = S->d, ni = m->ni;
    for (int i = 0; i < db; i++)
      for (int j = 0; j < db; j++) {
        Kd[i * d + j] = S->Kd[i * db + j];
        Cd[i * d + j] = m->beta * (S->Kd[i * db + j] - S->Kring[i * db + j]);
      }
    for (int q = 0; q < m->nm; q++)
      for (int a = 0; a < 2; a++) {
        const int i = 2 + 2 * q + a;
        const double kr = S->Kring[i * db + i];
        Cd[i * d + i] += 2.0 * m->p.ring.damping_ratio * sqrt((kr > 0.0 ? kr : 0.0) * m->mass.modal[q + 2]);
      }
    for (int r = 0; r < ni; r++) {
      const double lam = S->lam[r], cq = 2.0 * m->p.ges.damping_ratio * sqrt(lam > 0.0 ? lam : 0.0);
      const double *g = S->Mib + (size_t)r * (size_t)db;
      const int ir = db + r;
      for (int i = 0; i < db; i++) {
        for (int j = 0; j < db; j++) {
          Kd[i * d + j] += g[i] * lam * g[j];
          Cd[i * d + j] += g[i] * cq * g[j];
        }
        Kd[i * d + ir] = Kd[ir * d + i] = -g[i] * lam;
        Cd[i * d + ir] = Cd[ir * d + i] = -g[i] * cq;
      }
      Kd[ir * d + ir] = lam;
      Cd[ir * d + ir] = cq;
    }
    return;
  }
  double Kt[2][2], Kx[2][2];
  ges_coupling_K(&m->beam, m->coupling, 0, Kt);
  ges_coupling_K(&m->beam, m->coupling, 1, Kx);
  for (int p = 0; p < m->nbeam; p++) {
    ring_map_row(m, m->beam_eps[p], 0, B);
    ring_map_row(m, m->beam_eps[p], 1, B + d);
    for (int i = 0; i < d; i++)
      for (int j = 0; j < d; j++) {
        const double(*Kb)[2] = i < 2 && j < 2 ? Kt : Kx;
        double v = 0.0;
        for (int a = 0; a < 2; a++)
          for (int b = 0; b < 2; b++) v += B[a * d + i] * Kb[a][b] * B[b * d + j];
        Kd[i * d + j] += v;
      }
  }
  for (int i = 0; i < d * d; i++) Cd[i] = m->beta * Kd[i];
  for (int q = 0; q < m->nm; q++) {
    const int k = q + 2;
    for (int a = 0; a < 2; a++) {
      const int i = 2 + 2 * q + a;
      Kd[i * d + i] += m->ring.Kk[k];
      Cd[i * d + i] += m->ring.C[k];
    }
  }
}

/* The flexure rows of the thresholded ring matrix m->kc (cnt entries at
 * most), for qs_flexure: K_ff (flexure-flexure) and K_ft (flexure-
 * translation). */
static gs_status flexure_rows(model *m, int cnt, gs_error *err)
{
  const size_t nz = (size_t)(cnt > 0 ? cnt : 1);
  m->kff_i = gs_malloc(nz * sizeof(int));
  m->kff_j = gs_malloc(nz * sizeof(int));
  m->kff_v = gs_malloc(nz * sizeof(double));
  m->kft_i = gs_malloc(nz * sizeof(int));
  m->kft_j = gs_malloc(nz * sizeof(int));
  m->kft_v = gs_malloc(nz * sizeof(double));
  if (!m->kff_i || !m->kff_j || !m->kff_v || !m->kft_i || !m->kft_j || !m->kft_v)
    return GS_FAIL(err, GS_ENOMEM, "model: out of memory (ring matrices)");
  m->nkff = m->nkft = 0;
  for (int e = 0; e < m->nkc; e++) {
    const ring_entry *E = &m->kc[e];
    if (E->i < 2 || E->k == 0.0) continue;
    if (E->j >= 2) {
      m->kff_i[m->nkff] = E->i - 2;
      m->kff_j[m->nkff] = E->j - 2;
      m->kff_v[m->nkff++] = E->k;
    } else {
      m->kft_i[m->nkft] = E->i - 2;
      m->kft_j[m->nkft] = E->j;
      m->kft_v[m->nkft++] = E->k;
    }
  }
  return GS_OK;
}

/* Constant ring + beam matrices as a list of nonzeros. */
static gs_status build_ring_matrices(model *m, gs_error *err)
{
  gs_status st = GS_OK;
  const int d = m->dimr;
  double *Kd = gs_calloc((size_t)(d * d), sizeof *Kd);
  double *Cd = gs_calloc((size_t)(d * d), sizeof *Cd);
  double *B = gs_calloc((size_t)(2 * d), sizeof *B);
  if (!Kd || !Cd || !B) {
    st = GS_FAIL(err, GS_ENOMEM, "model: out of memory (ring matrices)");
    goto cleanup;
  }
  assemble_ring(m, Kd, Cd, B);
  /* entries that vanish by the symmetry of the equally spaced beams come
   * out as rounding noise: drop them relative to the largest entry */
  double kmax = 0.0, cmax = 0.0;
  for (int i = 0; i < d * d; i++) {
    kmax = fmax(kmax, fabs(Kd[i]));
    cmax = fmax(cmax, fabs(Cd[i]));
  }
  const double ktol = 1e-13 * kmax, ctol = 1e-13 * cmax;
  int cnt = 0;
  for (int i = 0; i < d * d; i++)
    if (fabs(Kd[i]) > ktol || fabs(Cd[i]) > ctol) cnt++;
  m->kc = gs_malloc((size_t)(cnt > 0 ? cnt : 1) * sizeof *m->kc);
  if (!m->kc) {
    st = GS_FAIL(err, GS_ENOMEM, "model: out of memory (ring matrices)");
    goto cleanup;
  }
  m->nkc = 0;
  for (int i = 0; i < d; i++)
    for (int j = 0; j < d; j++) {
      const double kv = Kd[i * d + j], cv = Cd[i * d + j];
      if (fabs(kv) > ktol || fabs(cv) > ctol) {
        m->kc[m->nkc].i = i;
        m->kc[m->nkc].j = j;
        m->kc[m->nkc].k = fabs(kv) > ktol ? kv : 0.0;
        m->kc[m->nkc].c = fabs(cv) > ctol ? cv : 0.0;
        m->nkc++;
      }
    }
  /* the FE-reduced support fills the matrix: outer_rhs then runs down its
   * columns, so that the rows' sums vectorise (each row still sums its
   * entries in the list's order, j ascending: the same doubles) */
  if (4 * cnt > d * d) {
    m->kcd_k = gs_calloc((size_t)(d * d), sizeof *m->kcd_k);
    m->kcd_c = gs_calloc((size_t)(d * d), sizeof *m->kcd_c);
    if (!m->kcd_k || !m->kcd_c) {
      st = GS_FAIL(err, GS_ENOMEM, "model: out of memory (ring matrices)");
      goto cleanup;
    }
    for (int e = 0; e < m->nkc; e++) {
      const ring_entry *E = &m->kc[e];
      m->kcd_k[E->j * d + E->i] = E->k;
      m->kcd_c[E->j * d + E->i] = E->c;
    }
  }
  if (m->qsr) st = flexure_rows(m, cnt, err);
cleanup:
  gs_free(Kd);
  gs_free(Cd);
  gs_free(B);
  return st;
}

/* The model's dimensions and the checks of what it cannot use: kind,
 * roller count, geometry, slices, raceway radii, rib contact, cage. */
static gs_status create_geometry(model *m, gs_error *err)
{
  const gs_params *p = &m->p;
  const bearing_params *b = &p->bearing;
  if (p->model.dof != DOF_PLANAR && p->model.dof != DOF_SPATIAL) {
    return GS_FAIL(err, GS_EINPUT, "model: model.dof must be planar or spatial");
  }
  m->sp = p->model.dof == DOF_SPATIAL;
  m->stride = m->sp ? 11 : 5;
  m->mis = m->sp ? p->operating.misalignment : 0.0;
  m->Z = b->roller_count;
  if (m->Z < 3 || m->Z > GS_MAX_ROLLERS) {
    return GS_FAIL(err, GS_EINPUT, "model: roller count %d outside 3..%d", m->Z,
                   GS_MAX_ROLLERS);
  }
  m->D = b->roller_diameter;
  m->len = b->roller_length;
  m->dm = b->pitch_diameter;
  m->halfD = 0.5 * m->D;
  {
    /* -0.5 cm rho w|w| r^5 with cm = 3.87 / sqrt(Re), Re = rho |w| r^2 / mu */
    const double rho = lube_mixture_density(&p->lube), mu = lube_mixture_viscosity(&p->lube);
    const double r = m->halfD, r5 = r * r * r * r * r, re1 = rho * r * r / mu;
    m->wind_lam = re1 > 0.0 ? -0.5 * 3.87 * rho * r5 / sqrt(re1) : 0.0;
    m->wind_wlam = re1 > 0.0 ? 2.0e5 / re1 : 0.0;
  }
  if (!(m->D > 0.0) || !(m->len > 0.0) || !(m->dm > m->D) || !(b->E > 0.0) ||
      !(b->density > 0.0) || !(b->clearance > -m->D)) {
    return GS_FAIL(err, GS_EINPUT,
                   "model: need D > 0, l > 0, d_m > D, E > 0, density > 0 "
                   "(D = %g m, l = %g m, d_m = %g m)",
                   m->D, m->len, m->dm);
  }
  if (p->model.slices < 1 || p->model.slices > GS_MAX_SLICES) {
    return GS_FAIL(err, GS_EINPUT, "model: slices %d outside 1..%d", p->model.slices,
                   GS_MAX_SLICES);
  }
  m->R_ir = geometry_inner_raceway_radius(b);
  m->R_or = geometry_outer_raceway_radius(b);
  if (!(m->R_ir > 0.5 * b->bore)) {
    return GS_FAIL(err, GS_EINPUT,
                   "model: inner raceway radius %g m not outside the bore radius %g m",
                   m->R_ir, 0.5 * b->bore);
  }
  if (m->sp && !(b->flange_height >= 0.0 && b->flange_height <= m->halfD &&
                 b->flange_clearance >= 0.0 && b->flange_end_radius > 0.0 &&
                 b->flange_friction >= 0.0 && b->flange_band_halfwidth >= 0.0 &&
                 b->flange_band_halfwidth <= m->halfD)) {
    return GS_FAIL(err, GS_EINPUT,
                   "model: flange contact needs 0 <= h_f <= D/2, s_e >= 0, R_f > 0, "
                   "mu_f >= 0, 0 <= b_f <= D/2 (h_f = %g m, s_e = %g m, R_f = %g m, "
                   "b_f = %g m)",
                   b->flange_height, b->flange_clearance, b->flange_end_radius,
                   b->flange_band_halfwidth);
  }
  if (!(p->cage.mass > 0.0) || !(p->cage.inertia > 0.0)) {
    return GS_FAIL(err, GS_EINPUT, "model: cage mass and inertia must be > 0");
  }
  return GS_OK;
}

/* Masses of the rollers, the inner ring and the cage (model_masses). */
static void create_masses(model *m)
{
  const gs_params *p = &m->p;
  const bearing_params *b = &p->bearing;
  model_masses *ms = &m->mass;
  ms->roller = b->density * GS_PI * m->D * m->D * m->len / 4.0;
  ms->roller_inertia = ms->roller * m->D * m->D / 8.0;
  ms->roller_inertia_diametral = ms->roller * (m->D * m->D / 16.0 + m->len * m->len / 12.0);
  const double rb = 0.5 * b->bore;
  ms->inner = (b->inner_ring_mass > 0.0
                   ? b->inner_ring_mass
                   : b->density * GS_PI * (m->R_ir * m->R_ir - rb * rb) * b->width) +
              (b->shaft_mass > 0.0 ? b->shaft_mass : 0.0);
  ms->cage = p->cage.mass;
  ms->cage_inertia = p->cage.inertia;
}

/* Radial load and gravity components, shaft speed, unbalance. */
static void create_loads(model *m)
{
  const operating_params *op = &m->p.operating;
  m->Fr_y = op->radial_load * cos(op->load_angle);
  m->Fr_z = op->radial_load * sin(op->load_angle);
  m->g_y = op->gravity * cos(op->gravity_angle);
  m->g_z = op->gravity * sin(op->gravity_angle);
  m->w_i = op->speed;
  m->cla = cos(op->load_angle);
  m->sla = sin(op->load_angle);
  m->unbalance = op->unbalance;
}

/* Line contact of the raceways, reduced radii, pocket and rib contact
 * constants, damping and smoothing, the pocket azimuths. */
static void create_contacts(model *m)
{
  const gs_params *p = &m->p;
  const bearing_params *b = &p->bearing;
  contact_line_init(&m->line, b, p->model.slices, contact_eprime(b->E, b->nu, b->E, b->nu));
  m->Rx_i = m->D * (m->dm - m->D) / (2.0 * m->dm);
  m->Rx_o = m->D * (m->dm + m->D) / (2.0 * m->dm);
  {
    const double Ec = p->cage.E > 0.0 ? p->cage.E : b->E;
    m->Kp = contact_line_stiffness(contact_eprime(b->E, b->nu, Ec, p->cage.nu), m->len);
  }
  if (m->sp) {
    m->Kf = flange_stiffness(contact_eprime(b->E, b->nu, b->E, b->nu), b->flange_end_radius);
    m->hf = b->flange_height;
    m->se2 = 0.5 * b->flange_clearance;
    m->bf = b->flange_band_halfwidth;
  }
  m->zeta_c = p->lube.film_damping_ratio;
  m->smooth = p->model.contact_smoothing;
  m->cage_ri = 0.5 * (m->dm - m->D);
  for (int j = 0; j < m->Z; j++) {
    const double a = 2.0 * GS_PI * (double)j / (double)m->Z;
    m->cos_pocket[j] = cos(a);
    m->sin_pocket[j] = sin(a);
  }
}

/* The FE-reduced support's masses (the diagonal of the boundary's mass in
 * the interior's coordinates) and its condensed radial stiffness *krad. */
static gs_status reduced_support_masses(model *m, double *krad, gs_error *err)
{
  gs_status st;
  const gs_params *p = &m->p;
  model_masses *ms = &m->mass;
  /* the reduced support: the diagonal of its mass (the translation's
   * and each harmonic's, a_k and b_k averaged), and its radial
   * stiffness with the flexure condensed (docs/model.md "The
   * FE-reduced support") */
  /* the interior modes belong to the modal ring (the quasi-static
   * and the rigid ring are static condensations) */
  if ((st = support_fe(p, &m->fes, err)) != GS_OK) return st;
  const int d = m->fes.d;
  m->ni = m->fes.ni;
  /* the boundary's mass in the interior's coordinates qt: M_bb -
   * Mib^T Mib, of which the diagonal */
  double mdiag[2 + 2 * GS_MAX_MODES];
  for (int i = 0; i < d; i++) {
    double v = m->fes.M[i * d + i];
    for (int r = 0; r < m->ni; r++) v -= m->fes.Mib[(size_t)r * (size_t)d + (size_t)i] * m->fes.Mib[(size_t)r * (size_t)d + (size_t)i];
    mdiag[i] = v;
  }
  ms->outer = 0.5 * (mdiag[0] + mdiag[1]);
  for (int k = 2; k <= m->K; k++) {
    const int i = 2 + 2 * (k - 2);
    ms->modal[k] = 0.5 * (mdiag[i] + mdiag[i + 1]);
  }
  *krad = m->fes.k_radial;
  return GS_OK;
}

/* cos, sin of the beam ends' azimuths, and of k times them for each mode
 * (ends_c, ends_s: 2 nbeam x nm, allocated here). */
static gs_status beam_end_trig(model *m, gs_error *err)
{
  const int ne = 2 * m->nbeam, nmm = m->nm > 0 ? m->nm : 1;
  m->ends_c = gs_malloc((size_t)(ne * nmm) * sizeof(double));
  m->ends_s = gs_malloc((size_t)(ne * nmm) * sizeof(double));
  if (!m->ends_c || !m->ends_s) {
    return GS_FAIL(err, GS_ENOMEM, "model: out of memory");
  }
  for (int e = 0; e < ne; e++) {
    const double az = m->beam_eps[e / 2] + ((e & 1) ? m->beam.phi : 0.0);
    m->ends_cos1[e] = cos(az);
    m->ends_sin1[e] = sin(az);
    trig_fill(m->ends_cos1[e], m->ends_sin1[e], m->nm, m->ends_c + e * nmm,
              m->ends_s + e * nmm);
  }
  return GS_OK;
}

/* The quasi-static ring's solver and its workspace (before the ring
 * matrices; its flexure's stiffness is set after them). */
static gs_status create_qs_ring(model *m, gs_error *err)
{
  const size_t dq = (size_t)(2 * m->nm), Z = (size_t)m->Z;
  const int bad = qsr_init(&m->qs, (int)dq, m->Z);
  m->qs.load = qs_load;
  m->qs.ctx = m;
  m->qs_ft = gs_calloc(dq, sizeof(double));
  m->qs_tilt = gs_calloc(Z, sizeof(double));
  m->qs_ym = gs_calloc(2 * dq, sizeof(double));
  if (bad || !m->qs_ft || !m->qs_tilt || !m->qs_ym)
    return GS_FAIL(err, GS_ENOMEM, "model: out of memory (quasi-static ring)");
  return GS_OK;
}

/* The GES support: the ring modes, the beams and their end azimuths, the
 * masses, the structural damping, the state layout past the inner ring
 * and the constant ring matrices. */
static gs_status create_ges_support(model *m, gs_error *err)
{
  gs_status st = GS_OK;
  const gs_params *p = &m->p;
  model_masses *ms = &m->mass;
  model_layout *L = &m->L;
  if ((st = ring_init_model(p, &m->ring, err)) != GS_OK) return st;
  if ((st = ges_beam_init(&p->ges, &m->beam, err)) != GS_OK) return st;
  m->K = m->ring.K;
  m->nm = m->K - 1;
  m->nbeam = p->ges.arc_count;
  if (m->nbeam > GS_MAX_ARCS) {
    return GS_FAIL(err, GS_EINPUT, "model: arc count %d above %d", m->nbeam, GS_MAX_ARCS);
  }
  m->dimr = 2 + 2 * m->nm;
  m->coupling = p->ges.coupling;
  m->qsr = p->ring.flexure == RING_QUASI_STATIC && m->nm > 0;
  const int nst = m->qsr ? 0 : m->nm; /* integrated modes */
  L->outer = L->inner + 4;
  L->modes = nst > 0 ? L->outer + 4 : -1;
  L->nmodes = nst;
  L->n = L->outer + 4 + 4 * nst;
  L->interior = -1;
  L->ninterior = 0;
  ms->outer = m->ring.mass;
  for (int k = 2; k <= m->K; k++) ms->modal[k] = m->ring.M[k];
  for (int q = 0; q < m->nbeam; q++) m->beam_eps[q] = ges_beam_azimuth(&p->ges, q);
  double krad = ges_support_radial_stiffness(&p->ges, &m->beam);
  if (m->coupling >= 0 && m->coupling < GES_COUPLING_COUNT && ges_couplings[m->coupling].reduced) {
    if ((st = reduced_support_masses(m, &krad, err)) != GS_OK) return st;
  }
  if (m->ni > 0) {
    m->dimr += m->ni;
    L->interior = L->n;
    L->ninterior = m->ni;
    L->n += 2 * m->ni;
  }
  /* Structural damping proportional to the support's stiffness: beta = 2
   * zeta / omega_s with omega_s = sqrt(k_radial / m_o), the rigid ring's
   * translation frequency on the support, which then has damping ratio
   * zeta exactly (c = 2 zeta sqrt(k m)). */
  m->beta = (krad > 0.0 && ms->outer > 0.0)
                ? 2.0 * p->ges.damping_ratio / sqrt(krad / ms->outer)
                : 0.0;
  if ((st = beam_end_trig(m, err)) != GS_OK) return st;
  if (m->qsr && (st = create_qs_ring(m, err)) != GS_OK) return st;
  if ((st = build_ring_matrices(m, err)) != GS_OK) return st;
  if (m->qsr) {
    if (qsr_set_kff(&m->qs, m->nkff, m->kff_i, m->kff_j, m->kff_v))
      return GS_FAIL(err, GS_ENOMEM, "model: out of memory (quasi-static ring)");
  }
  return GS_OK;
}

/* State layout, and on the GES support the ring modes, the beams, their
 * end azimuths and the constant ring matrices. */
static gs_status create_support(model *m, gs_error *err)
{
  const gs_params *p = &m->p;
  m->ges = p->model.support == SUPPORT_GES;
  model_layout *L = &m->L;
  L->rollers = m->Z;
  L->roller0 = 0;
  L->roller_stride = m->stride;
  L->cage = m->stride * m->Z;
  L->inner = L->cage + 6;
  if (m->ges) return create_ges_support(m, err);
  /* the rigid support: the outer ring is the housing */
  m->K = 1;
  m->nm = 0;
  m->dimr = 0;
  L->outer = -1;
  L->modes = -1;
  L->nmodes = 0;
  L->interior = -1;
  L->ninterior = 0;
  L->n = L->inner + 4;
  return GS_OK;
}

/* The right-hand side and Jacobian workspace (allocated once here). */
static gs_status create_workspace(model *m, gs_error *err)
{
  const model_layout *L = &m->L;
  const size_t dr = (size_t)(m->dimr > 0 ? m->dimr : 1);
  const size_t nmm = (size_t)(m->nm > 0 ? m->nm : 1);
  m->xr = gs_calloc(dr, sizeof(double));
  m->vr = gs_calloc(dr, sizeof(double));
  m->fr = gs_calloc(dr, sizeof(double));
  m->ck = gs_calloc(nmm, sizeof(double));
  m->sk = gs_calloc(nmm, sizeof(double));
  m->tab_c = gs_calloc(nmm * (size_t)m->Z, sizeof(double));
  m->tab_s = gs_calloc(nmm * (size_t)m->Z, sizeof(double));
  m->qm = gs_calloc(2 * nmm, sizeof(double));
  m->qm2 = gs_calloc(2 * nmm, sizeof(double));
  m->ydot_ws = gs_calloc((size_t)L->n, sizeof(double));
  m->jy = gs_calloc((size_t)L->n, sizeof(double));
  m->jf0 = gs_calloc((size_t)L->n, sizeof(double));
  m->jf1 = gs_calloc((size_t)L->n, sizeof(double));
  if (!m->xr || !m->vr || !m->fr || !m->ck || !m->sk || !m->tab_c || !m->tab_s || !m->qm || !m->qm2 || !m->ydot_ws || !m->jy || !m->jf0 ||
      !m->jf1) {
    return GS_FAIL(err, GS_ENOMEM, "model: out of memory");
  }
  if (m->nm > 0) {
    m->flex_ns = 16 * m->K > 256 ? 16 * m->K : 256;
    m->flex_tab = gs_malloc((size_t)m->flex_ns * 2 * nmm * sizeof(double));
    if (!m->flex_tab) {
      return GS_FAIL(err, GS_ENOMEM, "model: out of memory");
    }
    ring_azimuth_table(&m->ring, m->flex_ns, m->flex_tab);
  }
  return GS_OK;
}

gs_status model_create(const gs_params *p, model **out, gs_error *err)
{
  gs_status st = GS_OK;
  *out = NULL;
  model *m = gs_calloc(1, sizeof *m);
  if (!m) return GS_FAIL(err, GS_ENOMEM, "model: out of memory");
  m->p = *p;
  m->load_scale = 1.0;
  if ((st = create_geometry(m, err)) != GS_OK) goto cleanup;
  create_masses(m);
  create_loads(m);
  create_contacts(m);
  if ((st = create_support(m, err)) != GS_OK) goto cleanup;
  if ((st = create_workspace(m, err)) != GS_OK) goto cleanup;
  *out = m;
  return GS_OK;
cleanup:
  model_destroy(m);
  return st;
}

/* -- the force evaluation ------------------------------------------- */


/* One race of a roller in the spatial model. */
typedef struct race_out {
  double F;    /* total normal force (elastic + damping, >= 0), N           */
  double Qel;  /* elastic normal force sum q_k, N                           */
  double T;    /* tangential traction on the roller along +t, N             */
  double Tx;   /* axial traction on the roller along +X, N                  */
  double Mel;  /* elastic slice moment sum q_k x_k, N m                     */
  double Mq;   /* Mel plus the tilt damping c_rot tau', N m                 */
  double Ms;   /* skew moment sum x_k T_k of the slice tractions, N m       */
} race_out;

/* Tilted contact: centre approach delta (m) and its rate, relative tilt
 * tau (rad, slice approach delta + tau x_k - c_k) and its rate, slip du
 * (m/s, race minus roller along t) and entrainment ubar, axial slip dux
 * (race minus roller along X), skew rate psid (slice k's surface moves
 * x_k psid further along t).  Normal damping as the planar contact (fade
 * on the approach of the deepest node, contact_line_lead, which is
 * delta - onset when untilted); tilt damping c_rot = 2 zeta sqrt(dM/dtau J_d).  Slice
 * traction T_k = mu(|s_k|) (s_t,k, s_x)/|s_k| q_k F/Q with s_t,k =
 * (du - x_k psid)/u', s_x = dux/u' (u' of lube_slide_roll): one traction
 * curve for the vector slip; at zero skew rate and axial slip T = mu(s) F
 * as the planar contact. */
static void spatial_race(const model *m, double delta, double ddot, double tau, double taud,
                         double du, double ubar, double dux, double psid, int traction,
                         double zeta, race_out *o)
{
  const contact_line *ln = &m->line;
  slice_sums ss;
  double q[GS_MAX_SLICES];
  memset(o, 0, sizeof *o);
  slice_eval(ln, delta, tau, &ss, traction ? q : NULL);
  if (!(ss.Q > 0.0)) return;
  const double lead = contact_line_lead(ln, delta, tau);
  o->F = contact_damped(ss.Q, ss.A, lead, ddot, m->mass.roller, zeta, m->smooth);
  o->Qel = ss.Q;
  o->Mel = ss.M;
  o->Mq = ss.M;
  if (zeta > 0.0 && ss.C > 0.0)
    o->Mq += 2.0 * zeta * sqrt(ss.C * m->mass.roller_inertia_diametral) * taud;
  if (!traction || !(o->F > 0.0)) return;
  const lube_params *lu = &m->p.lube;
  const double umin = lu->min_entrainment;
  const double sc = o->F / ss.Q;
  const double sx = lube_slide_roll(dux, ubar, umin);
  const double slope0 = lube_traction_slope(lu, 0.0);
  double T = 0.0, Tx = 0.0, ms[GS_MAX_SLICES];
  for (int k = 0; k < ln->slices; k++) {
    const double qk = q[k] * sc;
    ms[k] = 0.0;
    if (!(qk > 0.0)) continue;
    const double st = lube_slide_roll(du - ln->x[k] * psid, ubar, umin);
    const double sn = sqrt(st * st + sx * sx);
    const double ratio = sn > 0.0 ? lube_traction(lu, sn) / sn : slope0;
    const double tk = ratio * st * qk;
    T += tk;
    Tx += ratio * sx * qk;
    ms[k] = ln->x[k] * tk;
  }
  o->T = T;
  o->Tx = Tx;
  /* pairwise over mirrored slices: 0 exactly at zero skew rate on an
   * untilted, aligned contact (contact_odd_sum) */
  o->Ms = contact_odd_sum(ms, ln->slices);
}

/* One roller's state, unpacked once for its contact sections: polar
 * position and rates, spin, and (spatial model; 0 in the planar one) tilt,
 * skew and axial position with their rates; the centre p = r (cos, sin)
 * and its velocity in (Y, Z). */
typedef struct roller_kin {
  double r, rd, th, thd, om;   /* m, m/s, rad, rad/s, rad/s              */
  double be, bed, ps, psd;     /* beta, beta' , psi, psi' (rad, rad/s)   */
  double xa, xad;              /* x_a (m), x_a' (m/s)                    */
  double c, s;                 /* cos theta, sin theta                   */
  double py, pz, vy, vz;       /* centre (m) and its velocity (m/s)      */
  int qs;                      /* 1: MODEL_QUASISTATIC                   */
  double zeta;                 /* film damping ratio (0 quasi-static)    */
} roller_kin;

/* The generalized forces on one roller, summed by the sections in a fixed
 * order (inner race, outer race, ribs, cage, gravity): the order of the
 * floating-point sums is part of the results. */
typedef struct roller_sum {
  double Fy, Fz;     /* Cartesian force on the roller, N                 */
  double Ft_extra;   /* tangential force not in (Fy, Fz), N              */
  double Mz;         /* spin moment, N m                                 */
  double Mb, Mp;     /* generalized moments on beta and psi, N m         */
  double Fx;         /* axial force on the roller along +X, N            */
} roller_sum;

/* The inner contact's normal force F along n = (ny, nz) and traction T
 * along t = (ty, tz) on the roller, their reaction on the inner ring, and
 * the traction's spin moment. */
static void inner_load(roller_sum *acc, roller_res *o, double F, double T, double ny, double nz,
                       double ty, double tz, double hD)
{
  const double fy = F * ny + T * ty, fz = F * nz + T * tz;
  acc->Fy += fy;
  acc->Fz += fz;
  o->fi[0] = -fy;
  o->fi[1] = -fz;
  acc->Mz -= hD * T;
}

/* Inner race (contact with the inner ring at c_i): the slice contact of
 * the spatial model (misaligned raceway, tilt, axial traction) or the
 * planar line contact, with its traction and spin moment; o gets the
 * approach, the normal force, the entrainment speed and the force on the
 * inner ring. */
static void inner_race(model *m, const roller_kin *rk, const border *B, roller_res *o,
                       roller_sum *acc)
{
  const double hD = m->halfD, mb = m->mass.roller;
  const lube_params *lu = &m->p.lube;
  const double umin = lu->min_entrainment;
  const int sp = m->sp, qs = rk->qs;
  const double zeta = rk->zeta;
  const double r = rk->r, thd = rk->thd, om = rk->om, c = rk->c, s = rk->s;
  const double be = rk->be, bed = rk->bed, ps = rk->ps, psd = rk->psd, xa = rk->xa, xad = rk->xad;
  const double py = rk->py, pz = rk->pz, vy = rk->vy, vz = rk->vz;
  const double dy = py - B->ci_y, dz = pz - B->ci_z;
  const double rho = sqrt(dy * dy + dz * dz);
  const double ny = dy / rho, nz = dz / rho;
  o->del_i = m->R_ir + hD - rho;
  if (sp) {
    /* cos, sin (theta - lambda): the misaligned raceway sits
     * x gamma_m cos(theta - lambda) further out at axial x */
    const double cl = c * m->cla + s * m->sla, sl = s * m->cla - c * m->sla;
    const double tau = m->mis * cl - be, taud = -m->mis * sl * thd - bed;
    o->tilt_i = tau;
    /* the roller's slices sit at X = x_a + x_k on the misaligned
     * raceway: approach + x_a gamma_m cos(theta - lambda) */
    o->del_i += m->mis * cl * xa;
    const double dsh = m->mis * (cl * xad - sl * thd * xa);
    const double ddot = -(ny * (vy - B->vi_y) + nz * (vz - B->vi_z));
    const double ty = -nz, tz = ny;
    const double ur = (B->vi_y - vy) * ty + (B->vi_z - vz) * tz + m->w_i * m->R_ir;
    const double ub = -om * hD;
    o->ubar_i = 0.5 * (ur + ub);
    const double dux = m->w_i * m->R_ir * m->mis * sl - hD * (om * ps + bed) - xad;
    race_out ro;
    spatial_race(m, o->del_i, ddot + dsh, tau, taud, ur - ub, o->ubar_i, dux, psd, !qs, zeta,
                 &ro);
    const double F = ro.F, T = ro.T;
    o->Fin = F;
    inner_load(acc, o, F, T, ny, nz, ty, tz, hD);
    acc->Mb += ro.Mq + hD * ro.Tx;
    acc->Mp += ro.Ms;
    /* -dV/dtheta and -dV/dx_a of the misalignment (the raceway normal
     * leans by gamma_m cos(theta - lambda) towards -X) */
    acc->Ft_extra += (ro.Mel + ro.Qel * xa) * m->mis * sl / r;
    acc->Fx += ro.Tx - F * m->mis * cl;
  } else if (o->del_i > m->line.onset) {
    double kl;
    const double Q = contact_line_load(&m->line, o->del_i, &kl, NULL);
    const double ddot = -(ny * (vy - B->vi_y) + nz * (vz - B->vi_z));
    const double F = contact_damped(Q, kl, o->del_i - m->line.onset, ddot, mb, zeta, m->smooth);
    o->Fin = F;
    const double ty = -nz, tz = ny;
    const double ur = (B->vi_y - vy) * ty + (B->vi_z - vz) * tz + m->w_i * m->R_ir;
    const double ub = -om * hD;
    o->ubar_i = 0.5 * (ur + ub);
    double T = 0.0;
    if (!qs && F > 0.0) T = lube_traction(lu, lube_slide_roll(ur - ub, o->ubar_i, umin)) * F;
    inner_load(acc, o, F, T, ny, nz, ty, tz, hD);
  }
}

/* cos/sin k theta_j of the quasi-static ring's solve (its phi_j) into
 * m->ck, m->sk: the values trig_fill gives for the same theta_j.  Kept out
 * of line (with qs_outer_elastic) so that the modal form's outer race
 * compiles as before. */
static __attribute__((noinline)) void qs_trig(model *m, const qsr *S, int j)
{
  const int nm = m->nm;
  const double *ph = S->phi + (size_t)j * (size_t)(2 * nm);
  for (int q = 0; q < nm; q++) {
    m->ck[q] = ph[2 * q];
    m->sk[q] = ph[2 * q + 1];
  }
}

/* Roller j's elastic outer load at the approach delta and its slope: the
 * quasi-static ring's solution carries it already (carried linearly to
 * delta, which differs from the solve's by rounding), or the law when the
 * solve found the roller out of contact. */
static __attribute__((noinline)) double qs_outer_elastic(const model *m, const qsr *S, int j,
                                                         double delta, double *k)
{
  if (!(S->Q[j] > 0.0)) return contact_line_load(&m->line, delta, k, NULL);
  *k = S->k[j];
  return S->Q[j] + S->k[j] * (delta - S->del[j]);
}

/* The outer raceway's flexure at theta_j, as model_roller_eval's ds
 * names it (plus ds where given), and the cos, sin k theta_j it used. */
typedef struct outer_flex {
  double w, wp;          /* radial flexure w (m), dw/dtheta (m/rad)      */
  double wd, vd;         /* dw/dt, dv/dt: radial and tangential flexural
                            speeds (m/s)                                 */
  const double *ck, *sk; /* cos, sin k theta_j, k = 2..K [nm]            */
} outer_flex;

/* The flexure w and its derivatives at roller j's azimuth, from the ring
 * modes (cos, sin k theta_j from the quasi-static solve's phi_j,
 * model_eval's table or trig_fill) plus ds. */
static inline __attribute__((always_inline)) void
outer_flexure(model *m, int j, const roller_kin *rk, const border *B, const double *ds,
              const qsr *S, outer_flex *f)
{
  const int nm = m->nm;
  const double *xr = B->xr, *vr = B->vr;
  double w = 0.0, wp = 0.0, wd = 0.0, vd = 0.0;
  const double *ck = m->ck, *sk = m->sk; /* cos, sin k theta_j */
  if (nm > 0) {
    if (S) qs_trig(m, S, j); /* the quasi-static solve's phi_j */
    else if (B->tc) {        /* model_eval's table of the rollers */
      ck = B->tc + (size_t)j * (size_t)nm;
      sk = B->ts + (size_t)j * (size_t)nm;
    } else trig_fill(rk->c, rk->s, nm, m->ck, m->sk);
    for (int q = 0; q < nm; q++) {
      const double k = (double)(q + 2);
      const double a = xr[2 + 2 * q], bb = xr[3 + 2 * q];
      const double ad = vr[2 + 2 * q], bd = vr[3 + 2 * q];
      w += a * ck[q] + bb * sk[q];
      wp += k * (-a * sk[q] + bb * ck[q]);
      wd += ad * ck[q] + bd * sk[q];
      vd += (-ad * sk[q] + bd * ck[q]) / k;
    }
  }
  if (ds) {
    w += ds[0];
    wp += ds[1];
    wd += ds[2];
    vd += ds[3];
  }
  f->w = w;
  f->wp = wp;
  f->wd = wd;
  f->vd = vd;
  f->ck = ck;
  f->sk = sk;
}

/* The outer contact's normal force *F (approach o->del_o, its rate ddot)
 * and traction *T (sliding speed us, entrainment o->ubar_o): the spatial
 * roller's slices (their tilt moments and axial force into acc), or the
 * line law (the quasi-static ring's load where it solved) with the
 * lubricant's traction. */
static inline __attribute__((always_inline)) void
outer_normal_traction(model *m, int j, const roller_kin *rk, roller_res *o, roller_sum *acc,
                      const qsr *S, double ddot, double us, double *F, double *T)
{
  const double hD = m->halfD;
  const int qs = rk->qs;
  *T = 0.0;
  if (m->sp) {
    race_out ro;
    spatial_race(m, o->del_o, ddot, rk->be, rk->bed, us, o->ubar_o,
                 hD * (rk->om * rk->ps + rk->bed) - rk->xad, rk->psd, !qs, rk->zeta, &ro);
    *F = ro.F;
    *T = ro.T;
    o->tilt_o = rk->be;
    acc->Mb -= ro.Mq + hD * ro.Tx;
    acc->Fx += ro.Tx;
    acc->Mp += ro.Ms;
  } else {
    const lube_params *lu = &m->p.lube;
    double kl;
    const double Q = S ? qs_outer_elastic(m, S, j, o->del_o, &kl)
                            : contact_line_load(&m->line, o->del_o, &kl, NULL);
    *F = contact_damped(Q, kl, o->del_o - m->line.onset, ddot, m->mass.roller, rk->zeta,
                        m->smooth);
    if (!qs && *F > 0.0)
      *T = lube_traction(lu, lube_slide_roll(us, o->ubar_o, lu->min_entrainment)) * *F;
  }
}

/* The modal loads qm (2 nm) of the outer contact: the normal force F
 * radially at theta (the gradient of delta_o), the traction T (along
 * (ty, tz)) by its radial and tangential components. */
static inline __attribute__((always_inline)) void
outer_modal_loads(int nm, double F, double T, double ty, double tz, double c, double s,
                  const double *ck, const double *sk, double *qm)
{
  const double Tr = -T * (ty * c + tz * s), Tt = -T * (-ty * s + tz * c);
  const double Rr = F + Tr;
  for (int q = 0; q < nm; q++) {
    const double k = (double)(q + 2);
    qm[2 * q] = Rr * ck[q] - Tt * sk[q] / k;
    qm[2 * q + 1] = Rr * sk[q] + Tt * ck[q] / k;
  }
}

/* Outer race (contact with the flexed outer raceway): the flexure w_o and
 * its derivatives at theta_j (plus ds, model_roller_eval), the normal
 * force along the flexed raceway's normal, traction; o gets the force on
 * the outer ring translation, qm the modal loads (2 nm).  It and its
 * helpers are always_inline (the per-roller hot path); the split measured
 * against the whole function by user CPU (default, rigid, modal / beam:
 * medians within 1 % over 7 runs each, issue 38). */
static inline __attribute__((always_inline)) void
outer_race(model *m, int j, const roller_kin *rk, const border *B, roller_res *o, roller_sum *acc,
           double *qm, const double *ds, const qsr *S)
{
  const double hD = m->halfD;
  const double r = rk->r, thd = rk->thd, om = rk->om, c = rk->c, s = rk->s;
  const double vy = rk->vy, vz = rk->vz;
  outer_flex f;
  outer_flexure(m, j, rk, B, ds, S, &f);
  const double dy = rk->py - B->co_y, dz = rk->pz - B->co_z;
  const double rho = sqrt(dy * dy + dz * dz);
  const double ny = dy / rho, nz = dz / rho;
  o->del_o = rho + hD - m->R_or - f.w;
  if (!(o->del_o > m->line.onset || m->sp)) return;
  const double ddot = ny * (vy - B->vo_y) + nz * (vz - B->vo_z) - f.wd - f.wp * thd;
  const double ty = -nz, tz = ny;
  /* race surface: ring translation plus the tangential flexural speed
   * v'(th) along e_t */
  const double ur = (B->vo_y - vy) * ty + (B->vo_z - vz) * tz + f.vd * (-s * ty + c * tz);
  const double ub = om * hD;
  o->ubar_o = 0.5 * (ur + ub);
  double F, T;
  outer_normal_traction(m, j, rk, o, acc, S, ddot, ur - ub, &F, &T);
  o->Fon = F;
  const double fy = -F * ny + T * ty, fz = -F * nz + T * tz;
  acc->Fy += fy;
  acc->Fz += fz;
  acc->Ft_extra += F * f.wp / r;
  acc->Mz += hD * T;
  o->fo[0] = -fy;
  o->fo[1] = -fz;
  outer_modal_loads(m->nm, F, T, ty, tz, c, s, f.ck, f.sk, qm);
}

/* roller ends against the outer ring ribs (flange.h): two points per
 * end face at the tangential offsets y = -b_f, +b_f, penetrations
 * d = e (u - y psi) - s_e/2, u = x_a - h_f beta, K_f/2 each (damping on
 * m_b/2); friction per point against its in-plane sliding (radial rdot
 * + e (l/2) betadot - omega y, tangential r thetadot + omega h_f +
 * e (l/2) psidot, relative to the outer ring translation).  Generalized
 * forces by virtual work: x_a -e F, beta e h_f F + e (l/2) f_r, psi
 * e y F (the skew-guiding couple) + e (l/2) f_t, spin h_f f_t - y f_r;
 * the friction's reaction goes into the outer ring translation, the
 * axial reaction into the housing. */
static void flange_ends(const model *m, const roller_kin *rk, const border *B, roller_res *o,
                        roller_sum *acc)
{
  const double mb = m->mass.roller;
  const int qs = rk->qs;
  const double c = rk->c, s = rk->s, om = rk->om;
  const double be = rk->be, bed = rk->bed, ps = rk->ps, psd = rk->psd, xa = rk->xa, xad = rk->xad;
  const double vy = rk->vy, vz = rk->vz;
  const double u = xa - m->hf * be, ud = xad - m->hf * bed;
  const double zf = qs ? 0.0 : m->zeta_c, muf = qs ? 0.0 : m->p.bearing.flange_friction;
  const double hl = 0.5 * m->len, Kh = 0.5 * m->Kf, mh = 0.5 * mb;
  const double vrel_y = vy - B->vo_y, vrel_z = vz - B->vo_z;
  const double vr0 = vrel_y * c + vrel_z * s, vt0 = -vrel_y * s + vrel_z * c + om * m->hf;
  for (int e = -1; e <= 1; e += 2) {
    const double sg = (double)e;
    double Fend = 0.0;
    for (int k = -1; k <= 1; k += 2) {
      const double yk = (double)k * m->bf;
      const double Fe = flange_normal(Kh, flange_depth(sg, u, yk, ps, m->se2),
                                      sg * (ud - yk * psd), mh, zf, m->smooth);
      if (!(Fe > 0.0)) continue;
      Fend += Fe;
      acc->Fx -= sg * Fe;
      acc->Mb += sg * m->hf * Fe;
      acc->Mp += sg * yk * Fe;
      if (muf > 0.0) {
        const double vsr = vr0 + sg * hl * bed - om * yk;
        const double vst = vt0 + sg * hl * psd;
        double fr, ft;
        flange_friction(muf, Fe, vsr, vst, &fr, &ft);
        const double fy = fr * c - ft * s, fz = fr * s + ft * c;
        acc->Fy += fy;
        acc->Fz += fz;
        o->fo[0] -= fy;
        o->fo[1] -= fz;
        acc->Mz += m->hf * ft - yk * fr;
        acc->Mb += sg * hl * fr;
        acc->Mp += sg * hl * ft;
      }
    }
    if (Fend > o->flange) o->flange = Fend;
  }
}

/* Cage pocket of roller j (one contact, or two half-length ones in the
 * spatial model with their skew moment), the hydrodynamic pocket force,
 * pocket friction, the roller's drag and windage; o gets the force and
 * torque on the cage.  Not in the quasi-static mode. */
static void cage_pocket(const model *m, int j, const roller_kin *rk, const border *B,
                        roller_res *o, roller_sum *acc)
{
  const double D = m->D, hD = m->halfD, mb = m->mass.roller;
  const lube_params *lu = &m->p.lube;
  const cage_params *cp = &m->p.cage;
  const int sp = m->sp;
  const double thd = rk->thd, om = rk->om, ps = rk->ps, psd = rk->psd;
  const double py = rk->py, pz = rk->pz, vy = rk->vy, vz = rk->vz;
  const double cpj = m->cos_pocket[j], spj = m->sin_pocket[j];
  const double cpsi = B->cthc * cpj - B->sthc * spj, spsi = B->sthc * cpj + B->cthc * spj;
  const double ery = cpsi, erz = spsi, ety = -spsi, etz = cpsi;
  const double ay = py - B->cc_y, az = pz - B->cc_z; /* arm from cage centre */
  const double sj = ay * ety + az * etz;
  const double arm_r = ay * ery + az * erz;
  const double thcd = B->thcd;
  const double sjd = (vy - B->vc_y) * ety + (vz - B->vc_z) * etz - thcd * arm_r;
  double P;
  if (sp) {
    /* the roller ends sit (l/2) psi ahead / behind: two half-length
     * contacts (K_p/2, m_b/2 each: their sum is the planar force at
     * psi = 0) with the skew moment (l/2)(P_+ - P_-) */
    const double hl = 0.5 * m->len;
    const double Pp = cage_pocket_force(sj + hl * ps, cp->pocket_clearance, 0.5 * m->Kp,
                                        sjd + hl * psd, 0.5 * mb, cp->contact_damping_ratio,
                                        m->smooth);
    const double Pm = cage_pocket_force(sj - hl * ps, cp->pocket_clearance, 0.5 * m->Kp,
                                        sjd - hl * psd, 0.5 * mb, cp->contact_damping_ratio,
                                        m->smooth);
    P = Pp + Pm;
    acc->Mp += hl * (Pp - Pm);
  } else {
    P = cage_pocket_force(sj, cp->pocket_clearance, m->Kp, sjd, mb, cp->contact_damping_ratio,
                          m->smooth);
  }
  double Ph = 0.0;
  if (cp->hydrodynamic_pocket) {
    const double ubp = 0.25 * fabs(om - thcd) * D;
    Ph = cage_pocket_hydro_force(sj, cp->pocket_clearance, lu->viscosity, ubp, D, m->len);
  }
  const double Pt = P + Ph; /* signed, on the roller along e_t(psi) */
  double fry = Pt * ety, frz = Pt * etz;
  double Mc = 0.0;
  if (P != 0.0 && cp->pocket_friction > 0.0) {
    /* contact point on the bar the roller presses: sigma = sign(s) */
    const double sig = sj > 0.0 ? 1.0 : -1.0;
    const double army = sig * hD * ety, armz = sig * hD * etz;
    const double vry = vy - om * armz, vrz = vz + om * army;            /* roller surface */
    const double xcy = ay + army, xcz = az + armz;                       /* from cage centre */
    const double vcy = B->vc_y - thcd * xcz, vcz = B->vc_z + thcd * xcy; /* cage material */
    const double vs = (vry - vcy) * ery + (vrz - vcz) * erz;
    const double f = -cp->pocket_friction * fabs(P) * tanh(vs / CAGE_FRICTION_V_REG);
    const double ffy = f * ery, ffz = f * erz;
    fry += ffy;
    frz += ffz;
    acc->Mz += army * ffz - armz * ffy;
    Mc -= xcy * ffz - xcz * ffy;
  }
  acc->Fy += fry;
  acc->Fz += frz;
  /* bar reaction: minus the force on the roller; the torque of its
   * normal part about the cage centre (friction torque added above) */
  o->fc[0] = -fry;
  o->fc[1] = -frz;
  o->fc[2] = Mc - (ay * (Pt * etz) - az * (Pt * ety));
  o->pocket = fabs(P);
  acc->Ft_extra += cage_roller_drag(lu, D, m->len, thd * 0.5 * m->dm);
  const double aw = fabs(om);
  acc->Mz += aw <= m->wind_wlam ? m->wind_lam * om * sqrt(aw) : cage_windage_torque(lu, om, hD, 0.0);
}

/* One roller against the border states (contract in model_impl.h). */
int model_roller_eval(model *m, int j, const double *yr, const border *B, roller_res *o,
                      double *qm, const double *ds)
{
  const int nm = m->nm;
  const int qs = (m->flags & MODEL_QUASISTATIC) != 0;
  const double hD = m->halfD;
  const double mb = m->mass.roller, Jb = m->mass.roller_inertia;
  const double zeta = qs ? 0.0 : m->zeta_c;

  const double r = yr[0], rd = yr[1], th = yr[2], thd = yr[3], om = yr[4];
  const int sp = m->sp;
  const double be = sp ? yr[5] : 0.0, bed = sp ? yr[6] : 0.0;
  const double ps = sp ? yr[7] : 0.0, psd = sp ? yr[8] : 0.0;
  const double xa = sp ? yr[9] : 0.0, xad = sp ? yr[10] : 0.0;
  roller_sum sum = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  roller_sum *acc = &sum;
  memset(o, 0, sizeof *o);
  for (int q = 0; q < 2 * nm; q++) qm[q] = 0.0;
  if (!(fabs(r - 0.5 * m->dm) <= hD)) return 1;
  if (sp && !(fabs(be) <= MODEL_ANGLE_MAX && fabs(ps) <= MODEL_ANGLE_MAX &&
              fabs(xa) <= 0.5 * m->len))
    return 1;
  /* cos, sin theta (one sincos), or those model_eval has for this y (the
   * same call on the same theta: the same doubles) */
  const double c = B->c1 ? B->c1[j] : cos(th), s = B->s1 ? B->s1[j] : sin(th);
  const double py = r * c, pz = r * s;
  const double vy = rd * c - r * thd * s, vz = rd * s + r * thd * c;
  const roller_kin rk = {r, rd, th, thd, om, be, bed, ps, psd, xa, xad,
                         c, s, py, pz, vy, vz, qs, zeta};

  inner_race(m, &rk, B, o, acc);
  /* two copies: the modal and rigid forms' without the quasi-static tests */
  if (B->qsl) outer_race(m, j, &rk, B, o, acc, qm, ds, B->qsl);
  else outer_race(m, j, &rk, B, o, acc, qm, ds, NULL);
  if (sp) flange_ends(m, &rk, B, o, acc);
  if (!qs) cage_pocket(m, j, &rk, B, o, acc);


  /* gravity */
  acc->Fy += mb * m->g_y;
  acc->Fz += mb * m->g_z;

  const double Frad = acc->Fy * c + acc->Fz * s;
  const double Ftan = -acc->Fy * s + acc->Fz * c + acc->Ft_extra;
  o->yd[0] = rd;
  o->yd[1] = Frad / mb + r * thd * thd;
  o->yd[2] = thd;
  o->yd[3] = (Ftan / mb - 2.0 * rd * thd) / r;
  o->yd[4] = acc->Mz / Jb;
  if (sp) {
    /* small-angle Euler equations of the roller (axis X + beta e_r +
     * psi e_t, frame turning at thetadot): gyroscopic J_x omega and
     * rotating-frame J_d terms (docs/model.md section 12) */
    const double Jd = m->mass.roller_inertia_diametral;
    o->yd[5] = bed;
    o->yd[6] = (acc->Mb - Jb * om * (psd + thd * be) + Jd * thd * (2.0 * psd + thd * be)) / Jd;
    o->yd[7] = psd;
    o->yd[8] = (acc->Mp + Jb * om * (bed - thd * ps) - Jd * thd * (2.0 * bed - thd * ps)) / Jd;
    o->yd[9] = xad;
    o->yd[10] = acc->Fx / mb;
  }
  return 0;
}

/* The border states of y (model_impl.h). */
void model_fill_border(model *m, const double *y, border *B)
{
  const model_layout *L = &m->L;
  memset(B, 0, sizeof *B);
  const double *yi = y + L->inner;
  B->ci_y = yi[0];
  B->ci_z = yi[1];
  B->vi_y = yi[2];
  B->vi_z = yi[3];
  const double *yc = y + L->cage;
  B->cc_y = yc[0];
  B->cc_z = yc[1];
  B->vc_y = yc[2];
  B->vc_z = yc[3];
  B->thcd = yc[5];
  B->cthc = 1.0;
  B->sthc = 0.0;
  if (!(m->flags & MODEL_QUASISTATIC)) {
    B->cthc = cos(yc[4]);
    B->sthc = sin(yc[4]);
  }
  B->xr = m->xr;
  B->vr = m->vr;
  if (m->ges) {
    const double *yo = y + L->outer;
    B->co_y = m->xr[0] = yo[0];
    B->co_z = m->xr[1] = yo[1];
    B->vo_y = m->vr[0] = yo[2];
    B->vo_z = m->vr[1] = yo[3];
    for (int q = 0; q < L->nmodes; q++) { /* the quasi-static flexure: qs_flexure */
      const double *ym = y + L->modes + 4 * q;
      m->xr[2 + 2 * q] = ym[0];
      m->xr[3 + 2 * q] = ym[1];
      m->vr[2 + 2 * q] = ym[2];
      m->vr[3 + 2 * q] = ym[3];
    }
    for (int r = 0; r < m->ni; r++) {
      m->xr[2 + 2 * m->nm + r] = y[L->interior + 2 * r];
      m->vr[2 + 2 * m->nm + r] = y[L->interior + 2 * r + 1];
    }
  }
}

/* Loads of the rollers on the inner ring and the cage, summed over the
 * rollers in index order (the order is part of the results). */
typedef struct body_sums {
  double Fi_y, Fi_z;   /* force on the inner ring, N               */
  double Fc_y, Fc_z;   /* force on the cage, N                     */
  double Mc;           /* torque on the cage, N m                  */
} body_sums;

/* Elastic outer load Q (N) and its slope dQ/ddelta (N/m) of roller j at
 * the outer approach delta (the planar or tilted law of the rhs): the
 * contact law of the quasi-static ring's solver (qs_ring.h). */
static double qs_load(void *ctx, int j, double delta, double *k)
{
  const model *m = ctx;
  *k = 0.0;
  if (m->sp) {
    slice_sums ss;
    slice_eval(&m->line, delta, m->qs_tilt[j], &ss, NULL);
    if (!(ss.Q > 0.0)) return 0.0;
    *k = ss.A;
    return ss.Q;
  }
  if (!(delta > m->line.onset)) return 0.0;
  return contact_line_load(&m->line, delta, k, NULL);
}

/* The quasi-static flexure at the state y (MODEL.md section 17): the
 * static condensation of the modal equations on the beams and the
 * contacts, solved by src/physics/qs_ring.c for phi_j = (cos 2 th_j, ..,
 * sin K th_j), delta0_j roller j's outer approach without flexure and
 * f_t = K_ft x_t.  The result goes to m->xr[2..] (rates m->vr[2..] = 0)
 * and m->qs_ym.  Returns 0, or 1 when it does not converge or meets a
 * non-finite value (recoverable). */
static int qs_flexure(model *m, const double *y, const border *B)
{
  const model_layout *L = &m->L;
  const int nm = m->nm, d = 2 * nm, Z = m->Z;
  qsr *S = &m->qs;
  double *c1 = m->roll_c, *s1 = m->roll_s; /* cos, sin theta_j of this y */
  for (int j = 0; j < Z; j++) {
    const double *yr = y + L->roller0 + m->stride * j;
    const double r = yr[0], th = yr[2];
    const double c = cos(th), s = sin(th);
    const double dy = r * c - B->co_y, dz = r * s - B->co_z;
    S->del0[j] = sqrt(dy * dy + dz * dz) + m->halfD - m->R_or;
    m->qs_tilt[j] = m->sp ? yr[5] : 0.0;
    c1[j] = c;
    s1[j] = s;
  }
  trig_fill_many(Z, c1, s1, nm, S->phi, S->phi + 1, (size_t)d, 2);
  const double xt[2] = {B->co_y, B->co_z};
  for (int i = 0; i < d; i++) m->qs_ft[i] = 0.0;
  for (int e = 0; e < m->nkft; e++) m->qs_ft[m->kft_i[e]] += m->kft_v[e] * xt[m->kft_j[e]];
  if (qsr_solve(S, m->qs_ft)) return 1;
  const double *q = S->q;
  for (int i = 0; i < d; i++) {
    m->xr[2 + i] = q[i];
    m->vr[2 + i] = 0.0;
  }
  for (int k = 0; k < nm; k++) {
    m->qs_ym[4 * k] = q[2 * k];
    m->qs_ym[4 * k + 1] = q[2 * k + 1];
    m->qs_ym[4 * k + 2] = m->qs_ym[4 * k + 3] = 0.0;
  }
  return 0;
}

/* model_impl.h */
int model_fill_border_flexure(model *m, const double *y, border *B)
{
  model_fill_border(m, y, B);
  return m->qsr ? qs_flexure(m, y, B) : 0;
}

int model_flexure(model *m, const double *y, double *a, double *b)
{
  for (int k = 0; k <= GS_MAX_MODES; k++) a[k] = b[k] = 0.0;
  if (!m->ges || m->nm == 0) return 0;
  if (m->qsr) {
    border B;
    if (model_fill_border_flexure(m, y, &B)) return 1;
  }
  const double *ms = mode_state(m, y);
  for (int q = 0; q < m->nm; q++) {
    a[q + 2] = ms[4 * q];
    b[q + 2] = ms[4 * q + 1];
  }
  return 0;
}

void model_seed_flexure(model *m, const double *a, const double *b)
{
  if (!m->qsr) return;
  double q0[2 * GS_MAX_MODES + 2];
  for (int q = 0; q < m->nm; q++) {
    q0[2 * q] = a[q + 2];
    q0[2 * q + 1] = b[q + 2];
  }
  qsr_seed(&m->qs, q0);
}

void model_set_exact_flexure(model *m, int on) { m->qs.exact = on != 0; }

void model_flexure_counters(const model *m, long *solves, long *iterations)
{
  *solves = m->qs.solves;
  *iterations = m->qs.iters;
}

/* Cage: land guidance relative to the outer ring (its reaction on the
 * outer ring and, at the eccentricity's azimuth, on the modes), gravity,
 * windage; the cage derivatives are zero in the quasi-static mode. */
static void cage_rhs(model *m, const border *B, double *yd, body_sums *S)
{
  const model_layout *L = &m->L;
  const int nm = m->nm;
  const int qs = (m->flags & MODEL_QUASISTATIC) != 0;
  const int ges = m->ges;
  const cage_params *cp = &m->p.cage;
  const lube_params *lu = &m->p.lube;
  double *fr = m->fr;
  double *ydc = yd + L->cage;
  if (!qs) {
    cage_land land;
    double Fgy = 0.0, Fgz = 0.0;
    cage_land_forces(cp, lu, B->cc_y - B->co_y, B->cc_z - B->co_z, B->vc_y - B->vo_y,
                     B->vc_z - B->vo_z, B->thcd, 0.0, &land, &Fgy, &Fgz);
    S->Fc_y += Fgy + m->mass.cage * m->g_y;
    S->Fc_z += Fgz + m->mass.cage * m->g_z;
    S->Mc += land.torque;
    S->Mc += cage_windage_torque(lu, B->thcd, 0.5 * cp->face_outer_diameter, m->cage_ri);
    if (ges) {
      fr[0] -= Fgy;
      fr[1] -= Fgz;
      if (nm > 0) {
        /* reaction at the azimuth of the eccentricity */
        const double ey = B->cc_y - B->co_y, ez = B->cc_z - B->co_z, e = sqrt(ey * ey + ez * ez);
        const double ce = e > 0.0 ? ey / e : 1.0, se = e > 0.0 ? ez / e : 0.0;
        const double Rr = -(Fgy * ce + Fgz * se), Rt = -(-Fgy * se + Fgz * ce);
        trig_fill(ce, se, nm, m->ck, m->sk);
        for (int q = 0; q < nm; q++) {
          const double k = (double)(q + 2);
          fr[2 + 2 * q] += Rr * m->ck[q] - Rt * m->sk[q] / k;
          fr[3 + 2 * q] += Rr * m->sk[q] + Rt * m->ck[q] / k;
        }
      }
    }
    ydc[0] = B->vc_y;
    ydc[1] = B->vc_z;
    ydc[2] = S->Fc_y / m->mass.cage;
    ydc[3] = S->Fc_z / m->mass.cage;
    ydc[4] = B->thcd;
    ydc[5] = S->Mc / m->mass.cage_inertia;
  } else {
    for (int i = 0; i < 6; i++) ydc[i] = 0.0;
  }
}

/* Inner ring: radial load (times the load scale), gravity, the rollers'
 * loads and the unbalance m_u e_u w_i^2 turning with the shaft. */
static void inner_rhs(model *m, double t, const border *B, double *yd, const body_sums *S)
{
  const model_layout *L = &m->L;
  const int qs = (m->flags & MODEL_QUASISTATIC) != 0;
  double fy = m->load_scale * m->Fr_y + m->mass.inner * m->g_y + S->Fi_y;
  double fz = m->load_scale * m->Fr_z + m->mass.inner * m->g_z + S->Fi_z;
  if (!qs && m->unbalance != 0.0) {
    const double u = m->unbalance * m->w_i * m->w_i;
    fy += u * cos(m->w_i * t);
    fz += u * sin(m->w_i * t);
  }
  double *ydi = yd + L->inner;
  ydi[0] = B->vi_y;
  ydi[1] = B->vi_z;
  ydi[2] = fy / m->mass.inner;
  ydi[3] = fz / m->mass.inner;
  m->inner_force[0] = fy;
  m->inner_force[1] = fz;
}

/* Outer ring and its modes (GES support): the rollers' loads already in
 * m->fr, the constant beam and ring matrices, gravity, the travel stop at
 * the beam ends. */
static void outer_rhs(model *m, const border *B, double *yd)
{
  const model_layout *L = &m->L;
  const int nm = m->nm;
  double *restrict fr = m->fr;
  const double *xr = m->xr, *vr = m->vr;
  if (m->kcd_k) {
    const int d = m->dimr;
    for (int j = 0; j < d; j++) {
      const double xj = xr[j], vj = vr[j];
      const double *restrict kj = m->kcd_k + (size_t)j * (size_t)d;
      const double *restrict cj = m->kcd_c + (size_t)j * (size_t)d;
      for (int i = 0; i < d; i++) fr[i] -= kj[i] * xj + cj[i] * vj;
    }
  } else
    for (int e = 0; e < m->nkc; e++) {
      const ring_entry *E = &m->kc[e];
      fr[E->i] -= E->k * xr[E->j] + E->c * vr[E->j];
    }
  fr[0] += m->mass.outer * m->g_y;
  fr[1] += m->mass.outer * m->g_z;
  double flex_bound = 0.0;
  for (int q = 0; q < 2 * nm; q++) flex_bound += fabs(xr[2 + q]);
  const double Hp = m->p.ges.groove_gap;
  if (sqrt(B->co_y * B->co_y + B->co_z * B->co_z) + flex_bound > Hp) {
    const int ne = 2 * m->nbeam, nmm = nm > 0 ? nm : 1;
    for (int e = 0; e < ne; e++) {
      const double *ce = m->ends_c + e * nmm, *se = m->ends_s + e * nmm;
      double ur = B->co_y * m->ends_cos1[e] + B->co_z * m->ends_sin1[e];
      for (int q = 0; q < nm; q++) ur += xr[2 + 2 * q] * ce[q] + xr[3 + 2 * q] * se[q];
      const double Fs = ges_stop_force(&m->p.ges, ges_groove_closing(ur), NULL);
      if (Fs > 0.0) {
        fr[0] -= Fs * m->ends_cos1[e];
        fr[1] -= Fs * m->ends_sin1[e];
        for (int q = 0; q < nm; q++) {
          fr[2 + 2 * q] -= Fs * ce[q];
          fr[3 + 2 * q] -= Fs * se[q];
        }
      }
    }
  }
  double *ydo = yd + L->outer;
  ydo[0] = B->vo_y;
  ydo[1] = B->vo_z;
  ydo[2] = fr[0] / m->mass.outer;
  ydo[3] = fr[1] / m->mass.outer;
  for (int q = 0; q < L->nmodes; q++) {
    double *ydm = yd + L->modes + 4 * q;
    const double M = m->mass.modal[q + 2];
    ydm[0] = vr[2 + 2 * q];
    ydm[1] = vr[3 + 2 * q];
    ydm[2] = fr[2 + 2 * q] / M;
    ydm[3] = fr[3 + 2 * q] / M;
  }
  for (int r = 0; r < m->ni; r++) { /* unit mass */
    yd[L->interior + 2 * r] = vr[2 + 2 * nm + r];
    yd[L->interior + 2 * r + 1] = fr[2 + 2 * nm + r];
  }
}

void model_reduced_support(const model *m, int *boundary, int *interior, double *interface_Hz,
                           double *build_s)
{
  *boundary = m->fes.Kd ? m->fes.d : 0;
  *interior = m->fes.Kd ? m->ni : 0;
  *interface_Hz = m->fes.Kd ? m->fes.interface_Hz : (double)NAN;
  *build_s = m->fes.Kd ? m->fes.build_s : 0.0;
}

void model_interior_static(const model *m, double *y)
{
  const model_layout *L = &m->L;
  if (m->ni <= 0) return;
  const int d = m->fes.d;
  for (int r = 0; r < m->ni; r++) {
    const double *g = m->fes.Mib + (size_t)r * (size_t)d;
    double q = g[0] * y[L->outer] + g[1] * y[L->outer + 1];
    double v = g[0] * y[L->outer + 2] + g[1] * y[L->outer + 3];
    for (int k = 0; k < m->nm; k++) {
      q += g[2 + 2 * k] * y[L->modes + 4 * k] + g[3 + 2 * k] * y[L->modes + 4 * k + 1];
      v += g[2 + 2 * k] * y[L->modes + 4 * k + 2] + g[3 + 2 * k] * y[L->modes + 4 * k + 3];
    }
    y[L->interior + 2 * r] = q;
    y[L->interior + 2 * r + 1] = v;
  }
}

/* The whole right-hand side, with or without the probe (model_impl.h). */
int model_eval(model *m, double t, const double *y, double *yd, model_probe *pr)
{
  const model_layout *L = &m->L;
  const int Z = m->Z, nm = m->nm, dimr = m->dimr;
  const int ges = m->ges;

  if (!all_finite(y, L->n)) return 1;
  border B;
  if (model_fill_border_flexure(m, y, &B)) return 1;
  if (m->qsr) B.qsl = &m->qs;
  else if (nm > 0) {
    /* the modal ring's cos, sin k theta_j of every roller at once */
    double *c1 = m->roll_c, *s1 = m->roll_s;
    for (int j = 0; j < Z; j++) {
      const double th = y[L->roller0 + m->stride * j + 2];
      c1[j] = cos(th);
      s1[j] = sin(th);
    }
    trig_fill_many(Z, c1, s1, nm, m->tab_c, m->tab_s, (size_t)nm, 1);
    B.tc = m->tab_c;
    B.ts = m->tab_s;
  }
  /* the rollers' cos, sin theta_j of this y, computed above (the
   * quasi-static ring's solve or the modal table), for model_roller_eval */
  if (nm > 0) {
    B.c1 = m->roll_c;
    B.s1 = m->roll_s;
  }
  double *fr = m->fr;
  for (int i = 0; i < dimr; i++) fr[i] = 0.0;
  body_sums S = {0.0, 0.0, 0.0, 0.0, 0.0};

  if (pr) model_probe_reset(m, pr);
  const int sr = m->stride;
  double del_top = -INFINITY, tilt_top = 0.0; /* inner contact of the most loaded */

  for (int j = 0; j < Z; j++) {
    roller_res o;
    if (model_roller_eval(m, j, y + L->roller0 + sr * j, &B, &o, m->qm, NULL)) return 1;
    for (int i = 0; i < sr; i++) yd[L->roller0 + sr * j + i] = o.yd[i];
    S.Fi_y += o.fi[0];
    S.Fi_z += o.fi[1];
    S.Fc_y += o.fc[0];
    S.Fc_z += o.fc[1];
    S.Mc += o.fc[2];
    if (ges) {
      fr[0] += o.fo[0];
      fr[1] += o.fo[1];
      for (int q = 0; q < 2 * nm; q++) fr[2 + q] += m->qm[q];
    }
    if (pr) model_probe_roller(m, pr, j, y, &o, &del_top, &tilt_top);
  }

  if (pr) model_probe_slices(m, pr, del_top, tilt_top);

  cage_rhs(m, &B, yd, &S);
  inner_rhs(m, t, &B, yd, &S);
  if (ges) outer_rhs(m, &B, yd);

  if (!all_finite(yd, L->n)) return 1;
  return 0;
}

int model_rhs(model *m, double t, const double *y, double *ydot)
{
  return model_eval(m, t, y, ydot, NULL);
}

int model_ring_forces(model *m, double t, const double *y, double *f)
{
  const int rc = model_eval(m, t, y, m->ydot_ws, NULL);
  f[0] = m->inner_force[0];
  f[1] = m->inner_force[1];
  /* the translation and the integrated modes (none on the quasi-static ring,
   * whose flexure is in balance by construction) */
  const int nf = m->ges ? 2 + 2 * m->L.nmodes : 0;
  for (int i = 0; i < nf; i++) f[2 + i] = m->fr[i];
  return rc;
}

/* Outer ring centre (*oy, *oz; 0 on the rigid support) and the outward
 * flexure w_o of its raceway at the azimuth whose cos and sin are c, s, m
 * (for the quasi-static balances; uses the model's cos/sin k theta scratch). */
static double outer_raceway(model *m, const double *y, double c, double s, double *oy,
                            double *oz)
{
  const model_layout *L = &m->L;
  double w = 0.0;
  *oy = *oz = 0.0;
  if (!m->ges) return 0.0;
  *oy = y[L->outer];
  *oz = y[L->outer + 1];
  if (m->nm > 0) {
    const double *ms = mode_state(m, y);
    trig_fill(c, s, m->nm, m->ck, m->sk);
    for (int q = 0; q < m->nm; q++) {
      const double *ym = ms + 4 * q;
      w += ym[0] * m->ck[q] + ym[1] * m->sk[q];
    }
  }
  return w;
}

double model_roller_radial_force(model *m, const double *y, int j, double *dfdr)
{
  const model_layout *L = &m->L;
  if (m->sp) {
    double g[2], H[2][2];
    model_roller_tilt_balance(m, y, j, g, H);
    if (dfdr) *dfdr = H[0][0];
    return g[0];
  }
  const double *yr = y + L->roller0 + m->stride * j;
  const double r = yr[0], th = yr[2];
  const double c = cos(th), s = sin(th);
  const double py = r * c, pz = r * s;
  double F = m->mass.roller * (m->g_y * c + m->g_z * s), dF = 0.0;
  {
    const double dy = py - y[L->inner], dz = pz - y[L->inner + 1];
    const double rho = sqrt(dy * dy + dz * dz);
    const double nr = (dy * c + dz * s) / rho;
    const double del = m->R_ir + m->halfD - rho;
    if (del > m->line.onset) {
      double k;
      const double Q = contact_line_load(&m->line, del, &k, NULL);
      F += Q * nr;
      dF += -k * nr * nr + Q * (1.0 - nr * nr) / rho;
    }
  }
  {
    double oy, oz;
    const double w = outer_raceway(m, y, c, s, &oy, &oz);
    const double dy = py - oy, dz = pz - oz;
    const double rho = sqrt(dy * dy + dz * dz);
    const double nr = (dy * c + dz * s) / rho;
    const double del = rho + m->halfD - m->R_or - w;
    if (del > m->line.onset) {
      double k;
      const double Q = contact_line_load(&m->line, del, &k, NULL);
      F -= Q * nr;
      dF += -k * nr * nr - Q * (1.0 - nr * nr) / rho;
    }
  }
  if (dfdr) *dfdr = dF;
  return F;
}

void model_roller_tilt_balance(model *m, const double *y, int j, double g[2], double H[2][2])
{
  const model_layout *L = &m->L;
  if (!m->sp) {
    double d;
    g[0] = model_roller_radial_force(m, y, j, &d);
    g[1] = 0.0;
    if (H) {
      H[0][0] = d;
      H[0][1] = H[1][0] = H[1][1] = 0.0;
    }
    return;
  }
  const double *yr = y + L->roller0 + m->stride * j;
  const double r = yr[0], th = yr[2], thd = yr[3], om = yr[4], be = yr[5];
  const double c = cos(th), s = sin(th);
  const double py = r * c, pz = r * s;
  const double kg = m->mass.roller_inertia_diametral * thd * thd - m->mass.roller_inertia * om * thd;
  double F = m->mass.roller * (m->g_y * c + m->g_z * s), Frr = 0.0, Frb = 0.0;
  double M = kg * be, Mbb = kg;
  {
    const double dy = py - y[L->inner], dz = pz - y[L->inner + 1];
    const double rho = sqrt(dy * dy + dz * dz);
    const double nr = (dy * c + dz * s) / rho;
    const double del = m->R_ir + m->halfD - rho;
    const double cl = c * m->cla + s * m->sla;
    slice_sums ss;
    slice_eval(&m->line, del + m->mis * cl * yr[9], m->mis * cl - be, &ss, NULL);
    F += ss.Q * nr;
    Frr += -ss.A * nr * nr + ss.Q * (1.0 - nr * nr) / rho;
    Frb -= ss.B * nr;
    M += ss.M;
    Mbb -= ss.C;
  }
  {
    double oy, oz;
    const double w = outer_raceway(m, y, c, s, &oy, &oz);
    const double dy = py - oy, dz = pz - oz;
    const double rho = sqrt(dy * dy + dz * dz);
    const double nr = (dy * c + dz * s) / rho;
    const double del = rho + m->halfD - m->R_or - w;
    slice_sums ss;
    slice_eval(&m->line, del, be, &ss, NULL);
    F -= ss.Q * nr;
    Frr += -ss.A * nr * nr - ss.Q * (1.0 - nr * nr) / rho;
    Frb -= ss.B * nr;
    M -= ss.M;
    Mbb -= ss.C;
  }
  {
    /* the elastic rib contacts (flange.h): two points per end at y =
     * +-b_f, K_f/2 each, moment h_f sum e F (psi = yr[7], 0 in the
     * quasi-static solution: then the single-point force exactly) */
    const double u = yr[9] - m->hf * be, Kh = 0.5 * m->Kf;
    for (int e = -1; e <= 1; e += 2)
      for (int k = -1; k <= 1; k += 2) {
        double kk;
        const double Fe =
            flange_elastic(Kh, flange_depth((double)e, u, (double)k * m->bf, yr[7], m->se2), &kk);
        M += (double)e * m->hf * Fe;
        Mbb -= m->hf * m->hf * kk;
      }
  }
  g[0] = F;
  g[1] = M;
  if (H) {
    H[0][0] = Frr;
    H[0][1] = H[1][0] = Frb;
    H[1][1] = Mbb;
  }
}
