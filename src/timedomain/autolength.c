/* The track length chosen from the track's decay when the request leaves track_length at 0
 * (docs/theory-time-domain.md, "Track length from the decay"): per speed, the result window
 * lies at least D = AUTO_ROUND_TRIP_DB / (2 alpha) from each absorbing layer, alpha the decay
 * (dB/m) of the least attenuated Bloch wave (floquet.h) at the frequencies the speed excites;
 * a moving run then uses a track of that length of its own (moving.c) instead of the plan's. */
#include "timedomain/td_run.h"
#include "floqtrack/floquet.h"
#include "floqtrack/receptance.h"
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

/* ---- the run-in (moving.c, "The damped start") ------------------------------------------- */

/* The wheel's mode on the track, the start's ring: the lowest frequency in (START_F_LO,
 * START_F_HI) Hz at which the wheel mass meets the track's point receptance alpha and the
 * linearised Hertz spring k_H = 1.5 C_H^(2/3) P0^(1/3) (Thompson 2009) in resonance,
 * M_w omega^2 Re(alpha + 1 / k_H) = 1; the body hangs on its soft suspension (1.7 Hz) and is
 * left out. Above a support and at mid-span of the first bay. */
#define START_F_LO 5.0
#define START_F_HI 300.0
/* A speed's sleeper passing V / period, or its second or third harmonic, within START_BAND of
 * the mode (relative) resonates: the mode's forced response builds up with its own, light
 * damping, which no start can shorten; such a speed keeps the former undamped 0.3 s. On
 * studies/corrugation.yaml (mode ~50 Hz) the damped 0.15 s missed a 2.4 s run-in by 2e-2 of
 * the force range at 120 km/h, 2e-3 at 60 km/h (the second harmonic). */
#define START_BAND 0.35
/* The damped start is for the wheel's mode on the track (P2-like, 30-100 Hz, damped by the
 * pads and the ballast); a mode above START_MODE_MAX_HZ is the wheel on its contact spring
 * over a rail that hardly yields (studies/corrugation-rigid-rail.yaml: 240 Hz), which no
 * mapping of the track's loss factors damps: such a track keeps the undamped 0.3 s. */
#define START_MODE_MAX_HZ 150.0

static double mode_at(ft_receptance_plan *rp, double M, double kH)
{
    double g_prev = -1.0;
    for (double f = START_F_LO; f <= START_F_HI; f += 1.0) {
        const double w = 2.0 * M_PI * f;
        ft_complex a;
        if (ft_receptance_eval(rp, w, 1, &a) != FT_OK)
            return 0.0;
        const double g = M * w * w * (creal(a) + 1.0 / kH) - 1.0;
        if (g >= 0.0 && g_prev < 0.0 && f > START_F_LO)
            return f - g / (g - g_prev); /* linear between the samples */
        g_prev = g;
    }
    return 0.0;
}

void ft__td_start_mode(ft_time_domain_plan *p, const ft_cell *cell, const ft_time_domain_request *rq)
{
    p->start_hz[0] = p->start_hz[1] = 0.0;
    if (rq->run_in > 0.0)
        return;
    const ft_time_domain_vehicle *v = &rq->vehicle;
    const double g = rq->gravity > 0.0 ? rq->gravity : 9.81;
    const double P0 = (v->wheel_mass + v->body_mass) * g;
    const double kH = 1.5 * pow(v->hertz_constant, 2.0 / 3.0) * cbrt(P0);
    const double x0 = cell->continuous || !cell->n_bodies ? 0.0 : cell->bodies[0].x[0];
    const double xs[2] = {x0, x0 + 0.5 * cell->period};
    for (int k = 0; k < 2; k++) {
        ft_receptance_plan *rp = NULL;
        if (ft_receptance_plan_create(&rp, cell, &xs[k], 1, &xs[k], 1, START_F_HI) == FT_OK)
            p->start_hz[k] = mode_at(rp, v->wheel_mass, kH);
        ft_receptance_plan_destroy(rp);
    }
    ft__error_clear(); /* a failed receptance leaves the former run-in, not an error */
    if (!(p->start_hz[0] > 0.0) || !(p->start_hz[1] > 0.0) || p->start_hz[0] > START_MODE_MAX_HZ
        || p->start_hz[1] > START_MODE_MAX_HZ)
        p->start_hz[0] = p->start_hz[1] = 0.0;
}

int ft__td_start_damped(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V)
{
    if (rq->run_in > 0.0 || !(V > 0.0) || !(p->start_hz[0] > 0.0))
        return 0;
    if (p->cell.continuous)
        return 1; /* no sleeper passing */
    const double lo = fmin(p->start_hz[0], p->start_hz[1]) * (1.0 - START_BAND);
    const double hi = fmax(p->start_hz[0], p->start_hz[1]) * (1.0 + START_BAND);
    for (int n = 1; n <= 2; n++) {
        const double f = n * V / p->cell.period;
        if (f > lo && f < hi)
            return 0;
    }
    return 1;
}

double ft__td_run_in(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V)
{
    if (rq->run_in > 0.0)
        return rq->run_in;
    const double t = ft__td_start_damped(p, rq, V) ? TD_RUN_IN_S : RUN_IN_S;
    return fmax(2.0 * p->cell.period, t * V);
}
