/*
 * trackfreq's wheel on the rail (tf_wheel), checked on a track that is a
 * plain spring k_t(1 + iη) (receptance 1/(k_t(1 + iη))), where the moving
 * irregularity model is a mass on two springs in series and everything has
 * a closed form:
 *   - the P2 resonance, the peak of |F/r|, at √(k_e/M)/(2π),
 *     k_e = k_t·k_H/(k_t + k_H) (shifted by damping only to second order);
 *   - low frequencies: the mass barely moves, F/r → M·ω² (the roughness
 *     accelerates the wheel);
 *   - high frequencies: the mass stands still, F/r → −k_e.
 * And the modal wheel against a two-mass wheel solved directly: a mass M1
 * at the contact joined to m2 by a spring k2 with a dashpot c2 has, at M1,
 * the receptance (k2* − m2ω²)/((k2* − M1ω²)(k2* − m2ω²) − k2*²), k2* =
 * k2 + iωc2; its modes are the rigid body (M1 + m2) and one of
 * ω1² = k2(M1 + m2)/(M1·m2), modal mass M1(M1 + m2)/m2 at M1 and damping
 * ratio c2·ω1/(2k2) (the dashpot is stiffness-proportional), so the modal
 * sum must equal it to rounding.
 */
#include <complex.h>

#include "check.h"
#include "tf_wheel.h"

#define PI 3.14159265358979323846

int main(void)
{
    const tf_wheel w = {1000.0, 1.2e9, NULL, 0};
    const double kt = 1e8, eta = 0.05, ke = kt * w.k_contact / (kt + w.k_contact);
    const double fp2 = sqrt(ke / w.mass) / (2 * PI);
    double f, best = 0, fbest = 0;
    for (f = 0.5 * fp2; f <= 2 * fp2; f += 0.001 * fp2) {
        const double a = cabs(tf_contact_force(&w, f, 1.0 / (kt * (1 + I * eta))));
        if (a > best) {
            best = a;
            fbest = f;
        }
    }
    /* 0.5 %: the scan's step is 0.1 % and the damped peak lies within
       η²/8 ≈ 3e-4 of the undamped frequency. */
    CHECK_REL("wheel on a spring track: the P2 peak at sqrt(k_e/M)/(2 pi)", fbest, fp2, 5e-3);
    NOTE("P2 on a 100 MN/m spring with a 1.2 GN/m contact, 1 t: %.3f Hz (closed form %.3f Hz)",
         fbest, fp2);
    {
        /* 1 Hz: F/r = Mω²/(1 − Mω²/k_e) → Mω² to (Mω²/k_e) ≈ 4e-4. */
        const double om = 2 * PI;
        const double complex F = tf_contact_force(&w, 1.0, 1.0 / kt);
        CHECK_REL("wheel: at 1 Hz the roughness accelerates the wheel, F/r = M omega^2",
                  creal(F), w.mass * om * om, 1e-3);
    }
    {
        /* 50 kHz, far above P2 (here 50 Hz): F/r = −k_e/(1 − k_e/(Mω²)),
           within 1e-6 of −k_e. */
        const double complex F = tf_contact_force(&w, 5e4, 1.0 / kt);
        CHECK_REL("wheel: far above P2 the wheel stands still, F/r = -k_e", creal(F), -ke, 1e-5);
    }
    {
        const double M1 = 300.0, m2 = 200.0, k2 = 5e8, c2 = 2e4;
        const double w1 = sqrt(k2 * (M1 + m2) / (M1 * m2));
        const tf_wheel_mode mode = {w1 / (2 * PI), M1 * (M1 + m2) / m2, c2 * w1 / (2 * k2)};
        const tf_wheel mw = {M1 + m2, 1.2e9, &mode, 1};
        double worst = 0;
        for (f = 10.0; f <= 3000.0; f *= 1.05) {
            const double om = 2 * PI * f;
            const double complex k = k2 + I * om * c2;
            const double complex direct =
                (k - m2 * om * om) / ((k - M1 * om * om) * (k - m2 * om * om) - k * k);
            const double d = cabs(tf_wheel_receptance(&mw, f) - direct) / cabs(direct);
            if (d > worst)
                worst = d;
        }
        /* 1e-9: the two forms are algebraically equal; near the
           antiresonance the direct one loses a few digits. */
        CHECK("modal wheel: rigid body plus one mode equals the two-mass wheel solved directly "
              "(10 Hz - 3 kHz)", worst < 1e-9, "worst relative difference %.3g", worst);
        NOTE("modal wheel against the two-mass wheel: worst relative difference %.2e (mode at "
             "%.1f Hz)", worst, w1 / (2 * PI));
    }
    return check_failures ? 1 : 0;
}
