/* bench_fe.c - `make bench` section 5: the cost of the finite-element
 * reference of the outer ring on the GES (src/fe/fe_ges.h) for one design,
 * as `stiffness --fe` runs it: level 1 (the product's mesh) with the
 * radial stiffness, the cos-law stiffness, 48 modes and one beam with its
 * posts, and level 2 (the convergence check).  Times are this thread's CPU
 * time (CLOCK_THREAD_CPUTIME_ID), best of the repeats, so that other load
 * on the machine inflates them less than wall time. */
#include "bench/bench_fe.h"
#include "base/units.h"
#include "fe/fe_ges.h"
#include "io/config.h"

#include <stdio.h>
#include <time.h>

static double cpu_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Best-of-repeats CPU seconds of one level; *dof and *k receive its size
 * and radial stiffness. */
static int one(const fe_ges_layout *L, int level, int repeats, double *best, int *dof, double *k)
{
  *best = 1e300;
  for (int i = 0; i < repeats; i++) {
    gs_error e;
    fe_ges_result r;
    double K[2][2];
    const double t0 = cpu_s();
    if (fe_ges_analyse(L, level, 0.0, NULL, NULL, 48, &r, &e) != GS_OK ||
        fe_ges_beam_stiffness(L, FE_GES_ONE_BEAM, level, K, &e) != GS_OK) {
      printf("   level %d failed: %s\n", level, e.msg);
      return 1;
    }
    const double t = cpu_s() - t0;
    if (t < *best) *best = t;
    *dof = r.dof;
    *k = r.k_radial;
  }
  return 0;
}

int bench_fe(int repeats)
{
  printf("\n5. finite-element reference of the ring on the GES (stiffness --fe): one design, "
         "CPU s of one thread, best of %d\n", repeats);
  printf("%-22s %8s %10s %12s %8s %10s %12s\n", "design", "dof", "level 1 s", "k_radial", "dof",
         "level 2 s", "k_radial");
  struct { const char *name; int n; double H, Hp, alpha; } d[2] = {
    {"default (24/0.4/1.2/2.5)", 24, 0.4e-3, 1.2e-3, 2.5}, {"make-run (22/0.65/1.6/4.25)", 22, 0.65e-3, 1.6e-3, 4.25}};
  int bad = 0;
  for (int i = 0; i < 2; i++) {
    gs_params p;
    cfg_defaults(&p);
    p.ges.arc_count = d[i].n;
    p.ges.beam_thickness = d[i].H;
    p.ges.groove_gap = d[i].Hp;
    p.ges.transition_angle = d[i].alpha * GS_DEG;
    fe_ges_layout L;
    gs_error e;
    if (fe_ges_layout_init(&p, &L, &e) != GS_OK) {
      printf("%-22s %s\n", d[i].name, e.msg);
      bad = 1;
      continue;
    }
    double t1 = 0.0, t2 = 0.0, k1 = 0.0, k2 = 0.0;
    int n1 = 0, n2 = 0;
    if (one(&L, 1, repeats, &t1, &n1, &k1) || one(&L, 2, 1, &t2, &n2, &k2)) {
      bad = 1;
      continue;
    }
    printf("%-22s %8d %10.2f %12.4e %8d %10.2f %12.4e  (change %.2f %%)\n", d[i].name, n1, t1, k1,
           n2, t2, k2, 100.0 * (k1 - k2) / k2);
  }
  printf("(level 1: mesh, factorisation, body-force and cos-law solves, 48 ARPACK modes, one beam "
         "with its posts; level 2: every division doubled, once)\n");
  return bad;
}
