/*
 * report.c - the offline HTML design report of a run folder (report.h:
 * sections, figure pipeline, store hash): report_write reads the config
 * (config.json, else store.sqlite's runs table, with best.json's design),
 * writes the sections in order (section_*.c) and commits report.html
 * atomically.
 */
#include "report/report_impl.h"
#include "base/alloc.h"
#include "base/units.h"
#include "io/config.h"
#include "io/fileio.h"
#include "report/summary.h"

#include <sqlite3.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ------------------------------------------------------------------------ */
/* The report                                                               */
/* ------------------------------------------------------------------------ */

/* The newest config JSON recorded in DIR/store.sqlite (read-only), or NULL
 * (*oom set to 1 when that is for want of memory). */
static char *store_config(const char *dir, char *source, size_t size, int *oom)
{
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/store.sqlite", dir);
  if (access(path, R_OK) != 0) return NULL;
  sqlite3 *db = NULL;
  char *out = NULL;
  if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db, "SELECT config_json FROM runs WHERE config_json IS NOT NULL "
                               "ORDER BY id DESC LIMIT 1", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char *t = sqlite3_column_text(st, 0);
      if (t && !(out = fileio_strdup((const char *)t))) *oom = 1;
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  if (out) snprintf(source, size, "store.sqlite (runs table)");
  return out;
}

static const char css[] =
    "body{font-family:Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;color:#222;"
    "line-height:1.4;padding:0 1em}\n"
    "h1{font-size:1.6em;border-bottom:2px solid #2a6fb0;padding-bottom:.2em}\n"
    "h2{font-size:1.3em;color:#2a6fb0;margin-top:1.6em;border-bottom:1px solid #ccc}\n"
    "h3{font-size:1.05em;margin-bottom:.3em}\n"
    "table{border-collapse:collapse;margin:.5em 0;font-size:.85em}\n"
    "th,td{border:1px solid #ccc;padding:.15em .5em;text-align:left;vertical-align:top}\n"
    "th{background:#f2f5f8}td.n{text-align:right;font-variant-numeric:tabular-nums}\n"
    "th.sec{background:#dde6ef}\n"
    ".scroll{max-height:32em;overflow-y:auto;overflow-x:hidden}\n"
    /* tables wrap rather than scroll sideways: long cells break, rows stay
     * compact */
    "table.data{max-width:100%;font-size:.8em}"
    "table.data th,table.data td{overflow-wrap:break-word;padding:.1em .35em;line-height:1.25}"
    "table.compact th,table.compact td{padding:.05em .3em}\n"
    ".reading{border-left:5px solid #2a6fb0;padding:.2em .8em;margin:.6em 0;background:#f4f8fc}"
    ".reading p{margin:.3em 0}.caution{color:#8a4b00;font-size:.75em}\n"
    ".row{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}\n"
    "figure{margin:1em 0}figcaption{font-size:.85em;color:#555;max-width:760px}\n"
    "figure svg{max-width:100%;height:auto}\n"
    ".files{color:#999}.note{color:#555;font-size:.9em}\n"
    ".warn{background:#fff3cd;border:1px solid #e0c36a;padding:.4em .7em}\n"
    "pre.cfg{font-size:.75em;background:#f7f7f7;border:1px solid #ddd;padding:.5em;"
    "max-height:30em;overflow:auto}\n"
    "nav a{margin-right:1em}\n"
    ".verdict{border-left:5px solid #888;padding:.4em .8em;background:#f7f7f7}"
    ".verdict.pass{border-color:#2e8b57}.verdict.fail{border-color:#c0392b}"
    ".verdict.cautioned{border-color:#e0a000;background:#fffaf0}"
    ".verdict.headline{font-size:1.3em;border-left-width:8px;padding:.6em 1em}"
    ".verdict.headline .note{font-size:.7em}"
    "td.pass{color:#2e8b57}td.fail{color:#c0392b;font-weight:bold}\n"
    "@media print{body{max-width:none;margin:0;font-size:10pt}nav{display:none}"
    ".scroll,pre.cfg{max-height:none;overflow:visible}"
    "section{page-break-inside:auto}h2{page-break-after:avoid}"
    "figure,table.kv,tr{page-break-inside:avoid}.warn{border:1px solid #999}"
    "table{font-size:6.5pt;max-width:100%}th,td{padding:0 .15em}"
    "a{color:inherit;text-decoration:none}}\n";

/* The GES and the rigid run of one folder (simulate --out, optimise's
 * design run) are compared only when they are of one operating point and
 * one set of simulation inputs: their run_key.json (radial_load_N,
 * speed_rad_s, sim_hash) agree, or either has none (a folder written
 * before the key).  Else GS_EINPUT naming both. */
static gs_status check_pairing(const char *dir, gs_error *err)
{
  json_t *g = rp_json_in(dir, "ges/run_key.json");
  json_t *r = rp_json_in(dir, "rigid/run_key.json");
  gs_status st = GS_OK;
  if (g && r) {
    const double lg = json_number_value(json_object_get(g, "radial_load_N"));
    const double lr = json_number_value(json_object_get(r, "radial_load_N"));
    const double wg = json_number_value(json_object_get(g, "speed_rad_s"));
    const double wr = json_number_value(json_object_get(r, "speed_rad_s"));
    const char *hg = json_string_value(json_object_get(g, "sim_hash"));
    const char *hr = json_string_value(json_object_get(r, "sim_hash"));
    if (lg != lr || wg != wr || !hg || !hr || strcmp(hg, hr) != 0)
      st = gs_error_set(err, GS_EINPUT,
                        "report: %s/ges and %s/rigid are runs of different operating points or "
                        "inputs (GES: %.6g N, %.6g r/min, inputs %s; rigid: %.6g N, %.6g r/min, "
                        "inputs %s; their run_key.json): they are not compared - run gesopt "
                        "simulate --support both --out %s again",
                        dir, dir, lg, wg * 30.0 / 3.14159265358979323846, hg ? hg : "?", lr,
                        wr * 30.0 / 3.14159265358979323846, hr ? hr : "?", dir);
  }
  json_decref(g);
  json_decref(r);
  return st;
}

/* The type a best.json field must have: its JSON type, or any of two. */
typedef struct best_field {
  const char *key;
  json_type type, alt;  /* alt == type: one type only                 */
  int required;         /* 1: must be there (design: when found)      */
} best_field;

/* DIR/best.json into *best (NULL when there is none): a best.json that is
 * not JSON (a truncated or overwritten one), not an object, or whose
 * fields have the wrong types is refused (GS_EINPUT with the file, the
 * line and column or the field, and the reason), never read as "no
 * result": the report would then show the seed design as the run's. */
static gs_status load_best(const char *dir, json_t **best, gs_error *err)
{
  static const best_field fields[] = {
    {"found", JSON_TRUE, JSON_FALSE, 1},       {"interrupted", JSON_TRUE, JSON_FALSE, 0},
    {"design", JSON_OBJECT, JSON_OBJECT, 0},   {"verdict", JSON_OBJECT, JSON_OBJECT, 0},
    {"points", JSON_ARRAY, JSON_ARRAY, 0},     {"constraints", JSON_OBJECT, JSON_OBJECT, 0},
    {"objective_dB", JSON_REAL, JSON_NULL, 0}, {"design_run", JSON_OBJECT, JSON_OBJECT, 0},
    {"candidates", JSON_ARRAY, JSON_ARRAY, 0}, {"stages", JSON_ARRAY, JSON_ARRAY, 0},
  };
  static const char *const design_keys[] = {"beam_thickness_mm", "groove_gap_mm",
                                            "transition_angle_deg"};
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/best.json", dir);
  *best = NULL;
  if (access(path, F_OK) != 0) return GS_OK;
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  if (!j)
    return gs_error_set(err, GS_EINPUT,
                        "report: %s:%d:%d: not valid JSON (%s): a damaged best.json; run the "
                        "optimisation again (--resume) to write it",
                        path, je.line, je.column, je.text);
  const char *bad = NULL, *want = NULL;
  if (!json_is_object(j)) {
    bad = "(the file)";
    want = "an object";
  }
  for (size_t i = 0; !bad && i < sizeof fields / sizeof fields[0]; i++) {
    const json_t *v = json_object_get(j, fields[i].key);
    int need = fields[i].required ||
               (strcmp(fields[i].key, "design") == 0 && json_is_true(json_object_get(j, "found")));
    if (!v) {
      if (need) {
        bad = fields[i].key;
        want = "present";
      }
      continue;
    }
    json_type t = json_typeof(v);
    /* a whole number is a number too */
    if (fields[i].type == JSON_REAL && t == JSON_INTEGER) t = JSON_REAL;
    if (t != fields[i].type && t != fields[i].alt) {
      bad = fields[i].key;
      want = fields[i].type == JSON_TRUE    ? "true or false"
             : fields[i].type == JSON_OBJECT ? "an object"
             : fields[i].type == JSON_ARRAY  ? "an array"
                                             : "a number or null";
    }
  }
  const json_t *d = json_object_get(j, "design");
  if (!bad && d) {
    if (!json_is_integer(json_object_get(d, "arc_count"))) {
      bad = "design.arc_count";
      want = "a whole number";
    }
    for (size_t i = 0; !bad && i < sizeof design_keys / sizeof design_keys[0]; i++)
      if (!json_is_number(json_object_get(d, design_keys[i]))) {
        bad = design_keys[i];
        want = "a number (design.*)";
      }
  }
  if (bad) {
    json_decref(j);
    return gs_error_set(err, GS_EINPUT,
                        "report: %s: %s: expected %s: a damaged best.json; run the optimisation "
                        "again (--resume) to write it",
                        path, bad, want);
  }
  *best = j;
  return GS_OK;
}

/* DIR is a folder that holds at least one run file; else GS_EINPUT. */
static gs_status check_folder(const char *dir, gs_error *err)
{
  struct stat sb;
  if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
    return gs_error_set(err, GS_EINPUT, "report: %s is not a readable folder", dir);
  const char *known[] = {"config.json", "best.json",    "history.csv",  "sweep.csv",
                         "envelope.csv", "robust.csv", "sensitivity.csv", "summary.json",
                         "spectrum.csv", "rigid/summary.json", "ges/summary.json",
                         "calibration.json"};
  int any = 0;
  for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) any |= rp_file_exists(dir, known[i]);
  if (!any)
    return gs_error_set(err, GS_EINPUT,
                        "report: %s holds no run files (config.json, best.json, history.csv, "
                        "sweep.csv, envelope.csv, robust.csv, summary.json, spectrum.csv, "
                        "calibration.json)", dir);
  return check_pairing(dir, err);
}

/* The config into c->config_text and c->p (c->have_params): config.json,
 * else the newest config the evaluation store recorded (runs.config_json);
 * with best.json's design (best, may be NULL) applied over it. */
static void load_config(rp_ctx *c, const json_t *best)
{
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/config.json", c->dir);
  c->config_text = rp_read_file(path, NULL, &c->oom);
  if (c->config_text) snprintf(c->config_source, sizeof c->config_source, "config.json");
  else c->config_text = store_config(c->dir, c->config_source, sizeof c->config_source, &c->oom);
  if (c->config_text) {
    gs_error e;
    gs_error_clear(&e);
    if (cfg_load_buffer(c->config_source, c->config_text, strlen(c->config_text), NULL, 0, &c->p, &e) == GS_OK)
      c->have_params = 1;
    else
      snprintf(c->config_note, sizeof c->config_note, "%s could not be loaded: %.900s", c->config_source, e.msg);
  } else {
    snprintf(c->config_note, sizeof c->config_note,
             "No config.json in this folder (a simulate --out folder has none): no design data.");
  }
  if (best && c->have_params) {
    const json_t *d = json_object_get(best, "design");
    double n = rp_jget(d, "arc_count"), H = rp_jget(d, "beam_thickness_mm"), Hp = rp_jget(d, "groove_gap_mm"),
           a = rp_jget(d, "transition_angle_deg");
    if (isfinite(n) && isfinite(H) && isfinite(Hp) && isfinite(a)) {
      c->p.ges.arc_count = (int)lround(n);
      c->p.ges.beam_thickness = H * 1e-3;
      c->p.ges.groove_gap = Hp * 1e-3;
      c->p.ges.transition_angle = a / GS_DEG_PER_RAD;
    }
  }
}

/* ------------------------------------------------------------------------ */
/* The section registry                                                     */
/* ------------------------------------------------------------------------ */

static int has_always(const rp_ctx *c)
{
  (void)c;
  return 1;
}

static int has_optimise(const rp_ctx *c)
{
  return c->best || rp_file_exists(c->dir, "history.csv");
}

static int has_sweep(const rp_ctx *c) { return rp_file_exists(c->dir, "sweep.csv"); }

static int has_envelope(const rp_ctx *c) { return rp_file_exists(c->dir, "envelope.csv"); }

static int has_robust(const rp_ctx *c)
{
  return rp_file_exists(c->dir, "robust.csv") || rp_file_exists(c->dir, "robust_stats.csv") ||
         rp_file_exists(c->dir, "sensitivity.csv");
}

static int has_calibration(const rp_ctx *c) { return rp_file_exists(c->dir, "calibration.json"); }

static int has_simulation(const rp_ctx *c)
{
  const char *subs[3] = {"", "rigid", "ges"};
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    rp_pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    if (rp_file_exists(dir, "summary.json") || rp_file_exists(dir, "spectrum.csv")) return 1;
  }
  return 0;
}

static int has_slices(const rp_ctx *c) { return has_simulation(c) || c->have_params; }

static int has_rotor(const rp_ctx *c) { return c->have_params && c->p.rotor.mass > 0.0; }

static const rp_section sections[] = {
  {"summary", "summary", "Summary", has_always, rp_section_summary},
  {"design", "design", "Design", has_always, rp_section_design},
  {"rotor", "rotor", "Rotor critical speeds", has_rotor, rp_section_rotor},
  {"optimisation", "optimisation", "Optimisation", has_optimise, rp_section_optimise},
  {"sweep", "sweep", "Parameter sweep", has_sweep, rp_section_sweep},
  {"envelope", "envelope", "Envelope map", has_envelope, rp_section_envelope},
  {"robustness", "robustness", "Robustness", has_robust, rp_section_robust},
  {"calibration", "calibration", "Calibration against measured levels", has_calibration,
   rp_section_calibration},
  {"simulation", "simulation", "Simulation", has_simulation, rp_section_simulation},
  {"slices", "slice loads", "Slice loads along the roller", has_slices, rp_section_slices},
  {"reproducibility", "reproducibility", "Reproducibility", has_always, rp_section_repro},
};

const rp_section *rp_sections(size_t *count)
{
  *count = sizeof sections / sizeof sections[0];
  return sections;
}

/* The page head: title, style, the folder's contents, the links to the
 * sections it has and the gnuplot warning. */
static void write_header(rp_ctx *c)
{
  FILE *h = c->h;
  const char *dir = c->dir;
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>gesopt report: ", h);
  rp_esc(h, dir);
  fprintf(h, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<header>\n<h1>gesopt design report</h1>\n"
             "<p>Run folder <code>", css);
  rp_esc(h, dir);
  fputs("</code>; contents:", h);
  const char *kinds[][2] = {{"best.json", "optimisation"}, {"sweep.csv", "sweep"},
                            {"envelope.csv", "envelope map"}, {"robust.csv", "robustness"},
                            {"summary.json", "simulation"}, {"rigid/summary.json", "simulation (rigid)"},
                            {"ges/summary.json", "simulation (GES)"}};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
    if (rp_file_exists(dir, kinds[i][0])) fprintf(h, " %s;", kinds[i][1]);
  fputs(" gesopt " GESOPT_VERSION ".</p>\n", h);
  /* links only to the sections this folder has: the registry's */
  size_t ns;
  const rp_section *sec = rp_sections(&ns);
  fputs("<nav>", h);
  for (size_t i = 0; i < ns; i++)
    if (sec[i].has_data(c)) fprintf(h, "<a href=\"#%s\">%s</a>", sec[i].id, sec[i].label);
  fputs("</nav>\n", h);
  if (!c->gnuplot) {
    fputs("<p class=\"warn\"><b>Warning:</b> no gnuplot figures in this report: ", h);
    rp_esc(h, c->gnuplot_note);
    fputs(". Tables and the design drawing are complete.</p>\n", h);
  }
  fputs("</header>\n", h);
}

gs_status report_write(const char *dir, gs_error *err)
{
  gs_status st = GS_OK;
  rp_ctx *c = gs_calloc(1, sizeof *c);
  json_t *best = NULL;
  char path[RP_PATH];
  fileio_atomic *ha = NULL;
  if (!c) return gs_error_set(err, GS_ENOMEM, "report: out of memory");
  c->dir = dir;
  if ((st = check_folder(dir, err)) != GS_OK) goto cleanup;
  rp_pj(c->figdir, sizeof c->figdir, "%s/figures", dir);
  rp_gnuplot_init(c);
  if (c->gnuplot && mkdir(c->figdir, 0777) != 0 && errno != EEXIST) {
    c->gnuplot = 0;
    snprintf(c->gnuplot_note, sizeof c->gnuplot_note, "cannot create %.400s", c->figdir);
  }
  if ((st = load_best(dir, &best, err)) != GS_OK) goto cleanup;
  load_config(c, best);

  rp_pj(path, sizeof path, "%s/report.html", dir);
  /* atomic (src/io/fileio.h): an earlier report.html stays whole until the
   * new one is complete and synced */
  ha = fileio_open(path, err);
  if (!ha) {
    st = err ? err->code : GS_EIO;
    goto cleanup;
  }
  c->h = fileio_file(ha);
  FILE *h = c->h;
  c->best = best;
  write_header(c);
  json_t *cfg_json = c->config_text ? json_loads(c->config_text, 0, NULL) : NULL;
  c->cfg_json = cfg_json;
  size_t ns;
  const rp_section *sec = rp_sections(&ns);
  for (size_t i = 0; i < ns && !c->oom; i++) {
    if (!sec[i].has_data(c)) continue;
    fprintf(h, "<section id=\"%s\">\n<h2>%s</h2>\n", sec[i].id, sec[i].heading);
    sec[i].write(c);
    fputs("</section>\n", h);
  }
  c->cfg_json = NULL;
  json_decref(cfg_json);
  if (c->oom) {
    /* a section left out for want of memory: no incomplete report */
    st = gs_error_set(err, GS_ENOMEM, "report: out of memory");
    goto cleanup;
  }
  if (c->nfig_failed)
    fprintf(h, "<p class=\"warn\">%d figure(s) could not be drawn by gnuplot (see figures/*.log).</p>\n",
            c->nfig_failed);
  fputs("</body>\n</html>\n", h);
  c->h = NULL;
  st = fileio_commit(ha, err);
  ha = NULL;
cleanup:
  fileio_abort(ha);
  if (c)
    for (size_t i = 0; i < sizeof c->fig_a / sizeof c->fig_a[0]; i++) fileio_abort(c->fig_a[i]);
  json_decref(best);
  if (c) gs_free(c->config_text);
  gs_free(c);
  return st;
}
