/*
 * g3_green — surface Green's functions of a horizontally layered
 * viscoelastic half-space for a vertical point force on its surface.
 *
 * Method (Kausel & Roësset, "Stiffness matrices for layered soils", BSSA
 * 71, 1981; Kausel, "Fundamental Solutions in Elastodynamics", 2006): in the
 * frequency–radial-wavenumber domain each layer is a 4×4 P-SV stiffness
 * matrix relating the Hankel amplitudes [ũ_r, ũ_z] of its top and bottom to
 * the tractions there, the last layer a 2×2 half-space matrix.  The layers
 * are condensed from the bottom up (block Gauss elimination), and the
 * surface flexibility F(k, ω) — ũ_z = F_zz P, ũ_r = F_rz P — is the inverse
 * of the condensed 2×2 matrix.  The matrices are written with decaying
 * exponentials only, in a form that also avoids the cancellation of the
 * classical one at large k and small kh, so thick layers, high frequency
 * and high wavenumber are all stable.
 *
 * Conventions: time factor e^{+iωt}; z down; a force P > 0 pushes down;
 * u_z > 0 is down, u_r > 0 away from the force.  Hysteretic damping ξ of a
 * layer: μ* = μ(1 + 2iξ), λ* + 2μ* = (λ + 2μ)(1 + 2iξ) for ω > 0.  A complex
 * frequency ω − iω_I (ω_I ≥ 0) may be used: it moves every pole off the real
 * wavenumber axis (the time response is multiplied back by e^{ω_I t}).
 *
 * The displacements at distance r are Hankel transforms,
 *     u_z(r) = (P/2π) ∫ F_zz(k) J0(kr) k dk,   u_r(r) = (P/2π) ∫ F_rz(k) J1(kr) k dk,
 * evaluated by the midpoint rule after the kernel's behaviour at large k —
 * that of a half-space of the top layer, ∝ 1/k plus a 1/k³ correction — is
 * subtracted and transformed in closed form.  Sampling: Δk at most half of
 * π/r_max and of the nearest pole's distance from the axis; k up to a
 * multiple of the slowest layer's shear wavenumber.
 */
#ifndef G3_GREEN_H
#define G3_GREEN_H

#include <complex.h>
#include <stddef.h>

#include "rv_err.h"

/* One layer (the last one is the half-space; its thickness is ignored). */
typedef struct g3_layer {
    double thickness;   /* m */
    double cs, cp;      /* shear and compression wave speeds, m/s */
    double rho;         /* kg/m³ */
    double damping;     /* hysteretic damping ratio ξ */
} g3_layer;

/* A layered half-space at one (complex) frequency: the complex moduli and
   wavenumbers of its layers. */
typedef struct g3_medium {
    size_t n;                    /* layers, the last a half-space */
    const g3_layer *layers;
    double complex omega;        /* ω − iω_I, rad/s */
    double complex *mu, *ks2, *kp2;  /* per layer: μ*, (ω/c_s*)², (ω/c_p*)² */
} g3_medium;

/* Prepare the medium at frequency omega (complex); layers are not copied. */
int g3_medium_init(g3_medium *m, const g3_layer *layers, size_t n, double complex omega,
                   rv_err *e);
void g3_medium_free(g3_medium *m);

/* Surface flexibility at radial wavenumber k > 0: ũ_z = *fzz P, ũ_r = *frz P
   for a vertical surface force P (Hankel amplitudes, m/N·m²). */
void g3_flexibility(const g3_medium *m, double k, double complex *fzz, double complex *frz);

/* The flexibility of a homogeneous half-space of layer 0's material in
   closed form (the Rayleigh denominator): for tests of the assembly. */
void g3_halfspace_flexibility(const g3_medium *m, double k, double complex *fzz,
                              double complex *frz);

/*
 * Bessel functions J0 and J1 for the transforms, from a table on [0, x_max]
 * with cubic Hermite interpolation (the derivatives J0' = −J1 and
 * J1' = J0 − J1/x are exact): |error| < 1e-9; libm's j0/j1 beyond x_max.
 * The table is the caller's (one per run, shared by all frequencies).
 */
typedef struct g3_bessel {
    double h, inv_h, x_max;
    size_t n;
    double *node;       /* per x = i·h, i <= n: J0, J1, J1' = J0 − J1/x */
} g3_bessel;

int g3_bessel_init(g3_bessel *b, double x_max, rv_err *e);
void g3_bessel_free(g3_bessel *b);
double g3_bessel_j0(const g3_bessel *b, double x);
double g3_bessel_j1(const g3_bessel *b, double x);
/* Both at once (the transforms' inner loop). */
void g3_bessel_j01(const g3_bessel *b, double x, double *J0, double *J1);

/* K0 (Abramowitz & Stegun 9.8.5–6: relative error < 2e-7), for the closed
   form of the subtracted asymptote. */
double g3_k0(double x);

/*
 * The static surface Green's functions of the layers — the limit ω → 0 of
 * the kernels, with the moduli of ω > 0 (loss factor 1 + 2iξ) or of ω = 0 —
 * tabulated once on a geometric grid of distances.  Every frequency's
 * kernel has the same large-wavenumber behaviour (to a correction
 * O(k_s²/k²)), whatever the layering: subtracting the static kernel and
 * adding back this table leaves a remainder that k_factor·k_s of the
 * slowest layer resolves, where the half-space asymptote of the top layer
 * alone needs k ≫ 1/(its thickness).  The static transform itself
 * subtracts the top layer's 1/k and integrates the rest, which decays like
 * e^{−2kh}, to 30/h.
 */
typedef struct g3_static {
    double r0, ratio;           /* r_j = r0·ratio^j */
    size_t n;
    double complex *hz, *hr;    /* r·u_z, r·u_r on the grid, unit force */
    double complex mu0;         /* the top layer's μ (for outside the grid) */
    double nu0;
} g3_static;

int g3_static_init(g3_static *s, const g3_layer *layers, size_t n, int loss,
                   const g3_bessel *b, double r_min, double r_max, rv_err *e);
void g3_static_free(g3_static *s);

/* u_z and u_r of the static table at r (interpolated; beyond the grid the
   top layer's half-space). */
void g3_static_at(const g3_static *s, double r, double complex *uz, double complex *ur);

/*
 * The wavenumber sampling of one frequency's transforms, two midpoint
 * segments: [0, k1] finely, where the poles and branch points of the
 * waves are (k up to twice the slowest shear wave's), and [k1, k_max]
 * coarser, where the kernel is smooth and only J0(k·r_max) must be
 * resolved.
 */
typedef struct g3_sampling {
    double dk1, dk2;    /* steps, rad/m */
    size_t n1, n2;      /* samples: k = (i + ½)·dk1, then k1 + (i + ½)·dk2 */
} g3_sampling;

/*
 * The sampling for distances up to r_max at this frequency: Δk1 =
 * ½·min(π/r_max, the nearest pole's distance from the real axis as
 * estimated from the slowest-decaying shear wave), Δk2 = ½·π/r_max; k_max
 * = k_factor·|k_s| of the slowest layer (the static kernel is subtracted:
 * what remains decays like the dynamic correction).
 */
g3_sampling g3_sampling_for(const g3_medium *m, double r_max, double k_factor);

/* The number of wavenumber samples. */
size_t g3_sampling_count(g3_sampling smp);

/*
 * The Green's functions at one frequency on a grid of distances: for a unit
 * vertical surface force, the surface displacements uz[j] and ur[j] at
 * r_j = r0 + j·dr (r0 > 0), j < n_r.
 */
int g3_green_grid(const g3_medium *m, const g3_bessel *b, const g3_static *st,
                  g3_sampling smp, double r0, double dr, size_t n_r, double complex *uz,
                  double complex *ur, rv_err *e);

/*
 * The same for n_w frequencies omega[q] at once, on one wavenumber sampling
 * and one grid of distances (each at least as fine as any of the
 * frequencies needs): uz[q·n_r + j].  The Bessel functions J(k_i r_j) are
 * the same for all of them, so they are evaluated once and the sums over
 * k are matrix products (BLAS dgemm) — the cost of a band of frequencies
 * is little more than that of its highest one.  The frequencies must all
 * have a real part > 0, or be one frequency without (ω = −iω_I, with st
 * the static table without loss).  ws: the matrices' memory, kept from
 * one call to the next (zeroed before the first; g3_workspace_free after
 * the last), or NULL for memory of this call's own.
 */
typedef struct g3_workspace {
    double *B0, *B1, *C0, *C1;   /* Bessel matrices and products, grown as needed */
    size_t n_B0, n_B1, n_C0, n_C1;
    double *Wz, *Wr;             /* a band's weighted kernels */
    size_t n_Wz, n_Wr;
} g3_workspace;

void g3_workspace_free(g3_workspace *w);

int g3_green_band(const g3_layer *layers, size_t n_layers, const double complex *omega,
                  size_t n_w, const g3_bessel *b, const g3_static *st, g3_sampling smp,
                  double r0, double dr, size_t n_r, g3_workspace *ws, double complex *uz,
                  double complex *ur, rv_err *e);

#endif
