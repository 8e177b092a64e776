/* tests/moving_periodic — test (2): as the support spacing d shrinks at fixed support stiffness
 * per metre (and sleeper mass per metre), the periodic track tends to the continuous one.
 *
 * (a) Pads to ground, K = c d with c = 2e8 N/m^2 (loss 0.25): the limit is the Winkler
 *     foundation c (1 + 0.25 i) of moving_load.h; reference ft_moving_continuous_response at
 *     xi = 0 (residues, independent of this module). d = 0.6, 0.3, 0.15, 0.075 m; Euler-Bernoulli
 *     and Timoshenko rails (loss 0.02); V = 50 and 150 m/s; f = 0 and 40 Hz.
 * (b) Pad, sleeper and ballast, all per metre fixed (pad 2e8, ballast 8.33e7 N/m^2, sleeper
 *     233.3 kg/m): the limit is a frequency-dependent foundation k(omega) = K(omega) / d, which
 *     moving_load.h cannot represent; the reference is the integral
 *     (F / 2 pi) Int N / (D + k(Omega + k V) N) dk evaluated here with GSL (qag on panels,
 *     qagiu tails, 1e-12 relative).
 * (c) The continuous cell of ft_cell_build (layout continuous) through this module against
 *     ft_moving_continuous_response directly: 1e-8 (quadrature asked for 1e-10; the residue sum
 *     is exact to ~1e-13).
 *
 * Checks for (a) and (b): the error of the mean W_0 falls monotonically with d, with the order
 * the rail theory predicts: the discrete supports differ from the smeared foundation through
 * the lattice sums of the rail's Green's function (Euler-Maclaurin), whose first non-smooth
 * derivative under a point force is the third for an Euler-Bernoulli rail (order 4) and the
 * first for a shear-flexible Timoshenko rail (the shear kink: order 2). Measured 4.01 and 2.02;
 * asserted >= 3.7 and >= 1.8 between the two finest spacings. The Richardson extrapolation of
 * the two finest spacings with that order must match the limit to 2e-7 (EB) and 2e-5
 * (Timoshenko), a factor of >= 5 better than the finest spacing itself. The modulation of the
 * load-point response over a passage vanishes too (falls by >= 100 from d = 0.6 to 0.075).
 */
#include "mptest.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "floqtrack/moving_load.h"

/* ---- independent continuous reference with a frequency-dependent foundation ---- */

typedef struct cref {
    ft_rail rail;
    ft_spring pad, ballast;
    double ms;     /* kg/m */
    double V, Om;
    int part;
} cref;

static double complex spring(const ft_spring *s, double w)
{
    return s->stiffness * (1.0 + I * s->loss_factor) + I * w * s->damping;
}

static double complex cref_g(const cref *c, double k)
{
    const ft_rail *r = &c->rail;
    const double w = c->Om + k * c->V;
    const double complex ec = 1.0 + I * r->loss_factor;
    const double complex EI = r->E * r->second_moment * ec;
    const double complex kp = spring(&c->pad, w), kb = spring(&c->ballast, w);
    const double complex kf = kp * (kb - w * w * c->ms) / (kp + kb - w * w * c->ms);
    const double rhoI = r->beam == FT_BEAM_EULER_BERNOULLI ? 0.0 : r->mass / r->A * r->second_moment;
    if (r->beam == FT_BEAM_TIMOSHENKO) {
        const double complex kGA = r->kappa * r->G * r->A * ec;
        const double complex S = EI * k * k + kGA - rhoI * w * w;
        const double complex D = kGA * k * k * (EI * k * k - rhoI * w * w) + (kf - r->mass * w * w) * S;
        return S / D;
    }
    return 1.0 / (EI * k * k * k * k - rhoI * k * k * w * w + kf - r->mass * w * w);
}

static double cref_f(double k, void *p)
{
    const cref *c = p;
    const double complex g = cref_g(c, k);
    return c->part ? cimag(g) : creal(g);
}

static double complex cref_w0(cref *c)
{
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(20000);
    gsl_set_error_handler_off();
    double complex tot = 0.0;
    for (int part = 0; part < 2; part++) {
        c->part = part;
        gsl_function F = {cref_f, c};
        double sum = 0.0, r, e;
        for (double a = -400.0; a < 400.0 - 1e-9; a += 2.5) {
            gsl_integration_qag(&F, a, a + 2.5, 0.0, 1e-12, 20000, GSL_INTEG_GAUSS61, ws, &r, &e);
            sum += r;
        }
        gsl_integration_qagiu(&F, 400.0, 0.0, 1e-12, 20000, ws, &r, &e);
        sum += r;
        /* the lower tail: Int_{-inf}^{-400} g(k) dk = Int_{400}^{inf} g(-k) dk */
        double s2 = 0.0;
        c->V = -c->V; /* g(-k; V) = g(k; -V) since omega = Om + k V */
        gsl_integration_qagiu(&F, 400.0, 0.0, 1e-12, 20000, ws, &s2, &e);
        c->V = -c->V;
        sum += s2;
        if (part == 0)
            tot += sum;
        else
            tot += I * sum;
    }
    gsl_integration_workspace_free(ws);
    return tot / (2.0 * FTT_PI);
}

static ft_cell chain_cell(ft_beam_theory beam, double d, int with_sleeper)
{
    ft_rail r = ftt_uic60(beam);
    ft_support s;
    memset(&s, 0, sizeof s);
    s.pad.stiffness = 2e8 * d;
    s.pad.loss_factor = 0.25;
    if (with_sleeper) {
        s.has_sleeper = 1;
        s.sleeper_mass = 140.0 / 0.6 * d;
        s.has_ballast = 1;
        s.ballast.stiffness = 50e6 / 0.6 * d;
        s.ballast.loss_factor = 1.0;
    }
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = FT_LAYOUT_CLASSIC;
    L.spacing = d;
    return ftt_cell_or_exit(&r, &s, NULL, &L);
}

int main(void)
{
    static const char *const names[3] = {"euler-bernoulli", "rayleigh", "timoshenko"};
    const double ds[4] = {0.6, 0.3, 0.15, 0.075};
    const double Vs[2] = {50.0, 150.0};
    const double fs[2] = {0.0, 40.0};
    for (int b = 0; b < 3; b += 2)
        for (int chain = 0; chain < 2; chain++)
            for (int iv = 0; iv < 2; iv++)
                for (int jf = 0; jf < 2; jf++) {
                    const double V = Vs[iv], f = fs[jf];
                    double complex ref;
                    if (chain == 0) {
                        ft_rail r = ftt_uic60((ft_beam_theory)b);
                        ft_spring fnd = {2e8, 0.25, 0.0};
                        double xi = 0.0;
                        if (ft_moving_continuous_response_loss(&r, &fnd,
                                                               FT_MOVING_LOSS_AS_WRITTEN, V, f,
                                                               1.0, &xi, 1, &ref) != FT_OK) {
                            fprintf(stderr, "continuous reference failed\n");
                            return 2;
                        }
                    } else {
                        cref c;
                        memset(&c, 0, sizeof c);
                        c.rail = ftt_uic60((ft_beam_theory)b);
                        c.pad = (ft_spring){2e8, 0.25, 0.0};
                        c.ballast = (ft_spring){50e6 / 0.6, 1.0, 0.0};
                        c.ms = 140.0 / 0.6;
                        c.V = V;
                        c.Om = 2.0 * FTT_PI * f;
                        ref = cref_w0(&c);
                    }
                    double err[4], mod[4];
                    double complex w0s[4];
                    printf("     %s, %s, V %g m/s, f %g Hz: continuous limit %.10e%+.10ei\n",
                           names[b], chain ? "pad-sleeper-ballast" : "pad to ground", V, f,
                           creal(ref), cimag(ref));
                    for (int i = 0; i < 4; i++) {
                        ft_cell c = chain_cell((ft_beam_theory)b, ds[i], chain);
                        ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
                        rq.rel_tol = 1e-10;
                        rq.n_harmonics = 8;
                        ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
                        double complex W[17];
                        ft_moving_periodic_point pt;
                        mpt_eval(p, V, f, W, NULL, NULL, &pt);
                        err[i] = cabs(W[8] - ref) / cabs(ref);
                        w0s[i] = W[8];
                        mod[i] = pt.modulation;
                        printf("       d %.4f m: W0 %.10e%+.10ei  rel err %.3e  modulation %.3e\n",
                               ds[i], creal(W[8]), cimag(W[8]), err[i], mod[i]);
                        ft_moving_periodic_plan_destroy(p);
                        ft_cell_free(&c);
                    }
                    int mono = 1;
                    for (int i = 1; i < 4; i++)
                        if (!(err[i] < err[i - 1]))
                            mono = 0;
                    const double order = log(err[2] / err[3]) / log(2.0);
                    const double p_th = b == 0 ? 4.0 : 2.0;
                    const double q = pow(2.0, p_th);
                    const double complex rich = (q * w0s[3] - w0s[2]) / (q - 1.0);
                    const double erich = cabs(rich - ref) / cabs(ref);
                    ftt_check(mono, "%s %s V %g f %g: error falls monotonically with d",
                              names[b], chain ? "chain" : "pad", V, f);
                    ftt_check(order >= (b == 0 ? 3.7 : 1.8),
                              "%s %s V %g f %g: observed order %.3f (theory %.0f)", names[b],
                              chain ? "chain" : "pad", V, f, order, p_th);
                    ftt_le("  Richardson-extrapolated W0, relative error", erich,
                           b == 0 ? 2e-7 : 2e-5);
                    ftt_le("  ... and at least 5 times better than the finest spacing",
                           5.0 * erich, err[3]);
                    ftt_check(mod[3] * 100.0 <= mod[0],
                              "%s %s V %g f %g: modulation %.3g -> %.3g (falls by >= 100)",
                              names[b], chain ? "chain" : "pad", V, f, mod[0], mod[3]);
                }

    /* (c) the continuous cell */
    for (int b = 0; b < 3; b++) {
        ft_rail r = ftt_uic60((ft_beam_theory)b);
        ft_spring fnd = {4e7, 0.3, 2e4};
        ft_layout L;
        memset(&L, 0, sizeof L);
        L.kind = FT_LAYOUT_CONTINUOUS;
        ft_cell c;
        char e[256];
        if (ft_cell_build(&c, &r, NULL, &fnd, &L, e, sizeof e) != FT_OK) {
            fprintf(stderr, "%s\n", e);
            return 2;
        }
        const double Vs2[3] = {0.0, 80.0, 300.0}, fs2[2] = {0.0, 120.0};
        /* both loss models: the periodic module's k-quadrature against the continuous module's
         * residues (as written) and half-line integrals (causal) */
        for (int lm = 0; lm < 2; lm++) {
            ft_moving_periodic_request rq = mpt_request(Vs2, 3, fs2, 2);
            rq.rel_tol = 1e-10;
            rq.n_harmonics = 2;
            rq.loss_model = (ft_moving_loss_model)lm;
            ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
            for (int iv = 0; iv < 3; iv++)
                for (int jf = 0; jf < 2; jf++) {
                    double complex W[5], ref;
                    double xi = 0.0;
                    ft_moving_periodic_point pt;
                    mpt_eval(p, Vs2[iv], fs2[jf], W, NULL, NULL, &pt);
                    if (ft_moving_continuous_response_loss(&r, &fnd, rq.loss_model, Vs2[iv],
                                                           fs2[jf], 1.0, &xi, 1, &ref) != FT_OK) {
                        fprintf(stderr, "continuous response failed\n");
                        return 2;
                    }
                    char what[160];
                    snprintf(what, sizeof what, "continuous cell, %s, %s, V %g f %g: W0 vs %s",
                             names[b], ft_moving_loss_model_name(rq.loss_model), Vs2[iv],
                             fs2[jf], lm == 0 ? "half-line integrals" : "residues");
                    ftt_close_c(what, W[2], ref, 1e-8, 0.0);
                    ftt_check(cabs(W[1]) == 0.0 && cabs(W[3]) == 0.0 && pt.modulation < 1e-14,
                              "continuous cell: no comb (|W_1| = %.1g, modulation %.1g)",
                              cabs(W[1]), pt.modulation);
                }
            ft_moving_periodic_plan_destroy(p);
        }
        ft_cell_free(&c);
    }
    return ftt_summary("test_mp_continuous");
}
