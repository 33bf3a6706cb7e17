/*
 * qs.c - quasi-static equilibrium of the bearing at one operating point
 * (shared/MODEL.md sections 3, 4, 8, 9 and 16; docs/model.md section
 * "Quasi-static solution").
 *
 * Model.  The dynamic model of src/physics/model.c evaluated in its quasi-static
 * mode (MODEL_QUASISTATIC: elastic normal contacts, beams, travel stop,
 * gravity, radial load; no traction, damping, cage or drag), so that the
 * static answer is an equilibrium of model_rhs itself.  Rollers sit at the
 * azimuths theta_j = load_angle + 2 pi j / Z and roll without slip:
 *     thetadot_j = w_i R_ir / (2 r_j),   omega_j = -w_i R_ir / D,
 * which makes du = 0 at both races of every roller (model.c); for P_d = 0
 * and r_j = d_m/2 this is w_c0 = (w_i/2)(1 - D/d_m) of MODEL.md section 3.
 * Tangential equilibrium is not solved (no slip, no traction).
 *
 * Unknowns and equations.
 *   rollers:  F_j(r_j) + m_b r_j thetadot_j^2 = 0  (radial balance: the
 *             outer load exceeds the inner one by the centrifugal force;
 *             monotone decreasing in r_j, solved per roller by safeguarded
 *             Newton inside a bracket, so an unloaded roller simply moves
 *             out until the centrifugal force sits on the outer race);
 *   rings:    the generalized forces of model_ring_forces = 0: inner ring
 *             (y, z); GES: outer ring (y, z) and the modes a_k, b_k.
 * The ring unknowns are solved by a damped Newton method on the reduced
 * system (rollers eliminated), with a central-difference Jacobian, a step
 * limit and a backtracking line search on the residual norm.
 *
 * Convergence test: ||R||_inf <= QS_TOL_F F_ref (F_ref = max(F_r, 1 N), all
 * residuals are forces in N) and the last Newton step ||dx||_inf <=
 * QS_TOL_X (m); or ||R||_inf <= 1e-3 QS_TOL_F F_ref outright.  If Newton
 * fails from the Stribeck/Palmgren initial guess, the load is ramped
 * (continuation in F_r) from 10 % upwards.  result->residual is the final
 * ||R||_inf / F_ref.
 */
#include "solve/qs.h"
#include "physics/geometry.h"
#include "base/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "physics/contact.h"
#include "physics/ges.h"
#include "physics/support.h"

#define QS_TOL_F 1e-9     /* residual, relative to F_ref                   */
#define QS_TOL_X 1e-12    /* Newton step, m                                */
#define QS_MAX_IT 60      /* Newton iterations per load step               */
#define QS_STEP_MAX 20e-6 /* largest ring step of one iteration, m         */
#define QS_FD_H 1e-9      /* central-difference step, m                    */
#define QS_TILT_STEP_MAX 1e-3 /* largest roller tilt step, rad              */

typedef struct qs_ctx {
  model *m;
  const model_layout *L;
  int Z, nx;          /* rollers, ring unknowns                              */
  int stride;         /* states per roller (5 planar, 11 spatial)            */
  double *y;          /* full state                                         */
  double *x, *R, *Rt, *J, *dx, *xt; /* Newton work                          */
  double w_i, R_ir, D, mb, Fref;
  int evals;
} qs_ctx;

/* Put the ring unknowns x into the state. */
static void put_rings(qs_ctx *c, const double *x)
{
  const model_layout *L = c->L;
  c->y[L->inner] = x[0];
  c->y[L->inner + 1] = x[1];
  if (L->outer >= 0) {
    c->y[L->outer] = x[2];
    c->y[L->outer + 1] = x[3];
    for (int q = 0; q < L->nmodes; q++) {
      c->y[L->modes + 4 * q] = x[4 + 2 * q];
      c->y[L->modes + 4 * q + 1] = x[5 + 2 * q];
    }
    model_interior_static(c->m, c->y);
  }
}

/* Radial balance of roller j: solve g(r) = F(r) + m_b w_i^2 R_ir^2/(4 r) = 0
 * (g decreasing in r) by Newton safeguarded by bisection, from the current
 * r_j. */
static void solve_radius(qs_ctx *c, int j)
{
  double *yr = c->y + c->L->roller0 + c->stride * j;
  const double dm2 = 0.5 * model_get_params(c->m)->bearing.pitch_diameter;
  const double cen = c->mb * c->w_i * c->w_i * c->R_ir * c->R_ir / 4.0;
  double lo = dm2 - 0.49 * c->D, hi = dm2 + 0.49 * c->D;
  double r = yr[0];
  if (!(r > lo && r < hi)) r = dm2;
  const double gtol = 1e-13 * c->Fref;
  for (int it = 0; it < 200; it++) {
    yr[0] = r;
    double dg;
    const double g = model_roller_radial_force(c->m, c->y, j, &dg) + cen / r;
    dg -= cen / (r * r);
    if (fabs(g) <= gtol) break;
    if (g > 0.0) lo = r;
    else hi = r;
    double rn = dg < 0.0 ? r - g / dg : 0.5 * (lo + hi);
    if (!(rn > lo && rn < hi)) rn = 0.5 * (lo + hi);
    const double step = fabs(rn - r);
    r = rn;
    if (step <= 1e-15 * dm2 || hi - lo <= 1e-15 * dm2) break;
  }
  yr[0] = r;
  yr[3] = c->w_i * c->R_ir / (2.0 * r);
  yr[4] = -c->w_i * c->R_ir / c->D;
}

/* Spatial model: roller j in (r_j, beta_j).  The tilt moment g1 (slice
 * moments of both races plus the inertial stiffness, model.h) is driven to
 * zero by Newton on the reduced function g1(r(beta), beta): r is solved
 * exactly for each beta (solve_radius), the slope is the Schur complement
 * dg1/dbeta - (dg1/dr)(dg0/dbeta)/(dg0/dr) (dg0/dr with the centrifugal
 * term).  A roller without tilt stiffness (both contacts open) keeps its
 * tilt.  At zero misalignment g1 = 0 exactly at beta = 0 (model.c takes
 * the odd slice sums pairwise), so the planar solution is reproduced. */
static void solve_roller_spatial(qs_ctx *c, int j)
{
  double *yr = c->y + c->L->roller0 + c->stride * j;
  const double cen = c->mb * c->w_i * c->w_i * c->R_ir * c->R_ir / 4.0;
  const double len = model_get_params(c->m)->bearing.roller_length;
  const double mtol = 1e-13 * c->Fref * len;
  for (int it = 0; it < 60; it++) {
    solve_radius(c, j);
    double g[2], H[2][2];
    model_roller_tilt_balance(c->m, c->y, j, g, H);
    if (fabs(g[1]) <= mtol) return;
    const double r = yr[0];
    const double drr = H[0][0] - cen / (r * r);
    const double schur = drr < 0.0 ? H[1][1] - H[1][0] * H[0][1] / drr : H[1][1];
    if (!(schur < 0.0)) break;
    double db = -g[1] / schur;
    if (db > QS_TILT_STEP_MAX) db = QS_TILT_STEP_MAX;
    if (db < -QS_TILT_STEP_MAX) db = -QS_TILT_STEP_MAX;
    yr[5] += db;
    if (fabs(db) <= 1e-16) break;
  }
  solve_radius(c, j);
}

static void solve_roller(qs_ctx *c, int j)
{
  if (c->stride > 5) solve_roller_spatial(c, j);
  else solve_radius(c, j);
}

/* Residual R(x) (N): ring generalized forces after the roller balance. */
static int residual(qs_ctx *c, const double *x, double *R)
{
  put_rings(c, x);
  for (int j = 0; j < c->Z; j++) solve_roller(c, j);
  c->evals++;
  const int rc = model_ring_forces(c->m, 0.0, c->y, R);
  if (rc != 0) return rc;
  for (int i = 0; i < c->nx; i++)
    if (!isfinite(R[i])) return 1;
  return 0;
}

static double norm_inf(const double *v, int n)
{
  double a = 0.0;
  for (int i = 0; i < n; i++) a = fmax(a, fabs(v[i]));
  return a;
}

static double norm2(const double *v, int n)
{
  double a = 0.0;
  for (int i = 0; i < n; i++) a += v[i] * v[i];
  return sqrt(a);
}

/* Solve A x = b in place (A column-major n x n, destroyed; b -> x) by
 * Gaussian elimination with partial pivoting.  Returns 0, or 1 when A is
 * singular to working precision. */
static int lin_solve(int n, double *A, double *bv)
{
  double amax = 0.0;
  for (int i = 0; i < n * n; i++) amax = fmax(amax, fabs(A[i]));
  if (!(amax > 0.0)) return 1;
  for (int k = 0; k < n; k++) {
    int piv = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[k * n + i]) > fabs(A[k * n + piv])) piv = i;
    if (!(fabs(A[k * n + piv]) > 1e-14 * amax)) return 1;
    if (piv != k) {
      for (int j = 0; j < n; j++) {
        const double t = A[j * n + k];
        A[j * n + k] = A[j * n + piv];
        A[j * n + piv] = t;
      }
      const double t = bv[k];
      bv[k] = bv[piv];
      bv[piv] = t;
    }
    for (int i = k + 1; i < n; i++) {
      const double f = A[k * n + i] / A[k * n + k];
      if (f == 0.0) continue;
      for (int j = k; j < n; j++) A[j * n + i] -= f * A[j * n + k];
      bv[i] -= f * bv[k];
    }
  }
  for (int k = n - 1; k >= 0; k--) {
    double v = bv[k];
    for (int j = k + 1; j < n; j++) v -= A[j * n + k] * bv[j];
    bv[k] = v / A[k * n + k];
  }
  return 0;
}

/* Damped Newton from c->x.  Returns 1 converged, 0 not; *iters, *res. */
static int newton(qs_ctx *c, int *iters, double *res, double *last_step)
{
  const int n = c->nx;
  double *x = c->x, *R = c->R, *J = c->J, *dx = c->dx, *xt = c->xt, *Rt = c->Rt;
  if (residual(c, x, R) != 0) return 0;
  double step = INFINITY;
  for (int it = 0; it < QS_MAX_IT; it++) {
    const double rn = norm_inf(R, n) / c->Fref;
    *res = rn;
    *iters += 1;
    if ((rn <= QS_TOL_F && step <= QS_TOL_X) || rn <= 1e-3 * QS_TOL_F) {
      *last_step = step;
      return 1;
    }
    /* central-difference Jacobian, column by column */
    for (int k = 0; k < n; k++) {
      memcpy(xt, x, (size_t)n * sizeof *xt);
      xt[k] = x[k] + QS_FD_H;
      if (residual(c, xt, Rt) != 0) return 0;
      for (int i = 0; i < n; i++) J[k * n + i] = Rt[i]; /* column-major */
      xt[k] = x[k] - QS_FD_H;
      if (residual(c, xt, Rt) != 0) return 0;
      for (int i = 0; i < n; i++) J[k * n + i] = (J[k * n + i] - Rt[i]) / (2.0 * QS_FD_H);
    }
    for (int i = 0; i < n; i++) dx[i] = -R[i];
    if (lin_solve(n, J, dx) != 0) {
      /* singular (e.g. no contact yet): a small regularised step towards
       * lower residual: the residual is a force and -J a stiffness, so move
       * along +R scaled by a nominal contact stiffness of 1e8 N/m */
      for (int i = 0; i < n; i++) dx[i] = R[i] / 1e8;
    }
    const double dn = norm_inf(dx, n);
    if (dn > QS_STEP_MAX)
      for (int i = 0; i < n; i++) dx[i] *= QS_STEP_MAX / dn;
    const double f0 = norm2(R, n);
    double lam = 1.0;
    int accepted = 0;
    for (int ls = 0; ls < 12; ls++, lam *= 0.5) {
      for (int i = 0; i < n; i++) xt[i] = x[i] + lam * dx[i];
      if (residual(c, xt, Rt) == 0 && norm2(Rt, n) <= (1.0 - 1e-4 * lam) * f0) {
        accepted = 1;
        break;
      }
    }
    if (!accepted) {
      /* take the smallest step anyway: the residual is piecewise smooth and
       * a kink (a contact opening) can stall the line search */
      for (int i = 0; i < n; i++) xt[i] = x[i] + lam * dx[i];
      if (residual(c, xt, Rt) != 0) return 0;
    }
    step = lam * norm_inf(dx, n);
    memcpy(x, xt, (size_t)n * sizeof *x);
    memcpy(R, Rt, (size_t)n * sizeof *R);
  }
  *res = norm_inf(R, n) / c->Fref;
  *last_step = step;
  return (*res <= QS_TOL_F && step <= QS_TOL_X) ? 1 : 0;
}

/* Initial guess: rigid ring on the GES (ges_static_load) plus the bearing
 * deflection of Stribeck's load Q_max = 4.08 F_r / Z on both contacts plus
 * half the clearance, along the load. */
static gs_status initial_guess(qs_ctx *c, const gs_params *p, double *x, gs_error *err)
{
  const double la = p->operating.load_angle, Fr = p->operating.radial_load;
  const double ey = cos(la), ez = sin(la);
  contact_line line;
  contact_line_init(&line, &p->bearing, p->model.slices,
                    contact_eprime(p->bearing.E, p->bearing.nu, p->bearing.E, p->bearing.nu));
  const double Qmax = 4.08 * Fr / (double)p->bearing.roller_count;
  const double dr = 0.5 * p->bearing.clearance + 2.0 * contact_line_approach(&line, Qmax);
  for (int i = 0; i < c->nx; i++) x[i] = 0.0;
  double oy = 0.0, oz = 0.0;
  if (c->L->outer >= 0) {
    ges_static gsr;
    gs_status st = support_static_load(p, Fr, la, &gsr, err);
    if (st != GS_OK) return st;
    oy = gsr.u[0];
    oz = gsr.u[1];
    x[2] = oy;
    x[3] = oz;
  }
  x[0] = oy + (dr > 0.0 ? dr : 0.0) * ey;
  x[1] = oz + (dr > 0.0 ? dr : 0.0) * ez;
  return GS_OK;
}

/* The work arrays (x0: the initial guess, caller frees) and the start
 * state: rollers on the pitch circle at their no-slip speeds, the cage at
 * the kinematic speed. */
static gs_status ctx_start(qs_ctx *c, const gs_params *p, double **x0, gs_error *err)
{
  const model_layout *L = c->L;
  const int n = c->nx;
  c->y = gs_calloc((size_t)L->n, sizeof(double));
  c->x = gs_calloc((size_t)n, sizeof(double));
  c->R = gs_calloc((size_t)(2 + n), sizeof(double));
  c->Rt = gs_calloc((size_t)(2 + n), sizeof(double));
  c->J = gs_calloc((size_t)(n * n), sizeof(double));
  c->dx = gs_calloc((size_t)n, sizeof(double));
  c->xt = gs_calloc((size_t)n, sizeof(double));
  *x0 = gs_calloc((size_t)n, sizeof(double));
  if (!c->y || !c->x || !c->R || !c->Rt || !c->J || !c->dx || !c->xt || !*x0) {
    return GS_FAIL(err, GS_ENOMEM, "static: out of memory");
  }
  const bearing_params *b = &p->bearing;
  c->w_i = p->operating.speed;
  c->D = b->roller_diameter;
  c->R_ir = geometry_inner_raceway_radius(b);
  model_masses ms;
  model_get_masses(c->m, &ms);
  c->mb = ms.roller;
  c->Fref = p->operating.radial_load > 1.0 ? p->operating.radial_load : 1.0;

  const double la = p->operating.load_angle;
  const double wc = c->w_i * c->R_ir / (2.0 * c->R_ir + c->D);
  for (int j = 0; j < c->Z; j++) {
    double *yr = c->y + L->roller0 + c->stride * j;
    yr[0] = 0.5 * b->pitch_diameter;
    yr[2] = la + 2.0 * GS_PI * (double)j / (double)c->Z;
    yr[3] = wc;
    yr[4] = -c->w_i * c->R_ir / c->D;
  }
  c->y[L->cage + 4] = la;
  c->y[L->cage + 5] = wc;
  return GS_OK;
}

/* Newton from x0, and when it fails the load continuation from 0.1 x0;
 * returns 1 when converged (iterations, residual and last step out). */
static int solve_newton(qs_ctx *c, const double *x0, int *iters, double *res, double *last)
{
  const int n = c->nx;
  int ok = newton(c, iters, res, last);
  if (!ok) {
    /* continuation in the load from the scaled initial guess */
    static const double ramp[] = {0.1, 0.25, 0.5, 0.75, 1.0};
    for (int i = 0; i < n; i++) c->x[i] = 0.1 * x0[i];
    ok = 1;
    for (size_t s = 0; s < sizeof ramp / sizeof ramp[0] && ok; s++) {
      model_set_load_scale(c->m, ramp[s]);
      ok = newton(c, iters, res, last);
    }
    model_set_load_scale(c->m, 1.0);
  }
  return ok;
}

/* The result from the final state (also when not converged). */
static void fill_result(qs_ctx *c, const gs_params *p, qs_result *r)
{
  const model_layout *L = c->L;
  const bearing_params *b = &p->bearing;
  (void)residual(c, c->x, c->R);
  model_probe pr;
  model_probe_state(c->m, 0.0, c->y, &pr);
  r->inner_disp[0] = c->y[L->inner];
  r->inner_disp[1] = c->y[L->inner + 1];
  if (L->outer >= 0) {
    r->outer_disp[0] = c->y[L->outer];
    r->outer_disp[1] = c->y[L->outer + 1];
    for (int q = 0; q < L->nmodes; q++) {
      r->modes_a[q + 2] = c->y[L->modes + 4 * q];
      r->modes_b[q + 2] = c->y[L->modes + 4 * q + 1];
    }
  }
  for (int j = 0; j < c->Z; j++) {
    r->roller_r[j] = c->y[L->roller0 + c->stride * j];
    r->roller_theta[j] = c->y[L->roller0 + c->stride * j + 2];
    if (c->stride > 5) {
      r->roller_tilt[j] = c->y[L->roller0 + c->stride * j + 5];
      r->tilt_max = fmax(r->tilt_max, fabs(r->roller_tilt[j]));
    }
    r->q_inner[j] = pr.q_inner[j];
    r->q_outer[j] = pr.q_outer[j];
  }
  r->q_max = pr.q_max;
  r->slice_roller = pr.slice_roller;
  r->slices = pr.slices;
  memcpy(r->q_slices, pr.q_slices, sizeof r->q_slices);
  r->loaded = pr.loaded;
  r->p_max = pr.p_max;
  r->film_min = pr.film_min;
  r->flexure_max = pr.flexure_max;
  r->ges_deflection = pr.ges_deflection;
  r->beam_stress_max = pr.beam_stress_max;
  r->cage_speed = geometry_cage_speed(b, c->w_i);
  r->f_vc = (double)c->Z * r->cage_speed / (2.0 * GS_PI);
}

gs_status qs_solve(const gs_params *p, qs_result *r, gs_error *err)
{
  gs_status st = GS_OK;
  memset(r, 0, sizeof *r);
  qs_ctx c;
  memset(&c, 0, sizeof c);
  double *x0 = NULL;
  /* The quasi-static ring's flexure is the static condensation of the
   * modal ring (model.c qs_flexure): at equilibrium the two forms agree,
   * so the modal form with the same coupling is solved, its modal
   * amplitudes being the quasi-static flexure of the answer. */
  gs_params pm = *p;
  if (pm.ring.flexure == RING_QUASI_STATIC) pm.ring.flexure = RING_MODAL;
  /* Under ges.coupling fe the interior modes are at rest at equilibrium
   * (fixed-interface modes: the constraint modes carry the static field),
   * so the static model is built on the boundary alone: the same reduced
   * support as the quasi-static form's (one build, no eigen solve). */
  if (support_is_fe(&pm)) pm.ges.fe_interior_cutoff = 0.0;
  if ((st = model_create(&pm, &c.m, err)) != GS_OK) return st;
  model_set_flags(c.m, MODEL_QUASISTATIC);
  c.L = model_get_layout(c.m);
  const model_layout *L = c.L;
  c.Z = L->rollers;
  c.stride = L->roller_stride;
  c.nx = 2 + (L->outer >= 0 ? 2 + 2 * L->nmodes : 0);
  const int n = c.nx;
  if ((st = ctx_start(&c, p, &x0, err)) != GS_OK) goto cleanup;

  if ((st = initial_guess(&c, p, x0, err)) != GS_OK) goto cleanup;
  memcpy(c.x, x0, (size_t)n * sizeof *x0);
  int iters = 0;
  double res = INFINITY, last = INFINITY;
  int ok = solve_newton(&c, x0, &iters, &res, &last);
  if (!ok && last <= QS_TOL_X) {
    /* The residual is relative to F_ref = max(F_r, 1 N).  With a small
     * F_r (none at all, with preload or with the rollers held on the outer
     * race by their centrifugal force) the forces in balance are the
     * roller loads, and the roundoff of a residual of 20-100 N loads
     * exceeds 1e-9 N: a step that has converged is then judged relative to
     * the largest roller load, inner or outer race.  At an ordinary F_r
     * this test is never reached. */
    model_probe pq;
    (void)residual(&c, c.x, c.R);
    model_probe_state(c.m, 0.0, c.y, &pq);
    double qref = pq.q_max;
    for (int j = 0; j < c.Z; j++) qref = fmax(qref, fmax(pq.q_inner[j], pq.q_outer[j]));
    if (qref > c.Fref && res * c.Fref <= QS_TOL_F * qref) ok = 1;
  }
  r->iterations = iters;
  r->residual = res;
  r->converged = ok;
  if (!ok) {
    st = GS_FAIL(err, GS_ESOLVER,
                 "static: Newton did not converge at F_r = %g N, %g rpm (%s support) "
                 "after %d iterations: residual %.3g of F_r (tolerance %g), last step "
                 "%.3g m (tolerance %g m)",
                 p->operating.radial_load, p->operating.speed * 30.0 / GS_PI,
                 L->outer >= 0 ? "GES" : "rigid", iters, res, QS_TOL_F, last, QS_TOL_X);
  }
  fill_result(&c, p, r);

cleanup:
  gs_free(x0);
  gs_free(c.y);
  gs_free(c.x);
  gs_free(c.R);
  gs_free(c.Rt);
  gs_free(c.J);
  gs_free(c.dx);
  gs_free(c.xt);
  model_destroy(c.m);
  return st;
}

gs_status qs_initial_state(const model *m, const qs_result *r, double *y, gs_error *err)
{
  if (!r->converged)
    return GS_FAIL(err, GS_EINPUT, "static: initial state from a result that did not converge");
  const model_layout *L = model_get_layout(m);
  const gs_params *p = model_get_params(m);
  const bearing_params *b = &p->bearing;
  const double w_i = p->operating.speed, D = b->roller_diameter;
  const double R_ir = geometry_inner_raceway_radius(b);
  memset(y, 0, (size_t)L->n * sizeof *y);
  double wsum = 0.0;
  for (int j = 0; j < L->rollers; j++) {
    double *yr = y + L->roller0 + L->roller_stride * j;
    const double rj = r->roller_r[j];
    if (!(rj > 0.0))
      return GS_FAIL(err, GS_EINPUT, "static: result has no radius for roller %d", j);
    yr[0] = rj;
    yr[1] = 0.0;
    yr[2] = r->roller_theta[j];
    yr[3] = w_i * R_ir / (2.0 * rj); /* du = 0 at both races */
    yr[4] = -w_i * R_ir / D;
    if (L->roller_stride > 5) yr[5] = r->roller_tilt[j]; /* at rest, no skew, x_a = 0 */
    wsum += yr[3];
  }
  /* cage centred on the outer ring, pockets on the rollers, at the mean
   * orbital speed of the rollers */
  y[L->cage] = r->outer_disp[0];
  y[L->cage + 1] = r->outer_disp[1];
  y[L->cage + 4] = r->roller_theta[0];
  y[L->cage + 5] = wsum / (double)L->rollers;
  y[L->inner] = r->inner_disp[0];
  y[L->inner + 1] = r->inner_disp[1];
  if (L->outer >= 0) {
    y[L->outer] = r->outer_disp[0];
    y[L->outer + 1] = r->outer_disp[1];
    for (int q = 0; q < L->nmodes; q++) {
      y[L->modes + 4 * q] = r->modes_a[q + 2];
      y[L->modes + 4 * q + 1] = r->modes_b[q + 2];
    }
    model_interior_static(m, y);
  }
  return GS_OK;
}

/* delta along the load direction of the rigid-support solution at load F */
static gs_status rigid_deflection(const gs_params *p, double F, double *delta, gs_error *err)
{
  gs_params q = *p;
  q.operating.radial_load = F;
  qs_result r;
  gs_status st = qs_solve(&q, &r, err);
  if (st != GS_OK) return st;
  if (!r.converged)
    return gs_error_set(err, GS_ESOLVER, "bearing stiffness: the quasi-static solution at %.6g N "
                        "did not converge", F);
  const double la = p->operating.load_angle;
  *delta = r.inner_disp[0] * cos(la) + r.inner_disp[1] * sin(la);
  return GS_OK;
}

gs_status qs_bearing_stiffness(const gs_params *p, double load, double speed, double *k,
                               gs_error *err)
{
  gs_params q = *p;
  q.model.support = SUPPORT_RIGID;
  q.operating.speed = speed;
  const double h = 5e-3 * fmax(load, 1.0);
  const double lo = load - h >= 0.0 ? load - h : load, hi = load + h;
  double d_lo = 0.0, d_hi = 0.0;
  gs_status st = rigid_deflection(&q, lo, &d_lo, err);
  if (st == GS_OK) st = rigid_deflection(&q, hi, &d_hi, err);
  if (st != GS_OK) return st;
  if (!(d_hi > d_lo))
    return gs_error_set(err, GS_ESOLVER, "bearing stiffness: the deflection does not grow with "
                        "the load at %.6g N (%.6g to %.6g um)", load, d_lo * 1e6, d_hi * 1e6);
  *k = (hi - lo) / (d_hi - d_lo);
  return GS_OK;
}
