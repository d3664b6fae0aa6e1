/*
 * rv_plausible — the range in which each key's value is physically
 * plausible, kept apart from the keys' legal ranges (rv_key min/max).
 *
 * A bare number is read in SI, so `vehicle.speed: 140` is 140 m/s
 * (504 km/h) and `E: 30` is 30 Pa: legal, and almost surely meant in
 * km/h or MPa.  One table, keyed by key path ("*" any list index), gives
 * for a key the plausible SI range, the unit a bare number was probably
 * meant in, and where the range comes from.  A value written with its unit
 * is the user's deliberate choice and is never questioned; zero is never
 * questioned either (it means "none" for the dampings and offsets that
 * allow it).
 */
#ifndef RV_PLAUSIBLE_H
#define RV_PLAUSIBLE_H

#include <stddef.h>

#include "rv_tree.h"

typedef struct rv_plausible {
    const char *path;    /* key path; "*" stands for a list index */
    double lo, hi;       /* plausible SI values, inclusive */
    double typical;      /* SI: of several units that fit, the one nearest */
    const char *show;    /* unit in which the range is shown ("km/h") */
    const char *units;   /* what a bare number was likely meant in,
                            "|"-separated ("MPa|kPa|GPa") */
    const char *below;   /* what a value under lo is ("far below any soil") */
    const char *above;   /* and one over hi ("beyond any train on ballast") */
    const char *source;  /* why the range is what it is */
} rv_plausible;

/* The entry of a concrete path ("ground.layers.3.E"), or NULL. */
const rv_plausible *rv_plausible_find(const char *path);

/*
 * For a bare number v (SI) of path: the unit it was probably meant in, so
 * that v in that unit is plausible (of several, the nearest the typical
 * value); writes "140 km/h" into buf and returns 1, or 0 when no unit
 * makes it plausible (buf then empty).  text is the number as written.
 */
int rv_plausible_suggest(const char *path, const char *text, double v, char *buf,
                         size_t n);

/*
 * Check one value: a warning (without place or program) into msg and 1
 * when node is a bare number outside the plausible range of path, else 0.
 */
int rv_plausible_check(const char *path, const rv_node *node, char *msg, size_t n);

/* Called with each warning: where ("file:line:col") and what. */
typedef void (*rv_plausible_fn)(void *ctx, const char *where, const char *msg);

/* Check every scalar of the tree; returns the number of warnings. */
size_t rv_plausible_scan(const rv_tree *t, rv_plausible_fn fn, void *ctx);

#endif
