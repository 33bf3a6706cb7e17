/*
 * config_yaml.c - the YAML loader and --set: a config file or an override
 * applied over gs_params through the key table of config_schema.c
 * (contract: config.h; shared internals: config_impl.h).
 *
 * Envelope.  `envelope:` holds either `points:` - a sequence of mappings
 * {radial_load_N, speed_rpm, weight (optional, default 1)} - or `grid:` -
 * {radial_load_N: [..], speed_rpm: [..]}, the full factorial with weights 1,
 * stored load-major: point[i_load * n_speed + i_speed].  A grid that gives
 * only one of its two lists takes the other from the current envelope (the
 * defaults in a file, the file's envelope for --set), which must be a grid.
 * At most GS_MAX_ENVELOPE points.
 *
 * Errors.  Every problem of a file is collected (up to MAX_ERRORS lines) as
 *   FILE:LINE:COL: key.path: expected <type, range, unit>, found <what>
 * (libyaml marks, reported 1-based).  --set problems start with
 * "--set key=value: ".  Unknown keys get the nearest valid key (Levenshtein
 * over the full dotted names and over the key within its section).  All have
 * code GS_EINPUT, unreadable files included.  Only a regular file is read:
 * a directory is "FILE: cannot read: Is a directory", a FIFO, device or
 * socket "FILE: not a regular file (a named pipe)" (opened with O_NONBLOCK
 * and fstat-ed first, so a FIFO without a writer does not hang the load).
 */
#include "io/config_impl.h"
#include "base/alloc.h"
#include "io/yaml_limits.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_FILE_BYTES (16u << 20) /* refuse configs larger than 16 MiB */

/* The sections of a config, in the order configs/default.yaml lists them. */
static const char *const sections[] = {"bearing", "cage",   "lube",   "ges",
                                       "ring",    "operating", "model", "solver",
                                       "steady",  "envelope", "design", "rotor", "sensor", NULL};

static void report_unknown_key(cfg_ctx *c, const yaml_mark_t *m, const char *name)
{
  const char *s = cfg_suggest_key(name);
  if (s)
    cfg_report(c, m, "unknown key '%s', did you mean '%s'?", name, s);
  else
    cfg_report(c, m, "unknown key '%s' (configs/default.yaml lists every key)", name);
}

/* ------------------------------------------------------------------------ */
/* Scalars                                                                  */
/* ------------------------------------------------------------------------ */

static int is_quoted(const yaml_node_t *n)
{
  return n->type == YAML_SCALAR_NODE && n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE &&
         n->data.scalar.style != YAML_ANY_SCALAR_STYLE;
}

static const char *scalar_text(const yaml_node_t *n)
{
  return (const char *)n->data.scalar.value;
}

static int is_null(const yaml_node_t *n)
{
  if (n->type != YAML_SCALAR_NODE || is_quoted(n)) return 0;
  const char *s = scalar_text(n);
  return !s[0] || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") ||
         !strcmp(s, "NULL");
}

/* Printable copy of at most 40 characters: control bytes become '?'; a
 * character of more than one byte (libyaml has checked the text is UTF-8:
 * "gés") is kept whole, never cut. */
static void sanitize(const char *s, char *out, size_t size)
{
  size_t j = 0, chars = 0;
  for (size_t i = 0; s[i] && j + 4 < size;) {
    if (chars == 40) {
      memcpy(out + j, "...", 3);
      j += 3;
      break;
    }
    unsigned char ch = (unsigned char)s[i];
    size_t n = ch < 0x80 ? 1 : (ch & 0xe0) == 0xc0 ? 2 : (ch & 0xf0) == 0xe0 ? 3 : (ch & 0xf8) == 0xf0 ? 4 : 0;
    size_t k = 1;
    while (k < n && ((unsigned char)s[i + k] & 0xc0) == 0x80) k++;
    if (n > 1 && k == n) {
      if (j + n + 4 >= size) break;
      memcpy(out + j, s + i, n);
      j += n;
      i += n;
    } else {
      out[j++] = (ch >= 32 && ch < 127) ? (char)ch : '?';
      i++;
    }
    chars++;
  }
  out[j] = '\0';
}

static void found_text(const yaml_node_t *n, char *b, size_t size)
{
  char t[64];
  switch (n->type) {
  case YAML_SCALAR_NODE:
    sanitize(scalar_text(n), t, sizeof t);
    if (strlen(scalar_text(n)) != n->data.scalar.length)
      snprintf(b, size, "a string with an embedded NUL (\\0) after \"%s\"", t);
    else if (is_null(n)) snprintf(b, size, "nothing");
    else if (is_quoted(n)) snprintf(b, size, "the quoted string \"%s\"", t);
    else snprintf(b, size, "'%s'", t);
    break;
  case YAML_SEQUENCE_NODE: snprintf(b, size, "a sequence"); break;
  case YAML_MAPPING_NODE: snprintf(b, size, "a mapping"); break;
  default: snprintf(b, size, "an empty node"); break;
  }
}

/* nan, inf, .nan, .inf, -.Inf, infinity, ... */
static int names_nonfinite(const char *s)
{
  if (*s == '+' || *s == '-') s++;
  if (*s == '.') s++;
  char low[16];
  size_t i = 0;
  for (; s[i] && i < sizeof low - 1; i++) low[i] = (char)((s[i] >= 'A' && s[i] <= 'Z') ? s[i] + 32 : s[i]);
  low[i] = '\0';
  return !strcmp(low, "nan") || !strcmp(low, "inf") || !strcmp(low, "infinity");
}

/* Decimal number: only [0-9+-.eE], all consumed.  1 ok, 0 not a number,
 * -1 not finite. */
static int parse_double(const char *s, double *v)
{
  if (names_nonfinite(s)) return -1;
  if (!s[0] || strspn(s, "0123456789+-.eE") != strlen(s)) return 0;
  char *end;
  errno = 0;
  double d = strtod(s, &end);
  if (end == s || *end) return 0;
  if (!isfinite(d)) return -1;
  *v = d;
  return 1;
}

/* Decimal integer: optional sign and digits only. */
static int parse_integer(const char *s, double *v)
{
  const char *q = s;
  if (*q == '+' || *q == '-') q++;
  if (!*q || strspn(q, "0123456789") != strlen(q)) return 0;
  errno = 0;
  char *end;
  long long ll = strtoll(s, &end, 10);
  if (errno == ERANGE || *end) return 0;
  *v = (double)ll;
  return 1;
}

/* Parse node as the value of k.  Numbers, bools and enum indices go to *v
 * (config units), strings to s.  Reports under `path` and returns -1 when
 * the value is refused. */
static int parse_scalar(cfg_ctx *c, const char *path, const cfg_key *k, const yaml_node_t *n,
                        double *v, char *s, size_t ssize)
{
  char expect[200], found[120];
  cfg_expect_text(k, expect, sizeof expect);
  found_text(n, found, sizeof found);
  const yaml_mark_t *m = &n->start_mark;
  if (n->type != YAML_SCALAR_NODE || is_null(n) ||
      strlen(scalar_text(n)) != n->data.scalar.length) {
    cfg_report(c, m, "%s: expected %s, found %s", path, expect, found);
    return -1;
  }
  const char *t = scalar_text(n);
  int ok = 0;
  switch (k->type) {
  case KT_DOUBLE:
  case KT_INT:
  case KT_LONG:
  case KT_UINT:
    if (is_quoted(n)) break;
    ok = k->type == KT_DOUBLE ? parse_double(t, v) : parse_integer(t, v);
    if (ok < 0) {
      cfg_report(c, m, "%s: expected %s, found %s (not a finite number)", path, expect, found);
      return -1;
    }
    if (ok && !cfg_in_range(k, *v)) {
      cfg_report(c, m, "%s: expected %s, found %s (out of range)", path, expect, found);
      return -1;
    }
    break;
  case KT_BOOL:
    if (is_quoted(n)) break;
    if (!strcmp(t, "true") || !strcmp(t, "True") || !strcmp(t, "TRUE")) *v = 1, ok = 1;
    else if (!strcmp(t, "false") || !strcmp(t, "False") || !strcmp(t, "FALSE")) *v = 0, ok = 1;
    break;
  case KT_ENUM: {
    const char *nm[CFG_MAX_ENUM + 1];
    cfg_enum_names(k, nm);
    for (int i = 0; nm[i]; i++)
      if (!strcmp(t, nm[i])) *v = i, ok = 1;
    if (!ok) {
      const char *sug = cfg_suggest_in(t, nm);
      if (sug) {
        cfg_report(c, m, "%s: expected %s, found %s (did you mean '%s'?)", path, expect, found,
                   sug);
        return -1;
      }
    }
    break;
  }
  case KT_STRING:
    if (cfg_valid_name(t, k->size) && strlen(t) < ssize) {
      strcpy(s, t);
      ok = 1;
    }
    break;
  }
  if (!ok) {
    cfg_report(c, m, "%s: expected %s, found %s", path, expect, found);
    return -1;
  }
  return 0;
}

static void apply_key(cfg_ctx *c, const cfg_key *k, const yaml_node_t *n)
{
  double v = 0;
  char s[64];
  if (parse_scalar(c, k->name, k, n, &v, s, sizeof s) != 0) return;
  if (k->type == KT_STRING) cfg_put_string(c->p, k, s);
  else cfg_put_value(c->p, k, v);
}

/* ------------------------------------------------------------------------ */
/* Mappings                                                                 */
/* ------------------------------------------------------------------------ */

static yaml_node_t *node_of(cfg_ctx *c, int id)
{
  return yaml_document_get_node(c->doc, id);
}

/* Key text of a mapping pair, or NULL after reporting a non-scalar key or a
 * duplicate (the line of the first occurrence is given). */
static const char *pair_key(cfg_ctx *c, const yaml_node_t *map, const yaml_node_pair_t *pair,
                            const char *prefix)
{
  yaml_node_t *kn = node_of(c, pair->key);
  if (!kn) return NULL;
  if (kn->type != YAML_SCALAR_NODE || strlen(scalar_text(kn)) != kn->data.scalar.length) {
    char found[120];
    found_text(kn, found, sizeof found);
    cfg_report(c, &kn->start_mark, "%s%skeys must be plain names, found %s", prefix,
               prefix[0] ? ": " : "", found);
    return NULL;
  }
  const char *key = scalar_text(kn);
  for (const yaml_node_pair_t *q = map->data.mapping.pairs.start; q < pair; q++) {
    yaml_node_t *qk = node_of(c, q->key);
    if (qk && qk->type == YAML_SCALAR_NODE && !strcmp(scalar_text(qk), key)) {
      cfg_report(c, &kn->start_mark, "%s%s%s: duplicate key (first at line %lu)", prefix,
                 prefix[0] ? "." : "", key, (unsigned long)qk->start_mark.line + 1);
      return NULL;
    }
  }
  return key;
}

/* ------------------------------------------------------------------------ */
/* Envelope                                                                 */
/* ------------------------------------------------------------------------ */

/* Distinct loads and speeds of e in order of first appearance; 1 when e is
 * exactly their load-major grid with weights 1. */
static int current_grid(const envelope_params *e, double *loads, int *nl, double *speeds, int *ns)
{
  *nl = *ns = 0;
  for (int i = 0; i < e->count; i++) {
    int fl = 0, fs = 0;
    for (int j = 0; j < *nl; j++) fl |= loads[j] == e->point[i].radial_load;
    for (int j = 0; j < *ns; j++) fs |= speeds[j] == e->point[i].speed;
    if (!fl) loads[(*nl)++] = e->point[i].radial_load;
    if (!fs) speeds[(*ns)++] = e->point[i].speed;
  }
  if (*nl * *ns != e->count || e->count == 0) return 0;
  for (int i = 0; i < *nl; i++)
    for (int j = 0; j < *ns; j++) {
      const envelope_point *pt = &e->point[i * *ns + j];
      if (pt->radial_load != loads[i] || pt->speed != speeds[j] || pt->weight != 1.0) return 0;
    }
  return 1;
}

/* A list (or one scalar) of values of k, converted to SI.  -1 on error. */
static int parse_list(cfg_ctx *c, const char *path, const cfg_key *k, const yaml_node_t *n,
                      double *vals, int *count)
{
  char ipath[MAX_KEY + 32];
  double v;
  *count = 0;
  if (n->type == YAML_SCALAR_NODE && !is_null(n)) {
    if (parse_scalar(c, path, k, n, &v, NULL, 0)) return -1;
    vals[(*count)++] = v * k->scale;
    return 0;
  }
  if (n->type != YAML_SEQUENCE_NODE || n->data.sequence.items.start == n->data.sequence.items.top) {
    char found[120], expect[200];
    found_text(n, found, sizeof found);
    cfg_expect_text(k, expect, sizeof expect);
    if (n->type == YAML_SEQUENCE_NODE) snprintf(found, sizeof found, "an empty sequence");
    cfg_report(c, &n->start_mark, "%s: expected a sequence of %s, found %s", path, expect + 2,
               found);
    return -1;
  }
  int bad = 0, i = 0;
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
       it++, i++) {
    yaml_node_t *item = node_of(c, *it);
    if (!item) continue;
    if (i >= GS_MAX_ENVELOPE) {
      cfg_report(c, &item->start_mark, "%s: expected at most %d values, found more", path,
                 GS_MAX_ENVELOPE);
      return -1;
    }
    snprintf(ipath, sizeof ipath, "%s[%d]", path, i);
    if (parse_scalar(c, ipath, k, item, &v, NULL, 0)) bad = 1;
    else vals[(*count)++] = v * k->scale;
  }
  return bad ? -1 : 0;
}

/* Rebuild the grid from the given axis nodes (either may be NULL: taken from
 * the current envelope). */
static void apply_grid_axes(cfg_ctx *c, const yaml_node_t *load_node, const yaml_node_t *speed_node,
                            const yaml_mark_t *m)
{
  double loads[GS_MAX_ENVELOPE], speeds[GS_MAX_ENVELOPE];
  double cl[GS_MAX_ENVELOPE], cs[GS_MAX_ENVELOPE];
  int nl = 0, ns = 0, cnl = 0, cns = 0, bad = 0;
  if (load_node &&
      parse_list(c, "envelope.grid.radial_load_N", &cfg_env_load_key, load_node, loads, &nl))
    bad = 1;
  if (speed_node &&
      parse_list(c, "envelope.grid.speed_rpm", &cfg_env_speed_key, speed_node, speeds, &ns))
    bad = 1;
  if (bad) return;
  if (!load_node || !speed_node) {
    if (!current_grid(&c->p->envelope, cl, &cnl, cs, &cns)) {
      cfg_report(c, m, "envelope.grid: expected both radial_load_N and speed_rpm, found only %s "
                       "(the current envelope is a list of points, not a grid)",
                 load_node ? "radial_load_N" : "speed_rpm");
      return;
    }
    if (!load_node) memcpy(loads, cl, sizeof(double) * (size_t)(nl = cnl));
    if (!speed_node) memcpy(speeds, cs, sizeof(double) * (size_t)(ns = cns));
  }
  if (nl * ns > GS_MAX_ENVELOPE) {
    cfg_report(c, m, "envelope.grid: expected at most %d points, found %d loads x %d speeds = %d",
               GS_MAX_ENVELOPE, nl, ns, nl * ns);
    return;
  }
  cfg_build_grid(&c->p->envelope, loads, nl, speeds, ns);
}

static void apply_grid(cfg_ctx *c, const yaml_node_t *n)
{
  if (n->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    cfg_report(c, &n->start_mark,
               "envelope.grid: expected a mapping {radial_load_N: [..], speed_rpm: [..]}, found %s",
               found);
    return;
  }
  const yaml_node_t *ln = NULL, *sn = NULL;
  int bad = 0;
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, n, pr, "envelope.grid");
    if (!key) {
      bad = 1;
      continue;
    }
    yaml_node_t *v = node_of(c, pr->value);
    if (!strcmp(key, "radial_load_N")) ln = v;
    else if (!strcmp(key, "speed_rpm")) sn = v;
    else {
      char full[MAX_KEY + 32];
      snprintf(full, sizeof full, "envelope.grid.%.*s", MAX_KEY, key);
      report_unknown_key(c, &node_of(c, pr->key)->start_mark, full);
      bad = 1;
    }
  }
  if (bad) return;
  if (!ln && !sn) {
    cfg_report(c, &n->start_mark,
               "envelope.grid: expected radial_load_N and speed_rpm, found neither");
    return;
  }
  apply_grid_axes(c, ln, sn, &n->start_mark);
}

/* One envelope point (item, a mapping at path) into *pt, the weight 1 when
 * not given.  1 when something was reported, else 0. */
static int parse_point(cfg_ctx *c, const yaml_node_t *item, const char *path, envelope_point *pt)
{
  *pt = (envelope_point){0, 0, 1.0};
  int have_load = 0, have_speed = 0, bad = 0;
  for (yaml_node_pair_t *pr = item->data.mapping.pairs.start; pr < item->data.mapping.pairs.top;
       pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, item, pr, path);
    if (!key) {
      bad = 1;
      continue;
    }
    yaml_node_t *vn = node_of(c, pr->value);
    const cfg_key *k = !strcmp(key, "radial_load_N") ? &cfg_env_load_key
                       : !strcmp(key, "speed_rpm")   ? &cfg_env_speed_key
                       : !strcmp(key, "weight")      ? &cfg_env_weight_key
                                                     : NULL;
    char kpath[2 * MAX_KEY + 160];
    snprintf(kpath, sizeof kpath, "%s.%.*s", path, MAX_KEY, key);
    if (!k) {
      static const char *const names[] = {"radial_load_N", "speed_rpm", "weight", NULL};
      const char *s = cfg_suggest_in(key, names);
      if (s)
        cfg_report(c, &node_of(c, pr->key)->start_mark, "unknown key '%s', did you mean '%s'?",
                   kpath, s);
      else
        cfg_report(c, &node_of(c, pr->key)->start_mark,
                   "unknown key '%s' (a point has radial_load_N, speed_rpm, weight)", kpath);
      bad = 1;
      continue;
    }
    double v;
    if (k == &cfg_env_load_key) have_load = 1;
    if (k == &cfg_env_speed_key) have_speed = 1;
    if (parse_scalar(c, kpath, k, vn, &v, NULL, 0)) {
      bad = 1;
      continue;
    }
    if (k == &cfg_env_load_key) pt->radial_load = v * k->scale;
    else if (k == &cfg_env_speed_key) pt->speed = v * k->scale;
    else pt->weight = v * k->scale;
  }
  if (!have_load || !have_speed) {
    cfg_report(c, &item->start_mark, "%s: expected radial_load_N and speed_rpm, found no %s",
               path, !have_load ? "radial_load_N" : "speed_rpm");
    bad = 1;
  }
  return bad;
}

static void apply_points(cfg_ctx *c, const yaml_node_t *n)
{
  if (n->type != YAML_SEQUENCE_NODE || n->data.sequence.items.start == n->data.sequence.items.top) {
    char found[120];
    found_text(n, found, sizeof found);
    if (n->type == YAML_SEQUENCE_NODE) snprintf(found, sizeof found, "an empty sequence");
    cfg_report(c, &n->start_mark,
               "envelope.points: expected a sequence of {radial_load_N, speed_rpm, weight}, "
               "found %s",
               found);
    return;
  }
  envelope_params e;
  memset(&e, 0, sizeof e);
  int bad = 0;
  char path[MAX_KEY + 64];
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
    if (c->nerr > MAX_ERRORS) break;
    yaml_node_t *item = node_of(c, *it);
    if (!item) continue;
    int i = e.count;
    if (i >= GS_MAX_ENVELOPE) {
      cfg_report(c, &item->start_mark, "envelope.points: expected at most %d points, found more",
                 GS_MAX_ENVELOPE);
      return;
    }
    snprintf(path, sizeof path, "envelope.points[%d]", i);
    if (item->type != YAML_MAPPING_NODE) {
      char found[120];
      found_text(item, found, sizeof found);
      cfg_report(c, &item->start_mark,
                 "%s: expected a mapping {radial_load_N, speed_rpm, weight}, found %s", path,
                 found);
      bad = 1;
      e.count++;
      continue;
    }
    envelope_point pt;
    if (parse_point(c, item, path, &pt)) bad = 1;
    e.point[e.count++] = pt;
  }
  if (!bad) c->p->envelope = e;
}

static void apply_envelope(cfg_ctx *c, const yaml_node_t *n)
{
  if (is_null(n)) return;
  if (n->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    cfg_report(c, &n->start_mark, "envelope: expected a mapping with points or grid, found %s",
               found);
    return;
  }
  const yaml_node_t *pts = NULL, *grid = NULL;
  const yaml_node_t *grid_key = NULL;
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, n, pr, "envelope");
    if (!key) continue;
    if (!strcmp(key, "points")) pts = node_of(c, pr->value);
    else if (!strcmp(key, "grid")) grid = node_of(c, pr->value), grid_key = node_of(c, pr->key);
    else {
      char full[MAX_KEY + 16];
      snprintf(full, sizeof full, "envelope.%.*s", MAX_KEY, key);
      report_unknown_key(c, &node_of(c, pr->key)->start_mark, full);
    }
  }
  if (pts && grid) {
    cfg_report(c, &grid_key->start_mark, "envelope: expected points or grid, found both");
    return;
  }
  if (pts) apply_points(c, pts);
  if (grid) apply_grid(c, grid);
}

/* ------------------------------------------------------------------------ */
/* design.scenarios                                                         */
/* ------------------------------------------------------------------------ */

/* Why key may not be overridden by a scenario (NULL: it may). */
static const char *scenario_refusal(const char *key)
{
  if (!strncmp(key, "design.", 7) || !strncmp(key, "envelope.", 9))
    return "a scenario changes the model, not the search or the envelope";
  if (!strncmp(key, "operating.", 10))
    return "the envelope sets the operating points (and the store's key leaves operating.* out)";
  if (!strcmp(key, "model.support")) return "the optimiser runs both supports itself";
  static const char *const design_vars[] = {"ges.arc_count", "ges.beam_thickness_mm",
                                            "ges.groove_gap_mm", "ges.transition_angle_deg", NULL};
  for (int i = 0; design_vars[i]; i++)
    if (!strcmp(key, design_vars[i])) return "a design variable: the optimiser sets it";
  return NULL;
}

/* A scenario's name (vn, at path) into sc->name: 1 to GS_SCENARIO_NAME - 1
 * letters, digits, '-' or '_'.  0, or -1 after reporting. */
static int scenario_name(cfg_ctx *c, const yaml_node_t *vn, const char *path, design_scenario *sc)
{
  const char *t = vn->type == YAML_SCALAR_NODE ? scalar_text(vn) : "";
  size_t len = strlen(t);
  if (vn->type != YAML_SCALAR_NODE || is_null(vn) || len == 0 || len >= GS_SCENARIO_NAME ||
      strspn(t, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") != len) {
    char found[120];
    found_text(vn, found, sizeof found);
    cfg_report(c, &vn->start_mark, "%s.name: expected 1 to %d letters, digits, '-' or '_', "
               "found %s", path, GS_SCENARIO_NAME - 1, found);
    return -1;
  }
  memcpy(sc->name, t, len + 1);
  return 0;
}

/* One scenario mapping (item, the i-th) into *sc, every override applied
 * to c->p (a scratch copy) so that its type and range are checked at its
 * own mark.  0, or -1 after reporting. */
static int parse_scenario(cfg_ctx *c, const yaml_node_t *item, int i, design_scenario *sc)
{
  char path[64];
  snprintf(path, sizeof path, "design.scenarios[%d]", i);
  memset(sc, 0, sizeof *sc);
  sc->line = (unsigned long)item->start_mark.line + 1;
  sc->col = (unsigned long)item->start_mark.column + 1;
  if (item->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(item, found, sizeof found);
    cfg_report(c, &item->start_mark, "%s: expected a mapping {name: NAME, key: value, ...}, "
               "found %s", path, found);
    return -1;
  }
  int bad = 0;
  for (yaml_node_pair_t *pr = item->data.mapping.pairs.start; pr < item->data.mapping.pairs.top;
       pr++) {
    const char *key = pair_key(c, item, pr, path);
    if (!key) {
      bad = 1;
      continue;
    }
    const yaml_node_t *kn = node_of(c, pr->key), *vn = node_of(c, pr->value);
    if (!vn) continue;
    if (!strcmp(key, "name")) {
      if (scenario_name(c, vn, path, sc)) bad = 1;
      continue;
    }
    const cfg_key *k = cfg_find_key(key);
    const char *why = k ? scenario_refusal(key) : NULL;
    if (!k) {
      char full[MAX_KEY + 80];
      snprintf(full, sizeof full, "%s.%.*s", path, MAX_KEY, key);
      const char *sg = cfg_suggest_key(key);
      if (sg) cfg_report(c, &kn->start_mark, "unknown key '%s', did you mean '%s'?", full, sg);
      else
        cfg_report(c, &kn->start_mark, "unknown key '%s' (a scenario has a name and dotted config "
                   "keys, as --set takes them)", full);
      bad = 1;
      continue;
    }
    if (why) {
      cfg_report(c, &kn->start_mark, "%s.%s: not a key a scenario may set (%s)", path, key, why);
      bad = 1;
      continue;
    }
    if (sc->nkeys >= GS_MAX_SCENARIO_KEYS) {
      cfg_report(c, &kn->start_mark, "%s: expected at most %d keys besides its name, found more",
                 path, GS_MAX_SCENARIO_KEYS);
      bad = 1;
      continue;
    }
    char kpath[MAX_KEY + 80];
    snprintf(kpath, sizeof kpath, "%s.%.*s", path, MAX_KEY, key);
    double v = 0;
    char str[64];
    if (parse_scalar(c, kpath, k, vn, &v, str, sizeof str) != 0) { /* type and range */
      bad = 1;
      continue;
    }
    const char *t = scalar_text(vn);
    if (strlen(t) >= GS_SCENARIO_TEXT) {
      cfg_report(c, &vn->start_mark, "%s.%s: expected a value of at most %d characters", path, key,
                 GS_SCENARIO_TEXT - 1);
      bad = 1;
      continue;
    }
    scenario_override *o = &sc->key[sc->nkeys++];
    snprintf(o->key, sizeof o->key, "%s", k->name);
    snprintf(o->value, sizeof o->value, "%s", t);
  }
  if (!bad && !sc->name[0]) {
    cfg_report(c, &item->start_mark, "%s: expected a name (name: NAME), found none", path);
    bad = 1;
  }
  return bad ? -1 : 0;
}

void cfg_apply_scenarios(cfg_ctx *c, const yaml_node_t *n)
{
  design_params *dp = &c->p->design;
  if (is_null(n) || (n->type == YAML_SEQUENCE_NODE &&
                     n->data.sequence.items.start == n->data.sequence.items.top)) {
    dp->nscenarios = 0; /* none: the config alone */
    return;
  }
  if (n->type != YAML_SEQUENCE_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    cfg_report(c, &n->start_mark, "design.scenarios: expected a sequence of {name: NAME, key: "
               "value, ...}, found %s", found);
    return;
  }
  design_scenario *sc = gs_malloc(GS_MAX_SCENARIOS * sizeof *sc);
  gs_params *scratch = gs_malloc(sizeof *scratch);
  if (!sc || !scratch) {
    gs_error_add(c->err, GS_ENOMEM, "design.scenarios: out of memory");
    c->nerr++;
    gs_free(sc);
    gs_free(scratch);
    return;
  }
  gs_params *keep = c->p;
  *scratch = *keep;
  c->p = scratch; /* the overrides are checked on a copy, never applied */
  int count = 0, bad = 0;
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
    if (c->nerr > MAX_ERRORS) break;
    yaml_node_t *item = node_of(c, *it);
    if (!item) continue;
    if (count >= GS_MAX_SCENARIOS) {
      cfg_report(c, &item->start_mark, "design.scenarios: expected at most %d scenarios, found more",
                 GS_MAX_SCENARIOS);
      bad = 1;
      break;
    }
    if (parse_scenario(c, item, count, &sc[count]) != 0) bad = 1;
    for (int j = 0; j < count && sc[count].name[0]; j++)
      if (!strcmp(sc[j].name, sc[count].name)) {
        cfg_report(c, &item->start_mark, "design.scenarios[%d]: name '%s' given twice (first at "
                   "line %lu)", count, sc[count].name, sc[j].line);
        bad = 1;
      }
    count++;
  }
  c->p = keep;
  if (!bad) {
    dp->nscenarios = count;
    memset(dp->scenario, 0, sizeof dp->scenario); /* every byte defined */
    memcpy(dp->scenario, sc, (size_t)count * sizeof *sc);
    /* a scenario from --set has no mark in the file */
    if (!c->file)
      for (int i = 0; i < count; i++) dp->scenario[i].line = dp->scenario[i].col = 0;
  }
  gs_free(sc);
  gs_free(scratch);
}

/* ------------------------------------------------------------------------ */
/* Documents                                                                */
/* ------------------------------------------------------------------------ */

static int section_index(const char *s)
{
  for (int i = 0; sections[i]; i++)
    if (!strcmp(sections[i], s)) return i;
  return -1;
}

static void apply_section(cfg_ctx *c, const char *sec, const yaml_node_t *n)
{
  if (!strcmp(sec, "envelope")) {
    apply_envelope(c, n);
    return;
  }
  if (is_null(n)) return; /* a section whose keys are all commented out */
  if (n->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    cfg_report(c, &n->start_mark, "%s: expected a mapping of keys, found %s", sec, found);
    return;
  }
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, n, pr, sec);
    if (!key) continue;
    char full[2 * MAX_KEY + 2];
    snprintf(full, sizeof full, "%s.%.*s", sec, MAX_KEY, key);
    if (!strcmp(full, "design.scenarios")) {
      cfg_apply_scenarios(c, node_of(c, pr->value));
      continue;
    }
    if (!strcmp(full, CFG_FRF_KEY)) {
      cfg_apply_frf(c, node_of(c, pr->value));
      continue;
    }
    const cfg_key *k = cfg_find_key(full);
    if (!k) {
      report_unknown_key(c, &node_of(c, pr->key)->start_mark, full);
      continue;
    }
    apply_key(c, k, node_of(c, pr->value));
  }
}

static void apply_root(cfg_ctx *c, const yaml_node_t *root)
{
  for (yaml_node_pair_t *pr = root->data.mapping.pairs.start; pr < root->data.mapping.pairs.top;
       pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *sec = pair_key(c, root, pr, "");
    if (!sec) continue;
    yaml_node_t *kn = node_of(c, pr->key);
    if (section_index(sec) < 0) {
      char t[64];
      sanitize(sec, t, sizeof t);
      const char *s = cfg_suggest_in(sec, sections);
      const char *dot = strchr(sec, '.');
      if (!s && dot && cfg_find_key(sec)) {
        cfg_report(c, &kn->start_mark,
                   "unknown section '%s': write the key inside its section, '%.*s:' then '%s:'", t,
                   (int)(dot - sec), sec, dot + 1);
        continue;
      }
      if (!s && dot) s = cfg_suggest_key(sec);
      if (s)
        cfg_report(c, &kn->start_mark, "unknown section '%s', did you mean '%s'?", t, s);
      else
        cfg_report(c, &kn->start_mark,
                   "unknown section '%s', expected one of bearing, cage, lube, ges, ring, "
                   "operating, model, solver, steady, envelope, design, rotor, sensor",
                   t);
      continue;
    }
    if (strcmp(sec, "rotor") == 0) c->rotor_given = 1; /* even empty: check_rotor */
    if (strcmp(sec, "sensor") == 0) c->sensor_given = 1; /* even empty: check_sensor */
    apply_section(c, sec, node_of(c, pr->value));
  }
}

/* Line and column (0-based) of a byte offset, for reader errors. */
static yaml_mark_t mark_of_offset(const char *buf, size_t len, size_t off)
{
  yaml_mark_t m = {off, 0, 0};
  for (size_t i = 0; i < off && i < len; i++) {
    if (buf[i] == '\n') m.line++, m.column = 0;
    else m.column++;
  }
  return m;
}

static void report_parser_error(cfg_ctx *c, const yaml_parser_t *ps, const char *buf, size_t len,
                                const char *what)
{
  yaml_mark_t m = ps->problem_mark;
  if (ps->error == YAML_READER_ERROR) m = mark_of_offset(buf, len, ps->problem_offset);
  const char *problem = ps->problem ? ps->problem : "unknown problem";
  if (ps->error == YAML_MEMORY_ERROR) {
    gs_error_add(c->err, GS_ENOMEM, "%s: out of memory while parsing", c->file ? c->file : c->origin);
    c->nerr++;
    return;
  }
  if (ps->context)
    cfg_report(c, &m, "%ssyntax error: %s %s (line %lu)", what, problem, ps->context,
               (unsigned long)ps->context_mark.line + 1);
  else
    cfg_report(c, &m, "%ssyntax error: %s", what, problem);
}

/* Parse buf and apply it over c->p. */
static void load_text(cfg_ctx *c, const char *buf, size_t len)
{
  yaml_parser_t ps;
  yaml_document_t doc, extra;
  int have_doc = 0;
  /* depth and size caps before libyaml, whose time grows with depth^2 */
  {
    char why[200];
    unsigned long line, col;
    if (yaml_check_limits(buf, len, why, sizeof why, &line, &col) != 0) {
      yaml_mark_t m = {0, line, col};
      cfg_report(c, &m, "%s", why);
      return;
    }
  }
  if (!yaml_parser_initialize(&ps)) {
    gs_error_add(c->err, GS_ENOMEM, "%s: out of memory", c->file);
    c->nerr++;
    return;
  }
  yaml_parser_set_input_string(&ps, (const unsigned char *)buf, len);
  if (!yaml_parser_load(&ps, &doc)) {
    report_parser_error(c, &ps, buf, len, "");
    goto cleanup;
  }
  have_doc = 1;
  c->doc = &doc;
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root || is_null(root)) {
    yaml_mark_t m = {0, 0, 0};
    cfg_report(c, &m, "empty config, expected a mapping of sections");
    goto cleanup;
  }
  if (root->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(root, found, sizeof found);
    cfg_report(c, &root->start_mark, "expected a mapping of sections, found %s", found);
    goto cleanup;
  }
  apply_root(c, root);
  /* a second document is refused, not silently ignored */
  if (!yaml_parser_load(&ps, &extra)) {
    report_parser_error(c, &ps, buf, len, "");
  } else {
    yaml_node_t *r2 = yaml_document_get_root_node(&extra);
    if (r2) cfg_report(c, &r2->start_mark, "expected one YAML document, found a second one");
    yaml_document_delete(&extra);
  }
cleanup:
  if (have_doc) yaml_document_delete(&doc);
  c->doc = NULL;
  yaml_parser_delete(&ps);
}

/* ------------------------------------------------------------------------ */
/* --set                                                                    */
/* ------------------------------------------------------------------------ */

static void set_one(cfg_ctx *c, const char *assignment, const char *origin)
{
  snprintf(c->origin, sizeof c->origin, "%s %s", origin ? origin : "--set",
           assignment ? assignment : "(null)");
  const char *saved_file = c->file;
  c->file = NULL;
  yaml_parser_t ps;
  yaml_document_t doc;
  int have_parser = 0, have_doc = 0;
  const char *eq = assignment ? strchr(assignment, '=') : NULL;
  if (!eq) {
    cfg_report(c, NULL, "expected KEY=VALUE");
    goto cleanup;
  }
  const char *kb = assignment, *ke = eq;
  while (kb < ke && (*kb == ' ' || *kb == '\t')) kb++;
  while (ke > kb && (ke[-1] == ' ' || ke[-1] == '\t')) ke--;
  if (ke == kb || (size_t)(ke - kb) >= MAX_KEY) {
    cfg_report(c, NULL, "expected KEY=VALUE with a key of 1 to %d characters", MAX_KEY - 1);
    goto cleanup;
  }
  char key[MAX_KEY];
  memcpy(key, kb, (size_t)(ke - kb));
  key[ke - kb] = '\0';
  const cfg_key *k = cfg_find_key(key);
  int env = -1;
  for (int i = 0; cfg_envelope_keys[i]; i++)
    if (!strcmp(key, cfg_envelope_keys[i])) env = i;
  const int scen = !strcmp(key, "design.scenarios");
  const int frf = !strcmp(key, CFG_FRF_KEY);
  if (!k && env < 0 && !scen && !frf) {
    report_unknown_key(c, NULL, key);
    goto cleanup;
  }
  if (strncmp(key, "rotor.", 6) == 0) c->rotor_given = 1;
  if (strncmp(key, "sensor.", 7) == 0) c->sensor_given = 1;
  const char *val = eq + 1;
  {
    char why[200];
    unsigned long line, col;
    if (yaml_check_limits(val, strlen(val), why, sizeof why, &line, &col) != 0) {
      cfg_report(c, NULL, "value: %s", why);
      goto cleanup;
    }
  }
  if (!yaml_parser_initialize(&ps)) {
    gs_error_add(c->err, GS_ENOMEM, "%s: out of memory", c->origin);
    c->nerr++;
    goto cleanup;
  }
  have_parser = 1;
  yaml_parser_set_input_string(&ps, (const unsigned char *)val, strlen(val));
  if (!yaml_parser_load(&ps, &doc)) {
    report_parser_error(c, &ps, val, strlen(val), "value: ");
    goto cleanup;
  }
  have_doc = 1;
  c->doc = &doc;
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root) {
    char expect[200];
    if (k) cfg_expect_text(k, expect, sizeof expect);
    else snprintf(expect, sizeof expect, "a value");
    cfg_report(c, NULL, "%s: expected %s, found nothing", key, expect);
    goto cleanup;
  }
  if (k) apply_key(c, k, root);
  else if (scen) cfg_apply_scenarios(c, root);
  else if (frf) cfg_apply_frf(c, root);
  else if (env == 0) apply_points(c, root);
  else if (env == 1) apply_grid(c, root);
  else if (env == 2) apply_grid_axes(c, root, NULL, NULL);
  else apply_grid_axes(c, NULL, root, NULL);
cleanup:
  if (have_doc) yaml_document_delete(&doc);
  if (have_parser) yaml_parser_delete(&ps);
  c->doc = NULL;
  c->file = saved_file;
}

gs_status cfg_set(gs_params *p, const char *assignment, const char *origin, gs_error *err)
{
  gs_error_clear(err);
  cfg_ctx c = {.p = p, .err = err};
  set_one(&c, assignment, origin);
  return c.nerr ? (err ? err->code : GS_EINPUT) : GS_OK;
}

/* ------------------------------------------------------------------------ */
/* Loading                                                                  */
/* ------------------------------------------------------------------------ */

gs_status cfg_load_buffer(const char *name, const char *buf, size_t len,
                          const char *const *sets, int nsets, gs_params *p, gs_error *err)
{
  gs_error_clear(err);
  cfg_defaults(p);
  cfg_ctx c = {.p = p, .err = err, .file = name ? name : "(buffer)"};
  load_text(&c, buf ? buf : "", buf ? len : 0);
  for (int i = 0; i < nsets; i++) set_one(&c, sets[i], "--set");
  if (c.nerr == 0) cfg_check_all(&c, p);
  if (c.nerr == 0) cfg_check_scenarios(&c, p);
  if (c.nerr == 0) return GS_OK;
  return err ? err->code : GS_EINPUT;
}

/* path opened for reading, as a regular file only: a FIFO, a terminal or a
 * device would block fopen or fread (or never end).  Opened without
 * blocking (a FIFO with no writer would block in open(2) otherwise), the
 * very file opened fstat-ed (no race with a rename), then read normally.
 * NULL with *st set after reporting. */
static FILE *open_regular(const char *path, gs_status *st, gs_error *err)
{
  int fd = path ? open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY) : -1;
  if (fd < 0) {
    *st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path ? path : "(null)",
                       path ? strerror(errno) : "no file name");
    return NULL;
  }
  struct stat sb;
  if (fstat(fd, &sb) != 0) {
    *st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(errno));
    close(fd);
    return NULL;
  }
  if (S_ISDIR(sb.st_mode) || !S_ISREG(sb.st_mode)) {
    if (S_ISDIR(sb.st_mode))
      *st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(EISDIR));
    else
      *st = gs_error_set(err, GS_EINPUT, "%s: not a regular file (%s)", path,
                         S_ISFIFO(sb.st_mode)   ? "a named pipe"
                         : S_ISCHR(sb.st_mode)  ? "a character device"
                         : S_ISBLK(sb.st_mode)  ? "a block device"
                         : S_ISSOCK(sb.st_mode) ? "a socket"
                                                : "an unknown kind");
    close(fd);
    return NULL;
  }
  int fl = fcntl(fd, F_GETFL);
  if (fl >= 0) (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  FILE *f = fdopen(fd, "rb");
  if (!f) {
    *st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(errno));
    close(fd);
  }
  return f;
}

/* The whole of f (read from path) into *buf, NUL-terminated, of *len bytes,
 * at most MAX_FILE_BYTES; *buf is the caller's to free, on failure too. */
static gs_status read_whole(FILE *f, const char *path, char **buf, size_t *len, gs_error *err)
{
  size_t cap = 0;
  for (;;) {
    if (*len + 4096 + 1 > cap) {
      size_t ncap = cap ? 2 * cap : 65536;
      char *nb = gs_realloc(*buf, ncap);
      if (!nb) return gs_error_set(err, GS_ENOMEM, "%s: out of memory reading the config", path);
      *buf = nb;
      cap = ncap;
    }
    size_t got = fread(*buf + *len, 1, cap - *len - 1, f);
    *len += got;
    if (got == 0) break;
    if (*len > MAX_FILE_BYTES)
      return gs_error_set(err, GS_EINPUT, "%s: cannot read: larger than %u MiB", path,
                          MAX_FILE_BYTES >> 20);
  }
  if (ferror(f)) return gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(errno));
  (*buf)[*len] = '\0';
  return GS_OK;
}

gs_status cfg_load(const char *path, const char *const *sets, int nsets, gs_params *p,
                   gs_error *err)
{
  gs_error_clear(err);
  /* *p is defined whatever fails: a file that cannot be read leaves the
   * defaults, so no check that follows reports on unset values */
  cfg_defaults(p);
  gs_status st = GS_OK;
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_regular(path, &st, err);
  if (!f) return st;
  st = read_whole(f, path, &buf, &len, err);
  if (st == GS_OK) st = cfg_load_buffer(path, buf, len, sets, nsets, p, err);
  fclose(f);
  gs_free(buf);
  return st;
}

/* The plain scalar of node n, or NULL. */
static const char *scalar_of(const yaml_node_t *n)
{
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

int cfg_key_mark(const char *path, const char *key, unsigned long *line, unsigned long *col)
{
  const char *dot = key ? strchr(key, '.') : NULL;
  if (!path || !dot || strchr(dot + 1, '.')) return 0;
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  /* what the loader accepted already (cfg_load): the caps hold */
  yaml_parser_t ps;
  yaml_document_t doc;
  int found = 0;
  if (!yaml_parser_initialize(&ps)) {
    fclose(f);
    return 0;
  }
  yaml_parser_set_input_file(&ps, f);
  if (yaml_parser_load(&ps, &doc)) {
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    const size_t sl = (size_t)(dot - key);
    if (root && root->type == YAML_MAPPING_NODE)
      for (yaml_node_pair_t *a = root->data.mapping.pairs.start;
           !found && a < root->data.mapping.pairs.top; a++) {
        const char *sec = scalar_of(yaml_document_get_node(&doc, a->key));
        yaml_node_t *sv = yaml_document_get_node(&doc, a->value);
        if (!sec || strlen(sec) != sl || strncmp(sec, key, sl) != 0 || !sv ||
            sv->type != YAML_MAPPING_NODE)
          continue;
        for (yaml_node_pair_t *b = sv->data.mapping.pairs.start; b < sv->data.mapping.pairs.top; b++) {
          const char *k = scalar_of(yaml_document_get_node(&doc, b->key));
          yaml_node_t *vn = yaml_document_get_node(&doc, b->value);
          if (k && vn && strcmp(k, dot + 1) == 0) {
            *line = (unsigned long)vn->start_mark.line + 1;
            *col = (unsigned long)vn->start_mark.column + 1;
            found = 1;
            break;
          }
        }
      }
    yaml_document_delete(&doc);
  }
  yaml_parser_delete(&ps);
  fclose(f);
  return found;
}
