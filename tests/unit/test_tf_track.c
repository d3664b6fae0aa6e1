/*
 * Independent verification of trackfreq's periodic track (tf_track), the
 * frequency-domain track of Nielsen, "Acoustic optimization of railway
 * sleepers" (issue 16):
 *   1. a bay whose rail rests on a continuous foundation (no pad, no
 *      sleeper): its receptance with the periodic ends against the
 *      closed-form infinite Rayleigh–Timoshenko beam on a Winkler
 *      foundation, solved here from the beam's two decaying wavenumbers;
 *   2. the periodic ends against a long finite track: 200 bays chained from
 *      the same condensed bay and solved directly (dense, free ends,
 *      damped), its middle against the periodic bay;
 *   3. the pinned–pinned resonance of the discretely supported rail where
 *      the closed form of a simply supported Timoshenko span puts it;
 *   4. viscous against hysteretic damping: a pad dashpot c and a bed
 *      dashpot c_b per length equal to the loss factors' ηk/ω0 give, at
 *      ω0 and only there, the hysteretic track's receptance.
 * e^{iωt}, downward positive, receptance = displacement / force (m/N).
 */
#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tf_track.h"

extern void zgesv_(const int *n, const int *nrhs, double complex *a, const int *lda, int *ipiv,
                   double complex *b, const int *ldb, int *info);

#define PI 3.14159265358979323846

/* The rail of the detector paper's 60E1 (as track2d's tests), loss factor
   0.02 (a steel rail's structural damping is 0.01–0.02). */
static const double EI = 6.4e6, KGA = 250e6, M = 60.0, MR2 = 0.24, ETA_RAIL = 0.02;

static tf_track_params rail_params(void)
{
    tf_track_params p;
    memset(&p, 0, sizeof p);
    p.L = 0.6;
    p.rail_elements = 8;
    p.rail_EI = EI;
    p.rail_kGA = KGA;
    p.rail_m = M;
    p.rail_mr2 = MR2;
    p.rail_eta = ETA_RAIL;
    return p;
}

/* A discretely supported track: pad 120 MN/m (η 0.25), a uniform concrete
   half sleeper of 10 elements (1.25 m, 0.25 × 0.2 m, 2 500 kg/m³, 36 GPa)
   on a bed of 100 MN/m per rail seat spread over it (η 1). */
static tf_track_params sleeper_params(int antisymmetric)
{
    tf_track_params p = rail_params();
    const double b = 0.25, h = 0.2, E = 3.6e10, G = E / 2.4, rho = 2500;
    size_t j;
    p.pad_k = 120e6;
    p.pad_eta = 0.25;
    p.antisymmetric = antisymmetric;
    p.sleeper_elements = 10;
    p.seat_node = 6;
    for (j = 0; j < 10; j++) {
        tf_sleeper_element *s = &p.sleeper[j];
        s->length = 0.125;
        s->EI = E * b * h * h * h / 12;
        s->kGA = 5.0 / 6.0 * G * b * h;
        s->m = rho * b * h;
        s->mr2 = rho * b * h * h * h / 12;
        s->bed_k = 100e6 / 1.25;
    }
    p.sleeper_eta = 0.01;
    p.bed_eta = 1.0;
    return p;
}

/*
 * The infinite Rayleigh–Timoshenko beam on a Winkler foundation s under a
 * unit harmonic point force, at the force: w, ψ ∝ e^{λx} for x > 0 with
 *   kGA(λ²W − λΨ) + (mω² − s)W = 0,  EIλ²Ψ + kGA(λW − Ψ) + m r²ω²Ψ = 0,
 * so p = λ² solves EI·kGA·p² + [kGA·m r²ω² + EI(mω² − s)]p
 * + (mω² − s)(m r²ω² − kGA) = 0; the two decaying roots λ = −√p (Re < 0),
 * Ψ = βW with β = (kGA λ² + mω² − s)/(kGA λ); at x = 0+ symmetry holds
 * ψ = 0 and the shear carries half the force, kGA(w' − ψ) = −F/2.
 * Complex moduli carry the damping.
 */
static double complex beam_on_foundation_of(double f, double s, double eta_s, double kGA,
                                            double mr2)
{
    const double w = 2 * PI * f, w2 = w * w, MR2_ = mr2;
    const double complex ei = EI * (1 + I * ETA_RAIL), kg = kGA * (1 + I * ETA_RAIL);
    const double complex sf = s * (1 + I * eta_s), q = M * w2 - sf;
    const double complex a = ei * kg, b = kg * MR2_ * w2 + ei * q, c = q * (MR2_ * w2 - kg);
    const double complex disc = csqrt(b * b - 4 * a * c);
    double complex p[2], lam[2], beta[2], A1, A2, det;
    int j;
    p[0] = (-b + disc) / (2 * a);
    p[1] = (-b - disc) / (2 * a);
    for (j = 0; j < 2; j++) {
        lam[j] = -csqrt(p[j]);
        beta[j] = (kg * lam[j] * lam[j] + q) / (kg * lam[j]);
    }
    /* [β1 β2; λ1−β1 λ2−β2]·[A1; A2] = [0; −1/(2kGA)] */
    det = beta[0] * (lam[1] - beta[1]) - beta[1] * (lam[0] - beta[0]);
    A1 = -beta[1] * (-0.5 / kg) / det;
    A2 = beta[0] * (-0.5 / kg) / det;
    return A1 + A2;
}

static double complex beam_on_foundation(double f, double s, double eta_s)
{
    return beam_on_foundation_of(f, s, eta_s, KGA, MR2);
}

/* Worst relative difference from the closed form over 20 Hz – 2 kHz of a
   bay of `elements` rail elements on the foundation, loaded at node `at`. */
static double foundation_error_of(int elements, int at_middle, int euler_bernoulli)
{
    tf_track_params p = rail_params();
    tf_track *t = NULL;
    rv_err e;
    double worst = 0;
    double complex *u;
    int k, node = at_middle ? elements / 2 + 1 : 0;
    rv_err_clear(&e);
    p.rail_elements = elements;
    p.uniform = 1;
    p.found_k = 100e6 / 0.6;   /* 100 MN/m a rail seat, smeared */
    p.found_eta = 0.2;
    p.rail_euler_bernoulli = euler_bernoulli;
    if (tf_track_new(&p, &t, &e)) {
        printf("FAIL beam on foundation setup: %s\n", e.msg);
        exit(1);
    }
    u = malloc(tf_track_dofs(t) * sizeof *u);
    for (k = 0; k <= 40; k++) {
        const double f = 20.0 * pow(100.0, k / 40.0);   /* 20 Hz – 2 kHz */
        /* Euler–Bernoulli: the closed form with 10⁶ times the shear
           stiffness and no rotary inertia. */
        const double complex want =
            euler_bernoulli ? beam_on_foundation_of(f, p.found_k, p.found_eta, 1e6 * KGA, 0.0)
                            : beam_on_foundation(f, p.found_k, p.found_eta);
        double d;
        if (tf_track_response(t, f, node, u, &e) != RV_OK) {
            printf("FAIL beam on foundation at %g Hz: %s\n", f, e.msg);
            exit(1);
        }
        d = cabs(u[tf_track_rail_w(t, node)] - want) / cabs(want);
        if (d > worst)
            worst = d;
    }
    free(u);
    tf_track_free(&t);
    return worst;
}

static double foundation_error(int elements, int at_middle)
{
    return foundation_error_of(elements, at_middle, 0);
}

static void test_beam_on_foundation(void)
{
    /* The closed form itself: with the shear stiffness 10⁶ times larger
       and no rotary inertia its quasi-static limit (0.01 Hz, no foundation
       damping; the rail's η = 0.02 changes |α| by 1e-4) is the
       Euler–Bernoulli beam's β/(2s), β⁴ = s/(4EI). */
    {
        const double s = 100e6 / 0.6, beta = pow(s / (4 * EI), 0.25);
        CHECK_REL("closed form, Euler-Bernoulli limit at 0.01 Hz: beta/(2s)",
                  cabs(beam_on_foundation_of(0.01, s, 0.0, 1e6 * KGA, 0.0)), beta / (2 * s),
                  1e-3);
    }
    {
        const double e8 = foundation_error(8, 0), e16 = foundation_error(16, 0),
                     e16m = foundation_error(16, 1);
        /* 1 % (the issue) with trackfreq's 16 elements a bay (3.75 cm): the
           error is the elements' O(h²), largest at 2 kHz. */
        CHECK("beam on foundation: periodic bay = infinite Timoshenko beam within 1 % (16 "
              "elements, load at the bay's end), 20 Hz - 2 kHz", e16 < 1e-2, "worst %.3g", e16);
        CHECK("beam on foundation: the same with the load inside the bay", e16m < 1e-2,
              "worst %.3g", e16m);
        /* Halving the elements divides the error by 4 (order 2, the
           Timoshenko element's frequencies, track2d's test_beam): 3.5–4.5. */
        CHECK("beam on foundation: the error falls as h^2 (8 -> 16 elements)",
              e8 / e16 > 3.5 && e8 / e16 < 4.5, "ratio %.3g", e8 / e16);
        NOTE("beam on foundation, 41 frequencies 20 Hz - 2 kHz: worst |alpha - closed form| / "
             "|closed form| %.2e with 8 elements a bay, %.2e with 16 (%.2e inside the bay); "
             "order %.2f", e8, e16, e16m, log(e8 / e16) / log(2.0));
    }
}

/*
 * A finite track of nb bays chained from the condensed bay (free ends),
 * loaded at its middle interface: the receptance there and at the next
 * interface.  Dense complex LU on the 2(nb+1) interface DOFs.
 */
static int finite_track(tf_track *t, double f, int nb, double complex *direct,
                        double complex *transfer, rv_err *e)
{
    const int n = 2 * (nb + 1), one = 1;
    double complex Dc[16], *K = calloc((size_t)n * n, sizeof *K), *u = calloc((size_t)n, sizeof *u);
    int *ipiv = malloc((size_t)n * sizeof *ipiv), b, i, j, info = 0, rc;
    if (!K || !u || !ipiv)
        return RV_EIO;
    if ((rc = tf_track_condensed(t, f, Dc, e)))
        return rc;
    for (b = 0; b < nb; b++)
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++)
                K[(2 * b + i) + (size_t)n * (2 * b + j)] += Dc[4 * i + j];
    u[2 * (nb / 2)] = 1.0;
    zgesv_(&n, &one, K, &n, ipiv, u, &n, &info);
    *direct = u[2 * (nb / 2)];
    *transfer = u[2 * (nb / 2 + 1)];
    free(K);
    free(u);
    free(ipiv);
    return info ? RV_ENUM : RV_OK;
}

static void test_periodic_vs_finite(void)
{
    int sym;
    for (sym = 0; sym < 2; sym++) {
        tf_track_params p = sleeper_params(sym);
        tf_track *t = NULL;
        rv_err e;
        double worst = 0, worst_tr = 0;
        double complex *u;
        int k;
        char name[200];
        rv_err_clear(&e);
        if (tf_track_new(&p, &t, &e)) {
            printf("FAIL periodic setup: %s\n", e.msg);
            exit(1);
        }
        u = malloc(tf_track_dofs(t) * sizeof *u);
        for (k = 0; k <= 24; k++) {
            const double f = 20.0 * pow(100.0, k / 24.0);
            double complex fd, ft;
            if (tf_track_response(t, f, 0, u, &e) || finite_track(t, f, 200, &fd, &ft, &e)) {
                printf("FAIL periodic vs finite at %g Hz: %s\n", f, e.msg);
                exit(1);
            }
            if (cabs(u[tf_track_rail_w(t, 0)] - fd) / cabs(fd) > worst)
                worst = cabs(u[tf_track_rail_w(t, 0)] - fd) / cabs(fd);
            if (cabs(u[tf_track_rail_w(t, 8)] - ft) / cabs(ft) > worst_tr)
                worst_tr = cabs(u[tf_track_rail_w(t, 8)] - ft) / cabs(ft);
        }
        /* 1 % (the issue); 100 damped bays (60 m) either side of the load
           leave the free ends' reflections far below that. */
        snprintf(name, sizeof name, "periodic ends = 200-bay finite track at its middle within "
                 "1 %% (%s, mid-span direct receptance, 20 Hz - 2 kHz)",
                 sym ? "antisymmetric" : "symmetric");
        CHECK(name, worst < 1e-2, "worst %.3g", worst);
        snprintf(name, sizeof name, "periodic ends = 200-bay finite track (%s, transfer "
                 "receptance one bay on)", sym ? "antisymmetric" : "symmetric");
        CHECK(name, worst_tr < 1e-2, "worst %.3g", worst_tr);
        NOTE("periodic vs 200-bay track (%s): worst %.2e direct, %.2e transfer",
             sym ? "antisymmetric" : "symmetric", worst, worst_tr);
        free(u);
        tf_track_free(&t);
    }
}

/* The simply supported Timoshenko span's first frequency (Hz): the lower
   root in ω² of (mω² − kGA k²)(m r²ω² − EI k² − kGA) = kGA² k², k = π/L. */
static double pinned_pinned(double L)
{
    const double k = PI / L;
    const double a = M * MR2;
    const double b = -(M * (EI * k * k + KGA) + MR2 * KGA * k * k);
    const double c = KGA * k * k * (EI * k * k + KGA) - KGA * KGA * k * k;
    return sqrt((-b - sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * PI);
}

static void test_pinned_pinned(void)
{
    tf_track_params p = sleeper_params(0);
    tf_track *t = NULL;
    rv_err e;
    double complex *u;
    double fpp = pinned_pinned(p.L), best = 0, fbest = 0, f;
    rv_err_clear(&e);
    if (tf_track_new(&p, &t, &e)) {
        printf("FAIL pinned-pinned setup: %s\n", e.msg);
        exit(1);
    }
    u = malloc(tf_track_dofs(t) * sizeof *u);
    /* The mid-span receptance peaks at the pinned–pinned frequency (the
       rail's half wavelength equal to the span, nodes over the sleepers). */
    for (f = 0.7 * fpp; f <= 1.3 * fpp; f += 0.5) {
        double a;
        if (tf_track_response(t, f, 0, u, &e)) {
            printf("FAIL pinned-pinned at %g Hz: %s\n", f, e.msg);
            exit(1);
        }
        a = cabs(u[tf_track_rail_w(t, 0)]);
        if (a > best) {
            best = a;
            fbest = f;
        }
    }
    /* 2 %: the pads are not pins (they let the rail move over the sleeper)
       and the rail elements (8 a bay) are stiff by O(h²) (0.25 % in
       track2d's Bloch test); the peak of a damped response sits a little
       off the undamped frequency. */
    CHECK_REL("pinned-pinned: the mid-span receptance peaks at the simply supported span's "
              "Timoshenko frequency within 2 %", fbest, fpp, 2e-2);
    NOTE("pinned-pinned: mid-span receptance peak at %.1f Hz, closed form %.1f Hz (%+.2f %%)",
         fbest, fpp, 100 * (fbest / fpp - 1));
    free(u);
    tf_track_free(&t);
}

static double complex direct_at(const tf_track_params *p, double f)
{
    tf_track *t = NULL;
    rv_err e;
    double complex w = NAN, *u;
    rv_err_clear(&e);
    if (tf_track_new(p, &t, &e) != RV_OK)
        return NAN;
    u = malloc(tf_track_dofs(t) * sizeof *u);
    if (u && tf_track_response(t, f, p->rail_elements / 2, u, &e) == RV_OK)
        w = u[tf_track_rail_w(t, p->rail_elements / 2)];
    free(u);
    tf_track_free(&t);
    return w;
}

static void test_viscous_damping(void)
{
    const double f0 = 250.0, w0 = 2 * PI * f0;
    const tf_track_params h = sleeper_params(0);
    tf_track_params v = h;
    size_t j;
    double at, below;
    v.pad_eta = 0.0;
    v.pad_c = h.pad_eta * h.pad_k / w0;
    v.bed_eta = 0.0;
    for (j = 0; j < v.sleeper_elements; j++)
        v.sleeper[j].bed_c = h.bed_eta * h.sleeper[j].bed_k / w0;
    at = cabs(direct_at(&v, f0) - direct_at(&h, f0)) / cabs(direct_at(&h, f0));
    below = cabs(direct_at(&v, f0 / 3) - direct_at(&h, f0 / 3)) / cabs(direct_at(&h, f0 / 3));
    /* 1e-10: the same matrix to rounding at ω0; a third of ω0 the dashpots
       damp a third as much, which moves the receptance by several %. */
    CHECK("viscous pad and bed with c = eta k / omega0: the hysteretic track's receptance at "
          "omega0", at < 1e-10, "relative difference %.3g", at);
    CHECK("viscous damping differs from hysteretic away from omega0", below > 1e-2,
          "relative difference %.3g at f0/3", below);
    NOTE("viscous against hysteretic pad and bed: %.2e at %.0f Hz, %.3f at %.0f Hz", at, f0,
         below, f0 / 3);
}

static void test_euler_bernoulli_rail(void)
{
    const double eb = foundation_error_of(16, 0, 1), tim = foundation_error_of(16, 0, 0);
    /* 1 %: as the Timoshenko rail's check; the closed form's 10⁶ kGA
       leaves a shear flexibility of 1e-6 of the bending's. */
    CHECK("beam on foundation: an Euler-Bernoulli rail (track.rail.model) = the closed form's "
          "bending-only beam within 1 % (16 elements)", eb < 1e-2, "worst %.3g", eb);
    NOTE("Euler-Bernoulli rail on a foundation: worst %.2e (Timoshenko %.2e)", eb, tim);
}

int main(void)
{
    test_beam_on_foundation();
    test_euler_bernoulli_rail();
    test_periodic_vs_finite();
    test_pinned_pinned();
    test_viscous_damping();
    return check_failures ? 1 : 0;
}
