/*
 * rv_fft — radix-2 complex FFT, and the spectral quantities the stages
 * need (dominant frequency, the frequency below which a signal has a given
 * share of its energy).
 */
#ifndef RV_FFT_H
#define RV_FFT_H

#include <stddef.h>

#include "rv_err.h"

/* In-place FFT of n (a power of two) complex values re[], im[];
   inverse != 0 computes the unscaled inverse. */
void rv_fft(double *re, double *im, size_t n, int inverse);

/* Smallest power of two >= n. */
size_t rv_fft_size(size_t n);

/*
 * Amplitude spectrum of x (n samples at dt), zero-padded to a power of two
 * at least pad·n:  the frequency of its largest amplitude above 0 Hz
 * (f_dom), and the frequency below which `share` of the energy lies (f_cut;
 * may be NULL).
 */
int rv_spectrum_stats(const double *x, size_t n, double dt, double share,
                      double *f_dom, double *f_cut, rv_err *e);

#endif
