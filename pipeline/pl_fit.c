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

int pl_model_parse(const char *name)
{
    int m;
    for (m = 0; m < PL_N_MODELS; m++)
        if (strcmp(name, names[m]) == 0)
            return m;
    return -1;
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
    /* Constant y leaves nothing to explain: R² = 1 − RSS/TSS is 0/0 there,
       undefined (NA), not a perfect fit. */
    f->r2 = tss > 0.0 ? 1.0 - rss / tss : NAN;
    f->adj_r2 = (double)n - k > 0 ? 1.0 - (1.0 - f->r2) * ((double)n - 1.0) / ((double)n - k)
                                   : NAN;
    f->rmse = sqrt(rss / (double)n);
    f->rss = rss;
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
    for (a = 0; a < 9; a++)
        f->cov[a] = NAN;
    if (info == 0) {
        /* dpotri leaves the inverse in the lower triangle (column-major:
           element (a, b), a ≥ b, at [b·k + a]): mirror it so the interval
           reads any element. */
        for (a = 0; a < k; a++)
            for (b = 0; b < k; b++)
                f->cov[a * k + b] = a >= b ? JtJ[b * k + a] : JtJ[a * k + b];
    }
    if (info == 0 && (double)n > k) {
        double s2 = rss / ((double)n - k);
        for (a = 0; a < k; a++)
            f->se[a] = sqrt(s2 * f->cov[a * k + a]);
    }
    /* PRESS: each residual over 1 − its leverage h = gᵀ(JᵀJ)⁻¹g is the
       point's error when the model is fitted without it (exact for the
       models linear in their parameters, linearized for the others).  A
       point with h = 1 decides its own fit: no prediction of it exists. */
    f->press = NAN;
    if (info == 0) {
        double press = 0.0;
        for (i = 0; i < n && press < INFINITY; i++) {
            double g[3], h = 0.0, r = y[i] - pl_fit_eval(f, x[i]);
            gradient(f->model, f->par, x[i], g);
            for (a = 0; a < k; a++)
                for (b = 0; b < k; b++)
                    h += g[a] * f->cov[a * k + b] * g[b];
            press = h < 1.0 - 1e-9 ? press + (r / (1.0 - h)) * (r / (1.0 - h)) : INFINITY;
        }
        f->press = press;
    }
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

static int fit_one(int model, const double *x, const double *y, size_t n, pl_fit *f)
{
    size_t i;
    int need_xpos = model == PL_POWER || model == PL_LOGARITHMIC;
    int need_ypos = model == PL_POWER || model == PL_EXPONENTIAL;
    memset(f, 0, sizeof *f);
    f->model = model;
    f->n_par = n_pars[model];
    f->n = n;
    f->n_distinct = n ? distinct(x, n) : 0;
    f->par[0] = f->par[1] = f->par[2] = NAN;
    f->r2 = f->adj_r2 = f->rmse = f->rss = f->press = NAN;
    for (i = 0; i < 9; i++)
        f->cov[i] = NAN;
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
    /* Data near the end of double's range (1e200) square to infinity:
       such a fit has no numbers to give, and none may be written. */
    {
        int k, finite = isfinite(f->rmse) && isfinite(f->rss);
        for (k = 0; k < f->n_par; k++)
            finite &= isfinite(f->par[k]);
        if (!finite) {
            double xm = fabs(f->x_min) > fabs(f->x_max) ? f->x_min : f->x_max;
            f->par[0] = f->par[1] = f->par[2] = NAN;
            f->r2 = f->adj_r2 = f->rmse = f->rss = f->press = NAN;
            snprintf(f->why, sizeof f->why, "%s: the fit overflows double precision "
                     "(x up to %g): rescale x or y (another unit)", names[model], xm);
            return 0;
        }
    }
    f->ok = 1;
    return 1;
}

int pl_fit_all(const double *x, const double *y, size_t n, pl_fit *fits, rv_err *e)
{
    int m, best = -1, any = 0;
    size_t nd = n ? distinct(x, n) : 0;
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
    fits[best].best = fits[best].best_here = 1;
    return RV_OK;
}

int pl_fit_model(int model, const double *x, const double *y, size_t n, pl_fit *f,
                 rv_err *e)
{
    if (model < 0 || model >= PL_N_MODELS)
        return rv_fail(e, RV_EINPUT, "no model number %d", model);
    if (n == 0) {
        memset(f, 0, sizeof *f);
        f->model = model;
        snprintf(f->why, sizeof f->why, "%s: no points", names[model]);
        return rv_fail(e, RV_EINPUT, "%s", f->why);
    }
    if (!fit_one(model, x, y, n, f))
        return rv_fail(e, RV_EINPUT, "%s", f->why);
    return RV_OK;
}

/* ---- Student's t ---- */

/* The standard normal quantile: Acklam's rational approximation (relative
   error 1.2e-9), then one Halley step on erfc, which brings it to about
   1e-15. */
static double normal_quantile(double p)
{
    static const double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                -2.759285104469687e+02, 1.383577518672690e+02,
                                -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                -1.556989798598866e+02, 6.680131188771972e+01,
                                -1.328068155288572e+01};
    static const double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                -2.400758277161838e+00, -2.549732539343734e+00,
                                4.374664141464968e+00, 2.938163982698783e+00};
    static const double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                2.445134137142996e+00, 3.754408661907416e+00};
    double q, r, x, u, err;
    if (p < 0.02425 || p > 1.0 - 0.02425) {
        q = sqrt(-2.0 * log(p < 0.5 ? p : 1.0 - p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
        if (p > 0.5)
            x = -x;
    } else {
        q = p - 0.5;
        r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
    }
    err = 0.5 * erfc(-x / sqrt(2.0)) - p;
    u = err * sqrt(2.0 * M_PI) * exp(0.5 * x * x);
    return x - u / (1.0 + 0.5 * x * u);
}

/* P(|T| < √ν·tan θ) for ν a whole number: the finite series of
   Abramowitz & Stegun 26.7.3 (every term positive: no cancellation). */
static double t_abs_cdf(double theta, long nu)
{
    double s = sin(theta), c2 = cos(theta) * cos(theta), term, sum;
    long k;
    if (nu % 2 == 1) {
        if (nu == 1)
            return 2.0 * theta / M_PI;
        term = sum = cos(theta);
        for (k = 3; k <= nu - 2; k += 2) {
            term *= c2 * (double)(k - 1) / (double)k;
            sum += term;
        }
        return 2.0 / M_PI * (theta + s * sum);
    }
    term = sum = 1.0;
    for (k = 2; k <= nu - 2; k += 2) {
        term *= c2 * (double)(k - 1) / (double)k;
        sum += term;
    }
    return s * sum;
}

int pl_t_quantile(double p, double dof, double *t)
{
    double target, lo = 0.0, hi = 0.5 * M_PI;
    long nu;
    int it;
    *t = NAN;
    if (!(p > 0.0 && p < 1.0) || !(dof >= 1.0))
        return RV_EINPUT;
    if (isinf(dof)) {
        *t = normal_quantile(p);
        return RV_OK;
    }
    if (dof != floor(dof))
        return RV_EINPUT;
    if (p < 0.5) {
        int rc = pl_t_quantile(1.0 - p, dof, t);
        *t = -*t;
        return rc;
    }
    if (p == 0.5) {
        *t = 0.0;
        return RV_OK;
    }
    if (dof > 1000.0) {
        /* Cornish–Fisher: the first omitted term is of order z¹¹/(dof⁵·1e4),
           below 1e-13 here; the exact series would need dof/2 terms. */
        double z = normal_quantile(p), z2 = z * z, v = dof;
        double g1 = (z2 + 1.0) * z / 4.0;
        double g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
        double g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
        double g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z /
                    92160.0;
        *t = z + (g1 + (g2 + (g3 + g4 / v) / v) / v) / v;
        return RV_OK;
    }
    nu = (long)dof;
    target = 2.0 * p - 1.0;
    /* Bisection on θ ∈ (0, π/2): the CDF is monotone in θ and the interval
       bounded, however far in the tail p is; it ends when the midpoint no
       longer moves. */
    for (it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        if (t_abs_cdf(mid, nu) < target)
            lo = mid;
        else
            hi = mid;
    }
    *t = sqrt(dof) * tan(0.5 * (lo + hi));
    return RV_OK;
}

int pl_fit_interval(const pl_fit *f, double x, double level, double *lo, double *hi)
{
    double g[3], q = 1.0, t, y, s2, half;
    int k = f->n_par, a, b;
    *lo = *hi = NAN;
    if (!f->ok || f->n <= (size_t)k || !(level > 0.0 && level < 1.0) || !isfinite(x))
        return RV_EINPUT;
    if ((f->model == PL_POWER || f->model == PL_LOGARITHMIC) && !(x > 0.0))
        return RV_EINPUT;
    if (isnan(f->cov[0]))
        return RV_EINPUT;
    if (pl_t_quantile(0.5 + 0.5 * level, (double)(f->n - (size_t)k), &t) != RV_OK)
        return RV_EINPUT;
    gradient(f->model, f->par, x, g);
    for (a = 0; a < k; a++)
        for (b = 0; b < k; b++)
            q += g[a] * f->cov[a * k + b] * g[b];
    s2 = f->rss / (double)(f->n - (size_t)k);
    y = pl_fit_eval(f, x);
    half = t * sqrt(s2 * q);
    if (!isfinite(half) || !isfinite(y))
        return RV_EINPUT;
    *lo = y - half;
    *hi = y + half;
    return RV_OK;
}

/* ---- one family for a table ---- */

/* Model m of a group can be judged: fitted with more distinct x than
   parameters (a quadratic through three points has no residual). */
static int judged(const pl_fit *f)
{
    return f->ok && f->n_distinct > (size_t)f->n_par && f->n > (size_t)f->n_par;
}

int pl_fit_pool(pl_fit (*fits)[PL_N_MODELS], const int *fitted, size_t n, int forced,
                pl_family *out)
{
    size_t g;
    int m, choice = -1;
    double rss[PL_N_MODELS] = {0}, press[PL_N_MODELS] = {0};
    size_t fitted_in[PL_N_MODELS] = {0}, points[PL_N_MODELS] = {0};
    memset(out, 0, sizeof *out);
    for (g = 0; g < n; g++) {
        if (fitted && !fitted[g])
            continue;
        out->n_groups++;
        for (m = 0; m < PL_N_MODELS; m++) {
            const pl_fit *f = &fits[g][m];
            fitted_in[m] += (size_t)f->ok;
            if (!judged(f) || !(f->press < INFINITY))
                continue;
            out->judged[m]++;
            rss[m] += f->rss;
            press[m] += f->press;
            points[m] += f->n;
            out->dof[m] += f->n - (size_t)f->n_par;
        }
    }
    for (m = 0; m < PL_N_MODELS; m++) {
        out->s2[m] = out->judged[m] && out->dof[m] ? rss[m] / (double)out->dof[m] : NAN;
        out->press[m] = out->judged[m] && points[m] ? press[m] / (double)points[m] : NAN;
    }
    if (forced >= 0 && forced < PL_N_MODELS) {
        choice = forced;
        out->forced = 1;
    } else {
        /* Candidates: judged in every group with a fit.  Ties (equal to
           1e-12 relative: the same data fitted exactly by two families)
           go to fewer parameters, then to the order of the list. */
        for (m = 0; m < PL_N_MODELS; m++) {
            if (out->n_groups == 0 || out->judged[m] != out->n_groups)
                continue;
            if (choice < 0 || out->press[m] < out->press[choice] * (1.0 - 1e-12) - 1e-300 ||
                (out->press[m] <= out->press[choice] * (1.0 + 1e-12) + 1e-300 &&
                 n_pars[m] < n_pars[choice]))
                choice = m;
        }
        /* None can be judged everywhere (two values of x, or a family
           missing where y ≤ 0): the one fitted in most groups. */
        if (choice < 0)
            for (m = 0; m < PL_N_MODELS; m++)
                if (fitted_in[m] && (choice < 0 || fitted_in[m] > fitted_in[choice]))
                    choice = m;
    }
    out->model = choice;
    for (g = 0; g < n; g++)
        for (m = 0; m < PL_N_MODELS; m++)
            fits[g][m].best = m == choice && fits[g][m].ok && (!fitted || fitted[g]);
    return RV_OK;
}

int pl_fit_attenuation(const double *r, const double *ppv, size_t n, double level,
                       pl_atten *out, rv_err *e)
{
    double *lx = malloc((n ? n : 1) * sizeof *lx), *ly = malloc((n ? n : 1) * sizeof *ly);
    pl_fit f;
    size_t i, m = 0;
    int rc;
    out->A = out->n = out->n_lo = out->n_hi = out->r2 = out->pi_factor = NAN;
    out->r_min = out->r_max = NAN;
    out->points = out->distances = 0;
    out->dof = 0;
    if (!lx || !ly) {
        free(lx);
        free(ly);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < n; i++)
        if (r[i] > 0.0 && ppv[i] > 0.0 && isfinite(r[i]) && isfinite(ppv[i])) {
            lx[m] = log(r[i]);
            ly[m] = log(ppv[i]);
            if (!m || r[i] < out->r_min)
                out->r_min = r[i];
            if (!m || r[i] > out->r_max)
                out->r_max = r[i];
            m++;
        }
    out->points = m;
    out->distances = m ? distinct(lx, m) : 0;
    out->dof = (long)m - 2;
    if (out->distances < 2) {
        free(lx);
        free(ly);
        return rv_fail(e, RV_EINPUT, "attenuation needs PPV > 0 at two distances at "
                       "least (%zu)", out->distances);
    }
    rc = pl_fit_model(PL_LINEAR, lx, ly, m, &f, e);
    free(lx);
    free(ly);
    if (rc)
        return rc;
    out->A = exp(f.par[0]);
    out->n = -f.par[1];
    out->r2 = f.r2;
    if (out->distances >= 3 && out->dof > 0) {
        double t, lo0, hi0, lo1, hi1;
        if (pl_t_quantile(0.5 + 0.5 * level, (double)out->dof, &t) == RV_OK &&
            isfinite(f.se[1])) {
            out->n_lo = out->n - t * f.se[1];
            out->n_hi = out->n + t * f.se[1];
        }
        /* The band is widest at the ends of the range (its width grows
           with the distance from the mean of ln r). */
        if (pl_fit_interval(&f, log(out->r_min), level, &lo0, &hi0) == RV_OK &&
            pl_fit_interval(&f, log(out->r_max), level, &lo1, &hi1) == RV_OK)
            out->pi_factor = exp(0.5 * fmax(hi0 - lo0, hi1 - lo1));
    } else {
        /* Two distances: whatever the number of points, nothing tests the
           line's form. */
        out->dof = 0;
    }
    return RV_OK;
}
