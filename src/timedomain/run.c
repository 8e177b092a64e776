/* Time integration of the finite track (docs/theory-time-domain.md, "Integration" and
 * "Contact"): Newmark average acceleration with one CHOLMOD factor per run, the moving Hertz
 * contact by superposition, unilateral hanging-sleeper ballast, the stationary harmonic force
 * and the static load. */
#include "timedomain/td_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#define N_COLS 8              /* cached unit-load responses (element dofs under the wheel) */
#define TRIM 1e-20            /* column entries below TRIM * max are dropped: exact to round-off */
#define CONTACT_MAX_IT 500
#define CONTACT_TOL 1e-13
#define TINY 1e-200           /* state values below this are flushed to zero (see advance) */
#define MIN_SPP_HARMONIC 16   /* harmonic runs: at least 16 steps per period */
/* The auto run-in: the wheel starts in static equilibrium, and the start excites the wheel on
 * the track (its P2-like mode, ~50-100 Hz, decays with a time constant of ~45 ms on the
 * standard track): after 0.3 s its trace in the peak forces is below 0.5 % (after 0.05 s it
 * was 10 % at 100 km/h). */
#define RUN_IN_S 0.3

typedef struct td_col {
    long dof;
    double *x;
    size_t lo, hi;
    unsigned long stamp;
} td_col;

typedef struct td_run {
    const ft_time_domain_plan *p;
    size_t n;
    double dt, a0, a1, a2, wref;
    double *C;              /* Cv + Ce / wref */
    double *Cd;             /* C in diagonal storage */
    td_factor F;
    double *mem;            /* the state vectors below, one allocation */
    double *u, *pp, *qq, *x, *zero, *work;
    td_col cols[N_COLS];
    unsigned long clock;
    double *Y;              /* n_hang columns K_eff^-1 e_j */
    size_t *Ylo, *Yhi;
    /* per-step contact data of the hanging sleepers */
    double *hG, *hzA, *hcw, *hs, *hoff, *hF;
} td_run;

/* Denormal numbers: the unit-load responses and the far field of the implicit scheme decay
 * exponentially and would pass through the denormal range, whose arithmetic is 100x slower on
 * x86. The runs switch flush-to-zero and denormals-are-zero on for their own thread and restore
 * the caller's setting at the end (values below 1e-308 are irrelevant here). */
typedef struct fpu_state {
    unsigned int csr;
} fpu_state;

static void fpu_enter(fpu_state *s)
{
#if defined(__SSE2__)
    s->csr = _mm_getcsr();
    _mm_setcsr(s->csr | 0x8040u); /* FTZ | DAZ */
#else
    s->csr = 0;
#endif
}

static void fpu_leave(const fpu_state *s)
{
#if defined(__SSE2__)
    _mm_setcsr(s->csr);
#else
    (void)s;
#endif
}

static void run_free(td_run *R)
{
    free(R->C);
    free(R->Cd);
    ft__td_factor_free(&R->F);
    free(R->mem);
    free(R->work);
    free(R->Y);
    free(R->Ylo);
    free(R->hG);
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

/* Factor K + a0 M + a1 C for the step dt and the loss-factor mapping omega_ref. */
static ft_status run_init(td_run *R, ft_time_domain_plan *p, double dt, double wref)
{
    memset(R, 0, sizeof *R);
    R->p = p;
    const size_t n = p->n_dof, nnz = p->pat.nnz;
    R->n = n;
    R->dt = dt;
    R->a0 = 4.0 / (dt * dt);
    R->a1 = 2.0 / dt;
    R->a2 = 4.0 / dt;
    R->wref = wref;
    R->C = malloc(nnz * sizeof *R->C);
    double *Ke = malloc(nnz * sizeof *Ke);
    R->mem = malloc(5 * n * sizeof *R->mem);
    const size_t m = p->n_hang;
    if (m) {
        R->Y = malloc(m * n * sizeof *R->Y);
        R->Ylo = malloc(2 * m * sizeof *R->Ylo);
        R->hG = malloc((m * m + 5 * m) * sizeof *R->hG);
    }
    int bad = !R->C || !Ke || !R->mem || (m && (!R->Y || !R->Ylo || !R->hG));
    for (int k = 0; k < N_COLS && !bad; k++) {
        R->cols[k].x = malloc(n * sizeof *R->cols[k].x);
        R->cols[k].dof = -1;
        bad = !R->cols[k].x;
    }
    if (bad) {
        free(Ke);
        run_free(R);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    R->u = R->mem;
    R->pp = R->mem + n;
    R->qq = R->mem + 2 * n;
    R->x = R->mem + 3 * n;
    R->zero = R->mem + 4 * n;
    memset(R->mem, 0, 5 * n * sizeof *R->mem);
    for (size_t q = 0; q < nnz; q++) {
        R->C[q] = p->Cv[q] + p->Ce[q] / wref;
        Ke[q] = p->K[q] + R->a0 * p->M[q] + R->a1 * R->C[q];
    }
    ft_status st = ft__td_factor_build(&R->F, &p->pat, Ke, &p->ord);
    free(Ke);
    if (st == FT_OK && !(R->Cd = ft__td_dia_values(&p->dia, &p->pat, R->C)))
        st = FT_ERR_NOMEM;
    if (st == FT_OK) {
        R->work = malloc(R->F.work_len * sizeof *R->work);
        if (!R->work)
            st = FT_ERR_NOMEM;
    }
    if (st != FT_OK) {
        run_free(R);
        return ft__td_fail(p, st, st == FT_ERR_NOMEM ? "out of memory"
                                                 : "the effective matrix is not positive definite");
    }
    if (m) {
        R->Yhi = R->Ylo + m;
        R->hzA = R->hG + m * m;
        R->hcw = R->hzA + m;
        R->hs = R->hcw + m;
        R->hoff = R->hs + m;
        R->hF = R->hoff + m;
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
    }
    return FT_OK;
}

/* The unit-load response of a dof, cached. */
static const td_col *get_col(td_run *R, long dof, const long keep[4])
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
TD_KERNEL static void predict(td_run *R, const double *f)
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
TD_KERNEL static void advance(td_run *R)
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

/* The velocity of dof i in the current state. */
static double velocity(const td_run *R, long i)
{
    return R->qq[i] - R->a1 * R->u[i];
}

/* Hertz: P = C_H delta^1.5 with delta = d0 - phi P, zero in tension. Solves
 * g(delta) = delta + phi C_H delta^1.5 - d0 = 0 by Newton from the right: g is increasing and
 * convex, so the iterates decrease monotonically to the root. */
static double hertz_solve(double d0, double phi, double CH)
{
    if (!(d0 > 0.0))
        return 0.0;
    const double b = phi * CH;
    double d = fmin(d0, pow(d0 / b, 2.0 / 3.0));
    for (int it = 0; it < 100; it++) {
        const double s = sqrt(d);
        const double g = d + b * d * s - d0;
        const double dn = d - g / (1.0 + 1.5 * b * s);
        if (!(dn > 0.0)) {
            d *= 0.5;
            continue;
        }
        if (fabs(dn - d) <= 1e-15 * d0) {
            d = dn;
            break;
        }
        d = dn;
    }
    return CH * d * sqrt(d);
}

/* Unilateral Kelvin ballast: force F = max(0, s (z - gap) + off) while z > gap, else 0, with
 * z = zA - G F (G > 0). Returns F (the maximal monotone graph is solved exactly). */
static double kelvin_solve(double zA, double G, double s, double off, double gap)
{
    if (!(zA > gap))
        return 0.0;
    const double Fl = (s * (zA - gap) + off) / (1.0 + s * G);
    if (!(Fl > 0.0))
        return 0.0;
    if (zA - G * Fl > gap)
        return Fl;
    return (zA - gap) / G; /* resting at the gap: z = gap */
}

/* The coupled contact problem of one step: the wheel (if d0 is finite) and the hanging
 * sleepers, by nonlinear Gauss-Seidel (each scalar problem exactly; the problem is monotone
 * with a symmetric positive definite flexibility, so the sweeps converge). */
static int contact_solve(td_run *R, int wheel, double d0, double phi, double CH, double *P)
{
    const size_t m = R->p->n_hang;
    double Pw = 0.0;
    if (m == 0) {
        *P = wheel ? hertz_solve(d0, phi, CH) : 0.0;
        return 0;
    }
    double *F = R->hF;
    for (size_t j = 0; j < m; j++)
        F[j] = 0.0;
    for (int it = 0; it < CONTACT_MAX_IT; it++) {
        double change = 0.0, scale = 1.0;
        if (wheel) {
            double dd = d0;
            for (size_t j = 0; j < m; j++)
                dd += R->hcw[j] * F[j];
            const double Pn = hertz_solve(dd, phi, CH);
            change = fmax(change, fabs(Pn - Pw));
            scale = fmax(scale, Pn);
            Pw = Pn;
        }
        for (size_t j = 0; j < m; j++) {
            double z = R->hzA[j] + (wheel ? R->hcw[j] * Pw : 0.0);
            for (size_t k = 0; k < m; k++)
                if (k != j)
                    z -= R->hG[j * m + k] * F[k];
            const double Fn = kelvin_solve(z, R->hG[j * m + j], R->hs[j], R->hoff[j],
                                           R->p->hang[j].settlement);
            change = fmax(change, fabs(Fn - F[j]));
            scale = fmax(scale, Fn);
            F[j] = Fn;
        }
        if (change <= CONTACT_TOL * scale) {
            *P = Pw;
            return 0;
        }
    }
    *P = Pw;
    return -1;
}

/* Set the Kelvin parameters of the hanging sleepers for this step (before the update). */
static void hang_params(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t j = 0; j < p->n_hang; j++) {
        const td_hang *h = &p->hang[j];
        const double c = h->c_visc + h->k_loss / R->wref;
        const double z = ft__td_hang_coord(h, R->u);
        const double zd = velocity(R, h->dof) + (h->dof2 >= 0 ? h->arm * velocity(R, h->dof2) : 0.0);
        R->hs[j] = h->k + R->a1 * c;
        R->hoff[j] = c * (R->a1 * (h->settlement - z) - zd);
        R->hzA[j] = ft__td_hang_coord(h, R->x);
    }
}

static void hang_apply(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t j = 0; j < p->n_hang; j++) {
        const double F = R->hF[j];
        if (F == 0.0)
            continue;
        const double *y = R->Y + j * R->n;
        for (size_t i = R->Ylo[j]; i < R->Yhi[j]; i++)
            R->x[i] -= F * y[i];
    }
}

/* ---- static solutions --------------------------------------------------------------------- */

/* Small dense SPD solve (Cholesky), A m x m row-major, overwritten; b overwritten by x. */
static int dense_spd_solve(double *A, double *b, size_t m)
{
    for (size_t j = 0; j < m; j++) {
        double d = A[j * m + j];
        for (size_t k = 0; k < j; k++)
            d -= A[j * m + k] * A[j * m + k];
        if (!(d > 0.0))
            return -1;
        d = sqrt(d);
        A[j * m + j] = d;
        for (size_t i = j + 1; i < m; i++) {
            double s = A[i * m + j];
            for (size_t k = 0; k < j; k++)
                s -= A[i * m + k] * A[j * m + k];
            A[i * m + j] = s / d;
        }
    }
    for (size_t i = 0; i < m; i++) {
        double s = b[i];
        for (size_t k = 0; k < i; k++)
            s -= A[i * m + k] * b[k];
        b[i] = s / A[i * m + i];
    }
    for (size_t i = m; i-- > 0;) {
        double s = b[i];
        for (size_t k = i + 1; k < m; k++)
            s -= A[k * m + i] * b[k];
        b[i] = s / A[i * m + i];
    }
    return 0;
}

/* u = K^-1 rhs with the hanging sleepers' unilateral ballast (active set on the exact static
 * flexibility). rhs is overwritten by u. */
static ft_status static_solve(ft_time_domain_plan *p, double *rhs, double *work)
{
    ft__td_factor_solve(&p->Kst, rhs, work);
    const size_t m = p->n_hang, n = p->n_dof;
    if (m == 0)
        return FT_OK;
    double *Y = malloc(m * n * sizeof *Y);
    double *G = malloc((3 * m * m + 3 * m) * sizeof *G);
    int *act = calloc(m, sizeof *act);
    if (!Y || !G || !act) {
        free(Y);
        free(G);
        free(act);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    double *A = G + m * m, *b = A + m * m, *F = b + m, *zA = F + m;
    for (size_t j = 0; j < m; j++) {
        double *y = Y + j * n;
        memset(y, 0, n * sizeof *y);
        ft__td_hang_load(&p->hang[j], y, 1.0);
        ft__td_factor_solve(&p->Kst, y, work);
    }
    for (size_t j = 0; j < m; j++) {
        zA[j] = ft__td_hang_coord(&p->hang[j], rhs);
        for (size_t k = 0; k < m; k++)
            G[j * m + k] = ft__td_hang_coord(&p->hang[j], Y + k * n);
        act[j] = zA[j] > p->hang[j].settlement;
    }
    ft_status st = FT_ERR_NUMERIC;
    for (int it = 0; it < 4 * (int)m + 10; it++) {
        /* (1/k + G_AA) F_A = (zA - gap)_A */
        size_t na = 0, idx[256];
        for (size_t j = 0; j < m && na < 256; j++)
            if (act[j])
                idx[na++] = j;
        for (size_t r = 0; r < na; r++) {
            for (size_t c = 0; c < na; c++)
                A[r * na + c] = G[idx[r] * m + idx[c]] + (r == c ? 1.0 / p->hang[idx[r]].k : 0.0);
            b[r] = zA[idx[r]] - p->hang[idx[r]].settlement;
        }
        if (na && dense_spd_solve(A, b, na) != 0)
            break;
        for (size_t j = 0; j < m; j++)
            F[j] = 0.0;
        for (size_t r = 0; r < na; r++)
            F[idx[r]] = b[r];
        int changed = 0;
        for (size_t j = 0; j < m; j++) {
            double z = zA[j];
            for (size_t k = 0; k < m; k++)
                z -= G[j * m + k] * F[k];
            if (act[j] && F[j] < 0.0) {
                act[j] = 0;
                changed = 1;
            } else if (!act[j] && z > p->hang[j].settlement * (1.0 + 1e-12)) {
                act[j] = 1;
                changed = 1;
            }
        }
        if (!changed) {
            st = FT_OK;
            break;
        }
    }
    if (st == FT_OK) {
        for (size_t j = 0; j < m; j++)
            if (F[j] != 0.0)
                for (size_t i = 0; i < n; i++)
                    rhs[i] -= F[j] * Y[j * n + i];
    } else {
        ft__td_fail(p, st, "static equilibrium with hanging sleepers: the active-set iteration failed");
    }
    free(Y);
    free(G);
    free(act);
    return st;
}

/* ---- the moving wheel --------------------------------------------------------------------- */

static double auto_omega_ref(const ft_time_domain_plan *p, double V)
{
    const ft_time_domain_surface *s = &p->req.rail_surface;
    double f = 100.0;
    if (s->kind == FT_TD_SURFACE_CORRUGATION || s->kind == FT_TD_SURFACE_UNIMODAL
        || s->kind == FT_TD_SURFACE_BIMODAL)
        f = V / s->wavelength;
    f = fmin(fmax(f, 20.0), p->f_max);
    return 2.0 * M_PI * f;
}

typedef struct vehicle_state {
    int two;                /* with a body */
    double z[2], vz[2], az[2];
    double Ke[4], Kinv[4];  /* effective 2x2 and its inverse */
    double Mv[2], kv, cv, g;
} vehicle_state;

static void vehicle_init(vehicle_state *vs, const ft_time_domain_vehicle *veh, const td_run *R,
                         double g, double zw0)
{
    memset(vs, 0, sizeof *vs);
    vs->two = veh->body_mass > 0.0;
    vs->Mv[0] = veh->wheel_mass;
    vs->Mv[1] = veh->body_mass;
    vs->kv = vs->two ? veh->primary_stiffness : 0.0;
    vs->cv = vs->two ? veh->primary_damping : 0.0;
    vs->g = g;
    vs->z[0] = zw0;
    vs->z[1] = vs->two ? zw0 + veh->body_mass * g / veh->primary_stiffness : 0.0;
    const double kk = vs->kv + R->a1 * vs->cv;
    vs->Ke[0] = kk + R->a0 * vs->Mv[0];
    vs->Ke[1] = vs->Ke[2] = -kk;
    vs->Ke[3] = kk + R->a0 * vs->Mv[1];
    if (vs->two) {
        const double det = vs->Ke[0] * vs->Ke[3] - vs->Ke[1] * vs->Ke[2];
        vs->Kinv[0] = vs->Ke[3] / det;
        vs->Kinv[1] = -vs->Ke[1] / det;
        vs->Kinv[2] = -vs->Ke[2] / det;
        vs->Kinv[3] = vs->Ke[0] / det;
    } else {
        vs->Kinv[0] = 1.0 / vs->Ke[0];
    }
}

/* Predictor: displacements without contact force zA, and h = the wheel's flexibility. */
static void vehicle_predict(const vehicle_state *vs, const td_run *R, double zA[2], double *h)
{
    double pz[2], qz[2], rhs[2];
    for (int i = 0; i < 2; i++) {
        pz[i] = R->a0 * vs->z[i] + R->a2 * vs->vz[i] + vs->az[i];
        qz[i] = R->a1 * vs->z[i] + vs->vz[i];
    }
    rhs[0] = vs->Mv[0] * (vs->g + pz[0]) + vs->cv * (qz[0] - qz[1]);
    rhs[1] = vs->Mv[1] * (vs->g + pz[1]) + vs->cv * (qz[1] - qz[0]);
    if (vs->two) {
        zA[0] = vs->Kinv[0] * rhs[0] + vs->Kinv[1] * rhs[1];
        zA[1] = vs->Kinv[2] * rhs[0] + vs->Kinv[3] * rhs[1];
    } else {
        zA[0] = vs->Kinv[0] * rhs[0];
        zA[1] = 0.0;
    }
    *h = vs->Kinv[0];
}

static void vehicle_advance(vehicle_state *vs, const td_run *R, const double zA[2], double P)
{
    const double zn[2] = {zA[0] - P * vs->Kinv[0], vs->two ? zA[1] - P * vs->Kinv[2] : 0.0};
    for (int i = 0; i < (vs->two ? 2 : 1); i++) {
        const double an = R->a0 * (zn[i] - vs->z[i]) - R->a2 * vs->vz[i] - vs->az[i];
        vs->vz[i] += 0.5 * R->dt * (vs->az[i] + an);
        vs->az[i] = an;
        vs->z[i] = zn[i];
    }
}

/* Shape functions of the element under x, with the dofs. */
typedef struct point_shape {
    size_t e;
    double xi;
    double N[4];
    const long *dof;
    double bubble;
} point_shape;

static void shape_at(const ft_time_domain_plan *p, double x, size_t hint, int bubble,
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

static double interp(const point_shape *ps, const double *u)
{
    double w = 0.0;
    for (int k = 0; k < 4; k++)
        if (ps->dof[k] >= 0)
            w += ps->N[k] * u[ps->dof[k]];
    return w;
}

/* The compressive sleeper-ballast force of every support in the current state (u, v and, for
 * the hanging sleepers, the forces of the last contact solve; at_rest: the static state, no
 * velocity, hanging ballast k (z - gap)+), kept if larger than fb[i]. */
static void ballast_peak(const td_run *R, int at_rest, double *fb)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t i = 0; i < p->n_supports; i++) {
        const td_sup *sp = &p->sup[i];
        if (sp->dof < 0)
            continue;
        const double z = R->u[sp->dof];
        double F;
        if (sp->hang >= 0) {
            /* the unilateral spring(s) of a hanging sleeper */
            F = 0.0;
            const long hs[2] = {sp->hang, sp->hang2};
            for (int t = 0; t < 2; t++) {
                if (hs[t] < 0)
                    continue;
                const td_hang *h = &p->hang[hs[t]];
                F += at_rest ? h->k * fmax(0.0, ft__td_hang_coord(h, R->u) - h->settlement)
                             : R->hF[hs[t]];
            }
        }
        else
            F = sp->k * z + (at_rest ? 0.0 : (sp->c_visc + sp->k_loss / R->wref) * velocity(R, sp->dof));
        if (F > fb[i])
            fb[i] = F;
    }
}

/* The run's start: at rest in the static equilibrium under the loads f (NULL: none) and the
 * point force F through the shape functions of ps. */
static ft_status start_at_rest(ft_time_domain_plan *p, td_run *R, const double *f,
                               const point_shape *ps, double F)
{
    if (f)
        memcpy(R->x, f, R->n * sizeof *R->x);
    else
        memset(R->x, 0, R->n * sizeof *R->x);
    for (int k = 0; k < 4; k++)
        if (ps->dof[k] >= 0)
            R->x[ps->dof[k]] += F * ps->N[k];
    const ft_status st = static_solve(p, R->x, R->work);
    if (st == FT_OK) {
        memcpy(R->u, R->x, R->n * sizeof *R->u);
        set_pq(R);
    }
    return st;
}

ft_status ft__td_check_speed(ft_time_domain_plan *p, double V, double *x0)
{
    if (!(V >= 0.0) || !isfinite(V))
        return ft__td_fail(p, FT_ERR_INVALID, "time domain run: speed must be >= 0 (got %g m/s)", V);
    if (V * p->dt > 0.5 * p->element_max)
        return ft__td_fail(p, FT_ERR_INVALID, "speed %g m/s: the wheel would cross half an element "
                       "(%g m) per step (dt %g s)", V, p->element_max, p->dt);
    const ft_time_domain_request *rq = &p->req;
    const double run_in = rq->run_in > 0.0 ? rq->run_in
                                           : fmax(2.0 * p->cell.period, RUN_IN_S * V);
    *x0 = V > 0.0 ? p->win0 - run_in : p->win0;
    if (*x0 < p->abs_len || *x0 < 0.0)
        return ft__td_fail(p, FT_ERR_INVALID, "speed %g m/s (%g km/h): the run starts %g m before "
                       "the result window, at x = %g m, inside the absorbing layer [0, %g] m; "
                       "lengthen track_length (by %g m at least) or shorten run_in", V, 3.6 * V,
                       run_in, *x0, p->abs_len, p->abs_len - *x0);
    return FT_OK;
}

static ft_status moving_run(ft_time_domain_plan *p, double V, ft_time_domain_summary *sum,
                            ft_time_domain_history_fn history, void *user, double *fb)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!sum)
        return ft__td_fail(p, FT_ERR_INVALID, "time domain run: summary is required");
    memset(sum, 0, sizeof *sum);
    double x0;
    ft_status st = ft__td_check_speed(p, V, &x0);
    if (st != FT_OK)
        return st;
    const ft_time_domain_request *rq = &p->req;
    const ft_time_domain_vehicle *veh = &rq->vehicle;
    const double g = p->g, CH = veh->hertz_constant;
    const double P0 = (veh->wheel_mass + veh->body_mass) * g;
    const double wref = rq->omega_ref > 0.0 ? rq->omega_ref : auto_omega_ref(p, V);
    const double dt = p->dt;
    size_t nsteps;
    double t_win = 0.0;
    if (V > 0.0) {
        nsteps = (size_t)ceil((p->win1 - x0) / (V * dt) - 1e-9);
    } else {
        t_win = 0.05;
        nsteps = (size_t)ceil(0.1 / dt);
    }
    td_run R;
    st = run_init(&R, p, dt, wref);
    if (st != FT_OK)
        return st;
    const int bub = !rq->no_static_correction;
    const ft_time_domain_surface *surf = &rq->rail_surface;
    size_t shint = 0;

    /* static equilibrium under gravity and the static wheel load at x0 */
    point_shape ps;
    shape_at(p, x0, 0, bub, &ps);
    st = start_at_rest(p, &R, p->f_grav, &ps, P0);
    if (st != FT_OK) {
        run_free(&R);
        return st;
    }
    if (fb) {
        memset(fb, 0, p->n_supports * sizeof *fb);
        ballast_peak(&R, 1, fb);
    }
    const double wc0 = interp(&ps, R.u) + ps.bubble * P0;
    const double zw0 = wc0 - ft__td_surface_height(surf, x0, &shint) + pow(P0 / CH, 2.0 / 3.0);
    vehicle_state vs;
    vehicle_init(&vs, veh, &R, g, zw0);

    double fmin_ = INFINITY, fmax_ = -INFINITY, fsum = 0.0;
    size_t nwin = 0, nlost = 0;
    const size_t stride = rq->history_stride > 1 ? rq->history_stride : 1;
    size_t e_prev = (size_t)-1;
    const td_col *col[4] = {NULL, NULL, NULL, NULL};
    for (size_t s = 0; s < nsteps && st == FT_OK; s++) {
        const double t1 = (double)(s + 1) * dt;
        const double x1 = x0 + V * t1;
        shape_at(p, x1, ps.e, bub, &ps);
        if (ps.e != e_prev) {
            for (int k = 0; k < 4; k++)
                col[k] = ps.dof[k] >= 0 ? get_col(&R, ps.dof[k], ps.dof) : NULL;
            e_prev = ps.e;
        }
        predict(&R, p->f_grav);
        double zA[2], h;
        vehicle_predict(&vs, &R, zA, &h);
        const double wcA = interp(&ps, R.x);
        double ge = 0.0;
        for (int k = 0; k < 4; k++)
            for (int l = 0; l < 4; l++)
                if (col[k] && ps.dof[l] >= 0)
                    ge += ps.N[k] * ps.N[l] * col[k]->x[ps.dof[l]];
        const double rough = ft__td_surface_height(surf, x1, &shint);
        const double d0 = zA[0] - wcA + rough;
        const double phi = h + ge + ps.bubble;
        if (p->n_hang) {
            hang_params(&R);
            for (size_t j = 0; j < p->n_hang; j++) {
                double c = 0.0;
                for (int k = 0; k < 4; k++)
                    if (ps.dof[k] >= 0)
                        c += ps.N[k] * R.Y[j * R.n + (size_t)ps.dof[k]];
                R.hcw[j] = c;
            }
        }
        double P;
        if (contact_solve(&R, 1, d0, phi, CH, &P) != 0) {
            st = ft__td_fail(p, FT_ERR_NUMERIC, "speed %g m/s, t = %g s: the contact iteration did "
                         "not converge", V, t1);
            break;
        }
        if (P != 0.0)
            for (int k = 0; k < 4; k++)
                if (col[k]) {
                    const double f = P * ps.N[k];
                    const double *cx = col[k]->x;
                    for (size_t i = col[k]->lo; i < col[k]->hi; i++)
                        R.x[i] += f * cx[i];
                }
        if (p->n_hang)
            hang_apply(&R);
        advance(&R);
        vehicle_advance(&vs, &R, zA, P);
        if (fb)
            ballast_peak(&R, 0, fb);
        const int in_win = V > 0.0 ? (x1 >= p->win0 - 1e-12) : (t1 >= t_win);
        if (in_win) {
            fmin_ = fmin(fmin_, P);
            fmax_ = fmax(fmax_, P);
            fsum += P;
            if (P == 0.0)
                nlost++;
            if (history && nwin % stride == 0) {
                ft_time_domain_history_row row = {t1, x1, P, interp(&ps, R.u) + ps.bubble * P,
                                                  vs.z[0]};
                if (history(&row, user) != 0)
                    st = ft__td_fail(p, FT_ERR_IO, "speed %g m/s: the history callback failed", V);
            }
            nwin++;
        }
    }
    run_free(&R);
    if (st != FT_OK)
        return st;
    sum->speed_m_s = V;
    sum->speed_kmh = 3.6 * V;
    sum->f_min_n = nwin ? fmin_ : 0.0;
    sum->f_max_n = nwin ? fmax_ : 0.0;
    sum->f_mean_n = nwin ? fsum / (double)nwin : 0.0;
    sum->f_static_n = P0;
    sum->contact_lost = nlost > 0;
    sum->steps_lost = nlost;
    sum->steps_window = nwin;
    sum->steps_total = nsteps;
    sum->dt_s = dt;
    sum->omega_ref = wref;
    return FT_OK;
}

ft_status ft_time_domain_run(ft_time_domain_plan *p, double V, ft_time_domain_summary *sum,
                             ft_time_domain_history_fn history, void *user)
{
    fpu_state fs;
    fpu_enter(&fs);
    const ft_status st = moving_run(p, V, sum, history, user, NULL);
    fpu_leave(&fs);
    return st;
}

ft_status ft_time_domain_run_ballast(ft_time_domain_plan *p, double V, ft_time_domain_summary *sum,
                                     double *max_ballast_force_n, double *x_support_m)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!max_ballast_force_n)
        return ft__td_fail(p, FT_ERR_INVALID, "run_ballast: max_ballast_force_n is required");
    memset(max_ballast_force_n, 0, p->n_supports * sizeof *max_ballast_force_n);
    if (x_support_m)
        for (size_t i = 0; i < p->n_supports; i++)
            x_support_m[i] = p->sup[i].x;
    fpu_state fs;
    fpu_enter(&fs);
    const ft_status st = moving_run(p, V, sum, NULL, NULL, max_ballast_force_n);
    fpu_leave(&fs);
    return st;
}

/* ---- every speed, on threads ------------------------------------------------------------- */

typedef struct sweep_ctx {
    ft_time_domain_plan *p;
    ft_time_domain_summary *out;
    size_t n, next, done;
    ft_status st;
    pthread_mutex_t lock;
    ft_time_domain_progress_fn progress;
    void *user;
} sweep_ctx;

static void *sweep_worker(void *arg)
{
    sweep_ctx *c = arg;
    for (;;) {
        pthread_mutex_lock(&c->lock);
        const size_t i = c->next++;
        const int stop = c->st != FT_OK || i >= c->n;
        pthread_mutex_unlock(&c->lock);
        if (stop)
            break;
        const double V = ft_time_domain_speed_m_s(&c->p->req.speeds, i);
        const ft_status st = ft_time_domain_run(c->p, V, &c->out[i], NULL, NULL);
        pthread_mutex_lock(&c->lock);
        if (st != FT_OK && c->st == FT_OK)
            c->st = st;
        c->done++;
        if (st == FT_OK && c->progress)
            c->progress(c->done, c->n, c->user);
        pthread_mutex_unlock(&c->lock);
    }
    return NULL;
}

ft_status ft_time_domain_run_all(ft_time_domain_plan *p, int n_threads,
                                 ft_time_domain_summary *out)
{
    return ft_time_domain_run_all_progress(p, n_threads, out, NULL, NULL);
}

ft_status ft_time_domain_run_all_progress(ft_time_domain_plan *p, int n_threads,
                                          ft_time_domain_summary *out,
                                          ft_time_domain_progress_fn progress, void *user)
{
    if (!p || !out)
        return p ? ft__td_fail(p, FT_ERR_INVALID, "run_all: summaries are required") : FT_ERR_INVALID;
    sweep_ctx c = {.p = p, .out = out, .n = ft_time_domain_speed_count(&p->req.speeds),
                   .next = 0, .st = FT_OK, .progress = progress, .user = user};
    if (pthread_mutex_init(&c.lock, NULL) != 0)
        return ft__td_fail(p, FT_ERR_NOMEM, "run_all: cannot create a mutex");
    int nt = n_threads > 0 ? n_threads : 1;
    if ((size_t)nt > c.n)
        nt = (int)(c.n ? c.n : 1);
    pthread_t th[64];
    if (nt > 64)
        nt = 64;
    int started = 0;
    for (int i = 1; i < nt; i++) {
        if (pthread_create(&th[started], NULL, sweep_worker, &c) != 0)
            break;
        started++;
    }
    sweep_worker(&c);
    for (int i = 0; i < started; i++)
        pthread_join(th[i], NULL);
    pthread_mutex_destroy(&c.lock);
    return c.st;
}

/* ---- a prescribed force, fixed or moving ---------------------------------------------------- */

/* Add the response to the force F at the point ps (through the element's shape functions, by
 * superposition of the cached unit-load responses K_eff^-1 e_k) to R->x. */
static void add_point_force(td_run *R, const point_shape *ps, double F)
{
    if (F == 0.0)
        return;
    for (int k = 0; k < 4; k++)
        if (ps->dof[k] >= 0 && ps->N[k] != 0.0) {
            const td_col *c = get_col(R, ps->dof[k], ps->dof);
            const double fk = F * ps->N[k];
            for (size_t i = c->lo; i < c->hi; i++)
                R->x[i] += fk * c->x[i];
        }
}

/* The hanging sleepers' ballast contact of a step without a wheel (after hang_params and the
 * known forces): solved and applied to R->x; nonzero if the iteration did not converge. */
static int ballast_contact(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t j = 0; j < p->n_hang; j++)
        R->hzA[j] = ft__td_hang_coord(&p->hang[j], R->x);
    double Pd;
    if (contact_solve(R, 0, 0.0, 0.0, 1.0, &Pd) != 0)
        return -1;
    hang_apply(R);
    return 0;
}

/* The static correction between the force point and a response point (nonzero only when both
 * lie in the same element). */
static double bubble_between(const ft_time_domain_plan *p, const point_shape *pf,
                             const point_shape *pr)
{
    if (pf->e != pr->e)
        return 0.0;
    return ft__td_bubble(&p->beam, p->shapes[p->elem[pf->e].shape].L, pf->xi, pr->xi);
}

static ft_status force_run(ft_time_domain_plan *p, const ft_time_domain_force_request *fq,
                           double *w_load, double *w_resp)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!fq)
        return ft__td_fail(p, FT_ERR_INVALID, "force run: the request is required");
    const double V = fq->speed_m_s;
    const double dt = fq->dt_s > 0.0 ? fq->dt_s : p->dt;
    const size_t ns = fq->n_steps, nr = fq->n_response;
    if (!(V >= 0.0) || !isfinite(V) || !isfinite(fq->dt_s) || fq->dt_s < 0.0)
        return ft__td_fail(p, FT_ERR_INVALID, "force run: need speed >= 0 and dt >= 0");
    if (ns == 0 || (nr && !fq->x_response))
        return ft__td_fail(p, FT_ERR_INVALID, "force run: need n_steps >= 1 and the response "
                                              "positions");
    if (dt > 1.0 / (MIN_STEPS_PER_PERIOD * p->f_max))
        return ft__td_fail(p, FT_ERR_INVALID, "force run: dt = %g s is too large for f_max = %g Hz "
                           "(at most %g s)", dt, p->f_max, 1.0 / (MIN_STEPS_PER_PERIOD * p->f_max));
    if (V * dt > 0.5 * p->element_max)
        return ft__td_fail(p, FT_ERR_INVALID, "force run: the force would cross half an element "
                           "(%g m) per step", p->element_max);
    const double x_end = fq->x_force + V * dt * (double)ns;
    if (!(fq->x_force >= 0.0) || !(x_end <= p->length))
        return ft__td_fail(p, FT_ERR_INVALID, "force run: the force travels over [%g, %g] m, "
                           "outside the track [0, %g] m", fq->x_force, x_end, p->length);
    for (size_t j = 0; j < nr; j++)
        if (!(fq->x_response[j] >= 0.0 && fq->x_response[j] <= p->length))
            return ft__td_fail(p, FT_ERR_INVALID, "force run: response position %g m is not on the "
                               "track [0, %g] m", fq->x_response[j], p->length);
    const double F0 = fq->force_n != 0.0 ? fq->force_n : 1.0;
    const double wref = fq->omega_ref > 0.0 ? fq->omega_ref : 2.0 * M_PI * 100.0;
    point_shape *pr = nr ? malloc(nr * sizeof *pr) : NULL;
    if (nr && !pr)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    td_run R;
    ft_status st = run_init(&R, p, dt, wref);
    if (st != FT_OK) {
        free(pr);
        return st;
    }
    for (size_t j = 0; j < nr; j++)
        shape_at(p, fq->x_response[j], 0, 0, &pr[j]);
    point_shape pf;
    shape_at(p, fq->x_force, 0, 1, &pf);
    /* the start: at rest under the force of t = 0 (static equilibrium) */
    double F = fq->force ? fq->force(0.0, fq->user) : F0;
    st = start_at_rest(p, &R, NULL, &pf, F);
    for (size_t s = 0; s <= ns && st == FT_OK; s++) {
        if (s > 0) {
            const double t1 = (double)s * dt;
            shape_at(p, fq->x_force + V * t1, pf.e, 1, &pf);
            F = fq->force ? fq->force(t1, fq->user) : F0;
            if (!isfinite(F)) {
                st = ft__td_fail(p, FT_ERR_INVALID, "force run: the force is not finite at t = %g s",
                                 t1);
                break;
            }
            predict(&R, NULL);
            if (p->n_hang)
                hang_params(&R);
            add_point_force(&R, &pf, F);
            if (p->n_hang && ballast_contact(&R) != 0) {
                st = ft__td_fail(p, FT_ERR_NUMERIC, "force run: the ballast contact iteration did "
                                 "not converge at t = %g s", t1);
                break;
            }
            advance(&R);
        }
        if (w_load)
            w_load[s] = interp(&pf, R.u) + pf.bubble * F;
        for (size_t j = 0; w_resp && j < nr; j++)
            w_resp[s * nr + j] = interp(&pr[j], R.u) + bubble_between(p, &pf, &pr[j]) * F;
    }
    run_free(&R);
    free(pr);
    return st;
}

ft_status ft_time_domain_force_run(ft_time_domain_plan *p, const ft_time_domain_force_request *fq,
                                   double *w_load, double *w_response)
{
    fpu_state fs;
    fpu_enter(&fs);
    const ft_status st = force_run(p, fq, w_load, w_response);
    fpu_leave(&fs);
    return st;
}

/* ---- stationary harmonic force ------------------------------------------------------------ */

static ft_status harmonic_run(ft_time_domain_plan *p, const ft_time_domain_harmonic *hq,
                              ft_time_domain_harmonic_result *res)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!hq || !res)
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: request and result are required");
    memset(res, 0, sizeof *res);
    const double f = hq->f_hz;
    if (!(f > 0.0) || !isfinite(f) || f > p->f_max * (1.0 + 1e-12))
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: f = %g Hz must be in (0, f_max = %g Hz]", f,
                       p->f_max);
    if (!(hq->x_force >= 0.0 && hq->x_force <= p->length)
        || !(hq->x_response >= 0.0 && hq->x_response <= p->length))
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: positions must lie on the track [0, %g] m",
                       p->length);
    const int spp = hq->steps_per_period > 0 ? hq->steps_per_period : 64;
    if (spp < MIN_SPP_HARMONIC)
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: steps_per_period must be >= %d",
                       MIN_SPP_HARMONIC);
    const double w = 2.0 * M_PI * f;
    const double A = hq->amplitude_n > 0.0 ? hq->amplitude_n : 1.0;
    const double wref = hq->omega_ref > 0.0 ? hq->omega_ref : w;
    const double tol = hq->tolerance > 0.0 ? hq->tolerance : 1e-4;
    const double T = 1.0 / f, dt = T / spp;
    const double tmax = hq->max_time_s > 0.0 ? hq->max_time_s : fmax(2.0, 400.0 * T);
    const int n_ramp = 8;                 /* periods of the smooth switch-on */
    const int n_meas = 8;                 /* periods per measuring window   */
    td_run R;
    ft_status st = run_init(&R, p, dt, wref);
    if (st != FT_OK)
        return st;
    point_shape pf, pr;
    shape_at(p, hq->x_force, 0, 1, &pf);
    shape_at(p, hq->x_response, 0, 0, &pr);
    const double Grf = bubble_between(p, &pf, &pr);
    double *cs = malloc(2 * (size_t)spp * sizeof *cs);
    if (!cs) {
        run_free(&R);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; k < spp; k++) {
        cs[2 * k] = cos(2.0 * M_PI * k / spp);
        cs[2 * k + 1] = sin(2.0 * M_PI * k / spp);
    }
    const size_t win = (size_t)n_meas * (size_t)spp;
    const size_t nmax = (size_t)ceil(tmax / dt);
    double complex Wprev = 0.0, Wcur = 0.0, acc = 0.0;
    int have_prev = 0, conv = 0;
    double change = INFINITY;
    size_t s = 0;
    for (; s < nmax; s++) {
        const size_t n1 = s + 1;
        const double t1 = (double)n1 * dt;
        const double ramp = t1 < n_ramp * T ? 0.5 * (1.0 - cos(M_PI * t1 / (n_ramp * T))) : 1.0;
        const int ph = (int)(n1 % (size_t)spp);
        const double F = A * ramp * cs[2 * ph + 1];
        predict(&R, NULL);
        if (p->n_hang)
            hang_params(&R);
        add_point_force(&R, &pf, F);
        if (p->n_hang && ballast_contact(&R) != 0) {
            st = ft__td_fail(p, FT_ERR_NUMERIC, "harmonic: the ballast contact iteration did not "
                             "converge");
            break;
        }
        advance(&R);
        const double wr = interp(&pr, R.u) + Grf * F;
        if (n1 > (size_t)n_ramp * (size_t)spp) {
            acc += wr * (cs[2 * ph] - I * cs[2 * ph + 1]);
            const size_t k = n1 - (size_t)n_ramp * (size_t)spp;
            if (k % win == 0) {
                Wcur = 2.0 * acc / (double)win;
                acc = 0.0;
                if (have_prev) {
                    change = cabs(Wcur - Wprev) / fmax(cabs(Wcur), 1e-300);
                    if (change <= tol) {
                        conv = 1;
                        s++;
                        break;
                    }
                }
                Wprev = Wcur;
                have_prev = 1;
            }
        }
    }
    free(cs);
    run_free(&R);
    if (st != FT_OK)
        return st;
    /* F(t) = A sin(w t) = Re(-i A e^{iwt}) */
    res->receptance = Wcur / (-I * A);
    res->amplitude_m = cabs(res->receptance);
    res->phase_rad = carg(res->receptance);
    res->change = change;
    res->converged = conv;
    res->n_steps = s;
    res->dt_s = dt;
    return FT_OK;
}

ft_status ft_time_domain_harmonic_run(ft_time_domain_plan *p, const ft_time_domain_harmonic *hq,
                                      ft_time_domain_harmonic_result *res)
{
    fpu_state fs;
    fpu_enter(&fs);
    const ft_status st = harmonic_run(p, hq, res);
    fpu_leave(&fs);
    return st;
}

/* ---- static load --------------------------------------------------------------------------- */

ft_status ft_time_domain_static_deflection(ft_time_domain_plan *p, double xf, double F,
                                           double xr, double *w)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!w)
        return ft__td_fail(p, FT_ERR_INVALID, "static: the result pointer is required");
    *w = 0.0;
    if (!(xf >= 0.0 && xf <= p->length) || !(xr >= 0.0 && xr <= p->length) || !isfinite(F))
        return ft__td_fail(p, FT_ERR_INVALID, "static: positions must lie on the track [0, %g] m",
                       p->length);
    double *u = calloc(p->n_dof + p->Kst.work_len, sizeof *u);
    if (!u)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    point_shape pf, pr;
    shape_at(p, xf, 0, 1, &pf);
    shape_at(p, xr, 0, 0, &pr);
    for (int k = 0; k < 4; k++)
        if (pf.dof[k] >= 0)
            u[pf.dof[k]] += F * pf.N[k];
    ft_status st = static_solve(p, u, u + p->n_dof);
    if (st == FT_OK) {
        const double Grf = bubble_between(p, &pf, &pr);
        *w = interp(&pr, u) + Grf * F;
    }
    free(u);
    return st;
}
