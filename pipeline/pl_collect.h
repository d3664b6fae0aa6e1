/*
 * pl_collect — a finished sweep's tables and plots (SPEC §4): runs.tsv,
 * regression.tsv, regression.md, attenuation.tsv and plots/ (gnuplot, PNG
 * and SVG).
 */
#ifndef PL_COLLECT_H
#define PL_COLLECT_H

#include "pl_criteria.h"
#include "pl_exec.h"
#include "rv_progress.h"

typedef struct pl_results {
    size_t n_runs, n_rec;
    double *rec;             /* receiver distances, m */
    double *peak_force, *peak_disp;   /* per run, NaN if it failed */
    long *voids, *voids_closed;       /* per run, from the load record's
                                         "# voids_closed: k/n" (-1: not said) */
    double *ppv;             /* n_runs × n_rec, mm/s (vector PPV) */
    double *ppv_comp;        /* the larger of the vertical and horizontal PPV */
    double *f_dom;           /* dominant frequency, Hz */
    const struct pl_stage **stage;  /* the ground stage of each run's table
                                       (NULL: the run failed) */
    struct pl_history *hist;        /* each run's velocity history, names only
                                       (its channels), and their metrics */
    struct pl_metric_row **metrics; /* per run: one row per channel (NULL: none) */
    pl_assess_cfg assess;           /* the sweep's assessment section */
    pl_levels *levels;              /* n_runs × n_rec: what the criteria read */
    struct rv_signals_header *signals; /* per run, its signals record's header
                                          (track2d --signals), if has_signals */
    unsigned char *has_signals;
    size_t n_signals;                  /* runs that have one */
    struct rv_power_flow *power;       /* per run, its power-flow record
                                          (track2d --power), if has_power */
    unsigned char *has_power;
    size_t n_power;                    /* runs that have one */
    struct pl_sound *sound;            /* per run, its sound power and
                                          receptance records (trackfreq), if
                                          has_sound */
    unsigned char *has_sound;
    size_t n_sound;                    /* runs that have one */
} pl_results;

/* What made the results, into buf: the one stage's label, or the short
   names of the stages when a sweep ran several (for titles). */
void pl_results_stages(const pl_results *r, char *buf, size_t size);

/*
 * The figure "level against distance with the chosen criteria as lines"
 * (plots/level_vs_distance.gp): levels and criteria are tables in DIR
 * (file names relative to it, complete when called: levels.tsv with
 * columns run, the swept paths, distance_m and the levels; criteria.tsv
 * with criterion metric limit unit label), copied into the plots folder;
 * metric names a column of levels (a plain name: letters, digits, '_',
 * '.', '-').  Draws plots/level_vs_distance_METRIC (PNG, SVG) and lists it
 * in figures.tsv, or says in omitted.tsv why not (no finite value).  Call
 * it after pl_write_outputs (which sets the batch's title, stamp and
 * scripts folder), before the commit.
 */
int pl_plot_levels(pl_batch *b, const char *metric, const char *levels, const char *criteria,
                   rv_err *e);

/* Value k of all[0..n) for a file name: %g, or its exact form when
   another value would print the same (3 and 3.0000001 m). */
void pl_num_label(const double *all, size_t n, size_t k, char *buf, size_t size);

/* Run r's values of the swept paths with mask[a] set, in words ("1
   unsupported sleeper, 2 mm void, 100 km/h"), for legends and tables. */
void pl_run_words(const pl_sweep *s, size_t r, const int *mask, char *buf, size_t size);

/*
 * Run r's swept values in words for a legend, every path but axis skip
 * (−1: none; "" when nothing is left).  A sweep that names its runs
 * (`name` among the paths left: a comparison of sleepers differs in a
 * handful of keys at once) is told by the names alone, which a legend can
 * hold; the tables keep every value.
 */
void pl_run_legend(const pl_sweep *s, size_t r, int skip, char *buf, size_t size);

/* Write "\t" and v (shortest exact form), or "\tNA" for NaN. */
void pl_put_num(FILE *f, double v);

/* Run r's swept values as runs.tsv writes them, each after a tab. */
void pl_put_swept(FILE *f, const pl_sweep *s, size_t r);

/* An axis title for swept path ax (what it is and its unit), and the
   factor from SI to that unit. */
void pl_axis_words(const pl_axis *ax, char *buf, size_t size);
double pl_axis_scale(const pl_axis *ax);

/*
 * The figure machinery, for other modules' figures: a labels file's line
 * (pl_fig_label) and the file opened with the batch's title, stamp and a
 * subtitle (pl_fig_labels: base_labels.tsv); closing a figure's data and
 * labels files (either may be NULL); a figure with nothing to show
 * (its files dropped, the reason in omitted.tsv); and drawing one with a
 * script of plots/ on plain-named arguments, listed with its caption.
 */
void pl_fig_label(FILE *f, const char *key, const char *text);
int pl_fig_labels(pl_batch *b, const char *base, const char *subtitle, FILE **f, rv_err *e);
int pl_fig_close(pl_batch *b, FILE **d, FILE **l, rv_err *e);
int pl_fig_omit(pl_batch *b, const char *base, const char *const *files, size_t n,
                const char *reason, rv_err *e);
int pl_fig_draw(pl_batch *b, const char *script, const char *const *args, size_t n_args,
                const char *base, const char *caption, rv_err *e);

/* Read the finished runs' load records and PPV tables; pr (may be NULL)
   advances by one a run. */
int pl_collect(const pl_sweep *s, pl_folder *f, const pl_run_status *st,
               pl_results *res, struct rv_progress *pr, rv_err *e);
void pl_results_free(pl_results *r);

/* The steps pl_write_outputs counts on b->progress for sweep s (tables,
   each group of figures, the assessment, the report). */
size_t pl_write_steps(const pl_sweep *s);

/* Make runs.tsv, regression.tsv, regression.md, attenuation.tsv,
   assessment.tsv, assessment.md and the plots in batch b (committed by the
   caller). */
int pl_write_outputs(const pl_sweep *s, const pl_results *res, pl_batch *b,
                     const pl_run_status *st, const char *title, rv_err *e);

#endif
