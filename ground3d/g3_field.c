#include "g3_field.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rv_fft.h"
#include "rv_progress.h"
#include "rv_time.h"

void g3_result_free(g3_result *r)
{
    if (!r)
        return;
    free(r->vz);
    free(r->vx);
    free(r->vy);
    memset(r, 0, sizeof *r);
}

/* Six-point Lagrange interpolation on a grid r0 + j·dr (n ≥ 6 points): the
   stencil's first point and weights at r, moved inside the grid at its
   ends.  Error ~ (2π/points per wavelength)⁶/720: 3e-5 at 12 points.  The
   weights depend only on the grid and r, so a band of frequencies (one
   grid) computes them once per source–receiver pair. */
typedef struct stencil {
    size_t j;
    double w[6];
} stencil;

static void stencil_at(size_t n, double r0, double dr, double r, stencil *st)
{
    double u = (r - r0) / dr, t;
    long j = (long)floor(u) - 2;
    int a, b;
    if (j < 0)
        j = 0;
    if (j > (long)n - 6)
        j = (long)n - 6;
    t = u - (double)j;   /* position within the stencil j .. j+5, in steps */
    for (a = 0; a < 6; a++) {
        double num = 1.0, den = 1.0;
        for (b = 0; b < 6; b++)
            if (b != a) {
                num *= t - (double)b;
                den *= (double)(a - b);
            }
        st->w[a] = num / den;
    }
    st->j = (size_t)j;
}

static double complex interp(const double complex *h, const stencil *st)
{
    const double complex *p = h + st->j;
    return st->w[0] * p[0] + st->w[1] * p[1] + st->w[2] * p[2] + st->w[3] * p[3] +
           st->w[4] * p[4] + st->w[5] * p[5];
}

/* The physical decay per metre of the slowest-decaying shear wave at real
   ω (the complex frequency's share is undone afterwards, so it does not
   count): min of ω·ξ/c_s over the half-space and the layers at least a
   quarter wavelength thick (a thinner one carries no wave of its own far). */
static double slowest_decay(const g3_layer *l, size_t n, double omega)
{
    double d = HUGE_VAL, f = omega / (2.0 * M_PI);
    size_t i;
    for (i = 0; i < n; i++) {
        if (i + 1 < n && l[i].thickness < 0.25 * l[i].cs / f)
            continue;
        d = fmin(d, omega * l[i].damping / l[i].cs);
    }
    return d;
}

void g3_bank_free(g3_bank *bk)
{
    if (!bk)
        return;
    free(bk->dr);
    free(bk->r_hi);
    free(bk->n_r);
    free(bk->off);
    free(bk->hz);
    free(bk->hr);
    memset(bk, 0, sizeof *bk);
}

/* One frequency's own needs: the reach r_hi, the step dr, the points, the
   wavenumber sampling. */
typedef struct need {
    double r_hi, dr;
    g3_sampling smp;
} freq_need;

/* The largest step of the distance grid (m). */
#define NEAR_FIELD_STEP 0.5

static int need_at(const g3_problem *p, double complex wc, double r_min, double r_max,
                   double cs_min, freq_need *nd, rv_err *e)
{
    double omega = creal(wc), freq = omega / (2.0 * M_PI);
    double decay = slowest_decay(p->layers, p->n_layers, omega);
    g3_medium m;
    int rc;
    nd->r_hi = p->extinction > 0.0 && decay > 0.0 ? fmin(r_max, p->extinction / decay) : r_max;
    if (nd->r_hi < r_min) {
        nd->dr = 0.0;   /* every source beyond the damping's reach */
        return RV_OK;
    }
    /* Points per wavelength of the slowest shear wave; at low frequency the
       near field sets the step, not the wavelength: r·G varies over the
       depth of the layers near the source (1.5 m on the reference track),
       and a step of 0.5 m interpolates it to 0.1 % at 3 m from the track
       where 1 m (or the nearest distance, 2.25 m) left 0.5 % and 1 %, and
       the result then depends on where the grid starts. */
    nd->dr = cs_min / (freq * p->points_per_wavelength);
    if (nd->dr > NEAR_FIELD_STEP)
        nd->dr = NEAR_FIELD_STEP;
    if (nd->dr > (nd->r_hi - r_min) / 6.0 + 1e-9)
        nd->dr = fmax((nd->r_hi - r_min) / 6.0, 1e-3);
    if ((rc = g3_medium_init(&m, p->layers, p->n_layers, wc, e)))
        return rc;
    nd->smp = g3_sampling_for(&m, nd->r_hi, p->k_factor);
    g3_medium_free(&m);
    return RV_OK;
}

/* The last frequency of the band that starts at lo: f = 0 alone (its
   moduli have no loss), else up to 1.25·lo and 64 frequencies, all with
   something within reach. */
static size_t band_end(const freq_need *nd, size_t lo, size_t n_f)
{
    size_t hi = lo;
    if (lo == 0 || nd[lo].dr == 0.0)
        return lo;
    while (hi + 1 <= n_f && hi + 1 - lo < 64 && (double)(hi + 1) <= 1.25 * (double)lo &&
           nd[hi + 1].dr > 0.0)
        hi++;
    return hi;
}

/* The highest frequency index of a window: f_max·T, below Nyquist. */
static size_t window_top(const g3_window *w)
{
    size_t n_f = (size_t)floor(w->f_max * (double)w->n * w->dt);
    if (n_f >= w->n / 2)
        n_f = w->n / 2 - 1;
    return n_f;
}

/* The tables of window w (the Bessel and static tables passed in). */
static int bank_fill(const g3_problem *p, const g3_bessel *bes, const g3_static *st_loss,
                     const g3_static *st_elastic, const g3_window *w, double cs_min,
                     g3_bank *bk, rv_err *e)
{
    const double T = (double)w->n * w->dt, wI = w->sigma / T, r_min = w->r_min,
                 r_max = w->r_max;
    const size_t n_f = window_top(w);
    freq_need *nd = malloc((n_f + 1) * sizeof *nd);
    double complex *om = malloc(64 * sizeof *om), *uz = NULL, *ur = NULL;
    size_t f, lo, hi = 0, q, j, total = 0;
    g3_workspace ws;
    rv_progress pr;
    int rc = RV_OK;
    memset(bk, 0, sizeof *bk);
    memset(&ws, 0, sizeof ws);
    rv_progress_start(&pr, "ground3d", "Green's functions", "frequencies",
                      (double)(n_f + 1), p->progress);
    bk->w = *w;
    bk->n_freq = n_f + 1;
    bk->dr = calloc(n_f + 1, sizeof *bk->dr);
    bk->r_hi = calloc(n_f + 1, sizeof *bk->r_hi);
    bk->n_r = calloc(n_f + 1, sizeof *bk->n_r);
    bk->off = calloc(n_f + 1, sizeof *bk->off);
    if (!nd || !om || !bk->dr || !bk->r_hi || !bk->n_r || !bk->off) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (f = 0; f <= n_f && rc == RV_OK; f++)
        rc = need_at(p, 2.0 * M_PI * (double)f / T - I * wI, r_min, r_max, cs_min, &nd[f], e);
    if (rc)
        goto done;
    /* The bands and their grids: the tables' sizes first, then one block
       for all of them, then the tables band by band. */
    for (lo = 0; lo <= n_f; lo = hi + 1) {
        double dr = nd[lo].dr, r_hi = nd[lo].r_hi;
        size_t n_r;
        hi = band_end(nd, lo, n_f);
        for (f = lo; f <= hi; f++) {
            dr = fmin(dr, nd[f].dr);
            r_hi = fmax(r_hi, nd[f].r_hi);
        }
        n_r = nd[lo].dr > 0.0 ? (size_t)ceil((r_hi - r_min) / dr) + 1 : 0;
        if (n_r > 0 && n_r < 6)
            n_r = 6;
        for (f = lo; f <= hi; f++) {
            bk->dr[f] = dr;
            bk->r_hi[f] = nd[f].r_hi;
            bk->n_r[f] = n_r;
            bk->off[f] = total;
            total += n_r;
        }
    }
    bk->n_total = total;
    bk->hz = malloc((total ? total : 1) * sizeof *bk->hz);
    bk->hr = malloc((total ? total : 1) * sizeof *bk->hr);
    if (!bk->hz || !bk->hr) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (lo = 0; lo <= n_f && rc == RV_OK; lo = hi + 1) {
        g3_sampling smp = nd[lo].smp;
        double k1 = (double)smp.n1 * smp.dk1, k_max = k1 + (double)smp.n2 * smp.dk2;
        size_t n_r = bk->n_r[lo], n_w;
        hi = band_end(nd, lo, n_f);
        if (n_r == 0)
            continue;
        n_w = hi - lo + 1;
        /* The band's sampling: the finest steps, the widest ranges. */
        for (f = lo; f <= hi; f++) {
            const g3_sampling *o = &nd[f].smp;
            smp.dk1 = fmin(smp.dk1, o->dk1);
            smp.dk2 = fmin(smp.dk2, o->dk2);
            k1 = fmax(k1, (double)o->n1 * o->dk1);
            k_max = fmax(k_max, (double)o->n1 * o->dk1 + (double)o->n2 * o->dk2);
        }
        smp.n1 = (size_t)ceil(k1 / smp.dk1 - 1e-9);
        k1 = (double)smp.n1 * smp.dk1;
        smp.n2 = k_max > k1 ? (size_t)ceil((k_max - k1) / smp.dk2 - 1e-9) : 0;
        for (q = 0; q < n_w; q++)
            om[q] = 2.0 * M_PI * (double)(lo + q) / T - I * wI;
        uz = realloc(uz, n_w * n_r * sizeof *uz);
        ur = realloc(ur, n_w * n_r * sizeof *ur);
        if (!uz || !ur) {
            rc = rv_fail(e, RV_EIO, "out of memory");
            break;
        }
        rc = g3_green_band(p->layers, p->n_layers, om, n_w, bes, lo == 0 ? st_elastic : st_loss,
                           smp, r_min, bk->dr[lo], n_r, &ws, uz, ur, e);
        bk->n_bands++;
        rv_progress_update(&pr, (double)(hi + 1));
        for (q = 0; q < n_w && rc == RV_OK; q++) {
            double complex *hz = bk->hz + bk->off[lo + q], *hr = bk->hr + bk->off[lo + q];
            for (j = 0; j < n_r; j++) {
                double r = r_min + (double)j * bk->dr[lo];
                hz[j] = r * uz[q * n_r + j];
                hr[j] = r * ur[q * n_r + j];
            }
            bk->n_k_total += g3_sampling_count(smp);
            bk->n_r_total += n_r;
        }
    }
done:
    rv_progress_end(&pr);
    g3_workspace_free(&ws);
    free(nd);
    free(om);
    free(uz);
    free(ur);
    if (rc)
        g3_bank_free(bk);
    return rc;
}

static double slowest_shear(const g3_problem *p)
{
    double cs_min = HUGE_VAL;
    size_t i;
    for (i = 0; i < p->n_layers; i++)
        cs_min = fmin(cs_min, p->layers[i].cs);
    return cs_min;
}

int g3_bank_compute(const g3_problem *p, const g3_window *w, g3_bank *bk, rv_err *e)
{
    double cs_min = slowest_shear(p);
    g3_bessel bes;
    g3_static st_loss, st_elastic;
    int rc;
    memset(bk, 0, sizeof *bk);
    memset(&bes, 0, sizeof bes);
    memset(&st_loss, 0, sizeof st_loss);
    memset(&st_elastic, 0, sizeof st_elastic);
    if (p->n_layers == 0 || !(w->dt > 0.0) || w->n < 4 || !(w->f_max > 0.0) ||
        !(w->r_min > 0.0) || !(w->r_max >= w->r_min))
        return rv_fail(e, RV_EINPUT, "ground3d: no ground or an empty window to tabulate "
                       "the Green's functions on");
    /* The Bessel table covers k_max·r_max of the highest frequency and of
       the static transforms. */
    {
        double k_max = p->k_factor * 2.0 * M_PI * w->f_max / cs_min, x_max;
        if (p->n_layers > 1 && p->layers[0].thickness > 0.0)
            k_max = fmax(k_max, 30.0 / p->layers[0].thickness);
        x_max = k_max * w->r_max * 1.05 + 10.0;
        if (x_max > 2e5)
            x_max = 2e5;   /* beyond: libm's j0/j1 */
        rc = g3_bessel_init(&bes, x_max, e);
    }
    /* From f = 0: the mean velocity of a window is not zero when its
       sources' forces do not come back to where they started (a block of a
       long passage), and at −iω_I the transforms are those of the static
       ground. */
    if (rc == RV_OK)
        rc = g3_static_init(&st_loss, p->layers, p->n_layers, 1, &bes, w->r_min, w->r_max, e);
    if (rc == RV_OK)
        rc = g3_static_init(&st_elastic, p->layers, p->n_layers, 0, &bes, w->r_min,
                            w->r_max, e);
    if (rc == RV_OK)
        rc = bank_fill(p, &bes, &st_loss, &st_elastic, w, cs_min, bk, e);
    g3_bessel_free(&bes);
    g3_static_free(&st_loss);
    g3_static_free(&st_elastic);
    return rc;
}

/*
 * How the sources are cut into blocks.  Every source's history is short
 * (n_t samples), only its delay is long.  The field of the sources whose
 * delays fall in one block of NB samples lives within the block, the
 * history and the Green's function's own duration t_G (the slowest wave's
 * travel to the farthest receiver and a decay); one short window of Ns
 * samples holds it, so the Green's functions are needed only at that
 * window's frequencies, however long the passage.  The blocks' fields are
 * added into the long record.  A window is also started M samples before
 * its block's first source: the band limit is a zero-phase filter, whose
 * response to a change begins a little before it (5/f_max holds it); cut
 * off, it would be missing where the previous block's sources hand over
 * to this block's.
 */
typedef struct layout {
    double *dist;                /* receivers × sources distances */
    double r_min, r_max, max_delay;
    size_t Ns, NB, n_blocks, M;
} layout;

static int lay_out(const g3_problem *p, size_t forced_Ns, layout *L, rv_err *e)
{
    size_t s, j, n_rep = p->repeats > 1 ? p->repeats : 1, Ns, N1;
    double cs_min = slowest_shear(p), T_hist, t_G, avail;
    memset(L, 0, sizeof *L);
    if (p->n_layers == 0 || p->n_src == 0 || p->n_rec == 0 || p->n_t < 2 || !(p->dt > 0.0) ||
        !(p->f_max > 0.0))
        return rv_fail(e, RV_EINPUT, "ground3d: nothing to compute (no layer, source, "
                       "receiver, time step or frequency)");
    /* Every source–receiver distance, once. */
    if (!(L->dist = malloc(p->n_rec * p->n_src * sizeof *L->dist)))
        return rv_fail(e, RV_EIO, "out of memory");
    L->r_min = HUGE_VAL;
    for (j = 0; j < p->n_rec; j++)
        for (s = 0; s < p->n_src; s++) {
            double dx = p->rec[j].x - p->src[s].x, dy = p->rec[j].y - p->src[s].y;
            double r = sqrt(dx * dx + dy * dy);
            if (r < 1e-3) {
                free(L->dist);
                L->dist = NULL;
                return rv_fail(e, RV_EINPUT, "a receiver at (%g, %g) m is on a source: "
                               "move it off the rail seats", p->rec[j].x, p->rec[j].y);
            }
            L->dist[j * p->n_src + s] = r;
            L->r_min = fmin(L->r_min, r);
            L->r_max = fmax(L->r_max, r);
        }
    for (s = 0; s < p->n_src; s++)
        L->max_delay = fmax(L->max_delay, p->src[s].delay);
    L->max_delay += (double)(n_rep - 1) * p->repeat_delay;
    T_hist = (double)p->n_t * p->dt;
    t_G = L->r_max / (0.85 * cs_min) + 0.3;
    L->M = (size_t)ceil((5.0 / p->f_max + 0.05) / p->dt);
    Ns = rv_fft_size((size_t)ceil((2.0 * T_hist + t_G) / p->dt) + L->M);
    while ((double)Ns * p->dt - (double)L->M * p->dt - T_hist - t_G < T_hist)
        Ns *= 2;
    /* One window for everything (and the duration asked for), unless
       blocks of half its length or less would do. */
    N1 = rv_fft_size((size_t)ceil(fmax(p->duration, L->max_delay + T_hist + t_G) / p->dt));
    if (forced_Ns)
        Ns = forced_Ns;
    if (N1 <= Ns) {
        L->Ns = L->NB = forced_Ns ? forced_Ns : N1;
        L->n_blocks = 1;
        return RV_OK;
    }
    avail = (double)Ns * p->dt - (double)L->M * p->dt - T_hist - t_G;
    L->Ns = Ns;
    L->NB = (size_t)floor(avail / p->dt);
    L->n_blocks = (size_t)floor(L->max_delay / ((double)L->NB * p->dt)) + 1;
    return RV_OK;
}

int g3_field_window(const g3_problem *p, g3_window *w, rv_err *e)
{
    layout L;
    int rc = lay_out(p, 0, &L, e);
    free(L.dist);
    if (rc)
        return rc;
    w->dt = p->dt;
    w->n = L.Ns;
    w->f_max = p->f_max;
    w->sigma = p->sigma;
    w->r_min = L.r_min;
    w->r_max = L.r_max;
    return RV_OK;
}

/* Whether bank b serves problem p (own: the window p needs). */
static int bank_fits(const g3_bank *b, const g3_window *own, rv_err *e)
{
    const g3_window *w = &b->w;
    if (fabs(own->dt - w->dt) > 1e-9 * w->dt || own->f_max > w->f_max * (1.0 + 1e-9) ||
        fabs(own->sigma - w->sigma) > 1e-12 * fmax(1.0, w->sigma))
        return rv_fail(e, RV_EINPUT, "the unit response was made for a step of %.6g s, "
                       "frequencies to %.6g Hz and a decay of %.6g; this run needs %.6g s, "
                       "%.6g Hz (at most the response's) and %.6g", w->dt, w->f_max, w->sigma, own->dt, own->f_max,
                       own->sigma);
    if (own->n > w->n)
        return rv_fail(e, RV_EINPUT, "the unit response's window (%.6g s) is shorter than "
                       "this run needs (%.6g s): make it with this run's record among its "
                       "records", (double)w->n * w->dt, (double)own->n * own->dt);
    if (own->r_min < w->r_min * (1.0 - 1e-9) || own->r_max > w->r_max * (1.0 + 1e-9))
        return rv_fail(e, RV_EINPUT, "the unit response covers source-receiver distances "
                       "%.6g to %.6g m; this run needs %.6g to %.6g m (other receivers or "
                       "a longer passage): make it with this run's record among its records",
                       w->r_min, w->r_max, own->r_min, own->r_max);
    return RV_OK;
}

/* A source as superposed: the problem's source (and car) with its delay
   split into a block and a delay within it. */
typedef struct placed {
    size_t src, block;
    double delay;         /* within the block, s */
} placed;

int g3_field_solve(const g3_problem *p, g3_result *res, rv_err *e)
{
    size_t i, s, j, f, c, n_rep = p->repeats > 1 ? p->repeats : 1, os;
    size_t Ns, n_f, NB, n_blocks, n_pl = 0, Nout, lead;
    double T, wI, r0, *re = NULL, *im = NULL, t_start = rv_time_wall();
    double complex *F = NULL, *V = NULL, *Fs = NULL, *step = NULL, *phase = NULL;
    placed *pl = NULL;
    stencil *sten = NULL;
    double grid_dr = 0.0, *gain = NULL;
    size_t grid_n = 0;
    g3_bank own_bank;
    const g3_bank *bk = p->bank;
    g3_window w;
    layout L;
    rv_progress pr;
    int rc;
    memset(res, 0, sizeof *res);
    memset(&own_bank, 0, sizeof own_bank);
    if ((rc = lay_out(p, 0, &L, e)))
        return rc;
    w.dt = p->dt;
    w.n = L.Ns;
    w.f_max = p->f_max;
    w.sigma = p->sigma;
    w.r_min = L.r_min;
    w.r_max = L.r_max;
    if (bk) {
        /* The bank's window, with the blocks laid out again in it. */
        if ((rc = bank_fits(bk, &w, e)))
            goto done;
        free(L.dist);
        if ((rc = lay_out(p, bk->w.n, &L, e)))
            return rc;
        /* Its frequencies, up to this run's own band limit. */
        w = bk->w;
        w.f_max = p->f_max;
    }
    Ns = L.Ns;
    NB = L.NB;
    n_blocks = L.n_blocks;
    T = (double)Ns * p->dt;
    wI = p->sigma / T;
    n_f = window_top(&w);
    os = p->oversample > 1 ? p->oversample : 1;
    Nout = n_blocks == 1 ? Ns : (n_blocks - 1) * NB + Ns;
    {
        size_t need = (size_t)ceil(p->duration / p->dt);
        if (Nout < need)
            Nout = need;
    }
    /* The margin before each block (none in a single window). */
    lead = n_blocks == 1 ? 0 : L.M;
    /* The sources as placed in their blocks (each car a copy). */
    pl = malloc(p->n_src * n_rep * sizeof *pl);
    Fs = malloc(p->n_src * n_rep * sizeof *Fs);
    step = malloc(p->n_src * n_rep * sizeof *step);
    phase = malloc(p->n_src * n_rep * sizeof *phase);
    re = malloc(Ns * os * sizeof *re);
    im = malloc(Ns * os * sizeof *im);
    F = malloc(p->n_loads * (n_f + 1) * sizeof *F);
    sten = malloc(p->n_rec * p->n_src * sizeof *sten);
    V = calloc(n_blocks * 3 * p->n_rec * Ns, sizeof *V);
    res->vz = calloc(p->n_rec * Nout * os, sizeof *res->vz);
    res->vx = calloc(p->n_rec * Nout * os, sizeof *res->vx);
    res->vy = calloc(p->n_rec * Nout * os, sizeof *res->vy);
    if (!pl || !Fs || !step || !phase || !re || !im || !F || !sten || !V || !res->vz ||
        !res->vx || !res->vy) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    res->n_rec = p->n_rec;
    res->n_t = Nout * os;
    res->dt = p->dt / (double)os;
    for (c = 0; c < n_rep; c++)
        for (s = 0; s < p->n_src; s++) {
            double d = p->src[s].delay + (double)c * p->repeat_delay;
            size_t b = n_blocks == 1 ? 0 : (size_t)floor(d / ((double)NB * p->dt));
            if (b >= n_blocks)
                b = n_blocks - 1;
            pl[n_pl].src = s;
            pl[n_pl].block = b;
            pl[n_pl].delay = d - (double)(b * NB) * p->dt + (double)lead * p->dt;
            /* e^{−iω_c δ} at frequency f is e^{−ω_I δ}·(e^{−i2πδ/T})^f */
            step[n_pl] = cexp(-I * 2.0 * M_PI * pl[n_pl].delay / T);
            phase[n_pl] = exp(-wI * pl[n_pl].delay);
            n_pl++;
        }
    /* The load spectra at ω − iω_I on the short window, bins 0 .. n_f. */
    for (i = 0; i < p->n_loads; i++) {
        for (j = 0; j < Ns; j++) {
            re[j] = j < p->n_t ? p->loads[i * p->n_t + j] * exp(-wI * (double)j * p->dt) : 0.0;
            im[j] = 0.0;
        }
        rv_fft(re, im, Ns, 0);
        for (j = 0; j <= n_f; j++)
            F[i * (n_f + 1) + j] = (re[j] + I * im[j]) * p->dt;
    }
    if (!bk) {
        if ((rc = g3_bank_compute(p, &w, &own_bank, e)))
            goto done;
        bk = &own_bank;
    }
    r0 = bk->w.r_min;
    res->n_k_total = bk->n_k_total;
    res->n_r_total = bk->n_r_total;
    res->n_bands = bk->n_bands;
    res->t_green = rv_time_wall() - t_start;
    t_start = rv_time_wall();
    rv_progress_start(&pr, "ground3d", "superposition", "frequencies", (double)(n_f + 1),
                      p->progress);
    for (f = 0; f <= n_f; f++) {
        double complex wc = 2.0 * M_PI * (double)f / T - I * wI;
        rv_progress_update(&pr, (double)f);
        /* Velocity: iω·G·F, or G·Ḟ for rates. */
        double complex vfac = p->rates ? 1.0 : I * wc;
        const double complex *hz = bk->hz + bk->off[f], *hr = bk->hr + bk->off[f];
        double dr = bk->dr[f], r_hi = bk->r_hi[f];
        size_t n_r = bk->n_r[f], k;
        if (f > 0)
            for (k = 0; k < n_pl; k++)
                phase[k] *= step[k];
        if (n_r == 0)
            continue;
        res->n_freq++;
        /* A raised-cosine roll-off over the top fifth of the band: a sharp
           cut at f_max would ring (Gibbs) for seconds after every sharp
           change of force — overshooting peaks, and outlasting a block's
           window, where the cancelling halves of a split change then no
           longer cancel. */
        {
            double fr = (double)f / T / p->f_max;
            if (fr > 0.8)
                vfac *= 0.5 * (1.0 + cos(M_PI * (fr - 0.8) / 0.2));
        }
        for (k = 0; k < n_pl; k++) {
            const g3_source *src = &p->src[pl[k].src];
            Fs[k] = vfac * src->weight * F[src->load * (n_f + 1) + f] * phase[k];
        }
        /* A new grid (a new band): the pairs' stencils on it. */
        if (dr != grid_dr || n_r != grid_n) {
            size_t q;
            for (q = 0; q < p->n_rec * p->n_src; q++)
                stencil_at(n_r, r0, dr, L.dist[q], &sten[q]);
            grid_dr = dr;
            grid_n = n_r;
        }
        for (j = 0; j < p->n_rec; j++) {
            for (k = 0; k < n_pl; k++) {
                const g3_source *src = &p->src[pl[k].src];
                size_t q = j * p->n_src + pl[k].src;
                double r = L.dist[q];
                double complex gz, gr, *Vb;
                if (r > r_hi)
                    continue;
                gz = interp(hz, &sten[q]) / r;
                gr = interp(hr, &sten[q]) / r;
                Vb = V + pl[k].block * 3 * p->n_rec * Ns;
                Vb[(0 * p->n_rec + j) * Ns + f] += Fs[k] * gz;
                Vb[(1 * p->n_rec + j) * Ns + f] += Fs[k] * gr * (p->rec[j].x - src->x) / r;
                Vb[(2 * p->n_rec + j) * Ns + f] += Fs[k] * gr * (p->rec[j].y - src->y) / r;
            }
        }
    }
    rv_progress_update(&pr, (double)(n_f + 1));
    rv_progress_end(&pr);
    res->t_sum = rv_time_wall() - t_start;
    t_start = rv_time_wall();
    /* Back to time, block by block: Hermitian spectra, inverse FFT of
       Ns·os points (1/(Ns·dt) of the window's transform), e^{+ω_I τ}, and
       the block added at its start.  Two channels go through one complex
       transform, X1 + i·X2, whose inverse is x1 + i·x2 (both real). */
    /* e^{+ω_I τ}/T at the window's samples, the same for every block. */
    if (!(gain = malloc(Ns * os * sizeof *gain))) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (j = 0; j < Ns * os; j++)
        gain[j] = exp(wI * (double)j * res->dt) / T;
    for (c = 0; c < n_blocks; c++)
        for (i = 0; i < 3 * p->n_rec; i += 2) {
            /* The block's window starts `lead` samples before its place;
               what falls before the record's start is dropped. */
            long start = (long)(c * NB) - (long)lead;
            size_t skip = start < 0 ? (size_t)(-start) * os : 0, N = Ns * os, q;
            size_t n_copy = Nout * os - (start > 0 ? (size_t)start * os : 0);
            size_t pair = i + 1 < 3 * p->n_rec ? 2 : 1;
            double *out[2];
            const double complex *X[2];
            for (q = 0; q < pair; q++) {
                size_t ch = i + q;
                out[q] = (ch < p->n_rec ? res->vz : ch < 2 * p->n_rec ? res->vx : res->vy) +
                         (ch % p->n_rec) * Nout * os + (start > 0 ? (size_t)start * os : 0);
                X[q] = V + (c * 3 * p->n_rec + ch) * Ns;
            }
            if (n_copy > N - skip)
                n_copy = N - skip;
            for (j = 0; j < N; j++)
                re[j] = im[j] = 0.0;
            re[0] = creal(X[0][0]);
            im[0] = pair == 2 ? creal(X[1][0]) : 0.0;
            for (f = 1; f <= n_f; f++) {
                double a1 = creal(X[0][f]), b1 = cimag(X[0][f]);
                double a2 = pair == 2 ? creal(X[1][f]) : 0.0, b2 = pair == 2 ? cimag(X[1][f]) : 0.0;
                re[f] = a1 - b2;
                im[f] = b1 + a2;
                re[N - f] = a1 + b2;
                im[N - f] = a2 - b1;
            }
            rv_fft(re, im, N, 1);
            for (j = 0; j < n_copy; j++) {
                out[0][j] += re[j + skip] * gain[j + skip];
                if (pair == 2)
                    out[1][j] += im[j + skip] * gain[j + skip];
            }
        }
    res->t_back = rv_time_wall() - t_start;
done:
    if (rc)
        g3_result_free(res);
    g3_bank_free(&own_bank);
    free(L.dist);
    free(re);
    free(im);
    free(F);
    free(V);
    free(Fs);
    free(step);
    free(phase);
    free(pl);
    free(sten);
    free(gain);
    return rc;
}
