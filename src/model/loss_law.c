/* The causal loss law of a spring (docs/theory-bands.md, "The causal loss law"): a generalised
 * Maxwell solid (standard-linear-solid chain)
 *
 *   k*(omega) = k_0 + sum_j k_j i omega tau_j / (1 + i omega tau_j),
 *
 * a spring k_0 in parallel with N branches, each a spring k_j in series with a dashpot
 * k_j tau_j. It is rational in i omega with its poles at i omega = -1 / tau_j (left half
 * plane), so it satisfies the Kramers-Kronig relations; k*(-omega) = conj k*(omega), so a wave
 * of negative ground frequency is damped with the right sign without any sgn; k*(0) = k_0 is
 * real. A constant loss factor eta over a band [f_lo, f_hi] is approached by relaxation
 * frequencies 1 / (2 pi tau_j) log-uniform over the band and weights fitted by least squares
 * (Park & Schapery's collocation of a Prony series, Int. J. Solids Struct. 36 (1999) 1653, in
 * its least-squares form; Emmerich & Korn, Geophysics 52 (1987) 1252, for the near-constant-Q
 * chain). The static stiffness k_0 is the spring's `stiffness`: the quasi-static deflection of
 * a track (and of a slowly moving load) is the one the study gives, as in the time domain,
 * whose static stiffness matrix is the spring's k. The branches are stored relative to k
 * (x_j = k_j / k), so that a derived spring (the ballast's pitch spring, k_b gap^2 / 4) carries
 * the same law. */
#include "model/loss_law.h"

#include "util/error.h"

#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)
#define FIT_SAMPLES_PER_TERM 8   /* collocation frequencies per branch (8 N + 1 in all) */
#define FIT_PASSES 4
/* the relaxation frequencies reach this factor beyond each end of the band: a loss factor
 * that holds up to the band's ends needs branches relaxing beyond them */
#define RELAX_WIDEN 3.16227766016837933 /* half a decade: sqrt(10) */             /* reweighting passes (the loss factor's relative residual) */
#define FIT_ROWS_MAX (FIT_SAMPLES_PER_TERM * FT_MAXWELL_MAX_TERMS + 1)

/* The spring of a support. */
static const ft_spring *spring_of(const ft_support *s, ft_support_spring which)
{
    return which == FT_SPRING_PAD ? &s->pad
                                  : (which == FT_SPRING_BALLAST ? &s->ballast : &s->ballast_pitch);
}

double complex ft__support_spring(const ft_support *s, const ft__maxwell_fit *fit,
                                  ft_support_spring which, double omega, int undamped)
{
    const ft_spring *sp = spring_of(s, which);
    if (undamped || !fit)
        return ft_spring_stiffness(sp, omega, undamped);
    const double *x = fit->x[which == FT_SPRING_PAD ? 0 : 1];
    double complex acc = 1.0;
    for (int j = 0; j < fit->n; j++) {
        const double wt = omega * fit->tau[j];
        acc += x[j] * CMPLX(wt * wt, wt) / (1.0 + wt * wt);
    }
    return sp->stiffness * acc + I * omega * sp->damping;
}

/* Least squares min |A x - b| (m x n, column-major, m >= n) by Householder QR; A and b are
 * overwritten. Nonzero if A is rank deficient. */
static int lsq_solve(double *A, double *b, int m, int n, double *x)
{
    for (int k = 0; k < n; k++) {
        double *a = A + (size_t)k * (size_t)m;
        double nrm = 0.0;
        for (int i = k; i < m; i++)
            nrm = hypot(nrm, a[i]);
        if (!(nrm > 0.0))
            return -1;
        const double alpha = a[k] > 0.0 ? -nrm : nrm;
        a[k] -= alpha; /* v = a - alpha e_k, H = I - 2 v v^T / v^T v */
        double vv = 0.0;
        for (int i = k; i < m; i++)
            vv += a[i] * a[i];
        for (int j = k + 1; j < n; j++) {
            double *c = A + (size_t)j * (size_t)m, d = 0.0;
            for (int i = k; i < m; i++)
                d += a[i] * c[i];
            d *= 2.0 / vv;
            for (int i = k; i < m; i++)
                c[i] -= d * a[i];
        }
        double d = 0.0;
        for (int i = k; i < m; i++)
            d += a[i] * b[i];
        d *= 2.0 / vv;
        for (int i = k; i < m; i++)
            b[i] -= d * a[i];
        a[k] = alpha; /* R's diagonal */
    }
    for (int k = n - 1; k >= 0; k--) {
        double s = b[k];
        for (int j = k + 1; j < n; j++)
            s -= A[(size_t)j * (size_t)m + (size_t)k] * x[j];
        x[k] = s / A[(size_t)k * (size_t)m + (size_t)k];
    }
    return 0;
}

/* min |A x - b| subject to x >= 0 (Lawson & Hanson, Solving Least Squares Problems, 1974,
 * ch. 23: the active-set algorithm NNLS), A m x n column-major (kept), the unconstrained
 * subproblems by lsq_solve on the passive columns. Nonzero if a subproblem is singular. */
static int nnls(const double *A, const double *b, int m, int n, double *x)
{
    double As[FIT_ROWS_MAX * FT_MAXWELL_MAX_TERMS], bs[FIT_ROWS_MAX], z[FT_MAXWELL_MAX_TERMS],
        zs[FT_MAXWELL_MAX_TERMS];
    int passive[FT_MAXWELL_MAX_TERMS] = {0}, idx[FT_MAXWELL_MAX_TERMS];
    for (int j = 0; j < n; j++)
        x[j] = 0.0;
    for (int outer = 0; outer < 3 * n; outer++) {
        /* the gradient w = A^T (b - A x) on the zero set */
        int t = -1;
        double wmax = 0.0, bnorm = 0.0;
        for (int i = 0; i < m; i++)
            bnorm = fmax(bnorm, fabs(b[i]));
        for (int j = 0; j < n; j++) {
            double g = 0.0;
            for (int i = 0; i < m; i++) {
                double r = b[i];
                for (int k = 0; k < n; k++)
                    r -= A[(size_t)k * (size_t)m + (size_t)i] * x[k];
                g += A[(size_t)j * (size_t)m + (size_t)i] * r;
            }
            if (!passive[j] && g > wmax) {
                wmax = g;
                t = j;
            }
        }
        if (t < 0 || wmax <= 1e-13 * bnorm * (double)m)
            return 0;
        passive[t] = 1;
        for (int inner = 0; inner <= n; inner++) {
            int np = 0;
            for (int j = 0; j < n; j++)
                if (passive[j])
                    idx[np++] = j;
            for (int k = 0; k < np; k++)
                memcpy(As + (size_t)k * (size_t)m, A + (size_t)idx[k] * (size_t)m,
                       (size_t)m * sizeof *As);
            memcpy(bs, b, (size_t)m * sizeof *bs);
            if (lsq_solve(As, bs, m, np, zs) != 0)
                return -1;
            for (int j = 0; j < n; j++)
                z[j] = 0.0;
            for (int k = 0; k < np; k++)
                z[idx[k]] = zs[k];
            double alpha = 2.0;
            for (int j = 0; j < n; j++)
                if (passive[j] && z[j] <= 0.0)
                    alpha = fmin(alpha, x[j] / (x[j] - z[j]));
            if (alpha > 1.0) { /* feasible: take it */
                memcpy(x, z, (size_t)n * sizeof *x);
                break;
            }
            for (int j = 0; j < n; j++) {
                x[j] += alpha * (z[j] - x[j]);
                if (passive[j] && x[j] <= 1e-15 * (1.0 + fabs(z[j]))) {
                    passive[j] = 0;
                    x[j] = 0.0;
                }
            }
        }
    }
    return 0;
}

/* The weights x_j = k_j / k_0 >= 0 for the relaxation times tau: rows
 * (Im b_j - eta Re b_j) / Re(k* / k_0) x = eta / Re(k* / k_0) at the collocation frequencies,
 * b_j = i omega tau_j / (1 + i omega tau_j), so that the residual is the error of the loss
 * factor; Re k* is that of the previous pass (1 at the first). */
static int fit_weights(const double *tau, int n, double eta, const double *om, int m, double *x)
{
    double A[FIT_ROWS_MAX * FT_MAXWELL_MAX_TERMS]; /* 37 kB: on the stack, thread-safe */
    double b[FIT_ROWS_MAX], re[FIT_ROWS_MAX];
    for (int i = 0; i < m; i++)
        re[i] = 1.0;
    for (int pass = 0; pass < FIT_PASSES; pass++) {
        for (int i = 0; i < m; i++) {
            for (int j = 0; j < n; j++) {
                const double wt = om[i] * tau[j], q = 1.0 + wt * wt;
                A[(size_t)j * (size_t)m + (size_t)i] = (wt / q - eta * wt * wt / q) / re[i];
            }
            b[i] = eta / re[i];
        }
        if (nnls(A, b, m, n, x) != 0)
            return -1;
        for (int i = 0; i < m; i++) {
            double r = 1.0;
            for (int j = 0; j < n; j++) {
                const double wt = om[i] * tau[j];
                r += x[j] * wt * wt / (1.0 + wt * wt);
            }
            re[i] = r;
        }
    }
    return 0;
}

/* The relaxation times, log-uniform from f_lo / sqrt 10 to f_hi sqrt 10 (one term: the band's
 * geometric centre). */
static void relaxation_times(const ft_support *s, double *tau)
{
    const int n = s->maxwell_terms;
    const double flo = s->maxwell_band_hz[0] / RELAX_WIDEN,
                 r = s->maxwell_band_hz[1] / s->maxwell_band_hz[0] * RELAX_WIDEN * RELAX_WIDEN;
    for (int j = 0; j < n; j++) {
        const double f = n > 1 ? flo * pow(r, (double)j / (double)(n - 1)) : flo * sqrt(r);
        tau[j] = 1.0 / (2.0 * M_PI * f);
    }
}

/* The band and the count are usable (if not, the message in err and the thread's channel,
 * unless err is NULL). */
static int band_ok(const ft_support *s, char *err, size_t errlen)
{
    const int n = s->maxwell_terms;
    const double flo = s->maxwell_band_hz[0], fhi = s->maxwell_band_hz[1];
    if (n < 1 || n > FT_MAXWELL_MAX_TERMS) {
        if (err)
            SET_ERR("maxwell_terms: %d, must be 1 .. %d", n, FT_MAXWELL_MAX_TERMS);
        return 0;
    }
    if (!(flo > 0.0) || !isfinite(fhi) || !(fhi > 1.0001 * flo)) {
        if (err)
            SET_ERR("maxwell_band_hz: [%g, %g] Hz, need 0 < f_lo < f_hi", flo, fhi);
        return 0;
    }
    return 1;
}

double ft__maxwell_longest_tau(const ft_support *s)
{
    if (s->loss_law != FT_LOSS_MAXWELL || !band_ok(s, NULL, 0))
        return 0.0;
    double tau[FT_MAXWELL_MAX_TERMS];
    relaxation_times(s, tau);
    return tau[0]; /* the lowest relaxation frequency comes first */
}

ft_status ft__maxwell_fit_support(const ft_support *s, ft__maxwell_fit *fit, char *err,
                                  size_t errlen)
{
    memset(fit, 0, sizeof *fit);
    if (s->loss_law != FT_LOSS_MAXWELL) {
        SET_ERR("loss law %d: not a Maxwell law", (int)s->loss_law);
        return FT_ERR_INVALID;
    }
    if (!band_ok(s, err, errlen))
        return FT_ERR_INVALID;
    const int n = s->maxwell_terms;
    const double flo = s->maxwell_band_hz[0], fhi = s->maxwell_band_hz[1];
    fit->n = n;
    relaxation_times(s, fit->tau);
    const int m = FIT_SAMPLES_PER_TERM * n + 1;
    double om[FIT_ROWS_MAX];
    for (int i = 0; i < m; i++)
        om[i] = 2.0 * M_PI * flo * pow(fhi / flo, (double)i / (double)(m - 1));
    static const char *const name[2] = {"pad", "ballast"};
    for (int k = 0; k < (s->has_ballast ? 2 : 1); k++) {
        const double eta = k == 0 ? s->pad.loss_factor : s->ballast.loss_factor;
        if (!(eta >= 0.0) || !isfinite(eta)) {
            SET_ERR("maxwell fit: the %s's loss factor must be >= 0", name[k]);
            memset(fit, 0, sizeof *fit);
            return FT_ERR_INVALID;
        }
        if (eta == 0.0)
            continue; /* no loss: the branches carry nothing */
        double *x = fit->x[k];
        if (fit_weights(fit->tau, n, eta, om, m, x) != 0) {
            SET_ERR("maxwell fit: the least-squares problem is singular (band [%g, %g] Hz, %d "
                    "terms)", flo, fhi, n);
            memset(fit, 0, sizeof *fit);
            return FT_ERR_INVALID;
        }
        for (int j = 0; j < n; j++)
            if (!(x[j] >= 0.0) || !isfinite(x[j])) {
                SET_ERR("maxwell fit: branch %d of %d of the %s has a negative stiffness (not "
                        "passive) for loss factor %g over [%g, %g] Hz; use fewer maxwell_terms",
                        j + 1, n, name[k], eta, flo, fhi);
                memset(fit, 0, sizeof *fit);
                return FT_ERR_INVALID;
            }
    }
    return FT_OK;
}

ft_status ft_support_loss_law_check(const ft_support *s, char *err, size_t errlen)
{
    if (s->loss_law == FT_LOSS_CONSTANT)
        return FT_OK;
    ft__maxwell_fit fit;
    return ft__maxwell_fit_support(s, &fit, err, errlen);
}

/* Two supports' Maxwell laws fit to the same branches: the fit reads the band, the count, the
 * pad's loss factor and, with a ballast, the ballast's. */
int ft__maxwell_same_law(const ft_support *a, const ft_support *b)
{
    return a->maxwell_terms == b->maxwell_terms && a->maxwell_band_hz[0] == b->maxwell_band_hz[0]
           && a->maxwell_band_hz[1] == b->maxwell_band_hz[1]
           && a->pad.loss_factor == b->pad.loss_factor && a->has_ballast == b->has_ballast
           && (!a->has_ballast || a->ballast.loss_factor == b->ballast.loss_factor);
}

int ft__cell_has_maxwell(const ft_cell *cell)
{
    for (size_t i = 0; i < cell->n_bodies; i++)
        if (cell->bodies[i].support.loss_law == FT_LOSS_MAXWELL)
            return 1;
    return 0;
}

ft_status ft__law_table_build(ft__law_table *t, const ft_cell *cell)
{
    memset(t, 0, sizeof *t);
    if (!ft__cell_has_maxwell(cell))
        return FT_OK;
    /* at most one fit per body (a cell's supports mostly share one law) */
    t->of_body = malloc(cell->n_bodies * sizeof *t->of_body);
    t->fits = malloc(cell->n_bodies * sizeof *t->fits);
    if (!t->of_body || !t->fits) {
        ft__law_table_free(t);
        return ft__fail(FT_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support *s = &cell->bodies[i].support;
        t->of_body[i] = SIZE_MAX;
        if (s->loss_law != FT_LOSS_MAXWELL)
            continue;
        size_t f = 0; /* the body of each fit is the first that has it */
        while (f < t->n_fits) {
            size_t b = 0;
            while (t->of_body[b] != f)
                b++;
            if (ft__maxwell_same_law(s, &cell->bodies[b].support))
                break;
            f++;
        }
        if (f == t->n_fits) {
            char err[256] = "";
            if (ft__maxwell_fit_support(s, &t->fits[f], err, sizeof err) != FT_OK) {
                ft__law_table_free(t);
                return ft__fail(FT_ERR_INVALID, "support %zu: %s", i, err);
            }
            t->n_fits++;
        }
        t->of_body[i] = f;
    }
    return FT_OK;
}

const ft__maxwell_fit *ft__law_of(const ft__law_table *t, size_t body)
{
    return t->of_body && t->of_body[body] != SIZE_MAX ? &t->fits[t->of_body[body]] : NULL;
}

void ft__law_table_free(ft__law_table *t)
{
    free(t->fits);
    free(t->of_body);
    memset(t, 0, sizeof *t);
}
