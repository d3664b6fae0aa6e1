/*
 * pl_fit — the regression models of the sweep tables (SPEC §4): PPV as a
 * function of support stiffness, or any y(x).
 *
 *   linear       y = a + b·x
 *   quadratic    y = a + b·x + c·x²
 *   power        y = a·x^b          (x > 0, y > 0)
 *   exponential  y = a·e^(b·x)      (y > 0)
 *   logarithmic  y = a + b·ln x     (x > 0)
 *
 * Least squares on the original scale for every model: the three that are
 * linear in their parameters by LAPACK (QR, dgels); power and exponential
 * by Levenberg–Marquardt started from their log-linear fit.  Standard errors
 * from σ²·(JᵀJ)⁻¹, σ² = RSS/(n − p).  The best model of a group is the one
 * with the highest adjusted R² (ties: fewer parameters).
 */
#ifndef PL_FIT_H
#define PL_FIT_H

#include <stddef.h>

#include "rv_err.h"

enum { PL_LINEAR, PL_QUADRATIC, PL_POWER, PL_EXPONENTIAL, PL_LOGARITHMIC,
       PL_N_MODELS };

typedef struct pl_fit {
    int model;
    int ok;              /* 0: not fitted, `why` says why */
    char why[160];
    int n_par;
    double par[3], se[3];/* a, b, c; NaN where unused */
    double r2, adj_r2, rmse;
    size_t n;
    double x_min, x_max;
    int best;
} pl_fit;

const char *pl_model_name(int model);

/*
 * Fit every model to (x, y), n points; fits[PL_N_MODELS] out.  A model that
 * cannot be fitted (too few points, constant x, y <= 0 for power and
 * exponential, x <= 0 for power and logarithmic) has ok = 0 and a reason;
 * the function fails only when no model can be fitted at all (RV_EINPUT,
 * with the reasons).
 */
int pl_fit_all(const double *x, const double *y, size_t n, pl_fit *fits,
               rv_err *e);

/* Evaluate a fitted model at x. */
double pl_fit_eval(const pl_fit *f, double x);

#endif
