/* memmem */
#define _GNU_SOURCE
#include "pl_folder.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "pl_proc.h"
#include "rv_esc.h"

#define MANIFEST ".railvib-sweep"
#define LOCK ".railvib-lock"
#define STAGE_PREFIX ".plots-new."

static const char manifest_head[] =
    "# railvib sweep folder: the tables and plots pipeline made here (only these\n"
    "# are ever replaced or deleted by it). One path a line, relative to this folder.\n";

/* mkdir -p of the user's own path (links in it are the user's). */
static int mkdirs(const char *path, rv_err *e)
{
    char *tmp = strdup(path);
    size_t i, len = strlen(path);
    int rc = RV_OK;
    if (!tmp)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 1; i <= len && rc == RV_OK; i++)
        if (tmp[i] == '/' || tmp[i] == '\0') {
            char c = tmp[i];
            tmp[i] = '\0';
            if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
                rc = rv_fail(e, RV_EIO, "%s: cannot create: %s", tmp, strerror(errno));
            tmp[i] = c;
        }
    free(tmp);
    return rc;
}

int pl_folder_subdir(int parent_fd, const char *name, const char *shown, int create,
                     int *fd, rv_err *e)
{
    struct stat st;
    *fd = -1;
    if (create && mkdirat(parent_fd, name, 0777) != 0 && errno != EEXIST)
        return rv_fail(e, RV_EIO, "%s: cannot create: %s", shown, strerror(errno));
    *fd = openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (*fd >= 0)
        return RV_OK;
    if (fstatat(parent_fd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
        return rv_fail(e, RV_EIO, "%s is a symbolic link: the pipeline writes only into "
                       "folders it made itself, never through a link; remove the link, "
                       "or choose another -o", shown);
    return rv_fail(e, RV_EIO, "%s: cannot open: %s", shown, strerror(errno));
}

/* The tables a batch may write at the top of DIR: nothing else there is
   ever the pipeline's to replace or delete. */
static const char *const batch_tables[] = {"runs.tsv", "regression.tsv", "regression.md",
                                           "attenuation.tsv", "assessment.tsv",
                                           "assessment.md", "metrics.tsv",
                                           "levels.tsv", "criteria.tsv", "setback.tsv",
                                           "summary.md", "report.md", "report.html",
                                           "detector.tsv", "power-flow.tsv",
                                           "sound-power.tsv", "sound-power-bands.tsv",
                                           "sound-power-regression.tsv",
                                           "sleeper-velocity.tsv"};

static int is_batch_table(const char *name)
{
    size_t i;
    for (i = 0; i < sizeof batch_tables / sizeof batch_tables[0]; i++)
        if (strcmp(name, batch_tables[i]) == 0)
            return 1;
    return 0;
}

/* A file a batch may make in plots/: data, script, picture, gnuplot's log. */
static int is_plot_file(const char *name)
{
    static const char *const ext[] = {".png", ".svg", ".dat", ".gp", ".tsv"};
    size_t i, n = strlen(name);
    if (!*name || strchr(name, '/') || name[0] == '.' || rv_esc_has_control(name))
        return 0;
    if (strcmp(name, "gnuplot.log") == 0 || strcmp(name, "Makefile") == 0)
        return 1;
    for (i = 0; i < sizeof ext / sizeof ext[0]; i++)
        if (n > strlen(ext[i]) && strcmp(name + n - strlen(ext[i]), ext[i]) == 0)
            return 1;
    return 0;
}

/* A manifest entry the pipeline could have written: one of its tables, or
   plots/NAME of a plot file.  Anything else (a hand-edited "../x", the
   lock, a user's notes.txt) is not ours to delete. */
static int entry_ok(const char *p)
{
    return strncmp(p, "plots/", 6) == 0 ? is_plot_file(p + 6) : is_batch_table(p);
}

static void free_list(char ***list, size_t *n)
{
    size_t i;
    for (i = 0; i < *n; i++)
        free((*list)[i]);
    free(*list);
    *list = NULL;
    *n = 0;
}

static int list_add(char ***list, size_t *n, const char *item, rv_err *e)
{
    char **grown = realloc(*list, (*n + 1) * sizeof *grown);
    if (!grown)
        return rv_fail(e, RV_EIO, "out of memory");
    *list = grown;
    if (!(grown[*n] = strdup(item)))
        return rv_fail(e, RV_EIO, "out of memory");
    (*n)++;
    return RV_OK;
}

static int list_has(char *const *list, size_t n, const char *item)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (strcmp(list[i], item) == 0)
            return 1;
    return 0;
}

FILE *pl_fopen_regular(int dirfd, const char *name)
{
    struct stat st;
    FILE *in;
    int fd, err;
    /* Looked at before it is opened: opening a device (a tape, a terminal)
       can act on it. */
    if (fstatat(dirfd, name, &st, AT_SYMLINK_NOFOLLOW) != 0)
        return NULL;
    if (S_ISLNK(st.st_mode) || !S_ISREG(st.st_mode)) {
        errno = S_ISLNK(st.st_mode) ? ELOOP : EINVAL;
        return NULL;
    }
    fd = openat(dirfd, name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return NULL;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        errno = EINVAL;
        return NULL;
    }
    /* Regular: O_NONBLOCK means nothing for it, but is cleared all the same. */
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    if (!(in = fdopen(fd, "rb"))) {
        err = errno;
        close(fd);
        errno = err;
    }
    return in;
}

/* errno of pl_fopen_regular, for a message. */
static const char *open_reason(int err)
{
    return err == ELOOP ? "a symbolic link (the pipeline reads only files it or its stages "
                          "wrote)"
           : err == EINVAL ? "not a regular file" : strerror(err);
}

static int read_manifest(pl_folder *f, rv_err *e)
{
    FILE *in = pl_fopen_regular(f->fd, MANIFEST);
    char *line = NULL;
    size_t cap = 0;
    ssize_t got;
    long lineno = 0;
    int rc = RV_OK;
    if (!in)
        return rv_fail(e, RV_EIO, "%s/%s: cannot open: %s", f->path, MANIFEST,
                       open_reason(errno));
    while (rc == RV_OK && (got = getline(&line, &cap, in)) >= 0) {
        lineno++;
        if (got > 0 && line[got - 1] == '\n')
            line[--got] = '\0';
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (!entry_ok(line) || strlen(line) != (size_t)got)
            rc = rv_fail(e, RV_EINPUT, "%s/%s:%ld: not a file the pipeline writes (a "
                         "table, or a file in plots/): the manifest was edited; "
                         "restore it, or choose another -o", f->path, MANIFEST, lineno);
        else
            rc = list_add(&f->made, &f->n_made, line, e);
    }
    free(line);
    fclose(in);
    return rc;
}

int pl_folder_save(pl_folder *f, rv_err *e)
{
    rv_out o;
    size_t i;
    int rc = rv_out_openat(&o, f->fd, MANIFEST, e);
    if (rc)
        return rc;
    fputs(manifest_head, o.f);
    for (i = 0; i < f->n_made; i++)
        fprintf(o.f, "%s\n", f->made[i]);
    return rv_out_commit(&o, e);
}

/* 1: a sweep folder; 0: empty (but for a lock a killed pipeline left);
   -1: other files (*other: the first one's name). */
static int folder_kind(int fd, char *other, size_t size)
{
    struct stat st;
    int dup_fd, kind = 0;
    DIR *d;
    struct dirent *de;
    if (fstatat(fd, MANIFEST, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode))
        return 1;
    if ((dup_fd = dup(fd)) < 0 || !(d = fdopendir(dup_fd))) {
        if (dup_fd >= 0)
            close(dup_fd);
        snprintf(other, size, "(unreadable)");
        return -1;
    }
    while (kind == 0 && (de = readdir(d)))
        if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0 &&
            strcmp(de->d_name, LOCK) != 0) {
            snprintf(other, size, "%s", de->d_name);
            kind = -1;
        }
    closedir(d);
    return kind;
}

/* Remove folder name below parent (its files, then itself): a batch
   folder a killed pipeline left.  Never through a link. */
static void remove_tree(int parent, const char *name)
{
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
    struct dirent *de;
    if (!d) {
        if (fd >= 0)
            close(fd);
        return;
    }
    while ((de = readdir(d)))
        if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0)
            unlinkat(dirfd(d), de->d_name, 0);
    closedir(d);
    unlinkat(parent, name, AT_REMOVEDIR);
}

static void remove_stale_batches(int fd)
{
    int dup_fd = dup(fd);
    DIR *d = dup_fd >= 0 ? fdopendir(dup_fd) : NULL;
    struct dirent *de;
    char **names = NULL;
    size_t n = 0, i;
    rv_err ignored;
    if (!d) {
        if (dup_fd >= 0)
            close(dup_fd);
        return;
    }
    while ((de = readdir(d)))
        if (strncmp(de->d_name, STAGE_PREFIX, strlen(STAGE_PREFIX)) == 0)
            list_add(&names, &n, de->d_name, &ignored);
    closedir(d);
    for (i = 0; i < n; i++)
        remove_tree(fd, names[i]);
    free_list(&names, &n);
}

/* Take the folder's lock, or name the pipeline that has it. */
static int take_lock(pl_folder *f, int shared, int *created, rv_err *e)
{
    char pid[32];
    int n;
    *created = 0;
    /* An emitted job holds the lock shared, beside the others of its
       phase: it opens the folder of an --emit-jobs, so the file is there. */
    if (shared) {
        f->lock_fd = openat(f->fd, LOCK, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (f->lock_fd < 0)
            return rv_fail(e, RV_EIO, "%s/%s: cannot open: %s", f->path, LOCK,
                           strerror(errno));
        if (flock(f->lock_fd, LOCK_SH | LOCK_NB) == 0)
            return RV_OK;
        n = errno;
        {
            ssize_t got = pread(f->lock_fd, pid, sizeof pid - 1, 0);
            pid[got > 0 ? got : 0] = '\0';
            pid[strcspn(pid, "\n")] = '\0';
        }
        close(f->lock_fd);
        f->lock_fd = -1;
        return n == EWOULDBLOCK
                   ? rv_fail(e, RV_EIO, "%s is in use by a pipeline (PID %s): run this job "
                             "when it has finished", f->path, *pid ? pid : "unknown")
                   : rv_fail(e, RV_EIO, "%s/%s: cannot lock: %s", f->path, LOCK,
                             strerror(n));
    }
    f->lock_fd = openat(f->fd, LOCK, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                        0666);
    if (f->lock_fd >= 0)
        *created = 1;
    else if (errno == EEXIST)
        f->lock_fd = openat(f->fd, LOCK, O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    if (f->lock_fd < 0)
        return rv_fail(e, RV_EIO, "%s/%s: cannot open: %s", f->path, LOCK, strerror(errno));
    {
        /* Written in place: a hard link (a folder copied with cp -l) would
           carry our PID into the other folder and lock the two together. */
        struct stat st;
        if (fstat(f->lock_fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
            close(f->lock_fd);
            f->lock_fd = -1;
            return rv_fail(e, RV_EIO, "%s/%s: not a regular file of this folder alone "
                           "(a link?): remove it", f->path, LOCK);
        }
    }
    if (flock(f->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        int err = errno;
        ssize_t got = pread(f->lock_fd, pid, sizeof pid - 1, 0);
        /* Shared holders are emitted jobs still running (their --lock). */
        int jobs = err == EWOULDBLOCK && flock(f->lock_fd, LOCK_SH | LOCK_NB) == 0;
        close(f->lock_fd);
        f->lock_fd = -1;
        if (err != EWOULDBLOCK)
            return rv_fail(e, RV_EIO, "%s/%s: cannot lock: %s", f->path, LOCK,
                           strerror(err));
        if (jobs)
            return rv_fail(e, RV_EIO, "%s is in use by jobs of pipeline --emit-jobs that "
                           "are still running (they hold its lock): wait for them to "
                           "finish", f->path);
        pid[got > 0 ? got : 0] = '\0';
        pid[strcspn(pid, "\n")] = '\0';
        return rv_fail(e, RV_EIO, "%s is in use by another pipeline (PID %s): two writers "
                       "would delete each other's files; wait for it to finish, or "
                       "choose another -o", f->path, *pid ? pid : "unknown");
    }
    n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(f->lock_fd, 0) != 0 || pwrite(f->lock_fd, pid, (size_t)n, 0) != n) {
        int err = errno;
        if (*created)
            unlinkat(f->fd, LOCK, 0);
        close(f->lock_fd);
        f->lock_fd = -1;
        return rv_fail(e, RV_EIO, "%s/%s: cannot write: %s", f->path, LOCK, strerror(err));
    }
    return RV_OK;
}

int pl_folder_open(pl_folder *f, const char *path, int mode, rv_err *e)
{
    char other[256], shown[64];
    int kind, created, rc;
    memset(f, 0, sizeof *f);
    f->fd = f->lock_fd = f->runs_fd = -1;
    if (!*path)
        return rv_fail(e, RV_EUSAGE, "the output folder name is empty");
    if (!rv_esc_is_plain(path)) {
        rv_esc_term(path, shown, sizeof shown);
        return rv_fail(e, RV_EUSAGE, "the output folder name \"%s\" holds a control "
                       "character (a newline, a tab, an escape), a direction override "
                       "or bytes that are not UTF-8: emitted jobs and logs are read a "
                       "line at a time and shown on terminals; choose a plain name", shown);
    }
    if (!(f->path = strdup(path)))
        return rv_fail(e, RV_EIO, "out of memory");
    if (mode == PL_FOLDER_WRITE && (rc = mkdirs(path, e)))
        goto fail;
    f->fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (f->fd < 0) {
        rc = rv_fail(e, RV_EIO, "%s: cannot open: %s", path, strerror(errno));
        goto fail;
    }
    if (!(f->abs = realpath(path, NULL))) {
        rc = rv_fail(e, RV_EIO, "%s: %s", path, strerror(errno));
        goto fail;
    }
    if (!rv_esc_is_plain(f->abs)) {
        rc = rv_fail(e, RV_EUSAGE, "the output folder's absolute name holds a control "
                     "character, a direction override or bytes that are not UTF-8: "
                     "choose a plain name");
        goto fail;
    }
    /* Looked at before the lock (which would write into any folder) and
       again under it (which settles a race with another pipeline). */
    for (kind = folder_kind(f->fd, other, sizeof other), created = 0;;) {
        if (kind < 0 || (mode != PL_FOLDER_WRITE && kind == 0)) {
            char safe[256];
            FILE *old = pl_fopen_regular(f->fd, "sweep.yaml");
            char head[64] = "";
            rv_esc_term(other, safe, sizeof safe);
            if (old) {
                if (!fgets(head, sizeof head, old))
                    head[0] = '\0';
                fclose(old);
            }
            /* A sweep folder of a railvib from before the manifest: its
               files cannot be told from a user's. */
            if (strncmp(head, "# The sweep as pipeline resolved it", 35) == 0)
                rc = rv_fail(e, mode != PL_FOLDER_WRITE ? RV_EIO : RV_EUSAGE,
                             "%s was written by an earlier railvib, which did not "
                             "list the files it made (%s): run the sweep again into a "
                             "new folder, or remove this one", path, MANIFEST);
            else if (mode != PL_FOLDER_WRITE)
                rc = rv_fail(e, RV_EIO, "%s is not a sweep folder (it has no %s): give "
                             "the -o of a pipeline --emit-jobs or pipeline SWEEP run",
                             path, MANIFEST);
            else
                rc = rv_fail(e, RV_EUSAGE, "%s is not empty (\"%s\") and not a sweep "
                             "folder (it has no %s): the pipeline writes only into a "
                             "new or empty folder, or one it made; choose another -o",
                             path, safe, MANIFEST);
            if (created)
                unlinkat(f->fd, LOCK, 0);
            goto fail;
        }
        if (f->lock_fd >= 0)
            break;
        if ((rc = take_lock(f, mode == PL_FOLDER_JOB, &created, e)))
            goto fail;
        kind = folder_kind(f->fd, other, sizeof other);
    }
    if (kind == 0)
        rc = pl_folder_save(f, e);
    else
        rc = read_manifest(f, e);
    if (rc)
        goto fail;
    /* A batch is a merge's, which holds the lock alone. */
    if (mode != PL_FOLDER_JOB)
        remove_stale_batches(f->fd);
    return RV_OK;
fail:
    pl_folder_close(f);
    return rc;
}

void pl_folder_close(pl_folder *f)
{
    if (!f)
        return;
    if (f->runs_fd >= 0)
        close(f->runs_fd);
    /* Closing the descriptor releases the flock; the file stays (removing
       it would race with a pipeline that has just opened it). */
    if (f->lock_fd >= 0)
        close(f->lock_fd);
    if (f->fd >= 0)
        close(f->fd);
    free_list(&f->made, &f->n_made);
    free(f->path);
    free(f->abs);
    memset(f, 0, sizeof *f);
    f->fd = f->lock_fd = f->runs_fd = -1;
}

void pl_folder_run_path(const pl_folder *f, size_t r, const char *name, char *buf,
                        size_t size)
{
    snprintf(buf, size, "%s/runs/%04zu%s%s", f->path, r + 1, name ? "/" : "",
             name ? name : "");
}

int pl_folder_run(pl_folder *f, size_t r, int create, int *fd, rv_err *e)
{
    char name[32], shown[4200];
    int rc;
    *fd = -1;
    if (f->runs_fd < 0) {
        snprintf(shown, sizeof shown, "%s/runs", f->path);
        if ((rc = pl_folder_subdir(f->fd, "runs", shown, create, &f->runs_fd, e)))
            return rc;
    }
    snprintf(name, sizeof name, "%04zu", r + 1);
    pl_folder_run_path(f, r, NULL, shown, sizeof shown);
    return pl_folder_subdir(f->runs_fd, name, shown, create, fd, e);
}

int pl_folder_read_run(pl_folder *f, size_t r, const char *name, FILE **out, rv_err *e)
{
    char shown[4200];
    int dfd, rc;
    *out = NULL;
    pl_folder_run_path(f, r, name, shown, sizeof shown);
    if ((rc = pl_folder_run(f, r, 0, &dfd, e)))
        return rc;
    *out = pl_fopen_regular(dfd, name);
    if (!*out) {
        int err = errno;
        close(dfd);
        return rv_fail(e, RV_EIO, "%s: cannot open: %s", shown, open_reason(err));
    }
    close(dfd);
    return RV_OK;
}

int pl_folder_run_has(pl_folder *f, size_t r, const char *name)
{
    struct stat st;
    rv_err ignored;
    int dfd, ok;
    if (pl_folder_run(f, r, 0, &dfd, &ignored) != RV_OK)
        return 0;
    ok = fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode);
    close(dfd);
    return ok;
}

/* ---- batches of tables and plots ---- */

int pl_batch_open(pl_batch *b, pl_folder *f, rv_err *e)
{
    struct timespec ts;
    uint64_t x;
    int attempt;
    memset(b, 0, sizeof *b);
    b->f = f;
    b->stage_fd = -1;
    clock_gettime(CLOCK_REALTIME, &ts);
    x = ((uint64_t)getpid() << 32) ^ (uint64_t)ts.tv_nsec;
    for (attempt = 0;; attempt++) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        snprintf(b->stage, sizeof b->stage, "%s%06llx", STAGE_PREFIX,
                 (unsigned long long)(x >> 40));
        if (mkdirat(f->fd, b->stage, 0777) == 0)
            break;
        if (errno != EEXIST || attempt == 100) {
            int err = errno;
            b->f = NULL;
            return rv_fail(e, RV_EIO, "%s/%s: cannot create: %s", f->path, b->stage,
                           strerror(err));
        }
    }
    b->stage_fd = openat(f->fd, b->stage, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (b->stage_fd < 0) {
        int err = errno;
        unlinkat(f->fd, b->stage, AT_REMOVEDIR);
        b->f = NULL;
        return rv_fail(e, RV_EIO, "%s/%s: cannot open: %s", f->path, b->stage,
                       strerror(err));
    }
    return RV_OK;
}

int pl_batch_table(pl_batch *b, const char *name, FILE **out, rv_err *e)
{
    int rc;
    if (b->n_tables == PL_BATCH_TABLES || !is_batch_table(name))
        return rv_fail(e, RV_EIO, "%s: internal: not a table of a batch", name);
    if ((rc = rv_out_openat(&b->table[b->n_tables], b->f->fd, name, e)))
        return rc;
    *out = b->table[b->n_tables++].f;
    return RV_OK;
}

int pl_batch_read(pl_batch *b, const char *name, size_t max, char **text, size_t *len,
                  rv_err *e)
{
    size_t i, cap = 4096, n = 0;
    int fd = -1, found = 0;
    char *buf;
    *text = NULL;
    *len = 0;
    for (i = 0; i < b->n_tables && !found; i++)
        if (b->table[i].path && strcmp(b->table[i].path, name) == 0 && b->table[i].tmp) {
            found = 1;
            if (fflush(b->table[i].f) != 0)
                return rv_fail(e, RV_EIO, "%s/%s: write error: %s", b->f->path, name,
                               strerror(errno));
            fd = openat(b->table[i].dirfd, b->table[i].tmp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        }
    if (!found) {
        if (!list_has(b->plots, b->n_plots, name))
            return rv_fail(e, RV_EINPUT, "%s: not made by this batch", name);
        fd = openat(b->stage_fd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    }
    if (fd < 0)
        return rv_fail(e, RV_EIO, "%s/%s: cannot read: %s", b->f->path, name, strerror(errno));
    buf = malloc(cap + 1);
    for (;;) {
        ssize_t got;
        if (!buf) {
            close(fd);
            return rv_fail(e, RV_EIO, "out of memory");
        }
        if (n == cap) {
            char *grown;
            if (cap >= max) {
                free(buf);
                close(fd);
                return rv_fail(e, RV_EIO, "%s/%s: larger than %zu bytes", b->f->path, name,
                               max);
            }
            cap *= 2;
            grown = realloc(buf, cap + 1);
            if (!grown)
                free(buf);
            buf = grown;
            continue;
        }
        got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            int err = errno;
            free(buf);
            close(fd);
            return rv_fail(e, RV_EIO, "%s/%s: cannot read: %s", b->f->path, name,
                           strerror(err));
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return RV_OK;
}

int pl_batch_file(pl_batch *b, const char *name, FILE **out, rv_err *e)
{
    int fd, rc;
    *out = NULL;
    if (!is_plot_file(name))
        return rv_fail(e, RV_EIO, "plots/%s: internal: not a plot file name", name);
    if (list_has(b->plots, b->n_plots, name))
        return rv_fail(e, RV_EIO, "plots/%s: made twice in one batch", name);
    fd = openat(b->stage_fd, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                0666);
    if (fd < 0 || !(*out = fdopen(fd, "w"))) {
        int err = errno;
        if (fd >= 0)
            close(fd);
        return rv_fail(e, RV_EIO, "%s/plots/%s: cannot write: %s", b->f->path, name,
                       strerror(err));
    }
    if ((rc = list_add(&b->plots, &b->n_plots, name, e))) {
        fclose(*out);
        *out = NULL;
    }
    return rc;
}

int pl_batch_close(pl_batch *b, FILE **fp, rv_err *e)
{
    int bad, err;
    if (!*fp)
        return RV_OK;
    errno = 0;
    bad = fflush(*fp) != 0 || ferror(*fp);
    err = errno;
    if (fclose(*fp) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    *fp = NULL;
    if (bad)
        return rv_fail(e, RV_EIO, "%s/plots: write error: %s", b->f->path,
                       err ? strerror(err) : "unknown");
    return RV_OK;
}

/* Whether picture name in the batch folder was written to its end. */
static int picture_whole(int dir_fd, const char *name, int png)
{
    char tail[64];
    struct stat st;
    int fd = openat(dir_fd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    ssize_t got;
    size_t want;
    if (fd < 0)
        return 0;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < 16) {
        close(fd);
        return 0;
    }
    want = (size_t)(st.st_size < (off_t)sizeof tail ? st.st_size : (off_t)sizeof tail);
    got = pread(fd, tail, want, st.st_size - (off_t)want);
    close(fd);
    if (got != (ssize_t)want)
        return 0;
    if (png)   /* the last chunk: length 0, "IEND", its CRC */
        return want >= 12 && memcmp(tail + want - 8, "IEND", 4) == 0;
    return memmem(tail, want, "</svg>", 6) != NULL;
}

/* Run gnuplot with argv in the batch folder and check base's pictures. */
static int run_gnuplot(pl_batch *b, char *const *argv, const char *script, const char *base,
                       rv_err *e)
{
    char name[512];
    int code, rc, k;
    if (!list_has(b->plots, b->n_plots, "gnuplot.log") &&
        (rc = list_add(&b->plots, &b->n_plots, "gnuplot.log", e)))
        return rc;
    if ((rc = pl_proc_run(argv, b->stage_fd, "gnuplot.log", &code, e))) {
        if (!pl_proc_stopped())
            rv_err_suffix(e, " (install gnuplot-nox)");
        return rc;
    }
    if (pl_proc_stopped())
        return rv_fail(e, RV_EIO, "stopped by signal %d", pl_proc_stopped());
    if (code != 0) {
        /* gnuplot's own last words ("script.gp" line 5: ...) say why. */
        char line[300], last[300] = "";
        FILE *in = pl_fopen_regular(b->stage_fd, "gnuplot.log");
        while (in && fgets(line, sizeof line, in))
            if (line[strspn(line, " \t\n")])
                snprintf(last, sizeof last, "%s", line);
        if (in)
            fclose(in);
        last[strcspn(last, "\n")] = '\0';
        return rv_fail(e, RV_EIO, "gnuplot failed on plots/%s (exit %d): %s", script, code,
                       *last ? last : "no message");
    }
    for (k = 0; k < 2; k++) {
        snprintf(name, sizeof name, "%s.%s", base, k ? "svg" : "png");
        if (!picture_whole(b->stage_fd, name, !k))
            return rv_fail(e, RV_EIO, "%s/plots/%s: gnuplot's picture is incomplete (a "
                           "full disk?); nothing of this sweep's tables and plots was "
                           "replaced", b->f->path, name);
        if (!list_has(b->plots, b->n_plots, name) &&
            (rc = list_add(&b->plots, &b->n_plots, name, e)))
            return rc;
    }
    return RV_OK;
}

/* A word the Makefile and gnuplot's argument list take as it is. */
static int plain_word(const char *w)
{
    if (!*w || *w == '-' || *w == '.' || strlen(w) > 200)
        return 0;
    for (; *w; w++)
        if (!((*w >= 'a' && *w <= 'z') || (*w >= 'A' && *w <= 'Z') ||
              (*w >= '0' && *w <= '9') || *w == '.' || *w == '_' || *w == '-'))
            return 0;
    return 1;
}

#define GP_MAX_ARGS 16

int pl_batch_gnuplot_c(pl_batch *b, const char *script, const char *const *args,
                       size_t n_args, const char *base, rv_err *e)
{
    char *argv[GP_MAX_ARGS + 4], cmd[GP_MAX_ARGS * 210 + 300];
    size_t i, used;
    int rc;
    if (n_args > GP_MAX_ARGS || !plain_word(script))
        return rv_fail(e, RV_EIO, "plots/%s: internal: not a figure script", script);
    argv[0] = (char *)"gnuplot";
    argv[1] = (char *)"-c";
    argv[2] = (char *)script;
    /* The Makefile runs the script from $(SCRIPTS): the copy here, or the
       top-level plots/ folder after a user edited it. */
    used = (size_t)snprintf(cmd, sizeof cmd, "$(GNUPLOT) -c $(SCRIPTS)/%s", script);
    for (i = 0; i < n_args; i++) {
        if (!plain_word(args[i]))
            return rv_fail(e, RV_EIO, "plots/%s: internal: argument '%s' is not a plain "
                           "name", script, args[i]);
        argv[3 + i] = (char *)args[i];
        used += (size_t)snprintf(cmd + used, sizeof cmd - used, " %s", args[i]);
    }
    argv[3 + n_args] = NULL;
    if ((rc = run_gnuplot(b, argv, script, base, e)))
        return rc;
    return list_add(&b->cmd, &b->n_cmd, cmd, e);
}

/* A row "a\tb..." of the index, every field one line without tabs. */
static int index_row(char ***list, size_t *n, const char *const *fields, size_t n_fields,
                     rv_err *e)
{
    char row[4096];
    size_t used = 0, k;
    for (k = 0; k < n_fields && used + 1 < sizeof row; k++) {
        const char *p;
        if (k)
            row[used++] = '\t';
        for (p = fields[k]; *p && used + 1 < sizeof row; p++)
            row[used++] = (*p == '\t' || *p == '\n' || *p == '\r') ? ' ' : *p;
    }
    row[used] = '\0';
    return list_add(list, n, row, e);
}

int pl_batch_figure(pl_batch *b, const char *base, const char *caption, rv_err *e)
{
    char png[512], svg[512];
    const char *f[4];
    snprintf(png, sizeof png, "%s.png", base);
    snprintf(svg, sizeof svg, "%s.svg", base);
    f[0] = base;
    f[1] = png;
    f[2] = svg;
    f[3] = caption;
    return index_row(&b->fig, &b->n_fig, f, 4, e);
}

int pl_batch_omit(pl_batch *b, const char *base, const char *reason, rv_err *e)
{
    const char *f[2];
    f[0] = base;
    f[1] = reason;
    return index_row(&b->omit, &b->n_omit, f, 2, e);
}

int pl_batch_drop(pl_batch *b, const char *name, rv_err *e)
{
    char cmd[600];
    size_t i;
    (void)e;
    /* A script's Makefile line goes with it. */
    snprintf(cmd, sizeof cmd, "$(GNUPLOT) %s", name);
    for (i = 0; i < b->n_cmd; i++)
        if (strcmp(b->cmd[i], cmd) == 0) {
            free(b->cmd[i]);
            memmove(b->cmd + i, b->cmd + i + 1, (b->n_cmd - i - 1) * sizeof *b->cmd);
            b->n_cmd--;
            break;
        }
    for (i = 0; i < b->n_plots; i++)
        if (strcmp(b->plots[i], name) == 0) {
            unlinkat(b->stage_fd, name, 0);
            free(b->plots[i]);
            memmove(b->plots + i, b->plots + i + 1, (b->n_plots - i - 1) * sizeof *b->plots);
            b->n_plots--;
            return RV_OK;
        }
    return RV_OK;
}

/* plots/figures.tsv, omitted.tsv and the Makefile that draws every figure
   again, from the batch's lists. */
static int write_index(pl_batch *b, rv_err *e)
{
    FILE *f;
    size_t i;
    int rc;
    if ((rc = pl_batch_file(b, "figures.tsv", &f, e)))
        return rc;
    fputs("figure\tpng\tsvg\tcaption\n", f);
    for (i = 0; i < b->n_fig; i++)
        fprintf(f, "%s\n", b->fig[i]);
    if ((rc = pl_batch_close(b, &f, e)) || (rc = pl_batch_file(b, "omitted.tsv", &f, e)))
        return rc;
    fputs("figure\treason\n", f);
    for (i = 0; i < b->n_omit; i++)
        fprintf(f, "%s\n", b->omit[i]);
    if ((rc = pl_batch_close(b, &f, e)) || (rc = pl_batch_file(b, "Makefile", &f, e)))
        return rc;
    fputs("# Draws every figure of this folder again (railvib's pipeline wrote this).\n"
          "#   make -C DIR/plots                    with the scripts copied here\n"
          "#   make plots DIR=DIR                   in railvib's folder: with its plots/\n"
          "#                                        scripts (after editing one)\n"
          "GNUPLOT = gnuplot\n"
          "SCRIPTS = .\n"
          "\n"
          ".PHONY: all\n"
          "all:\n", f);
    for (i = 0; i < b->n_cmd; i++)
        fprintf(f, "\t%s\n", b->cmd[i]);
    return pl_batch_close(b, &f, e);
}

/*
 * Whether name (a table in DIR, or plots/NAME) may be put in place: nothing
 * is there, or what is there the pipeline made (the manifest lists it) and
 * is not a folder.  A file of the user's at one of our names is never
 * replaced: the batch is refused before anything is committed.
 */
static int may_replace(pl_folder *f, int dir_fd, const char *rel, const char *name,
                       rv_err *e)
{
    struct stat st;
    if (fstatat(dir_fd, name, &st, AT_SYMLINK_NOFOLLOW) != 0)
        return RV_OK;
    if (S_ISDIR(st.st_mode))
        return rv_fail(e, RV_EIO, "%s/%s is a folder: the pipeline would write a file "
                       "there; move it away", f->path, rel);
    if (!list_has(f->made, f->n_made, rel))
        return rv_fail(e, RV_EIO, "%s/%s exists and was not made by the pipeline: it is "
                       "not replaced; move it away (nothing of this sweep's tables and "
                       "plots was replaced)", f->path, rel);
    return RV_OK;
}

int pl_batch_commit(pl_batch *b, rv_err *e)
{
    pl_folder *f = b->f;
    char **now = NULL, shown[4200];
    size_t n_now = 0, n_old, i;
    int rc = RV_OK, plots_fd = -1;
    struct stat st, st_plots;
    for (i = 0; i < b->n_tables && rc == RV_OK; i++)
        rc = rv_out_finish(&b->table[i], e);
    if (rc == RV_OK && (b->n_fig || b->n_omit || b->n_cmd))
        rc = write_index(b, e);
    if (rc == RV_OK && pl_proc_stopped())
        rc = rv_fail(e, RV_EIO, "stopped by signal %d", pl_proc_stopped());
    /* gnuplot's log only when gnuplot wrote to it. */
    if (rc == RV_OK && list_has(b->plots, b->n_plots, "gnuplot.log") &&
        fstatat(b->stage_fd, "gnuplot.log", &st, AT_SYMLINK_NOFOLLOW) == 0 && st.st_size == 0)
        unlinkat(b->stage_fd, "gnuplot.log", 0);
    for (i = 0; i < b->n_tables && rc == RV_OK; i++)
        rc = list_add(&now, &n_now, b->table[i].path, e);
    for (i = 0; i < b->n_plots && rc == RV_OK; i++) {
        char rel[600];
        if (fstatat(b->stage_fd, b->plots[i], &st, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        snprintf(rel, sizeof rel, "plots/%s", b->plots[i]);
        rc = list_add(&now, &n_now, rel, e);
    }
    snprintf(shown, sizeof shown, "%s/plots", f->path);
    if (rc == RV_OK)
        rc = pl_folder_subdir(f->fd, "plots", shown, 1, &plots_fd, e);
    /* Everything that could stop the renames half-way is looked at first. */
    if (rc == RV_OK && (fstat(b->stage_fd, &st) != 0 || fstat(plots_fd, &st_plots) != 0 ||
                        st.st_dev != st_plots.st_dev))
        rc = rv_fail(e, RV_EIO, "%s is on another file system than %s: the plots cannot "
                     "be put in place together", shown, f->path);
    for (i = 0; i < n_now && rc == RV_OK; i++) {
        int plot = strncmp(now[i], "plots/", 6) == 0;
        rc = may_replace(f, plot ? plots_fd : f->fd, now[i], now[i] + (plot ? 6 : 0), e);
    }
    /* The manifest first lists both sets, so a kill half-way leaves nothing
       of ours unlisted. */
    n_old = f->n_made;
    for (i = 0; i < n_now && rc == RV_OK; i++)
        if (!list_has(f->made, n_old, now[i]))
            rc = list_add(&f->made, &f->n_made, now[i], e);
    if (rc == RV_OK)
        rc = pl_folder_save(f, e);
    for (i = 0; i < n_now && rc == RV_OK; i++)
        if (strncmp(now[i], "plots/", 6) == 0 &&
            renameat(b->stage_fd, now[i] + 6, plots_fd, now[i] + 6) != 0)
            rc = rv_fail(e, RV_EIO, "%s/%s: cannot write: %s", f->path, now[i],
                         strerror(errno));
    for (i = 0; i < b->n_tables && rc == RV_OK; i++)
        rc = rv_out_commit(&b->table[i], e);
    /* What the previous batch made and this one did not: stale. */
    for (i = 0; i < f->n_made && rc == RV_OK; i++)
        if (!list_has(now, n_now, f->made[i])) {
            int plot = strncmp(f->made[i], "plots/", 6) == 0;
            unlinkat(plot ? plots_fd : f->fd, f->made[i] + (plot ? 6 : 0), 0);
        }
    if (rc == RV_OK) {
        free_list(&f->made, &f->n_made);
        f->made = now;
        f->n_made = n_now;
        now = NULL;
        n_now = 0;
        rc = pl_folder_save(f, e);
    }
    free_list(&now, &n_now);
    if (plots_fd >= 0)
        close(plots_fd);
    pl_batch_abort(b);
    return rc;
}

void pl_batch_abort(pl_batch *b)
{
    size_t i;
    struct stat st;
    if (!b->f)
        return;
    for (i = 0; i < b->n_tables; i++)
        rv_out_abort(&b->table[i]);
    b->n_tables = 0;
    if (b->stage_fd >= 0) {
        /* Keep what gnuplot said about a failure where the message points. */
        if (fstatat(b->stage_fd, "gnuplot.log", &st, AT_SYMLINK_NOFOLLOW) == 0 &&
            st.st_size > 0) {
            int plots_fd;
            char shown[4200];
            rv_err ignored;
            snprintf(shown, sizeof shown, "%s/plots", b->f->path);
            rv_err_clear(&ignored);
            if (pl_folder_subdir(b->f->fd, "plots", shown, 1, &plots_fd, &ignored) == RV_OK) {
                if (may_replace(b->f, plots_fd, "plots/gnuplot.log", "gnuplot.log",
                                &ignored) == RV_OK &&
                    renameat(b->stage_fd, "gnuplot.log", plots_fd, "gnuplot.log") == 0 &&
                    !list_has(b->f->made, b->f->n_made, "plots/gnuplot.log") &&
                    list_add(&b->f->made, &b->f->n_made, "plots/gnuplot.log",
                             &ignored) == RV_OK)
                    pl_folder_save(b->f, &ignored);
                close(plots_fd);
            }
        }
        close(b->stage_fd);
        b->stage_fd = -1;
        remove_tree(b->f->fd, b->stage);
    }
    free_list(&b->plots, &b->n_plots);
    free_list(&b->fig, &b->n_fig);
    free_list(&b->omit, &b->n_omit);
    free_list(&b->cmd, &b->n_cmd);
    b->f = NULL;
}
