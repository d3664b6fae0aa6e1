/*
 * rv_err — status codes and error reports shared by every railvib stage.
 *
 * Every function that can fail returns an int status (RV_OK on success) and,
 * on failure, fills a caller-owned rv_err with the message a user will read.
 * The numeric codes are the programs' exit codes (SPEC §6), so a status can be
 * passed straight to exit().
 */
#ifndef RV_ERR_H
#define RV_ERR_H

#include <stddef.h>

enum {
    RV_OK = 0,
    RV_EUSAGE = 2,  /* bad command-line option */
    RV_EINPUT = 3,  /* invalid case file, record or value */
    RV_EIO = 4,     /* cannot read or write, out of memory */
    RV_ENUM = 5     /* singular matrix, divergence, NaN */
};

#define RV_ERR_MSG 1024

typedef struct rv_err {
    int code;               /* one of the RV_E* codes, RV_OK when clear */
    char msg[RV_ERR_MSG];   /* message without program name or newline */
} rv_err;

/* Clear an error report. Accepts NULL. */
void rv_err_clear(rv_err *e);

/*
 * Record a failure: formats the message into e (if e is not NULL) and
 * returns code, so callers can write `return rv_fail(e, RV_EINPUT, ...)`.
 * A message already present is kept (the first failure is the cause).
 */
int rv_fail(rv_err *e, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prefix context ("while reading X: ") to an existing message. */
void rv_err_prefix(rv_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Append advice ("; check X") to an existing message. */
void rv_err_suffix(rv_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
