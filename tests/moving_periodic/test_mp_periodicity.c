/* tests/moving_periodic — tests (3) and (4): periodicity with the sleeper passage, independence
 * of where in the cell the computation starts, supercells and custom cells of N identical
 * supports against the classic track.
 *
 * All runs use rel_tol 1e-10 (the estimated absolute error of every harmonic is below 1e-10
 * |W_0|). Two different plans integrate different integrands (other phases, other cells), so
 * each comparison allows the sum of both budgets plus round-off: 1e-9 of |W_0|.
 *
 * (3a) Start position: with the load at x_s instead of 0 at t = 0 the harmonics must be
 *      W_n(x_s) = W_n(0) e^{i 2 pi n x_s / P}, and |W_0| (the mean over a passage) must not
 *      change; x_s = 0.17, 0.3, -0.45 and 0.6 (= P, the same start) m; the sampled histories
 *      must be the same curve shifted (x_s = 0.15 m = 16 samples of 64).
 * (3b) Supercell: the classic cell written as a custom cell of two supports, period 2P: its comb
 *      has the spacing V / 2P, but the response is periodic with the sleeper passage P / V, so
 *      its odd harmonics vanish and W'_{2n} = W_n.
 * (3c) The exact load-point amplitude (no comb truncation) at x and x + P is the same.
 * (4)  Custom cells of N = 3 and 5 identical supports (period N P, bodies listed in shuffled
 *      order, one of them shifted by 0.2 m together with the start): W'_{N n} = W_n, other
 *      harmonics zero; a double-fastener sleeper with zero gap equals the classic sleeper with
 *      twice the pad stiffness.
 * Speeds 30 and 90 m/s, f = 0 and 60 Hz, Timoshenko and Euler-Bernoulli rails.
 */
#include "mptest.h"

#define NH 12

static void harmonics(const ft_cell *c, size_t nh, double x_start, double V, double f,
                      double complex *W, double complex *hist, const double *xex, size_t nex,
                      double complex *ex)
{
    ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
    rq.rel_tol = 1e-10;
    rq.n_harmonics = nh;
    rq.points_per_passage = 64;
    rq.x_start_m = x_start;
    rq.x_exact_m = xex;
    rq.n_exact = nex;
    mpt_eval_once(c, &rq, V, f, W, hist, ex);
}

static ft_cell custom_cell(ft_beam_theory beam, const ft_support *s, int n, double shift)
{
    ft_rail r = ftt_uic60(beam);
    ft_custom_support cs[8];
    static const int order[8] = {2, 0, 4, 1, 3, 6, 5, 7};
    int k = 0;
    for (int i = 0; i < 8 && k < n; i++) {
        if (order[i] >= n)
            continue;
        cs[k].x = 0.6 * order[i] + shift;
        cs[k].support = *s;
        k++;
    }
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = FT_LAYOUT_CUSTOM;
    L.period = 0.6 * n;
    L.n_custom = (size_t)n;
    L.custom = cs;
    return ftt_cell_or_exit(&r, NULL, NULL, &L);
}

int main(void)
{
    const ft_support s = mpt_support();
    const double Vs[2] = {30.0, 90.0}, fs[2] = {0.0, 60.0};
    const ft_beam_theory beams[2] = {FT_BEAM_TIMOSHENKO, FT_BEAM_EULER_BERNOULLI};
    for (int ib = 0; ib < 2; ib++) {
        ft_cell c = mpt_cell(beams[ib], &s, FT_LAYOUT_CLASSIC);
        const char *bn = ib == 0 ? "timoshenko" : "euler-bernoulli";
        for (int iv = 0; iv < 2; iv++)
            for (int jf = 0; jf < 2; jf++) {
                const double V = Vs[iv], f = fs[jf];
                double complex W0[2 * NH + 1], h0[64];
                harmonics(&c, NH, 0.0, V, f, W0, h0, NULL, 0, NULL);
                const double sc = cabs(W0[NH]);
                /* (3a) */
                const double xsv[4] = {0.17, 0.3, -0.45, 0.6};
                for (int q = 0; q < 4; q++) {
                    double complex W[2 * NH + 1];
                    harmonics(&c, NH, xsv[q], V, f, W, NULL, NULL, 0, NULL);
                    double e = 0.0;
                    for (int n = -NH; n <= NH; n++) {
                        const double complex want =
                            W0[n + NH] * cexp(I * (2.0 * FTT_PI * n * xsv[q] / 0.6));
                        e = fmax(e, cabs(W[n + NH] - want));
                    }
                    ftt_check(e <= 1e-9 * sc && fabs(cabs(W[NH]) - sc) <= 1e-9 * sc,
                              "%s V %g f %g: start at %g m: harmonics shift by e^{i 2 pi n x/P} "
                              "(max err %.2g of |W0|), mean |W0| unchanged (%.2g)",
                              bn, V, f, xsv[q], e / sc, fabs(cabs(W[NH]) - sc) / sc);
                }
                {
                    double complex W[2 * NH + 1], h[64];
                    harmonics(&c, NH, 0.15, V, f, W, h, NULL, 0, NULL);
                    double e = 0.0;
                    for (int j = 0; j < 64; j++)
                        e = fmax(e, cabs(h[j] - h0[(j + 16) % 64]));
                    ftt_check(e <= 1e-9 * sc,
                              "%s V %g f %g: history from 0.15 m is the history from 0 shifted by "
                              "16 samples (max err %.2g of |W0|)", bn, V, f, e / sc);
                }
                /* (3b) supercell of two, (4) custom cells of 3 and 5 */
                const int ns[3] = {2, 3, 5};
                for (int q = 0; q < 3; q++) {
                    const int n = ns[q];
                    const double shift = q == 1 ? 0.2 : 0.0;
                    ft_cell cc = custom_cell(beams[ib], &s, n, shift);
                    const size_t nh = (size_t)(n * 4);
                    double complex W[41];
                    harmonics(&cc, nh, shift, V, f, W, NULL, NULL, 0, NULL);
                    double e_on = 0.0, e_off = 0.0;
                    for (int m = -(int)nh; m <= (int)nh; m++) {
                        const double complex v = W[m + (int)nh];
                        if (m % n == 0)
                            e_on = fmax(e_on, cabs(v - W0[m / n + NH]));
                        else
                            e_off = fmax(e_off, cabs(v));
                    }
                    ftt_check(e_on <= 1e-9 * sc && e_off <= 1e-9 * sc,
                              "%s V %g f %g: custom cell of %d supports%s: W'_{%dn} = W_n "
                              "(err %.2g), other harmonics %.2g of |W0|",
                              bn, V, f, n, shift != 0.0 ? " (shifted, shuffled)" : "", n,
                              e_on / sc, e_off / sc);
                    ft_cell_free(&cc);
                }
                /* (3c) exact amplitude at x and x + P */
                if (iv == 0) {
                    const double xe[2] = {0.1, 0.7};
                    double complex W[2 * NH + 1], ex[2];
                    harmonics(&c, NH, 0.0, V, f, W, NULL, xe, 2, ex);
                    ftt_close_c("exact load-point amplitude at 0.7 m vs 0.1 m", ex[1], ex[0],
                                1e-9, 0.0);
                }
            }
        /* double-fastener sleeper with zero gap = classic sleeper with twice the pad */
        {
            ft_rail r = ftt_uic60(beams[ib]);
            ft_layout L;
            memset(&L, 0, sizeof L);
            L.kind = FT_LAYOUT_DOUBLE_FASTENER;
            L.spacing = 0.6;
            L.fastener_gap = 0.0;
            ft_cell cd = ftt_cell_or_exit(&r, &s, NULL, &L);
            ft_support s2 = s;
            s2.pad.stiffness *= 2.0;
            ft_cell c2 = mpt_cell(beams[ib], &s2, FT_LAYOUT_CLASSIC);
            double complex Wd[2 * NH + 1], W2[2 * NH + 1];
            harmonics(&cd, NH, 0.0, 60.0, 30.0, Wd, NULL, NULL, 0, NULL);
            harmonics(&c2, NH, 0.0, 60.0, 30.0, W2, NULL, NULL, 0, NULL);
            double e = 0.0;
            for (int n = 0; n < 2 * NH + 1; n++)
                e = fmax(e, cabs(Wd[n] - W2[n]));
            ftt_check(e <= 1e-9 * cabs(W2[NH]),
                      "%s: double fastener with zero gap = classic with 2 kp (max err %.2g of "
                      "|W0|)", bn, e / cabs(W2[NH]));
            ft_cell_free(&cd);
            ft_cell_free(&c2);
        }
        ft_cell_free(&c);
    }
    return ftt_summary("test_mp_periodicity");
}
