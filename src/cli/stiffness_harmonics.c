/* stiffness_harmonics.c - `gesopt stiffness`'s harmonic coincidences
 * (stiffness_harmonics.h). */
#include "cli/stiffness_harmonics.h"

#include <math.h>
#include <stdio.h>

int stiffness_harmonics_json(json_t *j, const harmonics *h)
{
  json_t *hits = harmonics_json(h), *pts = json_array();
  if (!hits || !pts) {
    json_decref(hits);
    json_decref(pts);
    return -1;
  }
  for (int i = 0; i < h->npts; i++) {
    json_t *o = json_object();
    json_object_set_new(o, "radial_load_N", json_real(h->load_N[i]));
    json_object_set_new(o, "speed_rpm", json_real(h->speed_rpm[i]));
    json_object_set_new(o, "f_vc_Hz", json_real(h->f_vc_Hz[i]));
    json_object_set_new(o, "rigid_resonance_Hz",
                        isfinite(h->rigid_Hz[i]) ? json_real(h->rigid_Hz[i]) : json_null());
    json_array_append_new(pts, o);
  }
  json_object_set_new(j, "harmonic_points", pts);
  json_object_set_new(j, "harmonic_coincidences", hits);
  json_object_set_new(j, "inner_ring_mass_kg", json_real(h->inner_mass_kg));
  return 0;
}

void stiffness_harmonics_print(const harmonics *h)
{
  printf("resonances within +-%.0f %% of k f_vc (k = 1..%d; separation = 100 (mode - k f_vc) / "
         "k f_vc; ring modes per distinct speed, the rigid support's inner ring on its rollers, "
         "sqrt(F_r / (m_i delta_r)) / 2 pi with m_i = %.4f kg, per point):\n",
         HARMONICS_BAND_PCT, HARMONICS_K, h->inner_mass_kg);
  if (h->nhits == 0) printf("  none\n");
  for (int i = 0; i < h->nhits; i++) {
    const harmonics_hit *x = &h->hit[i];
    char w[160], hid[64], load[32];
    harmonics_what_words(x, w, sizeof w);
    const int own = harmonics_hidden(h, x, hid, sizeof hid);
    if (isfinite(x->load_N)) snprintf(load, sizeof load, "%6.0f N", x->load_N);
    else snprintf(load, sizeof load, "%8s", "");
    printf("  %6.0f r/min %s  %d f_vc = %7.1f Hz  %7.1f Hz %+6.1f %%  %s%s%s%s\n", x->speed_rpm,
           load, x->k, x->harmonic_Hz, x->mode_Hz, x->separation_pct, w,
           hid[0] ? "; not shown by " : "", hid, own ? " (the config's form)" : "");
  }
}
