/*
 * steady.h - steady-state detector of a simulation (shared/MODEL.md
 * section 12).  Pure: it sees one vector of metrics per window (one nominal
 * cage revolution) and decides, without any clock or I/O.
 *
 * Metrics of window i (STEADY_METRICS of them, in this order by convention
 * of sim.c): the window a_rms of the inner ring radial acceleration (m/s^2),
 * the mean cage speed (rad/s), the magnitude of the mean inner ring offset
 * (m).
 *
 * Why not "consecutive windows agree within 1%": the bearing's steady state
 * is statistically stationary, not periodic.  The cage rattles in its
 * pocket and land clearances at frequencies incommensurate with the roller
 * pass, so the window a_rms of a fully settled run still scatters by 5-10%
 * from one cage revolution to the next (measured, docs/validation.md).  A
 * window-to-window test then never passes, or passes by chance.  The test
 * here separates a trend (the transient) from scatter:
 *
 *   over the last 2k windows, A = mean of the older k, B = mean of the newer
 *   k, s = pooled standard deviation of the windows about their half means;
 *   metric j is steady when
 *       |B - A| <= max(tol * max(|A|, |B|, floor_j),  z s sqrt(2/k)),
 *   z = STEADY_Z = 2 (a two-sigma test on the difference of the means).
 *
 * A linear drift b per window gives |B - A| = b k against z s sqrt(2/k) =
 * 2 b sqrt((k^2 - 1)/12) sqrt(2/k): the ratio is 4.0 for k = 2 and 4.5 for
 * k = 3, so a transient is never mistaken for scatter; a decaying transient
 * is steady once its decay over k windows is within tol or lost in the
 * scatter.  The run is steady when every metric is.  A non-finite metric
 * restarts the count.
 *
 * `worst` is the largest relative difference |B - A| / max(|A|, |B|,
 * floor) of the last test, `worst_metric` its index (progress lines).
 * `failed_metric` is the metric that failed the last test by the largest
 * factor |B - A| / allowance (-1 when every metric passed): the one a
 * not-steady message must name, which need not be the one that moved most
 * (a noisy metric can move more and still be within its scatter).
 */
#ifndef GS_STEADY_H
#define GS_STEADY_H

#define STEADY_METRICS 3
#define STEADY_MAX_K 32
#define STEADY_Z 2.0

typedef struct steady_detector {
  int k;                          /* windows per half of the test        */
  double tol;                     /* relative tolerance (fraction)       */
  double floor[STEADY_METRICS];   /* absolute floors of the denominators */
  int windows;                    /* finite windows in the history       */
  double hist[2 * STEADY_MAX_K][STEADY_METRICS]; /* last 2k windows, ring */
  int head;                       /* next slot of hist                   */
  double change[STEADY_METRICS];  /* relative |B - A| of the last test   */
  double allowance[STEADY_METRICS]; /* relative allowance of that test   */
  double worst;                   /* largest change of the last test     */
  int worst_metric;               /* its index (-1 before 2k windows)    */
  int failed_metric;              /* the most failing one, -1: none      */
  int steady;                     /* 1 once steady                       */
} steady_detector;

/* k >= 1 (clamped to [1, STEADY_MAX_K]), tol > 0; floor may be NULL. */
void steady_init(steady_detector *d, int k, double tol, const double *floor);

/* Add the metrics of one window; returns 1 when steady (and stays 1). */
int steady_push(steady_detector *d, const double m[STEADY_METRICS]);

/* Windows needed before the first test can pass: 2 k. */
int steady_min_windows(const steady_detector *d);

/* Name of metric j ("window a_rms", "mean cage speed", "mean inner ring
 * offset") for messages. */
const char *steady_metric_name(int j);

#endif
