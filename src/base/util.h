/*
 * util.h - small helpers several modules share: a monotonic wall clock
 * (timings in results and progress lines), the FNV-1a 64-bit hash (model
 * hashes of configs, design keys of studies, fingerprints of store files in
 * reports) and an edit distance (suggestions).  Pure, thread-safe, no
 * allocation.
 */
#ifndef GS_UTIL_H
#define GS_UTIL_H

#include <stddef.h>

#define GS_FNV_OFFSET 14695981039346656037ULL /* FNV-1a 64 offset basis */

/* Seconds on CLOCK_MONOTONIC (only differences mean anything). */
double gs_monotonic_s(void);

/* FNV-1a 64 of n bytes, continuing from h (start with GS_FNV_OFFSET). */
unsigned long long gs_fnv1a(unsigned long long h, const void *data, size_t n);

/* Levenshtein distance of a and b (each taken to its first
 * GS_EDIT_MAX characters): the "did you mean" of config keys and commands. */
#define GS_EDIT_MAX 128
size_t gs_edit_distance(const char *a, const char *b);

/* n in words for 0 <= n <= 12 ("six"), else its digits, into b (size >= 12);
 * returns b: counts in sentences that follow a table (the model forms). */
const char *gs_count_words(int n, char *b, size_t size);

/* "s" unless n is 1: "%d point%s", n, gs_plural(n). */
const char *gs_plural(long n);

#endif
