/* util.c - monotonic clock and FNV-1a hash (see util.h). */
#include "base/util.h"

#include <stdio.h>
#include <string.h>

#include <time.h>

double gs_monotonic_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

unsigned long long gs_fnv1a(unsigned long long h, const void *data, size_t n)
{
  const unsigned char *b = data;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ULL;
  }
  return h;
}

size_t gs_edit_distance(const char *a, const char *b)
{
  size_t la = strlen(a), lb = strlen(b);
  if (la > GS_EDIT_MAX) la = GS_EDIT_MAX;
  if (lb > GS_EDIT_MAX) lb = GS_EDIT_MAX;
  size_t row[GS_EDIT_MAX + 1];
  for (size_t j = 0; j <= lb; j++) row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t best = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < best) best = up + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

const char *gs_count_words(int n, char *b, size_t size)
{
  static const char *const w[] = {"zero", "one", "two",   "three",  "four",  "five",  "six",
                                  "seven", "eight", "nine", "ten", "eleven", "twelve"};
  if (n >= 0 && n <= 12) snprintf(b, size, "%s", w[n]);
  else snprintf(b, size, "%d", n);
  return b;
}

const char *gs_plural(long n)
{
  return n == 1 ? "" : "s";
}
