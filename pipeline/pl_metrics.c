#include "pl_metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pl_table.h"
#include "rv_fmt.h"
#include "rv_metrics.h"
#include "rv_units.h"

void pl_history_free(pl_history *h)
{
    size_t i;
    if (!h)
        return;
    for (i = 0; i < h->n_ch && h->name; i++)
        free(h->name[i]);
    free(h->name);
    free(h->v);
    memset(h, 0, sizeof *h);
}

int pl_history_read(FILE *f, const char *name, pl_history *h, rv_err *e)
{
    char *line = NULL, **fields = NULL;
    size_t cap = 0, fcap = 0, rows_cap = 0, k;
    double *t = NULL, *rows = NULL;
    long lineno = 0;
    int rc = RV_OK;
    memset(h, 0, sizeof *h);
    while (rc == RV_OK) {
        long nf = pl_read_fields(f, name, &line, &cap, &fields, &fcap, &lineno, e), j;
        if (nf <= 0) {
            rc = nf < 0 ? (e ? e->code : RV_EINPUT) : RV_OK;
            break;
        }
        if (!h->name) {
            if (strcmp(fields[0], "t_s") != 0 || nf < 2) {
                rc = rv_fail(e, RV_EINPUT, "%s:%ld: the header must be t_s and then the "
                             "velocity columns (m/s), tab-separated, as --history writes",
                             name, lineno);
                break;
            }
            h->n_ch = (size_t)nf - 1;
            if (!(h->name = calloc(h->n_ch, sizeof *h->name))) {
                rc = rv_fail(e, RV_EIO, "out of memory");
                break;
            }
            for (j = 1; j < nf && rc == RV_OK; j++)
                if (!(h->name[j - 1] = strdup(fields[j])))
                    rc = rv_fail(e, RV_EIO, "out of memory");
            continue;
        }
        if ((size_t)nf != h->n_ch + 1) {
            rc = rv_fail(e, RV_EINPUT, "%s:%ld: %ld fields, the header has %zu", name, lineno,
                         nf, h->n_ch + 1);
            break;
        }
        if (h->n_t == rows_cap) {
            size_t nc = rows_cap ? 2 * rows_cap : 1024;
            double *nt = realloc(t, nc * sizeof *nt), *nr;
            if (!nt) {
                rc = rv_fail(e, RV_EIO, "out of memory");
                break;
            }
            t = nt;
            if (!(nr = realloc(rows, nc * h->n_ch * sizeof *nr))) {
                rc = rv_fail(e, RV_EIO, "out of memory");
                break;
            }
            rows = nr;
            rows_cap = nc;
        }
        for (j = 0; j < nf; j++) {
            double x;
            if (rv_parse_number(fields[j], &x) != 0) {
                rc = rv_fail(e, RV_EINPUT, "%s:%ld: field %ld (\"%.40s\") is not a finite "
                             "number", name, lineno, j + 1, fields[j]);
                break;
            }
            if (j == 0)
                t[h->n_t] = x;
            else
                rows[h->n_t * h->n_ch + (size_t)(j - 1)] = x;
        }
        if (rc == RV_OK)
            h->n_t++;
    }
    if (rc == RV_OK && ferror(f))
        rc = rv_fail(e, RV_EIO, "%s: read error", name);
    if (rc == RV_OK && (!h->name || h->n_t < 2))
        rc = rv_fail(e, RV_EINPUT, "%s: fewer than two rows: not a velocity history", name);
    if (rc == RV_OK) {
        h->dt = (t[h->n_t - 1] - t[0]) / (double)(h->n_t - 1);
        for (k = 1; k < h->n_t && rc == RV_OK; k++)
            if (!(h->dt > 0.0) || fabs(t[k] - t[k - 1] - h->dt) > 1e-6 * h->dt)
                rc = rv_fail(e, RV_EINPUT, "%s: row %zu: the time step is %g s where the "
                             "history's is %g s: the metrics need a constant step", name,
                             k + 1, t[k] - t[k - 1], h->dt);
    }
    if (rc == RV_OK) {
        /* Channel-major, for the metrics. */
        if (!(h->v = malloc(h->n_t * h->n_ch * sizeof *h->v)))
            rc = rv_fail(e, RV_EIO, "out of memory");
        for (k = 0; rc == RV_OK && k < h->n_t; k++) {
            size_t c;
            for (c = 0; c < h->n_ch; c++)
                h->v[c * h->n_t + k] = rows[k * h->n_ch + c];
        }
    }
    free(line);
    free(fields);
    free(t);
    free(rows);
    if (rc)
        pl_history_free(h);
    return rc;
}

#define VDB_REF 2.54e-8   /* 1 µin/s in m/s */
#define MAX_BANDS 40

static double level(double rms, double ref)
{
    return rms > 0.0 ? 20.0 * log10(rms / ref) : -HUGE_VAL;
}

static rv_weighting vdv_weighting(const char *ch)
{
    return strncmp(ch, "vx_", 3) == 0 || strncmp(ch, "vy_", 3) == 0 ? RV_WEIGHT_WD
                                                                    : RV_WEIGHT_WB;
}

const char pl_metrics_columns[] = "ppv_mm_s\tlv_max_1s_dB\tlv_max_fast_dB\tvdb_max_1s\t"
                                  "kbf_max\tvdv_m_s175\tband_max_Hz";

int pl_metrics_compute(const pl_history *h, double ref, pl_metric_row **rows,
                       double **band_levels, double **fc_out, size_t *n_bands, rv_err *e)
{
    double fc[MAX_BANDS], *lev = NULL, *w = malloc(h->n_t * sizeof *w), nyq = 0.5 / h->dt;
    size_t nb = rv_third_octaves(1.0, 250.0, fc, MAX_BANDS), c, b, j;
    pl_metric_row *out = NULL;
    int rc = RV_OK;
    *rows = NULL;
    if (band_levels)
        *band_levels = NULL;
    if (fc_out)
        *fc_out = NULL;
    /* The bands the history resolves: upper edge below Nyquist. */
    while (nb > 0 && fc[nb - 1] * pow(10.0, 0.05) >= nyq)
        nb--;
    lev = malloc((nb + 1) * h->n_ch * sizeof *lev);
    out = malloc(h->n_ch * sizeof *out);
    if (!w || !lev || !out) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (c = 0; c < h->n_ch && rc == RV_OK; c++) {
        const double *v = h->v + c * h->n_t;
        double ppv = 0.0, r1, rf, kbf, vdv = 0.0, best = -HUGE_VAL, band_max = NAN;
        double rms[MAX_BANDS];
        for (j = 0; j < h->n_t; j++)
            ppv = fmax(ppv, fabs(v[j]));
        r1 = rv_running_rms_max(v, h->n_t, h->dt, 1.0);
        rf = rv_exp_rms_max(v, h->n_t, h->dt, 0.125);
        {
            /* One transform for the three. */
            rv_spectrum sp;
            if ((rc = rv_spectrum_of(v, h->n_t, h->dt, &sp, e)) == RV_OK &&
                (rc = rv_weight_s(&sp, RV_WEIGHT_KB, 0, w, e)) == RV_OK &&
                (rc = rv_vdv_s(&sp, vdv_weighting(h->name[c]), &vdv, e)) == RV_OK)
                rc = rv_band_rms_s(&sp, fc, nb, 1.0, rms, e);
            rv_spectrum_free(&sp);
            if (rc)
                break;
        }
        kbf = rv_exp_rms_max(w, h->n_t, h->dt, 0.125);
        for (b = 0; b < nb; b++) {
            lev[c * (nb + 1) + b] = level(rms[b], ref);
            if (rms[b] > best) {
                best = rms[b];
                band_max = fc[b];
            }
        }
        out[c].m[0] = 1e3 * ppv;
        out[c].m[1] = level(r1, ref);
        out[c].m[2] = level(rf, ref);
        out[c].m[3] = level(r1, VDB_REF);
        out[c].m[4] = 1e3 * kbf;
        out[c].m[5] = vdv;
        out[c].m[6] = band_max;
    }
    if (rc == RV_OK && fc_out && !(*fc_out = malloc((nb + 1) * sizeof **fc_out)))
        rc = rv_fail(e, RV_EIO, "out of memory");
    if (rc == RV_OK && fc_out)
        memcpy(*fc_out, fc, nb * sizeof *fc);
done:
    free(w);
    if (rc == RV_OK) {
        *rows = out;
        if (n_bands)
            *n_bands = nb;
        if (band_levels)
            *band_levels = lev;
        else
            free(lev);
    } else {
        free(out);
        free(lev);
        if (fc_out) {
            free(*fc_out);
            *fc_out = NULL;
        }
    }
    return rc;
}

int pl_metrics_write(const pl_history *h, double ref, FILE *out, FILE *bands, rv_err *e)
{
    pl_metric_row *rows;
    double *lev, *fc;
    size_t nb, c, b, j;
    char buf[RV_FMT_NUM];
    int rc = pl_metrics_compute(h, ref, &rows, &lev, &fc, &nb, e);
    if (rc)
        return rc;
    fprintf(out, "channel\t%s\n", pl_metrics_columns);
    for (c = 0; c < h->n_ch; c++) {
        fputs(h->name[c], out);
        for (j = 0; j < PL_N_METRICS; j++)
            fprintf(out, "\t%s", isfinite(rows[c].m[j]) ? rv_fmt_num(rows[c].m[j], buf) : "NA");
        fputc('\n', out);
    }
    if (bands) {
        fputs("f_c_Hz", bands);
        for (c = 0; c < h->n_ch; c++)
            fprintf(bands, "\t%s", h->name[c]);
        fputc('\n', bands);
        for (b = 0; b < nb; b++) {
            fputs(rv_fmt_num(fc[b], buf), bands);
            for (c = 0; c < h->n_ch; c++) {
                double l = lev[c * (nb + 1) + b];
                fprintf(bands, "\t%s", isfinite(l) ? rv_fmt_num(l, buf) : "NA");
            }
            fputc('\n', bands);
        }
    }
    free(rows);
    free(lev);
    free(fc);
    return RV_OK;
}
