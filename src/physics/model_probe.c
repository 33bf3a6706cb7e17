/*
 * model_probe.c - the model's diagnostics probe (model.h model_probe): the
 * report values model_eval gathers when it is handed a probe (contact
 * pressures and films, roller loads and angles, the slice loads of the most
 * loaded contact) and model_probe_state's ring, cage and GES values (beam
 * stress, groove closing, ring flexure) at a state.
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

/* Hertz peak pressure of the most loaded slice and the film of a contact. */
static void probe_contact(const model *m, model_probe *pr, double delta, double tau, double F,
                          double Rx, double ubar)
{
  if (!(F > 0.0)) return;
  double qmax = 0.0;
  if (m->sp) {
    double q[GS_MAX_SLICES];
    slice_sums ss;
    slice_eval(&m->line, delta, tau, &ss, q);
    for (int k = 0; k < m->line.slices; k++) qmax = fmax(qmax, q[k]);
  } else {
    qmax = contact_line_max_slice(&m->line, delta);
  }
  double pmax = 0.0;
  lube_hertz_line(qmax / m->line.width, Rx, m->line.Eprime, NULL, &pmax);
  if (pmax > pr->p_max) pr->p_max = pmax;
  const double h = lube_film_dh(&m->p.lube, ubar, Rx, m->line.Eprime, F / m->len);
  if (h > 0.0 && (pr->film_min <= 0.0 || h < pr->film_min)) pr->film_min = h;
}

/* The probe's maxima and counters, reset before the roller loop. */
void model_probe_reset(const model *m, model_probe *pr)
{
  pr->q_max = 0.0;
  pr->loaded = 0;
  pr->p_max = 0.0;
  pr->film_min = 0.0;
  pr->pocket_force_max = 0.0;
  pr->max_roller_tilt = 0.0;
  pr->max_roller_skew = 0.0;
  pr->max_roller_axial = 0.0;
  pr->flange_force_max = 0.0;
  pr->slice_roller = 0;
  pr->slices = m->line.slices;
}

/* Roller j's loads, azimuth, angles and contacts into the probe; the
 * approach and tilt of the most loaded inner contact so far into
 * *del_top, *tilt_top. */
void model_probe_roller(const model *m, model_probe *pr, int j, const double *y,
                        const roller_res *o, double *del_top, double *tilt_top)
{
  const model_layout *L = &m->L;
  const int sr = m->stride;
  pr->q_inner[j] = o->Fin;
  pr->q_outer[j] = o->Fon;
  double a = fmod(y[L->roller0 + sr * j + 2], 2.0 * GS_PI);
  if (a < 0.0) a += 2.0 * GS_PI;
  pr->roller_azimuth[j] = a;
  if (o->Fin > pr->q_max || j == 0) {
    pr->slice_roller = j;
    *del_top = o->del_i;
    *tilt_top = o->tilt_i;
  }
  if (o->Fin > pr->q_max) pr->q_max = o->Fin;
  if (m->sp) {
    pr->max_roller_tilt = fmax(pr->max_roller_tilt, fabs(y[L->roller0 + sr * j + 5]));
    pr->max_roller_skew = fmax(pr->max_roller_skew, fabs(y[L->roller0 + sr * j + 7]));
    pr->max_roller_axial = fmax(pr->max_roller_axial, fabs(y[L->roller0 + sr * j + 9]));
    pr->flange_force_max = fmax(pr->flange_force_max, o->flange);
  }
  if (o->Fin > 0.0) pr->loaded++;
  if (o->pocket > pr->pocket_force_max) pr->pocket_force_max = o->pocket;
  probe_contact(m, pr, o->del_i, o->tilt_i, o->Fin, m->Rx_i, o->ubar_i);
  probe_contact(m, pr, o->del_o, o->tilt_o, o->Fon, m->Rx_o, o->ubar_o);
}

/* Elastic slice loads of the most loaded roller's inner contact. */
void model_probe_slices(const model *m, model_probe *pr, double del_top, double tilt_top)
{
  if (m->sp) {
    slice_sums ss;
    slice_eval(&m->line, del_top, tilt_top, &ss, pr->q_slices);
  } else {
    (void)contact_line_load(&m->line, del_top, NULL, pr->q_slices);
  }
}

void model_sleeve_displacement(const model *m, const double *y, double e, double *ur,
                               double *ut)
{
  const model_layout *L = &m->L;
  const double c = cos(e), s = sin(e);
  const double oy = y[L->outer], oz = y[L->outer + 1];
  double w = 0.0, v = 0.0;
  if (m->nm > 0) ring_displacement_state(&m->ring, mode_state(m, y), e, &w, &v);
  ges_coupling_end(m->coupling, oy * c + oz * s, -oy * s + oz * c, w, v, ur, ut);
}

/* model_sleeve_displacement at beam end e (beam e / 2, end B for even e,
 * A for odd), from the ends' cos/sin tables of model_create (ends_cos1,
 * ends_c, ends_s: the same values as ring_displacement_state's recurrence,
 * summed in the same order, so the same doubles) instead of two sincos and
 * the recurrence at every probe. */
static void sleeve_end(const model *m, const double *y, int e, double *ur, double *ut)
{
  const model_layout *L = &m->L;
  const double c = m->ends_cos1[e], s = m->ends_sin1[e];
  const double oy = y[L->outer], oz = y[L->outer + 1];
  double w = 0.0, v = 0.0;
  if (m->nm > 0) {
    const double *ym = mode_state(m, y);
    const int nmm = m->nm;
    const double *ck = m->ends_c + e * nmm, *sk = m->ends_s + e * nmm;
    for (int q = 0; q < nmm; q++) {
      const double a = ym[4 * q], b = ym[4 * q + 1];
      w += a * ck[q] + b * sk[q];
      v += (-a * sk[q] + b * ck[q]) / (double)(q + 2);
    }
  }
  ges_coupling_end(m->coupling, oy * c + oz * s, -oy * s + oz * c, w, v, ur, ut);
}

/* The FE-reduced support's largest beam and post stress (fe_support_stress)
 * for the ring coordinates of y: the boundary (translation, harmonics) and
 * the interior modes q = qt - Mib x_b (model.c assemble_ring). */
static double reduced_stress(const model *m, const double *y)
{
  const model_layout *L = &m->L;
  const fe_support *S = &m->fes;
  double xb[2 + 2 * GS_MAX_MODES], q[FE_INTERIOR_MAX];
  xb[0] = y[L->outer];
  xb[1] = y[L->outer + 1];
  const double *ym = m->nm > 0 ? mode_state(m, y) : NULL;
  for (int k = 0; k < m->nm; k++) {
    xb[2 + 2 * k] = ym[4 * k];
    xb[3 + 2 * k] = ym[4 * k + 1];
  }
  for (int r = 0; r < m->ni; r++) {
    const double *g = S->Mib + (size_t)r * (size_t)S->d;
    double v = y[L->interior + 2 * r];
    for (int c = 0; c < S->d; c++) v -= g[c] * xb[c];
    q[r] = v;
  }
  return fe_support_stress(S, xb, m->ni > 0 ? q : NULL);
}

void model_probe_state(model *m, double t, const double *y, model_probe *out)
{
  const model_layout *L = &m->L;
  memset(out, 0, sizeof *out);
  (void)model_eval(m, t, y, m->ydot_ws, out);
  const double *yd = m->ydot_ws;
  out->inner_acc[0] = yd[L->inner + 2];
  out->inner_acc[1] = yd[L->inner + 3];
  out->inner_pos[0] = y[L->inner];
  out->inner_pos[1] = y[L->inner + 1];
  out->cage_pos[0] = y[L->cage];
  out->cage_pos[1] = y[L->cage + 1];
  out->cage_speed = y[L->cage + 5];
  if (m->ges) {
    out->outer_acc[0] = yd[L->outer + 2];
    out->outer_acc[1] = yd[L->outer + 3];
    out->outer_pos[0] = y[L->outer];
    out->outer_pos[1] = y[L->outer + 1];
    out->ges_deflection = hypot(y[L->outer], y[L->outer + 1]);
    double smax = 0.0, cmax = 0.0;
    for (int p = 0; p < m->nbeam; p++) {
      double ur, ut, ua, uta;
      sleeve_end(m, y, 2 * p, &ur, &ut);
      /* both ends of the beam meet the travel stop (model_eval) */
      sleeve_end(m, y, 2 * p + 1, &ua, &uta);
      cmax = fmax(cmax, fmax(ges_groove_closing(ur), ges_groove_closing(ua)));
      if (m->fes.Kd) continue; /* the FE's stress, below */
      if (ges_beam_stress_bound(&m->beam, ur, ut) <= smax) continue; /* cannot raise it */
      const double sb = ges_beam_stress_max(&m->beam, ur, ut);
      if (sb > smax) smax = sb;
    }
    if (m->fes.Kd) smax = reduced_stress(m, y);
    out->beam_stress_max = smax;
    out->groove_closing_max = cmax;
    out->flexure_max =
        m->nm > 0 ? ring_flexure_max_state(&m->ring, mode_state(m, y), m->flex_ns, m->flex_tab) : 0.0;
  }
}
