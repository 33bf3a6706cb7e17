/*
 * main.c - gesopt command dispatcher.
 *
 * gesopt designs the groove elastic support (GES) of a high-speed cylindrical
 * roller bearing: `stiffness` (static GES calculator), `static`
 * (quasi-static bearing equilibrium), `simulate` (one dynamic run to steady
 * state), `optimise` (the NLopt outer loop over a duty envelope), `config`
 * (the resolved config).  Exit status: 0 success, 1 a failed run, 2 bad usage
 * or input.
 */
#include "cli/cli.h"
#include "base/alloc.h"
#include "cli/help.h"
#include "base/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct command {
  const char *name;
  int (*run)(int argc, char **argv);
} command;

/* the summaries and options are in help.c (one text for help, --help and
 * the man page) */
static const command commands[] = {
  {"config", cmd_config},     {"stiffness", cmd_stiffness}, {"static", cmd_static},
  {"simulate", cmd_simulate}, {"optimise", cmd_optimise},   {"sweep", cmd_sweep},
  {"envelope", cmd_envelope}, {"robust", cmd_robust},       {"report", cmd_report},
  {"forms", cmd_forms},       {"calibrate", cmd_calibrate},
};

#ifdef GS_FAULT
/* The fault-injection build (make check-fault) tells its driver how many
 * allocations a run made, on stderr at exit, when GS_FAULT_COUNT is set. */
static void print_alloc_count(void)
{
  if (getenv("GS_FAULT_COUNT")) fprintf(stderr, "gs_alloc_count %ld\n", gs_alloc_count());
}
#endif

int main(int argc, char **argv)
{
#ifdef GS_FAULT
  atexit(print_alloc_count);
#endif
  if (argc < 2) {
    cli_help_overview(stderr);
    return 2;
  }
  cli_cache_dir_from_env();
  const char *a1 = argv[1];
  if (strcmp(a1, "--version") == 0 || strcmp(a1, "-V") == 0 || strcmp(a1, "version") == 0) {
    cli_help_version(stdout);
    return 0;
  }
  if (strcmp(a1, "--help") == 0 || strcmp(a1, "-h") == 0 || strcmp(a1, "help") == 0) {
    if (argc >= 3 && strcmp(argv[2], "--man") == 0) {
      cli_help_man(stdout);
      return 0;
    }
    if (argc >= 3) return cli_help_command_print(stdout, argv[2]);
    cli_help_overview(stdout);
    return 0;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (strcmp(a1, commands[i].name) == 0) return commands[i].run(argc - 1, argv + 1);
  /* the nearest command, when one is close (a typo, not another word) */
  const char *near = NULL;
  size_t nd = (size_t)-1;
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
    size_t d = gs_edit_distance(a1, commands[i].name);
    if (d < nd) nd = d, near = commands[i].name;
  }
  if (near && nd <= 2 + strlen(a1) / 4)
    fprintf(stderr, "gesopt: unknown command '%s'; did you mean '%s'?\n", a1, near);
  else
    fprintf(stderr, "gesopt: unknown command '%s'\n", a1);
  cli_help_overview(stderr);
  return 2;
}
