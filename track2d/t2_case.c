#include "t2_case.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define OFF(f) offsetof(t2_case, f)
#define INF HUGE_VAL

/* Units per key kind, for brevity in the table. */
#define NUM(path, field, dim, lo, hi, fl, def, unit, doc, src)                  \
    {path, RV_KEY_NUMBER, OFF(field), dim, lo, hi, fl, NULL, 0, def, unit, doc, src, NULL}
#define INT(path, field, lo, hi, fl, def, doc, src)                             \
    {path, RV_KEY_INT, OFF(field), {0, 0, 0}, lo, hi, fl, NULL, 0, def, NULL, doc, src, NULL}
#define ENUM(path, field, choices, def, doc, src)                               \
    {path, RV_KEY_ENUM, OFF(field), {0, 0, 0}, 0, 0, 0, choices, 0, def, NULL, doc, src, NULL}

#define POS RV_KEY_MIN_EXCL

static const rv_key keys[] = {
    {"name", RV_KEY_STRING, OFF(name), {0, 0, 0}, 0, 0, 0, NULL, 0, "case",
     NULL, "case name, written into records and plot titles", "—", NULL},

    INT("track.sleepers", sleepers, 5, 100000, 0, "101",
        "number of sleepers (rail length (sleepers−1)·spacing; free rail ends "
        "over the end sleepers)",
        "long enough for the 20 m vehicle to start and finish clear of the "
        "ends and the voids (see solver.approach)"),
    NUM("track.spacing", spacing, RV_D_LENGTH, 0, INF, POS, "0.6 m", "m",
        "sleeper spacing", "the detector paper (L = 0.6 m)"),
    NUM("track.rail.E", rail_E, RV_D_PRESSURE, 0, INF, POS, "2.1e11 Pa", "Pa",
        "rail Young's modulus", "UIC60/60E1 steel; the detector paper EI = 6.4 MN·m²"),
    NUM("track.rail.I", rail_I, RV_D_AREA_MOMENT, 0, INF, POS, "3.055e-5 m^4",
        "m^4", "rail second moment of area (one rail)", "UIC60/60E1"),
    NUM("track.rail.mass", rail_mass, RV_D_MASS_PER_LENGTH, 0, INF, POS,
        "60.34 kg/m", "kg/m", "rail mass per length (one rail)", "UIC60/60E1"),
    INT("track.rail.elements_per_bay", rail_elements_per_bay, 1, 64, 0, "4",
        "Euler–Bernoulli elements per sleeper bay",
        "convergence test: doubling changes the peak force < 0.5 %"),
    NUM("track.rail.alpha", rail_alpha, RV_D_PER_TIME, 0, INF, 0, "0", "1/s",
        "rail Rayleigh damping, mass-proportional (C = αM + βK)",
        "Zakeri et al. (αR); off by default: the pads and supports dominate"),
    NUM("track.rail.beta", rail_beta, RV_D_TIME, 0, INF, 0, "0", "s",
        "rail Rayleigh damping, stiffness-proportional", "Zakeri et al. (βR)"),
    NUM("track.fastener.k", fastener_k, RV_D_STIFFNESS, 0, INF, POS,
        "120 MN/m", "N/m", "rail pad/fastener stiffness per rail seat",
        "the detector paper (k_p)"),
    NUM("track.fastener.c", fastener_c, RV_D_DAMPING, 0, INF, 0,
        "80 kN*s/m", "N·s/m", "rail pad/fastener damping per rail seat",
        "the detector paper (c_p)"),
    NUM("track.sleeper.mass", sleeper_mass, RV_D_MASS, 0, INF, POS, "150 kg",
        "kg", "sleeper mass carried by one rail (half a sleeper)",
        "the detector paper (M_sl)"),
    NUM("track.support.k", support_k, RV_D_STIFFNESS, 0, INF, POS, "50 MN/m",
        "N/m", "sleeper support (ballast + subgrade) stiffness per rail seat",
        "Zakeri et al. (lowest of its 50–200 MN/m range)"),
    NUM("track.support.c", support_c, RV_D_DAMPING, 0, INF, 0, "60 kN*s/m",
        "N·s/m", "sleeper support damping per rail seat", "the detector paper (c_b)"),
    INT("track.unsupported.count", unsup_count, 0, 100000, 0, "1",
        "number of consecutive unsupported sleepers", "Zakeri et al. (0, 1, 2)"),
    NUM("track.unsupported.gap", unsup_gap, RV_D_LENGTH, 0, 0.1, 0, "1.5 mm",
        "m", "void depth under each unsupported sleeper",
        "Zakeri et al. (gaps up to 2 mm; 1.5 mm quoted)"),
    INT("track.unsupported.first", unsup_first, 0, 100000, RV_KEY_AUTO, "auto",
        "index of the first unsupported sleeper (auto: the middle sleeper, "
        "sleepers/2); with none unsupported, the sleeper observed",
        "—"),
    {"track.unsupported.sleepers", RV_KEY_ROWS, OFF(unsup_list), {0, 0, 0}, 0, 0,
     0, NULL, sizeof(t2_void), "[]", NULL,
     "explicit voids [{index: i, gap: g}, ...]; when not empty, replaces "
     "count/gap/first", "—", NULL},
    {"track.unsupported.sleepers.*.index", RV_KEY_INT, offsetof(t2_void, index),
     {0, 0, 0}, 0, 100000, RV_KEY_REQUIRED, NULL, 0, NULL, NULL,
     "sleeper index of this void", "—", NULL},
    {"track.unsupported.sleepers.*.gap", RV_KEY_NUMBER, offsetof(t2_void, gap),
     RV_D_LENGTH, 0, 0.1, RV_KEY_REQUIRED, NULL, 0, NULL, "m",
     "void depth of this sleeper", "—", NULL},

    ENUM("vehicle.model", vehicle_model, "ten_dof|moving_loads", "ten_dof",
         "ten_dof: car body and bogies (bounce, pitch) and four wheels; "
         "moving_loads: constant wheel forces, no vehicle dynamics",
         "Zakeri et al."),
    NUM("vehicle.speed", speed, RV_D_SPEED, 0, 150, POS, "100 km/h", "m/s",
        "running speed", "Zakeri et al. (100–200 km/h)"),
    NUM("vehicle.axle_load", axle_load, RV_D_FORCE, 0, INF, POS | RV_KEY_AUTO,
        "auto", "N",
        "moving_loads: force per wheel on this rail (auto: the ten_dof "
        "vehicle's static wheel load)", "the composite-sleeper paper, Table 2 masses"),
    {"vehicle.axles", RV_KEY_NUMBER_LIST, OFF(axles), RV_D_LENGTH, 0, 1000,
     RV_KEY_AUTO, NULL, 0, "auto", "m",
     "moving_loads: wheel positions behind the first wheel (auto: the "
     "ten_dof geometry, [0, 2.5, 17.5, 20] m); [0] is one moving force",
     "the composite-sleeper paper, Table 2", NULL},
    NUM("vehicle.body.mass", body_mass, RV_D_MASS, 0, INF, POS, "39600 kg",
        "kg", "car body mass (whole vehicle; halved for one rail)",
        "the composite-sleeper paper, Table 2 (CRH2)"),
    NUM("vehicle.body.pitch_inertia", body_inertia, RV_D_INERTIA, 0, INF, POS,
        "1.94e6 kg*m^2", "kg·m²", "car body pitch inertia (whole vehicle)",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.bogie.mass", bogie_mass, RV_D_MASS, 0, INF, POS, "3500 kg",
        "kg", "bogie frame mass (whole bogie)", "the composite-sleeper paper, Table 2"),
    NUM("vehicle.bogie.pitch_inertia", bogie_inertia, RV_D_INERTIA, 0, INF,
        POS, "1752 kg*m^2", "kg·m²", "bogie pitch inertia (whole bogie)",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.wheelset.mass", wheelset_mass, RV_D_MASS, 0, INF, POS,
        "2000 kg", "kg", "wheelset mass (both wheels)", "the composite-sleeper paper, Table 2"),
    NUM("vehicle.primary.k", primary_k, RV_D_STIFFNESS, 0, INF, POS,
        "1.89e6 N/m", "N/m", "primary suspension stiffness per axle box",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.primary.c", primary_c, RV_D_DAMPING, 0, INF, 0,
        "1.96e4 N*s/m", "N·s/m", "primary suspension damping per axle box",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.secondary.k", secondary_k, RV_D_STIFFNESS, 0, INF, POS,
        "1.176e6 N/m", "N/m", "secondary suspension stiffness per bogie side",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.secondary.c", secondary_c, RV_D_DAMPING, 0, INF, 0,
        "4.0e4 N*s/m", "N·s/m", "secondary suspension damping per bogie side",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.axle_spacing", axle_spacing, RV_D_LENGTH, 0, 100, POS,
        "2.5 m", "m", "fixed axle spacing (wheelbase of a bogie)",
        "the composite-sleeper paper, Table 2"),
    NUM("vehicle.bogie_spacing", bogie_spacing, RV_D_LENGTH, 0, 100, POS,
        "17.5 m", "m", "bogie centre distance", "the composite-sleeper paper, Table 2"),
    NUM("vehicle.wheel_radius", wheel_radius, RV_D_LENGTH, 0, 5, POS,
        "0.43 m", "m", "wheel rolling radius", "the composite-sleeper paper, Table 2"),
    INT("vehicle.cars", cars, 1, 100, 0, "1", "identical cars in the train: track2d runs "
        "one; ground3d superposes their track forces, each car vehicle.car_length "
        "behind the one before (written into the forces record)",
        "one car, as the papers"),
    NUM("vehicle.car_length", car_length, RV_D_LENGTH, 0, 500, POS, "25 m", "m",
        "distance from a car's first wheel to the next car's first wheel",
        "CRH2 intermediate car, 25 m over couplers"),

    ENUM("contact.model", contact_model, "hertz|linear", "hertz",
         "hertz: F = (δ/G)^(3/2) for δ > 0, else 0 (loss of contact); "
         "linear: F = k·δ + c·δ̇, bonded", "the composite-sleeper paper, eq. (5)"),
    NUM("contact.hertz.G", hertz_G, RV_D_HERTZ_G, 0, INF, POS | RV_KEY_AUTO,
        "auto", "m/N^(2/3)",
        "Hertz constant (auto: G = 4.57e-8·R^(-0.149) m/N^(2/3), conical "
        "tread, R in m)", "Zhai, Vehicle–Track Coupled Dynamics"),
    NUM("contact.linear.k", linear_k, RV_D_STIFFNESS, 0, INF,
        POS | RV_KEY_AUTO, "auto", "N/m",
        "linear contact stiffness (auto: the Hertz tangent 3/(2G)·Q^(1/3) at "
        "the static wheel load Q)", "—"),
    NUM("contact.linear.c", linear_c, RV_D_DAMPING, 0, INF, 0, "0", "N·s/m",
        "linear contact damping (acts on ż_wheel − ẇ_rail at the wheel)", "—"),

    ENUM("irregularity.type", irr_type, "none|harmonic|german_low", "none",
         "vertical rail profile: none, harmonic (amplitude·sin(2πx/λ)), or "
         "a sample of the German high-speed low-disturbance spectrum",
         "the composite-sleeper paper, eq. (6)"),
    NUM("irregularity.amplitude", irr_amplitude, RV_D_LENGTH, 0, 0.1, 0,
        "0.5 mm", "m", "harmonic: amplitude (positive = dip)", "—"),
    NUM("irregularity.wavelength", irr_wavelength, RV_D_LENGTH, 0, 1000, POS,
        "5 m", "m", "harmonic: wavelength", "—"),
    NUM("irregularity.Av", irr_Av, RV_D_PSD_ROUGHNESS, 0, INF, 0,
        "4.032e-7 m", "m²·rad/m",
        "german_low: roughness constant A_v of S(Ω) = A_v·Ωc²/((Ω²+Ωr²)"
        "(Ω²+Ωc²))", "the composite-sleeper paper"),
    NUM("irregularity.omega_r", irr_omega_r, RV_D_INV_LENGTH, 0, INF, POS,
        "0.0206", "rad/m", "german_low: cut-off Ω_r", "the composite-sleeper paper"),
    NUM("irregularity.omega_c", irr_omega_c, RV_D_INV_LENGTH, 0, INF, POS,
        "0.8246", "rad/m", "german_low: cut-off Ω_c", "the composite-sleeper paper"),
    NUM("irregularity.wavelength_min", irr_lambda_min, RV_D_LENGTH, 0, 1000,
        POS, "1 m", "m", "german_low: shortest wavelength synthesized", "—"),
    NUM("irregularity.wavelength_max", irr_lambda_max, RV_D_LENGTH, 0, 10000,
        POS, "50 m", "m", "german_low: longest wavelength synthesized", "—"),
    INT("irregularity.components", irr_components, 1, 100000, 0, "200",
        "german_low: cosines summed (equal wavenumber steps, random phases)",
        "—"),
    INT("irregularity.seed", irr_seed, 0, 2147483647, 0, "1",
        "german_low: seed of the phases (same seed, same profile)", "—"),

    NUM("solver.dt", dt, RV_D_TIME, 0, 0.01, POS, "1e-4 s", "s",
        "time step (fixed); a warning says when it is coarse for the speed, "
        "the elements or the contact frequency",
        "convergence test: halving changes the peak force < 0.5 %"),
    NUM("solver.newmark.beta", newmark_beta, RV_D_NONE, 0, 1, POS, "0.25",
        "—", "Newmark β (0.25 with γ = 0.5: average acceleration)",
        "energy-conserving, unconditionally stable"),
    NUM("solver.newmark.gamma", newmark_gamma, RV_D_NONE, 0.5, 1, 0, "0.5",
        "—", "Newmark γ", "—"),
    NUM("solver.approach", approach, RV_D_LENGTH, 0, 1e4, 0, "6 m", "m",
        "distance of the leading wheel before the first void (or observed "
        "sleeper) at the start", "10 characteristic lengths of the track"),
    NUM("solver.run_out", run_out, RV_D_LENGTH, 0, 1e4, 0, "6 m", "m",
        "distance the last wheel runs past the last void at the end", "—"),
    NUM("solver.end_margin", end_margin, RV_D_LENGTH, 0, 1e4, 0, "3 m", "m",
        "least distance kept between any wheel and a rail end",
        "> 3 characteristic lengths (≈ 0.8 m at 50 MN/m)"),
    NUM("solver.tolerance", tolerance, RV_D_LENGTH, 0, 1e-3, POS, "1e-12 m",
        "m", "convergence of the contact/gap iterations (element deformation)",
        "≈ 1e-8 of the static contact compression"),
    NUM("solver.damper_ramp", damper_ramp, RV_D_LENGTH, 0, 1e-3, POS,
        "0.01 mm", "m",
        "closure of a void over which its support dashpot engages (keeps the "
        "support force continuous at closure)",
        "≈ 1 % of the sleeper deflection; peak force changes < 0.1 % "
        "between 0.0025 and 0.04 mm"),
    INT("solver.max_iterations", max_iterations, 1, 10000, 0, "50",
        "iteration limit per step before it is reported as non-convergence",
        "—"),
    NUM("solver.gravity", gravity, RV_D_ACCELERATION, 0, 100, 0, "9.81", "m/s²",
        "gravitational acceleration", "—"),
};

static const char *const foreign[] = {"ground", "sweep", "rows", "regression", "base", "assessment"};

static const rv_schema schema = {keys, sizeof keys / sizeof keys[0], foreign,
                                 sizeof foreign / sizeof foreign[0]};

const rv_schema *t2_case_schema(void)
{
    return &schema;
}

double t2_case_hertz_G(const t2_case *c)
{
    if (!isnan(c->hertz_G))
        return c->hertz_G;
    return 4.57e-8 * pow(c->wheel_radius, -0.149);
}

static int cmp_void(const void *a, const void *b)
{
    const t2_void *x = a, *y = b;
    return (x->index > y->index) - (x->index < y->index);
}

/* Build the sorted list of voids from count/gap/first or the explicit list. */
static int resolve_voids(const rv_tree *t, t2_case *c, rv_err *e)
{
    size_t i;
    c->observed = c->unsup_first >= 0 ? c->unsup_first : c->sleepers / 2;
    if (c->observed >= c->sleepers)
        return rv_case_fail_at(t, "track.unsupported.first", e,
                               "sleeper %ld is outside the track (0 to %ld)",
                               c->observed, c->sleepers - 1);
    if (c->unsup_list.n > 0) {
        const t2_void *rows = c->unsup_list.rows;
        c->voids = malloc(c->unsup_list.n * sizeof *c->voids);
        if (!c->voids)
            return rv_fail(e, RV_EIO, "out of memory");
        for (i = 0; i < c->unsup_list.n; i++) {
            char path[96];
            snprintf(path, sizeof path, "track.unsupported.sleepers.%zu.index", i);
            if (rows[i].index >= c->sleepers)
                return rv_case_fail_at(t, path, e, "sleeper %ld is outside the "
                                       "track (0 to %ld)", rows[i].index,
                                       c->sleepers - 1);
            c->voids[i] = rows[i];
        }
        c->n_voids = c->unsup_list.n;
        qsort(c->voids, c->n_voids, sizeof *c->voids, cmp_void);
        for (i = 1; i < c->n_voids; i++)
            if (c->voids[i].index == c->voids[i - 1].index)
                return rv_case_fail_at(t, "track.unsupported.sleepers", e,
                                       "sleeper %ld is listed twice",
                                       c->voids[i].index);
        if (c->unsup_first < 0)
            c->observed = c->voids[0].index;
        return RV_OK;
    }
    if (c->unsup_count == 0)
        return RV_OK;
    if (c->observed + c->unsup_count > c->sleepers)
        return rv_case_fail_at(t, "track.unsupported.count", e,
                               "%ld unsupported sleepers from index %ld run past "
                               "the last sleeper (%ld)", c->unsup_count,
                               c->observed, c->sleepers - 1);
    c->voids = malloc((size_t)c->unsup_count * sizeof *c->voids);
    if (!c->voids)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < (size_t)c->unsup_count; i++) {
        c->voids[i].index = c->observed + (long)i;
        c->voids[i].gap = c->unsup_gap;
    }
    c->n_voids = (size_t)c->unsup_count;
    return RV_OK;
}

int t2_case_load(const rv_tree *t, t2_case *c, rv_err *e)
{
    int rc;
    double g2;
    memset(c, 0, sizeof *c);
    if ((rc = rv_case_read(&schema, t, c, e)) != RV_OK)
        return rc;
    if ((rc = resolve_voids(t, c, e)) != RV_OK)
        return rc;
    /* Unconditional stability of Newmark's method: 2β >= γ >= 1/2. */
    g2 = 0.5 * c->newmark_gamma;
    if (c->newmark_beta < g2 * (1.0 - 1e-12))
        return rv_case_fail_at(t, rv_case_written(t, "solver.newmark.beta",
                                                  "solver.newmark.gamma"), e,
                               "β = %g with γ = %g is only conditionally "
                               "stable; need β >= γ/2 = %g",
                               c->newmark_beta, c->newmark_gamma, g2);
    if (c->irr_type == T2_IRR_GERMAN_LOW && c->irr_lambda_min >= c->irr_lambda_max) {
        const char *at = rv_case_written(t, "irregularity.wavelength_min",
                                         "irregularity.wavelength_max");
        return rv_case_fail_at(t, at, e, at[sizeof "irregularity.wavelength_m" - 1] == 'i'
                                   ? "must be shorter than irregularity.wavelength_max"
                                   : "must be longer than irregularity.wavelength_min");
    }
    /* A moving_loads key with the ten_dof vehicle would be ignored without
       a word: most likely vehicle.model was forgotten. */
    if (c->vehicle_model == T2_VEHICLE_TEN_DOF &&
        (c->axles.n > 0 || !isnan(c->axle_load)))
        return rv_case_fail_at(t, c->axles.n > 0 ? "vehicle.axles"
                                                 : "vehicle.axle_load", e,
                               "applies to vehicle.model moving_loads only "
                               "(the ten_dof vehicle's wheels and loads follow "
                               "from its geometry and masses); set "
                               "vehicle.model: moving_loads or remove the key");
    if (c->vehicle_model == T2_VEHICLE_MOVING_LOADS && c->axles.n > 0) {
        size_t i;
        if (c->axles.v[0] != 0.0)
            return rv_case_fail_at(t, "vehicle.axles", e, "the first wheel is "
                                   "at 0 (positions are behind the first wheel)");
        for (i = 1; i < c->axles.n; i++)
            if (!(c->axles.v[i] > c->axles.v[i - 1]))
                return rv_case_fail_at(t, "vehicle.axles", e, "positions must "
                                       "increase (wheel %zu is not behind wheel "
                                       "%zu)", i + 1, i);
    }
    return RV_OK;
}

void t2_case_free(t2_case *c)
{
    if (!c)
        return;
    rv_case_free_values(&schema, c);
    free(c->voids);
    c->voids = NULL;
    c->n_voids = 0;
}
