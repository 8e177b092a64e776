/* tests/moving_periodic — test (5): symmetry and reciprocity checks.
 *
 * (5a) Real load, causal damping: with the hysteretic model k (1 + i eta sgn omega) the track
 *      is a real system, so a constant load (f = 0) gives a real displacement under the load:
 *      W_{-n} = conj(W_n). Tolerance 1e-9 of |W_0| (two harmonics from one integral, each to
 *      1e-10 |W_0|; the k < 0 and k > 0 halves use different panels). The project's default
 *      (loss factor as written at every frequency) is not a real system at negative ground
 *      frequencies: there W_{-n} = conj(W_n) fails by orders of magnitude (shown, not
 *      asserted).
 * (5b) Mirror symmetry: with the loss factor as written and f = 0 the problem at wavenumber k on
 *      the cell equals the problem at -k on the mirrored cell (x -> -x), so
 *      W_n(cell) = W_{-n}(mirror): an asymmetric custom cell of three different supports;
 *      1e-9 of |W_0|. For the mirror-symmetric classic cell this reads W_n = W_{-n}: the
 *      displacement under the load is even about the passage over a sleeper.
 * (5c) Direction of travel (reciprocity of the moving-frame Green's function): for any f the
 *      load moving at +V over the cell is the load moving at -V over the mirrored cell. With the
 *      causal model the history from a symmetry point is real but not even (damping makes it
 *      lag): W_{-n} = conj(W_n) is asserted, the asymmetry |W_n - W_{-n}| is printed.
 * (5d) At V = 0 and f > 0 every ground frequency equals f > 0: the two loss models coincide
 *      (1e-12 of |W_0|: the same integrand, so only round-off).
 * (5e) Linearity in F (1e-13) and independence of the order in which the bodies of a custom
 *      cell are listed (1e-9).
 * (5f) Rigid supports: the load over a rigid pin does not move it (|a| <= 1e-12 of the
 *      mid-span value), and at V = 0 the mid-span amplitude equals ft_receptance_eval on
 *      rigid supports (1e-8, as in test (1)).
 */
#include "mptest.h"

#include "floqtrack/receptance.h"

#define NH 10

static void run(const ft_cell *c, double V, double f, ft_moving_loss_model lm, double x_start,
                double F, double complex *W, double complex *hist, const double *xe, size_t ne,
                double complex *ex)
{
    ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
    rq.rel_tol = 1e-10;
    rq.n_harmonics = NH;
    rq.loss_model = lm;
    rq.x_start_m = x_start;
    rq.force_n = F;
    rq.x_exact_m = xe;
    rq.n_exact = ne;
    mpt_eval_once(c, &rq, V, f, W, hist, ex);
}

static ft_cell custom3(int mirror, int shuffle)
{
    ft_rail r = ftt_uic60(FT_BEAM_TIMOSHENKO);
    ft_support s[3];
    for (int i = 0; i < 3; i++)
        s[i] = mpt_support();
    s[1].pad.stiffness = 60e6;
    s[2].pad.stiffness = 250e6;
    s[2].sleeper_mass = 200.0;
    const double P = 2.0;
    const double x[3] = {0.0, 0.5, 1.3};
    ft_custom_support cs[3];
    for (int i = 0; i < 3; i++) {
        const int j = shuffle ? (i + 1) % 3 : i;
        double xx = mirror ? -x[j] : x[j];
        xx = fmod(xx + 2.0 * P, P);
        cs[i].x = xx;
        cs[i].support = s[j];
    }
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = FT_LAYOUT_CUSTOM;
    L.period = P;
    L.n_custom = 3;
    L.custom = cs;
    return ftt_cell_or_exit(&r, NULL, NULL, &L);
}

int main(void)
{
    const ft_support s = mpt_support();
    ft_cell cl = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    ft_cell bi = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_BIPERIODIC);
    const ft_cell *cells[2] = {&cl, &bi};
    const char *cn[2] = {"classic", "bi-periodic"};
    double complex W[2 * NH + 1], Wm[2 * NH + 1], h[64];

    /* (5a) */
    for (int ic = 0; ic < 2; ic++)
        for (int iv = 0; iv < 2; iv++) {
            const double V = iv == 0 ? 40.0 : 110.0;
            run(cells[ic], V, 0.0, FT_MOVING_LOSS_CAUSAL, 0.1, 1.0, W, h, NULL, 0, NULL);
            double e = 0.0, him = 0.0, hre = 0.0;
            for (int n = 0; n <= NH; n++)
                e = fmax(e, cabs(W[NH + n] - conj(W[NH - n])));
            for (int j = 0; j < 64; j++) {
                him = fmax(him, fabs(cimag(h[j])));
                hre = fmax(hre, fabs(creal(h[j])));
            }
            const double sc = cabs(W[NH]);
            ftt_check(e <= 1e-9 * sc && him <= 1e-9 * hre,
                      "%s V %g f 0, causal loss: W_-n = conj(W_n) (err %.2g of |W0|), a(t) "
                      "real (max |Im a| / max |Re a| = %.2g)", cn[ic], V, e / sc, him / hre);
            run(cells[ic], V, 0.0, FT_MOVING_LOSS_AS_WRITTEN, 0.1, 1.0, W, h, NULL, 0, NULL);
            e = 0.0;
            for (int n = 0; n <= NH; n++)
                e = fmax(e, cabs(W[NH + n] - conj(W[NH - n])));
            printf("     %s V %g f 0, loss as written: |W_-n - conj(W_n)| = %.2g of |W0| "
                   "(not a real system at omega < 0)\n", cn[ic], V, e / cabs(W[NH]));
        }

    /* (5b) mirror, (5e) body order */
    {
        ft_cell a = custom3(0, 0), m = custom3(1, 0), sh = custom3(0, 1);
        const double fs[2] = {0.0, 80.0};
        for (int j = 0; j < 2; j++) {
            const double V = 70.0, f = fs[j];
            run(&a, V, f, FT_MOVING_LOSS_AS_WRITTEN, 0.0, 1.0, W, NULL, NULL, 0, NULL);
            const double sc = cabs(W[NH]);
            if (f == 0.0) {
                run(&m, V, f, FT_MOVING_LOSS_AS_WRITTEN, 0.0, 1.0, Wm, NULL, NULL, 0, NULL);
                double e = 0.0;
                for (int n = -NH; n <= NH; n++)
                    e = fmax(e, cabs(W[NH + n] - Wm[NH - n]));
                ftt_check(e <= 1e-9 * sc,
                          "asymmetric custom cell, f 0: W_n(cell) = W_-n(mirrored cell) (err "
                          "%.2g of |W0|)", e / sc);
            }
            double complex Ws[2 * NH + 1];
            run(&sh, V, f, FT_MOVING_LOSS_AS_WRITTEN, 0.0, 1.0, Ws, NULL, NULL, 0, NULL);
            double e = 0.0;
            for (int n = 0; n < 2 * NH + 1; n++)
                e = fmax(e, cabs(W[n] - Ws[n]));
            ftt_check(e <= 1e-9 * sc,
                      "custom cell, f %g: bodies listed in another order give the same comb "
                      "(err %.2g of |W0|)", f, e / sc);
            /* (5e) linearity */
            double complex W3[2 * NH + 1];
            run(&a, V, f, FT_MOVING_LOSS_AS_WRITTEN, 0.0, -3.5e4, W3, NULL, NULL, 0, NULL);
            e = 0.0;
            for (int n = 0; n < 2 * NH + 1; n++)
                e = fmax(e, cabs(W3[n] / -3.5e4 - W[n]));
            ftt_check(e <= 1e-13 * sc, "linear in F (err %.2g of |W0|)", e / sc);
        }
        ft_cell_free(&a);
        ft_cell_free(&m);
        ft_cell_free(&sh);
    }
    for (int ic = 0; ic < 2; ic++) {
        /* (5b) symmetric cells, started at a symmetry point: above a sleeper of the classic
         * cell, in the middle of the 0.5 m span of the bi-periodic one */
        const double xsym = ic == 0 ? 0.0 : 0.25;
        run(cells[ic], 90.0, 0.0, FT_MOVING_LOSS_AS_WRITTEN, xsym, 1.0, W, NULL, NULL, 0, NULL);
        double e = 0.0;
        for (int n = 0; n <= NH; n++)
            e = fmax(e, cabs(W[NH + n] - W[NH - n]));
        ftt_check(e <= 1e-9 * cabs(W[NH]),
                  "%s, loss as written, f 0: W_n = W_-n, even about a symmetry point (err %.2g "
                  "of |W0|)", cn[ic], e / cabs(W[NH]));
        /* (5c) causal: real and even -> W_n real and symmetric */
        run(cells[ic], 90.0, 0.0, FT_MOVING_LOSS_CAUSAL, xsym, 1.0, W, NULL, NULL, 0, NULL);
        e = 0.0;
        double im = 0.0;
        for (int n = 0; n <= NH; n++) {
            e = fmax(e, cabs(W[NH + n] - conj(W[NH - n])));
            im = fmax(im, cabs(W[NH + n] - W[NH - n]));
        }
        printf("     %s, causal, f 0, start at a symmetry point: |W_n - W_-n| = %.3g of |W0| (damping "
               "makes the history lag: not even)\n", cn[ic], im / cabs(W[NH]));
        ftt_check(e <= 1e-9 * cabs(W[NH]), "%s causal f 0: W_-n = conj(W_n) (err %.2g)", cn[ic],
                  e / cabs(W[NH]));
        /* (5d) V = 0, f > 0: the loss models coincide */
        run(cells[ic], 0.0, 150.0, FT_MOVING_LOSS_CAUSAL, 0.0, 1.0, W, NULL, NULL, 0, NULL);
        run(cells[ic], 0.0, 150.0, FT_MOVING_LOSS_AS_WRITTEN, 0.0, 1.0, Wm, NULL, NULL, 0, NULL);
        e = 0.0;
        for (int n = 0; n < 2 * NH + 1; n++)
            e = fmax(e, cabs(W[n] - Wm[n]));
        ftt_check(e <= 1e-12 * cabs(W[NH]),
                  "%s V 0 f 150: causal = as written (err %.2g of |W0|)", cn[ic], e / cabs(W[NH]));
    }

    /* (5f) rigid supports */
    {
        ft_support rs;
        memset(&rs, 0, sizeof rs);
        rs.kind = FT_SUPPORT_RIGID;
        ft_cell rc = mpt_cell(FT_BEAM_TIMOSHENKO, &rs, FT_LAYOUT_CLASSIC);
        const double xe[2] = {0.0, 0.3};
        double complex ex[2];
        run(&rc, 0.0, 200.0, FT_MOVING_LOSS_AS_WRITTEN, 0.0, 1.0, W, NULL, xe, 2, ex);
        ftt_check(cabs(ex[0]) <= 1e-12 * cabs(ex[1]),
                  "rigid supports: the load over a pin does not move it (|a| = %.2g of mid-span)",
                  cabs(ex[0]) / cabs(ex[1]));
        double x = 0.3;
        ft_receptance_plan *rp = NULL;
        double complex a;
        if (ft_receptance_plan_create(&rp, &rc, &x, 1, &x, 1, 2000.0) != FT_OK
            || ft_receptance_eval(rp, 2.0 * FTT_PI * 200.0, 0, &a) != FT_OK) {
            fprintf(stderr, "receptance failed\n");
            return 2;
        }
        ft_receptance_plan_destroy(rp);
        ftt_close_c("rigid supports, V 0 f 200, mid-span vs receptance", ex[1], a, 1e-8, 0.0);
        run(&rc, 50.0, 0.0, FT_MOVING_LOSS_AS_WRITTEN, 0.0, 1.0, W, NULL, xe, 2, ex);
        ftt_check(cabs(ex[0]) <= 1e-10 * cabs(ex[1]),
                  "rigid supports, V 50: the load over a pin does not move it (|a| = %.2g)",
                  cabs(ex[0]) / cabs(ex[1]));
        ft_cell_free(&rc);
    }
    ft_cell_free(&cl);
    ft_cell_free(&bi);
    return ftt_summary("test_mp_symmetry");
}
