/*
 * section_sweep.c - the sweep section: level against the last varied key
 * of sweep.csv, one curve per support and combination of the other keys.
 */
#include "report/report_impl.h"
#include "base/alloc.h"
#include "io/config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Sweep                                                                    */
/* ------------------------------------------------------------------------ */

typedef char rp_curve_key[256]; /* a curve's name: support, other axes */

/* The curve of each row into curve[r]: distinct (support, other axes)
 * combinations, in the order met; at most RP_MAX_CURVES (*too_many set,
 * the rows of the others get -1).  Returns the number of curves. */
static int sweep_curves(const csv_table *t, int cs, int naxes, rp_curve_key *keys, int *curve, int *too_many)
{
  int ncurve = 0;
  for (int r = 0; r < t->nrows; r++) {
    char k[256];
    int len = snprintf(k, sizeof k, "%s", rp_csv_at(t, r, cs));
    for (int a = 1; a < naxes && len < (int)sizeof k; a++)
      len += snprintf(k + len, sizeof k - (size_t)len, ", %s=%s", rp_csv_at(t, -1, a), rp_csv_at(t, r, a));
    int f = -1;
    for (int i = 0; i < ncurve; i++)
      if (strcmp(keys[i], k) == 0) f = i;
    if (f < 0) {
      if (ncurve == RP_MAX_CURVES) {
        *too_many = 1;
        curve[r] = -1;
        continue;
      }
      snprintf(keys[ncurve], sizeof keys[ncurve], "%s", k);
      f = ncurve++;
    }
    curve[r] = f;
  }
  return ncurve;
}

/* Rigid curves that repeat the first rigid curve (the other keys are
 * design variables, which the rigid support ignores) are merged: their key
 * is emptied (written to the data file, not plotted) and the first is
 * named "rigid". */
static void sweep_merge_rigid(const csv_table *t, int cl, rp_curve_key *keys, int ncurve, const int *curve)
{
  int first_rigid = -1;
  for (int i = 0; i < ncurve; i++) {
    if (strncmp(keys[i], "rigid", 5) != 0) continue;
    if (first_rigid < 0) {
      first_rigid = i;
      continue;
    }
    int same = 1, ra = 0, rb = 0;
    while (same) {
      while (ra < t->nrows && curve[ra] != first_rigid) ra++;
      while (rb < t->nrows && curve[rb] != i) rb++;
      if (ra >= t->nrows || rb >= t->nrows) {
        same = ra >= t->nrows && rb >= t->nrows;
        break;
      }
      double ya = rp_csv_val(t, ra, cl), yb = rp_csv_val(t, rb, cl);
      if (!(ya == yb || (!isfinite(ya) && !isfinite(yb)))) same = 0;
      ra++;
      rb++;
    }
    if (same) {
      keys[i][0] = '\0';
      snprintf(keys[first_rigid], sizeof keys[first_rigid], "rigid");
    }
  }
}

/* "radial beam thickness H (design variable) (mm) [ges.beam_thickness_mm]":
 * the key's meaning and unit from the config schema, the key itself last. */
static void sweep_axis_label(const char *key, char *buf, size_t len)
{
  const char *unit = "", *help = cfg_key_help(key, &unit);
  if (help && *unit) snprintf(buf, len, "%s (%s) [%s]", help, unit, key);
  else if (help) snprintf(buf, len, "%s [%s]", help, key);
  else snprintf(buf, len, "%s", key);
}

/* Each swept design against the rigid support at its point, with its
 * constraints: sweep.csv's GES rows (difference_dB, verdict of
 * optim/verdict.h, feasible, smallest margin of con_describe). */
static void sweep_compare_table(FILE *h, const csv_table *t, int naxes)
{
  int cs = rp_csv_col(t, "support"), cl = rp_csv_col(t, "level_dB"), cd = rp_csv_col(t, "difference_dB"),
      cv = rp_csv_col(t, "verdict"), cf = rp_csv_col(t, "feasible"), cm = rp_csv_col(t, "min_margin_percent"),
      cc = rp_csv_col(t, "min_margin_constraint"), cp = rp_csv_col(t, "point");
  if (cs < 0 || cl < 0 || cd < 0) return;
  int nges = 0, nq = 0, nl = 0, nfail = 0;
  for (int r = 0; r < t->nrows; r++) {
    if (strcmp(rp_csv_at(t, r, cs), "ges") != 0) continue;
    nges++;
    const char *w = rp_csv_at(t, r, cv);
    nq += strncmp(w, "quieter", 7) == 0;
    nl += strncmp(w, "louder", 6) == 0;
    nfail += cf >= 0 && strcmp(rp_csv_at(t, r, cf), "0") == 0;
  }
  if (!nges) return;
  char what[400];
  rp_sweep_what(t, nges, what, sizeof what);
  fputs("<h3>Against the rigid support</h3>\n<p>", h);
  rp_esc(h, what);
  fprintf(h, ": %d quieter than the rigid "
             "support at their point, %d louder, %d within the scatter or not comparable; %d "
             "fail a constraint (optim/constraints.h, at the largest envelope load of each "
             "design's config).</p>\n<table class=\"data compact\"><tr><th>point</th>", nq, nl,
          nges - nq - nl, nfail);
  for (int a = 0; a < naxes; a++) {
    fputs("<th>", h);
    rp_esc(h, rp_csv_at(t, -1, 1 + a));
    fputs("</th>", h);
  }
  fputs("<th>rigid (" "dB re 9.81e-3 m/s&sup2;" ")</th><th>GES (dB re 9.81e-3 m/s&sup2;)</th>"
        "<th>D = GES &minus; rigid (dB)</th><th>verdict</th><th>constraints</th>"
        "<th>least margin (% of limit)</th></tr>\n", h);
  for (int r = 0; r < t->nrows; r++) {
    if (strcmp(rp_csv_at(t, r, cs), "ges") != 0) continue;
    double rig = (double)NAN;
    for (int q = 0; q < t->nrows; q++)
      if (strcmp(rp_csv_at(t, q, cs), "rigid") == 0 && strcmp(rp_csv_at(t, q, cp), rp_csv_at(t, r, cp)) == 0)
        rig = rp_csv_val(t, q, cl);
    fputs("<tr>", h);
    fputs("<td>", h);
    rp_esc(h, rp_csv_at(t, r, cp));
    fputs("</td>", h);
    for (int a = 0; a < naxes; a++) {
      fputs("<td>", h);
      rp_esc(h, rp_csv_at(t, r, 1 + a));
      fputs("</td>", h);
    }
    rp_num_cell(h, rig, "%.2f");
    rp_num_cell(h, rp_csv_val(t, r, cl), "%.2f");
    rp_num_cell(h, rp_csv_val(t, r, cd), "%+.2f");
    fputs("<td>", h);
    rp_esc(h, rp_csv_at(t, r, cv));
    const char *fe = rp_csv_at(t, r, cf);
    fprintf(h, "</td><td class=\"%s\">%s</td><td>", *fe == '0' ? "fail" : "pass",
            *fe == '0' ? "FAIL" : *fe == '1' ? "pass" : "&ndash;");
    rp_esc(h, rp_csv_at(t, r, cc));
    double m = rp_csv_val(t, r, cm);
    if (isfinite(m)) fprintf(h, " %+.2f", m);
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* The figure: level against the last varied key, one curve per support and
 * combination of the other keys. */
static void sweep_figure(rp_ctx *c, const csv_table *t, int cs, int cl, int naxes)
{
  int xcol = naxes; /* last axis */
  rp_curve_key keys[RP_MAX_CURVES];
  int ncurve = 0, too_many = 0, numeric = 1;
  for (int r = 0; r < t->nrows; r++)
    if (!isfinite(rp_csv_val(t, r, xcol))) numeric = 0;
  int *curve = gs_malloc((size_t)(t->nrows > 0 ? t->nrows : 1) * sizeof *curve);
  if (!curve) {
    c->oom = 1;
    return;
  }
  ncurve = sweep_curves(t, cs, naxes, keys, curve, &too_many);
  sweep_merge_rigid(t, cl, keys, ncurve, curve);
  FILE *d = rp_fig_open(c, "sweep", "dat");
  if (d) {
    for (int i = 0; i < ncurve; i++) {
      fprintf(d, "# curve %d: %s\n", i, keys[i]);
      int k = 0;
      for (int r = 0; r < t->nrows; r++) {
        if (curve[r] != i) continue;
        double y = rp_csv_val(t, r, cl);
        fprintf(d, "%.10g %.10g\n", numeric ? rp_csv_val(t, r, xcol) : (double)k, isfinite(y) ? y : (double)NAN);
        k++;
      }
      fputs("\n\n", d);
    }
    rp_fig_close(c, d);
    FILE *g = rp_fig_script(c, "sweep", 800, 440);
    if (g) {
      char xl[512];
      sweep_axis_label(rp_csv_at(t, -1, xcol), xl, sizeof xl);
      fputs("set xlabel ", g);
      rp_gq(g, xl);
      fputs("\nset ylabel 'inner ring acceleration level (dB)'\nplot ", g);
      int np = 0;
      for (int i = 0; i < ncurve; i++) {
        if (!keys[i][0]) continue;
        fprintf(g, "%s'sweep.dat' index %d using 1:2 with linespoints pt 7 ps 0.7 %s title ",
                np++ ? ", " : "", i, strncmp(keys[i], "rigid", 5) == 0 ? "dt 2 lw 2 lc rgb 'black'" : "dt 1");
        rp_gq(g, keys[i]);
      }
      fputc('\n', g);
      char cap[768];
      snprintf(cap, sizeof cap, "Level against %s%s%s", xl,
               numeric ? "" : " (point order: non-numeric values)",
               too_many ? " (only the first 24 curves)" : "");
      rp_fig_finish(c, g, "sweep", cap);
    }
  }
  gs_free(curve);
}

void rp_section_sweep(rp_ctx *c)
{
  csv_table *t = rp_load_in(c, c->dir, "sweep.csv");
  if (!t) return;
  FILE *h = c->h;
  int cs = rp_csv_col(t, "support"), cl = rp_csv_col(t, "level_dB"), cv = rp_csv_col(t, "valid"),
      cst = rp_csv_col(t, "steady");
  int naxes = cs - 1; /* columns 1..cs-1 are the varied keys */
  int valid = 0, steady = 0;
  for (int r = 0; r < t->nrows; r++) {
    valid += rp_csv_val(t, r, cv) != 0.0;
    steady += rp_csv_val(t, r, cst) != 0.0;
  }
  fprintf(h, "<p>%d rows (grid points x supports), %d valid, %d steady. Varied: ", t->nrows, valid, steady);
  for (int a = 0; a < naxes; a++) {
    fputs(a ? ", <code>" : "<code>", h);
    rp_esc(h, rp_csv_at(t, -1, 1 + a));
    fputs("</code>", h);
  }
  fputs(".</p>\n", h);
  if (naxes >= 1 && cl >= 0 && cs >= 0) {
    if (!c->gnuplot) rp_no_figures_note(c, "sweep");
    else sweep_figure(c, t, cs, cl, naxes);
  }
  sweep_compare_table(h, t, naxes);
  rp_csv_html(h, t, "sweep.csv");
  rp_csv_destroy(t);
}

void rp_sweep_what(const csv_table *t, int n, char *buf, size_t len)
{
  const int cp = rp_csv_col(t, "point"), cs = rp_csv_col(t, "support");
  size_t at = 0;
  int keys = 0;
  if (len) buf[0] = '\0';
  for (int c = cp + 1; cp >= 0 && c < cs; c++) {
    int k = snprintf(buf + at, len > at ? len - at : 0, "%s%s", keys ? " x " : "", rp_csv_at(t, -1, c));
    if (k > 0) at = at + (size_t)k < len ? at + (size_t)k : (len ? len - 1 : 0);
    keys++;
  }
  char names[300];
  snprintf(names, sizeof names, "%s", keys ? buf : "the swept key");
  snprintf(buf, len, "%d %s of %s", n, keys > 1 ? (n == 1 ? "combination" : "combinations")
                                                : (n == 1 ? "value" : "values"), names);
}
