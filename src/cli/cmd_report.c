/* cmd_report.c - `gesopt report DIR`: write DIR/report.html, a
 * self-contained offline design report of any run folder (optimise, sweep,
 * envelope, robust, simulate --out), with gnuplot figures in DIR/figures
 * (report/report.h).  GESOPT_GNUPLOT names the gnuplot program ("none": no
 * figures, the report says so).  Exit 0, 1 (cannot write), 2 (not a run
 * folder, bad usage). */
#include "cli/cli.h"
#include "cli/help.h"
#include "report/report.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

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
  gs_error err;
  gs_error_clear(&err);
  if (report_write(argv[optind], &err) != GS_OK) return cli_report("report", &err);
  printf("wrote %s/report.html\n", argv[optind]);
  return 0;
}
