/*
 * g2_run — a ground2d run from a case and a load record: resolves the
 * subgrade modulus, the frequency to resolve, the mesh, the time step and
 * the duration; runs the model; computes PPV per receiver.
 */
#ifndef G2_RUN_H
#define G2_RUN_H

#include <stdio.h>

#include "g2_model.h"
#include "rv_record.h"

/* The automatic section: this far beyond the farthest receiver across,
   and below it (m). */
#define G2_AUTO_SIDE 30.0
#define G2_AUTO_BOTTOM 15.0

typedef struct g2_setup {
    rv_layer *layers;          /* resolved copy (E of the subgrade set) */
    size_t n_layers;
    long subgrade;             /* layer index or -1 */
    double subgrade_E, subgrade_Is, support_k;
    double f_max;              /* frequency resolved */
    double h;                  /* element size */
    double ppw;                /* points per shortest shear wavelength */
    g2_mesh_opts mesh;
    double dt, duration;
    size_t n_steps;
    double *q;                 /* line load at each step, N/m */
    double q_peak;
    /* the size estimate made before anything large is allocated */
    double n_elements, n_dof;  /* of the mesh g2_model_build will make */
    double mem_model;          /* bytes: matrices, factorization, vectors */
    double mem_limit;          /* bytes: RAILVIB_MEMORY_LIMIT or the machine's */
    const char *mem_limit_what;    /* "physical memory" or the variable */
    int surface_history;       /* 1: every surface node's history is kept
                                  (--unit-response): counted in the steps'
                                  memory */
} g2_setup;

typedef struct g2_result {
    size_t n_rec, n;
    double dt;
    double *x;                 /* receiver distances */
    double *vz, *vx;           /* n_rec × n velocities (m/s) */
    double *ppv, *ppv_z, *ppv_x, *f_dom, *ar;   /* per receiver (m/s, Hz) */
    double *surface_ppv;       /* per surface node (m/s) */
    double *surface_x;
    size_t n_surface;
} g2_result;

/*
 * The load as ground.load.shape says: history leaves the record as it is;
 * peak_scaled (the method of Zakeri et al.) replaces its rows by one fixed
 * pulse, a haversine F_peak·sin²(πt/τ) over τ = ground.load.pulse_duration
 * (1000 steps, then as long at rest), F_peak the record's largest support
 * force, so that PPV is proportional to the peak force.  The header keeps
 * the record's case, sleeper, spacing, speed and stiffness.
 */
int g2_load_shape(const rv_ground *c, rv_load *l, rv_err *e);

/*
 * The finest step of a load record the ground can use (s): a hundredth of
 * the period of the highest frequency it may resolve (ground.mesh.
 * max_frequency, or else ground.mesh.frequency_cap); 0 if none is set.
 * A long record read at this step (rv_load_read_at) keeps everything the
 * mesh, the time step and the load's spectrum use: the resampling's
 * triangle removes 3·10⁻⁴ of the amplitude at that frequency.
 */
double g2_load_step(const rv_ground *c);

/*
 * RV_ENUM, naming the record (name) and its peak, when the line load it
 * makes, (F − F(0))·rails/spacing, or its spectrum's energy would
 * overflow double precision — a record scaled by 1e150 or in the wrong
 * unit — before any of it is computed with.
 */
int g2_load_check(const rv_ground *c, const rv_load *l, const char *name, rv_err *e);

/*
 * RV_ENUM, naming what and where, if a run's line load, velocities, PPV,
 * dominant frequencies or ratios are not all finite (an overflow on the
 * way), so that no table of inf or nan is written.
 */
int g2_result_check(const g2_setup *s, const g2_result *r, const rv_load *l, rv_err *e);

/*
 * The memory a run may use: RAILVIB_MEMORY_LIMIT (bytes, or with a suffix
 * k, M, G, T: powers of 1000) if set, else the machine's physical memory.
 * *what names the source for messages.  An unreadable value is RV_EUSAGE.
 */
int g2_memory_limit(double *bytes, const char **what, rv_err *e);

/*
 * The peak memory of a model of n_elements elements of the given order and
 * n_dof DOFs, for the scheme (G2_SCHEME_*): the element triplets and the
 * assembled K and Kβ, and for the implicit scheme the Newmark matrix and
 * its Cholesky factor (fill ≈ N·log2 N of a 2D nested dissection), and the
 * DOF vectors.  Fitted to peak RSS measured with GNU time on orders 1, 2, 4
 * from 10⁴ to 3·10⁵ DOFs (docs/ground2d.md): within −5 % … +22 % of it.
 */
double g2_model_memory(double n_elements, int order, double n_dof, int scheme);

/*
 * Resolve everything a run needs.  warn (may be NULL) is called with each
 * warning.  The load is F(t) − F(t0) of the record, F(t0) its first
 * row's force: the ground is in equilibrium under the track's weight at
 * t0, nothing moves before it, and after the last row its change stays
 * applied (g2_setup_sample).
 */
int g2_setup_init(const rv_ground *c, const rv_tree *t, const rv_load *load,
                  void (*warn)(void *ctx, const char *msg), void *ctx,
                  g2_setup *s, rv_err *e);
void g2_setup_free(g2_setup *s);

/* Choose dt from the built model's stability limit and sample the load.
   A step count beyond G2_MAX_STEPS, or histories that with the model
   exceed the memory limit, are refused (RV_EINPUT naming ground.dt or
   ground.duration) before they are allocated. */
#define G2_MAX_STEPS 1e7
int g2_setup_time(const rv_ground *c, const rv_tree *t, const rv_load *load,
                  const g2_model *m, g2_setup *s, rv_err *e);

int g2_run(const rv_ground *c, const g2_setup *s, const g2_model *m, int progress,
           int want_surface, g2_result *r, rv_err *e);
void g2_result_free(g2_result *r);

/* The parts of g2_run, for other ways of obtaining the histories
   (g2_run_convolved): the result's arrays for the case's receivers and
   s->n_steps steps (and the surface nodes' distances if want_surface) ... */
int g2_result_alloc(const rv_ground *c, const g2_setup *s, const g2_model *m,
                    int want_surface, g2_result *r, rv_err *e);
/* ... the receivers on the model (*rec malloc'ed, one per case receiver) ... */
int g2_receivers_locate(const rv_ground *c, const g2_model *m, g2_receiver **rec,
                        rv_err *e);
/* ... and PPV, components, f_dom and ar from the filled histories. */
int g2_result_finish(g2_result *r, rv_err *e);

/* Sample the load at the setup's dt over its duration (s->q, n_steps). */
int g2_setup_sample(const rv_ground *c, const rv_load *load, g2_setup *s, rv_err *e);

#endif
