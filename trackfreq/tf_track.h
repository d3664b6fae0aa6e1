/*
 * tf_track — the periodic ballasted track in the frequency domain: one
 * sleeper bay as a finite-element substructure, the infinite track by the
 * dynamic stiffness of its two semi-infinite ends (Nielsen, "Acoustic
 * optimization of railway sleepers", §2, and the difference-equation
 * method it cites).
 *
 * Method.  Steady harmonic vibration u·e^{iωt}, downward positive.  The bay
 * is one rail span of length L in Rayleigh–Timoshenko elements (t2_beam),
 * the sleeper's rail seat under its middle node, so that its two end nodes
 * are mid-spans; a pad (spring k_p(1 + iη_p) and dashpot c_p) joins the rail
 * to half a sleeper, itself in Rayleigh–Timoshenko elements from the track
 * centre (node 0) to its end, each element on a Winkler bed (bed modulus
 * k_b(1 + iη_b) + iωc_b per length, its consistent matrix).  Symmetric
 * track vibration (both rails in phase) holds the sleeper's rotation at the
 * centre at zero; antisymmetric (in antiphase) its deflection.  The rail
 * and sleeper have loss factors η (complex moduli).  The bay's dynamic
 * stiffness D(ω) = K − ω²M, condensed onto its end DOFs (w, θ at each end),
 * gives the transfer matrix T of the state (u, p) — the end displacements
 * and the force the left neighbour applies — from one bay to the next.  Its
 * eigenvalues come in pairs λ, 1/λ: the two with |λ| < 1 are the waves that
 * decay to the right, whose eigenvectors (U, P) give the dynamic stiffness
 * of the semi-infinite track to the right, K_R = P·U⁻¹; the two with
 * |λ| > 1 give that of the track to the left, K_L.  The loaded bay with
 * those two stiffnesses at its ends is the infinite track, exactly (within
 * the elements' discretisation): no long finite track, no reflections.
 *
 * A bay with `uniform` set is a rail on a continuous foundation instead
 * (no pad, no sleeper): the closed-form infinite beam checks the method.
 */
#ifndef TF_TRACK_H
#define TF_TRACK_H

#include <complex.h>
#include <stddef.h>

#include "rv_err.h"

#define TF_SLEEPER_ELEMS_MAX 64

typedef struct tf_sleeper_element {
    double length;       /* m */
    double EI, kGA;      /* N·m², N (at the storage modulus) */
    double m, mr2;       /* kg/m, kg·m */
    double bed_k;        /* bed modulus under it, N/m per m (N/m²) */
    double bed_c;        /* bed dashpot under it, N·s/m per m */
} tf_sleeper_element;

typedef struct tf_track_params {
    double L;                    /* bay length (sleeper spacing), m */
    int rail_elements;           /* even, >= 2 */
    double rail_EI, rail_kGA, rail_m, rail_mr2, rail_eta;
    int rail_euler_bernoulli;    /* 1: bending only (no shear, no rotary inertia);
                                    0: Rayleigh–Timoshenko */
    int uniform;                 /* 1: the rail on a continuous foundation */
    double found_k, found_eta;   /* uniform: N/m², loss factor */
    double pad_k, pad_eta, pad_c;            /* per rail seat */
    int antisymmetric;           /* 0 symmetric, 1 antisymmetric vibration */
    size_t sleeper_elements;
    tf_sleeper_element sleeper[TF_SLEEPER_ELEMS_MAX];  /* from the centre out */
    size_t seat_node;            /* sleeper node under the rail seat */
    double sleeper_eta;          /* the sleeper's loss factor */
    double bed_eta;              /* the bed's loss factor */
    double bed_f1, bed_f2, bed_factor; /* the bed modulus times 1 below f1,
                                          bed_factor above f2, linear between
                                          (bed_factor 1: constant) */
} tf_track_params;

typedef struct tf_track tf_track;

/* Check the parameters and prepare the bay (its element matrices). */
int tf_track_new(const tf_track_params *p, tf_track **out, rv_err *e);
void tf_track_free(tf_track **t);

/*
 * The sleeper's complex modulus relative to the one its elements' EI and
 * kGA were given at, for the frequencies to come: 1 + iη by default (the
 * sleeper_eta loss factor); a viscoelastic sleeper sets E*(ω)/E before
 * each frequency (its generalized Maxwell modulus).
 */
void tf_track_sleeper_modulus(tf_track *t, double complex ratio);

/* DOFs of the bay: rail node i's w and θ (nodes 0..rail_elements, 0 and
   the last at mid-span, rail_elements/2 above the sleeper), and the
   sleeper node j's w (j from the track centre). */
size_t tf_track_dofs(const tf_track *t);
int tf_track_rail_w(const tf_track *t, int node);
int tf_track_sleeper_w(const tf_track *t, size_t node);

/*
 * The infinite track's response at frequency f (Hz) to a unit harmonic
 * downward force on the rail at node `load_node` of the bay: u (n complex
 * amplitudes per newton, m/N and rad/N, n = tf_track_dofs) — the direct and
 * transfer receptances of every DOF of the loaded bay.
 */
int tf_track_response(tf_track *t, double f, int load_node, double complex *u, rv_err *e);

/*
 * The dynamic stiffness of the bay condensed onto its end DOFs at f:
 * Dc (4×4, row-major, DOFs w_L, θ_L, w_R, θ_R; forces applied on the bay)
 * — what a long finite track is chained from (the tests' second method).
 */
int tf_track_condensed(tf_track *t, double f, double complex Dc[16], rv_err *e);

#endif
