/* Helpers for the track2d tests: a case from YAML text plus overrides. */
#ifndef T2_TESTUTIL_H
#define T2_TESTUTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "t2_case.h"
#include "t2_run.h"

/* Load a case: YAML text and up to 16 overrides; exits on failure. */
static inline void tu_case(t2_case *c, const char *yaml, const char *const *sets,
                           int nsets)
{
    rv_tree *t = NULL;
    rv_err e;
    int rc, i;
    rv_err_clear(&e);
    rc = rv_tree_load_string(yaml, "test", &t, &e);
    for (i = 0; rc == RV_OK && i < nsets; i++)
        rc = rv_tree_set(t, sets[i], &e);
    if (rc == RV_OK)
        rc = t2_case_load(t, c, &e);
    rv_tree_free(&t);
    if (rc != RV_OK) {
        printf("FAIL test setup: %s\n", e.msg);
        exit(1);
    }
}

static inline void tu_model(t2_model *m, const t2_case *c)
{
    rv_err e;
    rv_err_clear(&e);
    if (t2_model_build(c, NULL, m, &e) != RV_OK) {
        printf("FAIL test setup: %s\n", e.msg);
        exit(1);
    }
}

#endif
