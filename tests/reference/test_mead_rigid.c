/* tests/reference — reference 1: Euler-Bernoulli rail on rigid simple supports.
 *
 * Source: D. J. Mead, "Free wave propagation in periodically supported, infinite beams",
 * J. Sound Vib. 11 (1970) 181-197, and Mead, "Wave propagation and natural modes in periodic
 * systems: I. Mono-coupled systems", J. Sound Vib. 40 (1975) 1-18. Re-derived here (see
 * refmath.c, and test_ref_self.c which checks it as the K -> infinity limit of the point-spring
 * formula): with k^4 = m omega^2 / EI and the bay between two pins,
 *     cosh mu = (sin kd cosh kd - sinh kd cos kd) / (sin kd - sinh kd).
 * The cell is mono-coupled: one wave. Band edges (mu = 0 or i pi) are the bay's pinned-pinned
 * (kd = n pi) and clamped-clamped (cos kd cosh kd = 1) frequencies, omega = (l/d)^2 sqrt(EI/m);
 * propagation band n runs from pinned-pinned n to clamped-clamped n.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Direction rule (test_ref_self.c checks it against limiting absorption): an undamped
 * propagating wave with cos(phi) = c(omega) carries energy to +x iff sign(sin phi) =
 * sign(dc/d omega). Returns +1 / -1 for the sign Im mu must have, 0 if too close to an edge. */
static int expected_sign(cplx EI, double m, double d, double omega)
{
    double h = 1e-6 * omega;
    double cp = creal(ref_mead_rigid_cosh(EI, m, omega + h, d));
    double cm = creal(ref_mead_rigid_cosh(EI, m, omega - h, d));
    double c = creal(ref_mead_rigid_cosh(EI, m, omega, d));
    if (fabs(c) > 0.999)
        return 0;
    return cp - cm > 0 ? 1 : -1;
}

static void sweep(int undamped)
{
    ref_beam eb = ref_uic60(REF_EB);
    ft_support rigid = ref_ft_rigid_support();
    ft_cell cell;
    if (ref_ft_classic_cell(&cell, &eb, &rigid, 0.6) != 0) {
        ftt_require("build rigid classic cell", 0, NULL);
        return;
    }
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&fq, &cell, &opt) != FT_OK) {
        ftt_require("ft_floquet_create (rigid)", 0, fq ? ft_floquet_errmsg(fq) : NULL);
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
        return;
    }
    size_t nw = ft_floquet_wave_count(fq);
    ftt_require("rigid supports: one wave (mono-coupled)", nw == 1, NULL);
    if (nw < 1 || nw > 2) {
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
        return;
    }
    cplx EI;
    ref_beam_props(&eb, undamped, &EI, NULL, NULL, NULL);
    ref_worst wre = REF_WORST_INIT, wim = REF_WORST_INIT, wz = REF_WORST_INIT, wmu = REF_WORST_INIT;
    int n_sign = 0, bad_sign = 0, bad_flag = 0, invalid = 0;
    const char *why = NULL;
    ref_sweep sw = ref_sweep_start(fq, 200, undamped);
    while (ref_sweep_next(&sw)) {
        const double f = sw.f, omega = sw.omega;
        const ft_bloch_wave *w = sw.w;
        const char *inv = ref_ft_wave_invalid(&w[0]);
        if (inv) {
            if (invalid < 3)
                printf("     %.2f Hz: mu = %.17g %+.17g i (%s)\n", f, creal(w[0].mu),
                       cimag(w[0].mu), inv);
            invalid++;
            why = inv;
        }
        cplx c = ref_mead_rigid_cosh(EI, eb.mass, omega, 0.6);
        cplx mu = ref_mu_from_u(c - 1.0);
        cplx got = w[0].mu;
        ref_worst_add(&wz, ref_relerr_floor(w[0].z, 2.0 * c, 1.0), f, 0);
        if (!undamped) {
            ref_worst_add(&wmu, ref_mu_err(got, mu, 1e-3), f, 0);
            continue;
        }
        int propagating = fabs(creal(c)) < 1.0;
        if (propagating) {
            /* Re mu must vanish; |Im mu| = acos c */
            ref_worst_add(&wre, fabs(creal(got)), f, 0);
            ref_worst_add(&wim, fabs(fabs(cimag(got)) - fabs(cimag(mu))) / fabs(cimag(mu)), f, 0);
            int s = expected_sign(EI, eb.mass, 0.6, omega);
            if (s) {
                n_sign++;
                if ((cimag(got) > 0 ? 1 : -1) != s)
                    bad_sign++;
            }
        } else {
            ref_worst_add(&wmu, ref_mu_err(got, mu, 1e-3), f, 0);
        }
        if (w[0].propagating != propagating && fabs(fabs(creal(c)) - 1.0) > 1e-6)
            bad_flag++;
    }
    char buf[160];
    const char *tag = undamped ? "undamped" : "damped eta 0.02";
    snprintf(buf, sizeof buf, "%s: %d solve failures", tag, sw.n_fail);
    ftt_require("ft_floquet_solve succeeds at 200 frequencies", sw.n_fail == 0, buf);
    snprintf(buf, sizeof buf, "%s: %d invalid (%s)", tag, invalid, why ? why : "-");
    ftt_require("waves valid: Re mu <= 0, Im in (-pi, pi], z = 2cosh mu", invalid == 0, buf);
    /* Both sides are exact (closed form vs exact span stiffness): only round-off differs,
     * ~1e-13 for kd <= 6. 1e-8 relative is the brief's tolerance; a wrong inertia, a lost
     * loss factor or a wrong branch is >= 1e-3. z is compared relative to max(|z|, 1): near
     * z = 0 an absolute 1e-8 in z is a relative 1e-8 in mu since |dz/dmu| = |2 sinh mu| ~ 2. */
    snprintf(buf, sizeof buf, "%s, at %.1f Hz", tag, wz.at);
    ftt_within("Mead rigid: z = 2 cosh mu", wz.err, 1e-8, buf);
    snprintf(buf, sizeof buf, "%s, at %.1f Hz", tag, wmu.at);
    ftt_within(undamped ? "Mead rigid: mu in stop bands (relative)" : "Mead rigid: mu (relative)",
               wmu.err, 1e-8, buf);
    if (undamped) {
        snprintf(buf, sizeof buf, "at %.1f Hz", wre.at);
        /* |lambda| = 1 to round-off in a passing band: |Re mu| ~ 1e-15 expected */
        ftt_within("Mead rigid: |Re mu| in passing bands (absolute)", wre.err, 1e-9, buf);
        snprintf(buf, sizeof buf, "at %.1f Hz", wim.at);
        ftt_within("Mead rigid: |Im mu| in passing bands (relative)", wim.err, 1e-8, buf);
        snprintf(buf, sizeof buf, "%d of %d passing-band points carry energy towards -x",
                 bad_sign, n_sign);
        ftt_require("Mead rigid: propagating wave carries energy towards +x",
                    bad_sign == 0 && n_sign > 10, buf);
        snprintf(buf, sizeof buf, "%d points with a wrong propagating flag", bad_flag);
        ftt_require("Mead rigid: propagating flag = |cosh mu| < 1", bad_flag == 0, buf);
    }
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

static int edges_check(double d, double f_max)
{
    ref_beam eb = ref_uic60(REF_EB);
    double EI = eb.E * eb.Iy, m = eb.mass;
    ft_support rigid = ref_ft_rigid_support();
    ft_cell cell;
    char buf[200];
    if (ref_ft_classic_cell(&cell, &eb, &rigid, d) != 0)
        return -1;
    ft_bands_request req = ref_ft_bands_req(10.0, f_max, 200);
    ft_bands_plan *plan = NULL;
    ft_bands_result res = {0};
    if (ft_bands_plan_create(&plan, &cell, &req) != FT_OK || ft_bands_execute(plan, &res) != FT_OK) {
        snprintf(buf, sizeof buf, "d = %g: %s", d, plan ? ft_bands_errmsg(plan) : "plan failed");
        ftt_require("ft_bands_execute (rigid)", 0, buf);
        ft_bands_plan_destroy(plan);
        ft_cell_free(&cell);
        return -1;
    }
    /* Expected edges: pp_1 < cc_1 < pp_2 < cc_2 < ... within (10, f_max). */
    double edges[64];
    int ne = 0;
    for (int n = 1; n < 30 && ne < 62; n++) {
        double pp = pow(n * REF_PI / d, 2) * sqrt(EI / m) / (2 * REF_PI);
        double cc = pow(ref_clamped_root(n) / d, 2) * sqrt(EI / m) / (2 * REF_PI);
        if (pp < f_max)
            edges[ne++] = pp;
        if (cc < f_max)
            edges[ne++] = cc;
    }
    int nb = ne + 1; /* stop, pass, stop, ... */
    int ok_struct = (int)res.n_bands == nb;
    double worst = 0.0;
    int kinds_ok = 1, nprop_ok = 1;
    if (ok_struct) {
        for (int b = 0; b < nb; b++) {
            const ft_band *band = &res.bands[b];
            ft_band_kind want = (b % 2) ? FT_BAND_PASS : FT_BAND_STOP;
            if (band->kind != want)
                kinds_ok = 0;
            if (band->n_propagating != (b % 2 ? 1 : 0))
                nprop_ok = 0;
            double lo = b == 0 ? 10.0 : edges[b - 1], hi = b == nb - 1 ? f_max : edges[b];
            double elo = fabs(band->f_lo_hz - lo) / lo, ehi = fabs(band->f_hi_hz - hi) / hi;
            if (elo > 1e-13 || ehi > 1e-13)
                printf("     d = %g band %d: %.12g .. %.12g Hz, reference %.12g .. %.12g "
                       "(rel. %.2e, %.2e)\n", d, b, band->f_lo_hz, band->f_hi_hz, lo, hi, elo, ehi);
            worst = fmax(worst, fmax(elo, ehi));
        }
    }
    snprintf(buf, sizeof buf, "d = %g m, 10..%g Hz: %zu bands, expected %d", d, f_max,
             res.n_bands, nb);
    ftt_require("rigid: band count = pinned-pinned/clamped-clamped edges + 1", ok_struct, buf);
    if (!ok_struct)
        for (size_t b = 0; b < res.n_bands; b++)
            printf("     band %zu kind %d  %.9g .. %.9g Hz  n_prop %d\n", b,
                   (int)res.bands[b].kind, res.bands[b].f_lo_hz, res.bands[b].f_hi_hz,
                   res.bands[b].n_propagating);
    if (ok_struct) {
        snprintf(buf, sizeof buf, "d = %g m", d);
        ftt_require("rigid: bands alternate stop/pass starting with stop", kinds_ok, buf);
        ftt_require("rigid: n_propagating 0 in stop, 1 in pass", nprop_ok, buf);
        /* edges bisected to 1e-12 by the library; the reference roots are exact to ~1e-16 */
        ftt_within("rigid: band edges = pp (n pi) and cc (cos l cosh l = 1)", worst, 1e-9, buf);
    }
    /* the library's z exactly at the reference edges and just beside them: z = +-2 there */
    {
        ft_floquet *fq = NULL;
        ft_floquet_options opt = ref_ft_opts(f_max);
        double wz = 0.0, at = 0.0;
        static const double offs[5] = {0.0, 1e-9, -1e-9, 1e-6, -1e-6};
        if (ft_floquet_create(&fq, &cell, &opt) == FT_OK) {
            for (int e = 0; e < ne; e++)
                for (int k = 0; k < 5; k++) {
                    double f = edges[e] * (1 + offs[k]), omega = 2 * REF_PI * f;
                    ft_bloch_wave w[2];
                    double err = NAN;
                    if (ft_floquet_solve(fq, omega, 1, w) == FT_OK)
                        err = ref_relerr_floor(w[0].z,
                                               2.0 * ref_mead_rigid_cosh(EI, m, omega, d), 1.0);
                    if (!(err <= 1e-8))
                        printf("     d = %g edge %d at %.12g Hz (%+.0e): library z = %.12g, "
                               "reference %.12g\n", d, e, f, offs[k], creal(w[0].z),
                               creal(2.0 * ref_mead_rigid_cosh(EI, m, omega, d)));
                    if (!(err <= wz)) {
                        wz = err;
                        at = f;
                    }
                }
        } else {
            wz = NAN;
        }
        ft_floquet_destroy(fq);
        snprintf(buf, sizeof buf, "d = %g m, at %.9g Hz", d, at);
        /* same tolerance as the sweep: nothing singular happens to the waves at an edge */
        ftt_within("rigid: z at the band edges and 1e-9, 1e-6 beside them", wz, 1e-8, buf);
    }
    /* pinned-pinned list: the EB value for this span */
    double wpp = 0.0;
    int npp = 0;
    for (size_t j = 0; j < res.n_pinned_pinned; j++) {
        const ft_pinned_pinned *p = &res.pinned_pinned[j];
        if (fabs(p->span_m - d) > 1e-12 * d || p->mode < 1)
            continue;
        double want = p->mode * p->mode * REF_PI / (2 * d * d) * sqrt(EI / m);
        wpp = fmax(wpp, fabs(p->f_hz - want) / want);
        npp++;
    }
    snprintf(buf, sizeof buf, "d = %g m, %d entries", d, npp);
    ftt_within("rigid: bands' pinned-pinned list = n^2 pi/(2 d^2) sqrt(EI/m)", npp ? wpp : NAN,
               1e-12, buf);
    ft_bands_result_free(&res);
    ft_bands_plan_destroy(plan);
    ft_cell_free(&cell);
    return 0;
}

int main(void)
{
    sweep(1);
    sweep(0);
    edges_check(0.6, 20000.0);
    edges_check(1.2, 5000.0);
    return ftt_summary("mead_rigid");
}
