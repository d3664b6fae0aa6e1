#include "pl_ground.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "g2_response.h"
#include "g3_ground.h"
#include "g3_response.h"
#include "pl_exec.h"
#include "rv_fmt.h"
#include "t2_case.h"

/* ---- ground2d: a unit line load, convolved ---- */

/*
 * Run r's ground as ground2d would set it up: its key (with or without
 * the resolution), and the frequency and duration its own load needs.
 * f_max: the frequency to impose (NaN: the load's own), as ground2d does
 * with a response.
 */
static int run_ground(const pl_sweep *s, pl_folder *f, size_t r, double f_max,
                      int with_resolution, char **key, double *own_f_max,
                      double *own_duration, rv_err *e)
{
    char path[4200], *text = NULL;
    rv_tree *t = NULL;
    rv_ground c;
    g2_setup gs;
    rv_load l;
    FILE *in = NULL;
    int rc;
    memset(&c, 0, sizeof c);
    memset(&gs, 0, sizeof gs);
    memset(&l, 0, sizeof l);
    pl_folder_run_path(f, r, "load.tsv", path, sizeof path);
    if ((rc = pl_sweep_case(s, r, &text, e)) ||
        (rc = rv_tree_load_string(text, "case.yaml", &t, e)) ||
        (rc = rv_ground_load(t, &c, e)) || (rc = pl_folder_read_run(f, r, "load.tsv", &in, e)))
        goto done;
    /* As ground2d reads it: resampled if long, the case's spacing if
       the record gives none. */
    rc = rv_load_read_at(in, path, g2_load_step(&c), &l, e);
    fclose(in);
    if (rc || (rc = rv_load_take_case(&l, t, c.support_k, 0, path, e)))
        goto done;
    if (!isnan(f_max))
        c.max_frequency = f_max;
    if ((rc = g2_setup_init(&c, t, &l, NULL, NULL, &gs, e)) ||
        (rc = g2_ground_key(&c, &gs, with_resolution, key, e)))
        goto done;
    if (own_f_max)
        *own_f_max = gs.f_max;
    if (own_duration)
        *own_duration = gs.duration;
done:
    g2_setup_free(&gs);
    rv_load_free(&l);
    rv_ground_free(&c);
    rv_tree_free(&t);
    free(text);
    return rc;
}

static int g2_key(const pl_sweep *s, pl_folder *f, size_t r, char **key, double *f_max,
                  double *duration, rv_err *e)
{
    return run_ground(s, f, r, NAN, 0, key, f_max, duration, e);
}

/* The ground's full key: its first run set up at the ground's frequency,
   as ground2d --unit-response and --response do. */
static int g2_finish(const pl_sweep *s, pl_folder *f, pl_ground *g, rv_err *e)
{
    int rc = run_ground(s, f, g->runs[0], g->f_max, 1, &g->key, NULL, NULL, e);
    if (rc == RV_OK)
        g->hash = g2_ground_hash(g->key);
    return rc;
}

/* The response file serves the ground: its key, a duration that covers. */
static int g2_current(int resp_fd, const char *name, const pl_ground *g, int remade)
{
    g2_response r;
    rv_err e;
    FILE *in;
    int ok;
    (void)remade;   /* the key holds the resolution: a new load that needs
                       no more is served */
    if (!(in = pl_fopen_regular(resp_fd, name)))
        return 0;
    ok = g2_response_read(in, name, &r, &e) == RV_OK;
    fclose(in);
    ok = ok && strcmp(r.key, g->key) == 0 && r.duration >= g->duration;
    g2_response_free(&r);
    return ok;
}

/* The key's hash: a table made on this ground at this resolution is
   current whether or not the file is still there. */
static int g2_fingerprint(int resp_fd, const char *name, const pl_ground *g, int current,
                          char *buf, size_t size)
{
    (void)resp_fd;
    (void)name;
    (void)current;
    snprintf(buf, size, "%016llx", g->hash);
    return 1;
}

/* Any ground: the time stepping of one unit impulse costs what one run's
   does, and every convolution is cheaper. */
const pl_reuse pl_reuse_plane_strain = {".rvr", "ground", 1, g2_key, g2_finish, g2_current,
                                        g2_fingerprint};

/* ---- ground3d: Green's functions, superposed ---- */

/* The ground3d key of run r's case and track2d's step (the record's, which
   sets the ground's). */
static int g3_key(const pl_sweep *s, pl_folder *f, size_t r, char **key, double *f_max,
                  double *duration, rv_err *e)
{
    char *text = NULL, *gk = NULL, num[RV_FMT_NUM];
    rv_tree *t = NULL;
    rv_ground g;
    t2_case tc;
    g3_layer *layers = NULL;
    int rc;
    (void)f;
    (void)f_max;
    (void)duration;
    memset(&g, 0, sizeof g);
    memset(&tc, 0, sizeof tc);
    *key = NULL;
    if ((rc = pl_sweep_case(s, r, &text, e)) == RV_OK &&
        (rc = rv_tree_load_string(text, "case.yaml", &t, e)) == RV_OK &&
        (rc = rv_ground_load(t, &g, e)) == RV_OK && (rc = t2_case_load(t, &tc, e)) == RV_OK &&
        (rc = g3_ground_layers(&g, t, g.support_k, &layers, NULL, e)) == RV_OK &&
        (rc = g3_ground_key(&g, layers, g.layers.n, &gk, e)) == RV_OK) {
        size_t n = strlen(gk) + 64;
        if (!(*key = malloc(n)))
            rc = rv_fail(e, RV_EIO, "out of memory");
        else
            snprintf(*key, n, "%s|track2d dt=%s", gk, rv_fmt_num(tc.dt, num));
    }
    free(gk);
    free(layers);
    t2_case_free(&tc);
    rv_ground_free(&g);
    rv_tree_free(&t);
    free(text);
    return rc;
}

/* A response file, read (0: none or unreadable). */
static int g3_read(int resp_fd, const char *name, g3_response *r)
{
    rv_err e;
    FILE *in = pl_fopen_regular(resp_fd, name);
    int ok;
    if (!in)
        return 0;
    ok = g3_response_read(in, name, r, &e) == RV_OK;
    fclose(in);
    return ok;
}

/* The response serves the ground: made on its key, and none of its runs'
   records is newer (their windows are what it was made to hold). */
static int g3_current(int resp_fd, const char *name, const pl_ground *g, int remade)
{
    g3_response r;
    size_t n = strcspn(g->key, "|");
    int ok;
    if (remade || !g3_read(resp_fd, name, &r))
        return 0;
    ok = strlen(r.key) == n && strncmp(r.key, g->key, n) == 0;
    g3_response_free(&r);
    return ok;
}

/* The file's own: a stale one is no fingerprint. */
static int g3_fingerprint(int resp_fd, const char *name, const pl_ground *g, int current,
                          char *buf, size_t size)
{
    g3_response r;
    (void)g;
    if (!current || !g3_read(resp_fd, name, &r))
        return 0;
    snprintf(buf, size, "%016llx", g3_response_hash(&r));
    g3_response_free(&r);
    return 1;
}

/* Two runs or more: the unit response reads every record twice (for the
   common band limit, then the window), so for one run it costs more than
   the run computing its own. */
const pl_reuse pl_reuse_layered_3d = {".g3r", "green_functions", 2, g3_key, NULL, g3_current,
                                      g3_fingerprint};

/* ---- grouping ---- */

void pl_grounds_free(pl_grounds *g)
{
    size_t i;
    if (!g)
        return;
    for (i = 0; i < g->n; i++) {
        free(g->g[i].runs);
        free(g->g[i].key);
    }
    free(g->g);
    free(g->of_run);
    memset(g, 0, sizeof *g);
}

/* Add run r to the ground of key (a new one if none has it). */
static int join(pl_grounds *g, char **keys, char *key, const pl_stage *stage, size_t r,
                double f_max, double duration, rv_err *e)
{
    size_t i;
    pl_ground *gr;
    size_t *runs;
    for (i = 0; i < g->n && (g->g[i].stage != stage || strcmp(keys[i], key) != 0); i++)
        ;
    if (i == g->n) {
        keys[i] = key;
        g->n++;
        memset(&g->g[i], 0, sizeof g->g[i]);
        g->g[i].stage = stage;
    } else {
        free(key);
    }
    gr = &g->g[i];
    runs = realloc(gr->runs, (gr->n_runs + 1) * sizeof *runs);
    if (!runs)
        return rv_fail(e, RV_EIO, "out of memory");
    gr->runs = runs;
    gr->runs[gr->n_runs++] = r;
    if (f_max > gr->f_max)
        gr->f_max = f_max;
    if (duration > gr->duration)
        gr->duration = duration;
    g->of_run[r] = i;
    return RV_OK;
}

int pl_grounds_find(const pl_sweep *s, pl_folder *f, const pl_stage *const *stage,
                    const int *has_record, char (*why)[512], pl_grounds *out, rv_err *e)
{
    char **keys = calloc(s->n_runs + 1, sizeof *keys);
    size_t r, i;
    int rc = RV_OK;
    memset(out, 0, sizeof *out);
    out->g = calloc(s->n_runs + 1, sizeof *out->g);
    out->of_run = malloc((s->n_runs + 1) * sizeof *out->of_run);
    if (!keys || !out->g || !out->of_run) {
        free(keys);
        pl_grounds_free(out);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        char *key = NULL;
        double f_max = 0.0, duration = 0.0;
        rv_err re;
        out->of_run[r] = (size_t)-1;
        if (!has_record[r] || !stage[r]->reuse)
            continue;
        rv_err_clear(&re);
        if (stage[r]->reuse->key(s, f, r, &key, &f_max, &duration, &re) != RV_OK) {
            if (why)
                snprintf(why[r], sizeof why[r], "%.500s", re.msg);
            continue;
        }
        rc = join(out, keys, key, stage[r], r, f_max, duration, e);
    }
    for (i = 0; i < out->n && rc == RV_OK; i++) {
        pl_ground *g = &out->g[i];
        if (g->stage->reuse->finish)
            rc = g->stage->reuse->finish(s, f, g, e);
        else if (!(g->key = strdup(keys[i])))
            rc = rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < out->n; i++)
        free(keys[i]);
    free(keys);
    if (rc != RV_OK)
        pl_grounds_free(out);
    return rc;
}
