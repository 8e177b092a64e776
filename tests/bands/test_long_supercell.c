/* Long supercells (issue 16, item 7; docs/theory-bands.md, "Long supercells"): a custom cell of
 * N identical supports at the classic spacing is the classic cell folded, so its Bloch
 * multipliers are the classic ones to the N-th power and Re mu_N = N Re mu for each wave. For
 * N = 10 .. 10,000 (6 m .. 6 km, Re mu_N up to 2.6e4 nepers per period) both waves agree to
 * 1e-10 relative, damped and undamped, from 20 Hz to 3 kHz: the multipliers are kept as
 * logarithms and S_LR, far below the range of a double in the stopping bands, is carried as a
 * mantissa and a power of two (the condensation's round-off, eps times the condition of the
 * interior solve, is the error: 1e-13 .. 2e-11 measured). Before: 400 supports failed with "a
 * Bloch wave is not finite (overflow)" at 175.2 Hz. The band analysis of the 400-support cell
 * (150-340 Hz) finds the classic stopping band's edges. Prints the cost of one solve against N. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;

static ft_cell supercell(size_t n)
{
    ft_custom_support *s = malloc(n * sizeof *s);
    if (!s)
        exit(2);
    for (size_t i = 0; i < n; i++)
        s[i] = (ft_custom_support){.x = 0.6 * (double)i + 0.3, .support = chain};
    const ft_layout l = {.kind = FT_LAYOUT_CUSTOM, .period = 0.6 * (double)n, .n_custom = n,
                         .custom = s};
    ft_cell c = ftt_cell_or_exit(&uic60, &chain, NULL, &l);
    free(s);
    return c;
}

static void folding(size_t n, int n_freq, ft_floquet *classic)
{
    ft_cell cell = supercell(n);
    ft_floquet *fq = NULL;
    const ft_floquet_options o = {.f_max_hz = 3000};
    if (ft_floquet_create(&fq, &cell, &o) != FT_OK) {
        ftt_fail("N = %zu: %s", n, ft_errmsg());
        ft_cell_free(&cell);
        return;
    }
    double worst = 0.0, largest = 0.0;
    const double t0 = ftt_now();
    int solves = 0;
    for (int i = 0; i < n_freq; i++) {
        const double f = ftt_logspace(20.0, 3000.0, i, n_freq);
        for (int undamped = 0; undamped < 2; undamped++) {
            ft_bloch_wave w[2], wc[2];
            if (ft_floquet_solve(fq, 2.0 * FTT_PI * f, undamped, w) != FT_OK) {
                ftt_fail("N = %zu at %g Hz: %s", n, f, ft_floquet_errmsg(fq));
                continue;
            }
            solves++;
            ft_floquet_solve(classic, 2.0 * FTT_PI * f, undamped, wc);
            for (size_t k = 0; k < ft_floquet_wave_count(fq); k++) {
                const double want = (double)n * creal(wc[k].mu);
                largest = fmax(largest, fabs(want));
                if (fabs(want) > 1e-9) /* a propagating undamped wave: Re mu is 0 exactly */
                    worst = fmax(worst, fabs(creal(w[k].mu) - want) / fabs(want));
                else
                    CHECK(creal(w[k].mu) == 0.0);
            }
        }
    }
    const double ms = 1e3 * (ftt_now() - t0) / (solves ? solves : 1);
    char what[96];
    snprintf(what, sizeof what, "N = %5zu: Re mu_N / (N Re mu) - 1 (|Re mu_N| up to %.3g)", n,
             largest);
    ftt_le(what, worst, 1e-10);
    printf("  N = %5zu (%7.1f m): %.3f ms per solve\n", n, 0.6 * (double)n, ms);
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

static void bands_400(void)
{
    ft_cell cell = supercell(400);
    ft_bands_request rq;
    ft_bands_request_defaults(&rq);
    rq.f_min = 150.0;
    rq.f_max = 340.0;
    rq.points = 20;
    rq.edge_scan_points = 200;
    ft_bands_plan *p = NULL;
    ft_bands_result r = {0};
    if (ft_bands_plan_create(&p, &cell, &rq) != FT_OK || ft_bands_execute(p, &r) != FT_OK) {
        ftt_fail("bands of 400 supports: %s", p ? ft_bands_errmsg(p) : ft_errmsg());
    } else {
        /* the classic cell's edges of its first stopping band above the first passing band
         * (the band solver's value on the 0.6 m cell, checked there against closed forms) */
        ft_layout cl = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
        ft_cell cc = ftt_cell_or_exit(&uic60, &chain, NULL, &cl);
        ft_bands_plan *pc = NULL;
        ft_bands_result rc = {0};
        rq.edge_scan_points = 0;
        if (ft_bands_plan_create(&pc, &cc, &rq) == FT_OK && ft_bands_execute(pc, &rc) == FT_OK
            && ftt_require("bands of 400 supports", r.n_bands == rc.n_bands && r.n_bands == 3,
                           "three bands, as the classic cell")) {
            ftt_rel("400 supports: lower edge of the stopping band", r.bands[0].f_hi_hz,
                    rc.bands[0].f_hi_hz, 1e-11);
            ftt_rel("400 supports: upper edge of the stopping band", r.bands[1].f_hi_hz,
                    rc.bands[1].f_hi_hz, 1e-11);
            CHECK(r.bands[1].kind == FT_BAND_STOP);
        }
        ft_bands_result_free(&rc);
        ft_bands_plan_destroy(pc);
        ft_cell_free(&cc);
    }
    ft_bands_result_free(&r);
    ft_bands_plan_destroy(p);
    ft_cell_free(&cell);
}

int main(void)
{
    ft_layout cl = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cc = ftt_cell_or_exit(&uic60, &chain, NULL, &cl);
    ft_floquet *classic = NULL;
    const ft_floquet_options o = {.f_max_hz = 3000};
    if (ft_floquet_create(&classic, &cc, &o) != FT_OK)
        return 2;
    const size_t ns[] = {10, 100, 400, 1000, 10000};
    const int nf[] = {60, 60, 60, 30, 8};
    for (int i = 0; i < 5; i++)
        folding(ns[i], nf[i], classic);
    bands_400();
    ft_floquet_destroy(classic);
    ft_cell_free(&cc);
    return ftt_summary("long_supercell");
}
