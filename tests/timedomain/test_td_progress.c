/* The sweep's progress callback (ft_time_domain_run_all_progress): on two threads it is called
 * once per speed, one call at a time, with done = 1, 2, ..., total, and the summaries equal
 * those of ft_time_domain_run_all bit for bit. */
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "tdtest.h"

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
    ft_rail rail = FTT_UIC60;
    rail.loss_factor = 0.0; /* the undamped rail */
    const ft_support chain = FTT_CHAIN;
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&rail, &chain, NULL, &lay);
    const ft_time_domain_request rq = {.speeds = {40, 200, 40, FT_TD_SPEED_KM_H},
                                       .vehicle = FTT_WHEEL,
                                       .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION,
                                                        .amplitude = 1e-5, .wavelength = 0.05},
                                       .track_length = 30.0,
                                       .run_in = 2.8}; /* short: only the bookkeeping is tested */
    ft_time_domain_plan *p = tdt_plan(&cell, &rq);
    if (!p) {
        ft_cell_free(&cell);
        return ftt_summary("progress");
    }
    ft_time_domain_summary a[5], b[5];
    calls c = {0, 0, 0, 0};
    if (ft_time_domain_run_all_progress(p, 2, a, on_progress, &c) != FT_OK
        || ft_time_domain_run_all(p, 2, b) != FT_OK) {
        ftt_fail("run: %s", ft_time_domain_errmsg(p));
    } else {
        ftt_check(c.n == 5 && c.last == 5 && c.total == 5 && c.bad == 0,
                  "progress: %zu calls, last %zu of %zu, %zu out of order", c.n, c.last, c.total,
                  c.bad);
        ftt_check(memcmp(a, b, sizeof a) == 0,
                  "progress: the summaries equal ft_time_domain_run_all's bit for bit");
    }
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);
    return ftt_summary("progress");
}
