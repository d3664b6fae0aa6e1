/*
 * track2d — the vehicle–track stage: runs a vehicle over a track with
 * unsupported sleepers and writes the load record (SPEC §4–5).
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_cli.h"
#include "rv_progress.h"
#include "rv_out.h"
#include "rv_record.h"
#include "rv_time.h"
#include "t2_run.h"
#include "t2_power.h"
#include "t2_signals.h"

static const char usage[] =
    "usage: track2d CASE [options]\n"
    "\n"
    "Runs the vehicle of CASE over its track (static equilibrium, then Newmark\n"
    "time steps) and writes the load record: the support force history of the\n"
    "sleeper next to the unsupported ones, per rail seat, with its peak.\n"
    "\n"
    "options:\n"
    "  --set PATH=VALUE    override a case value (repeatable), e.g.\n"
    "                      --set track.support.k=\"100 MN/m\"\n"
    "  -o, --output FILE   write the load record to FILE (default: stdout)\n"
    "  --history FILE      write every time step as TSV (wheels, sleepers)\n"
    "  --history-every N   keep every N-th step in the history (default 1)\n"
    "  --forces FILE       write every sleeper's support force at every step (the\n"
    "                      forces record ground3d reads); --forces - writes it to\n"
    "                      stdout instead of the load record (unless -o FILE)\n"
    "  --signals FILE      write the wheel-impact-detector signals of signals.bay\n"
    "                      (shear-force difference, rail-seat load, relative\n"
    "                      rotation, contact forces) at signals.rate, with each\n"
    "                      one's maximum while the flat wheel crosses the bay\n"
    "  --power FILE        write the power flow over power.sleeper's area in\n"
    "                      one-third-octave bands (rail, sleeper in and out,\n"
    "                      ballast bed, the sleeper's consumption, and the\n"
    "                      output along the sleeper), W\n"
    "  --list-keys         print every case key with its default (Markdown)\n"
    "  --stats             print DOFs, steps and speed on stderr\n"
    "  --no-follow         outputs replace a symbolic link (or FIFO) at their\n"
    "                      names instead of writing through it\n"
    "  --progress, --no-progress   how far the run has got, on stderr: a bar on a\n"
    "                      terminal, else a line every 10 s (default: shown)\n"
    "  -q, --quiet         no warnings, no progress, no closing summary line\n"
    "  --help, --version\n"
    "\n"
    "exit codes: 0 ok, 2 usage, 3 invalid input, 4 I/O, 5 numerical failure\n";

typedef struct history {
    rv_out out;
    long every;
    double *row;
    int on;                 /* --history given */
    /* --forces: every sleeper's support force at every step, kept until the
       passage ends (the record's header says how many rows follow). */
    int forces_on;
    double *t, *F;          /* rows × sleepers */
    size_t rows, cap;
    int signals_on;         /* --signals */
    t2_signals sig;
    int power_on;           /* --power */
    t2_power pw;
} history;

static void history_header(FILE *f, const t2_model *m)
{
    int k;
    long j;
    fputs("t_s", f);
    for (k = 1; k <= m->n_wheels; k++)
        fprintf(f, "\tx_w%d_m\tz_w%d_m\tF_w%d_N", k, k, k);
    for (j = 0; j < m->c->sleepers; j++)
        fprintf(f, "\ty_s%ld_m\tF_s%ld_N", j, j);
    fputc('\n', f);
}

/* Keep the sleepers' forces of this step (--forces). */
static int forces_observe(history *h, const t2_model *m, const t2_state *st, rv_err *e)
{
    size_t ns = (size_t)m->c->sleepers, j;
    if (h->rows == h->cap) {
        size_t nc = h->cap ? 2 * h->cap : 1024;
        double *nt = realloc(h->t, nc * sizeof *nt), *nf;
        if (!nt)
            return rv_fail(e, RV_EIO, "out of memory (--forces)");
        h->t = nt;
        nf = realloc(h->F, nc * ns * sizeof *nf);
        if (!nf)
            return rv_fail(e, RV_EIO, "out of memory (--forces)");
        h->F = nf;
        h->cap = nc;
    }
    h->t[h->rows] = st->t;
    for (j = 0; j < ns; j++)
        h->F[h->rows * ns + j] = st->F_sleeper[j];
    h->rows++;
    return RV_OK;
}

static int history_observe(void *ctx, const t2_model *m, const t2_state *st,
                           rv_err *e)
{
    history *h = ctx;
    size_t n = 0;
    int k, rc;
    long j;
    if (h->forces_on && (rc = forces_observe(h, m, st, e)))
        return rc;
    if (h->signals_on && (rc = t2_signals_observe(&h->sig, st, e)))
        return rc;
    if (h->power_on && (rc = t2_power_observe(&h->pw, st, e)))
        return rc;
    if (!h->on || st->step % h->every != 0)
        return RV_OK;
    if (st->step == 0)
        history_header(h->out.f, m);
    h->row[n++] = st->t;
    for (k = 0; k < m->n_wheels; k++) {
        h->row[n++] = st->x_wheel[k];
        h->row[n++] = st->z_rail[k];
        h->row[n++] = st->F_wheel[k];
    }
    for (j = 0; j < m->c->sleepers; j++) {
        h->row[n++] = st->u[t2_dof_sleeper(m, (int)j)];
        h->row[n++] = st->F_sleeper[j];
    }
    rv_record_row(h->out.f, h->row, n);
    /* Checked every row: a disk that fills stops the run at once, not at
       its end. */
    if (ferror(h->out.f))
        return rv_fail(e, RV_EIO, "%s: write error: %s",
                       h->out.path ? h->out.path : "stdout (--history)",
                       strerror(errno));
    return RV_OK;
}

/*
 * Warn about sleeper keys the chosen model does not read: set in the case
 * (or by --set) rather than inherited from a base, which is a template, they
 * most likely mean that track.sleeper.model or .material was forgotten.
 */
static void check_sleeper_keys(const rv_cli *cli, const rv_tree *tree, const t2_model *m)
{
    const t2_case *c = m->c;
    const rv_node *n = rv_tree_get(tree, "track.sleeper");
    const int beam = c->sleeper_model == T2_SLEEPER_BEAM;
    const int maxwell = c->sleeper_material == T2_MATERIAL_MAXWELL;
    size_t i;
    if (!n || n->kind != RV_NODE_MAP)
        return;
    for (i = 0; i < n->n; i++) {
        const char *k = n->keys[i];
        const char *why = NULL;
        char msg[256];
        if (!beam && strcmp(k, "mass") != 0 && strcmp(k, "model") != 0)
            why = "applies to track.sleeper.model beam only: this rigid sleeper is its "
                  "mass (track.sleeper.mass)";
        else if (beam && strcmp(k, "mass") == 0) {
            snprintf(msg, sizeof msg, "is not read by a beam sleeper, whose mass follows "
                     "from its density and section (%.1f kg for the half sleeper)",
                     t2_sleeper_mass(m));
            why = msg;
        } else if (beam && !maxwell &&
                   (strcmp(k, "maxwell") == 0 || strcmp(k, "temperature") == 0))
            why = "applies to track.sleeper.material maxwell only (this sleeper is elastic)";
        else if (beam && maxwell && (strcmp(k, "E") == 0 || strcmp(k, "loss_factor") == 0 ||
                                     strcmp(k, "loss_frequency") == 0))
            why = "applies to track.sleeper.material elastic only (this sleeper's modulus is "
                  "its generalized Maxwell series)";
        if (why)
            rv_cli_warn_node(cli, n->items[i], "track.sleeper.%s %s", k, why);
    }
}

/* Warn when the time step is coarse for what the passage excites. */
static void check_time_step(const rv_cli *cli, const t2_model *m)
{
    const t2_case *c = m->c;
    double per_element = m->Le / (c->speed * c->dt);
    /* The counts are shown rounded down (to 0.01): 9.96 must not read as
       the 10 wanted. */
    if (per_element < 10.0)
        rv_cli_warn(cli, "solver.dt = %g s: a wheel crosses a rail element in "
                    "%.2f steps (want >= 10); reduce solver.dt below %.3g s",
                    c->dt, floor(100.0 * per_element) / 100.0, m->Le / (10.0 * c->speed));
    if (c->vehicle_model != T2_VEHICLE_MOVING_LOADS) {
        /* Wheel on its contact spring against a rigid rail: the fastest
           motion the vehicle–track coupling has (wheelsets: the tread
           between its two springs). */
        double k = c->contact_model == T2_CONTACT_HERTZ
                       ? 1.5 / m->hertz_G * cbrt(m->wheel_load[0])
                       : m->linear_k;
        double period = c->vehicle_model == T2_VEHICLE_WHEELSETS
                            ? 2.0 * M_PI * sqrt(c->tread_mass / (k + c->tread_k))
                            : 2.0 * M_PI * sqrt(0.5 * c->wheelset_mass / k);
        if (c->dt > period / 20.0)
            rv_cli_warn(cli, "solver.dt = %g s resolves the wheel–rail contact "
                        "resonance (%.4g Hz) with %.2f steps per period (want "
                        ">= 20); reduce solver.dt below %.3g s", c->dt,
                        1.0 / period, floor(100.0 * period / c->dt) / 100.0,
                        period / 20.0);
    }
}

/* Write the load record into an open output and finish it (the name is
   replaced on commit, with the other outputs). */
static int write_record(rv_out *out, const t2_case *c, const t2_result *res,
                        rv_err *e)
{
    rv_load_header h;
    int rc;
    memset(&h, 0, sizeof h);
    snprintf(h.case_name, sizeof h.case_name, "%s", c->name);
    h.sleeper = res->sleeper;
    h.spacing_m = c->spacing;
    h.peak_force_N = res->peak_force;
    h.peak_time_s = res->peak_time;
    h.peak_sleeper_displacement_m = res->peak_sleeper_displacement;
    h.support_k_N_m = c->support_k;
    h.speed_m_s = c->speed;
    h.voids = (long)res->voids;
    h.voids_closed = (long)res->voids_closed;
    rc = rv_record_write_load(out->f, &h, res->t, res->force, res->n, e);
    return rc ? rc : rv_out_finish(out, e);
}

/* Write the forces record into an open output and finish it. */
static int write_forces(rv_out *out, const t2_case *c, const history *h,
                        const t2_result *res, rv_err *e)
{
    rv_forces_header fh;
    int rc;
    memset(&fh, 0, sizeof fh);
    snprintf(fh.case_name, sizeof fh.case_name, "%s", c->name);
    fh.spacing_m = c->spacing;
    fh.speed_m_s = c->speed;
    fh.support_k_N_m = c->support_k;
    fh.sleepers = c->sleepers;
    fh.sleeper = res->sleeper;
    fh.cars = c->cars;
    fh.car_length_m = c->cars > 1 ? c->car_length : 0.0;
    rc = rv_record_write_forces(out->f, &fh, h->t, h->F, h->rows, e);
    return rc ? rc : rv_out_finish(out, e);
}

/* Write the signals record into an open output and finish it. */
static int write_signals(rv_out *out, const history *h, const t2_result *res, rv_err *e)
{
    int rc = t2_signals_write(&h->sig, out->f, res, e);
    return rc ? rc : rv_out_finish(out, e);
}

/* Write the power-flow record into an open output and finish it. */
static int write_power(rv_out *out, const history *h, rv_err *e)
{
    int rc = t2_power_write(&h->pw, out->f, e);
    return rc ? rc : rv_out_finish(out, e);
}

/* Which wheels lost contact, for the closing lines: a flat's impact. */
static void say_contact_loss(const rv_cli *cli, const t2_model *m, const t2_result *res)
{
    int k;
    for (k = 0; k < m->n_wheels; k++)
        if (res->lost_steps[k] > 0) {
            char line[256];
            snprintf(line, sizeof line, "wheel %d lost contact with the rail "
                     "for %ld steps (%.4g ms in all), first at t = %.6g s", k + 1,
                     res->lost_steps[k], 1e3 * (double)res->lost_steps[k] * m->c->dt,
                     res->first_lost_time[k]);
            rv_cli_say(cli, line);
        }
}

static int run(rv_cli *cli, const char *hist_path, const char *forces_path,
               const char *signals_path, const char *power_path, long every, int stats,
               int no_record, rv_err *e)
{
    double t0 = rv_time_wall();
    const char *hist_name = hist_path;
    rv_tree *tree = NULL;
    t2_case c;
    t2_model m;
    t2_result res;
    history h;
    rv_out rec, fo, so, po;
    int rc;
    memset(&rec, 0, sizeof rec);
    memset(&fo, 0, sizeof fo);
    memset(&so, 0, sizeof so);
    memset(&po, 0, sizeof po);
    memset(&c, 0, sizeof c);
    memset(&m, 0, sizeof m);
    memset(&res, 0, sizeof res);
    memset(&h, 0, sizeof h);
    h.every = every;
    if ((rc = rv_cli_load_case(cli, cli->positional[0], &tree, e)) ||
        (rc = t2_case_load(tree, &c, e)) || (rc = t2_model_build(&c, tree, &m, e)))
        goto done;
    check_time_step(cli, &m);
    check_sleeper_keys(cli, tree, &m);
    /* Every output is opened before the passage: a name that cannot be
       written fails now, not after minutes of computing. */
    if (!no_record && (rc = rv_cli_open_output(cli, &rec, cli->output, e)))
        goto done;
    if (hist_path) {
        h.row = malloc((1 + 3 * (size_t)m.n_wheels + 2 * (size_t)c.sleepers) *
                       sizeof *h.row);
        if (!h.row) {
            rc = rv_fail(e, RV_EIO, "out of memory");
            goto done;
        }
        if ((rc = rv_cli_open_output(cli, &h.out, hist_path, e)))
            goto done;
    }
    if (forces_path) {
        h.forces_on = 1;
        if ((rc = rv_cli_open_output(cli, &fo, forces_path, e)))
            goto done;
    }
    if (signals_path) {
        /* The window needs the passage's plan (t2_run plans it again). */
        if ((rc = t2_model_plan(&m, e)) || (rc = t2_signals_init(&h.sig, &m, e)) ||
            (rc = rv_cli_open_output(cli, &so, signals_path, e)))
            goto done;
        h.signals_on = 1;
    }
    if (power_path) {
        if ((rc = t2_power_init(&h.pw, &m, e)) ||
            (rc = rv_cli_open_output(cli, &po, power_path, e)))
            goto done;
        h.power_on = 1;
    }
    h.on = hist_path != NULL;
    rc = t2_run(&m, hist_path || forces_path || signals_path || power_path ? history_observe
                                                                          : NULL,
                &h, cli->progress, &res, e);
    /* Every output is complete before any replaces its name. */
    if (rc == RV_OK && hist_path)
        rc = rv_out_finish(&h.out, e);
    if (rc == RV_OK && forces_path)
        rc = write_forces(&fo, &c, &h, &res, e);
    if (rc == RV_OK && signals_path)
        rc = write_signals(&so, &h, &res, e);
    if (rc == RV_OK && power_path)
        rc = write_power(&po, &h, e);
    if (rc == RV_OK && !no_record)
        rc = write_record(&rec, &c, &res, e);
    if (rc == RV_OK && !no_record)
        rc = rv_out_commit(&rec, e);
    if (rc == RV_OK && forces_path)
        rc = rv_out_commit(&fo, e);
    if (rc == RV_OK && signals_path)
        rc = rv_out_commit(&so, e);
    if (rc == RV_OK && power_path)
        rc = rv_out_commit(&po, e);
    if (rc == RV_OK && hist_path && (rc = rv_out_commit(&h.out, e)) == RV_OK)
        hist_path = NULL;
    if (rc == RV_OK) {
        /* What was written where: the last line a user reads. */
        char list[5 * 4200] = "", n1[32], n2[32], n3[32], n4[32];
        size_t n = 0, total = (size_t)!no_record + (forces_path != NULL) + (hist_name != NULL) +
                              (signals_path != NULL) + (power_path != NULL);
        say_contact_loss(cli, &m, &res);
        if (!no_record)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the load record "
                             "(%s rows) to %s", rv_progress_count((double)res.n, n1, sizeof n1),
                             rv_progress_where(cli->output));
        n += !no_record;
        if (forces_path)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the sleepers' forces "
                             "(%s rows) to %s", rv_progress_count((double)h.rows, n2, sizeof n2),
                             rv_progress_where(forces_path));
        n += forces_path != NULL;
        if (signals_path)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the detector signals "
                             "(%s rows) to %s", rv_progress_count((double)h.sig.rows, n4,
                                                                  sizeof n4),
                             rv_progress_where(signals_path));
        n += signals_path != NULL;
        if (power_path)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the power flow of "
                             "sleeper %ld to %s", c.power_sleeper, rv_progress_where(power_path));
        n += power_path != NULL;
        if (hist_name)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the history (%s rows) "
                             "to %s", rv_progress_count((double)(res.steps / every + 1), n3,
                                                        sizeof n3), rv_progress_where(hist_name));
        rv_progress_summary(cli, t0, "wrote %s", list);
    }
    if (rc == RV_OK && stats) {
        double wall = rv_time_wall() - t0;
        fprintf(stderr, "track2d: %d DOFs, %ld steps, %.3f s wall, %.3g DOF*steps/s, "
                "at most %d contact/gap iterations in a step\n", m.n, res.steps,
                wall, (double)m.n * (double)res.steps / wall, res.max_iterations);
    }
done:
    rv_out_abort(&rec);
    rv_out_abort(&fo);
    rv_out_abort(&so);
    rv_out_abort(&po);
    t2_signals_free(&h.sig);
    t2_power_free(&h.pw);
    if (hist_path)
        rv_out_abort(&h.out);
    free(h.row);
    free(h.t);
    free(h.F);
    t2_result_free(&res);
    t2_model_free(&m);
    t2_case_free(&c);
    rv_tree_free(&tree);
    return rc;
}

int main(int argc, char **argv)
{
    rv_cli cli;
    rv_err e;
    const char *hist = NULL, *every_s = NULL, *forces = NULL, *signals = NULL, *power = NULL;
    int list_keys = 0, stats = 0, rc, no_record = 0;
    long every = 1;
    const rv_cli_opt extra[] = {{"history", 1, &hist, NULL},
                                {"history-every", 1, &every_s, NULL},
                                {"forces", 1, &forces, NULL},
                                {"signals", 1, &signals, NULL},
                                {"power", 1, &power, NULL},
                                {"list-keys", 0, NULL, &list_keys},
                                {"stats", 0, NULL, &stats},
                                {NULL, 0, NULL, NULL}};
    rv_err_clear(&e);
    rc = rv_cli_parse(&cli, "track2d", argc, argv, extra, &e);
    if (rc == RV_OK && every_s)
        rc = rv_cli_whole("--history-every", every_s, 1, LONG_MAX, &every, &e);
    /* Two outputs under one name: the second rename would silently win, and
       on stdout the two tables would be interleaved; an output on the case
       file would overwrite the input. */
    if (rc == RV_OK) {
        /* One output at most on stdout.  The load record goes there unless
           -o names a file, or --history - or --forces - takes stdout (then,
           without -o, no load record is written: track2d --forces - |
           ground3d). */
        const char *const opt[4] = {"--history", "--forces", "--signals", "--power"};
        const char *const val[4] = {hist, forces, signals, power};
        int to_stdout = -1, k;
        for (k = 0; k < 4 && rc == RV_OK; k++) {
            if (!val[k] || strcmp(val[k], "-") != 0)
                continue;
            if (to_stdout >= 0)
                rc = rv_fail(&e, RV_EUSAGE, "%s - and %s - cannot both go to stdout: "
                             "give one of them a file", opt[to_stdout], opt[k]);
            to_stdout = k;
        }
        if (rc == RV_OK && to_stdout >= 0 && cli.output && strcmp(cli.output, "-") == 0)
            rc = rv_fail(&e, RV_EUSAGE, "-o - and %s - cannot both go to stdout: give "
                         "one of them a file", opt[to_stdout]);
        else if (rc == RV_OK && to_stdout >= 0 && !cli.output)
            no_record = 1;
    }
    if (rc == RV_OK && cli.n_positional == 1) {
        const rv_file_use names[] = {{cli.positional[0], "the case file", 0},
                                     {cli.output, "-o", 1},
                                     {hist, "--history", 1},
                                     {forces, "--forces", 1},
                                     {signals, "--signals", 1},
                                     {power, "--power", 1}};
        rc = rv_out_check_names(names, 6, &e);
    }
    if (rc == RV_OK && rv_cli_info(&cli, "track2d", usage)) {
        /* printed */
    } else if (rc == RV_OK && list_keys) {
        rc = rv_case_write_docs(t2_case_schema(), stdout);
        if (rc != RV_OK)
            rc = rv_fail(&e, rc, "stdout: write error: %s", strerror(errno));
    } else if (rc == RV_OK && cli.n_positional != 1) {
        rc = rv_fail(&e, RV_EUSAGE, "expected one CASE file (see --help)");
    } else if (rc == RV_OK) {
        rc = run(&cli, hist, forces, signals, power, every, stats, no_record, &e);
    }
    rc = rv_cli_exit(&cli, "track2d", rc, &e);
    return rc;
}
