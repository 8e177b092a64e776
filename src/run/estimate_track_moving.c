/* The estimate of the moving load on two rails (analyses.moving_load with track: {rails: 2};
 * run.h, ft_run_estimate; docs/estimates.md): the periodic two-rail track, its in-phase and
 * out-of-phase families each the one-rail periodic moving-load problem (src/moving/
 * track_moving.c) with the sleepers condensed onto rail 0's fasteners at the ground frequency of
 * every integrand evaluation. Kept apart from estimate.c (the other two-rail analyses' estimates
 * are there). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/parallel.h"

/* Integrand evaluations of one grid point for the work (the one-rail estimate's 2000,
 * estimate.c, took 0.45 of the measured CPU time of studies/two-rail-moving.yaml on beam and on
 * rigid sleepers: 3.4 s and 1.2 s on one thread, load 19 on 2 cores; 3000 splits the
 * difference with an unloaded machine), the workspace's panel count for the memory (the
 * one-rail one), and the frequency the beam sleepers' mesh is sized at: the evaluations'
 * ground frequencies Omega + k V spread over the quadrature panels. */
#define TM_EVALS 3000.0
#define TM_PANEL_POINTS 2000.0
#define TM_SLEEPER_F_HZ 1000.0

void ft__estimate_track_moving(const ft_study *s, const ft_track_cell *tc, int n_threads,
                               ft_estimate *e)
{
    if (e->n_items >= FT_ESTIMATE_MAX_ITEMS)
        return;
    const ft_study_moving *m = &s->moving;
    double nf = 0.0, rail_n = 0.0, sn = 0.0;
    for (size_t i = 0; i < tc->n_sleepers; i++)
        nf += (double)tc->sleepers[i].n_fasteners;
    ft_track_mesh_size(tc, TM_SLEEPER_F_HZ, &rail_n, &sn);
    /* a beam sleeper's dofs (w, psi per node) condensed densely onto its fasteners per type;
     * a rigid one is a few dofs; at most one type a sleeper of the cell */
    const int beam = tc->n_sleepers > 0 && tc->sleepers[0].body.model == FT_SLEEPER_BEAM;
    const double nd = beam ? 2.0 * sn : 4.0, nt = (double)tc->n_sleepers;
    const double pairs = m->pairs == 1 || m->pairs == 2 ? 1.0 : 2.0;
    const double nv = (double)m->speed_points, nfr = (double)m->f_points;
    const double points = pairs * nv * (1.0 + (m->periodic_oscillating ? nfr : 0.0));
    /* each family plans once per thread (ft__mp_plan_create): the one-rail plan's arrays and
     * the condensation's dense matrices of every type */
    const double nthr = (double)(n_threads > 0 ? n_threads : 1);
    const double nw = fmax(1.0, fmin(fmin(nthr, (double)FT__PARALLEL_MAX_THREADS), points));
    ft_estimate_item *it = &e->items[e->n_items++];
    memset(it, 0, sizeof *it);
    snprintf(it->analysis, sizeof it->analysis, "moving_load");
    it->memory_bytes = pairs * nw * (3.0 * TM_PANEL_POINTS * 32.0 + 4.0 * nf * nf * 16.0
                                     + nt * nd * nd * 16.0)
                       + points * 33.0 * 8.0 * 16.0;
    const double eval = 8.0 * nf * nf * nf / 3.0 + 33.0 * 200.0 * nf * nf + 2000.0
                        + nt * 8.0 * nd * nd * nd / 3.0;
    it->work_ops = points * TM_EVALS * eval;
    /* the largest factor: the grid's points against the shipped study's 64, or the sleeper */
    const double grid = points / 64.0, sleeper = beam ? nd / 40.0 : 0.0;
    const char *key = sleeper > grid ? "track.sleeper" : "analyses.moving_load.speed.points";
    snprintf(it->memory_key, sizeof it->memory_key, "%s", key);
    snprintf(it->work_key, sizeof it->work_key, "%s", key);
}
