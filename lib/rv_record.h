/*
 * rv_record — the text records stages exchange (SPEC §5): `#` header lines
 * "key: value", one column-header line, then tab-separated rows, C locale,
 * numbers that read back exactly.
 */
#ifndef RV_RECORD_H
#define RV_RECORD_H

#include <stddef.h>
#include <stdio.h>

#include "rv_err.h"

#define RV_LOAD_FORMAT "railvib-load"
#define RV_LOAD_VERSION 1

/* The header of a load record (track2d → ground2d). */
typedef struct rv_load_header {
    char case_name[128];
    long sleeper;             /* the sleeper whose support force this is */
    double spacing_m;
    double peak_force_N, peak_time_s, peak_sleeper_displacement_m;
    double support_k_N_m;     /* the support stiffness of the run */
    double speed_m_s;
    long rows;                /* the rows that follow (0: not said; a record
                                 that says is checked against it, so a cut
                                 at a line boundary is caught) */
} rv_load_header;

/* A load record read back. */
typedef struct rv_load {
    rv_load_header h;
    size_t n;
    double *t, *force;      /* owned */
} rv_load;

/*
 * Read a load record from f (name used in messages, e.g. "stdin").  Rejects
 * another format or version, a missing header key or column, a non-number,
 * NaN/Inf, a sleeper that is not an index (0 to 1e9), time that does not
 * increase, fewer than two rows, a NUL byte, and a file cut mid-line — each
 * with a message naming the line (RV_EINPUT).
 */
int rv_load_read(FILE *f, const char *name, rv_load *out, rv_err *e);
/* The same from a file by name (RV_EIO, with the reason, if it cannot be
   opened). */
int rv_load_read_path(const char *path, rv_load *out, rv_err *e);
void rv_load_free(rv_load *l);

/* Write a load record: header, then n rows t_s, force_N. */
int rv_record_write_load(FILE *f, const rv_load_header *h, const double *t,
                         const double *force, size_t n, rv_err *e);

/* Write "# key: value" with a number that reads back exactly. */
void rv_record_header_num(FILE *f, const char *key, double v);

/* Write one TSV row of n numbers. */
void rv_record_row(FILE *f, const double *x, size_t n);

#endif
