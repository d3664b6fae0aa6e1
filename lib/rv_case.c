#include "rv_case.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rv_esc.h"
#include "rv_plausible.h"

#define WHERE 512

size_t rv_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i, j;
    size_t row[64];
    if (lb >= 64 || la >= 64)
        return la > lb ? la : lb;
    for (j = 0; j <= lb; j++)
        row[j] = j;
    for (i = 1; i <= la; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (j = 1; j <= lb; j++) {
            size_t up = row[j];
            size_t best = diag + (a[i - 1] != b[j - 1]);
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            if (up + 1 < best)
                best = up + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* Does a concrete path ("a.0.b") match a pattern ("a.*.b")? */
static int path_matches(const char *pattern, const char *path, size_t plen)
{
    const char *p = pattern, *q = path, *qend = path + plen;
    while (*p && q < qend) {
        size_t lp = strcspn(p, "."), lq = 0;
        while (q + lq < qend && q[lq] != '.')
            lq++;
        if (!(lp == 1 && *p == '*') && (lp != lq || strncmp(p, q, lp) != 0))
            return 0;
        if (lp == 1 && *p == '*') {
            size_t k;
            for (k = 0; k < lq; k++)
                if (q[k] < '0' || q[k] > '9')
                    return 0;
        }
        p += lp;
        q += lq;
        if (*p == '.')
            p++;
        if (q < qend && *q == '.')
            q++;
    }
    return *p == '\0' && q == qend;
}

/* Is path exactly a key, or a section above some key? */
static int path_known(const rv_schema *s, const char *path, int *is_leaf)
{
    size_t i, len = strlen(path);
    for (i = 0; i < s->n_keys; i++) {
        const char *k = s->keys[i].path;
        if (path_matches(k, path, len)) {
            *is_leaf = s->keys[i].kind != RV_KEY_ROWS;
            return 1;
        }
    }
    for (i = 0; i < s->n_keys; i++) {
        const char *k = s->keys[i].path;
        /* A prefix: the pattern's first components match path. */
        size_t klen = strlen(k), cut;
        for (cut = 0; cut < klen; cut++) {
            if (k[cut] == '.') {
                char pre[256];
                if (cut >= sizeof pre)
                    break;
                memcpy(pre, k, cut);
                pre[cut] = '\0';
                if (path_matches(pre, path, len)) {
                    *is_leaf = 0;
                    return 1;
                }
            }
        }
    }
    return 0;
}

/*
 * If the key pattern lies below parent (a concrete path, "" for the top),
 * write the name of its component right under parent into name and return 1.
 */
static int child_name(const char *pattern, const char *parent, char *name,
                      size_t n)
{
    size_t plen = strlen(parent), comps = 0, cut, clen;
    const char *rest = pattern;
    if (plen) {
        size_t want = 1, j;
        char pre[256];
        for (j = 0; j < plen; j++)
            want += parent[j] == '.';
        for (cut = 0; pattern[cut]; cut++)
            if (pattern[cut] == '.' && ++comps == want)
                break;
        if (!pattern[cut] || cut >= sizeof pre)
            return 0;
        memcpy(pre, pattern, cut);
        pre[cut] = '\0';
        if (!path_matches(pre, parent, plen))
            return 0;
        rest = pattern + cut + 1;
    }
    clen = strcspn(rest, ".");
    if (clen >= n)
        return 0;
    memcpy(name, rest, clen);
    name[clen] = '\0';
    return 1;
}

/* The closest known sibling of an unknown name, or "" if none is close. */
static const char *suggest(const rv_schema *s, const char *parent,
                           const char *name, char *buf, size_t n)
{
    size_t i, best = (size_t)-1;
    char comp[128];
    buf[0] = '\0';
    for (i = 0; i < s->n_keys; i++) {
        size_t d;
        if (!child_name(s->keys[i].path, parent, comp, sizeof comp))
            continue;
        d = rv_edit_distance(comp, name);
        if (d < best) {
            best = d;
            snprintf(buf, n, "%s", comp);
        }
    }
    /* Close means a typo, not a different word: at most 3 edits and at
       most about half the name. */
    if (best == (size_t)-1 || best > 3 || best * 2 > strlen(name) + 1)
        buf[0] = '\0';
    return buf;
}

/* Known names under parent, comma separated, for the message. */
static void list_siblings(const rv_schema *s, const char *parent, char *buf,
                          size_t n)
{
    size_t i, used = 0;
    char comp[128], probe[132];
    buf[0] = '\0';
    for (i = 0; i < s->n_keys; i++) {
        if (!child_name(s->keys[i].path, parent, comp, sizeof comp))
            continue;
        snprintf(probe, sizeof probe, ", %s,", comp);
        {
            char padded[1100];
            snprintf(padded, sizeof padded, ", %s,", buf);
            if (strstr(padded, probe))
                continue;
        }
        if (used + strlen(comp) + 3 >= n)
            break;
        used += (size_t)snprintf(buf + used, n - used, "%s%s", used ? ", " : "",
                                 comp);
    }
}

/* Is this concrete path a ROWS key (a list whose items are mappings)? */
static int path_is_list(const rv_schema *s, const char *path)
{
    size_t i;
    for (i = 0; i < s->n_keys; i++)
        if (s->keys[i].kind == RV_KEY_ROWS &&
            path_matches(s->keys[i].path, path, strlen(path)))
            return 1;
    return 0;
}

static int is_foreign(const rv_schema *s, const char *top)
{
    size_t i;
    for (i = 0; i < s->n_foreign; i++)
        if (strcmp(s->foreign[i], top) == 0)
            return 1;
    return 0;
}

static int check_unknown(const rv_schema *s, const rv_node *n,
                         const char *path, rv_err *e)
{
    size_t i;
    char child[512];
    if (n->kind == RV_NODE_SCALAR)
        return RV_OK;
    for (i = 0; i < n->n; i++) {
        int leaf = 0, rc;
        const char *name;
        char idx[32];
        if (n->kind == RV_NODE_MAP) {
            name = n->keys[i];
        } else {
            snprintf(idx, sizeof idx, "%zu", i);
            name = idx;
        }
        snprintf(child, sizeof child, "%s%s%s", path, *path ? "." : "", name);
        if (!*path && is_foreign(s, name))
            continue;
        if (n->kind == RV_NODE_MAP && (name[0] == '\0' || strchr(name, '.'))) {
            char where[WHERE];
            const rv_node pos = {RV_NODE_SCALAR, n->items[i]->origin, n->key_line[i],
                                 n->key_col[i], NULL, 0, 0, NULL, NULL, NULL, NULL};
            return rv_fail(e, RV_EINPUT, "%s: key \"%s\": a key is one name; write "
                           "nested sections (a: {b: 1}), not dots or an empty key",
                           rv_node_where(&pos, where, sizeof where), name);
        }
        if (!path_known(s, child, &leaf)) {
            char sug[128], sib[1024], where[WHERE];
            const rv_node pos = {RV_NODE_SCALAR, n->items[i]->origin,
                                 n->kind == RV_NODE_MAP ? n->key_line[i] : n->items[i]->line,
                                 n->kind == RV_NODE_MAP ? n->key_col[i] : n->items[i]->col,
                                 NULL, 0, 0, NULL, NULL, NULL, NULL};
            rv_node_where(&pos, where, sizeof where);
            if (n->kind == RV_NODE_SEQ)
                return rv_fail(e, RV_EINPUT, "%s: %s is not a list", where,
                               path);
            if (suggest(s, path, name, sug, sizeof sug)[0])
                return rv_fail(e, RV_EINPUT, "%s: unknown key \"%s\"; did you "
                               "mean \"%s%s%s\"?", where, child, path,
                               *path ? "." : "", sug);
            list_siblings(s, path, sib, sizeof sib);
            return rv_fail(e, RV_EINPUT, "%s: unknown key \"%s\" (known here: "
                           "%s)", where, child, sib);
        }
        if (!leaf && n->items[i]->kind != RV_NODE_MAP &&
            !(n->items[i]->kind == RV_NODE_SEQ && path_is_list(s, child))) {
            char where[WHERE];
            return rv_fail(e, RV_EINPUT, "%s: %s is a section: expected a "
                           "mapping of its keys (%s: {key: value}), not %s",
                           rv_node_where(n->items[i], where, sizeof where), child,
                           name, n->items[i]->kind == RV_NODE_SEQ ? "a list"
                                                                  : "a single value");
        }
        if (!leaf && (rc = check_unknown(s, n->items[i], child, e)) != RV_OK)
            return rc;
    }
    return RV_OK;
}

const char *rv_case_written(const rv_tree *t, const char *a, const char *b)
{
    return !rv_tree_get(t, a) && rv_tree_get(t, b) ? b : a;
}

int rv_case_fail_at(const rv_tree *t, const char *path, rv_err *e,
                    const char *fmt, ...)
{
    char where[WHERE], msg[RV_ERR_MSG], up[256], *dot;
    const rv_node *n = rv_tree_get(t, path);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (n)
        return rv_fail(e, RV_EINPUT, "%s: %s: %s", rv_node_where(n, where, sizeof where),
                       path, msg);
    /* The key keeps its default, so the value it conflicts with was written
       elsewhere: name the nearest section written around the key (where
       that value usually is), or else the file. */
    snprintf(up, sizeof up, "%s", path);
    while (!n && (dot = strrchr(up, '.')) != NULL) {
        *dot = '\0';
        n = rv_tree_get(t, up);
    }
    if (n)
        rv_node_where(n, where, sizeof where);
    else
        snprintf(where, sizeof where, "%s",
                 t && t->root && t->root->origin ? t->root->origin : "(default)");
    return rv_fail(e, RV_EINPUT, "%s: %s (default): %s", where, path, msg);
}

static int fail_node(const rv_node *n, const char *path, rv_err *e,
                     const char *what)
{
    char where[WHERE];
    return rv_fail(e, RV_EINPUT, "%s: %s: %s", rv_node_where(n, where, sizeof where),
                   path, what);
}

/* v as text with enough digits that it is seen to break the limit (150.0000001
   is not shown as 150 against a limit of 150). */
static const char *distinct(double v, const rv_key *k, int low, char *buf, size_t n)
{
    int p;
    for (p = 6; p <= 17; p++) {
        double shown;
        snprintf(buf, n, "%.*g", p, v);
        shown = strtod(buf, NULL);
        if (low ? ((k->flags & RV_KEY_MIN_EXCL) ? !(shown > k->min) : !(shown >= k->min))
                : ((k->flags & RV_KEY_MAX_EXCL) ? !(shown < k->max) : !(shown <= k->max)))
            break;
    }
    return buf;
}

static int check_range(const rv_key *k, const rv_node *n, const char *path,
                       double v, rv_err *e)
{
    char msg[512], got[40], sug[96];
    const char *unit = k->unit && strcmp(k->unit, "—") != 0 ? k->unit : "";
    const char *sp = *unit ? " " : "";
    int low = (k->flags & RV_KEY_MIN_EXCL) ? !(v > k->min) : !(v >= k->min);
    int high = (k->flags & RV_KEY_MAX_EXCL) ? !(v < k->max) : !(v <= k->max);
    size_t len;
    double bare;
    if (!low && !high)
        return RV_OK;
    distinct(v, k, low, got, sizeof got);
    if (low)
        len = (size_t)snprintf(msg, sizeof msg, "must be %s %g%s%s, got %s%s%s",
                               (k->flags & RV_KEY_MIN_EXCL) ? ">" : ">=", k->min, sp, unit,
                               got, sp, unit);
    else
        len = (size_t)snprintf(msg, sizeof msg, "must be %s %g%s%s, got %s%s%s",
                               (k->flags & RV_KEY_MAX_EXCL) ? "<" : "<=", k->max, sp, unit,
                               got, sp, unit);
    /* A bare number is SI: 1.5 for a void's depth is 1.5 m, likely 1.5 mm. */
    if (len < sizeof msg && n->kind == RV_NODE_SCALAR && rv_parse_number(n->text, &bare) == 0 &&
        rv_plausible_suggest(path, got, v, sug, sizeof sug))
        snprintf(msg + len, sizeof msg - len, " (a number without a unit is read in SI); "
                 "did you mean %s?", sug);
    return fail_node(n, path, e, msg);
}

static int is_auto(const rv_key *k, const rv_node *n)
{
    return (k->flags & RV_KEY_AUTO) && n->kind == RV_NODE_SCALAR &&
           strcmp(n->text, k->auto_word ? k->auto_word : "auto") == 0;
}

static int read_number(const rv_key *k, const rv_node *n, const char *path,
                       double *out, rv_err *e)
{
    char why[256];
    if (n->kind != RV_NODE_SCALAR || n->is_null)
        return fail_node(n, path, e, "expected a number (with or without a "
                         "unit), not a section, list or empty value");
    if (is_auto(k, n)) {
        *out = NAN;
        return RV_OK;
    }
    if (rv_quantity_parse(n->text, k->dim, out, why, sizeof why, NULL) != 0) {
        if (k->flags & RV_KEY_AUTO) {
            size_t len = strlen(why);
            snprintf(why + len, sizeof why - len, " (or \"%s\")",
                     k->auto_word ? k->auto_word : "auto");
        }
        return fail_node(n, path, e, why);
    }
    return check_range(k, n, path, *out, e);
}

static int read_int(const rv_key *k, const rv_node *n, const char *path,
                    long *out, rv_err *e)
{
    double v;
    if (is_auto(k, n)) {
        *out = -1;
        return RV_OK;
    }
    if (n->kind == RV_NODE_SCALAR && !n->is_null) {
        char why[256];
        if (rv_number_leading_zero(n->text, why, sizeof why))
            return fail_node(n, path, e, why);
    }
    if (n->kind != RV_NODE_SCALAR || n->is_null ||
        rv_parse_number(n->text, &v) != 0 || v != floor(v) || fabs(v) > 1e9)
        return fail_node(n, path, e, "expected a whole number");
    *out = (long)v;
    return check_range(k, n, path, v, e);
}

static int read_enum(const rv_key *k, const rv_node *n, const char *path,
                     int *out, rv_err *e)
{
    const char *c = k->choices;
    int idx = 0;
    char msg[512];
    if (n->kind == RV_NODE_SCALAR && !n->is_null) {
        while (*c) {
            size_t len = strcspn(c, "|");
            if (strlen(n->text) == len && strncmp(c, n->text, len) == 0) {
                *out = idx;
                return RV_OK;
            }
            c += len + (c[len] == '|');
            idx++;
        }
    }
    snprintf(msg, sizeof msg, "expected one of %s, got \"%s\"", k->choices,
             n->kind == RV_NODE_SCALAR ? n->text : "(a section or list)");
    return fail_node(n, path, e, msg);
}

static int read_list(const rv_key *k, const rv_node *n, const char *path,
                     rv_list *out, rv_err *e)
{
    size_t i;
    char item[512];
    free(out->v);
    out->v = NULL;
    out->n = 0;
    if (is_auto(k, n))
        return RV_OK;
    if (n->kind != RV_NODE_SEQ)
        return fail_node(n, path, e, "expected a list, e.g. [0, 2.5 m]");
    if (n->n == 0)
        return fail_node(n, path, e, "the list is empty");
    out->v = calloc(n->n, sizeof *out->v);
    if (!out->v)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < n->n; i++) {
        int rc;
        rv_key item_key = *k;   /* "auto" stands for the whole list only */
        item_key.flags &= ~RV_KEY_AUTO;
        snprintf(item, sizeof item, "%s.%zu", path, i);
        if ((rc = read_number(&item_key, n->items[i], item, &out->v[i], e)) != RV_OK)
            return rc;
        out->n++;
    }
    return RV_OK;
}

static int read_value(const rv_key *k, const rv_node *n, const char *path,
                      char *base, rv_err *e);

/* Is key f a field of the rows of ROWS key k ("k.*.field")? */
static const char *row_field(const rv_key *k, const rv_key *f)
{
    size_t plen = strlen(k->path);
    if (strncmp(f->path, k->path, plen) != 0 || strncmp(f->path + plen, ".*.", 3) != 0)
        return NULL;
    return f->path + plen + 3;
}

/*
 * An item of a list of mappings as a user writes it, for messages about
 * that list: the first item of its default, or else each field with its
 * default or a typical value ({index: 0, gap: 1.5 mm}).
 */
static const char *row_example(const rv_schema *s, size_t ki, char *buf, size_t n)
{
    const rv_key *k = &s->keys[ki];
    rv_tree *deft = NULL;
    rv_err ignored;
    char text[1200];
    size_t used = 0, j;
    rv_err_clear(&ignored);
    snprintf(text, sizeof text, "v: %s", k->def ? k->def : "[]");
    buf[0] = '\0';
    if (rv_tree_load_string(text, "default", &deft, &ignored) == RV_OK &&
        deft->root->items[0]->kind == RV_NODE_SEQ && deft->root->items[0]->n > 0 &&
        deft->root->items[0]->items[0]->kind == RV_NODE_MAP) {
        const rv_node *row = deft->root->items[0]->items[0];
        used = (size_t)snprintf(buf, n, "{");
        for (j = 0; j < row->n && used < n; j++)
            used += (size_t)snprintf(buf + used, n - used, "%s%s: %s", j ? ", " : "",
                                     row->keys[j], row->items[j]->kind == RV_NODE_SCALAR
                                                       ? row->items[j]->text : "...");
        if (used < n)
            snprintf(buf + used, n - used, "}");
        rv_tree_free(&deft);
        return buf;
    }
    rv_tree_free(&deft);
    used = (size_t)snprintf(buf, n, "{");
    for (j = ki + 1; j < s->n_keys && used < n; j++) {
        const rv_key *f = &s->keys[j];
        const char *fname = row_field(k, f);
        char value[64], fpath[600];
        const rv_plausible *p;
        if (!fname)
            continue;
        snprintf(fpath, sizeof fpath, "%s", f->path);
        p = rv_plausible_find(fpath);
        if (f->def && strcmp(f->def, "\"\"") != 0)
            snprintf(value, sizeof value, "%s", f->def);
        else if (f->kind == RV_KEY_NUMBER && p) {
            double fs;
            rv_dim d;
            char why[64];
            if (rv_unit_parse(p->show, &fs, &d, why, sizeof why) != 0)
                fs = 1.0;
            snprintf(value, sizeof value, "%g %s", p->typical / fs, p->show);
        } else if (f->kind == RV_KEY_NUMBER || f->kind == RV_KEY_INT)
            snprintf(value, sizeof value, "%g", f->min);
        else
            snprintf(value, sizeof value, "...");
        used += (size_t)snprintf(buf + used, n - used, "%s%s: %s", used > 1 ? ", " : "",
                                 fname, value);
    }
    if (used < n)
        snprintf(buf + used, n - used, "}");
    return buf;
}

/* Row fields of a ROWS key are the keys after it whose path extends it. */
static int read_rows(const rv_schema *s, size_t ki, const rv_node *n,
                     const char *path, char *base, rv_err *e)
{
    const rv_key *k = &s->keys[ki];
    rv_rows *rows = (rv_rows *)(base + k->offset);
    size_t i, j;
    free(rows->rows);
    rows->rows = NULL;
    rows->n = 0;
    if (n->kind != RV_NODE_SEQ) {
        char ex[600], msg[700];
        snprintf(msg, sizeof msg, "expected a list of mappings, e.g. [%s]%s",
                 row_example(s, ki, ex, sizeof ex),
                 n->kind == RV_NODE_MAP ? " (an item is addressed by its index or its "
                                          "name: --set PATH.0.KEY=... or PATH.NAME.KEY=...)"
                                        : "");
        return fail_node(n, path, e, msg);
    }
    if (n->n == 0)
        return RV_OK;
    rows->rows = calloc(n->n, k->row_size);
    if (!rows->rows)
        return rv_fail(e, RV_EIO, "out of memory");
    rows->n = n->n;
    for (i = 0; i < n->n; i++) {
        const rv_node *row = n->items[i];
        char *rbase = (char *)rows->rows + i * k->row_size;
        char rpath[512];
        snprintf(rpath, sizeof rpath, "%s.%zu", path, i);
        if (row->kind != RV_NODE_MAP) {
            char ex[600], msg[700];
            snprintf(msg, sizeof msg, "expected a mapping such as %s",
                     row_example(s, ki, ex, sizeof ex));
            return fail_node(row, rpath, e, msg);
        }
        for (j = ki + 1; j < s->n_keys; j++) {
            const rv_key *f = &s->keys[j];
            const char *fname;
            const rv_node *v;
            char fpath[600];
            int rc;
            long at;
            if (!(fname = row_field(k, f)))
                continue;
            snprintf(fpath, sizeof fpath, "%s.%s", rpath, fname);
            at = rv_node_find(row, fname);
            v = at >= 0 ? row->items[at] : NULL;
            if (!v && !f->def) {
                char msg[128];
                snprintf(msg, sizeof msg, "missing \"%s\"", fname);
                return fail_node(row, rpath, e, msg);
            }
            if (v) {
                rc = read_value(f, v, fpath, rbase, e);
            } else {
                /* A row field's default, written in YAML like a value. */
                rv_tree *deft = NULL;
                char text[512];
                snprintf(text, sizeof text, "v: %s", f->def);
                rc = rv_tree_load_string(text, "default", &deft, e);
                if (rc == RV_OK)
                    rc = read_value(f, deft->root->items[0], fpath, rbase, e);
                rv_tree_free(&deft);
            }
            if (rc != RV_OK)
                return rc;
        }
    }
    return RV_OK;
}

static int read_value(const rv_key *k, const rv_node *n, const char *path,
                      char *base, rv_err *e)
{
    char *dst = base + k->offset;
    switch (k->kind) {
    case RV_KEY_NUMBER:
        return read_number(k, n, path, (double *)(void *)dst, e);
    case RV_KEY_INT:
        return read_int(k, n, path, (long *)(void *)dst, e);
    case RV_KEY_ENUM:
        return read_enum(k, n, path, (int *)(void *)dst, e);
    case RV_KEY_STRING:
        if (n->kind != RV_NODE_SCALAR || n->is_null)
            return fail_node(n, path, e, "expected a text value");
        if (strlen(n->text) >= RV_CASE_STRING)
            return fail_node(n, path, e, "text longer than 127 bytes");
        /* C0, DEL and C1 (in UTF-8): a name reaches titles, tables,
           terminals and logs, where such a character is a command. */
        if (rv_esc_has_control(n->text))
            return fail_node(n, path, e, "control characters (such as "
                             "newlines, tabs or escapes) are not allowed here");
        strcpy(dst, n->text);
        return RV_OK;
    case RV_KEY_NUMBER_LIST:
        return read_list(k, n, path, (rv_list *)(void *)dst, e);
    case RV_KEY_ROWS:
        break;
    }
    return rv_fail(e, RV_EINPUT, "%s: internal: unexpected key kind", path);
}

int rv_case_read(const rv_schema *s, const rv_tree *t, void *out, rv_err *e)
{
    size_t i;
    char *base = out;
    int rc;
    for (i = 0; i < s->n_keys; i++) {
        const rv_key *k = &s->keys[i];
        const rv_node *n;
        rv_tree *deft = NULL;
        if (strstr(k->path, ".*."))
            continue; /* row fields: read with their list */
        n = rv_tree_get(t, k->path);
        if (!n) {
            /* The default is written in YAML like a user's value. */
            char text[512], origin[300];
            if (!k->def)
                return rv_fail(e, RV_EINPUT, "%s: required key %s is missing",
                               t->root ? t->root->origin : "case", k->path);
            snprintf(text, sizeof text, "v: %s", k->def);
            snprintf(origin, sizeof origin, "default of %s", k->path);
            if ((rc = rv_tree_load_string(text, origin, &deft, e)) != RV_OK)
                return rc;
            n = deft->root->items[0];
        }
        if (k->kind == RV_KEY_ROWS)
            rc = read_rows(s, i, n, k->path, base, e);
        else
            rc = read_value(k, n, k->path, base, e);
        rv_tree_free(&deft);
        if (rc != RV_OK)
            return rc;
    }
    return check_unknown(s, t->root, "", e);
}

void rv_case_free_values(const rv_schema *s, void *out)
{
    size_t i;
    char *base = out;
    for (i = 0; i < s->n_keys; i++) {
        const rv_key *k = &s->keys[i];
        if (strstr(k->path, ".*."))
            continue;
        if (k->kind == RV_KEY_NUMBER_LIST) {
            rv_list *l = (rv_list *)(void *)(base + k->offset);
            free(l->v);
            l->v = NULL;
            l->n = 0;
        } else if (k->kind == RV_KEY_ROWS) {
            rv_rows *r = (rv_rows *)(void *)(base + k->offset);
            free(r->rows);
            r->rows = NULL;
            r->n = 0;
        }
    }
}

static const char *kind_name(const rv_key *k, char *buf, size_t n)
{
    switch (k->kind) {
    case RV_KEY_NUMBER:
        return rv_dim_describe(k->dim, buf, n);
    case RV_KEY_INT:
        return "whole number";
    case RV_KEY_ENUM:
        snprintf(buf, n, "one of `%s`", k->choices);
        return buf;
    case RV_KEY_STRING:
        return "text";
    case RV_KEY_NUMBER_LIST: {
        char dim[128];
        snprintf(buf, n, "list of %s", rv_dim_describe(k->dim, dim, sizeof dim));
        return buf;
    }
    case RV_KEY_ROWS:
        return "list of mappings";
    }
    return "?";
}

int rv_case_write_docs(const rv_schema *s, FILE *f)
{
    size_t i;
    fprintf(f, "| key | type | default | meaning | source of the default |\n");
    fprintf(f, "|---|---|---|---|---|\n");
    for (i = 0; i < s->n_keys; i++) {
        const rv_key *k = &s->keys[i];
        char kind[256];
        fprintf(f, "| `%s` | %s | %s%s%s | %s | %s |\n", k->path,
                kind_name(k, kind, sizeof kind), k->def ? "`" : "",
                k->def ? k->def : "required", k->def ? "`" : "", k->doc,
                k->source ? k->source : "");
    }
    return ferror(f) ? RV_EIO : RV_OK;
}

/* Bytes of the struct a schema's top-level keys write into. */
static size_t struct_size(const rv_schema *s)
{
    size_t i, need = 1;
    for (i = 0; i < s->n_keys; i++) {
        const rv_key *k = &s->keys[i];
        size_t end = k->offset;
        if (strstr(k->path, ".*."))
            continue;
        switch (k->kind) {
        case RV_KEY_NUMBER: end += sizeof(double); break;
        case RV_KEY_INT: end += sizeof(long); break;
        case RV_KEY_ENUM: end += sizeof(int); break;
        case RV_KEY_STRING: end += RV_CASE_STRING; break;
        case RV_KEY_NUMBER_LIST: end += sizeof(rv_list); break;
        case RV_KEY_ROWS: end += sizeof(rv_rows); break;
        }
        if (end > need)
            need = end;
    }
    return need;
}

int rv_case_check(const rv_schema *s, const rv_tree *t, rv_err *e)
{
    /* Read into a scratch struct of the size the table implies: the same
       reading, so the same messages, as the stage's own. */
    void *scratch = calloc(1, struct_size(s) + sizeof(double));
    int rc;
    if (!scratch)
        return rv_fail(e, RV_EIO, "out of memory");
    rc = rv_case_read(s, t, scratch, e);
    rv_case_free_values(s, scratch);
    free(scratch);
    return rc;
}

int rv_case_path_matches(const char *pattern, const char *path)
{
    while (*pattern && *path) {
        if (*pattern == '*' && *path == '*') {
            pattern++;
            path++;
        } else if (*pattern == '*') {
            size_t len = strcspn(path, ".");
            if (len == 0)
                return 0;
            path += len;
            pattern++;
        } else if (*pattern++ != *path++) {
            return 0;
        }
    }
    return *pattern == '\0' && *path == '\0';
}

const rv_key *rv_case_find_key(const rv_schema *s, const char *path)
{
    size_t i;
    for (i = 0; i < s->n_keys; i++)
        if (rv_case_path_matches(s->keys[i].path, path))
            return &s->keys[i];
    return NULL;
}
