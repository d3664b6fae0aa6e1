#include "g2_gll.h"

#include <math.h>

/* Legendre P_n(x) and its derivative, by the three-term recurrence. */
static void legendre(int n, double x, double *p, double *dp)
{
    double p0 = 1.0, p1 = x, d0 = 0.0, d1 = 1.0;
    int k;
    if (n == 0) {
        *p = 1.0;
        *dp = 0.0;
        return;
    }
    for (k = 2; k <= n; k++) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        double d2 = d0 + (2.0 * k - 1.0) * p1;
        p0 = p1;
        p1 = p2;
        d0 = d1;
        d1 = d2;
    }
    *p = p1;
    *dp = d1;
}

int g2_gll_init(g2_gll *g, int p)
{
    int i, j, a;
    if (p < 1 || p > G2_MAX_ORDER)
        return -1;
    g->p = p;
    g->x[0] = -1.0;
    g->x[p] = 1.0;
    /* Interior points: roots of P_p'(x), by Newton from Chebyshev–Lobatto
       guesses.  P_p'' follows from Legendre's equation. */
    for (i = 1; i < p; i++) {
        double x = -cos(M_PI * i / p);
        int it;
        for (it = 0; it < 100; it++) {
            double P, dP, d2P, dx;
            legendre(p, x, &P, &dP);
            d2P = (2.0 * x * dP - p * (p + 1.0) * P) / (1.0 - x * x);
            dx = dP / d2P;
            x -= dx;
            if (fabs(dx) < 1e-16)
                break;
        }
        g->x[i] = x;
    }
    for (i = 0; i <= p; i++) {
        double P, dP;
        legendre(p, g->x[i], &P, &dP);
        g->w[i] = 2.0 / (p * (p + 1.0) * P * P);
    }
    /* d[a][i] = l_i'(x_a) through the barycentric formula. */
    for (a = 0; a <= p; a++) {
        for (i = 0; i <= p; i++) {
            if (a == i) {
                double s = 0.0;
                for (j = 0; j <= p; j++)
                    if (j != i)
                        s += 1.0 / (g->x[i] - g->x[j]);
                g->d[a][i] = s;
            } else {
                double num = 1.0, den = 1.0;
                for (j = 0; j <= p; j++) {
                    if (j != i && j != a)
                        num *= g->x[a] - g->x[j];
                    if (j != i)
                        den *= g->x[i] - g->x[j];
                }
                g->d[a][i] = num / den;
            }
        }
    }
    return 0;
}

void g2_gll_basis(const g2_gll *g, double xi, double *l)
{
    int i, j;
    for (i = 0; i <= g->p; i++) {
        double v = 1.0;
        for (j = 0; j <= g->p; j++)
            if (j != i)
                v *= (xi - g->x[j]) / (g->x[i] - g->x[j]);
        l[i] = v;
    }
}
