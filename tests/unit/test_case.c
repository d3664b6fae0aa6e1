/* Case files: YAML tree, overrides, schema reading, messages with places. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "t2_case.h"

static int load(const char *yaml, const char **sets, int nsets, t2_case *c,
                rv_err *e)
{
    rv_tree *t = NULL;
    int rc, i;
    rv_err_clear(e);
    memset(c, 0, sizeof *c);
    rc = rv_tree_load_string(yaml, "test.yaml", &t, e);
    for (i = 0; rc == RV_OK && i < nsets; i++)
        rc = rv_tree_set(t, sets[i], e);
    if (rc == RV_OK)
        rc = t2_case_load(t, c, e);
    rv_tree_free(&t);
    return rc;
}

int main(void)
{
    t2_case c;
    rv_err e;
    int rc;

    rc = load("name: x\n", NULL, 0, &c, &e);
    CHECK("case: defaults", rc == RV_OK && c.sleepers == 101 &&
          c.spacing == 0.6 && c.support_k == 5e7 && c.n_voids == 1 &&
          c.voids[0].index == 50 && c.voids[0].gap == 1.5e-3 &&
          fabs(c.speed - 100 / 3.6) < 1e-12, "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  support:\n    k: 200 MN/m\n", NULL, 0, &c, &e);
    CHECK("case: value with unit", rc == RV_OK && c.support_k == 2e8, "%s", e.msg);
    t2_case_free(&c);

    {
        const char *sets[] = {"track.support.k=75 MN/m", "vehicle.model=moving_loads",
                              "vehicle.axles=[0, 2.5 m]", "track.unsupported.count=0"};
        rc = load("name: x\n", sets, 4, &c, &e);
        CHECK("case: --set creates and overrides", rc == RV_OK &&
              c.support_k == 7.5e7 && c.vehicle_model == T2_VEHICLE_MOVING_LOADS &&
              c.axles.n == 2 && c.axles.v[1] == 2.5 && c.n_voids == 0,
              "rc=%d %s", rc, e.msg);
        t2_case_free(&c);
    }
    {
        const char *sets[] = {"vehicle.axles.1=3 m"};
        rc = load("vehicle:\n  model: moving_loads\n  axles: [0, 2.5 m]\n", sets, 1,
                  &c, &e);
        CHECK("case: --set into a list element", rc == RV_OK && c.axles.v[1] == 3.0,
              "rc=%d %s", rc, e.msg);
        t2_case_free(&c);
    }

    rc = load("track:\n  suport:\n    k: 50 MN/m\n", NULL, 0, &c, &e);
    CHECK("case: misspelt key suggests", rc == RV_EINPUT &&
          strstr(e.msg, "test.yaml:2:3") && strstr(e.msg, "did you mean \"track.support\""),
          "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  support:\n    k: 50 MN\n", NULL, 0, &c, &e);
    CHECK("case: wrong dimension names key and place", rc == RV_EINPUT &&
          strstr(e.msg, "test.yaml:3:8") && strstr(e.msg, "track.support.k") &&
          strstr(e.msg, "force"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  sleeper: {mass: -150 kg}\n", NULL, 0, &c, &e);
    CHECK("case: negative mass rejected", rc == RV_EINPUT &&
          strstr(e.msg, "track.sleeper.mass") && strstr(e.msg, "> 0"),
          "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  unsupported: {gap: -1 mm}\n", NULL, 0, &c, &e);
    CHECK("case: negative gap rejected", rc == RV_EINPUT &&
          strstr(e.msg, "track.unsupported.gap"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  unsupported:\n    sleepers: [{index: 500, gap: 1 mm}]\n",
              NULL, 0, &c, &e);
    CHECK("case: sleeper index out of range", rc == RV_EINPUT &&
          strstr(e.msg, "test.yaml:3:24") && strstr(e.msg, "outside the track"),
          "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  unsupported:\n    sleepers: [{index: 40, gap: 1 mm}, "
              "{index: 44, gap: 2 mm}]\n", NULL, 0, &c, &e);
    CHECK("case: explicit void list", rc == RV_OK && c.n_voids == 2 &&
          c.voids[1].index == 44 && c.voids[1].gap == 2e-3 && c.observed == 40,
          "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  sleepers: 2.5\n", NULL, 0, &c, &e);
    CHECK("case: whole number required", rc == RV_EINPUT &&
          strstr(e.msg, "whole number"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("vehicle:\n  model: eight_dof\n", NULL, 0, &c, &e);
    CHECK("case: enum choices listed", rc == RV_EINPUT &&
          strstr(e.msg, "ten_dof|moving_loads"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track: [1, 2\n", NULL, 0, &c, &e);
    CHECK("case: YAML syntax error has a place", rc == RV_EINPUT &&
          strstr(e.msg, "test.yaml:") && strstr(e.msg, "syntax"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("track:\n  spacing: 0.6\n  spacing: 0.7\n", NULL, 0, &c, &e);
    CHECK("case: duplicate key rejected", rc == RV_EINPUT &&
          strstr(e.msg, "duplicate") && strstr(e.msg, ":3:3"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("tarck: {}\n", NULL, 0, &c, &e);
    CHECK("case: misspelt section suggests", rc == RV_EINPUT &&
          strstr(e.msg, "did you mean \"track\""), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("ground: {anything: 1}\nsweep: {x: [1]}\n", NULL, 0, &c, &e);
    CHECK("case: other stages' sections pass through", rc == RV_OK, "%s", e.msg);
    t2_case_free(&c);

    {
        const char *sets[] = {"track.support.k.deeper=1"};
        rc = load("name: x\n", sets, 1, &c, &e);
        CHECK("case: --set into a value is refused", rc != RV_OK, "rc=%d", rc);
        t2_case_free(&c);
    }
    {
        const char *sets[] = {"track.suport.k=1"};
        rc = load("name: x\n", sets, 1, &c, &e);
        CHECK("case: misspelt --set path suggests", rc == RV_EINPUT &&
              strstr(e.msg, "--set track.suport.k") && strstr(e.msg, "did you mean"),
              "rc=%d %s", rc, e.msg);
        t2_case_free(&c);
    }

    rc = load("track: {support.k: 1}\n", NULL, 0, &c, &e);
    CHECK("case: dotted key refused", rc == RV_EINPUT && strstr(e.msg, "test.yaml:1:9"),
          "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("vehicle: 3\n", NULL, 0, &c, &e);
    CHECK("case: scalar where a section belongs", rc == RV_EINPUT &&
          strstr(e.msg, "vehicle is a section"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    rc = load("solver: {newmark: {beta: 0.1}}\n", NULL, 0, &c, &e);
    CHECK("case: conditionally stable Newmark refused", rc == RV_EINPUT &&
          strstr(e.msg, "solver.newmark.beta"), "rc=%d %s", rc, e.msg);
    t2_case_free(&c);

    {
        /* The writer's output reads back to the same text, including what
           YAML would fold or refuse raw: DEL, C1 controls, NEL, U+2028,
           quotes, backslashes, '#', ':' and leading spaces. */
        const char *yaml = "a: \"x\\x7fy\\u0080z\\u0085w\\u2028v \\\" \\\\ # : \"\n"
                           "b: {c: [\"  lead\", 1.5 mm]}\n";
        rv_tree *t1 = NULL, *t2 = NULL;
        char *text = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&text, &len);
        int ok = rv_tree_load_string(yaml, "rt", &t1, &e) == RV_OK &&
                 rv_tree_write(t1, f) == RV_OK;
        fclose(f);
        ok = ok && rv_tree_load_string(text, "rt2", &t2, &e) == RV_OK &&
             strcmp(rv_tree_get(t1, "a")->text, rv_tree_get(t2, "a")->text) == 0 &&
             strcmp(rv_tree_get(t2, "b.c.0")->text, "  lead") == 0 &&
             strcmp(rv_tree_get(t2, "b.c.1")->text, "1.5 mm") == 0;
        CHECK("tree: the YAML writer's output reads back to the same values", ok,
              "%s / %s", e.msg, text ? text : "");
        free(text);
        rv_tree_free(&t1);
        rv_tree_free(&t2);
    }
    CHECK("case: edit distance", rv_edit_distance("suport", "support") == 1 &&
          rv_edit_distance("", "abc") == 3, "wrong");
    return check_exit();
}
