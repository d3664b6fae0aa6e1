/*
 * tf_radiation — the sound power a vibrating flat surface in an infinite
 * rigid baffle radiates into the half-space above it, by the discretised
 * Rayleigh integral, and the sleeper's reference and radiated power of
 * Nielsen's "Acoustic optimization of railway sleepers" (§4–5: W_ref =
 * ρ·c·A_proj·<v²>, W = σ·W_ref).
 *
 * Method and conventions.  Harmonic motion is e^{iωt}: a complex amplitude
 * v means the real velocity Re(v·e^{iωt}), whose time-average square is
 * |v|²/2.  The surface is N small cells (centres r_j, areas S_j) of normal
 * velocity v_j, uniform on each cell.  Rayleigh's integral gives the
 * pressure on cell i as p_i = Σ_j Z_ij·v_j / S_i with, for i ≠ j,
 *     Z_ij = (iωρ/2π)·S_i·S_j·e^{−ikR_ij}/R_ij,   k = ω/c,
 * (a baffled point source; the outgoing wave of e^{iωt} is e^{−ikR}), and
 * for i = j the radiation impedance of a baffled rigid circular piston of
 * the cell's area (radius a = √(S/π)):
 *     Z_ii = ρ·c·S·[1 − J1(2ka)/(ka) + i·H1(2ka)/(ka)],
 * H1 the Struve function.  The time-average power is
 *     W = ½·Re(Σ_i Σ_j v_i*·Z_ij·v_j) = ½·Σ_i Σ_j Re Z_ij·Re(v_i*·v_j),
 * the second form because Z is symmetric (Z_ij = Z_ji, reciprocity), so
 * only Re Z_ij = (ωρ/2π)·S_i·S_j·sin(kR_ij)/R_ij enters.  That kernel is
 * the Fourier transform of a spherical shell, a positive function, so W ≥ 0
 * for any field: a negative W would betray a sign error.  The radiation
 * efficiency is σ = W / (ρ·c·S·<|v|²>/2), S = Σ S_j, <|v|²> the
 * area-weighted mean.
 *
 * Cost.  tf_radiator_new computes the N(N−1)/2 distances once and keeps
 * only the distinct ones (a regular grid of n cells has about n distinct
 * offsets) and, per pair, the index of its distance, so a frequency costs
 * one sine per distinct distance, one J1 per cell and N(N−1)/2
 * multiply-adds.  J1 and Y1 are j1() and y1() of <math.h> (POSIX/XSI,
 * exposed by glibc under _DEFAULT_SOURCE, which the Makefile sets).
 *
 * Default discretisation.  tf_cells_for gives ≥ TF_CELLS_PER_WAVELENGTH
 * (6) cells per acoustic wavelength at the highest frequency of interest
 * (TF_FMAX_DEFAULT, 2 kHz: λ = 0.17 m in air, cells ≤ 28 mm), where the
 * midpoint rule on each cell keeps σ of a rigid circular piston within
 * 1.3 % up to ka = 10 (0.7 % at twice as many cells per side; the tests).
 */
#ifndef TF_RADIATION_H
#define TF_RADIATION_H

#include <complex.h>
#include <stddef.h>
#include <stdint.h>

#include "rv_err.h"

#define TF_CELLS_PER_WAVELENGTH 6

/* The most cells a radiator takes: its n(n − 1)/2 pairs cost 20 bytes
   each (distance, sorted copy, cluster index), so 14 000 cells hold 2 GB
   at most while it is made (a mono-bloc's base has 14 000 cells of a
   sixth of the wavelength at about 8 kHz). */
#define TF_RADIATOR_CELLS_MAX 14000
#define TF_FMAX_DEFAULT 2000.0   /* Hz */
#define TF_RHO_AIR 1.2           /* kg/m³, the paper's air */
#define TF_C_AIR 340.0           /* m/s */

/* A flat surface as cells: centres (x, y) in m and areas in m².  The
   caller owns it; tf_surface_free releases the arrays. */
typedef struct tf_surface {
    size_t n;
    double *x, *y, *area;
} tf_surface;

/* Allocate n cells (zeroed) into s. */
int tf_surface_alloc(tf_surface *s, size_t n, rv_err *e);

/* Free the arrays and zero s.  Accepts NULL and an already freed s. */
void tf_surface_free(tf_surface *s);

/*
 * A mono-bloc sleeper's base: the rectangle length × width (m) centred at
 * the origin, length along x, as n_len × n_wid equal cells.
 */
int tf_surface_strip(tf_surface *s, double length, double width, size_t n_len, size_t n_wid,
                     rv_err *e);

/*
 * A bi-bloc sleeper's base: two blocks of block × width (m) at the two ends
 * of a sleeper of the given overall length (x from −length/2 to length/2),
 * each as n_block × n_wid equal cells.  The connecting bar between them is
 * a thin steel section (angle or tube) taken to radiate nothing: no cells
 * lie in the gap, which is part of the rigid baffle.  Needs 2·block ≤
 * length (2·block = length is the mono-bloc strip).
 */
int tf_surface_bibloc(tf_surface *s, double length, double block, double width, size_t n_block,
                      size_t n_wid, rv_err *e);

/*
 * The default number of cells along a side of size (m): the smallest n
 * with size/n ≤ λ/TF_CELLS_PER_WAVELENGTH, λ = c/fmax (at least 1).
 */
int tf_cells_for(double size, double fmax, double c, size_t *n, rv_err *e);

/* The frequency-independent part of the radiation of a surface: a copy of
   its cells, the distinct distances, each pair's distance index. */
typedef struct tf_radiator {
    tf_surface s;       /* owned copy of the surface */
    size_t nd;          /* number of distinct distances */
    double *dist;       /* the nd distinct distances, m, increasing */
    uint32_t *pair;     /* pair (i < j) in row order: index into dist */
} tf_radiator;

/* Precompute the distances of surface s (≥ 1 cell, areas > 0, no two
   centres closer than 1e-9 of the surface's extent) into a new *r. */
int tf_radiator_new(tf_radiator **r, const tf_surface *s, rv_err *e);

/* Free *r and set it NULL.  Accepts NULL and *r == NULL. */
void tf_radiator_free(tf_radiator **r);

/*
 * The full impedance matrix Z (N×N, row-major, N = r->s.n, caller's
 * storage, in N·s/m: Pa·m² of force per m/s) at frequency f (Hz > 0) in
 * air of density rho (kg/m³) and sound speed c (m/s).  For the pressure field
 * and for checks; the power needs only its real part (tf_radiated_power).
 */
int tf_radiation_impedance(const tf_radiator *r, double f, double rho, double c,
                           double complex *Z, rv_err *e);

/* The radiated power *W (W) of cell velocities v[0..N) (m/s, complex
   amplitudes) at frequency f (Hz > 0), air rho (kg/m³), c (m/s). */
int tf_radiated_power(const tf_radiator *r, const double complex *v, double f, double rho,
                      double c, double *W, rv_err *e);

/* The radiation efficiency *sigma = W / (ρ·c·S·<|v|²>/2) of the same (v
   not all zero). */
int tf_radiation_efficiency(const tf_radiator *r, const double complex *v, double f, double rho,
                            double c, double *sigma, rv_err *e);

/*
 * The sleeper's powers from the beam model's velocities: vn[0..nn) the
 * complex normal velocities (m/s, uniform across the width) at the half
 * sleeper's nodes xn[0..nn) (m from the track centre, increasing, xn[0] =
 * 0, the last at or beyond every cell's |x|); parity +1 mirrors them with
 * the same sign onto x < 0 (symmetric track vibration), −1 with the
 * opposite sign (antisymmetric: the field is odd, so vn[0] should be 0,
 * as the beam model gives it, else the field jumps at the centre).  They
 * are interpolated linearly onto the cells of r (a tf_surface_strip or
 * tf_surface_bibloc centred on the track centre).  Outputs:
 *   *W_ref = ρ·c·A·<v²>, A the cells' area and <v²> = Σ S_j·|v_j|²/(2A) the
 *            time- and space-averaged square velocity on the cells (the
 *            paper's eq. 1–2 with its nodal sum replaced by the cells, so
 *            that σ = W/W_ref exactly);
 *   *W     = the Rayleigh-integral power, = σ·W_ref;
 *   *sigma = W/W_ref (0 if the sleeper is at rest).
 * Any output may be NULL.
 */
int tf_sleeper_power(const tf_radiator *r, const double *xn, const double complex *vn, size_t nn,
                     int parity, double f, double rho, double c, double *W_ref, double *W,
                     double *sigma, rv_err *e);

/* The Struve function H1(x), x ≥ 0 (series below 20, asymptotic above;
   absolute error under 1e-8). */
double tf_struve_h1(double x);

#endif
