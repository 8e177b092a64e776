/* floqtrack bench — a constant moving load (Omega = 0) on the classic two-rail track against the
 * one-rail periodic moving load (bench_moving_periodic.c): 200 speeds 50-400 km/h, rel_tol
 * 1e-8, one thread. The one-rail classic UIC60 track (Timoshenko rail, pad 120 MN/m eta 0.25,
 * half-sleeper 140 kg, ballast 50 MN/m eta 1.0, 0.6 m); the two-rail track with the rigid
 * sleeper that half-sleeper stands for and with the concrete beam sleeper of the two-rail checks
 * (tests/two_rail/trt.h), each pair (in phase, out of phase) a family plan. Prints CPU and
 * wall times and the ratios to the one-rail sweep; exits non-zero only if a computation
 * fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "floqtrack/floqtrack.h"
#include "trt.h"

enum { NS = 200 };

static double cpu_now(void) { return (double)clock() / CLOCKS_PER_SEC; }

static ft_moving_periodic_request request(const double *V)
{
    ft_moving_periodic_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds_m_s = V;
    rq.n_speeds = NS;
    rq.force_n = 1e5;
    return rq;
}

/* The sweep of one pair set on the two-rail cell: CPU and wall seconds, evaluations, converged. */
static int two_rail(const char *name, const ft_track_cell *cell, int pairs, const double *V,
                    double one_cpu)
{
    const ft_track_moving_request tq = {.load = request(V), .pairs = pairs};
    const double c0 = cpu_now(), t0 = ftt_now();
    ft_track_moving_plan *p = NULL;
    ft_track_moving_result res;
    if (ft_track_moving_plan_create(&p, cell, &tq) != FT_OK
        || ft_track_moving_execute(p, &res) != FT_OK) {
        fprintf(stderr, "bench_track_moving: %s: %s\n", name, p ? ft_track_moving_errmsg(p)
                                                              : ft_errmsg());
        ft_track_moving_plan_destroy(p);
        return 1;
    }
    const double cpu = cpu_now() - c0, wall = ftt_now() - t0;
    size_t nev = 0, nconv = 0, npts = 0;
    for (int i = 0; i < 2; i++)
        if (res.has[i]) {
            nev += res.pair[i].n_eval;
            for (size_t k = 0; k < NS; k++)
                nconv += (size_t)res.pair[i].points[k].converged;
            npts += NS;
        }
    printf("  %-44s CPU %7.2f s (x %.2f of one rail), wall %7.2f s, %.0f evaluations a "
           "speed and pair, %zu/%zu converged\n", name, cpu, cpu / one_cpu, wall,
           (double)nev / (double)npts, nconv, npts);
    ft_track_moving_result_free(&res);
    ft_track_moving_plan_destroy(p);
    return nconv == npts ? 0 : 1;
}

int main(void)
{
    const ft_rail r = FTT_UIC60;
    const ft_support half = FTT_CHAIN;
    const ft_layout L = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell c;
    char err[256];
    if (ft_cell_build(&c, &r, &half, NULL, &L, err, sizeof err) != FT_OK) {
        fprintf(stderr, "bench_track_moving: %s\n", err);
        return 1;
    }
    double V[NS];
    for (int i = 0; i < NS; i++)
        V[i] = 50.0 / 3.6 + (400.0 - 50.0) / 3.6 * i / (NS - 1);
    const ft_moving_periodic_request rq = request(V);
    const double c0 = cpu_now(), t0 = ftt_now();
    ft_moving_periodic_plan *p = NULL;
    ft_moving_periodic_result res;
    if (ft_moving_periodic_plan_create(&p, &c, &rq) != FT_OK
        || ft_moving_periodic_execute(p, &res) != FT_OK) {
        fprintf(stderr, "bench_track_moving: one rail: %s\n", ft_moving_periodic_errmsg(p));
        return 1;
    }
    const double one_cpu = cpu_now() - c0, one_wall = ftt_now() - t0;
    printf("moving constant load, classic 0.6 m, Timoshenko UIC60, %d speeds 50-400 km/h, "
           "rel_tol 1e-8, one thread:\n", NS);
    printf("  %-44s CPU %7.2f s, wall %7.2f s, %.0f evaluations a speed\n",
           "one rail (half-sleeper)", one_cpu, one_wall, (double)res.n_eval / NS);
    ft_moving_periodic_result_free(&res);
    ft_moving_periodic_plan_destroy(p);
    ft_cell_free(&c);

    const ft_support pad = trt_pad();
    ft_track rigid = {.gauge = TRT_GAUGE}, beam = {.gauge = TRT_GAUGE};
    rigid.sleeper = trt_rigid(&half);
    beam.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    ft_track_cell cr = trt_cell(&r, &pad, &L, &rigid), cb = trt_cell(&r, &pad, &L, &beam);
    int rc = 0;
    rc |= two_rail("two rails, rigid sleepers, in-phase pair", &cr, FT_TRACK_MOVING_IN_PHASE, V,
                   one_cpu);
    rc |= two_rail("two rails, rigid sleepers, both pairs", &cr, 0, V, one_cpu);
    rc |= two_rail("two rails, beam sleepers, in-phase pair", &cb, FT_TRACK_MOVING_IN_PHASE, V,
                   one_cpu);
    rc |= two_rail("two rails, beam sleepers, both pairs", &cb, 0, V, one_cpu);
    ft_track_cell_free(&cr);
    ft_track_cell_free(&cb);
    return rc;
}
