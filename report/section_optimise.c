/*
 * section_optimise.c - the optimisation section: best.json (objective,
 * per-point level against the rigid support) and history.csv (objective
 * against evaluation with the best-so-far line).
 */
#include "report/report_impl.h"
#include "base/alloc.h"
#include "base/util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* best.json's objective, counts, strategy and verdicts as a key-value
 * table. */
static void optimise_summary(FILE *h, const json_t *best)
{
  fputs("<table class=\"kv\">\n", h);
  rp_kv_row(h, "objective", "dB", rp_jget(best, "objective_dB"), "%.4f");
  rp_kv_row(h, "designs evaluated", "", rp_jget(best, "evaluations"), "%.0f");
  rp_kv_row(h, "simulations run", "", rp_jget(best, "simulations_run"), "%.0f");
  rp_kv_row(h, "served from the store", "", rp_jget(best, "served_from_store"), "%.0f");
  const char *strs[] = {"objective", "algorithm", "strategy", "status", "stop_reason"};
  for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++) {
    const json_t *v = json_object_get(best, strs[i]);
    if (!json_is_string(v)) continue;
    fputs("<tr><th>", h);
    rp_esc(h, strs[i]);
    fputs("</th><td colspan=\"2\">", h);
    rp_esc(h, json_string_value(v));
    fputs("</td></tr>\n", h);
  }
  /* the staged strategy's verdict (optim/stage.h, optim/verdict.h) */
  const char *vrows[][3] = {{"verdict", "words", "against the rigid support"},
                            {"verdict", "against_seed", "against the seed's design"},
                            {"seed_reference", "words", "seed's design (n 24, H 0.4, H' 1.2, alpha 2.5)"},
                            {"coverage", NULL, "explored"}};
  for (size_t i = 0; i < sizeof vrows / sizeof vrows[0]; i++) {
    const json_t *v = json_object_get(best, vrows[i][0]);
    if (vrows[i][1]) v = json_object_get(v, vrows[i][1]);
    if (!json_is_string(v)) continue;
    fputs("<tr><th>", h);
    rp_esc(h, vrows[i][2]);
    fputs("</th><td colspan=\"2\">", h);
    rp_esc(h, json_string_value(v));
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* best.json's level per envelope point on both supports: a table and a bar
 * chart. */
static void optimise_points(rp_ctx *c, const json_t *best)
{
  FILE *h = c->h;
  const json_t *pts = json_object_get(best, "points");
  size_t np = json_array_size(pts);
  if (np > 0 && np <= GS_MAX_ENVELOPE) {
    char (*lab)[48] = gs_calloc(np, sizeof *lab);
    double *lg = gs_calloc(np, sizeof *lg), *lr = gs_calloc(np, sizeof *lr);
    if (!lab || !lg || !lr) c->oom = 1;
    if (lab && lg && lr) {
      fputs("<h3>Level per envelope point</h3>\n<table class=\"data\"><tr><th>load (N)</th>"
            "<th>speed (r/min)</th><th>weight</th><th>GES (dB)</th><th>rigid (dB)</th>"
            "<th>D = GES &minus; rigid (dB)</th></tr>\n", h);
      for (size_t i = 0; i < np; i++) {
        const json_t *q = json_array_get(pts, i);
        double L = rp_jget(q, "radial_load_N"), S = rp_jget(q, "speed_rpm");
        lg[i] = rp_jget(q, "level_dB");
        lr[i] = rp_jget(q, "rigid_level_dB");
        snprintf(lab[i], sizeof lab[i], "%.0f N %.0f r/min", L, S);
        fputs("<tr>", h);
        rp_num_cell(h, L, "%.0f");
        rp_num_cell(h, S, "%.0f");
        rp_num_cell(h, rp_jget(q, "weight"), "%.3g");
        rp_num_cell(h, lg[i], "%.3f");
        rp_num_cell(h, lr[i], "%.3f");
        rp_num_cell(h, lg[i] - lr[i], "%+.3f");
        fputs("</tr>\n", h);
      }
      fputs("</table>\n", h);
      rp_bar_chart(c, "points", "Level per envelope point: rigid support against the GES", (int)np,
                lab, lr, lg, "rigid", "GES", "level (dB re 9.81e-3 m/s^2)");
    }
    gs_free(lab);
    gs_free(lg);
    gs_free(lr);
  }
}

/* history.csv: the objective against evaluation.  The best-so-far line
 * joins like with like: in a staged run (a stage column) only the
 * confirmed designs (stage confirm, the seed's reference row left out),
 * whose best is best.json's objective; the screening and search designs,
 * at a lower fidelity, are points of their own. */
static void optimise_history(rp_ctx *c, const csv_table *hist)
{
  FILE *h = c->h;
  int ci = rp_csv_col(hist, "index"), co = rp_csv_col(hist, "objective_dB"), cf = rp_csv_col(hist, "feasible"),
      cs = rp_csv_col(hist, "stage"), cr = rp_csv_col(hist, "role");
  fprintf(h, "<h3>Convergence</h3>\n<p>%d design%s in history.csv.%s</p>\n", hist->nrows,
          gs_plural(hist->nrows),
          cs >= 0 ? " The best-so-far line is over the confirmed designs only (one fidelity: "
                    "the confirmation's); screening and search designs are at lower fidelities "
                    "and are drawn as points, not joined to it." : "");
  if (ci >= 0 && co >= 0 && c->gnuplot) {
    FILE *d = rp_fig_open(c, "history", "dat");
    int shown = 0, left = 0;
    if (d) {
      double bestv = (double)INFINITY;
      /* one column per kind of design, each drawn with its own marker:
       * screening, search (both at the lower fidelity), confirmed, the
       * seed's reference (confirmed, not a candidate), then the best
       * confirmed so far */
      fputs("# index screening_dB search_dB confirmed_dB seed_reference_dB best_so_far_dB\n", d);
      for (int r = 0; r < hist->nrows; r++) {
        double v = rp_csv_val(hist, r, co);
        int feas = cf < 0 || rp_csv_val(hist, r, cf) != 0.0;
        if (!isfinite(v) || !feas) {
          left++;
          continue;
        }
        const char *stage = cs >= 0 ? rp_csv_at(hist, r, cs) : "confirm";
        const int seed = cr >= 0 && strcmp(rp_csv_at(hist, r, cr), "seed reference") == 0;
        const int kind = seed ? 3 : !strcmp(stage, "screen") ? 0 : !strcmp(stage, "search") ? 1 : 2;
        if (kind == 2 && v < bestv) bestv = v;
        fprintf(d, "%.10g", rp_csv_val(hist, r, ci));
        for (int k = 0; k < 4; k++) fprintf(d, " %.10g", k == kind ? v : (double)NAN);
        fprintf(d, " %.10g\n", isfinite(bestv) ? bestv : (double)NAN);
        shown++;
      }
      rp_fig_close(c, d);
    }
    if (left)
      fprintf(h, "<p class=\"note\">%d infeasible or failed design%s (penalised) %s not "
                 "plotted.</p>\n", left, gs_plural(left), left == 1 ? "is" : "are");
    /* full width, the legend below the plot, outside it */
    FILE *g = shown > 0 ? rp_fig_script(c, "history", 1060, 420) : NULL;
    if (g) {
      fputs("set xlabel 'evaluation'\nset ylabel 'objective (dB)'\nset datafile missing 'nan'\n"
            "set key outside below center horizontal\nset autoscale xfix\nset offsets graph 0.01, graph 0.02, 0, 0\n", g);
      if (cs >= 0)
        fputs("plot 'history.dat' using 1:2 with points pt 6 ps 0.8 lc rgb '#7f8c8d' title "
              "'screening (lower fidelity)', '' using 1:3 with points pt 8 ps 0.9 lc rgb '#d35400' "
              "title 'search (lower fidelity)', '' using 1:4 with points pt 5 ps 1.0 lc rgb "
              "'#2a6fb0' title 'confirmed', '' using 1:5 with points pt 13 ps 1.3 lc rgb '#111111' "
              "title \"seed's design (reference)\", '' using 1:6 with steps lw 2 lc rgb '#2a6fb0' "
              "title 'best confirmed so far'\n", g);
      else
        fputs("plot 'history.dat' using 1:4 with points pt 7 ps 0.6 lc rgb '#7f8c8d' title 'design', "
              "'' using 1:6 with steps lw 2 lc rgb '#2a6fb0' title 'best so far'\n", g);
      rp_fig_finish(c, g, "history", cs >= 0 ? "Objective against evaluation: screening (open "
                                               "circles) and search (triangles) at the lower "
                                               "fidelity, confirmed designs (squares), the seed's "
                                               "design as the reference (diamond); the line is "
                                               "the best confirmed design so far (confirmed "
                                               "against confirmed)"
                                             : "Objective against evaluation, with the best so far");
    }
  } else if (!c->gnuplot) {
    rp_no_figures_note(c, "convergence history");
  }
}

void rp_section_optimise(rp_ctx *c)
{
  const json_t *best = c->best;
  FILE *h = c->h;
  csv_table *hist = rp_load_in(c, c->dir, "history.csv");
  if (!best && !hist) return;
  if (best) {
    optimise_summary(h, best);
    optimise_points(c, best);
  }
  if (hist) {
    optimise_history(c, hist);
    rp_csv_html(h, hist, "history.csv");
    rp_csv_destroy(hist);
  }
}
