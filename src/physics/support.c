/*
 * support.c - the support under the configured coupling (support.h): the
 * analytic beams or the FE-reduced support.
 */
#include "physics/support.h"
#include "base/alloc.h"
#include "base/units.h"
#include "physics/model.h"
#include "physics/ring.h"

#include <lapacke.h>

#include <math.h>
#include <string.h>

double support_interior_cutoff(const gs_params *p)
{
  const double top = p->steady.band_high > 0.0 ? p->steady.band_high : 0.5 * p->steady.sample_rate;
  return p->ges.fe_interior_cutoff * top;
}

int support_is_fe(const gs_params *p)
{
  const int c = p->ges.coupling;
  return c >= 0 && c < GES_COUPLING_COUNT && ges_couplings[c].reduced;
}

gs_status support_fe(const gs_params *p, fe_support *out, gs_error *err)
{
  const int K = ring_mode_count(p);
  const int dyn = p->ring.flexure == RING_MODAL && K >= 2;
  return fe_support_get(p, K, dyn ? support_interior_cutoff(p) : 0.0, FE_INTERIOR_MAX, out, err);
}

void support_prefetch(const gs_params *p)
{
  if (!support_is_fe(p) || p->ring.flexure != RING_MODAL || p->model.support == SUPPORT_RIGID) return;
  fe_support S;
  gs_error e;
  gs_error_clear(&e);
  if (support_fe(p, &S, &e) == GS_OK) fe_support_free(&S);
}

/* The boundary alone, for the static uses (stiffness, a static load,
 * modes): under the modal ring the quasi-static form's build (the same K,
 * no interior: the boundary matrices and the hot spots' boundary columns
 * are the same doubles), so a constraint check or a stiffness run does not
 * pay for the interior's eigen solve. */
static gs_status boundary_fe(const gs_params *p, fe_support *out, gs_error *err)
{
  gs_params q = *p;
  if (q.ring.flexure == RING_MODAL) q.ring.flexure = RING_QUASI_STATIC;
  return support_fe(&q, out, err);
}

gs_status support_radial_stiffness(const gs_params *p, double *k, gs_error *err)
{
  *k = (double)NAN;
  if (!support_is_fe(p)) {
    ges_beam b;
    gs_status st = ges_beam_init(&p->ges, &b, err);
    if (st != GS_OK) return st;
    *k = ges_support_radial_stiffness(&p->ges, &b);
    return GS_OK;
  }
  fe_support S;
  gs_status st = boundary_fe(p, &S, err);
  if (st != GS_OK) return st;
  *k = S.k_radial;
  fe_support_free(&S);
  return GS_OK;
}

gs_status support_static_load(const gs_params *p, double Fr, double load_angle, ges_static *out,
                              gs_error *err)
{
  if (!support_is_fe(p)) return ges_static_load(&p->ges, Fr, load_angle, out, err);
  memset(out, 0, sizeof *out);
  fe_support S;
  gs_status st = boundary_fe(p, &S, err);
  if (st != GS_OK) return st;
  const int d = S.d;
  const double K00 = S.Kd[0], K01 = S.Kd[1], K10 = S.Kd[d], K11 = S.Kd[d + 1];
  const double det = K00 * K11 - K01 * K10;
  if (!(det > 0.0)) {
    fe_support_free(&S);
    return GS_FAIL(err, GS_EINTERNAL, "fe: translation stiffness not positive (det %g)", det);
  }
  const double Fy = Fr * cos(load_angle), Fz = Fr * sin(load_angle);
  out->u[0] = (K11 * Fy - K01 * Fz) / det;
  out->u[1] = (K00 * Fz - K10 * Fy) / det;
  out->k_radial = S.k_radial;
  out->deflection = hypot(out->u[0], out->u[1]);
  out->travel_margin = 1.0 - out->deflection / p->ges.groove_gap;
  out->closing_max = out->deflection;
  out->beam_at_max = -1;
  double xb[2 + 2 * GS_MAX_MODES];
  for (int i = 0; i < d; i++) xb[i] = 0.0;
  xb[0] = out->u[0];
  xb[1] = out->u[1];
  out->stress_max = fe_support_stress(&S, xb, NULL);
  fe_support_free(&S);
  return GS_OK;
}

/* The modes of the reduced boundary: (Kd, diag M) (the model's mass). */
static gs_status fe_modes(const gs_params *p, double *freq_Hz, int *k_of, int *count,
                          gs_error *err)
{
  gs_params q = *p;
  q.ges.coupling = GES_COUPLING_FE;
  q.ring.flexure = RING_QUASI_STATIC; /* the boundary alone: no interior */
  fe_support S;
  gs_status st = support_fe(&q, &S, err);
  if (st != GS_OK) return st;
  const int d = S.d;
  double *A = gs_malloc((size_t)(d * d) * sizeof *A), *B = gs_calloc((size_t)(d * d), sizeof *B);
  double *lam = gs_malloc((size_t)d * sizeof *lam);
  if (!A || !B || !lam) {
    st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the reduced modes");
    goto done;
  }
  memcpy(A, S.Kd, (size_t)(d * d) * sizeof *A);
  for (int i = 0; i < d; i += 2) {
    const double m = 0.5 * (S.M[i * d + i] + S.M[(i + 1) * d + i + 1]);
    B[i * d + i] = B[(i + 1) * d + i + 1] = m;
  }
  if (LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, k_of ? 'V' : 'N', 'U', d, A, d, B, d, lam) != 0) {
    st = GS_FAIL(err, GS_ESOLVER, "fe: the reduced eigenproblem failed");
    goto done;
  }
  for (int i = 0; i < d; i++) freq_Hz[i] = sqrt(lam[i] > 0.0 ? lam[i] : 0.0) / (2.0 * GS_PI);
  if (k_of)
    for (int mo = 0; mo < d; mo++) k_of[mo] = ring_mode_wave_number(A + mo, d, S.M, d + 1, S.K);
  *count = d;
done:
  gs_free(A);
  gs_free(B);
  gs_free(lam);
  fe_support_free(&S);
  return st;
}

gs_status support_modes(const gs_params *p, int c, double *freq_Hz, int *k_of, int *count,
                        gs_error *err)
{
  *count = 0;
  gs_params q = *p;
  q.ges.coupling = c;
  if (c >= 0 && c < GES_COUPLING_COUNT && ges_couplings[c].reduced)
    return fe_modes(&q, freq_Hz, k_of, count, err);
  ring_modes r;
  ges_beam b;
  gs_status st = ring_init_model(&q, &r, err);
  if (st == GS_OK) st = ges_beam_init(&q.ges, &b, err);
  if (st == GS_OK) st = ring_supported_modes_k(&r, &q.ges, &b, c, freq_Hz, k_of, count, err);
  return st;
}
