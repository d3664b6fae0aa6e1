#include "pl_collect.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pl_assess.h"
#include "pl_detector.h"
#include "pl_fit.h"
#include "pl_metrics.h"
#include "pl_power.h"
#include "pl_report.h"
#include "pl_sound.h"
#include "pl_stage.h"
#include "pl_table.h"
#include "rv_esc.h"
#include "rv_cli.h"
#include "rv_fmt.h"
#include "rv_ground.h"
#include "rv_metrics.h"
#include "rv_record.h"
#include "rv_units.h"

void pl_results_free(pl_results *r)
{
    size_t i;
    if (!r)
        return;
    free(r->rec);
    free(r->peak_force);
    free(r->peak_disp);
    free(r->voids);
    free(r->voids_closed);
    free(r->ppv);
    free(r->ppv_comp);
    free(r->f_dom);
    free(r->stage);
    free(r->signals);
    free(r->has_signals);
    if (r->power)
        for (i = 0; i < r->n_runs; i++)
            rv_power_flow_free(&r->power[i]);
    free(r->power);
    free(r->has_power);
    if (r->sound)
        for (i = 0; i < r->n_runs; i++)
            pl_sound_free(&r->sound[i]);
    free(r->sound);
    free(r->has_sound);
    if (r->hist)
        for (i = 0; i < r->n_runs; i++)
            pl_history_free(&r->hist[i]);
    if (r->metrics)
        for (i = 0; i < r->n_runs; i++)
            free(r->metrics[i]);
    free(r->hist);
    free(r->metrics);
    free(r->levels);
    memset(r, 0, sizeof *r);
}

void pl_results_stages(const pl_results *r, char *buf, size_t size)
{
    const pl_stage *one = NULL;
    size_t i;
    for (i = 0; i < r->n_runs; i++) {
        if (!r->stage[i])
            continue;
        if (one && r->stage[i] != one) {
            pl_stage_names(r->stage, r->n_runs, buf, size);
            return;
        }
        one = r->stage[i];
    }
    snprintf(buf, size, "%s", one ? one->label : "");
}

/* A run without a ground stage has no level at any receiver: NaN, as a
   failed run's PPV (not the zeros of the allocation). */
static void no_levels(pl_levels *l)
{
    size_t p;
    l->ppv_mm_s = l->t_e_s = NAN;
    for (p = 0; p < PL_N_POSITIONS; p++)
        l->ppv_comp_mm_s[p] = l->ppv_h_mm_s[p] = l->f_comp_Hz[p] = l->vdb_max_1s[p] =
            l->kbf_max[p] = l->kbftm[p] = l->vdv1[p] = NAN;
}

/* Read a PPV table: distances, vector PPV, larger component (mm/s) and
   dominant frequency. */
static int read_ppv(pl_folder *fo, size_t r, double **dist, double **ppv, double **comp,
                    double **fd, size_t *n, const pl_stage **stage, rv_err *e)
{
    FILE *f;
    char line[1024], path[4200];
    size_t cap = 0;
    int header = 0, rc;
    *dist = *ppv = *comp = *fd = NULL;
    *n = 0;
    pl_folder_run_path(fo, r, "ppv.tsv", path, sizeof path);
    if ((rc = pl_folder_read_run(fo, r, "ppv.tsv", &f, e)))
        return rc;
    while (fgets(line, sizeof line, f)) {
        double d, p, pz, px, fdom;
        if (strncmp(line, "# method: ", 10) == 0) {
            line[strcspn(line, "\n")] = '\0';
            *stage = pl_stage_of_method(line + 10);
        }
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

/* "# voids_closed: k/n" of run r's load record, read from its header
   lines here (the record reader ignores a key it does not know); -1 when
   the record does not say (made by an earlier track2d). */
static void read_voids_closed(FILE *f, long *voids, long *closed)
{
    char line[256];
    *voids = *closed = -1;
    while (fgets(line, sizeof line, f) && line[0] == '#') {
        long k, n;
        char end;
        if (sscanf(line, "# voids_closed: %ld/%ld%c", &k, &n, &end) == 3 && end == '\n' &&
            k >= 0 && n >= k) {
            *voids = n;
            *closed = k;
            break;
        }
    }
    rewind(f);
}

/* Record name of run r, when it is one the pipeline reads itself (by its
   format line): a load record's peak force and displacement and its voids
   closed, a signals record's header into res (its rows are not kept), a
   power-flow record whole, a sound power, receptance or sleeper velocity
   record's columns (pl_sound.h). */
static int read_kept(pl_folder *fo, size_t r, const char *name, int required, pl_results *res,
                     rv_err *e)
{
    char first[128], path[4200];
    FILE *f;
    int rc, kind, sound;
    if (!pl_folder_run_has(fo, r, name))
        return RV_OK;
    if ((rc = pl_folder_read_run(fo, r, name, &f, e)))
        return rc;
    kind = fgets(first, sizeof first, f) ? rv_record_kind(first) : RV_RECORD_UNKNOWN;
    sound = kind == RV_RECORD_UNKNOWN ? pl_sound_kind(first) : 0;
    rewind(f);
    pl_folder_run_path(fo, r, name, path, sizeof path);
    if (required && kind == RV_RECORD_UNKNOWN && !sound) {
        rc = rv_fail(e, RV_EINPUT, "%s:1: not a record of railvib's (its # format: line is "
                     "missing or unknown)", path);
    } else if (kind == RV_RECORD_LOAD) {
        rv_load l;
        read_voids_closed(f, &res->voids[r], &res->voids_closed[r]);
        if ((rc = rv_load_read(f, path, &l, e)) == RV_OK) {
            res->peak_force[r] = l.h.peak_force_N;
            res->peak_disp[r] = l.h.peak_sleeper_displacement_m;
            rv_load_free(&l);
        }
    } else if (sound) {
        rc = sound == 1   ? pl_sound_read_power(f, path, &res->sound[r], e)
             : sound == 2 ? pl_sound_read_receptance(f, path, &res->sound[r], e)
                          : pl_sound_read_sleeper(f, path, &res->sound[r], e);
        if (rc == RV_OK && sound == 1) {
            res->has_sound[r] = 1;
            res->n_sound++;
        }
    } else if (kind == RV_RECORD_SIGNALS) {
        rv_signals sg;
        if ((rc = rv_signals_read(f, path, &sg, e)) == RV_OK) {
            res->signals[r] = sg.h;
            res->has_signals[r] = 1;
            res->n_signals++;
            rv_signals_free(&sg);
        }
    } else if (kind == RV_RECORD_POWER_FLOW) {
        if ((rc = rv_power_flow_read(f, path, &res->power[r], e)) == RV_OK) {
            res->has_power[r] = 1;
            res->n_power++;
        }
    }
    fclose(f);
    return rc;
}

/* The records run r's stage keeps that the pipeline reads itself: the
   primary one (a load record: the tables take the peak force from it),
   and the others when no ground stage follows (a ground stage's input is
   its program's to read). */
static int read_records(pl_folder *fo, size_t r, const pl_stage *g, pl_results *res,
                        rv_err *e)
{
    size_t k;
    int rc;
    FILE *f;
    /* a run without its primary record is not complete: the reader says so */
    if (!pl_folder_run_has(fo, r, g->primary.name)) {
        if ((rc = pl_folder_read_run(fo, r, g->primary.name, &f, e)) == RV_OK) {
            fclose(f);
            rc = rv_fail(e, RV_EIO, "runs/%04zu/%s is missing", r + 1, g->primary.name);
        }
        return rc;
    }
    rc = read_kept(fo, r, g->primary.name, 1, res, e);
    for (k = 0; !g->program && rc == RV_OK && k < PL_STAGE_KEPT && g->kept[k].name; k++)
        rc = read_kept(fo, r, g->kept[k].name, 0, res, e);
    return rc;
}

int pl_collect(const pl_sweep *s, pl_folder *fo, const pl_run_status *st,
               pl_results *res, rv_progress *pr, rv_err *e)
{
    size_t r, j;
    int rc = RV_OK;
    memset(res, 0, sizeof *res);
    res->n_runs = s->n_runs;
    res->peak_force = malloc(s->n_runs * sizeof *res->peak_force);
    res->peak_disp = malloc(s->n_runs * sizeof *res->peak_disp);
    res->stage = calloc(s->n_runs + 1, sizeof *res->stage);
    res->voids = malloc((s->n_runs + 1) * sizeof *res->voids);
    res->voids_closed = malloc((s->n_runs + 1) * sizeof *res->voids_closed);
    res->hist = calloc(s->n_runs + 1, sizeof *res->hist);
    res->metrics = calloc(s->n_runs + 1, sizeof *res->metrics);
    res->signals = calloc(s->n_runs + 1, sizeof *res->signals);
    res->has_signals = calloc(s->n_runs + 1, sizeof *res->has_signals);
    res->power = calloc(s->n_runs + 1, sizeof *res->power);
    res->has_power = calloc(s->n_runs + 1, sizeof *res->has_power);
    res->sound = calloc(s->n_runs + 1, sizeof *res->sound);
    res->has_sound = calloc(s->n_runs + 1, sizeof *res->has_sound);
    if (!res->peak_force || !res->peak_disp || !res->stage || !res->hist || !res->metrics ||
        !res->voids || !res->voids_closed || !res->signals || !res->has_signals ||
        !res->power || !res->has_power || !res->sound || !res->has_sound)
        return rv_fail(e, RV_EIO, "out of memory");
    if ((rc = pl_assess_cfg_read(s, &res->assess, e)))
        return rc;
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        char path[4200];
        double *dist, *ppv, *comp, *fd;
        size_t n;
        FILE *f;
        const pl_stage *g;
        res->peak_force[r] = res->peak_disp[r] = NAN;
        res->voids[r] = res->voids_closed[r] = -1;
        rv_progress_add(pr, 1.0);
        if (st[r].state == PL_RUN_FAILED)
            continue;
        if ((rc = pl_stage_of_run(s, r, &g, e)) || (rc = read_records(fo, r, g, res, e)))
            break;
        /* A run without a ground stage has no PPV table: its stage is
           known from its case instead. */
        if (!g->program) {
            res->stage[r] = g;
            continue;
        }
        if ((rc = read_ppv(fo, r, &dist, &ppv, &comp, &fd, &n, &res->stage[r], e)))
            break;
        if (!res->rec) {
            res->n_rec = n;
            res->rec = dist;
            res->ppv = malloc(s->n_runs * n * sizeof *res->ppv);
            res->ppv_comp = malloc(s->n_runs * n * sizeof *res->ppv_comp);
            res->f_dom = malloc(s->n_runs * n * sizeof *res->f_dom);
            res->levels = calloc(s->n_runs * n + 1, sizeof *res->levels);
            if (!res->ppv || !res->ppv_comp || !res->f_dom || !res->levels) {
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
        /* The metrics of its velocity history, receiver by receiver and
           component by component; the samples are not kept. */
        pl_folder_run_path(fo, r, "velocity.tsv", path, sizeof path);
        if ((rc = pl_folder_read_run(fo, r, "velocity.tsv", &f, e)))
            break;
        rc = pl_history_read(f, path, &res->hist[r], e);
        fclose(f);
        if (rc == RV_OK)
            rc = pl_metrics_compute(&res->hist[r], 1e-9, &res->metrics[r], NULL, NULL, NULL, e);
        /* What the criteria read, receiver by receiver, through the
           assessment's foundation transfer if it has one. */
        if (rc == RV_OK)
            rc = pl_levels_compute(&res->hist[r], &res->assess, res->rec, res->n_rec,
                                   res->levels + r * res->n_rec, e);
        for (j = 0; rc == RV_OK && j < res->n_rec; j++)
            res->levels[r * res->n_rec + j].ppv_mm_s = res->ppv[r * res->n_rec + j];
        if (rc == RV_OK) {
            free(res->hist[r].v);
            res->hist[r].v = NULL;
        }
    }
    /* In a sweep that runs a ground stage beside none: the runs without
       one, once the receivers are known. */
    for (r = 0; rc == RV_OK && res->levels && r < s->n_runs; r++)
        if (res->stage[r] && !res->stage[r]->program)
            for (j = 0; j < res->n_rec; j++) {
                no_levels(&res->levels[r * res->n_rec + j]);
                res->levels[r * res->n_rec + j].distance_m = res->rec[j];
            }
    return rc;
}

static void put_num(FILE *f, double v)
{
    char buf[RV_FMT_NUM];
    fputs(isnan(v) ? "NA" : rv_fmt_num(v, buf), f);
}

/* Run r's value of swept path a (an SI number, or as written). */
static void put_swept_value(FILE *f, const pl_sweep *s, size_t r, size_t a)
{
    size_t i = pl_sweep_index(s, r, a);
    if (s->axes[a].numeric)
        put_num(f, s->axes[a].si[i]);
    else
        fputs(s->axes[a].label[i], f);
}

/* Run r's swept values, each followed by a tab. */
static void put_swept(FILE *f, const pl_sweep *s, size_t r)
{
    size_t a;
    for (a = 0; a < s->n_axes; a++) {
        put_swept_value(f, s, r, a);
        fputc('\t', f);
    }
}

static int write_runs(const pl_sweep *s, const pl_results *res, FILE *f)
{
    size_t a, r, j;
    /* run first, as in metrics.tsv and levels.tsv: the folder runs/NNNN;
       PPV last, where the checks of reuse find it. */
    fputs("run\t", f);
    for (a = 0; a < s->n_axes; a++)
        fprintf(f, "%s\t", s->axes[a].path);
    fputs("peak_force_N\tpeak_sleeper_displacement_m\tvoids_closed", f);
    for (j = 0; j < res->n_rec; j++)
        fprintf(f, "\tppv_%g_mm_s", res->rec[j]);
    fputc('\n', f);
    for (r = 0; r < s->n_runs; r++) {
        fprintf(f, "%04zu\t", r + 1);
        put_swept(f, s, r);
        put_num(f, res->peak_force[r]);
        fputc('\t', f);
        put_num(f, res->peak_disp[r]);
        /* k/n: a void that never closed carried nothing, so its depth did
           not matter to this run. */
        if (res->voids[r] >= 0)
            fprintf(f, "\t%ld/%ld", res->voids_closed[r], res->voids[r]);
        else
            fputs("\tNA", f);
        for (j = 0; j < res->n_rec; j++) {
            fputc('\t', f);
            put_num(f, res->ppv ? res->ppv[r * res->n_rec + j] : NAN);
        }
        fputc('\n', f);
    }
    return RV_OK;
}

/* metrics.tsv: a row per run and channel of its velocity history. */
static void write_metrics(const pl_sweep *s, const pl_results *res, FILE *f)
{
    size_t a, r, c, j;
    fputs("run\t", f);
    for (a = 0; a < s->n_axes; a++)
        fprintf(f, "%s\t", s->axes[a].path);
    fprintf(f, "channel\t%s\n", pl_metrics_columns);
    for (r = 0; r < s->n_runs; r++) {
        if (!res->metrics || !res->metrics[r])
            continue;
        for (c = 0; c < res->hist[r].n_ch; c++) {
            fprintf(f, "%zu\t", r + 1);
            put_swept(f, s, r);
            fputs(res->hist[r].name[c], f);
            for (j = 0; j < PL_N_METRICS; j++) {
                fputc('\t', f);
                put_num(f, res->metrics[r][c].m[j]);
            }
            fputc('\n', f);
        }
    }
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
    /* x_of's unit, named: a stiffness in MN/m, anything else in SI */
    rv_dim d = s->axes[s->x_axis].dim;
    if (rv_dim_equal(d, RV_DIM_STIFFNESS))
        return "MN/m";
    if (rv_dim_equal(d, RV_DIM_SPEED))
        return "m/s";
    if (rv_dim_equal(d, RV_DIM_LENGTH))
        return "m";
    if (rv_dim_equal(d, RV_DIM_FREQUENCY))
        return "Hz";
    return rv_dim_equal(d, RV_DIM_NONE) ? "no unit" : "SI units";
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

/* Fit every group and receiver; fits[g·n_rec + j][model].  Then one
   family for all of them (regression.model, or pooled: pl_fit_pool), so
   the equations of the table compare. */
static int fit_groups(const pl_sweep *s, const pl_results *res, pl_fit (*fits)[PL_N_MODELS],
                      int *fitted, pl_family *fam, rv_err *e)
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
    return pl_fit_pool(fits, fitted, ng * res->n_rec, s->model, fam);
}

/* A condition that no run has (a combination of values only rows use) is
   not a condition. */
static int group_has_runs(const pl_sweep *s, size_t g)
{
    size_t r;
    for (r = 0; r < s->n_runs; r++)
        if (group_of(s, r) == g)
            return 1;
    return 0;
}

/* The 95 % prediction half-width of a fit at x (NaN when none). */
static double pi_half(const pl_fit *f, double x)
{
    double lo, hi;
    return pl_fit_interval(f, x, 0.95, &lo, &hi) == RV_OK ? 0.5 * (hi - lo) : NAN;
}

/* The headline: the family and why. */
static void write_family(const pl_family *fam, const char *xu, FILE *md)
{
    int m;
    fprintf(md, "\n## One family for every condition: %s\n\n", pl_model_name(fam->model));
    if (fam->forced)
        fprintf(md, "Set by the sweep file (`regression.model: %s`).", pl_model_name(fam->model));
    else if (fam->model >= 0 && fam->judged[fam->model] == fam->n_groups && fam->n_groups)
        fprintf(md, "Chosen over the %zu conditions and receivers together: the family "
                "that best predicts a run it was not fitted to — the smallest "
                "leave-one-out error, pooled over all of them (each condition with its "
                "own coefficients, each run left out in turn). One family keeps the "
                "equations comparable from one condition to the next; with a few points "
                "per condition, the model that fits one condition best changes by "
                "chance, and a model with more coefficients fits each closely but "
                "predicts worse.", fam->n_groups);
    else
        fprintf(md, "No family could be judged in every condition (too few distinct "
                "values of the regression's x — a model with as many coefficients as "
                "points passes through them, leaving nothing to compare — or a family "
                "that cannot be fitted in some condition); shown is the family fitted in "
                "most conditions, without prediction intervals where it has no residual "
                "degree of freedom.");
    fputs("\n\n| family | leave-one-out RMS error [mm/s] | residual s.d. [mm/s] | "
          "conditions judged |\n|---|---|---|---|\n", md);
    for (m = 0; m < PL_N_MODELS; m++) {
        fprintf(md, "| %s%s%s |", m == fam->model ? "**" : "", pl_model_name(m),
                m == fam->model ? "**" : "");
        cell(md, sqrt(fam->press[m]), "%.3g");
        cell(md, sqrt(fam->s2[m]), "%.3g");
        fprintf(md, " %zu of %zu |\n", fam->judged[m], fam->n_groups);
    }
    fprintf(md, "\nEach equation holds for k (%s) within its range. The interval is where a "
            "new run of the condition falls with 95 %% probability, at the lowest, middle "
            "and highest k of the range (for power and exponential by the delta method: "
            "approximate). The last column is the half-width at the middle as a share of "
            "the PPV there.\n\n", xu);
}

/* The headline table: one row per condition and receiver, the family's
   equation, R², n, the range and the prediction interval. */
static void write_headline(const pl_sweep *s, const pl_results *res,
                           pl_fit (*fits)[PL_N_MODELS], const int *fitted, int model,
                           const char *xu, FILE *md)
{
    size_t ng = n_groups(s), g, j;
    fprintf(md, "| condition | r [m] | equation (PPV in mm/s, k in %s) | R² | runs | k range | "
            "95 %% interval at k min / mid / max [mm/s] | at mid k |\n"
            "|---|---|---|---|---|---|---|---|\n", xu);
    for (g = 0; g < ng; g++) {
        char sname[1024];
        if (!group_has_runs(s, g))
            continue;
        group_name(s, g, 0, sname, sizeof sname);
        for (j = 0; j < res->n_rec; j++) {
            const pl_fit *f = model >= 0 ? &fits[g * res->n_rec + j][model] : NULL;
            char eq[256];
            double xm, h0, h1, h2, ym;
            fputs("| ", md);
            rv_esc_markdown(md, *sname ? sname : "all runs");
            fprintf(md, " | %g |", res->rec[j]);
            if (!fitted[g * res->n_rec + j] || !f || !f->ok) {
                fputs(" — (", md);
                rv_esc_markdown(md, !fitted[g * res->n_rec + j] ? "too few successful runs"
                                                                : f ? f->why : "no fit");
                fputs(") | | | | | |\n", md);
                continue;
            }
            equation(f, xu, eq, sizeof eq);
            fprintf(md, " %s |", eq);
            cell(md, f->r2, "%.3f");
            fprintf(md, " %zu | %g–%g |", f->n, f->x_min, f->x_max);
            xm = 0.5 * (f->x_min + f->x_max);
            h0 = pi_half(f, f->x_min);
            h1 = pi_half(f, xm);
            h2 = pi_half(f, f->x_max);
            ym = pl_fit_eval(f, xm);
            if (isnan(h1))
                fputs(" — (no residual degree of freedom) | — |\n", md);
            else
                fprintf(md, " ±%.3g / ±%.3g / ±%.3g | ±%.*f %% |\n", h0, h1, h2,
                        100.0 * h1 / fabs(ym) < 10.0 ? 1 : 0, 100.0 * h1 / fabs(ym));
        }
    }
}

/* Attenuation with distance of a condition: every receiver's PPV of
   every run of the group, pooled (see pl_write_outputs). */
static int attenuation_of(const pl_sweep *s, const pl_results *res, size_t g, pl_atten *a,
                          size_t *runs, double *r, double *v, rv_err *e)
{
    size_t k, j, n = 0;
    *runs = 0;
    for (k = 0; k < s->n_runs; k++) {
        int any = 0;
        if (group_of(s, k) != g)
            continue;
        for (j = 0; j < res->n_rec; j++)
            if (!isnan(res->ppv[k * res->n_rec + j])) {
                r[n] = res->rec[j];
                v[n] = res->ppv[k * res->n_rec + j];
                n++;
                any = 1;
            }
        *runs += (size_t)any;
    }
    return pl_fit_attenuation(r, v, n, 0.95, a, e);
}

/* attenuation.tsv and its section of regression.md. */
static int write_attenuation(const pl_sweep *s, const pl_results *res, FILE *tsv, FILE *md)
{
    size_t ng = n_groups(s), g, runs;
    double *r = malloc((s->n_runs * res->n_rec + 1) * sizeof *r);
    double *v = malloc((s->n_runs * res->n_rec + 1) * sizeof *v);
    if (!r || !v) {
        free(r);
        free(v);
        return RV_EIO;
    }
    fputs("condition\tA_mm_s\tn\tn_lo\tn_hi\tr2\tn_points\tr_min_m\tr_max_m\tpi_factor\truns\n",
          tsv);
    fputs("\n## Attenuation with distance\n\n"
          "PPV = A·r^−n (PPV in mm/s, r in m) per condition, fitted to the logarithms of "
          "every receiver's PPV of every run of the condition (all its values of ", md);
    if (s->x_axis >= 0 && rv_dim_equal(s->axes[s->x_axis].dim, RV_DIM_STIFFNESS))
        fputs("k", md);
    else if (s->x_axis >= 0)
        rv_esc_markdown(md, s->axes[s->x_axis].path);
    else
        fputs("the paths outside the condition", md);
    fputs("): the exponent n is the mean of the runs' own exponents (they share the "
          "receivers), and the intervals include how the level varies between those "
          "runs", md);
    if (s->x_axis >= 0 && rv_dim_equal(s->axes[s->x_axis].dim, RV_DIM_STIFFNESS))
        fputs(" (a support stiffness planners rarely know)", md);
    fputs(". n's interval is its 95 % confidence interval; a new run's PPV "
          "at a distance within the range falls within PPV·/÷ the factor with 95 % "
          "probability (the factor is the largest over the range, at its ends). A is "
          "the law's value at 1 m.\n\n", md);
    {
        /* Plane strain's decay is the line source's, not the field's. */
        size_t k;
        for (k = 0; k < res->n_runs; k++)
            if (res->stage && res->stage[k] && res->stage[k]->model == RV_GROUND_PLANE_STRAIN)
                break;
        if (k < res->n_runs)
            fputs("Plane strain (ground2d) loads an infinitely long line: its waves do not "
                  "spread along the track, so its n is lower than the field's (on the "
                  "reference ground about 0.5 from 10 to 50 m, against 1.1 for the layered "
                  "half-space of ground3d). Read its n as a lower bound on the decay.\n\n",
                  md);
    }
    if (res->n_rec < 3)
        fprintf(md, "With %zu receiver%s no interval can be given: a line through the "
                "logarithms of %s distances leaves n − 2 = 0 degrees of freedom to test "
                "it.\n\n", res->n_rec, res->n_rec == 1 ? "" : "s",
                res->n_rec == 1 ? "one" : "two");
    fputs("| condition | PPV = A·r^−n | n (95 % interval) | R² (log) | points | r range [m] | "
          "95 % factor |\n|---|---|---|---|---|---|---|\n", md);
    for (g = 0; g < ng; g++) {
        char gname[1024], sname[1024];
        pl_atten a;
        rv_err fe;
        if (!group_has_runs(s, g))
            continue;
        group_name(s, g, 1, gname, sizeof gname);
        group_name(s, g, 0, sname, sizeof sname);
        rv_err_clear(&fe);
        fputs("| ", md);
        rv_esc_markdown(md, *sname ? sname : "all runs");
        if (attenuation_of(s, res, g, &a, &runs, r, v, &fe) != RV_OK) {
            fputs(" | — (", md);
            rv_esc_markdown(md, fe.msg);
            fputs(") | | | | | |\n", md);
            continue;
        }
        fputs(*gname ? gname : "all", tsv);
        pl_put_num(tsv, a.A);
        pl_put_num(tsv, a.n);
        pl_put_num(tsv, a.n_lo);
        pl_put_num(tsv, a.n_hi);
        pl_put_num(tsv, a.r2);
        fprintf(tsv, "\t%zu", a.points);
        pl_put_num(tsv, a.r_min);
        pl_put_num(tsv, a.r_max);
        pl_put_num(tsv, a.pi_factor);
        fprintf(tsv, "\t%zu\n", runs);
        fprintf(md, " | %.4g·r^−%.3f |", a.A, a.n);
        if (isnan(a.n_lo))
            fputs(" — (no interval) |", md);
        else
            fprintf(md, " %.3f (%.3f to %.3f) |", a.n, a.n_lo, a.n_hi);
        cell(md, a.r2, "%.3f");
        fprintf(md, " %zu (%zu runs) | %g–%g |", a.points, runs, a.r_min, a.r_max);
        if (isnan(a.pi_factor))
            fputs(" — |\n", md);
        else
            fprintf(md, " ×/÷ %.3g |\n", a.pi_factor);
    }
    free(r);
    free(v);
    return RV_OK;
}

/* The old content, last: every model of every condition. */
static void write_detail(const pl_sweep *s, const pl_results *res,
                         pl_fit (*fits)[PL_N_MODELS], const int *fitted, FILE *tsv,
                         FILE *md)
{
    size_t ng = n_groups(s), g, j;
    int m;
    const char *xu = x_unit(s);
    fprintf(md, "\n## Detail: the five models\n\nEvery model in every condition, for "
            "comparison: `family` marks the one the tables use, `adj. R²` the one with "
            "the highest adjusted R² in that condition alone (models with no residual "
            "degree of freedom are not ranked).\n");
    for (g = 0; g < ng; g++) {
        char gname[1024], sname[1024];
        if (!group_has_runs(s, g))
            continue;
        group_name(s, g, 1, gname, sizeof gname);
        group_name(s, g, 0, sname, sizeof sname);
        for (j = 0; j < res->n_rec; j++) {
            char grp[1200];
            const pl_fit *f = fits[g * res->n_rec + j];
            snprintf(grp, sizeof grp, "%s%sdistance_m=%g", gname, *gname ? ";" : "",
                     res->rec[j]);
            fputs("\n### ", md);
            rv_esc_markdown(md, sname);
            fprintf(md, "%s%g m\n\n", *sname ? ", " : "", res->rec[j]);
            if (!fitted[g * res->n_rec + j]) {
                fprintf(md, "No model could be fitted (too few successful runs).\n");
                continue;
            }
            fprintf(md, "| model | equation | R² | adj. R² | RMSE [mm/s] | n | k range [%s] "
                    "| ± 95 %% at mid k [mm/s] | highest |\n", xu);
            fprintf(md, "|---|---|---|---|---|---|---|---|---|\n");
            pl_table_rows(tsv, grp, f);
            for (m = 0; m < PL_N_MODELS; m++) {
                char eq[256];
                if (!f[m].ok) {
                    fprintf(md, "| %s | — (", pl_model_name(m));
                    rv_esc_markdown(md, f[m].why);
                    fputs(") | | | | | | | |\n", md);
                    continue;
                }
                equation(&f[m], xu, eq, sizeof eq);
                fprintf(md, "| %s%s | %s |", pl_model_name(m), f[m].best ? " (family)" : "",
                        eq);
                cell(md, f[m].r2, "%.4f");
                cell(md, f[m].adj_r2, "%.4f");
                cell(md, f[m].rmse, "%.3g");
                fprintf(md, " %zu | %g–%g |", f[m].n, f[m].x_min, f[m].x_max);
                cell(md, pi_half(&f[m], 0.5 * (f[m].x_min + f[m].x_max)), "%.3g");
                fprintf(md, " %s |\n", f[m].best_here ? "adj. R²" : "");
            }
        }
    }
}

static int write_regression(const pl_sweep *s, const pl_results *res,
                            pl_fit (*fits)[PL_N_MODELS], const int *fitted,
                            const pl_family *fam, FILE *tsv, FILE *md, FILE *att,
                            const char *title)
{
    const char *xu = x_unit(s);
    int rc;
    pl_table_header(tsv);
    fputs("# PPV regressions: ", md);
    rv_esc_markdown(md, title);
    fputs("\n\nPPV in mm/s as a function of k = ", md);
    rv_esc_markdown(md, s->axes[s->x_axis].path);
    fprintf(md, " in %s, per condition and receiver; then PPV against distance; then, "
            "for reference, all five models.\n", xu);
    write_family(fam, xu, md);
    write_headline(s, res, fits, fitted, fam->model, xu, md);
    if ((rc = write_attenuation(s, res, att, md)))
        return rc;
    write_detail(s, res, fits, fitted, tsv, md);
    return RV_OK;
}

void pl_put_num(FILE *f, double v)
{
    char buf[RV_FMT_NUM];
    fputc('\t', f);
    fputs(isnan(v) ? "NA" : rv_fmt_num(v, buf), f);
}

/* Longest label in a plot's file name: with the prefixes and ".png" the
   name stays well inside the 255 bytes a file name may have. */
#define FILE_LABEL_MAX 120

/* A label usable in a file name: letters, digits, '.', '-'; others '_'.  A
   longer label is cut and told apart from others cut the same way by a
   hash of the whole (FNV-1a). */
static void file_label(const char *in, char *out, size_t size)
{
    size_t n = 0, len = strlen(in);
    unsigned long long h = 1469598103934665603ULL;
    const char *p;
    for (p = in; *p && n + 1 < size && n < FILE_LABEL_MAX; p++)
        out[n++] = ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                    (*p >= '0' && *p <= '9') || *p == '.' || *p == '-')
                       ? *p
                       : '_';
    out[n] = '\0';
    if (len > FILE_LABEL_MAX && size > FILE_LABEL_MAX + 18) {
        for (p = in; *p; p++)
            h = (h ^ (unsigned char)*p) * 1099511628211ULL;
        snprintf(out + n, size - n, "_%016llx", h);
    }
}

void pl_num_label(const double *all, size_t n, size_t k, char *buf, size_t size)
{
    size_t j;
    char mine[64], other[64];
    snprintf(mine, sizeof mine, "%g", all[k]);
    for (j = 0; j < n; j++) {
        snprintf(other, sizeof other, "%g", all[j]);
        if (j != k && strcmp(mine, other) == 0 && all[j] != all[k]) {
            char exact[RV_FMT_NUM];
            snprintf(buf, size, "%s", rv_fmt_num(all[k], exact));
            return;
        }
    }
    snprintf(buf, size, "%s", mine);
}

/* A short name of a path: its last two components. */
static const char *short_path(const char *path)
{
    const char *p = path + strlen(path);
    int dots = 0;
    while (p > path && !(p[-1] == '.' && ++dots == 2))
        p--;
    return p;
}

/* ---- figures: the scripts of plots/, drawn on data and labels files ---- */

/*
 * The unit a value is shown in, by its key's dimension: what the case
 * files write (MN/m, km/h, mm), never "SI".  A count or a dimensionless
 * value has none ("").
 */
static const char *show_unit(const pl_axis *ax, double si, double *scale)
{
    static const struct {
        rv_dim dim;
        const char *unit;
        double scale;
    } u[] = {{RV_D_STIFFNESS, "MN/m", 1e-6}, {RV_D_SPEED, "km/h", 3.6},
             {RV_D_FORCE, "kN", 1e-3},       {RV_D_DAMPING, "kN*s/m", 1e-3},
             {RV_D_PRESSURE, "MPa", 1e-6},   {RV_D_MASS, "kg", 1.0},
             {RV_D_FREQUENCY, "Hz", 1.0},    {RV_D_TIME, "s", 1.0},
             {RV_D_DENSITY, "kg/m^3", 1.0},  {RV_D_ACCELERATION, "m/s^2", 1.0},
             {RV_D_MASS_PER_LENGTH, "kg/m", 1.0}};
    size_t i;
    (void)si;
    *scale = 1.0;
    if (rv_dim_equal(ax->dim, RV_DIM_LENGTH)) {
        /* Gaps and roughness in mm, distances and lengths in m: by path. */
        int small = strstr(ax->path, "gap") || strstr(ax->path, "irregularity") ||
                    strstr(ax->path, "rough");
        *scale = small ? 1e3 : 1.0;
        return small ? "mm" : "m";
    }
    for (i = 0; i < sizeof u / sizeof u[0]; i++)
        if (rv_dim_equal(ax->dim, u[i].dim)) {
            *scale = u[i].scale;
            return u[i].unit;
        }
    return rv_dim_equal(ax->dim, RV_DIM_NONE) ? "" : NULL;
}

/* v for a legend: %g (150 km/h is 41.666... m/s times 3.6, which is
   150.00000000000003: six digits are what a reader wants). */
static void show_num(double v, char *buf, size_t size)
{
    snprintf(buf, size, "%g", v);
}

/*
 * Value i of axis ax in words, for legends: "1 unsupported sleeper",
 * "2 mm void", "100 km/h", "support stiffness 100 MN/m", "plane strain
 * (ground2d)"; any other path "path = value unit" (the value as written
 * when it has no unit the table knows).
 */
static void value_words(const pl_axis *ax, size_t i, char *buf, size_t size)
{
    const char *label = ax->label[i], *unit;
    double si = ax->si[i], scale;
    char num[64];
    if (strcmp(ax->path, "ground.model") == 0) {
        if (strcmp(label, "plane_strain") == 0)
            snprintf(buf, size, "plane strain (ground2d)");
        else if (strcmp(label, "layered_3d") == 0)
            snprintf(buf, size, "3D layered (ground3d)");
        else if (strcmp(label, "none") == 0)
            snprintf(buf, size, "no ground stage");
        else
            snprintf(buf, size, "ground model %s", label);
        return;
    }
    /* A run's name is its label, said as written. */
    if (strcmp(ax->path, "name") == 0) {
        snprintf(buf, size, "%s", label);
        return;
    }
    if (!ax->numeric || isnan(si)) {
        snprintf(buf, size, "%s = %s", ax->path, label);
        return;
    }
    unit = show_unit(ax, si, &scale);
    show_num(si * scale, num, sizeof num);
    if (strcmp(ax->path, "track.unsupported.count") == 0) {
        if (si == 0)
            snprintf(buf, size, "no unsupported sleeper");
        else
            snprintf(buf, size, "%s unsupported sleeper%s", num, si == 1 ? "" : "s");
    } else if (strcmp(ax->path, "track.unsupported.gap") == 0) {
        snprintf(buf, size, "%s mm void", num);
    } else if (strcmp(ax->path, "vehicle.speed") == 0) {
        snprintf(buf, size, "%s km/h", num);
    } else if (strcmp(ax->path, "track.support.k") == 0) {
        snprintf(buf, size, "support stiffness %s MN/m", num);
    } else if (!unit || !*unit) {
        /* A dimensionless value as written ("5 %"), or one of a
           dimension the table has no unit for. */
        snprintf(buf, size, "%s = %s", ax->path, label);
    } else {
        snprintf(buf, size, "%s = %s%s%s", ax->path, num, *unit ? " " : "", unit);
    }
}

/* Run r's values of the axes in mask (ascending), in words, ", " apart. */
void pl_run_words(const pl_sweep *s, size_t r, const int *mask, char *buf, size_t size)
{
    size_t a, used = 0;
    int none = 0;
    /* With no unsupported sleeper the void's depth changes nothing: said
       so, not "no unsupported sleeper, 2 mm void". */
    for (a = 0; a < s->n_axes; a++)
        if (mask[a] && strcmp(s->axes[a].path, "track.unsupported.count") == 0)
            none = s->axes[a].si[pl_sweep_index(s, r, a)] == 0;
    buf[0] = '\0';
    for (a = 0; a < s->n_axes && used + 1 < size; a++) {
        char w[600];
        if (!mask[a])
            continue;
        value_words(&s->axes[a], pl_sweep_index(s, r, a), w, sizeof w);
        if (none && used && strcmp(s->axes[a].path, "track.unsupported.gap") == 0)
            used += (size_t)snprintf(buf + used, size - used, " (%s setting, no effect)", w);
        else
            used += (size_t)snprintf(buf + used, size - used, "%s%s", used ? ", " : "", w);
    }
}

void pl_run_legend(const pl_sweep *s, size_t r, int skip, char *buf, size_t size)
{
    int mask[PL_MAX_PATHS], named = 0;
    size_t a;
    for (a = 0; a < s->n_axes; a++)
        named |= (int)a != skip && strcmp(s->axes[a].path, "name") == 0;
    for (a = 0; a < PL_MAX_PATHS; a++)
        mask[a] = (int)a != skip && a < s->n_axes &&
                  (!named || strcmp(s->axes[a].path, "name") == 0);
    pl_run_words(s, r, mask, buf, size);
}

/* An axis title for swept path ax: what it is and its unit. */
static void axis_words(const pl_axis *ax, char *buf, size_t size)
{
    double scale;
    const char *unit = show_unit(ax, 0.0, &scale);
    if (strcmp(ax->path, "track.support.k") == 0)
        snprintf(buf, size, "support stiffness [MN/m]");
    else if (strcmp(ax->path, "vehicle.speed") == 0)
        snprintf(buf, size, "train speed [km/h]");
    else if (strcmp(ax->path, "track.unsupported.gap") == 0)
        snprintf(buf, size, "void under the unsupported sleepers [mm]");
    else if (strcmp(ax->path, "track.unsupported.count") == 0)
        snprintf(buf, size, "unsupported sleepers");
    else if (unit && *unit)
        snprintf(buf, size, "%s [%s]", ax->path, unit);
    else
        snprintf(buf, size, "%s", ax->path);
}

/* Axis a's value of run r in the unit axis_words names. */
static double shown_value(const pl_sweep *s, size_t r, size_t a)
{
    const pl_axis *ax = &s->axes[a];
    double si = ax->si[pl_sweep_index(s, r, a)], scale;
    show_unit(ax, si, &scale);
    return si * scale;
}

/*
 * Text for a labels file: one field of one line, so a tab or a control
 * character becomes a space; a double quote is written as byte 0x01 and a
 * backslash as 0x02, which plots/common.gp turns back (gnuplot's data
 * reader would end the field at a quote and drop a backslash).  The text
 * is read as data, never as a command.
 */
static void put_label(FILE *f, const char *key, const char *text)
{
    const unsigned char *p = (const unsigned char *)text;
    fprintf(f, "%s\t", key);
    for (; *p; p++)
        fputc(*p == '"' ? 0x01 : *p == '\\' ? 0x02 : (*p < 0x20 || *p == 0x7F) ? ' ' : *p, f);
    fputc('\n', f);
}

/* For an axis of whole numbers (a count of sleepers), a tic per unit: a
   labels file's xstep, which the scripts read. */
static void put_xstep(FILE *f, const pl_axis *ax)
{
    size_t i;
    if (!ax->numeric || !rv_dim_equal(ax->dim, RV_DIM_NONE))
        return;
    for (i = 0; i < ax->n; i++)
        if (ax->si[i] != floor(ax->si[i]) || fabs(ax->si[i]) > 1e6)
            return;
    put_label(f, "xstep", "1");
}

/* Copy figure script name from the scripts folder into the batch (once). */
static int copy_script(pl_batch *b, const char *name, rv_err *e)
{
    char path[4400], buf[8192];
    FILE *in, *out;
    size_t i, n;
    int rc;
    for (i = 0; i < b->n_plots; i++)
        if (strcmp(b->plots[i], name) == 0)
            return RV_OK;
    snprintf(path, sizeof path, "%s/%s", b->scripts, name);
    if (!(in = fopen(path, "r")))
        return rv_fail(e, RV_EIO, "%s: cannot read the figure script: %s (set "
                       "RAILVIB_PLOTS to railvib's plots folder)", path, strerror(errno));
    if ((rc = pl_batch_file(b, name, &out, e))) {
        fclose(in);
        return rc;
    }
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        fwrite(buf, 1, n, out);
    if (ferror(in))
        rc = rv_fail(e, RV_EIO, "%s: read error", path);
    fclose(in);
    {
        int rc2 = pl_batch_close(b, &out, e);
        return rc ? rc : rc2;
    }
}

/* Draw figure base with script (and the two it loads) on args, and list
   it with its caption in figures.tsv. */
static int draw(pl_batch *b, const char *script, const char *const *args, size_t n_args,
                const char *base, const char *caption, rv_err *e)
{
    int rc;
    /* A figure takes gnuplot a while: the periodic line may be due. */
    rv_progress_add(b->progress, 0.0);
    if ((rc = copy_script(b, "common.gp", e)) || (rc = copy_script(b, "output.gp", e)) ||
        (rc = copy_script(b, script, e)) ||
        (rc = pl_batch_gnuplot_c(b, script, args, n_args, base, e)))
        return rc;
    return pl_batch_figure(b, base, caption, e);
}

/* Open base_labels.tsv with the title, the figure's line and the stamp. */
static int open_labels(pl_batch *b, const char *base, const char *subtitle, FILE **f,
                       rv_err *e)
{
    char name[1400];
    int rc;
    snprintf(name, sizeof name, "%s_labels.tsv", base);
    if ((rc = pl_batch_file(b, name, f, e)))
        return rc;
    put_label(*f, "title", b->title);
    put_label(*f, "subtitle", subtitle);
    put_label(*f, "stamp", b->stamp);
    return RV_OK;
}

/* Close a figure's data files (any may be NULL) and its labels. */
static int close_all(pl_batch *b, FILE **d1, FILE **d2, FILE **l, rv_err *e)
{
    int rc = d1 ? pl_batch_close(b, d1, e) : RV_OK, rc2 = d2 ? pl_batch_close(b, d2, e) : RV_OK,
        rc3 = l ? pl_batch_close(b, l, e) : RV_OK;
    return rc ? rc : rc2 ? rc2 : rc3;
}

/* Discard a figure's files (nothing to show) and say why in omitted.tsv. */
static int omit(pl_batch *b, const char *base, const char *const *files, size_t n,
                const char *reason, rv_err *e)
{
    size_t i;
    int rc = RV_OK;
    for (i = 0; i < n && rc == RV_OK; i++)
        rc = pl_batch_drop(b, files[i], e);
    return rc ? rc : pl_batch_omit(b, base, reason, e);
}

/* Names of panel p's files: "" when the sweep has one panel. */
static void panel_words(const pl_sweep *s, size_t panel, size_t n_panels, char *words,
                        size_t wsize, char *flab, size_t fsize)
{
    words[0] = flab[0] = '\0';
    if (n_panels > 1) {
        /* The panel's axes are the grouping paths after the first; run
           of group (series 0, panel) gives their values. */
        int mask[PL_MAX_PATHS] = {0};
        char full[1024], *comma;
        size_t k, r;
        for (k = 1; k < s->n_group_by; k++)
            mask[s->group_by[k]] = 1;
        for (r = 0; r < s->n_runs && group_of(s, r) != panel; r++)
            ;
        if (r < s->n_runs)
            pl_run_words(s, r, mask, words, wsize);
        group_name(s, panel, 0, full, sizeof full);
        comma = strstr(full, ", ");
        file_label(comma ? comma + 2 : full, flab, fsize);
    }
}

/* A series' legend: the first grouping path's value in words. */
static void series_words(const pl_sweep *s, size_t series, char *buf, size_t size)
{
    if (s->n_group_by)
        value_words(&s->axes[s->group_by[0]], series, buf, size);
    else
        snprintf(buf, size, "runs");
}

/* Series of the first grouping path present in the sweep (a value only
   rows use may be missing in a panel: an empty series gets no legend). */
static size_t n_series_of(const pl_sweep *s)
{
    return s->n_group_by ? s->axes[s->group_by[0]].n : 1;
}

/*
 * PPV against the regression's x, one figure per receiver and per
 * combination of the grouping paths after the first (a "panel"), one
 * series per value of the first grouping path (Figure 16 of Zakeri et
 * al.: 0/1/2 unsupported sleepers), each with its best-fitting curve.
 * Also the peak support force and sleeper displacement against x per
 * panel (no curve).
 */
static int fig_vs_x(const pl_sweep *s, const pl_results *res, pl_fit (*fits)[PL_N_MODELS],
                    const int *fitted, pl_batch *b, rv_err *e)
{
    size_t ng = n_groups(s), n_series = n_series_of(s), n_panels = ng / n_series;
    size_t j, r, panel, series, q, xa = (size_t)s->x_axis;
    const pl_axis *ax = &s->axes[xa];
    double to_si = rv_dim_equal(ax->dim, RV_DIM_STIFFNESS) ? 1e6 : 1.0, scale;
    char xl[400];
    int rc = RV_OK;
    show_unit(ax, 0.0, &scale);
    axis_words(ax, xl, sizeof xl);
    /* q < n_rec: PPV at receiver q; then force, then displacement. */
    for (q = 0; q < res->n_rec + 2 && rc == RV_OK; q++) {
        int is_ppv = q < res->n_rec, force = q == res->n_rec;
        for (panel = 0; panel < n_panels && rc == RV_OK; panel++) {
            char base[1200], pwords[1024], flab[1024], sub[1400], dist[64], name[1300];
            char caption[2000];
            const char *files[3];
            FILE *d = NULL, *c = NULL, *l = NULL;
            size_t shown = 0;
            j = q;
            panel_words(s, panel, n_panels, pwords, sizeof pwords, flab, sizeof flab);
            if (is_ppv) {
                pl_num_label(res->rec, res->n_rec, j, dist, sizeof dist);
                snprintf(base, sizeof base, "ppv_vs_k_%sm%s%s", dist, *flab ? "_" : "", flab);
                snprintf(sub, sizeof sub, "PPV at %g m%s%s", res->rec[j], *pwords ? ", " : "",
                         pwords);
            } else {
                snprintf(base, sizeof base, "%s%s%s", force ? "force_vs_k" : "displacement_vs_k",
                         *flab ? "_" : "", flab);
                snprintf(sub, sizeof sub, "%s%s%s",
                         force ? "peak support force of the sleeper next to the voids"
                               : "peak displacement of the unsupported sleepers",
                         *pwords ? ", " : "", pwords);
            }
            snprintf(name, sizeof name, "%s.tsv", base);
            if ((rc = pl_batch_file(b, name, &d, e)))
                break;
            if (is_ppv) {
                snprintf(name, sizeof name, "%s_fit.tsv", base);
                if ((rc = pl_batch_file(b, name, &c, e)))
                    break;
                fputs("x\tfamily_mm_s\tpi95_lo_mm_s\tpi95_hi_mm_s\n", c);
            }
            if ((rc = open_labels(b, base, sub, &l, e)))
                break;
            put_label(l, "xlabel", xl);
            put_xstep(l, ax);
            put_label(l, "ylabel", is_ppv ? "PPV [mm/s]"
                                   : force ? "peak support force per rail seat [kN]"
                                           : "peak sleeper displacement [mm]");
            fprintf(d, "x\t%s\n", is_ppv ? "ppv_mm_s" : force ? "force_kN" : "displacement_mm");
            for (series = 0; series < n_series; series++) {
                size_t g = series * n_panels + panel;
                char words[600];
                size_t rows = 0;
                if (series)
                    fputs("\n\n", d);
                for (r = 0; r < s->n_runs; r++) {
                    double y;
                    if (group_of(s, r) != g)
                        continue;
                    rows++;
                    y = is_ppv ? res->ppv[r * res->n_rec + j]
                        : force ? res->peak_force[r] / 1e3 : res->peak_disp[r] * 1e3;
                    put_num(d, shown_value(s, r, xa));
                    fputc('\t', d);
                    put_num(d, y);
                    fputc('\n', d);
                    shown += !isnan(y);
                }
                /* An empty block would merge with the blank lines around
                   it, and gnuplot would number the blocks after it one
                   less: a row of nothing keeps it. */
                if (!rows)
                    fputs("NA\tNA\n", d);
                series_words(s, series, words, sizeof words);
                put_label(l, "series", words);
                if (is_ppv) {
                    const pl_fit *fit = fits[g * res->n_rec + j];
                    int m, best = -1;
                    for (m = 0; m < PL_N_MODELS && fitted[g * res->n_rec + j]; m++)
                        if (fit[m].best)
                            best = m;
                    if (series)
                        fputs("\n\n", c);
                    if (best >= 0) {
                        /* The curve sampled over the data's range. */
                        int k;
                        for (k = 0; k <= 40; k++) {
                            double x = fit[best].x_min +
                                       (fit[best].x_max - fit[best].x_min) * k / 40.0;
                            double lo = NAN, hi = NAN;
                            /* the family's 95 % prediction band, where one
                               can be given (a residual degree of freedom) */
                            if (pl_fit_interval(&fit[best], x, 0.95, &lo, &hi) != RV_OK)
                                lo = hi = NAN;
                            put_num(c, x * to_si * scale);
                            fputc('\t', c);
                            put_num(c, pl_fit_eval(&fit[best], x));
                            fputc('\t', c);
                            put_num(c, lo);
                            fputc('\t', c);
                            put_num(c, hi);
                            fputc('\n', c);
                        }
                        snprintf(words, sizeof words, "%s", pl_model_name(best));
                        put_label(l, "fit", words);
                    } else {
                        fputs("NA\tNA\tNA\tNA\n", c);
                    }
                }
            }
            if ((rc = close_all(b, &d, &c, &l, e)))
                break;
            snprintf(name, sizeof name, "%s.tsv", base);
            files[0] = name;
            {
                char fitn[1300], labn[1300];
                snprintf(fitn, sizeof fitn, "%s_fit.tsv", base);
                snprintf(labn, sizeof labn, "%s_labels.tsv", base);
                files[1] = labn;
                files[2] = fitn;
                if (!shown) {
                    rc = omit(b, base, files, is_ppv ? 3 : 2,
                              "no run of this condition finished: nothing to draw", e);
                    continue;
                }
                snprintf(caption, sizeof caption, "%s against %s%s", sub, xl,
                         is_ppv ? ", with the table's model family fitted to each condition and its "
                                  "95 % prediction band" : "");
                if (is_ppv) {
                    const char *args[] = {name, fitn, labn, base};
                    rc = draw(b, "ppv_vs_k.gp", args, 4, base, caption, e);
                } else {
                    const char *args[] = {name, labn, base};
                    rc = draw(b, "vs_swept.gp", args, 3, base, caption, e);
                }
            }
        }
    }
    return rc;
}

/*
 * Force, displacement and PPV at the first receiver against swept path A:
 * a figure per value of the regression's x (a panel), a line per
 * combination of the other swept paths.
 */
static int fig_vs_axis(const pl_sweep *s, const pl_results *res, size_t A, pl_batch *b,
                       rv_err *e)
{
    const pl_axis *ax = &s->axes[A];
    size_t np = (s->x_axis >= 0 && (size_t)s->x_axis != A) ? s->axes[s->x_axis].n : 1;
    size_t panel, r, a, q;
    int rc = RV_OK, mask[PL_MAX_PATHS] = {0};
    size_t *key = malloc((s->n_runs + 1) * sizeof *key);
    size_t *first = malloc((s->n_runs + 1) * sizeof *first);
    if (!key || !first) {
        free(key);
        free(first);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (a = 0; a < s->n_axes; a++)
        mask[a] = a != A && (np == 1 || a != (size_t)s->x_axis);
    for (q = 0; q < 3 && rc == RV_OK; q++) {
        static const char *const qname[] = {"force", "displacement", "ppv"};
        if (q == 2 && res->n_rec == 0)
            break;
        for (panel = 0; panel < np && rc == RV_OK; panel++) {
            char base[1200], lab[256], flab[256], sub[800], xl[400], pw[600], name[1300];
            char labn[1300], caption[1600], ylab[128];
            const char *files[2];
            FILE *d = NULL, *l = NULL;
            size_t n_lines = 0, line, shown = 0;
            lab[0] = pw[0] = '\0';
            if (np > 1) {
                snprintf(lab, sizeof lab, "%s=%s", short_path(s->axes[s->x_axis].path),
                         s->axes[s->x_axis].label[panel]);
                value_words(&s->axes[s->x_axis], panel, pw, sizeof pw);
            }
            file_label(lab, flab, sizeof flab);
            snprintf(base, sizeof base, "%s_vs_%s%s%s", qname[q], short_path(ax->path),
                     *flab ? "_" : "", flab);
            /* A line is a combination of the other paths' values. */
            for (r = 0; r < s->n_runs; r++) {
                size_t k = 0, l2;
                if (np > 1 && pl_sweep_index(s, r, (size_t)s->x_axis) != panel) {
                    key[r] = (size_t)-1;
                    continue;
                }
                for (a = 0; a < s->n_axes; a++)
                    if (mask[a])
                        k = k * s->axes[a].n + pl_sweep_index(s, r, a);
                for (l2 = 0; l2 < n_lines && key[first[l2]] != k; l2++)
                    ;
                if (l2 == n_lines)
                    first[n_lines++] = r;
                key[r] = k;
            }
            if (q == 2)
                snprintf(ylab, sizeof ylab, "PPV at %g m [mm/s]", res->rec[0]);
            else
                snprintf(ylab, sizeof ylab, "%s", q == 0 ? "peak support force per rail seat [kN]"
                                                         : "peak sleeper displacement [mm]");
            if (q == 2)
                snprintf(sub, sizeof sub, "PPV at %g m%s%s", res->rec[0], *pw ? ", " : "", pw);
            else
                snprintf(sub, sizeof sub, "%s%s%s", q == 0 ? "peak support force"
                                                    : "peak sleeper displacement",
                         *pw ? ", " : "", pw);
            snprintf(name, sizeof name, "%s.tsv", base);
            if ((rc = pl_batch_file(b, name, &d, e)) || (rc = open_labels(b, base, sub, &l, e)))
                break;
            axis_words(ax, xl, sizeof xl);
            put_label(l, "xlabel", xl);
            put_xstep(l, ax);
            put_label(l, "ylabel", ylab);
            fputs("x\ty\n", d);
            for (line = 0; line < n_lines; line++) {
                char words[1024];
                if (line)
                    fputs("\n\n", d);
                for (r = 0; r < s->n_runs; r++) {
                    double y;
                    if (key[r] != key[first[line]])
                        continue;
                    y = q == 0 ? res->peak_force[r] / 1e3
                        : q == 1 ? res->peak_disp[r] * 1e3 : res->ppv[r * res->n_rec];
                    put_num(d, shown_value(s, r, A));
                    fputc('\t', d);
                    put_num(d, y);
                    fputc('\n', d);
                    shown += !isnan(y);
                }
                pl_run_words(s, first[line], mask, words, sizeof words);
                put_label(l, "series", *words ? words : "runs");
            }
            if ((rc = close_all(b, &d, NULL, &l, e)))
                break;
            snprintf(labn, sizeof labn, "%s_labels.tsv", base);
            files[0] = name;
            files[1] = labn;
            if (!shown) {
                rc = omit(b, base, files, 2, "no run finished: nothing to draw", e);
                continue;
            }
            snprintf(caption, sizeof caption, "%s against %s", sub, xl);
            {
                const char *args[] = {name, labn, base};
                rc = draw(b, "vs_swept.gp", args, 3, base, caption, e);
            }
        }
    }
    free(key);
    free(first);
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/*
 * PPV against distance: up to six runs a line each; more, a line per
 * condition — the value of the first grouping path, and the ground stage
 * when both ran — through the median of its runs with a band from their
 * least to their largest PPV.
 */
static int fig_ppv_vs_distance(const pl_sweep *s, const pl_results *res, pl_batch *b,
                               rv_err *e)
{
    static const char base[] = "ppv_vs_distance";
    int mask[PL_MAX_PATHS] = {0}, rc, per_run = s->n_runs <= 6;
    size_t a, r, j, c, n_cond = 0, most = 0, shown = 0;
    size_t *cond = malloc((s->n_runs + 1) * sizeof *cond);
    size_t *first = malloc((s->n_runs + 1) * sizeof *first);
    double *v = malloc((s->n_runs + 1) * sizeof *v);
    FILE *d = NULL, *l = NULL;
    char sub[200];
    const char *files[] = {"ppv_vs_distance.tsv", "ppv_vs_distance_labels.tsv"};
    if (!cond || !first || !v) {
        free(cond);
        free(first);
        free(v);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (a = 0; a < s->n_axes; a++)
        mask[a] = per_run || strcmp(s->axes[a].path, "ground.model") == 0 ||
                  (s->n_group_by && (size_t)s->group_by[0] == a);
    for (r = 0; r < s->n_runs; r++) {
        size_t k = 0, l2;
        for (a = 0; a < s->n_axes; a++)
            if (mask[a])
                k = k * s->axes[a].n + pl_sweep_index(s, r, a);
        cond[r] = k;
        for (l2 = 0; l2 < n_cond && cond[first[l2]] != k; l2++)
            ;
        if (l2 == n_cond)
            first[n_cond++] = r;
    }
    snprintf(sub, sizeof sub, "PPV against distance (%zu runs%s)", s->n_runs,
             per_run ? "" : "; lines: the median of each condition's runs, bands: their "
                            "least to largest");
    rc = pl_batch_file(b, files[0], &d, e);
    if (rc == RV_OK)
        rc = open_labels(b, base, sub, &l, e);
    if (rc == RV_OK) {
        put_label(l, "xlabel", "distance from the track centreline [m]");
        put_label(l, "ylabel", "PPV [mm/s]");
        fputs("distance_m\tppv_median_mm_s\tppv_min_mm_s\tppv_max_mm_s\truns\n", d);
    }
    for (c = 0; c < n_cond && rc == RV_OK; c++) {
        char words[1024], legend[1200];
        size_t n = 0;
        if (c)
            fputs("\n\n", d);
        for (j = 0; j < res->n_rec; j++) {
            n = 0;
            for (r = 0; r < s->n_runs; r++)
                if (cond[r] == cond[first[c]] && !isnan(res->ppv[r * res->n_rec + j]))
                    v[n++] = res->ppv[r * res->n_rec + j];
            if (n == 0) {
                put_num(d, res->rec[j]);
                fputs("\tNA\tNA\tNA\t0\n", d);
                continue;
            }
            qsort(v, n, sizeof *v, cmp_double);
            put_num(d, res->rec[j]);
            pl_put_num(d, n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
            pl_put_num(d, v[0]);
            pl_put_num(d, v[n - 1]);
            fprintf(d, "\t%zu\n", n);
            shown += n;
            if (n > most)
                most = n;
        }
        pl_run_words(s, first[c], mask, words, sizeof words);
        if (!*words)
            snprintf(words, sizeof words, "all runs");
        if (per_run || n <= 1)
            snprintf(legend, sizeof legend, "%s", words);
        else
            snprintf(legend, sizeof legend, "%s (%zu runs)", words, n);
        put_label(l, "series", legend);
    }
    free(cond);
    free(first);
    free(v);
    if (rc == RV_OK)
        rc = close_all(b, &d, NULL, &l, e);
    else
        close_all(b, &d, NULL, &l, e);
    if (rc)
        return rc;
    if (!shown)
        return omit(b, base, files, 2, "no run finished: nothing to draw", e);
    {
        const char *args[] = {files[0], files[1], base};
        return draw(b, "ppv_vs_distance.gp", args, 3, base,
                    per_run ? "PPV against distance from the track, a line per run"
                            : "PPV against distance from the track: the median of each "
                              "condition's runs, with the band from their least to largest PPV",
                    e);
    }
}

/* The receivers of a history: its vertical channels (vz_<d>), in order. */
static size_t vertical_channels(const pl_history *h, size_t *ch, size_t max)
{
    size_t c, n = 0;
    for (c = 0; c < h->n_ch && n < max; c++)
        if (strncmp(h->name[c], "vz_", 3) == 0)
            ch[n++] = c;
    return n;
}

#define MAX_PANELS 8
/* Samples a history figure shows at most: longer ones keep each block's
   extreme value (a peak stays a peak). */
#define MAX_ROWS 6000

/*
 * Run r's velocity at each receiver with its running RMS (1 s), and its
 * one-third-octave spectrum per receiver (the largest 1 s RMS of each
 * band, dB re 1e-9 m/s): velocity_runNNNN and bands_runNNNN.
 */
static int fig_run(const pl_sweep *s, size_t r, pl_batch *b, rv_err *e)
{
    pl_history h;
    char path[4200], base[64], bbase[64], name[96], labn[96], bname[96], blabn[96];
    char words[1200], sub[1400];
    size_t ch[MAX_PANELS], n_ch, k, i, stride, nb = 0;
    pl_metric_row *rows = NULL;
    double *bl = NULL, *fc = NULL, *rms = NULL;
    int mask[PL_MAX_PATHS], rc;
    FILE *f = NULL, *l = NULL;
    memset(&h, 0, sizeof h);
    for (k = 0; k < PL_MAX_PATHS; k++)
        mask[k] = 1;
    pl_folder_run_path(b->f, r, "velocity.tsv", path, sizeof path);
    if ((rc = pl_folder_read_run(b->f, r, "velocity.tsv", &f, e)))
        return rc;
    rc = pl_history_read(f, path, &h, e);
    fclose(f);
    f = NULL;
    if (rc)
        return rc;
    n_ch = vertical_channels(&h, ch, MAX_PANELS);
    snprintf(base, sizeof base, "velocity_run%04zu", r + 1);
    snprintf(bbase, sizeof bbase, "bands_run%04zu", r + 1);
    pl_run_words(s, r, mask, words, sizeof words);
    if (n_ch == 0 || h.n_t == 0) {
        pl_history_free(&h);
        if ((rc = pl_batch_omit(b, base, "the run's velocity history has no vertical "
                                "channel", e)))
            return rc;
        return pl_batch_omit(b, bbase, "the run's velocity history has no vertical channel", e);
    }
    rms = malloc(n_ch * h.n_t * sizeof *rms);
    if (!rms) {
        pl_history_free(&h);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (k = 0; k < n_ch; k++)
        rv_running_rms_series(h.v + ch[k] * h.n_t, h.n_t, h.dt, 1.0, rms + k * h.n_t);
    snprintf(name, sizeof name, "%s.tsv", base);
    snprintf(labn, sizeof labn, "%s_labels.tsv", base);
    snprintf(sub, sizeof sub, "run %zu: %s", r + 1, words);
    rc = pl_batch_file(b, name, &f, e);
    if (rc == RV_OK)
        rc = open_labels(b, base, sub, &l, e);
    if (rc == RV_OK) {
        put_label(l, "xlabel", "time [s]");
        put_label(l, "ylabel", "velocity [mm/s]");
        fputs("t_s", f);
        for (k = 0; k < n_ch; k++) {
            const char *dname = h.name[ch[k]] + 3;
            char leg[128];
            fprintf(f, "\tv_%s_mm_s\trms_1s_%s_mm_s", dname, dname);
            snprintf(leg, sizeof leg, "%s m", dname);
            put_label(l, "series", leg);
        }
        fputc('\n', f);
        stride = (h.n_t + MAX_ROWS - 1) / MAX_ROWS;
        for (i = 0; i < h.n_t; i += stride) {
            size_t end = i + stride < h.n_t ? i + stride : h.n_t, m;
            put_num(f, (double)i * h.dt);
            for (k = 0; k < n_ch; k++) {
                const double *x = h.v + ch[k] * h.n_t;
                size_t at = i;
                for (m = i; m < end; m++)
                    if (fabs(x[m]) > fabs(x[at]))
                        at = m;
                pl_put_num(f, x[at] * 1e3);
                pl_put_num(f, rms[k * h.n_t + end - 1] * 1e3);
            }
            fputc('\n', f);
        }
        rc = close_all(b, &f, NULL, &l, e);
    } else {
        close_all(b, &f, NULL, &l, e);
    }
    free(rms);
    if (rc == RV_OK) {
        const char *args[] = {name, labn, base};
        char caption[1400];
        snprintf(caption, sizeof caption, "Vertical velocity at each receiver with its "
                 "running RMS over 1 s, run %zu (%s)", r + 1, words);
        rc = draw(b, "velocity.gp", args, 3, base, caption, e);
    }
    /* The band levels of rv_metrics, as metrics.tsv's band_max_Hz used. */
    if (rc == RV_OK)
        rc = pl_metrics_compute(&h, 1e-9, &rows, &bl, &fc, &nb, e);
    snprintf(bname, sizeof bname, "%s.tsv", bbase);
    snprintf(blabn, sizeof blabn, "%s_labels.tsv", bbase);
    if (rc == RV_OK && nb == 0) {
        rc = pl_batch_omit(b, bbase, "the history is too short or too coarse for a "
                           "one-third-octave band", e);
    } else if (rc == RV_OK) {
        size_t shown = 0;
        snprintf(sub, sizeof sub, "run %zu: %s; one-third-octave bands", r + 1, words);
        rc = pl_batch_file(b, bname, &f, e);
        if (rc == RV_OK)
            rc = open_labels(b, bbase, sub, &l, e);
        if (rc == RV_OK) {
            put_label(l, "xlabel", "band centre frequency [Hz]");
            put_label(l, "ylabel", "vertical velocity level, largest 1 s RMS [dB re 1e-9 m/s]");
            fputs("f_c_Hz", f);
            for (k = 0; k < n_ch; k++) {
                char leg[128];
                fprintf(f, "\tL_%s_dB", h.name[ch[k]] + 3);
                snprintf(leg, sizeof leg, "%s m", h.name[ch[k]] + 3);
                put_label(l, "series", leg);
            }
            fputc('\n', f);
            for (i = 0; i < nb; i++) {
                put_num(f, fc[i]);
                for (k = 0; k < n_ch; k++) {
                    /* A channel's levels are nb + 1 apart (pl_metrics_compute). */
                    double v = bl[ch[k] * (nb + 1) + i];
                    pl_put_num(f, isfinite(v) ? v : NAN);
                    shown += isfinite(v) != 0;
                }
                fputc('\n', f);
            }
            rc = close_all(b, &f, NULL, &l, e);
        } else {
            close_all(b, &f, NULL, &l, e);
        }
        if (rc == RV_OK && !shown) {
            const char *files[] = {bname, blabn};
            rc = omit(b, bbase, files, 2, "the velocity is zero in every band", e);
        } else if (rc == RV_OK) {
            const char *args[] = {bname, blabn, bbase};
            char caption[1400];
            snprintf(caption, sizeof caption, "One-third-octave spectrum of the vertical "
                     "velocity at each receiver (largest 1 s RMS per band, dB re 1e-9 m/s), "
                     "run %zu (%s)", r + 1, words);
            rc = draw(b, "bands.gp", args, 3, bbase, caption, e);
        }
    }
    free(rows);
    free(bl);
    free(fc);
    pl_history_free(&h);
    return rc;
}

/* The figure scripts' folder: $RAILVIB_PLOTS; else, beside the programs'
   folder, share/railvib/plots (where make install puts them: PREFIX/bin
   and PREFIX/share) or plots (a source tree's bin/).  The installed one
   comes first: PREFIX/plots is nothing of railvib's when PREFIX is a home
   folder.  A folder counts when it holds common.gp, which every script
   loads, so that an unrelated plots/ is not taken. */
static int scripts_dir(char *buf, size_t size, rv_err *e)
{
    static const char *const beside[] = {"../share/railvib/plots", "../plots"};
    const char *env = getenv("RAILVIB_PLOTS");
    char bindir[4096], probe[4200], marker[4300], *real;
    size_t i;
    int rc;
    if (env && *env) {
        snprintf(probe, sizeof probe, "%s", env);
    } else {
        if ((rc = pl_bindir(bindir, sizeof bindir, e)))
            return rc;
        for (i = 0; i < sizeof beside / sizeof beside[0]; i++) {
            snprintf(probe, sizeof probe, "%s/%s", bindir, beside[i]);
            snprintf(marker, sizeof marker, "%s/common.gp", probe);
            if (access(marker, R_OK) == 0)
                break;
        }
        if (i == sizeof beside / sizeof beside[0])
            return rv_fail(e, RV_EIO, "the figure scripts are neither in %s/%s nor in %s/%s "
                           "(no common.gp): install railvib (make install) or set "
                           "RAILVIB_PLOTS to its plots folder", bindir, beside[0], bindir,
                           beside[1]);
    }
    if (!(real = realpath(probe, NULL)))
        return rv_fail(e, RV_EIO, "%s: the figure scripts' folder: %s (set RAILVIB_PLOTS "
                       "to railvib's plots folder)", probe, strerror(errno));
    if (strlen(real) >= size) {
        free(real);
        return rv_fail(e, RV_EIO, "the figure scripts' folder's name is too long");
    }
    memcpy(buf, real, strlen(real) + 1);
    free(real);
    return RV_OK;
}

/* The batch's title, stamp and scripts folder, for its figures. */
static int figures_setup(const pl_sweep *s, pl_batch *b, const char *title, rv_err *e)
{
    const rv_node *n = rv_tree_get(s->base, "name");
    snprintf(b->title, sizeof b->title, "%s", title);
    snprintf(b->stamp, sizeof b->stamp, "railvib %s · %.500s", RV_VERSION,
             n && n->kind == RV_NODE_SCALAR ? n->text : "sweep");
    return scripts_dir(b->scripts, sizeof b->scripts, e);
}

/* A line of a TSV split at its tabs (in place); the fields' count. */
static size_t split_tabs(char *line, char **field, size_t max)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    while (n < max) {
        field[n++] = line;
        line = strchr(line, '\t');
        if (!line)
            break;
        *line++ = '\0';
    }
    return n;
}

/* Copy DIR/src to plots/dst (once a batch), criteria's text as labels. */
/* A table to read: one the batch is writing (levels.tsv, criteria.tsv:
   not in DIR until the commit), else DIR's file.  *text is what to free
   after fclose. */
static FILE *open_table(pl_batch *b, const char *name, char **text)
{
    size_t len;
    rv_err absent;
    rv_err_clear(&absent);
    *text = NULL;
    if (pl_batch_read(b, name, 1u << 28, text, &len, &absent) == RV_OK)
        return fmemopen(*text, len ? len : 1, "r");
    return pl_fopen_regular(b->f->fd, name);
}

static int copy_table(pl_batch *b, const char *src, const char *dst, int labels, rv_err *e)
{
    char line[8192], *text;
    FILE *in, *out;
    size_t i;
    int rc;
    for (i = 0; i < b->n_plots; i++)
        if (strcmp(b->plots[i], dst) == 0)
            return RV_OK;
    if (!(in = open_table(b, src, &text))) {
        free(text);
        return rv_fail(e, RV_EIO, "%s/%s: cannot read: %s", b->f->path, src, strerror(errno));
    }
    if ((rc = pl_batch_file(b, dst, &out, e))) {
        fclose(in);
        free(text);
        return rc;
    }
    while (fgets(line, sizeof line, in)) {
        const unsigned char *p = (const unsigned char *)line;
        /* A quote as 0x01, a backslash as 0x02, as in every labels file
           (plots/common.gp). */
        for (; *p; p++)
            fputc(!labels ? *p : *p == '"' ? 0x01 : *p == '\\' ? 0x02 : *p, out);
    }
    fclose(in);
    free(text);
    return pl_batch_close(b, &out, e);
}

int pl_plot_levels(pl_batch *b, const char *metric, const char *levels, const char *criteria,
                   rv_err *e)
{
    char base[300], line[8192], *field[64], sub[400], labn[400], *text;
    size_t n, col = (size_t)-1, i, points = 0, lines = 0;
    FILE *f, *l = NULL;
    int rc;
    /* A column name that is also a file name and a plain argument. */
    if (!*metric || strlen(metric) > 200 || strspn(metric, "abcdefghijklmnopqrstuvwxyz"
                                                       "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                       "0123456789_.-") != strlen(metric) ||
        *metric == '.' || *metric == '-')
        return rv_fail(e, RV_EIO, "%s: internal: not a metric name", metric);
    snprintf(base, sizeof base, "level_vs_distance_%s", metric);
    /* Anything to draw: a finite value of the metric, a criterion for it. */
    if (!(f = open_table(b, levels, &text))) {
        free(text);
        return rv_fail(e, RV_EIO, "%s/%s: cannot read: %s", b->f->path, levels,
                       strerror(errno));
    }
    if (fgets(line, sizeof line, f)) {
        n = split_tabs(line, field, 64);
        for (i = 0; i < n; i++)
            if (strcmp(field[i], metric) == 0)
                col = i;
    }
    while (col != (size_t)-1 && fgets(line, sizeof line, f)) {
        double v;
        char *end;
        n = split_tabs(line, field, 64);
        if (col < n) {
            v = strtod(field[col], &end);
            points += end != field[col] && isfinite(v);
        }
    }
    fclose(f);
    free(text);
    if ((f = open_table(b, criteria, &text))) {
        while (fgets(line, sizeof line, f))
            lines += split_tabs(line, field, 64) >= 2 && strcmp(field[1], metric) == 0;
        fclose(f);
    }
    free(text);
    if (!points)
        return pl_batch_omit(b, base, col == (size_t)-1 ? "levels.tsv has no column for this "
                             "level" : "no run has a value of this level", e);
    if ((rc = copy_table(b, levels, "levels.tsv", 0, e)) ||
        (rc = copy_table(b, criteria, "criteria.tsv", 1, e)))
        return rc;
    {
        /* The levels the assessment writes, in words (another is named by
           its column). */
        static const struct {
            const char *metric, *words, *axis;
        } w[] = {
            {"ppv_mm_s", "PPV", "PPV [mm/s]"},
            {"vdb_max_1s", "velocity level (largest 1 s RMS)",
             "velocity level, largest 1 s RMS [VdB re 1 µin/s]"},
            {"kbf_max", "KB_F,max (DIN 4150-2)", "KB_F,max [mm/s]"},
            {"kbftr_day", "KB_FTr by day (DIN 4150-2)", "KB_FTr, day [mm/s]"},
            {"kbftr_night", "KB_FTr by night (DIN 4150-2)", "KB_FTr, night [mm/s]"},
            {"vdv_day_m_s175", "VDV by day (BS 6472-1)", "VDV, day [m/s^1.75]"},
            {"vdv_night_m_s175", "VDV by night (BS 6472-1)", "VDV, night [m/s^1.75]"},
            {"ppv_comp_mm_s", "PPV of the largest component (buildings)",
             "PPV, largest component [mm/s]"},
            {"ppv_h_mm_s", "PPV of the largest horizontal component (DIN 4150-3 Table 4)",
             "PPV, largest horizontal component [mm/s]"}};
        const char *words = metric, *axis = NULL;
        for (i = 0; i < sizeof w / sizeof w[0]; i++)
            if (strcmp(metric, w[i].metric) == 0) {
                words = w[i].words;
                axis = w[i].axis;
            }
        snprintf(sub, sizeof sub, "%s against distance%s", words,
                 lines ? ", with the chosen criteria as lines" : " (no criterion chosen for it)");
        if ((rc = open_labels(b, base, sub, &l, e)))
            return rc;
        if (axis)
            put_label(l, "ylabel", axis);
        if ((rc = pl_batch_close(b, &l, e)))
            return rc;
    }
    snprintf(labn, sizeof labn, "%s_labels.tsv", base);
    {
        const char *args[] = {"levels.tsv", "criteria.tsv", metric, base, labn};
        char caption[600];
        snprintf(caption, sizeof caption, "%s (every run and receiver)", sub);
        return draw(b, "level_vs_distance.gp", args, 5, base, caption, e);
    }
}

size_t pl_write_steps(const pl_sweep *s)
{
    size_t a, n = 6;   /* tables, PPV against distance, two runs, assessment, report */
    for (a = 0; a < s->n_axes; a++)
        n += s->axes[a].numeric && (int)a != s->x_axis;
    return n + (s->x_axis >= 0);
}

/* One step of pl_write_outputs done, and what comes next. */
static void step(pl_batch *b, const char *next)
{
    rv_progress_add(b->progress, 1.0);
    rv_progress_detail(b->progress, next);
}

int pl_write_outputs(const pl_sweep *s, const pl_results *res, pl_batch *b,
                     const pl_run_status *st, const char *title, rv_err *e)
{
    size_t ng = n_groups(s), nfit = ng * (res->n_rec ? res->n_rec : 1);
    pl_fit (*fits)[PL_N_MODELS] = calloc(nfit, sizeof *fits);
    int *fitted = calloc(nfit, sizeof *fitted);
    FILE *runs, *tsv, *md, *att;
    pl_family fam;
    int rc;
    if (!fits || !fitted) {
        free(fits);
        free(fitted);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    rv_progress_detail(b->progress, "tables");
    rc = figures_setup(s, b, title, e);
    if (rc == RV_OK)
        rc = pl_batch_table(b, "runs.tsv", &runs, e);
    if (rc == RV_OK)
        write_runs(s, res, runs);
    if (rc == RV_OK && res->n_signals)
        rc = pl_detector_write(s, res->signals, res->has_signals, b, e);
    if (rc == RV_OK && res->n_power)
        rc = pl_power_write(s, res->power, res->has_power, b, e);
    if (rc == RV_OK && res->n_sound)
        rc = pl_sound_write(s, res->sound, res->has_sound, b, e);
    if (rc == RV_OK && res->metrics && res->n_rec) {
        FILE *met;
        if ((rc = pl_batch_table(b, "metrics.tsv", &met, e)) == RV_OK)
            write_metrics(s, res, met);
    }
    if (rc == RV_OK && res->n_rec > 0 && s->x_axis >= 0) {
        rc = fit_groups(s, res, fits, fitted, &fam, e);
        if (rc == RV_OK && (rc = pl_batch_table(b, "regression.tsv", &tsv, e)) == RV_OK &&
            (rc = pl_batch_table(b, "regression.md", &md, e)) == RV_OK &&
            (rc = pl_batch_table(b, "attenuation.tsv", &att, e)) == RV_OK &&
            write_regression(s, res, fits, fitted, &fam, tsv, md, att, title) != RV_OK)
            rc = rv_fail(e, RV_EIO, "out of memory");
    } else if (rc == RV_OK && res->n_rec > 0) {
        /* No regression x swept (a speed sweep): the attenuation of each
           condition — each run here — is still a table; its Markdown has
           no regression.md to go in and is discarded. */
        char *text = NULL;
        size_t len = 0;
        FILE *sink = open_memstream(&text, &len);
        if (!sink)
            rc = rv_fail(e, RV_EIO, "out of memory");
        if (rc == RV_OK && (rc = pl_batch_table(b, "attenuation.tsv", &att, e)) == RV_OK &&
            write_attenuation(s, res, att, sink) != RV_OK)
            rc = rv_fail(e, RV_EIO, "out of memory");
        if (sink)
            fclose(sink);
        free(text);
    }
    step(b, "figures against the regression's x");
    if (rc == RV_OK && res->n_rec > 0 && s->x_axis >= 0)
        rc = fig_vs_x(s, res, fits, fitted, b, e);
    if (s->x_axis >= 0)
        step(b, "PPV against distance");
    if (rc == RV_OK && res->n_rec > 0)
        rc = fig_ppv_vs_distance(s, res, b, e);
    step(b, "figures against the swept paths");
    /* Force, displacement and PPV against every other numeric swept path;
       not for a comparison of named runs (a sweep over `name`, rows that
       change several keys at once), where no one path orders the runs. */
    {
        size_t a;
        int named = 0;
        for (a = 0; a < s->n_axes; a++)
            named |= strcmp(s->axes[a].path, "name") == 0;
        for (a = 0; a < s->n_axes && rc == RV_OK; a++)
            if (s->axes[a].numeric && (int)a != s->x_axis) {
                if (!named)
                    rc = fig_vs_axis(s, res, a, b, e);
                rv_progress_add(b->progress, 1.0);
            }
    }
    rv_progress_detail(b->progress, "velocity and spectra of two runs");
    /* Velocity and spectra: the first run and the one with the largest PPV. */
    if (rc == RV_OK && res->n_rec > 0) {
        size_t r, best = (size_t)-1, first = (size_t)-1;
        for (r = 0; r < s->n_runs; r++) {
            /* a run without a ground stage has no velocity history */
            if (st[r].state == PL_RUN_FAILED || !res->stage[r] || !res->stage[r]->program)
                continue;
            if (first == (size_t)-1)
                first = r;
            if (best == (size_t)-1 || res->ppv[r * res->n_rec] > res->ppv[best * res->n_rec])
                best = r;
        }
        if (first != (size_t)-1)
            rc = fig_run(s, first, b, e);
        rv_progress_add(b->progress, 1.0);
        if (rc == RV_OK && best != (size_t)-1 && best != first)
            rc = fig_run(s, best, b, e);
        rv_progress_add(b->progress, 1.0);
    } else {
        rv_progress_add(b->progress, 2.0);
    }
    rv_progress_detail(b->progress, "assessment");
    if (rc == RV_OK && res->n_rec > 0)
        rc = pl_assess_write(s, res, b, st, title, e);
    step(b, "report");
    /* Last: the report gathers the tables and plots above. */
    if (rc == RV_OK && (res->n_rec > 0 || res->n_signals || res->n_power || res->n_sound))
        rc = pl_report_write(s, res, b, title, e);
    step(b, NULL);
    free(fits);
    free(fitted);
    return rc;
}

/* ---- for the figures and tables of other modules (pl_detector.c, pl_power.c) ---- */

void pl_put_swept(FILE *f, const pl_sweep *s, size_t r)
{
    size_t a;
    for (a = 0; a < s->n_axes; a++) {
        fputc('\t', f);
        put_swept_value(f, s, r, a);
    }
}

void pl_axis_words(const pl_axis *ax, char *buf, size_t size)
{
    axis_words(ax, buf, size);
}

double pl_axis_scale(const pl_axis *ax)
{
    double scale;
    show_unit(ax, 0.0, &scale);
    return scale;
}

void pl_fig_label(FILE *f, const char *key, const char *text)
{
    put_label(f, key, text);
}

int pl_fig_labels(pl_batch *b, const char *base, const char *subtitle, FILE **f, rv_err *e)
{
    return open_labels(b, base, subtitle, f, e);
}

int pl_fig_close(pl_batch *b, FILE **d, FILE **l, rv_err *e)
{
    return close_all(b, d, NULL, l, e);
}

int pl_fig_omit(pl_batch *b, const char *base, const char *const *files, size_t n,
                const char *reason, rv_err *e)
{
    return omit(b, base, files, n, reason, e);
}

int pl_fig_draw(pl_batch *b, const char *script, const char *const *args, size_t n_args,
                const char *base, const char *caption, rv_err *e)
{
    return draw(b, script, args, n_args, base, caption, e);
}
