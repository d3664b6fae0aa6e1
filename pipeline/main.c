/*
 * pipeline — sweeps over the two stages, regressions, tables and plots
 * (SPEC §4).
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pl_assess.h"
#include "pl_collect.h"
#include "pl_metrics.h"
#include "pl_table.h"
#include "pl_proc.h"
#include "pl_stage.h"
#include "rv_case.h"
#include "rv_cli.h"
#include "rv_esc.h"
#include "rv_ground.h"
#include "rv_out.h"
#include "rv_progress.h"
#include "rv_time.h"

static const char usage[] =
    "usage: pipeline SWEEP -o DIR [-j N] [--no-reuse] [--yes] [--set PATH=VALUE ...]\n"
    "       pipeline --emit-jobs SWEEP -o DIR\n"
    "       pipeline merge DIR\n"
    "       pipeline job plan DIR | job {response|ground|copy} DIR R\n"
    "       pipeline fit FILE [--model NAME] [-o OUT]\n"
    "       pipeline metrics HISTORY [--ref V] [--bands FILE] [-o OUT]\n"
    "\n"
    "pipeline SWEEP runs track2d and the ground stage of ground.model\n"
    "(ground2d: plane strain; ground3d: the layered half-space in 3D) for\n"
    "every combination of the sweep file's `sweep` lists (on top of its case,\n"
    "or of `base: FILE`), N at a time, into DIR/runs/NNNN/ (case.yaml,\n"
    "load.tsv, forces.tsv for ground3d, ppv.tsv, log.txt),\n"
    "then writes DIR/runs.tsv, DIR/regression.tsv, DIR/regression.md (one\n"
    "family for every condition, regression.model or pooled, with 95 %\n"
    "prediction intervals), DIR/attenuation.tsv (PPV = A r^-n) and\n"
    "DIR/plots/.  Runs whose case is unchanged are reused, so a sweep\n"
    "resumes; failed runs are reported and the others go on.  DIR must be\n"
    "new, empty or a folder the pipeline made (DIR/.railvib-sweep lists the\n"
    "files it may replace); one pipeline at a time holds it.  It first says\n"
    "how many runs and roughly how long and how much disk (from the sweep of\n"
    "Zakeri et al.: about 1 s of a core and 0.57 MB a run); more than 1000\n"
    "runs start only with --yes.  Runs of the same physics as an earlier run\n"
    "(no void, so its depth has no effect) are computed once and copied.\n"
    "With ground.model none no ground stage runs: track2d also writes\n"
    "signals.tsv (--signals) and power.tsv (--power).  With a wheel flat,\n"
    "DIR/detector.tsv gives each wheel-impact-detector signal's maximum and\n"
    "its change from run 1 (eq. 2 of \"Effect of Unsupported Sleepers on\n"
    "Wheel Impact Load Detector Performance\"), with a heat map per signal\n"
    "over two numeric paths; DIR/power-flow.tsv gives the band levels of the\n"
    "power through a sleeper's layers (the composite-sleeper paper's power\n"
    "flow), with plots/power-*.png.\n"
    "A run whose case has a trackfreq section is run by trackfreq (the sound\n"
    "power of Nielsen, \"Acoustic optimization of railway sleepers\"):\n"
    "sound-power.tsv, receptance.tsv and sleeper-velocity.tsv in its\n"
    "folder, no ground stage;\n"
    "DIR/sound-power.tsv gives each run's A-weighted total,\n"
    "DIR/sound-power-bands.tsv the band levels side by side and\n"
    "DIR/sound-power-regression.tsv Lw_A = a + b ln x against each swept\n"
    "path, DIR/sleeper-velocity.tsv the sleeper's velocity at each node,\n"
    "with plots of the receptance, the contact force, the levels and the\n"
    "velocity level along the sleeper.\n"
    "\n"
    "The ground is linear: runs on the same ground (the subgrade follows the\n"
    "support stiffness) share one response to a unit load, computed once in\n"
    "DIR/responses/: ground2d convolves it with each run's load (equal to\n"
    "time stepping to round-off at the same mesh and step), ground3d's runs\n"
    "superpose its Green's functions.  --no-reuse computes every run's own.\n"
    "\n"
    "--emit-jobs prepares DIR the same way and writes the sweep as jobs in\n"
    "dependency phases, DIR/jobs/phase-1.txt ... (track stages; the plan of\n"
    "which runs share a ground; the unit responses; the ground stages; the\n"
    "copies of runs of the same physics as an earlier one), one\n"
    "independent shell command a line, and prints their paths in order: run\n"
    "every line of a phase (GNU Parallel, a Slurm array with\n"
    "--dependency=afterok on the phase before), phase after phase, then\n"
    "`pipeline merge DIR` builds the same bytes as a local sweep.  The lines\n"
    "of phases 2 and after are `pipeline job ...` commands.\n"
    "\n"
    "pipeline fit fits y = f(x) with the linear, quadratic, power, exponential\n"
    "and logarithmic models to a TSV whose header names columns x, y and,\n"
    "optionally, group (one fit per group), and writes one row per group and\n"
    "model: group model a b c r2 adj_r2 rmse n x_min x_max best se_a se_b se_c\n"
    "best_adj_r2 pi95_x_min pi95_x_mid pi95_x_max (NA where a coefficient is\n"
    "unused or a model cannot be fitted).  best = 1 on one family in every\n"
    "group: the one with the smallest leave-one-out error pooled over the\n"
    "groups, or --model NAME; best_adj_r2 = 1 on each group's highest adjusted\n"
    "R^2; pi95_* the 95 % prediction half-widths at x_min, the middle, x_max.\n"
    "FILE - reads stdin.\n"
    "\n"
    "options: -o/--output FILE or DIR, -j/--jobs N, --no-reuse, --yes, --set, --progress,\n"
    "         --no-progress, -q, --help, --version\n"
    "exit codes: 0 ok (every run), 2 usage, 3 invalid input, 4 I/O,\n"
    "            5 numerical failure (of a run: the first failed run's code)\n";

/* The case name of a sweep, for titles. */
static void sweep_title(const pl_sweep *s, char *buf, size_t size)
{
    const rv_node *n = rv_tree_get(s->base, "name");
    snprintf(buf, size, "%s", n && n->kind == RV_NODE_SCALAR ? n->text : "sweep");
}

/* Report failed runs, then build the tables and plots of what finished
   (all committed together, or none): *n_fig the figures committed,
   (size_t)-1 when nothing was.  progress: RV_PROGRESS_* for this phase. */
static int finish(const pl_sweep *s, pl_folder *f, const pl_run_status *st, int progress,
                  size_t *n_fig, rv_err *e)
{
    pl_results res;
    pl_batch b;
    rv_progress pr;
    char title[512];
    size_t r, failed = 0;
    int rc = RV_OK, first_code = 0;
    memset(&res, 0, sizeof res);
    *n_fig = (size_t)-1;
    for (r = 0; r < s->n_runs; r++) {
        char vals[2048], msg[4 * 2048];
        size_t a, used = 0;
        if (st[r].state != PL_RUN_FAILED)
            continue;
        vals[0] = '\0';
        for (a = 0; a < s->n_axes && used < sizeof vals; a++)
            used += (size_t)snprintf(vals + used, sizeof vals - used, "%s%s=%s",
                                     a ? ", " : "", s->axes[a].path,
                                     s->axes[a].label[pl_sweep_index(s, r, a)]);
        {
            /* The values and the log's line are input text: made safe for
               the terminal like every message. */
            char raw[2600];
            snprintf(raw, sizeof raw, "%.1500s) failed with exit code %d: %.512s", vals,
                     st[r].exit_code, st[r].message);
            rv_esc_term(raw, msg, sizeof msg);
        }
        fprintf(stderr, "pipeline: run %zu (%s\n", r + 1, msg);
        if (!failed++)
            first_code = st[r].exit_code;
    }
    sweep_title(s, title, sizeof title);
    if ((rc = pl_batch_open(&b, f, e)))
        return rc;
    /* Reading the runs and drawing the figures takes a while for a large
       sweep: said like the runs themselves. */
    rv_progress_start(&pr, "pipeline", "tables and figures", "steps",
                      (double)(s->n_runs + pl_write_steps(s)), progress);
    rv_progress_detail(&pr, "reading the runs' results");
    b.progress = &pr;
    /* With every run failed the batch stays empty, and its commit removes
       an earlier sweep's tables: they must not pass for this one's. */
    if (failed < s->n_runs)
        rc = pl_collect(s, f, st, &res, &pr, e);
    /* The titles say which ground stage made the levels. */
    if (rc == RV_OK && failed < s->n_runs) {
        char stages[256];
        size_t used = strlen(title);
        pl_results_stages(&res, stages, sizeof stages);
        if (*stages)
            snprintf(title + used, sizeof title - used, " - %s", stages);
    }
    if (rc == RV_OK && failed < s->n_runs)
        rc = pl_write_outputs(s, &res, &b, st, title, e);
    rv_progress_end(&pr);
    b.progress = NULL;
    {
        size_t figs = b.n_fig;
        if (rc != RV_OK)
            pl_batch_abort(&b);
        else if ((rc = pl_batch_commit(&b, e)) == RV_OK)
            *n_fig = figs;
    }
    if (rc == RV_OK && failed) {
        rc = first_code >= 2 && first_code <= 5 ? first_code : RV_ENUM;
        rv_fail(e, rc, "%zu of %zu runs failed (see above and their log.txt)", failed,
                s->n_runs);
    }
    pl_results_free(&res);
    return rc;
}

/* A plausibility warning at its value's place. */
static void warn_at(void *ctx, const char *where, const char *msg)
{
    rv_cli_warn_at(ctx, where, "%s", msg);
}

/* Run r's swept values, "path=value, ...". */
static void run_values(const pl_sweep *s, size_t r, char *buf, size_t size)
{
    size_t a, used = 0;
    buf[0] = '\0';
    for (a = 0; a < s->n_axes && used < size; a++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s=%s", a ? ", " : "",
                                 s->axes[a].path, s->axes[a].label[pl_sweep_index(s, r, a)]);
}

/* A run whose physics an earlier run has: which, and why they are the
   same (pl_sweep_check). */
static void warn_same(const rv_cli *cli, const pl_sweep *s, size_t r)
{
    char a[1024], b[1024];
    size_t q = s->same_as[r];
    run_values(s, r, a, sizeof a);
    run_values(s, q, b, sizeof b);
    rv_cli_warn(cli, "run %zu (%s) is the same physics as run %zu (%s): %s; it is "
                "computed once and run %zu's outputs are copied into runs/%04zu", r + 1, a,
                q + 1, b, s->same_case[r] ? "their cases are the same"
                : "no sleeper is unsupported, so track.unsupported.gap and "
                  "track.unsupported.first have no effect", q + 1, r + 1);
}

/*
 * Before a sweep starts: its size, and a rough cost, from its first run's
 * stage (pl_stage.c: a track2d run about 1 s of one core and 0.57 MB, a
 * trackfreq run a tenth of a second and 0.07 MB).  Above PL_YES_RUNS runs
 * a sweep needs --yes: hours of computing and GBs should not start from a
 * typo in a list.
 */
#define PL_YES_RUNS 1000

static void say_duration(double s, char *buf, size_t size)
{
    if (s < 90.0)
        snprintf(buf, size, "%.0f s", s < 1.0 ? 1.0 : s);
    else if (s < 5400.0)
        snprintf(buf, size, "%.0f min", s / 60.0);
    else if (s < 2.0 * 86400.0)
        snprintf(buf, size, "%.1f h", s / 3600.0);
    else
        snprintf(buf, size, "%.1f days", s / 86400.0);
}

static void say_bytes(double b, char *buf, size_t size)
{
    if (b < 1e9)
        snprintf(buf, size, "%.0f MB", b / 1e6 < 1.0 ? 1.0 : b / 1e6);
    else
        snprintf(buf, size, "%.1f GB", b / 1e9);
}

/* The size and rough cost of a sweep (line); above PL_YES_RUNS without
   --yes a usage error, said before any run's case is checked (a sweep of
   10^5 runs takes a minute to check). */
static int announce(const rv_cli *cli, const pl_sweep *s, int jobs, int yes, int say,
                    rv_err *e)
{
    size_t computed = s->n_runs - s->n_same;
    char t[64], d[64], c[64] = "", line[600];
    const pl_stage *g = NULL;
    rv_err ignored;
    /* One run's case, resolved: the stage of all (pl_stage_check_sweep);
       the track2d stage's figures when it cannot be read (its error comes
       when the runs are checked). */
    if (pl_stage_of_run(s, 0, &g, &ignored) != RV_OK || !g)
        g = pl_stage_of_model(RV_GROUND_PLANE_STRAIN);
    say_duration((double)computed * g->run_cpu_s / (double)jobs, t, sizeof t);
    say_bytes((double)s->n_runs * g->run_bytes, d, sizeof d);
    if (s->n_same)
        snprintf(c, sizeof c, " (%zu to compute)", computed);
    snprintf(line, sizeof line, "%zu runs%s: roughly %s with -j %d and %s of outputs (at "
             "about %g s of one core and %.2f MB a run, %s)", s->n_runs, c, t, jobs, d,
             g->run_cpu_s, g->run_bytes / 1e6, g->cost_of);
    if (s->n_runs > PL_YES_RUNS && !yes)
        return rv_fail(e, RV_EUSAGE, "the sweep has %s; more than %d runs start only with "
                       "--yes (check the sweep's lists, then pass --yes)", line, PL_YES_RUNS);
    if (say && !cli->quiet)
        fprintf(stderr, "pipeline: %s\n", line);
    return RV_OK;
}

/* Read the sweep and check the criteria and every run's case: all before
   anything is written. */
static int load_sweep(const rv_cli *cli, const char *path, int warn, int jobs, int yes,
                      pl_sweep *s, rv_err *e)
{
    pl_assess_cfg c;
    size_t r, shown;
    int rc = pl_sweep_load(path, cli->sets, cli->n_sets, s, e);
    if (rc)
        return rc;
    if (warn && !cli->quiet)
        pl_sweep_plausible(s, warn_at, (void *)cli);
    rc = warn ? announce(cli, s, jobs, yes, 0, e) : RV_OK;
    if (rc == RV_OK)
        rc = pl_assess_cfg_read(s, &c, e);
    if (rc == RV_OK) {
        /* Every run's case is resolved and checked: a while for a large
           sweep. */
        rv_progress pr;
        rv_progress_start(&pr, "pipeline", "checking the runs' cases", "runs",
                          (double)s->n_runs, cli->progress);
        rc = pl_sweep_check(s, &pr, e);
        rv_progress_end(&pr);
    }
    if (rc == RV_OK)
        rc = pl_stage_check_sweep(s, e);
    if (rc)
        pl_sweep_free(s);
    /* A sweep and its emitted jobs compute them once.  The first said in
       full, the others as pairs. */
    if (rc == RV_OK && warn && s->n_same) {
        char list[1024];
        size_t used = 0;
        list[0] = '\0';
        for (r = 0, shown = 0; r < s->n_runs; r++) {
            if (s->same_as[r] == r)
                continue;
            if (shown++ == 0)
                warn_same(cli, s, r);
            else if (shown <= 21 && used < sizeof list)
                used += (size_t)snprintf(list + used, sizeof list - used, "%s%zu as %zu",
                                         shown > 2 ? ", " : "", r + 1, s->same_as[r] + 1);
        }
        if (s->n_same > 1)
            rv_cli_warn(cli, "likewise runs %s%s (%zu runs in all repeat an earlier run's "
                        "physics: each is computed once)", list, s->n_same > 21 ? ", ..." : "",
                        s->n_same);
    }
    return rc;
}

/* The line a sweep ends with: its runs, new and reused, and where the
   tables went (n_fig (size_t)-1: nothing was committed, no line). */
static void sweep_summary(const rv_cli *cli, const pl_sweep *s, const pl_run_status *st,
                          int mode, const char *dir, size_t n_fig, double t0)
{
    size_t r, n[3] = {0, 0, 0};
    char counts[200], where[4200];
    const char *slash = *dir && dir[strlen(dir) - 1] == '/' ? "" : "/";
    for (r = 0; r < s->n_runs; r++)
        n[st[r].state == PL_RUN_FAILED ? 2 : st[r].state == PL_RUN_REUSED ? 1 : 0]++;
    if (mode == 1) {
        rv_progress_summary(cli, t0, "prepared %zu run%s in %s%s and wrote their jobs, in "
                            "phases, to %s%sjobs/ (their paths to stdout)", s->n_runs,
                            s->n_runs == 1 ? "" : "s", dir, slash, dir, slash);
        return;
    }
    if (n_fig == (size_t)-1)
        return;
    if (mode == 2)
        snprintf(counts, sizeof counts, "merged %zu run%s (%zu finished, %zu failed)",
                 s->n_runs, s->n_runs == 1 ? "" : "s", n[0] + n[1], n[2]);
    else if (n[2])
        snprintf(counts, sizeof counts, "%zu run%s (%zu new, %zu reused, %zu failed)",
                 s->n_runs, s->n_runs == 1 ? "" : "s", n[0], n[1], n[2]);
    else
        snprintf(counts, sizeof counts, "%zu run%s (%zu new, %zu reused)", s->n_runs,
                 s->n_runs == 1 ? "" : "s", n[0], n[1]);
    if (n[2] == s->n_runs)
        snprintf(where, sizeof where, "no tables or figures (every run failed)");
    else
        snprintf(where, sizeof where, "tables and %zu figure%s in %s%s", n_fig,
                 n_fig == 1 ? "" : "s", dir, slash);
    rv_progress_summary(cli, t0, "%s: %s", counts, where);
}

/* mode 0: run; 1: emit jobs; 2: merge; 3: an emitted job of step `step`
   and run `run` (for 2 and 3 path is the output folder). */
static int run_sweep(const rv_cli *cli, const char *path, int jobs, int mode,
                     int reuse, int yes, const char *step, size_t run, rv_err *e)
{
    pl_sweep s;
    pl_folder f;
    pl_run_status *st = NULL;
    char bindir[4096], spec[4200];
    const char *dir = mode >= 2 ? path : cli->output;
    double t0 = rv_time_wall();
    size_t n_fig = (size_t)-1;
    int rc, loaded = 0;
    memset(&f, 0, sizeof f);
    f.fd = f.lock_fd = f.runs_fd = -1;
    if (!dir)
        return rv_fail(e, RV_EUSAGE, "pipeline SWEEP needs -o DIR");
    /* Signals to the pipeline reach its programs from the first one on. */
    pl_proc_init();
    if ((rc = pl_bindir(bindir, sizeof bindir, e)))
        return rc;
    if (mode >= 2) {
        if ((rc = pl_folder_open(&f, dir, mode == 2 ? PL_FOLDER_MERGE : PL_FOLDER_JOB, e)))
            return rc;
        FILE *in = pl_fopen_regular(f.fd, "sweep.yaml");
        snprintf(spec, sizeof spec, "%s/sweep.yaml", dir);
        /* The pipeline's own file: never read through a link or from a
           FIFO put in its place. */
        if (!in)
            rc = rv_fail(e, RV_EIO, "%s: cannot open: %s", spec,
                         errno == ELOOP ? "a symbolic link" : errno == EINVAL
                         ? "not a regular file" : strerror(errno));
        else
            fclose(in);
        if (rc == RV_OK)
            rc = load_sweep(cli, spec, 0, jobs, 1, &s, e);
    } else {
        if ((rc = load_sweep(cli, path, 1, jobs, yes, &s, e)) == RV_OK) {
            loaded = 1;
            if (mode == 0)
                rc = announce(cli, &s, jobs, yes, 1, e);
            if (rc == RV_OK)
                rc = pl_folder_open(&f, dir, PL_FOLDER_WRITE, e);
        }
    }
    loaded = rc == RV_OK || loaded;
    if (rc == RV_OK && !(st = calloc(s.n_runs, sizeof *st)))
        rc = rv_fail(e, RV_EIO, "out of memory");
    if (rc == RV_OK && mode == 0) {
        size_t r;
        rc = pl_exec_runs(&s, &f, bindir, jobs, reuse, cli->progress, st, e);
        for (r = 0; r < s.n_runs; r++)
            if (st[r].edited[0])
                rv_cli_warn(cli, "%s/runs/%04zu/%s was changed after its run wrote it (its "
                            "checksum is not the one recorded in %s): run %zu was made "
                            "again", dir, r + 1, st[r].edited, PL_RUN_SUMS, r + 1);
        if (rc == RV_OK)
            rc = finish(&s, &f, st, cli->progress, &n_fig, e);
    } else if (rc == RV_OK && mode == 1) {
        rc = pl_emit_jobs(&s, &f, bindir, reuse, stdout, e);
    } else if (rc == RV_OK && mode == 3) {
        rc = pl_job_run(&s, &f, bindir, step, run, e);
    } else if (rc == RV_OK) {
        pl_scan_runs(&s, &f, st);
        rc = finish(&s, &f, st, cli->progress, &n_fig, e);
    }
    /* An emitted job is one of many lines of a phase: no line of its own. */
    if (st && mode != 3 && (rc == RV_OK || (mode != 1 && n_fig != (size_t)-1)))
        sweep_summary(cli, &s, st, mode, dir, n_fig, t0);
    free(st);
    if (loaded)
        pl_sweep_free(&s);
    pl_folder_close(&f);
    /* A signal ended the sweep: everything begun is discarded; die of it. */
    pl_proc_exit_if_stopped();
    return rc;
}

/* pipeline job STEP DIR [R]: what the lines of emitted phases run. */
static int job_command(const rv_cli *cli, rv_err *e)
{
    const char *step = cli->n_positional > 1 ? cli->positional[1] : "";
    int plan = strcmp(step, "plan") == 0;
    size_t run = 0;
    if (!plan && strcmp(step, "response") != 0 && strcmp(step, "ground") != 0 &&
        strcmp(step, "copy") != 0)
        return rv_fail(e, RV_EUSAGE, "job: \"%s\" is no step (plan, response, ground or "
                       "copy: the lines pipeline --emit-jobs writes)", step);
    if (cli->n_positional != (plan ? 3u : 4u))
        return rv_fail(e, RV_EUSAGE, "job %s needs DIR%s (as pipeline --emit-jobs "
                       "writes it)", step, plan ? "" : " and a run number");
    if (!plan) {
        const char *w = cli->positional[3];
        char *end;
        unsigned long v;
        errno = 0;
        v = strtoul(w, &end, 10);
        if (*w < '1' || *w > '9' || *end || errno || v > 100000000ul)
            return rv_fail(e, RV_EUSAGE, "job %s: \"%s\" is not a run number "
                           "(1, 2, ...)", step, w);
        run = v;
    }
    return run_sweep(cli, cli->positional[2], 1, 3, 1, 1, step, run, e);
}

/* --model NAME of pipeline fit: a model, or a usage error with the nearest
   name. */
static int parse_model(const char *name, int *model, rv_err *e)
{
    size_t d, best_d = (size_t)-1;
    int k, near = 0;
    *model = -1;
    if (!name)
        return RV_OK;
    if ((*model = pl_model_parse(name)) >= 0)
        return RV_OK;
    for (k = 0; k < PL_N_MODELS; k++)
        if ((d = rv_edit_distance(name, pl_model_name(k))) < best_d) {
            best_d = d;
            near = k;
        }
    if (best_d <= 3 && best_d < strlen(name))
        return rv_fail(e, RV_EUSAGE, "--model %s: not a model (did you mean %s? known: "
                       "linear, quadratic, power, exponential, logarithmic)", name,
                       pl_model_name(near));
    return rv_fail(e, RV_EUSAGE, "--model %s: not a model (known: linear, quadratic, "
                   "power, exponential, logarithmic)", name);
}

static int fit_file(const rv_cli *cli, const char *path, const char *model_s, rv_err *e)
{
    pl_groups gs;
    rv_out out;
    FILE *f = stdin;
    pl_fit (*fits)[PL_N_MODELS] = NULL;
    pl_family fam;
    double t0 = rv_time_wall();
    size_t i, points = 0;
    int rc, model;
    if ((rc = parse_model(model_s, &model, e)))
        return rc;
    {
        const rv_file_use names[] = {{path, "FILE", 0}, {cli->output, "-o", 1}};
        if ((rc = rv_out_check_names(names, 2, e)))
            return rc;
    }
    if (strcmp(path, "-") != 0 && !(f = fopen(path, "rb")))
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    rc = pl_groups_read(f, strcmp(path, "-") ? path : "stdin", &gs, e);
    if (f != stdin)
        fclose(f);
    if (rc)
        return rc;
    if (!(fits = calloc(gs.n, sizeof *fits))) {
        pl_groups_free(&gs);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < gs.n && rc == RV_OK; i++) {
        int m;
        rc = pl_fit_all(gs.g[i].x, gs.g[i].y, gs.g[i].n, fits[i], e);
        if (rc) {
            rv_err_prefix(e, "group \"%s\": ", gs.g[i].name);
            break;
        }
        {
            size_t k;
            for (k = 1; k < gs.g[i].n && gs.g[i].y[k] == gs.g[i].y[0]; k++)
                ;
            if (k == gs.g[i].n)
                rv_cli_warn(cli, "group \"%s\": y is %g at every point: there is no "
                            "variation to explain, so R^2 is undefined (NA), not 1",
                            gs.g[i].name, gs.g[i].y[0]);
        }
        /* One line per distinct reason: degenerate data fail every model
           for the same one. */
        for (m = 0; m < PL_N_MODELS; m++) {
            int k, seen = 0;
            for (k = 0; k < m; k++)
                seen |= !fits[i][k].ok && strcmp(fits[i][k].why, fits[i][m].why) == 0;
            if (!fits[i][m].ok && !seen)
                rv_cli_warn(cli, "group \"%s\": %s", gs.g[i].name, fits[i][m].why);
        }
    }
    /* One family across the groups, as in a sweep's tables: planners'
       equations compare from one group to the next. */
    if (rc == RV_OK)
        rc = pl_fit_pool(fits, NULL, gs.n, model, &fam);
    if (rc == RV_OK && model >= 0)
        for (i = 0; i < gs.n; i++)
            if (!fits[i][model].ok)
                rv_cli_warn(cli, "group \"%s\": --model %s: %s", gs.g[i].name, model_s,
                            fits[i][model].why);
    if (rc == RV_OK && (rc = rv_out_open(&out, cli->output, e)) == RV_OK) {
        pl_table_header(out.f);
        for (i = 0; i < gs.n; i++)
            pl_table_rows(out.f, gs.g[i].name, fits[i]);
        rc = rv_out_commit(&out, e);
        for (i = 0; i < gs.n; i++)
            points += gs.g[i].n;
        if (rc == RV_OK)
            rv_progress_summary(cli, t0, "fitted %d models to %zu group%s (%zu points) and "
                                "wrote the table to %s", PL_N_MODELS, gs.n,
                                gs.n == 1 ? "" : "s", points, rv_progress_where(cli->output));
    }
    free(fits);
    pl_groups_free(&gs);
    return rc;
}

/* pipeline metrics FILE [--ref R] [--bands B] [-o OUT] (pl_metrics.h). */
static int metrics_file(const rv_cli *cli, const char *path, const char *ref_s,
                        const char *bands_s, rv_err *e)
{
    pl_history h;
    rv_out out, bands;
    double ref = 1e-9, t0 = rv_time_wall();
    FILE *f = stdin;
    int rc;
    memset(&bands, 0, sizeof bands);
    {
        const rv_file_use names[] = {{path, "FILE", 0}, {cli->output, "-o", 1},
                                     {bands_s, "--bands", 1}};
        if ((rc = rv_out_check_names(names, 3, e)))
            return rc;
    }
    if (bands_s && strcmp(bands_s, "-") == 0)
        return rv_fail(e, RV_EUSAGE, "only the metrics table goes to stdout: give --bands a "
                       "file");
    if (ref_s) {
        char why[256];
        if (rv_quantity_parse(ref_s, (rv_dim)RV_D_SPEED, &ref, why, sizeof why, NULL) != 0)
            return rv_fail(e, RV_EUSAGE, "--ref %s: %s (a velocity, e.g. 5e-8 m/s)", ref_s,
                           why);
        if (!(ref > 0.0) || !isfinite(ref))
            return rv_fail(e, RV_EUSAGE, "--ref %s: the reference must be a positive "
                           "velocity, e.g. 1e-9 m/s", ref_s);
    }
    if (strcmp(path, "-") != 0 && !(f = fopen(path, "rb")))
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    rc = pl_history_read(f, strcmp(path, "-") ? path : "stdin", &h, e);
    if (f != stdin)
        fclose(f);
    if (rc)
        return rc;
    if ((rc = rv_out_open(&out, cli->output, e)) == RV_OK && bands_s &&
        (rc = rv_out_open(&bands, bands_s, e)) != RV_OK)
        rv_out_abort(&out);
    if (rc == RV_OK)
        rc = pl_metrics_write(&h, ref, out.f, bands_s ? bands.f : NULL, e);
    if (rc == RV_OK && bands_s)
        rc = rv_out_commit(&bands, e);
    if (rc == RV_OK)
        rc = rv_out_commit(&out, e);
    if (rc != RV_OK) {
        rv_out_abort(&out);
        rv_out_abort(&bands);
    } else {
        char n1[32];
        rv_progress_summary(cli, t0, "wrote the metrics of %zu channel%s (%s samples) to "
                            "%s%s%s", h.n_ch, h.n_ch == 1 ? "" : "s",
                            rv_progress_count((double)h.n_t, n1, sizeof n1),
                            rv_progress_where(cli->output),
                            bands_s ? " and the band levels to " : "", bands_s ? bands_s : "");
    }
    pl_history_free(&h);
    return rc;
}

int main(int argc, char **argv)
{
    rv_cli cli;
    rv_err e;
    const char *jobs_s = NULL, *ref_s = NULL, *bands_s = NULL, *model_s = NULL;
    long jobs = 1;
    int rc;
    int emit = 0, no_reuse = 0, yes = 0;
    const rv_cli_opt extra[] = {{"jobs", 1, &jobs_s, NULL}, {"emit-jobs", 0, NULL, &emit},
                                {"no-reuse", 0, NULL, &no_reuse}, {"yes", 0, NULL, &yes},
                                {"ref", 1, &ref_s, NULL}, {"bands", 1, &bands_s, NULL},
                                {"model", 1, &model_s, NULL}, {NULL, 0, NULL, NULL}};
    char **args = malloc(((size_t)argc + 1) * sizeof *args);
    int k, n = 0;
    /* The stages it spawns start OpenBLAS with one thread: each stage's own
       openblas_set_num_threads comes after the library has made its thread
       pool, whose threads spin in sched_yield for a while (measured: 8 % of
       a ground3d run's CPU, on the core another job of -j 2 needs).  A
       user's own setting is kept. */
    setenv("OPENBLAS_NUM_THREADS", "1", 0);
    rv_err_clear(&e);
    if (!args)
        return RV_EIO;
    /* -j N is the short form of --jobs N. */
    for (k = 0; k < argc; k++)
        args[n++] = strcmp(argv[k], "-j") == 0 ? (char *)"--jobs" : argv[k];
    args[n] = NULL;
    rc = rv_cli_parse(&cli, "pipeline", n, args, extra, &e);
    if (rc == RV_OK && jobs_s)
        rc = rv_cli_whole("-j", jobs_s, 1, 256, &jobs, &e);
    if (rc == RV_OK && rv_cli_info(&cli, "pipeline", usage)) {
        /* printed */
    } else if (rc == RV_OK && cli.n_positional == 2 &&
               strcmp(cli.positional[0], "metrics") == 0) {
        rc = metrics_file(&cli, cli.positional[1], ref_s, bands_s, &e);
    } else if (rc == RV_OK && (ref_s || bands_s)) {
        rc = rv_fail(&e, RV_EUSAGE, "--ref and --bands are options of pipeline metrics FILE");
    } else if (rc == RV_OK && cli.n_positional == 2 &&
               strcmp(cli.positional[0], "fit") == 0) {
        rc = fit_file(&cli, cli.positional[1], model_s, &e);
    } else if (rc == RV_OK && model_s) {
        rc = rv_fail(&e, RV_EUSAGE, "--model is an option of pipeline fit FILE (a sweep "
                     "file sets regression.model)");
    } else if (rc == RV_OK && cli.n_positional != 2 && cli.n_positional > 0 &&
               strcmp(cli.positional[0], "merge") == 0) {
        rc = rv_fail(&e, RV_EUSAGE, "pipeline merge needs one DIR (the -o of the sweep)");
    } else if (rc == RV_OK && cli.n_positional == 2 &&
               strcmp(cli.positional[0], "merge") == 0) {
        rc = run_sweep(&cli, cli.positional[1], (int)jobs, 2, 0, 1, NULL, 0, &e);
    } else if (rc == RV_OK && cli.n_positional >= 1 && strcmp(cli.positional[0], "job") == 0) {
        rc = job_command(&cli, &e);
    } else if (rc == RV_OK && cli.n_positional == 1 &&
               strcmp(cli.positional[0], "fit") != 0) {
        rc = run_sweep(&cli, cli.positional[0], (int)jobs, emit ? 1 : 0, !no_reuse, yes, NULL,
                       0, &e);
    } else if (rc == RV_OK) {
        rc = rv_fail(&e, RV_EUSAGE, "expected: pipeline SWEEP -o DIR, or pipeline fit "
                     "FILE (see --help)");
    }
    rc = rv_cli_exit(&cli, "pipeline", rc, &e);
    free(args);
    return rc;
}
