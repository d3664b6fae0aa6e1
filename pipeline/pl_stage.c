#include "pl_stage.h"

#include <stdlib.h>
#include <string.h>

#include "pl_ground.h"
#include "rv_ground.h"
#include "t2_case.h"
#include "tf_case.h"

/*
 * The rough cost of a track2d run: the sweep of Zakeri et al.'s
 * (cases/seed-sweep.yaml, docs/performance.md), 35 s for 72 runs with -j 2
 * on an idle machine — about 1 s of one core a run, track2d and the ground
 * stage with response reuse — and 0.57 MB of outputs a run (measured: 41 MB
 * in runs/ for 72 runs).  A case with a longer passage or a finer mesh
 * costs more, so it is said to be rough.
 */
#define PL_ZAKERI_CPU_S 1.0
#define PL_ZAKERI_BYTES 0.57e6
#define PL_ZAKERI_COST "as the sweep of Zakeri et al. takes; a longer passage or finer mesh " \
                       "costs more"

static const pl_stage stages[] = {
    /* A case with a trackfreq section: the track in the frequency domain
       and the sleeper's sound power (Nielsen, "Acoustic optimization of
       railway sleepers"), read by the pipeline itself (pl_sound.h); no
       ground stage, whatever ground.model says.  First: a section
       outranks ground.model. */
    {-1, "trackfreq", "trackfreq", {"sound-power.tsv", "-o"}, "-q", NULL, NULL,
     {{"receptance.tsv", "--receptance"}, {"sleeper-velocity.tsv", "--sleeper"}}, NULL, NULL,
     NULL, "Track and sound power",
     "trackfreq (the track in the frequency domain and the sleeper's sound power)",
     "trackfreq",
     "trackfreq computes one sleeper bay, periodic to infinity, in steady harmonic "
     "vibration under the roughness pulled through the wheel contact (Nielsen, \"Acoustic "
     "optimization of railway sleepers\"): the sound power the sleeper radiates, no "
     "vibration of the ground.",
     NULL, 0.1, 0.07e6,
     "as trackfreq takes on cases/sleeper-noise.yaml; more frequencies or lines a band "
     "cost more", {tf_case_schema, t2_case_schema}, tf_case_reads},
    {RV_GROUND_PLANE_STRAIN, NULL, "track2d", {"load.tsv", "-o"}, NULL, "ground2d",
     "load.tsv", {{NULL, NULL}}, NULL, "method", "time stepping", "Ground",
     "ground2d (plane strain, the method of Zakeri et al.)", "ground2d (plane strain)",
     "Plane strain (the method of Zakeri et al.) models an infinitely long line load: "
     "its waves do not spread, so its PPV overstates the field's at distance by up to "
     "an order of magnitude; read its levels relative to each other (see the README).",
     &pl_reuse_plane_strain, PL_ZAKERI_CPU_S, PL_ZAKERI_BYTES, PL_ZAKERI_COST,
     {t2_case_schema, rv_ground_schema}, NULL},
    {RV_GROUND_LAYERED_3D, NULL, "track2d", {"load.tsv", "-o"}, NULL, "ground3d",
     "forces.tsv", {{"forces.tsv", "--forces"}}, "layered half-space (3D)",
     "green_functions", "computed", "Ground",
     "ground3d (layered half-space, the whole passage in 3D)", "ground3d (layered, 3D)",
     "The layered half-space (ground3d) takes every sleeper's force of the whole "
     "passage: its PPV falls with distance as beside real lines.",
     &pl_reuse_layered_3d, PL_ZAKERI_CPU_S, PL_ZAKERI_BYTES, PL_ZAKERI_COST,
     {t2_case_schema, rv_ground_schema}, NULL},
    /* No ground stage: the run is its track stage, whose records the
       pipeline reads itself (the detector table, pl_detector.h; the power
       flow, pl_power.h). */
    {RV_GROUND_NONE, NULL, "track2d", {"load.tsv", "-o"}, NULL, NULL, NULL,
     {{"signals.tsv", "--signals"}, {"power.tsv", "--power"}}, NULL, NULL, NULL, "Ground",
     "no ground stage (the track's detector signals and power flow)",
     "no ground stage",
     "No ground stage ran for these runs: they give the track's signals at the "
     "wheel-impact detector and the power flow through a sleeper, and no PPV.",
     NULL, PL_ZAKERI_CPU_S, PL_ZAKERI_BYTES, PL_ZAKERI_COST,
     {t2_case_schema, rv_ground_schema}, NULL},
};
#define N_STAGES (sizeof stages / sizeof stages[0])

const pl_stage *pl_stage_of_model(int model)
{
    size_t i;
    for (i = 0; i < N_STAGES; i++)
        if (!stages[i].section && stages[i].model == model)
            return &stages[i];
    return NULL;
}

const pl_stage *pl_stage_of_method(const char *method)
{
    size_t i;
    /* ground2d's tables name their algorithm (time stepping, convolution):
       the stage without a method prefix is the one no other claims. */
    for (i = 0; i < N_STAGES; i++)
        if (stages[i].method &&
            strncmp(method, stages[i].method, strlen(stages[i].method)) == 0)
            return &stages[i];
    for (i = 0; i < N_STAGES; i++)
        if (!stages[i].method && stages[i].program)
            return &stages[i];
    return NULL;
}

void pl_stage_names(const pl_stage *const *seen, size_t n, char *buf, size_t size)
{
    size_t i, k, used = 0;
    buf[0] = '\0';
    for (i = 0; i < N_STAGES && used < size; i++) {
        for (k = 0; k < n && seen[k] != &stages[i]; k++)
            ;
        if (k < n)
            used += (size_t)snprintf(buf + used, size - used, "%s%s", used ? " and " : "",
                                     stages[i].short_label);
    }
}

int pl_stage_keeps(const pl_stage *g, const char *name)
{
    size_t k;
    if (strcmp(g->primary.name, name) == 0)
        return 1;
    for (k = 0; k < PL_STAGE_KEPT && g->kept[k].name; k++)
        if (strcmp(g->kept[k].name, name) == 0)
            return 1;
    return 0;
}

/* What every ground program (ground2d, ground3d) writes into a run's
   folder: its PPV table, its surface table and its receivers' histories. */
static const char *const ground_tables[] = {"ppv.tsv", "surface.tsv", "velocity.tsv"};
#define N_GROUND_TABLES (sizeof ground_tables / sizeof ground_tables[0])

int pl_stage_ground_table(const char *name)
{
    size_t i;
    for (i = 0; i < N_GROUND_TABLES; i++)
        if (strcmp(name, ground_tables[i]) == 0)
            return 1;
    return 0;
}

static void add_output(const char **names, size_t *n, size_t max, const char *name)
{
    size_t i;
    for (i = 0; i < *n; i++)
        if (strcmp(names[i], name) == 0)
            return;
    if (*n < max)
        names[(*n)++] = name;
}

size_t pl_stage_run_outputs(const char **names, size_t max)
{
    size_t n = 0, i, k;
    for (i = 0; i < N_STAGES; i++) {
        add_output(names, &n, max, stages[i].primary.name);
        for (k = 0; k < PL_STAGE_KEPT && stages[i].kept[k].name; k++)
            add_output(names, &n, max, stages[i].kept[k].name);
    }
    for (i = 0; i < N_GROUND_TABLES; i++)
        add_output(names, &n, max, ground_tables[i]);
    /* The log last: callers take the others as the run's results. */
    if (n == max)
        n--;
    names[n++] = "log.txt";
    return n;
}

int pl_stage_track_record(const char *name)
{
    size_t i;
    for (i = 0; i < N_STAGES; i++)
        if (pl_stage_keeps(&stages[i], name))
            return 1;
    return 0;
}

size_t pl_stage_track_words(const pl_stage *g, const char **words, size_t max)
{
    size_t n = 0, k;
    /* Every run has its primary record (track2d's load record: the tables
       take the peak force from it); a stage's own records follow. */
    words[n++] = g->primary.option;
    words[n++] = g->primary.name;
    for (k = 0; k < PL_STAGE_KEPT && g->kept[k].name && n + 2 <= max; k++) {
        words[n++] = g->kept[k].option;
        words[n++] = g->kept[k].name;
    }
    return n;
}

int pl_stage_of_run(const pl_sweep *s, size_t r, const pl_stage **stage, rv_err *e)
{
    char *text = NULL;
    rv_tree *t = NULL;
    rv_ground g;
    int rc;
    size_t i;
    memset(&g, 0, sizeof g);
    *stage = NULL;
    if ((rc = pl_sweep_case(s, r, &text, e)) == RV_OK &&
        (rc = rv_tree_load_string(text, "case.yaml", &t, e)) == RV_OK) {
        for (i = 0; i < N_STAGES && !*stage; i++)
            if (stages[i].section && rv_tree_get(t, stages[i].section))
                *stage = &stages[i];
        if (!*stage && (rc = rv_ground_load(t, &g, e)) == RV_OK &&
            !(*stage = pl_stage_of_model(g.model)))
            rc = rv_fail(e, RV_EINPUT, "run %zu: ground.model %d has no stage", r + 1,
                         g.model);
    }
    rv_ground_free(&g);
    rv_tree_free(&t);
    free(text);
    return rc;
}

int pl_stage_check_sweep(const pl_sweep *s, rv_err *e)
{
    const pl_stage *first = NULL, *g;
    size_t r;
    int rc;
    for (r = 0; r < s->n_runs; r++) {
        if ((rc = pl_stage_of_run(s, r, &g, e)))
            return rc;
        if (!first)
            first = g;
        else if (strcmp(g->track, first->track) != 0)
            /* Their tables have nothing in common (sound power against PPV
               and forces): two sweeps say more than one mixed table. */
            return rv_fail(e, RV_EINPUT, "run 1 is a %s run and run %zu a %s run (a case "
                           "with a trackfreq section is trackfreq's): a sweep runs one track "
                           "program; sweep them apart", first->track, r + 1, g->track);
    }
    return RV_OK;
}
