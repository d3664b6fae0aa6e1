#include "g2_response.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "rv_cache.h"
#include "rv_fft.h"
#include "rv_fmt.h"

/* A growing string for the key. */
typedef struct keybuf {
    char *s;
    size_t len, cap;
    int failed;
} keybuf;

static void key_add(keybuf *b, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (b->failed)
        return;
    for (;;) {
        va_start(ap, fmt);
        n = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->failed = 1;
            return;
        }
        if (b->s && b->len + (size_t)n < b->cap) {
            b->len += (size_t)n;
            return;
        }
        {
            size_t cap = 2 * (b->cap + (size_t)n) + 64;
            char *p = realloc(b->s, cap);
            if (!p) {
                b->failed = 1;
                return;
            }
            b->s = p;
            b->cap = cap;
        }
    }
}

/* A number in the key: shortest round-trip, so equal keys mean equal
   doubles. */
static void key_num(keybuf *b, const char *name, double v)
{
    char buf[RV_FMT_NUM];
    key_add(b, "%s=%s;", name, isnan(v) ? "auto" : rv_fmt_num(v, buf));
}

int g2_ground_key(const rv_ground *c, const g2_setup *s, int with_resolution,
                  char **key, rv_err *e)
{
    keybuf b;
    size_t i;
    memset(&b, 0, sizeof b);
    for (i = 0; i < s->n_layers; i++) {
        const rv_layer *l = &s->layers[i];
        key_add(&b, "layer%zu:", i + 1);
        key_num(&b, "t", l->thickness);
        key_num(&b, "E", l->E);
        key_num(&b, "nu", l->nu);
        key_num(&b, "rho", l->rho);
        key_num(&b, "zeta", l->damping);
    }
    key_num(&b, "width", s->mesh.width);
    key_num(&b, "depth", s->mesh.depth);
    key_add(&b, "order=%d;boundary=%d;footprint=%d;scheme=%d;", s->mesh.order,
            s->mesh.boundary, s->mesh.footprint, c->scheme);
    key_num(&b, "footprint_half", s->mesh.footprint_half);
    key_num(&b, "f1", s->mesh.f1);
    key_num(&b, "f2", s->mesh.f2);
    key_num(&b, "cfl", c->cfl);
    key_num(&b, "steps_per_period", c->steps_per_period);
    key_num(&b, "dt", c->dt);
    key_num(&b, "ppw", c->points_per_wavelength);
    key_num(&b, "mesh_size", c->mesh_size);
    if (with_resolution) {
        key_num(&b, "f_max", s->f_max);
        key_num(&b, "h", s->h);
    }
    if (b.failed || !b.s) {
        free(b.s);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    *key = b.s;
    return RV_OK;
}

unsigned long long g2_ground_hash(const char *key)
{
    return rv_cache_hash(key);
}

int g2_cover_loads(const rv_ground *c, const rv_tree *t, const rv_load *loads,
                   const char *const *names, size_t n_loads, double *f_max,
                   double *duration, rv_err *e)
{
    char *first = NULL, *key = NULL;
    size_t i;
    int rc = RV_OK;
    *f_max = 0.0;
    *duration = 0.0;
    if (n_loads == 0)
        return rv_fail(e, RV_EUSAGE, "no load record to cover");
    for (i = 0; i < n_loads && rc == RV_OK; i++) {
        g2_setup s;
        if ((rc = g2_setup_init(c, t, &loads[i], NULL, NULL, &s, e)) == RV_OK &&
            (rc = g2_ground_key(c, &s, 0, &key, e)) == RV_OK) {
            if (!first) {
                first = key;
                key = NULL;
            } else if (strcmp(first, key) != 0) {
                rc = rv_fail(e, RV_EINPUT, "%s: gives another ground than %s (a "
                             "different support stiffness?): one response "
                             "covers loads on one ground", names[i], names[0]);
            }
            if (s.f_max > *f_max)
                *f_max = s.f_max;
            if (s.duration > *duration)
                *duration = s.duration;
        }
        free(key);
        key = NULL;
        g2_setup_free(&s);
    }
    free(first);
    return rc;
}

void g2_response_free(g2_response *r)
{
    if (!r)
        return;
    free(r->key);
    free(r->x);
    free(r->hx);
    free(r->hz);
    memset(r, 0, sizeof *r);
}

static int response_alloc(g2_response *r, rv_err *e)
{
    size_t cells = r->n_nodes * r->n;
    if (r->n_nodes == 0 || r->n == 0 || cells / r->n != r->n_nodes ||
        cells > ((size_t)-1) / sizeof(double) / 2)
        return rv_fail(e, RV_EINPUT, "a response of %zu nodes by %zu steps is "
                       "too large or empty", r->n_nodes, r->n);
    r->x = malloc(r->n_nodes * sizeof *r->x);
    r->hx = malloc(cells * sizeof *r->hx);
    r->hz = malloc(cells * sizeof *r->hz);
    if (!r->x || !r->hx || !r->hz)
        return rv_fail(e, RV_EIO, "out of memory for a response of %zu nodes by "
                       "%zu steps", r->n_nodes, r->n);
    return RV_OK;
}

int g2_response_compute(const rv_ground *c, const g2_setup *s, const g2_model *m,
                        int progress, g2_response *r, rv_err *e)
{
    g2_probe p;
    double *q = NULL, *vx = NULL, *vz = NULL;
    size_t i, n = s->n_steps;
    int rc;
    memset(r, 0, sizeof *r);
    if (n < 2)
        return rv_fail(e, RV_EINPUT, "a response needs at least two time steps");
    r->f_max = s->f_max;
    r->dt = s->dt;
    r->duration = s->duration;
    r->n = n - 1;
    r->n_nodes = (size_t)m->nx;
    if ((rc = g2_ground_key(c, s, 1, &r->key, e)) || (rc = response_alloc(r, e)))
        goto done;
    q = calloc(n, sizeof *q);
    vx = malloc(r->n_nodes * n * sizeof *vx);
    vz = malloc(r->n_nodes * n * sizeof *vz);
    if (!q || !vx || !vz) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    q[1] = 1.0;   /* 1 N/m during step 1: the impulse */
    memset(&p, 0, sizeof p);
    p.surface_vx = vx;
    p.surface_vz = vz;
    if ((rc = g2_model_run(m, c->scheme, s->dt, n, q, &p, progress, e)))
        goto done;
    /* Keep steps 1..n−1: step 0 is the rest before the impulse. */
    for (i = 0; i < r->n_nodes; i++) {
        r->x[i] = m->xn[i];
        memcpy(r->hx + i * r->n, vx + i * n + 1, r->n * sizeof *vx);
        memcpy(r->hz + i * r->n, vz + i * n + 1, r->n * sizeof *vz);
    }
done:
    free(q);
    free(vx);
    free(vz);
    if (rc != RV_OK)
        g2_response_free(r);
    return rc;
}

#define G2_MADE_BY "ground2d --unit-response"

int g2_response_write(const g2_response *r, FILE *f, rv_err *e)
{
    char b1[RV_FMT_NUM], b2[RV_FMT_NUM], b3[RV_FMT_NUM];
    size_t cells = r->n_nodes * r->n;
    fprintf(f, "# format: railvib-response 1\n# key: %s\n", r->key);
    fprintf(f, "# f_max_Hz: %s\n# dt_s: %s\n# duration_s: %s\n", rv_fmt_num(r->f_max, b1),
            rv_fmt_num(r->dt, b2), rv_fmt_num(r->duration, b3));
    fprintf(f, "# steps: %zu\n# nodes: %zu\n", r->n, r->n_nodes);
    rv_cache_data_write(f);
    if (fwrite(r->x, sizeof *r->x, r->n_nodes, f) != r->n_nodes ||
        fwrite(r->hx, sizeof *r->hx, cells, f) != cells ||
        fwrite(r->hz, sizeof *r->hz, cells, f) != cells)
        return rv_fail(e, RV_EIO, "cannot write the response");
    return RV_OK;
}

int g2_response_read(FILE *f, const char *name, g2_response *r, rv_err *e)
{
    char *fmt = NULL;
    size_t line = 0, cells;
    int rc;
    memset(r, 0, sizeof *r);
    if ((rc = rv_cache_line(f, name, G2_MADE_BY, "format", &fmt, &line, e)))
        goto done;
    if (strcmp(fmt, "railvib-response 1") != 0) {
        rc = rv_fail(e, RV_EINPUT, "%s:1: format '%s' is not 'railvib-response 1'",
                     name, fmt);
        goto done;
    }
    if ((rc = rv_cache_line(f, name, G2_MADE_BY, "key", &r->key, &line, e)) ||
        (rc = rv_cache_num(f, name, G2_MADE_BY, "f_max_Hz", 1, &r->f_max, &line, e)) ||
        (rc = rv_cache_num(f, name, G2_MADE_BY, "dt_s", 1, &r->dt, &line, e)) ||
        (rc = rv_cache_num(f, name, G2_MADE_BY, "duration_s", 1, &r->duration, &line, e)) ||
        (rc = rv_cache_count(f, name, G2_MADE_BY, "steps", &r->n, &line, e)) ||
        (rc = rv_cache_count(f, name, G2_MADE_BY, "nodes", &r->n_nodes, &line, e)))
        goto done;
    cells = r->n_nodes * r->n;
    if (r->n_nodes == 0 || r->n == 0 || cells / r->n != r->n_nodes ||
        cells > ((size_t)-1) / sizeof(double) / 4) {
        rc = rv_fail(e, RV_EINPUT, "%s: a response of %zu nodes by %zu steps is too "
                     "large or empty", name, r->n_nodes, r->n);
        goto done;
    }
    if ((rc = rv_cache_data(f, name, G2_MADE_BY, r->n_nodes + 2 * cells, &line, e)) ||
        (rc = rv_cache_read_alloc(f, name, r->n_nodes, &r->x, e)) ||
        (rc = rv_cache_read_alloc(f, name, cells, &r->hx, e)) ||
        (rc = rv_cache_read_alloc(f, name, cells, &r->hz, e)) || (rc = rv_cache_end(f, name, e)))
        goto done;
done:
    free(fmt);
    if (rc != RV_OK)
        g2_response_free(r);
    return rc;
}

int g2_response_check(const g2_response *r, const char *name, const rv_ground *c,
                      const g2_setup *s, const g2_model *m, rv_err *e)
{
    char *key = NULL;
    size_t i;
    int rc = g2_ground_key(c, s, 1, &key, e);
    if (rc)
        return rc;
    if (strcmp(key, r->key) != 0)
        rc = rv_fail(e, RV_EINPUT, "%s: made for another ground than this case's "
                     "(its key: %s; this case: %s)", name, r->key, key);
    else if (r->dt != s->dt || r->n_nodes != (size_t)m->nx)
        rc = rv_fail(e, RV_EINPUT, "%s: its time step or mesh differs from this "
                     "case's (dt %g s, %zu nodes; here %g s, %d nodes)", name, r->dt,
                     r->n_nodes, s->dt, m->nx);
    else if (s->n_steps > r->n + 1)
        rc = rv_fail(e, RV_EINPUT, "%s: covers %g s; this run needs %g s: compute "
                     "it with this load among its --unit-response loads", name,
                     r->duration, s->duration);
    for (i = 0; rc == RV_OK && i < r->n_nodes; i++)
        if (r->x[i] != m->xn[i])
            rc = rv_fail(e, RV_EINPUT, "%s: its surface nodes differ from this "
                         "case's mesh", name);
    free(key);
    return rc;
}

/* Which surface nodes a run needs: all of them for the surface table, else
   those the receivers interpolate. */
static int needed_nodes(const g2_model *m, const g2_receiver *rec, size_t n_rec,
                        int want_surface, unsigned char **need, rv_err *e)
{
    size_t j;
    int a;
    *need = calloc((size_t)m->nx, 1);
    if (!*need)
        return rv_fail(e, RV_EIO, "out of memory");
    if (want_surface)
        memset(*need, 1, (size_t)m->nx);
    for (j = 0; j < n_rec; j++)
        for (a = 0; a <= m->p; a++)
            (*need)[rec[j].node0 + a] = 1;
    return RV_OK;
}

/*
 * Node i's velocities under q: v[0] = 0 and v[k] = (h * q⁺)[k − 1] with
 * q⁺[j] = q[j + 1], by FFT of size L ≥ 2(n − 1) − 1.  Both components in one
 * complex transform (hx + i·hz): the load is real, so the real and the
 * imaginary parts of the product stay apart.
 */
static void convolve_node(const g2_response *r, size_t i, const double *Qr,
                          const double *Qi, size_t L, size_t n, double *re,
                          double *im, double *vx, double *vz)
{
    size_t k, N = n - 1;
    memset(re, 0, L * sizeof *re);
    memset(im, 0, L * sizeof *im);
    memcpy(re, r->hx + i * r->n, N * sizeof *re);
    memcpy(im, r->hz + i * r->n, N * sizeof *im);
    rv_fft(re, im, L, 0);
    for (k = 0; k < L; k++) {
        double a = re[k] * Qr[k] - im[k] * Qi[k];
        double b = re[k] * Qi[k] + im[k] * Qr[k];
        re[k] = a;
        im[k] = b;
    }
    rv_fft(re, im, L, 1);
    vx[0] = 0.0;
    vz[0] = 0.0;
    for (k = 0; k < N; k++) {
        vx[k + 1] = re[k] / (double)L;
        vz[k + 1] = im[k] / (double)L;
    }
}

/* Receivers, surface peaks: as g2_model's recording does from a field. */
static void gather(const g2_model *m, const g2_receiver *rec, size_t n_rec,
                   const double *vx, const double *vz, size_t n, g2_result *res)
{
    size_t j, k;
    int a;
    for (j = 0; j < n_rec; j++)
        for (k = 0; k < n; k++) {
            double sz = 0.0, sx = 0.0;
            for (a = 0; a <= m->p; a++) {
                size_t node = (size_t)(rec[j].node0 + a);
                sz += rec[j].l[a] * vz[node * n + k];
                sx += rec[j].l[a] * vx[node * n + k];
            }
            res->vz[j * n + k] = sz;
            res->vx[j * n + k] = sx;
        }
    for (j = 0; j < res->n_surface; j++)
        for (k = 0; k < n; k++) {
            double s = hypot(vx[j * n + k], vz[j * n + k]);
            if (s > res->surface_ppv[j])
                res->surface_ppv[j] = s;
        }
}

int g2_run_convolved(const rv_ground *c, const g2_setup *s, const g2_model *m,
                     const g2_response *r, int want_surface, g2_result *res,
                     rv_err *e)
{
    g2_receiver *rec = NULL;
    unsigned char *need = NULL;
    double *Qr = NULL, *Qi = NULL, *re = NULL, *im = NULL, *vx = NULL, *vz = NULL;
    size_t n = s->n_steps, L = rv_fft_size(n > 1 ? 2 * (n - 1) : 1), i;
    int rc;
    if ((rc = g2_result_alloc(c, s, m, want_surface, res, e)))
        return rc;
    if ((rc = g2_receivers_locate(c, m, &rec, e)) ||
        (rc = needed_nodes(m, rec, res->n_rec, want_surface, &need, e)))
        goto done;
    Qr = calloc(L, sizeof *Qr);
    Qi = calloc(L, sizeof *Qi);
    re = malloc(L * sizeof *re);
    im = malloc(L * sizeof *im);
    vx = calloc((size_t)m->nx * n, sizeof *vx);
    vz = calloc((size_t)m->nx * n, sizeof *vz);
    if (!Qr || !Qi || !re || !im || !vx || !vz) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    if (n > 1) {
        memcpy(Qr, s->q + 1, (n - 1) * sizeof *Qr);
        rv_fft(Qr, Qi, L, 0);
        for (i = 0; i < (size_t)m->nx; i++)
            if (need[i])
                convolve_node(r, i, Qr, Qi, L, n, re, im, vx + i * n, vz + i * n);
    }
    gather(m, rec, res->n_rec, vx, vz, n, res);
    rc = g2_result_finish(res, e);
done:
    free(rec);
    free(need);
    free(Qr);
    free(Qi);
    free(re);
    free(im);
    free(vx);
    free(vz);
    if (rc != RV_OK)
        g2_result_free(res);
    return rc;
}
