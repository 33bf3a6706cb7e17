/*
 * breakeven.c - the break-even support damping of a verdict (breakeven.h).
 */
#include "optim/breakeven.h"

#include "base/alloc.h"
#include "optim/verdict.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int sign_of(double d) { return d > 0.0 ? 1 : d < 0.0 ? -1 : 0; }

/* The zero of the line through (ln a, da) and (ln b, db), da db < 0. */
static double line_zero(double a, double da, double b, double db)
{
  const double la = log(a), lb = log(b);
  const double z = exp(la + (lb - la) * da / (da - db));
  return fmin(fmax(z, a), b);
}

gs_status breakeven_search(int n, const double *zeta0, const double *d0, double lo, double hi,
                           double tol, breakeven_fn fn, void *ctx, breakeven *out, int *batches,
                           gs_error *err)
{
  if (batches) *batches = 0;
  if (n <= 0) return GS_OK;
  if (!(lo > 0.0) || !(hi > lo) || !isfinite(hi) || !(tol > 0.0))
    return GS_FAIL(err, GS_EINPUT,
                   "break-even damping: expected 0 < damping_low < damping_high and a "
                   "tolerance > 0, found %g, %g, %g", lo, hi, tol);
  gs_status st = GS_OK;
  int *item = gs_malloc((size_t)(2 * n) * sizeof *item);
  double *zeta = gs_malloc((size_t)(2 * n) * sizeof *zeta);
  double *diff = gs_malloc((size_t)(2 * n) * sizeof *diff);
  /* the open bracket of each item: a < b, D(a) and D(b) of opposite sign */
  double *a = gs_malloc((size_t)n * sizeof *a), *b = gs_malloc((size_t)n * sizeof *b);
  double *da = gs_malloc((size_t)n * sizeof *da), *db = gs_malloc((size_t)n * sizeof *db);
  if (!item || !zeta || !diff || !a || !b || !da || !db) {
    st = GS_FAIL(err, GS_ENOMEM, "break-even damping: out of memory");
    goto cleanup;
  }
  for (int i = 0; i < n; i++) {
    out[i] = (breakeven){.state = BREAKEVEN_NOT_RUN, .zeta_low = lo, .zeta_high = hi,
                         .d_low = (double)NAN, .d_high = (double)NAN, .zeta = (double)NAN,
                         .bracket_lo = (double)NAN, .bracket_hi = (double)NAN,
                         .d_bracket_lo = (double)NAN, .d_bracket_hi = (double)NAN,
                         .failed_zeta = (double)NAN};
    item[2 * i] = item[2 * i + 1] = i;
    zeta[2 * i] = lo;
    zeta[2 * i + 1] = hi;
  }
  if (batches) (*batches)++;
  if ((st = fn(ctx, 2 * n, item, zeta, diff, err)) != GS_OK) goto cleanup;
  for (int i = 0; i < n; i++) {
    breakeven *o = &out[i];
    o->evaluations = 2;
    o->d_low = diff[2 * i];
    o->d_high = diff[2 * i + 1];
    a[i] = b[i] = (double)NAN;
    if (!isfinite(o->d_low) || !isfinite(o->d_high)) {
      o->state = BREAKEVEN_FAILED;
      o->failed_zeta = isfinite(o->d_low) ? hi : lo;
      continue;
    }
    const int sl = sign_of(o->d_low), sh = sign_of(o->d_high);
    const int has0 = zeta0 && d0 && zeta0[i] > lo && zeta0[i] < hi && isfinite(d0[i]);
    if (sl * sh > 0 || sl == 0 || sh == 0) {
      /* one sign at both ends (an exact zero at an end counts as no
       * crossing inside: the range's end is then the break-even at best) */
      o->state = BREAKEVEN_NONE;
      o->inner_change = has0 && sign_of(d0[i]) * sl < 0;
      continue;
    }
    o->state = BREAKEVEN_FOUND;
    a[i] = lo;
    da[i] = o->d_low;
    b[i] = hi;
    db[i] = o->d_high;
    if (has0 && sign_of(d0[i]) != 0) {
      if (sign_of(d0[i]) == sl) {
        a[i] = zeta0[i];
        da[i] = d0[i];
      } else {
        b[i] = zeta0[i];
        db[i] = d0[i];
      }
    }
  }
  for (;;) {
    int m = 0;
    for (int i = 0; i < n; i++)
      if (out[i].state == BREAKEVEN_FOUND && b[i] / a[i] > 1.0 + tol) {
        item[m] = i;
        zeta[m++] = sqrt(a[i] * b[i]);
      }
    if (m == 0) break;
    if (batches) (*batches)++;
    if ((st = fn(ctx, m, item, zeta, diff, err)) != GS_OK) goto cleanup;
    for (int k = 0; k < m; k++) {
      const int i = item[k];
      out[i].evaluations++;
      if (!isfinite(diff[k])) {
        out[i].state = BREAKEVEN_FAILED;
        out[i].failed_zeta = zeta[k];
      } else if (sign_of(diff[k]) == sign_of(da[i])) {
        a[i] = zeta[k];
        da[i] = diff[k];
      } else {
        b[i] = zeta[k];
        db[i] = diff[k];
      }
    }
  }
  for (int i = 0; i < n; i++) {
    breakeven *o = &out[i];
    if (o->state != BREAKEVEN_FOUND) continue;
    o->bracket_lo = a[i];
    o->bracket_hi = b[i];
    o->d_bracket_lo = da[i];
    o->d_bracket_hi = db[i];
    o->sign_below = sign_of(da[i]);
    /* D(b) may be exactly 0 (a crossing at the midpoint): zeta* = b */
    o->zeta = db[i] == 0.0 ? b[i] : line_zero(a[i], da[i], b[i], db[i]);
  }
cleanup:
  gs_free(item);
  gs_free(zeta);
  gs_free(diff);
  gs_free(a);
  gs_free(b);
  gs_free(da);
  gs_free(db);
  return st;
}

const char *breakeven_state_name(breakeven_state s)
{
  switch (s) {
  case BREAKEVEN_FOUND: return "found";
  case BREAKEVEN_NONE: return "none";
  case BREAKEVEN_FAILED: return "failed";
  default: return "not_run";
  }
}

void breakeven_phrase(const breakeven *b, double scatter_dB, char *buf, size_t len)
{
  switch (b->state) {
  case BREAKEVEN_FOUND: {
    /* the word above zeta*: D's sign there, if the high end resolves it */
    const verdict_kind above = verdict_classify(b->d_high, scatter_dB);
    const verdict_kind want = b->sign_below > 0 ? VERDICT_QUIETER : VERDICT_LOUDER;
    if (above == want)
      snprintf(buf, len, "%s above a support damping ratio of %.2g", verdict_word(want), b->zeta);
    else
      snprintf(buf, len, "D crosses zero at a support damping ratio of %.2g, and is within "
                         "the scatter at %.3g", b->zeta, b->zeta_high);
    break;
  }
  case BREAKEVEN_NONE: {
    const verdict_kind kl = verdict_classify(b->d_low, scatter_dB);
    const verdict_kind kh = verdict_classify(b->d_high, scatter_dB);
    const int n = kl == kh && kl != VERDICT_SAME
                      ? snprintf(buf, len, "%s over the whole support damping range %.3g-%.3g",
                                 verdict_word(kl), b->zeta_low, b->zeta_high)
                      : snprintf(buf, len, "no break-even over the support damping range "
                                           "%.3g-%.3g (%s at %.3g, %s at %.3g)",
                                 b->zeta_low, b->zeta_high, verdict_word(kl), b->zeta_low,
                                 verdict_word(kh), b->zeta_high);
    if (b->inner_change && n > 0 && (size_t)n < len)
      snprintf(buf + n, len - (size_t)n, ", but D has the other sign at the assumed damping "
                                          "(two crossings in between)");
    break;
  }
  case BREAKEVEN_FAILED:
    snprintf(buf, len, "no break-even: not comparable at a support damping ratio of %.3g "
                       "(a run is not steady)", b->failed_zeta);
    break;
  default: snprintf(buf, len, "break-even damping not searched"); break;
  }
}

void breakeven_words(const breakeven *b, double scatter_dB, char *buf, size_t len)
{
  char ph[320];
  breakeven_phrase(b, scatter_dB, ph, sizeof ph);
  if (b->state == BREAKEVEN_FOUND)
    snprintf(buf, len, "%s (D = L_GES - L_rigid %+.2f dB at %.3g, %+.2f dB at %.3g; bracket "
                       "%.4g-%.4g after %d runs)", ph, b->d_low, b->zeta_low, b->d_high,
             b->zeta_high, b->bracket_lo, b->bracket_hi, b->evaluations);
  else if (b->state == BREAKEVEN_NONE)
    snprintf(buf, len, "%s (D = L_GES - L_rigid %+.2f dB at %.3g, %+.2f dB at %.3g)", ph,
             b->d_low, b->zeta_low, b->d_high, b->zeta_high);
  else
    snprintf(buf, len, "%s", ph);
}
