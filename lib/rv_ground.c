#include "rv_ground.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define OFF(f) offsetof(rv_ground, f)
#define LOFF(f) offsetof(rv_layer, f)
#define INF HUGE_VAL
#define POS RV_KEY_MIN_EXCL

#define NUM(...) RV_KEY_NUM(rv_ground, __VA_ARGS__)

/*
 * Default layers.  Seed 003 takes its layer data from its Table 2 ("from
 * ref. 15"), which the text we have does not contain; these are typical
 * values for a ballasted line on soft soil, with the soil's shear-wave speed
 * 142 m/s (the benchmark soil of the ground-stage issues) and the seed's
 * damping ratio 0.05.
 */
static const char default_layers[] =
    "[{name: ballast, thickness: 0.35 m, E: 200 MPa, nu: 0.3, rho: 1800, damping: 0.05},"
    " {name: sub-ballast, thickness: 0.15 m, E: 150 MPa, nu: 0.3, rho: 1900, damping: 0.05},"
    " {name: subgrade, thickness: 1 m, E: from_support, nu: 0.35, rho: 1900, damping: 0.05},"
    " {name: soil, thickness: auto, E: 94.4 MPa, nu: 0.3, rho: 1800, damping: 0.05}]";

static const rv_key keys[] = {
    {"name", RV_KEY_STRING, OFF(name), {0, 0, 0}, 0, 0, 0, NULL, 0, "case",
     NULL, "case name, written into records and plot titles", "—", NULL},
    {"ground.layers", RV_KEY_ROWS, OFF(layers), {0, 0, 0}, 0, 0, 0, NULL,
     sizeof(rv_layer), default_layers, NULL,
     "soil layers, top down; the last one may have thickness auto (down to "
     "the model's bottom)", "typical ballasted line on soft soil (Zakeri et al. "
     "Table 2 is not in the text)", NULL},
    {"ground.layers.*.name", RV_KEY_STRING, LOFF(name), {0, 0, 0}, 0, 0, 0, NULL,
     0, "\"\"", NULL, "layer name (for messages)", "—", NULL},
    {"ground.layers.*.thickness", RV_KEY_NUMBER, LOFF(thickness), RV_D_LENGTH, 0,
     1e4, POS | RV_KEY_AUTO, NULL, 0, NULL, "m", "layer thickness", "—", NULL},
    {"ground.layers.*.E", RV_KEY_NUMBER, LOFF(E), RV_D_PRESSURE, 0, INF,
     POS | RV_KEY_AUTO, NULL, 0, NULL, "Pa",
     "Young's modulus, or from_support: the subgrade modulus from "
     "track.support.k (see ground.subgrade)", "Zakeri et al.", "from_support"},
    {"ground.layers.*.nu", RV_KEY_NUMBER, LOFF(nu), RV_D_NONE, 0, 0.49, 0, NULL, 0,
     NULL, "—", "Poisson's ratio (< 0.5)", "—", NULL},
    {"ground.layers.*.rho", RV_KEY_NUMBER, LOFF(rho), RV_D_DENSITY, 0, INF, POS,
     NULL, 0, NULL, "kg/m³", "density", "—", NULL},
    {"ground.layers.*.damping", RV_KEY_NUMBER, LOFF(damping), RV_D_NONE, 0, 0.5, 0,
     NULL, 0, "0.05", "—", "damping ratio (Rayleigh, fitted at ground.damping.f1/f2)",
     "Zakeri et al. (0.05)", NULL},
    {"ground.receivers", RV_KEY_NUMBER_LIST, OFF(receivers), RV_D_LENGTH, 0, 1e4,
     POS, NULL, 0, "[3 m, 6 m, 10 m, 15 m, 20 m]", "m",
     "surface distances from the track centreline (increasing)",
     "Zakeri et al. (3, 6, 10 m) and beyond", NULL},
    NUM("ground.duration", duration, RV_D_TIME, 0, 1e3, POS | RV_KEY_AUTO, "auto",
        "s", "analysis length (auto: the load record plus the shear-wave travel "
        "to the farthest receiver and 0.2 s)", "—"),
    NUM("ground.dt", dt, RV_D_TIME, 0, 1, POS | RV_KEY_AUTO, "auto", "s",
        "time step (auto: ground.cfl of the explicit stability limit)", "—"),
    NUM("ground.width", width, RV_D_LENGTH, 0, 1e4, POS | RV_KEY_AUTO, "auto", "m",
        "model width from the centreline (auto: the farthest receiver + 30 m)",
        "Lamb's problem at the defaults (3, 6, 10 m, 0.3 s): + 15 m let the "
        "Rayleigh wave's reflection from the side back, 3.3 % L2 at 10 m; + 30 m "
        "0.76 % at worst"),
    NUM("ground.depth", depth, RV_D_LENGTH, 0, 1e4, POS | RV_KEY_AUTO, "auto", "m",
        "model depth (auto: the farthest receiver + 15 m)", "Lamb's problem at the "
        "defaults: 25 m and 40 m deep agree within 0.03 % L2"),
    {"ground.mesh.order", RV_KEY_INT, OFF(order), {0, 0, 0}, 1, 8, 0, NULL, 0, "4",
     NULL, "element order: GLL points per element edge minus 1 (1 bilinear, "
     "4 spectral)", "measured at equal accuracy (docs/ground2d.md)", NULL},
    NUM("ground.mesh.size", mesh_size, RV_D_LENGTH, 0, 100, POS | RV_KEY_AUTO,
        "auto", "m", "element size (auto: from the shortest shear wavelength "
        "and ground.mesh.points_per_wavelength)", "—"),
    NUM("ground.mesh.points_per_wavelength", points_per_wavelength, RV_D_NONE, 2,
        100, 0, "6", "—", "grid points per shortest shear wavelength "
        "(element size × points = order × wavelength); a warning names meshes "
        "below it", "Lamb test: 1 % L2 error at 6 with order 4"),
    NUM("ground.mesh.max_frequency", max_frequency, RV_D_FREQUENCY, 0, 1e4,
        POS | RV_KEY_AUTO, "auto", "Hz", "highest frequency to resolve (auto: "
        "the frequency below which the spectrum of the load's rate of change "
        "has ground.mesh.energy_share of its energy, at most "
        "ground.mesh.frequency_cap)", "—"),
    NUM("ground.mesh.energy_share", energy_share, RV_D_NONE, 0.5, 1, RV_KEY_MAX_EXCL,
        "0.995", "—", "share of the load rate's spectral energy the mesh and "
        "time step resolve", "the sweep of Zakeri et al.: 0.99 missed the sleeper-passing "
        "peak (46 Hz at 100 km/h) by 1.1 % of PPV; 0.995 is within 0.05 % of "
        "50 Hz"),
    NUM("ground.mesh.frequency_cap", frequency_cap, RV_D_FREQUENCY, 1, 1e4, 0,
        "80 Hz", "Hz", "upper bound of the automatic max_frequency (cost grows "
        "as its cube); a warning gives the share of the load rate's energy a "
        "binding cap cuts", "the 1–80 Hz of ground-borne vibration assessment "
        "(ISO 14837-1); the reference case at 100 km/h needs 34.9 Hz (no cost); "
        "at 200 km/h 50 Hz cut 5.7 % of the rate's energy, 80 Hz resolves "
        "69.6 Hz with 1.9 times the DOFs and 1.4 times the steps (3.2 times "
        "the time, 1.8 times the memory)"),
    {"ground.load.rails", RV_KEY_INT, OFF(rails), {0, 0, 0}, 1, 4, 0, NULL, 0,
     "2", NULL, "rails in the section: the line load is force × rails / "
     "spacing", "one rail per track2d run, two rails a track", NULL},
    {"ground.load.footprint", RV_KEY_ENUM, OFF(footprint), {0, 0, 0}, 0, 0, 0,
     "point|sleeper", 0, "point", NULL,
     "point: the line load at the centreline; sleeper: spread uniformly over "
     "the sleeper's length", "Zakeri et al. (load at the centreline)", NULL},
    {"ground.load.shape", RV_KEY_ENUM, OFF(load_shape), {0, 0, 0}, 0, 0, 0,
     "history|peak_scaled", 0, "history", NULL,
     "ground2d: history: the record's whole support force F(t) − F(0); "
     "peak_scaled: the method of Zakeri et al. (their peak support force "
     "on the ground): a haversine pulse F_peak·sin²(πt/τ) of "
     "ground.load.pulse_duration, scaled to the record's peak force, so PPV "
     "is proportional to it", "history: the whole passage; peak_scaled: "
     "the paper's loading, whose pulse its text does not give", NULL},
    NUM("ground.load.pulse_duration", pulse_duration, RV_D_TIME, 1e-3, 10, POS, "0.1 s",
        "s", "ground2d, ground.load.shape peak_scaled: the haversine pulse's "
        "length τ (half its height lasts τ/2)", "one wheel's support-force "
        "pulse on the reference track at 100 km/h lasts about 50 ms above "
        "half its height (track2d)"),
    NUM("ground.sleeper.length", sleeper_length, RV_D_LENGTH, 0, 10, POS, "2.6 m",
        "m", "sleeper length (its half is the base under one rail seat)",
        "the composite-sleeper paper, Table 3, type III"),
    NUM("ground.sleeper.width", sleeper_width, RV_D_LENGTH, 0, 2, POS, "0.3 m", "m",
        "sleeper base width", "the composite-sleeper paper, Table 3, type III"),
    NUM("ground.subgrade.fox_factor", fox_factor, RV_D_NONE, 0, 1, POS, "1", "—",
        "Fox's depth factor IF of the settlement formula (1: foundation at the "
        "surface)", "Bowles, Foundation Analysis and Design"),
    NUM("ground.subgrade.compressible_depth", compressible_depth, RV_D_LENGTH, 0,
        1e4, POS | RV_KEY_AUTO, "auto", "m", "depth H below the subgrade's top "
        "in Steinbrenner's factor (auto: to the model's bottom)", "—"),
    NUM("ground.damping.f1", f1, RV_D_FREQUENCY, 0, 1e4, POS, "5 Hz", "Hz",
        "lower frequency of the Rayleigh damping fit", "band of a passage's "
        "support force"),
    NUM("ground.damping.f2", f2, RV_D_FREQUENCY, 0, 1e4, POS, "50 Hz", "Hz",
        "upper frequency of the Rayleigh damping fit", "—"),
    {"ground.boundary", RV_KEY_ENUM, OFF(boundary), {0, 0, 0}, 0, 0, 0,
     "lysmer|viscous_spring", 0, "lysmer", NULL,
     "lysmer: dashpots ρc_p (normal) and ρc_s (tangential); viscous_spring: "
     "the same with springs that hold a sustained load", "Lysmer & Kuhlemeyer "
     "1969; Liu et al. 2006", NULL},
    NUM("ground.cfl", cfl, RV_D_NONE, 0, 1, POS, "0.8", "—",
        "explicit scheme: fraction of the stability limit used as the time step",
        "—"),
    {"ground.scheme", RV_KEY_ENUM, OFF(scheme), {0, 0, 0}, 0, 0, 0,
     "implicit|explicit", 0, "implicit", NULL,
     "implicit: Newmark average acceleration, one factorization, dt from "
     "ground.steps_per_period; explicit: central differences, dt from the "
     "stability limit (thin layers make it small)", "measured (docs/performance.md)", NULL},
    {"ground.linear_solver", RV_KEY_ENUM, OFF(linear_solver), {0, 0, 0}, 0, 0, 0,
     "umfpack|cholmod", 0, "cholmod", NULL,
     "implicit scheme: the direct solver of the Newmark matrix (UMFPACK LU or "
     "CHOLMOD Cholesky; the same results to round-off)", "docs/performance.md: "
     "measured", NULL},
    NUM("ground.steps_per_period", steps_per_period, RV_D_NONE, 4, 1e4, 0, "80",
        "—", "implicit scheme: time steps per period of ground.mesh.max_frequency",
        "Newmark's period error: Lamb's problem at the defaults 0.76 % L2 at "
        "worst with 80, 1.06 % with 40; the reference layers under a 30 Hz "
        "Ricker 0.8 % with 80, 1.3–4.5 % with 40 (against SPECFEM2D)"),
    {"ground.model", RV_KEY_ENUM, OFF(model), {0, 0, 0}, 0, 0, 0,
     "plane_strain|layered_3d|none", 0, "plane_strain", NULL,
     "the ground stage a sweep runs: plane_strain (ground2d, the method of "
     "Zakeri et al.), layered_3d (ground3d, the layered half-space under "
     "the whole passage) or none (no ground stage; the runs are the track "
     "stage's, e.g. the detector study's signals)", "the method of Zakeri et al.", NULL},
    NUM("ground.receiver_y", receiver_y, RV_D_LENGTH, -1e5, 1e5, RV_KEY_AUTO, "auto",
        "m", "ground3d: along-track position of the receivers (auto: the observed "
        "sleeper's, the one next to the voids)", "—"),
    NUM("ground.load.gauge", gauge, RV_D_LENGTH, 0, 5, POS, "1.5 m", "m",
        "ground3d: distance across the track between the two rail seats of a "
        "sleeper", "standard gauge 1435 mm plus a rail head (rail centres)"),
    NUM("ground.spectrum.max_frequency", spec_max_frequency, RV_D_FREQUENCY, 0, 1e4,
        POS | RV_KEY_AUTO, "auto", "Hz", "ground3d: highest frequency computed (auto: "
        "1.25 times where the spectrum of the loads' rate of change holds "
        "ground.spectrum.energy_share of its energy, at most "
        "ground.spectrum.frequency_cap; the top fifth is a roll-off)",
        "reference track, no void, 100 km/h: PPV at 3 m within 1.2 % of 160 Hz's"),
    NUM("ground.spectrum.frequency_cap", spec_frequency_cap, RV_D_FREQUENCY, 1, 1e4, 0,
        "80 Hz", "Hz", "ground3d: upper bound of the automatic max_frequency",
        "the 1–80 Hz of ground-borne vibration assessment (ISO 14837-1)"),
    NUM("ground.spectrum.energy_share", spec_energy_share, RV_D_NONE, 0.5, 1,
        RV_KEY_MAX_EXCL, "0.999", "—", "ground3d: share of the load rate's spectral "
        "energy below the automatic max_frequency", "as ground.mesh.energy_share, "
        "tighter: the 3D cost grows only with f_max²"),
    NUM("ground.spectrum.dt", spec_dt, RV_D_TIME, 0, 1, POS | RV_KEY_AUTO, "auto", "s",
        "ground3d: time step of the velocity histories (auto: 1/(3·max_frequency), a "
        "power-of-two fraction of the record's)", "—"),
    NUM("ground.spectrum.decay", spec_decay, RV_D_NONE, 0, 10, 0, "2", "—",
        "ground3d: complex-frequency decay σ over the window (ω − iσ/T): poles leave "
        "the wavenumber axis, the wrap-around of the periodic transform is damped by "
        "e^−σ", "Lamb test: L2 error least at 1.5–3"),
    NUM("ground.spectrum.wavenumber_factor", spec_k_factor, RV_D_NONE, 2, 100, 0, "10",
        "—", "ground3d: wavenumbers integrated up to this multiple of the slowest "
        "layer's shear wavenumber (beyond it the subtracted static kernel and "
        "asymptote leave nothing that counts)",
        "Lamb test: 1e-4 at 10"),
    NUM("ground.spectrum.points_per_wavelength", spec_ppw, RV_D_NONE, 4, 100, 0, "12",
        "—", "ground3d: Green's function table points per shortest shear wavelength "
        "(interpolated to every source–receiver distance)", "Lamb test: 5e-4 at 12, "
        "9e-3 at 8"),
    NUM("ground.spectrum.extinction", spec_extinction, RV_D_NONE, 0, 100, 0, "13.8",
        "—", "ground3d: sources farther than where damping has taken e^−extinction of "
        "the slowest-decaying wave are left out at that frequency (0: none)",
        "13.8: 1e-6 of the amplitude"),
    NUM("ground.passage.extension", extension, RV_D_LENGTH, 0, 1e4, RV_KEY_AUTO, "auto",
        "m", "ground3d: the passage is extended beyond the modelled track to this "
        "distance on either side of the receivers, fading out over its outer half "
        "(auto: four times the farthest receiver, at least 80 m)", "reference case: "
        "PPV at 3–20 m changes < 0.1 % from 80 to 160 m, 3–5 % from 40 to 80 m"),
    NUM("ground.surface.spacing", surface_spacing, RV_D_LENGTH, 0, 100, POS, "1 m", "m",
        "ground3d: spacing of the --surface points across the track", "—"),
    NUM("ground.surface.extent", surface_extent, RV_D_LENGTH, 0, 1e4, POS | RV_KEY_AUTO,
        "auto", "m", "ground3d: --surface points from the centreline to this distance "
        "(auto: twice the farthest receiver)", "—"),
    NUM("track.support.k", support_k, RV_D_STIFFNESS, 0, INF, POS, "50 MN/m", "N/m",
        "sleeper support stiffness per rail seat (subgrade modulus; a load "
        "record's support_k_N_m takes precedence)", "Zakeri et al."),
};

/* Only track.support.k of the track2d sections is read here; track2d checks
   the rest. */
static const char *const foreign[] = {"track", "vehicle", "contact", "irregularity",
                                      "solver", "signals", "power", "trackfreq", "sweep", "rows",
                                      "regression", "base", "assessment"};

static const rv_schema schema = {keys, sizeof keys / sizeof keys[0], foreign,
                                 sizeof foreign / sizeof foreign[0]};

const rv_schema *rv_ground_schema(void)
{
    return &schema;
}

long rv_ground_subgrade_layer(const rv_ground *c)
{
    const rv_layer *l = c->layers.rows;
    size_t i;
    for (i = 0; i < c->layers.n; i++)
        if (isnan(l[i].E))
            return (long)i;
    return -1;
}

/* Steinbrenner's I1, I2 at the corner of a rectangle M = L'/B', N = H/B'. */
static void steinbrenner(double M, double N, double *I1, double *I2)
{
    double a = sqrt(M * M + 1.0), b = sqrt(M * M + N * N), c = sqrt(M * M + N * N + 1.0);
    *I1 = (M * log((1.0 + a) * b / (M * (1.0 + c))) +
           log((M + a) * sqrt(1.0 + N * N) / (M + c))) / M_PI;
    *I2 = N / (2.0 * M_PI) * atan(M / (N * c));
}

double rv_ground_subgrade_modulus(double k, double nu, double L, double B, double H,
                           double fox, double *Is_out)
{
    double Bp = 0.5 * B, Lp = 0.5 * L, I1, I2, Is, area = L * B;
    steinbrenner(Lp / Bp, H / Bp, &I1, &I2);
    Is = I1 + (1.0 - 2.0 * nu) / (1.0 - nu) * I2;
    if (Is_out)
        *Is_out = Is;
    return k * Bp * (1.0 - nu * nu) * 4.0 * Is * fox / area;
}

double rv_layer_cs(const rv_layer *l)
{
    return sqrt(l->E / (2.0 * (1.0 + l->nu)) / l->rho);
}

double rv_layer_cp(const rv_layer *l)
{
    return rv_layer_cs(l) * sqrt(2.0 * (1.0 - l->nu) / (1.0 - 2.0 * l->nu));
}

int rv_ground_resolve_layers(const rv_ground *c, const rv_tree *t, double k, double depth,
                             rv_layer *out, double *subgrade_E, double *subgrade_Is,
                             rv_err *e)
{
    size_t i;
    double top = 0.0;
    long sub = rv_ground_subgrade_layer(c);
    memcpy(out, c->layers.rows, c->layers.n * sizeof *out);
    if (subgrade_E)
        *subgrade_E = NAN;
    for (i = 0; i < c->layers.n; i++) {
        if ((long)i == sub) {
            double H = isnan(c->compressible_depth) ? depth - top : c->compressible_depth;
            if (!(H > 0.0))
                return rv_case_fail_at(t, "ground.depth", e, "the subgrade layer starts "
                                       "below the model's bottom");
            out[i].E = rv_ground_subgrade_modulus(k, out[i].nu, 0.5 * c->sleeper_length,
                                                  c->sleeper_width, H, c->fox_factor,
                                                  subgrade_Is);
            if (subgrade_E)
                *subgrade_E = out[i].E;
        }
        if (!isnan(out[i].thickness))
            top += out[i].thickness;
    }
    return RV_OK;
}

/* Place of a row field for messages. */
static int layer_fail(const rv_tree *t, size_t i, const char *field,
                      rv_err *e, const char *msg)
{
    char path[96];
    snprintf(path, sizeof path, "ground.layers.%zu.%s", i, field);
    return rv_case_fail_at(t, path, e, "%s", msg);
}

static int check_layers(const rv_tree *t, rv_ground *c, rv_err *e)
{
    const rv_layer *l = c->layers.rows;
    size_t i, n_from = 0;
    if (c->layers.n == 0)
        return rv_case_fail_at(t, "ground.layers", e, "at least one layer is "
                               "needed");
    for (i = 0; i < c->layers.n; i++) {
        if (isnan(l[i].thickness) && i + 1 != c->layers.n)
            return layer_fail(t, i, "thickness", e, "only the last layer may "
                              "be auto (reaching the model's bottom)");
        if (isnan(l[i].E))
            n_from++;
    }
    if (n_from > 1)
        return rv_case_fail_at(t, "ground.layers", e, "only one layer can take "
                               "its modulus from_support");
    for (i = 1; i < c->receivers.n; i++)
        if (!(c->receivers.v[i] > c->receivers.v[i - 1]))
            return rv_case_fail_at(t, "ground.receivers", e, "distances must "
                                   "increase");
    if (!(c->f2 > c->f1)) {
        const char *at = rv_case_written(t, "ground.damping.f2", "ground.damping.f1");
        return rv_case_fail_at(t, at, e, at[sizeof "ground.damping.f" - 1] == '2'
                                   ? "must be above ground.damping.f1"
                                   : "must be below ground.damping.f2");
    }
    return RV_OK;
}

int rv_ground_load(const rv_tree *t, rv_ground *c, rv_err *e)
{
    int rc;
    memset(c, 0, sizeof *c);
    if ((rc = rv_case_read(&schema, t, c, e)) != RV_OK)
        return rc;
    return check_layers(t, c, e);
}

void rv_ground_free(rv_ground *c)
{
    if (c)
        rv_case_free_values(&schema, c);
}
