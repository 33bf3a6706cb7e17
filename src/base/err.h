/*
 * err.h - the project's error value.
 *
 * Errors are values: every fallible function returns a gs_status and, when
 * it fails, fills the gs_error handed to it with a message that says what
 * went wrong and where.  Nothing below the command line prints, exits or
 * aborts; the front end (src/cli/) maps the status to the exit code:
 *
 *   GS_OK              0   success
 *   GS_EINPUT          2   bad usage or bad input (config, option, file)
 *   everything else    1   a run that failed (solver, I/O, memory, model)
 *
 * A gs_error may carry several lines (all errors of one config file are
 * reported together); gs_error_add() appends one more line.
 *
 * Where an error arose: GS_FAIL(err, code, fmt, ...) is gs_error_set() that
 * also records the function, file and line of the call (as SUNDIALS'
 * cvProcessError records its caller).  The location is kept beside the
 * message, never inside it, so the text a user sees is the same whichever
 * of the two set it; gs_error_set() leaves the location empty.
 */
#ifndef GS_ERR_H
#define GS_ERR_H

#include <stddef.h>

typedef enum gs_status {
  GS_OK = 0,
  GS_EINPUT,      /* bad input: config, option, geometry            */
  GS_ENOMEM,      /* allocation failed                              */
  GS_EIO,         /* file could not be read or written              */
  GS_ESOLVER,     /* CVODE / KINSOL / Newton gave up                */
  GS_ENOTSTEADY,  /* run did not become steady within its cap       */
  GS_EMODEL,      /* non-physical state (NaN, roller left bearing)  */
  GS_ESTORE,      /* evaluation store corrupt, locked or foreign    */
  GS_EINTR,       /* interrupted by a signal; resumable             */
  GS_EINTERNAL    /* a bug: an invariant did not hold               */
} gs_status;

#define GS_ERR_MSG_MAX 8192

typedef struct gs_error {
  gs_status code;             /* GS_OK when nothing went wrong          */
  int nlines;                 /* number of message lines                */
  const char *func;           /* function that set the error, or NULL   */
  const char *file;           /* its source file, or NULL               */
  int line;                   /* its line, 0 when unknown               */
  char msg[GS_ERR_MSG_MAX];   /* '\n'-separated lines, NUL-terminated  */
} gs_error;

/* Reset to GS_OK with an empty message. */
void gs_error_clear(gs_error *e);

/* Replace the message; returns code so callers can `return gs_error_set(...)`.
 * e may be NULL (the message is dropped, the code still returned). */
gs_status gs_error_set(gs_error *e, gs_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* gs_error_set() with the caller's location; use through GS_FAIL. */
gs_status gs_error_fail(gs_error *e, gs_status code, const char *func, const char *file,
                        int line, const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* Fail with a message and record where: returns code, so a function can
 * `return GS_FAIL(err, GS_EINPUT, "...", ...)`.  err may be NULL. */
#define GS_FAIL(err, code, ...) \
  gs_error_fail((err), (code), __func__, __FILE__, __LINE__, __VA_ARGS__)

/* Append one line (keeps the first non-OK code). */
gs_status gs_error_add(gs_error *e, gs_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Short name of a status ("bad input", "solver failure", ...). */
const char *gs_status_name(gs_status s);

/* Exit status for a status: 0, 2 for GS_EINPUT, 1 otherwise. */
int gs_status_exit_code(gs_status s);

#endif
