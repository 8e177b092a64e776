/* Time integration of the finite track (docs/theory-time-domain.md, "Integration"): Newmark
 * average acceleration with one CHOLMOD factor per run, in the state (u, p, q); the per-step
 * product M p + C q in diagonal storage; cached unit-load responses for the forces that act
 * through the shape functions of a point; the start at rest. */
#include "timedomain/td_run.h"
#include "util/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#define TRIM 1e-20            /* column entries below TRIM * max are dropped: exact to round-off */
#define TINY 1e-200           /* state values below this are flushed to zero (see advance) */

/* Denormal numbers: the unit-load responses and the far field of the implicit scheme decay
 * exponentially and would pass through the denormal range, whose arithmetic is 100x slower on
 * x86. The runs switch flush-to-zero and denormals-are-zero on for their own thread and restore
 * the caller's setting at the end (values below 1e-308 are irrelevant here). */
void ft__td_fpu_enter(fpu_state *s)
{
#if defined(__SSE2__)
    s->csr = _mm_getcsr();
    _mm_setcsr(s->csr | 0x8040u); /* FTZ | DAZ */
#else
    s->csr = 0;
#endif
}

void ft__td_fpu_leave(const fpu_state *s)
{
#if defined(__SSE2__)
    _mm_setcsr(s->csr);
#else
    (void)s;
#endif
}

void ft__td_run_free(td_run *R)
{
    free(R->C);
    free(R->Cd);
    ft__td_factor_free(&R->F);
    ft__td_mx_run_free(R);
    FT__FREE_ALL(R->mem, R->work, R->Y, R->Ylo, R->hG);
    for (int k = 0; k < N_COLS; k++)
        free(R->cols[k].x);
    memset(R, 0, sizeof *R);
}

static void trim_range(const double *x, size_t n, size_t *lo, size_t *hi)
{
    double mx = 0.0;
    for (size_t i = 0; i < n; i++)
        mx = fmax(mx, fabs(x[i]));
    const double thr = TRIM * mx;
    size_t a = 0, b = n;
    while (a < n && fabs(x[a]) <= thr)
        a++;
    while (b > a && fabs(x[b - 1]) <= thr)
        b--;
    *lo = a;
    *hi = b;
}

/* C = Cv + Ce / wref, its diagonal storage, the factor of K_eff = K + a0 M + a1 C and what
 * depends on the factor: the hanging sleepers' columns Y; the cached unit-load responses are
 * dropped. The state (u, p, q) does not depend on C (p = a0 u + a2 v + a, q = a1 u + v), so a
 * run may switch its damping between steps (moving.c, the damped start). */
ft_status ft__td_run_set_damping(td_run *R, ft_time_domain_plan *p, double wref)
{
    const size_t n = R->n, nnz = p->pat.nnz, m = p->n_hang;
    double *Ke = malloc(nnz * sizeof *Ke);
    if (!Ke)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    R->wref = wref;
    for (size_t q = 0; q < nnz; q++) {
        R->C[q] = p->Cv[q] + p->Ce[q] / wref;
        Ke[q] = p->K[q] + R->a0 * p->M[q] + R->a1 * R->C[q];
    }
    ft__td_factor_free(&R->F);
    free(R->Cd);
    R->Cd = NULL;
    /* the Maxwell branches' trapezoidal stiffness (maxwell.c; a damping switch keeps their
     * forces) */
    ft_status st = ft__td_mx_run_init(R, Ke) != 0 ? FT_ERR_NOMEM : FT_OK;
    if (st == FT_OK)
        st = ft__td_factor_build(&R->F, &p->pat, Ke, &p->ord);
    free(Ke);
    if (st == FT_OK && !(R->Cd = ft__td_dia_values(&p->dia, &p->pat, R->C)))
        st = FT_ERR_NOMEM;
    if (st == FT_OK && !R->work) {
        R->work = malloc(R->F.work_len * sizeof *R->work);
        if (!R->work)
            st = FT_ERR_NOMEM;
    }
    if (st != FT_OK)
        return ft__td_fail(p, st, st == FT_ERR_NOMEM ? "out of memory"
                           : "the effective matrix is not positive definite");
    for (int k = 0; k < N_COLS; k++)
        R->cols[k].dof = -1;
    for (size_t j = 0; j < m; j++) {
        double *y = R->Y + j * n;
        memset(y, 0, n * sizeof *y);
        ft__td_hang_load(&p->hang[j], y, 1.0);
        ft__td_factor_solve(&R->F, y, R->work);
        trim_range(y, n, &R->Ylo[j], &R->Yhi[j]);
    }
    for (size_t j = 0; j < m; j++)
        for (size_t k = 0; k < m; k++)
            R->hG[j * m + k] = ft__td_hang_coord(&p->hang[j], R->Y + k * n);
    return FT_OK;
}

/* Factor K + a0 M + a1 C for the step dt and the loss-factor mapping omega_ref. */
ft_status ft__td_run_init(td_run *R, ft_time_domain_plan *p, double dt, double wref)
{
    memset(R, 0, sizeof *R);
    R->p = p;
    const size_t n = p->n_dof, nnz = p->pat.nnz;
    R->n = n;
    R->dt = dt;
    R->a0 = 4.0 / (dt * dt);
    R->a1 = 2.0 / dt;
    R->a2 = 4.0 / dt;
    R->C = malloc(nnz * sizeof *R->C);
    R->mem = malloc(5 * n * sizeof *R->mem);
    const size_t m = p->n_hang;
    if (m) {
        R->Y = malloc(m * n * sizeof *R->Y);
        R->Ylo = malloc(2 * m * sizeof *R->Ylo);
        R->hG = malloc((m * m + 5 * m) * sizeof *R->hG);
    }
    int bad = !R->C || !R->mem || (m && (!R->Y || !R->Ylo || !R->hG));
    for (int k = 0; k < N_COLS && !bad; k++) {
        R->cols[k].x = malloc(n * sizeof *R->cols[k].x);
        R->cols[k].dof = -1;
        bad = !R->cols[k].x;
    }
    if (bad) {
        ft__td_run_free(R);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    R->u = R->mem;
    R->pp = R->mem + n;
    R->qq = R->mem + 2 * n;
    R->x = R->mem + 3 * n;
    R->zero = R->mem + 4 * n;
    memset(R->mem, 0, 5 * n * sizeof *R->mem);
    if (m) {
        R->Yhi = R->Ylo + m;
        R->hzA = R->hG + m * m;
        R->hcw = R->hzA + m;
        R->hs = R->hcw + m;
        R->hoff = R->hs + m;
        R->hF = R->hoff + m;
    }
    const ft_status st = ft__td_run_set_damping(R, p, wref);
    if (st != FT_OK)
        ft__td_run_free(R);
    return st;
}

/* The unit-load response of a dof, cached. */
const td_col *ft__td_get_col(td_run *R, long dof, const long keep[4])
{
    R->clock++;
    for (int k = 0; k < N_COLS; k++)
        if (R->cols[k].dof == dof) {
            R->cols[k].stamp = R->clock;
            return &R->cols[k];
        }
    int best = -1;
    for (int k = 0; k < N_COLS; k++) {
        const long d = R->cols[k].dof;
        if (d == keep[0] || d == keep[1] || d == keep[2] || d == keep[3])
            if (d >= 0)
                continue;
        if (best < 0 || R->cols[k].stamp < R->cols[best].stamp)
            best = k;
    }
    td_col *c = &R->cols[best];
    memset(c->x, 0, R->n * sizeof *c->x);
    c->x[dof] = 1.0;
    ft__td_factor_solve(&R->F, c->x, R->work);
    trim_range(c->x, R->n, &c->lo, &c->hi);
    c->dof = dof;
    c->stamp = R->clock;
    return c;
}

/* The state at rest at displacements u (v = a = 0). */
static void set_pq(td_run *R)
{
    const size_t n = R->n;
    for (size_t i = 0; i < n; i++) {
        R->pp[i] = R->a0 * R->u[i];
        R->qq[i] = R->a1 * R->u[i];
    }
}

/* y[j] = f[j] + sum over the diagonals of the band of (M p + C q)_j, gathered row by row (the
 * matrices are symmetric: diagonal d >= 0 holds (i, i + d), read for row i and row i + d); rows
 * [j0, j1) with every neighbour inside [0, n) when `inner`. */
#define GATHER_ROW(j, BW)                                                                    \
    do {                                                                                     \
        double acc = (f ? f[j] : 0.0) + m0[j] * pp[j] + c0[j] * qq[j];                      \
        for (int d = 1; d <= (BW); d++) {                                                    \
            const double *md = m0 + (size_t)d * n, *cd = c0 + (size_t)d * n;                 \
            if (j + (size_t)d < n)                                                           \
                acc += md[j] * pp[j + (size_t)d] + cd[j] * qq[j + (size_t)d];                \
            if (j >= (size_t)d)                                                              \
                acc += md[j - (size_t)d] * pp[j - (size_t)d] + cd[j - (size_t)d] * qq[j - (size_t)d]; \
        }                                                                                    \
        x[j] = acc;                                                                          \
    } while (0)

/* Rows [4, n - 4) of the product for half bandwidth 4 (the beam's band: two dofs per node, a
 * sleeper between), written out so that the loop vectorises. */
TD_KERNEL static void gather_bw4(size_t n, const double *restrict fr, const double *restrict m0,
                                 const double *restrict c0, const double *restrict pp,
                                 const double *restrict qq, double *restrict x)
{
    const double *restrict m1 = m0 + n, *restrict m2 = m0 + 2 * n, *restrict m3 = m0 + 3 * n,
                 *restrict m4 = m0 + 4 * n;
    const double *restrict c1 = c0 + n, *restrict c2 = c0 + 2 * n, *restrict c3 = c0 + 3 * n,
                 *restrict c4 = c0 + 4 * n;
    for (size_t j = 4; j < n - 4; j++) {
        double acc = fr[j] + m0[j] * pp[j] + c0[j] * qq[j];
        acc += m1[j] * pp[j + 1] + c1[j] * qq[j + 1] + m1[j - 1] * pp[j - 1] + c1[j - 1] * qq[j - 1];
        acc += m2[j] * pp[j + 2] + c2[j] * qq[j + 2] + m2[j - 2] * pp[j - 2] + c2[j - 2] * qq[j - 2];
        acc += m3[j] * pp[j + 3] + c3[j] * qq[j + 3] + m3[j - 3] * pp[j - 3] + c3[j - 3] * qq[j - 3];
        acc += m4[j] * pp[j + 4] + c4[j] * qq[j + 4] + m4[j - 4] * pp[j - 4] + c4[j - 4] * qq[j - 4];
        x[j] = acc;
    }
}

/* x = f + M p + C q for any half bandwidth: diagonal by diagonal (each symmetric diagonal
 * d > 0 used for (i, i + d) and (i + d, i)), in blocks of 512 rows that keep x in the
 * first-level cache; every inner loop is unit-stride and vectorises. */
TD_KERNEL static void scatter_band(size_t n, int bw, const double *f, const double *restrict m0,
                                   const double *restrict c0, const double *restrict pp,
                                   const double *restrict qq, double *restrict x)
{
    if (f)
        memcpy(x, f, n * sizeof *x);
    else
        memset(x, 0, n * sizeof *x);
    for (size_t b0 = 0; b0 < n; b0 += 512) {
        const size_t b1 = b0 + 512 < n ? b0 + 512 : n;
        for (size_t i = b0; i < b1; i++)
            x[i] += m0[i] * pp[i] + c0[i] * qq[i];
        for (int d = 1; d <= bw; d++) {
            const double *restrict md = m0 + (size_t)d * n;
            const double *restrict cd = c0 + (size_t)d * n;
            const size_t e = b1 + (size_t)d <= n ? b1 : n - (size_t)d;
            for (size_t i = b0; i < e; i++)
                x[i] += md[i] * pp[i + (size_t)d] + cd[i] * qq[i + (size_t)d];
            for (size_t i = b0; i < e; i++)
                x[i + (size_t)d] += md[i] * pp[i] + cd[i] * qq[i];
        }
    }
}

/* x = K_eff^-1 (f + M p + C q); the product in diagonal storage (vectorised). */
TD_KERNEL void ft__td_predict(td_run *R, const double *f)
{
    const ft_time_domain_plan *p = R->p;
    const td_dia *D = &p->dia;
    const size_t n = R->n;
    const int bw = D->bw;
    double *restrict x = R->x;
    const double *restrict pp = R->pp, *restrict qq = R->qq;
    const double *restrict m0 = p->Md + (size_t)bw * n, *restrict c0 = R->Cd + (size_t)bw * n;
    const size_t b = (size_t)bw;
    if (bw == 4 && n > 8) {
        for (size_t j = 0; j < 4; j++)
            GATHER_ROW(j, 4);
        /* f = 0 is read from a zero row so that the loop has no branch */
        gather_bw4(n, f ? f : R->zero, m0, c0, pp, qq, x);
        for (size_t j = n - 4; j < n; j++)
            GATHER_ROW(j, 4);
    } else {
        scatter_band(n, bw, f, m0, c0, pp, qq, x);
    }
    (void)b;
    for (size_t k = 0; k < D->nx; k++) {
        const size_t q = D->xq[k];
        x[D->xr[k]] += p->M[q] * pp[D->xc[k]] + R->C[q] * qq[D->xc[k]];
    }
    ft__td_factor_solve(&R->F, x, R->work);
}

/* Newmark update with the new displacements R->x. The average-acceleration rule
 * v' = a1 (u' - u) - v, a' = a0 (u' - u) - a2 v - a turns the right-hand-side vectors
 * p = a0 u + a2 v + a and q = a1 u + v into p' = 4 a0 u' - a2 q - p and q' = 2 a1 u' - q (with
 * a1 a2 = 2 a0), so the state is (u, p, q): v = q - a1 u and a = p - a0 u - a2 v when needed.
 * The new displacements become u by swapping the two arrays. */
TD_KERNEL void ft__td_advance(td_run *R)
{
    const size_t n = R->n;
    const double c4 = 4.0 * R->a0, c2 = 2.0 * R->a1, a2 = R->a2;
    const double *restrict x = R->x;
    double *restrict pp = R->pp, *restrict qq = R->qq;
#if defined(__SSE2__)
    /* denormals are flushed by the processor (fpu_enter) */
    for (size_t i = 0; i < n; i++) {
        const double xi = x[i], q = qq[i];
        pp[i] = c4 * xi - a2 * q - pp[i];
        qq[i] = c2 * xi - q;
    }
#else
    /* values below TINY (SI units) are flushed to zero: the implicit scheme spreads every
     * disturbance instantly with exponential decay, and far from it the state would otherwise
     * fill with denormal numbers, whose arithmetic is very slow */
    for (size_t i = 0; i < n; i++) {
        const double xi = x[i], q = qq[i];
        const double pn = c4 * xi - a2 * q - pp[i], qn = c2 * xi - q;
        pp[i] = fabs(pn) < TINY ? 0.0 : pn;
        qq[i] = fabs(qn) < TINY ? 0.0 : qn;
    }
#endif
    double *t = R->u;
    R->u = R->x;
    R->x = t;
}

void ft__td_shape_at(const ft_time_domain_plan *p, double x, size_t hint, int bubble,
                     point_shape *ps)
{
    ps->e = ft__td_find_element(p, x, hint, &ps->xi);
    const td_elem *el = &p->elem[ps->e];
    const td_shape *sh = &p->shapes[el->shape];
    ft__td_shape_eval(sh, ps->xi, ps->N, NULL);
    ps->dof = el->dof;
    for (int k = 0; k < 4; k++)
        if (el->dof[k] < 0)
            ps->N[k] = 0.0;
    ps->bubble = bubble ? ft__td_bubble(&p->beam, sh->L, ps->xi, ps->xi) : 0.0;
}

double ft__td_interp(const point_shape *ps, const double *u)
{
    double w = 0.0;
    for (int k = 0; k < 4; k++)
        if (ps->dof[k] >= 0)
            w += ps->N[k] * u[ps->dof[k]];
    return w;
}

/* Add the response to the force F at the point ps (through the element's shape functions, by
 * superposition of the cached unit-load responses K_eff^-1 e_k) to R->x. */
void ft__td_add_point_force(td_run *R, const point_shape *ps, double F)
{
    if (F == 0.0)
        return;
    for (int k = 0; k < 4; k++)
        if (ps->dof[k] >= 0 && ps->N[k] != 0.0) {
            const td_col *c = ft__td_get_col(R, ps->dof[k], ps->dof);
            const double fk = F * ps->N[k];
            for (size_t i = c->lo; i < c->hi; i++)
                R->x[i] += fk * c->x[i];
        }
}

/* The run's start: at rest in the static equilibrium under the loads f (NULL: none) and the
 * point force F through the shape functions of ps. */
ft_status ft__td_start_at_rest(ft_time_domain_plan *p, td_run *R, const double *f,
                               const point_shape *ps, double F)
{
    if (f)
        memcpy(R->x, f, R->n * sizeof *R->x);
    else
        memset(R->x, 0, R->n * sizeof *R->x);
    for (int k = 0; k < 4; k++)
        if (ps->dof[k] >= 0)
            R->x[ps->dof[k]] += F * ps->N[k];
    const ft_status st = ft__td_static_solve(p, R->x, R->work);
    if (st == FT_OK) {
        memcpy(R->u, R->x, R->n * sizeof *R->u);
        set_pq(R);
        ft__td_mx_start(R);
    }
    return st;
}
