/*
 * helpers.h - what several test files share: the relative error of a
 * computed value against a known answer, and a runner of the gesopt binary
 * (posix_spawn, stdin from /dev/null, stdout and stderr into DIR/stdout and
 * DIR/stderr, killed after a time limit so that a hang fails the test
 * instead of leaving an orphan behind).
 *
 * The binary is $GESOPT (set by `make test` to the test build,
 * build/gesopt_test), else ./build/gesopt_test; tests run from the
 * repository root.  Failures inside the helpers are Criterion assertions
 * of the calling test.
 */
#ifndef GS_TESTS_HELPERS_H
#define GS_TESTS_HELPERS_H

#include <stddef.h>
#include <sys/types.h>

/* |a - b| / |b|: the relative error of a against the reference b (b != 0). */
double helpers_relerr(double a, double b);

/* The gesopt binary under test: $GESOPT when set and non-empty, else
 * ./build/gesopt_test.  Not checked for existence. */
const char *helpers_gesopt(void);

/* The whole of PATH, NUL-terminated, malloc'ed (the caller frees); *len
 * (when len != NULL) its length.  NULL when PATH cannot be opened. */
char *helpers_slurp(const char *path, size_t *len);

/* A fresh folder /tmp/NAME_XXXXXX (mkdtemp; malloc'ed, the caller frees it
 * with helpers_rmrf). */
char *helpers_tmpdir(const char *name);

/* Remove DIR and everything under it, then free(DIR). */
void helpers_rmrf(char *dir);

/* Start the gesopt binary with ARGS (NULL-terminated, without argv[0], at
 * most 62) with stdout and stderr into DIR/stdout and DIR/stderr (made or
 * truncated, mode 0600).  Asserts that the binary exists and started;
 * returns its pid. */
pid_t helpers_spawn(const char *dir, const char *const *args);

/* Wait for PID, killing it (SIGKILL) once it has run LIMIT_S seconds.
 * Returns the exit status, or 128 + the signal number for a killed or
 * crashed process; *timed_out = 1 when it was killed here, else 0. */
int helpers_wait(pid_t pid, double limit_s, int *timed_out);

/* The columns of a run's timeseries.csv (src/solve/sim_output.c), in
 * order: time (s), inner ring acceleration y, z (m/s^2), inner ring
 * displacement y, z (um), outer ring acceleration and displacement, housing
 * acceleration y, z, cage speed (rpm), cage centre y, z (um). */
enum {
  HS_T, HS_AY, HS_AZ, HS_IY, HS_IZ, HS_OAY, HS_OAZ, HS_OY, HS_OZ, HS_HY, HS_HZ, HS_CAGE,
  HS_CY, HS_CZ, HS_COLS
};

typedef struct helpers_series {
  size_t n;              /* samples                        */
  double *c[HS_COLS];    /* the columns, n values each     */
} helpers_series;

/* Read DIR/timeseries.csv (asserts that it is there, has the expected
 * header and more than 16 rows). */
void helpers_series_read(helpers_series *s, const char *dir);
void helpers_series_free(helpers_series *s);

/* Level (dB re 9.81e-3 m/s^2) of the inner ring acceleration vector of the
 * samples, computed here: 20 log10(sqrt(mean |a - mean a|^2) / a0). */
double helpers_series_level_dB(const helpers_series *s);

/* Run the rest of the calling test as an unprivileged user, so that mode
 * bits are enforced also when the suite runs as root (as CI and containers
 * run it).  Root drops to uid/gid 65534 (nobody) for good: setgroups,
 * setgid, setuid, then checks that it cannot get root back.  This is safe
 * because Criterion runs each test in its own worker process.  Asserts
 * that the drop worked; a no-op for a user that is not root.  Returns 1
 * when it dropped privileges, 0 when there were none to drop. */
int helpers_drop_root(void);

#endif
