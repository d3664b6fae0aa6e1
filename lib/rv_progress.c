#include "rv_progress.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_cli.h"
#include "rv_err.h"
#include "rv_time.h"

/* The periodic lines' interval: RAILVIB_PROGRESS_INTERVAL (the tests' few
   tenths of a second), else 10 s; a value that is no positive duration up
   to an hour is ignored, as a typo must not flood a log. */
static double line_interval(void)
{
    const char *s = getenv("RAILVIB_PROGRESS_INTERVAL");
    char *end;
    double v;
    if (!s || !*s)
        return 10.0;
    v = strtod(s, &end);
    return *end == '\0' && v > 0.0 && v <= 3600.0 ? v : 10.0;
}

void rv_progress_start(rv_progress *p, const char *program, const char *what,
                       const char *unit, double total, int mode)
{
    memset(p, 0, sizeof *p);
    p->program = program;
    p->what = what;
    p->unit = unit;
    p->total = total > 0.0 ? total : 1.0;
    p->mode = mode == RV_PROGRESS_BAR || mode == RV_PROGRESS_LINES ? mode : RV_PROGRESS_OFF;
    p->stride = 1;
    p->last_pct = -1;
    if (p->mode == RV_PROGRESS_OFF)
        return;
    p->interval = line_interval();
    p->start = p->last_read = rv_time_wall();
    p->next_line = p->start + p->interval;
}

const char *rv_progress_count(double n, char *buf, size_t size)
{
    char digits[32];
    size_t len, i, o = 0;
    if (!(n >= 0.0) || n > 1e18)
        n = n > 1e18 ? 1e18 : 0.0;
    snprintf(digits, sizeof digits, "%.0f", n);
    len = strlen(digits);
    for (i = 0; i < len && o + 2 < size; i++) {
        if (i > 0 && (len - i) % 3 == 0)
            buf[o++] = ' ';
        buf[o++] = digits[i];
    }
    if (size)
        buf[o < size ? o : size - 1] = '\0';
    return buf;
}

const char *rv_progress_duration(double s, char *buf, size_t size)
{
    if (!(s >= 0.0))
        s = 0.0;
    if (s < 0.995)
        snprintf(buf, size, "%.2f s", s);
    else if (s < 9.95)
        snprintf(buf, size, "%.1f s", s);
    else if (s < 59.5)
        snprintf(buf, size, "%.0f s", s);
    else if (s < 3599.5) {
        long r = lround(s);
        snprintf(buf, size, "%ld min %02ld s", r / 60, r % 60);
    } else {
        long r = lround(s / 60.0);
        snprintf(buf, size, "%ld h %02ld min", r / 60, r % 60);
    }
    return buf;
}

static int percent(const rv_progress *p)
{
    double f = p->done / p->total;
    return f >= 1.0 ? 100 : f > 0.0 ? (int)(100.0 * f) : 0;
}

/* The time still to go, from the rate so far. */
static const char *eta(const rv_progress *p, double now, char *buf, size_t size)
{
    double el = now - p->start;
    if (!(p->done > 0.0) || !(el > 0.0)) {
        snprintf(buf, size, "unknown yet");
        return buf;
    }
    return rv_progress_duration(el * (p->total - p->done) / p->done, buf, size);
}

static void draw_bar(rv_progress *p, double now, int pct)
{
    char bar[21], left[40];
    int i, full = pct / 5;
    for (i = 0; i < 20; i++)
        bar[i] = i < full ? '#' : '.';
    bar[20] = '\0';
    /* The trailing spaces clear what a longer ETA left on the line. */
    fprintf(stderr, "\r%s: %s [%s] %3d %%  ETA %s    ", p->program, p->what, bar, pct,
            eta(p, now, left, sizeof left));
    p->drawn = 1;
    p->last_pct = pct;
}

static void print_line(rv_progress *p, double now)
{
    char done[32], total[32], el[40], left[40];
    fprintf(stderr, "%s: %s: %d %% (%s of %s %s%s%s), %s elapsed, ETA %s\n", p->program,
            p->what, percent(p), rv_progress_count(p->done, done, sizeof done),
            rv_progress_count(p->total, total, sizeof total), p->unit,
            p->detail ? "; " : "", p->detail ? p->detail : "",
            rv_progress_duration(now - p->start, el, sizeof el),
            eta(p, now, left, sizeof left));
}

void rv_progress_update(rv_progress *p, double done)
{
    double now, since;
    if (!p || p->mode == RV_PROGRESS_OFF)
        return;
    p->done = done > p->total ? p->total : done;
    /* The end is always shown: a bar stops at 100 %. */
    if (++p->calls < p->stride && p->done < p->total)
        return;
    p->calls = 0;
    now = rv_time_wall();
    /* About one clock reading every 1-20 ms, however long a call's step:
       a cheap step doubles the stride, a slow one halves it. */
    since = now - p->last_read;
    p->last_read = now;
    if (since < 1e-3 && p->stride < (1ul << 20))
        p->stride *= 2;
    else if (since > 2e-2 && p->stride > 1)
        p->stride /= 2;
    if (p->mode == RV_PROGRESS_BAR) {
        int pct = percent(p);
        if (pct != p->last_pct)
            draw_bar(p, now, pct);
    } else if (now >= p->next_line) {
        print_line(p, now);
        /* Keep the cadence (a line each interval from the start, so that
           the lines are as far apart as the interval, within a clock
           reading); after a stall, the next an interval from now. */
        p->next_line += p->interval;
        if (p->next_line < now + 0.5 * p->interval)
            p->next_line = now + p->interval;
    }
}

void rv_progress_add(rv_progress *p, double more)
{
    if (p)
        rv_progress_update(p, p->done + more);
}

void rv_progress_detail(rv_progress *p, const char *detail)
{
    if (p)
        p->detail = detail;
}

void rv_progress_end(rv_progress *p)
{
    if (!p)
        return;
    if (p->mode == RV_PROGRESS_BAR && p->drawn) {
        double now = rv_time_wall();
        if (p->last_pct != percent(p))
            draw_bar(p, now, percent(p));
        fputc('\n', stderr);
    }
    p->drawn = 0;
    p->mode = RV_PROGRESS_OFF;
}

void rv_progress_summary(const rv_cli *cli, double t0, const char *fmt, ...)
{
    char msg[RV_ERR_MSG], dur[40];
    size_t used;
    va_list ap;
    if (cli->quiet)
        return;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    used = strlen(msg);
    snprintf(msg + used, sizeof msg - used, " in %s",
             rv_progress_duration(rv_time_wall() - t0, dur, sizeof dur));
    rv_cli_say(cli, msg);
}

const char *rv_progress_where(const char *path)
{
    return !path || strcmp(path, "-") == 0 ? "stdout" : path;
}

void rv_progress_item(char *list, size_t size, size_t n, int last, const char *fmt, ...)
{
    size_t used = strlen(list);
    va_list ap;
    if (n > 0 && used < size)
        used += (size_t)snprintf(list + used, size - used, "%s", last ? " and " : ", ");
    if (used >= size)
        return;
    va_start(ap, fmt);
    vsnprintf(list + used, size - used, fmt, ap);
    va_end(ap);
}

void rv_progress_ppv_outputs(char *list, size_t size, size_t n_rec, const char *table,
                             const char *history, const char *surface, size_t n_surface)
{
    size_t n = 0, total = 1 + (history != NULL) + (surface != NULL);
    char points[64] = "";
    list[0] = '\0';
    rv_progress_item(list, size, n, n + 1 == total, "the PPV table (%zu receiver%s) to %s",
                     n_rec, n_rec == 1 ? "" : "s", rv_progress_where(table));
    n++;
    if (history)
        rv_progress_item(list, size, n, n + 1 == total, "the histories to %s",
                         rv_progress_where(history));
    n += history != NULL;
    if (n_surface)
        snprintf(points, sizeof points, " (%zu points)", n_surface);
    if (surface)
        rv_progress_item(list, size, n, 1, "the surface PPV%s to %s", points,
                         rv_progress_where(surface));
}
