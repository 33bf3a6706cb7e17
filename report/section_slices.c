/*
 * section_slices.c - inner-race slice loads along the most loaded roller.
 *
 * Slice loads (MODEL.md section 4): slice k = 0..N_s-1 of the roller's
 * effective length l at x_k = -l/2 + (k + 1/2) l/N_s (x < 0 first); mean
 * q_mean = sum q_k / N_s; edge-to-mean ratio max(q_0, q_{N_s-1}) / q_mean
 * (NaN for an unloaded roller).
 */
#include "report/report_impl.h"
#include "base/alloc.h"
#include "base/units.h"
#include "report/summary.h"
#include "solve/qs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Slice loads along the roller (edge loading)                              */
/* ------------------------------------------------------------------------ */

/* One distribution q_k, k = 0..n-1, of the inner-race slice loads of the
 * most loaded roller; slice k at x_k = -l/2 + (k + 1/2) l / n (MODEL.md
 * section 4). */
typedef struct rp_slice_set {
  char label[16];           /* "run", "rigid", "GES"                        */
  int n;                    /* N_s                                          */
  double q[GS_MAX_SLICES];  /* slice loads, N                               */
  double tilt_deg;          /* largest |roller tilt|, deg (NaN: not known)  */
  double skew_deg;          /* largest |roller skew|, deg (NaN: not known)  */
  double axial_um;          /* largest |axial roller travel|, um (NaN)      */
  double rib_N;             /* largest roller end / rib force, N (NaN)      */
} rp_slice_set;

/* slice_loads_N, max_roller_tilt_deg, max_roller_skew_deg,
 * max_roller_axial_um, flange_force_max_N of a summary.json
 * (sim_result_json); 0 when it has no slice loads. */
static int slices_from_summary(const json_t *s, const char *label, rp_slice_set *out)
{
  const json_t *a = json_object_get(s, "slice_loads_N");
  size_t n = json_array_size(a);
  if (n < 1 || n > GS_MAX_SLICES) return 0;
  memset(out, 0, sizeof *out);
  snprintf(out->label, sizeof out->label, "%s", label);
  out->n = (int)n;
  for (size_t k = 0; k < n; k++) {
    const json_t *v = json_array_get(a, k);
    if (!json_is_number(v)) return 0;
    out->q[k] = json_number_value(v);
  }
  out->tilt_deg = rp_jget(s, "max_roller_tilt_deg");
  out->skew_deg = rp_jget(s, "max_roller_skew_deg");
  out->axial_um = rp_jget(s, "max_roller_axial_um");
  out->rib_N = rp_jget(s, "flange_force_max_N");
  return 1;
}

/* Quasi-static slice loads of the design on a support at the operating
 * point (qs_solve, solve/qs.h); 0 when it does not converge or has no
 * slices. */
static int slices_from_static(const gs_params *p, support_kind support, const char *label,
                              rp_slice_set *out, int *oom)
{
  gs_params q = *p;
  q.model.support = support;
  qs_result *r = gs_calloc(1, sizeof *r);
  int ok = 0;
  gs_error e;
  gs_error_clear(&e);
  if (!r) *oom = 1;
  gs_status qst = r ? qs_solve(&q, r, &e) : GS_ENOMEM;
  if (qst == GS_ENOMEM) *oom = 1;
  if (r && qst == GS_OK && r->converged && r->slices >= 1 && r->slices <= GS_MAX_SLICES) {
    memset(out, 0, sizeof *out);
    snprintf(out->label, sizeof out->label, "%s", label);
    out->n = r->slices;
    memcpy(out->q, r->q_slices, (size_t)r->slices * sizeof out->q[0]);
    out->tilt_deg = q.model.dof == DOF_SPATIAL ? r->tilt_max * GS_DEG_PER_RAD : 0.0;
    out->skew_deg = (double)NAN; /* skew is a dynamic quantity */
    out->axial_um = (double)NAN; /* so are axial travel and rib force */
    out->rib_N = (double)NAN;
    ok = 1;
  }
  gs_free(r);
  return ok;
}

static double slice_mean(const rp_slice_set *s)
{
  double sum = 0.0;
  for (int k = 0; k < s->n; k++) sum += s->q[k];
  return sum / s->n;
}

/* Edge-to-mean ratio: the larger end slice load over the mean slice load
 * (NaN for an unloaded roller). */
static double slice_edge_ratio(const rp_slice_set *s)
{
  double m = slice_mean(s);
  return m > 0.0 ? fmax(s->q[0], s->q[s->n - 1]) / m : (double)NAN;
}

static void slice_row(FILE *h, const char *name, const char *unit, const rp_slice_set *set, int ns,
                      int what, const char *fmt)
{
  fputs("<tr><th>", h);
  rp_esc(h, name);
  fputs("</th>", h);
  for (int i = 0; i < ns; i++) {
    const rp_slice_set *s = &set[i];
    double v = (double)NAN, qmax = s->q[0];
    for (int k = 1; k < s->n; k++) qmax = fmax(qmax, s->q[k]);
    switch (what) {
    case 0: v = (double)s->n; break;
    case 1: v = slice_mean(s); break;
    case 2: v = qmax; break;
    case 3: v = s->q[0]; break;
    case 4: v = s->q[s->n - 1]; break;
    case 5: v = slice_edge_ratio(s); break;
    case 6: v = s->tilt_deg; break;
    case 7: v = s->skew_deg; break;
    case 8: v = s->axial_um; break;
    default: v = s->rib_N; break;
    }
    rp_num_cell(h, v, fmt);
  }
  fputs("<td>", h);
  rp_esc(h, unit);
  fputs("</td></tr>\n", h);
}

/* The slice-load sets of this folder into set[0..2]: the dynamic runs'
 * (ges/, rigid/, the folder itself), else the quasi-static equilibrium of
 * the design on both supports (*dynamic = 0).  Returns how many. */
static int slices_collect(rp_ctx *c, rp_slice_set *set, int *dynamic)
{
  int ns = 0;
  *dynamic = 1;
  const char *subs[3] = {"ges", "rigid", ""};
  const char *labels[3] = {"GES", "rigid", "run"};
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    rp_pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    json_t *s = rp_json_in(dir, "summary.json");
    if (s && slices_from_summary(s, labels[i], &set[ns])) ns++;
    json_decref(s);
  }
  if (ns == 0 && c->have_params) {
    /* no simulation results with slice loads here (the evaluation store and
     * best.json keep none): the quasi-static equilibrium of the chosen
     * design at the operating point */
    *dynamic = 0;
    if (slices_from_static(&c->p, SUPPORT_GES, "GES", &set[ns], &c->oom)) ns++;
    if (slices_from_static(&c->p, SUPPORT_RIGID, "rigid", &set[ns], &c->oom)) ns++;
  }
  return ns;
}

/* The section's opening: where the loads come from, the slice positions,
 * the model, and the table of each set's summary quantities. */
static void slices_summary(rp_ctx *c, const rp_slice_set *set, int ns, int dynamic, double l, int have_l)
{
  FILE *h = c->h;
  fputs("<p>", h);
  if (dynamic)
    fputs("Inner-race slice loads q<sub>k</sub> of the most loaded roller at the largest roller load "
          "of the measurement window of the dynamic run (summary.json", h);
  else
    fprintf(h, "Inner-race slice loads q<sub>k</sub> of the most loaded roller in the quasi-static "
               "equilibrium of the design above at the operating point (%.6g N, %.6g r/min; no dynamic "
               "slice loads are stored in this folder",
            c->p.operating.radial_load, c->p.operating.speed * 30.0 / GS_PI);
  fputs("); slice k of N<sub>s</sub> at x<sub>k</sub> = &minus;l/2 + (k + 1/2) l/N<sub>s</sub>", h);
  if (have_l) fprintf(h, ", l = %.4g mm.", l * 1e3);
  else fputs(" (roller length l unknown without a config: x in units of l).", h);
  fputs(" Edge loading: an edge-to-mean ratio (end slice load / mean slice load) above 1 means the "
        "roller end carries more than the average slice, because the crown is too small or the rings "
        "are misaligned.</p>\n<p>", h);
  if (c->have_params) {
    double mis = c->p.operating.misalignment * GS_DEG_PER_RAD;
    if (c->p.model.dof == DOF_SPATIAL)
      fprintf(h, "Model: spatial (roller tilt and skew), inner ring misalignment %.4g deg (%s).", mis,
              c->config_source);
    else
      fprintf(h, "Model: planar (no roller tilt or skew, misalignment %.4g deg%s, %s): the "
                 "distribution is symmetric about the roller centre and set by the crown alone.",
              mis, mis != 0.0 ? " not used by the planar model" : "", c->config_source);
  } else {
    fputs("Model degrees of freedom and misalignment: not recorded in this folder (no config).", h);
  }
  fputs("</p>\n<table class=\"data\">\n<tr><th>quantity</th>", h);
  for (int i = 0; i < ns; i++) {
    fputs("<th>", h);
    rp_esc(h, set[i].label);
    fputs("</th>", h);
  }
  fputs("<th>unit</th></tr>\n", h);
  slice_row(h, "slices N_s", "", set, ns, 0, "%.0f");
  slice_row(h, "mean slice load", "N", set, ns, 1, "%.4g");
  slice_row(h, "largest slice load", "N", set, ns, 2, "%.4g");
  slice_row(h, "end slice load, x < 0", "N", set, ns, 3, "%.4g");
  slice_row(h, "end slice load, x > 0", "N", set, ns, 4, "%.4g");
  slice_row(h, "edge-to-mean ratio (larger end / mean)", "", set, ns, 5, "%.4f");
  slice_row(h, "max roller tilt", "deg", set, ns, 6, "%.4g");
  slice_row(h, "max roller skew", "deg", set, ns, 7, "%.4g");
  slice_row(h, "max axial roller travel", "um", set, ns, 8, "%.4g");
  slice_row(h, "max roller end / rib force", "N", set, ns, 9, "%.4g");
  fputs("</table>\n", h);
  if (!dynamic) fputs("<p class=\"note\">Skew is a dynamic quantity: none in the quasi-static equilibrium.</p>\n", h);
}

/* The chart of the sets with nn slices (the first set's count), each with
 * its mean slice load. */
static void slices_chart(rp_ctx *c, const rp_slice_set *set, int ns, int nn, double l, int have_l)
{
  FILE *d = rp_fig_open(c, "slices", "dat");
  if (!d) return;
  fputs("# x_mm x_over_l", d);
  for (int i = 0; i < ns; i++)
    if (set[i].n == nn) fprintf(d, " q_%s_N", set[i].label);
  fputc('\n', d);
  for (int k = 0; k < nn; k++) {
    double xl = -0.5 + (k + 0.5) / nn;
    fprintf(d, "%.10g %.10g", have_l ? xl * l * 1e3 : (double)NAN, xl);
    for (int i = 0; i < ns; i++)
      if (set[i].n == nn) fprintf(d, " %.10g", set[i].q[k]);
    fputc('\n', d);
  }
  FILE *g = rp_fig_close(c, d) == 0 ? rp_fig_script(c, "slices", 760, 400) : NULL;
  if (!g) return;
  static const char *const colour[3] = {"#2a6fb0", "#555555", "#c0392b"};
  double half = have_l ? 0.5 * l * 1e3 : 0.5;
  fprintf(g, "set xlabel '%s'\nset ylabel 'slice load q_k (N)'\nset xrange [%.10g:%.10g]\n"
             "set yrange [0:*]\nplot ",
          have_l ? "axial position x (mm)" : "axial position x / l", -half, half);
  int col = 3, np = 0;
  for (int i = 0; i < ns; i++) {
    if (set[i].n != nn) continue;
    fprintf(g, "%s'slices.dat' using %d:%d with linespoints pt 7 ps 0.7 lw 2 lc rgb '%s' title '%s', "
               "%.10g with lines dt 2 lc rgb '%s' title '%s mean'",
            np++ ? ", " : "", have_l ? 1 : 2, col, colour[i % 3], set[i].label, slice_mean(&set[i]),
            colour[i % 3], set[i].label);
    col++;
  }
  fputc('\n', g);
  rp_fig_finish(c, g, "slices", "Slice loads q_k along the roller (the most loaded roller), with the mean slice load (dashed)");
}

/* Every slice of the sets with nn slices, one row each. */
static void slices_table(FILE *h, const rp_slice_set *set, int ns, int nn, double l, int have_l)
{
  fputs("<div class=\"scroll\"><table class=\"data\">\n<tr><th>k</th><th>x_k / l</th>", h);
  if (have_l) fputs("<th>x_k (mm)</th>", h);
  for (int i = 0; i < ns; i++) {
    if (set[i].n != nn) continue;
    fputs("<th>q_k ", h);
    rp_esc(h, set[i].label);
    fputs(" (N)</th>", h);
  }
  fputs("</tr>\n", h);
  for (int k = 0; k < nn; k++) {
    double xl = -0.5 + (k + 0.5) / nn;
    fprintf(h, "<tr><td class=\"n\">%d</td>", k);
    rp_num_cell(h, xl, "%.4f");
    if (have_l) rp_num_cell(h, xl * l * 1e3, "%.4f");
    for (int i = 0; i < ns; i++)
      if (set[i].n == nn) rp_num_cell(h, set[i].q[k], "%.5g");
    fputs("</tr>\n", h);
  }
  fputs("</table></div>\n", h);
}

void rp_section_slices(rp_ctx *c)
{
  rp_slice_set *set = gs_calloc(3, sizeof *set);
  if (!set) {
    c->oom = 1;
    return;
  }
  int dynamic;
  int ns = slices_collect(c, set, &dynamic);
  if (ns == 0) {
    gs_free(set);
    fputs("<p class=\"note\">No slice loads: no summary.json with slice_loads_N here, and the "
          "quasi-static equilibrium of the config's design did not give any.</p>\n", c->h);
    return;
  }
  FILE *h = c->h;
  double l = c->have_params ? c->p.bearing.roller_length : 0.0;
  int have_l = isfinite(l) && l > 0.0;
  slices_summary(c, set, ns, dynamic, l, have_l);
  /* the chart and the table: the sets with the first one's slice count */
  int nn = set[0].n, nsame = 0;
  for (int i = 0; i < ns; i++) nsame += set[i].n == nn;
  if (!c->gnuplot) rp_no_figures_note(c, "slice loads");
  else slices_chart(c, set, ns, nn, l, have_l);
  if (nsame < ns) fputs("<p class=\"note\">Sets with another slice count are not plotted.</p>\n", h);
  slices_table(h, set, ns, nn, l, have_l);
  gs_free(set);
}
