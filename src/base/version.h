/*
 * version.h - the program's version and the commit it was built from, for
 * --version, the man page and the provenance of every output (log.txt,
 * report.html).  GESOPT_COMMIT is set by the Makefile for version.c only
 * (`git describe --always --dirty`, "unknown" outside a checkout), so a
 * new commit rebuilds one file.
 */
#ifndef GS_VERSION_H
#define GS_VERSION_H

#define GESOPT_VERSION "0.1.0"

/* "0.1.0" */
const char *gs_version(void);

/* The commit ("30bd2e3", "30bd2e3-dirty", or "unknown"). */
const char *gs_commit(void);

#endif
