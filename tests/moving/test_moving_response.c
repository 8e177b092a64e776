/* tests/moving — steady-state response to a moving oscillating load.
 *
 * The references are written here in SI units, independently of the library's dimensionless
 * polynomial:
 *   D(k) = EI* k^4 + c* + i h W - m W^2 (Euler-Bernoulli), minus rho I k^2 W^2 (Rayleigh),
 *   Timoshenko: W(k) = F S / D with S = EI* k^2 + kGA* - rho I W^2,
 *   D = kGA* k^2 (EI* k^2 - rho I W^2) + (c* + i h W - m W^2) S,   W = omega + k V,
 * and w(xi) = (1/2 pi) Int W(k) e^{-i k xi} dk by GSL adaptive quadrature; the causal loss
 * model signs every loss factor by the ground frequency W (a jump at k0 = -omega/V, a break
 * point of the quadrature).
 *
 * Checks and tolerances:
 * - residues (as written) and half-line integrals (causal) vs quadrature, load point and
 *   profile: 1e-8 of |w(0)| (quadrature asked for 1e-12 relative; the integrands are smooth at
 *   loss factor 0.1 to 0.3 apart from the causal jump; measured <= 1e-13);
 * - causal constant load as V -> 0 (1e-6, 1e-3 m/s): the profile is real to 1e-8 (measured
 *   1e-16) and w(0) = Re F/(8 EI* beta*^3) to 1e-8 (the quasi-static compliance of the
 *   hysteretic model, (1 - i eta sgn)/(k (1 + eta^2)) averaged over the two signs; measured
 *   9e-13); at V = 0 exactly the stiffness is real (sgn 0 = 0): the elastic closed form;
 * - causal, supercritical (1.3 V_cr): |w| behind the load > 1.5 x ahead (measured 2.5 x); as
 *   written the profile is symmetric (to 1e-10, measured 0);
 * - V = 0 vs the stationary closed form w(0) = F / (8 EI* beta^3), beta^4 = (c* - m omega^2 +
 *   i omega h) / (4 EI*) with |arg beta| < pi/4: 1e-10 (both at round-off), both loss models
 *   (causal at f = 0: eta = 0);
 * - undamped constant load, V < V_cr: w(0) / w_static = 1 / sqrt(1 - (V/V_cr)^2): 1e-11 (the
 *   residue sum loses digits as two roots approach the axis, ~1/(1 - (V/V_cr)^2) at 0.95);
 * - continuity at xi = 0 (both half-plane sums): 1e-12; linearity in F: 1e-15.
 */
#include <float.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "mtest.h"

typedef struct model {
    ft_rail rail;
    ft_spring fnd;
    double V, omega, F;
    int causal;  /* loss factors signed by the ground frequency W: k (1 + i eta sgn W) */
} model;

static double complex integrand(const model *md, double k)
{
    const ft_rail *r = &md->rail;
    double W = md->omega + k * md->V;
    double sg = md->causal ? (W > 0.0) - (W < 0.0) : 1.0;
    double complex eta = 1.0 + MT_I * sg * r->loss_factor;
    double complex EI = r->E * r->second_moment * eta;
    double complex cs = md->fnd.stiffness * (1.0 + MT_I * sg * md->fnd.loss_factor);
    double complex fd = cs + MT_I * md->fnd.damping * W - r->mass * W * W;
    if (r->beam == FT_BEAM_TIMOSHENKO) {
        double rhoI = r->mass / r->A * r->second_moment;
        double complex kGA = r->kappa * r->G * r->A * eta;
        double complex S = EI * k * k + kGA - rhoI * W * W;
        double complex D = kGA * k * k * (EI * k * k - rhoI * W * W) + fd * S;
        return md->F * S / D;
    }
    double rhoI = r->beam == FT_BEAM_RAYLEIGH ? r->mass / r->A * r->second_moment : 0.0;
    double complex D = EI * k * k * k * k - rhoI * k * k * W * W + fd;
    return md->F / D;
}

typedef struct part {
    const model *md;
    int which;   /* 0: Re(g(k) + g(-k)), 1: Im(g(k) + g(-k)), 2: Re(g(k) - g(-k)), 3: Im(...) */
} part;

static double f_part(double k, void *p)
{
    const part *pp = p;
    double complex a = integrand(pp->md, k), b = integrand(pp->md, -k);
    switch (pp->which) {
    case 0: return creal(a + b);
    case 1: return cimag(a + b);
    case 2: return creal(a - b);
    default: return cimag(a - b);
    }
}

/* (1/2 pi) Int_{-inf}^{inf} g(k) e^{-i k xi} dk
 *   = (1/2 pi) Int_0^inf [(g(k) + g(-k)) cos(k xi) - i (g(k) - g(-k)) sin(k xi)] dk,
 * on [0, K] with the real parts of the poles as break points (qagp, or qawo for xi != 0), and
 * the tail [K, inf) with qagiu or qawf. */
static int quad_w(const model *md, double xi, const double *breaks, size_t nbreak, double K,
                  double complex *w)
{
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(4000);
    gsl_integration_workspace *cw = gsl_integration_workspace_alloc(4000);
    double val[4] = {0, 0, 0, 0};
    int rc = 0;
    for (int which = 0; which < 4; which++) {
        part p = {md, which};
        gsl_function fn = {f_part, &p};
        double r1 = 0.0, r2 = 0.0, e2;
        if (xi == 0.0) {
            if (which >= 2) {
                continue;
            }
            double pts[64];
            size_t np = 0;
            pts[np++] = 0.0;
            for (size_t i = 0; i < nbreak; i++) {
                /* skip poles on the imaginary axis and coincident break points */
                int keep = breaks[i] > 1e-6 * K && breaks[i] < K;
                for (size_t j = 0; j < np && keep; j++) {
                    keep = fabs(pts[j] - breaks[i]) > 1e-6 * K;
                }
                if (keep) {
                    pts[np++] = breaks[i];
                }
            }
            double k0 = md->V > 0.0 ? fabs(md->omega / md->V) : 0.0;
            if (md->causal && k0 > 1e-6 * K && k0 < K) {
                pts[np++] = k0;
            }
            pts[np++] = K;
            /* sort */
            for (size_t i = 1; i < np; i++) {
                for (size_t j = i; j > 0 && pts[j - 1] > pts[j]; j--) {
                    double t = pts[j];
                    pts[j] = pts[j - 1];
                    pts[j - 1] = t;
                }
            }
            double e1;
            rc |= gsl_integration_qagp(&fn, pts, np, 1e-300, 1e-12, 4000, ws, &r1, &e1);
            rc |= gsl_integration_qagiu(&fn, K, 1e-300, 1e-12, 4000, ws, &r2, &e2);
        } else {
            enum gsl_integration_qawo_enum kind = which < 2 ? GSL_INTEG_COSINE : GSL_INTEG_SINE;
            double om = fabs(xi);
            /* [0, K] in pieces at the jump of a causal integrand (|k0|, k0 = -omega / V) */
            double k0 = md->V > 0.0 ? fabs(md->omega / md->V) : 0.0;
            double ends[3] = {0.0, K, K};
            size_t ne = 2;
            if (md->causal && k0 > 0.0 && k0 < K) {
                ends[1] = k0;
                ne = 3;
            }
            for (size_t e = 0; e + 1 < ne; e++) {
                double rp, ep;
                gsl_integration_qawo_table *tab =
                    gsl_integration_qawo_table_alloc(om, ends[e + 1] - ends[e], kind, 40);
                rc |= gsl_integration_qawo(&fn, ends[e], 1e-300, 1e-12, 4000, ws, tab, &rp, &ep);
                gsl_integration_qawo_table_free(tab);
                r1 += rp;
            }
            gsl_integration_qawo_table *tab2 = gsl_integration_qawo_table_alloc(om, 1.0, kind, 40);
            rc |= gsl_integration_qawf(&fn, K, 1e-11, 4000, ws, cw, tab2, &r2, &e2);
            gsl_integration_qawo_table_free(tab2);
            if (kind == GSL_INTEG_SINE && xi < 0.0) {
                r1 = -r1;
                r2 = -r2;
            }
        }
        val[which] = r1 + r2;
    }
    gsl_integration_workspace_free(ws);
    gsl_integration_workspace_free(cw);
    /* cos part: val0 + i val1; sin part: -i (val2 + i val3) = val3 - i val2 */
    *w = ((val[0] + MT_I * val[1]) + (val[3] - MT_I * val[2])) / (2.0 * FTT_PI);
    return rc;
}

static void check_against_quadrature(const char *name, ft_rail rail, ft_spring fnd, double V,
                                     double f_hz)
{
    double complex k[4];
    size_t nk = 0;
    ft_moving_continuous_roots(&rail, &fnd, V, f_hz, 0, k, &nk);
    double br[4], K = 0.0;
    for (size_t i = 0; i < nk; i++) {
        br[i] = fabs(creal(k[i]));
        K = fmax(K, cabs(k[i]));
    }
    K = 20.0 * K;
    const double xis[] = {0.0, 0.3, -0.3, 1.0, -1.0, 2.5, -2.5};
    for (int causal = 0; causal < 2; causal++) {
        model md = {rail, fnd, V, 2.0 * FTT_PI * f_hz, 1.0e8, causal}; /* w of order 1 m */
        double complex wres[7];
        ft_moving_loss_model lm = causal ? FT_MOVING_LOSS_CAUSAL : FT_MOVING_LOSS_AS_WRITTEN;
        ft_status st = ft_moving_continuous_response_loss(&rail, &fnd, lm, V, f_hz, md.F, xis, 7,
                                                          wres);
        ftt_check(st == FT_OK, "%s (%s): response status %d", name,
                  ft_moving_loss_model_name(lm), (int)st);
        double scale = cabs(wres[0]);
        for (size_t i = 0; i < 7; i++) {
            double complex wq;
            int rc = quad_w(&md, xis[i], br, nk, K, &wq);
            char what[200];
            snprintf(what, sizeof what, "%s (%s) V=%.0f m/s f=%.0f Hz xi=%+.1f m: %s vs "
                     "quadrature (gsl rc %d)", name, ft_moving_loss_model_name(lm), V, f_hz,
                     xis[i], causal ? "half-line integrals" : "residues", rc);
            ftt_close_c(what, wres[i], wq, 1e-8, scale);
        }
    }
}

/* w(0) of the stationary EB beam on a Winkler foundation. */
static double complex eb_stationary(const ft_rail *r, const ft_spring *f, double omega, double F)
{
    double complex EI = r->E * r->second_moment * (1.0 + MT_I * r->loss_factor);
    double complex cs = f->stiffness * (1.0 + MT_I * f->loss_factor) + MT_I * omega * f->damping;
    double complex b4 = (cs - r->mass * omega * omega) / (4.0 * EI);
    /* the fourth root with |arg| < pi/4: the solution decays as exp(-beta (1 +- i) |x|) */
    double complex beta = cpow(b4, 0.25);
    for (int j = 0; j < 4 && !(fabs(carg(beta)) < FTT_PI / 4.0); j++) {
        beta *= MT_I;
    }
    return F / (8.0 * EI * beta * beta * beta);
}

/* The causal model under a constant load on an EB rail: V -> 0 (a real profile, the
 * hysteretic quasi-static compliance) and 1.3 V_cr (larger behind the load than ahead). */
static void check_causal_constant_load(const ft_rail *eb, double v_cr)
{
    ft_rail r = *eb;
    r.loss_factor = 0.02;
    ft_spring f = ftt_winkler(0.2, 0.0);
    ft_rail re = r;
    ft_spring fe = f;
    re.loss_factor = fe.loss_factor = 0.0;
    const double w_el = creal(eb_stationary(&re, &fe, 0.0, 1.0));
    const double w_re = creal(eb_stationary(&r, &f, 0.0, 1.0));
    double xi[41];
    for (int i = 0; i < 41; i++) {
        xi[i] = -10.0 + 0.5 * i;
    }
    const double vs[] = {1e-6, 1e-3};
    for (size_t iv = 0; iv < sizeof vs / sizeof vs[0]; iv++) {
        double complex w[41];
        ft_status st = ft_moving_continuous_response(&r, &f, vs[iv], 0.0, 1.0, xi, 41, w);
        double im = 0.0, wmax = 0.0;
        for (int i = 0; i < 41; i++) {
            im = fmax(im, fabs(cimag(w[i])));
            wmax = fmax(wmax, cabs(w[i]));
        }
        ftt_check(st == FT_OK && im <= 1e-8 * wmax, "causal, V = %g m/s, constant load: the "
                  "profile is real, max |Im w| / max |w| = %.3g (tol 1e-8)", vs[iv],
                  im / wmax);
        ftt_close("causal, V -> 0: w(0) -> Re F / (8 EI* beta*^3) (the hysteretic "
                  "quasi-static compliance)", creal(w[20]), w_re, 1e-8, 0.0);
    }
    printf("     V -> 0: w(0) = %.12g m/N, elastic (eta = 0, the value at V = 0 exactly) "
           "%.12g m/N\n", w_re, w_el);
    /* supercritical: the waves trail the load; a constant loss factor as written damps the
     * two sides alike (its profile is symmetric), the causal one does not */
    double complex wc[41], wa[41];
    ft_status st = ft_moving_continuous_response(&r, &f, 1.3 * v_cr, 0.0, 1.0, xi, 41,
                                                 wc);
    ft_status sta = ft_moving_continuous_response_loss(&r, &f, FT_MOVING_LOSS_AS_WRITTEN,
                                                       1.3 * v_cr, 0.0, 1.0, xi, 41,
                                                       wa);
    double ahead = 0.0, behind = 0.0, asym = 0.0, amax = 0.0;
    for (int i = 0; i < 41; i++) {
        if (xi[i] > 0.0) {
            ahead = fmax(ahead, cabs(wc[i]));
        } else if (xi[i] < 0.0) {
            behind = fmax(behind, cabs(wc[i]));
        }
        asym = fmax(asym, fabs(cabs(wa[i]) - cabs(wa[40 - i])));
        amax = fmax(amax, cabs(wa[i]));
    }
    ftt_check(st == FT_OK && behind > 1.5 * ahead, "causal, V = 1.3 V_cr: max |w| behind the "
              "load %.4g m/N > 1.5 x ahead %.4g m/N", behind, ahead);
    ftt_check(sta == FT_OK && asym <= 1e-10 * amax, "as written, V = 1.3 V_cr: the profile is "
              "symmetric, max ||w(xi)| - |w(-xi)|| / max |w| = %.3g", asym / amax);
}

int main(void)
{
    gsl_set_error_handler_off();
    ft_rail eb = ftt_uic60e1(FT_BEAM_EULER_BERNOULLI);
    ft_spring fd = ftt_winkler(0.2, 0.0);
    ft_moving_scales sc;
    ft_moving_continuous_scales(&eb, &fd, &sc);
    double fc = sc.omega_rad_s / (2.0 * FTT_PI);

    /* 1. V = 0: stationary closed form */
    {
        ft_rail r = eb;
        r.loss_factor = 0.02;
        ft_spring f = ftt_winkler(0.15, 2.0e4);
        const double fr[] = {0.0, 0.3 * fc, 0.99 * fc, fc, 1.5 * fc, 5.0 * fc, 40.0 * fc};
        double worst = 0.0;
        for (size_t i = 0; i < sizeof fr / sizeof fr[0]; i++) {
            double xi0 = 0.0;
            double complex w, wc;
            ft_status st = ft_moving_continuous_response_loss(&r, &f, FT_MOVING_LOSS_AS_WRITTEN,
                                                              0.0, fr[i], 1.0, &xi0, 1, &w);
            /* causal: the same at f > 0; at f = 0 the stiffness is real (sgn 0 = 0) */
            ft_status stc = ft_moving_continuous_response(&r, &f, 0.0, fr[i], 1.0, &xi0, 1, &wc);
            double complex want = eb_stationary(&r, &f, 2.0 * FTT_PI * fr[i], 1.0);
            ft_rail re = r;
            ft_spring fe = f;
            re.loss_factor = fe.loss_factor = 0.0;
            double complex want_c = fr[i] > 0.0 ? want : eb_stationary(&re, &fe, 0.0, 1.0);
            if (st != FT_OK || stc != FT_OK) {
                worst = INFINITY;
            }
            worst = fmax(worst, cabs(w - want) / cabs(want));
            worst = fmax(worst, cabs(wc - want_c) / cabs(want_c));
        }
        ftt_check(worst <= 1e-10, "V = 0 vs stationary closed form F/(8 EI beta^3), 7 frequencies "
                  "from 0 to 40 f_cut-on, both loss models (causal at f = 0: real stiffness): "
                  "max rel err %.3g (tol 1e-10)", worst);
    }

    /* 2. the 1/sqrt(1 - (V/V_cr)^2) law, undamped constant load */
    {
        ft_spring f0 = ftt_winkler(0.0, 0.0);
        const double ratio[] = {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.95};
        double worst = 0.0;
        for (size_t i = 0; i < sizeof ratio / sizeof ratio[0]; i++) {
            double xi0 = 0.0;
            double complex w;
            ft_status st = ft_moving_continuous_response(&eb, &f0, ratio[i] * sc.speed_m_s, 0.0,
                                                         1.0, &xi0, 1, &w);
            double want = sc.static_deflection_m_per_n / sqrt(1.0 - ratio[i] * ratio[i]);
            if (st != FT_OK) {
                worst = INFINITY;
            }
            worst = fmax(worst, cabs(w - want) / want);
            printf("     V/V_cr = %.2f: w/w_static = %.15f, 1/sqrt(1-r^2) = %.15f\n", ratio[i],
                   creal(w) / sc.static_deflection_m_per_n, want / sc.static_deflection_m_per_n);
        }
        ftt_check(worst <= 1e-11, "undamped constant load: w(0)/w_static = 1/sqrt(1-(V/V_cr)^2) "
                  "for V/V_cr up to 0.95: max rel err %.3g (tol 1e-11)", worst);
        double xi0 = 0.0;
        double complex w;
        ft_status st = ft_moving_continuous_response(&eb, &f0, 1.2 * sc.speed_m_s, 0.0, 1.0, &xi0,
                                                     1, &w);
        ftt_check(st == FT_ERR_INVALID, "undamped above the critical speed is refused (status %d)",
                  (int)st);
        st = ft_moving_continuous_response(&eb, &f0, 0.0, 2.0 * fc, 1.0, &xi0, 1, &w);
        ftt_check(st == FT_ERR_INVALID, "undamped above cut-on is refused (status %d)", (int)st);
    }

    /* 3. residues vs quadrature for the three theories */
    {
        ft_spring f = ftt_winkler(0.3, 0.0);
        check_against_quadrature("EB", eb, f, 0.0, 1.4 * fc);
        check_against_quadrature("EB", eb, f, 0.4 * sc.speed_m_s, 0.7 * fc);
        check_against_quadrature("EB", eb, f, 0.8 * sc.speed_m_s, 1.6 * fc);
        check_against_quadrature("EB", eb, f, 1.3 * sc.speed_m_s, 0.2 * fc);
        ft_rail ry = ftt_uic60e1(FT_BEAM_RAYLEIGH);
        ry.loss_factor = 0.05;
        check_against_quadrature("Rayleigh", ry, ftt_winkler(0.1, 3.0e4),
                                 0.5 * sc.speed_m_s, 2.0 * fc);
        ft_rail tm = ftt_uic60e1(FT_BEAM_TIMOSHENKO);
        tm.loss_factor = 0.05;
        check_against_quadrature("Timoshenko", tm, ftt_winkler(0.1, 3.0e4),
                                 0.5 * sc.speed_m_s, 2.0 * fc);
        check_against_quadrature("Timoshenko", tm, ftt_winkler(0.2, 0.0),
                                 1.2 * sc.speed_m_s, 0.5 * fc);
    }

    /* 5. the causal model under a constant load: V -> 0 and supercritical */
    check_causal_constant_load(&eb, sc.speed_m_s);

    /* 4. continuity at xi = 0 and linearity */
    {
        ft_spring f = ftt_winkler(0.1, 0.0);
        ft_rail tm = ftt_uic60e1(FT_BEAM_TIMOSHENKO);
        const double xi[3] = {0.0, -1e-300, 1e-300};
        double complex w[3], w2[3];
        ft_moving_continuous_response(&tm, &f, 100.0, 300.0, 1.0, xi, 3, w);
        ftt_close_c("Timoshenko w(0-) vs w(0)", w[1], w[0], 1e-12, 0.0);
        ftt_close_c("Timoshenko w(0+) vs w(0)", w[2], w[0], 1e-12, 0.0);
        ft_moving_continuous_response(&tm, &f, 100.0, 300.0, -7.5, xi, 3, w2);
        ftt_close_c("linear in the force", w2[0], -7.5 * w[0], 1e-15, 0.0);
    }
    return ftt_summary("test_moving_response");
}
