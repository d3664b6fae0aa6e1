/*
 * fuzz_table — libFuzzer harness for the x/y table reader of `pipeline fit
 * FILE` (pl_groups_read), on the input as a stream.
 *
 * A table is either read whole (every group with at least one point, finite
 * x and y) or rejected with RV_EINPUT and a message naming the file and
 * line; anything else aborts so that libFuzzer keeps the input.
 */
#include <math.h>

#include "fuzz_stream.h"

#include "pl_table.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pl_groups gs;
    rv_err e;
    FILE *f;
    int rc;
    size_t g, i;
    if (!(f = fuzz_stream_open(data, size)))
        return 0;
    rv_err_clear(&e);
    rc = pl_groups_read(f, NAME, &gs, &e);
    fclose(f);
    if (rc != RV_OK) {
        fuzz_check_rejection("fuzz_table", rc, &e);
        if (gs.n || gs.g) {
            fprintf(stderr, "fuzz_table: a rejected table keeps its groups\n");
            abort();
        }
        return 0;
    }
    if (gs.n == 0)
        abort();
    for (g = 0; g < gs.n; g++) {
        if (gs.g[g].n == 0)
            abort();
        for (i = 0; i < gs.g[g].n; i++)
            if (!isfinite(gs.g[g].x[i]) || !isfinite(gs.g[g].y[i]))
                abort();
    }
    pl_groups_free(&gs);
    return 0;
}
