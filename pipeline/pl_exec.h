/*
 * pl_exec — runs a sweep's stages: for each run a folder DIR/runs/NNNN with
 * its resolved case.yaml, then `track2d case.yaml -o load.tsv` and
 * `ground2d case.yaml --load load.tsv [--response R] -o ppv.tsv --history
 * velocity.tsv --surface surface.tsv`, up to `jobs` programs at a time.
 * Programs are spawned with argument vectors (no shell); their messages
 * go to the run's log.txt.  A run whose case.yaml is unchanged keeps its
 * outputs while they are current, so an interrupted sweep resumes.
 */
#ifndef PL_EXEC_H
#define PL_EXEC_H

#include "pl_sweep.h"

enum { PL_RUN_OK, PL_RUN_REUSED, PL_RUN_FAILED };

typedef struct pl_run_status {
    int state;          /* PL_RUN_* */
    int exit_code;      /* of the stage that failed */
    char message[512];  /* its last message */
} pl_run_status;

/* The folder of the programs (that of the running executable). */
int pl_bindir(char *buf, size_t size, rv_err *e);

/* Folder of run r (0-based) under dir. */
void pl_run_dir(const char *dir, size_t r, char *buf, size_t size);

/* Create DIR/runs/NNNN with case.yaml for every run and DIR/sweep.yaml;
   reuse[r] (may be NULL) says which runs are already complete. */
int pl_prepare_all(const pl_sweep *s, const char *dir, int *reuse, rv_err *e);

/* One shell command per run (for GNU Parallel or a Slurm array), paths
   single-quoted. */
void pl_emit_jobs(const pl_sweep *s, const char *dir, const char *bindir, FILE *f);

/* States of the runs of a folder from their files (for merge). */
void pl_scan_runs(const pl_sweep *s, const char *dir, pl_run_status *st);

/*
 * Run the sweep's stages, `jobs` programs at a time: track2d for every run
 * whose case changed or lacks its load record; then, with reuse, one
 * unit response per distinct ground (DIR/responses/ground-NNN.rvr) and a
 * convolution per run (pl_ground.h); without, ground2d time stepping per
 * run.  Runs whose outputs are current are left as they are (REUSED).
 */
int pl_exec_runs(const pl_sweep *s, const char *dir, const char *bindir, int jobs,
                 int reuse, int progress, pl_run_status *st, rv_err *e);

#endif
