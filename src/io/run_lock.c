/*
 * run_lock.c - the run folder's flock and the removal of stale temporary files
 * (see run_lock.h).
 */
#include "io/run_lock.h"

#include "base/alloc.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

struct run_lock {
  int fd;                 /* open on DIR/gesopt.lock, flock(LOCK_EX) held  */
};

int run_lock_is_temp_name(const char *name)
{
  static const char *const ext[] = {".json", ".csv", ".html", ".txt", ".yaml",
                                    ".png",  ".svg", ".dat",  ".gp",  NULL};
  size_t n = strlen(name);
  if (n < 8 || name[n - 7] != '.') return 0;
  for (size_t i = n - 6; i < n; i++)
    if (!isalnum((unsigned char)name[i])) return 0;
  size_t base = n - 7;
  for (int i = 0; ext[i]; i++) {
    size_t el = strlen(ext[i]);
    if (base > el && memcmp(name + base - el, ext[i], el) == 0) return 1;
  }
  return 0;
}

/* Remove the stale temporary files of dir, and of its subfolders when
 * depth > 0; returns how many. */
static int remove_temps(const char *dir, int depth)
{
  int count = 0;
  DIR *d = opendir(dir);
  if (!d) return 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.') continue;
    char path[4096];
    int len = snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (len < 0 || (size_t)len >= sizeof path) continue;
    struct stat sb;
    if (lstat(path, &sb) != 0) continue;
    if (S_ISDIR(sb.st_mode)) {
      if (depth > 0) count += remove_temps(path, depth - 1);
    } else if (S_ISREG(sb.st_mode) && run_lock_is_temp_name(e->d_name) && unlink(path) == 0) {
      count++;
    }
  }
  closedir(d);
  return count;
}

/* The owner's line of the lock file ("PID COMMAND since TIME"), or "". */
static void read_owner(int fd, char *buf, size_t size)
{
  buf[0] = '\0';
  /* the owner writes its line right after taking the lock: give it a moment */
  for (int attempt = 0; attempt < 20; attempt++) {
    ssize_t n = pread(fd, buf, size - 1, 0);
    if (n > 0) {
      buf[n] = '\0';
      char *nl = strchr(buf, '\n');
      if (nl) {
        *nl = '\0';
        return;
      }
    }
    struct timespec ts = {0, 5000000};
    nanosleep(&ts, NULL);
  }
  buf[0] = '\0';
}

gs_status run_lock_acquire(const char *dir, const char *what, run_lock **out, int *removed,
                           gs_error *err)
{
  *out = NULL;
  if (removed) *removed = 0;
  char path[4096];
  int len = snprintf(path, sizeof path, "%s/%s", dir, RUN_LOCK_NAME);
  if (len < 0 || (size_t)len >= sizeof path)
    return gs_error_set(err, GS_EINPUT, "%s: folder name too long", dir);
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0)
    return gs_error_set(err, GS_EIO, "%s: cannot create the run folder's lock: %s", path,
                        strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    if (e == EWOULDBLOCK || e == EINTR) {
      char owner[512];
      read_owner(fd, owner, sizeof owner);
      close(fd);
      long pid = owner[0] ? strtol(owner, NULL, 10) : 0;
      const char *rest = owner;
      while (*rest && *rest != ' ') rest++;
      while (*rest == ' ') rest++;
      if (pid > 0)
        return gs_error_set(err, GS_EINPUT,
                            "%s: in use by another gesopt (PID %ld: %.300s; lock %s): wait for "
                            "it to finish, stop it, or choose another --out",
                            dir, pid, *rest ? rest : "?", path);
      return gs_error_set(err, GS_EINPUT,
                          "%s: in use by another gesopt (lock %s held, its PID not yet "
                          "written): wait for it to finish or choose another --out",
                          dir, path);
    }
    close(fd);
    return gs_error_set(err, GS_EIO, "%s: cannot lock: %s", path, strerror(e));
  }
  char line[512];
  time_t now = time(NULL);
  struct tm tmv;
  char when[64] = "";
  if (gmtime_r(&now, &tmv)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  int n = snprintf(line, sizeof line, "%ld %s since %s\n", (long)getpid(), what, when);
  if (n < 0 || (size_t)n >= sizeof line) n = (int)strlen(line);
  if (ftruncate(fd, 0) != 0 || pwrite(fd, line, (size_t)n, 0) != (ssize_t)n) {
    /* the lock holds without the line; the refusal then says "PID not yet
     * written" */
  }
  run_lock *l = gs_malloc(sizeof *l);
  if (!l) {
    close(fd);
    return gs_error_set(err, GS_ENOMEM, "lock: out of memory");
  }
  l->fd = fd;
  int r = remove_temps(dir, 1);
  if (removed) *removed = r;
  *out = l;
  return GS_OK;
}

void run_lock_release(run_lock *l)
{
  if (!l) return;
  flock(l->fd, LOCK_UN);
  close(l->fd);
  gs_free(l);
}
