/*
 * section_envelope.c - the envelope section: heat maps of the rigid and
 * GES levels and of the difference L_GES - L_rigid over load x speed, bars
 * per point.
 */
#include "report/report_impl.h"
#include "base/alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Envelope                                                                 */
/* ------------------------------------------------------------------------ */

static int index_of(const double *v, int n, double x)
{
  for (int i = 0; i < n; i++)
    if (v[i] == x) return i;
  return -1;
}

/* cb_lo, cb_hi: the colour scale (NaN: the map's own), so that maps of the
 * same quantity share one */
static void heat_map(rp_ctx *c, const char *name, const char *caption, const csv_table *t, int col,
                     const double *loads, int nl, const double *speeds, int ns, const char *palette,
                     double cb_lo, double cb_hi)
{
  FILE *d = rp_fig_open(c, name, "dat");
  if (!d) return;
  fputs("# speed_index load_index value\n", d);
  int cl = rp_csv_col(t, "radial_load_N"), cs = rp_csv_col(t, "speed_rpm");
  for (int r = 0; r < t->nrows; r++) {
    int il = index_of(loads, nl, rp_csv_val(t, r, cl)), is = index_of(speeds, ns, rp_csv_val(t, r, cs));
    double v = rp_csv_val(t, r, col);
    fprintf(d, "%d %d %.10g\n", is, il, isfinite(v) ? v : (double)NAN);
  }
  rp_fig_close(c, d);
  FILE *g = rp_fig_script(c, name, 640, 440);
  if (!g) return;
  fputs("set xlabel 'inner ring speed (r/min)'\nset ylabel 'radial load (N)'\nset xtics (", g);
  for (int i = 0; i < ns; i++) fprintf(g, "%s'%.0f' %d", i ? ", " : "", speeds[i], i);
  fputs(")\nset ytics (", g);
  for (int i = 0; i < nl; i++) fprintf(g, "%s'%.0f' %d", i ? ", " : "", loads[i], i);
  fputs(")\n", g);
  if (isfinite(cb_lo) && isfinite(cb_hi) && cb_hi > cb_lo) fprintf(g, "set cbrange [%.10g:%.10g]\n", cb_lo, cb_hi);
  /* values on white boxes: readable on the darkest cells */
  fprintf(g, "set xrange [-0.5:%g]\nset yrange [-0.5:%g]\nset grid noxtics noytics\n"
             "set palette %s\nset cblabel 'dB'\nunset key\nset style fill solid 1.0 noborder\n"
             "set style textbox opaque fillcolor rgb 'white' noborder\n"
             "plot '%s.dat' using 1:2:(0.5):(0.5):3 with boxxyerror lc palette, "
             "'' using 1:2:(($3 == $3) ? sprintf('%%.1f', $3) : 'failed') with labels boxed font ',10'\n",
          ns - 0.5, nl - 0.5, palette, name);
  rp_fig_finish(c, g, name, caption);
}

void rp_section_envelope(rp_ctx *c)
{
  csv_table *t = rp_load_in(c, c->dir, "envelope.csv");
  if (!t) return;
  FILE *h = c->h;
  int cl = rp_csv_col(t, "radial_load_N"), cs = rp_csv_col(t, "speed_rpm"), cr = rp_csv_col(t, "rigid_level_dB"),
      cg = rp_csv_col(t, "ges_level_dB"), cd = rp_csv_col(t, "difference_dB");
  double loads[GS_MAX_ENVELOPE], speeds[GS_MAX_ENVELOPE];
  int nl = 0, ns = 0;
  double sum = 0.0;
  int nred = 0;
  for (int r = 0; r < t->nrows && cl >= 0 && cs >= 0; r++) {
    double L = rp_csv_val(t, r, cl), S = rp_csv_val(t, r, cs);
    if (index_of(loads, nl, L) < 0 && nl < GS_MAX_ENVELOPE) loads[nl++] = L;
    if (index_of(speeds, ns, S) < 0 && ns < GS_MAX_ENVELOPE) speeds[ns++] = S;
    double dv = rp_csv_val(t, r, cd);
    if (isfinite(dv)) {
      sum += dv;
      nred++;
    }
  }
  fprintf(h, "<p>%d loads x %d speeds; mean difference D = L<sub>GES</sub> &minus; L<sub>rigid</sub> "
             "over the %d points where both are steady: ", nl, ns, nred);
  if (nred) fprintf(h, "%+.2f dB (negative: the GES is quieter).</p>\n", sum / nred);
  else fputs("&ndash;.</p>\n", h);
  /* the points where the design rests on its travel stop (envelope.csv's
   * travel_stop_contact; simulate warns of the same): the stop, not the
   * beams, carries the load there, whatever the maps show */
  const int ct = rp_csv_col(t, "travel_stop_contact");
  int nstop = 0;
  for (int r = 0; r < t->nrows && ct >= 0 && cl >= 0 && cs >= 0; r++) {
    if (!(rp_csv_val(t, r, ct) > 0.5)) continue;
    if (nstop++ == 0)
      fputs("<p class=\"verdict note\"><b>Travel-stop contact</b> (the groove closes: the stop, "
            "not the beams, carries the load) at", h);
    fprintf(h, "%s %.6g N, %.6g r/min", nstop > 1 ? ";" : "", rp_csv_val(t, r, cl), rp_csv_val(t, r, cs));
  }
  if (nstop) fputs(".</p>\n", h);
  if (cl >= 0 && cs >= 0 && cr >= 0 && cg >= 0 && cd >= 0) {
    if (!c->gnuplot) {
      rp_no_figures_note(c, "envelope maps");
    } else {
      fputs("<div class=\"row\">\n", h);
      /* one colour scale for the two level maps */
      double lo = INFINITY, hi = -INFINITY;
      for (int r = 0; r < t->nrows; r++)
        for (int k = 0; k < 2; k++) {
          double v = rp_csv_val(t, r, k ? cg : cr);
          if (isfinite(v)) {
            lo = fmin(lo, v);
            hi = fmax(hi, v);
          }
        }
      heat_map(c, "env_rigid", "Level on the rigid support (dB re 9.81e-3 m/s²; same colour scale as the GES map)",
               t, cr, loads, nl, speeds, ns, "rgbformulae 22,13,-31", lo, hi);
      heat_map(c, "env_ges", "Level on the GES (dB re 9.81e-3 m/s²)", t, cg, loads, nl, speeds, ns,
               "rgbformulae 22,13,-31", lo, hi);
      heat_map(c, "env_difference", "Difference L_GES - L_rigid (dB; negative: the GES is quieter)", t, cd,
               loads, nl, speeds, ns, "rgbformulae 7,5,15", (double)NAN, (double)NAN);
      fputs("</div>\n", h);
      if (t->nrows <= 64) {
        char (*lab)[48] = gs_calloc((size_t)t->nrows, sizeof *lab);
        double *a = gs_calloc((size_t)t->nrows, sizeof *a), *b = gs_calloc((size_t)t->nrows, sizeof *b);
        if (!lab || !a || !b) c->oom = 1;
        if (lab && a && b) {
          for (int r = 0; r < t->nrows; r++) {
            snprintf(lab[r], sizeof lab[r], "%.0f N %.0f r/min", rp_csv_val(t, r, cl), rp_csv_val(t, r, cs));
            a[r] = rp_csv_val(t, r, cr);
            b[r] = rp_csv_val(t, r, cg);
          }
          rp_bar_chart(c, "env_bars", "Level per envelope point: rigid support against the GES", t->nrows,
                    lab, a, b, "rigid", "GES", "level (dB re 9.81e-3 m/s^2)");
        }
        gs_free(lab);
        gs_free(a);
        gs_free(b);
      }
    }
  }
  rp_csv_html(h, t, "envelope.csv");
  rp_csv_destroy(t);
}
