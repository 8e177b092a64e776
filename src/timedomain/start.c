/* The start of a moving run with the auto run-in (docs/theory-time-domain.md, "The damped
 * start"): whether a speed starts damped, with the short run-in TD_RUN_IN_S, or keeps the
 * undamped RUN_IN_S, and why (summary.start_rule, run.json time_domain[].start). */
#include "timedomain/td_run.h"
#include "floqtrack/receptance.h"
#include "util/error.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The wheel's mode on the track, the start's ring: the lowest frequency in (START_F_LO,
 * START_F_HI) Hz at which the wheel mass meets the track's undamped point receptance alpha and
 * the linearised Hertz spring k_H = 1.5 C_H^(2/3) P0^(1/3) (Thompson 2009) in resonance,
 * g(omega) = M_w omega^2 (alpha + 1 / k_H) - 1 = 0 (real part); the body hangs on its soft
 * suspension (1.7 Hz) and is left out. Above a support and at mid-span of the first bay. */
#define START_F_LO 5.0
#define START_F_HI 300.0
/* A speed's sleeper passing V / period, or its second harmonic, within START_BAND of the mode
 * (relative) forces it near resonance: the forced response builds up at the mode's decay rate
 * under the run's own damping, which no start can shorten, and the damped start's own forced
 * response differs most from the run's there (the switch back rings). Such a speed keeps the
 * undamped RUN_IN_S. On studies/corrugation.yaml (mode ~52 Hz, decay time ~0.1 s under the
 * mapping at the corrugation frequency) the damped 0.15 s missed a 2.4 s run-in by 2e-2 of the
 * force range at 120 km/h, 2e-3 at 60 km/h (the second harmonic). */
#define START_BAND 0.35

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

/* The damped start is for the wheel's mode on the track (P2-like, 30-100 Hz, damped by the
 * pads and the ballast); a mode above START_MODE_MAX_HZ is the wheel on its contact spring
 * over a rail that hardly yields (studies/corrugation-rigid-rail.yaml: 240 Hz), which no
 * mapping of the track's loss factors damps: such a track keeps the undamped 0.3 s. */
#define START_MODE_MAX_HZ 150.0

void ft__td_start_mode(ft_time_domain_plan *p, const ft_cell *cell, const ft_time_domain_request *rq)
{
    memset(p->start_hz, 0, sizeof p->start_hz);
        p->start_why = NULL;
    p->start_err[0] = '\0';
    if (rq->run_in > 0.0) {
        p->start_why = "requested run_in";
        return;
    }
    const ft_time_domain_vehicle *v = &rq->vehicle;
    const double g = rq->gravity > 0.0 ? rq->gravity : 9.81;
    const double P0 = (v->wheel_mass + v->body_mass) * g;
    const double kH = 1.5 * pow(v->hertz_constant, 2.0 / 3.0) * cbrt(P0);
    const double x0 = cell->continuous || !cell->n_bodies ? 0.0 : cell->bodies[0].x[0];
    const double xs[2] = {x0, x0 + 0.5 * cell->period};
    ft_status st = FT_OK;
    for (int k = 0; k < 2 && st == FT_OK; k++) {
        ft_receptance_plan *rp = NULL;
        st = ft_receptance_plan_create(&rp, cell, &xs[k], 1, &xs[k], 1, START_F_HI);
        if (st == FT_OK)
            p->start_hz[k] = mode_at(rp, v->wheel_mass, kH);
        ft_receptance_plan_destroy(rp);
    }
    if (st != FT_OK) {
        /* the former undamped run-in, said in run.json (summary.start_rule) */
        snprintf(p->start_err, sizeof p->start_err, "undamped: the receptance of the start rule "
                 "failed (%s)", ft_errmsg()[0] ? ft_errmsg() : ft_status_string(st));
        p->start_why = p->start_err;
    } else if (!(p->start_hz[0] > 0.0) || !(p->start_hz[1] > 0.0)) {
        p->start_why = "undamped: no wheel mode on the track below 300 Hz";
    } else if (p->start_hz[0] > START_MODE_MAX_HZ || p->start_hz[1] > START_MODE_MAX_HZ) {
        p->start_why = "undamped: the wheel's mode on the track is above 150 Hz";
    }
    ft__error_clear(); /* not the plan's error: the plan goes on with the former run-in */
    if (p->start_why)
        memset(p->start_hz, 0, sizeof p->start_hz);
}

const char *ft__td_start_rule(const ft_time_domain_plan *p, const ft_time_domain_request *rq,
                              double V, int *damped)
{
    *damped = 0;
    if (rq->run_in > 0.0)
        return "requested run_in";
    if (!(V > 0.0))
        return "standing load";
    if (p->start_why)
        return p->start_why;
    const double wref = rq->omega_ref > 0.0 ? rq->omega_ref : ft__td_auto_omega_ref(p, V);
    if (!(2.0 * M_PI * TD_START_HZ < wref))
        return "undamped: the run's loss factors are mapped at or below the start's";
    if (!p->cell.continuous) {
        const double lo = fmin(p->start_hz[0], p->start_hz[1]) * (1.0 - START_BAND);
        const double hi = fmax(p->start_hz[0], p->start_hz[1]) * (1.0 + START_BAND);
        for (int n = 1; n <= 2; n++) {
            const double f = n * V / p->cell.period;
            if (f > lo && f < hi)
                return "undamped: a sleeper-passing harmonic near the wheel's mode";
        }
    }
    *damped = 1;
    return "damped";
}

int ft__td_start_damped(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V)
{
    int damped;
    (void)ft__td_start_rule(p, rq, V, &damped);
    return damped;
}

double ft__td_run_in(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V)
{
    if (rq->run_in > 0.0)
        return rq->run_in;
    const double t = ft__td_start_damped(p, rq, V) ? TD_RUN_IN_S : RUN_IN_S;
    return fmax(2.0 * p->cell.period, t * V);
}
