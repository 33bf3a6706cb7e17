/*
 * study_impl.h - what the study files share; private to studies/ (the
 * public contract is study.h).
 *
 *   engine.c       requests by study hash -> the point service (optim/points.h)
 *   sweep.c        --vary parsing and the parameter sweep
 *   envelope.c     level over load x speed on both supports
 *   robust.c       tolerance Monte Carlo and the study objective
 *   sensitivity.c  Morris elementary effects and central differences
 *   sampling.c     random numbers, Latin hypercube, normal quantile, stats
 *   output.c       the helpers below: every study output is written
 *                  atomically (src/io/fileio.h), numbers with 10
 *                  significant digits, a non-finite number as an empty
 *                  CSV cell or JSON null
 */
#ifndef GS_STUDY_IMPL_H
#define GS_STUDY_IMPL_H

#include "studies/study.h"
#include "io/fileio.h"

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

/* --- output.c ----------------------------------------------------------- */

/* ",v" (",%.10g"), or "," when v is not finite. */
void study_csv_num(FILE *f, double v);
/* ",\"s\"" with quotes doubled and line breaks as spaces. */
void study_csv_text(FILE *f, const char *s);
/* Open DIR/NAME for an atomic write (path receives it, size bytes); the
 * stream, or NULL with err set.  study_close_out commits it. */
FILE *study_open_out(const char *dir, const char *name, char *path, size_t size,
                     fileio_atomic **a, gs_error *err);
gs_status study_close_out(fileio_atomic *a, gs_error *err);
/* json_real(v), or json_null() when v is not finite (new reference). */
json_t *study_json_num(double v);
/* "ges" or "rigid". */
const char *study_support_name(int s);
/* Why an answered request has no level ("" when steady), into out. */
void study_req_reason(const study_req *q, char *out, size_t size);
/* Level / housing level of a request, dB, NaN unless answered and steady. */
double study_req_level(const study_req *q);
double study_req_housing(const study_req *q);

/* --- sampling.c --------------------------------------------------------- */

/* qsort comparison of doubles, ascending. */
int study_cmp_double(const void *a, const void *b);

#endif
