/*
 * rv_schemas — every stage's schema in one place, so that each program
 * checks the whole case it reads, not only the keys it uses: ground2d
 * refuses `track.spacing: abc` with the message track2d gives, and a key
 * path of any stage is found for overrides and sweeps.
 *
 * The stages' tables stay with their stages (track2d/t2_case.c,
 * lib/rv_ground.c); this module only lists them.  The sections of the
 * pipeline (sweep, rows, regression, assessment) are read by the pipeline
 * alone and stay foreign to the stages; `base:` is followed when the case is
 * loaded (rv_tree_load_based).
 */
#ifndef RV_SCHEMAS_H
#define RV_SCHEMAS_H

#include "rv_case.h"

#define RV_SCHEMAS_MAX 4

/* The schemas, in the order the stages run; returns how many (<= max). */
size_t rv_schemas(const rv_schema **out, size_t max);

/*
 * Check a tree against every stage's schema (rv_case_check): unknown keys,
 * values that do not parse, ranges.  The first failure is reported.
 */
int rv_schemas_check(const rv_tree *t, rv_err *e);

/* The key of a path in any stage's schema ("*" matches an index), or NULL. */
const rv_key *rv_schemas_find(const char *path);

/*
 * rv_tree_set, after writing into the tree the default of a list the path
 * reaches into (--set ground.layers.soil.E=30 MPa on a case that leaves
 * the layers at their default): the item then exists to change.
 */
int rv_schemas_set(rv_tree *t, const char *assignment, rv_err *e);

#endif
