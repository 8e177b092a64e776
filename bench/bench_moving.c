/* floqtrack bench — moving loads on a continuous foundation: a 200 x 200 (V, f) region map
 * (target < 0.5 s) and the damped load-point response map 200 x 200 (target < 5 s), for each
 * beam theory, on a UIC60-like rail on a ballasted-track foundation. Prints the timings; exits
 * non-zero only if a computation fails (timings are reported, not enforced). */
#include <stdio.h>
#include <string.h>

#include "floqtrack/moving_load.h"
#include "ft_test.h"

/* Plan (its time into *t_plan) and execute one map; on failure the message and the plan
 * destroyed (*plan NULL). */
static ft_status map(const char *name, const char *what, const ft_rail *rail,
                     const ft_spring *fnd, const ft_moving_request *rq,
                     ft_moving_continuous_plan **plan, ft_moving_continuous_result *res,
                     double *t_plan)
{
    *plan = NULL;
    const double t0 = ftt_now();
    ft_status st = ft_moving_continuous_plan_create(plan, rail, fnd, rq);
    *t_plan = ftt_now() - t0;
    if (st == FT_OK)
        st = ft_moving_continuous_execute(*plan, res);
    if (st != FT_OK) {
        fprintf(stderr, "bench_moving: %s %s failed (%d): %s\n", name, what, (int)st,
                ft_moving_continuous_errmsg(*plan));
        ft_moving_continuous_plan_destroy(*plan);
        *plan = NULL;
    }
    return st;
}

int main(void)
{
    static const char *const names[] = {"Euler-Bernoulli", "Rayleigh", "Timoshenko"};
    int rc = 0;
    for (int b = 0; b < 3; b++) {
        ft_rail rail = ftt_uic60e1((ft_beam_theory)b);
        rail.loss_factor = 0.01;
        ft_spring fnd = ftt_winkler(0.1, 2.0e4);

        ft_moving_request rq;
        memset(&rq, 0, sizeof rq);
        rq.n_speeds = 200;
        rq.speed_min_m_s = 0.0;
        rq.speed_max_m_s = 1500.0;
        rq.n_freq = 200;
        rq.f_min_hz = 0.0;
        rq.f_max_hz = 2000.0;

        /* region map (with boundaries and critical speeds) */
        rq.outputs = FT_MOVING_OUT_REGIONS | FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL;
        ft_moving_continuous_plan *plan;
        ft_moving_continuous_result res;
        double t_plan;
        if (map(names[b], "region map", &rail, &fnd, &rq, &plan, &res, &t_plan) != FT_OK) {
            rc = 1;
            continue;
        }
        printf("%-15s region map 200 x 200: %.3f s (plan %.3f s, boundaries %.3f s: %zu curves, "
               "%zu points, %zu critical speeds)  target < 0.5 s\n",
               names[b], res.regions_seconds, t_plan, res.boundaries_seconds, res.n_curves,
               res.n_boundary, res.n_critical);
        ft_moving_continuous_result_free(&res);
        ft_moving_continuous_plan_destroy(plan);

        /* damped response map */
        rq.outputs = FT_MOVING_OUT_RESPONSE;
        if (map(names[b], "response map", &rail, &fnd, &rq, &plan, &res, &t_plan) != FT_OK) {
            rc = 1;
            continue;
        }
        double wmax = 0.0;
        for (size_t i = 0; i < res.n_response; i++) {
            wmax = res.response[i].abs_w_under_load_m > wmax ? res.response[i].abs_w_under_load_m
                                                             : wmax;
        }
        printf("%-15s response map 200 x 200: %.3f s (max |w| %.3e m/N)  target < 5 s\n",
               names[b], res.response_seconds, wmax);
        ft_moving_continuous_result_free(&res);
        ft_moving_continuous_plan_destroy(plan);
    }
    return rc;
}
