/* Invariants of the band solver that hold exactly:
 * 1. the propagation constants do not depend on where the cell is cut (bi-periodic cell cut in
 *    its short and in its long span; two-fastener sleeper cut on either side): 1e-9 relative in
 *    cosh(mu) (both cuts are exact; the difference is round-off amplified by e^{|Re mu|});
 * 2. the undamped model has Re mu = 0 exactly for propagating waves, and a loss factor of 1e-9
 *    everywhere gives decays of order 1e-9 dB/m there (damping to zero removes decay);
 * 3. the classic cell's undamped band structure has an edge at the pinned-pinned frequency
 *    (mu = i pi exactly, whatever the support), found to 1e-10 relative (edge tolerance 1e-12);
 * 4. a continuous Winkler beam (Euler-Bernoulli) starts to pass at the cut-on frequency
 *    sqrt(c/m)/(2 pi), 1e-10 relative. */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;

static void cut_invariance(const ft_layout *layout, const ft_support *s, double cut_a,
                           double cut_b, const char *name)
{
    ft_cell cell;
    if (!ftt_cell_or_fail(&cell, &uic60, s, NULL, layout, name))
        return;
    ft_floquet *fa = NULL, *fb = NULL;
    ft_floquet_options oa = {.f_max_hz = 5000, .force_cut = 1, .cut_x = cut_a};
    ft_floquet_options ob = {.f_max_hz = 5000, .force_cut = 1, .cut_x = cut_b};
    if (ft_floquet_create(&fa, &cell, &oa) != FT_OK || ft_floquet_create(&fb, &cell, &ob) != FT_OK) {
        ftt_fail("%s: create", name);
    } else {
        for (double f = 20.0; f < 5000.0; f *= 1.13) {
            ft_bloch_wave wa[2], wb[2];
            if (ft_floquet_solve(fa, 2 * M_PI * f, 0, wa) != FT_OK
                || ft_floquet_solve(fb, 2 * M_PI * f, 0, wb) != FT_OK) {
                ftt_fail("%s: solve at %g Hz", name, f);
                continue;
            }
            for (size_t k = 0; k < ft_floquet_wave_count(fa); k++) {
                const double scale = cabs(wa[k].z) + 2.0;
                ftt_rel(name, cabs(wa[k].z - wb[k].z) / scale + 1.0, 1.0, 1e-9);
            }
        }
    }
    ft_floquet_destroy(fa);
    ft_floquet_destroy(fb);
    ft_cell_free(&cell);
}

int main(void)
{
    /* 1. cut position */
    ft_layout bi = {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.5, 0.7}};
    cut_invariance(&bi, &chain, 0.25, 0.85, "bi-periodic: cut in short vs long span");
    cut_invariance(&bi, &chain, 0.1, 1.1, "bi-periodic: two cuts in the long span");
    ft_support df = chain;
    df.sleeper_pitch_inertia = 4.0;
    df.sleeper_mass = 200.0;
    ft_layout dfl = {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65, .fastener_gap = 0.25};
    cut_invariance(&dfl, &df, 0.2, 0.45, "double-fastener: cut either side");

    /* 2. damping to zero */
    ft_cell cell;
    ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_rail light = uic60;
    light.loss_factor = 1e-9;
    ft_support lchain = chain;
    lchain.pad.loss_factor = 1e-9;
    lchain.ballast.loss_factor = 1e-9;
    ft_cell_build(&cell, &light, &lchain, NULL, &classic, NULL, 0);
    ft_floquet *fq = NULL;
    ft_floquet_create(&fq, &cell, NULL);
    int seen = 0;
    for (double f = 200.0; f < 900.0; f += 50.0) {
        ft_bloch_wave w[2], wd[2];
        ft_floquet_solve(fq, 2 * M_PI * f, 1, w);
        ft_floquet_solve(fq, 2 * M_PI * f, 0, wd);
        if (!w[0].propagating)
            continue;
        seen++;
        ftt_expect(creal(w[0].mu) == 0.0, "undamped propagating wave has Re mu = %g",
                   creal(w[0].mu));
        const double db = -20.0 / log(10.0) * creal(wd[0].mu) / 0.6;
        ftt_expect(db >= 0.0 && db < 1e-6, "decay with loss 1e-9 at %g Hz: %g dB/m", f, db);
        ftt_rel("phase with vanishing damping", cimag(wd[0].mu), cimag(w[0].mu), 1e-6);
    }
    ftt_expect(seen >= 5, "expected a passing band between 200 and 900 Hz (%d points)", seen);
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);

    /* 3. pinned-pinned band edge */
    ft_cell_build(&cell, &uic60, &chain, NULL, &classic, NULL, 0);
    ft_bands_plan *plan = NULL;
    ft_bands_request req = {.f_min = 10, .f_max = 3000, .f_step = 10};
    ft_bands_result res;
    if (ft_bands_plan_create(&plan, &cell, &req) != FT_OK || ft_bands_execute(plan, &res) != FT_OK) {
        ftt_fail("bands: %s", ft_bands_errmsg(plan));
    } else {
        const double fpp = ft_pinned_pinned_hz(&uic60, 0.6, 1);
        double best = INFINITY;
        for (size_t i = 0; i + 1 < res.n_bands; i++)
            if (fabs(res.bands[i].f_hi_hz - fpp) < fabs(best - fpp))
                best = res.bands[i].f_hi_hz;
        ftt_rel("band edge at the pinned-pinned frequency", best, fpp, 1e-10);
        ftt_expect(fpp > 800.0 && fpp < 1100.0,
                   "UIC60 pinned-pinned at 0.6 m should be about 1 kHz: %g", fpp);
        ft_bands_result_free(&res);
    }
    ft_bands_plan_destroy(plan);
    ft_cell_free(&cell);

    /* 4. Winkler cut-on */
    ft_rail eb = uic60;
    eb.beam = FT_BEAM_EULER_BERNOULLI;
    ft_spring fnd = {.stiffness = 1e8, .loss_factor = 0.1};
    ft_layout cont = {.kind = FT_LAYOUT_CONTINUOUS, .period = 1.0};
    if (ft_cell_build(&cell, &eb, NULL, &fnd, &cont, NULL, 0) != FT_OK) {
        ftt_fail("continuous cell");
    } else {
        ft_bands_request r2 = {.f_min = 10, .f_max = 500, .f_step = 5};
        if (ft_bands_plan_create(&plan, &cell, &r2) != FT_OK || ft_bands_execute(plan, &res) != FT_OK) {
            ftt_fail("continuous bands: %s", ft_bands_errmsg(plan));
        } else {
            if (res.n_bands != 2 || res.bands[0].kind != FT_BAND_STOP) {
                ftt_fail("continuous: expected stop then pass, got %zu bands", res.n_bands);
            } else {
                ftt_rel("Winkler cut-on", res.bands[1].f_lo_hz, sqrt(1e8 / 60.0) / (2 * M_PI),
                        1e-10);
            }
            ft_bands_result_free(&res);
        }
        ft_bands_plan_destroy(plan);
        ft_cell_free(&cell);
    }
    return ftt_summary("bands invariants");
}
