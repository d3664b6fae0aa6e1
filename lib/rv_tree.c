#include "rv_tree.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

/* Deep aliases are copied; these bound the copy (a "billion laughs" file).
   Nodes written out are bounded by the file's size; nodes copied through
   aliases are bounded separately and more tightly, since a few bytes of
   aliases can ask for millions and every later copy of the tree (the
   pipeline's runs) pays for them again. */
#define RV_TREE_MAX_DEPTH 64
#define RV_TREE_MAX_NODES 1000000
#define RV_TREE_MAX_ALIASED 10000

typedef struct build_ctx {
    yaml_document_t *doc;
    const char *origin;
    size_t made;
    size_t aliased;       /* nodes built a second time (through an alias) */
    unsigned char *built; /* per document node: built once already */
    rv_err *e;
} build_ctx;

static void node_free(rv_node *n)
{
    size_t i;
    if (!n)
        return;
    for (i = 0; i < n->n; i++) {
        node_free(n->items[i]);
        if (n->keys)
            free(n->keys[i]);
    }
    free(n->items);
    free(n->keys);
    free(n->key_line);
    free(n->key_col);
    free(n->text);
    free(n);
}

void rv_tree_free(rv_tree **t)
{
    size_t i;
    if (!t || !*t)
        return;
    node_free((*t)->root);
    for (i = 0; i < (*t)->n_origins; i++)
        free((*t)->origins[i]);
    free((*t)->origins);
    free(*t);
    *t = NULL;
}

static const char *add_origin(rv_tree *t, const char *origin)
{
    char **grown = realloc(t->origins, (t->n_origins + 1) * sizeof *grown);
    char *copy = strdup(origin);
    if (!grown || !copy) {
        free(copy);
        if (grown)
            t->origins = grown;
        return NULL;
    }
    t->origins = grown;
    t->origins[t->n_origins++] = copy;
    return copy;
}

static rv_node *node_new(rv_node_kind kind, const char *origin, int line,
                         int col)
{
    rv_node *n = calloc(1, sizeof *n);
    if (n) {
        n->kind = kind;
        n->origin = origin;
        n->line = line;
        n->col = col;
    }
    return n;
}

/* Append a (key, value) entry (MAP) or an item (SEQ). Takes value. */
static int node_append(rv_node *n, const char *key, int kline, int kcol,
                       rv_node *value)
{
    rv_node **items = realloc(n->items, (n->n + 1) * sizeof *items);
    if (!items)
        return -1;
    n->items = items;
    if (n->kind == RV_NODE_MAP) {
        char **keys = realloc(n->keys, (n->n + 1) * sizeof *keys);
        int *kl, *kc;
        if (!keys)
            return -1;
        n->keys = keys;
        kl = realloc(n->key_line, (n->n + 1) * sizeof *kl);
        if (!kl)
            return -1;
        n->key_line = kl;
        kc = realloc(n->key_col, (n->n + 1) * sizeof *kc);
        if (!kc)
            return -1;
        n->key_col = kc;
        n->keys[n->n] = strdup(key);
        if (!n->keys[n->n])
            return -1;
        n->key_line[n->n] = kline;
        n->key_col[n->n] = kcol;
    }
    n->items[n->n++] = value;
    return 0;
}

static int is_null_scalar(const yaml_node_t *y)
{
    const char *s = (const char *)y->data.scalar.value;
    if (y->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return 0;
    return s[0] == '\0' || strcmp(s, "~") == 0 || strcmp(s, "null") == 0 ||
           strcmp(s, "Null") == 0 || strcmp(s, "NULL") == 0;
}

/*
 * A tag the reader would drop (!!binary, !custom): refused, since the value
 * would silently mean something other than what the tag says.  The default
 * tags (!!str, !!map, !!seq) are what every untagged node gets, so they add
 * nothing and are accepted.  A NUL (\0, \u0000) in a scalar would cut it
 * short where C strings end, hiding what follows from every later check.
 */
static int check_node(build_ctx *c, const yaml_node_t *y, const char *what)
{
    int line = (int)y->start_mark.line + 1, col = (int)y->start_mark.column + 1;
    const char *tag = (const char *)y->tag;
    if (tag && strcmp(tag, YAML_STR_TAG) != 0 && strcmp(tag, YAML_MAP_TAG) != 0 &&
        strcmp(tag, YAML_SEQ_TAG) != 0) {
        const char *core = "tag:yaml.org,2002:";
        int is_core = strncmp(tag, core, strlen(core)) == 0;
        rv_fail(c->e, RV_EINPUT, "%s:%d:%d: %s has the YAML tag \"%s%s\", which railvib "
                "does not read: remove it and write the plain value (a number with its "
                "unit, a word or a list)", c->origin, line, col, what,
                is_core ? "!!" : "", is_core ? tag + strlen(core) : tag);
        return -1;
    }
    if (y->type == YAML_SCALAR_NODE &&
        memchr(y->data.scalar.value, '\0', y->data.scalar.length)) {
        rv_fail(c->e, RV_EINPUT, "%s:%d:%d: %s holds a NUL character (\\0 or \\u0000), "
                "which is not allowed in a case file", c->origin, line, col, what);
        return -1;
    }
    return 0;
}

static rv_node *build(build_ctx *c, yaml_node_t *y, int depth)
{
    int line = (int)y->start_mark.line + 1, col = (int)y->start_mark.column + 1;
    rv_node *n = NULL;
    size_t idx = (size_t)(y - c->doc->nodes.start);
    if (depth > RV_TREE_MAX_DEPTH || ++c->made > RV_TREE_MAX_NODES) {
        rv_fail(c->e, RV_EINPUT, "%s:%d:%d: document nests or repeats too "
                "deeply (aliases?)", c->origin, line, col);
        return NULL;
    }
    if (c->built[idx] && ++c->aliased > RV_TREE_MAX_ALIASED) {
        rv_fail(c->e, RV_EINPUT, "%s:%d:%d: aliases expand to more than %d "
                "nodes", c->origin, line, col, RV_TREE_MAX_ALIASED);
        return NULL;
    }
    c->built[idx] = 1;
    if (check_node(c, y, "a value") != 0)
        return NULL;
    switch (y->type) {
    case YAML_SCALAR_NODE:
        n = node_new(RV_NODE_SCALAR, c->origin, line, col);
        if (!n || !(n->text = strdup((const char *)y->data.scalar.value)))
            goto oom;
        n->is_null = is_null_scalar(y);
        return n;
    case YAML_SEQUENCE_NODE: {
        yaml_node_item_t *it;
        n = node_new(RV_NODE_SEQ, c->origin, line, col);
        if (!n)
            goto oom;
        for (it = y->data.sequence.items.start; it < y->data.sequence.items.top;
             it++) {
            rv_node *child =
                build(c, yaml_document_get_node(c->doc, *it), depth + 1);
            if (!child || node_append(n, NULL, 0, 0, child) != 0) {
                node_free(child);
                goto fail;
            }
        }
        return n;
    }
    case YAML_MAPPING_NODE: {
        yaml_node_pair_t *p;
        n = node_new(RV_NODE_MAP, c->origin, line, col);
        if (!n)
            goto oom;
        for (p = y->data.mapping.pairs.start; p < y->data.mapping.pairs.top;
             p++) {
            yaml_node_t *k = yaml_document_get_node(c->doc, p->key);
            int kl = (int)k->start_mark.line + 1,
                kc = (int)k->start_mark.column + 1;
            rv_node *child;
            if (k->type != YAML_SCALAR_NODE) {
                rv_fail(c->e, RV_EINPUT, "%s:%d:%d: a key must be a plain "
                        "name, not a list or mapping", c->origin, kl, kc);
                goto fail;
            }
            if (check_node(c, k, "a key") != 0)
                goto fail;
            if (rv_node_find(n, (const char *)k->data.scalar.value) >= 0) {
                rv_fail(c->e, RV_EINPUT, "%s:%d:%d: duplicate key \"%s\"",
                        c->origin, kl, kc, (const char *)k->data.scalar.value);
                goto fail;
            }
            child = build(c, yaml_document_get_node(c->doc, p->value), depth + 1);
            if (!child ||
                node_append(n, (const char *)k->data.scalar.value, kl, kc,
                            child) != 0) {
                node_free(child);
                goto fail;
            }
        }
        return n;
    }
    default:
        rv_fail(c->e, RV_EINPUT, "%s:%d:%d: empty YAML node", c->origin, line,
                col);
        return NULL;
    }
oom:
    rv_fail(c->e, RV_EIO, "out of memory reading %s", c->origin);
fail:
    node_free(n);
    if (c->e && c->e->code == RV_OK)
        rv_fail(c->e, RV_EIO, "out of memory reading %s", c->origin);
    return NULL;
}

static int parser_error(const yaml_parser_t *p, const char *text, size_t len,
                        const char *origin, rv_err *e)
{
    const yaml_mark_t *m = p->problem ? &p->problem_mark : &p->context_mark;
    if (p->error == YAML_READER_ERROR) {
        /* Bad encoding or a control character: libyaml gives the byte
           offset only, so find its line and column in the text. */
        size_t i, end = p->problem_offset < len ? p->problem_offset : len;
        int line = 1, col = 1;
        for (i = 0; i < end; i++) {
            if (text[i] == '\n') {
                line++;
                col = 1;
            } else {
                col++;
            }
        }
        return rv_fail(e, RV_EINPUT, "%s:%d:%d: YAML syntax error: %s (byte %zu)",
                       origin, line, col, p->problem ? p->problem : "unreadable text",
                       p->problem_offset);
    }
    return rv_fail(e, RV_EINPUT, "%s:%d:%d: YAML syntax error: %s%s%s",
                   origin, (int)m->line + 1, (int)m->column + 1,
                   p->problem ? p->problem : "malformed document",
                   p->context ? " " : "", p->context ? p->context : "");
}

/* Load one document of text (len bytes, which may hold NULs libyaml then
   rejects) into a tree rooted at a MAP. */
static int load_text(const char *text, size_t len, const char *origin,
                     int allow_any_root, rv_node **root, rv_tree *t, rv_err *e)
{
    yaml_parser_t parser;
    int rc;
    const char *org = add_origin(t, origin);
    yaml_document_t doc, extra;
    yaml_node_t *top;
    build_ctx c;
    if (!org)
        return rv_fail(e, RV_EIO, "out of memory");
    if (!yaml_parser_initialize(&parser))
        return rv_fail(e, RV_EIO, "out of memory");
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    if (!yaml_parser_load(&parser, &doc)) {
        rc = parser_error(&parser, text, len, origin, e);
        yaml_parser_delete(&parser);
        return rc;
    }
    top = yaml_document_get_root_node(&doc);
    if (!top) {
        yaml_document_delete(&doc);
        yaml_parser_delete(&parser);
        return rv_fail(e, RV_EINPUT, "%s:1:1: empty document (expected a "
                       "mapping of sections such as track:, vehicle:)", origin);
    }
    if (!yaml_parser_load(&parser, &extra)) {
        rc = parser_error(&parser, text, len, origin, e);
        yaml_document_delete(&doc);
        yaml_parser_delete(&parser);
        return rc;
    }
    yaml_parser_delete(&parser);
    if (yaml_document_get_root_node(&extra)) {
        int line = (int)yaml_document_get_root_node(&extra)->start_mark.line + 1;
        yaml_document_delete(&extra);
        yaml_document_delete(&doc);
        return rv_fail(e, RV_EINPUT, "%s:%d:1: a second YAML document; a case "
                       "file holds exactly one", origin, line);
    }
    yaml_document_delete(&extra);
    if (!allow_any_root && top->type != YAML_MAPPING_NODE) {
        int line = (int)top->start_mark.line + 1, col = (int)top->start_mark.column + 1;
        yaml_document_delete(&doc);
        return rv_fail(e, RV_EINPUT, "%s:%d:%d: the top level must be a "
                       "mapping (section: ...)", origin, line, col);
    }
    c.doc = &doc;
    c.origin = org;
    c.made = 0;
    c.aliased = 0;
    c.e = e;
    c.built = calloc((size_t)(doc.nodes.top - doc.nodes.start) + 1, 1);
    if (!c.built) {
        yaml_document_delete(&doc);
        return rv_fail(e, RV_EIO, "out of memory reading %s", origin);
    }
    *root = build(&c, top, 0);
    free(c.built);
    yaml_document_delete(&doc);
    return *root ? RV_OK : (e && e->code ? e->code : RV_EIO);
}

static int tree_new(rv_tree **out, rv_err *e)
{
    *out = calloc(1, sizeof **out);
    return *out ? RV_OK : rv_fail(e, RV_EIO, "out of memory");
}

int rv_tree_load_file(const char *path, rv_tree **out, rv_err *e)
{
    char *text = NULL;
    size_t len = 0, cap = 0;
    FILE *f;
    int rc;
    *out = NULL;
    f = fopen(path, "rb");
    if (!f)
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    /* The whole text first: a read error (a folder, say) is then an I/O
       error rather than libyaml's "input error" at 1:1, and messages about
       bad bytes can name their line. */
    for (;;) {
        size_t got;
        if (len + 1 >= cap) {
            size_t nc = cap ? 2 * cap : 65536;
            char *nt = realloc(text, nc);
            if (!nt) {
                free(text);
                fclose(f);
                return rv_fail(e, RV_EIO, "%s: out of memory", path);
            }
            text = nt;
            cap = nc;
        }
        got = fread(text + len, 1, cap - len - 1, f);
        len += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        rc = rv_fail(e, RV_EIO, "%s: cannot read: %s", path, strerror(errno));
        free(text);
        fclose(f);
        return rc;
    }
    fclose(f);
    text[len] = '\0';
    if ((rc = tree_new(out, e)) == RV_OK &&
        (rc = load_text(text, len, path, 0, &(*out)->root, *out, e)) != RV_OK)
        rv_tree_free(out);
    free(text);
    return rc;
}

#define RV_TREE_MAX_BASES 16

/* The files a chain of bases has read, to find one that leads back. */
typedef struct base_chain {
    const char *path[RV_TREE_MAX_BASES + 1];
    dev_t dev[RV_TREE_MAX_BASES + 1];
    ino_t ino[RV_TREE_MAX_BASES + 1];
    size_t n;
} base_chain;

/* Read path and, through its `base:`, the files below it; where names the
   base key that led here (NULL for the first file). */
static int load_based(const char *path, const char *where, base_chain *ch, rv_tree **out,
                      rv_err *e)
{
    const rv_node *b;
    rv_tree *base = NULL;
    char file[4096], at[512];
    const char *slash;
    struct stat st;
    size_t i;
    int rc;
    if (stat(path, &st) == 0) {
        for (i = 0; i < ch->n; i++)
            if (ch->dev[i] == st.st_dev && ch->ino[i] == st.st_ino) {
                char trail[1024];
                size_t used = 0, j;
                trail[0] = '\0';
                for (j = 0; j < ch->n && used < sizeof trail; j++)
                    used += (size_t)snprintf(trail + used, sizeof trail - used, "%s -> ",
                                             ch->path[j]);
                return rv_fail(e, RV_EINPUT, "%s: base: %s leads back to a file that "
                               "names it (%s%s): bases must not form a cycle", where, path,
                               trail, path);
            }
    } else {
        st.st_dev = 0;
        st.st_ino = 0;
    }
    if (ch->n >= RV_TREE_MAX_BASES)
        return rv_fail(e, RV_EINPUT, "%s: base: more than %d files in a chain of bases",
                       where, RV_TREE_MAX_BASES);
    if ((rc = rv_tree_load_file(path, out, e)) != RV_OK) {
        if (where)
            rv_err_prefix(e, "%s: base: ", where);
        return rc;
    }
    b = rv_tree_get(*out, "base");
    if (!b)
        return RV_OK;
    rv_node_where(b, at, sizeof at);
    if (b->kind != RV_NODE_SCALAR || b->is_null || !b->text[0]) {
        rv_tree_free(out);
        return rv_fail(e, RV_EINPUT, "%s: base: expected a file name (relative to %s)",
                       at, path);
    }
    /* Relative to the file that names it. */
    slash = strrchr(path, '/');
    if (b->text[0] == '/' || !slash)
        snprintf(file, sizeof file, "%s", b->text);
    else
        snprintf(file, sizeof file, "%.*s/%s", (int)(slash - path), path, b->text);
    ch->path[ch->n] = path;
    ch->dev[ch->n] = st.st_dev;
    ch->ino[ch->n] = st.st_ino;
    ch->n++;
    rc = load_based(file, at, ch, &base, e);
    ch->n--;
    if (rc != RV_OK) {
        rv_tree_free(out);
        return rc;
    }
    /* The file's own sections over its base's; the base key goes. */
    if ((rc = rv_tree_merge(base, (*out)->root, e)) == RV_OK &&
        (rc = rv_tree_adopt_origins(base, *out, e)) == RV_OK)
        rv_tree_remove(base, "base");
    rv_tree_free(out);
    if (rc != RV_OK)
        rv_tree_free(&base);
    *out = base;
    return rc;
}

int rv_tree_load_based(const char *path, rv_tree **out, rv_err *e)
{
    base_chain ch;
    ch.n = 0;
    *out = NULL;
    return load_based(path, NULL, &ch, out, e);
}

/* Parse a YAML text into a node of any kind (override values, defaults). */
static int parse_value(rv_tree *t, const char *text, const char *origin,
                       rv_node **out, rv_err *e)
{
    return load_text(text, strlen(text), origin, 1, out, t, e);
}

int rv_tree_load_string(const char *text, const char *origin, rv_tree **out,
                        rv_err *e)
{
    int rc;
    if ((rc = tree_new(out, e)) != RV_OK)
        return rc;
    rc = load_text(text, strlen(text), origin, 0, &(*out)->root, *out, e);
    if (rc != RV_OK)
        rv_tree_free(out);
    return rc;
}

long rv_node_find(const rv_node *map, const char *key)
{
    size_t i;
    if (!map || map->kind != RV_NODE_MAP)
        return -1;
    for (i = 0; i < map->n; i++)
        if (strcmp(map->keys[i], key) == 0)
            return (long)i;
    return -1;
}

/* Parse a path component as a sequence index; -1 if it is not one. */
static long as_index(const char *comp)
{
    char *end;
    long v;
    if (comp[0] < '0' || comp[0] > '9')
        return -1;
    v = strtol(comp, &end, 10);
    return *end == '\0' ? v : -1;
}

const rv_node *rv_tree_get(const rv_tree *t, const char *path)
{
    const rv_node *n = t ? t->root : NULL;
    char comp[256];
    const char *p = path;
    while (n && *p) {
        size_t len = strcspn(p, ".");
        if (len >= sizeof comp)
            return NULL;
        memcpy(comp, p, len);
        comp[len] = '\0';
        p += len + (p[len] == '.');
        if (n->kind == RV_NODE_MAP) {
            long i = rv_node_find(n, comp);
            n = i >= 0 ? n->items[i] : NULL;
        } else if (n->kind == RV_NODE_SEQ) {
            long i = as_index(comp);
            n = (i >= 0 && (size_t)i < n->n) ? n->items[i] : NULL;
        } else {
            return NULL;
        }
    }
    return n;
}

/*
 * One step of an override: entry i of n (i < 0: a new entry named key)
 * receives value when this is the last path component, or is descended into
 * (a new entry becomes an empty mapping).  value is not consumed on failure.
 */
static int set_step(rv_node *n, long i, const char *key, int last,
                    rv_node *value, rv_node **next, rv_err *e)
{
    if (i < 0) {
        rv_node *child = last ? value : node_new(RV_NODE_MAP, value->origin, 0, 0);
        if (!child || node_append(n, key, 0, 0, child) != 0) {
            if (child != value)
                node_free(child);
            return rv_fail(e, RV_EIO, "out of memory");
        }
        *next = child;
    } else if (last) {
        node_free(n->items[i]);
        n->items[i] = value;
        *next = value;
    } else {
        *next = n->items[i];
    }
    return RV_OK;
}

/* The next path component as an index ("3.nu=..." gives 3), or -1. */
static long index_prefix(const char *p)
{
    long v = 0;
    if (*p < '0' || *p > '9')
        return -1;
    while (*p >= '0' && *p <= '9' && v < 1000000000)
        v = 10 * v + (*p++ - '0');
    return (*p == '.' || *p == '=') ? v : -1;
}

/*
 * The item of a list whose `name` is comp: its index, or -1 with the
 * message (no such name, or two items with it).  Lists of mappings with a
 * name field (ground.layers) are addressed so as well as by index.
 */
static long named_item(const rv_node *seq, const char *comp, const char *origin,
                       rv_err *e)
{
    size_t i, used = 0;
    long found = -1;
    char names[512];
    names[0] = '\0';
    for (i = 0; i < seq->n; i++) {
        long at = rv_node_find(seq->items[i], "name");
        const rv_node *nm = at >= 0 ? seq->items[i]->items[at] : NULL;
        if (!nm || nm->kind != RV_NODE_SCALAR)
            continue;
        if (used < sizeof names)
            used += (size_t)snprintf(names + used, sizeof names - used, "%s%s",
                                     used ? ", " : "", nm->text);
        if (strcmp(nm->text, comp) == 0) {
            if (found >= 0) {
                rv_fail(e, RV_EINPUT, "%s: items %ld and %zu of the list are both named "
                        "\"%s\": address one by its index", origin, found, i, comp);
                return -1;
            }
            found = (long)i;
        }
    }
    if (found < 0) {
        if (names[0])
            rv_fail(e, RV_EINPUT, "%s: no item of the list is named \"%s\" (names: %s; "
                    "or an index, 0 to %zu)", origin, comp, names,
                    seq->n ? seq->n - 1 : 0);
        else
            rv_fail(e, RV_EINPUT, "%s: \"%s\" is not an index of this list (0 to %zu)",
                    origin, comp, seq->n);
    }
    return found;
}

int rv_tree_set(rv_tree *t, const char *assignment, rv_err *e)
{
    return rv_tree_set_origin(t, assignment, NULL, e);
}

int rv_tree_set_origin(rv_tree *t, const char *assignment, const char *from,
                       rv_err *e)
{
    const char *eq = strchr(assignment, '=');
    char origin[300], comp[256];
    const char *p;
    rv_node *n, *value = NULL;
    int rc;
    if (!eq || eq == assignment)
        return rv_fail(e, RV_EUSAGE, "--set %s: expected PATH=VALUE, e.g. "
                       "--set track.support.k=\"100 MN/m\"", assignment);
    if (from)
        snprintf(origin, sizeof origin, "%s", from);
    else
        snprintf(origin, sizeof origin, "--set %.*s", (int)(eq - assignment),
                 assignment);
    if (eq[1] == '\0')
        return rv_fail(e, RV_EUSAGE, "--set %s empty value: give one, e.g. "
                       "--set %.*s=VALUE", assignment, (int)(eq - assignment),
                       assignment);
    if ((rc = parse_value(t, eq + 1, origin, &value, e)) != RV_OK)
        return rc;
    n = t->root;
    p = assignment;
    while (p < eq) {
        size_t len = strcspn(p, ".=");
        int last;
        long i;
        if (len == 0 || len >= sizeof comp) {
            node_free(value);
            return rv_fail(e, RV_EUSAGE, "%s: malformed path", origin);
        }
        memcpy(comp, p, len);
        comp[len] = '\0';
        p += len;
        last = (p == eq);
        if (!last)
            p++;
        if (n->kind == RV_NODE_MAP) {
            i = rv_node_find(n, comp);
            if (i < 0 && !last && index_prefix(p) >= 0) {
                /* "a.b.0.c" where a.b is not written: its default list is
                   not in the tree to index into. */
                node_free(value);
                return rv_fail(e, RV_EINPUT, "%s: \"%s\" is not in the case "
                               "file, so it has no item %ld to change: write "
                               "the whole list (--set '%.*s=[...]') or add it "
                               "to the file", origin, comp, index_prefix(p),
                               (int)(p - 1 - assignment), assignment);
            }
        } else if (n->kind == RV_NODE_SEQ) {
            i = as_index(comp);
            if (i < 0 && comp[0] != '-' && (comp[0] < '0' || comp[0] > '9') &&
                (i = named_item(n, comp, origin, e)) < 0) {
                node_free(value);
                return RV_EINPUT;
            }
            if (i < 0 || (size_t)i > n->n) {
                node_free(value);
                if (n->n == 0)
                    return rv_fail(e, RV_EINPUT, "%s: \"%s\" is not an index of this "
                                   "list, which is empty%s (0 adds its first item)", origin,
                                   comp, n->origin && strncmp(n->origin, "default of ", 11) == 0
                                             ? " by default" : "");
                return rv_fail(e, RV_EINPUT, "%s: \"%s\" is not an index of this list "
                               "(0 to %zu, or %zu to add an item)", origin, comp, n->n - 1,
                               n->n);
            }
            if ((size_t)i == n->n)
                i = -1; /* one past the end appends */
        } else {
            node_free(value);
            return rv_fail(e, RV_EINPUT, "%s: cannot descend into \"%s\", "
                           "which is a single value, not a section", origin,
                           comp);
        }
        if ((rc = set_step(n, i, n->kind == RV_NODE_MAP ? comp : NULL, last,
                           value, &n, e)) != RV_OK) {
            node_free(value);
            return rc;
        }
        if (last)
            return RV_OK;
    }
    node_free(value);
    return rv_fail(e, RV_EUSAGE, "%s: malformed path", origin);
}

const char *rv_node_where(const rv_node *node, char *buf, size_t n)
{
    if (!node)
        snprintf(buf, n, "(default)");
    else if (node->line > 0)
        snprintf(buf, n, "%s:%d:%d", node->origin, node->line, node->col);
    else
        snprintf(buf, n, "%s", node->origin);
    return buf;
}

static rv_node *node_copy(const rv_node *n)
{
    rv_node *c = node_new(n->kind, n->origin, n->line, n->col);
    size_t i;
    if (!c)
        return NULL;
    c->is_null = n->is_null;
    if (n->text && !(c->text = strdup(n->text))) {
        node_free(c);
        return NULL;
    }
    for (i = 0; i < n->n; i++) {
        rv_node *child = node_copy(n->items[i]);
        if (!child || node_append(c, n->kind == RV_NODE_MAP ? n->keys[i] : NULL,
                                  n->kind == RV_NODE_MAP ? n->key_line[i] : 0,
                                  n->kind == RV_NODE_MAP ? n->key_col[i] : 0,
                                  child) != 0) {
            node_free(child);
            node_free(c);
            return NULL;
        }
    }
    return c;
}

static int merge_into(rv_node *dst, const rv_node *src, rv_err *e)
{
    size_t i;
    for (i = 0; i < src->n; i++) {
        long at = rv_node_find(dst, src->keys[i]);
        const rv_node *v = src->items[i];
        if (at >= 0 && dst->items[at]->kind == RV_NODE_MAP && v->kind == RV_NODE_MAP) {
            int rc = merge_into(dst->items[at], v, e);
            if (rc)
                return rc;
            continue;
        }
        {
            rv_node *c = node_copy(v);
            if (!c)
                return rv_fail(e, RV_EIO, "out of memory");
            if (at >= 0) {
                node_free(dst->items[at]);
                dst->items[at] = c;
            } else if (node_append(dst, src->keys[i], src->key_line[i],
                                   src->key_col[i], c) != 0) {
                node_free(c);
                return rv_fail(e, RV_EIO, "out of memory");
            }
        }
    }
    return RV_OK;
}

int rv_tree_merge(rv_tree *dst, const rv_node *src, rv_err *e)
{
    if (!src || src->kind != RV_NODE_MAP || dst->root->kind != RV_NODE_MAP)
        return rv_fail(e, RV_EINPUT, "internal: merging a non-mapping");
    return merge_into(dst->root, src, e);
}

/* Point nodes at dst's own copies of the origins they name. */
static void repoint(rv_node *n, const char *old, const char *new_origin)
{
    size_t i;
    if (n->origin == old)
        n->origin = new_origin;
    for (i = 0; i < n->n; i++)
        repoint(n->items[i], old, new_origin);
}

int rv_tree_adopt_origins(rv_tree *dst, const rv_tree *src, rv_err *e)
{
    size_t i;
    for (i = 0; i < src->n_origins; i++) {
        const char *mine = add_origin(dst, src->origins[i]);
        if (!mine)
            return rv_fail(e, RV_EIO, "out of memory");
        repoint(dst->root, src->origins[i], mine);
    }
    return RV_OK;
}

void rv_tree_remove(rv_tree *t, const char *key)
{
    long at = rv_node_find(t->root, key);
    size_t i;
    if (at < 0)
        return;
    node_free(t->root->items[at]);
    free(t->root->keys[at]);
    for (i = (size_t)at; i + 1 < t->root->n; i++) {
        t->root->items[i] = t->root->items[i + 1];
        t->root->keys[i] = t->root->keys[i + 1];
        t->root->key_line[i] = t->root->key_line[i + 1];
        t->root->key_col[i] = t->root->key_col[i + 1];
    }
    t->root->n--;
}

/*
 * Where YAML text goes: a FILE (no limit), or a buffer of size bytes that
 * keeps what fits and counts the rest, so a value that does not fit is
 * reported, never read or written past the buffer.
 */
typedef struct sink {
    FILE *f;
    char *buf;
    size_t size, used;
} sink;

static void sink_putc(sink *k, char c)
{
    if (k->f)
        putc(c, k->f);
    else if (k->used + 1 < k->size)
        k->buf[k->used] = c;
    k->used++;
}

static void sink_puts(sink *k, const char *s)
{
    while (*s)
        sink_putc(k, *s++);
}

/* A double-quoted YAML scalar with the escapes it needs. */
static void quote(const char *s, sink *k)
{
    char hex[8];
    sink_putc(k, '"');
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            sink_putc(k, '\\');
            sink_putc(k, (char)c);
        } else if (c == 0xC2 && (unsigned char)s[1] >= 0x80 && (unsigned char)s[1] <= 0x9F) {
            /* C1 controls (and NEL, which YAML folds) as \u escapes */
            snprintf(hex, sizeof hex, "\\u%04x", (unsigned char)s[1]);
            sink_puts(k, hex);
            s++;
        } else if (c == 0xE2 && (unsigned char)s[1] == 0x80 &&
                   ((unsigned char)s[2] == 0xA8 || (unsigned char)s[2] == 0xA9)) {
            /* line and paragraph separators, which YAML treats as breaks */
            snprintf(hex, sizeof hex, "\\u%04x", 0x2000 + ((unsigned char)s[2] - 0x80));
            sink_puts(k, hex);
            s += 2;
        } else if (c < 0x20 || c == 0x7F) {
            snprintf(hex, sizeof hex, "\\x%02x", c);
            sink_puts(k, hex);
        } else {
            sink_putc(k, (char)c);
        }
    }
    sink_putc(k, '"');
}

static void flow(const rv_node *n, sink *k)
{
    size_t i;
    if (n->kind == RV_NODE_SCALAR) {
        if (n->is_null)
            sink_puts(k, "null");
        else
            quote(n->text, k);
        return;
    }
    sink_putc(k, n->kind == RV_NODE_MAP ? '{' : '[');
    for (i = 0; i < n->n; i++) {
        if (i)
            sink_puts(k, ", ");
        if (n->kind == RV_NODE_MAP) {
            quote(n->keys[i], k);
            sink_puts(k, ": ");
        }
        flow(n->items[i], k);
    }
    sink_putc(k, n->kind == RV_NODE_MAP ? '}' : ']');
}

int rv_node_flow(const rv_node *n, char *buf, size_t size)
{
    sink k = {NULL, buf, size, 0};
    flow(n, &k);
    if (size)
        buf[k.used < size ? k.used : size - 1] = '\0';
    return k.used < size ? 0 : -1;
}

static void write_node(const rv_node *n, sink *k, int indent)
{
    size_t i;
    int j;
    for (i = 0; i < n->n; i++) {
        const rv_node *v = n->items[i];
        for (j = 0; j < indent; j++)
            sink_putc(k, ' ');
        quote(n->keys[i], k);
        sink_putc(k, ':');
        if (v->kind == RV_NODE_MAP && v->n > 0) {
            sink_putc(k, '\n');
            write_node(v, k, indent + 2);
        } else {
            sink_putc(k, ' ');
            flow(v, k);
            sink_putc(k, '\n');
        }
    }
}

int rv_tree_write(const rv_tree *t, FILE *f)
{
    sink k = {f, NULL, 0, 0};
    write_node(t->root, &k, 0);
    return ferror(f) ? RV_EIO : RV_OK;
}
