#include "rv_out.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <stdio.h>
#include <unistd.h>

/*
 * Temporaries to remove when a signal ends the program.  A signal handler
 * can reach nothing but globals, so this table is the one piece of
 * process-wide mutable state: a name is written completely before its slot
 * is marked used, and a slot is marked free before its name is reused, so
 * the handler only ever sees whole names.  A program has a handful of
 * outputs open at once; past the table's size an output is still atomic,
 * only its temporary may outlive a kill.
 */
#define PENDING 16
#define PENDING_NAME 4096

static volatile sig_atomic_t pending_used[PENDING];
static char pending_name[PENDING][PENDING_NAME];
static volatile sig_atomic_t handlers_installed;

static void on_fatal_signal(int sig)
{
    int i;
    for (i = 0; i < PENDING; i++)
        if (pending_used[i])
            unlink(pending_name[i]);
    /* SA_RESETHAND restored the default action: die of the same signal, so
       the parent sees what ended us. */
    raise(sig);
}

static void install_handlers(void)
{
    static const int sigs[] = {SIGHUP, SIGINT, SIGTERM, SIGXCPU};
    size_t k;
    if (handlers_installed)
        return;
    handlers_installed = 1;
    for (k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
        struct sigaction old, sa;
        /* A signal the caller ignores (nohup, a shell's background job)
           stays ignored. */
        if (sigaction(sigs[k], NULL, &old) != 0 || old.sa_handler != SIG_DFL)
            continue;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        sigaction(sigs[k], &sa, NULL);
    }
}

/* Register a temporary for removal on a signal: 1 + slot, or 0 if full. */
static int pending_add(const char *tmp)
{
    size_t len = strlen(tmp);
    int i;
    if (len >= PENDING_NAME)
        return 0;
    install_handlers();
    for (i = 0; i < PENDING; i++)
        if (!pending_used[i]) {
            memcpy(pending_name[i], tmp, len + 1);
            pending_used[i] = 1;
            return i + 1;
        }
    return 0;
}

static void pending_drop(rv_out *o)
{
    if (o->slot > 0 && o->slot <= PENDING)
        pending_used[o->slot - 1] = 0;
    o->slot = 0;
}

/* A device, FIFO or socket: opened and written in place. */
static int open_direct(rv_out *o, const char *path, rv_err *e)
{
    o->path = strdup(path);
    if (!o->path)
        return rv_fail(e, RV_EIO, "out of memory");
    o->direct = 1;
    o->f = fopen(path, "w");
    if (!o->f) {
        int err = errno;
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", path, strerror(err));
    }
    return RV_OK;
}

/* A name for one of the program's own descriptors (-o /dev/stdout): the
   descriptor is the output, whatever file it is open on; replacing that
   file by a rename would leave the descriptor writing to nothing. */
static int names_descriptor(const char *path)
{
    return strncmp(path, "/dev/fd/", 8) == 0 || strcmp(path, "/dev/stdout") == 0 ||
           strcmp(path, "/dev/stderr") == 0 || strncmp(path, "/proc/self/fd/", 14) == 0;
}

int rv_out_open(rv_out *o, const char *path, rv_err *e)
{
    int fd;
    size_t len;
    struct stat st;
    char *real = NULL;
    const char *name = path;
    memset(o, 0, sizeof *o);
    if (!path || strcmp(path, "-") == 0) {
        o->f = stdout;
        return RV_OK;
    }
    if (stat(path, &st) == 0) {
        /* Refused now, not after the run: rename() would only fail at the
           end. */
        if (S_ISDIR(st.st_mode))
            return rv_fail(e, RV_EIO, "%s: cannot write: %s", path,
                           strerror(EISDIR));
        if (!S_ISREG(st.st_mode) || names_descriptor(path))
            return open_direct(o, path, e);
        /* Through a symbolic link: replace the file it names, keep the
           link. */
        if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode))
            name = real = realpath(path, NULL);
        if (!name)
            name = path;
    }
    len = strlen(name);
    o->path = strdup(name);
    o->tmp = malloc(len + 16);
    free(real);
    if (!o->path || !o->tmp) {
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    memcpy(o->tmp, o->path, len);
    memcpy(o->tmp + len, ".tmp.XXXXXX", 12);
    fd = mkstemp(o->tmp);
    if (fd < 0) {
        int err = errno;
        free(o->tmp);
        o->tmp = NULL;
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", path, strerror(err));
    }
    o->slot = pending_add(o->tmp);
    /* mkstemp makes 0600; outputs are ordinary files. */
    fchmod(fd, 0644);
    o->f = fdopen(fd, "w");
    if (!o->f) {
        int err = errno;
        close(fd);
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", path, strerror(err));
    }
    return RV_OK;
}

int rv_out_finish(rv_out *o, rv_err *e)
{
    int bad, err;
    char name[512];
    if (!o->f)
        return o->tmp || o->direct || !o->path
                   ? RV_OK : rv_fail(e, RV_EIO, "output not open");
    snprintf(name, sizeof name, "%s", o->path ? o->path : "stdout");
    errno = 0;
    bad = fflush(o->f) != 0 || ferror(o->f);
    err = errno;
    if (!o->path) {
        o->f = NULL;
        return bad ? rv_fail(e, RV_EIO, "stdout: write error%s%s",
                             err ? ": " : "", err ? strerror(err) : "")
                   : RV_OK;
    }
    if (fclose(o->f) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    o->f = NULL;
    if (bad) {
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: write error%s%s", name, err ? ": " : "",
                       err ? strerror(err) : "");
    }
    return RV_OK;
}

int rv_out_commit(rv_out *o, rv_err *e)
{
    char name[512];
    int rc = rv_out_finish(o, e);
    if (rc != RV_OK || !o->path)
        return rc;
    snprintf(name, sizeof name, "%s", o->path);
    if (o->tmp && rename(o->tmp, o->path) != 0) {
        int err = errno;
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", name, strerror(err));
    }
    /* Renamed: the temporary name is gone, nothing to remove on a signal. */
    pending_drop(o);
    free(o->tmp);
    free(o->path);
    o->tmp = o->path = NULL;
    o->direct = 0;
    return RV_OK;
}

void rv_out_abort(rv_out *o)
{
    if (!o)
        return;
    if (o->f && o->f != stdout)
        fclose(o->f);
    o->f = NULL;
    if (o->tmp)
        unlink(o->tmp);
    pending_drop(o);
    free(o->tmp);
    free(o->path);
    o->tmp = o->path = NULL;
    o->direct = 0;
}
