/*
 * g3_response — ground3d's Green's functions kept for later runs on the
 * same ground (`ground3d --unit-response FILE RECORDS...`, then `--response
 * FILE`): they depend only on the ground and the transform window, not on
 * the loads, so a sweep computes them once per distinct ground and every
 * run on it only superposes (g3_field.h).
 *
 * A response is made for the window that holds all its records' runs:
 * their common step and frequency range (each run then imposes the
 * response's f_max on itself, as ground2d's convolution does), the
 * longest FFT window any of them needs, and the range of source–receiver
 * distances of all of them (receivers and the surface profile).  A run
 * with a response checks its ground's key and that its own window fits
 * (g3_field_solve refuses one that does not).
 *
 * File (rv_cache.h):
 *     # format: railvib-green3d 1
 *     # key: <g3_ground_key>
 *     # dt_s, fft_length, f_max_Hz, sigma, r_min_m, r_max_m,
 *     # frequencies, points, bands, wavenumbers: <values>
 *     # data: binary
 * then 1.0, per frequency dr, r_hi and the count of its points, then
 * r·u_z and r·u_r of all points (real, imaginary).
 */
#ifndef G3_RESPONSE_H
#define G3_RESPONSE_H

#include <stdio.h>

#include "g3_field.h"

typedef struct g3_response {
    char *key;
    g3_bank bank;
} g3_response;

int g3_response_write(const g3_response *r, FILE *f, rv_err *e);

/* Read and check a response file (name for messages). */
int g3_response_read(FILE *f, const char *name, g3_response *r, rv_err *e);

void g3_response_free(g3_response *r);

/* The fingerprint of a response (of its header: key and window), which a
   PPV table made with it records (`# green_functions:`). */
unsigned long long g3_response_hash(const g3_response *r);

#endif
