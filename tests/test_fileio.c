/*
 * test_fileio.c - atomic output files (src/io/fileio.h).
 *
 * Each test works in its own mkdtemp folder and checks the observable
 * contract: the destination holds either the old or the whole new content,
 * no temporary is left behind, and every failure is GS_EIO with a message
 * naming the path and the system's reason.  A full disk is simulated with
 * the fileio_open_stream hook on /dev/full.  The "folder not writable" case of
 * fileio_mkdir_p needs a non-root user (root ignores the mode bits): as
 * root it runs as nobody (helpers_drop_root).
 */
#include "helpers.h"
#include "io/fileio.h"

#include <criterion/criterion.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct tdir {
  char path[256];
} tdir;

static void tdir_make(tdir *t)
{
  snprintf(t->path, sizeof t->path, "/tmp/gs_fileio_XXXXXX");
  cr_assert_not_null(mkdtemp(t->path));
}

static void tdir_remove(tdir *t)
{
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", t->path);
  cr_expect_eq(system(cmd), 0);
}

static void join(char *out, size_t len, const tdir *t, const char *name)
{
  snprintf(out, len, "%s/%s", t->path, name);
}

/* Whole content of a file into buf (NUL-terminated); returns its length or
 * -1 when it cannot be read. */
static long slurp(const char *path, char *buf, size_t cap)
{
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  size_t n = fread(buf, 1, cap - 1, f);
  buf[n] = '\0';
  fclose(f);
  return (long)n;
}

static void put(const char *path, const char *text)
{
  FILE *f = fopen(path, "wb");
  cr_assert_not_null(f);
  cr_assert_eq(fputs(text, f) >= 0, 1);
  cr_assert_eq(fclose(f), 0);
}

/* Number of entries of a folder (not . and ..). */
static int count_entries(const char *dir)
{
  DIR *d = opendir(dir);
  cr_assert_not_null(d);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
  closedir(d);
  return n;
}

Test(fileio, commit_creates_a_new_file_with_the_content_and_no_temporary)
{
  tdir t;
  tdir_make(&t);
  char p[300], buf[256];
  join(p, sizeof p, &t, "out.csv");
  gs_error err;
  gs_error_clear(&err);
  fileio_atomic *a = fileio_open(p, &err);
  cr_assert_not_null(a, "%s", err.msg);
  /* the temporary sits beside the destination: PATH.XXXXXX */
  const char *tmp = fileio_temp_path(a);
  cr_assert_eq(strncmp(tmp, p, strlen(p)), 0);
  cr_assert_eq(strlen(tmp), strlen(p) + 7);
  cr_assert_eq(access(p, F_OK), -1, "destination exists before the commit");
  fprintf(fileio_file(a), "x,y\n%.3f,%d\n", 2.385, 17);
  cr_assert_eq(fileio_commit(a, &err), GS_OK, "%s", err.msg);
  cr_assert_eq(slurp(p, buf, sizeof buf), (long)strlen("x,y\n2.385,17\n"));
  cr_assert_str_eq(buf, "x,y\n2.385,17\n");
  cr_assert_eq(count_entries(t.path), 1);
  struct stat st;
  cr_assert_eq(stat(p, &st), 0);
  cr_assert_eq(st.st_mode & 0777, 0644);
  tdir_remove(&t);
}

Test(fileio, commit_replaces_the_old_content_only_at_the_rename)
{
  tdir t;
  tdir_make(&t);
  char p[300], buf[256];
  join(p, sizeof p, &t, "summary.json");
  put(p, "{\"old\": 1}\n");
  cr_assert_eq(chmod(p, 0640), 0);
  gs_error err;
  gs_error_clear(&err);
  fileio_atomic *a = fileio_open(p, &err);
  cr_assert_not_null(a, "%s", err.msg);
  fputs("{\"new\": 2.718}\n", fileio_file(a));
  cr_assert_eq(fflush(fileio_file(a)), 0);
  /* written and flushed but not committed: a reader still sees the old file */
  cr_assert_eq(slurp(p, buf, sizeof buf), 11);
  cr_assert_str_eq(buf, "{\"old\": 1}\n");
  cr_assert_eq(count_entries(t.path), 2);
  cr_assert_eq(fileio_commit(a, &err), GS_OK, "%s", err.msg);
  cr_assert_eq(slurp(p, buf, sizeof buf), 15);
  cr_assert_str_eq(buf, "{\"new\": 2.718}\n");
  cr_assert_eq(count_entries(t.path), 1);
  struct stat st;
  cr_assert_eq(stat(p, &st), 0);
  cr_assert_eq(st.st_mode & 0777, 0640, "mode of the replaced file kept");
  tdir_remove(&t);
}

Test(fileio, abort_keeps_the_old_file_and_removes_the_temporary)
{
  tdir t;
  tdir_make(&t);
  char p[300], buf[256], tmp[320];
  join(p, sizeof p, &t, "best.json");
  put(p, "old content 3.1416\n");
  gs_error err;
  gs_error_clear(&err);
  fileio_atomic *a = fileio_open(p, &err);
  cr_assert_not_null(a, "%s", err.msg);
  snprintf(tmp, sizeof tmp, "%s", fileio_temp_path(a));
  fputs("half a file", fileio_file(a));
  fflush(fileio_file(a));
  cr_assert_eq(access(tmp, F_OK), 0, "temporary exists while writing");
  fileio_abort(a);
  cr_assert_eq(access(tmp, F_OK), -1, "temporary removed by abort");
  cr_assert_eq(slurp(p, buf, sizeof buf), 19);
  cr_assert_str_eq(buf, "old content 3.1416\n");
  cr_assert_eq(count_entries(t.path), 1);
  fileio_abort(NULL); /* no-op */
  cr_assert_eq(fileio_commit(NULL, &err), GS_EINTERNAL);
  tdir_remove(&t);
}

Test(fileio, a_path_under_a_regular_file_is_an_io_error_naming_it)
{
  tdir t;
  tdir_make(&t);
  char f[300], p[320];
  join(f, sizeof f, &t, "somefile");
  put(f, "not a folder\n");
  snprintf(p, sizeof p, "%s/x.csv", f);
  gs_error err;
  gs_error_clear(&err);
  fileio_atomic *a = fileio_open(p, &err);
  cr_assert_null(a);
  cr_assert_eq(err.code, GS_EIO);
  cr_assert_eq(strncmp(err.msg, p, strlen(p)), 0, "message starts with the path: %s", err.msg);
  cr_assert_not_null(strstr(err.msg, "Not a directory"), "%s", err.msg);
  gs_error_clear(&err);
  cr_assert_eq(fileio_write_file(p, "1\n", 2, &err), GS_EIO);
  cr_assert_not_null(strstr(err.msg, "somefile/x.csv"), "%s", err.msg);
  cr_assert_eq(count_entries(t.path), 1);
  tdir_remove(&t);
}

Test(fileio, a_folder_as_destination_is_refused_before_writing)
{
  tdir t;
  tdir_make(&t);
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(fileio_write_file(t.path, "abc", 3, &err), GS_EIO);
  cr_assert_not_null(strstr(err.msg, "Is a directory"), "%s", err.msg);
  cr_assert_eq(count_entries(t.path), 0);
  /* nothing created beside the folder either */
  char pat[300];
  snprintf(pat, sizeof pat, "ls -d '%s'.?????? 2>/dev/null | grep -q .", t.path);
  cr_assert_neq(system(pat), 0, "a temporary was left beside %s", t.path);
  tdir_remove(&t);
}

Test(fileio, write_file_writes_exact_bytes_including_nul_and_empty)
{
  tdir t;
  tdir_make(&t);
  char p[300], buf[64];
  join(p, sizeof p, &t, "bytes.bin");
  const char data[7] = {'a', '\0', 'b', '\n', '\xff', 'c', 'd'};
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(fileio_write_file(p, data, sizeof data, &err), GS_OK, "%s", err.msg);
  cr_assert_eq(slurp(p, buf, sizeof buf), 7);
  cr_assert_eq(memcmp(buf, data, 7), 0);
  cr_assert_eq(fileio_write_file(p, "", 0, &err), GS_OK, "%s", err.msg);
  cr_assert_eq(slurp(p, buf, sizeof buf), 0);
  cr_assert_eq(count_entries(t.path), 1);
  tdir_remove(&t);
}

/* A full disk: the stream is /dev/full, every write fails with ENOSPC. */
static void full_disk_case(size_t bytes)
{
  FILE *full = fopen("/dev/full", "w");
  if (!full) cr_skip_test("/dev/full is not available");
  tdir t;
  tdir_make(&t);
  char p[300], buf[256], tmp[320];
  join(p, sizeof p, &t, "timeseries.csv");
  put(p, "t_s,a\n0.125,9.81\n");
  gs_error err;
  gs_error_clear(&err);
  fileio_atomic *a = fileio_open_stream(p, full, &err);
  cr_assert_not_null(a, "%s", err.msg);
  snprintf(tmp, sizeof tmp, "%s", fileio_temp_path(a));
  for (size_t i = 0; i < bytes / 16; i++) fprintf(fileio_file(a), "%.6f,%.6f\n", 0.001 * (double)i, 1.5);
  cr_assert_eq(fileio_commit(a, &err), GS_EIO);
  cr_assert_eq(strncmp(err.msg, p, strlen(p)), 0, "%s", err.msg);
  if (bytes < BUFSIZ)
    cr_assert_not_null(strstr(err.msg, "No space left on device"), "%s", err.msg);
  cr_assert_eq(access(tmp, F_OK), -1, "temporary removed after the failure");
  cr_assert_eq(slurp(p, buf, sizeof buf), 17, "old file intact");
  cr_assert_str_eq(buf, "t_s,a\n0.125,9.81\n");
  cr_assert_eq(count_entries(t.path), 1);
  tdir_remove(&t);
}

Test(fileio, full_disk_small_write_is_detected_at_commit)
{
  full_disk_case(160);
}

Test(fileio, full_disk_large_write_is_detected_at_commit)
{
  full_disk_case(200000);
}

Test(fileio, mkdir_p_creates_nested_folders_and_accepts_existing_ones)
{
  tdir t;
  tdir_make(&t);
  char p[300];
  join(p, sizeof p, &t, "runs//quick/ges/");
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(fileio_mkdir_p(p, &err), GS_OK, "%s", err.msg);
  struct stat st;
  char q[300];
  join(q, sizeof q, &t, "runs/quick/ges");
  cr_assert_eq(stat(q, &st), 0);
  cr_assert(S_ISDIR(st.st_mode));
  cr_assert_eq(fileio_mkdir_p(q, &err), GS_OK, "existing folder: %s", err.msg);
  cr_assert_eq(fileio_mkdir_p(t.path, &err), GS_OK, "%s", err.msg);
  tdir_remove(&t);
}

Test(fileio, mkdir_p_under_a_file_or_onto_a_file_is_a_clear_error)
{
  tdir t;
  tdir_make(&t);
  char f[300], p[320];
  join(f, sizeof f, &t, "plain");
  put(f, "x\n");
  snprintf(p, sizeof p, "%s/sub/dir", f);
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(fileio_mkdir_p(p, &err), GS_EIO);
  cr_assert_eq(strncmp(err.msg, p, strlen(p)), 0, "%s", err.msg);
  cr_assert_not_null(strstr(err.msg, "is a file, not a folder"), "%s", err.msg);
  gs_error_clear(&err);
  cr_assert_eq(fileio_mkdir_p(f, &err), GS_EIO);
  cr_assert_not_null(strstr(err.msg, "not a folder"), "%s", err.msg);
  gs_error_clear(&err);
  cr_assert_eq(fileio_mkdir_p("", &err), GS_EIO);
  tdir_remove(&t);
}

Test(fileio, mkdir_p_refuses_a_folder_that_is_not_writable)
{
  helpers_drop_root(); /* as root, mode bits would not stop the write */
  tdir t;
  tdir_make(&t);
  char p[300];
  join(p, sizeof p, &t, "ro");
  cr_assert_eq(mkdir(p, 0555), 0);
  gs_error err;
  gs_error_clear(&err);
  cr_assert_eq(fileio_mkdir_p(p, &err), GS_EIO);
  cr_assert_not_null(strstr(err.msg, "not writable"), "%s", err.msg);
  char q[320];
  snprintf(q, sizeof q, "%s/below", p);
  cr_assert_eq(fileio_mkdir_p(q, &err), GS_EIO);
  cr_assert_not_null(strstr(err.msg, "Permission denied"), "%s", err.msg);
  chmod(p, 0755);
  tdir_remove(&t);
}
