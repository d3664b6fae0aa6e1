/*
 * rv_cache — files a stage writes to hand a costly intermediate result to
 * later runs of itself on the same machine (ground2d's unit responses,
 * ground3d's Green's functions): text header lines "# name: value" in a
 * fixed order, ending with "# data: binary", then native-endian doubles,
 * the first of them 1.0 so that a file from a machine of another byte
 * order is recognised.  They are caches, not an exchange format.
 *
 * The readers name the file and line in their messages, say which program
 * makes such a file (`made_by`, e.g. "ground2d --unit-response"), and
 * check a header's promised sizes against the file's length before
 * anything is allocated, so a damaged or hostile header cannot make a
 * reader allocate more than the file holds.
 */
#ifndef RV_CACHE_H
#define RV_CACHE_H

#include <stdio.h>

#include "rv_err.h"

/* Read header line "# want: value" (*value malloc'd); *line_no counts. */
int rv_cache_line(FILE *f, const char *name, const char *made_by, const char *want,
                  char **value, size_t *line_no, rv_err *e);

/* The same for a finite number > 0 (positive) or ≥ 0. */
int rv_cache_num(FILE *f, const char *name, const char *made_by, const char *want,
                 int positive, double *v, size_t *line_no, rv_err *e);

/* The same for a whole number (0 … 1e12). */
int rv_cache_count(FILE *f, const char *name, const char *made_by, const char *want,
                   size_t *v, size_t *line_no, rv_err *e);

/* The "# data: binary" line, the byte-order mark, and that exactly
   n_doubles more doubles follow when f is a regular file. */
int rv_cache_data(FILE *f, const char *name, const char *made_by, size_t n_doubles,
                  size_t *line_no, rv_err *e);

/* Write "# data: binary" and the byte-order mark. */
void rv_cache_data_write(FILE *f);

/* Read n doubles; a short read is a truncated file. */
int rv_cache_read(FILE *f, const char *name, double *x, size_t n, rv_err *e);

/* Read n doubles into *x (malloc'd; NULL on failure), the buffer grown as
   they arrive: a stream that promises more than it holds (a pipe, whose
   length cannot be checked first) costs no more memory than it holds. */
int rv_cache_read_alloc(FILE *f, const char *name, size_t n, double **x, rv_err *e);

/* Nothing may follow the promised data. */
int rv_cache_end(FILE *f, const char *name, rv_err *e);

/* A 64-bit fingerprint of a text (FNV-1a), for headers that say which
   cache a result came from. */
unsigned long long rv_cache_hash(const char *text);

#endif
