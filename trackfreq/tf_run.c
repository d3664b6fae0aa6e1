#include "tf_run.h"

#include "rv_acoustic.h"
#include "rv_metrics.h"
#include "tf_radiation.h"
#include "tf_rough.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


void tf_result_free(tf_result *r)
{
    if (!r)
        return;
    free(r->f);
    free(r->direct);
    free(r->transfer);
    free(r->force);
    free(r->sleeper_x);
    free(r->sleeper);
    memset(r, 0, sizeof *r);
}

static void case_wheel(const t2_case *t2, const tf_case *tf, tf_wheel *w);

/* The rail node the wheel stands above: the bay's middle, over its
   sleeper, or its end, mid-span. */
static int wheel_node(const tf_case *tf, const tf_track_params *p)
{
    return tf->position == TF_AT_SLEEPER ? p->rail_elements / 2 : 0;
}

/* The half sleeper's nodes' distances from the track centre, x[0] = 0 to
   x[elements]. */
static void sleeper_nodes_x(const tf_track_params *p, double *x)
{
    size_t j;
    x[0] = 0.0;
    for (j = 0; j < p->sleeper_elements; j++)
        x[j + 1] = x[j] + p->sleeper[j].length;
}

int tf_run(const rv_tree *tree, const t2_case *t2, const tf_case *tf, tf_result *r, rv_err *e)
{
    tf_track_params p;
    tf_track *t = NULL;
    double complex *u = NULL;
    const size_t n = (size_t)tf->f_count;
    size_t k, j;
    int rc, load, other;
    memset(r, 0, sizeof *r);
    if ((rc = tf_case_track(tree, t2, tf, &p, e)) || (rc = tf_track_new(&p, &t, e)))
        return rc;
    load = wheel_node(tf, &p);
    other = p.rail_elements / 2 - load;   /* half a bay away */
    r->n = n;
    r->sleeper_nodes = p.sleeper_elements + 1;
    r->f = malloc(n * sizeof *r->f);
    r->direct = malloc(n * sizeof *r->direct);
    r->transfer = malloc(n * sizeof *r->transfer);
    r->force = malloc(n * sizeof *r->force);
    r->sleeper_x = malloc(r->sleeper_nodes * sizeof *r->sleeper_x);
    r->sleeper = malloc(n * r->sleeper_nodes * sizeof *r->sleeper);
    u = malloc(tf_track_dofs(t) * sizeof *u);
    if (!r->f || !r->direct || !r->transfer || !r->force || !r->sleeper_x || !r->sleeper || !u) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    sleeper_nodes_x(&p, r->sleeper_x);
    case_wheel(t2, tf, &r->wheel);
    tf_case_frequencies(tf, r->f);
    for (k = 0; k < n; k++) {
        tf_track_sleeper_modulus(t, tf_case_sleeper_modulus(t2, r->f[k]));
        if ((rc = tf_track_response(t, r->f[k], load, u, e)))
            goto done;
        r->direct[k] = u[tf_track_rail_w(t, load)];
        r->transfer[k] = u[tf_track_rail_w(t, other)];
        r->force[k] = tf_contact_force(&r->wheel, r->f[k], r->direct[k]);
        for (j = 0; j < r->sleeper_nodes; j++) {
            const int d = tf_track_sleeper_w(t, j);
            r->sleeper[k * r->sleeper_nodes + j] = d >= 0 ? u[d] : 0.0;
        }
    }
done:
    free(u);
    tf_track_free(&t);
    if (rc)
        tf_result_free(r);
    return rc;
}

void tf_power_free(tf_power *pw)
{
    if (!pw)
        return;
    free(pw->fc);
    free(pw->W_ref);
    free(pw->W);
    free(pw->sigma);
    free(pw->r_rms);
    free(pw->F_rms);
    free(pw->v_rail);
    free(pw->v_sleeper);
    free(pw->x_along);
    free(pw->v_along);
    memset(pw, 0, sizeof *pw);
}

/* The wheelset's share on this rail on the Hertz spring linearised at the
   static load: dF/dδ = 3/(2G)·Q^(1/3) (track2d's contact.linear.k auto),
   with the case's flexible modes when wheel.model is modal. */
static void case_wheel(const t2_case *t2, const tf_case *tf, tf_wheel *w)
{
    w->mass = 0.5 * t2->wheelset_mass;
    w->modes = tf->wheel_model == TF_WHEEL_MODAL ? tf->wheel_modes.rows : NULL;
    w->n_modes = tf->wheel_model == TF_WHEEL_MODAL ? tf->wheel_modes.n : 0;
    w->k_contact = isnan(t2->linear_k) ? 1.5 / t2_case_hertz_G(t2) * cbrt(t2_case_wheel_load(t2))
                                       : t2->linear_k;
}

/* The radiating base: the mono-bloc's strip, or the bi-bloc's two blocks,
   in cells of at most a sixth of the wavelength at the case's top
   frequency. */
static int sleeper_base(const rv_tree *tree, const t2_case *t2, const tf_case *tf,
                        tf_radiator **rad, double *area, rv_err *e)
{
    tf_surface s;
    size_t nl, nw;
    int rc;
    /* The mono-bloc radiates from its base (Nielsen's projected area as
       seen from above: the widest part of a trapezoidal section). */
    const double width = tf->design == TF_BIBLOC ? tf->block_width : t2->sleeper_base_width;
    memset(&s, 0, sizeof s);
    if ((rc = tf_cells_for(width, tf->f_max, tf->sound_speed, &nw, e)))
        return rc;
    if (tf->design == TF_BIBLOC) {
        if ((rc = tf_cells_for(tf->block_length, tf->f_max, tf->sound_speed, &nl, e)) ||
            (rc = tf_surface_bibloc(&s, t2->sleeper_length, tf->block_length, width, nl, nw, e)))
            return rc;
    } else if ((rc = tf_cells_for(t2->sleeper_length, tf->f_max, tf->sound_speed, &nl, e)) ||
               (rc = tf_surface_strip(&s, t2->sleeper_length, width, nl, nw, e))) {
        return rc;
    }
    if (s.n > TF_RADIATOR_CELLS_MAX) {
        const size_t n = s.n;
        tf_surface_free(&s);
        return rv_case_fail_at(tree, "trackfreq.frequency.max", e, "%g Hz needs %zu cells of "
                               "a sixth of the wavelength on the sleeper's base, more than the "
                               "%d the Rayleigh integral takes (their pairs would need %.1f GB): "
                               "lower it (sleepers radiate below about 2 kHz)", tf->f_max, n,
                               TF_RADIATOR_CELLS_MAX, 20.0 * (double)n * (double)(n - 1) / 2e9);
    }
    *area = 0.0;
    for (nl = 0; nl < s.n; nl++)
        *area += s.area[nl];
    rc = tf_radiator_new(rad, &s, e);
    tf_surface_free(&s);
    return rc;
}

/* The roughness of the case. */
static int case_roughness(const rv_tree *tree, const tf_case *tf, tf_rough *r, rv_err *e)
{
    double lam[TF_ROUGH_MAX], L[TF_ROUGH_MAX];
    const tf_rough_row *row = tf->rough_rows.rows;
    size_t i;
    int rc;
    if (tf->roughness == TF_ROUGH_ISO3095)
        return tf_rough_iso3095(r, e);
    if (tf->rough_rows.n > TF_ROUGH_MAX)
        return rv_case_fail_at(tree, "trackfreq.roughness.table", e, "%zu bands: at most %d",
                               tf->rough_rows.n, TF_ROUGH_MAX);
    for (i = 0; i < tf->rough_rows.n; i++) {
        lam[i] = row[i].wavelength;
        L[i] = row[i].level;
    }
    if ((rc = tf_rough_table(lam, L, tf->rough_rows.n, r, e)))
        rv_err_prefix(e, "trackfreq.roughness.table: ");
    return rc;
}

int tf_sound_power(const rv_tree *tree, const t2_case *t2, const tf_case *tf, tf_power *pw,
                   rv_err *e)
{
    tf_track_params p;
    tf_track *t = NULL;
    tf_radiator *rad = NULL;
    tf_rough rough;
    tf_wheel wheel;
    double all[128], Lw[128], Lr[128];
    double complex *u = NULL, v[TF_SLEEPER_ELEMS_MAX + 1];
    size_t na, b, j, nn;
    int rc, load, l;
    const double V = t2->speed, edge = pow(10.0, 0.05);
    memset(pw, 0, sizeof *pw);
    if ((rc = tf_case_track(tree, t2, tf, &p, e)) || (rc = tf_track_new(&p, &t, e)) ||
        (rc = case_roughness(tree, tf, &rough, e)) ||
        (rc = sleeper_base(tree, t2, tf, &rad, &pw->area, e)))
        goto done;
    case_wheel(t2, tf, &wheel);
    if (tf->contact_filter == TF_FILTER_HERTZ &&
        (rc = tf_hertz_radius(t2_case_wheel_load(t2), t2->wheel_radius, tf->rail_head_radius,
                              t2->rail_E, t2->hertz_poisson, &pw->patch_radius, e)))
        goto done;
    load = wheel_node(tf, &p);
    nn = p.sleeper_elements + 1;
    /* The bands inside the case's range whose wavelengths the roughness
       covers at this speed. */
    na = rv_third_octaves(tf->f_min * edge, tf->f_max / edge, all, 128);
    pw->fc = malloc((na ? na : 1) * sizeof *pw->fc);
    pw->W_ref = calloc(na ? na : 1, sizeof *pw->W_ref);
    pw->W = calloc(na ? na : 1, sizeof *pw->W);
    pw->sigma = calloc(na ? na : 1, sizeof *pw->sigma);
    pw->r_rms = calloc(na ? na : 1, sizeof *pw->r_rms);
    pw->F_rms = calloc(na ? na : 1, sizeof *pw->F_rms);
    pw->v_rail = calloc(na ? na : 1, sizeof *pw->v_rail);
    pw->v_sleeper = calloc(na ? na : 1, sizeof *pw->v_sleeper);
    pw->nodes = nn;
    pw->x_along = malloc(nn * sizeof *pw->x_along);
    pw->v_along = calloc((na ? na : 1) * nn, sizeof *pw->v_along);
    u = malloc(tf_track_dofs(t) * sizeof *u);
    if (!pw->fc || !pw->W_ref || !pw->W || !pw->sigma || !pw->r_rms || !pw->F_rms ||
        !pw->v_rail || !pw->v_sleeper || !pw->x_along || !pw->v_along || !u) {
        rc = rv_fail(e, RV_EIO, "out of memory");
        goto done;
    }
    for (b = 0; b < na; b++) {
        double L;
        rv_err quiet;
        rv_err_clear(&quiet);
        if (all[b] / edge >= tf->f_min * (1 - 1e-9) && all[b] * edge <= tf->f_max * (1 + 1e-9) &&
            tf_rough_level(&rough, V / all[b], &L, &quiet) == RV_OK)
            pw->fc[pw->nb++] = all[b];
    }
    if (pw->nb == 0) {
        rc = rv_fail(e, RV_EINPUT, "no one-third-octave band of %g–%g Hz has a wavelength the "
                     "roughness spectrum covers at %g m/s (λ = V/f): widen "
                     "trackfreq.frequency or the roughness table", tf->f_min, tf->f_max, V);
        goto done;
    }
    if ((rc = tf_excitation_bands(&rough, V, pw->patch_radius, pw->fc, pw->nb, pw->r_rms, e)))
        goto done;
    sleeper_nodes_x(&p, pw->x_along);
    for (b = 0; b < pw->nb; b++) {
        double wref = 0.0, wrad = 0.0, f2 = 0.0, vr2 = 0.0, *va2 = pw->v_along + b * nn;
        const long nl = tf->lines_per_band;
        for (l = 0; l < nl; l++) {
            /* Evenly in log f across the band's edges. */
            const double f = pw->fc[b] * pow(10.0, 0.1 * ((l + 0.5) / (double)nl - 0.5));
            const double om = 2.0 * M_PI * f;
            double complex F;
            double Wr, W;
            tf_track_sleeper_modulus(t, tf_case_sleeper_modulus(t2, f));
            if ((rc = tf_track_response(t, f, load, u, e)))
                goto done;
            F = tf_contact_force(&wheel, f, u[tf_track_rail_w(t, load)]);
            for (j = 0; j < nn; j++) {
                const int d = tf_track_sleeper_w(t, j);
                v[j] = d >= 0 ? I * om * u[d] * F : 0.0;
                va2[j] += cabs(v[j]) * cabs(v[j]);
            }
            {
                const double v_rail = om * cabs(u[tf_track_rail_w(t, load)] * F);
                vr2 += v_rail * v_rail;
            }
            if ((rc = tf_sleeper_power(rad, pw->x_along, v, nn, p.antisymmetric ? -1 : 1, f,
                                       tf->air_density, tf->sound_speed, &Wr, &W, NULL, e)))
                goto done;
            wref += Wr;
            wrad += W;
            f2 += cabs(F) * cabs(F);
        }
        /* Per metre of roughness amplitude, averaged over the lines, times
           the band's amplitude² 2·r_b². */
        {
            const double amp2 = 2.0 * pw->r_rms[b] * pw->r_rms[b];
            pw->W_ref[b] = amp2 * wref / (double)nl;
            pw->W[b] = amp2 * wrad / (double)nl;
            pw->sigma[b] = pw->W_ref[b] > 0.0 ? pw->W[b] / pw->W_ref[b] : 0.0;
            pw->F_rms[b] = sqrt(0.5 * amp2 * f2 / (double)nl);
            pw->v_rail[b] = sqrt(0.5 * amp2 * vr2 / (double)nl);
            /* W_ref = ρcA<v²>: the base's space and time average. */
            pw->v_sleeper[b] = sqrt(pw->W_ref[b] / (tf->air_density * tf->sound_speed *
                                                    pw->area));
            for (j = 0; j < nn; j++)
                va2[j] = sqrt(0.5 * amp2 * va2[j] / (double)nl);
        }
        Lw[b] = 10.0 * log10(pw->W[b] / 1e-12);
        Lr[b] = 10.0 * log10(pw->W_ref[b] / 1e-12);
    }
    if ((rc = rv_a_weight_bands(pw->fc, Lw, pw->nb, NULL, &pw->Lw_A, e)) ||
        (rc = rv_a_weight_bands(pw->fc, Lr, pw->nb, NULL, &pw->Lw_ref_A, e)))
        goto done;
done:
    free(u);
    tf_track_free(&t);
    tf_radiator_free(&rad);
    if (rc)
        tf_power_free(pw);
    return rc;
}
