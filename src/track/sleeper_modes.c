/* Free vibration of a sleeper alone on its bed (no rails, no pads), undamped
 * (docs/theory-two-rail.md, "The sleeper's own modes"): a rigid body's heave, roll and pitch
 * in closed form; a beam's modes by the Wittrick-Williams count. The beam is assembled from
 * exact span stiffnesses on spans short enough that none has a clamped-clamped natural
 * frequency below f_max; then the number of natural frequencies below omega is the number of
 * negative eigenvalues of the real symmetric dynamic stiffness K(omega) (its inertia, from
 * LAPACK's symmetric indefinite factorisation), and the k-th natural frequency is where that
 * count reaches k: each bisected on the count from the one below it to f_max, no scan (none
 * missed, however close two are). Coincident modes (the heave and roll of a uniform bed) are
 * counted twice. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/span.h"
#include "track/count.h"
#include "track/track_internal.h"
#include "util/util.h"
#include "util/error.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

typedef struct ww {
    const ft_sleeper *s;
    ft_rail sec;
    size_t n_nodes;
    double *y;
    long *dof;          /* w, psi per node                                    */
    size_t crack;       /* node of a splitting crack, or (size_t)-1           */
    long crack_dof[2];  /* w, psi right of it                                  */
    size_t n;           /* dofs                                               */
    double *K;          /* n x n column-major                                 */
    double *work;
    lapack_int *ipiv;
    lapack_int lwork;
} ww;

/* The undamped bed modulus at y (with the under-sleeper pad in series), 0 without contact. */
static double bed_at(const ft_sleeper *s, double y)
{
    if (s->hanging)
        return 0.0;
    for (size_t z = 0; z < s->n_bed; z++)
        if (y >= s->bed[z].from && y <= s->bed[z].to) {
            const double kb = s->bed[z].modulus.stiffness;
            return s->has_usp ? kb * s->usp.stiffness / (kb + s->usp.stiffness) : kb;
        }
    return 0.0;
}

/* Nodes: ends, zone edges, the crack; spans at most L_max = 1.5 / beta (Euler-Bernoulli
 * wavenumber at f_max; its first clamped-clamped mode is at beta L = 4.73) and a quarter of the
 * shear and longitudinal wavelengths (the Timoshenko clamped spectra), so that no span has a
 * clamped-clamped natural frequency below f_max. */
static int ww_nodes(ww *m, double f_max)
{
    const ft_sleeper *s = m->s;
    const double tol = 1e-12 * s->length;
    double p[TR_MAX_BREAKS];
    const size_t u = ft__tr_sleeper_breaks(s, NULL, 0, p);
    const double w = 2.0 * M_PI * f_max, rho = s->beam == FT_BEAM_EULER_BERNOULLI ? 0.0
                                                                                  : m->sec.mass / s->A;
    double Lmax = 1.5 * pow(s->E * s->second_moment / (m->sec.mass * w * w), 0.25);
    if (rho > 0.0)
        Lmax = fmin(Lmax, 0.25 * 2.0 * M_PI * sqrt(s->E / rho) / w);
    if (s->beam == FT_BEAM_TIMOSHENKO)
        Lmax = fmin(Lmax, 0.25 * 2.0 * M_PI * sqrt(s->kappa * s->G / rho) / w);
    size_t total = 1;
    for (size_t i = 0; i + 1 < u; i++)
        total += (size_t)ceil((p[i + 1] - p[i]) / Lmax);
    m->n_nodes = total;
    m->y = malloc(total * sizeof *m->y);
    m->dof = malloc(2 * total * sizeof *m->dof);
    if (!m->y || !m->dof)
        return -1;
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const size_t ns = (size_t)ceil((p[i + 1] - p[i]) / Lmax);
        for (size_t j = 0; j < ns; j++)
            m->y[k++] = p[i] + (p[i + 1] - p[i]) * (double)j / (double)ns;
    }
    m->y[k] = p[u - 1];
    long d = 0;
    m->crack = (size_t)-1;
    for (size_t i = 0; i < total; i++) {
        m->dof[2 * i] = d++;
        m->dof[2 * i + 1] = d++;
        if (s->crack.present && fabs(m->y[i] - s->crack.position) <= tol
            && (isfinite(s->crack.rotational.stiffness) || s->crack.shear_flexible)) {
            m->crack = i;
            m->crack_dof[0] = s->crack.shear_flexible ? d++ : m->dof[2 * i];
            m->crack_dof[1] = isfinite(s->crack.rotational.stiffness) ? d++ : m->dof[2 * i + 1];
        }
    }
    m->n = (size_t)d;
    m->K = malloc(m->n * m->n * sizeof *m->K);
    m->ipiv = malloc(m->n * sizeof *m->ipiv);
    m->lwork = (lapack_int)(64 * m->n);
    m->work = malloc((size_t)m->lwork * sizeof *m->work);
    return (m->K && m->ipiv && m->work) ? 0 : -1;
}

static void ww_clear(ww *m) { TR_FREE_ALL(m->y, m->dof, m->K, m->ipiv, m->work); }

/* The number of natural frequencies below omega: negative eigenvalues of K(omega). */
static long ww_count(ww *m, double omega)
{
    const size_t n = m->n;
    memset(m->K, 0, n * n * sizeof *m->K);
    for (size_t i = 0; i + 1 < m->n_nodes; i++) {
        const double L = m->y[i + 1] - m->y[i];
        const ft_spring f = {bed_at(m->s, m->y[i] + 0.5 * L), 0.0, 0.0};
        ft__beam b;
        ft__beam_at(&b, &m->sec, &f, omega, 1);
        double complex D[16];
        if (ft__span_stiffness(&b, L, D, NULL, INFINITY) != 0)
            return -1;
        long d[4];
        ft__tr_span_dofs(m->dof, i, m->crack, m->crack_dof, d);
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                m->K[(size_t)d[c] * n + (size_t)d[r]] += creal(D[4 * r + c]);
    }
    if (m->crack != (size_t)-1) {
        const ft_crack *c = &m->s->crack;
        const long a[2] = {m->dof[2 * m->crack], m->dof[2 * m->crack + 1]};
        const double k[2] = {c->shear_flexible ? c->shear.stiffness : 0.0,
                             isfinite(c->rotational.stiffness) ? c->rotational.stiffness : 0.0};
        for (int j = 0; j < 2; j++)
            if (a[j] != m->crack_dof[j]) {
                const size_t p = (size_t)a[j], q = (size_t)m->crack_dof[j];
                m->K[p * n + p] += k[j];
                m->K[q * n + q] += k[j];
                m->K[p * n + q] -= k[j];
                m->K[q * n + p] -= k[j];
            }
    }
    return ft__tr_sym_negcount(m->K, n, m->ipiv, m->work, m->lwork);
}

static size_t rigid_modes(const ft_sleeper *s, double f_max, double *f, size_t max)
{
    double complex m[3];
    ft_sleeper_bed_moments(s, 1.0, 1, m);
    const double M = s->mass, J = s->roll_inertia > 0.0 ? s->roll_inertia
                                                         : s->mass * s->length * s->length / 12.0;
    /* det([[m0 - W M, m1], [m1, m2 - W J]]) = 0 in W = omega^2 */
    const double a = M * J, b = -(creal(m[0]) * J + creal(m[2]) * M);
    const double c = creal(m[0]) * creal(m[2]) - creal(m[1]) * creal(m[1]);
    const double disc = sqrt(fmax(b * b - 4.0 * a * c, 0.0));
    double w2[3] = {(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a), 0.0};
    int nw = 2;
    if (s->pitch_inertia > 0.0 && s->ballast_pitch.stiffness > 0.0 && !s->hanging)
        w2[nw++] = s->ballast_pitch.stiffness / s->pitch_inertia;
    qsort(w2, (size_t)nw, sizeof *w2, ft__cmp_double);
    size_t n = 0;
    for (int i = 0; i < nw; i++) {
        const double fh = sqrt(fmax(w2[i], 0.0)) / (2.0 * M_PI);
        if (fh > 0.0 && fh <= f_max && n < max)
            f[n++] = fh;
    }
    return n;
}

/* Mode k (1-based) in (lo, hi]: count(lo) < k <= count(hi), bisected to 1e-12. */
static double bisect_mode(ww *m, long k, double lo, double hi)
{
    for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; it++) {
        const double mid = 0.5 * (lo + hi);
        if (ww_count(m, 2.0 * M_PI * mid) >= k)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

ft_status ft_sleeper_modes(const ft_sleeper *sleeper, double f_max_hz, size_t n_scan,
                           double *f_hz, size_t max, size_t *n, char *err, size_t errlen)
{
    *n = 0;
    if (!(f_max_hz > 0.0) || !isfinite(f_max_hz)) {
        SET_ERR("sleeper modes: f_max must be > 0");
        return FT_ERR_INVALID;
    }
    ft_sleeper s = *sleeper;
    if (s.n_bed == 0) {
        s.n_bed = 1;
        s.bed[0].from = -0.5 * s.length;
        s.bed[0].to = 0.5 * s.length;
    }
    if (s.model == FT_SLEEPER_RIGID) {
        *n = rigid_modes(&s, f_max_hz, f_hz, max);
        return FT_OK;
    }
    ww m;
    memset(&m, 0, sizeof m);
    m.s = &s;
    ft__sleeper_section(&s, &m.sec);
    if (ww_nodes(&m, f_max_hz) != 0) {
        ww_clear(&m);
        return FT_ERR_NOMEM;
    }
    (void)n_scan; /* the count needs no scan: mode k is where it reaches k */
    ft_status st = FT_OK;
    const long total = ww_count(&m, 2.0 * M_PI * f_max_hz);
    if (total < 0) {
        SET_ERR("sleeper modes: at %g Hz the factorisation failed", f_max_hz);
        st = FT_ERR_NUMERIC;
    }
    double lo = 0.0;
    for (long k = 1; st == FT_OK && k <= total && *n < max; k++) {
        const double f = bisect_mode(&m, k, lo, f_max_hz);
        if (!(f > 0.0)) {
            SET_ERR("sleeper modes: near %g Hz the factorisation failed", lo);
            st = FT_ERR_NUMERIC;
            break;
        }
        f_hz[(*n)++] = f;
        lo = f * (1.0 - 1e-12) > lo ? f * (1.0 - 1e-12) : lo; /* mode k + 1 is not below mode k */
    }
    ww_clear(&m);
    return st;
}
