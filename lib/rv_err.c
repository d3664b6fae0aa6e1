#include "rv_err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void rv_err_clear(rv_err *e)
{
    if (e) {
        e->code = RV_OK;
        e->msg[0] = '\0';
    }
}

int rv_fail(rv_err *e, int code, const char *fmt, ...)
{
    if (e && e->code == RV_OK) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
    }
    return code;
}

void rv_err_prefix(rv_err *e, const char *fmt, ...)
{
    char head[RV_ERR_MSG], old[RV_ERR_MSG];
    va_list ap;
    if (!e)
        return;
    va_start(ap, fmt);
    vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    memcpy(old, e->msg, sizeof old);
    /* Truncation is acceptable: the head names the context, the rest may be
       cut at RV_ERR_MSG. */
    {
        size_t hl = strlen(head), ol = strlen(old);
        if (hl > sizeof e->msg - 1)
            hl = sizeof e->msg - 1;
        if (ol > sizeof e->msg - 1 - hl)
            ol = sizeof e->msg - 1 - hl;
        memcpy(e->msg, head, hl);
        memcpy(e->msg + hl, old, ol);
        e->msg[hl + ol] = '\0';
    }
}

void rv_err_suffix(rv_err *e, const char *fmt, ...)
{
    size_t len;
    va_list ap;
    if (!e)
        return;
    len = strlen(e->msg);
    if (len + 1 >= sizeof e->msg)
        return;
    va_start(ap, fmt);
    /* Cut at RV_ERR_MSG like the message itself. */
    vsnprintf(e->msg + len, sizeof e->msg - len, fmt, ap);
    va_end(ap);
}
