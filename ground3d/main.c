/*
 * ground3d — the layered-ground stage: the whole passage of a forces
 * record (or one sleeper's load record) on a horizontally layered
 * viscoelastic half-space; writes the PPV table of ground2d (SPEC §5, §9).
 */
#define _GNU_SOURCE   /* fopencookie */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "g3_ground.h"
#include "g3_passage.h"
#include "g3_response.h"
#include "rv_cli.h"
#include "rv_progress.h"
#include "rv_fft.h"
#include "rv_fmt.h"
#include "rv_out.h"
#include "rv_time.h"

static const char usage[] =
    "usage: ground3d CASE [options] < RECORD\n"
    "\n"
    "Puts the support forces of a track2d forces record - every sleeper, the\n"
    "whole passage, extended beyond the modelled track so the train comes from\n"
    "far away - on the layered half-space of CASE's ground section, and writes\n"
    "the PPV table of the surface receivers beside the track (ground.receivers,\n"
    "at ground.receiver_y along it).  A load record (one sleeper's force) is\n"
    "applied at its sleeper alone.\n"
    "\n"
    "The ground takes the change of each force from the record's first row,\n"
    "F(t) - F(t0): it is at rest under F(t0), and the last row's change stays\n"
    "applied after it.  A load record written by hand needs only the lines\n"
    "\"# format: railvib-load 1\" and \"t_s<TAB>force_N\", then evenly spaced\n"
    "rows (docs/records.md); without spacing_m it takes the case's\n"
    "track.spacing.  The record's support_k_N_m is the stiffness used (it made\n"
    "the load): a case that writes another track.support.k is refused.\n"
    "\n"
    "  track2d CASE --forces - | ground3d CASE > ppv.tsv\n"
    "\n"
    "Method: surface Green's functions of the layers by the stiffness-matrix\n"
    "method in the frequency-wavenumber domain, superposed over every rail seat\n"
    "(docs/ground3d.md).  Unlike ground2d's plane section, the waves spread in\n"
    "3D, so PPV falls with distance as beside real lines.\n"
    "\n"
    "options:\n"
    "  --load FILE         read the record from FILE (default: stdin)\n"
    "  --set PATH=VALUE    override a case value (repeatable)\n"
    "  -o, --output FILE   write the PPV table to FILE (default: stdout)\n"
    "  --history FILE      receiver velocities as TSV (t_s, vz_<d>, vx_<d>, vy_<d>)\n"
    "  --surface FILE      PPV across the track (distance_m, ppv_mm_s)\n"
    "  --list-keys         print the ground keys with defaults (Markdown)\n"
    "  --stats             print frequencies, wavenumbers and time on stderr\n"
    "  --unit-response FILE RECORD...\n"
    "                      compute the Green's functions once for the runs of\n"
    "                      these records (on CASE's ground) and write them to FILE\n"
    "  --response FILE     use the Green's functions of FILE instead of\n"
    "                      computing them (its f_max and step are imposed)\n"
    "  --no-follow, --lock FILE, --progress, --no-progress, -q, --help, --version\n"
    "\n"
    "exit codes: 0 ok, 2 usage, 3 invalid input, 4 I/O, 5 numerical failure\n";

typedef struct opts {
    const char *load, *history, *surface, *unit_response, *response;
    int list_keys, stats;
} opts;

/* The modelled sleepers this near the rail ends carry the passage
   pattern, not their own forces: track2d's default solver.end_margin,
   where the finite rail's free ends bend it otherwise. */
#define END_MARGIN_M 3.0

/* A pipe after its first line was read: the line given back, then the
   rest as it comes (a record of millions of rows is not held twice). */
typedef struct replay {
    const char *head;
    size_t len, pos;
    FILE *rest;
} replay;

static ssize_t replay_read(void *cookie, char *buf, size_t size)
{
    replay *r = cookie;
    size_t got;
    if (r->pos < r->len) {
        got = r->len - r->pos < size ? r->len - r->pos : size;
        memcpy(buf, r->head + r->pos, got);
        r->pos += got;
        return (ssize_t)got;
    }
    got = fread(buf, 1, size, r->rest);
    return got == 0 && ferror(r->rest) ? -1 : (ssize_t)got;
}

/* A run's inputs and results, freed by session_free. */
typedef struct session {
    rv_tree *tree;
    rv_ground g;
    rv_forces forces;
    rv_load load;
    int kind;             /* RV_RECORD_FORCES or RV_RECORD_LOAD */
    g3_layer *g3;
    char *key;            /* g3_ground_key */
    g3_response resp;     /* --response */
    int have_resp;
    double subgrade_E, support_k;
    g3_passage pass;
    g3_point *pts;
    size_t n_rec, n_surf;
    g3_result res;
} session;

static void session_free(session *x)
{
    g3_result_free(&x->res);
    g3_passage_free(&x->pass);
    free(x->pts);
    free(x->g3);
    free(x->key);
    g3_response_free(&x->resp);
    rv_forces_free(&x->forces);
    rv_load_free(&x->load);
    rv_ground_free(&x->g);
    rv_tree_free(&x->tree);
}

/* The record of path (NULL or "-": stdin) into x. */
static int read_record(const char *path, session *x, rv_err *e)
{
    const char *name = path && strcmp(path, "-") != 0 ? path : "stdin";
    FILE *f = stdin, *m = NULL;
    char *head = NULL, first[128];
    size_t cap = 0;
    replay rp;
    int rc = RV_OK;
    if (path && strcmp(path, "-") != 0 && !(f = fopen(path, "rb")))
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    if (f == stdin && isatty(STDIN_FILENO))
        return rv_fail(e, RV_EUSAGE, "no record: pipe one in (track2d CASE --forces - | "
                       "ground3d CASE) or give --load FILE");
    /* Its first line says which record it is.  A file is read where it
       lies, once the line is seen; a pipe's first line cannot be given
       back, so the reader gets it replayed ahead of the rest. */
    if (fseek(f, 0, SEEK_CUR) == 0) {
        if (!fgets(first, sizeof first, f))
            first[0] = '\0';
        first[strcspn(first, "\n")] = '\0';
        if (fseek(f, 0, SEEK_SET) != 0)
            rc = rv_fail(e, RV_EIO, "%s: cannot read it again from its start", name);
        m = f;
    } else {
        ssize_t got;
        cookie_io_functions_t io = {replay_read, NULL, NULL, NULL};
        errno = 0;
        got = getline(&head, &cap, f);
        if (got < 0 && ferror(f))
            rc = rv_fail(e, RV_EIO, "%s: read error: %s", name, strerror(errno));
        rp.head = head;
        rp.len = got > 0 ? (size_t)got : 0;
        rp.pos = 0;
        rp.rest = f;
        /* At end of input getline leaves the buffer's contents undefined. */
        if (rp.len > 0) {
            const char *nl = memchr(head, '\n', rp.len);
            size_t n = nl ? (size_t)(nl - head) : rp.len;
            snprintf(first, sizeof first, "%.*s", (int)(n < sizeof first ? n : sizeof first),
                     head);
        } else {
            first[0] = '\0';
        }
        if (rc == RV_OK && !(m = fopencookie(&rp, "r", io)))
            rc = rv_fail(e, RV_EIO, "out of memory");
    }
    if (rc == RV_OK && (x->kind = rv_record_kind(first)) == RV_RECORD_UNKNOWN)
        rc = rv_fail(e, RV_EINPUT, "%s:1: not a forces record (\"# format: %s %d\", from "
                     "track2d --forces) nor a load record (\"# format: %s %d\")", name,
                     RV_FORCES_FORMAT, RV_FORCES_VERSION, RV_LOAD_FORMAT, RV_LOAD_VERSION);
    if (rc == RV_OK)
        rc = x->kind == RV_RECORD_FORCES
                 ? rv_forces_read(m, name, &x->forces, e)
                 : rv_load_read_at(m, name, g3_load_step(&x->g), &x->load, e);
    if (m && m != f)
        fclose(m);
    if (f != stdin)
        fclose(f);
    free(head);
    return rc;
}

/* The record's support stiffness is the run's (it describes the track
   that made the load); a case that writes another would silently
   describe another track (strict: refused).  A load record without
   spacing_m takes the case's. */
static int check_record(int strict, session *x, const char *name, rv_err *e)
{
    double k;
    int rc;
    if (x->kind == RV_RECORD_FORCES) {
        k = x->forces.h.support_k_N_m;
        rc = strict ? rv_record_check_support_k(x->tree, x->g.support_k, k, name, e) : RV_OK;
    } else {
        k = x->load.h.support_k_N_m;
        rc = rv_load_take_case(&x->load, x->tree, x->g.support_k, strict, name, e);
    }
    x->support_k = k > 0.0 ? k : x->g.support_k;
    return rc;
}

/* The layers under the record's support stiffness, and their key. */
static int build_ground(session *x, rv_err *e)
{
    int rc = g3_ground_layers(&x->g, x->tree, x->support_k, &x->g3, &x->subgrade_E, e);
    if (rc == RV_OK)
        rc = g3_ground_key(&x->g, x->g3, x->g.layers.n, &x->key, e);
    return rc;
}

static double slowest_shear(const session *x)
{
    return g3_ground_slowest(x->g3, x->g.layers.n);
}

/* Receivers, then the surface points (if wanted). */
static int build_points(session *x, int surface, rv_err *e)
{
    double xmax = x->g.receivers.v[x->g.receivers.n - 1];
    double extent = isnan(x->g.surface_extent) ? 2.0 * xmax : x->g.surface_extent;
    size_t i;
    x->n_rec = x->g.receivers.n;
    x->n_surf = surface ? (size_t)floor(extent / x->g.surface_spacing + 1e-9) : 0;
    x->pts = malloc((x->n_rec + x->n_surf + 1) * sizeof *x->pts);
    if (!x->pts)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < x->n_rec; i++) {
        x->pts[i].x = x->g.receivers.v[i];
        x->pts[i].y = x->pass.receiver_y;
    }
    for (i = 0; i < x->n_surf; i++) {
        x->pts[x->n_rec + i].x = x->g.surface_spacing * (double)(i + 1);
        x->pts[x->n_rec + i].y = x->pass.receiver_y;
    }
    return RV_OK;
}

/* Peak of the vector velocity and of its components (m/s) of point j over
   the first n samples. */
static void peaks(const g3_result *r, size_t j, size_t n, double *pv, double *pz, double *px)
{
    const double *vz = r->vz + j * r->n_t, *vx = r->vx + j * r->n_t, *vy = r->vy + j * r->n_t;
    size_t k;
    *pv = *pz = *px = 0.0;
    for (k = 0; k < n; k++) {
        double m = sqrt(vz[k] * vz[k] + vx[k] * vx[k] + vy[k] * vy[k]);
        *pv = fmax(*pv, m);
        *pz = fmax(*pz, fabs(vz[k]));
        *px = fmax(*px, fabs(vx[k]));
    }
}

static size_t samples(const session *x)
{
    size_t n = (size_t)ceil(x->pass.duration / x->res.dt);
    return n < x->res.n_t ? n : x->res.n_t;
}

/* RV_ENUM, naming the point, the component and the time, if a velocity
   is not finite (an overflow on the way): no table of inf or nan. */
static int check_finite(const session *x, rv_err *e)
{
    size_t j, k, c, n = samples(x);
    for (j = 0; j < x->n_rec + x->n_surf; j++)
        for (c = 0; c < 3; c++) {
            const double *v = (c == 0 ? x->res.vz : c == 1 ? x->res.vx : x->res.vy) +
                              j * x->res.n_t;
            for (k = 0; k < n; k++)
                if (!isfinite(v[k]))
                    return rv_fail(e, RV_ENUM, "the %s velocity %s %g m is %g at t = %.6g "
                                   "s: the computation overflowed double precision (the "
                                   "record's peak force is %.3g N; is it scaled, or in "
                                   "another unit than N?)", c == 0 ? "vertical" :
                                   c == 1 ? "across-track" : "along-track",
                                   j < x->n_rec ? "at the receiver at" : "at the surface "
                                   "point at", x->pts[j].x, v[k],
                                   x->pass.t_start + (double)k * x->res.dt,
                                   x->pass.peak_force);
        }
    return RV_OK;
}

static int write_table(FILE *f, const session *x, rv_err *e)
{
    size_t j, n = samples(x);
    double pv0 = 0.0;
    fprintf(f, "# format: railvib-ppv 1\n");
    fprintf(f, "# case: %s\n", x->g.name);
    fprintf(f, "# method: layered half-space (3D), the whole passage\n");
    fprintf(f, "# record: %s\n", x->kind == RV_RECORD_FORCES ? "forces" : "load");
    rv_record_header_num(f, "peak_force_N", x->pass.peak_force);
    rv_record_header_num(f, "support_k_N_m", x->support_k);
    if (!isnan(x->subgrade_E))
        rv_record_header_num(f, "subgrade_E_Pa", x->subgrade_E);
    rv_record_header_num(f, "receiver_y_m", x->pass.receiver_y);
    fprintf(f, "# sleepers_loaded: %ld\n", x->pass.sleepers_total);
    fprintf(f, "# cars: %zu\n", x->pass.repeats);
    if (x->have_resp)
        fprintf(f, "# green_functions: %016llx\n", g3_response_hash(&x->resp));
    else
        fputs("# green_functions: computed\n", f);
    rv_record_header_num(f, "dt_s", x->res.dt);
    rv_record_header_num(f, "duration_s", (double)n * x->res.dt);
    rv_record_header_num(f, "max_frequency_Hz", x->pass.f_max);
    fputs("distance_m\tppv_mm_s\tppv_z_mm_s\tppv_x_mm_s\tf_dom_Hz\tar\n", f);
    for (j = 0; j < x->n_rec; j++) {
        double pv, pz, px, f_dom = NAN;
        int rc;
        peaks(&x->res, j, n, &pv, &pz, &px);
        if ((rc = rv_spectrum_stats(x->res.vz + j * x->res.n_t, n, x->res.dt, 0.5, &f_dom,
                                    NULL, e)))
            return rc;
        if (j == 0)
            pv0 = pv;
        {
            const double row[6] = {x->pts[j].x, 1e3 * pv, 1e3 * pz, 1e3 * px, f_dom,
                                   pv0 > 0.0 ? pv / pv0 : NAN};
            rv_record_row(f, row, 6);
        }
    }
    return RV_OK;
}

static void write_history(FILE *f, const session *x)
{
    size_t j, k, n = samples(x);
    char buf[RV_FMT_NUM];
    fputs("t_s", f);
    for (j = 0; j < x->n_rec; j++)
        fprintf(f, "\tvz_%g\tvx_%g\tvy_%g", x->pts[j].x, x->pts[j].x, x->pts[j].x);
    fputc('\n', f);
    for (k = 0; k < n; k++) {
        fputs(rv_fmt_num(x->pass.t_start + (double)k * x->res.dt, buf), f);
        for (j = 0; j < x->n_rec; j++) {
            const size_t i = j * x->res.n_t + k;
            fprintf(f, "\t%s", rv_fmt_num(x->res.vz[i], buf));
            fprintf(f, "\t%s", rv_fmt_num(x->res.vx[i], buf));
            fprintf(f, "\t%s", rv_fmt_num(x->res.vy[i], buf));
        }
        fputc('\n', f);
    }
}

static void write_surface(FILE *f, const session *x)
{
    size_t j, n = samples(x);
    fputs("distance_m\tppv_mm_s\n", f);
    for (j = 0; j < x->n_surf; j++) {
        double pv, pz, px;
        peaks(&x->res, x->n_rec + j, n, &pv, &pz, &px);
        {
            const double row[2] = {x->pts[x->n_rec + j].x, 1e3 * pv};
            rv_record_row(f, row, 2);
        }
    }
}

enum { OUT_TABLE, OUT_HISTORY, OUT_SURFACE, N_OUT };

/* The case and the record of path (NULL, "-": stdin) into x, and its
   ground.  strict: the record's support stiffness must be the case's. */
static int open_session(rv_cli *cli, const char *path, int strict, session *x, rv_err *e)
{
    const char *name = path && strcmp(path, "-") != 0 ? path : "stdin";
    int rc;
    if ((rc = rv_cli_load_case(cli, cli->positional[0], &x->tree, e)) ||
        (rc = rv_ground_load(x->tree, &x->g, e)) || (rc = read_record(path, x, e)) ||
        (rc = check_record(strict, x, name, e)) || (rc = build_ground(x, e)))
        return rc;
    if (x->kind == RV_RECORD_LOAD) {
        char msg[512];
        if (rv_load_header_check(&x->load, name, msg, sizeof msg))
            rv_cli_warn(cli, "%s", msg);
    }
    return RV_OK;
}

/* The loads of x's record and the points (surface: the profile too). */
static int set_up(rv_cli *cli, const char *name, int surface, session *x, rv_err *e)
{
    int rc = x->kind == RV_RECORD_FORCES
                 ? g3_passage_forces(&x->g, &x->forces, END_MARGIN_M, slowest_shear(x), name,
                                     x->g.receivers.v, x->g.receivers.n, &x->pass, e)
                 : g3_passage_load(&x->g, &x->load, slowest_shear(x), name, x->g.receivers.v,
                                   x->g.receivers.n, &x->pass, e);
    if (rc || (rc = build_points(x, surface, e)))
        return rc;
    if (x->kind == RV_RECORD_FORCES && x->pass.reference < 0)
        rv_cli_warn(cli, "%s: no sleeper's whole passage is in the record (the car starts "
                    "or ends too near the voids): only the modelled sleepers are loaded, "
                    "so the train appears and stops there; lengthen solver.approach and "
                    "solver.run_out", name);
    return RV_OK;
}

static void fill_problem(const session *x, g3_problem *p)
{
    memset(p, 0, sizeof *p);
    p->layers = x->g3;
    p->n_layers = x->g.layers.n;
    p->src = x->pass.src;
    p->n_src = x->pass.n_src;
    p->loads = x->pass.loads;
    p->n_loads = x->pass.n_loads;
    p->n_t = x->pass.n_t;
    p->dt = x->pass.dt;
    p->duration = x->pass.duration;
    p->rec = x->pts;
    p->n_rec = x->n_rec + x->n_surf;
    p->f_max = x->pass.f_max;
    p->sigma = x->g.spec_decay;
    p->k_factor = x->g.spec_k_factor;
    p->points_per_wavelength = x->g.spec_ppw;
    p->extinction = x->g.spec_extinction;
    p->repeats = x->pass.repeats;
    p->repeat_delay = x->pass.repeat_delay;
    p->rates = 1;
    /* Output at 1/(16 f_max) or finer: a peak between samples is missed by
       at most (π/16)²/2 = 2 % (at f_max; less below it). */
    p->oversample = 1;
    while (x->pass.dt / (double)p->oversample > 1.0 / (16.0 * x->pass.f_max) &&
           p->oversample < 64)
        p->oversample *= 2;
    p->bank = x->have_resp ? &x->resp.bank : NULL;
}

/*
 * --unit-response FILE RECORD...: the Green's functions of the window that
 * holds every record's run on CASE's ground.  Two passes: the records' own
 * band limits give the response's f_max (the highest), which fixes the
 * common step; then each run's window on that step (at its own band limit,
 * which it keeps when it uses the response, and at the highest) is merged
 * (one step, the longest FFT, the widest range of distances) and the bank
 * computed once.
 */
static int make_response(rv_cli *cli, const opts *o, rv_err *e)
{
    size_t n_rec = cli->n_positional - 1, i;
    double f_common = 0.0, t0 = rv_time_wall(), *f_own = NULL;
    session *xs = NULL;
    g3_window w;
    g3_response resp;
    g3_problem p;
    rv_out out;
    int rc = RV_OK, pass;
    memset(&w, 0, sizeof w);
    memset(&resp, 0, sizeof resp);
    memset(&out, 0, sizeof out);
    if (o->load || o->response || o->history || o->surface || cli->output)
        return rv_fail(e, RV_EUSAGE, "--unit-response writes only its FILE: leave out "
                       "--load, --response, -o, --history and --surface");
    if (n_rec == 0)
        return rv_fail(e, RV_EUSAGE, "--unit-response FILE needs the records of the runs "
                       "it is for: ground3d CASE --unit-response FILE RECORD...");
    for (i = 0; i < n_rec; i++) {
        const rv_file_use names[] = {{cli->positional[1 + i], "a record", 0},
                                     {o->unit_response, "--unit-response", 1}};
        if (strcmp(cli->positional[1 + i], "-") == 0)
            return rv_fail(e, RV_EUSAGE, "--unit-response reads its records from files, "
                           "not stdin");
        if ((rc = rv_out_check_names(names, 2, e)))
            return rc;
    }
    /* The records are read once and kept for both passes. */
    f_own = calloc(n_rec, sizeof *f_own);
    xs = calloc(n_rec, sizeof *xs);
    if (!f_own || !xs) {
        free(f_own);
        free(xs);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (pass = 0; pass < 2 && rc == RV_OK; pass++)
        for (i = 0; i < n_rec && rc == RV_OK; i++) {
            const char *name = cli->positional[1 + i];
            session *x = &xs[i];
            if (pass == 0) {
                if ((rc = open_session(cli, name, 0, x, e)) == RV_OK && i > 0 &&
                    strcmp(xs[0].key, x->key) != 0)
                    rc = rv_fail(e, RV_EINPUT, "%s: this record's run stands on another "
                                 "ground than %s's (its support stiffness sets the subgrade "
                                 "modulus): one unit response per ground", name,
                                 cli->positional[1]);
            } else {
                /* Again at the common band limit. */
                g3_passage_free(&x->pass);
                free(x->pts);
                x->pts = NULL;
                x->g.spec_max_frequency = f_common;
            }
            if (rc == RV_OK)
                rc = set_up(cli, name, 1, x, e);
            if (rc == RV_OK && pass == 0) {
                f_own[i] = x->pass.f_max;
                f_common = fmax(f_common, x->pass.f_max);
            }
            if (rc == RV_OK && pass == 1) {
                g3_window own, at_own;
                fill_problem(x, &p);
                rc = g3_field_window(&p, &own, e);
                /* The run itself will use its own band limit on this step:
                   its window's margin for the band-limit filter is longer. */
                p.f_max = f_own[i];
                if (rc == RV_OK && (rc = g3_field_window(&p, &at_own, e)) == RV_OK &&
                    at_own.n > own.n)
                    own.n = at_own.n;
                if (rc == RV_OK && i == 0) {
                    w = own;
                } else if (rc == RV_OK) {
                    if (fabs(own.dt - w.dt) > 1e-9 * w.dt)
                        rc = rv_fail(e, RV_EINPUT, "%s: its ground step is %.6g s, that of "
                                     "%s %.6g s (records of other time steps): one unit "
                                     "response per step", name, own.dt,
                                     cli->positional[1], w.dt);
                    w.n = own.n > w.n ? own.n : w.n;
                    w.r_min = fmin(w.r_min, own.r_min);
                    w.r_max = fmax(w.r_max, own.r_max);
                }
            }
        }
    if (rc == RV_OK) {
        /* The ground and its settings, from the first record's run. */
        fill_problem(&xs[0], &p);
        p.progress = cli->progress;
        if ((rc = g3_bank_compute(&p, &w, &resp.bank, e)) == RV_OK &&
            !(resp.key = strdup(xs[0].key)))
            rc = rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < n_rec; i++)
        session_free(&xs[i]);
    free(xs);
    if (rc == RV_OK)
        rc = rv_cli_open_output(cli, &out, o->unit_response, e);
    if (rc == RV_OK && (rc = g3_response_write(&resp, out.f, e)) == RV_OK &&
        (rc = rv_out_finish(&out, e)) == RV_OK)
        rc = rv_out_commit(&out, e);
    if (rc != RV_OK)
        rv_out_abort(&out);
    if (rc == RV_OK)
        rv_progress_summary(cli, t0, "wrote the unit response (%zu frequencies to %.4g Hz, "
                            "distances %.4g to %.4g m) for %zu record%s to %s",
                            resp.bank.n_freq, w.f_max, w.r_min, w.r_max, n_rec,
                            n_rec == 1 ? "" : "s", o->unit_response);
    if (rc == RV_OK && o->stats)
        fprintf(stderr, "ground3d: unit response for %zu record%s: %zu frequencies to %.4g Hz "
                "in %zu bands, window %.4g s, distances %.4g to %.4g m, %zu points; wall "
                "%.3f s\n", n_rec, n_rec == 1 ? "" : "s", resp.bank.n_freq, w.f_max, resp.bank.n_bands,
                (double)w.n * w.dt, w.r_min, w.r_max, resp.bank.n_total,
                rv_time_wall() - t0);
    free(f_own);
    g3_response_free(&resp);
    return rc;
}

/* --response FILE into x, checked against x's ground; the run then takes
   the response's step and window. */
static int use_response(const char *path, session *x, rv_err *e)
{
    FILE *f = fopen(path, "rb");
    int rc;
    if (!f)
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    rc = g3_response_read(f, path, &x->resp, e);
    fclose(f);
    if (rc)
        return rc;
    x->have_resp = 1;
    if (strcmp(x->resp.key, x->key) != 0)
        return rv_fail(e, RV_EINPUT, "%s: made for another ground or other ground.spectrum "
                       "settings than this run's: its layers, or the subgrade modulus that "
                       "follows the support stiffness over ground.depth (auto: the farthest "
                       "receiver + 15 m, so other receivers change it too); make it from "
                       "this case: ground3d CASE --unit-response FILE RECORD...", path);
    /* The run keeps its own band limit (at most the response's: the
       response is made at the highest of its records'), on the response's
       step. */
    x->g.spec_dt = x->resp.bank.w.dt;
    return RV_OK;
}

static int run(rv_cli *cli, const opts *o, rv_err *e)
{
    session x;
    rv_out out[N_OUT];
    const char *path[N_OUT];
    const char *name = o->load && strcmp(o->load, "-") != 0 ? o->load : "stdin";
    double t0 = rv_time_wall(), t_read = 0.0, t_pass = 0.0, t_out = 0.0;
    int rc, i;
    memset(&x, 0, sizeof x);
    memset(out, 0, sizeof out);
    path[OUT_TABLE] = cli->output;
    path[OUT_HISTORY] = o->history;
    path[OUT_SURFACE] = o->surface;
    if ((o->history && strcmp(o->history, "-") == 0) ||
        (o->surface && strcmp(o->surface, "-") == 0))
        return rv_fail(e, RV_EUSAGE, "only the PPV table goes to stdout: give --history "
                       "and --surface a file");
    {
        const rv_file_use names[] = {{cli->positional[0], "the case file", 0},
                                     {o->load, "--load", 0},
                                     {o->response, "--response", 0},
                                     {cli->output, "-o", 1},
                                     {o->history, "--history", 1},
                                     {o->surface, "--surface", 1}};
        if ((rc = rv_out_check_names(names, 6, e)))
            return rc;
    }
    if ((rc = open_session(cli, o->load, 1, &x, e)) ||
        (o->response && (rc = use_response(o->response, &x, e))))
        goto done;
    t_read = rv_time_wall() - t0;
    for (i = 0; i < N_OUT && rc == RV_OK; i++)
        if (i == OUT_TABLE || path[i])
            rc = rv_cli_open_output(cli, &out[i], path[i], e);
    if (rc || (rc = set_up(cli, name, o->surface != NULL, &x, e)))
        goto done;
    t_pass = rv_time_wall() - t0 - t_read;
    {
        g3_problem p;
        fill_problem(&x, &p);
        p.progress = cli->progress;
        if ((rc = g3_field_solve(&p, &x.res, e))) {
            if (x.have_resp)
                rv_err_prefix(e, "%s: ", o->response);
            goto done;
        }
    }
    if ((rc = check_finite(&x, e)))
        goto done;
    t_out = rv_time_wall();
    if ((rc = write_table(out[OUT_TABLE].f, &x, e)))
        goto done;
    if (out[OUT_HISTORY].f)
        write_history(out[OUT_HISTORY].f, &x);
    if (out[OUT_SURFACE].f)
        write_surface(out[OUT_SURFACE].f, &x);
    for (i = 0; i < N_OUT && rc == RV_OK; i++)
        if (out[i].f)
            rc = rv_out_finish(&out[i], e);
    for (i = 0; i < N_OUT && rc == RV_OK; i++)
        if (out[i].f || out[i].tmp || out[i].path)
            rc = rv_out_commit(&out[i], e);
    if (rc == RV_OK) {
        /* What was written where, and how: the last line a user reads. */
        char list[3 * 4200];
        rv_progress_ppv_outputs(list, sizeof list, x.n_rec, cli->output, o->history,
                                o->surface, x.n_surf);
        rv_progress_summary(cli, t0, "wrote %s (%zu sources, %zu frequencies to %.4g Hz%s%s)",
                            list, x.pass.n_src, x.res.n_freq, x.pass.f_max,
                            x.have_resp ? ", Green's functions from " : "",
                            x.have_resp ? o->response : "");
    }
    if (rc == RV_OK && o->stats) {
        fprintf(stderr, "ground3d: %zu sources (%ld sleepers, %zu histories), %zu points, "
                "%zu frequencies to %.4g Hz in %zu bands, %.3g wavenumbers and %.3g "
                "distances a frequency\n", x.pass.n_src, x.pass.sleepers_total,
                x.pass.n_loads, x.n_rec + x.n_surf, x.res.n_freq, x.pass.f_max,
                x.res.n_bands,
                x.res.n_freq ? (double)x.res.n_k_total / (double)x.res.n_freq : 0.0,
                x.res.n_freq ? (double)x.res.n_r_total / (double)x.res.n_freq : 0.0);
        fprintf(stderr, "ground3d: wall %.3f s: reading %.3f, loads %.3f, Green's functions%s "
                "%.3f, superposition %.3f, inverse transforms %.3f, output %.3f\n",
                rv_time_wall() - t0, t_read, t_pass, x.have_resp ? " (from the response: "
                "load spectra only)" : "", x.res.t_green, x.res.t_sum,
                x.res.t_back, rv_time_wall() - t_out);
    }
done:
    if (rc != RV_OK)
        for (i = 0; i < N_OUT; i++)
            rv_out_abort(&out[i]);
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
                                {"list-keys", 0, NULL, &o.list_keys},
                                {"stats", 0, NULL, &o.stats},
                                {"unit-response", 1, &o.unit_response, NULL},
                                {"response", 1, &o.response, NULL},
                                {NULL, 0, NULL, NULL}};
    memset(&o, 0, sizeof o);
    rv_err_clear(&e);
    rc = rv_cli_parse(&cli, "ground3d", argc, argv, extra, &e);
    if (rc == RV_OK && rv_cli_info(&cli, "ground3d", usage)) {
        /* printed */
    } else if (rc == RV_OK && o.list_keys) {
        rc = rv_case_write_docs(rv_ground_schema(), stdout);
        if (rc != RV_OK)
            rc = rv_fail(&e, rc, "stdout: write error: %s", strerror(errno));
    } else if (rc == RV_OK && o.unit_response && cli.n_positional >= 1) {
        rc = make_response(&cli, &o, &e);
    } else if (rc == RV_OK && cli.n_positional != 1) {
        rc = rv_fail(&e, RV_EUSAGE, "expected one CASE file (see --help)");
    } else if (rc == RV_OK) {
        rc = run(&cli, &o, &e);
    }
    rc = rv_cli_exit(&cli, "ground3d", rc, &e);
    return rc;
}
