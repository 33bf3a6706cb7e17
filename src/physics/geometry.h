/*
 * geometry.h - derived geometry of the bearing and of the groove elastic
 * support, computed in one place (shared/MODEL.md sections 2 and 3;
 * docs/model.md).  Lengths in m.
 *
 *   raceway radii   R_ir = (d_m - D)/2 - P_d/4,  R_or = (d_m + D)/2 + P_d/4
 *                   (the diametral clearance P_d shared evenly by the two
 *                   raceways: a centred roller has P_d/4 play on each);
 *   beam radius     R = D_i/2 + t_s + H' + H/2, the centre line of the GES
 *                   beams: bore, sleeve, groove gap, half the beam.
 *
 * Written as in the code that computed them before (halving by 0.5 * and
 * division by 2 round alike), so every caller gets the same double.
 * Pure functions of the parameters.
 */
#ifndef GS_GEOMETRY_H
#define GS_GEOMETRY_H

#include "physics/params.h"

/* Inner raceway radius R_ir, m. */
static inline double geometry_inner_raceway_radius(const bearing_params *b)
{
  return 0.5 * (b->pitch_diameter - b->roller_diameter) - 0.25 * b->clearance;
}

/* Outer raceway radius R_or, m. */
static inline double geometry_outer_raceway_radius(const bearing_params *b)
{
  return 0.5 * (b->pitch_diameter + b->roller_diameter) + 0.25 * b->clearance;
}

/* Radius R of the GES beams' centre line, m. */
static inline double geometry_beam_radius(const ges_params *g)
{
  return 0.5 * g->bore + g->sleeve_thickness + g->groove_gap + 0.5 * g->beam_thickness;
}

/* Width of the radial slot across each transition zone, m: ges.slot_width,
 * or the groove gap H' when that is 0 (one wire-EDM cut forms both grooves
 * and the slot). */
static inline double geometry_slot_width(const ges_params *g)
{
  return g->slot_width > 0.0 ? g->slot_width : g->groove_gap;
}

/* The two posts of a transition zone, m, at the beam radius R: the slot
 * splits the zone's arc alpha R into w_A = slot_position (alpha R - slot)
 * on the body's side (end A of the beam before it) and w_B =
 * (1 - slot_position)(alpha R - slot) on the sleeve's (end B of the beam
 * after it).  Negative when the slot does not fit. */
static inline void geometry_post_widths(const ges_params *g, double *w_A, double *w_B)
{
  const double room = g->transition_angle * geometry_beam_radius(g) - geometry_slot_width(g);
  *w_A = g->slot_position * room;
  *w_B = (1.0 - g->slot_position) * room;
}

/* Kinematic (no-slip) cage speed of inner ring speed w_i, in w_i's unit
 * (rad/s, or Hz for a frequency): omega_c = omega_i (1 - D/d_m) / 2, the
 * epicyclic speed of a roller train on a stationary outer ring (Harris,
 * Rolling Bearing Analysis, 5th ed., section 7.2).  The one formula of the
 * nominal cage speed: the cage period of the simulation, the sampling
 * check, the static result and the stiffness report's f_vc. */
static inline double geometry_cage_speed(const bearing_params *b, double w_i)
{
  return 0.5 * w_i * (1.0 - b->roller_diameter / b->pitch_diameter);
}

#endif
