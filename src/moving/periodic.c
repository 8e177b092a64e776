/* A moving (oscillating) load on the periodically supported rail of an ft_cell: harmonic
 * amplitudes of the load-point displacement by an exact wavenumber integral, with the support
 * reactions solved through the Bloch-periodic lattice sums of the free rail
 * (docs/theory-moving-periodic.md). */
#include "floqtrack/moving_periodic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floquet.h"
#include "floqtrack/moving_load.h"
#include "model/model_internal.h"
#include "moving/periodic.h"
#include "util/util.h"

#define MP_PI 3.14159265358979323846
#define MP_TWO_PI (2.0 * MP_PI)

/* Lattice sums (theory note, section 4). */
#define MP_J 4                  /* reference poles rho_j = (1 + j) / P, j = 1..MP_J          */
#define MP_THETA 3.0            /* |beta| P below which the accelerated harmonic sum is used  */
#define MP_KC_FACTOR 16.0       /* explicit harmonics up to |k_m| = 16 max(|beta|, rho_J)     */
#define MP_W_CAP 1000000        /* most harmonics summed explicitly at one wavenumber        */

/* Quadrature (theory note, section 6). */
#define MP_NMAX 64              /* most harmonics per side                                   */
#define MP_PANEL_FACTOR 8.0     /* panel width <= 8 x the least Bloch attenuation (1/m)      */
#define MP_MAX_INTERVALS 200000 /* adaptive subdivisions per integral                        */
#define MP_MAX_PANELS 40000     /* initial panels per integral                               */
#define MP_N_GAMMA 240          /* frequencies of the Bloch attenuation table                */
#define MP_TAIL_ROUNDS 16       /* doublings of the truncation wavenumber K                  */

/* ---------------------------------------------------------------------------------------------
 * Gauss-Kronrod 7/15 on [-1, 1]
 * ------------------------------------------------------------------------------------------- */

static const double mp_xk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double mp_wk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double mp_wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

void ft__mp_gk15(const double **xk, const double **wk, const double **wg)
{
    *xk = mp_xk;
    *wk = mp_wk;
    *wg = mp_wg;
}

/* ---------------------------------------------------------------------------------------------
 * Plan
 * ------------------------------------------------------------------------------------------- */

typedef struct mp_body {
    ft_support s;
    int rigid;
    int nf;
    size_t f[2];       /* fastener indices                                    */
    double arm[2];     /* lever arms from the sleeper centre, m              */
    int pitch;         /* the pitch degree of freedom is active             */
} mp_body;

/* Everything that depends on the ground frequency omega only. */
typedef struct mp_freq {
    double omega;
    double complex n1, n0, a2, a1, a0; /* H = (n1 x + n0) / (a2 x^2 + a1 x + a0), x = k^2     */
    double complex cf;                 /* continuous foundation, N/m^2                         */
    int spectral;                      /* 1: reference poles + explicit harmonics              */
    int nroot;
    double complex beta[2];            /* free-rail wavenumbers, Im < 0                         */
    double complex amp[2];             /* G(x) = sum amp_i e^{-i beta_i |x|}                     */
    double complex alpha[MP_J];        /* reference H_ref = sum alpha_j / (x + rho_j^2)        */
    double bmax;                       /* max |beta_i|                                         */
    double kc;                         /* explicit harmonics up to |k_m| = kc (spectral)       */
} mp_freq;

/* The harmonic windows at one wavenumber k. */
typedef struct mp_kdat {
    double k;
    double complex z;                  /* e^{i k P}                                            */
    long e_lo, e_hi;                   /* E: [e_lo, e_hi] and m = 0                              */
    long w_lo, w_hi;                   /* stored harmonics (E window and explicit window)       */
    int zero_slot;                     /* m = 0 lies outside [w_lo, w_hi]: stored at nw          */
    size_t nw, nE;
    double complex Eroot[MP_J];        /* e^{-i beta P} of the roots or reference poles         */
} mp_kdat;

/* Workspace of one adaptive integral (two exist, so that integrals can be nested). */
typedef struct mp_qws {
    size_t cap;
    double *a, *b, *err;
    double complex *res;
    size_t *heap;
    double complex *f, *K, *G, *t1, *t2;
} mp_qws;

/* An exact load-point position that lies on a fastener (modulo P). */
typedef struct mp_pair {
    size_t ix;   /* exact position    */
    size_t h;    /* fastener          */
} mp_pair;

struct ft_moving_periodic_plan {
    ft_cell cell;
    ft_beam_theory beam;
    double EI, kGA, m, rhoI, eta;
    double P;
    int continuous;
    ft_spring fnd;
    size_t nb;
    mp_body *body;
    size_t nf;
    double *X0;          /* fastener positions (bodies unwrapped), cell coordinates          */
    double *X;           /* X0 - x_start: coordinates of the load's frame at t = 0           */
    size_t *fbody;       /* body of each fastener                                            */
    int *flocal;         /* 0 or 1: which fastener of its body                                 */

    /* request */
    size_t n_speeds, n_freq;
    double *speeds, *freqs;
    double F;
    size_t N, npts, n_exact;
    double *x_exact;     /* relative to x_start                                              */
    double x_start;
    int causal;
    double rtol;
    int keep_history, refine;
    double v_limit;

    /* reference poles */
    double rho[MP_J];
    double vinv[MP_J][MP_J];

    /* Bloch attenuation table: gamma(omega) in 1/m on a log grid */
    size_t n_gam;
    double gam_lw0, gam_dlw;
    double *gam;

    /* workspace */
    double complex *Kb;  /* 4 per body */
    size_t cap_w, cap_E;
    double complex *wN, *wDp, *wH, *wHr; /* per stored harmonic */
    long *Em;
    double complex *G, *Q, *TA, *ME, *cE, *r, *Ab;
    double complex *outk;  /* one integrand vector */
    /* quadrature */
    size_t nc;
    size_t nc_max;       /* largest component count of any integral                         */
    mp_qws qw[2];        /* outer and inner integrals                                        */
    /* exact components on fasteners */
    size_t n_pair;
    mp_pair *pair;
    double dmin;         /* least distance (mod P) of an exact position from a fastener it is
                            not on, m                                                          */
    double complex *xtail, *phi_y, *phi_g, *phi_q;
    double *edges;
    size_t edge_cap;
    size_t n_eval;
    char errmsg[256];
};

static ft_status mp_fail(ft_moving_periodic_plan *pl, ft_status st, const char *msg)
{
    if (pl)
        snprintf(pl->errmsg, sizeof pl->errmsg, "%s", msg);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Small dense complex LU (row-major), partial pivoting
 * ------------------------------------------------------------------------------------------- */

static double mp_mag(double complex z) { return fabs(creal(z)) + fabs(cimag(z)); }

/* Solve A X = B in place (A n x n, B n x nrhs, both row-major). -1 if singular. */
static int mp_solve(double complex *A, size_t n, double complex *B, size_t nrhs)
{
    for (size_t c = 0; c < n; c++) {
        size_t p = c;
        double best = mp_mag(A[c * n + c]);
        for (size_t i = c + 1; i < n; i++) {
            const double v = mp_mag(A[i * n + c]);
            if (v > best) {
                best = v;
                p = i;
            }
        }
        if (!(best > 0.0) || !isfinite(best))
            return -1;
        if (p != c) {
            for (size_t j = 0; j < n; j++) {
                const double complex t = A[c * n + j];
                A[c * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
            for (size_t j = 0; j < nrhs; j++) {
                const double complex t = B[c * nrhs + j];
                B[c * nrhs + j] = B[p * nrhs + j];
                B[p * nrhs + j] = t;
            }
        }
        const double complex inv = 1.0 / A[c * n + c];
        for (size_t i = c + 1; i < n; i++) {
            const double complex f = A[i * n + c] * inv;
            if (f == 0.0)
                continue;
            for (size_t j = c + 1; j < n; j++)
                A[i * n + j] -= f * A[c * n + j];
            for (size_t j = 0; j < nrhs; j++)
                B[i * nrhs + j] -= f * B[c * nrhs + j];
        }
    }
    for (size_t c = n; c-- > 0;) {
        const double complex inv = 1.0 / A[c * n + c];
        for (size_t j = 0; j < nrhs; j++) {
            double complex s = B[c * nrhs + j];
            for (size_t i = c + 1; i < n; i++)
                s -= A[c * n + i] * B[i * nrhs + j];
            B[c * nrhs + j] = s * inv;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Rail, supports and the free-rail Green's function at one ground frequency
 * ------------------------------------------------------------------------------------------- */

static double mp_sign(const ft_moving_periodic_plan *pl, double omega)
{
    if (!pl->causal)
        return 1.0;
    return omega > 0.0 ? 1.0 : (omega < 0.0 ? -1.0 : 0.0);
}

static double complex mp_spring(const ft_spring *s, double omega, double sg)
{
    return CMPLX(s->stiffness, s->stiffness * s->loss_factor * sg) + CMPLX(0.0, omega * s->damping);
}

/* The 2x2 (or 1x1 in K[0]) dynamic stiffness a support body presents to the rail at its
 * fasteners, condensed as the cell solver does (ft__body_stiffness), with the springs of
 * mp_spring (loss factor signed by sg). -1 if singular. */
static int mp_body_stiffness(const mp_body *b, double omega, double sg, double complex K[4])
{
    const ft_support *s = &b->s;
    /* a hanging sleeper (ft_support.hanging) has no ballast under it, as in the cell solver */
    return ft__body_stiffness(s, mp_spring(&s->pad, omega, sg),
                              s->hanging ? 0.0 : mp_spring(&s->ballast, omega, sg),
                              s->hanging ? 0.0 : mp_spring(&s->ballast_pitch, omega, sg), omega,
                              b->nf, b->pitch,
                              b->arm, K);
}

/* Coefficients of H(x) = N(x) / Dp(x), x = k^2, at ground frequency omega. */
static void mp_coeffs(const ft_moving_periodic_plan *pl, double omega, mp_freq *fr)
{
    const double sg = mp_sign(pl, omega);
    const double complex ec = CMPLX(1.0, pl->eta * sg);
    const double complex EI = pl->EI * ec;
    const double w2 = omega * omega;
    fr->omega = omega;
    if (pl->beam == FT_BEAM_TIMOSHENKO) {
        const double complex kGA = pl->kGA * ec;
        fr->n1 = EI;
        fr->n0 = kGA - pl->rhoI * w2;
        fr->a2 = kGA * EI;
        fr->a1 = -(kGA * pl->rhoI + pl->m * EI) * w2;
        fr->a0 = -pl->m * w2 * fr->n0;
    } else {
        fr->n1 = 0.0;
        fr->n0 = 1.0;
        fr->a2 = EI;
        fr->a1 = -pl->rhoI * w2;
        fr->a0 = -pl->m * w2;
    }
    fr->cf = pl->continuous ? mp_spring(&pl->fnd, omega, sg) : 0.0;
}

/* Roots x of a2 x^2 + a1 x + a0 (cancellation-free). */
static void mp_quad_roots(double complex a2, double complex a1, double complex a0,
                          double complex x[2])
{
    if (a0 == 0.0 && a1 == 0.0) {
        x[0] = x[1] = 0.0;
        return;
    }
    double complex sq = csqrt(a1 * a1 - 4.0 * a2 * a0);
    if (creal(conj(a1) * sq) < 0.0)
        sq = -sq;
    const double complex q = -0.5 * (a1 + sq);
    x[0] = q / a2;
    x[1] = q != 0.0 ? a0 / q : 0.0;
}

static double complex mp_root_im_neg(double complex x)
{
    double complex b = csqrt(x);
    if (cimag(b) > 0.0)
        b = -b;
    return b;
}

/* The reference H_ref = sum alpha_j / (x + rho_j^2) matching H's first MP_J asymptotic terms,
 * and the explicit-harmonic limit kc, of the spectral regime. */
static void mp_reference(const ft_moving_periodic_plan *pl, mp_freq *fr)
{
    const double P = pl->P;
    /* asymptotic coefficients h_p of H in u = 1/x: (n1 + n0 u)/(a2 + a1 u + a0 u^2) */
    double complex g[MP_J + 1];
    g[0] = fr->n1 / fr->a2;
    g[1] = (fr->n0 - fr->a1 * g[0]) / fr->a2;
    for (int q = 2; q <= MP_J; q++)
        g[q] = -(fr->a1 * g[q - 1] + fr->a0 * g[q - 2]) / fr->a2;
    double complex hs[MP_J];
    double scale = 1.0;
    for (int p = 0; p < MP_J; p++) {
        hs[p] = g[p] * scale;
        scale *= P * P;
    }
    for (int j = 0; j < MP_J; j++) {
        double complex a = 0.0;
        for (int p = 0; p < MP_J; p++)
            a += pl->vinv[j][p] * hs[p];
        fr->alpha[j] = a;
    }
    fr->kc = MP_KC_FACTOR * fmax(fr->bmax, pl->rho[MP_J - 1]);
}

/* Free-rail wavenumbers, the regime of the lattice sums and the reference poles. */
static void mp_roots(const ft_moving_periodic_plan *pl, mp_freq *fr)
{
    const double P = pl->P;
    double complex x[2];
    mp_quad_roots(fr->a2, fr->a1, fr->a0, x);
    fr->nroot = 2;
    fr->bmax = 0.0;
    double bmin = INFINITY;
    int bad = 0;
    for (int i = 0; i < 2; i++) {
        fr->beta[i] = mp_root_im_neg(x[i]);
        const double a = cabs(fr->beta[i]);
        fr->bmax = fmax(fr->bmax, a);
        bmin = fmin(bmin, a);
        if (!(fabs(cimag(fr->beta[i])) > 1e-13 * a))
            bad = 1;
        const double complex dp = 2.0 * fr->a2 * x[i] + fr->a1;
        if (dp == 0.0 || fr->beta[i] == 0.0) {
            bad = 1;
            fr->amp[i] = 0.0;
        } else {
            fr->amp[i] = -I * (fr->n1 * x[i] + fr->n0) / (2.0 * fr->beta[i] * dp);
        }
    }
    if (cabs(x[0] - x[1]) <= 1e-8 * (cabs(x[0]) + cabs(x[1])))
        bad = 1;
    fr->spectral = bad || bmin * P < MP_THETA;
    if (fr->spectral) {
        mp_reference(pl, fr);
    } else {
        fr->kc = 0.0;
    }
}

static int mp_freq_setup(ft_moving_periodic_plan *pl, double omega, mp_freq *fr)
{
    mp_coeffs(pl, omega, fr);
    if (pl->continuous)
        return 0;
    mp_roots(pl, fr);
    const double sg = mp_sign(pl, omega);
    for (size_t b = 0; b < pl->nb; b++) {
        if (pl->body[b].rigid)
            continue;
        if (mp_body_stiffness(&pl->body[b], omega, sg, pl->Kb + 4 * b) != 0)
            return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Lattice sums
 * ------------------------------------------------------------------------------------------- */

/* Sum_j e^{-i k j P} e^{-i beta |d0 - j P|}, 0 <= d0 < P, Im beta < 0; E = e^{-i beta P}. */
static inline double complex mp_S(double complex beta, double complex E, double d0, double P,
                                  double complex z)
{
    return cexp(-I * beta * d0) / (1.0 - z * E) + cexp(-I * beta * (P - d0)) / (z - E);
}

static inline int mp_inE(const mp_kdat *kd, long m)
{
    return m == 0 || (m >= kd->e_lo && m <= kd->e_hi);
}

/* Set up the harmonic windows at k and fill N, Dp, H (and H_ref) of the stored harmonics. */
static ft_status mp_kdat_setup(ft_moving_periodic_plan *pl, const mp_freq *fr, double k,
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
    if (kd->nw > MP_W_CAP)
        return mp_fail(pl, FT_ERR_UNSUPPORTED,
                       "too many Bloch harmonics at one wavenumber (frequency too high)");
    /* workspace */
    if (kd->nw + 1 > pl->cap_w) {
        const size_t cap = 2 * (kd->nw + 1);
        double complex *a = realloc(pl->wN, cap * sizeof *a);
        if (a)
            pl->wN = a;
        double complex *b = realloc(pl->wDp, cap * sizeof *b);
        if (b)
            pl->wDp = b;
        double complex *c = realloc(pl->wH, cap * sizeof *c);
        if (c)
            pl->wH = c;
        double complex *d = realloc(pl->wHr, cap * sizeof *d);
        if (d)
            pl->wHr = d;
        if (!a || !b || !c || !d)
            return mp_fail(pl, FT_ERR_NOMEM, "out of memory");
        pl->cap_w = cap;
    }
    if (kd->nE > pl->cap_E) {
        const size_t cap = 2 * kd->nE;
        const size_t nf = pl->nf ? pl->nf : 1;
        long *em = realloc(pl->Em, cap * sizeof *em);
        if (em)
            pl->Em = em;
        double complex *ta = realloc(pl->TA, nf * cap * sizeof *ta);
        if (ta)
            pl->TA = ta;
        double complex *ab = realloc(pl->Ab, nf * cap * sizeof *ab);
        if (ab)
            pl->Ab = ab;
        double complex *me = realloc(pl->ME, cap * cap * sizeof *me);
        if (me)
            pl->ME = me;
        double complex *ce = realloc(pl->cE, cap * sizeof *ce);
        if (ce)
            pl->cE = ce;
        if (!em || !ta || !ab || !me || !ce)
            return mp_fail(pl, FT_ERR_NOMEM, "out of memory");
        pl->cap_E = cap;
    }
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

/* Index of harmonic m in the stored arrays, or -1. */
static inline long mp_slot(const mp_kdat *kd, long m)
{
    if (m >= kd->w_lo && m <= kd->w_hi)
        return m - kd->w_lo;
    if (m == 0 && kd->zero_slot)
        return (long)kd->nw;
    return -1;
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
        if (mp_inE(kd, m))
            acc -= H[i] * ph;
        else
            acc += (pl->wH[i] - pl->wHr[i]) * ph; /* explicit window (spectral only) */
    }
    if (kd->zero_slot)
        acc -= H[kd->nw] * (d0 == 0.0 ? 1.0 : cexp(-I * (kd->k * d0)));
    return s + acc / P;
}

/* G''(delta) for any delta: reduced to [0, P) with the Bloch phase. */
static double complex mp_gl(const ft_moving_periodic_plan *pl, const mp_freq *fr,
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

/* ---------------------------------------------------------------------------------------------
 * The integrand
 * ------------------------------------------------------------------------------------------- */

typedef struct mp_point {
    double V;
    double Om;
    double K_taper;    /* exact components are multiplied by chi beyond |k| = K_taper ... */
    double w_taper;    /* ... over the width w_taper (0: no taper)                          */
} mp_point;

/* The C-infinity taper: 1 for u <= 0, 0 for u >= 1. */
static double mp_chi(double u)
{
    if (u <= 0.0)
        return 1.0;
    if (u >= 1.0)
        return 0.0;
    const double a = exp(-1.0 / u), b = exp(-1.0 / (1.0 - u));
    return b / (a + b);
}

/* out[n + N] = c_{-n}(k), n = -N..N; out[2N + 1 + i] = e^{i k x_i} W(x_i; k) (exact). */
static ft_status mp_integrand(ft_moving_periodic_plan *pl, const mp_point *pt, double k,
                              double complex *out)
{
    const size_t N = pl->N;
    const double P = pl->P;
    const double s = P / MP_TWO_PI;
    const double omega = pt->Om + k * pt->V;
    mp_freq fr;
    pl->n_eval++;
    if (mp_freq_setup(pl, omega, &fr) != 0)
        return mp_fail(pl, FT_ERR_NUMERIC, "a support body is singular (sleeper anti-resonance)");
    if (pl->continuous) {
        const double x = k * k;
        const double complex Nm = fr.n1 * x + fr.n0;
        const double complex D = (fr.a2 * x + fr.a1) * x + fr.a0 + fr.cf * Nm;
        for (size_t i = 0; i < pl->nc; i++)
            out[i] = 0.0;
        out[N] = Nm / D;
        for (size_t i = 0; i < pl->n_exact; i++)
            out[2 * N + 1 + i] = out[N];
        return FT_OK;
    }
    mp_kdat kd;
    ft_status st = mp_kdat_setup(pl, &fr, k, &kd);
    if (st != FT_OK)
        return st;
    const size_t nf = pl->nf, nE = kd.nE;
    const double *X = pl->X;

    /* lattice matrix */
    for (size_t f = 0; f < nf; f++)
        for (size_t g = 0; g < nf; g++) {
            if (f > 0 && g > 0 && fabs((X[f] - X[g]) - (X[f - 1] - X[g - 1])) == 0.0) {
                pl->G[f * nf + g] = pl->G[(f - 1) * nf + (g - 1)];
                continue;
            }
            pl->G[f * nf + g] = mp_gl(pl, &fr, &kd, X[f] - X[g]);
        }
    /* A[f][j] = e^{-i k_{m_j} X_f} */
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
    /* Q r = T A c_E: elastic rows r_f + sum K G r = K A c; rigid rows G r = A c */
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
    if (mp_solve(pl->Q, nf, pl->TA, nE) != 0)
        return mp_fail(pl, FT_ERR_NUMERIC, "singular support system");
    double complex *R = pl->TA; /* nf x nE */
    /* E system: Dp_m c_m + (N_m / P) b_m^T R c = N_m delta_m0 */
    double complex *ME = pl->ME, *cE = pl->cE;
    for (size_t i = 0; i < nE; i++) {
        const long m = pl->Em[i];
        const long sl = mp_slot(&kd, m);
        const double complex Nm = pl->wN[sl], Dp = pl->wDp[sl];
        for (size_t j = 0; j < nE; j++) {
            double complex acc = 0.0;
            for (size_t g = 0; g < nf; g++)
                acc += conj(pl->Ab[g * nE + i]) * R[g * nE + j];
            ME[i * nE + j] = Nm * acc / P + (i == j ? Dp : 0.0);
        }
        cE[i] = m == 0 ? Nm : 0.0;
    }
    if (mp_solve(ME, nE, cE, 1) != 0)
        return mp_fail(pl, FT_ERR_NUMERIC, "singular harmonic system (undamped resonance)");
    for (size_t g = 0; g < nf; g++) {
        double complex acc = 0.0;
        for (size_t j = 0; j < nE; j++)
            acc += R[g * nE + j] * cE[j];
        pl->r[g] = acc;
    }
    /* outputs */
    for (long n = -(long)N; n <= (long)N; n++) {
        const long m = -n;
        double complex v;
        if (mp_inE(&kd, m)) {
            size_t idx = (size_t)(m - kd.e_lo);
            if (m < kd.e_lo || m > kd.e_hi)
                idx = nE - 1;
            v = cE[idx];
        } else {
            const long sl = mp_slot(&kd, m);
            const double km = k + (double)m / s;
            double complex H;
            if (sl >= 0) {
                H = pl->wH[sl];
            } else {
                const double x = km * km;
                H = (fr.n1 * x + fr.n0) / ((fr.a2 * x + fr.a1) * x + fr.a0);
            }
            double complex acc = 0.0;
            for (size_t g = 0; g < nf; g++)
                acc += cexp(I * (km * X[g])) * pl->r[g];
            v = -H * acc / P;
        }
        out[(size_t)(n + (long)N)] = v;
    }
    /* exact load-point components: e^{i k x} W(x) = sum_E c_m e^{-i 2 pi m x / P}
     * - e^{i k x} sum_g G''(x - X_g) r_g */
    for (size_t i = 0; i < pl->n_exact; i++) {
        const double x = pl->x_exact[i];
        double complex acc = 0.0;
        for (size_t j = 0; j < nE; j++)
            acc += cE[j] * cexp(-I * ((double)pl->Em[j] * x / s));
        double complex sc = 0.0;
        for (size_t g = 0; g < nf; g++)
            sc += mp_gl(pl, &fr, &kd, x - X[g]) * pl->r[g];
        out[2 * N + 1 + i] = acc - cexp(I * (k * x)) * sc;
    }
    for (size_t i = 0; i < pl->nc; i++)
        if (!isfinite(creal(out[i])) || !isfinite(cimag(out[i])))
            return mp_fail(pl, FT_ERR_NUMERIC, "non-finite integrand");
    return FT_OK;
}

/* The free rail (or the continuous track) at the load's own harmonic: the tail integrand. */
static double complex mp_htail(const ft_moving_periodic_plan *pl, const mp_point *pt, double k)
{
    mp_freq fr;
    mp_coeffs(pl, pt->Om + k * pt->V, &fr);
    const double x = k * k;
    const double complex Nm = fr.n1 * x + fr.n0;
    return Nm / ((fr.a2 * x + fr.a1) * x + fr.a0 + fr.cf * Nm);
}

/* ---------------------------------------------------------------------------------------------
 * Vector adaptive Gauss-Kronrod quadrature
 * ------------------------------------------------------------------------------------------- */

typedef ft_status (*mp_fn)(ft_moving_periodic_plan *pl, const void *ctx, double u,
                           double complex *out);

typedef struct mp_tailctx {
    mp_point pt;
    double K;
    double sign;
} mp_tailctx;

static ft_status mp_fn_central(ft_moving_periodic_plan *pl, const void *ctx, double u,
                               double complex *out)
{
    const mp_point *pt = ctx;
    ft_status st = mp_integrand(pl, pt, u, out);
    if (st == FT_OK && pt->w_taper > 0.0 && fabs(u) > pt->K_taper) {
        const double chi = mp_chi((fabs(u) - pt->K_taper) / pt->w_taper);
        for (size_t i = 2 * pl->N + 1; i < pl->nc; i++)
            out[i] *= chi;
    }
    return st;
}

/* k = sign K / t, dk = K / t^2 dt: one component */
static ft_status mp_fn_tail(ft_moving_periodic_plan *pl, const void *ctx, double t,
                            double complex *out)
{
    const mp_tailctx *c = ctx;
    const double k = c->sign * c->K / t;
    pl->n_eval++;
    out[0] = mp_htail(pl, &c->pt, k) * (c->K / (t * t));
    if (!isfinite(creal(out[0])) || !isfinite(cimag(out[0])))
        return mp_fail(pl, FT_ERR_NUMERIC, "non-finite tail integrand");
    return FT_OK;
}

static ft_status mp_quad_reserve(ft_moving_periodic_plan *pl, mp_qws *ws, size_t n)
{
    if (n <= ws->cap)
        return FT_OK;
    size_t cap = ws->cap ? ws->cap : 1024;
    while (cap < n)
        cap *= 2;
    const size_t ncc = pl->nc_max;
    double *a = realloc(ws->a, cap * sizeof *a);
    if (a)
        ws->a = a;
    double *b = realloc(ws->b, cap * sizeof *b);
    if (b)
        ws->b = b;
    double *e = realloc(ws->err, cap * sizeof *e);
    if (e)
        ws->err = e;
    size_t *h = realloc(ws->heap, cap * sizeof *h);
    if (h)
        ws->heap = h;
    double complex *r = realloc(ws->res, cap * ncc * sizeof *r);
    if (r)
        ws->res = r;
    if (!a || !b || !e || !h || !r)
        return mp_fail(pl, FT_ERR_NOMEM, "out of memory");
    ws->cap = cap;
    return FT_OK;
}

/* Gauss-Kronrod 15 on [a, b] for nc components: res (nc), err = max over components of
 * |K15 - G7|. */
static ft_status mp_gk15(ft_moving_periodic_plan *pl, mp_qws *ws, mp_fn fn, const void *ctx,
                         size_t nc, double a, double b, double complex *res, double *err)
{
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double complex *fK = ws->K, *fG = ws->G, *f1 = ws->t1, *f2 = ws->t2;
    ft_status st = fn(pl, ctx, c, f1);
    if (st != FT_OK)
        return st;
    for (size_t i = 0; i < nc; i++) {
        fK[i] = mp_wk[7] * f1[i];
        fG[i] = mp_wg[3] * f1[i];
    }
    for (int j = 0; j < 7; j++) {
        const double dx = h * mp_xk[j];
        st = fn(pl, ctx, c - dx, f1);
        if (st != FT_OK)
            return st;
        st = fn(pl, ctx, c + dx, f2);
        if (st != FT_OK)
            return st;
        for (size_t i = 0; i < nc; i++) {
            const double complex sum = f1[i] + f2[i];
            fK[i] += mp_wk[j] * sum;
            if (j & 1)
                fG[i] += mp_wg[j / 2] * sum;
        }
    }
    double e = 0.0;
    for (size_t i = 0; i < nc; i++) {
        res[i] = h * fK[i];
        e = fmax(e, cabs(h * (fK[i] - fG[i])));
    }
    *err = e;
    return FT_OK;
}

static void mp_heap_up(mp_qws *ws, size_t pos)
{
    size_t *hp = ws->heap;
    while (pos > 0) {
        const size_t par = (pos - 1) / 2;
        if (ws->err[hp[par]] >= ws->err[hp[pos]])
            break;
        const size_t t = hp[par];
        hp[par] = hp[pos];
        hp[pos] = t;
        pos = par;
    }
}

static void mp_heap_down(mp_qws *ws, size_t n, size_t pos)
{
    size_t *hp = ws->heap;
    for (;;) {
        const size_t l = 2 * pos + 1, r = l + 1;
        size_t big = pos;
        if (l < n && ws->err[hp[l]] > ws->err[hp[big]])
            big = l;
        if (r < n && ws->err[hp[r]] > ws->err[hp[big]])
            big = r;
        if (big == pos)
            break;
        const size_t t = hp[big];
        hp[big] = hp[pos];
        hp[pos] = t;
        pos = big;
    }
}

typedef struct mp_qout {
    double err;        /* estimated absolute error (max over components, summed over panels) */
    int converged;
} mp_qout;

/* Integrate fn over the panels edges[0..n_edges) into res (nc components, added to res):
 * global adaptive bisection of the panel with the largest error until the summed error is
 * <= max(rtol |res[main] + extra|, atol). level: 0 outer, 1 inner workspace. */
static ft_status mp_integrate(ft_moving_periodic_plan *pl, int level, mp_fn fn, const void *ctx,
                              size_t nc, size_t main, const double *edges, size_t n_edges,
                              double complex extra, double rtol, double atol,
                              double complex *res, mp_qout *qo)
{
    mp_qws *ws = &pl->qw[level];
    qo->err = 0.0;
    qo->converged = 1;
    if (n_edges < 2)
        return FT_OK;
    const size_t np = n_edges - 1;
    ft_status st = mp_quad_reserve(pl, ws, np + 16);
    if (st != FT_OK)
        return st;
    double complex *total = ws->f; /* nc */
    for (size_t i = 0; i < nc; i++)
        total[i] = 0.0;
    double esum = 0.0, frozen = 0.0;
    size_t n = 0;
    for (size_t p = 0; p < np; p++) {
        if (!(edges[p + 1] > edges[p]))
            continue;
        double e;
        st = mp_gk15(pl, ws, fn, ctx, nc, edges[p], edges[p + 1], ws->res + n * nc, &e);
        if (st != FT_OK)
            return st;
        ws->a[n] = edges[p];
        ws->b[n] = edges[p + 1];
        ws->err[n] = e;
        for (size_t i = 0; i < nc; i++)
            total[i] += ws->res[n * nc + i];
        esum += e;
        ws->heap[n] = n;
        mp_heap_up(ws, n);
        n++;
    }
    size_t iter = 0;
    for (;;) {
        const double target = fmax(rtol * cabs(total[main] + res[main] + extra), atol);
        if (esum + frozen <= target || n == 0)
            break;
        if (esum <= 0.0 || n >= MP_MAX_INTERVALS) {
            qo->converged = 0;
            break;
        }
        st = mp_quad_reserve(pl, ws, n + 2);
        if (st != FT_OK)
            return st;
        const size_t i = ws->heap[0];
        const double a = ws->a[i], b = ws->b[i];
        const double mid = 0.5 * (a + b);
        if (!(mid > a && mid < b) || (b - a) <= 1e-13 * fmax(1.0, fabs(a) + fabs(b))) {
            /* cannot be split further: keep its error aside */
            frozen += ws->err[i];
            esum -= ws->err[i];
            ws->err[i] = 0.0;
            mp_heap_down(ws, n, 0);
            continue;
        }
        double el, er;
        double complex *rl = ws->res + i * nc, *rr = ws->res + n * nc;
        for (size_t c = 0; c < nc; c++)
            total[c] -= rl[c];
        esum -= ws->err[i];
        st = mp_gk15(pl, ws, fn, ctx, nc, a, mid, rl, &el);
        if (st != FT_OK)
            return st;
        st = mp_gk15(pl, ws, fn, ctx, nc, mid, b, rr, &er);
        if (st != FT_OK)
            return st;
        for (size_t c = 0; c < nc; c++)
            total[c] += rl[c] + rr[c];
        ws->b[i] = mid;
        ws->err[i] = el;
        ws->a[n] = mid;
        ws->b[n] = b;
        ws->err[n] = er;
        esum += el + er;
        mp_heap_down(ws, n, 0);
        ws->heap[n] = n;
        mp_heap_up(ws, n);
        n++;
        if (++iter % 512 == 0) {
            esum = 0.0;
            for (size_t j = 0; j < n; j++)
                esum += ws->err[j];
        }
    }
    for (size_t c = 0; c < nc; c++)
        res[c] += total[c];
    qo->err = esum + frozen;
    return FT_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Panels
 * ------------------------------------------------------------------------------------------- */

/* Least attenuation (1/m) of the track's Bloch waves at |omega|: the half-width of the
 * narrowest resonance peak of the integrand. */
static double mp_gamma(const ft_moving_periodic_plan *pl, double omega)
{
    omega = fabs(omega);
    if (pl->continuous) {
        mp_freq fr;
        mp_coeffs(pl, omega, &fr);
        double complex x[2];
        mp_quad_roots(fr.a2, fr.a1 + fr.cf * fr.n1, fr.a0 + fr.cf * fr.n0, x);
        double g = INFINITY;
        for (int i = 0; i < 2; i++)
            g = fmin(g, fabs(cimag(mp_root_im_neg(x[i]))));
        return g;
    }
    if (pl->n_gam == 0)
        return INFINITY;
    const double lw = log(fmax(omega, 1e-300));
    double u = (lw - pl->gam_lw0) / pl->gam_dlw;
    if (u < 0.0)
        u = 0.0;
    if (u > (double)(pl->n_gam - 1))
        u = (double)(pl->n_gam - 1);
    const long i = (long)floor(u);
    double g = INFINITY;
    for (long j = i - 1; j <= i + 2; j++)
        if (j >= 0 && j < (long)pl->n_gam)
            g = fmin(g, pl->gam[j]);
    return g;
}

static ft_status mp_push_edge(ft_moving_periodic_plan *pl, size_t *n, double x)
{
    if (*n >= pl->edge_cap) {
        const size_t cap = pl->edge_cap ? 2 * pl->edge_cap : 4096;
        double *e = realloc(pl->edges, cap * sizeof *e);
        if (!e)
            return mp_fail(pl, FT_ERR_NOMEM, "out of memory");
        pl->edges = e;
        pl->edge_cap = cap;
    }
    pl->edges[(*n)++] = x;
    return FT_OK;
}

/* Panel edges on [a, b]: width c gamma near the centre (|k| <= kfine), pi/P growing linearly
 * beyond; break points at kstar (if finite). */
static ft_status mp_make_edges(ft_moving_periodic_plan *pl, const mp_point *pt, double kfine,
                               double a, double b, double kstar, size_t *n_out)
{
    const double hbz = MP_PI / pl->P;
    double hmin = 1e-3 * hbz;
    for (int attempt = 0; attempt < 30; attempt++) {
        size_t n = 0;
        ft_status st = mp_push_edge(pl, &n, a);
        if (st != FT_OK)
            return st;
        double x = a;
        int too_many = 0;
        while (x < b) {
            double h;
            for (int pass = 0; pass < 2; pass++) {
                const double xx = pass == 0 ? x : fmin(x + h, b);
                double hh;
                if (fabs(xx) <= kfine) {
                    hh = MP_PANEL_FACTOR * mp_gamma(pl, pt->Om + xx * pt->V);
                    hh = fmin(fmax(hh, hmin), hbz);
                } else {
                    hh = hbz + 0.3 * (fabs(xx) - kfine);
                }
                h = pass == 0 ? hh : fmin(h, hh);
            }
            double nx = x + h;
            if (nx > b - 0.25 * h)
                nx = b;
            st = mp_push_edge(pl, &n, nx);
            if (st != FT_OK)
                return st;
            x = nx;
            if (n > MP_MAX_PANELS) {
                too_many = 1;
                break;
            }
        }
        if (too_many) {
            hmin *= 2.0;
            continue;
        }
        if (isfinite(kstar) && kstar > a && kstar < b) {
            st = mp_push_edge(pl, &n, kstar);
            if (st != FT_OK)
                return st;
            qsort(pl->edges, n, sizeof *pl->edges, ft__cmp_double);
        }
        /* drop near-duplicates */
        size_t u = 1;
        for (size_t i = 1; i < n; i++)
            if (pl->edges[i] - pl->edges[u - 1] > 1e-12 * fmax(1.0, fabs(pl->edges[i])))
                pl->edges[u++] = pl->edges[i];
            else if (i == n - 1)
                pl->edges[u - 1] = pl->edges[i];
        *n_out = u;
        return FT_OK;
    }
    return mp_fail(pl, FT_ERR_NUMERIC, "too many quadrature panels");
}

/* ---------------------------------------------------------------------------------------------
 * One point
 * ------------------------------------------------------------------------------------------- */

static ft_status mp_tails(ft_moving_periodic_plan *pl, const mp_point *pt, double K, double kstar,
                          double rtol, double atol, double complex tail[2], mp_qout *qo)
{
    qo->err = 0.0;
    qo->converged = 1;
    for (int side = 0; side < 2; side++) {
        mp_tailctx c = {*pt, K, side == 0 ? 1.0 : -1.0};
        double e[6] = {0.0, 0.125, 0.25, 0.5, 1.0, 0.0};
        size_t ne = 5;
        if (isfinite(kstar) && c.sign * kstar > K) {
            e[5] = K / fabs(kstar);
            ne = 6;
            qsort(e, ne, sizeof *e, ft__cmp_double);
        }
        double complex r = 0.0;
        mp_qout q;
        ft_status st = mp_integrate(pl, 0, mp_fn_tail, &c, 1, 0, e, ne, 0.0, rtol, atol, &r, &q);
        if (st != FT_OK)
            return st;
        tail[side] = r;
        qo->err += q.err;
        if (!q.converged)
            qo->converged = 0;
    }
    return FT_OK;
}

/* The free-rail wavenumber scale at omega. */
static double mp_bmax(ft_moving_periodic_plan *pl, double omega)
{
    mp_freq fr;
    mp_coeffs(pl, omega, &fr);
    double complex x[2];
    mp_quad_roots(fr.a2, fr.a1 + fr.cf * fr.n1, fr.a0 + fr.cf * fr.n0, x);
    return fmax(cabs(csqrt(x[0])), cabs(csqrt(x[1])));
}

/* The central wavenumber range that needs fine panels. */
static double mp_kfine(ft_moving_periodic_plan *pl, double V, double Om)
{
    const double base = MP_TWO_PI * (double)(pl->N + 2) / pl->P;
    const double b = mp_bmax(pl, fabs(Om) + base * V);
    return base + 2.0 * b;
}

/* G(delta) with every harmonic (E included). */
static double complex mp_glfull(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                                const mp_kdat *kd, double delta)
{
    double complex g = mp_gl(pl, fr, kd, delta);
    const double s = pl->P / MP_TWO_PI;
    for (size_t j = 0; j < kd->nE; j++) {
        const long m = pl->Em[j];
        const double km = kd->k + (double)m / s;
        g += pl->wH[mp_slot(kd, m)] * cexp(-I * (km * delta)) / pl->P;
    }
    return g;
}

/* Phi~ of every (exact position, fastener) pair at wavenumber q and frequency omega: the
 * displacement at the position per unit incident displacement at the fastener it sits on,
 * times e^{i q (x - X_h)} (periodic in q with period 2 pi / P). */
static ft_status mp_phi(ft_moving_periodic_plan *pl, double omega, double q, double complex *phi)
{
    mp_freq fr;
    if (mp_freq_setup(pl, omega, &fr) != 0)
        return mp_fail(pl, FT_ERR_NUMERIC, "a support body is singular (sleeper anti-resonance)");
    mp_kdat kd;
    ft_status st = mp_kdat_setup(pl, &fr, q, &kd);
    if (st != FT_OK)
        return st;
    const size_t nf = pl->nf;
    const double *X = pl->X;
    double complex *Q = pl->Q;
    double complex *Tm = pl->phi_g + nf, *y = pl->phi_y, *gv = pl->phi_g;
    /* Q_full (row-major), T */
    for (size_t f = 0; f < nf; f++)
        for (size_t g = 0; g < nf; g++)
            pl->G[f * nf + g] = mp_glfull(pl, &fr, &kd, X[f] - X[g]);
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
    /* transpose Q in place for Q^T y = g */
    for (size_t f = 0; f < nf; f++)
        for (size_t g = f + 1; g < nf; g++) {
            const double complex t = Q[f * nf + g];
            Q[f * nf + g] = Q[g * nf + f];
            Q[g * nf + f] = t;
        }
    size_t last = (size_t)-1;
    for (size_t pi = 0; pi < pl->n_pair; pi++) {
        const size_t ix = pl->pair[pi].ix, h = pl->pair[pi].h;
        const double x = pl->x_exact[ix];
        if (ix != last) {
            for (size_t g = 0; g < nf; g++)
                gv[g] = y[g] = mp_glfull(pl, &fr, &kd, x - X[g]);
            /* the solve destroys its matrix: factor a copy for each position */
            double complex *Qc = pl->phi_q;
            memcpy(Qc, Q, nf * nf * sizeof *Qc);
            if (mp_solve(Qc, nf, y, 1) != 0)
                return mp_fail(pl, FT_ERR_NUMERIC, "singular support system");
            last = ix;
        }
        double complex acc = 0.0;
        for (size_t g = 0; g < nf; g++)
            acc += y[g] * Tm[g * nf + h];
        phi[pi] = acc * cexp(I * (q * (x - X[h])));
    }
    return FT_OK;
}

typedef struct mp_phictx {
    double omega;
} mp_phictx;

static ft_status mp_fn_phi(ft_moving_periodic_plan *pl, const void *ctx, double q,
                           double complex *out)
{
    pl->n_eval++;
    return mp_phi(pl, ((const mp_phictx *)ctx)->omega, q, out);
}

/* phi_0(omega): the Brillouin-zone mean of Phi~ at fixed omega, every pair (inner
 * workspace). */
static ft_status mp_phi0(ft_moving_periodic_plan *pl, double omega, double atol,
                         double complex *phi0, double *qerr)
{
    const double p = MP_TWO_PI / pl->P;
    double h = MP_PANEL_FACTOR * mp_gamma(pl, omega);
    h = fmin(fmax(h, p / 256.0), p / 4.0);
    const size_t n = (size_t)ceil(p / h);
    double e[260];
    const size_t ne = n + 1 < 257 ? n + 1 : 257;
    for (size_t i = 0; i < ne; i++)
        e[i] = -0.5 * p + p * (double)i / (double)(ne - 1);
    for (size_t i = 0; i < pl->n_pair; i++)
        phi0[i] = 0.0;
    const mp_phictx c = {omega};
    mp_qout q;
    ft_status st = mp_integrate(pl, 1, mp_fn_phi, &c, pl->n_pair, 0, e, ne, 0.0, 0.0, atol * p,
                                phi0, &q);
    if (st != FT_OK)
        return st;
    for (size_t i = 0; i < pl->n_pair; i++)
        phi0[i] /= p;
    *qerr = q.err / p;
    return FT_OK;
}

typedef struct mp_xtctx {
    mp_point pt;
    double sign;
    double K;
    double atol_phi;
    const double complex *phi_const; /* V = 0: phi_0 once for all */
} mp_xtctx;

/* k = sign K / t: out[i] = (1 - chi) H (1 - sum_pairs(i) phi_0) K / t^2 */
static ft_status mp_fn_xtail(ft_moving_periodic_plan *pl, const void *ctx, double t,
                             double complex *out)
{
    const mp_xtctx *c = ctx;
    const double k = c->sign * c->K / t;
    const double w = 1.0 - mp_chi((fabs(k) - c->pt.K_taper) / c->pt.w_taper);
    const double complex h = mp_htail(pl, &c->pt, k) * (c->K / (t * t)) * w;
    pl->n_eval++;
    const double complex *phi = c->phi_const;
    double complex *tmp = pl->xtail + pl->n_exact; /* n_pair values */
    if (!phi && pl->n_pair > 0 && w > 0.0) {
        double qe;
        ft_status st = mp_phi0(pl, c->pt.Om + k * c->pt.V, c->atol_phi, tmp, &qe);
        if (st != FT_OK)
            return st;
        phi = tmp;
    }
    for (size_t i = 0; i < pl->n_exact; i++)
        out[i] = h;
    if (phi && w > 0.0)
        for (size_t pi = 0; pi < pl->n_pair; pi++)
            out[pl->pair[pi].ix] -= h * phi[pi];
    return FT_OK;
}

/* Tails of the exact load-point components beyond |k| = K (taper from K to K + wt). */
static ft_status mp_exact_tails(ft_moving_periodic_plan *pl, const mp_point *pt, double kstar,
                                double atol, double complex *xt, double *qerr, int *conv)
{
    const double K = pt->K_taper, wt = pt->w_taper;
    const size_t ne = pl->n_exact;
    double complex *phic = NULL;
    double complex *buf = pl->xtail + pl->n_exact + pl->n_pair; /* n_pair */
    *qerr = 0.0;
    /* |tail| ~ |Int H| over the tail: the phi_0 accuracy needed */
    double complex tH[2];
    mp_qout qh;
    ft_status st = mp_tails(pl, pt, K, kstar, 1e-6, 0.0, tH, &qh);
    if (st != FT_OK)
        return st;
    const double scale = fmax(cabs(tH[0]) + cabs(tH[1]), 1e-300);
    const double atol_phi = fmin(fmax(0.2 * atol / scale, 1e-13), 1e-3);
    if (pt->V == 0.0 && pl->n_pair > 0) {
        double qe;
        st = mp_phi0(pl, pt->Om, atol_phi, buf, &qe);
        if (st != FT_OK)
            return st;
        phic = buf;
    }
    for (size_t i = 0; i < ne; i++)
        xt[i] = 0.0;
    for (int side = 0; side < 2; side++) {
        const double sg = side == 0 ? 1.0 : -1.0;
        mp_xtctx c = {*pt, sg, K, atol_phi, phic};
        double e[8];
        size_t n = 0;
        e[n++] = 0.0;
        const double tr = K / (K + wt);
        e[n++] = 0.5 * tr;
        e[n++] = tr;
        for (int j = 1; j < 4; j++)
            e[n++] = tr + (1.0 - tr) * 0.25 * (double)j;
        e[n++] = 1.0;
        if (isfinite(kstar) && sg * kstar > K) {
            e[n++] = K / fabs(kstar);
            qsort(e, n, sizeof *e, ft__cmp_double);
        }
        mp_qout q;
        st = mp_integrate(pl, 0, mp_fn_xtail, &c, ne, 0, e, n, 0.0, 0.0, 0.5 * atol, xt, &q);
        if (st != FT_OK)
            return st;
        *qerr += q.err;
        if (!q.converged)
            *conv = 0;
    }
    return FT_OK;
}

/* sum_n W_n into W[nc] (times F / 2 pi), point statistics. */
/* The central integral over the two bands K <= |k| <= K2, added to W; their error estimates
 * add to *err and a band that did not converge clears *conv. */
static ft_status mp_integrate_bands(ft_moving_periodic_plan *pl, const mp_point *pt, double kfine,
                                    double K, double K2, double kstar, double complex tails,
                                    double rtol, double complex *W, double *err, int *conv)
{
    for (int side = 0; side < 2; side++) {
        const double lo = side == 0 ? K : -K2, hi = side == 0 ? K2 : -K;
        size_t ned;
        ft_status st = mp_make_edges(pl, pt, kfine, lo, hi, kstar, &ned);
        if (st != FT_OK)
            return st;
        mp_qout q;
        st = mp_integrate(pl, 0, mp_fn_central, pt, pl->nc, pl->N, pl->edges, ned, tails, rtol,
                          0.0, W, &q);
        if (st != FT_OK)
            return st;
        *err += q.err;
        if (!q.converged)
            *conv = 0;
    }
    return FT_OK;
}

static ft_status mp_eval(ft_moving_periodic_plan *pl, double V, double f_hz, double complex *W,
                         ft_moving_periodic_point *info)
{
    const size_t N = pl->N, nc = pl->nc, ne = pl->n_exact;
    const double P = pl->P;
    mp_point pt = {V, MP_TWO_PI * f_hz, 0.0, 0.0};
    const size_t eval0 = pl->n_eval;
    pl->errmsg[0] = '\0';
    const double kfine = mp_kfine(pl, V, pt.Om);
    double K = fmax(2.0 * kfine, kfine + 8.0 * MP_PI / P);
    const double kstar = V > 0.0 ? -pt.Om / V : NAN;
    for (size_t i = 0; i < nc; i++)
        W[i] = 0.0;
    double complex tail[2];
    mp_qout qt, qc;
    const double rtol = pl->rtol;
    ft_status st = mp_tails(pl, &pt, K, kstar, 0.02 * rtol, 0.0, tail, &qt);
    if (st != FT_OK)
        return st;
    size_t ned;
    st = mp_make_edges(pl, &pt, kfine, -K, K, kstar, &ned);
    if (st != FT_OK)
        return st;
    st = mp_integrate(pl, 0, mp_fn_central, &pt, nc, N, pl->edges, ned, tail[0] + tail[1],
                      0.3 * rtol, 0.0, W, &qc);
    if (st != FT_OK)
        return st;
    double err = qc.err;
    int conv = qc.converged && qt.converged;
    /* Beyond K the supports change the load's own harmonic by the relative amount
     * rho(K) = |c_0 - H| / |H|, which decreases with |k|: double K until the neglected part
     * is below a tenth of the tolerance. */
    for (int round = 0; round < MP_TAIL_ROUNDS && !pl->continuous; round++) {
        const double w0 = cabs(W[N] + tail[0] + tail[1]);
        double est = 0.0;
        for (int side = 0; side < 2; side++) {
            const double k = side == 0 ? K : -K;
            st = mp_integrand(pl, &pt, k, pl->outk);
            if (st != FT_OK)
                return st;
            const double complex h = mp_htail(pl, &pt, k);
            est += cabs(pl->outk[N] - h) / cabs(h) * cabs(tail[side]);
        }
        if (est <= 0.1 * rtol * w0)
            break;
        if (round == MP_TAIL_ROUNDS - 1) {
            conv = 0;
            err += est;
            break;
        }
        const double K2 = 2.0 * K;
        st = mp_integrate_bands(pl, &pt, kfine, K, K2, kstar, tail[0] + tail[1], 0.02 * rtol, W,
                                &err, &conv);
        if (st != FT_OK)
            return st;
        K = K2;
        st = mp_tails(pl, &pt, K, kstar, 0.02 * rtol, 0.0, tail, &qt);
        if (st != FT_OK)
            return st;
        if (!qt.converged)
            conv = 0;
    }
    double complex *xt = pl->xtail;
    if (ne > 0 && !pl->continuous) {
        /* exact components: taper over [K, K + wt], then the smooth tail formula */
        const double p = MP_TWO_PI / P;
        const double wt = fmin(fmax(20.0 * p, 100.0 / pl->dmin), 2e4);
        pt.K_taper = K;
        pt.w_taper = wt;
        const double K2 = K + wt;
        const double w0 = cabs(W[N] + tail[0] + tail[1]);
        st = mp_integrate_bands(pl, &pt, kfine, K, K2, kstar, tail[0] + tail[1], 0.02 * rtol, W,
                                &err, &conv);
        if (st != FT_OK)
            return st;
        st = mp_tails(pl, &pt, K2, kstar, 0.02 * rtol, 0.0, tail, &qt);
        if (st != FT_OK)
            return st;
        if (!qt.converged)
            conv = 0;
        double qe;
        st = mp_exact_tails(pl, &pt, kstar, 0.05 * rtol * w0, xt, &qe, &conv);
        if (st != FT_OK)
            return st;
        err += qe;
    }
    err += qt.err;
    W[N] += tail[0] + tail[1];
    for (size_t i = 0; i < ne; i++)
        W[2 * N + 1 + i] += pl->continuous ? tail[0] + tail[1] : xt[i];
    const double scale = pl->F / MP_TWO_PI;
    for (size_t i = 0; i < nc; i++)
        W[i] *= scale;
    err *= fabs(scale);
    if (err > rtol * cabs(W[N]) * 1.0000001)
        conv = 0;
    if (info) {
        memset(info, 0, sizeof *info);
        info->speed_m_s = V;
        info->f_hz = f_hz;
        info->passing_hz = V / P;
        info->mean_m = W[N];
        info->abs_mean_m = cabs(W[N]);
        info->phase_deg = carg(W[N] / pl->F) * 180.0 / MP_PI;
        info->quad_error_m = err;
        info->truncation =
            N > 0 ? fmax(cabs(W[0]), cabs(W[2 * N])) / cabs(W[N]) : 0.0;
        info->n_eval = pl->n_eval - eval0;
        info->converged = conv;
    }
    return FT_OK;
}

/* a(t_j) from the harmonics; statistics into info. */
static void mp_history(const ft_moving_periodic_plan *pl, const double complex *W,
                       double complex *hist, ft_moving_periodic_point *info)
{
    const size_t N = pl->N, np = pl->npts;
    double amax = -1.0, amin = INFINITY, asum = 0.0;
    size_t jmax = 0, jmin = 0;
    for (size_t j = 0; j < np; j++) {
        const double ph = MP_TWO_PI * (double)j / (double)np;
        double complex a = W[N];
        for (size_t n = 1; n <= N; n++) {
            const double complex e = cexp(I * (ph * (double)n));
            a += W[N + n] * e + W[N - n] * conj(e);
        }
        if (hist)
            hist[j] = a;
        const double v = cabs(a);
        asum += v;
        if (v > amax) {
            amax = v;
            jmax = j;
        }
        if (v < amin) {
            amin = v;
            jmin = j;
        }
    }
    if (info) {
        info->abs_max_m = amax;
        info->abs_min_m = amin;
        info->mean_abs_m = asum / (double)np;
        info->x_max_m = pl->x_start + pl->P * (double)jmax / (double)np;
        info->x_min_m = pl->x_start + pl->P * (double)jmin / (double)np;
        info->modulation = info->abs_mean_m > 0.0 ? (amax - amin) / info->abs_mean_m : 0.0;
    }
}

static ft_status mp_check_point(const ft_moving_periodic_plan *pl, double V, double f)
{
    if (!(V >= 0.0) || !isfinite(V) || !(f >= 0.0) || !isfinite(f))
        return FT_ERR_INVALID;
    if (V >= pl->v_limit)
        return FT_ERR_UNSUPPORTED;
    return FT_OK;
}

ft_status ft_moving_periodic_eval(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz,
                                  double complex *harmonics, double complex *history,
                                  double complex *exact, ft_moving_periodic_point *point)
{
    if (!plan)
        return FT_ERR_INVALID;
    ft_status st = mp_check_point(plan, speed_m_s, f_hz);
    if (st != FT_OK)
        return mp_fail(plan, st, st == FT_ERR_INVALID
                                     ? "speed and frequency must be finite and >= 0"
                                     : "speed above 0.9 of the rail's lowest wave speed");
    double complex *W = malloc(plan->nc * sizeof *W);
    if (!W)
        return mp_fail(plan, FT_ERR_NOMEM, "out of memory");
    ft_moving_periodic_point info;
    st = mp_eval(plan, speed_m_s, f_hz, W, &info);
    if (st == FT_OK) {
        mp_history(plan, W, history, &info);
        if (harmonics)
            memcpy(harmonics, W, (2 * plan->N + 1) * sizeof *W);
        if (exact)
            memcpy(exact, W + 2 * plan->N + 1, plan->n_exact * sizeof *W);
        if (point)
            *point = info;
    }
    free(W);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Test hooks
 * ------------------------------------------------------------------------------------------- */

ft_status ft__mp_integrand(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz,
                           double k, double complex *out)
{
    const mp_point pt = {speed_m_s, MP_TWO_PI * f_hz, 0.0, 0.0};
    return mp_integrand(plan, &pt, k, out);
}

ft_status ft__mp_tail(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz, double K,
                      double complex *tail)
{
    const mp_point pt = {speed_m_s, MP_TWO_PI * f_hz, 0.0, 0.0};
    double complex t[2];
    mp_qout q;
    const double kstar = speed_m_s > 0.0 ? -pt.Om / speed_m_s : NAN;
    ft_status st = mp_tails(plan, &pt, K, kstar, 1e-13, 0.0, t, &q);
    *tail = (t[0] + t[1]) * plan->F / MP_TWO_PI;
    return st;
}

ft_status ft__mp_lattice(ft_moving_periodic_plan *plan, double k, double omega, double delta,
                         int method, long n_direct, double complex *gl)
{
    ft_moving_periodic_plan *pl = plan;
    mp_freq fr;
    if (pl->continuous)
        return FT_ERR_INVALID;
    if (mp_freq_setup(pl, omega, &fr) != 0)
        return FT_ERR_NUMERIC;
    mp_kdat kd;
    ft_status st = mp_kdat_setup(pl, &fr, k, &kd); /* E of the automatic choice */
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
                mp_reference(pl, &fr); /* as mp_roots sets them up */
            st = mp_kdat_setup(pl, &fr, k, &kd);
            if (st != FT_OK)
                return st;
        }
    }
    *gl = mp_gl(pl, &fr, &kd, delta);
    return FT_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Request, plan
 * ------------------------------------------------------------------------------------------- */

#define MP_ERR(...)                                                                            \
    do {                                                                                       \
        if (err && errlen)                                                                     \
            snprintf(err, errlen, __VA_ARGS__);                                                \
    } while (0)

static double mp_speed_limit(const ft_rail *r)
{
    double v = INFINITY;
    if (r->beam == FT_BEAM_TIMOSHENKO)
        v = fmin(v, sqrt(r->kappa * r->G * r->A / r->mass));
    if (r->beam != FT_BEAM_EULER_BERNOULLI)
        v = fmin(v, sqrt(r->E * r->A / r->mass));
    return 0.9 * v;
}

ft_status ft_moving_periodic_check_request(const ft_cell *cell,
                                           const ft_moving_periodic_request *rq, char *err,
                                           size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!cell || !rq) {
        MP_ERR("moving periodic: cell and request are required");
        return FT_ERR_INVALID;
    }
    ft_status st = ft_cell_validate(cell, err, errlen);
    if (st != FT_OK)
        return st;
    if (!(cell->rail.loss_factor > 0.0)) {
        MP_ERR("moving periodic: the rail loss factor must be > 0 (a moving load on a periodic "
               "track radiates at every speed; waves with nodes at the supports are damped by "
               "the rail only)");
        return FT_ERR_INVALID;
    }
    if (rq->n_speeds == 0 || !rq->speeds_m_s) {
        MP_ERR("moving periodic: at least one speed is needed");
        return FT_ERR_INVALID;
    }
    const double vlim = mp_speed_limit(&cell->rail);
    for (size_t i = 0; i < rq->n_speeds; i++) {
        const double v = rq->speeds_m_s[i];
        if (!(v >= 0.0) || !isfinite(v)) {
            MP_ERR("moving periodic: speed %zu is %g m/s; speeds must be finite and >= 0", i, v);
            return FT_ERR_INVALID;
        }
        if (v >= vlim) {
            MP_ERR("moving periodic: speed %g m/s is not below 0.9 of the rail's lowest wave "
                   "speed (%g m/s)",
                   v, vlim / 0.9);
            return FT_ERR_UNSUPPORTED;
        }
    }
    if (rq->f_hz && rq->n_freq == 0) {
        MP_ERR("moving periodic: f_hz given with n_freq = 0");
        return FT_ERR_INVALID;
    }
    if (rq->f_hz) {
        for (size_t i = 0; i < rq->n_freq; i++)
            if (!(rq->f_hz[i] >= 0.0) || !isfinite(rq->f_hz[i])) {
                MP_ERR("moving periodic: frequency %zu is %g Hz; frequencies must be >= 0", i,
                       rq->f_hz[i]);
                return FT_ERR_INVALID;
            }
    } else if (rq->n_freq > 1) {
        MP_ERR("moving periodic: n_freq = %zu without f_hz", rq->n_freq);
        return FT_ERR_INVALID;
    }
    if (!isfinite(rq->force_n)) {
        MP_ERR("moving periodic: the force must be finite");
        return FT_ERR_INVALID;
    }
    if (rq->n_harmonics > MP_NMAX) {
        MP_ERR("moving periodic: n_harmonics = %zu exceeds %d", rq->n_harmonics, MP_NMAX);
        return FT_ERR_INVALID;
    }
    if (rq->points_per_passage > 65536) {
        MP_ERR("moving periodic: points_per_passage = %zu exceeds 65536",
               rq->points_per_passage);
        return FT_ERR_INVALID;
    }
    if (!isfinite(rq->x_start_m)) {
        MP_ERR("moving periodic: x_start must be finite");
        return FT_ERR_INVALID;
    }
    if (rq->loss_model != FT_MOVING_LOSS_AS_WRITTEN && rq->loss_model != FT_MOVING_LOSS_CAUSAL) {
        MP_ERR("moving periodic: unknown loss model %d", (int)rq->loss_model);
        return FT_ERR_INVALID;
    }
    if (rq->rel_tol != 0.0 && !(rq->rel_tol >= 1e-13 && rq->rel_tol <= 1e-2)) {
        MP_ERR("moving periodic: rel_tol = %g outside [1e-13, 1e-2]", rq->rel_tol);
        return FT_ERR_INVALID;
    }
    if (rq->n_exact > 0 && !rq->x_exact_m) {
        MP_ERR("moving periodic: n_exact > 0 without x_exact_m");
        return FT_ERR_INVALID;
    }
    for (size_t i = 0; i < rq->n_exact; i++)
        if (!isfinite(rq->x_exact_m[i])) {
            MP_ERR("moving periodic: x_exact %zu is not finite", i);
            return FT_ERR_INVALID;
        }
    if (rq->n_exact > 1024) {
        MP_ERR("moving periodic: n_exact = %zu exceeds 1024", rq->n_exact);
        return FT_ERR_INVALID;
    }
    return FT_OK;
}

/* Real Gauss-Jordan inverse of the reference Vandermonde matrix V[p][j] = yhat_j^p. */
static void mp_vandermonde(ft_moving_periodic_plan *pl)
{
    double A[MP_J][2 * MP_J];
    for (int j = 0; j < MP_J; j++)
        pl->rho[j] = (double)(j + 2) / pl->P;
    for (int p = 0; p < MP_J; p++)
        for (int j = 0; j < MP_J; j++) {
            const double y = -(double)((j + 2) * (j + 2));
            A[p][j] = pow(y, p);
            A[p][MP_J + j] = p == j ? 1.0 : 0.0;
        }
    for (int c = 0; c < MP_J; c++) {
        int piv = c;
        for (int i = c + 1; i < MP_J; i++)
            if (fabs(A[i][c]) > fabs(A[piv][c]))
                piv = i;
        for (int j = 0; j < 2 * MP_J; j++) {
            const double t = A[c][j];
            A[c][j] = A[piv][j];
            A[piv][j] = t;
        }
        const double d = A[c][c];
        for (int j = 0; j < 2 * MP_J; j++)
            A[c][j] /= d;
        for (int i = 0; i < MP_J; i++) {
            if (i == c)
                continue;
            const double f = A[i][c];
            for (int j = 0; j < 2 * MP_J; j++)
                A[i][j] -= f * A[c][j];
        }
    }
    /* alpha = V^{-1} h: vinv[j][p] */
    for (int j = 0; j < MP_J; j++)
        for (int p = 0; p < MP_J; p++)
            pl->vinv[j][p] = A[j][MP_J + p];
}

/* Bodies and fasteners of the cell. */
static ft_status mp_setup_bodies(ft_moving_periodic_plan *pl, const ft_cell *cell)
{
    const double P = cell->period;
    const double tol = 1e-12 * P;
    size_t nf = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        nf += (size_t)cell->bodies[i].n_fasteners;
    pl->body = calloc(cell->n_bodies ? cell->n_bodies : 1, sizeof *pl->body);
    pl->X0 = calloc(nf ? nf : 1, sizeof *pl->X0);
    pl->X = calloc(nf ? nf : 1, sizeof *pl->X);
    pl->fbody = calloc(nf ? nf : 1, sizeof *pl->fbody);
    pl->flocal = calloc(nf ? nf : 1, sizeof *pl->flocal);
    pl->Kb = calloc(4 * (cell->n_bodies ? cell->n_bodies : 1), sizeof *pl->Kb);
    if (!pl->body || !pl->X0 || !pl->X || !pl->fbody || !pl->flocal || !pl->Kb)
        return FT_ERR_NOMEM;
    size_t f = 0;
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support_body *sb = &cell->bodies[i];
        mp_body *b = &pl->body[pl->nb];
        b->s = sb->support;
        b->rigid = sb->support.kind == FT_SUPPORT_RIGID;
        b->nf = 0;
        for (int j = 0; j < sb->n_fasteners; j++) {
            double arm = sb->x[j] - sb->x_centre;
            arm = ft__wrap(arm + P / 2.0, P) - P / 2.0;
            const double x = sb->x_centre + arm;
            if (b->rigid) {
                /* coincident rigid pins constrain the same point once */
                int dup = 0;
                for (size_t g = 0; g < f; g++) {
                    const double d = ft__wrap(pl->X0[g] - x + P / 2.0, P) - P / 2.0;
                    if (pl->body[pl->fbody[g]].rigid && fabs(d) <= tol)
                        dup = 1;
                }
                if (dup)
                    continue;
            }
            b->arm[b->nf] = arm;
            b->f[b->nf] = f;
            pl->X0[f] = x;
            pl->fbody[f] = pl->nb;
            pl->flocal[f] = b->nf;
            b->nf++;
            f++;
        }
        b->pitch = (b->nf == 2 && fabs(b->arm[1] - b->arm[0]) > tol && !b->rigid
                    && b->s.has_ballast);
        if (b->nf > 0)
            pl->nb++;
    }
    pl->nf = f;
    return FT_OK;
}

/* Least Bloch attenuation over a log grid of frequencies (for the panel widths). */
static void mp_gamma_table(ft_moving_periodic_plan *pl, double w_hi)
{
    pl->n_gam = 0;
    if (pl->continuous)
        return;
    const double w_lo = MP_TWO_PI * 0.5;
    w_hi = fmax(w_hi, 4.0 * w_lo);
    ft_floquet_options fo;
    memset(&fo, 0, sizeof fo);
    fo.f_max_hz = 1.05 * w_hi / MP_TWO_PI;
    ft_floquet *fq = NULL;
    if (ft_floquet_create(&fq, &pl->cell, &fo) != FT_OK) {
        ft_floquet_destroy(fq);
        return;
    }
    const size_t nw = ft_floquet_wave_count(fq);
    ft_bloch_wave waves[8];
    pl->gam = malloc(MP_N_GAMMA * sizeof *pl->gam);
    if (!pl->gam || nw > 8) {
        ft_floquet_destroy(fq);
        return;
    }
    pl->gam_lw0 = log(w_lo);
    pl->gam_dlw = (log(w_hi) - log(w_lo)) / (double)(MP_N_GAMMA - 1);
    size_t good = 0;
    for (size_t i = 0; i < MP_N_GAMMA; i++) {
        const double w = exp(pl->gam_lw0 + pl->gam_dlw * (double)i);
        double g = NAN;
        if (ft_floquet_solve(fq, w, 0, waves) == FT_OK) {
            g = INFINITY;
            for (size_t j = 0; j < nw; j++)
                g = fmin(g, -creal(waves[j].mu) / pl->P);
            good++;
        }
        pl->gam[i] = g;
    }
    ft_floquet_destroy(fq);
    if (good == 0) {
        free(pl->gam);
        pl->gam = NULL;
        return;
    }
    /* fill failed frequencies from their neighbours */
    for (size_t i = 0; i < MP_N_GAMMA; i++)
        if (isnan(pl->gam[i])) {
            double g = INFINITY;
            for (size_t j = 1; j < MP_N_GAMMA && isinf(g); j++) {
                if (i >= j && !isnan(pl->gam[i - j]))
                    g = pl->gam[i - j];
                if (i + j < MP_N_GAMMA && !isnan(pl->gam[i + j]))
                    g = fmin(g, pl->gam[i + j]);
            }
            pl->gam[i] = g;
        }
    pl->n_gam = MP_N_GAMMA;
}

ft_status ft_moving_periodic_plan_create(ft_moving_periodic_plan **plan, const ft_cell *cell,
                                         const ft_moving_periodic_request *rq)
{
    if (!plan)
        return FT_ERR_INVALID;
    *plan = NULL;
    ft_status st = ft_moving_periodic_check_request(cell, rq, NULL, 0);
    if (st != FT_OK)
        return st;
    ft_moving_periodic_plan *pl = calloc(1, sizeof *pl);
    if (!pl)
        return FT_ERR_NOMEM;
    st = ft_cell_copy(&pl->cell, cell);
    if (st != FT_OK) {
        free(pl);
        return st;
    }
    const ft_rail *r = &cell->rail;
    pl->beam = r->beam;
    pl->EI = r->E * r->second_moment;
    pl->kGA = r->kappa * r->G * r->A;
    pl->m = r->mass;
    pl->rhoI = r->beam == FT_BEAM_EULER_BERNOULLI ? 0.0 : r->mass / r->A * r->second_moment;
    pl->eta = r->loss_factor;
    pl->P = cell->period;
    pl->continuous = cell->continuous;
    pl->fnd = cell->foundation;
    pl->v_limit = mp_speed_limit(r);
    mp_vandermonde(pl);

    pl->n_speeds = rq->n_speeds;
    pl->n_freq = rq->f_hz ? rq->n_freq : 1;
    pl->N = rq->n_harmonics ? rq->n_harmonics : 16;
    pl->npts = rq->points_per_passage ? rq->points_per_passage
                                      : (4 * pl->N > 64 ? 4 * pl->N : 64);
    pl->F = rq->force_n != 0.0 ? rq->force_n : 1.0;
    pl->x_start = rq->x_start_m;
    pl->causal = rq->loss_model == FT_MOVING_LOSS_CAUSAL;
    pl->rtol = rq->rel_tol > 0.0 ? rq->rel_tol : 1e-8;
    pl->keep_history = rq->keep_history;
    pl->refine = rq->refine_peaks;
    pl->n_exact = rq->n_exact;
    pl->nc = 2 * pl->N + 1 + pl->n_exact;
    pl->speeds = malloc(pl->n_speeds * sizeof *pl->speeds);
    pl->freqs = malloc(pl->n_freq * sizeof *pl->freqs);
    pl->x_exact = malloc((pl->n_exact ? pl->n_exact : 1) * sizeof *pl->x_exact);
    if (!pl->speeds || !pl->freqs || !pl->x_exact)
        goto nomem;
    memcpy(pl->speeds, rq->speeds_m_s, pl->n_speeds * sizeof *pl->speeds);
    if (rq->f_hz)
        memcpy(pl->freqs, rq->f_hz, pl->n_freq * sizeof *pl->freqs);
    else
        pl->freqs[0] = 0.0;
    for (size_t i = 0; i < pl->n_exact; i++)
        pl->x_exact[i] = rq->x_exact_m[i] - pl->x_start;
    if (mp_setup_bodies(pl, cell) != FT_OK)
        goto nomem;
    for (size_t f = 0; f < pl->nf; f++)
        pl->X[f] = pl->X0[f] - pl->x_start;
    /* exact positions on fasteners (mod P), and the least distance from the others */
    pl->dmin = 0.5 * pl->P;
    if (pl->n_exact && pl->nf) {
        pl->pair = malloc(pl->n_exact * pl->nf * sizeof *pl->pair);
        if (!pl->pair)
            goto nomem;
        for (size_t i = 0; i < pl->n_exact; i++)
            for (size_t h = 0; h < pl->nf; h++) {
                const double d = pl->x_exact[i] - pl->X[h];
                const double dist = fabs(ft__wrap(d + 0.5 * pl->P, pl->P) - 0.5 * pl->P);
                if (dist <= 1e-9 * pl->P) {
                    pl->pair[pl->n_pair].ix = i;
                    pl->pair[pl->n_pair].h = h;
                    pl->n_pair++;
                } else {
                    pl->dmin = fmin(pl->dmin, dist);
                }
            }
    }
    {
        const size_t nf = pl->nf ? pl->nf : 1;
        pl->G = malloc(nf * nf * sizeof *pl->G);
        pl->Q = malloc(nf * nf * sizeof *pl->Q);
        pl->r = malloc(nf * sizeof *pl->r);
        const size_t ncm = pl->nc > pl->n_pair ? pl->nc : pl->n_pair;
        pl->nc_max = ncm;
        pl->outk = malloc(pl->nc * sizeof *pl->outk);
        int bad = 0;
        for (int l = 0; l < 2; l++) {
            mp_qws *ws = &pl->qw[l];
            ws->f = malloc(ncm * sizeof *ws->f);
            ws->K = malloc(ncm * sizeof *ws->K);
            ws->G = malloc(ncm * sizeof *ws->G);
            ws->t1 = malloc(ncm * sizeof *ws->t1);
            ws->t2 = malloc(ncm * sizeof *ws->t2);
            if (!ws->f || !ws->K || !ws->G || !ws->t1 || !ws->t2)
                bad = 1;
        }
        pl->xtail = malloc((pl->n_exact + 2 * pl->n_pair + 1) * sizeof *pl->xtail);
        pl->phi_y = malloc(nf * sizeof *pl->phi_y);
        pl->phi_g = malloc((nf + nf * nf) * sizeof *pl->phi_g);
        pl->phi_q = malloc(nf * nf * sizeof *pl->phi_q);
        if (bad || !pl->G || !pl->Q || !pl->r || !pl->outk || !pl->xtail || !pl->phi_y
            || !pl->phi_g || !pl->phi_q)
            goto nomem;
    }
    {
        double w_hi = 0.0;
        for (size_t i = 0; i < pl->n_speeds; i++)
            for (size_t j = 0; j < pl->n_freq; j++) {
                const double V = pl->speeds[i], Om = MP_TWO_PI * pl->freqs[j];
                w_hi = fmax(w_hi, 1.2 * (fabs(Om) + mp_kfine(pl, V, Om) * V));
            }
        mp_gamma_table(pl, w_hi);
    }
    *plan = pl;
    return FT_OK;
nomem:
    ft_moving_periodic_plan_destroy(pl);
    return FT_ERR_NOMEM;
}

const char *ft_moving_periodic_errmsg(const ft_moving_periodic_plan *plan)
{
    return plan ? plan->errmsg : "";
}

void ft_moving_periodic_plan_destroy(ft_moving_periodic_plan *pl)
{
    if (!pl)
        return;
    ft_cell_free(&pl->cell);
    free(pl->body);
    free(pl->X0);
    free(pl->X);
    free(pl->fbody);
    free(pl->flocal);
    free(pl->speeds);
    free(pl->freqs);
    free(pl->x_exact);
    free(pl->gam);
    free(pl->Kb);
    free(pl->wN);
    free(pl->wDp);
    free(pl->wH);
    free(pl->wHr);
    free(pl->Em);
    free(pl->G);
    free(pl->Q);
    free(pl->TA);
    free(pl->ME);
    free(pl->cE);
    free(pl->r);
    free(pl->Ab);
    free(pl->outk);
    for (int l = 0; l < 2; l++) {
        mp_qws *ws = &pl->qw[l];
        free(ws->a);
        free(ws->b);
        free(ws->err);
        free(ws->res);
        free(ws->heap);
        free(ws->f);
        free(ws->K);
        free(ws->G);
        free(ws->t1);
        free(ws->t2);
    }
    free(pl->pair);
    free(pl->xtail);
    free(pl->phi_y);
    free(pl->phi_g);
    free(pl->phi_q);
    free(pl->edges);
    free(pl);
}

/* ---------------------------------------------------------------------------------------------
 * Resonances
 * ------------------------------------------------------------------------------------------- */

ft_status ft_moving_periodic_pinned_pinned_speeds(const ft_cell *cell, double f_hz,
                                                  double v_min, double v_max, int max_order,
                                                  ft_moving_periodic_resonance *out, size_t max,
                                                  size_t *n)
{
    *n = 0;
    if (!cell || cell->continuous || cell->n_bodies == 0)
        return FT_OK;
    double spans[64];
    const size_t ns = ft_cell_span_lengths(cell, spans, 64);
    size_t cnt = 0;
    ft_status st = FT_OK;
    for (size_t i = 0; i < ns; i++) {
        const double fpp = ft_pinned_pinned_hz(&cell->rail, spans[i], 1);
        if (!(fabs(fpp - f_hz) > 0.0))
            continue;
        for (int ord = 1; ord <= max_order; ord++) {
            const double v = cell->period * fabs(fpp - f_hz) / (double)ord;
            if (v < v_min || v > v_max)
                continue;
            if (cnt < max && out) {
                ft_moving_periodic_resonance *e = &out[cnt];
                memset(e, 0, sizeof *e);
                e->kind = FT_MP_RES_PINNED_PINNED;
                e->speed_m_s = v;
                e->f_hz = f_hz;
                e->order = fpp > f_hz ? ord : -ord;
                e->track_f_hz = fpp;
                e->span_m = spans[i];
            } else {
                st = FT_ERR_NUMERIC;
            }
            cnt++;
        }
    }
    *n = cnt;
    if (out) {
        /* ascending speed (insertion sort on what was written) */
        const size_t w = cnt < max ? cnt : max;
        for (size_t i = 1; i < w; i++) {
            ft_moving_periodic_resonance t = out[i];
            size_t j = i;
            while (j > 0 && out[j - 1].speed_m_s > t.speed_m_s) {
                out[j] = out[j - 1];
                j--;
            }
            out[j] = t;
        }
    }
    return st;
}

static int mp_cmp_res(const void *pa, const void *pb)
{
    const ft_moving_periodic_resonance *a = pa, *b = pb;
    if (a->f_hz != b->f_hz)
        return (a->f_hz > b->f_hz) - (a->f_hz < b->f_hz);
    return (a->speed_m_s > b->speed_m_s) - (a->speed_m_s < b->speed_m_s);
}

static ft_status mp_add_res(ft_moving_periodic_result *res, size_t *cap,
                            const ft_moving_periodic_resonance *e)
{
    if (res->n_resonances == *cap) {
        const size_t nc = *cap ? 2 * *cap : 32;
        ft_moving_periodic_resonance *p = realloc(res->resonances, nc * sizeof *p);
        if (!p)
            return FT_ERR_NOMEM;
        res->resonances = p;
        *cap = nc;
    }
    res->resonances[res->n_resonances++] = *e;
    return FT_OK;
}

/* abs_max at one speed (for the golden-section refinement). */
static ft_status mp_absmax(ft_moving_periodic_plan *pl, double V, double f, double complex *W,
                           double *y)
{
    ft_moving_periodic_point info;
    ft_status st = mp_eval(pl, V, f, W, &info);
    if (st != FT_OK)
        return st;
    mp_history(pl, W, NULL, &info);
    *y = info.abs_max_m;
    return FT_OK;
}

static ft_status mp_resonances(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res)
{
    size_t cap = 0;
    ft_status st;
    const size_t ns = pl->n_speeds, nf = pl->n_freq;
    size_t *ord = malloc(ns * sizeof *ord);
    double complex *W = malloc(pl->nc * sizeof *W);
    if (!ord || !W) {
        free(ord);
        free(W);
        return FT_ERR_NOMEM;
    }
    for (size_t i = 0; i < ns; i++)
        ord[i] = i;
    for (size_t i = 1; i < ns; i++) { /* sort the speed indices by speed */
        const size_t t = ord[i];
        size_t j = i;
        while (j > 0 && pl->speeds[ord[j - 1]] > pl->speeds[t]) {
            ord[j] = ord[j - 1];
            j--;
        }
        ord[j] = t;
    }
    double vmin = INFINITY, vmax = -INFINITY;
    for (size_t i = 0; i < ns; i++) {
        vmin = fmin(vmin, pl->speeds[i]);
        vmax = fmax(vmax, pl->speeds[i]);
    }
    st = FT_OK;
    for (size_t jf = 0; jf < nf && st == FT_OK; jf++) {
        const double f = pl->freqs[jf];
        for (size_t q = 1; q + 1 < ns && st == FT_OK; q++) {
            const ft_moving_periodic_point *a = &res->points[ord[q - 1] * nf + jf];
            const ft_moving_periodic_point *b = &res->points[ord[q] * nf + jf];
            const ft_moving_periodic_point *c = &res->points[ord[q + 1] * nf + jf];
            if (!(b->abs_max_m > a->abs_max_m && b->abs_max_m >= c->abs_max_m))
                continue;
            if (!(a->speed_m_s < b->speed_m_s && b->speed_m_s < c->speed_m_s))
                continue;
            ft_moving_periodic_resonance e;
            memset(&e, 0, sizeof e);
            e.kind = FT_MP_RES_SPEED_PEAK;
            e.f_hz = f;
            /* parabola through the three points */
            const double x0 = a->speed_m_s, x1 = b->speed_m_s, x2 = c->speed_m_s;
            const double y0 = a->abs_max_m, y1 = b->abs_max_m, y2 = c->abs_max_m;
            const double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1);
            const double curv = (d2 - d1) / (x2 - x0);
            double xv = x1, yv = y1;
            if (curv < 0.0) {
                xv = 0.5 * (x0 + x1) - d1 / (2.0 * curv);
                xv = fmin(fmax(xv, x0), x2);
                yv = y0 + d1 * (xv - x0) + curv * (xv - x0) * (xv - x1);
            }
            e.speed_m_s = xv;
            e.abs_max_m = yv;
            if (pl->refine) {
                const double gr = 0.5 * (sqrt(5.0) - 1.0);
                double lo = x0, hi = x2;
                double u = hi - gr * (hi - lo), v = lo + gr * (hi - lo), fu, fv;
                st = mp_absmax(pl, u, f, W, &fu);
                if (st == FT_OK)
                    st = mp_absmax(pl, v, f, W, &fv);
                while (st == FT_OK && hi - lo > 1e-5 * hi) {
                    if (fu > fv) {
                        hi = v;
                        v = u;
                        fv = fu;
                        u = hi - gr * (hi - lo);
                        st = mp_absmax(pl, u, f, W, &fu);
                    } else {
                        lo = u;
                        u = v;
                        fu = fv;
                        v = lo + gr * (hi - lo);
                        st = mp_absmax(pl, v, f, W, &fv);
                    }
                }
                if (st != FT_OK)
                    break;
                e.speed_m_s = fu > fv ? u : v;
                e.abs_max_m = fmax(fu, fv);
                e.refined = 1;
            }
            st = mp_add_res(res, &cap, &e);
        }
        if (st != FT_OK)
            break;
        size_t npp = 0;
        ft_moving_periodic_pinned_pinned_speeds(&pl->cell, f, vmin, vmax, (int)pl->N, NULL, 0,
                                                &npp);
        if (npp > 0) {
            ft_moving_periodic_resonance *pp = malloc(npp * sizeof *pp);
            if (!pp) {
                st = FT_ERR_NOMEM;
                break;
            }
            size_t n2;
            ft_moving_periodic_pinned_pinned_speeds(&pl->cell, f, vmin, vmax, (int)pl->N, pp,
                                                    npp, &n2);
            for (size_t i = 0; i < npp && st == FT_OK; i++)
                st = mp_add_res(res, &cap, &pp[i]);
            free(pp);
        }
    }
    /* the equivalent continuous track's critical speed */
    if (st == FT_OK && !pl->continuous) {
        double c = 0.0;
        int rigid = 0;
        for (size_t b = 0; b < pl->nb; b++) {
            double complex K[4];
            if (pl->body[b].rigid) {
                rigid = 1;
                continue;
            }
            if (mp_body_stiffness(&pl->body[b], 0.0, 0.0, K) == 0)
                for (int i = 0; i < pl->body[b].nf; i++)
                    for (int j = 0; j < pl->body[b].nf; j++)
                        c += creal(K[2 * i + j]);
        }
        if (!rigid && c > 0.0) {
            ft_spring fnd = {c / pl->P, 0.0, 0.0};
            ft_rail rail = pl->cell.rail;
            ft_moving_critical_speed cs[16];
            size_t ncs = 0;
            if (ft_moving_continuous_critical_speeds(&rail, &fnd, cs, 16, &ncs) == FT_OK
                && ncs > 0) {
                ft_moving_periodic_resonance e;
                memset(&e, 0, sizeof e);
                e.kind = FT_MP_RES_CONTINUOUS;
                e.speed_m_s = cs[0].speed_m_s;
                e.f_hz = 0.0;
                st = mp_add_res(res, &cap, &e);
            }
        }
    }
    free(ord);
    free(W);
    if (st == FT_OK && res->n_resonances > 1)
        qsort(res->resonances, res->n_resonances, sizeof *res->resonances, mp_cmp_res);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Execute
 * ------------------------------------------------------------------------------------------- */

void ft_moving_periodic_result_free(ft_moving_periodic_result *res)
{
    if (!res)
        return;
    free(res->points);
    free(res->harmonics);
    free(res->history);
    free(res->exact);
    free(res->resonances);
    memset(res, 0, sizeof *res);
}

ft_status ft_moving_periodic_execute(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res)
{
    if (!pl || !res)
        return FT_ERR_INVALID;
    memset(res, 0, sizeof *res);
    const double t0 = ft__now_seconds();
    const size_t eval0 = pl->n_eval;
    const size_t np = pl->n_speeds * pl->n_freq, nh = 2 * pl->N + 1;
    res->n_speeds = pl->n_speeds;
    res->n_freq = pl->n_freq;
    res->n_harmonics = pl->N;
    res->n_points = pl->npts;
    res->period_m = pl->P;
    res->x_start_m = pl->x_start;
    res->n_exact = pl->n_exact;
    res->points = calloc(np, sizeof *res->points);
    res->harmonics = calloc(np * nh, sizeof *res->harmonics);
    if (pl->keep_history)
        res->history = calloc(np * pl->npts, sizeof *res->history);
    if (pl->n_exact)
        res->exact = calloc(np * pl->n_exact, sizeof *res->exact);
    double complex *W = malloc(pl->nc * sizeof *W);
    if (!res->points || !res->harmonics || (pl->keep_history && !res->history)
        || (pl->n_exact && !res->exact) || !W) {
        free(W);
        ft_moving_periodic_result_free(res);
        return mp_fail(pl, FT_ERR_NOMEM, "out of memory");
    }
    ft_status st = FT_OK;
    for (size_t i = 0; i < pl->n_speeds && st == FT_OK; i++)
        for (size_t j = 0; j < pl->n_freq && st == FT_OK; j++) {
            const size_t p = i * pl->n_freq + j;
            ft_moving_periodic_point *pt = &res->points[p];
            st = mp_eval(pl, pl->speeds[i], pl->freqs[j], W, pt);
            if (st != FT_OK)
                break;
            mp_history(pl, W, res->history ? res->history + p * pl->npts : NULL, pt);
            memcpy(res->harmonics + p * nh, W, nh * sizeof *W);
            if (pl->n_exact)
                memcpy(res->exact + p * pl->n_exact, W + nh, pl->n_exact * sizeof *W);
        }
    if (st == FT_OK) {
        st = mp_resonances(pl, res);
        if (st == FT_ERR_NOMEM)
            mp_fail(pl, st, "out of memory");
    }
    free(W);
    if (st != FT_OK) {
        char keep[256];
        memcpy(keep, pl->errmsg, sizeof keep);
        ft_moving_periodic_result_free(res);
        memcpy(pl->errmsg, keep, sizeof keep);
        return st;
    }
    res->seconds = ft__now_seconds() - t0;
    res->n_eval = pl->n_eval - eval0;
    return FT_OK;
}
