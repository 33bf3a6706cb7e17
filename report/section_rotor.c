/*
 * section_rotor.c - the rotor's critical speeds on the design's support
 * (src/solve/rotor_chain.h, docs/model.md "Rotor critical speeds"): a
 * Campbell diagram at the envelope point with the smallest separation
 * margin (forward and backward whirl frequencies against speed, the 1x
 * line, the envelope speeds marked and the required margin around each
 * shaded, the critical speeds as points), a table of the stiffness chain,
 * critical speeds and margins at every envelope point, and the same under
 * each GES coupling (the ring flexure does not enter the chain: k_radial is
 * the rigid ring's).  Only for a config with a rotor section; computed
 * here from the config and the design (a few quasi-static solutions and
 * eigen-solves), not read from a file.
 */
#include "report/report_impl.h"

#include "base/units.h"
#include "base/util.h"
#include "physics/ges.h"
#include "solve/rotor_chain.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define CAMPBELL_POINTS 241

static void rpm_cells(FILE *h, const double *v, int n)
{
  fputs("<td>", h);
  if (n == 0) fputs("none", h);
  for (int i = 0; i < n; i++) fprintf(h, "%s%.0f", i ? ", " : "", v[i] * GS_RPM_PER_RAD_S);
  fputs("</td>", h);
}

/* The Campbell diagram of model m up to top (rad/s). */
static void campbell(rp_ctx *c, const rotor_model *m, const rotor_chain_point *worst,
                     const gs_params *p)
{
  const double top = worst->crit.speed_max;
  const double req = p->design.critical_speed_margin;
  FILE *d = rp_fig_open(c, "campbell", "dat");
  if (!d) return;
  fputs("# speed_rpm forward_1 forward_2 backward_1 backward_2 (whirl frequency, c/min)\n", d);
  double wmax = 0.0;
  for (int i = 0; i < CAMPBELL_POINTS; i++) {
    const double s = top * (double)i / (CAMPBELL_POINTS - 1);
    rotor_whirl w;
    gs_error e;
    if (rotor_whirl_at(m, s, &w, &e) != GS_OK) continue;
    fprintf(d, "%.8g", s * GS_RPM_PER_RAD_S);
    for (int k = 0; k < ROTOR_MODES; k++) {
      if (k < w.nforward && w.forward[k] > wmax) wmax = w.forward[k];
      fprintf(d, " %.8g", k < w.nforward ? w.forward[k] * GS_RPM_PER_RAD_S : (double)NAN);
    }
    for (int k = 0; k < ROTOR_MODES; k++)
      fprintf(d, " %.8g", k < w.nbackward ? w.backward[k] * GS_RPM_PER_RAD_S : (double)NAN);
    fputc('\n', d);
  }
  fputs("\n\n# critical speeds: speed_rpm (= frequency) forward(1)/backward(0)\n", d);
  for (int i = 0; i < worst->crit.nforward; i++)
    fprintf(d, "%.8g %.8g 1\n", worst->crit.forward[i] * GS_RPM_PER_RAD_S,
            worst->crit.forward[i] * GS_RPM_PER_RAD_S);
  for (int i = 0; i < worst->crit.nbackward; i++)
    fprintf(d, "%.8g %.8g 0\n", worst->crit.backward[i] * GS_RPM_PER_RAD_S,
            worst->crit.backward[i] * GS_RPM_PER_RAD_S);
  if (worst->crit.nforward + worst->crit.nbackward == 0) fputs("nan nan 1\n", d);
  rp_fig_close(c, d);

  FILE *g = rp_fig_script(c, "campbell", 760, 520);
  if (!g) return;
  const double xmax = top * GS_RPM_PER_RAD_S;
  const double ymax = 1.05 * fmax(wmax * GS_RPM_PER_RAD_S, xmax);
  fprintf(g, "set xlabel 'rotor speed (r/min)'\nset ylabel 'whirl frequency (c/min)'\n"
             "set xrange [0:%.8g]\nset yrange [0:%.8g]\nset key inside bottom right box opaque\n"
             "set grid\n", xmax, ymax);
  /* the envelope speeds (lines) and the required margin around each */
  int obj = 1;
  double seen[GS_MAX_ENVELOPE];
  int ns = 0;
  for (int i = 0; i < p->envelope.count; i++) {
    const double s = p->envelope.point[i].speed * GS_RPM_PER_RAD_S;
    int dup = 0;
    for (int k = 0; k < ns; k++) dup |= seen[k] == s;
    if (dup) continue;
    seen[ns++] = s;
    if (req > 0.0)
      fprintf(g, "set object %d rect from %.8g, graph 0 to %.8g, graph 1 behind "
                 "fc rgb '#f4c7c3' fs solid 0.55 noborder\n",
              obj++, s * (1.0 - req), s * (1.0 + req));
    fprintf(g, "set arrow from %.8g, graph 0 to %.8g, graph 1 nohead lc rgb '#b03a2e' lw 1.5 dt 2\n",
            s, s);
  }
  fputs("plot x title '1x' lc rgb 'black' lw 1.5, "
        "'campbell.dat' index 0 using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'forward', "
        "'' index 0 using 1:3 with lines lw 2 lc rgb '#1f5fa8' notitle, "
        "'' index 0 using 1:4 with lines lw 2 dt 3 lc rgb '#2e8b57' title 'backward', "
        "'' index 0 using 1:5 with lines lw 2 dt 3 lc rgb '#2e8b57' notitle, "
        "'' index 1 using 1:($3 > 0 ? $2 : 1/0) with points pt 7 ps 1.4 lc rgb '#1f5fa8' "
        "title 'forward critical speed', "
        "'' index 1 using 1:($3 > 0 ? 1/0 : $2) with points pt 6 ps 1.4 lc rgb '#2e8b57' "
        "title 'backward critical speed'\n", g);
  char shade[96], cap[700];
  if (req > 0.0)
    snprintf(shade, sizeof shade, "shaded: the required separation margin (%.0f %%) around each",
             req * 100.0);
  else
    snprintf(shade, sizeof shade, "no separation margin required, none shaded");
  snprintf(cap, sizeof cap,
           "Campbell diagram of the rotor on the chosen support at the envelope point of the "
           "smallest margin (%.0f N, %.0f r/min: bearing %.3g N/m in series with the GES). "
           "Dashed red lines: the envelope speeds; %s; points: the critical speeds (whirl "
           "frequency = speed).",
           worst->load, worst->speed * GS_RPM_PER_RAD_S, worst->k_bearing, shade);
  rp_fig_finish(c, g, "campbell", cap);
}

/* The chain under each coupling (k_radial differs ~70x between them): the
 * smallest margin over the envelope and where. */
static void forms_table(FILE *h, const gs_params *p)
{
  gs_error e;
  gs_error_clear(&e);
  char nf[16], nc[16];
  fprintf(h, "<h3>Under each model form</h3>\n<p>The GES stiffness of the chain is the rigid ring's "
          "k_radial under the coupling (the ring flexure, modal or quasi_static, does not enter it), "
          "so the %s model forms give %s chains.</p>\n", gs_count_words(GES_FORM_COUNT, nf, sizeof nf),
          gs_count_words(GES_COUPLING_COUNT, nc, sizeof nc));
  fputs("<table class=\"data\">\n<tr><th>coupling</th>"
        "<th>GES k_radial (N/m)</th><th>smallest margin (%)</th><th>at (N, r/min)</th>"
        "<th>forward critical speeds there (r/min)</th></tr>\n", h);
  for (int cp = 0; cp < GES_COUPLING_COUNT; cp++) {
    gs_params q = *p;
    q.ges.coupling = cp;
    double kq, cq;
    fprintf(h, "<tr><td>%s%s</td>", ges_coupling_name(cp), cp == (int)p->ges.coupling ? " (config)" : "");
    if (rotor_chain_ges(&q, &kq, &cq, &e) != GS_OK) {
      fputs("<td colspan=\"4\">", h);
      rp_esc(h, e.msg);
      fputs("</td></tr>\n", h);
      continue;
    }
    rotor_chain_point wq;
    int have = 0;
    for (int i = 0; i < q.envelope.count; i++) {
      rotor_chain_point pt;
      const envelope_point *ep = &q.envelope.point[i];
      if (rotor_chain_point_eval(&q, kq, cq, ep->radial_load, ep->speed, &pt, &e) != GS_OK) continue;
      if (!have || pt.margin < wq.margin) wq = pt, have = 1;
    }
    fprintf(h, "<td>%.4g</td>", kq);
    if (!have) {
      fputs("<td colspan=\"3\">not computed</td></tr>\n", h);
      continue;
    }
    rp_num_cell(h, isfinite(wq.margin) ? wq.margin * 100.0 : (double)NAN, "%.1f");
    fprintf(h, "<td>%.0f, %.0f</td>", wq.load, wq.speed * GS_RPM_PER_RAD_S);
    rpm_cells(h, wq.crit.forward, wq.crit.nforward);
    fputs("</tr>\n", h);
  }
  fputs("</table>\n", h);
}

void rp_section_rotor(rp_ctx *c)
{
  if (!c->have_params || c->p.rotor.mass <= 0.0) return;
  const gs_params *p = &c->p;
  FILE *h = c->h;
  char req_text[96];
  if (p->design.critical_speed_margin > 0.0)
    snprintf(req_text, sizeof req_text, "%.1f %% (design.critical_speed_margin_pct)",
             p->design.critical_speed_margin * 100.0);
  else
    snprintf(req_text, sizeof req_text, "none (design.critical_speed_margin_pct = 0)");
  fprintf(h, "<p>Rigid rotor of %.4g kg (I<sub>d</sub> %.4g, I<sub>p</sub> %.4g kg m&sup2;) on the "
             "GES bearing at %+.4g m and a support of %.4g N/m, %.4g N s/m at %+.4g m from its centre "
             "of mass (docs/model.md, &ldquo;Rotor critical speeds&rdquo;). Separation margin "
             "|N<sub>c</sub> &minus; N|/N as API 684 defines it; required: %s.</p>\n",
          p->rotor.mass, p->rotor.transverse_inertia, p->rotor.polar_inertia, p->rotor.ges_position,
          p->rotor.other_stiffness, p->rotor.other_damping, p->rotor.other_position,
          req_text);
  double k_ges, c_ges;
  gs_error e;
  gs_error_clear(&e);
  if (rotor_chain_ges(p, &k_ges, &c_ges, &e) != GS_OK) {
    fputs("<p class=\"warn\">The stiffness chain could not be computed: ", h);
    rp_esc(h, e.msg);
    fputs("</p>\n", h);
    return;
  }
  fprintf(h, "<p>GES radial stiffness (%s coupling) %.4g N/m, damping %.4g N s/m.</p>\n",
          ges_coupling_name(p->ges.coupling), k_ges, c_ges);
  fputs("<table class=\"data\">\n<tr><th>load (N)</th><th>speed (r/min)</th><th>bearing k_b (N/m)</th>"
        "<th>in series with the GES (N/m)</th><th>forward critical speeds (r/min)</th>"
        "<th>backward critical speeds (r/min)</th><th>margin (%)</th><th>result</th></tr>\n", h);
  rotor_chain_point worst;
  memset(&worst, 0, sizeof worst);
  int have_worst = 0;
  for (int i = 0; i < p->envelope.count; i++) {
    const envelope_point *ep = &p->envelope.point[i];
    rotor_chain_point pt;
    if (rotor_chain_point_eval(p, k_ges, c_ges, ep->radial_load, ep->speed, &pt, &e) != GS_OK) {
      fprintf(h, "<tr><td>%.0f</td><td>%.0f</td><td colspan=\"6\">", ep->radial_load,
              ep->speed * GS_RPM_PER_RAD_S);
      rp_esc(h, e.msg);
      fputs("</td></tr>\n", h);
      continue;
    }
    if (!have_worst || pt.margin < worst.margin) worst = pt, have_worst = 1;
    const double req = p->design.critical_speed_margin;
    const int pass = !(pt.margin < req);
    fprintf(h, "<tr><td>%.0f</td><td>%.0f</td><td>%.4g</td><td>%.4g</td>", pt.load,
            pt.speed * GS_RPM_PER_RAD_S, pt.k_bearing, pt.k_support);
    rpm_cells(h, pt.crit.forward, pt.crit.nforward);
    rpm_cells(h, pt.crit.backward, pt.crit.nbackward);
    rp_num_cell(h, isfinite(pt.margin) ? pt.margin * 100.0 : (double)NAN, "%.1f");
    if (req > 0.0) fprintf(h, "<td class=\"%s\">%s</td></tr>\n", pass ? "pass" : "fail", pass ? "pass" : "FAIL");
    else fputs("<td>&ndash;</td></tr>\n", h);
  }
  fputs("</table>\n", h);
  if (have_worst) {
    if (!c->gnuplot) rp_no_figures_note(c, "the Campbell diagram");
    else {
      rotor_model m;
      rotor_chain_model(p, worst.k_bearing, k_ges, c_ges, &m);
      campbell(c, &m, &worst, p);
    }
  }

  forms_table(h, p);
}
