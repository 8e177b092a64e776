/* Benchmark of the band solver: prints solver times for the cells the issue names.
 * Run: build/bench/bench_bands   (not a timed test; figures go into the closing notes) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;

/* Median of `reps` timings of the frequency sweep alone (solver time). */
static double sweep_ms(const ft_cell *cell, size_t n, double f_max, int reps)
{
    ft_floquet *fq = NULL;
    const ft_floquet_options o = {.f_max_hz = f_max};
    if (ft_floquet_create(&fq, cell, &o) != FT_OK) {
        fprintf(stderr, "bench: %s\n", ft_floquet_errmsg(fq));
        exit(1);
    }
    double best[16];
    for (int r = 0; r < reps && r < 16; r++) {
        const double t0 = ftt_now();
        ft_bloch_wave w[2];
        for (size_t i = 0; i < n; i++) {
            const double f = 10.0 + (f_max - 10.0) * (double)i / (double)(n - 1);
            if (ft_floquet_solve(fq, 2.0 * M_PI * f, 0, w) != FT_OK) {
                fprintf(stderr, "bench: %s\n", ft_floquet_errmsg(fq));
                exit(1);
            }
        }
        best[r] = 1e3 * (ftt_now() - t0);
    }
    ft_floquet_destroy(fq);
    for (int i = 0; i < reps; i++)
        for (int j = i + 1; j < reps; j++)
            if (best[j] < best[i]) {
                double t = best[i]; best[i] = best[j]; best[j] = t;
            }
    return best[reps / 2];
}

static void report(const char *name, const ft_layout *layout, const ft_support *s, size_t n,
                   double f_max, double target_ms)
{
    ft_cell cell;
    char err[256];
    if (ft_cell_build(&cell, &uic60, s, NULL, layout, err, sizeof err) != FT_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
    const double ms = sweep_ms(&cell, n, f_max, 7);
    printf("%-34s %6zu frequencies to %5.0f Hz: %9.2f ms  (target < %g ms)\n", name, n, f_max, ms,
           target_ms);
    ft_cell_free(&cell);
}

static int cmp_ms(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The whole band analysis (ft_bands_execute: the sweep, the edge scan and bisection) of the
 * classic track over 10,000 frequencies on 1 and 2 threads: median of 7 of each, interleaved. */
static void analysis_threads(const ft_layout *layout)
{
    ft_cell cell;
    if (ft_cell_build(&cell, &uic60, &chain, NULL, layout, NULL, 0) != FT_OK)
        exit(1);
    double solve[2][7], edges[2][7];
    for (int r = 0; r < 7; r++)
        for (int t = 0; t < 2; t++) {
            ft_bands_request rq;
            ft_bands_request_defaults(&rq);
            rq.f_min = 10.0;
            rq.f_max = 3000.0;
            rq.points = 10000;
            rq.n_threads = t + 1;
            ft_bands_plan *plan = NULL;
            ft_bands_result res;
            if (ft_bands_plan_create(&plan, &cell, &rq) != FT_OK
                || ft_bands_execute(plan, &res) != FT_OK) {
                fprintf(stderr, "bench: %s\n", ft_bands_errmsg(plan));
                exit(1);
            }
            solve[t][r] = 1e3 * res.solve_seconds;
            edges[t][r] = 1e3 * res.edges_seconds;
            ft_bands_result_free(&res);
            ft_bands_plan_destroy(plan);
        }
    for (int t = 0; t < 2; t++) {
        qsort(solve[t], 7, sizeof solve[t][0], cmp_ms);
        qsort(edges[t], 7, sizeof edges[t][0], cmp_ms);
        printf("band analysis, classic, 10000 frequencies, %d thread%s: sweep %6.2f ms, edges "
               "%6.2f ms (medians of 7)\n", t + 1, t ? "s" : " ", solve[t][3], edges[t][3]);
    }
    ft_cell_free(&cell);
}

int main(void)
{
    ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    /* warm-up: the first sweep of a process pays for page faults and clock ramp-up */
    {
        ft_cell cell;
        if (ft_cell_build(&cell, &uic60, &chain, NULL, &classic, NULL, 0) == FT_OK) {
            (void)sweep_ms(&cell, 10000, 3000.0, 3);
            ft_cell_free(&cell);
        }
    }
    report("classic, Timoshenko", &classic, &chain, 10000, 3000.0, 20.0);
    analysis_threads(&classic);
    ft_layout bi = {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.5, 0.7}};
    report("bi-periodic 0.5/0.7, Timoshenko", &bi, &chain, 10000, 3000.0, 50.0);
    ft_support df = chain;
    df.sleeper_mass = 200.0;
    df.sleeper_pitch_inertia = 4.0;
    ft_layout dfl = {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65, .fastener_gap = 0.25};
    report("double-fastener, Timoshenko", &dfl, &df, 10000, 3000.0, 50.0);
    enum { N = 100 };
    ft_custom_support sup[N];
    for (int i = 0; i < N; i++) {
        sup[i].x = 0.6 * i;
        sup[i].support = chain;
    }
    ft_layout custom = {.kind = FT_LAYOUT_CUSTOM, .period = 0.6 * N, .n_custom = N, .custom = sup};
    report("custom supercell, 100 supports", &custom, &chain, 1000, 5000.0, 2000.0);
    return 0;
}
