/*
 * design.c - design vector, bounds, quantisation and unit scaling of the
 * outer loop (see design.h; shared/MODEL.md section 13).
 */
#include "optim/design.h"

#include "base/units.h"

#include <math.h>

/* The decimal grid of the design variables (docs/optimiser.md): H and H'
 * in steps of 1e-4 mm (0.1 um), alpha in steps of 1e-4 deg.  A key holds
 * the number of steps; its value in the config's unit is steps / 10^4,
 * which is the double strtod gives for that decimal (the quotient of two
 * exactly representable numbers is correctly rounded), and its SI value is
 * that times the config's unit factor, the very expression the config
 * loader evaluates.  So a design printed as a decimal and read back (best.
 * yaml, --set, a sweep's value list) is the same double as the key's. */
#define DESIGN_STEPS 1e4        /* grid steps per mm and per degree     */

static double clampd(double v, double lo, double hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

gs_status design_space_init(const gs_params *p, opt_space *s, gs_error *err)
{
  const design_params *d = &p->design;
  s->lo[OPT_N] = (double)d->n_min;
  s->hi[OPT_N] = (double)d->n_max;
  s->lo[OPT_H] = d->H_min > d->min_thickness ? d->H_min : d->min_thickness;
  s->hi[OPT_H] = d->H_max;
  s->lo[OPT_HP] = d->Hp_min > d->min_gap ? d->Hp_min : d->min_gap;
  s->hi[OPT_HP] = d->Hp_max;
  s->lo[OPT_ALPHA] = d->alpha_min;
  s->hi[OPT_ALPHA] = d->alpha_max;
  s->fixed[OPT_N] = d->fix_n;
  s->fixed[OPT_H] = d->fix_H;
  s->fixed[OPT_HP] = d->fix_Hp;
  s->fixed[OPT_ALPHA] = d->fix_alpha;

  static const char *const names[OPT_NVAR] = {"arc count n", "beam thickness H",
                                              "groove gap H'", "transition angle alpha"};
  gs_error_clear(err);
  if (d->n_min < 1 && !d->fix_n)
    gs_error_add(err, GS_EINPUT, "design: n_min must be >= 1, found %d", d->n_min);
  for (int v = 0; v < OPT_NVAR; v++) {
    if (s->fixed[v]) continue;
    if (!isfinite(s->lo[v]) || !isfinite(s->hi[v]) || s->lo[v] > s->hi[v])
      gs_error_add(err, GS_EINPUT,
                   "design: bounds of the %s are empty or not finite "
                   "(lower %g, upper %g SI, manufacturing minimum included)",
                   names[v], s->lo[v], s->hi[v]);
    if (v != OPT_N && s->lo[v] <= 0.0 && v != OPT_ALPHA)
      gs_error_add(err, GS_EINPUT, "design: lower bound of the %s must be > 0", names[v]);
  }
  if (err && err->code != GS_OK) return err->code;

  s->start.n = p->ges.arc_count;
  s->start.H = p->ges.beam_thickness;
  s->start.Hp = p->ges.groove_gap;
  s->start.alpha = p->ges.transition_angle;
  s->nfree = 0;
  for (int v = 0; v < OPT_NVAR; v++) {
    if (s->fixed[v]) continue;
    /* equal bounds fix the variable at the bound, not at the config's
     * ges.* value: clamped first, then marked fixed */
    design_set(&s->start, v, clampd(design_get(&s->start, v), s->lo[v], s->hi[v]));
    if (s->lo[v] == s->hi[v]) {
      s->fixed[v] = 1;
      continue;
    }
    s->free_var[s->nfree++] = v;
  }
  return GS_OK;
}

opt_key design_key(const opt_design *d)
{
  opt_key k;
  k.n = d->n;
  /* from the config unit's value, so a grid value maps to its own key */
  k.H = llround(d->H / GS_MM * DESIGN_STEPS);
  k.Hp = llround(d->Hp / GS_MM * DESIGN_STEPS);
  k.alpha = llround(d->alpha / GS_DEG * DESIGN_STEPS);
  return k;
}

double design_key_value(const opt_key *k, int var)
{
  switch (var) {
  case OPT_N: return (double)k->n;
  case OPT_H: return (double)k->H / DESIGN_STEPS;
  case OPT_HP: return (double)k->Hp / DESIGN_STEPS;
  default: return (double)k->alpha / DESIGN_STEPS;
  }
}

opt_design design_from_key(const opt_key *k)
{
  opt_design d;
  d.n = k->n;
  d.H = design_key_value(k, OPT_H) * GS_MM;
  d.Hp = design_key_value(k, OPT_HP) * GS_MM;
  d.alpha = design_key_value(k, OPT_ALPHA) * GS_DEG;
  return d;
}

opt_design design_quantise(const opt_design *d)
{
  opt_key k = design_key(d);
  return design_from_key(&k);
}

void design_quantise_params(gs_params *p)
{
  opt_design d = {p->ges.arc_count, p->ges.beam_thickness, p->ges.groove_gap,
                  p->ges.transition_angle};
  opt_design q = design_quantise(&d);
  p->ges.beam_thickness = q.H;
  p->ges.groove_gap = q.Hp;
  p->ges.transition_angle = q.alpha;
}

int design_key_equal(const opt_key *a, const opt_key *b)
{
  return a->n == b->n && a->H == b->H && a->Hp == b->Hp && a->alpha == b->alpha;
}

double design_get(const opt_design *d, int var)
{
  switch (var) {
  case OPT_N: return (double)d->n;
  case OPT_H: return d->H;
  case OPT_HP: return d->Hp;
  default: return d->alpha;
  }
}

void design_set(opt_design *d, int var, double value)
{
  switch (var) {
  case OPT_N: d->n = (int)lround(value); break;
  case OPT_H: d->H = value; break;
  case OPT_HP: d->Hp = value; break;
  default: d->alpha = value; break;
  }
}

int design_free_index(const opt_space *s, int var)
{
  for (int j = 0; j < s->nfree; j++)
    if (s->free_var[j] == var) return j;
  return -1;
}

double design_to_unit(const opt_space *s, int var, double value)
{
  double w = s->hi[var] - s->lo[var];
  if (w <= 0.0) return 0.5;
  if (var == OPT_N) {
    double cells = w + 1.0;
    return clampd((round(value) - s->lo[var] + 0.5) / cells, 0.0, 1.0);
  }
  return clampd((value - s->lo[var]) / w, 0.0, 1.0);
}

double design_from_unit(const opt_space *s, int var, double u)
{
  double w = s->hi[var] - s->lo[var];
  u = clampd(isfinite(u) ? u : 0.5, 0.0, 1.0);
  if (var == OPT_N) {
    double cells = w + 1.0;
    double k = floor(u * cells);
    if (k > w) k = w;
    return s->lo[var] + k;
  }
  return s->lo[var] + u * w;
}

void design_apply(const gs_params *base, const opt_design *d, gs_params *out)
{
  *out = *base;
  out->ges.arc_count = d->n;
  out->ges.beam_thickness = d->H;
  out->ges.groove_gap = d->Hp;
  out->ges.transition_angle = d->alpha;
}
