#include "pl_assess.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <sys/wait.h>
#include <stdlib.h>
#include <string.h>

#include "rv_fmt.h"
#include "rv_out.h"
#include "rv_units.h"

int pl_criteria_read(const pl_sweep *s, pl_criteria *c, rv_err *e)
{
    static const double bs5228[4] = {0.14, 0.3, 1.0, 10.0};
    const rv_node *n = rv_tree_get(s->spec, "assessment.levels");
    const rv_node *a = rv_tree_get(s->spec, "assessment");
    char where[512];
    size_t i;
    memset(c, 0, sizeof *c);
    if (a && a->kind != RV_NODE_MAP)
        return rv_fail(e, RV_EINPUT, "%s: assessment: expected a mapping "
                       "(levels: [0.3 mm/s, 1 mm/s])",
                       rv_node_where(a, where, sizeof where));
    if (a && a->kind == RV_NODE_MAP)
        for (i = 0; i < a->n; i++)
            if (strcmp(a->keys[i], "levels") != 0)
                return rv_fail(e, RV_EINPUT, "%s: unknown key \"assessment.%s\" (known "
                               "here: levels)",
                               rv_node_where(a->items[i], where, sizeof where), a->keys[i]);
    if (!n) {
        c->n_levels = 4;
        memcpy(c->levels, bs5228, sizeof bs5228);
        return RV_OK;
    }
    if (n->kind != RV_NODE_SEQ || n->n == 0 || n->n > PL_MAX_LEVELS)
        return rv_fail(e, RV_EINPUT, "%s: assessment.levels: expected a list of 1 to %d "
                       "velocities, e.g. [0.3 mm/s, 1 mm/s]",
                       rv_node_where(n, where, sizeof where), PL_MAX_LEVELS);
    for (i = 0; i < n->n; i++) {
        char why[256];
        double v;
        if (n->items[i]->kind != RV_NODE_SCALAR ||
            rv_quantity_parse(n->items[i]->text, RV_DIM_SPEED, &v, why, sizeof why, NULL) != 0)
            return rv_fail(e, RV_EINPUT, "%s: assessment.levels.%zu: %s",
                           rv_node_where(n->items[i], where, sizeof where), i,
                           n->items[i]->kind == RV_NODE_SCALAR ? why : "expected a velocity");
        if (!(v > 0.0) || (i > 0 && !(v * 1e3 > c->levels[i - 1])))
            return rv_fail(e, RV_EINPUT, "%s: assessment.levels: levels must be positive "
                           "and increase", rv_node_where(n->items[i], where, sizeof where));
        c->levels[i] = v * 1e3;   /* mm/s */
    }
    c->n_levels = n->n;
    return RV_OK;
}

double pl_din4150(int line, double f)
{
    static const double v[3][4] = {{20, 20, 40, 50}, {5, 5, 15, 20}, {3, 3, 8, 10}};
    const double *t = v[line - 1];
    if (!(f >= 10.0))   /* below 10 Hz, or unknown: the strictest value */
        return t[0];
    if (f < 50.0)
        return t[1] + (t[2] - t[1]) * (f - 10.0) / 40.0;
    if (f < 100.0)
        return t[2] + (t[3] - t[2]) * (f - 50.0) / 50.0;
    return t[3];
}

double pl_beyond(const double *x, const double *ppv, size_t n, double level)
{
    size_t i, last = n;
    for (i = 0; i < n; i++)
        if (ppv[i] >= level)
            last = i;
    if (last == n)
        return 0.0;
    if (last + 1 == n)
        return NAN;
    return x[last] + (level - ppv[last]) * (x[last + 1] - x[last]) /
                         (ppv[last + 1] - ppv[last]);
}

/* The surface PPV curve of a run. */
static int read_surface(const char *dir, size_t r, double **x, double **p, size_t *n,
                        rv_err *e)
{
    char rd[4096], path[4200], line[256];
    FILE *f;
    size_t cap = 0;
    pl_run_dir(dir, r, rd, sizeof rd);
    snprintf(path, sizeof path, "%s/surface.tsv", rd);
    *x = *p = NULL;
    *n = 0;
    if (!(f = fopen(path, "rb")))
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    if (!fgets(line, sizeof line, f) || strncmp(line, "distance_m\tppv_mm_s", 19) != 0) {
        fclose(f);
        return rv_fail(e, RV_EINPUT, "%s: not a surface PPV table", path);
    }
    while (fgets(line, sizeof line, f)) {
        double a, b;
        if (sscanf(line, "%lf\t%lf", &a, &b) != 2)
            break;
        if (*n == cap) {
            double *nx, *np;
            cap = cap ? 2 * cap : 256;
            nx = realloc(*x, cap * sizeof **x);
            if (nx)
                *x = nx;
            np = nx ? realloc(*p, cap * sizeof **p) : NULL;
            if (np)
                *p = np;
            if (!nx || !np) {
                free(*x);
                free(*p);
                *x = *p = NULL;
                fclose(f);
                return rv_fail(e, RV_EIO, "out of memory");
            }
        }
        (*x)[*n] = a;
        (*p)[*n] = b;
        (*n)++;
    }
    fclose(f);
    return RV_OK;
}




/*
 * For each level, the distance beyond which PPV stays below it against the
 * regression's x, one series per value of the first grouping path (points
 * of the other conditions share a series; a level still exceeded at the
 * model's edge is left out and said in the title).
 */
static int plot_beyond(const pl_sweep *s, const pl_criteria *c, const double *beyond,
                       const char *dir, const char *title, rv_err *e)
{
    size_t k, r, series;
    int rc = RV_OK;
    const pl_axis *sx = s->x_axis >= 0 ? &s->axes[s->x_axis] : NULL;
    const pl_axis *sg = s->n_group_by ? &s->axes[s->group_by[0]] : NULL;
    int stiff = sx && rv_dim_equal(sx->dim, RV_DIM_STIFFNESS);
    if (!sx)
        return RV_OK;
    for (k = 0; k < c->n_levels && rc == RV_OK; k++) {
        char base[4200], data[4300], gp[4300], ttl[512];
        FILE *d, *f;
        size_t left_out = 0, shown = 0, n_series = sg ? sg->n : 1;
        double xmin = HUGE_VAL, xmax = -HUGE_VAL;
        snprintf(base, sizeof base, "%s/plots/assessment_%gmm_s", dir, c->levels[k]);
        snprintf(data, sizeof data, "%s.dat", base);
        snprintf(gp, sizeof gp, "%s.gp", base);
        if (!(d = fopen(data, "w")))
            return rv_fail(e, RV_EIO, "%s: cannot write: %s", data, strerror(errno));
        for (series = 0; series < n_series; series++) {
            for (r = 0; r < s->n_runs; r++) {
                double b = beyond[r * c->n_levels + k];
                double x = sx->si[pl_sweep_index(s, r, (size_t)s->x_axis)];
                if (sg && pl_sweep_index(s, r, (size_t)s->group_by[0]) != series)
                    continue;
                x = stiff ? x / 1e6 : x;
                if (x < xmin)
                    xmin = x;
                if (x > xmax)
                    xmax = x;
                if (isnan(b)) {
                    left_out++;
                    continue;
                }
                fprintf(d, "%.17g %.17g\n", x, b);
                shown++;
            }
            fputs("\n\n", d);
        }
        fclose(d);
        if (!(f = fopen(gp, "w")))
            return rv_fail(e, RV_EIO, "%s: cannot write: %s", gp, strerror(errno));
        {
            char t1[256];
            snprintf(t1, sizeof t1, "%s", title);
            pl_plot_text(t1);
            snprintf(ttl, sizeof ttl, "%s: PPV below %g mm/s beyond this distance%s", t1,
                     c->levels[k],
                     left_out ? "\\n(runs still above it at the model's edge not shown)" : "");
        }
        fprintf(f, "set title \"%s\" font \",10\"\nset xlabel \"%s [%s]\"\n"
                "set ylabel \"distance from the track centreline [m]\"\nset key outside right\n"
                "set grid\nset yrange [0:%s]\nset xrange [%.17g:%.17g]\n%s",
                ttl, sx->path, stiff ? "MN/m" : "SI", shown ? "*" : "1",
                xmin - 0.05 * (xmax - xmin + 1.0), xmax + 0.05 * (xmax - xmin + 1.0),
                shown ? "" : "set label 1 \"PPV is above this level at the model's edge "
                             "in every run\" at graph 0.5, graph 0.5 center\n");
        pl_plot_begin(f, base);
        if (!shown)
            fputs("1/0 notitle", f);
        for (series = 0; series < n_series && shown; series++) {
            char name[1024];
            snprintf(name, sizeof name, "%.500s=%.500s", sg ? sg->path : "runs",
                     sg ? sg->label[series] : "");
            pl_plot_text(name);
            fprintf(f, "%s\"%s\" index %zu with points pt 7 ps 1.2 lc %zu title \"%s\"",
                    series ? ", \\\n    " : "", pl_plot_name(data), series, series + 1, name);
        }
        /* With no point at all, an empty frame (ranges set above). */
        fputs("\n}\n", f);
        fclose(f);
        rc = pl_gnuplot(gp, e);
    }
    return rc;
}

int pl_assess_write(const pl_sweep *s, const pl_results *res, const char *dir,
                    const pl_run_status *st, const char *title, rv_err *e)
{
    pl_criteria c;
    rv_out tsv, md;
    char path[4200];
    size_t r, j, k, a;
    int rc;
    double *beyond = NULL;
    if ((rc = pl_criteria_read(s, &c, e)))
        return rc;
    beyond = malloc(s->n_runs * c.n_levels * sizeof *beyond);
    if (!beyond)
        return rv_fail(e, RV_EIO, "out of memory");
    for (r = 0; r < s->n_runs * c.n_levels; r++)
        beyond[r] = NAN;
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        double *x, *p;
        size_t n;
        if (st[r].state == PL_RUN_FAILED)
            continue;
        if ((rc = read_surface(dir, r, &x, &p, &n, e)))
            break;
        for (k = 0; k < c.n_levels; k++)
            beyond[r * c.n_levels + k] = pl_beyond(x, p, n, c.levels[k]);
        free(x);
        free(p);
    }
    snprintf(path, sizeof path, "%s/assessment.tsv", dir);
    if (rc == RV_OK && (rc = rv_out_open(&tsv, path, e)) == RV_OK) {
        snprintf(path, sizeof path, "%s/assessment.md", dir);
        if ((rc = rv_out_open(&md, path, e)) != RV_OK) {
            rv_out_abort(&tsv);
        }
    }
    if (rc != RV_OK) {
        free(beyond);
        return rc;
    }
    for (a = 0; a < s->n_axes; a++)
        fprintf(tsv.f, "%s\t", s->axes[a].path);
    fputs("run", tsv.f);
    for (j = 0; j < res->n_rec; j++)
        fprintf(tsv.f, "\tbs5228_level_%g_mm_s\tdin4150_line1_%g\tdin4150_line2_%g"
                "\tdin4150_line3_%g", res->rec[j], res->rec[j], res->rec[j], res->rec[j]);
    for (k = 0; k < c.n_levels; k++)
        fprintf(tsv.f, "\tbeyond_%g_mm_s_m", c.levels[k]);
    fputc('\n', tsv.f);
    fprintf(md.f, "# Vibration assessment: %s\n\n", title);
    fprintf(md.f, "Human response (BS 5228-2 Table B.1 or `assessment.levels`): the highest "
            "level PPV reaches at each receiver, and the distance from the track "
            "centreline beyond which PPV stays below each level (\"> edge\": still above "
            "it where the model ends). Buildings (DIN 4150-3 Table 1, short term, "
            "foundation): the lines whose guideline value the larger velocity component "
            "exceeds at the dominant frequency (1 commercial, 2 dwellings, 3 sensitive). "
            "Distances can be no larger than the model (ground.width: widen it to assess "
            "farther), and plane strain overstates PPV at distance: see the README.\n\n"
            "| run |");
    for (a = 0; a < s->n_axes; a++)
        fprintf(md.f, " %s |", s->axes[a].path);
    for (j = 0; j < res->n_rec; j++)
        fprintf(md.f, " %g m: PPV, BS level, DIN lines |", res->rec[j]);
    for (k = 0; k < c.n_levels; k++)
        fprintf(md.f, " below %g mm/s beyond |", c.levels[k]);
    fputs("\n|---|", md.f);
    for (a = 0; a < s->n_axes + res->n_rec + c.n_levels; a++)
        fputs("---|", md.f);
    fputc('\n', md.f);
    for (r = 0; r < s->n_runs; r++) {
        int failed = st[r].state == PL_RUN_FAILED;
        for (a = 0; a < s->n_axes; a++) {
            size_t i = pl_sweep_index(s, r, a);
            if (s->axes[a].numeric) {
                char buf[RV_FMT_NUM];
                fputs(rv_fmt_num(s->axes[a].si[i], buf), tsv.f);
            } else {
                fputs(s->axes[a].label[i], tsv.f);
            }
            fputc('\t', tsv.f);
        }
        fprintf(tsv.f, "%zu", r + 1);
        fprintf(md.f, "| %zu |", r + 1);
        for (a = 0; a < s->n_axes; a++)
            fprintf(md.f, " %s |", s->axes[a].label[pl_sweep_index(s, r, a)]);
        for (j = 0; j < res->n_rec; j++) {
            double v = failed ? NAN : res->ppv[r * res->n_rec + j];
            double comp = failed ? NAN : res->ppv_comp[r * res->n_rec + j];
            double f = failed ? NAN : res->f_dom[r * res->n_rec + j];
            double lvl = 0.0;
            int line, ex[3];
            char lines[16] = "";
            for (k = 0; k < c.n_levels; k++)
                if (v >= c.levels[k])
                    lvl = c.levels[k];
            for (line = 1; line <= 3; line++) {
                ex[line - 1] = comp > pl_din4150(line, f);
                if (ex[line - 1] && !failed) {
                    size_t l = strlen(lines);
                    snprintf(lines + l, sizeof lines - l, "%s%d", l ? "," : "", line);
                }
            }
            pl_put_num(tsv.f, failed ? NAN : lvl);
            for (line = 0; line < 3; line++) {
                if (failed)
                    fputs("\tNA", tsv.f);
                else
                    fprintf(tsv.f, "\t%d", ex[line]);
            }
            if (failed)
                fputs(" failed |", md.f);
            else if (lvl > 0)
                fprintf(md.f, " %.3g mm/s, ≥ %g mm/s, %s |", v, lvl, *lines ? lines : "none");
            else
                fprintf(md.f, " %.3g mm/s, below all, %s |", v, *lines ? lines : "none");
        }
        for (k = 0; k < c.n_levels; k++) {
            double b = beyond[r * c.n_levels + k];
            pl_put_num(tsv.f, b);
            if (failed)
                fputs(" — |", md.f);
            else if (isnan(b))
                fputs(" > edge |", md.f);
            else
                fprintf(md.f, " %.3g m |", b);
        }
        fputc('\n', tsv.f);
        fputc('\n', md.f);
    }
    rc = plot_beyond(s, &c, beyond, dir, title, e);
    free(beyond);
    if (rc == RV_OK)
        rc = rv_out_finish(&tsv, e);
    else
        rv_out_abort(&tsv);
    if (rc == RV_OK)
        rc = rv_out_commit(&md, e);
    else
        rv_out_abort(&md);
    if (rc == RV_OK)
        rc = rv_out_commit(&tsv, e);
    return rc;
}
