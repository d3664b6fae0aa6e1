/*
 * t2_case — the track2d part of a case file: keys, defaults, validation.
 *
 * Values are SI.  Vehicle masses and inertias are those of the whole vehicle
 * (as data sheets give them); the model halves them for the one rail it
 * carries.  Suspension values are per spring: primary per axle box (one
 * wheel of this rail), secondary per bogie side.
 */
#ifndef T2_CASE_H
#define T2_CASE_H

#include "rv_case.h"
#include "rv_maxwell.h"
#include "t2_beam.h"

enum { T2_VEHICLE_TEN_DOF, T2_VEHICLE_MOVING_LOADS, T2_VEHICLE_WHEELSETS };
enum { T2_SUPPORT_SPRING, T2_SUPPORT_BALLAST_MASS };
enum { T2_GAP_WEIGHTLESS, T2_GAP_AT_REST };
enum { T2_SLEEPER_RIGID, T2_SLEEPER_BEAM };
enum { T2_MATERIAL_ELASTIC, T2_MATERIAL_MAXWELL };
enum { T2_SERIES_COMPOSITE_PAPER, T2_SERIES_CUSTOM };
enum { T2_SHIFT_WLF, T2_SHIFT_ARRHENIUS };
enum { T2_CONTACT_HERTZ, T2_CONTACT_LINEAR };
enum { T2_IRR_NONE, T2_IRR_HARMONIC, T2_IRR_GERMAN_LOW };

typedef struct t2_void {
    long index;  /* sleeper index */
    double gap;  /* void depth, m */
} t2_void;

typedef struct t2_case {
    char name[RV_CASE_STRING];

    long sleepers;
    double spacing;
    int rail_model;        /* T2_RAIL_* (t2_beam.h) */
    double rail_E, rail_I, rail_mass, rail_alpha, rail_beta;
    double rail_kGA, rail_rotary;  /* Timoshenko: shear stiffness, m·r² */
    long rail_elements_per_bay;
    double fastener_k, fastener_c;
    double sleeper_mass;   /* rigid: per rail seat */
    /* Flexible half sleeper (track.sleeper.model beam). */
    int sleeper_model;     /* T2_SLEEPER_* */
    double sleeper_length, sleeper_seat, sleeper_width, sleeper_height;
    double sleeper_base_width;   /* the trapezoid's base (sleeper_width its mean) */
    double sleeper_height_centre;  /* NaN = auto (sleeper_height) */
    double sleeper_density, sleeper_poisson, sleeper_shear_coef;
    long sleeper_elements;
    int sleeper_material;  /* T2_MATERIAL_* */
    double sleeper_E, sleeper_loss, sleeper_loss_frequency;
    int maxwell_series;    /* T2_SERIES_* */
    double sleeper_temperature;    /* °C */
    double maxwell_E_inf;
    rv_list maxwell_E, maxwell_tau;
    double maxwell_T_ref;  /* °C */
    int maxwell_shift;     /* T2_SHIFT_* */
    double wlf_C1, wlf_C2, arrhenius_Ea;
    int support_model;     /* T2_SUPPORT_* */
    double support_k, support_c;
    double ballast_mass, ballast_k, ballast_c, ballast_shear_k, ballast_shear_c;
    int gap_datum;         /* T2_GAP_*: the state a void's depth is measured from */
    long unsup_count;
    double unsup_gap;
    long unsup_first;      /* -1 = auto: the middle sleeper */
    rv_rows unsup_list;    /* rows of t2_void; replaces count/gap/first */

    int vehicle_model;
    double speed;
    double axle_load;      /* NaN = auto */
    rv_list axles;         /* empty = auto */
    double body_mass, body_inertia, bogie_mass, bogie_inertia, wheelset_mass;
    double primary_k, primary_c, secondary_k, secondary_c;
    double axle_spacing, bogie_spacing, wheel_radius;
    double tread_mass, tread_k, tread_c;  /* wheelsets: the wheel's tread */
    long flat_wheel;       /* 1-based; 0: no flat */
    double flat_depth, flat_length;
    double flat_at;        /* track position of the flat's middle; NaN = auto */
    long cars;             /* identical cars in the train (ground3d) */
    double car_length;     /* their pitch along the train */

    int contact_model;
    double hertz_G;        /* NaN = auto */
    double linear_k;       /* NaN = auto */
    double linear_c;
    double hertz_rail_radius;  /* NaN = auto (Zhai's formula for G) */
    double hertz_poisson;

    int irr_type;
    double irr_amplitude, irr_wavelength;
    double irr_Av, irr_omega_r, irr_omega_c, irr_lambda_min, irr_lambda_max;
    long irr_components, irr_seed;

    double dt, newmark_beta, newmark_gamma;
    double approach, run_out, end_margin;
    double tolerance, damper_ramp;
    long max_iterations;
    double gravity;

    long signals_bay;      /* -1 = auto: the bay after the observed sleeper */
    long signals_sleeper;  /* -1 = auto: the observed sleeper */
    double signals_rate;
    double signals_impact_half_width;
    long power_sleeper;    /* -1 = auto: the first void's, or the observed */

    /* Resolved by t2_case_load: the voids, sorted by index. */
    size_t n_voids;
    t2_void *voids;
    long observed;         /* `first`, resolved */
    rv_maxwell maxwell;    /* maxwell: the series at the sleeper's temperature */
} t2_case;

/* The schema: every key track2d reads. */
const rv_schema *t2_case_schema(void);

/*
 * Read and validate the track2d sections of a tree (after overrides).
 *   c (out) zeroed or freed before; free with t2_case_free.
 */
int t2_case_load(const rv_tree *t, t2_case *c, rv_err *e);

void t2_case_free(t2_case *c);

/* The vehicle's wheels: four for ten_dof, else vehicle.axles' count (four
   when auto). */
size_t t2_case_wheels(const t2_case *c);

/* The ten_dof vehicle's static load per wheel on this rail (N). */
double t2_case_ten_dof_wheel_load(const t2_case *c);
/* The static wheel load: vehicle.axle_load where it applies and is given,
   else the ten_dof vehicle's. */
double t2_case_wheel_load(const t2_case *c);

/* Hertz constant G (m/N^(2/3)) in force: the key, or from the radius. */
double t2_case_hertz_G(const t2_case *c);

#endif
