#include "g3_passage.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rv_fft.h"

void g3_passage_free(g3_passage *p)
{
    if (!p)
        return;
    free(p->src);
    free(p->loads);
    memset(p, 0, sizeof *p);
}

/* The record's step, checked to be even (track2d writes one step a row). */
static int record_step(const double *t, size_t n, const char *name, double *dt, rv_err *e)
{
    size_t i;
    *dt = (t[n - 1] - t[0]) / (double)(n - 1);
    for (i = 1; i < n; i++)
        if (fabs(t[i] - t[i - 1] - *dt) > 1e-6 * *dt)
            return rv_fail(e, RV_EINPUT, "%s: rows %zu and %zu are %.9g s apart, not the "
                           "record's step %.9g s: ground3d needs evenly spaced rows", name,
                           i, i + 1, t[i] - t[i - 1], *dt);
    return RV_OK;
}

/* The highest frequency: a quarter above where the rate's spectrum holds
   `share` of its energy, at most `cap`; or the user's.  The field rolls
   its spectra off over the top fifth of the band (g3_field.h), so the
   roll-off begins where the kept energy ends: with the cut itself as
   f_max, the sleeper-passing line of the reference track (46 Hz at
   100 km/h, the cut 54 Hz) was halved, and PPV at 3 m fell 9 % short of
   its converged value (1.2 % with the quarter, 0.5 % at 80 Hz). */
static int band_limit(const rv_ground *g, const double *rate, size_t n, double dt,
                      double *f_max, rv_err *e)
{
    double f_dom, f_cut;
    int rc;
    if (!isnan(g->spec_max_frequency)) {
        *f_max = g->spec_max_frequency;
        return RV_OK;
    }
    if ((rc = rv_spectrum_stats(rate, n, dt, g->spec_energy_share, &f_dom, &f_cut, e)))
        return rc;
    *f_max = fmin(f_cut / 0.8, g->spec_frequency_cap);
    if (*f_max < 1.0)
        *f_max = 1.0;
    return RV_OK;
}

/* The ground's step: the record's times 2^m, the largest not above the
   target (so that decimation is exact). */
static double ground_step(const rv_ground *g, double dt_rec, double f_max, size_t *factor)
{
    double target = isnan(g->spec_dt) ? 1.0 / (3.0 * f_max) : g->spec_dt;
    size_t m = 1;
    while ((double)(2 * m) * dt_rec <= target * (1.0 + 1e-12) && m < (1u << 20))
        m *= 2;
    *factor = m;
    return (double)m * dt_rec;
}

/*
 * Band-limited decimation: histories of n samples at dt to every
 * factor-th sample, with every component above f_max removed first
 * (spectrally, on a zero-padded copy, so the start and the end do not
 * mix); n_out samples out.  Two real histories go through one complex FFT
 * as x1 + i·x2: the band limit keeps a real history real, so the inverse
 * of the limited spectrum is y1 + i·y2.  The buffers are made once for all
 * the histories of a passage.
 */
typedef struct decimator {
    size_t n, M1, M2, keep, n_out;
    double *re, *im, *r2, *i2;
} decimator;

static void decimator_free(decimator *d)
{
    free(d->re);
    free(d->im);
    free(d->r2);
    free(d->i2);
    memset(d, 0, sizeof *d);
}

static int decimator_init(decimator *d, size_t n, double dt, size_t factor, double f_max,
                          size_t n_out, rv_err *e)
{
    memset(d, 0, sizeof *d);
    d->n = n;
    d->n_out = n_out;
    d->M1 = rv_fft_size(2 * n + 2 * factor);
    while (d->M1 / factor < n_out)
        d->M1 *= 2;
    d->M2 = d->M1 / factor;
    d->keep = (size_t)floor(f_max * (double)d->M1 * dt);
    if (d->keep >= d->M2 / 2)
        d->keep = d->M2 / 2 - 1;
    d->re = malloc(d->M1 * sizeof *d->re);
    d->im = malloc(d->M1 * sizeof *d->im);
    d->r2 = malloc(d->M2 * sizeof *d->r2);
    d->i2 = malloc(d->M2 * sizeof *d->i2);
    if (!d->re || !d->im || !d->r2 || !d->i2) {
        decimator_free(d);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    return RV_OK;
}

/* x1 into out1 and x2 (NULL: none) into out2. */
static void decimate2(decimator *d, const double *x1, const double *x2, double *out1,
                      double *out2)
{
    size_t i;
    memset(d->re, 0, d->M1 * sizeof *d->re);
    memset(d->im, 0, d->M1 * sizeof *d->im);
    memset(d->r2, 0, d->M2 * sizeof *d->r2);
    memset(d->i2, 0, d->M2 * sizeof *d->i2);
    memcpy(d->re, x1, d->n * sizeof *d->re);
    if (x2)
        memcpy(d->im, x2, d->n * sizeof *d->im);
    rv_fft(d->re, d->im, d->M1, 0);
    /* The band [0, f_max] folded into M2 bins: bins above it are zero. */
    d->r2[0] = d->re[0];
    d->i2[0] = d->im[0];
    for (i = 1; i <= d->keep; i++) {
        d->r2[i] = d->re[i];
        d->i2[i] = d->im[i];
        d->r2[d->M2 - i] = d->re[d->M1 - i];
        d->i2[d->M2 - i] = d->im[d->M1 - i];
    }
    rv_fft(d->r2, d->i2, d->M2, 1);
    for (i = 0; i < d->n_out; i++) {
        out1[i] = d->r2[i] / (double)d->M1;
        if (out2)
            out2[i] = d->i2[i] / (double)d->M1;
    }
}

/* Linear interpolation of samples x (n, at dt from 0) at time t; 0 outside. */
static double at_time(const double *x, size_t n, double dt, double t, int *inside)
{
    double u = t / dt;
    size_t i;
    *inside = u >= 0.0 && u <= (double)(n - 1);
    if (!*inside)
        return 0.0;
    i = (size_t)u;
    if (i >= n - 1)
        return x[n - 1];
    return x[i] + (u - (double)i) * (x[i + 1] - x[i]);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The source points of one sleeper at along-track y: the rail seats, or
   the centreline, or the sleeper's length; x, weight per point. */
static size_t footprint(const rv_ground *g, double *x, double *w, size_t cap)
{
    size_t k, n;
    if (g->footprint == RV_GROUND_FOOTPRINT_SLEEPER) {
        /* Evenly over the sleeper's length, at most a quarter of the
           sleeper's half apart. */
        n = 8 < cap ? 8 : cap;
        for (k = 0; k < n; k++) {
            x[k] = -0.5 * g->sleeper_length + g->sleeper_length * ((double)k + 0.5) / (double)n;
            w[k] = (double)g->rails / (double)n;
        }
        return n;
    }
    if (g->rails == 1) {
        x[0] = 0.0;
        w[0] = 1.0;
        return 1;
    }
    /* Rail seats evenly across the gauge: ±gauge/2 for two rails. */
    n = (size_t)g->rails < cap ? (size_t)g->rails : cap;
    for (k = 0; k < n; k++) {
        x[k] = -0.5 * g->gauge + g->gauge * (double)k / (double)(n - 1);
        w[k] = 1.0;
    }
    return n;
}

/*
 * The share of its load a sleeper at y carries: 1 within half the
 * extension of the receivers, falling as a raised cosine to 0 at the
 * extension's end.  A train cut off where the loading ends would appear
 * there as a sudden load, whose waves reach every receiver; fading it in
 * over half the extension makes that a change over seconds, which hardly
 * radiates.
 */
static double taper(double y, double y_rec, double L)
{
    double d = fabs(y - y_rec), h = 0.5 * L;
    if (d <= h)
        return 1.0;
    if (d >= L)
        return 0.0;
    return 0.5 * (1.0 + cos(M_PI * (d - h) / h));
}

/* Append the points of a sleeper at y with load `load`, delay and share. */
static int add_sleeper(g3_passage *p, size_t *cap, const rv_ground *g, double y, size_t load,
                       double delay, double share, rv_err *e)
{
    double x[16], w[16];
    size_t k, n = footprint(g, x, w, 16);
    if (p->n_src + n > *cap) {
        size_t nc = 2 * *cap + 64;
        g3_source *ns = realloc(p->src, nc * sizeof *ns);
        if (!ns)
            return rv_fail(e, RV_EIO, "out of memory");
        p->src = ns;
        *cap = nc;
    }
    for (k = 0; k < n; k++) {
        g3_source *s = &p->src[p->n_src++];
        s->x = x[k];
        s->y = y;
        s->load = load;
        s->weight = w[k] * share;
        s->delay = delay;
    }
    return RV_OK;
}

/* How long after the last force the field must still be followed: the
   slowest wave's travel to the farthest receiver (the Rayleigh wave is
   slower than the slowest shear wave by at most 15 %), and a decay. */
static double tail_time(double cs_min, double r_max)
{
    return r_max / (0.85 * cs_min) + 0.3;
}

int g3_passage_forces(const rv_ground *g, const rv_forces *rec, double end_margin,
                      double cs_min, const char *name, const double *rec_x, size_t n_rec,
                      g3_passage *out, rv_err *e)
{
    const size_t ns = (size_t)rec->h.sleepers, n = rec->n, nr = n - 1;
    const double s = rec->h.spacing_m, v = rec->h.speed_m_s;
    double dt, dt_g, T, o, x_far = 0.0, L_ext, *rate = NULL, *pattern = NULL, *work = NULL;
    double max_rate = 0.0;
    size_t i, j, factor, n_t, cap = 0, n_loads, ld;
    long j_ref = -1, margin = (long)ceil(end_margin / s - 1e-9), j_lo, j_hi, jj;
    long *cand = NULL, *corr = NULL;
    size_t n_cand = 0, n_corr = 0;
    decimator dec;
    int rc;
    memset(&dec, 0, sizeof dec);
    memset(out, 0, sizeof *out);
    if ((rc = record_step(rec->t, n, name, &dt, e)))
        return rc;
    T = (double)nr * dt;
    o = rec->t[0] + 0.5 * dt;   /* the rates are at the rows' midpoints */
    for (i = 0; i < n_rec; i++)
        x_far = fmax(x_far, rec_x[i]);
    /* Doubling 80 m changes PPV at 3 to 20 m by < 0.1 %; 40 m is 3–5 % off
       (docs/ground3d.md). */
    L_ext = isnan(g->extension) ? fmax(4.0 * x_far, 80.0) : g->extension;
    rate = malloc(ns * nr * sizeof *rate);
    cand = malloc(ns * sizeof *cand);
    corr = malloc(ns * sizeof *corr);
    if (!rate || !cand || !corr) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    /* Rates at the rows' midpoints, sleeper by sleeper. */
    for (j = 0; j < ns; j++)
        for (i = 0; i < nr; i++) {
            double r = (rec->f[(i + 1) * ns + j] - rec->f[i * ns + j]) / dt;
            rate[j * nr + i] = r;
            max_rate = fmax(max_rate, fabs(r));
        }
    for (i = 0; i < n * ns; i++)
        out->peak_force = fmax(out->peak_force, rec->f[i]);
    /* band_limit's padded FFT sums up to 8n times the energy of a rate,
       at most n·max_rate² (a record scaled by 1e150 overflows). */
    if (!isfinite(8.0 * (double)n * (double)n * max_rate * max_rate)) {
        rc = rv_fail(e, RV_ENUM, "%s: the rate of change of the record's forces overflows "
                     "double precision in its spectrum (the peak force is %.3g N; is the "
                     "record scaled, or in another unit than N?)", name, out->peak_force);
        goto done;
    }
    {
        long obs = rec->h.sleeper;
        if (obs < 0) {
            double best = -HUGE_VAL;
            for (j = 0; j < ns; j++)
                for (i = 0; i < n; i++)
                    if (rec->f[i * ns + j] > best) {
                        best = rec->f[i * ns + j];
                        obs = (long)j;
                    }
        }
        out->receiver_y = isnan(g->receiver_y) ? (double)obs * s : g->receiver_y;
        if ((rc = band_limit(g, rate + (size_t)obs * nr, nr, dt, &out->f_max, e)))
            goto done;
    }
    dt_g = ground_step(g, dt, out->f_max, &factor);
    /* Sleepers whose whole passage the record holds: quiet at both ends,
       and back where they started. */
    {
        size_t edge = nr / 50 > 10 ? nr / 50 : 10;
        for (j = (size_t)margin; j + (size_t)margin < ns; j++) {
            double lo = HUGE_VAL, hi = -HUGE_VAL, q = 0.0;
            for (i = 0; i < n; i++) {
                lo = fmin(lo, rec->f[i * ns + j]);
                hi = fmax(hi, rec->f[i * ns + j]);
            }
            for (i = 0; i < edge && i < nr; i++)
                q = fmax(q, fmax(fabs(rate[j * nr + i]), fabs(rate[j * nr + nr - 1 - i])));
            if (hi - lo > 1e-3 * out->peak_force && q < 1e-3 * max_rate &&
                fabs(rec->f[(n - 1) * ns + j] - rec->f[j]) < 1e-3 * (hi - lo))
                cand[n_cand++] = (long)j;
        }
    }
    n_loads = 0;
    if (n_cand >= 3) {
        /* The passage pattern: the median of the candidates' rates, each
           shifted to the reference sleeper's frame. */
        double *vals = malloc(n_cand * sizeof *vals);
        if (!(pattern = malloc(nr * sizeof *pattern)) || !vals) {
            free(vals);
            rc = rv_fail(e, RV_EIO, "out of memory");
            goto done;
        }
        j_ref = cand[n_cand / 2];
        for (i = 0; i < nr; i++) {
            size_t m = 0, c;
            for (c = 0; c < n_cand; c++) {
                int inside;
                double dl = (double)(cand[c] - j_ref) * s / v;
                double val = at_time(rate + (size_t)cand[c] * nr, nr, dt,
                                     (double)i * dt + dl, &inside);
                if (inside)
                    vals[m++] = val;
            }
            if (m == 0) {
                pattern[i] = 0.0;
            } else {
                qsort(vals, m, sizeof *vals, cmp_double);
                pattern[i] = m % 2 ? vals[m / 2] : 0.5 * (vals[m / 2 - 1] + vals[m / 2]);
            }
        }
        free(vals);
        out->n_pattern = n_cand;
        n_loads = 1;
    }
    out->reference = j_ref;
    /* The modelled sleepers' own rates where they differ from the pattern
       (the voids, the start): corrections on the record's window. */
    {
        double pnorm = 0.0;
        for (i = 0; pattern && i < nr; i++)
            pnorm += pattern[i] * pattern[i];
        for (j = (size_t)margin; j + (size_t)margin < ns; j++) {
            double cn = 0.0;
            for (i = 0; i < nr; i++) {
                double pv = 0.0;
                if (pattern) {
                    int inside;
                    pv = at_time(pattern, nr, dt, (double)i * dt - (double)((long)j - j_ref) * s / v,
                                 &inside);
                }
                cn += (rate[j * nr + i] - pv) * (rate[j * nr + i] - pv);
            }
            /* A correction below 1e-4 of the pattern changes nothing. */
            if (!pattern || cn > 1e-8 * pnorm)
                corr[n_corr++] = (long)j;
        }
    }
    n_loads += n_corr;
    n_t = (nr + factor - 1) / factor + 1;
    out->loads = calloc(n_loads * n_t, sizeof *out->loads);
    work = malloc(2 * nr * sizeof *work);
    if (!out->loads || !work) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    out->n_loads = n_loads;
    out->n_t = n_t;
    out->dt = dt_g;
    if ((rc = decimator_init(&dec, nr, dt, factor, out->f_max, n_t, e)))
        goto done;
    /* The pattern first, then the corrections, two at a time. */
    ld = pattern ? 1 : 0;
    for (i = 0; i < n_corr + ld; i += 2) {
        double *w[2] = {work, work + nr};
        size_t q;
        for (q = 0; q < 2 && i + q < n_corr + ld; q++) {
            size_t k, c = i + q;
            long jc;
            if (c < ld) {
                memcpy(w[q], pattern, nr * sizeof *pattern);
                continue;
            }
            jc = corr[c - ld];
            for (k = 0; k < nr; k++) {
                double pv = 0.0;
                if (pattern) {
                    int inside;
                    pv = at_time(pattern, nr, dt,
                                 (double)k * dt - (double)(jc - j_ref) * s / v, &inside);
                }
                w[q][k] = rate[(size_t)jc * nr + k] - pv;
            }
        }
        decimate2(&dec, w[0], q == 2 ? w[1] : NULL, out->loads + i * n_t,
                  q == 2 ? out->loads + (i + 1) * n_t : NULL);
    }
    /* The sleepers loaded: the modelled ones and, with a pattern, virtual
       ones from L_ext before the receivers to L_ext after. */
    j_lo = 0;
    j_hi = (long)ns - 1;
    if (pattern) {
        j_lo = (long)floor((out->receiver_y - L_ext) / s);
        j_hi = (long)ceil((out->receiver_y + L_ext) / s);
        if (j_lo > 0)
            j_lo = 0;
        if (j_hi < (long)ns - 1)
            j_hi = (long)ns - 1;
    }
    /* The window starts with the earliest history. */
    out->t_start = pattern ? o + (double)(j_lo - j_ref) * s / v : o;
    if (out->t_start > o)
        out->t_start = o;
    for (jj = j_lo; jj <= j_hi; jj++) {
        double y = (double)jj * s;
        if (pattern && (rc = add_sleeper(out, &cap, g, y, 0,
                                         o + (double)(jj - j_ref) * s / v - out->t_start,
                                         taper(y, out->receiver_y, L_ext), e)))
            goto done;
    }
    for (i = 0; i < n_corr; i++) {
        double y = (double)corr[i] * s;
        if ((rc = add_sleeper(out, &cap, g, y, ld + i, o - out->t_start,
                              pattern ? taper(y, out->receiver_y, L_ext) : 1.0, e)))
            goto done;
    }
    out->sleepers_total = j_hi - j_lo + 1;
    out->repeats = rec->h.cars > 1 ? (size_t)rec->h.cars : 1;
    out->repeat_delay = rec->h.cars > 1 ? rec->h.car_length_m / v : 0.0;
    {
        double end = 0.0, r_max = 0.0;
        size_t k;
        for (k = 0; k < out->n_src; k++) {
            end = fmax(end, out->src[k].delay + (double)n_t * dt_g);
            for (i = 0; i < n_rec; i++) {
                double dx = rec_x[i] - out->src[k].x, dy = out->receiver_y - out->src[k].y;
                r_max = fmax(r_max, sqrt(dx * dx + dy * dy));
            }
        }
        out->duration = end + (double)(out->repeats - 1) * out->repeat_delay +
                        tail_time(cs_min, r_max);
    }
    (void)T;
done:
    if (rc)
        g3_passage_free(out);
    free(rate);
    free(pattern);
    decimator_free(&dec);
    free(work);
    free(cand);
    free(corr);
    return rc;
}

double g3_load_step(const rv_ground *g)
{
    double f = isnan(g->spec_max_frequency) ? g->spec_frequency_cap : g->spec_max_frequency;
    return f > 0.0 && isfinite(f) ? 1.0 / (100.0 * f) : 0.0;
}

int g3_passage_load(const rv_ground *g, const rv_load *rec, double cs_min, const char *name,
                    const double *rec_x, size_t n_rec, g3_passage *out, rv_err *e)
{
    const size_t n = rec->n, nr = n - 1;
    double dt, dt_g, *rate = NULL, r_max = 0.0;
    size_t i, k, factor, n_t, cap = 0;
    int rc;
    memset(out, 0, sizeof *out);
    if ((rc = record_step(rec->t, n, name, &dt, e)))
        return rc;
    if (!(rate = malloc(nr * sizeof *rate)))
        return rv_fail(e, RV_EIO, "out of memory");
    {
        double energy = 0.0;
        for (i = 0; i < nr; i++) {
            rate[i] = (rec->force[i + 1] - rec->force[i]) / dt;
            energy += rate[i] * rate[i];
        }
        /* The padded FFT of band_limit sums up to 8n times this. */
        if (!isfinite(8.0 * (double)n * energy)) {
            free(rate);
            return rv_fail(e, RV_ENUM, "%s: the rate of change of the record's force "
                           "overflows double precision in its spectrum (the peak force is "
                           "%.3g N; is the record scaled, or in another unit than N?)",
                           name, rec->h.peak_force_N);
        }
    }
    for (i = 0; i < n; i++)
        out->peak_force = fmax(out->peak_force, rec->force[i]);
    if (rec->step > 0.0)
        out->peak_force = rec->h.peak_force_N; /* the file's rows', not the resampled */
    out->receiver_y = isnan(g->receiver_y) ? (double)rec->h.sleeper * rec->h.spacing_m
                                           : g->receiver_y;
    if ((rc = band_limit(g, rate, nr, dt, &out->f_max, e)))
        goto done;
    dt_g = ground_step(g, dt, out->f_max, &factor);
    n_t = (nr + factor - 1) / factor + 1;
    if (!(out->loads = calloc(n_t, sizeof *out->loads))) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    out->n_loads = 1;
    out->n_t = n_t;
    out->dt = dt_g;
    {
        decimator dec;
        if ((rc = decimator_init(&dec, nr, dt, factor, out->f_max, n_t, e)))
            goto done;
        decimate2(&dec, rate, NULL, out->loads, NULL);
        decimator_free(&dec);
    }
    if ((rc = add_sleeper(out, &cap, g, (double)rec->h.sleeper * rec->h.spacing_m, 0, 0.0, 1.0,
                          e)))
        goto done;
    out->t_start = rec->t[0] + 0.5 * dt;
    out->sleepers_total = 1;
    out->reference = -1;
    out->repeats = 1;
    for (k = 0; k < out->n_src; k++)
        for (i = 0; i < n_rec; i++) {
            double dx = rec_x[i] - out->src[k].x, dy = out->receiver_y - out->src[k].y;
            r_max = fmax(r_max, sqrt(dx * dx + dy * dy));
        }
    out->duration = (double)n_t * dt_g + tail_time(cs_min, r_max);
done:
    if (rc)
        g3_passage_free(out);
    free(rate);
    return rc;
}
