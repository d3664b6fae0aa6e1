/*
 * rv_tree — a YAML document as a tree of nodes that remember where they
 * were written (file, line, column), so every later error can name its place.
 *
 * The tree is read with libyaml's document API, then edited by overrides
 * (`--set PATH=VALUE`, VALUE parsed as YAML) before the stage reads it.
 */
#ifndef RV_TREE_H
#define RV_TREE_H

#include <stddef.h>
#include <stdio.h>

#include "rv_err.h"

typedef enum { RV_NODE_SCALAR, RV_NODE_MAP, RV_NODE_SEQ } rv_node_kind;

typedef struct rv_node rv_node;

struct rv_node {
    rv_node_kind kind;
    const char *origin;   /* file name or "--set PATH" (owned by the tree) */
    int line, col;        /* 1-based; 0 when unknown */
    char *text;           /* scalar text (SCALAR) */
    int is_null;          /* plain empty scalar or ~ / null */
    size_t n;             /* entries (MAP) or items (SEQ) */
    char **keys;          /* MAP keys */
    int *key_line, *key_col;
    rv_node **items;      /* MAP values or SEQ items */
};

typedef struct rv_tree {
    rv_node *root;        /* a MAP */
    char **origins;       /* strings nodes point to */
    size_t n_origins;
} rv_tree;

/*
 * Read a YAML file into a new tree.
 *   path (in)   file name (also the origin used in messages)
 *   out  (out)  the tree, caller frees with rv_tree_free
 * Errors: RV_EIO if unreadable (a folder too), RV_EINPUT for syntax errors
 * and bytes that are not UTF-8 text (each at its line and column), an empty
 * file, more than one document, a top level that is not a mapping, or
 * aliases that expand to more than 10000 nodes.
 */
int rv_tree_load_file(const char *path, rv_tree **out, rv_err *e);

/*
 * rv_tree_load_file, then follow `base: FILE` (relative to the file that
 * names it): the file's sections are merged over its base's (mappings key
 * by key, anything else replaced), a base's own base is followed the same
 * way, and the base key is removed.  A chain that leads back to a file it
 * has read is RV_EINPUT naming the chain; so is one of more than 16 files.
 */
int rv_tree_load_based(const char *path, rv_tree **out, rv_err *e);

/* Parse YAML text (one document) into a tree; origin names it in messages. */
int rv_tree_load_string(const char *text, const char *origin, rv_tree **out,
                        rv_err *e);

/*
 * Apply an override "PATH=VALUE": VALUE is parsed as YAML; PATH is dotted,
 * numeric components index sequences (an index equal to the length appends).
 * A component that is not a number picks the item of a list whose `name`
 * is that word (--set ground.layers.soil.E=30 MPa).  Missing mappings
 * along the path are created.
 */
int rv_tree_set(rv_tree *t, const char *assignment, rv_err *e);

/* rv_tree_set with the value's nodes placed at origin (a default's name)
   rather than at "--set PATH"; NULL: "--set PATH". */
int rv_tree_set_origin(rv_tree *t, const char *assignment, const char *origin,
                       rv_err *e);

/* Find the node at a dotted path, or NULL. */
const rv_node *rv_tree_get(const rv_tree *t, const char *path);

/* Find a key in a mapping node; returns its index or -1. */
long rv_node_find(const rv_node *map, const char *key);

/* "origin:line:col" of a node, or the origin alone when no line is known. */
const char *rv_node_where(const rv_node *node, char *buf, size_t n);

/*
 * Merge src's entries into dst (both mappings): mappings merge key by key,
 * anything else in src replaces dst's value.  Nodes are copied (their places
 * are kept, pointing at origins owned by src's tree, which must outlive dst
 * or be added with rv_tree_adopt_origins).
 */
int rv_tree_merge(rv_tree *dst, const rv_node *src, rv_err *e);

/* Make dst own copies of src's origin strings (after a merge). */
int rv_tree_adopt_origins(rv_tree *dst, const rv_tree *src, rv_err *e);

/* Remove a top-level key if present. */
void rv_tree_remove(rv_tree *t, const char *key);

/*
 * Write the tree as YAML that reads back to the same values: block
 * mappings, flow sequences, every scalar double-quoted (railvib's readers
 * take quoted numbers and words alike).
 */
int rv_tree_write(const rv_tree *t, FILE *f);

/* A node as one line of flow YAML (for --set values), into buf. */
int rv_node_flow(const rv_node *n, char *buf, size_t size);

void rv_tree_free(rv_tree **t);

#endif
