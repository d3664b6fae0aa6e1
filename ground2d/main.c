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

#include "g2_run.h"
#include "rv_cli.h"
#include "rv_fmt.h"
#include "rv_out.h"

static const char usage[] =
    "usage: ground2d CASE [options] < LOAD\n"
    "\n"
    "Loads the plane-strain ground section of CASE with the support force of a\n"
    "track2d load record (a line load of force x rails / spacing at the track\n"
    "centreline) and writes the PPV table of the surface receivers.\n"
    "\n"
    "  track2d CASE | ground2d CASE > ppv.tsv\n"
    "\n"
    "options:\n"
    "  --load FILE         read the load record from FILE (default: stdin)\n"
    "  --set PATH=VALUE    override a case value (repeatable)\n"
    "  -o, --output FILE   write the PPV table to FILE (default: stdout)\n"
    "  --history FILE      receiver velocities as TSV (t_s, vz_<d>, vx_<d>)\n"
    "  --surface FILE      PPV at every surface node (distance_m, ppv_mm_s)\n"
    "  --list-keys         print the ground keys with defaults (Markdown)\n"
    "  --stats             print DOFs, steps and speed on stderr\n"
    "  --progress, --no-progress, -q, --help, --version\n"
    "\n"
    "exit codes: 0 ok, 2 usage, 3 invalid input, 4 I/O, 5 numerical failure\n";

typedef struct opts {
    const char *load, *history, *surface;
    int list_keys, stats;
} opts;

static void warn_cb(void *ctx, const char *msg)
{
    rv_cli_warn(ctx, "%s", msg);
}

static double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int write_table(FILE *f, const g2_case *c, const rv_load *l,
                       const g2_setup *s, const g2_model *m, const g2_result *r)
{
    size_t j;
    fprintf(f, "# format: railvib-ppv 1\n");
    fprintf(f, "# case: %s\n", c->name);
    rv_record_header_num(f, "peak_force_N", l->h.peak_force_N);
    rv_record_header_num(f, "line_load_peak_N_m", s->q_peak);
    rv_record_header_num(f, "support_k_N_m", s->support_k);
    if (s->subgrade >= 0)
        rv_record_header_num(f, "subgrade_E_Pa", s->subgrade_E);
    fprintf(f, "# boundary: %s\n", c->boundary == G2_BOUNDARY_LYSMER ? "lysmer"
                                                                     : "viscous_spring");
    fprintf(f, "# mesh: order %d, %d x %d elements, %d DOFs\n", m->p, m->nex,
            m->nez, m->n_dof);
    rv_record_header_num(f, "dt_s", s->dt);
    rv_record_header_num(f, "duration_s", s->duration);
    rv_record_header_num(f, "max_frequency_Hz", s->f_max);
    fputs("distance_m\tppv_mm_s\tppv_z_mm_s\tppv_x_mm_s\tf_dom_Hz\tar\n", f);
    for (j = 0; j < r->n_rec; j++) {
        const double row[6] = {r->x[j], 1e3 * r->ppv[j], 1e3 * r->ppv_z[j],
                               1e3 * r->ppv_x[j], r->f_dom[j], r->ar[j]};
        rv_record_row(f, row, 6);
    }
    return RV_OK;
}

static int write_history(const char *path, const g2_result *r, rv_err *e)
{
    rv_out o;
    size_t j, k;
    char buf[RV_FMT_NUM];
    int rc = rv_out_open(&o, path, e);
    if (rc)
        return rc;
    fputs("t_s", o.f);
    for (j = 0; j < r->n_rec; j++)
        fprintf(o.f, "\tvz_%g\tvx_%g", r->x[j], r->x[j]);
    fputc('\n', o.f);
    for (k = 0; k < r->n; k++) {
        fputs(rv_fmt_num((double)k * r->dt, buf), o.f);
        for (j = 0; j < r->n_rec; j++) {
            fprintf(o.f, "\t%s", rv_fmt_num(r->vz[j * r->n + k], buf));
            fprintf(o.f, "\t%s", rv_fmt_num(r->vx[j * r->n + k], buf));
        }
        fputc('\n', o.f);
    }
    return rv_out_commit(&o, e);
}

static int write_surface(const char *path, const g2_result *r, rv_err *e)
{
    rv_out o;
    size_t k;
    int rc = rv_out_open(&o, path, e);
    if (rc)
        return rc;
    fputs("distance_m\tppv_mm_s\n", o.f);
    for (k = 0; k < r->n_surface; k++) {
        const double row[2] = {r->surface_x[k], 1e3 * r->surface_ppv[k]};
        rv_record_row(o.f, row, 2);
    }
    return rv_out_commit(&o, e);
}

static int read_load(const char *path, rv_load *l, rv_err *e)
{
    FILE *f;
    int rc;
    if (!path || strcmp(path, "-") == 0)
        return rv_load_read(stdin, "stdin", l, e);
    f = fopen(path, "rb");
    if (!f)
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    rc = rv_load_read(f, path, l, e);
    fclose(f);
    return rc;
}

static int run(rv_cli *cli, const opts *o, rv_err *e)
{
    rv_tree *tree = NULL;
    g2_case c;
    g2_setup s;
    g2_model m;
    g2_result r;
    rv_load l;
    rv_out out;
    double t0 = wall_seconds();
    int rc;
    memset(&c, 0, sizeof c);
    memset(&s, 0, sizeof s);
    memset(&m, 0, sizeof m);
    memset(&r, 0, sizeof r);
    memset(&l, 0, sizeof l);
    memset(&out, 0, sizeof out);
    if ((rc = rv_cli_load_case(cli, cli->positional[0], &tree, e)) ||
        (rc = g2_case_load(tree, &c, e)) || (rc = read_load(o->load, &l, e)) ||
        (rc = g2_setup_init(&c, tree, &l, warn_cb, cli, &s, e)) ||
        (rc = g2_model_build(s.layers, s.n_layers, &s.mesh, &m, e)) ||
        (rc = g2_setup_time(&c, tree, &l, &m, &s, e)) ||
        (rc = g2_run(&c, &s, &m, cli->progress, o->surface != NULL, &r, e)))
        goto done;
    if (o->history && (rc = write_history(o->history, &r, e)))
        goto done;
    if (o->surface && (rc = write_surface(o->surface, &r, e)))
        goto done;
    if ((rc = rv_out_open(&out, cli->output, e)))
        goto done;
    write_table(out.f, &c, &l, &s, &m, &r);
    rc = rv_out_commit(&out, e);
    if (rc == RV_OK && o->stats) {
        double wall = wall_seconds() - t0;
        fprintf(stderr, "ground2d: %d DOFs, %zu steps of %.3g s, %.3f s wall, "
                "%.3g DOF*steps/s\n", m.n_dof, s.n_steps, s.dt, wall,
                (double)m.n_dof * (double)s.n_steps / wall);
    }
done:
    if (rc != RV_OK)
        rv_out_abort(&out);
    g2_result_free(&r);
    g2_model_free(&m);
    g2_setup_free(&s);
    rv_load_free(&l);
    g2_case_free(&c);
    rv_tree_free(&tree);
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
                                {"list-keys", 0, NULL, &o.list_keys},
                                {"stats", 0, NULL, &o.stats},
                                {NULL, 0, NULL, NULL}};
    memset(&o, 0, sizeof o);
    rv_err_clear(&e);
    rc = rv_cli_parse(&cli, "ground2d", argc, argv, extra, &e);
    if (rc == RV_OK && cli.help) {
        fputs(usage, stdout);
    } else if (rc == RV_OK && cli.version) {
        printf("ground2d (railvib) %s\n", RV_VERSION);
    } else if (rc == RV_OK && o.list_keys) {
        rc = rv_case_write_docs(g2_case_schema(), stdout);
    } else if (rc == RV_OK && cli.n_positional != 1) {
        rc = rv_fail(&e, RV_EUSAGE, "expected one CASE file (see --help)");
    } else if (rc == RV_OK) {
        rc = run(&cli, &o, &e);
    }
    if (rc != RV_OK)
        rv_cli_report("ground2d", &e);
    if (rc == RV_OK && (fflush(stdout) != 0 || ferror(stdout))) {
        fprintf(stderr, "ground2d: stdout: write error\n");
        rc = RV_EIO;
    }
    rv_cli_free(&cli);
    return rc;
}
