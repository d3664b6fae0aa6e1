/*
 * pl_folder — the output folder of a sweep (`-o DIR`), held so that the
 * pipeline writes and deletes nothing outside it and nothing it did not
 * make.
 *
 * DIR itself is the user's name and may be a link they made; below it the
 * pipeline opens every folder relative to DIR's descriptor and never
 * through a symbolic link (runs/, runs/NNNN/, responses/, plots/): a link
 * planted there is refused, not followed.  DIR must be new, empty, or a
 * sweep folder — one holding the manifest `.railvib-sweep`, which lists
 * the tables and plots the pipeline made there; only those are ever
 * replaced or deleted (a user's own file in plots/ stays).  One pipeline
 * at a time: DIR/.railvib-lock is held with flock(2) while the folder is
 * open, and a second writer is refused with the holder's PID.
 *
 * Tables and plots of a sweep are committed together (pl_batch): plots
 * are drawn in a fresh folder DIR/.plots-new.XXXXXX beside plots/, tables
 * into temporaries, and only when every one is complete are they renamed
 * into place, so a disk that fills leaves the previous set as it was.
 */
#ifndef PL_FOLDER_H
#define PL_FOLDER_H

#include <stdio.h>

#include "rv_err.h"
#include "rv_out.h"

typedef struct pl_folder {
    char *path;          /* as given, for messages */
    char *abs;           /* absolute, for emitted jobs */
    int fd;              /* DIR */
    int lock_fd;         /* DIR/.railvib-lock, flock'd; -1 when not held */
    int runs_fd;         /* DIR/runs, -1 until opened */
    char **made;         /* the manifest: paths relative to DIR */
    size_t n_made;
} pl_folder;

enum { PL_FOLDER_WRITE, PL_FOLDER_MERGE, PL_FOLDER_JOB };

/*
 * Open DIR for a sweep (PL_FOLDER_WRITE: created if missing; new, empty or
 * a sweep folder) or for `merge` (PL_FOLDER_MERGE: must be a sweep
 * folder), or for an emitted job (PL_FOLDER_JOB: a sweep folder, its
 * lock held shared with the other jobs of its phase), and lock it.  A name with a control character is refused
 * (RV_EUSAGE: an emitted job is one line), as is a folder with other
 * files in it; a folder another pipeline holds is RV_EIO naming its PID.
 */
int pl_folder_open(pl_folder *f, const char *path, int mode, rv_err *e);

/* Unlock and close; accepts a zeroed or closed folder. */
void pl_folder_close(pl_folder *f);

/* Folder name (created if create) below parent_fd, never through a link;
   shown is its path for messages.  *fd is the caller's to close. */
int pl_folder_subdir(int parent_fd, const char *name, const char *shown, int create,
                     int *fd, rv_err *e);

/* The folder of run r (0-based): DIR/runs/NNNN, created if create. */
int pl_folder_run(pl_folder *f, size_t r, int create, int *fd, rv_err *e);

/* DIR/runs/NNNN/name (or DIR/runs/NNNN with name NULL) for messages. */
void pl_folder_run_path(const pl_folder *f, size_t r, const char *name, char *buf,
                        size_t size);

/* Open name in folder dirfd for reading only if it is a regular file: not
   through a link (errno ELOOP), never blocking on a FIFO or device planted
   there (errno EINVAL).  NULL with errno set otherwise. */
FILE *pl_fopen_regular(int dirfd, const char *name);

/* Open DIR/runs/NNNN/name for reading, never through a link. */
int pl_folder_read_run(pl_folder *f, size_t r, const char *name, FILE **out, rv_err *e);

/* Whether DIR/runs/NNNN/name is a regular file (not a link). */
int pl_folder_run_has(pl_folder *f, size_t r, const char *name);

/* Write the manifest (atomically). */
int pl_folder_save(pl_folder *f, rv_err *e);

/*
 * A set of tables and plots committed together.  Tables are rv_out
 * temporaries in DIR; plot data, scripts and gnuplot's pictures are made in
 * the batch's own folder, where gnuplot runs (so `../runs/NNNN/...` names a
 * run's files from a script, as it will from plots/).
 */
#define PL_BATCH_TABLES 16

typedef struct pl_batch {
    pl_folder *f;
    int stage_fd;                     /* DIR/.plots-new.XXXXXX */
    char stage[32];                   /* its name */
    rv_out table[PL_BATCH_TABLES];
    size_t n_tables;
    char **plots;                     /* files made in the stage folder */
    size_t n_plots;
    /* The plots folder's index, written at the commit: figures.tsv's and
       omitted.tsv's rows and the Makefile's commands, in the order made. */
    char **fig, **omit, **cmd;
    size_t n_fig, n_omit, n_cmd;
    char scripts[4096];               /* the figure scripts' folder ("": none
                                         found, then no figure is drawn) */
    char stamp[600];                  /* "railvib VERSION · CASE NAME" */
    char title[600];                  /* the figures' first line */
    struct rv_progress *progress;     /* how far the tables and figures have
                                         got (rv_progress.h), or NULL */
} pl_batch;

int pl_batch_open(pl_batch *b, pl_folder *f, rv_err *e);

/* Open table DIR/name (committed with the batch). */
int pl_batch_table(pl_batch *b, const char *name, FILE **out, rv_err *e);

/* Create a plot file (data, script, Makefile) name in the batch folder. */
int pl_batch_file(pl_batch *b, const char *name, FILE **out, rv_err *e);

/* Close a file of pl_batch_file, reporting any write error. */
int pl_batch_close(pl_batch *b, FILE **fp, rv_err *e);

/*
 * The whole text of a table or plot file the batch has written so far
 * (*text malloc'd and NUL-terminated, *len its bytes; a report includes
 * them).  A table is flushed first.  RV_EINPUT if the batch has no such
 * file; a file larger than max is refused.
 */
int pl_batch_read(pl_batch *b, const char *name, size_t max, char **text, size_t *len,
                  rv_err *e);

/*
 * Run `gnuplot -c SCRIPT ARGS...` in the batch folder (SCRIPT a batch
 * file: the copy of a figure script) and check its pictures base.png and
 * base.svg: they must come out whole (a PNG's IEND chunk, an SVG's closing
 * tag), or the batch fails.  Every argument is a plain file or
 * column name ([A-Za-z0-9._-], not starting with '-' or '.': refused
 * otherwise), so the Makefile line that draws the figure again needs no
 * quoting.
 */
int pl_batch_gnuplot_c(pl_batch *b, const char *script, const char *const *args,
                       size_t n_args, const char *base, rv_err *e);

/* A figure drawn (base.png, base.svg) and its caption: a row of
   plots/figures.tsv (columns figure png svg caption). */
int pl_batch_figure(pl_batch *b, const char *base, const char *caption, rv_err *e);

/* A figure not drawn and why, in a sentence: a row of plots/omitted.tsv
   (columns figure reason). */
int pl_batch_omit(pl_batch *b, const char *base, const char *reason, rv_err *e);

/* Forget plot file name of this batch (deleted from the batch folder),
   and the Makefile's line that runs it if it is a script. */
int pl_batch_drop(pl_batch *b, const char *name, rv_err *e);

/*
 * Commit: every table finished, then the tables and the batch's files
 * renamed into DIR and DIR/plots; files the manifest lists that this batch
 * did not make again are deleted, and the manifest becomes this batch's
 * files.  A batch with nothing in it removes the previous tables and
 * plots (a sweep whose every run failed).
 */
int pl_batch_commit(pl_batch *b, rv_err *e);

/* Discard everything of the batch (gnuplot's log is kept in plots/). */
void pl_batch_abort(pl_batch *b);

#endif
