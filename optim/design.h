/*
 * design.h - the design vector of the outer loop (shared/MODEL.md section
 * 13): arc count n (integer), beam thickness H, groove gap H' and transition
 * angle alpha of the groove elastic support.
 *
 * Three representations:
 *   opt_design   SI values (m, rad) as they go into gs_params.ges;
 *   opt_key      the quantised design, the evaluation store's key:
 *                n, H and H' in steps of 1e-4 mm, alpha in steps of
 *                1e-4 deg (the decimal grid of docs/optimiser.md).
 *                Every design the optimiser evaluates is first rounded to its
 *                key and evaluated AT the key's value (design_from_key), so a
 *                stored result stands for exactly the design it was computed
 *                for, and a replayed run gets bit-identical objective values;
 *   unit coords  what NLopt sees: each free variable scaled to [0, 1] over its
 *                bounds.  The integer n maps to equal cells: with
 *                N = n_max - n_min + 1, u in [k/N, (k+1)/N) is n = n_min + k
 *                (u = 1 belongs to n_max); n's unit value is its cell centre.
 *
 * Bounds come from design_params; min_thickness and min_gap (manufacturing
 * minima) are simple bounds, so they are folded into the lower bounds of H
 * and H' here (and still reported as constraints).  A variable is fixed when
 * its fix_ flag is set (it keeps the base config's value, p->ges) or its
 * bounds coincide (it is held at that bound); a free one starts from
 * p->ges, clamped into its bounds.
 */
#ifndef GS_DESIGN_H
#define GS_DESIGN_H

#include "base/err.h"
#include "physics/params.h"

#define OPT_NVAR 4

typedef enum opt_var { OPT_N = 0, OPT_H, OPT_HP, OPT_ALPHA } opt_var;

typedef struct opt_design {
  int n;           /* arc count                                              */
  double H;        /* beam thickness, m                                      */
  double Hp;       /* groove gap H', m                                       */
  double alpha;    /* transition angle, rad                                  */
} opt_design;

typedef struct opt_key {
  int n;           /* arc count (0 for the design-independent rigid runs)    */
  long long H;     /* beam thickness, units of 0.1 um                        */
  long long Hp;    /* groove gap, units of 0.1 um                            */
  long long alpha; /* transition angle, units of 1e-4 deg                    */
} opt_key;

typedef struct opt_space {
  double lo[OPT_NVAR];  /* lower bounds: n (as a number), m, m, rad          */
  double hi[OPT_NVAR];  /* upper bounds, same units                          */
  int fixed[OPT_NVAR];  /* 1: held at start's value                          */
  opt_design start;     /* base design, free variables clamped into bounds   */
  int nfree;            /* number of free variables                          */
  int free_var[OPT_NVAR]; /* their opt_var indices, in opt_var order         */
} opt_space;

/* Design space from p->design (bounds, fixed flags) and p->ges (start).
 * GS_EINPUT for inverted or non-finite bounds, n_min < 1. */
gs_status design_space_init(const gs_params *p, opt_space *s, gs_error *err);
/* The position of variable var (opt_var) among s's free variables, -1
 * when it is fixed. */
int design_free_index(const opt_space *s, int var);

/* Quantise / de-quantise (round half away from zero).  design_from_key
 * builds value = (steps / 10^4) x unit factor, the double the config
 * loader makes of the printed decimal, so every path that builds a design
 * (optimiser, sweep, studies, simulate from best.yaml) gets the same bits. */
opt_key design_key(const opt_design *d);
opt_design design_from_key(const opt_key *k);
/* The key's value of variable var in the config's unit (n; mm; mm; deg):
 * the decimal best.json and best.yaml print. */
double design_key_value(const opt_key *k, int var);
/* design_from_key(design_key(d)) */
opt_design design_quantise(const opt_design *d);
/* Snap p->ges's H, H' and alpha to the grid (n is an integer already). */
void design_quantise_params(gs_params *p);
int design_key_equal(const opt_key *a, const opt_key *b);

/* Value of variable var of d (n as a double), and setting it (n rounded). */
double design_get(const opt_design *d, int var);
void design_set(opt_design *d, int var, double value);

/* Unit coordinate of a value of variable var and back (n: cells, see top). */
double design_to_unit(const opt_space *s, int var, double value);
double design_from_unit(const opt_space *s, int var, double u);

/* *out = *base with the design written into out->ges (the base is never
 * modified; out may not alias base). */
void design_apply(const gs_params *base, const opt_design *d, gs_params *out);

#endif
