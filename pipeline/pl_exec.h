/*
 * pl_exec — runs a sweep's stages: for each run a folder DIR/runs/NNNN with
 * its resolved case.yaml, then its track program as its stage's row says
 * (`track2d case.yaml -o load.tsv`, with `--forces forces.tsv` for
 * ground3d; `trackfreq case.yaml -o sound-power.tsv --receptance
 * receptance.tsv --sleeper sleeper-velocity.tsv -q` for a case with a
 * trackfreq section) and the run's
 * ground stage, if any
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

/*
 * The sweep as jobs for GNU Parallel or a Slurm array, in dependency
 * phases that together do what pl_exec_runs does, so that `pipeline merge`
 * gives a local sweep's very bytes: DIR/jobs/phase-1.txt the track stages
 * (of the runs a local sweep would track), phase-2.txt `pipeline job plan`
 * (groups the runs by ground from their records, as a local sweep does,
 * into DIR/jobs/plan.tsv), with reuse phase-3.txt one `pipeline job
 * response DIR R` per run (the first run of a ground makes its unit
 * response; the others do nothing), then `pipeline job ground DIR R` per
 * run (its ground stage, with the response, as planned), and last, when
 * the sweep has runs of the same physics as an earlier one
 * (pl_sweep_check), `pipeline job copy DIR R` for each (that run's
 * outputs).  One shell command a line, absolute names each a single-quoted
 * word (the folder's name has no control character); the phase files'
 * paths are printed to out, in order.  The commands of one phase are independent.
 */
int pl_emit_jobs(const pl_sweep *s, pl_folder *f, const char *bindir, int reuse, FILE *out,
                 rv_err *e);

/* One emitted job of phase 2 and after: step "plan", "response",
   "ground" or "copy", of run `run` (1-based; unused by "plan").  Its exit code is
   that of the stage it ran. */
int pl_job_run(const pl_sweep *s, pl_folder *f, const char *bindir, const char *step,
               size_t run, rv_err *e);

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
