#include "tf_case.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "t2_model.h"

#define OFF(f) offsetof(tf_case, f)
#define INF HUGE_VAL
#define POS RV_KEY_MIN_EXCL
#define NUM(...) RV_KEY_NUM(tf_case, __VA_ARGS__)
#define INT(...) RV_KEY_INTEGER(tf_case, __VA_ARGS__)
#define ENUM(...) RV_KEY_CHOICE(tf_case, __VA_ARGS__)

static const rv_key keys[] = {
    NUM("trackfreq.frequency.min", f_min, RV_D_FREQUENCY, 0, 1e5, POS, "20 Hz", "Hz",
        "lowest frequency of the receptance", "Nielsen, \"Acoustic optimization of railway "
        "sleepers\" (its figures start at 20 Hz)"),
    NUM("trackfreq.frequency.max", f_max, RV_D_FREQUENCY, 0, 1e5, POS, "2000 Hz", "Hz",
        "highest frequency of the receptance", "the 2 kHz band, above the sleepers' range"),
    INT("trackfreq.frequency.count", f_count, 2, 100000, 0, "400",
        "frequencies, log-spaced from min to max", "chosen: enough lines to resolve the track's resonances (loss factors >= 0.01) from 20 Hz to 2 kHz"),
    ENUM("trackfreq.vibration", vibration, "symmetric|antisymmetric", "symmetric",
         "symmetric (both rails in phase: the sleeper's rotation held at the track centre) "
         "or antisymmetric (in antiphase: its deflection held there)",
         "Nielsen (each treated on its own)"),
    ENUM("trackfreq.position", position, "sleeper|mid_span", "sleeper",
         "where the wheel stands and the receptance is taken: above a sleeper or mid-span",
         "Nielsen (the wheelset above the investigated sleeper)"),
    INT("trackfreq.rail.elements", rail_elements, 2, 256, 0, "16",
        "Rayleigh–Timoshenko rail elements in the bay (even: the sleeper under the middle "
        "node)", "convergence test: 16 elements a 0.6 m bay keep the receptance within 0.25 % "
        "of the infinite beam's to 2 kHz (8: 1 %)"),
    NUM("trackfreq.rail.loss_factor", rail_eta, RV_D_NONE, 0, 1, 0, "0.02", "—",
        "rail loss factor (complex modulus E(1 + iη))",
        "steel rail in track: 0.01–0.02 (Thompson, Railway Noise and Vibration)"),
    NUM("trackfreq.pad.loss_factor", pad_eta, RV_D_NONE, 0, 2, 0, "0.25", "—",
        "rail pad loss factor on track.fastener.k",
        "rubber pads: 0.2–0.3 (Thompson, Railway Noise and Vibration)"),
    NUM("trackfreq.bed.loss_factor", bed_eta, RV_D_NONE, 0, 5, 0, "1.0", "—",
        "ballast bed loss factor on track.support.k", "ballast: about 1 (Thompson; Nielsen's "
        "hysteretic ballast)"),
    ENUM("trackfreq.pad.damping", pad_damping, "hysteretic|viscous", "hysteretic",
         "hysteretic: k(1 + iη) with trackfreq.pad.loss_factor; viscous: k + iωc with the "
         "dashpot track.fastener.c", "Nielsen (a spring with viscous or hysteretic damping); "
         "hysteretic by default: a rubber pad's loss factor varies little with frequency"),
    ENUM("trackfreq.bed.damping", bed_damping, "hysteretic|viscous", "hysteretic",
         "hysteretic: the bed modulus times (1 + iη) with trackfreq.bed.loss_factor; viscous: "
         "plus iωc with the dashpot track.support.c spread like the stiffness",
         "Nielsen (viscous or hysteretic ballast); hysteretic by default, as his sound power "
         "runs"),
    NUM("trackfreq.bed.centre_length", bed_centre_length, RV_D_LENGTH, 0, 10, 0, "0 m", "m",
        "mono-bloc: the length of the sleeper's centre section whose bed is weaker "
        "(bed.centre_factor); 0: a uniform bed", "Nielsen (the centre section \"normally is "
        "supported by reduced stiffness due to ballast tamping\"); uniform by default, as "
        "he gives no values"),
    NUM("trackfreq.bed.centre_factor", bed_centre_factor, RV_D_NONE, 0, 1, 0, "1", "—",
        "mono-bloc: the bed modulus under the centre section relative to the rest; the "
        "support per rail seat (track.support.k) is kept, redistributed", "—"),
    NUM("trackfreq.bed.rise", bed_rise, RV_D_NONE, 0, 100, POS, "1", "—",
        "the bed modulus's factor at bed.rise_to and above, rising linearly from 1 at "
        "bed.rise_from (1: constant)",
        "Nielsen: constant for the receptance, ×10 over 0.1–1 kHz (measured) for the sound power"),
    NUM("trackfreq.bed.rise_from", bed_rise_from, RV_D_FREQUENCY, 0, 1e5, 0, "100 Hz", "Hz",
        "where the bed modulus starts to rise", "Nielsen (0.1 kHz)"),
    NUM("trackfreq.bed.rise_to", bed_rise_to, RV_D_FREQUENCY, 0, 1e5, POS, "1000 Hz", "Hz",
        "where it stops rising", "Nielsen (1 kHz)"),
    ENUM("trackfreq.roughness.spectrum", roughness, "iso3095|table", "iso3095",
         "the combined wheel and rail roughness: iso3095 (the rail roughness limit of "
         "ISO 3095:2013, 0.4 m to 3.15 mm) or table (trackfreq.roughness.table)",
         "ISO 3095:2013 (Nielsen uses the Silent Track reference roughness, whose values "
         "railvib has not found published)"),
    {"trackfreq.roughness.table", RV_KEY_ROWS, OFF(rough_rows), {0, 0, 0}, 0, 0, 0, NULL,
     sizeof(tf_rough_row), "[]", NULL,
     "table: the roughness level per one-third-octave wavelength band [{wavelength: λ, "
     "level: L}, ...], L in dB re 1 µm, 2 to 64 bands", "—", NULL},
    RV_KEY_NUM(tf_rough_row, "trackfreq.roughness.table.*.wavelength", wavelength, RV_D_LENGTH,
               0, 10, RV_KEY_REQUIRED | POS, NULL, "m", "the band's centre wavelength", "—"),
    RV_KEY_NUM(tf_rough_row, "trackfreq.roughness.table.*.level", level, RV_D_NONE, -100, 100,
               RV_KEY_REQUIRED, NULL, "dB re 1 µm", "the band's roughness level", "—"),
    ENUM("trackfreq.contact_filter", contact_filter, "hertz|none", "hertz",
         "hertz: the roughness averaged over the Hertz contact patch (a circle of the "
         "patch's radius at the static wheel load) — |H|² = (2·J1(ka)/(ka))²; none",
         "the averaging filter of a patch over roughness correlated across it"),
    NUM("trackfreq.rail_head_radius", rail_head_radius, RV_D_LENGTH, 0, 10, POS, "0.3 m", "m",
        "the rail head's transverse radius, for the contact patch", "UIC60 (300 mm)"),
    NUM("trackfreq.air.density", air_density, RV_D_DENSITY, 0, 100, POS, "1.2 kg/m^3", "kg/m³",
        "density of air", "air at 20 °C"),
    NUM("trackfreq.air.sound_speed", sound_speed, RV_D_SPEED, 0, 10000, POS, "340 m/s", "m/s",
        "speed of sound in air", "air at 15 °C"),
    INT("trackfreq.lines_per_band", lines_per_band, 1, 100, 0, "5",
        "frequencies each one-third-octave band's sound power averages over",
        "chosen: the resonances' widths (loss factors ≥ 0.01 at the sleeper's modes) span "
        "several lines"),
    ENUM("trackfreq.sleeper.design", design, "monobloc|bibloc", "monobloc",
         "monobloc: the sleeper of track.sleeper.*; bibloc: two concrete blocks of "
         "trackfreq.bibloc.* at the ends of track.sleeper.length (the rail seats at "
         "track.sleeper.rail_seat on them), joined by a steel bar that radiates nothing "
         "and rests on no ballast", "Nielsen (mono-bloc and bi-bloc)"),
    NUM("trackfreq.bibloc.block_length", block_length, RV_D_LENGTH, 0, 5, POS, "0.95 m", "m",
        "bibloc: length of each block", "Nielsen, Figure 12 (250 × 200 × 950 mm blocks)"),
    NUM("trackfreq.bibloc.block_width", block_width, RV_D_LENGTH, 0, 2, POS, "0.25 m", "m",
        "bibloc: width of a block", "Nielsen, Figure 12"),
    NUM("trackfreq.bibloc.block_height", block_height, RV_D_LENGTH, 0, 2, POS, "0.2 m", "m",
        "bibloc: height of a block", "Nielsen, Figure 12"),
    NUM("trackfreq.bibloc.bar_width", bar_width, RV_D_LENGTH, 0, 1, POS, "60 mm", "m",
        "bibloc: width of the connecting flat bar", "Nielsen, Figure 12 (60 × 12 mm)"),
    NUM("trackfreq.bibloc.bar_thickness", bar_thickness, RV_D_LENGTH, 0, 1, POS, "12 mm", "m",
        "bibloc: thickness of the bar (its bending is about its width)", "Nielsen, Figure 12"),
    NUM("trackfreq.bibloc.bar_E", bar_E, RV_D_PRESSURE, 0, INF, POS, "2.1e11 Pa", "Pa",
        "bibloc: Young's modulus of the bar", "steel"),
    NUM("trackfreq.bibloc.bar_density", bar_density, RV_D_DENSITY, 0, INF, POS,
        "7850 kg/m^3", "kg/m³", "bibloc: density of the bar", "steel"),
    ENUM("trackfreq.wheel.model", wheel_model, "rigid|modal", "rigid",
         "the wheel's receptance at the contact: rigid (half vehicle.wheelset.mass) or "
         "modal (that mass plus the flexible modes of trackfreq.wheel.modes)",
         "Nielsen (the wheelset as a rigid mass in the sleepers' range)"),
    {"trackfreq.wheel.modes", RV_KEY_ROWS, OFF(wheel_modes), {0, 0, 0}, 0, 0, 0, NULL,
     sizeof(tf_wheel_mode), "[]", NULL,
     "modal: the wheel's flexible modes at the contact [{frequency: f, modal_mass: m, "
     "damping: ζ}, ...], m the mass for which the mode's shape is 1 at the contact, ζ the "
     "ratio of critical damping; at most 64", "—", NULL},
    RV_KEY_NUM(tf_wheel_mode, "trackfreq.wheel.modes.*.frequency", frequency, RV_D_FREQUENCY,
               0, 1e6, RV_KEY_REQUIRED | POS, NULL, "Hz", "the mode's natural frequency", "—"),
    RV_KEY_NUM(tf_wheel_mode, "trackfreq.wheel.modes.*.modal_mass", modal_mass, RV_D_MASS, 0,
               INF, RV_KEY_REQUIRED | POS, NULL, "kg", "its modal mass at the contact", "—"),
    RV_KEY_NUM(tf_wheel_mode, "trackfreq.wheel.modes.*.damping", damping, RV_D_NONE, 0, 1, 0,
               "0.001", "—", "its damping ratio",
               "a wheel's modes are lightly damped: 1e-4 to 1e-3 (Thompson, Railway Noise and "
               "Vibration)"),
};

/* Every other section is another stage's; its schema checks it. */
static const char *const foreign[] = {"name", "track", "vehicle", "contact", "irregularity",
                                      "solver", "signals", "power", "ground", "sweep", "rows",
                                      "regression", "base", "assessment"};

static const rv_schema schema = {keys, sizeof keys / sizeof keys[0], foreign,
                                 sizeof foreign / sizeof foreign[0]};

const rv_schema *tf_case_schema(void)
{
    return &schema;
}

int tf_case_reads(const char *path)
{
    /* Those ending in '.' are sections read whole; tf_case_track,
       tf_run's wheel (t2_case_wheel_load, t2_case_hertz_G) and the
       radiating base read these of track2d's case. */
    static const char *const read[] = {
        "name", "trackfreq.", "track.spacing", "track.rail.model", "track.rail.E",
        "track.rail.I", "track.rail.mass", "track.rail.kGA", "track.rail.rotary_inertia",
        "track.fastener.k",
        "track.fastener.c", "track.sleeper.", "track.support.k", "track.support.c",
        "vehicle.speed", "vehicle.model", "vehicle.axle_load", "vehicle.body.mass",
        "vehicle.bogie.mass", "vehicle.wheelset.mass", "vehicle.wheel_radius", "contact.hertz.",
        "contact.linear.k", "solver.gravity"};
    size_t i;
    if (strcmp(path, "track.sleeper.mass") == 0)
        return 0;   /* a rigid sleeper's: trackfreq's is a beam */
    for (i = 0; i < sizeof read / sizeof read[0]; i++) {
        const size_t n = strlen(read[i]);
        if (read[i][n - 1] == '.' ? strncmp(path, read[i], n) == 0 : strcmp(path, read[i]) == 0)
            return 1;
    }
    return 0;
}

int tf_case_load(const rv_tree *t, tf_case *c, rv_err *e)
{
    int rc;
    memset(c, 0, sizeof *c);
    if ((rc = rv_case_read(&schema, t, c, e)))
        return rc;
    if (!(c->f_max > c->f_min)) {
        const char *at = rv_case_written(t, "trackfreq.frequency.max", "trackfreq.frequency.min");
        return rv_case_fail_at(t, at, e, "the frequencies run from %g Hz to %g Hz: the maximum "
                               "must be above the minimum", c->f_min, c->f_max);
    }
    if (c->rail_elements % 2)
        return rv_case_fail_at(t, "trackfreq.rail.elements", e, "%ld is odd: the sleeper sits "
                               "under the bay's middle node, so the count must be even",
                               c->rail_elements);
    if (c->roughness == TF_ROUGH_TABLE && c->rough_rows.n < 2)
        return rv_case_fail_at(t, "trackfreq.roughness.table", e, "roughness.spectrum table "
                               "needs at least 2 bands of {wavelength, level}");
    if (!(c->bed_rise_to > c->bed_rise_from) && c->bed_rise != 1.0)
        return rv_case_fail_at(t, rv_case_written(t, "trackfreq.bed.rise_to",
                                                  "trackfreq.bed.rise_from"), e,
                               "the bed's rise must end (%g Hz) above where it starts (%g Hz)",
                               c->bed_rise_to, c->bed_rise_from);
    if (c->wheel_model == TF_WHEEL_MODAL && c->wheel_modes.n == 0)
        return rv_case_fail_at(t, "trackfreq.wheel.model", e, "wheel.model modal needs its "
                               "modes: trackfreq.wheel.modes [{frequency, modal_mass, "
                               "damping}, ...]");
    if (c->wheel_modes.n > 64)
        return rv_case_fail_at(t, "trackfreq.wheel.modes", e, "%zu modes: at most 64",
                               c->wheel_modes.n);
    return RV_OK;
}

void tf_case_free(tf_case *c)
{
    if (!c)
        return;
    rv_case_free_values(&schema, c);
}

/*
 * The bi-bloc half sleeper: the bar from the track centre to the block's
 * inner end (two elements, no ballast under it: it rests on nothing), then
 * the block to the sleeper's end, split at the rail seat, with the support
 * per rail seat spread over the block.  The block is the sleeper's concrete
 * (track.sleeper.density, E, ν, loss factor); the bar a flat steel bar
 * bending about its width.
 */
static int bibloc_track(const rv_tree *tree, const t2_case *t2, const tf_case *tf,
                        tf_track_params *p, rv_err *e)
{
    const double half = 0.5 * t2->sleeper_length, xb = half - tf->block_length;
    const double Ec = t2->sleeper_E, Gc = Ec / (2.0 * (1.0 + t2->sleeper_poisson));
    const double Ab = tf->block_width * tf->block_height;
    const double Ib = tf->block_width * pow(tf->block_height, 3) / 12.0;
    const double As = tf->bar_width * tf->bar_thickness;
    const double Is = tf->bar_width * pow(tf->bar_thickness, 3) / 12.0;
    const double Gs = tf->bar_E / 2.6;   /* steel: ν = 0.3 */
    const size_t ne = p->sleeper_elements, nbar = 2, nblock = ne - nbar;
    size_t j, e1;
    double x[TF_SLEEPER_ELEMS_MAX + 1];
    if (!(xb > 0.0))
        return rv_case_fail_at(tree, "trackfreq.bibloc.block_length", e, "two blocks of %g m "
                               "do not leave room for a bar in a %g m sleeper (track.sleeper."
                               "length)", tf->block_length, t2->sleeper_length);
    if (t2->sleeper_seat <= xb)
        return rv_case_fail_at(tree, "track.sleeper.rail_seat", e, "the rail seat (%g m from "
                               "the centre) must be on the block, which starts %g m out",
                               t2->sleeper_seat, xb);
    if (t2->sleeper_material != T2_MATERIAL_ELASTIC)
        return rv_case_fail_at(tree, "track.sleeper.material", e, "a bi-bloc sleeper's blocks "
                               "are concrete: set track.sleeper.material: elastic");
    if (ne < 4)
        return rv_case_fail_at(tree, "track.sleeper.elements", e, "a bi-bloc half sleeper "
                               "needs at least 4 elements (2 for the bar, 2 for the block)");
    e1 = (size_t)floor((double)nblock * (t2->sleeper_seat - xb) / tf->block_length + 0.5);
    if (e1 < 1)
        e1 = 1;
    if (e1 > nblock - 1)
        e1 = nblock - 1;
    for (j = 0; j <= nbar; j++)
        x[j] = xb * (double)j / (double)nbar;
    for (j = 1; j <= nblock; j++)
        x[nbar + j] = j <= e1 ? xb + (t2->sleeper_seat - xb) * (double)j / (double)e1
                              : t2->sleeper_seat + (half - t2->sleeper_seat) *
                                                       (double)(j - e1) / (double)(nblock - e1);
    p->seat_node = nbar + e1;
    for (j = 0; j < ne; j++) {
        tf_sleeper_element *s = &p->sleeper[j];
        const int bar = j < nbar;
        s->length = x[j + 1] - x[j];
        s->EI = bar ? tf->bar_E * Is : Ec * Ib;
        s->kGA = bar ? (5.0 / 6.0) * Gs * As : t2->sleeper_shear_coef * Gc * Ab;
        s->m = bar ? tf->bar_density * As : t2->sleeper_density * Ab;
        s->mr2 = bar ? tf->bar_density * Is : t2->sleeper_density * Ib;
        s->bed_k = bar ? 0.0 : t2->support_k / tf->block_length;
        s->bed_c = bar || tf->bed_damping != TF_DAMPING_VISCOUS ? 0.0
                                                                 : t2->support_c / tf->block_length;
    }
    /* One loss factor for the sleeper: the concrete's (the steel bar's own
       damping is smaller still). */
    p->sleeper_eta = t2->sleeper_loss;
    return RV_OK;
}

int tf_case_track(const rv_tree *tree, const t2_case *t2, const tf_case *tf,
                  tf_track_params *p, rv_err *e)
{
    const double E = t2->sleeper_material == T2_MATERIAL_MAXWELL ? t2->maxwell.E_inf
                                                                 : t2->sleeper_E;
    const double G = E / (2.0 * (1.0 + t2->sleeper_poisson));
    double x[TF_SLEEPER_ELEMS_MAX + 1], weight[TF_SLEEPER_ELEMS_MAX], weighted = 0.0;
    size_t j;
    memset(p, 0, sizeof *p);
    if (t2->sleeper_model != T2_SLEEPER_BEAM)
        return rv_case_fail_at(tree, "track.sleeper.model", e, "trackfreq radiates the sound "
                               "of a flexible sleeper: set track.sleeper.model: beam (with "
                               "its section and material)");
    p->L = t2->spacing;
    p->rail_elements = (int)tf->rail_elements;
    p->rail_euler_bernoulli = t2->rail_model == T2_RAIL_EULER_BERNOULLI;
    p->rail_EI = t2->rail_E * t2->rail_I;
    p->rail_kGA = t2->rail_kGA;
    p->rail_m = t2->rail_mass;
    p->rail_mr2 = t2->rail_rotary;
    p->rail_eta = tf->rail_eta;
    p->pad_k = t2->fastener_k;
    p->pad_eta = tf->pad_damping == TF_DAMPING_HYSTERETIC ? tf->pad_eta : 0.0;
    p->pad_c = tf->pad_damping == TF_DAMPING_VISCOUS ? t2->fastener_c : 0.0;
    p->antisymmetric = tf->vibration == TF_VIBRATION_ANTISYMMETRIC;
    p->sleeper_elements = (size_t)t2->sleeper_elements;
    p->bed_eta = tf->bed_damping == TF_DAMPING_HYSTERETIC ? tf->bed_eta : 0.0;
    p->bed_f1 = tf->bed_rise_from;
    p->bed_f2 = tf->bed_rise_to;
    p->bed_factor = tf->bed_rise;
    if (tf->design == TF_BIBLOC)
        return bibloc_track(tree, t2, tf, p, e);
    p->seat_node = (size_t)t2_sleeper_nodes(t2, x);
    for (j = 0; j < p->sleeper_elements; j++) {
        /* The bed's weight under each element: bed.centre_factor within
           the centre section, 1 elsewhere, scaled below so that the half
           sleeper's bed adds up to the support per rail seat. */
        const double mid = 0.5 * (x[j] + x[j + 1]);
        weight[j] = mid < 0.5 * tf->bed_centre_length ? tf->bed_centre_factor : 1.0;
        weighted += weight[j] * (x[j + 1] - x[j]);
    }
    if (!(weighted > 0.0))
        return rv_case_fail_at(tree, "trackfreq.bed.centre_length", e, "a centre section of "
                               "%g m with bed.centre_factor %g leaves the sleeper no bed: "
                               "shorten it or raise the factor", tf->bed_centre_length,
                               tf->bed_centre_factor);
    for (j = 0; j < p->sleeper_elements; j++) {
        tf_sleeper_element *s = &p->sleeper[j];
        double A, Iz;
        t2_sleeper_section(t2, 0.5 * (x[j] + x[j + 1]), &A, &Iz);
        s->length = x[j + 1] - x[j];
        s->EI = E * Iz;
        s->kGA = t2->sleeper_shear_coef * G * A;
        s->m = t2->sleeper_density * A;
        s->mr2 = t2->sleeper_density * Iz;
        /* The support per rail seat spread over the half sleeper, as
           track2d's bed (uniformly unless a centre section is weaker). */
        s->bed_k = t2->support_k * weight[j] / weighted;
        s->bed_c = tf->bed_damping == TF_DAMPING_VISCOUS ? t2->support_c * weight[j] / weighted
                                                         : 0.0;
    }
    p->sleeper_eta = t2->sleeper_material == T2_MATERIAL_ELASTIC ? t2->sleeper_loss : 0.0;
    return RV_OK;
}

double complex tf_case_sleeper_modulus(const t2_case *t2, double f)
{
    double storage, loss;
    if (t2->sleeper_material != T2_MATERIAL_MAXWELL)
        return 1.0 + I * t2->sleeper_loss;
    rv_maxwell_complex(&t2->maxwell, 2.0 * M_PI * f, &storage, &loss);
    return (storage + I * loss) / t2->maxwell.E_inf;
}

void tf_case_frequencies(const tf_case *c, double *f)
{
    long k;
    for (k = 0; k < c->f_count; k++)
        f[k] = c->f_min * pow(c->f_max / c->f_min, (double)k / (double)(c->f_count - 1));
}
