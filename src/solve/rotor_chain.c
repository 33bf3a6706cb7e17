/*
 * rotor_chain.c - the stiffness chain from the bearing to the rotor and the
 * critical speeds at every envelope point (rotor_chain.h).
 */
#include "solve/rotor_chain.h"

#include "base/units.h"
#include "physics/ges.h"
#include "physics/ring.h"
#include "physics/support.h"
#include "solve/qs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RPM_PER_RAD_S (60.0 / (2.0 * GS_PI))

gs_status rotor_chain_ges(const gs_params *p, double *k_ges, double *c_ges, gs_error *err)
{
  ges_beam b;
  gs_status st = ges_beam_init(&p->ges, &b, err);
  if (st != GS_OK) return st;
  gs_status sk = support_radial_stiffness(p, k_ges, err);
  if (sk != GS_OK) return sk;
  ring_modes ring;
  st = ring_init_model(p, &ring, err);
  if (st != GS_OK) return st;
  /* model.c: beta = 2 zeta / sqrt(k / m_o), c = beta k */
  *c_ges = (*k_ges > 0.0 && ring.mass > 0.0)
               ? 2.0 * p->ges.damping_ratio * sqrt(*k_ges * ring.mass)
               : 0.0;
  return GS_OK;
}

void rotor_chain_model(const gs_params *p, double k_bearing, double k_ges, double c_ges,
                       rotor_model *m)
{
  const rotor_params *r = &p->rotor;
  memset(m, 0, sizeof *m);
  m->mass = r->mass;
  m->I_d = r->transverse_inertia;
  m->I_p = r->polar_inertia;
  m->a[0] = r->ges_position;
  m->a[1] = r->other_position;
  m->k_b = k_bearing;
  m->k_g = k_ges;
  m->c_g = c_ges;
  m->k_o = r->other_stiffness;
  m->c_o = r->other_damping;
}

double rotor_chain_top_speed(const gs_params *p)
{
  double top = p->operating.speed;
  for (int i = 0; i < p->envelope.count; i++)
    if (p->envelope.point[i].speed > top) top = p->envelope.point[i].speed;
  return 1.2 * top;
}

gs_status rotor_chain_point_eval(const gs_params *p, double k_ges, double c_ges, double load,
                                 double speed, rotor_chain_point *out, gs_error *err)
{
  memset(out, 0, sizeof *out);
  out->load = load;
  out->speed = speed;
  gs_status st = qs_bearing_stiffness(p, load, speed, &out->k_bearing, err);
  if (st != GS_OK) return st;
  rotor_model m;
  rotor_chain_model(p, out->k_bearing, k_ges, c_ges, &m);
  out->k_support = rotor_series(out->k_bearing, k_ges);
  rotor_ges_support(&m, speed, &out->k_sync, &out->c_sync);
  st = rotor_critical_speeds(&m, rotor_chain_top_speed(p), &out->crit, err);
  if (st != GS_OK) return st;
  out->margin = rotor_margin(&out->crit, speed);
  return GS_OK;
}

gs_status rotor_chain_worst_margin(const gs_params *p, double k_ges, double c_ges,
                                   double *margin, int *worst, gs_error *err)
{
  *margin = INFINITY;
  *worst = -1;
  for (int i = 0; i < p->envelope.count; i++) {
    rotor_chain_point pt;
    const envelope_point *e = &p->envelope.point[i];
    gs_status st = rotor_chain_point_eval(p, k_ges, c_ges, e->radial_load, e->speed, &pt, err);
    if (st != GS_OK) return st;
    if (*worst < 0 || pt.margin < *margin) {
      *margin = pt.margin;
      *worst = i;
    }
  }
  return GS_OK;
}

static json_t *rpm_list(const double *v, int n)
{
  json_t *a = json_array();
  for (int i = 0; a && i < n; i++)
    if (json_array_append_new(a, json_real(v[i] * RPM_PER_RAD_S))) {
      json_decref(a);
      return NULL;
    }
  return a;
}

json_t *rotor_chain_point_json(const rotor_chain_point *pt)
{
  json_t *o = json_object();
  if (!o) return NULL;
  int bad = 0;
  bad |= json_object_set_new(o, "radial_load_N", json_real(pt->load));
  bad |= json_object_set_new(o, "speed_rpm", json_real(pt->speed * RPM_PER_RAD_S));
  bad |= json_object_set_new(o, "bearing_stiffness_N_per_m", json_real(pt->k_bearing));
  bad |= json_object_set_new(o, "ges_support_stiffness_N_per_m", json_real(pt->k_support));
  bad |= json_object_set_new(o, "support_stiffness_at_speed_N_per_m", json_real(pt->k_sync));
  bad |= json_object_set_new(o, "support_damping_at_speed_N_s_per_m", json_real(pt->c_sync));
  bad |= json_object_set_new(o, "critical_speeds_rpm", rpm_list(pt->crit.forward, pt->crit.nforward));
  bad |= json_object_set_new(o, "backward_critical_speeds_rpm",
                             rpm_list(pt->crit.backward, pt->crit.nbackward));
  bad |= json_object_set_new(o, "margin_pct",
                             isfinite(pt->margin) ? json_real(pt->margin * 100.0) : json_null());
  bad |= json_object_set_new(o, "campbell_top_rpm", json_real(pt->crit.speed_max * RPM_PER_RAD_S));
  if (bad) {
    json_decref(o);
    return NULL;
  }
  return o;
}

gs_status rotor_chain_json(const gs_params *p, int with_operating, json_t **out, gs_error *err)
{
  *out = NULL;
  double k_ges, c_ges;
  gs_status st = rotor_chain_ges(p, &k_ges, &c_ges, err);
  if (st != GS_OK) return st;
  const rotor_params *r = &p->rotor;
  json_t *o = json_object();
  json_t *pts = json_array();
  if (!o || !pts) goto oom;
  int bad = 0;
  bad |= json_object_set_new(o, "mass_kg", json_real(r->mass));
  bad |= json_object_set_new(o, "transverse_inertia_kg_m2", json_real(r->transverse_inertia));
  bad |= json_object_set_new(o, "polar_inertia_kg_m2", json_real(r->polar_inertia));
  bad |= json_object_set_new(o, "ges_position_m", json_real(r->ges_position));
  bad |= json_object_set_new(o, "other_position_m", json_real(r->other_position));
  bad |= json_object_set_new(o, "other_stiffness_N_per_m", json_real(r->other_stiffness));
  bad |= json_object_set_new(o, "other_damping_N_s_per_m", json_real(r->other_damping));
  bad |= json_object_set_new(o, "ges_stiffness_N_per_m", json_real(k_ges));
  bad |= json_object_set_new(o, "ges_damping_N_s_per_m", json_real(c_ges));
  bad |= json_object_set_new(o, "required_margin_pct",
                             json_real(p->design.critical_speed_margin * 100.0));
  if (bad) goto oom;
  rotor_chain_point pt;
  if (with_operating) {
    st = rotor_chain_point_eval(p, k_ges, c_ges, p->operating.radial_load, p->operating.speed, &pt,
                                err);
    if (st != GS_OK) goto fail;
    /* the operating point's figures at the top level, as the issue names them */
    json_t *op = rotor_chain_point_json(&pt);
    if (!op) goto oom;
    const char *key;
    json_t *v;
    json_object_foreach(op, key, v) {
      if (json_object_set(o, key, v)) {
        json_decref(op);
        goto oom;
      }
    }
    json_decref(op);
  }
  double worst = INFINITY;
  for (int i = 0; i < p->envelope.count; i++) {
    const envelope_point *e = &p->envelope.point[i];
    st = rotor_chain_point_eval(p, k_ges, c_ges, e->radial_load, e->speed, &pt, err);
    if (st != GS_OK) goto fail;
    if (pt.margin < worst) worst = pt.margin;
    json_t *q = rotor_chain_point_json(&pt);
    if (!q || json_array_append_new(pts, q)) goto oom;
  }
  bad |= json_object_set_new(o, "envelope_min_margin_pct",
                             isfinite(worst) ? json_real(worst * 100.0) : json_null());
  if (p->design.critical_speed_margin > 0.0)
    bad |= json_object_set_new(o, "margin_met",
                               json_boolean(worst >= p->design.critical_speed_margin));
  bad |= json_object_set_new(o, "envelope", pts);
  pts = NULL;
  if (bad) goto oom;
  *out = o;
  return GS_OK;
oom:
  st = gs_error_set(err, GS_ENOMEM, "rotor: out of memory");
fail:
  json_decref(pts);
  json_decref(o);
  return st;
}

/* A TOML float: %.17g, with ".0" where it would read as an integer. */
static void toml_real(FILE *f, double v)
{
  char b[40];
  snprintf(b, sizeof b, "%.17g", v);
  fputs(b, f);
  if (!strpbrk(b, ".eEn")) fputs(".0", f);
}

static void toml_list(FILE *f, const char *name, const double *v, int n)
{
  fprintf(f, "%s = [", name);
  for (int i = 0; i < n; i++) {
    if (i) fputs(", ", f);
    toml_real(f, v[i]);
  }
  fputs("]\n", f);
}

/* The ROSS file's frequencies: 0 to ROSS_TOP x the highest forward
 * critical speed (of the operating point and every envelope point) in
 * ROSS_STEPS equal steps, with the envelope speeds merged in, ascending and
 * distinct.  Their count, or -1 with err set. */
#define ROSS_STEPS 48
#define ROSS_TOP 1.25
#define ROSS_MAX (ROSS_STEPS + 1 + GS_MAX_ENVELOPE)
static int ross_frequencies(const gs_params *p, double k_ges, double c_ges, double *w,
                            double *w_crit, gs_error *err)
{
  double top = 0.0;
  for (int i = -1; i < p->envelope.count; i++) {
    const double load = i < 0 ? p->operating.radial_load : p->envelope.point[i].radial_load;
    const double speed = i < 0 ? p->operating.speed : p->envelope.point[i].speed;
    rotor_chain_point pt;
    if (rotor_chain_point_eval(p, k_ges, c_ges, load, speed, &pt, err) != GS_OK) return -1;
    for (int k = 0; k < pt.crit.nforward; k++) top = fmax(top, pt.crit.forward[k]);
  }
  *w_crit = top;
  const double w_top = ROSS_TOP * fmax(top, rotor_chain_top_speed(p) / 1.2);
  int n = 0;
  for (int i = 0; i <= ROSS_STEPS; i++) w[n++] = w_top * i / ROSS_STEPS;
  for (int i = 0; i < p->envelope.count; i++) {
    const double x = p->envelope.point[i].speed;
    int j = 0;
    while (j < n && w[j] < x) j++;
    if (j < n && w[j] == x) continue;
    memmove(&w[j + 1], &w[j], (size_t)(n - j) * sizeof w[0]);
    w[j] = x;
    n++;
  }
  return n;
}

gs_status rotor_chain_ross_write(const gs_params *p, FILE *f, gs_error *err)
{
  double k_ges, c_ges;
  gs_status st = rotor_chain_ges(p, &k_ges, &c_ges, err);
  if (st != GS_OK) return st;
  if (p->rotor.ges_node < 0)
    return GS_FAIL(err, GS_EINPUT, "rotor.ges_node is not set: give the shaft node of the GES "
                   "bearing in the ROSS rotor model (--set rotor.ges_node=N), the BearingElement's n");
  double w[ROSS_MAX], k[ROSS_MAX], c[ROSS_MAX], zero[ROSS_MAX], w_crit = 0.0;
  const int n = ross_frequencies(p, k_ges, c_ges, w, &w_crit, err);
  if (n < 0) return err->code;
  /* k_b at the operating load and the speed of each frequency (the
   * frequency of a ROSS bearing is the spin speed); below the lowest
   * envelope speed it is held at that speed's (the quasi-static model
   * needs a running cage) */
  double w_lo = p->operating.speed;
  for (int i = 0; i < p->envelope.count; i++) w_lo = fmin(w_lo, p->envelope.point[i].speed);
  for (int i = 0; i < n; i++) {
    double kb;
    st = qs_bearing_stiffness(p, p->operating.radial_load, fmax(w[i], w_lo), &kb, err);
    if (st != GS_OK) return st;
    rotor_model m;
    rotor_chain_model(p, kb, k_ges, c_ges, &m);
    rotor_ges_support(&m, w[i], &k[i], &c[i]);
    zero[i] = 0.0;
  }
  fprintf(f, "# The GES bearing of gesopt (bearing contact stiffness in series with the\n"
             "# damped groove elastic support), one ROSS BearingElement: coefficients over\n"
             "# frequency, rad/s, 0 to %.6g rad/s (%.3g x the highest forward critical\n"
             "# speed, %.6g rad/s) with the envelope speeds, at the operating load %.6g N;\n"
             "# k_b below the lowest envelope speed (%.6g rad/s) is held at that speed's.\n"
             "# The bearing's EHL film damping is not in the chain (docs/model.md,\n"
             "# \"Rotor critical speeds\": why).  n: rotor.ges_node.\n"
             "# Load: bearing = ross.BearingElement.load(\"THIS_FILE.toml\").\n",
          w[n - 1], ROSS_TOP, w_crit, p->operating.radial_load, w_lo);
  fprintf(f, "[BearingElement_GES]\nn = %d\n", p->rotor.ges_node);
  toml_list(f, "kxx", k, n);
  toml_list(f, "kyy", k, n);
  toml_list(f, "kxy", zero, n);
  toml_list(f, "kyx", zero, n);
  toml_list(f, "cxx", c, n);
  toml_list(f, "cyy", c, n);
  toml_list(f, "cxy", zero, n);
  toml_list(f, "cyx", zero, n);
  toml_list(f, "frequency", w, n);
  fprintf(f, "tag = \"GES\"\n");
  /* a write error stays in the stream's error flag: the caller's commit
   * (io/fileio.h) reports it */
  return GS_OK;
}
