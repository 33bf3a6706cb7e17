/*
 * model_state.c - the probe of a state (model.h model_probe_state): one
 * model_eval with a probe (model_probe.c's recorders fill the contacts'
 * values), then the ring, cage and GES values at the state (beam stress,
 * groove closing, ring flexure).  Above model.c: it calls model_eval, and
 * nothing in the model calls it.
 */
#include "physics/model.h"
#include "physics/model_impl.h"

#include <math.h>
#include <string.h>

#include "physics/ges.h"
#include "physics/ring.h"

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
