#include "pl_sweep.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "pl_fit.h"
#include "rv_case.h"
#include "rv_fmt.h"
#include "rv_ground.h"
#include "rv_plausible.h"
#include "rv_progress.h"
#include "rv_schemas.h"
#include "t2_case.h"
#include "tf_case.h"

void pl_sweep_free(pl_sweep *s)
{
    size_t a, i;
    if (!s)
        return;
    for (a = 0; a < s->n_axes; a++) {
        for (i = 0; i < s->axes[a].n; i++) {
            free(s->axes[a].flow[i]);
            free(s->axes[a].label[i]);
            free(s->axes[a].at[i]);
        }
        free(s->axes[a].flow);
        free(s->axes[a].label);
        free(s->axes[a].at);
        free(s->axes[a].si);
    }
    rv_tree_free(&s->base);
    rv_tree_free(&s->spec);
    free(s->row_index);
    free(s->same_as);
    free(s->same_case);
    memset(s, 0, sizeof *s);
}

/* The key of a path in any stage's schema ("*" matches an index or a list
   item's name). */
static const rv_key *find_key(const char *path)
{
    return rv_schemas_find(path);
}

/* The key path nearest to a misspelt one (NULL if none is near): a list
   index is compared as written, "*" in the table standing for "0". */
static const char *nearest_key(const char *path)
{
    const rv_schema *sch[RV_SCHEMAS_MAX];
    const char *best = NULL;
    size_t k, i, best_d = (size_t)-1, n = rv_schemas(sch, RV_SCHEMAS_MAX);
    for (k = 0; k < n; k++)
        for (i = 0; i < sch[k]->n_keys; i++) {
            size_t d = rv_edit_distance(path, sch[k]->keys[i].path);
            if (d < best_d) {
                best_d = d;
                best = sch[k]->keys[i].path;
            }
        }
    return best_d <= 3 && best_d * 4 <= strlen(path) ? best : NULL;
}

/* Whether two values of an axis are the same value however written (50
   MN/m and 5e7): the relative tolerance of rows' matching (axis_value). */
static int same_value(const pl_axis *ax, size_t i, size_t j)
{
    if (ax->numeric)
        return fabs(ax->si[i] - ax->si[j]) <= 1e-12 * fabs(ax->si[j]);
    return strcmp(ax->flow[i], ax->flow[j]) == 0;
}

/* A value listed twice makes every run it is in twice: the sweep costs
   more and the regression counts those points double.  Refused, naming
   both places. */
static int distinct_values(const pl_axis *ax, rv_err *e)
{
    size_t i, j;
    for (j = 1; j < ax->n; j++)
        for (i = 0; i < j; i++)
            if (same_value(ax, i, j)) {
                char si[64] = "", num[RV_FMT_NUM];
                if (ax->numeric)
                    snprintf(si, sizeof si, ", %s in SI", rv_fmt_num(ax->si[j], num));
                return rv_fail(e, RV_EINPUT, "%s: sweep.%s: \"%s\" is the same value as "
                               "\"%s\" (%s%s): both would make the same runs; list each "
                               "value once", ax->at[j], ax->path, ax->label[j], ax->label[i],
                               ax->at[i], si);
            }
    return RV_OK;
}

static int read_axis(const rv_node *list, const char *path, pl_axis *ax, rv_err *e)
{
    const rv_key *k = find_key(path);
    size_t i;
    char where[512], buf[4096];
    snprintf(ax->path, sizeof ax->path, "%s", path);
    if (!k) {
        const char *near = nearest_key(path);
        return rv_fail(e, RV_EINPUT, "%s: sweep: \"%s\" is not a case key of "
                       "track2d or the ground stages%s%s%s (docs/case-keys.md lists the keys)",
                       rv_node_where(list, where, sizeof where), path,
                       near ? ": did you mean \"" : "", near ? near : "", near ? "\"?" : "");
    }
    if (list->kind != RV_NODE_SEQ || list->n == 0)
        return rv_fail(e, RV_EINPUT, "%s: sweep.%s: expected a list of values, e.g. "
                       "[50 MN/m, 100 MN/m]", rv_node_where(list, where, sizeof where),
                       path);
    ax->n = ax->n_product = list->n;
    ax->flow = calloc(ax->n, sizeof *ax->flow);
    ax->label = calloc(ax->n, sizeof *ax->label);
    ax->at = calloc(ax->n, sizeof *ax->at);
    ax->si = malloc(ax->n * sizeof *ax->si);
    if (!ax->flow || !ax->label || !ax->at || !ax->si)
        return rv_fail(e, RV_EIO, "out of memory");
    ax->numeric = k->kind == RV_KEY_NUMBER || k->kind == RV_KEY_INT;
    ax->dim = k->dim;
    for (i = 0; i < ax->n; i++) {
        const rv_node *v = list->items[i];
        char why[256];
        if (rv_node_flow(v, buf, sizeof buf) != 0)
            return rv_fail(e, RV_EINPUT, "%s: sweep.%s: value %zu is longer than %zu "
                           "bytes", rv_node_where(v, where, sizeof where), path, i,
                           sizeof buf - 1);
        ax->flow[i] = strdup(buf);
        ax->label[i] = strdup(v->kind == RV_NODE_SCALAR ? v->text : buf);
        ax->at[i] = strdup(rv_node_where(v, where, sizeof where));
        if (!ax->flow[i] || !ax->label[i] || !ax->at[i])
            return rv_fail(e, RV_EIO, "out of memory");
        ax->si[i] = NAN;
        if (ax->numeric && (v->kind != RV_NODE_SCALAR || v->is_null))
            return rv_fail(e, RV_EINPUT, "%s: sweep.%s: value %zu: expected a number, "
                           "not a list, mapping or empty value",
                           rv_node_where(v, where, sizeof where), path, i);
        if (ax->numeric &&
            rv_quantity_parse(v->text, k->kind == RV_KEY_INT ? RV_DIM_NONE : k->dim,
                              &ax->si[i], why, sizeof why, NULL) != 0)
            return rv_fail(e, RV_EINPUT, "%s: sweep.%s: %s",
                           rv_node_where(v, where, sizeof where), path, why);
    }
    return distinct_values(ax, e);
}

/* Resolve `base:` and merge the sweep file's own sections over it. */
static int resolve_base(const char *path, const rv_tree *sw, rv_tree **out, rv_err *e)
{
    const rv_node *b = rv_tree_get(sw, "base");
    int rc;
    if (!b) {
        rc = rv_tree_load_string("{}", path, out, e);
    } else {
        char file[4096], where[512];
        const char *slash = strrchr(path, '/');
        if (b->kind != RV_NODE_SCALAR || b->is_null)
            return rv_fail(e, RV_EINPUT, "%s: base: expected a file name",
                           rv_node_where(b, where, sizeof where));
        if (b->text[0] == '/' || !slash)
            snprintf(file, sizeof file, "%s", b->text);
        else
            snprintf(file, sizeof file, "%.*s/%s", (int)(slash - path), path, b->text);
        /* A base's own base is followed too (a cycle is refused). */
        rc = rv_tree_load_based(file, out, e);
        if (rc)
            rv_err_prefix(e, "%s: base: ", rv_node_where(b, where, sizeof where));
    }
    if (rc)
        return rc;
    if ((rc = rv_tree_merge(*out, sw->root, e)) ||
        (rc = rv_tree_adopt_origins(*out, sw, e)))
        return rc;
    rv_tree_remove(*out, "base");
    return RV_OK;
}

/* The case of a run leaves out the sweep file's own sections. */
static void remove_sweep_sections(rv_tree *t)
{
    rv_tree_remove(t, "sweep");
    rv_tree_remove(t, "rows");
}

/* A copy of a tree (for the case without its sweep section). */
static int tree_copy(const rv_tree *src, rv_tree **out, rv_err *e)
{
    int rc = rv_tree_load_string("{}", "sweep", out, e);
    if (rc == RV_OK && (rc = rv_tree_merge(*out, src->root, e)) == RV_OK)
        rc = rv_tree_adopt_origins(*out, src, e);
    if (rc)
        rv_tree_free(out);
    return rc;
}

static int axis_of(const pl_sweep *s, const char *path)
{
    size_t a;
    for (a = 0; a < s->n_axes; a++)
        if (strcmp(s->axes[a].path, path) == 0)
            return (int)a;
    return -1;
}

/* regression.model: one of the five names, with the nearest as a
   suggestion when it is not. */
static int read_model(const rv_node *m, pl_sweep *s, rv_err *e)
{
    char where[512], known[128];
    size_t used = 0, d, best_d = (size_t)-1;
    int k, near = -1;
    s->model = -1;
    if (!m)
        return RV_OK;
    known[0] = '\0';
    for (k = 0; k < PL_N_MODELS; k++)
        used += (size_t)snprintf(known + used, sizeof known - used, "%s%s", k ? ", " : "",
                                 pl_model_name(k));
    if (m->kind != RV_NODE_SCALAR || m->is_null)
        return rv_fail(e, RV_EINPUT, "%s: regression.model: expected one of %s",
                       rv_node_where(m, where, sizeof where), known);
    if ((s->model = pl_model_parse(m->text)) >= 0)
        return RV_OK;
    for (k = 0; k < PL_N_MODELS; k++)
        if ((d = rv_edit_distance(m->text, pl_model_name(k))) < best_d) {
            best_d = d;
            near = k;
        }
    /* A suggestion only when it is near: "powr" is power, "cubic" is none. */
    if (near >= 0 && best_d <= 3 && best_d < strlen(m->text))
        return rv_fail(e, RV_EINPUT, "%s: regression.model: \"%s\" is not a model (did you "
                       "mean \"%s\"? known: %s)", rv_node_where(m, where, sizeof where),
                       m->text, pl_model_name(near), known);
    return rv_fail(e, RV_EINPUT, "%s: regression.model: \"%s\" is not a model (known: %s)",
                   rv_node_where(m, where, sizeof where), m->text, known);
}

static int read_regression(const rv_tree *sw, pl_sweep *s, rv_err *e)
{
    const rv_node *x = rv_tree_get(sw, "regression.x");
    const rv_node *g = rv_tree_get(sw, "regression.group_by");
    const rv_node *r = rv_tree_get(sw, "regression");
    char where[512];
    size_t a, i;
    s->model = -1;
    if (r && r->kind != RV_NODE_MAP)
        return rv_fail(e, RV_EINPUT, "%s: regression: expected a mapping (x: PATH, "
                       "group_by: [PATHS], model: NAME)", rv_node_where(r, where, sizeof where));
    if (x && (x->kind != RV_NODE_SCALAR || x->is_null))
        return rv_fail(e, RV_EINPUT, "%s: regression.x: expected a swept path, e.g. "
                       "track.support.k", rv_node_where(x, where, sizeof where));
    if (r)
        for (i = 0; i < r->n; i++)
            if (strcmp(r->keys[i], "x") != 0 && strcmp(r->keys[i], "group_by") != 0 &&
                strcmp(r->keys[i], "model") != 0)
                return rv_fail(e, RV_EINPUT, "%s: unknown key \"regression.%s\" "
                               "(known here: x, group_by, model)",
                               rv_node_where(r->items[i], where, sizeof where), r->keys[i]);
    {
        int rc = read_model(rv_tree_get(sw, "regression.model"), s, e);
        if (rc)
            return rc;
    }
    s->x_axis = axis_of(s, x ? x->text : "track.support.k");
    if (x && s->x_axis < 0)
        return rv_fail(e, RV_EINPUT, "%s: regression.x: \"%s\" is not a swept path",
                       rv_node_where(x, where, sizeof where), x->text);
    if (s->x_axis >= 0 && !s->axes[s->x_axis].numeric)
        return rv_fail(e, RV_EINPUT, "%s: regression.x: %s is not a number key",
                       x ? rv_node_where(x, where, sizeof where) : "sweep",
                       s->axes[s->x_axis].path);
    if (g) {
        if (g->kind != RV_NODE_SEQ)
            return rv_fail(e, RV_EINPUT, "%s: regression.group_by: expected a list "
                           "of swept paths", rv_node_where(g, where, sizeof where));
        for (i = 0; i < g->n; i++) {
            int ax = g->items[i]->kind == RV_NODE_SCALAR ? axis_of(s, g->items[i]->text) : -1;
            size_t k;
            if (ax < 0)
                return rv_fail(e, RV_EINPUT, "%s: regression.group_by: not a swept path",
                               rv_node_where(g->items[i], where, sizeof where));
            for (k = 0; k < s->n_group_by; k++)
                if (s->group_by[k] == ax)
                    return rv_fail(e, RV_EINPUT, "%s: regression.group_by: %s is listed "
                                   "twice", rv_node_where(g->items[i], where, sizeof where),
                                   s->axes[ax].path);
            if (ax == s->x_axis)
                return rv_fail(e, RV_EINPUT, "%s: regression.group_by: %s is the "
                               "regression's x", rv_node_where(g->items[i], where, sizeof where),
                               s->axes[ax].path);
            s->group_by[s->n_group_by++] = ax;
        }
    } else {
        for (a = 0; a < s->n_axes; a++)
            if ((int)a != s->x_axis)
                s->group_by[s->n_group_by++] = (int)a;
    }
    return RV_OK;
}

static int read_rows(const rv_tree *sw, pl_sweep *s, rv_err *e);

int pl_sweep_load(const char *path, const char *const *sets, size_t n_sets,
                  pl_sweep *s, rv_err *e)
{
    rv_tree *sw = NULL;
    size_t i;
    int rc;
    memset(s, 0, sizeof *s);
    /* The base first, so that a --set reaches what the base writes (an item
       of its layers, by index or name) as it does in a stage's case. */
    if ((rc = rv_tree_load_based(path, &sw, e)))
        return rc;
    for (i = 0; i < n_sets && rc == RV_OK; i++)
        rc = rv_schemas_set(sw, sets[i], e);
    if (rc == RV_OK)
        rc = pl_sweep_load_tree(path, sw, s, e);
    rv_tree_free(&sw);
    return rc;
}

int pl_sweep_load_tree(const char *path, const rv_tree *sw, pl_sweep *s, rv_err *e)
{
    const rv_node *list;
    size_t i;
    int rc = RV_OK;
    memset(s, 0, sizeof *s);
    list = rv_tree_get(sw, "sweep");
    if (!list || list->kind != RV_NODE_MAP || list->n == 0)
        rc = rv_fail(e, RV_EINPUT, "%s: no sweep section (sweep: {PATH: [values], "
                     "...})", path);
    if (rc == RV_OK && list->n > PL_MAX_PATHS) {
        char where[512];
        rc = rv_fail(e, RV_EINPUT, "%s: sweep: at most %d swept paths",
                     rv_node_where(list, where, sizeof where), PL_MAX_PATHS);
    }
    s->n_runs = 1;
    for (i = 0; rc == RV_OK && i < list->n; i++) {
        rc = read_axis(list->items[i], list->keys[i], &s->axes[i], e);
        s->n_axes = i + 1;
        if (rc == RV_OK && s->axes[i].n > 100000 / s->n_runs)
            rc = rv_fail(e, RV_EINPUT, "%s: sweep.%s: the sweep has more than 100000 runs",
                         s->axes[i].at[0], s->axes[i].path);
        else
            s->n_runs *= s->axes[i].n;
    }
    s->n_product = s->n_runs;
    if (rc == RV_OK)
        rc = read_rows(sw, s, e);
    if (rc == RV_OK && s->n_runs > 100000)
        rc = rv_fail(e, RV_EINPUT, "%s: the sweep has %zu runs; at most 100000", path,
                     s->n_runs);
    if (rc == RV_OK)
        rc = read_regression(sw, s, e);
    if (rc == RV_OK)
        rc = resolve_base(path, sw, &s->spec, e);
    if (rc == RV_OK && (rc = tree_copy(s->spec, &s->base, e)) == RV_OK)
        remove_sweep_sections(s->base);
    if (rc)
        pl_sweep_free(s);
    return rc;
}

size_t pl_sweep_index(const pl_sweep *s, size_t r, size_t a)
{
    size_t stride = 1, k;
    if (r >= s->n_product)
        return s->row_index[(r - s->n_product) * s->n_axes + a];
    for (k = s->n_axes; k-- > a + 1;)
        stride *= s->axes[k].n_product;
    return (r / stride) % s->axes[a].n_product;
}

/* Add a value to an axis (a row's), or find it among its values. */
static int axis_value(pl_axis *ax, const rv_node *v, size_t *idx, rv_err *e)
{
    char buf[4096], where[512], why[256];
    size_t i;
    const rv_key *k = find_key(ax->path);
    double si = NAN;
    if (rv_node_flow(v, buf, sizeof buf) != 0)
        return rv_fail(e, RV_EINPUT, "%s: rows: a value of %s is longer than %zu bytes",
                       rv_node_where(v, where, sizeof where), ax->path, sizeof buf - 1);
    if (ax->numeric && (v->kind != RV_NODE_SCALAR || v->is_null))
        return rv_fail(e, RV_EINPUT, "%s: rows: %s: expected a number, not a list, "
                       "mapping or empty value", rv_node_where(v, where, sizeof where),
                       ax->path);
    if (ax->numeric && k &&
        rv_quantity_parse(v->text, k->kind == RV_KEY_INT ? RV_DIM_NONE : k->dim, &si, why,
                          sizeof why, NULL) != 0)
        return rv_fail(e, RV_EINPUT, "%s: rows: %s: %s", rv_node_where(v, where, sizeof where),
                       ax->path, why);
    /* Checked before anything is added: a failure must leave the axis as
       it was (its strings would not be freed). */
    if (ax->numeric && isnan(si))
        return rv_fail(e, RV_EINPUT, "%s: rows: %s: expected a number",
                       rv_node_where(v, where, sizeof where), ax->path);
    /* The same value however it is written (100 MN/m = 1e8). */
    for (i = 0; i < ax->n; i++)
        if (strcmp(ax->flow[i], buf) == 0 ||
            (!isnan(si) && fabs(ax->si[i] - si) <= 1e-12 * fabs(si))) {
            *idx = i;
            return RV_OK;
        }
    {
        char **nf = realloc(ax->flow, (ax->n + 1) * sizeof *nf), **nl;
        double *ns;
        if (!nf)
            return rv_fail(e, RV_EIO, "out of memory");
        ax->flow = nf;
        nl = realloc(ax->label, (ax->n + 1) * sizeof *nl);
        if (!nl)
            return rv_fail(e, RV_EIO, "out of memory");
        ax->label = nl;
        nl = realloc(ax->at, (ax->n + 1) * sizeof *nl);
        if (!nl)
            return rv_fail(e, RV_EIO, "out of memory");
        ax->at = nl;
        ns = realloc(ax->si, (ax->n + 1) * sizeof *ns);
        if (!ns)
            return rv_fail(e, RV_EIO, "out of memory");
        ax->si = ns;
    }
    ax->flow[ax->n] = strdup(buf);
    ax->label[ax->n] = strdup(v->kind == RV_NODE_SCALAR ? v->text : buf);
    ax->at[ax->n] = strdup(rv_node_where(v, where, sizeof where));
    ax->si[ax->n] = si;
    if (!ax->flow[ax->n] || !ax->label[ax->n] || !ax->at[ax->n]) {
        free(ax->flow[ax->n]);
        free(ax->label[ax->n]);
        free(ax->at[ax->n]);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    *idx = ax->n++;
    return RV_OK;
}

/* `rows`: further runs, each giving every swept path a value. */
static int read_rows(const rv_tree *sw, pl_sweep *s, rv_err *e)
{
    const rv_node *rows = rv_tree_get(sw, "rows");
    char where[512];
    size_t i, a;
    if (!rows)
        return RV_OK;
    if (rows->kind != RV_NODE_SEQ)
        return rv_fail(e, RV_EINPUT, "%s: rows: expected a list of mappings, e.g. "
                       "[{track.support.k: 75 MN/m, track.unsupported.count: 2}]",
                       rv_node_where(rows, where, sizeof where));
    s->row_index = calloc(rows->n * s->n_axes + 1, sizeof *s->row_index);
    if (!s->row_index)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < rows->n; i++) {
        const rv_node *row = rows->items[i];
        if (row->kind != RV_NODE_MAP)
            return rv_fail(e, RV_EINPUT, "%s: rows.%zu: expected a mapping of the swept "
                           "paths to values", rv_node_where(row, where, sizeof where), i);
        for (a = 0; a < row->n; a++) {
            size_t k;
            for (k = 0; k < s->n_axes && strcmp(s->axes[k].path, row->keys[a]) != 0; k++)
                ;
            if (k == s->n_axes)
                return rv_fail(e, RV_EINPUT, "%s: rows.%zu: \"%s\" is not a swept path "
                               "(a row sets the paths of the sweep section)",
                               rv_node_where(row->items[a], where, sizeof where), i,
                               row->keys[a]);
        }
        for (a = 0; a < s->n_axes; a++) {
            long at = rv_node_find(row, s->axes[a].path);
            int rc;
            if (at < 0)
                return rv_fail(e, RV_EINPUT, "%s: rows.%zu: missing a value for %s",
                               rv_node_where(row, where, sizeof where), i, s->axes[a].path);
            if ((rc = axis_value(&s->axes[a], row->items[at], &s->row_index[i * s->n_axes + a], e)))
                return rc;
        }
    }
    s->n_runs += rows->n;
    return RV_OK;
}

/* Name in a message about a run the swept value it is about and where the
   sweep file wrote it: the run's case gets it through a --set of its own. */
static void note_swept(rv_err *e, const pl_axis *ax, size_t v)
{
    rv_err_prefix(e, "%s: sweep.%s: ", ax->at[v], ax->path);
}

/* Write a tree as YAML text (malloc'd). */
static int tree_text(const rv_tree *t, char **text, rv_err *e)
{
    size_t len = 0;
    FILE *f = open_memstream(text, &len);
    int rc;
    *text = NULL;
    if (!f)
        return rv_fail(e, RV_EIO, "out of memory");
    rc = rv_tree_write(t, f);
    if (fclose(f) != 0 && rc == RV_OK)
        rc = RV_EIO;
    if (rc != RV_OK) {
        free(*text);
        *text = NULL;
        return rv_fail(e, rc, "out of memory writing the case");
    }
    return RV_OK;
}

/* Two 64-bit FNV-1a hashes of a text (different offsets): 128 bits, so
   that runs taken for the same physics are, short of a 2^-100 chance. */
static void text_hash(const char *t, uint64_t h[2])
{
    h[0] = 14695981039346656037ull;
    h[1] = 1099511628211ull * 31ull + 7ull;
    for (; *t; t++) {
        h[0] = (h[0] ^ (unsigned char)*t) * 1099511628211ull;
        h[1] = (h[1] ^ (unsigned char)*t) * 1099511628211ull + 0x9e3779b97f4a7c15ull;
    }
}

/*
 * Run r's case (*out, may be NULL when only the hashes are wanted), and
 * when phys is given the hashes of its text (raw) and of its physics: the
 * text with the settings that have no effect made the same (a void's
 * depth and place when there is no void).
 */
static int run_case(const pl_sweep *s, size_t r, char **out, uint64_t raw[2],
                    uint64_t phys[2], rv_err *e);

int pl_sweep_case(const pl_sweep *s, size_t r, char **out, rv_err *e)
{
    return run_case(s, r, out, NULL, NULL, e);
}

static int run_case(const pl_sweep *s, size_t r, char **out, uint64_t raw[2],
                    uint64_t phys[2], rv_err *e)
{
    rv_tree *t = NULL;
    size_t n_voids = 0;
    t2_case tc;
    rv_ground gc;
    char *text = NULL;
    size_t a;
    int rc;
    if (out)
        *out = NULL;
    if ((rc = rv_tree_load_string("{}", "sweep", &t, e)) ||
        (rc = rv_tree_merge(t, s->base->root, e)) ||
        (rc = rv_tree_adopt_origins(t, s->base, e))) {
        rv_tree_free(&t);
        return rc;
    }
    for (a = 0; a < s->n_axes && rc == RV_OK; a++) {
        char assign[8192];
        snprintf(assign, sizeof assign, "%s=%s", s->axes[a].path,
                 s->axes[a].flow[pl_sweep_index(s, r, a)]);
        if ((rc = rv_schemas_set(t, assign, e)) != RV_OK)
            note_swept(e, &s->axes[a], pl_sweep_index(s, r, a));
    }
    /* Both stages must accept the case before anything runs.  A load that
       fails may have read some lists already: free in either case. */
    if (rc == RV_OK) {
        rc = t2_case_load(t, &tc, e);
        n_voids = tc.n_voids;
        t2_case_free(&tc);
    }
    if (rc == RV_OK) {
        rc = rv_ground_load(t, &gc, e);
        rv_ground_free(&gc);
    }
    /* A trackfreq run's section too (its enumerations and ranges), so a
       wrong value fails here, with its place in the sweep file. */
    if (rc == RV_OK && rv_tree_get(t, "trackfreq")) {
        tf_case fc;
        memset(&fc, 0, sizeof fc);
        rc = tf_case_load(t, &fc, e);
        tf_case_free(&fc);
    }
    if (rc == RV_OK)
        rc = tree_text(t, &text, e);
    if (rc == RV_OK && phys) {
        text_hash(text, raw);
        memcpy(phys, raw, 2 * sizeof *phys);
        /* No void: its depth and first sleeper are read by nothing. */
        if (n_voids == 0) {
            /* A tree these cannot be set in keeps its own hash: the run is
               then only taken for another when its case is the same. */
            char *canon = NULL;
            rv_err ignored;
            if (rv_tree_set(t, "track.unsupported.gap=0 m", &ignored) == RV_OK &&
                rv_tree_set(t, "track.unsupported.first=auto", &ignored) == RV_OK &&
                tree_text(t, &canon, &ignored) == RV_OK)
                text_hash(canon, phys);
            free(canon);
        }
    }
    rv_tree_free(&t);
    /* A swept value the stages reject is reported at the --set it became:
       name where it was written too. */
    for (a = 0; e && rc == RV_EINPUT && a < s->n_axes; a++) {
        char set[300];
        size_t n = (size_t)snprintf(set, sizeof set, "--set %s", s->axes[a].path);
        if (strncmp(e->msg, set, n) == 0 && (e->msg[n] == ':' || e->msg[n] == '\0')) {
            note_swept(e, &s->axes[a], pl_sweep_index(s, r, a));
            break;
        }
    }
    if (rc) {
        free(text);
        rv_err_prefix(e, "run %zu: ", r + 1);
        return rc;
    }
    if (out)
        *out = text;
    else
        free(text);
    return RV_OK;
}

size_t pl_sweep_plausible(const pl_sweep *s, rv_plausible_fn fn, void *ctx)
{
    const char *sections[] = {"sweep", "rows"};
    size_t count = rv_plausible_scan(s->base, fn, ctx), k, i, j;
    /* The swept values, each under the path it sets. */
    for (k = 0; k < 2; k++) {
        const rv_node *sec = rv_tree_get(s->spec, sections[k]);
        for (i = 0; sec && i < sec->n; i++) {
            const rv_node *items = sec->items[i];
            if (sec->kind == RV_NODE_MAP && items->kind == RV_NODE_SEQ) {
                for (j = 0; j < items->n; j++) {
                    char msg[1024], where[512];
                    if (rv_plausible_check(sec->keys[i], items->items[j], msg, sizeof msg)) {
                        fn(ctx, rv_node_where(items->items[j], where, sizeof where), msg);
                        count++;
                    }
                }
            } else if (sec->kind == RV_NODE_SEQ && items->kind == RV_NODE_MAP) {
                for (j = 0; j < items->n; j++) {
                    char msg[1024], where[512];
                    if (rv_plausible_check(items->keys[j], items->items[j], msg, sizeof msg)) {
                        fn(ctx, rv_node_where(items->items[j], where, sizeof where), msg);
                        count++;
                    }
                }
            }
        }
    }
    return count;
}

typedef struct run_hash {
    uint64_t phys[2], raw[2];
    size_t run;
} run_hash;

static int by_physics(const void *a, const void *b)
{
    const run_hash *x = a, *y = b;
    int k;
    for (k = 0; k < 2; k++)
        if (x->phys[k] != y->phys[k])
            return x->phys[k] < y->phys[k] ? -1 : 1;
    return x->run < y->run ? -1 : x->run > y->run;
}

int pl_sweep_check(pl_sweep *s, rv_progress *pr, rv_err *e)
{
    run_hash *h = malloc((s->n_runs + 1) * sizeof *h);
    size_t r, i;
    int rc = RV_OK;
    free(s->same_as);
    free(s->same_case);
    s->same_as = malloc((s->n_runs + 1) * sizeof *s->same_as);
    s->same_case = calloc(s->n_runs + 1, 1);
    s->n_same = 0;
    if (!h || !s->same_as || !s->same_case) {
        free(h);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        h[r].run = r;
        s->same_as[r] = r;
        rc = run_case(s, r, NULL, h[r].raw, h[r].phys, e);
        rv_progress_update(pr, (double)(r + 1));
    }
    if (rc == RV_OK) {
        /* Sorted by physics, then run: each group's first is its earliest. */
        qsort(h, s->n_runs, sizeof *h, by_physics);
        for (i = 1; i < s->n_runs; i++) {
            size_t k = i;
            while (k > 0 && memcmp(h[k - 1].phys, h[i].phys, sizeof h[i].phys) == 0)
                k--;
            if (k == i)
                continue;
            s->same_as[h[i].run] = h[k].run;
            s->same_case[h[i].run] = memcmp(h[k].raw, h[i].raw, sizeof h[i].raw) == 0;
            s->n_same++;
        }
    }
    free(h);
    return rc;
}
