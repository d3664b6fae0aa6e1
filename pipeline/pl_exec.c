#include "pl_exec.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

/* A run is complete when every output of its stages is there. */
static int run_complete(const char *rd)
{
    static const char *const outputs[] = {"load.tsv", "ppv.tsv", "surface.tsv",
                                          "velocity.tsv"};
    char path[4200];
    size_t i;
    for (i = 0; i < sizeof outputs / sizeof outputs[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", rd, outputs[i]);
        if (!exists(path))
            return 0;
    }
    return 1;
}

/* Write case.yaml; says whether the run's outputs can be reused. */
static int prepare(const pl_sweep *s, const char *dir, size_t r, int *reuse, rv_err *e)
{
    char rd[4096], path[4200], *text = NULL;
    rv_out o;
    int rc;
    pl_run_dir(dir, r, rd, sizeof rd);
    if ((rc = mkdirs(rd, e)) || (rc = pl_sweep_case(s, r, &text, e)))
        return rc;
    snprintf(path, sizeof path, "%s/case.yaml", rd);
    if (file_equals(path, text)) {
        *reuse = run_complete(rd);
        if (*reuse) {
            free(text);
            return RV_OK;
        }
    }
    *reuse = 0;
    /* A changed case: old outputs must not pass for new ones. */
    snprintf(path, sizeof path, "%s/load.tsv", rd);
    unlink(path);
    snprintf(path, sizeof path, "%s/ppv.tsv", rd);
    unlink(path);
    snprintf(path, sizeof path, "%s/surface.tsv", rd);
    unlink(path);
    snprintf(path, sizeof path, "%s/velocity.tsv", rd);
    unlink(path);
    snprintf(path, sizeof path, "%s/log.txt", rd);
    unlink(path);
    snprintf(path, sizeof path, "%s/case.yaml", rd);
    rc = rv_out_open(&o, path, e);
    if (rc == RV_OK) {
        fputs(text, o.f);
        rc = rv_out_commit(&o, e);
    }
    free(text);
    return rc;
}

/* Start stage 0 (track2d) or 1 (ground2d) of run r. */
static int spawn_stage(const char *dir, const char *bindir, size_t r, int stage,
                       pid_t *pid, rv_err *e)
{
    char rd[4096], prog[4200], cs[4200], load[4200], ppv[4200], hist[4200], log[4200];
    char surf[4200];
    char *argv[16];
    posix_spawn_file_actions_t fa;
    int rc, k = 0;
    pl_run_dir(dir, r, rd, sizeof rd);
    snprintf(cs, sizeof cs, "%s/case.yaml", rd);
    snprintf(load, sizeof load, "%s/load.tsv", rd);
    snprintf(ppv, sizeof ppv, "%s/ppv.tsv", rd);
    snprintf(hist, sizeof hist, "%s/velocity.tsv", rd);
    snprintf(surf, sizeof surf, "%s/surface.tsv", rd);
    snprintf(log, sizeof log, "%s/log.txt", rd);
    snprintf(prog, sizeof prog, "%s/%s", bindir, stage == 0 ? "track2d" : "ground2d");
    argv[k++] = prog;
    argv[k++] = cs;
    if (stage == 1) {
        argv[k++] = (char *)"--load";
        argv[k++] = load;
        argv[k++] = (char *)"--history";
        argv[k++] = hist;
        argv[k++] = (char *)"--surface";
        argv[k++] = surf;
    }
    argv[k++] = (char *)"-o";
    argv[k++] = stage == 0 ? load : ppv;
    argv[k++] = (char *)"--no-progress";
    argv[k] = NULL;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    rc = posix_spawn(pid, prog, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return rv_fail(e, RV_EIO, "%s: cannot start: %s", prog, strerror(rc));
    return RV_OK;
}

/* The last line of a run's log, for the failure report. */
static void last_message(const char *dir, size_t r, char *buf, size_t size)
{
    char rd[4096], path[4200], line[1024];
    FILE *f;
    pl_run_dir(dir, r, rd, sizeof rd);
    snprintf(path, sizeof path, "%s/log.txt", rd);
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
        int reused = 0;
        rc = prepare(s, dir, r, &reused, e);
        if (reuse)
            reuse[r] = reused;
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
            st[r].exit_code = RV_ENUM;
            last_message(dir, r, st[r].message, sizeof st[r].message);
            if (!st[r].message[0])
                snprintf(st[r].message, sizeof st[r].message, "no outputs (not run?)");
        }
    }
}

typedef struct slot {
    pid_t pid;
    size_t run;
    int stage;
} slot;

int pl_exec_runs(const pl_sweep *s, const char *dir, const char *bindir, int jobs,
                 int progress, pl_run_status *st, rv_err *e)
{
    slot *sl = calloc((size_t)jobs, sizeof *sl);
    size_t next = 0, done = 0, r;
    int active = 0, rc = RV_OK, i;
    if (!sl)
        return rv_fail(e, RV_EIO, "out of memory");
    memset(st, 0, s->n_runs * sizeof *st);
    if ((rc = mkdirs(dir, e)) || (rc = write_spec(s, dir, e))) {
        free(sl);
        return rc;
    }
    while (done < s->n_runs) {
        /* Fill the free slots with the next runs. */
        for (i = 0; i < jobs && next < s->n_runs && rc == RV_OK; i++) {
            int reuse = 0;
            if (sl[i].pid)
                continue;
            r = next++;
            if ((rc = prepare(s, dir, r, &reuse, e)))
                break;
            if (reuse) {
                st[r].state = PL_RUN_REUSED;
                done++;
                i--;   /* this slot is still free */
                continue;
            }
            if ((rc = spawn_stage(dir, bindir, r, 0, &sl[i].pid, e)))
                break;
            sl[i].run = r;
            sl[i].stage = 0;
            active++;
        }
        if (rc != RV_OK && active == 0)
            break;
        if (active == 0)
            continue;
        {
            int status;
            pid_t p = waitpid(-1, &status, 0);
            int code;
            if (p < 0) {
                if (errno == EINTR)
                    continue;
                rc = rv_fail(e, RV_EIO, "waiting for a run: %s", strerror(errno));
                break;
            }
            for (i = 0; i < jobs && sl[i].pid != p; i++)
                ;
            if (i == jobs)
                continue;
            code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            r = sl[i].run;
            sl[i].pid = 0;
            active--;
            if (code == 0 && sl[i].stage == 0 && rc == RV_OK) {
                if ((rc = spawn_stage(dir, bindir, r, 1, &sl[i].pid, e)) == RV_OK) {
                    sl[i].stage = 1;
                    active++;
                }
                continue;
            }
            if (code != 0) {
                st[r].state = PL_RUN_FAILED;
                st[r].exit_code = code;
                last_message(dir, r, st[r].message, sizeof st[r].message);
            }
            done++;
            if (progress)
                fprintf(stderr, "\rpipeline: %zu of %zu runs", done, s->n_runs);
        }
        if (rc != RV_OK && active == 0)
            break;
    }
    if (progress)
        fputc('\n', stderr);
    free(sl);
    return rc;
}
