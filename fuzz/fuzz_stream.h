/*
 * fuzz_stream — what the stream readers' harnesses share: the input as a
 * FILE named NAME, and the contract a rejection must keep (RV_EINPUT, the
 * same code in the error, a message that starts with the file's name).
 */
#ifndef FUZZ_STREAM_H
#define FUZZ_STREAM_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rv_err.h"

#define NAME "fuzz.tsv"

/* The input as a stream; NULL for an empty one (fmemopen rejects it). */
static inline FILE *fuzz_stream_open(const uint8_t *data, size_t size)
{
    return size ? fmemopen((void *)(uintptr_t)data, size, "rb") : NULL;
}

/* Abort (so libFuzzer keeps the input) unless status rc with error e is a
   proper rejection. */
static inline void fuzz_check_rejection(const char *harness, int rc, const rv_err *e)
{
    if (rc != RV_EINPUT || e->code != rc || strncmp(e->msg, NAME ":", strlen(NAME) + 1) != 0) {
        fprintf(stderr, "%s: status %d (error %d): %s\n", harness, rc, e->code, e->msg);
        abort();
    }
}

#endif
