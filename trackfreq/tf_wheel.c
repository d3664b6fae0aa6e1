#include "tf_wheel.h"

#include <math.h>

double complex tf_wheel_receptance(const tf_wheel *w, double f)
{
    const double om = 2.0 * M_PI * f;
    double complex a = -1.0 / (w->mass * om * om);
    size_t n;
    for (n = 0; n < w->n_modes; n++) {
        const tf_wheel_mode *m = &w->modes[n];
        const double on = 2.0 * M_PI * m->frequency;
        a += 1.0 / (m->modal_mass * (on * on - om * om + 2.0 * I * m->damping * on * om));
    }
    return a;
}

double complex tf_contact_force(const tf_wheel *w, double f, double complex alpha_rail)
{
    return -1.0 / (tf_wheel_receptance(w, f) + 1.0 / w->k_contact + alpha_rail);
}
