/*
 * g3_ground — the layered half-space a case describes, as ground3d sees
 * it, and the key that says when two runs stand on the same one.
 *
 * The layers are the case's ground.layers resolved as ground2d resolves
 * them (a subgrade `E: from_support` gets the modulus that gives the
 * support stiffness, over the compressible depth of ground2d's auto model
 * depth), so both ground stages stand on one ground.  The key is a
 * canonical one-line text of everything the Green's functions depend on
 * besides their window (g3_field.h): each layer's thickness, wave speeds,
 * density and damping, and the sampling settings (the decay σ, the
 * wavenumber range, the distance grid, the extinction).  Numbers are
 * written shortest-round-trip, so equal keys mean equal doubles.
 */
#ifndef G3_GROUND_H
#define G3_GROUND_H

#include "g3_green.h"
#include "rv_ground.h"

/* The n = g->layers.n layers of case t's ground under support stiffness
   support_k (N/m per rail seat): *layers malloc'd; *subgrade_E (may be
   NULL) the resolved subgrade modulus, NaN if none follows the support. */
int g3_ground_layers(const rv_ground *g, const rv_tree *t, double support_k,
                     g3_layer **layers, double *subgrade_E, rv_err *e);

/* The slowest shear speed of n layers (m/s). */
double g3_ground_slowest(const g3_layer *l, size_t n);

/* The key of a ground (*key malloc'd). */
int g3_ground_key(const rv_ground *g, const g3_layer *l, size_t n, char **key, rv_err *e);

#endif
