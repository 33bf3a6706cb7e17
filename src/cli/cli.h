/*
 * cli.h - the command-line front end: shared helpers of the commands.
 *
 * Only this layer prints and chooses exit codes (0 success, 1 failed run,
 * 2 bad usage or input).  Every command is `int cmd_NAME(int argc, char
 * **argv)` with argv[0] the command name; it returns the exit status.
 */
#ifndef GS_CLI_H
#define GS_CLI_H

#include "config.h"
#include "err.h"
#include "params.h"

#include <jansson.h>

#define CLI_MAX_SETS 128

/* Options every config-reading command accepts. */
typedef struct cli_common {
  const char *file;                 /* FILE operand                        */
  const char *sets[CLI_MAX_SETS];   /* --set dotted.key=value              */
  int nsets;
  int json;                         /* --json                              */
} cli_common;

/* Report an error on stderr as "gesopt CMD: line" for each of its lines.
 * Returns the exit status for its code. */
int cli_report(const char *cmd, const gs_error *e);

/* Usage error: prints "gesopt CMD: MESSAGE" and the usage line; returns 2. */
int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Add a --set value (from getopt's optarg); returns 2 on overflow after
 * printing, else 0. */
int cli_add_set(const char *cmd, cli_common *c, const char *assignment);

/* Load c->file with c->sets into p; prints every error; returns the exit
 * status (0 on success, 2 on bad input). */
int cli_load(const char *cmd, const cli_common *c, gs_params *p);

/* Print j (stolen) as indented JSON on stdout followed by a newline.  0 or 1
 * when writing fails. */
int cli_print_json(json_t *j);

/* Parse "rigid" | "ges" into *support; 0 ok, 2 after printing an error. */
int cli_parse_support(const char *cmd, const char *arg, support_kind *support);

/* Parse a strictly positive finite number from an option; 0 ok, 2 after
 * printing an error naming the option. */
int cli_parse_positive(const char *cmd, const char *option, const char *arg,
                       double *value);

/* Apply an option that stands for a config key (--fr -> operating.
 * radial_load_N, --speed -> operating.speed_rpm): cfg_set(p, "KEY=VALUE")
 * with OPTION as the origin, so the value meets the key's own range and its
 * message names both ("--speed operating.speed_rpm=3e6: operating.speed_rpm:
 * expected ..."); run cli_check afterwards.  0, or 2 after printing. */
int cli_apply_option(const char *cmd, gs_params *p, const char *option, const char *key,
                     const char *value);

/* cfg_check(p), every problem printed; 0 or 2. */
int cli_check(const char *cmd, const gs_params *p);

/* Make --out DIR usable before any work: fio_mkdir_p (parents included).
 * An unusable DIR is bad usage: "gesopt CMD: --out DIR: why", returns 2. */
int cli_prepare_out(const char *cmd, const char *dir);

/* --support with the choices of one command: "rigid" | "ges", and "both"
 * when both != NULL (*both set to 1 for it, else 0).  The message lists
 * exactly the command's choices.  0 ok, 2 after printing. */
int cli_parse_support_choice(const char *cmd, const char *arg, support_kind *support, int *both);

/* After an interrupted study: "gesopt CMD: interrupted; ... re-run the same
 * command to resume: gesopt ARGV..." (argv[0] = command name; points
 * already answered are served from DIR's store). */
void cli_print_resume(const char *cmd, const char *dir, int argc, char **argv);

/* Commands. */
int cmd_config(int argc, char **argv);
int cmd_stiffness(int argc, char **argv);
int cmd_static(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_optimise(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_envelope(int argc, char **argv);
int cmd_robust(int argc, char **argv);
int cmd_report(int argc, char **argv);

#endif
