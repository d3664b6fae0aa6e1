/*
 * rv_out — output files that appear complete or not at all (SPEC §6).
 *
 * A named output is written to a temporary file in the same directory and
 * renamed over the name on commit; abort (or a crash) leaves the name
 * untouched.  The name "-" (or NULL) means stdout, written directly.
 */
#ifndef RV_OUT_H
#define RV_OUT_H

#include <stdio.h>

#include "rv_err.h"

typedef struct rv_out {
    FILE *f;            /* write here */
    char *path;         /* final name, NULL for stdout */
    char *tmp;          /* temporary name */
} rv_out;

/* Open an output. path NULL or "-" is stdout. */
int rv_out_open(rv_out *o, const char *path, rv_err *e);

/* Flush, check for write errors and close (the name is not yet replaced);
   on failure the output is discarded. */
int rv_out_finish(rv_out *o, rv_err *e);

/* Finish (if not yet) and rename into place.  Finish every output of a run
   first and commit them last, so one failing leaves none. */
int rv_out_commit(rv_out *o, rv_err *e);

/* Discard: close and remove the temporary file. Safe on a zeroed rv_out. */
void rv_out_abort(rv_out *o);

#endif
