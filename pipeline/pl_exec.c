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

/* What the stages write in a run folder (the track records of every
   stage of pl_stage.c, then the ground stages' tables); log.txt last. */
static const char *const run_outputs[] = {"load.tsv",        "forces.tsv",     "signals.tsv",
                                          "power.tsv",       "sound-power.tsv",
                                          "receptance.tsv",  "sleeper-velocity.tsv",
                                          "ppv.tsv",         "surface.tsv",    "velocity.tsv",
                                          "log.txt"};
#define N_RUN_OUTPUTS (sizeof run_outputs / sizeof run_outputs[0])
/* Those the ground stage writes (a run without one has none of them). */
static const char *const ground_outputs[] = {"ppv.tsv", "surface.tsv", "velocity.tsv"};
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

/* Whether a run on stage g has output name: a track record only for the
   stage whose track program writes it, the ground stage's tables only
   when it has a program. */
static int stage_writes(const pl_stage *g, const char *name)
{
    size_t i;
    for (i = 0; i < sizeof ground_outputs / sizeof ground_outputs[0]; i++)
        if (strcmp(name, ground_outputs[i]) == 0)
            return g->program != NULL;
    return !pl_stage_track_record(name) || pl_stage_keeps(g, name);
}

/* Whether run r (on stage g) has what its track stage writes: the primary
   record and every record its stage keeps. */
static int track_done(pl_folder *f, size_t r, const pl_stage *g)
{
    size_t k;
    if (!pl_folder_run_has(f, r, g->primary.name))
        return 0;
    for (k = 0; k < PL_STAGE_KEPT && g->kept[k].name; k++)
        if (!pl_folder_run_has(f, r, g->kept[k].name))
            return 0;
    return 1;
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

/* FNV-1a 64 of a file's bytes and its size; 0 if it cannot be read. */
static int file_sum(int dfd, const char *name, unsigned long long *sum, long long *size)
{
    unsigned char buf[65536];
    size_t got, i;
    FILE *in = pl_fopen_regular(dfd, name);
    unsigned long long h = 14695981039346656037ull;
    long long n = 0;
    int ok;
    if (!in)
        return 0;
    while ((got = fread(buf, 1, sizeof buf, in)) > 0) {
        for (i = 0; i < got; i++)
            h = (h ^ buf[i]) * 1099511628211ull;
        n += (long long)got;
    }
    ok = !ferror(in);
    fclose(in);
    *sum = h;
    *size = n;
    return ok;
}

/*
 * The first output of run folder dfd whose checksum is not the one its
 * run recorded (PL_RUN_SUMS), or NULL: every output listed is as written
 * (or gone: a missing output is run again anyway).  A folder without the
 * file (a run killed before the pipeline recorded it) is trusted as
 * before.
 */
static const char *edited_output(int dfd)
{
    FILE *in = pl_fopen_regular(dfd, PL_RUN_SUMS);
    char line[256], name[64];
    const char *edited = NULL;
    if (!in)
        return NULL;
    while (!edited && fgets(line, sizeof line, in)) {
        unsigned long long want, got;
        long long want_n, got_n;
        size_t i;
        if (sscanf(line, "%63[^\t]\t%llx\t%lld", name, &want, &want_n) != 3)
            continue;
        for (i = 0; i < N_RUN_RESULTS; i++)
            if (strcmp(name, run_outputs[i]) == 0 && is_regular(dfd, name) &&
                (!file_sum(dfd, name, &got, &got_n) || got != want || got_n != want_n))
                edited = run_outputs[i];
    }
    fclose(in);
    return edited;
}

/* Record the checksums of run r's outputs (after its stages); rewritten
   only when they changed. */
static int write_sums(pl_folder *f, size_t r, rv_err *e)
{
    char text[1024];
    size_t i, used = 0;
    int dfd, rc;
    rv_out o;
    if ((rc = pl_folder_run(f, r, 0, &dfd, e)))
        return rc;
    text[0] = '\0';
    for (i = 0; i < N_RUN_RESULTS; i++) {
        unsigned long long sum;
        long long n;
        if (file_sum(dfd, run_outputs[i], &sum, &n))
            used += (size_t)snprintf(text + used, sizeof text - used, "%s\t%016llx\t%lld\n",
                                     run_outputs[i], sum, n);
    }
    if (!file_equals(dfd, PL_RUN_SUMS, text) &&
        (rc = rv_out_openat(&o, dfd, PL_RUN_SUMS, e)) == RV_OK) {
        fputs(text, o.f);
        rc = rv_out_commit(&o, e);
    }
    close(dfd);
    return rc;
}

/*
 * Write run r's case.yaml.  *unchanged: the folder already held this very
 * case, so its outputs (those present) belong to it; otherwise they are
 * removed, so old outputs cannot pass for new ones.  An output changed
 * since its run wrote it counts as a changed case (its name in edited).
 */
static int prepare(const pl_sweep *s, pl_folder *f, size_t r, int *unchanged,
                   char *edited, size_t edited_size, rv_err *e)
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
    if (*unchanged) {
        const char *changed = edited_output(dfd);
        if (changed) {
            snprintf(edited, edited_size, "%s", changed);
            *unchanged = 0;
        }
    }
    if (!*unchanged) {
        for (i = 0; i < N_RUN_OUTPUTS; i++)
            unlinkat(dfd, run_outputs[i], 0);
        unlinkat(dfd, PL_RUN_SUMS, 0);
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

/* Whether a log line is a stage's warning (`PROG: warning: …`, or with the
   place of a value, `PROG: FILE:L:C: warning: …`) or its closing line
   (`PROG: wrote …`): neither says why a run failed (a run killed in its
   ground stage did not fail in the track stage that wrote its record). */
static int is_stage_note(const char *line)
{
    static const char *const progs[] = {"track2d: ", "trackfreq: ", "ground2d: ",
                                        "ground3d: "};
    size_t i;
    for (i = 0; i < sizeof progs / sizeof progs[0]; i++) {
        size_t n = strlen(progs[i]);
        if (strncmp(line, progs[i], n) != 0)
            continue;
        return strncmp(line + n, "warning", 7) == 0 || strncmp(line + n, "wrote ", 6) == 0 ||
               strstr(line + n, ": warning: ") != NULL;
    }
    return 0;
}

/* The last line of a log that is not a stage's note, for the failure
   report. */
static void last_line(FILE *f, char *buf, size_t size)
{
    char line[1024];
    buf[0] = '\0';
    while (fgets(line, sizeof line, f))
        if (!is_stage_note(line)) {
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

/* One stage's command: program, case, then option/file pairs (NULL-ended)
   and a flag (NULL: none), and its stderr appended to the log. */
static void emit_stage(FILE *out, const char *bindir, const char *prog, const char *rd,
                       const char *lock, const char *const *words, const char *flag)
{
    char p[8400];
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
    if (flag)
        fprintf(out, " %s", flag);
    /* The job holds the folder's lock shared while it runs: no pipeline
       tidies, merges or re-emits the folder under it. */
    fputs(" --no-follow --no-progress --lock ", out);
    rv_esc_shell(out, lock);
    fputs(" 2>>", out);
    snprintf(p, sizeof p, "%s/log.txt", rd);
    rv_esc_shell(out, p);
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
    const char *words[PL_STAGE_WORDS];
    size_t k, n = pl_stage_track_words(g, words, sizeof words / sizeof words[0]);
    stage_job(j, bindir, g->track, r);
    for (k = 0; k < n; k++)
        job_word(j, "%s", words[k]);
    if (g->track_flag)
        job_word(j, "%s", g->track_flag);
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

/* Whether run r is computed by an earlier run of the same physics
   (pl_sweep_check) and gets a copy of its outputs. */
static int is_copy(const pl_sweep *s, size_t r)
{
    return s->same_as && s->same_as[r] != r;
}

/*
 * What the ground stages are to do, decided once their records are there:
 * the grounds (with reuse), whether run r shares its ground's response
 * (shares[r]) and has its ground stage to run (need[r]), and whether ground
 * g's response is to be made (make[g]).  A local sweep carries it out at
 * once; emitted jobs write it to DIR/jobs/plan.tsv for the next phases.
 */
typedef struct ground_plan {
    pl_grounds gr;
    const pl_stage **stage;
    int *need, *shares, *make;
} ground_plan;

static void plan_free(ground_plan *p)
{
    pl_grounds_free(&p->gr);
    free(p->stage);
    free(p->need);
    free(p->shares);
    free(p->make);
    memset(p, 0, sizeof *p);
}

/* Plan the ground stages of the runs not failed in st (tracked[r]: its
   record was made anew); a run that cannot be grouped fails in st. */
static int plan_grounds(const pl_sweep *s, pl_folder *f, int reuse, const int *tracked,
                        pl_run_status *st, ground_plan *p, rv_err *e)
{
    int *has_record = calloc(s->n_runs + 1, sizeof *has_record);
    int *current = calloc(s->n_runs + 1, sizeof *current);
    char (*why)[512] = calloc(s->n_runs + 1, sizeof *why);
    size_t r, g, k;
    int rc = RV_OK;
    memset(p, 0, sizeof *p);
    p->need = calloc(s->n_runs + 1, sizeof *p->need);
    p->shares = calloc(s->n_runs + 1, sizeof *p->shares);
    p->make = calloc(s->n_runs + 1, sizeof *p->make);
    p->stage = calloc(s->n_runs + 1, sizeof *p->stage);
    if (!has_record || !current || !why || !p->need || !p->shares || !p->make || !p->stage) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    /* Only the stages that reuse a unit response are grouped by ground. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++)
        if ((rc = pl_stage_of_run(s, r, &p->stage[r], e)) == RV_OK)
            has_record[r] = st[r].state != PL_RUN_FAILED && p->stage[r]->reuse &&
                            !is_copy(s, r);
    if (rc)
        goto done;
    if (reuse && ((rc = pl_grounds_find(s, f, p->stage, has_record, why, &p->gr, e)) ||
                  (rc = check_responses(f, &p->gr, tracked, current, e))))
        goto done;
    for (r = 0; r < s->n_runs; r++) {
        const pl_ground *G;
        if (st[r].state == PL_RUN_FAILED || is_copy(s, r))
            continue;
        if (reuse && has_record[r] && p->gr.of_run[r] == (size_t)-1) {
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = RV_EINPUT;
            snprintf(st[r].message, sizeof st[r].message, "%s", why[r]);
            continue;
        }
        /* A run without a ground stage is complete once its track stage
           is: nothing to plan (need stays 0). */
        if (!p->stage[r]->program)
            continue;
        /* A ground of fewer runs than its stage's response pays for
           computes its own. */
        G = reuse && has_record[r] ? &p->gr.g[p->gr.of_run[r]] : NULL;
        p->shares[r] = G && G->n_runs >= G->stage->reuse->min_runs;
        p->need[r] = tracked[r] ||
                     !ground_current(f, r, p->stage[r], p->shares[r] ? G->fingerprint : NULL);
    }
    for (g = 0; g < p->gr.n; g++) {
        const pl_ground *G = &p->gr.g[g];
        int wanted = 0;
        for (k = 0; k < G->n_runs; k++)
            wanted |= p->need[G->runs[k]] && p->shares[G->runs[k]];
        p->make[g] = wanted && !current[g];
    }
done:
    if (rc)
        plan_free(p);
    free(has_record);
    free(current);
    free(why);
    return rc;
}

/* The job making ground g's unit response, in DIR/responses: the stage on
   its first run's case, reading every one of its runs' records. */
static void response_job(pl_job *j, const char *bindir, size_t g, const pl_ground *G)
{
    char name[64];
    size_t k;
    j->run = g;
    j->in_responses = 1;
    snprintf(j->log, sizeof j->log, "ground-%03zu.log", g + 1);
    response_name(g, G, name, sizeof name);
    job_word(j, "%s/%s", bindir, G->stage->program);
    job_word(j, "../runs/%04zu/case.yaml", G->runs[0] + 1);
    job_word(j, "--unit-response");
    job_word(j, "%s", name);
    for (k = 0; k < G->n_runs; k++)
        job_word(j, "../runs/%04zu/%s", G->runs[k] + 1, G->stage->record);
    job_word(j, "--no-follow");
    job_word(j, "--no-progress");
}

/* The last line of ground g's response log, for the runs it fails. */
static void response_message(int resp_fd, size_t g, char *buf, size_t size)
{
    char log[64];
    FILE *in;
    buf[0] = '\0';
    snprintf(log, sizeof log, "ground-%03zu.log", g + 1);
    if ((in = pl_fopen_regular(resp_fd, log))) {
        last_line(in, buf, size);
        fclose(in);
    }
}

/* Run the planned responses; a failed one fails the runs that share it.
   Then the fingerprints of the new files. */
static int run_responses(pl_folder *f, const char *bindir, int jobs, int progress,
                         ground_plan *p, pl_run_status *st, rv_err *e)
{
    pl_grounds *gr = &p->gr;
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
        if (!p->make[g])
            continue;
        response_job(&js[n], bindir, g, &gr->g[g]);
        unlinkat(resp_fd, js[n].log, 0);
        n++;
    }
    rc = run_jobs(f, js, n, jobs, progress, "ground responses", e);
    for (k = 0; k < n; k++) {
        char msg[512], name[64];
        size_t i;
        pl_ground *G = &gr->g[js[k].run];
        response_name(js[k].run, G, name, sizeof name);
        if (js[k].code == 0) {
            if (!G->stage->reuse->fingerprint(resp_fd, name, G, 1, G->fingerprint,
                                              sizeof G->fingerprint))
                G->fingerprint[0] = '\0';
            continue;
        }
        response_message(resp_fd, js[k].run, msg, sizeof msg);
        for (i = 0; i < G->n_runs; i++) {
            size_t r = G->runs[i];
            if (!p->need[r] || !p->shares[r])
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

/* Copy file name of run q's folder into run r's (dfd), replaced whole. */
static int copy_output(pl_folder *f, size_t q, int dfd, const char *name, rv_err *e)
{
    char buf[65536];
    size_t got;
    FILE *in;
    rv_out o;
    int rc;
    if ((rc = pl_folder_read_run(f, q, name, &in, e)))
        return rc;
    if ((rc = rv_out_openat(&o, dfd, name, e))) {
        fclose(in);
        return rc;
    }
    while ((got = fread(buf, 1, sizeof buf, in)) > 0)
        fwrite(buf, 1, got, o.f);
    if (ferror(in)) {
        fclose(in);
        rv_out_abort(&o);
        return rv_fail(e, RV_EIO, "runs/%04zu/%s: read error", q + 1, name);
    }
    fclose(in);
    return rv_out_commit(&o, e);
}

/* Run r gets run q's outputs (replaced whole; one q lacks is removed) and
   a log that says so. */
static int copy_run(pl_folder *f, size_t q, size_t r, rv_err *e)
{
    size_t i;
    int dfd, rc;
    FILE *log;
    if ((rc = pl_folder_run(f, r, 0, &dfd, e)))
        return rc;
    for (i = 0; i < N_RUN_RESULTS && rc == RV_OK; i++)
        if (pl_folder_run_has(f, q, run_outputs[i]))
            rc = copy_output(f, q, dfd, run_outputs[i], e);
        else
            unlinkat(dfd, run_outputs[i], 0);
    if (rc == RV_OK) {
        int lfd = openat(dfd, "log.txt", O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW |
                         O_CLOEXEC, 0666);
        if (lfd >= 0 && (log = fdopen(lfd, "w"))) {
            fprintf(log, "pipeline: the same physics as run %zu: its outputs are "
                    "copied from runs/%04zu\n", q + 1, q + 1);
            fclose(log);
        } else if (lfd >= 0) {
            close(lfd);
        }
    }
    close(dfd);
    return rc;
}

/*
 * The runs that repeat an earlier run's physics get its outputs: the same
 * bytes the stages would have written (their case differs only in
 * settings nothing reads), and its state; a note in their log says so.
 */
static int copy_same(const pl_sweep *s, pl_folder *f, pl_run_status *st, rv_err *e)
{
    size_t r;
    int rc = RV_OK;
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        if (!is_copy(s, r))
            continue;
        st[r] = st[s->same_as[r]];
        if (st[r].state != PL_RUN_FAILED)
            rc = copy_run(f, s->same_as[r], r, e);
    }
    return rc;
}

/* Run r's ground stage as planned: with its ground's response or its own. */
static void planned_ground_job(pl_job *j, const char *bindir, const ground_plan *p, size_t r)
{
    char resp[64];
    if (p->shares[r])
        response_name(p->gr.of_run[r], &p->gr.g[p->gr.of_run[r]], resp, sizeof resp);
    ground_job(j, bindir, r, p->stage[r], p->shares[r] ? resp : NULL);
}

/* The ground stages: with reuse, group the runs by ground, compute the
   responses the runs need, then convolve; else time-step every run. */
static int run_grounds(const pl_sweep *s, pl_folder *f, const char *bindir, int jobs,
                       int reuse, int progress, const int *tracked, pl_run_status *st,
                       rv_err *e)
{
    pl_job *js = calloc(s->n_runs + 1, sizeof *js);
    ground_plan p;
    size_t r, n = 0;
    int rc;
    if (!js)
        return rv_fail(e, RV_EIO, "out of memory");
    if ((rc = plan_grounds(s, f, reuse, tracked, st, &p, e))) {
        free(js);
        return rc;
    }
    if (reuse && (rc = run_responses(f, bindir, jobs, progress, &p, st, e)))
        goto done;
    for (r = 0; r < s->n_runs; r++)
        if (p.need[r] && st[r].state != PL_RUN_FAILED)
            planned_ground_job(&js[n++], bindir, &p, r);
    rc = run_jobs(f, js, n, jobs, progress, reuse ? "ground stages (with unit responses)"
                                                  : "ground stages", e);
    note_failures(f, js, n, st);
    for (r = 0; r < s->n_runs; r++)
        if (st[r].state != PL_RUN_FAILED && !p.need[r] && !tracked[r])
            st[r].state = PL_RUN_REUSED;
done:
    jobs_free(js, s->n_runs + 1);
    plan_free(&p);
    return rc;
}

int pl_exec_runs(const pl_sweep *s, pl_folder *f, const char *bindir, int jobs,
                 int reuse, int progress, pl_run_status *st, rv_err *e)
{
    int *tracked = calloc(s->n_runs + 1, sizeof *tracked);
    pl_job *js = calloc(s->n_runs + 1, sizeof *js);
    const char *what = "track2d";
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
    /* The track stage of every run whose case changed or lacks its record. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        const pl_stage *g;
        int unchanged = 0;
        if ((rc = pl_stage_of_run(s, r, &g, e)) ||
            (rc = prepare(s, f, r, &unchanged, st[r].edited, sizeof st[r].edited, e)))
            break;
        /* the progress names the program (one a sweep: pl_stage_check_sweep) */
        what = g->track;
        if (is_copy(s, r))
            continue;
        if (unchanged && track_done(f, r, g))
            continue;
        tracked[r] = 1;
        track_job(&js[n++], bindir, r, g);
    }
    if (rc == RV_OK)
        rc = run_jobs(f, js, n, jobs, progress, what, e);
    note_failures(f, js, n, st);
    if (rc == RV_OK)
        rc = run_grounds(s, f, bindir, jobs, reuse, progress, tracked, st, e);
    if (rc == RV_OK)
        rc = copy_same(s, f, st, e);
    for (r = 0; r < s->n_runs && rc == RV_OK; r++)
        if (st[r].state != PL_RUN_FAILED)
            rc = write_sums(f, r, e);
done:
    jobs_free(js, s->n_runs + 1);
    free(tracked);
    return rc;
}

/* ---- emitted jobs, in phases ---- */

#define JOBS_EMITTED "emitted.tsv"
#define JOBS_PLAN "plan.tsv"

static int jobs_folder(pl_folder *f, int create, int *fd, rv_err *e)
{
    char shown[4200];
    snprintf(shown, sizeof shown, "%s/jobs", f->path);
    return pl_folder_subdir(f->fd, "jobs", shown, create, fd, e);
}

/* phase-K.txt, or a temporary of one: what a new emit replaces. */
static int is_phase_file(const char *name)
{
    size_t n = strspn(name + (strncmp(name, "phase-", 6) == 0 ? 6 : 0), "0123456789");
    return strncmp(name, "phase-", 6) == 0 && n > 0 && strncmp(name + 6 + n, ".txt", 4) == 0 &&
           (name[10 + n] == '\0' || strncmp(name + 10 + n, ".tmp.", 5) == 0);
}

static int is_jobs_table(const char *name)
{
    return is_phase_file(name) || strncmp(name, JOBS_PLAN, strlen(JOBS_PLAN)) == 0 ||
           strncmp(name, JOBS_EMITTED, strlen(JOBS_EMITTED)) == 0;
}

/* `pipeline job STEP DIR [R]`: a job of phase 2 and after, one word each. */
static void emit_pipeline_job(FILE *out, const char *bindir, const pl_folder *f,
                              const char *step, size_t run)
{
    char p[4200];
    snprintf(p, sizeof p, "%s/pipeline", bindir);
    rv_esc_shell(out, p);
    fprintf(out, " job %s ", step);
    rv_esc_shell(out, f->abs);
    if (run)
        fprintf(out, " %zu", run);
    fputs(" --no-progress\n", out);
}

/* Track stage of run r as a shell command: the one a local sweep spawns,
   with absolute names, holding the folder's lock shared. */
static void emit_track(FILE *out, const char *bindir, const pl_folder *f, const char *lock,
                       size_t r, const pl_stage *g)
{
    const char *track[PL_STAGE_WORDS + 1];
    char rd[4200];
    /* NULL-ended, as emit_stage reads it */
    track[pl_stage_track_words(g, track, sizeof track / sizeof track[0] - 1)] = NULL;
    snprintf(rd, sizeof rd, "%s/runs/%04zu", f->abs, r + 1);
    emit_stage(out, bindir, g->track, rd, lock, track, g->track_flag);
    fputc('\n', out);
}

int pl_emit_jobs(const pl_sweep *s, pl_folder *f, const char *bindir, int reuse, FILE *out,
                 rv_err *e)
{
    int *tracked = calloc(s->n_runs + 1, sizeof *tracked);
    const pl_stage **stage = calloc(s->n_runs + 1, sizeof *stage);
    char lock[4200];
    size_t r, k, n_phases = 0;
    int rc, jfd = -1;
    rv_out o;
    if (!tracked || !stage) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    snprintf(lock, sizeof lock, "%s/.railvib-lock", f->abs);
    if ((rc = write_spec(s, f, e)))
        goto done;
    /* The track stage of every run whose case changed or lacks its load,
       as a local sweep decides. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        char edited[64] = "";
        int unchanged = 0;
        if ((rc = pl_stage_of_run(s, r, &stage[r], e)) ||
            (rc = prepare(s, f, r, &unchanged, edited, sizeof edited, e)))
            break;
        /* A run of the same physics as an earlier one is copied from it
           in the last phase. */
        tracked[r] = !is_copy(s, r) &&
                     !(unchanged && track_done(f, r, stage[r]));
    }
    if (rc || (rc = jobs_folder(f, 1, &jfd, e)))
        goto done;
    /* An earlier emit's phases and plan go: its jobs must not run on
       these runs. */
    remove_temporaries(jfd, is_jobs_table);
    if ((rc = rv_out_openat(&o, jfd, JOBS_EMITTED, e)))
        goto done;
    fprintf(o.f, "# railvib: pipeline --emit-jobs wrote this for the plan (pipeline job plan)\n"
                 "reuse\t%d\n", reuse);
    for (r = 0; r < s->n_runs; r++)
        if (tracked[r])
            fprintf(o.f, "tracked\t%zu\n", r + 1);
    if ((rc = rv_out_commit(&o, e)))
        goto done;
    /* 1: track stages; 2: the plan; 3: the unit responses (with reuse);
       4: the ground stages; 5: the copies of runs of the same physics as
       an earlier one (when there are any). */
    for (k = 1; k <= 5 && rc == RV_OK; k++) {
        char name[32];
        if ((k == 3 && !reuse) || (k == 5 && !s->n_same))
            continue;
        snprintf(name, sizeof name, "phase-%zu.txt", ++n_phases);
        if ((rc = rv_out_openat(&o, jfd, name, e)))
            break;
        for (r = 0; r < s->n_runs; r++) {
            if (k == 1 && tracked[r])
                emit_track(o.f, bindir, f, lock, r, stage[r]);
            else if (k == 3 && stage[r]->reuse)
                emit_pipeline_job(o.f, bindir, f, "response", r + 1);
            else if (k == 4 && !is_copy(s, r))
                emit_pipeline_job(o.f, bindir, f, "ground", r + 1);
            else if (k == 5 && is_copy(s, r))
                emit_pipeline_job(o.f, bindir, f, "copy", r + 1);
        }
        if (k == 2)
            emit_pipeline_job(o.f, bindir, f, "plan", 0);
        if ((rc = rv_out_commit(&o, e)))
            break;
        fprintf(out, "%s/jobs/%s\n", f->abs, name);
    }
done:
    if (jfd >= 0)
        close(jfd);
    free(tracked);
    free(stage);
    return rc;
}

static int is_directory(int dfd, const char *name)
{
    struct stat st;
    return fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode);
}

/* Append a line to run r's log (a job's reason to fail, for merge). */
static void log_append(pl_folder *f, size_t r, const char *msg)
{
    rv_err ignored;
    int dfd, fd;
    if (pl_folder_run(f, r, 0, &dfd, &ignored) != RV_OK)
        return;
    fd = openat(dfd, "log.txt", O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
        FILE *o = fdopen(fd, "a");
        if (o) {
            fprintf(o, "pipeline: %s\n", msg);
            fclose(o);
        } else {
            close(fd);
        }
    }
    close(dfd);
}

/* A jobs/ file's line, read: the words split at tabs (at most max). */
static size_t split_tabs(char *line, char **w, size_t max)
{
    size_t n = 0;
    line[strcspn(line, "\n")] = '\0';
    while (n < max) {
        w[n++] = line;
        if (!(line = strchr(line, '\t')))
            break;
        *line++ = '\0';
    }
    return n;
}

/* A run number 1..n_runs, as the jobs files write it. */
static int parse_run(const char *w, size_t n_runs, size_t *r)
{
    char *end;
    unsigned long v;
    if (*w < '1' || *w > '9')
        return 0;
    errno = 0;
    v = strtoul(w, &end, 10);
    if (*end || errno || v > n_runs)
        return 0;
    *r = v - 1;
    return 1;
}

static int jobs_file(pl_folder *f, int jfd, const char *name, FILE **in, rv_err *e)
{
    if ((*in = pl_fopen_regular(jfd, name)))
        return RV_OK;
    return rv_fail(e, RV_EIO, "%s/jobs/%s: cannot open: %s (run the phases in order, "
                   "from a pipeline --emit-jobs into this folder)", f->path, name,
                   errno == ENOENT ? "missing" : strerror(errno));
}

static int jobs_bad_line(pl_folder *f, const char *name, size_t line, rv_err *e)
{
    return rv_fail(e, RV_EIO, "%s/jobs/%s:%zu: not a line the pipeline wrote (edited?): "
                   "emit the jobs again", f->path, name, line);
}

/* Read jobs/emitted.tsv: reuse and the runs tracked by phase 1. */
static int read_emitted(const pl_sweep *s, pl_folder *f, int jfd, int *reuse, int *tracked,
                        rv_err *e)
{
    char line[256], *w[3];
    size_t no = 0, r;
    FILE *in;
    int rc = jobs_file(f, jfd, JOBS_EMITTED, &in, e), seen = 0;
    while (rc == RV_OK && fgets(line, sizeof line, in)) {
        size_t n;
        no++;
        if (line[0] == '#')
            continue;
        n = split_tabs(line, w, 3);
        if (n == 2 && strcmp(w[0], "reuse") == 0 && (!strcmp(w[1], "0") || !strcmp(w[1], "1"))) {
            *reuse = w[1][0] == '1';
            seen = 1;
        } else if (n == 2 && strcmp(w[0], "tracked") == 0 && parse_run(w[1], s->n_runs, &r)) {
            tracked[r] = 1;
        } else {
            rc = jobs_bad_line(f, JOBS_EMITTED, no, e);
        }
    }
    if (in)
        fclose(in);
    if (rc == RV_OK && !seen)
        rc = jobs_bad_line(f, JOBS_EMITTED, no, e);
    return rc;
}

/* Phase 2: group the runs whose records phase 1 made, decide, write. */
static int job_plan(const pl_sweep *s, pl_folder *f, int jfd, rv_err *e)
{
    int *tracked = calloc(s->n_runs + 1, sizeof *tracked);
    pl_run_status *st = calloc(s->n_runs + 1, sizeof *st);
    ground_plan p;
    size_t r, g, k;
    int rc, reuse = 1;
    rv_out o;
    memset(&p, 0, sizeof p);
    if (!tracked || !st) {
        free(tracked);
        free(st);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    if ((rc = read_emitted(s, f, jfd, &reuse, tracked, e)))
        goto done;
    /* A track job that failed left no record (its case had changed, so
       the old outputs went when it was emitted). */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        const pl_stage *g_;
        if ((rc = pl_stage_of_run(s, r, &g_, e)))
            break;
        if (!track_done(f, r, g_)) {
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = RV_EIO;
            last_message(f, r, st[r].message, sizeof st[r].message);
            if (!st[r].message[0])
                snprintf(st[r].message, sizeof st[r].message, "its track stage did not "
                         "write its record (the job of phase 1 did not run, or failed)");
        }
    }
    if (rc || (rc = plan_grounds(s, f, reuse, tracked, st, &p, e)))
        goto done;
    unlinkat(jfd, JOBS_PLAN, 0);
    if ((rc = rv_out_openat(&o, jfd, JOBS_PLAN, e)))
        goto done;
    fprintf(o.f, "# railvib: the ground stages' plan (pipeline job plan); the jobs of the "
                 "next phases read it\n# run R ground shares need code message; ground G "
                 "make runs\n");
    for (r = 0; r < s->n_runs; r++) {
        char msg[512];
        size_t i;
        snprintf(msg, sizeof msg, "%s", st[r].message);
        for (i = 0; msg[i]; i++)
            if (msg[i] == '\t' || msg[i] == '\n' || msg[i] == '\r')
                msg[i] = ' ';
        fprintf(o.f, "run\t%zu\t%zu\t%d\t%d\t%d\t%s\n", r + 1,
                reuse && p.gr.of_run && p.gr.of_run[r] != (size_t)-1 ? p.gr.of_run[r] + 1 : 0,
                p.shares[r], p.need[r], st[r].state == PL_RUN_FAILED ? st[r].exit_code : 0,
                msg);
    }
    for (g = 0; g < p.gr.n; g++) {
        fprintf(o.f, "ground\t%zu\t%d\t", g + 1, p.make[g]);
        for (k = 0; k < p.gr.g[g].n_runs; k++)
            fprintf(o.f, "%s%zu", k ? " " : "", p.gr.g[g].runs[k] + 1);
        fputc('\n', o.f);
    }
    rc = rv_out_commit(&o, e);
done:
    plan_free(&p);
    free(tracked);
    free(st);
    return rc;
}

/* The plan read back (with each run's code and message of a failure the
   plan found). */
static int read_plan(const pl_sweep *s, pl_folder *f, int jfd, ground_plan *p, int *code,
                     char (*msg)[512], rv_err *e)
{
    char line[2048], *w[8];
    size_t no = 0, r;
    FILE *in = NULL;
    int rc;
    memset(p, 0, sizeof *p);
    p->need = calloc(s->n_runs + 1, sizeof *p->need);
    p->shares = calloc(s->n_runs + 1, sizeof *p->shares);
    p->make = calloc(s->n_runs + 1, sizeof *p->make);
    p->stage = calloc(s->n_runs + 1, sizeof *p->stage);
    p->gr.g = calloc(s->n_runs + 1, sizeof *p->gr.g);
    p->gr.of_run = malloc((s->n_runs + 1) * sizeof *p->gr.of_run);
    if (!p->need || !p->shares || !p->make || !p->stage || !p->gr.g || !p->gr.of_run) {
        plan_free(p);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (r = 0; r < s->n_runs; r++)
        p->gr.of_run[r] = (size_t)-1;
    for (r = 0, rc = RV_OK; r < s->n_runs && rc == RV_OK; r++)
        rc = pl_stage_of_run(s, r, &p->stage[r], e);
    if (rc == RV_OK)
        rc = jobs_file(f, jfd, JOBS_PLAN, &in, e);
    while (rc == RV_OK && fgets(line, sizeof line, in)) {
        size_t n, g;
        no++;
        if (line[0] == '#')
            continue;
        n = split_tabs(line, w, 8);
        if (n == 7 && strcmp(w[0], "run") == 0 && parse_run(w[1], s->n_runs, &r)) {
            g = strtoul(w[2], NULL, 10);
            p->shares[r] = w[3][0] == '1';
            p->need[r] = w[4][0] == '1';
            code[r] = atoi(w[5]);
            snprintf(msg[r], sizeof msg[r], "%s", w[6]);
            if (g > s->n_runs || (p->shares[r] && !g)) {
                rc = jobs_bad_line(f, JOBS_PLAN, no, e);
                break;
            }
            p->gr.of_run[r] = g ? g - 1 : (size_t)-1;
        } else if (n == 4 && strcmp(w[0], "ground") == 0 &&
                   (g = strtoul(w[1], NULL, 10)) == p->gr.n + 1 && g <= s->n_runs) {
            pl_ground *G = &p->gr.g[p->gr.n++];
            char *word = w[3], *end;
            p->make[g - 1] = w[2][0] == '1';
            if (!(G->runs = calloc(s->n_runs + 1, sizeof *G->runs))) {
                rc = rv_fail(e, RV_EIO, "out of memory");
                break;
            }
            while (*word && G->n_runs < s->n_runs) {
                size_t v = strtoul(word, &end, 10);
                if (end == word || v < 1 || v > s->n_runs)
                    break;
                G->runs[G->n_runs++] = v - 1;
                word = *end == ' ' ? end + 1 : end;
            }
            if (*word || !G->n_runs) {
                rc = jobs_bad_line(f, JOBS_PLAN, no, e);
                break;
            }
            G->stage = p->stage[G->runs[0]];
        } else {
            rc = jobs_bad_line(f, JOBS_PLAN, no, e);
        }
    }
    if (in)
        fclose(in);
    /* Every shared ground is in the file, and of a stage that reuses. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++)
        if (p->gr.of_run[r] != (size_t)-1 &&
            (p->gr.of_run[r] >= p->gr.n || !p->stage[r]->reuse))
            rc = jobs_bad_line(f, JOBS_PLAN, no, e);
    if (rc)
        plan_free(p);
    return rc;
}

/* The last phase's: run r repeats an earlier run's physics and gets its
   outputs, as a local sweep copies them (nothing when r is no copy). */
static int job_copy(const pl_sweep *s, pl_folder *f, size_t r, rv_err *e)
{
    const pl_stage *g;
    size_t q;
    int rc;
    if (!is_copy(s, r))
        return RV_OK;
    q = s->same_as[r];
    if ((rc = pl_stage_of_run(s, q, &g, e)))
        return rc;
    if (missing_output(f, q, g)) {
        char msg[600];
        snprintf(msg, sizeof msg, "the same physics as run %zu, which did not complete",
                 q + 1);
        log_append(f, r, msg);
        return rv_fail(e, RV_EIO, "run %zu: %s", r + 1, msg);
    }
    if ((rc = copy_run(f, q, r, e)) == RV_OK)
        rc = write_sums(f, r, e);
    return rc;
}

/* One job of ours, run to its end: its exit code as ours, with message. */
static int run_one(pl_folder *f, pl_job *j, const char *what, rv_err *e)
{
    int rc = run_jobs(f, j, 1, 1, 0, what, e);
    if (rc == RV_OK && j->code != 0)
        rc = rv_fail(e, j->code >= 2 && j->code <= 5 ? j->code : RV_ENUM,
                     "%s failed with exit code %d (see its log)", what, j->code);
    return rc;
}

int pl_job_run(const pl_sweep *s, pl_folder *f, const char *bindir, const char *step,
               size_t run, rv_err *e)
{
    int *code = NULL, rc, jfd = -1, resp_fd = -1;
    char (*msg)[512] = NULL;
    ground_plan p;
    pl_job *j = NULL;
    size_t r = run - 1, g;
    memset(&p, 0, sizeof p);
    if (strcmp(step, "plan") != 0 && (run < 1 || run > s->n_runs))
        return rv_fail(e, RV_EUSAGE, "job %s: run %zu is not one of the sweep's 1 to %zu",
                       step, run, s->n_runs);
    if (!is_directory(f->fd, "jobs"))
        return rv_fail(e, RV_EIO, "%s has no jobs (no jobs/ folder): emit them first, with "
                       "pipeline --emit-jobs SWEEP -o %s", f->path, f->path);
    if ((rc = jobs_folder(f, 0, &jfd, e)))
        return rc;
    if (strcmp(step, "plan") == 0) {
        rc = job_plan(s, f, jfd, e);
        close(jfd);
        return rc;
    }
    if (strcmp(step, "copy") == 0) {
        close(jfd);
        return job_copy(s, f, run - 1, e);
    }
    code = calloc(s->n_runs + 1, sizeof *code);
    msg = calloc(s->n_runs + 1, sizeof *msg);
    j = calloc(1, sizeof *j);
    if (!code || !msg || !j)
        rc = rv_fail(e, RV_EIO, "out of memory");
    if (rc || (rc = read_plan(s, f, jfd, &p, code, msg, e)))
        goto done;
    if (strcmp(step, "response") == 0) {
        char what[64];
        /* The ground whose first run this is, when its response is to be
           made; the others' lines do nothing. */
        for (g = 0; g < p.gr.n && p.gr.g[g].runs[0] != r; g++)
            ;
        if (g == p.gr.n || !p.make[g])
            goto done;
        if ((rc = responses_folder(f, 1, &resp_fd, e)))
            goto done;
        response_job(j, bindir, g, &p.gr.g[g]);
        unlinkat(resp_fd, j->log, 0);
        snprintf(what, sizeof what, "the unit response of ground %03zu", g + 1);
        rc = run_one(f, j, what, e);
    } else {
        char what[64], name[64], why[600];
        snprintf(what, sizeof what, "run %zu's ground stage", run);
        if (code[r]) {
            log_append(f, r, msg[r]);
            rc = rv_fail(e, code[r] >= 2 && code[r] <= 5 ? code[r] : RV_ENUM, "run %zu: %s",
                         run, msg[r]);
            goto done;
        }
        if (!p.need[r]) {
            rc = write_sums(f, r, e);
            goto done;
        }
        if (p.shares[r]) {
            g = p.gr.of_run[r];
            response_name(g, &p.gr.g[g], name, sizeof name);
            if ((rc = responses_folder(f, 0, &resp_fd, e)))
                goto done;
            if (!is_regular(resp_fd, name)) {
                response_message(resp_fd, g, why, sizeof why);
                snprintf(msg[r], sizeof msg[r], "its ground's response failed: %.400s",
                         *why ? why : "its job of the previous phase did not run");
                log_append(f, r, msg[r]);
                rc = rv_fail(e, RV_EIO, "run %zu: %s", run, msg[r]);
                goto done;
            }
        }
        planned_ground_job(j, bindir, &p, r);
        if ((rc = run_one(f, j, what, e)) == RV_OK)
            rc = write_sums(f, r, e);
    }
done:
    if (resp_fd >= 0)
        close(resp_fd);
    close(jfd);
    if (j)
        jobs_free(j, 1);
    plan_free(&p);
    free(code);
    free(msg);
    return rc;
}
