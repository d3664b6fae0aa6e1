/*
 * pl_sound — the sleepers' sound power over a sweep of trackfreq runs
 * (Nielsen, "Acoustic optimization of railway sleepers"): each run's sound
 * power record (`-o sound-power.tsv`, format railvib-sleeper-power 1) and
 * receptance record (`--receptance receptance.tsv`, railvib-receptance 1),
 * and sleeper velocity record (`--sleeper sleeper-velocity.tsv`,
 * railvib-sleeper-velocity 1: the rms velocity at each node of the half
 * sleeper, band by band), read by their columns' names (columns may be
 * added at the end), and what a sweep makes of them:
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
 * - DIR/sleeper-velocity.tsv: a row per run, band and node — run, each
 *   swept path, f_c_Hz, x_m, v_rms_m_s (the record's) and L_v_dB =
 *   20·log10(v_rms/1e-9 m/s);
 * - figures: receptance (magnitude, log-log, and phase), contact-force and
 *   sound-power-bands (a curve per run), lw_a_vs_PATH (with the fit),
 *   sleeper-along (L_v against the distance from the track centre, a panel
 *   per run, the first PL_POWER_PANELS, a curve per band of every other
 *   one or fewer: at most PL_SOUND_ALONG_CURVES).
 */
#ifndef PL_SOUND_H
#define PL_SOUND_H

#include <stdio.h>

#include "pl_fit.h"
#include "pl_folder.h"
#include "pl_sweep.h"

#define PL_SOUND_FORMAT "railvib-sleeper-power"
#define PL_RECEPTANCE_FORMAT "railvib-receptance"
#define PL_SLEEPER_FORMAT "railvib-sleeper-velocity"

/* The bands sleeper-along draws at most (the script's distinct line types
   less one: curves a colour each). */
#define PL_SOUND_ALONG_CURVES 7

/* The reference of the velocity levels, m/s (ISO 1683). */
#define PL_SOUND_V_REF 1e-9

typedef struct pl_sound {
    double lw_a_dB, lw_ref_a_dB;   /* the record's A-weighted totals */
    size_t n_bands;
    double *f_c, *lw, *force;      /* f_c_Hz, Lw_dB, force_rms_N per band */
    size_t n_freq;                 /* 0: no receptance record */
    double *f, *rec_abs, *rec_phase;  /* f_Hz, abs_m_N, phase_rad */
    size_t n_along, n_nodes;       /* rows and nodes a band (0: no sleeper
                                      velocity record) */
    double *al_f, *al_x, *al_v;    /* f_c_Hz, x_m, v_rms_m_s: band by band,
                                      node by node from the track centre */
} pl_sound;

/* Which record a first line says: 1 sound power, 2 receptance, 3 sleeper
   velocity, 0 none of them. */
int pl_sound_kind(const char *first_line);

/*
 * Read a sound power record (into p's totals and bands) or a receptance
 * record (its frequencies) from f, named path in messages: RV_EINPUT with
 * path:line for a missing total or column, or a value that is not a finite
 * number.
 */
int pl_sound_read_power(FILE *f, const char *path, pl_sound *p, rv_err *e);
int pl_sound_read_receptance(FILE *f, const char *path, pl_sound *p, rv_err *e);

/*
 * Read a sleeper velocity record (its rows into p's al_*) from f, named
 * path in messages: RV_EINPUT with path:line for a missing column or
 * `# bands:`, `# nodes:` or `# rows:` line, a value that is not a finite
 * number, a negative velocity, a row out of the record's order (each band
 * its nodes from the track centre out, x at or above 0 increasing, the
 * same nodes every band, band centres increasing), a row count other than
 * the header's (bands × nodes).
 */
int pl_sound_read_sleeper(FILE *f, const char *path, pl_sound *p, rv_err *e);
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
