#include "rv_err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/*
 * A message cut at RV_ERR_MSG may end inside a UTF-8 sequence (a name, a
 * unit's middle dot): drop the partial character, so what is printed is
 * still text.  len is the string's length.
 */
static void cut_at_character(char *s, size_t len)
{
    size_t start = len, need;
    unsigned char lead;
    while (start > 0 && len - start < 4 && ((unsigned char)s[start - 1] & 0xC0) == 0x80)
        start--;
    if (start == 0)
        return;
    lead = (unsigned char)s[start - 1];
    if (lead < 0xC0)
        return; /* ASCII (or stray continuation bytes): nothing cut */
    need = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : 2;
    if (len - (start - 1) < need)
        s[start - 1] = '\0';
}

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
        int len;
        va_start(ap, fmt);
        len = vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        if (len >= (int)sizeof e->msg)
            cut_at_character(e->msg, strlen(e->msg));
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
    if (vsnprintf(head, sizeof head, fmt, ap) >= (int)sizeof head)
        cut_at_character(head, strlen(head));
    va_end(ap);
    memcpy(old, e->msg, sizeof old);
    /* Truncation is acceptable: the head names the context, the rest may be
       cut at RV_ERR_MSG. */
    {
        size_t hl = strlen(head), ol = strlen(old);
        if (ol > sizeof e->msg - 1 - hl)
            ol = sizeof e->msg - 1 - hl;
        memcpy(e->msg, head, hl);
        memcpy(e->msg + hl, old, ol);
        e->msg[hl + ol] = '\0';
        cut_at_character(e->msg, hl + ol);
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
    cut_at_character(e->msg, strlen(e->msg));
}
