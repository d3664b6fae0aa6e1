/*
 * rv_sparse — sparse matrices for the FE stages: assembly from triplets,
 * compressed-column form, products, and direct solvers (UMFPACK, CHOLMOD).
 *
 * Assembly: add (i, j, x) triplets in any order, duplicates summed when the
 * triplets are compressed.  Solves: factorize once, then solve with
 * caller-owned work arrays, so the time loops allocate nothing.
 */
#ifndef RV_SPARSE_H
#define RV_SPARSE_H

#include <stddef.h>

#include "rv_err.h"

typedef struct rv_triplets {
    int n;           /* matrix order */
    size_t nnz, cap;
    int *i, *j;
    double *x;
} rv_triplets;

typedef struct rv_csc {
    int n;
    int *p;          /* n+1 column pointers */
    int *i;          /* row indices, sorted within a column */
    double *x;
} rv_csc;

int rv_triplets_init(rv_triplets *t, int n, size_t cap, rv_err *e);
int rv_triplets_add(rv_triplets *t, int i, int j, double x, rv_err *e);
/* Add x·g·gᵀ for the sparse vector g (dofs idx[0..m), weights w). */
int rv_triplets_add_outer(rv_triplets *t, int m, const int *idx,
                          const double *w, double x, rv_err *e);
void rv_triplets_free(rv_triplets *t);

/* Compress triplets (summing duplicates) into a new CSC matrix. */
int rv_csc_from_triplets(const rv_triplets *t, rv_csc *a, rv_err *e);
/* c = alpha*a + beta*b (same order), a new matrix. */
int rv_csc_add(const rv_csc *a, double alpha, const rv_csc *b, double beta,
               rv_csc *c, rv_err *e);
/* y += A x */
void rv_csc_gemv_add(const rv_csc *a, const double *x, double *y);
/* xᵀ A x */
double rv_csc_quad(const rv_csc *a, const double *x);
void rv_csc_free(rv_csc *a);

typedef struct rv_lu rv_lu;

/*
 * Factorize a (kept by reference; it must outlive the factor).  A singular or
 * ill-conditioned matrix is RV_ENUM with what names the matrix in the
 * message ("static track stiffness").
 */
int rv_lu_factor(const rv_csc *a, const char *what, rv_lu **lu, rv_err *e);
/* The direct solvers: UMFPACK (LU, any non-singular matrix) or CHOLMOD
   (Cholesky, symmetric positive definite only; a is read by its upper
   triangle). */
enum { RV_SOLVER_UMFPACK, RV_SOLVER_CHOLMOD };
int rv_lu_factor_with(const rv_csc *a, const char *what, int kind, rv_lu **lu,
                      rv_err *e);
/* Solve A x = b. x and b must not alias. */
int rv_lu_solve(rv_lu *lu, const double *b, double *x, rv_err *e);
void rv_lu_free(rv_lu **lu);

#endif
