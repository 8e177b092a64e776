/* Published trends of seed 001 (Yang et al. 2021, section 4.1 and Fig. 16) on the standard
 * UIC60 track, a wheel with its share of the body at 100 km/h over a rail surface irregularity of
 * length L = 1.0 m (eqs. 1-2) centred above a sleeper:
 *  1. the peak wheel-rail force grows with the irregularity depth a1 = 0.1, 0.3, 0.5 mm, for the
 *     unimodal and for the bimodal shape (strictly increasing);
 *  2. the bimodal irregularity (shorter wavelengths) raises the force more than the unimodal one
 *     (seed: +38.5 % against +22.4 % from 0.1 to 0.5 mm);
 *  3. for small depths the force change over the smooth rail's history is linear in the depth:
 *     the change for 0.02 mm is twice that for 0.01 mm within 0.5 % of it at every step (the
 *     Hertz spring's nonlinearity is second order in the force change: (1/6) dF / P0 ~ 0.12 %;
 *     measured 0.01 %; every run uses one mesh, step and omega_ref, so the histories align);
 *  4. hanging sleepers (gaps of 1 mm under the sleeper below the irregularity and its two
 *     neighbours) raise the rail deflection much more than the contact force (seed: rail
 *     displacement x4-9, contact force +4-9 %): the deflection grows by more than half, the force
 *     changes by less than a quarter as much in relative terms.
 *  5. the seed 002 resonance of a wheel on a nearly rigid corrugated rail (see the check);
 *  6. the default run-in reaches the steady state (see the check).
 * The magnitudes differ from the seed's (its track and vehicle are not this one): here the
 * unimodal force grows by 6 % and the bimodal by 27 % from 0.1 to 0.5 mm (seed: 22 % and 39 %),
 * and the hanging sleepers leave the peak force within 1 % while the rail deflects 92 % more. */
#include <math.h>
#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "ft_test.h"

#define MAX_ROWS 4096

typedef struct peak {
    double w_max;
    size_t n;
    double *force;      /* contact force history (may be NULL) */
} peak;

static int on_row(const ft_time_domain_history_row *row, void *user)
{
    peak *pk = user;
    if (row->w_rail_m > pk->w_max)
        pk->w_max = row->w_rail_m;
    if (pk->force && pk->n < MAX_ROWS)
        pk->force[pk->n] = row->contact_n;
    pk->n++;
    return 0;
}

/* The peak contact force (N) and rail deflection (m) over the irregularity. */
static int run(const ft_cell *cell, ft_td_surface_kind kind, double depth,
               const ft_time_domain_defect *defects, size_t n_defects, double *f_max,
               double *w_max, double *force)
{
    const double V = 100.0 / 3.6, xs = 29.4; /* a sleeper centre of the 60 m track */
    ft_time_domain_request rq = {
        .speeds = {V, V, 0.0, FT_TD_SPEED_M_S},
        .vehicle = FTT_WHEEL,
        .rail_surface = {.kind = kind, .amplitude = depth, .wavelength = 1.0, .start = xs - 0.5},
        .track_length = 60.0, .window_start = xs - 1.2, .window_end = xs + 1.2,
        .f_max_hz = 2000.0, .omega_ref = 2.0 * M_PI * 100.0, /* one mesh, step and damping
                                                               for every run */
        .defects = defects, .n_defects = n_defects};
    ft_time_domain_plan *p = NULL;
    ft_time_domain_summary s;
    peak pk = {-INFINITY, 0, force};
    ft_status st = ft_time_domain_plan_create(&p, cell, &rq);
    if (st == FT_OK)
        st = ft_time_domain_run(p, V, &s, on_row, &pk);
    if (st != FT_OK) {
        ftt_fail("run: %s", ft_time_domain_errmsg(p));
        ft_time_domain_plan_destroy(p);
        return -1;
    }
    ft_time_domain_plan_destroy(p);
    if (pk.n > MAX_ROWS) {
        ftt_fail("%zu history rows, more than %d", pk.n, MAX_ROWS);
        return -1;
    }
    *f_max = s.f_max_n;
    *w_max = pk.w_max;
    return 0;
}

int main(void)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support chain = FTT_CHAIN;
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&rail, &chain, NULL, &classic);
    const double P0 = 8000.0 * 9.81;
    const double depths[3] = {0.1e-3, 0.3e-3, 0.5e-3};
    const ft_td_surface_kind kinds[2] = {FT_TD_SURFACE_UNIMODAL, FT_TD_SURFACE_BIMODAL};
    const char *names[2] = {"unimodal", "bimodal"};
    double F[2][3], W[2][3], growth[2];
    for (int k = 0; k < 2; k++) {
        for (int d = 0; d < 3; d++)
            if (run(&cell, kinds[k], depths[d], NULL, 0, &F[k][d], &W[k][d], NULL) != 0)
                return 1;
        growth[k] = F[k][2] / F[k][0] - 1.0;
        printf("%-9s a1 0.1 / 0.3 / 0.5 mm: peak force %.1f / %.1f / %.1f kN (+%.1f %%), rail "
               "%.3f / %.3f / %.3f mm\n", names[k], F[k][0] / 1e3, F[k][1] / 1e3, F[k][2] / 1e3,
               100 * growth[k], W[k][0] * 1e3, W[k][1] * 1e3, W[k][2] * 1e3);
        char what[128];
        snprintf(what, sizeof what, "%s: the peak force grows with the depth", names[k]);
        ftt_check(F[k][0] > P0 && F[k][1] > F[k][0] && F[k][2] > F[k][1], "%s", what);
    }
    ftt_check(growth[1] > growth[0],
              "the bimodal irregularity raises the force more than the unimodal one");
    /* linearity: the force histories over a smooth rail and two small depths */
    static double h0[MAX_ROWS], h1[MAX_ROWS], h2[MAX_ROWS];
    double f0, f1, f2, w;
    if (run(&cell, FT_TD_SURFACE_SMOOTH, 0.0, NULL, 0, &f0, &w, h0) != 0
        || run(&cell, FT_TD_SURFACE_BIMODAL, 0.01e-3, NULL, 0, &f1, &w, h1) != 0
        || run(&cell, FT_TD_SURFACE_BIMODAL, 0.02e-3, NULL, 0, &f2, &w, h2) != 0)
        return 1;
    double d1 = 0.0, d2 = 0.0, dev = 0.0;
    for (size_t i = 0; i < MAX_ROWS; i++) {
        d1 = fmax(d1, fabs(h1[i] - h0[i]));
        d2 = fmax(d2, fabs(h2[i] - h0[i]));
    }
    for (size_t i = 0; i < MAX_ROWS; i++)
        dev = fmax(dev, fabs((h2[i] - h0[i]) - 2.0 * (h1[i] - h0[i])));
    printf("small depths 0.01 / 0.02 mm: largest force change over the smooth rail %.1f / %.1f N "
           "(ratio %.4f); departure from linearity %.2f %% of the change\n", d1, d2, d2 / d1,
           100 * dev / d2);
    /* the Hertz law's second-order term alone gives dev / d2 ~ (1/6) d1 / P0 = 0.12 % */
    ftt_check(dev < 0.005 * d2, "small depths: the force change is linear in the depth (0.5 %%)");
    const ft_time_domain_defect hang[3] = {{FT_TD_DEFECT_HANGING, 28.8, 1e-3, 0, 0},
                                           {FT_TD_DEFECT_HANGING, 29.4, 1e-3, 0, 0},
                                           {FT_TD_DEFECT_HANGING, 30.0, 1e-3, 0, 0}};
    double fh, wh;
    if (run(&cell, FT_TD_SURFACE_UNIMODAL, 0.3e-3, hang, 3, &fh, &wh, NULL) != 0)
        return 1;
    const double dw = wh / W[0][1] - 1.0, df = fh / F[0][1] - 1.0;
    printf("hanging sleepers (1 mm, three): rail %.3f -> %.3f mm (+%.0f %%), force %.1f -> %.1f "
           "kN (+%.1f %%)\n", W[0][1] * 1e3, wh * 1e3, 100 * dw, F[0][1] / 1e3, fh / 1e3, 100 * df);
    ftt_check(dw >= 0.5 && fabs(df) < 0.25 * dw,
              "hanging sleepers: the deflection grows by more than half, the force far less");
    ft_cell_free(&cell);

    /* 5. seed 002 (Fig. 7): a wheel over a corrugation of 50 mm wavelength on a nearly rigid
     *    rail (E x 1000 on rigid supports) resonates where the corrugation frequency V / 0.05 m
     *    meets the wheel-on-contact frequency sqrt(k_H / M_w) / 2 pi, k_H = 1.5 C_H^(2/3)
     *    P_0^(1/3) the linearised Hertz stiffness (the soft primary suspension and the stiff
     *    rail barely add): 43.0 km/h. (i) With a 0.0001 mm corrugation the response stays
     *    moderate (the resonance is lightly damped: the peak force is still 1.2 times the
     *    static load): the largest peak force over 38-48 km/h (0.5 km/h apart) lies within
     *    3 % of that speed (the grid step is 1.2 %; measured at 43.0 km/h; with 0.001 mm the
     *    peak reaches 2.6 times the static load and has moved to 42 km/h). (ii) With the
     *    seed's 0.010 mm the wheel bounces: contact is lost near the
     *    resonance, the peak reaches 3 times the static load or more (the seed: about 3), and
     *    the Hertz spring's softening moves the peak below the linear speed; at 10 and
     *    100 km/h contact is kept. */
    {
        ft_rail stiff = rail;
        stiff.beam = FT_BEAM_EULER_BERNOULLI;
        stiff.E *= 1000.0;
        const ft_support rigid = {.kind = FT_SUPPORT_RIGID};
        ft_cell rc = ftt_cell_or_exit(&stiff, &rigid, NULL, &classic);
        const double CH = 9.3e10, kH = 1.5 * pow(CH, 2.0 / 3.0) * cbrt(P0);
        const double V_res = 0.05 * sqrt(kH / 586.0) / (2.0 * M_PI) * 3.6;
        const double amp[2] = {1e-7, 1e-5};
        const ft_time_domain_speeds grid[2] = {{38.0, 48.0, 0.5, FT_TD_SPEED_KM_H},
                                               {30.0, 55.0, 1.0, FT_TD_SPEED_KM_H}};
        ft_time_domain_summary sw[2][26], lo, hi;
        size_t best[2] = {0, 0}, nsw[2] = {21, 26};
        int ok = 1;
        for (int c = 0; c < 2 && ok; c++) {
            const ft_time_domain_request rq = {
                .speeds = grid[c], .vehicle = {586.0, 7414.0, 0.88e6, 4e3, CH},
                .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = amp[c],
                                 .wavelength = 0.05},
                .track_length = 30.0, .f_max_hz = 2000.0};
            ft_time_domain_plan *p = NULL;
            ok = ft_time_domain_plan_create(&p, &rc, &rq) == FT_OK
                 && ft_time_domain_run_all(p, 2, sw[c]) == FT_OK
                 && (c == 0 || (ft_time_domain_run(p, 10.0 / 3.6, &lo, NULL, NULL) == FT_OK
                                && ft_time_domain_run(p, 100.0 / 3.6, &hi, NULL, NULL) == FT_OK));
            if (!ok)
                ftt_fail("rigid rail: %s", ft_time_domain_errmsg(p));
            for (size_t i = 1; ok && i < nsw[c]; i++)
                if (sw[c][i].f_max_n > sw[c][best[c]].f_max_n)
                    best[c] = i;
            ft_time_domain_plan_destroy(p);
        }
        if (ok) {
            const ft_time_domain_summary *b0 = &sw[0][best[0]], *b1 = &sw[1][best[1]];
            int lost = 0;
            for (size_t i = 0; i < nsw[1]; i++)
                lost |= sw[1][i].contact_lost;
            printf("nearly rigid rail, linear estimate %.1f km/h: 0.0001 mm, largest peak at "
                   "%.1f km/h (%.3f x static); 0.010 mm, largest peak %.2f x static at %.0f km/h, "
                   "contact lost there %d; at 10 / 100 km/h %.2f / %.2f x static, lost %d / %d\n",
                   V_res, b0->speed_kmh, b0->f_max_n / P0, b1->f_max_n / P0, b1->speed_kmh,
                   b1->contact_lost, lo.f_max_n / P0, hi.f_max_n / P0, lo.contact_lost,
                   hi.contact_lost);
            ftt_check(fabs(b0->speed_kmh / V_res - 1.0) < 0.03,
                      "seed 002, small corrugation: the resonance at V = lambda f_H (3 %%)");
            ftt_check(lost && b1->contact_lost && b1->f_max_n >= 3.0 * P0
                          && b1->speed_kmh < V_res && !lo.contact_lost && !hi.contact_lost,
                      "seed 002, 0.010 mm: the wheel bounces near the resonance, not at 10 or "
                      "100 km/h");
        }
        ft_cell_free(&rc);
    }
    /* 6. the default run-in reaches the steady state: over the 0.010 mm, 50 mm corrugation on
     *    the standard track (120 m) the dynamic excursions f_max - P0 and P0 - f_min with the
     *    automatic run-in (0.3 s of travel) agree within 1 % with those after 40 m of run-in
     *    (1.1-1.4 s) at 100 and 130 km/h, where the start's transient (the wheel on the track,
     *    ~45 ms time constant) lasts longest; with the former 0.05 s they were 10 % apart. */
    {
        ft_cell sc = ftt_cell_or_exit(&rail, &chain, NULL, &classic);
        const double Vs[2] = {100.0 / 3.6, 130.0 / 3.6};
        double ex[2][2][2];
        int ok = 1;
        for (int c = 0; c < 2 && ok; c++) {
            const ft_time_domain_request rq = {
                .speeds = {Vs[0], Vs[1], Vs[1] - Vs[0], FT_TD_SPEED_M_S},
                .vehicle = {586.0, 7414.0, 0.88e6, 4e3, 9.3e10},
                .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = 1e-5,
                                 .wavelength = 0.05},
                .track_length = 120.0, .run_in = c ? 40.0 : 0.0};
            ft_time_domain_plan *p = NULL;
            ft_time_domain_summary sw[2];
            ok = ft_time_domain_plan_create(&p, &sc, &rq) == FT_OK
                 && ft_time_domain_run_all(p, 2, sw) == FT_OK;
            if (!ok)
                ftt_fail("run-in: %s", ft_time_domain_errmsg(p));
            for (int i = 0; ok && i < 2; i++) {
                ex[c][i][0] = sw[i].f_max_n - sw[i].f_static_n;
                ex[c][i][1] = sw[i].f_static_n - sw[i].f_min_n;
            }
            ft_time_domain_plan_destroy(p);
        }
        for (int i = 0; ok && i < 2; i++) {
            const double d0 = fabs(ex[0][i][0] / ex[1][i][0] - 1.0);
            const double d1 = fabs(ex[0][i][1] / ex[1][i][1] - 1.0);
            ftt_check(d0 < 0.01 && d1 < 0.01,
                      "%.0f km/h: excursions with the default run-in %.1f / %.1f N, after 40 m "
                      "%.1f / %.1f N (differ by %.2f / %.2f %%, tol 1 %%)", 3.6 * Vs[i],
                      ex[0][i][0], ex[0][i][1], ex[1][i][0], ex[1][i][1], 100 * d0, 100 * d1);
        }
        ft_cell_free(&sc);
    }
    return ftt_summary("trends");
}
