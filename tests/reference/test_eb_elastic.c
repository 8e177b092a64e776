/* tests/reference — reference 2: Euler-Bernoulli rail on elastic point supports.
 *
 * Source: the receptance (flexibility) method for a beam on periodic point springs, e.g.
 * D. J. Mead, J. Sound Vib. 11 (1970) 181-197, and S. L. Grassie et al., J. Mech. Eng. Sci. 24
 * (1982) 77-90 for the track chain. Re-derived in refmath.c: the Bloch wave is the response of
 * the free beam to the support forces -K w_n lambda^n; summing the point-force Green's function
 * g(x) = -(e^{-k|x|} + i e^{-ik|x|}) / (4 EI k^3) over the lattice gives
 *     4 EI k^3 / K = sinh kd / (cosh kd - c) - sin kd / (cos kd - c),   c = cosh mu,
 * a quadratic in c, solved stably (in u = c - 1 for small kd). K(omega) = kp (kb - w^2 Ms) /
 * (kp + kb - w^2 Ms) for pad - sleeper - ballast, K = kp (1 + i eta) + i omega c for a pad.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>

/* sign(sin phi) = sign(dc/d omega) for +x energy (see test_ref_self.c). */
static int expected_sign(cplx EI, double m, double d, const ft_support *s, double omega,
                         cplx u_here)
{
    double h = 1e-6 * omega;
    cplx up[2], dn[2];
    ref_eb_elastic_u(EI, m, omega + h, d, ref_ft_K(s, omega + h, 1), up);
    ref_eb_elastic_u(EI, m, omega - h, d, ref_ft_K(s, omega - h, 1), dn);
    int j = cabs(up[0] - u_here) < cabs(up[1] - u_here) ? 0 : 1;
    int k = cabs(dn[0] - u_here) < cabs(dn[1] - u_here) ? 0 : 1;
    double c = creal(1.0 + u_here);
    if (fabs(c) > 0.999)
        return 0;
    return creal(up[j] - dn[k]) > 0 ? 1 : -1;
}

static void sweep(const char *label, const ft_support *sup, int undamped, double d)
{
    ref_beam eb = ref_uic60(REF_EB);
    ft_cell cell;
    char buf[200];
    if (ref_ft_classic_cell(&cell, &eb, sup, d) != 0) {
        ftt_require("build classic cell", 0, label);
        return;
    }
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&fq, &cell, &opt) != FT_OK || ft_floquet_wave_count(fq) != 2) {
        ftt_require("ft_floquet_create, 2 waves", 0, label);
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
        return;
    }
    cplx EI;
    ref_beam_props(&eb, undamped, &EI, NULL, NULL, NULL);
    ref_worst wz = REF_WORST_INIT, wmu = REF_WORST_INIT,
              wre = REF_WORST_INIT, wim = REF_WORST_INIT, wK = REF_WORST_INIT;
    int invalid = 0, unsorted = 0, n_sign = 0, bad_sign = 0;
    const char *why = NULL;
    ref_sweep sw = ref_sweep_start(fq, 200, undamped);
    while (ref_sweep_next(&sw)) {
        const double f = sw.f, omega = sw.omega;
        const ft_bloch_wave *w = sw.w;
        for (int j = 0; j < 2; j++) {
            const char *inv = ref_ft_wave_invalid(&w[j]);
            if (inv) {
                invalid++;
                why = inv;
            }
        }
        if (fabs(creal(w[0].mu)) > fabs(creal(w[1].mu)) * (1 + 1e-12) + 1e-14)
            unsorted++;
        cplx K = ref_ft_K(sup, omega, undamped);
        if (!undamped)
            ref_worst_add(&wK, ref_relerr(ft_support_point_stiffness(sup, omega), K), f, 0);
        cplx u[2];
        ref_eb_elastic_u(EI, eb.mass, omega, d, K, u);
        cplx zr[2] = {2.0 + 2.0 * u[0], 2.0 + 2.0 * u[1]};
        cplx zg[2] = {w[0].z, w[1].z};
        int sw;
        /* relative to max(|z|, 1), see test_mead_rigid.c */
        ref_worst_add(&wz, ref_match(zg, zr, 2, 1.0, &sw), f, 0);
        for (int j = 0; j < 2; j++) {
            cplx ur = u[sw ? 1 - j : j];
            cplx mur = ref_mu_from_u(ur);
            cplx mug = w[j].mu;
            double cr = creal(1.0 + ur);
            int prop = undamped && fabs(cimag(ur)) <= 1e-12 * (1 + fabs(creal(ur))) &&
                       fabs(cr) < 1.0;
            if (prop) {
                ref_worst_add(&wre, fabs(creal(mug)), f, j);
                ref_worst_add(&wim, fabs(fabs(cimag(mug)) - fabs(cimag(mur))) / fabs(cimag(mur)),
                              f, j);
                int s = expected_sign(EI, eb.mass, d, sup, omega, ur);
                if (s) {
                    n_sign++;
                    if ((cimag(mug) > 0 ? 1 : -1) != s)
                        bad_sign++;
                }
            } else if (ref_db_per_m(mur, d) > 0.01) {
                /* mu itself where the decay exceeds 0.01 dB/m (the branch is unambiguous) */
                ref_worst_add(&wmu, ref_mu_err(mug, mur, 1e-3), f, j);
            }
        }
    }
    snprintf(buf, sizeof buf, "%s: %d failures", label, sw.n_fail);
    ftt_require("ft_floquet_solve succeeds at 200 frequencies", sw.n_fail == 0, buf);
    snprintf(buf, sizeof buf, "%s: %d invalid (%s)", label, invalid, why ? why : "-");
    ftt_require("waves valid: Re mu <= 0, Im in (-pi, pi], z = 2cosh mu", invalid == 0, buf);
    snprintf(buf, sizeof buf, "%s: %d frequencies out of order", label, unsorted);
    ftt_require("waves sorted least attenuated first", unsorted == 0, buf);
    if (!undamped) {
        snprintf(buf, sizeof buf, "%s, at %.1f Hz", label, wK.at);
        /* the same rational formula evaluated twice: round-off only */
        ftt_within("ft_support_point_stiffness = kp(kb-w2Ms)/(kp+kb-w2Ms)", wK.err, 1e-13, buf);
    }
    /* Exact closed form vs the library's exact span stiffness: round-off only (~1e-13);
     * 1e-8 relative is the brief's tolerance. */
    snprintf(buf, sizeof buf, "%s, at %.1f Hz", label, wz.at);
    ftt_within("EB elastic: z of both waves", wz.err, 1e-8, buf);
    snprintf(buf, sizeof buf, "%s, at %.1f Hz wave %d", label, wmu.at, wmu.wave);
    ftt_within("EB elastic: mu where decay > 0.01 dB/m", wmu.err, 1e-8, buf);
    if (undamped) {
        snprintf(buf, sizeof buf, "%s, at %.1f Hz", label, wre.at);
        ftt_within("EB elastic: |Re mu| of propagating waves (absolute)", wre.err, 1e-9, buf);
        snprintf(buf, sizeof buf, "%s, at %.1f Hz", label, wim.at);
        ftt_within("EB elastic: |Im mu| of propagating waves", wim.err, 1e-8, buf);
        snprintf(buf, sizeof buf, "%s: %d of %d points carry energy towards -x", label, bad_sign,
                 n_sign);
        ftt_require("EB elastic: propagating waves carry energy towards +x", bad_sign == 0, buf);
    }
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

int main(void)
{
    ft_support classic = ref_ft_classic_support();
    ft_support pad = ref_ft_pad_support(100e6, 0.2, 5e4); /* with viscous damping */
    sweep("pad-sleeper-ballast, undamped", &classic, 1, 0.6);
    sweep("pad-sleeper-ballast, damped", &classic, 0, 0.6);
    sweep("pad to ground, undamped", &pad, 1, 0.65);
    sweep("pad to ground, eta 0.2 + c 5e4 N s/m", &pad, 0, 0.65);
    return ftt_summary("eb_elastic");
}
