/*
 * config.c - YAML configs -> validated SI gs_params (contract: config.h).
 *
 * Schema.  One static table, `schema` below, lists every config key
 * ("section.key_unit") with its type, the factor that converts the config
 * unit to SI (SI value = config value x scale), its range in the config's
 * own unit, where it lives in gs_params and its default (in config units).
 * It is the only place where units are converted (shared/MODEL.md
 * section 1): cfg_defaults(), the YAML loader, --set, cfg_get(),
 * cfg_to_json() and cfg_model_hash() all go through it.  Every field of
 * gs_params has exactly one key; the envelope (a list of operating points)
 * is the one section that is not a flat set of scalars (see below).
 *
 * Defaults: the default bearing of shared/MODEL.md section 14 (NU1010-class
 * CRB on the seed's best GES n = 24, H = 0.4 mm, H' = 1.2 mm, alpha = 2.5
 * deg), the design box of section 13, and the nine-point envelope
 * {600, 1000, 1400} N x {6000, 10000, 14000} rpm.  Choices the model text
 * leaves open are documented beside their table rows (cage, crown, ...).
 *
 * Envelope.  `envelope:` holds either `points:` - a sequence of mappings
 * {radial_load_N, speed_rpm, weight (optional, default 1)} - or `grid:` -
 * {radial_load_N: [..], speed_rpm: [..]}, the full factorial with weights 1,
 * stored load-major: point[i_load * n_speed + i_speed].  A grid that gives
 * only one of its two lists takes the other from the current envelope (the
 * defaults in a file, the file's envelope for --set), which must be a grid.
 * At most GS_MAX_ENVELOPE points.
 *
 * Errors.  Every problem of a file is collected (up to MAX_ERRORS lines) as
 *   FILE:LINE:COL: key.path: expected <type, range, unit>, found <what>
 * (libyaml marks, reported 1-based).  --set problems start with
 * "--set key=value: ".  Unknown keys get the nearest valid key (Levenshtein
 * over the full dotted names and over the key within its section).  All have
 * code GS_EINPUT, unreadable files included.  Only a regular file is read:
 * a directory is "FILE: cannot read: Is a directory", a FIFO, device or
 * socket "FILE: not a regular file (a named pipe)" (opened with O_NONBLOCK
 * and fstat-ed first, so a FIFO without a writer does not hang the load).
 *
 * Consistency (cfg_check) also mirrors every parameter refusal of sim_run
 * and model_create (src/solve/sim.c check_params / alloc_buffers, src/physics/model.c):
 * a set that passes cfg_check is never refused later as bad input.
 *
 * Model hash.  cfg_model_hash() is FNV-1a 64 over (key name, SI value) of
 * every key EXCEPT: the design variables ges.arc_count, ges.beam_thickness_mm,
 * ges.groove_gap_mm, ges.transition_angle_deg; operating.*; model.support;
 * envelope.*; design.*.  Those rows carry the NOHASH flag.  Doubles are
 * hashed as their IEEE-754 bit pattern (-0 taken as +0), integers as 64-bit
 * two's complement, strings with their terminating NUL, all little-endian,
 * in table order - so the hash is stable across runs and machines, and it
 * changes when a key is added, renamed or its unit changed (as it should).
 */
#include "io/config.h"
#include "base/alloc.h"
#include "io/yaml_limits.h"
#include "base/util.h"

#include <yaml.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define CFG_PI 3.14159265358979323846
#define MM 1e-3
#define UM 1e-6
#define DEG (CFG_PI / 180.0)
#define RPM (CFG_PI / 30.0) /* 2 pi / 60 */
#define GPA 1e9
#define MPA 1e6

#define MAX_ERRORS 50             /* lines collected from one load          */
#define MAX_FILE_BYTES (16u << 20) /* refuse configs larger than 16 MiB    */
#define MAX_KEY 128               /* longest dotted key handled            */

/* ------------------------------------------------------------------------ */
/* The schema                                                               */
/* ------------------------------------------------------------------------ */

typedef enum key_type {
  KT_DOUBLE,
  KT_INT,
  KT_LONG,
  KT_UINT,
  KT_BOOL,   /* int 0/1                                                    */
  KT_ENUM,   /* int index into names                                       */
  KT_STRING  /* char[size], letters, digits and '_'                        */
} key_type;

enum {
  LO_OPEN = 1, /* range excludes lo                                         */
  HI_OPEN = 2, /* range excludes hi                                         */
  NOHASH = 4   /* not part of cfg_model_hash (design/operating/...)         */
};

typedef struct cfg_key {
  const char *name;          /* "section.key_unit"                         */
  key_type type;
  const char *unit;          /* config unit as printed, "" if none          */
  double scale;              /* SI = config value x scale                   */
  double lo, hi;             /* range in config units                       */
  int flags;                 /* LO_OPEN | HI_OPEN | NOHASH                  */
  size_t offset;             /* offsetof(gs_params, field)                  */
  size_t size;               /* sizeof the field                            */
  const char *const *names;  /* KT_ENUM: NULL-terminated, index = value     */
  double def;                /* default, config units (bool 0/1, enum idx)  */
  const char *def_str;       /* KT_STRING default                           */
  const char *help;          /* one line: meaning (the unit is in `unit`)   */
} cfg_key;

static const char *const crown_names[] = {"straight", "circular", "logarithmic", NULL};
static const char *const support_names[] = {"rigid", "ges", NULL};
static const char *const dof_names[] = {"planar", "spatial", NULL};
static const char *const flexure_names[] = {"modal", "quasi_static", "rigid", NULL};
static const char *const coupling_names[] = {"beam", "radial", "seed", NULL};
static const char *const linsol_names[] = {"dense", "klu", "arrow", NULL};
static const char *const jac_names[] = {"fd", "structured", NULL};
static const char *const objective_names[] = {"energy_mean", "worst", "mean", "mean_std",
                                              "robust", NULL};
static const char *const strategy_names[] = {"sweep", "global", "staged", NULL};
static const char *const screen_names[] = {"sobol", "grid", NULL};

/* Field access with a compile-time type check: a row whose field does not
 * have the C type of its key type does not compile (negative array size). */
#define FLD(f) ((gs_params *)0)->f
#define TYPED(f, T) (offsetof(gs_params, f) + 0 * sizeof(char[_Generic(FLD(f), T: 1, default: -1)]))
#define SIZED(f) (offsetof(gs_params, f) + 0 * sizeof(char[sizeof(FLD(f)) == sizeof(int) ? 1 : -1]))

#define KD(n, u, s, lo, hi, fl, f, d, h) \
  {n, KT_DOUBLE, u, s, lo, hi, fl, TYPED(f, double), sizeof(FLD(f)), NULL, d, NULL, h}
#define KI(n, lo, hi, fl, f, d, h) \
  {n, KT_INT, "", 1.0, lo, hi, fl, TYPED(f, int), sizeof(FLD(f)), NULL, d, NULL, h}
#define KL(n, lo, hi, fl, f, d, h) \
  {n, KT_LONG, "", 1.0, lo, hi, fl, TYPED(f, long), sizeof(FLD(f)), NULL, d, NULL, h}
#define KU(n, lo, hi, fl, f, d, h) \
  {n, KT_UINT, "", 1.0, lo, hi, fl, TYPED(f, unsigned), sizeof(FLD(f)), NULL, d, NULL, h}
#define KB(n, fl, f, d, h) \
  {n, KT_BOOL, "", 1.0, 0, 1, fl, TYPED(f, int), sizeof(FLD(f)), NULL, d, NULL, h}
#define KE(n, names, fl, f, d, h) \
  {n, KT_ENUM, "", 1.0, 0, 0, fl, SIZED(f), sizeof(FLD(f)), names, d, NULL, h}
#define KS(n, fl, f, d, h) \
  {n, KT_STRING, "", 1.0, 0, 0, fl, TYPED(f, char *), sizeof(FLD(f)), NULL, 0, d, h}

static const cfg_key schema[] = {
  /* --- bearing: NU1010-class CRB, MODEL.md section 14 ------------------- */
  KI("bearing.roller_count", 3, GS_MAX_ROLLERS, 0, bearing.roller_count, 20,
     "number of rollers Z"),
  KD("bearing.roller_diameter_mm", "mm", MM, 0, 500, LO_OPEN, bearing.roller_diameter, 8,
     "roller diameter D"),
  KD("bearing.roller_effective_length_mm", "mm", MM, 0, 500, LO_OPEN, bearing.roller_length, 7.6,
     "effective (contact) length l of a roller"),
  KD("bearing.pitch_diameter_mm", "mm", MM, 0, 5000, LO_OPEN, bearing.pitch_diameter, 65,
     "pitch diameter d_m"),
  KD("bearing.diametral_clearance_um", "um", UM, -50, 1000, 0, bearing.clearance, 20,
     "diametral clearance P_d (negative: preload)"),
  KE("bearing.crown_profile", crown_names, 0, bearing.crown, CROWN_LOG,
     "roller crown: straight | circular | logarithmic (Johns-Gohar)"),
  /* 5 um at the roller end: a light aero log crown for l = 7.6 mm (design
   * load ~ 0.1 C), about 3 Hertz approaches at the reference load. */
  KD("bearing.crown_drop_um", "um", UM, 0, 1000, 0, bearing.crown_drop, 5,
     "crown drop at the roller end"),
  /* flat length of the circular crown (unused by the others): ~ 0.55 l */
  KD("bearing.crown_flat_length_mm", "mm", MM, 0, 500, 0, bearing.crown_flat_length, 4.2,
     "flat centre length of the circular crown"),
  KD("bearing.elastic_modulus_GPa", "GPa", GPA, 0, 1000, LO_OPEN, bearing.E, 206,
     "elastic modulus of rings and rollers"),
  KD("bearing.poisson_ratio", "", 1.0, 0, 0.5, HI_OPEN, bearing.nu, 0.3,
     "Poisson ratio of rings and rollers"),
  KD("bearing.density_kg_m3", "kg/m^3", 1.0, 0, 30000, LO_OPEN, bearing.density, 7850,
     "density of rings and rollers"),
  KD("bearing.bore_mm", "mm", MM, 0, 5000, LO_OPEN, bearing.bore, 50, "inner ring bore"),
  KD("bearing.outside_diameter_mm", "mm", MM, 0, 5000, LO_OPEN, bearing.outside_diameter, 80,
     "outer ring outside diameter"),
  KD("bearing.width_mm", "mm", MM, 0, 1000, LO_OPEN, bearing.width, 16, "ring width"),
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
  KD("bearing.flange_clearance_um", "um", UM, 0, 1000, 0, bearing.flange_clearance, 20,
     "total axial end clearance s_e of a roller between the outer ring ribs"),
  KD("bearing.flange_contact_height_mm", "mm", MM, 0, 250, 0, bearing.flange_height, 3.2,
     "height h_f of the roller end / rib contact above the roller axis"),
  KD("bearing.flange_end_radius_mm", "mm", MM, 0, 1e5, LO_OPEN, bearing.flange_end_radius, 20,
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
  KD("bearing.flange_band_halfwidth_mm", "mm", MM, 0, 250, 0, bearing.flange_band_halfwidth, 0,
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
  KD("cage.pocket_clearance_mm", "mm", MM, 0, 10, LO_OPEN, cage.pocket_clearance, 0.2,
     "total circumferential pocket clearance C_p"),
  KD("cage.guide_clearance_mm", "mm", MM, 0, 10, LO_OPEN, cage.guide_clearance, 0.4,
     "diametral guide (land) clearance, radial c_g = half"),
  KD("cage.land_diameter_mm", "mm", MM, 0, 5000, LO_OPEN, cage.land_diameter, 71,
     "guiding land diameter on the outer ring"),
  KD("cage.land_width_mm", "mm", MM, 0, 1000, LO_OPEN, cage.land_width, 4,
     "total width L_g of the guiding lands (2 x 2 mm)"),
  KD("cage.face_outer_diameter_mm", "mm", MM, 0, 5000, LO_OPEN, cage.face_outer_diameter, 70.6,
     "cage outside diameter, for the face windage torque"),
  KD("cage.elastic_modulus_GPa", "GPa", GPA, 0, 1000, LO_OPEN, cage.E, 110,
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
  KD("lube.roughness_um", "um", UM, 0, 100, 0, lube.roughness, 0.1,
     "composite rms surface roughness, for the film parameter lambda"),

  /* --- ges: groove elastic support, MODEL.md section 9 ------------------ */
  KI("ges.arc_count", 3, GS_MAX_ARCS, NOHASH, ges.arc_count, 24,
     "number n of arc beams (design variable)"),
  KD("ges.beam_thickness_mm", "mm", MM, 0, 100, LO_OPEN | NOHASH, ges.beam_thickness, 0.4,
     "radial beam thickness H (design variable)"),
  KD("ges.groove_gap_mm", "mm", MM, 0, 100, LO_OPEN | NOHASH, ges.groove_gap, 1.2,
     "radial groove gap H' (design variable)"),
  KD("ges.transition_angle_deg", "deg", DEG, 0, 180, HI_OPEN | NOHASH, ges.transition_angle, 2.5,
     "transition zone angle alpha between beams (design variable)"),
  KD("ges.bore_mm", "mm", MM, 0, 5000, LO_OPEN, ges.bore, 80, "GES bore D_i"),
  KD("ges.outside_diameter_mm", "mm", MM, 0, 5000, LO_OPEN, ges.outside_diameter, 100,
     "GES outside diameter D_o"),
  KD("ges.width_mm", "mm", MM, 0, 1000, LO_OPEN, ges.width, 16, "GES (beam) width b"),
  KD("ges.sleeve_thickness_mm", "mm", MM, 0, 100, 0, ges.sleeve_thickness, 0,
     "sleeve thickness t_s (0: grooves cut into the outer ring)"),
  KD("ges.elastic_modulus_GPa", "GPa", GPA, 0, 1000, LO_OPEN, ges.E, 206, "GES elastic modulus"),
  KD("ges.poisson_ratio", "", 1.0, 0, 0.5, HI_OPEN, ges.nu, 0.3, "GES Poisson ratio"),
  KD("ges.density_kg_m3", "kg/m^3", 1.0, 0, 30000, LO_OPEN, ges.density, 7850, "GES density"),
  KD("ges.first_azimuth_deg", "deg", DEG, -360, 360, 0, ges.first_azimuth, 0,
     "azimuth epsilon_1 of end B_1 of the first beam, from +Y"),
  KD("ges.shear_coefficient", "", 1.0, 0, 10, LO_OPEN, ges.shear_coefficient, 1.2,
     "shear coefficient mu of the beam section (1.2: rectangle)"),
  KD("ges.damping_ratio", "", 1.0, 0, 2, 0, ges.damping_ratio, 0.02,
     "structural damping ratio of the beams"),
  KD("ges.stop_stiffness_N_per_m", "N/m", 1.0, 0, 1e13, LO_OPEN, ges.stop_stiffness, 1e9,
     "contact stiffness of the travel stop (groove closed)"),
  /* spring steel (e.g. 50CrV4, 60Si2Mn) fatigue-rated allowable */
  KD("ges.allowable_stress_MPa", "MPa", MPA, 0, 10000, LO_OPEN, ges.allowable_stress, 800,
     "allowable beam stress (spring steel)"),
  KE("ges.coupling", coupling_names, 0, ges.coupling, GES_COUPLING_BEAM,
     "beams on the ring: beam (full 2x2 stiffness) | radial (radial springs) | seed (translation "
     "by the full beams, flexure by radial springs)"),

  /* --- ring: outer ring flexure, MODEL.md section 8 --------------------- */
  KE("ring.flexure", flexure_names, 0, ring.flexure, RING_MODAL,
     "outer ring flexure: modal (modes with inertia) | quasi_static (condensed on the contact "
     "loads) | rigid"),
  KI("ring.modes", 2, GS_MAX_MODES, 0, ring.modes, 12,
     "K: flexural modes k = 2..K of the modal and quasi_static rings; K >= n/2 resolves the beams"),
  KD("ring.damping_ratio", "", 1.0, 0, 2, 0, ring.damping_ratio, 0.02,
     "modal damping ratio zeta_k of each flexural mode"),
  KD("ring.outer_ring_mass_kg", "kg", 1.0, 0, 1000, 0, ring.outer_ring_mass, 0,
     "outer ring (plus sleeve) mass (0 = from the geometry)"),
  KB("ring.sleeve_integrated", 0, ring.sleeve_integrated, 1,
     "the GES sleeve adds to the ring section (no effect when t_s = 0)"),

  /* --- operating point, MODEL.md section 14 ----------------------------- */
  KD("operating.radial_load_N", "N", 1.0, 0, 1e7, NOHASH, operating.radial_load, 1000,
     "radial load F_r on the inner ring"),
  KD("operating.speed_rpm", "rpm", RPM, 0, 1e6, LO_OPEN | NOHASH, operating.speed, 10000,
     "inner ring speed"),
  KD("operating.load_angle_deg", "deg", DEG, -360, 360, NOHASH, operating.load_angle, 0,
     "direction of F_r from +Y"),
  KD("operating.gravity_m_s2", "m/s^2", 1.0, 0, 1000, NOHASH, operating.gravity, 0,
     "gravitational acceleration (0 = off)"),
  KD("operating.gravity_angle_deg", "deg", DEG, -360, 360, NOHASH, operating.gravity_angle, 0,
     "direction of gravity from +Y"),
  KD("operating.unbalance_g_mm", "g mm", 1e-6, 0, 1e6, NOHASH, operating.unbalance, 0,
     "rotating unbalance m_u e_u of the inner ring"),
  KD("operating.misalignment_deg", "deg", DEG, -5, 5, NOHASH, operating.misalignment, 0,
     "inner ring tilt (spatial model only)"),

  /* --- model ------------------------------------------------------------ */
  KI("model.slices", 1, GS_MAX_SLICES, 0, model.slices, 16,
     "number N_s of slices per roller contact"),
  KE("model.support", support_names, NOHASH, model.support, SUPPORT_GES,
     "support: rigid (BRS) | ges (BES)"),
  KE("model.dof", dof_names, 0, model.dof, DOF_PLANAR, "degrees of freedom: planar | spatial"),
  KD("model.contact_smoothing_um", "um", UM, 0, 100, LO_OPEN, model.contact_smoothing, 0.1,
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
  KD("design.H_min_mm", "mm", MM, 0, 100, LO_OPEN | NOHASH, design.H_min, 0.2,
     "lower bound of the beam thickness H"),
  KD("design.H_max_mm", "mm", MM, 0, 100, LO_OPEN | NOHASH, design.H_max, 0.8,
     "upper bound of the beam thickness H"),
  KD("design.Hp_min_mm", "mm", MM, 0, 100, LO_OPEN | NOHASH, design.Hp_min, 0.4,
     "lower bound of the groove gap H'"),
  KD("design.Hp_max_mm", "mm", MM, 0, 100, LO_OPEN | NOHASH, design.Hp_max, 1.6,
     "upper bound of the groove gap H'"),
  KD("design.alpha_min_deg", "deg", DEG, 0, 180, HI_OPEN | NOHASH, design.alpha_min, 1,
     "lower bound of the transition angle alpha"),
  KD("design.alpha_max_deg", "deg", DEG, 0, 180, HI_OPEN | NOHASH, design.alpha_max, 5,
     "upper bound of the transition angle alpha"),
  KB("design.fix_n", NOHASH, design.fix_n, 0, "keep n at ges.arc_count"),
  KB("design.fix_H", NOHASH, design.fix_H, 0, "keep H at ges.beam_thickness_mm"),
  KB("design.fix_Hp", NOHASH, design.fix_Hp, 0, "keep H' at ges.groove_gap_mm"),
  KB("design.fix_alpha", NOHASH, design.fix_alpha, 0, "keep alpha at ges.transition_angle_deg"),
  KB("design.form_spread", NOHASH, design.form_spread, 1,
     "end with the chosen design under the six model forms and on the rigid support (DIR/forms)"),
  KE("design.objective", objective_names, NOHASH, design.objective, OBJ_ENERGY_MEAN,
     "objective over the envelope: energy_mean | worst | mean | mean_std | robust (energy "
     "mean, averaged over design.tol_* at the staged confirmation)"),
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
  KD("design.min_wall_mm", "mm", MM, 0, 100, NOHASH, design.min_wall, 1,
     "body wall left outside the outer groove"),
  KD("design.min_gap_mm", "mm", MM, 0, 100, NOHASH, design.min_gap, 0.3,
     "smallest manufacturable groove gap H'"),
  KD("design.min_thickness_mm", "mm", MM, 0, 100, NOHASH, design.min_thickness, 0.2,
     "smallest manufacturable beam thickness H"),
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
  KD("design.tol_H_mm", "mm", MM, 0, 10, NOHASH, design.tol_H, 0.01,
     "manufacturing tolerance of H (1 sigma), robustness studies"),
  KD("design.tol_Hp_mm", "mm", MM, 0, 10, NOHASH, design.tol_Hp, 0.02,
     "manufacturing tolerance of H' (1 sigma)"),
  KD("design.tol_alpha_deg", "deg", DEG, 0, 10, NOHASH, design.tol_alpha, 0.1,
     "manufacturing tolerance of alpha (1 sigma)"),
  KI("design.robust_samples", 0, 100000, NOHASH, design.robust_samples, 8,
     "samples per design in robustness studies and the robust objective"),
  /* staged strategy (optim/stage.h) */
  KI("design.screen_designs", 0, 100000, NOHASH, design.screen_designs, 48,
     "staged: screening sample size (Sobol, every n)"),
  KE("design.screen_sample", screen_names, NOHASH, design.screen_grid, 0,
     "staged: screening sample: sobol (design.screen_designs points) | grid (full factorial)"),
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
};

#define NKEYS (sizeof schema / sizeof schema[0])

/* The envelope's point fields (offset/size unused). */
static const cfg_key env_load_key = {"envelope.radial_load_N", KT_DOUBLE, "N", 1.0, 0, 1e7, NOHASH,
                                     0, 0, NULL, 0, NULL, "radial load of an envelope point"};
static const cfg_key env_speed_key = {"envelope.speed_rpm", KT_DOUBLE, "rpm", RPM, 0, 1e6,
                                      LO_OPEN | NOHASH, 0, 0, NULL, 0, NULL,
                                      "inner ring speed of an envelope point"};
static const cfg_key env_weight_key = {"envelope.weight", KT_DOUBLE, "", 1.0, 0, 1e6, NOHASH,
                                       0, 0, NULL, 0, NULL, "relative weight of a point"};

static const double default_loads_N[] = {600, 1000, 1400};
static const double default_speeds_rpm[] = {6000, 10000, 14000};

static const char *const sections[] = {"bearing", "cage",   "lube",   "ges",
                                       "ring",    "operating", "model", "solver",
                                       "steady",  "envelope", "design", NULL};

/* Keys outside the table, for lookups and suggestions. */
static const char *const envelope_keys[] = {"envelope.points", "envelope.grid",
                                            "envelope.grid.radial_load_N",
                                            "envelope.grid.speed_rpm", NULL};

/* ------------------------------------------------------------------------ */
/* Field access                                                             */
/* ------------------------------------------------------------------------ */

/* Store a value given in config units (bool 0/1, enum index). */
static void put_value(gs_params *p, const cfg_key *k, double v)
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

static void put_string(gs_params *p, const cfg_key *k, const char *s)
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
static double to_config_units(double si, double scale)
{
  if (scale == 1.0 || !isfinite(si)) return si;
  char b[40];
  snprintf(b, sizeof b, "%.15g", si / scale);
  return strtod(b, NULL);
}

static double get_cfg(const gs_params *p, const cfg_key *k)
{
  double v = get_si(p, k);
  return k->type == KT_DOUBLE ? to_config_units(v, k->scale) : v;
}

static const cfg_key *find_key(const char *name)
{
  for (size_t i = 0; i < NKEYS; i++)
    if (strcmp(schema[i].name, name) == 0) return &schema[i];
  return NULL;
}

/* ------------------------------------------------------------------------ */
/* Defaults                                                                 */
/* ------------------------------------------------------------------------ */

static void build_grid(envelope_params *e, const double *loads, int nl, const double *speeds,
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
  for (size_t i = 0; i < NKEYS; i++) {
    if (schema[i].type == KT_STRING) put_string(p, &schema[i], schema[i].def_str);
    else put_value(p, &schema[i], schema[i].def);
  }
  double loads[3], speeds[3];
  for (int i = 0; i < 3; i++) {
    loads[i] = default_loads_N[i] * env_load_key.scale;
    speeds[i] = default_speeds_rpm[i] * env_speed_key.scale;
  }
  build_grid(&p->envelope, loads, 3, speeds, 3);
}

/* ------------------------------------------------------------------------ */
/* Error collection                                                         */
/* ------------------------------------------------------------------------ */

typedef struct ctx {
  gs_params *p;
  gs_error *err;
  const char *file;       /* file name, or NULL for an option            */
  char origin[600];       /* "--set key=value" when file == NULL         */
  yaml_document_t *doc;   /* document being applied                      */
  int nerr;
} ctx;

__attribute__((format(printf, 3, 4)))
static void report(ctx *c, const yaml_mark_t *m, const char *fmt, ...)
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

/* ------------------------------------------------------------------------ */
/* Suggestions                                                              */
/* ------------------------------------------------------------------------ */

static size_t levenshtein(const char *a, const char *b)
{
  size_t la = strlen(a), lb = strlen(b);
  if (la > MAX_KEY) la = MAX_KEY;
  if (lb > MAX_KEY) lb = MAX_KEY;
  size_t row[MAX_KEY + 1];
  for (size_t j = 0; j <= lb; j++) row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t best = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < best) best = up + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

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
  size_t d = levenshtein(name, cand);
  size_t dk = levenshtein(after_dot(name), after_dot(cand)) + (same_section(name, cand) ? 0 : 2);
  return dk < d ? dk : d;
}

/* Nearest valid key to `name`, or NULL when nothing is close. */
static const char *suggest_key(const char *name)
{
  const char *best = NULL;
  size_t bd = (size_t)-1;
  for (size_t i = 0; i < NKEYS; i++) {
    size_t d = key_distance(name, schema[i].name);
    if (d < bd) bd = d, best = schema[i].name;
  }
  for (size_t i = 0; envelope_keys[i]; i++) {
    size_t d = key_distance(name, envelope_keys[i]);
    if (d < bd) bd = d, best = envelope_keys[i];
  }
  size_t len = strlen(after_dot(name));
  size_t limit = len / 2 > 3 ? len / 2 : 3;
  return bd <= limit ? best : NULL;
}

static const char *suggest_in(const char *name, const char *const *list)
{
  const char *best = NULL;
  size_t bd = (size_t)-1;
  for (size_t i = 0; list[i]; i++) {
    size_t d = levenshtein(name, list[i]);
    if (d < bd) bd = d, best = list[i];
  }
  size_t limit = strlen(name) / 2 > 2 ? strlen(name) / 2 : 2;
  return bd <= limit ? best : NULL;
}

static void report_unknown_key(ctx *c, const yaml_mark_t *m, const char *name)
{
  const char *s = suggest_key(name);
  if (s)
    report(c, m, "unknown key '%s', did you mean '%s'?", name, s);
  else
    report(c, m, "unknown key '%s' (configs/default.yaml lists every key)", name);
}

/* ------------------------------------------------------------------------ */
/* Scalars                                                                  */
/* ------------------------------------------------------------------------ */

static int is_quoted(const yaml_node_t *n)
{
  return n->type == YAML_SCALAR_NODE && n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE &&
         n->data.scalar.style != YAML_ANY_SCALAR_STYLE;
}

static const char *scalar_text(const yaml_node_t *n)
{
  return (const char *)n->data.scalar.value;
}

static int is_null(const yaml_node_t *n)
{
  if (n->type != YAML_SCALAR_NODE || is_quoted(n)) return 0;
  const char *s = scalar_text(n);
  return !s[0] || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") ||
         !strcmp(s, "NULL");
}

/* Printable copy of at most 40 characters. */
static void sanitize(const char *s, char *out, size_t size)
{
  size_t j = 0;
  for (size_t i = 0; s[i] && j + 4 < size; i++) {
    if (i == 40) {
      memcpy(out + j, "...", 3);
      j += 3;
      break;
    }
    unsigned char ch = (unsigned char)s[i];
    out[j++] = (ch >= 32 && ch < 127) ? (char)ch : '?';
  }
  out[j] = '\0';
}

static void found_text(const yaml_node_t *n, char *b, size_t size)
{
  char t[64];
  switch (n->type) {
  case YAML_SCALAR_NODE:
    sanitize(scalar_text(n), t, sizeof t);
    if (is_null(n)) snprintf(b, size, "nothing");
    else if (is_quoted(n)) snprintf(b, size, "the quoted string \"%s\"", t);
    else snprintf(b, size, "'%s'", t);
    break;
  case YAML_SEQUENCE_NODE: snprintf(b, size, "a sequence"); break;
  case YAML_MAPPING_NODE: snprintf(b, size, "a mapping"); break;
  default: snprintf(b, size, "an empty node"); break;
  }
}

static void expect_text(const cfg_key *k, char *b, size_t size)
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
    for (size_t i = 0; k->names[i] && j < size; i++)
      j += (size_t)snprintf(b + j, size - j, "%s%s", i ? "|" : "", k->names[i]);
    break;
  }
  case KT_STRING:
    snprintf(b, size, "a name of 1 to %zu letters, digits or '_'", k->size - 1);
    break;
  }
}

static int in_range(const cfg_key *k, double v)
{
  if (!(v >= k->lo) || ((k->flags & LO_OPEN) && v == k->lo)) return 0;
  if (!(v <= k->hi) || ((k->flags & HI_OPEN) && v == k->hi)) return 0;
  return 1;
}

/* nan, inf, .nan, .inf, -.Inf, infinity, ... */
static int names_nonfinite(const char *s)
{
  if (*s == '+' || *s == '-') s++;
  if (*s == '.') s++;
  char low[16];
  size_t i = 0;
  for (; s[i] && i < sizeof low - 1; i++) low[i] = (char)((s[i] >= 'A' && s[i] <= 'Z') ? s[i] + 32 : s[i]);
  low[i] = '\0';
  return !strcmp(low, "nan") || !strcmp(low, "inf") || !strcmp(low, "infinity");
}

/* Decimal number: only [0-9+-.eE], all consumed.  1 ok, 0 not a number,
 * -1 not finite. */
static int parse_double(const char *s, double *v)
{
  if (names_nonfinite(s)) return -1;
  if (!s[0] || strspn(s, "0123456789+-.eE") != strlen(s)) return 0;
  char *end;
  errno = 0;
  double d = strtod(s, &end);
  if (end == s || *end) return 0;
  if (!isfinite(d)) return -1;
  *v = d;
  return 1;
}

/* Decimal integer: optional sign and digits only. */
static int parse_integer(const char *s, double *v)
{
  const char *q = s;
  if (*q == '+' || *q == '-') q++;
  if (!*q || strspn(q, "0123456789") != strlen(q)) return 0;
  errno = 0;
  char *end;
  long long ll = strtoll(s, &end, 10);
  if (errno == ERANGE || *end) return 0;
  *v = (double)ll;
  return 1;
}

static int valid_name(const char *s, size_t size)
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

/* Parse node as the value of k.  Numbers, bools and enum indices go to *v
 * (config units), strings to s.  Reports under `path` and returns -1 when
 * the value is refused. */
static int parse_scalar(ctx *c, const char *path, const cfg_key *k, const yaml_node_t *n,
                        double *v, char *s, size_t ssize)
{
  char expect[200], found[120];
  expect_text(k, expect, sizeof expect);
  found_text(n, found, sizeof found);
  const yaml_mark_t *m = &n->start_mark;
  if (n->type != YAML_SCALAR_NODE || is_null(n) ||
      strlen(scalar_text(n)) != n->data.scalar.length) {
    report(c, m, "%s: expected %s, found %s", path, expect, found);
    return -1;
  }
  const char *t = scalar_text(n);
  int ok = 0;
  switch (k->type) {
  case KT_DOUBLE:
  case KT_INT:
  case KT_LONG:
  case KT_UINT:
    if (is_quoted(n)) break;
    ok = k->type == KT_DOUBLE ? parse_double(t, v) : parse_integer(t, v);
    if (ok < 0) {
      report(c, m, "%s: expected %s, found %s (not a finite number)", path, expect, found);
      return -1;
    }
    if (ok && !in_range(k, *v)) {
      report(c, m, "%s: expected %s, found %s (out of range)", path, expect, found);
      return -1;
    }
    break;
  case KT_BOOL:
    if (is_quoted(n)) break;
    if (!strcmp(t, "true") || !strcmp(t, "True") || !strcmp(t, "TRUE")) *v = 1, ok = 1;
    else if (!strcmp(t, "false") || !strcmp(t, "False") || !strcmp(t, "FALSE")) *v = 0, ok = 1;
    break;
  case KT_ENUM:
    for (int i = 0; k->names[i]; i++)
      if (!strcmp(t, k->names[i])) *v = i, ok = 1;
    if (!ok) {
      const char *sug = suggest_in(t, k->names);
      if (sug) {
        report(c, m, "%s: expected %s, found %s (did you mean '%s'?)", path, expect, found, sug);
        return -1;
      }
    }
    break;
  case KT_STRING:
    if (valid_name(t, k->size) && strlen(t) < ssize) {
      strcpy(s, t);
      ok = 1;
    }
    break;
  }
  if (!ok) {
    report(c, m, "%s: expected %s, found %s", path, expect, found);
    return -1;
  }
  return 0;
}

static void apply_key(ctx *c, const cfg_key *k, const yaml_node_t *n)
{
  double v = 0;
  char s[64];
  if (parse_scalar(c, k->name, k, n, &v, s, sizeof s) != 0) return;
  if (k->type == KT_STRING) put_string(c->p, k, s);
  else put_value(c->p, k, v);
}

/* ------------------------------------------------------------------------ */
/* Mappings                                                                 */
/* ------------------------------------------------------------------------ */

static yaml_node_t *node_of(ctx *c, int id)
{
  return yaml_document_get_node(c->doc, id);
}

/* Key text of a mapping pair, or NULL after reporting a non-scalar key or a
 * duplicate (the line of the first occurrence is given). */
static const char *pair_key(ctx *c, const yaml_node_t *map, const yaml_node_pair_t *pair,
                            const char *prefix)
{
  yaml_node_t *kn = node_of(c, pair->key);
  if (!kn) return NULL;
  if (kn->type != YAML_SCALAR_NODE) {
    char found[120];
    found_text(kn, found, sizeof found);
    report(c, &kn->start_mark, "%s%skeys must be plain names, found %s", prefix,
           prefix[0] ? ": " : "", found);
    return NULL;
  }
  const char *key = scalar_text(kn);
  for (const yaml_node_pair_t *q = map->data.mapping.pairs.start; q < pair; q++) {
    yaml_node_t *qk = node_of(c, q->key);
    if (qk && qk->type == YAML_SCALAR_NODE && !strcmp(scalar_text(qk), key)) {
      report(c, &kn->start_mark, "%s%s%s: duplicate key (first at line %lu)", prefix,
             prefix[0] ? "." : "", key, (unsigned long)qk->start_mark.line + 1);
      return NULL;
    }
  }
  return key;
}

/* ------------------------------------------------------------------------ */
/* Envelope                                                                 */
/* ------------------------------------------------------------------------ */

/* Distinct loads and speeds of e in order of first appearance; 1 when e is
 * exactly their load-major grid with weights 1. */
static int current_grid(const envelope_params *e, double *loads, int *nl, double *speeds, int *ns)
{
  *nl = *ns = 0;
  for (int i = 0; i < e->count; i++) {
    int fl = 0, fs = 0;
    for (int j = 0; j < *nl; j++) fl |= loads[j] == e->point[i].radial_load;
    for (int j = 0; j < *ns; j++) fs |= speeds[j] == e->point[i].speed;
    if (!fl) loads[(*nl)++] = e->point[i].radial_load;
    if (!fs) speeds[(*ns)++] = e->point[i].speed;
  }
  if (*nl * *ns != e->count || e->count == 0) return 0;
  for (int i = 0; i < *nl; i++)
    for (int j = 0; j < *ns; j++) {
      const envelope_point *pt = &e->point[i * *ns + j];
      if (pt->radial_load != loads[i] || pt->speed != speeds[j] || pt->weight != 1.0) return 0;
    }
  return 1;
}

/* A list (or one scalar) of values of k, converted to SI.  -1 on error. */
static int parse_list(ctx *c, const char *path, const cfg_key *k, const yaml_node_t *n,
                      double *vals, int *count)
{
  char ipath[MAX_KEY + 32];
  double v;
  *count = 0;
  if (n->type == YAML_SCALAR_NODE && !is_null(n)) {
    if (parse_scalar(c, path, k, n, &v, NULL, 0)) return -1;
    vals[(*count)++] = v * k->scale;
    return 0;
  }
  if (n->type != YAML_SEQUENCE_NODE || n->data.sequence.items.start == n->data.sequence.items.top) {
    char found[120], expect[200];
    found_text(n, found, sizeof found);
    expect_text(k, expect, sizeof expect);
    if (n->type == YAML_SEQUENCE_NODE) snprintf(found, sizeof found, "an empty sequence");
    report(c, &n->start_mark, "%s: expected a sequence of %s, found %s", path, expect + 2, found);
    return -1;
  }
  int bad = 0, i = 0;
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
       it++, i++) {
    yaml_node_t *item = node_of(c, *it);
    if (!item) continue;
    if (i >= GS_MAX_ENVELOPE) {
      report(c, &item->start_mark, "%s: expected at most %d values, found more", path,
             GS_MAX_ENVELOPE);
      return -1;
    }
    snprintf(ipath, sizeof ipath, "%s[%d]", path, i);
    if (parse_scalar(c, ipath, k, item, &v, NULL, 0)) bad = 1;
    else vals[(*count)++] = v * k->scale;
  }
  return bad ? -1 : 0;
}

/* Rebuild the grid from the given axis nodes (either may be NULL: taken from
 * the current envelope). */
static void apply_grid_axes(ctx *c, const yaml_node_t *load_node, const yaml_node_t *speed_node,
                            const yaml_mark_t *m)
{
  double loads[GS_MAX_ENVELOPE], speeds[GS_MAX_ENVELOPE];
  double cl[GS_MAX_ENVELOPE], cs[GS_MAX_ENVELOPE];
  int nl = 0, ns = 0, cnl = 0, cns = 0, bad = 0;
  if (load_node &&
      parse_list(c, "envelope.grid.radial_load_N", &env_load_key, load_node, loads, &nl))
    bad = 1;
  if (speed_node &&
      parse_list(c, "envelope.grid.speed_rpm", &env_speed_key, speed_node, speeds, &ns))
    bad = 1;
  if (bad) return;
  if (!load_node || !speed_node) {
    if (!current_grid(&c->p->envelope, cl, &cnl, cs, &cns)) {
      report(c, m, "envelope.grid: expected both radial_load_N and speed_rpm, found only %s "
                   "(the current envelope is a list of points, not a grid)",
             load_node ? "radial_load_N" : "speed_rpm");
      return;
    }
    if (!load_node) memcpy(loads, cl, sizeof(double) * (size_t)(nl = cnl));
    if (!speed_node) memcpy(speeds, cs, sizeof(double) * (size_t)(ns = cns));
  }
  if (nl * ns > GS_MAX_ENVELOPE) {
    report(c, m, "envelope.grid: expected at most %d points, found %d loads x %d speeds = %d",
           GS_MAX_ENVELOPE, nl, ns, nl * ns);
    return;
  }
  build_grid(&c->p->envelope, loads, nl, speeds, ns);
}

static void apply_grid(ctx *c, const yaml_node_t *n)
{
  if (n->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    report(c, &n->start_mark,
           "envelope.grid: expected a mapping {radial_load_N: [..], speed_rpm: [..]}, found %s",
           found);
    return;
  }
  const yaml_node_t *ln = NULL, *sn = NULL;
  int bad = 0;
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, n, pr, "envelope.grid");
    if (!key) {
      bad = 1;
      continue;
    }
    yaml_node_t *v = node_of(c, pr->value);
    if (!strcmp(key, "radial_load_N")) ln = v;
    else if (!strcmp(key, "speed_rpm")) sn = v;
    else {
      char full[MAX_KEY + 32];
      snprintf(full, sizeof full, "envelope.grid.%.*s", MAX_KEY, key);
      report_unknown_key(c, &node_of(c, pr->key)->start_mark, full);
      bad = 1;
    }
  }
  if (bad) return;
  if (!ln && !sn) {
    report(c, &n->start_mark, "envelope.grid: expected radial_load_N and speed_rpm, found neither");
    return;
  }
  apply_grid_axes(c, ln, sn, &n->start_mark);
}

static void apply_points(ctx *c, const yaml_node_t *n)
{
  if (n->type != YAML_SEQUENCE_NODE || n->data.sequence.items.start == n->data.sequence.items.top) {
    char found[120];
    found_text(n, found, sizeof found);
    if (n->type == YAML_SEQUENCE_NODE) snprintf(found, sizeof found, "an empty sequence");
    report(c, &n->start_mark,
           "envelope.points: expected a sequence of {radial_load_N, speed_rpm, weight}, found %s",
           found);
    return;
  }
  envelope_params e;
  memset(&e, 0, sizeof e);
  int bad = 0;
  char path[MAX_KEY + 64];
  for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
    if (c->nerr > MAX_ERRORS) break;
    yaml_node_t *item = node_of(c, *it);
    if (!item) continue;
    int i = e.count;
    if (i >= GS_MAX_ENVELOPE) {
      report(c, &item->start_mark, "envelope.points: expected at most %d points, found more",
             GS_MAX_ENVELOPE);
      return;
    }
    snprintf(path, sizeof path, "envelope.points[%d]", i);
    if (item->type != YAML_MAPPING_NODE) {
      char found[120];
      found_text(item, found, sizeof found);
      report(c, &item->start_mark,
             "%s: expected a mapping {radial_load_N, speed_rpm, weight}, found %s", path, found);
      bad = 1;
      e.count++;
      continue;
    }
    envelope_point pt = {0, 0, 1.0};
    int have_load = 0, have_speed = 0;
    for (yaml_node_pair_t *pr = item->data.mapping.pairs.start; pr < item->data.mapping.pairs.top;
         pr++) {
      if (c->nerr > MAX_ERRORS) break;
      const char *key = pair_key(c, item, pr, path);
      if (!key) {
        bad = 1;
        continue;
      }
      yaml_node_t *vn = node_of(c, pr->value);
      const cfg_key *k = !strcmp(key, "radial_load_N") ? &env_load_key
                         : !strcmp(key, "speed_rpm")   ? &env_speed_key
                         : !strcmp(key, "weight")      ? &env_weight_key
                                                       : NULL;
      char kpath[2 * MAX_KEY + 160];
      snprintf(kpath, sizeof kpath, "%s.%.*s", path, MAX_KEY, key);
      if (!k) {
        static const char *const names[] = {"radial_load_N", "speed_rpm", "weight", NULL};
        const char *s = suggest_in(key, names);
        if (s) report(c, &node_of(c, pr->key)->start_mark, "unknown key '%s', did you mean '%s'?",
                      kpath, s);
        else report(c, &node_of(c, pr->key)->start_mark,
                    "unknown key '%s' (a point has radial_load_N, speed_rpm, weight)", kpath);
        bad = 1;
        continue;
      }
      double v;
      if (k == &env_load_key) have_load = 1;
      if (k == &env_speed_key) have_speed = 1;
      if (parse_scalar(c, kpath, k, vn, &v, NULL, 0)) {
        bad = 1;
        continue;
      }
      if (k == &env_load_key) pt.radial_load = v * k->scale;
      else if (k == &env_speed_key) pt.speed = v * k->scale;
      else pt.weight = v * k->scale;
    }
    if (!have_load || !have_speed) {
      report(c, &item->start_mark, "%s: expected radial_load_N and speed_rpm, found no %s", path,
             !have_load ? "radial_load_N" : "speed_rpm");
      bad = 1;
    }
    e.point[e.count++] = pt;
  }
  if (!bad) c->p->envelope = e;
}

static void apply_envelope(ctx *c, const yaml_node_t *n)
{
  if (is_null(n)) return;
  if (n->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    report(c, &n->start_mark, "envelope: expected a mapping with points or grid, found %s", found);
    return;
  }
  const yaml_node_t *pts = NULL, *grid = NULL;
  const yaml_node_t *grid_key = NULL;
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, n, pr, "envelope");
    if (!key) continue;
    if (!strcmp(key, "points")) pts = node_of(c, pr->value);
    else if (!strcmp(key, "grid")) grid = node_of(c, pr->value), grid_key = node_of(c, pr->key);
    else {
      char full[MAX_KEY + 16];
      snprintf(full, sizeof full, "envelope.%.*s", MAX_KEY, key);
      report_unknown_key(c, &node_of(c, pr->key)->start_mark, full);
    }
  }
  if (pts && grid) {
    report(c, &grid_key->start_mark, "envelope: expected points or grid, found both");
    return;
  }
  if (pts) apply_points(c, pts);
  if (grid) apply_grid(c, grid);
}

/* ------------------------------------------------------------------------ */
/* Documents                                                                */
/* ------------------------------------------------------------------------ */

static int section_index(const char *s)
{
  for (int i = 0; sections[i]; i++)
    if (!strcmp(sections[i], s)) return i;
  return -1;
}

static void apply_section(ctx *c, const char *sec, const yaml_node_t *n)
{
  if (!strcmp(sec, "envelope")) {
    apply_envelope(c, n);
    return;
  }
  if (is_null(n)) return; /* a section whose keys are all commented out */
  if (n->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(n, found, sizeof found);
    report(c, &n->start_mark, "%s: expected a mapping of keys, found %s", sec, found);
    return;
  }
  for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *key = pair_key(c, n, pr, sec);
    if (!key) continue;
    char full[2 * MAX_KEY + 2];
    snprintf(full, sizeof full, "%s.%.*s", sec, MAX_KEY, key);
    const cfg_key *k = find_key(full);
    if (!k) {
      report_unknown_key(c, &node_of(c, pr->key)->start_mark, full);
      continue;
    }
    apply_key(c, k, node_of(c, pr->value));
  }
}

static void apply_root(ctx *c, const yaml_node_t *root)
{
  for (yaml_node_pair_t *pr = root->data.mapping.pairs.start; pr < root->data.mapping.pairs.top;
       pr++) {
    if (c->nerr > MAX_ERRORS) break;
    const char *sec = pair_key(c, root, pr, "");
    if (!sec) continue;
    yaml_node_t *kn = node_of(c, pr->key);
    if (section_index(sec) < 0) {
      char t[64];
      sanitize(sec, t, sizeof t);
      const char *s = suggest_in(sec, sections);
      const char *dot = strchr(sec, '.');
      if (!s && dot && find_key(sec)) {
        report(c, &kn->start_mark,
               "unknown section '%s': write the key inside its section, '%.*s:' then '%s:'", t,
               (int)(dot - sec), sec, dot + 1);
        continue;
      }
      if (!s && dot) s = suggest_key(sec);
      if (s)
        report(c, &kn->start_mark, "unknown section '%s', did you mean '%s'?", t, s);
      else
        report(c, &kn->start_mark,
               "unknown section '%s', expected one of bearing, cage, lube, ges, ring, operating, "
               "model, solver, steady, envelope, design",
               t);
      continue;
    }
    apply_section(c, sec, node_of(c, pr->value));
  }
}

/* Line and column (0-based) of a byte offset, for reader errors. */
static yaml_mark_t mark_of_offset(const char *buf, size_t len, size_t off)
{
  yaml_mark_t m = {off, 0, 0};
  for (size_t i = 0; i < off && i < len; i++) {
    if (buf[i] == '\n') m.line++, m.column = 0;
    else m.column++;
  }
  return m;
}

static void report_parser_error(ctx *c, const yaml_parser_t *ps, const char *buf, size_t len,
                                const char *what)
{
  yaml_mark_t m = ps->problem_mark;
  if (ps->error == YAML_READER_ERROR) m = mark_of_offset(buf, len, ps->problem_offset);
  const char *problem = ps->problem ? ps->problem : "unknown problem";
  if (ps->error == YAML_MEMORY_ERROR) {
    gs_error_add(c->err, GS_ENOMEM, "%s: out of memory while parsing", c->file ? c->file : c->origin);
    c->nerr++;
    return;
  }
  if (ps->context)
    report(c, &m, "%ssyntax error: %s %s (line %lu)", what, problem, ps->context,
           (unsigned long)ps->context_mark.line + 1);
  else
    report(c, &m, "%ssyntax error: %s", what, problem);
}

/* Parse buf and apply it over c->p. */
static void load_text(ctx *c, const char *buf, size_t len)
{
  yaml_parser_t ps;
  yaml_document_t doc, extra;
  int have_doc = 0;
  /* depth and size caps before libyaml, whose time grows with depth^2 */
  {
    char why[200];
    unsigned long line, col;
    if (yaml_check_limits(buf, len, why, sizeof why, &line, &col) != 0) {
      yaml_mark_t m = {0, line, col};
      report(c, &m, "%s", why);
      return;
    }
  }
  if (!yaml_parser_initialize(&ps)) {
    gs_error_add(c->err, GS_ENOMEM, "%s: out of memory", c->file);
    c->nerr++;
    return;
  }
  yaml_parser_set_input_string(&ps, (const unsigned char *)buf, len);
  if (!yaml_parser_load(&ps, &doc)) {
    report_parser_error(c, &ps, buf, len, "");
    goto cleanup;
  }
  have_doc = 1;
  c->doc = &doc;
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root || is_null(root)) {
    yaml_mark_t m = {0, 0, 0};
    report(c, &m, "empty config, expected a mapping of sections");
    goto cleanup;
  }
  if (root->type != YAML_MAPPING_NODE) {
    char found[120];
    found_text(root, found, sizeof found);
    report(c, &root->start_mark, "expected a mapping of sections, found %s", found);
    goto cleanup;
  }
  apply_root(c, root);
  /* a second document is refused, not silently ignored */
  if (!yaml_parser_load(&ps, &extra)) {
    report_parser_error(c, &ps, buf, len, "");
  } else {
    yaml_node_t *r2 = yaml_document_get_root_node(&extra);
    if (r2) report(c, &r2->start_mark, "expected one YAML document, found a second one");
    yaml_document_delete(&extra);
  }
cleanup:
  if (have_doc) yaml_document_delete(&doc);
  c->doc = NULL;
  yaml_parser_delete(&ps);
}

/* ------------------------------------------------------------------------ */
/* --set                                                                    */
/* ------------------------------------------------------------------------ */

static void set_one(ctx *c, const char *assignment, const char *origin)
{
  snprintf(c->origin, sizeof c->origin, "%s %s", origin ? origin : "--set",
           assignment ? assignment : "(null)");
  const char *saved_file = c->file;
  c->file = NULL;
  yaml_parser_t ps;
  yaml_document_t doc;
  int have_parser = 0, have_doc = 0;
  const char *eq = assignment ? strchr(assignment, '=') : NULL;
  if (!eq) {
    report(c, NULL, "expected KEY=VALUE");
    goto cleanup;
  }
  const char *kb = assignment, *ke = eq;
  while (kb < ke && (*kb == ' ' || *kb == '\t')) kb++;
  while (ke > kb && (ke[-1] == ' ' || ke[-1] == '\t')) ke--;
  if (ke == kb || (size_t)(ke - kb) >= MAX_KEY) {
    report(c, NULL, "expected KEY=VALUE with a key of 1 to %d characters", MAX_KEY - 1);
    goto cleanup;
  }
  char key[MAX_KEY];
  memcpy(key, kb, (size_t)(ke - kb));
  key[ke - kb] = '\0';
  const cfg_key *k = find_key(key);
  int env = -1;
  for (int i = 0; envelope_keys[i]; i++)
    if (!strcmp(key, envelope_keys[i])) env = i;
  if (!k && env < 0) {
    report_unknown_key(c, NULL, key);
    goto cleanup;
  }
  const char *val = eq + 1;
  {
    char why[200];
    unsigned long line, col;
    if (yaml_check_limits(val, strlen(val), why, sizeof why, &line, &col) != 0) {
      report(c, NULL, "value: %s", why);
      goto cleanup;
    }
  }
  if (!yaml_parser_initialize(&ps)) {
    gs_error_add(c->err, GS_ENOMEM, "%s: out of memory", c->origin);
    c->nerr++;
    goto cleanup;
  }
  have_parser = 1;
  yaml_parser_set_input_string(&ps, (const unsigned char *)val, strlen(val));
  if (!yaml_parser_load(&ps, &doc)) {
    report_parser_error(c, &ps, val, strlen(val), "value: ");
    goto cleanup;
  }
  have_doc = 1;
  c->doc = &doc;
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (!root) {
    char expect[200];
    if (k) expect_text(k, expect, sizeof expect);
    else snprintf(expect, sizeof expect, "a value");
    report(c, NULL, "%s: expected %s, found nothing", key, expect);
    goto cleanup;
  }
  if (k) apply_key(c, k, root);
  else if (env == 0) apply_points(c, root);
  else if (env == 1) apply_grid(c, root);
  else if (env == 2) apply_grid_axes(c, root, NULL, NULL);
  else apply_grid_axes(c, NULL, root, NULL);
cleanup:
  if (have_doc) yaml_document_delete(&doc);
  if (have_parser) yaml_parser_delete(&ps);
  c->doc = NULL;
  c->file = saved_file;
}

gs_status cfg_set(gs_params *p, const char *assignment, const char *origin, gs_error *err)
{
  gs_error_clear(err);
  ctx c = {.p = p, .err = err};
  set_one(&c, assignment, origin);
  return c.nerr ? (err ? err->code : GS_EINPUT) : GS_OK;
}

/* ------------------------------------------------------------------------ */
/* Consistency                                                              */
/* ------------------------------------------------------------------------ */

#define CHK(c, cond, ...)          \
  do {                             \
    if (!(cond)) report(c, NULL, __VA_ARGS__); \
  } while (0)

static void check_all(ctx *c, const gs_params *p)
{
  /* every value inside its schema range (values set by code, not by YAML) */
  for (size_t i = 0; i < NKEYS; i++) {
    const cfg_key *k = &schema[i];
    if (k->type == KT_STRING) {
      const char *s = (const char *)p + k->offset;
      if (memchr(s, '\0', k->size) == NULL || !valid_name(s, k->size))
        report(c, NULL, "%s: expected a name of letters, digits or '_', found an invalid one",
               k->name);
      continue;
    }
    double v = get_cfg(p, k);
    int ok;
    if (k->type == KT_ENUM) {
      int n = 0;
      while (k->names[n]) n++;
      ok = v >= 0 && v < n;
    } else {
      ok = in_range(k, v);
    }
    if (!ok) {
      char expect[200];
      expect_text(k, expect, sizeof expect);
      report(c, NULL, "%s: expected %s, found %.15g", k->name, expect, v);
    }
  }

  const bearing_params *b = &p->bearing;
  const ges_params *g = &p->ges;
  const double mm = 1e3;
  int Z = b->roller_count;
  double D = b->roller_diameter, dm = b->pitch_diameter, Pd = b->clearance;

  /* rollers fit on the pitch circle with room for the cage bars: the chord
   * between neighbouring roller centres d_m sin(pi/Z) must exceed D by the
   * pocket clearance plus a bar of at least 0.1 D */
  if (Z >= 3) {
    double gap = dm * sin(CFG_PI / Z) - D;
    double need = p->cage.pocket_clearance + 0.1 * D;
    CHK(c, gap >= need,
        "bearing.roller_count, bearing.roller_diameter_mm, bearing.pitch_diameter_mm, "
        "cage.pocket_clearance_mm: %d rollers of %.6g mm do not fit on the %.6g mm pitch circle "
        "(gap between neighbours d_m sin(pi/Z) - D = %.4g mm, the cage bars need "
        "C_p + 0.1 D = %.4g mm)",
        Z, D * mm, dm * mm, gap * mm, need * mm);
  }
  /* model_create (src/physics/model.c) needs d_m > D and P_d > -D */
  CHK(c, dm > D,
      "bearing.pitch_diameter_mm, bearing.roller_diameter_mm: pitch diameter %.6g mm is not "
      "above the roller diameter %.6g mm",
      dm * mm, D * mm);
  CHK(c, Pd > -D,
      "bearing.diametral_clearance_um, bearing.roller_diameter_mm: preload %.6g um is not "
      "below the roller diameter",
      -Pd * 1e6);
  double Rir = (dm - D) / 2 - Pd / 4, Ror = (dm + D) / 2 + Pd / 4;
  if (Rir <= 0)
    report(c, NULL,
           "bearing.pitch_diameter_mm, bearing.roller_diameter_mm, "
           "bearing.diametral_clearance_um: inner raceway radius R_ir = (d_m - D)/2 - P_d/4 = "
           "%.6g mm is not positive",
           Rir * mm);
  else
    CHK(c, Rir > b->bore / 2,
        "bearing.pitch_diameter_mm, bearing.roller_diameter_mm, bearing.bore_mm: inner raceway "
        "radius R_ir = %.6g mm is not outside the bore radius %.6g mm",
        Rir * mm, b->bore / 2 * mm);
  CHK(c, Ror < b->outside_diameter / 2,
      "bearing.pitch_diameter_mm, bearing.roller_diameter_mm, bearing.outside_diameter_mm: outer "
      "raceway radius R_or = (d_m + D)/2 + P_d/4 = %.6g mm is not inside the outside radius %.6g mm",
      Ror * mm, b->outside_diameter / 2 * mm);
  CHK(c, b->bore < b->outside_diameter,
      "bearing.bore_mm, bearing.outside_diameter_mm: bore %.6g mm is not below the outside "
      "diameter %.6g mm",
      b->bore * mm, b->outside_diameter * mm);
  CHK(c, b->roller_length <= b->width,
      "bearing.roller_effective_length_mm, bearing.width_mm: roller length %.6g mm exceeds the "
      "ring width %.6g mm",
      b->roller_length * mm, b->width * mm);
  CHK(c, b->crown_drop <= 0.01 * D,
      "bearing.crown_drop_um, bearing.roller_diameter_mm: crown drop %.6g um exceeds D/100 = "
      "%.6g um",
      b->crown_drop * 1e6, 0.01 * D * 1e6);
  CHK(c, b->crown_flat_length <= b->roller_length,
      "bearing.crown_flat_length_mm, bearing.roller_effective_length_mm: flat length %.6g mm "
      "exceeds the roller length %.6g mm",
      b->crown_flat_length * mm, b->roller_length * mm);

  /* cage on the outer-ring lands: between the pitch circle and the outer
   * raceway, clearances smaller than what they separate */
  CHK(c, p->cage.land_diameter > dm && p->cage.land_diameter < 2 * Ror,
      "cage.land_diameter_mm, bearing.pitch_diameter_mm: land diameter %.6g mm is not between "
      "d_m = %.6g mm and the outer raceway diameter %.6g mm",
      p->cage.land_diameter * mm, dm * mm, 2 * Ror * mm);
  CHK(c, p->cage.pocket_clearance < D,
      "cage.pocket_clearance_mm, bearing.roller_diameter_mm: pocket clearance %.6g mm is not "
      "below D = %.6g mm",
      p->cage.pocket_clearance * mm, D * mm);
  CHK(c, p->cage.land_width <= b->width,
      "cage.land_width_mm, bearing.width_mm: land width %.6g mm exceeds the ring width %.6g mm",
      p->cage.land_width * mm, b->width * mm);

  /* GES (MODEL.md section 9): beams inside the body, positive span */
  double R = g->bore / 2 + g->sleeve_thickness + g->groove_gap + g->beam_thickness / 2;
  double reach = R + g->beam_thickness / 2 + g->groove_gap;
  double limit = g->outside_diameter / 2 - p->design.min_wall;
  CHK(c, reach <= limit,
      "ges.bore_mm, ges.sleeve_thickness_mm, ges.beam_thickness_mm, ges.groove_gap_mm, "
      "ges.outside_diameter_mm, design.min_wall_mm: the outer groove reaches R + H/2 + H' = "
      "%.6g mm, beyond D_o/2 - min_wall = %.6g mm",
      reach * mm, limit * mm);
  if (g->arc_count > 0) {
    double span = 2 * CFG_PI / g->arc_count - g->transition_angle;
    CHK(c, span > 0,
        "ges.arc_count, ges.transition_angle_deg: beam span 2 pi/n - alpha = %.6g deg is not "
        "positive",
        span / DEG);
  }

  /* steady state and band */
  const steady_params *s = &p->steady;
  /* sim_run (src/solve/sim.c, check_params) needs max_revolutions >=
   * measure_revolutions + 1: the cap covers a settling revolution and the
   * measurement window */
  CHK(c, s->max_revolutions >= s->measure_revolutions + 1.0,
      "steady.measure_revolutions, steady.max_revolutions: the cap (%.6g revolutions) must "
      "hold the measurement window (%.6g) plus one settling revolution "
      "(max_revolutions >= measure_revolutions + 1)",
      s->max_revolutions, s->measure_revolutions);
  /* sim_run (alloc_buffers) needs >= 8 samples per nominal cage revolution
   * and >= 16 in the measurement window at every speed it is run at: the
   * operating point and each envelope point.  Nominal cage speed as
   * sim_nominal_cage_speed: omega_c = omega_i (1 - D/d_m) / 2. */
  if (dm > D && D > 0) {
    const envelope_params *ev = &p->envelope;
    int ne = ev->count >= 0 && ev->count <= GS_MAX_ENVELOPE ? ev->count : 0;
    for (int i = -1; i < ne; i++) {
      double w = i < 0 ? p->operating.speed : ev->point[i].speed;
      if (!(w > 0) || !isfinite(w)) continue; /* refused by its range check */
      double Tc = 2 * CFG_PI / (0.5 * w * (1 - D / dm));
      double per_rev = ceil(Tc * s->sample_rate);
      double in_window = floor(s->measure_revolutions * Tc * s->sample_rate);
      char where[64];
      if (i < 0) snprintf(where, sizeof where, "operating.speed_rpm");
      else snprintf(where, sizeof where, "envelope.points[%d].speed_rpm", i);
      if (per_rev < 8 || in_window < 16) {
        report(c, NULL,
               "steady.sample_rate_Hz, steady.measure_revolutions, %s: %.6g Hz at %.6g rpm gives "
               "%.0f samples per cage revolution and %.0f in the measurement window (the "
               "simulation needs >= 8 and >= 16)",
               where, s->sample_rate, w / RPM, per_rev, in_window);
        break;
      }
    }
  }
  if (s->band_low > 0 && s->band_high > 0)
    CHK(c, s->band_low < s->band_high,
        "steady.band_low_Hz, steady.band_high_Hz: band %.6g..%.6g Hz is empty", s->band_low,
        s->band_high);
  CHK(c, s->band_high <= s->sample_rate / 2,
      "steady.band_high_Hz, steady.sample_rate_Hz: band edge %.6g Hz above the Nyquist "
      "frequency %.6g Hz",
      s->band_high, s->sample_rate / 2);
  CHK(c, s->band_low <= s->sample_rate / 2,
      "steady.band_low_Hz, steady.sample_rate_Hz: band edge %.6g Hz above the Nyquist "
      "frequency %.6g Hz",
      s->band_low, s->sample_rate / 2);

  /* traction curve continuous at s = 0 (MODEL.md section 5) */
  CHK(c, fabs(p->lube.traction_A + p->lube.traction_D) <= 1e-9,
      "lube.traction_A, lube.traction_D: A + D = %.6g, expected 0 so that mu(0) = 0",
      p->lube.traction_A + p->lube.traction_D);

  /* design bounds */
  const design_params *d = &p->design;
  CHK(c, d->n_min <= d->n_max, "design.n_min, design.n_max: n_min %d exceeds n_max %d", d->n_min,
      d->n_max);
  CHK(c, d->H_min <= d->H_max, "design.H_min_mm, design.H_max_mm: H_min %.6g mm exceeds H_max %.6g mm",
      d->H_min * mm, d->H_max * mm);
  CHK(c, d->Hp_min <= d->Hp_max,
      "design.Hp_min_mm, design.Hp_max_mm: Hp_min %.6g mm exceeds Hp_max %.6g mm", d->Hp_min * mm,
      d->Hp_max * mm);
  CHK(c, d->alpha_min <= d->alpha_max,
      "design.alpha_min_deg, design.alpha_max_deg: alpha_min %.6g deg exceeds alpha_max %.6g deg",
      d->alpha_min / DEG, d->alpha_max / DEG);
  if (d->k_max > 0)
    CHK(c, d->k_min <= d->k_max,
        "design.k_min_N_per_m, design.k_max_N_per_m: k_min %.6g N/m exceeds k_max %.6g N/m",
        d->k_min, d->k_max);

  /* envelope */
  const envelope_params *e = &p->envelope;
  if (e->count < 1 || e->count > GS_MAX_ENVELOPE) {
    report(c, NULL, "envelope: expected 1 to %d points, found %d", GS_MAX_ENVELOPE, e->count);
  } else {
    double wsum = 0;
    for (int i = 0; i < e->count; i++) {
      const envelope_point *pt = &e->point[i];
      double rpm = to_config_units(pt->speed, env_speed_key.scale);
      if (!in_range(&env_load_key, pt->radial_load) || !in_range(&env_speed_key, rpm) ||
          !in_range(&env_weight_key, pt->weight))
        report(c, NULL,
               "envelope.points[%d]: expected load in [0, 1e7] N, speed in (0, 1e6] rpm, weight "
               "in [0, 1e6], found %.6g N, %.6g rpm, %.6g",
               i, pt->radial_load, rpm, pt->weight);
      else
        wsum += pt->weight;
    }
    CHK(c, wsum > 0, "envelope: expected a positive total weight, found %.6g", wsum);
  }
}

gs_status cfg_check(const gs_params *p, gs_error *err)
{
  gs_error_clear(err);
  ctx c = {.err = err};
  check_all(&c, p);
  return c.nerr ? GS_EINPUT : GS_OK;
}

/* ------------------------------------------------------------------------ */
/* Loading                                                                  */
/* ------------------------------------------------------------------------ */

gs_status cfg_load_buffer(const char *name, const char *buf, size_t len,
                          const char *const *sets, int nsets, gs_params *p, gs_error *err)
{
  gs_error_clear(err);
  cfg_defaults(p);
  ctx c = {.p = p, .err = err, .file = name ? name : "(buffer)"};
  load_text(&c, buf ? buf : "", buf ? len : 0);
  for (int i = 0; i < nsets; i++) set_one(&c, sets[i], "--set");
  if (c.nerr == 0) check_all(&c, p);
  if (c.nerr == 0) return GS_OK;
  return err ? err->code : GS_EINPUT;
}

gs_status cfg_load(const char *path, const char *const *sets, int nsets, gs_params *p,
                   gs_error *err)
{
  gs_error_clear(err);
  gs_status st = GS_OK;
  char *buf = NULL;
  size_t len = 0, cap = 0;
  FILE *f = NULL;
  /* Only a regular file is a config: a FIFO, a terminal or a device would
   * block fopen or fread (or never end).  Open without blocking (a FIFO
   * with no writer would block in open(2) otherwise), fstat the very file
   * opened (no race with a rename), then read it normally. */
  int fd = path ? open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY) : -1;
  if (fd < 0) {
    st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path ? path : "(null)",
                      path ? strerror(errno) : "no file name");
    goto cleanup;
  }
  struct stat sb;
  if (fstat(fd, &sb) != 0) {
    st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(errno));
    close(fd);
    goto cleanup;
  }
  if (S_ISDIR(sb.st_mode) || !S_ISREG(sb.st_mode)) {
    if (S_ISDIR(sb.st_mode))
      st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(EISDIR));
    else
      st = gs_error_set(err, GS_EINPUT, "%s: not a regular file (%s)", path,
                        S_ISFIFO(sb.st_mode)   ? "a named pipe"
                        : S_ISCHR(sb.st_mode)  ? "a character device"
                        : S_ISBLK(sb.st_mode)  ? "a block device"
                        : S_ISSOCK(sb.st_mode) ? "a socket"
                                               : "an unknown kind");
    close(fd);
    goto cleanup;
  }
  {
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0) (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  }
  f = fdopen(fd, "rb");
  if (!f) {
    st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(errno));
    close(fd);
    goto cleanup;
  }
  for (;;) {
    if (len + 4096 + 1 > cap) {
      size_t ncap = cap ? 2 * cap : 65536;
      char *nb = gs_realloc(buf, ncap);
      if (!nb) {
        st = gs_error_set(err, GS_ENOMEM, "%s: out of memory reading the config", path);
        goto cleanup;
      }
      buf = nb;
      cap = ncap;
    }
    size_t got = fread(buf + len, 1, cap - len - 1, f);
    len += got;
    if (got == 0) break;
    if (len > MAX_FILE_BYTES) {
      st = gs_error_set(err, GS_EINPUT, "%s: cannot read: larger than %u MiB", path,
                        MAX_FILE_BYTES >> 20);
      goto cleanup;
    }
  }
  if (ferror(f)) {
    st = gs_error_set(err, GS_EINPUT, "%s: cannot read: %s", path, strerror(errno));
    goto cleanup;
  }
  buf[len] = '\0';
  st = cfg_load_buffer(path, buf, len, sets, nsets, p, err);
cleanup:
  if (f) fclose(f);
  gs_free(buf);
  return st;
}

/* ------------------------------------------------------------------------ */
/* Queries                                                                  */
/* ------------------------------------------------------------------------ */

gs_status cfg_get(const gs_params *p, const char *key, double *value, gs_error *err)
{
  gs_error_clear(err);
  const cfg_key *k = key ? find_key(key) : NULL;
  if (!k) {
    const char *s = key ? suggest_key(key) : NULL;
    if (s) return gs_error_set(err, GS_EINPUT, "unknown key '%s', did you mean '%s'?", key, s);
    return gs_error_set(err, GS_EINPUT, "unknown or non-scalar key '%s'", key ? key : "(null)");
  }
  if (k->type == KT_STRING)
    return gs_error_set(err, GS_EINPUT, "%s: is a name, not a number", key);
  *value = get_cfg(p, k);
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
  for (size_t i = 0; i < NKEYS; i++) {
    const cfg_key *k = &schema[i];
    json_t *sec = section_object(root, k->name);
    if (!sec) goto fail;
    json_t *v;
    double x = get_cfg(p, k);
    switch (k->type) {
    case KT_DOUBLE: v = json_real(x); break;
    case KT_BOOL: v = json_boolean(x != 0); break;
    case KT_ENUM: {
      int n = 0;
      while (k->names[n]) n++;
      v = (x >= 0 && x < n) ? json_string(k->names[(int)x]) : json_integer((json_int_t)x);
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
                            to_config_units(pt->speed, env_speed_key.scale), "weight", pt->weight);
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

unsigned long long cfg_model_hash(const gs_params *p)
{
  unsigned long long h = 14695981039346656037ULL;
  for (size_t i = 0; i < NKEYS; i++) {
    const cfg_key *k = &schema[i];
    if (k->flags & NOHASH) continue;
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
  return h;
}
