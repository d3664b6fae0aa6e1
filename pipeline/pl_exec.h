/*
 * pl_exec — runs a sweep's stages: for each run a folder DIR/runs/NNNN with
 * its resolved case.yaml, then `track2d case.yaml -o load.tsv` (and
 * `--forces forces.tsv` for ground3d) and the run's ground stage
 * (pl_stage.h), e.g. `ground2d case.yaml --load load.tsv [--response R] -o ppv.tsv --history
 * velocity.tsv --surface surface.tsv`, up to `jobs` programs at a time.
 * Programs are spawned with argument vectors (no shell) inside their run's
 * folder, with plain names and --no-follow (pl_proc.h): no folder name
 * reaches a command line, and no link planted in a run folder is written
 * through.  Their messages go to the run's log.txt.  A run whose case.yaml
 * is unchanged keeps its outputs while they are current, so an interrupted
 * sweep resumes.
 */
#ifndef PL_EXEC_H
#define PL_EXEC_H

#include <stdio.h>

#include "pl_folder.h"
#include "pl_sweep.h"

enum { PL_RUN_OK, PL_RUN_REUSED, PL_RUN_FAILED };

typedef struct pl_run_status {
    int state;          /* PL_RUN_* */
    int exit_code;      /* of the stage that failed */
    char message[512];  /* its last message */
    char edited[32];    /* an output changed since its run wrote it (its
                           checksum differs): the run was made again */
} pl_run_status;

/* Each complete run's folder holds the checksums of its outputs (this
   file, "name<TAB>FNV-1a 64<TAB>bytes" a line), so that a resume notices an
   output changed by hand and makes the run again instead of trusting it. */
#define PL_RUN_SUMS ".railvib-sums"

/* The folder of the programs (that of the running executable, or
   RAILVIB_BIN), absolute. */
int pl_bindir(char *buf, size_t size, rv_err *e);

/* Create DIR/runs/NNNN with case.yaml for every run and DIR/sweep.yaml;
   reuse[r] (may be NULL) says which runs are already complete. */
int pl_prepare_all(const pl_sweep *s, pl_folder *f, int *reuse, rv_err *e);

/* One shell command per run (for GNU Parallel or a Slurm array): absolute
   paths, each a single-quoted word (the folder's name has no control
   character, so a command is one line). */
int pl_emit_jobs(const pl_sweep *s, const pl_folder *f, const char *bindir, FILE *out,
                 rv_err *e);

/* States of the runs of a folder from their files (for merge). */
void pl_scan_runs(const pl_sweep *s, pl_folder *f, pl_run_status *st);

/*
 * Run the sweep's stages, `jobs` programs at a time: track2d for every run
 * whose case changed or lacks its load record; then, with reuse, one
 * unit response per distinct ground (DIR/responses/ground-NNN.rvr) and a
 * convolution per run (pl_ground.h); without, ground2d time stepping per
 * run.  Runs whose outputs are current are left as they are (REUSED).
 */
int pl_exec_runs(const pl_sweep *s, pl_folder *f, const char *bindir, int jobs,
                 int reuse, int progress, pl_run_status *st, rv_err *e);

#endif
