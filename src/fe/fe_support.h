/*
 * fe_support.h - the FE-reduced support of ges.coupling fe (docs/model.md
 * "The FE-reduced support"): the outer ring, the sleeve and the GES of
 * fe_ges.h condensed onto the ring coordinates the dynamics carries (the
 * translation y, z and the raceway harmonics a_k, b_k, k = 2..K: the
 * boundary), plus the fixed-interface modes below a cutoff (the interior:
 * Craig-Bampton), built once per design in a process and handed to the
 * model as matrices.  Module prefix fe_support_.
 *
 * The boundary is fe_ges_reduce's, the raceway's tangential displacement
 * free (condensed), on the product's mesh (level 1).  The interior modes
 * are the structure's with the raceway and the body held, mass-normalised:
 * stiffness lam_i = omega_i^2, unit mass, and their mass coupling Mib with
 * the boundary.
 *
 * The cache holds the last FE_SUPPORT_CACHE designs (and, with
 * fe_support_set_dir, a copy of each on disk beside the run's store), keyed by the bytes of
 * the layout (every number the FE reads), K, the cutoff and the cap;
 * fe_support_get copies the matrices out, so an entry may be evicted while
 * a copy is in use.  It is safe to call from several threads (one lock
 * around lookup and build: two threads that need different designs build
 * them one after the other).
 */
#ifndef GS_FE_SUPPORT_H
#define GS_FE_SUPPORT_H

#include "base/err.h"
#include "physics/params.h"

#define FE_SUPPORT_CACHE 16
#define FE_SUPPORT_HOT 256   /* stress hot spots of the beams and posts      */

typedef struct fe_support {
  int K, d;            /* harmonics, boundary coordinates 2 + 2 (K - 1)    */
  int ni;              /* interior modes                                    */
  int capped;          /* 1: the cap, not the cutoff, ended the interior    */
  double f_cut;        /* the interior's cutoff, Hz                         */
  double *Kd;          /* boundary stiffness, d x d row-major, N/m          */
  double *Kring;       /* its share in the ring and the sleeve, N/m         */
  double *M;           /* boundary (Guyan) mass, kg                         */
  double *lam;         /* interior omega_i^2 [ni], rad^2/s^2                */
  double *Mib;         /* interior-boundary mass coupling [ni x d], kg^0.5  */
  int np;              /* stress hot spots (FE_SUPPORT_HOT at most)         */
  double *S;           /* their stress per unit coordinate [np x 3 x (d + ni)]:
                          fe_ges_matrices                                   */
  double k_radial;     /* translation with the flexure condensed, N/m       */
  double interface_Hz; /* lowest fixed-interface mode, Hz                   */
  double build_s;      /* wall time of its build in this process, served
                          or not (0: read from disk), s                     */
  int cached;          /* 1: served from the cache                         */
} fe_support;

/* The reduced support of p's design at K harmonics (K = 1: the raceway
 * translating rigidly) with the interior modes below f_cut Hz (0: none),
 * at most ni_max.  GS_EINPUT when the layout is refused (the post
 * constraint), GS_ESOLVER, GS_ENOMEM.  Free with fe_support_free. */
gs_status fe_support_get(const gs_params *p, int K, double f_cut, int ni_max, fe_support *out,
                         gs_error *err);
void fe_support_free(fe_support *s);

/* The largest von Mises stress (Pa) at the hot spots for the boundary
 * coordinates xb [d] and the interior modes' q [ni] (NULL: zero). */
double fe_support_stress(const fe_support *s, const double *xb, const double *q);

/* Builds, cache hits and loads from disk since the start of the process
 * (bench, tests; loads may be NULL). */
void fe_support_counters(long *builds, long *hits, long *loads);

/* Keep a copy of every reduction built from now on in DIR/fe-cache (the
 * run folder beside its store), and look there before building: a resumed
 * run, another MPI rank or a later command on the same folder never
 * rebuilds a design.  The file's key is the layout's bytes, K, the cutoff,
 * the cap, the hot-spot count and GS_MODEL_REVISION; a file of another key
 * is not read.  NULL or "": no copy (the process cache alone).  Best
 * effort: a folder that cannot be written only costs the build. */
/* Empty the process cache (what a new process starts with). */
void fe_support_clear(void);

#define FE_SUPPORT_DIR "fe-cache"
void fe_support_set_dir(const char *dir);

#endif
