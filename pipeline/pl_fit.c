#include "pl_fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern void dgels_(const char *trans, const int *m, const int *n, const int *nrhs,
                   double *a, const int *lda, double *b, const int *ldb,
                   double *work, const int *lwork, int *info);
extern void dpotrf_(const char *uplo, const int *n, double *a, const int *lda,
                    int *info);
extern void dpotri_(const char *uplo, const int *n, double *a, const int *lda,
                    int *info);

static const char *const names[PL_N_MODELS] = {"linear", "quadratic", "power",
                                               "exponential", "logarithmic"};
static const int n_pars[PL_N_MODELS] = {2, 3, 2, 2, 2};

const char *pl_model_name(int model)
{
    return model >= 0 && model < PL_N_MODELS ? names[model] : "?";
}

double pl_fit_eval(const pl_fit *f, double x)
{
    const double *p = f->par;
    switch (f->model) {
    case PL_LINEAR:
        return p[0] + p[1] * x;
    case PL_QUADRATIC:
        return p[0] + p[1] * x + p[2] * x * x;
    case PL_POWER:
        return p[0] * pow(x, p[1]);
    case PL_EXPONENTIAL:
        return p[0] * exp(p[1] * x);
    default:
        return p[0] + p[1] * log(x);
    }
}

/* ∂model/∂par at x (the Jacobian row). */
static void gradient(int model, const double *p, double x, double *g)
{
    switch (model) {
    case PL_LINEAR:
        g[0] = 1.0;
        g[1] = x;
        return;
    case PL_QUADRATIC:
        g[0] = 1.0;
        g[1] = x;
        g[2] = x * x;
        return;
    case PL_POWER:
        g[0] = pow(x, p[1]);
        g[1] = p[0] * pow(x, p[1]) * log(x);
        return;
    case PL_EXPONENTIAL:
        g[0] = exp(p[1] * x);
        g[1] = p[0] * x * exp(p[1] * x);
        return;
    default:
        g[0] = 1.0;
        g[1] = log(x);
        return;
    }
}

/* Linear least squares min |A·p − b| (A n×k column-major), by dgels. */
static int lsq(double *A, double *b, int n, int k, double *p)
{
    int one = 1, lwork = 64 * (n + k), info;
    double *work = malloc((size_t)lwork * sizeof *work);
    if (!work)
        return -1;
    dgels_("N", &n, &k, &one, A, &n, b, &n, work, &lwork, &info);
    free(work);
    if (info != 0)
        return -1;
    memcpy(p, b, (size_t)k * sizeof *p);
    return 0;
}

static double rss_of(const pl_fit *f, const double *x, const double *y, size_t n)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        double r = y[i] - pl_fit_eval(f, x[i]);
        s += r * r;
    }
    return s;
}

/* Fit a model linear in its parameters (or the log-linear start). */
static int fit_linear_params(int model, const double *x, const double *y, size_t n,
                             int logy, double *p)
{
    int k = n_pars[model], rc;
    size_t i;
    double *A = malloc(n * (size_t)k * sizeof *A), *b = malloc(n * sizeof *b);
    if (!A || !b) {
        free(A);
        free(b);
        return -1;
    }
    for (i = 0; i < n; i++) {
        double xi = model == PL_POWER || model == PL_LOGARITHMIC ? log(x[i]) : x[i];
        A[i] = 1.0;
        A[n + i] = xi;
        if (k == 3)
            A[2 * n + i] = x[i] * x[i];
        b[i] = logy ? log(y[i]) : y[i];
    }
    rc = lsq(A, b, (int)n, k, p);
    free(A);
    free(b);
    if (rc == 0 && logy)
        p[0] = exp(p[0]);
    return rc;
}

/* Levenberg–Marquardt on the original scale from p (power, exponential). */
static void refine(pl_fit *f, const double *x, const double *y, size_t n)
{
    double lambda = 1e-3, rss = rss_of(f, x, y, n);
    int it;
    for (it = 0; it < 200; it++) {
        double JtJ[4] = {0, 0, 0, 0}, Jtr[2] = {0, 0}, g[3], det, d0, d1;
        pl_fit trial = *f;
        double trss;
        size_t i;
        for (i = 0; i < n; i++) {
            double r = y[i] - pl_fit_eval(f, x[i]);
            gradient(f->model, f->par, x[i], g);
            JtJ[0] += g[0] * g[0];
            JtJ[1] += g[0] * g[1];
            JtJ[3] += g[1] * g[1];
            Jtr[0] += g[0] * r;
            Jtr[1] += g[1] * r;
        }
        JtJ[2] = JtJ[1];
        for (;;) {
            double a = JtJ[0] * (1.0 + lambda), d = JtJ[3] * (1.0 + lambda);
            det = a * d - JtJ[1] * JtJ[2];
            if (!(fabs(det) > 0.0))
                return;
            d0 = (d * Jtr[0] - JtJ[1] * Jtr[1]) / det;
            d1 = (a * Jtr[1] - JtJ[2] * Jtr[0]) / det;
            trial.par[0] = f->par[0] + d0;
            trial.par[1] = f->par[1] + d1;
            trss = rss_of(&trial, x, y, n);
            if (trss <= rss) {
                double change = rss - trss;
                *f = trial;
                lambda *= 0.3;
                if (change <= 1e-15 * (rss + 1e-300)) {
                    rss = trss;
                    return;
                }
                rss = trss;
                break;
            }
            lambda *= 10.0;
            if (lambda > 1e12)
                return;
        }
    }
}

/* R², adjusted R², RMSE and standard errors of a fitted model. */
static void statistics(pl_fit *f, const double *x, const double *y, size_t n)
{
    double mean = 0.0, tss = 0.0, rss = rss_of(f, x, y, n), JtJ[9] = {0};
    int k = f->n_par, a, b, info;
    size_t i;
    for (i = 0; i < n; i++)
        mean += y[i];
    mean /= (double)n;
    for (i = 0; i < n; i++)
        tss += (y[i] - mean) * (y[i] - mean);
    f->r2 = tss > 0.0 ? 1.0 - rss / tss : (rss == 0.0 ? 1.0 : 0.0);
    f->adj_r2 = (double)n - k > 0 ? 1.0 - (1.0 - f->r2) * ((double)n - 1.0) / ((double)n - k)
                                   : NAN;
    f->rmse = sqrt(rss / (double)n);
    for (i = 0; i < n; i++) {
        double g[3];
        gradient(f->model, f->par, x[i], g);
        for (a = 0; a < k; a++)
            for (b = 0; b < k; b++)
                JtJ[a * k + b] += g[a] * g[b];
    }
    dpotrf_("L", &k, JtJ, &k, &info);
    if (info == 0)
        dpotri_("L", &k, JtJ, &k, &info);
    for (a = 0; a < 3; a++)
        f->se[a] = NAN;
    if (info == 0 && (double)n > k) {
        double s2 = rss / ((double)n - k);
        for (a = 0; a < k; a++)
            f->se[a] = sqrt(s2 * JtJ[a * k + a]);
    }
}

static int fit_one(int model, const double *x, const double *y, size_t n, pl_fit *f)
{
    size_t i;
    int need_xpos = model == PL_POWER || model == PL_LOGARITHMIC;
    int need_ypos = model == PL_POWER || model == PL_EXPONENTIAL;
    memset(f, 0, sizeof *f);
    f->model = model;
    f->n_par = n_pars[model];
    f->n = n;
    f->par[0] = f->par[1] = f->par[2] = NAN;
    f->r2 = f->adj_r2 = f->rmse = NAN;
    f->x_min = f->x_max = x[0];
    for (i = 0; i < n; i++) {
        if (x[i] < f->x_min)
            f->x_min = x[i];
        if (x[i] > f->x_max)
            f->x_max = x[i];
        if (need_xpos && !(x[i] > 0.0)) {
            snprintf(f->why, sizeof f->why, "%s needs x > 0 (x = %g)", names[model], x[i]);
            return 0;
        }
        if (need_ypos && !(y[i] > 0.0)) {
            snprintf(f->why, sizeof f->why, "%s needs y > 0 (y = %g)", names[model], y[i]);
            return 0;
        }
    }
    if (n < (size_t)f->n_par) {
        snprintf(f->why, sizeof f->why, "%s needs at least %d points, has %zu",
                 names[model], f->n_par, n);
        return 0;
    }
    if (f->x_min == f->x_max) {
        snprintf(f->why, sizeof f->why, "x is the same (%g) at every point", f->x_min);
        return 0;
    }
    if (fit_linear_params(model, x, y, n, need_ypos, f->par) != 0) {
        snprintf(f->why, sizeof f->why, "%s: the least-squares problem is rank "
                 "deficient", names[model]);
        return 0;
    }
    if (need_ypos)
        refine(f, x, y, n);
    if (!isfinite(f->par[0]) || !isfinite(f->par[1])) {
        snprintf(f->why, sizeof f->why, "%s: the fit did not converge", names[model]);
        return 0;
    }
    if (f->n_par == 2)
        f->par[2] = NAN;
    statistics(f, x, y, n);
    f->ok = 1;
    return 1;
}

/* Distinct values of x (repeated runs add no information on the shape). */
static size_t distinct(const double *x, size_t n)
{
    size_t i, j, d = 0;
    for (i = 0; i < n; i++) {
        for (j = 0; j < i && x[j] != x[i]; j++)
            ;
        d += j == i;
    }
    return d;
}

int pl_fit_all(const double *x, const double *y, size_t n, pl_fit *fits, rv_err *e)
{
    int m, best = -1, any = 0;
    size_t nd = distinct(x, n);
    char why[RV_ERR_MSG];
    size_t used = 0;
    why[0] = '\0';
    for (m = 0; m < PL_N_MODELS; m++) {
        any |= fit_one(m, x, y, n, &fits[m]);
        if (!fits[m].ok && used + 200 < sizeof why)
            used += (size_t)snprintf(why + used, sizeof why - used, "%s%s",
                                     used ? "; " : "", fits[m].why);
    }
    if (!any)
        return rv_fail(e, RV_EINPUT, "no model can be fitted: %s", why);
    /* Only a model with residual degrees of freedom can be judged: a
       quadratic through three distinct x fits any data exactly. */
    for (m = 0; m < PL_N_MODELS; m++) {
        if (!fits[m].ok || nd <= (size_t)fits[m].n_par)
            continue;
        if (best < 0 || fits[m].adj_r2 > fits[best].adj_r2 + 1e-12 ||
            (fabs(fits[m].adj_r2 - fits[best].adj_r2) <= 1e-12 &&
             fits[m].n_par < fits[best].n_par))
            best = m;
    }
    if (best < 0)
        for (m = 0; m < PL_N_MODELS && best < 0; m++)
            if (fits[m].ok)
                best = m;
    fits[best].best = 1;
    return RV_OK;
}
