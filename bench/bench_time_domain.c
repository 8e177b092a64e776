/* Benchmark of the time-domain module (docs/theory-time-domain.md):
 *  1. 50,000 time steps of a wheel on a 120 m track (200 sleepers), one core;
 *  2. the 20-speed corrugation sweep 10..200 km/h over a 0.010 mm, 50 mm corrugation on the
 *     standard UIC60 track (seed 002 Fig. 7), two threads.
 * Prints the figures (wall and CPU time, per step, peak memory) and the contact_vs_speed table.
 * Run: build/bench/bench_time_domain   (not a timed test) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "floqtrack/floqtrack.h"
#include "bench.h"
#include "floqtrack/time_domain.h"

static const ft_support chain = FTT_CHAIN;

static ft_time_domain_request sweep_request(double length)
{
    const ft_time_domain_request rq = {
        .speeds = {10.0, 200.0, 10.0, FT_TD_SPEED_KM_H},
        .vehicle = FTT_WHEEL,
        .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = 1e-5,
                         .wavelength = 0.05},
        .track_length = length};
    return rq;
}

static ft_time_domain_plan *plan_or_die(const ft_cell *cell, const ft_time_domain_request *rq)
{
    ft_time_domain_plan *p = NULL;
    if (ft_time_domain_plan_create(&p, cell, rq) != FT_OK) {
        fprintf(stderr, "bench: %s\n", ft_time_domain_errmsg(p));
        exit(1);
    }
    return p;
}

int main(int argc, char **argv)
{
    (void)argc;
    bench_one_blas_thread(argv);
    const ft_rail uic60 = bench_undamped_uic60();
    ft_cell cell;
    char err[256];
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    if (ft_cell_build(&cell, &uic60, &chain, NULL, &lay, err, sizeof err) != FT_OK) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }

    /* 1. 50,000 steps on 120 m */
    ft_time_domain_request rq = sweep_request(120.0);
    ft_time_domain_plan *p = plan_or_die(&cell, &rq);
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(p, &info);
    const double V = 100.0 / 3.6, run_in = 2.0;
    rq.run_in = run_in;
    rq.window_start = info.window_start;
    rq.window_end = info.window_start - run_in + 50000.0 * V * info.dt_s - 1e-9 * V * info.dt_s;
    ft_time_domain_plan_destroy(p);
    double t0 = ftt_now(), c0 = ftt_cpu_now();
    p = plan_or_die(&cell, &rq);
    const double t_plan = ftt_now() - t0;
    ft_time_domain_plan_info_get(p, &info);
    ft_time_domain_summary s;
    t0 = ftt_now();
    c0 = ftt_cpu_now();
    if (ft_time_domain_run(p, V, &s, NULL, NULL) != FT_OK) {
        fprintf(stderr, "bench: %s\n", ft_time_domain_errmsg(p));
        return 1;
    }
    const double t_run = ftt_now() - t0, c_run = ftt_cpu_now() - c0;
    printf("1. %zu steps, %.0f m track (%zu sleepers, %zu elements of %.3f m, %zu dofs), "
           "dt %.3g s, f_max %.0f Hz\n", s.steps_total, info.track_length, info.n_supports,
           info.n_elements, info.element_max, info.n_dofs, info.dt_s, info.f_max_hz);
    printf("   plan %.3f s; run %.3f s wall, %.3f s CPU: %.2f us per step (target < 1 s)\n",
           t_plan, t_run, c_run, 1e6 * c_run / (double)s.steps_total);
    ft_time_domain_plan_destroy(p);

    /* 2. the sweep */
    const double length = 60.0;
    rq = sweep_request(length);
    t0 = ftt_now();
    c0 = ftt_cpu_now();
    p = plan_or_die(&cell, &rq);
    const size_t ns = ft_time_domain_speed_count(&rq.speeds);
    ft_time_domain_summary sum[32];
    if (ft_time_domain_run_all(p, 2, sum) != FT_OK) {
        fprintf(stderr, "bench: %s\n", ft_time_domain_errmsg(p));
        return 1;
    }
    const double t_sweep = ftt_now() - t0, c_sweep = ftt_cpu_now() - c0;
    ft_time_domain_plan_info_get(p, &info);
    size_t steps = 0;
    for (size_t i = 0; i < ns; i++)
        steps += sum[i].steps_total;
    printf("2. corrugation sweep, %zu speeds on a %.0f m track (%zu dofs), window [%.2f, %.2f] m, "
           "%zu steps in all\n", ns, info.track_length, info.n_dofs, info.window_start,
           info.window_end, steps);
    printf("   %.3f s wall on 2 threads, %.3f s CPU (target < 5 s)\n", t_sweep, c_sweep);
    printf("speed_kmh,f_min_n,f_max_n,f_mean_n,f_static_n,contact_lost\n");
    for (size_t i = 0; i < ns; i++)
        printf("%.1f,%.1f,%.1f,%.1f,%.1f,%d\n", sum[i].speed_kmh, sum[i].f_min_n, sum[i].f_max_n,
               sum[i].f_mean_n, sum[i].f_static_n, sum[i].contact_lost);
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("peak memory (max RSS) %.1f MB (target < 200 MB)\n", (double)ru.ru_maxrss / 1024.0);
    return 0;
}
