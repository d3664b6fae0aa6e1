/*
 * pl_sweep — a sweep file: a case (optionally on top of `base: OTHER.yaml`,
 * relative to the sweep file) with a `sweep` section mapping case paths to
 * lists of values, whose cartesian product gives the runs (the first path
 * varies slowest), optional `rows` (a list of further runs, each a mapping
 * that gives every swept path a value), and a `regression` section (x, default
 * track.support.k; group_by, default every other swept path; model, default
 * the family pooled over the table's conditions, pl_fit_pool).
 */
#ifndef PL_SWEEP_H
#define PL_SWEEP_H

#include "rv_plausible.h"
#include "rv_progress.h"
#include "rv_tree.h"
#include "rv_units.h"

#define PL_MAX_PATHS 16

typedef struct pl_axis {
    char path[256];
    size_t n;          /* values: the list's, then those only rows use */
    size_t n_product;  /* the list's, which the product combines */
    char **flow;       /* each value as flow YAML (for --set) */
    char **label;      /* as written, for tables and legends */
    double *si;        /* SI value, NaN when not a number */
    rv_dim dim;        /* of the key, if known */
    int numeric;
    char **at;         /* where each value was written ("file:line:col") */
} pl_axis;

typedef struct pl_sweep {
    rv_tree *base;     /* the resolved case without sweep/base */
    rv_tree *spec;     /* the resolved sweep file: base merged in, no base key
                          (what DIR/sweep.yaml holds) */
    size_t n_axes;
    pl_axis axes[PL_MAX_PATHS];
    size_t n_runs;     /* the product's runs, then the rows */
    size_t n_product;
    size_t *row_index; /* rows × axes: value index of each row */
    int x_axis;        /* axis of regression.x, or -1 */
    int group_by[PL_MAX_PATHS];
    size_t n_group_by;
    int model;         /* regression.model (PL_LINEAR ...), or −1: pooled */
    size_t *same_as;   /* per run (after pl_sweep_check, else NULL): the first
                          run of the same physics, r itself when none before */
    unsigned char *same_case; /* per run: its case is that run's, word for word
                                 (else only settings without effect differ) */
    size_t n_same;     /* runs with an earlier run of the same physics */
} pl_sweep;

/* Read a sweep file (after its --set overrides in `sets`). */
int pl_sweep_load(const char *path, const char *const *sets, size_t n_sets,
                  pl_sweep *s, rv_err *e);

/*
 * Read a sweep from a tree already loaded and overridden (sw is not kept or
 * changed); path names the file it came from, for messages and for `base:`,
 * which is relative to it.  pl_sweep_load is this after reading the file.
 */
int pl_sweep_load_tree(const char *path, const rv_tree *sw, pl_sweep *s, rv_err *e);
void pl_sweep_free(pl_sweep *s);

/* The value index of axis a in run r. */
size_t pl_sweep_index(const pl_sweep *s, size_t r, size_t a);

/*
 * The resolved case of run r as YAML text (malloc'd, *out), validated by
 * both stages' schemas so a typo fails before any run starts.
 */
int pl_sweep_case(const pl_sweep *s, size_t r, char **out, rv_err *e);

/*
 * The plausibility warnings of the sweep (rv_plausible): its case's bare
 * numbers and its swept values, each under the path it sets; returns how
 * many.
 */
size_t pl_sweep_plausible(const pl_sweep *s, rv_plausible_fn fn, void *ctx);

/*
 * Check every run's case (pl_sweep_case) and find the runs whose physics
 * an earlier run already has (same_as, same_case, n_same): the same
 * resolved case once the settings that have no effect are set aside — the
 * depth and place of a void when no sleeper is unsupported
 * (track.unsupported.count 0 crossed with track.unsupported.gap), or a row
 * that repeats a product run.  Such a run need not be computed again.
 * pr (may be NULL) is told of each run checked.
 */
int pl_sweep_check(pl_sweep *s, rv_progress *pr, rv_err *e);

#endif
