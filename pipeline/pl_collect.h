/*
 * pl_collect — a finished sweep's tables and plots (SPEC §4): runs.tsv,
 * regression.tsv, regression.md and plots/ (gnuplot, PNG and SVG).
 */
#ifndef PL_COLLECT_H
#define PL_COLLECT_H

#include "pl_exec.h"

typedef struct pl_results {
    size_t n_runs, n_rec;
    double *rec;             /* receiver distances, m */
    double *peak_force, *peak_disp;   /* per run, NaN if it failed */
    double *ppv;             /* n_runs × n_rec, mm/s (vector PPV) */
    double *ppv_comp;        /* the larger of the vertical and horizontal PPV */
    double *f_dom;           /* dominant frequency, Hz */
} pl_results;

/* Run gnuplot on a script in the plots folder, from that folder. */
int pl_gnuplot(const char *script, rv_err *e);

/* The name a plots-folder file has in its script (run from that folder). */
const char *pl_plot_name(const char *path);

/* Make text safe inside a gnuplot double-quoted string (quotes and
   backslashes become '). */
void pl_plot_text(char *text);

/* Start a script's plot command: PNG and SVG of base (a plots-folder path),
   up to "plot ". */
void pl_plot_begin(FILE *f, const char *base);

/* Write "\t" and v (shortest exact form), or "\tNA" for NaN. */
void pl_put_num(FILE *f, double v);

int pl_collect(const pl_sweep *s, const char *dir, const pl_run_status *st,
               pl_results *res, rv_err *e);
void pl_results_free(pl_results *r);

/* Write runs.tsv, regression.tsv, regression.md, assessment.tsv,
   assessment.md and plots/ into dir. */
int pl_write_outputs(const pl_sweep *s, const pl_results *res, const char *dir,
                     const pl_run_status *st, const char *title, rv_err *e);

#endif
