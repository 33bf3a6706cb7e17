/* cmd_report.c - `gesopt report DIR`: write DIR/report.html, a
 * self-contained offline design report of any run folder (optimise, sweep,
 * envelope, robust, simulate --out), with gnuplot figures in DIR/figures
 * (report/report.h).  GESOPT_GNUPLOT names the gnuplot program ("none": no
 * figures, the report says so).  The folder's lock is taken (io/run_lock.h):
 * while another gesopt writes there the report is refused (exit 2), and
 * only DIR/report.html and its figures are written, from DIR's own results.
 * Exit 0, 1 (cannot write), 2 (not a run folder, in use, bad usage). */
#include "cli/cli.h"
#include "cli/help.h"
#include "report/report.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static const char usage_line[] = "gesopt report DIR";

int cmd_report(int argc, char **argv)
{
  static const struct option opts[] = {
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
  };
  int ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (ch) {
    case 'h': return cli_help_command_print(stdout, "report") ? 2 : 0;
    default:
      return cli_usage_error("report", usage_line, "unknown option '%s'", argv[optind - 1]);
    }
  }
  if (optind != argc - 1) return cli_usage_error("report", usage_line, "expected one run folder DIR");
  const char *dir = argv[optind];
  gs_error err;
  gs_error_clear(&err);
  /* an existing folder is locked first (a missing one is report_write's
   * "not a run folder") */
  run_lock *lock = NULL;
  struct stat sb;
  if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)) {
    int rc = cli_claim_folder("report", dir, 0, &lock);
    if (rc) return rc;
  }
  int rc = 0;
  if (report_write(dir, &err) != GS_OK) rc = cli_report("report", &err);
  else printf("wrote %s/report.html\n", dir);
  run_lock_release(lock);
  return rc;
}
