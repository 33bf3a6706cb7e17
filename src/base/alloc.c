/* alloc.c - the allocation wrapper and its fault injection (see alloc.h). */
#include "base/alloc.h"

#include <stdlib.h>

#ifdef GS_FAULT
#include <stdatomic.h>

static atomic_long alloc_count;

/* True when this allocation is the one GS_FAULT_AT names.  The variable is
 * read on every call (getenv does not allocate), so no initialisation
 * order or lock is needed; the fault build is not timed. */
static int fault_now(void)
{
  const long k = atomic_fetch_add(&alloc_count, 1) + 1;
  const char *s = getenv("GS_FAULT_AT");
  if (!s || !*s) return 0;
  char *end = NULL;
  const long at = strtol(s, &end, 10);
  return *end == '\0' && at >= 1 && k == at;
}

long gs_alloc_count(void) { return atomic_load(&alloc_count); }
#else
static int fault_now(void) { return 0; }

long gs_alloc_count(void) { return -1; }
#endif

void *gs_malloc(size_t n) { return fault_now() ? NULL : malloc(n); }

void *gs_calloc(size_t count, size_t size) { return fault_now() ? NULL : calloc(count, size); }

void *gs_realloc(void *p, size_t n) { return fault_now() ? NULL : realloc(p, n); }

void gs_free(void *p) { free(p); }
