/* floqtrack bench — a constant moving load (Omega = 0) on the classic UIC60 track (Timoshenko
 * rail E 2.1e11, I 3.055e-5, 60 kg/m, A 7.69e-3, G 8.1e10, kappa 0.4, loss 0.02; pad 120 MN/m
 * eta 0.25; sleeper 140 kg; ballast 50 MN/m eta 1.0; 0.6 m): the load-point response against
 * 200 speeds, target < 5 s on 2 cores. One plan per thread (plans are not shared), the speeds
 * split between the threads. Prints the timings for 1 and 2 threads over 50-400 km/h and, for
 * orientation, over 10-600 m/s (through the track's critical speed); exits non-zero only if a
 * computation fails (timings are reported, not enforced). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/moving_periodic.h"
#include "ft_test.h"

typedef struct job {
    const ft_cell *cell;
    const double *speeds;
    size_t n;
    ft_moving_periodic_result res;
    ft_status st;
} job;

static void *run(void *arg)
{
    job *j = arg;
    ft_moving_periodic_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds_m_s = j->speeds;
    rq.n_speeds = j->n;
    rq.force_n = 1e5;
    ft_moving_periodic_plan *p = NULL;
    j->st = ft_moving_periodic_plan_create(&p, j->cell, &rq);
    if (j->st == FT_OK)
        j->st = ft_moving_periodic_execute(p, &j->res);
    ft_moving_periodic_plan_destroy(p);
    return NULL;
}

/* Run the speeds on nt threads; wall time in *wall; the results of every thread in jobs. */
static int sweep(const ft_cell *c, const double *V, size_t n, int nt, job *jobs, double *wall)
{
    pthread_t th[2];
    const double t0 = ftt_now();
    size_t off = 0;
    for (int t = 0; t < nt; t++) {
        const size_t cnt = (n - off) / (size_t)(nt - t);
        jobs[t] = (job){c, V + off, cnt, {0}, FT_OK};
        off += cnt;
        if (pthread_create(&th[t], NULL, run, &jobs[t]) != 0)
            return -1;
    }
    for (int t = 0; t < nt; t++)
        pthread_join(th[t], NULL);
    *wall = ftt_now() - t0;
    for (int t = 0; t < nt; t++)
        if (jobs[t].st != FT_OK)
            return -1;
    return 0;
}

int main(void)
{
    const ft_rail r = FTT_UIC60;
    const ft_support s = FTT_CHAIN;
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = FT_LAYOUT_CLASSIC;
    L.spacing = 0.6;
    ft_cell c;
    char err[256];
    if (ft_cell_build(&c, &r, &s, NULL, &L, err, sizeof err) != FT_OK) {
        fprintf(stderr, "bench_moving_periodic: %s\n", err);
        return 1;
    }
    enum { NS = 200 };
    double V[NS];
    int rc = 0;
    for (int range = 0; range < 2; range++) {
        const double v0 = range == 0 ? 50.0 / 3.6 : 10.0, v1 = range == 0 ? 400.0 / 3.6 : 600.0;
        for (int i = 0; i < NS; i++)
            V[i] = v0 + (v1 - v0) * i / (NS - 1);
        double wall[2];
        job jobs[2][2];
        for (int nt = 1; nt <= 2; nt++) {
            if (sweep(&c, V, NS, nt, jobs[nt - 1], &wall[nt - 1]) != 0) {
                fprintf(stderr, "bench_moving_periodic: a sweep failed\n");
                return 1;
            }
        }
        /* figures from the 2-thread run */
        size_t nev = 0, nconv = 0;
        double emax = 0.0, modmax = 0.0, vmod = 0.0, wmax = 0.0, vw = 0.0;
        for (int t = 0; t < 2; t++) {
            const ft_moving_periodic_result *res = &jobs[1][t].res;
            nev += res->n_eval;
            for (size_t i = 0; i < res->n_speeds; i++) {
                const ft_moving_periodic_point *q = &res->points[i];
                nconv += (size_t)q->converged;
                emax = fmax(emax, q->quad_error_m / q->abs_mean_m);
                if (q->modulation > modmax) {
                    modmax = q->modulation;
                    vmod = q->speed_m_s;
                }
                if (q->abs_max_m > wmax) {
                    wmax = q->abs_max_m;
                    vw = q->speed_m_s;
                }
            }
        }
        printf("moving load, periodic track (Timoshenko UIC60, classic 0.6 m), %d speeds "
               "%.1f-%.1f m/s, f = 0, rel_tol 1e-8:\n", NS, v0, v1);
        printf("  1 thread %.3f s, 2 threads %.3f s (target < 5 s on 2 cores); %.0f integrand "
               "evaluations per speed; %zu/%d converged, largest error estimate %.2g of |W0|\n",
               wall[0], wall[1], (double)nev / NS, nconv, NS, emax);
        printf("  largest max|w| %.4f mm at %.1f m/s; largest modulation %.2f %% at %.1f m/s "
               "(F = 100 kN)\n", wmax * 1e3, vw, modmax * 100.0, vmod);
        if (nconv != NS)
            rc = 1;
        for (int nt = 0; nt < 2; nt++)
            for (int t = 0; t <= nt; t++)
                ft_moving_periodic_result_free(&jobs[nt][t].res);
    }
    ft_cell_free(&c);
    return rc;
}
