/*
 * config_schema.c - the config key table and everything that goes through
 * it: field access, key suggestions, defaults, cfg_get, cfg_to_json and
 * cfg_model_hash (module contract: config.h; shared internals:
 * config_impl.h).
 *
 * Schema.  One table, `cfg_schema` below, lists every config key
 * ("section.key_unit") with its type, the factor that converts the config
 * unit to SI (SI value = config value x scale), its range in the config's
 * own unit, where it lives in gs_params and its default (in config units).
 * It is the only place where units are converted (shared/MODEL.md
 * section 1): cfg_defaults(), the YAML loader, --set, cfg_get(),
 * cfg_to_json() and cfg_model_hash() all go through it.  Every field of
 * gs_params has exactly one key; the envelope (a list of operating points)
 * is the one section that is not a flat set of scalars (config_yaml.c).
 *
 * Defaults: the default bearing of shared/MODEL.md section 14 (NU1010-class
 * CRB on the seed's best GES n = 24, H = 0.4 mm, H' = 1.2 mm, alpha = 2.5
 * deg), the design box of section 13, and the nine-point envelope
 * {600, 1000, 1400} N x {6000, 10000, 14000} rpm.  Choices the model text
 * leaves open are documented beside their table rows (cage, crown, ...).
 *
 * Model hash.  cfg_model_hash() is FNV-1a 64 over (key name, SI value) of
 * every key EXCEPT: the design variables ges.arc_count, ges.beam_thickness_mm,
 * ges.groove_gap_mm, ges.transition_angle_deg; operating.*; model.support;
 * envelope.*; design.*.  Those rows carry the NOHASH flag.  The keys only
 * the FE-reduced support reads (the slot, the interior cutoff) carry
 * NOHASH | FEHASH: hashed under ges.coupling fe alone.  Doubles are
 * hashed as their IEEE-754 bit pattern (-0 taken as +0), integers as 64-bit
 * two's complement, strings with their terminating NUL, all little-endian,
 * in table order - so the hash is stable across runs and machines, and it
 * changes when a key is added, renamed or its unit changed (as it should).
 * GS_MODEL_REVISION (config.h) is hashed first: a change of the model that
 * gives a design other results under the same keys bumps it, so a store
 * written before it is refused instead of serving the old levels.
 */
#include "io/config_impl.h"
#include "base/units.h"
#include "base/util.h"
#include "signal/objective.h"
#include "physics/ges.h"
#include "physics/ring.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* The schema                                                               */
/* ------------------------------------------------------------------------ */

static const char *const crown_names[] = {"straight", "circular", "logarithmic", NULL};
static const char *const support_names[] = {"rigid", "ges", NULL};
static const char *const dof_names[] = {"planar", "spatial", NULL};
static const char *const linsol_names[] = {"dense", "klu", "arrow", NULL};
static const char *const jac_names[] = {"fd", "structured", NULL};
/* The enum keys whose values are rows of a form table (ges.c, ring.c,
 * src/signal/objective.c): a new form is a new row there, not a new name here. */
static int coupling_rows(int i, const char **name, const char **help)
{
  if (i < 0 || i >= GES_COUPLING_COUNT) return 0;
  *name = ges_couplings[i].name;
  *help = ges_couplings[i].help;
  return 1;
}
static int flexure_rows(int i, const char **name, const char **help)
{
  if (i < 0 || i >= RING_FLEXURE_COUNT) return 0;
  *name = ring_flexures[i].name;
  *help = ring_flexures[i].help;
  return 1;
}
static int objective_rows(int i, const char **name, const char **help)
{
  if (i < 0 || i >= OBJ_KIND_COUNT) return 0;
  *name = obj_kinds[i].name;
  *help = obj_kinds[i].help;
  return 1;
}
static const char *const strategy_names[] = {"sweep", "global", "staged", NULL};
static const char *const screen_names[] = {"sobol", "grid", NULL};
static const char *const scenario_aggregate_names[] = {"worst", "mean", NULL};

/* Field access with a compile-time type check: a row whose field does not
 * have the C type of its key type does not compile (negative array size). */
#define FLD(f) ((gs_params *)0)->f
#define TYPED(f, T) (offsetof(gs_params, f) + 0 * sizeof(char[_Generic(FLD(f), T: 1, default: -1)]))
#define SIZED(f) (offsetof(gs_params, f) + 0 * sizeof(char[sizeof(FLD(f)) == sizeof(int) ? 1 : -1]))

#define KD(n, u, s, lo, hi, fl, f, d, h) \
  {n, KT_DOUBLE, u, s, lo, hi, fl, TYPED(f, double), sizeof(FLD(f)), NULL, NULL, d, NULL, h}
#define KI(n, lo, hi, fl, f, d, h) \
  {n, KT_INT, "", 1.0, lo, hi, fl, TYPED(f, int), sizeof(FLD(f)), NULL, NULL, d, NULL, h}
#define KL(n, lo, hi, fl, f, d, h) \
  {n, KT_LONG, "", 1.0, lo, hi, fl, TYPED(f, long), sizeof(FLD(f)), NULL, NULL, d, NULL, h}
#define KU(n, lo, hi, fl, f, d, h) \
  {n, KT_UINT, "", 1.0, lo, hi, fl, TYPED(f, unsigned), sizeof(FLD(f)), NULL, NULL, d, NULL, h}
#define KB(n, fl, f, d, h) \
  {n, KT_BOOL, "", 1.0, 0, 1, fl, TYPED(f, int), sizeof(FLD(f)), NULL, NULL, d, NULL, h}
#define KE(n, names, fl, f, d, h) \
  {n, KT_ENUM, "", 1.0, 0, 0, fl, SIZED(f), sizeof(FLD(f)), names, NULL, d, NULL, h}
#define KF(n, rows, fl, f, d, h) \
  {n, KT_ENUM, "", 1.0, 0, 0, fl, SIZED(f), sizeof(FLD(f)), NULL, rows, d, NULL, h}
#define KS(n, fl, f, d, h) \
  {n, KT_STRING, "", 1.0, 0, 0, fl, TYPED(f, char *), sizeof(FLD(f)), NULL, NULL, 0, d, h}

const cfg_key cfg_schema[] = {
  /* --- bearing: NU1010-class CRB, MODEL.md section 14 ------------------- */
  KI("bearing.roller_count", 3, GS_MAX_ROLLERS, 0, bearing.roller_count, 20,
     "number of rollers Z"),
  KD("bearing.roller_diameter_mm", "mm", GS_MM, 0, 500, LO_OPEN, bearing.roller_diameter, 8,
     "roller diameter D"),
  KD("bearing.roller_effective_length_mm", "mm", GS_MM, 0, 500, LO_OPEN, bearing.roller_length, 7.6,
     "effective (contact) length l of a roller"),
  KD("bearing.pitch_diameter_mm", "mm", GS_MM, 0, 5000, LO_OPEN, bearing.pitch_diameter, 65,
     "pitch diameter d_m"),
  KD("bearing.diametral_clearance_um", "um", GS_UM, -50, 1000, 0, bearing.clearance, 20,
     "diametral clearance P_d (negative: preload)"),
  KE("bearing.crown_profile", crown_names, 0, bearing.crown, CROWN_LOG,
     "roller crown: straight | circular | logarithmic (Johns-Gohar)"),
  /* 5 um at the roller end: a light aero log crown for l = 7.6 mm (design
   * load ~ 0.1 C), about 3 Hertz approaches at the reference load. */
  KD("bearing.crown_drop_um", "um", GS_UM, 0, 1000, 0, bearing.crown_drop, 5,
     "crown drop at the roller end"),
  /* flat length of the circular crown (unused by the others): ~ 0.55 l */
  KD("bearing.crown_flat_length_mm", "mm", GS_MM, 0, 500, 0, bearing.crown_flat_length, 4.2,
     "flat centre length of the circular crown"),
  KD("bearing.elastic_modulus_GPa", "GPa", GS_GPA, 0, 1000, LO_OPEN, bearing.E, 206,
     "elastic modulus of rings and rollers"),
  KD("bearing.poisson_ratio", "", 1.0, 0, 0.5, HI_OPEN, bearing.nu, 0.3,
     "Poisson ratio of rings and rollers"),
  KD("bearing.density_kg_m3", "kg/m^3", 1.0, 0, 30000, LO_OPEN, bearing.density, 7850,
     "density of rings and rollers"),
  KD("bearing.bore_mm", "mm", GS_MM, 0, 5000, LO_OPEN, bearing.bore, 50, "inner ring bore"),
  KD("bearing.outside_diameter_mm", "mm", GS_MM, 0, 5000, LO_OPEN, bearing.outside_diameter, 80,
     "outer ring outside diameter"),
  KD("bearing.width_mm", "mm", GS_MM, 0, 1000, LO_OPEN, bearing.width, 16, "ring width"),
  KD("bearing.inner_ring_mass_kg", "kg", 1.0, 0, 1000, 0, bearing.inner_ring_mass, 0,
     "inner ring mass (0 = from the ring geometry)"),
  KD("bearing.shaft_mass_kg", "kg", 1.0, 0, 10000, 0, bearing.shaft_mass, 0,
     "effective share of the shaft mass carried by the inner ring"),
  /* Roller-end / rib contacts of the NU type (spatial model only; ribs on
   * the outer ring, src/physics/flange.h, docs/model.md section 12).  End clearance:
   * 20 um total, the order of a ground roller's length tolerance plus the
   * rib spacing of a precision bearing (an assumption, not a catalogue
   * value).  Contact height: the outer rib spans 3.0..4.0 mm above the
   * roller axis (rib bore = cage land diameter 71 mm, outer raceway 73 mm,
   * roller axis at d_m/2) and the end face is flat up to ~3.5 mm (0.5 mm
   * end chamfer): contact at 3.2 mm = 0.4 D.  End-face radius: a slightly
   * convex end, 20 mm = 2.5 D (sphere on plane).  Friction: 0.05, mixed-
   * lubricated sliding steel-steel (typical, not measured). */
  KD("bearing.flange_clearance_um", "um", GS_UM, 0, 1000, 0, bearing.flange_clearance, 20,
     "total axial end clearance s_e of a roller between the outer ring ribs"),
  KD("bearing.flange_contact_height_mm", "mm", GS_MM, 0, 250, 0, bearing.flange_height, 3.2,
     "height h_f of the roller end / rib contact above the roller axis"),
  KD("bearing.flange_end_radius_mm", "mm", GS_MM, 0, 1e5, LO_OPEN, bearing.flange_end_radius, 20,
     "equivalent sphere radius R_f of the roller end face against the rib"),
  KD("bearing.flange_friction", "", 1.0, 0, 1, 0, bearing.flange_friction, 0.05,
     "friction coefficient mu_f of the roller end / rib contact"),
  /* Rib band half-width: the flat end face (radius 3.5 mm inside the
   * 0.5 mm chamfer) cuts the line at h_f = 3.2 mm in a chord of half-length
   * sqrt(3.5^2 - 3.2^2) = 1.42 mm; two points at 1.42/sqrt(3) = 0.82 mm
   * (two-point Gauss rule) give a uniform band's second moment, i.e. its
   * skew stiffness: 0.8 mm for this roller.  Default 0 (one point per
   * end, no skew couple): with the couple on, the spatial level comes out
   * 0.5-1.2 dB below the planar one at zero misalignment for a reason not
   * yet established (docs/model.md section 12), so it is opt-in. */
  KD("bearing.flange_band_halfwidth_mm", "mm", GS_MM, 0, 250, 0, bearing.flange_band_halfwidth, 0,
     "half-width b_f along e_t of the roller end / rib contact band (two points at +-b_f)"),

  /* --- cage: outer-land guided machined brass (CuZn40Pb2) cage ---------
   * Mass: two side rings 1.5 mm wide plus 20 bars 2 mm x 7.8 mm, 4 mm
   * radial section at ~68 mm mean diameter: ~3.6 cm^3 x 8.5 g/cm^3 ~ 0.03 kg.
   * Inertia m (d_m/2)^2 = 0.03 x 0.0325^2.  Land: outer-ring rib bore
   * 71 mm (between d_m = 65 and the outer raceway 73 mm), two 2 mm lands,
   * cage outside diameter = land - guide clearance = 70.6 mm. */
  KD("cage.mass_kg", "kg", 1.0, 0, 100, LO_OPEN, cage.mass, 0.03, "cage mass"),
  KD("cage.inertia_kg_m2", "kg m^2", 1.0, 0, 100, LO_OPEN, cage.inertia, 3.16875e-05,
     "polar moment of inertia of the cage about the bearing axis"),
  KD("cage.pocket_clearance_mm", "mm", GS_MM, 0, 10, LO_OPEN, cage.pocket_clearance, 0.2,
     "total circumferential pocket clearance C_p"),
  KD("cage.guide_clearance_mm", "mm", GS_MM, 0, 10, LO_OPEN, cage.guide_clearance, 0.4,
     "diametral guide (land) clearance, radial c_g = half"),
  KD("cage.land_diameter_mm", "mm", GS_MM, 0, 5000, LO_OPEN, cage.land_diameter, 71,
     "guiding land diameter on the outer ring"),
  KD("cage.land_width_mm", "mm", GS_MM, 0, 1000, LO_OPEN, cage.land_width, 4,
     "total width L_g of the guiding lands (2 x 2 mm)"),
  KD("cage.face_outer_diameter_mm", "mm", GS_MM, 0, 5000, LO_OPEN, cage.face_outer_diameter, 70.6,
     "cage outside diameter, for the face windage torque"),
  KD("cage.elastic_modulus_GPa", "GPa", GS_GPA, 0, 1000, LO_OPEN, cage.E, 110,
     "cage material elastic modulus (brass)"),
  KD("cage.poisson_ratio", "", 1.0, 0, 0.5, HI_OPEN, cage.nu, 0.34, "cage material Poisson ratio"),
  KD("cage.pocket_friction", "", 1.0, 0, 1, 0, cage.pocket_friction, 0.1,
     "friction coefficient mu_p at the roller-pocket contact"),
  KD("cage.land_friction", "", 1.0, 0, 1, 0, cage.land_friction, 0.1,
     "friction coefficient at a cage-land contact"),
  KD("cage.land_contact_stiffness_N_per_m", "N/m", 1.0, 0, 1e13, LO_OPEN,
     cage.land_contact_stiffness, 1e8, "stiffness of the elastic cage-land contact"),
  KB("cage.hydrodynamic_pocket", 0, cage.hydrodynamic_pocket, 0,
     "add the Martin hydrodynamic force inside the pocket clearance"),
  KD("cage.contact_damping_ratio", "", 1.0, 0, 2, 0, cage.contact_damping_ratio, 0.05,
     "damping ratio of the pocket and land contacts"),

  /* --- lube: aviation ester oil, MODEL.md sections 5, 7, 14 ------------- */
  KD("lube.viscosity_Pa_s", "Pa s", 1.0, 0, 10, LO_OPEN, lube.viscosity, 0.005,
     "dynamic viscosity eta_0 at the operating temperature"),
  KD("lube.pressure_viscosity_per_GPa", "1/GPa", 1e-9, 0, 100, 0, lube.pressure_viscosity, 12,
     "pressure-viscosity coefficient alpha"),
  KD("lube.density_kg_m3", "kg/m^3", 1.0, 0, 3000, LO_OPEN, lube.density, 950, "oil density"),
  KD("lube.air_density_kg_m3", "kg/m^3", 1.0, 0, 100, 0, lube.air_density, 1.2, "air density"),
  KD("lube.oil_fraction", "", 1.0, 0, 1, 0, lube.oil_fraction, 0.01,
     "oil volume fraction X of the oil-air mixture"),
  KD("lube.traction_A", "", 1.0, -1, 1, 0, lube.traction_A, -0.04,
     "traction curve mu(s) = sign(s)[(A + B|s|) exp(-C|s|) + D]: A (= -D)"),
  KD("lube.traction_B", "", 1.0, 0, 1000, 0, lube.traction_B, 2.5, "traction curve: B"),
  KD("lube.traction_C", "", 1.0, 0, 10000, 0, lube.traction_C, 25, "traction curve: C"),
  KD("lube.traction_D", "", 1.0, -1, 1, 0, lube.traction_D, 0.04,
     "traction curve: D (asymptotic traction coefficient)"),
  KD("lube.min_entrainment_m_s", "m/s", 1.0, 0, 100, LO_OPEN, lube.min_entrainment, 0.1,
     "u_min in the slide-to-roll ratio s = du / max(|u|, u_min)"),
  KD("lube.drag_coefficient", "", 1.0, 0, 10, 0, lube.drag_coefficient, 1,
     "drag coefficient C_D of the roller orbital drag"),
  KD("lube.film_damping_ratio", "", 1.0, 0, 2, 0, lube.film_damping_ratio, 0.08,
     "damping ratio zeta_c of the roller-raceway contacts (EHL film)"),
  KD("lube.roughness_um", "um", GS_UM, 0, 100, 0, lube.roughness, 0.1,
     "composite rms surface roughness, for the film parameter lambda"),

  /* --- ges: groove elastic support, MODEL.md section 9 ------------------ */
  KI("ges.arc_count", 3, GS_MAX_ARCS, NOHASH, ges.arc_count, 24,
     "number n of arc beams (design variable)"),
  KD("ges.beam_thickness_mm", "mm", GS_MM, 0, 100, LO_OPEN | NOHASH, ges.beam_thickness, 0.4,
     "radial beam thickness H (design variable)"),
  KD("ges.groove_gap_mm", "mm", GS_MM, 0, 100, LO_OPEN | NOHASH, ges.groove_gap, 1.2,
     "radial groove gap H' (design variable)"),
  KD("ges.transition_angle_deg", "deg", GS_DEG, 0, 180, HI_OPEN | NOHASH, ges.transition_angle, 2.5,
     "transition zone angle alpha between beams (design variable)"),
  KD("ges.bore_mm", "mm", GS_MM, 0, 5000, LO_OPEN, ges.bore, 80, "GES bore D_i"),
  KD("ges.outside_diameter_mm", "mm", GS_MM, 0, 5000, LO_OPEN, ges.outside_diameter, 100,
     "GES outside diameter D_o"),
  KD("ges.width_mm", "mm", GS_MM, 0, 1000, LO_OPEN, ges.width, 16, "GES (beam) width b"),
  KD("ges.sleeve_thickness_mm", "mm", GS_MM, 0, 100, 0, ges.sleeve_thickness, 0,
     "sleeve thickness t_s (0: grooves cut into the outer ring)"),
  KD("ges.elastic_modulus_GPa", "GPa", GS_GPA, 0, 1000, LO_OPEN, ges.E, 206, "GES elastic modulus"),
  KD("ges.poisson_ratio", "", 1.0, 0, 0.5, HI_OPEN, ges.nu, 0.3, "GES Poisson ratio"),
  KD("ges.density_kg_m3", "kg/m^3", 1.0, 0, 30000, LO_OPEN, ges.density, 7850, "GES density"),
  KD("ges.first_azimuth_deg", "deg", GS_DEG, -360, 360, 0, ges.first_azimuth, 0,
     "azimuth epsilon_1 of end B_1 of the first beam, from +Y"),
  KD("ges.shear_coefficient", "", 1.0, 0, 10, LO_OPEN, ges.shear_coefficient, 1.2,
     "shear coefficient mu of the beam section (1.2: rectangle)"),
  KD("ges.damping_ratio", "", 1.0, 0, 2, 0, ges.damping_ratio, 0.02,
     "structural damping ratio of the beams"),
  KD("ges.stop_stiffness_N_per_m", "N/m", 1.0, 0, 1e13, LO_OPEN, ges.stop_stiffness, 1e9,
     "contact stiffness of the travel stop (groove closed)"),
  /* spring steel (e.g. 50CrV4, 60Si2Mn) fatigue-rated allowable */
  KD("ges.allowable_stress_MPa", "MPa", GS_MPA, 0, 10000, LO_OPEN, ges.allowable_stress, 800,
     "allowable beam stress (spring steel)"),
  KF("ges.coupling", coupling_rows, 0, ges.coupling, GES_COUPLING_FE, "beams on the ring"),
  /* the slot of each transition zone (docs/model.md "Finite-element
   * reference"): read by the post constraint and the FE model; of the
   * simulations only ges.coupling fe sees it, so it enters the simulation
   * hash under fe alone (FEHASH) */
  KD("ges.slot_width_mm", "mm", GS_MM, 0, 100, NOHASH | FEHASH, ges.slot_width, 0,
     "width of the radial slot across each transition zone (0: equal to the groove gap H')"),
  KD("ges.slot_position", "", 1.0, 0, 1, NOHASH | FEHASH, ges.slot_position, 0.5,
     "slot position across the transition zone, 0 (body side) to 1 (0.5: centred)"),
  KD("ges.fe_interior_cutoff", "", 1.0, 0, 10, NOHASH | FEHASH, ges.fe_interior_cutoff, 1.5,
     "ges.coupling fe, modal ring: fixed-interface modes below this multiple of the level's "
     "band top (steady.band_high_Hz, else half the sample rate) are states (0: none)"),

  /* --- ring: outer ring flexure, MODEL.md section 8 --------------------- */
  KF("ring.flexure", flexure_rows, 0, ring.flexure, RING_QUASI_STATIC, "outer ring flexure"),
  KI("ring.modes", 2, GS_MAX_MODES, 0, ring.modes, 12,
     "K: flexural modes k = 2..K of the modal and quasi_static rings; the model raises it to "
     "ceil(n/2) for n beams (K >= n/2 resolves the beams), under ges.coupling fe to n + ceil(Z/2)"),
  KD("ring.damping_ratio", "", 1.0, 0, 2, 0, ring.damping_ratio, 0.02,
     "modal damping ratio zeta_k of each flexural mode"),
  KD("ring.outer_ring_mass_kg", "kg", 1.0, 0, 1000, 0, ring.outer_ring_mass, 0,
     "outer ring (plus sleeve) mass (0 = from the geometry)"),
  KB("ring.sleeve_integrated", 0, ring.sleeve_integrated, 1,
     "the GES sleeve adds to the ring section (no effect when t_s = 0)"),

  /* --- operating point, MODEL.md section 14 ----------------------------- */
  KD("operating.radial_load_N", "N", 1.0, 0, 1e7, NOHASH, operating.radial_load, 1000,
     "radial load F_r on the inner ring"),
  KD("operating.speed_rpm", "rpm", GS_RPM, 0, 1e6, LO_OPEN | NOHASH, operating.speed, 10000,
     "inner ring speed"),
  KD("operating.load_angle_deg", "deg", GS_DEG, -360, 360, NOHASH, operating.load_angle, 0,
     "direction of F_r from +Y"),
  KD("operating.gravity_m_s2", "m/s^2", 1.0, 0, 1000, NOHASH, operating.gravity, 0,
     "gravitational acceleration (0 = off)"),
  KD("operating.gravity_angle_deg", "deg", GS_DEG, -360, 360, NOHASH, operating.gravity_angle, 0,
     "direction of gravity from +Y"),
  KD("operating.unbalance_g_mm", "g mm", 1e-6, 0, 1e6, NOHASH, operating.unbalance, 0,
     "rotating unbalance m_u e_u of the inner ring"),
  KD("operating.misalignment_deg", "deg", GS_DEG, -5, 5, NOHASH, operating.misalignment, 0,
     "inner ring tilt (spatial model only)"),

  /* --- model ------------------------------------------------------------ */
  KI("model.slices", 1, GS_MAX_SLICES, 0, model.slices, 16,
     "number N_s of slices per roller contact"),
  KE("model.support", support_names, NOHASH, model.support, SUPPORT_GES,
     "support: rigid (BRS) | ges (BES)"),
  KE("model.dof", dof_names, 0, model.dof, DOF_PLANAR, "degrees of freedom: planar | spatial"),
  KD("model.contact_smoothing_um", "um", GS_UM, 0, 100, LO_OPEN, model.contact_smoothing, 0.1,
     "approach over which contact damping fades in"),

  /* --- solver: CVODE BDF settings (the inner loop may retune) ----------- */
  KD("solver.rtol", "", 1.0, 0, 0.1, LO_OPEN, solver.rtol, 1e-5, "CVODE relative tolerance"),
  KD("solver.atol_position_m", "m", 1.0, 0, 1e-3, LO_OPEN, solver.atol_position, 1e-10,
     "absolute tolerance on positions"),
  KD("solver.atol_velocity_m_s", "m/s", 1.0, 0, 1, LO_OPEN, solver.atol_velocity, 1e-6,
     "absolute tolerance on velocities"),
  KD("solver.atol_angle_rad", "rad", 1.0, 0, 1, LO_OPEN, solver.atol_angle, 1e-8,
     "absolute tolerance on angles"),
  KD("solver.atol_rate_rad_s", "rad/s", 1.0, 0, 1000, LO_OPEN, solver.atol_rate, 1e-4,
     "absolute tolerance on angular rates"),
  KL("solver.max_steps", 1, 1e12, 0, solver.max_steps, 20000000,
     "CVODE step budget of one run"),
  KI("solver.max_order", 1, 5, 0, solver.max_order, 5, "BDF maximum order"),
  KD("solver.max_step_us", "us", 1e-6, 0, 1e9, 0, solver.max_step, 0,
     "largest step (0 = no limit)"),
  KB("solver.stability_limit", 0, solver.stability_limit, 1,
     "BDF stability limit detection (lightly damped oscillations)"),
  KE("solver.linear_solver", linsol_names, 0, solver.linear_solver, 2,
     "linear solver: dense (LAPACK-style dense LU) | klu (SuiteSparse KLU, sparse) | "
     "arrow (block-arrowhead Schur complement, docs/performance.md)"),
  KE("solver.jacobian", jac_names, 0, solver.jacobian, 1,
     "Jacobian: fd (finite differences over all columns) | structured (per-roller "
     "finite differences, model_jacobian)"),

  /* --- steady state, MODEL.md section 12 -------------------------------- */
  KD("steady.tolerance", "", 1.0, 0, 1, LO_OPEN | HI_OPEN, steady.tolerance, 0.01,
     "relative change allowed between the last windows"),
  KI("steady.windows", 2, 1000, 0, steady.windows, 3, "number k of windows that must agree"),
  KB("steady.measure_last_block", 0, steady.measure_last_block, 0,
     "the measurement window opens at the start of the steady test's last block of k windows "
     "(true), not after it (false)"),
  KD("steady.max_revolutions", "revolutions", 1.0, 0, 1e5, LO_OPEN, steady.max_revolutions, 40,
     "simulated-time cap, in nominal cage revolutions"),
  KD("steady.measure_revolutions", "revolutions", 1.0, 0, 1e4, LO_OPEN,
     steady.measure_revolutions, 8, "measurement window, in cage revolutions"),
  KD("steady.sample_rate_Hz", "Hz", 1.0, 0, 1e8, LO_OPEN, steady.sample_rate, 51200,
     "output sample rate f_s"),
  KD("steady.band_low_Hz", "Hz", 1.0, 0, 1e8, 0, steady.band_low, 0,
     "lower edge of the level's frequency band (0 = none)"),
  KD("steady.band_high_Hz", "Hz", 1.0, 0, 1e8, 0, steady.band_high, 0,
     "upper edge of the level's frequency band (0 = none)"),

  /* --- design problem, MODEL.md section 13 ------------------------------ */
  KI("design.n_min", 3, GS_MAX_ARCS, NOHASH, design.n_min, 16, "smallest arc count n"),
  KI("design.n_max", 3, GS_MAX_ARCS, NOHASH, design.n_max, 32, "largest arc count n"),
  KD("design.H_min_mm", "mm", GS_MM, 0, 100, LO_OPEN | NOHASH, design.H_min, 0.2,
     "lower bound of the beam thickness H"),
  KD("design.H_max_mm", "mm", GS_MM, 0, 100, LO_OPEN | NOHASH, design.H_max, 0.8,
     "upper bound of the beam thickness H"),
  KD("design.Hp_min_mm", "mm", GS_MM, 0, 100, LO_OPEN | NOHASH, design.Hp_min, 0.4,
     "lower bound of the groove gap H'"),
  KD("design.Hp_max_mm", "mm", GS_MM, 0, 100, LO_OPEN | NOHASH, design.Hp_max, 1.6,
     "upper bound of the groove gap H'"),
  KD("design.alpha_min_deg", "deg", GS_DEG, 0, 180, HI_OPEN | NOHASH, design.alpha_min, 1,
     "lower bound of the transition angle alpha"),
  KD("design.alpha_max_deg", "deg", GS_DEG, 0, 180, HI_OPEN | NOHASH, design.alpha_max, 5,
     "upper bound of the transition angle alpha"),
  KB("design.fix_n", NOHASH, design.fix_n, 0, "keep n at ges.arc_count"),
  KB("design.fix_H", NOHASH, design.fix_H, 0, "keep H at ges.beam_thickness_mm"),
  KB("design.fix_Hp", NOHASH, design.fix_Hp, 0, "keep H' at ges.groove_gap_mm"),
  KB("design.fix_alpha", NOHASH, design.fix_alpha, 0, "keep alpha at ges.transition_angle_deg"),
  KB("design.form_spread", NOHASH, design.form_spread, 1,
     "end with the chosen design under every model form and on the rigid support (DIR/forms)"),
  KF("design.objective", objective_rows, NOHASH, design.objective, OBJ_ENERGY_MEAN,
     "objective over the envelope"),
  KD("design.kappa", "", 1.0, 0, 100, NOHASH, design.kappa, 1,
     "kappa of the mean_std objective (mean + kappa std)"),
  KB("design.relative_to_rigid", NOHASH, design.relative_to_rigid, 0,
     "objective relative to the same bearing on a rigid support"),
  KD("design.safety_factor", "", 1.0, 1, 100, NOHASH, design.safety_factor, 1.5,
     "beam stress must stay below ges.allowable_stress / safety_factor"),
  KD("design.dynamic_factor", "", 1.0, 1, 100, NOHASH, design.dynamic_factor, 1.5,
     "factor on the quasi-static beam stress"),
  KD("design.deflection_margin", "", 1.0, 0, 1, HI_OPEN | NOHASH, design.deflection_margin, 0.3,
     "static deflection must stay below H' (1 - margin)"),
  KD("design.k_min_N_per_m", "N/m", 1.0, 0, 1e13, NOHASH, design.k_min, 0,
     "lowest allowed GES stiffness (0 = none)"),
  KD("design.k_max_N_per_m", "N/m", 1.0, 0, 1e13, NOHASH, design.k_max, 0,
     "highest allowed GES stiffness (0 = none)"),
  KD("design.min_wall_mm", "mm", GS_MM, 0, 100, NOHASH, design.min_wall, 1,
     "body wall left outside the outer groove"),
  KD("design.min_gap_mm", "mm", GS_MM, 0, 100, NOHASH, design.min_gap, 0.3,
     "smallest manufacturable groove gap H'"),
  KD("design.min_thickness_mm", "mm", GS_MM, 0, 100, NOHASH, design.min_thickness, 0.2,
     "smallest manufacturable beam thickness H"),
  KD("design.min_post_mm", "mm", GS_MM, 0, 100, NOHASH, design.min_post, 0.25,
     "narrowest post beside a slot (a wire-EDM web; 0 = no check)"),
  KS("design.algorithm", NOHASH, design.algorithm, "LN_SBPLX", "NLopt algorithm name"),
  KS("design.local_algorithm", NOHASH, design.local_algorithm, "LN_BOBYQA",
     "local NLopt algorithm for MLSL / AUGLAG"),
  KE("design.strategy", strategy_names, NOHASH, design.strategy, INT_STAGED,
     "search: staged (screening, GP search, confirmation) | sweep (one continuous problem "
     "per n) | global (n rounded)"),
  KI("design.max_evaluations", 1, 1000000000, NOHASH, design.max_evaluations, 200,
     "objective evaluation budget"),
  KD("design.max_time_s", "s", 1.0, 0, 1e9, NOHASH, design.max_time, 0,
     "wall-time budget (0 = none)"),
  KD("design.xtol_rel", "", 1.0, 0, 1, NOHASH, design.xtol_rel, 1e-3,
     "relative tolerance on the design variables"),
  KD("design.ftol_abs_dB", "dB", 1.0, 0, 100, NOHASH, design.ftol_abs, 0.3,
     "absolute tolerance on the objective"),
  KU("design.seed", 0, 4294967295.0, NOHASH, design.seed, 1, "random seed"),
  KD("design.initial_step", "", 1.0, 0, 1, LO_OPEN | NOHASH, design.initial_step, 0.25,
     "initial step, relative to the bound width"),
  KD("design.failure_penalty_dB", "dB", 1.0, 0, 1000, NOHASH, design.failure_penalty, 10,
     "added to the objective for a failed point"),
  KD("design.tol_H_mm", "mm", GS_MM, 0, 10, NOHASH, design.tol_H, 0.01,
     "manufacturing tolerance of H (1 sigma), robustness studies"),
  KD("design.tol_Hp_mm", "mm", GS_MM, 0, 10, NOHASH, design.tol_Hp, 0.02,
     "manufacturing tolerance of H' (1 sigma)"),
  KD("design.tol_alpha_deg", "deg", GS_DEG, 0, 10, NOHASH, design.tol_alpha, 0.1,
     "manufacturing tolerance of alpha (1 sigma)"),
  KI("design.robust_samples", 0, 100000, NOHASH, design.robust_samples, 8,
     "samples per design in robustness studies and the robust objective"),
  /* staged strategy (optim/stage.h) */
  KI("design.screen_designs", 0, 100000, NOHASH, design.screen_designs, 48,
     "staged: screening sample size (a sliced Latin hypercube over every n, rounded up to a "
     "multiple of the n count; a Sobol sample below one design per n)"),
  KE("design.screen_sample", screen_names, NOHASH, design.screen_grid, 0,
     "staged: screening sample: sobol (the space-filling design of design.screen_designs "
     "points) | grid (full factorial)"),
  KI("design.grid_levels_n", 0, 1000, NOHASH, design.grid_levels_n, 0,
     "staged grid: values of n, evenly spread over n_min..n_max (0 = every n)"),
  KI("design.grid_levels", 2, 1000, NOHASH, design.grid_levels, 5,
     "staged grid: values of each free continuous variable, bounds included"),
  KI("design.screen_slices", 0, GS_MAX_SLICES, NOHASH, design.screen_slices, 6,
     "staged: slices at screening and search (0 = model.slices)"),
  KD("design.screen_measure_revolutions", "revolutions", 1.0, 0, 1e4, NOHASH,
     design.screen_measure_revolutions, 2, "staged: measurement window at screening (0 = steady's)"),
  KD("design.screen_max_revolutions", "revolutions", 1.0, 0, 1e5, NOHASH,
     design.screen_max_revolutions, 20, "staged: simulated-time cap at screening (0 = steady's)"),
  KI("design.search_designs", 0, 100000, NOHASH, design.search_designs, 24,
     "staged: designs of the GP expected-improvement search"),
  KI("design.confirm_count", 0, 1000, NOHASH, design.confirm_count, 3,
     "staged: k best candidates re-simulated at full fidelity"),
  KI("design.confirm_slices", 0, GS_MAX_SLICES, NOHASH, design.confirm_slices, 0,
     "staged: slices at confirmation (0 = model.slices)"),
  KD("design.confirm_measure_revolutions", "revolutions", 1.0, 0, 1e4, NOHASH,
     design.confirm_measure_revolutions, 12, "staged: measurement window at confirmation (0 = steady's)"),
  KD("design.confirm_max_revolutions", "revolutions", 1.0, 0, 1e5, NOHASH,
     design.confirm_max_revolutions, 0, "staged: simulated-time cap at confirmation (0 = steady's + "
     "the longer window)"),
  KD("design.level_scatter_dB", "dB", 1.0, 0, 100, NOHASH, design.level_scatter, 0.3,
     "scatter (1 sigma) of one simulated level over an 8-revolution window, for the verdict (docs/validation.md)"),
  KB("design.damping_break_even", NOHASH, design.damping_break_even, 1,
     "model-form spreads also search each form's break-even support damping ratio over "
     "design.damping_low..design.damping_high (ges.damping_ratio and ring.damping_ratio set together)"),
  KD("design.damping_low", "", 1.0, 0, 2, LO_OPEN | NOHASH, design.damping_low, 0.005,
     "low end of the plausible support damping ratio (a one-piece steel part)"),
  KD("design.damping_high", "", 1.0, 0, 2, LO_OPEN | NOHASH, design.damping_high, 0.1,
     "high end of the plausible support damping ratio (jointed steel assemblies and above)"),
  KD("design.damping_tolerance", "", 1.0, 0, 10, LO_OPEN | NOHASH, design.damping_tolerance, 0.1,
     "break-even bisection stops when the bracket's ratio hi/lo is at most 1 + this"),
  KE("design.scenario_aggregate", scenario_aggregate_names, NOHASH | SCEN,
     design.scenario_aggregate, SCEN_WORST,
     "how the design.scenarios' envelope objectives make a design's objective: the largest or "
     "their mean"),
  KD("design.critical_speed_margin_pct", "%", 0.01, 0, 100, NOHASH | ROTOR,
     design.critical_speed_margin, 0,
     "required separation |N_c - N|/N of every forward critical speed of the rotor from every "
     "envelope speed (0 = off; needs the rotor section; API 684 convention)"),

  /* --- rotor: the rigid rotor on the GES bearing and one other support
   * (src/physics/rotor.h, docs/model.md "Rotor critical speeds").  The
   * section is optional: rotor.mass_kg = 0 (the default) means no rotor,
   * and then none of these keys is used, printed or hashed (ROTOR flag). */
  KD("rotor.mass_kg", "kg", 1.0, 0, 1e5, NOHASH | ROTOR, rotor.mass, 0,
     "rotor mass m (0 = no rotor)"),
  KD("rotor.transverse_inertia_kg_m2", "kg m^2", 1.0, 0, 1e5, NOHASH | ROTOR,
     rotor.transverse_inertia, 0, "transverse moment of inertia I_d about the centre of mass"),
  KD("rotor.polar_inertia_kg_m2", "kg m^2", 1.0, 0, 1e5, NOHASH | ROTOR, rotor.polar_inertia, 0,
     "polar moment of inertia I_p about the spin axis"),
  KD("rotor.ges_position_m", "m", 1.0, -100, 100, NOHASH | ROTOR, rotor.ges_position, 0,
     "signed axial distance of the GES bearing from the centre of mass"),
  KD("rotor.other_position_m", "m", 1.0, -100, 100, NOHASH | ROTOR, rotor.other_position, 0,
     "signed axial distance of the other support from the centre of mass"),
  KD("rotor.other_stiffness_N_per_m", "N/m", 1.0, 0, 1e13, NOHASH | ROTOR, rotor.other_stiffness,
     0, "radial stiffness of the other support (isotropic)"),
  KD("rotor.other_damping_N_s_per_m", "N s/m", 1.0, 0, 1e9, NOHASH | ROTOR, rotor.other_damping,
     0, "viscous damping of the other support"),
  KI("rotor.ges_node", -1, 1000000, NOHASH | ROTOR, rotor.ges_node, -1,
     "shaft node of the GES bearing in the ROSS rotor model that loads `stiffness --ross`'s "
     "BearingElement (its n; -1 = not given: --ross is refused until it is set)"),

  /* --- sensor: the accelerometer on the housing (src/signal/sensor.h,
   * docs/model.md section 18).  Optional: without a sensor section none of
   * these keys is used, printed or hashed (SENSOR flag), so every result
   * and hash stays what it was.  The SDOF housing's keys; its other form,
   * sensor.frf_csv (a measured accelerance), is read by config_sensor.c. */
  KD("sensor.mass_kg", "kg", 1.0, 0, 1e6, NOHASH | SENSOR, sensor.mass, 0,
     "SDOF housing: mass m_h carrying the accelerometer (0 = no SDOF housing)"),
  KD("sensor.stiffness_N_per_m", "N/m", 1.0, 0, 1e13, NOHASH | SENSOR, sensor.stiffness, 0,
     "SDOF housing: stiffness k_h of the housing to ground"),
  KD("sensor.damping_ratio", "", 1.0, 0, 10, NOHASH | SENSOR, sensor.damping_ratio, 0,
     "SDOF housing: damping ratio zeta_h = c_h / (2 sqrt(k_h m_h))"),
};

const size_t cfg_nkeys = sizeof cfg_schema / sizeof cfg_schema[0];

const cfg_key cfg_env_load_key = {"envelope.radial_load_N", KT_DOUBLE, "N", 1.0, 0, 1e7, NOHASH,
                                     0, 0, NULL, NULL, 0, NULL, "radial load of an envelope point"};
const cfg_key cfg_env_speed_key = {"envelope.speed_rpm", KT_DOUBLE, "rpm", GS_RPM, 0, 1e6,
                                      LO_OPEN | NOHASH, 0, 0, NULL, NULL, 0, NULL,
                                      "inner ring speed of an envelope point"};
const cfg_key cfg_env_weight_key = {"envelope.weight", KT_DOUBLE, "", 1.0, 0, 1e6, NOHASH,
                                       0, 0, NULL, NULL, 0, NULL, "relative weight of a point"};

static const double default_loads_N[] = {600, 1000, 1400};
static const double default_speeds_rpm[] = {6000, 10000, 14000};

/* Keys outside the table, for lookups and suggestions. */
const char *const cfg_envelope_keys[] = {"envelope.points", "envelope.grid",
                                            "envelope.grid.radial_load_N",
                                            "envelope.grid.speed_rpm", NULL};

/* ------------------------------------------------------------------------ */
/* Field access                                                             */
/* ------------------------------------------------------------------------ */

/* Store a value given in config units (bool 0/1, enum index). */
void cfg_put_value(gs_params *p, const cfg_key *k, double v)
{
  char *f = (char *)p + k->offset;
  switch (k->type) {
  case KT_DOUBLE: {
    double si = v * k->scale;
    memcpy(f, &si, sizeof si);
    break;
  }
  case KT_INT:
  case KT_BOOL:
  case KT_ENUM: {
    int i = (int)v;
    memcpy(f, &i, sizeof i);
    break;
  }
  case KT_LONG: {
    long l = (long)v;
    memcpy(f, &l, sizeof l);
    break;
  }
  case KT_UINT: {
    unsigned u = (unsigned)v;
    memcpy(f, &u, sizeof u);
    break;
  }
  case KT_STRING: break;
  }
}

void cfg_put_string(gs_params *p, const cfg_key *k, const char *s)
{
  char *f = (char *)p + k->offset;
  size_t n = strlen(s);
  if (n >= k->size) n = k->size - 1;
  memset(f, 0, k->size);
  memcpy(f, s, n);
}

/* The stored value: SI for doubles, the integer otherwise. */
static double get_si(const gs_params *p, const cfg_key *k)
{
  const char *f = (const char *)p + k->offset;
  switch (k->type) {
  case KT_DOUBLE: {
    double d;
    memcpy(&d, f, sizeof d);
    return d;
  }
  case KT_INT:
  case KT_BOOL:
  case KT_ENUM: {
    int i;
    memcpy(&i, f, sizeof i);
    return (double)i;
  }
  case KT_LONG: {
    long l;
    memcpy(&l, f, sizeof l);
    return (double)l;
  }
  case KT_UINT: {
    unsigned u;
    memcpy(&u, f, sizeof u);
    return (double)u;
  }
  case KT_STRING: break;
  }
  return 0.0;
}

/* SI -> config units, rounded to 15 significant digits so that 0.065 m
 * reads back as 65 mm, not 65.00000000000001. */
double cfg_to_config_units(double si, double scale)
{
  if (scale == 1.0 || !isfinite(si)) return si;
  /* the shortest of 15, 16 and 17 significant digits that reads back to
   * the very SI value (value x scale == si): a value written in the config
   * with 15 digits or fewer is its 15-digit self, as before; one that
   * needs more (--set bearing.pitch_diameter_mm=65.00000000000001) keeps
   * them, so config.json and best.yaml read back to the run's config */
  char b[40];
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(b, sizeof b, "%.*g", digits, si / scale);
    const double v = strtod(b, NULL);
    if (v * scale == si) return v;
  }
  snprintf(b, sizeof b, "%.15g", si / scale);
  return strtod(b, NULL);
}

double cfg_key_value(const gs_params *p, const cfg_key *k)
{
  double v = get_si(p, k);
  return k->type == KT_DOUBLE ? cfg_to_config_units(v, k->scale) : v;
}

int cfg_enum_names(const cfg_key *k, const char **nm)
{
  int n = 0;
  const char *h;
  if (k->rows)
    while (n < CFG_MAX_ENUM && k->rows(n, &nm[n], &h)) n++;
  else
    while (n < CFG_MAX_ENUM && k->names[n]) nm[n] = k->names[n], n++;
  nm[n] = NULL;
  return n;
}

const char *cfg_key_help(const char *key, const char **unit)
{
  const cfg_key *k = key ? cfg_find_key(key) : NULL;
  if (unit) *unit = k && k->unit ? k->unit : "";
  if (!k || !k->rows) return k ? k->help : NULL;
  /* a form table's key: "help: name (help) | name | ..." */
  static _Thread_local char b[800];
  size_t j = (size_t)snprintf(b, sizeof b, "%s: ", k->help);
  const char *name, *h;
  for (int i = 0; j < sizeof b && k->rows(i, &name, &h); i++)
    j += (size_t)snprintf(b + j, sizeof b - j, "%s%s%s%s%s", i ? " | " : "", name,
                          *h ? " (" : "", h, *h ? ")" : "");
  return b;
}

const cfg_key *cfg_find_key(const char *name)
{
  for (size_t i = 0; i < cfg_nkeys; i++)
    if (strcmp(cfg_schema[i].name, name) == 0) return &cfg_schema[i];
  return NULL;
}

int cfg_in_range(const cfg_key *k, double v)
{
  if (!(v >= k->lo) || ((k->flags & LO_OPEN) && v == k->lo)) return 0;
  if (!(v <= k->hi) || ((k->flags & HI_OPEN) && v == k->hi)) return 0;
  return 1;
}

int cfg_valid_name(const char *s, size_t size)
{
  size_t n = strlen(s);
  if (n == 0 || n >= size) return 0;
  for (size_t i = 0; i < n; i++) {
    char ch = s[i];
    if (!((ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
          ch == '_'))
      return 0;
  }
  return 1;
}

void cfg_expect_text(const cfg_key *k, char *b, size_t size)
{
  switch (k->type) {
  case KT_DOUBLE:
    snprintf(b, size, "a finite number in %c%.15g, %.15g%c%s%s", (k->flags & LO_OPEN) ? '(' : '[',
             k->lo, k->hi, (k->flags & HI_OPEN) ? ')' : ']', k->unit[0] ? " " : "", k->unit);
    break;
  case KT_INT:
  case KT_LONG:
  case KT_UINT:
    snprintf(b, size, "an integer in [%.15g, %.15g]", k->lo, k->hi);
    break;
  case KT_BOOL: snprintf(b, size, "true or false"); break;
  case KT_ENUM: {
    size_t j = 0;
    j += (size_t)snprintf(b, size, "one of ");
    const char *nm[CFG_MAX_ENUM + 1];
    cfg_enum_names(k, nm);
    for (size_t i = 0; nm[i] && j < size; i++)
      j += (size_t)snprintf(b + j, size - j, "%s%s", i ? "|" : "", nm[i]);
    break;
  }
  case KT_STRING:
    snprintf(b, size, "a name of 1 to %zu letters, digits or '_'", k->size - 1);
    break;
  }
}

/* ------------------------------------------------------------------------ */
/* Suggestions                                                              */
/* ------------------------------------------------------------------------ */

static const char *after_dot(const char *s)
{
  const char *d = strchr(s, '.');
  return d ? d + 1 : s;
}

static int same_section(const char *a, const char *b)
{
  size_t la = (size_t)(after_dot(a) - a), lb = (size_t)(after_dot(b) - b);
  return la == lb && strncmp(a, b, la) == 0;
}

/* The distance of name to a candidate: over the full dotted names, or over
 * the key within its section plus 2 when the section differs (so that
 * bearing.arc_count finds ges.arc_count). */
static size_t key_distance(const char *name, const char *cand)
{
  size_t d = gs_edit_distance(name, cand);
  size_t dk = gs_edit_distance(after_dot(name), after_dot(cand)) + (same_section(name, cand) ? 0 : 2);
  return dk < d ? dk : d;
}

/* Nearest valid key to `name`, or NULL when nothing is close. */
const char *cfg_suggest_key(const char *name)
{
  const char *best = NULL;
  size_t bd = (size_t)-1;
  for (size_t i = 0; i < cfg_nkeys; i++) {
    size_t d = key_distance(name, cfg_schema[i].name);
    if (d < bd) bd = d, best = cfg_schema[i].name;
  }
  for (size_t i = 0; cfg_envelope_keys[i]; i++) {
    size_t d = key_distance(name, cfg_envelope_keys[i]);
    if (d < bd) bd = d, best = cfg_envelope_keys[i];
  }
  {
    size_t d = key_distance(name, CFG_FRF_KEY);
    if (d < bd) bd = d, best = CFG_FRF_KEY;
  }
  size_t len = strlen(after_dot(name));
  size_t limit = len / 2 > 3 ? len / 2 : 3;
  return bd <= limit ? best : NULL;
}

const char *cfg_suggest_in(const char *name, const char *const *list)
{
  const char *best = NULL;
  size_t bd = (size_t)-1;
  for (size_t i = 0; list[i]; i++) {
    size_t d = gs_edit_distance(name, list[i]);
    if (d < bd) bd = d, best = list[i];
  }
  size_t limit = strlen(name) / 2 > 2 ? strlen(name) / 2 : 2;
  return bd <= limit ? best : NULL;
}

/* ------------------------------------------------------------------------ */
/* Defaults                                                                 */
/* ------------------------------------------------------------------------ */

void cfg_build_grid(envelope_params *e, const double *loads, int nl, const double *speeds,
                       int ns)
{
  memset(e, 0, sizeof *e);
  e->count = nl * ns;
  for (int i = 0; i < nl; i++)
    for (int j = 0; j < ns; j++) {
      envelope_point *pt = &e->point[i * ns + j];
      pt->radial_load = loads[i];
      pt->speed = speeds[j];
      pt->weight = 1.0;
    }
}

void cfg_defaults(gs_params *p)
{
  memset(p, 0, sizeof *p);
  for (size_t i = 0; i < cfg_nkeys; i++) {
    if (cfg_schema[i].type == KT_STRING) cfg_put_string(p, &cfg_schema[i], cfg_schema[i].def_str);
    else cfg_put_value(p, &cfg_schema[i], cfg_schema[i].def);
  }
  double loads[3], speeds[3];
  for (int i = 0; i < 3; i++) {
    loads[i] = default_loads_N[i] * cfg_env_load_key.scale;
    speeds[i] = default_speeds_rpm[i] * cfg_env_speed_key.scale;
  }
  cfg_build_grid(&p->envelope, loads, 3, speeds, 3);
}

/* ------------------------------------------------------------------------ */
/* Queries                                                                  */
/* ------------------------------------------------------------------------ */

gs_status cfg_get(const gs_params *p, const char *key, double *value, gs_error *err)
{
  gs_error_clear(err);
  const cfg_key *k = key ? cfg_find_key(key) : NULL;
  if (!k) {
    const char *s = key ? cfg_suggest_key(key) : NULL;
    if (s) return gs_error_set(err, GS_EINPUT, "unknown key '%s', did you mean '%s'?", key, s);
    return gs_error_set(err, GS_EINPUT, "unknown or non-scalar key '%s'", key ? key : "(null)");
  }
  if (k->type == KT_STRING)
    return gs_error_set(err, GS_EINPUT, "%s: is a name, not a number", key);
  *value = cfg_key_value(p, k);
  return GS_OK;
}

static json_t *section_object(json_t *root, const char *name)
{
  char sec[MAX_KEY];
  size_t n = (size_t)(after_dot(name) - name) - 1;
  if (n >= sizeof sec) n = sizeof sec - 1;
  memcpy(sec, name, n);
  sec[n] = '\0';
  json_t *o = json_object_get(root, sec);
  if (!o) {
    o = json_object();
    if (!o || json_object_set_new(root, sec, o)) return NULL;
  }
  return o;
}

json_t *cfg_to_json(const gs_params *p)
{
  json_t *root = json_object();
  if (!root) return NULL;
  for (size_t i = 0; i < cfg_nkeys; i++) {
    const cfg_key *k = &cfg_schema[i];
    /* without a rotor its keys are left out: the JSON (and so the config
     * hash of provenance.json) is that of a config written before them */
    if ((k->flags & ROTOR) && p->rotor.mass == 0.0) continue;
    if ((k->flags & SCEN) && p->design.nscenarios == 0) continue;
    if ((k->flags & SENSOR) && gs_sensor_kind(&p->sensor) == SENSOR_NONE) continue;
    json_t *sec = section_object(root, k->name);
    if (!sec) goto fail;
    json_t *v;
    double x = cfg_key_value(p, k);
    switch (k->type) {
    case KT_DOUBLE: v = json_real(x); break;
    case KT_BOOL: v = json_boolean(x != 0); break;
    case KT_ENUM: {
      const char *nm[CFG_MAX_ENUM + 1];
      int n = cfg_enum_names(k, nm);
      v = (x >= 0 && x < n) ? json_string(nm[(int)x]) : json_integer((json_int_t)x);
      break;
    }
    case KT_STRING: {
      char s[64];
      size_t n = k->size < sizeof s ? k->size : sizeof s;
      memcpy(s, (const char *)p + k->offset, n);
      s[n - 1] = '\0';
      v = json_string(s);
      break;
    }
    default: v = json_integer((json_int_t)x); break;
    }
    if (!v || json_object_set_new(sec, after_dot(k->name), v)) goto fail;
  }
  if (p->design.nscenarios > 0) {
    json_t *sec = json_object_get(root, "design");
    if (!sec || json_object_set_new(sec, "scenarios", cfg_scenarios_json(&p->design))) goto fail;
  }
  if (gs_sensor_kind(&p->sensor) == SENSOR_FRF) {
    /* the measured accelerance by its resolved path (config_sensor.c),
     * beside the SDOF keys (0: unused) */
    json_t *sen = json_object_get(root, "sensor");
    if (!sen || json_object_set_new(sen, "frf_csv", json_string(p->sensor.frf_path))) goto fail;
  }
  {
    /* json_object_set_new() refuses a NULL value and steals it on failure */
    json_t *env = json_object();
    if (json_object_set_new(root, "envelope", env)) goto fail;
    json_t *pts = json_array();
    if (json_object_set_new(env, "points", pts)) goto fail;
    int n = p->envelope.count;
    if (n < 0) n = 0;
    if (n > GS_MAX_ENVELOPE) n = GS_MAX_ENVELOPE;
    for (int i = 0; i < n; i++) {
      const envelope_point *pt = &p->envelope.point[i];
      json_t *o = json_pack("{s:f, s:f, s:f}", "radial_load_N", pt->radial_load, "speed_rpm",
                            cfg_to_config_units(pt->speed, cfg_env_speed_key.scale), "weight", pt->weight);
      if (!o || json_array_append_new(pts, o)) goto fail;
    }
  }
  return root;
fail:
  json_decref(root);
  return NULL;
}

/* FNV-1a 64 (util.h) of a 64-bit value */
static unsigned long long fnv_u64(unsigned long long h, uint64_t v)
{
  unsigned char b[8];
  for (int i = 0; i < 8; i++) b[i] = (unsigned char)(v >> (8 * i));
  return gs_fnv1a(h, b, sizeof b);
}

static unsigned long long fnv_double(unsigned long long h, double d)
{
  if (d == 0.0) d = 0.0; /* -0 -> +0 */
  uint64_t bits;
  memcpy(&bits, &d, sizeof bits);
  return fnv_u64(h, bits);
}

/* The sensor, hashed after every table key and only when the config has
 * one (a config without gives the hash it gave before the sensor): its
 * kind, then the SDOF housing's three values in SI, or the measured
 * accelerance's rows (frequency, magnitude: the file's content, not its
 * name). */
static unsigned long long sensor_hash(unsigned long long h, const sensor_params *s)
{
  const sensor_kind kind = gs_sensor_kind(s);
  if (kind == SENSOR_NONE) return h;
  h = gs_fnv1a(h, "sensor", sizeof "sensor");
  h = fnv_u64(h, (uint64_t)kind);
  if (kind == SENSOR_SDOF) {
    h = fnv_double(h, s->mass);
    h = fnv_double(h, s->stiffness);
    return fnv_double(h, s->damping_ratio);
  }
  h = fnv_u64(h, (uint64_t)s->frf_points);
  for (int i = 0; i < s->frf_points && i < GS_MAX_FRF; i++) {
    h = fnv_double(h, s->frf_f[i]);
    h = fnv_double(h, s->frf_mag[i]);
  }
  return h;
}

unsigned long long cfg_model_hash(const gs_params *p)
{
  unsigned long long h = 14695981039346656037ULL;
  h = fnv_u64(h, (uint64_t)GS_MODEL_REVISION);
  for (size_t i = 0; i < cfg_nkeys; i++) {
    const cfg_key *k = &cfg_schema[i];
    if ((k->flags & NOHASH) && !((k->flags & FEHASH) && p->ges.coupling == GES_COUPLING_FE))
      continue;
    h = gs_fnv1a(h, k->name, strlen(k->name) + 1);
    if (k->type == KT_DOUBLE) {
      double d = get_si(p, k);
      if (d == 0.0) d = 0.0; /* -0 -> +0 */
      uint64_t bits;
      memcpy(&bits, &d, sizeof bits);
      h = fnv_u64(h, bits);
    } else if (k->type == KT_STRING) {
      const char *s = (const char *)p + k->offset;
      h = gs_fnv1a(h, s, strnlen(s, k->size) + 1);
    } else {
      h = fnv_u64(h, (uint64_t)(int64_t)get_si(p, k));
    }
  }
  return sensor_hash(h, &p->sensor);
}

json_t *cfg_scenarios_json(const design_params *d)
{
  json_t *a = json_array();
  for (int s = 0; a && s < d->nscenarios; s++) {
    const design_scenario *sc = &d->scenario[s];
    json_t *o = json_object();
    if (!o || json_array_append_new(a, o) || json_object_set_new(o, "name", json_string(sc->name))) {
      json_decref(a);
      return NULL;
    }
    for (int i = 0; i < sc->nkeys; i++)
      if (json_object_set_new(o, sc->key[i].key, json_string(sc->key[i].value))) {
        json_decref(a);
        return NULL;
      }
  }
  return a;
}

/* ------------------------------------------------------------------------ */
/* Error collection (the loader's, the checks' and the scenarios': here,   */
/* below all three, so that config_yaml.c -> config_check.c is one way)     */
/* ------------------------------------------------------------------------ */

void cfg_report(cfg_ctx *c, const yaml_mark_t *m, const char *fmt, ...)
{
  if (c->nerr > MAX_ERRORS) return;
  const char *where = c->file ? c->file : c->origin;
  if (c->nerr == MAX_ERRORS) {
    gs_error_add(c->err, GS_EINPUT, "%s: more than %d errors, the rest not shown", where,
                 MAX_ERRORS);
    c->nerr++;
    return;
  }
  char line[1200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  if (c->file && m)
    gs_error_add(c->err, GS_EINPUT, "%s:%lu:%lu: %s", c->file, (unsigned long)m->line + 1,
                 (unsigned long)m->column + 1, line);
  else if (where[0])
    gs_error_add(c->err, GS_EINPUT, "%s: %s", where, line);
  else
    gs_error_add(c->err, GS_EINPUT, "%s", line);
  c->nerr++;
}
