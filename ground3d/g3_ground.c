#include "g3_ground.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_case.h"
#include "rv_fmt.h"

int g3_ground_layers(const rv_ground *g, const rv_tree *t, double support_k,
                     g3_layer **layers, double *subgrade_E, rv_err *e)
{
    size_t i, n = g->layers.n;
    double xmax = g->receivers.v[g->receivers.n - 1];
    /* The compressible depth of the subgrade as ground2d's auto model depth
       has it, so that both ground stages see one ground. */
    double width = isnan(g->width) ? xmax + 15.0 : g->width;
    double depth = isnan(g->depth) ? width : g->depth, sub_E = NAN;
    rv_layer *rl = malloc((n + 1) * sizeof *rl);
    g3_layer *l = malloc((n + 1) * sizeof *l);
    int rc = RV_OK;
    *layers = NULL;
    if (!rl || !l) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    if ((rc = rv_ground_resolve_layers(g, t, support_k, depth, rl, &sub_E, NULL, e)))
        goto done;
    for (i = 0; i < n && rc == RV_OK; i++) {
        l[i].thickness = isnan(rl[i].thickness) ? 0.0 : rl[i].thickness;
        l[i].cs = rv_layer_cs(&rl[i]);
        l[i].cp = rv_layer_cp(&rl[i]);
        l[i].rho = rl[i].rho;
        l[i].damping = rl[i].damping;
        if (i + 1 < n && !(l[i].thickness > 0.0))
            rc = rv_case_fail_at(t, "ground.layers", e, "layer %zu needs a thickness (only "
                                 "the last, the half-space, may be auto)", i);
    }
done:
    free(rl);
    if (rc == RV_OK) {
        *layers = l;
        if (subgrade_E)
            *subgrade_E = sub_E;
    } else {
        free(l);
    }
    return rc;
}

double g3_ground_slowest(const g3_layer *l, size_t n)
{
    double cs = HUGE_VAL;
    size_t i;
    for (i = 0; i < n; i++)
        cs = fmin(cs, l[i].cs);
    return cs;
}

int g3_ground_key(const rv_ground *g, const g3_layer *l, size_t n, char **key, rv_err *e)
{
    char b[5][RV_FMT_NUM];
    size_t len = 0, i;
    FILE *f = open_memstream(key, &len);
    if (!f)
        return rv_fail(e, RV_EIO, "out of memory");
    fprintf(f, "ground3d 1;");
    for (i = 0; i < n; i++)
        fprintf(f, "layer=%s,%s,%s,%s,%s;", rv_fmt_num(l[i].thickness, b[0]),
                rv_fmt_num(l[i].cs, b[1]), rv_fmt_num(l[i].cp, b[2]),
                rv_fmt_num(l[i].rho, b[3]), rv_fmt_num(l[i].damping, b[4]));
    fprintf(f, "decay=%s;k_factor=%s;ppw=%s;extinction=%s", rv_fmt_num(g->spec_decay, b[0]),
            rv_fmt_num(g->spec_k_factor, b[1]), rv_fmt_num(g->spec_ppw, b[2]),
            rv_fmt_num(g->spec_extinction, b[3]));
    if (fclose(f) != 0 || !*key) {
        free(*key);
        *key = NULL;
        return rv_fail(e, RV_EIO, "out of memory");
    }
    return RV_OK;
}
