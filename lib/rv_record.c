#include "rv_record.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rv_fmt.h"
#include "rv_units.h"
#include <stddef.h>

void rv_record_header_num(FILE *f, const char *key, double v)
{
    char buf[RV_FMT_NUM];
    fprintf(f, "# %s: %s\n", key, rv_fmt_num(v, buf));
}

void rv_record_row(FILE *f, const double *x, size_t n)
{
    char buf[RV_FMT_NUM];
    size_t i;
    for (i = 0; i < n; i++) {
        fputs(rv_fmt_num(x[i], buf), f);
        fputc(i + 1 < n ? '\t' : '\n', f);
    }
}

int rv_record_write_load(FILE *f, const rv_load_header *h, const double *t,
                         const double *force, size_t n, rv_err *e)
{
    size_t i;
    fprintf(f, "# format: %s %d\n", RV_LOAD_FORMAT, RV_LOAD_VERSION);
    fprintf(f, "# case: %s\n", h->case_name);
    fprintf(f, "# sleeper: %ld\n", h->sleeper);
    rv_record_header_num(f, "spacing_m", h->spacing_m);
    rv_record_header_num(f, "peak_force_N", h->peak_force_N);
    rv_record_header_num(f, "peak_time_s", h->peak_time_s);
    rv_record_header_num(f, "peak_sleeper_displacement_m",
                         h->peak_sleeper_displacement_m);
    rv_record_header_num(f, "support_k_N_m", h->support_k_N_m);
    rv_record_header_num(f, "speed_m_s", h->speed_m_s);
    if (h->voids >= 0)
        fprintf(f, "# voids_closed: %ld/%ld\n", h->voids_closed, h->voids);
    fprintf(f, "# rows: %zu\n", n);
    fputs("t_s\tforce_N\n", f);
    for (i = 0; i < n; i++) {
        const double row[2] = {t[i], force[i]};
        rv_record_row(f, row, 2);
    }
    (void)e; /* write errors are caught where the output is committed */
    return RV_OK;
}

int rv_load_read_path(const char *path, rv_load *out, rv_err *e)
{
    FILE *f = fopen(path, "rb");
    int rc;
    if (!f) {
        memset(out, 0, sizeof *out);
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    }
    rc = rv_load_read(f, path, out, e);
    fclose(f);
    return rc;
}

void rv_load_free(rv_load *l)
{
    if (!l)
        return;
    free(l->t);
    free(l->force);
    memset(l, 0, sizeof *l);
}

/* One line into a growing buffer; returns its length, -1 at EOF, -2 out
   of memory.  Sets *complete to 0 when the line had no newline (a cut
   file).  getline: a record of 10⁵ rows and 10² columns reads in a
   fraction of a second. */
static long read_line(FILE *f, char **buf, size_t *cap, int *complete)
{
    ssize_t got;
    size_t len;
    errno = 0;
    got = getline(buf, cap, f);
    *complete = 0;
    if (got < 0)
        return errno == ENOMEM ? -2 : -1;
    len = (size_t)got;
    if (len > 0 && (*buf)[len - 1] == '\n') {
        *complete = 1;
        len--;
    }
    if (len > 0 && (*buf)[len - 1] == '\r')
        len--; /* tolerate CRLF */
    (*buf)[len] = '\0';
    return (long)len;
}

static int header_number(const char *name, long line, const char *key,
                         const char *val, double *out, rv_err *e)
{
    if (rv_parse_number(val, out) != 0)
        return rv_fail(e, RV_EINPUT, "%s:%ld: header %s: \"%s\" is not a "
                       "finite number", name, line, key, val);
    return RV_OK;
}

/* Parse "# key: value" into the header. */
static int load_header_line(const char *name, long line, char *text,
                            rv_load_header *h, unsigned *seen, rv_err *e)
{
    char *key = text + 1, *val;
    while (*key == ' ')
        key++;
    val = strstr(key, ": ");
    if (!val)
        return RV_OK; /* a comment */
    *val = '\0';
    val += 2;
    if (strcmp(key, "format") == 0) {
        /* "railvib-load N": strtol, not sscanf's %d, whose overflow is
           undefined; nothing may follow the version. */
        size_t flen = strlen(RV_LOAD_FORMAT);
        char *end;
        long version = 0;
        int ok = strncmp(val, RV_LOAD_FORMAT, flen) == 0 && val[flen] == ' ' &&
                 val[flen + 1] >= '0' && val[flen + 1] <= '9';
        if (ok) {
            version = strtol(val + flen + 1, &end, 10);
            ok = *end == '\0';
        }
        if (!ok)
            return rv_fail(e, RV_EINPUT, "%s:%ld: not a load record (format "
                           "\"%s\", expected \"%s %d\")", name, line, val,
                           RV_LOAD_FORMAT, RV_LOAD_VERSION);
        if (version != RV_LOAD_VERSION)
            return rv_fail(e, RV_EINPUT, "%s:%ld: load record version %s; this "
                           "program reads version %d", name, line, val + flen + 1,
                           RV_LOAD_VERSION);
        *seen |= 1u;
    } else if (strcmp(key, "case") == 0) {
        snprintf(h->case_name, sizeof h->case_name, "%s", val);
    } else if (strcmp(key, "sleeper") == 0) {
        double v;
        /* Bounded before the conversion: (long) of a huge double is
           undefined. */
        if (header_number(name, line, key, val, &v, e) || v != floor(v) || v < 0 ||
            v > 1e9)
            return rv_fail(e, RV_EINPUT, "%s:%ld: header sleeper: \"%s\" is "
                           "not a sleeper index", name, line, val);
        h->sleeper = (long)v;
    } else if (strcmp(key, "rows") == 0) {
        double v;
        if (header_number(name, line, key, val, &v, e) || v != floor(v) || v < 2 ||
            v > 1e12)
            return rv_fail(e, RV_EINPUT, "%s:%ld: header rows: \"%s\" is not a "
                           "row count", name, line, val);
        h->rows = (long)v;
    } else {
        static const struct { const char *key; size_t off; } nums[] = {
            {"spacing_m", offsetof(rv_load_header, spacing_m)},
            {"peak_force_N", offsetof(rv_load_header, peak_force_N)},
            {"peak_time_s", offsetof(rv_load_header, peak_time_s)},
            {"peak_sleeper_displacement_m",
             offsetof(rv_load_header, peak_sleeper_displacement_m)},
            {"support_k_N_m", offsetof(rv_load_header, support_k_N_m)},
            {"speed_m_s", offsetof(rv_load_header, speed_m_s)},
        };
        size_t i;
        for (i = 0; i < sizeof nums / sizeof nums[0]; i++)
            if (strcmp(key, nums[i].key) == 0) {
                int rc = header_number(name, line, key, val,
                                       (double *)(void *)((char *)h + nums[i].off), e);
                if (rc)
                    return rc;
                if (i == 0)
                    *seen |= 2u;
            }
    }
    return RV_OK;
}

/* Append a row, growing the arrays. */
static int push_row(rv_load *l, size_t *cap, double t, double f, rv_err *e)
{
    if (l->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 1024;
        double *nt = realloc(l->t, nc * sizeof *nt), *nf;
        if (!nt)
            return rv_fail(e, RV_EIO, "out of memory");
        l->t = nt;
        nf = realloc(l->force, nc * sizeof *nf);
        if (!nf)
            return rv_fail(e, RV_EIO, "out of memory");
        l->force = nf;
        *cap = nc;
    }
    l->t[l->n] = t;
    l->force[l->n] = f;
    l->n++;
    return RV_OK;
}

static int load_row(const char *name, long line, char *text, rv_load *l,
                    size_t *cap, rv_err *e)
{
    char *tab = strchr(text, '\t');
    double t, f;
    if (!tab || strchr(tab + 1, '\t'))
        return rv_fail(e, RV_EINPUT, "%s:%ld: expected two tab-separated "
                       "numbers (t_s, force_N)", name, line);
    *tab = '\0';
    if (rv_parse_number(text, &t) != 0 || rv_parse_number(tab + 1, &f) != 0)
        return rv_fail(e, RV_EINPUT, "%s:%ld: \"%s\", \"%s\" are not two finite "
                       "numbers", name, line, text, tab + 1);
    if (l->n > 0 && !(t > l->t[l->n - 1]))
        return rv_fail(e, RV_EINPUT, "%s:%ld: time %.17g does not increase "
                       "(previous %.17g)", name, line, t, l->t[l->n - 1]);
    return push_row(l, cap, t, f, e);
}

/*
 * What a record reader does with each kind of line: the driver below reads
 * the lines and keeps the rules every record shares (a format line first,
 * no NUL byte, no line cut off, no header line among the rows, no empty
 * row, a column line, two rows or more and as many as the header says).
 */
typedef struct record_kind {
    const char *what;              /* "load record" */
    const char *format;
    int version;
    const char *from;              /* the program that writes it */
    int (*header)(void *r, const char *name, long line, char *buf, unsigned *seen,
                  rv_err *e);
    int (*columns)(void *r, const char *name, long line, char *buf, unsigned seen,
                   rv_err *e);
    int (*row)(void *r, const char *name, long line, char *buf, size_t *rcap, rv_err *e);
    /* checks of the complete header before the row counts', and after */
    int (*before_rows)(const void *r, const char *name, unsigned seen, rv_err *e);
    int (*after_rows)(const void *r, const char *name, rv_err *e);
    size_t (*n_rows)(const void *r);
    long (*rows_promised)(const void *r);
} record_kind;

static int read_record(FILE *f, const char *name, const record_kind *k, void *r, rv_err *e)
{
    char *buf = NULL;
    size_t cap = 0, rcap = 0;
    long line = 0, len;
    int complete = 1, rc = RV_OK, columns = 0;
    unsigned seen = 0;
    while (rc == RV_OK && (len = read_line(f, &buf, &cap, &complete)) >= 0) {
        line++;
        if (!complete) {
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: the record is cut off in the middle of a "
                         "line (truncated?)", name, line);
        } else if (!columns && buf[0] != '#' && !(seen & 1u)) {
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: not a %s (no \"# format: %s %d\" line "
                         "first)", name, line, k->what, k->format, k->version);
        } else if (memchr(buf, '\0', (size_t)len)) {
            /* The text functions below would stop at it and read a cut
               line as a whole one. */
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: a NUL byte: not a text record", name, line);
        } else if (buf[0] == '#') {
            if (columns)
                rc = rv_fail(e, RV_EINPUT, "%s:%ld: header line after the column names",
                             name, line);
            else
                rc = k->header(r, name, line, buf, &seen, e);
        } else if (!columns) {
            rc = k->columns(r, name, line, buf, seen, e);
            columns = 1;
        } else if (len == 0) {
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: empty line in the rows", name, line);
        } else {
            rc = k->row(r, name, line, buf, &rcap, e);
        }
    }
    if (len == -2)
        rc = rv_fail(e, RV_EIO, "out of memory");
    free(buf);
    if (rc == RV_OK && ferror(f))
        rc = rv_fail(e, RV_EIO, "%s: read error%s%s", name, errno ? ": " : "",
                     errno ? strerror(errno) : "");
    if (rc == RV_OK && line == 0)
        rc = rv_fail(e, RV_EINPUT, "%s: empty input (expected a %s from %s)", name, k->what,
                     k->from);
    if (rc == RV_OK && !columns)
        rc = rv_fail(e, RV_EINPUT, "%s:%ld: the record ends before its column names "
                     "(truncated?)", name, line);
    if (rc == RV_OK && k->before_rows)
        rc = k->before_rows(r, name, seen, e);
    if (rc == RV_OK && k->n_rows(r) < 2)
        rc = rv_fail(e, RV_EINPUT, "%s:%ld: the record has %zu rows; at least two are "
                     "needed (truncated?)", name, line, k->n_rows(r));
    if (rc == RV_OK && k->rows_promised(r) > 0 && (size_t)k->rows_promised(r) != k->n_rows(r))
        rc = rv_fail(e, RV_EINPUT, "%s:%ld: the record has %zu rows; its header says %ld "
                     "(truncated?)", name, line, k->n_rows(r), k->rows_promised(r));
    if (rc == RV_OK && k->after_rows)
        rc = k->after_rows(r, name, e);
    return rc;
}

/* ---- load records ---- */

static int load_header_cb(void *r, const char *name, long line, char *buf, unsigned *seen,
                          rv_err *e)
{
    return load_header_line(name, line, buf, &((rv_load *)r)->h, seen, e);
}

static int load_columns_cb(void *r, const char *name, long line, char *buf, unsigned seen,
                           rv_err *e)
{
    (void)r;
    (void)seen;
    if (strcmp(buf, "t_s\tforce_N") != 0) {
        /* Shown as written, tabs as <TAB> like the expected line. */
        char got[400];
        size_t i, n = 0;
        for (i = 0; buf[i] && i < 60 && n + 6 < sizeof got; i++) {
            if (buf[i] == '\t') {
                memcpy(got + n, "<TAB>", 5);
                n += 5;
            } else {
                got[n++] = buf[i];
            }
        }
        got[n] = '\0';
        return rv_fail(e, RV_EINPUT, "%s:%ld: expected the columns \"t_s<TAB>force_N\", "
                       "got \"%s\"", name, line, got);
    }
    return RV_OK;
}

static int load_row_cb(void *r, const char *name, long line, char *buf, size_t *rcap,
                       rv_err *e)
{
    return load_row(name, line, buf, r, rcap, e);
}

static int load_before_rows(const void *r, const char *name, unsigned seen, rv_err *e)
{
    (void)r;
    return seen & 2u ? RV_OK : rv_fail(e, RV_EINPUT, "%s: the header lacks spacing_m", name);
}

static size_t load_n_rows(const void *r)
{
    return ((const rv_load *)r)->n;
}

static long load_rows_promised(const void *r)
{
    return ((const rv_load *)r)->h.rows;
}

static const record_kind load_kind = {
    "load record", RV_LOAD_FORMAT, RV_LOAD_VERSION, "track2d", load_header_cb,
    load_columns_cb, load_row_cb, load_before_rows, NULL, load_n_rows, load_rows_promised};

int rv_load_read(FILE *f, const char *name, rv_load *out, rv_err *e)
{
    int rc;
    memset(out, 0, sizeof *out);
    if ((rc = read_record(f, name, &load_kind, out, e)) != RV_OK)
        rv_load_free(out);
    return rc;
}

/* ---- forces records ---- */

int rv_record_write_forces(FILE *f, const rv_forces_header *h, const double *t,
                           const double *F, size_t n, rv_err *e)
{
    size_t i, j, ns = (size_t)h->sleepers;
    char buf[RV_FMT_NUM];
    fprintf(f, "# format: %s %d\n", RV_FORCES_FORMAT, RV_FORCES_VERSION);
    fprintf(f, "# case: %s\n", h->case_name);
    rv_record_header_num(f, "spacing_m", h->spacing_m);
    rv_record_header_num(f, "speed_m_s", h->speed_m_s);
    rv_record_header_num(f, "support_k_N_m", h->support_k_N_m);
    fprintf(f, "# sleepers: %ld\n", h->sleepers);
    if (h->sleeper >= 0)
        fprintf(f, "# sleeper: %ld\n", h->sleeper);
    fprintf(f, "# cars: %ld\n", h->cars > 0 ? h->cars : 1);
    rv_record_header_num(f, "car_length_m", h->car_length_m);
    fprintf(f, "# rows: %zu\n", n);
    fputs("t_s", f);
    for (j = 0; j < ns; j++)
        fprintf(f, "\tF_s%zu_N", j);
    fputc('\n', f);
    for (i = 0; i < n; i++) {
        fputs(rv_fmt_num(t[i], buf), f);
        for (j = 0; j < ns; j++) {
            fputc('\t', f);
            fputs(rv_fmt_num(F[i * ns + j], buf), f);
        }
        fputc('\n', f);
    }
    (void)e; /* write errors are caught where the output is committed */
    return RV_OK;
}

void rv_forces_free(rv_forces *r)
{
    if (!r)
        return;
    free(r->t);
    free(r->f);
    memset(r, 0, sizeof *r);
}

int rv_record_kind(const char *line)
{
    static const char head[] = "# format: ";
    size_t n = sizeof head - 1;
    if (strncmp(line, head, n) != 0)
        return RV_RECORD_UNKNOWN;
    line += n;
    if (strncmp(line, RV_LOAD_FORMAT " ", strlen(RV_LOAD_FORMAT) + 1) == 0)
        return RV_RECORD_LOAD;
    if (strncmp(line, RV_FORCES_FORMAT " ", strlen(RV_FORCES_FORMAT) + 1) == 0)
        return RV_RECORD_FORCES;
    return RV_RECORD_UNKNOWN;
}

/* A header line "# key: value" of a forces record. */
static int forces_header_line(const char *name, long line, char *text, rv_forces_header *h,
                              unsigned *seen, rv_err *e)
{
    char *key = text + 1, *val;
    double v;
    while (*key == ' ')
        key++;
    val = strstr(key, ": ");
    if (!val)
        return RV_OK; /* a comment */
    *val = '\0';
    val += 2;
    if (strcmp(key, "format") == 0) {
        size_t flen = strlen(RV_FORCES_FORMAT);
        char *end;
        long version = 0;
        int ok = strncmp(val, RV_FORCES_FORMAT, flen) == 0 && val[flen] == ' ' &&
                 val[flen + 1] >= '0' && val[flen + 1] <= '9';
        if (ok) {
            version = strtol(val + flen + 1, &end, 10);
            ok = *end == '\0';
        }
        if (!ok)
            return rv_fail(e, RV_EINPUT, "%s:%ld: not a forces record (format \"%s\", "
                           "expected \"%s %d\")", name, line, val, RV_FORCES_FORMAT,
                           RV_FORCES_VERSION);
        if (version != RV_FORCES_VERSION)
            return rv_fail(e, RV_EINPUT, "%s:%ld: forces record version %s; this program "
                           "reads version %d", name, line, val + flen + 1, RV_FORCES_VERSION);
        *seen |= 1u;
    } else if (strcmp(key, "case") == 0) {
        snprintf(h->case_name, sizeof h->case_name, "%s", val);
    } else if (strcmp(key, "sleepers") == 0 || strcmp(key, "rows") == 0 ||
               strcmp(key, "sleeper") == 0 || strcmp(key, "cars") == 0) {
        static const struct { const char *key, *what; double lo, hi; } w[] = {
            {"sleepers", "sleeper count (1 to 100000)", 1, 1e5},
            {"rows", "row count", 2, 1e12},
            {"sleeper", "sleeper index", 0, 1e5},
            {"cars", "car count (1 to 100)", 1, 100}};
        size_t q;
        for (q = 0; strcmp(key, w[q].key) != 0; q++)
            ;
        /* Bounded before the conversion: (long) of a huge double is
           undefined. */
        if (header_number(name, line, key, val, &v, e) || v != floor(v) || v < w[q].lo ||
            v > w[q].hi)
            return rv_fail(e, RV_EINPUT, "%s:%ld: header %s: \"%s\" is not a %s", name,
                           line, key, val, w[q].what);
        if (q == 0)
            h->sleepers = (long)v;
        else if (q == 1)
            h->rows = (long)v;
        else if (q == 2)
            h->sleeper = (long)v;
        else
            h->cars = (long)v;
        *seen |= q == 0 ? 8u : 0u;
    } else if (strcmp(key, "car_length_m") == 0) {
        int rc = header_number(name, line, key, val, &v, e);
        if (rc)
            return rc;
        if (!(v >= 0.0 && v <= 1e4))
            return rv_fail(e, RV_EINPUT, "%s:%ld: header car_length_m: \"%s\" is not a "
                           "car length", name, line, val);
        h->car_length_m = v;
    } else if (strcmp(key, "spacing_m") == 0 || strcmp(key, "speed_m_s") == 0 ||
               strcmp(key, "support_k_N_m") == 0) {
        int rc = header_number(name, line, key, val, &v, e);
        if (rc)
            return rc;
        if (key[1] == 'p' && key[2] == 'a') {
            h->spacing_m = v;
            *seen |= 2u;
        } else if (key[1] == 'p') {
            h->speed_m_s = v;
            *seen |= 4u;
        } else {
            h->support_k_N_m = v;
        }
    }
    return RV_OK;
}

/* The column line: t_s then F_s0_N ... F_s<N-1>_N, tab-separated. */
static int forces_columns(const char *name, long line, const char *text, long sleepers,
                          rv_err *e)
{
    const char *p = text;
    long j;
    char want[48];
    if (strncmp(p, "t_s", 3) != 0)
        return rv_fail(e, RV_EINPUT, "%s:%ld: expected the columns t_s, F_s0_N, ... "
                       "(tab-separated)", name, line);
    p += 3;
    for (j = 0; j < sleepers; j++) {
        int n = snprintf(want, sizeof want, "\tF_s%ld_N", j);
        if (strncmp(p, want, (size_t)n) != 0)
            return rv_fail(e, RV_EINPUT, "%s:%ld: column %ld should be F_s%ld_N (the "
                           "header says %ld sleepers)", name, line, j + 2, j, sleepers);
        p += n;
    }
    if (*p)
        return rv_fail(e, RV_EINPUT, "%s:%ld: more columns than the %ld sleepers the "
                       "header says", name, line, sleepers);
    return RV_OK;
}

/* One row: t and the sleepers' forces, appended. */
static int forces_row(const char *name, long line, char *text, rv_forces *r, size_t *cap,
                      rv_err *e)
{
    size_t ns = (size_t)r->h.sleepers, j;
    char *p = text;
    double t;
    if (r->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 1024;
        double *nt, *nf;
        if (nc > ((size_t)-1) / (sizeof *nf * (ns + 1)))
            return rv_fail(e, RV_EIO, "out of memory");
        nt = realloc(r->t, nc * sizeof *nt);
        if (!nt)
            return rv_fail(e, RV_EIO, "out of memory");
        r->t = nt;
        nf = realloc(r->f, nc * ns * sizeof *nf);
        if (!nf)
            return rv_fail(e, RV_EIO, "out of memory");
        r->f = nf;
        *cap = nc;
    }
    for (j = 0; j <= ns; j++) {
        char *end = strchr(p, '\t');
        double v;
        if ((end == NULL) != (j == ns))
            return rv_fail(e, RV_EINPUT, "%s:%ld: expected %zu tab-separated numbers "
                           "(t_s and %zu sleepers)", name, line, ns + 1, ns);
        if (end)
            *end = '\0';
        if (rv_parse_number(p, &v) != 0)
            return rv_fail(e, RV_EINPUT, "%s:%ld: field %zu \"%.40s\" is not a finite "
                           "number", name, line, j + 1, p);
        if (j == 0)
            t = v;
        else
            r->f[r->n * ns + j - 1] = v;
        p = end ? end + 1 : p;
    }
    if (r->n > 0 && !(t > r->t[r->n - 1]))
        return rv_fail(e, RV_EINPUT, "%s:%ld: time %.17g does not increase (previous %.17g)",
                       name, line, t, r->t[r->n - 1]);
    r->t[r->n++] = t;
    return RV_OK;
}

static int forces_header_cb(void *r, const char *name, long line, char *buf, unsigned *seen,
                            rv_err *e)
{
    return forces_header_line(name, line, buf, &((rv_forces *)r)->h, seen, e);
}

static int forces_columns_cb(void *r, const char *name, long line, char *buf, unsigned seen,
                             rv_err *e)
{
    if ((seen & 14u) != 14u)
        return rv_fail(e, RV_EINPUT, "%s:%ld: the header lacks %s", name, line,
                       !(seen & 2u) ? "spacing_m" : !(seen & 4u) ? "speed_m_s" : "sleepers");
    return forces_columns(name, line, buf, ((rv_forces *)r)->h.sleepers, e);
}

static int forces_row_cb(void *r, const char *name, long line, char *buf, size_t *rcap,
                         rv_err *e)
{
    return forces_row(name, line, buf, r, rcap, e);
}

static int forces_after_rows(const void *r, const char *name, rv_err *e)
{
    const rv_forces_header *h = &((const rv_forces *)r)->h;
    if (!(h->spacing_m > 0.0))
        return rv_fail(e, RV_EINPUT, "%s: header spacing_m must be > 0", name);
    if (!(h->speed_m_s > 0.0))
        return rv_fail(e, RV_EINPUT, "%s: header speed_m_s must be > 0", name);
    if (h->sleeper >= h->sleepers)
        return rv_fail(e, RV_EINPUT, "%s: header sleeper %ld is not one of the %ld sleepers",
                       name, h->sleeper, h->sleepers);
    return RV_OK;
}

static size_t forces_n_rows(const void *r)
{
    return ((const rv_forces *)r)->n;
}

static long forces_rows_promised(const void *r)
{
    return ((const rv_forces *)r)->h.rows;
}

static const record_kind forces_kind = {
    "forces record", RV_FORCES_FORMAT, RV_FORCES_VERSION, "track2d --forces",
    forces_header_cb, forces_columns_cb, forces_row_cb, NULL, forces_after_rows,
    forces_n_rows, forces_rows_promised};

int rv_forces_read(FILE *f, const char *name, rv_forces *out, rv_err *e)
{
    int rc;
    memset(out, 0, sizeof *out);
    out->h.sleeper = -1;
    out->h.cars = 1;
    if ((rc = read_record(f, name, &forces_kind, out, e)) != RV_OK)
        rv_forces_free(out);
    return rc;
}
