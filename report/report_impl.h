/*
 * report_impl.h - what the files of the HTML report share; private to
 * report/ (the public contract, sections and figure pipeline: report.h).
 *
 *   report.c             report_write: the context, the section registry
 *                        (rp_sections: id, label, has-data test, writer)
 *   summary.c            the summary section (summary.h)
 *   summary_first.c      its first screen after the headline: whose
 *                        verdict, the spread over the forms and its hinges,
 *                        the candidates and ties, the constraints under
 *                        every form, every form at every envelope point
 *   csv.c                the small CSV reader (whole file, quoted cells)
 *   html.c               HTML escaping, table rows, files of the run folder
 *   gnuplot.c            figures: .dat + .gp files, gnuplot run, SVG inlined
 *   section_design.c     design, GES cross-section drawing, stiffness, margins
 *   section_optimise.c   best.json and history.csv
 *   section_sweep.c      sweep.csv
 *   section_envelope.c   envelope.csv heat maps
 *   section_robust.c     robust*.csv, robust.json, sensitivity.csv
 *   section_simulation.c summary.json and spectrum.csv
 *   section_slices.c     slice loads along the roller
 *   section_rotor.c      rotor critical speeds, Campbell diagram (rotor configs)
 *   section_repro.c      reproducibility: config, versions, store hashes
 *
 * Invariant: nothing here fails the report for a missing or unreadable
 * optional file (it becomes a note in the HTML); only a failed allocation
 * does, through rp_ctx.oom, so that no partial report replaces a whole one.
 *
 * Prefix rp_: the report's internal helpers over the files of report/
 * (html.c, csv.c, gnuplot.c, the section_*.c files); report_ is the
 * public contract (report.h).
 */
#ifndef GS_REPORT_IMPL_H
#define GS_REPORT_IMPL_H

#include "report/report.h"
#include "io/fileio.h"
#include "physics/params.h"

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

#define RP_MAX_TABLE_ROWS 400   /* rows of a CSV shown in the HTML          */
#define RP_MAX_CURVES 24        /* curves of one sweep figure               */
#define RP_PATH 4096

typedef struct csv_table {
  int ncols;
  int nrows;          /* data rows (the header is not counted)             */
  char **cell;        /* (nrows + 1) x ncols, row 0 = header               */
} csv_table;

/* One report being written. */
typedef struct rp_ctx {
  const char *dir;
  char figdir[RP_PATH];
  FILE *h;                 /* report.html being written                     */
  int gnuplot;             /* 1: figures are drawn                          */
  char gnuplot_prog[RP_PATH];
  char gnuplot_note[512];  /* why there are no figures                       */
  int nfig;                /* figures drawn                                  */
  int nfig_failed;
  int have_params;
  gs_params p;             /* config.json (+ best.json design)              */
  char config_note[1024];
  char *config_text;       /* the config JSON as read (owned), or NULL      */
  char config_source[64];  /* "config.json" or "store.sqlite (runs table)"  */
  fileio_atomic *fig_a[4];    /* figure files being written (atomic)           */
  int oom;                 /* 1: an allocation failed: the report is refused */
  const json_t *best;      /* best.json, or NULL                            */
  const json_t *cfg_json;  /* the config as JSON, or NULL                   */
} rp_ctx;

/* The report's sections, in report order: the navigation and the page
 * both come from this one table (report.c), so they cannot drift.  The
 * table writes <section id="ID"><h2>HEADING</h2> ... </section> around a
 * section's writer, and only when its has_data test holds. */
typedef struct rp_section {
  const char *id;       /* the anchor                                     */
  const char *label;    /* the navigation's link text                     */
  const char *heading;  /* the section's <h2>                             */
  int (*has_data)(const rp_ctx *c);
  void (*write)(rp_ctx *c);
} rp_section;

/* The table and its length. */
const rp_section *rp_sections(size_t *count);
/* The design section's resonances against k f_vc (section_harmonics.c). */
void rp_design_harmonics(rp_ctx *c);

/* --- summary_first.c ---------------------------------------------------- */

/* "ring_flexure / ges_coupling" of a form row (best.json form_spread[],
 * forms.json forms[]). */
void rp_form_name(const json_t *row, char *buf, size_t len);
/* The failing constraints of a best.json-style "constraints" object, each
 * as "name value unit > limit unit" (the words of con_fail_words,
 * optim/constraints.h), joined by "; " into buf; their count. */
int rp_constraint_fails(const json_t *cons, char *buf, size_t len);
/* Whose verdict (the default form, why it is the one to read), the spread
 * of D over the forms and what the verdict hinges on (best.json). */
void rp_summary_reading(FILE *h, const json_t *best);
/* The confirmed candidates and the ties within the scatter ("not
 * resolved"). */
void rp_summary_ties(FILE *h, const json_t *best);
/* The constraints under every form of a form array (best.json form_spread
 * or forms.json forms) in one sentence: 0 when the rows carry no
 * constraints, else 1 + the number of other forms under which one fails. */
int rp_summary_form_constraints(FILE *h, const json_t *forms);
/* Every form at every envelope point and its envelope aggregate. */
void rp_summary_form_points(FILE *h, const json_t *best);

/* What a sweep.csv swept, for n rows on the GES: "3 values of
 * ges.damping_ratio", "6 combinations of ges.arc_count x
 * operating.radial_load_N" (the columns between "point" and "support"),
 * into buf (section_sweep.c). */
void rp_sweep_what(const csv_table *t, int n, char *buf, size_t len);

/* --- csv.c -------------------------------------------------------------- */

/* The whole file, NUL-terminated (the caller gs_frees it), or NULL: *oom
 * is set to 1 when that is for want of memory, else left alone. */
char *rp_read_file(const char *path, size_t *len, int *oom);
/* The table in PATH, or NULL (missing, empty or unreadable); *oom is set
 * to 1 when it is NULL for want of memory.  rp_csv_destroy(NULL) is a no-op. */
csv_table *rp_csv_load(const char *path, int *oom);
void rp_csv_destroy(csv_table *t);
/* Cell text (row -1 = header, data rows from 0; "" outside the table),
 * column index of a header name (-1: none), cell as a number (NaN when
 * not one). */
const char *rp_csv_at(const csv_table *t, int row, int col);
int rp_csv_col(const csv_table *t, const char *name);
double rp_csv_val(const csv_table *t, int row, int col);

/* --- html.c ------------------------------------------------------------- */

/* snprintf for paths: truncation is possible only for absurdly long folder
 * names and then gives a path that does not exist (reported as missing). */
void rp_pj(char *out, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* s with &, <, >, " escaped. */
void rp_esc(FILE *h, const char *s);
/* <td> of v in fmt (an en dash when not finite); a key / value / unit row. */
void rp_num_cell(FILE *h, double v, const char *fmt);
void rp_kv_row(FILE *h, const char *k, const char *unit, double v, const char *fmt);
/* 1 when DIR/NAME is a regular file. */
int rp_file_exists(const char *dir, const char *name);
/* DIR/NAME as a table (NULL when absent; sets c->oom for want of memory). */
csv_table *rp_load_in(rp_ctx *c, const char *dir, const char *name);
/* DIR/NAME as JSON (new reference), or NULL. */
json_t *rp_json_in(const char *dir, const char *name);
/* The number o[key], or NaN. */
double rp_jget(const json_t *o, const char *key);
/* o's string at key, else none (o may be NULL). */
const char *rp_jstr(const json_t *o, const char *key, const char *none);
/* A CSV as an HTML table (at most RP_MAX_TABLE_ROWS rows). */
void rp_csv_html(FILE *h, const csv_table *t, const char *name);

/* --- gnuplot.c ---------------------------------------------------------- */

/* Find the gnuplot program (GESOPT_GNUPLOT or PATH) into c. */
void rp_gnuplot_init(rp_ctx *c);
/* Figure data and scripts are written atomically (src/io/fileio.h) like every
 * output: rp_fig_open starts one, rp_fig_close commits it (0 ok, -1 when it
 * could not be written: the earlier file stays whole and the figure counts
 * as failed). */
FILE *rp_fig_open(rp_ctx *c, const char *name, const char *ext);
int rp_fig_close(rp_ctx *c, FILE *f);
/* Script preamble; the body follows; rp_fig_finish closes the script, runs
 * gnuplot and inlines the SVG. */
FILE *rp_fig_script(rp_ctx *c, const char *name, int width, int height);
void rp_fig_finish(rp_ctx *c, FILE *g, const char *name, const char *caption);
/* The visible note that stands in for a figure without gnuplot. */
void rp_no_figures_note(rp_ctx *c, const char *what);
/* gnuplot string literal (single quotes doubled). */
void rp_gq(FILE *g, const char *s);
/* Clustered bars of a[] (and b[] when not NULL) over n labelled points. */
void rp_bar_chart(rp_ctx *c, const char *name, const char *caption, int n, char labels[][48],
                  const double *a, const double *b, const char *ta, const char *tb,
                  const char *ylabel);

/* --- the sections (section_*.c), in report order ------------------------ */

void rp_section_summary(rp_ctx *c);   /* summary.c */
void rp_section_design(rp_ctx *c);
void rp_section_optimise(rp_ctx *c);
void rp_section_sweep(rp_ctx *c);
void rp_section_envelope(rp_ctx *c);
void rp_section_robust(rp_ctx *c);
void rp_section_calibration(rp_ctx *c); /* section_calibration.c */
void rp_section_simulation(rp_ctx *c);
void rp_section_slices(rp_ctx *c);
void rp_section_rotor(rp_ctx *c);
void rp_section_repro(rp_ctx *c);

#endif
