/*
 * pl_power — the power flow of the composite-sleeper paper (Zhao, Gao &
 * Li, "Research on the Vibration Characteristics of a Track's Structure
 * Considering the Viscoelastic Properties of Recycled Composite Sleepers",
 * Appl. Sci. 2021, its §3.5) over a sweep: from each run's power-flow
 * record (track2d --power, rv_record.h), the level of every layer's band
 * power, L = 10·log10(|P|/1e-12 W) (dB re 1 pW), and how the runs differ.
 *
 * DIR/power-flow.tsv: `#` lines saying what it is and its conventions,
 * then columns run, each swept path (as runs.tsv writes them), f_c_Hz,
 * L_rail_dB, L_sleeper_in_dB, L_sleeper_out_dB, L_ballast_dB,
 * L_consumption_dB and signs: a row per run and band (a run without a
 * record has none).  A band power is a net flow and can be negative (the
 * consumption, where the sleeper gives back more than it takes): its level
 * is that of |P|, and `signs` has one character per layer in the columns'
 * order, '+' (P > 0), '-' (P < 0) or '0' (P = 0, level NA).
 *
 * Figures: plots/power-<layer>.png and .svg (rail, sleeper_in, sleeper_out,
 * ballast, consumption): band level against the band's centre frequency,
 * a curve per run named by its swept values, a ring round each band whose
 * power is negative; plots/power-along.png and .svg: the sleeper's output
 * at each bed point against its distance from the track centre, a panel
 * per run (the first PL_POWER_PANELS), a curve per band of PL_POWER_ALONG.
 */
#ifndef PL_POWER_H
#define PL_POWER_H

#include <stdio.h>

#include "pl_folder.h"
#include "pl_sweep.h"
#include "rv_record.h"

/* Runs drawn in power-along (panels of one picture stay readable). */
#define PL_POWER_PANELS 6

/*
 * The power level of P, 10·log10(|P|/1e-12 W), into *level (NaN for P = 0
 * or not finite), and its sign character ('+', '-', '0').
 */
char pl_power_signed_level(double P, double *level);

/* The band index of centre f (10·log10 f rounded): the same band whether
   a record gives the exact centre 10^(b/10) or the nominal one. */
int pl_power_band(double f);

/* Add the band of centre f to the sorted set bands[0..*n) (room for one
   more), unless it is there. */
void pl_power_band_add(int *bands, size_t *n, double f);

/* Band b's nominal centre as ISO 266 names it ("31.5"). */
void pl_power_band_name(int b, char *buf, size_t size);

/*
 * The runs a figure along the sleeper draws (power-along, sleeper-along),
 * a panel each: the first PL_POWER_PANELS with has[r] into drawn[]
 * (*panels of them); *more: how many runs with has[r] are left out.
 */
void pl_power_panels(const pl_sweep *s, const unsigned char *has, size_t *drawn,
                     size_t *panels, size_t *more);

/* Panel q (run r) of such a figure: its "panel" label ("run N: values")
   into labels l, and into data d the gap before its block that gnuplot's
   index counts (none before the first). */
void pl_power_panel(const pl_sweep *s, size_t r, size_t q, FILE *d, FILE *l);

/*
 * power-flow.tsv and the figures into batch b (nothing when no run has a
 * power-flow record): pw[r] is run r's record when has[r].
 */
int pl_power_write(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                   pl_batch *b, rv_err *e);

/*
 * The report's section (Markdown): what the layers are and the
 * conventions, each run's total power per layer, and per layer a table of
 * the band-level differences of runs 2, 3, ... from run 1.
 */
void pl_power_markdown(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                       FILE *md);

#endif
