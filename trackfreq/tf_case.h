/*
 * tf_case — the trackfreq part of a case file: the `trackfreq` section
 * (frequencies, vibration, loss factors, the bed's rise with frequency) and
 * the track it shares with track2d (track.*: rail, fastener, the beam
 * sleeper and its material, the support per rail seat), turned into the
 * periodic bay of tf_track.
 *
 * Damping in the frequency domain is hysteretic by default: loss factors
 * on the rail, the pad and the bed; the pad and the bed may instead be
 * viscous (trackfreq.pad.damping / bed.damping: viscous), with the time
 * domain's dashpots track.fastener.c and track.support.c.  The sleeper's
 * material gives its own: its loss factor, or for a generalized Maxwell
 * sleeper its exact complex modulus E*(ω) at every frequency.
 */
#ifndef TF_CASE_H
#define TF_CASE_H

#include "rv_case.h"
#include "t2_case.h"
#include "tf_track.h"
#include "tf_wheel.h"

enum { TF_VIBRATION_SYMMETRIC, TF_VIBRATION_ANTISYMMETRIC };
enum { TF_AT_SLEEPER, TF_AT_MID_SPAN };
enum { TF_ROUGH_ISO3095, TF_ROUGH_TABLE };
enum { TF_FILTER_HERTZ, TF_FILTER_NONE };
enum { TF_MONOBLOC, TF_BIBLOC };
enum { TF_DAMPING_HYSTERETIC, TF_DAMPING_VISCOUS };
enum { TF_WHEEL_RIGID, TF_WHEEL_MODAL };

typedef struct tf_rough_row {
    double wavelength;    /* m */
    double level;         /* dB re 1 µm */
} tf_rough_row;

typedef struct tf_case {
    double f_min, f_max;
    long f_count;
    int vibration;        /* TF_VIBRATION_* */
    int position;         /* TF_AT_*: where the wheel stands */
    long rail_elements;
    double rail_eta, pad_eta, bed_eta;
    int pad_damping, bed_damping;   /* TF_DAMPING_* */
    double bed_rise, bed_rise_from, bed_rise_to;
    double bed_centre_length, bed_centre_factor;
    int roughness;        /* TF_ROUGH_* */
    rv_rows rough_rows;   /* of tf_rough_row */
    int contact_filter;   /* TF_FILTER_* */
    double rail_head_radius;
    double air_density, sound_speed;
    long lines_per_band;
    int design;           /* TF_MONOBLOC, TF_BIBLOC */
    double block_length, block_width, block_height;
    double bar_width, bar_thickness, bar_E, bar_density;
    int wheel_model;      /* TF_WHEEL_* */
    rv_rows wheel_modes;  /* of tf_wheel_mode */
} tf_case;

const rv_schema *tf_case_schema(void);

/* Whether trackfreq reads the case key at path (a key of its own table, or
   one of track2d's it shares: the track, the wheelset's mass and static
   load, the contact): what a report lists of a trackfreq case. */
int tf_case_reads(const char *path);

/* Read the trackfreq section of a tree (after overrides); free with
   tf_case_free. */
int tf_case_load(const rv_tree *t, tf_case *c, rv_err *e);
void tf_case_free(tf_case *c);

/*
 * The bay of the case: track2d's track (t2, loaded from the same tree)
 * with the loss factors and frequencies of tf.  Fails (RV_EINPUT, naming
 * the key) for a rigid sleeper: the bay needs the beam sleeper.
 */
int tf_case_track(const rv_tree *tree, const t2_case *t2, const tf_case *tf,
                  tf_track_params *p, rv_err *e);

/* The sleeper's modulus at f relative to the one tf_case_track gave its
   elements (E*(ω)/E∞ for a Maxwell sleeper, 1 + iη for an elastic one). */
double complex tf_case_sleeper_modulus(const t2_case *t2, double f);

/* The frequencies of the receptance: f_count points log-spaced from f_min
   to f_max (f has f_count entries). */
void tf_case_frequencies(const tf_case *c, double *f);

#endif
