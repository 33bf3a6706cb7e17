/*
 * yaml_limits.h - bounds on a config document checked BEFORE libyaml sees
 * it.
 *
 * libyaml's parse time grows with the square of the nesting depth (its
 * scanner walks the stack of possible simple keys, one per flow level, at
 * every token): a 200 kB line of 100000 '[' took 50 s.  A config is a
 * mapping of sections of scalars, with lists two or three levels deep
 * (envelope.grid, envelope.points), so a depth of YAML_MAX_DEPTH flow
 * levels is far beyond any real config, and a document of YAML_MAX_BYTES
 * far beyond its size (configs/default.yaml, every key commented, is
 * about 20 kB).  The scan is linear: flow brackets outside quoted scalars
 * and comments are counted, and the first one past the cap is reported as
 * file:line:col.  Brackets inside plain scalars are counted too (an
 * overestimate; no config key holds such a scalar), and block nesting is
 * bounded by the size cap and indentation.
 */
#ifndef GS_YAML_LIMITS_H
#define GS_YAML_LIMITS_H

#include <stddef.h>

#define YAML_MAX_DEPTH 32
#define YAML_MAX_BYTES (1u << 20)

/* 0 when buf is within the caps; else -1 with the reason in why (size
 * bytes) and its 0-based line and column in *line, *col, for the caller's
 * "name:line:col: why". */
int yaml_check_limits(const char *buf, size_t len, char *why, size_t size, unsigned long *line,
                      unsigned long *col);

#endif
