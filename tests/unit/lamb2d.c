/*
 * lamb2d — 2D Lamb problem reference solution.  Conventions, formulas and
 * references are in lamb2d.h; this file says why each numerical step is
 * done the way it is.
 */
#include "lamb2d.h"

#ifdef __STDC_NO_COMPLEX__
#error "lamb2d.c needs C11 complex arithmetic (method B)"
#endif

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stddef.h>

#define LAMB2D_PI 3.14159265358979323846

/* The tuning constants below may be overridden with -D for convergence
   studies; the defaults are the ones the accuracy figures refer to. */

/* Gauss-Legendre order of every panel in both methods: exact for
   polynomials of degree 31, so a panel may span several oscillations. */
#ifndef LAMB2D_NG
#define LAMB2D_NG 16
#endif

/* Half-width of the Ricker wavelet's support, in units of 1/f0: at
   |t - t0| = 2/f0 the wavelet and its derivative are below 1e-15 of their
   peaks (pi^2 f0^2 t^2 = 39.5), so everything further out is dropped. */
#ifndef LAMB2D_WIN
#define LAMB2D_WIN 2.0
#endif

/* Method A: largest panel in the delay, in units of 1/f0.  The integrand's
   fastest part is F'(t - tau), whose spectrum is negligible above ~6 f0;
   0.25/f0 is under two periods of that per 16-point panel (0.05/f0 gives
   the same results to 1e-12). */
#ifndef LAMB2D_A_HMAX
#define LAMB2D_A_HMAX 0.25
#endif
/* Method A: fewest panels on (x/cp, x/cs) and (x/cs, x/cR) even when they
   are short against 1/f0: the Green's function itself varies there. */
#ifndef LAMB2D_A_MINP
#define LAMB2D_A_MINP 8
#endif

/* Method B: eps T (damping over the period), the Ricker cut-off in units
   of f0 (spectrum below 1e-17 of its peak there), and the wavenumber
   range kmax = KR |s|/cR + KX/x beyond which the subtracted integrand
   (O(k^-3)) is negligible. */
#ifndef LAMB2D_B_EPST
#define LAMB2D_B_EPST 6.0
#endif
#ifndef LAMB2D_B_FCUT
#define LAMB2D_B_FCUT 6.5
#endif
#ifndef LAMB2D_B_KR
#define LAMB2D_B_KR 12.0
#endif
#ifndef LAMB2D_B_KX
#define LAMB2D_B_KX 60.0
#endif
/* Panel width in k, in units of 1/x: phase change of cos(kx) per panel. */
#ifndef LAMB2D_B_HX
#define LAMB2D_B_HX 6.0
#endif
/* Grading: panels grow by this ratio away from a near-axis singularity. */
#ifndef LAMB2D_B_GRADE
#define LAMB2D_B_GRADE 2.0
#endif
/* Room for the graded breakpoints: 3 singularities x 2 sides x levels. */
#ifndef LAMB2D_B_MAXBP
#define LAMB2D_B_MAXBP 512
#endif

/* Everything both methods need about the medium. */
typedef struct {
    double mu, lam;          /* Lame constants */
    double cp, cs, cr;       /* speeds */
    double sp, ss, sr;       /* slownesses */
    double az, bx;           /* Rayleigh-pole coefficients (lamb2d.h) */
} lamb2d_medium;

/* ---------------------------------------------------------------- set-up */

static int lamb2d_finite(double v) { return isfinite(v) ? 1 : 0; }

/* Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n:
   computed per call rather than tabulated so that no table can be
   mistyped, and kept local so that there is no shared state. */
static void lamb2d_gauss(int n, double *xn, double *wn)
{
    int i, j, it;
    for (i = 0; i < (n + 1) / 2; i++) {
        double z = cos(LAMB2D_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z, dz;
            for (j = 2; j <= n; j++) {
                double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        /* recompute P_n' at the converged node for the weight */
        {
            double p0 = 1.0, p1 = z;
            for (j = 2; j <= n; j++) {
                double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
        }
        xn[i] = -z;
        xn[n - 1 - i] = z;
        wn[i] = wn[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

/* The unrationalised Rayleigh function in xi = (c/cs)^2, r = cs^2/cp^2.
   Its only root in (0, 1) besides the trivial xi = 0 is the Rayleigh
   wave; bisection on the unsquared form cannot pick up the spurious roots
   of the usual cubic. */
static double lamb2d_rayleigh_xi(double xi, double r)
{
    return (2.0 - xi) * (2.0 - xi) - 4.0 * sqrt((1.0 - xi) * (1.0 - r * xi));
}

int lamb2d_rayleigh_speed(double cp, double cs, double *cr)
{
    double r, lo = 0.25, hi = 1.0;
    int it;
    if (!cr || !lamb2d_finite(cp) || !lamb2d_finite(cs))
        return LAMB2D_EINVAL;
    if (cs <= 0.0 || 3.0 * cp * cp <= 4.0 * cs * cs)
        return LAMB2D_EMATERIAL;
    r = (cs / cp) * (cs / cp);
    /* f(0.25) < 0 for every r < 3/4 (positive bulk modulus), f(1) = 1 */
    if (!(lamb2d_rayleigh_xi(lo, r) < 0.0))
        return LAMB2D_ENOCONV;
    for (it = 0; it < 200 && hi - lo > 4.0 * DBL_EPSILON; it++) {
        double mid = 0.5 * (lo + hi);
        if (lamb2d_rayleigh_xi(mid, r) < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    *cr = cs * sqrt(0.5 * (lo + hi));
    return LAMB2D_OK;
}

/* Rr(y) = (ss^2 - 2y^2)^2 - 4 y^2 a b for y > ss, written without the
   cancellation of its two ~4y^4 terms at late times (y >> ss):
   y^2 - ab = (y^2 (sp^2 + ss^2) - sp^2 ss^2) / (y^2 + ab). */
static double lamb2d_rr(const lamb2d_medium *m, double y)
{
    double y2 = y * y, sp2 = m->sp * m->sp, ss2 = m->ss * m->ss;
    double ab = sqrt((y2 - sp2) * (y2 - ss2));
    double d = (y2 * (sp2 + ss2) - sp2 * ss2) / (y2 + ab);
    return ss2 * ss2 - 4.0 * y2 * ss2 + 4.0 * y2 * d;
}

static int lamb2d_medium_init(double rho, double cp, double cs,
                              lamb2d_medium *m)
{
    double y, a, b, c, drr;
    int rc;
    if (!lamb2d_finite(rho) || !lamb2d_finite(cp) || !lamb2d_finite(cs))
        return LAMB2D_EINVAL;
    if (rho <= 0.0)
        return LAMB2D_EMATERIAL;
    rc = lamb2d_rayleigh_speed(cp, cs, &m->cr);
    if (rc)
        return rc;
    m->cp = cp;
    m->cs = cs;
    m->mu = rho * cs * cs;
    m->lam = rho * (cp * cp - 2.0 * cs * cs);
    m->sp = 1.0 / cp;
    m->ss = 1.0 / cs;
    m->sr = 1.0 / m->cr;
    /* Rayleigh-pole coefficients: residue of a/Rr (vz, principal value)
       and of (c + 2ab)/Rr (vx, the delta that survives on the cut). */
    y = m->sr;
    a = sqrt(y * y - m->sp * m->sp);
    b = sqrt(y * y - m->ss * m->ss);
    c = m->ss * m->ss - 2.0 * y * y;
    drr = -8.0 * y * c - 8.0 * y * a * b - 4.0 * y * y * y * (b / a + a / b);
    m->az = -a * m->ss * m->ss / (LAMB2D_PI * m->mu * drr);
    m->bx = -y * (c + 2.0 * a * b) / (m->mu * drr);
    return LAMB2D_OK;
}

static int lamb2d_check(const lamb2d_problem *p, double x, double dt,
                        const double *oz, const double *ox)
{
    if (!p || (!oz && !ox))
        return LAMB2D_EINVAL;
    if (!lamb2d_finite(x) || !lamb2d_finite(dt) || x <= 0.0 || dt <= 0.0)
        return LAMB2D_EINVAL;
    if (!lamb2d_finite(p->f0) || !lamb2d_finite(p->t0) ||
        !lamb2d_finite(p->F0))
        return LAMB2D_EINVAL;
    if (p->f0 <= 0.0 || p->f0 * p->t0 < 1.0)
        return LAMB2D_ESOURCE;
    return LAMB2D_OK;
}

/* F(t) (deriv 0) or F'(t) (deriv 1) of the untruncated Ricker wavelet. */
static double lamb2d_src(const lamb2d_problem *p, double a, int deriv,
                         double t)
{
    double d = t - p->t0, u = a * d * d, e;
    if (u > 60.0)
        return 0.0; /* below 1e-24 of the peak; spares exp() */
    e = exp(-u);
    if (deriv)
        return p->F0 * 2.0 * a * d * (2.0 * u - 3.0) * e;
    return p->F0 * (1.0 - 2.0 * u) * e;
}

int lamb2d_source(const lamb2d_problem *p, double t, double *f, double *dfdt)
{
    double a;
    if (!p || !lamb2d_finite(t) || !lamb2d_finite(p->f0) ||
        !lamb2d_finite(p->t0) || !lamb2d_finite(p->F0))
        return LAMB2D_EINVAL;
    a = LAMB2D_PI * LAMB2D_PI * p->f0 * p->f0;
    if (f)
        *f = lamb2d_src(p, a, 0, t);
    if (dfdt)
        *dfdt = lamb2d_src(p, a, 1, t);
    return LAMB2D_OK;
}

int lamb2d_static_surface(double rho, double cp, double cs, double *cz,
                          double *ux)
{
    lamb2d_medium m;
    int rc = lamb2d_medium_init(rho, cp, cs, &m);
    if (rc)
        return rc;
    if (cz) /* (1-nu)/(pi mu) = (lambda+2mu)/(2 pi mu (lambda+mu)) */
        *cz = (m.lam + 2.0 * m.mu) / (2.0 * LAMB2D_PI * m.mu * (m.lam + m.mu));
    if (ux)
        *ux = -1.0 / (4.0 * (m.lam + m.mu));
    return LAMB2D_OK;
}

int lamb2d_rayleigh_terms(double rho, double cp, double cs, double *az,
                          double *bx)
{
    lamb2d_medium m;
    int rc = lamb2d_medium_init(rho, cp, cs, &m);
    if (rc)
        return rc;
    if (az)
        *az = m.az;
    if (bx)
        *bx = m.bx;
    return LAMB2D_OK;
}

/* ------------------------------------------------------------- method A */

/* The impulse response (regular part) at delay t for a receiver at x;
   formulas in lamb2d.h. */
static void lamb2d_green(const lamb2d_medium *m, double x, double t,
                         double *gz, double *gx)
{
    double y = t / x, y2 = y * y, sp2 = m->sp * m->sp, ss2 = m->ss * m->ss;
    double pre = ss2 / (LAMB2D_PI * m->mu * x);
    *gz = *gx = 0.0;
    if (y <= m->sp)
        return;
    if (y < m->ss) {
        double a = sqrt(y2 - sp2), b = sqrt(ss2 - y2), c = ss2 - 2.0 * y2;
        double c2 = c * c, den = c2 * c2 + 16.0 * y2 * y2 * a * a * b * b;
        *gz = -pre * a * c2 / den;
        *gx = pre * 2.0 * y * a * b * c / den;
    } else {
        *gz = -pre * sqrt(y2 - sp2) / lamb2d_rr(m, y);
    }
}

int lamb2d_green_surface(double rho, double cp, double cs, double x,
                         double t, double *gz, double *gx)
{
    lamb2d_medium m;
    double z, h;
    int rc;
    if (!lamb2d_finite(x) || !lamb2d_finite(t) || x <= 0.0)
        return LAMB2D_EINVAL;
    rc = lamb2d_medium_init(rho, cp, cs, &m);
    if (rc)
        return rc;
    if (t == x / m.cr)
        return LAMB2D_EINVAL;
    lamb2d_green(&m, x, t, &z, &h);
    if (gz)
        *gz = z;
    if (gx)
        *gx = h;
    return LAMB2D_OK;
}

/* One method-A convolution in progress (lives on the caller's stack):
   the inputs the panels need and the outputs they add into. */
typedef struct {
    const lamb2d_problem *p;
    const lamb2d_medium *m;
    double x, dt, a, win, tr;
    size_t n;
    int deriv;
    double *oz, *ox;
    double pv; /* sum over seg2 nodes of w Az/(tau - tR) */
} lamb2d_conv;

/* Adds wz F^(deriv)(t_k - tau) to oz[k] and wx F^(deriv)(t_k - tau) to
   ox[k] for k = k0..k1.  This loop is the cost of method A, so the
   Gaussian is stepped by recurrence, e^{-a(d+dt)^2} = e^{-a d^2}
   e^{-a(2d dt + dt^2)}, and re-seeded with exp() every 32 samples so the
   rounding cannot drift.  The window bounds a d^2 by ~44, so nothing
   underflows; for coarse sampling (the step factor could overflow) every
   value is computed directly. */
static void lamb2d_accumulate(const lamb2d_conv *cv, double tau, double wz,
                              double wx, size_t k0, size_t k1)
{
    const double a = cv->a, dt = cv->dt, qq = exp(-2.0 * a * dt * dt);
    const int recur = cv->p->f0 * dt < 0.05;
    double g = 0.0, q = 1.0;
    size_t k;
    for (k = k0; k <= k1; k++) {
        double d = (double)k * dt - tau - cv->p->t0, u = a * d * d, f;
        if (!recur || (k - k0) % 32 == 0) {
            g = exp(-u);
            if (recur)
                q = exp(-a * (2.0 * d * dt + dt * dt));
        }
        f = cv->p->F0 * g *
            (cv->deriv ? 2.0 * a * d * (2.0 * u - 3.0) : 1.0 - 2.0 * u);
        if (cv->oz)
            cv->oz[k] += wz * f;
        if (cv->ox)
            cv->ox[k] += wx * f;
        g *= q;
        q *= qq;
    }
}

/* One panel of the convolution: nodes tau[i] with weights w[i] (map
   Jacobian included).  Adds w g(tau) F^(deriv)(t - tau) into every output
   sample whose window reaches the panel, and, on (ts, tb), the panel's
   share of the principal-value constant, sum of w Az/(tau - tR). */
static void lamb2d_panel(lamb2d_conv *cv, const double *tau, const double *w,
                         int seg2)
{
    double lo = tau[0], hi = tau[0], klo, khi;
    size_t k0, k1;
    int i;
    for (i = 0; i < LAMB2D_NG; i++) {
        lo = fmin(lo, tau[i]);
        hi = fmax(hi, tau[i]);
        if (seg2)
            cv->pv += w[i] * cv->m->az / (tau[i] - cv->tr);
    }
    /* output samples with t - tau inside the wavelet's support */
    klo = ceil((lo + cv->p->t0 - cv->win) / cv->dt);
    khi = floor((hi + cv->p->t0 + cv->win) / cv->dt);
    if (khi < 0.0 || klo > (double)(cv->n - 1))
        return;
    k0 = klo < 0.0 ? 0 : (size_t)klo;
    k1 = khi > (double)(cv->n - 1) ? cv->n - 1 : (size_t)khi;
    for (i = 0; i < LAMB2D_NG; i++) {
        double gz, gx;
        lamb2d_green(cv->m, cv->x, tau[i], &gz, &gx);
        lamb2d_accumulate(cv, tau[i], w[i] * gz, w[i] * gx, k0, k1);
    }
}

static int lamb2d_method_a(const lamb2d_problem *p, double x, double dt,
                           size_t n, int deriv, double *oz, double *ox)
{
    lamb2d_medium m;
    lamb2d_conv cv;
    double gxn[LAMB2D_NG], gwn[LAMB2D_NG], tau[LAMB2D_NG], w[LAMB2D_NG];
    double tp, ts, tr, l1, l2, hmax, tend, tb, lo, h, c;
    size_t k;
    int rc, i, np, j;

    rc = lamb2d_check(p, x, dt, oz, ox);
    if (rc)
        return rc;
    rc = lamb2d_medium_init(p->rho, p->cp, p->cs, &m);
    if (rc)
        return rc;
    for (k = 0; k < n; k++) {
        if (oz)
            oz[k] = 0.0;
        if (ox)
            ox[k] = 0.0;
    }
    if (n == 0)
        return LAMB2D_OK;
    lamb2d_gauss(LAMB2D_NG, gxn, gwn);

    cv.p = p;
    cv.m = &m;
    cv.x = x;
    cv.dt = dt;
    cv.n = n;
    cv.deriv = deriv;
    cv.oz = oz;
    cv.ox = ox;
    cv.a = LAMB2D_PI * LAMB2D_PI * p->f0 * p->f0;
    cv.win = LAMB2D_WIN / p->f0;
    cv.pv = 0.0;

    tp = x / m.cp;
    ts = x / m.cs;
    tr = x / m.cr;
    cv.tr = tr;
    l1 = ts - tp;
    l2 = tr - ts;
    hmax = LAMB2D_A_HMAX / p->f0;
    /* no delay beyond tend can reach any output sample */
    tend = (double)(n - 1) * dt - p->t0 + cv.win;
    if (tend <= tp)
        return LAMB2D_OK;

    /* Segment 1, (tp, ts): tau = tp + l1 (1 - cos th)/2.  gx ~ a b has
       square-root zeros at both ends, which the map makes analytic in th. */
    np = (int)ceil(LAMB2D_PI * 0.5 * l1 / hmax);
    if (np < LAMB2D_A_MINP)
        np = LAMB2D_A_MINP;
    for (j = 0; j < np; j++) {
        double th0 = LAMB2D_PI * j / np, th1 = LAMB2D_PI * (j + 1) / np;
        for (i = 0; i < LAMB2D_NG; i++) {
            double th = 0.5 * (th0 + th1) + 0.5 * (th1 - th0) * gxn[i];
            tau[i] = tp + 0.5 * l1 * (1.0 - cos(th));
            w[i] = 0.5 * (th1 - th0) * gwn[i] * 0.5 * l1 * sin(th);
        }
        lamb2d_panel(&cv, tau, w, 0);
    }

    /* Segment 2a, (ts, tR): tau = ts + l2 u^2 removes the sqrt(tau - ts)
       of b.  The pole at tR is an end point here; it is handled by the
       subtraction below, so no node needs to come close to it. */
    np = (int)ceil(2.0 * l2 / hmax);
    if (np < LAMB2D_A_MINP)
        np = LAMB2D_A_MINP;
    for (j = 0; j < np; j++) {
        double u0 = (double)j / np, u1 = (double)(j + 1) / np;
        for (i = 0; i < LAMB2D_NG; i++) {
            double u = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * gxn[i];
            tau[i] = ts + l2 * u * u;
            w[i] = 0.5 * (u1 - u0) * gwn[i] * 2.0 * l2 * u;
        }
        lamb2d_panel(&cv, tau, w, 1);
    }

    /* Segment 2b, (tR, tb): panels that start at the width l2 (the
       distance to the branch point at ts, which limits the convergence of
       the remainder g - Az/(tau - tR)) and double up to hmax. */
    tb = fmax(tend, tr + fmax(l2, hmax));
    lo = tr;
    h = fmin(l2, hmax);
    while (lo < tb) {
        double hi = fmin(lo + h, tb);
        if (tb - hi < 0.25 * h)
            hi = tb; /* no sliver panel at the end */
        for (i = 0; i < LAMB2D_NG; i++) {
            tau[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * gxn[i];
            w[i] = 0.5 * (hi - lo) * gwn[i];
        }
        lamb2d_panel(&cv, tau, w, 1);
        lo = hi;
        h = fmin(2.0 * h, hmax);
    }

    /* Principal value over (ts, tb): the panels summed g F'(t - tau);
       int [g F'(t-tau) - Az F'(t-tR)/(tau-tR)] is what they integrate
       accurately, so subtract F'(t-tR) times (the panels' sum of
       Az/(tau-tR) minus its exact principal value Az ln((tb-tR)/(tR-ts))).
       The Rayleigh delta of gx is added exactly. */
    c = cv.pv - m.az * log((tb - tr) / (tr - ts));
    for (k = 0; k < n; k++) {
        double f = lamb2d_src(p, cv.a, deriv, (double)k * dt - tr);
        if (oz)
            oz[k] -= c * f;
        if (ox)
            ox[k] += m.bx * f;
    }
    return LAMB2D_OK;
}

int lamb2d_surface_velocity(const lamb2d_problem *p, double x, double dt,
                            size_t n, double *vz, double *vx)
{
    return lamb2d_method_a(p, x, dt, n, 1, vz, vx);
}

int lamb2d_surface_displacement(const lamb2d_problem *p, double x, double dt,
                                size_t n, double *uz, double *ux)
{
    return lamb2d_method_a(p, x, dt, n, 0, uz, ux);
}

/* ------------------------------------------------------------- method B */

static void lamb2d_sort(double *v, int nv)
{
    int i, j;
    /* insertion sort: a few hundred values, called once per frequency */
    for (i = 1; i < nv; i++) {
        double t = v[i];
        for (j = i - 1; j >= 0 && v[j] > t; j--)
            v[j + 1] = v[j];
        v[j + 1] = t;
    }
}

/* The half-space's surface kernels at real k > 0, complex s:
   Kz = hs2 nu_p/(mu R), Kx = k (2k^2 + hs2 - 2 nu_p nu_s)/(mu R).  The
   principal square roots are the right branches (Re nu >= 0, decay with
   depth): for Im s > 0 the radicands stay in the upper half-plane, so the
   cut is never crossed along the real k axis. */
static void lamb2d_fk_kernel(const lamb2d_medium *m, double complex hs2,
                             double complex hp2, double k,
                             double complex *kz, double complex *kx)
{
    double k2 = k * k;
    double complex np_ = csqrt(k2 + hp2), ns_ = csqrt(k2 + hs2);
    /* nu_p nu_s - k^2, and from it R and the u_x numerator, without the
       cancellation of the ~4k^4 terms at large k */
    double complex dl = (k2 * (hp2 + hs2) + hp2 * hs2) / (k2 + np_ * ns_);
    double complex r = 4.0 * k2 * hs2 + hs2 * hs2 - 4.0 * k2 * dl;
    *kz = hs2 * np_ / (m->mu * r);
    *kx = k * (hs2 - 2.0 * dl) / (m->mu * r);
}

/* Wavenumber integrals at one complex frequency s:
     iz = int_0^inf Kz(k) cos(kx) dk,   ix = int_0^inf Kx(k) sin(kx) dk.
   Both kernels decay only like 1/k, with the static coefficients Cz, Cx
   (lamb2d.h).  Those tails are subtracted and done in closed form:
     int_0^inf Cz (1 - e^{-alpha k})/k cos(kx) dk = Cz/2 ln(1 + alpha^2/x^2)
     int_0^inf Cx/k sin(kx) dk                    = Cx pi/2
   (e^{-alpha k} keeps the cosine one finite at k = 0).  The remainders
   decay like D/k^3; they are integrated to kmax and the rest,
   D int_kmax^inf cos(kx)/k^3 dk (resp. sin), is added from two terms of
   its asymptotic expansion with D taken from the remainder at kmax. */
static void lamb2d_fk_integrals(const lamb2d_medium *m, double complex s,
                                double x, const double *gxn,
                                const double *gwn, double complex *iz,
                                double complex *ix)
{
    double bp[LAMB2D_B_MAXBP];
    double om = cimag(s), ep = creal(s), kmax, alpha, hmax;
    double cz = 1.0 / (2.0 * m->mu * (1.0 - (m->sp / m->ss) * (m->sp / m->ss)));
    double cx = -1.0 / (2.0 * (m->lam + m->mu));
    double complex hs2 = s * s * (m->ss * m->ss), hp2 = s * s * (m->sp * m->sp);
    double complex sz = 0.0, sx = 0.0;
    const double sl[3] = {m->sp, m->ss, m->sr};
    int nb = 0, q, i, j;

    kmax = LAMB2D_B_KR * cabs(s) * m->sr + LAMB2D_B_KX / x;
    alpha = 40.0 / kmax; /* e^{-alpha kmax} = 4e-18 */
    hmax = fmin(LAMB2D_B_HX / x, 2.0 / alpha);

    /* Breakpoints: the branch points omega/cp, omega/cs and the Rayleigh
       pole omega/cR lie eps/c below the axis; panels graded by factor 2
       from that distance resolve each of them with 16-point rules. */
    bp[nb++] = 0.0;
    bp[nb++] = kmax;
    for (q = 0; q < 3; q++) {
        double kc = om * sl[q], d = ep * sl[q], g;
        if (kc < kmax)
            bp[nb++] = kc;
        for (g = d; nb < LAMB2D_B_MAXBP - 2; g *= LAMB2D_B_GRADE) {
            int added = 0;
            if (kc + g < kmax) {
                bp[nb++] = kc + g;
                added = 1;
            }
            if (kc - g > 0.0) {
                bp[nb++] = kc - g;
                added = 1;
            }
            if (!added)
                break;
        }
    }
    lamb2d_sort(bp, nb);

    for (q = 0; q + 1 < nb; q++) {
        double a0 = bp[q], a1 = bp[q + 1];
        int np;
        if (!(a1 > a0))
            continue;
        np = (int)ceil((a1 - a0) / hmax);
        if (np < 1)
            np = 1;
        for (j = 0; j < np; j++) {
            double k0 = a0 + (a1 - a0) * j / np;
            double k1 = a0 + (a1 - a0) * (j + 1) / np;
            for (i = 0; i < LAMB2D_NG; i++) {
                double k = 0.5 * (k0 + k1) + 0.5 * (k1 - k0) * gxn[i];
                double wq = 0.5 * (k1 - k0) * gwn[i];
                double complex kz, kx;
                lamb2d_fk_kernel(m, hs2, hp2, k, &kz, &kx);
                sz += wq * (kz + cz * expm1(-alpha * k) / k) * cos(k * x);
                sx += wq * (kx - cx / k) * sin(k * x);
            }
        }
    }
    {
        double complex kz, kx, dz, dx;
        double kk = kmax, ph = kk * x, c3 = 1.0 / (x * kk * kk * kk);
        lamb2d_fk_kernel(m, hs2, hp2, kk, &kz, &kx);
        dz = (kz - cz / kk) * kk * kk * kk;
        dx = (kx - cx / kk) * kk * kk * kk;
        sz += dz * c3 * (-sin(ph) + 3.0 * cos(ph) / ph);
        sx += dx * c3 * (cos(ph) + 3.0 * sin(ph) / ph);
    }
    *iz = sz + 0.5 * cz * log1p(alpha * alpha / (x * x));
    *ix = sx + 0.5 * LAMB2D_PI * cx;
}

static int lamb2d_method_b(const lamb2d_problem *p, double x, double dt,
                           size_t n, int deriv, double *oz, double *ox)
{
    lamb2d_medium m;
    double gxn[LAMB2D_NG], gwn[LAMB2D_NG];
    double a, win, tend, tsig, per, ep, dom;
    size_t k;
    int rc, j, nf;

    rc = lamb2d_check(p, x, dt, oz, ox);
    if (rc)
        return rc;
    rc = lamb2d_medium_init(p->rho, p->cp, p->cs, &m);
    if (rc)
        return rc;
    for (k = 0; k < n; k++) {
        if (oz)
            oz[k] = 0.0;
        if (ox)
            ox[k] = 0.0;
    }
    if (n == 0)
        return LAMB2D_OK;
    lamb2d_gauss(LAMB2D_NG, gxn, gwn);

    a = LAMB2D_PI * LAMB2D_PI * p->f0 * p->f0;
    win = LAMB2D_WIN / p->f0;
    tend = (double)(n - 1) * dt;
    /* The discrete frequency sum returns sum_m v(t + mT) e^{-eps m T}: the
       period is twice the longer of the record and the time by which the
       Rayleigh pulse has passed, so the wrapped-in part is the late tail
       (~t^-4 for a Ricker), further damped by e^{-eps T}. */
    tsig = x / m.cr + p->t0 + win;
    per = 2.0 * fmax(tend, tsig);
    ep = LAMB2D_B_EPST / per;
    dom = 2.0 * LAMB2D_PI / per;
    nf = (int)ceil(2.0 * LAMB2D_PI * LAMB2D_B_FCUT * p->f0 / dom);

    for (j = 0; j <= nf; j++) {
        double complex s = ep + I * (dom * j), iz, ix, fs, vz, vx, ph, step;
        double wt = (j == 0 ? 1.0 : 2.0) / per;
        lamb2d_fk_integrals(&m, s, x, gxn, gwn, &iz, &ix);
        /* two-sided Laplace transform of the Ricker wavelet:
           r = -g''/(2a), g = exp(-a (t-t0)^2) */
        fs = p->F0 * (-s * s / (2.0 * a)) * sqrt(LAMB2D_PI / a) *
             cexp(s * s / (4.0 * a) - s * p->t0);
        if (deriv)
            fs *= s;
        vz = wt * fs * iz / LAMB2D_PI;
        vx = wt * fs * ix / LAMB2D_PI;
        /* e^{i omega t_k} by recurrence, re-seeded every 64 samples to keep
           the rounding of the products from growing */
        step = cexp(I * (dom * j * dt));
        ph = 1.0;
        for (k = 0; k < n; k++) {
            if (k % 64 == 0)
                ph = cexp(I * (dom * j * dt * (double)k));
            if (oz)
                oz[k] += creal(vz * ph);
            if (ox)
                ox[k] += creal(vx * ph);
            ph *= step;
        }
    }
    /* undo the damping of the complex frequency */
    for (k = 0; k < n; k++) {
        double g = exp(ep * dt * (double)k);
        if (oz)
            oz[k] *= g;
        if (ox)
            ox[k] *= g;
    }
    return LAMB2D_OK;
}

int lamb2d_surface_velocity_fk(const lamb2d_problem *p, double x, double dt,
                               size_t n, double *vz, double *vx)
{
    return lamb2d_method_b(p, x, dt, n, 1, vz, vx);
}

int lamb2d_surface_displacement_fk(const lamb2d_problem *p, double x,
                                   double dt, size_t n, double *uz,
                                   double *ux)
{
    return lamb2d_method_b(p, x, dt, n, 0, uz, ux);
}
