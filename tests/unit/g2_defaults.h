/*
 * ground2d at its defaults, for the tests that measure the accuracy the
 * defaults give (test_ground: Lamb's problem; test_ground3d: the reference
 * layers against wavenumber integration): the program's own set-up
 * (g2_setup_init, g2_setup_time: the automatic frequency, element size,
 * domain and time step) under a Ricker line load given as a load record.
 */
#ifndef G2_DEFAULTS_H
#define G2_DEFAULTS_H

#include <stddef.h>

typedef struct defaults_run {
    size_t n, n_rec;
    double dt, f_max, h, width, depth;
    int dofs;
    double x[16];        /* the receivers' distances (the first 16) */
    double *vz, *vx;     /* n_rec × n, receiver-major */
} defaults_run;

/*
 * The velocities at the receivers over 0..dur of the case yaml (its ground
 * section) with "PATH=VALUE" overrides sets (NULL-terminated, may be NULL),
 * under a Ricker line load F(t) − F(0) N/m of centre frequency f0 and
 * delay t0.  Returns 0, or prints FAIL and returns -1.
 */
int run_defaults(const char *yaml, const char *const *sets, double f0, double t0, double dur,
                 defaults_run *out);

void defaults_free(defaults_run *d);

/* The Ricker force F(t) of unit peak, centre frequency f0 and delay t0
   (lamb2d_source's), that run_defaults loads the ground with. */
double defaults_ricker(double f0, double t0, double t);

#endif
