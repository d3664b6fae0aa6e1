/*
 * fuzz_record — libFuzzer harness for the load-record reader (rv_load_read,
 * what ground2d and the pipeline read track2d's output with), on the input
 * as a stream.
 *
 * A record is either read whole or rejected with RV_EINPUT and a message
 * naming the record (and the line, where one is to blame); a record read
 * must hold what the reader promises: at least two rows, finite numbers,
 * increasing time.  Anything else aborts so that libFuzzer keeps the input.
 */
#include <math.h>

#include "fuzz_stream.h"

#include "rv_record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rv_load l;
    rv_err e;
    FILE *f;
    int rc;
    size_t i;
    if (!(f = fuzz_stream_open(data, size)))
        return 0;
    rv_err_clear(&e);
    rc = rv_load_read(f, NAME, &l, &e);
    fclose(f);
    if (rc != RV_OK) {
        fuzz_check_rejection("fuzz_record", rc, &e);
        if (l.t || l.force || l.n) {
            fprintf(stderr, "fuzz_record: a rejected record keeps its rows\n");
            abort();
        }
        return 0;
    }
    if (l.n < 2 || !isfinite(l.h.spacing_m) || l.h.sleeper < 0) {
        fprintf(stderr, "fuzz_record: accepted %zu rows, spacing %g, sleeper %ld\n", l.n,
                l.h.spacing_m, l.h.sleeper);
        abort();
    }
    for (i = 0; i < l.n; i++)
        if (!isfinite(l.t[i]) || !isfinite(l.force[i]) || (i > 0 && !(l.t[i] > l.t[i - 1]))) {
            fprintf(stderr, "fuzz_record: accepted row %zu: %g %g\n", i, l.t[i], l.force[i]);
            abort();
        }
    rv_load_free(&l);
    return 0;
}
