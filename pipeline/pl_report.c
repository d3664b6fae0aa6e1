#include "pl_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pl_assess.h"
#include "pl_detector.h"
#include "pl_power.h"
#include "pl_sound.h"
#include "pl_stage.h"
#include "rv_case.h"
#include "rv_cli.h"
#include "rv_esc.h"
#include "rv_ground.h"
#include "t2_case.h"

/* A report includes tables and pictures of a few MB at most; anything
   larger is not one of ours. */
#define MAX_PART (64u << 20)

/* ---- HTML ---- */

static void html_text(FILE *f, const char *s, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '&')
            fputs("&amp;", f);
        else if (c == '<')
            fputs("&lt;", f);
        else if (c == '>')
            fputs("&gt;", f);
        else if (c == '"')
            fputs("&quot;", f);
        else if (c == '\'')
            fputs("&#39;", f);
        else if (c < 0x20 || c == 0x7F)
            fputc(' ', f);
        else
            fputc(c, f);
    }
}

/* Inline Markdown: backslash escapes, **strong**, `code`; the rest as text. */
static void html_inline(FILE *f, const char *s, size_t n)
{
    int strong = 0, code = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        if (s[i] == '\\' && i + 1 < n && !code) {
            html_text(f, s + i + 1, 1);
            i++;
        } else if (s[i] == '`') {
            fputs(code ? "</code>" : "<code>", f);
            code = !code;
        } else if (!code && s[i] == '*' && i + 1 < n && s[i + 1] == '*') {
            fputs(strong ? "</strong>" : "<strong>", f);
            strong = !strong;
            i++;
        } else {
            html_text(f, s + i, 1);
        }
    }
    if (code)
        fputs("</code>", f);
    if (strong)
        fputs("</strong>", f);
}

static void base64(FILE *f, const unsigned char *p, size_t n)
{
    static const char t[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t i;
    for (i = 0; i + 2 < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16 | (unsigned)p[i + 1] << 8 | p[i + 2];
        fputc(t[v >> 18], f);
        fputc(t[(v >> 12) & 63], f);
        fputc(t[(v >> 6) & 63], f);
        fputc(t[v & 63], f);
    }
    if (n - i == 1) {
        unsigned v = (unsigned)p[i] << 16;
        fputc(t[v >> 18], f);
        fputc(t[(v >> 12) & 63], f);
        fputs("==", f);
    } else if (n - i == 2) {
        unsigned v = (unsigned)p[i] << 16 | (unsigned)p[i + 1] << 8;
        fputc(t[v >> 18], f);
        fputc(t[(v >> 12) & 63], f);
        fputc(t[(v >> 6) & 63], f);
        fputc('=', f);
    }
}

/* Split a table row "| a | b \| c |" into cells (escaped pipes kept). */
static size_t cells(const char *line, size_t n, const char **start, size_t *len, size_t max)
{
    size_t i = 0, k = 0, from;
    while (i < n && line[i] == ' ')
        i++;
    if (i < n && line[i] == '|')
        i++;
    from = i;
    for (; i <= n && k < max; i++) {
        if (i == n || (line[i] == '|' && line[i - 1] != '\\')) {
            size_t a = from, b = i;
            if (i == n && a == b)
                break;
            while (a < b && line[a] == ' ')
                a++;
            while (b > a && line[b - 1] == ' ')
                b--;
            start[k] = line + a;
            len[k] = b - a;
            k++;
            from = i + 1;
        }
    }
    return k;
}

static int is_separator(const char *line, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!strchr("|-: ", line[i]))
            return 0;
    return n > 2;
}

/* ![caption](plots/name.svg): the batch's picture as a data: URI. */
static int figure(FILE *f, const char *line, size_t n, pl_batch *b, rv_err *e)
{
    const char *close = NULL, *name, *q;
    size_t cap_len, name_len;
    char file[512];
    /* the last "](": a caption's own brackets are escaped, and the target
       is ours (plots/NAME.svg) */
    for (q = line; q + 1 < line + n; q++)
        if (q[0] == ']' && q[1] == '(' && q[-1] != '\\')
            close = q;
    if (!close || line[n - 1] != ')') {
        /* not an image of ours: as text */
        fputs("<p>", f);
        html_inline(f, line, n);
        fputs("</p>\n", f);
        return RV_OK;
    }
    cap_len = (size_t)(close - line) - 2;
    name = close + 2;
    name_len = (size_t)(line + n - 1 - name);
    fputs("<figure>", f);
    if (b && name_len > 6 && name_len < sizeof file && strncmp(name, "plots/", 6) == 0) {
        char *svg = NULL;
        size_t len = 0;
        int rc;
        memcpy(file, name + 6, name_len - 6);
        file[name_len - 6] = '\0';
        if ((rc = pl_batch_read(b, file, MAX_PART, &svg, &len, e)))
            return rc;
        fputs("<img alt=\"", f);
        html_text(f, line + 2, cap_len);
        fputs("\" src=\"data:image/svg+xml;base64,", f);
        base64(f, (const unsigned char *)svg, len);
        fputs("\">", f);
        free(svg);
    }
    fputs("<figcaption>", f);
    html_inline(f, line + 2, cap_len);
    fputs("</figcaption></figure>\n", f);
    return RV_OK;
}

int pl_report_html(FILE *out, const char *md, pl_batch *b, rv_err *e)
{
    const char *p = md;
    int in_p = 0, in_ul = 0, in_table = 0, rc;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        int table = n > 0 && p[0] == '|', item = n > 1 && p[0] == '-' && p[1] == ' ';
        if (in_p && (n == 0 || table || item || p[0] == '#' || p[0] == '!')) {
            fputs("</p>\n", out);
            in_p = 0;
        }
        if (in_ul && !item) {
            fputs("</ul>\n", out);
            in_ul = 0;
        }
        if (in_table && !table) {
            fputs("</tbody></table></div>\n", out);
            in_table = 0;
        }
        if (n == 0) {
            /* a paragraph ends */
        } else if (p[0] == '#') {
            size_t level = 0;
            while (level < n && p[level] == '#')
                level++;
            if (level > 4)
                level = 4;
            fprintf(out, "<h%zu>", level);
            html_inline(out, p + level + (level < n), n - level - (level < n));
            fprintf(out, "</h%zu>\n", level);
        } else if (table) {
            const char *start[64];
            size_t len[64], k = cells(p, n, start, len, 64), i;
            if (is_separator(p, n)) {
                /* the header's rule */
            } else {
                int head = !in_table;
                if (head)
                    fputs("<div class=\"t\"><table><thead>", out);
                fputs("<tr>", out);
                for (i = 0; i < k; i++) {
                    fputs(head ? "<th>" : "<td>", out);
                    html_inline(out, start[i], len[i]);
                    fputs(head ? "</th>" : "</td>", out);
                }
                fputs(head ? "</tr></thead><tbody>\n" : "</tr>\n", out);
                in_table = 1;
            }
        } else if (item) {
            if (!in_ul)
                fputs("<ul>\n", out);
            in_ul = 1;
            fputs("<li>", out);
            html_inline(out, p + 2, n - 2);
            fputs("</li>\n", out);
        } else if (n > 4 && p[0] == '!' && p[1] == '[') {
            if ((rc = figure(out, p, n, b, e)))
                return rc;
        } else {
            fputs(in_p ? "\n" : "<p>", out);
            in_p = 1;
            html_inline(out, p, n);
        }
        p += n + (nl != NULL);
    }
    if (in_p)
        fputs("</p>\n", out);
    if (in_ul)
        fputs("</ul>\n", out);
    if (in_table)
        fputs("</tbody></table></div>\n", out);
    return RV_OK;
}

/* ---- the report's parts ---- */

/* A table of the batch without its first heading line (and, skip_intro,
   the paragraph after it), up to a heading that starts with `stop` (NULL:
   to the end), written into f with its headings one level down. */
static int include(FILE *f, pl_batch *b, const char *name, int skip_intro, const char *stop,
                   rv_err *e)
{
    char *text, *p;
    size_t len;
    int rc, first = 1;
    rv_err absent;
    rv_err_clear(&absent);
    /* a table the sweep did not make (no regression without its x) */
    if ((rc = pl_batch_read(b, name, MAX_PART, &text, &len, &absent)) == RV_EINPUT) {
        fputs("Not made for this sweep.\n", f);
        return RV_OK;
    }
    if (rc)
        return rv_fail(e, rc, "%s", absent.msg);
    p = text;
    if (*p == '#') {           /* the document's own title */
        p = strchr(p, '\n');
        p = p ? p + 1 : text + len;
        while (*p == '\n')
            p++;
        if (skip_intro) {      /* and the paragraph under it */
            char *end = strstr(p, "\n\n");
            p = end ? end + 2 : text + len;
        }
    }
    while (*p) {
        char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        if (*p == '#' && stop && strncmp(p + strspn(p, "#") + 1, stop, strlen(stop)) == 0 &&
            !first)
            break;
        if (*p == '#')
            fputc('#', f);
        fwrite(p, 1, n, f);
        fputc('\n', f);
        first = 0;
        p += n + (nl != NULL);
    }
    free(text);
    return RV_OK;
}

/* The section of a table between the heading "## from" and the next "## ",
   at the same level in the report. */
static int include_section(FILE *f, pl_batch *b, const char *name, const char *from, rv_err *e)
{
    char *text, *p, *end;
    size_t len;
    char head[128];
    int rc;
    if ((rc = pl_batch_read(b, name, MAX_PART, &text, &len, e)))
        return rc;
    snprintf(head, sizeof head, "\n## %s\n", from);
    p = strstr(text, head);
    if (p) {
        p++;
        end = strstr(p + 3, "\n## ");
        fwrite(p, 1, end ? (size_t)(end - p) + 1 : strlen(p), f);
        fputc('\n', f);
    }
    free(text);
    return RV_OK;
}

/* The case's values and their sources: every key of both stages' tables
   the sweep's case holds (written in it, or swept), then those left at
   their defaults with the defaults' sources. */
/* The value of a track2d choice in the sweep's case ("" when left to its
   default). */
static const char *case_choice(const pl_sweep *s, const char *path)
{
    const rv_node *n = rv_tree_get(s->base, path);
    return n && n->kind == RV_NODE_SCALAR ? n->text : "";
}

/* What track2d modelled, from the choices of the sweep's case. */
static void track_model_line(FILE *f, const pl_sweep *s)
{
    const int timo = strcmp(case_choice(s, "track.rail.model"), "timoshenko") == 0;
    const int ballast = strcmp(case_choice(s, "track.support.model"), "ballast_mass") == 0;
    const char *veh = case_choice(s, "vehicle.model");
    fprintf(f, "- **Track and vehicle:** track2d, the 2D finite-element vehicle–track model of "
            "Zakeri et al.: one %s rail on discrete sleepers %s, whose supports act only once a "
            "void has closed; %s; Hertz contact, Newmark time stepping; forces per rail seat.\n",
            timo ? "Rayleigh–Timoshenko" : "Euler–Bernoulli",
            ballast ? "on ballast masses with shear coupling (the detector paper)"
                    : "on spring–dashpot supports",
            strcmp(veh, "wheelsets") == 0 ? "independent wheelsets (the detector paper)"
            : strcmp(veh, "moving_loads") == 0 ? "constant moving wheel loads"
                                               : "the 10-DOF car of the composite-sleeper paper");
}

/* Whether a default is a number alone (its unit is then the key's). */
static int bare_number(const char *text)
{
    char *end;
    (void)strtod(text, &end);
    return end != text && *end == '\0';
}

/* The case's values: the keys of stage g's tables that it reads (one
   track program a sweep: every run's stage has the same tables). */
static void case_table(FILE *f, const pl_sweep *s, const pl_stage *g)
{
    const rv_schema *sch[2] = {g->schemas[0](), g->schemas[1]()};
    size_t q, i, a;
    fputs("| key | value | from |\n|---|---|---|\n", f);
    for (q = 0; q < 2; q++)
        for (i = 0; i < sch[q]->n_keys; i++) {
            const rv_key *k = &sch[q]->keys[i];
            const rv_node *n;
            char flow[512];
            int swept = 0, dup = 0;
            size_t j;
            if (strchr(k->path, '*') || (g->reads && !g->reads(k->path)))
                continue;   /* list items: their list is shown whole */
            /* a key both tables hold (the ground's, read by track2d) once */
            for (j = 0; q == 1 && j < sch[0]->n_keys && !dup; j++)
                dup = strcmp(sch[0]->keys[j].path, k->path) == 0;
            if (dup)
                continue;
            for (a = 0; a < s->n_axes; a++)
                swept |= strcmp(s->axes[a].path, k->path) == 0;
            n = rv_tree_get(s->base, k->path);
            /* the key tables' own paths: no Markdown in them to escape, and a
               code span would show the escapes */
            fprintf(f, "| `%s` | ", k->path);
            if (swept) {
                fputs("swept: ", f);
                for (a = 0; a < s->n_axes; a++)
                    if (strcmp(s->axes[a].path, k->path) == 0)
                        for (j = 0; j < s->axes[a].n; j++) {
                            fputs(j ? ", " : "", f);
                            rv_esc_markdown(f, s->axes[a].label[j]);
                        }
                fputs(" | the sweep |\n", f);
            } else if (n && (n->kind == RV_NODE_SCALAR || rv_node_flow(n, flow, sizeof flow) == 0)) {
                rv_esc_markdown(f, n->kind == RV_NODE_SCALAR ? n->text : flow);
                fputs(" | the case file |\n", f);
            } else {
                rv_esc_markdown(f, k->def ? k->def : "(none)");
                if (k->unit && *k->unit && k->def && bare_number(k->def))
                    fprintf(f, " %s", k->unit);
                fputs(" | default: ", f);
                rv_esc_markdown(f, k->source && *k->source ? k->source : "—");
                fputs(" |\n", f);
            }
        }
    /* the lists (layers, voids) as the case writes them */
    for (q = 0; q < 2; q++)
        for (i = 0; i < sch[q]->n_keys; i++) {
            const rv_key *k = &sch[q]->keys[i];
            char list[256], flow[2048];
            const char *star = strstr(k->path, ".*.");
            const rv_node *n;
            size_t m;
            if (!star || (i > 0 && strncmp(sch[q]->keys[i - 1].path, k->path,
                                           (size_t)(star - k->path) + 2) == 0))
                continue;
            m = (size_t)(star - k->path);
            if (m >= sizeof list)
                continue;
            memcpy(list, k->path, m);
            list[m] = '\0';
            if (g->reads && !g->reads(list))
                continue;
            n = rv_tree_get(s->base, list);
            fprintf(f, "| `%s` | ", list);
            if (n && rv_node_flow(n, flow, sizeof flow) == 0) {
                rv_esc_markdown(f, flow);
                fputs(" | the case file |\n", f);
            } else {
                fputs("the defaults | default: see the key reference (docs/case-keys.md) |\n",
                      f);
            }
        }
}

/* Whether a figure belongs in the report: the levels against distance,
   the histories and spectra, and PPV against the regression's x at the
   nearest receiver; the others (every receiver, force and displacement,
   each swept path) stay in plots/, listed. */
static int in_report(const char *fig, const char *nearest)
{
    static const char *const kinds[] = {"ppv_vs_distance", "level_vs_distance_", "velocity_",
                                        "bands_", "detector-", "power-", "receptance",
                                        "contact-force", "sound-power-", "lw_a_vs_",
                                        "sleeper-along"};
    size_t i;
    for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (strncmp(fig, kinds[i], strlen(kinds[i])) == 0)
            return 1;
    return strncmp(fig, nearest, strlen(nearest)) == 0;
}

/* Split a TSV line in place into at most max fields. */
static size_t fields(char *line, char **col, size_t max)
{
    size_t k = 0;
    while (line && k < max) {
        char *tab = strchr(line, '\t');
        col[k++] = line;
        if (tab)
            *tab = '\0';
        line = tab ? tab + 1 : NULL;
    }
    return k;
}

/* The figures from the batch's index (figures.tsv's rows: figure png svg
   caption; omitted.tsv's: figure reason), written at its commit. */
static int figures(FILE *f, const pl_results *res, pl_batch *b, rv_err *e)
{
    char nearest[96];
    size_t i, shown = 0, more = 0;
    snprintf(nearest, sizeof nearest, "ppv_vs_k_%gm", res->n_rec ? res->rec[0] : 0.0);
    for (i = 0; i < b->n_fig; i++) {
        char *row = strdup(b->fig[i]), *col[4];
        if (!row)
            return rv_fail(e, RV_EIO, "out of memory");
        /* the figure's SVG is a plain name of the batch (the plots write
           only those) */
        if (fields(row, col, 4) == 4 && !strchr(col[2], '/') && !strchr(col[2], ')')) {
            if (in_report(col[0], nearest)) {
                fputs("![", f);
                rv_esc_markdown(f, col[3]);
                fprintf(f, "](plots/%s)\n\n", col[2]);
                shown++;
            } else {
                more++;
            }
        }
        free(row);
    }
    if (!shown)
        fputs("No figure was drawn.\n\n", f);
    if (more)
        fprintf(f, "%zu further figures (PPV against the regression's x at the other "
                "receivers, force and displacement, each swept path) are in plots/, listed "
                "with their captions in plots/figures.tsv.\n\n", more);
    for (i = 0; i < b->n_omit; i++) {
        char *row = strdup(b->omit[i]), *col[2];
        if (!row)
            return rv_fail(e, RV_EIO, "out of memory");
        if (fields(row, col, 2) == 2) {
            if (i == 0)
                fputs("Not drawn, having nothing to show:\n\n", f);
            fputs("- ", f);
            rv_esc_markdown(f, col[0]);
            fputs(": ", f);
            rv_esc_markdown(f, col[1]);
            fputc('\n', f);
        }
        free(row);
    }
    return RV_OK;
}

/* The detector study: the change of each signal's maximum from the
   reference run (detector.tsv's deltas), a row per run. */
static int detector_section(FILE *f, const pl_sweep *s, const pl_results *res, rv_err *e)
{
    double *delta = malloc((s->n_runs * PL_DETECTOR_SIGNALS + 1) * sizeof *delta);
    int rc;
    if (!delta)
        return rv_fail(e, RV_EIO, "out of memory");
    if ((rc = pl_detector_deltas(res->signals, res->has_signals, s->n_runs, delta, e))) {
        free(delta);
        return rc;
    }
    fputs("\n## Wheel impact load detectors\n\n", f);
    fputs("The largest value within the detector's window of each signal a wheel impact "
          "load detector reads — the shear-force difference over the bay, the rail-seat "
          "load, the relative rail rotation and the contact force of the flat wheel — and "
          "its change from the reference run, Δ = (max − max_ref)/max_ref · 100 %, eq. 2 of "
          "\"Effect of Unsupported Sleepers on Wheel Impact Load Detector Performance\". "
          "The reference is run 1, every swept path at the first value of its list. "
          "The maxima are in detector.tsv.\n\n", f);
    pl_detector_markdown(s, res->has_signals, delta, f);
    free(delta);
    return RV_OK;
}

static int write_md(FILE *f, const pl_sweep *s, const pl_results *res, pl_batch *b,
                    const char *title, rv_err *e)
{
    const pl_stage *seen[8];
    size_t n_seen = 0, i, q, count[8] = {0};
    int rc;
    int detector = res->n_signals &&
                   pl_detector_applies(res->signals, res->has_signals, res->n_runs);
    fputs(res->n_rec     ? "# Vibration report: "
          : res->n_sound ? "# Sound power report: "
          : detector || !res->n_power ? "# Detector report: "
                                      : "# Power-flow report: ", f);
    rv_esc_markdown(f, title);
    fprintf(f, "\n\nrailvib %s · %zu runs · ", RV_VERSION, s->n_runs);
    if (res->n_rec) {
        fputs("receivers at", f);
        for (i = 0; i < res->n_rec; i++)
            fprintf(f, "%s %g m", i ? "," : "", res->rec[i]);
        fputs(" from the track centreline.", f);
    } else {
        fputs("no ground stage, so no vibration at a receiver.", f);
    }
    fputs("\n\n## The model and its limits\n\n", f);
    /* track2d's model, unless every run is another track program's */
    for (i = 0, q = 0; i < res->n_runs; i++)
        q |= res->stage && res->stage[i] && strcmp(res->stage[i]->track, "track2d") == 0;
    if (q)
        track_model_line(f, s);
    for (i = 0; i < res->n_runs; i++) {
        if (!res->stage || !res->stage[i])
            continue;
        for (q = 0; q < n_seen && seen[q] != res->stage[i]; q++)
            ;
        if (q == n_seen && n_seen < 8)
            seen[n_seen++] = res->stage[i];
        if (q < 8)
            count[q]++;
    }
    for (q = 0; q < n_seen; q++)
        fprintf(f, "- **%s, %zu run%s:** %s. %s\n", seen[q]->role, count[q],
                count[q] == 1 ? "" : "s", seen[q]->label, seen[q]->caveat);
    fputs("\n", f);
    if (res->n_rec) {
        pl_assess_preamble(f, res, 0);
        fputs("\n## Summary\n\n", f);
        if ((rc = include(f, b, "summary.md", 1, NULL, e)))
            return rc;
        fputs("\n## Regression\n\n", f);
        if ((rc = include(f, b, "regression.md", 0, "Detail", e)))
            return rc;
        fputs("\n", f);
        if ((rc = include_section(f, b, "assessment.md", "Criteria", e)))
            return rc;
    }
    if (detector && (rc = detector_section(f, s, res, e)))
        return rc;
    if (res->n_signals && !detector)
        fputs("\nThe runs kept their wheel-impact-detector signals (signals.tsv in each run's "
              "folder), but no wheel has a flat: with no impact there is no detector study, "
              "so no detector.tsv.\n", f);
    if (res->n_power)
        pl_power_markdown(s, res->power, res->has_power, f);
    if (res->n_sound)
        pl_sound_markdown(s, res->sound, res->has_sound, f);
    fputs("\n## Figures\n\n", f);
    if ((rc = figures(f, res, b, e)))
        return rc;
    fputs("\n## Case values and their sources\n\n", f);
    {
        const pl_stage *g = pl_stage_of_model(RV_GROUND_PLANE_STRAIN);
        for (i = 0; i < res->n_runs; i++)
            if (res->stage && res->stage[i]) {
                g = res->stage[i];
                break;
            }
        case_table(f, s, g);
    }
    if (res->n_rec)
        fputs("\nThe tables behind this report: runs.tsv, levels.tsv, assessment.tsv, "
              "setback.tsv, regression.tsv, metrics.tsv", f);
    else
        fputs("\nThe tables behind this report: runs.tsv", f);
    fputs(detector ? ", detector.tsv" : "", f);
    fputs(res->n_power ? ", power-flow.tsv" : "", f);
    fputs(res->n_sound ? ", sound-power.tsv, sound-power-bands.tsv, "
                         "sound-power-regression.tsv, sleeper-velocity.tsv" : "", f);
    fputs("; every figure is also a PNG in plots/.\n", f);
    return RV_OK;
}

int pl_report_write(const pl_sweep *s, const pl_results *res, pl_batch *b, const char *title,
                    rv_err *e)
{
    FILE *md, *html;
    char *text;
    size_t len;
    int rc;
    if (!res->n_rec && !res->n_signals && !res->n_power && !res->n_sound)
        return RV_OK;
    if ((rc = pl_batch_table(b, "report.md", &md, e)))
        return rc;
    if ((rc = write_md(md, s, res, b, title, e)))
        return rc;
    if ((rc = pl_batch_read(b, "report.md", MAX_PART, &text, &len, e)))
        return rc;
    if ((rc = pl_batch_table(b, "report.html", &html, e)) == RV_OK) {
        fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>", html);
        html_text(html, title, strlen(title));
        fputs("</title>\n<style>\nbody{font:15px/1.45 sans-serif;max-width:62em;margin:2em "
              "auto;padding:0 1em;color:#222}\nh1{font-size:1.6em}h2{border-bottom:1px solid "
              "#ccc;margin-top:2em}\n.t{overflow-x:auto}table{border-collapse:collapse;"
              "font-size:.85em;margin:1em 0}\nth,td{border:1px solid #ccc;padding:.2em .5em;"
              "text-align:left;vertical-align:top}\nth{background:#f3f3f3}\ncode{font-size:"
              ".9em;background:#f6f6f6}\nfigure{margin:1.5em 0}figure img{max-width:100%;"
              "border:1px solid #eee}\nfigcaption{font-size:.9em;color:#444}\n</style>\n"
              "</head><body>\n", html);
        rc = pl_report_html(html, text, b, e);
        fputs("</body></html>\n", html);
    }
    free(text);
    return rc;
}
