/*
 * harmonics.c - the resonances named against the roller-pass harmonics
 * (harmonics.h).
 */
#include "solve/harmonics.h"

#include "base/alloc.h"
#include "base/units.h"
#include "physics/ges.h"
#include "physics/model.h"
#include "physics/ring.h"
#include "physics/support.h"
#include "solve/qs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The supported modes of p's design under coupling c, degenerate pairs
 * once (relative difference below 1e-6), zero modes dropped. */
static gs_status modes_of(const gs_params *p, int c, double *f, int *n, gs_error *err)
{
  gs_params q = *p;
  q.ring.flexure = RING_MODAL;
  double all[2 * GS_MAX_MODES];
  int m = 0;
  *n = 0;
  gs_status st;
  if (c >= 0 && c < GES_COUPLING_COUNT && ges_couplings[c].reduced) {
    /* the FE's, when the config's own coupling is fe (every report and
     * stiffness run would otherwise build the FE: `stiffness --fe` shows
     * its modes for any config); none where its layout is refused (the
     * slot does not fit: the post constraint says so), so the analytic
     * forms still show */
    if (p->ges.coupling != c) return GS_OK;
    gs_error e2;
    gs_error_clear(&e2);
    st = support_modes(&q, c, all, NULL, &m, &e2);
    if (st == GS_EINPUT) return GS_OK;
    if (st != GS_OK) {
      *err = e2;
      return st;
    }
  } else if ((st = support_modes(&q, c, all, NULL, &m, err)) != GS_OK) {
    return st;
  }
  for (int i = 0; i < m; i++) {
    if (!(all[i] > 0.0)) continue;
    if (*n > 0 && all[i] - f[*n - 1] <= 1e-6 * all[i]) continue;
    f[(*n)++] = all[i];
  }
  return GS_OK;
}

/* The rigid support's inner ring resonance at (load, speed), Hz (NaN when
 * the static solve fails to converge or the load is zero). */
static gs_status rigid_resonance(const gs_params *p, double m_i, double load, double speed,
                                 double *f, gs_error *err)
{
  *f = (double)NAN;
  if (!(load > 0.0)) return GS_OK;
  gs_params q = *p;
  q.model.support = SUPPORT_RIGID;
  q.operating.radial_load = load;
  q.operating.speed = speed;
  qs_result r;
  gs_error e;
  gs_error_clear(&e);
  const gs_status st = qs_solve(&q, &r, &e);
  if (st == GS_ENOMEM) return GS_FAIL(err, GS_ENOMEM, "harmonics: out of memory");
  if (st != GS_OK || !r.converged) return GS_OK;
  const double delta = hypot(r.inner_disp[0], r.inner_disp[1]);
  if (delta > 0.0) *f = sqrt(load / (m_i * delta)) / (2.0 * GS_PI);
  return GS_OK;
}

static int add_hit(harmonics *h, int cap, harmonics_hit x)
{
  if (h->nhits >= cap) return 0;
  h->hit[h->nhits++] = x;
  return 1;
}

/* Hits by speed, then harmonic, then the ring modes (no load) before the
 * rigid support's by load, then frequency. */
static int hit_order(const void *va, const void *vb)
{
  const harmonics_hit *a = va, *b = vb;
  const double la = isfinite(a->load_N) ? a->load_N : -1.0;
  const double lb = isfinite(b->load_N) ? b->load_N : -1.0;
  if (a->speed_rpm != b->speed_rpm) return a->speed_rpm < b->speed_rpm ? -1 : 1;
  if (a->k != b->k) return a->k < b->k ? -1 : 1;
  if (la != lb) return la < lb ? -1 : 1;
  if (a->coupling != b->coupling) return a->coupling < b->coupling ? -1 : 1;
  return (a->mode_Hz > b->mode_Hz) - (a->mode_Hz < b->mode_Hz);
}

gs_status harmonics_compute(const gs_params *p, harmonics **out, gs_error *err)
{
  *out = NULL;
  harmonics *h = gs_calloc(1, sizeof *h);
  if (!h) return GS_FAIL(err, GS_ENOMEM, "harmonics: out of memory");
  gs_status st = GS_OK;
  model *m = NULL;
  h->config_flexure = p->ring.flexure;
  h->config_coupling = p->ges.coupling;
  if (p->envelope.count > 0) {
    h->npts = p->envelope.count;
    for (int i = 0; i < h->npts; i++) {
      h->load_N[i] = p->envelope.point[i].radial_load;
      h->speed_rpm[i] = p->envelope.point[i].speed * 30.0 / GS_PI;
    }
  } else {
    h->npts = 1;
    h->load_N[0] = p->operating.radial_load;
    h->speed_rpm[0] = p->operating.speed * 30.0 / GS_PI;
  }
  for (int c = 0; c < HARMONICS_COUPLINGS && st == GS_OK; c++)
    st = modes_of(p, c, h->mode_Hz[c], &h->nmodes[c], err);
  if (st != GS_OK) goto cleanup;
  {
    gs_params q = *p;
    q.model.support = SUPPORT_RIGID;
    if ((st = model_create(&q, &m, err)) != GS_OK) goto cleanup;
    model_masses ms;
    model_get_masses(m, &ms);
    h->inner_mass_kg = ms.inner;
  }
  const double Z = (double)p->bearing.roller_count;
  const double ratio = p->bearing.roller_diameter / p->bearing.pitch_diameter;
  for (int i = 0; i < h->npts && st == GS_OK; i++) {
    const double f_i = h->speed_rpm[i] / 60.0;
    h->f_vc_Hz[i] = Z * 0.5 * f_i * (1.0 - ratio);
    st = rigid_resonance(p, h->inner_mass_kg, h->load_N[i], h->speed_rpm[i] * GS_PI / 30.0,
                         &h->rigid_Hz[i], err);
  }
  if (st != GS_OK) goto cleanup;
  int nm = 0;
  for (int c = 0; c < HARMONICS_COUPLINGS; c++) nm += h->nmodes[c];
  const int cap = h->npts * HARMONICS_K * (nm + 1);
  h->hit = gs_malloc((size_t)(cap > 0 ? cap : 1) * sizeof *h->hit);
  if (!h->hit) {
    st = GS_FAIL(err, GS_ENOMEM, "harmonics: out of memory");
    goto cleanup;
  }
  for (int i = 0; i < h->npts; i++) {
    int first = 1; /* the first point of this speed lists the ring modes */
    for (int j = 0; j < i; j++)
      if (h->speed_rpm[j] == h->speed_rpm[i]) first = 0;
    for (int k = 1; k <= HARMONICS_K; k++) {
      const double fh = k * h->f_vc_Hz[i];
      if (!(fh > 0.0)) continue;
      for (int c = 0; first && c < HARMONICS_COUPLINGS; c++)
        for (int q = 0; q < h->nmodes[c]; q++) {
          const double s = 100.0 * (h->mode_Hz[c][q] - fh) / fh;
          if (fabs(s) <= HARMONICS_BAND_PCT)
            add_hit(h, cap, (harmonics_hit){HARMONICS_RING_MODE, c, q, i, (double)NAN,
                                            h->speed_rpm[i], k, fh, h->mode_Hz[c][q], s});
        }
      if (isfinite(h->rigid_Hz[i])) {
        const double s = 100.0 * (h->rigid_Hz[i] - fh) / fh;
        if (fabs(s) <= HARMONICS_BAND_PCT)
          add_hit(h, cap, (harmonics_hit){HARMONICS_RIGID, -1, -1, i, h->load_N[i],
                                          h->speed_rpm[i], k, fh, h->rigid_Hz[i], s});
      }
    }
  }
  qsort(h->hit, (size_t)h->nhits, sizeof *h->hit, hit_order);
cleanup:
  model_destroy(m);
  if (st != GS_OK) {
    harmonics_destroy(h);
    return st;
  }
  *out = h;
  return GS_OK;
}

void harmonics_destroy(harmonics *h)
{
  if (!h) return;
  gs_free(h->hit);
  gs_free(h);
}

void harmonics_what_words(const harmonics_hit *x, char *buf, size_t len)
{
  if (x->what == HARMONICS_RIGID)
    snprintf(buf, len, "rigid support: inner ring on its rollers, across the load (F_r / delta_r)");
  else
    snprintf(buf, len, "ring mode on the beams (ges.coupling %s)", ges_coupling_name(x->coupling));
}

int harmonics_hidden(const harmonics *h, const harmonics_hit *x, char *buf, size_t len)
{
  if (len) buf[0] = '\0';
  if (x->what != HARMONICS_RING_MODE) return 0;
  snprintf(buf, len, "%s / %s", ring_flexure_name(RING_QUASI_STATIC),
           ges_coupling_name(x->coupling));
  return h->config_coupling == x->coupling && h->config_flexure != RING_MODAL;
}

json_t *harmonics_json(const harmonics *h)
{
  json_t *a = json_array();
  if (!a) return NULL;
  for (int i = 0; i < h->nhits; i++) {
    const harmonics_hit *x = &h->hit[i];
    json_t *o = json_object();
    char w[160], hid[64], shown[64];
    harmonics_what_words(x, w, sizeof w);
    const int own = harmonics_hidden(h, x, hid, sizeof hid);
    if (x->what == HARMONICS_RIGID) snprintf(shown, sizeof shown, "rigid support");
    else snprintf(shown, sizeof shown, "modal / %s", ges_coupling_name(x->coupling));
    json_object_set_new(o, "speed_rpm", json_real(x->speed_rpm));
    json_object_set_new(o, "load_N", isfinite(x->load_N) ? json_real(x->load_N) : json_null());
    json_object_set_new(o, "k", json_integer(x->k));
    json_object_set_new(o, "harmonic_Hz", json_real(x->harmonic_Hz));
    json_object_set_new(o, "what", json_string(w));
    json_object_set_new(o, "mode_Hz", json_real(x->mode_Hz));
    json_object_set_new(o, "separation_percent", json_real(x->separation_pct));
    json_object_set_new(o, "shown_by", json_string(shown));
    json_object_set_new(o, "not_shown_by", hid[0] ? json_string(hid) : json_null());
    json_object_set_new(o, "config_form_cannot_show", json_boolean(own));
    if (json_array_append_new(a, o)) {
      json_decref(a);
      return NULL;
    }
  }
  return a;
}
