/* cmd_config.c - `gesopt config FILE [--set key=value ...] [--json]`: the
 * resolved config, defaults filled, in the config's own units. */
#include "cli/cli.h"

static const char usage_line[] = "gesopt config FILE [--set key=value ...] [--json] [--quiet]";

int cmd_config(int argc, char **argv)
{
  cli_common c = {0};
  gs_params p;
  int rc = cli_parse_config_only("config", usage_line, argc, argv, &c, &p);
  if (rc != CLI_GO) return rc;
  /* JSON is the only representation of the resolved config; --json is
   * accepted for symmetry with the other commands. */
  return cli_print_json(cfg_to_json(&p));
}
