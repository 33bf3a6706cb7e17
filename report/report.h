/*
 * report.h - a self-contained offline HTML design report for any run folder
 * (optimise, sweep, envelope, robust, or a `simulate --out` folder).
 *
 * report_write(dir) looks at the files present in dir and writes
 * dir/report.html with the sections that apply:
 *   design          config.json (the resolved config every study saves; else
 *                   the newest config_json in store.sqlite's runs table;
 *                   best.json's design replaces the config's where present):
 *                   n, H, H', alpha, beam radius R, span phi; an SVG drawing
 *                   of the GES cross-section (ring, sleeve, n beams as arcs,
 *                   grooves; radial dimensions of the groove band
 *                   exaggerated); support stiffness, static deflection,
 *                   quasi-static beam stress and constraint margins
 *                   (ges_static_load / con_evaluate at the largest envelope
 *                   load, constraints.h);
 *   optimisation    best.json (objective, per-point level vs the rigid
 *                   support as a bar chart), history.csv (objective vs
 *                   evaluation with the best-so-far line; infeasible,
 *                   penalised designs left out of the plot and counted);
 *   sweep           sweep.csv: level vs the last varied key, one curve per
 *                   support and combination of the other keys; table;
 *   envelope        envelope.csv: heat maps of the rigid and GES levels and
 *                   of the difference L_GES - L_rigid over load x speed, bar
 *                   chart per point, table;
 *   robustness      robust.csv, robust_stats.csv, robust.json (histogram of
 *                   the objective with the nominal marked, statistics, the
 *                   sampling settings), sensitivity.csv (ranking, bar
 *                   chart);
 *   simulation      summary.json and spectrum.csv in dir, dir/rigid,
 *                   dir/ges (spectrum with the k f_vc harmonics marked);
 *   slice loads     inner-race slice loads q_k of the most loaded roller
 *                   along the roller, slice k at x_k = -l/2 + (k + 1/2) l/N_s
 *                   (MODEL.md section 4): from the summary.json files above
 *                   (slice_loads_N, max_roller_tilt_deg, max_roller_skew_deg
 *                   of the dynamic run), else, with a config, the
 *                   quasi-static equilibrium (qs_solve, solve/qs.h) of the
 *                   design on the GES and on the rigid support at the
 *                   operating point (the evaluation store and best.json keep
 *                   no slice loads).
 *                   Table: N_s, mean, largest and end slice loads, the
 *                   edge-to-mean ratio max(q_0, q_{N_s-1}) / mean, max tilt
 *                   and skew; the model dof and misalignment of the config;
 *                   chart figures/slices.* (one row per slice: x_mm, x/l,
 *                   one q column per set) with the mean lines; every slice
 *                   in a table;
 *   reproducibility config JSON, GESOPT_VERSION, model hash, solver and
 *                   steady-state settings, FNV-1a 64 of every store*.sqlite
 *                   (offset basis 14695981039346656037, prime
 *                   1099511628211, over the file's bytes in order; printed
 *                   as 16 hex digits).
 *
 * Figures.  For each figure NAME, dir/figures/NAME.dat (data) and NAME.gp
 * (gnuplot script) are written, gnuplot is run on the script in
 * dir/figures (posix_spawn; its output goes to NAME.log), which writes
 * NAME.svg (terminal svg) and NAME.png (pngcairo, only when gnuplot has that
 * terminal); the SVG is inlined into the HTML.  The gnuplot program is
 * $GESOPT_GNUPLOT when set ("none" turns figures off), else `gnuplot` on
 * PATH.  Without it the report still has every table, the design drawing
 * (generated here, not by gnuplot) and a visible warning.
 *
 * The HTML references nothing outside itself (no http(s) URLs, no external
 * CSS or scripts); a print stylesheet (@media print) keeps tables and
 * figures from breaking across pages.  Nothing is printed.
 */
#ifndef GS_REPORT_H
#define GS_REPORT_H

#include "base/err.h"

#include "base/version.h"

/* Write dir/report.html (and dir/figures/).  GS_EIO when dir cannot be read
 * or the report cannot be written; GS_EINPUT when dir holds none of the
 * files above; GS_ENOMEM when an allocation failed (no report is written:
 * an earlier report.html stays whole).  Missing or unreadable optional
 * files become notes in the report, not errors. */
gs_status report_write(const char *dir, gs_error *err);

/* FNV-1a 64 of a file's bytes (see top).  GS_EIO when it cannot be read. */
gs_status report_file_hash(const char *path, unsigned long long *hash, gs_error *err);

#endif
