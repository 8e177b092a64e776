/* tests/moving_periodic — the causal Maxwell loss law (ft_support.loss_law) under a moving
 * load: at V = 0 every ground frequency is 0, where k*(0) = k is real, so the load-point
 * deflection is the real static deflection of the track with the supports' static stiffness,
 * i.e. that of the same track with the supports undamped (the rail's causal hysteretic loss is
 * real at omega = 0 too): 1e-8 (the quadrature is asked for 1e-10 of |W_0|, the lattice sums
 * are good to ~1e-11, test_mp_vzero), above a support and at mid-span. And the law makes the
 * response real at speed: W_-n = conj W_n (1e-9 of |W_0|, as test_mp_symmetry for the sgn
 * law; the causal loss model, which then acts on the rail alone: as written the rail's own
 * loss factor leaves 1.2 % at 110 m/s). */
#include "mptest.h"

int main(void)
{
    ft_support sm = mpt_support(), su = mpt_support();
    sm.loss_law = FT_LOSS_MAXWELL;
    sm.maxwell_terms = 12;
    sm.maxwell_band_hz[0] = 1.0;
    sm.maxwell_band_hz[1] = 2000.0;
    char err[256] = "";
    if (ft_support_loss_law_check(&sm, err, sizeof err) != FT_OK) {
        fprintf(stderr, "fit: %s\n", err);
        return 2;
    }
    su.pad.loss_factor = 0.0;
    su.ballast.loss_factor = 0.0;
    ft_cell cm = mpt_cell(FT_BEAM_TIMOSHENKO, &sm, FT_LAYOUT_CLASSIC);
    ft_cell cu = mpt_cell(FT_BEAM_TIMOSHENKO, &su, FT_LAYOUT_CLASSIC);
    const double V0 = 0.0, f0 = 0.0, xs[2] = {0.0, 0.3};
    ft_moving_periodic_request rq = mpt_request(&V0, 1, &f0, 1);
    rq.loss_model = FT_MOVING_LOSS_CAUSAL;
    rq.rel_tol = 1e-10;
    rq.n_harmonics = 32;
    rq.x_exact_m = xs;
    rq.n_exact = 2;
    double complex W[65], exm[2], exu[2];
    mpt_eval_once(&cm, &rq, 0.0, 0.0, W, NULL, exm);
    mpt_eval_once(&cu, &rq, 0.0, 0.0, W, NULL, exu);
    for (int k = 0; k < 2; k++) {
        const double rel = cabs(exm[k] - exu[k]) / cabs(exu[k]);
        ftt_check(rel <= 1e-8 && fabs(cimag(exm[k])) <= 1e-8 * cabs(exm[k]),
                  "maxwell, V = 0, x = %g m: w = %.12e%+.3ei m/N against the undamped "
                  "supports' static %.12e (rel %.2e; tol 1e-8, Im too)", xs[k], creal(exm[k]),
                  cimag(exm[k]), creal(exu[k]), rel);
    }
    const double V[2] = {40.0, 110.0};
    for (int m = 0; m < 2; m++) {
        ft_moving_periodic_request r2 = mpt_request(&V[m], 1, &f0, 1);
        r2.loss_model = FT_MOVING_LOSS_CAUSAL;
        r2.rel_tol = 1e-10;
        r2.n_harmonics = 32;
        mpt_eval_once(&cm, &r2, V[m], 0.0, W, NULL, NULL);
        double e = 0.0;
        for (int n = 0; n <= 32; n++)
            e = fmax(e, cabs(W[32 + n] - conj(W[32 - n])));
        ftt_check(e <= 1e-9 * cabs(W[32]), "maxwell, V %g m/s, causal: W_-n = conj W_n (err "
                  "%.2g of |W0|)", V[m], e / cabs(W[32]));
    }
    ft_cell_free(&cm);
    ft_cell_free(&cu);
    return ftt_summary("test_mp_maxwell");
}
