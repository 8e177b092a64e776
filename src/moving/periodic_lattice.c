/* The periodic-track moving load: the lattice (Bloch-periodic) sums of the free rail's Green's
 * function at one wavenumber (docs/theory-moving-periodic.md, section 4): the closed-form
 * geometric series of the roots, or the reference poles plus explicit harmonics at low
 * frequency, without the harmonics E that the integrand solves for explicitly. */
#include "moving/periodic_internal.h"

#include <math.h>
#include <stdlib.h>

#include "util/util.h"

/* Sum_j e^{-i k j P} e^{-i beta |d0 - j P|}, 0 <= d0 < P, Im beta < 0; E = e^{-i beta P}. */
static inline double complex mp_S(double complex beta, double complex E, double d0, double P,
                                  double complex z)
{
    return cexp(-I * beta * d0) / (1.0 - z * E) + cexp(-I * beta * (P - d0)) / (z - E);
}

/* The harmonic windows at k: E = [e_lo, e_hi] (and m = 0), the stored window [w_lo, w_hi]. */
static void kdat_windows(const ft_moving_periodic_plan *pl, const mp_freq *fr, double k,
                         mp_kdat *kd)
{
    const double P = pl->P;
    const double s = P / MP_TWO_PI;
    kd->k = k;
    kd->z = cexp(I * (k * P));
    const double kE = MP_PI / P;
    kd->e_lo = (long)ceil((-kE - k) * s);
    kd->e_hi = (long)floor((kE - k) * s);
    if (kd->e_hi < kd->e_lo) { /* cannot happen (kE >= pi/P); keep the nearest harmonic */
        kd->e_lo = kd->e_hi = (long)floor(-k * s + 0.5);
    }
    if (fr->spectral) {
        kd->w_lo = (long)ceil((-fr->kc - k) * s);
        kd->w_hi = (long)floor((fr->kc - k) * s);
        if (kd->w_lo > kd->e_lo)
            kd->w_lo = kd->e_lo;
        if (kd->w_hi < kd->e_hi)
            kd->w_hi = kd->e_hi;
    } else {
        kd->w_lo = kd->e_lo;
        kd->w_hi = kd->e_hi;
    }
    kd->zero_slot = (0 < kd->w_lo || 0 > kd->w_hi);
    kd->nw = (size_t)(kd->w_hi - kd->w_lo + 1);
    kd->nE = (size_t)(kd->e_hi - kd->e_lo + 1) + ((0 < kd->e_lo || 0 > kd->e_hi) ? 1 : 0);
}

/* Room for nw + 1 stored harmonics and nE harmonics of E (the arrays double). */
static ft_status kdat_reserve(ft_moving_periodic_plan *pl, size_t nw, size_t nE)
{
    int bad = 0;
    if (nw + 1 > pl->cap_w) {
        const size_t cap = 2 * (nw + 1), b = cap * sizeof(double complex);
        pl->wN = ft__realloc_keep(pl->wN, b, &bad);
        pl->wDp = ft__realloc_keep(pl->wDp, b, &bad);
        pl->wH = ft__realloc_keep(pl->wH, b, &bad);
        pl->wHr = ft__realloc_keep(pl->wHr, b, &bad);
        if (bad)
            return ft__mp_fail(pl, FT_ERR_NOMEM, "out of memory");
        pl->cap_w = cap;
    }
    if (nE > pl->cap_E) {
        const size_t cap = 2 * nE;
        const size_t nf = pl->nf ? pl->nf : 1, c = sizeof(double complex);
        pl->Em = ft__realloc_keep(pl->Em, cap * sizeof *pl->Em, &bad);
        pl->TA = ft__realloc_keep(pl->TA, nf * cap * c, &bad);
        pl->Ab = ft__realloc_keep(pl->Ab, nf * cap * c, &bad);
        pl->ME = ft__realloc_keep(pl->ME, cap * cap * c, &bad);
        pl->cE = ft__realloc_keep(pl->cE, cap * c, &bad);
        pl->piv = ft__realloc_keep(pl->piv, (cap > nf ? cap : nf) * sizeof *pl->piv, &bad);
        if (bad)
            return ft__mp_fail(pl, FT_ERR_NOMEM, "out of memory");
        pl->cap_E = cap;
    }
    return FT_OK;
}

ft_status ft__mp_kdat_setup(ft_moving_periodic_plan *pl, const mp_freq *fr, double k,
                            mp_kdat *kd)
{
    const double P = pl->P;
    const double s = P / MP_TWO_PI;
    kdat_windows(pl, fr, k, kd);
    if (kd->nw > MP_W_CAP)
        return ft__mp_fail(pl, FT_ERR_UNSUPPORTED,
                           "too many Bloch harmonics at one wavenumber (frequency too high)");
    const ft_status st = kdat_reserve(pl, kd->nw, kd->nE);
    if (st != FT_OK)
        return st;
    for (size_t i = 0; i <= kd->nw; i++) {
        long m;
        if (i < kd->nw)
            m = kd->w_lo + (long)i;
        else if (kd->zero_slot)
            m = 0;
        else
            break;
        const double km = k + (double)m / s;
        const double x = km * km;
        const double complex Nm = fr->n1 * x + fr->n0;
        const double complex Dp = (fr->a2 * x + fr->a1) * x + fr->a0;
        pl->wN[i] = Nm;
        pl->wDp[i] = Dp;
        pl->wH[i] = Nm / Dp;
        if (fr->spectral) {
            double complex hr = 0.0;
            for (int j = 0; j < MP_J; j++)
                hr += fr->alpha[j] / (x + pl->rho[j] * pl->rho[j]);
            pl->wHr[i] = hr;
        }
    }
    size_t n = 0;
    for (long m = kd->e_lo; m <= kd->e_hi; m++)
        pl->Em[n++] = m;
    if (0 < kd->e_lo || 0 > kd->e_hi)
        pl->Em[n++] = 0;
    if (fr->spectral) {
        for (int j = 0; j < MP_J; j++)
            kd->Eroot[j] = exp(-pl->rho[j] * P);
    } else {
        for (int i = 0; i < fr->nroot; i++)
            kd->Eroot[i] = cexp(-I * fr->beta[i] * P);
    }
    return FT_OK;
}

/* G''(d0), 0 <= d0 < P: the lattice sum without the harmonics of E. */
static double complex mp_gl0(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                             const mp_kdat *kd, double d0)
{
    const double P = pl->P;
    double complex s = 0.0;
    if (!fr->spectral) {
        for (int i = 0; i < fr->nroot; i++)
            s += fr->amp[i] * mp_S(fr->beta[i], kd->Eroot[i], d0, P, kd->z);
    } else {
        for (int j = 0; j < MP_J; j++)
            s += fr->alpha[j] / (2.0 * pl->rho[j])
                 * mp_S(CMPLX(0.0, -pl->rho[j]), kd->Eroot[j], d0, P, kd->z);
    }
    const double complex w = d0 == 0.0 ? 1.0 : cexp(-I * (MP_TWO_PI * d0 / P));
    double complex ph =
        d0 == 0.0 ? 1.0 : cexp(-I * ((kd->k + MP_TWO_PI * (double)kd->w_lo / P) * d0));
    double complex acc = 0.0;
    const double complex *H = fr->spectral ? pl->wHr : pl->wH;
    for (long m = kd->w_lo; m <= kd->w_hi; m++, ph *= w) {
        const size_t i = (size_t)(m - kd->w_lo);
        if (ft__mp_inE(kd, m))
            acc -= H[i] * ph;
        else
            acc += (pl->wH[i] - pl->wHr[i]) * ph; /* explicit window (spectral only) */
    }
    if (kd->zero_slot)
        acc -= H[kd->nw] * (d0 == 0.0 ? 1.0 : cexp(-I * (kd->k * d0)));
    return s + acc / P;
}

/* G''(delta) for any delta: reduced to [0, P) with the Bloch phase. */
double complex ft__mp_gl(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                         const mp_kdat *kd, double delta)
{
    const double P = pl->P;
    double j = floor(delta / P);
    double d0 = delta - j * P;
    if (d0 >= P) {
        d0 -= P;
        j += 1.0;
    }
    if (d0 < 0.0 || fabs(d0) < 1e-14 * P)
        d0 = 0.0;
    const double complex g = mp_gl0(pl, fr, kd, d0);
    return j == 0.0 ? g : g * cexp(-I * (kd->k * j * P));
}

/* G(delta) with every harmonic (E included). */
double complex ft__mp_glfull(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                             const mp_kdat *kd, double delta)
{
    double complex g = ft__mp_gl(pl, fr, kd, delta);
    const double s = pl->P / MP_TWO_PI;
    for (size_t j = 0; j < kd->nE; j++) {
        const long m = pl->Em[j];
        const double km = kd->k + (double)m / s;
        g += pl->wH[ft__mp_slot(kd, m)] * cexp(-I * (km * delta)) / pl->P;
    }
    return g;
}

/* The test hook of periodic.h: the automatic choice or a chosen method. */
ft_status ft__mp_lattice(ft_moving_periodic_plan *plan, double k, double omega, double delta,
                         int method, long n_direct, double complex *gl)
{
    ft_moving_periodic_plan *pl = plan;
    mp_freq fr;
    if (pl->continuous)
        return FT_ERR_INVALID;
    if (ft__mp_freq_setup(pl, omega, &fr) != 0)
        return FT_ERR_NUMERIC;
    mp_kdat kd;
    ft_status st = ft__mp_kdat_setup(pl, &fr, k, &kd); /* E of the automatic choice */
    if (st != FT_OK)
        return st;
    const long e_lo = kd.e_lo, e_hi = kd.e_hi;
    if (method == FT__MP_LATTICE_DIRECT) {
        const double P = pl->P;
        double complex acc = 0.0;
        const long mc = (long)floor(-k * P / MP_TWO_PI + 0.5);
        /* sum from the outside in (smallest terms first) */
        for (long d = n_direct; d >= 0; d--) {
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                if (d == 0 && sgn > 0)
                    continue;
                const long m = mc + sgn * d;
                if (m == 0 || (m >= e_lo && m <= e_hi))
                    continue;
                const double km = k + MP_TWO_PI * (double)m / P;
                const double x = km * km;
                const double complex H = (fr.n1 * x + fr.n0) / ((fr.a2 * x + fr.a1) * x + fr.a0);
                acc += H * cexp(-I * (km * delta));
            }
        }
        *gl = acc / P;
        return FT_OK;
    }
    if (method == FT__MP_LATTICE_CLOSED || method == FT__MP_LATTICE_SPECTRAL) {
        const int want = method == FT__MP_LATTICE_SPECTRAL;
        if (fr.spectral != want) {
            if (!want && (fr.bmax == 0.0 || fr.amp[0] == 0.0 || fr.amp[1] == 0.0))
                return FT_ERR_NUMERIC;
            fr.spectral = want;
            if (want)
                ft__mp_reference(pl, &fr); /* as the root set-up does */
            st = ft__mp_kdat_setup(pl, &fr, k, &kd);
            if (st != FT_OK)
                return st;
        }
    }
    *gl = ft__mp_gl(pl, &fr, &kd, delta);
    return FT_OK;
}
