/*
 * tf_radiation — the discretised Rayleigh integral of a baffled flat
 * surface and the sleeper's powers (method in tf_radiation.h).
 */
#include "tf_radiation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

int tf_surface_alloc(tf_surface *s, size_t n, rv_err *e)
{
    if (!s)
        return rv_fail(e, RV_EINPUT, "radiation: no surface to fill");
    memset(s, 0, sizeof *s);
    if (n == 0)
        return rv_fail(e, RV_EINPUT, "radiation: a surface needs at least one cell");
    s->x = calloc(n, sizeof *s->x);
    s->y = calloc(n, sizeof *s->y);
    s->area = calloc(n, sizeof *s->area);
    if (!s->x || !s->y || !s->area) {
        tf_surface_free(s);
        return rv_fail(e, RV_EIO, "radiation: out of memory for %zu cells", n);
    }
    s->n = n;
    return RV_OK;
}

void tf_surface_free(tf_surface *s)
{
    if (!s)
        return;
    free(s->x);
    free(s->y);
    free(s->area);
    memset(s, 0, sizeof *s);
}

/* n_len × n_wid equal cells of the rectangle [x0, x0 + len] × [−wid/2,
   wid/2], written from cell k0 on. */
static void fill_rect(tf_surface *s, size_t k0, double x0, double len, double wid, size_t n_len,
                      size_t n_wid)
{
    double hx = len / (double)n_len, hy = wid / (double)n_wid;
    size_t i, j, k = k0;
    for (i = 0; i < n_len; i++)
        for (j = 0; j < n_wid; j++, k++) {
            s->x[k] = x0 + ((double)i + 0.5) * hx;
            s->y[k] = -0.5 * wid + ((double)j + 0.5) * hy;
            s->area[k] = hx * hy;
        }
}

int tf_surface_strip(tf_surface *s, double length, double width, size_t n_len, size_t n_wid,
                     rv_err *e)
{
    int rc;
    if (!(length > 0.0) || !(width > 0.0) || !isfinite(length) || !isfinite(width))
        return rv_fail(e, RV_EINPUT, "radiation: the strip's length %g m and width %g m must be "
                       "positive", length, width);
    if (n_len == 0 || n_wid == 0 || n_len > 100000 / n_wid)
        return rv_fail(e, RV_EINPUT, "radiation: %zu × %zu cells (need 1 to 100000 in all)",
                       n_len, n_wid);
    if ((rc = tf_surface_alloc(s, n_len * n_wid, e)) != RV_OK)
        return rc;
    fill_rect(s, 0, -0.5 * length, length, width, n_len, n_wid);
    return RV_OK;
}

int tf_surface_bibloc(tf_surface *s, double length, double block, double width, size_t n_block,
                      size_t n_wid, rv_err *e)
{
    int rc;
    size_t half;
    if (!(length > 0.0) || !(block > 0.0) || !(width > 0.0) || !isfinite(length) ||
        !isfinite(width) || !(2.0 * block <= length))
        return rv_fail(e, RV_EINPUT, "radiation: a bi-bloc sleeper of length %g m needs blocks "
                       "of 0 < length ≤ %g m and a positive width (got %g m and %g m)", length,
                       0.5 * length, block, width);
    if (n_block == 0 || n_wid == 0 || n_block > 50000 / n_wid)
        return rv_fail(e, RV_EINPUT, "radiation: %zu × %zu cells per block (need 1 to 50000)",
                       n_block, n_wid);
    half = n_block * n_wid;
    if ((rc = tf_surface_alloc(s, 2 * half, e)) != RV_OK)
        return rc;
    fill_rect(s, 0, -0.5 * length, block, width, n_block, n_wid);
    fill_rect(s, half, 0.5 * length - block, block, width, n_block, n_wid);
    return RV_OK;
}

int tf_cells_for(double size, double fmax, double c, size_t *n, rv_err *e)
{
    double want;
    if (!n)
        return rv_fail(e, RV_EINPUT, "radiation: nowhere to put the cell count");
    if (!(size > 0.0) || !(fmax > 0.0) || !(c > 0.0) || !isfinite(size) || !isfinite(fmax))
        return rv_fail(e, RV_EINPUT, "radiation: cells for a size %g m up to %g Hz at c = %g m/s "
                       "(all must be positive)", size, fmax, c);
    want = ceil(size * TF_CELLS_PER_WAVELENGTH * fmax / c - 1e-9);
    if (want > 100000.0)
        return rv_fail(e, RV_EINPUT, "radiation: %.0f cells along %g m up to %g Hz is too many",
                       want, size, fmax);
    *n = want < 1.0 ? 1 : (size_t)want;
    return RV_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void tf_radiator_free(tf_radiator **r)
{
    if (!r || !*r)
        return;
    tf_surface_free(&(*r)->s);
    free((*r)->dist);
    free((*r)->pair);
    free(*r);
    *r = NULL;
}

int tf_radiator_new(tf_radiator **out, const tf_surface *s, rv_err *e)
{
    tf_radiator *r;
    double *all = NULL, xmin, xmax, ymin, ymax, tol;
    size_t n, i, j, p, np, nd;
    int rc;
    if (!out)
        return rv_fail(e, RV_EINPUT, "radiation: nowhere to put the radiator");
    *out = NULL;
    if (!s || s->n == 0 || !s->x || !s->y || !s->area)
        return rv_fail(e, RV_EINPUT, "radiation: an empty surface");
    n = s->n;
    /* The pair list is N(N−1)/2 long with a 32-bit index each (and, while
       building, a distance each): 60000 cells are already 20 GB, far
       beyond the sleeper's thousand, and 1.8e9 pairs still fit 32 bits. */
    if (n > 60000)
        return rv_fail(e, RV_EINPUT, "radiation: %zu cells is too many (at most 60000)", n);
    xmin = xmax = s->x[0];
    ymin = ymax = s->y[0];
    for (i = 0; i < n; i++) {
        if (!(s->area[i] > 0.0) || !isfinite(s->area[i]) || !isfinite(s->x[i]) ||
            !isfinite(s->y[i]))
            return rv_fail(e, RV_EINPUT, "radiation: cell %zu has area %g m² at (%g, %g) m "
                           "(need a positive area and a finite centre)", i, s->area[i], s->x[i],
                           s->y[i]);
        xmin = fmin(xmin, s->x[i]);
        xmax = fmax(xmax, s->x[i]);
        ymin = fmin(ymin, s->y[i]);
        ymax = fmax(ymax, s->y[i]);
    }
    /* Distances closer than this are one distance: grids repeat offsets
       exactly up to round-off, and 1e-12 of the extent changes sin(kR)/R by
       far less than the arithmetic's own error. */
    tol = 1e-12 * fmax(fmax(xmax - xmin, ymax - ymin), sqrt(s->area[0]));
    if (!(r = calloc(1, sizeof *r)))
        return rv_fail(e, RV_EIO, "radiation: out of memory");
    if ((rc = tf_surface_alloc(&r->s, n, e)) != RV_OK) {
        tf_radiator_free(&r);
        return rc;
    }
    memcpy(r->s.x, s->x, n * sizeof *s->x);
    memcpy(r->s.y, s->y, n * sizeof *s->y);
    memcpy(r->s.area, s->area, n * sizeof *s->area);
    if (n > TF_RADIATOR_CELLS_MAX) {
        tf_radiator_free(&r);
        return rv_fail(e, RV_EINPUT, "radiation: %zu cells are more than %d (their pairs would "
                       "need %.1f GB)", n, TF_RADIATOR_CELLS_MAX,
                       20.0 * (double)n * (double)(n - 1) / 2.0 / 1e9);
    }
    np = n * (n - 1) / 2;
    if (np > 0) {
        all = malloc(np * sizeof *all);
        r->pair = malloc(np * sizeof *r->pair);
        if (!all || !r->pair) {
            free(all);
            tf_radiator_free(&r);
            return rv_fail(e, RV_EIO, "radiation: out of memory for %zu pairs of cells", np);
        }
        for (i = 0, p = 0; i < n; i++)
            for (j = i + 1; j < n; j++, p++)
                all[p] = hypot(s->x[j] - s->x[i], s->y[j] - s->y[i]);
        /* Coincident centres would make the point-source term infinite: the
           surface is wrong (a cell counted twice), not the method. */
        for (i = 0, p = 0; i < n; i++)
            for (j = i + 1; j < n; j++, p++)
                if (!(all[p] > 1e3 * tol)) {
                    free(all);
                    tf_radiator_free(&r);
                    return rv_fail(e, RV_EINPUT, "radiation: cells %zu and %zu have the same "
                                   "centre (%g, %g) m", i, j, s->x[i], s->y[i]);
                }
        /* The distinct distances: sort a copy, keep one per cluster. */
        r->dist = malloc(np * sizeof *r->dist);
        if (!r->dist) {
            free(all);
            tf_radiator_free(&r);
            return rv_fail(e, RV_EIO, "radiation: out of memory for %zu pairs of cells", np);
        }
        memcpy(r->dist, all, np * sizeof *all);
        qsort(r->dist, np, sizeof *r->dist, cmp_double);
        for (p = 1, nd = 1; p < np; p++)
            if (r->dist[p] > r->dist[nd - 1] + tol)
                r->dist[nd++] = r->dist[p];
        r->nd = nd;
        /* Each pair's cluster by bisection: the last distinct value ≤ R +
           tol, which is within 2·tol of R. */
        for (p = 0; p < np; p++) {
            size_t lo = 0, hi = nd; /* dist[lo] ≤ R + tol < dist[hi] */
            while (hi - lo > 1) {
                size_t mid = lo + (hi - lo) / 2;
                if (r->dist[mid] <= all[p] + tol)
                    lo = mid;
                else
                    hi = mid;
            }
            r->pair[p] = (uint32_t)lo;
        }
        free(all);
        {
            double *shrunk = realloc(r->dist, nd * sizeof *r->dist);
            if (shrunk)
                r->dist = shrunk;
        }
    }
    *out = r;
    return RV_OK;
}

static int check_air(double f, double rho, double c, rv_err *e)
{
    if (!(f > 0.0) || !(rho > 0.0) || !(c > 0.0) || !isfinite(f) || !isfinite(rho) ||
        !isfinite(c))
        return rv_fail(e, RV_EINPUT, "radiation: frequency %g Hz, air density %g kg/m³ and "
                       "sound speed %g m/s must be positive", f, rho, c);
    return RV_OK;
}

/* Re and Im of the self term Z_ii / (ρ·c·S) of a baffled circular piston
   of area S: 1 − J1(2ka)/(ka) and H1(2ka)/(ka), a = √(S/π).  Below ka =
   1e-3 the difference 1 − J1/ka loses digits, so its series is used:
   (ka)²/2 − (ka)⁴/12 (the next term is (ka)⁶/144, under 1e-20). */
static void piston_self(double k, double S, double *re, double *im)
{
    double ka = k * sqrt(S / PI);
    if (ka < 1e-3) {
        *re = 0.5 * ka * ka - ka * ka * ka * ka / 12.0;
        *im = 8.0 * ka / (3.0 * PI); /* H1(x) ≈ 2x²/(3π), x = 2ka */
    } else {
        *re = 1.0 - j1(2.0 * ka) / ka;
        *im = tf_struve_h1(2.0 * ka) / ka;
    }
}

int tf_radiation_impedance(const tf_radiator *r, double f, double rho, double c,
                           double complex *Z, rv_err *e)
{
    double w = 2.0 * PI * f, k = w / c, g = w * rho / (2.0 * PI);
    size_t n, i, j, p;
    int rc;
    if (!r || !Z)
        return rv_fail(e, RV_EINPUT, "radiation: no radiator or no matrix");
    if ((rc = check_air(f, rho, c, e)) != RV_OK)
        return rc;
    n = r->s.n;
    for (i = 0, p = 0; i < n; i++) {
        double re, im, S = r->s.area[i];
        piston_self(k, S, &re, &im);
        Z[i * n + i] = rho * c * S * (re + I * im);
        for (j = i + 1; j < n; j++, p++) {
            double R = r->dist[r->pair[p]];
            /* (iωρ/2π)·S_i·S_j·e^{−ikR}/R with i·e^{−ikR} = sin kR + i cos kR. */
            double complex z = g * S * r->s.area[j] * (sin(k * R) + I * cos(k * R)) / R;
            Z[i * n + j] = Z[j * n + i] = z;
        }
    }
    return RV_OK;
}

int tf_radiated_power(const tf_radiator *r, const double complex *v, double f, double rho,
                      double c, double *W, rv_err *e)
{
    double w = 2.0 * PI * f, k = w / c, g = w * rho / (2.0 * PI);
    double *kern = NULL, *a = NULL, *b = NULL, self = 0.0, cross = 0.0;
    size_t n, i, j, p, d;
    int rc;
    if (!r || !v || !W)
        return rv_fail(e, RV_EINPUT, "radiation: no radiator, velocities or result");
    if ((rc = check_air(f, rho, c, e)) != RV_OK)
        return rc;
    n = r->s.n;
    kern = malloc((r->nd ? r->nd : 1) * sizeof *kern);
    a = malloc(n * sizeof *a);
    b = malloc(n * sizeof *b);
    if (!kern || !a || !b) {
        free(kern);
        free(a);
        free(b);
        return rv_fail(e, RV_EIO, "radiation: out of memory");
    }
    /* The only transcendental work of a frequency: sin(kR)/R per distinct
       distance (the real part of i·e^{−ikR}/R). */
    for (d = 0; d < r->nd; d++)
        kern[d] = sin(k * r->dist[d]) / r->dist[d];
    for (i = 0; i < n; i++) {
        double re, im, S = r->s.area[i];
        if (!isfinite(creal(v[i])) || !isfinite(cimag(v[i]))) {
            free(kern);
            free(a);
            free(b);
            return rv_fail(e, RV_EINPUT, "radiation: the velocity of cell %zu is not finite", i);
        }
        piston_self(k, S, &re, &im);
        self += rho * c * S * re * (creal(v[i]) * creal(v[i]) + cimag(v[i]) * cimag(v[i]));
        a[i] = S * creal(v[i]);
        b[i] = S * cimag(v[i]);
    }
    /* Re(v_i*·v_j) = Re v_i·Re v_j + Im v_i·Im v_j; each pair twice. */
    for (i = 0, p = 0; i < n; i++) {
        double sa = 0.0, sb = 0.0;
        for (j = i + 1; j < n; j++, p++) {
            double kv = kern[r->pair[p]];
            sa += kv * a[j];
            sb += kv * b[j];
        }
        cross += a[i] * sa + b[i] * sb;
    }
    *W = 0.5 * (self + 2.0 * g * cross);
    free(kern);
    free(a);
    free(b);
    return RV_OK;
}

/* ρ·c·S·<|v|²>/2 = ρ·c·Σ S_j·|v_j|²/2: the power of the same mean square
   velocity at σ = 1. */
static double reference_power(const tf_surface *s, const double complex *v, double rho, double c)
{
    double sum = 0.0;
    size_t i;
    for (i = 0; i < s->n; i++)
        sum += s->area[i] * (creal(v[i]) * creal(v[i]) + cimag(v[i]) * cimag(v[i]));
    return 0.5 * rho * c * sum;
}

int tf_radiation_efficiency(const tf_radiator *r, const double complex *v, double f, double rho,
                            double c, double *sigma, rv_err *e)
{
    double W, Wref;
    int rc;
    if (!sigma)
        return rv_fail(e, RV_EINPUT, "radiation: nowhere to put the efficiency");
    if ((rc = tf_radiated_power(r, v, f, rho, c, &W, e)) != RV_OK)
        return rc;
    Wref = reference_power(&r->s, v, rho, c);
    if (!(Wref > 0.0))
        return rv_fail(e, RV_EINPUT, "radiation: the efficiency of a surface at rest is undefined");
    *sigma = W / Wref;
    return RV_OK;
}

int tf_sleeper_power(const tf_radiator *r, const double *xn, const double complex *vn, size_t nn,
                     int parity, double f, double rho, double c, double *W_ref, double *W,
                     double *sigma, rv_err *e)
{
    double complex *v;
    double Wr, Wo, reach = 0.0;
    size_t i, q, n;
    int rc;
    if (!r || !xn || !vn)
        return rv_fail(e, RV_EINPUT, "radiation: no radiator or no sleeper velocities");
    if (parity != 1 && parity != -1)
        return rv_fail(e, RV_EINPUT, "radiation: parity %d (need +1 symmetric or −1 "
                       "antisymmetric)", parity);
    if (nn < 2 || xn[0] != 0.0)
        return rv_fail(e, RV_EINPUT, "radiation: the half sleeper needs at least 2 nodes from "
                       "the centre, x = 0 first (got %zu, the first at %g m)", nn,
                       nn ? xn[0] : 0.0);
    for (q = 1; q < nn; q++)
        if (!(xn[q] > xn[q - 1]) || !isfinite(xn[q]))
            return rv_fail(e, RV_EINPUT, "radiation: the sleeper's node positions must increase "
                           "(node %zu at %g m after %g m)", q, xn[q], xn[q - 1]);
    n = r->s.n;
    for (i = 0; i < n; i++)
        reach = fmax(reach, fabs(r->s.x[i]));
    /* 1e-9 m: a cell centre computed as −L/2 + (i + ½)·h may overshoot the
       last node by round-off when the cells are as long as the node span. */
    if (reach > xn[nn - 1] + 1e-9)
        return rv_fail(e, RV_EINPUT, "radiation: the sleeper's nodes end at %g m but its cells "
                       "reach %g m from the centre", xn[nn - 1], reach);
    if (!(v = malloc(n * sizeof *v)))
        return rv_fail(e, RV_EIO, "radiation: out of memory");
    for (i = 0; i < n; i++) {
        double x = r->s.x[i], ax = fabs(x), t;
        size_t lo = 0, hi = nn - 1;
        while (hi - lo > 1) {
            size_t mid = lo + (hi - lo) / 2;
            if (xn[mid] <= ax)
                lo = mid;
            else
                hi = mid;
        }
        t = (ax - xn[lo]) / (xn[hi] - xn[lo]);
        if (t > 1.0)
            t = 1.0;
        v[i] = (1.0 - t) * vn[lo] + t * vn[hi];
        if (parity < 0)
            v[i] *= x > 0.0 ? 1.0 : x < 0.0 ? -1.0 : 0.0;
    }
    rc = tf_radiated_power(r, v, f, rho, c, &Wo, e);
    Wr = reference_power(&r->s, v, rho, c);
    free(v);
    if (rc != RV_OK)
        return rc;
    if (W_ref)
        *W_ref = Wr;
    if (W)
        *W = Wo;
    if (sigma)
        *sigma = Wr > 0.0 ? Wo / Wr : 0.0;
    return RV_OK;
}

double tf_struve_h1(double x)
{
    double sum, term;
    int m;
    if (x <= 0.0)
        return 0.0;
    if (x <= 20.0) {
        /* H1(x) = Σ_m (−1)^m (x/2)^{2m+2} / (Γ(m+3/2)·Γ(m+5/2)); the first
           term is 2x²/(3π).  At x = 20 the largest term is about 8e6, so
           the cancellation leaves an absolute error near 1e-9. */
        term = 2.0 * x * x / (3.0 * PI);
        sum = term;
        for (m = 0; m < 200 && fabs(term) > 1e-17 * fabs(sum); m++) {
            term *= -(0.25 * x * x) / ((m + 1.5) * (m + 2.5));
            sum += term;
        }
        return sum;
    }
    /* H1(x) − Y1(x) ~ (1/π)·Σ_k Γ(k+½)·(x/2)^{−2k}/Γ(3/2−k) = (2/π)·(1 +
       1/x² − 3/x⁴ + 45/x⁶ − …), summed to its smallest term (above x = 20
       that is below 1e-8). */
    term = 2.0 / PI;
    sum = term;
    for (m = 0; m < 30; m++) {
        double next = term * (m + 0.5) * (0.5 - m) * 4.0 / (x * x);
        if (fabs(next) >= fabs(term))
            break;
        term = next;
        sum += term;
    }
    return y1(x) + sum;
}
