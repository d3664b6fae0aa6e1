/*
 * fuzz_green3d — libFuzzer harness for the readers of the stages' cache
 * files: ground3d's Green's functions (g3_response_read, what --response
 * reads) and ground2d's unit response (g2_response_read), on the input as
 * a stream (a pipe: its length cannot be checked before reading).
 *
 * A file is read whole or rejected with RV_EINPUT and a message naming it;
 * a response read must hold what the superposition relies on: every
 * frequency's table empty or of six points or more with a positive step,
 * the tables adding up to the points, finite values.  Anything else aborts
 * so that libFuzzer keeps the input.  A header promising more than the
 * stream holds must not cost more memory than the stream.
 */
#include <complex.h>
#include <math.h>

#include "fuzz_stream.h"

#include "g2_response.h"
#include "g3_response.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_g3(const g3_response *r)
{
    const g3_bank *b = &r->bank;
    size_t i, total = 0;
    for (i = 0; i < b->n_freq; i++) {
        if (b->n_r[i] && (b->n_r[i] < 6 || !(b->dr[i] > 0.0) || b->off[i] != total)) {
            fprintf(stderr, "fuzz_green3d: frequency %zu: %zu points, step %g, offset %zu\n",
                    i, b->n_r[i], b->dr[i], b->off[i]);
            abort();
        }
        total += b->n_r[i];
    }
    if (total != b->n_total || !r->key) {
        fprintf(stderr, "fuzz_green3d: %zu points in the tables, %zu promised\n", total,
                b->n_total);
        abort();
    }
    for (i = 0; i < b->n_total; i++)
        if (!isfinite(creal(b->hz[i])) || !isfinite(cimag(b->hr[i]))) {
            fprintf(stderr, "fuzz_green3d: point %zu is not finite\n", i);
            abort();
        }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    g3_response r3;
    g2_response r2;
    rv_err e;
    FILE *f;
    int rc;
    if (!(f = fuzz_stream_open(data, size)))
        return 0;
    rv_err_clear(&e);
    rc = g3_response_read(f, NAME, &r3, &e);
    fclose(f);
    if (rc != RV_OK)
        fuzz_check_rejection("fuzz_green3d", rc, &e);
    else
        check_g3(&r3);
    g3_response_free(&r3);
    if (!(f = fuzz_stream_open(data, size)))
        return 0;
    rv_err_clear(&e);
    rc = g2_response_read(f, NAME, &r2, &e);
    fclose(f);
    if (rc != RV_OK)
        fuzz_check_rejection("fuzz_green3d (ground2d)", rc, &e);
    g2_response_free(&r2);
    return 0;
}
