#include "rv_schemas.h"

#include "rv_ground.h"
#include "t2_case.h"

size_t rv_schemas(const rv_schema **out, size_t max)
{
    const rv_schema *all[] = {t2_case_schema(), rv_ground_schema()};
    size_t i, n = sizeof all / sizeof all[0];
    for (i = 0; i < n && i < max; i++)
        out[i] = all[i];
    return i;
}

int rv_schemas_check(const rv_tree *t, rv_err *e)
{
    const rv_schema *s[RV_SCHEMAS_MAX];
    size_t i, n = rv_schemas(s, RV_SCHEMAS_MAX);
    int rc = RV_OK;
    for (i = 0; i < n && rc == RV_OK; i++)
        rc = rv_case_check(s[i], t, e);
    return rc;
}

const rv_key *rv_schemas_find(const char *path)
{
    const rv_schema *s[RV_SCHEMAS_MAX];
    size_t i, n = rv_schemas(s, RV_SCHEMAS_MAX);
    const rv_key *k = NULL;
    for (i = 0; i < n && !k; i++)
        k = rv_case_find_key(s[i], path);
    return k;
}
