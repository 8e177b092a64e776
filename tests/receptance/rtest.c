/* tests/receptance — the independent finite track model (rtest.h). */
#include "rtest.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- finite model ---------------------------------------------------------------------- */

double complex fm_spring(const ft_spring *s, double omega)
{
    return s->stiffness * (1.0 + I * s->loss_factor) + I * omega * s->damping;
}

static double complex fm_spring_at(const ft_spring *s, double omega, int undamped)
{
    return undamped ? s->stiffness : fm_spring(s, omega);
}

/* Euler-Bernoulli span, classical closed form. With beta^4 = m omega^2 / EI* and
 * x = beta L, c = cos x, s = sin x, C = cosh x, S = sinh x, D = 1 - c C:
 *
 *   K = (E* I / D) [  b^3 (cS + sC)   b^2 sS        -b^3 (s + S)    b^2 (C - c)  ]
 *             [  b^2 sS          b (sC - cS)   -b^2 (C - c)    b (S - s)    ]
 *             [ -b^3 (s + S)    -b^2 (C - c)    b^3 (cS + sC)  -b^2 sS      ]
 *             [  b^2 (C - c)     b (S - s)     -b^2 sS          b (sC - cS) ]
 *
 * obtained by imposing unit end displacements on w = a1 cos + a2 sin + a3 cosh + a4 sinh and
 * reading the end shears and moments; each entry is invariant under beta -> i beta, so any
 * fourth root serves. As beta -> 0 it tends to the static stiffness (12, 6L, 4L^2, 2L^2) EI/L^3
 * (checked in test_rec_finite.c against the matrix-exponential span). */
void fm_span_eb(const ft_rail *rail, double omega, double L, int undamped, double complex K[16])
{
    const double complex EI = rail->E * (1.0 + I * (undamped ? 0.0 : rail->loss_factor))
                              * rail->second_moment;
    const double complex b = cpow(rail->mass * omega * omega / EI, 0.25);
    const double complex x = b * L;
    const double complex c = ccos(x), s = csin(x), C = ccosh(x), S = csinh(x);
    const double complex D = 1.0 - c * C;
    const double complex k11 = EI * b * b * b * (c * S + s * C) / D;
    const double complex k12 = EI * b * b * s * S / D;
    const double complex k13 = -EI * b * b * b * (s + S) / D;
    const double complex k14 = EI * b * b * (C - c) / D;
    const double complex k22 = EI * b * (s * C - c * S) / D;
    const double complex k24 = EI * b * (S - s) / D;
    const double complex M[16] = {k11, k12, k13, k14,
                                  k12, k22, -k14, k24,
                                  k13, -k14, k11, -k12,
                                  k14, k24, -k12, k22};
    memcpy(K, M, sizeof M);
}

/* expm of a 4x4 complex matrix: scale to norm <= 1/2, Taylor to degree 24 (Horner; the
 * remainder is below (1/2)^25 / 25! ~ 1e-33), square back. */
static void expm4(const double complex *A, double complex *E)
{
    double norm = 0.0;
    for (int j = 0; j < 4; j++) {
        double col = 0.0;
        for (int i = 0; i < 4; i++)
            col += cabs(A[4 * i + j]);
        norm = col > norm ? col : norm;
    }
    int sq = 0;
    while (norm > 0.5) {
        norm /= 2.0;
        sq++;
    }
    const double scale = ldexp(1.0, -sq);
    double complex B[16], R[16];
    for (int i = 0; i < 16; i++)
        B[i] = A[i] * scale;
    /* Horner: R = I + B/1 (I + B/2 (I + ... (I + B/24))) */
    for (int i = 0; i < 16; i++)
        R[i] = (i % 5 == 0) ? 1.0 : 0.0;
    for (int n = 24; n >= 1; n--) {
        double complex P[16];
        ftt_mat4_mul(B, R, P);
        for (int i = 0; i < 16; i++)
            R[i] = P[i] / (double)n + ((i % 5 == 0) ? 1.0 : 0.0);
    }
    for (int s = 0; s < sq; s++)
        ftt_mat4_mul(R, R, R);
    memcpy(E, R, sizeof R);
}

/* State y = (w, psi, M, Q), y' = A y:
 *   w' = psi + Q/(kappa G* A),  psi' = M/(E* I),  M' = -Q - rho I omega^2 psi,
 *   Q' = -rho A omega^2 w.
 * The exponential is taken of the scaled matrix L D A D^-1, D = diag(1, L, L^2/EI, L^3/EI)
 * (nondimensional state and length: its entries are 1, EI/(kGA L^2), (beta L)^4, ...), so
 * that scaling and squaring works on a balanced matrix; T = D^-1 expm(.) D. */
void fm_transfer_expm(const ft_rail *rail, double omega, double L, int undamped,
                      double complex T[16])
{
    const double eta = undamped ? 0.0 : rail->loss_factor;
    const double EI0 = rail->E * rail->second_moment;
    const double complex EI = EI0 * (1.0 + I * eta);
    const double w2 = omega * omega;
    double complex a = 0.0; /* 1/(kappa G A) */
    double c = 0.0;         /* rho I omega^2 */
    if (rail->beam == FT_BEAM_TIMOSHENKO)
        a = 1.0 / (rail->kappa * rail->G * (1.0 + I * eta) * rail->A);
    if (rail->beam != FT_BEAM_EULER_BERNOULLI)
        c = rail->mass / rail->A * rail->second_moment * w2;
    const double d = rail->mass * w2;
    const double Dg[4] = {1.0, L, L * L / EI0, L * L * L / EI0};
    const double complex A[16] = {0.0, 1.0, 0.0, a,
                                  0.0, 0.0, 1.0 / EI, 0.0,
                                  0.0, -c, 0.0, -1.0,
                                  -d, 0.0, 0.0, 0.0};
    double complex As[16], E[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            As[4 * i + j] = L * A[4 * i + j] * Dg[i] / Dg[j];
    expm4(As, E);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            T[4 * i + j] = E[4 * i + j] * Dg[j] / Dg[i];
}

/* From T: u = (w, psi), s = (M, Q); u_L = T11 u_0 + T12 s_0, s_L = T21 u_0 + T22 s_0. The end
 * loads, by virtual work [Q dw + M dpsi]_0^L, are f_0 = -(Q_0, M_0), f_L = (Q_L, M_L):
 *   K = [ P X T11          -P X     ]     X = T12^-1,  P = [[0, 1], [1, 0]]
 *       [ P (T21 - T22 X T11)  P T22 X ] */
int fm_span_expm(const ft_rail *rail, double omega, double L, int undamped, double complex K[16])
{
    double complex T[16];
    fm_transfer_expm(rail, omega, L, undamped, T);
    const double complex t11[4] = {T[0], T[1], T[4], T[5]};
    const double complex t12[4] = {T[2], T[3], T[6], T[7]};
    const double complex t21[4] = {T[8], T[9], T[12], T[13]};
    const double complex t22[4] = {T[10], T[11], T[14], T[15]};
    const double complex det = t12[0] * t12[3] - t12[1] * t12[2];
    if (det == 0.0)
        return -1;
    const double complex X[4] = {t12[3] / det, -t12[1] / det, -t12[2] / det, t12[0] / det};
    double complex XT11[4], T22X[4], T22XT11[4];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            XT11[2 * i + j] = X[2 * i] * t11[j] + X[2 * i + 1] * t11[2 + j];
            T22X[2 * i + j] = t22[2 * i] * X[j] + t22[2 * i + 1] * X[2 + j];
        }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            T22XT11[2 * i + j] = T22X[2 * i] * t11[j] + T22X[2 * i + 1] * t11[2 + j];
    /* block (r, c) entry (i, j); P swaps the rows: row i of P Y is row 1 - i of Y */
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            const int p = 1 - i;
            K[4 * i + j] = XT11[2 * p + j];
            K[4 * i + 2 + j] = -X[2 * p + j];
            K[4 * (2 + i) + j] = t21[2 * p + j] - T22XT11[2 * p + j];
            K[4 * (2 + i) + 2 + j] = T22X[2 * p + j];
        }
    return 0;
}

/* ---- assembly and solution ---- */

typedef struct trip {
    size_t r, c;
    double complex v;
} trip;

typedef struct tlist {
    trip *t;
    size_t n, cap;
    int oom;
} tlist;

static void tadd(tlist *l, size_t r, size_t c, double complex v)
{
    if (l->oom)
        return;
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 1024;
        trip *nt = realloc(l->t, cap * sizeof *nt);
        if (!nt) {
            l->oom = 1;
            return;
        }
        l->t = nt;
        l->cap = cap;
    }
    l->t[l->n].r = r;
    l->t[l->n].c = c;
    l->t[l->n].v = v;
    l->n++;
}

/* k v v^T on the listed dofs */
static void tadd_spring(tlist *l, const size_t *dof, const double *v, int n, double complex k)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (v[i] != 0.0 && v[j] != 0.0)
                tadd(l, dof[i], dof[j], k * v[i] * v[j]);
}

typedef struct owner {
    double x;
    int kind;      /* 0: rail node, 1: sleeper body */
    size_t idx;
} owner;

static int cmp_owner(const void *pa, const void *pb)
{
    const owner *a = pa, *b = pb;
    if (a->x != b->x)
        return (a->x > b->x) - (a->x < b->x);
    if (a->kind != b->kind)
        return a->kind - b->kind;
    return (a->idx > b->idx) - (a->idx < b->idx);
}

static int cmp_dbl(const void *pa, const void *pb)
{
    const double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* The node within 1e-9 of x in the sorted nx (its nodes are more than 1e-9 apart), or -1. */
static size_t node_of(const double *nx, size_t n, double x)
{
    size_t lo = 0, hi = n; /* the first node >= x - 1e-9 */
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (nx[mid] < x - 1e-9)
            lo = mid + 1;
        else
            hi = mid;
    }
    size_t best = (size_t)-1;
    double bd = 1e-9;
    for (size_t i = lo; i < n && i < lo + 2; i++)
        if (fabs(nx[i] - x) <= bd) {
            bd = fabs(nx[i] - x);
            best = i;
        }
    return best;
}

/* The supports' springs and masses (a pad to ground, or pad, sleeper heave and pitch, ballast). */
static int assemble_supports(const fm_model *m, double omega, int undamped, const double *nx,
                             size_t nn, const size_t *node_dof, const size_t *body_dof,
                             const int *body_ndof, tlist *tl)
{
    const double w2 = omega * omega;
    for (size_t b = 0; b < m->n_body; b++) {
        const fm_body *bd = &m->body[b];
        const ft_support *s = &bd->s;
        const double complex kp = fm_spring_at(&s->pad, omega, undamped);
        size_t wf[2];
        for (int f = 0; f < bd->n_f; f++) {
            const size_t nd = node_of(nx, nn, bd->x[f]);
            if (nd == (size_t)-1)
                return -1;
            wf[f] = node_dof[nd];
        }
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        if (body_ndof[b] == 0) {
            for (int f = 0; f < bd->n_f; f++)
                tadd(tl, wf[f], wf[f], kp);
            continue;
        }
        const size_t z = body_dof[b], th = body_dof[b] + 1;
        const int pitch = body_ndof[b] == 2;
        const double complex kb = fm_spring_at(&s->ballast, omega, undamped);
        const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
        for (int f = 0; f < bd->n_f; f++) {
            /* pad: kp (w_f - z - a_f theta)^2 / 2 */
            const double arm = bd->x[f] - bd->xc;
            const size_t dd[3] = {wf[f], z, th};
            const double v[3] = {1.0, -1.0, pitch ? -arm : 0.0};
            tadd_spring(tl, dd, v, pitch ? 3 : 2, kp);
        }
        tadd(tl, z, z, -w2 * ms);
        if (pitch) {
            const double J = s->has_sleeper ? s->sleeper_pitch_inertia : 0.0;
            tadd(tl, th, th, -w2 * J);
            if (bd->ballast_split) {
                for (int f = 0; f < 2; f++) {
                    const double arm = bd->x[f] - bd->xc;
                    const size_t dd[2] = {z, th};
                    const double v[2] = {1.0, arm};
                    tadd_spring(tl, dd, v, 2, kb / 2.0);
                }
            } else {
                tadd(tl, z, z, kb);
                tadd(tl, th, th, fm_spring_at(&s->ballast_pitch, omega, undamped));
            }
        } else {
            tadd(tl, z, z, kb);
        }
    }
    return 0;
}

/* The assembled model: nodes (sorted), their dofs and the stiffness triplets. */
typedef struct fm_sys {
    double *nx;
    size_t nn, ndof, kl;
    size_t *node_dof;
    tlist tl;
} fm_sys;

static void fm_sys_free(fm_sys *sy)
{
    free(sy->nx);
    free(sy->node_dof);
    free(sy->tl.t);
}

/* Assemble the dynamic stiffness at omega on the rail nodes: both ends, the fasteners and the
 * n_extra positions x_extra (undamped: every loss factor and dashpot dropped, K real). */
static int fm_assemble(const fm_model *m, double omega, int undamped, const double *x_extra,
                       size_t n_extra, fm_sys *sy)
{
    int rc = -1;
    memset(sy, 0, sizeof *sy);
    size_t npos = 2 + n_extra;
    for (size_t b = 0; b < m->n_body; b++)
        npos += (size_t)m->body[b].n_f;
    double *nx = malloc(npos * sizeof *nx);
    owner *own = malloc((npos + m->n_body) * sizeof *own);
    size_t *body_dof = malloc((2 * m->n_body + 1) * sizeof *body_dof);
    int *body_ndof = calloc(m->n_body + 1, sizeof *body_ndof);
    size_t *node_dof = malloc(npos * sizeof *node_dof);
    tlist tl = {NULL, 0, 0, 0};
    sy->nx = nx;
    sy->node_dof = node_dof;
    if (!nx || !own || !body_dof || !body_ndof || !node_dof)
        goto out;

    /* nodes */
    size_t k = 0;
    nx[k++] = m->x_left;
    nx[k++] = m->x_right;
    for (size_t j = 0; j < n_extra; j++)
        nx[k++] = x_extra[j];
    for (size_t b = 0; b < m->n_body; b++)
        for (int f = 0; f < m->body[b].n_f; f++)
            nx[k++] = m->body[b].x[f];
    for (size_t i = 0; i < k; i++)
        if (nx[i] < m->x_left - 1e-12 || nx[i] > m->x_right + 1e-12) {
            printf("fm_assemble: position %g outside the rail [%g, %g]\n", nx[i], m->x_left,
                   m->x_right);
            goto out;
        }
    qsort(nx, k, sizeof *nx, cmp_dbl);
    size_t nn = 0;
    for (size_t i = 0; i < k; i++)
        if (nn == 0 || nx[i] - nx[nn - 1] > 1e-9)
            nx[nn++] = nx[i];

    /* dofs in order of position: rail node (w, psi), then sleeper dofs */
    size_t no = 0;
    for (size_t i = 0; i < nn; i++)
        own[no++] = (owner){nx[i], 0, i};
    for (size_t b = 0; b < m->n_body; b++) {
        const fm_body *bd = &m->body[b];
        if (bd->s.kind == FT_SUPPORT_RIGID)
            body_ndof[b] = 0; /* w = 0 imposed after assembly */
        else if (!bd->s.has_ballast)
            body_ndof[b] = 0; /* pad to ground */
        else if (bd->n_f == 2 && fabs(bd->x[1] - bd->x[0]) > 1e-12)
            body_ndof[b] = 2; /* heave, pitch */
        else
            body_ndof[b] = 1; /* heave */
        if (body_ndof[b] > 0)
            own[no++] = (owner){bd->n_f == 2 ? bd->xc : bd->x[0], 1, b};
    }
    qsort(own, no, sizeof *own, cmp_owner);
    size_t ndof = 0;
    for (size_t i = 0; i < no; i++) {
        if (own[i].kind == 0) {
            node_dof[own[i].idx] = ndof;
            ndof += 2;
        } else {
            body_dof[own[i].idx] = ndof;
            ndof += (size_t)body_ndof[own[i].idx];
        }
    }

    /* spans; a long model has few distinct lengths: the last 8 are kept (equal within 1e-13 m,
     * a relative 1e-12 of the shortest piece of the checks) */
    double cL[8];
    double complex cK[8][16];
    size_t nc = 0;
    for (size_t i = 0; i + 1 < nn; i++) {
        const double L = nx[i + 1] - nx[i];
        double complex K[16];
        size_t hit = nc;
        for (size_t q = 0; q < nc && q < 8; q++)
            if (fabs(cL[q] - L) <= 1e-13)
                hit = q;
        if (hit < nc && hit < 8) {
            memcpy(K, cK[hit], sizeof K);
        } else if (m->use_expm) {
            if (fm_span_expm(&m->rail, omega, L, undamped, K) != 0)
                goto out;
        } else {
            fm_span_eb(&m->rail, omega, L, undamped, K);
        }
        if (hit == nc) {
            cL[nc % 8] = L;
            memcpy(cK[nc % 8], K, sizeof K);
            nc++;
        }
        const size_t d[4] = {node_dof[i], node_dof[i] + 1, node_dof[i + 1], node_dof[i + 1] + 1};
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                tadd(&tl, d[r], d[c], K[4 * r + c]);
    }
    /* supports */
    if (assemble_supports(m, omega, undamped, nx, nn, node_dof, body_dof, body_ndof, &tl) != 0)
        goto out;
    if (tl.oom)
        goto out;

    size_t kl = 1;
    for (size_t i = 0; i < tl.n; i++) {
        const size_t d = tl.t[i].r > tl.t[i].c ? tl.t[i].r - tl.t[i].c : tl.t[i].c - tl.t[i].r;
        kl = d > kl ? d : kl;
    }
    sy->nn = nn;
    sy->ndof = ndof;
    sy->kl = kl;
    rc = 0;
out:
    sy->tl = tl;
    free(own);
    free(body_dof);
    free(body_ndof);
    if (rc != 0)
        fm_sys_free(sy);
    return rc;
}

/* The dofs w at the rigid supports' fasteners, and (clamped_ends) w and psi at both rail ends:
 * their rows and columns replaced by the identity. */
static void constrain_dofs(const fm_model *m, const fm_sys *sy, int clamped_ends,
                           void (*unit)(void *ctx, size_t d), void *ctx)
{
    for (size_t b = 0; b < m->n_body; b++) {
        if (m->body[b].s.kind != FT_SUPPORT_RIGID)
            continue;
        for (int f = 0; f < m->body[b].n_f; f++)
            unit(ctx, sy->node_dof[node_of(sy->nx, sy->nn, m->body[b].x[f])]);
    }
    if (clamped_ends)
        for (int e = 0; e < 2; e++) {
            const size_t d = sy->node_dof[e == 0 ? 0 : sy->nn - 1];
            unit(ctx, d);
            unit(ctx, d + 1);
        }
}

typedef struct zband {
    double complex *ab, *rhs;
    size_t ldab, kl, ndof;
} zband;

static void zband_unit(void *ctx, size_t d)
{
    zband *z = ctx;
    const size_t kl = z->kl, ldab = z->ldab;
    for (size_t c = (d > kl ? d - kl : 0); c <= d + kl && c < z->ndof; c++) {
        z->ab[c * ldab + 2 * kl + d - c] = 0.0; /* row d */
        z->ab[d * ldab + 2 * kl + c - d] = 0.0; /* column d */
    }
    z->ab[d * ldab + 2 * kl] = 1.0;
    z->rhs[d] = 0.0;
}

int fm_receptance(const fm_model *m, double omega, double x_load, const double *x_resp,
                  size_t n_resp, double complex *w)
{
    double *xe = malloc((1 + n_resp) * sizeof *xe);
    if (!xe)
        return -1;
    xe[0] = x_load;
    for (size_t j = 0; j < n_resp; j++)
        xe[1 + j] = x_resp[j];
    fm_sys sy;
    const int ra = fm_assemble(m, omega, 0, xe, 1 + n_resp, &sy);
    free(xe);
    if (ra != 0)
        return -1;
    int rc = -1;
    const size_t kl = sy.kl, ndof = sy.ndof, nn = sy.nn;
    const double *nx = sy.nx;
    const size_t *node_dof = sy.node_dof;
    const tlist tl = sy.tl;
    double complex *ab = NULL, *rhs = NULL;
    lapack_int *ipiv = NULL;
    /* band storage for zgbsv: AB(kl + ku + r - c, c), column-major, ldab = 2 kl + ku + 1 */
    const size_t ldab = 3 * kl + 1;
    ab = calloc(ldab * ndof, sizeof *ab);
    rhs = calloc(ndof, sizeof *rhs);
    ipiv = malloc(ndof * sizeof *ipiv);
    if (!ab || !rhs || !ipiv)
        goto out;
    for (size_t i = 0; i < tl.n; i++)
        ab[tl.t[i].c * ldab + 2 * kl + tl.t[i].r - tl.t[i].c] += tl.t[i].v;
    const size_t nl = node_of(nx, nn, x_load);
    rhs[node_dof[nl]] = 1.0;
    /* rigid supports: w = 0 at their nodes (the reaction takes a load applied there) */
    zband z = {ab, rhs, ldab, kl, ndof};
    constrain_dofs(m, &sy, 0, zband_unit, &z);
    lapack_int info = LAPACKE_zgbsv(LAPACK_COL_MAJOR, (lapack_int)ndof, (lapack_int)kl,
                                    (lapack_int)kl, 1, (lapack_complex_double *)ab,
                                    (lapack_int)ldab, ipiv, (lapack_complex_double *)rhs,
                                    (lapack_int)ndof);
    if (info != 0) {
        printf("fm_receptance: zgbsv info %d\n", (int)info);
        goto out;
    }
    for (size_t j = 0; j < n_resp; j++)
        w[j] = rhs[node_dof[node_of(nx, nn, x_resp[j])]];
    rc = 0;
out:
    fm_sys_free(&sy);
    free(ab);
    free(rhs);
    free(ipiv);
    return rc;
}

/* ---- counting natural frequencies of the finite model ---------------------------------- */

/* A lower bound of omega^2 of the fundamental of a rail piece l clamped at both ends (Rayleigh's
 * quotient with Wirtinger's inequality int f^2 <= (l/pi)^2 int f'^2 for f = w, psi vanishing at
 * both ends; docs/theory-bands.md): Timoshenko min(kGA / (2 m (l/pi)^2), EI / (2 m (l/pi)^4 +
 * rho I (l/pi)^2)); rigid in shear EI / (m (l/pi)^4 + rho I (l/pi)^2). */
static double clamped_w2_bound(const ft_rail *r, double l)
{
    const double a = l / M_PI, EI = r->E * r->second_moment, m = r->mass;
    const double rhoI = r->beam == FT_BEAM_EULER_BERNOULLI ? 0.0 : m / r->A * r->second_moment;
    if (r->beam != FT_BEAM_TIMOSHENKO)
        return EI / (m * a * a * a * a + rhoI * a * a);
    const double kGA = r->kappa * r->G * r->A;
    return fmin(kGA / (2.0 * m * a * a), EI / (2.0 * m * a * a * a * a + rhoI * a * a));
}

typedef struct rband {
    double *W;
    size_t kl, ndof;
} rband;

static void rband_unit(void *ctx, size_t d)
{
    rband *z = ctx;
    const size_t ld = z->kl + 1;
    for (size_t j = (d > z->kl ? d - z->kl : 0); j <= d; j++)
        z->W[j * ld + d - j] = 0.0; /* row d, left of the diagonal */
    for (size_t i = d; i <= d + z->kl && i < z->ndof; i++)
        z->W[d * ld + i - d] = 0.0; /* column d, below it */
    z->W[d * ld] = 1.0;
}

/* The negative pivots of L D L^T (no pivoting) of the real symmetric band matrix W (lower band
 * by columns, ld = kl + 1; overwritten): its negative eigenvalues (Sylvester), a zero pivot
 * taken as +tiny (a nearly singular leading minor is followed by a large pivot of the other
 * sign, so the pair counts one whatever round-off gives the small one). */
static long band_ldlt_negcount(double *W, size_t n, size_t kl)
{
    const size_t ld = kl + 1;
    long neg = 0;
    for (size_t j = 0; j < n; j++) {
        double d = W[j * ld];
        if (d == 0.0)
            d = 1e-300;
        neg += d < 0.0;
        const size_t iend = j + kl < n - 1 ? j + kl : n - 1;
        for (size_t i = j + 1; i <= iend; i++) {
            const double lij = W[j * ld + i - j] / d;
            for (size_t k = i; k <= iend; k++)
                W[i * ld + k - i] -= lij * W[j * ld + k - j];
        }
    }
    return neg;
}

double fm_piece_max(const ft_rail *rail, double omega, double l0)
{
    double h = l0;
    while (h > 1e-4 && !(clamped_w2_bound(rail, h) > omega * omega))
        h *= 0.5;
    return h;
}

int fm_count(const fm_model *m, double omega, int clamped_ends, double h_max, long *count)
{
    /* every rail piece shorter than h_max, and clamped-clamped above omega: J0 = 0 (springs
     * and masses are dofs of the model, with no modes of their own) */
    if (!(clamped_w2_bound(&m->rail, h_max) > omega * omega)) {
        printf("fm_count: pieces of %g m may have clamped modes below %g Hz\n", h_max,
               omega / (2 * M_PI));
        return -1;
    }
    size_t nb = 2;
    for (size_t b = 0; b < m->n_body; b++)
        nb += (size_t)m->body[b].n_f;
    double *brk = malloc(nb * sizeof *brk);
    if (!brk)
        return -1;
    size_t k = 0;
    brk[k++] = m->x_left;
    brk[k++] = m->x_right;
    for (size_t b = 0; b < m->n_body; b++)
        for (int f = 0; f < m->body[b].n_f; f++)
            brk[k++] = m->body[b].x[f];
    qsort(brk, k, sizeof *brk, cmp_dbl);
    size_t nx = 0;
    for (size_t i = 0; i + 1 < k; i++)
        nx += (size_t)ceil((brk[i + 1] - brk[i]) / h_max);
    double *xe = malloc((nx + 1) * sizeof *xe);
    if (!xe) {
        free(brk);
        return -1;
    }
    size_t ne = 0;
    for (size_t i = 0; i + 1 < k; i++) {
        const double L = brk[i + 1] - brk[i];
        if (L <= 1e-9)
            continue;
        const size_t np = (size_t)ceil(L / h_max);
        for (size_t j = 1; j < np; j++)
            xe[ne++] = brk[i] + L * (double)j / (double)np;
    }
    free(brk);
    fm_sys sy;
    const int ra = fm_assemble(m, omega, 1, xe, ne, &sy);
    free(xe);
    if (ra != 0)
        return -1;
    const size_t ld = sy.kl + 1;
    double *W = calloc(ld * sy.ndof, sizeof *W);
    if (!W) {
        fm_sys_free(&sy);
        return -1;
    }
    for (size_t i = 0; i < sy.tl.n; i++)
        if (sy.tl.t[i].r >= sy.tl.t[i].c)
            W[sy.tl.t[i].c * ld + sy.tl.t[i].r - sy.tl.t[i].c] += creal(sy.tl.t[i].v);
    rband z = {W, sy.kl, sy.ndof};
    constrain_dofs(m, &sy, clamped_ends, rband_unit, &z);
    *count = band_ldlt_negcount(W, sy.ndof, sy.kl);
    free(W);
    fm_sys_free(&sy);
    return 0;
}
