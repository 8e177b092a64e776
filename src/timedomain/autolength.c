/* The track length chosen from the track's decay when the request leaves track_length at 0
 * (docs/theory-time-domain.md, "Track length from the decay"): per speed, the result window
 * lies at least D = AUTO_ROUND_TRIP_DB / (2 alpha) from each absorbing layer, alpha the decay
 * (dB/m) of the least attenuated Bloch wave (floquet.h) at the frequencies the speed excites;
 * a moving run then uses a track of that length of its own (moving.c) instead of the plan's. */
#include "timedomain/td_run.h"
#include "floqtrack/floquet.h"
#include "util/error.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The attenuation a wave must gather from the result window to a layer and back. The default
 * layers absorb about 27 dB: on studies/corrugation.yaml at 100-200 km/h (0.5 dB/m) the
 * window's forces move by 4.7e-3 of the force range between 120 m and 60 m tracks (window
 * 20 m from the layers) and by 1e-3 between 120 m and 90 m (33 m), i.e. -(27 dB + the round
 * trip). 47 dB more puts the reflections near -74 dB, 2e-4 of the force range: a fifth of the
 * 1e-3 the issue allows against the former fixed 120 m (which it reproduces at 0.5 dB/m). */
#define AUTO_ROUND_TRIP_DB 47.0
/* Frequencies up to AUTO_F_MARGIN times the excitation of the surface at a speed (and at least
 * AUTO_F_FLOOR_HZ, the P2 band of the start) count as excited. */
#define AUTO_F_MARGIN 1.25
#define AUTO_F_FLOOR_HZ 100.0
/* The decay is sampled every AUTO_DF_HZ (at most AUTO_MAX_FREQS samples) from AUTO_DF_HZ. */
#define AUTO_DF_HZ 5.0
#define AUTO_MAX_FREQS 1024
/* No window is placed further than this from a layer (an undamped track does not decay). */
#define AUTO_MAX_DISTANCE 100.0

static double excited_hz(const ft_time_domain_request *rq, double V)
{
    const double lmin = ft__td_surface_shortest_wavelength(&rq->rail_surface);
    const double f = isfinite(lmin) && lmin > 0.0 ? V / lmin : 0.0;
    return AUTO_F_MARGIN * fmax(f, AUTO_F_FLOOR_HZ);
}

ft_status ft__td_auto_decay(ft_time_domain_plan *p, const ft_cell *cell,
                            const ft_time_domain_request *rq)
{
    const size_t nsp = ft_time_domain_speed_count(&rq->speeds);
    double f_top = 0.0;
    for (size_t i = 0; i < nsp; i++)
        f_top = fmax(f_top, excited_hz(rq, ft_time_domain_speed_m_s(&rq->speeds, i)));
    size_t n = (size_t)ceil(f_top / AUTO_DF_HZ);
    n = n < 1 ? 1 : n > AUTO_MAX_FREQS ? AUTO_MAX_FREQS : n;
    const double df = f_top / (double)n;
    p->decay_db = malloc(n * sizeof *p->decay_db);
    if (!p->decay_db)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    p->n_decay = n;
    p->decay_df = df;
    ft_floquet *fq = NULL;
    const ft_floquet_options o = {.f_max_hz = f_top};
    ft_status st = ft_floquet_create(&fq, cell, &o);
    if (st != FT_OK)
        return ft__td_fail(p, st, "track_length from the decay: %s", ft_errmsg());
    ft_bloch_wave w[8];
    const double per_m = 20.0 / log(10.0) / cell->period;
    double run_min = INFINITY;
    for (size_t k = 0; k < n && st == FT_OK; k++) {
        st = ft_floquet_solve(fq, 2.0 * M_PI * df * (double)(k + 1), 0, w);
        /* the least attenuated wave comes first; decay_db[k] the least decay up to f_k */
        if (st == FT_OK)
            run_min = fmin(run_min, -per_m * creal(w[0].mu));
        p->decay_db[k] = run_min;
    }
    if (st != FT_OK)
        st = ft__td_fail(p, st, "track_length from the decay: %s", ft_floquet_errmsg(fq));
    ft_floquet_destroy(fq);
    return st;
}

double ft__td_auto_length(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V)
{
    const double P = p->cell.period;
    const double f = excited_hz(rq, V);
    size_t k = (size_t)ceil(f / p->decay_df - 1e-9);
    k = k < 1 ? 1 : k > p->n_decay ? p->n_decay : k;
    const double alpha = p->decay_db[k - 1];
    const double D = alpha > 0.0 ? fmin(AUTO_MAX_DISTANCE, AUTO_ROUND_TRIP_DB / (2.0 * alpha))
                                 : AUTO_MAX_DISTANCE;
    const double run_in = ft__td_run_in(p, rq, V);
    /* the window in the middle: D (and the run-in and a period) on its left, D on its right,
     * a layer beyond each (ft__td_ends: the request's or min(10 m, 0.15 L)), two periods for
     * the window's rounding onto a support */
    const double M = fmax(D, run_in + P), core = 3.0 * P + 2.0 * M;
    double L;
    if (rq->no_absorbing)
        L = core;
    else if (rq->absorbing_length > 0.0)
        L = core + 2.0 * rq->absorbing_length;
    else
        L = 0.15 * (core / 0.7) < 10.0 ? core / 0.7 : core + 20.0;
    return P * ceil((L + 2.0 * P) / P - 1e-9);
}

ft_status ft__td_auto_track_length(ft_time_domain_plan *p, const ft_cell *cell,
                                   const ft_time_domain_request *rq, double *L)
{
    *L = 0.0;
    const ft_status st = ft__td_auto_decay(p, cell, rq);
    if (st != FT_OK)
        return st;
    const size_t nsp = ft_time_domain_speed_count(&rq->speeds);
    for (size_t i = 0; i < nsp; i++)
        *L = fmax(*L, ft__td_auto_length(p, rq, ft_time_domain_speed_m_s(&rq->speeds, i)));
    return FT_OK;
}
