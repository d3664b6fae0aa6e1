#include "g2_run.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rv_fft.h"

/* The line load of the record at time t: (F(t) − F(0))·rails/spacing,
   linear between samples, the last value held after the record. */
static double line_load(const rv_load *l, double scale, double t, size_t *hint)
{
    size_t i = *hint;
    if (t <= l->t[0])
        return 0.0;
    if (t >= l->t[l->n - 1])
        return scale * (l->force[l->n - 1] - l->force[0]);
    while (i + 1 < l->n && l->t[i + 1] < t)
        i++;
    *hint = i;
    {
        double a = (t - l->t[i]) / (l->t[i + 1] - l->t[i]);
        return scale * ((1.0 - a) * l->force[i] + a * l->force[i + 1] - l->force[0]);
    }
}

int g2_load_shape(const rv_ground *c, rv_load *l, rv_err *e)
{
    const double tau = c->pulse_duration, dt = tau / 1000.0;
    double peak, *t, *f;
    size_t i, n;
    if (c->load_shape != RV_GROUND_SHAPE_PEAK_SCALED)
        return RV_OK;
    /* The rows' own peak (rv_load_read), not a resampled one's. */
    peak = l->h.peak_force_N;
    /* the pulse, then as long again at rest (the record's end is where
       the ground's window is measured from) */
    n = 2000 + 1;
    t = malloc(n * sizeof *t);
    f = malloc(n * sizeof *f);
    if (!t || !f) {
        free(t);
        free(f);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < n; i++) {
        double si = sin(M_PI * (double)i * dt / tau);
        t[i] = (double)i * dt;
        f[i] = i <= 1000 ? peak * si * si : 0.0;
    }
    f[1000] = 0.0;   /* sin(π) is 1e-16, not 0 */
    free(l->t);
    free(l->force);
    l->t = t;
    l->force = f;
    l->n = n;
    l->h.rows = (long)n;
    l->h.peak_force_N = peak;
    l->h.peak_time_s = 0.5 * tau;
    return RV_OK;
}

double g2_load_step(const rv_ground *c)
{
    double f = isnan(c->max_frequency) ? c->frequency_cap : c->max_frequency;
    return f > 0.0 && isfinite(f) ? 1.0 / (100.0 * f) : 0.0;
}

int g2_load_check(const rv_ground *c, const rv_load *l, const char *name, rv_err *e)
{
    const double scale = (double)c->rails / l->h.spacing_m;
    double big = 0.0, energy = 0.0;
    size_t k;
    for (k = 0; k < l->n; k++) {
        double q = scale * (l->force[k] - l->force[0]);
        big = fmax(big, fabs(q));
        if (k + 1 < l->n) {
            double d = scale * (l->force[k + 1] - l->force[k]);
            energy += d * d;
        }
    }
    /* The padded FFT of the rate (g2_setup_init) sums up to 8n times
       this energy; the velocities are far smaller than the load, but a
       load this size leaves them no headroom either. */
    energy *= 8.0 * (double)l->n;
    if (!isfinite(big) || !isfinite(energy))
        return rv_fail(e, RV_ENUM, "%s: the line load (F - F(0))*rails/spacing reaches %.3g "
                       "N/m and its spectrum's energy %.3g: beyond what double precision "
                       "carries through the ground model (the record's peak force is %.3g "
                       "N; is it scaled, or in another unit than N?)", name, big, energy,
                       l->h.peak_force_N);
    return RV_OK;
}

/* The first value of x[0..n) that is not finite, or n. */
static size_t first_bad(const double *x, size_t n)
{
    size_t k;
    for (k = 0; x && k < n; k++)
        if (!isfinite(x[k]))
            return k;
    return n;
}

int g2_result_check(const g2_setup *s, const g2_result *r, const rv_load *l, rv_err *e)
{
    const char *why = "the computation overflowed double precision or diverged";
    size_t j, k;
    if ((k = first_bad(s->q, s->n_steps)) < s->n_steps)
        return rv_fail(e, RV_ENUM, "the line load is %g N/m at t = %.6g s: %s (the load "
                       "record's peak force is %.3g N)", s->q[k], (double)k * s->dt, why,
                       l->h.peak_force_N);
    for (j = 0; j < r->n_rec; j++) {
        const double *v[2] = {r->vz + j * r->n, r->vx + j * r->n};
        const double per[5] = {r->ppv[j], r->ppv_z[j], r->ppv_x[j], r->f_dom[j], r->ar[j]};
        static const char *const what[5] = {"PPV", "vertical PPV", "horizontal PPV",
                                            "dominant frequency", "PPV ratio"};
        int c;
        for (c = 0; c < 2; c++)
            if ((k = first_bad(v[c], r->n)) < r->n)
                return rv_fail(e, RV_ENUM, "the %s velocity at the receiver at %g m is %g "
                               "at t = %.6g s: %s (the load record's peak force is %.3g N, "
                               "the line load's peak %.3g N/m)", c ? "horizontal" : "vertical",
                               r->x[j], v[c][k], (double)k * r->dt, why, l->h.peak_force_N,
                               s->q_peak);
        for (c = 0; c < 5; c++)
            if (!isfinite(per[c]))
                return rv_fail(e, RV_ENUM, "the %s at the receiver at %g m is %g: %s (the "
                               "load record's peak force is %.3g N)", what[c], r->x[j],
                               per[c], why, l->h.peak_force_N);
    }
    if ((k = first_bad(r->surface_ppv, r->n_surface)) < r->n_surface)
        return rv_fail(e, RV_ENUM, "the surface PPV at %g m is %g: %s (the load record's peak "
                       "force is %.3g N)", r->surface_x[k], r->surface_ppv[k], why,
                       l->h.peak_force_N);
    return RV_OK;
}

static void say(void (*warn)(void *, const char *), void *ctx, const char *msg)
{
    if (warn)
        warn(ctx, msg);
}

static int resolve_layers(const rv_ground *c, const rv_tree *t, const rv_load *load,
                          double depth, g2_setup *s, rv_err *e)
{
    size_t i;
    double top = 0.0;
    int rc;
    s->n_layers = c->layers.n;
    s->layers = malloc(s->n_layers * sizeof *s->layers);
    if (!s->layers)
        return rv_fail(e, RV_EIO, "out of memory");
    s->support_k = load && load->h.support_k_N_m > 0.0 ? load->h.support_k_N_m
                                                       : c->support_k;
    s->subgrade = rv_ground_subgrade_layer(c);
    if ((rc = rv_ground_resolve_layers(c, t, s->support_k, depth, s->layers, &s->subgrade_E,
                                       &s->subgrade_Is, e)))
        return rc;
    for (i = 0; i < s->n_layers; i++)
        if (!isnan(s->layers[i].thickness))
            top += s->layers[i].thickness;
    if (top >= depth)
        return rv_case_fail_at(t, "ground.depth", e, "the layers (%g m) do not "
                               "fit in the model's depth (%g m)", top, depth);
    return RV_OK;
}

static double slowest_shear(const rv_layer *l, size_t n)
{
    size_t i;
    double cs = HUGE_VAL;
    for (i = 0; i < n; i++) {
        double v = rv_layer_cs(&l[i]);
        if (v < cs)
            cs = v;
    }
    return cs;
}

int g2_memory_limit(double *bytes, const char **what, rv_err *e)
{
    const char *v = getenv("RAILVIB_MEMORY_LIMIT");
    if (v && *v) {
        char *end;
        double x;
        errno = 0;
        x = strtod(v, &end);
        switch (*end) {
        case 'k': x *= 1e3; end++; break;
        case 'M': x *= 1e6; end++; break;
        case 'G': x *= 1e9; end++; break;
        case 'T': x *= 1e12; end++; break;
        default: break;
        }
        if (*end == 'B')
            end++;
        if (end == v || *end != '\0' || errno || !(x > 0.0) || !isfinite(x))
            return rv_fail(e, RV_EUSAGE, "RAILVIB_MEMORY_LIMIT = \"%s\": expected "
                           "bytes, e.g. 8G or 500M", v);
        *bytes = x;
        *what = "RAILVIB_MEMORY_LIMIT";
        return RV_OK;
    }
    {
        long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
        /* Unknown (sysconf failed): no limit but the DOF count's. */
        *bytes = pages > 0 && size > 0 ? (double)pages * (double)size : HUGE_VAL;
        *what = "physical memory";
    }
    return RV_OK;
}

double g2_model_memory(double n_elements, int order, double n_dof, int scheme)
{
    /* Per element the dense element matrix of nd = 2(p+1)² DOFs goes into
       two triplet lists (K, Kβ: 16 bytes an entry) and two compressed
       matrices (12): 44 bytes per entry, measured.  The implicit scheme's
       Newmark matrix and Cholesky factor (CHOLMOD, nested dissection) add
       about 48 bytes per N·log2 N for order 2 and above, 100 for order 1
       (a sparser matrix fills more for its size).  DOF vectors: 16 of
       them, 8 bytes each; the program itself ≈ 8 MB. */
    double nd = 2.0 * (order + 1) * (order + 1);
    double b = 44.0 * n_elements * nd * nd + 128.0 * n_dof + 8.4e6;
    if (scheme != G2_SCHEME_EXPLICIT && n_dof > 1.0)
        b += (order == 1 ? 100.0 : 48.0) * n_dof * log2(n_dof);
    return b;
}

static const char *layer_what(const rv_layer *l, size_t i, char *buf, size_t size)
{
    if (l->name[0])
        snprintf(buf, size, "layer %zu \"%s\"", i, l->name);
    else
        snprintf(buf, size, "layer %zu", i);
    return buf;
}

/* Index of the slowest layer (the one that sets the element size). */
static size_t slowest_layer(const rv_layer *l, size_t n)
{
    size_t i, best = 0;
    for (i = 1; i < n; i++)
        if (rv_layer_cs(&l[i]) < rv_layer_cs(&l[best]))
            best = i;
    return best;
}

/*
 * The mesh's size before it is built: refuse one beyond the int DOF
 * numbering or the memory limit, naming the key that made it so large —
 * a user's element size, a user's section, a user's frequency, or else
 * the slowest layer, whose shear wave sets the element size (a modulus in
 * the wrong unit makes it absurdly small).
 */
static int check_mesh_size(const rv_ground *c, const rv_tree *t, g2_setup *s,
                           double cs, rv_err *e)
{
    double nex, nez, nx, nz, auto_w, gb, lim_gb;
    size_t slow = slowest_layer(s->layers, s->n_layers);
    char key[96], lw[RV_CASE_STRING + 32], why[512];
    int rc;
    if ((rc = g2_memory_limit(&s->mem_limit, &s->mem_limit_what, e)))
        return rc;
    g2_mesh_count(s->layers, s->n_layers, &s->mesh, &nex, &nez);
    nx = nex * c->order + 1.0;
    nz = nez * c->order + 1.0;
    s->n_elements = nex * nez;
    s->n_dof = 2.0 * nx * nz;
    s->mem_model = g2_model_memory(s->n_elements, (int)c->order, s->n_dof, c->scheme);
    if (s->n_dof <= (double)(INT_MAX / 4) && s->mem_model <= s->mem_limit)
        return RV_OK;
    layer_what(&s->layers[slow], slow, lw, sizeof lw);
    auto_w = c->receivers.v[c->receivers.n - 1] + G2_AUTO_SIDE;
    if (!isnan(c->mesh_size)) {
        snprintf(key, sizeof key, "ground.mesh.size");
        snprintf(why, sizeof why, "elements of %g m are smaller than the %.3g m "
                 "%s (c_s %.4g m/s) needs at %.4g Hz: give a larger size or auto",
                 s->h, (double)c->order * cs / (s->f_max * c->points_per_wavelength),
                 lw, cs, s->f_max);
    } else if ((!isnan(c->width) || !isnan(c->depth)) &&
               s->mesh.width * s->mesh.depth > 4.0 * auto_w * auto_w) {
        snprintf(key, sizeof key, isnan(c->width) ? "ground.depth" : "ground.width");
        snprintf(why, sizeof why, "a section %g m wide and %g m deep in elements of "
                 "%.3g m (%s, c_s %.4g m/s, at %.4g Hz): the receivers need "
                 "%g m (auto: the farthest receiver + 30 m)", s->mesh.width,
                 s->mesh.depth, s->h, lw, cs, s->f_max, auto_w);
    } else if (!isnan(c->max_frequency)) {
        snprintf(key, sizeof key, "ground.mesh.max_frequency");
        snprintf(why, sizeof why, "resolving %g Hz in %s (c_s %.4g m/s) needs "
                 "elements of %.3g m: lower the frequency or give auto",
                 s->f_max, lw, cs, s->h);
    } else if (cs >= 30.0) {
        /* Plausible soils and an automatic section: the run is simply
           larger than the machine (or the stated limit). */
        snprintf(key, sizeof key, "ground.receivers");
        snprintf(why, sizeof why, "the section (%g m: the farthest receiver + 30 m) "
                 "in elements of %.3g m (%s, c_s %.4g m/s, at %.4g Hz) is too large "
                 "here: lower ground.mesh.frequency_cap or the farthest receiver, or "
                 "set RAILVIB_MEMORY_LIMIT if the machine has more", s->mesh.width,
                 s->h, lw, cs, s->f_max);
    } else if (s->layers[slow].E == s->subgrade_E && s->subgrade >= 0 &&
               (size_t)s->subgrade == slow) {
        snprintf(key, sizeof key, "track.support.k");
        snprintf(why, sizeof why, "the support stiffness %g N/m gives %s the "
                 "modulus %.4g Pa, c_s %.4g m/s, and elements of %.3g m at %.4g Hz: "
                 "is the stiffness in N/m (e.g. 50 MN/m)?", s->support_k, lw,
                 s->layers[slow].E, cs, s->h, s->f_max);
    } else {
        snprintf(key, sizeof key, "ground.layers.%zu.E", slow);
        snprintf(why, sizeof why, "%s, E = %g Pa, has c_s %.4g m/s, which sets "
                 "elements of %.3g m at %.4g Hz: is E in Pa (soils have 10 MPa "
                 "to 1 GPa, e.g. 94.4 MPa)?", lw, s->layers[slow].E, cs, s->h,
                 s->f_max);
    }
    gb = s->mem_model / 1e9;
    lim_gb = s->mem_limit / 1e9;
    if (s->n_dof > (double)(INT_MAX / 4))
        return rv_case_fail_at(t, key, e, "the mesh would have %.3g elements and "
                               "%.3g DOFs, beyond the %d DOFs ground2d can number; "
                               "%s", s->n_elements, s->n_dof, INT_MAX / 4, why);
    return rv_case_fail_at(t, key, e, "the mesh would have %.3g elements and %.3g "
                           "DOFs, an estimated %.3g GB, more than the %.3g GB of %s; "
                           "%s", s->n_elements, s->n_dof, gb, lim_gb,
                           s->mem_limit_what, why);
}

/* The share of x's spectral energy above f (x sampled at dt). */
static int share_above(const double *x, size_t n, double dt, double f, double *share,
                       rv_err *e)
{
    size_t m = rv_fft_size(4 * n), k;
    double *re = calloc(m, sizeof *re), *im = calloc(m, sizeof *im);
    double total = 0.0, above = 0.0;
    if (!re || !im) {
        free(re);
        free(im);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    memcpy(re, x, n * sizeof *re);
    rv_fft(re, im, m, 0);
    for (k = 1; k <= m / 2; k++) {
        double a = re[k] * re[k] + im[k] * im[k];
        total += a;
        if ((double)k / ((double)m * dt) > f)
            above += a;
    }
    *share = total > 0.0 ? above / total : 0.0;
    free(re);
    free(im);
    return RV_OK;
}

int g2_setup_init(const rv_ground *c, const rv_tree *t, const rv_load *load,
                  void (*warn)(void *, const char *), void *ctx, g2_setup *s,
                  rv_err *e)
{
    double xmax = c->receivers.v[c->receivers.n - 1], cs, scale, f_dom, dur;
    char msg[512];
    size_t k;
    int rc;
    memset(s, 0, sizeof *s);
    /* 30 m beyond the farthest receiver: the side's dashpots reflect part
       of the Rayleigh wave, which at 15 m came back to a receiver at 10 m
       within 0.3 s (3.3 % L2 on Lamb's problem); the bottom reflects body
       waves only, weaker at the surface, so 15 m below suffices there. */
    s->mesh.width = isnan(c->width) ? xmax + G2_AUTO_SIDE : c->width;
    s->mesh.depth = isnan(c->depth) ? xmax + G2_AUTO_BOTTOM : c->depth;
    /* On the edge, a receiver would sit on the absorbing dashpots. */
    if (xmax >= s->mesh.width)
        return rv_case_fail_at(t, "ground.receivers", e, "a receiver at %g m "
                               "lies outside the model or on its absorbing edge "
                               "(ground.width = %g m)", xmax, s->mesh.width);
    if ((rc = resolve_layers(c, t, load, s->mesh.depth, s, e)))
        return rc;
    cs = slowest_shear(s->layers, s->n_layers);
    scale = (double)c->rails / load->h.spacing_m;
    /* The frequency to resolve: where the spectrum of the load's rate of
       change holds ground.mesh.energy_share of its energy (velocities weight a load's
       frequencies by f, so the rate, not the load, sets what matters). */
    {
        double *q0 = malloc(load->n * sizeof *q0);
        if (!q0)
            return rv_fail(e, RV_EIO, "out of memory");
        for (k = 0; k + 1 < load->n; k++)
            q0[k] = scale * (load->force[k + 1] - load->force[k]);
        q0[load->n - 1] = 0.0;
        double dt_l = (load->t[load->n - 1] - load->t[0]) / (double)(load->n - 1);
        rc = rv_spectrum_stats(q0, load->n, dt_l, c->energy_share, &f_dom, &s->f_max, e);
        /* A cap that cuts what the energy share asks for is said, with
           the share it cuts (the mesh and time step do not carry it). */
        if (rc == RV_OK && s->f_max > c->frequency_cap && isnan(c->max_frequency)) {
            double cut = 0.0;
            rc = share_above(q0, load->n, dt_l, c->frequency_cap, &cut, e);
            if (rc == RV_OK) {
                snprintf(msg, sizeof msg, "%.2g %% of the load's rate energy lies "
                         "above ground.mesh.frequency_cap %g Hz and is cut (the "
                         "energy share %g is reached at %.4g Hz): raise the cap or "
                         "set ground.mesh.max_frequency to resolve it (the cost "
                         "grows as the frequency cubed)", 100.0 * cut,
                         c->frequency_cap, c->energy_share, s->f_max);
                say(warn, ctx, msg);
            }
        }
        free(q0);
        if (rc)
            return rc;
    }
    if (s->f_max > c->frequency_cap)
        s->f_max = c->frequency_cap;
    if (!isnan(c->max_frequency))
        s->f_max = c->max_frequency;
    s->h = isnan(c->mesh_size) ? (double)c->order * cs / (s->f_max * c->points_per_wavelength)
                               : c->mesh_size;
    s->ppw = (double)c->order * cs / (s->f_max * s->h);
    if (s->ppw < c->points_per_wavelength * (1.0 - 1e-9)) {
        /* Rounded down (floor at 0.01), so that a refused value never reads
           as the one wanted. */
        snprintf(msg, sizeof msg, "ground.mesh.size = %g m gives %.2f grid points "
                 "per shortest shear wavelength (c_s %.0f m/s at %.0f Hz); %.0f "
                 "are wanted: use at most %.3g m", s->h, floor(100.0 * s->ppw) / 100.0,
                 cs, s->f_max,
                 c->points_per_wavelength,
                 (double)c->order * cs / (s->f_max * c->points_per_wavelength));
        say(warn, ctx, msg);
    }
    s->mesh.h = s->h;
    s->mesh.order = (int)c->order;
    s->mesh.boundary = c->boundary;
    s->mesh.footprint = c->footprint;
    s->mesh.footprint_half = 0.5 * c->sleeper_length;
    s->mesh.f1 = c->f1;
    s->mesh.f2 = c->f2;
    s->mesh.linear_solver = c->linear_solver;
    dur = load->t[load->n - 1] + xmax / cs + 0.2;
    s->duration = isnan(c->duration) ? dur : c->duration;
    /* A user's time step against the frequency the mesh resolves: below
       two steps per period the sampled load aliases (refused), below
       ground.steps_per_period the Newmark scheme's period error grows
       (said). */
    if (!isnan(c->dt)) {
        double per = 1.0 / (c->dt * s->f_max), want = 1.0 / (c->steps_per_period * s->f_max);
        if (per < 2.0)
            return rv_case_fail_at(t, "ground.dt", e, "%g s gives %.3g steps per "
                                   "period of ground.mesh.max_frequency %.4g Hz: the "
                                   "load's frequencies above %.3g Hz alias and the "
                                   "velocities are wrong; use at most %.3g s (%g "
                                   "steps per period, as auto gives)", c->dt, per,
                                   s->f_max, 0.5 / c->dt, want, c->steps_per_period);
        if (c->dt > want * (1.0 + 1e-9)) {
            snprintf(msg, sizeof msg, "ground.dt = %g s gives %.2f steps per period "
                     "of ground.mesh.max_frequency %.4g Hz; %g are wanted (Newmark's "
                     "period error grows as 1/steps²): use at most %.3g s or auto",
                     c->dt, floor(100.0 * per) / 100.0, s->f_max, c->steps_per_period,
                     want);
            say(warn, ctx, msg);
        }
    }
    return check_mesh_size(c, t, s, cs, e);
}

/*
 * The step count and the histories' memory, before they are allocated:
 * the load, two components per receiver, and with surface_history two per
 * surface node; with the model's estimate against the limit.  t (may be
 * NULL: no place in the file) locates the key.
 */
static int check_steps(const rv_ground *c, const rv_tree *t, const g2_setup *s,
                       rv_err *e)
{
    double steps = ceil(s->duration / s->dt - 1e-9) + 1.0, nodes, mem;
    const char *key = !isnan(c->dt) ? "ground.dt"
                      : !isnan(c->duration) ? "ground.duration"
                      : c->scheme == G2_SCHEME_EXPLICIT ? "ground.scheme"
                                                        : "ground.steps_per_period";
    char msg[RV_ERR_MSG];
    nodes = (double)c->receivers.n +
            (s->surface_history ? (double)c->order * sqrt(s->n_elements) + 1.0 : 0.0);
    mem = (s->mem_model > 0.0 ? s->mem_model : 0.0) + 8.0 * steps * (1.0 + 2.0 * nodes);
    if (!(steps <= G2_MAX_STEPS))
        snprintf(msg, sizeof msg, "steps of %.3g s over %.4g s are %.3g steps, more "
                 "than the %.0e a run may take (a step that small resolves nothing "
                 "the load has)", s->dt, s->duration, steps, G2_MAX_STEPS);
    else if (s->mem_limit > 0.0 && mem > s->mem_limit)
        snprintf(msg, sizeof msg, "%.3g steps of %.3g s over %.4g s need an "
                 "estimated %.3g GB with the model, more than the %.3g GB of %s",
                 steps, s->dt, s->duration, mem / 1e9, s->mem_limit / 1e9,
                 s->mem_limit_what);
    else
        return RV_OK;
    if (t)
        return rv_case_fail_at(t, key, e, "%s", msg);
    return rv_fail(e, RV_EINPUT, "%s: %s", key, msg);
}

/* Sample the load once the time step is known (needs the model). */
int g2_setup_sample(const rv_ground *c, const rv_load *load, g2_setup *s, rv_err *e)
{
    size_t k, hint = 0;
    double scale = (double)c->rails / load->h.spacing_m;
    double steps = ceil(s->duration / s->dt - 1e-9) + 1.0;
    int rc;
    if ((rc = check_steps(c, NULL, s, e)))
        return rc;
    s->n_steps = (size_t)steps;
    s->q = malloc(s->n_steps * sizeof *s->q);
    if (!s->q)
        return rv_fail(e, RV_EIO, "out of memory");
    s->q_peak = 0.0;
    for (k = 0; k < s->n_steps; k++) {
        s->q[k] = line_load(load, scale, (double)k * s->dt + load->t[0], &hint);
        if (fabs(s->q[k]) > fabs(s->q_peak))
            s->q_peak = s->q[k];
    }
    return RV_OK;
}

int g2_setup_time(const rv_ground *c, const rv_tree *t, const rv_load *load,
                  const g2_model *m, g2_setup *s, rv_err *e)
{
    double limit = c->scheme == G2_SCHEME_EXPLICIT
                       ? c->cfl * m->dt_stable
                       : 1.0 / (c->steps_per_period * s->f_max);
    if (c->scheme == G2_SCHEME_EXPLICIT && !isnan(c->dt) && c->dt > m->dt_stable)
        return rv_case_fail_at(t, "ground.dt", e, "%g s exceeds the explicit "
                               "stability limit of this mesh (%.3g s)", c->dt,
                               m->dt_stable);
    int rc;
    s->dt = isnan(c->dt) ? limit : c->dt;
    if ((rc = check_steps(c, t, s, e)))
        return rc;
    return g2_setup_sample(c, load, s, e);
}

void g2_setup_free(g2_setup *s)
{
    if (!s)
        return;
    free(s->layers);
    free(s->q);
    memset(s, 0, sizeof *s);
}

void g2_result_free(g2_result *r)
{
    if (!r)
        return;
    free(r->x);
    free(r->vz);
    free(r->vx);
    free(r->ppv);
    free(r->ppv_z);
    free(r->ppv_x);
    free(r->f_dom);
    free(r->ar);
    free(r->surface_ppv);
    free(r->surface_x);
    memset(r, 0, sizeof *r);
}

/* Allocate the result's arrays for n_rec receivers and n steps. */
int g2_result_alloc(const rv_ground *c, const g2_setup *s, const g2_model *m,
                    int want_surface, g2_result *r, rv_err *e)
{
    size_t j, nr = c->receivers.n, n = s->n_steps;
    memset(r, 0, sizeof *r);
    r->n_rec = nr;
    r->n = n;
    r->dt = s->dt;
    r->x = malloc(nr * sizeof *r->x);
    r->vz = malloc(nr * n * sizeof *r->vz);
    r->vx = malloc(nr * n * sizeof *r->vx);
    r->ppv = calloc(nr, sizeof *r->ppv);
    r->ppv_z = calloc(nr, sizeof *r->ppv_z);
    r->ppv_x = calloc(nr, sizeof *r->ppv_x);
    r->f_dom = calloc(nr, sizeof *r->f_dom);
    r->ar = calloc(nr, sizeof *r->ar);
    if (want_surface) {
        r->n_surface = (size_t)m->nx;
        r->surface_ppv = calloc(r->n_surface, sizeof *r->surface_ppv);
        r->surface_x = malloc(r->n_surface * sizeof *r->surface_x);
    }
    if (!r->x || !r->vz || !r->vx || !r->ppv || !r->ppv_z || !r->ppv_x ||
        !r->f_dom || !r->ar || (want_surface && (!r->surface_ppv || !r->surface_x))) {
        g2_result_free(r);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (j = 0; j < nr; j++)
        r->x[j] = c->receivers.v[j];
    for (j = 0; j < r->n_surface; j++)
        r->surface_x[j] = m->xn[j];
    return RV_OK;
}

/* PPV, components, dominant frequency and attenuation ratio per receiver
   from the velocity histories. */
int g2_result_finish(g2_result *r, rv_err *e)
{
    size_t j, k, n = r->n;
    int rc = RV_OK;
    for (j = 0; j < r->n_rec && rc == RV_OK; j++) {
        const double *vz = r->vz + j * n, *vx = r->vx + j * n;
        for (k = 0; k < n; k++) {
            double mag = sqrt(vz[k] * vz[k] + vx[k] * vx[k]);
            if (mag > r->ppv[j])
                r->ppv[j] = mag;
            if (fabs(vz[k]) > r->ppv_z[j])
                r->ppv_z[j] = fabs(vz[k]);
            if (fabs(vx[k]) > r->ppv_x[j])
                r->ppv_x[j] = fabs(vx[k]);
        }
        rc = rv_spectrum_stats(vz, n, r->dt, 0.999, &r->f_dom[j], NULL, e);
    }
    for (j = 0; j < r->n_rec && rc == RV_OK; j++)
        r->ar[j] = r->ppv[0] > 0.0 ? r->ppv[j] / r->ppv[0] : 0.0;
    return rc;
}

int g2_receivers_locate(const rv_ground *c, const g2_model *m, g2_receiver **rec,
                        rv_err *e)
{
    size_t j;
    int rc = RV_OK;
    *rec = calloc(c->receivers.n, sizeof **rec);
    if (!*rec)
        return rv_fail(e, RV_EIO, "out of memory");
    for (j = 0; j < c->receivers.n && rc == RV_OK; j++)
        rc = g2_receiver_at(m, c->receivers.v[j], &(*rec)[j], e);
    if (rc != RV_OK) {
        free(*rec);
        *rec = NULL;
    }
    return rc;
}

int g2_run(const rv_ground *c, const g2_setup *s, const g2_model *m, int progress,
           int want_surface, g2_result *r, rv_err *e)
{
    g2_receiver *rec = NULL;
    g2_probe p;
    int rc;
    if ((rc = g2_result_alloc(c, s, m, want_surface, r, e)))
        return rc;
    if ((rc = g2_receivers_locate(c, m, &rec, e)) == RV_OK) {
        memset(&p, 0, sizeof p);
        p.rec = rec;
        p.n_rec = r->n_rec;
        p.vz = r->vz;
        p.vx = r->vx;
        p.surface_ppv = r->surface_ppv;
        rc = g2_model_run(m, c->scheme, s->dt, s->n_steps, s->q, &p, progress, e);
    }
    if (rc == RV_OK)
        rc = g2_result_finish(r, e);
    free(rec);
    if (rc != RV_OK)
        g2_result_free(r);
    return rc;
}
