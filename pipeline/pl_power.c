#include "pl_power.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pl_collect.h"
#include "rv_esc.h"
#include "rv_fmt.h"
#include "rv_power.h"

/* The layers in the record's column order (column 1 + k). */
static const struct {
    const char *name, *words, *what;
} layers[RV_POWER_FLOW_LAYERS] = {
    {"rail", "rail", "from the rail into the pad at the rail seat (pad force × rail velocity)"},
    {"sleeper_in", "sleeper input", "from the pad into the sleeper (pad force × sleeper "
                                    "velocity at the rail seat)"},
    {"sleeper_out", "sleeper output", "from the sleeper into its bed (bed forces × sleeper "
                                      "velocities, summed over its bottom points)"},
    {"ballast", "ballast", "from the bed into the ballast (bed force × "
                           "ballast-mass velocity)"},
    {"consumption", "consumption", "kept by the sleeper: its input less its output"},
};

/* The paper, as users read it named. */
#define PAPER "the composite-sleeper paper (Zhao, Gao & Li, \"Research on the Vibration " \
              "Characteristics of a Track's Structure Considering the Viscoelastic "      \
              "Properties of Recycled Composite Sleepers\", Appl. Sci. 2021)"

/* The conventions of the band powers (rv_power.h), in words. */
#define CONVENTIONS "one-third-octave bands (ISO 266, base-10 edges) of the whole "      \
                    "passage, from rest to rest: no window (rectangular), zero-padded, " \
                    "one-sided band power 2·Re(F_k·V_k*)/(n·M), which is ½·Re(F·V*) for " \
                    "a harmonic pair; bands and rest add up to the time-average power"

/* The bands of power-along: 16, 31.5, 63, 125 and 250 Hz (band indices
   10·log10 f_c), a curve each: an octave apart, few enough to tell apart. */
static const int along_bands[] = {12, 15, 18, 21, 24};
#define N_ALONG (sizeof along_bands / sizeof along_bands[0])

/* The report's difference tables show runs 2 .. this many beside run 1;
   power-flow.tsv has them all. */
#define DIFF_RUNS 8

char pl_power_signed_level(double P, double *level)
{
    if (!isfinite(P) || P == 0.0) {
        *level = NAN;
        return '0';
    }
    *level = rv_power_level(P);
    return P < 0.0 ? '-' : '+';
}

int pl_power_band(double f)
{
    return (int)floor(10.0 * log10(f) + 0.5);
}

void pl_power_band_add(int *bands, size_t *n, double f)
{
    int b = pl_power_band(f);
    size_t j;
    for (j = *n; j > 0 && bands[j - 1] > b; j--)
        ;
    if (j > 0 && bands[j - 1] == b)
        return;
    memmove(bands + j + 1, bands + j, (*n - j) * sizeof *bands);
    bands[j] = b;
    (*n)++;
}

void pl_power_band_name(int b, char *buf, size_t size)
{
    static const double mant[10] = {1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8};
    int d = b >= 0 ? b / 10 : -((-b + 9) / 10);
    snprintf(buf, size, "%g", mant[b - 10 * d] * pow(10.0, d));
}

/* The row of band b in record p, or -1. */
static long row_of(const rv_power_flow *p, int b)
{
    size_t i;
    for (i = 0; i < p->n; i++)
        if (pl_power_band(p->x[i * p->cols]) == b)
            return (long)i;
    return -1;
}

static void write_table(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                        FILE *out)
{
    size_t a, r, i, k;
    fputs("# The power flow through one sleeper's area of each run (track2d --power), band "
          "by band: the level of each layer's band power P, L = 10*log10(|P|/1e-12 W), dB re "
          "1 pW; the power flows of section 3.5 of " PAPER ".\n", out);
    fputs("# band powers: " CONVENTIONS "\n", out);
    fputs("# signs: a character per layer in the columns' order: + (P > 0), - (P < 0: the "
          "level is that of |P|; the consumption is negative in a band where the sleeper "
          "gives back more than it takes), 0 (P = 0: level NA)\n", out);
    fputs("run", out);
    for (a = 0; a < s->n_axes; a++)
        fprintf(out, "\t%s", s->axes[a].path);
    fputs("\tf_c_Hz", out);
    for (k = 0; k < RV_POWER_FLOW_LAYERS; k++)
        fprintf(out, "\tL_%s_dB", layers[k].name);
    fputs("\tsigns\n", out);
    for (r = 0; r < s->n_runs; r++) {
        const rv_power_flow *p = &pw[r];
        for (i = 0; has[r] && i < p->n; i++) {
            char signs[RV_POWER_FLOW_LAYERS + 1];
            fprintf(out, "%04zu", r + 1);
            pl_put_swept(out, s, r);
            pl_put_num(out, p->x[i * p->cols]);
            for (k = 0; k < RV_POWER_FLOW_LAYERS; k++) {
                double L;
                signs[k] = pl_power_signed_level(p->x[i * p->cols + 1 + k], &L);
                pl_put_num(out, L);
            }
            signs[k] = '\0';
            fprintf(out, "\t%s\n", signs);
        }
    }
}

/* The bands any run has, in order (indices; *n of them; malloc'd). */
static int all_bands(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                     int **bands, size_t *n, rv_err *e)
{
    size_t r, i, cap = 0;
    *bands = NULL;
    *n = 0;
    for (r = 0; r < s->n_runs; r++)
        cap += has[r] ? pw[r].n : 0;
    if (!(*bands = malloc((cap + 1) * sizeof **bands)))
        return rv_fail(e, RV_EIO, "out of memory");
    for (r = 0; r < s->n_runs; r++)
        for (i = 0; has[r] && i < pw[r].n; i++)
            pl_power_band_add(*bands, n, pw[r].x[i * pw[r].cols]);
    return RV_OK;
}

/* A level and its negative mark (1: P < 0) as two columns; NA, NA when
   there is no such band. */
static void put_level(FILE *d, double P, int there)
{
    double L;
    char sign = there ? pl_power_signed_level(P, &L) : '0';
    pl_put_num(d, there ? L : NAN);
    pl_put_num(d, there && !isnan(L) ? (double)(sign == '-') : NAN);
}

/* A figure's data file and labels (title, subtitle sub, stamp, the x
   label xl and the levels' y label); neither is left open on failure. */
static int open_figure(pl_batch *b, const char *base, const char *data, const char *sub,
                       const char *xl, FILE **d, FILE **l, rv_err *e)
{
    int rc;
    *d = *l = NULL;
    if ((rc = pl_batch_file(b, data, d, e)) || (rc = pl_fig_labels(b, base, sub, l, e))) {
        if (*d)
            pl_fig_close(b, d, NULL, e);
        return rc;
    }
    pl_fig_label(*l, "xlabel", xl);
    pl_fig_label(*l, "ylabel", "band power level [dB re 1e-12 W]");
    return RV_OK;
}

/* The figure of layer k: f_c_Hz, then per run with a record its level and
   negative mark. */
static int fig_layer(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                     size_t k, const int *bands, size_t nb, pl_batch *b, rv_err *e)
{
    char base[64], data[80], labn[96], sub[400], caption[1600], num[RV_FMT_NUM];
    size_t r, i, shown = 0;
    int neg = 0, rc;
    FILE *d = NULL, *l = NULL;
    snprintf(base, sizeof base, "power-%s", layers[k].name);
    snprintf(data, sizeof data, "%s.tsv", base);
    snprintf(labn, sizeof labn, "%s_labels.tsv", base);
    snprintf(sub, sizeof sub, "%c%s: band power %s", toupper((unsigned char)layers[k].words[0]),
             layers[k].words + 1, layers[k].what);
    if ((rc = open_figure(b, base, data, sub, "one-third-octave band centre frequency [Hz]", &d,
                          &l, e)))
        return rc;
    fputs("f_c_Hz", d);
    for (r = 0; r < s->n_runs; r++)
        if (has[r]) {
            char words[1200], leg[1300];
            pl_run_legend(s, r, -1, words, sizeof words);
            snprintf(leg, sizeof leg, "run %zu%s%s", r + 1, *words ? ": " : "", words);
            pl_fig_label(l, "series", leg);
            fprintf(d, "\tL_run%04zu_dB\tneg_run%04zu", r + 1, r + 1);
        }
    fputc('\n', d);
    for (i = 0; i < nb; i++) {
        double fc = NAN;
        for (r = 0; r < s->n_runs && isnan(fc); r++) {
            long at = has[r] ? row_of(&pw[r], bands[i]) : -1;
            if (at >= 0)
                fc = pw[r].x[(size_t)at * pw[r].cols];
        }
        fputs(rv_fmt_num(fc, num), d);
        for (r = 0; r < s->n_runs; r++)
            if (has[r]) {
                long at = row_of(&pw[r], bands[i]);
                double P = at >= 0 ? pw[r].x[(size_t)at * pw[r].cols + 1 + k] : NAN;
                put_level(d, P, at >= 0);
                shown += at >= 0 && isfinite(P) && P != 0.0;
                neg |= at >= 0 && P < 0.0;
            }
        fputc('\n', d);
    }
    if ((rc = pl_fig_close(b, &d, &l, e)))
        return rc;
    if (!shown) {
        const char *files[] = {data, labn};
        char why[200];
        snprintf(why, sizeof why, "no run has power through the %s layer (0 in every band%s)",
                 layers[k].name, k == 3 ? ": a spring support over rigid ground has no "
                                          "ballast mass" : "");
        return pl_fig_omit(b, base, files, 2, why, e);
    }
    snprintf(caption, sizeof caption, "%s, band by band, every run (%s; a ring: a band "
             "whose power is negative, drawn at the level of |P|)", sub, CONVENTIONS);
    {
        const char *args[] = {data, labn, base, neg ? "1" : "0"};
        return pl_fig_draw(b, "power.gp", args, 4, base, caption, e);
    }
}

void pl_power_panels(const pl_sweep *s, const unsigned char *has, size_t *drawn,
                     size_t *panels, size_t *more)
{
    size_t r;
    *panels = *more = 0;
    for (r = 0; r < s->n_runs; r++)
        if (has[r] && *panels < PL_POWER_PANELS)
            drawn[(*panels)++] = r;
        else if (has[r])
            (*more)++;
}

void pl_power_panel(const pl_sweep *s, size_t r, size_t q, FILE *d, FILE *l)
{
    char words[1200], title[1300];
    pl_run_legend(s, r, -1, words, sizeof words);
    snprintf(title, sizeof title, "run %zu%s%s", r + 1, *words ? ": " : "", words);
    pl_fig_label(l, "panel", title);
    /* gnuplot's index: blocks apart by two blank lines */
    if (q)
        fputs("\n\n", d);
}

/* The sleeper's output along it: a block per run drawn (the first
   PL_POWER_PANELS with a record), rows distance_m and per band of
   along_bands the record has its level and negative mark. */
static int fig_along(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                     pl_batch *b, rv_err *e)
{
    static const char base[] = "power-along", data[] = "power-along.tsv",
                      labn[] = "power-along_labels.tsv";
    const char *files[] = {data, labn};
    char caption[1600], sub[200], num[RV_FMT_NUM];
    size_t drawn[PL_POWER_PANELS], r, q, j, panels = 0, more = 0, curves = 0, widest = 0;
    int use[N_ALONG], rc;
    FILE *d = NULL, *l = NULL;
    pl_power_panels(s, has, drawn, &panels, &more);
    for (q = 0; q < panels; q++)
        if ((size_t)pw[drawn[q]].h.points > widest)
            widest = (size_t)pw[drawn[q]].h.points;
    /* The bands some run drawn has. */
    for (q = 0; q < N_ALONG; q++) {
        use[q] = 0;
        for (j = 0; j < panels; j++)
            use[q] |= row_of(&pw[drawn[j]], along_bands[q]) >= 0;
        curves += (size_t)use[q];
    }
    snprintf(sub, sizeof sub, "Sleeper output at each bed point, bands of 16 to 250 Hz");
    if ((rc = open_figure(b, base, data, sub, "distance from the track centre [m]", &d, &l, e)))
        return rc;
    fputs("distance_m", d);
    for (q = 0; q < N_ALONG; q++)
        if (use[q]) {
            char nom[32], leg[64];
            pl_power_band_name(along_bands[q], nom, sizeof nom);
            snprintf(leg, sizeof leg, "%s Hz", nom);
            pl_fig_label(l, "series", leg);
            fprintf(d, "\tL_%sHz_dB\tneg_%sHz", nom, nom);
        }
    fputc('\n', d);
    for (q = 0; q < panels; q++) {
        size_t k;
        r = drawn[q];
        pl_power_panel(s, r, q, d, l);
        for (j = 0; j < (size_t)pw[r].h.points; j++) {
            fputs(rv_fmt_num(pw[r].h.point_m[j], num), d);
            for (k = 0; k < N_ALONG; k++)
                if (use[k]) {
                    long at = row_of(&pw[r], along_bands[k]);
                    put_level(d, at >= 0 ? pw[r].x[(size_t)at * pw[r].cols + 1 +
                                                   RV_POWER_FLOW_LAYERS + j] : NAN,
                              at >= 0);
                }
            fputc('\n', d);
        }
    }
    if ((rc = pl_fig_close(b, &d, &l, e)))
        return rc;
    if (widest < 2)
        return pl_fig_omit(b, base, files, 2, "every run's sleeper has one bed point (a rigid "
                           "sleeper): no distribution along it", e);
    if (!curves)
        return pl_fig_omit(b, base, files, 2, "no run has a band of 16 to 250 Hz", e);
    snprintf(caption, sizeof caption, "Sleeper output at each of its bed points against the "
             "distance from the track centre, a panel per run%s, a curve per band of 16, "
             "31.5, 63, 125 and 250 Hz (a ring: negative power, drawn at the level of |P|)",
             more ? " (the first six; power-flow.tsv and each run's power.tsv have the rest)"
                  : "");
    {
        const char *args[] = {data, labn, base, "marks"};
        return pl_fig_draw(b, "power_along.gp", args, 4, base, caption, e);
    }
}

int pl_power_write(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                   pl_batch *b, rv_err *e)
{
    size_t r, k, any = 0, nb;
    int *bands = NULL, rc;
    FILE *t;
    for (r = 0; r < s->n_runs; r++)
        any += has[r];
    if (!any)
        return RV_OK;
    if ((rc = pl_batch_table(b, "power-flow.tsv", &t, e)))
        return rc;
    write_table(s, pw, has, t);
    if ((rc = all_bands(s, pw, has, &bands, &nb, e)))
        return rc;
    for (k = 0; rc == RV_OK && k < RV_POWER_FLOW_LAYERS; k++)
        rc = fig_layer(s, pw, has, k, bands, nb, b, e);
    free(bands);
    return rc == RV_OK ? fig_along(s, pw, has, b, e) : rc;
}

/* A level difference cell: L_r − L_ref, "*" when either band's power is
   negative (the levels are of |P|), "—" without both. */
static void diff_cell(const rv_power_flow *ref, long ra, const rv_power_flow *p, long pa,
                      size_t k, FILE *md)
{
    double Lr, Lp;
    char sr, sp;
    if (ra < 0 || pa < 0) {
        fputs(" — |", md);
        return;
    }
    sr = pl_power_signed_level(ref->x[(size_t)ra * ref->cols + 1 + k], &Lr);
    sp = pl_power_signed_level(p->x[(size_t)pa * p->cols + 1 + k], &Lp);
    if (isnan(Lr) || isnan(Lp))
        fputs(" — |", md);
    else
        fprintf(md, " %+.1f%s |", Lp - Lr, sr == '-' || sp == '-' ? "*" : "");
}

void pl_power_markdown(const pl_sweep *s, const rv_power_flow *pw, const unsigned char *has,
                       FILE *md)
{
    size_t r, k, i, ref = 0, shown = 0;
    while (ref < s->n_runs && !has[ref])
        ref++;
    fputs("\n## Power flow through the sleeper\n\n", md);
    fputs("The vibration power through five layers of one sleeper's area, band by band — the "
          "power flows of section 3.5 of " PAPER ". The layers: **rail**, the power from the "
          "rail into the pad at the rail seat (pad force × rail velocity); **sleeper input**, "
          "from the pad into the sleeper (pad force × sleeper velocity there); **sleeper "
          "output**, from the sleeper into its bed (bed forces × sleeper velocities, summed "
          "over its bottom points); **ballast**, from the bed into the ballast (the bed "
          "force × the ballast mass's velocity; 0 on a "
          "spring support over rigid ground); **consumption**, the input less the output, "
          "what the sleeper keeps. The band powers are of " CONVENTIONS
          ". Levels are L = 10·log10(|P|/1e-12 W), dB re 1 pW; a band power is a net "
          "flow and can be negative (the consumption, where the sleeper gives back more "
          "than it takes). The levels of every run and band are in power-flow.tsv.\n\n", md);
    if (ref == s->n_runs)
        return;
    fputs("Each run's time-average power over the passage, W:\n\n| run | values |", md);
    for (k = 0; k < RV_POWER_FLOW_LAYERS; k++)
        fprintf(md, " %s |", layers[k].words);
    fputs("\n|---|---|", md);
    for (k = 0; k < RV_POWER_FLOW_LAYERS; k++)
        fputs("---:|", md);
    fputc('\n', md);
    for (r = 0; r < s->n_runs; r++) {
        char words[2048];
        pl_run_legend(s, r, -1, words, sizeof words);
        fprintf(md, "| %zu | ", r + 1);
        rv_esc_markdown(md, *words ? words : "—");
        fputs(" |", md);
        for (k = 0; k < RV_POWER_FLOW_LAYERS; k++)
            if (has[r])
                fprintf(md, " %.3g |", pw[r].h.total_W[k]);
            else
                fputs(" — |", md);
        fputc('\n', md);
    }
    fprintf(md, "\nThe band levels of run %zu and the differences of the other runs from it "
            "(run − run %zu, dB; * where the band's power is negative in one of the two, "
            "the levels being of |P|; — where a run has no such band or a power of 0)%s.\n",
            ref + 1, ref + 1, ref ? " — run 1 has no power-flow record" : "");
    for (k = 0; k < RV_POWER_FLOW_LAYERS; k++) {
        const rv_power_flow *p0 = &pw[ref];
        fprintf(md, "\n%c%s:\n\n| band [Hz] | run %zu [dB] |",
                toupper((unsigned char)layers[k].words[0]), layers[k].words + 1, ref + 1);
        for (r = ref + 1, shown = 0; r < s->n_runs && shown < DIFF_RUNS - 1; r++, shown++)
            fprintf(md, " run %zu − run %zu |", r + 1, ref + 1);
        fputs("\n|---:|---:|", md);
        for (r = 0; r < shown; r++)
            fputs("---:|", md);
        fputc('\n', md);
        for (i = 0; i < p0->n; i++) {
            char nom[32];
            double L;
            char sign = pl_power_signed_level(p0->x[i * p0->cols + 1 + k], &L);
            int band = pl_power_band(p0->x[i * p0->cols]);
            pl_power_band_name(band, nom, sizeof nom);
            fprintf(md, "| %s |", nom);
            if (isnan(L))
                fputs(" — |", md);
            else
                fprintf(md, " %.1f%s |", L, sign == '-' ? "*" : "");
            for (r = ref + 1, shown = 0; r < s->n_runs && shown < DIFF_RUNS - 1; r++, shown++)
                diff_cell(p0, (long)i, &pw[r], has[r] ? row_of(&pw[r], band) : -1, k, md);
            fputc('\n', md);
        }
    }
    if (s->n_runs > ref + DIFF_RUNS)
        fprintf(md, "\nThe tables show runs %zu to %zu; power-flow.tsv has every run.\n",
                ref + 1, ref + DIFF_RUNS);
}
