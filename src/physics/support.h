/*
 * support.h - the GES support under the configured coupling, whichever
 * model stands behind it: the analytic beams (physics/ges.h) or the
 * FE-reduced support (ges.coupling fe, fe/fe_support.h).  What the
 * commands and the checks ask of a support - its radial stiffness, a
 * rigid ring's static deflection and stress on it, the ring's supported
 * modes - is asked here, so that every caller takes the FE's numbers under
 * fe.  Module prefix support_.
 */
#ifndef GS_SUPPORT_H
#define GS_SUPPORT_H

#include "base/err.h"
#include "fe/fe_support.h"
#include "physics/ges.h"
#include "physics/params.h"

/* 1 when p's coupling is the FE-reduced support. */
int support_is_fe(const gs_params *p);

/* The FE-reduced support of p as the model builds it: K =
 * ring_mode_count(p) harmonics, the interior modes below
 * support_interior_cutoff under the modal ring, none under quasi_static and
 * rigid (one cache entry per form: fe_support.h). */
gs_status support_fe(const gs_params *p, fe_support *out, gs_error *err);

/* Before a simulation under the modal ring on the FE-reduced support:
 * the dynamics' reduction (support_fe, with its interior) built or found
 * now, so that the static uses before the dynamics (the start checks, the
 * constraints, the static start) read its boundary alone (fe_support.c
 * keeps it: the same doubles as a build without the interior) and the
 * design is built once, not twice.  Nothing under other forms.  Best
 * effort: a failure is left to the use that follows (it meets the same
 * refusal or shortage with its own message). */
void support_prefetch(const gs_params *p);

/* Radial stiffness of the support on a rigid ring, N/m: the closed form
 * of the analytic couplings (ges_support_radial_stiffness), the FE's
 * translation with the flexure condensed under fe.  The static uses under
 * fe (this, support_static_load, support_modes) read the boundary alone:
 * under the modal ring the quasi-static form's build, the same doubles
 * without the interior's eigen solve. */
gs_status support_radial_stiffness(const gs_params *p, double *k, gs_error *err);

/* ges_static_load under p's coupling.  Under fe the raceway translates
 * rigidly (the translation block of the reduced stiffness), the stress is
 * the FE's at the hot spots of the beams and the posts, the closing the
 * radial translation; beam_at_max is -1. */
gs_status support_static_load(const gs_params *p, double Fr, double load_angle, ges_static *out,
                              gs_error *err);

/* The supported modes of the ring (ring_supported_modes_k) under coupling
 * c of p's design (p's own coupling ignored), ascending, with the wave
 * number of each (k_of, may be NULL); freq_Hz and k_of hold 2 K entries
 * (K = ring_mode_count under c).  Under fe the modes of the reduced
 * stiffness and the model's (diagonal) mass. */
gs_status support_modes(const gs_params *p, int c, double *freq_Hz, int *k_of, int *count,
                        gs_error *err);

/* The cutoff of the FE-reduced support's interior modes, Hz:
 * ges.fe_interior_cutoff times the top of the level's band
 * (steady.band_high_Hz, else half the sample rate). */
double support_interior_cutoff(const gs_params *p);

#endif
