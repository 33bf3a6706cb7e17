/* test_base.c - the base layer: GS_FAIL records where an error arose and
 * leaves the message as gs_error_set() writes it; the allocation wrapper
 * passes through (release build) or counts (GS_FAULT build); the unit
 * factors are the doubles the config and the output were written with. */
#include "base/alloc.h"
#include "base/err.h"
#include "base/units.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

static gs_status fail_here(gs_error *e, int n)
{
  return GS_FAIL(e, GS_EINPUT, "bad n = %d", n);
}

Test(base_err, fail_records_function_file_line)
{
  gs_error e;
  gs_error_clear(&e);
  cr_assert_null(e.func);
  cr_assert_eq(fail_here(&e, 37), GS_EINPUT);
  cr_assert_eq(e.code, GS_EINPUT);
  cr_assert_str_eq(e.msg, "bad n = 37");
  cr_assert_eq(e.nlines, 1);
  cr_assert_str_eq(e.func, "fail_here");
  cr_assert(strstr(e.file, "test_base.c") != NULL, "%s", e.file);
  cr_assert_gt(e.line, 0);
  /* gs_error_set writes the same text and no location; clear resets it */
  cr_assert_eq(gs_error_set(&e, GS_EIO, "bad n = %d", 37), GS_EIO);
  cr_assert_str_eq(e.msg, "bad n = 37");
  cr_assert_null(e.func);
  cr_assert_eq(e.line, 0);
  cr_assert_eq(fail_here(NULL, 1), GS_EINPUT); /* NULL error: code only */
}

Test(base_alloc, wrapper_allocates_and_counts)
{
  const long c0 = gs_alloc_count();
  double *a = gs_malloc(7 * sizeof *a);
  double *b = gs_calloc(11, sizeof *b);
  cr_assert_not_null(a);
  cr_assert_not_null(b);
  for (int i = 0; i < 11; i++) cr_assert_eq(b[i], 0.0);
  double *c = gs_realloc(a, 13 * sizeof *c);
  cr_assert_not_null(c);
#ifdef GS_FAULT
  cr_assert_eq(gs_alloc_count(), c0 + 3);
#else
  cr_assert_eq(c0, -1);
  cr_assert_eq(gs_alloc_count(), -1);
#endif
  gs_free(c);
  gs_free(b);
  gs_free(NULL);
}

Test(base_units, factors)
{
  cr_assert_eq(GS_PI, M_PI);
  cr_assert_eq(GS_RPM_PER_RAD_S, 60.0 / (2.0 * M_PI)); /* 60/(2 pi) = 30/pi exactly */
  cr_assert_eq(GS_RPM, 2.0 * M_PI / 60.0);             /* 2 pi/60 = pi/30 exactly */
  cr_assert_eq(GS_DEG_PER_RAD, 180.0 / M_PI);
  cr_assert_float_eq(0.0416261026 * GS_DEG_PER_RAD, 2.385, 1e-8);
  cr_assert_float_eq(3000.0 * GS_RPM, 314.159265358979, 1e-9);
  cr_assert_float_eq(2.385 * GS_DEG, 0.0416261026, 1e-10);
  cr_assert_eq(1.0 / GS_MPA, 1e-6);
}
