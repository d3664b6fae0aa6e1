/*
 * t2_irr — vertical rail profile irregularity η(x), positive downward (a dip
 * makes the wheel go down to stay in contact): δ = z_wheel − w_rail − η.
 */
#ifndef T2_IRR_H
#define T2_IRR_H

#include "rv_err.h"
#include "t2_case.h"

typedef struct t2_irr {
    int type;
    size_t n;                   /* cosine components (german_low) */
    double *amp, *omega, *phase;
    double amplitude, wavelength; /* harmonic */
} t2_irr;

/*
 * Build the profile of a case.  german_low sums n cosines at equal steps of
 * wavenumber Ω between 2π/λmax and 2π/λmin, amplitude sqrt(2·S(Ω)·ΔΩ) (S
 * one-sided, so the variance is ∫S dΩ), phases uniform from a seeded
 * generator (splitmix64): the same seed gives the same profile everywhere.
 */
int t2_irr_init(t2_irr *irr, const t2_case *c, rv_err *e);
double t2_irr_eval(const t2_irr *irr, double x);
void t2_irr_free(t2_irr *irr);

#endif
