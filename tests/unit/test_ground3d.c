/*
 * ground3d against independent truths: the closed-form half-space kernel,
 * Boussinesq's static solution, Lamb's problem in 3D (Pekeris's closed
 * form, tests/unit/lamb3d.c), the 2D Lamb problem (a long line of point
 * forces against tests/unit/lamb2d.c), the Rayleigh dispersion of a soft
 * layer on a stiffer half-space (a root table computed outside the tree
 * by two independent solvers), ground2d's plane-strain finite elements
 * on the reference layers (a long line of point forces again), the steady field of a moving load (its
 * closed form on a half-space), and reciprocity, linearity and
 * convergence of the superposition; the Green's functions kept in a unit
 * response against those computed in the run.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "g2_defaults.h"
#include "g2_model.h"
#include "g3_field.h"
#include "g3_response.h"
#include "lamb2d.h"
#include "lamb3d.h"

/* A Ricker history of n samples at dt. */
static double *ricker(double f0, double t0, double F0, double dt, size_t n)
{
    double *f = malloc(n * sizeof *f);
    size_t i;
    for (i = 0; i < n; i++) {
        double x = M_PI * f0 * ((double)i * dt - t0);
        f[i] = F0 * (1.0 - 2.0 * x * x) * exp(-x * x);
    }
    return f;
}

/* The reference section's layers, undamped (as the spectral-element peer
   they were compared with), the subgrade's E as from_support gives for
   50 MN/m. */
static const rv_layer reference_layers[4] = {{"ballast", 0.35, 200e6, 0.3, 1800.0, 0.0},
                                             {"sub-ballast", 0.15, 150e6, 0.3, 1900.0, 0.0},
                                             {"subgrade", 1.0, 67.26e6, 0.35, 1900.0, 0.0},
                                             {"soil", NAN, 94.4e6, 0.3, 1800.0, 0.0}};

/* ground2d's layers as ground3d's, undamped (a half-space thickness 0). */
static void undamped_g3_layers(const rv_layer *L2, size_t n, g3_layer *L3)
{
    size_t k;
    for (k = 0; k < n; k++) {
        L3[k].thickness = isnan(L2[k].thickness) ? 0.0 : L2[k].thickness;
        L3[k].cs = rv_layer_cs(&L2[k]);
        L3[k].cp = rv_layer_cp(&L2[k]);
        L3[k].rho = L2[k].rho;
        L3[k].damping = 0.0;
    }
}

/* n point forces of load 0 every s along the track from y = −Y, each
   weighted s: a line load of the load's value per metre. */
static void line_of_forces(g3_source *src, size_t n, double Y, double s)
{
    size_t k;
    for (k = 0; k < n; k++) {
        src[k].x = 0.0;
        src[k].y = -Y + s * (double)k;
        src[k].load = 0;
        src[k].weight = s;
        src[k].delay = 0.0;
    }
}

static double rel_l2(const double *a, const double *b, size_t n)
{
    double num = 0.0, den = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        num += (a[i] - b[i]) * (a[i] - b[i]);
        den += b[i] * b[i];
    }
    return sqrt(num / den);
}

static void test_kernel(void)
{
    g3_layer hs[4];
    g3_medium m1, m4, mt;
    rv_err e;
    double w = 2.0 * M_PI * 20.0, ks = w / 150.0, worst = 0.0, worst_thin = 0.0;
    static const double kk[] = {0.01, 0.3, 0.9, 1.0, 1.1, 2.0, 5.0, 50.0};
    size_t i;
    for (i = 0; i < 4; i++) {
        hs[i].thickness = 1.7;
        hs[i].cs = 150.0;
        hs[i].cp = 300.0;
        hs[i].rho = 1800.0;
        hs[i].damping = 0.03;
    }
    g3_medium_init(&m1, hs + 3, 1, w, &e);
    g3_medium_init(&m4, hs, 4, w, &e);
    for (i = 0; i < sizeof kk / sizeof kk[0]; i++) {
        double complex a, b, c, d;
        g3_flexibility(&m4, kk[i] * ks, &a, &b);
        g3_halfspace_flexibility(&m1, kk[i] * ks, &c, &d);
        worst = fmax(worst, fmax(cabs(a - c) / cabs(c), cabs(b - d) / cabs(d)));
    }
    /* Three layers of the half-space's own material on it are the
       half-space: the stable layer matrices, the condensation and the
       closed form (Rayleigh denominator) agree to round-off where the
       closed form itself is accurate: 1e-8 allows its own cancellation in
       F_rz at k ≪ k_s and beyond 50 k_s, measured 3e-9). */
    CHECK("ground3d: layers of the half-space's material reproduce its closed-form kernel",
          worst < 1e-8, "worst relative difference %.3g", worst);
    /* thin layers (kh = 1e-4 ks) must not lose digits */
    for (i = 0; i < 3; i++)
        hs[i].thickness = 1e-4;
    g3_medium_init(&mt, hs, 4, w, &e);
    for (i = 0; i < sizeof kk / sizeof kk[0]; i++) {
        double complex a, b, c, d;
        g3_flexibility(&mt, kk[i] * ks, &a, &b);
        g3_halfspace_flexibility(&m1, kk[i] * ks, &c, &d);
        worst_thin = fmax(worst_thin, fmax(cabs(a - c) / cabs(c), cabs(b - d) / cabs(d)));
    }
    CHECK("ground3d: 0.1 mm layers keep the kernel to 1e-9 (no cancellation)",
          worst_thin < 1e-9, "worst %.3g", worst_thin);
    g3_medium_free(&m1);
    g3_medium_free(&m4);
    g3_medium_free(&mt);
}

/* Boussinesq: u_z = (1 − ν)/(2πμr), u_r = −(1 − 2ν)/(4πμr) per unit force. */
static void test_static(void)
{
    g3_layer L[3] = {{1.2, 150, 300, 1800, 0.0}, {2.0, 150, 300, 1800, 0.0},
                     {0.0, 150, 300, 1800, 0.0}};
    double mu = 1800.0 * 150.0 * 150.0, nu = 1.0 / 3.0, worst = 0.0;
    g3_bessel b;
    g3_static st;
    g3_medium m;
    g3_sampling smp;
    double complex uz[4], ur[4];
    rv_err e;
    size_t j;
    g3_bessel_init(&b, 20000, &e);
    g3_static_init(&st, L, 3, 0, &b, 2.0, 40.0, &e);
    /* 0.001 Hz: static to (k_s r)² ~ 1e-8 */
    g3_medium_init(&m, L, 3, 2.0 * M_PI * 1e-3 - 1e-4 * I, &e);
    smp = g3_sampling_for(&m, 40.0, 10.0);
    g3_green_grid(&m, &b, &st, smp, 2.5, 10.0, 4, uz, ur, &e);
    for (j = 0; j < 4; j++) {
        double r = 2.5 + 10.0 * (double)j;
        worst = fmax(worst, fabs(creal(uz[j]) / ((1.0 - nu) / (2.0 * M_PI * mu * r)) - 1.0));
        worst = fmax(worst, fabs(creal(ur[j]) / (-(1.0 - 2.0 * nu) / (4.0 * M_PI * mu * r)) - 1.0));
    }
    /* 3e-4: the midpoint transforms' accuracy at their default sampling
       (1e-4, as the Lamb test measures), with a margin */
    CHECK("ground3d: at 1 mHz the surface field is Boussinesq's (vertical and radial)",
          worst < 3e-4, "worst relative difference %.3g", worst);
    g3_medium_free(&m);
    g3_static_free(&st);
    g3_bessel_free(&b);
}

/* A solve of one source at the origin with history f (n samples). */
/* A problem of one load history: n samples at dt, to f_max, with the
   sampling the tests use unless they say otherwise (σ 2, wavenumbers to 10
   k_s, 12 points a wavelength). */
static void one_load(g3_problem *p, const g3_layer *L, size_t n_layers, const g3_source *src,
                     size_t n_src, const double *f, size_t n, double dt, double duration,
                     const g3_point *rec, size_t n_rec, double f_max)
{
    memset(p, 0, sizeof *p);
    p->layers = L;
    p->n_layers = n_layers;
    p->src = src;
    p->n_src = n_src;
    p->loads = f;
    p->n_loads = 1;
    p->n_t = n;
    p->dt = dt;
    p->duration = duration;
    p->rec = rec;
    p->n_rec = n_rec;
    p->f_max = f_max;
    p->sigma = 2.0;
    p->k_factor = 10.0;
    p->points_per_wavelength = 12.0;
}

static int solve_one(const g3_layer *L, size_t nl, const double *f, size_t n, double dt,
                     const g3_point *rec, size_t n_rec, double f_max, double sigma,
                     double kf, double ppw, double duration, g3_result *r)
{
    g3_source src = {0.0, 0.0, 0, 1.0, 0.0};
    g3_problem p;
    rv_err e;
    one_load(&p, L, nl, &src, 1, f, n, dt, duration,
             rec, n_rec, f_max);
    p.sigma = sigma;
    p.k_factor = kf;
    p.points_per_wavelength = ppw;
    rv_err_clear(&e);
    if (g3_field_solve(&p, r, &e) != RV_OK) {
        printf("FAIL ground3d solve: %s\n", e.msg);
        return 1;
    }
    return 0;
}

static void test_lamb3d(void)
{
    const lamb3d_problem lp = {1800, 150, 15, 0.1, 1000};
    const g3_layer hs = {0.0, 150.0, 150.0 * sqrt(3.0), 1800.0, 0.0};
    const g3_point rec[3] = {{3, 0}, {10, 0}, {30, 0}};
    const double dt = 1.0 / 512.0;
    const size_t n = 512;
    double *f = ricker(lp.f0, lp.t0, lp.F0, dt, n), *ref = malloc(n * sizeof *ref);
    g3_result r, r2;
    size_t j;
    if (solve_one(&hs, 1, f, n, dt, rec, 3, 70.0, 2.0, 10.0, 12.0, 1.0, &r))
        return;
    for (j = 0; j < 3; j++) {
        double err;
        char name[160];
        lamb3d_velocity(&lp, rec[j].x, dt, n, ref);
        err = rel_l2(r.vz + j * r.n_t, ref, n);
        snprintf(name, sizeof name, "ground3d: Lamb 3D (Pekeris), vertical velocity at %g m "
                 "(undamped, Ricker 15 Hz), relative L2 <= 1 %%", rec[j].x);
        CHECK(name, err <= 0.01, "L2 %.3g", err);
        NOTE("Lamb 3D at %g m: relative L2 %.2e", rec[j].x, err);
    }
    /* Convergence: a finer distance table, twice the wavenumbers, a window
       twice as long change the answer by less than the error they leave. */
    {
        static const struct { double kf, ppw, dur; const char *what; } v[3] = {
            {20.0, 12.0, 1.0, "wavenumbers to 20 k_s"},
            {10.0, 24.0, 1.0, "24 points per wavelength"},
            {10.0, 12.0, 2.0, "frequency step halved"}};
        size_t q;
        for (q = 0; q < 3; q++) {
            double worst = 0.0;
            char name[160];
            if (solve_one(&hs, 1, f, n, dt, rec, 3, 70.0, 2.0, v[q].kf, v[q].ppw, v[q].dur, &r2))
                return;
            for (j = 0; j < 3; j++)
                worst = fmax(worst, rel_l2(r2.vz + j * r2.n_t, r.vz + j * r.n_t, n));
            /* 2e-3: the defaults' own error at 30 m is 7e-4 */
            snprintf(name, sizeof name, "ground3d: converged in the sampling (%s changes < 0.2 %%)",
                     v[q].what);
            CHECK(name, worst < 2e-3, "change %.3g", worst);
            g3_result_free(&r2);
        }
    }
    g3_result_free(&r);
    free(f);
    free(ref);
}

/* A long line of in-phase point forces is a plane-strain line load. */
static void test_line_load(void)
{
    const double cs = 150.0, cp = 150.0 * sqrt(3.0), rho = 1800.0, s = 0.5, Y = 150.0;
    const g3_layer hs = {0.0, cs, cp, rho, 0.0};
    const lamb2d_problem lp = {rho, cp, cs, 10.0, 0.12, 1.0};
    const g3_point rec[3] = {{3, 0}, {6, 0}, {10, 0}};
    const double dt = 1.0 / 400.0;
    const size_t n = 400, n_cmp = 200;   /* compared over 0.5 s: before the line's
                                            ends are heard (Y/c_p = 0.58 s) */
    size_t n_src = (size_t)(2.0 * Y / s) + 1, k, j;
    g3_source *src = malloc(n_src * sizeof *src);
    double *f = ricker(lp.f0, lp.t0, lp.F0 * s, dt, n), *ref = malloc(n * sizeof *ref);
    g3_problem p;
    g3_result r;
    rv_err e;
    for (k = 0; k < n_src; k++) {
        src[k].x = 0.0;
        src[k].y = -Y + s * (double)k;
        src[k].load = 0;
        src[k].weight = 1.0;
        src[k].delay = 0.0;
    }
    one_load(&p, &hs, 1, src, n_src, f, n, dt, 1.0,
             rec, 3, 45.0);
    rv_err_clear(&e);
    if (g3_field_solve(&p, &r, &e) != RV_OK) {
        printf("FAIL ground3d line load: %s\n", e.msg);
        return;
    }
    for (j = 0; j < 3; j++) {
        double err;
        char name[160];
        lamb2d_surface_velocity(&lp, rec[j].x, dt, n_cmp, ref, NULL);
        err = rel_l2(r.vz + j * r.n_t, ref, n_cmp);
        /* 2 %: the line's spacing (s/r ≤ 1/6 at 3 m) and the frequency cap */
        snprintf(name, sizeof name, "ground3d: a 300 m line of point forces 0.5 m apart is the "
                 "plane-strain line load (2D Lamb) at %g m within 2 %%", rec[j].x);
        CHECK(name, err < 0.02, "L2 %.3g", err);
        NOTE("2D limit at %g m: relative L2 %.2e", rec[j].x, err);
    }
    g3_result_free(&r);
    free(src);
    free(f);
    free(ref);
}

/*
 * The 2D limit on layers: a long line of in-phase point forces on the
 * reference case's layers is ground2d's plane-strain line load on the same
 * layers (its spectral elements, a separate method: time stepping a mesh).
 * Undamped, so that both grounds are the same material (ground2d's
 * Rayleigh damping and ground3d's hysteretic damping are different laws).
 */
static void test_line_load_layered(void)
{
    /* ballast, sub-ballast, subgrade (E for 50 MN/m per rail seat, as
       from_support gives), soil */
    const rv_layer *L2 = reference_layers;
    const double f0 = 15.0, t0 = 0.09, dt = 2.5e-4, s = 0.5, Y = 160.0;
    /* 0.25 s: the Rayleigh pulse has passed 10 m (t0 + 10 m/≈120 m/s +
       half a period) and neither the mesh's boundaries 40 m away (Lysmer
       dashpots reflect a little at oblique incidence; the first return to
       10 m is after ≈0.3 s at the soil's c_p 265 m/s) nor the ends of the
       line (Y/c_p of the ballast, 385 m/s: 0.42 s) are heard. */
    const size_t n = 1000;
    const double xs[3] = {3.0, 6.0, 10.0};
    g3_layer L3[4];
    g2_model m;
    g2_mesh_opts o;
    g2_receiver rec2[3];
    g2_probe probe;
    g3_point rec3[3];
    g3_problem p;
    g3_result r;
    rv_err e;
    size_t n_src = (size_t)(2.0 * Y / s) + 1, k, j;
    g3_source *src = malloc(n_src * sizeof *src);
    double *q = ricker(f0, t0, 1.0, dt, n), *vz = malloc(3 * n * sizeof *vz),
           *vx = malloc(3 * n * sizeof *vx), *fs = malloc(n * sizeof *fs);
    rv_err_clear(&e);
    undamped_g3_layers(L2, 4, L3);
    /* ground2d: order 4, 8 points per wavelength of the slowest shear wave
       (the subgrade's 114 m/s) at 45 Hz, where the 15 Hz Ricker has 1e-3
       of its peak amplitude */
    memset(&o, 0, sizeof o);
    o.width = 40.0;
    o.depth = 40.0;
    o.h = 4.0 * L3[2].cs / (45.0 * 8.0);
    o.order = 4;
    o.boundary = RV_GROUND_BOUNDARY_LYSMER;
    o.footprint = RV_GROUND_FOOTPRINT_POINT;
    o.f1 = 5.0;
    o.f2 = 50.0;
    o.linear_solver = RV_SOLVER_CHOLMOD;
    q[0] = 0.0;   /* from rest (the Ricker is 1e-9 of its peak there) */
    if (g2_model_build(L2, 4, &o, &m, &e) != RV_OK) {
        printf("FAIL ground2d model: %s\n", e.msg);
        return;
    }
    for (j = 0; j < 3; j++)
        g2_receiver_at(&m, xs[j], &rec2[j], &e);
    memset(&probe, 0, sizeof probe);
    probe.rec = rec2;
    probe.n_rec = 3;
    probe.vz = vz;
    probe.vx = vx;
    if (g2_model_run(&m, G2_SCHEME_IMPLICIT, dt, n, q, &probe, 0, &e) != RV_OK) {
        printf("FAIL ground2d run: %s\n", e.msg);
        g2_model_free(&m);
        return;
    }
    g2_model_free(&m);
    /* ground3d: point forces of s·q every s along y, at 1 kHz (the
       Ricker's spectrum is 1e-9 above 60 Hz: nothing aliases) */
    line_of_forces(src, n_src, Y, s);
    for (k = 0; k < n / 4; k++)
        fs[k] = q[4 * k];
    for (j = 0; j < 3; j++) {
        rec3[j].x = xs[j];
        rec3[j].y = 0.0;
    }
    one_load(&p, L3, 4, src, n_src, fs, n / 4, 4.0 * dt, 1.0,
             rec3, 3, 60.0);
    p.oversample = 4;
    if (g3_field_solve(&p, &r, &e) != RV_OK) {
        printf("FAIL ground3d line load on layers: %s\n", e.msg);
        goto done;
    }
    for (j = 0; j < 3; j++) {
        double err;
        char name[200];
        err = rel_l2(r.vz + j * r.n_t, vz + j * n, n);
        /* 2 %: ground2d's own error at 8 points per wavelength (0.5 % on
           Lamb's problem at 6) and the line's discreteness (its aliased
           terms decay as e^{−2πx/s}: nothing at 3 m) */
        snprintf(name, sizeof name, "ground3d: a 320 m line of point forces on the reference "
                 "layers is ground2d's plane-strain line load at %g m within 2 %%", xs[j]);
        CHECK(name, err < 0.02, "L2 %.3g", err);
        NOTE("2D limit on the reference layers at %g m: relative L2 %.2e", xs[j], err);
    }
    g3_result_free(&r);
done:
    free(src);
    free(q);
    free(vz);
    free(vx);
    free(fs);
}

/* The fundamental Rayleigh mode of a soft layer (h 2 m, c_s 100, c_p 200,
   ρ 1800) on a half-space (c_s 250, c_p 500, ρ 2000), from the peak of the
   lightly damped kernel at the largest wavenumber (the slowest mode). */
static void test_dispersion(void)
{
    const g3_layer L[2] = {{2.0, 100.0, 200.0, 1800.0, 1e-3}, {0.0, 250.0, 500.0, 2000.0, 1e-3}};
    /* Stiffness-determinant roots with pole rejection and a plane-wave
       global matrix, computed outside the tree (two independent solvers). */
    static const double f[] = {5, 10, 15, 30, 50}, c_ref[] = {223.143, 210.856, 196.794,
                                                              102.066, 93.995};
    size_t q;
    for (q = 0; q < sizeof f / sizeof f[0]; q++) {
        double w = 2.0 * M_PI * f[q], k, best_k = 0.0, prev2 = 0.0, prev = 0.0, c;
        double k_lo = w / 250.0, k_hi = w / 85.0, dk = (k_hi - k_lo) / 200000.0;
        g3_medium m;
        rv_err e;
        char name[160];
        g3_medium_init(&m, L, 2, w, &e);
        /* the last local maximum of |F_zz| in k, walking up */
        for (k = k_lo; k <= k_hi; k += dk) {
            double complex fzz, frz;
            double a;
            g3_flexibility(&m, k, &fzz, &frz);
            a = cabs(fzz);
            if (prev > prev2 && prev > a && prev > 1e-3 * a)
                best_k = k - dk;
            prev2 = prev;
            prev = a;
        }
        c = w / best_k;
        snprintf(name, sizeof name, "ground3d: layer on a half-space, Rayleigh phase velocity at "
                 "%g Hz from the kernel's pole within 1 %% of the dispersion root", f[q]);
        CHECK(name, fabs(c / c_ref[q] - 1.0) < 0.01, "%.3f m/s, root %.3f m/s", c, c_ref[q]);
        g3_medium_free(&m);
    }
}

/* A point force P moving at v along y past a receiver at distance d, on an
   elastic half-space: the steady field (closed form, v < c_R) is
   u_z = P Φ(v d/ρ)/(2πμρ), ρ the distance to the load,
   Φ(c) = (c²/c_s²)√(1−c²/c_p²) / [4√(1−c²/c_p²)√(1−c²/c_s²) − (2−c²/c_s²)²]. */
static double moving_uz(double P, double mu, double cs, double cp, double v, double d,
                        double y)
{
    double rho = sqrt(d * d + y * y), c = v * d / rho, a = c * c / (cp * cp),
           b = c * c / (cs * cs);
    double phi = b < 1e-12 ? 0.0 : b * sqrt(1.0 - a) /
                 (4.0 * sqrt(1.0 - a) * sqrt(1.0 - b) - (2.0 - b) * (2.0 - b));
    if (b < 1e-12) {
        double nu = (cp * cp - 2.0 * cs * cs) / (2.0 * (cp * cp - cs * cs));
        phi = 1.0 - nu;
    }
    return P * phi / (2.0 * M_PI * mu * rho);
}

static void test_moving_load(void)
{
    const double cs = 150.0, cp = 150.0 * sqrt(3.0), rho = 1800.0, mu = rho * cs * cs;
    const double v = 75.0, P = 1e4, s = 0.25, Y = 120.0, d = 5.0;
    const g3_layer hs = {0.0, cs, cp, rho, 0.0};
    const g3_point rec = {d, 0.0};
    const double dt = 1.0 / 2000.0;
    /* The load moves from −Y to +Y; as a chain of point forces s apart it
       is shared between the two nearest (linear): each force's rate is
       +Pv/s while the load approaches it, −Pv/s while it leaves. */
    size_t n_src = (size_t)(2.0 * Y / s) + 1, k, n_hist = (size_t)ceil(2.0 * s / v / dt) + 1;
    g3_source *src = malloc(n_src * sizeof *src);
    double *rate = calloc(n_hist, sizeof *rate), *ref, worst, num = 0.0, den = 0.0;
    g3_problem p;
    g3_result r;
    rv_err e;
    size_t i;
    /* The rates as differences of the hat F(t) between samples, so that
       each force comes back to zero exactly. */
    for (i = 0; i < n_hist; i++) {
        double t0 = (double)i * dt, t1 = t0 + dt, T1 = s / v;
        double F0 = t0 < T1 ? P * t0 / T1 : t0 < 2.0 * T1 ? P * (2.0 - t0 / T1) : 0.0;
        double F1 = t1 < T1 ? P * t1 / T1 : t1 < 2.0 * T1 ? P * (2.0 - t1 / T1) : 0.0;
        rate[i] = (F1 - F0) / dt;
    }
    for (k = 0; k < n_src; k++) {
        /* The force fades in over the first half of the way and out over
           the last (a load that appeared at once would ring through the
           undamped ground); within ±Y/2 it is P. */
        double y = -Y + s * (double)k, u = fabs(y) / Y;
        src[k].x = 0.0;
        src[k].y = y;
        src[k].load = 0;
        src[k].weight = u <= 0.5 ? 1.0 : 0.5 * (1.0 + cos(M_PI * (u - 0.5) / 0.5));
        src[k].delay = (double)k * s / v;   /* the load reaches force k − 1 then */
    }
    one_load(&p, &hs, 1, src, n_src, rate, n_hist, dt, 2.0 * Y / v + 0.5,
             &rec, 1, 30.0);
    p.rates = 1;
    rv_err_clear(&e);
    if (g3_field_solve(&p, &r, &e) != RV_OK) {
        printf("FAIL ground3d moving load: %s\n", e.msg);
        return;
    }
    /* The steady part: the load within ±25 m of the receiver (the waves
       the fading-in sends from y = −Y/2 arrive when the load is at −28 m).
       The load is at y = −Y + v(t − s/v) at time t (force 0 reached at
       t = s/v). */
    ref = malloc(r.n_t * sizeof *ref);
    worst = 0.0;
    for (i = 0; i < r.n_t; i++) {
        double t = (double)i * r.dt, y = -Y + v * t - s, h = 1e-4;
        if (fabs(y) > 25.0)
            continue;
        /* velocity = du/dt; u depends on the load's position y = y0 + v t */
        ref[i] = v * (moving_uz(P, mu, cs, cp, v, d, y + h) - moving_uz(P, mu, cs, cp, v, d, y - h)) /
                 (2.0 * h);
        num += (r.vz[i] - ref[i]) * (r.vz[i] - ref[i]);
        den += ref[i] * ref[i];
    }
    worst = sqrt(num / den);
    /* 2 %: measured 0.9 % (the band limit's roll-off ringing at the
       crossing, the chain of forces 0.25 m apart) */
    CHECK("ground3d: a point force moving at 0.5 c_s gives the half-space's steady field "
          "(closed form) at 5 m within 2 %", worst < 0.02, "relative L2 %.3g", worst);
    NOTE("moving load at 5 m, v = 0.5 c_s: relative L2 %.2e", worst);
    g3_result_free(&r);
    free(ref);
    free(src);
    free(rate);
}

/* The small layered test problem of reciprocity and the unit response:
   three layers (0.5 m at 200 m/s, 1.5 m at 115 m/s on 142 m/s), a Ricker
   of 8 Hz at dt = 1/256 s, 40 Hz, the default sampling. */
static const g3_layer small_layers[3] = {{0.5, 200, 380, 1800, 0.05},
                                         {1.5, 115, 240, 1900, 0.05},
                                         {0.0, 142, 266, 1800, 0.05}};
#define SMALL_DT (1.0 / 256.0)
#define SMALL_N 256

static void small_problem(g3_problem *p, const double *f, const g3_source *src, size_t n_src,
                          const g3_point *rec, size_t n_rec)
{
    one_load(p, small_layers, 3, src, n_src, f, SMALL_N, SMALL_DT, 1.0, rec, n_rec, 40.0);
}

/* Reciprocity and linearity of the superposition. */
static void test_reciprocity(void)
{
    const double dt = SMALL_DT;
    const size_t n = SMALL_N;
    double *f = ricker(8.0, 0.2, 1e3, dt, n), *f2 = malloc(n * sizeof *f2), worst = 0.0;
    g3_source a = {1.0, 2.0, 0, 1.0, 0.0}, b = {7.0, -3.0, 0, 1.0, 0.0}, two[2];
    g3_point pa = {7.0, -3.0}, pb = {1.0, 2.0};
    g3_problem p;
    g3_result r1, r2, r3, r4;
    rv_err e;
    size_t i;
    small_problem(&p, f, &a, 1, &pa, 1);
    rv_err_clear(&e);
    g3_field_solve(&p, &r1, &e);
    p.src = &b;
    p.rec = &pb;
    g3_field_solve(&p, &r2, &e);
    for (i = 0; i < r1.n_t; i++)
        worst = fmax(worst, fabs(r1.vz[i] - r2.vz[i]));
    {
        double peak = 0.0;
        for (i = 0; i < r1.n_t; i++)
            peak = fmax(peak, fabs(r1.vz[i]));
        CHECK("ground3d: reciprocity, vertical force and vertical velocity exchanged on the "
              "surface, within 1e-6", worst <= 1e-6 * peak, "difference %.3g of %.3g", worst,
              peak);
    }
    /* linearity: twice the force, and two sources at once */
    for (i = 0; i < n; i++)
        f2[i] = 2.0 * f[i];
    p.src = &a;
    p.rec = &pa;
    p.loads = f2;
    g3_field_solve(&p, &r3, &e);
    {
        double lin = 0.0, peak = 0.0;
        for (i = 0; i < r1.n_t; i++) {
            peak = fmax(peak, fabs(r1.vz[i]));
            lin = fmax(lin, fabs(r3.vz[i] - 2.0 * r1.vz[i]));
        }
        CHECK("ground3d: twice the force gives twice the velocity (1e-12)",
              lin <= 1e-12 * peak, "difference %.3g of %.3g", lin, peak);
    }
    /* superposition: the same two sources (so the same tables), both on,
       then each alone (the other's share zero) */
    two[0] = a;
    two[1] = (g3_source){-4.0, 5.0, 0, 1.0, 0.0};
    p.loads = f;
    p.src = two;
    p.n_src = 2;
    g3_field_solve(&p, &r4, &e);
    two[1].weight = 0.0;
    g3_result_free(&r1);
    g3_field_solve(&p, &r1, &e);
    {
        g3_result r5;
        double w3 = 0.0, peak = 0.0;
        two[0].weight = 0.0;
        two[1].weight = 1.0;
        g3_field_solve(&p, &r5, &e);
        for (i = 0; i < r1.n_t; i++) {
            peak = fmax(peak, fabs(r4.vz[i]));
            w3 = fmax(w3, fabs(r4.vz[i] - r1.vz[i] - r5.vz[i]));
        }
        CHECK("ground3d: two sources give the sum of each alone (same tables, 1e-12)",
              w3 <= 1e-12 * peak, "difference %.3g of %.3g", w3, peak);
        g3_result_free(&r5);
    }
    g3_result_free(&r1);
    g3_result_free(&r2);
    g3_result_free(&r3);
    g3_result_free(&r4);
    free(f);
    free(f2);
}

/*
 * The Fourier convention, e^{+iωt}: a history F gives velocity iω·G·F̂; its
 * rate Ḟ (rates mode) gives G·(Ḟ)^ — the same only if the forward
 * transform is Σ f e^{−iωt} Δt, for which (Ḟ)^ = +iω F̂.  (The
 * normalisation is that of rv_fft, whose Parseval identity test_fft
 * checks, and the amplitudes agree with Lamb's problem above.)
 */
static void test_convention(void)
{
    const g3_layer hs = {0.0, 150.0, 300.0, 1800.0, 0.02};
    const g3_point rec = {8.0, 0.0};
    const double f0 = 12.0, t0 = 0.15, dt = 1.0 / 400.0;   /* F(0) = 1e-12 of its peak */
    const size_t n = 200;
    double *f = ricker(f0, t0, 1e3, dt, n), *fd = malloc(n * sizeof *fd), err;
    g3_source src = {0.0, 0.0, 0, 1.0, 0.0};
    g3_problem p;
    g3_result a, b;
    rv_err e;
    size_t i;
    for (i = 0; i < n; i++) {
        /* d/dt of F0(1 − 2x²)e^{−x²}, x = πf0(t − t0) */
        double x = M_PI * f0 * ((double)i * dt - t0);
        fd[i] = 1e3 * M_PI * f0 * (4.0 * x * x * x - 6.0 * x) * exp(-x * x);
    }
    one_load(&p, &hs, 1, &src, 1, f, n, dt, 1.0,
             &rec, 1, 60.0);
    rv_err_clear(&e);
    if (g3_field_solve(&p, &a, &e) != RV_OK) {
        printf("FAIL ground3d convention: %s\n", e.msg);
        return;
    }
    p.loads = fd;
    p.rates = 1;
    if (g3_field_solve(&p, &b, &e) != RV_OK) {
        printf("FAIL ground3d convention (rates): %s\n", e.msg);
        g3_result_free(&a);
        return;
    }
    err = rel_l2(b.vz, a.vz, a.n_t);
    /* 1e-6: what tells the two apart is the history's value at its start
       (1e-12 of its peak: the rate's transform has it as a boundary term)
       and its spectrum beyond the band (1e-9); measured 1e-9.  A sign
       error would give 100 % */
    CHECK("ground3d: e^{+i omega t}: a force's history and its rate give the same velocity "
          "(1e-6)", a.n_t == b.n_t && err < 1e-6, "relative L2 %.3g", err);
    g3_result_free(&a);
    g3_result_free(&b);
    free(f);
    free(fd);
}


/*
 * The unit response: the Green's functions written to a file and read back
 * give the run's own result exactly (same window: the same numbers); a
 * response made for a wider window (a farther receiver, a longer passage)
 * gives it to the accuracy of the tables (their grid and wavenumber
 * sampling differ); a response that does not hold the run's
 * window is refused.
 */
static void test_response(void)
{
    double *f = ricker(8.0, 0.2, 1e3, SMALL_DT, SMALL_N);
    g3_source src[2] = {{0.75, 0.0, 0, 1.0, 0.0}, {-0.75, 0.6, 0, 1.0, 0.1}};
    g3_point rec[2] = {{4.0, 0.0}, {12.0, 0.0}}, wide_rec[3] = {{2.0, 0.0}, {4.0, 0.0},
                                                                 {30.0, 0.0}};
    g3_problem p, wide;
    g3_window w, ww;
    g3_response resp, back;
    g3_result r0, r1, r2, r3;
    rv_err e;
    FILE *tmp = tmpfile();
    int rc_read, rc_far;
    memset(&resp, 0, sizeof resp);
    small_problem(&p, f, src, 2, rec, 2);
    rv_err_clear(&e);
    g3_field_solve(&p, &r0, &e);
    /* the run's own window, through a file */
    g3_field_window(&p, &w, &e);
    g3_bank_compute(&p, &w, &resp.bank, &e);
    resp.key = strdup("test");
    g3_response_write(&resp, tmp, &e);
    rewind(tmp);
    rc_read = g3_response_read(tmp, "tmp", &back, &e);
    fclose(tmp);
    CHECK("ground3d: a unit response reads back", rc_read == RV_OK, "%s", e.msg);
    p.bank = &back.bank;
    g3_field_solve(&p, &r1, &e);
    {
        double worst = 0.0;
        size_t i;
        for (i = 0; i < r0.n_t * r0.n_rec && r1.n_t == r0.n_t; i++)
            worst = fmax(worst, fabs(r1.vz[i] - r0.vz[i]) + fabs(r1.vx[i] - r0.vx[i]));
        CHECK("ground3d: the run's own Green's functions from a file give its result "
              "exactly", r1.n_t == r0.n_t && worst == 0.0, "difference %.3g", worst);
    }
    /* a wider window */
    wide = p;
    wide.rec = wide_rec;
    wide.n_rec = 3;
    wide.duration = 3.0;
    wide.bank = NULL;
    g3_field_window(&wide, &ww, &e);
    g3_response_free(&resp);
    g3_bank_compute(&wide, &ww, &resp.bank, &e);
    p.bank = &resp.bank;
    g3_field_solve(&p, &r2, &e);
    {
        size_t j, m = r0.n_t < r2.n_t ? r0.n_t : r2.n_t;
        double worst = 0.0;
        for (j = 0; j < 2; j++)
            worst = fmax(worst, rel_l2(r2.vz + j * r2.n_t, r0.vz + j * r0.n_t, m));
        /* Not closer than the tables' own accuracy where the run's farthest
           receiver is at the edge of its distance range: the wavenumber
           step π/(2 r_max) puts images of the field at 4 r_max, 0.4 % of
           the 12 m receiver's here (a long-window, finer run agrees with the
           wide tables to 0.2 % and with the run's own to 0.5 %). */
        CHECK("ground3d: Green's functions of a wider window (a farther receiver, a longer "
              "passage) give the run's result within 1 %", worst <= 1e-2,
              "relative L2 %.3g", worst);
        NOTE("unit response of a wider window: relative L2 %.2e", worst);
    }
    /* a window that does not hold the run's: the narrow one for the wide run */
    g3_field_window(&p, &w, &e);
    g3_response_free(&resp);
    g3_bank_compute(&p, &w, &resp.bank, &e);
    wide.bank = &resp.bank;
    rv_err_clear(&e);
    rc_far = g3_field_solve(&wide, &r3, &e);
    CHECK("ground3d: a unit response that does not cover the run's distances and window "
          "is refused", rc_far == RV_EINPUT && strstr(e.msg, "unit response"), "rc %d: %s",
          rc_far, e.msg);
    g3_result_free(&r0);
    g3_result_free(&r1);
    g3_result_free(&r2);
    g3_result_free(&r3);
    g3_response_free(&resp);
    g3_response_free(&back);
    free(f);
}

/*
 * The accuracy ground2d's defaults give on the reference layers (the
 * section of Zakeri et al., undamped as the spectral-element peer they
 * were compared with, the subgrade's E as from_support gives for
 * 50 MN/m) under a 30 Hz Ricker line load at the five default receivers:
 * against this stage's wavenumber integration of a 240 m line of point
 * forces, its plane-strain limit (test_line_load_layered: 0.13 % at a
 * fine mesh), an independent method.  docs/ground2d.md states the figure.
 */
static void test_ground2d_defaults_layered(void)
{
    static const char yaml[] =
        "name: layered\n"
        "ground:\n"
        "  layers: [{name: ballast, thickness: 0.35 m, E: 200 MPa, nu: 0.3, rho: 1800, "
        "damping: 0}, {name: sub-ballast, thickness: 0.15 m, E: 150 MPa, nu: 0.3, rho: 1900, "
        "damping: 0}, {name: subgrade, thickness: 1 m, E: 67.26 MPa, nu: 0.35, rho: 1900, "
        "damping: 0}, {name: soil, thickness: auto, E: 94.4 MPa, nu: 0.3, rho: 1800, "
        "damping: 0}]\n"
        "  duration: 0.35 s\n";
    const rv_layer *L2 = reference_layers;
    /* 0.35 s: the line's ends (120 m at the soil's c_p, 265 m/s: 0.45 s)
       are not heard; 2.5e-4 s: 67 samples a period at 60 Hz, so linear
       interpolation at ground2d's times costs < 3e-4; forces 1 m apart:
       the line's aliased terms decay as e^{−2πx/s}, 7e-9 at 3 m (0.5 m
       gives the same figures). */
    const double f0 = 30.0, t0 = 0.05, dur = 0.35, dt3 = 2.5e-4, s = 1.0, Y = 120.0;
    const size_t n3 = (size_t)(dur / dt3) + 1, n_src = (size_t)(2.0 * Y / s) + 1;
    g3_layer L3[4];
    g3_point rec3[16];
    g3_problem p;
    g3_result r;
    rv_err e;
    defaults_run d;
    g3_source *src = malloc(n_src * sizeof *src);
    double *fs = malloc(n3 * sizeof *fs), f00, worst = 0.0;
    size_t j, k;
    memset(&r, 0, sizeof r);
    rv_err_clear(&e);
    if (!src || !fs || run_defaults(yaml, NULL, f0, t0, dur, &d)) {
        free(src);
        free(fs);
        return;
    }
    undamped_g3_layers(L2, 4, L3);
    /* The same line load, F(t) − F(0) N/m: point forces of s·(F − F(0))
       every s along the track. */
    f00 = defaults_ricker(f0, t0, 0.0);
    for (k = 0; k < n3; k++)
        fs[k] = defaults_ricker(f0, t0, (double)k * dt3) - f00;
    line_of_forces(src, n_src, Y, s);
    for (j = 0; j < d.n_rec && j < 16; j++) {
        rec3[j].x = d.x[j];
        rec3[j].y = 0.0;
    }
    /* a 1 s window to 100 Hz: 1.5 s to 120 Hz changes the figures by
       1e-4 at most (measured), so the truth is converged well below the
       1 % checked */
    one_load(&p, L3, 4, src, n_src, fs, n3, dt3, 1.0, rec3, j, 100.0);
    if (g3_field_solve(&p, &r, &e) != RV_OK) {
        printf("FAIL ground3d line load for ground2d's defaults: %s\n", e.msg);
        goto done;
    }
    for (j = 0; j < d.n_rec && j < r.n_rec; j++) {
        double nz = 0.0, dz = 0.0, nx = 0.0, dx = 0.0;
        for (k = 0; k < d.n; k++) {
            double t = (double)k * d.dt, w, bz, bx;
            size_t i = (size_t)(t / r.dt);
            if (i + 1 >= r.n_t)
                break;
            w = t / r.dt - (double)i;
            bz = (1.0 - w) * r.vz[j * r.n_t + i] + w * r.vz[j * r.n_t + i + 1];
            bx = (1.0 - w) * r.vx[j * r.n_t + i] + w * r.vx[j * r.n_t + i + 1];
            nz += (d.vz[j * d.n + k] - bz) * (d.vz[j * d.n + k] - bz);
            dz += bz * bz;
            nx += (d.vx[j * d.n + k] - bx) * (d.vx[j * d.n + k] - bx);
            dx += bx * bx;
        }
        NOTE("ground2d's defaults on the reference layers, 30 Hz Ricker, at %g m: relative "
             "L2 vz %.4f, vx %.4f", d.x[j], sqrt(nz / dz), sqrt(nx / dx));
        worst = fmax(worst, fmax(sqrt(nz / dz), sqrt(nx / dx)));
    }
    NOTE("ground2d's defaults on the reference layers: dt %.3g s, h %.3g m, %g x %g m, %d DOFs",
         d.dt, d.h, d.width, d.depth, d.dofs);
    /* 1 %: what the docs claim for the defaults */
    CHECK("ground2d at its defaults on the reference layers (30 Hz Ricker) is the wavenumber "
          "integration's plane-strain limit within 1 % (L2, vz and vx, every default receiver)",
          worst <= 0.01, "worst %.4f", worst);
done:
    g3_result_free(&r);
    defaults_free(&d);
    free(src);
    free(fs);
}

int main(void)
{
    test_kernel();
    test_static();
    test_lamb3d();
    test_line_load();
    test_line_load_layered();
    test_ground2d_defaults_layered();
    test_dispersion();
    test_moving_load();
    test_reciprocity();
    test_convention();
    test_response();
    return check_exit();
}
