/*
 * sim_limits.h - what one simulation will reserve, estimated from its
 * settings before anything is allocated, and the limit it is held to.
 *
 * A run's memory is dominated by its sample buffers (sim.c, alloc_buffers):
 * with fs = steady.sample_rate_Hz, T_c the nominal cage period (2 pi /
 * omega_c, physics/geometry.h geometry_cage_speed) and m = floor(measure_revolutions T_c
 * fs) measurement samples,
 *   14 channels of m doubles (time, inner/outer ring and housing
 *      accelerations, ring positions, cage speed and orbit)   112 m bytes
 *   the spectrum: window, input and half-complex output,
 *      two amplitude arrays                                     32 m bytes
 *   the settling window, 2 x (T_c fs + 2) doubles               16 T_c fs
 * and, for the step budget, CVODE's Nordsieck history and work vectors
 * ((max order + 1) + 10 vectors of the state length; the state is at most
 * a few hundred entries, so this term is small) and the Jacobian (dense:
 * n^2 doubles).  Slow speeds make T_c long: at 1 rpm the default
 * measurement alone is 10^10 samples.
 *
 * The limit: sim_options.max_memory_bytes when set, else half the
 * machine's physical memory.  The front end sets it from the environment
 * variable GESOPT_MAX_MEMORY_GB, which raises (or lowers) it.
 */
#ifndef GS_SIM_LIMITS_H
#define GS_SIM_LIMITS_H

#include "base/err.h"
#include "physics/params.h"

typedef struct sim_estimate {
  double samples;       /* measurement samples m                           */
  double window;        /* samples per settling window                     */
  double bytes;         /* estimated peak reservation, bytes               */
  double limit;         /* the limit it was held to, bytes                 */
} sim_estimate;

/* The estimate for p (any support).  Never fails: a non-finite or huge
 * estimate is reported as such. */
sim_estimate sim_estimate_memory(const gs_params *p, double limit_bytes);

/* The default limit: half the physical memory (1 GiB when unknown). */
double sim_default_memory_limit(void);

/* GS_EINPUT when the estimate exceeds limit_bytes (<= 0: the default), with
 * the estimate, its largest term and how to raise the limit. */
gs_status sim_check_memory(const gs_params *p, double limit_bytes, gs_error *err);

/* ---- tolerance sanity --------------------------------------------------
 *
 * The level is a difference of micro-metre motions: tolerances that let
 * CVODE err by more than the motion measured make the level meaningless
 * (every tolerance at its schema maximum gives a "steady" 130.9 dB where
 * about 74.5 dB is right).  Refused (GS_EINPUT), with the reason:
 *   solver.rtol > 1e-2;  solver.atol_position_m > 1e-6 (the Hertz
 *   deflection and the clearance are a few um);  solver.atol_velocity_m_s
 *   > 1e-2;  solver.atol_angle_rad > 1e-4;  solver.atol_rate_rad_s > 1.
 * Warned (text in warn): ten times tighter than each of those bounds
 * (rtol > 1e-3, ...), where the level still moves by tenths of a dB or
 * more (docs/validation.md, convergence), and steady.tolerance > 0.2 (the
 * measurement may start on a transient: a biased level, not a meaningless
 * one, so never refused; short check runs use 0.9). */
gs_status sim_check_tolerances(const gs_params *p, char *warn, size_t warn_size, gs_error *err);

#endif
