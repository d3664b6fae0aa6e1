#include "t2_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void t2_rail_shape(const t2_model *m, double x, int dof[4], double N[4])
{
    int e = (int)floor(x / m->Le);
    double xi, L = m->Le;
    if (e < 0)
        e = 0;
    if (e > m->n_elems - 1)
        e = m->n_elems - 1;
    xi = (x - e * L) / L;
    dof[0] = 2 * e;
    dof[1] = 2 * e + 1;
    dof[2] = 2 * e + 2;
    dof[3] = 2 * e + 3;
    t2_beam_shape(&m->beam, xi, N);
}

int t2_sleeper_dof(const t2_model *m, int j, int node, int comp)
{
    const int ne = m->sleeper_elems;
    int local;
    if (ne == 0 || (node == m->seat_node && comp == 0))
        return comp == 0 ? m->sleeper0 + j : -1;
    if (comp == 1 && node == 0)
        return -1;
    local = comp == 0 ? (node < m->seat_node ? node : node - 1) : ne + node - 1;
    return m->sleeper_extra0 + 2 * ne * j + local;
}

int t2_support_point(const t2_model *m, int j, int p, int dof[2], double w[2])
{
    dof[0] = t2_sleeper_dof(m, j, p, 0);
    w[0] = 1.0;
    if (m->ballast0 < 0)
        return 1;
    dof[1] = t2_dof_ballast(m, j);
    w[1] = -1.0;
    return 2;
}

double t2_support_point_force(const t2_model *m, int j, int p, const double *u,
                              const double *v)
{
    int dof[2], k;
    double w[2], q = 0.0, qd = 0.0;
    const int nd = t2_support_point(m, j, p, dof, w);
    for (k = 0; k < nd; k++) {
        q += w[k] * u[dof[k]];
        qd += w[k] * v[dof[k]];
    }
    return m->bed_share[p] * (m->c->support_k * q + m->c->support_c * qd);
}

double t2_support_linear_force(const t2_model *m, int j, const double *u, const double *v)
{
    double F = 0.0;
    int p;
    for (p = 0; p < m->bed_points; p++)
        F += t2_support_point_force(m, j, p, u, v);
    return F;
}

double t2_rail_deflection(const t2_model *m, const double *u, double x)
{
    int dof[4], k;
    double N[4], w = 0.0;
    t2_rail_shape(m, x, dof, N);
    for (k = 0; k < 4; k++)
        w += N[k] * u[dof[k]];
    return w;
}

/* Add a spring (k into K) and dashpot (c into C) on e = Σ w_a u_idx[a]. */
static int add_link(rv_triplets *K, rv_triplets *C, int n, const int *idx,
                    const double *w, double k, double c, rv_err *e)
{
    int rc = rv_triplets_add_outer(K, n, idx, w, k, e);
    if (rc == RV_OK && C)
        rc = rv_triplets_add_outer(C, n, idx, w, c, e);
    return rc;
}

void t2_sleeper_section(const t2_case *c, double x, double *A, double *I)
{
    /* The height varies linearly from the centre to the rail seat, then
       stays. */
    double h = x >= c->sleeper_seat
                   ? c->sleeper_height
                   : c->sleeper_height_centre +
                         (c->sleeper_height - c->sleeper_height_centre) * x / c->sleeper_seat;
    /* A trapezoid of base b and top t = 2w − b (w the mean width): area
       w·h, second moment about its centroid h³(b² + 4bt + t²)/(36(b + t)),
       w·h³/12 for a rectangle (b = t = w: the same bytes as before). */
    const double w = c->sleeper_width, b = c->sleeper_base_width;
    *A = w * h;
    if (b == w) {
        *I = w * h * h * h / 12.0;
    } else {
        const double t = 2.0 * w - b;
        *I = h * h * h * (b * b + 4.0 * b * t + t * t) / (36.0 * (b + t));
    }
}

int t2_sleeper_nodes(const t2_case *c, double *x)
{
    const double half = 0.5 * c->sleeper_length, xs = c->sleeper_seat;
    const int ne = (int)c->sleeper_elements;
    int e1 = (int)floor(ne * xs / half + 0.5), p;
    if (e1 < 1)
        e1 = 1;
    if (e1 > ne - 1)
        e1 = ne - 1;
    for (p = 0; p <= ne; p++)
        x[p] = p <= e1 ? xs * p / e1 : xs + (half - xs) * (p - e1) / (ne - e1);
    return e1;
}

double t2_sleeper_mass(const t2_model *m)
{
    double mass = 0.0, A, I;
    int el;
    if (m->sleeper_elems == 0)
        return m->c->sleeper_mass;
    for (el = 0; el < m->sleeper_elems; el++) {
        t2_sleeper_section(m->c, 0.5 * (m->bed_x[el] + m->bed_x[el + 1]), &A, &I);
        mass += m->c->sleeper_density * A * (m->bed_x[el + 1] - m->bed_x[el]);
    }
    return mass;
}

/*
 * Beam sleeper j: its elements into K (at the static modulus), M, C (an
 * elastic material's loss factor as stiffness-proportional damping) and
 * K_unit (E = 1), its weight into f.  Each element takes the section at its
 * middle.
 */
static int assemble_beam_sleeper(const t2_model *m, int j, rv_triplets *K,
                                 rv_triplets *M, rv_triplets *C, rv_triplets *Ku,
                                 double *f, rv_err *e)
{
    const t2_case *c = m->c;
    const double beta = c->sleeper_material == T2_MATERIAL_ELASTIC
                            ? c->sleeper_loss / (2.0 * M_PI * c->sleeper_loss_frequency)
                            : 0.0;
    int el, a, b, rc;
    for (el = 0; el < m->sleeper_elems; el++) {
        const double x0 = m->bed_x[el], x1 = m->bed_x[el + 1];
        double A, I, ke[4][4], me[4][4], fe[4];
        int d[4];
        t2_beam bm;
        t2_sleeper_section(c, 0.5 * (x0 + x1), &A, &I);
        /* Unit modulus: K scales with E, φ does not. */
        t2_beam_init(&bm, T2_RAIL_TIMOSHENKO, I,
                     c->sleeper_shear_coef * A / (2.0 * (1.0 + c->sleeper_poisson)),
                     c->sleeper_density * A, c->sleeper_density * I, x1 - x0);
        t2_beam_matrices(&bm, ke, me);
        t2_beam_uniform_load(&bm, c->sleeper_density * A * c->gravity, fe);
        d[0] = t2_sleeper_dof(m, j, el, 0);
        d[1] = t2_sleeper_dof(m, j, el, 1);
        d[2] = t2_sleeper_dof(m, j, el + 1, 0);
        d[3] = t2_sleeper_dof(m, j, el + 1, 1);
        for (a = 0; a < 4; a++) {
            if (d[a] < 0)
                continue;
            f[d[a]] += fe[a];
            for (b = 0; b < 4; b++) {
                if (d[b] < 0)
                    continue;
                if ((rc = rv_triplets_add(K, d[a], d[b], m->sleeper_E * ke[a][b], e)) ||
                    (rc = rv_triplets_add(M, d[a], d[b], me[a][b], e)) ||
                    (rc = rv_triplets_add(Ku, d[a], d[b], ke[a][b], e)) ||
                    (beta > 0.0 &&
                     (rc = rv_triplets_add(C, d[a], d[b], beta * m->sleeper_E * ke[a][b], e))))
                    return rc;
            }
        }
    }
    return RV_OK;
}

static int assemble_track(const t2_model *m, rv_triplets *K, rv_triplets *M,
                          rv_triplets *C, rv_triplets *Ku, double *f, rv_err *e)
{
    const t2_case *c = m->c;
    double ke[4][4], me[4][4], fe[4];
    int el, a, b, j, p, rc;
    const double g = c->gravity;
    t2_beam_matrices(&m->beam, ke, me);
    t2_beam_uniform_load(&m->beam, c->rail_mass * g, fe);
    for (el = 0; el < m->n_elems; el++) {
        int d = 2 * el;
        for (a = 0; a < 4; a++) {
            for (b = 0; b < 4; b++) {
                if ((rc = rv_triplets_add(K, d + a, d + b, ke[a][b], e)) ||
                    (rc = rv_triplets_add(M, d + a, d + b, me[a][b], e)) ||
                    (rc = rv_triplets_add(C, d + a, d + b,
                                          c->rail_alpha * me[a][b] +
                                              c->rail_beta * ke[a][b], e)))
                    return rc;
            }
            f[d + a] += fe[a];
        }
    }
    for (j = 0; j < (int)c->sleepers; j++) {
        int s = t2_dof_sleeper(m, j), sd[2], nd;
        int idx[2] = {t2_dof_w(t2_sleeper_node(m, j)), s};
        const double w[2] = {-1.0, 1.0};
        double sw[2];
        if ((rc = add_link(K, C, 2, idx, w, c->fastener_k, c->fastener_c, e)))
            return rc;
        if (m->sleeper_elems == 0) {
            if ((rc = rv_triplets_add(M, s, s, c->sleeper_mass, e)))
                return rc;
            f[s] += c->sleeper_mass * g;
        } else if ((rc = assemble_beam_sleeper(m, j, K, M, C, Ku, f, e))) {
            return rc;
        }
        for (p = 0; p < m->bed_points && m->void_gap[j] < 0.0; p++) {
            nd = t2_support_point(m, j, p, sd, sw);
            if ((rc = add_link(K, C, nd, sd, sw, m->bed_share[p] * c->support_k,
                               m->bed_share[p] * c->support_c, e)))
                return rc;
        }
        if (m->ballast0 >= 0) {
            /* The ballast mass on the subgrade, and the shear coupling to
               the next one (interlocking of the ballast particles). */
            int b0 = t2_dof_ballast(m, j);
            if ((rc = rv_triplets_add(M, b0, b0, c->ballast_mass, e)) ||
                (rc = add_link(K, C, 1, &b0, (const double[]){1.0}, c->ballast_k,
                               c->ballast_c, e)))
                return rc;
            f[b0] += c->ballast_mass * g;
            if (j + 1 < (int)c->sleepers) {
                const int pair[2] = {b0, b0 + 1};
                if ((rc = add_link(K, C, 2, pair, w, c->ballast_shear_k,
                                   c->ballast_shear_c, e)))
                    return rc;
            }
        }
    }
    return RV_OK;
}

/*
 * Wheelsets: per wheel the wheelset mass (half the wheelset) on the tread
 * through k_w, c_w; the tread rides on the contact.  The rest of the
 * vehicle is the constant force that makes the wheel load vehicle.axle_load:
 * the primary suspension filters the vehicle's motion from the impacts.
 */
static int assemble_wheelsets(const t2_model *m, rv_triplets *K, rv_triplets *M,
                              rv_triplets *C, double *f, rv_err *e)
{
    const t2_case *c = m->c;
    const double g = c->gravity, Mw = 0.5 * c->wheelset_mass, mw = c->tread_mass;
    int k, rc;
    for (k = 0; k < m->n_wheels; k++) {
        const int big = m->vehicle0 + k, tread = t2_dof_wheel(m, k);
        const int idx[2] = {big, tread};
        const double w[2] = {1.0, -1.0};
        if ((rc = rv_triplets_add(M, big, big, Mw, e)) ||
            (rc = rv_triplets_add(M, tread, tread, mw, e)) ||
            (rc = add_link(K, C, 2, idx, w, c->tread_k, c->tread_c, e)))
            return rc;
        f[big] += m->wheel_load[k] - mw * g;  /* its weight and the vehicle's share */
        f[tread] += mw * g;
    }
    return RV_OK;
}

/*
 * The half vehicle: car body on two secondary springs (one per bogie side),
 * each bogie on two primary springs (one per axle box of this rail).
 */
static int assemble_vehicle(const t2_model *m, rv_triplets *K, rv_triplets *M,
                            rv_triplets *C, double *f, rv_err *e)
{
    const t2_case *c = m->c;
    const int v = m->vehicle0;
    const double Lc = 0.5 * c->bogie_spacing, Lt = 0.5 * c->axle_spacing;
    const double g = c->gravity;
    const double mass[T2_VEHICLE_DOFS] = {
        0.5 * c->body_mass,     0.5 * c->body_inertia, 0.5 * c->bogie_mass,
        0.5 * c->bogie_inertia, 0.5 * c->bogie_mass,   0.5 * c->bogie_inertia,
        0.5 * c->wheelset_mass, 0.5 * c->wheelset_mass, 0.5 * c->wheelset_mass,
        0.5 * c->wheelset_mass};
    int i, rc;
    for (i = 0; i < T2_VEHICLE_DOFS; i++) {
        if ((rc = rv_triplets_add(M, v + i, v + i, mass[i], e)))
            return rc;
        if (i != 1 && i != 3 && i != 5)
            f[v + i] += mass[i] * g;   /* pitch DOFs carry no weight */
    }
    for (i = 0; i < 2; i++) {          /* secondary: bogie i under the body */
        const double a = i == 0 ? Lc : -Lc;
        const int idx[3] = {v + 2 + 2 * i, v, v + 1};
        const double w[3] = {1.0, -1.0, -a};
        if ((rc = add_link(K, C, 3, idx, w, c->secondary_k, c->secondary_c, e)))
            return rc;
    }
    for (i = 0; i < 4; i++) {          /* primary: wheel i under its bogie */
        const int bogie = i / 2;
        const double a = (i % 2 == 0) ? Lt : -Lt;
        const int idx[3] = {v + 6 + i, v + 2 + 2 * bogie, v + 3 + 2 * bogie};
        const double w[3] = {1.0, -1.0, -a};
        if ((rc = add_link(K, C, 3, idx, w, c->primary_k, c->primary_c, e)))
            return rc;
    }
    return RV_OK;
}

/* Static wheel loads of the half vehicle (t2_case_ten_dof_wheel_load). */
static void static_wheel_loads(const t2_case *c, double *q)
{
    int i;
    for (i = 0; i < 4; i++)
        q[i] = t2_case_ten_dof_wheel_load(c);
}

int t2_model_plan(t2_model *m, rv_err *e)
{
    const rv_tree *tree = m->tree;
    const t2_case *c = m->c;
    double zone0, zone1, last = m->offset[m->n_wheels - 1], need;
    long need_sleepers;
    if (c->n_voids > 0) {
        zone0 = c->voids[0].index * c->spacing;
        zone1 = c->voids[c->n_voids - 1].index * c->spacing;
    } else {
        zone0 = zone1 = c->observed * c->spacing;
    }
    m->x1_start = zone0 - c->approach;
    m->x1_end = zone1 + c->run_out + last;
    if (m->x1_start - last >= c->end_margin &&
        m->x1_end <= m->length - c->end_margin)
        return RV_OK;
    /* Say how many sleepers would fit this passage, if the zone were
       centred: the user's likeliest fix. */
    need = (zone1 - zone0) + c->approach + c->run_out +
           2.0 * (last + c->end_margin);
    need_sleepers = (long)ceil(need / c->spacing - 1e-9) + 1;
    return rv_case_fail_at(tree, "track.sleepers", e,
                           "the track is too short for this passage: the "
                           "vehicle (%.3g m from first to last wheel) must "
                           "start %.3g m before the first void and end %.3g m "
                           "after the last, staying %.3g m from the rail ends; "
                           "use at least %ld sleepers with the first void at "
                           "sleeper %ld, or shorten solver.approach/run_out",
                           last, c->approach, c->run_out, c->end_margin,
                           need_sleepers,
                           (long)ceil((c->approach + last + c->end_margin) /
                                      c->spacing - 1e-9));
}

static int setup_wheels(t2_model *m, rv_err *e)
{
    const t2_case *c = m->c;
    int i;
    double q[4];
    static_wheel_loads(c, q);
    m->n_wheels = (int)t2_case_wheels(c);
    if (c->vehicle_model == T2_VEHICLE_WHEELSETS) {
        m->n_vehicle = 2 * m->n_wheels;
        m->wheel0 = m->vehicle0 + m->n_wheels;
    }
    m->offset = calloc((size_t)m->n_wheels, sizeof *m->offset);
    m->wheel_load = calloc((size_t)m->n_wheels, sizeof *m->wheel_load);
    if (!m->offset || !m->wheel_load)
        return rv_fail(e, RV_EIO, "out of memory");
    for (i = 0; i < m->n_wheels; i++) {
        const double ten_dof[4] = {0.0, c->axle_spacing, c->bogie_spacing,
                                   c->bogie_spacing + c->axle_spacing};
        if (c->vehicle_model == T2_VEHICLE_TEN_DOF || c->axles.n == 0)
            m->offset[i] = ten_dof[i];
        else
            m->offset[i] = c->axles.v[i];
        if (c->vehicle_model != T2_VEHICLE_TEN_DOF && !isnan(c->axle_load))
            m->wheel_load[i] = c->axle_load;
        else
            m->wheel_load[i] = q[i < 4 ? i : 0];
    }
    m->contact_model = c->contact_model;
    m->hertz_G = t2_case_hertz_G(c);
    /* Linearized Hertz at the static load: dF/dδ = 3/(2G)·Q^(1/3). */
    m->linear_k = isnan(c->linear_k)
                      ? 1.5 / m->hertz_G * cbrt(m->wheel_load[0])
                      : c->linear_k;
    m->linear_c = c->linear_c;
    return RV_OK;
}

static int build_matrices(t2_model *m, rv_err *e)
{
    rv_triplets T[4];   /* K, M, C, K_unit */
    int rc = RV_OK, i, made = 0;
    size_t guess = (size_t)m->n_elems * 16 + (size_t)m->c->sleepers * 8 + 128;
    size_t guess_unit = (size_t)m->c->sleepers * (size_t)m->sleeper_elems * 16 + 16;
    for (i = 0; i < 4 && rc == RV_OK; i++, made++)
        rc = rv_triplets_init(&T[i], m->n, i < 3 ? guess + 4 * guess_unit : guess_unit, e);
    if (rc == RV_OK)
        rc = assemble_track(m, &T[0], &T[1], &T[2], &T[3], m->f_grav, e);
    if (rc == RV_OK) {
        /* The track block alone, before the vehicle joins (static solve). */
        int n = T[0].n;
        T[0].n = m->n_track;
        rc = rv_csc_from_triplets(&T[0], &m->K_track, e);
        T[0].n = n;
    }
    if (rc == RV_OK && m->c->vehicle_model == T2_VEHICLE_TEN_DOF)
        rc = assemble_vehicle(m, &T[0], &T[1], &T[2], m->f_grav, e);
    if (rc == RV_OK && m->c->vehicle_model == T2_VEHICLE_WHEELSETS)
        rc = assemble_wheelsets(m, &T[0], &T[1], &T[2], m->f_grav, e);
    if (rc == RV_OK)
        rc = rv_csc_from_triplets(&T[0], &m->K, e);
    if (rc == RV_OK)
        rc = rv_csc_from_triplets(&T[1], &m->M, e);
    if (rc == RV_OK)
        rc = rv_csc_from_triplets(&T[2], &m->C, e);
    if (rc == RV_OK && m->sleeper_elems > 0)
        rc = rv_csc_from_triplets(&T[3], &m->K_unit, e);
    for (i = 0; i < made; i++)
        rv_triplets_free(&T[i]);
    return rc;
}

/*
 * The bed points of a sleeper and their shares of the support: a rigid
 * sleeper's one point at the rail seat; a beam sleeper's nodes, e1 elements
 * from the centre to the rail seat and e2 from there to the end (e1 : e2 as
 * the lengths, each at least 1), each node carrying half of each element
 * beside it.
 */
static int setup_sleeper(t2_model *m, rv_err *e)
{
    const t2_case *c = m->c;
    const double half = 0.5 * c->sleeper_length;
    int ne = c->sleeper_model == T2_SLEEPER_BEAM ? (int)c->sleeper_elements : 0, p;
    m->sleeper_elems = ne;
    m->bed_points = ne + 1;
    m->bed_x = calloc((size_t)m->bed_points, sizeof *m->bed_x);
    m->bed_share = calloc((size_t)m->bed_points, sizeof *m->bed_share);
    if (!m->bed_x || !m->bed_share)
        return rv_fail(e, RV_EIO, "out of memory");
    if (ne == 0) {
        m->seat_node = 0;
        m->bed_x[0] = c->sleeper_seat;
        m->bed_share[0] = 1.0;
        return RV_OK;
    }
    m->seat_node = t2_sleeper_nodes(c, m->bed_x);
    for (p = 0; p < ne; p++) {
        const double share = 0.5 * (m->bed_x[p + 1] - m->bed_x[p]) / half;
        m->bed_share[p] += share;
        m->bed_share[p + 1] += share;
    }
    m->sleeper_E = c->sleeper_material == T2_MATERIAL_MAXWELL ? c->maxwell.E_inf : c->sleeper_E;
    return RV_OK;
}

int t2_model_build(const t2_case *c, const rv_tree *tree, t2_model *m,
                   rv_err *e)
{
    size_t i;
    int rc;
    memset(m, 0, sizeof *m);
    m->c = c;
    m->n_elems = (int)((c->sleepers - 1) * c->rail_elements_per_bay);
    m->n_nodes = m->n_elems + 1;
    m->Le = c->spacing / (double)c->rail_elements_per_bay;
    m->length = (double)(c->sleepers - 1) * c->spacing;
    m->sleeper0 = 2 * m->n_nodes;
    m->ballast0 = c->support_model == T2_SUPPORT_BALLAST_MASS ? m->sleeper0 + (int)c->sleepers : -1;
    m->n_track = m->sleeper0 + (int)c->sleepers * (m->ballast0 >= 0 ? 2 : 1);
    m->sleeper_extra0 = -1;
    if (c->sleeper_model == T2_SLEEPER_BEAM) {
        m->sleeper_extra0 = m->n_track;
        m->n_track += (int)c->sleepers * 2 * (int)c->sleeper_elements;
    }
    m->vehicle0 = c->vehicle_model != T2_VEHICLE_MOVING_LOADS ? m->n_track : -1;
    m->n_vehicle = c->vehicle_model == T2_VEHICLE_TEN_DOF ? T2_VEHICLE_DOFS : 0;
    m->wheel0 = c->vehicle_model == T2_VEHICLE_TEN_DOF ? m->vehicle0 + 6 : -1;
    t2_beam_init(&m->beam, c->rail_model, c->rail_E * c->rail_I, c->rail_kGA,
                 c->rail_mass, c->rail_rotary, m->Le);
    m->n_voids = c->n_voids;
    m->void_gap = malloc((size_t)c->sleepers * sizeof *m->void_gap);
    if (!m->void_gap) {
        t2_model_free(m);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < (size_t)c->sleepers; i++)
        m->void_gap[i] = -1.0;
    for (i = 0; i < c->n_voids; i++)
        m->void_gap[c->voids[i].index] = c->voids[i].gap;
    m->tree = tree;
    if ((rc = setup_sleeper(m, e)) == RV_OK)
        rc = setup_wheels(m, e);
    if (rc == RV_OK)
        m->n = m->n_track + m->n_vehicle;
    if (rc == RV_OK && !(m->f_grav = calloc((size_t)m->n, sizeof *m->f_grav)))
        rc = rv_fail(e, RV_EIO, "out of memory");
    if (rc || (rc = t2_irr_init(&m->irr, c, e)) || (rc = build_matrices(m, e))) {
        t2_model_free(m);
        return rc;
    }
    return RV_OK;
}

void t2_model_free(t2_model *m)
{
    if (!m)
        return;
    rv_csc_free(&m->K);
    rv_csc_free(&m->M);
    rv_csc_free(&m->C);
    rv_csc_free(&m->K_track);
    rv_csc_free(&m->K_unit);
    free(m->bed_x);
    free(m->bed_share);
    free(m->f_grav);
    free(m->void_gap);
    free(m->offset);
    free(m->wheel_load);
    t2_irr_free(&m->irr);
    memset(m, 0, sizeof *m);
}
