/* tests/timedomain — what the time-domain tests share besides tests/common/ft_test.h. */
#ifndef FT_TDTEST_H
#define FT_TDTEST_H

#include "floqtrack/time_domain.h"
#include "ft_test.h"

/* ft_time_domain_plan_create, or a counted failure ("plan: why") and NULL. */
static inline ft_time_domain_plan *tdt_plan(const ft_cell *cell, const ft_time_domain_request *rq)
{
    ft_time_domain_plan *p = NULL;
    if (ft_time_domain_plan_create(&p, cell, rq) != FT_OK) {
        ftt_fail("plan: %s", ft_time_domain_errmsg(p));
        ft_time_domain_plan_destroy(p);
        return NULL;
    }
    return p;
}

/* The standard track of the checks: UIC60 on the pad-sleeper-ballast chain, 0.6 m classic. */
static inline ft_cell tdt_standard_cell(void)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support chain = FTT_CHAIN;
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    return ftt_cell_or_exit(&rail, &chain, NULL, &classic);
}

#endif
