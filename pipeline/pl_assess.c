#include "pl_assess.h"

#include "pl_stage.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pl_stage.h"
#include "rv_esc.h"
#include "rv_fmt.h"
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
static int read_surface(pl_folder *fo, size_t r, double **x, double **p, size_t *n,
                        rv_err *e)
{
    char path[4200], line[256];
    FILE *f;
    size_t cap = 0;
    int rc;
    pl_folder_run_path(fo, r, "surface.tsv", path, sizeof path);
    *x = *p = NULL;
    *n = 0;
    if ((rc = pl_folder_read_run(fo, r, "surface.tsv", &f, e)))
        return rc;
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
                       pl_batch *b, const char *title, rv_err *e)
{
    size_t k, r, series;
    int rc = RV_OK;
    const pl_axis *sx = s->x_axis >= 0 ? &s->axes[s->x_axis] : NULL;
    const pl_axis *sg = s->n_group_by ? &s->axes[s->group_by[0]] : NULL;
    int stiff = sx && rv_dim_equal(sx->dim, RV_DIM_STIFFNESS);
    if (!sx)
        return RV_OK;
    for (k = 0; k < c->n_levels && rc == RV_OK; k++) {
        char base[128], data[160], line2[256], xl[400], name[600];
        FILE *d = NULL, *f = NULL;
        size_t left_out = 0, shown = 0, n_series = sg ? sg->n : 1;
        double xmin = HUGE_VAL, xmax = -HUGE_VAL;
        char lvl[64];
        pl_num_label(c->levels, c->n_levels, k, lvl, sizeof lvl);
        snprintf(base, sizeof base, "assessment_%smm_s", lvl);
        snprintf(name, sizeof name, "%s.dat", base);
        if ((rc = pl_batch_file(b, name, &d, e)))
            break;
        snprintf(name, sizeof name, "%s.gp", base);
        if ((rc = pl_batch_file(b, name, &f, e))) {
            pl_batch_close(b, &d, e);
            break;
        }
        for (series = 0; series < n_series; series++) {
            for (r = 0; r < s->n_runs; r++) {
                double bv = beyond[r * c->n_levels + k];
                double x = sx->si[pl_sweep_index(s, r, (size_t)s->x_axis)];
                if (sg && pl_sweep_index(s, r, (size_t)s->group_by[0]) != series)
                    continue;
                x = stiff ? x / 1e6 : x;
                if (x < xmin)
                    xmin = x;
                if (x > xmax)
                    xmax = x;
                if (isnan(bv)) {
                    left_out++;
                    continue;
                }
                fprintf(d, "%.17g %.17g\n", x, bv);
                shown++;
            }
            fputs("\n\n", d);
        }
        snprintf(line2, sizeof line2, "PPV below %g mm/s beyond this distance%s",
                 c->levels[k], left_out ? " (runs still above it at the model's edge not "
                                          "shown)" : "");
        pl_gp_title(f, title, line2);
        snprintf(xl, sizeof xl, "%s [%s]", sx->path, stiff ? "MN/m" : "SI");
        pl_gp_set(f, "xlabel", xl);
        pl_gp_set(f, "ylabel", "distance from the track centreline [m]");
        fprintf(f, "set key outside right\nset grid\nset yrange [0:%s]\n"
                "set xrange [%.17g:%.17g]\n", shown ? "*" : "1",
                xmin - 0.05 * (xmax - xmin + 1.0), xmax + 0.05 * (xmax - xmin + 1.0));
        if (!shown)
            fputs("set label 1 'PPV is above this level at the model''s edge in every run' "
                  "at graph 0.5, graph 0.5 center\n", f);
        pl_plot_begin(f, base);
        /* With no point at all, an empty frame (ranges set above). */
        if (!shown)
            fputs("1/0 notitle", f);
        snprintf(data, sizeof data, "%s.dat", base);
        for (series = 0; series < n_series && shown; series++) {
            char style[64];
            snprintf(name, sizeof name, "%.280s=%.280s", sg ? sg->path : "runs",
                     sg ? sg->label[series] : "");
            snprintf(style, sizeof style, "with points pt 7 ps 1.2 lc %zu", series + 1);
            pl_gp_series(f, series == 0, data, series, style, name);
        }
        fputs("\n}\n", f);
        rc = pl_plot_finish(b, base, &d, &f, e);
    }
    return rc;
}

int pl_assess_write(const pl_sweep *s, const pl_results *res, pl_batch *b,
                    const pl_run_status *st, const char *title, rv_err *e)
{
    pl_criteria c;
    FILE *tsv, *md;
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
        if ((rc = read_surface(b->f, r, &x, &p, &n, e)))
            break;
        for (k = 0; k < c.n_levels; k++)
            beyond[r * c.n_levels + k] = pl_beyond(x, p, n, c.levels[k]);
        free(x);
        free(p);
    }
    if (rc == RV_OK && (rc = pl_batch_table(b, "assessment.tsv", &tsv, e)) == RV_OK)
        rc = pl_batch_table(b, "assessment.md", &md, e);
    if (rc != RV_OK) {
        free(beyond);
        return rc;
    }
    for (a = 0; a < s->n_axes; a++)
        fprintf(tsv, "%s\t", s->axes[a].path);
    fputs("run", tsv);
    for (j = 0; j < res->n_rec; j++)
        fprintf(tsv, "\tbs5228_level_%g_mm_s\tdin4150_line1_%g\tdin4150_line2_%g"
                "\tdin4150_line3_%g", res->rec[j], res->rec[j], res->rec[j], res->rec[j]);
    for (k = 0; k < c.n_levels; k++)
        fprintf(tsv, "\tbeyond_%g_mm_s_m", c.levels[k]);
    fputc('\n', tsv);
    fputs("# Vibration assessment: ", md);
    rv_esc_markdown(md, title);
    fputs("\n\nHuman response, by the levels of BS 5228-2 Table B.1 (a code for "
            "construction vibration, used here for its perception levels) or "
            "`assessment.levels`: the highest level PPV reaches at each receiver, and the "
            "distance from the track centreline beyond which PPV stays below each level "
            "(\"> edge\": still above it where the model ends). Buildings, a free-field "
            "screening against DIN 4150-3 Table 1 (short term): the lines whose guideline "
            "value the larger velocity component of the ground surface exceeds at the "
            "dominant frequency (1 commercial, 2 dwellings, 3 sensitive). DIN 4150-3 "
            "applies its values to a building's foundation, which these free-field "
            "values are not: coupling to a foundation usually lowers them. "
            "Distances can be no larger than the model (ground.width: widen it to assess "
            "farther).", md);
    {
        /* What each stage's absolute levels mean, once per stage present. */
        const pl_stage *seen[8];
        size_t n_seen = 0, i, q;
        for (i = 0; i < res->n_runs; i++) {
            if (!res->stage || !res->stage[i])
                continue;
            for (q = 0; q < n_seen && seen[q] != res->stage[i]; q++)
                ;
            if (q == n_seen && n_seen < 8) {
                seen[n_seen++] = res->stage[i];
                fprintf(md, " %s", res->stage[i]->caveat);
            }
        }
    }
    fputs("\n\n| run |", md);
    for (a = 0; a < s->n_axes; a++) {
        fputc(' ', md);
        rv_esc_markdown(md, s->axes[a].path);
        fputs(" |", md);
    }
    for (j = 0; j < res->n_rec; j++)
        fprintf(md, " %g m: PPV, BS level, DIN lines |", res->rec[j]);
    for (k = 0; k < c.n_levels; k++)
        fprintf(md, " below %g mm/s beyond |", c.levels[k]);
    fputs("\n|---|", md);
    for (a = 0; a < s->n_axes + res->n_rec + c.n_levels; a++)
        fputs("---|", md);
    fputc('\n', md);
    for (r = 0; r < s->n_runs; r++) {
        int failed = st[r].state == PL_RUN_FAILED;
        for (a = 0; a < s->n_axes; a++) {
            size_t i = pl_sweep_index(s, r, a);
            if (s->axes[a].numeric) {
                char buf[RV_FMT_NUM];
                fputs(rv_fmt_num(s->axes[a].si[i], buf), tsv);
            } else {
                fputs(s->axes[a].label[i], tsv);
            }
            fputc('\t', tsv);
        }
        fprintf(tsv, "%zu", r + 1);
        fprintf(md, "| %zu |", r + 1);
        for (a = 0; a < s->n_axes; a++) {
            fputc(' ', md);
            rv_esc_markdown(md, s->axes[a].label[pl_sweep_index(s, r, a)]);
            fputs(" |", md);
        }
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
            pl_put_num(tsv, failed ? NAN : lvl);
            for (line = 0; line < 3; line++) {
                if (failed)
                    fputs("\tNA", tsv);
                else
                    fprintf(tsv, "\t%d", ex[line]);
            }
            if (failed)
                fputs(" failed |", md);
            else if (lvl > 0)
                fprintf(md, " %.3g mm/s, ≥ %g mm/s, %s |", v, lvl, *lines ? lines : "none");
            else
                fprintf(md, " %.3g mm/s, below all, %s |", v, *lines ? lines : "none");
        }
        for (k = 0; k < c.n_levels; k++) {
            double dist = beyond[r * c.n_levels + k];
            pl_put_num(tsv, dist);
            if (failed)
                fputs(" — |", md);
            else if (isnan(dist))
                fputs(" > edge |", md);
            else
                fprintf(md, " %.3g m |", dist);
        }
        fputc('\n', tsv);
        fputc('\n', md);
    }
    rc = plot_beyond(s, &c, beyond, b, title, e);
    free(beyond);
    return rc;
}
