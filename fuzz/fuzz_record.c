/*
 * fuzz_record — libFuzzer harness for the load-record reader (rv_load_read,
 * what ground2d and the pipeline read track2d's output with), on the input
 * as a stream.
 *
 * A record is either read whole or rejected with RV_EINPUT and a message
 * naming the record (and the line, where one is to blame); a record read
 * must hold what the reader promises: at least two rows, finite numbers,
 * increasing time, header values in their ranges, the rows' own peak.  Anything else aborts so that libFuzzer keeps the input.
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
    /* Every header value in its key's range (0: not given), the peak
       the rows' own. */
    if (l.n < 2 || l.rows_read != l.n || !(l.h.spacing_m >= 0.0 && l.h.spacing_m <= 10.0) ||
        l.h.sleeper < 0 || !(l.h.support_k_N_m >= 0.0 && isfinite(l.h.support_k_N_m)) ||
        !(l.h.speed_m_s >= 0.0 && l.h.speed_m_s <= 150.0) ||
        !(fabs(l.h.peak_sleeper_displacement_m) <= 1.0) || !(l.h.has & 1u)) {
        fprintf(stderr, "fuzz_record: accepted %zu rows, spacing %g, sleeper %ld, k %g, "
                "speed %g\n", l.n, l.h.spacing_m, l.h.sleeper, l.h.support_k_N_m,
                l.h.speed_m_s);
        abort();
    }
    {
        double peak = -HUGE_VAL;
        for (i = 0; i < l.n; i++) {
            if (!isfinite(l.t[i]) || !isfinite(l.force[i]) ||
                (i > 0 && !(l.t[i] > l.t[i - 1]))) {
                fprintf(stderr, "fuzz_record: accepted row %zu: %g %g\n", i, l.t[i],
                        l.force[i]);
                abort();
            }
            peak = fmax(peak, l.force[i]);
        }
        if (peak != l.h.peak_force_N) {
            fprintf(stderr, "fuzz_record: peak %g, the rows' %g\n", l.h.peak_force_N, peak);
            abort();
        }
    }
    rv_load_free(&l);
    return 0;
}
