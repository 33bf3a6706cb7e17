/*
 * run_lock.h - the exclusive lock of a run folder (prefix run_lock_).
 *
 * optimise and every study (sweep, envelope, robust) write one folder: the
 * store, log.txt, the result files, the report.  Two processes in the same
 * folder would simulate the same points twice and interleave their
 * outputs, so the first one takes an exclusive flock(2) on DIR/gesopt.lock
 * (created when absent, never deleted: the lock is the flock, not the
 * file's existence, so a killed owner leaves no stale lock) and writes its
 * PID and command into it; a second one is refused at once with the
 * owner's PID.  The kernel drops the lock when the owner exits, however it
 * exits (SIGKILL included).
 *
 * With the lock held, no other gesopt writes in DIR, so a temporary file
 * of an atomic write (fileio.h: NAME.XXXXXX beside NAME) found there was
 * left by a killed writer: run_lock_acquire removes those of DIR and of
 * its immediate subfolders (DIR/ges, DIR/rigid of optimise's design run).
 *
 * Only rank 0 of an MPI run takes the lock (the worker ranks write
 * nothing).  flock locks belong to the open file: a second acquire of the
 * same folder in one process is refused as well.
 */
#ifndef GS_RUN_LOCK_H
#define GS_RUN_LOCK_H

#include "base/err.h"

#define RUN_LOCK_NAME "gesopt.lock"

typedef struct run_lock run_lock;

/* Lock folder dir (which must exist) for the command named by what (e.g.
 * "gesopt optimise").  GS_EINPUT when another process holds it (the
 * message names its PID and command, read from the lock file) and GS_EIO
 * when the lock file cannot be created.  *removed (may be NULL) gets the
 * number of stale temporary files removed. */
gs_status run_lock_acquire(const char *dir, const char *what, run_lock **out, int *removed,
                           gs_error *err);

/* Release and free; NULL is a no-op. */
void run_lock_release(run_lock *l);

/* 1 when name looks like an atomic write's temporary file: a dot and six
 * letters or digits after a name with one of the run folder's result
 * extensions (.json .csv .html .txt .yaml .png .svg .dat .gp).  .sqlite is
 * not one of them: SQLite's own files are never touched. */
int run_lock_is_temp_name(const char *name);

#endif
