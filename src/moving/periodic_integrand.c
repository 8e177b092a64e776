/* The periodic-track moving load: the integrand at one wavenumber (docs/theory-moving-periodic.md,
 * section 5): the support reactions through the lattice sums, the harmonic system of E, the comb
 * components c_{-n}(k) and the exact load-point values; and Phi~ of the exact positions that lie
 * on fasteners. */
#include "moving/periodic_internal.h"

#include <math.h>
#include <string.h>

#include "util/linalg.h"

/* Solve A X = B in place (A n x n, B n x nrhs, both row-major) by the shared LU; -1 if A is
 * singular. */
static int mp_solve(ft_moving_periodic_plan *pl, double complex *A, size_t n, double complex *B,
                    size_t nrhs)
{
    if (ft__zlu_factor(A, n, n, 1, pl->piv) != 0)
        return -1;
    ft__zlu_solve(A, n, n, 1, pl->piv, B, nrhs, nrhs, 1);
    return 0;
}

/* The C-infinity taper: 1 for u <= 0, 0 for u >= 1. */
double ft__mp_chi(double u)
{
    if (u <= 0.0)
        return 1.0;
    if (u >= 1.0)
        return 0.0;
    const double a = exp(-1.0 / u), b = exp(-1.0 / (1.0 - u));
    return b / (a + b);
}

/* The continuous foundation: no supports, the load's own harmonic only. */
static void continuous_integrand(const ft_moving_periodic_plan *pl, const mp_freq *fr, double k,
                                 double complex *out)
{
    const size_t N = pl->N;
    const double x = k * k;
    const double complex Nm = fr->n1 * x + fr->n0;
    const double complex D = (fr->a2 * x + fr->a1) * x + fr->a0 + fr->cf * Nm;
    for (size_t i = 0; i < pl->nc; i++)
        out[i] = 0.0;
    out[N] = Nm / D;
    for (size_t i = 0; i < pl->n_exact; i++)
        out[2 * N + 1 + i] = out[N];
}

/* The lattice matrix G[f][g] = G''(X_f - X_g) (a repeated difference is copied) and the Bloch
 * phases A[f][j] = e^{-i k_{m_j} X_f} of the harmonics of E. */
static void lattice_matrix(ft_moving_periodic_plan *pl, const mp_freq *fr, const mp_kdat *kd)
{
    const size_t nf = pl->nf, nE = kd->nE;
    const double *X = pl->X;
    const double s = pl->P / MP_TWO_PI, k = kd->k;
    for (size_t f = 0; f < nf; f++)
        for (size_t g = 0; g < nf; g++) {
            if (f > 0 && g > 0 && fabs((X[f] - X[g]) - (X[f - 1] - X[g - 1])) == 0.0) {
                pl->G[f * nf + g] = pl->G[(f - 1) * nf + (g - 1)];
                continue;
            }
            pl->G[f * nf + g] = ft__mp_gl(pl, fr, kd, X[f] - X[g]);
        }
    for (size_t f = 0; f < nf; f++) {
        const double complex w = cexp(-I * (X[f] / s));
        for (size_t j = 0; j < nE; j++) {
            const long m = pl->Em[j];
            if (j > 0 && m == pl->Em[j - 1] + 1)
                pl->Ab[f * nE + j] = pl->Ab[f * nE + j - 1] * w;
            else
                pl->Ab[f * nE + j] = cexp(-I * ((k + (double)m / s) * X[f]));
        }
    }
}

/* The support reactions per unit harmonic of E: Q R = T A (elastic rows r_f + sum K G r =
 * K A c, rigid rows G r = A c), R = Q^-1 T A into pl->TA (nf x nE). */
static ft_status support_system(ft_moving_periodic_plan *pl, size_t nE)
{
    const size_t nf = pl->nf;
    for (size_t f = 0; f < nf; f++) {
        const mp_body *b = &pl->body[pl->fbody[f]];
        double complex *q = pl->Q + f * nf;
        double complex *ta = pl->TA + f * nE;
        if (b->rigid) {
            for (size_t g = 0; g < nf; g++)
                q[g] = pl->G[f * nf + g];
            for (size_t j = 0; j < nE; j++)
                ta[j] = pl->Ab[f * nE + j];
            continue;
        }
        const double complex *K = pl->Kb + 4 * pl->fbody[f];
        const int l = pl->flocal[f];
        for (size_t g = 0; g < nf; g++)
            q[g] = (f == g) ? 1.0 : 0.0;
        for (size_t j = 0; j < nE; j++)
            ta[j] = 0.0;
        for (int l2 = 0; l2 < b->nf; l2++) {
            const double complex kk = K[2 * l + l2];
            const size_t f2 = b->f[l2];
            for (size_t g = 0; g < nf; g++)
                q[g] += kk * pl->G[f2 * nf + g];
            for (size_t j = 0; j < nE; j++)
                ta[j] += kk * pl->Ab[f2 * nE + j];
        }
    }
    if (mp_solve(pl, pl->Q, nf, pl->TA, nE) != 0)
        return ft__mp_fail(pl, FT_ERR_NUMERIC, "singular support system");
    return FT_OK;
}

/* The harmonics of E: Dp_m c_m + (N_m / P) b_m^T R c = N_m delta_m0 into pl->cE, and the
 * support reactions r = R c. */
static ft_status harmonic_system(ft_moving_periodic_plan *pl, const mp_kdat *kd)
{
    const size_t nf = pl->nf, nE = kd->nE;
    const double complex *R = pl->TA;
    double complex *ME = pl->ME, *cE = pl->cE;
    for (size_t i = 0; i < nE; i++) {
        const long m = pl->Em[i];
        const long sl = ft__mp_slot(kd, m);
        const double complex Nm = pl->wN[sl], Dp = pl->wDp[sl];
        for (size_t j = 0; j < nE; j++) {
            double complex acc = 0.0;
            for (size_t g = 0; g < nf; g++)
                acc += conj(pl->Ab[g * nE + i]) * R[g * nE + j];
            ME[i * nE + j] = Nm * acc / pl->P + (i == j ? Dp : 0.0);
        }
        cE[i] = m == 0 ? Nm : 0.0;
    }
    if (mp_solve(pl, ME, nE, cE, 1) != 0)
        return ft__mp_fail(pl, FT_ERR_NUMERIC, "singular harmonic system (undamped resonance)");
    for (size_t g = 0; g < nf; g++) {
        double complex acc = 0.0;
        for (size_t j = 0; j < nE; j++)
            acc += R[g * nE + j] * cE[j];
        pl->r[g] = acc;
    }
    return FT_OK;
}

/* out[n + N] = c_{-n}(k): from the E system, or the free rail driven by the reactions. */
static void comb_components(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                            const mp_kdat *kd, double complex *out)
{
    const long N = (long)pl->N;
    const double P = pl->P, s = P / MP_TWO_PI, k = kd->k;
    for (long n = -N; n <= N; n++) {
        const long m = -n;
        double complex v;
        if (ft__mp_inE(kd, m)) {
            size_t idx = (size_t)(m - kd->e_lo);
            if (m < kd->e_lo || m > kd->e_hi)
                idx = kd->nE - 1;
            v = pl->cE[idx];
        } else {
            const long sl = ft__mp_slot(kd, m);
            const double km = k + (double)m / s;
            double complex H;
            if (sl >= 0) {
                H = pl->wH[sl];
            } else {
                const double x = km * km;
                H = (fr->n1 * x + fr->n0) / ((fr->a2 * x + fr->a1) * x + fr->a0);
            }
            double complex acc = 0.0;
            for (size_t g = 0; g < pl->nf; g++)
                acc += cexp(I * (km * pl->X[g])) * pl->r[g];
            v = -H * acc / P;
        }
        out[(size_t)(n + N)] = v;
    }
}

/* pl->zpow[J + j] = e^{-i k j P} = conj(z)^j (|z| = 1, z = e^{i k P}), |j| <= J. */
static void fill_zpow(const ft_moving_periodic_plan *pl, double complex z)
{
    const long J = pl->xshift_max;
    if (J == 0)
        return;
    const double complex zc = conj(z);
    pl->zpow[J] = 1.0;
    for (long j = 1; j <= J; j++) {
        pl->zpow[J + j] = pl->zpow[J + j - 1] * zc;
        pl->zpow[J - j] = conj(pl->zpow[J + j]);
    }
}

/* The exact components, load at x, response at y = x + xi (theory note, eq. 9.2):
 * e^{i k x} W(y) = e^{-i k xi} sum_E c_m e^{-i 2 pi m y / P} - e^{i k x} sum_g G''(y - X_g) r_g
 * (xi = 0: the load point). */
static void exact_components(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                             const mp_kdat *kd, double complex *out)
{
    const double s = pl->P / MP_TWO_PI;
    const long J = pl->xshift_max;
    fill_zpow(pl, kd->z);
    for (size_t i = 0; i < pl->n_exact; i++) {
        if (pl->xbase[i] >= 0) {
            out[i] = out[pl->xbase[i]] * pl->zpow[J + pl->xshift[i]];
            continue;
        }
        const double x = pl->x_exact[i], y = pl->x_resp[i];
        double complex acc = 0.0;
        for (size_t j = 0; j < kd->nE; j++)
            acc += pl->cE[j] * cexp(-I * ((double)pl->Em[j] * y / s));
        if (y != x)
            acc *= cexp(-I * (kd->k * (y - x)));
        double complex sc = 0.0;
        for (size_t g = 0; g < pl->nf; g++)
            sc += ft__mp_gl(pl, fr, kd, y - pl->X[g]) * pl->r[g];
        out[i] = acc - cexp(I * (kd->k * x)) * sc;
    }
}

ft_status ft__mp_integrand_at(ft_moving_periodic_plan *pl, const mp_point *pt, double k,
                              double complex *out)
{
    const double omega = pt->Om + k * pt->V;
    mp_freq fr;
    pl->n_eval++;
    if (ft__mp_freq_setup(pl, omega, &fr) != 0)
        return ft__mp_fail(pl, FT_ERR_NUMERIC,
                           "a support body is singular (sleeper anti-resonance)");
    if (pl->continuous) {
        continuous_integrand(pl, &fr, k, out);
        return FT_OK;
    }
    mp_kdat kd;
    ft_status st = ft__mp_kdat_setup(pl, &fr, k, &kd);
    if (st != FT_OK)
        return st;
    lattice_matrix(pl, &fr, &kd);
    st = support_system(pl, kd.nE);
    if (st == FT_OK)
        st = harmonic_system(pl, &kd);
    if (st != FT_OK)
        return st;
    comb_components(pl, &fr, &kd, out);
    exact_components(pl, &fr, &kd, out + 2 * pl->N + 1);
    for (size_t i = 0; i < pl->nc; i++)
        if (!isfinite(creal(out[i])) || !isfinite(cimag(out[i])))
            return ft__mp_fail(pl, FT_ERR_NUMERIC, "non-finite integrand");
    return FT_OK;
}

/* Phi~ of every (exact position, fastener) pair at wavenumber q and frequency omega: the
 * displacement at the response position y per unit incident displacement at the fastener the
 * load position x sits on, times e^{i q (x - X_h)} (periodic in q with period 2 pi / P;
 * eq. 9.3). */
ft_status ft__mp_phi(ft_moving_periodic_plan *pl, double omega, double q, double complex *phi)
{
    mp_freq fr;
    if (ft__mp_freq_setup(pl, omega, &fr) != 0)
        return ft__mp_fail(pl, FT_ERR_NUMERIC,
                           "a support body is singular (sleeper anti-resonance)");
    mp_kdat kd;
    ft_status st = ft__mp_kdat_setup(pl, &fr, q, &kd);
    if (st != FT_OK)
        return st;
    const size_t nf = pl->nf;
    const double *X = pl->X;
    double complex *Q = pl->Q;
    double complex *Tm = pl->phi_g + nf, *y = pl->phi_y, *gv = pl->phi_g;
    /* Q_full (row-major), T */
    for (size_t f = 0; f < nf; f++)
        for (size_t g = 0; g < nf; g++)
            pl->G[f * nf + g] = ft__mp_glfull(pl, &fr, &kd, X[f] - X[g]);
    for (size_t f = 0; f < nf; f++) {
        const mp_body *b = &pl->body[pl->fbody[f]];
        for (size_t g = 0; g < nf; g++) {
            Tm[f * nf + g] = 0.0;
            Q[f * nf + g] = 0.0;
        }
        if (b->rigid) {
            for (size_t g = 0; g < nf; g++)
                Q[f * nf + g] = pl->G[f * nf + g];
            Tm[f * nf + f] = 1.0;
            continue;
        }
        const double complex *K = pl->Kb + 4 * pl->fbody[f];
        const int l = pl->flocal[f];
        Q[f * nf + f] = 1.0;
        for (int l2 = 0; l2 < b->nf; l2++) {
            const double complex kk = K[2 * l + l2];
            const size_t f2 = b->f[l2];
            for (size_t g = 0; g < nf; g++)
                Q[f * nf + g] += kk * pl->G[f2 * nf + g];
            Tm[f * nf + f2] += kk;
        }
    }
    /* Q^T y = g for each position: one factor of Q^T (row-major Q read by columns) */
    if (ft__zlu_factor(Q, nf, 1, nf, pl->piv) != 0)
        return ft__mp_fail(pl, FT_ERR_NUMERIC, "singular support system");
    size_t last = (size_t)-1;
    fill_zpow(pl, kd.z);
    for (size_t pi = 0; pi < pl->n_pair; pi++) {
        const size_t ix = pl->pair[pi].ix, h = pl->pair[pi].h;
        if (pl->pair[pi].base >= 0) {
            /* Phi~ of a response j periods on: e^{-i q j P} times the base's (eq. 9.4) */
            phi[pi] = phi[pl->pair[pi].base] * pl->zpow[pl->xshift_max + pl->xshift[ix]];
            continue;
        }
        const double x = pl->x_exact[ix], xr = pl->x_resp[ix];
        if (ix != last) {
            for (size_t g = 0; g < nf; g++)
                gv[g] = y[g] = ft__mp_glfull(pl, &fr, &kd, xr - X[g]);
            ft__zlu_solve(Q, nf, 1, nf, pl->piv, y, 1, 1, 1);
            last = ix;
        }
        double complex acc = 0.0;
        for (size_t g = 0; g < nf; g++)
            acc += y[g] * Tm[g * nf + h];
        phi[pi] = acc * cexp(I * (q * (x - X[h])));
    }
    return FT_OK;
}

/* The test hook of periodic.h. */
ft_status ft__mp_integrand(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz,
                           double k, double complex *out)
{
    const mp_point pt = {speed_m_s, MP_TWO_PI * f_hz, 0.0, 0.0};
    return ft__mp_integrand_at(plan, &pt, k, out);
}
