/*
 * g2_model — the plane-strain ground section and its explicit time stepping.
 *
 * Half of the cross-section (x >= 0, symmetric about the track centreline,
 * x = 0 holds u_x = 0); z is depth, positive downward.  A structured grid of
 * rectangular spectral elements of order p: element edges follow the layer
 * interfaces (and the sleeper's half length with the sleeper footprint), GLL
 * nodes inside, GLL quadrature on them, so the mass matrix is diagonal.  The
 * right side and the bottom carry Lysmer–Kuhlemeyer dashpots (ρc_p normal,
 * ρc_s tangential, per unit length, lumped with the GLL weights) and, for
 * the viscous-spring boundary, springs α·G/R (α_N = 1, α_T = 1/2, R the
 * distance from the load point).  Rayleigh damping C = αM + βK per layer.
 *
 * Two time integrators:
 *  - implicit: Newmark average acceleration (unconditionally stable), the
 *    effective matrix K + Ks + a0·M + a1·C factorized once (UMFPACK), one
 *    back-substitution per step; the step is chosen by accuracy alone;
 *  - explicit: central differences (leapfrog) with the diagonal damping
 *    implicit and the stiffness-proportional damping lagged half a step,
 *      (M + dt/2·C_d) v⁺ = (M − dt/2·C_d) v⁻ + dt·(f − K u − K_β v⁻),
 *    limited by the stability of the stiffest (thinnest) element.
 */
#ifndef G2_MODEL_H
#define G2_MODEL_H

#include "rv_ground.h"
#include "g2_gll.h"
#include "rv_sparse.h"

typedef struct g2_material {
    double E, nu, rho, damping;
    double lambda, mu, cp, cs;
    double alpha, beta;       /* Rayleigh coefficients */
} g2_material;

typedef struct g2_model {
    g2_gll gll;
    int p;
    int nex, nez;             /* elements along x and z */
    double *xe, *ze;          /* element edges (nex + 1, nez + 1) */
    int nx, nz;               /* nodes along x and z */
    double *xn, *zn;          /* node coordinates along each axis */
    int n_nodes, n_dof;
    int *elem_mat;            /* material of each element (ix + nex·iz) */
    size_t n_mat;
    g2_material *mat;
    rv_csc K, Kb;             /* stiffness; stiffness-proportional damping */
    double *M, *C, *Ks;       /* diagonal mass, damping (αM + dashpots),
                                 boundary springs */
    unsigned char *fixed;     /* DOFs held (symmetry axis) */
    double *load;             /* force per unit line load, per DOF */
    double dt_stable;         /* explicit stability limit */
    double cs_min;            /* slowest shear wave */
    double width, depth;
    int linear_solver;        /* RV_SOLVER_* for the implicit scheme */
} g2_model;

/* Mesh settings resolved by the caller (ground2d or a test). */
typedef struct g2_mesh_opts {
    double width, depth;      /* m */
    double h;                 /* element size target, m */
    int order;
    int boundary;             /* RV_GROUND_BOUNDARY_* */
    int footprint;            /* RV_GROUND_FOOTPRINT_* */
    double footprint_half;    /* half loaded width (sleeper footprint), m */
    double f1, f2;            /* Rayleigh fit, Hz */
    int linear_solver;        /* RV_SOLVER_*: the implicit scheme's solver */
    int geometry_only;        /* 1: nodes, elements and materials only (no
                                 matrices, no stability limit; for runs by
                                 convolution and receivers) */
} g2_mesh_opts;

/*
 * Build the model of the layers (top down; the last fills to `depth`).
 * layers[i].E must be resolved (no NaN).  The load vector is for a line load
 * of 1 N/m over the full section (the half model carries half of it).
 */
int g2_model_build(const rv_layer *layers, size_t n_layers,
                   const g2_mesh_opts *o, g2_model *m, rv_err *e);
void g2_model_free(g2_model *m);

/* The elements along x and z g2_model_build would make (nothing is
   allocated: for the size estimate that precedes it). */
void g2_mesh_count(const rv_layer *layers, size_t n_layers, const g2_mesh_opts *o,
                   double *nex, double *nez);

/* Receivers on the surface: interpolation of the surface nodes. */
typedef struct g2_receiver {
    double x;
    int node0;                /* first surface node of the element */
    double l[G2_MAX_ORDER + 1];
} g2_receiver;

int g2_receiver_at(const g2_model *m, double x, g2_receiver *r, rv_err *e);

enum { G2_SCHEME_IMPLICIT, G2_SCHEME_EXPLICIT };

/*
 * r −= K u + Kβ v, element by element from the GLL derivative matrix (the
 * explicit scheme's kernel; equal to the assembled K and Kβ products to
 * round-off).  v may be NULL (r −= K u), and u (r −= Kβ v).
 */
void g2_model_internal_force(const g2_model *m, const double *u, const double *v,
                             double *r);

/* The implicit scheme's Newmark matrix K + Ks + a0·M + a1·(C + Kβ) for
   step dt, held DOFs as identity rows (for benchmarks and tests). */
int g2_model_effective(const g2_model *m, double dt, rv_csc *A, rv_err *e);

/* What a run records.  Any pointer may be NULL (nothing recorded). */
typedef struct g2_probe {
    const g2_receiver *rec;   /* receivers ... */
    size_t n_rec;
    double *vz, *vx;          /* ... and their velocities, vz[r·n + k] */
    double *surface_ppv;      /* peak velocity magnitude per surface node (nx) */
    double *surface_vz;       /* every surface node's history, */
    double *surface_vx;       /*   surface_vz[i·n + k] (nx·n values) */
} g2_probe;

/*
 * Run n steps of dt under the line load q[k] (N/m at t = k·dt; q[0] must be
 * 0: the ground starts at rest), recording what the probe asks at every
 * step.  The recurrence is linear and time-invariant, so the records are
 * an exact discrete convolution of q with the records of a unit impulse
 * (g2_response).
 */
int g2_model_run(const g2_model *m, int scheme, double dt, size_t n, const double *q,
                 const g2_probe *p, int progress, rv_err *e);

#endif
