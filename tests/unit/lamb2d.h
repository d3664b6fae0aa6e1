/*
 * lamb2d — reference solution of the 2D (plane-strain) Lamb problem, the
 * independent truth the ground-vibration tests compare against.
 *
 * PROBLEM
 *   Homogeneous isotropic elastic half-space z >= 0 (z points DOWN, into the
 *   medium), plane strain in (x, z), density rho, P speed cp, S speed cs,
 *   mu = rho cs^2, lambda = rho (cp^2 - 2 cs^2).  Any Poisson ratio with a
 *   positive bulk modulus and nu < 1/2 is accepted (cp^2 > 4/3 cs^2); the
 *   tests use 0 <= nu <= 0.49.  A vertical LINE load (force per unit length
 *   along y, N/m) acts at the surface point x = 0, pointing DOWN:
 *       traction on z = 0:  sigma_zz(x, 0, t) = -F(t) delta(x),
 *                           sigma_xz(x, 0, t) = 0,
 *       F(t) = F0 r(t),  r(t) = (1 - 2 pi^2 f0^2 (t-t0)^2) exp(-pi^2 f0^2 (t-t0)^2)
 *   (the Ricker wavelet; F0 is its peak value in N/m).
 *
 * OUTPUT CONVENTIONS
 *   Receivers on the free surface at x > 0.  vz is the vertical particle
 *   velocity, positive DOWN (same sense as the load); vx the horizontal one,
 *   positive AWAY from the load (+x).  Samples at t_k = k dt, k = 0..n-1.
 *   With these signs the static limits are (Flamant; Johnson, "Contact
 *   mechanics", 1985, sec. 2.2), per unit static load F:
 *       u_z(x) = -(1-nu)/(pi mu) ln|x| + const     (downward bowl, log
 *                                                   constant undefined in 2D)
 *       u_x(x) = -sign(x) / (4 (lambda + mu))       (toward the load)
 *
 * SOURCE TIME FUNCTION
 *   The Ricker wavelet is used untruncated on (-inf, inf).  The brief's load
 *   "acts from t = 0", i.e. is r(t) H(t); the two differ only by the
 *   wavelet's tail before t = 0, which is below |r(0)| and decays like a
 *   Gaussian.  To keep that difference negligible the functions require
 *   f0 t0 >= 1 (|r(0)| <= 1.0e-3 there; 1.8e-5 for f0 = 20 Hz, t0 = 0.06 s).
 *
 * METHOD A — closed-form Green's function (lamb2d_surface_velocity)
 *   Laplace transform in t (s), Fourier in x (k; u(x) = (1/2pi) int u^(k)
 *   e^{ikx} dk).  Potentials, the two stress conditions and the radiation
 *   condition give the surface displacements
 *       u^_z(k,s) =  F^(s) hs2 nu_p / (mu R),
 *       u^_x(k,s) = -i k F^(s) (2k^2 + hs2 - 2 nu_p nu_s) / (mu R),
 *       R = (2k^2 + hs2)^2 - 4 k^2 nu_p nu_s,  nu_c = sqrt(k^2 + s^2/c^2),
 *       hs2 = s^2/cs^2
 *   (Lamb 1904; Achenbach, "Wave propagation in elastic solids", 1973,
 *   ch. 7; with s = -i omega, R is the Rayleigh denominator
 *   (2k^2 - ks^2)^2 - 4 k^2 nu_p nu_s).  The Cagniard-de Hoop path
 *   (de Hoop 1960) k = i s t/x, wrapped around the branch cut, turns the
 *   inverse transform into a Laplace integral in t, so the impulse response
 *   (displacement per unit impulse F = delta(t), in m per N s/m) is explicit.
 *   With slownesses sp = 1/cp, ss = 1/cs, sr = 1/cR, y = t/x, and
 *       a = sqrt(y^2 - sp^2),  b = sqrt(|y^2 - ss^2|),  c = ss^2 - 2 y^2:
 *     t < x/cp:            gz = gx = 0
 *     x/cp < t < x/cs:     gz = -ss^2/(pi mu x) * a c^2 / (c^4 + 16 y^4 a^2 b^2)
 *                          gx = +ss^2/(pi mu x) * 2 y a b c / (c^4 + 16 y^4 a^2 b^2)
 *     t > x/cs:            gz = -ss^2/(pi mu x) * a / Rr(y),  Rr = c^2 - 4 y^2 a b
 *                          gx = 0
 *   plus the Rayleigh-pole terms (Rr(sr) = 0, the pole sits on the path):
 *     gz contains          Az / (t - x/cR)         (principal value)
 *     gx contains          Bx delta(t - x/cR)
 *       Az = -sqrt(sr^2 - sp^2) ss^2 / (pi mu Rr'(sr)) > 0,
 *       Bx = -sr (c + 2ab)|_{y=sr} / (mu Rr'(sr)) < 0,
 *   both independent of x (a plane Rayleigh wave does not spread).  These
 *   are the expressions of Miklowitz, "The theory of elastic waves and
 *   waveguides", 1978, for Lamb's line-load problem (there in tau = cp t/x
 *   and k = cp/cs; his Rayleigh delta is in tau, i.e. Bx = his * x/cp).
 *   The velocity is v = g * F' (F' analytic).  The convolution is done by
 *   composite 16-point Gauss-Legendre quadrature in the delay tau on fixed
 *   panels: a cosine map on (x/cp, x/cs) and a square map after x/cs absorb
 *   the square-root branch points; the principal value is done by
 *   subtracting Az F'(t - tR)/(tau - tR) and adding its integral (a log) in
 *   closed form; the delta is exact.
 *
 * METHOD B — frequency-wavenumber integration (lamb2d_surface_velocity_fk)
 *   The same u^(k,s) on the complex frequency s = eps + i omega (eps > 0
 *   moves the Rayleigh pole and branch points a distance eps/c below the
 *   real k axis), integrated over real k >= 0 by graded composite Gauss
 *   quadrature (cosine transform for u_z, sine transform for u_x).  The 1/k
 *   large-k tails are subtracted and done in closed form: their
 *   coefficients are the static ones, Cz = 1/(2 mu (1 - cs^2/cp^2)) and
 *   Cx = -1/(2 (lambda + mu)); the O(k^-3) remainder is integrated to a
 *   finite kmax and the rest added from its asymptotic expansion.  Then
 *   V(s) = s F^(s) u^(s) with the analytic (two-sided) Ricker transform
 *   F^(s) = F0 (-s^2/(2 pi^2 f0^2)) (sqrt(pi)/(pi f0))
 *           exp(s^2/(4 pi^2 f0^2) - s t0),
 *   a direct Fourier sum over omega_j = 2 pi j / T (T = twice the longer of
 *   the record and the Rayleigh pulse's passage, eps T = 6), and
 *   multiplication by exp(+eps t) (the usual complex-frequency technique).
 *   Shares no code with method A beyond the material set-up.
 *
 * ACCURACY AND COST (measured with a driver outside the tree)
 *   Method A is converged to ~1e-11 (relative L2; halving the panels or
 *   going to 24-point rules changes nothing above that); method B to
 *   ~3e-8 for velocity and ~5e-7 for displacement.  For rho = 1800,
 *   cs = 142, cp = cs sqrt(2(1-nu)/(1-2nu)) = 265.66 (nu = 0.3), f0 = 20 Hz,
 *   t0 = 0.06 s, F0 = 1 N/m, x = 3, 6, 10 m, 0..0.3 s at dt = 1e-4 s, B
 *   matches A to a relative L2 error of 1.5e-8, 1.7e-8, 1.6e-8 (vz) and
 *   2.9e-9, 4.5e-9, 4.3e-10 (vx), in about 3 ms (A) and 9-13 ms (B) per
 *   receiver.  Over nu = -0.2..0.49 and x = 0.01..150 m the worst A-B
 *   velocity difference seen is 3e-8.  Independent checks: the
 *   closed-form identity int gx dt + Bx = -1/(4(lambda+mu)) (static u_x)
 *   holds to 1e-14; Bx/(pi Az) equals the textbook Rayleigh H/V ratio
 *   (2 - xi - 2 q r)/(q xi) (0.68125 at nu = 1/4) to 10 digits; gz, gx and
 *   Bx coincide with Miklowitz's expressions; the far-field vertical
 *   Rayleigh peak tends to 4 Az F0 pi^(3/2) f0 at t0 + x/cR; and for f0 -> 0
 *   vz(x1) - vz(x2) -> F'(t) (1-nu)/(pi mu) ln(x2/x1) (0.4 % off at 0.1 Hz,
 *   x = 3/10 m, error ~ f0^1.8) and vx -> -F'(t)/(4(lambda+mu)) (error
 *   ~ f0 x/c, 2 % at 0.1 Hz, 3 m), the Flamant solution.
 *
 * STYLE: every function returns 0 on success or a LAMB2D_E* code, writes
 * through pointers, keeps no state and allocates nothing.
 */
#ifndef LAMB2D_H
#define LAMB2D_H

#include <stddef.h>

enum {
    LAMB2D_OK = 0,
    LAMB2D_EINVAL = 1,    /* a NULL pointer, non-finite or out-of-range input */
    LAMB2D_EMATERIAL = 2, /* cs <= 0, rho <= 0, or cp^2 <= 4/3 cs^2 */
    LAMB2D_ESOURCE = 3,   /* f0 <= 0 or f0 t0 < 1 (wavelet not started at t=0) */
    LAMB2D_ENOCONV = 4    /* Rayleigh root not found (cannot happen for valid input) */
};

typedef struct {
    double rho, cp, cs; /* kg/m^3, m/s, m/s */
    double f0, t0, F0;  /* Ricker peak frequency (Hz), delay (s), peak (N/m) */
} lamb2d_problem;

/* Rayleigh speed cR (0 < cR < cs), root of (2 - xi)^2 = 4 sqrt(1-xi)
   sqrt(1 - xi cs^2/cp^2), xi = cR^2/cs^2, found by bisection. */
int lamb2d_rayleigh_speed(double cp, double cs, double *cr);

/* Surface particle velocity (m/s) at x > 0 (vz down-positive, vx +x)
   into caller-owned arrays of n samples, method A (Cagniard-de Hoop
   Green's function convolved with F').  Either output may be NULL (not
   computed); n == 0 is a no-op.  Cost grows with n and with the number of
   1/f0 periods the record spans, not with x. */
int lamb2d_surface_velocity(const lamb2d_problem *p, double x, double dt,
                            size_t n, double *vz, double *vx);

/* The same by method B (frequency-wavenumber integration).  Cost grows
   with f0 x/cR and with the record length in periods. */
int lamb2d_surface_velocity_fk(const lamb2d_problem *p, double x, double dt,
                               size_t n, double *vz, double *vx);

/* Surface displacement (uz down-positive, ux +x), methods A and B. */
int lamb2d_surface_displacement(const lamb2d_problem *p, double x, double dt,
                                size_t n, double *uz, double *ux);
int lamb2d_surface_displacement_fk(const lamb2d_problem *p, double x,
                                   double dt, size_t n, double *uz,
                                   double *ux);

/* Regular part of the impulse response (m per N s/m) at x > 0, time t:
   gz and gx above, without the Rayleigh delta of gx.  gz has the pole
   Az/(t - x/cR); at t = x/cR exactly it returns LAMB2D_EINVAL. */
int lamb2d_green_surface(double rho, double cp, double cs, double x,
                         double t, double *gz, double *gx);

/* The Rayleigh-pole coefficients above, both in m per (N/m): Az of the
   principal-value term Az/(t - x/cR) of gz, Bx of the delta
   Bx delta(t - x/cR) of gx.  With them the far-field Rayleigh pulse is
   vz = Az PV int F'(t - tau)/(tau - tR) dtau, vx = Bx F'(t - tR). */
int lamb2d_rayleigh_terms(double rho, double cp, double cs, double *az,
                          double *bx);

/* Static Flamant coefficients per unit line load: u_z = -cz ln x + const,
   u_x = ux (x > 0): cz = (1-nu)/(pi mu), ux = -1/(4 (lambda + mu)). */
int lamb2d_static_surface(double rho, double cp, double cs, double *cz,
                          double *ux);

/* The load F(t) and its derivative F'(t) (either may be NULL). */
int lamb2d_source(const lamb2d_problem *p, double t, double *f,
                  double *dfdt);

#endif
