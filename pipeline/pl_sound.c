#include "pl_sound.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pl_collect.h"
#include "pl_power.h"
#include "pl_table.h"
#include "rv_esc.h"
#include "rv_fmt.h"

/* The paper, as users read it named. */
#define PAPER "Nielsen, \"Acoustic optimization of railway sleepers\""

/* Points of a fitted curve in a figure. */
#define CURVE_POINTS 61

int pl_sound_kind(const char *line)
{
    static const char head[] = "# format: ";
    size_t n = sizeof head - 1;
    if (strncmp(line, "\xEF\xBB\xBF", 3) == 0)
        line += 3;
    if (strncmp(line, head, n) != 0)
        return 0;
    line += n;
    if (strncmp(line, PL_SOUND_FORMAT " ", strlen(PL_SOUND_FORMAT) + 1) == 0)
        return 1;
    if (strncmp(line, PL_RECEPTANCE_FORMAT " ", strlen(PL_RECEPTANCE_FORMAT) + 1) == 0)
        return 2;
    if (strncmp(line, PL_SLEEPER_FORMAT " ", strlen(PL_SLEEPER_FORMAT) + 1) == 0)
        return 3;
    return 0;
}

void pl_sound_free(pl_sound *p)
{
    if (!p)
        return;
    free(p->f_c);
    free(p->lw);
    free(p->force);
    free(p->f);
    free(p->rec_abs);
    free(p->rec_phase);
    free(p->al_f);
    free(p->al_x);
    free(p->al_v);
    memset(p, 0, sizeof *p);
}

/* A finite number filling the whole of text, into *v. */
static int number(const char *text, double *v)
{
    char *end;
    *v = strtod(text, &end);
    return end != text && *end == '\0' && isfinite(*v);
}

/*
 * Read the columns cols[0..nc) of a record's table by their names, each
 * into a new array of *n values; the `# key: value` header lines with the
 * keys of hk[0..nh) into hv (NaN when absent); with lines, each row's line
 * number into a new array (for a caller's own checks).  The other columns,
 * and those a later version adds, are skipped.
 */
static int read_columns(FILE *f, const char *path, const char *const *cols, size_t nc,
                        double **out, size_t *n, const char *const *hk, double *hv,
                        size_t nh, long **lines, rv_err *e)
{
    char *line = NULL, **fields = NULL;
    size_t cap = 0, fcap = 0, rows_cap = 0, k;
    long at[8], lineno = 0, len;
    int rc = RV_OK, header = 0;
    *n = 0;
    for (k = 0; k < nc; k++)
        out[k] = NULL;
    for (k = 0; k < nh; k++)
        hv[k] = NAN;
    if (lines)
        *lines = NULL;
    while (rc == RV_OK && (len = (long)getline(&line, &cap, f)) >= 0) {
        long nf, j;
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '#') {
            /* "# key: value"; a bare "#" has nothing after it to read */
            for (k = 0; line[1] == ' ' && k < nh; k++) {
                size_t kl = strlen(hk[k]);
                if (strncmp(line + 2, hk[k], kl) == 0 && strncmp(line + 2 + kl, ": ", 2) == 0 &&
                    !number(line + 4 + kl, &hv[k]))
                    rc = rv_fail(e, RV_EINPUT, "%s:%ld: # %s: is not a finite number", path,
                                 lineno, hk[k]);
            }
            continue;
        }
        if (!line[0])
            continue;
        if ((nf = pl_split_tabs(line, &fields, &fcap)) < 0) {
            rc = rv_fail(e, RV_EIO, "out of memory");
            break;
        }
        if (!header) {
            for (k = 0; k < nc; k++) {
                for (at[k] = -1, j = 0; j < nf && at[k] < 0; j++)
                    if (strcmp(fields[j], cols[k]) == 0)
                        at[k] = j;
                if (at[k] < 0)
                    rc = rv_fail(e, RV_EINPUT, "%s:%ld: no column %s", path, lineno, cols[k]);
            }
            header = 1;
            continue;
        }
        if (*n == rows_cap) {
            rows_cap = rows_cap ? 2 * rows_cap : 64;
            for (k = 0; k < nc; k++) {
                double *grown = realloc(out[k], rows_cap * sizeof *grown);
                if (!grown) {
                    rc = rv_fail(e, RV_EIO, "out of memory");
                    break;
                }
                out[k] = grown;
            }
            if (rc == RV_OK && lines) {
                long *grown = realloc(*lines, rows_cap * sizeof *grown);
                if (!grown)
                    rc = rv_fail(e, RV_EIO, "out of memory");
                else
                    *lines = grown;
            }
        }
        for (k = 0; rc == RV_OK && k < nc; k++)
            if (at[k] >= nf || !number(fields[at[k]], &out[k][*n]))
                rc = rv_fail(e, RV_EINPUT, "%s:%ld: %s is not a finite number (was the row "
                             "edited?)", path, lineno, cols[k]);
        if (rc == RV_OK && lines)
            (*lines)[*n] = lineno;
        if (rc == RV_OK)
            (*n)++;
    }
    free(line);
    free(fields);
    if (rc == RV_OK && (!header || !*n))
        rc = rv_fail(e, RV_EINPUT, "%s: no rows", path);
    for (k = 0; rc == RV_OK && k < nh; k++)
        if (isnan(hv[k]))
            rc = rv_fail(e, RV_EINPUT, "%s: no # %s: line", path, hk[k]);
    /* a record refused keeps nothing, not even its count */
    if (rc) {
        for (k = 0; k < nc; k++) {
            free(out[k]);
            out[k] = NULL;
        }
        if (lines) {
            free(*lines);
            *lines = NULL;
        }
        *n = 0;
    }
    return rc;
}

int pl_sound_read_power(FILE *f, const char *path, pl_sound *p, rv_err *e)
{
    static const char *const cols[] = {"f_c_Hz", "Lw_dB", "force_rms_N"};
    static const char *const keys[] = {"Lw_A_dB", "Lw_ref_A_dB"};
    double *v[3], h[2];
    int rc = read_columns(f, path, cols, 3, v, &p->n_bands, keys, h, 2, NULL, e);
    if (rc)
        return rc;
    p->f_c = v[0];
    p->lw = v[1];
    p->force = v[2];
    p->lw_a_dB = h[0];
    p->lw_ref_a_dB = h[1];
    return RV_OK;
}

int pl_sound_read_receptance(FILE *f, const char *path, pl_sound *p, rv_err *e)
{
    static const char *const cols[] = {"f_Hz", "abs_m_N", "phase_rad"};
    double *v[3];
    int rc = read_columns(f, path, cols, 3, v, &p->n_freq, NULL, NULL, 0, NULL, e);
    if (rc)
        return rc;
    p->f = v[0];
    p->rec_abs = v[1];
    p->rec_phase = v[2];
    return RV_OK;
}

/* Whether v is a whole number from lo to hi. */
static int whole(double v, double lo, double hi)
{
    return v >= lo && v <= hi && v == floor(v);
}

/* The order of a sleeper velocity record's rows (v[0] f_c, v[1] x, v[2]
   v_rms, n of them, row i at line lines[i]; h: bands, nodes, rows):
   whatever the figure and table take as a band's nodes is checked here. */
static int check_sleeper(const char *path, double *const *v, size_t n, const long *lines,
                         const double *h, rv_err *e)
{
    size_t i, nodes;
    if (!whole(h[0], 1, 1e6) || !whole(h[1], 1, 1e6) || h[2] != h[0] * h[1])
        return rv_fail(e, RV_EINPUT, "%s: # bands: %g, # nodes: %g and # rows: %g do not "
                       "agree (rows = bands × nodes, whole numbers from 1)", path, h[0], h[1],
                       h[2]);
    if ((double)n != h[2])
        return rv_fail(e, RV_EINPUT, "%s:%ld: %zu rows, but # rows: says %g (was the record "
                       "cut short or edited?)", path, lines[n - 1], n, h[2]);
    nodes = (size_t)h[1];
    for (i = 0; i < n; i++) {
        size_t j = i % nodes;
        const char *bad =
            v[2][i] < 0 ? "v_rms_m_s is negative"
            : j == 0 && v[1][i] < 0 ? "x_m is below 0 (the half sleeper is measured from "
                                      "the track centre out)"
            : j > 0 && v[0][i] != v[0][i - 1] ? "f_c_Hz differs from its band's first row's"
            : j > 0 && v[1][i] <= v[1][i - 1] ? "x_m does not increase along the band"
            : i >= nodes && v[1][i] != v[1][j] ? "x_m differs from the first band's node"
            : j == 0 && i > 0 && v[0][i] <= v[0][i - 1] ? "f_c_Hz does not increase from "
                                                          "the band before"
            : NULL;
        if (bad)
            return rv_fail(e, RV_EINPUT, "%s:%ld: %s (each band its %zu nodes in order)", path,
                           lines[i], bad, nodes);
    }
    return RV_OK;
}

int pl_sound_read_sleeper(FILE *f, const char *path, pl_sound *p, rv_err *e)
{
    static const char *const cols[] = {"f_c_Hz", "x_m", "v_rms_m_s"};
    static const char *const keys[] = {"bands", "nodes", "rows"};
    double *v[3], h[3];
    long *lines;
    size_t n, k;
    int rc = read_columns(f, path, cols, 3, v, &n, keys, h, 3, &lines, e);
    if (rc)
        return rc;
    rc = check_sleeper(path, v, n, lines, h, e);
    free(lines);
    if (rc) {
        for (k = 0; k < 3; k++)
            free(v[k]);
        return rc;
    }
    p->al_f = v[0];
    p->al_x = v[1];
    p->al_v = v[2];
    p->n_along = n;
    p->n_nodes = (size_t)h[1];
    return RV_OK;
}

void pl_sound_peak(const pl_sound *p, double *f_Hz, double *abs_m_N)
{
    size_t i;
    *f_Hz = *abs_m_N = NAN;
    for (i = 0; i < p->n_freq; i++)
        if (isnan(*abs_m_N) || p->rec_abs[i] > *abs_m_N) {
            *abs_m_N = p->rec_abs[i];
            *f_Hz = p->f[i];
        }
}

/* The largest of v[0..n) and its band centre (NaN, NaN for none). */
static void loudest(const double *v, const double *fc, size_t n, double *at, double *max)
{
    size_t i;
    *at = *max = NAN;
    for (i = 0; i < n; i++)
        if (isnan(*max) || v[i] > *max) {
            *max = v[i];
            *at = fc[i];
        }
}

int pl_sound_fit(const double *x, const double *lw, size_t n, int model, pl_fit *fits,
                 rv_err *e)
{
    double *xs = malloc((n + 1) * sizeof *xs), *ys = malloc((n + 1) * sizeof *ys);
    size_t i, m = 0;
    int rc, positive = 1;
    pl_family fam;
    if (!xs || !ys) {
        free(xs);
        free(ys);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < n; i++)
        if (!isnan(x[i]) && !isnan(lw[i])) {
            xs[m] = x[i];
            ys[m++] = lw[i];
            positive &= x[i] > 0;
        }
    /* A level in dB against the logarithm of what is swept: a stiffness
       doubled changes it by a step, not a slope. */
    if (model < 0)
        model = positive ? PL_LOGARITHMIC : PL_LINEAR;
    rc = pl_fit_all(xs, ys, m, fits, e);
    if (rc == RV_OK)
        pl_fit_pool((pl_fit(*)[PL_N_MODELS])fits, NULL, 1, model, &fam);
    free(xs);
    free(ys);
    return rc;
}

/* ---- a swept path's conditions: the runs alike in every other path ---- */

/* The first run with record that run r's condition for axis A has (its
   values of every other swept path), or r. */
static size_t condition_of(const pl_sweep *s, const unsigned char *has, size_t A, size_t r)
{
    size_t q, a;
    for (q = 0; q < r; q++) {
        int same = has[q];
        for (a = 0; same && a < s->n_axes; a++)
            same = a == A || pl_sweep_index(s, q, a) == pl_sweep_index(s, r, a);
        if (same)
            return q;
    }
    return r;
}

/* Whether numeric axis A takes two distinct values among the runs with a
   record: then Lw_A is fitted against it. */
static int axis_varies(const pl_sweep *s, const unsigned char *has, size_t A)
{
    size_t r, first = (size_t)-1;
    if (!s->axes[A].numeric)
        return 0;
    for (r = 0; r < s->n_runs; r++) {
        double v;
        if (!has[r])
            continue;
        v = s->axes[A].si[pl_sweep_index(s, r, A)];
        if (isnan(v))
            return 0;
        if (first == (size_t)-1)
            first = r;
        else if (v != s->axes[A].si[pl_sweep_index(s, first, A)])
            return 1;
    }
    return 0;
}

/* The fits of condition c (its first run) for axis A: x in the axis's
   shown unit.  *ok 0 when nothing could be fitted (fewer than two x). */
static int fit_condition(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                         size_t A, size_t c, pl_fit *fits, int *ok, rv_err *e)
{
    double *x = malloc((s->n_runs + 1) * sizeof *x), *y = malloc((s->n_runs + 1) * sizeof *y);
    double scale = pl_axis_scale(&s->axes[A]);
    size_t r, n = 0;
    rv_err quiet;
    if (!x || !y) {
        free(x);
        free(y);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (r = 0; r < s->n_runs; r++)
        if (has[r] && condition_of(s, has, A, r) == c) {
            x[n] = s->axes[A].si[pl_sweep_index(s, r, A)] * scale;
            y[n++] = snd[r].lw_a_dB;
        }
    /* Too few points is no error: the condition is left out. */
    *ok = pl_sound_fit(x, y, n, s->model, fits, &quiet) == RV_OK;
    free(x);
    free(y);
    return RV_OK;
}

/* The chosen family of fits (NULL when it was not fitted). */
static const pl_fit *chosen(const pl_fit *fits)
{
    size_t m;
    for (m = 0; m < PL_N_MODELS; m++)
        if (fits[m].best && fits[m].ok)
            return &fits[m];
    return NULL;
}

/* The name of condition c of axis A for tables and legends: the other
   swept values in words, "all runs" when there are none. */
static void condition_words(const pl_sweep *s, size_t A, size_t c, char *buf, size_t size)
{
    pl_run_legend(s, c, (int)A, buf, size);
    if (!*buf)
        snprintf(buf, size, "all runs");
}

/* ---- tables ---- */

static void write_summary(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                          FILE *out)
{
    size_t a, r;
    fputs("# The sound power the sleeper radiates in each trackfreq run (" PAPER "): "
          "Lw_A_dB and Lw_ref_A_dB are the run's record's A-weighted totals (# Lw_A_dB: the "
          "Rayleigh integral's W, # Lw_ref_A_dB: the reference power rho*c*A*<v^2>), dB(A) re "
          "1e-12 W\n", out);
    fputs("# Lw_max_dB, f_Lw_max_Hz: the loudest one-third-octave band (unweighted Lw) and "
          "its centre; force_max_N, f_force_max_Hz: the largest band rms contact force; "
          "receptance_peak_Hz, receptance_peak_m_N: the largest magnitude of the rail's "
          "direct receptance at the wheel and its frequency\n", out);
    fputs("run", out);
    for (a = 0; a < s->n_axes; a++)
        fprintf(out, "\t%s", s->axes[a].path);
    fputs("\tLw_A_dB\tLw_ref_A_dB\tLw_max_dB\tf_Lw_max_Hz\tforce_max_N\tf_force_max_Hz"
          "\treceptance_peak_Hz\treceptance_peak_m_N\n", out);
    for (r = 0; r < s->n_runs; r++) {
        double v[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
        size_t k;
        fprintf(out, "%04zu", r + 1);
        pl_put_swept(out, s, r);
        if (has[r]) {
            loudest(snd[r].lw, snd[r].f_c, snd[r].n_bands, &v[1], &v[0]);
            loudest(snd[r].force, snd[r].f_c, snd[r].n_bands, &v[3], &v[2]);
            pl_sound_peak(&snd[r], &v[4], &v[5]);
        }
        pl_put_num(out, has[r] ? snd[r].lw_a_dB : NAN);
        pl_put_num(out, has[r] ? snd[r].lw_ref_a_dB : NAN);
        for (k = 0; k < 6; k++)
            pl_put_num(out, v[k]);
        fputc('\n', out);
    }
}

/* The bands any run has, in order (pl_power_band indices; malloc'd). */
static int all_bands(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                     int **bands, size_t *n, rv_err *e)
{
    size_t r, i, cap = 0;
    *n = 0;
    for (r = 0; r < s->n_runs; r++)
        cap += has[r] ? snd[r].n_bands : 0;
    if (!(*bands = malloc((cap + 1) * sizeof **bands)))
        return rv_fail(e, RV_EIO, "out of memory");
    for (r = 0; r < s->n_runs; r++)
        for (i = 0; has[r] && i < snd[r].n_bands; i++)
            pl_power_band_add(*bands, n, snd[r].f_c[i]);
    return RV_OK;
}

/* The row of band b in run p's record, or -1. */
static long row_of(const pl_sound *p, int b)
{
    size_t i;
    for (i = 0; i < p->n_bands; i++)
        if (pl_power_band(p->f_c[i]) == b)
            return (long)i;
    return -1;
}

/* f_c_Hz, then column `v` (0 Lw, 1 force) of every run with a record,
   a row per band (the first run's centre that has it). */
static void write_bands(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                        const int *bands, size_t nb, int v, FILE *out)
{
    size_t i, r;
    char num[RV_FMT_NUM];
    fputs("f_c_Hz", out);
    for (r = 0; r < s->n_runs; r++)
        if (has[r])
            fprintf(out, v ? "\tforce_%04zu_N" : "\tLw_%04zu_dB", r + 1);
    fputc('\n', out);
    for (i = 0; i < nb; i++) {
        double fc = NAN;
        for (r = 0; r < s->n_runs && isnan(fc); r++) {
            long at = has[r] ? row_of(&snd[r], bands[i]) : -1;
            if (at >= 0)
                fc = snd[r].f_c[at];
        }
        fputs(rv_fmt_num(fc, num), out);
        for (r = 0; r < s->n_runs; r++)
            if (has[r]) {
                long at = row_of(&snd[r], bands[i]);
                pl_put_num(out, at < 0 ? NAN : v ? snd[r].force[at] : snd[r].lw[at]);
            }
        fputc('\n', out);
    }
}

static int write_regression(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                            FILE *out, rv_err *e)
{
    pl_fit fits[PL_N_MODELS];
    size_t A, r;
    int rc = RV_OK, ok;
    fputs("# Lw_A_dB (dB(A) re 1e-12 W) of the trackfreq runs against each swept path, a fit "
          "per condition (the runs alike in every other swept path), x in the unit the "
          "group names (MN/m for a stiffness); best = 1 on the family used: logarithmic, "
          "Lw_A = a + b*ln(x), b*ln(10) dB a decade, where every x is positive, else linear "
          "(or regression.model)\n", out);
    fputs("x\t", out);
    pl_table_header(out);
    for (A = 0; A < s->n_axes && rc == RV_OK; A++) {
        if (!axis_varies(s, has, A))
            continue;
        for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
            char words[1200], group[1600], unit[300];
            if (!has[r] || condition_of(s, has, A, r) != r)
                continue;
            if ((rc = fit_condition(s, snd, has, A, r, fits, &ok, e)) || !ok)
                continue;
            condition_words(s, A, r, words, sizeof words);
            pl_axis_words(&s->axes[A], unit, sizeof unit);
            snprintf(group, sizeof group, "%s: %s", unit, words);
            /* the x column before each of the group's rows */
            {
                char *text = NULL;
                size_t len = 0, i;
                FILE *mem = open_memstream(&text, &len);
                if (!mem)
                    return rv_fail(e, RV_EIO, "out of memory");
                pl_table_rows(mem, group, fits);
                fclose(mem);
                for (i = 0; i < len; i++) {
                    if (i == 0 || text[i - 1] == '\n')
                        fprintf(out, "%s\t", s->axes[A].path);
                    fputc(text[i], out);
                }
                free(text);
            }
        }
    }
    return rc;
}

/* ---- figures ---- */

/* A figure's data (in plots/) and labels files. */
static int open_figure(pl_batch *b, const char *base, const char *sub, const char *xl,
                       const char *yl, FILE **d, FILE **l, rv_err *e)
{
    char data[160];
    int rc;
    *d = *l = NULL;
    snprintf(data, sizeof data, "%s.tsv", base);
    if ((rc = pl_batch_file(b, data, d, e)) || (rc = pl_fig_labels(b, base, sub, l, e))) {
        if (*d)
            pl_fig_close(b, d, NULL, e);
        return rc;
    }
    pl_fig_label(*l, "xlabel", xl);
    pl_fig_label(*l, "ylabel", yl);
    return RV_OK;
}

/* A curve per run's label: "run N: its values" (the names alone in a sweep
   that names its runs). */
static void run_series(const pl_sweep *s, size_t r, FILE *l)
{
    char words[1200], leg[1300];
    pl_run_legend(s, r, -1, words, sizeof words);
    snprintf(leg, sizeof leg, "run %zu%s%s", r + 1, *words ? ": " : "", words);
    pl_fig_label(l, "series", leg);
}

/* Lw_dB (v 0) or force_rms_N (v 1) per band, a curve per run. */
static int fig_bands(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                     const int *bands, size_t nb, int v, pl_batch *b, rv_err *e)
{
    const char *base = v ? "contact-force" : "sound-power-bands";
    char data[64], labn[80];
    const char *args[4];
    size_t r;
    int rc;
    FILE *d, *l;
    snprintf(data, sizeof data, "%s.tsv", base);
    snprintf(labn, sizeof labn, "%s_labels.tsv", base);
    if ((rc = open_figure(b, base,
                          v ? "Contact force between wheel and rail, band by band"
                            : "Sound power the sleeper radiates, band by band",
                          "one-third-octave band centre frequency [Hz]",
                          v ? "band rms contact force [N]"
                            : "sound power level Lw [dB re 1e-12 W]", &d, &l, e)))
        return rc;
    for (r = 0; r < s->n_runs; r++)
        if (has[r])
            run_series(s, r, l);
    write_bands(s, snd, has, bands, nb, v, d);
    if ((rc = pl_fig_close(b, &d, &l, e)))
        return rc;
    args[0] = data;
    args[1] = labn;
    args[2] = base;
    args[3] = v ? "N" : "dB";
    return pl_fig_draw(b, "sound_bands.gp", args, 4, base,
                       v ? "The band rms contact force of the roughness pulled through the "
                           "wheel-rail contact, every run"
                         : "The sound power level Lw the sleeper radiates in each "
                           "one-third-octave band (unweighted, dB re 1e-12 W), every run",
                       e);
}

/* The receptance of every run with one: a block per run, f_Hz abs_m_N
   phase_rad. */
static int fig_receptance(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                          pl_batch *b, rv_err *e)
{
    static const char base[] = "receptance", data[] = "receptance.tsv",
                      labn[] = "receptance_labels.tsv";
    const char *files[] = {data, labn};
    const char *args[] = {data, labn, base};
    char num[RV_FMT_NUM];
    size_t r, i, drawn = 0;
    int rc;
    FILE *d, *l;
    if ((rc = open_figure(b, base, "Direct receptance of the rail at the wheel",
                          "frequency [Hz]", "receptance magnitude [m/N]", &d, &l, e)))
        return rc;
    fputs("f_Hz\tabs_m_N\tphase_rad\n", d);
    for (r = 0; r < s->n_runs; r++) {
        if (!has[r] || !snd[r].n_freq)
            continue;
        run_series(s, r, l);
        /* gnuplot's index: blocks apart by two blank lines */
        if (drawn++)
            fputs("\n\n", d);
        for (i = 0; i < snd[r].n_freq; i++) {
            fputs(rv_fmt_num(snd[r].f[i], num), d);
            pl_put_num(d, snd[r].rec_abs[i]);
            pl_put_num(d, snd[r].rec_phase[i]);
            fputc('\n', d);
        }
    }
    if ((rc = pl_fig_close(b, &d, &l, e)))
        return rc;
    if (!drawn)
        return pl_fig_omit(b, base, files, 2, "no run has a receptance record", e);
    return pl_fig_draw(b, "receptance.gp", args, 3, base,
                       "The rail's direct receptance at the wheel (displacement over force, "
                       "e^{iwt}): its magnitude on log-log axes and its phase, every run", e);
}

/* Lw_A against swept path A: the points of each condition and its fit. */
static int fig_vs_axis(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                       size_t A, pl_batch *b, rv_err *e)
{
    char base[300], pts[320], cur[320], labn[320], xl[400], caption[800], num[RV_FMT_NUM];
    const pl_axis *ax = &s->axes[A];
    double scale = pl_axis_scale(ax);
    const char *args[5];
    size_t r, q, blocks = 0;
    int rc, logx = 1, ok;
    FILE *d = NULL, *c = NULL, *l = NULL;
    pl_fit fits[PL_N_MODELS];
    for (r = 0; r < s->n_runs; r++)
        logx &= !has[r] || ax->si[pl_sweep_index(s, r, A)] > 0;
    snprintf(base, sizeof base, "lw_a_vs_%s", ax->path);
    snprintf(pts, sizeof pts, "%s.tsv", base);
    snprintf(cur, sizeof cur, "%s_fit.tsv", base);
    snprintf(labn, sizeof labn, "%s_labels.tsv", base);
    pl_axis_words(ax, xl, sizeof xl);
    if ((rc = open_figure(b, base, "A-weighted sound power of the sleeper", xl,
                          "Lw_A [dB(A) re 1e-12 W]", &d, &l, e)))
        return rc;
    if ((rc = pl_batch_file(b, cur, &c, e))) {
        pl_fig_close(b, &d, &l, e);
        return rc;
    }
    fputs("x\tLw_A_dB\n", d);
    fputs("x\tfit_dB\tpi95_lo_dB\tpi95_hi_dB\n", c);
    for (q = 0; q < s->n_runs && rc == RV_OK; q++) {
        char words[1200];
        const pl_fit *f;
        double lo = INFINITY, hi = -INFINITY;
        if (!has[q] || condition_of(s, has, A, q) != q)
            continue;
        if (blocks++) {
            fputs("\n\n", d);
            fputs("\n\n", c);
        }
        condition_words(s, A, q, words, sizeof words);
        pl_fig_label(l, "series", words);
        for (r = q; r < s->n_runs; r++)
            if (has[r] && condition_of(s, has, A, r) == q) {
                double x = ax->si[pl_sweep_index(s, r, A)] * scale;
                fputs(rv_fmt_num(x, num), d);
                pl_put_num(d, snd[r].lw_a_dB);
                fputc('\n', d);
                lo = x < lo ? x : lo;
                hi = x > hi ? x : hi;
            }
        rc = fit_condition(s, snd, has, A, q, fits, &ok, e);
        f = ok ? chosen(fits) : NULL;
        if (f)
            pl_fig_label(l, "fit", pl_model_name(f->model));
        /* sampled evenly on the axis the figure draws */
        for (r = 0; r < CURVE_POINTS; r++) {
            double t = (double)r / (CURVE_POINTS - 1), plo, phi;
            double x = logx ? lo * pow(hi / lo, t) : lo + (hi - lo) * t;
            if (!f) {
                fputs("NA\tNA\tNA\tNA\n", c);
                break;
            }
            pl_fit_interval(f, x, 0.95, &plo, &phi);
            fputs(rv_fmt_num(x, num), c);
            pl_put_num(c, pl_fit_eval(f, x));
            pl_put_num(c, plo);
            pl_put_num(c, phi);
            fputc('\n', c);
        }
    }
    {
        /* every file closed, the first failure kept */
        int rc_c = pl_batch_close(b, &c, e), rc_d = pl_fig_close(b, &d, &l, e);
        if (rc || (rc = rc_c) || (rc = rc_d))
            return rc;
    }
    args[0] = pts;
    args[1] = cur;
    args[2] = labn;
    args[3] = base;
    args[4] = logx ? "logx" : "linx";
    snprintf(caption, sizeof caption, "The sleeper's A-weighted sound power Lw_A against %s, "
             "a series per condition with its fit (%s) and its 95 %% prediction band", xl,
             logx ? "logarithmic, Lw_A = a + b ln x, on a logarithmic axis" : "linear");
    return pl_fig_draw(b, "ppv_vs_k.gp", args, 5, base, caption, e);
}

/* ---- the sleeper's velocity along it ---- */

/* The velocity level L_v = 20·log10(v/1e-9 m/s), NaN for v = 0. */
static double velocity_level(double v)
{
    return v > 0 ? 20.0 * log10(v / PL_SOUND_V_REF) : NAN;
}

/* The row of run p's first node in band b, or -1. */
static long along_row(const pl_sound *p, int b)
{
    size_t i;
    for (i = 0; i < p->n_along; i += p->n_nodes)
        if (pl_power_band(p->al_f[i]) == b)
            return (long)i;
    return -1;
}

static void write_along_table(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                              FILE *out)
{
    size_t a, r, i;
    fputs("# The sleeper's rms normal velocity at each node of the half sleeper (x from the "
          "track centre; the other half mirrors it), band by band, of every trackfreq run: "
          "v_rms_m_s is the run's sleeper-velocity.tsv record's, L_v_dB = "
          "20*log10(v_rms/1e-9 m/s), dB re 1e-9 m/s (NA for 0); the velocity whose sound "
          "power " PAPER " sums over the sleeper's elements\n", out);
    fputs("run", out);
    for (a = 0; a < s->n_axes; a++)
        fprintf(out, "\t%s", s->axes[a].path);
    fputs("\tf_c_Hz\tx_m\tv_rms_m_s\tL_v_dB\n", out);
    for (r = 0; r < s->n_runs; r++)
        for (i = 0; has[r] && i < snd[r].n_along; i++) {
            fprintf(out, "%04zu", r + 1);
            pl_put_swept(out, s, r);
            pl_put_num(out, snd[r].al_f[i]);
            pl_put_num(out, snd[r].al_x[i]);
            pl_put_num(out, snd[r].al_v[i]);
            pl_put_num(out, velocity_level(snd[r].al_v[i]));
            fputc('\n', out);
        }
}

/* L_v along the sleeper: a block per run drawn (pl_power_panels), rows x_m
   and the level of each band drawn (one in `step` of the bands the drawn
   runs have, from the lowest: at most PL_SOUND_ALONG_CURVES). */
static int fig_along(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                     pl_batch *b, rv_err *e)
{
    static const char base[] = "sleeper-along", labn[] = "sleeper-along_labels.tsv";
    char caption[1600], sub[300], lo[32], hi[32], every[64], num[RV_FMT_NUM];
    size_t drawn[PL_POWER_PANELS], panels, more, q, i, j, nb = 0, cap = 0, step, curves;
    int *bands, rc;
    FILE *d, *l;
    pl_power_panels(s, has, drawn, &panels, &more);
    for (q = 0; q < panels; q++)
        cap += snd[drawn[q]].n_along;
    if (!(bands = malloc((cap + 1) * sizeof *bands)))
        return rv_fail(e, RV_EIO, "out of memory");
    for (q = 0; q < panels; q++)
        for (i = 0; i < snd[drawn[q]].n_along; i += snd[drawn[q]].n_nodes)
            pl_power_band_add(bands, &nb, snd[drawn[q]].al_f[i]);
    step = (nb + PL_SOUND_ALONG_CURVES - 1) / PL_SOUND_ALONG_CURVES;
    curves = (nb + step - 1) / step;
    pl_power_band_name(bands[0], lo, sizeof lo);
    pl_power_band_name(bands[(curves - 1) * step], hi, sizeof hi);
    if (step == 1)
        snprintf(every, sizeof every, "every band");
    else if (step == 2)
        snprintf(every, sizeof every, "every other band");
    else
        snprintf(every, sizeof every, "one band in %zu", step);
    snprintf(sub, sizeof sub, "Velocity level of the sleeper at each node of its half, %s of "
             "%s to %s Hz", every, lo, hi);
    if ((rc = open_figure(b, base, sub, "distance from the track centre [m]",
                          "velocity level L_v [dB re 1e-9 m/s]", &d, &l, e))) {
        free(bands);
        return rc;
    }
    fputs("x_m", d);
    for (i = 0; i < nb; i += step) {
        char nom[32], leg[64];
        pl_power_band_name(bands[i], nom, sizeof nom);
        snprintf(leg, sizeof leg, "%s Hz", nom);
        pl_fig_label(l, "series", leg);
        fprintf(d, "\tL_v_%sHz_dB", nom);
    }
    fputc('\n', d);
    for (q = 0; q < panels; q++) {
        const pl_sound *p = &snd[drawn[q]];
        pl_power_panel(s, drawn[q], q, d, l);
        for (j = 0; j < p->n_nodes; j++) {
            fputs(rv_fmt_num(p->al_x[j], num), d);
            for (i = 0; i < nb; i += step) {
                long at = along_row(p, bands[i]);
                pl_put_num(d, at < 0 ? NAN : velocity_level(p->al_v[(size_t)at + j]));
            }
            fputc('\n', d);
        }
    }
    free(bands);
    if ((rc = pl_fig_close(b, &d, &l, e)))
        return rc;
    snprintf(caption, sizeof caption, "The sleeper's velocity level L_v = 20 log10(v_rms/1e-9 "
             "m/s) at each node of its half against the distance from the track centre (the "
             "other half mirrors it), a panel per run%s, a curve per band (%s of %s to %s Hz; "
             "sleeper-velocity.tsv has every band): the velocity whose sound power %s, sums "
             "element by element (his Figures 6 and 7)",
             more ? " (the first six; sleeper-velocity.tsv has the rest)" : "", every, lo, hi,
             PAPER);
    {
        char data[64];
        const char *args[] = {data, labn, base, "nomarks"};
        snprintf(data, sizeof data, "%s.tsv", base);
        return pl_fig_draw(b, "power_along.gp", args, 4, base, caption, e);
    }
}

int pl_sound_write(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                   pl_batch *b, rv_err *e)
{
    size_t r, any = 0, nb, A;
    int *bands = NULL, rc;
    FILE *t;
    for (r = 0; r < s->n_runs; r++)
        any += has[r];
    if (!any)
        return RV_OK;
    if ((rc = pl_batch_table(b, "sound-power.tsv", &t, e)))
        return rc;
    write_summary(s, snd, has, t);
    if ((rc = all_bands(s, snd, has, &bands, &nb, e)))
        return rc;
    if ((rc = pl_batch_table(b, "sound-power-bands.tsv", &t, e)) == RV_OK) {
        fputs("# The sound power level Lw_dB of each one-third-octave band (unweighted, dB re "
              "1e-12 W) of every trackfreq run, side by side: a column per run (runs/NNNN), "
              "NA where a run has no such band\n", t);
        write_bands(s, snd, has, bands, nb, 0, t);
    }
    for (A = 0, any = 0; A < s->n_axes; A++)
        any += (size_t)axis_varies(s, has, A);
    /* a table of fits only where something numeric was swept */
    if (rc == RV_OK && any &&
        (rc = pl_batch_table(b, "sound-power-regression.tsv", &t, e)) == RV_OK)
        rc = write_regression(s, snd, has, t, e);
    if (rc == RV_OK)
        rc = fig_receptance(s, snd, has, b, e);
    if (rc == RV_OK)
        rc = fig_bands(s, snd, has, bands, nb, 1, b, e);
    if (rc == RV_OK)
        rc = fig_bands(s, snd, has, bands, nb, 0, b, e);
    for (A = 0; A < s->n_axes && rc == RV_OK; A++)
        if (axis_varies(s, has, A))
            rc = fig_vs_axis(s, snd, has, A, b, e);
    free(bands);
    if (rc == RV_OK) {
        /* the runs with a sleeper velocity record */
        unsigned char *al = calloc(s->n_runs + 1, 1);
        if (!al)
            return rv_fail(e, RV_EIO, "out of memory");
        for (r = 0, any = 0; r < s->n_runs; r++)
            any += al[r] = has[r] && snd[r].n_along > 0;
        if (any && (rc = pl_batch_table(b, "sleeper-velocity.tsv", &t, e)) == RV_OK) {
            write_along_table(s, snd, al, t);
            rc = fig_along(s, snd, al, b, e);
        }
        free(al);
    }
    return rc;
}

void pl_sound_markdown(const pl_sweep *s, const pl_sound *snd, const unsigned char *has,
                       FILE *md)
{
    size_t r, A, ref;
    pl_fit fits[PL_N_MODELS];
    rv_err quiet;
    fputs("\n## Sound power of the sleeper\n\n", md);
    fputs("trackfreq computes the vertical interaction of a wheelset and a periodic ballasted "
          "track in steady harmonic vibration, the combined roughness pulled through the "
          "wheel–rail contact, and the sound power the sleeper under the wheel radiates, by "
          "the method of " PAPER ": the reference power W_ref = ρ·c·A·⟨v²⟩ and the radiated "
          "power W = σ·W_ref by the Rayleigh integral over the sleeper's base, in "
          "one-third-octave bands, with their A-weighted totals (dB(A) re 1e-12 W). "
          "The numbers are in sound-power.tsv, the band levels side by side in "
          "sound-power-bands.tsv, the sleeper's velocity at each node of its half, band by "
          "band, in sleeper-velocity.tsv (its level L_v, dB re 1e-9 m/s, along the sleeper "
          "in the figure sleeper-along).\n\n", md);
    for (ref = 0; ref < s->n_runs && !has[ref]; ref++)
        ;
    fprintf(md, "| run | values | Lw_A [dB(A)] | Lw_A − run %zu's [dB(A)] | Lw_ref,A [dB(A)] | "
            "loudest band [Hz] | its Lw [dB] |\n|---|---|---:|---:|---:|---:|---:|\n", ref + 1);
    for (r = 0; r < s->n_runs; r++) {
        char words[2048], band[32];
        double at, max;
        pl_run_legend(s, r, -1, words, sizeof words);
        fprintf(md, "| %zu | ", r + 1);
        rv_esc_markdown(md, *words ? words : "—");
        if (!has[r]) {
            fputs(" | — | — | — | — | — |\n", md);
            continue;
        }
        loudest(snd[r].lw, snd[r].f_c, snd[r].n_bands, &at, &max);
        pl_power_band_name(pl_power_band(at), band, sizeof band);
        fprintf(md, " | %.1f | %+.1f | %.1f | %s | %.1f |\n", snd[r].lw_a_dB,
                snd[r].lw_a_dB - snd[ref].lw_a_dB, snd[r].lw_ref_a_dB, band, max);
    }
    for (A = 0; A < s->n_axes; A++) {
        char unit[300];
        if (!axis_varies(s, has, A))
            continue;
        pl_axis_words(&s->axes[A], unit, sizeof unit);
        fputs("\nLw_A against ", md);
        rv_esc_markdown(md, unit);
        fputs(" (sound-power-regression.tsv):\n\n", md);
        for (r = 0; r < s->n_runs; r++) {
            char words[1200];
            const pl_fit *f;
            int ok;
            if (!has[r] || condition_of(s, has, A, r) != r ||
                fit_condition(s, snd, has, A, r, fits, &ok, &quiet) || !ok ||
                !(f = chosen(fits)))
                continue;
            condition_words(s, A, r, words, sizeof words);
            fputs("- ", md);
            rv_esc_markdown(md, words);
            if (f->model == PL_LOGARITHMIC)
                fprintf(md, ": Lw_A = %.2f %+.3f·ln x dB(A), %+.2f dB(A) a decade of x (R² "
                        "%.3f, %zu runs)\n", f->par[0], f->par[1], f->par[1] * log(10.0),
                        f->r2, f->n);
            else
                fprintf(md, ": %s fit, slope %+.4g dB(A) per unit of x (R² %.3f, %zu runs)\n",
                        pl_model_name(f->model), f->par[1], f->r2, f->n);
        }
    }
}
