/*
 * pl_sound — the sleepers' sound power over a sweep of trackfreq runs
 * (Nielsen, "Acoustic optimization of railway sleepers"): each run's sound
 * power record (`-o sound-power.tsv`, format railvib-sleeper-power 1) and
 * receptance record (`--receptance receptance.tsv`, railvib-receptance 1),
 * read by their columns' names (columns may be added at the end), and what
 * a sweep makes of them:
 *
 * - DIR/sound-power.tsv: a row per run — run, each swept path (as
 *   runs.tsv writes it), Lw_A_dB and Lw_ref_A_dB (the records' `# Lw_A_dB:`
 *   and `# Lw_ref_A_dB:`, the same numbers), the loudest band (Lw_max_dB,
 *   f_Lw_max_Hz), the largest band contact force (force_max_N,
 *   f_force_max_Hz) and the receptance's peak (receptance_peak_Hz,
 *   receptance_peak_m_N);
 * - DIR/sound-power-bands.tsv: f_c_Hz, then Lw_NNNN_dB per run, side by
 *   side (NA where a run lacks the band);
 * - DIR/sound-power-regression.tsv: Lw_A against each numeric swept path
 *   that takes at least two values, per condition (the combination of the
 *   other swept values), every model of pl_fit with regression.tsv's
 *   columns after `x` (the path); the family is logarithmic (Lw_A = a +
 *   b·ln x: a level in dB against the logarithm of a stiffness, b·ln 10 dB a
 *   decade) where every x is positive, else linear (regression.model
 *   overrides it);
 * - figures: receptance (magnitude, log-log, and phase), contact-force and
 *   sound-power-bands (a curve per run), lw_a_vs_PATH (with the fit).
 */
#ifndef PL_SOUND_H
#define PL_SOUND_H

#include <stdio.h>

#include "pl_fit.h"
#include "pl_folder.h"
#include "pl_sweep.h"

#define PL_SOUND_FORMAT "railvib-sleeper-power"
#define PL_RECEPTANCE_FORMAT "railvib-receptance"

typedef struct pl_sound {
    double lw_a_dB, lw_ref_a_dB;   /* the record's A-weighted totals */
    size_t n_bands;
    double *f_c, *lw, *force;      /* f_c_Hz, Lw_dB, force_rms_N per band */
    size_t n_freq;                 /* 0: no receptance record */
    double *f, *rec_abs, *rec_phase;  /* f_Hz, abs_m_N, phase_rad */
} pl_sound;

/* Which of the two a record's first line says: 1 sound power, 2
   receptance, 0 neither. */
int pl_sound_kind(const char *first_line);

/*
 * Read a sound power record (into p's totals and bands) or a receptance
 * record (its frequencies) from f, named path in messages: RV_EINPUT with
 * path:line for a missing total or column, or a value that is not a finite
 * number.
 */
int pl_sound_read_power(FILE *f, const char *path, pl_sound *p, rv_err *e);
int pl_sound_read_receptance(FILE *f, const char *path, pl_sound *p, rv_err *e);
void pl_sound_free(pl_sound *p);

/* The receptance's peak (largest magnitude) and its frequency: NaN, NaN
   without a record. */
void pl_sound_peak(const pl_sound *p, double *f_Hz, double *abs_m_N);

/*
 * Fit Lw_A against x (n points; NaN points left out) with every model, the
 * family `model` (≥ 0) or, when −1, logarithmic if every x > 0 else linear
 * chosen as best (pl_fit_pool): fits[PL_N_MODELS] out; RV_EINPUT when no
 * model can be fitted.
 */
int pl_sound_fit(const double *x, const double *lw, size_t n, int model, pl_fit *fits,
                 rv_err *e);

/* The tables and figures above into batch b (nothing when no run has a
   record): snd[r] is run r's when has[r]. */
int pl_sound_write(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                   pl_batch *b, rv_err *e);

/* The report's section (Markdown): what trackfreq computes, each run's
   A-weighted totals, the loudest band, the fits' slopes. */
void pl_sound_markdown(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                       FILE *md);

#endif
