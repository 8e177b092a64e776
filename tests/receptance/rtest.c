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

static void mat4_mul(const double complex *A, const double complex *B, double complex *C)
{
    double complex R[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double complex acc = 0.0;
            for (int k = 0; k < 4; k++)
                acc += A[4 * i + k] * B[4 * k + j];
            R[4 * i + j] = acc;
        }
    memcpy(C, R, sizeof R);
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
        mat4_mul(B, R, P);
        for (int i = 0; i < 16; i++)
            R[i] = P[i] / (double)n + ((i % 5 == 0) ? 1.0 : 0.0);
    }
    for (int s = 0; s < sq; s++)
        mat4_mul(R, R, R);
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

static size_t node_of(const double *nx, size_t n, double x)
{
    size_t best = (size_t)-1;
    double bd = 1e-9;
    for (size_t i = 0; i < n; i++)
        if (fabs(nx[i] - x) <= bd) {
            bd = fabs(nx[i] - x);
            best = i;
        }
    return best;
}

int fm_receptance(const fm_model *m, double omega, double x_load, const double *x_resp,
                  size_t n_resp, double complex *w)
{
    int rc = -1;
    size_t npos = 3 + n_resp;
    for (size_t b = 0; b < m->n_body; b++)
        npos += (size_t)m->body[b].n_f;
    double *nx = malloc(npos * sizeof *nx);
    owner *own = malloc((npos + m->n_body) * sizeof *own);
    size_t *body_dof = malloc((2 * m->n_body + 1) * sizeof *body_dof);
    int *body_ndof = calloc(m->n_body + 1, sizeof *body_ndof);
    size_t *node_dof = malloc(npos * sizeof *node_dof);
    tlist tl = {NULL, 0, 0, 0};
    double complex *ab = NULL, *rhs = NULL;
    lapack_int *ipiv = NULL;
    if (!nx || !own || !body_dof || !body_ndof || !node_dof)
        goto out;

    /* nodes */
    size_t k = 0;
    nx[k++] = m->x_left;
    nx[k++] = m->x_right;
    nx[k++] = x_load;
    for (size_t j = 0; j < n_resp; j++)
        nx[k++] = x_resp[j];
    for (size_t b = 0; b < m->n_body; b++)
        for (int f = 0; f < m->body[b].n_f; f++)
            nx[k++] = m->body[b].x[f];
    for (size_t i = 0; i < k; i++)
        if (nx[i] < m->x_left - 1e-12 || nx[i] > m->x_right + 1e-12) {
            printf("fm_receptance: position %g outside the rail [%g, %g]\n", nx[i], m->x_left,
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

    /* spans */
    for (size_t i = 0; i + 1 < nn; i++) {
        const double L = nx[i + 1] - nx[i];
        double complex K[16];
        if (m->use_expm) {
            if (fm_span_expm(&m->rail, omega, L, 0, K) != 0)
                goto out;
        } else {
            fm_span_eb(&m->rail, omega, L, 0, K);
        }
        const size_t d[4] = {node_dof[i], node_dof[i] + 1, node_dof[i + 1], node_dof[i + 1] + 1};
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                tadd(&tl, d[r], d[c], K[4 * r + c]);
    }
    /* supports */
    const double w2 = omega * omega;
    for (size_t b = 0; b < m->n_body; b++) {
        const fm_body *bd = &m->body[b];
        const ft_support *s = &bd->s;
        const double complex kp = fm_spring(&s->pad, omega);
        size_t wf[2];
        for (int f = 0; f < bd->n_f; f++) {
            const size_t nd = node_of(nx, nn, bd->x[f]);
            if (nd == (size_t)-1)
                goto out;
            wf[f] = node_dof[nd];
        }
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        if (body_ndof[b] == 0) {
            for (int f = 0; f < bd->n_f; f++)
                tadd(&tl, wf[f], wf[f], kp);
            continue;
        }
        const size_t z = body_dof[b], th = body_dof[b] + 1;
        const int pitch = body_ndof[b] == 2;
        const double complex kb = fm_spring(&s->ballast, omega);
        const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
        for (int f = 0; f < bd->n_f; f++) {
            /* pad: kp (w_f - z - a_f theta)^2 / 2 */
            const double arm = bd->x[f] - bd->xc;
            const size_t dd[3] = {wf[f], z, th};
            const double v[3] = {1.0, -1.0, pitch ? -arm : 0.0};
            tadd_spring(&tl, dd, v, pitch ? 3 : 2, kp);
        }
        tadd(&tl, z, z, -w2 * ms);
        if (pitch) {
            const double J = s->has_sleeper ? s->sleeper_pitch_inertia : 0.0;
            tadd(&tl, th, th, -w2 * J);
            if (bd->ballast_split) {
                for (int f = 0; f < 2; f++) {
                    const double arm = bd->x[f] - bd->xc;
                    const size_t dd[2] = {z, th};
                    const double v[2] = {1.0, arm};
                    tadd_spring(&tl, dd, v, 2, kb / 2.0);
                }
            } else {
                tadd(&tl, z, z, kb);
                tadd(&tl, th, th, fm_spring(&s->ballast_pitch, omega));
            }
        } else {
            tadd(&tl, z, z, kb);
        }
    }
    if (tl.oom)
        goto out;

    /* band storage for zgbsv: AB(kl + ku + r - c, c), column-major, ldab = 2 kl + ku + 1 */
    size_t kl = 1;
    for (size_t i = 0; i < tl.n; i++) {
        const size_t d = tl.t[i].r > tl.t[i].c ? tl.t[i].r - tl.t[i].c : tl.t[i].c - tl.t[i].r;
        kl = d > kl ? d : kl;
    }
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
    /* rigid supports: w = 0 at their nodes (row and column replaced by the identity; the
     * reaction takes a load applied there) */
    for (size_t b = 0; b < m->n_body; b++) {
        if (m->body[b].s.kind != FT_SUPPORT_RIGID)
            continue;
        for (int f = 0; f < m->body[b].n_f; f++) {
            const size_t d = node_dof[node_of(nx, nn, m->body[b].x[f])];
            for (size_t c = (d > kl ? d - kl : 0); c <= d + kl && c < ndof; c++) {
                ab[c * ldab + 2 * kl + d - c] = 0.0;  /* row d */
                ab[d * ldab + 2 * kl + c - d] = 0.0;  /* column d */
            }
            ab[d * ldab + 2 * kl] = 1.0;
            rhs[d] = 0.0;
        }
    }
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
    free(nx);
    free(own);
    free(body_dof);
    free(body_ndof);
    free(node_dof);
    free(tl.t);
    free(ab);
    free(rhs);
    free(ipiv);
    return rc;
}
