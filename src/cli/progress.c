/* progress.c - the progress line of progress.h. */
#include "cli/progress.h"
#include "base/util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void cli_progress_init(cli_progress *pg, const char *cmd, int quiet)
{
  pg->cmd = cmd;
  pg->enabled = !quiet;
  pg->tty = isatty(STDERR_FILENO);
  pg->last_line = -1e300;
  pg->open = 0;
  pg->phase[0] = '\0';
  pg->t_phase = gs_monotonic_s();
  pg->done0 = 0;
}

static void hms(char *buf, size_t len, double s)
{
  if (!isfinite(s) || s < 0.0) {
    snprintf(buf, len, "?");
    return;
  }
  long t = lround(s);
  if (t >= 3600) snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

void cli_progress_update(cli_progress *pg, const char *phase, int done, int total, double sec_each,
                         double eta_s, const char *extra)
{
  if (!pg->enabled) return;
  double now = gs_monotonic_s();
  if (strncmp(pg->phase, phase, sizeof pg->phase - 1) != 0 || done < pg->done0) {
    /* a new phase, or a new batch of the same one */
    snprintf(pg->phase, sizeof pg->phase, "%s", phase);
    pg->t_phase = now;
    pg->done0 = done;
  }
  int last = total > 0 && done >= total;
  if (!pg->tty && !last && now - pg->last_line < CLI_PROGRESS_PERIOD_S) return;
  pg->last_line = now;
  char count[64], each[48] = "", eta[48] = "";
  if (total > 0)
    snprintf(count, sizeof count, "%d/%d (%.0f %%)", done, total, 100.0 * done / total);
  else
    snprintf(count, sizeof count, "%d", done);
  int known = isfinite(sec_each) && sec_each > 0.0;
  if (!known && done > pg->done0 && now > pg->t_phase) {
    sec_each = (now - pg->t_phase) / (done - pg->done0);
    known = 1;
  }
  if (known) snprintf(each, sizeof each, "  %.3g s each", sec_each);
  if (!isfinite(eta_s) && known && total > 0) eta_s = (total - done) * sec_each;
  if (isfinite(eta_s) && eta_s >= 0.0 && (total > 0 || known)) {
    char t[32];
    hms(t, sizeof t, eta_s);
    snprintf(eta, sizeof eta, "  ETA %s", t);
  }
  fprintf(stderr, "%sgesopt %s: %s %s%s%s%s%s%s", pg->tty ? "\r" : "", pg->cmd, phase, count, each,
          eta, extra ? "  " : "", extra ? extra : "", pg->tty ? "   " : "\n");
  pg->open = pg->tty;
  if (pg->tty && last) {
    fputc('\n', stderr);
    pg->open = 0;
  }
  fflush(stderr);
}

void cli_progress_end(cli_progress *pg)
{
  if (pg->open) fputc('\n', stderr);
  pg->open = 0;
  fflush(stderr);
}

void cli_warn_jobs(const char *cmd, long jobs)
{
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (cores > 0 && jobs > cores)
    fprintf(stderr, "gesopt %s: warning: --jobs %ld exceeds the %ld cores of this machine: the "
                    "simulations share them (each one slower, the run no faster)\n", cmd, jobs, cores);
}
