/*
 * pl_stage — the stages a sweep can run, in one table: which track program
 * (track2d, or trackfreq for a case with a `trackfreq` section), the
 * records it writes with their options, which ground program follows and
 * which record it reads, what its PPV table's `# method:` line says, how
 * tables and plots name it, and what its absolute levels mean.  A run's
 * stage is that of the first top-level section of its case a row names
 * (trackfreq), else that of its ground.model; a sweep over ground.model
 * runs each, side by side.  Rows without a ground program end with the
 * track stage, keeping records the pipeline reads itself (signals, power
 * flow, sound power, receptance, sleeper velocity).  The pipeline knows
 * the stages only
 * through this table.
 */
#ifndef PL_STAGE_H
#define PL_STAGE_H

#include "pl_sweep.h"
#include "rv_case.h"

typedef struct pl_reuse pl_reuse;   /* pl_ground.h */

/* A record the track program writes into a run's folder, and the option
   that makes it write it. */
typedef struct pl_kept_record {
    const char *name;          /* NULL: no more */
    const char *option;
} pl_kept_record;

#define PL_STAGE_KEPT 2

typedef struct pl_stage {
    int model;                 /* RV_GROUND_* (-1: chosen by section) */
    const char *section;       /* a top-level case section that makes a run
                                  this stage's, whatever its ground.model
                                  (NULL: chosen by ground.model) */
    const char *track;         /* the track program */
    pl_kept_record primary;    /* the record every run of the stage has
                                  (the one -o writes) */
    const char *track_flag;    /* one more word for the track program
                                  (NULL: none) */
    const char *program;       /* in the program folder; NULL: no ground
                                  stage (no ground job, PPV table, plan or
                                  response: the run is its track stage) */
    const char *record;        /* the record it reads from the run's folder
                                  (NULL with no program) */
    pl_kept_record kept[PL_STAGE_KEPT];  /* what its runs' track stage
                                  writes besides the primary record: the
                                  record the ground stage reads, or with
                                  no program the records the pipeline
                                  reads itself (pl_collect) */
    const char *method;        /* how its PPV table's "# method:" starts */
    const char *own_line, *own_value;  /* the header line and value of a table
                                          the stage made without a response */
    const char *role;          /* what the report calls the stage ("Ground") */
    const char *label;         /* for titles and tables */
    const char *short_label;   /* for a title naming several stages */
    const char *caveat;        /* what its absolute levels are, for reports */
    const pl_reuse *reuse;     /* one unit response per ground (pl_ground.h);
                                  NULL: every run computes its own */
    double run_cpu_s, run_bytes;  /* what a run costs, roughly: seconds of
                                  one core and bytes of outputs */
    const char *cost_of;       /* where those figures come from, and what
                                  costs more */
    const rv_schema *(*schemas[2])(void);  /* the key tables its programs read */
    int (*reads)(const char *path);        /* which of their keys it reads
                                              (NULL: all): what a report lists */
} pl_stage;

/* The stage of a ground.model value (NULL if none). */
const pl_stage *pl_stage_of_model(int model);

/* The stage whose PPV table has method line `method` (NULL if none). */
const pl_stage *pl_stage_of_method(const char *method);

/* The stages' short labels of those of seen[0..n) (NULL: none), in the
   table's order, joined with " and " into buf: what a title names. */
void pl_stage_names(const pl_stage *const *seen, size_t n, char *buf, size_t size);

/* Whether name is a record the track program of some stage writes
   (load.tsv, forces.tsv, signals.tsv, power.tsv, sound-power.tsv,
   receptance.tsv, sleeper-velocity.tsv). */
int pl_stage_track_record(const char *name);

/* Every output a run folder can hold, each once, into names[0..max):
   the track records of every stage (primary, then kept, in the table's
   order), the tables a ground program writes, and log.txt, always last.
   Returns how many. */
#define PL_RUN_OUTPUTS_MAX 32
size_t pl_stage_run_outputs(const char **names, size_t max);

/* Whether name is a table a ground program writes into a run's folder
   (ppv.tsv, surface.tsv, velocity.tsv). */
int pl_stage_ground_table(const char *name);

/* Whether stage g's runs keep record name (its primary or a kept one). */
int pl_stage_keeps(const pl_stage *g, const char *name);

/* The track program's option/record pairs for stage g: "-o" and the
   primary record, then option and name of each kept record, into
   words[0..max) (max >= PL_STAGE_WORDS); returns how many (track_flag,
   a word alone, is the caller's). */
#define PL_STAGE_WORDS (2 + 2 * PL_STAGE_KEPT)
size_t pl_stage_track_words(const pl_stage *g, const char **words, size_t max);

/* The stage of run r (the section its case has, else its ground.model). */
int pl_stage_of_run(const pl_sweep *s, size_t r, const pl_stage **stage, rv_err *e);

/* Every run of sweep s on the same track program: one sweep runs one
   (trackfreq's runs and track2d's share no table); else RV_EINPUT naming
   a run of each. */
int pl_stage_check_sweep(const pl_sweep *s, rv_err *e);

#endif
