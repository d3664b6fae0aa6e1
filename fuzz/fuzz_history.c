/*
 * fuzz_history — libFuzzer harness for the velocity-history reader of
 * `pipeline metrics` (pl_history_read), on the input as a stream, and the
 * metrics of what it accepts (small histories: each costs FFTs).
 *
 * A history is read whole or rejected with RV_EINPUT and a message naming
 * it; one read holds at least two rows, one channel or more, finite
 * values and a positive constant step.  Anything else aborts so that
 * libFuzzer keeps the input.
 */
#include <math.h>

#include "fuzz_stream.h"

#include "pl_metrics.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pl_history h;
    rv_err e;
    FILE *f, *out;
    int rc;
    size_t i;
    if (!(f = fuzz_stream_open(data, size)))
        return 0;
    rv_err_clear(&e);
    rc = pl_history_read(f, NAME, &h, &e);
    fclose(f);
    if (rc != RV_OK) {
        fuzz_check_rejection("fuzz_history", rc, &e);
        return 0;
    }
    if (h.n_t < 2 || h.n_ch < 1 || !(h.dt > 0.0) || !isfinite(h.dt)) {
        fprintf(stderr, "fuzz_history: accepted %zu rows, %zu channels, step %g\n", h.n_t,
                h.n_ch, h.dt);
        abort();
    }
    for (i = 0; i < h.n_t * h.n_ch; i++)
        if (!isfinite(h.v[i])) {
            fprintf(stderr, "fuzz_history: accepted value %zu: %g\n", i, h.v[i]);
            abort();
        }
    if (h.n_t * h.n_ch <= 2048 && (out = fopen("/dev/null", "w"))) {
        if (pl_metrics_write(&h, 1e-9, out, out, &e) != RV_OK) {
            fprintf(stderr, "fuzz_history: the metrics of an accepted history failed: %s\n",
                    e.msg);
            abort();
        }
        fclose(out);
    }
    pl_history_free(&h);
    return 0;
}
