/*
 * fileio.h - atomic output files and folder creation.
 *
 * Every result file gesopt writes (summaries, CSV series, best.json, ...)
 * goes through an atomic writer: the data is written to a temporary file
 * PATH.XXXXXX in the same folder (mkstemp), then fileio_commit() flushes it,
 * fsyncs it, closes it, renames it over PATH and fsyncs the folder.  A
 * reader therefore sees either the old PATH or the whole new one, never
 * half of it, also when the process is killed or the disk fills up.
 *
 * Write errors are never lost: fileio_commit() checks ferror, fflush, fsync
 * and fclose; on any failure the temporary is removed, PATH is left as it
 * was and GS_EIO is returned with "PATH: what: strerror(errno)".
 *
 * Permissions: the new file takes the mode of the file it replaces; a new
 * file gets 0644 (mkstemp creates 0600 and the process umask cannot be read
 * without changing it, which is not thread-safe).
 *
 * A symbolic link at PATH is replaced by the new file (rename(2) does not
 * follow it).  Only a plain file is ever replaced: a PATH that is (or links
 * to) a folder, a device node, a FIFO or a socket is refused (GS_EIO,
 * "PATH: not a plain file (a device): refusing to replace it").
 *
 * Nothing here prints or exits.  The functions are safe to call from
 * several threads on different paths (no shared state).
 */
#ifndef GS_FILEIO_H
#define GS_FILEIO_H

#include "base/err.h"

#include <stddef.h>
#include <stdio.h>

typedef struct fileio_atomic fileio_atomic;

/* Start writing PATH atomically: creates PATH.XXXXXX in PATH's folder and
 * returns a handle whose stream (fileio_file) writes to it.  NULL on failure,
 * with GS_EIO ("PATH: cannot create a temporary file ...: strerror"; also
 * when PATH is a folder or anything but a plain file) or GS_ENOMEM in
 * *err.  The handle must be
 * finished by exactly one of fileio_commit or fileio_abort. */
fileio_atomic *fileio_open(const char *path, gs_error *err);

/* Test hook: like fileio_open, but the data goes to STREAM (ownership taken,
 * closed by commit/abort, also on failure) instead of the temporary, which
 * is still created and removed.  With STREAM = fopen("/dev/full", "w") this
 * simulates a full disk.  Not for production use. */
fileio_atomic *fileio_open_stream(const char *path, FILE *stream, gs_error *err);

/* The stream to write to; valid until commit/abort. */
FILE *fileio_file(fileio_atomic *a);

/* The temporary's path (for tests and messages); valid until commit/abort. */
const char *fileio_temp_path(const fileio_atomic *a);

/* Finish: fflush, fsync, fclose, rename over PATH, fsync the folder.
 * Frees a in every case.  GS_OK, or GS_EIO with the temporary removed and
 * PATH untouched ("PATH: cannot write: No space left on device", ...).
 * When only the folder sync fails (the rename is done) the code is GS_EIO,
 * or GS_ENOMEM when that was for want of memory.  a == NULL returns
 * GS_EINTERNAL. */
gs_status fileio_commit(fileio_atomic *a, gs_error *err);

/* Give up: close and remove the temporary, PATH untouched, free a.
 * NULL is a no-op. */
void fileio_abort(fileio_atomic *a);

/* Write LEN bytes of DATA to PATH atomically (open, write, commit). */
gs_status fileio_write_file(const char *path, const char *data, size_t len, gs_error *err);

/* Create DIR and its missing parents (mode 0777 less the umask).  GS_OK
 * when DIR exists (or was created) and is a writable folder; GS_EIO with
 * "DIR: cannot create the folder[ PART]: strerror", "DIR: not a folder"
 * or "DIR: folder not writable: strerror" otherwise. */
gs_status fileio_mkdir_p(const char *dir, gs_error *err);

/* Remove PATH and, when it is a folder, everything below it (links are
 * removed, not followed).  GS_OK when PATH is gone (absent already
 * included); GS_EIO "PATH: cannot remove ...: strerror" otherwise. */
gs_status fileio_remove_tree(const char *path, gs_error *err);

/* Replace folder DST by folder SRC: DST (when present) is renamed to OLD,
 * SRC to DST, then OLD removed; the parent is fsynced.  SRC, DST and OLD
 * are in one file system.  GS_EIO naming the step otherwise (DST is put
 * back when SRC cannot take its place). */
gs_status fileio_replace_dir(const char *src, const char *dst, const char *old, gs_error *err);

/* A copy of the string s in gs_malloc memory (the caller gs_frees it); NULL
 * when out of memory. */
char *fileio_strdup(const char *s);

#endif
