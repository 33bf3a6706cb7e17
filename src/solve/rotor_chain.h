/*
 * rotor_chain.h - the config's rotor (rotor_params) on the GES bearing of a
 * design: the stiffness chain at each envelope point, the rotor's critical
 * speeds there and their separation margins, as JSON and as a ROSS bearing
 * element (docs/model.md "Rotor critical speeds").
 *
 * Chain at an envelope point (load F, speed N):
 *   k_b  the bearing's radial contact stiffness dF_r/d delta at (F, N)
 *        (qs_bearing_stiffness: the quasi-static model on the rigid
 *        support, central difference);
 *   k_g  the GES's radial stiffness under the configured coupling (what
 *        `stiffness --json` reports as k_radial_N_per_m);
 *   c_g  the GES's viscous damping: the model's stiffness-proportional
 *        structural damping c = beta k_g, beta = 2 zeta / sqrt(k_g / m_o)
 *        (src/physics/model.c), i.e. c_g = 2 zeta sqrt(k_g m_o), zeta =
 *        ges.damping_ratio, m_o the outer ring's moving mass;
 *   the GES bearing: k_b in series with (k_g, c_g) (rotor.h), and the
 *   rotor of rotor_params on it and on the other support.
 * The Campbell range is 0 .. max(1.2 x the envelope's top speed, 1.25 x
 * the highest critical speed) (rotor_speed_range).
 *
 * Module prefix rotor_chain_.  Units SI unless a name says otherwise.
 */
#ifndef GS_ROTOR_CHAIN_H
#define GS_ROTOR_CHAIN_H

#include "base/err.h"
#include "physics/params.h"
#include "physics/rotor.h"

#include <jansson.h>
#include <stdio.h>

typedef struct rotor_chain_point {
  double load;            /* N                                              */
  double speed;           /* rad/s                                          */
  double k_bearing;       /* k_b, N/m                                       */
  double k_support;       /* k_b in series with k_g (static), N/m           */
  double k_sync, c_sync;  /* the GES bearing at w = speed, N/m and N s/m    */
  rotor_criticals crit;   /* critical speeds with this point's k_b          */
  double margin;          /* min |N_c - N| / N over the forward ones
                             (INFINITY: none)                               */
} rotor_chain_point;

/* The GES side of the chain: k_g (N/m) of p's design under its coupling
 * and c_g (N s/m).  Errors of ges_beam_init / ring_init_model. */
gs_status rotor_chain_ges(const gs_params *p, double *k_ges, double *c_ges, gs_error *err);

/* The rotor of p->rotor on a GES bearing (k_bearing, k_ges, c_ges). */
void rotor_chain_model(const gs_params *p, double k_bearing, double k_ges, double c_ges,
                       rotor_model *m);

/* 1.2 x the largest envelope speed (and the operating speed), rad/s. */
double rotor_chain_top_speed(const gs_params *p);

/* The chain and critical speeds at (load, speed).  Errors of
 * qs_bearing_stiffness and rotor_critical_speeds. */
gs_status rotor_chain_point_eval(const gs_params *p, double k_ges, double c_ges, double load,
                                 double speed, rotor_chain_point *out, gs_error *err);

/* The smallest margin over the envelope points (*worst: its index). */
gs_status rotor_chain_worst_margin(const gs_params *p, double k_ges, double c_ges,
                                   double *margin, int *worst, gs_error *err);

/* One point as JSON: radial_load_N, speed_rpm, bearing_stiffness_N_per_m,
 * ges_support_stiffness_N_per_m (k_b in series with k_g), the support at
 * the point's speed, critical_speeds_rpm and backward_critical_speeds_rpm
 * (ascending), margin_pct (null: no forward critical speed) and
 * campbell_top_rpm.  New reference, or NULL for want of memory. */
json_t *rotor_chain_point_json(const rotor_chain_point *pt);

/* best.json's and stiffness --json's `rotor`: the rotor, k_g, c_g, the
 * required margin, the operating point (when with_operating) and every
 * envelope point.  GS_ENOMEM or the chain's errors. */
gs_status rotor_chain_json(const gs_params *p, int with_operating, json_t **out, gs_error *err);

/* The GES bearing as one ROSS BearingElement in ROSS's TOML layout
 * (table [BearingElement_GES]: n = rotor.ges_node, kxx, kyy, kxy, kyx, cxx,
 * cyy, cxy, cyx as lists over frequency (rad/s: 0 to 1.25 x the highest
 * forward critical speed of the operating and envelope points in equal
 * steps, the envelope speeds merged in; the support at w = each frequency,
 * k_b at the operating load and that speed, held at the lowest envelope
 * speed's below it), frequency, tag), written to stream f.  The caller
 * opens f (io/fileio.h's atomic writer, before any work, so a bad path is
 * refused first) and commits it: a write error is left in f's error flag.
 * Errors: GS_EINPUT when rotor.ges_node is not set, the chain's; nothing
 * is written then. */
gs_status rotor_chain_ross_write(const gs_params *p, FILE *f, gs_error *err);

#endif
