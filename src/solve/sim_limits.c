/*
 * sim_limits.c - the memory estimate of one simulation (see sim_limits.h).
 */
#include "solve/sim_limits.h"
#include "physics/geometry.h"

#include "base/units.h"
#include "solve/sim.h"
#include "physics/ring.h"
#include "solve/steady.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>

/* Upper bound of the state length (20 rollers x 6 + rings, cage, ring
 * modes, spatial dofs): only the small CVODE term depends on it. */
#define SIM_STATE_MAX 512.0

double sim_default_memory_limit(void)
{
  long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || size <= 0) return 1024.0 * 1024.0 * 1024.0;
  return 0.5 * (double)pages * (double)size;
}

sim_estimate sim_estimate_memory(const gs_params *p, double limit_bytes)
{
  sim_estimate e;
  double wc = geometry_cage_speed(&p->bearing, p->operating.speed);
  double Tc = wc > 0.0 ? 2.0 * GS_PI / wc : (double)INFINITY;
  double fs = p->steady.sample_rate;
  e.samples = floor(p->steady.measure_revolutions * Tc * fs);
  e.window = ceil(Tc * fs) + 2.0;
  double n = SIM_STATE_MAX;
  double cvode = (6.0 + 10.0) * n * 8.0 + n * n * 8.0;
  e.bytes = 144.0 * e.samples + 16.0 * e.window + cvode;
  /* steady.measure_last_block: the states (and times) of the last k + 1
   * settling windows; the state length bounded from above by 11 states
   * per roller (spatial; 5 planar), 4 per ring mode and 14 for the rings
   * and the cage */
  if (p->steady.measure_last_block) {
    const double ns = (double)p->bearing.roller_count * (p->model.dof == DOF_SPATIAL ? 11.0 : 5.0) +
                      4.0 * (double)ring_mode_count(p) + 14.0;
    e.bytes += 8.0 * (ns + 1.0) * e.window *
               (double)((p->steady.windows < STEADY_MAX_K ? p->steady.windows : STEADY_MAX_K) + 1);
  }
  e.limit = limit_bytes > 0.0 ? limit_bytes : sim_default_memory_limit();
  return e;
}

typedef struct tol_rule {
  const char *key;
  double refuse;        /* above this: refused                            */
  double warn;          /* above this: a warning                          */
  double value;
} tol_rule;

gs_status sim_check_tolerances(const gs_params *p, char *warn, size_t warn_size, gs_error *err)
{
  const tol_rule rules[] = {
    {"solver.rtol", 1e-2, 1e-3, p->solver.rtol},
    {"solver.atol_position_m", 1e-6, 1e-7, p->solver.atol_position},
    {"solver.atol_velocity_m_s", 1e-2, 1e-3, p->solver.atol_velocity},
    {"solver.atol_angle_rad", 1e-4, 1e-5, p->solver.atol_angle},
    {"solver.atol_rate_rad_s", 1.0, 0.1, p->solver.atol_rate},
    /* a loose steady test measures a transient: a biased level, not a
     * meaningless one (short check runs use it on purpose) */
    {"steady.tolerance", (double)INFINITY, 0.2, p->steady.tolerance},
  };
  size_t wn = 0;
  if (warn && warn_size) warn[0] = '\0';
  gs_status st = GS_OK;
  for (size_t i = 0; i < sizeof rules / sizeof rules[0]; i++) {
    const tol_rule *r = &rules[i];
    if (r->value > r->refuse) {
      gs_error_add(err, GS_EINPUT,
                   "%s = %g: too loose for a meaningful level (at most %g; the level measures "
                   "motions of micrometres, which such a tolerance does not resolve)",
                   r->key, r->value, r->refuse);
      st = GS_EINPUT;
    } else if (r->value > r->warn && warn && wn + 1 < warn_size) {
      int n = snprintf(warn + wn, warn_size - wn,
                       "%s%s = %g is loose (above %g): expect the level to move by tenths of a "
                       "dB or more with tighter settings (simulate --convergence)",
                       wn ? "\n" : "", r->key, r->value, r->warn);
      if (n > 0) wn += (size_t)n < warn_size - wn ? (size_t)n : warn_size - wn - 1;
    }
  }
  return st;
}

gs_status sim_check_memory(const gs_params *p, double limit_bytes, gs_error *err)
{
  sim_estimate e = sim_estimate_memory(p, limit_bytes);
  if (e.bytes <= e.limit) return GS_OK;
  const double GB = 1024.0 * 1024.0 * 1024.0;
  double rpm = p->operating.speed / GS_RPM;
  return gs_error_set(err, GS_EINPUT,
                      "this run would reserve about %.3g GB (%.3g measurement samples: "
                      "steady.measure_revolutions %g x the cage period %.3g s at %g rpm x "
                      "steady.sample_rate_Hz %g), more than the limit of %.3g GB; lower the "
                      "sample rate or the measured revolutions, or raise the limit with "
                      "GESOPT_MAX_MEMORY_GB",
                      e.bytes / GB, e.samples, p->steady.measure_revolutions,
                      e.window / (p->steady.sample_rate > 0.0 ? p->steady.sample_rate : 1.0), rpm,
                      p->steady.sample_rate, e.limit / GB);
}
