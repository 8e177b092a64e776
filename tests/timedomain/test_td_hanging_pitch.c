/* Hanging two-fastener sleepers (heave and pitch) in the time domain: the sleeper rests on two
 * unilateral ballast springs, k_b / 2 each at the lever arms +-e, e = sqrt(k_pitch / k_b)
 * (td_internal.h), so that in full contact they are its heave and pitch springs exactly.
 *  1. a gap that never closes (1 m): the sleeper hangs on its pads alone, like a sleeper with
 *     its ballast removed (fractured, ballast factor 1e-12): static deflection under 100 kN at
 *     the sleeper's centre and at one of its fasteners, 1e-9 (the removed ballast leaves
 *     1e-12 of its stiffness);
 *  2. a gap of 1e-9 m under the same loads (rail deflection ~0.9 mm, sleeper ~0.6 mm): the
 *     sleeper sits down by the gap and both springs carry it: intact within 1e-5 (the gap is
 *     ~2e-6 of the deflection; measured 5e-7); under the fastener the pitch stiffness enters, so
 *     a wrong lever arm would show there;
 *  3. a wheel at 160 km/h over three hanging sleepers (1 mm gaps) deflects the rail more than
 *     over the intact track, and the peak sleeper-ballast force of the middle hanging sleeper
 *     (the sum of its two springs) stays below its intact value. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "tdtest.h"

static int on_row(const ft_time_domain_history_row *row, void *user)
{
    double *w = user;
    *w = fmax(*w, row->w_rail_m);
    return 0;
}

static const ft_time_domain_vehicle wheel = FTT_WHEEL;

static ft_time_domain_plan *plan(const ft_cell *cell, const ft_time_domain_defect *d, size_t nd,
                                 double V, double w0, double w1)
{
    ft_time_domain_request rq = {.speeds = {V, V, 0, FT_TD_SPEED_M_S}, .vehicle = wheel,
                                 .track_length = 39.0, .window_start = w0, .window_end = w1,
                                 .run_in = 2.5, /* relative comparison; no room for 0.3 s */
                                 .defects = d, .n_defects = nd};
    return tdt_plan(cell, &rq);
}

static double static_w(const ft_cell *cell, const ft_time_domain_defect *d, size_t nd, double x)
{
    ft_time_domain_plan *p = plan(cell, d, nd, 0.0, 0.0, 0.0);
    double w = NAN;
    if (p && ft_time_domain_static_deflection(p, x, 1e5, x, &w) != FT_OK)
        ftt_fail("static: %s", ft_time_domain_errmsg(p));
    ft_time_domain_plan_destroy(p);
    return w;
}

int main(void)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support chain = {.kind = FT_SUPPORT_ELASTIC, .pad = {200e6, 0.25, 0.0},
                              .has_sleeper = 1, .sleeper_mass = 200.0,
                              .sleeper_pitch_inertia = 4.0, .has_ballast = 1,
                              .ballast = {60e6, 1.0, 0.0}};
    const ft_layout lay = {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65,
                           .fastener_gap = 0.25};
    ft_cell cell = ftt_cell_or_exit(&rail, &chain, NULL, &lay);
    /* the sleeper nearest the middle of the 39 m (60-cell) track and one of its fasteners */
    const double P = cell.period, xc = P * 30.0 + cell.bodies[0].x_centre;
    const double xf = P * 30.0 + cell.bodies[0].x[1];
    const ft_time_domain_defect open = {.kind = FT_TD_DEFECT_HANGING, .x = xc, .settlement = 1.0};
    const ft_time_domain_defect tiny = {.kind = FT_TD_DEFECT_HANGING, .x = xc, .settlement = 1e-9};
    const ft_time_domain_defect gone = {.kind = FT_TD_DEFECT_FRACTURED, .x = xc,
                                        .pad_factor = 1.0, .ballast_factor = 1e-12};
    const double xs[2] = {xc, xf};
    const char *at[2] = {"centre", "fastener"};
    for (int i = 0; i < 2; i++) {
        char what[96];
        snprintf(what, sizeof what, "open gap = no ballast, static, load at the %s", at[i]);
        ftt_rel_report(what, static_w(&cell, &open, 1, xs[i]), static_w(&cell, &gone, 1, xs[i]),
                       1e-9);
        snprintf(what, sizeof what, "gap 1e-9 m ~ intact, static, load at the %s", at[i]);
        ftt_rel_report(what, static_w(&cell, &tiny, 1, xs[i]), static_w(&cell, NULL, 0, xs[i]),
                       1e-5);
    }
    /* 3. moving */
    const ft_time_domain_defect three[3] = {
        {.kind = FT_TD_DEFECT_HANGING, .x = xc - P, .settlement = 1e-3},
        {.kind = FT_TD_DEFECT_HANGING, .x = xc, .settlement = 1e-3},
        {.kind = FT_TD_DEFECT_HANGING, .x = xc + P, .settlement = 1e-3}};
    const double V = 160.0 / 3.6;
    double wmax[2] = {0, 0}, fb[2] = {0, 0};
    for (int c = 0; c < 2; c++) {
        ft_time_domain_plan *p = plan(&cell, c ? three : NULL, c ? 3 : 0, V, xc - 2.0 * P,
                                      xc + 2.0 * P);
        if (!p)
            return 1;
        ft_time_domain_plan_info info;
        ft_time_domain_plan_info_get(p, &info);
        double *F = calloc(info.n_supports, sizeof *F), *X = calloc(info.n_supports, sizeof *X);
        ft_time_domain_summary s;
        if (!F || !X || ft_time_domain_run_ballast(p, V, &s, F, X) != FT_OK
            || ft_time_domain_run(p, V, &s, on_row, &wmax[c]) != FT_OK) {
            ftt_fail("run: %s", ft_time_domain_errmsg(p));
        } else {
            for (size_t i = 0; i < info.n_supports; i++)
                if (fabs(X[i] - xc) < 1e-9)
                    fb[c] = F[i];
            printf("%s: contact force %.1f - %.1f kN, largest rail deflection under the wheel "
                   "%.3f mm, peak ballast force under the middle sleeper %.2f kN\n",
                   c ? "hanging" : "intact", s.f_min_n / 1e3, s.f_max_n / 1e3, wmax[c] * 1e3,
                   fb[c] / 1e3);
        }
        free(F);
        free(X);
        ft_time_domain_plan_destroy(p);
    }
    const int ok = wmax[1] > 1.2 * wmax[0] && fb[1] < fb[0] && fb[1] >= 0.0;
    ftt_check(ok, "three hanging two-fastener sleepers: the rail deflects more, the middle sleeper "
              "carries less");
    ft_cell_free(&cell);
    return ftt_summary("hanging two-fastener sleepers");
}
