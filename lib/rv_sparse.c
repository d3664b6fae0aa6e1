#include "rv_sparse.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cholmod.h>
#include <umfpack.h>

int rv_triplets_init(rv_triplets *t, int n, size_t cap, rv_err *e)
{
    memset(t, 0, sizeof *t);
    t->n = n;
    if (cap < 16)
        cap = 16;
    t->i = malloc(cap * sizeof *t->i);
    t->j = malloc(cap * sizeof *t->j);
    t->x = malloc(cap * sizeof *t->x);
    if (!t->i || !t->j || !t->x) {
        rv_triplets_free(t);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    t->cap = cap;
    return RV_OK;
}

int rv_triplets_add(rv_triplets *t, int i, int j, double x, rv_err *e)
{
    if (i < 0 || j < 0 || i >= t->n || j >= t->n)
        return rv_fail(e, RV_ENUM, "internal: matrix entry (%d,%d) outside "
                       "order %d", i, j, t->n);
    if (t->nnz == t->cap) {
        size_t cap = 2 * t->cap;
        int *ni = realloc(t->i, cap * sizeof *ni);
        int *nj;
        double *nx;
        if (!ni)
            return rv_fail(e, RV_EIO, "out of memory");
        t->i = ni;
        nj = realloc(t->j, cap * sizeof *nj);
        if (!nj)
            return rv_fail(e, RV_EIO, "out of memory");
        t->j = nj;
        nx = realloc(t->x, cap * sizeof *nx);
        if (!nx)
            return rv_fail(e, RV_EIO, "out of memory");
        t->x = nx;
        t->cap = cap;
    }
    t->i[t->nnz] = i;
    t->j[t->nnz] = j;
    t->x[t->nnz] = x;
    t->nnz++;
    return RV_OK;
}

int rv_triplets_add_outer(rv_triplets *t, int m, const int *idx,
                          const double *w, double x, rv_err *e)
{
    int a, b, rc;
    if (x == 0.0)
        return RV_OK;
    for (a = 0; a < m; a++)
        for (b = 0; b < m; b++)
            if ((rc = rv_triplets_add(t, idx[a], idx[b], x * w[a] * w[b], e)))
                return rc;
    return RV_OK;
}

void rv_triplets_free(rv_triplets *t)
{
    if (!t)
        return;
    free(t->i);
    free(t->j);
    free(t->x);
    memset(t, 0, sizeof *t);
}

static int csc_alloc(rv_csc *a, int n, size_t nnz, rv_err *e)
{
    a->n = n;
    a->p = calloc((size_t)n + 1, sizeof *a->p);
    a->i = malloc((nnz ? nnz : 1) * sizeof *a->i);
    a->x = malloc((nnz ? nnz : 1) * sizeof *a->x);
    if (!a->p || !a->i || !a->x) {
        rv_csc_free(a);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    return RV_OK;
}

int rv_csc_from_triplets(const rv_triplets *t, rv_csc *a, rv_err *e)
{
    int status, rc;
    memset(a, 0, sizeof *a);
    if ((rc = csc_alloc(a, t->n, t->nnz, e)) != RV_OK)
        return rc;
    /* UMFPACK's converter sums duplicates and sorts rows in each column. */
    status = umfpack_di_triplet_to_col(t->n, t->n, (int)t->nnz, t->i, t->j,
                                       t->x, a->p, a->i, a->x, NULL);
    if (status != UMFPACK_OK) {
        rv_csc_free(a);
        return rv_fail(e, RV_EIO, "sparse assembly failed (UMFPACK status %d)",
                       status);
    }
    return RV_OK;
}

int rv_csc_add(const rv_csc *a, double alpha, const rv_csc *b, double beta,
               rv_csc *c, rv_err *e)
{
    rv_triplets t;
    int j, k, rc;
    size_t nnz = (size_t)a->p[a->n] + (size_t)b->p[b->n];
    if ((rc = rv_triplets_init(&t, a->n, nnz, e)) != RV_OK)
        return rc;
    for (j = 0; j < a->n; j++) {
        for (k = a->p[j]; k < a->p[j + 1]; k++)
            if ((rc = rv_triplets_add(&t, a->i[k], j, alpha * a->x[k], e)))
                goto done;
        for (k = b->p[j]; k < b->p[j + 1]; k++)
            if ((rc = rv_triplets_add(&t, b->i[k], j, beta * b->x[k], e)))
                goto done;
    }
    rc = rv_csc_from_triplets(&t, c, e);
done:
    rv_triplets_free(&t);
    return rc;
}

void rv_csc_gemv_add(const rv_csc *a, const double *x, double *y)
{
    int j, k;
    for (j = 0; j < a->n; j++) {
        double xj = x[j];
        if (xj == 0.0)
            continue;
        for (k = a->p[j]; k < a->p[j + 1]; k++)
            y[a->i[k]] += a->x[k] * xj;
    }
}

double rv_csc_quad(const rv_csc *a, const double *x)
{
    int j, k;
    double s = 0.0;
    for (j = 0; j < a->n; j++)
        for (k = a->p[j]; k < a->p[j + 1]; k++)
            s += x[a->i[k]] * a->x[k] * x[j];
    return s;
}

void rv_csc_free(rv_csc *a)
{
    if (!a)
        return;
    free(a->p);
    free(a->i);
    free(a->x);
    memset(a, 0, sizeof *a);
}

struct rv_lu {
    const rv_csc *a;
    int kind;      /* RV_SOLVER_* */
    /* UMFPACK */
    void *numeric;
    double control[UMFPACK_CONTROL];
    int *wi;       /* UMFPACK work arrays, owned here so solves allocate none */
    double *w;
    /* CHOLMOD */
    cholmod_common cc;
    int cc_started;
    cholmod_factor *L;
    cholmod_dense *X, *Y, *E;   /* solution and workspace, reused by solves */
};

/* Cholesky factor of a symmetric positive definite a (its upper triangle),
   by CHOLMOD with its default ordering (AMD or METIS, tried and the best
   kept) and supernodal/simplicial choice. */
static int chol_factor(rv_lu *lu, const char *what, rv_err *e)
{
    const rv_csc *a = lu->a;
    cholmod_sparse A;
    memset(&A, 0, sizeof A);
    cholmod_start(&lu->cc);
    lu->cc_started = 1;
    lu->cc.print = 0;
    lu->cc.error_handler = NULL;
    A.nrow = A.ncol = (size_t)a->n;
    A.nzmax = (size_t)a->p[a->n];
    A.p = a->p;
    A.i = a->i;
    A.x = a->x;
    A.stype = 1;               /* symmetric: the upper triangle is used */
    A.itype = CHOLMOD_INT;
    A.xtype = CHOLMOD_REAL;
    A.dtype = CHOLMOD_DOUBLE;
    A.sorted = 1;
    A.packed = 1;
    lu->L = cholmod_analyze(&A, &lu->cc);
    if (!lu->L)
        return rv_fail(e, lu->cc.status == CHOLMOD_OUT_OF_MEMORY ? RV_EIO : RV_ENUM,
                       "analysing the %s matrix failed (CHOLMOD status %d)", what,
                       lu->cc.status);
    cholmod_factorize(&A, lu->L, &lu->cc);
    if (lu->cc.status == CHOLMOD_NOT_POSDEF)
        return rv_fail(e, RV_ENUM, "the %s matrix is not positive definite "
                       "(column %d): a part of the model is not held, or the "
                       "matrix is not symmetric positive definite (use UMFPACK)",
                       what, (int)lu->L->minor);
    if (lu->cc.status != CHOLMOD_OK)
        return rv_fail(e, RV_ENUM, "factorizing the %s matrix failed (CHOLMOD "
                       "status %d)", what, lu->cc.status);
    {
        double rc = cholmod_rcond(lu->L, &lu->cc);
        if (!(rc > 1e-14))
            return rv_fail(e, RV_ENUM, "the %s matrix is numerically singular "
                           "(reciprocal condition estimate %.3g)", what, rc);
    }
    return RV_OK;
}

int rv_lu_factor(const rv_csc *a, const char *what, rv_lu **out, rv_err *e)
{
    return rv_lu_factor_with(a, what, RV_SOLVER_UMFPACK, out, e);
}

int rv_lu_factor_with(const rv_csc *a, const char *what, int kind, rv_lu **out,
                      rv_err *e)
{
    rv_lu *lu;
    void *symbolic = NULL;
    double info[UMFPACK_INFO];
    int status;
    *out = NULL;
    lu = calloc(1, sizeof *lu);
    if (!lu)
        return rv_fail(e, RV_EIO, "out of memory");
    lu->a = a;
    lu->kind = kind;
    if (kind == RV_SOLVER_CHOLMOD) {
        int rc = chol_factor(lu, what, e);
        if (rc != RV_OK) {
            rv_lu_free(&lu);
            return rc;
        }
        *out = lu;
        return RV_OK;
    }
    umfpack_di_defaults(lu->control);
    /* The FE matrices are symmetric: use the symmetric strategy (AMD on
       A+Aᵀ, diagonal pivots preferred). */
    lu->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    /* SPD, well scaled systems: refinement steps cost more than they gain;
       the nonlinear iterations check their own residuals. */
    lu->control[UMFPACK_IRSTEP] = 0;
    status = umfpack_di_symbolic(a->n, a->n, a->p, a->i, a->x, &symbolic,
                                 lu->control, info);
    if (status == UMFPACK_OK)
        status = umfpack_di_numeric(a->p, a->i, a->x, symbolic, &lu->numeric,
                                    lu->control, info);
    umfpack_di_free_symbolic(&symbolic);
    if (status == UMFPACK_WARNING_singular_matrix) {
        rv_lu_free(&lu);
        return rv_fail(e, RV_ENUM, "the %s matrix is singular (a part of the "
                       "model is not held: check supports and springs)", what);
    }
    if (status != UMFPACK_OK) {
        rv_lu_free(&lu);
        return rv_fail(e, status == UMFPACK_ERROR_out_of_memory ? RV_EIO : RV_ENUM,
                       "factorizing the %s matrix failed (UMFPACK status %d)",
                       what, status);
    }
    if (!(info[UMFPACK_RCOND] > 1e-14)) {
        rv_lu_free(&lu);
        return rv_fail(e, RV_ENUM, "the %s matrix is numerically singular "
                       "(reciprocal condition estimate %.3g)", what,
                       info[UMFPACK_RCOND]);
    }
    lu->wi = malloc((size_t)a->n * sizeof *lu->wi);
    lu->w = malloc(5 * (size_t)a->n * sizeof *lu->w);
    if (!lu->wi || !lu->w) {
        rv_lu_free(&lu);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    *out = lu;
    return RV_OK;
}

/* Solve with the Cholesky factor: B wraps b (no copy); X, Y, E are
   allocated by the first solve and reused by the next ones. */
static int chol_solve(rv_lu *lu, const double *b, double *x, rv_err *e)
{
    cholmod_dense B;
    memset(&B, 0, sizeof B);
    B.nrow = B.d = B.nzmax = (size_t)lu->a->n;
    B.ncol = 1;
    B.x = (void *)b;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, lu->L, &B, NULL, &lu->X, NULL, &lu->Y, &lu->E,
                        &lu->cc))
        return rv_fail(e, RV_ENUM, "sparse solve failed (CHOLMOD status %d)",
                       lu->cc.status);
    memcpy(x, lu->X->x, (size_t)lu->a->n * sizeof *x);
    return RV_OK;
}

int rv_lu_solve(rv_lu *lu, const double *b, double *x, rv_err *e)
{
    int status;
    if (lu->kind == RV_SOLVER_CHOLMOD)
        return chol_solve(lu, b, x, e);
    status = umfpack_di_wsolve(UMFPACK_A, lu->a->p, lu->a->i, lu->a->x, x,
                                   b, lu->numeric, lu->control, NULL, lu->wi,
                                   lu->w);
    if (status != UMFPACK_OK)
        return rv_fail(e, RV_ENUM, "sparse solve failed (UMFPACK status %d)",
                       status);
    return RV_OK;
}

void rv_lu_free(rv_lu **lu)
{
    if (!lu || !*lu)
        return;
    if ((*lu)->numeric)
        umfpack_di_free_numeric(&(*lu)->numeric);
    if ((*lu)->cc_started) {
        cholmod_free_factor(&(*lu)->L, &(*lu)->cc);
        cholmod_free_dense(&(*lu)->X, &(*lu)->cc);
        cholmod_free_dense(&(*lu)->Y, &(*lu)->cc);
        cholmod_free_dense(&(*lu)->E, &(*lu)->cc);
        cholmod_finish(&(*lu)->cc);
    }
    free((*lu)->wi);
    free((*lu)->w);
    free(*lu);
    *lu = NULL;
}
