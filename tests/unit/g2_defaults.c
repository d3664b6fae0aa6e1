#include "g2_defaults.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "g2_model.h"
#include "g2_run.h"
#include "lamb2d.h"
#include "rv_ground.h"
#include "rv_record.h"
#include "rv_tree.h"

double defaults_ricker(double f0, double t0, double t)
{
    /* Only the source function is used: the medium is any. */
    lamb2d_problem p;
    double f = 0.0;
    p.rho = 1800.0;
    p.cs = 142.0;
    p.cp = 265.0;
    p.f0 = f0;
    p.t0 = t0;
    p.F0 = 1.0;
    lamb2d_source(&p, t, &f, NULL);
    return f;
}

int run_defaults(const char *yaml, const char *const *sets, double f0, double t0, double dur,
                 defaults_run *out)
{
    rv_tree *t = NULL;
    rv_ground c;
    rv_load l;
    g2_setup s;
    g2_model m;
    g2_result r;
    rv_err e;
    const double dt_rec = 1e-4;
    size_t k, n_rec = (size_t)(dur / dt_rec) + 1;
    int rc, i;
    memset(out, 0, sizeof *out);
    memset(&l, 0, sizeof l);
    memset(&c, 0, sizeof c);
    memset(&m, 0, sizeof m);
    memset(&r, 0, sizeof r);
    memset(&s, 0, sizeof s);
    rv_err_clear(&e);
    rc = rv_tree_load_string(yaml, "defaults", &t, &e);
    for (i = 0; rc == RV_OK && sets && sets[i]; i++)
        rc = rv_tree_set(t, sets[i], &e);
    if (rc == RV_OK)
        rc = rv_ground_load(t, &c, &e);
    if (rc != RV_OK) {
        printf("FAIL defaults case: %s\n", e.msg);
        rv_tree_free(&t);
        return -1;
    }
    /* The record: F(t) of a Ricker, spacing = rails so that the line load
       is F − F(0) N/m (F(0) is 1.8e-5 of the peak at f0·t0 >= 1.2). */
    l.n = n_rec;
    l.t = malloc(n_rec * sizeof *l.t);
    l.force = malloc(n_rec * sizeof *l.force);
    l.h.spacing_m = (double)c.rails;
    l.h.support_k_N_m = c.support_k;
    for (k = 0; k < n_rec; k++) {
        l.t[k] = (double)k * dt_rec;
        l.force[k] = defaults_ricker(f0, t0, l.t[k]);
    }
    l.h.rows = (long)n_rec;
    rc = g2_setup_init(&c, t, &l, NULL, NULL, &s, &e);
    if (rc == RV_OK)
        rc = g2_model_build(s.layers, s.n_layers, &s.mesh, &m, &e);
    if (rc == RV_OK)
        rc = g2_setup_time(&c, t, &l, &m, &s, &e);
    if (rc == RV_OK)
        rc = g2_run(&c, &s, &m, 0, 0, &r, &e);
    if (rc == RV_OK) {
        out->n = r.n;
        out->n_rec = r.n_rec;
        out->dt = s.dt;
        out->f_max = s.f_max;
        out->h = s.h;
        out->width = s.mesh.width;
        out->depth = s.mesh.depth;
        out->dofs = m.n_dof;
        for (k = 0; k < r.n_rec && k < 16; k++)
            out->x[k] = c.receivers.v[k];
        out->vz = r.vz;
        out->vx = r.vx;
        r.vz = r.vx = NULL;
    } else {
        printf("FAIL defaults run: %s\n", e.msg);
    }
    g2_result_free(&r);
    g2_model_free(&m);
    g2_setup_free(&s);
    rv_ground_free(&c);
    rv_load_free(&l);
    rv_tree_free(&t);
    return rc == RV_OK ? 0 : -1;
}

void defaults_free(defaults_run *d)
{
    free(d->vz);
    free(d->vx);
    memset(d, 0, sizeof *d);
}
