/*
 * pl_ground — the distinct grounds of a sweep, for response reuse.
 *
 * A ground stage's results depend linearly on its load, so the part that
 * depends only on the ground is computed once per distinct ground and
 * reused by every run on it: ground2d's response to a unit line load
 * (convolved with each run's load), ground3d's Green's functions (each run
 * then only superposes).  How a stage groups its runs, knows a response
 * file to be current and names it in its PPV tables is its pl_reuse entry
 * (the stage table, pl_stage.h, points to it), so the pipeline treats both
 * alike.
 *
 * ground2d: runs share a ground when everything its unit response depends
 * on is equal (g2_ground_key without the resolution: the layers with the
 * subgrade modulus that follows the support stiffness, the mesh settings,
 * boundary, scheme).  The response gets the resolution that covers all its
 * runs' loads (the largest frequency, the longest duration); the full key
 * with that resolution is what a run's PPV table records (`# ground:`).
 *
 * ground3d: runs share Green's functions when their layers (with the
 * subgrade from the support stiffness), ground.spectrum settings and
 * track2d's time step are equal.  The response's window covers all its
 * runs' records (ground3d --unit-response reads them all), so it is made
 * again whenever one of their records was; a run's table records the
 * response's fingerprint (`# green_functions:`).
 */
#ifndef PL_GROUND_H
#define PL_GROUND_H

#include "pl_folder.h"
#include "pl_stage.h"
#include "pl_sweep.h"

typedef struct pl_ground {
    const pl_stage *stage;
    size_t *runs;             /* its runs, in sweep order */
    size_t n_runs;
    double f_max, duration;   /* ground2d: resolution covering their loads */
    char *key;                /* the stage's key of the ground (ground2d: with
                                 that resolution) */
    unsigned long long hash;  /* ground2d: g2_ground_hash(key) */
    char fingerprint[32];     /* what its runs' tables record, once its
                                 response is made */
} pl_ground;

typedef struct pl_grounds {
    pl_ground *g;             /* in order of their first run */
    size_t n;
    size_t *of_run;           /* ground of each run; (size_t)-1 for none */
} pl_grounds;

struct pl_reuse {
    const char *suffix;       /* of the response file, ground-NNN<suffix> */
    const char *table_line;   /* the PPV table's header line naming it */
    size_t min_runs;          /* a ground of fewer runs computes its own */
    /* Run r's grouping key (malloc'd), and what its own record needs
       (ground2d: frequency and duration; others leave them). */
    int (*key)(const pl_sweep *s, pl_folder *f, size_t r, char **key, double *f_max,
               double *duration, rv_err *e);
    /* A ground's key once its runs are known (may be NULL). */
    int (*finish)(const pl_sweep *s, pl_folder *f, pl_ground *g, rv_err *e);
    /* Whether file `name` of the responses folder serves ground g; remade:
       a record of one of its runs was made anew. */
    int (*current)(int resp_fd, const char *name, const pl_ground *g, int remade);
    /* The value of table_line in a table made with that file; current: it
       serves the ground (0: no table of the ground is current). */
    int (*fingerprint)(int resp_fd, const char *name, const pl_ground *g, int current,
                       char *buf, size_t size);
};

extern const pl_reuse pl_reuse_plane_strain, pl_reuse_layered_3d;

/*
 * Group the runs r with has_record[r] != 0 (their stage's record present
 * in DIR/runs/NNNN) by ground, within their stage (stage[r], which must
 * reuse).  A run whose record or case cannot be read is left out (of_run
 * = -1) with its message in why[r] (why may be NULL).
 */
int pl_grounds_find(const pl_sweep *s, pl_folder *f, const pl_stage *const *stage,
                    const int *has_record, char (*why)[512], pl_grounds *out, rv_err *e);
void pl_grounds_free(pl_grounds *g);

#endif
