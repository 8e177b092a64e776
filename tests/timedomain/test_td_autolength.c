/* The track length chosen from the decay (track_length 0; docs/theory-time-domain.md, "Track
 * length from the decay") on the standard UIC60 track, a wheel over a 0.1 mm unimodal
 * irregularity of 1 m placed in the result window:
 *  1. a slow speed runs on a track of its own, shorter than the plan's, and the history reports
 *     the plan's coordinates: its wheel positions lie in the plan's window;
 *  2. the irregularity is where the plan put it: the forces agree with a run on a 120 m track
 *     (the irregularity placed alike in its window) within 1e-3 of that run's force range
 *     (f_max - f_min), the accuracy the issue asked of the chosen lengths; a track shifted by
 *     anything but whole periods, or the surface read in the wrong coordinates, would miss the
 *     irregularity (a difference of the order of the range itself);
 *  3. the fastest speed of the plan runs on the plan's own track, and so does a run with a
 *     requested window (its positions are the plan's);
 *  4. a longer track is chosen for a faster speed (the decay falls from ~6 dB/m below 300 Hz
 *     to 0.5 dB/m near 1 kHz). */
#include <math.h>
#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "tdtest.h"

typedef struct span {
    double x_lo, x_hi;
    size_t n;
} span;

static int on_row(const ft_time_domain_history_row *row, void *user)
{
    span *s = user;
    s->x_lo = fmin(s->x_lo, row->x_m);
    s->x_hi = fmax(s->x_hi, row->x_m);
    s->n++;
    return 0;
}

/* A request at V km/h .. V2 km/h over the irregularity starting at x_irr (m). */
static ft_time_domain_request request(double v1, double v2, double length, double x_irr)
{
    const ft_time_domain_request rq = {
        .speeds = {v1, v2, v2 > v1 ? v2 - v1 : 0.0, FT_TD_SPEED_KM_H},
        .vehicle = FTT_WHEEL,
        .rail_surface = {.kind = FT_TD_SURFACE_UNIMODAL, .amplitude = 1e-4, .wavelength = 1.0,
                         .start = x_irr},
        .track_length = length,
        .f_max_hz = 2000.0}; /* one mesh and step for every plan */
    return rq;
}

/* The irregularity 0.3 m into the window of a plan of this length (the window does not depend
 * on where the irregularity is). */
static ft_time_domain_plan *placed(const ft_cell *cell, double v1, double v2, double length)
{
    ft_time_domain_request rq = request(v1, v2, length, 0.0);
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    if (!p)
        return NULL;
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(p, &info);
    ft_time_domain_plan_destroy(p);
    rq.rail_surface.start = info.window_start + 0.3;
    return tdt_plan(cell, &rq);
}

int main(void)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support chain = FTT_CHAIN;
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&rail, &chain, NULL, &classic);
    const int light = ftt_light();
    const double v[2] = {20.0, 150.0};

    ft_time_domain_plan *pa = placed(&cell, v[0], v[1], 0.0);
    ft_time_domain_plan *pr = placed(&cell, v[0], v[1], 120.0);
    if (!pa || !pr)
        goto done;
    ft_time_domain_plan_info ia, ir;
    ft_time_domain_plan_info_get(pa, &ia);
    ft_time_domain_plan_info_get(pr, &ir);
    printf("auto plan: %g m (window %g-%g m); reference %g m\n", ia.track_length,
           ia.window_start, ia.window_end, ir.track_length);
    double len[2] = {0.0, 0.0};
    for (int i = 0; i < (light ? 1 : 2); i++) {
        const double V = v[i] / 3.6;
        ft_time_domain_summary sa, sr;
        span h = {INFINITY, -INFINITY, 0};
        if (ft_time_domain_run(pa, V, &sa, on_row, &h) != FT_OK
            || ft_time_domain_run(pr, V, &sr, NULL, NULL) != FT_OK) {
            ftt_fail("%g km/h: %s %s", v[i], ft_time_domain_errmsg(pa), ft_time_domain_errmsg(pr));
            continue;
        }
        len[i] = sa.track_length_m;
        printf("%g km/h: own track %g m; f_max %.6f / %.6f N, f_min %.6f / %.6f N, "
               "f_mean %.6f / %.6f N (auto / 120 m)\n", v[i], sa.track_length_m, sa.f_max_n,
               sr.f_max_n, sa.f_min_n, sr.f_min_n, sa.f_mean_n, sr.f_mean_n);
        if (i == 0)
            ftt_check(sa.track_length_m < ia.track_length - 1.0,
                      "20 km/h: a track of its own (%g m), shorter than the plan's (%g m)",
                      sa.track_length_m, ia.track_length);
        else
            ftt_check(sa.track_length_m == ia.track_length,
                      "150 km/h, the fastest speed: the plan's track (%g m)", sa.track_length_m);
        ftt_check(h.n == sa.steps_window && h.x_lo >= ia.window_start - 1e-9
                      && h.x_hi <= ia.window_end + 1e-9,
                  "%g km/h: the history's %zu positions %.4f-%.4f m in the plan's window", v[i],
                  h.n, h.x_lo, h.x_hi);
        const double range = sr.f_max_n - sr.f_min_n, tol = 1e-3 * range;
        char what[64];
        snprintf(what, sizeof what, "%g km/h f_max against 120 m", v[i]);
        ftt_close(what, sa.f_max_n, sr.f_max_n, 0.0, tol);
        snprintf(what, sizeof what, "%g km/h f_min against 120 m", v[i]);
        ftt_close(what, sa.f_min_n, sr.f_min_n, 0.0, tol);
        snprintf(what, sizeof what, "%g km/h f_mean against 120 m", v[i]);
        ftt_close(what, sa.f_mean_n, sr.f_mean_n, 0.0, tol);
    }
    if (!light)
        ftt_check(len[1] > 2.0 * len[0], "150 km/h needs a longer track (%g m) than 20 km/h (%g m)",
                  len[1], len[0]);

    /* a requested window: the plan's track */
    {
        ft_time_domain_request rq = request(v[0], v[0], 0.0, 0.0);
        rq.rail_surface.kind = FT_TD_SURFACE_SMOOTH;
        ft_time_domain_plan *p = tdt_plan(&cell, &rq);
        if (p) {
            ft_time_domain_plan_info info;
            ft_time_domain_plan_info_get(p, &info);
            ft_time_domain_plan_destroy(p);
            rq.window_start = info.window_start;
            rq.window_end = info.window_start + 0.6;
            p = tdt_plan(&cell, &rq);
        }
        ft_time_domain_summary s;
        if (p && ft_time_domain_run(p, v[0] / 3.6, &s, NULL, NULL) == FT_OK) {
            ft_time_domain_plan_info info;
            ft_time_domain_plan_info_get(p, &info);
            ftt_check(s.track_length_m == info.track_length,
                      "a requested window: the plan's track (%g m)", s.track_length_m);
        } else {
            ftt_fail("a requested window: %s", ft_time_domain_errmsg(p));
        }
        ft_time_domain_plan_destroy(p);
    }
done:
    ft_time_domain_plan_destroy(pa);
    ft_time_domain_plan_destroy(pr);
    ft_cell_free(&cell);
    return ftt_summary("test_td_autolength");
}
