/*
 * section_harmonics.c - the design section's resonances against the
 * roller-pass harmonics (solve/harmonics.h): every supported ring mode
 * (per GES coupling) and the rigid support's inner ring on its rollers
 * within +-10 % of k f_vc (k = 1..6) at every envelope point, the same
 * list `gesopt stiffness --json` gives as harmonic_coincidences, with the
 * forms that cannot show each one.
 */
#include "report/report_impl.h"
#include "solve/harmonics.h"

#include <math.h>
#include <stdio.h>

void rp_design_harmonics(rp_ctx *c)
{
  FILE *h = c->h;
  harmonics *hm = NULL;
  gs_error e;
  gs_error_clear(&e);
  const gs_status st = harmonics_compute(&c->p, &hm, &e);
  if (st == GS_ENOMEM) c->oom = 1;
  if (st != GS_OK) {
    fputs("<p class=\"warn\">resonances against k f_vc not computed: ", h);
    rp_esc(h, e.msg);
    fputs("</p>\n", h);
    return;
  }
  fprintf(h, "<h3>Resonances at the roller-pass harmonics</h3>\n<p class=\"note\">Every "
             "resonance within &plusmn;%.0f %% of k f_vc (k = 1..%d; f_vc = Z f_c, the nominal "
             "cage frequency) at the envelope's points: the outer ring's modes on the beams under "
             "each GES coupling (once per speed; the quasi-static ring has no inertia, so the "
             "quasi-static form of that coupling cannot show them) and the rigid support's inner "
             "ring on its rollers across the load, sqrt(F_r / (m_i &delta;_r)) / 2&pi; with m_i = "
             "%.4f kg (docs/validation.md section 2.6). Separation = 100 (f &minus; k f_vc) / "
             "(k f_vc), %%. <code>gesopt stiffness --json</code> lists the same "
             "(harmonic_coincidences).</p>\n", HARMONICS_BAND_PCT, HARMONICS_K, hm->inner_mass_kg);
  if (hm->nhits == 0) {
    fputs("<p>None.</p>\n", h);
    harmonics_destroy(hm);
    return;
  }
  fputs("<table class=\"data\">\n<tr><th>speed (r/min)</th><th>load (N)</th><th>k</th>"
        "<th>k f_vc (Hz)</th><th>resonance</th><th>f (Hz)</th><th>separation (%)</th>"
        "<th>cannot show it</th></tr>\n", h);
  for (int i = 0; i < hm->nhits; i++) {
    const harmonics_hit *x = &hm->hit[i];
    char w[160], hid[64];
    harmonics_what_words(x, w, sizeof w);
    const int own = harmonics_hidden(hm, x, hid, sizeof hid);
    fputs("<tr>", h);
    rp_num_cell(h, x->speed_rpm, "%.0f");
    if (isfinite(x->load_N)) rp_num_cell(h, x->load_N, "%.0f");
    else fputs("<td>any</td>", h);
    fprintf(h, "<td>%d</td>", x->k);
    rp_num_cell(h, x->harmonic_Hz, "%.1f");
    fputs("<td>", h);
    rp_esc(h, w);
    fputs("</td>", h);
    rp_num_cell(h, x->mode_Hz, "%.1f");
    rp_num_cell(h, x->separation_pct, "%+.1f");
    fputs("<td>", h);
    rp_esc(h, hid[0] ? hid : "-");
    if (own) fputs(" <b>(the config's form)</b>", h);
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
  harmonics_destroy(hm);
}
