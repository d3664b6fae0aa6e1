/*
 * g2_gll — Gauss–Lobatto–Legendre points, weights and the Lagrange
 * derivative matrix on [-1, 1]: the 1D building blocks of the spectral
 * elements (tensor products of order p, p + 1 points per edge).  With GLL
 * quadrature on the element's own nodes the mass matrix is diagonal.
 */
#ifndef G2_GLL_H
#define G2_GLL_H

#define G2_MAX_ORDER 8

typedef struct g2_gll {
    int p;                                   /* order; p + 1 points */
    double x[G2_MAX_ORDER + 1];              /* points, ascending */
    double w[G2_MAX_ORDER + 1];              /* weights */
    double d[G2_MAX_ORDER + 1][G2_MAX_ORDER + 1]; /* d[a][i] = l_i'(x_a) */
} g2_gll;

/* Fill g for order p (1 <= p <= G2_MAX_ORDER). Returns 0, or -1 if p is out
   of range. */
int g2_gll_init(g2_gll *g, int p);

/* Lagrange basis values l_i(xi) of the points of g (out: p + 1 values). */
void g2_gll_basis(const g2_gll *g, double xi, double *l);

#endif
