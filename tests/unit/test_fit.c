/*
 * pipeline's regressions (issue 4): fits recover known coefficients exactly
 * from noise-free data and within their standard errors from noisy data;
 * degenerate data get a reason, not NaN; the best model is the true one.
 */
#include <string.h>

#include "check.h"
#include "pl_fit.h"

static double truth(int model, const double *p, double x)
{
    pl_fit f;
    memset(&f, 0, sizeof f);
    f.model = model;
    memcpy(f.par, p, 3 * sizeof *p);
    return pl_fit_eval(&f, x);
}

/* Deterministic noise: a fixed-seed generator, normal by Box–Muller. */
static double gauss(unsigned long *s)
{
    double u1, u2;
    *s = *s * 6364136223846793005ul + 1442695040888963407ul;
    u1 = ((double)(*s >> 11) + 0.5) * 0x1.0p-53;
    *s = *s * 6364136223846793005ul + 1442695040888963407ul;
    u2 = ((double)(*s >> 11) + 0.5) * 0x1.0p-53;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

int main(void)
{
    /* Coefficients in the units the sweeps use (x in MN/m, y in mm/s). */
    const double P[PL_N_MODELS][3] = {{0.5, 0.01, 0}, {0.3, 0.02, -4e-5},
                                      {0.1, 0.6, 0}, {1.2, 0.005, 0},
                                      {-3.0, 1.1, 0}};
    double x[25], y[25];
    pl_fit fits[PL_N_MODELS];
    rv_err e;
    int m, k, i;
    char name[160];
    for (i = 0; i < 25; i++)
        x[i] = 50.0 + 6.25 * i;   /* 50 .. 200 MN/m */
    for (m = 0; m < PL_N_MODELS; m++) {
        double worst = 0.0;
        rv_err_clear(&e);
        for (i = 0; i < 25; i++)
            y[i] = truth(m, P[m], x[i]);
        pl_fit_all(x, y, 25, fits, &e);
        for (k = 0; k < fits[m].n_par; k++) {
            double d = fabs(fits[m].par[k] - P[m][k]) / fabs(P[m][k]);
            if (d > worst)
                worst = d;
        }
        /* Exact data: only round-off (and LM's stopping test) remain. */
        snprintf(name, sizeof name, "fit: %s recovers its coefficients from exact data",
                 pl_model_name(m));
        CHECK(name, fits[m].ok && worst < 1e-8 && fits[m].r2 > 1.0 - 1e-12,
              "worst relative error %.3g, r2 %.15g", worst, fits[m].r2);
        snprintf(name, sizeof name, "fit: exact %s data choose %s as best",
                 pl_model_name(m), pl_model_name(m));
        /* A linear law is fitted exactly by the quadratic too (c = 0):
           the tie goes to the model with fewer parameters. */
        CHECK(name, fits[m].best, "best is another model");
    }
    for (m = 0; m < PL_N_MODELS; m++) {
        unsigned long seed = 12345u + (unsigned long)m;
        double worst = 0.0;
        rv_err_clear(&e);
        for (i = 0; i < 25; i++) {
            double t = truth(m, P[m], x[i]);
            y[i] = t + 0.02 * fabs(t) * gauss(&seed);   /* 2 % noise */
        }
        pl_fit_all(x, y, 25, fits, &e);
        for (k = 0; k < fits[m].n_par; k++) {
            double z = fabs(fits[m].par[k] - P[m][k]) / fits[m].se[k];
            if (z > worst)
                worst = z;
        }
        NOTE("%s with 2 %% noise: worst |estimate − truth| = %.2f standard errors",
             pl_model_name(m), worst);
        /* Within 3 standard errors (the noise is fixed by its seed; a
           correct fit and standard error put each within 3σ with
           probability 0.997). */
        snprintf(name, sizeof name, "fit: %s with noise is within 3 standard errors of "
                 "the truth", pl_model_name(m));
        CHECK(name, fits[m].ok && worst < 3.0, "%.2f standard errors", worst);
    }
    /* Degenerate data. */
    rv_err_clear(&e);
    CHECK("fit: one point is refused with a reason",
          pl_fit_all(x, y, 1, fits, &e) == RV_EINPUT && strstr(e.msg, "at least 2 points"),
          "%s", e.msg);
    {
        double cx[4] = {100, 100, 100, 100}, cy[4] = {1, 2, 3, 4};
        rv_err_clear(&e);
        CHECK("fit: constant x is refused with a reason",
              pl_fit_all(cx, cy, 4, fits, &e) == RV_EINPUT && strstr(e.msg, "same"),
              "%s", e.msg);
    }
    {
        double ny[4] = {1.0, -0.5, 2.0, 3.0};
        rv_err_clear(&e);
        pl_fit_all(x, ny, 4, fits, &e);
        CHECK("fit: negative y leaves power and exponential unfitted, with a reason",
              !fits[PL_POWER].ok && !fits[PL_EXPONENTIAL].ok &&
              strstr(fits[PL_POWER].why, "y > 0") && fits[PL_LINEAR].ok,
              "power ok=%d why=%s", fits[PL_POWER].ok, fits[PL_POWER].why);
        CHECK("fit: an unfitted model has NaN coefficients, never numbers",
              isnan(fits[PL_POWER].par[0]) && isnan(fits[PL_POWER].r2), "numbers");
    }
    {
        double qx[3] = {50, 100, 200}, qy[3] = {1, 3, 2};
        rv_err_clear(&e);
        pl_fit_all(qx, qy, 3, fits, &e);
        CHECK("fit: a quadratic through three points is not chosen as best",
              fits[PL_QUADRATIC].ok && !fits[PL_QUADRATIC].best, "chosen");
    }
    {
        /* The same x twice (a row repeating a run): three distinct x leave
           a quadratic no residual freedom, whatever n says. */
        double rx[4] = {50, 100, 150, 100}, ry[4] = {1, 3, 2, 3};
        rv_err_clear(&e);
        pl_fit_all(rx, ry, 4, fits, &e);
        CHECK("fit: repeated x do not make an exact quadratic best",
              !fits[PL_QUADRATIC].best, "quadratic chosen with 3 distinct x");
    }
    return check_exit();
}
