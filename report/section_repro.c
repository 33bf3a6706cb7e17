/*
 * section_repro.c - the reproducibility section: the config JSON, versions,
 * model hash, solver and steady-state settings, FNV-1a 64 of every
 * store*.sqlite (report_file_hash, report.h).
 */
#include "report/report_impl.h"
#include "base/alloc.h"
#include "base/util.h"
#include "io/config.h"

#include <dirent.h>
#include <sys/stat.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ------------------------------------------------------------------------ */
/* Reproducibility                                                          */
/* ------------------------------------------------------------------------ */

gs_status report_file_hash(const char *path, unsigned long long *hash, gs_error *err)
{
  FILE *f = fopen(path, "rb");
  if (!f) return gs_error_set(err, GS_EIO, "%s: cannot read: %s", path, strerror(errno));
  unsigned long long h = GS_FNV_OFFSET;
  unsigned char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) h = gs_fnv1a(h, buf, n);
  int bad = ferror(f);
  fclose(f);
  if (bad) return gs_error_set(err, GS_EIO, "%s: read error", path);
  *hash = h;
  return GS_OK;
}

static void json_section_table(FILE *h, const json_t *cfg, const char *section)
{
  const json_t *o = json_object_get(cfg, section);
  if (!json_is_object(o)) return;
  fputs("<tr><th colspan=\"2\" class=\"sec\">", h);
  rp_esc(h, section);
  fputs("</th></tr>\n", h);
  const char *k;
  const json_t *v;
  json_object_foreach((json_t *)o, k, v)
  {
    char *s = json_dumps(v, JSON_ENCODE_ANY | JSON_REAL_PRECISION(10));
    fputs("<tr><td>", h);
    rp_esc(h, k);
    fputs("</td><td>", h);
    rp_esc(h, s ? s : "?");
    fputs("</td></tr>\n", h);
    free(s); /* jansson: malloc */
  }
}

static int cmp_str(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

void rp_section_repro(rp_ctx *c)
{
  FILE *h = c->h;
  fputs("<table class=\"kv\">\n", h);
  fputs("<tr><th>program</th><td>gesopt " GESOPT_VERSION "</td></tr>\n", h);
  if (c->have_params)
    fprintf(h, "<tr><th>model hash (cfg_model_hash)</th><td><code>%016llx</code></td></tr>\n",
            cfg_model_hash(&c->p));
  /* store files */
  DIR *d = opendir(c->dir);
  char *names[64];
  int nn = 0;
  if (d) {
    struct dirent *de;
    while ((de = readdir(d)) != NULL && nn < 64) {
      size_t L = strlen(de->d_name);
      if (strncmp(de->d_name, "store", 5) == 0 && L > 7 && strcmp(de->d_name + L - 7, ".sqlite") == 0)
        if (!(names[nn++] = fileio_strdup(de->d_name))) c->oom = 1;
    }
    closedir(d);
  }
  qsort(names, (size_t)nn, sizeof *names, cmp_str);
  for (int i = 0; i < nn; i++) {
    if (!names[i]) continue;
    char path[RP_PATH];
    rp_pj(path, sizeof path, "%s/%s", c->dir, names[i]);
    unsigned long long hv = 0;
    gs_error e;
    gs_error_clear(&e);
    fputs("<tr><th>FNV-1a 64 of ", h);
    rp_esc(h, names[i]);
    struct stat sb;
    char mt[40] = "?";
    struct tm tmm;
    if (stat(path, &sb) == 0 && gmtime_r(&sb.st_mtime, &tmm))
      strftime(mt, sizeof mt, "%Y-%m-%dT%H:%M:%SZ", &tmm);
    if (report_file_hash(path, &hv, &e) == GS_OK)
      fprintf(h, "</th><td><code>%016llx</code> (%lld bytes, modified %s)</td></tr>\n", hv,
              (long long)sb.st_size, mt);
    else fputs("</th><td>unreadable</td></tr>\n", h);
    gs_free(names[i]);
  }
  if (nn == 0) fputs("<tr><th>evaluation store</th><td>none in this folder</td></tr>\n", h);
  time_t now = time(NULL);
  struct tm tmv;
  char when[64];
  gmtime_r(&now, &tmv);
  strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  fprintf(h, "<tr><th>report written</th><td>%s</td></tr>\n</table>\n", when);
  if (nn > 0)
    fputs("<p class=\"note\">The hashes are of the store files as they were when this report was "
          "written. A store changed after it (a resumed run, a later study in the folder) no "
          "longer matches them: <code>gesopt report DIR</code> writes the report again with the "
          "hashes of the files as they are.</p>\n", h);
  json_t *cfg = c->config_text ? json_loads(c->config_text, 0, NULL) : NULL;
  if (cfg) {
    fputs("<h3>Solver and steady-state settings</h3>\n<table class=\"kv\">\n", h);
    json_section_table(h, cfg, "model");
    json_section_table(h, cfg, "solver");
    json_section_table(h, cfg, "steady");
    fputs("</table>\n<h3>Resolved configuration (", h);
    rp_esc(h, c->config_source);
    fputs(")</h3>\n", h);
    if (rp_file_exists(c->dir, "best.json"))
      fputs("<p class=\"note\">The configuration the run started from: its ges.arc_count, "
            "beam_thickness_mm, groove_gap_mm and transition_angle_deg are the start design. The chosen "
            "design is in best.json, and best.yaml (where written) re-runs it as it is.</p>\n", h);
    fputs("<pre class=\"cfg\">", h);
    char *s = json_dumps(cfg, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    if (s) rp_esc(h, s);
    free(s); /* jansson: malloc */
    fputs("</pre>\n", h);
    json_decref(cfg);
  } else {
    fputs("<p class=\"note\">No config.json in this folder (and no config recorded in a store).</p>\n", h);
  }
}
