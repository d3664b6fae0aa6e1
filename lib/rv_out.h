/*
 * rv_out — output files that appear complete or not at all (SPEC §6).
 *
 * A named output is written to a temporary file NAME.tmp.XXXXXX in the
 * directory of its final name and renamed over the name on commit; abort (or
 * a crash) leaves the name untouched.  The name "-" (or NULL) means stdout,
 * written directly.
 *
 * A name that exists and is not a regular file — a device such as /dev/null,
 * a FIFO, a socket — is written directly too: renaming over it would replace
 * the device with a plain file (as root, for everyone); so is a name for one
 * of the program's descriptors (/dev/stdout, /dev/fd/N).  A directory is
 * refused at open.  A symbolic link to a file is followed: the file it points
 * to is replaced, the link stays.
 *
 * The temporary files of outputs still open are removed when the program is
 * ended by SIGHUP, SIGINT, SIGTERM or SIGXCPU (a Ctrl-C, `kill`, a batch
 * system's time limit), so a killed run leaves neither a file under the name
 * nor a stray temporary one.  Only SIGKILL (and a crash) can leave a
 * NAME.tmp.XXXXXX behind; no program takes such a file for an output.
 */
#ifndef RV_OUT_H
#define RV_OUT_H

#include <stdio.h>

#include "rv_err.h"

typedef struct rv_out {
    FILE *f;            /* write here */
    char *path;         /* final name, NULL for stdout */
    char *tmp;          /* temporary name, NULL when written directly */
    int direct;         /* a device or FIFO: written in place, no rename */
    int slot;           /* 1 + index in the table of temporaries removed
                           on a signal; 0 if none (so a zeroed rv_out is
                           safe to abort) */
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
