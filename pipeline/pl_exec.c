#include "pl_exec.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "g2_response.h"
#include "pl_ground.h"
#include "pl_proc.h"
#include "pl_stage.h"
#include "rv_esc.h"
#include "rv_out.h"
#include "rv_progress.h"

int pl_bindir(char *buf, size_t size, rv_err *e)
{
    char found[PATH_MAX], *real;
    const char *env = getenv("RAILVIB_BIN");
    if (env && *env) {
        snprintf(found, sizeof found, "%s", env);
    } else {
        ssize_t n = readlink("/proc/self/exe", found, sizeof found - 1);
        char *slash;
        if (n <= 0)
            return rv_fail(e, RV_EIO, "cannot find the program folder (set RAILVIB_BIN)");
        found[n] = '\0';
        slash = strrchr(found, '/');
        if (slash)
            *slash = '\0';
    }
    /* Absolute: the stages start in their run folders. */
    if (!(real = realpath(found, NULL)))
        return rv_fail(e, RV_EIO, "%s: the program folder: %s", found, strerror(errno));
    if (strlen(real) >= size || !rv_esc_is_plain(real)) {
        free(real);
        return rv_fail(e, RV_EIO, "the program folder's name is too long, or holds a "
                       "control character or bytes that are not UTF-8");
    }
    memcpy(buf, real, strlen(real) + 1);
    free(real);
    return RV_OK;
}

/* What the stages write in a run folder; log.txt last. */
static const char *const run_outputs[] = {"load.tsv", "forces.tsv", "ppv.tsv",
                                          "surface.tsv", "velocity.tsv", "log.txt"};
#define N_RUN_OUTPUTS (sizeof run_outputs / sizeof run_outputs[0])
/* Those a complete run has (all but the log). */
#define N_RUN_RESULTS (N_RUN_OUTPUTS - 1)

static int file_equals(int dfd, const char *name, const char *text)
{
    FILE *f = pl_fopen_regular(dfd, name);
    size_t len = strlen(text), got;
    char *buf;
    int same;
    if (!f)
        return 0;
    buf = malloc(len + 2);
    got = buf ? fread(buf, 1, len + 1, f) : 0;
    fclose(f);
    same = buf && got == len && memcmp(buf, text, len) == 0;
    free(buf);
    return same;
}

static int is_regular(int dfd, const char *name)
{
    struct stat st;
    return fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode);
}

/* Whether a run on ground stage g has output name: the forces record only
   for the stage that reads it (the load record every run has: the tables
   take the peak force from it). */
static int stage_writes(const pl_stage *g, const char *name)
{
    return strcmp(name, "forces.tsv") != 0 || strcmp(g->record, name) == 0;
}

/* The first output of a run's stages missing from run r (on stage g), or
   NULL: a run is complete when every one is there, as a regular file. */
static const char *missing_output(pl_folder *f, size_t r, const pl_stage *g)
{
    size_t i;
    for (i = 0; i < N_RUN_RESULTS; i++)
        if (stage_writes(g, run_outputs[i]) && !pl_folder_run_has(f, r, run_outputs[i]))
            return run_outputs[i];
    return NULL;
}

/* Whether name is a temporary a stage makes for one of our outputs:
   OUTPUT.tmp.XXXXXX. */
static int is_our_temporary(const char *name)
{
    size_t i;
    for (i = 0; i < N_RUN_OUTPUTS; i++) {
        size_t n = strlen(run_outputs[i]);
        if (strncmp(name, run_outputs[i], n) == 0 && strncmp(name + n, ".tmp.", 5) == 0 &&
            strlen(name + n + 5) == 6)
            return 1;
    }
    return strncmp(name, "case.yaml.tmp.", 14) == 0 && strlen(name + 14) == 6;
}

/* Remove from folder dfd the temporaries of ours a killed stage (SIGKILL)
   left: no stage is running there now (the sweep folder is locked). */
static void remove_temporaries(int dfd, int (*ours)(const char *))
{
    int dup_fd = dup(dfd);
    DIR *d = dup_fd >= 0 ? fdopendir(dup_fd) : NULL;
    struct dirent *de;
    if (!d) {
        if (dup_fd >= 0)
            close(dup_fd);
        return;
    }
    while ((de = readdir(d)))
        if (ours(de->d_name))
            unlinkat(dfd, de->d_name, 0);
    closedir(d);
}

/* ground-NNN.<suffix>.tmp.XXXXXX in DIR/responses. */
static int is_response_temporary(const char *name)
{
    const char *t = strstr(name, ".tmp.");
    return strncmp(name, "ground-", 7) == 0 && t && strlen(t + 5) == 6;
}

/*
 * Make run folder dfd safe to run in: remove the temporaries a killed
 * stage left, and anything at an output's name that is not a regular file
 * — a planted link or FIFO is removed, never followed.
 */
static void tidy_run_folder(int dfd)
{
    size_t i;
    remove_temporaries(dfd, is_our_temporary);
    for (i = 0; i < N_RUN_OUTPUTS; i++) {
        struct stat st;
        /* log.txt is appended to: a hard link to a file elsewhere (a folder
           copied with cp -l) would carry the writes there. */
        if (fstatat(dfd, run_outputs[i], &st, AT_SYMLINK_NOFOLLOW) == 0 &&
            ((!S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) ||
             (S_ISREG(st.st_mode) && st.st_nlink > 1 && i == N_RUN_OUTPUTS - 1)))
            unlinkat(dfd, run_outputs[i], 0);
    }
    if (!is_regular(dfd, "case.yaml"))
        unlinkat(dfd, "case.yaml", 0);
}

/*
 * Write run r's case.yaml.  *unchanged: the folder already held this very
 * case, so its outputs (those present) belong to it; otherwise they are
 * removed, so old outputs cannot pass for new ones.
 */
static int prepare(const pl_sweep *s, pl_folder *f, size_t r, int *unchanged, rv_err *e)
{
    char *text = NULL;
    rv_out o;
    size_t i;
    int rc, dfd;
    if ((rc = pl_sweep_case(s, r, &text, e)))
        return rc;
    if ((rc = pl_folder_run(f, r, 1, &dfd, e))) {
        free(text);
        return rc;
    }
    tidy_run_folder(dfd);
    *unchanged = file_equals(dfd, "case.yaml", text);
    if (!*unchanged) {
        for (i = 0; i < N_RUN_OUTPUTS; i++)
            unlinkat(dfd, run_outputs[i], 0);
        rc = rv_out_openat(&o, dfd, "case.yaml", e);
        if (rc == RV_OK) {
            fputs(text, o.f);
            rc = rv_out_commit(&o, e);
        }
    }
    close(dfd);
    free(text);
    return rc;
}

/* The last line of a log that is not a warning, for the failure report
   (nor a stage's closing "wrote ..." line: a run killed in its ground
   stage did not fail in the track stage that wrote it). */
static void last_line(FILE *f, char *buf, size_t size)
{
    char line[1024];
    buf[0] = '\0';
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "track2d: warning", 16) != 0 &&
            strncmp(line, "ground2d: warning", 17) != 0 &&
            strncmp(line, "ground3d: warning", 17) != 0 &&
            strncmp(line, "track2d: wrote ", 15) != 0 &&
            strncmp(line, "ground2d: wrote ", 16) != 0 &&
            strncmp(line, "ground3d: wrote ", 16) != 0)
        {
            size_t n = strlen(line);
            if (n >= size)
                n = size - 1;
            memcpy(buf, line, n);
            buf[n] = '\0';
        }
    buf[strcspn(buf, "\n")] = '\0';
}

static void last_message(pl_folder *f, size_t r, char *buf, size_t size)
{
    FILE *in;
    rv_err ignored;
    buf[0] = '\0';
    if (pl_folder_read_run(f, r, "log.txt", &in, &ignored) != RV_OK)
        return;
    last_line(in, buf, size);
    fclose(in);
}

static int write_spec(const pl_sweep *s, pl_folder *f, rv_err *e)
{
    rv_out o;
    int rc;
    if ((rc = rv_out_openat(&o, f->fd, "sweep.yaml", e)))
        return rc;
    fputs("# The sweep as pipeline resolved it (base merged in): `pipeline merge`\n"
          "# reads it back.\n", o.f);
    if (rv_tree_write(s->spec, o.f) != RV_OK) {
        rv_out_abort(&o);
        return rv_fail(e, RV_EIO, "%s/sweep.yaml: a value is too long to write", f->path);
    }
    return rv_out_commit(&o, e);
}

int pl_prepare_all(const pl_sweep *s, pl_folder *f, int *reuse, rv_err *e)
{
    size_t r;
    int rc = write_spec(s, f, e);
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        const pl_stage *g = NULL;
        int unchanged = 0;
        if ((rc = pl_stage_of_run(s, r, &g, e)) == RV_OK)
            rc = prepare(s, f, r, &unchanged, e);
        if (reuse && rc == RV_OK)
            reuse[r] = unchanged && !missing_output(f, r, g);
    }
    return rc;
}

/* One stage's command: program, case, then option/file pairs (NULL-ended),
   and its stderr appended to the log. */
static void emit_stage(FILE *out, const char *bindir, const char *prog, const char *rd,
                       const char *lock, const char *const *words)
{
    char p[4200];
    size_t k;
    snprintf(p, sizeof p, "%s/%s", bindir, prog);
    rv_esc_shell(out, p);
    snprintf(p, sizeof p, "%s/case.yaml", rd);
    fputc(' ', out);
    rv_esc_shell(out, p);
    for (k = 0; words[k]; k += 2) {
        fprintf(out, " %s ", words[k]);
        snprintf(p, sizeof p, "%s/%s", rd, words[k + 1]);
        rv_esc_shell(out, p);
    }
    /* The job holds the folder's lock shared while it runs: no pipeline
       tidies, merges or re-emits the folder under it. */
    fputs(" --no-follow --no-progress --lock ", out);
    rv_esc_shell(out, lock);
    fputs(" 2>>", out);
    snprintf(p, sizeof p, "%s/log.txt", rd);
    rv_esc_shell(out, p);
}

int pl_emit_jobs(const pl_sweep *s, const pl_folder *f, const char *bindir, FILE *out,
                 rv_err *e)
{
    char lock[4200];
    size_t r;
    snprintf(lock, sizeof lock, "%s/.railvib-lock", f->abs);
    for (r = 0; r < s->n_runs; r++) {
        const pl_stage *g;
        char rd[4200];
        int rc = pl_stage_of_run(s, r, &g, e);
        if (rc)
            return rc;
        {
            const char *track[5] = {"-o", "load.tsv", NULL, NULL, NULL};
            const char *const ground[] = {"--load", g->record, "--history", "velocity.tsv",
                                          "--surface", "surface.tsv", "-o", "ppv.tsv", NULL};
            /* Every run has the load record (-o); a stage that reads
               another has it written too. */
            if (strcmp(g->track_option, "-o") != 0) {
                track[2] = g->track_option;
                track[3] = g->record;
            }
            snprintf(rd, sizeof rd, "%s/runs/%04zu", f->abs, r + 1);
            emit_stage(out, bindir, "track2d", rd, lock, track);
            fputs(" && ", out);
            emit_stage(out, bindir, g->program, rd, lock, ground);
            fputc('\n', out);
        }
    }
    return RV_OK;
}

void pl_scan_runs(const pl_sweep *s, pl_folder *f, pl_run_status *st)
{
    size_t r;
    memset(st, 0, s->n_runs * sizeof *st);
    for (r = 0; r < s->n_runs; r++) {
        const pl_stage *g = NULL;
        rv_err ignored;
        const char *missing = pl_stage_of_run(s, r, &g, &ignored) ? "case.yaml"
                                                                  : missing_output(f, r, g);
        if (!missing) {
            st[r].state = PL_RUN_REUSED;
        } else {
            char p[4200];
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = RV_EIO;
            last_message(f, r, st[r].message, sizeof st[r].message);
            pl_folder_run_path(f, r, missing, p, sizeof p);
            if (!st[r].message[0])
                snprintf(st[r].message, sizeof st[r].message, "%.300s is missing (the "
                         "run's job did not run, or was killed)", p);
        }
    }
}


/* One program to run: its words, the folder it runs in and its log there. */
typedef struct pl_job {
    char **argv;              /* NULL-terminated; the words are owned */
    size_t argc, cap;
    int in_responses;         /* runs in DIR/responses, else in its run's folder */
    char log[64];             /* a name in that folder */
    size_t run;               /* the run (or ground) it is for */
    int code;                 /* its exit code, once run */
    int failed_to_build;      /* out of memory while adding words */
} pl_job;

static void job_word(pl_job *j, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

static void job_word(pl_job *j, const char *fmt, ...)
{
    va_list ap;
    char *w;
    int n;
    if (j->failed_to_build)
        return;
    if (j->argc + 2 > j->cap) {
        size_t cap = 2 * j->cap + 16;
        char **p = realloc(j->argv, cap * sizeof *p);
        if (!p) {
            j->failed_to_build = 1;
            return;
        }
        j->argv = p;
        j->cap = cap;
    }
    va_start(ap, fmt);
    n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    w = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (!w) {
        j->failed_to_build = 1;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(w, (size_t)n + 1, fmt, ap);
    va_end(ap);
    j->argv[j->argc++] = w;
    j->argv[j->argc] = NULL;
}

static void jobs_free(pl_job *jobs, size_t n)
{
    size_t i, k;
    for (i = 0; i < n; i++) {
        for (k = 0; k < jobs[i].argc; k++)
            free(jobs[i].argv[k]);
        free(jobs[i].argv);
    }
    free(jobs);
}

static int responses_folder(pl_folder *f, int create, int *fd, rv_err *e)
{
    char shown[4200];
    snprintf(shown, sizeof shown, "%s/responses", f->path);
    return pl_folder_subdir(f->fd, "responses", shown, create, fd, e);
}

static int spawn_job(pl_folder *f, const pl_job *j, pid_t *pid, rv_err *e)
{
    int rc, dfd;
    if (j->failed_to_build)
        return rv_fail(e, RV_EIO, "out of memory");
    rc = j->in_responses ? responses_folder(f, 0, &dfd, e) : pl_folder_run(f, j->run, 0, &dfd, e);
    if (rc)
        return rc;
    rc = pl_proc_spawn(j->argv, dfd, j->log, pid, e);
    close(dfd);
    return rc;
}

/*
 * Run the jobs, `parallel` at a time, each job's exit code into its code
 * (128 + signal for a killed one).  Stops starting jobs after a spawn
 * failure or a signal to the pipeline, waits for those running, and
 * returns that failure.
 */
static int run_jobs(pl_folder *f, pl_job *jobs, size_t n, int parallel, int progress,
                    const char *what, rv_err *e)
{
    pid_t *slot = calloc((size_t)parallel, sizeof *slot);
    size_t *of = calloc((size_t)parallel, sizeof *of);
    size_t next = 0, done = 0;
    int active = 0, rc = RV_OK, i;
    rv_progress pr;
    rv_progress_start(&pr, "pipeline", what, "jobs", (double)n, progress);
    if (!slot || !of) {
        free(slot);
        free(of);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    while (done < n) {
        pid_t p;
        int code;
        for (i = 0; i < parallel && next < n && rc == RV_OK; i++) {
            if (slot[i])
                continue;
            if ((rc = spawn_job(f, &jobs[next], &slot[i], e)))
                break;
            of[i] = next++;
            active++;
        }
        if (active == 0)
            break;
        /* With progress on, a look every 0.2 s: a long stage must not
           leave the log silent until it ends. */
        if (progress) {
            int w = pl_proc_wait_for(&p, &code, 0.2);
            rv_progress_update(&pr, (double)done);
            if (w == 1)
                continue;
            if (w != 0 && rc == RV_OK)
                rc = rv_fail(e, RV_EIO, "waiting for a run: %s", strerror(errno));
            if (w != 0)
                break;
        } else if (pl_proc_wait(&p, &code) != 0) {
            if (rc == RV_OK)
                rc = rv_fail(e, RV_EIO, "waiting for a run: %s", strerror(errno));
            break;
        }
        for (i = 0; i < parallel && slot[i] != p; i++)
            ;
        if (i == parallel)
            continue;
        jobs[of[i]].code = code;
        slot[i] = 0;
        active--;
        done++;
        if (pl_proc_stopped() && rc == RV_OK)
            rc = rv_fail(e, RV_EIO, "stopped by signal %d", pl_proc_stopped());
        rv_progress_update(&pr, (double)done);
    }
    rv_progress_end(&pr);
    free(slot);
    free(of);
    return rc;
}

/* Mark the failed jobs' runs, with their logs' last messages. */
static void note_failures(pl_folder *f, const pl_job *jobs, size_t n, pl_run_status *st)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (jobs[i].code != 0) {
            st[jobs[i].run].state = PL_RUN_FAILED;
            st[jobs[i].run].exit_code = jobs[i].code;
            last_message(f, jobs[i].run, st[jobs[i].run].message,
                         sizeof st[jobs[i].run].message);
        }
}

/* The value of header line "# name: value" of run r's table (0 if absent). */
static int header_value(pl_folder *f, size_t r, const char *table, const char *name,
                        char *buf, size_t size)
{
    char line[1024];
    size_t len = strlen(name);
    FILE *in;
    rv_err ignored;
    int found = 0;
    if (pl_folder_read_run(f, r, table, &in, &ignored) != RV_OK)
        return 0;
    while (!found && fgets(line, sizeof line, in) && line[0] == '#')
        if (strncmp(line + 2, name, len) == 0 && strncmp(line + 2 + len, ": ", 2) == 0) {
            snprintf(buf, size, "%s", line + 4 + len);
            buf[strcspn(buf, "\n")] = '\0';
            found = 1;
        }
    fclose(in);
    return found;
}

/* Whether run r holds a complete ground stage g made as asked: by the run
   itself (fingerprint NULL), or with the response of that fingerprint. */
static int ground_current(pl_folder *f, size_t r, const pl_stage *g, const char *fingerprint)
{
    char method[256], fp[64];
    const char *line = fingerprint ? g->reuse->table_line : g->own_line;
    const char *want = fingerprint ? fingerprint : g->own_value;
    if (missing_output(f, r, g) ||
        !header_value(f, r, "ppv.tsv", "method", method, sizeof method) ||
        pl_stage_of_method(method) != g || !*want)
        return 0;
    return header_value(f, r, "ppv.tsv", line, fp, sizeof fp) && strcmp(fp, want) == 0;
}

static void response_name(size_t gi, const pl_ground *g, char *buf, size_t size)
{
    snprintf(buf, size, "ground-%03zu%s", gi + 1, g->stage->reuse->suffix);
}

/* A stage of run r, in its folder: the program on the run's case. */
static void stage_job(pl_job *j, const char *bindir, const char *prog, size_t r)
{
    j->run = r;
    snprintf(j->log, sizeof j->log, "log.txt");
    job_word(j, "%s/%s", bindir, prog);
    job_word(j, "case.yaml");
}

static void track_job(pl_job *j, const char *bindir, size_t r, const pl_stage *g)
{
    stage_job(j, bindir, "track2d", r);
    job_word(j, "-o");
    job_word(j, "load.tsv");
    if (strcmp(g->track_option, "-o") != 0) {
        job_word(j, "%s", g->track_option);
        job_word(j, "%s", g->record);
    }
    job_word(j, "--no-follow");
    job_word(j, "--no-progress");
}

/* A ground stage's run: ground2d by time stepping (response NULL) or
   convolution; ground3d. */
static void ground_job(pl_job *j, const char *bindir, size_t r, const pl_stage *g,
                       const char *response)
{
    stage_job(j, bindir, g->program, r);
    job_word(j, "--load");
    job_word(j, "%s", g->record);
    if (response) {
        job_word(j, "--response");
        job_word(j, "../../responses/%s", response);
    }
    job_word(j, "--history");
    job_word(j, "velocity.tsv");
    job_word(j, "--surface");
    job_word(j, "surface.tsv");
    job_word(j, "-o");
    job_word(j, "ppv.tsv");
    job_word(j, "--no-follow");
    job_word(j, "--no-progress");
}

/*
 * Which grounds' responses serve them (current[g]: the file is there and
 * fits; remade: a record of one of its runs was made anew now), and each
 * ground's fingerprint, the value its runs' tables hold when current.
 */
static int check_responses(pl_folder *f, pl_grounds *gr, const int *tracked, int *current,
                           rv_err *e)
{
    size_t g, k;
    int rc, resp_fd = -1;
    if ((rc = responses_folder(f, 1, &resp_fd, e)))
        return rc;
    remove_temporaries(resp_fd, is_response_temporary);
    for (g = 0; g < gr->n; g++) {
        pl_ground *G = &gr->g[g];
        char name[64];
        int remade = 0;
        for (k = 0; k < G->n_runs; k++)
            remade |= tracked[G->runs[k]];
        response_name(g, G, name, sizeof name);
        current[g] = G->stage->reuse->current(resp_fd, name, G, remade);
        if (!G->stage->reuse->fingerprint(resp_fd, name, G, current[g], G->fingerprint,
                                          sizeof G->fingerprint))
            G->fingerprint[0] = '\0';
    }
    close(resp_fd);
    return RV_OK;
}

/* Plan and run the unit responses of the grounds with runs to do on them
   (need[r] and shares[r]) whose file does not serve them; a failed one
   fails its runs.  Then the fingerprints of the new files. */
static int run_responses(pl_folder *f, const char *bindir, int jobs, int progress,
                         pl_grounds *gr, const int *need, const int *shares,
                         const int *current, pl_run_status *st, rv_err *e)
{
    pl_job *js = calloc(gr->n + 1, sizeof *js);
    size_t g, k, n = 0;
    int rc, resp_fd = -1;
    if (!js)
        return rv_fail(e, RV_EIO, "out of memory");
    if ((rc = responses_folder(f, 1, &resp_fd, e))) {
        free(js);
        return rc;
    }
    for (g = 0; g < gr->n; g++) {
        const pl_ground *G = &gr->g[g];
        char name[64];
        int wanted = 0;
        for (k = 0; k < G->n_runs; k++)
            wanted |= need[G->runs[k]] && shares[G->runs[k]];
        if (!wanted || current[g])
            continue;
        js[n].run = g;
        js[n].in_responses = 1;
        snprintf(js[n].log, sizeof js[n].log, "ground-%03zu.log", g + 1);
        unlinkat(resp_fd, js[n].log, 0);
        response_name(g, G, name, sizeof name);
        job_word(&js[n], "%s/%s", bindir, G->stage->program);
        job_word(&js[n], "../runs/%04zu/case.yaml", G->runs[0] + 1);
        job_word(&js[n], "--unit-response");
        job_word(&js[n], "%s", name);
        for (k = 0; k < G->n_runs; k++)
            job_word(&js[n], "../runs/%04zu/%s", G->runs[k] + 1, G->stage->record);
        job_word(&js[n], "--no-follow");
        job_word(&js[n], "--no-progress");
        n++;
    }
    rc = run_jobs(f, js, n, jobs, progress, "ground responses", e);
    for (k = 0; k < n; k++) {
        char msg[512] = "", name[64];
        size_t i;
        FILE *in;
        pl_ground *G = &gr->g[js[k].run];
        response_name(js[k].run, G, name, sizeof name);
        if (js[k].code == 0) {
            if (!G->stage->reuse->fingerprint(resp_fd, name, G, 1, G->fingerprint,
                                              sizeof G->fingerprint))
                G->fingerprint[0] = '\0';
            continue;
        }
        if ((in = pl_fopen_regular(resp_fd, js[k].log))) {
            last_line(in, msg, sizeof msg);
            fclose(in);
        }
        for (i = 0; i < G->n_runs; i++) {
            size_t r = G->runs[i];
            if (!need[r] || !shares[r])
                continue;
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = js[k].code;
            snprintf(st[r].message, sizeof st[r].message, "its ground's response "
                     "failed: %.400s", msg);
        }
    }
    close(resp_fd);
    jobs_free(js, gr->n + 1);
    return rc;
}

/* The ground stages: with reuse, group the runs by ground, compute the
   responses the runs need, then convolve; else time-step every run. */
static int run_grounds(const pl_sweep *s, pl_folder *f, const char *bindir, int jobs,
                       int reuse, int progress, const int *tracked, pl_run_status *st,
                       rv_err *e)
{
    int *has_record = calloc(s->n_runs + 1, sizeof *has_record);
    int *need = calloc(s->n_runs + 1, sizeof *need);
    int *shares = calloc(s->n_runs + 1, sizeof *shares);
    int *current = calloc(s->n_runs + 1, sizeof *current);
    const pl_stage **stage = calloc(s->n_runs + 1, sizeof *stage);
    char (*why)[512] = calloc(s->n_runs + 1, sizeof *why);
    pl_job *js = calloc(s->n_runs + 1, sizeof *js);
    pl_grounds gr;
    size_t r, n = 0;
    int rc = RV_OK;
    memset(&gr, 0, sizeof gr);
    if (!has_record || !need || !shares || !current || !why || !js || !stage) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    /* Only the stages that reuse a unit response are grouped by ground. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++)
        if ((rc = pl_stage_of_run(s, r, &stage[r], e)) == RV_OK)
            has_record[r] = st[r].state != PL_RUN_FAILED && stage[r]->reuse;
    if (rc)
        goto done;
    if (reuse && ((rc = pl_grounds_find(s, f, stage, has_record, why, &gr, e)) ||
                  (rc = check_responses(f, &gr, tracked, current, e))))
        goto done;
    for (r = 0; r < s->n_runs; r++) {
        const pl_ground *G;
        if (st[r].state == PL_RUN_FAILED)
            continue;
        if (reuse && has_record[r] && gr.of_run[r] == (size_t)-1) {
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = RV_EINPUT;
            snprintf(st[r].message, sizeof st[r].message, "%s", why[r]);
            continue;
        }
        /* A ground of fewer runs than its stage's response pays for
           computes its own. */
        G = reuse && has_record[r] ? &gr.g[gr.of_run[r]] : NULL;
        shares[r] = G && G->n_runs >= G->stage->reuse->min_runs;
        need[r] = tracked[r] || !ground_current(f, r, stage[r], shares[r] ? G->fingerprint : NULL);
    }
    if (reuse && (rc = run_responses(f, bindir, jobs, progress, &gr, need, shares, current,
                                     st, e)))
        goto done;
    for (r = 0; r < s->n_runs; r++) {
        char resp[64];
        if (!need[r] || st[r].state == PL_RUN_FAILED)
            continue;
        if (shares[r])
            response_name(gr.of_run[r], &gr.g[gr.of_run[r]], resp, sizeof resp);
        ground_job(&js[n++], bindir, r, stage[r], shares[r] ? resp : NULL);
    }
    rc = run_jobs(f, js, n, jobs, progress, reuse ? "ground stages (with unit responses)"
                                                  : "ground stages", e);
    note_failures(f, js, n, st);
    for (r = 0; r < s->n_runs; r++)
        if (st[r].state != PL_RUN_FAILED && !need[r] && !tracked[r])
            st[r].state = PL_RUN_REUSED;
done:
    if (js)
        jobs_free(js, s->n_runs + 1);
    pl_grounds_free(&gr);
    free(stage);
    free(has_record);
    free(need);
    free(shares);
    free(current);
    free(why);
    return rc;
}

int pl_exec_runs(const pl_sweep *s, pl_folder *f, const char *bindir, int jobs,
                 int reuse, int progress, pl_run_status *st, rv_err *e)
{
    int *tracked = calloc(s->n_runs + 1, sizeof *tracked);
    pl_job *js = calloc(s->n_runs + 1, sizeof *js);
    size_t r, n = 0;
    int rc;
    memset(st, 0, s->n_runs * sizeof *st);
    if (!tracked || !js) {
        free(tracked);
        free(js);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    if ((rc = write_spec(s, f, e)))
        goto done;
    /* The track stage of every run whose case changed or lacks its load. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        const pl_stage *g;
        int unchanged = 0;
        if ((rc = pl_stage_of_run(s, r, &g, e)) || (rc = prepare(s, f, r, &unchanged, e)))
            break;
        if (unchanged && pl_folder_run_has(f, r, "load.tsv") &&
            pl_folder_run_has(f, r, g->record))
            continue;
        tracked[r] = 1;
        track_job(&js[n++], bindir, r, g);
    }
    if (rc == RV_OK)
        rc = run_jobs(f, js, n, jobs, progress, "track2d", e);
    note_failures(f, js, n, st);
    if (rc == RV_OK)
        rc = run_grounds(s, f, bindir, jobs, reuse, progress, tracked, st, e);
done:
    jobs_free(js, s->n_runs + 1);
    free(tracked);
    return rc;
}
