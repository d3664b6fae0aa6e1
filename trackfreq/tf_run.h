/*
 * tf_run — one trackfreq case over its frequencies: the periodic track's
 * receptances at the wheel, the contact force of the moving irregularity
 * model per metre of roughness, and the sleeper's deflection along its
 * length (per newton at the contact), at every frequency of the case.
 *
 * The track is tf_case_track's bay with the sleeper's modulus set at each
 * frequency (tf_case_sleeper_modulus: a Maxwell sleeper's E*(ω)); the
 * wheel (tf_wheel) is the wheelset's share on the rail, half
 * vehicle.wheelset.mass, on the Hertz spring linearised at the static wheel
 * load (track2d's contact keys and t2_case_wheel_load).
 */
#ifndef TF_RUN_H
#define TF_RUN_H

#include "tf_case.h"
#include "tf_wheel.h"

typedef struct tf_result {
    size_t n;                  /* frequencies */
    double *f;                 /* Hz */
    double complex *direct;    /* rail at the wheel, m/N */
    double complex *transfer;  /* rail half a bay away (mid-span, or over the sleeper), m/N */
    double complex *force;     /* contact force per metre of roughness, N/m */
    size_t sleeper_nodes;      /* the half sleeper's nodes */
    double *sleeper_x;         /* their distance from the track centre, m */
    double complex *sleeper;   /* n × sleeper_nodes: deflection per newton, m/N */
    tf_wheel wheel;
} tf_result;

/* Run the case (tree for the places in messages). */
int tf_run(const rv_tree *tree, const t2_case *t2, const tf_case *tf, tf_result *r, rv_err *e);
void tf_result_free(tf_result *r);

/*
 * The sleeper's sound power in one-third-octave bands (Nielsen, §4–5).
 * Each band of the case's frequency range that the roughness spectrum
 * covers at the train's speed (λ = V/f) is excited by the roughness's rms
 * in it, r_b (tf_excitation_bands: the contact filter included), as a
 * harmonic of amplitude √2·r_b; the sleeper's velocities per metre of
 * roughness, iω·u·F/r, give its reference power W_ref = ρcA<v²> and the
 * radiated W = σ·W_ref (tf_sleeper_power over the whole sleeper's base, two
 * halves, mirrored by the vibration's symmetry), averaged over
 * lines_per_band frequencies spread evenly in log f across the band.
 */
typedef struct tf_power {
    size_t nb;
    double *fc;               /* Hz */
    double *W_ref, *W, *sigma;/* W, W, — */
    double *r_rms;            /* the band's roughness excitation, m */
    double *F_rms;            /* the band's contact force, N */
    double *v_rail;           /* the rail's velocity at the contact, rms, m/s */
    double *v_sleeper;        /* the radiating base's, rms over time and area, m/s */
    size_t nodes;             /* the half sleeper's nodes */
    double *x_along;          /* their distance from the track centre, m */
    double *v_along;          /* nb × nodes: the sleeper's rms velocity at each, m/s */
    double Lw_A, Lw_ref_A;    /* A-weighted totals of W and W_ref, dB re 1e-12 W */
    double patch_radius;      /* m (0: no contact filter) */
    double area;              /* the radiating base, m² */
} tf_power;

int tf_sound_power(const rv_tree *tree, const t2_case *t2, const tf_case *tf, tf_power *pw,
                   rv_err *e);
void tf_power_free(tf_power *pw);

#endif
