/*
 * harmonics.h - the resonances that decide the levels, named against the
 * roller-pass harmonics k f_vc (k = 1..HARMONICS_K) at every envelope
 * point: which resonance lies within +-HARMONICS_BAND_PCT of which
 * harmonic, and which model forms can show it.
 *
 * Resonances.
 *   - The supported ring modes: the natural frequencies of the outer ring
 *     (translation and flexural modes k = 2..K, the modal ring of
 *     ring_init_model) on the n beams (ring_supported_modes, the values
 *     `gesopt stiffness` prints "on the beams"), one set per GES coupling
 *     (beam, radial, seed); degenerate pairs (cos / sin) are listed once.
 *     They do not depend on the operating point.  Only the forms with
 *     flexural inertia (ring.flexure modal, with that coupling) can show
 *     them; under the quasi-static ring the same coupling has no ring
 *     inertia, so a coincidence there is flagged: that form cannot show
 *     the resonance.
 *   - The rigid support's resonance: the inner ring on its rollers, across
 *     the load, f_r = sqrt(F_r / (m_i delta_r)) / (2 pi), with delta_r the
 *     inner ring's static displacement on the rigid support at the point's
 *     load and speed (qs_solve) and m_i the inner ring's moving mass (the
 *     model's, shaft share included); the secant stiffness F_r / delta_r
 *     is the across-load stiffness of a bearing with rotational symmetry
 *     (docs/validation.md section 2.6, where it predicts the rigid
 *     support's 2, 3 and 4 f_vc peaks to within 1-4 % in frequency).
 *     Every form's rigid reference shows it.
 *
 * Harmonics.  f_vc = Z f_c with the nominal cage frequency f_c = (f_i/2)
 * (1 - D/d_m) at the point's speed (as `gesopt stiffness` prints it).  A
 * coincidence is a resonance f_m with |s| <= HARMONICS_BAND_PCT, s = 100
 * (f_m - k f_vc) / (k f_vc) (signed: negative, the mode below the
 * harmonic).  Ring-mode coincidences depend only on the speed and are
 * listed once per distinct envelope speed; the rigid support's per point.
 *
 * Nothing here prints.
 */
#ifndef GS_HARMONICS_H
#define GS_HARMONICS_H

#include "base/err.h"
#include "physics/params.h"

#include <jansson.h>

#define HARMONICS_K 6            /* harmonics k = 1..6 of f_vc          */
#define HARMONICS_BAND_PCT 10.0  /* a coincidence: within +-10 %        */
#define HARMONICS_COUPLINGS GES_COUPLING_COUNT /* beam, radial, seed, fe */

typedef enum harmonics_what {
  HARMONICS_RING_MODE = 0,       /* a supported ring mode                */
  HARMONICS_RIGID                /* the rigid support's inner ring       */
} harmonics_what;

typedef struct harmonics_hit {
  harmonics_what what;
  int coupling;                  /* ges_coupling (ring modes), else -1   */
  int mode;                      /* index into mode_Hz[coupling], or -1  */
  int point;                     /* envelope point (rigid), or the first
                                    point of the speed (ring modes)      */
  double load_N;                 /* N (rigid); NaN for ring modes        */
  double speed_rpm;              /* r/min                                */
  int k;                         /* harmonic                             */
  double harmonic_Hz;            /* k f_vc                               */
  double mode_Hz;                /* the resonance                        */
  double separation_pct;         /* 100 (mode - harmonic) / harmonic     */
} harmonics_hit;

typedef struct harmonics {
  int npts;                      /* envelope points (the operating point
                                    when the envelope is empty)          */
  double load_N[GS_MAX_ENVELOPE], speed_rpm[GS_MAX_ENVELOPE];
  double f_vc_Hz[GS_MAX_ENVELOPE];
  double rigid_Hz[GS_MAX_ENVELOPE]; /* f_r, NaN where the static solve failed */
  double inner_mass_kg;          /* m_i                                  */
  int nmodes[HARMONICS_COUPLINGS];
  double mode_Hz[HARMONICS_COUPLINGS][2 * GS_MAX_MODES]; /* ascending     */
  int config_flexure;            /* the config's ring.flexure            */
  int config_coupling;           /* the config's ges.coupling            */
  int nhits;
  harmonics_hit *hit;            /* nhits (owned)                        */
} harmonics;

/* Compute the above for p's design over p's envelope.  *out is allocated
 * (harmonics_destroy).  GS_ENOMEM, or the errors of ring_init_model,
 * ges_beam_init, ring_supported_modes, model_create; a static solve that
 * does not converge leaves that point's rigid_Hz NaN (no coincidence). */
gs_status harmonics_compute(const gs_params *p, harmonics **out, gs_error *err);
void harmonics_destroy(harmonics *h);

/* The resonance of a hit in words: "ring mode 3037 Hz on the beams
 * (ges.coupling beam)" or "rigid support: inner ring on its rollers". */
void harmonics_what_words(const harmonics_hit *x, char *buf, size_t len);

/* The forms under which a hit cannot show (ring modes: "quasi_static /
 * beam"), "" when every form's model can; 1 when the config's own form is
 * one of them. */
int harmonics_hidden(const harmonics *h, const harmonics_hit *x, char *buf, size_t len);

/* The list of hits as JSON (new reference; NULL when out of memory):
 * [{speed_rpm, load_N (null for ring modes), k, harmonic_Hz, what,
 *   mode_Hz, separation_percent, shown_by, not_shown_by,
 *   config_form_cannot_show}, ...] */
json_t *harmonics_json(const harmonics *h);

#endif
