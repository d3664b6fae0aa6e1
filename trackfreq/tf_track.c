#include "tf_track.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "t2_beam.h"

/* LAPACK, column-major complex. */
extern void zgesv_(const int *n, const int *nrhs, double complex *a, const int *lda, int *ipiv,
                   double complex *b, const int *ldb, int *info);
extern void zgeev_(const char *jobvl, const char *jobvr, const int *n, double complex *a,
                   const int *lda, double complex *w, double complex *vl, const int *ldvl,
                   double complex *vr, const int *ldvr, double complex *work, const int *lwork,
                   double *rwork, int *info);

/* An element's real matrices: stiffness, mass, and the unit foundation
   ∫NᵀN (the consistent matrix of a bed of modulus 1). */
typedef struct elem_mats {
    int dof[4];          /* bay DOFs, -1 where held */
    double K[4][4], M[4][4], F[4][4];
    double eta;          /* loss factor of K */
    double bed;          /* bed modulus, N/m² (0: none) */
    double bed_c;        /* bed dashpot per length, N·s/m² */
} elem_mats;

struct tf_track {
    tf_track_params p;
    int n;               /* bay DOFs */
    int nr;              /* rail elements */
    int n_elem;
    elem_mats *el;
    int pad_rail, pad_sleeper;   /* DOFs the pad joins (-1: uniform) */
    int *sleeper_w;      /* per sleeper node: DOF of its deflection, or -1 */
    int bnd[4], *inner;  /* end DOFs; the others */
    double complex *D, *Dfull, *X, *rhs;
    int *ipiv;
    double complex sleeper_factor;  /* the sleeper's K scale: 1 + iη, or E*(ω)/E */
};

static int rail_w(int node) { return 2 * node; }

static void element(elem_mats *em, int model, double EI, double kGA, double m, double mr2,
                    double L, double eta, double bed)
{
    t2_beam b;
    double Mf[4][4];
    t2_beam_init(&b, model, EI, kGA, m, mr2, L);
    t2_beam_matrices(&b, em->K, em->M);
    /* The bed's consistent matrix: the translational mass matrix of the
       same shape functions with a unit mass per length. */
    t2_beam_init(&b, model, EI, kGA, 1.0, 0.0, L);
    t2_beam_matrices(&b, Mf, em->F);
    em->eta = eta;
    em->bed = bed;
    em->bed_c = 0.0;
}

static int check_params(const tf_track_params *p, rv_err *e)
{
    size_t j;
    if (!(p->L > 0) || p->rail_elements < 2 || p->rail_elements % 2 || p->rail_elements > 256)
        return rv_fail(e, RV_EINPUT, "the bay needs a length > 0 and an even number of rail "
                       "elements from 2 to 256 (the sleeper under the middle node)");
    if (!(p->rail_EI > 0) || !(p->rail_kGA > 0) || !(p->rail_m > 0) || p->rail_mr2 < 0)
        return rv_fail(e, RV_EINPUT, "the rail needs EI, kGA and a mass per length > 0");
    if (p->uniform)
        return p->found_k >= 0 ? RV_OK
                               : rv_fail(e, RV_EINPUT, "a negative foundation modulus");
    if (p->sleeper_elements < 1 || p->sleeper_elements > TF_SLEEPER_ELEMS_MAX ||
        p->seat_node > p->sleeper_elements)
        return rv_fail(e, RV_EINPUT, "the half sleeper needs 1 to %d elements and its rail "
                       "seat at one of its nodes", TF_SLEEPER_ELEMS_MAX);
    for (j = 0; j < p->sleeper_elements; j++) {
        const tf_sleeper_element *s = &p->sleeper[j];
        if (!(s->length > 0) || !(s->EI > 0) || !(s->kGA > 0) || !(s->m > 0) || s->mr2 < 0 ||
            s->bed_k < 0 || s->bed_c < 0)
            return rv_fail(e, RV_EINPUT, "sleeper element %zu needs a length, EI, kGA and mass "
                           "> 0 and a bed modulus and dashpot >= 0", j + 1);
    }
    return RV_OK;
}

int tf_track_new(const tf_track_params *p, tf_track **out, rv_err *e)
{
    tf_track *t;
    int rc, i, k, ni = 0;
    size_t j;
    *out = NULL;
    if ((rc = check_params(p, e)))
        return rc;
    t = calloc(1, sizeof *t);
    if (!t)
        return rv_fail(e, RV_EIO, "out of memory");
    t->p = *p;
    t->sleeper_factor = 1.0 + I * p->sleeper_eta;
    t->nr = p->rail_elements;
    t->n = 2 * (t->nr + 1);
    t->n_elem = t->nr + (p->uniform ? 0 : (int)p->sleeper_elements);
    t->el = calloc((size_t)t->n_elem, sizeof *t->el);
    t->sleeper_w = calloc(p->sleeper_elements + 1, sizeof *t->sleeper_w);
    if (!t->el || !t->sleeper_w) {
        tf_track_free(&t);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < t->nr; i++) {
        elem_mats *em = &t->el[i];
        element(em, p->rail_euler_bernoulli ? T2_RAIL_EULER_BERNOULLI : T2_RAIL_TIMOSHENKO,
                p->rail_EI, p->rail_kGA, p->rail_m, p->rail_mr2, p->L / t->nr, p->rail_eta,
                p->uniform ? p->found_k : 0.0);
        for (k = 0; k < 4; k++)
            em->dof[k] = 2 * i + k;
    }
    t->pad_rail = t->pad_sleeper = -1;
    if (!p->uniform) {
        /* The half sleeper's DOFs: node 0 keeps the one symmetry leaves it
           (deflection when symmetric, rotation when antisymmetric). */
        int *w = t->sleeper_w, th0;
        for (j = 0; j <= p->sleeper_elements; j++) {
            w[j] = (j == 0 && p->antisymmetric) ? -1 : t->n++;
            th0 = (j == 0 && !p->antisymmetric) ? -1 : t->n++;
            if (j < p->sleeper_elements) {
                elem_mats *em = &t->el[t->nr + (int)j];
                const tf_sleeper_element *s = &p->sleeper[j];
                element(em, T2_RAIL_TIMOSHENKO, s->EI, s->kGA, s->m, s->mr2, s->length,
                        p->sleeper_eta, s->bed_k);
                em->bed_c = s->bed_c;
                em->dof[0] = w[j];
                em->dof[1] = th0;
            }
            if (j > 0) {
                elem_mats *em = &t->el[t->nr + (int)j - 1];
                em->dof[2] = w[j];
                em->dof[3] = th0;
            }
        }
        t->pad_rail = rail_w(t->nr / 2);
        t->pad_sleeper = w[p->seat_node];
        if (t->pad_sleeper < 0) {
            tf_track_free(&t);
            return rv_fail(e, RV_EINPUT, "antisymmetric vibration holds the centre's "
                           "deflection: the rail seat cannot be at the centre");
        }
    }
    t->bnd[0] = 0;
    t->bnd[1] = 1;
    t->bnd[2] = 2 * t->nr;
    t->bnd[3] = 2 * t->nr + 1;
    t->inner = malloc((size_t)t->n * sizeof *t->inner);
    t->D = malloc((size_t)t->n * (size_t)t->n * sizeof *t->D);
    t->Dfull = malloc((size_t)t->n * (size_t)t->n * sizeof *t->Dfull);
    t->X = malloc((size_t)t->n * 4 * sizeof *t->X);
    t->rhs = malloc((size_t)t->n * sizeof *t->rhs);
    t->ipiv = malloc((size_t)t->n * sizeof *t->ipiv);
    if (!t->inner || !t->D || !t->Dfull || !t->X || !t->rhs || !t->ipiv) {
        tf_track_free(&t);
        return rv_fail(e, RV_EIO, "out of memory");
    }
    for (i = 0; i < t->n; i++) {
        for (k = 0; k < 4 && t->bnd[k] != i; k++)
            ;
        if (k == 4)
            t->inner[ni++] = i;
    }
    *out = t;
    return RV_OK;
}

void tf_track_free(tf_track **tp)
{
    tf_track *t = tp ? *tp : NULL;
    if (!t)
        return;
    free(t->el);
    free(t->sleeper_w);
    free(t->inner);
    free(t->D);
    free(t->Dfull);
    free(t->X);
    free(t->rhs);
    free(t->ipiv);
    free(t);
    *tp = NULL;
}

size_t tf_track_dofs(const tf_track *t) { return (size_t)t->n; }

void tf_track_sleeper_modulus(tf_track *t, double complex ratio)
{
    t->sleeper_factor = ratio;
}

int tf_track_rail_w(const tf_track *t, int node)
{
    return node >= 0 && node <= t->nr ? rail_w(node) : -1;
}

int tf_track_sleeper_w(const tf_track *t, size_t node)
{
    return !t->p.uniform && node <= t->p.sleeper_elements ? t->sleeper_w[node] : -1;
}

/* The bed modulus's factor at f: 1 below bed_f1, bed_factor above bed_f2,
   linear between (the measured rise of Nielsen's reference, a factor of 10
   over 0.1–1 kHz). */
static double bed_factor(const tf_track_params *p, double f)
{
    if (!(p->bed_factor > 0) || p->bed_factor == 1.0 || !(p->bed_f2 > p->bed_f1))
        return 1.0;
    if (f <= p->bed_f1)
        return 1.0;
    if (f >= p->bed_f2)
        return p->bed_factor;
    return 1.0 + (p->bed_factor - 1.0) * (f - p->bed_f1) / (p->bed_f2 - p->bed_f1);
}

/* D(ω) of the bay, column-major n × n, into t->D. */
static void assemble(tf_track *t, double f)
{
    const tf_track_params *p = &t->p;
    const double w = 2.0 * M_PI * f, w2 = w * w;
    const int n = t->n;
    const double fac = bed_factor(p, f);
    int i, a, b;
    memset(t->D, 0, (size_t)n * (size_t)n * sizeof *t->D);
    for (i = 0; i < t->n_elem; i++) {
        const elem_mats *em = &t->el[i];
        const int is_rail = i < t->nr;
        /* The foundation: the rail's (uniform) or the sleeper's bed. */
        const double complex bed =
            is_rail ? em->bed * (1.0 + I * p->found_eta)
                    : em->bed * fac * (1.0 + I * p->bed_eta) + I * w * em->bed_c;
        for (a = 0; a < 4; a++) {
            if (em->dof[a] < 0)
                continue;
            for (b = 0; b < 4; b++) {
                if (em->dof[b] < 0)
                    continue;
                t->D[em->dof[a] + (size_t)n * (size_t)em->dof[b]] +=
                    em->K[a][b] * (is_rail ? 1.0 + I * em->eta : t->sleeper_factor) -
                    w2 * em->M[a][b] + bed * em->F[a][b];
            }
        }
    }
    if (t->pad_rail >= 0) {
        const double complex kp = p->pad_k * (1.0 + I * p->pad_eta) + I * w * p->pad_c;
        const int r = t->pad_rail, s = t->pad_sleeper;
        t->D[r + (size_t)n * r] += kp;
        t->D[s + (size_t)n * s] += kp;
        t->D[r + (size_t)n * s] -= kp;
        t->D[s + (size_t)n * r] -= kp;
    }
}

int tf_track_condensed(tf_track *t, double f, double complex Dc[16], rv_err *e)
{
    const int n = t->n, ni = n - 4, four = 4;
    double complex *Dii = t->Dfull;
    int a, b, info = 0;
    assemble(t, f);
    /* Dc = D_bb − D_bi·D_ii⁻¹·D_ib */
    for (a = 0; a < ni; a++)
        for (b = 0; b < ni; b++)
            Dii[a + (size_t)ni * b] = t->D[t->inner[a] + (size_t)n * t->inner[b]];
    for (a = 0; a < ni; a++)
        for (b = 0; b < 4; b++)
            t->X[a + (size_t)ni * b] = t->D[t->inner[a] + (size_t)n * t->bnd[b]];
    if (ni > 0)
        zgesv_(&ni, &four, Dii, &ni, t->ipiv, t->X, &ni, &info);
    if (info != 0)
        return rv_fail(e, RV_ENUM, "at %g Hz the bay's interior dynamic stiffness is singular "
                       "(an undamped resonance of the bay held at its ends)", f);
    for (a = 0; a < 4; a++)
        for (b = 0; b < 4; b++) {
            double complex s = t->D[t->bnd[a] + (size_t)n * t->bnd[b]];
            int k;
            for (k = 0; k < ni; k++)
                s -= t->D[t->bnd[a] + (size_t)n * t->inner[k]] * t->X[k + (size_t)ni * b];
            Dc[4 * a + b] = s;
        }
    return RV_OK;
}

/* 2×2 complex helpers (row-major). */
static int inv2(const double complex A[4], double complex R[4])
{
    const double complex det = A[0] * A[3] - A[1] * A[2];
    if (det == 0.0 || !isfinite(cabs(det)))
        return -1;
    R[0] = A[3] / det;
    R[1] = -A[1] / det;
    R[2] = -A[2] / det;
    R[3] = A[0] / det;
    return 0;
}

static void mul2(const double complex A[4], const double complex B[4], double complex R[4])
{
    double complex r[4];
    r[0] = A[0] * B[0] + A[1] * B[2];
    r[1] = A[0] * B[1] + A[1] * B[3];
    r[2] = A[2] * B[0] + A[3] * B[2];
    r[3] = A[2] * B[1] + A[3] * B[3];
    memcpy(R, r, sizeof r);
}

/*
 * The semi-infinite tracks' dynamic stiffnesses at the bay's ends from its
 * condensed stiffness: K_L (the force the track to the left applies on the
 * bay's left end is K_L·u_L) and K_R (the bay's right end feels −K_R·u_R).
 */
static int end_stiffness(const double complex Dc[16], double f, double complex KL[4],
                         double complex KR[4], rv_err *e)
{
    double complex A[4], B[4], C[4], E[4], Bi[4], T11[4], T22[4], tmp[4];
    double complex T[16], lam[4], vr[16], vl[1], work[64];
    double rwork[8], mag[4];
    int i, j, order[4] = {0, 1, 2, 3}, n = 4, one = 1, lwork = 64, info = 0;
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++) {
            A[2 * i + j] = Dc[4 * i + j];
            B[2 * i + j] = Dc[4 * i + j + 2];
            C[2 * i + j] = Dc[4 * (i + 2) + j];
            E[2 * i + j] = Dc[4 * (i + 2) + j + 2];
        }
    if (inv2(B, Bi))
        return rv_fail(e, RV_ENUM, "at %g Hz the bay does not couple its ends (singular "
                       "transfer)", f);
    /* u' = T11 u + T12 p,  p' = T21 u + T22 p (T column-major 4×4). */
    mul2(Bi, A, T11);
    for (i = 0; i < 4; i++)
        T11[i] = -T11[i];
    mul2(E, Bi, T22);
    for (i = 0; i < 4; i++)
        T22[i] = -T22[i];
    mul2(E, T11, tmp);
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++) {
            T[i + 4 * j] = T11[2 * i + j];
            T[i + 4 * (j + 2)] = Bi[2 * i + j];
            T[(i + 2) + 4 * j] = -C[2 * i + j] - tmp[2 * i + j];
            T[(i + 2) + 4 * (j + 2)] = T22[2 * i + j];
        }
    zgeev_("N", "V", &n, T, &n, lam, vl, &one, vr, &n, work, &lwork, rwork, &info);
    if (info != 0)
        return rv_fail(e, RV_ENUM, "at %g Hz the bay's transfer matrix has no eigenvectors "
                       "(LAPACK zgeev: %d)", f, info);
    for (i = 0; i < 4; i++)
        mag[i] = cabs(lam[i]);
    for (i = 1; i < 4; i++)       /* sort by |λ| */
        for (j = i; j > 0 && mag[order[j]] < mag[order[j - 1]]; j--) {
            int s = order[j];
            order[j] = order[j - 1];
            order[j - 1] = s;
        }
    if (!(mag[order[1]] < 1.0 && mag[order[2]] > 1.0))
        return rv_fail(e, RV_ENUM, "at %g Hz the track's waves neither decay nor grow "
                       "(|λ| = %g, %g, %g, %g): give the rail, pad or bed some damping", f,
                       mag[order[0]], mag[order[1]], mag[order[2]], mag[order[3]]);
    /* K = P·U⁻¹ of the decaying pair (right) and the growing pair (left). */
    for (i = 0; i < 2; i++) {
        const int *set = i == 0 ? order : order + 2;
        double complex U[4], P[4], Ui[4];
        for (j = 0; j < 2; j++) {
            const double complex *v = vr + 4 * set[j];
            U[j] = v[0];
            U[2 + j] = v[1];
            P[j] = v[2];
            P[2 + j] = v[3];
        }
        if (inv2(U, Ui))
            return rv_fail(e, RV_ENUM, "at %g Hz two of the track's waves have the same "
                           "displacements (a degenerate transfer matrix)", f);
        mul2(P, Ui, i == 0 ? KR : KL);
    }
    return RV_OK;
}

int tf_track_response(tf_track *t, double f, int load_node, double complex *u, rv_err *e)
{
    const int n = t->n, one = 1;
    double complex Dc[16], KL[4], KR[4];
    int rc, a, b, info = 0, dof = tf_track_rail_w(t, load_node);
    if (dof < 0)
        return rv_fail(e, RV_EINPUT, "rail node %d is not in the bay (0 to %d)", load_node,
                       t->nr);
    if ((rc = tf_track_condensed(t, f, Dc, e)) || (rc = end_stiffness(Dc, f, KL, KR, e)))
        return rc;
    /* tf_track_condensed left D(ω) assembled. */
    memcpy(t->Dfull, t->D, (size_t)n * (size_t)n * sizeof *t->D);
    for (a = 0; a < 2; a++)
        for (b = 0; b < 2; b++) {
            t->Dfull[t->bnd[a] + (size_t)n * t->bnd[b]] -= KL[2 * a + b];
            t->Dfull[t->bnd[a + 2] + (size_t)n * t->bnd[b + 2]] += KR[2 * a + b];
        }
    memset(u, 0, (size_t)n * sizeof *u);
    u[dof] = 1.0;
    zgesv_(&n, &one, t->Dfull, &n, t->ipiv, u, &n, &info);
    if (info != 0)
        return rv_fail(e, RV_ENUM, "at %g Hz the infinite track's dynamic stiffness is "
                       "singular", f);
    return RV_OK;
}
