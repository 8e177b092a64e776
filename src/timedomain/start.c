/* The start of a moving run with the auto run-in (docs/theory-time-domain.md, "The damped
 * start"): whether a speed starts damped, with the short run-in TD_RUN_IN_S, or keeps the
 * undamped RUN_IN_S, and why (summary.start_rule, run.json time_domain[].start). The run
 * starts at rest and rings the wheel's mode on the track (P2-like); what is left of the ring
 * in the window is exp(-D), D the integral of the mode's decay rate over the run-in. The
 * damped start maps the loss factors at TD_START_HZ for a while (moving.c), which raises the
 * decay rate only as far as the loss factors carry the mode's damping. A speed starts damped
 * only where the undamped RUN_IN_S leaves more than START_RING_LEFT of the ring, the damped
 * start less, its run-in is shorter, and no sleeper-passing harmonic lies near the mode (a
 * forced build-up at the mode's own decay rate). */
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
/* The damped start is for a ring the undamped RUN_IN_S leaves in part: exp(-D) above
 * START_RING_LEFT. Where it leaves less, the undamped start's error is not the ring, and the
 * damped start's switch back to the run's mapping (the forced response to the sleeper passing
 * differs between the two dampings) rings more than it saves: on studies/corrugation.yaml at
 * 20 km/h (exp(-D) 1e-7) f_max moved from 2e-5 to 1.7e-4 of the force range from a 2.4 s
 * run-in, on seeds/002-corrugation-contact's 120 m track at 15, 20 and 35 km/h f_mean from
 * 0.5-2.6e-4 to 1.2-9.0e-4; at 160-200 km/h (exp(-D) 0.13-0.19: the mapping at the corrugation
 * frequency, 0.9-1.1 kHz, leaves the 52 Hz mode a decay time of 0.14-0.18 s) it removes most of
 * today's error. */
#define START_RING_LEFT 1e-2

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

/* The decay rate (1/s) of the mode near f Hz on the damped cell c (receptance at x): the
 * complex root of g next to the real omega_m, g(omega_m) + g'(omega_m) delta = 0; with
 * exp(+i omega t) the motion decays as exp(-Im(omega_m + delta) t), sigma = Im delta. */
static ft_status decay_at(const ft_cell *c, double x, double M, double kH, double f,
                          double *sigma)
{
    ft_receptance_plan *rp = NULL;
    ft_status st = ft_receptance_plan_create(&rp, c, &x, 1, &x, 1, START_F_HI);
    ft_complex g[3] = {0};
    const double w = 2.0 * M_PI * f, h = 2.0 * M_PI * 0.25;
    for (int k = 0; k < 3 && st == FT_OK; k++) {
        const double wk = w + (double)(k - 1) * h;
        ft_complex a;
        st = ft_receptance_eval(rp, wk, 0, &a);
        g[k] = M * wk * wk * (a + 1.0 / kH) - 1.0;
    }
    ft_receptance_plan_destroy(rp);
    *sigma = 0.0;
    if (st != FT_OK)
        return st;
    const ft_complex dg = (g[2] - g[0]) / (2.0 * h);
    *sigma = cabs(dg) > 0.0 ? fmax(0.0, cimag(-g[1] / dg)) : 0.0;
    return FT_OK;
}

/* c's loss factors times s: near the mode omega_m, the time domain's mapping of a loss factor
 * eta at omega_ref (a dashpot eta k / omega_ref, newmark.c) is the loss factor
 * eta omega_m / omega_ref. */
static void scale_loss(ft_cell *c, double s)
{
    c->rail.loss_factor *= s;
    c->foundation.loss_factor *= s;
    for (size_t i = 0; i < c->n_bodies; i++) {
        ft_support *u = &c->bodies[i].support;
        u->pad.loss_factor *= s;
        u->ballast.loss_factor *= s;
        u->ballast_pitch.loss_factor *= s;
    }
}

/* The mode at x into p->start_*[k]: its frequency, its decay rate with the dashpots alone and
 * the loss factors' share of it when they are mapped at the mode (scale 1). */
static ft_status mode_and_decay(ft_time_domain_plan *p, const ft_cell *cell, double x, int k,
                                double M, double kH)
{
    ft_receptance_plan *rp = NULL;
    ft_status st = ft_receptance_plan_create(&rp, cell, &x, 1, &x, 1, START_F_HI);
    if (st == FT_OK)
        p->start_hz[k] = mode_at(rp, M, kH);
    ft_receptance_plan_destroy(rp);
    if (st != FT_OK || !(p->start_hz[k] > 0.0))
        return st;
    ft_cell c;
    if ((st = ft_cell_copy(&c, cell)) != FT_OK)
        return st;
    double s1 = 0.0;
    st = decay_at(&c, x, M, kH, p->start_hz[k], &s1);
    scale_loss(&c, 0.0);
    if (st == FT_OK)
        st = decay_at(&c, x, M, kH, p->start_hz[k], &p->start_sv[k]);
    ft_cell_free(&c);
    p->start_se[k] = fmax(0.0, s1 - p->start_sv[k]);
    return st;
}

void ft__td_start_mode(ft_time_domain_plan *p, const ft_cell *cell, const ft_time_domain_request *rq)
{
    memset(p->start_hz, 0, sizeof p->start_hz);
    memset(p->start_sv, 0, sizeof p->start_sv);
    memset(p->start_se, 0, sizeof p->start_se);
    p->start_why = NULL;
    p->start_err[0] = '\0';
    if (rq->run_in > 0.0 || rq->run_in_s > 0.0) {
        p->start_why = "requested run_in";
        return;
    }
    /* a Maxwell law's damping lives in its branches, which the damped start's remapping of
     * the loss factors (C = Ce / omega_ref) does not reach: its ring estimate (scale_loss)
     * would not hold, so such a track keeps the undamped start */
    if (ft__cell_has_maxwell(cell)) {
        p->start_why = "undamped: a support carries the Maxwell loss law";
        return;
    }
    const ft_time_domain_vehicle *v = &rq->vehicle;
    const double g = rq->gravity > 0.0 ? rq->gravity : 9.81;
    const double P0 = (v->wheel_mass + v->body_mass) * g;
    const double kH = 1.5 * pow(v->hertz_constant, 2.0 / 3.0) * cbrt(P0);
    const double x0 = cell->continuous || !cell->n_bodies ? 0.0 : cell->bodies[0].x[0];
    const double xs[2] = {x0, x0 + 0.5 * cell->period};
    ft_status st = FT_OK;
    for (int k = 0; k < 2 && st == FT_OK; k++)
        st = mode_and_decay(p, cell, xs[k], k, v->wheel_mass, kH);
    if (st != FT_OK) {
        /* the former undamped run-in, said in run.json (summary.start_rule) */
        snprintf(p->start_err, sizeof p->start_err, "undamped: the receptance of the start rule "
                 "failed (%s)", ft_errmsg()[0] ? ft_errmsg() : ft_status_string(st));
        p->start_why = p->start_err;
    } else if (!(p->start_hz[0] > 0.0) || !(p->start_hz[1] > 0.0)) {
        p->start_why = "undamped: no wheel mode on the track below 300 Hz";
    }
    ft__error_clear(); /* not the plan's error: the plan goes on with the former run-in */
    if (p->start_why)
        memset(p->start_hz, 0, sizeof p->start_hz);
}

/* The decay exponent D = integral of sigma dt of the mode at k over a run-in of T s whose loss
 * factors are mapped at w(t): the schedule of moving.c (damped_start_step) when damped, else
 * wref throughout; sigma(w) = sv + se omega_m / w (scale_loss). */
static double decay_exponent(const ft_time_domain_plan *p, int k, double T, double wref,
                             int damped)
{
    const double wm = 2.0 * M_PI * p->start_hz[k];
    const double sv = p->start_sv[k], se = p->start_se[k];
    if (!damped)
        return (sv + se * wm / wref) * T;
    const double w0 = 2.0 * M_PI * TD_START_HZ;
    const double t0 = TD_START_HEAVY * T, t1 = TD_START_END * T;
    const double dts = (t1 - t0) / TD_START_STAGES;
    double D = (sv + se * wm / w0) * t0;
    /* stage j (1..n) from t0 + (j - 1) dts; the last, the run's own, to the end */
    for (int j = 1; j < TD_START_STAGES; j++)
        D += (sv + se * wm / (w0 * pow(wref / w0, (double)j / TD_START_STAGES))) * dts;
    return D + (sv + se * wm / wref) * (T - (t0 + (TD_START_STAGES - 1) * dts));
}

const char *ft__td_start_rule(const ft_time_domain_plan *p, const ft_time_domain_request *rq,
                              double V, int *damped)
{
    *damped = 0;
    if (rq->run_in > 0.0 || rq->run_in_s > 0.0)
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
    const double T_new = fmax(2.0 * p->cell.period, TD_RUN_IN_S * V) / V;
    const double T_old = fmax(2.0 * p->cell.period, RUN_IN_S * V) / V;
    /* where the two periods set both run-ins the damped start saves nothing, and its switch
     * back rings (corrugation.yaml, 20 km/h: f_max 1.7e-4 of the force range from a 2.4 s
     * run-in against 2e-5 undamped) */
    if (!(T_new < T_old))
        return "undamped: the run-in is two periods either way";
    /* the ring the undamped RUN_IN_S leaves: below START_RING_LEFT it is not what the
     * window's forces miss, and the damped start's switch back would add more than it removes */
    const double D_old = fmin(decay_exponent(p, 0, T_old, wref, 0),
                              decay_exponent(p, 1, T_old, wref, 0));
    if (!(D_old < -log(START_RING_LEFT)))
        return "undamped: the undamped start leaves less than 1 % of the ring";
    /* and the damped start must take it below START_RING_LEFT (so below what the undamped
     * start leaves): on a track whose loss factors carry little of the mode's damping (an
     * undamped track, the rigid rail) it would only be a shorter undamped start */
    for (int k = 0; k < 2; k++)
        if (!(decay_exponent(p, k, T_new, wref, 1) > -log(START_RING_LEFT)))
            return "undamped: the damped start would leave more than 1 % of the ring";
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
    /* a requested time of travel: undamped (the rule above says "requested run_in"), e.g. the
     * converged references of docs/theory-time-domain.md (2.4 s) */
    const double t = rq->run_in_s > 0.0 ? rq->run_in_s
                     : ft__td_start_damped(p, rq, V) ? TD_RUN_IN_S : RUN_IN_S;
    return fmax(2.0 * p->cell.period, t * V);
}
