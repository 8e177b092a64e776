/* tests/reference — reference 4: pinned-pinned frequencies.
 *
 * Euler-Bernoulli: f = n^2 pi / (2 d^2) sqrt(EI/m). Timoshenko (S. P. Timoshenko, Phil. Mag. 41
 * (1921) 744; the simply supported solution w = W sin kx, psi = Psi cos kx, k = n pi / d, put
 * into the two equations of refmath.h): the lower root in omega^2 of
 *     rhoA rhoI w^4 - (kGA rhoI k^2 + rhoA EI k^2 + rhoA kGA) w^2 + kGA EI k^4 = 0,
 * taken as 2c / (b + sqrt(b^2 - 4ac)) (no cancellation). Rayleigh: w^2 = EI k^4/(rhoA + rhoI k^2).
 * At the pinned-pinned frequency of mode n the rail mode sin(n pi x / d) has nodes at every
 * support, so it is an exact Bloch wave of any elastic classic cell: lambda = (-1)^n.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>

static void formula(void)
{
    double worst = 0.0;
    double spans[3] = {0.5, 0.6, 0.7};
    for (int th = 0; th < 3; th++) {
        ref_beam b = ref_uic60((ref_theory)th);
        ft_rail rail = ref_ft_rail(&b);
        for (int s = 0; s < 3; s++)
            for (int n = 1; n <= 4; n++) {
                double want = ref_pp_omega(&b, spans[s], n) / (2 * REF_PI);
                double got = ft_pinned_pinned_hz(&rail, spans[s], n);
                worst = fmax(worst, fabs(got - want) / want);
            }
    }
    /* a closed form evaluated twice (the Timoshenko one through a stable quadratic root) */
    ftt_within("ft_pinned_pinned_hz vs closed forms (EB/R/T, 3 spans, n=1..4)", worst, 1e-12,
               NULL);
    ref_beam bt = ref_uic60(REF_TIMOSHENKO), be = ref_uic60(REF_EB);
    ft_rail rt = ref_ft_rail(&bt), re = ref_ft_rail(&be);
    double ft = ft_pinned_pinned_hz(&rt, 0.6, 1), fe = ft_pinned_pinned_hz(&re, 0.6, 1);
    char buf[96];
    snprintf(buf, sizeof buf, "Timoshenko %.1f Hz, EB %.1f Hz", ft, fe);
    printf("     reference: Timoshenko %.6f Hz, Rayleigh %.6f Hz, EB %.6f Hz\n",
           ref_pp_omega(&bt, 0.6, 1) / (2 * REF_PI),
           ref_pp_omega(&(ref_beam){REF_RAYLEIGH, bt.E, bt.Iy, bt.mass, bt.A, bt.G, bt.kappa, 0},
                        0.6, 1) / (2 * REF_PI),
           ref_pp_omega(&be, 0.6, 1) / (2 * REF_PI));
    /* plausibility from the literature: UIC60 at 0.6 m has its pinned-pinned resonance near
     * 1 kHz (Timoshenko); shear and rotary inertia lower it below the EB value */
    ftt_require("UIC60 0.6 m: Timoshenko pp in 800..1200 Hz, below EB", ft > 800 && ft < 1200 &&
                ft < fe, buf);
}

static void exact_wave_and_edge(ref_theory th)
{
    ref_beam b = ref_uic60(th);
    ft_support sup = ref_ft_classic_support();
    ft_cell cell;
    char buf[200];
    const char *tn = th == REF_EB ? "EB" : th == REF_RAYLEIGH ? "Rayleigh" : "Timoshenko";
    if (ref_ft_classic_cell(&cell, &b, &sup, 0.6) != 0) {
        ftt_require("build classic", 0, tn);
        return;
    }
    double worst_res = 0.0;
    int n_modes = 0;
    for (int n = 1; n <= 3; n++) {
        double omega = ref_pp_omega(&b, 0.6, n);
        if (omega / (2 * REF_PI) > 5000.0)
            break;
        ft_bloch_wave w[2];
        size_t nw = ref_ft_solve_once(&cell, omega, 1, w);
        double target = (n % 2) ? -2.0 : 2.0; /* lambda = -1 (mu = i pi) or +1 (mu = 0) */
        double best = INFINITY;
        for (size_t j = 0; j < nw; j++)
            best = fmin(best, cabs(w[j].z - target));
        worst_res = fmax(worst_res, best);
        n_modes++;
        printf("     %s pp n=%d: %.6f Hz, min |z %+g| = %.3e\n", tn, n, omega / (2 * REF_PI),
               -target, best);
    }
    snprintf(buf, sizeof buf, "%s classic, %d modes below 5 kHz", tn, n_modes);
    /* z = -2 (or +2) exactly at the pinned-pinned frequency. The library's z is good to
     * ~1e-13 and the reference frequency to ~1e-16; 1e-8 leaves room for round-off only
     * (a pinned-pinned formula wrong by 1e-6 relative moves z by ~1e-6 here). */
    ftt_within("exact Bloch wave at pp: |2 cosh mu -/+ 2|", worst_res, 1e-8, buf);

    /* band edge in ft_bands_execute */
    ft_bands_request req = ref_ft_bands_req(10.0, 5000.0, 100);
    ft_bands_plan *plan = NULL;
    ft_bands_result res = {0};
    if (ft_bands_plan_create(&plan, &cell, &req) != FT_OK ||
        ft_bands_execute(plan, &res) != FT_OK) {
        ftt_require("ft_bands_execute", 0, plan ? ft_bands_errmsg(plan) : tn);
        ft_bands_plan_destroy(plan);
        ft_cell_free(&cell);
        return;
    }
    double fpp = ref_pp_omega(&b, 0.6, 1) / (2 * REF_PI);
    double best = INFINITY;
    for (size_t k = 0; k + 1 < res.n_bands; k++)
        best = fmin(best, fabs(res.bands[k].f_hi_hz - fpp) / fpp);
    snprintf(buf, sizeof buf, "%s classic, pp %.6f Hz", tn, fpp);
    /* edges bisected to 1e-12 relative by the library */
    ftt_within("pp (n=1) is a band edge of ft_bands_execute", best, 1e-9, buf);
    if (!(best <= 1e-9))
        for (size_t k = 0; k < res.n_bands; k++)
            printf("     band %zu kind %d %.9g .. %.9g Hz n_prop %d\n", k, (int)res.bands[k].kind,
                   res.bands[k].f_lo_hz, res.bands[k].f_hi_hz, res.bands[k].n_propagating);
    double wl = INFINITY;
    for (size_t j = 0; j < res.n_pinned_pinned; j++)
        if (fabs(res.pinned_pinned[j].span_m - 0.6) < 1e-12 && res.pinned_pinned[j].mode == 1)
            wl = fabs(res.pinned_pinned[j].f_hz - fpp) / fpp;
    ftt_within("bands' pinned-pinned list (0.6 m, n=1) = reference", wl, 1e-12, buf);
    ft_bands_result_free(&res);
    ft_bands_plan_destroy(plan);
    ft_cell_free(&cell);
}

int main(void)
{
    formula();
    exact_wave_and_edge(REF_TIMOSHENKO);
    exact_wave_and_edge(REF_RAYLEIGH);
    exact_wave_and_edge(REF_EB);
    return ftt_summary("pinned_pinned");
}
