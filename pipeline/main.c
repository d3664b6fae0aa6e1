/*
 * pipeline — sweeps over the two stages, regressions, tables and plots
 * (SPEC §4).  This build provides `pipeline fit`.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pl_table.h"
#include "rv_cli.h"
#include "rv_out.h"

static const char usage[] =
    "usage: pipeline fit FILE [-o OUT]\n"
    "\n"
    "Fits y = f(x) with the linear, quadratic, power, exponential and\n"
    "logarithmic models to a TSV whose header names columns x, y and,\n"
    "optionally, group (one fit per group), and writes one row per group and\n"
    "model: group model a b c r2 adj_r2 rmse n x_min x_max best se_a se_b se_c\n"
    "(NA where a coefficient is unused or a model cannot be fitted; best = 1\n"
    "on the model with the highest adjusted R^2).  FILE - reads stdin.\n"
    "\n"
    "options: -o/--output FILE, -q, --help, --version\n"
    "exit codes: 0 ok, 2 usage, 3 invalid input, 4 I/O\n";

static int fit_file(const rv_cli *cli, const char *path, rv_err *e)
{
    pl_groups gs;
    rv_out out;
    FILE *f = stdin;
    size_t i;
    int rc;
    if (strcmp(path, "-") != 0 && !(f = fopen(path, "rb")))
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
    rc = pl_groups_read(f, strcmp(path, "-") ? path : "stdin", &gs, e);
    if (f != stdin)
        fclose(f);
    if (rc)
        return rc;
    if ((rc = rv_out_open(&out, cli->output, e))) {
        pl_groups_free(&gs);
        return rc;
    }
    pl_table_header(out.f);
    for (i = 0; i < gs.n && rc == RV_OK; i++) {
        pl_fit fits[PL_N_MODELS];
        int m;
        rc = pl_fit_all(gs.g[i].x, gs.g[i].y, gs.g[i].n, fits, e);
        if (rc) {
            rv_err_prefix(e, "group \"%s\": ", gs.g[i].name);
            break;
        }
        for (m = 0; m < PL_N_MODELS; m++)
            if (!fits[m].ok)
                rv_cli_warn(cli, "group \"%s\": %s", gs.g[i].name, fits[m].why);
        pl_table_rows(out.f, gs.g[i].name, fits);
    }
    pl_groups_free(&gs);
    if (rc == RV_OK)
        return rv_out_commit(&out, e);
    rv_out_abort(&out);
    return rc;
}

int main(int argc, char **argv)
{
    rv_cli cli;
    rv_err e;
    int rc;
    rv_err_clear(&e);
    rc = rv_cli_parse(&cli, "pipeline", argc, argv, NULL, &e);
    if (rc == RV_OK && cli.help) {
        fputs(usage, stdout);
    } else if (rc == RV_OK && cli.version) {
        printf("pipeline (railvib) %s\n", RV_VERSION);
    } else if (rc == RV_OK && cli.n_positional == 2 &&
               strcmp(cli.positional[0], "fit") == 0) {
        rc = fit_file(&cli, cli.positional[1], &e);
    } else if (rc == RV_OK) {
        rc = rv_fail(&e, RV_EUSAGE, "expected: pipeline fit FILE (see --help)");
    }
    if (rc != RV_OK)
        rv_cli_report("pipeline", &e);
    rv_cli_free(&cli);
    return rc;
}
