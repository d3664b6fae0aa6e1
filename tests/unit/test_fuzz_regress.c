/*
 * Regressions of the fuzzing harnesses (fuzz/): each input that crashed,
 * leaked, hung or gave a message without its place, through the same API
 * as its harness, with the outcome now documented.  The inputs are also in
 * fuzz/corpus/ (named regress-*).  Leaks show under `make sanitize`.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "rv_ground.h"
#include "pl_sweep.h"
#include "pl_table.h"
#include "rv_record.h"
#include "rv_tree.h"
#include "t2_case.h"

#define ORIGIN "cases/fuzz.yaml"

/* A sweep from YAML text, read as fuzz_case reads it. */
static int sweep_of(const char *yaml, pl_sweep *s, rv_err *e)
{
    rv_tree *t = NULL;
    int rc;
    rv_err_clear(e);
    memset(s, 0, sizeof *s);
    rc = rv_tree_load_string(yaml, ORIGIN, &t, e);
    if (rc == RV_OK)
        rc = pl_sweep_load_tree(ORIGIN, t, s, e);
    rv_tree_free(&t);
    return rc;
}

static int record_of(const char *text, size_t len, rv_load *l, rv_err *e)
{
    FILE *f = fmemopen((void *)(uintptr_t)text, len, "rb");
    int rc;
    rv_err_clear(e);
    if (!f)
        return -1;
    rc = rv_load_read(f, "fuzz.tsv", l, e);
    fclose(f);
    return rc;
}

static int table_of(const char *text, size_t len, pl_groups *g, rv_err *e)
{
    FILE *f = fmemopen((void *)(uintptr_t)text, len, "rb");
    int rc;
    rv_err_clear(e);
    if (!f)
        return -1;
    rc = pl_groups_read(f, "fuzz.tsv", g, e);
    fclose(f);
    return rc;
}

static int starts(const char *s, const char *prefix)
{
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

/* A sequence of n scalars "1" as YAML flow text (malloc'd). */
static char *ones(size_t n)
{
    char *s = malloc(3 * n + 3), *p = s;
    size_t i;
    if (!s)
        return NULL;
    *p++ = '[';
    for (i = 0; i < n; i++)
        p += sprintf(p, i ? ", 1" : "1");
    strcpy(p, "]");
    return s;
}

static void case_regressions(void)
{
    pl_sweep s;
    rv_err e;
    char *text = NULL;
    int rc;

    /* fuzz_case leak: a run whose case track2d rejects after reading some
       lists (a bad row of track.unsupported.sleepers) leaked them. */
    rc = sweep_of("track:\n  unsupported:\n    sleepers: [{index: 5!, gap: 1 mm}]\n"
                  "sweep:\n  track.unsupported.sleepers.0.gap: [0.5 mm, 1 mm]\n", &s, &e);
    if (rc == RV_OK) {
        rc = pl_sweep_case(&s, 0, &text, &e);
        free(text);
        text = NULL;
        pl_sweep_free(&s);
    }
    CHECK("fuzz: rejected run case is freed, located", rc == RV_EINPUT &&
          strstr(e.msg, ORIGIN ":3:") && strstr(e.msg, "index"), "rc=%d %s", rc, e.msg);

    /* Stack overflow: a sweep value of ~4 KB made rv_node_flow read past
       its buffer; now a located error. */
    {
        char *list = ones(1360), *yaml = malloc(8192);
        snprintf(yaml, 8192, "sweep:\n  track.support.k: [%s]\n", list);
        rc = sweep_of(yaml, &s, &e);
        if (rc == RV_OK)
            pl_sweep_free(&s);
        CHECK("fuzz: sweep value longer than the buffer", rc == RV_EINPUT &&
              starts(e.msg, ORIGIN ":2:21: sweep.track.support.k: value 0 is longer"),
              "rc=%d %s", rc, e.msg);
        free(list);
        free(yaml);
    }
    /* rv_node_flow at every buffer size around the value's length: -1 when
       it does not fit, never a byte written past the buffer. */
    {
        rv_tree *t = NULL;
        char buf[64];
        size_t size, bad = 0, need;
        rv_err_clear(&e);
        rc = rv_tree_load_string("v: {a: [1, 22, {b: x}], c: ~}\n", ORIGIN, &t, &e);
        need = strlen("{\"a\": [\"1\", \"22\", {\"b\": \"x\"}], \"c\": null}") + 1;
        for (size = 1; rc == RV_OK && size < sizeof buf; size++) {
            int got;
            memset(buf, '#', sizeof buf);
            got = rv_node_flow(t->root->items[0], buf, size);
            if (buf[size] != '#' || (got == 0) != (size >= need) ||
                memchr(buf, '\0', size) == NULL)
                bad++;
        }
        CHECK("fuzz: rv_node_flow keeps within its buffer", rc == RV_OK && bad == 0,
              "rc=%d bad=%zu", rc, bad);
        rv_tree_free(&t);
    }

    /* A value of more than 64 KB made rv_tree_write fail with RV_EIO and no
       message (pl_sweep_case: "run 1: "); it writes now. */
    {
        char *list = ones(30000), *yaml = malloc(100000);
        snprintf(yaml, 100000, "sweep: {track.support.k: [1]}\nassessment: [%s]\n", list);
        rc = sweep_of(yaml, &s, &e);
        if (rc == RV_OK) {
            rc = pl_sweep_case(&s, 0, &text, &e);
            pl_sweep_free(&s);
        }
        CHECK("fuzz: case with a value over 64 KB is written", rc == RV_OK && text &&
              strlen(text) > 90000, "rc=%d %s", rc, e.msg);
        free(text);
        text = NULL;
        free(list);
        free(yaml);
    }

    /* Timeout: a few lines of aliases asked for a million nodes, copied
       again for every run; now a located error above 10000. */
    {
        rv_tree *t = NULL;
        rv_err_clear(&e);
        rc = rv_tree_load_string(
            "sweep: {track.support.k: [1, 2, 3, 4]}\n"
            "assessment: [&a [x, x, x, x, x, x, x, x, x, x], &b [*a, *a, *a, *a, *a, *a, "
            "*a, *a, *a, *a], &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b], &d [*c, *c, *c, "
            "*c, *c, *c, *c, *c, *c, *c], [*d, *d, *d, *d, *d, *d, *d, *d, *d]]\n",
            ORIGIN, &t, &e);
        CHECK("fuzz: alias expansion bounded", rc == RV_EINPUT && !t &&
              starts(e.msg, ORIGIN ":2:") && strstr(e.msg, "aliases expand"),
              "rc=%d %s", rc, e.msg);
        rv_tree_free(&t);
        rc = rv_tree_load_string("a: &r [3 m, 6 m]\nb: [*r, *r, *r]\n", ORIGIN, &t, &e);
        CHECK("fuzz: aliases below the bound still read", rc == RV_OK &&
              rv_tree_get(t, "b.2.1") && strcmp(rv_tree_get(t, "b.2.1")->text, "6 m") == 0,
              "rc=%d %s", rc, e.msg);
        rv_tree_free(&t);
    }

    /* Leak: a list as the value of a numeric path in rows was added to
       the axis, then refused without being freed. */
    rc = sweep_of("sweep: {track.support.k: [1]}\nrows: [{track.support.k: [2]}]\n", &s, &e);
    if (rc == RV_OK)
        pl_sweep_free(&s);
    CHECK("fuzz: list as a row's number refused, located", rc == RV_EINPUT &&
          starts(e.msg, ORIGIN ":2:26: rows: track.support.k: expected a number"),
          "rc=%d %s", rc, e.msg);
    rc = sweep_of("sweep: {track.support.k: [1, {a: 1}]}\n", &s, &e);
    if (rc == RV_OK)
        pl_sweep_free(&s);
    CHECK("fuzz: mapping as a swept number refused, located", rc == RV_EINPUT &&
          starts(e.msg, ORIGIN ":1:30: sweep.track.support.k: value 1: expected a number"),
          "rc=%d %s", rc, e.msg);
    /* A run's errors named only the --set the pipeline made of a swept
       value; they name the sweep entry too. */
    rc = sweep_of("sweep:\n  track.unsupported.sleepers.0.gap: [1 mm]\n"
                  "  vehicle.model: [ten_dof, bogus]\n", &s, &e);
    if (rc == RV_OK) {
        rv_err_clear(&e);
        rc = pl_sweep_case(&s, 0, &text, &e);
        free(text);
        text = NULL;
        CHECK("fuzz: swept path not in the case names the sweep", rc == RV_EINPUT &&
              starts(e.msg, "run 1: " ORIGIN ":2:38: sweep.track.unsupported.sleepers.0.gap: "
                     "--set track.unsupported.sleepers.0.gap: track.unsupported.sleepers.0: "
                     "missing \"index\""),
              "rc=%d %s", rc, e.msg);
        pl_sweep_free(&s);
    } else {
        CHECK("fuzz: swept path not in the case names the sweep", 0, "rc=%d %s", rc, e.msg);
    }
    rc = sweep_of("sweep:\n  vehicle.model: [ten_dof, bogus]\n", &s, &e);
    if (rc == RV_OK) {
        rv_err_clear(&e);
        rc = pl_sweep_case(&s, 1, &text, &e);
        free(text);
        text = NULL;
        CHECK("fuzz: swept value a stage rejects names the sweep", rc == RV_EINPUT &&
              starts(e.msg, "run 2: " ORIGIN ":2:28: sweep.vehicle.model: --set "
                     "vehicle.model:1:1: vehicle.model: expected one"),
              "rc=%d %s", rc, e.msg);
        pl_sweep_free(&s);
    } else {
        CHECK("fuzz: swept value a stage rejects names the sweep", 0, "rc=%d %s", rc, e.msg);
    }

    /* regression.x as a mapping (or regression as a value) was accepted
       silently. */
    rc = sweep_of("sweep: {track.support.k: [1, 2]}\nregression: {x: {a: 1}}\n", &s, &e);
    if (rc == RV_OK)
        pl_sweep_free(&s);
    CHECK("fuzz: regression.x must be a path", rc == RV_EINPUT &&
          starts(e.msg, ORIGIN ":2:17: regression.x:"), "rc=%d %s", rc, e.msg);
    rc = sweep_of("sweep: {track.support.k: [1, 2]}\nregression: 5\n", &s, &e);
    if (rc == RV_OK)
        pl_sweep_free(&s);
    CHECK("fuzz: regression must be a mapping", rc == RV_EINPUT &&
          starts(e.msg, ORIGIN ":2:13: regression:"), "rc=%d %s", rc, e.msg);

    /* base: a folder was "YAML syntax error: input error" at 1:1. */
    rc = sweep_of("base: .\nsweep: {track.support.k: [1]}\n", &s, &e);
    if (rc == RV_OK)
        pl_sweep_free(&s);
    CHECK("fuzz: base that is a folder is an I/O error", rc == RV_EIO &&
          starts(e.msg, ORIGIN ":1:7: base: cases/.: cannot read"), "rc=%d %s", rc, e.msg);

    /* A key left at its default that conflicts with a written one was
       reported at "(default)", without a place; it is now reported at the
       key that is written. */
    {
        rv_tree *t = NULL;
        t2_case c;
        rv_ground g;
        rv_err_clear(&e);
        rc = rv_tree_load_string("irregularity: {type: german_low, wavelength_max: 0.5 m}\n",
                                 ORIGIN, &t, &e);
        if (rc == RV_OK)
            rc = t2_case_load(t, &c, &e);
        t2_case_free(&c);
        rv_tree_free(&t);
        CHECK("fuzz: conflict with a default names the key written", rc == RV_EINPUT &&
              starts(e.msg, ORIGIN ":1:50: irregularity.wavelength_max: must be longer "
                     "than irregularity.wavelength_min"),
              "rc=%d %s", rc, e.msg);
        rv_err_clear(&e);
        rc = rv_tree_load_string("name: x\n", ORIGIN, &t, &e);
        if (rc == RV_OK)
            rc = rv_tree_set(t, "ground.damping.f1=60 Hz", &e);
        if (rc == RV_OK)
            rc = rv_ground_load(t, &g, &e);
        rv_ground_free(&g);
        rv_tree_free(&t);
        CHECK("fuzz: conflict with a default names the override", rc == RV_EINPUT &&
              starts(e.msg, "--set ground.damping.f1:1:1: ground.damping.f1: must be "
                     "below ground.damping.f2"),
              "rc=%d %s", rc, e.msg);
    }

    /* Bad bytes in a file: libyaml gives an offset only; the message names
       the line and column (and a NUL byte no longer passes silently). */
    {
        char path[] = "/tmp/railvib-fuzz-XXXXXX";
        int fd = mkstemp(path);
        static const char bad[] = "name: x\ntrack:\n  sleepers: 21\x00\n";
        rv_tree *t = NULL;
        rv_err_clear(&e);
        rc = -1;
        if (fd >= 0 && write(fd, bad, sizeof bad - 1) == (ssize_t)(sizeof bad - 1)) {
            char want[64];
            rc = rv_tree_load_file(path, &t, &e);
            snprintf(want, sizeof want, "%s:3:15: YAML syntax error: control", path);
            CHECK("fuzz: NUL byte in a case file located", rc == RV_EINPUT && !t &&
                  starts(e.msg, want), "rc=%d %s", rc, e.msg);
        } else {
            CHECK("fuzz: NUL byte in a case file located", 0, "cannot write %s", path);
        }
        if (fd >= 0) {
            close(fd);
            unlink(path);
        }
        rv_tree_free(&t);
    }
}

static void record_regressions(void)
{
    static const char head[] = "# format: railvib-load 1\n";
    static const char rows[] = "# spacing_m: 0.6\nt_s\tforce_N\n0\t1\n1\t2\n";
    char text[512];
    rv_load l;
    rv_err e;
    int rc;

    /* fuzz_record: a negative sleeper index was accepted. */
    snprintf(text, sizeof text, "%s# sleeper: -3\n%s", head, rows);
    rc = record_of(text, strlen(text), &l, &e);
    rv_load_free(&l);
    CHECK("fuzz: record with a negative sleeper", rc == RV_EINPUT &&
          starts(e.msg, "fuzz.tsv:2: header sleeper"), "rc=%d %s", rc, e.msg);
    /* UBSan: (long)1e300 is undefined. */
    snprintf(text, sizeof text, "%s# sleeper: 1e300\n%s", head, rows);
    rc = record_of(text, strlen(text), &l, &e);
    rv_load_free(&l);
    CHECK("fuzz: record with a huge sleeper", rc == RV_EINPUT &&
          starts(e.msg, "fuzz.tsv:2: header sleeper"), "rc=%d %s", rc, e.msg);
    /* sscanf's %d overflowed (undefined) on a long version; trailing text
       was ignored. */
    snprintf(text, sizeof text, "# format: railvib-load 99999999999\n%s", rows);
    rc = record_of(text, strlen(text), &l, &e);
    rv_load_free(&l);
    CHECK("fuzz: record version out of range", rc == RV_EINPUT &&
          starts(e.msg, "fuzz.tsv:1: load record version 99999999999"), "rc=%d %s", rc,
          e.msg);
    snprintf(text, sizeof text, "# format: railvib-load 1x\n%s", rows);
    rc = record_of(text, strlen(text), &l, &e);
    rv_load_free(&l);
    CHECK("fuzz: record version with trailing text", rc == RV_EINPUT &&
          starts(e.msg, "fuzz.tsv:1: not a load record"), "rc=%d %s", rc, e.msg);
    /* A NUL byte cut the row short and the rest of the line was ignored. */
    {
        static const char nul[] = "# format: railvib-load 1\n# spacing_m: 0.6\nt_s\tforce_N\n"
                                  "0\t1\0junk\n1\t2\n";
        rc = record_of(nul, sizeof nul - 1, &l, &e);
        rv_load_free(&l);
        CHECK("fuzz: record with a NUL byte", rc == RV_EINPUT &&
              starts(e.msg, "fuzz.tsv:4: a NUL byte"), "rc=%d %s", rc, e.msg);
    }
    snprintf(text, sizeof text, "%s# sleeper: 31\n%s", head, rows);
    rc = record_of(text, strlen(text), &l, &e);
    CHECK("fuzz: record still read", rc == RV_OK && l.n == 2 && l.h.sleeper == 31,
          "rc=%d %s", rc, e.msg);
    rv_load_free(&l);
}

static void table_regressions(void)
{
    pl_groups g;
    rv_err e;
    int rc;

    /* fuzz_table: a NUL byte was "line longer than 4095 bytes", and the
       groups read so far leaked. */
    {
        static const char nul[] = "x\ty\tgroup\n1\t2\ta\n2\t3\ta\0b\n";
        rc = table_of(nul, sizeof nul - 1, &g, &e);
        CHECK("fuzz: table with a NUL byte", rc == RV_EINPUT && g.n == 0 && !g.g &&
              starts(e.msg, "fuzz.tsv:3: a NUL byte"), "rc=%d %s", rc, e.msg);
        pl_groups_free(&g);
    }
    /* A group name over 127 bytes was cut when stored and never matched
       again: one group per row. */
    {
        char text[1024];
        snprintf(text, sizeof text, "x\ty\tgroup\n1\t2\t%0200d\n2\t3\t%0200d\n", 1, 1);
        rc = table_of(text, strlen(text), &g, &e);
        CHECK("fuzz: table with a long group name", rc == RV_EINPUT &&
              starts(e.msg, "fuzz.tsv:2: group name"), "rc=%d %s", rc, e.msg);
        pl_groups_free(&g);
    }
    /* More than 64 columns: x beyond the 64th was not found; a line over
       4 KB was refused. */
    {
        char text[16384];
        size_t used = 0;
        int k;
        for (k = 0; k < 70; k++)
            used += (size_t)snprintf(text + used, sizeof text - used, "c%d\t", k);
        used += (size_t)snprintf(text + used, sizeof text - used, "x\ty\n");
        for (k = 0; k < 70; k++)
            used += (size_t)snprintf(text + used, sizeof text - used, "%060d\t", k);
        used += (size_t)snprintf(text + used, sizeof text - used, "1\t2\n");
        rc = table_of(text, used, &g, &e);
        CHECK("fuzz: table with many and long columns", rc == RV_OK && g.n == 1 &&
              g.g[0].n == 1 && g.g[0].x[0] == 1.0 && g.g[0].y[0] == 2.0,
              "rc=%d %s", rc, e.msg);
        pl_groups_free(&g);
    }
}

int main(void)
{
    case_regressions();
    record_regressions();
    table_regressions();
    return check_exit();
}
