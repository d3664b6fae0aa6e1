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
    long voids, voids_closed; /* unsupported sleepers and those whose gap
                                 closed in the passage (written as
                                 "# voids_closed: k/n" when voids >= 0; -1:
                                 not said) */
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

/*
 * The forces record (track2d --forces → ground3d, SPEC §9): every sleeper's
 * support force per rail seat (downward positive) at every step, sleeper j
 * at along-track position j·spacing.
 *     # format: railvib-forces 1
 *     # case, spacing_m, speed_m_s, support_k_N_m, sleepers: N, rows: n
 *     (and sleeper: the observed one, cars, car_length_m: the train)
 *     t_s  F_s0_N ... F_s<N-1>_N
 */
#define RV_FORCES_FORMAT "railvib-forces"
#define RV_FORCES_VERSION 1

typedef struct rv_forces_header {
    char case_name[128];
    double spacing_m, speed_m_s, support_k_N_m;
    long sleepers;
    long rows;                /* 0: not said (checked when it is) */
    /* beyond SPEC §9's keys (optional when read): */
    long sleeper;             /* the observed sleeper (next to the voids); -1 */
    long cars;                /* identical cars in the train (1) */
    double car_length_m;      /* their pitch (0: one car) */
} rv_forces_header;

typedef struct rv_forces {
    rv_forces_header h;
    size_t n;                 /* rows */
    double *t;                /* n times */
    double *f;                /* n × sleepers, row after row */
} rv_forces;

/* Write a forces record: header, then n rows of t and the sleepers'
   forces (F: n × h->sleepers, row after row). */
int rv_record_write_forces(FILE *f, const rv_forces_header *h, const double *t,
                           const double *F, size_t n, rv_err *e);

/*
 * Read a forces record from f (name for messages).  Rejects another format
 * or version, a header without spacing_m, speed_m_s or sleepers (1 to
 * 100000), columns that are not t_s and F_s0_N … in order, a row with
 * another number of fields, a non-number, NaN/Inf, time that does not
 * increase, fewer than two rows, a row count other than the header's, a
 * NUL byte and a file cut mid-line — each naming the line (RV_EINPUT).
 * Reads in linear time.
 */
int rv_forces_read(FILE *f, const char *name, rv_forces *out, rv_err *e);
void rv_forces_free(rv_forces *r);

/* The format of a record from its first line ("# format: NAME N"):
   RV_RECORD_LOAD, RV_RECORD_FORCES or RV_RECORD_UNKNOWN. */
enum { RV_RECORD_UNKNOWN, RV_RECORD_LOAD, RV_RECORD_FORCES };
int rv_record_kind(const char *first_line);

/* Write "# key: value" with a number that reads back exactly. */
void rv_record_header_num(FILE *f, const char *key, double v);

/* Write one TSV row of n numbers. */
void rv_record_row(FILE *f, const double *x, size_t n);

#endif
