/*
 * rv_progress — how far long work has got, on stderr, and the line a
 * program ends with.
 *
 * A job in a log, a CI run or `| tee` must not sit silent for minutes, nor
 * fill the log with a carriage-return bar.  So the display depends on where
 * stderr goes:
 *  - a terminal (RV_PROGRESS_BAR): one line redrawn with \r when the
 *    percentage changes, "track2d: time stepping [#####.....]  41 %  ETA 9 s";
 *  - anything else (RV_PROGRESS_LINES): a whole line at most and at least
 *    every 10 s while the work goes on, the first after 10 s (a short run
 *    prints none), "track2d: time stepping: 41 % (12 300 of 30 000 steps),
 *    6 s elapsed, ETA 9 s";
 *  - RV_PROGRESS_OFF (--no-progress, --quiet): nothing.
 * The interval is RAILVIB_PROGRESS_INTERVAL seconds when that is set (for
 * the tests, which cannot wait 10 s), else 10 s.
 *
 * rv_progress_update is cheap enough for every step of a loop: it reads the
 * clock only every `stride` calls, a stride it adapts so that the clock is
 * read about every 20 ms whatever a step costs.  The clock decides only
 * what is printed, never a result.  A progress is the caller's (on its
 * stack): no state is shared between two.
 */
#ifndef RV_PROGRESS_H
#define RV_PROGRESS_H

#include <stddef.h>

struct rv_cli;

enum { RV_PROGRESS_OFF = 0, RV_PROGRESS_BAR = 1, RV_PROGRESS_LINES = 2 };

typedef struct rv_progress {
    const char *program;  /* "track2d" */
    const char *what;     /* "time stepping" */
    const char *unit;     /* "steps" (plural: the counts are shown) */
    const char *detail;   /* what is being done now, or NULL (lines only) */
    double total, done;
    int mode;             /* RV_PROGRESS_* */
    double start, next_line, interval, last_read;
    unsigned long calls, stride;
    int last_pct, drawn;  /* the bar's last percentage; a bar is on screen */
} rv_progress;

/* Start: program, what and unit are kept (string constants or text that
   outlives the progress); total > 0 units of work; mode RV_PROGRESS_*. */
void rv_progress_start(rv_progress *p, const char *program, const char *what,
                       const char *unit, double total, int mode);

/* done of the total units are finished (the same done again is allowed: a
   line is still printed when the interval has passed). */
void rv_progress_update(rv_progress *p, double done);

/* more units finished (rv_progress_update with done + more).  This and
   the functions below accept p NULL (no progress kept): a caller deep in a
   phase need not know whether one is shown. */
void rv_progress_add(rv_progress *p, double more);

/* What is being done now, named in the periodic lines ("figures against
   distance"); text that outlives the progress, or NULL. */
void rv_progress_detail(rv_progress *p, const char *detail);

/* The work is over (or failed): a bar is ended by a newline, so that what
   follows starts a line of its own. */
void rv_progress_end(rv_progress *p);

/* n with a space between groups of three digits ("30 001"), into buf. */
const char *rv_progress_count(double n, char *buf, size_t size);

/* A duration in words: "0.04 s", "2.4 s", "38 s", "3 min 20 s", "2 h 05 min". */
const char *rv_progress_duration(double seconds, char *buf, size_t size);

/* An output's name for a summary: "stdout" for NULL or "-". */
const char *rv_progress_where(const char *path);

/* Append to list (of size bytes) an item of a summary's list: "A", "A and
   B", "A, B and C" (n: the items before this one, last: it is the last). */
void rv_progress_item(char *list, size_t size, size_t n, int last, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/*
 * The one line a program ends with, on stderr unless --quiet:
 * "PROGRAM: MESSAGE in DURATION" (DURATION since t0, of rv_time_wall),
 * made safe for a terminal like every message (file names are the user's).
 */
void rv_progress_summary(const struct rv_cli *cli, double t0, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* A ground stage's outputs for its closing line: "the PPV table (N
   receivers) to T, the histories to H and the surface PPV (M points) to
   S", the optional ones left out when NULL (n_surface 0: not said). */
void rv_progress_ppv_outputs(char *list, size_t size, size_t n_rec, const char *table,
                             const char *history, const char *surface, size_t n_surface);

#endif
