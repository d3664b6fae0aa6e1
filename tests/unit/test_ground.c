/*
 * ground2d verification (issue 3): the subgrade modulus formula against the
 * classical flexible-square factor, absorbing boundaries against a much
 * larger domain, linearity, and convergence with mesh and time step.
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "g2_model.h"
#include "g2_run.h"
#include "g2_defaults.h"
#include "lamb2d.h"
#include "rv_fft.h"
#include "rv_tree.h"

/* A Ricker pulse line load (N/m), f0 peak frequency, t0 delay. */
static void ricker(double *q, size_t n, double dt, double f0, double t0, double amp)
{
    size_t k;
    for (k = 0; k < n; k++) {
        double a = M_PI * f0 * ((double)k * dt - t0);
        q[k] = amp * (1.0 - 2.0 * a * a) * exp(-a * a);
    }
}

typedef struct run_out {
    size_t n;
    double *vz, *vx;
} run_out;

/* Homogeneous (or layered) ground, receivers at xs, Ricker load. */
static int footprint_case;   /* RV_GROUND_FOOTPRINT_* of the next run_case */

static void run_case(const rv_layer *layers, size_t nl, double width, double depth,
                     double h, int order, int scheme, int boundary, double dt,
                     double duration, double amp, const double *xs, size_t nr,
                     run_out *out)
{
    g2_model m;
    g2_mesh_opts o;
    g2_receiver rec[8];
    g2_probe probe;
    rv_err e;
    size_t j, n;
    double *q;
    memset(&o, 0, sizeof o);
    rv_err_clear(&e);
    o.width = width;
    o.depth = depth;
    o.h = h;
    o.order = order;
    o.boundary = boundary;
    o.footprint = footprint_case;
    o.footprint_half = 1.3;
    o.f1 = 5.0;
    o.f2 = 50.0;
    if (g2_model_build(layers, nl, &o, &m, &e) != RV_OK) {
        printf("FAIL ground model: %s\n", e.msg);
        exit(1);
    }
    if (scheme == G2_SCHEME_EXPLICIT && dt > 0.9 * m.dt_stable)
        dt = 0.9 * m.dt_stable;
    n = (size_t)(duration / dt) + 1;
    q = malloc(n * sizeof *q);
    ricker(q, n, dt, 20.0, 0.06, amp);
    for (j = 0; j < nr; j++)
        g2_receiver_at(&m, xs[j], &rec[j], &e);
    out->n = n;
    out->vz = malloc(nr * n * sizeof *out->vz);
    out->vx = malloc(nr * n * sizeof *out->vx);
    memset(&probe, 0, sizeof probe);
    probe.rec = rec;
    probe.n_rec = nr;
    probe.vz = out->vz;
    probe.vx = out->vx;
    if (g2_model_run(&m, scheme, dt, n, q, &probe, 0, &e)) {
        printf("FAIL ground run: %s\n", e.msg);
        exit(1);
    }
    free(q);
    g2_model_free(&m);
}

static void run_free(run_out *o)
{
    free(o->vz);
    free(o->vx);
}

/* Relative L2 difference of a from b (same length). */
static double peak(const double *a, size_t n)
{
    double p = 0.0;
    size_t k;
    for (k = 0; k < n; k++)
        if (fabs(a[k]) > p)
            p = fabs(a[k]);
    return p;
}

static const rv_layer soil = {"soil", NAN, 94.4e6, 0.3, 1800.0, 0.0};

static void subgrade_formula(void)
{
    double Is, E;
    /* Flexible square at its centre on a deep layer: settlement
       S = 1.12·q·B·(1 − ν²)/E (Timoshenko & Goodier; Bowles Table 5-2:
       I1 = 0.561 at the corner, four corners at the centre). */
    E = rv_ground_subgrade_modulus(1.0, 0.0, 1.0, 1.0, 1e6, 1.0, &Is);
    CHECK("subgrade: Steinbrenner factor of a deep square is 0.561", fabs(Is - 0.561) < 0.001,
          "Is = %.5f", Is);
    CHECK_REL("subgrade: E = k·B'·(1−ν²)·4·Is/A for a 1 m square", E, 0.5 * 4.0 * 0.5615, 0.002);
    E = rv_ground_subgrade_modulus(50e6, 0.35, 1.3, 0.3, 10.0, 1.0, &Is);
    NOTE("subgrade modulus for k = 50 MN/m, half sleeper 1.3 x 0.3 m, H = 10 m: "
         "Is = %.4f, E = %.2f MPa", Is, E / 1e6);
    CHECK("subgrade: E is proportional to k", fabs(rv_ground_subgrade_modulus(200e6, 0.35, 1.3, 0.3,
          10.0, 1.0, NULL) / E - 4.0) < 1e-12, "not proportional");
}

static void boundaries(void)
{
    const double xs[3] = {3.0, 6.0, 10.0};
    run_out small, large;
    size_t j;
    int b;
    for (b = 0; b < 2; b++) {
        const char *name = b ? "viscous-spring" : "Lysmer";
        double worst = 0.0, worst_ppv = 0.0;
        char label[160];
        /* 25 m domain against a 70 m one: nothing returns from the large
           domain's boundaries to the receivers within 0.4 s (a P wave needs
           (70 + 60) m / 266 m/s = 0.49 s). */
        run_case(&soil, 1, 25.0, 25.0, 1.9, 4, G2_SCHEME_IMPLICIT, b, 5e-4, 0.4, 1.0,
                 xs, 3, &small);
        run_case(&soil, 1, 70.0, 70.0, 1.9, 4, G2_SCHEME_IMPLICIT, b, 5e-4, 0.4, 1.0,
                 xs, 3, &large);
        for (j = 0; j < 3; j++) {
            double d = check_rel_l2(small.vz + j * small.n, large.vz + j * large.n, small.n);
            double p = fabs(peak(small.vz + j * small.n, small.n) /
                            peak(large.vz + j * large.n, large.n) - 1.0);
            if (d > worst)
                worst = d;
            if (p > worst_ppv)
                worst_ppv = p;
        }
        NOTE("%s boundaries 15 m beyond the farthest receiver, against a 70 m domain: "
             "peak vz differs by %.4f, whole record (0.4 s) by %.4f relative L2 "
             "(worst of 3, 6, 10 m)", name, worst_ppv, worst);
        /* The peak is the direct wave: the boundaries must not touch it. */
        snprintf(label, sizeof label, "absorbing boundaries (%s): peak velocities "
                 "within 1 %% of a much larger domain", name);
        CHECK(label, worst_ppv < 0.01, "%.4f", worst_ppv);
        /* Over the whole record: dashpots absorb body waves at normal
           incidence exactly, but reflect part of the Rayleigh wave and of
           oblique waves, which come back after the peak. */
        snprintf(label, sizeof label, "absorbing boundaries (%s): whole record "
                 "within 20 %% (relative L2) of a much larger domain", name);
        CHECK(label, worst < 0.20, "relative L2 %.4f", worst);
        run_free(&small);
        run_free(&large);
    }
}

static void linearity_and_convergence(void)
{
    const double xs[3] = {3.0, 6.0, 10.0};
    run_out a, b, fine, fdt, ex;
    size_t j, k;
    double lin = 0.0, dmesh = 0.0, ddt = 0.0, dex = 0.0;
    run_case(&soil, 1, 25.0, 25.0, 1.9, 4, G2_SCHEME_IMPLICIT, 0, 5e-4, 0.3, 1.0, xs, 3, &a);
    run_case(&soil, 1, 25.0, 25.0, 1.9, 4, G2_SCHEME_IMPLICIT, 0, 5e-4, 0.3, 2.0, xs, 3, &b);
    for (k = 0; k < 3 * a.n; k++) {
        double d = fabs(b.vz[k] - 2.0 * a.vz[k]);
        if (d > lin)
            lin = d;
    }
    lin /= peak(a.vz, 3 * a.n);
    CHECK("linearity: twice the load gives twice the velocity (to round-off)", lin < 1e-10,
          "max difference %.3g of the peak", lin);
    run_case(&soil, 1, 25.0, 25.0, 0.95, 4, G2_SCHEME_IMPLICIT, 0, 5e-4, 0.3, 1.0, xs, 3, &fine);
    run_case(&soil, 1, 25.0, 25.0, 1.9, 4, G2_SCHEME_IMPLICIT, 0, 2.5e-4, 0.3, 1.0, xs, 3, &fdt);
    run_case(&soil, 1, 25.0, 25.0, 1.9, 4, G2_SCHEME_EXPLICIT, 0, 1.0, 0.3, 1.0, xs, 3, &ex);
    for (j = 0; j < 3; j++) {
        double d1 = check_rel_l2(a.vz + j * a.n, fine.vz + j * fine.n, a.n);
        double d3 = fabs(peak(ex.vz + j * ex.n, ex.n) / peak(a.vz + j * a.n, a.n) - 1.0);
        double d2 = 0.0, den = 0.0;
        for (k = 0; k < a.n; k++) {
            /* fdt has twice the samples: compare at the common times */
            double x = fdt.vz[j * fdt.n + 2 * k], y = a.vz[j * a.n + k];
            d2 += (x - y) * (x - y);
            den += x * x;
        }
        d2 = sqrt(d2 / den);
        if (d1 > dmesh)
            dmesh = d1;
        if (d2 > ddt)
            ddt = d2;
        if (d3 > dex)
            dex = d3;
    }
    NOTE("convergence (20 Hz Ricker, order 4, 6 points per wavelength at 50 Hz): "
         "halving h changes vz by %.4f (rel. L2), halving dt by %.4f; explicit vs "
         "implicit peak %.4f", dmesh, ddt, dex);
    CHECK("convergence: halving the element size changes the velocities < 2 % (L2)",
          dmesh < 0.02, "%.4f", dmesh);
    CHECK("convergence: halving the time step changes the velocities < 2 % (L2)",
          ddt < 0.02, "%.4f", ddt);
    CHECK("explicit and implicit schemes agree on the peaks within 2 %", dex < 0.02,
          "%.4f", dex);
    run_free(&a);
    run_free(&b);
    run_free(&fine);
    run_free(&fdt);
    run_free(&ex);
}

/*
 * Far from the load the field is the Rayleigh wave, and a strip load of
 * half width b is the point load filtered by sin(kb)/(kb), k = ω/c_R (the
 * strip's wavenumber transform).  Apply that filter to a point-load record.
 */
static double strip_filtered_peak(const double *v, size_t n, double dt, double b,
                                  double cr)
{
    size_t m = rv_fft_size(4 * n), k;
    double *re = calloc(m, sizeof *re), *im = calloc(m, sizeof *im), p = 0.0;
    memcpy(re, v, n * sizeof *re);
    rv_fft(re, im, m, 0);
    for (k = 1; k < m; k++) {
        double f = (double)(k <= m / 2 ? k : m - k) / ((double)m * dt);
        double a = 2.0 * M_PI * f * b / cr, g = sin(a) / a;
        re[k] *= g;
        im[k] *= g;
    }
    rv_fft(re, im, m, 1);
    for (k = 0; k < n; k++)
        if (fabs(re[k] / (double)m) > p)
            p = fabs(re[k] / (double)m);
    free(re);
    free(im);
    return p;
}

/*
 * The sleeper footprint spreads the same line load over 0 <= x <= 1.3 m:
 * the total force is unchanged, and the far field is the point load's
 * filtered by the strip.
 */
static void footprint(void)
{
    const double xs[3] = {3.0, 10.0, 20.0};
    g2_model m;
    g2_mesh_opts o;
    rv_err e;
    run_out pt, sl;
    double total = 0.0, r3, r20;
    int i;
    memset(&o, 0, sizeof o);
    o.width = 25.0;
    o.depth = 25.0;
    o.h = 1.9;
    o.order = 4;
    o.footprint = RV_GROUND_FOOTPRINT_SLEEPER;
    o.footprint_half = 1.3;
    o.f1 = 5.0;
    o.f2 = 50.0;
    if (g2_model_build(&soil, 1, &o, &m, &e) != RV_OK) {
        printf("FAIL footprint model: %s\n", e.msg);
        exit(1);
    }
    for (i = 0; i < m.n_dof; i++)
        total += m.load[i];
    CHECK("footprint: the spread load totals half the unit line load (half model)",
          fabs(total - 0.5) < 1e-12, "total %.15g", total);
    g2_model_free(&m);
    footprint_case = RV_GROUND_FOOTPRINT_POINT;
    run_case(&soil, 1, 40.0, 40.0, 1.9, 4, G2_SCHEME_IMPLICIT, 0, 5e-4, 0.3, 1.0, xs, 3, &pt);
    footprint_case = RV_GROUND_FOOTPRINT_SLEEPER;
    run_case(&soil, 1, 40.0, 40.0, 1.9, 4, G2_SCHEME_IMPLICIT, 0, 5e-4, 0.3, 1.0, xs, 3, &sl);
    footprint_case = RV_GROUND_FOOTPRINT_POINT;
    r3 = peak(sl.vz, sl.n) / peak(pt.vz, pt.n);
    r20 = peak(sl.vz + 2 * sl.n, sl.n) / peak(pt.vz + 2 * pt.n, pt.n);
    {
        /* c_R of the soil (ν = 0.3): 0.9274·c_s */
        double cs = sqrt(94.4e6 / 2.6 / 1800.0), pred;
        pred = strip_filtered_peak(pt.vz + 2 * pt.n, pt.n, 5e-4, 1.3, 0.9274 * cs) /
               peak(pt.vz + 2 * pt.n, pt.n);
        NOTE("footprint 2.6 m vs point, 20 Hz Ricker: peak vz ratio %.4f at 3 m, %.4f "
             "at 20 m; the strip filter sin(kb)/kb predicts %.4f at 20 m", r3, r20, pred);
        /* Body waves still contribute a little at 20 m (3 wavelengths
           out); measured 0.4 %: 2 %. */
        CHECK("footprint: far field equals the point load filtered by the strip "
              "(within 2 %)", fabs(r20 / pred - 1.0) < 0.02, "ratio %.4f, predicted %.4f",
              r20, pred);
    }
    CHECK("footprint: spreading lowers the peaks", r3 < 1.0 && r20 < 1.0,
          "ratio %.4f at 3 m, %.4f at 20 m", r3, r20);
    run_free(&pt);
    run_free(&sl);
}

/*
 * The explicit scheme's matrix-free kernel against the assembled matrices:
 * K u + Kβ v for random u, v on a layered, damped mesh of every order.
 * Both sum the same products in another order, so they agree to
 * round-off (1e-12 of the largest force); a wrong index or weight gives
 * O(1) differences.
 */
static void matrix_free(void)
{
    static const rv_layer two[2] = {{"top", 2.0, 60e6, 0.35, 1900.0, 0.03},
                                    {"soil", NAN, 94.4e6, 0.3, 1800.0, 0.02}};
    int order;
    for (order = 1; order <= 6; order++) {
        g2_model m;
        g2_mesh_opts o;
        rv_err e;
        double *u, *v, *r1, *r2, *r3, *r4, worst = 0.0, big = 0.0, worst_b = 0.0,
               big_b = 0.0;
        int i;
        char name[128];
        memset(&o, 0, sizeof o);
        o.width = 12.0;
        o.depth = 9.0;
        o.h = 0.6 * order;
        o.order = order;
        o.footprint = RV_GROUND_FOOTPRINT_SLEEPER;
        o.footprint_half = 1.3;
        o.f1 = 5.0;
        o.f2 = 50.0;
        if (g2_model_build(two, 2, &o, &m, &e) != RV_OK) {
            printf("FAIL matrix-free model: %s\n", e.msg);
            exit(1);
        }
        u = malloc((size_t)m.n_dof * sizeof *u);
        v = malloc((size_t)m.n_dof * sizeof *v);
        r1 = calloc((size_t)m.n_dof, sizeof *r1);
        r2 = calloc((size_t)m.n_dof, sizeof *r2);
        r3 = calloc((size_t)m.n_dof, sizeof *r3);
        r4 = calloc((size_t)m.n_dof, sizeof *r4);
        srand(7);
        for (i = 0; i < m.n_dof; i++) {
            u[i] = (double)rand() / RAND_MAX - 0.5;
            v[i] = (double)rand() / RAND_MAX - 0.5;
        }
        rv_csc_gemv_add(&m.K, u, r1);
        rv_csc_gemv_add(&m.Kb, v, r1);
        g2_model_internal_force(&m, u, v, r2);
        /* the implicit scheme's use: Kβ v alone (u NULL) */
        rv_csc_gemv_add(&m.Kb, v, r3);
        g2_model_internal_force(&m, NULL, v, r4);
        for (i = 0; i < m.n_dof; i++) {
            double d = fabs(r1[i] + r2[i]), db = fabs(r3[i] + r4[i]);
            if (d > worst)
                worst = d;
            if (db > worst_b)
                worst_b = db;
            if (fabs(r1[i]) > big)
                big = fabs(r1[i]);
            if (fabs(r3[i]) > big_b)
                big_b = fabs(r3[i]);
        }
        snprintf(name, sizeof name, "matrix-free K u + Kb v equals the assembled "
                 "matrices, order %d (layered, damped)", order);
        CHECK(name, worst <= 1e-12 * big, "worst %.3g of %.3g", worst, big);
        snprintf(name, sizeof name, "matrix-free Kb v alone equals the assembled Kb, "
                 "order %d", order);
        CHECK(name, big_b > 0.0 && worst_b <= 1e-12 * big_b, "worst %.3g of %.3g",
              worst_b, big_b);
        free(r3);
        free(r4);
        free(u);
        free(v);
        free(r1);
        free(r2);
        g2_model_free(&m);
    }
}



static const char lamb_case[] =
    "name: lamb\n"
    "ground:\n"
    "  layers: [{name: half-space, thickness: auto, E: 94.4 MPa, nu: 0.3, rho: 1800,"
    " damping: 0}]\n"
    "  receivers: [3 m, 6 m, 10 m]\n"
    "  duration: 0.3 s\n";

/*
 * Lamb's problem at the defaults: the 20 Hz Ricker line load of test_lamb
 * on the half-space, with only the layers, receivers and window given —
 * domain, element size and time step are ground2d's own.  Against the
 * closed form (lamb2d.c).  worst: the largest relative L2 error of vz and
 * vx at 3, 6, 10 m.
 */
static int lamb_at(const char *const *sets, double *worst, defaults_run *d)
{
    const double rho = 1800.0, E = 94.4e6, nu = 0.3;
    const double mu = E / (2 * (1 + nu)), lam = E * nu / ((1 + nu) * (1 - 2 * nu));
    lamb2d_problem p;
    double *rz, *rx;
    size_t j;
    if (run_defaults(lamb_case, sets, 20.0, 0.06, 0.3, d))
        return -1;
    p.rho = rho;
    p.cs = sqrt(mu / rho);
    p.cp = sqrt((lam + 2 * mu) / rho);
    p.f0 = 20.0;
    p.t0 = 0.06;
    p.F0 = 1.0;
    rz = malloc(d->n * sizeof *rz);
    rx = malloc(d->n * sizeof *rx);
    *worst = 0.0;
    for (j = 0; j < d->n_rec; j++) {
        static const double xs[3] = {3.0, 6.0, 10.0};
        double ez, ex;
        lamb2d_surface_velocity(&p, xs[j], d->dt, d->n, rz, rx);
        ez = check_rel_l2(d->vz + j * d->n, rz, d->n);
        ex = check_rel_l2(d->vx + j * d->n, rx, d->n);
        NOTE("  Lamb at %g m: L2 vz %.4f vx %.4f", xs[j], ez, ex);
        *worst = fmax(*worst, fmax(ez, ex));
    }
    free(rz);
    free(rx);
    return 0;
}

/* `test_ground survey`: the Lamb error of candidate defaults. */
static void defaults_survey(void)
{
    static const char *const v[][4] = {
        {NULL},
        {"ground.steps_per_period=80", NULL},
        {"ground.width=40", NULL},
        {"ground.width=40", "ground.steps_per_period=80", NULL},
        {"ground.scheme=explicit", NULL},
        {"ground.scheme=explicit", "ground.width=40", NULL},
        {"ground.width=40", "ground.depth=25", "ground.steps_per_period=80", NULL},
        {"ground.width=25", "ground.depth=40", "ground.steps_per_period=80", NULL},
    };
    size_t i;
    for (i = 0; i < sizeof v / sizeof v[0]; i++) {
        defaults_run d;
        double w;
        printf("variant %zu: %s %s %s\n", i, v[i][0] ? v[i][0] : "defaults",
               v[i][0] && v[i][1] ? v[i][1] : "", v[i][0] && v[i][1] && v[i][2] ? v[i][2] : "");
        if (lamb_at(v[i], &w, &d) == 0)
            printf("  worst %.4f  (dt %.3g s, f_max %.4g Hz, h %.3g m, %g x %g m, %d DOFs)\n",
                   w, d.dt, d.f_max, d.h, d.width, d.depth, d.dofs);
        defaults_free(&d);
    }
}


/* The reference section's layers, undamped (as the spectral-element peer
   they were compared with), the subgrade's E as from_support gives for
   50 MN/m; a 30 Hz Ricker; the five default receivers over 0..0.35 s. */
static const char layered_case[] =
    "name: layered\n"
    "ground:\n"
    "  layers: [{name: ballast, thickness: 0.35 m, E: 200 MPa, nu: 0.3, rho: 1800, damping: 0},"
    " {name: sub-ballast, thickness: 0.15 m, E: 150 MPa, nu: 0.3, rho: 1900, damping: 0},"
    " {name: subgrade, thickness: 1 m, E: 67.26 MPa, nu: 0.35, rho: 1900, damping: 0},"
    " {name: soil, thickness: auto, E: 94.4 MPa, nu: 0.3, rho: 1800, damping: 0}]\n"
    "  duration: 0.35 s\n";

/* The worst relative L2 difference of a against b over the receivers at
   b's time step (a's step a multiple k of it... or equal). */
static double worst_against(const defaults_run *a, const defaults_run *b)
{
    size_t j, k, step = (size_t)floor(a->dt / b->dt + 0.5);
    double worst = 0.0;
    if (fabs((double)step * b->dt - a->dt) > 1e-9 * a->dt) {
        /* not commensurate: interpolate b linearly at a's times */
        step = 0;
    }
    for (j = 0; j < a->n_rec; j++) {
        double nz = 0.0, dz = 0.0, nx = 0.0, dx = 0.0;
        for (k = 0; k < a->n; k++) {
            double t = (double)k * a->dt, bz, bx;
            size_t i = (size_t)(t / b->dt);
            double w = t / b->dt - (double)i;
            if (i + 1 >= b->n)
                break;
            bz = (1.0 - w) * b->vz[j * b->n + i] + w * b->vz[j * b->n + i + 1];
            bx = (1.0 - w) * b->vx[j * b->n + i] + w * b->vx[j * b->n + i + 1];
            nz += (a->vz[j * a->n + k] - bz) * (a->vz[j * a->n + k] - bz);
            dz += bz * bz;
            nx += (a->vx[j * a->n + k] - bx) * (a->vx[j * a->n + k] - bx);
            dx += bx * bx;
        }
        NOTE("  receiver %zu: L2 vz %.4f vx %.4f", j, sqrt(nz / dz), sqrt(nx / dx));
        worst = fmax(worst, fmax(sqrt(nz / dz), sqrt(nx / dx)));
    }
    return worst;
}

static void layered_survey(void)
{
    static const char *const ref[] = {"ground.width=60", "ground.depth=50",
                                      "ground.mesh.max_frequency=80", "ground.steps_per_period=160",
                                      NULL};
    static const char *const v[][5] = {
        {NULL},
        {"ground.steps_per_period=80", NULL},
        {"ground.width=50", "ground.depth=35", "ground.steps_per_period=80", NULL},
        {"ground.width=50", "ground.depth=35", "ground.steps_per_period=80",
         "ground.mesh.frequency_cap=80", NULL},
    };
    defaults_run r;
    size_t i;
    if (run_defaults(layered_case, ref, 30.0, 0.05, 0.35, &r))
        return;
    printf("layered reference: dt %.3g s, h %.3g m, %d DOFs\n", r.dt, r.h, r.dofs);
    for (i = 0; i < sizeof v / sizeof v[0]; i++) {
        defaults_run d;
        printf("layered variant %zu: %s %s %s %s\n", i, v[i][0] ? v[i][0] : "defaults",
               v[i][0] && v[i][1] ? v[i][1] : "", v[i][0] && v[i][1] && v[i][2] ? v[i][2] : "",
               v[i][0] && v[i][1] && v[i][2] && v[i][3] ? v[i][3] : "");
        if (run_defaults(layered_case, v[i], 30.0, 0.05, 0.35, &d) == 0)
            printf("  worst %.4f (dt %.3g s, f_max %.4g Hz, h %.3g m, %g x %g m, %d DOFs)\n",
                   worst_against(&d, &r), d.dt, d.f_max, d.h, d.width, d.depth, d.dofs);
        defaults_free(&d);
    }
    defaults_free(&r);
}


/*
 * The accuracy the defaults give (docs/ground2d.md states it): Lamb's
 * problem with only the half-space, the receivers and the window given,
 * against the closed form, within 1 % relative L2 at 3, 6 and 10 m, both
 * components.  Measured 0.76 % at worst (vx at 3 m); the former defaults
 * (15 m beyond the receivers, 40 steps per period) gave 3.3 %.
 */
static void defaults_accuracy(void)
{
    defaults_run d;
    double worst;
    if (lamb_at(NULL, &worst, &d))
        return;
    NOTE("Lamb's problem at the defaults: worst relative L2 %.4f (dt %.3g s, f_max %.4g Hz, "
         "h %.3g m, %g x %g m, %d DOFs)", worst, d.dt, d.f_max, d.h, d.width, d.depth, d.dofs);
    CHECK("Lamb's problem at ground2d's defaults: vz and vx within 1 % (L2) at 3, 6, 10 m",
          worst <= 0.01, "worst %.4f", worst);
    defaults_free(&d);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "layered") == 0) {
        layered_survey();
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "survey") == 0) {
        defaults_survey();
        return 0;
    }
    matrix_free();
    subgrade_formula();
    footprint();
    boundaries();
    linearity_and_convergence();
    defaults_accuracy();
    return check_exit();
}
