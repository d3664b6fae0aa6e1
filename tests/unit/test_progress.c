/* rv_progress: the numbers and words of the progress lines and summaries,
   and what each mode prints (stderr captured in a file). */
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "rv_cli.h"
#include "rv_progress.h"

/* Run steps updates of a progress of mode, sleeping nap_ms after each, with
   stderr in a file; its text into buf. */
static void capture(int mode, const char *interval, int steps, long nap_ms, char *buf,
                    size_t size)
{
    FILE *f = tmpfile();
    int saved = dup(2), k;
    size_t n;
    rv_progress p;
    const struct timespec nap = {0, nap_ms * 1000000L};
    setenv("RAILVIB_PROGRESS_INTERVAL", interval, 1);
    fflush(stderr);
    dup2(fileno(f), 2);
    rv_progress_start(&p, "prog", "work", "items", (double)steps, mode);
    for (k = 1; k <= steps; k++) {
        nanosleep(&nap, NULL);
        rv_progress_update(&p, (double)k);
    }
    rv_progress_end(&p);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    rewind(f);
    n = fread(buf, 1, size - 1, f);
    buf[n] = '\0';
    fclose(f);
}

static size_t count(const char *text, const char *what)
{
    size_t n = 0;
    const char *p = text;
    while ((p = strstr(p, what))) {
        n++;
        p += strlen(what);
    }
    return n;
}

int main(void)
{
    char b[64], out[8192];
    CHECK("count: groups of three digits with a space",
          strcmp(rv_progress_count(30001, b, sizeof b), "30 001") == 0 &&
          strcmp(rv_progress_count(999, b, sizeof b), "999") == 0 &&
          strcmp(rv_progress_count(1234567, b, sizeof b), "1 234 567") == 0 &&
          strcmp(rv_progress_count(0, b, sizeof b), "0") == 0, "%s", b);
    CHECK("duration: 0.04 s, 2.4 s, 38 s, 3 min 20 s, 2 h 05 min",
          strcmp(rv_progress_duration(0.04, b, sizeof b), "0.04 s") == 0 &&
          strcmp(rv_progress_duration(2.4, b, sizeof b), "2.4 s") == 0 &&
          strcmp(rv_progress_duration(38.2, b, sizeof b), "38 s") == 0 &&
          strcmp(rv_progress_duration(200, b, sizeof b), "3 min 20 s") == 0 &&
          strcmp(rv_progress_duration(7500, b, sizeof b), "2 h 05 min") == 0, "%s", b);
    {
        char list[200] = "";
        rv_progress_item(list, sizeof list, 0, 0, "A");
        rv_progress_item(list, sizeof list, 1, 0, "B");
        rv_progress_item(list, sizeof list, 2, 1, "C");
        CHECK("item: \"A, B and C\"", strcmp(list, "A, B and C") == 0, "%s", list);
    }
    CHECK("where: NULL and - are stdout",
          strcmp(rv_progress_where(NULL), "stdout") == 0 &&
          strcmp(rv_progress_where("-"), "stdout") == 0 &&
          strcmp(rv_progress_where("a.tsv"), "a.tsv") == 0, "%s", rv_progress_where(NULL));

    /* 40 items of 10 ms with lines every 0.1 s: about 3-4 lines, none
       before 0.1 s (so not at 0 %), each with counts, elapsed and ETA. */
    capture(RV_PROGRESS_LINES, "0.1", 40, 10, out, sizeof out);
    {
        size_t n = count(out, "prog: work: ");
        unsigned pct, done;
        double el, last = 0.0, gap = 1.0;
        const char *l;
        /* The elapsed times of the lines: the first after the interval,
           none closer than half an interval to the one before. */
        for (l = out; (l = strstr(l, "), ")); l++) {
            if (sscanf(l, "), %lf s elapsed", &el) != 1)
                continue;
            gap = fmin(gap, el - last);
            last = el;
        }
        CHECK("lines: a line every interval, the first after it", n >= 2 && gap >= 0.05 &&
              !strstr(out, "prog: work: 0 %"), "%zu lines, least gap %g s: %s", n, gap, out);
        CHECK("lines: \"prog: work: P % (D of 40 items), T elapsed, ETA T\"",
              sscanf(out, "prog: work: %u %% (%u of 40 items), ", &pct, &done) == 2 &&
              pct == done * 100 / 40 && strstr(out, " elapsed, ETA ") &&
              !strchr(out, '\r'), "%s", out);
    }
    /* The same work with the default 10 s: nothing (a short run is quiet),
       and a value that is no duration falls back to it. */
    capture(RV_PROGRESS_LINES, "", 20, 5, out, sizeof out);
    CHECK("lines: nothing before 10 s", out[0] == '\0', "%s", out);
    capture(RV_PROGRESS_LINES, "abc", 20, 5, out, sizeof out);
    CHECK("lines: RAILVIB_PROGRESS_INTERVAL=abc is ignored (10 s)", out[0] == '\0', "%s", out);
    capture(RV_PROGRESS_OFF, "0.01", 20, 5, out, sizeof out);
    CHECK("off: nothing", out[0] == '\0', "%s", out);
    /* The bar: redrawn with \r, ends at 100 % and a newline. */
    capture(RV_PROGRESS_BAR, "0.01", 20, 2, out, sizeof out);
    CHECK("bar: \\r lines ending at [####################] 100 % and a newline",
          out[0] == '\r' && strstr(out, "prog: work [####################] 100 %") &&
          out[strlen(out) - 1] == '\n' && count(out, "\n") == 1, "%s", out);
    /* Summaries: "PROG: MESSAGE in T", nothing with --quiet, escapes made
       visible. */
    {
        rv_cli cli;
        FILE *f = tmpfile();
        int saved = dup(2);
        size_t n;
        memset(&cli, 0, sizeof cli);
        cli.program = "prog";
        fflush(stderr);
        dup2(fileno(f), 2);
        rv_progress_summary(&cli, 0.0 + 1e300, "wrote %s", "x\033[2J.tsv");
        cli.quiet = 1;
        rv_progress_summary(&cli, 0.0, "never");
        fflush(stderr);
        dup2(saved, 2);
        close(saved);
        rewind(f);
        n = fread(out, 1, sizeof out - 1, f);
        out[n] = '\0';
        fclose(f);
        CHECK("summary: one line, terminal escapes shown, none with --quiet",
              strncmp(out, "prog: wrote x\\x1B[2J.tsv in ", 28) == 0 && count(out, "\n") == 1 &&
              !strchr(out, '\033'), "%s", out);
    }
    return check_exit();
}
