/* Benchmark of the two-rail time domain (docs/theory-two-rail-time-domain.md; issue 15, the
 * speed target): the 20-speed corrugation sweep 10..200 km/h (0.010 mm, 50 mm, on both rails)
 * of bench_time_domain's sweep, once on the one-rail track with the half-sleeper and once on
 * the two-rail classic track on the rigid sleepers it stands for, a wheelset of two such
 * wheels; both on two threads. Target: the two-rail sweep in under 3x the one-rail sweep's
 * time. Also the same two-rail sweep with both rails in one system (no_split), for the record.
 * Prints the times and the wheel-0 contact forces of both (equal: the symmetric family is the
 * one-rail track).
 * Run: build/bench/bench_track_time_domain   (not a timed test) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"
#include "floqtrack/floqtrack.h"
#include "trt.h"

#define NS 20

int main(int argc, char **argv)
{
    (void)argc;
    bench_one_blas_thread(argv);
    const ft_rail uic60 = bench_undamped_uic60();
    const ft_support chain = FTT_CHAIN, pad = trt_pad();
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_cell one = ftt_cell_or_exit(&uic60, &chain, NULL, &lay);
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_rigid(&chain);
    const ft_track_cell two = trt_cell(&uic60, &pad, &lay, &tk);
    const ft_time_domain_surface corr = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = 1e-5,
                                         .wavelength = 0.05};
    const ft_time_domain_speeds speeds = {10.0, 200.0, 10.0, FT_TD_SPEED_KM_H};
    const ft_time_domain_request r1 = {.speeds = speeds, .vehicle = FTT_WHEEL,
                                       .rail_surface = corr, .track_length = 60.0};
    ft_track_td_request r2 = {.speeds = speeds, .surface = {corr, corr}, .track_length = 60.0};
    r2.wheelset.side = r1.vehicle;

    double t0 = ftt_now(), c0 = ftt_cpu_now();
    ft_time_domain_plan *p1 = NULL;
    ft_time_domain_summary s1[NS];
    if (ft_time_domain_plan_create(&p1, &one, &r1) != FT_OK
        || ft_time_domain_run_all(p1, 2, s1) != FT_OK) {
        fprintf(stderr, "bench: one rail: %s\n", ft_time_domain_errmsg(p1));
        return 1;
    }
    const double t_one = ftt_now() - t0, c_one = ftt_cpu_now() - c0;

    ft_track_td_summary s2[NS], s3[NS];
    double t_two[2], c_two[2];
    size_t dofs[2];
    for (int k = 0; k < 2; k++) {
        r2.no_split = k;
        t0 = ftt_now();
        c0 = ftt_cpu_now();
        ft_track_td_plan *p2 = NULL;
        if (ft_track_td_plan_create(&p2, &two, &r2) != FT_OK
            || ft_track_td_run_all(p2, 2, k ? s3 : s2, NULL, NULL, NULL, NULL) != FT_OK) {
            fprintf(stderr, "bench: two rails: %s\n", ft_errmsg());
            return 1;
        }
        t_two[k] = ftt_now() - t0;
        c_two[k] = ftt_cpu_now() - c0;
        ft_track_td_plan_info info;
        ft_track_td_plan_info_get(p2, &info);
        dofs[k] = info.n_dofs;
        ft_track_td_plan_destroy(p2);
    }
    ft_time_domain_plan_info i1;
    ft_time_domain_plan_info_get(p1, &i1);
    printf("one rail:            %.3f s wall, %.3f s CPU (%zu dofs)\n", t_one, c_one, i1.n_dofs);
    printf("two rails (split):   %.3f s wall, %.3f s CPU (%zu dofs): %.2fx the one-rail wall "
           "time, %.2fx its CPU time (target < 3x)\n", t_two[0], c_two[0], dofs[0],
           t_two[0] / t_one, c_two[0] / c_one);
    printf("two rails (coupled): %.3f s wall, %.3f s CPU (%zu dofs): %.2fx wall, %.2fx CPU\n",
           t_two[1], c_two[1], dofs[1], t_two[1] / t_one, c_two[1] / c_one);
    printf("speed_kmh,one_rail_f_max_n,two_rail_f_max_n,coupled_f_max_n,one_rail_f_min_n,"
           "two_rail_f_min_n\n");
    for (int i = 0; i < NS; i++)
        printf("%.0f,%.1f,%.1f,%.1f,%.1f,%.1f\n", s1[i].speed_kmh, s1[i].f_max_n,
               s2[i].wheel[0].f_max_n, s3[i].wheel[0].f_max_n, s1[i].f_min_n,
               s2[i].wheel[0].f_min_n);
    ft_time_domain_plan_destroy(p1);
    ft_cell one_c = one;
    ft_cell_free(&one_c);
    ft_track_cell two_c = two;
    ft_track_cell_free(&two_c);
    return 0;
}
