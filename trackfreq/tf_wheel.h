/*
 * tf_wheel — the wheel on the rail in the moving irregularity model
 * (Nielsen, "Acoustic optimization of railway sleepers", §3): the wheelset
 * stands still above a chosen point of the track and the combined
 * wheel/rail roughness is pulled between them at the train's speed, a
 * relative displacement r(ω) at the contact.
 *
 * Method.  e^{iωt}, downward positive, receptances as displacement over the
 * force on the body along that force.  The contact spring k_H (the Hertz
 * law linearised at the static wheel load, 3/(2G)·Q^(1/3)) is compressed by
 * δ = z_wheel − w_rail − r; the wheel (receptance α_w) feels −F, the rail (α_r, the track's
 * direct receptance) +F, so
 *     F = −r / (α_w + α_c + α_r),   α_c = 1/k_H.
 * The rail and sleeper then move as the track's transfer receptances times
 * F.  The P2 resonance is where α_w + α_c + α_r is smallest: the unsprung
 * mass on the contact and track springs in series.
 *
 * The wheel's receptance at the contact is a rigid mass, −1/(M·ω²), plus
 * by choice its flexible modes as a modal sum,
 *     α_w = −1/(M·ω²) + Σ_n 1 / (m_n·(ω_n² − ω² + 2iζ_n·ω_n·ω)),
 * each mode n of natural frequency ω_n, damping ratio ζ_n and modal mass
 * m_n as seen at the contact (the mass for which the mode's shape is 1
 * there): the form a measured or computed wheel receptance is fitted in.
 */
#ifndef TF_WHEEL_H
#define TF_WHEEL_H

#include <complex.h>
#include <stddef.h>

/* A flexible mode of the wheel at the contact. */
typedef struct tf_wheel_mode {
    double frequency;     /* Hz, > 0 */
    double modal_mass;    /* kg, at the contact */
    double damping;       /* ratio ζ of critical */
} tf_wheel_mode;

typedef struct tf_wheel {
    double mass;          /* kg: the wheelset's share on this rail (rigid) */
    double k_contact;     /* N/m: the linearised Hertz spring */
    const tf_wheel_mode *modes;  /* borrowed, n_modes of them (may be NULL) */
    size_t n_modes;
} tf_wheel;

/* The wheel's receptance at f (Hz), m/N: the rigid mass and the modes. */
double complex tf_wheel_receptance(const tf_wheel *w, double f);

/* The contact force per metre of roughness at f, N/m: −1/(α_w + α_c + α_r),
   alpha_rail the track's direct receptance at the contact (m/N). */
double complex tf_contact_force(const tf_wheel *w, double f, double complex alpha_rail);

#endif
