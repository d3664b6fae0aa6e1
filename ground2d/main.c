/*
 * ground2d — the ground stage: the plane-strain ground section loaded by a
 * track2d load record; writes the PPV table (SPEC §4–5).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <time.h>
#include <unistd.h>

#include "g2_response.h"
#include "rv_cli.h"
#include "rv_progress.h"
#include "rv_fmt.h"
#include "rv_out.h"
#include "rv_time.h"

static const char usage[] =
    "usage: ground2d CASE [options] < LOAD\n"
    "\n"
    "Loads the plane-strain ground section of CASE with the support force of a\n"
    "track2d load record (a line load of force x rails / spacing at the track\n"
    "centreline) and writes the PPV table of the surface receivers.\n"
    "\n"
    "The ground takes the change of the record's force from its first row,\n"
    "F(t) - F(t0): it is at rest under F(t0), nothing acts before t0, and the\n"
    "last row's change stays applied after it.  A record written by hand needs\n"
    "only the lines \"# format: railvib-load 1\" and \"t_s<TAB>force_N\", then\n"
    "rows (docs/records.md); without spacing_m it takes the case's\n"
    "track.spacing.  The record's support_k_N_m is the stiffness used (it made\n"
    "the load): a case that writes another track.support.k is refused.\n"
    "\n"
    "  track2d CASE | ground2d CASE > ppv.tsv\n"
    "\n"
    "On one ground, many loads: compute the response once, then convolve:\n"
    "  ground2d CASE --unit-response soil.rvr a.tsv b.tsv\n"
    "  ground2d CASE --load a.tsv --response soil.rvr > a-ppv.tsv\n"
    "\n"
    "options:\n"
    "  --load FILE         read the load record from FILE (default: stdin)\n"
    "  --set PATH=VALUE    override a case value (repeatable)\n"
    "  -o, --output FILE   write the PPV table to FILE (default: stdout)\n"
    "  --history FILE      receiver velocities as TSV (t_s, vz_<d>, vx_<d>)\n"
    "  --surface FILE      PPV at every surface node (distance_m, ppv_mm_s)\n"
    "  --unit-response FILE [LOAD...]\n"
    "                      compute the ground's response to a unit line load,\n"
    "                      resolving what the LOAD records (or --load) need,\n"
    "                      and write it to FILE instead of a PPV table\n"
    "  --response FILE     obtain the run from that response by convolution\n"
    "                      instead of time stepping (same results to round-off)\n"
    "  --list-keys         print the ground keys with defaults (Markdown)\n"
    "  --stats             print DOFs, steps and speed on stderr\n"
    "  --no-follow         outputs replace a symbolic link (or FIFO) at their\n"
    "                      names instead of writing through it\n"
    "  --progress, --no-progress, -q, --help, --version\n"
    "\n"
    "exit codes: 0 ok, 2 usage, 3 invalid input, 4 I/O, 5 numerical failure\n";

typedef struct opts {
    const char *load, *history, *surface, *unit_response, *response;
    int list_keys, stats;
} opts;

static void warn_cb(void *ctx, const char *msg)
{
    rv_cli_warn(ctx, "%s", msg);
}

static int write_table(FILE *f, const rv_ground *c, const rv_load *l,
                       const g2_setup *s, const g2_model *m, const g2_result *r,
                       int convolved, const char *ground_key)
{
    size_t j;
    fprintf(f, "# format: railvib-ppv 1\n");
    fprintf(f, "# case: %s\n", c->name);
    fprintf(f, "# method: %s\n", convolved ? "convolution with a unit response"
                                            : "time stepping");
    if (c->load_shape == RV_GROUND_SHAPE_PEAK_SCALED) {
        char b[RV_FMT_NUM];
        fprintf(f, "# load: peak_scaled (the record's peak force on a haversine pulse of "
                "%s s, as Zakeri et al.)\n", rv_fmt_num(c->pulse_duration, b));
    } else
        fputs("# load: history (the record's support force F(t) - F(0))\n", f);
    rv_record_header_num(f, "peak_force_N", l->h.peak_force_N);
    rv_record_header_num(f, "line_load_peak_N_m", s->q_peak);
    rv_record_header_num(f, "support_k_N_m", s->support_k);
    if (s->subgrade >= 0)
        rv_record_header_num(f, "subgrade_E_Pa", s->subgrade_E);
    fprintf(f, "# boundary: %s\n", c->boundary == RV_GROUND_BOUNDARY_LYSMER ? "lysmer"
                                                                     : "viscous_spring");
    fprintf(f, "# mesh: order %d, %d x %d elements, %d DOFs\n", m->p, m->nex,
            m->nez, m->n_dof);
    rv_record_header_num(f, "dt_s", s->dt);
    rv_record_header_num(f, "duration_s", s->duration);
    rv_record_header_num(f, "max_frequency_Hz", s->f_max);
    fprintf(f, "# ground: %016llx\n", g2_ground_hash(ground_key));
    fputs("distance_m\tppv_mm_s\tppv_z_mm_s\tppv_x_mm_s\tf_dom_Hz\tar\n", f);
    for (j = 0; j < r->n_rec; j++) {
        const double row[6] = {r->x[j], 1e3 * r->ppv[j], 1e3 * r->ppv_z[j],
                               1e3 * r->ppv_x[j], r->f_dom[j], r->ar[j]};
        rv_record_row(f, row, 6);
    }
    return RV_OK;
}

static void write_history(FILE *f, const g2_result *r)
{
    size_t j, k;
    char buf[RV_FMT_NUM];
    fputs("t_s", f);
    for (j = 0; j < r->n_rec; j++)
        fprintf(f, "\tvz_%g\tvx_%g", r->x[j], r->x[j]);
    fputc('\n', f);
    for (k = 0; k < r->n; k++) {
        fputs(rv_fmt_num((double)k * r->dt, buf), f);
        for (j = 0; j < r->n_rec; j++) {
            fprintf(f, "\t%s", rv_fmt_num(r->vz[j * r->n + k], buf));
            fprintf(f, "\t%s", rv_fmt_num(r->vx[j * r->n + k], buf));
        }
        fputc('\n', f);
    }
}

static void write_surface(FILE *f, const g2_result *r)
{
    size_t k;
    fputs("distance_m\tppv_mm_s\n", f);
    for (k = 0; k < r->n_surface; k++) {
        const double row[2] = {r->surface_x[k], 1e3 * r->surface_ppv[k]};
        rv_record_row(f, row, 2);
    }
}

/* A run's outputs: the table, --history and --surface.  All are opened
   before the run (a wrong path fails at once) and committed together
   after it (a failure leaves none of them). */
enum { OUT_TABLE, OUT_HISTORY, OUT_SURFACE, N_OUT };

static int open_outputs(const rv_cli *cli, const opts *o, rv_out *out, rv_err *e)
{
    const char *path[N_OUT];
    int i, rc = RV_OK;
    path[OUT_TABLE] = cli->output;
    path[OUT_HISTORY] = o->history;
    path[OUT_SURFACE] = o->surface;
    if ((o->history && strcmp(o->history, "-") == 0) ||
        (o->surface && strcmp(o->surface, "-") == 0))
        return rv_fail(e, RV_EUSAGE, "only the PPV table goes to stdout: give "
                       "--history and --surface a file");
    for (i = 0; i < N_OUT && rc == RV_OK; i++)
        if (i == OUT_TABLE || path[i])
            rc = rv_cli_open_output(cli, &out[i], path[i], e);
    return rc;
}

/* Every file named on the command line: no output may be another output
   or an input, however it is spelled (checked before anything is read). */
static int check_names(const rv_cli *cli, const opts *o, rv_err *e)
{
    size_t n = 0, i;
    rv_file_use *u = calloc(cli->n_positional + 8, sizeof *u);
    int rc;
    if (!u)
        return rv_fail(e, RV_EIO, "out of memory");
    u[n++] = (rv_file_use){cli->positional[0], "the case file", 0};
    for (i = 1; i < cli->n_positional; i++)
        u[n++] = (rv_file_use){cli->positional[i], "a load record", 0};
    u[n++] = (rv_file_use){o->load, "--load", 0};
    u[n++] = (rv_file_use){o->response, "--response", 0};
    u[n++] = (rv_file_use){cli->output, "-o", 1};
    u[n++] = (rv_file_use){o->history, "--history", 1};
    u[n++] = (rv_file_use){o->surface, "--surface", 1};
    u[n++] = (rv_file_use){o->unit_response, "--unit-response", 1};
    rc = rv_out_check_names(u, n, e);
    free(u);
    return rc;
}

static int commit_outputs(rv_out *out, rv_err *e)
{
    int i, rc = RV_OK;
    for (i = 0; i < N_OUT && rc == RV_OK; i++)
        if (out[i].f)
            rc = rv_out_finish(&out[i], e);
    for (i = 0; i < N_OUT && rc == RV_OK; i++)
        if (out[i].f || out[i].tmp || out[i].path)
            rc = rv_out_commit(&out[i], e);
    return rc;
}

/* A load record, resampled as it is read when it is long and much finer
   than the ground resolves (g2_load_step). */
static int read_load(const char *path, double step, rv_load *l, rv_err *e)
{
    if (path && strcmp(path, "-") != 0)
        return rv_load_read_path(path, step, l, e);
    /* A terminal would wait silently for a record that never comes. */
    if (isatty(STDIN_FILENO))
        return rv_fail(e, RV_EUSAGE, "no load record: pipe one in (track2d "
                       "CASE | ground2d CASE) or give --load FILE");
    return rv_load_read_at(stdin, "stdin", step, l, e);
}

/* Everything one invocation holds, freed by session_free. */
typedef struct session {
    rv_tree *tree;
    rv_ground c;
    g2_setup s;
    g2_model m;
    g2_result r;
    g2_response resp;
    rv_load *loads;
    size_t n_loads;
} session;

static void session_free(session *x)
{
    size_t i;
    g2_result_free(&x->r);
    g2_response_free(&x->resp);
    g2_model_free(&x->m);
    g2_setup_free(&x->s);
    for (i = 0; i < x->n_loads; i++)
        rv_load_free(&x->loads[i]);
    free(x->loads);
    rv_ground_free(&x->c);
    rv_tree_free(&x->tree);
}

/* The load records: --unit-response takes the arguments after CASE (or
   --load, or stdin); a run takes --load or stdin. */
static int read_loads(const rv_cli *cli, const opts *o, session *x, rv_err *e)
{
    size_t i, n = o->unit_response && cli->n_positional > 1 ? cli->n_positional - 1 : 1;
    int rc = RV_OK;
    if (o->unit_response && cli->n_positional > 1 && o->load)
        return rv_fail(e, RV_EUSAGE, "give the loads of --unit-response either "
                       "after CASE or with --load, not both");
    x->loads = calloc(n, sizeof *x->loads);
    if (!x->loads)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < n && rc == RV_OK; i++) {
        const char *path = n > 1 || cli->n_positional > 1 ? cli->positional[i + 1] : o->load;
        const char *name = path && strcmp(path, "-") != 0 ? path : "stdin";
        rc = read_load(path, g2_load_step(&x->c), &x->loads[i], e);
        x->n_loads = i + 1;
        /* A run's case must not contradict its record's stiffness; the
           loads of one response each bring their own. */
        if (rc == RV_OK)
            rc = rv_load_take_case(&x->loads[i], x->tree, x->c.support_k, !o->unit_response,
                                   name, e);
        if (rc == RV_OK) {
            char msg[512];
            if (rv_load_header_check(&x->loads[i], name, msg, sizeof msg))
                rv_cli_warn(cli, "%s", msg);
        }
        if (rc == RV_OK)
            rc = g2_load_shape(&x->c, &x->loads[i], e);
        if (rc == RV_OK)
            rc = g2_load_check(&x->c, &x->loads[i], name, e);
    }
    return rc;
}

static int write_response(const rv_cli *cli, const opts *o, const session *x, rv_err *e)
{
    rv_out out;
    int rc = rv_cli_open_output(cli, &out, o->unit_response, e);
    if (rc)
        return rc;
    if ((rc = g2_response_write(&x->resp, out.f, e))) {
        rv_out_abort(&out);
        return rc;
    }
    return rv_out_commit(&out, e);
}

/* --unit-response: resolve what all loads need, step the unit impulse. */
static int unit_response(rv_cli *cli, const opts *o, session *x, rv_err *e)
{
    const char **names = malloc(x->n_loads * sizeof *names);
    double f_max, duration;
    size_t i;
    int rc;
    if (!names)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < x->n_loads; i++)
        names[i] = cli->n_positional > 1 ? cli->positional[i + 1]
                                         : o->load ? o->load : "stdin";
    rc = g2_cover_loads(&x->c, x->tree, x->loads, names, x->n_loads, &f_max,
                        &duration, e);
    free(names);
    if (rc)
        return rc;
    x->c.max_frequency = f_max;
    x->c.duration = duration;
    if ((rc = g2_setup_init(&x->c, x->tree, &x->loads[0], warn_cb, cli, &x->s, e)))
        return rc;
    /* every surface node's history is kept: counted before it is made */
    x->s.surface_history = 1;
    if ((rc = g2_model_build(x->s.layers, x->s.n_layers, &x->s.mesh, &x->m, e)) ||
        (rc = g2_setup_time(&x->c, x->tree, &x->loads[0], &x->m, &x->s, e)) ||
        (rc = g2_response_compute(&x->c, &x->s, &x->m, cli->progress, &x->resp, e)))
        return rc;
    return write_response(cli, o, x, e);
}

static int read_response(const char *path, g2_response *r, rv_err *e)
{
    FILE *f = fopen(path, "rb");
    int rc;
    if (!f)
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    rc = g2_response_read(f, path, r, e);
    fclose(f);
    return rc;
}

/* A run: time stepping, or convolution with --response. */
static int ppv_run(rv_cli *cli, const opts *o, session *x, char **key, rv_err *e)
{
    int rc;
    if (o->response) {
        if ((rc = read_response(o->response, &x->resp, e)))
            return rc;
        /* The response's resolution, whatever this load alone would need. */
        x->c.max_frequency = x->resp.f_max;
    }
    if ((rc = g2_setup_init(&x->c, x->tree, &x->loads[0], warn_cb, cli, &x->s, e)))
        return rc;
    /* A convolution needs no matrices, and its time step is the
       response's (the key covers what the explicit limit depends on). */
    x->s.mesh.geometry_only = o->response != NULL;
    if ((rc = g2_model_build(x->s.layers, x->s.n_layers, &x->s.mesh, &x->m, e)))
        return rc;
    if (o->response && x->c.scheme == G2_SCHEME_EXPLICIT) {
        x->s.dt = x->resp.dt;
        rc = g2_setup_sample(&x->c, &x->loads[0], &x->s, e);
    } else {
        rc = g2_setup_time(&x->c, x->tree, &x->loads[0], &x->m, &x->s, e);
    }
    if (rc || (rc = g2_ground_key(&x->c, &x->s, 1, key, e)))
        return rc;
    if (!o->response)
        return g2_run(&x->c, &x->s, &x->m, cli->progress, o->surface != NULL, &x->r, e);
    if ((rc = g2_response_check(&x->resp, o->response, &x->c, &x->s, &x->m, e)))
        return rc;
    return g2_run_convolved(&x->c, &x->s, &x->m, &x->resp, o->surface != NULL, &x->r, e);
}

static int run(rv_cli *cli, const opts *o, rv_err *e)
{
    session x;
    rv_out out[N_OUT];
    char *key = NULL;
    double t0 = rv_time_wall();
    int rc, i;
    memset(&x, 0, sizeof x);
    memset(out, 0, sizeof out);
    if (o->unit_response && (o->history || o->surface || o->response || cli->output))
        return rv_fail(e, RV_EUSAGE, "--unit-response writes only the response: "
                       "run the loads with --response FILE for their tables");
    if ((rc = check_names(cli, o, e)) ||
        (rc = rv_cli_load_case(cli, cli->positional[0], &x.tree, e)) ||
        (rc = rv_ground_load(x.tree, &x.c, e)) || (rc = read_loads(cli, o, &x, e)))
        goto done;
    if (o->unit_response) {
        rc = unit_response(cli, o, &x, e);
        goto done;
    }
    if ((rc = open_outputs(cli, o, out, e)) || (rc = ppv_run(cli, o, &x, &key, e)) ||
        (rc = g2_result_check(&x.s, &x.r, &x.loads[0], e)))
        goto done;
    if (out[OUT_HISTORY].f)
        write_history(out[OUT_HISTORY].f, &x.r);
    if (out[OUT_SURFACE].f)
        write_surface(out[OUT_SURFACE].f, &x.r);
    write_table(out[OUT_TABLE].f, &x.c, &x.loads[0], &x.s, &x.m, &x.r,
                o->response != NULL, key);
    rc = commit_outputs(out, e);
done:
    if (rc == RV_OK) {
        /* What was written where, and how: the last line a user reads. */
        char list[3 * 4200] = "", n1[32];
        if (o->unit_response) {
            rv_progress_summary(cli, t0, "wrote the unit response (%s steps of %.3g s, "
                                "%zu surface nodes) for %zu load%s to %s",
                                rv_progress_count((double)x.resp.n, n1, sizeof n1),
                                x.resp.dt, x.resp.n_nodes, x.n_loads,
                                x.n_loads == 1 ? "" : "s", o->unit_response);
        } else {
            rv_progress_ppv_outputs(list, sizeof list, x.r.n_rec, cli->output, o->history,
                                    o->surface, 0);
            rv_progress_summary(cli, t0, "wrote %s (%s steps of %.3g s, by %s%s)", list,
                                rv_progress_count((double)x.s.n_steps, n1, sizeof n1),
                                x.s.dt, o->response ? "convolution with " : "time stepping",
                                o->response ? o->response : "");
        }
    }
    if (rc == RV_OK && o->stats) {
        double wall = rv_time_wall() - t0;
        fprintf(stderr, "ground2d: %d DOFs, %zu steps of %.3g s, %.3f s wall, "
                "%.3g DOF*steps/s%s, estimated peak memory %.0f MB\n", x.m.n_dof,
                x.s.n_steps, x.s.dt, wall,
                (double)x.m.n_dof * (double)x.s.n_steps / wall,
                o->response ? " (by convolution)" : "",
                (x.s.mem_model + 8.0 * (double)x.s.n_steps *
                 (1.0 + 2.0 * (double)x.c.receivers.n)) / 1e6);
    }
    if (rc != RV_OK)
        for (i = 0; i < N_OUT; i++)
            rv_out_abort(&out[i]);
    free(key);
    session_free(&x);
    return rc;
}

int main(int argc, char **argv)
{
    rv_cli cli;
    rv_err e;
    opts o;
    int rc;
    const rv_cli_opt extra[] = {{"load", 1, &o.load, NULL},
                                {"history", 1, &o.history, NULL},
                                {"surface", 1, &o.surface, NULL},
                                {"unit-response", 1, &o.unit_response, NULL},
                                {"response", 1, &o.response, NULL},
                                {"list-keys", 0, NULL, &o.list_keys},
                                {"stats", 0, NULL, &o.stats},
                                {NULL, 0, NULL, NULL}};
    memset(&o, 0, sizeof o);
    rv_err_clear(&e);
    rc = rv_cli_parse(&cli, "ground2d", argc, argv, extra, &e);
    if (rc == RV_OK && rv_cli_info(&cli, "ground2d", usage)) {
        /* printed */
    } else if (rc == RV_OK && o.list_keys) {
        rc = rv_case_write_docs(rv_ground_schema(), stdout);
        if (rc != RV_OK)
            rc = rv_fail(&e, rc, "stdout: write error: %s", strerror(errno));
    } else if (rc == RV_OK && (cli.n_positional == 0 ||
                               (cli.n_positional > 1 && !o.unit_response))) {
        rc = rv_fail(&e, RV_EUSAGE, "expected one CASE file (see --help)");
    } else if (rc == RV_OK) {
        rc = run(&cli, &o, &e);
    }
    rc = rv_cli_exit(&cli, "ground2d", rc, &e);
    return rc;
}
