/* The Maxwell loss law of a support (src/model/loss_law.c) against its closed form: k*(omega)
 * = k (1 + sum_j x_j i omega tau_j / (1 + i omega tau_j)) term by term, k*(0) = k real,
 * k*(-omega) = conj k*(omega), Im k* > 0 for omega > 0 (passive), and its loss factor within
 * the stated ripple of eta over the band (docs/theory-bands.md, "The causal loss law"). */
#include "ft_test.h"

#include <complex.h>
#include <math.h>
#include <string.h>

#include "model/loss_law.h" /* the fitted branches are internal: ft__maxwell_fit_support */
#include "model/model_internal.h"

/* The largest |Im k* / Re k* / eta - 1| over the band (2000 log-spaced frequencies). */
static double ripple(const ft_support *s, const ft__maxwell_fit *fit, ft_support_spring which,
                     double eta)
{
    double worst = 0.0;
    for (int i = 0; i <= 2000; i++) {
        const double f = ftt_logspace(s->maxwell_band_hz[0], s->maxwell_band_hz[1], i, 2001);
        const double complex k = ft__support_spring(s, fit, which, 2.0 * FTT_PI * f, 0);
        worst = fmax(worst, fabs(cimag(k) / creal(k) / eta - 1.0));
    }
    return worst;
}

static ft_support maxwell_chain(int n, double flo, double fhi)
{
    ft_support s = ftt_chain();
    s.loss_law = FT_LOSS_MAXWELL;
    s.maxwell_terms = n;
    s.maxwell_band_hz[0] = flo;
    s.maxwell_band_hz[1] = fhi;
    return s;
}

/* The stiffness against the closed form, written out independently of the library. */
static void closed_form(void)
{
    ft_support s = maxwell_chain(12, 1.0, 2000.0);
    char err[256] = "";
    ft__maxwell_fit fit;
    CHECK(ft__maxwell_fit_support(&s, &fit, err, sizeof err) == FT_OK);
    CHECK(ft_support_loss_law_check(&s, err, sizeof err) == FT_OK);
    double worst = 0.0, neg = 0.0, conj_err = 0.0;
    for (int i = 0; i <= 200; i++) {
        const double w = 2.0 * FTT_PI * ftt_logspace(0.01, 1e5, i, 201);
        double complex want = 1.0;
        for (int j = 0; j < fit.n; j++) {
            const double complex iwt = I * w * fit.tau[j];
            want += fit.x[1][j] * iwt / (1.0 + iwt);
        }
        want *= s.ballast.stiffness;
        const double complex got = ft__support_spring(&s, &fit, FT_SPRING_BALLAST, w, 0);
        worst = fmax(worst, cabs(got - want) / cabs(want));
        neg = fmin(neg, cimag(got));
        const double complex gm = ft__support_spring(&s, &fit, FT_SPRING_BALLAST, -w, 0);
        conj_err = fmax(conj_err, cabs(gm - conj(got)) / cabs(got));
    }
    ftt_within("maxwell: k*(omega) against the closed form, 0.01 Hz .. 100 kHz", worst, 1e-14,
               NULL);
    ftt_within("maxwell: k*(-omega) = conj k*(omega)", conj_err, 1e-15, NULL);
    ftt_require("maxwell: Im k* >= 0 for omega > 0 (passive)", neg >= 0.0, NULL);
    const double complex k0 = ft__support_spring(&s, &fit, FT_SPRING_BALLAST, 0.0, 0);
    ftt_require("maxwell: k*(0) = k, real", creal(k0) == s.ballast.stiffness && cimag(k0) == 0.0,
                NULL);
    /* relaxation times log-uniform over the band, its ends included */
    ftt_close("maxwell: tau_1 = 1 / (2 pi f_lo / sqrt 10)", fit.tau[0],
              sqrt(10.0) / (2.0 * FTT_PI), 1e-14, 0.0);
    ftt_close("maxwell: tau_N = 1 / (2 pi f_hi sqrt 10)", fit.tau[11],
              1.0 / (2.0 * FTT_PI * 2000.0 * sqrt(10.0)), 1e-14, 0.0);
    for (int j = 1; j < 12; j++)
        ftt_rel("maxwell: tau log-uniform", fit.tau[j - 1] / fit.tau[j],
                pow(2000.0 * 10.0, 1.0 / 11.0), 1e-13);
    for (int j = 0; j < 12; j++)
        CHECK(fit.x[0][j] >= 0.0 && fit.x[1][j] >= 0.0);
}

/* The loss factor over the band within the stated ripple, per term count (the figures of the
 * docs: eta = 1 (ballast) and 0.25 (pad) over 1 .. 2000 Hz). */
static void loss_factor_ripple(void)
{
    /* the measured ripple (docs) with a margin of about 1.3: the fit is deterministic, so a
     * change of the fit shows here */
    static const int terms[] = {8, 12, 16, 24};
    static const double tol_b[] = {2.3e-2, 5e-3, 4.5e-3, 4.5e-3};
    static const double tol_p[] = {6e-3, 3e-4, 5e-5, 3e-5};
    for (size_t t = 0; t < sizeof terms / sizeof terms[0]; t++) {
        ft_support s = maxwell_chain(terms[t], 1.0, 2000.0);
        char err[256] = "", name[96];
        ft__maxwell_fit fit;
        if (ft__maxwell_fit_support(&s, &fit, err, sizeof err) != FT_OK) {
            ftt_fail("maxwell fit, N = %d: %s", terms[t], err);
            continue;
        }
        const double rb = ripple(&s, &fit, FT_SPRING_BALLAST, 1.0),
                     rp = ripple(&s, &fit, FT_SPRING_PAD, 0.25);
        const double complex kh =
            ft__support_spring(&s, &fit, FT_SPRING_BALLAST, 2.0 * FTT_PI * 100.0, 0);
        snprintf(name, sizeof name, "maxwell N = %2d: ballast eta 1, 1-2000 Hz", terms[t]);
        char det[64];
        snprintf(det, sizeof det, "|k*(100 Hz)| / k = %.1f", cabs(kh) / s.ballast.stiffness);
        ftt_within(name, rb, tol_b[t], det);
        snprintf(name, sizeof name, "maxwell N = %2d: pad eta 0.25, 1-2000 Hz", terms[t]);
        ftt_within(name, rp, tol_p[t], NULL);
    }
    /* refusals: a band the wrong way round, too many terms */
    ft_support s = maxwell_chain(12, 100.0, 10.0);
    char err[256] = "";
    CHECK(ft_support_loss_law_check(&s, err, sizeof err) == FT_ERR_INVALID && err[0]);
    s = maxwell_chain(FT_MAXWELL_MAX_TERMS + 1, 1.0, 10.0);
    CHECK(ft_support_loss_law_check(&s, err, sizeof err) == FT_ERR_INVALID);
    /* a Maxwell law without its number of branches is refused by the cell */
    s = maxwell_chain(0, 1.0, 2000.0);
    const ft_rail rail = FTT_UIC60;
    ft_layout lay;
    ft_layout_defaults(&lay, FT_LAYOUT_CLASSIC);
    lay.spacing = 0.6;
    ft_cell c;
    CHECK(ft_cell_build(&c, &rail, &s, NULL, &lay, err, sizeof err) == FT_ERR_INVALID);
}

/* The per-cell table the plans read (model/loss_law.h): one fit for the bodies that share a
 * law, the same bits as a fit of the support alone; a second law gets its own; the public
 * point stiffness (which fits at each call) is the one with the table's fit. */
static void cell_table(void)
{
    ft_support s = maxwell_chain(12, 1.0, 2000.0), t = s;
    t.pad.loss_factor = 0.15;
    const ft_rail rail = FTT_UIC60;
    ft_layout lay;
    ft_layout_defaults(&lay, FT_LAYOUT_CUSTOM);
    lay.period = 2.4;
    ft_custom_support cs[4] = {{0.0, s}, {0.6, s}, {1.2, t}, {1.8, s}};
    lay.custom = cs;
    lay.n_custom = 4;
    ft_cell c;
    char err[256] = "";
    if (ft_cell_build(&c, &rail, &s, NULL, &lay, err, sizeof err) != FT_OK) {
        ftt_fail("maxwell table: cell: %s", err);
        return;
    }
    ft__law_table tab;
    CHECK(ft__law_table_build(&tab, &c) == FT_OK);
    ft__maxwell_fit fs, ft;
    CHECK(ft__maxwell_fit_support(&s, &fs, err, sizeof err) == FT_OK);
    CHECK(ft__maxwell_fit_support(&t, &ft, err, sizeof err) == FT_OK);
    ftt_require("maxwell table: 2 distinct laws, 2 fits", tab.n_fits == 2, NULL);
    int same = 1;
    for (size_t i = 0; i < c.n_bodies; i++) {
        const ft__maxwell_fit *f = ft__law_of(&tab, i);
        const ft_support *b = &c.bodies[i].support;
        same &= f && memcmp(f, b->pad.loss_factor == 0.15 ? &ft : &fs, sizeof *f) == 0;
        const double complex kp = ft_support_point_stiffness(b, 2.0 * FTT_PI * 80.0);
        const double complex ki = ft__support_point_stiffness(b, f, 2.0 * FTT_PI * 80.0);
        same &= kp == ki;
    }
    ftt_require("maxwell table: each body's fit = its support's own fit, bit for bit", same, NULL);
    ft__law_table_free(&tab);
    ft_cell_free(&c);
    /* a cell of the constant law allocates no table */
    s.loss_law = FT_LOSS_CONSTANT;
    ft_layout_defaults(&lay, FT_LAYOUT_CLASSIC);
    lay.spacing = 0.6;
    CHECK(ft_cell_build(&c, &rail, &s, NULL, &lay, err, sizeof err) == FT_OK);
    CHECK(ft__law_table_build(&tab, &c) == FT_OK && tab.of_body == NULL && !ft__law_of(&tab, 0));
    ft__law_table_free(&tab);
    ft_cell_free(&c);
}

int main(void)
{
    closed_form();
    loss_factor_ripple();
    cell_table();
    return ftt_summary("test_loss_law");
}
