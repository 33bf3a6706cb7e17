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
 * Relative change of metric j at window i:
 *     c_ij = |m_ij - m_(i-1)j| / max(|m_ij|, |m_(i-1)j|, floor_j)
 * (floor_j > 0 keeps a metric that is near zero from looking unsteady; 0 =
 * none).  The run is steady at window i when the last k changes
 * c_(i-k+1..i),j of every metric are all below the tolerance: k + 1
 * windows whose consecutive values agree.  A non-finite metric is never
 * steady and restarts the count.
 */
#ifndef GS_STEADY_H
#define GS_STEADY_H

#define STEADY_METRICS 3
#define STEADY_MAX_K 64

typedef struct steady_detector {
  int k;                          /* changes that must agree             */
  double tol;                     /* relative tolerance (fraction)       */
  double floor[STEADY_METRICS];   /* absolute floors of the denominators */
  int windows;                    /* windows pushed so far               */
  int agreeing;                   /* consecutive changes below tol       */
  double last[STEADY_METRICS];    /* metrics of the previous window      */
  double change[STEADY_METRICS];  /* relative changes of the last window */
  double worst;                   /* largest change of the last window   */
  int worst_metric;               /* its index (-1 before two windows)   */
  int steady;                     /* 1 once steady                       */
} steady_detector;

/* k >= 1 (clamped to [1, STEADY_MAX_K]), tol > 0; floor may be NULL. */
void steady_init(steady_detector *d, int k, double tol, const double *floor);

/* Add the metrics of one window; returns 1 when steady (and stays 1). */
int steady_push(steady_detector *d, const double m[STEADY_METRICS]);

/* Name of metric j ("window a_rms", "mean cage speed", "mean inner ring
 * offset") for messages. */
const char *steady_metric_name(int j);

#endif
