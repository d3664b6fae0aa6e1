#include "pl_exec.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "g2_response.h"
#include "pl_ground.h"
#include "rv_out.h"

extern char **environ;

int pl_bindir(char *buf, size_t size, rv_err *e)
{
    ssize_t n = readlink("/proc/self/exe", buf, size - 1);
    char *slash;
    const char *env = getenv("RAILVIB_BIN");
    if (env && *env) {
        snprintf(buf, size, "%s", env);
        return RV_OK;
    }
    if (n <= 0)
        return rv_fail(e, RV_EIO, "cannot find the program folder (set RAILVIB_BIN)");
    buf[n] = '\0';
    slash = strrchr(buf, '/');
    if (slash)
        *slash = '\0';
    return RV_OK;
}

void pl_run_dir(const char *dir, size_t r, char *buf, size_t size)
{
    snprintf(buf, size, "%s/runs/%04zu", dir, r + 1);
}

static int mkdirs(const char *path, rv_err *e)
{
    char tmp[4096];
    size_t i, len = strlen(path);
    if (len >= sizeof tmp)
        return rv_fail(e, RV_EIO, "%s: path too long", path);
    memcpy(tmp, path, len + 1);
    for (i = 1; i <= len; i++) {
        if (tmp[i] == '/' || tmp[i] == '\0') {
            char c = tmp[i];
            tmp[i] = '\0';
            if (mkdir(tmp, 0755) != 0 && errno != EEXIST)
                return rv_fail(e, RV_EIO, "%s: cannot create: %s", tmp, strerror(errno));
            tmp[i] = c;
        }
    }
    return RV_OK;
}

static int file_equals(const char *path, const char *text)
{
    FILE *f = fopen(path, "rb");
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

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The first output of a run's stages missing from rd, or NULL: a run is
   complete when every one is there. */
static const char *missing_output(const char *rd)
{
    static const char *const outputs[] = {"load.tsv", "ppv.tsv", "surface.tsv",
                                          "velocity.tsv"};
    char path[4200];
    size_t i;
    for (i = 0; i < sizeof outputs / sizeof outputs[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", rd, outputs[i]);
        if (!exists(path))
            return outputs[i];
    }
    return NULL;
}

static int run_complete(const char *rd)
{
    return missing_output(rd) == NULL;
}

/* Remove temporaries NAME.tmp.XXXXXX that a killed stage (SIGKILL) left in
   rd: no stage of this run is running now. */
static void remove_stale_temporaries(const char *rd)
{
    DIR *d = opendir(rd);
    struct dirent *de;
    char path[4400];
    if (!d)
        return;
    while ((de = readdir(d)))
        if (strstr(de->d_name, ".tmp.")) {
            snprintf(path, sizeof path, "%s/%s", rd, de->d_name);
            unlink(path);
        }
    closedir(d);
}

static void remove_outputs(const char *rd)
{
    static const char *const names[] = {"load.tsv", "ppv.tsv", "surface.tsv",
                                        "velocity.tsv", "log.txt"};
    char path[4200];
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", rd, names[i]);
        unlink(path);
    }
}

/*
 * Write run r's case.yaml.  *unchanged: the folder already held this very
 * case, so its outputs (those present) belong to it; otherwise they are
 * removed, so old outputs cannot pass for new ones.
 */
static int prepare(const pl_sweep *s, const char *dir, size_t r, int *unchanged,
                   rv_err *e)
{
    char rd[4096], path[4200], *text = NULL;
    rv_out o;
    int rc;
    pl_run_dir(dir, r, rd, sizeof rd);
    if ((rc = mkdirs(rd, e)) || (rc = pl_sweep_case(s, r, &text, e)))
        return rc;
    remove_stale_temporaries(rd);
    snprintf(path, sizeof path, "%s/case.yaml", rd);
    *unchanged = file_equals(path, text);
    if (*unchanged) {
        free(text);
        return RV_OK;
    }
    remove_outputs(rd);
    rc = rv_out_open(&o, path, e);
    if (rc == RV_OK) {
        fputs(text, o.f);
        rc = rv_out_commit(&o, e);
    }
    free(text);
    return rc;
}

/* The last line of a log that is not a warning, for the failure report. */
static void last_line(const char *path, char *buf, size_t size)
{
    char line[1024];
    FILE *f;
    buf[0] = '\0';
    if (!(f = fopen(path, "r")))
        return;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "track2d: warning", 16) != 0 &&
            strncmp(line, "ground2d: warning", 17) != 0)
        {
            size_t n = strlen(line);
            if (n >= size)
                n = size - 1;
            memcpy(buf, line, n);
            buf[n] = '\0';
        }
    fclose(f);
    buf[strcspn(buf, "\n")] = '\0';
}

static void last_message(const char *dir, size_t r, char *buf, size_t size)
{
    char rd[4096], path[4200];
    pl_run_dir(dir, r, rd, sizeof rd);
    snprintf(path, sizeof path, "%s/log.txt", rd);
    last_line(path, buf, size);
}

static int write_spec(const pl_sweep *s, const char *dir, rv_err *e)
{
    char path[4200];
    rv_out o;
    int rc;
    snprintf(path, sizeof path, "%s/sweep.yaml", dir);
    if ((rc = rv_out_open(&o, path, e)))
        return rc;
    fputs("# The sweep as pipeline resolved it (base merged in): `pipeline merge`\n"
          "# reads it back.\n", o.f);
    if (rv_tree_write(s->spec, o.f) != RV_OK) {
        rv_out_abort(&o);
        return rv_fail(e, RV_EIO, "%s: a value is too long to write", path);
    }
    return rv_out_commit(&o, e);
}

int pl_prepare_all(const pl_sweep *s, const char *dir, int *reuse, rv_err *e)
{
    size_t r;
    int rc = mkdirs(dir, e);
    if (rc == RV_OK)
        rc = write_spec(s, dir, e);
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        int unchanged = 0;
        char rd[4096];
        rc = prepare(s, dir, r, &unchanged, e);
        pl_run_dir(dir, r, rd, sizeof rd);
        if (reuse)
            reuse[r] = unchanged && run_complete(rd);
    }
    return rc;
}

/* Print a word single-quoted for a POSIX shell. */
static void shell_word(FILE *f, const char *w)
{
    fputc('\'', f);
    for (; *w; w++) {
        if (*w == '\'')
            fputs("'\\''", f);
        else
            fputc(*w, f);
    }
    fputc('\'', f);
}

/* One stage's command: program, case, then option/file pairs (NULL-ended,
   a NULL file means a bare option), and its stderr appended to the log. */
static void emit_stage(FILE *f, const char *bindir, const char *prog, const char *rd,
                       const char *const *words)
{
    char p[4200];
    size_t k;
    snprintf(p, sizeof p, "%s/%s", bindir, prog);
    shell_word(f, p);
    snprintf(p, sizeof p, "%s/case.yaml", rd);
    fputc(' ', f);
    shell_word(f, p);
    for (k = 0; words[k]; k += 2) {
        fprintf(f, " %s ", words[k]);
        snprintf(p, sizeof p, "%s/%s", rd, words[k + 1]);
        shell_word(f, p);
    }
    fputs(" --no-progress 2>>", f);
    snprintf(p, sizeof p, "%s/log.txt", rd);
    shell_word(f, p);
}

void pl_emit_jobs(const pl_sweep *s, const char *dir, const char *bindir, FILE *f)
{
    static const char *const track[] = {"-o", "load.tsv", NULL};
    static const char *const ground[] = {"--load", "load.tsv", "--history", "velocity.tsv",
                                         "--surface", "surface.tsv", "-o", "ppv.tsv", NULL};
    size_t r;
    for (r = 0; r < s->n_runs; r++) {
        char rd[4096];
        pl_run_dir(dir, r, rd, sizeof rd);
        emit_stage(f, bindir, "track2d", rd, track);
        fputs(" && ", f);
        emit_stage(f, bindir, "ground2d", rd, ground);
        fputc('\n', f);
    }
}

void pl_scan_runs(const pl_sweep *s, const char *dir, pl_run_status *st)
{
    size_t r;
    memset(st, 0, s->n_runs * sizeof *st);
    for (r = 0; r < s->n_runs; r++) {
        char rd[4096];
        pl_run_dir(dir, r, rd, sizeof rd);
        if (run_complete(rd)) {
            st[r].state = PL_RUN_REUSED;
        } else {
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = RV_EIO;
            last_message(dir, r, st[r].message, sizeof st[r].message);
            if (!st[r].message[0])
                snprintf(st[r].message, sizeof st[r].message, "%.300s/%s is missing "
                         "(the run's job did not run, or was killed)", rd,
                         missing_output(rd));
        }
    }
}


/* One program to run: its words, and the log its stderr is appended to. */
typedef struct pl_job {
    char **argv;              /* NULL-terminated; the words are owned */
    size_t argc, cap;
    char log[4200];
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

static int spawn_job(const pl_job *j, pid_t *pid, rv_err *e)
{
    posix_spawn_file_actions_t fa;
    int rc;
    if (j->failed_to_build)
        return rv_fail(e, RV_EIO, "out of memory");
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, j->log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    rc = posix_spawn(pid, j->argv[0], &fa, NULL, j->argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return rv_fail(e, RV_EIO, "%s: cannot start: %s", j->argv[0], strerror(rc));
    return RV_OK;
}

/*
 * Run the jobs, `parallel` at a time, each job's exit code into its code
 * (128 + signal for a killed one).  Stops starting jobs after a spawn
 * failure, waits for those running, and returns that failure.
 */
static int run_jobs(pl_job *jobs, size_t n, int parallel, int progress,
                    const char *what, rv_err *e)
{
    pid_t *slot = calloc((size_t)parallel, sizeof *slot);
    size_t *of = calloc((size_t)parallel, sizeof *of);
    size_t next = 0, done = 0;
    int active = 0, rc = RV_OK, i;
    if (!slot || !of) {
        free(slot);
        free(of);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    while (done < n) {
        for (i = 0; i < parallel && next < n && rc == RV_OK; i++) {
            if (slot[i])
                continue;
            if ((rc = spawn_job(&jobs[next], &slot[i], e)))
                break;
            of[i] = next++;
            active++;
        }
        if (active == 0)
            break;
        {
            int status;
            pid_t p = waitpid(-1, &status, 0);
            if (p < 0) {
                if (errno == EINTR)
                    continue;
                if (rc == RV_OK)
                    rc = rv_fail(e, RV_EIO, "waiting for a run: %s", strerror(errno));
                break;
            }
            for (i = 0; i < parallel && slot[i] != p; i++)
                ;
            if (i == parallel)
                continue;
            jobs[of[i]].code = WIFEXITED(status) ? WEXITSTATUS(status)
                                                 : 128 + WTERMSIG(status);
            slot[i] = 0;
            active--;
            done++;
            if (progress)
                fprintf(stderr, "\rpipeline: %s %zu of %zu", what, done, n);
        }
    }
    if (progress && n)
        fputc('\n', stderr);
    free(slot);
    free(of);
    return rc;
}

/* Mark the failed jobs' runs, with their logs' last messages. */
static void note_failures(const pl_job *jobs, size_t n, const char *dir,
                          pl_run_status *st)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (jobs[i].code != 0) {
            st[jobs[i].run].state = PL_RUN_FAILED;
            st[jobs[i].run].exit_code = jobs[i].code;
            last_message(dir, jobs[i].run, st[jobs[i].run].message,
                         sizeof st[jobs[i].run].message);
        }
}

/* The value of header line "# name: value" of a table (0 if absent). */
static int header_value(const char *path, const char *name, char *buf, size_t size)
{
    char line[1024];
    size_t len = strlen(name);
    FILE *f = fopen(path, "r");
    int found = 0;
    if (!f)
        return 0;
    while (!found && fgets(line, sizeof line, f) && line[0] == '#')
        if (strncmp(line + 2, name, len) == 0 && strncmp(line + 2 + len, ": ", 2) == 0) {
            snprintf(buf, size, "%s", line + 4 + len);
            buf[strcspn(buf, "\n")] = '\0';
            found = 1;
        }
    fclose(f);
    return found;
}

/* Whether run folder rd holds a complete ground stage made as asked: by
   time stepping (hash NULL), or by convolution on the ground of hash. */
static int ground_current(const char *rd, const unsigned long long *hash)
{
    char path[4200], method[256], fp[64];
    snprintf(path, sizeof path, "%s/ppv.tsv", rd);
    if (!run_complete(rd) || !header_value(path, "method", method, sizeof method))
        return 0;
    if (!hash)
        return strcmp(method, "time stepping") == 0;
    return header_value(path, "ground", fp, sizeof fp) &&
           strtoull(fp, NULL, 16) == *hash;
}

/* Whether an existing response file is the one ground g needs. */
static int response_current(const char *path, const pl_ground *g)
{
    g2_response r;
    rv_err e;
    FILE *f = fopen(path, "rb");
    int ok;
    if (!f)
        return 0;
    ok = g2_response_read(f, path, &r, &e) == RV_OK;
    fclose(f);
    ok = ok && strcmp(r.key, g->key) == 0 && r.duration >= g->duration;
    g2_response_free(&r);
    return ok;
}

/* A stage of run r in folder rd: the program on the run's case, its
   stderr to the run's log. */
static void stage_job(pl_job *j, const char *bindir, const char *prog, const char *rd,
                      size_t r)
{
    j->run = r;
    snprintf(j->log, sizeof j->log, "%s/log.txt", rd);
    job_word(j, "%s/%s", bindir, prog);
    job_word(j, "%s/case.yaml", rd);
}

static void track_job(pl_job *j, const char *bindir, const char *rd, size_t r)
{
    stage_job(j, bindir, "track2d", rd, r);
    job_word(j, "-o");
    job_word(j, "%s/load.tsv", rd);
    job_word(j, "--no-progress");
}

/* A ground2d run: by time stepping (response NULL) or convolution. */
static void ground_job(pl_job *j, const char *bindir, const char *rd, size_t r,
                       const char *response)
{
    stage_job(j, bindir, "ground2d", rd, r);
    job_word(j, "--load");
    job_word(j, "%s/load.tsv", rd);
    if (response) {
        job_word(j, "--response");
        job_word(j, "%s", response);
    }
    job_word(j, "--history");
    job_word(j, "%s/velocity.tsv", rd);
    job_word(j, "--surface");
    job_word(j, "%s/surface.tsv", rd);
    job_word(j, "-o");
    job_word(j, "%s/ppv.tsv", rd);
    job_word(j, "--no-progress");
}

static void response_path(const char *dir, size_t g, char *buf, size_t size)
{
    snprintf(buf, size, "%s/responses/ground-%03zu.rvr", dir, g + 1);
}

/* Plan and run the unit responses of the grounds with runs to do; a
   failed one fails its runs (those that need it: need[r]). */
static int run_responses(const char *dir, const char *bindir,
                         int jobs, int progress, const pl_grounds *gr,
                         const int *need, pl_run_status *st, rv_err *e)
{
    pl_job *js = calloc(gr->n + 1, sizeof *js);
    size_t g, k, n = 0;
    char path[4200], rd[4096];
    int rc = RV_OK;
    if (!js)
        return rv_fail(e, RV_EIO, "out of memory");
    snprintf(path, sizeof path, "%s/responses", dir);
    if ((rc = mkdirs(path, e))) {
        free(js);
        return rc;
    }
    for (g = 0; g < gr->n; g++) {
        const pl_ground *G = &gr->g[g];
        int wanted = 0;
        for (k = 0; k < G->n_runs; k++)
            wanted |= need[G->runs[k]];
        response_path(dir, g, path, sizeof path);
        if (!wanted || response_current(path, G))
            continue;
        js[n].run = g;
        snprintf(js[n].log, sizeof js[n].log, "%s/responses/ground-%03zu.log", dir, g + 1);
        unlink(js[n].log);
        job_word(&js[n], "%s/ground2d", bindir);
        pl_run_dir(dir, G->runs[0], rd, sizeof rd);
        job_word(&js[n], "%s/case.yaml", rd);
        job_word(&js[n], "--unit-response");
        job_word(&js[n], "%s", path);
        for (k = 0; k < G->n_runs; k++) {
            pl_run_dir(dir, G->runs[k], rd, sizeof rd);
            job_word(&js[n], "%s/load.tsv", rd);
        }
        job_word(&js[n], "--no-progress");
        n++;
    }
    rc = run_jobs(js, n, jobs, progress, "ground responses", e);
    for (k = 0; k < n; k++) {
        char msg[512];
        size_t i;
        if (js[k].code == 0)
            continue;
        g = js[k].run;
        last_line(js[k].log, msg, sizeof msg);
        for (i = 0; i < gr->g[g].n_runs; i++) {
            size_t r = gr->g[g].runs[i];
            if (!need[r])
                continue;
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = js[k].code;
            snprintf(st[r].message, sizeof st[r].message, "its ground's response "
                     "failed: %.400s", msg);
        }
    }
    jobs_free(js, gr->n + 1);
    return rc;
}

/* The ground stages: with reuse, group the runs by ground, compute the
   responses the runs need, then convolve; else time-step every run. */
static int run_grounds(const pl_sweep *s, const char *dir, const char *bindir,
                       int jobs, int reuse, int progress, const int *tracked,
                       pl_run_status *st, rv_err *e)
{
    int *has_load = calloc(s->n_runs + 1, sizeof *has_load);
    int *need = calloc(s->n_runs + 1, sizeof *need);
    char (*why)[512] = calloc(s->n_runs + 1, sizeof *why);
    pl_job *js = calloc(s->n_runs + 1, sizeof *js);
    pl_grounds gr;
    size_t r, n = 0;
    int rc = RV_OK;
    memset(&gr, 0, sizeof gr);
    if (!has_load || !need || !why || !js) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (r = 0; r < s->n_runs; r++)
        has_load[r] = st[r].state != PL_RUN_FAILED;
    if (reuse) {
        if ((rc = pl_grounds_find(s, dir, has_load, why, &gr, e)))
            goto done;
    }
    for (r = 0; r < s->n_runs; r++) {
        char rd[4096];
        if (!has_load[r])
            continue;
        pl_run_dir(dir, r, rd, sizeof rd);
        if (reuse && gr.of_run[r] == (size_t)-1) {
            st[r].state = PL_RUN_FAILED;
            st[r].exit_code = RV_EINPUT;
            snprintf(st[r].message, sizeof st[r].message, "%s", why[r]);
            continue;
        }
        need[r] = tracked[r] ||
                  !ground_current(rd, reuse ? &gr.g[gr.of_run[r]].hash : NULL);
    }
    if (reuse && (rc = run_responses(dir, bindir, jobs, progress, &gr, need, st, e)))
        goto done;
    for (r = 0; r < s->n_runs; r++) {
        char rd[4096], resp[4200];
        if (!need[r] || st[r].state == PL_RUN_FAILED)
            continue;
        pl_run_dir(dir, r, rd, sizeof rd);
        if (reuse)
            response_path(dir, gr.of_run[r], resp, sizeof resp);
        ground_job(&js[n++], bindir, rd, r, reuse ? resp : NULL);
    }
    rc = run_jobs(js, n, jobs, progress, reuse ? "ground2d (convolution)" : "ground2d", e);
    note_failures(js, n, dir, st);
    for (r = 0; r < s->n_runs; r++)
        if (st[r].state != PL_RUN_FAILED && !need[r] && !tracked[r])
            st[r].state = PL_RUN_REUSED;
done:
    if (js)
        jobs_free(js, s->n_runs + 1);
    pl_grounds_free(&gr);
    free(has_load);
    free(need);
    free(why);
    return rc;
}

int pl_exec_runs(const pl_sweep *s, const char *dir, const char *bindir, int jobs,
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
    if ((rc = mkdirs(dir, e)) || (rc = write_spec(s, dir, e)))
        goto done;
    /* The track stage of every run whose case changed or lacks its load. */
    for (r = 0; r < s->n_runs && rc == RV_OK; r++) {
        char rd[4096], path[4200];
        int unchanged = 0;
        if ((rc = prepare(s, dir, r, &unchanged, e)))
            break;
        pl_run_dir(dir, r, rd, sizeof rd);
        snprintf(path, sizeof path, "%s/load.tsv", rd);
        if (unchanged && exists(path))
            continue;
        tracked[r] = 1;
        track_job(&js[n++], bindir, rd, r);
    }
    if (rc == RV_OK)
        rc = run_jobs(js, n, jobs, progress, "track2d", e);
    note_failures(js, n, dir, st);
    if (rc == RV_OK)
        rc = run_grounds(s, dir, bindir, jobs, reuse, progress, tracked, st, e);
done:
    jobs_free(js, s->n_runs + 1);
    free(tracked);
    return rc;
}
