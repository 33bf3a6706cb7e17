/*
 * model_probe.c - the model's diagnostics probe (model.h model_probe): the
 * recorders of the report values model_eval gathers when it is handed a
 * probe (contact pressures and films, roller loads and angles, the slice
 * loads of the most loaded contact), and the sleeve displacement at a beam
 * end.  model_eval calls these; the probe's entry point, which calls
 * model_eval, is model_state.c (so the two files call one way each).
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
