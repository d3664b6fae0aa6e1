/*
 * g3_field — the surface velocity field of many vertical point forces on a
 * layered half-space, each with its own time history: the superposition of
 * g3_green's Green's functions in the frequency domain.
 *
 * Fourier convention: F(ω) = Σ f(t) e^{−iωt} Δt (the forward FFT), time
 * factor e^{+iωt}; the window is the FFT length N·dt with the histories
 * zero-padded.  The spectra roll off as a raised cosine from 0.8·f_max to
 * f_max (no Gibbs ringing from a sharp cut).  Complex frequency: every history is multiplied by e^{−ω_I t}
 * before its transform and every velocity by e^{+ω_I t} after the inverse,
 * ω_I = σ/T, which evaluates the spectra at ω − iω_I: the wave-number
 * integrands' poles leave the real axis by ω_I/c, and what the periodic
 * transform would wrap from the end of the window to its start is damped
 * by e^{−σ} (exact for any medium, damped or not).  Velocity is iω times
 * displacement.  Frequencies above f_max are left out (the histories are
 * taken as band-limited there; the caller chooses f_max from their
 * spectra).
 *
 * At each frequency the Green's functions are tabulated once on a grid of
 * distances (step the slowest shear wavelength / points_per_wavelength,
 * from the nearest source–receiver distance to the farthest one that the
 * damping has not extinguished) and interpolated in r·G(r) (six-point
 * Lagrange) for every pair: the cost is the table (Bessel sums) plus sources × receivers.
 */
#ifndef G3_FIELD_H
#define G3_FIELD_H

#include <stddef.h>

#include "g3_green.h"

/* A point force: position (x across the track, y along it, m), the index of
   its history, a factor on it (a share of a spread load) and a delay (s,
   ≥ 0: the history starts that long after the window). */
typedef struct g3_source {
    double x, y;
    size_t load;
    double weight;
    double delay;
} g3_source;

/* A surface point. */
typedef struct g3_point {
    double x, y;
} g3_point;

typedef struct g3_bank g3_bank;

typedef struct g3_problem {
    const g3_layer *layers;
    size_t n_layers;
    const g3_source *src;
    size_t n_src;
    const double *loads;          /* n_loads × n_t force histories, N, at dt */
    size_t n_loads, n_t;
    double dt;
    double duration;              /* window at least this long (s) */
    const g3_point *rec;
    size_t n_rec;
    double f_max;                 /* highest frequency, Hz */
    double sigma;                 /* complex-frequency decay over the window */
    double k_factor;              /* wavenumbers up to k_factor·k_s of the slowest layer */
    double points_per_wavelength; /* Green's function table density */
    double extinction;            /* distances beyond which damping has taken
                                     a factor e^{-extinction} are left out
                                     (0: none left out) */
    size_t repeats;               /* the whole load set again, `repeats` − 1
                                     more times, each repeat_delay later (the
                                     cars of a train); 0 or 1: once */
    double repeat_delay;
    int rates;                    /* the histories are force rates (N/s):
                                     velocity = G·Ḟ, no constant load counts */
    size_t oversample;            /* output step dt/oversample (a power of
                                     two; 0 or 1: dt): the spectra are zero
                                     above f_max, so finer output is exact
                                     interpolation, and peaks between the
                                     loads' samples are not missed */
    const g3_bank *bank;          /* Green's functions computed before (a
                                     unit response, g3_response.h), on a
                                     window that holds this problem's; NULL:
                                     computed here */
    int progress;                 /* RV_PROGRESS_* (rv_progress.h): how far
                                     the Green's functions and the
                                     superposition have got, on stderr */
} g3_problem;

/*
 * The transform window a problem needs: the FFT length n at dt (a window
 * of n·dt, holding the longest block of sources and the Green's
 * functions' own duration), the frequencies to f_max, the decay σ, and the
 * range of source–receiver distances the tables must cover.  A bank made
 * for a window serves every problem on the same ground whose dt and σ
 * are the window's, whose f_max and own n are not larger and whose
 * distances lie in its range (the problem then uses the bank's n and its
 * frequencies up to its own f_max).
 */
typedef struct g3_window {
    double dt;
    size_t n;
    double f_max, sigma;
    double r_min, r_max;
} g3_window;

int g3_field_window(const g3_problem *p, g3_window *w, rv_err *e);

/*
 * The Green's functions of every frequency of window w, f/T for f = 0 ..
 * n_f (T = n·dt): r·u_z and r·u_r for a unit vertical force, tabulated on
 * a grid r_min + j·dr out to the distance damping leaves at that frequency
 * (r_hi).  Frequencies are computed in bands (f up to 1.25 times the
 * band's first, at most 64) that share one wavenumber sampling and one
 * grid of distances, each as fine as its finest member needs.  Only the
 * problem's ground and sampling settings (layers, k_factor,
 * points_per_wavelength, extinction) are used.
 */
struct g3_bank {
    g3_window w;
    size_t n_freq;
    double *dr, *r_hi;            /* per frequency */
    size_t *n_r, *off;            /* points and offset into hz, hr */
    double complex *hz, *hr;
    size_t n_total;               /* points in hz (and hr) */
    size_t n_k_total, n_r_total, n_bands;
};

int g3_bank_compute(const g3_problem *p, const g3_window *w, g3_bank *bk, rv_err *e);
void g3_bank_free(g3_bank *bk);

/* Velocities at the receivers: n_rec × n_t samples of each component
   (m/s; vz down +, vx across away from the track +, vy along +). */
typedef struct g3_result {
    size_t n_rec, n_t;
    double dt;
    double *vz, *vx, *vy;
    size_t n_freq;                /* frequencies computed */
    size_t n_k_total, n_r_total;  /* wavenumber and distance samples, summed */
    size_t n_bands;               /* bands the frequencies were computed in */
    double t_green, t_sum, t_back;  /* wall seconds: Green's functions (with the
                                       load spectra), superposition, inverse
                                       transforms */
} g3_result;

int g3_field_solve(const g3_problem *p, g3_result *r, rv_err *e);
void g3_result_free(g3_result *r);

#endif
