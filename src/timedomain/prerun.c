/* The run-in on a short track (docs/theory-time-domain.md, "The run-in on a short track"): a
 * moving run whose own track is long (the window far from the layers, for the waves the
 * corrugation sends along the rail at 0.5 dB/m) runs most of its run-in on a track that holds
 * only the wheel's path and PRE_MARGIN_M on either side of it, and moves to its own track for
 * the last PRE_TAIL_S before the window. What the run-in washes out is the start's ring, the
 * wheel's mode on the track (~52 Hz), and the build-up of the forced response to the sleeper
 * passing near it: both live within a few metres of the wheel (the track decays by 6-10 dB/m
 * below 300 Hz, the mode lies in the stopping band 20-84 Hz), so the short track carries them
 * as the long one does. The waves above 300 Hz that the short track's ends reflect are the
 * corrugation's forced response, which settles within a few milliseconds of radiation once the
 * run is on its own track: the tail. The state moves over as the difference from each track's
 * static equilibrium under the wheel (the same equilibrium away from the ends), tapered to zero
 * over PRE_RAMP_M next to the short track's layers, node by node at the same cell position
 * (the two tracks differ by whole periods). */
#include "timedomain/td_run.h"
#include "util/error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The wheel's path stays this far from the short track's layers: the static bowl and the
 * mode's deflection under the wheel decay by 6-10 dB/m on the standard track, 24-40 dB over
 * 4 m. On studies/corrugation.yaml 6 m moved the outputs no less from the whole run-in on the
 * own track (1.0e-4 of the force range against 6.4e-5, both with the 0.05 s tail). */
#define PRE_MARGIN_M 4.0
/* The short track's layers (each end); their reflections above 300 Hz are left to the tail
 * (layers of 2.5, 4 and 8 m moved the sweep's outputs alike, the tail decides). */
#define PRE_LAYER_M 3.0
/* The moved state is tapered to the own track's static state over this length next to the
 * short track's layers (a cut would send a wave front along the own track). */
#define PRE_RAMP_M 2.0
/* The last part of the run-in, on the run's own track: on studies/corrugation.yaml the
 * outputs moved from the whole run-in on the own track by 1.0e-4 / 3.2e-4 / 5.3e-4 / 8.2e-4 of
 * the force range with 0.05 / 0.03 / 0.02 / 0.01 s (6 m margins, 4 m layers; 0.04 s with 4 m and
 * 3 m, as here: 1.9e-4), most at 160-200 km/h,
 * whose 0.9-1.1 kHz corrugation lies at the edge of the pinned-pinned stopping band, where
 * the waves leave the wheel slowly; 0.03 s took the sweep's f_max error against its 2.4 s
 * reference at 110 km/h from 1.75e-3 to 1.79e-3, 0.04 s leaves it at 1.74e-3. */
#define PRE_TAIL_S 0.04
/* A short track is used only where it is shorter than this fraction of the own track: the
 * saving must outweigh the second plan (its assembly and static factor) and the tail. */
#define PRE_GAIN 0.7

int ft__td_prerun_applies(const ft_cell *cell, const ft_time_domain_request *rq,
                          int decay_track, int ballast_peaks, double V)
{
    /* the springs that carry a Maxwell law's branches (maxwell.c, ft__td_mx_add: every
     * support but a rigid one): their branch state is not moved over */
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support *s = &cell->bodies[i].support;
        if (s->kind != FT_SUPPORT_RIGID && s->loss_law == FT_LOSS_MAXWELL)
            return 0;
    }
    /* defects (a hanging sleeper is one: mesh.c, place_bodies) lie on the plan's track; a
     * requested run-in or window is run as requested; the short track needs its layers */
    return V > 0.0 && decay_track && !ballast_peaks && !(rq->window_end > rq->window_start)
           && !rq->n_defects && !rq->no_absorbing && !(rq->run_in > 0.0)
           && !(rq->run_in_s > 0.0);
}

int ft__td_prerun_geometry(double P, double x0, double run_in, double V, double dt,
                           double t_sched, double L_own, double *shift, double *L_short,
                           size_t *steps)
{
    *shift = *L_short = 0.0;
    *steps = 0;
    if (!(V > 0.0) || !(P > 0.0))
        return 0;
    const double T = run_in / V;
    const size_t s = (size_t)floor((T - PRE_TAIL_S) / dt);
    /* the damped start's schedule ends on the short track: the own track runs with the run's
     * own mapping throughout */
    if (!(T > PRE_TAIL_S) || !((double)s * dt > t_sched + dt))
        return 0;
    /* the short track's window (never reached) lies a period beyond the wheel's last
     * position, a period long, a period from the layer: the margin holds it */
    const double margin = fmax(PRE_MARGIN_M, 3.0 * P);
    /* the short track's start x0 - shift lies in [layer + margin, layer + margin + P) */
    const double k = floor((x0 - (PRE_LAYER_M + margin)) / P);
    if (!(k >= 1.0))
        return 0;
    const double xc0 = x0 - k * P;
    const double xt = xc0 + V * (double)s * dt; /* where the wheel moves over */
    const double L = P * ceil((xt + margin + PRE_LAYER_M) / P - 1e-9);
    if (!(L < PRE_GAIN * L_own))
        return 0;
    *shift = k * P;
    *L_short = L;
    *steps = s;
    return 1;
}

/* The first dof of node i of q and the end of its block (w, psi, then the sleeper dofs of the
 * bodies whose last node it is: mesh.c, number_dofs). */
static void node_block(const ft_time_domain_plan *q, size_t i, long *b0, long *b1)
{
    const td_elem *e = &q->elem[i < q->n_elem ? i : q->n_elem - 1];
    const long *d = i < q->n_elem ? e->dof : e->dof + 2;
    *b0 = d[0] >= 0 ? d[0] : d[1];
    if (i + 1 < q->n_nodes) {
        const long *n = q->elem[i].dof + 2;
        *b1 = n[0] >= 0 ? n[0] : n[1];
    } else {
        *b1 = (long)q->n_dof;
    }
}

void ft__td_prerun_free(td_prerun *pr)
{
    ft_time_domain_plan_destroy(pr->c);
    free(pr->from);
    memset(pr, 0, sizeof *pr);
}

ft_status ft__td_prerun_create(td_prerun *pr, ft_time_domain_plan *p, double V, double x0,
                               double t_sched, int ballast_peaks)
{
    memset(pr, 0, sizeof *pr);
    const ft_time_domain_request *rq = &p->req;
    if (!ft__td_prerun_applies(&p->cell, rq, p->prerun_ok, ballast_peaks, V))
        return FT_OK;
    const double P = p->cell.period;
    double shift, L;
    size_t steps;
    if (!ft__td_prerun_geometry(P, x0, p->win0 - x0, V, p->dt, t_sched, p->length, &shift, &L,
                                &steps))
        return FT_OK;
    const double xc0 = x0 - shift, xt = xc0 + V * (double)steps * p->dt;
    ft_time_domain_request r = *rq;
    r.track_length = L;
    r.absorbing_length = PRE_LAYER_M;
    r.window_start = xt + P;
    r.window_end = xt + 2.0 * P;
    r.run_in = r.window_start - xc0;
    r.speeds = (ft_time_domain_speeds){.min = V, .max = V, .step = 0.0, .unit = FT_TD_SPEED_M_S};
    r.f_max_hz = p->f_max;
    r.dt = p->dt;
    ft_time_domain_plan *c = NULL;
    ft_status st = ft_time_domain_plan_create(&c, &p->cell, &r);
    if (st != FT_OK) {
        /* not the run's error: it goes on with its run-in on its own track */
        ft__error_clear();
        ft_time_domain_plan_destroy(c);
        return FT_OK;
    }
    /* c's nodes between its layers against p's at x + shift, block by block */
    pr->from = malloc(2 * c->n_dof * sizeof *pr->from + c->n_dof * sizeof *pr->w);
    if (!pr->from) {
        ft_time_domain_plan_destroy(c);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    pr->to = pr->from + c->n_dof;
    pr->w = (double *)(pr->to + c->n_dof);
    const double lo = c->abs_len, hi = c->length - c->abs_len;
    size_t n = 0, j = 0;
    int ok = c->abs_len > PRE_RAMP_M;
    for (size_t i = 0; i < c->n_nodes && ok; i++) {
        const double x = c->node_x[i];
        if (x < lo || x > hi)
            continue;
        const double xp = x + shift;
        while (j + 1 < p->n_nodes && p->node_x[j] < xp - 1e-9)
            j++;
        long a0, a1, b0, b1;
        node_block(c, i, &a0, &a1);
        node_block(p, j, &b0, &b1);
        if (!(fabs(p->node_x[j] - xp) < 1e-9) || a1 - a0 != b1 - b0) {
            ok = 0;
            break;
        }
        /* 1 inside, a raised cosine to 0 over PRE_RAMP_M next to the layers */
        const double s = fmin(1.0, fmin(x - lo, hi - x) / PRE_RAMP_M);
        const double w = 0.5 - 0.5 * cos(M_PI * s);
        for (long d = 0; d < a1 - a0; d++) {
            pr->from[n] = a0 + d;
            pr->to[n] = b0 + d;
            pr->w[n] = w;
            n++;
        }
    }
    if (!ok || !n) {
        ft__td_prerun_free(pr);
        ft_time_domain_plan_destroy(c);
        return FT_OK;
    }
    c->x_shift = p->x_shift + shift;
    pr->c = c;
    pr->shift = shift;
    pr->steps = steps;
    pr->n_map = n;
    return FT_OK;
}

void ft__td_prerun_move(const td_prerun *pr, const double *const X[3], const td_run *Sc,
                        td_run *Rp)
{
    const double *S[3] = {Sc->u, Sc->pp, Sc->qq};
    double *Y[3] = {Rp->u, Rp->pp, Rp->qq};
    for (size_t m = 0; m < pr->n_map; m++)
        for (int k = 0; k < 3; k++)
            Y[k][pr->to[m]] += pr->w[m] * (X[k][pr->from[m]] - S[k][pr->from[m]]);
}
