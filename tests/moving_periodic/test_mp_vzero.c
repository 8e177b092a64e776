/* tests/moving_periodic — test (1): as V -> 0 the load-point response equals the stationary
 * receptance of the infinite periodic track (ft_receptance_eval) times F.
 *
 * Classic UIC60 track (mptest.h), Euler-Bernoulli, Rayleigh and Timoshenko rails; the load
 * above a support and at mid-span; f = 0, 50 and 300 Hz. The moving-load result is the exact
 * load-point amplitude (x_exact: no truncation of the comb), rel_tol 1e-10.
 *
 * Tolerances:
 * - V = 0 exactly: 1e-8. The quadrature is asked for 1e-10 of |W_0| and the lattice sums are
 *   good to ~1e-11 (test_mp_internal); ft_receptance_eval is exact to round-off at f > 0. At
 *   f = 0 the reference is the Richardson extrapolation (4 a(0.1 Hz) - a(0.2 Hz)) / 3 of the
 *   receptance (error O(f^4) ~ 1e-14): ft_receptance_eval at omega = 0 itself is 3-5 % off
 *   and drifts below ~1e-3 Hz (a finding reported separately), so it is not used there.
 * - V = 1e-3 m/s: 1e-6 (the brief's figure). The deviation from the stationary receptance is
 *   physical, not numerical: O(V^2) at mid-span and for Euler-Bernoulli rails, but O(|V|) with
 *   the load exactly over a support of a Timoshenko rail (the shear-flexible rail's 1/k^2
 *   short-wave tail couples the load to the support under it at the ground frequencies
 *   Omega + k V, which grow without bound); measured 7.4e-7 at 300 Hz, 4e-8 at 0 and 50 Hz.
 * - The scaling is checked: the deviation doubles when V doubles above a support of a
 *   Timoshenko rail (ratio 2 within 2 %), and quadruples at mid-span (ratio 4 within 5 %), at
 *   V = 1e-2 and 2e-2 m/s where it stands well above the numerical error.
 * - A cell with every second sleeper hanging (ft_support.hanging): V = 0 against the receptance
 *   at 50 and 300 Hz, 1e-8 (measured 2e-13; before the periodic solver honoured the flag it
 *   failed by O(1)).
 * - The comb synthesis a(t = 0) from N = 32 harmonics differs from the exact value by the
 *   truncated harmonics: checked against 4 N max(|W_N|, |W_-N|) (harmonics decay like n^-2
 *   for Timoshenko, n^-4 for Euler-Bernoulli, so their tail sum is below ~2 N |W_N|).
 */
#include "mptest.h"

#include "floqtrack/receptance.h"

static double complex receptance(const ft_cell *c, double x, double f_hz)
{
    ft_receptance_plan *rp = NULL;
    if (ft_receptance_plan_create(&rp, c, &x, 1, &x, 1, 2000.0) != FT_OK) {
        fprintf(stderr, "receptance plan failed\n");
        exit(2);
    }
    double complex a;
    if (ft_receptance_eval(rp, 2.0 * FTT_PI * f_hz, 0, &a) != FT_OK) {
        fprintf(stderr, "receptance eval failed\n");
        exit(2);
    }
    ft_receptance_plan_destroy(rp);
    return a;
}

static double complex receptance_static(const ft_cell *c, double x)
{
    return (4.0 * receptance(c, x, 0.1) - receptance(c, x, 0.2)) / 3.0;
}

/* A plan at V = 0 for the frequencies fr, force F, exact amplitudes at the two positions xs,
 * quadrature tolerance 1e-10, 32 comb harmonics. */
static ft_moving_periodic_plan *vzero_plan(const ft_cell *c, const double *fr, size_t nf,
                                           const double xs[2], double F)
{
    const double V0 = 0.0;
    ft_moving_periodic_request rq = mpt_request(&V0, 1, fr, nf);
    rq.force_n = F;
    rq.rel_tol = 1e-10;
    rq.n_harmonics = 32;
    rq.x_exact_m = xs;
    rq.n_exact = 2;
    return mpt_plan(c, &rq);
}

int main(void)
{
    static const char *const beams[] = {"euler-bernoulli", "rayleigh", "timoshenko"};
    const double F = 1e4;
    const double fr[3] = {0.0, 50.0, 300.0};
    const ft_support s = mpt_support();
    for (int b = 0; b < 3; b++) {
        ft_cell c = mpt_cell((ft_beam_theory)b, &s, FT_LAYOUT_CLASSIC);
        const double xs[2] = {0.0, 0.3}; /* above the support, mid-span */
        ft_moving_periodic_plan *p = vzero_plan(&c, fr, 3, xs, F);
        for (int j = 0; j < 3; j++) {
            double complex ref[2];
            for (int i = 0; i < 2; i++)
                ref[i] = F * (fr[j] == 0.0 ? receptance_static(&c, xs[i]) : receptance(&c, xs[i], fr[j]));
            double complex W[65], hist[128], ex0[2], ex[2];
            ft_moving_periodic_point pt;
            mpt_eval(p, 0.0, fr[j], W, hist, ex0, &pt);
            ftt_check(pt.converged, "%s f %g V 0: quadrature converged (est. %.2g of |W0|)",
                      beams[b], fr[j], pt.quad_error_m / pt.abs_mean_m);
            for (int i = 0; i < 2; i++) {
                char what[128];
                snprintf(what, sizeof what, "%s f %g Hz V = 0, %s vs F * receptance", beams[b],
                         fr[j], i == 0 ? "support" : "mid-span");
                ftt_close_c(what, ex0[i], ref[i], 1e-8, 0.0);
            }
            /* the comb synthesis at t = 0 (load above the support) */
            const double bound = 4.0 * 32.0 * fmax(cabs(W[0]), cabs(W[64]));
            char what[160];
            snprintf(what, sizeof what, "%s f %g Hz: |comb(N = 32) - exact| above the support",
                     beams[b], fr[j]);
            ftt_le(what, cabs(hist[0] - ex0[0]), bound);

            mpt_eval(p, 1e-3, fr[j], W, NULL, ex, &pt);
            for (int i = 0; i < 2; i++) {
                snprintf(what, sizeof what, "%s f %g Hz V = 1e-3 m/s, %s vs F * receptance",
                         beams[b], fr[j], i == 0 ? "support" : "mid-span");
                ftt_close_c(what, ex[i], ref[i], 1e-6, 0.0);
            }
            if (b == 2 && j == 2) {
                /* scaling of the deviation with V */
                double complex e1[2], e2[2];
                mpt_eval(p, 1e-2, fr[j], W, NULL, e1, &pt);
                mpt_eval(p, 2e-2, fr[j], W, NULL, e2, &pt);
                const double rs = cabs(e2[0] - ex0[0]) / cabs(e1[0] - ex0[0]);
                const double rm = cabs(e2[1] - ex0[1]) / cabs(e1[1] - ex0[1]);
                printf("     deviation at V = 1e-2 m/s: support %.3g, mid-span %.3g (relative)\n",
                       cabs(e1[0] - ex0[0]) / cabs(ex0[0]), cabs(e1[1] - ex0[1]) / cabs(ex0[1]));
                ftt_check(fabs(rs - 2.0) <= 0.04,
                          "timoshenko 300 Hz: support deviation is linear in V (ratio %.4f, "
                          "want 2 +- 0.04)", rs);
                ftt_check(fabs(rm - 4.0) <= 0.2,
                          "timoshenko 300 Hz: mid-span deviation is quadratic in V (ratio %.4f, "
                          "want 4 +- 0.2)", rm);
            }
        }
        ft_moving_periodic_plan_destroy(p);
        ft_cell_free(&c);
    }
    /* every second sleeper hanging (ft_support.hanging: no ballast under it), Timoshenko rail,
     * a 1.2 m cell of two supports: V = 0 against the receptance, which models the hanging
     * sleeper the same way (1e-8 as above); f > 0 only (at f = 0 the hanging sleeper carries
     * nothing and the track is static on every second support) */
    {
        ft_support hs = s;
        hs.hanging = 1;
        ft_custom_support cs[2] = {{0.0, s}, {0.6, hs}};
        const ft_layout lay = {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2,
                               .custom = cs};
        const ft_rail rail = ftt_uic60(FT_BEAM_TIMOSHENKO);
        ft_cell c;
        char err[256];
        if (ft_cell_build(&c, &rail, &s, NULL, &lay, err, sizeof err) != FT_OK) {
            fprintf(stderr, "cell: %s\n", err);
            return 2;
        }
        const double xs[2] = {0.0, 0.6}; /* above the intact and above the hanging sleeper */
        const double fh[2] = {50.0, 300.0};
        ft_moving_periodic_plan *p = vzero_plan(&c, fh, 2, xs, F);
        for (int j = 0; j < 2; j++) {
            double complex W[65], ex0[2];
            ft_moving_periodic_point pt;
            mpt_eval(p, 0.0, fh[j], W, NULL, ex0, &pt);
            for (int i = 0; i < 2; i++) {
                char what[128];
                snprintf(what, sizeof what, "hanging every second sleeper, f %g Hz V = 0, %s",
                         fh[j], i == 0 ? "intact support" : "hanging support");
                ftt_close_c(what, ex0[i], F * receptance(&c, xs[i], fh[j]), 1e-8, 0.0);
            }
        }
        ft_moving_periodic_plan_destroy(p);
        ft_cell_free(&c);
    }
    return ftt_summary("test_mp_vzero");
}
