/*
 * fileio.c - atomic output files and folder creation (see fileio.h).
 *
 * The atomic write follows the usual POSIX recipe: write a temporary in the
 * same folder (so rename(2) stays on one file system and is atomic), make
 * its data durable (fflush + fsync) before the rename, then fsync the
 * folder so that the rename itself survives a crash.  Each step's return
 * value is checked; the first failure is the one reported.
 */
#define _XOPEN_SOURCE 700 /* nftw (fileio_remove_tree) */
#include "io/fileio.h"
#include "base/alloc.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct fileio_atomic {
  FILE *f;      /* stream written by the caller              */
  int tmp_fd;   /* fd of the temporary when f does not own it */
  char *path;   /* destination                                */
  char *tmp;    /* PATH.XXXXXX                                */
};

static void atomic_destroy(fileio_atomic *a)
{
  if (!a) return;
  gs_free(a->path);
  gs_free(a->tmp);
  gs_free(a);
}

/* Duplicate the folder part of PATH ("." when it has none). */
static char *dir_of(const char *path)
{
  const char *slash = strrchr(path, '/');
  if (!slash) return fileio_strdup(".");
  if (slash == path) return fileio_strdup("/");
  size_t n = (size_t)(slash - path);
  char *d = gs_malloc(n + 1);
  if (!d) return NULL;
  memcpy(d, path, n);
  d[n] = '\0';
  return d;
}

/* fsync the folder that holds PATH.  File systems that cannot sync a
 * folder (EINVAL, ENOTSUP) are not an error: the rename is then as durable
 * as the file system makes it. */
static int sync_dir(const char *path)
{
  char *d = dir_of(path);
  if (!d) return ENOMEM;
  int e = 0;
  int fd = open(d, O_RDONLY | O_DIRECTORY);
  if (fd < 0) {
    e = errno;
  } else {
    if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP) e = errno;
    close(fd);
  }
  gs_free(d);
  return e;
}

static fileio_atomic *open_impl(const char *path, FILE *stream, gs_error *err)
{
  fileio_atomic *a = NULL;
  int fd = -1;
  if (!path || !*path) {
    gs_error_set(err, GS_EIO, "(empty path): cannot create a file");
    goto fail;
  }
  struct stat st;
  mode_t mode = 0644;
  if (stat(path, &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      gs_error_set(err, GS_EIO, "%s: cannot write: %s", path, strerror(EISDIR));
      goto fail;
    }
    /* the rename would put a plain file in place of a device node, a FIFO
     * or a socket (or of what a link points at, through the link): a
     * result file is only ever a plain file */
    if (!S_ISREG(st.st_mode)) {
      gs_error_set(err, GS_EIO, "%s: not a plain file (%s): refusing to replace it", path,
                   S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                   : S_ISFIFO(st.st_mode)                     ? "a FIFO"
                   : S_ISSOCK(st.st_mode)                     ? "a socket"
                                                              : "not a regular file");
      goto fail;
    }
    mode = st.st_mode & 07777;
  }
  a = gs_calloc(1, sizeof *a);
  size_t n = strlen(path);
  if (a) {
    a->tmp_fd = -1;
    a->path = fileio_strdup(path);
    a->tmp = gs_malloc(n + 8);
  }
  if (!a || !a->path || !a->tmp) {
    gs_error_set(err, GS_ENOMEM, "%s: out of memory opening the file", path);
    goto fail;
  }
  memcpy(a->tmp, path, n);
  memcpy(a->tmp + n, ".XXXXXX", 8);
  fd = mkstemp(a->tmp);
  if (fd < 0) {
    gs_error_set(err, GS_EIO, "%s: cannot create a temporary file %s: %s", path, a->tmp,
                 strerror(errno));
    goto fail;
  }
  if (fchmod(fd, mode) != 0) {
    gs_error_set(err, GS_EIO, "%s: cannot set the mode of %s: %s", path, a->tmp, strerror(errno));
    goto fail_unlink;
  }
  if (stream) {
    a->f = stream;
    a->tmp_fd = fd;
    return a;
  }
  a->f = fdopen(fd, "w");
  if (!a->f) {
    gs_error_set(err, GS_EIO, "%s: cannot open %s: %s", path, a->tmp, strerror(errno));
    goto fail_unlink;
  }
  return a;

fail_unlink:
  close(fd);
  unlink(a->tmp);
fail:
  if (stream) fclose(stream);
  atomic_destroy(a);
  return NULL;
}

fileio_atomic *fileio_open(const char *path, gs_error *err)
{
  return open_impl(path, NULL, err);
}

fileio_atomic *fileio_open_stream(const char *path, FILE *stream, gs_error *err)
{
  if (!stream) {
    gs_error_set(err, GS_EINTERNAL, "%s: fileio_open_stream without a stream", path ? path : "");
    return NULL;
  }
  return open_impl(path, stream, err);
}

FILE *fileio_file(fileio_atomic *a)
{
  return a ? a->f : NULL;
}

const char *fileio_temp_path(const fileio_atomic *a)
{
  return a ? a->tmp : NULL;
}

gs_status fileio_commit(fileio_atomic *a, gs_error *err)
{
  if (!a) return gs_error_set(err, GS_EINTERNAL, "fileio_commit: no file");
  gs_status st = GS_OK;
  const char *what = "cannot write";
  int e = 0;
  /* fflush first: it reports the errno of the failing write.  A stream
   * whose error flag is already set lost data earlier (errno unknown now). */
  if (fflush(a->f) != 0) e = errno;
  else if (ferror(a->f)) e = EIO;
  if (!e && fsync(fileno(a->f)) != 0) {
    e = errno;
    what = "cannot sync";
  }
  if (fclose(a->f) != 0 && !e) {
    e = errno;
    what = "cannot close";
  }
  a->f = NULL;
  if (a->tmp_fd >= 0) close(a->tmp_fd);
  a->tmp_fd = -1;
  if (!e && rename(a->tmp, a->path) != 0) {
    e = errno;
    what = "cannot rename the temporary over it";
  }
  if (e) {
    unlink(a->tmp);
    st = gs_error_set(err, GS_EIO, "%s: %s: %s", a->path, what, strerror(e));
    goto cleanup;
  }
  e = sync_dir(a->path);
  if (e)
    st = gs_error_set(err, e == ENOMEM ? GS_ENOMEM : GS_EIO, "%s: cannot sync its folder: %s",
                      a->path, strerror(e));

cleanup:
  atomic_destroy(a);
  return st;
}

void fileio_abort(fileio_atomic *a)
{
  if (!a) return;
  if (a->f) fclose(a->f);
  if (a->tmp_fd >= 0) close(a->tmp_fd);
  unlink(a->tmp);
  atomic_destroy(a);
}

gs_status fileio_write_file(const char *path, const char *data, size_t len, gs_error *err)
{
  fileio_atomic *a = fileio_open(path, err);
  if (!a) return err ? err->code : GS_EIO;
  if (len > 0 && fwrite(data, 1, len, a->f) != len) {
    int e = errno;
    fileio_abort(a);
    return gs_error_set(err, GS_EIO, "%s: cannot write: %s", path, strerror(e));
  }
  return fileio_commit(a, err);
}

/* The state of one existing path: 0 folder, ENOTDIR not a folder, or the
 * errno of stat. */
static int dir_state(const char *p)
{
  struct stat st;
  if (stat(p, &st) != 0) return errno;
  return S_ISDIR(st.st_mode) ? 0 : ENOTDIR;
}

gs_status fileio_mkdir_p(const char *dir, gs_error *err)
{
  if (!dir || !*dir) return gs_error_set(err, GS_EIO, "(empty path): cannot create the folder");
  gs_status st = GS_OK;
  char *buf = fileio_strdup(dir);
  if (!buf) return gs_error_set(err, GS_ENOMEM, "%s: out of memory", dir);
  size_t n = strlen(buf);
  while (n > 1 && buf[n - 1] == '/') buf[--n] = '\0';

  /* every prefix ending before a '/', then the whole path */
  for (char *s = buf + 1;; s++) {
    int last = *s == '\0';
    if (!last && *s != '/') continue;
    if (!last && s[-1] == '/') continue; /* "a//b" */
    char saved = *s;
    *s = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
      int e = errno;
      /* a parent that exists but is not a folder reports ENOTDIR here */
      if (last) st = gs_error_set(err, GS_EIO, "%s: cannot create the folder: %s", dir, strerror(e));
      else
        st = gs_error_set(err, GS_EIO, "%s: cannot create the folder %s: %s", dir, buf, strerror(e));
      goto cleanup;
    }
    int ds = dir_state(buf);
    if (ds == ENOTDIR) {
      if (last) st = gs_error_set(err, GS_EIO, "%s: not a folder (a file of that name exists)", dir);
      else
        st = gs_error_set(err, GS_EIO, "%s: cannot create the folder: %s is a file, not a folder",
                          dir, buf);
      goto cleanup;
    }
    if (ds != 0) {
      st = gs_error_set(err, GS_EIO, "%s: cannot create the folder %s: %s", dir, buf, strerror(ds));
      goto cleanup;
    }
    *s = saved;
    if (last) break;
  }
  if (access(buf, W_OK | X_OK) != 0)
    st = gs_error_set(err, GS_EIO, "%s: folder not writable: %s", dir, strerror(errno));

cleanup:
  gs_free(buf);
  return st;
}

char *fileio_strdup(const char *s)
{
  size_t n = strlen(s) + 1;
  char *d = gs_malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* nftw: remove each entry after its contents (FTW_DEPTH) */
static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
  (void)sb;
  (void)ftw;
  return (flag == FTW_DP ? rmdir(path) : unlink(path)) != 0 ? errno : 0;
}

gs_status fileio_remove_tree(const char *path, gs_error *err)
{
  struct stat sb;
  if (lstat(path, &sb) != 0) {
    if (errno == ENOENT) return GS_OK;
    return gs_error_set(err, GS_EIO, "%s: cannot remove: %s", path, strerror(errno));
  }
  int e = nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
  if (e != 0) {
    if (e < 0) e = errno;
    return gs_error_set(err, GS_EIO, "%s: cannot remove: %s", path, strerror(e));
  }
  return GS_OK;
}

/* fsync the folder that holds path.  No allocation (a stack copy): a
 * replace that has renamed cannot then fail for want of memory and leave
 * a failure unsaid (check-fault); a path longer than PATH_MAX, which no
 * open(2) takes anyway, is not synced. */
static void sync_parent(const char *path)
{
  char d[4096];
  if (strlen(path) >= sizeof d) return;
  snprintf(d, sizeof d, "%s", path);
  char *slash = strrchr(d, '/');
  if (slash && slash != d) *slash = '\0';
  else snprintf(d, sizeof d, "%s", slash ? "/" : ".");
  int fd = open(d, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)fsync(fd);
    close(fd);
  }
}

gs_status fileio_replace_dir(const char *src, const char *dst, const char *old, gs_error *err)
{
  gs_status st = fileio_remove_tree(old, err);
  if (st != GS_OK) return st;
  struct stat sb;
  int had = lstat(dst, &sb) == 0;
  if (had && rename(dst, old) != 0)
    return gs_error_set(err, GS_EIO, "%s: cannot move aside to %s: %s", dst, old, strerror(errno));
  if (rename(src, dst) != 0) {
    int e = errno;
    if (had) (void)rename(old, dst);
    return gs_error_set(err, GS_EIO, "%s: cannot move to %s: %s", src, dst, strerror(e));
  }
  sync_parent(dst);
  return had ? fileio_remove_tree(old, err) : GS_OK;
}
