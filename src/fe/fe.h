/*
 * fe.h - plane-stress finite elements on a structured polar mesh: the
 * reference model of the outer ring and the groove elastic support in the
 * end view (shared/MODEL.md section 18; docs/model.md "Finite-element
 * reference").  Module prefix fe_.
 *
 * Mesh.  The section is cut into radial layers (r boundaries) and angular
 * segments (theta boundaries); layer l of segment s is one region (ring,
 * sleeve, beam, post, body) or void.  Each layer and segment is divided
 * into equal elements, so every feature edge (groove, slot, post) is an
 * element edge.  Elements are 9-node quadrilaterals (biquadratic Lagrange,
 * Q9), isoparametric, with their nodes on the exact circles and radii of
 * the polar grid; 3 x 3 Gauss quadrature.  Element node a (radial, 0..2)
 * b (angular, 0..2) is local node 3a + b; degrees of freedom are the
 * Cartesian displacements (u_x, u_y) of each node, dof 2 i and 2 i + 1 of
 * node i.  x is the model's Y axis, y its Z axis (shared/MODEL.md section
 * 1): azimuth theta from +x towards +y.
 *
 * Material.  Plane stress, D = E/(1 - nu^2) [1 nu 0; nu 1 0; 0 0 (1-nu)/2],
 * each region its own E, nu, density and thickness (the ring's width for
 * the outer ring, the GES width for the GES).  Consistent mass.
 *
 * System.  fe_system_create assembles K and M over the free dofs (a dof is
 * free unless the caller constrains it) and factorises K with CHOLMOD
 * (SuiteSparse); fe_system_solve solves K u = f with prescribed values at
 * the constrained dofs and returns the reactions there; fe_system_modes
 * finds the lowest eigenpairs of K x = lambda M x with ARPACK in
 * shift-invert mode (OP = K^-1 M), from a fixed start vector, so a run
 * gives the same doubles every time.
 *
 * Errors are values (gs_error); nothing here prints.  Everything a call
 * allocates it frees on every path; fe_mesh_free and fe_system_destroy
 * accept a zeroed or partly built object.
 */
#ifndef GS_FE_H
#define GS_FE_H

#include "base/err.h"

typedef enum fe_region {
  FE_VOID = 0,
  FE_RING,     /* the outer ring                                         */
  FE_SLEEVE,   /* the GES sleeve (bonded to the ring)                    */
  FE_BEAM,     /* the free span of an arc beam                           */
  FE_POST_A,   /* the post on the body's side (end A) and the beam above */
  FE_POST_B,   /* the post on the sleeve's side (end B) and the beam above */
  FE_BODY,     /* the GES body                                           */
  FE_REGION_COUNT
} fe_region;

/* Region sets, as bit masks (1u << region). */
#define FE_MASK(r) (1u << (r))
#define FE_MASK_RING (FE_MASK(FE_RING) | FE_MASK(FE_SLEEVE))
#define FE_MASK_POSTS (FE_MASK(FE_POST_A) | FE_MASK(FE_POST_B))

typedef struct fe_material {
  double E;         /* Pa                                              */
  double nu;        /* -                                               */
  double rho;       /* kg/m^3                                          */
  double thickness; /* plane-stress thickness (axial width), m         */
} fe_material;

/* The layers and segments of a polar mesh. */
typedef struct fe_grid_spec {
  int nlayer;                  /* radial layers                          */
  const double *r;             /* nlayer + 1 boundaries, m, increasing   */
  const int *rdiv;             /* elements per layer (>= 1)              */
  int nseg;                    /* angular segments                       */
  const double *t;             /* nseg + 1 boundaries, rad, increasing   */
  const int *tdiv;             /* elements per segment (>= 1)            */
  int periodic;                /* 1: t[nseg] = t[0] + 2 pi, the ring closes */
  const unsigned char *region; /* nlayer x nseg, region[l * nseg + s]    */
  const unsigned char *rgrade; /* per layer: FE_GRADE_* (NULL: uniform)  */
  const unsigned char *tgrade; /* per segment (NULL: uniform)            */
} fe_grid_spec;

/* How the elements of a layer or segment are spaced: equal; shrinking
 * towards both ends (Chebyshev points); shrinking geometrically (ratio
 * 1/2 per element) towards the low or the high end.  Grading puts small
 * elements at the re-entrant corners of the grooves, the posts and the
 * slot, whose stress singularities set the convergence rate. */
enum { FE_GRADE_UNIFORM = 0, FE_GRADE_BOTH, FE_GRADE_LOW, FE_GRADE_HIGH };

typedef struct fe_mesh {
  int nrow, ncol;        /* element rows (radial) and columns (angular)   */
  int periodic;
  double *rb;            /* nrow + 1 radial element boundaries, m         */
  double *tb;            /* ncol + 1 angular element boundaries, rad      */
  int gr, gc;            /* node grid: 2 nrow + 1 rows, 2 ncol (+ 1) columns */
  int *node;             /* gr x gc: node index, -1 where no element uses it */
  int nnode;
  double *x, *y;         /* node coordinates, m                           */
  int *grow, *gcol;      /* node's grid row and column                    */
  int nelem;
  int *conn;             /* 9 node indices per element (local 3a + b)     */
  unsigned char *ereg;   /* each element's region                         */
  int *erow, *ecol;      /* each element's row and column                 */
  int *eat;              /* nrow x ncol: element index at (row, col), -1 void */
} fe_mesh;

/* Build the mesh of s.  GS_EINPUT for an inconsistent spec, GS_ENOMEM. */
gs_status fe_mesh_build(const fe_grid_spec *s, fe_mesh *m, gs_error *err);
void fe_mesh_free(fe_mesh *m);

/* Grid column of node-grid row/column (periodic wrap), node index or -1. */
int fe_mesh_node_at(const fe_mesh *m, int grow, int gcol);

typedef struct fe_system {
  const fe_mesh *mesh;
  fe_material mat[FE_REGION_COUNT];
  double *Ke;            /* 18 x 18 per element, row-major              */
  double *Me;            /* 9 x 9 scalar mass per element               */
  int *eq;               /* 2 nnode: equation of a free dof, -1 constrained */
  int neq;
  int ndof;              /* 2 nnode                                     */
  double shift;          /* the factorised matrix is K - shift M        */
  void *chol;            /* CHOLMOD common, factor and mass (fe_system.c) */
} fe_system;

/* Element matrices, assembly and the factorisation of K - shift M over the
 * dofs not marked in constrained (2 nnode flags, 1: constrained; NULL:
 * none).  shift (rad^2/s^2) is 0 for every structure that is held; a
 * negative shift lets fe_system_modes find the modes of a free one (its
 * rigid-body modes at lambda = 0), and then fe_system_solve solves with
 * K - shift M.  GS_EINPUT for a bad material, GS_ESOLVER when the
 * factorised matrix is not positive definite (the free part of the mesh can
 * move as a rigid body), GS_ENOMEM. */
gs_status fe_system_create(fe_system *s, const fe_mesh *m, const fe_material mat[FE_REGION_COUNT],
                           const unsigned char *constrained, double shift, gs_error *err);
void fe_system_destroy(fe_system *s);

/* Solve K u = f for the free dofs with u = up at the constrained ones
 * (up NULL: zero).  f, up, u and reaction are 2 nnode long; reaction (may
 * be NULL) receives K u - f at the constrained dofs (the force the
 * constraint applies to the structure) and 0 at the free ones. */
gs_status fe_system_solve(const fe_system *s, const double *f, const double *up, double *u,
                          double *reaction, gs_error *err);

/* The nev eigenpairs of K x = lambda M x nearest above the shift
 * (lambda = omega^2, rad^2/s^2, ascending: the lowest for shift <= 0), vectors 2 nnode long each (zero at constrained dofs),
 * mass-normalised.  *found receives how many converged (<= nev).
 * GS_ESOLVER when ARPACK fails. */
gs_status fe_system_modes(const fe_system *s, int nev, double *lambda, double *vec, int *found,
                          gs_error *err);

/* Mass of the elements of the regions in mask, kg, and their mass-weighted
 * mean displacement (out[0], out[1]) under u (2 nnode). */
double fe_mass_mean(const fe_system *s, unsigned mask, const double *u, double out[2]);

/* Add to f the nodal forces of a uniform acceleration (ax, ay) of the
 * regions in mask (the body force rho a): resultant mass x a. */
void fe_body_force(const fe_system *s, unsigned mask, double ax, double ay, double *f);

/* A radial traction on the inner boundary of the mesh (node row 0):
 * pressure p(theta) (Pa, > 0 pushes outward, along e_r) over the azimuth
 * interval [t0, t1] (rad, t1 - t0 <= 2 pi), integrated against the edge
 * shape functions with ngauss points per edge piece; add to f. */
typedef double (*fe_pressure_fn)(void *ctx, double theta);
void fe_inner_traction(const fe_system *s, double t0, double t1, fe_pressure_fn p, void *ctx,
                       int ngauss, double *f);

/* Displacement (ux, uy) at polar point (r, theta) inside an element (the
 * element's shape functions at xi, eta linear in r, theta); 0 when the
 * point lies in no element. */
int fe_eval(const fe_mesh *m, const double *u, double r, double theta, double out[2]);

/* Largest von Mises stress (Pa) at the Gauss points of the elements of the
 * regions in mask under u. */
double fe_stress_vm_max(const fe_system *s, unsigned mask, const double *u);

/* The plane stresses (sigma_x, sigma_y, tau_xy), Pa, at the 9 Gauss points
 * of element e (point 3 i + j: i radial, j angular) under u. */
void fe_stress_element(const fe_system *s, int e, const double *u, double sig[9][3]);

/* Von Mises stress of a plane stress state (sigma_x, sigma_y, tau_xy). */
double fe_von_mises(const double sg[3]);

#endif
