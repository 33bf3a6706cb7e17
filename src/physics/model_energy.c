/*
 * model_energy.c - the model's energy (model.h model_energy): kinetic and
 * potential energy of a state, from the same contact laws as the forces,
 * in a fixed order; the conservation tests of tests/test_model.c rely on it.
 */
#include "physics/model.h"
#include "physics/model_impl.h"
#include "base/units.h"

#include <math.h>
#include <string.h>

#include "physics/contact.h"
#include "physics/flange.h"
#include "physics/ges.h"
#include "physics/lube.h"
#include "physics/ring.h"

/* x^(19/9) / (19/9): the potential of the 10/9 law. */
static double pot109(double x)
{
  if (!(x > 0.0)) return 0.0;
  return x * x * contact_root9(x) * (9.0 / 19.0);
}

/* Roller j's share of the energy: its kinetic energy (planar and, in the
 * spatial model, tilt, skew and axial), the gyroscopic stiffness and rib
 * potential of the spatial model, gravity, the two race contacts (the
 * same exact per-slice law as the forces) and the cage pocket.  Adds to
 * *T and *V in a fixed order (the order is part of the result). */
static void energy_roller(model *m, const double *y, int j, double *T, double *V)
{
  const model_layout *L = &m->L;
  const model_masses *ms = &m->mass;
  const double *yr = y + L->roller0 + m->stride * j;
  const double r = yr[0], rd = yr[1], th = yr[2], thd = yr[3], om = yr[4];
  *T += 0.5 * ms->roller * (rd * rd + r * r * thd * thd) + 0.5 * ms->roller_inertia * om * om;
  double ti = 0.0, to = 0.0, ps = 0.0, dsh = 0.0;
  if (m->sp) {
    const double Jd = ms->roller_inertia_diametral, be = yr[5], bed = yr[6];
    const double psd = yr[8], xa = yr[9], xad = yr[10];
    ps = yr[7];
    const double kg = Jd * thd * thd - ms->roller_inertia * om * thd;
    const double cl = cos(th) * m->cla + sin(th) * m->sla;
    *T += 0.5 * Jd * (bed * bed + psd * psd) + 0.5 * ms->roller * xad * xad;
    *V -= 0.5 * kg * (be * be + ps * ps);
    ti = m->mis * cl - be;
    to = be;
    dsh = m->mis * cl * xa;
    const double u = xa - m->hf * be;
    for (int e = -1; e <= 1; e += 2)
      for (int k = -1; k <= 1; k += 2)
        *V += flange_potential(0.5 * m->Kf, flange_depth((double)e, u, (double)k * m->bf, ps, m->se2));
  }
  const double py = r * cos(th), pz = r * sin(th);
  *V -= ms->roller * (m->g_y * py + m->g_z * pz);
  const double di = m->R_ir + m->halfD - hypot(py - y[L->inner], pz - y[L->inner + 1]) + dsh;
  double oy = 0.0, oz = 0.0, w = 0.0;
  if (m->ges) {
    oy = y[L->outer];
    oz = y[L->outer + 1];
    if (m->nm > 0) w = ring_radial_state(&m->ring, mode_state(m, y), th);
  }
  const double dout = hypot(py - oy, pz - oz) + m->halfD - m->R_or - w;
  if (m->sp)
    *V += contact_line_potential(&m->line, di, ti) + contact_line_potential(&m->line, dout, to);
  else
    *V += contact_line_potential(&m->line, di, 0.0) + contact_line_potential(&m->line, dout, 0.0);
  /* pocket */
  const double psi = y[L->cage + 4] + 2.0 * GS_PI * (double)j / (double)m->Z;
  const double sj = -(py - y[L->cage]) * sin(psi) + (pz - y[L->cage + 1]) * cos(psi);
  if (m->sp) {
    const double hl = 0.5 * m->len, hc = 0.5 * m->p.cage.pocket_clearance;
    *V += 0.5 * m->Kp * (pot109(fabs(sj + hl * ps) - hc) + pot109(fabs(sj - hl * ps) - hc));
  } else {
    *V += m->Kp * pot109(fabs(sj) - 0.5 * m->p.cage.pocket_clearance);
  }
}

/* The outer ring on the GES: translation, the modes (kinetic energy and
 * ring bending), the beams (the coupling's energy term, ges_couplings[]
 * own_energy: their own quadratic form, or the assembled ring matrix) and
 * the travel stops at both ends of every beam.  Adds to *T and *V in a
 * fixed order. */
static void energy_outer(model *m, const double *y, double *T, double *V)
{
  const model_layout *L = &m->L;
  const model_masses *ms = &m->mass;
  const double *yo = y + L->outer;
  const double oy = yo[0], oz = yo[1];
  const int own = ges_couplings[m->coupling].own_energy;
  *T += 0.5 * ms->outer * (yo[2] * yo[2] + yo[3] * yo[3]);
  *V -= ms->outer * (m->g_y * oy + m->g_z * oz);
  const double *mst = m->nm > 0 ? mode_state(m, y) : NULL;
  for (int q = 0; q < m->nm; q++) {
    const double *ym = mst + 4 * q;
    const int k = q + 2;
    *T += 0.5 * ms->modal[k] * (ym[2] * ym[2] + ym[3] * ym[3]);
    if (own)
      *V += 0.5 * m->ring.Kk[k] * (ym[0] * ym[0] + ym[1] * ym[1]);
  }
  if (!own) {
    /* ring and beams: (1/2) x^T K x of the assembled ring matrix (its
     * blocks mix the full and the radial beam matrix) */
    double *x = m->fr; /* scratch: the ring coordinates */
    x[0] = oy;
    x[1] = oz;
    for (int q = 0; q < m->nm; q++) {
      x[2 + 2 * q] = mst[4 * q];
      x[3 + 2 * q] = mst[4 * q + 1];
    }
    for (int r = 0; r < m->ni; r++) { /* the interior modes: unit mass */
      x[2 + 2 * m->nm + r] = y[L->interior + 2 * r];
      *T += 0.5 * y[L->interior + 2 * r + 1] * y[L->interior + 2 * r + 1];
    }
    for (int e = 0; e < m->nkc; e++) *V += 0.5 * m->kc[e].k * x[m->kc[e].i] * x[m->kc[e].j];
  }
  const double Hp = m->p.ges.groove_gap, ks = m->p.ges.stop_stiffness;
  for (int p = 0; p < m->nbeam; p++) {
    double ur, ut;
    model_sleeve_displacement(m, y, m->beam_eps[p], &ur, &ut);
    const double (*K)[2] = m->beam.K_rt;
    if (own)
      *V += 0.5 * (K[0][0] * ur * ur + 2.0 * K[0][1] * ur * ut + K[1][1] * ut * ut);
    for (int e = 0; e < 2; e++) {
      double u = ur, dummy;
      if (e == 1) model_sleeve_displacement(m, y, m->beam_eps[p] + m->beam.phi, &u, &dummy);
      const double over = ges_groove_closing(u) - Hp;
      if (over > 0.0) *V += 0.5 * ks * over * over;
    }
  }
}

void model_energy(model *m, const double *y, double *kinetic, double *potential)
{
  const model_layout *L = &m->L;
  const model_masses *ms = &m->mass;
  double T = 0.0, V = 0.0;
  if (m->qsr) {
    /* the flexure that goes with y (a failure leaves the last one) */
    border B;
    (void)model_fill_border_flexure(m, y, &B);
  }
  for (int j = 0; j < m->Z; j++) energy_roller(m, y, j, &T, &V);
  const double *yc = y + L->cage;
  T += 0.5 * ms->cage * (yc[2] * yc[2] + yc[3] * yc[3]) + 0.5 * ms->cage_inertia * yc[5] * yc[5];
  V -= ms->cage * (m->g_y * yc[0] + m->g_z * yc[1]);
  const double *yi = y + L->inner;
  T += 0.5 * ms->inner * (yi[2] * yi[2] + yi[3] * yi[3]);
  V -= (m->load_scale * m->Fr_y + ms->inner * m->g_y) * yi[0] +
       (m->load_scale * m->Fr_z + ms->inner * m->g_z) * yi[1];
  double oy = 0.0, oz = 0.0;
  if (m->ges) {
    oy = y[L->outer];
    oz = y[L->outer + 1];
    energy_outer(m, y, &T, &V);
  }
  /* land contact */
  const double cg = 0.5 * m->p.cage.guide_clearance;
  const double d = hypot(yc[0] - oy, yc[1] - oz) - cg;
  if (d > 0.0) V += 0.5 * m->p.cage.land_contact_stiffness * d * d;
  *kinetic = T;
  *potential = V;
}
