#include "t2_case.h"

#include "t2_hertz.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define OFF(f) offsetof(t2_case, f)
#define INF HUGE_VAL

/* Units per key kind, for brevity in the table. */
#define NUM(...) RV_KEY_NUM(t2_case, __VA_ARGS__)
#define INT(...) RV_KEY_INTEGER(t2_case, __VA_ARGS__)
#define ENUM(...) RV_KEY_CHOICE(t2_case, __VA_ARGS__)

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
    ENUM("track.rail.model", rail_model, "euler_bernoulli|timoshenko", "euler_bernoulli",
         "rail beam: euler_bernoulli (bending only) or timoshenko (Rayleigh–Timoshenko: "
         "shear track.rail.kGA and rotary inertia track.rail.rotary_inertia; "
         "interdependent interpolation, free of shear locking)",
         "Zakeri et al. (Euler–Bernoulli); the detector paper (Rayleigh–Timoshenko)"),
    NUM("track.rail.E", rail_E, RV_D_PRESSURE, 0, INF, POS, "2.1e11 Pa", "Pa",
        "rail Young's modulus", "UIC60/60E1 steel; the detector paper EI = 6.4 MN·m²"),
    NUM("track.rail.I", rail_I, RV_D_AREA_MOMENT, 0, INF, POS, "3.055e-5 m^4",
        "m^4", "rail second moment of area (one rail)", "UIC60/60E1"),
    NUM("track.rail.mass", rail_mass, RV_D_MASS_PER_LENGTH, 0, INF, POS,
        "60.34 kg/m", "kg/m", "rail mass per length (one rail)", "UIC60/60E1"),
    NUM("track.rail.kGA", rail_kGA, RV_D_FORCE, 0, INF, POS, "250 MN", "N",
        "timoshenko: shear stiffness k·G·A of one rail",
        "the detector paper (60E1: kGA = 250 MN)"),
    NUM("track.rail.rotary_inertia", rail_rotary, RV_D_MASS_LENGTH, 0, INF, 0,
        "0.24 kg*m", "kg·m", "timoshenko: rotary inertia per length m·r² of one rail",
        "the detector paper (60E1: m·r² = 0.24 kg·m)"),
    INT("track.rail.elements_per_bay", rail_elements_per_bay, 1, 64, 0, "4",
        "beam elements per sleeper bay (the detector signals need a multiple of 8)",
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
    ENUM("track.sleeper.model", sleeper_model, "rigid|beam", "rigid",
         "rigid: each sleeper one mass (track.sleeper.mass) on its support; beam: "
         "half a sleeper, symmetric about the track centre, as Rayleigh–Timoshenko "
         "beam elements across the track (section, density and material below), "
         "the rail seat at a node, the support (track.support.k/c per rail seat) "
         "spread over its length as a Winkler bed lumped at the nodes; a void "
         "opens the bed under the whole sleeper",
         "Zakeri et al. and the detector paper (rigid); the composite-sleeper "
         "paper (flexible sleepers, there as solid elements)"),
    NUM("track.sleeper.length", sleeper_length, RV_D_LENGTH, 0, 10, POS, "2.6 m", "m",
        "beam: length of the whole sleeper (the model carries half of it)",
        "the composite-sleeper paper, Table 3 (type-III concrete sleeper)"),
    NUM("track.sleeper.rail_seat", sleeper_seat, RV_D_LENGTH, 0, 5, POS, "0.75 m", "m",
        "beam: distance from the track centre to the rail seat",
        "standard gauge: rail centrelines 1.5 m apart"),
    NUM("track.sleeper.width", sleeper_width, RV_D_LENGTH, 0, 2, POS, "0.24 m", "m",
        "beam: width of the sleeper's section (a rectangle; a trapezoidal "
        "section by its mean width)",
        "chosen: with Table 3's 2.6 m and 230 mm it gives the type-III "
        "sleeper's 338 kg (the composite-sleeper paper's 0.3 m is the base's "
        "width, which would make it 448 kg)"),
    NUM("track.sleeper.base_width", sleeper_base_width, RV_D_LENGTH, 0, 2, POS | RV_KEY_AUTO,
        "auto", "m",
        "beam: width of the sleeper's base, for a trapezoidal section of mean width "
        "track.sleeper.width (its top 2·width − base_width): the section's second moment, "
        "and the area trackfreq radiates from (auto: track.sleeper.width, a rectangle)",
        "a rectangle by default; concrete sleepers are trapezoidal (the composite-sleeper "
        "paper's 0.3 m base)"),
    NUM("track.sleeper.height", sleeper_height, RV_D_LENGTH, 0, 2, POS, "0.23 m", "m",
        "beam: section height from the rail seat to the end",
        "the composite-sleeper paper, Table 3 (type III)"),
    NUM("track.sleeper.height_centre", sleeper_height_centre, RV_D_LENGTH, 0, 2,
        POS | RV_KEY_AUTO, "0.185 m", "m",
        "beam: section height at the track centre, varying linearly to "
        "track.sleeper.height at the rail seat (auto: track.sleeper.height, a "
        "uniform sleeper)",
        "type-III sleeper drawing (TB/T 2190): 185 mm at the centre"),
    NUM("track.sleeper.density", sleeper_density, RV_D_DENSITY, 0, INF, POS,
        "2500 kg/m^3", "kg/m³", "beam: density of the sleeper's material",
        "the composite-sleeper paper, Table 3 (type III)"),
    NUM("track.sleeper.poisson", sleeper_poisson, RV_D_NONE, 0, 0.5, RV_KEY_MAX_EXCL,
        "0.2", "—", "beam: Poisson's ratio (shear modulus E/(2(1+ν)))",
        "the composite-sleeper paper, Table 3 (type III)"),
    NUM("track.sleeper.shear_coefficient", sleeper_shear_coef, RV_D_NONE, 0, 1, POS,
        "0.8333", "—", "beam: Timoshenko shear coefficient κ of the section",
        "5/6, a rectangular section"),
    INT("track.sleeper.elements", sleeper_elements, 2, 63, 0, "10",
        "beam: elements along the half sleeper, split between the centre–rail seat "
        "and rail seat–end parts in proportion to their lengths",
        "chosen: as the flexible sleeper of Nielsen, \"Acoustic optimization of railway sleepers\" (10 a half); the first symmetric bending frequency is "
        "within 0.5 % of the exact Timoshenko value"),
    ENUM("track.sleeper.material", sleeper_material, "elastic|maxwell", "elastic",
         "beam: elastic (track.sleeper.E, with the loss factor as stiffness-"
         "proportional damping) or maxwell (the generalized Maxwell model: "
         "track.sleeper.maxwell.*, at track.sleeper.temperature)",
         "the composite-sleeper paper (concrete elastic, composite generalized Maxwell)"),
    NUM("track.sleeper.E", sleeper_E, RV_D_PRESSURE, 0, INF, POS, "3.6e10 Pa", "Pa",
        "beam, elastic: Young's modulus", "the composite-sleeper paper, Table 3 (type III)"),
    NUM("track.sleeper.loss_factor", sleeper_loss, RV_D_NONE, 0, 2, 0, "0.01", "—",
        "beam, elastic: loss factor η, as the damping β·K with β = η/(2π·"
        "track.sleeper.loss_frequency): η exactly at that frequency, rising "
        "in proportion to frequency (a time-domain model cannot hold a "
        "constant loss factor and stay causal)",
        "the composite-sleeper paper, Table 3 (type III 0.01; its constant-"
        "parameter composite 0.12)"),
    NUM("track.sleeper.loss_frequency", sleeper_loss_frequency, RV_D_FREQUENCY, 0, 1e5,
        POS, "100 Hz", "Hz",
        "beam, elastic: where the stiffness-proportional damping has the loss factor",
        "chosen: the middle (log scale) of the 10–1000 Hz bands the power flow reports"),
    ENUM("track.sleeper.maxwell.series", maxwell_series, "composite_paper|custom",
         "composite_paper",
         "maxwell: composite_paper (Table 1 of the composite-sleeper paper: E∞ "
         "and four terms of τ = 1, 0.1, 0.01, 0.001 s fitted at 5, 15 and 25 °C, "
         "interpolated linearly in temperature between them) or custom (E_inf, "
         "E, tau at T_ref, shifted to the temperature by the shift law)",
         "the composite-sleeper paper, Table 1"),
    NUM("track.sleeper.temperature", sleeper_temperature, RV_D_NONE, -100, 300, 0, "15",
        "°C", "maxwell: the sleeper's temperature in °C (a bare number)",
        "the composite-sleeper paper (15 °C, near the annual mean in much of China)"),
    NUM("track.sleeper.maxwell.E_inf", maxwell_E_inf, RV_D_PRESSURE, 0, INF, 0,
        "1450 MPa", "Pa", "maxwell, custom: the long-term modulus E∞ at T_ref",
        "the composite-sleeper paper, Table 1 (15 °C)"),
    {"track.sleeper.maxwell.E", RV_KEY_NUMBER_LIST, OFF(maxwell_E), RV_D_PRESSURE, 0,
     INF, POS, NULL, 0, "[299 MPa, 188 MPa, 189 MPa, 315 MPa]", "Pa",
     "maxwell, custom: the branches' moduli E_i (as many as tau, at most 16)",
     "the composite-sleeper paper, Table 1 (15 °C)", NULL},
    {"track.sleeper.maxwell.tau", RV_KEY_NUMBER_LIST, OFF(maxwell_tau), RV_D_TIME, 0,
     1e12, POS, NULL, 0, "[1 s, 0.1 s, 0.01 s, 0.001 s]", "s",
     "maxwell, custom: the branches' relaxation times τ_i at T_ref",
     "the composite-sleeper paper, Table 1", NULL},
    NUM("track.sleeper.maxwell.T_ref", maxwell_T_ref, RV_D_NONE, -100, 300, 0, "15", "°C",
        "maxwell, custom: the temperature (°C) at which E_inf, E and tau hold",
        "the composite-sleeper paper, Table 1 (15 °C)"),
    ENUM("track.sleeper.maxwell.shift", maxwell_shift, "wlf|arrhenius", "wlf",
         "maxwell, custom: time–temperature shift of every τ_i, τ(T) = a_T·τ(T_ref): "
         "wlf, log10 a_T = −C1·(T − T_ref)/(C2 + T − T_ref), or arrhenius, "
         "ln a_T = (E_a/R)·(1/T − 1/T_ref) in kelvin",
         "the composite-sleeper paper (time–temperature superposition with WLF)"),
    NUM("track.sleeper.maxwell.wlf_C1", wlf_C1, RV_D_NONE, 0, 1000, POS, "17.44", "—",
        "maxwell, custom, wlf: C1",
        "Williams, Landel & Ferry (1955) 'universal' constants, valid near the "
        "glass transition; a DMA fit of the material should replace them"),
    NUM("track.sleeper.maxwell.wlf_C2", wlf_C2, RV_D_NONE, 0, 10000, POS, "51.6", "K",
        "maxwell, custom, wlf: C2 in kelvin", "Williams, Landel & Ferry (1955)"),
    NUM("track.sleeper.maxwell.activation_energy", arrhenius_Ea, RV_D_NONE, 0, 1e7, POS,
        "1e5", "J/mol", "maxwell, custom, arrhenius: activation energy E_a in J/mol",
        "chosen: 100 kJ/mol, typical of a polyolefin's secondary relaxations "
        "(high-density polyethylene 60–120 kJ/mol)"),
    ENUM("track.support.model", support_model, "spring|ballast_mass", "spring",
         "spring: each sleeper on a spring–dashpot to rigid ground "
         "(track.support.k/c); ballast_mass: on a ballast mass "
         "(track.ballast.*) through track.support.k/c, the ballast masses on "
         "springs to rigid ground and coupled to their neighbours by shear "
         "springs; a void is then the gap between sleeper and ballast mass",
         "Zakeri et al. (spring); the detector paper and the composite-sleeper "
         "paper (ballast masses with shear coupling)"),
    NUM("track.support.k", support_k, RV_D_STIFFNESS, 0, INF, POS, "50 MN/m",
        "N/m", "sleeper support (ballast + subgrade) stiffness per rail seat",
        "Zakeri et al. (lowest of its 50–200 MN/m range)"),
    NUM("track.support.c", support_c, RV_D_DAMPING, 0, INF, 0, "60 kN*s/m",
        "N·s/m", "sleeper support damping per rail seat", "the detector paper (c_b)"),
    NUM("track.ballast.mass", ballast_mass, RV_D_MASS, 0, INF, POS, "319 kg", "kg",
        "ballast_mass: ballast mass under one rail seat (half a sleeper)",
        "the detector paper (M_b)"),
    NUM("track.ballast.k", ballast_k, RV_D_STIFFNESS, 0, INF, POS, "65 MN/m", "N/m",
        "ballast_mass: stiffness from a ballast mass to rigid ground (subgrade)",
        "chosen: the detector paper's text lost this value (it prints a damping "
        "unit); 65 MN/m is the subgrade stiffness per rail seat of Zhai's "
        "ballast model, on which its c_b, k_ss, c_ss and c_s also agree"),
    NUM("track.ballast.c", ballast_c, RV_D_DAMPING, 0, INF, 0, "30 kN*s/m", "N·s/m",
        "ballast_mass: damping from a ballast mass to rigid ground",
        "the detector paper (its k_s line, whose value has a damping unit: c_s)"),
    NUM("track.ballast.shear_k", ballast_shear_k, RV_D_STIFFNESS, 0, INF, 0, "80 MN/m",
        "N/m", "ballast_mass: shear stiffness between neighbouring ballast masses",
        "the detector paper (k_ss)"),
    NUM("track.ballast.shear_c", ballast_shear_c, RV_D_DAMPING, 0, INF, 0, "80 kN*s/m",
        "N·s/m", "ballast_mass: shear damping between neighbouring ballast masses",
        "the detector paper (c_ss)"),
    INT("track.unsupported.count", unsup_count, 0, 100000, 0, "1",
        "number of consecutive unsupported sleepers", "Zakeri et al. (0, 1, 2)"),
    NUM("track.unsupported.gap", unsup_gap, RV_D_LENGTH, 0, 0.1, 0, "1.5 mm",
        "m", "void depth under each unsupported sleeper",
        "Zakeri et al. (gaps up to 2 mm; 1.5 mm quoted)"),
    INT("track.unsupported.first", unsup_first, 0, 100000, RV_KEY_AUTO, "auto",
        "index of the first unsupported sleeper (auto: the middle sleeper, "
        "sleepers/2); with none unsupported, the sleeper observed",
        "—"),
    ENUM("track.unsupported.measured_from", gap_datum, "weightless|at_rest", "weightless",
         "the state a void's depth is measured from: weightless (the gap of the "
         "track without its weight, the papers' support law) or at_rest (the "
         "gap left once the track rests under its own weight, as a survey "
         "measures it: a hanging sleeper first sags by its share of the "
         "track's weight, 0.08–0.14 mm on the default track)",
         "Zakeri et al. and the detector paper (weightless)"),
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

    ENUM("vehicle.model", vehicle_model, "ten_dof|moving_loads|wheelsets", "ten_dof",
         "ten_dof: car body and bogies (bounce, pitch) and four wheels; "
         "moving_loads: constant wheel forces, no vehicle dynamics; "
         "wheelsets: independent wheelsets at vehicle.axles, each a mass "
         "(half vehicle.wheelset.mass) carrying vehicle.axle_load on the "
         "wheel's tread (vehicle.tread.*) on the Hertz contact",
         "Zakeri et al.; the detector paper (wheelsets)"),
    NUM("vehicle.speed", speed, RV_D_SPEED, 0, 150, POS, "100 km/h", "m/s",
        "running speed", "Zakeri et al. (100–200 km/h)"),
    NUM("vehicle.axle_load", axle_load, RV_D_FORCE, 0, INF, POS | RV_KEY_AUTO,
        "auto", "N",
        "moving_loads, wheelsets: static force per wheel on this rail (auto: "
        "the ten_dof vehicle's static wheel load); a 25 t axle is 122.6 kN",
        "the composite-sleeper paper, Table 2 masses"),
    {"vehicle.axles", RV_KEY_NUMBER_LIST, OFF(axles), RV_D_LENGTH, 0, 1000,
     RV_KEY_AUTO, NULL, 0, "auto", "m",
     "moving_loads, wheelsets: wheel positions behind the first wheel (auto: "
     "moving_loads the ten_dof geometry, [0, 2.5, 17.5, 20] m; wheelsets two "
     "bogies of consecutive wagons, [0, 1.8, 5.3, 7.1] m); [0] is one wheel",
     "the composite-sleeper paper, Table 2; the detector paper (d 1.8 m, D 3.5 m)", NULL},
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
    NUM("vehicle.tread.mass", tread_mass, RV_D_MASS, 0, INF, POS, "3 kg", "kg",
        "wheelsets: mass of a wheel's tread, between the wheelset mass and the "
        "contact (per wheel, not halved)",
        "the detector paper (m_w, tuned to the receptance of a 3D model of the "
        "SJ57H wheelset)"),
    NUM("vehicle.tread.k", tread_k, RV_D_STIFFNESS, 0, INF, POS, "1650 MN/m", "N/m",
        "wheelsets: stiffness between the wheelset mass and the tread", "the detector paper (k_w)"),
    NUM("vehicle.tread.c", tread_c, RV_D_DAMPING, 0, INF, 0, "5.4 kN*s/m", "N·s/m",
        "wheelsets: damping between the wheelset mass and the tread", "the detector paper (c_w)"),
    INT("vehicle.flat.wheel", flat_wheel, 0, 64, 0, "0",
        "the wheel (1 = leading) with a rounded wheel flat; 0: none",
        "the detector paper (the leading wheel) when set"),
    NUM("vehicle.flat.depth", flat_depth, RV_D_LENGTH, 0, 0.01, POS, "1 mm", "m",
        "depth d_f of the flat", "the detector paper"),
    NUM("vehicle.flat.length", flat_length, RV_D_LENGTH, 0, 0.5, POS, "60 mm", "m",
        "length L_f of the rounded flat; the wheel centre drops by "
        "4·d_f·(ξ/L_f)² to d_f at its middle and rises symmetrically after",
        "the detector paper, eq. (1)"),
    NUM("vehicle.flat.at", flat_at, RV_D_LENGTH, 0, 1e5, RV_KEY_AUTO, "auto", "m",
        "track position (from sleeper 0) where the flat's middle meets the "
        "rail, repeating every wheel circumference 2π·vehicle.wheel_radius "
        "(auto: the middle of signals.bay)",
        "the detector paper (impact at the middle of the detector's bay)"),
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
        "Hertz constant (auto: from contact.hertz.rail_radius when given, "
        "else G = 4.57e-8·R^(-0.149) m/N^(2/3), conical tread, R in m)",
        "Zhai, Vehicle–Track Coupled Dynamics"),
    NUM("contact.linear.k", linear_k, RV_D_STIFFNESS, 0, INF,
        POS | RV_KEY_AUTO, "auto", "N/m",
        "linear contact stiffness (auto: the Hertz tangent 3/(2G)·Q^(1/3) at "
        "the static wheel load Q)", "—"),
    NUM("contact.hertz.rail_radius", hertz_rail_radius, RV_D_LENGTH, 0, 10,
        POS | RV_KEY_AUTO, "auto", "m",
        "transverse radius of the rail head: when given, contact.hertz.G (if "
        "auto) follows from Hertz's elliptical contact of the wheel radius "
        "on it, steel of track.rail.E and contact.hertz.poisson",
        "the detector paper (0.3 m, with the wheel radius 0.45 m)"),
    NUM("contact.hertz.poisson", hertz_poisson, RV_D_NONE, 0, 0.49, 0, "0.3", "—",
        "Poisson's ratio of wheel and rail steel (with contact.hertz.rail_radius)",
        "steel"),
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

    INT("signals.bay", signals_bay, 1, 100000, RV_KEY_AUTO, "auto",
        "--signals: the detector's sleeper bay, between sleepers bay−1 and bay "
        "(auto: the bay after the first void, or after the observed sleeper)",
        "the detector paper (bay 41, between its sleepers 40 and 41)"),
    INT("signals.sleeper", signals_sleeper, 0, 100000, RV_KEY_AUTO, "auto",
        "--signals: the sleeper whose rail-seat (pad) force is recorded (auto: "
        "the first void's, or the observed sleeper)",
        "the detector paper (sleeper 40)"),
    NUM("signals.rate", signals_rate, RV_D_FREQUENCY, 0, 1e7, POS | RV_KEY_AUTO, "auto", "Hz",
        "--signals: sampling rate; 1/rate must be a whole number of solver.dt "
        "(auto: 20 kHz when it is, else every time step)",
        "the detector paper (20 kHz, to resolve the impact peaks)"),
    NUM("signals.impact_half_width", signals_impact_half_width, RV_D_TIME, 0, 1, POS,
        "1 ms", "s",
        "--signals: the maxima are taken within this time of the impact (the "
        "flat wheel's largest contact force in the bay): the defect-induced "
        "peaks, not a wheel's quasi-static passage",
        "chosen: the impact, from the loss of contact to the peak, lasts about "
        "1 ms in the detector paper's reference at 100 km/h"),

    INT("power.sleeper", power_sleeper, 0, 100000, RV_KEY_AUTO, "auto",
        "--power: the sleeper whose area the power flow is taken over (auto: "
        "the first void's, or the observed sleeper)",
        "the composite-sleeper paper, §3.5 (the area of one sleeper)"),
};

static const char *const foreign[] = {"ground", "trackfreq", "sweep", "rows", "regression",
                                      "base", "assessment"};

static const rv_schema schema = {keys, sizeof keys / sizeof keys[0], foreign,
                                 sizeof foreign / sizeof foreign[0]};

const rv_schema *t2_case_schema(void)
{
    return &schema;
}

double t2_case_hertz_G(const t2_case *c)
{
    double G;
    if (!isnan(c->hertz_G))
        return c->hertz_G;
    /* The radii are positive and E, ν in range (the key table): it cannot
       fail here. */
    if (!isnan(c->hertz_rail_radius) &&
        t2_hertz_G(c->wheel_radius, c->hertz_rail_radius, c->rail_E, c->hertz_poisson, &G) == 0)
        return G;
    return 4.57e-8 * pow(c->wheel_radius, -0.149);
}

/*
 * The half vehicle is statically determinate (six springs for six body and
 * bogie DOFs), so its wheel loads follow from equilibrium alone: with the
 * body centred between the bogies and the bogies between their wheels, each
 * wheel carries (Mc/4 + Mt/2 + Mw)·g of the half masses.
 */
double t2_case_ten_dof_wheel_load(const t2_case *c)
{
    const double g = c->gravity;
    return 0.5 * c->body_mass * g / 4.0 + 0.5 * c->bogie_mass * g / 2.0 +
           0.5 * c->wheelset_mass * g;
}

double t2_case_wheel_load(const t2_case *c)
{
    return c->vehicle_model != T2_VEHICLE_TEN_DOF && !isnan(c->axle_load)
               ? c->axle_load
               : t2_case_ten_dof_wheel_load(c);
}

size_t t2_case_wheels(const t2_case *c)
{
    if (c->vehicle_model == T2_VEHICLE_TEN_DOF || c->axles.n == 0)
        return 4;
    return c->axles.n;
}

/* The wheelsets' default geometry: two Y25 bogies of consecutive wagons,
   wheelsets d = 1.8 m apart within a bogie, D = 3.5 m between the bogies'
   inner wheelsets (the detector paper). */
static int default_wheelsets(t2_case *c, rv_err *e)
{
    static const double at[4] = {0.0, 1.8, 5.3, 7.1};
    c->axles.v = malloc(sizeof at);
    if (!c->axles.v)
        return rv_fail(e, RV_EIO, "out of memory");
    memcpy(c->axles.v, at, sizeof at);
    c->axles.n = 4;
    return RV_OK;
}

/* The detector's bay and sleeper, and where the flat meets the rail. */
static int resolve_signals(const rv_tree *t, t2_case *c, rv_err *e)
{
    long first = c->n_voids > 0 ? c->voids[0].index : c->observed;
    if (c->signals_sleeper < 0)
        c->signals_sleeper = first;
    if (c->signals_bay < 0)
        c->signals_bay = first + 1 < c->sleepers ? first + 1 : first;
    if (c->signals_bay >= c->sleepers)
        return rv_case_fail_at(t, "signals.bay", e, "bay %ld is outside the track "
                               "(bays 1 to %ld, bay b between sleepers b−1 and b)",
                               c->signals_bay, c->sleepers - 1);
    if (c->signals_sleeper >= c->sleepers)
        return rv_case_fail_at(t, "signals.sleeper", e, "sleeper %ld is outside the "
                               "track (0 to %ld)", c->signals_sleeper, c->sleepers - 1);
    if (isnan(c->signals_rate)) {
        /* 20 kHz when 50 µs is a whole number of steps, else every step. */
        double ratio = 1.0 / (20e3 * c->dt);
        c->signals_rate = fabs(ratio - floor(ratio + 0.5)) <= 1e-6 * ratio && ratio >= 0.5
                              ? 20e3 : 1.0 / c->dt;
    }
    if (isnan(c->flat_at))
        c->flat_at = ((double)c->signals_bay - 0.5) * c->spacing;
    if (c->flat_wheel > 0) {
        if (c->vehicle_model == T2_VEHICLE_MOVING_LOADS)
            return rv_case_fail_at(t, "vehicle.flat.wheel", e, "a wheel flat needs "
                                   "wheels that can leave the rail: set vehicle.model "
                                   "ten_dof or wheelsets, or vehicle.flat.wheel 0");
        if ((size_t)c->flat_wheel > t2_case_wheels(c))
            return rv_case_fail_at(t, "vehicle.flat.wheel", e, "wheel %ld does not "
                                   "exist: the vehicle has %zu wheels (1 = leading)",
                                   c->flat_wheel, t2_case_wheels(c));
        if (c->flat_length > 2.0 * M_PI * c->wheel_radius)
            return rv_case_fail_at(t, "vehicle.flat.length", e, "a flat of %g m is "
                                   "longer than the wheel's circumference (%g m)",
                                   c->flat_length, 2.0 * M_PI * c->wheel_radius);
    }
    return RV_OK;
}

/* The composite-sleeper paper's Table 1: E∞ and E_1..E_4 (MPa) at 5, 15
   and 25 °C; τ = 1, 0.1, 0.01, 0.001 s at every temperature. */
static const double table1_T[3] = {5.0, 15.0, 25.0};
static const double table1_E[3][5] = {{1600.0, 480.0, 178.0, 150.0, 287.0},
                                      {1450.0, 299.0, 188.0, 189.0, 315.0},
                                      {1200.0, 278.0, 229.0, 125.0, 359.0}};
static const double table1_tau[4] = {1.0, 0.1, 0.01, 0.001};

/*
 * The sleeper's generalized Maxwell series at its temperature.  The paper's
 * series were fitted at each temperature with the same τ_i, so between two
 * of them the moduli are interpolated linearly (its data stop at 5 and
 * 25 °C: outside, a custom series with a shift law is the honest answer).
 */
static int resolve_maxwell(const rv_tree *t, t2_case *c, rv_err *e)
{
    const double T = c->sleeper_temperature;
    if (c->sleeper_model != T2_SLEEPER_BEAM || c->sleeper_material != T2_MATERIAL_MAXWELL)
        return RV_OK;
    if (c->maxwell_series == T2_SERIES_COMPOSITE_PAPER) {
        double E[5];
        int k, lo = T <= table1_T[1] ? 0 : 1;
        double w;
        if (T < table1_T[0] || T > table1_T[2])
            return rv_case_fail_at(t, "track.sleeper.temperature", e,
                                   "%g °C is outside the 5–25 °C of the composite-"
                                   "sleeper paper's Table 1; give a series measured "
                                   "nearer (track.sleeper.maxwell.series: custom, with "
                                   "its T_ref and shift law)", T);
        w = (T - table1_T[lo]) / (table1_T[lo + 1] - table1_T[lo]);
        for (k = 0; k < 5; k++)
            E[k] = 1e6 * ((1.0 - w) * table1_E[lo][k] + w * table1_E[lo + 1][k]);
        rv_maxwell_init(&c->maxwell, E[0], E + 1, table1_tau, 4, 1.0);
        return RV_OK;
    }
    {
        double aT;
        if (c->maxwell_E.n != c->maxwell_tau.n)
            return rv_case_fail_at(t, "track.sleeper.maxwell.tau", e,
                                   "has %zu relaxation times for %zu moduli in "
                                   "track.sleeper.maxwell.E: give one τ per branch",
                                   c->maxwell_tau.n, c->maxwell_E.n);
        if (c->maxwell_E.n > RV_MAXWELL_MAX)
            return rv_case_fail_at(t, "track.sleeper.maxwell.E", e,
                                   "%zu branches: at most %d", c->maxwell_E.n,
                                   RV_MAXWELL_MAX);
        if (c->maxwell_shift == T2_SHIFT_WLF) {
            aT = rv_maxwell_wlf(T, c->maxwell_T_ref, c->wlf_C1, c->wlf_C2);
            if (isnan(aT))
                return rv_case_fail_at(t, "track.sleeper.temperature", e,
                                       "%g °C is %g K below T_ref, beyond the WLF "
                                       "law's pole at C2 = %g K: the law does not "
                                       "hold there", T, c->maxwell_T_ref - T, c->wlf_C2);
        } else {
            aT = rv_maxwell_arrhenius(T + 273.15, c->maxwell_T_ref + 273.15, c->arrhenius_Ea);
        }
        if (!(c->maxwell_E_inf + (c->maxwell_E.n ? c->maxwell_E.v[0] : 0.0) > 0.0))
            return rv_case_fail_at(t, "track.sleeper.maxwell.E_inf", e,
                                   "the series has no stiffness: give E_inf > 0 or a branch");
        if (rv_maxwell_init(&c->maxwell, c->maxwell_E_inf, c->maxwell_E.v,
                            c->maxwell_tau.v, c->maxwell_E.n, aT) != 0)
            return rv_case_fail_at(t, "track.sleeper.temperature", e,
                                   "the shift factor a_T = %g at %g °C is out of "
                                   "range (over- or underflow)", aT, T);
    }
    return RV_OK;
}

static int resolve_sleeper(const rv_tree *t, t2_case *c, rv_err *e)
{
    if (c->power_sleeper < 0)
        c->power_sleeper = c->n_voids > 0 ? c->voids[0].index : c->observed;
    if (c->power_sleeper >= c->sleepers)
        return rv_case_fail_at(t, "power.sleeper", e, "sleeper %ld is outside the "
                               "track (0 to %ld)", c->power_sleeper, c->sleepers - 1);
    if (isnan(c->sleeper_height_centre))
        c->sleeper_height_centre = c->sleeper_height;
    if (isnan(c->sleeper_base_width))
        c->sleeper_base_width = c->sleeper_width;
    if (!(c->sleeper_base_width < 2.0 * c->sleeper_width))
        return rv_case_fail_at(t, rv_case_written(t, "track.sleeper.base_width",
                                                  "track.sleeper.width"), e,
                               "a base of %g m and a mean width of %g m leave the section no "
                               "top (2·width − base_width = %g m): the base must be narrower "
                               "than twice the mean width", c->sleeper_base_width,
                               c->sleeper_width, 2.0 * c->sleeper_width - c->sleeper_base_width);
    if (c->sleeper_model == T2_SLEEPER_BEAM && !(c->sleeper_seat < 0.5 * c->sleeper_length))
        return rv_case_fail_at(t, rv_case_written(t, "track.sleeper.rail_seat",
                                                  "track.sleeper.length"), e,
                               "the rail seat (%g m from the centre) must lie "
                               "within the half sleeper (%g m)", c->sleeper_seat,
                               0.5 * c->sleeper_length);
    return resolve_maxwell(t, c, e);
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
                               "applies to vehicle.model moving_loads and wheelsets only "
                               "(the ten_dof vehicle's wheels and loads follow "
                               "from its geometry and masses); set "
                               "vehicle.model: moving_loads or wheelsets, or remove the key");
    if (c->vehicle_model == T2_VEHICLE_WHEELSETS && c->axles.n == 0 &&
        (rc = default_wheelsets(c, e)) != RV_OK)
        return rc;
    if (c->vehicle_model != T2_VEHICLE_TEN_DOF && c->axles.n > 0) {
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
    if ((rc = resolve_sleeper(t, c, e)) != RV_OK)
        return rc;
    return resolve_signals(t, c, e);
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
