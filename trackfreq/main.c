/*
 * trackfreq — the periodic track in the frequency domain and the sound
 * power its sleepers radiate (Nielsen, "Acoustic optimization of railway
 * sleepers"; SPEC §9).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_cli.h"
#include "rv_out.h"
#include "rv_progress.h"
#include "rv_record.h"
#include "rv_time.h"
#include "tf_run.h"

static const char usage[] =
    "usage: trackfreq CASE [options]\n"
    "\n"
    "Computes the track of CASE in the frequency domain — one sleeper bay,\n"
    "periodic to infinity, with the wheelset standing above a sleeper or mid-span\n"
    "and the roughness pulled through the contact at the train's speed — and\n"
    "writes the sound power its sleeper radiates in one-third-octave bands,\n"
    "with the A-weighted total.\n"
    "\n"
    "options:\n"
    "  --set PATH=VALUE    override a case value (repeatable), e.g.\n"
    "                      --set track.fastener.k=\"200 MN/m\"\n"
    "  -o, --output FILE   write the sound power table to FILE (default: stdout)\n"
    "  --receptance FILE   write the rail's direct receptance at the wheel (and\n"
    "                      half a bay away, the sleeper's under the rail seat,\n"
    "                      and the contact force per metre of roughness) at\n"
    "                      trackfreq.frequency's frequencies\n"
    "  --sleeper FILE      write the sleeper's velocity along its length (the half\n"
    "                      from the track centre) in each band of the sound power\n"
    "  --list-keys         print every case key with its default (Markdown)\n"
    "  --no-follow         outputs replace a symbolic link (or FIFO) at their\n"
    "                      names instead of writing through it\n"
    "  -q, --quiet         no warnings, no closing summary line\n"
    "  --help, --version\n"
    "\n"
    "exit codes: 0 ok, 2 usage, 3 invalid input, 4 I/O, 5 numerical failure\n";

static const char *vibration_word(const tf_case *tf)
{
    return tf->vibration == TF_VIBRATION_SYMMETRIC ? "symmetric" : "antisymmetric";
}

static const char *position_word(const tf_case *tf)
{
    return tf->position == TF_AT_SLEEPER ? "sleeper" : "mid_span";
}

static void common_header(FILE *f, const char *format, const t2_case *t2, const tf_case *tf)
{
    fprintf(f, "# format: %s 1\n", format);
    fprintf(f, "# case: %s\n", t2->name);
    fprintf(f, "# vibration: %s\n", vibration_word(tf));
    fprintf(f, "# position: %s\n", position_word(tf));
    fprintf(f, "# design: %s\n", tf->design == TF_BIBLOC ? "bibloc" : "monobloc");
    fputs("# convention: e^{iωt}, downward positive; receptance = displacement / force\n", f);
}

static int write_receptance(rv_out *o, const t2_case *t2, const tf_case *tf,
                            const tf_result *r, rv_err *e)
{
    FILE *f = o->f;
    size_t k, seat = 0, j;
    /* The rail seat's node: the mesh's node at track.sleeper.rail_seat. */
    for (j = 0; j < r->sleeper_nodes; j++)
        if (fabs(r->sleeper_x[j] - t2->sleeper_seat) < 1e-9)
            seat = j;
    common_header(f, "railvib-receptance", t2, tf);
    fprintf(f, "# rows: %zu\n", r->n);
    fputs("f_Hz\tabs_m_N\tphase_rad\ttransfer_abs_m_N\ttransfer_phase_rad\tseat_abs_m_N\t"
          "contact_abs_N_m\n", f);
    for (k = 0; k < r->n; k++) {
        double row[7];
        row[0] = r->f[k];
        row[1] = cabs(r->direct[k]);
        row[2] = carg(r->direct[k]);
        row[3] = cabs(r->transfer[k]);
        row[4] = carg(r->transfer[k]);
        row[5] = cabs(r->sleeper[k * r->sleeper_nodes + seat]);
        row[6] = cabs(r->force[k]);
        rv_record_row(f, row, 7);
    }
    return rv_out_finish(o, e);
}

static int write_power(rv_out *o, const t2_case *t2, const tf_case *tf, const tf_power *pw,
                       rv_err *e)
{
    FILE *f = o->f;
    size_t b;
    common_header(f, "railvib-sleeper-power", t2, tf);
    rv_record_header_num(f, "speed_m_s", t2->speed);
    fprintf(f, "# roughness: %s\n", tf->roughness == TF_ROUGH_ISO3095 ? "iso3095" : "table");
    rv_record_header_num(f, "contact_patch_radius_m", pw->patch_radius);
    rv_record_header_num(f, "radiating_area_m2", pw->area);
    fputs("# W_ref = rho*c*A*<v^2> (the base's projected area, time and space averaged); "
          "W = sigma*W_ref by the Rayleigh integral over the base in a rigid baffle; the whole "
          "sleeper (two halves); Lw = 10*log10(W/1e-12 W)\n", f);
    rv_record_header_num(f, "Lw_A_dB", pw->Lw_A);
    rv_record_header_num(f, "Lw_ref_A_dB", pw->Lw_ref_A);
    fprintf(f, "# bands: %zu\n", pw->nb);
    fputs("f_c_Hz\tW_ref_W\tsigma\tW_W\tLw_dB\troughness_rms_m\tforce_rms_N\t"
          "rail_velocity_rms_m_s\tsleeper_velocity_rms_m_s\n", f);
    for (b = 0; b < pw->nb; b++) {
        const double row[9] = {pw->fc[b], pw->W_ref[b], pw->sigma[b], pw->W[b],
                               10.0 * log10(pw->W[b] / 1e-12), pw->r_rms[b], pw->F_rms[b],
                               pw->v_rail[b], pw->v_sleeper[b]};
        rv_record_row(f, row, 9);
    }
    return rv_out_finish(o, e);
}

/* The sleeper's velocity along its length, band by band: the half sleeper
   from the track centre out (the other half mirrors it, in phase or in
   antiphase with the vibration). */
static int write_sleeper(rv_out *o, const t2_case *t2, const tf_case *tf, const tf_power *pw,
                         rv_err *e)
{
    FILE *f = o->f;
    size_t b, j;
    common_header(f, "railvib-sleeper-velocity", t2, tf);
    rv_record_header_num(f, "speed_m_s", t2->speed);
    fputs("# the half sleeper, x from the track centre; v_rms the normal (vertical) velocity "
          "in the band under the case's roughness; the other half mirrors it\n", f);
    fprintf(f, "# bands: %zu\n", pw->nb);
    fprintf(f, "# nodes: %zu\n", pw->nodes);
    fprintf(f, "# rows: %zu\n", pw->nb * pw->nodes);
    fputs("f_c_Hz\tx_m\tv_rms_m_s\n", f);
    for (b = 0; b < pw->nb; b++)
        for (j = 0; j < pw->nodes; j++) {
            const double row[3] = {pw->fc[b], pw->x_along[j], pw->v_along[b * pw->nodes + j]};
            rv_record_row(f, row, 3);
        }
    return rv_out_finish(o, e);
}

/*
 * Warn about trackfreq keys the case's choices do not read: set in the case
 * (or by --set) rather than inherited from a base, they most likely mean a
 * forgotten damping, wheel or design choice.
 */
static void check_unread_keys(const rv_cli *cli, const rv_tree *tree, const tf_case *tf)
{
    static const struct {
        const char *path, *why;
    } rules[] = {
        {"trackfreq.pad.loss_factor", "is not read with trackfreq.pad.damping viscous (the "
                                      "pad's dashpot is track.fastener.c)"},
        {"trackfreq.bed.loss_factor", "is not read with trackfreq.bed.damping viscous (the "
                                      "bed's dashpot is track.support.c)"},
        {"trackfreq.wheel.modes", "is not read with trackfreq.wheel.model rigid: set "
                                  "wheel.model: modal"},
        {"trackfreq.bibloc", "is not read by a mono-bloc sleeper: set "
                             "trackfreq.sleeper.design: bibloc"},
        {"trackfreq.bed.centre_length", "is not read by a bi-bloc sleeper (its bar rests on "
                                        "no ballast)"},
        {"trackfreq.bed.centre_factor", "is not read by a bi-bloc sleeper (its bar rests on "
                                        "no ballast)"},
    };
    const int unread[] = {tf->pad_damping == TF_DAMPING_VISCOUS,
                          tf->bed_damping == TF_DAMPING_VISCOUS,
                          tf->wheel_model == TF_WHEEL_RIGID, tf->design == TF_MONOBLOC,
                          tf->design == TF_BIBLOC, tf->design == TF_BIBLOC};
    size_t i;
    for (i = 0; i < sizeof rules / sizeof rules[0]; i++) {
        if (unread[i])
            rv_cli_warn_node(cli, rv_tree_get(tree, rules[i].path), "%s %s", rules[i].path,
                             rules[i].why);
    }
}

static int run(rv_cli *cli, const char *receptance, const char *sleeper, rv_err *e)
{
    double t0 = rv_time_wall();
    rv_tree *tree = NULL;
    t2_case t2;
    tf_case tf;
    tf_result r;
    tf_power pw;
    rv_out po, ro, so;
    int rc;
    memset(&t2, 0, sizeof t2);
    memset(&tf, 0, sizeof tf);
    memset(&r, 0, sizeof r);
    memset(&pw, 0, sizeof pw);
    memset(&po, 0, sizeof po);
    memset(&ro, 0, sizeof ro);
    memset(&so, 0, sizeof so);
    if ((rc = rv_cli_load_case(cli, cli->positional[0], &tree, e)) ||
        (rc = t2_case_load(tree, &t2, e)) || (rc = tf_case_load(tree, &tf, e)))
        goto done;
    check_unread_keys(cli, tree, &tf);
    /* Outputs open before the work: a name that cannot be written fails now. */
    if ((rc = rv_cli_open_output(cli, &po, cli->output, e)) ||
        (receptance && (rc = rv_cli_open_output(cli, &ro, receptance, e))) ||
        (sleeper && (rc = rv_cli_open_output(cli, &so, sleeper, e))))
        goto done;
    if (receptance && (rc = tf_run(tree, &t2, &tf, &r, e)))
        goto done;
    if ((rc = tf_sound_power(tree, &t2, &tf, &pw, e)))
        goto done;
    if (receptance && (rc = write_receptance(&ro, &t2, &tf, &r, e)))
        goto done;
    if (sleeper && (rc = write_sleeper(&so, &t2, &tf, &pw, e)))
        goto done;
    if ((rc = write_power(&po, &t2, &tf, &pw, e)))
        goto done;
    if ((rc = rv_out_commit(&po, e)) || (receptance && (rc = rv_out_commit(&ro, e))) ||
        (sleeper && (rc = rv_out_commit(&so, e))))
        goto done;
    {
        char list[3 * 4200] = "";
        size_t n = 0, total = 1 + (receptance != NULL) + (sleeper != NULL);
        rv_progress_item(list, sizeof list, n, n + 1 == total,
                         "the sleeper's sound power (%zu bands, %.1f dB(A)) to %s", pw.nb,
                         pw.Lw_A, rv_progress_where(cli->output));
        n++;
        if (receptance)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the receptance (%zu "
                             "frequencies) to %s", r.n, rv_progress_where(receptance));
        if (receptance)
            n++;
        if (sleeper)
            rv_progress_item(list, sizeof list, n, n + 1 == total, "the velocity along the "
                             "sleeper (%zu nodes) to %s", pw.nodes, rv_progress_where(sleeper));
        rv_progress_summary(cli, t0, "wrote %s", list);
    }
done:
    rv_out_abort(&po);
    rv_out_abort(&ro);
    rv_out_abort(&so);
    tf_power_free(&pw);
    tf_result_free(&r);
    tf_case_free(&tf);
    t2_case_free(&t2);
    rv_tree_free(&tree);
    return rc;
}

int main(int argc, char **argv)
{
    rv_cli cli;
    rv_err e;
    const char *receptance = NULL, *sleeper = NULL;
    int list_keys = 0, rc;
    const rv_cli_opt extra[] = {{"receptance", 1, &receptance, NULL},
                                {"sleeper", 1, &sleeper, NULL},
                                {"list-keys", 0, NULL, &list_keys},
                                {NULL, 0, NULL, NULL}};
    rv_err_clear(&e);
    rc = rv_cli_parse(&cli, "trackfreq", argc, argv, extra, &e);
    if (rc == RV_OK && cli.n_positional == 1) {
        const rv_file_use names[] = {{cli.positional[0], "the case file", 0},
                                     {cli.output, "-o", 1},
                                     {receptance, "--receptance", 1},
                                 {sleeper, "--sleeper", 1}};
        rc = rv_out_check_names(names, 4, &e);
    }
    if (rc == RV_OK) {
        /* One output at most on stdout: the table's default is it. */
        const int to_stdout = (!cli.output || strcmp(cli.output, "-") == 0) +
                              (receptance && strcmp(receptance, "-") == 0) +
                              (sleeper && strcmp(sleeper, "-") == 0);
        if (to_stdout > 1)
            rc = rv_fail(&e, RV_EUSAGE, "only one of the sound power table (-o, stdout by "
                         "default), --receptance and --sleeper can go to stdout: give the "
                         "others files");
    }
    if (rc == RV_OK && rv_cli_info(&cli, "trackfreq", usage)) {
        /* printed */
    } else if (rc == RV_OK && list_keys) {
        rc = rv_case_write_docs(tf_case_schema(), stdout);
        if (rc != RV_OK)
            rc = rv_fail(&e, rc, "stdout: write error: %s", strerror(errno));
    } else if (rc == RV_OK && cli.n_positional != 1) {
        rc = rv_fail(&e, RV_EUSAGE, "expected one CASE file (see --help)");
    } else if (rc == RV_OK) {
        rc = run(&cli, receptance, sleeper, &e);
    }
    return rv_cli_exit(&cli, "trackfreq", rc, &e);
}
