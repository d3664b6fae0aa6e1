/*
 * rv_case — schema-driven reading of case files (SPEC §3).
 *
 * Each stage describes its keys once, in a table of rv_key: path, type,
 * dimension, range, default (as YAML text), meaning and source.  The table
 * drives everything: reading values into the stage's struct (SI units),
 * rejecting unknown keys with a suggestion, checking ranges, and printing the
 * key reference in docs/.
 */
#ifndef RV_CASE_H
#define RV_CASE_H

#include <stddef.h>
#include <stdio.h>

#include "rv_err.h"
#include "rv_tree.h"
#include "rv_units.h"

typedef enum {
    RV_KEY_NUMBER,      /* double, SI; "number unit" strings converted */
    RV_KEY_INT,         /* long, whole number, no unit */
    RV_KEY_ENUM,        /* int index into choices "a|b|c" */
    RV_KEY_STRING,      /* char[RV_CASE_STRING] */
    RV_KEY_NUMBER_LIST, /* rv_list of doubles */
    RV_KEY_ROWS         /* rv_rows: a list of mappings, fields follow */
} rv_key_kind;

/* Flags of rv_key. */
#define RV_KEY_MIN_EXCL 1u  /* value must be > min (else >= min) */
#define RV_KEY_MAX_EXCL 2u  /* value must be < max (else <= max) */
#define RV_KEY_AUTO 4u      /* the string "auto" is allowed: stored as NaN
                               (numbers), -1 (ints) or an empty list */
#define RV_KEY_REQUIRED 8u  /* row field without default (def NULL) */

#define RV_CASE_STRING 128

typedef struct rv_list {
    size_t n;
    double *v;  /* owned; freed by rv_case_free_values */
} rv_list;

typedef struct rv_rows {
    size_t n;
    void *rows; /* n rows of the key's row_size bytes, owned */
} rv_rows;

typedef struct rv_key {
    const char *path;      /* dotted; "*" stands for any list index */
    rv_key_kind kind;
    size_t offset;         /* into the stage struct (or the row struct) */
    rv_dim dim;            /* NUMBER, NUMBER_LIST */
    double min, max;       /* inclusive unless flagged */
    unsigned flags;
    const char *choices;   /* ENUM: "ten_dof|moving_loads" */
    size_t row_size;       /* ROWS: bytes per row */
    const char *def;       /* default as YAML text; NULL = required */
    const char *unit;      /* unit shown in docs ("MN/m") */
    const char *doc;       /* meaning */
    const char *source;    /* where the default comes from */
    const char *auto_word; /* with RV_KEY_AUTO: the word meaning "derive
                              it" (NULL: "auto") */
} rv_key;

/* Key-table entries for a stage struct `st` (offsetof its `field`), so
   each table writes a key in one line of its own words:
   RV_KEY_NUM(t2_case, "track.spacing", spacing, RV_D_LENGTH, 0, 10, flags,
   "0.6 m", "m", doc, source). */
#define RV_KEY_NUM(...) RV_KEY_NUM_(__VA_ARGS__)
/* A dimension (RV_D_*) expands to three numbers in braces: through the
   indirection its commas make three arguments, d0 to d2, put back as they
   were. */
#define RV_KEY_NUM_(st, path, field, d0, d1, d2, lo, hi, fl, def, unit, doc, src)            \
    {path, RV_KEY_NUMBER, offsetof(st, field), d0, d1, d2, lo, hi, fl, NULL, 0, def, unit, doc,  \
     src, NULL}
#define RV_KEY_INTEGER(st, path, field, lo, hi, fl, def, doc, src)                \
    {path, RV_KEY_INT, offsetof(st, field), {0, 0, 0}, lo, hi, fl, NULL, 0, def, NULL, doc,    \
     src, NULL}
#define RV_KEY_CHOICE(st, path, field, choices, def, doc, src)                    \
    {path, RV_KEY_ENUM, offsetof(st, field), {0, 0, 0}, 0, 0, 0, choices, 0, def, NULL, doc,   \
     src, NULL}

typedef struct rv_schema {
    const rv_key *keys;
    size_t n_keys;
    const char *const *foreign;  /* top-level sections owned by other
                                    stages: not checked here */
    size_t n_foreign;
} rv_schema;

/*
 * Read every key of the schema from the tree into out (a zeroed struct the
 * table's offsets refer to); absent keys take their defaults.  Then reject
 * any key in the tree the schema does not know (outside foreign sections),
 * with a "did you mean" suggestion.
 */
int rv_case_read(const rv_schema *s, const rv_tree *t, void *out, rv_err *e);

/*
 * Check a tree against a schema without keeping the values: rv_case_read
 * into scratch space (so a program can check another stage's sections with
 * that stage's own messages).
 */
int rv_case_check(const rv_schema *s, const rv_tree *t, rv_err *e);

/* The key of a concrete path ("*" matches an index or an item's name), or
   NULL. */
const rv_key *rv_case_find_key(const rv_schema *s, const char *path);

/* Free the lists and rows rv_case_read allocated in out. Idempotent. */
void rv_case_free_values(const rv_schema *s, void *out);

/*
 * Fail with "where: path: message" where `where` is the place the key was
 * written; for a key left at its default, "where: path (default): message"
 * with the place of the nearest section written around it (or the file).
 * Returns RV_EINPUT.
 */
int rv_case_fail_at(const rv_tree *t, const char *path, rv_err *e,
                    const char *fmt, ...) __attribute__((format(printf, 4, 5)));

/*
 * Of two keys in conflict, the one to report: a if the case writes it (or
 * neither is written), else b, so the message points at what the user
 * wrote rather than at a default.
 */
const char *rv_case_written(const rv_tree *t, const char *a, const char *b);

/* Write the key reference as a Markdown table. */
int rv_case_write_docs(const rv_schema *s, FILE *f);

/* Whether key path pattern (a "*" for any list item) matches path, whose
   list items are written by index, by name (ground.layers.soil.E) or as
   "*" themselves. */
int rv_case_path_matches(const char *pattern, const char *path);

/* Levenshtein distance (for suggestions); exported for tests. */
size_t rv_edit_distance(const char *a, const char *b);

#endif
