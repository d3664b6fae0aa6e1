#include "g3_response.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rv_cache.h"
#include "rv_fmt.h"

#define G3_MADE_BY "ground3d --unit-response"

void g3_response_free(g3_response *r)
{
    if (!r)
        return;
    free(r->key);
    g3_bank_free(&r->bank);
    memset(r, 0, sizeof *r);
}

static void write_header(const g3_response *r, FILE *f)
{
    const g3_bank *b = &r->bank;
    char n1[RV_FMT_NUM];
    fprintf(f, "# format: railvib-green3d 1\n# key: %s\n", r->key);
    fprintf(f, "# dt_s: %s\n", rv_fmt_num(b->w.dt, n1));
    fprintf(f, "# fft_length: %zu\n", b->w.n);
    fprintf(f, "# f_max_Hz: %s\n", rv_fmt_num(b->w.f_max, n1));
    fprintf(f, "# sigma: %s\n", rv_fmt_num(b->w.sigma, n1));
    fprintf(f, "# r_min_m: %s\n", rv_fmt_num(b->w.r_min, n1));
    fprintf(f, "# r_max_m: %s\n", rv_fmt_num(b->w.r_max, n1));
    fprintf(f, "# frequencies: %zu\n# points: %zu\n# bands: %zu\n# wavenumbers: %zu\n",
            b->n_freq, b->n_total, b->n_bands, b->n_k_total);
}

unsigned long long g3_response_hash(const g3_response *r)
{
    char *text = NULL;
    size_t len = 0;
    unsigned long long h = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return 0;
    write_header(r, f);
    if (fclose(f) == 0 && text)
        h = rv_cache_hash(text);
    free(text);
    return h;
}

int g3_response_write(const g3_response *r, FILE *f, rv_err *e)
{
    const g3_bank *b = &r->bank;
    size_t i;
    write_header(r, f);
    rv_cache_data_write(f);
    for (i = 0; i < b->n_freq; i++) {
        const double row[3] = {b->dr[i], b->r_hi[i], (double)b->n_r[i]};
        fwrite(row, sizeof *row, 3, f);
    }
    if (fwrite(b->hz, sizeof *b->hz, b->n_total, f) != b->n_total ||
        fwrite(b->hr, sizeof *b->hr, b->n_total, f) != b->n_total)
        return rv_fail(e, RV_EIO, "cannot write the Green's functions");
    return RV_OK;
}

/* Header fields a reader of the window checks. */
static int read_header(FILE *f, const char *name, g3_response *r, size_t *line, rv_err *e)
{
    g3_bank *b = &r->bank;
    char *fmt = NULL;
    int rc;
    if ((rc = rv_cache_line(f, name, G3_MADE_BY, "format", &fmt, line, e)))
        return rc;
    if (strcmp(fmt, "railvib-green3d 1") != 0)
        rc = rv_fail(e, RV_EINPUT, "%s:1: format '%s' is not 'railvib-green3d 1' (made "
                     "by %s)", name, fmt, G3_MADE_BY);
    free(fmt);
    if (rc || (rc = rv_cache_line(f, name, G3_MADE_BY, "key", &r->key, line, e)) ||
        (rc = rv_cache_num(f, name, G3_MADE_BY, "dt_s", 1, &b->w.dt, line, e)) ||
        (rc = rv_cache_count(f, name, G3_MADE_BY, "fft_length", &b->w.n, line, e)) ||
        (rc = rv_cache_num(f, name, G3_MADE_BY, "f_max_Hz", 1, &b->w.f_max, line, e)) ||
        (rc = rv_cache_num(f, name, G3_MADE_BY, "sigma", 0, &b->w.sigma, line, e)) ||
        (rc = rv_cache_num(f, name, G3_MADE_BY, "r_min_m", 1, &b->w.r_min, line, e)) ||
        (rc = rv_cache_num(f, name, G3_MADE_BY, "r_max_m", 1, &b->w.r_max, line, e)) ||
        (rc = rv_cache_count(f, name, G3_MADE_BY, "frequencies", &b->n_freq, line, e)) ||
        (rc = rv_cache_count(f, name, G3_MADE_BY, "points", &b->n_total, line, e)) ||
        (rc = rv_cache_count(f, name, G3_MADE_BY, "bands", &b->n_bands, line, e)) ||
        (rc = rv_cache_count(f, name, G3_MADE_BY, "wavenumbers", &b->n_k_total, line, e)))
        return rc;
    /* The window's frequencies are 0 .. f_max·T below Nyquist. */
    {
        double T = (double)b->w.n * b->w.dt, top = floor(b->w.f_max * T);
        if (b->w.n < 8 || b->w.n > ((size_t)1 << 40) || (b->w.n & (b->w.n - 1)) != 0)
            return rv_fail(e, RV_EINPUT, "%s: fft_length %zu is not a power of two of 8 "
                           "or more", name, b->w.n);
        if (top >= (double)(b->w.n / 2))
            top = (double)(b->w.n / 2 - 1);
        if ((double)b->n_freq != top + 1.0)
            return rv_fail(e, RV_EINPUT, "%s: %zu frequencies, but its window holds %.0f",
                           name, b->n_freq, top + 1.0);
    }
    if (!(b->w.r_max >= b->w.r_min) || b->n_total > ((size_t)1 << 36))
        return rv_fail(e, RV_EINPUT, "%s: its distances or its size are not those of a "
                       "response", name);
    return RV_OK;
}

int g3_response_read(FILE *f, const char *name, g3_response *r, rv_err *e)
{
    g3_bank *b = &r->bank;
    size_t line = 0, i, total = 0;
    double *row = NULL;
    int rc;
    memset(r, 0, sizeof *r);
    if ((rc = read_header(f, name, r, &line, e)) ||
        (rc = rv_cache_data(f, name, G3_MADE_BY, 3 * b->n_freq + 4 * b->n_total, &line, e)))
        goto done;
    if ((rc = rv_cache_read_alloc(f, name, 3 * b->n_freq, &row, e)))
        goto done;
    b->dr = malloc((b->n_freq + 1) * sizeof *b->dr);
    b->r_hi = malloc((b->n_freq + 1) * sizeof *b->r_hi);
    b->n_r = malloc((b->n_freq + 1) * sizeof *b->n_r);
    b->off = malloc((b->n_freq + 1) * sizeof *b->off);
    if (!b->dr || !b->r_hi || !b->n_r || !b->off) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (i = 0; i < b->n_freq; i++) {
        double dr = row[3 * i], r_hi = row[3 * i + 1], n = row[3 * i + 2];
        /* What interpolation relies on: 6 points or none, a positive step. */
        if (!(n >= 0.0) || n != floor(n) || n > (double)(b->n_total - total) ||
            (n > 0.0 && (n < 6.0 || !(dr > 0.0) || !isfinite(dr) || !isfinite(r_hi)))) {
            rc = rv_fail(e, RV_EINPUT, "%s: frequency %zu: its table (%g points, step %g m) "
                         "is not one a response holds", name, i, n, dr);
            goto done;
        }
        b->dr[i] = dr;
        b->r_hi[i] = r_hi;
        b->n_r[i] = (size_t)n;
        b->off[i] = total;
        total += b->n_r[i];
    }
    b->n_r_total = total;
    if (total != b->n_total) {
        rc = rv_fail(e, RV_EINPUT, "%s: its tables hold %zu points, its header says %zu",
                     name, total, b->n_total);
        goto done;
    }
    {
        /* A complex double is two doubles, real part first (C11 6.2.5). */
        double *hz = NULL, *hr = NULL;
        rc = rv_cache_read_alloc(f, name, 2 * b->n_total, &hz, e);
        b->hz = (double complex *)hz;
        if (rc == RV_OK)
            rc = rv_cache_read_alloc(f, name, 2 * b->n_total, &hr, e);
        b->hr = (double complex *)hr;
        if (rc || (rc = rv_cache_end(f, name, e)))
            goto done;
    }
    for (i = 0; i < b->n_total; i++)
        if (!isfinite(creal(b->hz[i])) || !isfinite(cimag(b->hz[i])) ||
            !isfinite(creal(b->hr[i])) || !isfinite(cimag(b->hr[i]))) {
            rc = rv_fail(e, RV_EINPUT, "%s: a Green's function value is not finite", name);
            goto done;
        }
done:
    free(row);
    if (rc)
        g3_response_free(r);
    return rc;
}
