/*
 * verdict.c - level differences in words, exploration coverage (verdict.h).
 */
#include "optim/verdict.h"

#include "base/alloc.h"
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
  case VERDICT_SAME: return "no_difference";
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
    snprintf(buf, len, "no difference from %s beyond the level's scatter (%+.2f dB, scatter "
             "%.2f dB)", what, diff_dB, scatter_dB);
    break;
  case VERDICT_NA:
    snprintf(buf, len, "not available against %s (a run failed)", what);
    break;
  }
  return k;
}

double verdict_level_scatter(double scatter_cfg, double window_cfg, double window)
{
  if (!(window > 0.0) || !(window_cfg > 0.0)) return scatter_cfg;
  return scatter_cfg * sqrt(window_cfg / window);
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
