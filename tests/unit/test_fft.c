/*
 * rv_fft against its conventions: the forward transform is
 * X_k = Σ_n x_n e^{−2πikn/N} (a component e^{+2πik₀n/N} lands in bin k₀),
 * the inverse is unscaled (inverse(forward(x)) = N·x), and Parseval's
 * identity Σ|x_n|² = (1/N) Σ|X_k|² holds; rv_spectrum_stats finds a sine's
 * frequency.  The stages' Fourier normalisations (ground2d's response
 * convolution, ground3d's F(ω) = Σ f(t) e^{−iωt} Δt and its inverse
 * (1/T) Σ) rest on these.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rv_fft.h"

/* A deterministic pseudo-random number in [−1, 1). */
static double lcg(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

int main(void)
{
    static const size_t sizes[] = {1, 2, 8, 1024, 65536};
    size_t q;
    unsigned long long seed = 12345;
    for (q = 0; q < sizeof sizes / sizeof sizes[0]; q++) {
        size_t n = sizes[q], k, best = 0;
        double *re = malloc(n * sizeof *re), *im = malloc(n * sizeof *im);
        double *r0 = malloc(n * sizeof *r0), *i0 = malloc(n * sizeof *i0);
        double et = 0.0, ef = 0.0, back = 0.0, scale = 0.0;
        char name[160];
        for (k = 0; k < n; k++) {
            r0[k] = re[k] = lcg(&seed);
            i0[k] = im[k] = lcg(&seed);
            et += re[k] * re[k] + im[k] * im[k];
            scale = fmax(scale, fabs(re[k]));
        }
        rv_fft(re, im, n, 0);
        for (k = 0; k < n; k++)
            ef += re[k] * re[k] + im[k] * im[k];
        /* round-off of log2(n) stages: 1e-12 is far above it, far below
           any error of normalisation (a factor 2 at least) */
        snprintf(name, sizeof name, "rv_fft: Parseval, sum |x|^2 = sum |X|^2 / N (N = %zu)", n);
        CHECK_REL(name, ef / (double)n, et, 1e-12);
        rv_fft(re, im, n, 1);
        for (k = 0; k < n; k++)
            back = fmax(back, fmax(fabs(re[k] / (double)n - r0[k]), fabs(im[k] / (double)n - i0[k])));
        snprintf(name, sizeof name, "rv_fft: the inverse is unscaled, inverse(forward(x)) = N x "
                 "(N = %zu)", n);
        CHECK(name, back <= 1e-12 * scale, "max error %.3g", back);
        /* the sign: e^{+2πi k0 n/N} goes to bin k0 alone */
        if (n >= 8) {
            size_t k0 = n / 8 + 1;
            for (k = 0; k < n; k++) {
                re[k] = cos(2.0 * M_PI * (double)(k0 * k % n) / (double)n);
                im[k] = sin(2.0 * M_PI * (double)(k0 * k % n) / (double)n);
            }
            rv_fft(re, im, n, 0);
            for (k = 1; k < n; k++)
                if (hypot(re[k], im[k]) > hypot(re[best], im[best]))
                    best = k;
            snprintf(name, sizeof name, "rv_fft: forward kernel e^{-2 pi i k n/N}: e^{+2 pi i "
                     "k0 n/N} is bin k0 with amplitude N (N = %zu)", n);
            CHECK(name, best == k0 && fabs(re[k0] - (double)n) < 1e-9 * (double)n,
                  "bin %zu, X[k0] = %g", best, re[k0]);
        }
        free(re);
        free(im);
        free(r0);
        free(i0);
    }
    {
        /* a 7 Hz sine sampled at 1 kHz for 2 s */
        size_t n = 2000, k;
        double *x = malloc(n * sizeof *x), f_dom, f_cut;
        rv_err e;
        for (k = 0; k < n; k++)
            x[k] = sin(2.0 * M_PI * 7.0 * (double)k * 1e-3);
        rv_err_clear(&e);
        rv_spectrum_stats(x, n, 1e-3, 0.99, &f_dom, &f_cut, &e);
        /* zero-padded to 8192 points: bins of 0.122 Hz */
        CHECK("rv_spectrum_stats: a 7 Hz sine's dominant frequency within a bin",
              fabs(f_dom - 7.0) < 0.13, "f_dom %g", f_dom);
        free(x);
    }
    return check_exit();
}
