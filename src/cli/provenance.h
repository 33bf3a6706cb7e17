/*
 * provenance.h - what produced an output: program version and commit, date
 * (UTC), host, the full command line and the config's hashes.  Written to
 * log.txt (optimise) and DIR/provenance.json (every command that writes a
 * run folder); the report shows it (report/summary.c).
 *
 * The command line is read from /proc/self/cmdline, which keeps the order
 * the user typed (getopt_long permutes argv's pointers, not the strings),
 * so every option is kept, --set and --out included; outside Linux the
 * argv given is joined instead.  Arguments with spaces or shell
 * metacharacters are single-quoted, so the line can be pasted back.
 *
 * command: the gesopt command that wrote the folder, the folder's run kind
 * (cli_claim_folder refuses another kind's writes).
 *
 * config_hash: FNV-1a 64 of the resolved config as compact JSON with sorted
 * keys (cfg_to_json), i.e. of every key, design and operating point
 * included; model_hash: cfg_model_hash (the model keys only, the store's).
 */
#ifndef GS_CLI_PROVENANCE_H
#define GS_CLI_PROVENANCE_H

#include "physics/params.h"

#include <jansson.h>
#include <stdio.h>

typedef struct cli_provenance {
  char command[32];         /* the gesopt command: "optimise", "sweep"  */
  char version[32];
  char commit[64];
  char date_utc[32];        /* "2026-12-18T01:36:12Z"                   */
  char host[256];
  char command_line[8192];
  char lapack[512];         /* the file that provides LAPACK's dpotrf   */
  unsigned long long config_hash;
  unsigned long long model_hash;
  int have_config;          /* hashes set                              */
  int outcome;              /* CLI_RUN_*: "completed" in the JSON when
                               not CLI_RUN_UNSAID                      */
} cli_provenance;

/* What provenance.json says of the run that wrote the folder: nothing
 * (written before the field), running or stopped short (the folder's
 * first provenance, written when a run begins in a folder that has none,
 * and a run that was interrupted or failed), completed. */
enum { CLI_RUN_UNSAID = 0, CLI_RUN_INCOMPLETE = 1, CLI_RUN_COMPLETED = 2 };

/* Fill pv for this process now (argc / argv: the fallback command line);
 * p may be NULL (no hashes).  0, or 1 after "gesopt CMD: out of memory"
 * on stderr. */
int cli_provenance_capture(const char *cmd, cli_provenance *pv, int argc, char **argv, const gs_params *p);

/* The real path of the library that provides LAPACK's dpotrf_ into buf
 * ("unknown" when it cannot be found); returns buf. */
const char *cli_lapack_library(char *buf, size_t len);

/* The provenance as a JSON object (new reference). */
json_t *cli_provenance_json(const cli_provenance *pv);

/* Lines "provenance: key: value" for log.txt. */
void cli_provenance_log(FILE *f, const cli_provenance *pv);

/* What a command wrote in its folder, in order: each name (relative to
 * the folder, a string that outlives the list) is added after its file was
 * written, so the list never names a file that was not. */
#define CLI_WROTE_MAX 24
typedef struct cli_wrote {
  const char *name[CLI_WROTE_MAX];
  int n;
} cli_wrote;

/* Add name (once; beyond CLI_WROTE_MAX names are dropped). */
void cli_wrote_add(cli_wrote *w, const char *name);

/* "wrote DIR/a, DIR/b, ..." on stderr; nothing when w is empty. */
void cli_wrote_print(const char *dir, const cli_wrote *w);

/* DIR/provenance.json (atomic); 0, or 1 after a message on stderr. */
int cli_provenance_write(const char *cmd, const cli_provenance *pv, const char *dir);

#endif
