#include "rv_fft.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

size_t rv_fft_size(size_t n)
{
    size_t m = 1;
    while (m < n)
        m <<= 1;
    return m;
}

void rv_fft(double *re, double *im, size_t n, int inverse)
{
    size_t i, j, len;
    for (i = 1, j = 0; i < n; i++) {   /* bit reversal */
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j ^= bit;
        if (i < j) {
            double t = re[i];
            re[i] = re[j];
            re[j] = t;
            t = im[i];
            im[i] = im[j];
            im[j] = t;
        }
    }
    for (len = 2; len <= n; len <<= 1) {
        double ang = (inverse ? 2.0 : -2.0) * M_PI / (double)len;
        size_t half = len / 2, k;
        for (k = 0; k < half; k++) {
            /* Twiddles from cos/sin directly: no drift over long sizes. */
            double wr = cos(ang * (double)k), wi = sin(ang * (double)k);
            for (i = k; i < n; i += len) {
                size_t m = i + half;
                double xr = re[m] * wr - im[m] * wi;
                double xi = re[m] * wi + im[m] * wr;
                re[m] = re[i] - xr;
                im[m] = im[i] - xi;
                re[i] += xr;
                im[i] += xi;
            }
        }
    }
}

int rv_spectrum_stats(const double *x, size_t n, double dt, double share,
                      double *f_dom, double *f_cut, rv_err *e)
{
    size_t m = rv_fft_size(4 * n), k, half;
    double *re = calloc(m, sizeof *re), *im = calloc(m, sizeof *im);
    double best = -1.0, total = 0.0, acc = 0.0;
    if (!re || !im) {
        free(re);
        free(im);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    memcpy(re, x, n * sizeof *re);
    rv_fft(re, im, m, 0);
    half = m / 2;
    *f_dom = 0.0;
    for (k = 1; k <= half; k++) {
        double a = re[k] * re[k] + im[k] * im[k];
        total += a;
        if (a > best) {
            best = a;
            *f_dom = (double)k / ((double)m * dt);
        }
    }
    if (f_cut) {
        *f_cut = (double)half / ((double)m * dt);
        for (k = 1; k <= half; k++) {
            acc += re[k] * re[k] + im[k] * im[k];
            if (acc >= share * total) {
                *f_cut = (double)k / ((double)m * dt);
                break;
            }
        }
    }
    free(re);
    free(im);
    return RV_OK;
}
