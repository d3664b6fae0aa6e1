/*
 * fuzz_sound — libFuzzer harness for the readers of trackfreq's records
 * that the pipeline's sound-power tables read (pl_sound_read_power, the
 * sound power record by its columns' names and its `# Lw_A_dB:` and
 * `# Lw_ref_A_dB:` lines; pl_sound_read_receptance), on the input as a
 * stream, the first byte choosing the reader.
 *
 * A record is either read or rejected with RV_EINPUT and a message naming
 * the record; a record read must hold what the reader promises: at least
 * one row, every value and total a finite number.  Anything else aborts
 * so that libFuzzer keeps the input.
 */
#include <math.h>

#include "fuzz_stream.h"

#include "pl_sound.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Whether v[0..n) are finite. */
static int finite_all(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pl_sound p;
    rv_err e;
    FILE *f;
    int rc, power;
    if (size < 2)
        return 0;
    power = data[0] & 1;
    if (!(f = fuzz_stream_open(data + 1, size - 1)))
        return 0;
    memset(&p, 0, sizeof p);
    rv_err_clear(&e);
    rc = power ? pl_sound_read_power(f, NAME, &p, &e) : pl_sound_read_receptance(f, NAME, &p, &e);
    fclose(f);
    if (rc != RV_OK) {
        fuzz_check_rejection("fuzz_sound", rc, &e);
        if (p.f_c || p.f || p.n_bands || p.n_freq) {
            fprintf(stderr, "fuzz_sound: a rejected record keeps its rows\n");
            abort();
        }
        return 0;
    }
    if (power ? !(p.n_bands >= 1 && isfinite(p.lw_a_dB) && isfinite(p.lw_ref_a_dB) &&
                  finite_all(p.f_c, p.n_bands) && finite_all(p.lw, p.n_bands) &&
                  finite_all(p.force, p.n_bands))
              : !(p.n_freq >= 1 && finite_all(p.f, p.n_freq) &&
                  finite_all(p.rec_abs, p.n_freq) && finite_all(p.rec_phase, p.n_freq))) {
        fprintf(stderr, "fuzz_sound: accepted %zu bands, %zu frequencies that break a promise\n",
                p.n_bands, p.n_freq);
        abort();
    }
    pl_sound_free(&p);
    return 0;
}
