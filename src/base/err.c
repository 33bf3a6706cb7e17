/* err.c - the project's error value (see err.h). */
#include "base/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void gs_error_clear(gs_error *e)
{
  if (!e) return;
  e->code = GS_OK;
  e->nlines = 0;
  e->func = NULL;
  e->file = NULL;
  e->line = 0;
  e->msg[0] = '\0';
}

static void append_v(gs_error *e, const char *fmt, va_list ap)
{
  size_t len = strlen(e->msg);
  if (len > 0 && len + 1 < sizeof e->msg) {
    e->msg[len++] = '\n';
    e->msg[len] = '\0';
  }
  if (len + 1 < sizeof e->msg) vsnprintf(e->msg + len, sizeof e->msg - len, fmt, ap);
  e->nlines++;
}

static void set_v(gs_error *e, gs_status code, const char *func, const char *file, int line,
                  const char *fmt, va_list ap)
{
  e->code = code;
  e->nlines = 0;
  e->func = func;
  e->file = file;
  e->line = line;
  e->msg[0] = '\0';
  append_v(e, fmt, ap);
}

gs_status gs_error_set(gs_error *e, gs_status code, const char *fmt, ...)
{
  if (!e) return code;
  va_list ap;
  va_start(ap, fmt);
  set_v(e, code, NULL, NULL, 0, fmt, ap);
  va_end(ap);
  return code;
}

gs_status gs_error_fail(gs_error *e, gs_status code, const char *func, const char *file,
                        int line, const char *fmt, ...)
{
  if (!e) return code;
  va_list ap;
  va_start(ap, fmt);
  set_v(e, code, func, file, line, fmt, ap);
  va_end(ap);
  return code;
}

gs_status gs_error_add(gs_error *e, gs_status code, const char *fmt, ...)
{
  if (!e) return code;
  if (e->code == GS_OK) e->code = code;
  va_list ap;
  va_start(ap, fmt);
  append_v(e, fmt, ap);
  va_end(ap);
  return e->code;
}

const char *gs_status_name(gs_status s)
{
  switch (s) {
  case GS_OK: return "ok";
  case GS_EINPUT: return "bad input";
  case GS_ENOMEM: return "out of memory";
  case GS_EIO: return "i/o error";
  case GS_ESOLVER: return "solver failure";
  case GS_ENOTSTEADY: return "not steady";
  case GS_EMODEL: return "non-physical state";
  case GS_ESTORE: return "evaluation store error";
  case GS_EINTR: return "interrupted";
  case GS_EINTERNAL: return "internal error";
  }
  return "unknown";
}

int gs_status_exit_code(gs_status s)
{
  if (s == GS_OK) return 0;
  if (s == GS_EINPUT) return 2;
  return 1;
}
