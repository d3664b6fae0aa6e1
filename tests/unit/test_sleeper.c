/*
 * Independent verification of track2d's flexible sleepers (track.sleeper.
 * model beam) and of the track's energy ledger (t2_sim_ledger) — the
 * composite-sleeper paper's system ("Research on the Vibration
 * Characteristics of a Track's Structure Considering the Viscoelastic
 * Properties of Recycled Composite Sleepers", issue 15):
 *   - the free–free bending frequencies of a uniform sleeper: the model's
 *     half sleeper (its stiffness at E = 1, K_unit, times E and its mass, as
 *     the model assembled them) against the exact roots of the Timoshenko
 *     frequency equation for the modes symmetric about the track centre
 *     (timoshenko_ff.c);
 *   - the rigid limit: a very stiff beam sleeper of the rigid sleeper's
 *     mass gives today's rigid-sleeper peak support force, on springs and on
 *     ballast masses, with a void that closes;
 *   - the energy balance over a passage (250 km/h, German low-disturbance
 *     irregularity, ten_dof vehicle, ballast masses, a closing void,
 *     composite Maxwell sleepers and elastic concrete ones): the work of the
 *     wheels on the rail equals what every dashpot, voided support and
 *     Maxwell branch took plus what the track holds at the end;
 *   - a trapezoidal section (track.sleeper.base_width): area and second
 *     moment against the trapezoid integrated in strips here.
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "t2_power.h"
#include "t2_sim.h"
#include "t2_testutil.h"
#include "timoshenko_ff.h"

extern void dsygv_(const int *itype, const char *jobz, const char *uplo,
                   const int *n, double *a, const int *lda, double *b,
                   const int *ldb, double *w, double *work, const int *lwork,
                   int *info);

#define PI 3.14159265358979323846

/* Entry (r, c) of a CSC matrix. */
static double csc_at(const rv_csc *A, int r, int c)
{
    int k;
    for (k = A->p[c]; k < A->p[c + 1]; k++)
        if (A->i[k] == r)
            return A->x[k];
    return 0.0;
}

/*
 * The free–free symmetric bending frequencies (rad/s) of the model's half
 * sleeper j: the generalized eigenproblem E·K_unit x = ω² M x on its DOFs
 * (no fastener, no bed: K_unit holds the sleeper alone, and M at those DOFs
 * the sleeper's mass only).  Returns the count; om[0] is the rigid bounce.
 */
static int half_sleeper_omegas(const t2_model *m, int j, double E, double *om)
{
    int dofs[1024], n = 0, node, comp, a, b, info, lwork = -1, itype = 1;
    double *K, *M, wq, *work;
    for (node = 0; node <= m->sleeper_elems; node++)
        for (comp = 0; comp < 2; comp++) {
            int d = t2_sleeper_dof(m, j, node, comp);
            if (d >= 0)
                dofs[n++] = d;
        }
    K = calloc((size_t)n * n, sizeof *K);
    M = calloc((size_t)n * n, sizeof *M);
    for (a = 0; a < n; a++)
        for (b = 0; b < n; b++) {
            K[b * n + a] = E * csc_at(&m->K_unit, dofs[a], dofs[b]);
            M[b * n + a] = csc_at(&m->M, dofs[a], dofs[b]);
        }
    dsygv_(&itype, "N", "U", &n, K, &n, M, &n, om, &wq, &lwork, &info);
    lwork = (int)wq;
    work = malloc((size_t)lwork * sizeof *work);
    dsygv_(&itype, "N", "U", &n, K, &n, M, &n, om, work, &lwork, &info);
    for (a = 0; a < n; a++)
        om[a] = sqrt(fabs(om[a]));
    free(work);
    free(K);
    free(M);
    return info == 0 ? n : 0;
}

static void test_free_free(void)
{
    /* A uniform concrete sleeper of the type-III section (2.6 m, 0.24 ×
       0.23 m, E 36 GPa, ν 0.2, ρ 2500, κ 5/6): deep (h/L ≈ 0.09), so shear
       and rotary inertia lower the bending frequencies by a few per cent —
       what the Timoshenko equation must capture. */
    const double L = 2.6, w = 0.24, h = 0.23, E = 3.6e10, nu = 0.2, rho = 2500, kap = 0.8333;
    const double A = w * h, I = w * h * h * h / 12;
    const tff_beam exact_beam = {E * I, kap * E / (2 * (1 + nu)) * A, rho * A, rho * I};
    const tff_beam eb_beam = {E * I, 1e12 * E * A, rho * A, 0.0};
    double exact[3], eb[3];
    const double wmax = 2 * PI * 2500.0;
    int nx = tff_roots(&exact_beam, L, wmax, TFF_EVEN, exact, 3), i, k;
    const int elements[2] = {10, 40};
    tff_roots(&eb_beam, L, wmax, TFF_EVEN, eb, 3);
    CHECK("sleeper free-free: three symmetric exact roots below 2.5 kHz", nx == 3, "%d", nx);
    for (k = 0; k < 2; k++) {
        char el[32], name[160];
        const char *sets[] = {"track.sleeper.model=beam", "track.sleeper.height_centre=0.23 m",
                              el, "track.sleepers=11", "vehicle.model=moving_loads"};
        t2_case c;
        t2_model m;
        double om[1024];
        int n;
        snprintf(el, sizeof el, "track.sleeper.elements=%d", elements[k]);
        tu_case(&c, "name: free-free\n", sets, 5);
        tu_model(&m, &c);
        n = half_sleeper_omegas(&m, 5, E, om);
        CHECK("sleeper free-free: one rigid-body mode (bounce; rotation held by symmetry)",
              n > 4 && om[0] < 1e-4 * om[1], "n %d omega0 %g omega1 %g", n, om[0], om[1]);
        /* 0.5 % (the tolerance) for the modes the mesh resolves:
           10 elements on the half sleeper carry the first two symmetric
           modes (≈ 3 and 5 elements per half wavelength), 40 all three.
           A conforming mesh with consistent mass bounds them from above. */
        for (i = 0; i < (elements[k] == 10 ? 2 : 3); i++) {
            snprintf(name, sizeof name, "sleeper free-free, %d elements: symmetric mode %d within 0.5 %%",
                     elements[k], i + 1);
            CHECK_REL(name, om[1 + i], exact[i], 5e-3);
            snprintf(name, sizeof name, "sleeper free-free, %d elements: symmetric mode %d is an upper bound",
                     elements[k], i + 1);
            CHECK(name, om[1 + i] >= exact[i] * (1 - 1e-9), "FE %.8g < exact %.8g", om[1 + i], exact[i]);
            NOTE("sleeper free-free, %d el: symmetric f%d FE %.2f Hz, Timoshenko %.2f Hz "
                 "(Euler-Bernoulli %.2f Hz), rel %.2e", elements[k], i + 1, om[1 + i] / (2 * PI),
                 exact[i] / (2 * PI), eb[i] / (2 * PI), om[1 + i] / exact[i] - 1);
        }
        /* Shear matters for this deep section: the exact Timoshenko value
           lies well below Euler–Bernoulli's (> 2 % for the first mode). */
        CHECK("sleeper free-free: Timoshenko first mode below Euler-Bernoulli by > 2 %",
              exact[0] < 0.98 * eb[0], "%g vs %g", exact[0], eb[0]);
        t2_model_free(&m);
        t2_case_free(&c);
    }
}

static double peak_force(const char *const *sets, int nsets, size_t *closed)
{
    t2_case c;
    t2_model m;
    t2_result res;
    rv_err e;
    double peak;
    rv_err_clear(&e);
    tu_case(&c, "name: rigid-limit\n", sets, nsets);
    tu_model(&m, &c);
    if (t2_run(&m, NULL, NULL, 0, &res, &e) != RV_OK) {
        printf("FAIL rigid limit run: %s\n", e.msg);
        exit(1);
    }
    peak = res.peak_force;
    *closed = res.voids_closed;
    t2_result_free(&res);
    t2_model_free(&m);
    t2_case_free(&c);
    return peak;
}

static void test_rigid_limit(void)
{
    /* 150 kg per half sleeper (the rigid default) from the beam's density:
       ρ = 150 / (1.3 m · 0.24 m · 0.23 m); E 1e14 Pa makes the sleeper's own
       flexibility 1e-4 of the concrete one's, far below the 0.1 % asked. */
    char rho[64];
    const char *supports[2] = {"track.support.model=spring", "track.support.model=ballast_mass"};
    int s;
    snprintf(rho, sizeof rho, "track.sleeper.density=%.17g kg/m^3", 150.0 / (1.3 * 0.24 * 0.23));
    for (s = 0; s < 2; s++) {
        const char *rigid[] = {"track.sleepers=101", "track.unsupported.gap=0.3 mm",
                               "vehicle.speed=200 km/h", supports[s]};
        const char *beam[] = {"track.sleepers=101", "track.unsupported.gap=0.3 mm",
                              "vehicle.speed=200 km/h", supports[s],
                              "track.sleeper.model=beam", "track.sleeper.E=1e14 Pa",
                              "track.sleeper.loss_factor=0", "track.sleeper.height_centre=0.23 m",
                              rho};
        size_t c1, c2;
        double Fr = peak_force(rigid, 4, &c1), Fb = peak_force(beam, 9, &c2);
        char name[160];
        snprintf(name, sizeof name, "rigid limit (%s): the void closes in both", supports[s] + 20);
        CHECK(name, c1 == 1 && c2 == 1, "closed %zu and %zu", c1, c2);
        snprintf(name, sizeof name, "rigid limit (%s): beam sleeper peak support force within 0.1 %%",
                 supports[s] + 20);
        CHECK_REL(name, Fb, Fr, 1e-3);
        NOTE("rigid limit (%s): peak %.6g N rigid, %.6g N stiff beam (rel %.2e)", supports[s] + 20,
             Fr, Fb, Fb / Fr - 1);
    }
}

/*
 * The balance over a passage of a CRH2 bogie's two wheelsets (2.5 m apart,
 * the ten_dof car's static wheel load: the car itself would need a 60 m
 * track and four times the test's time for nothing the balance needs) at
 * 250 km/h on the German low-disturbance profile, ballast masses, a void
 * that closes, the given sleeper: input = stored + dashpots + gap_dashpots + maxwell.  The
 * linear parts balance to rounding by construction of the trapezoidal
 * ledger on Newmark's average acceleration; what is tested is that the
 * ledger's parts are the system's (a missing or doubled term is tens of per
 * cent) and that the Maxwell branches' dissipation, written from the
 * material law ((E/τ)·rᵀK r), matches the work they take (to O(Δt²)).
 */
static void energy_balance(const char *label, const char *const *extra, int n_extra, double tol)
{
    const char *base[] = {"track.sleepers=41", "track.support.model=ballast_mass",
                          "track.unsupported.gap=0.2 mm", "vehicle.speed=250 km/h",
                          "irregularity.type=german_low", "track.sleeper.model=beam",
                          "vehicle.model=wheelsets", "vehicle.axles=[0, 2.5 m]"};
    const char *sets[16];
    t2_case c;
    t2_model m;
    t2_sim *sim = NULL;
    t2_energy led;
    t2_state st;
    rv_err e;
    int i, n = 0;
    long steps;
    double sum, miss, dissipated;
    char name[200];
    for (i = 0; i < 8; i++)
        sets[n++] = base[i];
    for (i = 0; i < n_extra; i++)
        sets[n++] = extra[i];
    rv_err_clear(&e);
    tu_case(&c, "name: energy-balance\n", sets, n);
    tu_model(&m, &c);
    if (t2_model_plan(&m, &e) || t2_sim_new(&m, &sim, &e) || t2_sim_static(sim, m.x1_start, &e)) {
        printf("FAIL energy balance setup: %s\n", e.msg);
        exit(1);
    }
    t2_sim_ledger_start(sim);
    steps = (long)ceil((m.x1_end - m.x1_start) / (c.speed * c.dt));
    for (i = 0; i < steps; i++)
        if (t2_sim_step(sim, &e) != RV_OK) {
            printf("FAIL energy balance step: %s\n", e.msg);
            exit(1);
        }
    t2_sim_ledger(sim, &led);
    t2_sim_state(sim, &st);
    dissipated = led.dashpots + led.gap_dashpots + led.maxwell;
    sum = led.stored + dissipated;
    miss = led.input - sum;
    snprintf(name, sizeof name, "energy balance (%s): the void closed", label);
    CHECK(name, st.voids_closed == 1, "%zu", st.voids_closed);
    snprintf(name, sizeof name, "energy balance (%s): wheels' work = stored + dissipated within %.0e",
             label, tol);
    CHECK(name, fabs(miss) <= tol * fabs(led.input), "input %.6g J, stored %.6g, dashpots %.6g, "
          "gaps %.6g, maxwell %.6g: miss %.3g", led.input, led.stored, led.dashpots,
          led.gap_dashpots, led.maxwell, miss / led.input);
    snprintf(name, sizeof name, "energy balance (%s): every part of the ledger active", label);
    CHECK(name, led.input > 0 && led.dashpots > 0 && led.gap_dashpots > 0 &&
          (strstr(label, "maxwell") ? led.maxwell > 0.01 * dissipated : led.maxwell == 0.0),
          "dashpots %g gaps %g maxwell %g", led.dashpots, led.gap_dashpots, led.maxwell);
    NOTE("energy balance (%s): wheels %.6g J = stored %.6g + dashpots %.6g + voided supports %.6g "
         "+ Maxwell %.6g J; miss %.2e of the input", label, led.input, led.stored, led.dashpots,
         led.gap_dashpots, led.maxwell, miss / led.input);
    t2_sim_free(&sim);
    t2_model_free(&m);
    t2_case_free(&c);
}

static int power_observer(void *ctx, const t2_model *m, const t2_state *st, rv_err *e)
{
    (void)m;
    return t2_power_observe(ctx, st, e);
}

/*
 * The power record's bands against the time averages written directly from
 * the kept histories, (1/n)·Σ F_j·v_j (Parseval: the bands and the rest
 * hold all of it; 1e-6 as the issue asks, the sums being exact to rounding),
 * and the record's own arithmetic: the points' outputs add up to
 * sleeper_out, consumption = sleeper_in − sleeper_out.
 */
static void test_power_parseval(void)
{
    const char *sets[] = {"track.sleepers=41", "track.support.model=ballast_mass",
                          "vehicle.speed=250 km/h", "irregularity.type=german_low",
                          "track.sleeper.model=beam", "track.sleeper.material=maxwell",
                          "vehicle.model=wheelsets", "vehicle.axles=[0, 2.5 m]",
                          "track.unsupported.count=0"};
    t2_case c;
    t2_model m;
    t2_power pw;
    t2_result res;
    rv_power_flow_header h;
    rv_err e;
    double *X = NULL, direct[5] = {0, 0, 0, 0, 0}, worst = 0.0, worst_sum = 0.0;
    size_t nb = 0, i, b, p, cols;
    int layer;
    rv_err_clear(&e);
    tu_case(&c, "name: power\n", sets, 9);
    tu_model(&m, &c);
    if (t2_power_init(&pw, &m, &e) || t2_run(&m, power_observer, &pw, 0, &res, &e) ||
        t2_power_bands(&pw, &h, &X, &nb, &e)) {
        printf("FAIL power record setup: %s\n", e.msg);
        exit(1);
    }
    for (i = 0; i < pw.rows; i++) {
        const double *r = pw.X + i * pw.cols;
        direct[0] += r[0] * r[1];
        direct[1] += r[0] * r[2];
        for (p = 0; p < pw.points; p++)
            direct[2] += r[5 + 2 * p] * r[6 + 2 * p];
        direct[3] += r[3] * r[4];
    }
    for (layer = 0; layer < 4; layer++)
        direct[layer] /= (double)pw.rows;
    direct[4] = direct[1] - direct[2];
    cols = 1 + RV_POWER_FLOW_LAYERS + pw.points;
    for (layer = 0; layer < 5; layer++) {
        double sum = h.rest_W[layer], scale = 0.0;
        for (b = 0; b < nb; b++) {
            sum += X[b * cols + 1 + (size_t)layer];
            scale += fabs(X[b * cols + 1 + (size_t)layer]);
        }
        if (fabs(sum - direct[layer]) / scale > worst)
            worst = fabs(sum - direct[layer]) / scale;
        if (fabs(h.total_W[layer] - direct[layer]) / scale > worst)
            worst = fabs(h.total_W[layer] - direct[layer]) / scale;
    }
    for (b = 0; b < nb; b++) {
        double s = 0.0, a = 0.0;
        for (p = 0; p < pw.points; p++) {
            s += X[b * cols + 6 + p];
            a += fabs(X[b * cols + 6 + p]);
        }
        if (fabs(s - X[b * cols + 3]) / a > worst_sum)
            worst_sum = fabs(s - X[b * cols + 3]) / a;
        if (X[b * cols + 5] != X[b * cols + 2] - X[b * cols + 3])
            worst_sum = 1.0;
    }
    CHECK("power record: bands + rest = the time-average power (1/n)·Σ F·v of every layer "
          "within 1e-6 (Parseval)", worst < 1e-6, "worst %.3g of the bands' magnitudes", worst);
    CHECK("power record: the points' outputs sum to sleeper_out, consumption = in - out",
          worst_sum < 1e-12, "worst %.3g", worst_sum);
    CHECK("power record: bands from above 1/T to 1/(20 dt), ISO centres",
          nb >= 15 && X[0] * pow(10.0, -0.05) >= 1.0 / h.duration_s &&
          X[(nb - 1) * cols] * pow(10.0, 0.05) <= 1.0 / (20.0 * c.dt) * (1 + 1e-9) &&
          fabs(X[(nb - 1) * cols] - 398.107) < 0.01,
          "%zu bands, %g to %g Hz", nb, X[0], X[(nb - 1) * cols]);
    NOTE("power record: %zu bands %.3g-%.4g Hz over %.3g s; Parseval worst %.2e; totals rail %.4g W, "
         "sleeper in %.4g, out %.4g, ballast %.4g", nb, X[0], X[(nb - 1) * cols], h.duration_s, worst,
         h.total_W[0], h.total_W[1], h.total_W[2], h.total_W[3]);
    free(X);
    t2_power_free(&pw);
    t2_result_free(&res);
    t2_model_free(&m);
    t2_case_free(&c);
}

/* The trapezoid of base b, top t, height h, in 20 000 strips: its area and
   its second moment about its own centroid. */
static void trapezoid_strips(double b, double t, double h, double *A, double *I)
{
    const int n = 20000;
    double a = 0.0, s1 = 0.0, s2 = 0.0;
    int k;
    for (k = 0; k < n; k++) {
        const double y = (k + 0.5) * h / n, w = b + (t - b) * y / h, dA = w * h / n;
        a += dA;
        s1 += y * dA;
        s2 += y * y * dA;
    }
    *A = a;
    *I = s2 - s1 * s1 / a;
}

static void test_trapezoid(void)
{
    t2_case c;
    const char *sets[] = {"track.sleeper.model=beam", "track.sleeper.width=0.2 m",
                          "track.sleeper.base_width=0.25 m", "track.sleeper.height=0.21 m",
                          "track.sleeper.height_centre=0.17 m"};
    double A, I, As, Is;
    memset(&c, 0, sizeof c);
    tu_case(&c, "{}", sets, 5);
    /* At the rail seat: h = 0.21 m, base 0.25, top 0.15. */
    t2_sleeper_section(&c, 1.0, &A, &I);
    trapezoid_strips(0.25, 0.15, 0.21, &As, &Is);
    /* 1e-6: midpoint strips integrate y² to (1/n)² = 2.5e-9. */
    CHECK_REL("trapezoidal sleeper: the section's area = the strips'", A, As, 1e-6);
    CHECK_REL("trapezoidal sleeper: its second moment = the strips' about their centroid", I, Is,
              1e-6);
    NOTE("trapezoid 0.25/0.15 x 0.21 m: I = %.6e m^4 (a 0.2 m rectangle's %.6e)", I,
         0.2 * pow(0.21, 3) / 12);
    t2_case_free(&c);
}

int main(void)
{
    test_trapezoid();
    test_power_parseval();
    test_free_free();
    test_rigid_limit();
    {
        const char *composite[] = {"track.sleeper.material=maxwell", "track.sleeper.length=2.7 m",
                                   "track.sleeper.width=0.22 m", "track.sleeper.height=0.18 m",
                                   "track.sleeper.height_centre=auto",
                                   "track.sleeper.density=1097 kg/m^3"};
        const char *concrete[] = {"track.sleeper.material=elastic"};
        /* 1 %: the tolerance; the measured misses are noted. */
        energy_balance("composite, maxwell", composite, 6, 1e-2);
        energy_balance("concrete, elastic", concrete, 1, 1e-2);
    }
    return check_failures ? 1 : 0;
}
