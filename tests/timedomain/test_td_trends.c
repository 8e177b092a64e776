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
    return ftt_summary("trends");
}
