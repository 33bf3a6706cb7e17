/*
 * verdict.c - level differences in words, exploration coverage (verdict.h).
 */
#include "optim/verdict.h"

#include "base/alloc.h"
#include "base/units.h"
#include "io/config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

verdict_kind verdict_classify(double diff_dB, double scatter_dB)
{
  if (!isfinite(diff_dB)) return VERDICT_NA;
  if (diff_dB < -scatter_dB) return VERDICT_QUIETER;
  if (diff_dB > scatter_dB) return VERDICT_LOUDER;
  return VERDICT_SAME;
}

const char *verdict_name(verdict_kind k)
{
  switch (k) {
  case VERDICT_QUIETER: return "quieter";
  case VERDICT_LOUDER: return "louder";
  case VERDICT_SAME: return "indistinguishable";
  case VERDICT_NA: break;
  }
  return "not_available";
}

verdict_kind verdict_words(double diff_dB, double scatter_dB, const char *what, char *buf,
                           size_t len)
{
  verdict_kind k = verdict_classify(diff_dB, scatter_dB);
  switch (k) {
  case VERDICT_QUIETER:
    snprintf(buf, len, "quieter than %s by %.2f dB", what, -diff_dB);
    break;
  case VERDICT_LOUDER:
    snprintf(buf, len, "louder than %s by %.2f dB", what, diff_dB);
    break;
  case VERDICT_SAME:
    snprintf(buf, len, "indistinguishable from %s (%+.2f dB, within the %.2f dB scatter of a "
             "difference)", what, diff_dB, scatter_dB);
    break;
  case VERDICT_NA:
    snprintf(buf, len, "not comparable with %s (a level is missing: a run failed or was not made)", what);
    break;
  }
  return k;
}

double verdict_level_scatter(double scatter_cfg, double window_cfg, double window)
{
  if (!(window > 0.0) || !(window_cfg > 0.0)) return scatter_cfg;
  return scatter_cfg * sqrt(window_cfg / window);
}

double verdict_difference_scatter(double level_scatter_cfg, double window)
{
  return sqrt(2.0) * verdict_level_scatter(level_scatter_cfg, VERDICT_REF_WINDOW, window);
}

void verdict_make(double diff_dB, double scatter_dB, const char *what, verdict *v)
{
  v->difference_dB = diff_dB;
  v->scatter_dB = scatter_dB;
  v->kind = verdict_words(diff_dB, scatter_dB, what, v->words, sizeof v->words);
}

static json_t *vnum(double x)
{
  return isfinite(x) ? json_real(x) : json_null();
}

json_t *verdict_json(const verdict *v)
{
  json_t *o = json_object();
  if (!o) return NULL;
  if (json_object_set_new(o, "kind", json_string(verdict_name(v->kind))) ||
      json_object_set_new(o, "words", json_string(v->words)) ||
      json_object_set_new(o, "difference_dB", vnum(v->difference_dB)) ||
      json_object_set_new(o, "scatter_dB", vnum(v->scatter_dB))) {
    json_decref(o);
    return NULL;
  }
  return o;
}

verdict_kind verdict_kind_from_name(const char *name)
{
  const verdict_kind all[] = {VERDICT_QUIETER, VERDICT_LOUDER, VERDICT_SAME};
  for (size_t i = 0; name && i < sizeof all / sizeof all[0]; i++)
    if (!strcmp(name, verdict_name(all[i]))) return all[i];
  if (name && !strcmp(name, "no_difference")) return VERDICT_SAME; /* before issue 37 */
  return VERDICT_NA;
}

int verdict_from_json(const json_t *o, verdict *v)
{
  const json_t *w = json_object_get(o, "words");
  if (!json_is_string(w)) return 0;
  snprintf(v->words, sizeof v->words, "%s", json_string_value(w));
  const json_t *k = json_object_get(o, "kind"), *d = json_object_get(o, "difference_dB"),
               *s = json_object_get(o, "scatter_dB");
  v->difference_dB = json_is_number(d) ? json_number_value(d) : (double)NAN;
  v->scatter_dB = json_is_number(s) ? json_number_value(s) : (double)NAN;
  v->kind = json_is_string(k) ? verdict_kind_from_name(json_string_value(k))
                              : verdict_classify(v->difference_dB, v->scatter_dB);
  return 1;
}

void verdict_count_words(const verdict_kind *k, int n, const char *what, char *buf, size_t len)
{
  int c[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; i++)
    if (k[i] >= VERDICT_NA && k[i] <= VERDICT_SAME) c[k[i]]++;
  int at = snprintf(buf, len, "quieter than the rigid support under %d of %d %s", c[VERDICT_QUIETER],
                    n, what);
  const char *sep = " (";
  const struct { verdict_kind k; const char *w; } rest[] = {
    {VERDICT_LOUDER, "louder"}, {VERDICT_SAME, "indistinguishable"}, {VERDICT_NA, "not comparable"}};
  for (size_t i = 0; i < sizeof rest / sizeof rest[0]; i++) {
    if (!c[rest[i].k] || at < 0 || (size_t)at >= len) continue;
    at += snprintf(buf + at, len - (size_t)at, "%s%s under %d", sep, rest[i].w, c[rest[i].k]);
    sep = ", ";
  }
  if (at >= 0 && (size_t)at < len && sep[0] == ',') snprintf(buf + at, len - (size_t)at, ")");
}

const char *verdict_word(verdict_kind k)
{
  return k == VERDICT_QUIETER  ? "quieter"
         : k == VERDICT_LOUDER ? "louder"
         : k == VERDICT_SAME   ? "indistinguishable"
                               : "not available";
}

int verdict_disagreement(verdict_kind ref, int n, const verdict_kind *k, const double *diff,
                         const char *const *names, const char *const *notes,
                         const char *na_word, char *buf, size_t len)
{
  int agree = 0;
  size_t used = 0;
  if (len) buf[0] = '\0';
  for (int i = 0; i < n; i++) {
    if (k[i] == ref) {
      agree++;
      continue;
    }
    if (used + 1 >= len) continue;
    int m = isfinite(diff[i])
                ? snprintf(buf + used, len - used, "%s%s %s (%+.2f dB)", used ? "; " : "",
                           names[i], verdict_word(k[i]), diff[i])
                : snprintf(buf + used, len - used, "%s%s %s", used ? "; " : "", names[i], na_word);
    if (m > 0) used += (size_t)m < len - used ? (size_t)m : len - used - 1;
    if (notes && notes[i] && notes[i][0] && used + 1 < len) {
      m = snprintf(buf + used, len - used, " %s", notes[i]);
      if (m > 0) used += (size_t)m < len - used ? (size_t)m : len - used - 1;
    }
  }
  return agree;
}

static const char *const var_name[OPT_NVAR] = {"n", "H", "H'", "alpha"};
static const char *const fix_key[OPT_NVAR] = {"design.fix_n", "design.fix_H", "design.fix_Hp",
                                              "design.fix_alpha"};

int verdict_coverage(const opt_space *s, const opt_design *d, int count, char *buf, size_t len)
{
  int unexplored = 0;
  size_t at = 0;
  buf[0] = '\0';
  for (int v = 0; v < OPT_NVAR; v++) {
    char part[160];
    if (s->fixed[v]) {
      snprintf(part, sizeof part, "%s fixed (%s or equal bounds)", var_name[v], fix_key[v]);
    } else if (v == OPT_N) {
      int N = (int)(s->hi[OPT_N] - s->lo[OPT_N]) + 1;
      int *seen = gs_calloc((size_t)N, sizeof *seen);
      int distinct = 0;
      for (int i = 0; seen && i < count; i++) {
        int k = d[i].n - (int)s->lo[OPT_N];
        if (k >= 0 && k < N && !seen[k]) {
          seen[k] = 1;
          distinct++;
        }
      }
      gs_free(seen);
      if (distinct <= 1) unexplored++;
      snprintf(part, sizeof part, "n %d of %d values%s", distinct, N,
               distinct <= 1 ? " (UNEXPLORED: one n only)" : "");
    } else {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (int i = 0; i < count; i++) {
        double x = design_get(&d[i], v);
        if (x < lo) lo = x;
        if (x > hi) hi = x;
      }
      double w = s->hi[v] - s->lo[v];
      double f = count > 0 && w > 0.0 ? (hi - lo) / w : 0.0;
      int bad = f < VERDICT_MIN_SPREAD;
      unexplored += bad;
      snprintf(part, sizeof part, "%s over %.0f%% of its range%s", var_name[v], 100.0 * f,
               bad ? (f == 0.0 ? " (UNEXPLORED: never moved)" : " (UNEXPLORED: hardly moved)")
                   : "");
    }
    int k = snprintf(buf + at, len > at ? len - at : 0, "%s%s", at ? "; " : "", part);
    if (k > 0) at += (size_t)k;
    if (at >= len) break;
  }
  return unexplored;
}

int verdict_at_bound(const opt_space *s, const opt_design *d, verdict_bound *b)
{
  static const char *const units[OPT_NVAR] = {"", "mm", "mm", "deg"};
  static const double scale[OPT_NVAR] = {1.0, 1e3, 1e3, 180.0 / GS_PI};
  static const char *const keys[OPT_NVAR][2] = {{"design.n_min", "design.n_max"},
                                                {"design.H_min_mm", "design.H_max_mm"},
                                                {"design.Hp_min_mm", "design.Hp_max_mm"},
                                                {"design.alpha_min_deg", "design.alpha_max_deg"}};
  int m = 0;
  for (int v = 0; v < OPT_NVAR; v++) {
    if (s->fixed[v]) continue;
    const double x = design_get(d, v), w = s->hi[v] - s->lo[v];
    if (!(w > 0.0)) continue;
    const double tol = v == OPT_N ? 0.5 : VERDICT_BOUND_FRAC * w;
    int side = x - s->lo[v] <= tol ? -1 : s->hi[v] - x <= tol ? 1 : 0;
    if (!side) continue;
    b[m++] = (verdict_bound){.var = v, .side = side, .value = x * scale[v],
                             .bound = (side < 0 ? s->lo[v] : s->hi[v]) * scale[v],
                             .name = var_name[v], .unit = units[v],
                             .key = keys[v][side < 0 ? 0 : 1]};
  }
  return m;
}

void verdict_bound_words(const verdict_bound *b, char *buf, size_t len)
{
  const char *side = b->side < 0 ? "lower" : "upper";
  if (b->var == OPT_N)
    snprintf(buf, len, "n = %.0f is the %s bound: widen %s to look further", b->value, side, b->key);
  else
    snprintf(buf, len, "%s = %.4g %s is at the %s bound %.4g %s: widen %s to look further", b->name,
             b->value, b->unit, side, b->bound, b->unit, b->key);
}

int verdict_caution(const gs_params *p, char *buf, size_t len)
{
  gs_params *d = gs_malloc(sizeof *d);
  if (len) buf[0] = '\0';
  if (!d) return 0;
  cfg_defaults(d);
  char part[4][96];
  int n = 0;
  if (p->model.slices < d->model.slices)
    snprintf(part[n++], sizeof part[0], "%d slices against %d", p->model.slices, d->model.slices);
  if (p->steady.measure_revolutions < d->steady.measure_revolutions)
    snprintf(part[n++], sizeof part[0], "a %.4g-revolution window against %.4g",
             p->steady.measure_revolutions, d->steady.measure_revolutions);
  if (p->solver.rtol > d->solver.rtol)
    snprintf(part[n++], sizeof part[0], "rtol %.3g against %.3g", p->solver.rtol, d->solver.rtol);
  if (p->steady.sample_rate < d->steady.sample_rate)
    snprintf(part[n++], sizeof part[0], "a sample rate of %.4g Hz against %.4g Hz",
             p->steady.sample_rate, d->steady.sample_rate);
  gs_free(d);
  if (!n) return 0;
  size_t at = 0;
  int k = snprintf(buf, len, "coarser than the converged defaults (");
  if (k > 0) at = (size_t)k;
  for (int i = 0; i < n && at < len; i++) {
    k = snprintf(buf + at, len - at, "%s%s", i ? ", " : "", part[i]);
    if (k > 0) at += (size_t)k;
  }
  if (at < len)
    snprintf(buf + at, len - at, "): the level may move by more than the scatter; check it with "
             "`gesopt simulate FILE --convergence` or rerun at the defaults");
  return n;
}
