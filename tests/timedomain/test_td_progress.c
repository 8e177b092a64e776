/* The sweep's progress callback (ft_time_domain_run_all_progress): on two threads it is called
 * once per speed, one call at a time, with done = 1, 2, ..., total, and the summaries equal
 * those of ft_time_domain_run_all bit for bit. */
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"

typedef struct calls {
    size_t n, last, total, bad;
} calls;

static void on_progress(size_t done, size_t total, void *user)
{
    calls *c = user;
    c->bad += done != c->last + 1;
    c->last = done;
    c->total = total;
    c->n++;
}

int main(void)
{
    const ft_rail rail = {.beam = FT_BEAM_TIMOSHENKO, .E = 2.1e11, .second_moment = 3.055e-5,
                          .mass = 60.0, .A = 7.69e-3, .G = 8.1e10, .kappa = 0.4};
    const ft_support chain = {.kind = FT_SUPPORT_ELASTIC, .pad = {120e6, 0.25, 0.0},
                              .has_sleeper = 1, .sleeper_mass = 140.0, .has_ballast = 1,
                              .ballast = {50e6, 1.0, 0.0}};
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell;
    char err[256];
    if (ft_cell_build(&cell, &rail, &chain, NULL, &lay, err, sizeof err) != FT_OK) {
        printf("FAIL cell: %s\n", err);
        return 1;
    }
    const ft_time_domain_request rq = {.speeds = {40, 200, 40, FT_TD_SPEED_KM_H},
                                       .vehicle = {586.0, 7414.0, 0.88e6, 4e3, 9.3e10},
                                       .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION,
                                                        .amplitude = 1e-5, .wavelength = 0.05},
                                       .track_length = 30.0};
    ft_time_domain_plan *p = NULL;
    int failures = 0;
    if (ft_time_domain_plan_create(&p, &cell, &rq) != FT_OK) {
        printf("FAIL plan: %s\n", ft_time_domain_errmsg(p));
        ft_time_domain_plan_destroy(p);
        ft_cell_free(&cell);
        return 1;
    }
    ft_time_domain_summary a[5], b[5];
    calls c = {0, 0, 0, 0};
    if (ft_time_domain_run_all_progress(p, 2, a, on_progress, &c) != FT_OK
        || ft_time_domain_run_all(p, 2, b) != FT_OK) {
        printf("FAIL run: %s\n", ft_time_domain_errmsg(p));
        failures++;
    } else {
        printf("progress: %zu calls, last %zu of %zu, %zu out of order\n", c.n, c.last, c.total,
               c.bad);
        failures += c.n != 5 || c.last != 5 || c.total != 5 || c.bad != 0;
        failures += memcmp(a, b, sizeof a) != 0;
    }
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);
    printf(failures ? "FAIL progress\n" : "progress: all checks passed\n");
    return failures ? 1 : 0;
}
