/* The periodic-track moving load: the free rail and the supports at one ground frequency
 * (docs/theory-moving-periodic.md, sections 3 and 4): H(k) = N / D of the rail, its
 * wavenumbers and the amplitudes of its Green's function, the reference poles of the
 * low-frequency regime, the dynamic stiffness of the support bodies; and the scales that set
 * the quadrature panels (least Bloch attenuation, free-rail wavenumbers). */
#include "moving/periodic_internal.h"

#include <math.h>

#include "model/model_internal.h"
#include "util/linalg.h"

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
int ft__mp_body_stiffness(const mp_body *b, double omega, double sg, double complex K[4])
{
    const ft_support *s = &b->s;
    /* a hanging sleeper (ft_support.hanging) has no ballast under it, as in the cell solver */
    if (b->law) {
        /* a Maxwell law is causal as it stands: k*(-omega) = conj k*(omega) at every ground
         * frequency, whatever the loss model (docs/theory-moving-periodic.md) */
        const double complex kb =
            s->hanging ? 0.0 : ft__support_spring(s, b->law, FT_SPRING_BALLAST, omega, 0);
        const double complex kt =
            s->hanging ? 0.0 : ft__support_spring(s, b->law, FT_SPRING_BALLAST_PITCH, omega, 0);
        return ft__body_stiffness(s, ft__support_spring(s, b->law, FT_SPRING_PAD, omega, 0), kb,
                                  kt, omega, b->nf, b->pitch, b->arm, K);
    }
    return ft__body_stiffness(s, mp_spring(&s->pad, omega, sg),
                              s->hanging ? 0.0 : mp_spring(&s->ballast, omega, sg),
                              s->hanging ? 0.0 : mp_spring(&s->ballast_pitch, omega, sg), omega,
                              b->nf, b->pitch,
                              b->arm, K);
}

/* Coefficients of H(x) = N(x) / Dp(x), x = k^2, at ground frequency omega. */
void ft__mp_coeffs(const ft_moving_periodic_plan *pl, double omega, mp_freq *fr)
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
void ft__mp_reference(const ft_moving_periodic_plan *pl, mp_freq *fr)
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
        ft__mp_reference(pl, fr);
    } else {
        fr->kc = 0.0;
    }
}

int ft__mp_freq_setup(ft_moving_periodic_plan *pl, double omega, mp_freq *fr)
{
    ft__mp_coeffs(pl, omega, fr);
    if (pl->continuous)
        return 0;
    mp_roots(pl, fr);
    return ft__mp_bodies_stiffness(pl, omega, mp_sign(pl, omega), pl->Kb);
}

int ft__mp_bodies_stiffness(ft_moving_periodic_plan *pl, double omega, double sg,
                            double complex *Kb)
{
    if (pl->has_src)
        return pl->src.stiffness(pl->src_ctx, omega, sg, Kb, pl->nb);
    for (size_t b = 0; b < pl->nb; b++) {
        if (pl->body[b].rigid)
            continue;
        if (ft__mp_body_stiffness(&pl->body[b], omega, sg, Kb + 4 * b) != 0)
            return -1;
    }
    return 0;
}

/* The free rail (or the continuous track) at the load's own harmonic: the tail integrand. */
double complex ft__mp_htail(const ft_moving_periodic_plan *pl, const mp_point *pt, double k)
{
    mp_freq fr;
    ft__mp_coeffs(pl, pt->Om + k * pt->V, &fr);
    const double x = k * k;
    const double complex Nm = fr.n1 * x + fr.n0;
    return Nm / ((fr.a2 * x + fr.a1) * x + fr.a0 + fr.cf * Nm);
}

/* Least attenuation (1/m) of the track's Bloch waves at |omega|: the half-width of the
 * narrowest resonance peak of the integrand. */
double ft__mp_gamma(const ft_moving_periodic_plan *pl, double omega)
{
    omega = fabs(omega);
    if (pl->continuous) {
        mp_freq fr;
        ft__mp_coeffs(pl, omega, &fr);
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

/* The free-rail wavenumber scale at omega. */
static double mp_bmax(ft_moving_periodic_plan *pl, double omega)
{
    mp_freq fr;
    ft__mp_coeffs(pl, omega, &fr);
    double complex x[2];
    mp_quad_roots(fr.a2, fr.a1 + fr.cf * fr.n1, fr.a0 + fr.cf * fr.n0, x);
    return fmax(cabs(csqrt(x[0])), cabs(csqrt(x[1])));
}

/* The central wavenumber range that needs fine panels. */
double ft__mp_kfine(ft_moving_periodic_plan *pl, double V, double Om)
{
    const double base = MP_TWO_PI * (double)(pl->N + 2) / pl->P;
    const double b = mp_bmax(pl, fabs(Om) + base * V);
    return base + 2.0 * b;
}

/* The reference poles rho_j = (j + 2) / P, j = 0 .. MP_J - 1, and the inverse of their
 * Vandermonde matrix V[p][j] = yhat_j^p, yhat_j = -(j + 2)^2 (distinct nodes: regular). */
void ft__mp_reference_poles(ft_moving_periodic_plan *pl)
{
    double complex A[MP_J * MP_J], B[MP_J * MP_J];
    size_t piv[MP_J];
    for (int j = 0; j < MP_J; j++)
        pl->rho[j] = (double)(j + 2) / pl->P;
    for (int p = 0; p < MP_J; p++)
        for (int j = 0; j < MP_J; j++) {
            const double y = -(double)((j + 2) * (j + 2));
            A[p * MP_J + j] = pow(y, p);
            B[p * MP_J + j] = p == j ? 1.0 : 0.0;
        }
    ft__zlu_factor(A, MP_J, MP_J, 1, piv);
    ft__zlu_solve(A, MP_J, MP_J, 1, piv, B, MP_J, MP_J, 1);
    /* alpha = V^{-1} h: vinv[j][p] */
    for (int j = 0; j < MP_J; j++)
        for (int p = 0; p < MP_J; p++)
            pl->vinv[j][p] = creal(B[j * MP_J + p]);
}
