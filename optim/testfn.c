/*
 * testfn.c - analytic stand-in for the simulator and the static model, with
 * a known optimum (see testfn.h).
 */
#include "optim/testfn.h"
#include "base/units.h"
#include "physics/geometry.h"
#include "signal/sensor.h"

#include <math.h>
#include <string.h>

static double load_term(double load)
{
  return 10.0 * log10((load > 1.0 ? load : 1.0) / 1000.0);
}

double testfn_level(int n, double H, double Hp, double alpha, double load, double speed)
{
  double dn = (double)n - 23.0;
  double dH = (H - 0.43e-3) / 0.1e-3;
  double dHp = (Hp - 0.9e-3) / 0.4e-3;
  double da = (alpha - 2.7 * GS_PI / 180.0) / (GS_PI / 180.0);
  return 70.0 + 0.05 * dn * dn + dH * dH + 0.5 * dHp * dHp + 0.3 * da * da + load_term(load) +
         2.0 * speed / 1000.0;
}

double testfn_fidelity_dB(const testfn_ctx *t, int slices, double measure_revolutions)
{
  double b = 0.0;
  if (t->fidelity_dB != 0.0 && slices > 0) b += t->fidelity_dB * 6.0 / (double)slices;
  if (t->window_dB != 0.0 && measure_revolutions > 0.0) b += t->window_dB * 2.0 / measure_revolutions;
  return b;
}

double testfn_damping_dB(const testfn_ctx *t, const gs_params *p)
{
  if (t->damping_dB == 0.0 || p->ring.flexure != RING_MODAL || !(p->ges.damping_ratio > 0.0))
    return 0.0;
  return t->damping_dB * (t->damping_ref / p->ges.damping_ratio - 1.0);
}

double testfn_sensor_dB(const gs_params *p)
{
  if (gs_sensor_kind(&p->sensor) == SENSOR_NONE) return 0.0;
  const double fc = geometry_cage_speed(&p->bearing, p->operating.speed) / (2.0 * GS_PI);
  const double f = p->bearing.roller_count * fc;
  double g[2] = {0.0, 0.0};
  if (sensor_gains(&p->sensor, TESTFN_SENSOR_SCALE_KG, 2, f, g, NULL) != GS_OK) return (double)NAN;
  return 10.0 * log10(g[1]);
}

gs_status testfn_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  (void)err;
  testfn_ctx *t = ctx;
  long c;
#pragma omp atomic capture
  c = ++t->calls;
  memset(r, 0, sizeof *r);
  const operating_params *op = &p->operating;
  const ges_params *g = &p->ges;
  if (t->log && c <= t->log_cap)
    t->log[c - 1] = (testfn_call){(int)p->model.support, g->arc_count, g->beam_thickness,
                                  g->groove_gap, g->transition_angle, op->radial_load, op->speed,
                                  p->model.slices, p->steady.measure_revolutions,
                                  p->steady.max_revolutions};
  const double fid = testfn_fidelity_dB(t, p->model.slices, p->steady.measure_revolutions);
  r->status = GS_OK;
  r->steady = 1;
  if (p->model.support == SUPPORT_RIGID) {
    r->level_dB = 75.0 + load_term(op->radial_load) + 2.0 * op->speed / 1000.0 + fid;
  } else if (t->fail_Hp_above > 0.0 && g->groove_gap > t->fail_Hp_above &&
             op->speed > t->fail_speed_above) {
    r->steady = 0;
    r->status = GS_ENOTSTEADY;
    r->level_dB = (double)NAN;
    strcpy(r->reason, "test: not steady above the H' limit");
  } else {
    r->level_dB = testfn_level(g->arc_count, g->beam_thickness, g->groove_gap,
                                 g->transition_angle, op->radial_load, op->speed) + fid +
                  testfn_damping_dB(t, p);
  }
  r->a_rms = isfinite(r->level_dB) ? 9.81e-3 * pow(10.0, r->level_dB / 20.0) : 0.0;
  r->has_sensor = gs_sensor_kind(&p->sensor);
  r->sensor_level_dB = r->has_sensor ? r->level_dB + testfn_sensor_dB(p) : (double)NAN;
  r->steps = 100 + (long)g->arc_count;
  if (t->cancel_after > 0 && c >= t->cancel_after && t->cancel) *t->cancel = 1;
  return GS_OK;
}

gs_status testfn_static(void *ctx, const gs_params *p, double load, opt_static *s,
                          gs_error *err)
{
  const testfn_ctx *t = ctx;
  const ges_params *g = &p->ges;
  if (g->arc_count < 1 || g->beam_thickness <= 0.0)
    return GS_FAIL(err, GS_EINPUT, "test static: bad design");
  double h = g->beam_thickness / 0.4e-3;
  s->k_radial = 1e7 * ((double)g->arc_count / 24.0) * h * h * h;
  s->deflection = load / s->k_radial;
  s->stress_max = 100e6 * (load / 1000.0) * (24.0 / (double)g->arc_count) / (h * h);
  if (t && t->stress_fidelity != 0.0)
    s->stress_max *= 1.0 + t->stress_fidelity * ((double)p->model.slices - 6.0) / 10.0;
  return GS_OK;
}
