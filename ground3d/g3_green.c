#include "g3_green.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int g3_medium_init(g3_medium *m, const g3_layer *layers, size_t n, double complex omega,
                   rv_err *e)
{
    size_t i;
    memset(m, 0, sizeof *m);
    if (n == 0)
        return rv_fail(e, RV_EINPUT, "a layered ground needs at least one layer");
    m->n = n;
    m->layers = layers;
    m->omega = omega;
    m->mu = malloc(n * sizeof *m->mu);
    m->ks2 = malloc(n * sizeof *m->ks2);
    m->kp2 = malloc(n * sizeof *m->kp2);
    if (!m->mu || !m->ks2 || !m->kp2) {
        g3_medium_free(m);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < n; i++) {
        const g3_layer *l = &layers[i];
        /* Hysteretic: the same loss factor 2ξ·sgn ω on both moduli (with
           e^{+iωt}, stress leads strain for ω > 0); none at ω = 0, where
           a complex frequency −iω_I is only the window's decay. */
        double sgn = creal(omega) > 0.0 ? 1.0 : creal(omega) < 0.0 ? -1.0 : 0.0;
        double complex loss = 1.0 + 2.0 * I * l->damping * sgn;
        double complex mu = l->rho * l->cs * l->cs * loss;
        double complex M = l->rho * l->cp * l->cp * loss;
        m->mu[i] = mu;
        m->ks2[i] = omega * omega * l->rho / mu;
        m->kp2[i] = omega * omega * l->rho / M;
    }
    return RV_OK;
}

void g3_medium_free(g3_medium *m)
{
    if (!m)
        return;
    free(m->mu);
    free(m->ks2);
    free(m->kp2);
    m->mu = m->ks2 = m->kp2 = NULL;
    m->n = 0;
}

/* e^z − 1 without the cancellation of cexp(z) − 1 for small z. */
static double complex cexpm1_(double complex z)
{
    /* e^{x+iy} − 1 = (e^x − 1)·cos y + (cos y − 1) + i·e^x·sin y, with
       cos y − 1 = −2 sin²(y/2) and sin y = 2 sin(y/2) cos(y/2): one
       sine–cosine pair (the compiler fuses them) and one expm1. */
    double x = creal(z), y = cimag(z), sh = sin(0.5 * y), ch = cos(0.5 * y);
    double em = expm1(x), cm = -2.0 * sh * sh, sy = 2.0 * sh * ch;
    return em * (1.0 + cm) + cm + I * (1.0 + em) * sy;
}

/* e^{−z} and (1 − e^{−2z})/2 for Re z ≥ 0, from one exponential: the
   second without cancellation at small z. */
static void exp_pair(double complex z, double complex *e, double complex *half_1me2)
{
    if (creal(z) > 1.0) {
        *e = cexp(-z);
        *half_1me2 = 0.5 * (1.0 - *e * *e);
    } else {
        double complex m = cexpm1_(-z);   /* e^{−z} − 1 */
        *e = 1.0 + m;
        *half_1me2 = -0.5 * m * (m + 2.0);
    }
}

/* 1/z as conj(z)/|z|²: C's complex division guards against overflow at
   every call (libgcc's __divdc3, a third of the kernel's time); the
   magnitudes here (stiffnesses ~μk, 1e4–1e12) are far from its limits. */
static inline double complex crecip(double complex z)
{
    double x = creal(z), y = cimag(z), n = 1.0 / (x * x + y * y);
    return x * n - I * (y * n);
}

/* Vertical wavenumber ratios p = √(1 − k_p²/k²), s = √(1 − k_s²/k²) with
   Re ≥ 0 (waves that decay or leave downward), and a = k_p²/k², b = k_s²/k². */
typedef struct ratios {
    double complex a, b, p, s, delta;   /* delta = 1 − ps */
} ratios;

static ratios ratios_of(const g3_medium *m, size_t i, double k)
{
    ratios q;
    double k2 = k * k;
    double complex ps;
    q.a = m->kp2[i] / k2;
    q.b = m->ks2[i] / k2;
    q.p = csqrt(1.0 - q.a);
    q.s = csqrt(1.0 - q.b);
    ps = q.p * q.s;
    /* 1 − ps cancels at large k: (1 − ps)(1 + ps) = a + b − ab. */
    q.delta = creal(ps) > 0.0 ? (q.a + q.b - q.a * q.b) * crecip(1.0 + ps) : 1.0 - ps;
    return q;
}

/*
 * The P-SV stiffness of layer i (thickness h) at wavenumber k, DOFs [top ũ_r,
 * top ũ_z, bottom ũ_r, bottom ũ_z]:
 *     | k11  k12  k13  k14 |
 *     | k12  k22 −k14  k24 |
 *     | k13 −k14  k11 −k12 |
 *     | k14  k24 −k12  k22 |
 * in the classical form's numerators and denominator multiplied by
 * e^{−(p+s)kh}, with E_p − E_s, 1 − ps and 1 − e^{−2x} evaluated without
 * cancellation (Kausel & Roësset 1981; the rearrangement keeps 1e-12 at
 * k ≫ k_s and at kh ≪ 1, where the plain stable form loses 1e-5).
 */
static void layer_matrix(const g3_medium *m, size_t i, double k, double complex K[4][4])
{
    ratios q = ratios_of(m, i, k);
    double kh = k * m->layers[i].thickness;
    double complex mu = m->mu[i], p = q.p, s = q.s, d = q.delta, b = q.b;
    double complex Ep, Es, sp, ss, dE;
    exp_pair(kh * p, &Ep, &sp);
    exp_pair(kh * s, &Es, &ss);
    dE = Es * cexpm1_(-kh * (q.b - q.a) * crecip(p + s));   /* E_p − E_s */
    double complex cp = 1.0 - sp, cs = 1.0 - ss, EE = Ep * Es;
    double complex ips = crecip(p * s);
    double complex D = -dE * dE + (d * d * ips) * sp * ss;
    double complex S1 = mu * k * b, S2 = mu * k * (2.0 - b);
    double complex S1D = S1 * crecip(D), S1sD = S1D * ips * p, S1pD = S1D * ips * s;
    double complex k11 = S1sD * (0.5 * dE * (Ep + Es) + d * sp * cs);
    double complex k22 = S1pD * (-0.5 * dE * (Ep + Es) + d * cp * ss);
    double complex k12 = S1D * (-0.5 * dE * dE - d * sp * ss) + S2;
    double complex k13 = S1sD * (-0.5 * dE * (1.0 + EE) - d * sp * Es);
    double complex k14 = -0.5 * S1D * dE * (1.0 - EE);
    double complex k24 = S1pD * (0.5 * dE * (1.0 + EE) - d * ss * Ep);
    K[0][0] = k11; K[0][1] = k12;  K[0][2] = k13;  K[0][3] = k14;
    K[1][0] = k12; K[1][1] = k22;  K[1][2] = -k14; K[1][3] = k24;
    K[2][0] = k13; K[2][1] = -k14; K[2][2] = k11;  K[2][3] = -k12;
    K[3][0] = k14; K[3][1] = k24;  K[3][2] = -k12; K[3][3] = k22;
}

/* The half-space stiffness of layer i at its top, DOFs [ũ_r, ũ_z]:
   2kμ [[c·p, 1 − c], [1 − c, c·s]], c = b/(2(1 − ps)). */
static void halfspace_matrix(const g3_medium *m, size_t i, double k, double complex H[2][2])
{
    ratios q = ratios_of(m, i, k);
    double complex c = 0.5 * q.b * crecip(q.delta), f = 2.0 * k * m->mu[i];
    H[0][0] = f * c * q.p;
    H[0][1] = H[1][0] = f * (1.0 - c);
    H[1][1] = f * c * q.s;
}

void g3_flexibility(const g3_medium *m, double k, double complex *fzz, double complex *frz)
{
    double complex S[2][2], det;
    size_t i;
    halfspace_matrix(m, m->n - 1, k, S);
    /* Condense each layer onto its top: S ← A − B (C + S)⁻¹ Bᵀ. */
    for (i = m->n - 1; i-- > 0;) {
        double complex K[4][4], M00, M01, M11, dm, X00, X01, X11, B[2][2];
        layer_matrix(m, i, k, K);
        M00 = K[2][2] + S[0][0];
        M01 = K[2][3] + S[0][1];
        M11 = K[3][3] + S[1][1];
        dm = crecip(M00 * M11 - M01 * M01);
        /* (C + S)⁻¹, symmetric */
        X00 = M11 * dm;
        X01 = -M01 * dm;
        X11 = M00 * dm;
        B[0][0] = K[0][2];
        B[0][1] = K[0][3];
        B[1][0] = K[1][2];
        B[1][1] = K[1][3];
        {
            /* T = B X; S = A − T Bᵀ */
            double complex T00 = B[0][0] * X00 + B[0][1] * X01;
            double complex T01 = B[0][0] * X01 + B[0][1] * X11;
            double complex T10 = B[1][0] * X00 + B[1][1] * X01;
            double complex T11 = B[1][0] * X01 + B[1][1] * X11;
            S[0][0] = K[0][0] - (T00 * B[0][0] + T01 * B[0][1]);
            S[0][1] = K[0][1] - (T00 * B[1][0] + T01 * B[1][1]);
            S[1][1] = K[1][1] - (T10 * B[1][0] + T11 * B[1][1]);
            S[1][0] = S[0][1];
        }
    }
    det = crecip(S[0][0] * S[1][1] - S[0][1] * S[1][0]);
    *fzz = S[0][0] * det;
    *frz = -S[0][1] * det;
}

void g3_halfspace_flexibility(const g3_medium *m, double k, double complex *fzz,
                              double complex *frz)
{
    ratios q = ratios_of(m, 0, k);
    double complex ks2 = m->ks2[0], mu = m->mu[0];
    double complex np = k * q.p, ns = k * q.s, t = 2.0 * k * k - ks2;
    double complex rayleigh = 4.0 * k * k * np * ns - t * t;
    *fzz = ks2 * np / (mu * rayleigh);
    *frz = -k * (t - 2.0 * np * ns) / (mu * rayleigh);
}

/* ---- Bessel functions ---- */

int g3_bessel_init(g3_bessel *b, double x_max, rv_err *e)
{
    size_t i;
    memset(b, 0, sizeof *b);
    /* Cubic Hermite: error ≤ h⁴/384·max|f⁗| ≤ 1.7e-10 at h = 1/32. */
    b->h = 1.0 / 32.0;
    b->inv_h = 32.0;
    b->x_max = x_max > 1.0 ? x_max : 1.0;
    b->n = (size_t)ceil(b->x_max * b->inv_h) + 1;
    if (b->n > 50000000)
        return rv_fail(e, RV_EIO, "Bessel table of %zu entries: too large", b->n);
    b->node = malloc(3 * (b->n + 1) * sizeof *b->node);
    if (!b->node)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i <= b->n; i++) {
        double x = (double)i * b->h, J0 = j0(x), J1 = j1(x);
        b->node[3 * i] = J0;
        b->node[3 * i + 1] = J1;
        b->node[3 * i + 2] = i == 0 ? 0.5 : J0 - J1 / x;
    }
    b->x_max = (double)b->n * b->h;
    return RV_OK;
}

void g3_bessel_free(g3_bessel *b)
{
    if (!b)
        return;
    free(b->node);
    memset(b, 0, sizeof *b);
}

void g3_bessel_j01(const g3_bessel *b, double x, double *J0, double *J1)
{
    double u, t, t2, t3, h00, h10, h01, h11;
    const double *a;
    size_t i;
    if (!(x < b->x_max)) {
        *J0 = j0(x);
        *J1 = j1(x);
        return;
    }
    u = x * b->inv_h;
    i = (size_t)u;
    t = u - (double)i;
    t2 = t * t;
    t3 = t2 * t;
    /* Hermite basis, the derivatives' weights scaled by the step */
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    h01 = 3.0 * t2 - 2.0 * t3;
    h10 = (t3 - 2.0 * t2 + t) * b->h;
    h11 = (t3 - t2) * b->h;
    a = b->node + 3 * i;
    /* J0' = −J1, J1' = J0 − J1/x */
    *J0 = h00 * a[0] - h10 * a[1] + h01 * a[3] - h11 * a[4];
    *J1 = h00 * a[1] + h10 * a[2] + h01 * a[4] + h11 * a[5];
}

double g3_bessel_j0(const g3_bessel *b, double x)
{
    double J0, J1;
    g3_bessel_j01(b, x, &J0, &J1);
    return J0;
}

double g3_bessel_j1(const g3_bessel *b, double x)
{
    double J0, J1;
    g3_bessel_j01(b, x, &J0, &J1);
    return J1;
}

double g3_k0(double x)
{
    if (x <= 2.0) {
        /* A&S 9.8.5 with I0 from 9.8.1 */
        double t = x / 3.75, t2 = t * t, y = x * x / 4.0;
        double i0 = 1.0 + t2 * (3.5156229 + t2 * (3.0899424 + t2 * (1.2067492 +
                    t2 * (0.2659732 + t2 * (0.0360768 + t2 * 0.0045813)))));
        return -log(x / 2.0) * i0 - 0.57721566 +
               y * (0.42278420 + y * (0.23069756 + y * (0.03488590 +
               y * (0.00262698 + y * (0.00010750 + y * 0.00000740)))));
    } else {
        /* A&S 9.8.6 */
        double y = 2.0 / x;
        return exp(-x) / sqrt(x) *
               (1.25331414 + y * (-0.07832358 + y * (0.02189568 + y * (-0.01062446 +
                y * (0.00587872 + y * (-0.00251540 + y * 0.00053208))))));
    }
}

/* ---- the transforms ---- */

/* BLAS (Fortran interface: every BLAS has it). */
extern void dgemm_(const char *transa, const char *transb, const int *m, const int *n,
                   const int *k, const double *alpha, const double *a, const int *lda,
                   const double *b, const int *ldb, const double *beta, double *c,
                   const int *ldc);

/*
 * The midpoint sums of several transforms at once, as matrix products:
 *     sz[q·n_r + j] = Σ_i wz_q(k_i) J0(k_i r_j),  sr likewise with wr, J1,
 * for m weight vectors given as columns (real and imaginary parts apart)
 * of wz and wr, n_k × 2m column-major.  The Bessel matrices J(k_i r_j)
 * depend on the grids only, so one evaluation serves all m columns, and
 * the products run at BLAS speed; rows of distances go in chunks of at
 * most 8 MB of matrix.
 */
void g3_workspace_free(g3_workspace *w)
{
    if (!w)
        return;
    free(w->B0);
    free(w->B1);
    free(w->C0);
    free(w->C1);
    free(w->Wz);
    free(w->Wr);
    memset(w, 0, sizeof *w);
}

/* Grow one of the workspace's arrays to n doubles. */
static int grow(double **a, size_t *cap, size_t n)
{
    double *p;
    if (n <= *cap)
        return 0;
    if (!(p = realloc(*a, n * sizeof *p)))
        return -1;
    *a = p;
    *cap = n;
    return 0;
}

static int hankel_sums(const double *kk, size_t n_k, const double *wz, const double *wr,
                       size_t m, double r0, double dr, size_t n_r, const double *r_list,
                       const g3_bessel *b, g3_workspace *ws, double complex *sz,
                       double complex *sr, rv_err *e)
{
    size_t chunk = (size_t)(8u << 20) / (8 * n_k + 1), j0_, jj, i, q;
    double *B0, *B1, *C0, *C1;
    const double one = 1.0, zero = 0.0;
    g3_workspace own;
    int rc = RV_OK;
    if (chunk < 1)
        chunk = 1;
    if (chunk > n_r)
        chunk = n_r;
    if (n_k > (size_t)1 << 30 || 2 * m > (size_t)1 << 30)
        return rv_fail(e, RV_EIO, "transform of %zu wavenumbers and %zu columns: too large",
                       n_k, 2 * m);
    memset(&own, 0, sizeof own);
    if (!ws)
        ws = &own;
    if (grow(&ws->B0, &ws->n_B0, chunk * n_k) || grow(&ws->B1, &ws->n_B1, chunk * n_k) ||
        grow(&ws->C0, &ws->n_C0, chunk * 2 * m) || grow(&ws->C1, &ws->n_C1, chunk * 2 * m)) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    B0 = ws->B0;
    B1 = ws->B1;
    C0 = ws->C0;
    C1 = ws->C1;
    for (j0_ = 0; j0_ < n_r; j0_ += chunk) {
        size_t nc = n_r - j0_ < chunk ? n_r - j0_ : chunk;
        int M_ = (int)nc, N_ = (int)(2 * m), K_ = (int)n_k;
        for (jj = 0; jj < nc; jj++) {
            double r = r_list ? r_list[j0_ + jj] : r0 + (double)(j0_ + jj) * dr;
            double *b0 = B0 + jj * n_k, *b1 = B1 + jj * n_k;
            for (i = 0; i < n_k; i++)
                g3_bessel_j01(b, kk[i] * r, &b0[i], &b1[i]);
        }
        /* C (nc × 2m) = Bᵀ (nc × n_k) · W (n_k × 2m) */
        dgemm_("T", "N", &M_, &N_, &K_, &one, B0, &K_, wz, &K_, &zero, C0, &M_);
        dgemm_("T", "N", &M_, &N_, &K_, &one, B1, &K_, wr, &K_, &zero, C1, &M_);
        for (q = 0; q < m; q++)
            for (jj = 0; jj < nc; jj++) {
                sz[q * n_r + j0_ + jj] = C0[2 * q * nc + jj] + I * C0[(2 * q + 1) * nc + jj];
                sr[q * n_r + j0_ + jj] = C1[2 * q * nc + jj] + I * C1[(2 * q + 1) * nc + jj];
            }
    }
done:
    g3_workspace_free(&own);
    return rc;
}

g3_sampling g3_sampling_for(const g3_medium *m, double r_max, double k_factor)
{
    g3_sampling smp;
    double pole = HUGE_VAL, ks_top = sqrt(cabs(m->ks2[0])), ks_max = 0.0, k1, k_max, dk;
    size_t i;
    /* The slowest-decaying wave has the smallest |Im k_s|: its pole is the
       nearest to the axis the midpoint rule's error, exp(−2π d/Δk), feels;
       the slowest wave has the largest |k_s|, beyond which there are no
       poles. */
    for (i = 0; i < m->n; i++) {
        double complex ks = csqrt(m->ks2[i]);
        pole = fmin(pole, fabs(cimag(ks)));
        ks_max = fmax(ks_max, cabs(ks));
    }
    dk = 0.5 * M_PI / r_max;
    smp.dk2 = dk;
    smp.dk1 = pole > 0.0 ? fmin(dk, 0.5 * pole) : dk;
    (void)ks_top;
    k_max = k_factor * ks_max;
    k1 = fmin(2.0 * ks_max, k_max);
    smp.n1 = (size_t)ceil(k1 / smp.dk1);
    if (smp.n1 < 8)
        smp.n1 = 8;
    k1 = (double)smp.n1 * smp.dk1;
    smp.n2 = k_max > k1 ? (size_t)ceil((k_max - k1) / smp.dk2) : 0;
    return smp;
}

size_t g3_sampling_count(g3_sampling smp)
{
    return smp.n1 + smp.n2;
}

/* The top layer's constants for the asymptotes: Poisson's ratio and the
   coefficients of the first dynamic correction of a half-space's kernels. */
static void top_constants(const g3_medium *m, double *nu, double *kz, double *kr)
{
    const g3_layer *top = &m->layers[0];
    double cr = top->cp / top->cs;
    *nu = (cr * cr - 2.0) / (2.0 * (cr * cr - 1.0));
    *kz = (1.0 - *nu) + (4.0 * *nu - 1.0) / (8.0 * (1.0 - *nu));
    *kr = (1.0 - *nu) + 1.0 / (4.0 * (1.0 - 2.0 * *nu));
}

int g3_static_init(g3_static *s, const g3_layer *layers, size_t n, int loss,
                   const g3_bessel *b, double r_min, double r_max, rv_err *e)
{
    g3_medium m;
    double nu, kz, kr, h = n > 1 ? layers[0].thickness : 0.0, k_max, dk;
    double complex mu, *sz = NULL, *sr = NULL;
    size_t n_k, i, j;
    double *wz = NULL, *wr = NULL, *kk = NULL, *rr = NULL;
    int rc;
    memset(s, 0, sizeof *s);
    /* ω → 0: 1e-6 rad/s is static to 1e-10 (measured), with or without the
       loss factor of ω > 0. */
    if ((rc = g3_medium_init(&m, layers, n, loss ? 1e-6 : -1e-6 * I, e)))
        return rc;
    top_constants(&m, &nu, &kz, &kr);
    (void)kz;
    (void)kr;
    mu = m.mu[0];
    s->mu0 = mu;
    s->nu0 = nu;
    /* A geometric grid: the static field is smooth in log r (cubic
       interpolation at a ratio of 1.02 leaves ~1e-8). */
    s->r0 = fmax(0.5 * r_min, 1e-3);
    s->ratio = 1.02;
    s->n = (size_t)ceil(log(fmax(r_max, 2.0 * s->r0) * 1.01 / s->r0) / log(s->ratio)) + 1;
    dk = 0.5 * M_PI / (r_max * 1.01);
    k_max = h > 0.0 ? 30.0 / h : 0.0;
    n_k = (size_t)ceil(k_max / dk);
    s->hz = malloc(s->n * sizeof *s->hz);
    s->hr = malloc(s->n * sizeof *s->hr);
    wz = malloc(2 * (n_k + 1) * sizeof *wz);
    wr = malloc(2 * (n_k + 1) * sizeof *wr);
    kk = malloc((n_k + 1) * sizeof *kk);
    rr = malloc(s->n * sizeof *rr);
    sz = malloc(s->n * sizeof *sz);
    sr = malloc(s->n * sizeof *sr);
    if (!s->hz || !s->hr || !wz || !wr || !kk || !rr || !sz || !sr) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    /* The layered static kernel less the top layer's half-space (1/k); the
       rest decays like e^{−2kh}. */
    for (i = 0; i < n_k; i++) {
        double k = ((double)i + 0.5) * dk;
        double complex fzz, frz, az, ar;
        g3_flexibility(&m, k, &fzz, &frz);
        kk[i] = k;
        az = (fzz - (1.0 - nu) / (mu * k)) * k * dk / (2.0 * M_PI);
        ar = (frz + (1.0 - 2.0 * nu) / (2.0 * mu * k)) * k * dk / (2.0 * M_PI);
        wz[i] = creal(az);
        wz[n_k + i] = cimag(az);
        wr[i] = creal(ar);
        wr[n_k + i] = cimag(ar);
    }
    for (j = 0; j < s->n; j++)
        rr[j] = s->r0 * pow(s->ratio, (double)j);
    if (n_k > 0) {
        if ((rc = hankel_sums(kk, n_k, wz, wr, 1, 0.0, 0.0, s->n, rr, b, NULL, sz, sr, e)))
            goto done;
    } else
        for (j = 0; j < s->n; j++)
            sz[j] = sr[j] = 0.0;
    for (j = 0; j < s->n; j++) {
        s->hz[j] = rr[j] * sz[j] + (1.0 - nu) / (2.0 * M_PI * mu);
        s->hr[j] = rr[j] * sr[j] - (1.0 - 2.0 * nu) / (4.0 * M_PI * mu);
    }
done:
    g3_medium_free(&m);
    free(wz);
    free(wr);
    free(kk);
    free(rr);
    free(sz);
    free(sr);
    if (rc)
        g3_static_free(s);
    return rc;
}

void g3_static_free(g3_static *s)
{
    if (!s)
        return;
    free(s->hz);
    free(s->hr);
    memset(s, 0, sizeof *s);
}

void g3_static_at(const g3_static *s, double r, double complex *uz, double complex *ur)
{
    double u;
    long j;
    int a, q;
    if (s->n < 4 || r < s->r0) {
        *uz = (1.0 - s->nu0) / (2.0 * M_PI * s->mu0 * r);
        *ur = -(1.0 - 2.0 * s->nu0) / (4.0 * M_PI * s->mu0 * r);
        return;
    }
    /* Cubic Lagrange in log r on the smooth r·G. */
    u = log(r / s->r0) / log(s->ratio);
    j = (long)floor(u) - 1;
    if (j < 0)
        j = 0;
    if (j > (long)s->n - 4)
        j = (long)s->n - 4;
    {
        double t = u - (double)j, w[4];
        double complex hz = 0.0, hr = 0.0;
        for (a = 0; a < 4; a++) {
            double num = 1.0, den = 1.0;
            for (q = 0; q < 4; q++)
                if (q != a) {
                    num *= t - (double)q;
                    den *= (double)(a - q);
                }
            w[a] = num / den;
        }
        for (a = 0; a < 4; a++) {
            hz += w[a] * s->hz[j + a];
            hr += w[a] * s->hr[j + a];
        }
        *uz = hz / r;
        *ur = hr / r;
    }
}

int g3_green_band(const g3_layer *layers, size_t n_layers, const double complex *omega,
                  size_t n_w, const g3_bessel *b, const g3_static *st, g3_sampling smp,
                  double r0, double dr, size_t n_r, g3_workspace *ws, double complex *uz,
                  double complex *ur, rv_err *e)
{
    double nu, kz, kr;
    size_t n_k = g3_sampling_count(smp), i, j, q;
    g3_workspace own;
    double *wz = NULL, *wr = NULL, *kk = malloc(n_k * sizeof *kk);
    double complex *szz = malloc(n_k * sizeof *szz), *srz = malloc(n_k * sizeof *srz);
    double complex *cz = malloc(n_w * sizeof *cz), *cr = malloc(n_w * sizeof *cr);
    double *alpha = malloc(n_w * sizeof *alpha);
    g3_medium ms, m;
    int rc;
    memset(&ms, 0, sizeof ms);
    memset(&m, 0, sizeof m);
    memset(&own, 0, sizeof own);
    /* The weighted kernels in the workspace: a band's are megabytes, and
       fresh ones every band would fault their pages in again. */
    if (!ws)
        ws = &own;
    if (grow(&ws->Wz, &ws->n_Wz, 2 * n_w * n_k) == 0 &&
        grow(&ws->Wr, &ws->n_Wr, 2 * n_w * n_k) == 0) {
        wz = ws->Wz;
        wr = ws->Wr;
    }
    if (!wz || !wr || !kk || !szz || !srz || !cz || !cr || !alpha) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    /* The static kernel with these frequencies' moduli (those of ω > 0,
       or of ω = 0 for a frequency without a real part), once. */
    if ((rc = g3_medium_init(&ms, layers, n_layers,
                             creal(omega[0]) > 0.0 ? 1e-6 : -1e-6 * I, e)))
        goto done;
    for (i = 0; i < n_k; i++) {
        kk[i] = i < smp.n1 ? ((double)i + 0.5) * smp.dk1
                           : (double)smp.n1 * smp.dk1 + ((double)(i - smp.n1) + 0.5) * smp.dk2;
        g3_flexibility(&ms, kk[i], &szz[i], &srz[i]);
    }
    /* Each frequency's kernels less the static ones and the top layer's
       first dynamic correction, times the midpoint weight k·Δk/2π. */
    for (q = 0; q < n_w; q++) {
        double complex mu, ks2;
        if ((rc = g3_medium_init(&m, layers, n_layers, omega[q], e)))
            goto done;
        top_constants(&m, &nu, &kz, &kr);
        mu = m.mu[0];
        ks2 = m.ks2[0];
        alpha[q] = sqrt(cabs(ks2));
        cz[q] = (1.0 - nu) / (2.0 * M_PI * mu) * kz * ks2 / alpha[q];
        cr[q] = -(1.0 - 2.0 * nu) / (4.0 * M_PI * mu) * kr * ks2 * 0.5;
        {
            /* the corrections' coefficients, once a frequency */
            double complex az0 = (1.0 - nu) / mu * kz * ks2;
            double complex ar0 = -(1.0 - 2.0 * nu) / (2.0 * mu) * kr * ks2;
        for (i = 0; i < n_k; i++) {
            double k = kk[i], dk = i < smp.n1 ? smp.dk1 : smp.dk2,
                   qq = k * k + alpha[q] * alpha[q];
            double complex fzz, frz, az, ar;
            g3_flexibility(&m, k, &fzz, &frz);
            az = az0 / (qq * sqrt(qq));
            ar = ar0 * k / (qq * qq);
            az = (fzz - szz[i] - az) * k * dk / (2.0 * M_PI);
            ar = (frz - srz[i] - ar) * k * dk / (2.0 * M_PI);
            wz[2 * q * n_k + i] = creal(az);
            wz[(2 * q + 1) * n_k + i] = cimag(az);
            wr[2 * q * n_k + i] = creal(ar);
            wr[(2 * q + 1) * n_k + i] = cimag(ar);
        }
        }
        g3_medium_free(&m);
    }
    if ((rc = hankel_sums(kk, n_k, wz, wr, n_w, r0, dr, n_r, NULL, b, ws, uz, ur, e)))
        goto done;
    /* Added back: the static functions (tabulated) and the correction's
       transforms in closed form,
       ∫ k J0(kr)(k²+α²)^{-3/2} dk = e^{−αr}/α,
       ∫ k² J1(kr)(k²+α²)^{-2} dk = (r/2)·K0(αr). */
    for (j = 0; j < n_r; j++) {
        double r = r0 + (double)j * dr;
        double complex gz, gr;
        g3_static_at(st, r, &gz, &gr);
        for (q = 0; q < n_w; q++) {
            uz[q * n_r + j] += gz + cz[q] * exp(-alpha[q] * r);
            ur[q * n_r + j] += gr + cr[q] * r * g3_k0(alpha[q] * r);
        }
    }
done:
    g3_medium_free(&ms);
    g3_medium_free(&m);
    g3_workspace_free(&own);
    free(kk);
    free(szz);
    free(srz);
    free(cz);
    free(cr);
    free(alpha);
    return rc;
}

int g3_green_grid(const g3_medium *m, const g3_bessel *b, const g3_static *st,
                  g3_sampling smp, double r0, double dr, size_t n_r, double complex *uz,
                  double complex *ur, rv_err *e)
{
    return g3_green_band(m->layers, m->n, &m->omega, 1, b, st, smp, r0, dr, n_r, NULL, uz, ur,
                         e);
}
