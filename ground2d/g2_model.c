#include "g2_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_progress.h"

/* Append edges splitting [a, b] into pieces no longer than h. */
static int split(double a, double b, double h, double *edges, int *n, int cap)
{
    int k, pieces = (int)ceil((b - a) / h - 1e-9);
    if (pieces < 1)
        pieces = 1;
    for (k = 1; k <= pieces; k++) {
        if (*n >= cap)
            return -1;
        edges[(*n)++] = a + (b - a) * k / pieces;
    }
    return 0;
}

/* Pieces of split(a, b, h), without building them (in double: a mesh
   that is being sized may not fit an int). */
static double pieces_of(double a, double b, double h)
{
    double k = ceil((b - a) / h - 1e-9);
    return k < 1.0 ? 1.0 : k;
}

void g2_mesh_count(const rv_layer *layers, size_t nl, const g2_mesh_opts *o,
                   double *nex, double *nez)
{
    double top = 0.0;
    size_t i;
    if (o->footprint == RV_GROUND_FOOTPRINT_SLEEPER && o->footprint_half < o->width)
        *nex = pieces_of(0.0, o->footprint_half, o->h) +
               pieces_of(o->footprint_half, o->width, o->h);
    else
        *nex = pieces_of(0.0, o->width, o->h);
    *nez = 0.0;
    for (i = 0; i < nl && top < o->depth - 1e-9; i++) {
        double bottom = (i + 1 == nl || isnan(layers[i].thickness))
                            ? o->depth
                            : top + layers[i].thickness;
        if (bottom > o->depth)
            bottom = o->depth;
        *nez += pieces_of(top, bottom, o->h);
        top = bottom;
    }
}

static int make_edges(const rv_layer *layers, size_t nl, const g2_mesh_opts *o,
                      g2_model *m, rv_err *e)
{
    int cap_x = (int)(o->width / o->h) + 8, cap_z = (int)(o->depth / o->h) + (int)nl + 8;
    double top = 0.0;
    size_t i;
    m->xe = malloc((size_t)cap_x * sizeof *m->xe);
    m->ze = malloc((size_t)cap_z * sizeof *m->ze);
    if (!m->xe || !m->ze)
        return rv_fail(e, RV_EIO, "out of memory");
    m->xe[0] = 0.0;
    m->nex = 0;
    {
        int n = 1;
        if (o->footprint == RV_GROUND_FOOTPRINT_SLEEPER && o->footprint_half < o->width) {
            /* An element edge at the footprint's end: the pressure stops
               there. */
            if (split(0.0, o->footprint_half, o->h, m->xe, &n, cap_x) ||
                split(o->footprint_half, o->width, o->h, m->xe, &n, cap_x))
                return rv_fail(e, RV_EIO, "mesh: too many elements");
        } else if (split(0.0, o->width, o->h, m->xe, &n, cap_x)) {
            return rv_fail(e, RV_EIO, "mesh: too many elements");
        }
        m->nex = n - 1;
    }
    m->ze[0] = 0.0;
    {
        int n = 1;
        for (i = 0; i < nl && top < o->depth - 1e-9; i++) {
            double bottom = (i + 1 == nl || isnan(layers[i].thickness))
                                ? o->depth
                                : top + layers[i].thickness;
            if (bottom > o->depth)
                bottom = o->depth;
            if (split(top, bottom, o->h, m->ze, &n, cap_z))
                return rv_fail(e, RV_EIO, "mesh: too many elements");
            top = bottom;
        }
        m->nez = n - 1;
    }
    return RV_OK;
}

static void material_init(g2_material *mt, const rv_layer *l, double f1,
                          double f2)
{
    double w1 = 2.0 * M_PI * f1, w2 = 2.0 * M_PI * f2;
    mt->E = l->E;
    mt->nu = l->nu;
    mt->rho = l->rho;
    mt->damping = l->damping;
    mt->mu = l->E / (2.0 * (1.0 + l->nu));
    mt->lambda = l->E * l->nu / ((1.0 + l->nu) * (1.0 - 2.0 * l->nu));
    mt->cs = sqrt(mt->mu / l->rho);
    mt->cp = sqrt((mt->lambda + 2.0 * mt->mu) / l->rho);
    /* ζ(ω) = α/2ω + βω/2 equals the layer's ratio at ω1 and ω2. */
    mt->alpha = 2.0 * l->damping * w1 * w2 / (w1 + w2);
    mt->beta = 2.0 * l->damping / (w1 + w2);
}

/* Layer of an element: the one containing its mid-depth. */
static int layer_of(const rv_layer *layers, size_t nl, double z, double depth)
{
    double top = 0.0;
    size_t i;
    for (i = 0; i < nl; i++) {
        double bottom = (i + 1 == nl || isnan(layers[i].thickness))
                            ? depth
                            : top + layers[i].thickness;
        if (z < bottom)
            return (int)i;
        top = bottom;
    }
    return (int)nl - 1;
}

/*
 * Element stiffness of a hx × hz rectangle (plane strain, GLL quadrature),
 * DOFs ordered (a + (p+1)·b) × {x, z}.
 */
static void element_stiffness(const g2_gll *g, const g2_material *mt, double hx,
                              double hz, double *Ke)
{
    const int q = g->p + 1, nd = 2 * q * q;
    const double jx = 2.0 / hx, jz = 2.0 / hz, det = 0.25 * hx * hz;
    const double l2m = mt->lambda + 2.0 * mt->mu, la = mt->lambda, mu = mt->mu;
    int a, b, i, j;
    memset(Ke, 0, (size_t)nd * (size_t)nd * sizeof *Ke);
    /* At quadrature point (a, b): dN_ij/dx = jx·d[a][i]·δ(j,b),
       dN_ij/dz = jz·δ(i,a)·d[b][j]. */
    for (b = 0; b < q; b++) {
        for (a = 0; a < q; a++) {
            double w = g->w[a] * g->w[b] * det;
            double gx[2 * (G2_MAX_ORDER + 1)], gz[2 * (G2_MAX_ORDER + 1)];
            int nodes[2 * (G2_MAX_ORDER + 1)], nn = 0, s, t;
            /* Nodes with a non-zero gradient here: row b (x-derivative)
               and column a (z-derivative). */
            for (i = 0; i < q; i++) {
                nodes[nn] = i + q * b;
                gx[nn] = jx * g->d[a][i];
                gz[nn] = (i == a) ? jz * g->d[b][b] : 0.0;
                nn++;
            }
            for (j = 0; j < q; j++) {
                if (j == b)
                    continue;
                nodes[nn] = a + q * j;
                gx[nn] = 0.0;
                gz[nn] = jz * g->d[b][j];
                nn++;
            }
            for (s = 0; s < nn; s++) {
                for (t = 0; t < nn; t++) {
                    int I = 2 * nodes[s], J = 2 * nodes[t];
                    /* σ = D ε, ε = (u_x,x, u_z,z, u_x,z + u_z,x) */
                    Ke[(size_t)I * nd + J] += w * (l2m * gx[s] * gx[t] + mu * gz[s] * gz[t]);
                    Ke[(size_t)I * nd + J + 1] += w * (la * gx[s] * gz[t] + mu * gz[s] * gx[t]);
                    Ke[(size_t)(I + 1) * nd + J] += w * (la * gz[s] * gx[t] + mu * gx[s] * gz[t]);
                    Ke[(size_t)(I + 1) * nd + J + 1] += w * (l2m * gz[s] * gz[t] + mu * gx[s] * gx[t]);
                }
            }
        }
    }
}

static int node_coordinates(g2_model *m)
{
    int ix, a, iz;
    m->nx = m->nex * m->p + 1;
    m->nz = m->nez * m->p + 1;
    m->xn = malloc((size_t)m->nx * sizeof *m->xn);
    m->zn = malloc((size_t)m->nz * sizeof *m->zn);
    if (!m->xn || !m->zn)
        return -1;
    for (ix = 0; ix < m->nex; ix++)
        for (a = 0; a <= m->p; a++)
            m->xn[ix * m->p + a] = m->xe[ix] + 0.5 * (m->gll.x[a] + 1.0) *
                                                   (m->xe[ix + 1] - m->xe[ix]);
    for (iz = 0; iz < m->nez; iz++)
        for (a = 0; a <= m->p; a++)
            m->zn[iz * m->p + a] = m->ze[iz] + 0.5 * (m->gll.x[a] + 1.0) *
                                                   (m->ze[iz + 1] - m->ze[iz]);
    m->n_nodes = m->nx * m->nz;
    m->n_dof = 2 * m->n_nodes;
    return 0;
}

static int assemble(g2_model *m, rv_err *e)
{
    const int q = m->p + 1, nd = 2 * q * q;
    rv_triplets tk, tb;
    double *Ke = malloc((size_t)nd * (size_t)nd * sizeof *Ke);
    int *dof = malloc((size_t)nd * sizeof *dof);
    int ix, iz, a, b, s, t, rc;
    size_t guess = (size_t)m->nex * (size_t)m->nez * (size_t)nd * (size_t)nd;
    if (!Ke || !dof) {
        free(Ke);
        free(dof);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    if ((rc = rv_triplets_init(&tk, m->n_dof, guess, e))) {
        free(Ke);
        free(dof);
        return rc;
    }
    if ((rc = rv_triplets_init(&tb, m->n_dof, guess, e))) {
        rv_triplets_free(&tk);
        free(Ke);
        free(dof);
        return rc;
    }
    for (iz = 0; iz < m->nez && rc == RV_OK; iz++) {
        for (ix = 0; ix < m->nex && rc == RV_OK; ix++) {
            const g2_material *mt = &m->mat[m->elem_mat[ix + m->nex * iz]];
            double hx = m->xe[ix + 1] - m->xe[ix], hz = m->ze[iz + 1] - m->ze[iz];
            element_stiffness(&m->gll, mt, hx, hz, Ke);
            for (b = 0; b < q; b++)
                for (a = 0; a < q; a++) {
                    int node = (ix * m->p + a) + m->nx * (iz * m->p + b);
                    double w = m->gll.w[a] * m->gll.w[b] * 0.25 * hx * hz;
                    dof[2 * (a + q * b)] = 2 * node;
                    dof[2 * (a + q * b) + 1] = 2 * node + 1;
                    m->M[2 * node] += mt->rho * w;
                    m->M[2 * node + 1] += mt->rho * w;
                    m->C[2 * node] += mt->alpha * mt->rho * w;
                    m->C[2 * node + 1] += mt->alpha * mt->rho * w;
                }
            for (s = 0; s < nd && rc == RV_OK; s++)
                for (t = 0; t < nd && rc == RV_OK; t++) {
                    double k = Ke[(size_t)s * nd + t];
                    if (k == 0.0)
                        continue;
                    rc = rv_triplets_add(&tk, dof[s], dof[t], k, e);
                    if (rc == RV_OK && mt->beta > 0.0)
                        rc = rv_triplets_add(&tb, dof[s], dof[t], mt->beta * k, e);
                }
        }
    }
    free(Ke);
    free(dof);
    if (rc == RV_OK)
        rc = rv_csc_from_triplets(&tk, &m->K, e);
    if (rc == RV_OK)
        rc = rv_csc_from_triplets(&tb, &m->Kb, e);
    rv_triplets_free(&tk);
    rv_triplets_free(&tb);
    return rc;
}

/* Dashpots (and springs) on the right side and the bottom. */
static void boundaries(g2_model *m, int kind)
{
    int ix, iz, a;
    const double aN = 1.0, aT = 0.5;   /* Liu et al., 2D */
    for (iz = 0; iz < m->nez; iz++) {  /* right side, x = width: normal x */
        const g2_material *mt = &m->mat[m->elem_mat[(m->nex - 1) + m->nex * iz]];
        double hz = m->ze[iz + 1] - m->ze[iz];
        for (a = 0; a <= m->p; a++) {
            int J = iz * m->p + a, node = (m->nx - 1) + m->nx * J;
            double w = m->gll.w[a] * 0.5 * hz;
            double R = hypot(m->width, m->zn[J]);
            m->C[2 * node] += mt->rho * mt->cp * w;
            m->C[2 * node + 1] += mt->rho * mt->cs * w;
            if (kind == RV_GROUND_BOUNDARY_VISCOUS_SPRING) {
                m->Ks[2 * node] += aN * mt->mu / R * w;
                m->Ks[2 * node + 1] += aT * mt->mu / R * w;
            }
        }
    }
    for (ix = 0; ix < m->nex; ix++) {  /* bottom, z = depth: normal z */
        const g2_material *mt = &m->mat[m->elem_mat[ix + m->nex * (m->nez - 1)]];
        double hx = m->xe[ix + 1] - m->xe[ix];
        for (a = 0; a <= m->p; a++) {
            int I = ix * m->p + a, node = I + m->nx * (m->nz - 1);
            double w = m->gll.w[a] * 0.5 * hx;
            double R = hypot(m->xn[I], m->depth);
            m->C[2 * node + 1] += mt->rho * mt->cp * w;
            m->C[2 * node] += mt->rho * mt->cs * w;
            if (kind == RV_GROUND_BOUNDARY_VISCOUS_SPRING) {
                m->Ks[2 * node + 1] += aN * mt->mu / R * w;
                m->Ks[2 * node] += aT * mt->mu / R * w;
            }
        }
    }
}

/* Unit line load (1 N/m over the whole section): half on the half model. */
static void load_vector(g2_model *m, const g2_mesh_opts *o)
{
    int ix, a;
    if (o->footprint == RV_GROUND_FOOTPRINT_POINT || o->footprint_half <= 0.0) {
        m->load[1] = 0.5;
        return;
    }
    /* Uniform pressure 1/(2·b) over 0 <= x <= b, lumped with GLL weights. */
    for (ix = 0; ix < m->nex && m->xe[ix] < o->footprint_half - 1e-9; ix++) {
        double hx = m->xe[ix + 1] - m->xe[ix];
        for (a = 0; a <= m->p; a++) {
            int node = ix * m->p + a;
            m->load[2 * node + 1] += m->gll.w[a] * 0.5 * hx / (2.0 * o->footprint_half);
        }
    }
}

/* Largest eigenvalue of M⁻¹(K + Ks) by power iteration (an estimate from
   below, hence the margin where it is used). */
static double max_eigenvalue(const g2_model *m, double *x, double *y)
{
    int it, i;
    double lam = 0.0;
    for (i = 0; i < m->n_dof; i++)
        x[i] = m->fixed[i] ? 0.0 : 1.0 + 0.1 * sin(1.7 * i);
    for (it = 0; it < 60; it++) {
        double nx = 0.0, ny = 0.0, dot = 0.0;
        memset(y, 0, (size_t)m->n_dof * sizeof *y);
        rv_csc_gemv_add(&m->K, x, y);
        for (i = 0; i < m->n_dof; i++) {
            y[i] = m->fixed[i] ? 0.0 : (y[i] + m->Ks[i] * x[i]) / m->M[i];
            dot += x[i] * y[i] * m->M[i];
            nx += x[i] * x[i] * m->M[i];
        }
        lam = dot / nx;
        for (i = 0; i < m->n_dof; i++)
            ny += y[i] * y[i];
        ny = sqrt(ny);
        for (i = 0; i < m->n_dof; i++)
            x[i] = y[i] / ny;
    }
    return lam;
}

int g2_model_build(const rv_layer *layers, size_t nl, const g2_mesh_opts *o,
                   g2_model *m, rv_err *e)
{
    size_t i;
    int ix, iz, rc;
    memset(m, 0, sizeof *m);
    m->width = o->width;
    m->depth = o->depth;
    m->linear_solver = o->linear_solver;
    if (g2_gll_init(&m->gll, o->order) != 0)
        return rv_fail(e, RV_EINPUT, "ground.mesh.order %d is outside 1..%d",
                       o->order, G2_MAX_ORDER);
    m->p = o->order;
    m->n_mat = nl;
    m->mat = calloc(nl, sizeof *m->mat);
    if (!m->mat)
        return rv_fail(e, RV_EIO, "out of memory");
    m->cs_min = HUGE_VAL;
    for (i = 0; i < nl; i++) {
        material_init(&m->mat[i], &layers[i], o->f1, o->f2);
        if (m->mat[i].cs < m->cs_min)
            m->cs_min = m->mat[i].cs;
    }
    if ((rc = make_edges(layers, nl, o, m, e)))
        goto fail;
    if (node_coordinates(m) != 0) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto fail;
    }
    m->elem_mat = malloc((size_t)m->nex * (size_t)m->nez * sizeof *m->elem_mat);
    m->M = calloc((size_t)m->n_dof, sizeof *m->M);
    m->C = calloc((size_t)m->n_dof, sizeof *m->C);
    m->Ks = calloc((size_t)m->n_dof, sizeof *m->Ks);
    m->fixed = calloc((size_t)m->n_dof, 1);
    m->load = calloc((size_t)m->n_dof, sizeof *m->load);
    if (!m->elem_mat || !m->M || !m->C || !m->Ks || !m->fixed || !m->load) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto fail;
    }
    for (iz = 0; iz < m->nez; iz++)
        for (ix = 0; ix < m->nex; ix++)
            m->elem_mat[ix + m->nex * iz] =
                layer_of(layers, nl, 0.5 * (m->ze[iz] + m->ze[iz + 1]), o->depth);
    /* A run by convolution needs the mesh's nodes only. */
    if (o->geometry_only)
        return RV_OK;
    if ((rc = assemble(m, e)))
        goto fail;
    boundaries(m, o->boundary);
    for (iz = 0; iz < m->nz; iz++)
        m->fixed[2 * (m->nx * iz)] = 1;   /* symmetry: u_x = 0 at x = 0 */
    load_vector(m, o);
    {
        double *x = malloc((size_t)m->n_dof * sizeof *x);
        double *y = malloc((size_t)m->n_dof * sizeof *y);
        double lam, omega, zeta = 0.0;
        if (!x || !y) {
            free(x);
            free(y);
            rc = rv_fail(e, RV_EIO, "out of memory");
            goto fail;
        }
        lam = max_eigenvalue(m, x, y);
        free(x);
        free(y);
        omega = sqrt(1.1 * lam);  /* 10 % above the estimate */
        for (i = 0; i < nl; i++)
            if (0.5 * m->mat[i].beta * omega > zeta)
                zeta = 0.5 * m->mat[i].beta * omega;
        m->dt_stable = 2.0 / omega * (sqrt(1.0 + zeta * zeta) - zeta);
    }
    return RV_OK;
fail:
    g2_model_free(m);
    return rc;
}

void g2_model_free(g2_model *m)
{
    if (!m)
        return;
    free(m->xe);
    free(m->ze);
    free(m->xn);
    free(m->zn);
    free(m->elem_mat);
    free(m->mat);
    rv_csc_free(&m->K);
    rv_csc_free(&m->Kb);
    free(m->M);
    free(m->C);
    free(m->Ks);
    free(m->fixed);
    free(m->load);
    memset(m, 0, sizeof *m);
}

int g2_receiver_at(const g2_model *m, double x, g2_receiver *r, rv_err *e)
{
    int ix;
    double xi;
    if (!(x >= 0.0) || x > m->width)
        return rv_fail(e, RV_EINPUT, "receiver at %g m is outside the model "
                       "(0 to %g m): widen ground.width", x, m->width);
    for (ix = 0; ix < m->nex - 1 && x > m->xe[ix + 1]; ix++)
        ;
    xi = 2.0 * (x - m->xe[ix]) / (m->xe[ix + 1] - m->xe[ix]) - 1.0;
    r->x = x;
    r->node0 = ix * m->p;
    g2_gll_basis(&m->gll, xi, r->l);
    return RV_OK;
}

/* The probes' records of a velocity field at step k. */
static void record(const g2_model *m, const double *v, size_t k, size_t n,
                   const g2_probe *p)
{
    size_t j;
    int i;
    for (j = 0; j < p->n_rec; j++) {
        double sz = 0.0, sx = 0.0;
        int a;
        for (a = 0; a <= m->p; a++) {
            int node = p->rec[j].node0 + a;
            sz += p->rec[j].l[a] * v[2 * node + 1];
            sx += p->rec[j].l[a] * v[2 * node];
        }
        p->vz[j * n + k] = sz;
        p->vx[j * n + k] = sx;
    }
    if (p->surface_ppv)
        for (i = 0; i < m->nx; i++) {
            double s = hypot(v[2 * i], v[2 * i + 1]);
            if (s > p->surface_ppv[i])
                p->surface_ppv[i] = s;
        }
    if (p->surface_vz)
        for (i = 0; i < m->nx; i++) {
            p->surface_vx[(size_t)i * n + k] = v[2 * i];
            p->surface_vz[(size_t)i * n + k] = v[2 * i + 1];
        }
}

static int check_field(const double *v, int nd, size_t k, double dt, rv_err *e)
{
    int i;
    for (i = 0; i < nd; i += 1 + nd / 64)
        if (!isfinite(v[i]))
            return rv_fail(e, RV_ENUM, "step %zu (t = %.6g s): the ground "
                           "velocity is not finite (divergence)", k, (double)k * dt);
    return RV_OK;
}

static int effective_matrix(const g2_model *m, double a0, double a1, rv_csc *A,
                            rv_err *e);

int g2_model_effective(const g2_model *m, double dt, rv_csc *A, rv_err *e)
{
    /* average acceleration: β = 1/4, γ = 1/2 */
    return effective_matrix(m, 4.0 / (dt * dt), 2.0 / dt, A, e);
}

/* The Newmark effective matrix, with the held DOFs made identity rows. */
static int effective_matrix(const g2_model *m, double a0, double a1, rv_csc *A,
                            rv_err *e)
{
    rv_triplets t;
    int j, k, rc;
    if ((rc = rv_triplets_init(&t, m->n_dof, (size_t)m->K.p[m->n_dof] +
                               (size_t)m->Kb.p[m->n_dof] + (size_t)m->n_dof, e)))
        return rc;
    for (j = 0; j < m->n_dof && rc == RV_OK; j++) {
        if (m->fixed[j]) {
            rc = rv_triplets_add(&t, j, j, 1.0, e);
            continue;
        }
        rc = rv_triplets_add(&t, j, j, m->Ks[j] + a0 * m->M[j] + a1 * m->C[j], e);
        for (k = m->K.p[j]; k < m->K.p[j + 1] && rc == RV_OK; k++)
            if (!m->fixed[m->K.i[k]])
                rc = rv_triplets_add(&t, m->K.i[k], j, m->K.x[k], e);
        for (k = m->Kb.p[j]; k < m->Kb.p[j + 1] && rc == RV_OK; k++)
            if (!m->fixed[m->Kb.i[k]])
                rc = rv_triplets_add(&t, m->Kb.i[k], j, a1 * m->Kb.x[k], e);
    }
    if (rc == RV_OK)
        rc = rv_csc_from_triplets(&t, A, e);
    rv_triplets_free(&t);
    return rc;
}

static int run_implicit(const g2_model *m, double dt, size_t n, const double *q,
                        const g2_probe *p, int progress, rv_err *e)
{
    const int nd = m->n_dof;
    const double be = 0.25, ga = 0.5;
    const double a0 = 1.0 / (be * dt * dt), a1 = ga / (be * dt), a2 = 1.0 / (be * dt),
                 a3 = 1.0 / (2.0 * be) - 1.0, a4 = ga / be - 1.0,
                 a5 = dt * (ga / (2.0 * be) - 1.0);
    rv_csc A;
    rv_lu *lu = NULL;
    double *u = calloc((size_t)nd, sizeof *u), *v = calloc((size_t)nd, sizeof *v);
    double *acc = calloc((size_t)nd, sizeof *acc), *f = malloc((size_t)nd * sizeof *f);
    double *w = malloc((size_t)nd * sizeof *w), *un = malloc((size_t)nd * sizeof *un);
    size_t k;
    int i, rc;
    rv_progress pr;
    memset(&A, 0, sizeof A);
    rv_progress_start(&pr, "ground2d", "time stepping", "steps", (double)n, progress);
    if (!u || !v || !acc || !f || !w || !un) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    if ((rc = effective_matrix(m, a0, a1, &A, e)) ||
        (rc = rv_lu_factor_with(&A, "ground (Newmark effective)", m->linear_solver,
                                &lu, e)))
        goto done;
    /* At rest at t = 0, before the load changes. */
    record(m, v, 0, n, p);
    for (k = 1; k < n; k++) {
        /* f = q·load + M(a0 u + a2 v + a3 a) + (C + Kβ)(a1 u + a4 v + a5 a);
           Kβ w matrix-free, as −Kβ(−w) (half the time of the assembled
           product, measured) */
        for (i = 0; i < nd; i++) {
            f[i] = q[k] * m->load[i] +
                   m->M[i] * (a0 * u[i] + a2 * v[i] + a3 * acc[i]);
            w[i] = a1 * u[i] + a4 * v[i] + a5 * acc[i];
            f[i] += m->C[i] * w[i];
            w[i] = -w[i];
        }
        g2_model_internal_force(m, NULL, w, f);
        for (i = 0; i < nd; i++)
            if (m->fixed[i])
                f[i] = 0.0;
        if ((rc = rv_lu_solve(lu, f, un, e)))
            goto done;
        for (i = 0; i < nd; i++) {
            double an = a0 * (un[i] - u[i]) - a2 * v[i] - a3 * acc[i];
            v[i] += dt * ((1.0 - ga) * acc[i] + ga * an);
            acc[i] = an;
            u[i] = un[i];
        }
        record(m, v, k, n, p);
        /* Every step: a step of a large mesh takes a while. */
        rv_progress_update(&pr, (double)k);
        if (k % 64 == 0 && (rc = check_field(v, nd, k, dt, e)))
            goto done;
    }
    rv_progress_update(&pr, (double)n);
    rc = check_field(v, nd, n, dt, e);
done:
    rv_progress_end(&pr);
    rv_lu_free(&lu);
    rv_csc_free(&A);
    free(u);
    free(v);
    free(acc);
    free(f);
    free(w);
    free(un);
    return rc;
}

/* The kernel of g2_model_internal_force for q points per edge; inlined
   with q a constant, so the compiler unrolls and vectorizes the short
   loops of the common orders. */
static inline __attribute__((always_inline)) void
internal_force_q(const g2_model *m, const double *u, const double *v, double *r,
                 const int q)
{
    enum { Q = G2_MAX_ORDER + 1 };
    const int p = q - 1, nx = m->nx;
    const double *w = m->gll.w;
    double ux[Q * Q], uz[Q * Q], sxx[Q * Q], szz[Q * Q], sxz[Q * Q];
    double dT[Q][Q];   /* dT[i][a] = d[a][i]: the scatter runs along rows */
    int ix, iz, a, b, i;
    for (a = 0; a < q; a++)
        for (i = 0; i < q; i++)
            dT[i][a] = m->gll.d[a][i];
    for (iz = 0; iz < m->nez; iz++) {
        const double hz = m->ze[iz + 1] - m->ze[iz], jz = 2.0 / hz;
        for (ix = 0; ix < m->nex; ix++) {
            const g2_material *mt = &m->mat[m->elem_mat[ix + m->nex * iz]];
            const double hx = m->xe[ix + 1] - m->xe[ix], jx = 2.0 / hx;
            const double det = 0.25 * hx * hz, la = mt->lambda, mu = mt->mu;
            const double l2m = la + 2.0 * mu, be = v ? mt->beta : 0.0;
            const int base = ix * p + nx * iz * p;
            /* gather u + β·v of the element's nodes (u NULL: 0) */
            if (!u && be == 0.0)
                continue;
            for (b = 0; b < q; b++) {
                const int row = 2 * (base + nx * b);
                for (a = 0; a < q; a++) {
                    const int i0 = row + 2 * a;
                    ux[a + q * b] = (u ? u[i0] : 0.0) + (be != 0.0 ? be * v[i0] : 0.0);
                    uz[a + q * b] = (u ? u[i0 + 1] : 0.0) + (be != 0.0 ? be * v[i0 + 1] : 0.0);
                }
            }
            /* strains and weighted stresses at the GLL points */
            for (b = 0; b < q; b++)
                for (a = 0; a < q; a++) {
                    double xux = 0.0, xuz = 0.0, zux = 0.0, zuz = 0.0, W;
                    for (i = 0; i < q; i++) {
                        xux += m->gll.d[a][i] * ux[i + q * b];
                        xuz += m->gll.d[a][i] * uz[i + q * b];
                        zux += m->gll.d[b][i] * ux[a + q * i];
                        zuz += m->gll.d[b][i] * uz[a + q * i];
                    }
                    xux *= jx;
                    xuz *= jx;
                    zux *= jz;
                    zuz *= jz;
                    W = w[a] * w[b] * det;
                    sxx[a + q * b] = W * (l2m * xux + la * zuz);
                    szz[a + q * b] = W * (la * xux + l2m * zuz);
                    sxz[a + q * b] = W * mu * (zux + xuz);
                }
            /* scatter the nodal forces ∫ Bᵀσ */
            for (b = 0; b < q; b++) {
                const int row = 2 * (base + nx * b);
                for (a = 0; a < q; a++) {
                    double fx = 0.0, fz = 0.0, gx = 0.0, gz = 0.0;
                    for (i = 0; i < q; i++) {
                        fx += dT[a][i] * sxx[i + q * b];
                        fz += dT[a][i] * sxz[i + q * b];
                        gx += dT[b][i] * sxz[a + q * i];
                        gz += dT[b][i] * szz[a + q * i];
                    }
                    r[row + 2 * a] -= jx * fx + jz * gx;
                    r[row + 2 * a + 1] -= jx * fz + jz * gz;
                }
            }
        }
    }
}

void g2_model_internal_force(const g2_model *m, const double *u, const double *v,
                             double *r)
{
    switch (m->p + 1) {
    case 2: internal_force_q(m, u, v, r, 2); break;
    case 3: internal_force_q(m, u, v, r, 3); break;
    case 5: internal_force_q(m, u, v, r, 5); break;
    default: internal_force_q(m, u, v, r, m->p + 1); break;
    }
}

static int run_explicit(const g2_model *m, double dt, size_t n, const double *q,
                        const g2_probe *p, int progress, rv_err *e)
{
    const int nd = m->n_dof;
    double *u = calloc((size_t)nd, sizeof *u), *v = calloc((size_t)nd, sizeof *v);
    double *r = malloc((size_t)nd * sizeof *r), *vold = malloc((size_t)nd * sizeof *vold);
    double *cm = malloc((size_t)nd * sizeof *cm), *cp = malloc((size_t)nd * sizeof *cp);
    double *vmid = malloc((size_t)nd * sizeof *vmid);
    size_t k;
    int i, rc = RV_OK;
    rv_progress pr;
    rv_progress_start(&pr, "ground2d", "time stepping", "steps", (double)n, progress);
    if (!u || !v || !r || !vold || !cm || !cp || !vmid) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    if (dt > m->dt_stable * (1.0 + 1e-12)) {
        rc = rv_fail(e, RV_ENUM, "ground.dt = %g s exceeds the explicit "
                     "stability limit %g s", dt, m->dt_stable);
        goto done;
    }
    for (i = 0; i < nd; i++) {
        double a = 0.5 * dt * m->C[i];
        cm[i] = m->fixed[i] ? 0.0 : (m->M[i] - a) / (m->M[i] + a);
        cp[i] = m->fixed[i] ? 0.0 : dt / (m->M[i] + a);
    }
    for (k = 0; k < n; k++) {
        /* r = f − Ks u − K u − Kβ v⁻, the stiffness terms element by element
           (matrix-free: no matrix streams through memory each step) */
        for (i = 0; i < nd; i++)
            r[i] = q[k] * m->load[i] - m->Ks[i] * u[i];
        g2_model_internal_force(m, u, v, r);
        for (i = 0; i < nd; i++) {
            vold[i] = v[i];
            v[i] = cm[i] * v[i] + cp[i] * r[i];
            u[i] += dt * v[i];
            /* Velocity at t_k: the mean of the half steps either side. */
            vmid[i] = 0.5 * (v[i] + vold[i]);
        }
        record(m, vmid, k, n, p);
        if (k % 256 == 0) {
            if ((rc = check_field(v, nd, k, dt, e)))
                goto done;
        }
        /* Every step: a step of a large mesh takes a while. */
        rv_progress_update(&pr, (double)k);
    }
    rv_progress_update(&pr, (double)n);
    rc = check_field(v, nd, n, dt, e);
done:
    rv_progress_end(&pr);
    free(u);
    free(v);
    free(r);
    free(vold);
    free(cm);
    free(cp);
    free(vmid);
    return rc;
}

int g2_model_run(const g2_model *m, int scheme, double dt, size_t n,
                 const double *q, const g2_probe *p, int progress, rv_err *e)
{
    if (p->surface_ppv)
        memset(p->surface_ppv, 0, (size_t)m->nx * sizeof *p->surface_ppv);
    if (scheme == G2_SCHEME_EXPLICIT)
        return run_explicit(m, dt, n, q, p, progress, e);
    return run_implicit(m, dt, n, q, p, progress, e);
}
