/* tests/moving_periodic — the four layouts of the issue under a constant moving wheel load:
 * classic (0.6 m), bi-periodic (0.5 / 0.7 m), V-shaped (mean spacing 0.6 m, sleepers skewed by
 * +-5 deg, gauge 1.5 m: the rail sees 0.469 / 0.731 m) and double-fastener (0.6 m, fasteners
 * 0.25 m apart on one rigid sleeper with heave and pitch), UIC60 Timoshenko rail, the track of
 * mptest.h, F = 100 kN. Prints, at 160 km/h and from 50 to 400 km/h, the mean, maximum and
 * minimum displacement under the load over one passage of the cell, the modulation and the
 * strongest comb line (frequency f + n V / P, amplitude).
 *
 * Checks: every point converged (rel_tol 1e-8, the default); the comb of each layout has the
 * spacing V / P of its own period (the bi-periodic and V-shaped cells, P = 1.2 m, have lines at
 * odd multiples of V / 1.2 that the classic track lacks, and these are > 1e-4 of the mean);
 * a V-shaped layout with zero skew is the classic track (W'_{2n} = W_n, odd lines < 1e-9 of
 * |W_0|, which is the sum of the two quadrature budgets of 1e-10 plus round-off, at
 * rel_tol 1e-10).
 */
#include "mptest.h"

#define NH 16

static ft_cell layout_cell(ft_layout_kind kind, double angle)
{
    ft_rail r = ftt_uic60(FT_BEAM_TIMOSHENKO);
    ft_support s = mpt_support();
    s.sleeper_pitch_inertia = 2.0;
    ft_layout L = mpt_layout(kind, angle, 0.25);
    return ftt_cell_or_exit(&r, &s, NULL, &L);
}

int main(void)
{
    static const char *const names[4] = {"classic", "bi-periodic 0.5/0.7", "v-shaped 5 deg",
                                         "double-fastener 0.25"};
    const ft_layout_kind kinds[4] = {FT_LAYOUT_CLASSIC, FT_LAYOUT_BIPERIODIC, FT_LAYOUT_VSHAPED,
                                     FT_LAYOUT_DOUBLE_FASTENER};
    double V[9];
    V[0] = 160.0 / 3.6;
    for (int i = 1; i < 9; i++)
        V[i] = 50.0 * i / 3.6;
    const double F = 1e5;
    ft_moving_periodic_result res[4];
    for (int l = 0; l < 4; l++) {
        ft_cell c = layout_cell(kinds[l], 5.0);
        ft_moving_periodic_request rq = mpt_request(V, 9, NULL, 0);
        rq.force_n = F;
        rq.n_harmonics = NH;
        ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
        if (ft_moving_periodic_execute(p, &res[l]) != FT_OK) {
            fprintf(stderr, "execute: %s\n", ft_moving_periodic_errmsg(p));
            return 2;
        }
        ft_moving_periodic_plan_destroy(p);
        ft_cell_free(&c);
    }
    for (int block = 0; block < 2; block++) {
        printf("\n%s\n%-22s %8s %6s %10s %10s %10s %7s %9s %10s\n",
               block == 0 ? "at 160 km/h:" : "from 50 to 400 km/h:", "layout", "V km/h", "P m",
               "mean mm", "max mm", "min mm", "mod %", "line Hz", "line mm");
        for (int l = 0; l < 4; l++)
            for (int i = block == 0 ? 0 : 1; i < (block == 0 ? 1 : 9); i++) {
                const ft_moving_periodic_point *q = &res[l].points[i];
                const double complex *W = res[l].harmonics + (size_t)i * (2 * NH + 1);
                int nb = 1;
                for (int n = 1; n <= NH; n++)
                    if (cabs(W[NH + n]) + cabs(W[NH - n]) > cabs(W[NH + nb]) + cabs(W[NH - nb]))
                        nb = n;
                /* a constant load: lines +-n form one real line of amplitude |W_n| + |W_-n| */
                const double amp = cabs(W[NH + nb]) + cabs(W[NH - nb]);
                printf("%-22s %8.1f %6.2f %10.5f %10.5f %10.5f %7.3f %9.1f %10.2e\n",
                       (block == 0 || i == 1) ? names[l] : "", V[i] * 3.6, res[l].period_m,
                       q->abs_mean_m * 1e3, q->abs_max_m * 1e3, q->abs_min_m * 1e3,
                       q->modulation * 100.0, nb * V[i] / res[l].period_m, amp * 1e3);
            }
    }
    printf("\n");
    for (int l = 0; l < 4; l++) {
        int conv = 1;
        double odd = 0.0;
        for (int i = 0; i < 9; i++) {
            const ft_moving_periodic_point *q = &res[l].points[i];
            const double complex *W = res[l].harmonics + (size_t)i * (2 * NH + 1);
            if (!q->converged)
                conv = 0;
            odd = fmax(odd, (cabs(W[NH + 1]) + cabs(W[NH - 1])) / q->abs_mean_m);
        }
        ftt_check(conv, "%s: all points converged", names[l]);
        if (res[l].period_m > 1.0)
            ftt_check(odd > 1e-4,
                      "%s: lines at odd multiples of V / %.1f m (largest first line %.2g of the "
                      "mean)", names[l], res[l].period_m, odd);
        ft_moving_periodic_result_free(&res[l]);
    }
    /* V-shaped with zero skew = classic */
    {
        ft_cell cv = layout_cell(FT_LAYOUT_VSHAPED, 0.0), cc = layout_cell(FT_LAYOUT_CLASSIC, 0.0);
        const double v = V[0];
        ft_moving_periodic_request rq = mpt_request(&v, 1, NULL, 0);
        rq.rel_tol = 1e-10;
        rq.n_harmonics = 2 * NH;
        ft_moving_periodic_plan *pv = mpt_plan(&cv, &rq);
        rq.n_harmonics = NH;
        ft_moving_periodic_plan *pc = mpt_plan(&cc, &rq);
        double complex Wv[4 * NH + 1], Wc[2 * NH + 1];
        ft_moving_periodic_point pt;
        mpt_eval(pv, v, 0.0, Wv, NULL, NULL, &pt);
        mpt_eval(pc, v, 0.0, Wc, NULL, NULL, &pt);
        double e_on = 0.0, e_off = 0.0;
        for (int m = -2 * NH; m <= 2 * NH; m++) {
            if (m % 2 == 0)
                e_on = fmax(e_on, cabs(Wv[m + 2 * NH] - Wc[m / 2 + NH]));
            else
                e_off = fmax(e_off, cabs(Wv[m + 2 * NH]));
        }
        const double sc = cabs(Wc[NH]);
        ftt_check(e_on <= 1e-9 * sc && e_off <= 1e-9 * sc,
                  "v-shaped with zero skew = classic: W'_2n = W_n (err %.2g), odd lines %.2g of "
                  "|W0|", e_on / sc, e_off / sc);
        ft_moving_periodic_plan_destroy(pv);
        ft_moving_periodic_plan_destroy(pc);
        ft_cell_free(&cv);
        ft_cell_free(&cc);
    }
    return ftt_summary("test_mp_layouts");
}
