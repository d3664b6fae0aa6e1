/*
 * t2_model — the discrete vehicle–track system of track2d: matrices,
 * degrees of freedom and the geometry of the passage.
 *
 * Degrees of freedom, downward positive:
 *   rail node i:    w = 2i, θ = 2i+1 (θ = dw/dx), nodes at x = i·Le
 *   sleeper j:      2·nodes + j (sleeper j under rail node j·elements_per_bay)
 *   vehicle (ten_dof), from `vehicle0`: car body z, φ; bogie 1 z, φ;
 *                   bogie 2 z, φ; wheels 1–4 z.  Pitch φ is such that a point
 *                   a metres ahead of a centre moves z + a·φ.
 * Wheel 1 leads; wheel i sits `offset[i]` behind it.
 *
 * K, M, C hold everything linear: rail, fasteners, supports of supported
 * sleepers, vehicle suspension.  Voided sleepers' supports and wheel–rail
 * contacts are the nonlinear elements t2_sim resolves every step.
 */
#ifndef T2_MODEL_H
#define T2_MODEL_H

#include "rv_sparse.h"
#include "t2_case.h"
#include "t2_irr.h"

#define T2_VEHICLE_DOFS 10

typedef struct t2_model {
    const t2_case *c;
    int n;              /* all DOFs */
    int n_track;        /* rail + sleepers */
    int n_nodes;        /* rail nodes */
    int n_elems;        /* rail elements */
    int sleeper0;       /* first sleeper DOF */
    int vehicle0;       /* first vehicle DOF (ten_dof), else -1 */
    double Le;          /* rail element length */
    double length;      /* rail length */

    int n_wheels;
    double *offset;     /* behind wheel 1, m */
    double *wheel_load; /* static wheel force on this rail, N */
    double x1_start, x1_end; /* leading wheel at start and end */

    double *void_gap;   /* per sleeper: gap (m) if voided, else -1 */
    size_t n_voids;

    double hertz_G, linear_k, linear_c;
    int contact_model;

    const rv_tree *tree;/* the case's tree, for places in messages */
    rv_csc K, M, C;     /* full system */
    rv_csc K_track;     /* rail + sleepers block (static solve) */
    double *f_grav;     /* gravity on every DOF */
    t2_irr irr;
} t2_model;

/*
 * Build the model of a validated case (c and tree must outlive the model).
 *   tree (in, may be NULL) for the places in messages
 */
int t2_model_build(const t2_case *c, const rv_tree *tree, t2_model *m,
                   rv_err *e);

/*
 * Place the passage (x1_start, x1_end): the leading wheel starts
 * solver.approach before the first void and stops when the last wheel is
 * solver.run_out past the last; fails, naming the keys, when the vehicle
 * would come within solver.end_margin of a rail end.
 */
int t2_model_plan(t2_model *m, rv_err *e);
void t2_model_free(t2_model *m);

/* DOF of the w of rail node i / of sleeper j / of wheel k (ten_dof). */
static inline int t2_dof_w(int node) { return 2 * node; }
static inline int t2_dof_sleeper(const t2_model *m, int j) { return m->sleeper0 + j; }
static inline int t2_dof_wheel(const t2_model *m, int k) { return m->vehicle0 + 6 + k; }

/*
 * The rail under a point: the 4 DOFs of its element and the Hermite shape
 * function values there (w(x) = Σ N_k u_k).  Points outside the rail are an
 * internal error caught by the passage checks.
 */
void t2_rail_shape(const t2_model *m, double x, int dof[4], double N[4]);

/* Rail deflection w(x) of a displacement vector u. */
double t2_rail_deflection(const t2_model *m, const double *u, double x);

/* Position of wheel k when the leading wheel is at x1. */
static inline double t2_wheel_x(const t2_model *m, int k, double x1)
{
    return x1 - m->offset[k];
}

#endif
