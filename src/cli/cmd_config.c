/* cmd_config.c - `gesopt config FILE [--set key=value ...] [--json]`: the
 * resolved config, defaults filled, in the config's own units. */
#include "cli.h"

#include <getopt.h>
#include <stdio.h>

static const char usage_line[] = "gesopt config FILE [--set key=value ...] [--json]";

int cmd_config(int argc, char **argv)
{
  static const struct option opts[] = {
    {"set", required_argument, NULL, 's'},
    {"json", no_argument, NULL, 'j'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
  };
  cli_common c = {0};
  int ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "s:jh", opts, NULL)) != -1) {
    switch (ch) {
    case 's':
      if (cli_add_set("config", &c, optarg)) return 2;
      break;
    case 'j': c.json = 1; break;
    case 'h': printf("usage: %s\n", usage_line); return 0;
    default:
      return cli_usage_error("config", usage_line, "unknown or incomplete option '%s'",
                             argv[optind - 1]);
    }
  }
  if (optind != argc - 1)
    return cli_usage_error("config", usage_line, "expected one config FILE");
  c.file = argv[optind];
  gs_params p;
  int rc = cli_load("config", &c, &p);
  if (rc) return rc;
  /* JSON is the only representation of the resolved config; --json is
   * accepted for symmetry with the other commands. */
  return cli_print_json(cfg_to_json(&p));
}
