/*
 * progress.h - one progress line format for every long command (simulate,
 * optimise, sweep, envelope, robust), on stderr:
 *
 *   gesopt sweep: sweep 7/10 (70 %)  2.41 s each  ETA 0:07  [3 from the store]
 *
 * count done/total, the wall time per item computed by this process (items
 * served from a store do not count, so a resumed run does not show 0 s),
 * the estimated time left from it, and a command's own tail.  On a terminal
 * the line is rewritten in place (\r); otherwise one line is written at most
 * every CLI_PROGRESS_PERIOD_S seconds and at the end, so a log or a pipe
 * sees progress without a flood.  --quiet turns it off.
 */
#ifndef GS_CLI_PROGRESS_H
#define GS_CLI_PROGRESS_H

#define CLI_PROGRESS_PERIOD_S 5.0

typedef struct cli_progress {
  const char *cmd;     /* "sweep"                                      */
  int enabled;         /* 0 under --quiet                              */
  int tty;             /* stderr is a terminal                         */
  double last_line;    /* monotonic s of the last line (not a tty)     */
  int open;            /* a \r line is open on the terminal            */
  char phase[64];      /* the phase of the last update                 */
  double t_phase;      /* monotonic s of its first update              */
  int done0;           /* its done count then                          */
} cli_progress;

/* Start: enabled unless quiet; tty from isatty(stderr). */
void cli_progress_init(cli_progress *pg, const char *cmd, int quiet);

/* One update.  total 0: unknown (no percentage, no ETA); sec_each: wall s
 * per item computed here (NaN or <= 0: not known yet: then the wall time
 * of this phase over the items it has done, so that once one item of a
 * phase is done there is an ETA; before, none is printed, never "?");
 * eta_s: time left (NaN: computed as (total - done) sec_each); extra: a
 * tail or NULL. */
void cli_progress_update(cli_progress *pg, const char *phase, int done, int total, double sec_each,
                         double eta_s, const char *extra);

/* End the line on a terminal (a newline after an open \r line). */
void cli_progress_end(cli_progress *pg);

/* "gesopt CMD: warning: --jobs N exceeds the M cores ..." when jobs is
 * larger than the online cores. */
void cli_warn_jobs(const char *cmd, long jobs);

#endif
