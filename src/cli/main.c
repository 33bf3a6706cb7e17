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

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct command {
  const char *name;
  int (*run)(int argc, char **argv);
  const char *summary;
} command;

static const command commands[] = {
  {"config", cmd_config, "print the resolved config (defaults filled) as JSON"},
  {"stiffness", cmd_stiffness, "GES beam and support stiffness, stress, ring modes"},
  {"static", cmd_static, "quasi-static equilibrium of the bearing at one operating point"},
  {"simulate", cmd_simulate, "dynamic simulation to steady state: level, spectrum, cage slip"},
  {"optimise", cmd_optimise, "optimise n, H, H', alpha over the duty envelope"},
  {"sweep", cmd_sweep, "one-factor and grid studies of any config key"},
  {"envelope", cmd_envelope, "level over a load x speed grid on both supports"},
  {"robust", cmd_robust, "tolerance Monte Carlo and sensitivity ranking"},
  {"report", cmd_report, "self-contained HTML design report of a run folder"},
  {"forms", cmd_forms, "the design's level under the six model forms and on the rigid support"},
};

static void usage(FILE *f)
{
  fprintf(f, "usage: gesopt COMMAND FILE [options]\n\ncommands:\n");
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
  fprintf(f, "\n`gesopt COMMAND --help` for the options of one command.\n"
             "exit status: 0 success, 1 a failed run, 2 bad usage or input\n");
}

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
    usage(stderr);
    return 2;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
      strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return 0;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (strcmp(argv[1], commands[i].name) == 0) return commands[i].run(argc - 1, argv + 1);
  fprintf(stderr, "gesopt: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
