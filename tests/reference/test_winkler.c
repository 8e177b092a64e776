/* tests/reference — reference 5: the Winkler (continuous foundation) limit.
 *
 * Continuous beam on a Winkler foundation c per metre (E. Winkler 1867; M. Hetenyi, Beams on
 * Elastic Foundation, 1946), w ~ exp(gamma x):
 *   EB:          EI gamma^4 = m omega^2 - c
 *   Timoshenko:  kGA EI g^4 + (kGA rhoI w^2 + s EI) g^2 + s (rhoI w^2 - kGA) = 0, s = m w^2 - c
 *   Rayleigh:    EI g^4 + rhoI w^2 g^2 - s = 0
 * (derived in refmath.c, and checked there to be the eigenvalues of the span generator).
 *
 * 1. Discrete pads K = c d at spacing d -> 0: mu/d -> gamma. The exact discrete references
 *    converge at order 4 in d for EB (test_ref_self.c: relative differences 3.5e-5 .. 3.2e-11
 *    at 50 Hz for d = 0.3 .. 0.0094 m) and at order 2 for Timoshenko. The library must show
 *    at least order ~2 (the brief), the reference's order, and agree with the discrete
 *    references at every d.
 * 2. The library's continuous layout against the closed forms, to 1e-10.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NLEV 5

static const double C_FOUND = 6.0e7; /* N/m^2, about the UIC60 classic track's static value */

static void discrete_limit(ref_theory th, double f)
{
    ref_beam b = ref_uic60(th);
    ft_rail rail = ref_ft_rail(&b);
    double omega = 2 * REF_PI * f, eta_pad = 0.25;
    cplx c = C_FOUND * CMPLX(1.0, eta_pad);
    cplx g[2];
    ref_winkler_gamma(&b, 0, omega, c, g);
    double err_lib[NLEV], err_ref[NLEV], vs_ref = 0.0;
    const char *tn = th == REF_EB ? "EB" : th == REF_RAYLEIGH ? "Rayleigh" : "Timoshenko";
    int ok = 1;
    for (int lev = 0; lev < NLEV; lev++) {
        double d = 0.6 / (1 << (lev + 1));
        ft_support pad = ref_ft_pad_support(C_FOUND * d, eta_pad, 0.0);
        ft_layout lay = ref_ft_classic_layout(d);
        ft_cell cell;
        if (ref_ft_build(&cell, &rail, &pad, NULL, &lay) != 0) {
            ok = 0;
            break;
        }
        ft_bloch_wave w[2];
        size_t nw = ref_ft_solve_once(&cell, omega, 0, w);
        /* the discrete references: ref 2 (EB) and ref 3 (any theory) */
        cplx zr[2], mur[2];
        ref_ft_tm_z(&cell, &b, omega, 0, zr);
        for (int j = 0; j < 2; j++)
            mur[j] = ref_mu_from_z(zr[j]);
        if (th == REF_EB) {
            cplx EI, u[2];
            ref_beam_props(&b, 0, &EI, NULL, NULL, NULL);
            ref_eb_elastic_u(EI, b.mass, omega, d, C_FOUND * d * CMPLX(1.0, eta_pad), u);
            for (int j = 0; j < 2; j++)
                mur[j] = ref_mu_from_u(u[j]); /* more accurate than via z at small kd */
        }
        ft_cell_free(&cell);
        if (nw != 2) {
            ok = 0;
            break;
        }
        cplx gl[2] = {w[0].mu / d, w[1].mu / d}, gr[2] = {mur[0] / d, mur[1] / d};
        err_lib[lev] = ref_match(gl, g, 2, 0.0, NULL);
        err_ref[lev] = ref_match(gr, g, 2, 0.0, NULL);
        vs_ref = fmax(vs_ref, ref_match(gl, gr, 2, 0.0, NULL));
        printf("     %s %4.0f Hz d=%.5f: |mu/d-gamma|/|gamma| library %.3e reference %.3e\n", tn,
               f, d, err_lib[lev], err_ref[lev]);
    }
    char buf[160];
    if (!ok) {
        ftt_require("discrete Winkler cells build and solve", 0, tn);
        return;
    }
    double pmin = INFINITY, pdev = 0.0;
    for (int lev = 0; lev + 1 < NLEV; lev++) {
        double pl = log2(err_lib[lev] / err_lib[lev + 1]);
        double pr = log2(err_ref[lev] / err_ref[lev + 1]);
        pmin = fmin(pmin, pl);
        /* the asymptotic rate is compared where the discrete-continuous difference is far
         * (>= 1e-8, i.e. the tolerance below) above the library's round-off; the last EB
         * level (difference ~5e-10) measures round-off, not convergence */
        if (err_ref[lev + 1] >= 1e-8)
            pdev = fmax(pdev, fabs(pl - pr));
    }
    snprintf(buf, sizeof buf, "%s %.0f Hz: library min order %.3f, max |p_lib - p_ref| %.3f", tn,
             f, pmin, pdev);
    /* the brief's minimum: ~d^2 (EB converges at order 4, Timoshenko at order 2: the shear
     * lets the slope w' jump at a point spring, the EB rail only w''') */
    ftt_require("discrete -> Winkler: observed order >= 1.9", pmin >= 1.9, buf);
    /* and the library's rate is the exact discrete model's (reference) rate */
    ftt_require("discrete -> Winkler: order = reference order within 0.1", pdev <= 0.1, buf);
    snprintf(buf, sizeof buf, "%s %.0f Hz, d = 0.3 .. 0.019 m", tn, f);
    /* mu ~ 0.03 per period at the finest d: z = 2 + mu^2 + ... leaves mu with relative
     * precision ~ eps/|mu|^2 ~ 1e-13; 1e-8 as in references 2 and 3 */
    ftt_within("discrete Winkler cells: mu vs discrete reference", vs_ref, 1e-8, buf);
}

static void continuous(ref_theory th, int undamped, double period)
{
    ref_beam b = ref_uic60(th);
    ft_rail rail = ref_ft_rail(&b);
    ft_support sup = ref_ft_classic_support();
    ft_spring found = {C_FOUND, 0.3, 2e4};
    ft_layout lay;
    memset(&lay, 0, sizeof lay);
    lay.kind = FT_LAYOUT_CONTINUOUS;
    lay.period = period;
    const char *tn = th == REF_EB ? "EB" : th == REF_RAYLEIGH ? "Rayleigh" : "Timoshenko";
    char buf[200];
    ft_cell cell;
    if (ref_ft_build(&cell, &rail, &sup, &found, &lay) != 0) {
        ftt_require("build continuous layout", 0, tn);
        return;
    }
    double L = period > 0 ? period : 1.0;
    if (period <= 0) {
        snprintf(buf, sizeof buf, "period %g", cell.period);
        ftt_require("continuous: default reference length 1 m", cell.period == 1.0, buf);
    }
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&fq, &cell, &opt) != FT_OK || ft_floquet_wave_count(fq) != 2) {
        snprintf(buf, sizeof buf, "%s: %s", tn, fq ? ft_floquet_errmsg(fq) : "-");
        ftt_require("continuous: floquet plan with 2 waves", 0, buf);
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
        return;
    }
    ref_worst wmu = REF_WORST_INIT, wz = REF_WORST_INIT;
    int invalid = 0;
    ref_sweep sw = ref_sweep_start(fq, 200, undamped);
    while (ref_sweep_next(&sw)) {
        const double f = sw.f, omega = sw.omega;
        const ft_bloch_wave *w = sw.w;
        invalid += (ref_ft_wave_invalid(&w[0]) != NULL) + (ref_ft_wave_invalid(&w[1]) != NULL);
        cplx c = ref_spring(found.stiffness, found.loss_factor, found.damping, omega, undamped);
        cplx g[2];
        ref_winkler_gamma(&b, undamped, omega, c, g);
        cplx zr[2] = {2.0 * ccosh(g[0] * L), 2.0 * ccosh(g[1] * L)};
        cplx zg[2] = {w[0].z, w[1].z};
        int sw;
        ref_worst_add(&wz, ref_match(zg, zr, 2, 1.0, &sw), f, 0);
        for (int j = 0; j < 2; j++) {
            cplx gr = g[sw ? 1 - j : j] * L;
            int prop = fabs(creal(gr)) <= 1e-14 * cabs(gr);
            /* propagating waves: direction from the group velocity, which for the EB beam on
             * a Winkler foundation (omega^2 = (EI k^4 + c)/m) is the phase direction; for
             * Rayleigh and Timoshenko only z is compared there. */
            if (!prop || th == REF_EB) {
                /* mu modulo 2 pi i (Im mu is wrapped into (-pi, pi]), relative to |gamma L| */
                ref_worst_add(&wmu, ref_mu_err(w[j].mu, gr, 0.0), f, j);
            }
        }
    }
    snprintf(buf, sizeof buf, "%s %s: %d failures, %d invalid waves", tn,
             undamped ? "undamped" : "damped", sw.n_fail, invalid);
    ftt_require("continuous: solve succeeds, waves valid", sw.n_fail == 0 && invalid == 0, buf);
    /* closed form vs the library's continuous model: both exact, 1e-10 (brief) */
    snprintf(buf, sizeof buf, "%s %s L=%g, at %.1f Hz wave %d", tn,
             undamped ? "undamped" : "damped", L, wmu.at, wmu.wave);
    ftt_within("continuous Winkler: mu vs closed-form gamma L", wmu.err, 1e-10, buf);
    snprintf(buf, sizeof buf, "%s %s L=%g, at %.1f Hz", tn, undamped ? "undamped" : "damped", L,
             wz.at);
    ftt_within("continuous Winkler: z = 2 cosh(gamma L)", wz.err, 1e-10, buf);
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

int main(void)
{
    discrete_limit(REF_EB, 50.0);
    discrete_limit(REF_EB, 200.0);
    discrete_limit(REF_TIMOSHENKO, 50.0);
    discrete_limit(REF_TIMOSHENKO, 200.0);
    for (int th = 0; th < 3; th++)
        for (int und = 0; und <= 1; und++)
            continuous((ref_theory)th, und, th == REF_TIMOSHENKO && und ? 0.0 : 1.0);
    continuous(REF_TIMOSHENKO, 0, 0.25);
    return ftt_summary("winkler");
}
