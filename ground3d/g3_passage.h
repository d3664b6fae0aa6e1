/*
 * g3_passage — the loads of a passage on the ground: every sleeper's
 * support force at its own place, the whole passage long, from a forces
 * record (or one sleeper's, from a load record).
 *
 * Only changes of force radiate, so the loads are force rates Ḟ (N/s):
 * a constant part (the track's own weight, a vehicle standing where the
 * record starts) drops out, and nothing is switched on at the record's
 * start.  The train comes from far away and leaves to far away:
 *  - the passage pattern Φ̇(τ) — the rate of a fully supported sleeper as
 *    the whole car passes over it — is the median, at each time, of the
 *    rates of the record's sleepers whose passage the record holds whole
 *    (quiet at the record's start and end), each shifted by its distance
 *    from the reference sleeper over the speed (on a uniform track the
 *    sleepers' forces are the same history shifted by spacing/speed);
 *  - every sleeper from ground.passage.extension before the receivers to as
 *    far after them (virtual sleepers beyond the modelled track included)
 *    carries Φ̇ shifted to its place;
 *  - the modelled sleepers (but those within solver.end_margin of the
 *    track's ends, where the finite rail bends otherwise) carry, during the
 *    record, their own rates instead: the pattern plus a correction on
 *    [0, T] — at the voids, the loads track2d computed;
 *  - identical cars of a train (the record's cars, car_length_m) repeat the
 *    whole set, each car_length/speed later: the track's responses to the
 *    cars are superposed (valid when the track has settled between cars, as
 *    it has 25 m apart on ballast).
 * A load record (one sleeper) is applied at that sleeper alone: its rate,
 * the record's F − F(0).
 *
 * Each rail seat carries a point force at ±gauge/2 across the track
 * (ground.load.rails 2), or one at the centreline (rails 1, footprint
 * point); footprint sleeper spreads the sleeper's rails × F evenly over its
 * length.  The histories are resampled to the ground's step by band-limited
 * (spectral) decimation, so nothing above f_max aliases into the band.
 */
#ifndef G3_PASSAGE_H
#define G3_PASSAGE_H

#include "g3_field.h"
#include "rv_ground.h"
#include "rv_record.h"

typedef struct g3_passage {
    g3_source *src;
    size_t n_src;
    double *loads;          /* n_loads × n_t rates, N/s, at dt */
    size_t n_loads, n_t;
    double dt;
    double t_start;         /* record time of the window's start (s) */
    double duration;        /* window length the field needs (s) */
    size_t repeats;         /* cars */
    double repeat_delay;
    double receiver_y;      /* along-track position of the receivers (m) */
    long sleepers_total;    /* modelled + virtual sleepers loaded */
    long reference;         /* the record's sleeper the pattern is aligned to; -1 */
    size_t n_pattern;       /* sleepers the pattern's median is taken over */
    double peak_force;      /* the largest force of the record (N) */
    double f_max;           /* the loads' band limit (Hz) */
} g3_passage;

/*
 * The passage of a forces record on the case's ground: receivers are at
 * the distances `rec_x` across, at ground.receiver_y (auto: the record's
 * observed sleeper).  f_max: the highest frequency (NaN: from the rates'
 * spectrum per ground.spectrum.energy_share, at most frequency_cap); dt is
 * the record's step times the largest power of two not above
 * ground.spectrum.dt (auto: 1/(3 f_max)).  end_margin: modelled sleepers
 * this near the rail ends carry the pattern, not their own forces.
 * Messages name the record.
 */
int g3_passage_forces(const rv_ground *g, const rv_forces *rec, double end_margin,
                      double cs_min, const char *name, const double *rec_x, size_t n_rec,
                      g3_passage *out, rv_err *e);

/* The same for a load record (one sleeper's force).  cs_min: the slowest
   shear speed of the ground (the window must hold its travel).  Like the
   forces, its rate of change is what loads the ground: F(t) − F(t0), held
   after the last row.  RV_ENUM if that rate's spectrum would overflow
   double precision (a record scaled by 1e150). */
int g3_passage_load(const rv_ground *g, const rv_load *rec, double cs_min, const char *name,
                    const double *rec_x, size_t n_rec, g3_passage *out, rv_err *e);

/* The finest step of a load record the ground can use (s): a hundredth
   of the period of ground.spectrum.max_frequency, or else of its
   frequency_cap (rv_load_read_at resamples long records to it). */
double g3_load_step(const rv_ground *g);

void g3_passage_free(g3_passage *p);

#endif
