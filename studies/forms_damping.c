/*
 * forms_damping.c - the break-even support damping of the model-form
 * spread at one operating point (forms.h, forms_spread_damping): every
 * form's D = L_GES - L_rigid as a function of the support damping ratio
 * zeta (ges.damping_ratio = ring.damping_ratio = zeta), searched by
 * optim/breakeven.h over design.damping_low..design.damping_high.
 *
 * Each damping is a model key, so each (form, zeta) has its own study hash
 * and store file; they are kept apart from the spread's own in
 * DIR/damping.  Every batch of the search (both ends of all eight forms,
 * then one midpoint per open bracket) goes through study_evaluate at once,
 * so it runs on the setup's threads and a resumed run serves every stored
 * point: the bisection asks for the same dampings again, since each
 * midpoint follows from stored levels.
 */
#include "studies/forms.h"

#include "base/alloc.h"
#include "io/fileio.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct damping_ctx {
  const gs_params *p;     /* the spread's config                            */
  const forms_spread *f;  /* its rows and rigid level                      */
  study_setup s;          /* out_dir: DIR/damping                           */
  int runs, served;       /* requests, of them served from the store        */
} damping_ctx;

/* breakeven_fn: D of the rows item[] at the dampings zeta[]. */
static gs_status damping_eval(void *vctx, int count, const int *item, const double *zeta,
                              double *diff, gs_error *err)
{
  damping_ctx *c = vctx;
  gs_params *ps = gs_malloc((size_t)count * sizeof *ps);
  study_req *req = gs_calloc((size_t)count, sizeof *req);
  gs_status st = GS_OK;
  if (!ps || !req) {
    st = GS_FAIL(err, GS_ENOMEM, "forms: break-even damping: out of memory");
    goto cleanup;
  }
  for (int k = 0; k < count; k++) {
    const forms_row *r = &c->f->row[item[k]];
    ps[k] = *c->p;
    ps[k].ring.flexure = r->flexure;
    ps[k].ges.coupling = r->coupling;
    ps[k].ges.damping_ratio = zeta[k];
    ps[k].ring.damping_ratio = zeta[k];
    ps[k].model.support = SUPPORT_GES;
    req[k].p = &ps[k];
    req[k].support = SUPPORT_GES;
  }
  st = study_evaluate(&c->s, study_hash(c->p), "forms damping", count, req, err);
  if (st != GS_OK) goto cleanup;
  for (int k = 0; k < count; k++) {
    const study_req *q = &req[k];
    c->runs++;
    c->served += q->served;
    diff[k] = q->status == GS_OK && q->r.steady && isfinite(q->r.level_dB)
                  ? q->r.level_dB - c->f->rigid_dB
                  : (double)NAN;
  }
cleanup:
  gs_free(ps);
  gs_free(req);
  return st;
}

gs_status forms_spread_damping(const gs_params *p, const study_setup *s, forms_spread *f,
                               gs_error *err)
{
  const design_params *d = &p->design;
  f->damping_searched = 0;
  f->damping_low = d->damping_low;
  f->damping_high = d->damping_high;
  f->damping_tolerance = d->damping_tolerance;
  f->damping_ges = p->ges.damping_ratio;
  f->damping_ring = p->ring.damping_ratio;
  f->damping_runs = f->damping_served = f->damping_batches = 0;
  for (int i = 0; i < FORMS_COUNT; i++)
    memset(&f->row[i].damping, 0, sizeof f->row[i].damping);
  if (!f->rigid_steady) return GS_OK; /* no D without the rigid level */
  damping_ctx c = {.p = p, .f = f, .s = *s};
  char dir[4200];
  if (s->out_dir) {
    snprintf(dir, sizeof dir, "%s/damping", s->out_dir);
    gs_status st = fileio_mkdir_p(dir, err);
    if (st != GS_OK) return st;
    c.s.out_dir = dir;
  }
  /* the assumed damping narrows the bracket where it is one ratio */
  double z0[FORMS_COUNT], d0[FORMS_COUNT];
  const int one = p->ges.damping_ratio == p->ring.damping_ratio;
  for (int i = 0; i < FORMS_COUNT; i++) {
    z0[i] = one ? p->ges.damping_ratio : (double)NAN;
    d0[i] = f->row[i].difference_dB;
  }
  breakeven be[FORMS_COUNT];
  gs_status st = breakeven_search(FORMS_COUNT, z0, d0, d->damping_low, d->damping_high,
                                  d->damping_tolerance, damping_eval, &c, be,
                                  &f->damping_batches, err);
  f->damping_runs = c.runs;
  f->damping_served = c.served;
  if (st != GS_OK) return st;
  for (int i = 0; i < FORMS_COUNT; i++) f->row[i].damping = be[i];
  f->damping_searched = 1;
  return GS_OK;
}
