#include "pl_table.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_esc.h"
#include "rv_fmt.h"
#include "rv_units.h"

void pl_groups_free(pl_groups *gs)
{
    size_t i;
    if (!gs)
        return;
    for (i = 0; i < gs->n; i++) {
        free(gs->g[i].x);
        free(gs->g[i].y);
    }
    free(gs->g);
    gs->g = NULL;
    gs->n = 0;
}

int pl_groups_add(pl_groups *gs, const char *group, double x, double y, rv_err *e)
{
    size_t i;
    pl_group *g = NULL;
    /* Written back to a table and to the terminal: a control character
       there would be a command, not a name, and so would a C1 control
       byte (0x9b opens an escape sequence on an 8-bit terminal) or a
       bidirectional override; shown here escaped. */
    if (!rv_esc_is_plain(group)) {
        char shown[512];
        rv_esc_term(group, shown, sizeof shown);
        return rv_fail(e, RV_EINPUT, "group name \"%s\" holds a control character (an "
                       "escape, a carriage return), a bidirectional override or bytes "
                       "that are not UTF-8: use plain text", shown);
    }
    /* A longer name would be cut when stored and then never match itself,
       making a group per point. */
    if (strlen(group) >= sizeof gs->g->name)
        return rv_fail(e, RV_EINPUT, "group name \"%.20s...\" is longer than %zu bytes",
                       group, sizeof gs->g->name - 1);
    for (i = 0; i < gs->n; i++)
        if (strcmp(gs->g[i].name, group) == 0)
            g = &gs->g[i];
    if (!g) {
        pl_group *ng = realloc(gs->g, (gs->n + 1) * sizeof *ng);
        if (!ng)
            return rv_fail(e, RV_EIO, "out of memory");
        gs->g = ng;
        g = &gs->g[gs->n++];
        memset(g, 0, sizeof *g);
        snprintf(g->name, sizeof g->name, "%s", group);
    }
    if (g->n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 16;
        double *nx = realloc(g->x, cap * sizeof *nx), *ny;
        if (!nx)
            return rv_fail(e, RV_EIO, "out of memory");
        g->x = nx;
        ny = realloc(g->y, cap * sizeof *ny);
        if (!ny)
            return rv_fail(e, RV_EIO, "out of memory");
        g->y = ny;
        g->cap = cap;
    }
    g->x[g->n] = x;
    g->y[g->n] = y;
    g->n++;
    return RV_OK;
}

/* Split a line at tabs in place into *fields (grown as needed); returns the
   field count, or -1 when out of memory. */
long pl_split_tabs(char *line, char ***fields, size_t *cap)
{
    size_t n = 1;
    char *p;
    for (p = line; (p = strchr(p, '\t')) != NULL; p++)
        n++;
    if (n > *cap) {
        char **nf = realloc(*fields, n * sizeof *nf);
        if (!nf)
            return -1;
        *fields = nf;
        *cap = n;
    }
    n = 0;
    p = line;
    for (;;) {
        (*fields)[n++] = p;
        p = strchr(p, '\t');
        if (!p)
            break;
        *p++ = '\0';
    }
    return (long)n;
}

long pl_read_fields(FILE *f, const char *name, char **line, size_t *cap, char ***fields,
                    size_t *fcap, long *lineno, rv_err *e)
{
    ssize_t got;
    /* getline: no length limit, and the true length, so a NUL byte (a
       binary file) is seen rather than cutting the line short. */
    while ((got = getline(line, cap, f)) >= 0) {
        size_t len = (size_t)got;
        long nf;
        (*lineno)++;
        if (memchr(*line, '\0', len)) {
            rv_fail(e, RV_EINPUT, "%s:%ld: a NUL byte: not a text table", name, *lineno);
            return -1;
        }
        if (len && (*line)[len - 1] == '\n')
            (*line)[--len] = '\0';
        if (len && (*line)[len - 1] == '\r')
            (*line)[--len] = '\0';
        if ((*line)[0] == '#' || len == 0)
            continue;
        if ((nf = pl_split_tabs(*line, fields, fcap)) < 0) {
            rv_fail(e, RV_EIO, "out of memory");
            return -1;
        }
        return nf;
    }
    return 0;
}

int pl_groups_read(FILE *f, const char *name, pl_groups *out, rv_err *e)
{
    char *line = NULL, **fields = NULL;
    size_t cap = 0, fcap = 0;
    long lineno = 0, ncol = 0;
    long ix = -1, iy = -1, ig = -1;
    int rc = RV_OK;
    memset(out, 0, sizeof *out);
    while (rc == RV_OK) {
        long nf = pl_read_fields(f, name, &line, &cap, &fields, &fcap, &lineno, e), k;
        double x, y;
        if (nf <= 0) {
            rc = nf < 0 ? (e ? e->code : RV_EINPUT) : RV_OK;
            break;
        }
        if (ix < 0) {
            for (k = 0; k < nf && rc == RV_OK; k++) {
                long *col = strcmp(fields[k], "x") == 0 ? &ix : strcmp(fields[k], "y") == 0
                            ? &iy : strcmp(fields[k], "group") == 0 ? &ig : NULL;
                /* Two columns x: which one is meant cannot be known, and
                   taking the last would fit other data without a word. */
                if (col && *col >= 0)
                    rc = rv_fail(e, RV_EINPUT, "%s:%ld: the header names column \"%s\" "
                                 "twice (fields %ld and %ld): name each of x, y and group "
                                 "once", name, lineno, fields[k], *col + 1, k + 1);
                else if (col)
                    *col = k;
            }
            if (rc)
                break;
            if (ix < 0 || iy < 0) {
                rc = rv_fail(e, RV_EINPUT, "%s:%ld: the header must name the "
                             "columns x and y (tab-separated; group optional)",
                             name, lineno);
                break;
            }
            ncol = nf;
            continue;
        }
        if (nf != ncol) {
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: %ld fields, the header has %ld", name,
                         lineno, nf, ncol);
            break;
        }
        if (rv_parse_number(fields[ix], &x) != 0 || rv_parse_number(fields[iy], &y) != 0) {
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: x and y must be finite numbers "
                         "(\"%s\", \"%s\")", name, lineno, fields[ix], fields[iy]);
            break;
        }
        if ((rc = pl_groups_add(out, ig >= 0 ? fields[ig] : "all", x, y, e)) != RV_OK)
            rv_err_prefix(e, "%s:%ld: ", name, lineno);
    }
    free(line);
    free(fields);
    if (rc == RV_OK && ferror(f))
        rc = rv_fail(e, RV_EIO, "%s: read error%s%s", name, errno ? ": " : "",
                     errno ? strerror(errno) : "");
    if (rc == RV_OK && ix < 0)
        rc = rv_fail(e, RV_EINPUT, "%s: empty input (expected a header x, y and rows)",
                     name);
    if (rc == RV_OK && out->n == 0)
        rc = rv_fail(e, RV_EINPUT, "%s: no data rows", name);
    if (rc != RV_OK)
        pl_groups_free(out);
    return rc;
}

void pl_table_header(FILE *f)
{
    /* The contract's columns first, in its order; what was added since
       comes after (best_adj_r2: the old per-group best; the 95 %
       prediction half-widths at the ends and middle of the x range). */
    fputs("group\tmodel\ta\tb\tc\tr2\tadj_r2\trmse\tn\tx_min\tx_max\tbest\tse_a\tse_b"
          "\tse_c\tbest_adj_r2\tpi95_x_min\tpi95_x_mid\tpi95_x_max\n", f);
}

static void put(FILE *f, double v)
{
    char buf[RV_FMT_NUM];
    fputc('\t', f);
    /* Never inf: a spreadsheet reads it as text, R as infinity. */
    fputs(!isfinite(v) ? "NA" : rv_fmt_num(v, buf), f);
}

void pl_table_rows(FILE *f, const char *group, const pl_fit *fits)
{
    int m;
    for (m = 0; m < PL_N_MODELS; m++) {
        const pl_fit *p = &fits[m];
        int k;
        fprintf(f, "%s\t%s", group, pl_model_name(m));
        for (k = 0; k < 3; k++)
            put(f, p->ok ? p->par[k] : NAN);
        put(f, p->ok ? p->r2 : NAN);
        put(f, p->ok ? p->adj_r2 : NAN);
        put(f, p->ok ? p->rmse : NAN);
        fprintf(f, "\t%zu", p->n);
        put(f, p->x_min);
        put(f, p->x_max);
        fprintf(f, "\t%d", p->best);
        for (k = 0; k < 3; k++)
            put(f, p->ok ? p->se[k] : NAN);
        fprintf(f, "\t%d", p->best_here);
        for (k = 0; k < 3; k++) {
            double x = k == 0 ? p->x_min : k == 2 ? p->x_max : 0.5 * (p->x_min + p->x_max);
            double lo, hi;
            put(f, pl_fit_interval(p, x, 0.95, &lo, &hi) == RV_OK ? 0.5 * (hi - lo) : NAN);
        }
        fputc('\n', f);
    }
}
