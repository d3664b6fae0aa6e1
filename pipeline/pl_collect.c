/* posix_spawn_file_actions_addchdir_np */
#define _GNU_SOURCE
#include "pl_collect.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pl_assess.h"
#include "pl_fit.h"
#include "pl_table.h"
#include "rv_fmt.h"
#include "rv_out.h"
#include "rv_record.h"
#include "rv_units.h"

extern char **environ;

void pl_results_free(pl_results *r)
{
    if (!r)
        return;
    free(r->rec);
    free(r->peak_force);
    free(r->peak_disp);
    free(r->ppv);
    free(r->ppv_comp);
    free(r->f_dom);
    memset(r, 0, sizeof *r);
}

/* Read a PPV table: distances, vector PPV, larger component (mm/s) and
   dominant frequency. */
static int read_ppv(const char *path, double **dist, double **ppv, double **comp,
                    double **fd, size_t *n, rv_err *e)
{
    FILE *f = fopen(path, "rb");
    char line[1024];
    size_t cap = 0;
    int header = 0;
    *dist = *ppv = *comp = *fd = NULL;
    *n = 0;
    if (!f)
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    while (fgets(line, sizeof line, f)) {
        double d, p, pz, px, fdom;
        if (line[0] == '#')
            continue;
        if (!header) {
            header = strncmp(line, "distance_m\tppv_mm_s", 19) == 0;
            if (!header)
                break;
            continue;
        }
        if (sscanf(line, "%lf\t%lf\t%lf\t%lf\t%lf", &d, &p, &pz, &px, &fdom) != 5)
            break;
        if (*n == cap) {
            double **arr[4] = {dist, ppv, comp, fd};
            int q;
            cap = cap ? 2 * cap : 16;
            for (q = 0; q < 4; q++) {
                double *grown = realloc(*arr[q], cap * sizeof **arr[q]);
                if (!grown) {
                    for (q = 0; q < 4; q++) {
                        free(*arr[q]);
                        *arr[q] = NULL;
                    }
                    fclose(f);
                    return rv_fail(e, RV_EIO, "out of memory");
                }
                *arr[q] = grown;
            }
        }
        (*dist)[*n] = d;
        (*ppv)[*n] = p;
        (*comp)[*n] = pz > px ? pz : px;
        (*fd)[*n] = fdom;
        (*n)++;
    }
    fclose(f);
    if (!header || *n == 0) {
        free(*dist);
        free(*ppv);
        free(*comp);
        free(*fd);
        *dist = *ppv = *comp = *fd = NULL;
        return rv_fail(e, RV_EINPUT, "%s: not a PPV table", path);
    }
    return RV_OK;
}

int pl_collect(const pl_sweep *s, const char *dir, const pl_run_status *st,
               pl_results *res, rv_err *e)
{
    size_t r, j;
    int rc = RV_OK;
    memset(res, 0, sizeof *res);
    res->n_runs = s->n_runs;
    res->peak_force = malloc(s->n_runs * sizeof *res->peak_force);
    res->peak_disp = malloc(s->n_runs * sizeof *res->peak_disp);
    if (!res->peak_force || !res->peak_disp)
        return rv_fail(e, RV_EIO, "out of memory");
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        char rd[4096], path[4200];
        double *dist, *ppv, *comp, *fd;
        size_t n;
        rv_load l;
        FILE *f;
        res->peak_force[r] = res->peak_disp[r] = NAN;
        if (st[r].state == PL_RUN_FAILED)
            continue;
        pl_run_dir(dir, r, rd, sizeof rd);
        snprintf(path, sizeof path, "%s/load.tsv", rd);
        if (!(f = fopen(path, "rb")))
            return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
        rc = rv_load_read(f, path, &l, e);
        fclose(f);
        if (rc)
            break;
        res->peak_force[r] = l.h.peak_force_N;
        res->peak_disp[r] = l.h.peak_sleeper_displacement_m;
        rv_load_free(&l);
        snprintf(path, sizeof path, "%s/ppv.tsv", rd);
        if ((rc = read_ppv(path, &dist, &ppv, &comp, &fd, &n, e)))
            break;
        if (!res->rec) {
            res->n_rec = n;
            res->rec = dist;
            res->ppv = malloc(s->n_runs * n * sizeof *res->ppv);
            res->ppv_comp = malloc(s->n_runs * n * sizeof *res->ppv_comp);
            res->f_dom = malloc(s->n_runs * n * sizeof *res->f_dom);
            if (!res->ppv || !res->ppv_comp || !res->f_dom) {
                free(ppv);
                free(comp);
                free(fd);
                return rv_fail(e, RV_EIO, "out of memory");
            }
            for (j = 0; j < s->n_runs * n; j++)
                res->ppv[j] = res->ppv_comp[j] = res->f_dom[j] = NAN;
        } else {
            int same = n == res->n_rec;
            for (j = 0; same && j < n; j++)
                same = dist[j] == res->rec[j];
            free(dist);
            if (!same) {
                free(ppv);
                free(comp);
                free(fd);
                return rv_fail(e, RV_EINPUT, "run %zu has other receivers than run 1: "
                               "sweeping ground.receivers is not supported", r + 1);
            }
        }
        for (j = 0; j < n; j++) {
            res->ppv[r * res->n_rec + j] = ppv[j];
            res->ppv_comp[r * res->n_rec + j] = comp[j];
            res->f_dom[r * res->n_rec + j] = fd[j];
        }
        free(ppv);
        free(comp);
        free(fd);
    }
    return rc;
}

static void put_num(FILE *f, double v)
{
    char buf[RV_FMT_NUM];
    fputs(isnan(v) ? "NA" : rv_fmt_num(v, buf), f);
}

static int write_runs(const pl_sweep *s, const pl_results *res, FILE *f)
{
    size_t a, r, j;
    for (a = 0; a < s->n_axes; a++)
        fprintf(f, "%s\t", s->axes[a].path);
    fputs("peak_force_N\tpeak_sleeper_displacement_m", f);
    for (j = 0; j < res->n_rec; j++)
        fprintf(f, "\tppv_%g_mm_s", res->rec[j]);
    fputc('\n', f);
    for (r = 0; r < s->n_runs; r++) {
        for (a = 0; a < s->n_axes; a++) {
            size_t i = pl_sweep_index(s, r, a);
            if (s->axes[a].numeric)
                put_num(f, s->axes[a].si[i]);
            else
                fputs(s->axes[a].label[i], f);
            fputc('\t', f);
        }
        put_num(f, res->peak_force[r]);
        fputc('\t', f);
        put_num(f, res->peak_disp[r]);
        for (j = 0; j < res->n_rec; j++) {
            fputc('\t', f);
            put_num(f, res->ppv ? res->ppv[r * res->n_rec + j] : NAN);
        }
        fputc('\n', f);
    }
    return RV_OK;
}

/* The regression's x of a run: stiffness in MN/m, else SI. */
static double x_of(const pl_sweep *s, size_t r)
{
    const pl_axis *ax = &s->axes[s->x_axis];
    double v = ax->si[pl_sweep_index(s, r, (size_t)s->x_axis)];
    return rv_dim_equal(ax->dim, RV_DIM_STIFFNESS) ? v / 1e6 : v;
}

static const char *x_unit(const pl_sweep *s)
{
    return rv_dim_equal(s->axes[s->x_axis].dim, RV_DIM_STIFFNESS) ? "MN/m" : "SI";
}

/* Group of run r among the group_by axes: a number in mixed radix. */
static size_t group_of(const pl_sweep *s, size_t r)
{
    size_t g = 0, k;
    for (k = 0; k < s->n_group_by; k++)
        g = g * s->axes[s->group_by[k]].n + pl_sweep_index(s, r, (size_t)s->group_by[k]);
    return g;
}

static size_t n_groups(const pl_sweep *s)
{
    size_t n = 1, k;
    for (k = 0; k < s->n_group_by; k++)
        n *= s->axes[s->group_by[k]].n;
    return n;
}

/* "path=label;..." of group g (full paths: unambiguous) or short form. */
static void group_name(const pl_sweep *s, size_t g, int full, char *buf, size_t size)
{
    size_t k, used = 0, idx[PL_MAX_PATHS];
    for (k = s->n_group_by; k-- > 0;) {
        idx[k] = g % s->axes[s->group_by[k]].n;
        g /= s->axes[s->group_by[k]].n;
    }
    buf[0] = '\0';
    for (k = 0; k < s->n_group_by && used < size; k++) {
        const pl_axis *ax = &s->axes[s->group_by[k]];
        const char *name = ax->path;
        if (!full) {
            /* The last two components read well: unsupported.count, speed. */
            const char *p = ax->path + strlen(ax->path);
            int dots = 0;
            while (p > ax->path && !(p[-1] == '.' && ++dots == 2))
                p--;
            name = p;
        }
        used += (size_t)snprintf(buf + used, size - used, "%s%s=%s", used ? (full ? ";" : ", ") : "",
                                 name, ax->label[idx[k]]);
    }
}

/* " + 1.23" or " − 1.23": a term with its sign, for readable equations. */
static const char *term(double v, char *buf, size_t size)
{
    snprintf(buf, size, " %s %.4g", v < 0 ? "−" : "+", fabs(v));
    return buf;
}

static void equation(const pl_fit *f, const char *xu, char *buf, size_t size)
{
    const double *p = f->par;
    char t1[64], t2[64];
    switch (f->model) {
    case PL_LINEAR:
        snprintf(buf, size, "PPV = %.4g%s·k", p[0], term(p[1], t1, sizeof t1));
        break;
    case PL_QUADRATIC:
        snprintf(buf, size, "PPV = %.4g%s·k%s·k²", p[0], term(p[1], t1, sizeof t1),
                 term(p[2], t2, sizeof t2));
        break;
    case PL_POWER:
        snprintf(buf, size, "PPV = %.4g·k^%.4g", p[0], p[1]);
        break;
    case PL_EXPONENTIAL:
        snprintf(buf, size, "PPV = %.4g·e^(%.4g·k)", p[0], p[1]);
        break;
    default:
        snprintf(buf, size, "PPV = %.4g%s·ln k", p[0], term(p[1], t1, sizeof t1));
        break;
    }
    (void)xu;
}

static void cell(FILE *f, double v, const char *fmt)
{
    if (isnan(v))
        fputs(" — |", f);
    else {
        fputc(' ', f);
        fprintf(f, fmt, v);
        fputs(" |", f);
    }
}

/* Fit every group and receiver; fits[g·n_rec + j][model]. */
static int fit_groups(const pl_sweep *s, const pl_results *res, pl_fit (*fits)[PL_N_MODELS],
                      int *fitted, rv_err *e)
{
    size_t ng = n_groups(s), g, j, r;
    double *x = malloc(s->n_runs * sizeof *x), *y = malloc(s->n_runs * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (g = 0; g < ng; g++)
        for (j = 0; j < res->n_rec; j++) {
            size_t n = 0;
            rv_err fe;
            for (r = 0; r < s->n_runs; r++)
                if (group_of(s, r) == g && !isnan(res->ppv[r * res->n_rec + j])) {
                    x[n] = x_of(s, r);
                    y[n] = res->ppv[r * res->n_rec + j];
                    n++;
                }
            rv_err_clear(&fe);
            fitted[g * res->n_rec + j] =
                n > 0 && pl_fit_all(x, y, n, fits[g * res->n_rec + j], &fe) == RV_OK;
        }
    free(x);
    free(y);
    return RV_OK;
}

static int write_regression(const pl_sweep *s, const pl_results *res,
                            pl_fit (*fits)[PL_N_MODELS], const int *fitted, FILE *tsv,
                            FILE *md, const char *title)
{
    size_t ng = n_groups(s), g, j;
    int m;
    const char *xu = x_unit(s);
    pl_table_header(tsv);
    fprintf(md, "# PPV regressions: %s\n\n", title);
    fprintf(md, "PPV in mm/s as a function of k = %s in %s, per receiver and "
            "condition. Best model: highest adjusted R² (models with no residual "
            "degree of freedom are not ranked). Each equation holds for k within "
            "its range.\n", s->axes[s->x_axis].path, xu);
    for (g = 0; g < ng; g++) {
        char gname[1024], sname[1024];
        group_name(s, g, 1, gname, sizeof gname);
        group_name(s, g, 0, sname, sizeof sname);
        for (j = 0; j < res->n_rec; j++) {
            char grp[1200];
            const pl_fit *f = fits[g * res->n_rec + j];
            snprintf(grp, sizeof grp, "%s%sdistance_m=%g", gname, *gname ? ";" : "",
                     res->rec[j]);
            {
                /* A combination no run has (values only rows use) is not
                   a condition. */
                size_t r, any = 0;
                for (r = 0; r < s->n_runs && !any; r++)
                    any = group_of(s, r) == g;
                if (!any)
                    continue;
            }
            fprintf(md, "\n## %s%s%g m\n\n", sname, *sname ? ", " : "", res->rec[j]);
            if (!fitted[g * res->n_rec + j]) {
                fprintf(md, "No model could be fitted (too few successful runs).\n");
                continue;
            }
            fprintf(md, "| model | equation | R² | adj. R² | RMSE [mm/s] | n | k range [%s] | best |\n",
                    xu);
            fprintf(md, "|---|---|---|---|---|---|---|---|\n");
            pl_table_rows(tsv, grp, f);
            for (m = 0; m < PL_N_MODELS; m++) {
                char eq[256];
                if (!f[m].ok) {
                    fprintf(md, "| %s | — (%s) | | | | | | |\n", pl_model_name(m), f[m].why);
                    continue;
                }
                equation(&f[m], xu, eq, sizeof eq);
                fprintf(md, "| %s | %s |", pl_model_name(m), eq);
                cell(md, f[m].r2, "%.4f");
                cell(md, f[m].adj_r2, "%.4f");
                cell(md, f[m].rmse, "%.3g");
                fprintf(md, " %zu | %g–%g | %s |\n", f[m].n, f[m].x_min, f[m].x_max,
                        f[m].best ? "**best**" : "");
            }
        }
    }
    return RV_OK;
}

/*
 * Run gnuplot on a script in the plots folder, from that folder: the
 * scripts name their files relative to it, so no output path (with quotes
 * or backslashes) is ever written into gnuplot's strings.  Its messages go
 * to plots/gnuplot.log.
 */
int pl_gnuplot(const char *script, rv_err *e)
{
    char dir[4200], log[4300];
    const char *slash = strrchr(script, '/');
    char *argv[] = {(char *)"gnuplot", (char *)(slash ? slash + 1 : script), NULL};
    pid_t pid;
    int status, rc;
    posix_spawn_file_actions_t fa;
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - script) : 1,
             slash ? script : ".");
    snprintf(log, sizeof log, "%s/gnuplot.log", dir);
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addchdir_np(&fa, dir);
    rc = posix_spawnp(&pid, "gnuplot", &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return rv_fail(e, RV_EIO, "cannot start gnuplot: %s (install gnuplot-nox)",
                       strerror(rc));
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return rv_fail(e, RV_EIO, "gnuplot failed on %s (see %s)", script, log);
    return RV_OK;
}

const char *pl_plot_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

void pl_plot_begin(FILE *f, const char *base)
{
    const char *b = pl_plot_name(base);
    fprintf(f, "do for [term in \"pngcairo svg\"] {\n"
            "  if (term eq \"svg\") { set terminal svg size 900,560 font \"sans,11\"; "
            "set output \"%s.svg\" } "
            "else { set terminal pngcairo size 900,560; set output \"%s.png\" }\n  plot ",
            b, b);
}

void pl_put_num(FILE *f, double v)
{
    char buf[RV_FMT_NUM];
    fputc('\t', f);
    fputs(isnan(v) ? "NA" : rv_fmt_num(v, buf), f);
}

void pl_plot_text(char *s)
{
    for (; *s; s++)
        if (*s == '"' || *s == '\\')
            *s = '\'';
}

/* A label usable in a file name: letters, digits, '.', '-'; others '_'. */
static void file_label(const char *in, char *out, size_t size)
{
    size_t n = 0;
    for (; *in && n + 1 < size; in++)
        out[n++] = ((*in >= 'a' && *in <= 'z') || (*in >= 'A' && *in <= 'Z') ||
                    (*in >= '0' && *in <= '9') || *in == '.' || *in == '-')
                       ? *in
                       : '_';
    out[n] = '\0';
}

/* The best model's curve as a gnuplot expression. */
static void curve(const pl_fit *fit, char *expr, size_t size)
{
    const double *p = fit->par;
    switch (fit->model) {
    case PL_LINEAR:
        snprintf(expr, size, "%.17g + %.17g*x", p[0], p[1]);
        break;
    case PL_QUADRATIC:
        snprintf(expr, size, "%.17g + %.17g*x + %.17g*x**2", p[0], p[1], p[2]);
        break;
    case PL_POWER:
        snprintf(expr, size, "%.17g*x**%.17g", p[0], p[1]);
        break;
    case PL_EXPONENTIAL:
        snprintf(expr, size, "%.17g*exp(%.17g*x)", p[0], p[1]);
        break;
    default:
        snprintf(expr, size, "%.17g + %.17g*log(x)", p[0], p[1]);
    }
}

/*
 * PPV against the regression's x, one plot per receiver and per combination
 * of the grouping paths after the first (a "panel"), one series per value
 * of the first grouping path (the seed's Figure 16: 0/1/2 unsupported
 * sleepers), each with its best-fitting curve.
 */
static int plot_ppv_vs_k(const pl_sweep *s, const pl_results *res,
                         pl_fit (*fits)[PL_N_MODELS], const int *fitted,
                         const char *pdir, const char *title, rv_err *e)
{
    size_t ng = n_groups(s), j, r, panel, series;
    size_t n_series = s->n_group_by ? s->axes[s->group_by[0]].n : 1;
    size_t n_panels = ng / n_series;
    int rc = RV_OK;
    for (j = 0; j < res->n_rec && rc == RV_OK; j++) {
        for (panel = 0; panel < n_panels && rc == RV_OK; panel++) {
            char base[4200], data[4300], gp[4300], ttl[1536], pname[1024], flab[1024];
            FILE *d, *f;
            /* The panel's name: the group name without the series path. */
            pname[0] = '\0';
            if (n_panels > 1) {
                char full[1024], *comma;
                group_name(s, panel, 0, full, sizeof full);  /* series 0 */
                comma = strstr(full, ", ");
                snprintf(pname, sizeof pname, "%s", comma ? comma + 2 : full);
            }
            file_label(pname, flab, sizeof flab);
            snprintf(base, sizeof base, "%s/ppv_vs_k_%gm%s%s", pdir, res->rec[j],
                     *flab ? "_" : "", flab);
            snprintf(data, sizeof data, "%s.dat", base);
            snprintf(gp, sizeof gp, "%s.gp", base);
            if (!(d = fopen(data, "w")))
                return rv_fail(e, RV_EIO, "%s: cannot write: %s", data, strerror(errno));
            for (series = 0; series < n_series; series++) {
                size_t g = series * n_panels + panel;
                for (r = 0; r < s->n_runs; r++)
                    if (group_of(s, r) == g)
                        fprintf(d, "%.17g %.17g\n", x_of(s, r), res->ppv[r * res->n_rec + j]);
                fputs("\n\n", d);
            }
            fclose(d);
            if (!(f = fopen(gp, "w")))
                return rv_fail(e, RV_EIO, "%s: cannot write: %s", gp, strerror(errno));
            snprintf(ttl, sizeof ttl, "%s: PPV at %g m%s%s", title, res->rec[j],
                     *pname ? ", " : "", pname);
            pl_plot_text(ttl);
            fprintf(f, "set title \"%s\" font \",10\"\nset xlabel \"support stiffness k [%s]\"\n"
                    "set ylabel \"PPV [mm/s]\"\nset key outside right\nset grid\n",
                    ttl, x_unit(s));
            pl_plot_begin(f, base);
            for (series = 0; series < n_series; series++) {
                size_t g = series * n_panels + panel;
                const pl_fit *fit = fits[g * res->n_rec + j];
                char name[1024];
                int m;
                if (s->n_group_by) {
                    const pl_axis *ax = &s->axes[s->group_by[0]];
                    const char *p = ax->path + strlen(ax->path);
                    int dots = 0;
                    while (p > ax->path && !(p[-1] == '.' && ++dots == 2))
                        p--;
                    snprintf(name, sizeof name, "%s=%s", p, ax->label[series]);
                } else {
                    snprintf(name, sizeof name, "runs");
                }
                pl_plot_text(name);
                fprintf(f, "%s\"%s\" index %zu with points pt 7 ps 1.2 lc %zu title \"%s\"",
                        series ? ", \\\n    " : "", pl_plot_name(data), series, series + 1, name);
                for (m = 0; m < PL_N_MODELS && fitted[g * res->n_rec + j]; m++) {
                    char expr[512];
                    if (!fit[m].best)
                        continue;
                    curve(&fit[m], expr, sizeof expr);
                    fprintf(f, ", \\\n    [%.17g:%.17g] %s with lines lw 2 lc %zu title "
                            "\"  %s fit\"", fit[m].x_min, fit[m].x_max, expr, series + 1,
                            pl_model_name(m));
                }
            }
            fputs("\n}\n", f);
            fclose(f);
            rc = pl_gnuplot(gp, e);
        }
    }
    return rc;
}

/* PPV against distance, one line per run (planners' attenuation view). */
static int plot_ppv_vs_distance(const pl_sweep *s, const pl_results *res,
                                const char *pdir, const char *title, rv_err *e)
{
    char data[4200], gp[4200], ttl[512];
    FILE *d, *f;
    size_t r, j;
    snprintf(data, sizeof data, "%s/ppv_vs_distance.dat", pdir);
    snprintf(gp, sizeof gp, "%s/ppv_vs_distance.gp", pdir);
    if (!(d = fopen(data, "w")))
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", data, strerror(errno));
    for (r = 0; r < s->n_runs; r++) {
        for (j = 0; j < res->n_rec; j++)
            fprintf(d, "%.17g %.17g\n", res->rec[j], res->ppv[r * res->n_rec + j]);
        fputs("\n\n", d);
    }
    fclose(d);
    if (!(f = fopen(gp, "w")))
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", gp, strerror(errno));
    snprintf(ttl, sizeof ttl, "%s: PPV with distance (%zu runs)", title, s->n_runs);
    pl_plot_text(ttl);
    fprintf(f, "set title \"%s\" font \",10\"\nset xlabel \"distance from the track centreline [m]\"\n"
            "set ylabel \"PPV [mm/s]\"\nset logscale y\nset grid\nunset key\n", ttl);
    pl_plot_begin(f, "ppv_vs_distance");
    fprintf(f, "for [i=0:%zu] \"%s\" index i with linespoints pt 7 ps 0.6\n}\n",
            s->n_runs - 1, pl_plot_name(data));
    fclose(f);
    return pl_gnuplot(gp, e);
}

static const char *short_path(const char *path);

/*
 * Peak adjacent support force or sleeper displacement against stiffness:
 * panels and series as for PPV (a plot per combination of the grouping
 * paths after the first, a series per value of the first).
 */
static int plot_force(const pl_sweep *s, const pl_results *res, const char *pdir,
                      const char *title, rv_err *e)
{
    static const struct {
        const char *name, *what, *ylabel;
    } q[2] = {{"force_vs_k", "peak support force of the sleeper next to the voids",
               "peak support force per rail seat [kN]"},
              {"displacement_vs_k", "peak displacement of the unsupported sleepers",
               "peak sleeper displacement [mm]"}};
    size_t ng = n_groups(s), r, panel, series;
    size_t n_series = s->n_group_by ? s->axes[s->group_by[0]].n : 1;
    size_t n_panels = ng / n_series;
    int k, rc = RV_OK;
    (void)res;
    for (k = 0; k < 2 && rc == RV_OK; k++) {
        for (panel = 0; panel < n_panels && rc == RV_OK; panel++) {
            char base[4200], data[4300], gp[4300], ttl[1536], pname[1024], flab[1024];
            char t1[256], t2[1100];
            FILE *d, *f;
            pname[0] = '\0';
            if (n_panels > 1) {
                char full[1024], *comma;
                group_name(s, panel, 0, full, sizeof full);
                comma = strstr(full, ", ");
                snprintf(pname, sizeof pname, "%s", comma ? comma + 2 : full);
            }
            file_label(pname, flab, sizeof flab);
            snprintf(base, sizeof base, "%s/%s%s%s", pdir, q[k].name, *flab ? "_" : "", flab);
            snprintf(data, sizeof data, "%s.dat", base);
            snprintf(gp, sizeof gp, "%s.gp", base);
            if (!(d = fopen(data, "w")))
                return rv_fail(e, RV_EIO, "%s: cannot write: %s", data, strerror(errno));
            for (series = 0; series < n_series; series++) {
                size_t g = series * n_panels + panel;
                for (r = 0; r < s->n_runs; r++)
                    if (group_of(s, r) == g)
                        fprintf(d, "%.17g %.17g\n", x_of(s, r),
                                k == 0 ? res->peak_force[r] / 1e3 : res->peak_disp[r] * 1e3);
                fputs("\n\n", d);
            }
            fclose(d);
            if (!(f = fopen(gp, "w")))
                return rv_fail(e, RV_EIO, "%s: cannot write: %s", gp, strerror(errno));
            snprintf(t1, sizeof t1, "%s", title);
            snprintf(t2, sizeof t2, "%s%s%s", q[k].what, *pname ? ", " : "", pname);
            pl_plot_text(t1);
            pl_plot_text(t2);
            snprintf(ttl, sizeof ttl, "%s\\n%s", t1, t2);
            fprintf(f, "set title \"%s\" font \",10\"\nset xlabel \"support stiffness k [%s]\"\n"
                    "set ylabel \"%s\"\nset key outside right\nset grid\n",
                    ttl, x_unit(s), q[k].ylabel);
            pl_plot_begin(f, base);
            for (series = 0; series < n_series; series++) {
                char name[1024];
                if (s->n_group_by) {
                    const pl_axis *ax = &s->axes[s->group_by[0]];
                    snprintf(name, sizeof name, "%s=%s", short_path(ax->path), ax->label[series]);
                } else {
                    snprintf(name, sizeof name, "runs");
                }
                pl_plot_text(name);
                fprintf(f, "%s\"%s\" index %zu with linespoints pt 7 lc %zu title \"%s\"",
                        series ? ", \\\n    " : "", pl_plot_name(data), series, series + 1, name);
            }
            fputs("\n}\n", f);
            fclose(f);
            rc = pl_gnuplot(gp, e);
        }
    }
    return rc;
}

/* y of run r for the "versus a swept path" plots. */
typedef double (*y_of_run)(const pl_results *res, size_t r);
static double y_force(const pl_results *res, size_t r) { return res->peak_force[r] / 1e3; }
static double y_disp(const pl_results *res, size_t r) { return res->peak_disp[r] * 1e3; }
static double y_ppv0(const pl_results *res, size_t r) { return res->ppv[r * res->n_rec]; }

/* A short name of a path: its last two components. */
static const char *short_path(const char *path)
{
    const char *p = path + strlen(path);
    int dots = 0;
    while (p > path && !(p[-1] == '.' && ++dots == 2))
        p--;
    return p;
}

/*
 * A quantity against swept path A: one plot per value of the regression's
 * x (a panel), one line per combination of the other swept paths.
 */
static int plot_vs_axis(const pl_sweep *s, const pl_results *res, size_t A, y_of_run y,
                        const char *qname, const char *ylabel, const char *pdir,
                        const char *title, rv_err *e)
{
    const pl_axis *ax = &s->axes[A];
    size_t np = (s->x_axis >= 0 && (size_t)s->x_axis != A) ? s->axes[s->x_axis].n : 1;
    size_t panel, r, a;
    int rc = RV_OK;
    for (panel = 0; panel < np && rc == RV_OK; panel++) {
        char base[4200], data[4300], gp[4300], ttl[1024], lab[256], flab[256];
        FILE *d, *f;
        size_t n_lines = 0, line, *key = malloc(s->n_runs * sizeof *key);
        size_t *first = malloc(s->n_runs * sizeof *first);
        if (!key || !first) {
            free(key);
            free(first);
            return rv_fail(e, RV_EIO, "out of memory");
        }
        lab[0] = '\0';
        if (np > 1)
            snprintf(lab, sizeof lab, "%s=%s", short_path(s->axes[s->x_axis].path),
                     s->axes[s->x_axis].label[panel]);
        file_label(lab, flab, sizeof flab);
        snprintf(base, sizeof base, "%s/%s_vs_%s%s%s", pdir, qname, short_path(ax->path),
                 *flab ? "_" : "", flab);
        /* A line is a combination of the paths other than A and the panel's. */
        for (r = 0; r < s->n_runs; r++) {
            size_t k = 0, l;
            if (np > 1 && pl_sweep_index(s, r, (size_t)s->x_axis) != panel) {
                key[r] = (size_t)-1;
                continue;
            }
            for (a = 0; a < s->n_axes; a++)
                if (a != A && (np == 1 || a != (size_t)s->x_axis))
                    k = k * s->axes[a].n + pl_sweep_index(s, r, a);
            for (l = 0; l < n_lines && key[first[l]] != k; l++)
                ;
            if (l == n_lines)
                first[n_lines++] = r;
            key[r] = k;
        }
        snprintf(data, sizeof data, "%s.dat", base);
        snprintf(gp, sizeof gp, "%s.gp", base);
        if (!(d = fopen(data, "w"))) {
            free(key);
            free(first);
            return rv_fail(e, RV_EIO, "%s: cannot write: %s", data, strerror(errno));
        }
        for (line = 0; line < n_lines; line++) {
            for (r = 0; r < s->n_runs; r++)
                if (key[r] == key[first[line]])
                    fprintf(d, "%.17g %.17g\n", ax->si[pl_sweep_index(s, r, A)], y(res, r));
            fputs("\n\n", d);
        }
        fclose(d);
        if (!(f = fopen(gp, "w"))) {
            free(key);
            free(first);
            return rv_fail(e, RV_EIO, "%s: cannot write: %s", gp, strerror(errno));
        }
        {
            char t1[256], t2[512];
            snprintf(t1, sizeof t1, "%s", title);
            snprintf(t2, sizeof t2, "%s%s%s", ylabel, *lab ? ", " : "", lab);
            pl_plot_text(t1);
            pl_plot_text(t2);
            snprintf(ttl, sizeof ttl, "%s\\n%s", t1, t2);
        }
        {
            int kmh = rv_dim_equal(ax->dim, RV_DIM_SPEED), mm = rv_dim_equal(ax->dim, RV_DIM_LENGTH);
            fprintf(f, "set title \"%s\" font \",10\"\nset xlabel \"%s [%s]\"\nset ylabel \"%s\"\n"
                    "set key outside right\nset grid\nset xtics (", ttl, ax->path,
                    kmh ? "km/h" : mm ? "mm" : "SI", ylabel);
            for (a = 0; a < ax->n; a++)
                fprintf(f, "%s\"%s\" %.17g", a ? ", " : "", ax->label[a], ax->si[a]);
            fputs(")\n", f);
            pl_plot_begin(f, base);
        }
        for (line = 0; line < n_lines; line++) {
            char name[1024];
            size_t used = 0;
            name[0] = '\0';
            for (a = 0; a < s->n_axes && used < sizeof name; a++)
                if (a != A && (np == 1 || a != (size_t)s->x_axis))
                    used += (size_t)snprintf(name + used, sizeof name - used, "%s%s=%s",
                                             used ? ", " : "", short_path(s->axes[a].path),
                                             s->axes[a].label[pl_sweep_index(s, first[line], a)]);
            pl_plot_text(name);
            fprintf(f, "%s\"%s\" index %zu with linespoints pt 7 lc %zu title \"%s\"",
                    line ? ", \\\n    " : "", pl_plot_name(data), line, line + 1, *name ? name : "runs");
        }
        fputs("\n}\n", f);
        fclose(f);
        free(key);
        free(first);
        rc = pl_gnuplot(gp, e);
    }
    return rc;
}

/* Velocity histories at the receivers of run r (from its velocity.tsv). */
static int plot_history(const pl_sweep *s, const pl_results *res, const char *dir,
                        size_t r, const char *pdir, const char *title, rv_err *e)
{
    char rd[4096], vel[4200], gp[4300], base[4200], ttl[1024], vals[512];
    FILE *f;
    size_t j, a, used = 0;
    pl_run_dir(dir, r, rd, sizeof rd);
    snprintf(vel, sizeof vel, "%s/velocity.tsv", rd);
    snprintf(base, sizeof base, "%s/velocity_run%04zu", pdir, r + 1);
    snprintf(gp, sizeof gp, "%s.gp", base);
    vals[0] = '\0';
    for (a = 0; a < s->n_axes && used < sizeof vals; a++)
        used += (size_t)snprintf(vals + used, sizeof vals - used, "%s%s=%s", a ? ", " : "",
                                 short_path(s->axes[a].path),
                                 s->axes[a].label[pl_sweep_index(s, r, a)]);
    if (!(f = fopen(gp, "w")))
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", gp, strerror(errno));
    {
        char t1[256];
        snprintf(t1, sizeof t1, "%s", title);
        pl_plot_text(t1);
        pl_plot_text(vals);
        /* Two lines: gnuplot reads \n in a double-quoted string. */
        snprintf(ttl, sizeof ttl, "%s, run %zu: vertical velocity at the receivers\\n%s", t1,
                 r + 1, vals);
    }
    fprintf(f, "set title \"%s\" font \",10\"\nset xlabel \"time [s]\"\nset ylabel \"vertical velocity "
            "(down +) [mm/s]\"\nset key outside right\nset grid\n", ttl);
    pl_plot_begin(f, base);
    /* The history, named from the plots folder (gnuplot runs there). */
    for (j = 0; j < res->n_rec; j++)
        fprintf(f, "%s\"../runs/%04zu/velocity.tsv\" using 1:($%zu*1000) every ::1 with lines "
                "lw 1.5 title \"%g m\"", j ? ", \\\n    " : "", r + 1, 2 + 2 * j, res->rec[j]);
    fputs("\n}\n", f);
    fclose(f);
    return pl_gnuplot(gp, e);
}

/* Remove the previous plots (a changed sweep must not leave stale ones). */
static void clear_plots(const char *pdir)
{
    DIR *d = opendir(pdir);
    struct dirent *ent;
    if (!d)
        return;
    while ((ent = readdir(d))) {
        const char *n = ent->d_name;
        size_t len = strlen(n);
        char path[4200];
        int ours = len > 4 && (strcmp(n + len - 4, ".png") == 0 || strcmp(n + len - 4, ".svg") == 0 ||
                               strcmp(n + len - 4, ".dat") == 0 || strcmp(n + len - 3, ".gp") == 0);
        if (!ours)
            continue;
        snprintf(path, sizeof path, "%s/%s", pdir, n);
        unlink(path);
    }
    closedir(d);
}

static int write_file_atomic(const char *path, int (*fn)(void *, FILE *), void *ctx, rv_err *e)
{
    rv_out o;
    int rc = rv_out_open(&o, path, e);
    if (rc)
        return rc;
    fn(ctx, o.f);
    return rv_out_commit(&o, e);
}

typedef struct out_ctx {
    const pl_sweep *s;
    const pl_results *res;
} out_ctx;

static int runs_cb(void *ctx, FILE *f)
{
    out_ctx *c = ctx;
    return write_runs(c->s, c->res, f);
}

int pl_write_outputs(const pl_sweep *s, const pl_results *res, const char *dir,
                     const pl_run_status *st, const char *title, rv_err *e)
{
    char path[4200], pdir[2048], mdp[4200];
    out_ctx c = {s, res};
    size_t ng = n_groups(s), nfit = ng * (res->n_rec ? res->n_rec : 1);
    pl_fit (*fits)[PL_N_MODELS] = calloc(nfit, sizeof *fits);
    int *fitted = calloc(nfit, sizeof *fitted);
    rv_out tsv, md;
    int rc;
    if (!fits || !fitted) {
        free(fits);
        free(fitted);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    if (strlen(dir) > 1900) {
        free(fits);
        free(fitted);
        return rv_fail(e, RV_EIO, "%.40s...: output folder name too long", dir);
    }
    snprintf(path, sizeof path, "%s/runs.tsv", dir);
    rc = write_file_atomic(path, runs_cb, &c, e);
    if (rc == RV_OK && res->n_rec > 0 && s->x_axis >= 0) {
        rc = fit_groups(s, res, fits, fitted, e);
        snprintf(path, sizeof path, "%s/regression.tsv", dir);
        snprintf(mdp, sizeof mdp, "%s/regression.md", dir);
        if (rc == RV_OK && (rc = rv_out_open(&tsv, path, e)) == RV_OK) {
            if ((rc = rv_out_open(&md, mdp, e)) == RV_OK) {
                write_regression(s, res, fits, fitted, tsv.f, md.f, title);
                rc = rv_out_finish(&tsv, e);
                if (rc == RV_OK)
                    rc = rv_out_commit(&md, e);
                else
                    rv_out_abort(&md);
                if (rc == RV_OK)
                    rc = rv_out_commit(&tsv, e);
            } else {
                rv_out_abort(&tsv);
            }
        }
    }
    snprintf(pdir, sizeof pdir, "%s/plots", dir);
    if (rc == RV_OK && mkdir(pdir, 0755) != 0 && errno != EEXIST)
        rc = rv_fail(e, RV_EIO, "%s: cannot create: %s", pdir, strerror(errno));
    if (rc == RV_OK)
        clear_plots(pdir);
    if (rc == RV_OK && res->n_rec > 0 && s->x_axis >= 0)
        rc = plot_ppv_vs_k(s, res, fits, fitted, pdir, title, e);
    if (rc == RV_OK && s->x_axis >= 0)
        rc = plot_force(s, res, pdir, title, e);
    if (rc == RV_OK && res->n_rec > 0)
        rc = plot_ppv_vs_distance(s, res, pdir, title, e);
    /* Force, displacement and PPV against every other numeric swept path. */
    {
        size_t a;
        for (a = 0; a < s->n_axes && rc == RV_OK; a++) {
            char pl[128];
            if (!s->axes[a].numeric || (int)a == s->x_axis)
                continue;
            rc = plot_vs_axis(s, res, a, y_force, "force",
                              "peak support force per rail seat [kN]", pdir, title, e);
            if (rc == RV_OK)
                rc = plot_vs_axis(s, res, a, y_disp, "displacement",
                                  "peak sleeper displacement [mm]", pdir, title, e);
            snprintf(pl, sizeof pl, "PPV at %g m [mm/s]", res->n_rec ? res->rec[0] : 0.0);
            if (rc == RV_OK && res->n_rec > 0)
                rc = plot_vs_axis(s, res, a, y_ppv0, "ppv", pl, pdir, title, e);
        }
    }
    /* Velocity histories: the first run and the one with the largest PPV. */
    if (rc == RV_OK && res->n_rec > 0) {
        size_t r, best = (size_t)-1, first = (size_t)-1;
        for (r = 0; r < s->n_runs; r++) {
            if (st[r].state == PL_RUN_FAILED)
                continue;
            if (first == (size_t)-1)
                first = r;
            if (best == (size_t)-1 || res->ppv[r * res->n_rec] > res->ppv[best * res->n_rec])
                best = r;
        }
        if (first != (size_t)-1)
            rc = plot_history(s, res, dir, first, pdir, title, e);
        if (rc == RV_OK && best != (size_t)-1 && best != first)
            rc = plot_history(s, res, dir, best, pdir, title, e);
    }
    if (rc == RV_OK && res->n_rec > 0)
        rc = pl_assess_write(s, res, dir, st, title, e);
    free(fits);
    free(fitted);
    return rc;
}
