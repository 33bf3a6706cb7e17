/*
 * cli_stage.c - all or nothing for a run folder's result files (cli.h,
 * "Staged outputs").
 *
 * A command writes every result file of its run (CSV, JSON, config.json,
 * provenance.json, report.html, figures/, the per-support folders of
 * simulate) into DIR/.staged-run, never straight into DIR.  Only when the
 * run may replace what DIR holds (it completed, or DIR holds no completed
 * run: cli_folder_complete) are the staged entries moved into DIR, each
 * by rename(2) (a folder by fileio_replace_dir), report.html and then
 * provenance.json last, so the provenance that says "completed" arrives
 * with the files it describes.  Otherwise the staged files are removed and
 * DIR keeps the completed run's files byte for byte.  The evaluation
 * stores and the lock stay in DIR: they are not results.
 *
 * Left for later (docs): a kill between the renames of one commit (a few
 * microseconds, no simulation or plotting in it) leaves DIR with some
 * entries of the new run; a leftover stage is removed by the next run.
 */
#include "cli/cli.h"
#include "io/fileio.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define STAGE_NAME ".staged-run"

gs_status cli_stage_open(const char *out, cli_stage *sg, gs_error *err)
{
  memset(sg, 0, sizeof *sg);
  snprintf(sg->out, sizeof sg->out, "%s", out);
  snprintf(sg->dir, sizeof sg->dir, "%s/" STAGE_NAME, out);
  /* what a killed run left: never committed, so not a result */
  gs_status st = fileio_remove_tree(sg->dir, err);
  if (st == GS_OK) st = fileio_mkdir_p(sg->dir, err);
  if (st != GS_OK) {
    sg->dir[0] = '\0';
    return st;
  }
  sg->open = 1;
  return GS_OK;
}

void cli_stage_drop(cli_stage *sg, const char *name)
{
  if (sg->ndrop < CLI_STAGE_MAX_DROP) sg->drop[sg->ndrop++] = name;
}

int cli_folder_complete(const char *dir)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/provenance.json", dir);
  json_t *j = json_load_file(path, 0, NULL);
  if (!j) return 0;
  json_t *c = json_object_get(j, "completed");
  /* a folder written before the field: taken as completed (its files
   * are kept rather than risk replacing a finished run's) */
  int complete = c ? json_is_true(c) : 1;
  json_decref(j);
  return complete;
}

/* Move staged entry NAME into the output folder. */
static gs_status stage_move(const cli_stage *sg, const char *name, gs_error *err)
{
  char src[4400], dst[4400], old[4400];
  snprintf(src, sizeof src, "%s/%s", sg->dir, name);
  snprintf(dst, sizeof dst, "%s/%s", sg->out, name);
  struct stat st;
  if (lstat(src, &st) != 0) return GS_OK; /* not staged by this run */
  if (S_ISDIR(st.st_mode)) {
    snprintf(old, sizeof old, "%s/old-%s", sg->dir, name);
    return fileio_replace_dir(src, dst, old, err);
  }
  if (rename(src, dst) != 0)
    return gs_error_set(err, GS_EIO, "%s: cannot move the new %s into place: %s", dst, name,
                        strerror(errno));
  return GS_OK;
}

gs_status cli_stage_commit(cli_stage *sg, gs_error *err)
{
  if (!sg->open) return gs_error_set(err, GS_EINTERNAL, "cli_stage_commit: no stage");
  /* the names first: the folder changes while entries move out of it */
  char names[64][256];
  int n = 0;
  DIR *d = opendir(sg->dir);
  if (!d) return gs_error_set(err, GS_EIO, "%s: cannot read: %s", sg->dir, strerror(errno));
  struct dirent *e;
  gs_status st = GS_OK;
  while ((e = readdir(d)) != NULL) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    if (strcmp(e->d_name, "report.html") == 0 || strcmp(e->d_name, "provenance.json") == 0)
      continue;
    if (n == 64 || strlen(e->d_name) >= sizeof names[0]) {
      st = gs_error_set(err, GS_EINTERNAL, "%s: too many or too long staged names", sg->dir);
      break;
    }
    snprintf(names[n++], sizeof names[0], "%s", e->d_name);
  }
  closedir(d);
  for (int i = 0; i < n && st == GS_OK; i++) st = stage_move(sg, names[i], err);
  /* what no longer belongs beside the new files (simulate's other
   * support, of another operating point) */
  for (int i = 0; i < sg->ndrop && st == GS_OK; i++) {
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", sg->out, sg->drop[i]);
    st = fileio_remove_tree(path, err);
  }
  if (st == GS_OK) st = stage_move(sg, "report.html", err);
  if (st == GS_OK) st = stage_move(sg, "provenance.json", err);
  if (st == GS_OK) {
    int fd = open(sg->out, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
      fsync(fd);
      close(fd);
    }
    st = fileio_remove_tree(sg->dir, err);
    if (st == GS_OK) sg->open = 0;
    sg->committed = st == GS_OK;
  }
  return st;
}

void cli_stage_discard(cli_stage *sg)
{
  if (!sg || !sg->open) return;
  gs_error err;
  gs_error_clear(&err);
  fileio_remove_tree(sg->dir, &err);
  sg->open = 0;
}

const char *cli_stage_results(const cli_stage *sg)
{
  return sg->committed ? sg->out : sg->dir;
}
