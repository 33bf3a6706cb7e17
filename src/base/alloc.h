/*
 * alloc.h - gesopt's own allocations go through these four functions.
 *
 * In the release build they are malloc, calloc, realloc and free, nothing
 * more.  Built with -DGS_FAULT they also count: when the environment
 * variable GS_FAULT_AT=k (k >= 1) is set, the k-th allocation of the
 * process (gs_malloc, gs_calloc or gs_realloc, counted from 1 across all
 * threads) returns NULL as if memory had run out, and every other one
 * succeeds.  A driver runs a command once with GS_FAULT_AT unset, reads
 * gs_alloc_count() (the front end reports it), then once for every k in
 * 1..N: each run must end with a clean GS_ENOMEM error and free everything
 * (LeakSanitizer), as Lua's ltests.h does with its failing allocator.
 *
 * Memory that a library allocates (SUNDIALS, FFTW, jansson, strdup) is
 * released with that library's function or free(), never gs_free().
 */
#ifndef GS_ALLOC_H
#define GS_ALLOC_H

#include <stddef.h>

/* malloc(n); NULL when out of memory (or the injected fault). */
void *gs_malloc(size_t n);

/* calloc(count, size): zeroed; NULL when out of memory. */
void *gs_calloc(size_t count, size_t size);

/* realloc(p, n); on NULL, p is still valid and still owned by the caller. */
void *gs_realloc(void *p, size_t n);

/* free(p); p NULL is a no-op. */
void gs_free(void *p);

/* Allocations made so far in this process (GS_FAULT build; the failed one
 * counted), -1 in the release build, which does not count. */
long gs_alloc_count(void);

#endif
