/*
 * fe_ges.h - the finite-element reference of the outer ring on the groove
 * elastic support (shared/MODEL.md section 18; docs/model.md
 * "Finite-element reference").  Module prefix fe_ges_.
 *
 * Geometry (end view, plane stress).  Going outward: the outer ring from
 * the outer raceway R_or to the GES bore D_i/2, the sleeve to D_i/2 + t_s
 * (when t_s > 0), the inner groove band (radial gap H'), the beam band
 * (thickness H, centre line R), the outer groove band (H'), the body to
 * D_o/2, whose outer surface is fixed.  Around the circumference, sector p
 * (p = 0..n-1, eps_p = ges.first_azimuth + 2 pi p/n, the beam convention of
 * physics/ges.h) holds:
 *
 *   [eps_p, eps_p + phi]          beam p's free span: both grooves open;
 *   [.., + w_A/R]                 post A (body side, end A of beam p): the
 *                                 outer groove band solid, the inner open;
 *   [.., + slot/R]                the slot: all three bands open;
 *   [.., eps_p + 2 pi/n]          post B (sleeve side, end B of beam p+1):
 *                                 the inner groove band solid, the outer open,
 *
 * with w_A, w_B and the slot width of physics/geometry.h (the slot and the
 * posts as sectors of the angular width they have at R).  Each beam thus
 * hangs between a post H' tall standing on the body and one hanging from
 * the sleeve; the transition zones are not rigid.  The outer ring takes
 * the bearing's material and width, the sleeve and the GES the GES's.
 *
 * Mesh level m (1: the product's mesh; 2: the convergence check, every
 * division doubled): ring 5m and body 5m element rows, shrinking
 * geometrically towards the grooves; each groove band 4m, shrinking
 * towards both faces; sleeve m, beam m; per sector max(4, ceil(phi R /
 * (2 H))) m elements along the span and 3m across each post and the slot,
 * shrinking towards their ends (fe.h FE_GRADE_*: small elements at the
 * re-entrant corners, whose singular stresses set the convergence).
 *
 * What it leaves out: it is linear (no travel stop, no contact between
 * the grooves' faces), two-dimensional (the width is a plane-stress
 * thickness: no axial variation, no ribs) and the rollers' loads enter as
 * Hertzian pressures on the raceway (half-width from the line contact),
 * without friction.  Raceway displacements are taken on the centre line
 * of the ring section (R_or to D_i/2 + t_s), where the thin-ring forms
 * take theirs: the Hertzian indentation belongs to the contact law.
 */
#ifndef GS_FE_GES_H
#define GS_FE_GES_H

#include "base/err.h"
#include "fe/fe.h"
#include "physics/params.h"

typedef struct fe_ges_layout {
  int n;                      /* beams                                      */
  double eps1, sector, phi;   /* first end B, 2 pi / n, free span, rad      */
  double a_A, a_S, a_B;       /* post A, slot, post B angles, rad           */
  double R, w_A, w_B, slot;   /* beam radius, post widths, slot width, m    */
  double H;                   /* beam thickness, m                          */
  double r[7];                /* raceway, ring outside, sleeve outside,
                                 inner groove top, beam top, outer groove
                                 top, body outside, m                       */
  int has_sleeve;
  double r_mid;               /* centre line of the ring section, m         */
  fe_material mat[FE_REGION_COUNT];
} fe_ges_layout;

/* The layout of p's outer ring and GES.  GS_EINPUT when a post has no
 * width (the slot does not fit: the post constraint), the span is not
 * positive, or the layers do not nest. */
gs_status fe_ges_layout_init(const gs_params *p, fe_ges_layout *L, gs_error *err);

typedef enum fe_ges_part {
  FE_GES_WHOLE = 0,  /* the ring, the sleeve and the GES, body fixed       */
  FE_GES_ONE_BEAM,   /* beam 0 with its two posts: post B's foot moved as
                        a rigid ring would, post A's head fixed            */
  FE_GES_BEAM_STRIP  /* beam 0's free span alone, end B's face moved,
                        end A's face fixed (the analytic beam's model)     */
} fe_ges_part;

gs_status fe_ges_mesh(const fe_ges_layout *L, fe_ges_part part, int level, fe_mesh *m,
                      gs_error *err);

/* One beam's translation stiffness at end B in B's radial / tangential
 * frame (e_r(eps_1), e_t(eps_1)), N/m, K[i][j] = the force along i for a
 * unit displacement along j (part FE_GES_ONE_BEAM or FE_GES_BEAM_STRIP). */
gs_status fe_ges_beam_stiffness(const fe_ges_layout *L, fe_ges_part part, int level,
                                double K[2][2], gs_error *err);

/* Roller loads on the outer raceway: roller j at azimuth theta[j] pushes
 * the ring outward with q[j] (N, <= 0: no contact). */
typedef struct fe_ges_loads {
  int count;
  double theta[GS_MAX_ROLLERS]; /* rad                                    */
  double q[GS_MAX_ROLLERS];     /* N                                      */
  double roller_radius;         /* D/2, for the Hertzian half-width, m    */
  double roller_length;         /* effective length l, m                  */
} fe_ges_loads;

typedef enum fe_ges_mode_kind {
  FE_MODE_TRANSLATION = 0, /* k = 1: the ring translating on the posts   */
  FE_MODE_FLEXURE,         /* k >= 2: the ring bending                    */
  FE_MODE_ROTATION,        /* k = 0: the ring turning about the axis      */
  FE_MODE_BREATHING,       /* k = 0: uniform radial                       */
  FE_MODE_BEAM_LOCAL,      /* the beams move, the ring hardly (ring share
                              of the kinetic energy below 25 %)           */
  FE_MODE_KIND_COUNT
} fe_ges_mode_kind;

/* JSON / text name of a kind: "translation", "flexure", "rotation",
 * "breathing", "beam_local". */
const char *fe_ges_mode_kind_name(int kind);

#define FE_GES_MAX_MODES 96
#define FE_GES_KMAX 8

typedef struct fe_ges_mode {
  double frequency_Hz;
  int k;              /* dominant wave number of the raceway displacement */
  int kind;           /* fe_ges_mode_kind                                 */
  double ring_share;  /* ring and sleeve share of the kinetic energy      */
} fe_ges_mode;

typedef struct fe_ges_result {
  int level, elements, nodes, dof;
  double k_radial;         /* F_r / mean ring translation, uniform body force, N/m */
  double k_radial_cos;     /* the same under a cos-law raceway pressure, N/m */
  /* operating loads (when given) */
  int rollers;
  double translation[2];   /* mass-weighted mean ring displacement, m      */
  double flexure_max;      /* largest |w - translation . e_r| on the centre line, m */
  double w_roller[GS_MAX_ROLLERS];        /* radial displacement at each roller, m */
  /* the same with the beams turned by -pi/Z against the rollers (the
   * roller set turned by pi/Z), in the rollers' frame */
  double translation_turned[2];
  double flexure_max_turned;
  double w_roller_turned[GS_MAX_ROLLERS];
  /* largest von Mises stress under the stress loads (when given), Pa */
  double stress_beams, stress_posts;
  /* modes */
  int nmodes;
  fe_ges_mode modes[FE_GES_MAX_MODES];
  double lowest_Hz[FE_GES_KMAX + 1];  /* lowest translation / flexure mode of
                                          wave number k = 1..8, NAN if none  */
  double rotation_Hz, breathing_Hz, beam_local_Hz; /* lowest of each, NAN if none */
  double wall_s;
} fe_ges_result;

/* The whole structure at mesh level `level`: radial stiffness (body force
 * and cos law of resultant along load_angle), the response to op (may be
 * NULL) as it is and with the beams turned by -pi/Z (Z = op->count), the
 * stresses under stress_loads (may be NULL), and the lowest nmodes modes
 * (0: none) classified.  GS_EINPUT, GS_ESOLVER, GS_ENOMEM. */
gs_status fe_ges_analyse(const fe_ges_layout *L, int level, double load_angle,
                         const fe_ges_loads *op, const fe_ges_loads *stress_loads, int nmodes,
                         fe_ges_result *res, gs_error *err);

/* The FE condensed onto the ring coordinates the rollers see (the
 * reduction a coupling of the dynamics would carry): the raceway's
 * displacement constrained to each shape of the basis in turn, the rest of
 * the structure free (static constraint modes), d = 2 + 2 (K - 1)
 * coordinates in the model's order (translation y, z; a_k, b_k for k =
 * 2..K, each with the inextensional tangential companion of physics/ring.h:
 * u_r = cos k theta, u_t = -sin k theta / k and u_r = sin k theta, u_t =
 * cos k theta / k).  Kred = Psi^T K Psi (by the reactions), Mred =
 * Psi^T M Psi (Guyan), both d x d row-major.  The check compares the
 * reduced model with the FE it came from on the FE's own measures. */
typedef struct fe_ges_reduced {
  int K, d;
  double k_radial;                  /* translation block with the flexure
                                       condensed, mean of the diagonal, N/m */
  double k_radial_cos;              /* under fe_ges_analyse's cos-law
                                       raceway load, by the same measure
                                       (mass-weighted mean ring translation) */
  double lowest_Hz[FE_GES_KMAX + 1];  /* (Kred, Mred) modes, lowest per k   */
  double w_roller[GS_MAX_ROLLERS];  /* centre-line radial displacement at
                                       each roller under point loads, m     */
  double w_roller_turned[GS_MAX_ROLLERS];
  double interface_Hz;              /* lowest mode with the raceway and the
                                       body held (the fixed-interface modes
                                       the reduction leaves out), NAN when
                                       not asked for                         */
  double wall_s;
} fe_ges_reduced;

/* The reduced matrices (mx of fe_ges_reduce), each d x d row-major and
 * allocated by the caller (d = 2 + 2 (K - 1)): the stiffness, its share
 * in the outer ring and the sleeve (FE_MASK_RING: the energy of the
 * constraint modes in those elements, so K - Kring is the support's), and
 * the Guyan mass. */
typedef struct fe_ges_matrices {
  double *K, *Kring, *M;
  /* Craig-Bampton interior (in: f_cut, ni_max; out: the rest): the
   * fixed-interface modes (raceway and body held, mass-normalised) below
   * f_cut Hz, at most ni_max of them (0: none); lam[i] = omega_i^2
   * (rad^2/s^2) and Mib (ni x d row-major, kg) their mass coupling with the
   * d coordinates, phi_i^T M psi.  lam and Mib are allocated here (gs_free
   * them; NULL when ni = 0); capped = 1 when ni_max modes were all below
   * f_cut. */
  double f_cut;
  int ni_max;
  int ni, capped;
  double *lam, *Mib;
  /* stress recovery (in: hot_max; out: np, S, hot_e): the np <= hot_max
   * Gauss points of the beams and the posts most stressed under the ring's
   * translation, and S (np x 3 x (d + ni) row-major, Pa per unit
   * coordinate): the stresses (sigma_x, sigma_y, tau_xy) of point i are
   * S[i][.] . (x_b, q) for the boundary coordinates x_b and the interior
   * modes' q; hot_e[i] the point's element.  Allocated here (gs_free). */
  int hot_max;
  int np;
  double *S;
  int *hot_e;
} fe_ges_matrices;

/* mx (may be NULL) receives the matrices; interface (0/1) asks for the
 * lowest fixed-interface mode (one more eigen solve, shared with mx's
 * interior modes). */
gs_status fe_ges_reduce(const fe_ges_layout *L, int level, int K, int tangent_free,
                        const fe_ges_loads *op, fe_ges_reduced *out, fe_ges_matrices *mx,
                        int interface, gs_error *err);

#endif
