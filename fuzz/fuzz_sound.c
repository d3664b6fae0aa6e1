/*
 * fuzz_sound — libFuzzer harness for the readers of trackfreq's records
 * that the pipeline's sound-power tables read (pl_sound_read_power, the
 * sound power record by its columns' names and its `# Lw_A_dB:` and
 * `# Lw_ref_A_dB:` lines; pl_sound_read_receptance; pl_sound_read_sleeper,
 * the sleeper's velocity along it), on the input as a stream, the first
 * byte choosing the reader (modulo 3: 0 receptance, 1 sound power, 2
 * sleeper velocity).
 *
 * A record is either read or rejected with RV_EINPUT and a message naming
 * the record; a record read must hold what the reader promises: at least
 * one row, every value and total a finite number; a sleeper velocity
 * record whole bands of its nodes, the same nodes each band, increasing
 * from x >= 0, and no negative velocity.  Anything else aborts so that
 * libFuzzer keeps the input.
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

/* Whether a sleeper velocity record read keeps the reader's promise. */
static int sleeper_ok(const pl_sound *p)
{
    size_t i, m = p->n_nodes;
    if (!(p->n_along >= 1 && m >= 1 && p->n_along % m == 0 && finite_all(p->al_f, p->n_along) &&
          finite_all(p->al_x, p->n_along) && finite_all(p->al_v, p->n_along) && p->al_x[0] >= 0))
        return 0;
    for (i = 0; i < p->n_along; i++)
        if (p->al_v[i] < 0 || p->al_x[i] != p->al_x[i % m] ||
            (i % m && (p->al_x[i] <= p->al_x[i - 1] || p->al_f[i] != p->al_f[i - 1])) ||
            (i >= m && i % m == 0 && p->al_f[i] <= p->al_f[i - 1]))
            return 0;
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pl_sound p;
    rv_err e;
    FILE *f;
    int rc, which;
    if (size < 2)
        return 0;
    which = data[0] % 3;
    if (!(f = fuzz_stream_open(data + 1, size - 1)))
        return 0;
    memset(&p, 0, sizeof p);
    rv_err_clear(&e);
    rc = which == 1   ? pl_sound_read_power(f, NAME, &p, &e)
         : which == 2 ? pl_sound_read_sleeper(f, NAME, &p, &e)
                      : pl_sound_read_receptance(f, NAME, &p, &e);
    fclose(f);
    if (rc != RV_OK) {
        fuzz_check_rejection("fuzz_sound", rc, &e);
        if (p.f_c || p.f || p.al_f || p.n_bands || p.n_freq || p.n_along) {
            fprintf(stderr, "fuzz_sound: a rejected record keeps its rows\n");
            abort();
        }
        return 0;
    }
    if (which == 2   ? !sleeper_ok(&p)
        : which == 1 ? !(p.n_bands >= 1 && isfinite(p.lw_a_dB) && isfinite(p.lw_ref_a_dB) &&
                         finite_all(p.f_c, p.n_bands) && finite_all(p.lw, p.n_bands) &&
                         finite_all(p.force, p.n_bands))
                     : !(p.n_freq >= 1 && finite_all(p.f, p.n_freq) &&
                         finite_all(p.rec_abs, p.n_freq) && finite_all(p.rec_phase, p.n_freq))) {
        fprintf(stderr, "fuzz_sound: accepted %zu bands, %zu frequencies, %zu sleeper rows "
                "that break a promise\n", p.n_bands, p.n_freq, p.n_along);
        abort();
    }
    pl_sound_free(&p);
    return 0;
}
