/* Benchmark of the receptance of the infinite periodic track: 10,000 point receptances of the
 * classic Timoshenko UIC60 track (targets: < 50 ms on one core; with one defect < 200 ms).
 * Run: build/bench/bench_receptance (not a timed test). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static double run(ft_receptance_plan *p, size_t n)
{
    double best = INFINITY;
    for (int r = 0; r < 5; r++) {
        const double t0 = ftt_now();
        double complex a;
        for (size_t i = 0; i < n; i++) {
            const double f = 10.0 * pow(500.0, (double)i / (double)(n - 1));
            if (ft_receptance_eval(p, 2.0 * M_PI * f, 0, &a) != FT_OK) {
                fprintf(stderr, "bench: %s\n", ft_receptance_errmsg(p));
                exit(1);
            }
        }
        const double ms = 1e3 * (ftt_now() - t0);
        best = ms < best ? ms : best;
    }
    return best;
}

int main(void)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support chain = FTT_CHAIN;
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell;
    if (ft_cell_build(&cell, &rail, &chain, NULL, &classic, NULL, 0) != FT_OK)
        return 1;
    const double x = 0.0;
    ft_receptance_plan *p = NULL, *pd = NULL;
    const ft_defect d = {.sleeper = 0, .kind = FT_DEFECT_HANGING, .gap = 1e-3};
    if (ft_receptance_plan_create(&p, &cell, &x, 1, &x, 1, 5000) != FT_OK
        || ft_receptance_plan_create_defects(&pd, &cell, &d, 1, &x, 1, &x, 1, 5000) != FT_OK)
        return 1;
    run(p, 2000); /* warm-up */
    printf("point receptance, classic track   10000 frequencies: %8.2f ms (target < 50 ms)\n",
           run(p, 10000));
    printf("point receptance, hanging sleeper 10000 frequencies: %8.2f ms (target < 200 ms)\n",
           run(pd, 10000));
    ft_receptance_plan_destroy(p);
    ft_receptance_plan_destroy(pd);
    ft_cell_free(&cell);
    return 0;
}
