/*
 * help.h - the one text of the command-line help: `gesopt help`, `gesopt
 * help COMMAND`, `gesopt COMMAND --help`, `gesopt --version` and the man
 * page (`gesopt help --man`, which `make man` writes to build/gesopt.1) all
 * print from the same table, so they cannot disagree.
 *
 * Every option has its meaning, its unit (or the form of its value) and its
 * default.  A new option of a command goes into its row here; the test
 * help/every_option_documented checks each getopt table against it.
 */
#ifndef GS_CLI_HELP_H
#define GS_CLI_HELP_H

#include <stdio.h>

typedef struct cli_help_option {
  const char *name;      /* "--fr"                                          */
  const char *arg;       /* "NEWTON", or NULL for a flag                    */
  const char *meaning;   /* one or two sentences, unit included             */
  const char *def;       /* the default, in words                           */
} cli_help_option;

#define CLI_HELP_MAX_OPTIONS 16

typedef struct cli_help_command {
  const char *name;
  const char *synopsis;  /* "FILE [options]"                                */
  const char *summary;   /* one line                                        */
  const char *details;   /* a paragraph: what it computes, what it writes   */
  cli_help_option opt[CLI_HELP_MAX_OPTIONS]; /* ends with name == NULL     */
} cli_help_command;

/* The command's help, or NULL for an unknown name. */
const cli_help_command *cli_help_find(const char *name);

/* The table and its length. */
const cli_help_command *cli_help_commands(int *count);

/* `gesopt help`: the commands with one line each. */
void cli_help_overview(FILE *f);

/* `gesopt help COMMAND` / `gesopt COMMAND --help`: synopsis, details and
 * every option with its meaning and default.  0, or 2 for an unknown
 * command (after a message on stderr). */
int cli_help_command_print(FILE *f, const char *name);

/* `gesopt --version`: "gesopt VERSION (commit HASH, built DATE)". */
void cli_help_version(FILE *f);

/* The man page gesopt(1) in roff, from the same table. */
void cli_help_man(FILE *f);

#endif
