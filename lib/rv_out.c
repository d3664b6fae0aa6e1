#include "rv_out.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <stdio.h>
#include <unistd.h>

int rv_out_open(rv_out *o, const char *path, rv_err *e)
{
    int fd;
    size_t len;
    memset(o, 0, sizeof *o);
    if (!path || strcmp(path, "-") == 0) {
        o->f = stdout;
        return RV_OK;
    }
    len = strlen(path);
    o->path = strdup(path);
    o->tmp = malloc(len + 16);
    if (!o->path || !o->tmp) {
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    memcpy(o->tmp, path, len);
    memcpy(o->tmp + len, ".tmp.XXXXXX", 12);
    fd = mkstemp(o->tmp);
    if (fd < 0) {
        int err = errno;
        free(o->tmp);
        o->tmp = NULL;
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", path, strerror(err));
    }
    /* mkstemp makes 0600; outputs are ordinary files. */
    fchmod(fd, 0644);
    o->f = fdopen(fd, "w");
    if (!o->f) {
        close(fd);
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", path, strerror(errno));
    }
    return RV_OK;
}

int rv_out_finish(rv_out *o, rv_err *e)
{
    int bad, err;
    char name[512];
    if (!o->f)
        return o->tmp || !o->path ? RV_OK : rv_fail(e, RV_EIO, "output not open");
    snprintf(name, sizeof name, "%s", o->path ? o->path : "stdout");
    bad = fflush(o->f) != 0 || ferror(o->f);
    err = errno;
    if (!o->path) {
        o->f = NULL;
        return bad ? rv_fail(e, RV_EIO, "stdout: write error: %s", strerror(err))
                   : RV_OK;
    }
    if (fclose(o->f) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    o->f = NULL;
    if (bad) {
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: write error: %s", name, strerror(err));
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
    if (rename(o->tmp, o->path) != 0) {
        int err = errno;
        rv_out_abort(o);
        return rv_fail(e, RV_EIO, "%s: cannot write: %s", name, strerror(err));
    }
    free(o->tmp);
    free(o->path);
    o->tmp = o->path = NULL;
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
    free(o->tmp);
    free(o->path);
    o->tmp = o->path = NULL;
}
