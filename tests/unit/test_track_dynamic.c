/*
 * track2d dynamics (issue 2, items 3–5): the 10-DOF vehicle's mean contact
 * forces, energy conservation without damping, convergence in dt and mesh,
 * and the seed's trends for unsupported sleepers and speed.
 */
#include "check.h"
#include "t2_testutil.h"

static double peak_force(const char *const *sets, int n, t2_result *keep)
{
    t2_case c;
    t2_model m;
    t2_result r;
    rv_err e;
    double p;
    rv_err_clear(&e);
    tu_case(&c, "name: dyn\n", sets, n);
    tu_model(&m, &c);
    if (t2_run(&m, NULL, NULL, 0, &r, &e) != RV_OK) {
        printf("FAIL run: %s\n", e.msg);
        exit(1);
    }
    p = r.peak_force;
    if (keep)
        *keep = r;
    else
        t2_result_free(&r);
    t2_model_free(&m);
    t2_case_free(&c);
    return p;
}

static void mean_contact_force(void)
{
    const char *sets[] = {"track.unsupported.count=0", "vehicle.speed=100 km/h"};
    t2_case c;
    t2_model m;
    t2_result r;
    rv_err e;
    int k;
    rv_err_clear(&e);
    tu_case(&c, "name: smooth\n", sets, 2);
    tu_model(&m, &c);
    if (t2_run(&m, NULL, NULL, 0, &r, &e) != RV_OK) {
        printf("FAIL run: %s\n", e.msg);
        exit(1);
    }
    for (k = 0; k < 4; k++) {
        /* Independent truth: the half vehicle's weight shared by statics,
           (Mc/2/4 + Mt/2/2 + Mw/2)·g per wheel, from Table 2 directly. */
        double Q = (39600.0 / 8.0 + 3500.0 / 4.0 + 2000.0 / 2.0) * 9.81;
        char name[128];
        NOTE("wheel %d: mean contact force %.2f N, static %.2f N (%+.4f %%), "
             "least %.1f N", k + 1, r.mean_wheel_force[k], Q,
             100.0 * (r.mean_wheel_force[k] / Q - 1.0), r.min_wheel_force[k]);
        snprintf(name, sizeof name, "10-DOF at 100 km/h, smooth track: wheel %d mean "
                 "contact force equals the static wheel load within 1 %%", k + 1);
        CHECK_REL(name, r.mean_wheel_force[k], Q, 0.01);
        snprintf(name, sizeof name, "10-DOF at 100 km/h, smooth track: wheel %d keeps "
                 "contact", k + 1);
        CHECK(name, r.min_wheel_force[k] > 0.5 * Q, "least force %.1f N",
              r.min_wheel_force[k]);
    }
    t2_result_free(&r);
    t2_model_free(&m);
    t2_case_free(&c);
}

/*
 * Free vibration without damping: the vehicle stands on the track (speed 0)
 * over a void, its body and first wheel are given a velocity, and the
 * energy (kinetic + elastic + contact and support potentials − work of
 * gravity) is followed for 0.3 s.
 */
static double energy_drift(const char *contact, const char *voids,
                           const char *gamma, const char *beta)
{
    char cm[64], vc[64], ga[64], be[64];
    const char *sets[] = {cm, vc, ga, be, "track.fastener.c=0", "track.support.c=0",
                          "vehicle.primary.c=0", "vehicle.secondary.c=0",
                          "track.unsupported.gap=0.2 mm"};
    t2_case c;
    t2_model m;
    t2_sim *sim = NULL;
    t2_state st;
    rv_err e;
    double *v, E0, Ekick, drift = 0.0;
    int i;
    snprintf(cm, sizeof cm, "contact.model=%s", contact);
    snprintf(vc, sizeof vc, "track.unsupported.count=%s", voids);
    snprintf(ga, sizeof ga, "solver.newmark.gamma=%s", gamma);
    snprintf(be, sizeof be, "solver.newmark.beta=%s", beta);
    rv_err_clear(&e);
    tu_case(&c, "name: energy\n", sets, 9);
    c.speed = 0.0;  /* standing vehicle: the loads do no work */
    tu_model(&m, &c);
    if (t2_sim_new(&m, &sim, &e) || t2_sim_static(sim, 32.0, &e)) {
        printf("FAIL energy setup: %s\n", e.msg);
        exit(1);
    }
    t2_sim_state(sim, &st);
    v = calloc((size_t)m.n, sizeof *v);
    v[m.vehicle0] = 0.1;                 /* body, m/s downward */
    v[t2_dof_wheel(&m, 0)] = 0.3;        /* wheel 1 */
    t2_sim_set_velocity(sim, v);
    E0 = t2_sim_energy(sim);
    Ekick = 0.5 * (0.5 * c.body_mass * 0.01 + 0.5 * c.wheelset_mass * 0.09);
    for (i = 0; i < 3000; i++) {
        double d;
        if (t2_sim_step(sim, &e) != RV_OK) {
            printf("FAIL energy step: %s\n", e.msg);
            exit(1);
        }
        d = fabs(t2_sim_energy(sim) - E0) / Ekick;
        if (d > drift)
            drift = d;
    }
    free(v);
    t2_sim_free(&sim);
    t2_model_free(&m);
    t2_case_free(&c);
    return drift;
}

static void energy(const char *contact, const char *voids, double tol,
                   const char *label)
{
    char name[200];
    double drift = energy_drift(contact, voids, "0.5", "0.25");
    NOTE("energy, %s: largest change %.3g of the energy given", label, drift);
    snprintf(name, sizeof name, "energy conserved without damping, %s", label);
    CHECK(name, drift < tol, "largest change %.3g of the kick energy (limit %.3g)",
          drift, tol);
}

static void convergence(void)
{
    const char *cases[][2] = {{"track.unsupported.count=1", "vehicle.speed=100 km/h"},
                              {"track.unsupported.count=2", "vehicle.speed=200 km/h"}};
    int i;
    for (i = 0; i < 2; i++) {
        const char *base[] = {cases[i][0], cases[i][1]};
        const char *fine_dt[] = {cases[i][0], cases[i][1], "solver.dt=5e-5 s"};
        const char *fine_mesh[] = {cases[i][0], cases[i][1],
                                   "track.rail.elements_per_bay=8"};
        double p0 = peak_force(base, 2, NULL);
        double pdt = peak_force(fine_dt, 3, NULL);
        double pm = peak_force(fine_mesh, 3, NULL);
        char name[200];
        NOTE("%s, %s: peak %.2f N; dt/2 %+.4f %%; 2x elements %+.4f %%", cases[i][0],
             cases[i][1], p0, 100 * (pdt / p0 - 1), 100 * (pm / p0 - 1));
        /* 0.5 %: far below the tens of per cent the study compares, and
           the same order as the ground stage's reuse tolerance. */
        snprintf(name, sizeof name, "convergence: halving dt changes the peak support "
                 "force < 0.5 %% (%s, %s)", cases[i][0], cases[i][1]);
        CHECK_REL(name, pdt, p0, 0.005);
        snprintf(name, sizeof name, "convergence: doubling elements per bay changes "
                 "the peak < 0.5 %% (%s, %s)", cases[i][0], cases[i][1]);
        CHECK_REL(name, pm, p0, 0.005);
    }
}

/*
 * The seed's trends (seed 003, Figures 5, 8, 10): at 50 and 200 MN/m,
 * 100 and 200 km/h, voids deep enough to stay open (3 mm, sleepers that
 * hang).  One void raises the adjacent sleeper's peak force, two raise it
 * more, and faster trains raise it.
 */
static void trends(void)
{
    const char *ks[] = {"50 MN/m", "200 MN/m"};
    const char *vs[] = {"100 km/h", "200 km/h"};
    double F[2][2][3];
    int ki, vi, n;
    for (ki = 0; ki < 2; ki++)
        for (vi = 0; vi < 2; vi++)
            for (n = 0; n < 3; n++) {
                char k[64], v[64], cnt[64];
                const char *sets[] = {k, v, cnt, "track.unsupported.gap=3 mm"};
                snprintf(k, sizeof k, "track.support.k=%s", ks[ki]);
                snprintf(v, sizeof v, "vehicle.speed=%s", vs[vi]);
                snprintf(cnt, sizeof cnt, "track.unsupported.count=%d", n);
                F[ki][vi][n] = peak_force(sets, 4, NULL);
            }
    for (ki = 0; ki < 2; ki++) {
        char name[200];
        for (vi = 0; vi < 2; vi++) {
            NOTE("k = %s, v = %s: peak adjacent support force %.0f / %.0f / %.0f N "
                 "for 0/1/2 voids; ratios 1:0 = %.3f (seed 1.39 at 50 MN/m), "
                 "2:1 = %.3f (seed 1.28)", ks[ki], vs[vi], F[ki][vi][0], F[ki][vi][1],
                 F[ki][vi][2], F[ki][vi][1] / F[ki][vi][0], F[ki][vi][2] / F[ki][vi][1]);
            snprintf(name, sizeof name, "trend: k = %s, v = %s: one void raises the "
                     "adjacent peak force, two raise it more", ks[ki], vs[vi]);
            CHECK(name, F[ki][vi][1] > 1.05 * F[ki][vi][0] &&
                  F[ki][vi][2] > 1.05 * F[ki][vi][1], "%.0f, %.0f, %.0f",
                  F[ki][vi][0], F[ki][vi][1], F[ki][vi][2]);
        }
        for (n = 0; n < 3; n++) {
            const double seed[3] = {4.6, 13.2, 25.6};
            NOTE("k = %s, %d void(s): 100 -> 200 km/h %+.1f %% (seed %+.1f %% at "
                 "50 MN/m)", ks[ki], n, 100 * (F[ki][1][n] / F[ki][0][n] - 1), seed[n]);
            snprintf(name, sizeof name, "trend: k = %s, %d void(s): the peak force "
                     "rises from 100 to 200 km/h", ks[ki], n);
            CHECK(name, F[ki][1][n] > F[ki][0][n], "%.0f -> %.0f", F[ki][0][n],
                  F[ki][1][n]);
        }
        snprintf(name, sizeof name, "trend: k = %s: the speed effect grows with the "
                 "number of voids (seed: +4.6 < +13.2 < +25.6 %%)", ks[ki]);
        CHECK(name, F[ki][1][1] / F[ki][0][1] > F[ki][1][0] / F[ki][0][0] &&
              F[ki][1][2] / F[ki][0][2] > F[ki][1][1] / F[ki][0][1], "not ordered");
    }
}

int main(void)
{
    mean_contact_force();
    /* Average acceleration conserves the energy of a linear system exactly;
       what is left is round-off of 3000 solves without iterative refinement
       (measured 3e-9 of the kick), so 1e-7. */
    energy("linear", "0", 1e-7, "linear contact, supported track");
    /* With Hertz contact and a closing void the trapezoidal rule's error is
       O(dt²) per cycle; at dt = 1e-4 s it stays below 1e-4 of the energy. */
    energy("hertz", "1", 1e-3, "Hertz contact over a 0.2 mm void");
    {
        /* Negative control: γ = 0.6 (β = 0.3025) damps numerically; the
           energy check must see it. */
        double d = energy_drift("linear", "0", "0.6", "0.3025");
        NOTE("energy with numerical damping (γ = 0.6): change %.3g", d);
        CHECK("energy check detects a dissipative integrator (γ = 0.6)", d > 1e-3,
              "change only %.3g", d);
    }
    convergence();
    trends();
    return check_exit();
}
