/* version.c - gs_version / gs_commit (version.h). */
#include "base/version.h"

#ifndef GESOPT_COMMIT
#define GESOPT_COMMIT "unknown"
#endif

const char *gs_version(void) { return GESOPT_VERSION; }
const char *gs_commit(void) { return GESOPT_COMMIT; }
